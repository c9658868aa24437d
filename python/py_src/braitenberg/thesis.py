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
import threading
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
        self._lock = threading.Lock()

    def step(self, label: str) -> None:
        """Marks one step done; ``label`` says what was done (thread-safe)."""
        with self._lock:
            self._step(label)

    def _step(self, label: str) -> None:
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

#: Figure 2-17's gains (0, 2, 3.5) and the gains beside them for the sensitivity line.
AVOID_GAINS = (0.0, 1.0, 2.0, 3.5, 5.0)
#: Figure 2-17: the widening of the closest approach from gain 2 to gain 3.5 that counts as
#: "a stronger reaction" [m]: a seventh of the robot's 0.35 m radius.
AVOID_WIDENING_COUNTS_M = 0.05
#: Figure 3-13: how far the obstacle stands off the start-goal line [m] (0.1 in the file).
GOAL_AROUND_OFFSETS = (0.0, 0.05, 0.1, 0.3, 0.5)
#: Figure 3-14: the avoid gains and head-on gains tried instead of the scenario's 7 and 0.5.
LOOP_AVOID_GAINS = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0)
LOOP_HEAD_ON_GAINS = (0.0, 0.25, 1.0, 2.0)
#: A loop is "tick chatter" when the commanded steer reverses in more than this share of
#: the ticks.
CHATTER_SHARE = 0.25
#: Figure 5-8: how much longer near the wall each step of the wall gain must keep the robot
#: to count as "the more the larger the gain" (a fraction of the previous step's time).
WALL_STEP_COUNTS = 0.1
#: Figure 3-14: steering-rate limits tried instead of the scenario's 2 rad/s [rad/s].
LOOP_STEER_RATES = (1.0, 3.0, 5.0)
#: Wander's own steer range (its default, ±π/4; the wander-gain scenario widens it to ±π/2).
WANDER_DEFAULT_STEER_RAD = math.pi / 4
#: Figures 5-9/5-10: the rise of the mean wall distance from gain 0.2 to 0.4 that counts as
#: "getting away from the walls" (a fraction of the gain-0.2 distance).
WANDER_RISE_COUNTS = 0.2
#: Section 5.4.2: obstacle placements round the scenario's (7, 10.7) for the sensitivity line.
BLIND_SPOT_PLACEMENTS = tuple((x, y) for y in (10.3, 10.7, 11.1) for x in (6.5, 7.0, 7.5))


def _direct_fields(source: str) -> dict[str, Any]:
    """Section 5.4.2's contrast: potential-field avoid (from the obstacle's directly
    calculated position, or from the sonars) and potential-field move to goal, summed."""
    return {"behaviors": [{"type": "potential_avoid_obstacle", "source": source},
                          {"type": "potential_move_to_goal"}],
            "coordinator": {"type": "vector_sum"}}


_DIRECT_FIELDS = _direct_fields("nearest")

#: Figure 2-29: the layers of subsumption_problem.toml with move to goal moved down, below
#: obstacle avoidance.
_GOAL_BELOW_LAYERS = [
    {"behavior": "head_on"},
    {"behavior": "wander"},
    {"behavior": "move_to_goal", "trigger": {"kind": "goal_present"}},
    {"behavior": "avoid_obstacle", "trigger": {"kind": "obstacle_within", "range_m": 3.0}},
    {"behavior": "wall_following", "trigger": {"kind": "wall_within", "range_m": 1.5}},
    {"behavior": "back_up", "wire": "inhibit", "hold_s": 0.5,
     "trigger": {"kind": "nearest_within", "distance_m": 0.45}},
]
#: Figure 2-30: the same behaviours organised by the thesis's timer emotions (hunger: move
#: to goal, avoid obstacle, head-on; wander: wall following, wander, avoid obstacle, head-on).
_EMOTIONS_INSTEAD: Mapping[str, Any] = {
    "coordinator": {"type": "adder", "head_on_gain_per_s": 1.0, "head_on_behavior": "head_on",
                    "limits": {"min_speed_mps": 0.0, "max_speed_mps": 0.5}},
    "motivation": {"type": "thesis_timers", "wander_s": 15.0},
}
EMOTION_WANDER_S = (5.0, 15.0, 30.0)

VEHICLE_KINDS = ("2a", "2b", "3a", "3b")
VEHICLE_NAMES = {"2a": "fear", "2b": "aggression", "3a": "love", "3b": "explorer"}
#: Section 2.1.2.1's sensitivity: the source's bearing at the start (vehicles.toml: 30 deg,
#: 5 m away) and the 3a sensors' half distance (default 0.7 m).
VEHICLE_BEARINGS_DEG = (10.0, 20.0, 40.0)
VEHICLE_HALF_DISTANCES_M = (0.5, 1.0)


def _vehicle_start(bearing_deg: float, source: tuple[float, float] = (10.0, 10.0),
                   distance_m: float = 5.0) -> dict[str, float]:
    """A start heading along +x with the source ``distance_m`` away, ``bearing_deg`` left."""
    a = math.radians(bearing_deg)
    return {"x_m": source[0] - distance_m * math.cos(a),
            "y_m": source[1] - distance_m * math.sin(a), "heading_deg": 0.0}


_VEHICLE_ON_4WS: Mapping[str, Any] = {"robot.drive": {"kind": "four_wheel_steer"},
                                      "steering": "body_twist"}


def _runs() -> list[Run]:
    runs: list[Run] = []
    # Figure 2-17 (0, 2, 3.5) and the gains round them for the sensitivity line.
    for g in AVOID_GAINS:
        runs.append(Run(f"avoid_gain_{g:g}", "avoid_gain.toml",
                        {"gains.avoid_obstacle": g}, f"avoid gain {g:g}"))
    runs.append(Run("goal_around_obstacle", "goal_around_obstacle.toml", {},
                    "avoid + move to goal"))
    for dy in GOAL_AROUND_OFFSETS:
        if dy != 0.1:
            runs.append(Run(f"goal_around_offset_{dy:g}", "goal_around_obstacle.toml",
                            {"world.obstacles[0].at_m": [10.0, 10.0 + dy]},
                            f"obstacle {dy:g} m off the line"))
    runs.append(Run("goal_around_head_on", "goal_around_obstacle.toml",
                    {"coordinator.head_on_gain_per_s": 1.0}, "avoid + move to goal + head-on"))
    # Figures 3-14 .. 3-16: the physical drive (the scenario file as it is), the idealised
    # drive the loop needs, and each added setting taken away.
    runs.append(Run("goal_loop_physical", "goal_loop.toml", {},
                    'narrow "ahead", physical drive'))
    runs.append(Run("goal_loop_physical_clear", "goal_loop.toml",
                    {"behaviors[1].variant": "clear_ahead"}, 'clear "ahead", physical drive'))
    runs.append(Run("goal_loop_narrow", "goal_loop.toml", dict(_IDEALISED_LOOP),
                    'narrow "ahead", idealised drive'))
    runs.append(Run("goal_loop_clear", "goal_loop.toml",
                    {**_IDEALISED_LOOP, "behaviors[1].variant": "clear_ahead"},
                    'clear "ahead", idealised drive'))
    runs.append(Run("goal_loop_instant_steering", "goal_loop.toml",
                    {"robot.drive": {"kind": "four_wheel_steer", "actuators": "ideal"},
                     "command_filter": {"time_constant_s": 0.0}},
                    'narrow "ahead", idealised drive, instant steering'))
    runs.append(Run("goal_loop_dt_5ms", "goal_loop.toml", {**_IDEALISED_LOOP, "dt_s": 0.005},
                    'narrow "ahead", idealised drive, 5 ms ticks'))
    for g in LOOP_AVOID_GAINS:
        runs.append(Run(f"goal_loop_avoid_{g:g}", "goal_loop.toml",
                        {**_IDEALISED_LOOP, "gains.avoid_obstacle": g},
                        f'narrow "ahead", idealised drive, avoid gain {g:g}'))
    for rate in LOOP_STEER_RATES:
        runs.append(Run(f"goal_loop_steer_rate_{rate:g}", "goal_loop.toml",
                        {**_IDEALISED_LOOP, "robot.drive": {
                            **_IDEALISED_LOOP["robot.drive"], "max_steer_rate_radps": rate}},
                        f'narrow "ahead", idealised drive, steering {rate:g} rad/s'))
    for h in LOOP_HEAD_ON_GAINS:
        runs.append(Run(f"goal_loop_head_on_{h:g}", "goal_loop.toml",
                        {**_IDEALISED_LOOP, "coordinator.head_on_gain_per_s": h},
                        f'narrow "ahead", idealised drive, head-on {h:g}/s'))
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
    for g in (0.2, 0.4, 0.8):
        for s in range(10):
            runs.append(Run(f"wander_default_steer_{g:g}_seed{s}", "wander_gain.toml",
                            {"gains.wander": g, "seed": s,
                             "behaviors[1].max_steer_rad": WANDER_DEFAULT_STEER_RAD},
                            f"wander gain {g:g}, wander's own +-pi/4 steer, seed {s}"))
    runs.append(Run("blind_spot_thesis_ring", "blind_spot.toml", {}, "thesis ring (-46..46 deg)"))
    runs.append(Run("blind_spot_wide_ring", "blind_spot.toml",
                    {"sensors.obstacle": "wide_front"}, "wide ring (-90..90 deg)"))
    runs.append(Run("blind_spot_direct", "blind_spot.toml", dict(_DIRECT_FIELDS),
                    "potential fields, obstacle position directly calculated"))
    runs.append(Run("blind_spot_sonar_fields", "blind_spot.toml", _direct_fields("sonar"),
                    "potential fields, obstacle from the thesis ring's sonars"))
    for ox, oy in BLIND_SPOT_PLACEMENTS:
        runs.append(Run(f"blind_spot_at_{ox:g}_{oy:g}", "blind_spot.toml",
                        {"world.obstacles[0].at_m": [ox, oy]},
                        f"thesis ring, obstacle at ({ox:g}, {oy:g})"))
        runs.append(Run(f"blind_spot_direct_at_{ox:g}_{oy:g}", "blind_spot.toml",
                        {**_DIRECT_FIELDS, "world.obstacles[0].at_m": [ox, oy]},
                        f"direct position, obstacle at ({ox:g}, {oy:g})"))
    for s in range(6):
        runs.append(Run(f"emotions_seed{s}", "emotions.toml", {"seed": s}, f"seed {s}"))
    # Figure 2-29 and its fix (figure 2-30).
    runs.append(Run("subsumption_goal_on_top", "subsumption_problem.toml", {},
                    "move to goal above wall following"))
    runs.append(Run("subsumption_goal_below", "subsumption_problem.toml",
                    {"coordinator.layers": _GOAL_BELOW_LAYERS},
                    "move to goal below obstacle avoidance"))
    for w in EMOTION_WANDER_S:
        runs.append(Run(f"subsumption_emotions_{w:g}s", "subsumption_problem.toml",
                        {**_EMOTIONS_INSTEAD, "motivation.wander_s": w},
                        f"emotions instead of layers (wander {w:g} s)"))
    # Section 2.1.2.1: Braitenberg's vehicles on the differential drive, and 3a on the 4WS robot.
    for kind in VEHICLE_KINDS:
        runs.append(Run(f"vehicle_{kind}", "vehicles.toml", {"behaviors[0].kind": kind},
                        f"vehicle {kind} ({VEHICLE_NAMES[kind]})"))
    for deg in VEHICLE_BEARINGS_DEG:
        for kind in VEHICLE_KINDS:
            runs.append(Run(f"vehicle_{kind}_bearing_{deg:g}", "vehicles.toml",
                            {"behaviors[0].kind": kind, "robot.start": _vehicle_start(deg)},
                            f"vehicle {kind}, source {deg:g} deg off at the start"))
    for hd in VEHICLE_HALF_DISTANCES_M:
        runs.append(Run(f"vehicle_3a_half_{hd:g}", "vehicles.toml",
                        {"behaviors[0].kind": "3a", "behaviors[0].half_distance_m": hd},
                        f"vehicle 3a, half distance {hd:g} m"))
    runs.append(Run("vehicle_3a_4ws", "vehicles.toml",
                    {"behaviors[0].kind": "3a", **_VEHICLE_ON_4WS},
                    "vehicle 3a (love) on the 4WS robot"))
    return runs


