"""braitenberg.sim: scenarios, runs and recordings, stepwise simulation, errors of every kind."""

from __future__ import annotations

import copy
import json
import math
import pickle
from pathlib import Path

import numpy as np
import pytest

import braitenberg
from braitenberg import BraitenbergError, ScenarioError, SimulationError, sim

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"

SMALL = """
name = "small"
duration_s = 5.0
[world]
arena = { width_m = 10.0, height_m = 10.0 }
obstacles = [{ kind = "point", at_m = [6.0, 5.2] }, { kind = "circle", center_m = [2.0, 8.0], radius_m = 0.5 }]
goals = [{ at_m = [8.0, 5.0], reach_radius_m = 0.5 }]
[robot]
start = { x_m = 2.0, y_m = 5.0 }
[[behaviors]]
type = "avoid_obstacle"
[[behaviors]]
type = "move_to_goal"
"""


@pytest.fixture(scope="module")
def goal_scn() -> sim.Scenario:
    return sim.Scenario.load(SCENARIOS / "goal_around_obstacle.toml")


@pytest.fixture(scope="module")
def goal_rec(goal_scn) -> sim.Recording:
    return sim.run(goal_scn)


def small() -> sim.Scenario:
    return sim.Scenario.from_str(SMALL)


def small_idealised() -> sim.Scenario:
    """`small` on the thesis's idealised drive and controller: every command followed at once."""
    d = small().to_dict()
    d["robot"]["drive"] = {"kind": "four_wheel_steer", "actuators": "ideal"}
    d["command_filter"] = {"time_constant_s": 0.0}
    return sim.Scenario.from_dict(d)


# --- scenarios ---------------------------------------------------------------------------


def test_every_shipped_scenario_loads_validates_and_round_trips():
    files = sorted(SCENARIOS.glob("*.toml"))
    assert len(files) >= 8
    for f in files:
        s = sim.Scenario.load(f)
        s.validate()
        assert s.name == f.stem
        for fmt in ("toml", "json", "yaml"):
            assert sim.Scenario.from_str(s.to_string(fmt), fmt) == s, (f, fmt)
        assert sim.Scenario.from_dict(s.to_dict()) == s
        assert pickle.loads(pickle.dumps(s)) == s


def test_scenario_properties(goal_scn):
    assert goal_scn.name == "goal_around_obstacle"
    assert goal_scn.dt_s == 0.01
    assert goal_scn.duration_s == 60.0
    assert goal_scn.seed == 0
    assert goal_scn.footprint_radius_m == 0.35
    d = goal_scn.to_dict()
    assert d["world"]["arena"] == {"width_m": 20.0, "height_m": 20.0, "origin_m": [0.0, 0.0]}
    assert [b["type"] for b in d["behaviors"]] == ["avoid_obstacle", "move_to_goal"]
    assert "Scenario(name=\"goal_around_obstacle\"" in repr(goal_scn)


def test_footprint_radius_of_other_shapes():
    d = small().to_dict()
    d["robot"]["footprint"] = {"kind": "rectangle", "length_m": 0.6, "width_m": 0.8}
    assert sim.Scenario.from_dict(d).footprint_radius_m == pytest.approx(0.5)
    d["robot"]["footprint"] = {"kind": "polygon", "points_m": [[0.3, 0.4], [-0.1, 0.2], [0.0, -0.2]]}
    assert sim.Scenario.from_dict(d).footprint_radius_m == pytest.approx(0.5)


def test_world_geometry_and_sensor_layout():
    g = small().world_geometry()
    assert g["walls"] == [
        [[0.0, 0.0], [10.0, 0.0]],
        [[10.0, 0.0], [10.0, 10.0]],
        [[10.0, 10.0], [0.0, 10.0]],
        [[0.0, 10.0], [0.0, 0.0]],
    ]
    point, circle = g["obstacles"]
    assert point["kind"] == "point" and point["center"] == [6.0, 5.2] and point["points"] == []
    assert point["radius"] > 0
    assert circle == {"kind": "circle", "center": [2.0, 8.0], "radius": 0.5, "points": []}
    assert g["goals"] == [{"at": [8.0, 5.0], "radius": 0.5}]
    assert g["targets"] == []
    assert g["bounds"] == [0.0, 0.0, 10.0, 10.0]
    layout = small().sensor_layout()
    names = [s["name"] for s in layout["obstacle"]]
    assert names == ["left", "mid_left", "front_left", "front_right", "mid_right", "right"]
    # The thesis ring: 16-degree beams at -46..+46 degrees, left first.
    assert layout["obstacle"][0]["angle_rad"] == pytest.approx(math.radians(38))
    assert layout["obstacle"][0]["beam_rad"] == pytest.approx(math.radians(16))
    assert [s["name"] for s in layout["wall"]] == ["front", "left", "right"]
    assert layout["wall"][1]["angle_rad"] == pytest.approx(math.pi / 2)
    assert set(layout["wall"][0]) == {"name", "x_m", "y_m", "angle_rad", "beam_rad", "max_range_m"}


def test_polygon_obstacles_and_targets_in_geometry():
    d = small().to_dict()
    d["world"]["obstacles"] = [{"kind": "polygon", "points_m": [[4, 1], [6, 1], [6, 3], [4, 3]]}]
    d["world"]["targets"] = [{"kind": "linear", "start_m": [1.0, 1.0], "velocity_mps": [0.1, 0.0]}]
    d["world"]["walls"] = [{"kind": "segment", "a_m": [-2.0, 0.0], "b_m": [-2.0, 12.0]}]
    g = sim.Scenario.from_dict(d).world_geometry()
    (poly,) = g["obstacles"]
    assert poly["kind"] == "polygon" and poly["center"] == [5.0, 2.0]
    assert poly["radius"] == pytest.approx(math.sqrt(2))
    assert poly["points"] == [[4.0, 1.0], [6.0, 1.0], [6.0, 3.0], [4.0, 3.0]]
    assert g["targets"][0]["kind"] == "linear" and g["targets"][0]["position"] == [1.0, 1.0]
    assert len(g["walls"]) == 5
    assert g["bounds"] == [-2.0, 0.0, 10.0, 12.0]


