"""The main job: every experiment of the thesis, run, measured, drawn and reported.

``braitenberg thesis --out DIR`` (or :func:`run_thesis`) runs the scenarios of
``scenarios/`` (the repository's folder, or the copies built into the extension module when
the package is installed without one) with their variants (avoid gain 0/2/3.5; goal round
an obstacle; narrow against clear "ahead"; wall following over six seeds; wall gain 0..2.5
in five runs; wander gain 0.2 against 0.4 over ten seeds; the thesis ring against a wide
ring; the emotion run over six seeds), evaluates the thesis's fuzzy systems, draws every
figure, and writes into ``DIR``:

- ``report.md`` and ``report.html`` (self-contained: images embedded): per experiment what
  the thesis says, what we measured and a verdict, with the pictures and replay commands;
- ``figures/*.png``;
- ``runs/*.npz``: every run (compressed), loadable with
  :meth:`braitenberg.sim.Recording.load` and replayable with
  ``braitenberg view --replay DIR/runs/NAME.npz``;
- ``results.json``: every run's summary and every measured number of the report.

All runs go to :func:`braitenberg.sim.run_batch` at once (Rust threads, without the GIL)
while the fuzzy figures are drawn; the compressed replays are written on threads while the
other figures are drawn. Progress goes to stderr: a bar on a terminal, one line per step
otherwise, nothing with ``quiet=True``.
"""

from __future__ import annotations

import concurrent.futures
import dataclasses
import json
import math
import os
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import IO, Any, Literal, overload

import numpy as np

from braitenberg import _native
from braitenberg import report as rp

__all__ = [
    "EXPERIMENTS",
    "Progress",
    "Run",
    "ThesisResult",
    "find_scenarios",
    "run_thesis",
]

#: Threads that compress the replays while the figures are drawn.
_SAVE_THREADS = max(1, min(4, os.cpu_count() or 1))

_THESIS_REF = "Şirin (2005), Behavior-based fuzzy control for a mobile robot"


# --- progress ---------------------------------------------------------------------------------


class Progress:
    """A small progress bar on ``stream`` (stderr by default).

    On a terminal the bar is redrawn in place; otherwise each step prints one line; with
    ``quiet`` nothing is printed.
    """

    def __init__(self, total: int, *, quiet: bool = False, stream: IO[str] | None = None,
                 width: int = 28) -> None:
        self.total = max(1, total)
        self.done = 0
        self.quiet = quiet
        self.stream = sys.stderr if stream is None else stream
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.width = width
        self.started = time.perf_counter()

    def step(self, label: str) -> None:
        """Marks one step done; ``label`` says what was done."""
        self.done = min(self.total, self.done + 1)
        if self.quiet:
            return
        elapsed = time.perf_counter() - self.started
        if self.tty:
            filled = round(self.width * self.done / self.total)
            bar = "#" * filled + "-" * (self.width - filled)
            line = f"\r[{bar}] {self.done:>3}/{self.total} {elapsed:5.1f} s  {label[:60]:<60}"
            self.stream.write(line)
            if self.done == self.total:
                self.stream.write("\n")
        else:
            self.stream.write(f"[{self.done}/{self.total}] {elapsed:.1f} s {label}\n")
        self.stream.flush()


# --- the runs ---------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class Run:
    """One simulation of the report: a scenario file, overrides and a file stem."""

    id: str
    scenario: str
    overrides: Mapping[str, Any]
    label: str


#: Figure 3-14's loop on the thesis's idealised controller and drive: no command filter, no
#: ramp or motor limits, only the scenario's 2 rad/s steering motors.
_IDEALISED_LOOP: Mapping[str, Any] = {
    "robot.drive": {"kind": "four_wheel_steer", "max_steer_rate_radps": 2.0, "actuators": "ideal"},
    "command_filter": {"time_constant_s": 0.0},
}


def _runs() -> list[Run]:
    runs: list[Run] = []
    for g in (0.0, 2.0, 3.5):
        runs.append(Run(f"avoid_gain_{g:g}", "avoid_gain.toml",
                        {"gains.avoid_obstacle": g}, f"avoid gain {g:g}"))
    runs.append(Run("goal_around_obstacle", "goal_around_obstacle.toml", {},
                    "avoid + move to goal"))
    runs.append(Run("goal_loop_narrow", "goal_loop.toml", dict(_IDEALISED_LOOP),
                    'narrow "ahead", idealised drive'))
    runs.append(Run("goal_loop_clear", "goal_loop.toml",
                    {**_IDEALISED_LOOP, "behaviors[1].variant": "clear_ahead"},
                    'clear "ahead", idealised drive'))
    runs.append(Run("goal_loop_instant_steering", "goal_loop.toml",
                    {"robot.drive": {"kind": "four_wheel_steer", "actuators": "ideal"},
                     "command_filter": {"time_constant_s": 0.0}},
                    'narrow "ahead", instant steering'))
    runs.append(Run("goal_loop_physical", "goal_loop.toml", {},
                    'narrow "ahead", physical drive'))
    for s in range(6):
        runs.append(Run(f"wall_following_seed{s}", "wall_following.toml", {"seed": s},
                        f"seed {s}"))
    for g in (0.0, 0.625, 1.25, 1.875, 2.5):
        runs.append(Run(f"wall_gain_{g:g}", "wall_gain.toml", {"gains.wall_following": g},
                        f"wall gain {g:g}"))
    for g in (0.2, 0.4):
        for s in range(10):
            runs.append(Run(f"wander_gain_{g:g}_seed{s}", "wander_gain.toml",
                            {"gains.wander": g, "seed": s}, f"wander gain {g:g}, seed {s}"))
    runs.append(Run("blind_spot_thesis_ring", "blind_spot.toml", {}, "thesis ring (-46..46 deg)"))
    runs.append(Run("blind_spot_wide_ring", "blind_spot.toml",
                    {"sensors.obstacle": "wide_front"}, "wide ring (-90..90 deg)"))
    for s in range(6):
        runs.append(Run(f"emotions_seed{s}", "emotions.toml", {"seed": s}, f"seed {s}"))
    return runs


#: Keys of the experiments, in report order.
EXPERIMENTS = (
    "fuzzy_systems", "avoid_gain", "goal_around_obstacle", "goal_loop", "wall_following",
    "wall_gain", "wander_gain", "blind_spot", "emotions", "kinematics", "physical_drive",
    "navigation",
)

#: Worlds per family in the report's navigation benchmark (``braitenberg bench nav`` runs 300),
#: from the test seed (the navigate preset was tuned on seed 1).
NAV_REPORT_WORLDS = 100
NAV_REPORT_SEED = 2


