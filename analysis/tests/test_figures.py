"""Read files produced by the uavsec binary in this CI run, check the layout,
that strings come back as `str`, and that figures.py makes every PNG."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
BIN = os.environ.get("UAVSEC_BIN", str(ROOT / "target" / "release" / "uavsec"))
SCHEMES = ["JTDORA", "ANOPC", "ANTD", "ANERA", "TDPC"]


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([BIN, *args], check=True, capture_output=True, text=True)


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("h5")
    sweep = d / "sweep.h5"
    runf = d / "run.h5"
    run("sweep", "--duration-s", "100,110,120,140", "--p-ave-dbm", "-5,0,5", "--lambda", "0.5,0.9",
        "--quiet", "--output", str(sweep))
    run("simulate", "--trials", "2e4", "--scheme", "all", "--quiet", "--output", str(runf))
    return sweep, runf


def test_run_layout_and_strings(files):
    _, runf = files
    with h5py.File(runf, "r") as f:
        for key in ["uavsec_version", "git_commit", "command_line", "created_utc", "scenario_toml", "kind"]:
            assert isinstance(f.attrs[key], str), key
        assert f.attrs["kind"] == "simulate"
        assert int(f.attrs["trials"]) == 20000
        assert int(f.attrs["seed"]) >= 0
        assert "[geometry]" in f.attrs["scenario_toml"]
        assert f["scenario"].attrs["mobility.duration_s"] == 120.0
        assert sorted(f["schemes"].keys()) == sorted(SCHEMES)
        for name in SCHEMES:
            g = f["schemes"][name]
            assert g.attrs["scheme"] == name
            assert isinstance(g.attrs["stop_reason"], str)
            n = g["x"].shape[0]
            for ds, units in [("t", "s"), ("x", "m"), ("y", "m"), ("pa", "W"), ("pb", "W"), ("alpha", "1"),
                              ("gamma_b", "1"), ("gamma_e", "1"), ("rsec", "bit/s/Hz")]:
                assert g[ds].shape == (n,)
                assert g[ds].attrs["units"] == units
                assert np.all(np.isfinite(g[ds][()]))
            h = g["convergence/asr"][()]
            assert np.all(np.diff(h) >= 0)
            assert abs(h[-1] - g.attrs["asr"]) < 1e-12
            mc = g["montecarlo"]
            for ds in ["gamma_b_empirical", "gamma_b_stderr", "gamma_b_z", "gamma_e_empirical", "gamma_e_z",
                       "rsec_analytic", "rsec_empirical", "rsec_stderr", "gamma_joint_analytic",
                       "rsec_joint_analytic", "rsec_joint_empirical"]:
                assert mc[ds].shape == (n,), ds
                assert np.all(np.isfinite(mc[ds][()])), ds
            assert np.allclose(mc["rsec_analytic"][()], g["rsec"][()])
            # The unbiased (unclipped) pair; |z| < 5: false alarm 5.7e-7 per scheme.
            z = (mc.attrs["asr_signed_empirical"] - mc.attrs["asr_signed_analytic"]) / mc.attrs["asr_empirical_stderr"]
            assert abs(z) < 5


def test_sweep_layout(files):
    sweep, _ = files
    with h5py.File(sweep, "r") as f:
        g = f["sweep"]
        assert int(g.attrs["layout_version"]) == 4
        assert list(g["scheme"].asstr()[()]) == SCHEMES
        assert g["asr"].shape == (4, 3, 2, 5)
        assert g["asr"].attrs["axes"] == "mobility.duration_s,power.p_ave_dbm,power.lambda,scheme"
        assert np.all(g["done"][()] == 1)
        assert np.all(g["asr"][()] >= 0)
        # JTDORA is never below the AN benchmarks.
        a = g["asr"][()]
        for k in (1, 2, 3):
            assert np.all(a[..., 0] >= a[..., k] - 1e-12)


@pytest.fixture(scope="module")
def eve_map(tmp_path_factory):
    d = tmp_path_factory.mktemp("map")
    m = d / "map.h5"
    run("sweep", "--axis", "geometry.eve_xy_m.x=-200:200:100", "--axis", "geometry.eve_xy_m.y=-200:200:200",
        "--slots", "30", "--trials", "1500", "--quiet", "--output", str(m))
    return m


def test_xarray_opens_the_sweep_with_named_dimensions(eve_map):
    xr = pytest.importorskip("xarray")
    with xr.open_dataset(eve_map, group="sweep", engine="h5netcdf") as ds:
        x, y = "geometry.eve_xy_m.x", "geometry.eve_xy_m.y"
        assert ds["asr"].dims == (x, y, "scheme")
        assert ds["x"].dims == (x, y, "scheme", "slot")
        assert ds["history"].dims == (x, y, "scheme", "iteration")
        assert ds["done"].dims == (x, y)
        assert list(ds[x].values) == [-200.0, -100.0, 0.0, 100.0, 200.0]
        assert list(ds[y].values) == [-200.0, 0.0, 200.0]
        assert list(ds["scheme"].values) == SCHEMES
        assert ds.sizes["slot"] == 30
        assert ds["iterations"].dtype.kind == "u" and ds["trajectory_failures"].dtype.kind == "u"
        assert ds["stop_reason"].shape == (5, 3, 5)
        assert isinstance(ds["stop_reason"].values[0, 0, 0], str)
        assert ds["stop_reason"].sel({x: 100.0, y: 0.0, "scheme": "JTDORA"}).item() != ""
        # Eve at Bob (0, 0) is the one skipped point, with its reason as a string.
        assert int(ds["skipped"].sum()) == 1
        assert "Bob" in ds["skip_reason"].sel({x: 0.0, y: 0.0}).item()
        a = ds["asr"].sel({x: 100.0, y: 0.0})
        assert np.all(np.isfinite(a.values)) and np.all(a.values > 0)
        assert np.all(np.isfinite(ds["asr_signed_empirical"].values))


def test_secrecy_map_figure(eve_map, tmp_path):
    out = tmp_path / "figs"
    out.mkdir()
    sys.path.insert(0, str(ROOT / "analysis"))
    import figures  # noqa: E402

    with h5py.File(eve_map, "r") as m:
        p = Path(figures.fig_secrecy_map(m, str(out)))
    assert p.exists() and p.stat().st_size > 10_000
    assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_figures_make_every_png(files, tmp_path):
    sweep, runf = files
    out = tmp_path / "figs"
    subprocess.run([sys.executable, str(ROOT / "analysis" / "figures.py"), str(sweep), str(runf), "--out", str(out)],
                   check=True)
    want = ["asr_vs_duration.png", "asr_vs_power.png", "trajectories.png", "convergence.png",
            "montecarlo_vs_analytic.png", "joint_eve_loss_vs_eta.png"]
    for name in want:
        p = out / name
        assert p.exists() and p.stat().st_size > 10_000, name
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_robust_figure_from_a_radius_sweep_and_its_worst_point_monte_carlo(tmp_path):
    """Closed-form sweep over r plus the same sweep simulated at the per-slot worst point."""
    cf, mc = tmp_path / "robust.h5", tmp_path / "mc.h5"
    worst = tmp_path / "worst.toml"
    worst.write_text("[geometry]\neve_at_worst_point = true\n")
    common = ["--axis", "geometry.eve_uncertainty_m=0,25,50", "--scheme", "JTDORA,RJTDORA,TDPC",
              "--slots", "20", "--quiet"]
    run("sweep", *common, "--output", str(cf))
    run("sweep", str(worst), *common, "--trials", "2000", "--output", str(mc))
    with h5py.File(cf, "r") as f, h5py.File(mc, "r") as m:
        a, b = f["sweep"], m["sweep"]
        assert np.array_equal(a["asr_worst_case"][()], b["asr_worst_case"][()])
        # RJTDORA at the worst point: the signed closed form is its worst-case ASR.
        assert np.allclose(b["asr_signed_analytic"][:, 1], b["asr_worst_case"][:, 1], rtol=0, atol=1e-12)
        # |z| < 5 for 3 radii x 3 schemes: family-wise false alarm <= 9 x 5.7e-7 = 5.1e-6.
        z = (b["asr_signed_empirical"][()] - b["asr_signed_analytic"][()]) / b["asr_signed_stderr"][()]
        assert np.all(np.abs(z) < 5), z
    out = tmp_path / "fig"
    subprocess.run([sys.executable, str(ROOT / "analysis" / "figures.py"), "--robust", str(cf),
                    "--robust-mc", str(mc), "--out", str(out)], check=True)
    assert (out / "robust_eve.png").stat().st_size > 10_000
