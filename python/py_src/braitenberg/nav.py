"""The navigation benchmark: generated worlds, BARN's scoring, tables and pictures.

The worlds, the runs and the scores come from the Rust core (``braitenberg_sim::nav``); this
module adds the robot variants a user names on the command line, the tables and the plots.

>>> from braitenberg import nav
>>> result = nav.bench(families=["barn"], count=20, seed=2)      # doctest: +SKIP
>>> result.tables["barn"]["success"]                              # doctest: +SKIP
0.95

Families (each seeded and reproducible): ``barn`` (BARN's cellular-automaton worlds of 0.075 m
cylinders, start (-2.25, 3) heading north, goal 10 m ahead), ``clutter`` (walled arenas with
5-40 discs and polygons), ``traps`` (U-shaped and box canyons, walls with a doorway, bent
corridors). A run succeeds when the robot comes within 1 m of the goal within 100 s without a
collision; its metric is BARN's ``success * (L/2) / clip(t, L, 4 L)``.
"""

from __future__ import annotations

import concurrent.futures
import csv
import json
import math
import os
import time
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from braitenberg import _native, sim
from braitenberg import progress as _progress

FAMILIES = ("barn", "clutter", "traps")
#: The files :func:`write` puts in its folder.
OUTPUTS = ("runs.csv", "table.md", "summary.json", "difficulty.png", "samples.png")
#: ``--sensors`` names and the obstacle ring preset each selects.
SENSORS = {"lidar": "lidar", "ring16": "ring16", "thesis": "thesis_front"}
#: ``--drive`` names and the drive each selects.
DRIVES = {"4ws": {"kind": "four_wheel_steer"}, "differential": {"kind": "differential"}}
#: BARN's reference (Perille et al. 2020, ROS move_base with DWA, 50 worlds x 10 runs).
DWA_REFERENCE = {"success": 0.88, "collision": 0.048, "timeout": 0.072, "metric": 0.1693}
#: The difficulty metrics, and whether a larger value makes a world harder.
DIFFICULTY = {
    "closest_obstacle_m": False,
    "visibility_m": False,
    "dispersion": True,
    "characteristic_dimension_m": False,
    "tortuosity": True,
}


def navigate_preset() -> sim.Scenario:
    """``scenarios/navigate.toml`` as built into the package."""
    return sim.Scenario.from_str(_native.builtin_scenarios()["navigate.toml"], "toml")


def variant(
    preset: sim.Scenario, *, drive: str | None = None, sensors: str | None = None
) -> sim.Scenario:
    """``preset`` on another drive (``"4ws"``, ``"differential"``) or obstacle sensor
    (``"lidar"``, ``"ring16"``, ``"thesis"``); the behaviours stay the preset's.

    Raises:
        ValueError: an unknown name (the message lists the known ones).
    """
    d = preset.to_dict()
    if drive is not None:
        if drive not in DRIVES:
            raise ValueError(f"drive {drive!r}: use one of {', '.join(DRIVES)}")
        d["robot"]["drive"] = dict(DRIVES[drive])
    if sensors is not None:
        if sensors not in SENSORS:
            raise ValueError(f"sensors {sensors!r}: use one of {', '.join(SENSORS)}")
        d["sensors"]["obstacle"] = SENSORS[sensors]
    return sim.Scenario.from_dict(d)


def _params(footprint_radius_m: float) -> dict[str, float]:
    return {"footprint_radius_m": footprint_radius_m}


def worlds(
    family: str,
    count: int,
    seed: int = 0,
    *,
    footprint_radius_m: float = 0.3,
    threads: int | None = None,
) -> list[dict[str, Any]]:
    """``count`` worlds of ``family`` from the set seeded ``seed`` (dicts: ``family``,
    ``seed``, ``layout``, ``world``, ``start``, ``goal_m``, ``path_length_m``, ``path_m``,
    ``difficulty``). Worlds are kept only if a disc 0.05 m wider than the footprint has a path.
    """
    return _native.nav_worlds(family, count, seed, _params(footprint_radius_m), threads)


def _run_chunk(text: str, chunk: list[dict[str, Any]], radius: float) -> list[dict[str, Any]]:
    """One executor task: a preset's TOML text and some worlds -> their scored runs.

    On a pool of its own (rayon's global pool is not usable in a process forked from one that
    started it, as a ``ProcessPoolExecutor`` on Linux does)."""
    preset = sim.Scenario.from_str(text, "toml")
    return _native.nav_run(preset, chunk, _params(radius), os.cpu_count() or 1)