@overload
def find_scenarios(explicit: Path | None = None, *, builtin: Literal[False] = False) -> Path: ...
@overload
def find_scenarios(explicit: Path | None = None, *, builtin: bool) -> Path | None: ...
def find_scenarios(explicit: Path | None = None, *, builtin: bool = False) -> Path | None:
    """The folder of the thesis scenario files: ``explicit``, else ``$BRAITENBERG_SCENARIOS``,
    else ``./scenarios``, else the repository's ``scenarios/`` next to this package.

    With ``builtin=True``, when neither ``explicit`` nor the environment variable names a
    folder and none is found, returns None: the caller uses the copies built into the
    extension module (``braitenberg._native.builtin_scenarios()``), as an installed package
    with no checkout beside it does.

    Raises:
        FileNotFoundError: the folder named (or, without ``builtin``, every candidate) lacks
            a scenario file the report needs.
    """
    candidates: list[Path] = []
    named = explicit is not None or bool(os.environ.get("BRAITENBERG_SCENARIOS"))
    if explicit is not None:
        candidates.append(Path(explicit))
    elif os.environ.get("BRAITENBERG_SCENARIOS"):
        candidates.append(Path(os.environ["BRAITENBERG_SCENARIOS"]))
    else:
        candidates.append(Path("scenarios"))
        candidates.append(Path(__file__).resolve().parents[3] / "scenarios")
    needed = {r.scenario for r in _runs()}
    for c in candidates:
        if c.is_dir() and all((c / n).is_file() for n in needed):
            return c
    if builtin and not named and needed <= set(_native.builtin_scenarios()):
        return None
    where = ", ".join(repr(str(c)) for c in candidates)
    raise FileNotFoundError(
        f"cannot find the thesis scenario files ({', '.join(sorted(needed))}) in {where}; "
        "pass --scenarios DIR (the repository's scenarios/ folder) or set BRAITENBERG_SCENARIOS"
    )


# --- measuring --------------------------------------------------------------------------------


def _f(x: float | None, digits: int = 3) -> str:
    """A number as the report prints it (also used by the tests to find it)."""
    if x is None:
        return "-"
    x = float(x)
    if math.isinf(x):
        return "inf"
    return f"{x:.{digits}f}"


def _fraction_in_band(rec: Any, lo: float, hi: float) -> float:
    wall = np.asarray(rec["wall_clearance_m"], dtype=float)
    return float(np.mean((wall >= lo) & (wall <= hi))) if wall.size else 0.0


def _time_near_wall(rec: Any, within_m: float) -> float:
    wall = np.asarray(rec["wall_clearance_m"], dtype=float)
    return float(np.count_nonzero(wall < within_m) * rec.dt_s)


def _contact_bearing_deg(rec: Any) -> float | None:
    """Bearing of the first contact point off the body axis [deg] (0 ahead, 90 left)."""
    for e in rec.events:
        if e.get("kind") == "collision":
            at, robot = e.get("at_m"), e.get("robot_m")
            if at is None or robot is None:
                return None
            t = np.asarray(rec.t, dtype=float)
            k = int(np.clip(np.searchsorted(t, float(e["t_s"])), 0, len(t) - 1))
            heading = float(rec["heading_rad"][k])
            b = math.atan2(at[1] - robot[1], at[0] - robot[0]) - heading
            return math.degrees(math.atan2(math.sin(b), math.cos(b)))
    return None


@dataclasses.dataclass
class _Ctx:
    out: Path
    recs: dict[str, Any]
    runs: dict[str, Run]
    measured: dict[str, Any]
    figures: Callable[..., rp.Figure]
    threads: int | None = None
    progress: Callable[[str], None] = lambda _msg: None

    def replay(self, run_id: str) -> tuple[str, str]:
        return (self.runs[run_id].label,
                f"braitenberg view --replay {self.out / 'runs' / (run_id + '.npz')}")


def _verdict(ok: bool, partly: bool = False) -> str:
    return "reproduced" if ok else ("partly reproduced" if partly else "not reproduced")


def _exp_fuzzy(ctx: _Ctx) -> rp.Experiment:
    from braitenberg.fuzzy import thesis as ft

    two = ft.two_sensor_example()
    steer = two.evaluate(left=8.0, right=20.0)["steer"]
    strengths = [float(s) for s in two.firing_strengths()]
    mirrored = two.evaluate(left=20.0, right=8.0)["steer"]
    ctx.measured["fuzzy_systems"] = {"two_sensor_steer_rad": steer,
                                     "two_sensor_mirrored_steer_rad": mirrored,
                                     "two_sensor_strengths": strengths}
    ok = abs(abs(steer) - 0.87) < 0.005 and steer < 0
    rows = [
        rp.Row("steer for an obstacle 8 m on the left, right sensor 20 m (figure 3-7)",
               "0.87 rad (to the right)",
               f"{_f(steer, 4)} rad (negative = right, counter-clockwise positive)",
               _verdict(ok)),
        rp.Row("firing strengths of the three rules", "not given",
               ", ".join(_f(s, 2) for s in strengths), "shown"),
        rp.Row("the mirrored case (left 20 m, right 8 m)", "symmetric", f"{_f(mirrored, 4)} rad",
               _verdict(abs(mirrored + steer) < 1e-9)),
    ]
    figs = [
        ctx.figures("fig3-6_two_sensor_sets", "plot:memberships", two,
                    caption="Figure 3-6: the basic obstacle-avoid sets (close/far; "
                            "left/straight/right)"),
        ctx.figures("fig3-7_inference", "plot:rule_firing", two, {"left": 8.0, "right": 20.0},
                    caption="Figure 3-7: the inference for left = 8 m, right = 20 m"),
        ctx.figures("two_sensor_surface", "plot:control_surface", two,
                    caption="Control surface of the two-sensor example"),
        ctx.figures("fig3-9_3-10_obstacle_avoidance", "plot:memberships",
                    ft.obstacle_avoidance(), ncols=3,
                    caption="Figures 3-9 and 3-10: sonar input sets and steer output sets "
                            "(table 3-1)"),
        ctx.figures("fig3-12_move_to_goal", "plot:memberships", ft.move_to_goal(),
                    caption="Figure 3-12: move-to-goal input and output sets (table 3-2)"),
        ctx.figures("fig3-15_clear_ahead", "plot:membership", ft.move_to_goal_clear_ahead(),
                    "del_theta", caption='Figure 3-15: the clear "ahead" of move to goal'),
        ctx.figures("fig3-17_wall_following", "plot:memberships", ft.wall_following(),
                    caption="Figure 3-17: wall-following input and output sets (table 3-3)"),
    ]
    return rp.Experiment(
        "fuzzy_systems", "The fuzzy systems", "section 3.2, figures 3-6 .. 3-17",
        "With the sensor ranges 0..20 m and an obstacle 8 m away on the left, the fuzzy "
        "inference engine calculates 0.87 rad.",
        f"The two-sensor example gives {_f(steer, 4)} rad for left = 8 m, right = 20 m (the "
        "thesis's 0.87 rad to the right; here angles are counter-clockwise positive).",
        _verdict(ok), rows, figs,
        notes=["The membership functions are drawn by the engine itself (each curve is the "
               "firing strength of a one-term rule), so the pictures show exactly what the "
               "simulations use."])


