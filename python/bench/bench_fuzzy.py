"""Per-call and per-row cost of the thesis fuzzy systems: braitenberg vs pyfuzzylite vs
scikit-fuzzy, side by side, with the ratios.

Run after ``make python-build`` (a release build of the extension)::

    .venv/bin/python python/bench/bench_fuzzy.py [--rows N] [--repeat R] [--quick] [--systems a,b] [--wall]

Every figure is the median over ``--repeat`` batches of ``timeit`` on this process's CPU
time (``time.process_time``: other processes on a shared machine do not inflate it; every
engine here runs on one thread), or on wall-clock time with ``--wall``. The peers are built from
``system.to_dict()`` (see ``python/tests/_peers.py``) at their usual resolutions: pyfuzzylite
``Centroid(resolution=1000)`` (its default), scikit-fuzzy universes of 1001 points.
braitenberg computes the centroid exactly (no sampling), so the engines agree to the peers'
sampling error, which is printed with the figures.

- per call: one row evaluated from Python (braitenberg ``evaluate_values(tuple)``,
  pyfuzzylite ``engine.process()`` on a one-row matrix, scikit-fuzzy ``compute()``), the
  mean over the same 20 rows for each engine;
- per row: a batch divided by its rows (braitenberg ``evaluate_array`` on ``--rows`` rows with
  the GIL released, pyfuzzylite's vectorised ``engine.input_values = matrix;
  engine.process()`` on 2 000 rows; scikit-fuzzy has no batch, its per-row figure is its
  per-call one). braitenberg's batch is timed twice: on one thread (``threads=1``, on the
  chosen clock, the engine's own cost) and on every core (the default, always on wall-clock
  time, since CPU time adds the threads up), against pyfuzzylite's wall-clock time of the same
  round.

Each round times every engine back to back and the ratios are the medians of the rounds'
ratios. The issue's targets are checked at the end: per row at least 200x faster than pyfuzzylite's
vectorised engine, and a Python call overhead under 1 us (the per-call time of a minimal
one-rule system, whose engine work is a few tens of nanoseconds).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
import timeit
from collections.abc import Callable
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from _peers import SkfuzzySystem, fuzzylite_engine, fuzzylite_evaluate  # noqa: E402

from braitenberg.fuzzy import FuzzySystem, Ramp, Singleton, Variable, thesis  # noqa: E402

#: The thesis systems benchmarked, in the order printed.
SYSTEMS = (
    "obstacle_avoidance",
    "move_to_goal",
    "move_to_goal_clear_ahead",
    "wall_following",
    "two_sensor_example",
)

#: Rows every per-call figure is averaged over.
CALL_ROWS = 20

#: The issue's targets.
ROW_RATIO_TARGET = 200.0
CALL_OVERHEAD_TARGET_S = 1e-6


def minimal_system() -> FuzzySystem:
    """One input, one rule, a singleton output: the engine's share of a call is tiny, so
    what a call costs here is almost all binding overhead."""
    return FuzzySystem.build(
        name="minimal",
        inputs=[Variable("x", (0, 1), terms={"up": Ramp(0, 1)})],
        outputs=[Variable("y", (0, 1), terms={"one": Singleton(1.0)})],
        rules=["if x is up then y is one"],
    )


#: The clock: this process's CPU time (other processes on a shared machine do not count),
#: or wall time with ``--wall``.
TIMER: Callable[[], float] = time.process_time


def timed(fn: Callable[[], object], number: int = 1) -> float:
    """Seconds for ``number`` calls of ``fn`` on :data:`TIMER`."""
    return timeit.timeit(fn, number=number, timer=TIMER)


def timed_both(fn: Callable[[], object]) -> tuple[float, float]:
    """(CPU seconds, wall seconds) of one call of ``fn``."""
    c0, w0 = time.process_time(), time.perf_counter()
    fn()
    return time.process_time() - c0, time.perf_counter() - w0


def median_seconds(fn: Callable[[], object], number: int, repeat: int) -> float:
    """Median time of one call of ``fn`` over ``repeat`` batches of ``number`` calls."""
    number = max(1, number)
    return statistics.median(timeit.repeat(fn, number=number, repeat=repeat, timer=TIMER)) / number


def fmt(seconds: float) -> str:
    """A duration with a unit that keeps three or four significant digits."""
    if seconds < 1e-6:
        return f"{seconds * 1e9:7.1f} ns"
    if seconds < 1e-3:
        return f"{seconds * 1e6:7.2f} us"
    return f"{seconds * 1e3:7.2f} ms"


def random_inputs(system: FuzzySystem, rows: int, seed: int) -> np.ndarray:
    """``rows`` input rows drawn uniformly from each input's universe."""
    rng = np.random.default_rng(seed)
    lo = np.array([u[0] for u in system.inputs.values()])
    hi = np.array([u[1] for u in system.inputs.values()])
    return lo + (hi - lo) * rng.random((rows, len(lo)))