def run(
    preset: sim.Scenario,
    world_list: Sequence[Mapping[str, Any]],
    *,
    footprint_radius_m: float = 0.3,
    threads: int | None = None,
    executor: concurrent.futures.Executor | None = None,
    chunk: int = 16,
    progress: _progress.ProgressArg = None,
) -> list[dict[str, Any]]:
    """Runs ``preset`` in every world on all cores (recording off); one scored dict per run
    (``outcome`` ``"success"``/``"collision"``/``"timeout"``, ``time_s``, ``metric``, ...),
    in world order.

    With ``executor`` (a Dask ``Client.get_executor()``, a ``ProcessPoolExecutor``), the worlds
    go out in chunks of ``chunk``, each run on its worker's cores. ``progress``: see
    :mod:`braitenberg.progress` (counted in worlds).

    Raises:
        KeyboardInterrupt: Ctrl-C; its ``partial`` lists the finished runs' dicts (``None``
            for the worlds whose run did not finish).
    """
    worlds_ = [dict(w) for w in world_list]
    report = _progress.reporter(progress, len(worlds_), "worlds")
    try:
        if executor is None:
            return list(_native.nav_run(preset, worlds_, _params(footprint_radius_m),
                                        threads, report))
        if chunk < 1:
            raise ValueError(f"chunk must be >= 1 (got {chunk})")
        text = preset.to_string("toml")
        futures = [executor.submit(_run_chunk, text, worlds_[i:i + chunk], footprint_radius_m)
                   for i in range(0, len(worlds_), chunk)]
        done = 0
        for f in concurrent.futures.as_completed(futures):
            done += len(f.result())
            report(done, len(worlds_))
        return [r for f in futures for r in f.result()]
    finally:
        report.close()


def scenario(
    preset: sim.Scenario, world: Mapping[str, Any], *, footprint_radius_m: float = 0.3
) -> sim.Scenario:
    """``preset`` placed in ``world`` exactly as :func:`run` runs it (to record and plot)."""
    return sim.Scenario(_native.nav_scenario(preset, dict(world),
                                             _params(footprint_radius_m)))


def table(runs: Sequence[Mapping[str, Any]]) -> dict[str, float]:
    """``runs``, ``success``, ``collision``, ``timeout`` (rates), ``metric`` (mean, failures
    count 0) and ``success_time_s`` (mean time of the successes)."""
    return dict(_native.nav_table(list(runs)))


def difficulty_index(runs: Sequence[Mapping[str, Any]]) -> list[float]:
    """Each run's difficulty in [0, 1]: the mean, over BARN's five metrics, of the world's
    rank among ``runs`` (1 the hardest), each metric oriented so that larger is harder."""
    n = len(runs)
    if n == 0:
        return []
    total = [0.0] * n
    for name, larger_harder in DIFFICULTY.items():
        values = [r["difficulty"][name] for r in runs]
        order = sorted(range(n), key=lambda i: values[i] if larger_harder else -values[i])
        for rank, i in enumerate(order):
            total[i] += rank / max(n - 1, 1)
    return [t / len(DIFFICULTY) for t in total]


@dataclass
class BenchResult:
    """What :func:`bench` measured."""

    preset: str
    worlds: list[dict[str, Any]]
    runs: list[dict[str, Any]]
    tables: dict[str, dict[str, float]]
    seconds: dict[str, float] = field(default_factory=dict)
    settings: dict[str, Any] = field(default_factory=dict)


