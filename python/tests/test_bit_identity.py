"""The Python numbers equal the CLI's JSON bit for bit (wall-clock timings
aside): solve --scheme all, simulate --trials 1e4 --scheme all, validate, a
2 x 3 sweep with --trials against xarray.open_dataset of the CLI's file, and
a 4-thread run against a 1-thread one."""

import math
import struct

import numpy as np
import pytest
import xarray as xr

import uavsec

TIMING = set(uavsec.TIMING_KEYS)


def same_bits(a, b) -> bool:
    """Equal as IEEE doubles (NaN only as JSON null's stand-in), or equal otherwise."""
    if a is None or b is None:
        other = b if a is None else a
        return other is None or (isinstance(other, float) and math.isnan(other))
    if isinstance(a, bool) or isinstance(b, bool) or isinstance(a, str) or isinstance(b, str):
        return a == b
    if isinstance(a, int) and isinstance(b, int):
        return a == b
    return struct.pack("<d", float(a)) == struct.pack("<d", float(b))


def strip_timing(d: dict) -> dict:
    return {k: v for k, v in d.items() if k not in TIMING}


def test_solve_all_equals_cli_json(cli_json):
    sc = uavsec.Scenario.paper()
    sols = uavsec.solve(sc, schemes="all")
    ref = cli_json("solve", "--scheme", "all")["schemes"]
    assert [s.name for s in sols] == [r["name"] for r in ref] == list(uavsec.PAPER_SCHEMES)
    for s, r in zip(sols, ref):
        assert strip_timing(s.to_dict()) == strip_timing(r)
        for k, v in strip_timing(r).items():
            if isinstance(v, float):
                assert same_bits(getattr(s, k), v), (s.name, k)
        assert np.array_equal(s.history, np.array(r["history"]))
    ref_slots = cli_json("solve", "--scheme", "all", "--per-slot")["schemes"]
    for s, r in zip(sols, ref_slots):
        assert strip_timing(s.to_dict(per_slot=True)) == strip_timing(r)
        for k in ("x", "y", "pa", "pb", "alpha"):
            assert s.schedule[k].dtype == np.float64
            assert s.schedule[k].tobytes() == np.array(r["schedule"][k], dtype=np.float64).tobytes()


def check_dataset_equals_json(ds: xr.Dataset, obj: dict):
    for k in ("trials", "seed", "batches", "modulation", "eve", "duration_s", "slots", "impairments_text", "design_note"):
        # JSON null (a precision-target run's trials) is the attribute "null"
        assert ds.attrs[k] == ("null" if obj[k] is None else obj[k]), k
    assert list(ds["scheme"].values) == [s["name"] for s in obj["schemes"]]
    for s in obj["schemes"]:
        row = ds.sel(scheme=s["name"])
        for k, v in s.items():
            if k in TIMING or k in ("name", "per_slot"):
                continue
            if k == "precision":  # one variable per entry, precision.<entry>
                for e, w in v.items():
                    assert same_bits(row[f"precision.{e}"].item(), w), (s["name"], e)
                continue
            name = k if k not in s["per_slot"][0] else k + uavsec.ALL_SLOTS_SUFFIX
            assert row[name].dims == (), (s["name"], name)
            assert same_bits(row[name].item(), v), (s["name"], k, row[name].item(), v)
        assert [r["slot"] for r in s["per_slot"]] == list(ds["slot"].values)
        for k, v0 in s["per_slot"][0].items():
            if k == "slot":
                continue
            subs = list(v0) if isinstance(v0, dict) else [None]
            for e in subs:
                name = k if e is None else f"{k}.{e}"
                assert row[name].dims == ("slot",), name
                col = row[name].values
                for n, r in enumerate(s["per_slot"]):
                    want = r[k] if e is None else r[k][e]
                    assert same_bits(col[n].item(), want), (s["name"], name, n)


def test_simulate_all_equals_cli_json(cli_json):
    sc = uavsec.Scenario.paper()
    ds = uavsec.simulate(sc, trials=1e4, schemes="all")
    obj = cli_json("simulate", "--trials", "1e4", "--scheme", "all", "--per-slot")
    assert dict(ds.sizes) == {"scheme": 5, "slot": 100}
    check_dataset_equals_json(ds, obj)
    assert ds["rsec_empirical"].attrs["units"] == "bit/s/Hz"
    assert "uavsec_version" in ds.attrs and "scenario_toml" in ds.attrs


def test_simulate_to_a_target_stderr_equals_cli_json(cli_json):
    sc = uavsec.Scenario.paper()
    ds = uavsec.simulate(sc, target_stderr=4e-3, schemes=("JTDORA", "TDPC"), eve="baseline")
    obj = cli_json("simulate", "--target-stderr", "4e-3", "--scheme", "JTDORA,TDPC", "--eve", "baseline", "--per-slot")
    check_dataset_equals_json(ds, obj)
    assert obj["trials"] is None and obj["target_stderr"] == 4e-3
    assert list(ds["precision.rounds"].values) == [2, 2]
    reached = ds["precision.reached"].values
    assert all(reached == (ds["precision.stderr"].values <= 4e-3))
    assert ds["precision.stderr"].attrs["units"] == "bit/s/Hz"
    v = uavsec.validate(sc, target_stderr=4e-3, max_trials=2e6, schemes=("JTDORA",))
    assert v.to_dict() == cli_json("validate", "--target-stderr", "4e-3", "--max-trials", "2e6", "--scheme", "JTDORA")


