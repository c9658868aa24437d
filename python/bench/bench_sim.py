"""Simulation steps per second: braitenberg's simulator vs IR-SIM on the same world.

Run after ``make python-build`` with IR-SIM installed (``python/requirements-bench.txt``)::

    .venv/bin/pip install -r python/requirements-bench.txt
    .venv/bin/python python/bench/bench_sim.py [--steps N] [--repeat R] [--quick] [--wall]

The world, built for both simulators from the numbers below: a 20 m x 20 m walled arena, ten
discs of radius 0.5 m, one robot of footprint radius 0.35 m starting at (2, 2) heading 45
degrees for a goal at (18, 18), one 16-ray range sensor at the body centre spanning 180
degrees (rays at -90 .. +90 degrees, edges included), range 10 m, no noise, a step of 0.05 s.
The discs stand off the diagonal, so both robots drive ``--steps`` steps (default 200 = 10 s)
without reaching the goal or touching anything; the script checks this, and that both
sensors read the same ranges at the start.

Times are this process's CPU time (``time.process_time``; both simulators step on one
thread, and other processes on a shared machine then do not count), or wall-clock time with
``--wall``. Each robot steers itself to the goal: braitenberg's thesis robot (4-wheel steering, inverse
kinematics, torques) with the fuzzy move-to-goal behaviour and the adder's head-on turn;
IR-SIM's differential-drive robot with its ``dash`` behaviour. IR-SIM runs headless (no
figure). Figures are medians over ``--repeat`` runs, each on a freshly built world (building
is not timed; braitenberg gets ten times as many runs, as each takes under a millisecond):

- braitenberg ``Simulation.step(n)``: the steps in one call (the loop in Rust), recording on;
- braitenberg ``Simulation.step()`` per step from a Python loop (what a Python controller
  that steps the world one tick at a time pays), recording on;
- braitenberg ``sim.run(scenario)``: a whole run of ``--steps`` steps, including building the
  simulation from the scenario and handing the recording to numpy;
- IR-SIM ``env.step()`` per step from a Python loop (its only way of stepping).
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path
from collections.abc import Callable
from typing import Any

import numpy as np

os.environ.setdefault("MPLBACKEND", "Agg")

ARENA_M = 20.0
DT_S = 0.05
RAYS = 16
SPREAD_DEG = 180.0
RANGE_M = 10.0
ROBOT_RADIUS_M = 0.35
START = (2.0, 2.0, math.radians(45.0))
GOAL = (18.0, 18.0)
GOAL_RADIUS_M = 0.5
OBSTACLE_RADIUS_M = 0.5
#: Ten disc centres, all at least 2.5 m off the start-goal diagonal.
OBSTACLES = (
    (6.0, 2.5), (10.0, 5.0), (14.0, 3.0), (17.0, 8.0), (15.0, 11.0),
    (2.5, 7.0), (4.0, 11.0), (6.0, 15.0), (10.0, 16.5), (13.0, 18.5),
)


def braitenberg_scenario(steps: int) -> dict[str, Any]:
    """The world as a braitenberg scenario (the structure of a scenario TOML file)."""
    return {
        "name": "bench_sim",
        "dt_s": DT_S,
        "duration_s": steps * DT_S,
        "seed": 0,
        "stop_on_collision": True,
        "after_goal": "stop",
        "world": {
            "arena": {"width_m": ARENA_M, "height_m": ARENA_M},
            "obstacles": [
                {"kind": "circle", "center_m": [x, y], "radius_m": OBSTACLE_RADIUS_M} for x, y in OBSTACLES
            ],
            "goals": [{"at_m": list(GOAL), "reach_radius_m": GOAL_RADIUS_M}],
        },
        "robot": {
            "start": {"x_m": START[0], "y_m": START[1], "heading_rad": START[2]},
            "footprint": {"kind": "circle", "radius_m": ROBOT_RADIUS_M},
        },
        "sensors": {
            "obstacle": {
                "fan": {
                    "count": RAYS,
                    "spread_deg": SPREAD_DEG,
                    "beam_width_deg": 0.0,
                    "max_range_m": RANGE_M,
                    "rays_per_beam": 1,
                }
            },
            "wall": "none",
        },
        "behaviors": [{"type": "move_to_goal"}],
        "coordinator": {"type": "adder", "head_on_gain_per_s": 1.0},
    }


def irsim_world() -> dict[str, Any]:
    """The world as an IR-SIM YAML document (as a dict)."""
    a = ARENA_M
    return {
        "world": {"height": a, "width": a, "step_time": DT_S, "sample_time": DT_S, "collision_mode": "stop"},
        "robot": [
            {
                "kinematics": {"name": "diff"},
                "shape": {"name": "circle", "radius": ROBOT_RADIUS_M},
                "state": [START[0], START[1], START[2]],
                "goal": [GOAL[0], GOAL[1], 0.0],
                "goal_threshold": GOAL_RADIUS_M,
                "vel_max": [1.0, 1.0],
                "behavior": {"name": "dash"},
                "sensors": [
                    {
                        "name": "lidar2d",
                        "range_min": 0.0,
                        "range_max": RANGE_M,
                        "angle_range": math.radians(SPREAD_DEG),
                        "number": RAYS,
                        "noise": False,
                    }
                ],
            }
        ],
        "obstacle": [
            {
                "number": len(OBSTACLES),
                "distribution": {"name": "manual"},
                "shape": [{"name": "circle", "radius": OBSTACLE_RADIUS_M}],
                "state": [[x, y, 0.0] for x, y in OBSTACLES],
            },
            {
                "number": 1,
                "distribution": {"name": "manual"},
                "shape": [{"name": "linestring", "vertices": [[0, 0], [a, 0], [a, a], [0, a], [0, 0]]}],
                "state": [[0.0, 0.0, 0.0]],
            },
        ],
    }


#: The clock: this process's CPU time (other processes on a shared machine do not count;
#: both simulators step on one thread), or wall time with ``--wall``.
TIMER: Callable[[], float] = time.process_time


def median_rate(samples: list[float]) -> float:
    """Median of steps-per-second samples."""
    return statistics.median(samples)


def bench_braitenberg(steps: int, repeat: int) -> dict[str, Any]:
    """Steps per second of the three braitenberg paths, and the start scan."""
    from braitenberg import sim

    scenario = sim.Scenario.from_dict(braitenberg_scenario(steps))
    rates: dict[str, list[float]] = {"step(n)": [], "step() loop": [], "run()": []}
    end = None
    for _ in range(repeat):
        s = sim.Simulation(scenario)
        t = TIMER()
        s.step(steps)
        rates["step(n)"].append(steps / (TIMER() - t))
        end = s.ended, s.posture

        s = sim.Simulation(scenario)
        step = s.step
        t = TIMER()
        for _ in range(steps):
            step()
        rates["step() loop"].append(steps / (TIMER() - t))

        t = TIMER()
        rec = sim.run(scenario)
        rates["run()"].append(len(rec) / (TIMER() - t))
    if len(rec) != steps:
        raise RuntimeError(f"braitenberg: the run made {len(rec)} steps, not {steps} (end: {rec.end})")
    if rec.summary["collisions"] or rec.summary["goals_reached"]:
        raise RuntimeError(f"braitenberg: the run collided or reached the goal: {rec.summary}")
    first = sim.Simulation(scenario)
    first.step(1)
    # Left (counter-clockwise) first; reversed to IR-SIM's order (-90 .. +90 degrees).
    scan = np.array([x["range_m"] for x in first.state()["obstacle_sonars"]])[::-1]
    return {"rates": {k: median_rate(v) for k, v in rates.items()}, "scan": scan, "end": end,
            "travelled_m": math.hypot(rec["x_m"][-1] - START[0], rec["y_m"][-1] - START[1])}


def bench_irsim(steps: int, repeat: int) -> dict[str, Any]:
    """IR-SIM's steps per second, and its start scan."""
    import yaml

    import irsim

    path = Path(tempfile.mkdtemp(prefix="bench_sim_")) / "world.yaml"
    path.write_text(yaml.safe_dump(irsim_world()))
    rates = []
    for _ in range(repeat):
        env = irsim.make(str(path), headless=True, log_level="ERROR")
        robot = env.robot
        scan = np.array(robot.get_lidar_scan()["ranges"], dtype=float) if hasattr(robot, "get_lidar_scan") else None
        step = env.step
        t = TIMER()
        for _ in range(steps):
            step()
        rates.append(steps / (TIMER() - t))
        state = np.asarray(robot.state).ravel()
        if robot.collision or robot.arrive:
            raise RuntimeError(f"IR-SIM: the robot collided or arrived (state {state.tolist()})")
        env.end(0) if hasattr(env, "end") else None
    return {"rate": median_rate(rates), "scan": scan,
            "travelled_m": math.hypot(state[0] - START[0], state[1] - START[1]),
            "version": getattr(irsim, "__version__", "?")}