def test_with_overrides_returns_a_new_validated_scenario():
    base = sim.Scenario.load(SCENARIOS / "goal_loop.toml")
    s = base.with_overrides(
        {"gains.avoid_obstacle": 2.0, "seed": 3, "behaviors[1].variant": "clear_ahead",
         "world.obstacles[0].at_m[1]": 10.3}
    )
    d = s.to_dict()
    assert d["gains"]["avoid_obstacle"] == 2.0
    assert s.seed == 3 and d["seed"] == 3
    assert d["behaviors"][1]["variant"] == "clear_ahead"
    assert d["world"]["obstacles"][0]["at_m"][1] == 10.3
    assert base.seed == 0 and base.to_dict()["behaviors"][1]["variant"] != "clear_ahead"
    # A whole float fits an integer field (numpy sweeps).
    assert base.with_overrides({"seed": 7.0}).seed == 7
    assert base.with_overrides({"seed": np.int64(5)}).seed == 5


@pytest.mark.parametrize(
    ("overrides", "field", "words"),
    [
        ({"gains.avoid": 2.0}, "gains.avoid", "unknown behaviour"),
        ({"behaviors[9].variant": "x"}, "behaviors[9].variant", "past the end"),
        ({"seed.x": 1}, "seed.x", "non-table"),
        ({"dt_s": "fast"}, "dt_s", "invalid type"),
        ({"dt_s": 0.0}, "dt_s", "> 0"),
        ({"dt_s": -0.01}, "dt_s", "> 0"),
        ({"duration_s": float("nan")}, "duration_s", "finite"),
        ({"robot.start.x_m": float("inf")}, "robot.start.x_m", "finite"),
        # optional: a NaN used to be read as "not given" once it had become a JSON null
        ({"robot.start.heading_rad": float("nan")}, "robot.start.heading_rad", "finite"),
        ({"world.obstacles[0].at_m": np.array([6.0, np.inf])}, "world.obstacles[0].at_m[1]",
         "finite"),
        ({"world.obstacles[0].at_m": [6.0, float("nan")]}, "world.obstacles[0].at_m[1]", "finite"),
        ({"behaviors[1].variant": "sideways"}, "behaviors[1].variant", "unknown variant"),
    ],
)
def test_bad_overrides_name_the_path(overrides, field, words):
    with pytest.raises(ScenarioError) as e:
        small().with_overrides(overrides)
    assert e.value.field == field, str(e.value)
    assert field in str(e.value) and words in str(e.value)
    assert isinstance(e.value, ValueError) and isinstance(e.value, BraitenbergError)


def test_robot_inside_an_obstacle_is_refused():
    with pytest.raises(ScenarioError) as e:
        small().with_overrides({"robot.start.x_m": 6.0, "robot.start.y_m": 5.2})
    assert e.value.kind == "start_in_collision"
    assert e.value.field == "robot.start"
    assert e.value.object == "world.obstacles[0]"
    assert (e.value.x_m, e.value.y_m) == (6.0, 5.2)
    with pytest.raises(ScenarioError, match="overlaps walls"):
        sim.Scenario.from_str(SMALL.replace("x_m = 2.0", "x_m = 0.1")).validate()


def test_file_and_format_errors(tmp_path):
    # File problems are OSErrors (the errno's subclass, the path as filename), as everywhere.
    with pytest.raises(FileNotFoundError) as e:
        sim.Scenario.load(tmp_path / "missing.toml")
    assert e.value.filename == str(tmp_path / "missing.toml") and e.value.errno == 2
    (tmp_path / "folder.toml").mkdir()
    with pytest.raises(IsADirectoryError) as e:
        sim.Scenario.load(tmp_path / "folder.toml")
    assert e.value.filename.endswith("folder.toml")
    (tmp_path / "s.txt").write_text(SMALL)
    with pytest.raises(ScenarioError) as e:
        sim.Scenario.load(tmp_path / "s.txt")
    assert e.value.kind == "unknown_format" and ".toml" in str(e.value)
    (tmp_path / "s.toml").write_text(SMALL + "\nbogus = 1\n")
    with pytest.raises(ScenarioError) as e:
        sim.Scenario.load(tmp_path / "s.toml")
    # "parse", or "invalid_field" naming the key when the parser knows the path.
    assert e.value.kind in {"parse", "invalid_field"} and "bogus" in str(e.value)
    with pytest.raises(ScenarioError) as e:
        sim.Scenario.from_str("name = ", "toml")
    assert e.value.kind == "parse" and e.value.format == "TOML" and "line 1" in str(e.value)
    with pytest.raises(ScenarioError) as e:
        sim.Scenario.from_str(SMALL, "xml")
    assert e.value.kind == "invalid_argument" and e.value.field == "format"
    with pytest.raises(ScenarioError) as e:
        sim.Scenario.from_str(SMALL.replace("y_m = 5.0", "y_m = nan"))
    assert e.value.kind == "invalid_field" and e.value.field == "robot.start.y_m"
    with pytest.raises(ScenarioError) as e:
        sim.Scenario.from_str("{}", "json")
    assert e.value.kind in {"parse", "invalid_field"} and "missing field `world`" in str(e.value)
    with pytest.raises(TypeError):
        sim.Scenario.from_str(3)  # type: ignore[arg-type]


