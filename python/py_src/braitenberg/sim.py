"""The simulator of the thesis: scenarios, runs, recordings, sweeps and stepwise simulation.

The simulator is the Rust crate ``braitenberg-sim``. :class:`Scenario` and
:class:`Simulation` are its bindings (``braitenberg._native.Scenario`` / ``Simulation``,
which declare their methods) subclassed with what Python is good at: numpy recordings, files
(``.npz``, ``.csv``, ``.parquet``), pandas, live logging, and sweeps on any
:class:`concurrent.futures.Executor`.

- :class:`Scenario`: a scenario file (``.toml`` / ``.json`` / ``.yaml``) or dict, validated;
  :meth:`Scenario.with_overrides` changes values by dotted paths.
- :func:`run` -> :class:`Recording` (signals as float64 numpy arrays, events, summary);
  :func:`run_batch` runs many on Rust threads; :func:`sweep` runs a parameter grid on Rust
  threads or on an executor (a Dask ``Client.get_executor()``, a ``ProcessPoolExecutor``).
- :class:`Simulation`: step by step, with live changes (posture, obstacles, goals, gains)
  and :meth:`Simulation.state` snapshots for drawing.
- Errors: :class:`~braitenberg.ScenarioError` (also a ``ValueError``; ``field`` names the
  value) for what the simulator refuses, :class:`~braitenberg.SimulationError` for a run
  that cannot go on.

The GIL is released while Rust runs.

Example::

    from braitenberg import sim

    scn = sim.Scenario.load("scenarios/goal_around_obstacle.toml")
    rec = sim.run(scn)
    rec.summary["goals_reached"], rec.end          # (1, 'goals_reached')
    rec["x_m"][-1]                                 # numpy float64
    res = sim.sweep(scn, {"world.obstacles[0].at_m[1]": [9.8, 10.1, 10.4]})
    res.table()["first_goal_s"]
"""

from __future__ import annotations

import concurrent.futures
import importlib
import itertools
import json
import math
import os
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np
import numpy.typing as npt

from braitenberg import _native
from braitenberg import progress as _progress
from braitenberg._native import ScenarioError, SimulationError

__all__ = [
    "Interrupted",
    "Recording",
    "Scenario",
    "ScenarioError",
    "Simulation",
    "SimulationError",
    "SweepResult",
    "run",
    "run_batch",
    "sweep",
]

if TYPE_CHECKING:
    from typing_extensions import Self

_F64 = npt.NDArray[np.float64]
_Fn = TypeVar("_Fn", bound=Callable[..., Any])