def _exp_avoid_gain(ctx: _Ctx) -> rp.Experiment:
    ids = ["avoid_gain_0", "avoid_gain_2", "avoid_gain_3.5"]
    recs = [ctx.recs[i] for i in ids]
    s = [r.summary for r in recs]
    clear = [float(x["min_obstacle_clearance_m"]) for x in s]
    ctx.measured["avoid_gain"] = {"min_obstacle_clearance_m": clear,
                                  "ends": [x["end"] for x in s],
                                  "collisions": [x["collisions"] for x in s]}
    hit0 = s[0]["end"] == "collision"
    grows = clear[2] > clear[1] > 0 and all(x["collisions"] == 0 for x in s[1:])
    rows = [
        rp.Row("gain 0", "the behaviour is shut down: the robot drives into the obstacle",
               f"end {s[0]['end']}, {s[0]['collisions']} collision(s) at "
               f"{_f(s[0].get('first_collision_s'), 2)} s, min clearance {_f(clear[0])} m",
               _verdict(hit0)),
        rp.Row("gain 2 and 3.5", "the larger the gain, the stronger the reaction (a wider "
               "path round the obstacle)",
               f"min clearance {_f(clear[1])} m (gain 2), {_f(clear[2])} m (gain 3.5); "
               f"collisions {s[1]['collisions']}, {s[2]['collisions']}; goals reached at "
               f"{_f(s[1].get('first_goal_s'), 2)} s, {_f(s[2].get('first_goal_s'), 2)} s",
               _verdict(grows)),
    ]
    figs = [
        ctx.figures("fig2-17_avoid_gain_overlay", "plot:overlay", recs,
                    labels=["gain 0", "gain 2", "gain 3.5"],
                    caption="Figure 2-17: avoid-obstacle gain 0, 2 and 3.5"),
        ctx.figures("avoid_gain_0_world", "plot:world", recs[0],
                    caption="Gain 0: the robot with its sonar cones where it hits the obstacle"),
        ctx.figures("avoid_gain_3.5_world", "plot:world", recs[2],
                    caption="Gain 3.5 at the goal"),
    ]
    return rp.Experiment(
        "avoid_gain", "Avoid-obstacle gain", "section 2.1.3, figure 2-17",
        "The behaviour may be shut down with a zero gain, or its response increased by "
        "increasing the gain (gain changed from 0 to 2 and 3.5, head-on working too).",
        f"Gain 0 hits the obstacle; the minimum clearance grows from {_f(clear[1])} m (gain 2) "
        f"to {_f(clear[2])} m (gain 3.5), both reach the goal.",
        _verdict(hit0 and grows, hit0 or grows), rows, figs,
        [ctx.replay(i) for i in ids], "scenarios/avoid_gain.toml")


def _exp_goal_around(ctx: _Ctx) -> rp.Experiment:
    rec = ctx.recs["goal_around_obstacle"]
    s = rec.summary
    ok = s["end"] == "goals_reached" and s["collisions"] == 0
    ctx.measured["goal_around_obstacle"] = {k: s.get(k) for k in (
        "end", "first_goal_s", "collisions", "min_obstacle_clearance_m", "distance_m")}
    rows = [rp.Row("avoid obstacle + move to goal", "works perfectly: the robot goes round "
                   "the obstacle to the goal",
                   f"goal reached at {_f(s.get('first_goal_s'), 2)} s, {s['collisions']} "
                   f"collisions, min clearance {_f(s['min_obstacle_clearance_m'])} m, "
                   f"path {_f(s['distance_m'], 2)} m", _verdict(ok))]
    figs = [
        ctx.figures("fig3-13_goal_around_obstacle", "plot:world", rec,
                    caption="Figure 3-13: fuzzy avoid obstacle and fuzzy move to goal"),
        ctx.figures("fig3-11_sensors_4_5_6", "plot:sensor_outputs", rec,
                    ["front_right", "mid_right", "right"], "avoid_obstacle",
                    caption="Figure 3-11: sensors 4, 5, 6 and the avoid-obstacle engine output"),
    ]
    return rp.Experiment(
        "goal_around_obstacle", "Avoid obstacle and move to goal", "section 3.2, figure 3-13",
        "Tested with the move-to-goal behaviour, the obstacle-avoidance behaviour works "
        "perfectly.",
        f"The goal behind the obstacle is reached at {_f(s.get('first_goal_s'), 2)} s without "
        f"a collision (closest approach {_f(s['min_obstacle_clearance_m'])} m).",
        _verdict(ok), rows, figs, [ctx.replay("goal_around_obstacle")],
        "scenarios/goal_around_obstacle.toml")