def test_dict_errors_name_the_path():
    d = small().to_dict()
    with pytest.raises(ScenarioError) as e:
        sim.Scenario.from_dict({**d, "colour": "red"})
    assert e.value.kind == "invalid_field" and "unknown field `colour`" in str(e.value)
    bad = copy.deepcopy(d)
    bad["robot"]["start"]["x_m"] = "left"
    with pytest.raises(ScenarioError) as e:
        sim.Scenario.from_dict(bad)
    assert e.value.field == "robot.start.x_m"
    bad = copy.deepcopy(d)
    bad["world"]["obstacles"][1]["radius_m"] = float("nan")
    with pytest.raises(ScenarioError) as e:
        sim.Scenario.from_dict(bad)
    assert e.value.field == "world.obstacles[1].radius_m" and "finite" in str(e.value)
    bad = copy.deepcopy(d)
    bad["gains"] = {"wall_folowing": 1.0}
    s = sim.Scenario.from_dict(bad)  # parses; building names the gain
    with pytest.raises(ScenarioError) as e:
        s.validate()
    assert e.value.field == "gains.wall_folowing"
    with pytest.raises(ScenarioError) as e:
        sim.run(s)
    assert e.value.field == "gains.wall_folowing"


# --- runs and recordings -----------------------------------------------------------------


def test_goal_around_obstacle_reaches_the_goal(goal_rec):
    # As tests/end_to_end.rs fig_3_13 asserts: the goal is reached round the obstacle,
    # without collision, in under 30 s, keeping more than 0.1 m from the obstacle.
    s = goal_rec.summary
    assert goal_rec.end == "goals_reached" == s["end"]
    assert s["goals_reached"] == 1
    assert s["collisions"] == 0 and s["first_collision_s"] is None
    assert 0 < s["first_goal_s"] < 30.0
    assert s["min_obstacle_clearance_m"] > 0.1
    assert s["ticks"] == len(goal_rec)
    assert s["duration_s"] == pytest.approx(goal_rec.t[-1])
    (event,) = goal_rec.events
    assert event == {"t_s": s["first_goal_s"], "kind": "goal_reached", "goal": 0, "at_m": [17.0, 10.0]}
    # The robot ends within the reach radius of the goal, having gone round the obstacle.
    x, y = goal_rec["x_m"], goal_rec["y_m"]
    assert math.hypot(x[-1] - 17.0, y[-1] - 10.0) <= 0.5
    assert np.max(np.abs(y - 10.0)) > 0.2
    assert s["final_posture"]["x_m"] == x[-1]
    assert s["distance_m"] == pytest.approx(np.sum(np.hypot(np.diff(x), np.diff(y))))


def test_recording_arrays(goal_rec, goal_scn):
    n = len(goal_rec)
    assert n > 100
    assert goal_rec.names[:4] == ["t_s", "x_m", "y_m", "heading_rad"]
    for name in goal_rec.names:
        a = goal_rec[name]
        assert a.dtype == np.float64 and a.shape == (n,), name
    assert set(goal_rec.signals) == set(goal_rec.names) and len(goal_rec.names) == len(set(goal_rec.names))
    assert goal_rec.t is goal_rec["t_s"]
    np.testing.assert_allclose(goal_rec.t, (np.arange(n) + 1) * 0.01)
    assert goal_rec.dt_s == 0.01
    assert goal_rec.behavior_names == ["avoid_obstacle", "move_to_goal"]
    assert goal_rec.emotion_names == []
    assert goal_rec.obstacle_sonar_names == ["left", "mid_left", "front_left", "front_right", "mid_right", "right"]
    assert goal_rec.wall_sonar_names == ["front", "left", "right"]
    for s in goal_rec.obstacle_sonar_names:
        assert f"sonar.{s}_m" in goal_rec
    assert np.all(goal_rec["gain.move_to_goal"] == 1.0)
    # Avoid-obstacle commands a steer angle only: NaN marks the speed it leaves alone.
    assert np.all(np.isnan(goal_rec["raw.avoid_obstacle.speed_mps"]))
    assert goal_rec.scenario == goal_scn
    with pytest.raises(KeyError, match="no signal 'x'"):
        goal_rec["x"]
    assert "Recording('goal_around_obstacle'" in repr(goal_rec)


def test_repeated_runs_are_bit_identical(goal_scn, goal_rec):
    again = goal_scn.run()
    assert again == goal_rec
    for name in goal_rec.names:
        assert again[name].tobytes() == goal_rec[name].tobytes()
    other = sim.run(goal_scn.with_overrides({"world.obstacles[0].at_m[1]": 10.3}))
    assert other != goal_rec


def test_run_batch_equals_sequential_runs():
    base = sim.Scenario.load(SCENARIOS / "wander_gain.toml").with_overrides({"duration_s": 8.0})
    scns = [base.with_overrides({"seed": k}) for k in range(4)]
    seq = [sim.run(s) for s in scns]
    for threads in (None, 1, 3):
        batch = sim.run_batch(scns, threads=threads)
        assert len(batch) == 4
        for a, b in zip(batch, seq):
            assert a == b
            assert a.scenario == b.scenario
    # Different seeds give different wanders.
    assert seq[0] != seq[1]
    assert sim.run_batch([]) == []


def test_run_batch_errors_name_the_run():
    good = small()
    bad = sim.Scenario.from_dict({**good.to_dict(), "gains": {"nope": 1.0}})
    with pytest.raises(ScenarioError) as e:
        sim.run_batch([good, bad])
    assert e.value.index == 1 and "scenarios[1]" in str(e.value) and e.value.field == "gains.nope"
    with pytest.raises(ScenarioError) as e:
        sim.run_batch([good], threads=0)
    assert e.value.field == "threads"
    with pytest.raises(TypeError):
        sim.run_batch(["scenarios/goal_loop.toml"])  # type: ignore[list-item]


def test_recording_pickles(goal_rec):
    back = pickle.loads(pickle.dumps(goal_rec))
    assert back == goal_rec
    assert back.scenario == goal_rec.scenario
    assert back.summary == goal_rec.summary and back.events == goal_rec.events


