"""The ``braitenberg`` command line (also ``python -m braitenberg``).

Subcommands::

    braitenberg run SCENARIO [--set PATH=VALUE ...] [--plot DIR] [--export FILE]
    braitenberg sweep SCENARIO --grid PATH=V1,V2,... [--grid ...] [--set ...] [--threads N]
                      [--out DIR]
    braitenberg fuzzy eval FILE [--input NAME=VALUE ...] [--csv FILE] [--out FILE]
    braitenberg fuzzy convert IN OUT [--dialect standard|fuzzylite|jfuzzylogic]
    braitenberg thesis --out DIR [--quiet] [--scenarios DIR] [--threads N]
    braitenberg view [SCENARIO] [--replay FILE.npz] [--host H] [--port P] [--allow-remote]
                     [--no-browser]

``SCENARIO`` is a scenario file (``.toml``, ``.json``, ``.yaml``; see ``scenarios/``). A fuzzy
``FILE`` is ``.fis`` (MATLAB), ``.fll`` (fuzzylite), ``.fcl`` (IEC 61131-7) or ``.json`` (the
engine's own description), or ``thesis:NAME`` for a built-in system of the thesis
(``thesis:two_sensor_example``, ``thesis:obstacle_avoidance``, ``thesis:move_to_goal``,
``thesis:move_to_goal_clear_ahead``, ``thesis:wall_following``).

Errors (a missing file, a bad value, a scenario field the simulator refuses) are printed as
one line on stderr and end the command with exit status 2, as do usage errors.
"""

from __future__ import annotations

import argparse
import csv
import io
import itertools
import json
import math
import os
import sys
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, NoReturn

__all__ = [
    "EXIT_ERROR",
    "flatten_summary",
    "load_system",
    "main",
    "parse_assignment",
    "parse_value",
    "save_system",
]

EXIT_ERROR = 2
_FUZZY_FORMATS = (".fis", ".fll", ".fcl", ".json")
_THESIS_SYSTEMS = (
    "two_sensor_example",
    "obstacle_avoidance",
    "move_to_goal",
    "move_to_goal_clear_ahead",
    "wall_following",
)


class CliError(ValueError):
    """A user error found by the command line itself (printed as one line, exit status 2)."""


#: The most worker threads ``--threads`` takes: far more than any machine's cores, far fewer
#: than would exhaust the process's threads.
MAX_THREADS = 1024


def _threads(text: str) -> int:
    """``--threads``: a whole number in 1..MAX_THREADS (argparse prints the message)."""
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if not 1 <= n <= MAX_THREADS:
        cores = os.cpu_count() or 1
        raise argparse.ArgumentTypeError(
            f"{text} must be from 1 to {MAX_THREADS} (this machine has {cores} cores; leave "
            "it out to use them all)")
    return n


# --- values and assignments -------------------------------------------------------------------


def parse_value(text: str) -> Any:
    """A command-line value: JSON when it parses (``2``, ``0.5``, ``true``, ``"x"``,
    ``[1, 2]``), ``nan``/``inf`` refused, anything else the plain string (``clear_ahead``)."""
    s = text.strip()
    low = s.lower()
    if low in ("nan", "+nan", "-nan", "inf", "+inf", "-inf", "infinity", "-infinity"):
        raise CliError(f"value {text!r} is not a finite number")
    try:
        value = json.loads(s, parse_constant=_refuse_constant)
    except (json.JSONDecodeError, CliError):
        return s
    return value


def _refuse_constant(name: str) -> NoReturn:
    raise CliError(f"value {name!r} is not a finite number")


def parse_assignment(text: str, option: str) -> tuple[str, str]:
    """``"path=value"`` -> ``("path", "value")``, with an error naming ``option`` otherwise."""
    path, sep, value = text.partition("=")
    if not sep or not path.strip():
        raise CliError(f"{option} {text!r}: expected PATH=VALUE, "
                       f"e.g. {option} gains.avoid_obstacle=2")
    return path.strip(), value


def _assignments(items: Sequence[str] | None, option: str) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for item in items or []:
        path, value = parse_assignment(item, option)
        out[path] = parse_value(value)
    return out


def _count(items: Sequence[Any], noun: str) -> str:
    return f"{len(items)} {noun}" + ("" if len(items) == 1 else "s")


def _existing_file(path: str, what: str) -> Path:
    p = Path(path)
    if not p.exists():
        raise FileNotFoundError(f"{what} {path!r} does not exist")
    if not p.is_file():
        raise IsADirectoryError(f"{what} {path!r} is not a file")
    return p


# --- fuzzy files ------------------------------------------------------------------------------


