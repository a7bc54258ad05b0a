"""Ride dynamics of tracked vehicles from Python: the same model, numbers and messages as the
``trackride`` command line tool.

- :func:`run` runs a scenario (a path, TOML text or a dict) to its ``summary.json`` dict and its
  timeseries as numpy arrays;
- :func:`sweep` runs a sweep spec to one row per run (a ``pyarrow.Table``, or a list of dicts
  without pyarrow), on all cores or through any ``map`` (multiprocessing, Dask);
- :func:`comfort` is the ISO 2631-1/-5 and absorbed-power evaluation of a seat signal;
- :func:`modes` is a vehicle's modes of vibration.

Bad input raises :class:`ScenarioError` (a ``ValueError``) and a run that fails
:class:`RunError` (a ``RuntimeError``), each with the one-line message the CLI prints. The model
runs with the GIL released, so threads run scenarios in parallel. Scenarios, sweep runs and
results pickle, so ``multiprocessing`` and ``dask.distributed`` can ship them.
"""

from __future__ import annotations

import functools
import os
from typing import Any, Callable, Dict, Iterable, List, Mapping, NamedTuple, Optional, Tuple, Union

import numpy as np

from . import _trackride as _native
from ._trackride import RunError, ScenarioError, __version__

__all__ = [
    "RunError",
    "RunResult",
    "Scenario",
    "ScenarioError",
    "SweepOutcome",
    "SweepRun",
    "SweepSpec",
    "comfort",
    "modes",
    "run",
    "sweep",
    "sweep_runs",
    "vehicle_presets",
    "__version__",
]

_PathLike = Union[str, "os.PathLike[str]"]


def _looks_like_toml(text: str) -> bool:
    return text.strip() == "" or "\n" in text or "=" in text or text.lstrip().startswith("[")


class _Source:
    """Where a scenario or sweep spec comes from: a file, TOML text (with the folder its relative
    paths are read from), or the built-in default. Pickles as that source."""

    __slots__ = ("kind", "payload", "name", "base_dir")

    _what = "scenario"

    def __init__(self, source: Any = None, *, _raw: Optional[tuple] = None) -> None:
        if _raw is not None:
            self.kind, self.payload, self.name, self.base_dir = _raw
            return
        if isinstance(source, _Source):
            self.kind, self.payload, self.name, self.base_dir = source._key()
            return
        cwd = os.getcwd()
        if source is None:
            self.kind, self.payload, self.name, self.base_dir = "builtin", "", "", cwd
        elif isinstance(source, Mapping):
            text = _native.dict_to_toml(dict(source))
            self.kind, self.payload, self.name, self.base_dir = "text", text, _native.DICT_NAME, cwd
        elif isinstance(source, os.PathLike):
            self.kind, self.payload, self.name, self.base_dir = "file", os.fspath(source), "", cwd
        elif isinstance(source, str):
            if not os.path.exists(source) and _looks_like_toml(source):
                self.kind, self.payload, self.name, self.base_dir = "text", source, "<string>", cwd
            else:
                self.kind, self.payload, self.name, self.base_dir = "file", source, "", cwd
        else:
            raise TypeError(
                f"{self._what}: expected a path, TOML text or a dict, got {type(source).__name__}"
            )
        if self.kind == "file" and not os.path.isabs(self.payload):
            # A pickled source read elsewhere (another process, a worker) still finds the file.
            self.payload = os.path.join(cwd, self.payload)

    def _key(self) -> tuple:
        return (self.kind, self.payload, self.name, self.base_dir)

    def __reduce__(self):
        return (_restore, (type(self), self._key()))

    def __eq__(self, other: object) -> bool:
        return type(self) is type(other) and self._key() == other._key()  # type: ignore[union-attr]

    def __hash__(self) -> int:
        return hash((type(self).__name__,) + self._key())

    def __repr__(self) -> str:
        if self.kind == "builtin":
            return f"{type(self).__name__}()"
        if self.kind == "file":
            return f"{type(self).__name__}({self.payload!r})"
        lines = self.payload.count("\n") + 1
        return f"<{type(self).__name__} {self.name}, {lines} lines of TOML>"