def test_npz_round_trip(goal_rec, tmp_path):
    p = tmp_path / "run.npz"
    goal_rec.save(p)
    back = sim.Recording.load(p)
    assert back == goal_rec
    assert back.names == goal_rec.names
    assert back.events == goal_rec.events and back.summary == goal_rec.summary
    assert back.end == "goals_reached" and back.dt_s == 0.01
    assert back.scenario == goal_rec.scenario
    assert back.behavior_names == goal_rec.behavior_names
    assert back.obstacle_sonar_names == goal_rec.obstacle_sonar_names
    # Infinite clearances and NaN survive.
    assert np.isnan(back["raw.avoid_obstacle.speed_mps"]).all()
    np.savez(tmp_path / "other.npz", x=np.zeros(3))
    with pytest.raises(ValueError, match="not a braitenberg recording"):
        sim.Recording.load(tmp_path / "other.npz")


def test_compressed_npz_is_smaller_and_loads_the_same(goal_rec, tmp_path):
    plain, packed = tmp_path / "plain.npz", tmp_path / "packed.npz"
    goal_rec.save(plain)
    goal_rec.save(packed, compress=True)
    assert packed.stat().st_size < 0.75 * plain.stat().st_size
    back = sim.Recording.load(packed)
    assert back == goal_rec and back.events == goal_rec.events
    assert back.scenario == goal_rec.scenario
    with pytest.raises(ValueError, match="compress=True is for .npz"):
        goal_rec.save(tmp_path / "r.csv", compress=True)
    assert not (tmp_path / "r.csv").exists()


def test_infinite_values_survive_npz(tmp_path):
    rec = sim.run(sim.Scenario.from_str(SMALL.replace(
        'obstacles = [{ kind = "point", at_m = [6.0, 5.2] }, { kind = "circle", center_m = [2.0, 8.0], radius_m = 0.5 }]',
        "obstacles = []")).with_overrides({"duration_s": 0.5}))
    assert rec.summary["min_obstacle_clearance_m"] == math.inf
    assert np.all(np.isinf(rec["obstacle_clearance_m"]))
    rec.save(tmp_path / "r.npz")
    back = sim.Recording.load(tmp_path / "r.npz")
    assert back.summary["min_obstacle_clearance_m"] == math.inf
    assert back == rec


def test_csv_and_parquet(goal_rec, tmp_path):
    goal_rec.save(tmp_path / "run.csv")
    lines = (tmp_path / "run.csv").read_text().splitlines()
    assert lines[0].split(",") == goal_rec.names
    assert len(lines) == len(goal_rec) + 1
    table = np.genfromtxt(tmp_path / "run.csv", delimiter=",", skip_header=1)
    assert table.shape == (len(goal_rec), len(goal_rec.names))
    # Shortest round-trip numbers: every value comes back exactly.
    for i, name in enumerate(goal_rec.names):
        np.testing.assert_array_equal(table[:, i], goal_rec[name])
    try:
        import pyarrow  # noqa: F401
    except ImportError:  # missing, or built for another numpy: a clear ImportError
        with pytest.raises(ImportError, match="pip install pyarrow"):
            goal_rec.save(tmp_path / "run.parquet")
    else:
        goal_rec.save(tmp_path / "run.parquet")
        back = sim.Recording.load(tmp_path / "run.parquet")
        assert back == goal_rec and back.scenario == goal_rec.scenario
    with pytest.raises(ValueError, match="unknown recording format"):
        goal_rec.save(tmp_path / "run.xlsx")
    with pytest.raises(ValueError, match=".npz or .parquet"):
        sim.Recording.load(tmp_path / "run.csv")


def test_to_pandas(goal_rec, monkeypatch):
    pd = pytest.importorskip("pandas")
    df = goal_rec.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == goal_rec.names and len(df) == len(goal_rec)
    np.testing.assert_array_equal(df["x_m"].to_numpy(), goal_rec["x_m"])
    import builtins

    real_import = builtins.__import__

    def no_pandas(name, *args, **kwargs):
        if name == "pandas" or name.startswith("pandas."):
            raise ImportError("No module named 'pandas'")
        return real_import(name, *args, **kwargs)

    monkeypatch.delitem(__import__("sys").modules, "pandas")
    monkeypatch.setattr(builtins, "__import__", no_pandas)
    with pytest.raises(ImportError, match=r"pip install 'braitenberg\[data\]' \(or pip install pandas\)"):
        goal_rec.to_pandas()


def test_recording_constructor_checks_shapes():
    with pytest.raises(ValueError, match="t_s"):
        sim.Recording({"x_m": np.zeros(3)})
    with pytest.raises(ValueError, match="length 3"):
        sim.Recording({"t_s": np.zeros(3), "x_m": np.zeros(2)})


# --- stepwise ---------------------------------------------------------------------------


def test_step_count_time_and_recording():
    s = sim.Simulation(small())
    assert s.ticks == 0 and s.time_s == 0.0 and s.ended is None
    assert s.posture == (2.0, 5.0, 0.0)
    assert s.step() == "running"
    assert s.step(9) == "running"
    assert s.ticks == 10 and s.time_s == pytest.approx(0.1)
    assert s.run_for(0.25) == "running"
    assert s.ticks == 35
    rec = s.recording()
    assert len(rec) == 35
    np.testing.assert_allclose(rec.t, (np.arange(35) + 1) * 0.01)
    assert rec.end == "running"
    assert s.posture[0] > 2.0
    # Stepping reproduces the one-call run bit for bit.
    whole = sim.run(small())
    assert s.run() == whole.end
    assert s.ended == whole.end
    assert s.recording() == whole
    assert s.step() == "ended" and s.ticks == len(whole)
    assert s.scenario == small()
    assert "Simulation(scenario=\"small\"" in repr(s)


