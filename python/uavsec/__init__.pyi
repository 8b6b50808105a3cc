"""Type stubs of the uavsec package (the API of issue 21)."""

import os
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt
import xarray as xr

from ._uavsec import InputError as InputError
from ._uavsec import InternalError as InternalError
from ._uavsec import Scenario as Scenario
from ._uavsec import __version__ as __version__

PAPER_SCHEMES: Tuple[str, ...]
SCHEMES: Tuple[str, ...]
TIMING_KEYS: Tuple[str, ...]
ALL_SLOTS_SUFFIX: str

Schemes = Union[str, Sequence[str]]
Progress = Union[None, bool, Callable[[int, int], Any]]

class Solution:
    name: str
    eve_model: str
    asr: float
    asr_ideal: float
    iterations: int
    stop_reason: str
    seconds: float
    rejected_steps: int
    trajectory_almost_solved: int
    trajectory_failures: int
    trajectory_fallbacks: int
    power_failures: int
    restarts: int
    asr_worst_case: float
    eve_uncertainty_m: float
    ast: float
    ail: Optional[float]
    bler_bob: Optional[float]
    silent_slots: int
    fbl_per_slot: Optional[list]
    history: npt.NDArray[np.float64]
    schedule: Dict[str, npt.NDArray[np.float64]]
    def __init__(self, obj: Mapping[str, Any], schedule: Mapping[str, Any]) -> None: ...
    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Solution: ...
    def to_dict(self, per_slot: bool = False) -> dict: ...

class Verdict:
    passed: bool
    tests: int
    smallest_p: float
    level: float
    false_alarm_probability: float
    schemes: Dict[str, dict]
    per_slot: xr.Dataset
    def to_dict(self) -> dict: ...
    def __bool__(self) -> bool: ...

def solve(
    scenario: Scenario, schemes: Schemes = ..., threads: Optional[int] = None, progress: Progress = None
) -> List[Solution]: ...
def simulate(
    scenario: Scenario,
    trials: Optional[Union[int, float]] = None,
    schemes: Schemes = ...,
    schedules: Optional[Sequence[Solution]] = None,
    eve: str = "both",
    modulation: str = "gaussian",
    threads: Optional[int] = None,
    progress: Progress = None,
    batches: Optional[int] = None,
    target_stderr: Optional[float] = None,
    max_trials: Optional[Union[int, float]] = None,
) -> xr.Dataset: ...
def validate(
    scenario: Scenario,
    trials: Optional[Union[int, float]] = None,
    schemes: Schemes = ...,
    schedules: Optional[Sequence[Solution]] = None,
    eve: str = "both",
    modulation: str = "gaussian",
    threads: Optional[int] = None,
    progress: Progress = None,
    batches: Optional[int] = None,
    target_stderr: Optional[float] = None,
    max_trials: Optional[Union[int, float]] = None,
) -> Verdict: ...
def sweep(
    scenario: Scenario,
    axes: Mapping[str, Any],
    schemes: Schemes = ...,
    trials: Optional[Union[int, float]] = None,
    threads: Optional[int] = None,
    progress: Progress = None,
    output: Optional[Union[str, os.PathLike]] = None,
) -> xr.Dataset: ...
def open_sweep(path: Union[str, os.PathLike]) -> xr.Dataset: ...