def _restore(cls: type, key: tuple) -> "_Source":
    return cls(_raw=key)


class Scenario(_Source):
    """A checked scenario: from a path (``str`` or ``os.PathLike``), TOML text, a dict of tables,
    or ``None`` for the built-in default scenario. Checking reads the file and raises
    :class:`ScenarioError` with the CLI's message; relative paths inside are read from the
    scenario file's folder (TOML text and dicts: the current folder at creation).

    A ``str`` that names an existing file, or does not look like TOML (no ``=``, ``[`` or line
    break), is a path. Scenarios pickle as their source.
    """

    __slots__ = ()

    _what = "scenario"

    def __init__(self, source: Any = None, *, _raw: Optional[tuple] = None) -> None:
        super().__init__(source, _raw=_raw)
        if _raw is None:
            _native.check_scenario(*self._key())

    def run(self, *, timeseries: bool = True) -> "RunResult":
        """Runs this scenario; see :func:`run`."""
        summary, columns = _native.run(*self._key(), timeseries)
        return RunResult(summary, columns if columns is not None else {})


class SweepSpec(_Source):
    """A checked sweep spec (the TOML of ``trackride sweep SPEC.toml``): from a path, TOML text or
    a dict with ``scenario``, ``[grid]``, ``[random]`` and ``seed``. Every run's scenario is built
    and checked on creation; a bad key path or value raises :class:`ScenarioError`. Pickles as its
    source."""

    __slots__ = ()

    _what = "spec"

    def __init__(self, source: Any = None, *, _raw: Optional[tuple] = None) -> None:
        if source is None and _raw is None:
            raise TypeError("spec: expected a path, TOML text or a dict")
        super().__init__(source, _raw=_raw)
        if _raw is None:
            _plan(self._key())

    @property
    def varied(self) -> List[str]:
        """The varied keys, in column order."""
        return list(_plan(self._key()).varied)

    def __len__(self) -> int:
        return len(_plan(self._key()))

    def runs(self) -> List["SweepRun"]:
        """Every run of the sweep, in run order."""
        return [SweepRun(self, i) for i in range(len(self))]


@functools.lru_cache(maxsize=8)
def _plan(key: tuple) -> Any:
    # One parse and check of a spec per process: a worker handed many runs of one sweep reads it once.
    return _native.SweepPlan(*key)


class SweepOutcome(NamedTuple):
    """What one run of a sweep gave: its index, the varied keys' values, and either its metrics
    (every numeric leaf of its summary.json, flattened with ``.``) or the error text."""

    index: int
    values: List[Any]
    metrics: Optional[List[tuple]]
    error: Optional[str]


class SweepRun:
    """One run of a sweep, by its spec and index; pickles small, so a cluster can ship it. Call
    :meth:`run` (or pass :func:`run_sweep_run` to a ``map``) to get its :class:`SweepOutcome`."""

    __slots__ = ("spec", "index")

    def __init__(self, spec: SweepSpec, index: int) -> None:
        self.spec = spec
        self.index = index

    @property
    def values(self) -> Dict[str, Any]:
        """The varied keys' values in this run."""
        plan = _plan(self.spec._key())
        return dict(zip(plan.varied, plan.values(self.index)))

    def run(self) -> SweepOutcome:
        """Runs this run (GIL released); a failed run is an outcome with ``error`` set."""
        return SweepOutcome(*_plan(self.spec._key()).run(self.index))

    def __reduce__(self):
        return (SweepRun, (self.spec, self.index))

    def __dask_tokenize__(self) -> tuple:
        # Dask names a task by its arguments: a run is its spec's source and index.
        return ("trackride.SweepRun", self.index) + self.spec._key()

    def __eq__(self, other: object) -> bool:
        return isinstance(other, SweepRun) and (self.spec, self.index) == (other.spec, other.index)

    def __hash__(self) -> int:
        return hash((self.spec, self.index))

    def __repr__(self) -> str:
        return f"SweepRun({self.spec!r}, {self.index})"