def load_system(spec: str) -> Any:
    """A fuzzy system from ``thesis:NAME`` or a file, by extension (.fis/.fll/.fcl/.json)."""
    from braitenberg.fuzzy import FuzzySystem, thesis

    if spec.startswith("thesis:"):
        name = spec.split(":", 1)[1]
        if name not in _THESIS_SYSTEMS:
            raise CliError(f"unknown thesis system {name!r}; choose one of "
                           f"{', '.join('thesis:' + n for n in _THESIS_SYSTEMS)}")
        return getattr(thesis, name)()
    path = _existing_file(spec, "fuzzy system file")
    ext = path.suffix.lower()
    if ext not in _FUZZY_FORMATS:
        raise CliError(f"{spec}: unknown fuzzy file format {ext or '(no extension)'!r}; use "
                       f"{', '.join(_FUZZY_FORMATS)}")
    if ext == ".json":
        return FuzzySystem.from_json(path.read_text(encoding="utf-8"))
    loader = getattr(FuzzySystem, "load", None)
    if loader is None:
        raise CliError(f"{spec}: this build of braitenberg cannot read {ext} files "
                       "(FuzzySystem.load is missing); rebuild it with `make python-build`")
    return loader(str(path))


def save_system(system: Any, spec: str, dialect: str | None = None) -> None:
    """Writes ``system`` to ``spec`` in the format its extension names (an ``.fcl`` file in
    ``dialect``: ``standard``, ``fuzzylite`` or ``jfuzzylogic``)."""
    path = Path(spec)
    ext = path.suffix.lower()
    if dialect is not None and dialect != "standard" and ext != ".fcl":
        raise CliError(f"{spec}: --dialect {dialect} is for .fcl files; .fis, .fll and .json "
                       "have one dialect each")
    if ext not in _FUZZY_FORMATS:
        raise CliError(f"{spec}: unknown fuzzy file format {ext or '(no extension)'!r}; use "
                       f"{', '.join(_FUZZY_FORMATS)}")
    if not path.parent.is_dir():
        raise FileNotFoundError(f"{spec}: folder {str(path.parent)!r} does not exist")
    if ext == ".json":
        path.write_text(system.to_json(indent=2) + "\n", encoding="utf-8")
        return
    saver = getattr(system, "save", None)
    if saver is None:
        raise CliError(f"{spec}: this build of braitenberg cannot write {ext} files "
                       "(FuzzySystem.save is missing); rebuild it with `make python-build`")
    if dialect is None:
        saver(str(path))
    else:
        saver(str(path), dialect=dialect)


def _fmt(x: float) -> str:
    return repr(float(x))


def _fuzzy_eval(args: argparse.Namespace) -> int:
    import numpy as np

    system = load_system(args.file)
    names = list(system.inputs)
    outs = list(system.outputs)
    if args.csv is None:
        given = {}
        for item in args.input or []:
            name, value = parse_assignment(item, "--input")
            if name not in system.inputs:
                raise CliError(f"--input {item!r}: system {system.name!r} has no input {name!r}; "
                               f"its inputs are {', '.join(names)}")
            try:
                given[name] = float(value)
            except ValueError:
                raise CliError(f"--input {item!r}: {value!r} is not a number") from None
        missing = [n for n in names if n not in given]
        if missing:
            raise CliError(f"missing --input for {', '.join(missing)} (system {system.name!r} "
                           f"has inputs {', '.join(names)}); or pass --csv FILE")
        result = system.evaluate(**given)
        for name in outs:
            print(f"{name} = {_fmt(result[name])}")
        return 0
    if args.input:
        raise CliError("give either --input NAME=VALUE or --csv FILE, not both")
    src = sys.stdin if args.csv == "-" else None
    # utf-8-sig: Excel's "CSV UTF-8" starts with a byte-order mark
    text = src.read() if src is not None else _existing_file(args.csv, "CSV file").read_text(
        encoding="utf-8-sig")
    text = text.removeprefix("\ufeff")
    reader = csv.reader(io.StringIO(text))
    try:
        header = [h.strip() for h in next(reader)]
    except StopIteration:
        raise CliError(f"CSV file {args.csv!r} is empty; it needs a header row naming the "
                       f"inputs ({', '.join(names)})") from None
    missing = [n for n in names if n not in header]
    if missing:
        raise CliError(f"CSV file {args.csv!r}: no column for input(s) {', '.join(missing)}; "
                       f"the header has {', '.join(header) or '(nothing)'}")
    for n in names:
        where = [i + 1 for i, h in enumerate(header) if h == n]
        if len(where) > 1:
            raise CliError(f"CSV file {args.csv!r}: input {n!r} has {len(where)} columns "
                           f"({', '.join(map(str, where))}); keep one")
    cols = [header.index(n) for n in names]
    rows: list[list[str]] = []
    values: list[list[float]] = []
    for line_no, row in enumerate(reader, start=2):
        if not row or all(not c.strip() for c in row):
            continue
        if len(row) != len(header):
            raise CliError(f"CSV file {args.csv!r}, line {line_no}: {len(row)} fields, the header "
                           f"has {len(header)}")
        try:
            values.append([float(row[c]) for c in cols])
        except ValueError:
            bad = next(row[c] for c in cols if not _is_float(row[c]))
            raise CliError(f"CSV file {args.csv!r}, line {line_no}: {bad!r} is not a number") \
                from None
        rows.append(row)
    array = np.asarray(values, dtype=np.float64).reshape(len(values), len(names))
    try:
        result = system.evaluate_array(array) if len(values) else np.empty((0, len(outs)))
    except ValueError:
        for i, vals in enumerate(values):  # find the row the engine refuses
            try:
                system.evaluate_values(vals)
            except ValueError as e:
                raise CliError(f"CSV file {args.csv!r}, data row {i + 1}: {e}") from None
        raise
    result = np.asarray(result).reshape(len(values), len(outs))
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(header + outs)
    for row, out in zip(rows, result):
        writer.writerow(row + [_fmt(v) for v in out])
    if args.out:
        out_path = Path(args.out)
        if not out_path.parent.is_dir():
            raise FileNotFoundError(f"--out {args.out!r}: folder {str(out_path.parent)!r} "
                                    "does not exist")
        out_path.write_text(buf.getvalue(), encoding="utf-8")
        print(f"{len(rows)} rows -> {args.out}", file=sys.stderr)
    else:
        sys.stdout.write(buf.getvalue())
    return 0