def _plain(v: Any) -> Any:
    """numpy scalars and arrays (also inside mappings and lists) as Python numbers and lists,
    mappings as dicts."""
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, Mapping):
        return {k: _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    return v


def _doc_of(native: Any) -> Callable[[_Fn], _Fn]:
    """Gives the decorated override the docstring of the native method it extends (declared
    once, in ``python/src``)."""
    def apply(f: _Fn) -> _Fn:
        f.__doc__ = native.__doc__
        return f
    return apply


class Scenario(_native.Scenario):
    __doc__ = _native.Scenario.__doc__

    __slots__ = ()

    @classmethod
    def builtin(cls, name: str) -> Self:
        """A scenario that ships with the package, by name (``"navigate"``, ``"avoid_gain"``,
        ...; a ``.toml`` suffix is allowed): :func:`braitenberg.data.scenario`, which this
        calls; :func:`braitenberg.data.scenarios` lists the names.

        Raises:
            braitenberg.data.UnknownNameError: no such scenario (a ``KeyError`` and
                ``ValueError``; the message lists the scenarios that ship).
        """
        from braitenberg import data  # data imports this module

        return cls(data.scenario(name))

    # numpy values (an ``np.float64`` grid, an array of coordinates) as Python numbers.
    @classmethod
    @_doc_of(_native.Scenario.from_dict)
    def from_dict(cls, d: Mapping[str, Any]) -> Self:
        return super().from_dict(_plain(d))

    @_doc_of(_native.Scenario.with_overrides)
    def with_overrides(self, overrides: Mapping[str, Any]) -> Self:
        return super().with_overrides(_plain(overrides))

    def run(self) -> Recording:
        """Runs the scenario to its end (see :func:`run`)."""
        return run(self)


class Recording:
    """A run's signals (float64 numpy arrays, one value per tick), events and summary.

    ``rec["x_m"]`` is one signal; :attr:`names` lists them (the names defined in
    ``crates/sim/src/recording.rs`` of the source repository: ``t_s``, ``x_m``, ``y_m``,
    ``heading_rad``, twist,
    ``steer_angle_{1..4}_rad``, ``wheel_speed_{1..4}_radps``, ``wheel_torque_{1..4}_nm``,
    ``power_w``, ``cmd.*``, clearances, ``goal_distance_m``, ``goal_index``,
    ``sonar.{name}_m``, ``wall_sonar.{name}_m``, ``raw.{behaviour}.*``,
    ``gained.{behaviour}.*``, ``gain.{behaviour}``, ``emotion.{name}``). NaN marks "nothing"
    (a behaviour that commands no speed, no goal).

    Picklable; :meth:`save` / :meth:`load` keep everything in ``.npz``.
    """

    def __init__(
        self,
        signals: Mapping[str, _F64],
        *,
        events: Sequence[Mapping[str, Any]] = (),
        summary: Mapping[str, Any] | None = None,
        end: str = "running",
        behavior_names: Sequence[str] = (),
        emotion_names: Sequence[str] = (),
        obstacle_sonar_names: Sequence[str] = (),
        wall_sonar_names: Sequence[str] = (),
        dt_s: float = math.nan,
        scenario: Scenario | None = None,
    ) -> None:
        """A recording from its parts (runs make them; see :func:`run`).

        Raises:
            ValueError: signals of different lengths or not 1-D, or no ``t_s`` signal.
        """
        arrays = {str(k): np.asarray(v, dtype=np.float64) for k, v in signals.items()}
        if "t_s" not in arrays:
            raise ValueError("a recording needs a 't_s' signal")
        n = len(arrays["t_s"])
        for k, a in arrays.items():
            if a.ndim != 1 or len(a) != n:
                raise ValueError(
                    f"signal {k!r} has shape {a.shape}; every signal must be 1-D of length {n}"
                )
        self._signals = arrays
        # Plain JSON values (lists, not tuples), so that a saved and loaded recording compares
        # equal to the original.
        self.events: list[dict[str, Any]] = json.loads(json.dumps(list(events)))
        """The events in time order: ``{"t_s", "kind": "collision" | "goal_reached" |
        "emotion_switch", ...}`` (``at_m``, ``robot_m``, ``object``; ``goal``, ``at_m``;
        ``emotion``)."""
        self.summary: dict[str, Any] = json.loads(json.dumps(dict(summary or {})))
        """Aggregates: ``ticks``, ``duration_s``, ``end``, ``collisions``,
        ``first_collision_s``, ``goals_reached``, ``first_goal_s``, ``emotion_activations``,
        ``min_clearance_m``, ``min_obstacle_clearance_m``, ``mean_wall_clearance_m``,
        ``distance_m``, ``energy_j``, ``final_posture``."""
        self.end: str = end
        """Why the run ended: ``"time_limit"``, ``"collision"``, ``"goals_reached"`` or
        ``"running"``."""
        self.behavior_names: list[str] = list(behavior_names)
        """The behaviour names used in the signal names, in registration order."""
        self.emotion_names: list[str] = list(emotion_names)
        """The emotion names."""
        self.obstacle_sonar_names: list[str] = list(obstacle_sonar_names)
        """The obstacle ring's sonar names (signals ``sonar.{name}_m``)."""
        self.wall_sonar_names: list[str] = list(wall_sonar_names)
        """The wall sensors' names (signals ``wall_sonar.{name}_m``)."""
        self.dt_s: float = float(dt_s)
        """The fixed step [s]."""
        self.scenario: Scenario | None = scenario
        """The scenario that produced the recording (None if unknown)."""

    @classmethod
    def _from_raw(cls, raw: Mapping[str, Any],
                  scenario: _native.Scenario | None) -> Recording:
        if scenario is not None and not isinstance(scenario, Scenario):
            scenario = Scenario(scenario)  # a simulation built from a native scenario
        return cls(
            dict(zip(raw["names"], raw["columns"])),
            events=raw["events"],
            summary=raw["summary"],
            end=raw["end"],
            behavior_names=raw["behavior_names"],
            emotion_names=raw["emotion_names"],
            obstacle_sonar_names=raw["obstacle_sonar_names"],
            wall_sonar_names=raw["wall_sonar_names"],
            dt_s=raw["dt_s"],
            scenario=scenario,
        )

    @property
    def names(self) -> list[str]:
        """The signal names, in column order."""
        return list(self._signals)

    @property
    def signals(self) -> dict[str, _F64]:
        """Every signal by name (the arrays themselves, not copies)."""
        return dict(self._signals)

    @property
    def t(self) -> _F64:
        """The time of each row [s] (end of the tick), the same array as ``rec["t_s"]``."""
        return self._signals["t_s"]

    def __getitem__(self, name: str) -> _F64:
        """One signal by name.

        Raises:
            KeyError: no such signal (the message lists near names).
        """
        try:
            return self._signals[name]
        except KeyError:
            near = [n for n in self._signals if name.split(".")[0] in n][:8]
            raise KeyError(
                f"no signal {name!r} in the recording"
                + (f" (similar: {', '.join(near)})" if near else "")
                + "; see Recording.names"
            ) from None

    def __contains__(self, name: object) -> bool:
        """Whether a signal of that name exists."""
        return name in self._signals

    def __iter__(self) -> Iterator[str]:
        """The signal names."""
        return iter(self._signals)

    def __len__(self) -> int:
        """The number of rows (ticks)."""
        return len(self._signals["t_s"])

    def __repr__(self) -> str:
        """``Recording(<scenario>, <rows> rows, end=...)``."""
        name = self.scenario.name if self.scenario is not None else "?"
        return f"Recording({name!r}, {len(self)} rows, {len(self._signals)} signals, end={self.end!r})"

    def __eq__(self, other: object) -> bool:
        """Bit-identical signals (NaN equal to NaN), the same events, summary and end."""
        if not isinstance(other, Recording):
            return NotImplemented
        if self.names != other.names or len(self) != len(other):
            return False
        for k, a in self._signals.items():
            b = other._signals[k]
            if a.tobytes() != b.tobytes():
                return False
        return (
            _json_eq(self.events, other.events)
            and _json_eq(self.summary, other.summary)
            and self.end == other.end
        )

    __hash__ = None  # type: ignore[assignment]

    def to_pandas(self) -> Any:
        """The signals as a ``pandas.DataFrame`` (one column per signal, one row per tick).

        Raises:
            ImportError: pandas is not installed.
        """
        pd = _optional("pandas", "Recording.to_pandas()")
        return pd.DataFrame(self._signals, copy=False)

    def _meta(self) -> dict[str, Any]:
        return {
            "names": self.names,
            "events": self.events,
            "summary": self.summary,
            "end": self.end,
            "behavior_names": self.behavior_names,
            "emotion_names": self.emotion_names,
            "obstacle_sonar_names": self.obstacle_sonar_names,
            "wall_sonar_names": self.wall_sonar_names,
            "dt_s": self.dt_s,
        }

    def save(self, path: str | os.PathLike[str], *, compress: bool = False) -> None:
        """Writes the recording; the format by extension.

        - ``.npz``: everything (signals, events, summary, names, the scenario's TOML text);
          :meth:`load` reads it back exactly. ``compress=True`` deflates it
          (:func:`numpy.savez_compressed`: about half the size for the thesis runs, whose
          signals are mostly noisy floats; zlib runs without the GIL, so other threads go on
          meanwhile).
        - ``.csv``: the signals, a header of names, one row per tick (shortest round-trip
          numbers, ``nan`` / ``inf``).
        - ``.parquet``: the signals (needs pyarrow); events, summary and scenario in the
          file's metadata.

        ``.parquet`` files are always compressed (pyarrow's default codec); ``compress=True``
        with ``.csv`` is a ValueError (compress the file afterwards, or use ``.npz``).

        Raises:
            ValueError: another extension, or ``compress=True`` for ``.csv``.
            ImportError: ``.parquet`` without pyarrow.
        """
        p = os.fspath(path)
        ext = os.path.splitext(p)[1].lower()
        if compress and ext == ".csv":
            raise ValueError(f"{p}: compress=True is for .npz (and .parquet, which is always "
                             "compressed); a .csv file is written as plain text")
        if ext == ".npz":
            arrays: dict[str, Any] = {f"signal:{k}": v for k, v in self._signals.items()}
            arrays["__meta__"] = np.array(json.dumps(self._meta()))
            arrays["__scenario__"] = np.array(
                "" if self.scenario is None else self.scenario.to_string("toml")
            )
            with open(p, "wb") as f:
                (np.savez_compressed if compress else np.savez)(f, **arrays)
        elif ext == ".csv":
            names = self.names
            cols = [self._signals[n] for n in names]
            with open(p, "w", encoding="utf-8", newline="") as f:
                f.write(",".join(names) + "\n")
                for row in zip(*(c.tolist() for c in cols)):
                    f.write(",".join(map(repr, row)) + "\n")
        elif ext == ".parquet":
            pa = _optional("pyarrow", "Recording.save(*.parquet)")
            pq = _optional("pyarrow.parquet", "Recording.save(*.parquet)")
            table = pa.table(self._signals)
            meta = {
                b"braitenberg.meta": json.dumps(self._meta()).encode(),
                b"braitenberg.scenario": (
                    b"" if self.scenario is None else self.scenario.to_string("toml").encode()
                ),
            }
            table = table.replace_schema_metadata({**(table.schema.metadata or {}), **meta})
            pq.write_table(table, p)
        else:
            raise ValueError(
                f"{p}: unknown recording format {ext!r} (expected .npz, .csv or .parquet)"
            )

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Recording:
        """Reads a recording written by :meth:`save` as ``.npz`` (or ``.parquet``).

        Raises:
            ValueError: another extension, or a file that is not a saved recording.
            ScenarioError: the stored scenario no longer parses.
        """
        p = os.fspath(path)
        ext = os.path.splitext(p)[1].lower()
        if ext == ".npz":
            import zipfile

            if not zipfile.is_zipfile(p):
                raise ValueError(f"{p}: not a readable braitenberg recording (BadZipFile: "
                                 "not an .npz archive); it is damaged or was not written by "
                                 "Recording.save")
            try:
                # Our own handle: numpy leaves its file open when the archive is damaged.
                with open(p, "rb") as fh, np.load(fh, allow_pickle=False) as z:
                    if "__meta__" not in z.files:
                        raise ValueError(
                            f"{p}: not a braitenberg recording (no __meta__ entry)")
                    meta = json.loads(str(z["__meta__"]))
                    text = str(z["__scenario__"]) if "__scenario__" in z.files else ""
                    signals = {n: z[f"signal:{n}"] for n in meta["names"]}
            except (EOFError, KeyError, TypeError, zipfile.BadZipFile,
                    json.JSONDecodeError) as e:
                # A truncated or edited file: say which file and what is wrong, not numpy's
                # internals.
                raise ValueError(
                    f"{p}: not a readable braitenberg recording ({type(e).__name__}: {e}); "
                    "it is damaged or was not written by Recording.save") from e
        elif ext == ".parquet":
            pq = _optional("pyarrow.parquet", "Recording.load(*.parquet)")
            table = pq.read_table(p)
            md = table.schema.metadata or {}
            if b"braitenberg.meta" not in md:
                raise ValueError(f"{p}: not a braitenberg recording (no metadata)")
            meta = json.loads(md[b"braitenberg.meta"])
            text = md.get(b"braitenberg.scenario", b"").decode()
            signals = {
                n: table.column(n).to_numpy().astype(np.float64, copy=False)
                for n in meta["names"]
            }
        else:
            raise ValueError(
                f"{p}: Recording.load reads .npz or .parquet files (got {ext!r}); "
                "a .csv holds the signals only (read it with numpy or pandas)"
            )
        scenario = Scenario.from_str(text, "toml") if text else None
        meta.pop("names")
        return cls(signals, scenario=scenario, **meta)


def _optional(module: str, what: str) -> Any:
    """Imports an optional dependency, or raises an ImportError that says how to get it."""
    try:
        return importlib.import_module(module)
    except ImportError as e:
        package = module.split(".")[0]
        raise ImportError(f"{what} needs {package}: pip install 'braitenberg[data]' "
                          f"(or pip install {package}): {e}") from e


def _json_eq(a: Any, b: Any) -> bool:
    return json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)