def test_simulate_given_schedules_equal_solved_ones(cli_json):
    sc = uavsec.Scenario.paper().with_values({"power.p_ave_dbm": 5.0})
    sols = uavsec.solve(sc, schemes=("JTDORA", "TDPC"))
    a = uavsec.simulate(sc, trials=5000, schedules=sols, eve="baseline")
    b = uavsec.simulate(sc, trials=5000, schemes=("JTDORA", "TDPC"), eve="baseline")
    xr.testing.assert_identical(a.drop_vars(list(TIMING & set(a.data_vars))), b.drop_vars(list(TIMING & set(b.data_vars))))


def test_validate_equals_cli_json(cli_json):
    sc = uavsec.Scenario.paper()
    v = uavsec.validate(sc, trials=1e4, schemes=("JTDORA", "ANERA"))
    obj = cli_json("validate", "--trials", "1e4", "--scheme", "JTDORA,ANERA")
    assert v.to_dict() == obj
    assert v.passed is obj["pass"]
    assert v.tests == obj["decision_rule"]["tests"]
    assert v.smallest_p == min(s["validation"]["min_p_value"] for s in obj["schemes"])
    assert dict(v.per_slot.sizes) == {"scheme": 2, "slot": 100}


def drop_timing(ds: xr.Dataset) -> xr.Dataset:
    return ds.drop_vars([k for k in ds.data_vars if "seconds" in k])


def test_sweep_2x3_with_trials_equals_cli_file(cli, tmp_path):
    sc = uavsec.Scenario.paper()
    path = tmp_path / "cli.h5"
    cli("sweep", "--axis", "geometry.eve_xy_m.x=60,100", "--axis", "power.p_ave_dbm=-5:5:5",
        "--scheme", "JTDORA,TDPC", "--trials", "2e3", "--quiet", "--output", path)
    py = uavsec.sweep(sc, {"geometry.eve_xy_m.x": np.array([60.0, 100.0]), "power.p_ave_dbm": "-5:5:5"},
                      schemes=("JTDORA", "TDPC"), trials=2e3)
    with xr.open_dataset(path, group="sweep", engine="h5netcdf") as ref:
        ref = ref.load()
    assert py.sizes == ref.sizes
    assert set(py.data_vars) == set(ref.data_vars)
    xr.testing.assert_equal(drop_timing(py), drop_timing(ref))
    for k in drop_timing(ref).variables:
        assert py[k].attrs.keys() == ref[k].attrs.keys(), k
        if py[k].dtype != object:
            assert py[k].values.tobytes() == ref[k].values.tobytes(), k
        else:
            assert py[k].values.tolist() == ref[k].values.tolist(), k
    # the same values as a numpy array and as the CLI's spec
    py2 = uavsec.sweep(sc, {"geometry.eve_xy_m.x": "60,100", "power.p_ave_dbm": [-5, 0, 5]},
                       schemes=("JTDORA", "TDPC"), trials=2e3, output=tmp_path / "py.h5")
    xr.testing.assert_equal(drop_timing(py2), drop_timing(ref))
    xr.testing.assert_equal(drop_timing(uavsec.open_sweep(tmp_path / "py.h5")), drop_timing(ref))


def test_threads_do_not_change_the_dataset():
    sc = uavsec.Scenario.paper()
    one = uavsec.simulate(sc, trials=2e4, schemes=("JTDORA", "ANTD"), threads=1)
    four = uavsec.simulate(sc, trials=2e4, schemes=("JTDORA", "ANTD"), threads=4)
    drop = lambda d: d.drop_vars([k for k in TIMING if k in d.data_vars])  # noqa: E731
    xr.testing.assert_equal(drop(one), drop(four))
    for k in drop(one).data_vars:
        assert one[k].values.tobytes() == four[k].values.tobytes(), k
    s1 = uavsec.sweep(sc, {"power.lambda": [0.3, 0.7]}, trials=1e3, threads=1)
    s4 = uavsec.sweep(sc, {"power.lambda": [0.3, 0.7]}, trials=1e3, threads=4)
    xr.testing.assert_equal(drop_timing(s1), drop_timing(s4))


def test_short_packet_solve_equals_cli_json(cli_json):
    """With fbl.blocklength (set by the sweep-axis name) the solutions carry the
    CLI's short-packet keys (ast, ail, bler_bob, silent_slots) and FJTDORA runs."""
    sc = uavsec.Scenario.paper().with_values({"fbl.blocklength": 200})
    sols = uavsec.solve(sc, schemes=("JTDORA", "FJTDORA"))
    ref = cli_json("solve", "--scheme", "JTDORA,FJTDORA", "--blocklength", "200")["schemes"]
    ref_slots = cli_json("solve", "--scheme", "JTDORA,FJTDORA", "--blocklength", "200", "--per-slot")["schemes"]
    for s, r, rs in zip(sols, ref, ref_slots):
        assert strip_timing(s.to_dict()) == strip_timing(r)
        assert strip_timing(s.to_dict(per_slot=True)) == strip_timing(rs)
        assert same_bits(s.ast, r["ast"]) and s.silent_slots == r["silent_slots"]
    assert sols[1].ast > sols[0].ast
