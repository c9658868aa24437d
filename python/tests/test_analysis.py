"""braitenberg._native.orbit / switches_per_s: the sim crate's run measures (figure 3-14's loop)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from braitenberg import ScenarioError, _native, sim
from braitenberg import thesis as th

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def circle(
    c: tuple[float, float], r: float, k: float, n: int = 4000
) -> tuple[np.ndarray, np.ndarray]:
    a = 0.3 + 2.0 * math.pi * k * np.arange(n + 1) / n
    return c[0] + r * np.cos(a), c[1] + r * np.sin(a)


def numpy_orbit(x: np.ndarray, y: np.ndarray, c: list[float]) -> tuple[float, float, float]:
    """The numpy definition thesis.py used before the measures moved to the sim crate."""
    laps = float(np.sum(np.diff(np.unwrap(np.arctan2(y - c[1], x - c[0]))))) / (2.0 * math.pi)
    d = np.hypot(x - c[0], y - c[1])[len(x) // 2:]
    return laps, float(d.min()), float(d.max())


@pytest.mark.parametrize(("k", "r"), [(1.0, 2.0), (3.0, 0.5), (-2.0, 3.0), (0.25, 1.0)])
def test_orbit_of_a_circle(k: float, r: float) -> None:
    x, y = circle((10.0, -4.0), r, k)
    o = _native.orbit(x, y, [10.0, -4.0])
    assert o.laps == pytest.approx(k, abs=1e-9)
    assert o.nearest_m == pytest.approx(r, abs=1e-12)
    assert o.farthest_m == pytest.approx(r, abs=1e-12)
    assert repr(o).startswith("Orbit(laps=")


def test_orbit_direction_and_lists() -> None:
    # A square round the origin as plain lists: once counter-clockwise, then clockwise.
    x, y = [2.0, 0.0, -2.0, 0.0, 2.0], [0.0, 2.0, 0.0, -2.0, 0.0]
    assert _native.orbit(x, y, (0.0, 0.0)).laps == pytest.approx(1.0, abs=1e-15)
    assert _native.orbit(x[::-1], y[::-1], (0.0, 0.0)).laps == pytest.approx(-1.0, abs=1e-15)
    # Out and back along a ray: no turn; the band covers samples 2..4.
    o = _native.orbit([1.0, 2.0, 3.0, 2.0, 1.0], [0.0] * 5, [0.0, 0.0])
    assert (o.laps, o.nearest_m, o.farthest_m) == (0.0, 1.0, 3.0)


def test_orbit_refuses_bad_input() -> None:
    with pytest.raises(ScenarioError, match=r"x and y have different lengths \(2 and 1") as e:
        _native.orbit([1.0, 2.0], [1.0], [0.0, 0.0])
    assert e.value.field == "x, y" and e.value.kind == "invalid_argument"
    with pytest.raises(ScenarioError, match="x has no samples"):
        _native.orbit([], [], [0.0, 0.0])
    with pytest.raises(ScenarioError, match=r"y\[1\] is NaN: it must be finite") as e:
        _native.orbit([1.0, 2.0], [0.0, math.nan], [0.0, 0.0])
    assert e.value.field == "y"
    with pytest.raises(ScenarioError, match=r"centre\[0\] is inf"):
        _native.orbit([1.0], [1.0], [math.inf, 0.0])
    with pytest.raises(ScenarioError, match="centre: expected 2 numbers"):
        _native.orbit([1.0], [1.0], [0.0, 0.0, 0.0])
    with pytest.raises(ScenarioError, match="x: expected a 1-D sequence of numbers") as e:
        _native.orbit(np.zeros((2, 2)), [1.0, 2.0], [0.0, 0.0])
    assert e.value.field == "x"
    with pytest.raises(ScenarioError, match="duration_s is 0"):
        _native.switches_per_s([0.0, 1.0], 0.0)


def test_switches_per_s_counts_on_off_changes() -> None:
    v = np.array([0.0, 0.3, -0.2, 0.0, 0.0, math.nan, 0.0, 1.0])
    assert _native.switches_per_s(v, 2.5) == 2.0  # 5 switches in 2.5 s, NaN counts as on
    assert _native.switches_per_s(v[::2], 1.0) == 2.0  # a strided view is read as it is


def test_loop_thresholds() -> None:
    assert _native.LOOP_MIN_LAPS == 1.0 / 3.0
    assert _native.LOOP_MAX_FARTHEST_M == 4.0


def test_thesis_orbit_on_a_looping_run_matches_the_numpy_definition() -> None:
    # Figure 3-14's idealised loop, shortened: the numbers the thesis report prints.
    base = sim.Scenario.load(SCENARIOS / "goal_loop.toml")
    scn = base.with_overrides({**th._IDEALISED_LOOP, "duration_s": 60.0})
    rec = sim.run(scn)
    c = scn.to_dict()["world"]["obstacles"][0]["at_m"]
    x, y = np.asarray(rec["x_m"]), np.asarray(rec["y_m"])
    laps, near, far, switches = th._orbit(rec)
    ref = numpy_orbit(x, y, c)
    assert laps == pytest.approx(ref[0], abs=1e-12)
    assert near == pytest.approx(ref[1], abs=1e-12)
    assert far == pytest.approx(ref[2], abs=1e-12)
    on = np.asarray(rec["raw.avoid_obstacle.steer_rad"]) != 0.0
    assert switches == np.count_nonzero(on[1:] != on[:-1]) / rec.summary["duration_s"]
    # It loops: round the obstacle at about 3 m, the avoid behaviour chattering.
    assert abs(laps) > 1 / 3 and 2.5 < near < far < 4.0 and switches > 10
    assert th._loops(th._loop_stats(rec))
