"""The API beyond the numbers: scenarios and with_values (the dotted names of
sweep --axis), round trips, errors naming the field, panics, progress, docs."""

import json
import pickle

import numpy as np
import pytest

import uavsec
from uavsec import InputError


def test_scenario_round_trips_and_with_values_sets_fields(tmp_path):
    sc = uavsec.Scenario.paper()
    assert uavsec.Scenario.from_toml_text(sc.to_toml()) == sc
    assert pickle.loads(pickle.dumps(sc)) == sc
    p = tmp_path / "s.toml"
    p.write_text(sc.with_values({"power.p_ave_dbm": 5.0}).to_toml())
    assert uavsec.Scenario.from_toml(p) == sc.with_values({"power.p_ave_dbm": 5.0})
    v = sc.with_values({
        "power.p_ave_dbm": 5.0,
        "geometry.eve_xy_m.x": 80.0,
        "mobility.slots": 50,
        "simulation.coherence_symbols": np.int64(7),
        "bob.an_residual_db": -20.0,             # optional, absent from Table 1
        "geometry.eve_true_xy_m.y": 15.0,        # optional pair: x from eve_xy_m
    })
    t = v.to_toml()
    for line in ("p_ave_dbm = 5.0", "eve_xy_m = [80.0, 0.0]", "slots = 50", "coherence_symbols = 7",
                 "an_residual_db = -20.0", "eve_true_xy_m = [80.0, 15.0]"):
        assert line in t, line
    w = sc.with_values({"geometry.eve_uncertainty_m": 10.0, "geometry.eve_at_worst_point": True})  # a flag
    assert "eve_at_worst_point = true" in w.to_toml() and "eve_uncertainty_m = 10.0" in w.to_toml()
    assert sc.with_values({}) == sc
    assert v != sc


def test_to_dict_round_trips():
    [s] = uavsec.solve(uavsec.Scenario.paper())
    d = s.to_dict(per_slot=True)
    assert json.loads(json.dumps(d)) == d
    back = uavsec.Solution.from_dict(d)
    assert back.to_dict(per_slot=True) == d
    assert back.to_dict() == s.to_dict()
    for k in ("x", "y", "pa", "pb", "alpha"):
        assert back.schedule[k].tobytes() == s.schedule[k].tobytes()
    assert back.asr == s.asr and back.name == "JTDORA"


def field_of(call):
    with pytest.raises(InputError) as e:
        call()
    assert isinstance(e.value, ValueError)
    return e.value.field, str(e.value)


