"""Type stubs of the native module (use the `uavsec` package, not this one)."""

import os
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

class InputError(ValueError):
    """Bad input: the CLI's message; `.field` names the field."""

    field: str

class InternalError(RuntimeError):
    """A numerical or internal failure (the CLI's exit 1), or a Rust panic."""

class Scenario:
    """A validated scenario (immutable)."""

    @staticmethod
    def paper() -> Scenario: ...
    @staticmethod
    def from_toml(path: Union[str, os.PathLike]) -> Scenario: ...
    @staticmethod
    def from_toml_text(text: str) -> Scenario: ...
    def with_values(self, values: Mapping[str, Union[float, int, bool, str]]) -> Scenario: ...
    def to_toml(self) -> str: ...
    def __eq__(self, other: object) -> bool: ...

_Progress = Optional[Callable[[int, int], Any]]
_Given = Sequence[Tuple[str, Sequence[float], Sequence[float], Sequence[float], Sequence[float], Sequence[float]]]

def solve(
    scenario: Scenario, schemes: str, threads: Optional[int] = None, progress: _Progress = None
) -> Tuple[str, List[Dict[str, npt.NDArray[np.float64]]], List[str]]: ...
def simulate(
    scenario: Scenario,
    trials: Optional[float],
    schemes: str,
    schedules: Optional[_Given] = None,
    eve: str = "both",
    modulation: str = "gaussian",
    batches: Optional[int] = None,
    threads: Optional[int] = None,
    progress: _Progress = None,
    target_stderr: Optional[float] = None,
    max_trials: Optional[float] = None,
) -> Tuple[str, List[str]]: ...
def validate(
    scenario: Scenario,
    trials: Optional[float],
    schemes: str,
    schedules: Optional[_Given] = None,
    eve: str = "both",
    modulation: str = "gaussian",
    batches: Optional[int] = None,
    threads: Optional[int] = None,
    progress: _Progress = None,
    target_stderr: Optional[float] = None,
    max_trials: Optional[float] = None,
) -> Tuple[str, str, List[str]]: ...
def sweep(
    scenario: Scenario,
    axes: Sequence[Tuple[str, str]],
    schemes: str,
    output: Union[str, os.PathLike],
    trials: Optional[float] = None,
    threads: Optional[int] = None,
    progress: _Progress = None,
) -> None: ...
def metric_units() -> Dict[str, Tuple[str, str]]: ...
def scheme_names() -> Tuple[List[str], List[str]]: ...
def panic_for_test() -> None: ...