def _checked(scenario: Scenario) -> Scenario:
    if not isinstance(scenario, _native.Scenario):
        raise TypeError(
            f"expected a braitenberg.sim.Scenario, got {type(scenario).__name__} "
            "(make one with Scenario.load / from_str / from_dict)"
        )
    return scenario


def run(scenario: Scenario) -> Recording:
    """Runs ``scenario`` to its time limit or end condition (without the GIL).

    Raises:
        ScenarioError: the scenario does not validate (``field`` names the problem).
        SimulationError: the drive refused a command.
    """
    return Recording._from_raw(_checked(scenario)._run_raw(), scenario)


class Interrupted(KeyboardInterrupt):
    """A batch or sweep stopped by Ctrl-C: what finished is kept.

    Attributes:
        recordings: :func:`run_batch`'s list in input order, ``None`` for every run that did
            not finish (empty for a sweep).
        result: :func:`sweep`'s :class:`SweepResult` of the finished runs (None for a batch).
        done: how many runs finished.
        total: how many runs the job had.
    """

    def __init__(self, done: int, total: int, *, recordings: list[Recording | None] | None
                 = None, result: SweepResult | None = None) -> None:
        super().__init__(f"interrupted: {done} of {total} runs finished")
        self.done = done
        self.total = total
        self.recordings = recordings if recordings is not None else []
        self.result = result


