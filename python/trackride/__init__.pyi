import os
from typing import Any, Callable, Dict, Iterable, List, Literal, Mapping, NamedTuple, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

_Path = Union[str, os.PathLike[str]]
_ScenarioSource = Union[_Path, Mapping[str, Any], "Scenario", None]
_SpecSource = Union[_Path, Mapping[str, Any], "SweepSpec"]
_Signal = Union[Sequence[float], npt.NDArray[np.floating[Any]]]

class ScenarioError(ValueError):
    """Bad input: the CLI's one-line message (exit code 2), naming the file line and key."""

class RunError(RuntimeError):
    """A run that failed while stepping (the CLI's exit code 1)."""

class Scenario:
    kind: str
    payload: str
    name: str
    base_dir: str
    def __init__(self, source: _ScenarioSource = None) -> None: ...
    def run(self, *, timeseries: bool = True) -> RunResult: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...

class SweepSpec:
    kind: str
    payload: str
    name: str
    base_dir: str
    def __init__(self, source: _SpecSource) -> None: ...
    @property
    def varied(self) -> List[str]: ...
    def __len__(self) -> int: ...
    def runs(self) -> List[SweepRun]: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...

class SweepOutcome(NamedTuple):
    index: int
    values: List[Any]
    metrics: Optional[List[tuple[str, float]]]
    error: Optional[str]

class SweepRun:
    spec: SweepSpec
    index: int
    def __init__(self, spec: SweepSpec, index: int) -> None: ...
    @property
    def values(self) -> Dict[str, Any]: ...
    def run(self) -> SweepOutcome: ...

class RunResult:
    summary: Dict[str, Any]
    timeseries: Dict[str, npt.NDArray[np.float64]]
    def __init__(self, summary: Dict[str, Any], timeseries: Dict[str, npt.NDArray[np.float64]]) -> None: ...

def run(scenario: _ScenarioSource = None, *, timeseries: bool = True) -> RunResult: ...
def run_sweep_run(sweep_run: SweepRun) -> SweepOutcome: ...
def sweep_runs(spec: _SpecSource, *, shard: Optional[Tuple[int, int]] = None) -> List[SweepRun]: ...
@overload
def sweep(
    spec: _SpecSource,
    *,
    jobs: Optional[int] = None,
    map: Optional[Callable[[Callable[[SweepRun], SweepOutcome], List[SweepRun]], Iterable[SweepOutcome]]] = None,
    outcomes: Optional[Iterable[SweepOutcome]] = None,
    table: Literal[False],
    shard: Optional[Tuple[int, int]] = None,
) -> List[Dict[str, Any]]: ...
@overload
def sweep(
    spec: _SpecSource,
    *,
    jobs: Optional[int] = None,
    map: Optional[Callable[[Callable[[SweepRun], SweepOutcome], List[SweepRun]], Iterable[SweepOutcome]]] = None,
    outcomes: Optional[Iterable[SweepOutcome]] = None,
    table: Optional[bool] = None,
    shard: Optional[Tuple[int, int]] = None,
) -> Any: ...
def comfort(
    t: _Signal,
    ax: _Signal,
    ay: _Signal,
    az: _Signal,
    posture: Literal["seated", "standing"] = "seated",
    *,
    wx: Optional[_Signal] = None,
    wy: Optional[_Signal] = None,
    wz: Optional[_Signal] = None,
    exposure_h: float = 8.0,
    subtract_first_sample: bool = False,
) -> Dict[str, Any]: ...
def modes(vehicle: _Path, *, speed_kmh: float = 0.0) -> Dict[str, Any]: ...
def vehicle_presets() -> List[str]: ...