def test_run_for_refuses_bad_durations():
    s = sim.Simulation(small())
    for bad in (float("nan"), float("inf"), -1.0):
        with pytest.raises(ScenarioError) as e:
            s.run_for(bad)
        assert e.value.field == "seconds"
    assert s.ticks == 0
    with pytest.raises(ScenarioError, match=r"the number of ticks must be >= 0 \(got -1\)") as e:
        s.step(-1)
    assert e.value.field == "n" and s.ticks == 0


def test_set_posture_is_applied_and_reset_returns_to_it():
    s = sim.Simulation(small())
    s.step(20)
    s.set_posture(3.0, 3.0, 1.0)
    assert s.posture == (3.0, 3.0, 1.0)
    s.step()
    rec = s.recording()
    # The next tick starts from the new posture: it moved by at most one tick's travel.
    assert math.hypot(rec["x_m"][-1] - 3.0, rec["y_m"][-1] - 3.0) < 0.02
    s.reset()
    assert s.ticks == 0 and s.time_s == 0.0 and s.posture == (3.0, 3.0, 1.0)
    assert len(s.recording()) == 0
    with pytest.raises(ScenarioError) as e:
        s.set_posture(6.0, 5.2, 0.0)
    assert e.value.kind == "start_in_collision" and e.value.object == "world.obstacles[0]"
    with pytest.raises(ScenarioError):
        s.set_posture(float("nan"), 1.0, 0.0)
    assert s.posture == (3.0, 3.0, 1.0)


def test_reset_refuses_a_start_that_a_moved_obstacle_covers():
    # The core checks the start on reset, the scenario's too (the binding used to check only
    # a posture given by set_posture, so the robot went back inside the obstacle).
    s = sim.Simulation(small())
    s.step(30)
    s.move_obstacle(1, 2.0, 5.0)  # the circle onto the scenario's start
    with pytest.raises(ScenarioError) as e:
        s.reset()
    assert e.value.kind == "start_in_collision" and e.value.object == "world.obstacles[1]"
    assert s.ticks == 30, "a refused reset changes nothing"
    s.move_obstacle(1, 2.0, 8.0)
    s.reset()
    assert s.ticks == 0 and s.posture == (2.0, 5.0, 0.0)


def test_step_with_a_command_drives_instead_of_the_behaviours():
    s = sim.Simulation(small_idealised())
    assert s.step(10, (0.5, 0.0)) == "running"
    x, y, heading = s.posture
    assert x == pytest.approx(2.0 + 10 * 0.5 * 0.01, abs=1e-12) and (y, heading) == (5.0, 0.0)
    # A dict; the yaw rate turns the heading by yaw * dt per tick.
    s.step(5, {"speed_mps": 0.0, "steer_rad": 0.0, "yaw_rate_radps": 0.4})
    assert s.posture[2] == pytest.approx(5 * 0.4 * 0.01, abs=1e-12)
    assert s.posture[0] == pytest.approx(2.05, abs=1e-12)
    s.step(1, np.array([0.2, 0.1, 0.0], dtype=np.float32))
    rec = s.recording()
    assert len(rec) == 16
    np.testing.assert_array_equal(rec["cmd.speed_mps"][:10], 0.5)
    np.testing.assert_array_equal(rec["cmd.yaw_rate_radps"][10:15], 0.4)
    assert rec["cmd.steer_rad"][15] == pytest.approx(0.1, rel=1e-7)
    # The behaviours were not evaluated on those ticks.
    assert np.all(np.isnan(rec["gain.move_to_goal"]))
    assert np.all(np.isnan(rec["raw.avoid_obstacle.steer_rad"]))
    # Then the behaviours take over again.
    s.step(1)
    assert s.recording()["gain.move_to_goal"][-1] == 1.0


def test_the_physical_drive_ramps_a_command():
    # 1 m/s^2 for 10 ms ticks: 0.01 m/s more each tick, so 10 ticks toward 0.5 m/s drive
    # 0.01 * 0.01 * (1 + ... + 10) = 5.5 mm (the idealised drive: 50 mm).
    s = sim.Simulation(small())
    s.step(10, (0.5, 0.0))
    assert s.posture[0] == pytest.approx(2.0 + 0.0001 * 55, abs=1e-12)
    rec = s.recording()
    np.testing.assert_allclose(rec["vx_mps"], 0.01 * np.arange(1, 11), atol=1e-12)
    np.testing.assert_array_equal(rec["cmd.speed_mps"], 0.5)
    assert rec.summary["peak_wheel_torque_nm"] < 2.0
    i = sim.Simulation(small_idealised())
    i.step(10, (0.5, 0.0))
    assert i.recording().summary["peak_wheel_torque_nm"] > 50.0


def test_replaying_recorded_commands_gives_the_run_bit_for_bit(goal_scn, goal_rec):
    s = sim.Simulation(goal_scn)
    cmd = np.column_stack([goal_rec["cmd.speed_mps"], goal_rec["cmd.steer_rad"], goal_rec["cmd.yaw_rate_radps"]])
    for i, c in enumerate(cmd):
        s.obstacle_ranges()  # looking between ticks changes nothing
        s.step(1, c)
        assert s.posture == (goal_rec["x_m"][i], goal_rec["y_m"][i], goal_rec["heading_rad"][i])
    assert s.ended == goal_rec.end == "goals_reached"
    np.testing.assert_array_equal(s.recording()["sonar.front_left_m"], goal_rec["sonar.front_left_m"])


