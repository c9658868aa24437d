"""Wall time of the navigation benchmark: 300 barn worlds, generated and run on every core.

Run after ``make python-build``::

    .venv/bin/python python/bench/bench_nav.py [--worlds N] [--repeat R] [--threads T]

For each repeat (median reported): generating the worlds, running the navigate preset in them,
and, as a baseline in the same process, running the thesis's stack (goal_around_obstacle.toml:
avoid obstacle + move to goal, six sonars) in the same worlds. The target of the navigation
issue is the 300-world barn benchmark in under 60 s on 2 cores.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

from braitenberg import nav, sim

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--worlds", type=int, default=300)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--seed", type=int, default=2)
    ap.add_argument("--threads", type=int, default=None)
    a = ap.parse_args()
    preset = nav.navigate_preset()
    thesis = sim.Scenario.load(SCENARIOS / "goal_around_obstacle.toml")
    gen, run, base = [], [], []
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        ws = nav.worlds("barn", a.worlds, a.seed, threads=a.threads)
        t1 = time.perf_counter()
        runs = nav.run(preset, ws, threads=a.threads)
        t2 = time.perf_counter()
        nav.run(thesis, ws, threads=a.threads)
        t3 = time.perf_counter()
        gen.append(t1 - t0)
        run.append(t2 - t1)
        base.append(t3 - t2)
    t = nav.table(runs)
    cores = a.threads or os.cpu_count()
    print(f"barn, {a.worlds} worlds, seed {a.seed}, {cores} threads, median of {a.repeat}:")
    print(f"  generate           {statistics.median(gen):7.2f} s")
    print(f"  navigate preset    {statistics.median(run):7.2f} s  (success {t['success']:.3f}, "
          f"metric {t['metric']:.4f})")
    print(f"  total              {statistics.median(gen) + statistics.median(run):7.2f} s")
    print(f"  thesis stack       {statistics.median(base):7.2f} s  (baseline, same worlds)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