def _is_float(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True


def _fuzzy_convert(args: argparse.Namespace) -> int:
    src, dst = Path(args.input), Path(args.output)
    if src.resolve() == dst.resolve() or (dst.exists() and src.exists() and src.samefile(dst)):
        raise CliError(f"fuzzy convert {args.input} {args.output}: the output is the input "
                       "file; give another output name")
    system = load_system(args.input)
    save_system(system, args.output, args.dialect)
    print(f"{args.input} -> {args.output} ({system.name}: {_count(system.inputs, 'input')}, "
          f"{_count(system.outputs, 'output')}, {_count(system.rules, 'rule')})")
    return 0


# --- runs -------------------------------------------------------------------------------------


def flatten_summary(summary: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """A run summary as flat columns (``emotion_activations.hunger``, ``final_posture.x_m``)."""
    out: dict[str, Any] = {}
    for key, value in summary.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            out.update(flatten_summary(value, name + "."))
        elif isinstance(value, (list, tuple)):
            for i, v in enumerate(value):
                out[f"{name}.{i}"] = v
        else:
            out[name] = value
    return out


def _num(v: Any, digits: int = 3) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return f"{v:.{digits}f}"
    return str(v)


def _print_summary(name: str, rec: Any, wall_s: float) -> None:
    s = rec.summary
    lines = [
        ("scenario", name),
        ("end", s.get("end")),
        ("simulated", f"{_num(s.get('duration_s'), 2)} s in {_num(s.get('ticks'))} ticks "
                      f"({wall_s:.2f} s wall time)"),
        ("collisions", f"{s.get('collisions')} (first at {_num(s.get('first_collision_s'), 2)} s)"),
        ("goals reached",
         f"{s.get('goals_reached')} (first at {_num(s.get('first_goal_s'), 2)} s)"),
        ("min clearance", f"{_num(s.get('min_clearance_m'))} m (obstacles "
                          f"{_num(s.get('min_obstacle_clearance_m'))} m)"),
        ("mean wall clearance", f"{_num(s.get('mean_wall_clearance_m'))} m"),
        ("distance", f"{_num(s.get('distance_m'), 2)} m"),
        ("energy", f"{_num(s.get('energy_j'), 2)} J"),
        ("peak wheel torque", f"{_num(s.get('peak_wheel_torque_nm'), 2)} N m"),
        ("reversals", f"steer {_num(s.get('steer_reversals_per_s'), 2)} /s, "
                      f"wheels {_num(s.get('wheel_reversals_per_s'), 2)} /s"),
    ]
    emotions = s.get("emotion_activations") or {}
    if emotions:
        lines.append(("emotion activations", ", ".join(f"{k}={v}" for k, v in emotions.items())))
    width = max(len(k) for k, _ in lines)
    for k, v in lines:
        print(f"{k:<{width}}  {v}")


def _builtin_scenario_name(arg: str) -> str | None:
    """The built-in scenario ``arg`` names when it is not a file: a bare name such as
    ``avoid_gain`` or ``avoid_gain.toml``, no folder (a file of that name wins)."""
    from braitenberg import data

    if Path(arg).exists() or Path(arg).name != arg:
        return None
    stem = arg[: -len(".toml")] if arg.endswith(".toml") else arg
    return stem if stem in data.scenarios() else None


def _scenario_file(path: str) -> Path:
    """``path`` as an existing scenario file; a missing one is a FileNotFoundError that lists
    the built-in names a pip user can give instead."""
    try:
        return _existing_file(path, "scenario file")
    except FileNotFoundError as e:
        from braitenberg import data

        raise FileNotFoundError(
            f"{e}; give a file, or one of the built-in scenarios: {', '.join(data.scenarios())}"
        ) from None


def _load_scenario(path: str, sets: Mapping[str, Any]) -> Any:
    from braitenberg import BraitenbergError, data, sim

    builtin = _builtin_scenario_name(path)
    if builtin is not None:
        scn = data.scenario(builtin)
        return scn.with_overrides(dict(sets)) if sets else scn
    file = _scenario_file(path)
    try:
        scn = sim.Scenario.load(str(file))
    except (BraitenbergError, ValueError) as e:
        if str(file) in str(e) or file.name in str(e):
            raise
        raise CliError(f"{file}: {e}") from e
    if sets:
        scn = scn.with_overrides(dict(sets))
    return scn


def _check_export(path: str) -> Path:
    p = Path(path)
    if p.suffix.lower() not in (".csv", ".parquet", ".npz"):
        raise CliError(f"--export {path!r}: unknown format {p.suffix or '(no extension)'!r}; use "
                       ".csv, .parquet or .npz")
    # Made when the recording is saved, like --plot's and --out's folders; a file in the way
    # of the folder is refused before the run.
    for folder in (p.parent, *p.parent.parents):
        if folder.exists():
            if not folder.is_dir():
                raise NotADirectoryError(f"--export {path!r}: {str(folder)!r} is a file, "
                                         "not a folder")
            break
    return p


def plot_run(rec: Any, out: Path, stem: str) -> list[Path]:
    """The standard pictures of one run into ``out``: world, sensors, emotions, kinematics."""
    from braitenberg import plot

    out.mkdir(parents=True, exist_ok=True)
    written = [out / f"{stem}_world.png"]
    plot.world(rec, save=written[-1])
    if rec.obstacle_sonar_names and rec.behavior_names:
        written.append(out / f"{stem}_sensors.png")
        plot.sensor_outputs(rec, save=written[-1])
    if rec.wall_sonar_names and "wall_following" in rec.behavior_names:
        written.append(out / f"{stem}_wall_sensors.png")
        plot.sensor_outputs(rec, [f"wall_sonar.{n}_m" for n in rec.wall_sonar_names],
                            "wall_following", save=written[-1])
    if rec.emotion_names:
        written.append(out / f"{stem}_emotions.png")
        plot.emotions(rec, gains=True, save=written[-1])
    written.append(out / f"{stem}_kinematics.png")
    plot.kinematics(rec, save=written[-1])
    return written


def _run(args: argparse.Namespace) -> int:
    from braitenberg import sim

    sets = _assignments(args.set, "--set")
    export = _check_export(args.export) if args.export else None
    scn = _load_scenario(args.scenario, sets)
    started = time.perf_counter()
    rec = sim.run(scn)
    wall = time.perf_counter() - started
    _print_summary(scn.name, rec, wall)
    if export is not None:
        export.parent.mkdir(parents=True, exist_ok=True)
        rec.save(str(export))
        print(f"recording -> {export}")
    if args.plot:
        for p in plot_run(rec, Path(args.plot), _safe(scn.name)):
            print(f"plot -> {p}")
    if args.mcap or args.rerun_save or args.rerun:
        from braitenberg import logs

        try:
            if args.mcap:
                logs.to_mcap(rec, args.mcap)
                print(f"mcap -> {args.mcap}")
            if args.rerun_save or args.rerun:
                logs.to_rerun(rec, args.rerun_save, spawn=args.rerun)
                if args.rerun_save:
                    print(f"rerun -> {args.rerun_save}")
        except ImportError as e:
            raise CliError(str(e)) from None
    return 0


def _refuse_to_overwrite(out: Path, names: Sequence[str], overwrite: bool) -> None:
    """A clean error if any of ``names`` is already in ``out`` and ``--overwrite`` is off."""
    if overwrite:
        return
    taken = [n for n in names if (out / n).exists()]
    if taken:
        raise CliError(f"{out}: {', '.join(taken)} exist already: choose another --out "
                       "folder or pass --overwrite")


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name) or "run"


def _grid(items: Sequence[str]) -> dict[str, list[Any]]:
    grid: dict[str, list[Any]] = {}
    for item in items:
        path, values = parse_assignment(item, "--grid")
        parts = [v for v in values.split(",") if v.strip()]
        if not parts:
            raise CliError(f"--grid {item!r}: no values; expected PATH=V1,V2,...")
        if path in grid:
            raise CliError(f"--grid {path!r} given twice")
        grid[path] = [parse_value(v) for v in parts]
    return grid


def _sweep(args: argparse.Namespace) -> int:
    from braitenberg import plot, sim

    sets = _assignments(args.set, "--set")
    grid = _grid(args.grid)
    base = _load_scenario(args.scenario, sets)
    keys = list(grid)
    params = [dict(zip(keys, combo)) for combo in itertools.product(*(grid[k] for k in keys))]
    scenarios = [base.with_overrides(p) for p in params]
    if args.out:
        stem = _safe(base.name)
        _refuse_to_overwrite(Path(args.out), (f"{stem}_sweep.csv", f"{stem}_sweep.png"),
                             args.overwrite)
    started = time.perf_counter()
    interrupted: sim.Interrupted | None = None
    try:
        # the table needs the summaries, the overlay the paths: keep only those signals, so a
        # sweep of long runs stays within memory
        recs = sim.run_batch(scenarios, threads=args.threads, progress=args.progress,
                             signals=["x_m", "y_m", "heading_rad"])
    except sim.Interrupted as e:
        # keep what finished: the table and files of those runs, then exit 130 (SIGINT)
        interrupted = e
        kept = [(p, r) for p, r in zip(params, e.recordings) if r is not None]
        params = [p for p, _ in kept]
        recs = [r for _, r in kept]
    wall = time.perf_counter() - started
    if interrupted is not None and not recs:
        print(f"interrupted: none of the {interrupted.total} runs finished; nothing written",
              file=sys.stderr)
        return 130
    rows = [{**p, **flatten_summary(r.summary)} for p, r in zip(params, recs)]
    columns: list[str] = []
    for row in rows:
        columns.extend(c for c in row if c not in columns)
    shown = keys + [c for c in ("end", "duration_s", "collisions", "goals_reached",
                                "min_obstacle_clearance_m", "mean_wall_clearance_m",
                                "distance_m") if c in columns]
    table = [[_num(row.get(c)) if not isinstance(row.get(c), str) else row[c] for c in shown]
             for row in rows]
    widths = [max(len(c), *(len(r[i]) for r in table)) for i, c in enumerate(shown)]
    print("  ".join(c.rjust(w) for c, w in zip(shown, widths)))
    for r in table:
        print("  ".join(v.rjust(w) for v, w in zip(r, widths)))
    print(f"{len(recs)} runs in {wall:.2f} s wall time")
    if args.out:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        stem = _safe(base.name)
        with open(out / f"{stem}_sweep.csv", "w", newline="", encoding="utf-8") as f:
            w = csv.DictWriter(f, fieldnames=columns, lineterminator="\n")
            w.writeheader()
            for row in rows:
                w.writerow({k: row.get(k, "") for k in columns})
        labels = [", ".join(f"{k}={v}" for k, v in p.items()) for p in params]
        plot.overlay(recs, labels=labels, save=out / f"{stem}_sweep.png",
                     title=f"{base.name}: sweep of {', '.join(keys)}")
        print(f"table -> {out / (stem + '_sweep.csv')}")
        print(f"plot -> {out / (stem + '_sweep.png')}")
    if interrupted is not None:
        print(f"interrupted: {interrupted.done} of {interrupted.total} runs finished; the table"
              + (" and files hold" if args.out else " holds") + " those runs", file=sys.stderr)
        return 130
    return 0


def _thesis(args: argparse.Namespace) -> int:
    from braitenberg import thesis

    _refuse_to_overwrite(Path(args.out), thesis.OUTPUTS, args.overwrite)

    report = thesis.run_thesis(Path(args.out), quiet=args.quiet, scenarios=args.scenarios,
                                threads=args.threads)
    print(f"report -> {report.markdown}")
    print(f"report -> {report.html}")
    print(f"{report.headline()} ({report.wall_s:.1f} s)")
    return 0


def _positive_int(text: str) -> int:
    """A whole number >= 1 (argparse prints the message)."""
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"{text} must be >= 1")
    return n