def test_obstacle_and_wall_ranges_at_the_current_posture():
    s = sim.Simulation(small())
    # 2 m in front of the wall x = 0, facing it: the front pair's inner edge points at it.
    s.set_posture(2.0, 3.0, math.pi)
    r = s.obstacle_ranges()
    assert r.dtype == np.float64 and r.shape == (6,)
    names = [d["name"] for d in s.scenario.sensor_layout()["obstacle"]]
    assert r[names.index("front_left")] == pytest.approx(2.0, abs=1e-9)
    # Cheap and the same as the state() snapshot (which now shows this reading).
    np.testing.assert_array_equal(r, [d["range_m"] for d in s.state()["obstacle_sonars"]])
    w = s.wall_ranges()
    assert w.shape == (len(s.scenario.sensor_layout()["wall"]),)
    np.testing.assert_array_equal(w, [d["range_m"] for d in s.state()["wall_sonars"]])
    # The next tick records that reading.
    s.step(1, (0.0, 0.0))
    assert s.recording()["sonar.front_left_m"][0] == r[names.index("front_left")]


def test_contact_under_a_command_is_the_cores_collision():
    s = sim.Simulation(small_idealised())
    s.set_posture(8.5, 2.0, 0.0)  # 1.5 m from the wall x = 10
    ticks = 0
    while not s.in_contact:
        s.step(1, (1.0, 0.0))
        ticks += 1
        assert ticks < 200
    assert 115 <= ticks <= 116  # 1.5 m minus the 0.35 m footprint at 1 m/s
    assert s.posture[0] < 10.0 - 0.35  # slid, not through
    events = s.state()["events_since_last_state"]
    assert [e["kind"] for e in events] == ["collision"]
    s.step(3, (1.0, 0.0))
    assert s.in_contact and len(s.state()["events_since_last_state"]) == 0
    s.step(1, (-0.5, 0.0))
    assert not s.in_contact
    # until_contact stops after the first tick in contact, in one call.
    t = sim.Simulation(small_idealised())
    t.set_posture(8.5, 2.0, 0.0)
    assert t.step(500, (1.0, 0.0), until_contact=True) == "running"
    assert t.ticks == ticks and t.in_contact
    rec = s.recording()
    assert t.posture == (rec["x_m"][ticks - 1], rec["y_m"][ticks - 1], rec["heading_rad"][ticks - 1])
    # Without a command too (the behaviours drive).
    u = sim.Simulation(small())
    u.step(50, until_contact=True)
    assert u.ticks == 50 and not u.in_contact


@pytest.mark.parametrize(
    ("command", "field", "words"),
    [
        ((float("nan"), 0.0), "cmd.speed_mps", "finite"),
        ((1.0, 0.0, float("inf")), "cmd.yaw_rate_radps", "finite"),
        ({"speed_mps": 1.0, "steer_rad": float("nan")}, "cmd.steer_rad", "finite"),
        ((1.0,), "command", "1 values"),
        ((1.0, 0.0, 0.0, 0.0), "command", "4 values"),
        ("fast", "command", "a string"),
        (3.0, "command", "float"),
        ((1.0, "left"), "command.steer_rad", "expected a number"),
        ({"speed_mps": 1.0}, "command.steer_rad", "missing"),
        ({"speed_mps": 1.0, "steer_rad": 0.0, "yaw": 0.0}, "command", 'unknown key "yaw"'),
    ],
)
def test_bad_commands_name_the_field(command, field, words):
    s = sim.Simulation(small())
    with pytest.raises(ScenarioError, match=words) as e:
        s.step(1, command)
    assert e.value.field == field
    assert isinstance(e.value, ValueError)
    assert s.ticks == 0 and s.posture == (2.0, 5.0, 0.0)


def test_set_gain_changes_the_recorded_gain_column():
    s = sim.Simulation(small())
    assert s.gains == {"avoid_obstacle": 1.0, "move_to_goal": 1.0}
    s.step(5)
    s.set_gain("avoid_obstacle", 2.5)
    assert s.gains["avoid_obstacle"] == 2.5
    s.step(5)
    g = s.recording()["gain.avoid_obstacle"]
    np.testing.assert_array_equal(g, [1.0] * 5 + [2.5] * 5)
    raw = s.recording()["raw.avoid_obstacle.steer_rad"]
    gained = s.recording()["gained.avoid_obstacle.steer_rad"]
    np.testing.assert_allclose(gained[5:], 2.5 * raw[5:])
    for bad in ("nope", "gain.avoid_obstacle"):
        with pytest.raises(ScenarioError) as e:
            s.set_gain(bad, 1.0)
        assert e.value.field == "gains" and bad in str(e.value)
    with pytest.raises(ScenarioError, match="finite"):
        s.set_gain("avoid_obstacle", float("nan"))


def test_emotions_own_their_gains():
    s = sim.Simulation(sim.Scenario.load(SCENARIOS / "emotions.toml"))
    with pytest.raises(ScenarioError, match="only fixed gains"):
        s.set_gain("move_to_goal", 1.0)
    s.step(10)
    st = s.state()
    assert set(st["emotions"]) == set(s.recording().emotion_names) and st["emotions"]


def test_move_obstacle_and_goal():
    s = sim.Simulation(small())
    s.move_obstacle(1, 8.0, 8.0)
    s.move_goal(0, 7.0, 2.0)
    g = s.world_geometry()
    assert g["obstacles"][1]["center"] == [8.0, 8.0]
    assert g["goals"][0]["at"] == [7.0, 2.0]
    assert small().world_geometry()["obstacles"][1]["center"] == [2.0, 8.0]
    s.step()
    assert s.state()["goal"] == [7.0, 2.0]
    assert s.recording()["goal_distance_m"][-1] == pytest.approx(
        math.hypot(7.0 - s.posture[0], 2.0 - s.posture[1])
    )
    for call, kind in ((s.move_obstacle, "obstacle"), (s.move_goal, "goal")):
        with pytest.raises(ScenarioError) as e:
            call(5, 1.0, 1.0)
        assert e.value.kind == "no_such_object" and e.value.index == 5
        assert e.value.field == f"world.{kind}s[5]"
        with pytest.raises(ScenarioError) as e:
            call(-1, 1.0, 1.0)
        assert e.value.field == "index"
        with pytest.raises(ScenarioError, match="finite"):
            call(0, float("nan"), 1.0)