def main(argv: list[str] | None = None) -> int:
    """Runs both simulators and prints the medians and ratios."""
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--steps", type=int, default=200, help="steps per run (<= 300: 15 s)")
    parser.add_argument("--repeat", type=int, default=7, help="runs (median)")
    parser.add_argument("--quick", action="store_true", help="3 runs of 100 steps (smoke test)")
    parser.add_argument("--wall", action="store_true", help="wall-clock time instead of CPU time")
    args = parser.parse_args(argv)
    global TIMER
    TIMER = time.perf_counter if args.wall else time.process_time
    if args.quick:
        args.steps, args.repeat = 100, 3
    if not 1 <= args.steps <= 300 or args.repeat < 1:
        parser.error("--steps must be in 1..300 (beyond 15 s a robot may reach the goal) and --repeat >= 1")
    try:
        import irsim  # noqa: F401
    except ImportError:
        parser.error("IR-SIM is not installed: .venv/bin/pip install -r python/requirements-bench.txt")

    # braitenberg's runs take well under a millisecond, so one preemption by another process
    # moves a sample a lot: ten times as many runs steady its median.
    ours = bench_braitenberg(args.steps, 10 * args.repeat)
    peer = bench_irsim(args.steps, args.repeat)
    print(f"world: {ARENA_M:g} m arena, {len(OBSTACLES)} discs r {OBSTACLE_RADIUS_M} m, robot r {ROBOT_RADIUS_M} m, "
          f"{RAYS} rays over {SPREAD_DEG:g} deg to {RANGE_M:g} m, dt {DT_S} s, {args.steps} steps; "
          f"medians of {10 * args.repeat} runs (braitenberg) and {args.repeat} (IR-SIM), "
          f"{'wall-clock' if args.wall else 'CPU'} time")
    if peer["scan"] is not None:
        diff = float(np.max(np.abs(ours["scan"] - peer["scan"])))
        print(f"start scan, largest difference between the two sensors: {diff:.2e} m")
    print(f"travelled in {args.steps * DT_S:g} s: braitenberg {ours['travelled_m']:.2f} m, "
          f"IR-SIM {peer['travelled_m']:.2f} m (neither collided nor arrived)")
    print()
    print(f"  {'simulator, path':44s} {'steps/s':>12s} {'us/step':>9s} {'vs IR-SIM':>10s}")
    for name, rate in ours["rates"].items():
        print(f"  {'braitenberg ' + name:44s} {rate:12,.0f} {1e6 / rate:9.1f} {rate / peer['rate']:9.0f}x")
    print(f"  {'IR-SIM ' + peer['version'] + ' env.step() loop':44s} {peer['rate']:12,.0f} "
          f"{1e6 / peer['rate']:9.1f} {1:9.0f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