def test_bad_inputs_raise_with_the_field_named(cli, tmp_path):
    sc = uavsec.Scenario.paper()
    field, msg = field_of(lambda: sc.with_values({"power.p_ave_dbm": 100.0}))
    assert field == "power.p_ave_dbm"
    # The message is the CLI's for the same value in a scenario file.
    p = tmp_path / "bad.toml"
    p.write_text("[power]\np_ave_dbm = 100.0\n")
    code, _, err = cli("solve", p, check=False)
    assert code == 2 and err.strip() == f"uavsec: {msg}"
    assert field_of(lambda: uavsec.Scenario.from_toml(p))[0] == "power.p_ave_dbm"
    assert field_of(lambda: sc.with_values({"power.nope": 1.0}))[0] == "power.nope"
    assert field_of(lambda: sc.with_values({"geometry.eve_xy_m.z": 1.0}))[0] == "geometry.eve_xy_m.z"
    assert field_of(lambda: sc.with_values({"mobility.slots": 1.5}))[0] == "mobility.slots"
    assert field_of(lambda: sc.with_values({"power.lambda": [1]}))[0] == "power.lambda"
    assert field_of(lambda: sc.with_values({"geometry.eve_at_worst_point": "yes"}))[0] == "geometry.eve_at_worst_point"
    assert field_of(lambda: uavsec.solve(sc, schemes=("FOO",)))[0] == "schemes"
    assert field_of(lambda: uavsec.solve(sc, schemes=("TDPC", "TDPC")))[0] == "schemes"
    assert field_of(lambda: uavsec.solve(sc, threads=0))[0] == "threads"
    assert field_of(lambda: uavsec.simulate(sc, trials=0))[0] == "trials"
    assert field_of(lambda: uavsec.simulate(sc, trials=1.5))[0] == "trials"
    assert field_of(lambda: uavsec.simulate(sc, trials=10, eve="nobody"))[0] == "eve"
    assert field_of(lambda: uavsec.simulate(sc, trials=10, modulation="8psk"))[0] == "modulation"
    assert field_of(lambda: uavsec.simulate(sc, trials=10, batches=1))[0] == "batches"
    assert field_of(lambda: uavsec.simulate(sc, trials=10, progress="yes"))[0] == "progress"
    # trials and a precision target are exclusive, as --trials and --target-stderr
    assert field_of(lambda: uavsec.simulate(sc, trials=10, target_stderr=1e-3))[0] == "trials, target_stderr"
    assert field_of(lambda: uavsec.validate(sc, trials=10, target_stderr=1e-3))[0] == "trials, target_stderr"
    assert field_of(lambda: uavsec.simulate(sc, trials=10, max_trials=1e6))[0] == "max_trials, target_stderr"
    assert field_of(lambda: uavsec.simulate(sc, target_stderr=0.0))[0] == "target_stderr"
    assert field_of(lambda: uavsec.simulate(sc, target_stderr=float("nan")))[0] == "target_stderr"
    assert field_of(lambda: uavsec.simulate(sc, target_stderr="1e-3"))[0] == "target_stderr"
    assert field_of(lambda: uavsec.simulate(sc, target_stderr=1e-3, max_trials=0))[0] == "max_trials"
    [s] = uavsec.solve(sc)
    s.schedule["pa"] = s.schedule["pa"] * 100  # breaks the power budget
    assert field_of(lambda: uavsec.simulate(sc, trials=1000, schedules=[s]))[0] == "schedules"
    short = uavsec.solve(sc.with_values({"mobility.slots": 20}))
    assert field_of(lambda: uavsec.simulate(sc, trials=1000, schedules=short))[0] == "schedules"
    assert field_of(lambda: uavsec.sweep(sc, {"power.nope": [1, 2]}))[0] == "power.nope"
    assert field_of(lambda: uavsec.sweep(sc, {"power.lambda": []}))[0] == "power.lambda"
    assert field_of(lambda: uavsec.sweep(sc, {}))[0] == "axes"
    out = tmp_path / "exists.h5"
    out.write_bytes(b"")
    assert field_of(lambda: uavsec.sweep(sc, {"power.lambda": [0.5]}, output=out))[0] == "output"
    assert out.read_bytes() == b""


def test_a_rust_panic_is_a_python_exception():
    with pytest.raises(uavsec.InternalError, match="panic_for_test"):
        uavsec._uavsec.panic_for_test()
    assert issubclass(uavsec.InternalError, RuntimeError)
    # the module still works afterwards
    assert uavsec.solve(uavsec.Scenario.paper(), schemes=("ANERA",))[0].stop_reason == "fixed"


def test_progress_bar_and_callable(capsys):
    sc = uavsec.Scenario.paper()
    seen = []
    uavsec.simulate(sc, trials=2000, progress=lambda d, t: seen.append((d, t)))
    assert seen and seen[-1] == (2000 * 100, 2000 * 100)
    uavsec.simulate(sc, trials=2000, progress=True)
    assert "sym" in capsys.readouterr().err


def test_help_documents_every_argument_with_units():
    import inspect

    for f in (uavsec.solve, uavsec.simulate, uavsec.validate, uavsec.sweep):
        doc = f.__doc__
        for name in inspect.signature(f).parameters:
            assert f"{name}:" in doc or f"``{name}``" in doc, (f.__name__, name)
    doc = uavsec.simulate.__doc__
    for unit in ("bit/s/Hz", "symbols", "s)"):
        assert unit in doc