def _batch_raw(scenarios: list[Scenario], threads: int | None, keep: bool,
               progress: _progress.ProgressArg, desc: str,
               signals: Sequence[str] | None = None) -> list[Any]:
    """``_native.run_batch_raw`` with a progress reporter; on Ctrl-C, raises
    ``KeyboardInterrupt`` carrying ``partial`` (``None`` where unfinished)."""
    if signals is not None:
        if isinstance(signals, str):
            raise TypeError(f"signals must be a list of signal names, not the string "
                            f"{signals!r}: write [{signals!r}]")
        signals = [str(x) for x in signals]
    report = _progress.reporter(progress, len(scenarios), desc)
    try:
        return list(_native.run_batch_raw(scenarios, threads, keep, report, signals))
    finally:
        report.close()


def run_batch(scenarios: Iterable[Scenario], threads: int | None = None,
              progress: _progress.ProgressArg = None,
              signals: Sequence[str] | None = None) -> list[Recording]:
    """Runs every scenario in parallel on Rust threads (rayon); recordings in input order.

    ``threads`` (>= 1) sets the pool size (default: one per core). Every run is a pure
    function of its scenario, so the results do not depend on ``threads``. ``progress``:
    see :mod:`braitenberg.progress` (default: a bar when stderr is a terminal).
    ``signals`` (e.g. ``["x_m", "y_m"]``) keeps only ``t_s`` and those signals of each run
    (summaries and events whole): a large batch then holds a fraction of the memory.

    Raises:
        ScenarioError, SimulationError: the first run that failed (attribute ``index``), or a
            name in ``signals`` the runs do not record (``field`` ``signals``).
        Interrupted: Ctrl-C; ``recordings`` holds the runs that finished.
    """
    scns = list(scenarios)
    try:
        raws = _batch_raw([_checked(s) for s in scns], threads, True, progress, "runs",
                          signals)
    except KeyboardInterrupt as e:
        partial = getattr(e, "partial", None)
        if partial is None:
            raise
        recs: list[Recording | None] = [None if r is None else Recording._from_raw(r, s)
                                        for r, s in zip(partial, scns)]
        raise Interrupted(sum(r is not None for r in recs), len(scns), recordings=recs) from e
    return [Recording._from_raw(r, s) for r, s in zip(raws, scns)]


