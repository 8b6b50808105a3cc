"""The CLI's Monte-Carlo JSON objects as xarray Datasets (dims ``scheme``, ``slot``)."""

from __future__ import annotations

import json
from typing import Any, Mapping, Optional

import numpy as np
import xarray as xr

from . import _uavsec

#: Suffix of a per-scheme value whose CLI name is also a per-slot column's
#: (``symbols``, ``secrecy_outage_empirical``, ...): ``symbols_all_slots``.
ALL_SLOTS_SUFFIX = "_all_slots"


def _value_array(values: list) -> np.ndarray:
    if all(isinstance(v, bool) for v in values):
        return np.array(values, dtype=bool)
    if all(isinstance(v, int) and not isinstance(v, bool) for v in values):
        return np.array(values, dtype=np.int64)
    if all(isinstance(v, str) for v in values):
        return np.array(values, dtype=object)
    return np.array([np.nan if v is None else v for v in values], dtype=np.float64)


def _column(row: Mapping[str, Any], name: str) -> Any:
    """The value of column ``name`` in a per-slot row (``k.entry`` inside a dict)."""
    if name in row:
        return row[name]
    k, _, e = name.partition(".")
    v = row.get(k)
    return v.get(e) if isinstance(v, dict) else None


def _attrs_of(name: str, units: Mapping[str, tuple]) -> dict:
    if name in units:
        unit, meaning = units[name]
        return {"units": unit, "long_name": meaning}
    return {}


# Units and meanings of the entries of a precision-target run's ``precision``
# object (sim::report::Precision; docs/statistics.md, precision target).
PRECISION_ENTRIES = {
    "target_stderr": ("bit/s/Hz", "requested standard error of the signed ASR"),
    "max_trials": ("symbols", "most symbols per slot allowed, pilot and main"),
    "rounds": ("1", "rounds run: the pilot and the main sample"),
    "pilot_trials": ("symbols", "symbols per slot of the pilot"),
    "pilot_stderr": ("bit/s/Hz", "the pilot's standard error of the signed ASR (sizes the main sample only)"),
    "pilot_dof": ("1", "degrees of freedom of the pilot's standard error"),
    "main_trials": ("symbols", "symbols per slot of the main sample"),
    "symbols": ("symbols", "symbols simulated in total over the slots, pilot and main"),
    "stderr": ("bit/s/Hz", "standard error reached: the main sample's, that of the reported estimate"),
    "capped": ("1", "the main sample was cut to max_trials - pilot_trials"),
    "reached": ("1", "stderr <= target_stderr"),
    "verdict": ("", "reached, or target not reached and why"),
}


def _precision_variables(schemes: list) -> dict:
    """A precision-target run's per-scheme ``precision`` object (the CLI's
    JSON: rounds, symbols, the stderr reached, the verdict, ...) as one
    variable per entry on ``scheme``, named ``precision.<entry>``; none for a
    fixed-trials run."""
    entries = []
    for s in schemes:
        for e in (s.get("precision") or {}):
            if e not in entries:
                entries.append(e)
    out = {}
    for e in entries:
        values = [(s.get("precision") or {}).get(e) for s in schemes]
        if all(isinstance(v, str) or v is None for v in values):
            arr = np.array(["" if v is None else v for v in values], dtype=object)
        elif all(isinstance(v, bool) for v in values):
            arr = np.array(values, dtype=bool)
        else:
            arr = _value_array([None if isinstance(v, (dict, list)) else v for v in values])
        unit, meaning = PRECISION_ENTRIES.get(e, ("", ""))
        out[f"precision.{e}"] = xr.Variable(("scheme",), arr, {"units": unit, "long_name": meaning})
    return out


def mc_dataset(obj: Mapping[str, Any], per_slot_key: str = "per_slot", extra_attrs: Optional[dict] = None) -> xr.Dataset:
    """The CLI's Monte-Carlo JSON object as a Dataset (dims ``scheme``, ``slot``)."""
    units = _uavsec.metric_units()
    schemes = obj["schemes"]
    names = [s["name"] for s in schemes]
    scalar_keys, slot_keys = [], []
    for s in schemes:
        for k, v in s.items():
            if k in ("name", per_slot_key) or isinstance(v, (dict, list)):
                continue
            if k not in scalar_keys:
                scalar_keys.append(k)
        for row in s.get(per_slot_key) or []:
            for k, v in row.items():
                # a dict-valued column (lsq_b: its sums) as one column per entry, k.entry
                cols = [f"{k}.{e}" for e in v] if isinstance(v, dict) else [k]
                for n in cols:
                    if n not in slot_keys:
                        slot_keys.append(n)
    nslots = max((len(s.get(per_slot_key) or []) for s in schemes), default=0)
    slot = np.arange(nslots)
    if "slot" in slot_keys:  # the slot index: the coordinate, not a variable
        slot_keys.remove("slot")
        for s in schemes:
            assert [r["slot"] for r in s[per_slot_key]] == list(range(len(s[per_slot_key])))
    data = {}
    for k in scalar_keys:
        attrs = _attrs_of(k, units)
        name = k
        if k in slot_keys:  # a per-scheme summary named as a per-slot column
            name = k + ALL_SLOTS_SUFFIX
            attrs["cli_name"] = k
        data[name] = xr.Variable(("scheme",), _value_array([s.get(k) for s in schemes]), attrs)
    data.update(_precision_variables(schemes))
    for k in slot_keys:
        rows = [[_column(r, k) for r in s[per_slot_key]] + [None] * (nslots - len(s[per_slot_key])) for s in schemes]
        flat = [v for row in rows for v in row]
        arr = _value_array(flat).reshape(len(schemes), nslots)
        data[k] = xr.Variable(("scheme", "slot"), arr, _attrs_of(k, units))
    attrs = {}
    for k, v in obj.items():
        if k == "schemes":
            continue
        attrs[k] = json.dumps(v) if isinstance(v, (dict, list)) or v is None else v
    attrs.update(extra_attrs or {})
    ds = xr.Dataset(data, coords={"scheme": names, "slot": slot}, attrs=attrs)
    ds["slot"].attrs["long_name"] = "slot index n (0-based)"
    return ds


def provenance(scenario: Any, threads: Optional[int]) -> dict:
    return {
        "uavsec_version": _uavsec.__version__,
        "created_by": "uavsec Python bindings",
        "threads": 0 if threads is None else threads,
        "scenario_toml": scenario.to_toml(),
        "units_note": "SI units: m, W, s; rates in bit/s/Hz; SINRs as ratios",
    }
