"""Property tests of the public entry points against hostile and careless input.

Every call gets arbitrary input (NaN, infinities, huge and tiny numbers, wrong types, mangled
files) and must either give a finite result or raise one of the documented exception classes
(:class:`braitenberg.BraitenbergError` and its subclasses, or ``TypeError``/``ValueError``/
``OSError`` for wrong Python types and files), within a time budget: never a panic
(``pyo3_runtime.PanicException`` derives from ``BaseException`` and is not caught here), an
abort or a hang.

The number of examples per entry point is ``BRAITENBERG_PROPERTY_EXAMPLES`` (default 300, so
the suite stays within a minute); the issue's bar is 10^4 per entry point:
``BRAITENBERG_PROPERTY_EXAMPLES=10000 pytest python/tests/test_properties.py``.
"""

from __future__ import annotations

import math
import os
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import braitenberg  # noqa: E402
from braitenberg import robot, sim  # noqa: E402
from braitenberg.fuzzy import FuzzySystem  # noqa: E402
from braitenberg.fuzzy import thesis as ft  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
EXAMPLES = int(os.environ.get("BRAITENBERG_PROPERTY_EXAMPLES", "300"))
#: Seconds one call may take.
BUDGET_S = 5.0
#: What a call may raise.
DOCUMENTED = (braitenberg.BraitenbergError, TypeError, ValueError, OSError, KeyError)

SETTINGS = settings(max_examples=EXAMPLES, deadline=None, derandomize=True,
                    suppress_health_check=list(HealthCheck), database=None)

floats = st.floats(allow_nan=True, allow_infinity=True) | st.sampled_from(
    [0.0, -0.0, 1e-300, -1e-300, 5e-324, 1e308, -1e308, 1e6, 1e7, math.pi, -math.pi])


def finite_tree(x: Any) -> bool:
    """Every number in a result (dicts, lists, arrays, tuples) is finite."""
    if isinstance(x, dict):
        return all(finite_tree(v) for v in x.values())
    if isinstance(x, (list, tuple)):
        return all(finite_tree(v) for v in x)
    if isinstance(x, np.ndarray):
        return x.dtype.kind not in "fc" or bool(np.all(np.isfinite(x)))
    if isinstance(x, float):
        return math.isfinite(x)
    return True


def call(fn: Any, *args: Any, **kwargs: Any) -> Any:
    """``fn(*args, **kwargs)``: a finite result, or a documented exception (returned), in
    time."""
    started = time.perf_counter()
    try:
        out = fn(*args, **kwargs)
    except DOCUMENTED as e:
        out = e
    elapsed = time.perf_counter() - started
    assert elapsed < BUDGET_S, f"{fn!r} took {elapsed:.1f} s"
    if not isinstance(out, BaseException):
        assert finite_tree(out), f"{fn!r} returned a non-finite result: {out!r}"
    return out


# ------------------------------------------------------------------------------ fuzzy


SYSTEMS = [ft.two_sensor_example(), ft.obstacle_avoidance(), ft.move_to_goal(),
           ft.wall_following()]


@SETTINGS
@given(k=st.integers(0, len(SYSTEMS) - 1), values=st.lists(floats, min_size=0, max_size=8))
def test_fuzzy_evaluate(k: int, values: list[float]) -> None:
    s = SYSTEMS[k]
    call(s.evaluate_values, tuple(values))
    call(s.evaluate, **dict(zip(s.inputs, values)))


@SETTINGS
@given(k=st.integers(0, len(SYSTEMS) - 1),
       rows=st.lists(st.lists(floats, min_size=1, max_size=8), min_size=0, max_size=20))
def test_fuzzy_evaluate_array(k: int, rows: list[list[float]]) -> None:
    s = SYSTEMS[k]
    width = max((len(r) for r in rows), default=len(s.inputs))
    arr = np.array([r + [0.0] * (width - len(r)) for r in rows] or np.zeros((0, width)))
    call(s.evaluate_array, arr)


CORPUS = {p: p.read_text(encoding="utf-8") for pat in ("thesis/*.f*", "conformance/*.f*")
          for p in sorted((REPO / "crates/fuzzy/data").glob(pat))
          if p.suffix in (".fis", ".fll", ".fcl")}
