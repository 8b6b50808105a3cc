"""Short-packet figures (docs/fbl.md, docs/fjtdora.md): AST against the blocklength n,
AIL against the Rician K-factor, and FJTDORA's schedule beside JTDORA's.

    ast_n.h5:  `uavsec sweep --axis fbl.blocklength=... --scheme JTDORA,TDPC,FJTDORA --output ast_n.h5`
    ail_k.h5:  `uavsec sweep --blocklength 100 --axis channel.rician_k_db=... --scheme ... --output ail_k.h5`
    n100.h5:   `uavsec solve --scheme JTDORA,FJTDORA --blocklength 100 --output n100.h5`
"""
from __future__ import annotations

import tomllib

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from figcommon import SCHEME_STYLE, _axes, _names, _save, _scenario_attr  # noqa: E402

BLOCKLENGTH, RICIAN = "fbl.blocklength", "channel.rician_k_db"


def _fbl(f: h5py.File, key: str, default=None):
    """`fbl.<key>` from the file's scenario TOML (/scenario attr `toml`), `default` when absent."""
    g = f.get("scenario")
    if g is None or "toml" not in g.attrs:
        return default
    return tomllib.loads(g.attrs["toml"]).get("fbl", {}).get(key, default)


def _one_axis(f: h5py.File, axis: str, what: str):
    g = f["sweep"]
    if _axes(g) != [axis]:
        raise ValueError(f"{what} needs a sweep with the single axis {axis}; the file has {_axes(g)}")
    return g, g[axis][()], _names(g["scheme"])


def fig_ast_vs_blocklength(f: h5py.File, out: str) -> str:
    """Design-world AST (F7) of every scheme against n, each scheme's ASR (eq. 12) dashed."""
    g, n, names = _one_axis(f, BLOCKLENGTH, "ast_vs_blocklength.png")
    ast, asr = g["ast_ideal"][()], g["asr"][()]
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for k, name in enumerate(names):
        st = SCHEME_STYLE.get(name, {})
        ax.plot(n, ast[:, k], "-", label=f"{name} AST", color=st.get("color"), marker=st.get("marker"), ms=4)
        ax.plot(n, asr[:, k], "--", label=f"{name} ASR", color=st.get("color"), lw=1)
    eps = _fbl(f, "epsilon", 1e-3)
    ax.set_xscale("log")
    ax.set_xlabel("blocklength n (channel uses per packet)")
    ax.set_ylabel("bit/s/Hz")
    ax.set_title("AST vs n, design world" + f" (eps = {eps:g}, delta = {_fbl(f, 'delta', 1e-3):g})"
                 + "; dashed: the schedule's ASR", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    return _save(fig, out, "ast_vs_blocklength.png")


def fig_ail_vs_rician(f: h5py.File, out: str) -> str:
    """AIL (F5) and Bob's BLER (F4) of the LoS designs against K; K = inf plotted at the right edge."""
    g, k, names = _one_axis(f, RICIAN, "ail_vs_rician_k.png")
    fin = np.isfinite(k)
    x = np.where(fin, k, (k[fin].max() + 4.0) if fin.any() else 0.0)
    delta = _fbl(f, "delta", 1e-3)
    eps = _fbl(f, "epsilon", 1e-3)
    n = _fbl(f, "blocklength")
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    for ax, var, target, lab, tname in [(a1, "ail", delta, "AIL, the paper's Eve", "delta"),
                                         (a2, "bler_bob", eps, "Bob's block error", "eps")]:
        v = g[var][()]
        for j, name in enumerate(names):
            ax.semilogy(x, v[:, j], label=name, ms=4, **SCHEME_STYLE.get(name, {}))
        ax.axhline(target, color="k", ls=":", lw=1, label=f"design target {tname} = {target:g}")
        ax.set_xlabel("Rician K (dB)")
        ax.set_ylabel(lab)
        if not fin.all():
            ticks = [t for t in ax.get_xticks() if k[fin].min() <= t <= k[fin].max()]
            ax.set_xticks(ticks + [x[~fin][0]], [f"{t:g}" for t in ticks] + ["LoS"])
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Short packets under Rician fading, designs for LoS" + (f" (n = {int(n)})" if n is not None else ""),
                 fontsize=10)
    return _save(fig, out, "ail_vs_rician_k.png")


def fig_fjtdora_schedule(f: h5py.File, out: str) -> str:
    """FJTDORA's trajectory and per-slot powers beside JTDORA's (a solve/simulate file with both)."""
    s = f["schemes"]
    names = [n for n in ("JTDORA", "FJTDORA") if n in s]
    if len(names) < 2:
        raise ValueError(f"fjtdora_schedule.png needs JTDORA and FJTDORA in /schemes; the file has {list(s)}")
    bob = _scenario_attr(f, "geometry.bob_xy_m", [0.0, 0.0])
    eve = _scenario_attr(f, "geometry.eve_xy_m", [100.0, 0.0])
    fig, (a0, a1, a2) = plt.subplots(1, 3, figsize=(14, 4.6))
    for name in names:
        g, c = s[name], SCHEME_STYLE[name]["color"]
        silent = g["fbl/rate_secrecy"][()] <= 0
        x, y, t = g["x"][()], g["y"][()], g["t"][()]
        a0.plot(x, y, "-", color=c, lw=0.8, label=f"{name} ({int(silent.sum())} of {len(x)} slots silent)")
        a0.plot(x[~silent], y[~silent], ".", color=c, ms=5)
        a1.step(t, 1e3 * g["pa"][()], where="mid", color=c, label=name)
        a2.step(t, 1e3 * g["pb"][()], where="mid", color=c, label=name)
    a0.plot(*bob, "k^", ms=10, label="Bob")
    a0.plot(*eve, "rx", ms=10, mew=2, label="Eve")
    a0.set_xlabel("x (m)")
    a0.set_ylabel("y (m)")
    a0.set_aspect("equal", adjustable="datalim")
    a0.set_title("trajectory (dots: the slots that send)", fontsize=9)
    for ax, who in ((a1, "Alice's power Pa"), (a2, "Bob's AN power Pb")):
        ax.set_xlabel("t (s)")
        ax.set_ylabel(f"{who} (mW)")
        ax.set_title(who, fontsize=9)
    n = f["schemes"][names[1]]["fbl"].attrs.get("blocklength")
    for ax, loc in ((a0, "lower right"), (a1, "best"), (a2, "best")):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc=loc)
    fig.suptitle(f"FJTDORA against JTDORA, n = {int(n)}" if n is not None else "FJTDORA against JTDORA", fontsize=10)
    return _save(fig, out, "fjtdora_schedule.png")