def _dask_executor(address: str | None) -> Any:
    """A Dask executor on the scheduler at ``address`` (``--dask``), or None."""
    if address is None:
        return None
    try:
        from dask.distributed import Client
    except ImportError:
        raise CliError("--dask needs dask.distributed: pip install 'braitenberg[distributed]'"
                       ) from None
    try:
        return Client(address, timeout=30).get_executor()
    except (OSError, TimeoutError) as e:
        raise CliError(f"--dask {address}: cannot reach the scheduler ({e})") from None


def _bench_nav(args: argparse.Namespace) -> int:
    from braitenberg import nav

    if args.preset is None:
        preset = nav.navigate_preset()
    else:
        preset = _load_scenario(args.preset, {})
    preset = nav.variant(preset, drive=args.drive, sensors=args.sensors)
    chosen = args.family or ["barn"]
    families = list(nav.FAMILIES) if "all" in chosen else list(dict.fromkeys(chosen))
    out = Path(args.out)
    _refuse_to_overwrite(out, nav.OUTPUTS, args.overwrite)
    started = time.perf_counter()
    result = nav.bench(preset, families=families, count=args.worlds, seed=args.seed,
                       footprint_radius_m=args.footprint_radius, threads=args.threads,
                       executor=_dask_executor(args.dask))
    wall = time.perf_counter() - started
    paths = nav.write(preset, result, out, samples=args.samples, overwrite=True)
    print(nav.table_markdown(result), end="")
    print(f"{len(result.runs)} runs in {wall:.2f} s wall time; "
          f"table -> {paths['table.md']}, runs -> {paths['runs.csv']}")
    return 0