def test_state_snapshot():
    s = sim.Simulation(small())
    s.step(30)
    st = s.state()
    assert st["t_s"] == pytest.approx(0.3) and st["ticks"] == 30
    assert st["posture"] == s.posture
    assert len(st["steer_angles_rad"]) == 4 and len(st["wheel_speeds_radps"]) == 4
    rec = s.recording()
    assert st["wheel_speeds_radps"][0] == rec["wheel_speed_1_radps"][-1]
    names = [o["name"] for o in st["obstacle_sonars"]]
    assert names == rec.obstacle_sonar_names
    for o in st["obstacle_sonars"]:
        assert o["range_m"] == rec[f"sonar.{o['name']}_m"][-1]
        assert (o["x_m"], o["y_m"]) == pytest.approx(st["posture"][:2])
    left = st["obstacle_sonars"][0]
    assert left["angle_rad"] == pytest.approx(st["posture"][2] + math.radians(38))
    assert [w["name"] for w in st["wall_sonars"]] == ["front", "left", "right"]
    assert st["goal_index"] == 0 and st["goal"] == [8.0, 5.0]
    assert st["gains"] == {"avoid_obstacle": 1.0, "move_to_goal": 1.0}
    assert st["emotions"] == {}
    b = st["behaviors"]["move_to_goal"]
    assert b["raw"]["speed_mps"] == rec["raw.move_to_goal.speed_mps"][-1]
    assert st["behaviors"]["avoid_obstacle"]["raw"]["speed_mps"] is None
    assert st["cmd"]["speed_mps"] == rec["cmd.speed_mps"][-1]
    assert st["events_since_last_state"] == [] and st["ended"] is None
    json.dumps(st, allow_nan=False)  # JSON-ready for the viewer
    # Events are reported once (this run hits the point obstacle at about 6 s).
    s = sim.Simulation(small().with_overrides({"duration_s": 10.0}))
    s.run()
    first = s.state()["events_since_last_state"]
    assert [e["kind"] for e in first] == [e["kind"] for e in s.recording().events] and first
    assert s.state()["events_since_last_state"] == []


def test_record_false_keeps_no_rows():
    s = sim.Simulation(small(), record=False)
    s.step(50)
    assert len(s.recording()) == 0 and s.ticks == 50
    st = s.state()
    # The last tick's responses come from the control stack, not the (empty) recording.
    b = st["behaviors"]["move_to_goal"]
    assert b["raw"]["speed_mps"] > 0 and b["gained"] == b["raw"]  # gain 1
    assert st["behaviors"]["avoid_obstacle"]["raw"]["speed_mps"] is None
    assert st["cmd"]["speed_mps"] > 0
    # It matches what a recording run shows at the same tick.
    r = sim.Simulation(small())
    r.step(50)
    assert r.state()["behaviors"] == st["behaviors"]
    s.reset()
    assert s.state()["behaviors"]["move_to_goal"] == {"raw": None, "gained": None}


def test_a_steering_the_drive_cannot_follow_is_refused_before_the_run():
    # A differential drive cannot follow the sideways twists of the body-twist steering. That
    # used to stop the run at its first tick with a SimulationError; the scenario is now
    # refused when it is built, naming `steering` and the strategy to use, and without
    # `steering` a differential drive gets `turn_toward` and runs.
    d = small().to_dict()
    d["robot"]["drive"] = {"kind": "differential"}
    d["world"]["goals"] = [{"at_m": [8.0, 8.0], "reach_radius_m": 0.5}]
    d["world"]["obstacles"] = []
    d["behaviors"] = [{"type": "move_to_goal"}]
    d["duration_s"] = 30.0
    rec = sim.run(sim.Scenario.from_dict(d))
    assert rec.summary["goals_reached"] == 1 and rec.summary["collisions"] == 0
    np.testing.assert_array_equal(rec["vy_mps"], 0.0)
    d["steering"] = "body_twist"
    for attempt in (
        lambda: sim.run(sim.Scenario.from_dict(d)),
        lambda: sim.Simulation(sim.Scenario.from_dict(d)),
        lambda: sim.run_batch([small(), sim.Scenario.from_dict(d)]),
    ):
        with pytest.raises(ScenarioError) as e:
            attempt()
        assert e.value.field == "steering", e.value
        assert "turn_toward" in str(e.value) and "differential" in str(e.value)
        assert not isinstance(e.value, SimulationError)


def test_exceptions_exported():
    assert braitenberg.ScenarioError is ScenarioError is sim.ScenarioError
    assert braitenberg.SimulationError is SimulationError is sim.SimulationError
    assert issubclass(ScenarioError, BraitenbergError) and issubclass(ScenarioError, ValueError)
    assert issubclass(SimulationError, BraitenbergError) and not issubclass(SimulationError, ValueError)
    for cls in (ScenarioError, SimulationError):
        assert cls.__module__ == "braitenberg" and cls.__doc__
    with pytest.raises(TypeError):
        sim.run("scenarios/goal_loop.toml")  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        sim.Simulation(None)  # type: ignore[arg-type]


def test_public_names_have_docstrings():
    for name in sim.__all__:
        obj = getattr(sim, name)
        assert obj.__doc__, name
        if not isinstance(obj, type) or issubclass(obj, BaseException):
            continue
        for attr, member in vars(obj).items():
            if attr.startswith("_") or not (callable(member) or isinstance(member, (property, classmethod))):
                continue
            assert getattr(member, "__doc__", None), f"{name}.{attr}"


def test_errors_pickle_with_their_attributes():
    # Executors (processes, Dask) send a failed task's exception back pickled.
    with pytest.raises(ScenarioError) as e:
        small().with_overrides({"gains.avoid": 1.0})
    back = pickle.loads(pickle.dumps(e.value))
    assert type(back) is ScenarioError
    assert (back.kind, back.field, str(back)) == (e.value.kind, e.value.field, str(e.value))


