"""uavsec from Python: the solver, link-level Monte Carlo and sweeps of the
``uavsec`` CLI, on the same study layer, so both fronts give the same bits.

Units are SI throughout, as in the CLI's JSON: positions in m, powers in W,
time in s, rates in bit/s/Hz, SINRs as plain ratios (not dB), unless a field
name says otherwise (``power.p_ave_dbm`` is in dBm).

    >>> import uavsec
    >>> sc = uavsec.Scenario.paper().with_values({"power.p_ave_dbm": 5.0})
    >>> [jt] = uavsec.solve(sc)                      # JTDORA on Table 1 at 5 dBm
    >>> ds = uavsec.simulate(sc, trials=10_000, schedules=[jt])
    >>> ds["rsec_empirical"].sel(scheme="JTDORA")    # per-slot secrecy rate

Long calls release the GIL, run on one rayon pool of ``threads`` workers
(as ``--threads``; results do not depend on it) and stop within a second of
Ctrl-C with ``KeyboardInterrupt``. Bad input raises :class:`InputError`
(a ``ValueError``) with the CLI's message and ``.field`` naming the field.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
import warnings
from typing import Any, Callable, Iterable, Mapping, Optional, Sequence, Union

import numpy as np
import xarray as xr

from . import _uavsec
from ._dataset import ALL_SLOTS_SUFFIX, mc_dataset as _mc_dataset, provenance as _provenance
from ._uavsec import InputError, InternalError, Scenario, __version__

__all__ = [
    "Scenario",
    "Solution",
    "Verdict",
    "InputError",
    "InternalError",
    "solve",
    "simulate",
    "validate",
    "sweep",
    "open_sweep",
    "PAPER_SCHEMES",
    "ALL_SLOTS_SUFFIX",
    "SCHEMES",
    "__version__",
]

PAPER_SCHEMES, SCHEMES = (tuple(n) for n in _uavsec.scheme_names())
"""The paper's five schemes (``"all"``), and every registered scheme."""

Schemes = Union[str, Sequence[str]]
Progress = Union[None, bool, Callable[[int, int], Any]]

#: Keys of the CLI's JSON that are wall-clock measurements, not results.
TIMING_KEYS = ("seconds", "symbols_per_second")

_SCHEDULE_KEYS = ("x", "y", "pa", "pb", "alpha")
_SCHEDULE_UNITS = {"x": "m", "y": "m", "pa": "W", "pb": "W", "alpha": "1"}


def _schemes_text(schemes: Schemes) -> str:
    if isinstance(schemes, str):
        return schemes
    names = list(schemes)
    for s in names:
        if not isinstance(s, str):
            raise _input_error("schemes", f"{s!r} is not a scheme name; allowed: {', '.join(SCHEMES)} or 'all'")
    return ",".join(names)


def _input_error(field: str, message: str) -> InputError:
    e = InputError(f"invalid `{field}`: {message}")
    e.field = field
    return e


def _trials(trials: Union[int, float], field: str = "trials") -> float:
    if isinstance(trials, bool) or not isinstance(trials, (int, float, np.integer, np.floating)):
        raise _input_error(field, f"{trials!r} is not a number; allowed: an integer in 1..=1e12 (e.g. 100_000, 1e5)")
    if isinstance(trials, (int, np.integer)) and not 1 <= int(trials) <= 10**12:
        raise _input_error(field, f"{trials} is out of range; allowed: an integer in 1..=1e12")
    return float(trials)


def _amount(trials: Optional[Union[int, float]], target_stderr: Optional[float], max_trials: Optional[Union[int, float]]) -> tuple:
    """The (trials, target_stderr, max_trials) of a Monte-Carlo call, type-checked
    (the ranges and the exclusivity are checked natively, as the CLI does)."""
    t = None if trials is None else _trials(trials)
    m = None if max_trials is None else _trials(max_trials, "max_trials")
    if target_stderr is not None and (
        isinstance(target_stderr, bool) or not isinstance(target_stderr, (int, float, np.integer, np.floating))
    ):
        raise _input_error("target_stderr", f"{target_stderr!r} is not a number; allowed: a finite number in (0, 100]")
    x = None if target_stderr is None else float(target_stderr)
    return t, x, m