def _run_job(text: str, overrides: dict[str, Any], keep_recording: bool) -> Any:
    """One sweep task on an executor: scenario TOML text + overrides -> Recording or summary."""
    scn = Scenario.from_str(text, "toml").with_overrides(overrides)
    rec = run(scn)
    if keep_recording:
        return rec
    return {"summary": rec.summary, "events": rec.events, "end": rec.end}


class SweepResult:
    """The runs of a parameter grid, in grid order (the last axis varies fastest)."""

    def __init__(
        self,
        params: list[dict[str, Any]],
        summaries: list[dict[str, Any]],
        recordings: list[Recording],
        ends: list[str],
    ) -> None:
        """The result of :func:`sweep` (one entry per grid point)."""
        self.params = params
        """The overrides of each run (``{path: value}``)."""
        self.summaries = summaries
        """Each run's summary (see :attr:`Recording.summary`)."""
        self.recordings = recordings
        """Each run's recording (empty with ``keep_recordings=False``)."""
        self.ends = ends
        """Why each run ended."""

    def __len__(self) -> int:
        """The number of runs."""
        return len(self.params)

    def __repr__(self) -> str:
        """``SweepResult(<n> runs, params=[...])``."""
        keys = list(self.params[0]) if self.params else []
        return f"SweepResult({len(self)} runs, params={keys})"

    def table(self) -> dict[str, list[Any]]:
        """Columns: one per parameter path, then the summary numbers (``ticks``,
        ``duration_s``, ``end``, ``collisions``, ``first_collision_s`` (NaN if none),
        ``goals_reached``, ``first_goal_s``, clearances, ``distance_m``, ``energy_j``,
        ``final_x_m``, ``final_y_m``, ``final_heading_rad`` and
        ``emotion_activations.{name}``)."""
        rows = []
        for p, s in zip(self.params, self.summaries):
            row: dict[str, Any] = dict(p)
            for k, v in s.items():
                if k == "final_posture":
                    row["final_x_m"] = v["x_m"]
                    row["final_y_m"] = v["y_m"]
                    row["final_heading_rad"] = v["heading_rad"]
                elif k == "emotion_activations":
                    for e, n in v.items():
                        row[f"emotion_activations.{e}"] = n
                elif v is None:
                    row[k] = math.nan
                else:
                    row[k] = v
            rows.append(row)
        keys: list[str] = []
        for r in rows:
            keys.extend(k for k in r if k not in keys)
        return {k: [r.get(k, math.nan) for r in rows] for k in keys}

    def to_pandas(self) -> Any:
        """:meth:`table` as a ``pandas.DataFrame`` (one row per run).

        Raises:
            ImportError: pandas is not installed.
        """
        pd = _optional("pandas", "SweepResult.to_pandas()")
        return pd.DataFrame(self.table())