def bench(
    preset: sim.Scenario | None = None,
    *,
    families: Iterable[str] = ("barn",),
    count: int = 300,
    seed: int = 0,
    footprint_radius_m: float = 0.3,
    threads: int | None = None,
    executor: concurrent.futures.Executor | None = None,
    progress: _progress.ProgressArg = None,
) -> BenchResult:
    """Generates ``count`` worlds of each family from the set seeded ``seed``, runs ``preset``
    (default :func:`navigate_preset`) in each, and scores the runs. ``progress``: see
    :mod:`braitenberg.progress` (counted in runs over every family).

    Raises:
        ValueError: an unknown family.
        ScenarioError, SimulationError: a preset that does not build, a bad count.
    """
    preset = navigate_preset() if preset is None else preset
    fams = list(families)
    for f in fams:
        if f not in FAMILIES:
            raise ValueError(f"family {f!r}: use one of {', '.join(FAMILIES)}")
    all_worlds: list[dict[str, Any]] = []
    all_runs: list[dict[str, Any]] = []
    tables: dict[str, dict[str, float]] = {}
    seconds: dict[str, float] = {}
    report = _progress.reporter(progress, count * len(fams), "nav bench")
    for k, f in enumerate(fams):
        t0 = time.perf_counter()
        ws = worlds(f, count, seed, footprint_radius_m=footprint_radius_m, threads=threads)
        t1 = time.perf_counter()
        def ran(done: int, _total: int, before: int = k * count) -> None:
            report(before + done, count * len(fams))

        try:
            rs = run(preset, ws, footprint_radius_m=footprint_radius_m, threads=threads,
                     executor=executor, progress=ran)
        except BaseException:
            report.close()
            raise
        t2 = time.perf_counter()
        seconds[f"{f}_generate"] = t1 - t0
        seconds[f"{f}_run"] = t2 - t1
        tables[f] = table(rs)
        all_worlds += ws
        all_runs += rs
    report.close()
    return BenchResult(
        preset=preset.name,
        worlds=all_worlds,
        runs=all_runs,
        tables=tables,
        seconds=seconds,
        settings={"count": count, "seed": seed, "footprint_radius_m": footprint_radius_m,
                  "families": fams},
    )


# --- output -------------------------------------------------------------------------------


def _fmt(x: float) -> str:
    return "nan" if isinstance(x, float) and math.isnan(x) else f"{x:.3f}"


def table_markdown(result: BenchResult) -> str:
    """The per-family table as Markdown, with BARN's DWA reference beneath."""
    lines = ["| family | runs | success | collision | timeout | metric | mean time of successes (s) |",
             "|---|---|---|---|---|---|---|"]
    for f, t in result.tables.items():
        lines.append(f"| {f} | {t['runs']} | {_fmt(t['success'])} | {_fmt(t['collision'])} | "
                     f"{_fmt(t['timeout'])} | {t['metric']:.4f} | {_fmt(t['success_time_s'])} |")
    r = DWA_REFERENCE
    lines.append(f"| BARN, move_base + DWA (published) | 500 | {r['success']:.3f} | "
                 f"{r['collision']:.3f} | {r['timeout']:.3f} | {r['metric']:.4f} | |")
    lines += ["", "By difficulty (quintiles of the mean rank over BARN's five metrics, 1 the "
              "easiest fifth of each family's worlds):", "",
              "| family | quintile | runs | success | collision | timeout | metric |",
              "|---|---|---|---|---|---|---|"]
    for f in result.tables:
        rs = [x for x in result.runs if x["family"] == f]
        idx = difficulty_index(rs)
        for q in range(5):
            sel = [x for x, d in zip(rs, idx) if min(int(d * 5), 4) == q]
            if sel:
                t = table(sel)
                lines.append(f"| {f} | {q + 1} | {t['runs']} | {_fmt(t['success'])} | "
                             f"{_fmt(t['collision'])} | {_fmt(t['timeout'])} | "
                             f"{t['metric']:.4f} |")
    return "\n".join(lines) + "\n"


def plot_difficulty(result: BenchResult, save: os.PathLike[str] | str | None = None) -> Any:
    """Success rate against world difficulty (quintiles of :func:`difficulty_index`), one
    line per family."""
    from braitenberg import plot

    fig = plot._new_figure((6.0, 3.6))
    ax = fig.add_subplot()
    for f in result.tables:
        rs = [r for r in result.runs if r["family"] == f]
        if not rs:
            continue
        idx = difficulty_index(rs)
        bins = 5
        xs, ys = [], []
        for b in range(bins):
            lo, hi = b / bins, (b + 1) / bins
            sel = [r for r, d in zip(rs, idx) if lo <= d < hi or (b == bins - 1 and d == 1.0)]
            if sel:
                xs.append((lo + hi) / 2)
                ys.append(sum(r["outcome"] == "success" for r in sel) / len(sel))
        ax.plot(xs, ys, marker="o", label=f"{f} ({len(rs)} worlds)")
    ax.set_xlabel("world difficulty (mean rank over BARN's five metrics)")
    ax.set_ylabel("success rate")
    ax.set_ylim(0, 1.05)
    ax.set_xlim(0, 1)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower left", fontsize=8)
    ax.set_title(f"{result.preset}: success against difficulty")
    return plot._finish(fig, save)