class _Bar:
    """A tqdm bar driven by the native progress hook ``(done, total)``."""

    def __init__(self, unit: str, desc: str):
        self.unit, self.desc, self.bar = unit, desc, None

    def __call__(self, done: int, total: int) -> None:
        if self.bar is None and total > 0:
            from tqdm.auto import tqdm

            self.bar = tqdm(total=total, unit=self.unit, desc=self.desc, unit_scale=self.unit == "sym")
        if self.bar is not None and done > self.bar.n:
            self.bar.update(done - self.bar.n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _hook(progress: Progress, unit: str, desc: str):
    if progress is None or progress is False:
        return None, None
    if progress is True:
        bar = _Bar(unit, desc)
        return bar, bar
    if callable(progress):
        return progress, None
    raise _input_error("progress", f"{progress!r}; allowed: None, True, False or a callable(done, total)")


def _notes(notes: Iterable[str]) -> None:
    for n in notes:
        warnings.warn(f"uavsec: note: {n}", stacklevel=3)


class Solution:
    """One scheme's solve, as ``uavsec solve --json`` reports it.

    Attributes: ``name`` (scheme), ``asr`` (average secrecy rate against
    ``eve_model``, bit/s/Hz), ``asr_ideal`` (against the paper's Eve,
    bit/s/Hz), ``asr_worst_case`` and ``eve_uncertainty_m`` (m; only when the
    scenario has an uncertainty disk), ``iterations``, ``stop_reason``,
    ``seconds`` (wall clock, s), ``rejected_steps``, ``trajectory_*`` and
    ``power_failures`` (counts), ``restarts``, ``eve_model``; with
    ``fbl.blocklength`` also ``ast`` (average secrecy throughput, bit/s/Hz),
    ``ail`` (mean leakage, 1), ``bler_bob`` (1), ``silent_slots`` and
    ``fbl_per_slot`` -- every scalar of the CLI's JSON object under its name; ``history`` (ASR after each BCD
    iteration, bit/s/Hz, numpy array) and ``schedule``: a dict of numpy
    arrays, one value per slot, ``x``, ``y`` (UAV position, m), ``pa``,
    ``pb`` (Alice's and Bob's power, W), ``alpha`` (share of Alice's power on
    information, 1). Edit the arrays and pass the solution to
    :func:`simulate` as ``schedules`` to simulate the edited schedule.
    """

    def __init__(self, obj: Mapping[str, Any], schedule: Mapping[str, Any]):
        obj = dict(obj)
        obj.pop("schedule", None)
        # With fbl.blocklength: the per-slot short-packet rows (--per-slot's).
        self.fbl_per_slot = obj.pop("fbl_per_slot", None)
        self._keys = list(obj)
        for k, v in obj.items():
            setattr(self, k, np.asarray(v, dtype=np.float64) if k == "history" else v)
        self.schedule = {k: np.array(schedule[k], dtype=np.float64) for k in _SCHEDULE_KEYS}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "Solution":
        """A solution from :meth:`to_dict` ``(per_slot=True)`` or the CLI's
        ``solve --json --per-slot`` object of one scheme."""
        if "schedule" not in d:
            raise _input_error("schedule", "the dict has no schedule; allowed: to_dict(per_slot=True) or `solve --json --per-slot`")
        return cls(d, d["schedule"])

    def to_dict(self, per_slot: bool = False) -> dict:
        """The CLI's JSON object of this scheme: ``uavsec solve --json``'s
        (with ``per_slot=True``, ``--per-slot``'s: the schedule as lists)."""
        out = {}
        for k in self._keys:
            v = getattr(self, k)
            out[k] = v.tolist() if isinstance(v, np.ndarray) else v
        if per_slot:
            out["schedule"] = {k: np.asarray(self.schedule[k], dtype=np.float64).tolist() for k in _SCHEDULE_KEYS}
            if self.fbl_per_slot is not None:
                out["fbl_per_slot"] = self.fbl_per_slot
        return out

    def _given(self) -> tuple:
        s = self.schedule
        return (self.name,) + tuple(np.ascontiguousarray(s[k], dtype=np.float64).tolist() for k in _SCHEDULE_KEYS)

    def __repr__(self) -> str:
        return f"Solution({self.name}, asr={self.asr:.6f} bit/s/Hz, stop_reason={self.stop_reason!r}, iterations={self.iterations})"


def solve(
    scenario: Scenario,
    schemes: Schemes = ("JTDORA",),
    threads: Optional[int] = None,
    progress: Progress = None,
) -> list:
    """Solve the BCD/SCA design of each scheme, as ``uavsec solve``.

    Arguments:
        scenario: the :class:`Scenario` (e.g. ``Scenario.paper()``).
        schemes: scheme names (``"JTDORA"``, ``"ANOPC"``, ``"ANTD"``,
            ``"ANERA"``, ``"TDPC"``, ``"RJTDORA"``, ``"RTDPC"``, ``"FJTDORA"``
            -- the short-packet design, which needs ``fbl.blocklength``) or
            ``"all"`` (the paper's five); each at most once.
        threads: worker threads of the one rayon pool, 1..=1024 (None: one
            per core); results do not depend on it.
        progress: True for a tqdm bar (schemes solved), or a callable
            ``(done, total)``; None or False for none.

    Returns: a list of :class:`Solution`, one per scheme, in order. Their
    ``to_dict()`` equals the objects of ``uavsec solve --scheme ... --json``
    (rates in bit/s/Hz, positions in m, powers in W, times in s).
    """
    hook, bar = _hook(progress, "scheme", "solve")
    try:
        text, arrays, notes = _uavsec.solve(scenario, _schemes_text(schemes), threads, hook)
    finally:
        if bar is not None:
            bar.close()
    _notes(notes)
    return [Solution(o, a) for o, a in zip(json.loads(text)["schemes"], arrays)]


def _given(schedules: Optional[Sequence[Solution]], schemes: Schemes):
    if schedules is None:
        return None, _schemes_text(schemes)
    sols = list(schedules)
    for s in sols:
        if not isinstance(s, Solution):
            raise _input_error("schedules", f"{type(s).__name__} is not a Solution; allowed: Solutions from uavsec.solve")
    given = [s._given() for s in sols]
    if not isinstance(schemes, str) and tuple(schemes) == ("JTDORA",):
        # The default: simulate the given schedules' schemes.
        return given, ",".join(g[0] for g in given)
    return given, _schemes_text(schemes)


def simulate(
    scenario: Scenario,
    trials: Optional[Union[int, float]] = None,
    schemes: Schemes = ("JTDORA",),
    schedules: Optional[Sequence[Solution]] = None,
    eve: str = "both",
    modulation: str = "gaussian",
    threads: Optional[int] = None,
    progress: Progress = None,
    batches: Optional[int] = None,
    target_stderr: Optional[float] = None,
    max_trials: Optional[Union[int, float]] = None,
) -> xr.Dataset:
    """Solve (or take ``schedules``) and run the link-level Monte Carlo, as
    ``uavsec simulate --json --per-slot``.

    Arguments:
        scenario: the :class:`Scenario`; its ``simulation.seed`` seeds every
            random stream (same seed: the same bits for any ``threads``).
        trials: symbols simulated per slot, an integer in 1..=1e12
            (``10_000``, ``1e5``); None: the scenario's
            ``simulation.target_stderr`` if set, else 100 000. Exclusive with
            ``target_stderr``.
        target_stderr: a precision target instead of a trial count: per
            scheme, symbols are added by the CLI's two-stage rule (a pilot,
            then one main sample sized from it) until the standard error of
            the signed ASR is at most this (``--target-stderr``;
            docs/statistics.md); the rounds, symbols used and the stderr
            reached are in the result.
        max_trials: with ``target_stderr``, the most symbols per slot
            (``--max-trials``; None: 1e7).
        schemes: scheme names or ``"all"``; with ``schedules`` (default
            here) the schemes of the given solutions.
        schedules: :class:`Solution` objects (from :func:`solve`, possibly
            edited) to simulate instead of solving; each must fit the
            scenario (slots, constraints C1-C8 of its scheme's budget).
        eve: eavesdropper receivers: ``"baseline"`` (the paper's), ``"joint"``
            (phase I + II) or ``"both"``.
        modulation: ``"gaussian"`` (the closed forms' input), ``"qpsk"``,
            ``"16qam"``.
        threads: worker threads of the one rayon pool, 1..=1024 (None: one
            per core); results do not depend on it.
        progress: True for a tqdm bar (symbols), a callable ``(done,
            total)``, or None/False for none.
        batches: batches per slot for the batch-means standard errors
            (>= 2; None: the CLI's default, 50).

    Returns: an ``xarray.Dataset`` with dims ``scheme`` and ``slot``: every
    per-scheme value of the CLI's JSON (``asr_analytic``,
    ``asr_empirical``, ... in bit/s/Hz; ``symbols``; ``seconds`` in s) on
    ``scheme`` and every per-slot column (``gamma_b_empirical`` (ratio),
    ``rsec_empirical`` (bit/s/Hz), ...) on ``(scheme, slot)``, under the
    CLI's names, each with ``units`` and ``long_name`` (a per-scheme value
    whose name is also a per-slot column's, such as ``symbols``, gets the
    suffix ``_all_slots``; a dict-valued column such as ``lsq_b`` is one
    variable per entry, ``lsq_b.sss``); the run's settings
    (trials, seed, batches, modulation, eve, impairments) and provenance
    (version, scenario TOML) in ``attrs``. Absent values (JSON null) are NaN.
    """
    given, names = _given(schedules, schemes)
    hook, bar = _hook(progress, "sym", "simulate")
    try:
        t, x, m = _amount(trials, target_stderr, max_trials)
        text, notes = _uavsec.simulate(
            scenario, t, names, given, eve, modulation, batches, threads, hook, target_stderr=x, max_trials=m
        )
    finally:
        if bar is not None:
            bar.close()
    _notes(notes)
    return _mc_dataset(json.loads(text), extra_attrs=_provenance(scenario, threads))


class Verdict:
    """The verdict of :func:`validate` on the closed forms of gamma_B and gamma_E.

    Attributes: ``passed`` (bool: every scheme passes), ``tests`` (number of
    tests over all schemes), ``smallest_p`` (smallest p-value of the run),
    ``level`` (the per-test level of the scheme with the smallest p; that
    scheme passes iff ``smallest_p >= level``), ``false_alarm_probability``
    (the run's family-wise bound, 1e-3), ``schemes`` (name -> the CLI's
    per-scheme ``validation`` dict), ``per_slot`` (an ``xarray.Dataset``
    with dims ``scheme``, ``slot``: the validation run's per-slot Monte Carlo
    under the CLI's column names), and :meth:`to_dict` (the CLI's
    ``validate --json`` object).
    """

    def __init__(self, obj: dict, per_slot: xr.Dataset):
        self._obj = obj
        self.passed = bool(obj["pass"])
        rule = obj["decision_rule"]
        self.tests = int(rule["tests"])
        self.false_alarm_probability = float(rule["family_false_alarm_probability"])
        self.schemes = {s["name"]: s["validation"] for s in obj["schemes"]}
        worst = min(self.schemes.values(), key=lambda v: v["min_p_value"] / v["rule"]["per_test_alpha"])
        self.smallest_p = min(v["min_p_value"] for v in self.schemes.values())
        self.level = float(worst["rule"]["per_test_alpha"])
        self.per_slot = per_slot

    def to_dict(self) -> dict:
        """The CLI's ``uavsec validate --json`` object."""
        return json.loads(json.dumps(self._obj))

    def __bool__(self) -> bool:
        return self.passed

    def __repr__(self) -> str:
        return f"Verdict(passed={self.passed}, tests={self.tests}, smallest_p={self.smallest_p:.3g}, level={self.level:.3g})"


def validate(
    scenario: Scenario,
    trials: Optional[Union[int, float]] = None,
    schemes: Schemes = ("JTDORA",),
    schedules: Optional[Sequence[Solution]] = None,
    eve: str = "both",
    modulation: str = "gaussian",
    threads: Optional[int] = None,
    progress: Progress = None,
    batches: Optional[int] = None,
    target_stderr: Optional[float] = None,
    max_trials: Optional[Union[int, float]] = None,
) -> Verdict:
    """Judge the closed forms of gamma_B (eq. 9) and gamma_E (eq. 10) against
    the Monte Carlo, as ``uavsec validate --json``: an exact test per slot
    plus a pooled z per quantity, Bonferroni over all tests, so a run with
    correct closed forms fails with probability <= 1e-3.

    Arguments:
        scenario: the :class:`Scenario`; its ``simulation.seed`` seeds the
            random streams.
        trials: symbols simulated per slot, an integer in 1..=1e12
            (``10_000``, ``1e5``); None: the scenario's
            ``simulation.target_stderr`` if set, else 100 000. Exclusive with
            ``target_stderr``.
        target_stderr: a precision target instead of a trial count: per
            scheme, symbols are added by the CLI's two-stage rule (a pilot,
            then one main sample sized from it) until the standard error of
            the signed ASR is at most this (``--target-stderr``;
            docs/statistics.md); the rounds, symbols used and the stderr
            reached are in the result.
        max_trials: with ``target_stderr``, the most symbols per slot
            (``--max-trials``; None: 1e7).
        schemes: scheme names or ``"all"``; with ``schedules`` (default
            here) the schemes of the given solutions.
        schedules: :class:`Solution` objects to judge instead of solving.
        eve: accepted for symmetry with :func:`simulate`; validation
            simulates the paper's Eve only (``"baseline"``).
        modulation: ``"gaussian"``, ``"qpsk"`` or ``"16qam"`` symbols.
        threads: worker threads of the one rayon pool, 1..=1024 (None: one
            per core); results do not depend on it.
        progress: True for a tqdm bar (symbols), a callable ``(done,
            total)``, or None/False for none.
        batches: batches per slot (>= 2; None: 50, the CLI's default).

    Returns: a :class:`Verdict` (``passed``, ``tests``, ``smallest_p``,
    ``level``, ``per_slot`` Dataset).
    """
    given, names = _given(schedules, schemes)
    hook, bar = _hook(progress, "sym", "validate")
    try:
        t, x, m = _amount(trials, target_stderr, max_trials)
        text, slots, notes = _uavsec.validate(
            scenario, t, names, given, eve, modulation, batches, threads, hook, target_stderr=x, max_trials=m
        )
    finally:
        if bar is not None:
            bar.close()
    _notes(notes)
    obj = json.loads(text)
    per_slot = _mc_dataset({"schemes": json.loads(slots)}, extra_attrs=_provenance(scenario, threads))
    return Verdict(obj, per_slot)


def _axis_text(field: str, values: Any) -> str:
    if isinstance(values, str):
        return values  # the CLI's spec: start:stop:step or v1,v2,...
    arr = np.asarray(values)
    if arr.ndim == 0:
        arr = arr.reshape(1)
    if arr.ndim != 1 or arr.size == 0:
        raise _input_error(field, f"has {arr.size} values of shape {arr.shape}; allowed: a non-empty 1-D sequence of numbers")
    if arr.dtype.kind not in "iuf":
        raise _input_error(field, f"has values of dtype {arr.dtype}; allowed: numbers")
    return ",".join(repr(float(v)) for v in arr)


def sweep(
    scenario: Scenario,
    axes: Mapping[str, Any],
    schemes: Schemes = ("JTDORA",),
    trials: Optional[Union[int, float]] = None,
    threads: Optional[int] = None,
    progress: Progress = None,
    output: Optional[Union[str, os.PathLike]] = None,
) -> xr.Dataset:
    """A grid over scenario fields, every scheme solved (and with ``trials``
    simulated) at every point, as ``uavsec sweep --axis ... --output F.h5``.

    Arguments:
        scenario: the base :class:`Scenario`.
        axes: ``{dotted field: values}`` in grid order, e.g.
            ``{"geometry.eve_xy_m.x": numpy.arange(-200, 201, 10)}`` (the
            field's unit: m here; dBm for ``power.p_ave_dbm``): any numeric
            scenario field, by the names of ``sweep --axis``; values a 1-D
            sequence of numbers, or the CLI's text ``"start:stop:step"`` /
            ``"v1,v2,..."``.
        schemes: scheme names or ``"all"``.
        trials: symbols per slot to simulate at each point (None: solve only).
        threads: worker threads of the one rayon pool, 1..=1024 (None: one
            per core); results do not depend on it.
        progress: True for a tqdm bar (grid points), a callable ``(done,
            total)``, or None/False for none.
        output: keep the sweep file at this path (created exclusively; it
            can be continued with ``uavsec sweep --resume``); None: a
            temporary file, removed.

    Returns: the sweep as ``xarray.Dataset``, equal to
    :func:`open_sweep` of the CLI's file for the same sweep (data arrays bit
    for bit, wall-clock ``solve_seconds`` aside).
    """
    if not isinstance(axes, Mapping):
        raise _input_error("axes", f"{type(axes).__name__}; allowed: a dict {{field: values}}")
    ax = [(str(f), _axis_text(str(f), v)) for f, v in axes.items()]
    t = None if trials is None else _trials(trials)
    hook, bar = _hook(progress, "point", "sweep")
    tmp = None
    try:
        if output is None:
            tmp = tempfile.mkdtemp(prefix="uavsec-sweep-")
            path = os.path.join(tmp, "sweep.h5")
        else:
            path = os.fspath(output)
        _uavsec.sweep(scenario, ax, _schemes_text(schemes), path, t, threads, hook)
        return open_sweep(path)
    finally:
        if bar is not None:
            bar.close()
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)


def open_sweep(path: Union[str, os.PathLike]) -> xr.Dataset:
    """The sweep file at ``path`` (``uavsec sweep --output`` or
    :func:`sweep`'s ``output``) as an ``xarray.Dataset``, loaded into memory
    (the file is closed): its ``/sweep`` group, one dimension per axis (the
    axis values as coordinates, in their fields' units), ``scheme`` and
    ``slot``; units in each variable's ``attrs`` (docs/hdf5-layout.md)."""
    with xr.open_dataset(os.fspath(path), group="sweep", engine="h5netcdf") as ds:
        return ds.load()