def _orbit(rec: Any) -> tuple[float, float, float, float]:
    """Laps round the obstacle, its nearest and farthest distance in the second half [m] and
    the avoid behaviour's on/off switches per second."""
    ox, oy = rec.scenario.to_dict()["world"]["obstacles"][0]["at_m"]
    x, y = np.asarray(rec["x_m"]), np.asarray(rec["y_m"])
    laps = float(np.sum(np.diff(np.unwrap(np.arctan2(y - oy, x - ox))))) / (2.0 * math.pi)
    d = np.hypot(x - ox, y - oy)[len(x) // 2:]
    on = np.asarray(rec["raw.avoid_obstacle.steer_rad"]) != 0.0
    switches = float(np.count_nonzero(on[1:] != on[:-1])) / float(rec.summary["duration_s"])
    return laps, float(d.min()), float(d.max()), switches


def _exp_goal_loop(ctx: _Ctx) -> rp.Experiment:
    n, c = ctx.recs["goal_loop_narrow"], ctx.recs["goal_loop_clear"]
    i, ph = ctx.recs["goal_loop_instant_steering"], ctx.recs["goal_loop_physical"]
    sn, sc, si, sp = n.summary, c.summary, i.summary, ph.summary
    tick_rate = 1.0 / n.dt_s
    chatter = float(sn["steer_reversals_per_s"])
    laps, near, far, switches = _orbit(n)
    ctx.measured["goal_loop"] = {
        "narrow": {**{k: sn.get(k) for k in ("end", "duration_s", "goals_reached", "collisions")},
                   "laps_round_obstacle": laps, "second_half_distance_m": [near, far],
                   "avoid_switches_per_s": switches},
        "clear": {k: sc.get(k) for k in (
            "end", "first_goal_s", "collisions", "min_obstacle_clearance_m")},
        "instant_steering": {k: si.get(k) for k in (
            "end", "duration_s", "goals_reached", "collisions", "first_collision_s")},
        "physical": {k: sp.get(k) for k in (
            "end", "duration_s", "goals_reached", "collisions", "first_goal_s",
            "steer_reversals_per_s", "peak_wheel_torque_nm", "energy_j")}}
    narrow_fails = sn["goals_reached"] == 0
    narrow_loops = (narrow_fails and sn["end"] == "time_limit" and sn["collisions"] == 0
                    and abs(laps) > 1.0 / 3.0 and far < 4.0)
    clear_ok = sc["end"] == "goals_reached" and sc["collisions"] == 0
    physical_loops = sp["end"] == "time_limit" and sp["goals_reached"] == 0
    rows = [
        rp.Row('narrow "ahead" (table 3-2)', "the robot gets into a loop (detect obstacle, "
               "move away, move to the goal, detect obstacle), cannot move away from the "
               "obstacle and does not reach the goal",
               f"goal not reached: end {sn['end']} at {_f(sn['duration_s'], 2)} s, "
               f"{sn['collisions']} collision(s); {abs(laps):.2f} of a lap round the obstacle, "
               f"{near:.2f}..{far:.2f} m from it in the second half, avoid switching on and "
               f"off {switches:.0f} times a second; the commanded steer reverses "
               f"{chatter:.0f} times a second at {tick_rate:.0f} ticks a second",
               _verdict(narrow_loops, narrow_fails)),
        rp.Row('narrow "ahead", physical drive (command filter, ramp, motors)', "-",
               f"end {sp['end']} at {_f(sp['duration_s'], 2)} s, {sp['collisions']} "
               f"collision(s), {sp['goals_reached']} goal(s); steer reversals "
               f"{_f(sp['steer_reversals_per_s'], 2)} a second, peak wheel torque "
               f"{_f(sp['peak_wheel_torque_nm'], 2)} N m (idealised: "
               f"{_f(sn['peak_wheel_torque_nm'], 1)} N m), energy {_f(sp['energy_j'], 1)} J "
               f"(idealised: {_f(sn['energy_j'], 0)} J)", "shown"),
        rp.Row('clear "ahead" (figure 3-15)', "the robot reaches the goal",
               f"goal reached at {_f(sc.get('first_goal_s'), 2)} s, {sc['collisions']} "
               f"collisions, min clearance {_f(sc['min_obstacle_clearance_m'])} m",
               _verdict(clear_ok)),
        rp.Row('narrow "ahead", instant steering (table 5-1 as given)', "-",
               f"end {si['end']} at {_f(si['duration_s'], 2)} s, {si['collisions']} "
               f"collision(s), {si['goals_reached']} goal(s)", "shown"),
    ]
    figs = [
        ctx.figures("fig3-14_3-16_goal_loop", "plot:overlay", [n, c],
                    labels=['narrow "ahead"', 'clear "ahead"'],
                    caption='Figures 3-14 and 3-16: narrow against clear "ahead" with head-on'),
        ctx.figures("fig3-14_narrow_world", "plot:world", n,
                    caption='Narrow "ahead": the robot loops round the obstacle until the time '
                            'runs out'),
    ]
    return rp.Experiment(
        "goal_loop", 'Head-on and the clear "ahead"', "section 3.3, figures 3-14 .. 3-16",
        "With the head-on behaviour the robot may get into a loop and not move away from the "
        'obstacle; a clear "ahead" in the move-to-goal engine solves it.',
        f'Narrow "ahead": the robot loops round the obstacle, {near:.2f}..{far:.2f} m from it, '
        f'until the time runs out ({sn["end"]} at {_f(sn["duration_s"], 2)} s, '
        f'{sn["collisions"]} collisions); clear "ahead" reaches the goal at '
        f'{_f(sc.get("first_goal_s"), 2)} s. The loop is tick chatter of the idealised '
        f'controller: its steer reverses {chatter:.0f} times a second at {tick_rate:.0f} ticks '
        f'a second; on the physical drive the narrow robot '
        + ("loops too." if physical_loops else
           f'does not loop ({sp["end"]} at {_f(sp["duration_s"], 2)} s).'),
        _verdict(narrow_loops and clear_ok and physical_loops,
                 narrow_fails and clear_ok), rows, figs,
        [ctx.replay("goal_loop_narrow"), ctx.replay("goal_loop_clear")],
        "scenarios/goal_loop.toml",
        notes=["The loop runs on the idealised drive and controller (`robot.drive.actuators = "
               "\"ideal\"`, `command_filter.time_constant_s = 0`); the scenario file as it is "
               "runs on the physical defaults (the row 'physical drive'). "
               "Two settings of the scenario make the loop. The steering motors turn a wheel at "
               "most 2 rad/s (table 5-1 gives no limit; with instant steering, the row "
               "'instant steering', "
               "the narrow robot reaches the goal or drives into the obstacle, and no search "
               "with instant steering found a loop). The avoid gain is 7, so that avoid "
               "obstacle overrides move to goal near the obstacle.",
               "The loop is the thesis's cycle at the edge of the +-46 degree sonar cover: "
               "the obstacle enters the cone, avoid turns the robot away, the obstacle leaves "
               "the cone, move to goal turns it back. The cycle repeats about every two steps, "
               "and the robot creeps round the obstacle. The loop persists as the step shrinks "
               "(10, 5 and 2.5 ms), and it appears in 16 of 16 placements with the goal within "
               "1 m behind the obstacle (tests/end_to_end.rs)."])


#: One run of each scenario for the physical-drive table, and the idealised loop beside them.
_PHYSICAL_ROWS = ("avoid_gain_2", "goal_around_obstacle", "goal_loop_physical", "goal_loop_narrow",
                  "wall_following_seed0", "wall_gain_1.25", "wander_gain_0.2_seed0",
                  "blind_spot_thesis_ring", "emotions_seed0")


def _exp_physical_drive(ctx: _Ctx) -> rp.Experiment:
    rows = []
    worst_torque, worst_rate = 0.0, 0.0
    for run_id in _PHYSICAL_ROWS:
        rec, run = ctx.recs[run_id], ctx.runs[run_id]
        s = rec.summary
        rate = float(s["steer_reversals_per_s"])
        if run_id != "goal_loop_narrow":
            worst_torque = max(worst_torque, float(s["peak_wheel_torque_nm"]))
            worst_rate = max(worst_rate, rate)
        rows.append(rp.Row(
            f"{run.scenario} ({run.label})", "-",
            f"peak wheel torque {_f(s['peak_wheel_torque_nm'], 2)} N m, energy "
            f"{_f(s['energy_j'], 1)} J, steer reversals {_f(rate, 2)} a second "
            f"({100 * rate * rec.dt_s:.2f} % of the tick rate), wheel reversals "
            f"{_f(s['wheel_reversals_per_s'], 2)} a second", "shown"))
    ctx.measured["physical_drive"] = {
        r: {k: ctx.recs[r].summary[k] for k in (
            "peak_wheel_torque_nm", "energy_j", "steer_reversals_per_s",
            "wheel_reversals_per_s")} for r in _PHYSICAL_ROWS}
    return rp.Experiment(
        "physical_drive", "The drive's physics in every run", "table 5-1, section 5.4.4",
        "Table 5-1 gives no actuator limits.",
        f"On the physical defaults (steering motors 3 rad/s, 10 N m drive motors, a 1 m/s^2 "
        f"ramp, the command filter) no run needs more than {worst_torque:.2f} N m at a wheel or "
        f"reverses its steer more than {worst_rate:.2f} times a second; the idealised figure "
        f"3-14 run (goal_loop.toml, idealised drive) is the contrast.",
        "shown", rows, [], [], None,
        notes=["Each quantity is from the run's summary: `peak_wheel_torque_nm`, `energy_j`, "
               "`steer_reversals_per_s` (direction changes of the commanded steer beyond "
               "0.05 rad) and `wheel_reversals_per_s` (wheel 1's spin changing sign). "
               "ARCHITECTURE.md \"Physical drive\" gives each limit's reason; "
               "`cargo run --release -p braitenberg-sim --example physical_drive` runs every "
               "scenario on both drives at 10, 5 and 2.5 ms."])


def _exp_navigation(ctx: _Ctx) -> rp.Experiment:
    from braitenberg import nav, sim

    preset = nav.navigate_preset()
    thesis_stack = sim.Scenario.from_str(
        _native.builtin_scenarios()["goal_around_obstacle.toml"], "toml")
    ours = nav.bench(preset, families=nav.FAMILIES, count=NAV_REPORT_WORLDS,
                     seed=NAV_REPORT_SEED, threads=ctx.threads)
    theirs = [nav.table(nav.run(thesis_stack, [w for w in ours.worlds if w["family"] == f],
                                threads=ctx.threads)) for f in nav.FAMILIES]
    figs = []
    for stem, fn, caption in (
        ("navigation_difficulty", lambda path: nav.plot_difficulty(ours, save=path),
         "Success of the navigate preset against world difficulty (quintiles of the mean rank "
         "over BARN's five difficulty metrics)."),
        ("navigation_samples", lambda path: nav.plot_samples(preset, ours, save=path),
         "Sample runs, failures first: the world, the shortest path for the footprint "
         "(dashed) and the robot's path."),
    ):
        _close(fn(ctx.out / "figures" / f"{stem}.png"))
        ctx.progress(f"figure {stem}")
        figs.append(rp.Figure(f"figures/{stem}.png", caption))
    rows = []
    for f, t_thesis in zip(nav.FAMILIES, theirs):
        t = ours.tables[f]
        for who, tab in (("navigate preset", t), ("thesis stack", t_thesis)):
            rows.append(rp.Row(
                f"{f}, {who}", "-",
                f"success {tab['success']:.3f}, collision {tab['collision']:.3f}, timeout "
                f"{tab['timeout']:.3f}, metric {tab['metric']:.4f}", "shown"))
    ref = nav.DWA_REFERENCE
    rows.append(rp.Row("BARN, ROS move_base + DWA (Perille et al. 2020)", "-",
                       f"success {ref['success']:.3f}, collision {ref['collision']:.3f}, "
                       f"timeout {ref['timeout']:.3f}, metric {ref['metric']:.4f}", "shown"))
    ctx.measured["navigation"] = {"navigate": ours.tables,
                                  "thesis_stack": dict(zip(nav.FAMILIES, theirs)),
                                  "worlds": NAV_REPORT_WORLDS, "seed": NAV_REPORT_SEED}
    b, tb = ours.tables["barn"], theirs[0]
    return rp.Experiment(
        "navigation", "Navigation through clutter (an addition, not a thesis result)",
        "chapter 6 (conclusion), BARN (Perille et al. 2020)",
        "The thesis shows its stack in one arena with one point obstacle.",
        f"On {NAV_REPORT_WORLDS} generated worlds per family (test seed {NAV_REPORT_SEED}), the "
        f"navigate preset (scenarios/navigate.toml: fuzzy free-direction choice, fuzzy speed "
        f"control, a frustration-released boundary following, lidar, physical 4WS drive) "
        f"reaches the goal in {b['success']:.0%} of the barn worlds with {b['collision']:.1%} "
        f"collisions; the thesis's avoid + move-to-goal stack in the same worlds reaches "
        f"{tb['success']:.0%} and collides in {tb['collision']:.0%}.",
        "shown", rows, figs, [], "navigate.toml",
        notes=["Our barn worlds follow BARN's generator (cellular automaton on 30 x 30 cells "
               "of 0.15 m) but keep only worlds a 0.35 m disc (footprint 0.3 m plus 0.05 m) "
               "can cross; with that footprint they are sparser than BARN's Jackal worlds, "
               "and our simulator is not Gazebo: the DWA row is BARN's published figure, not "
               "a run here. `braitenberg bench nav --family all --worlds 300` gives the full "
               "benchmark; ARCHITECTURE.md \"Navigation\" describes the preset."])


def _exp_wall_following(ctx: _Ctx) -> rp.Experiment:
    ids = [f"wall_following_seed{s}" for s in range(6)]
    recs = [ctx.recs[i] for i in ids]
    band = [_fraction_in_band(r, 0.2, 1.5) for r in recs]
    dist = [float(r.summary["distance_m"]) for r in recs]
    good = sum(b >= 0.8 for b in band)
    ctx.measured["wall_following"] = {"fraction_0.2_1.5_m": band, "distance_m": dist,
                                      "seeds_at_least_80_percent": good}
    ok = good >= 5
    rows = [
        rp.Row("share of the run 0.2..1.5 m from a wall (6 seeds)", "the robot follows the "
               "walls (figure 3-19)", ", ".join(f"{100 * b:.1f} %" for b in band) +
               f" ({good} of 6 seeds at least 80 %)", _verdict(ok, good >= 3)),
        rp.Row("distance travelled", "not given", ", ".join(_f(d, 1) for d in dist) + " m",
               "shown"),
    ]
    figs = [
        ctx.figures("fig3-19_wall_following", "plot:world", recs[0],
                    caption="Figure 3-19: wall following, wander and head-on at constant speed "
                            "(seed 0)"),
        ctx.figures("fig3-18_wall_sensors", "plot:sensor_outputs", recs[0],
                    ["wall_sonar.front_m", "wall_sonar.left_m"], "wall_following",
                    caption="Figure 3-18: front sensor, left sensor and the wall engine output"),
    ]
    return rp.Experiment(
        "wall_following", "Wall following", "section 3.4, figures 3-18, 3-19",
        "Fuzzy wall following with wander and head-on at constant speed follows the walls of "
        "the arena.",
        f"In {good} of 6 seeds the robot stays 0.2..1.5 m from a wall for at least 80 % of the "
        "run; where it fails it is held at a corner.",
        _verdict(ok, good >= 3), rows, figs, [ctx.replay(i) for i in ids[:1]],
        "scenarios/wall_following.toml")


def _exp_wall_gain(ctx: _Ctx) -> rp.Experiment:
    gains = [0.0, 0.625, 1.25, 1.875, 2.5]
    ids = [f"wall_gain_{g:g}" for g in gains]
    recs = [ctx.recs[i] for i in ids]
    times = [_time_near_wall(r, 1.0) for r in recs]
    ctx.measured["wall_gain"] = {"gains": gains, "time_within_1_m_s": times,
                                 "first_goal_s": [r.summary.get("first_goal_s") for r in recs]}
    ok = all(b > a for a, b in zip(times, times[1:]))
    rows = [rp.Row("time within 1 m of the wall, gains 0, 0.625, 1.25, 1.875, 2.5",
                   "the robot follows the wall the longer, the larger the gain",
                   ", ".join(_f(t, 2) for t in times) + " s", _verdict(ok))]
    figs = [ctx.figures("fig5-8_wall_gain", "plot:overlay", recs,
                        labels=[f"wall gain {g:g}" for g in gains],
                        caption="Figure 5-8: wall-following gain 0 to 2.5 in 5 runs")]
    return rp.Experiment(
        "wall_gain", "Wall-following gain", "section 5.4.1.1, figure 5-8",
        "Wall following and move to goal conflict; with the wall gain raised from 0 to 2.5 in "
        "5 runs the robot, starting close to the wall, follows it the more the larger the gain.",
        "Time within 1 m of the wall: " + ", ".join(_f(t, 2) for t in times) + " s.",
        _verdict(ok), rows, figs, [ctx.replay(i) for i in ids], "scenarios/wall_gain.toml")


def _exp_wander_gain(ctx: _Ctx) -> rp.Experiment:
    lo = [ctx.recs[f"wander_gain_0.2_seed{s}"] for s in range(10)]
    hi = [ctx.recs[f"wander_gain_0.4_seed{s}"] for s in range(10)]
    m_lo = [float(r.summary["mean_wall_clearance_m"]) for r in lo]
    m_hi = [float(r.summary["mean_wall_clearance_m"]) for r in hi]
    wins = sum(b > a for a, b in zip(m_lo, m_hi))
    mean_lo, mean_hi = float(np.mean(m_lo)), float(np.mean(m_hi))
    ctx.measured["wander_gain"] = {"mean_wall_clearance_m_0.2": m_lo,
                                   "mean_wall_clearance_m_0.4": m_hi,
                                   "mean_0.2": mean_lo, "mean_0.4": mean_hi, "wins": wins}
    ok = mean_hi > mean_lo and wins >= 7
    rows = [
        rp.Row("mean distance from the walls, wander gain 0.2 vs 0.4 (10 seeds)",
               "with the larger gain the robot gets away from the walls and travels the empty "
               "areas", f"{_f(mean_lo)} m vs {_f(mean_hi)} m; 0.4 further out in {wins} of 10 "
               "seeds", _verdict(ok, mean_hi > mean_lo)),
    ]
    figs = [
        ctx.figures("fig5-9_wander_0.2", "plot:world", lo[0],
                    caption="Figure 5-9: wander gain 0.2 (seed 0)"),
        ctx.figures("fig5-10_wander_0.4", "plot:world", hi[0],
                    caption="Figure 5-10: wander gain 0.4 (seed 0)"),
    ]
    return rp.Experiment(
        "wander_gain", "Wander gain", "section 5.4.1.2, figures 5-9, 5-10",
        "As the gain of the random wander steer is increased, the robot gets away from the "
        "walls and travels in the empty areas.",
        f"Mean wall distance {_f(mean_lo)} m at gain 0.2 against {_f(mean_hi)} m at 0.4, "
        f"larger in {wins} of 10 seeds: the effect is there but small, as wall following pulls "
        "the robot back.",
        _verdict(ok, mean_hi > mean_lo), rows, figs,
        [ctx.replay("wander_gain_0.2_seed0"), ctx.replay("wander_gain_0.4_seed0")],
        "scenarios/wander_gain.toml")


def _exp_blind_spot(ctx: _Ctx) -> rp.Experiment:
    n, w = ctx.recs["blind_spot_thesis_ring"], ctx.recs["blind_spot_wide_ring"]
    sn, sw = n.summary, w.summary
    bearing = _contact_bearing_deg(n)
    ctx.measured["blind_spot"] = {"thesis_ring_end": sn["end"],
                                  "thesis_ring_contact_bearing_deg": bearing,
                                  "wide_ring_end": sw["end"],
                                  "wide_ring_min_obstacle_clearance_m":
                                      sw["min_obstacle_clearance_m"]}
    side = sn["end"] == "collision" and bearing is not None and abs(bearing) > 46.0
    wide_ok = sw["end"] == "goals_reached" and sw["collisions"] == 0
    rows = [
        rp.Row("thesis ring (six 16-degree sonars, -46..+46 deg)", "the robot does not see an "
               "obstacle outside -46..+46 deg and may hit it with its side or back",
               f"end {sn['end']} at {_f(sn['duration_s'], 2)} s, contact "
               f"{_f(bearing, 1)} deg off the body axis", _verdict(side)),
        rp.Row("wide ring (six 30-degree sonars, -90..+90 deg)", "(the thesis proposes no fix)",
               f"end {sw['end']}, {sw['collisions']} collisions, min clearance "
               f"{_f(sw['min_obstacle_clearance_m'])} m", "shown" if wide_ok else
               "not reproduced"),
    ]
    figs = [ctx.figures("sec5-4-2_blind_spot", "plot:overlay", [n, w],
                        labels=["thesis ring", "wide ring"],
                        caption="Section 5.4.2: the blind spot of the thesis ring"),
            ctx.figures("sec5-4-2_thesis_ring_world", "plot:world", n,
                        caption="The thesis ring at the moment of the side hit")]
    return rp.Experiment(
        "blind_spot", "The sonar blind spot", "section 5.4.2",
        "The sensors look at -46..+46 degrees; the robot does not see an obstacle outside this "
        "range and may crash its back or sides into it.",
        f"With the thesis ring the robot hits the obstacle {_f(bearing, 1)} degrees off its "
        "axis; the wide ring avoids it and reaches the goal.",
        _verdict(side and wide_ok, side), rows, figs,
        [ctx.replay("blind_spot_thesis_ring"), ctx.replay("blind_spot_wide_ring")],
        "scenarios/blind_spot.toml")


def _exp_emotions(ctx: _Ctx) -> rp.Experiment:
    recs = [ctx.recs[f"emotions_seed{s}"] for s in range(6)]
    hunger = [int(r.summary.get("emotion_activations", {}).get("hunger", 0)) for r in recs]
    goals = [int(r.summary["goals_reached"]) for r in recs]
    hits = [int(r.summary["collisions"]) for r in recs]
    ctx.measured["emotions"] = {"hunger_activations": hunger, "goals_reached": goals,
                                "collisions": hits}
    every = all(g + 1 >= h and g <= h for g, h in zip(goals, hunger))
    close = all(h in (6, 7) for h in hunger)
    rows = [
        rp.Row("hunger activations in 150 s (6 seeds)", "7", ", ".join(map(str, hunger)),
               _verdict(all(h == 7 for h in hunger), close)),
        rp.Row("goal reached per activation", "every time (7 of 7)",
               ", ".join(f"{g} of {h}" for g, h in zip(goals, hunger)),
               _verdict(all(g == h for g, h in zip(goals, hunger)), every)),
        rp.Row("collisions with the obstacle", "1", ", ".join(map(str, hits)),
               _verdict(all(h == 1 for h in hits), all(h <= 1 for h in hits))),
    ]
    figs = [
        ctx.figures("fig5-13_emotion_run", "plot:world", recs[0],
                    caption="Figure 5-13: the emotion-based run, 150 s (seed 0)"),
        ctx.figures("fig5-11_emotions", "plot:emotions", recs[0], gains=True,
                    caption="Figure 5-11: hunger and wander, and the gains they set"),
    ]
    return rp.Experiment(
        "emotions", "Emotion-based architecture", "section 5.4.3, figures 5-11 .. 5-13",
        "Run for 150 s with the timer emotions Hunger and Wander, Hunger activated 7 times, "
        "the robot reached the goal every time and hit the obstacle once.",
        f"Hunger activated {', '.join(map(str, hunger))} times in six seeds, the goal reached "
        f"{', '.join(map(str, goals))} times, collisions {', '.join(map(str, hits))}.",
        "partly reproduced" if close and every else "not reproduced", rows, figs,
        [ctx.replay("emotions_seed0")], "scenarios/emotions.toml")


def _exp_kinematics(ctx: _Ctx) -> rp.Experiment:
    rec = ctx.recs["goal_around_obstacle"]
    steer = np.column_stack([rec[f"steer_angle_{i}_rad"] for i in range(1, 5)])
    speed = np.column_stack([rec[f"wheel_speed_{i}_radps"] for i in range(1, 5)])
    torque = np.column_stack([rec[f"wheel_torque_{i}_nm"] for i in range(1, 5)])
    m = {"max_abs_steer_rad": float(np.max(np.abs(steer))),
         "max_abs_wheel_speed_radps": float(np.max(np.abs(speed))),
         "max_abs_wheel_torque_nm": float(np.max(np.abs(torque))),
         "max_abs_wheel_torque_after_1s_nm":
             float(np.max(np.abs(torque[np.asarray(rec.t) > 1.0]))),
         "energy_j": float(rec.summary["energy_j"])}
    ctx.measured["kinematics"] = m
    rows = [
        rp.Row("largest wheel angle", "plotted, no number", f"{_f(m['max_abs_steer_rad'])} rad",
               "shown"),
        rp.Row("largest wheel speed", "plotted, no number",
               f"{_f(m['max_abs_wheel_speed_radps'])} rad/s", "shown"),
        rp.Row("largest wheel torque", "plotted, no number",
               f"{_f(m['max_abs_wheel_torque_nm'])} N m (the start from rest); "
               f"{_f(m['max_abs_wheel_torque_after_1s_nm'])} N m after the first second",
               "shown"),
        rp.Row("energy of the run", "not given", f"{_f(m['energy_j'], 2)} J", "shown"),
    ]
    figs = [ctx.figures("fig5-15_kinematics", "plot:kinematics", rec,
                        caption="Figure 5-15: wheel angles, speeds, torques, twist and power "
                                "of the run of figure 3-13 (figure 5-14)")]
    return rp.Experiment(
        "kinematics", "Kinematic and dynamic variables", "section 5.4.4, figures 5-14, 5-15",
        "For an example run, the kinematic and dynamic variables are shown.",
        "The same variables for the run of figure 3-13, from the 4WS4WD model of chapter 4.",
        "shown", rows, figs, [ctx.replay("goal_around_obstacle")],
        "scenarios/goal_around_obstacle.toml")


_BUILDERS: dict[str, Callable[[_Ctx], rp.Experiment]] = {
    "fuzzy_systems": _exp_fuzzy,
    "avoid_gain": _exp_avoid_gain,
    "goal_around_obstacle": _exp_goal_around,
    "goal_loop": _exp_goal_loop,
    "wall_following": _exp_wall_following,
    "wall_gain": _exp_wall_gain,
    "wander_gain": _exp_wander_gain,
    "blind_spot": _exp_blind_spot,
    "emotions": _exp_emotions,
    "kinematics": _exp_kinematics,
    "physical_drive": _exp_physical_drive,
    "navigation": _exp_navigation,
}

_FIGURE_COUNT = {"fuzzy_systems": 7, "avoid_gain": 3, "goal_around_obstacle": 2, "goal_loop": 2,
                 "wall_following": 2, "wall_gain": 1, "wander_gain": 2, "blind_spot": 2,
                 "emotions": 2, "kinematics": 1, "physical_drive": 0, "navigation": 2}


# --- the whole job ----------------------------------------------------------------------------


@dataclasses.dataclass
class ThesisResult:
    """What :func:`run_thesis` wrote and found."""

    out: Path
    markdown: Path
    html: Path
    results: Path
    experiments: list[rp.Experiment]
    reproduced: int
    partly: int
    total: int
    wall_s: float


def _jsonable(x: Any) -> Any:
    if isinstance(x, Mapping):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, (np.floating, float)):
        v = float(x)
        return v if math.isfinite(v) else (None if math.isnan(v) else ("inf" if v > 0 else "-inf"))
    if isinstance(x, np.integer):
        return int(x)
    return x