#: The files and folders a report writes into its ``--out`` folder.
OUTPUTS = ("report.md", "report.html", "results.json", "figures", "runs")

#: Keys of the experiments, in report order.
EXPERIMENTS = (
    "fuzzy_systems", "fuzzy_sets", "vehicles", "avoid_gain", "head_on_coordination",
    "subsumption", "goal_around_obstacle", "goal_loop", "wall_following", "wall_gain",
    "wander_gain", "blind_spot", "emotions", "kinematics", "physical_drive", "navigation",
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


def _kind(ok: bool, *, added: bool = False, partly: bool = False) -> str:
    """The verdict of a claim: ``ok`` with or without ``added`` settings, else partly or not."""
    if ok:
        return "reproduced with added settings" if added else "reproduced"
    return "partly reproduced" if partly else "not reproduced"


def _joined(items: Sequence[str], empty: str = "none") -> str:
    items = list(items)
    if not items:
        return empty
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def _two_sensor_steer(width_rad: float) -> float:
    """The two-sensor example's steer for left = 8 m, right = 20 m with "straight" of
    half-width ``width_rad``."""
    from braitenberg.fuzzy import FuzzySystem
    from braitenberg.fuzzy import thesis as ft

    d = ft.two_sensor_example().to_dict()
    for t in d["outputs"][0]["terms"]:
        if t["name"] == "straight":
            t["left"], t["right"] = -width_rad, width_rad
    return float(FuzzySystem.from_dict(d).evaluate(left=8.0, right=20.0)["steer"])


#: Half-widths of "straight" tried for the 0.87 rad example's sensitivity line [rad].
STRAIGHT_WIDTHS = (0.05, 0.1, 0.15, 0.2, 0.3)


def _exp_fuzzy(ctx: _Ctx) -> rp.Experiment:
    from braitenberg.fuzzy import thesis as ft

    two = ft.two_sensor_example()
    steer = two.evaluate(left=8.0, right=20.0)["steer"]
    strengths = [float(s) for s in two.firing_strengths()]
    mirrored = two.evaluate(left=20.0, right=8.0)["steer"]
    width = next(t for t in two.to_dict()["outputs"][0]["terms"]
                 if t["name"] == "straight")["right"]
    by_width = {w: _two_sensor_steer(w) for w in STRAIGHT_WIDTHS}
    grid = np.round(np.arange(0.005, 0.5001, 0.005), 3)
    matching = [float(w) for w in grid if round(abs(_two_sensor_steer(float(w))), 2) == 0.87]
    ctx.measured["fuzzy_systems"] = {"two_sensor_steer_rad": steer,
                                     "two_sensor_mirrored_steer_rad": mirrored,
                                     "two_sensor_strengths": strengths,
                                     "straight_half_width_rad": width,
                                     "steer_by_straight_half_width": by_width,
                                     "half_widths_giving_0.87": [min(matching), max(matching)]
                                     if matching else None}
    sweep = ", ".join(f"±{w:g} rad gives {abs(s):.3f}" for w, s in by_width.items())
    calibrated = bool(matching) and matching[0] <= width <= matching[-1]
    band = (f"±{min(matching):.3f}..±{max(matching):.3f} rad" if matching else "no width")
    rows = [
        rp.Row("steer for an obstacle 8 m on the left, right sensor 20 m (figure 3-7)",
               "0.87 rad (to the right)",
               f"{_f(steer, 4)} rad (negative = right); \"straight\" is ±{width:g} rad, "
               f"chosen {'to give this number' if calibrated else 'without this number'}",
               "shown"),
        rp.Row("firing strengths of the three rules", "not given",
               ", ".join(_f(s, 2) for s in strengths), "shown"),
        rp.Row("the mirrored case (left 20 m, right 8 m)", "symmetric", f"{_f(mirrored, 4)} rad",
               _kind(abs(mirrored + steer) < 1e-9)),
    ]
    figs = [
        ctx.figures("fig3-6_two_sensor_sets", "plot:memberships", two,
                    title="Two-sensor example: sets of left, right and steer",
                    caption="Figure 3-6: the basic obstacle-avoid sets (close/far; "
                            "left/straight/right)"),
        ctx.figures("fig3-7_inference", "plot:rule_firing", two, {"left": 8.0, "right": 20.0},
                    caption="Figure 3-7: the inference for left = 8 m, right = 20 m"),
        ctx.figures("two_sensor_surface", "plot:control_surface", two,
                    caption="Control surface of the two-sensor example"),
        ctx.figures("fig3-9_3-10_obstacle_avoidance", "plot:memberships",
                    ft.obstacle_avoidance(), ncols=3,
                    title="Obstacle avoidance (table 3-1): sonar and steer sets",
                    caption="Figures 3-9 and 3-10: sonar input sets and steer output sets "
                            "(table 3-1)"),
        ctx.figures("fig3-12_move_to_goal", "plot:memberships", ft.move_to_goal(),
                    title="Move to goal (table 3-2): distance, bearing, speed and steer sets",
                    caption="Figure 3-12: move-to-goal input and output sets (table 3-2)"),
        ctx.figures("fig3-15_clear_ahead", "plot:membership", ft.move_to_goal_clear_ahead(),
                    "del_theta", title='Move to goal, clear "ahead": goal bearing sets',
                    caption='Figure 3-15: the clear "ahead" of move to goal'),
        ctx.figures("fig3-17_wall_following", "plot:memberships",
                    _wall_following_as_simulated(),
                    title="Wall following (table 3-3) as simulated: sensor and steer sets",
                    caption="Figure 3-17: wall-following input and output sets (table 3-3), "
                            "the steer on the ±3π/4 universe the simulation defuzzifies over "
                            "(the hard turns whole, `hard_turns = \"whole\"`, the default; "
                            "the crate's table 3-3 system as written stops at ±π/2 and cuts "
                            "them)"),
    ]
    return rp.Experiment(
        "fuzzy_systems", "The fuzzy systems", "section 3.2, figures 3-6 .. 3-17",
        "With the sensor ranges 0..20 m and an obstacle 8 m away on the left, the fuzzy "
        "inference engine calculates 0.87 rad.",
        f"The two-sensor example gives {_f(steer, 4)} rad for left = 8 m, right = 20 m "
        f"(angles are counter-clockwise positive here, so the thesis's right is negative). "
        + (f"This is a calibration, not a check: figure 3-6, which gave the width of "
           f"\"straight\", is lost, and ±{width:g} rad was chosen because it gives 0.87 "
           f"({sweep})." if calibrated else
           f"The width of \"straight\" (±{width:g} rad) does not round to 0.87 ({sweep})."),
        "shown", rows, figs,
        sensitivity=[f"Half-width of \"straight\" (figure 3-6 is lost): {sweep}; {band} "
                     "rounds to the thesis's 0.87."],
        notes=["The membership functions are drawn by the engine itself (each curve is the "
               "firing strength of a one-term rule), so the pictures show exactly what the "
               "simulations use."])


#: Half-width of the wall-following steer universe the simulation uses [rad]
#: (braitenberg_control::behaviors::WHOLE_HARD_TURNS_RAD: `hard_turns = "whole"`, the default
#: for wall following, so the hard turns count whole in the centroid).
WHOLE_HARD_TURNS_RAD = 3.0 * math.pi / 4.0


def _wall_following_as_simulated() -> Any:
    """Table 3-3's system with its steer universe widened to ±3π/4, as the simulation's wall
    following defuzzifies it (the crate's system as written has ±π/2, which cuts the hard
    turns)."""
    from braitenberg.fuzzy import FuzzySystem
    from braitenberg.fuzzy import thesis as ft

    d = ft.wall_following().to_dict()
    for o in d["outputs"]:
        o["universe"] = {"min": -WHOLE_HARD_TURNS_RAD, "max": WHOLE_HARD_TURNS_RAD}
    return FuzzySystem.from_dict(d)


def _exp_fuzzy_sets(ctx: _Ctx) -> rp.Experiment:
    from braitenberg import plot
    from braitenberg.fuzzy import thesis as ft

    system = ft.age_groups()
    mu = plot.membership_degrees(system, "age", [60.0, 61.0])
    m60, m61 = float(mu["middle_aged"][0]), float(mu["middle_aged"][1])
    o60 = float(mu["old"][0])
    crisp_60 = 30.0 < 60.0 < 60.0
    ctx.measured["fuzzy_sets"] = {"middle_aged_60": m60, "middle_aged_61": m61, "old_60": o60,
                                  "crisp_A_contains_60": crisp_60}
    rows = [
        rp.Row("60 in the classical set A = {x | 30 < x < 60}", "60 is middle aged",
               "60 is " + ("in A" if crisp_60 else "not in A: the thesis's own strict "
                           "inequality excludes it (30 < x <= 60 would include it)"),
               _kind(crisp_60)),
        rp.Row("60 in the fuzzy set middle aged", "0.5", _f(m60, 3), "shown"),
        rp.Row("61 in the fuzzy set middle aged", "0.32", _f(m61, 3), "shown"),
        rp.Row("60 in the fuzzy set old", "0,3", _f(o60, 3), "shown"),
    ]
    figs = [ctx.figures("fig3-2_3-3_age_sets", _age_figure, system,
                        caption="Figures 3-2 and 3-3: the classical set A = {x | 30 < x < 60} "
                                "and the fuzzy sets young, middle aged and old")]
    return rp.Experiment(
        "fuzzy_sets", "Crisp and fuzzy sets", "section 3.1.1, figures 3-2, 3-3",
        "The classical set defines 60 as middle aged and 61 as not; the fuzzy set defines 60 "
        "as 0.5 and 61 as 0.32 middle aged, and 60 as 0,3 old.",
        f"With the sets of braitenberg.fuzzy.thesis.age_groups(), 60 is {_f(m60, 2)} and 61 "
        f"is {_f(m61, 2)} middle aged, 60 is {_f(o60, 2)} old. The figures are lost and the "
        "sets were chosen to give exactly these numbers (sigmoid flanks of slope ln 2.125 per "
        "year), so they calibrate the shapes and check nothing; the classical set as the "
        f"thesis writes it {'contains' if crisp_60 else 'does not contain'} 60.",
        "shown", rows, figs,
        sensitivity=["The slope ln 2.125 = 0.754 per year is the only one that gives 0.5 at "
                     "60 and 0.32 at 61 for a sigmoid flank; any other shape through those two "
                     "points gives the same two numbers and different curves."])


def _age_figure(system: Any, *, save: Any = None) -> Any:
    from braitenberg import plot

    fig = plot._new_figure((7.6, 3.6))
    ax = fig.add_subplot()
    plot.membership(system, "age", ax=ax, title="Age groups: classical set A and fuzzy sets")
    xs = np.linspace(0.0, 90.0, 901)
    ax.plot(xs, ((xs > 30.0) & (xs < 60.0)).astype(float), "k--", lw=1.2,
            label="classical A = {x | 30 < x < 60}")
    for x in (60.0, 61.0):
        ax.axvline(x, color="0.6", lw=0.8, zorder=0)
    ax.set_xlabel("age [years]")
    ax.set_ylabel("membership μ")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    return plot._finish(fig, save)

def _source_of(rec: Any) -> tuple[float, float]:
    x, y = rec.scenario.to_dict()["world"]["goals"][0]["at_m"]
    return float(x), float(y)


def _vehicle_path(rec: Any) -> dict[str, Any]:
    """Distances to the source (the goal) and speeds of a vehicle run."""
    sx, sy = _source_of(rec)
    d = np.hypot(np.asarray(rec["x_m"]) - sx, np.asarray(rec["y_m"]) - sy)
    v = np.hypot(np.asarray(rec["vx_mps"]), np.asarray(rec["vy_mps"]))
    t = np.asarray(rec.t)
    late = t > 1.0
    return {"start_m": float(d[0]), "min_m": float(d.min()), "final_m": float(d[-1]),
            "final_speed_mps": float(v[-1]),
            "min_speed_after_1s_mps": float(v[late].min()) if late.any() else float(v[-1]),
            "reached_s": rec.summary.get("first_goal_s"), "end": rec.summary["end"],
            "duration_s": float(rec.summary["duration_s"])}


def _vehicle_claims(kind: str, p: Mapping[str, Any]) -> tuple[str, str]:
    """The verdict of a vehicle run against the thesis's characteristic path, and the text."""
    if kind == "2a":
        ok = p["reached_s"] is None and p["final_m"] > p["start_m"] + 1.0
        return _kind(ok), (f"turns away: {p['start_m']:.2f} m at the start, never nearer than "
                           f"{p['min_m']:.2f} m, {p['final_m']:.2f} m after "
                           f"{p['duration_s']:.0f} s")
    if kind == "2b":
        ok = p["reached_s"] is not None and p["final_speed_mps"] > 0.2
        return _kind(ok), (
            f"hits the source at {_f(p['reached_s'], 2)} s at {p['final_speed_mps']:.2f} m/s"
            if p["reached_s"] is not None else
            f"does not reach the source (nearest {p['min_m']:.2f} m)")
    if kind == "3a":
        ok = p["final_m"] < 1.0 and p["final_speed_mps"] < 0.05 and p["reached_s"] is None
        rests = p["final_speed_mps"] < 0.05
        return _kind(ok), ((f"comes to rest {p['final_m']:.2f} m from the source at "
                            f"{p['final_speed_mps']:.3f} m/s" if rests else
                            f"does not stop: {p['final_m']:.2f} m from the source at "
                            f"{p['final_speed_mps']:.3f} m/s after {p['duration_s']:.0f} s")
                           + (
                               f" (it touches the source at {_f(p['reached_s'], 2)} s)"
                               if p["reached_s"] is not None else ""))
    approaches = p["min_m"] < p["start_m"] - 1.0
    travels = p["min_speed_after_1s_mps"] > 0.05
    stays = p["final_m"] < p["start_m"] + 2.0
    text = (f"comes within {p['min_m']:.2f} m (from {p['start_m']:.2f} m), "
            f"{'stays near' if stays else 'turns away and leaves'} ({p['final_m']:.2f} m "
            f"after {p['duration_s']:.0f} s), never slower than "
            f"{p['min_speed_after_1s_mps']:.2f} m/s after 1 s")
    if not stays:
        text += ("; with one source in an open plane nothing brings a crossed-inhibited "
                 "vehicle back once it has turned away (Braitenberg's explorer roams among "
                 "several sources)")
    return _kind(approaches and travels and stays, partly=approaches and travels), text


_VEHICLE_THESIS = {
    "2a": "(fear, uncrossed excitation) the motor nearest the light runs faster: the vehicle "
          "turns away from the source",
    "2b": "(aggression, crossed excitation) the vehicle turns toward the source and hits it",
    "3a": "(love, uncrossed inhibition) goes to the light source and stops at a close distance",
    "3b": "(explorer, crossed inhibition) stays around the light source but keeps travelling",
}


def _exp_vehicles(ctx: _Ctx) -> rp.Experiment:
    recs = [ctx.recs[f"vehicle_{k}"] for k in VEHICLE_KINDS]
    paths = {k: _vehicle_path(r) for k, r in zip(VEHICLE_KINDS, recs)}
    four = _vehicle_path(ctx.recs["vehicle_3a_4ws"])
    claims = {k: _vehicle_claims(k, p) for k, p in paths.items()}
    v4, text4 = _vehicle_claims("3a", four)
    ok4 = v4 == "reproduced"
    ctx.measured["vehicles"] = {**paths, "3a_4ws": four}
    rows = [rp.Row(f"vehicle {k}", _VEHICLE_THESIS[k], claims[k][1], claims[k][0])
            for k in VEHICLE_KINDS]
    rows.append(rp.Row("vehicle 3a on the 4WS robot (steer 0, the same wheel-speed twist)",
                       "-", text4, v4))
    good = [f"{k} ({VEHICLE_NAMES[k]})" for k in VEHICLE_KINDS
            if claims[k][0] == "reproduced"]
    bad = [f"{k} ({VEHICLE_NAMES[k]}: {claims[k][0]})" for k in VEHICLE_KINDS
           if claims[k][0] != "reproduced"]
    sx, sy = _source_of(recs[0])
    xs = np.concatenate([np.asarray(r["x_m"]) for r in recs])
    ys = np.concatenate([np.asarray(r["y_m"]) for r in recs])
    near = np.hypot(xs - sx, ys - sy) < 8.0
    figs = [ctx.figures("fig2-5_vehicles", "plot:overlay", recs,
                        labels=[f"{k} {VEHICLE_NAMES[k]}" for k in VEHICLE_KINDS],
                        limits=(float(xs[near].min()) - 0.5, float(xs[near].max()) + 0.5,
                                float(ys[near].min()) - 0.5, float(ys[near].max()) + 0.5),
                        title="Braitenberg vehicles 2a, 2b, 3a, 3b from one start",
                        caption="Figure 2-5: the four vehicles' paths from the same start "
                                "toward a source (the goal marker), differential drive, "
                                "within 8 m of the source")]
    by_bearing = []
    for k in VEHICLE_KINDS:
        seen = [(deg, _vehicle_claims(
                    k, _vehicle_path(ctx.recs[f"vehicle_{k}_bearing_{deg:g}"]))[0])
                for deg in VEHICLE_BEARINGS_DEG]
        seen.append((30.0, claims[k][0]))
        by_bearing.append(f"{k}: " + ", ".join(f"{deg:g} deg {v}" for deg, v in sorted(seen)))
    halves = [(hd, _vehicle_path(ctx.recs[f"vehicle_3a_half_{hd:g}"]))
              for hd in VEHICLE_HALF_DISTANCES_M]
    half_text = "; ".join(
        f"{hd:g} m: {_vehicle_claims('3a', p)[1]}" for hd, p in halves)
    ctx.measured["vehicles"]["sensitivity"] = {
        "by_bearing": by_bearing, "3a_half_distance": {f"{hd:g}": p for hd, p in halves}}
    return rp.Experiment(
        "vehicles", "Braitenberg vehicles", "section 2.1.2.1, figures 2-4, 2-5",
        "Vehicle 2: the motor closest to the light goes faster (fear turns away, aggression "
        "hits the source); vehicle 3: strong light inhibits the motors (love goes to the "
        "source and stops close to it, the explorer stays round it but keeps travelling).",
        f"From one start, {_joined(good)} show the characteristic path"
        + (f"; {_joined(bad)} not fully" if bad else "")
        + f". On the 4WS robot, 3a {text4}.",
        _kind(not bad and ok4, partly=bool(good)), rows, figs,
        [ctx.replay(f"vehicle_{k}") for k in VEHICLE_KINDS], "scenarios/vehicles.toml",
        sensitivity=[
            "The source's bearing at the start (ours: 30 deg, 5 m away), each vehicle's "
            "verdict: " + "; ".join(by_bearing) + ".",
            "The sensors' half distance of the love vehicle (ours: 0.7 m): " + half_text + "."],
        notes=["The thesis gives no sensor model: two stimulus sensors on the front corners, "
               "each reading the source's intensity (falling with the square of distance, "
               "weighted by the angle off the sensor's axis), wired to the two motors "
               "(`type = \"braitenberg_vehicle\"`, crates/control/src/behaviors/vehicle.rs; "
               "the parameters are in the scenario file)."])


def _path_gap(a: Any, b: Any, points: int = 600) -> float:
    """How far apart two paths get: the largest distance from a point of either path to the
    nearest point of the other (the Hausdorff distance of the sampled paths) [m]."""
    def pts(r: Any) -> np.ndarray:
        p = np.column_stack([np.asarray(r["x_m"]), np.asarray(r["y_m"])])
        return p[np.linspace(0, len(p) - 1, min(points, len(p))).astype(int)]
    pa, pb = pts(a), pts(b)
    d = np.hypot(pa[:, None, 0] - pb[None, :, 0], pa[:, None, 1] - pb[None, :, 1])
    return float(max(d.min(axis=1).max(), d.min(axis=0).max()))


def _bbox(recs: Sequence[Any], pad: float = 0.8) -> tuple[float, float, float, float]:
    """Axes limits (x0, x1, y0, y1) round every path, its obstacles and goals, padded."""
    xs: list[float] = []
    ys: list[float] = []
    for r in recs:
        xs += [float(np.min(r["x_m"])), float(np.max(r["x_m"]))]
        ys += [float(np.min(r["y_m"])), float(np.max(r["y_m"]))]
        w = r.scenario.to_dict()["world"]
        for p in [o["at_m"] for o in w.get("obstacles", []) if "at_m" in o] + [
                g["at_m"] for g in w.get("goals", [])]:
            xs.append(float(p[0]))
            ys.append(float(p[1]))
    return min(xs) - pad, max(xs) + pad, min(ys) - pad, max(ys) + pad


def _window(recs: Sequence[Any], x0: float, x1: float, *, include: float,
            pad: float = 0.3) -> tuple[float, float, float, float]:
    """Axes limits (x0, x1, y0, y1) that hold every path's points with x in [x0, x1] and the
    height ``include`` (an obstacle), padded by ``pad`` m."""
    ys = [include]
    for r in recs:
        x, y = np.asarray(r["x_m"]), np.asarray(r["y_m"])
        inside = (x >= x0) & (x <= x1)
        if inside.any():
            ys += [float(y[inside].min()), float(y[inside].max())]
    return x0, x1, min(ys) - pad, max(ys) + pad


def _exp_avoid_gain(ctx: _Ctx) -> rp.Experiment:
    ids = {g: f"avoid_gain_{g:g}" for g in AVOID_GAINS}
    recs = {g: ctx.recs[i] for g, i in ids.items()}
    s = {g: r.summary for g, r in recs.items()}
    clear = {g: float(x["min_obstacle_clearance_m"]) for g, x in s.items()}
    widening = clear[3.5] - clear[2.0]
    gap = _path_gap(recs[2.0], recs[3.5])
    ctx.measured["avoid_gain"] = {"min_obstacle_clearance_m": clear,
                                  "ends": {g: x["end"] for g, x in s.items()},
                                  "collisions": {g: x["collisions"] for g, x in s.items()},
                                  "widening_2_to_3.5_m": widening,
                                  "largest_path_gap_2_to_3.5_m": gap}
    hit0 = s[0.0]["end"] == "collision"
    safe = [g for g in AVOID_GAINS if g > 0 and s[g]["collisions"] == 0]
    reached = [g for g in AVOID_GAINS if s[g]["end"] == "goals_reached"]
    grows = widening >= AVOID_WIDENING_COUNTS_M and all(
        s[g]["collisions"] == 0 for g in (2.0, 3.5))
    order = [g for g in AVOID_GAINS if g > 0]
    monotone = all(clear[b] > clear[a] for a, b in zip(order, order[1:]))
    rows = [
        rp.Row("gain 0", "the behaviour is shut down: the robot drives into the obstacle",
               f"end {s[0.0]['end']}, {s[0.0]['collisions']} collision(s) at "
               f"{_f(s[0.0].get('first_collision_s'), 2)} s, min clearance {_f(clear[0.0])} m",
               _kind(hit0)),
        rp.Row("gain 2 and 3.5", "the larger the gain, the stronger the reaction (a wider "
               "path round the obstacle)",
               f"min clearance {_f(clear[2.0])} m (gain 2), {_f(clear[3.5])} m (gain 3.5): "
               f"{100 * widening:.1f} cm wider (counts from "
               f"{100 * AVOID_WIDENING_COUNTS_M:.0f} cm), the paths at most "
               f"{100 * gap:.1f} cm apart; collisions {s[2.0]['collisions']}, "
               f"{s[3.5]['collisions']}; goals reached at {_f(s[2.0].get('first_goal_s'), 2)} s, "
               f"{_f(s[3.5].get('first_goal_s'), 2)} s",
               _kind(grows, partly=widening > 0)),
    ]
    ox, oy = recs[0.0].scenario.to_dict()["world"]["obstacles"][0]["at_m"]
    figs = [
        ctx.figures("fig2-17_avoid_gain_overlay", "plot:overlay", [recs[g] for g in (0, 2, 3.5)],
                    labels=["gain 0", "gain 2", "gain 3.5"],
                    title="Avoid-obstacle gain 0, 2 and 3.5: whole arena",
                    caption="Figure 2-17: avoid-obstacle gain 0, 2 and 3.5 in the whole arena "
                            f"(the gain-2 and gain-3.5 paths are at most {100 * gap:.0f} cm "
                            "apart and cannot be told apart at this scale)"),
        ctx.figures("fig2-17_avoid_gain_zoom", "plot:overlay", [recs[g] for g in AVOID_GAINS],
                    labels=[f"gain {g:g}" for g in AVOID_GAINS], robot=False,
                    limits=_window([recs[g] for g in AVOID_GAINS], ox - 3.0, ox + 3.0,
                                   include=oy),
                    title="Avoid-obstacle gain 0 .. 5: round the obstacle",
                    caption="Figure 2-17 zoomed round the obstacle, with gains 1 and 5 beside "
                            "the thesis's 0, 2 and 3.5"),
        ctx.figures("avoid_gain_0_world", "plot:world", recs[0.0],
                    title="Avoid gain 0: the robot where it hits the obstacle",
                    caption="Gain 0: the robot with its sonar cones where it hits the obstacle"),
    ]
    return rp.Experiment(
        "avoid_gain", "Avoid-obstacle gain", "section 2.1.3, figure 2-17",
        "The behaviour may be shut down with a zero gain, or its response increased by "
        "increasing the gain (gain changed from 0 to 2 and 3.5, head-on working too).",
        f"Gain 0 {'hits' if hit0 else 'does not hit'} the obstacle. From gain 2 to 3.5 the "
        f"closest approach grows from {_f(clear[2.0])} m to {_f(clear[3.5])} m, "
        f"{100 * widening:.1f} cm ({100 * widening / max(clear[2.0], 1e-9):.0f} %): "
        + ("a stronger reaction, but a small one: " if grows else
           "less than the 5 cm that would count as a stronger reaction: ")
        + f"the two paths are at most {100 * gap:.1f} cm apart, visible only in the zoomed "
        "figure.",
        _kind(hit0 and grows, partly=hit0 or grows), rows, figs,
        [ctx.replay(ids[g]) for g in (0.0, 2.0, 3.5)], "scenarios/avoid_gain.toml",
        sensitivity=[
            "Gain (the thesis's 0, 2, 3.5, and 1 and 5 beside them): min clearance "
            + ", ".join(f"{clear[g]:.3f} m at {g:g}" for g in order)
            + (" (growing with every step)" if monotone else " (not growing with every step)")
            + f"; no collision at gains {_joined([f'{g:g}' for g in safe])}, the goal "
            f"reached at {_joined([f'{g:g}' for g in reached])}.",
        ])


def _exp_head_on(ctx: _Ctx) -> rp.Experiment:
    a, b = ctx.recs["goal_around_obstacle"], ctx.recs["goal_around_head_on"]
    out = {}
    for key, rec in (("without", a), ("with", b)):
        s = rec.summary
        hd = np.asarray(rec["heading_rad"])
        st = np.column_stack([rec[f"steer_angle_{i}_rad"] for i in range(1, 5)])
        out[key] = {"end": s["end"], "first_goal_s": s.get("first_goal_s"),
                    "collisions": s["collisions"],
                    "min_obstacle_clearance_m": float(s["min_obstacle_clearance_m"]),
                    "distance_m": float(s["distance_m"]),
                    "heading_range_rad": [float(hd.min()), float(hd.max())],
                    "largest_wheel_angle_difference_rad":
                        float(np.max(st.max(axis=1) - st.min(axis=1)))}
    ctx.measured["head_on_coordination"] = out
    rows = []
    for key, label in (("without", "avoid + move to goal (upper)"),
                       ("with", "avoid + move to goal + head-on 1/s (lower)")):
        m = out[key]
        rows.append(rp.Row(label, "a picture, no numbers",
                           f"end {m['end']} at {_f(m['first_goal_s'], 2)} s, "
                           f"{m['collisions']} collision(s), closest approach "
                           f"{_f(m['min_obstacle_clearance_m'])} m, path "
                           f"{_f(m['distance_m'], 2)} m, heading "
                           f"{_f(m['heading_range_rad'][0], 2)}..{_f(m['heading_range_rad'][1], 2)}"
                           f" rad, wheel angles up to "
                           f"{_f(m['largest_wheel_angle_difference_rad'], 3)} rad apart",
                           "shown"))
    w, h = out["without"], out["with"]
    figs = [ctx.figures("fig2-20_head_on", "plot:overlay", [a, b], limits=_bbox([a, b]),
                        labels=["avoid + move to goal", "avoid + move to goal + head-on"],
                        title="Avoid + move to goal, without and with head-on",
                        caption="Figure 2-20: avoid obstacle + move to goal (upper) and with "
                                "head-on (lower), one run each")]
    return rp.Experiment(
        "head_on_coordination", "Coordination with and without head-on",
        "section 2.2.1, figure 2-20",
        "Simulation runs for avoid obstacle + move to goal (upper) and avoid obstacle + move "
        "to goal and head-on (lower) behaviours (a picture, no claim).",
        f"Without head-on the 4WS robot crabs round the obstacle with its heading fixed "
        f"({_f(w['heading_range_rad'][0], 2)}..{_f(w['heading_range_rad'][1], 2)} rad) and all "
        f"four wheels at one angle; with head-on its body turns "
        f"({_f(h['heading_range_rad'][0], 2)}..{_f(h['heading_range_rad'][1], 2)} rad), the "
        f"wheels differ by up to {_f(h['largest_wheel_angle_difference_rad'], 3)} rad, and it "
        f"passes {_f(h['min_obstacle_clearance_m'])} m from the obstacle against "
        f"{_f(w['min_obstacle_clearance_m'])} m.",
        "shown", rows, figs,
        [ctx.replay("goal_around_obstacle"), ctx.replay("goal_around_head_on")],
        "scenarios/goal_around_obstacle.toml",
        notes=["The head-on run is the scenario with `coordinator.head_on_gain_per_s = 1.0` "
               "(the adder's head-on, section 2.1.2.5)."])


def _wall_share(rec: Any, within_m: float) -> float:
    wall = np.asarray(rec["wall_clearance_m"], dtype=float)
    return float(np.mean(wall < within_m)) if wall.size else 0.0


def _hit_kind(rec: Any) -> str | None:
    for e in rec.events:
        if e.get("kind") == "collision":
            return str(e.get("object", {}).get("kind", "object"))
    return None


def _exp_subsumption(ctx: _Ctx) -> rp.Experiment:
    top, below = ctx.recs["subsumption_goal_on_top"], ctx.recs["subsumption_goal_below"]
    emos = {w: ctx.recs[f"subsumption_emotions_{w:g}s"] for w in EMOTION_WANDER_S}
    st, sb = top.summary, below.summary
    se = emos[15.0].summary
    near_wall = _wall_share(below, 1.5)
    ctx.measured["subsumption"] = {
        "goal_on_top": {"end": st["end"], "hit": _hit_kind(top), "duration_s": st["duration_s"]},
        "goal_below": {"end": sb["end"], "goals_reached": sb["goals_reached"],
                       "share_within_1.5_m_of_a_wall": near_wall, "distance_m": sb["distance_m"]},
        "emotions": {f"{w:g}": {"end": r.summary["end"], "first_goal_s":
                                r.summary.get("first_goal_s"),
                                "collisions": r.summary["collisions"]}
                     for w, r in emos.items()}}
    top_ok = st["end"] == "collision" and _hit_kind(top) == "obstacle"
    below_ok = sb["goals_reached"] == 0 and sb["collisions"] == 0 and near_wall > 0.9
    emo_ok = se["end"] == "goals_reached" and se["collisions"] == 0
    rows = [
        rp.Row("move to goal above wall following", "it subsumes every behaviour below it, "
               "obstacle avoidance included",
               f"end {st['end']} at {_f(st['duration_s'], 2)} s"
               + (f" (hit the {_hit_kind(top)})" if _hit_kind(top) else ""), _kind(top_ok)),
        rp.Row("move to goal below obstacle avoidance", "it cannot leave the wall it follows "
               "and does not reach the goal",
               f"end {sb['end']} at {_f(sb['duration_s'], 2)} s, {sb['goals_reached']} goal(s), "
               f"within 1.5 m of a wall {100 * near_wall:.1f} % of the run, "
               f"{_f(sb['distance_m'], 1)} m travelled", _kind(below_ok)),
        rp.Row("emotions instead of layers (figure 2-30: hunger, wander)",
               "solves the problem: no hierarchy between the behaviours",
               f"end {se['end']} at {_f(se.get('first_goal_s'), 2)} s, {se['collisions']} "
               f"collision(s), closest approach {_f(se['min_obstacle_clearance_m'])} m",
               _kind(emo_ok)),
    ]
    figs = [ctx.figures("fig2-29_subsumption", "plot:overlay", [top, below, emos[15.0]],
                        labels=["goal above wall following", "goal below obstacle avoidance",
                                "emotions (figure 2-30)"],
                        title="Adding move to goal to a subsumption hierarchy",
                        caption="Figure 2-29: the subsumption problem, and the emotion-based "
                                "organisation of figure 2-30 in the same world")]
    emo_line = ", ".join(
        f"{w:g} s: {r.summary['end']}" + (f" at {_f(r.summary.get('first_goal_s'), 1)} s"
                                          if r.summary.get("first_goal_s") else "")
        for w, r in emos.items())
    return rp.Experiment(
        "subsumption", "The layering problem of subsumption", "section 2.3.3, figures 2-29, 2-30",
        "Go to goal added above wall following subsumes obstacle avoidance; placed below "
        "obstacle avoidance it cannot leave the wall it follows. Emotions organising the "
        "behaviours solve it.",
        f"Above wall following, move to goal "
        + ("drives the robot into the obstacle" if top_ok else f"ends {st['end']}")
        + "; below obstacle avoidance, "
        + (f"the robot follows the walls for the whole {_f(sb['duration_s'], 0)} s "
           f"({100 * near_wall:.0f} % within 1.5 m of a wall) and never reaches the goal"
           if below_ok else f"it ends {sb['end']} with {sb['goals_reached']} goal(s)")
        + "; with the thesis's timer emotions the same behaviours "
        + (f"reach the goal at {_f(se.get('first_goal_s'), 1)} s without a collision."
           if emo_ok else f"end {se['end']}."),
        _kind(top_ok and below_ok and emo_ok, partly=top_ok or below_ok), rows, figs,
        [ctx.replay("subsumption_goal_on_top"), ctx.replay("subsumption_goal_below"),
         ctx.replay("subsumption_emotions_15s")], "scenarios/subsumption_problem.toml",
        sensitivity=[
            "The world is ours (the thesis draws the layers, not a run): the obstacle stands "
            "on the path move to goal takes from the start, so the first variant's collision "
            "follows from the geometry; the second variant's wall following holds the robot "
            "wherever the walls are.",
            f"The emotions' wander phase (thesis 15 s): {emo_line}."],
        notes=["Layers bottom to top: head-on, wander, obstacle avoidance (a sonar within "
               "3 m), wall following (a wall sensor within 1.5 m), move to goal (a goal "
               "exists), back-up (an obstacle within 0.45 m, inhibiting). Back-up fires "
               "before the contact but cannot stop the robot in time at 0.5 m/s on the "
               "physical drive's 1 m/s² ramp."])

def _closest_sonars(rec: Any, n: int = 3) -> list[str]:
    """The ``n`` obstacle sonars that read the shortest range during the run, in ring order."""
    names = list(rec.obstacle_sonar_names)
    mins = {k: float(np.min(rec[f"sonar.{k}_m"])) for k in names}
    chosen = sorted(names, key=lambda k: mins[k])[:n]
    return [k for k in names if k in chosen]


def _exp_goal_around(ctx: _Ctx) -> rp.Experiment:
    rec = ctx.recs["goal_around_obstacle"]
    s = rec.summary
    ok = s["end"] == "goals_reached" and s["collisions"] == 0
    offsets = {dy: (rec if dy == 0.1 else ctx.recs[f"goal_around_offset_{dy:g}"]).summary
               for dy in GOAL_AROUND_OFFSETS}
    works = [dy for dy, x in offsets.items() if x["end"] == "goals_reached" and
             x["collisions"] == 0]
    fails = [dy for dy in GOAL_AROUND_OFFSETS if dy not in works]
    sensors = _closest_sonars(rec)
    idx = [list(rec.obstacle_sonar_names).index(k) + 1 for k in sensors]
    ctx.measured["goal_around_obstacle"] = {
        **{k: s.get(k) for k in ("end", "first_goal_s", "collisions", "min_obstacle_clearance_m",
                                 "distance_m")},
        "offsets_reaching_goal_m": works, "offsets_failing_m": fails,
        "figure_3_11_sensors": sensors}
    rows = [rp.Row("avoid obstacle + move to goal", "works perfectly: the robot goes round "
                   "the obstacle to the goal",
                   ("goal reached at " + _f(s.get("first_goal_s"), 2) + " s" if ok
                    else "goal not reached")
                   + f", {s['collisions']} collisions, min clearance "
                   f"{_f(s['min_obstacle_clearance_m'])} m, path {_f(s['distance_m'], 2)} m",
                   _kind(ok))]
    figs = [
        ctx.figures("fig3-13_goal_around_obstacle", "plot:world", rec,
                    title="Fuzzy avoid obstacle + fuzzy move to goal",
                    caption="Figure 3-13: fuzzy avoid obstacle and fuzzy move to goal"),
        ctx.figures("fig3-11_sensors", "plot:sensor_outputs", rec, sensors, "avoid_obstacle",
                    title="The closest-reading sonars and the avoid-obstacle output",
                    caption=f"Figure 3-11: sensors {', '.join(map(str, idx))} "
                            f"({', '.join(sensors)}: the three that read the obstacle "
                            "closest in this run; the thesis's figure shows 4, 5, 6, the side "
                            "its robot passed on) and the avoid-obstacle engine output"),
    ]
    return rp.Experiment(
        "goal_around_obstacle", "Avoid obstacle and move to goal", "section 3.2, figure 3-13",
        "Tested with the move-to-goal behaviour, the obstacle-avoidance behaviour works "
        "perfectly.",
        (f"The goal behind the obstacle is reached at {_f(s.get('first_goal_s'), 2)} s without "
         f"a collision (closest approach {_f(s['min_obstacle_clearance_m'])} m)." if ok else
         f"The run ends {s['end']} with {s['collisions']} collision(s).")
        + f" With the obstacle {_joined([f'{d:g}' for d in works])} m off the start-goal line "
        "the goal is reached" + (f"; at {_joined([f'{d:g}' for d in fails])} m it is not."
                                 if fails else "."),
        _kind(ok), rows, figs, [ctx.replay("goal_around_obstacle")],
        "scenarios/goal_around_obstacle.toml",
        sensitivity=[
            "Obstacle offset from the straight start-goal line (ours: 0.1 m; the figure is "
            "lost): " + ", ".join(f"{dy:g} m: {x['end']}" + (
                f" ({x['collisions']} collision)" if x["collisions"] else "")
                for dy, x in offsets.items()) + "."])


def _orbit(rec: Any) -> tuple[float, float, float, float]:
    """Laps round the obstacle, its nearest and farthest distance in the second half [m] and
    the avoid behaviour's on/off switches per second (the definitions of the sim crate's
    ``analysis`` module)."""
    centre = rec.scenario.to_dict()["world"]["obstacles"][0]["at_m"]
    o = _native.orbit(rec["x_m"], rec["y_m"], centre)
    switches = _native.switches_per_s(rec["raw.avoid_obstacle.steer_rad"],
                                      float(rec.summary["duration_s"]))
    return o.laps, o.nearest_m, o.farthest_m, switches


def _loop_stats(rec: Any) -> dict[str, Any]:
    """Figure 3-14's quantities of one run: laps, distance band, switching, chatter."""
    s = rec.summary
    laps, near, far, switches = _orbit(rec)
    rate = float(s["steer_reversals_per_s"])
    backwards = float(np.mean(np.asarray(rec["wheel_speed_1_radps"]) < 0.0))
    return {"end": s["end"], "duration_s": float(s["duration_s"]),
            "goals_reached": int(s["goals_reached"]), "collisions": int(s["collisions"]),
            "first_goal_s": s.get("first_goal_s"), "laps": laps, "band_m": [near, far],
            "avoid_switches_per_s": switches, "steer_reversals_per_s": rate,
            "steer_reversals_per_tick": rate * float(rec.dt_s),
            "wheels_backwards_share": backwards, "energy_j": float(s["energy_j"]),
            "peak_wheel_torque_nm": float(s["peak_wheel_torque_nm"])}


def _loops(m: Mapping[str, Any]) -> bool:
    """The sim crate's ``analysis::is_loop`` on :func:`_loop_stats`'s numbers."""
    return (m["goals_reached"] == 0 and m["end"] == "time_limit" and m["collisions"] == 0
            and abs(m["laps"]) > _native.LOOP_MIN_LAPS
            and m["band_m"][1] < _native.LOOP_MAX_FARTHEST_M)


def _chatters(m: Mapping[str, Any]) -> bool:
    return m["steer_reversals_per_tick"] > CHATTER_SHARE


def _loop_text(m: Mapping[str, Any]) -> str:
    end = (f"goal reached at {_f(m['first_goal_s'], 2)} s" if m["goals_reached"] else
           f"end {m['end']} at {_f(m['duration_s'], 2)} s, {m['collisions']} collision(s), "
           "no goal")
    return (f"{end}; {abs(m['laps']):.2f} of a lap round the obstacle, "
            f"{m['band_m'][0]:.2f}..{m['band_m'][1]:.2f} m from it in the second half, avoid "
            f"switching {m['avoid_switches_per_s']:.1f} times a second; the commanded steer "
            f"reverses {m['steer_reversals_per_s']:.1f} times a second "
            f"({100 * m['steer_reversals_per_tick']:.1f} % of the ticks), wheels backwards "
            f"{100 * m['wheels_backwards_share']:.1f} % of the ticks, energy "
            f"{_f(m['energy_j'], 1)} J, peak wheel torque {_f(m['peak_wheel_torque_nm'], 2)} N m")


def _short_end(m: Mapping[str, Any]) -> str:
    if _loops(m):
        return f"loops ({abs(m['laps']):.2f} lap)"
    if m["goals_reached"]:
        return f"reaches the goal at {_f(m['first_goal_s'], 1)} s"
    if m["collisions"]:
        return f"collides at {_f(m['duration_s'], 1)} s"
    return f"{m['end']}, {abs(m['laps']):.2f} lap, {m['band_m'][0]:.1f}..{m['band_m'][1]:.1f} m"


def _exp_goal_loop(ctx: _Ctx) -> rp.Experiment:
    m = {k: _loop_stats(ctx.recs[f"goal_loop_{k}"]) for k in (
        "physical", "physical_clear", "narrow", "clear", "instant_steering", "dt_5ms")}
    avoid = {g: _loop_stats(ctx.recs[f"goal_loop_avoid_{g:g}"]) for g in LOOP_AVOID_GAINS}
    head = {h: _loop_stats(ctx.recs[f"goal_loop_head_on_{h:g}"]) for h in LOOP_HEAD_ON_GAINS}
    rates = {r: _loop_stats(ctx.recs[f"goal_loop_steer_rate_{r:g}"]) for r in LOOP_STEER_RATES}
    ctx.measured["goal_loop"] = {**m, "avoid_gain": {f"{g:g}": v for g, v in avoid.items()},
                                 "head_on_gain": {f"{h:g}": v for h, v in head.items()}}
    phys, pclear, ideal, iclear = m["physical"], m["physical_clear"], m["narrow"], m["clear"]
    tick_rate = 1.0 / float(ctx.recs["goal_loop_narrow"].dt_s)
    ideal_loops, ideal_chatter = _loops(ideal), _chatters(ideal)
    phys_loops = _loops(phys)
    clear_ok = pclear["goals_reached"] == 1 and pclear["collisions"] == 0
    rows = [
        rp.Row('narrow "ahead", physical drive (the scenario file as it is)',
               "the robot gets into a loop (detect obstacle, move away, move to the goal, "
               "detect obstacle) and does not reach the goal", _loop_text(phys),
               _kind(phys_loops)),
        rp.Row('clear "ahead", physical drive (figure 3-15)', "the robot reaches the goal",
               _loop_text(pclear), _kind(clear_ok)),
        rp.Row('narrow "ahead", idealised drive (no command filter, ramp or motor model; '
               "2 rad/s steering motors)", "the loop", _loop_text(ideal),
               ("partly reproduced" if ideal_chatter else "reproduced with added settings")
               if ideal_loops else "not reproduced"),
        rp.Row('clear "ahead", idealised drive', "the robot reaches the goal",
               _loop_text(iclear), _kind(iclear["goals_reached"] == 1)),
        rp.Row('narrow "ahead", idealised drive at 5 ms ticks', "-", _loop_text(m["dt_5ms"]),
               "shown"),
    ]
    added = [
        rp.Added("the idealised drive and controller (`robot.drive.actuators = \"ideal\"`, "
                 "`command_filter.time_constant_s = 0`)",
                 "table 5-1 gives no actuator limits; the loop needs the steer to reverse "
                 "from one tick to the next",
                 f"on the physical drive the narrow robot {_short_end(phys)}"),
        rp.Added("steering motors limited to 2 rad/s (table 5-1 gives none)",
                 "with instant steering the avoid steer and the goal steer cancel at once",
                 f"instant steering: {_short_end(m['instant_steering'])}"),
        rp.Added("avoid gain 7 (the thesis does not give it for this run)",
                 "avoid must override move to goal near the obstacle",
                 "; ".join(f"gain {g:g}: {_short_end(v)}" for g, v in avoid.items())),
        rp.Added("head-on 0.5 /s", "head-on turns the body, and so the sonar cones, toward "
                 "the travel",
                 "; ".join(f"{h:g}/s: {_short_end(v)}" for h, v in head.items())),
    ]
    if phys_loops:
        verdict, why = "reproduced", "the loop appears on the physical drive."
    elif ideal_loops and not ideal_chatter:
        verdict, why = "reproduced with added settings", "the loop needs the added settings."
    else:
        verdict = "not reproduced"
        why = ("on the physical drive the narrow robot "
               f"{_short_end(phys)}; the loop exists only on the idealised drive, and there "
               "only as tick chatter: the commanded steer reverses "
               f"{ideal['steer_reversals_per_s']:.0f} times a second at {tick_rate:.0f} ticks "
               f"a second ({100 * ideal['steer_reversals_per_tick']:.0f} % of the ticks; "
               f"{100 * m['dt_5ms']['steer_reversals_per_tick']:.0f} % at 5 ms ticks, locked "
               "to the tick), the wheels spin backwards in "
               f"{100 * ideal['wheels_backwards_share']:.0f} % of the ticks, and the run "
               f"spends {_f(ideal['energy_j'], 0)} J where the clear \"ahead\" needs "
               f"{_f(iclear['energy_j'], 0)} J."
               if ideal_loops else "no loop appears on either drive.")
    figs = [
        ctx.figures("fig3-14_3-16_goal_loop", "plot:overlay",
                    [ctx.recs["goal_loop_physical"], ctx.recs["goal_loop_physical_clear"],
                     ctx.recs["goal_loop_narrow"]],
                    labels=['narrow "ahead", physical', 'clear "ahead", physical',
                            'narrow "ahead", idealised'],
                    limits=_bbox([ctx.recs[k] for k in (
                        "goal_loop_physical", "goal_loop_physical_clear", "goal_loop_narrow")]),
                    title='Head-on with the narrow and the clear "ahead"',
                    caption='Figures 3-14 and 3-16: narrow against clear "ahead" with head-on, '
                            "on the physical drive, and the idealised drive's loop"),
        ctx.figures("fig3-14_narrow_steer", "plot:timeseries", ctx.recs["goal_loop_narrow"],
                    ["cmd.steer_rad", "wheel_speed_1_radps"], xlim=(60.0, 61.0),
                    ylabels=["steer [rad]", "wheel 1 spin [rad/s]"],
                    title='The idealised loop: one second of commanded steer and wheel speed',
                    caption="One second of the idealised loop: the steer command and wheel 1's "
                            "spin flip every tick"),
    ]
    return rp.Experiment(
        "goal_loop", 'Head-on and the clear "ahead"', "section 3.3, figures 3-14 .. 3-16",
        "With the head-on behaviour the robot may get into a loop and not move away from the "
        'obstacle; a clear "ahead" in the move-to-goal engine solves it.',
        f"Physical drive: narrow \"ahead\" {_short_end(phys)}, clear \"ahead\" "
        f"{_short_end(pclear)}. Verdict {verdict}: {why}",
        verdict, rows, figs,
        [ctx.replay("goal_loop_physical"), ctx.replay("goal_loop_physical_clear"),
         ctx.replay("goal_loop_narrow")], "scenarios/goal_loop.toml", added=added,
        sensitivity=[
            "Steering-rate limit (scenario 2 rad/s): the idealised narrow robot "
            + "; ".join(f"{r:g} rad/s: {_short_end(v)}" for r, v in rates.items())
            + f"; instant: {_short_end(m['instant_steering'])}. The limit must exist; its "
            "value hardly matters.",
            "Avoid gain (scenario 7) and head-on gain (scenario 0.5/s), each changed alone "
            "(the added settings give every run): the idealised robot also loops at avoid "
            f"gain {_joined([f'{g:g}' for g, v in avoid.items() if _loops(v)])} and at "
            f"head-on {_joined([f'{h:g}/s' for h, v in head.items() if _loops(v)])}.",
            f"Tick length: at 5 ms the steer reverses in "
            f"{100 * m['dt_5ms']['steer_reversals_per_tick']:.0f} % of the ticks "
            f"({m['dt_5ms']['steer_reversals_per_s']:.0f} a second): the chatter follows the "
            "tick, not the robot."])


#: The runs of the physical-drive table on the idealised drive (the contrast).
_IDEALISED_RUNS = ("goal_loop_narrow",)
#: One run of each scenario for the physical-drive table, and the idealised loop beside them.
_PHYSICAL_ROWS = ("avoid_gain_2", "goal_around_obstacle", "goal_around_head_on",
                  "goal_loop_physical", "goal_loop_physical_clear", "goal_loop_narrow",
                  "wall_following_seed0", "wall_gain_1.25", "wander_gain_0.2_seed0",
                  "blind_spot_thesis_ring", "emotions_seed0", "subsumption_emotions_15s",
                  "vehicle_3a_4ws")

def _exp_wall_following(ctx: _Ctx) -> rp.Experiment:
    ids = [f"wall_following_seed{s}" for s in range(6)]
    recs = [ctx.recs[i] for i in ids]
    band = [_fraction_in_band(r, 0.2, 1.5) for r in recs]
    dist = [float(r.summary["distance_m"]) for r in recs]
    good = sum(b >= 0.8 for b in band)
    ctx.measured["wall_following"] = {"fraction_0.2_1.5_m": band, "distance_m": dist,
                                      "seeds_at_least_80_percent": good}
    ok = good >= 5
    below = [f"seed {s} ({100 * b:.0f} %)" for s, b in enumerate(band) if b < 0.8]
    by_share = {q: sum(b >= q for b in band) for q in (0.7, 0.8, 0.9)}
    alt = [_fraction_in_band(r, 0.3, 1.0) for r in recs]
    rows = [
        rp.Row("share of the run 0.2..1.5 m from a wall (6 seeds)", "the robot follows the "
               "walls (figure 3-19)", ", ".join(f"{100 * b:.1f} %" for b in band) +
               f" ({good} of 6 seeds at least 80 %)", _kind(ok, partly=good >= 3)),
        rp.Row("distance travelled", "not given", ", ".join(_f(d, 1) for d in dist) + " m",
               "shown"),
    ]
    figs = [
        ctx.figures("fig3-19_wall_following", "plot:world", recs[0],
                    title="Wall following + wander + head-on at 0.5 m/s (seed 0)",
                    caption="Figure 3-19: wall following, wander and head-on at constant speed "
                            "(seed 0)"),
        ctx.figures("fig3-18_wall_sensors", "plot:sensor_outputs", recs[0],
                    ["wall_sonar.front_m", "wall_sonar.left_m"], "wall_following",
                    title="Wall sensors and the wall-following output (seed 0)",
                    caption="Figure 3-18: front sensor, left sensor and the wall engine output"),
    ]
    return rp.Experiment(
        "wall_following", "Wall following", "section 3.4, figures 3-18, 3-19",
        "Fuzzy wall following with wander and head-on at constant speed follows the walls of "
        "the arena.",
        f"In {good} of 6 seeds the robot stays 0.2..1.5 m from a wall for at least 80 % of the "
        "run" + (f"; below that: {_joined(below)}." if below else "."),
        _kind(ok, partly=good >= 3), rows, figs, [ctx.replay(i) for i in ids[:1]],
        "scenarios/wall_following.toml",
        sensitivity=[
            "The criterion is ours (the thesis shows one picture): seeds in the 0.2..1.5 m "
            "band for at least 70 %, 80 %, 90 % of the run: "
            + ", ".join(f"{by_share[q]}" for q in (0.7, 0.8, 0.9)) + " of 6 (the verdict "
            "needs 5); a narrower band, 0.3..1.0 m: "
            + ", ".join(f"{100 * b:.0f} %" for b in alt) + "."])


def _exp_wall_gain(ctx: _Ctx) -> rp.Experiment:
    gains = [0.0, 0.625, 1.25, 1.875, 2.5]
    ids = [f"wall_gain_{g:g}" for g in gains]
    recs = [ctx.recs[i] for i in ids]
    times = [_time_near_wall(r, 1.0) for r in recs]
    steps = [b - a for a, b in zip(times, times[1:])]
    ctx.measured["wall_gain"] = {"gains": gains, "time_within_1_m_s": times,
                                 "steps_s": steps,
                                 "first_goal_s": [r.summary.get("first_goal_s") for r in recs]}
    rel = [d / a if a > 0 else math.inf for a, d in zip(times, steps)]
    ok = all(r >= WALL_STEP_COUNTS for r in rel)
    by_within = {w: [_time_near_wall(r, w) for r in recs] for w in (0.75, 1.5)}
    mono = {w: all(b > a for a, b in zip(v, v[1:])) for w, v in by_within.items()}
    rows = [rp.Row("time within 1 m of the wall, gains 0, 0.625, 1.25, 1.875, 2.5",
                   "the robot follows the wall the longer, the larger the gain",
                   ", ".join(_f(t, 2) for t in times) + " s (each step of the gain "
                   + ", ".join(f"{100 * r:+.0f} %" for r in rel)
                   + f"; each must add {100 * WALL_STEP_COUNTS:.0f} %)",
                   _kind(ok, partly=all(d > 0 for d in steps)))]
    figs = [ctx.figures("fig5-8_wall_gain", "plot:overlay", recs,
                        labels=[f"wall gain {g:g}" for g in gains],
                        title="Wall-following gain 0 .. 2.5 against move to goal",
                        caption="Figure 5-8: wall-following gain 0 to 2.5 in 5 runs")]
    return rp.Experiment(
        "wall_gain", "Wall-following gain", "section 5.4.1.1, figure 5-8",
        "Wall following and move to goal conflict; with the wall gain raised from 0 to 2.5 in "
        "5 runs the robot, starting close to the wall, follows it the more the larger the gain.",
        "Time within 1 m of the wall: " + ", ".join(_f(t, 2) for t in times) + " s: "
        + (f"every step of the gain lengthens it by at least {100 * WALL_STEP_COUNTS:.0f} % "
           if ok else f"not every step of the gain lengthens it by "
           f"{100 * WALL_STEP_COUNTS:.0f} % ")
        + "(" + ", ".join(f"{100 * r:+.0f} %" for r in rel) + ").",
        _kind(ok, partly=all(d > 0 for d in steps)), rows, figs,
        [ctx.replay(i) for i in ids], "scenarios/wall_gain.toml",
        sensitivity=[
            "The distance that counts as following is ours: within 0.75 m: "
            + ", ".join(_f(t, 2) for t in by_within[0.75]) + " s ("
            + ("growing" if mono[0.75] else "not growing") + " with the gain); within 1.5 m: "
            + ", ".join(_f(t, 2) for t in by_within[1.5]) + " s ("
            + ("growing" if mono[1.5] else "not growing") + ")."])


def _wander_means(ctx: _Ctx, prefix: str, gain: float) -> list[float]:
    return [float(ctx.recs[f"{prefix}_{gain:g}_seed{s}"].summary["mean_wall_clearance_m"])
            for s in range(10)]


def _exp_wander_gain(ctx: _Ctx) -> rp.Experiment:
    lo = [ctx.recs[f"wander_gain_0.2_seed{s}"] for s in range(10)]
    hi = [ctx.recs[f"wander_gain_0.4_seed{s}"] for s in range(10)]
    m_lo, m_hi = _wander_means(ctx, "wander_gain", 0.2), _wander_means(ctx, "wander_gain", 0.4)
    wins = sum(b > a for a, b in zip(m_lo, m_hi))
    mean_lo, mean_hi = float(np.mean(m_lo)), float(np.mean(m_hi))
    own = {g: _wander_means(ctx, "wander_default_steer", g) for g in (0.2, 0.4, 0.8)}
    own_mean = {g: float(np.mean(v)) for g, v in own.items()}
    ctx.measured["wander_gain"] = {"mean_wall_clearance_m_0.2": m_lo,
                                   "mean_wall_clearance_m_0.4": m_hi,
                                   "mean_0.2": mean_lo, "mean_0.4": mean_hi, "wins": wins,
                                   "own_steer_mean": {f"{g:g}": v for g, v in own_mean.items()}}
    rise = (mean_hi - mean_lo) / mean_lo
    own_rise = (own_mean[0.4] - own_mean[0.2]) / own_mean[0.2]
    ok = rise >= WANDER_RISE_COUNTS and wins >= 7
    own_ok = own_rise >= WANDER_RISE_COUNTS
    rows = [
        rp.Row("mean distance from the walls, wander gain 0.2 vs 0.4 (10 seeds), wander "
               "steering over ±π/2", "with the larger gain the robot gets away from the "
               "walls and travels the empty areas",
               f"{_f(mean_lo)} m vs {_f(mean_hi)} m (+{100 * rise:.0f} %, counts from "
               f"+{100 * WANDER_RISE_COUNTS:.0f} %); 0.4 further out in {wins} of 10 seeds",
               _kind(ok, added=True, partly=mean_hi > mean_lo)),
        rp.Row("the same with wander's own ±π/4 steer", "-",
               f"{_f(own_mean[0.2])} m vs {_f(own_mean[0.4])} m ({100 * own_rise:+.1f} %); "
               f"gain 0.8: {_f(own_mean[0.8])} m", _kind(own_ok)),
    ]
    added = [rp.Added(
        "wander steers over ±π/2 (`behaviors[1].max_steer_rad`; wander's own range is ±π/4, "
        "the thesis gives none)",
        "with ±π/4 the wall following holds the robot at the same distance at both gains; "
        "widening the range is the same as doubling the gain (the wander steer is the "
        "gain times a uniform draw over the range)",
        f"gain 0.2 vs 0.4: {_f(own_mean[0.2])} m vs {_f(own_mean[0.4])} m; the effect "
        f"appears at gain 0.8 ({_f(own_mean[0.8])} m)")]
    figs = [
        ctx.figures("fig5-9_wander_0.2", "plot:world", lo[0],
                    title="Wall following + wander gain 0.2 (seed 0)",
                    caption="Figure 5-9: wander gain 0.2 (seed 0)"),
        ctx.figures("fig5-10_wander_0.4", "plot:world", hi[0],
                    title="Wall following + wander gain 0.4 (seed 0)",
                    caption="Figure 5-10: wander gain 0.4 (seed 0)"),
    ]
    verdict = "reproduced with added settings" if ok and not own_ok else _kind(
        ok, partly=mean_hi > mean_lo)
    return rp.Experiment(
        "wander_gain", "Wander gain", "section 5.4.1.2, figures 5-9, 5-10",
        "As the gain of the random wander steer is increased, the robot gets away from the "
        "walls and travels in the empty areas.",
        f"With wander steering over ±π/2 the mean wall distance rises from {_f(mean_lo)} m "
        f"(gain 0.2) to {_f(mean_hi)} m (0.4), {100 * rise:+.0f} %, larger in {wins} of 10 "
        f"seeds. With wander's own ±π/4 the two gains give {_f(own_mean[0.2])} m and "
        f"{_f(own_mean[0.4])} m ({100 * own_rise:+.1f} %)"
        + (": no effect; the widened range is what the result needs." if not own_ok else "."),
        verdict, rows, figs,
        [ctx.replay("wander_gain_0.2_seed0"), ctx.replay("wander_gain_0.4_seed0")],
        "scenarios/wander_gain.toml", added=added if verdict.endswith("settings") else [],
        sensitivity=[
            "Wander's steer range with its own ±π/4: mean wall distance "
            + ", ".join(f"{_f(v)} m at gain {g:g}" for g, v in own_mean.items())
            + "; against gain 0.2 that is "
            + ", ".join(f"{100 * (own_mean[g] - own_mean[0.2]) / own_mean[0.2]:+.0f} % at {g:g}"
                        for g in (0.4, 0.8))
            + f" (the verdict needs +{100 * WANDER_RISE_COUNTS:.0f} % from 0.2 to 0.4)."])

def _exp_blind_spot(ctx: _Ctx) -> rp.Experiment:
    n, w = ctx.recs["blind_spot_thesis_ring"], ctx.recs["blind_spot_wide_ring"]
    d, fs = ctx.recs["blind_spot_direct"], ctx.recs["blind_spot_sonar_fields"]
    sn, sw, sd, sf = n.summary, w.summary, d.summary, fs.summary
    bearing = _contact_bearing_deg(n)
    placements = {}
    for ox, oy in BLIND_SPOT_PLACEMENTS:
        a = ctx.recs[f"blind_spot_at_{ox:g}_{oy:g}"]
        b = ctx.recs[f"blind_spot_direct_at_{ox:g}_{oy:g}"]
        placements[(ox, oy)] = {"thesis_ring_end": a.summary["end"],
                                "contact_bearing_deg": _contact_bearing_deg(a),
                                "direct_end": b.summary["end"],
                                "direct_collisions": b.summary["collisions"]}
    side_hits = sum(p["thesis_ring_end"] == "collision" and p["contact_bearing_deg"] is not None
                    and abs(p["contact_bearing_deg"]) > 46.0 for p in placements.values())
    direct_safe = sum(p["direct_collisions"] == 0 for p in placements.values())
    ctx.measured["blind_spot"] = {
        "thesis_ring_end": sn["end"], "thesis_ring_contact_bearing_deg": bearing,
        "wide_ring_end": sw["end"],
        "wide_ring_min_obstacle_clearance_m": sw["min_obstacle_clearance_m"],
        "direct_end": sd["end"], "direct_min_obstacle_clearance_m":
            sd["min_obstacle_clearance_m"], "sonar_fields_end": sf["end"],
        "placements": {f"{x:g},{y:g}": p for (x, y), p in placements.items()},
        "placements_side_hit": side_hits, "placements_direct_without_collision": direct_safe}
    side = sn["end"] == "collision" and bearing is not None and abs(bearing) > 46.0
    wide_ok = sw["end"] == "goals_reached" and sw["collisions"] == 0
    direct_ok = sd["end"] == "goals_reached" and sd["collisions"] == 0
    fields_hit = sf["end"] == "collision"
    rows = [
        rp.Row("thesis ring (six 16-degree sonars, -46..+46 deg), fuzzy avoid", "the robot "
               "does not see an obstacle outside -46..+46 deg and may hit it with its side or "
               "back", f"end {sn['end']} at {_f(sn['duration_s'], 2)} s, contact "
               f"{_f(bearing, 1)} deg off the body axis", _kind(side)),
        rp.Row("obstacle position directly calculated (potential-field avoid from the exact "
               "nearest obstacle + potential-field move to goal)", "avoid obstacle works well",
               f"end {sd['end']} at {_f(sd['duration_s'], 2)} s, {sd['collisions']} "
               f"collision(s), closest approach {_f(sd['min_obstacle_clearance_m'])} m",
               _kind(direct_ok)),
        rp.Row("the same potential fields fed by the thesis ring's sonars", "-",
               f"end {sf['end']} at {_f(sf['duration_s'], 2)} s", "shown"),
        rp.Row("wide ring (six 30-degree sonars, -90..+90 deg), fuzzy avoid",
               "(the thesis proposes no fix)",
               f"end {sw['end']}, {sw['collisions']} collisions, min clearance "
               f"{_f(sw['min_obstacle_clearance_m'])} m", "shown"),
    ]
    figs = [ctx.figures("sec5-4-2_blind_spot", "plot:overlay", [n, d, fs, w],
                        limits=_bbox([n, d, fs, w]),
                        labels=["thesis ring, fuzzy avoid", "direct position, fields",
                                "thesis ring, fields", "wide ring, fuzzy avoid"],
                        title="The blind spot of the thesis ring, and the directly "
                              "calculated obstacle",
                        caption="Section 5.4.2: the thesis ring hits the obstacle from the "
                                "side; avoidance from the directly calculated position does "
                                "not"),
            ctx.figures("sec5-4-2_thesis_ring_world", "plot:world", n,
                        title="Thesis ring: the side hit",
                        caption="The thesis ring at the moment of the side hit")]
    ok = side and direct_ok
    return rp.Experiment(
        "blind_spot", "The sonar blind spot", "section 5.4.2",
        "The avoid-obstacle behaviour works well when the relative place of the obstacle is "
        "directly calculated; the sensory fuzzy avoid obstacle has a problem: the sensors look "
        "at -46..+46 degrees, the robot does not see an obstacle outside this range and may "
        "crash its back or sides into it.",
        ("With the thesis ring the robot hits the obstacle "
         f"{_f(bearing, 1)} degrees off its axis" if side else
         f"With the thesis ring the run ends {sn['end']}")
        + "; avoiding from the directly calculated position "
        + (f"reaches the goal ({_f(sd['min_obstacle_clearance_m'])} m from the obstacle)"
           if direct_ok else f"ends {sd['end']}")
        + (", while the same fields fed by the sonars collide" if fields_hit else "")
        + f". Over {len(placements)} placements of the obstacle the thesis ring hits from "
        f"the side in {side_hits}, the direct avoidance collides in "
        f"{len(placements) - direct_safe}.",
        _kind(ok, partly=side or direct_ok), rows, figs,
        [ctx.replay("blind_spot_thesis_ring"), ctx.replay("blind_spot_direct"),
         ctx.replay("blind_spot_wide_ring")], "scenarios/blind_spot.toml",
        sensitivity=[
            "The obstacle's place is ours (the thesis gives none): at "
            + "; ".join(f"({x:g}, {y:g}) thesis ring {p['thesis_ring_end']}"
                        + (f" at {_f(p['contact_bearing_deg'], 0)} deg"
                           if p["contact_bearing_deg"] is not None else "")
                        + f", direct {p['direct_end']}" for (x, y), p in placements.items())
            + "."],
        notes=["\"Directly calculated\" uses the simulator's exact nearest obstacle point "
               "(`Perception::nearest_obstacle_body_m`, what a scanning rangefinder or a map "
               "would give); the fuzzy avoid of table 3-1 reads sonar ranges by construction, "
               "so the contrast runs the potential-field behaviours of section 2.2.1.2 with "
               "both sources (`source = \"nearest\"` and `\"sonar\"`)."])


def _exp_emotions(ctx: _Ctx) -> rp.Experiment:
    recs = [ctx.recs[f"emotions_seed{s}"] for s in range(6)]
    hunger = [int(r.summary.get("emotion_activations", {}).get("hunger", 0)) for r in recs]
    goals = [int(r.summary["goals_reached"]) for r in recs]
    hits = [int(r.summary["collisions"]) for r in recs]
    d = recs[0].scenario.to_dict()
    wander_s = float(d["motivation"]["wander_s"])
    duration = float(d["duration_s"])
    # mean time hunger is on per activation: the trip to the goal
    trips = [f"{np.count_nonzero(np.asarray(r['emotion.hunger']) > 0.5) * r.dt_s / max(h, 1):.1f}"
             for r, h in zip(recs, hunger)]
    ctx.measured["emotions"] = {"hunger_activations": hunger, "goals_reached": goals,
                                "collisions": hits}
    every = all(g + 1 >= h and g <= h for g, h in zip(goals, hunger))
    close = all(h in (6, 7) for h in hunger)
    hits_as_thesis = all(h == 1 for h in hits)
    no_hits = all(h == 0 for h in hits)
    rows = [
        rp.Row("hunger activations in 150 s (6 seeds)", "7", ", ".join(map(str, hunger)),
               _kind(all(h == 7 for h in hunger), partly=close)),
        rp.Row("goal reached per activation", "every time (7 of 7)",
               ", ".join(f"{g} of {h}" for g, h in zip(goals, hunger)),
               _kind(all(g == h for g, h in zip(goals, hunger)), partly=every)),
        rp.Row("collisions with the obstacle", "1", ", ".join(map(str, hits)),
               _kind(hits_as_thesis)),
    ]
    figs = [
        ctx.figures("fig5-13_emotion_run", "plot:world", recs[0],
                    title="Emotion-based run, 150 s (seed 0)",
                    caption="Figure 5-13: the emotion-based run, 150 s (seed 0)"),
        ctx.figures("fig5-11_emotions", "plot:emotions", recs[0], gains=True,
                    caption="Figure 5-11: hunger and wander, and the gains they set"),
    ]
    hit_text = ("hit the obstacle once in every seed, as the thesis's robot did"
                if hits_as_thesis else
                "never hit the obstacle (the thesis's robot hit it once)" if no_hits else
                f"hit the obstacle {', '.join(map(str, hits))} times (the thesis: once)")
    return rp.Experiment(
        "emotions", "Emotion-based architecture", "section 5.4.3, figures 5-11 .. 5-13",
        "Run for 150 s with the timer emotions Hunger and Wander, Hunger activated 7 times, "
        "the robot reached the goal every time and hit the obstacle once.",
        f"Hunger activated {', '.join(map(str, hunger))} times in six seeds, the goal reached "
        f"{', '.join(map(str, goals))} times; the robot {hit_text}.",
        _kind(all(h == 7 for h in hunger) and every and hits_as_thesis,
              partly=close and every), rows, figs,
        [ctx.replay("emotions_seed0")], "scenarios/emotions.toml",
        sensitivity=[f"The count of activations follows from the timing: {wander_s:g} s of "
                     f"wander per cycle plus the trip to the goal; {duration:g} s hold 7 "
                     f"activations only if each trip takes under "
                     f"{duration / 7 - wander_s:.1f} s (here {_joined(trips)} s on average in "
                     "the six seeds, the last trip cut by the end of the run). The goal and "
                     "obstacle positions are ours (the figure is lost)."])


def _exp_kinematics(ctx: _Ctx) -> rp.Experiment:
    run_id = KINEMATICS_RUN
    rec = ctx.recs[run_id]
    steer = np.column_stack([rec[f"steer_angle_{i}_rad"] for i in range(1, 5)])
    speed = np.column_stack([rec[f"wheel_speed_{i}_radps"] for i in range(1, 5)])
    torque = np.column_stack([rec[f"wheel_torque_{i}_nm"] for i in range(1, 5)])
    yaw = np.asarray(rec["yaw_rate_radps"])
    m = {"max_abs_steer_rad": float(np.max(np.abs(steer))),
         "largest_wheel_angle_difference_rad": float(np.max(steer.max(1) - steer.min(1))),
         "max_abs_wheel_speed_radps": float(np.max(np.abs(speed))),
         "largest_wheel_speed_difference_radps": float(np.max(speed.max(1) - speed.min(1))),
         "max_abs_yaw_rate_radps": float(np.max(np.abs(yaw))),
         "max_abs_wheel_torque_nm": float(np.max(np.abs(torque))),
         "max_abs_wheel_torque_after_1s_nm":
             float(np.max(np.abs(torque[np.asarray(rec.t) > 1.0]))),
         "energy_j": float(rec.summary["energy_j"])}
    ctx.measured["kinematics"] = {"run": run_id, **m}
    rows = [
        rp.Row("largest wheel angle", "plotted, no number", f"{_f(m['max_abs_steer_rad'])} rad",
               "shown"),
        rp.Row("largest difference between the four wheel angles", "plotted, no number",
               f"{_f(m['largest_wheel_angle_difference_rad'])} rad", "shown"),
        rp.Row("largest wheel speed, and difference between wheels", "plotted, no number",
               f"{_f(m['max_abs_wheel_speed_radps'])} rad/s, "
               f"{_f(m['largest_wheel_speed_difference_radps'])} rad/s apart", "shown"),
        rp.Row("largest yaw rate", "plotted, no number",
               f"{_f(m['max_abs_yaw_rate_radps'])} rad/s", "shown"),
        rp.Row("largest wheel torque", "plotted, no number",
               f"{_f(m['max_abs_wheel_torque_nm'], 2)} N m "
               f"({_f(m['max_abs_wheel_torque_after_1s_nm'], 2)} N m after the first second)",
               "shown"),
        rp.Row("energy of the run", "not given", f"{_f(m['energy_j'], 2)} J", "shown"),
    ]
    label = ctx.runs[run_id].label
    figs = [
        ctx.figures("fig5-14_kinematics_run", "plot:world", rec,
                    title=f"The run of the kinematic variables: {label}",
                    caption=f"Figure 5-14: the run whose variables follow ({label}, "
                            "head-on 1/s, physical drive)"),
        ctx.figures("fig5-15_kinematics", "plot:kinematics", rec,
                    title=f"Wheel angles, speeds, torques, body twist and power: {label}",
                    caption="Figure 5-15: wheel angles, speeds, torques, twist and power of "
                            "the run of figure 5-14 (4WS4WD model of chapter 4)"),
    ]
    return rp.Experiment(
        "kinematics", "Kinematic and dynamic variables", "section 5.4.4, figures 5-14, 5-15",
        "For an example run, the kinematic and dynamic variables are shown.",
        f"The variables of the {label} run on the physical drive, with head-on turning the "
        f"body: the four wheel angles differ by up to "
        f"{_f(m['largest_wheel_angle_difference_rad'])} rad and the wheel speeds by "
        f"{_f(m['largest_wheel_speed_difference_radps'])} rad/s, the yaw rate reaches "
        f"{_f(m['max_abs_yaw_rate_radps'])} rad/s, the largest wheel torque is "
        f"{_f(m['max_abs_wheel_torque_nm'], 2)} N m.",
        "shown", rows, figs, [ctx.replay(run_id)], "scenarios/avoid_gain.toml")

def _exp_physical_drive(ctx: _Ctx) -> rp.Experiment:
    rows = []
    worst_torque, worst_rate = 0.0, 0.0
    for run_id in _PHYSICAL_ROWS:
        rec, run = ctx.recs[run_id], ctx.runs[run_id]
        s = rec.summary
        rate = float(s["steer_reversals_per_s"])
        if run_id not in _IDEALISED_RUNS:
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
                     seed=NAV_REPORT_SEED, threads=ctx.threads, progress=False)
    theirs = [nav.table(nav.run(thesis_stack, [w for w in ours.worlds if w["family"] == f],
                                threads=ctx.threads, progress=False)) for f in nav.FAMILIES]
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