def bench_system(name: str, rows: int, repeat: int, scale: int) -> dict[str, float]:
    """The figures of one thesis system (seconds, medians over ``repeat`` rounds), the
    ratios (medians of each round's ratio: a round times every engine back to back, so a
    change of load hits both sides of a ratio alike) and the peers' largest deviation."""
    system: FuzzySystem = getattr(thesis, name)()
    batch = random_inputs(system, rows, seed=1)
    # Per call: the mean over the same CALL_ROWS rows for every engine (a peer's cost depends
    # on how many rules fire).
    sample = batch[:CALL_ROWS].copy()
    tuples = [tuple(float(v) for v in r) for r in sample]
    singles = [sample[i : i + 1] for i in range(CALL_ROWS)]
    evaluate_values, evaluate_array = system.evaluate_values, system.evaluate_array

    desc = system.to_dict()
    engine = fuzzylite_engine(desc, resolution=1000)
    fl_rows = max(1, 2_000 // scale)
    fl_batch = batch[:fl_rows]
    sk = SkfuzzySystem(desc, points=1001)

    def ours_calls() -> None:
        for v in tuples:
            evaluate_values(v)

    def fl_calls() -> None:
        for one in singles:
            fuzzylite_evaluate(engine, one)

    def sk_calls() -> None:
        for r in sample:
            sk.evaluate(r)

    n_ours = max(1, 10_000 // scale)
    keys = ("ours_call", "ours_row", "ours_row_all", "fl_call", "fl_row", "fl_row_wall", "sk_call")
    samples: dict[str, list[float]] = {k: [] for k in keys}
    wall = TIMER is time.perf_counter
    for _ in range(repeat):
        samples["ours_call"].append(timed(ours_calls, n_ours) / (n_ours * CALL_ROWS))
        cpu, wall_1 = timed_both(lambda: evaluate_array(batch, threads=1))
        samples["ours_row"].append((wall_1 if wall else cpu) / rows)
        samples["ours_row_all"].append(timed_both(lambda: evaluate_array(batch))[1] / rows)
        cpu, wall_fl = timed_both(lambda: fuzzylite_evaluate(engine, fl_batch))
        samples["fl_row"].append((wall_fl if wall else cpu) / fl_rows)
        samples["fl_row_wall"].append(wall_fl / fl_rows)
        samples["fl_call"].append(timed(fl_calls) / CALL_ROWS)
        samples["sk_call"].append(timed(sk_calls) / CALL_ROWS)

    def ratio(peer: str, ours: str) -> float:
        return statistics.median(p / o for p, o in zip(samples[peer], samples[ours]))

    # How far the sampled peers are from the exact centroid, on the first rows.
    check = batch[:50]
    ours = system.evaluate_array(check)
    fl_out = fuzzylite_evaluate(engine, check)
    sk_out = np.array([sk.evaluate(r) for r in check])
    fired = ~np.isnan(ours)

    def deviation(peer: np.ndarray) -> float:
        both = fired & ~np.isnan(peer)
        if np.any(np.isnan(peer) != np.isnan(ours)):
            return float("inf")  # the engines disagree on whether a rule fired
        return float(np.max(np.abs(peer[both] - ours[both]))) if both.any() else 0.0

    out = {k: statistics.median(v) for k, v in samples.items()}
    out.update(
        inputs=len(system.inputs),
        rules=len(system.rules),
        fl_call_ratio=ratio("fl_call", "ours_call"),
        sk_call_ratio=ratio("sk_call", "ours_call"),
        fl_row_ratio=ratio("fl_row", "ours_row"),
        fl_row_all_ratio=ratio("fl_row_wall", "ours_row_all"),
        sk_row_ratio=ratio("sk_call", "ours_row"),
        fl_dev=deviation(fl_out),
        sk_dev=deviation(sk_out),
    )
    return out


def binding_overhead(rows: int, repeat: int, scale: int) -> dict[str, float]:
    """The cost of one call of each entry point on the obstacle-avoidance system, the floor
    of any pyo3 call, and the minimal system's per call and per row."""
    system = thesis.obstacle_avoidance()
    batch = random_inputs(system, rows, seed=1)
    row = batch[0].copy()
    values = tuple(float(v) for v in row)
    as_list = list(values)
    kwargs = dict(zip(system.inputs, values))
    n = 200_000 // scale
    out = {
        "evaluate_values(tuple)": median_seconds(lambda: system.evaluate_values(values), n, repeat),
        "evaluate_values(list)": median_seconds(lambda: system.evaluate_values(as_list), n, repeat),
        "evaluate_values(1-D array)": median_seconds(lambda: system.evaluate_values(row), n, repeat),
        "evaluate_array(1-D array)": median_seconds(lambda: system.evaluate_array(row), n, repeat),
        "evaluate(**kwargs) -> dict": median_seconds(lambda: system.evaluate(**kwargs), n // 2, repeat),
        # A property read on the same object: the floor of any call into the extension.
        "(attribute get, call floor)": median_seconds(lambda: system.name, n, repeat),
    }
    tiny = minimal_system()
    tiny_args = (0.5,)
    tiny_batch = np.full((rows, 1), 0.5)
    out["minimal: per call"] = median_seconds(lambda: tiny.evaluate_values(tiny_args), n, repeat)
    out["minimal: per row"] = (
        median_seconds(lambda: tiny.evaluate_array(tiny_batch, threads=1), 1, repeat) / rows
    )
    return out


def main(argv: list[str] | None = None) -> int:
    """Runs the benchmark and prints the tables; returns 0 (the targets are reported, not
    enforced: timings on a shared machine are not a test)."""
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--rows", type=int, default=100_000, help="rows in braitenberg's batch")
    parser.add_argument("--repeat", type=int, default=7, help="timeit repeats (median)")
    parser.add_argument("--quick", action="store_true", help="10x fewer calls (smoke test)")
    parser.add_argument("--systems", default=",".join(SYSTEMS), help="comma-separated subset")
    parser.add_argument("--wall", action="store_true", help="wall-clock time instead of CPU time")
    args = parser.parse_args(argv)
    global TIMER
    TIMER = time.perf_counter if args.wall else time.process_time
    if args.rows < 1 or args.repeat < 1:
        parser.error("--rows and --repeat must be >= 1")
    names = [s.strip() for s in args.systems.split(",") if s.strip()]
    unknown = [s for s in names if s not in SYSTEMS]
    if unknown:
        parser.error(f"unknown system(s) {unknown}; choose from {', '.join(SYSTEMS)}")
    scale = 10 if args.quick else 1
    rows = max(1, args.rows // scale)

    import fuzzylite
    import skfuzzy

    results = {name: bench_system(name, rows, args.repeat, scale) for name in names}
    over = binding_overhead(rows, args.repeat, scale)

    print(f"braitenberg exact centroid; pyfuzzylite {fuzzylite.__version__} Centroid(1000); "
          f"scikit-fuzzy {skfuzzy.__version__} at 1001 points. Medians of {args.repeat} repeats "
          f"of {'wall-clock' if args.wall else 'CPU'} time.")
    print()
    print(f"per call (one row from Python, mean over the same {CALL_ROWS} rows for each engine):")
    print(f"  {'system':26s} {'in':>2s} {'rules':>5s} {'braitenberg':>11s} {'pyfuzzylite':>11s} "
          f"{'ratio':>7s} {'scikit-fuzzy':>12s} {'ratio':>7s}")
    for name, r in results.items():
        print(f"  {name:26s} {r['inputs']:2d} {r['rules']:5d} {fmt(r['ours_call']):>11s} "
              f"{fmt(r['fl_call']):>11s} {r['fl_call_ratio']:6.0f}x "
              f"{fmt(r['sk_call']):>12s} {r['sk_call_ratio']:6.0f}x")
    print()
    import os

    cores = os.cpu_count() or 1
    print(f"per row (batch; braitenberg {rows} rows, GIL released, on 1 thread and on all {cores} "
          f"cores (wall-clock); pyfuzzylite {max(1, 2_000 // scale)} rows vectorised; "
          "scikit-fuzzy per call):")
    print(f"  {'system':26s} {'braitenberg':>11s} {'pyfuzzylite':>11s} {'ratio':>7s} "
          f"{'all cores':>11s} {'ratio':>7s} "
          f"{'scikit-fuzzy':>12s} {'ratio':>7s}   max |peer - exact| (fl, sk)")
    for name, r in results.items():
        print(f"  {name:26s} {fmt(r['ours_row']):>11s} {fmt(r['fl_row']):>11s} "
              f"{r['fl_row_ratio']:6.0f}x {fmt(r['ours_row_all']):>11s} "
              f"{r['fl_row_all_ratio']:6.0f}x {fmt(r['sk_call']):>12s} "
              f"{r['sk_row_ratio']:6.0f}x   {r['fl_dev']:.1e}, {r['sk_dev']:.1e}")
    print()
    print("braitenberg call overhead (obstacle_avoidance on one row unless noted, per call):")
    for key, t in over.items():
        print(f"  {key:30s} {fmt(t)}")
    overhead = over["minimal: per call"] - over["minimal: per row"]
    print(f"  => Python call overhead of evaluate_values (minimal per call - per row): {fmt(overhead).strip()}")
    print()
    worst_name, worst = min(results.items(), key=lambda kv: kv[1]["fl_row_ratio"])
    worst_ratio = worst["fl_row_ratio"]
    all_name, all_worst = min(results.items(), key=lambda kv: kv[1]["fl_row_all_ratio"])
    all_ratio = all_worst["fl_row_all_ratio"]
    ok_row = worst_ratio >= ROW_RATIO_TARGET
    ok_all = all_ratio >= ROW_RATIO_TARGET
    ok_call = overhead < CALL_OVERHEAD_TARGET_S
    print(f"targets: per row >= {ROW_RATIO_TARGET:.0f}x pyfuzzylite vectorised: lowest "
          f"{worst_ratio:.0f}x on 1 thread ({worst_name}) {'met' if ok_row else 'NOT met'}, "
          f"{all_ratio:.0f}x on all cores ({all_name}) {'met' if ok_all else 'NOT met'}; "
          f"call overhead < 1 us: {fmt(overhead).strip()} {'met' if ok_call else 'NOT met'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