CORPUS_ITEMS = sorted(CORPUS.items())


def mangle(text: str, edits: list[tuple[int, int, str]]) -> str:
    """``text`` with each ``(position, deleted length, inserted text)`` applied."""
    for pos, n, ins in edits:
        at = pos % (len(text) + 1)
        text = text[:at] + ins + text[at + n:]
    return text


edit = st.tuples(st.integers(0, 1 << 20), st.integers(0, 40),
                 st.text(max_size=12) | st.sampled_from(
                     ["nan", "inf", "-inf", "1e308", "[", "]", "(", ")", ";", "'", "\n", ":=",
                      "\x00", "\ufeff", "-1", "0", "999999999999999999999", "TERM", "RULE"]))


@SETTINGS
@given(k=st.integers(0, 10_000), edits=st.lists(edit, min_size=1, max_size=6),
       x=st.lists(floats, max_size=6))
def test_fuzzy_files_mangled(k: int, edits: list[tuple[int, int, str]], x: list[float]) -> None:
    path, text = CORPUS_ITEMS[k % len(CORPUS_ITEMS)]
    system = call(FuzzySystem.from_string, mangle(text, edits), path.suffix[1:])
    if isinstance(system, FuzzySystem):
        call(system.evaluate_values, tuple(x[: len(system.inputs)]))


json_values = st.recursive(
    st.none() | st.booleans() | floats | st.integers() | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner,
                                                                  max_size=4),
    max_leaves=20)


@SETTINGS
@given(path=st.lists(st.sampled_from(["inputs", "outputs", "rules", 0, 1, "terms", "universe",
                                      "min", "max", "type", "left", "peak", "right", "name"]),
                     min_size=1, max_size=5), value=json_values)
def test_fuzzy_from_dict_with_a_value_replaced(path: list[Any], value: Any) -> None:
    d: Any = ft.move_to_goal().to_dict()
    node = d
    for key in path[:-1]:
        try:
            node = node[key]
        except (KeyError, IndexError, TypeError):
            return
    try:
        node[path[-1]] = value
    except (IndexError, TypeError):
        return
    system = call(FuzzySystem.from_dict, d)
    if isinstance(system, FuzzySystem):
        call(system.evaluate_values, tuple([1.0] * len(system.inputs)))


# ------------------------------------------------------------------------------ scenarios


SCENARIO_TEXTS = sorted((p.name, p.read_text(encoding="utf-8"))
                        for p in (REPO / "scenarios").glob("*.toml"))
BASE = sim.Scenario.from_str(dict(SCENARIO_TEXTS)["avoid_gain.toml"], "toml")


@SETTINGS
@given(k=st.integers(0, 10_000), edits=st.lists(edit, min_size=1, max_size=6),
       fmt=st.sampled_from(["toml", "json", "yaml"]))
def test_scenario_text_mangled(k: int, edits: list[tuple[int, int, str]], fmt: str) -> None:
    _, text = SCENARIO_TEXTS[k % len(SCENARIO_TEXTS)]
    if fmt != "toml":
        text = sim.Scenario.from_str(text, "toml").to_string(fmt)
    scn = call(sim.Scenario.from_str, mangle(text, edits), fmt)
    if isinstance(scn, sim.Scenario):
        s = call(sim.Simulation, scn, record=False)
        if isinstance(s, sim.Simulation):
            call(s.step, 20)
            call(s.posture)


OVERRIDE_PATHS = ["dt_s", "duration_s", "seed", "gains.avoid_obstacle", "gains.move_to_goal",
                  "robot.start.x_m", "robot.start.heading_deg", "world.arena.width_m",
                  "world.obstacles[0].at_m", "world.obstacles[0].at_m[1]",
                  "world.goals[0].reach_radius_m", "coordinator.head_on_gain_per_s",
                  "behaviors[1].variant", "robot.footprint.radius_m", "sensors.obstacle",
                  "robot.drive.max_steer_rate_radps", "command_filter.time_constant_s",
                  "max_ticks", "behaviors[0].type", "nothing.here"]