def run_sweep_run(sweep_run: SweepRun) -> SweepOutcome:
    """``sweep_run.run()`` as a function, for ``map``-style executors."""
    return sweep_run.run()


class RunResult:
    """The result of :func:`run`: ``summary`` is the ``summary.json`` dict and ``timeseries`` the
    timeseries columns by name (``t``, seat and hull channels, ...), one float64 numpy array each,
    the same values ``timeseries.csv`` holds. Pickles."""

    __slots__ = ("summary", "timeseries")

    def __init__(self, summary: Dict[str, Any], timeseries: Dict[str, np.ndarray]) -> None:
        self.summary = summary
        self.timeseries = timeseries

    def __reduce__(self):
        return (RunResult, (self.summary, self.timeseries))

    def __repr__(self) -> str:
        rows = len(next(iter(self.timeseries.values()))) if self.timeseries else 0
        return f"<RunResult: {len(self.summary)} summary keys, {len(self.timeseries)} columns x {rows} rows>"


def run(scenario: Any = None, *, timeseries: bool = True) -> RunResult:
    """Runs a scenario, as ``trackride run`` does, and returns its :class:`RunResult`.

    ``scenario`` is a path (``str`` or ``os.PathLike``), TOML text, a dict of tables (as the TOML
    file would hold them, numpy arrays and numbers standing for lists and numbers, paths for
    their text; messages call it ``<dict>`` and name its table and key), a :class:`Scenario`, or
    ``None`` for the built-in default. ``timeseries=False`` keeps no timeseries (the summary is
    the same). Bad input raises :class:`ScenarioError`, a failed run :class:`RunError`, both with
    the CLI's one-line message. The GIL is released while the model runs.
    """
    if not isinstance(scenario, Scenario):
        scenario = Scenario(scenario)
    return scenario.run(timeseries=timeseries)


def _shard_of(shard: Optional[Tuple[int, int]]) -> Optional[Tuple[int, int]]:
    if shard is None:
        return None
    try:
        i, n = (int(x) for x in shard)
    except (TypeError, ValueError):
        raise ScenarioError(f"shard: expected (I, N) with 1 <= I <= N, got {shard!r}") from None
    if not (n >= 1 and 1 <= i <= n):
        raise ScenarioError(f"shard: expected (I, N) with 1 <= I <= N, got ({i}, {n})")
    return (i, n)


def sweep_runs(spec: Any, *, shard: Optional[Tuple[int, int]] = None) -> List[SweepRun]:
    """The runs of a sweep spec (path, TOML text, dict or :class:`SweepSpec`), in run order, for
    shipping to workers yourself; gather their outcomes and pass them to :func:`sweep` as
    ``outcomes``. ``shard=(I, N)`` keeps shard I of N (1-based), the runs ``trackride sweep
    --shard I/N`` runs: those whose index modulo N is I - 1."""
    if not isinstance(spec, SweepSpec):
        spec = SweepSpec(spec)
    shard = _shard_of(shard)
    runs = spec.runs()
    if shard is None:
        return runs
    i, n = shard
    return [r for r in runs if r.index % n == i - 1]


def sweep(
    spec: Any,
    *,
    jobs: Optional[int] = None,
    map: Optional[Callable[[Callable[[SweepRun], SweepOutcome], List[SweepRun]], Iterable[SweepOutcome]]] = None,
    outcomes: Optional[Iterable[SweepOutcome]] = None,
    table: Optional[bool] = None,
    shard: Optional[Tuple[int, int]] = None,
) -> Any:
    """Runs a sweep, as ``trackride sweep SPEC.toml`` does, and returns its results: one row per
    run in run order with ``run``, the varied keys, every metric of the run's summary.json
    (flattened with ``.``) and ``error`` (``None`` unless the run failed), the same rows as
    ``results.csv``.

    ``spec`` is a path, TOML text, a dict or a :class:`SweepSpec`. The runs go on all cores
    (``jobs`` threads if given, GIL released); with ``map`` they go through it instead:
    ``map(run_sweep_run, runs)`` is called, so the builtin ``map``, ``multiprocessing.Pool.map``
    or ``lambda f, xs: client.gather(client.map(f, xs))`` for a ``dask.distributed.Client`` work.
    ``outcomes`` skips running and assembles the table from outcomes already gathered (from
    :func:`sweep_runs`' runs).

    ``shard=(I, N)`` runs shard I of N only (1-based), the rows ``trackride sweep --shard I/N``
    writes; the shards' rows together are the whole sweep's.

    Returns a ``pyarrow.Table`` when pyarrow is installed (``table=False``: a list of row dicts;
    ``table=True`` requires pyarrow).
    """
    if not isinstance(spec, SweepSpec):
        spec = SweepSpec(spec)
    shard = _shard_of(shard)
    plan = _plan(spec._key())
    if outcomes is not None:
        gathered = list(outcomes)
    elif map is not None:
        gathered = list(map(run_sweep_run, sweep_runs(spec, shard=shard)))
    else:
        gathered = plan.run_all(jobs, shard)
    columns = plan.table([tuple(o) for o in gathered])
    return _results(columns, table)