#: ``braitenberg tune``'s default search space (the navigate preset's free-direction keys).
TUNE_SPACE = {
    "behaviors[0].clear_m": (0.3, 1.5),
    "behaviors[0].soft_weight": (0.2, 1.0),
    "behaviors[0].goal_weight": (0.4, 1.0),
    "behaviors[0].steady_weight": (0.0, 0.9),
    "behaviors[0].patience_s": (1.5, 8.0),
}


def _space(items: Sequence[str] | None) -> dict[str, tuple[float, float]]:
    if not items:
        return dict(TUNE_SPACE)
    out: dict[str, tuple[float, float]] = {}
    for it in items:
        path, sep, rng = it.partition("=")
        lo, sep2, hi = rng.partition(":")
        try:
            bounds = (float(lo), float(hi))
        except ValueError:
            bounds = (math.nan, math.nan)
        if not sep or not sep2 or not path.strip() or not all(map(math.isfinite, bounds)):
            raise CliError(f"--param {it!r}: expected PATH=LOW:HIGH with numbers "
                           "(behaviors[0].clear_m=0.3:1.5)")
        out[path.strip()] = bounds
    return out


def _tune(args: argparse.Namespace) -> int:
    from braitenberg import nav

    preset = nav.navigate_preset() if args.preset is None else _load_scenario(args.preset, {})
    chosen = args.family or list(nav.FAMILIES)
    families = list(nav.FAMILIES) if "all" in chosen else list(dict.fromkeys(chosen))
    if args.test_seed == args.seed:
        raise CliError(f"--test-seed {args.test_seed} is the training --seed: judge the tuned "
                       "preset on worlds it was not tuned on")
    out = Path(args.out)
    names = ("tuned.toml", "history.csv", "table.md")
    if not args.overwrite and any((out / n).exists() for n in names):
        raise CliError(f"{out}: results exist already: choose another --out folder or pass "
                       "--overwrite")
    started = time.perf_counter()
    result = nav.tune(preset, _space(args.param), families=families, count=args.worlds,
                      seed=args.seed, generations=args.generations,
                      population=args.population, footprint_radius_m=args.footprint_radius,
                      threads=args.threads, executor=_dask_executor(args.dask))
    test = {}
    for label, p in (("before", preset), ("tuned", result.preset)):
        test[label] = nav.bench(p, families=families, count=args.worlds, seed=args.test_seed,
                                footprint_radius_m=args.footprint_radius,
                                threads=args.threads).tables
    out.mkdir(parents=True, exist_ok=True)
    (out / "tuned.toml").write_text(result.preset.to_string("toml"), encoding="utf-8")
    with open(out / "history.csv", "w", newline="", encoding="utf-8") as fh:
        wr = csv.DictWriter(fh, fieldnames=list(result.history[0]))
        wr.writeheader()
        wr.writerows(result.history)
    lines = [f"Tuned on seed {args.seed}, judged on seed {args.test_seed} "
             f"({args.worlds} worlds per family).", "",
             "| family | preset | success | collision | timeout | metric |", "|---|---|---|---|---|---|"]
    for f in families:
        for label in ("before", "tuned"):
            t = test[label][f]
            lines.append(f"| {f} | {label} | {t['success']:.3f} | {t['collision']:.3f} | "
                         f"{t['timeout']:.3f} | {t['metric']:.4f} |")
    lines += ["", "Best values: " + ", ".join(f"{k} = {v:.4g}" for k, v in result.best.items())]
    (out / "table.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
    print("\n".join(lines))
    print(f"training score {result.train_score:.4f} after {len(result.history)} evaluations "
          f"({time.perf_counter() - started:.1f} s); tuned preset -> {out / 'tuned.toml'}")
    return 0


def _view(args: argparse.Namespace) -> int:
    scenario: Any = args.scenario
    if scenario is not None:
        builtin = _builtin_scenario_name(scenario)
        if builtin is not None:
            from braitenberg import data

            scenario = data.scenario(builtin)
        else:
            _scenario_file(scenario)
    if args.replay is not None:
        _existing_file(args.replay, "replay file")
    try:
        from braitenberg import viewer
    except ImportError as e:
        if getattr(e, "name", None) not in ("braitenberg.viewer", None):
            raise
        raise CliError("the viewer is not part of this build of braitenberg "
                       "(braitenberg.viewer is missing)") from None
    viewer.serve(
        scenario=scenario,
        replay=args.replay,
        host=args.host,
        port=args.port,
        allow_remote=args.allow_remote,
        open_browser=not args.no_browser,
    )
    return 0


# --- the parser -------------------------------------------------------------------------------


class _Parser(argparse.ArgumentParser):
    """argparse with exit status 2 and one-line messages (argparse's own behaviour, kept)."""


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``braitenberg`` command."""
    from braitenberg import __version__

    p = _Parser(prog="braitenberg",
                description="Behaviour-based fuzzy control of a mobile robot (Şirin 2005): "
                            "runs, sweeps, fuzzy systems and the thesis report.")
    p.add_argument("--version", action="version", version=f"braitenberg {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    r = sub.add_parser("run", help="run one scenario and print its summary")
    r.add_argument("scenario", metavar="SCENARIO", help="scenario file (.toml/.json/.yaml) or a built-in name (avoid_gain, navigate, ...)")
    r.add_argument("--set", action="append", metavar="PATH=VALUE",
                   help="override a scenario value (gains.avoid_obstacle=2, seed=3, "
                        "behaviors[1].variant=clear_ahead); repeatable")
    r.add_argument("--plot", metavar="DIR", help="write the run's pictures (PNG) into DIR")
    r.add_argument("--mcap", metavar="FILE",
                   help="write the run as an MCAP file for Foxglove (pip install "
                        "'braitenberg[logs]')")
    r.add_argument("--rerun-save", metavar="FILE",
                   help="write the run as a rerun .rrd file (pip install 'braitenberg[rerun]')")
    r.add_argument("--rerun", action="store_true",
                   help="show the run in a rerun viewer started for it")
    r.add_argument("--export", metavar="FILE",
                   help="write the recording to FILE (.csv, .parquet or .npz)")
    r.set_defaults(func=_run)

    s = sub.add_parser("sweep", help="run a scenario over a grid of values")
    s.add_argument("scenario", metavar="SCENARIO", help="scenario file or built-in name")
    s.add_argument("--grid", action="append", required=True, metavar="PATH=V1,V2,...",
                   help="values of one scenario path; several --grid make a Cartesian grid")
    s.add_argument("--set", action="append", metavar="PATH=VALUE",
                   help="override a scenario value for every run")
    s.add_argument("--threads", type=_threads, metavar="N",
                   help="worker threads, 1..1024 (default: all cores)")
    s.add_argument("--out", metavar="DIR", help="write the table (CSV) and an overlay plot")
    s.add_argument("--overwrite", action="store_true",
                   help="replace a table and plot of the same name already in --out")
    s.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                   help="report progress on stderr (default: a bar when stderr is a terminal; "
                        "--progress also prints a line at every tenth when it is not)")
    s.set_defaults(func=_sweep)

    f = sub.add_parser("fuzzy", help="evaluate or convert fuzzy systems")
    fsub = f.add_subparsers(dest="fuzzy_command", metavar="ACTION")
    fsub.required = True
    fe = fsub.add_parser("eval", help="evaluate a fuzzy system")
    fe.add_argument("file", metavar="FILE", help=".fis/.fll/.fcl/.json file or thesis:NAME")
    fe.add_argument("--input", action="append", metavar="NAME=VALUE",
                    help="one input value; repeat for every input")
    fe.add_argument("--csv", metavar="FILE",
                    help="CSV with a header naming the inputs ('-' for stdin); prints the rows "
                         "with the outputs appended")
    fe.add_argument("--out", metavar="FILE", help="write the CSV result to FILE, not stdout")
    fe.set_defaults(func=_fuzzy_eval)
    fc = fsub.add_parser("convert", help="convert between .fis, .fll, .fcl and .json")
    fc.add_argument("input", metavar="IN")
    fc.add_argument("output", metavar="OUT")
    fc.add_argument("--dialect", choices=["standard", "fuzzylite", "jfuzzylogic"], default=None,
                    help="the FCL dialect of an .fcl OUT: standard (IEC 61131-7, default), "
                         "fuzzylite (loads in fuzzylite) or jfuzzylogic")
    fc.set_defaults(func=_fuzzy_convert)

    t = sub.add_parser("thesis", help="run every thesis experiment and write the report")
    t.add_argument("--out", required=True, metavar="DIR", help="folder for the report")
    t.add_argument("--overwrite", action="store_true",
                   help="replace a report already in --out")
    t.add_argument("--quiet", action="store_true", help="no progress bar")
    t.add_argument("--scenarios", metavar="DIR",
                   help="folder of the thesis scenario files (default: ./scenarios, the "
                        "repository's, or the copies built into the package)")
    t.add_argument("--threads", type=_threads, metavar="N",
                   help="worker threads, 1..1024 (default: all cores)")
    t.set_defaults(func=_thesis)

    b = sub.add_parser("bench", help="benchmarks of the controllers")
    bsub = b.add_subparsers(dest="bench_command", metavar="BENCHMARK")
    bsub.required = True
    bn = bsub.add_parser("nav", help="navigation over generated worlds, scored as BARN does")
    bn.add_argument("--family", action="append", choices=["barn", "clutter", "traps", "all"],
                    help="world family; repeatable, 'all' for the three (default: barn)")
    bn.add_argument("--worlds", type=_positive_int, default=300, metavar="N",
                    help="worlds per family (default 300)")
    bn.add_argument("--seed", type=int, default=0, metavar="S",
                    help="seed of the world set (default 0; the preset was tuned on seed 1)")
    bn.add_argument("--preset", metavar="SCENARIO",
                    help="controller preset (default: the built-in scenarios/navigate.toml); "
                         "any scenario: its world, start and goal are replaced")
    bn.add_argument("--drive", choices=["4ws", "differential"],
                    help="replace the preset's drive")
    bn.add_argument("--sensors", choices=["lidar", "ring16", "thesis"],
                    help="replace the preset's obstacle sensors")
    bn.add_argument("--footprint-radius", type=float, default=0.3, metavar="M",
                    help="robot footprint disc radius (default 0.3 m)")
    bn.add_argument("--samples", type=int, default=8, metavar="N",
                    help="sample runs drawn in samples.png, failures first (default 8)")
    bn.add_argument("--threads", type=_threads, metavar="N",
                    help="worker threads, 1..1024 (default: all cores)")
    bn.add_argument("--dask", metavar="ADDRESS",
                    help="run the worlds on a Dask cluster (scheduler address, "
                         "tcp://host:8786) instead of this machine's cores")
    bn.add_argument("--out", required=True, metavar="DIR", help="folder for the results")
    bn.add_argument("--overwrite", action="store_true",
                    help="replace results already in --out")
    bn.set_defaults(func=_bench_nav, family=None)

    tu = sub.add_parser("tune", help="tune a controller preset on training worlds (CMA-ES)")
    tu.add_argument("--preset", metavar="SCENARIO",
                    help="the preset (default: the built-in scenarios/navigate.toml)")
    tu.add_argument("--param", action="append", metavar="PATH=LOW:HIGH",
                    help="a value to search (behaviors[0].clear_m=0.3:1.5); repeatable "
                         "(default: five free_direction keys)")
    tu.add_argument("--family", action="append", choices=["barn", "clutter", "traps", "all"],
                    help="world family; repeatable (default: all three)")
    tu.add_argument("--worlds", type=_positive_int, default=60, metavar="N",
                    help="worlds per family and evaluation (default 60)")
    tu.add_argument("--seed", type=int, default=1, metavar="S", help="training set (default 1)")
    tu.add_argument("--test-seed", type=int, default=2, metavar="S",
                    help="the set the result is judged on (default 2)")
    tu.add_argument("--generations", type=_positive_int, default=10, metavar="G")
    tu.add_argument("--population", type=_positive_int, default=8, metavar="P")
    tu.add_argument("--footprint-radius", type=float, default=0.3, metavar="M")
    tu.add_argument("--threads", type=_threads, metavar="N",
                    help="worker threads, 1..1024 (default: all cores)")
    tu.add_argument("--dask", metavar="ADDRESS",
                    help="evaluate on a Dask cluster (scheduler address, tcp://host:8786)")
    tu.add_argument("--out", required=True, metavar="DIR")
    tu.add_argument("--overwrite", action="store_true")
    tu.set_defaults(func=_tune, family=None)

    v = sub.add_parser("view", help="open the browser viewer")
    v.add_argument("scenario", nargs="?", metavar="SCENARIO", help="scenario file or built-in name")
    v.add_argument("--replay", metavar="FILE.npz", help="replay a saved recording")
    v.add_argument("--host", default="127.0.0.1")
    v.add_argument("--port", type=int, default=0, help="0 picks a free port")
    v.add_argument("--allow-remote", action="store_true",
                   help="allow a host other than loopback")
    v.add_argument("--no-browser", action="store_true", help="do not open a browser")
    v.set_defaults(func=_view)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the command line on ``argv`` (default ``sys.argv[1:]``) and returns the exit
    status: 0 on success, 2 for a usage error or a refused input (message on stderr)."""
    from braitenberg import BraitenbergError

    parser = build_parser()
    args = parser.parse_args(None if argv is None else list(argv))
    try:
        return int(args.func(args))
    except (BraitenbergError, ValueError, OSError, ImportError, RuntimeError) as e:
        print(f"braitenberg: error: {_message(e)}", file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt:
        print("braitenberg: interrupted", file=sys.stderr)
        return 130


def _message(e: BaseException) -> str:
    if isinstance(e, OSError) and e.filename is not None and e.strerror:
        text = f"{e.filename}: {e.strerror}"
    else:
        text = str(e) or type(e).__name__
    return " ".join(text.split())
