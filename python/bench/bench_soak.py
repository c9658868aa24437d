"""Soak benchmark: long runs at bounded memory.

- 10^6 recorded ticks: the recording grows by its columns and nothing else (peak RSS against
  the recording's own size);
- 10^8 unrecorded ticks (``record=False``): resident memory stays flat, measured after every
  chunk of ticks; the run is stepped in chunks, so Ctrl-C stops it between chunks.

Prints ticks per second (median over the chunks) and the RSS at the start, the largest and at
the end, and exits 1 if memory grows (more than ``--slack-mb``) while unrecorded.

    .venv/bin/python python/bench/bench_soak.py [--recorded N] [--unrecorded N] [--chunk N]
        [--scenario NAME] [--slack-mb MB]

``--unrecorded 100000000`` is the issue's figure (about 3-4 minutes at ~500 000 ticks/s on
the thesis stack); the default is 10^7 for a quicker check.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time


def rss_mb() -> float:
    """This process's resident set size [MB] (Linux /proc; ru_maxrss elsewhere)."""
    try:
        with open("/proc/self/statm", encoding="ascii") as f:
            pages = int(f.read().split()[1])
        import os

        return pages * os.sysconf("SC_PAGE_SIZE") / 1e6
    except OSError:
        import resource

        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e3


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--recorded", type=int, default=1_000_000)
    p.add_argument("--unrecorded", type=int, default=10_000_000)
    p.add_argument("--chunk", type=int, default=1_000_000)
    p.add_argument("--scenario", default="wall_following",
                   help="a built-in scenario (braitenberg.data.scenarios()); it is made to "
                        "run as long as asked (duration and max_ticks raised, no stop)")
    p.add_argument("--slack-mb", type=float, default=8.0)
    args = p.parse_args(argv)

    from braitenberg import data, sim

    base = data.scenario(args.scenario)
    dt = float(base.to_dict()["dt_s"])

    def long(ticks: int) -> sim.Scenario:
        return base.with_overrides({"duration_s": ticks * dt * 1.01, "max_ticks": ticks * 2,
                                    "stop_on_collision": False, "after_goal": "same"})

    # 1. recorded
    r0 = rss_mb()
    s = sim.Simulation(long(args.recorded), record=True)
    t = time.perf_counter()
    s.step(args.recorded)
    wall = time.perf_counter() - t
    rec = s.recording()
    own = sum(rec[n].nbytes for n in rec.names) / 1e6
    r1 = rss_mb()
    print(f"recorded: {len(rec)} ticks, {len(rec.names)} signals, {wall:.1f} s "
          f"({len(rec) / wall:,.0f} ticks/s); RSS {r0:.0f} -> {r1:.0f} MB, the recording's "
          f"columns {own:.0f} MB (a copy of them lives in Python as well)")
    del rec, s

    # 2. unrecorded, in chunks
    s = sim.Simulation(long(args.unrecorded), record=False)
    samples, rates = [], []
    done = 0
    start_rss = rss_mb()
    while done < args.unrecorded:
        n = min(args.chunk, args.unrecorded - done)
        t = time.perf_counter()
        state = s.step(n)
        rates.append(n / (time.perf_counter() - t))
        done += n
        samples.append(rss_mb())
        if state != "running":
            print(f"the run ended after {done} ticks ({s.ended}); stopping", file=sys.stderr)
            break
    grow = max(samples) - start_rss
    print(f"unrecorded: {done:,} ticks in chunks of {args.chunk:,}: median "
          f"{statistics.median(rates):,.0f} ticks/s; RSS {start_rss:.1f} MB at the start, "
          f"{max(samples):.1f} MB at most, {samples[-1]:.1f} MB at the end "
          f"(+{grow:.1f} MB, allowed {args.slack_mb:.0f})")
    return 0 if grow <= args.slack_mb else 1


if __name__ == "__main__":
    sys.exit(main())