def plot_samples(
    preset: sim.Scenario,
    result: BenchResult,
    *,
    samples: int = 8,
    save: os.PathLike[str] | str | None = None,
) -> Any:
    """Up to ``samples`` runs recorded again and drawn (failures first, then successes), each
    with its world, the shortest path (dashed) and the robot's path."""
    from braitenberg import plot

    order = sorted(range(len(result.runs)),
                   key=lambda i: (result.runs[i]["outcome"] == "success", i))[:samples]
    cols = min(4, max(1, len(order)))
    rows = max(1, math.ceil(len(order) / cols))
    fig = plot._new_figure((3.2 * cols, 3.6 * rows))
    radius = result.settings.get("footprint_radius_m", 0.3)
    for n, i in enumerate(order):
        ax = fig.add_subplot(rows, cols, n + 1)
        w, r = result.worlds[i], result.runs[i]
        rec = scenario(preset, w, footprint_radius_m=radius).run()
        plot.world(rec, ax=ax, sensors=False, title="", legend=False)
        px, py = zip(*w["path_m"])
        ax.plot(px, py, "--", color="C2", lw=1, label="shortest path for the footprint")
        ax.set_title(f"{w['family']} {r['outcome']} {r['time_s']:.1f} s\n{w['layout']}",
                     fontsize=7)
    # one legend for every panel, below them
    seen: dict[str, Any] = {}
    for a in fig.axes:
        for handle, label in zip(*a.get_legend_handles_labels()):
            if label and not label.startswith("_"):
                if label.startswith("robot at t"):
                    label = "robot at the end of its run"
                elif label.startswith("collision"):
                    label = "collision"
                seen.setdefault(label, handle)
    fig.tight_layout(rect=(0.0, 0.08 if seen else 0.0, 1.0, 1.0))
    if seen:
        fig.legend(list(seen.values()), list(seen.keys()), loc="lower center",
                   ncol=min(4, len(seen)), fontsize=7, frameon=False)
    return plot._finish(fig, save)


def write(
    preset: sim.Scenario,
    result: BenchResult,
    out: os.PathLike[str] | str,
    *,
    samples: int = 8,
    overwrite: bool = False,
) -> dict[str, Path]:
    """Writes ``runs.csv``, ``table.md``, ``summary.json``, ``difficulty.png`` and
    ``samples.png`` to the folder ``out`` (created if missing).

    Raises:
        FileExistsError: a file would be overwritten and ``overwrite`` is false.
    """
    out_dir = Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = {k: out_dir / k for k in OUTPUTS}
    if not overwrite:
        taken = [str(p) for p in paths.values() if p.exists()]
        if taken:
            raise FileExistsError(
                f"{', '.join(taken)} exist: choose another --out folder or pass --overwrite")
    idx = {f: difficulty_index([r for r in result.runs if r["family"] == f])
           for f in result.tables}
    counters = dict.fromkeys(result.tables, 0)
    with open(paths["runs.csv"], "w", newline="", encoding="utf-8") as fh:
        cols = ["family", "seed", "layout", "outcome", "time_s", "path_length_m", "metric",
                "final_goal_distance_m", "difficulty_index", *DIFFICULTY]
        wr = csv.writer(fh)
        wr.writerow(cols)
        for w, r in zip(result.worlds, result.runs):
            f = r["family"]
            d = idx[f][counters[f]]
            counters[f] += 1
            wr.writerow([f, r["seed"], w["layout"], r["outcome"], f"{r['time_s']:.3f}",
                         f"{r['path_length_m']:.4f}", f"{r['metric']:.5f}",
                         f"{r['final_goal_distance_m']:.3f}", f"{d:.4f}",
                         *(f"{r['difficulty'][k]:.4f}" for k in DIFFICULTY)])
    paths["table.md"].write_text(table_markdown(result), encoding="utf-8")
    paths["summary.json"].write_text(json.dumps(
        {"preset": result.preset, "settings": result.settings, "tables": result.tables,
         "seconds": result.seconds, "dwa_reference": DWA_REFERENCE}, indent=2,
        allow_nan=True), encoding="utf-8")
    plot_difficulty(result, save=paths["difficulty.png"])
    plot_samples(preset, result, samples=samples, save=paths["samples.png"])
    return paths


# --- tuning -------------------------------------------------------------------------------


@dataclass
class TuneResult:
    """What :func:`tune` found: the best values, the tuned preset, every evaluation."""

    best: dict[str, float]
    preset: sim.Scenario
    train_score: float
    history: list[dict[str, Any]]


