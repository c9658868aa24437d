"""The simulator of the thesis: scenarios, runs, recordings, sweeps and stepwise simulation.

The simulator is the Rust crate ``braitenberg-sim``; this module wraps its bindings
(``braitenberg._native.Scenario`` / ``Simulation``) and adds what Python is good at: numpy
recordings, files (``.npz``, ``.csv``, ``.parquet``), pandas, and sweeps on any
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
from collections.abc import Iterable, Iterator, Mapping, Sequence
from typing import Any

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

_F64 = npt.NDArray[np.float64]


def _plain(v: Any) -> Any:
    """numpy scalars and arrays (also inside dicts and lists) as Python numbers and lists."""
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    return v


class Scenario:
    """A validated-on-demand simulation scenario (immutable; changes return a new one).

    Build one with :meth:`builtin` (a scenario that ships), :meth:`load`, :meth:`from_str` or
    :meth:`from_dict`; the structure is that of the scenario files
    (``braitenberg.data.scenario_text(name)`` shows the built-in ones; the format is
    documented in ``crates/sim/src/scenario.rs`` of the source repository). Equal
    scenarios compare equal; scenarios pickle as their TOML text.
    """

    __slots__ = ("_native",)

    def __init__(self, native: _native.Scenario) -> None:
        """Wraps a native scenario (use :meth:`load`, :meth:`from_str` or :meth:`from_dict`)."""
        if not isinstance(native, _native.Scenario):
            raise TypeError(
                "Scenario(...) wraps a native scenario; use Scenario.load(path), "
                "Scenario.from_str(text) or Scenario.from_dict(d)"
            )
        self._native = native

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Scenario:
        """Reads a scenario file (``.toml``, ``.json``, ``.yaml`` / ``.yml``).

        Raises:
            FileNotFoundError, PermissionError, IsADirectoryError, OSError: the file cannot be
                read (``filename`` is the path), as for every file the package reads;
            ScenarioError: unknown extension (``kind == "unknown_format"``), malformed text or
                unknown key (``"parse"``), a NaN or infinite number (``"invalid_field"``,
                ``field`` its path).
        """
        return cls(_native.Scenario.load(os.fspath(path)))

    @classmethod
    def builtin(cls, name: str) -> Scenario:
        """A scenario that ships with the package, by name (``"navigate"``, ``"avoid_gain"``,
        ...; a ``.toml`` suffix is allowed): :func:`braitenberg.data.scenario`, which this
        calls; :func:`braitenberg.data.scenarios` lists the names.

        Raises:
            braitenberg.data.UnknownNameError: no such scenario (a ``KeyError`` and
                ``ValueError``; the message lists the scenarios that ship).
        """
        from braitenberg import data  # data imports this module

        return cls(data.scenario(name)._native)

    @classmethod
    def from_str(cls, text: str, format: str = "toml") -> Scenario:
        """Parses scenario text in ``format`` (``"toml"``, ``"json"`` or ``"yaml"``).

        Raises:
            ScenarioError: as :meth:`load`.
        """
        return cls(_native.Scenario.from_str(text, format))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Scenario:
        """A scenario from a dict of the same structure as the TOML file.

        Raises:
            ScenarioError: an unknown or missing key, a wrong type, a NaN or infinite number
                (``kind == "invalid_field"``, ``field`` its path).
            TypeError: ``d`` is not a mapping.
        """
        if not isinstance(d, Mapping):
            raise TypeError(
                "Scenario.from_dict takes a mapping with the structure of a scenario file, "
                f"not {type(d).__name__}; for a file use Scenario.load(path)")
        return cls(_native.Scenario.from_dict(_plain(dict(d))))

    def to_dict(self) -> dict[str, Any]:
        """The scenario as a dict (the structure of the TOML file, defaults filled in)."""
        d: dict[str, Any] = self._native.to_dict()
        return d

    def to_string(self, format: str = "toml") -> str:
        """The scenario as text in ``format`` (``"toml"``, ``"json"`` or ``"yaml"``)."""
        return self._native.to_string(format)

    def with_overrides(self, overrides: Mapping[str, Any]) -> Scenario:
        """A new, validated scenario with values replaced by path.

        Paths are dotted and indexed keys into :meth:`to_dict`: ``"gains.avoid_obstacle"``,
        ``"seed"``, ``"behaviors[1].variant"``, ``"world.obstacles[0].at_m[1]"``. Missing
        table keys are created (a gain for a behaviour that had the default 1).

        Raises:
            ScenarioError: a path through a non-table or past the end of a list, a value of
                the wrong type, or a scenario that no longer validates; ``field`` names it.
        """
        return Scenario(self._native.with_overrides(_plain(dict(overrides))))

    def validate(self) -> None:
        """Checks everything by building the simulation.

        Raises:
            ScenarioError: the first problem, ``field`` naming it.
        """
        self._native.validate()

    @property
    def name(self) -> str:
        """The scenario's name."""
        return self._native.name

    @property
    def description(self) -> str:
        """The scenario's free-text description."""
        return self._native.description

    @property
    def dt_s(self) -> float:
        """The fixed step [s]."""
        return self._native.dt_s

    @property
    def duration_s(self) -> float:
        """The time limit [s]."""
        return self._native.duration_s

    @property
    def seed(self) -> int:
        """The seed (sonar noise, wander behaviours)."""
        return self._native.seed

    @property
    def footprint_radius_m(self) -> float:
        """Radius [m] of the smallest disc around the body origin that holds the footprint."""
        return self._native.footprint_radius_m

    def world_geometry(self) -> dict[str, Any]:
        """The world for drawing.

        ``{"walls": [[[x0, y0], [x1, y1]], ...], "obstacles": [{"kind", "center", "radius",
        "points"}], "goals": [{"at", "radius"}], "targets": [{...description, "position"}],
        "bounds": [xmin, ymin, xmax, ymax]}``; every wall is given as its segments, targets
        at t = 0, and the bounds include the robot's start.
        """
        return self._native.world_geometry()

    def sensor_layout(self) -> dict[str, list[dict[str, Any]]]:
        """The sonars in the body frame.

        ``{"obstacle": [...], "wall": [...]}``, each entry ``{"name", "x_m", "y_m",
        "angle_rad", "beam_rad", "max_range_m"}``.
        """
        return self._native.sensor_layout()

    def run(self) -> Recording:
        """Runs the scenario to its end (see :func:`run`)."""
        return run(self)

    def __eq__(self, other: object) -> bool:
        """Whether two scenarios hold the same values."""
        if not isinstance(other, Scenario):
            return NotImplemented
        return bool(self._native == other._native)

    def __hash__(self) -> int:
        """Scenarios hash by their JSON text."""
        return hash(self.to_string("json"))

    def __repr__(self) -> str:
        """``Scenario(name=..., dt_s=..., ...)``."""
        return repr(self._native)

    def __reduce__(self) -> tuple[Any, tuple[str, str]]:
        """Pickles as the TOML text."""
        return (Scenario.from_str, (self.to_string("toml"), "toml"))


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
    def _from_raw(cls, raw: Mapping[str, Any], scenario: Scenario | None) -> Recording:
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