_BUILDERS: dict[str, Callable[[_Ctx], rp.Experiment]] = {
    "fuzzy_systems": _exp_fuzzy,
    "fuzzy_sets": _exp_fuzzy_sets,
    "vehicles": _exp_vehicles,
    "avoid_gain": _exp_avoid_gain,
    "head_on_coordination": _exp_head_on,
    "subsumption": _exp_subsumption,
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

_FIGURE_COUNT = {"fuzzy_systems": 7, "fuzzy_sets": 1, "vehicles": 1, "avoid_gain": 3,
                 "head_on_coordination": 1, "subsumption": 1, "goal_around_obstacle": 2,
                 "goal_loop": 2, "wall_following": 2, "wall_gain": 1, "wander_gain": 2,
                 "blind_spot": 2, "emotions": 2, "kinematics": 2, "physical_drive": 0,
                 "navigation": 2}

#: The run whose kinematic and dynamic variables figures 5-14/5-15 show: figure 2-17's
#: gain-2 run (head-on on, so the four wheels differ in angle and speed and the body turns).
KINEMATICS_RUN = "avoid_gain_2"


# --- the whole job ----------------------------------------------------------------------------


@dataclasses.dataclass
class ThesisResult:
    """What :func:`run_thesis` wrote and found."""

    out: Path
    markdown: Path
    html: Path
    results: Path
    experiments: list[rp.Experiment]
    #: How many experiments have each verdict (every key of :data:`braitenberg.report.VERDICTS`).
    counts: dict[str, int]
    wall_s: float

    @property
    def judged(self) -> int:
        """Experiments with a claim to check (every verdict but "shown")."""
        return sum(self.counts.values()) - self.counts["shown"]

    def headline(self) -> str:
        """The report's count of verdicts as one sentence."""
        return _headline(self.counts)


def _headline(counts: Mapping[str, int]) -> str:
    judged = sum(counts.values()) - counts["shown"]
    return (f"Of {judged} results with a claim to check: {counts['reproduced']} reproduced, "
            f"{counts['reproduced with added settings']} reproduced with added settings, "
            f"{counts['partly reproduced']} partly, {counts['not reproduced']} not "
            f"reproduced; {counts['shown']} shown without a claim to check.")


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
    # one step per run simulated and per replay saved, so the count advances evenly
    total_steps = 1 + 2 * len(runs) + sum(_FIGURE_COUNT.values()) + 1
    progress = Progress(total_steps, quiet=quiet, stream=stream)

    bases: dict[str, Any] = {}
    builtin = _native.builtin_scenarios() if scen_dir is None else {}
    for name in sorted({r.scenario for r in runs}):
        bases[name] = (sim.Scenario.from_str(builtin[name], "toml") if scen_dir is None
                       else sim.Scenario.load(str(scen_dir / name)))
    scenario_list = [bases[r.scenario].with_overrides(dict(r.overrides)) if r.overrides
                     else bases[r.scenario] for r in runs]
    progress.step(f"loaded {len(bases)} scenario files, {len(runs)} runs")

    def draw(stem: str, kind: str | Callable[..., Any], *args: Any, caption: str,
             **kwargs: Any) -> rp.Figure:
        """Draws one figure (``"plot:NAME"`` or a function of this module) into figures/."""
        fn = getattr(plot, kind.split(":", 1)[1]) if isinstance(kind, str) else kind
        path = figs_dir / f"{stem}.png"
        fig = fn(*args, save=path, **kwargs)
        _close(fig)
        progress.step(f"figure {stem}")
        return rp.Figure(f"figures/{stem}.png", caption)

    simulated = [0]

    def ran(done: int, total: int) -> None:
        while simulated[0] < done:
            simulated[0] += 1
            progress.step(f"simulated {simulated[0]} of {total} runs")

    measured: dict[str, Any] = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=1) as pool:
        batch = pool.submit(sim.run_batch, scenario_list, threads=threads, progress=ran)
        # the fuzzy figures need no simulation: draw them while the runs go
        fuzzy_ctx = _Ctx(out, {}, {}, measured, draw)
        fuzzy = [_exp_fuzzy(fuzzy_ctx), _exp_fuzzy_sets(fuzzy_ctx)]
        recordings = batch.result()
    recs = {r.id: rec for r, rec in zip(runs, recordings)}
    by_id = {r.id: r for r in runs}
    # Compressed replays (zlib runs without the GIL) are written while the figures are drawn.
    with concurrent.futures.ThreadPoolExecutor(max_workers=_SAVE_THREADS) as savers:
        saves = [(r.id, savers.submit(rec.save, runs_dir / f"{r.id}.npz", compress=True))
                 for r, rec in zip(runs, recordings)]
        ctx = _Ctx(out, recs, by_id, measured, draw, threads, progress.step)
        experiments = fuzzy + [_BUILDERS[k](ctx) for k in EXPERIMENTS
                               if k not in ("fuzzy_systems", "fuzzy_sets")]
        for run_id, done in saves:
            done.result()
            progress.step(f"saved runs/{run_id}.npz")

    wall = time.perf_counter() - started
    counts = dict.fromkeys(rp.VERDICTS, 0)
    for e in experiments:
        counts[e.verdict] += 1
    report = rp.Report(
        title="Behavior-based fuzzy control for a mobile robot: the thesis reproduced",
        intro=[
            f"Every experiment of {_THESIS_REF}, run again with the braitenberg simulator "
            "(Rust core, Python bindings). For each: what the thesis says, what we measured, "
            "and a verdict.",
            _headline(counts) + " \"Reproduced\" means with the thesis's own settings and "
            "our documented choices where the thesis is silent (world geometry, the lost "
            "membership figures); \"with added settings\" lists each setting the thesis does "
            "not give, why it is needed and what the run does without it.",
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
    return ThesisResult(out, md, page, results, experiments, counts,
                        time.perf_counter() - started)


def _close(fig: Any) -> None:
    if "matplotlib.pyplot" in sys.modules:
        import matplotlib.pyplot as plt

        plt.close(fig)