def _grid(grid: Mapping[str, Iterable[Any]]) -> list[dict[str, Any]]:
    paths = list(grid)
    axes = []
    for p in paths:
        values = grid[p]
        if isinstance(values, (str, bytes)) or not isinstance(values, Iterable):
            raise TypeError(f"sweep grid {p!r}: expected a list of values, got {values!r}")
        vs = [_plain(v) for v in values]
        if not vs:
            raise ValueError(f"sweep grid {p!r}: no values")
        axes.append(vs)
    return [dict(zip(paths, combo)) for combo in itertools.product(*axes)]


def sweep(
    scenario: Scenario,
    grid: Mapping[str, Iterable[Any]],
    executor: concurrent.futures.Executor | None = None,
    keep_recordings: bool = True,
    threads: int | None = None,
    progress: _progress.ProgressArg = None,
) -> SweepResult:
    """Runs ``scenario`` at every point of a parameter grid (the Cartesian product).

    ``grid`` maps override paths (see :meth:`Scenario.with_overrides`) to lists of values,
    e.g. ``{"gains.avoid_obstacle": [0, 2, 3.5], "seed": [1, 2]}``. By default the runs go
    to Rust threads (``threads`` of them). With ``executor`` (any
    :class:`concurrent.futures.Executor`: a Dask ``Client.get_executor()``, a
    ``ProcessPoolExecutor``) each task receives the scenario's TOML text and its overrides
    and returns a picklable :class:`Recording` (only the summary with
    ``keep_recordings=False``); the results equal the local ones bit for bit.

    ``progress``: see :mod:`braitenberg.progress` (default: a bar when stderr is a
    terminal).

    Raises:
        ScenarioError: a bad path or value (before anything runs), or a run's own error.
        TypeError, ValueError: a grid axis that is not a non-empty list.
        Interrupted: Ctrl-C; ``result`` is the :class:`SweepResult` of the runs that finished.
    """
    params = _grid(grid)
    scenarios = [_checked(scenario).with_overrides(p) for p in params]  # every error up front
    keep = bool(keep_recordings)
    if executor is None:
        try:
            raws: list[Any] = _batch_raw(scenarios, threads, keep, progress, "sweep")
        except KeyboardInterrupt as e:
            partial = getattr(e, "partial", None)
            if partial is None:
                raise
            got = [i for i, r in enumerate(partial) if r is not None]
            raise Interrupted(len(got), len(params), result=_sweep_result(
                [params[i] for i in got], [partial[i] for i in got],
                [scenarios[i] for i in got], keep)) from e
        return _sweep_result(params, raws, scenarios, keep)
    text = scenario.to_string("toml")
    report = _progress.reporter(progress, len(params), "sweep")
    futures = [executor.submit(_run_job, text, p, keep) for p in params]
    finished = 0
    try:
        for _ in concurrent.futures.as_completed(futures):
            finished += 1
            report(finished, len(params))
    except KeyboardInterrupt as e:
        for f in futures:
            f.cancel()
        got = [i for i, f in enumerate(futures)
               if f.done() and not f.cancelled() and f.exception() is None]
        raise Interrupted(len(got), len(params), result=_sweep_result(
            [params[i] for i in got], [futures[i].result() for i in got], None, keep,
            remote=True)) from e
    finally:
        report.close()
    return _sweep_result(params, [f.result() for f in futures], None, keep, remote=True)