def test_the_thesis_chassis_can_be_changed_in_the_scenario():
    # Section 5.1.2: the robot parameters are inputs. A steer-rate limit on every wheel
    # bounds each recorded wheel-angle step; a misspelt chassis key is a ScenarioError that
    # names it.
    from braitenberg import robot

    chassis = robot.Chassis.thesis().to_dict()
    for w in chassis["wheels"]:
        w["steer"] = {"max_rate_radps": 2.0}
    d = small().to_dict()
    d["robot"]["drive"] = {"kind": "four_wheel_steer", "chassis": chassis}
    rec = sim.run(sim.Scenario.from_dict(d))
    dt = d["dt_s"]
    for i in range(1, 5):
        step = np.abs(np.diff(rec[f"steer_angle_{i}_rad"]))
        assert step.max() <= 2.0 * dt + 1e-12, (i, step.max())
    free = sim.run(small_idealised())
    assert np.abs(np.diff(free["steer_angle_1_rad"])).max() > 4.0 * dt
    # The shorthand for every wheel gives the same run.
    d2 = small().to_dict()
    d2["robot"]["drive"] = {"kind": "four_wheel_steer", "max_steer_rate_radps": 2.0}
    short = sim.run(sim.Scenario.from_dict(d2))
    for name in ("x_m", "y_m", "heading_rad", "steer_angle_3_rad"):
        np.testing.assert_array_equal(short[name], rec[name])
    d2["robot"]["drive"]["max_steer_rate_radps"] = -1.0
    with pytest.raises(ScenarioError) as e:
        sim.run(sim.Scenario.from_dict(d2))
    assert e.value.field == "robot.drive.max_steer_rate_radps", e.value
    chassis["wheels"][0]["radius"] = 0.3
    with pytest.raises(ScenarioError) as e:
        sim.Scenario.from_dict(d)
    assert e.value.field == "robot.drive.chassis.wheels[0].radius", e.value


def test_the_classes_are_the_native_ones_subclassed():
    # One declaration of each class's methods (python/src/sim.rs); the constructors return
    # the class they are called on.
    from braitenberg import _native

    s = small()
    assert type(s) is sim.Scenario and isinstance(s, _native.Scenario)
    for made in (sim.Scenario.load(SCENARIOS / "goal_loop.toml"), sim.Scenario.from_dict(s.to_dict()),
                 s.with_overrides({"seed": 2}), sim.Scenario.builtin("avoid_gain"),
                 pickle.loads(pickle.dumps(s)), sim.Scenario(s), copy.deepcopy(s)):
        assert type(made) is sim.Scenario, made
    assert sim.Scenario(s) == s and sim.Scenario(s) is not s
    assert hash(sim.Scenario.from_str(s.to_string("json"), "json")) == hash(s)
    assert s != s.with_overrides({"seed": 2}) and s != "small"
    with pytest.raises(TypeError, match="make one with Scenario.load"):
        sim.Scenario("scenarios/goal_loop.toml")  # type: ignore[arg-type]
    native = _native.Scenario.from_str(SMALL)
    assert type(native) is _native.Scenario and native == s
    assert type(native.with_overrides({"seed": 2})) is _native.Scenario
    t = sim.Simulation(s)
    assert t.scenario is s and isinstance(t, _native.Simulation)
    assert t.gains == {"avoid_obstacle": 1.0, "move_to_goal": 1.0}
    # A simulation of a native scenario still records a sim.Scenario.
    u = sim.Simulation(native)
    u.step(3)
    assert type(u.recording().scenario) is sim.Scenario and u.recording().scenario == s
    assert sim.Simulation.step.__doc__ == _native.Simulation.step.__doc__


def test_from_dict_refuses_what_is_not_a_mapping():
    for bad in ([1, 2], "goal_loop.toml", None):
        with pytest.raises(TypeError, match="takes a mapping .* not ") as e:
            sim.Scenario.from_dict(bad)  # type: ignore[arg-type]
        assert "Scenario.load" in str(e.value)


def test_stepping_ends_at_the_time_limit():
    # `while s.step(137) == "running"` used to run forever past the scenario's duration.
    s = sim.Simulation(small_idealised())
    calls = 0
    while s.step(137) == "running":
        calls += 1
        assert calls < 10
    assert s.ended == "time_limit" and s.ticks == 500  # 5 s at 10 ms
    assert s.step(10) == "ended" and s.ticks == 500


def test_a_run_too_long_to_hold_is_a_scenario_error_not_an_abort():
    d = small().to_dict()
    for key, value, field in (("duration_s", 1e9, "duration_s"), ("dt_s", 5e-324, "duration_s"),
                              ("dt_s", 1.2, "dt_s")):
        bad = dict(d, **{key: value})
        with pytest.raises(ScenarioError) as e:
            sim.run(sim.Scenario.from_dict(bad))
        assert e.value.field == field, e.value


def test_a_damaged_recording_file_is_a_clear_value_error(tmp_path, goal_rec):
    import zipfile

    good = tmp_path / "run.npz"
    goal_rec.save(good)
    data = good.read_bytes()
    truncated = tmp_path / "truncated.npz"
    truncated.write_bytes(data[: len(data) // 2])
    missing = tmp_path / "missing.npz"
    with zipfile.ZipFile(good) as z, zipfile.ZipFile(missing, "w") as out:
        for name in z.namelist():
            if not name.startswith("signal:x_m"):
                out.writestr(name, z.read(name))
    for path, what in ((truncated, "BadZipFile"), (missing, "signal:x_m")):
        with pytest.raises(ValueError, match="not a readable braitenberg recording") as e:
            sim.Recording.load(path)
        assert str(path) in str(e.value) and what in str(e.value)
    assert len(sim.Recording.load(good)) == len(goal_rec)
