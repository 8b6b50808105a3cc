"""The relaxed-assumption figures (relaxed.py) from small real sweep files made by
the uavsec binary in this run (residual AN, Eve's true position, coherence block),
and the Rician one from a synthetic file of the same layout (the field arrives
with the fading simulator)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
sys.path.insert(0, str(ROOT / "analysis"))
sys.path.insert(0, str(HERE))
import relaxed  # noqa: E402
from test_figures import BIN, run  # noqa: E402,F401

SMALL = ["--scheme", "JTDORA,TDPC", "--slots", "20", "--quiet"]
# Every |z| < 5 check below is one of at most 24 z-scores of this file (the
# signed estimates are unbiased and their pooled means close to normal):
# family-wise false-alarm probability <= 24 x 5.7e-7 = 1.4e-5.
Z_MAX = 5.0


def figures(*args: str) -> None:
    subprocess.run([sys.executable, str(ROOT / "analysis" / "figures.py"), *args], check=True)


def is_png(p: Path) -> bool:
    return p.stat().st_size > 10_000 and p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def z_scores(g) -> np.ndarray:
    return (g["asr_signed_empirical"][()] - g["asr_signed_analytic"][()]) / g["asr_signed_stderr"][()]


def test_residual_sweep_opens_in_xarray_and_makes_its_figure(tmp_path):
    xr = pytest.importorskip("xarray")
    cf, mc = tmp_path / "res.h5", tmp_path / "res_mc.h5"
    run("sweep", "--axis", "bob.an_residual_db=-inf,-30:0:10", *SMALL, "--output", str(cf))
    run("sweep", "--axis", "bob.an_residual_db=-30,0", *SMALL, "--trials", "3000", "--output", str(mc))
    ax = relaxed.RESIDUAL
    with xr.open_dataset(cf, group="sweep", engine="h5netcdf") as ds:
        assert ds["asr_analytic"].dims == (ax, "scheme")
        assert list(ds[ax].values) == [-np.inf, -30.0, -20.0, -10.0, 0.0]
        a = ds["asr_analytic"]
        # Perfect cancellation is the design's own world: asr_analytic = asr_ideal = asr.
        perfect = a.sel({ax: -np.inf})
        assert np.array_equal(perfect.values, ds["asr"].sel({ax: -np.inf}).values)
        assert np.array_equal(ds["asr_ideal"].values, ds["asr"].values)
        # A residual costs JTDORA (AN), never TDPC (no AN): exactly flat.
        j, t = a.sel(scheme="JTDORA").values, a.sel(scheme="TDPC").values
        assert np.all(np.diff(j) < 0) and np.all(t == t[0])
        assert np.all(ds["done"].values == 1)
        assert "ideal model" in ds.attrs["design_note"]
    with h5py.File(mc, "r") as f:
        g = f["sweep"]
        assert np.all(np.abs(z_scores(g)) < Z_MAX), z_scores(g)
        with h5py.File(cf, "r") as c:
            # The Monte-Carlo file's analytic ASR is the solver-only one at the same residual.
            assert np.array_equal(g["asr_analytic"][()], c["sweep"]["asr_analytic"][[1, 4]])
    figures("--residual", str(cf), "--residual-mc", str(mc), "--out", str(tmp_path / "f"))
    assert is_png(tmp_path / "f" / "asr_vs_an_residual.png")


def test_eve_offset_worst_direction_is_above_the_disk_bound(tmp_path):
    cf, bound, mc = tmp_path / "off.h5", tmp_path / "bound.h5", tmp_path / "off_mc.h5"
    run("sweep", "--axis", "geometry.eve_true_xy_m.x=60:140:20", "--axis", "geometry.eve_true_xy_m.y=-40:40:20",
        *SMALL, "--output", str(cf))
    run("sweep", "--axis", "geometry.eve_uncertainty_m=0,20,40", *SMALL, "--output", str(bound))
    run("sweep", "--axis", "geometry.eve_true_xy_m.x=100,80,60", *SMALL, "--trials", "3000", "--output", str(mc))
    with h5py.File(cf, "r") as f, h5py.File(bound, "r") as b:
        radii = np.array([0.0, 20.0, 40.0])
        worst, where = relaxed.worst_over_circles(f, radii, 1e-9)
        wc = b["sweep"]["asr_worst_case"][()]
        # An Eve fixed on the circle of radius r is no worse than the per-slot
        # worst point of the disk (docs/robust-eve.md): an independent route.
        assert np.all(worst >= wc - 1e-12), (worst, wc)
        assert np.array_equal(worst[0], b["sweep"]["asr"][0])
        assert np.all(np.diff(wc, axis=0) < 0)
        # Eve's true position on the nominal one is the design's own world.
        g = f["sweep"]
        assert np.array_equal(g["asr_analytic"][2, 2], g["asr_ideal"][2, 2])
    with h5py.File(mc, "r") as f:
        assert np.all(np.abs(z_scores(f["sweep"])) < Z_MAX), z_scores(f["sweep"])
    figures("--eve-offset", str(cf), "--eve-offset-bound", str(bound), "--eve-offset-mc", str(mc),
            "--out", str(tmp_path / "f"))
    assert is_png(tmp_path / "f" / "eve_offset.png")


def test_coherence_figure_from_a_real_sweep(tmp_path):
    cf, mc = tmp_path / "coh.h5", tmp_path / "coh_mc.h5"
    run("sweep", "--axis", "simulation.coherence_symbols=1,10,100,1000", *SMALL, "--output", str(cf))
    run("sweep", "--axis", "simulation.coherence_symbols=2,200", *SMALL, "--trials", "3000", "--output", str(mc))
    with h5py.File(mc, "r") as f:
        assert np.all(np.abs(z_scores(f["sweep"])) < Z_MAX), z_scores(f["sweep"])
    figures("--coherence", str(cf), "--coherence-mc", str(mc), "--out", str(tmp_path / "f"))
    assert is_png(tmp_path / "f" / "asr_vs_coherence.png")


def synthetic(path: Path, axis: str, values: list[float], mc: bool) -> None:
    """A sweep file with the layout of docs/hdf5-layout.md over `axis` (made-up rates)."""
    names = ["JTDORA", "TDPC"]
    v = np.array(values)
    with h5py.File(path, "w") as f:
        g = f.create_group("sweep")
        g.attrs["axes"], g.attrs["schemes"], g.attrs["layout_version"] = axis, ",".join(names), 4
        g[axis] = v
        g["scheme"] = np.array(names, dtype=h5py.string_dtype())
        g["done"], g["skipped"] = np.ones(len(v), np.uint8), np.zeros(len(v), np.uint8)
        k = np.where(np.isfinite(v), v, 40.0)
        rate = np.stack([0.33 - 0.1 * np.exp(-k / 6), 0.31 - 0.05 * np.exp(-k / 6)], axis=-1)
        for name in ["asr", "asr_ideal", "asr_analytic"]:
            g[name] = rate
        if mc:
            g["asr_signed_analytic"] = rate - 0.001
            g["asr_signed_empirical"] = rate - 0.001
            g["asr_signed_stderr"] = np.full_like(rate, 0.002)


def test_rician_figure_from_a_synthetic_file_with_los(tmp_path):
    cf, mc = tmp_path / "k.h5", tmp_path / "k_mc.h5"
    synthetic(cf, relaxed.RICIAN, [0.0, 3.0, 6.0, 10.0, 15.0, 20.0, 30.0, np.inf], mc=False)
    synthetic(mc, relaxed.RICIAN, [0.0, 6.0, 15.0, np.inf], mc=True)
    figures("--rician", str(cf), "--rician-mc", str(mc), "--out", str(tmp_path / "f"))
    assert is_png(tmp_path / "f" / "asr_vs_rician_k.png")
    with h5py.File(cf, "r") as f, pytest.raises(ValueError, match="needs the one axis"):
        relaxed.fig_asr_vs_residual(f, str(tmp_path))


def test_crossing_interpolates_the_first_sign_change():
    v = np.array([-np.inf, -20.0, -10.0, 0.0])
    a, b = np.array([3.0, 3.0, 1.0, 0.0]), np.array([2.0, 2.0, 2.0, 2.0])
    assert relaxed.crossing(v, a, b) == pytest.approx(-15.0)
    assert relaxed.crossing(v, a + 5, b) is None


def test_infinite_axis_values_are_drawn_where_the_main_file_puts_them():
    ref = np.array([0.0, 10.0, 20.0, 30.0, np.inf])
    x = relaxed._plot_x(np.array([0.0, 15.0, np.inf]), ref)
    assert x[-1] == relaxed._plot_x(ref)[-1] > 30.0
    assert relaxed._plot_x(np.array([-np.inf, -60.0, 0.0]))[0] < -60.0