def _sweep_result(params: list[dict[str, Any]], results: list[Any],
                  scenarios: list[Scenario] | None, keep: bool, *,
                  remote: bool = False) -> SweepResult:
    """A :class:`SweepResult` from raw batch dicts (``remote=False``) or executor results."""
    if remote:
        if keep:
            recordings = list(results)
            return SweepResult(params, [r.summary for r in recordings], recordings,
                               [r.end for r in recordings])
        return SweepResult(params, [dict(r["summary"]) for r in results], [],
                           [str(r["end"]) for r in results])
    assert scenarios is not None
    recordings = ([Recording._from_raw(r, s) for r, s in zip(results, scenarios)]
                  if keep else [])
    return SweepResult(params, [dict(r["summary"]) for r in results], recordings,
                       [str(r["end"]) for r in results])


class Simulation(_native.Simulation):
    """A simulation of a scenario at its start posture, t = 0, stepped by the caller (the
    viewer, the gym environment), with live changes (posture, obstacles, goals, gains) and
    :meth:`state` snapshots for drawing.

    ``record=False`` keeps no per-tick signals (events are still kept), so a simulation can
    step forever in constant memory. ``rerun`` logs it live to rerun
    (:class:`braitenberg.logs.RerunLive`; ``True`` opens a viewer, a path saves an ``.rrd``):
    the world, then the state after every ``step``/``run_for``/``run`` call.

    The methods are those of ``braitenberg._native.Simulation`` (the Rust simulator's
    binding); this class adds :meth:`recording` and the live logging.

    Raises:
        ScenarioError: the scenario does not validate.
        TypeError: ``scenario`` is not a :class:`Scenario`.
        ImportError: ``rerun`` without the rerun-sdk package.
    """

    __slots__ = ("_live",)

    def __new__(cls, scenario: Scenario, record: bool = True,
                rerun: bool | str | os.PathLike[str] = False) -> Self:
        return super().__new__(cls, scenario, record)

    def __init__(self, scenario: Scenario, record: bool = True,
                 rerun: bool | str | os.PathLike[str] = False) -> None:
        """Builds the simulation of ``scenario``; with ``rerun``, starts the live log."""
        self._live: Any = None
        if rerun is not False:
            from braitenberg.logs import RerunLive

            self._live = RerunLive(self, rerun)

    def _logged(self, outcome: str) -> str:
        if self._live is not None:
            self._live.log(self)
        return outcome

    # The stepping methods, logged when live.
    @_doc_of(_native.Simulation.step)
    def step(
        self,
        n: int = 1,
        command: Sequence[float] | npt.NDArray[Any] | Mapping[str, float] | None = None,
        until_contact: bool = False,
    ) -> str:
        return self._logged(super().step(n, command, until_contact))

    @_doc_of(_native.Simulation.run_for)
    def run_for(self, seconds: float) -> str:
        return self._logged(super().run_for(seconds))

    @_doc_of(_native.Simulation.run)
    def run(self) -> str:
        return self._logged(super().run())

    def recording(self) -> Recording:
        """A copy of what was recorded so far."""
        return Recording._from_raw(self._recording_raw(), self.scenario)