def _results(columns: List[tuple], table: Optional[bool]) -> Any:
    pa = None
    if table is not False:
        try:
            import pyarrow as pa  # type: ignore[no-redef]
        except ImportError:
            if table:
                raise
    if pa is not None:
        types = {"int64": pa.int64(), "float64": pa.float64(), "string": pa.string()}
        return pa.table({name: pa.array(values, type=types[kind]) for name, kind, values in columns})
    rows = len(columns[0][2]) if columns else 0
    return [{name: values[i] for name, _, values in columns} for i in range(rows)]


def _float64(name: str, values: Any) -> np.ndarray:
    array = np.ascontiguousarray(values, dtype=np.float64)
    if array.ndim != 1:
        raise ScenarioError(f"{name}: expected a 1-D array, got {array.ndim} dimensions")
    return array


def comfort(
    t: Any,
    ax: Any,
    ay: Any,
    az: Any,
    posture: str = "seated",
    *,
    wx: Any = None,
    wy: Any = None,
    wz: Any = None,
    exposure_h: float = 8.0,
    subtract_first_sample: bool = False,
) -> Dict[str, Any]:
    """The ISO 2631-1/-5 and absorbed-power evaluation of a seat signal: the dict
    ``trackride comfort FILE.csv --columns ax,ay,az --json`` prints for the same samples.

    ``t`` (s, evenly spaced, at least 200 Hz) and the seat accelerations ``ax``, ``ay``, ``az``
    (m/s², without gravity) are 1-D sequences of equal length. ``posture`` is ``"seated"`` or
    ``"standing"``. Optional: angular velocities ``wx``, ``wy``, ``wz`` (rad/s, all three),
    ``exposure_h`` (the daily exposure the record stands for, as ``--exposure-h``) and
    ``subtract_first_sample`` (remove each acceleration's first sample, as ``trackride run`` does
    for specific force). Bad input raises :class:`ScenarioError`.
    """
    arrays = [_float64(n, v) for n, v in (("t", t), ("ax", ax), ("ay", ay), ("az", az))]
    rotation = [None if v is None else _float64(n, v) for n, v in (("wx", wx), ("wy", wy), ("wz", wz))]
    return _native.comfort(*arrays, posture, *rotation, float(exposure_h), bool(subtract_first_sample))


def modes(vehicle: Union[str, "os.PathLike[str]"], *, speed_kmh: float = 0.0) -> Dict[str, Any]:
    """The vehicle's modes of vibration about static equilibrium on flat ground: the dict
    ``trackride modes --vehicle PRESET --json`` prints, ``{"modes": [{"motion", "natural_frequency_hz",
    "damped_frequency_hz", "damping_ratio", "decrement", "log_decrement"}, ...]}``.

    ``vehicle`` is a preset name (:func:`vehicle_presets`) or the path of a vehicle file (as
    ``--vehicle-file``); ``speed_kmh`` the forward speed to linearise at.
    """
    return _native.modes(vehicle, float(speed_kmh))


def vehicle_presets() -> List[str]:
    """The names of the vehicle presets (``m113``, ``mbt``)."""
    return list(_native.vehicle_presets())