def _native_of(scenario: Scenario) -> _native.Scenario:
    if not isinstance(scenario, Scenario):
        raise TypeError(
            f"expected a braitenberg.sim.Scenario, got {type(scenario).__name__} "
            "(make one with Scenario.load / from_str / from_dict)"
        )
    return scenario._native


def run(scenario: Scenario) -> Recording:
    """Runs ``scenario`` to its time limit or end condition (without the GIL).

    Raises:
        ScenarioError: the scenario does not validate (``field`` names the problem).
        SimulationError: the drive refused a command.
    """
    return Recording._from_raw(_native_of(scenario).run_raw(), scenario)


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


def _batch_raw(natives: list[Any], threads: int | None, keep: bool,
               progress: _progress.ProgressArg, desc: str,
               signals: Sequence[str] | None = None) -> list[Any]:
    """``_native.run_batch_raw`` with a progress reporter; on Ctrl-C, raises
    ``KeyboardInterrupt`` carrying ``partial`` (``None`` where unfinished)."""
    if signals is not None:
        if isinstance(signals, str):
            raise TypeError(f"signals must be a list of signal names, not the string "
                            f"{signals!r}: write [{signals!r}]")
        signals = [str(x) for x in signals]
    report = _progress.reporter(progress, len(natives), desc)
    try:
        return list(_native.run_batch_raw(natives, threads, keep, report, signals))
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
        raws = _batch_raw([_native_of(s) for s in scns], threads, True, progress, "runs",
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
    native = _native_of(scenario)
    params = _grid(grid)
    scenarios = [Scenario(native.with_overrides(p)) for p in params]  # every error up front
    keep = bool(keep_recordings)
    if executor is None:
        try:
            raws: list[Any] = _batch_raw([s._native for s in scenarios], threads, keep,
                                         progress, "sweep")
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


class Simulation:
    """A simulation stepped by the caller (the viewer, the gym environment).

    ``record=False`` keeps no per-tick signals (events are still kept), so a simulation can
    step forever in constant memory. ``rerun`` logs it live to rerun
    (:class:`braitenberg.logs.RerunLive`; ``True`` opens a viewer, a path saves an ``.rrd``):
    the world, then the state after every ``step``/``run_for``/``run`` call.

    Raises:
        ScenarioError: the scenario does not validate.
        ImportError: ``rerun`` without the rerun-sdk package.
    """

    __slots__ = ("_native", "_scenario", "_live")

    def __init__(self, scenario: Scenario, record: bool = True,
                 rerun: bool | str | os.PathLike[str] = False) -> None:
        """Builds the simulation of ``scenario`` at its start posture, t = 0."""
        self._native = _native.Simulation(_native_of(scenario), record)
        self._scenario = scenario
        self._live: Any = None
        if rerun is not False:
            from braitenberg.logs import RerunLive

            self._live = RerunLive(self, rerun)

    def _logged(self, outcome: str) -> str:
        if self._live is not None:
            self._live.log(self)
        return outcome

    def step(
        self,
        n: int = 1,
        command: Sequence[float] | npt.NDArray[Any] | Mapping[str, float] | None = None,
        until_contact: bool = False,
    ) -> str:
        """``n`` ticks (fewer if the run ends), without the GIL: ``"running"`` or ``"ended"``
        (why: :attr:`ended`). With ``until_contact`` no tick follows one that ends in contact
        (:attr:`in_contact`), so an agent can stop at the first contact in one call.

        ``command`` lets the caller (a learning agent, a replay) drive instead of the
        behaviours: ``(speed_mps, steer_rad[, yaw_rate_radps])`` or a dict of those keys
        (yaw rate 0 when left out) is the coordinated command of every one of the ``n``
        ticks. The simulator senses, steers, moves, checks collisions and goals and records
        as usual; the behaviour, gain and emotion columns of those ticks are NaN and the
        ``cmd.*`` columns hold the command. The coordinator's limits are not applied.

        Raises:
            ScenarioError: a command of the wrong length, an unknown or missing key, a
                non-number, NaN or an infinite value (``field`` names the entry).
            SimulationError: the drive refused a command.
        """
        return self._logged(self._native.step(n, command, until_contact))

    def obstacle_ranges(self) -> npt.NDArray[np.float64]:
        """The obstacle sonar ranges [m] at the current posture, in the ring's order (``inf``
        for no echo where the sonar model reports that). Read now if not yet read at this
        posture; the next tick uses the same reading, so looking changes no run. Much
        cheaper than :meth:`state`.
        """
        return self._native.obstacle_ranges()

    def wall_ranges(self) -> npt.NDArray[np.float64]:
        """The wall sensor ranges [m] at the current posture (as :meth:`obstacle_ranges`)."""
        return self._native.wall_ranges()

    @property
    def in_contact(self) -> bool:
        """Whether the footprint touched an object on the last tick (the contact episode
        marked by one ``"collision"`` event at its start is going on). Without
        ``stop_on_collision`` the robot slides along the contact instead of entering it."""
        return self._native.in_contact

    def run_for(self, seconds: float) -> str:
        """Steps for ``seconds`` (whole ticks; not limited by the scenario's time limit) or
        until the run ends: ``"running"`` or ``"ended"``.

        Raises:
            ScenarioError: ``seconds`` negative, NaN or infinite.
            SimulationError: the drive refused a command.
        """
        return self._logged(self._native.run_for(seconds))

    def run(self) -> str:
        """Steps to the time limit or the end; why it ended (``"time_limit"``,
        ``"collision"``, ``"goals_reached"``).

        Raises:
            SimulationError: the drive refused a command.
        """
        return self._logged(self._native.run())

    def reset(self) -> None:
        """Back to t = 0 at the initial posture (the scenario's start, or the last
        :meth:`set_posture`); moved obstacles and goals stay moved.

        Raises:
            ScenarioError: the initial posture now overlaps a moved obstacle.
        """
        self._native.reset()

    def set_posture(self, x_m: float, y_m: float, heading_rad: float) -> None:
        """Places the robot; also the posture :meth:`reset` returns to.

        Raises:
            ScenarioError: NaN/infinite, or the footprint would overlap an object
                (``kind == "start_in_collision"``).
        """
        self._native.set_posture(x_m, y_m, heading_rad)

    def move_obstacle(self, index: int, x_m: float, y_m: float) -> None:
        """Moves obstacle ``index`` (its centre; a polygon's vertex average) to ``(x_m, y_m)``.

        Raises:
            ScenarioError: no such obstacle (``kind == "no_such_object"``) or NaN.
        """
        self._native.move_obstacle(index, x_m, y_m)

    def move_goal(self, index: int, x_m: float, y_m: float) -> None:
        """Moves goal ``index`` to ``(x_m, y_m)``.

        Raises:
            ScenarioError: no such goal (``kind == "no_such_object"``) or NaN.
        """
        self._native.move_goal(index, x_m, y_m)

    def set_gain(self, name: str, value: float) -> None:
        """Sets behaviour ``name``'s gain from the next tick on (fixed gains only).

        Raises:
            ScenarioError: unknown behaviour, NaN/infinite gain, or emotions own the gains.
        """
        self._native.set_gain(name, value)

    @property
    def gains(self) -> dict[str, float]:
        """Each behaviour's current gain."""
        return dict(self._native.gains)

    @property
    def time_s(self) -> float:
        """Simulated time [s]."""
        return self._native.time_s

    @property
    def ticks(self) -> int:
        """Ticks done."""
        return self._native.ticks

    @property
    def posture(self) -> tuple[float, float, float]:
        """The robot's posture ``(x_m, y_m, heading_rad)``."""
        return self._native.posture

    @property
    def ended(self) -> str | None:
        """Why the run ended (``"time_limit"``, ``"collision"``, ``"goals_reached"``), or
        None while it runs."""
        return self._native.ended

    @property
    def scenario(self) -> Scenario:
        """The scenario this simulation was built from."""
        return self._scenario

    def state(self) -> dict[str, Any]:
        """A snapshot of the last tick for drawing.

        Keys: ``t_s``, ``ticks``, ``posture`` ``(x, y, heading)``, ``steer_angles_rad`` [4],
        ``wheel_speeds_radps`` [4], ``wheel_torques_nm`` [4], ``twist``,
        ``obstacle_sonars`` / ``wall_sonars`` (``[{"name", "range_m", "no_echo", "x_m",
        "y_m", "angle_rad" (world), "beam_rad", "max_range_m"}]``), ``goal_index`` and
        ``goal`` (position; None without goals), ``gains``, ``emotions``, ``behaviors``
        (``{name: {"raw": {...}, "gained": {...}}}``, components None where the behaviour
        commands nothing; ``"raw"``/``"gained"`` None before the first tick and after
        :meth:`reset`; the same with ``record=False``), ``cmd`` (the coordinated command),
        ``events_since_last_state`` and ``ended``. Every number is finite (JSON-ready) except infinite sonar ranges.
        """
        return self._native.state()

    def world_geometry(self) -> dict[str, Any]:
        """The current world for drawing (see :meth:`Scenario.world_geometry`): moved
        obstacles and goals, targets at the current time."""
        return self._native.world_geometry()

    def recording(self) -> Recording:
        """A copy of what was recorded so far."""
        return Recording._from_raw(self._native.recording_raw(), self._scenario)

    def __repr__(self) -> str:
        """``Simulation(scenario=..., t_s=..., ended=...)``."""
        return repr(self._native)