def score(tables: Mapping[str, Mapping[str, float]]) -> float:
    """The tuning objective: the mean over families of success + BARN metric (both in
    [0, 1]; the metric rewards speed)."""
    return sum(t["success"] + t["metric"] for t in tables.values()) / max(len(tables), 1)


def tune(
    preset: sim.Scenario,
    space: Mapping[str, tuple[float, float]],
    *,
    families: Iterable[str] = FAMILIES,
    count: int = 60,
    seed: int = 1,
    generations: int = 10,
    population: int = 8,
    footprint_radius_m: float = 0.3,
    threads: int | None = None,
    executor: concurrent.futures.Executor | None = None,
    rng_seed: int = 0,
    progress: _progress.ProgressArg = None,
) -> TuneResult:
    """CMA-ES (the ``cmaes`` package) over ``space`` (``{override path: (low, high)}``, e.g.
    ``{"behaviors[0].clear_m": (0.3, 1.5)}``) on ``count`` worlds per family of the training
    set ``seed``; the objective is :func:`score`. Judge the result on other seeds
    (:func:`bench` with ``seed`` != the training seed). ``progress``: see
    :mod:`braitenberg.progress` (counted in candidates evaluated).

    Raises:
        ImportError: ``cmaes`` is not installed (``pip install braitenberg[tune]``).
        ValueError: an empty space, a bound that is not ``low < high``, a bad count.
        ScenarioError: a path the preset does not have, a value it refuses.
    """
    try:
        import numpy as np
        from cmaes import CMA  # type: ignore[import-untyped]
    except ImportError as e:  # pragma: no cover - exercised only without cmaes
        raise ImportError("braitenberg.nav.tune needs cmaes: pip install 'braitenberg[tune]'"
                          ) from e
    names = list(space)
    if not names:
        raise ValueError("space is empty: give at least one PATH=LOW:HIGH")
    for n in names:
        lo, hi = space[n]
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise ValueError(f"{n}: bounds must be finite with low < high (got {lo}, {hi})")
    if generations < 1 or population < 4:
        raise ValueError(f"generations must be >= 1 and population >= 4 (CMA-ES needs four "
                         f"samples a generation; got {generations}, {population})")
    fams = list(families)
    world_sets = {f: worlds(f, count, seed, footprint_radius_m=footprint_radius_m,
                            threads=threads) for f in fams}

    def values(x: Any) -> dict[str, float]:
        return {n: space[n][0] + float(v) * (space[n][1] - space[n][0])
                for n, v in zip(names, x)}

    def evaluate(vals: Mapping[str, float]) -> float:
        candidate = preset.with_overrides(dict(vals))
        return score({f: table(run(candidate, ws, footprint_radius_m=footprint_radius_m,
                                   threads=threads, executor=executor, progress=False))
                      for f, ws in world_sets.items()})

    # Start at the preset's own values (clipped into the box) when it has them.
    d = preset.to_dict()

    def current(path: str) -> float | None:
        node: Any = d
        for part in path.replace("]", "").replace("[", ".").split("."):
            try:
                node = node[int(part)] if isinstance(node, list) else node[part]
            except (KeyError, IndexError, ValueError, TypeError):
                return None
        return float(node) if isinstance(node, (int, float)) else None

    x0 = []
    for n in names:
        lo, hi = space[n]
        c = current(n)
        x0.append(0.5 if c is None else min(max((c - lo) / (hi - lo), 0.0), 1.0))
    opt = CMA(mean=np.array(x0), sigma=0.25, bounds=np.array([[0.0, 1.0]] * len(names)),
              seed=rng_seed, population_size=population)
    history: list[dict[str, Any]] = []
    total = 1 + generations * opt.population_size
    report = _progress.reporter(progress, total, "tune")
    try:
        start_vals = values(x0)
        best_vals, best_score = start_vals, evaluate(start_vals)
        history.append({"generation": 0, "score": best_score, **start_vals})
        report(1, total)
        for g in range(1, generations + 1):
            told = []
            for _ in range(opt.population_size):
                x = opt.ask()
                vals = values(x)
                sc = evaluate(vals)
                told.append((x, -sc))
                history.append({"generation": g, "score": sc, **vals})
                report(len(history), total)
                if sc > best_score:
                    best_vals, best_score = vals, sc
            opt.tell(told)
    finally:
        report.close()
    return TuneResult(best_vals, preset.with_overrides(dict(best_vals)), best_score, history)