def run_thesis(out: Path | str, *, quiet: bool = False, scenarios: Path | str | None = None,
               threads: int | None = None, stream: IO[str] | None = None) -> ThesisResult:
    """Runs every thesis experiment and writes the report into ``out`` (see the module docs).

    Args:
        out: the report folder (created if needed).
        quiet: print no progress.
        scenarios: the folder of the scenario files (default: :func:`find_scenarios`).
        threads: Rust worker threads for the runs (default: every core).
        stream: where progress goes (default stderr).
    """
    from braitenberg import plot, sim

    started = time.perf_counter()
    out = Path(out)
    scen_dir = find_scenarios(Path(scenarios) if scenarios is not None else None,
                              builtin=True)
    figs_dir, runs_dir = out / "figures", out / "runs"
    for d in (out, figs_dir, runs_dir):
        d.mkdir(parents=True, exist_ok=True)
    runs = _runs()
    total_steps = 2 + len(runs) + sum(_FIGURE_COUNT.values()) + 1
    progress = Progress(total_steps, quiet=quiet, stream=stream)

    bases: dict[str, Any] = {}
    builtin = _native.builtin_scenarios() if scen_dir is None else {}
    for name in sorted({r.scenario for r in runs}):
        bases[name] = (sim.Scenario.from_str(builtin[name], "toml") if scen_dir is None
                       else sim.Scenario.load(str(scen_dir / name)))
    scenario_list = [bases[r.scenario].with_overrides(dict(r.overrides)) if r.overrides
                     else bases[r.scenario] for r in runs]
    progress.step(f"loaded {len(bases)} scenario files, {len(runs)} runs")

    def draw(stem: str, kind: str, *args: Any, caption: str, **kwargs: Any) -> rp.Figure:
        fn = getattr(plot, kind.split(":", 1)[1])
        path = figs_dir / f"{stem}.png"
        fig = fn(*args, save=path, **kwargs)
        _close(fig)
        progress.step(f"figure {stem}")
        return rp.Figure(f"figures/{stem}.png", caption)

    measured: dict[str, Any] = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=1) as pool:
        batch = pool.submit(sim.run_batch, scenario_list, threads=threads)
        # the fuzzy figures need no simulation: draw them while the runs go
        fuzzy = _exp_fuzzy(_Ctx(out, {}, {}, measured, draw))
        recordings = batch.result()
    progress.step(f"simulated {len(runs)} runs "
                  f"({sum(int(r.summary['ticks']) for r in recordings)} ticks)")
    recs = {r.id: rec for r, rec in zip(runs, recordings)}
    by_id = {r.id: r for r in runs}
    # Compressed replays (zlib runs without the GIL) are written while the figures are drawn.
    with concurrent.futures.ThreadPoolExecutor(max_workers=_SAVE_THREADS) as savers:
        saves = [(r.id, savers.submit(rec.save, runs_dir / f"{r.id}.npz", compress=True))
                 for r, rec in zip(runs, recordings)]
        ctx = _Ctx(out, recs, by_id, measured, draw, threads, progress.step)
        experiments = [fuzzy] + [_BUILDERS[k](ctx) for k in EXPERIMENTS
                                 if k != "fuzzy_systems"]
        for run_id, done in saves:
            done.result()
            progress.step(f"saved runs/{run_id}.npz")

    wall = time.perf_counter() - started
    counts = dict.fromkeys(rp.VERDICTS, 0)
    for e in experiments:
        counts[e.verdict] += 1
    judged = len(experiments) - counts["shown"]
    report = rp.Report(
        title="Behavior-based fuzzy control for a mobile robot: the thesis reproduced",
        intro=[
            f"Every experiment of {_THESIS_REF}, run again with the braitenberg simulator "
            "(Rust core, Python bindings). For each: what the thesis says, what we measured, "
            "and a verdict.",
            f"{counts['reproduced']} of {judged} results reproduced, "
            f"{counts['partly reproduced']} in part, {counts['not reproduced']} not; "
            f"{counts['shown']} shown without a claim to check. "
            f"{len(runs)} simulations, {sum(int(r.summary['ticks']) for r in recordings)} "
            f"ticks of {_f(recordings[0].dt_s * 1000, 0)} ms; report made in {wall:.1f} s.",
            "World geometry is not given by the thesis: a 20 m x 20 m arena with one point "
            "obstacle (section 5.1.5), the robot of table 5-1 with six 16-degree front sonars "
            "and three wall sensors (scenarios/README.md). Angles are counter-clockwise "
            "positive (left positive), so the thesis's steer to the right is negative here.",
        ],
        experiments=experiments,
        footer=["Made by `braitenberg thesis`; every run is in runs/ (replay with "
                "`braitenberg view --replay FILE.npz`), every number in results.json."],
    )
    md = rp.write_markdown(report, out / "report.md")
    page = rp.write_html(report, out / "report.html")
    results = out / "results.json"
    results.write_text(json.dumps(_jsonable({
        "measured": measured,
        "verdicts": {e.key: e.verdict for e in experiments},
        "runs": {r.id: {"scenario": r.scenario, "overrides": dict(r.overrides),
                        "summary": rec.summary} for r, rec in zip(runs, recordings)},
    }), indent=2) + "\n", encoding="utf-8")
    progress.step("wrote report.md, report.html, results.json")
    return ThesisResult(out, md, page, results, experiments, counts["reproduced"],
                        counts["partly reproduced"], judged, time.perf_counter() - started)


def _close(fig: Any) -> None:
    if "matplotlib.pyplot" in sys.modules:
        import matplotlib.pyplot as plt

        plt.close(fig)


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m braitenberg thesis`` without the rest of the command line."""
    from braitenberg.cli import main as cli_main

    return cli_main(["thesis", *(argv or [])])