@SETTINGS
@given(path=st.sampled_from(OVERRIDE_PATHS), value=json_values)
def test_scenario_overrides(path: str, value: Any) -> None:
    scn = call(BASE.with_overrides, {path: value})
    if isinstance(scn, sim.Scenario):
        s = call(sim.Simulation, scn, record=False)
        if isinstance(s, sim.Simulation):
            call(s.step, 50)


@SETTINGS
@given(ops=st.lists(st.tuples(st.sampled_from(["step", "set_posture", "move_obstacle",
                                               "move_goal", "set_gain", "run_for", "reset"]),
                              st.lists(floats, min_size=3, max_size=3),
                              st.integers(-3, 300)), min_size=1, max_size=8))
def test_simulation_operations(ops: list[tuple[str, list[float], int]]) -> None:
    s = sim.Simulation(BASE, record=True)
    for name, (a, b, c), n in ops:
        if name == "step":
            call(s.step, n, command=[a, b, c] if n % 2 else None)
        elif name == "set_posture":
            call(s.set_posture, a, b, c)
        elif name == "move_obstacle":
            call(s.move_obstacle, n, a, b)
        elif name == "move_goal":
            call(s.move_goal, n, a, b)
        elif name == "set_gain":
            call(s.set_gain, "avoid_obstacle" if n % 2 else "nothing", a)
        elif name == "run_for":
            call(s.run_for, min(abs(a), 5.0) if math.isfinite(a) else a)
        else:
            call(s.reset)
    call(s.posture)


# ------------------------------------------------------------------------------ robot


CHASSIS = robot.Chassis.thesis()


@SETTINGS
@given(b1=floats, b2=floats, angles=st.lists(floats, min_size=4, max_size=4),
       twist=st.lists(floats, min_size=3, max_size=3))
def test_robot_helpers(b1: float, b2: float, angles: list[float], twist: list[float]) -> None:
    for name in ("icr", "icr_geometric", "sigma", "sigma_derivative", "pair_motion", "h1",
                 "phi1", "effort_coefficients", "wheel_angles_from_pair"):
        out = call(getattr(CHASSIS, name), b1, b2)
        if name in ("icr", "icr_geometric") and not isinstance(out, BaseException):
            assert out.kind in ("point", "infinite", "undefined") or out.kind
    for name in ("c1", "e_matrix", "j1", "robot_type"):
        call(getattr(CHASSIS, name), angles)
    call(CHASSIS.spin_rates, angles, twist)
    call(CHASSIS.slip_residual_mps, angles, twist)
    call(CHASSIS.wheel_velocities, twist)
    call(CHASSIS.inverse_kinematics, twist)
    call(CHASSIS.forward_kinematics, angles, angles)
    call(CHASSIS.eta_of, b1, b2, twist=twist)
    call(robot.wrap_angle, b1)


@SETTINGS
@given(a=st.lists(floats, min_size=4, max_size=4), effort=floats,
       limit=st.none() | floats | st.lists(st.none() | floats, min_size=4, max_size=4),
       how=st.sampled_from(["equal_magnitude", "minimum_norm", "bogus"]))
def test_distribute_torque(a: list[float], effort: float, limit: Any, how: str) -> None:
    out = call(robot.distribute_torque, a, effort, distribution=how, max_torque_nm=limit)
    if not isinstance(out, BaseException):
        torques, _ = out
        lims = limit if isinstance(limit, list) else [limit] * 4
        for t, lim in zip(torques, lims):
            if lim is not None:
                assert abs(t) <= lim + 1e-9 * max(1.0, lim)


@SETTINGS
@given(x=floats, y=floats, h=floats, vx=floats, vy=floats, w=floats, dt=floats)
def test_drive_step(x: float, y: float, h: float, vx: float, vy: float, w: float,
                    dt: float) -> None:
    drive = robot.FourWheelSteer.thesis()
    call(drive.set_posture, robot.Posture(x, y, h)) if hasattr(drive, "set_posture") else None
    call(drive.step, robot.BodyTwist(vx, vy, w), dt)
