"""Helpers shared by figures.py and relaxed.py: scheme styles, reading sweep files, saving PNGs."""
from __future__ import annotations

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

SCHEME_STYLE = {
    "JTDORA": dict(color="C3", marker="o"),
    "ANOPC": dict(color="C0", marker="s"),
    "ANTD": dict(color="C2", marker="^"),
    "ANERA": dict(color="C7", marker="v"),
    "TDPC": dict(color="C1", marker="D"),
    "RJTDORA": dict(color="C4", marker="P"),
    "RTDPC": dict(color="C5", marker="X"),
    "FJTDORA": dict(color="C9", marker="*"),
}


def _names(ds) -> list[str]:
    return [s for s in ds.asstr()[()]]


def _nearest(values: np.ndarray, want: float) -> int:
    return int(np.argmin(np.abs(np.asarray(values) - want)))


def _scenario_attr(f: h5py.File, name: str, default=None):
    g = f.get("scenario")
    if g is not None and name in g.attrs:
        return g.attrs[name]
    return default


def _axes(g) -> list[str]:
    return [a for a in g.attrs["axes"].split(",") if a]


def _save(fig, out: str, name: str) -> str:
    path = os.path.join(out, name)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path
