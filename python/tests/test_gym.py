"""The Gymnasium navigation environment (braitenberg.gym)."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

from gymnasium.utils.env_checker import check_env  # noqa: E402

from braitenberg import gym as bgym  # noqa: E402
from braitenberg import sim  # noqa: E402
from braitenberg.robot import wrap_angle  # noqa: E402

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def goal_seeker(env: bgym.NavigateEnv, info: dict) -> np.ndarray:
    """Full speed, steer at the goal's bearing (clipped to the steer limit)."""
    return env.action_for(env.max_speed_mps, info["goal_bearing_rad"])


def rollout(env, seed, actions):
    """Observations, rewards and flags of an episode under a fixed action list."""
    obs, info = env.reset(seed=seed)
    observations, rewards, flags = [obs], [], []
    for a in actions:
        obs, r, term, trunc, info = env.step(a)
        observations.append(obs)
        rewards.append(r)
        flags.append((term, trunc))
        if term or trunc:
            break
    return np.array(observations), np.array(rewards), flags


@pytest.mark.parametrize(
    "kwargs",
    [
        {},
        {"normalize_observation": False},
        {"scenario": str(SCENARIOS / "goal_around_obstacle.toml")},
        {
            "sensors": {"fan": {"count": 16, "spread_deg": 180, "beam_width_deg": 0, "rays_per_beam": 1}},
            "obstacles": 10,
            "arena_m": (20.0, 20.0),
        },
    ],
    ids=["default", "metres", "scenario_file", "16_rays"],
)
def test_registered_and_passes_the_checker_without_warnings(kwargs):
    env = gymnasium.make(bgym.ENV_ID, **kwargs)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # any checker warning fails the test
        check_env(env.unwrapped)
    env.close()
    if kwargs:
        return
    rendered = gymnasium.make(bgym.ENV_ID, render_mode="rgb_array", obstacles=3)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(rendered.unwrapped)
    rendered.close()


@pytest.mark.parametrize("normalize", [True, False])
def test_spaces_shapes_dtypes_and_bounds(normalize):
    env = bgym.NavigateEnv(obstacles=6, normalize_observation=normalize)
    n = len(env.sonar_names)
    assert env.sonar_names == ("left", "mid_left", "front_left", "front_right", "mid_right", "right")
    assert env.observation_space.shape == (n + 2,)
    assert env.observation_space.dtype == np.float32
    assert env.action_space.shape == (2,)
    assert env.metadata["render_fps"] == pytest.approx(10.0)  # one frame per 0.1 s step
    assert env.action_space.dtype == np.float32
    np.testing.assert_array_equal(env.action_space.low, [0.0, -1.0])
    np.testing.assert_array_equal(env.action_space.high, [1.0, 1.0])
    diagonal = math.hypot(10.0, 10.0)
    if normalize:
        np.testing.assert_array_equal(env.observation_space.low, [0.0] * n + [-1.0, 0.0])
        np.testing.assert_array_equal(env.observation_space.high, [1.0] * n + [1.0, 1.0])
    else:
        np.testing.assert_allclose(env.observation_space.high, [10.0] * n + [math.pi, diagonal], rtol=1e-6)
        np.testing.assert_allclose(env.observation_space.low, [0.0] * n + [-math.pi, 0.0], rtol=1e-6)
    env.action_space.seed(0)
    obs, info = env.reset(seed=4)
    for _ in range(40):
        assert obs.dtype == np.float32 and obs.shape == (n + 2,)
        assert obs in env.observation_space
        # The last two entries are the goal's bearing and distance, as in info.
        scale_b, scale_d = (math.pi, diagonal) if normalize else (1.0, 1.0)
        assert obs[-2] * scale_b == pytest.approx(info["goal_bearing_rad"], abs=1e-5)
        assert obs[-1] * scale_d == pytest.approx(info["goal_distance_m"], abs=1e-4)
        obs, _, term, trunc, info = env.step(env.action_space.sample())
        if term or trunc:
            obs, info = env.reset()
    # The sonars read the wall at known distances: robot at (2, 5) facing -x, the wall x = 0
    # 2 m ahead; a 16-degree cone's nearest ray is its inner edge, at 0, 15 and 30 degrees
    # off the heading for the central, middle and outer pairs.
    obs, _ = env.reset(seed=1, options={"start": (2.0, 5.0, math.pi), "goal": (8.0, 5.0)})
    ranges = obs[:n] * (10.0 if normalize else 1.0)
    expected = [2.0 / math.cos(math.radians(a)) for a in (30, 15, 0, 0, 15, 30)]
    np.testing.assert_allclose(ranges, expected, rtol=1e-5)
    # The goal is straight behind, 6 m away.
    assert abs(obs[-2]) * (1.0 if normalize else 1.0 / math.pi) == pytest.approx(1.0, rel=1e-6)
    assert obs[-1] * (diagonal if normalize else 1.0) == pytest.approx(6.0, rel=1e-5)


def test_scripted_policy_reaches_the_goal_and_gets_the_bonus():
    env = bgym.NavigateEnv(obstacles=0, goal_bonus=25.0)
    obs, info = env.reset(seed=3, options={"start": (2.0, 2.0, math.radians(-120)), "goal": (8.0, 7.5)})
    start_distance = info["goal_distance_m"]
    total, rewards = 0.0, []
    for _ in range(400):
        obs, r, term, trunc, info = env.step(goal_seeker(env, info))
        rewards.append(r)
        total += r
        if term or trunc:
            break
    assert term and not trunc
    assert info["goal_reached"] and not info["collision"]
    assert info["goal_distance_m"] <= 0.5
    # The bonus comes on the last step; the rest is the progress (start distance minus the
    # final distance, 1 per metre).
    assert rewards[-1] > 25.0
    assert total == pytest.approx(25.0 + start_distance - info["goal_distance_m"], abs=1e-6)
    assert all(r < 1.0 for r in rewards[:-1])  # at most 1 m/s * 0.1 s of progress a step
    with pytest.raises(RuntimeError, match="reset"):
        env.step(env.action_space.sample())


def test_driving_into_a_wall_terminates_with_the_penalty():
    env = bgym.NavigateEnv(obstacles=0, collision_penalty=7.0)
    # Facing the wall x = 10 from 1.5 m away, the goal behind: straight ahead at full speed.
    obs, info = env.reset(seed=0, options={"start": (8.5, 5.0, 0.0), "goal": (2.0, 5.0)})
    steps = 0
    while True:
        obs, r, term, trunc, info = env.step(np.array([1.0, 0.0], dtype=np.float32))
        steps += 1
        if term or trunc:
            break
    assert term and not trunc and info["collision"] and not info["goal_reached"]
    # 1.5 m minus the 0.35 m footprint: the physical drive ramps up at 1 m/s^2 to 1 m/s
    # (0.5 m in 1 s), then drives the last 0.65 m in 0.65 s: contact after 1.65 s (17 steps).
    assert 16 <= steps <= 17
    assert info["x_m"] < 10.0 - 0.35 and info["x_m"] > 9.5
    # Moving away from the goal costs the distance driven this step (at most 0.1 m), the
    # contact the penalty.
    assert -7.0 - 0.11 < r < -7.0


def test_the_simulator_drives_senses_and_keeps_time():
    """Each environment step is frame_skip ticks of the simulator driven by the action's
    command (no extra sensing tick); the observation is its reading at the posture reached."""
    env = bgym.NavigateEnv(obstacles=3, frame_skip=10, turn_rate_per_s=0.5)
    obs, info = env.reset(seed=5)
    turned = []
    heading = info["heading_rad"]
    for k in range(1, 9):
        obs, _, term, trunc, info = env.step(np.array([0.5, 0.4], dtype=np.float32))
        assert not (term or trunc)
        turned.append(wrap_angle(info["heading_rad"] - heading))
        heading = info["heading_rad"]
        s = env._sim_
        assert s.ticks == 10 * k and info["t_s"] == pytest.approx(0.1 * k)
        assert (info["x_m"], info["y_m"]) == s.posture[:2]
        np.testing.assert_allclose(obs[:6], np.clip(s.obstacle_ranges() / 10.0, 0.0, 1.0), rtol=1e-6)
        rec_cmd = s.state()["cmd"]
        assert rec_cmd["speed_mps"] == pytest.approx(0.5)
        assert rec_cmd["steer_rad"] == pytest.approx(0.4 * math.pi / 2, rel=1e-6)
        assert rec_cmd["yaw_rate_radps"] == pytest.approx(0.5 * 0.4 * math.pi / 2, rel=1e-6)
    # The physical drive ramps the yaw rate (3 rad/s^2) and turns the wheels at 3 rad/s, so the
    # first steps turn less; from the fourth step on the heading turns at the commanded yaw
    # rate, 0.1 s a step, and by the sixth the body moves at the commanded speed and steer.
    yaw = 0.5 * 0.4 * math.pi / 2
    assert all(0.0 < t < yaw * 0.1 for t in turned[:3]), turned
    np.testing.assert_allclose(turned[3:], yaw * 0.1, atol=1e-9)
    vx, vy, w = env._sim_.state()["twist"]
    assert (vx, vy, w) == pytest.approx((0.5 * math.cos(0.4 * math.pi / 2),
                                         0.5 * math.sin(0.4 * math.pi / 2), yaw), abs=1e-7)


def test_same_seed_same_trajectory_and_different_seed_different_world():
    env_a = bgym.NavigateEnv(obstacles=6)
    env_b = bgym.NavigateEnv(obstacles=6)
    rng = np.random.default_rng(0)
    actions = rng.uniform([0.0, -1.0], [1.0, 1.0], (60, 2)).astype(np.float32)
    oa, ra, fa = rollout(env_a, 11, actions)
    ob, rb, fb = rollout(env_b, 11, actions)
    np.testing.assert_array_equal(oa, ob)
    np.testing.assert_array_equal(ra, rb)
    assert fa == fb
    # The same env, reset again with the seed, repeats it too.
    oc, rc, _ = rollout(env_a, 11, actions)
    np.testing.assert_array_equal(oa, oc)
    od, _, _ = rollout(env_a, 12, actions)
    assert not np.array_equal(oa[0], od[0])


def test_random_worlds_keep_start_and_goal_clear():
    env = bgym.NavigateEnv(obstacles=8, arena_m=(12.0, 9.0), min_goal_distance_m=5.0)
    for seed in range(15):
        _, info = env.reset(seed=seed)
        g = env._geometry
        assert len(g["obstacles"]) == 8
        assert info["goal_distance_m"] >= 5.0
        for o in g["obstacles"]:
            c, r = o["center"], o["radius"]
            assert 0.2 <= r <= 0.6
            assert math.hypot(c[0] - info["x_m"], c[1] - info["y_m"]) >= r + 0.35 + 0.3 - 1e-9
            assert math.hypot(c[0] - info["goal_x_m"], c[1] - info["goal_y_m"]) >= r + 0.5
            assert r <= c[0] <= 12.0 - r and r <= c[1] <= 9.0 - r  # inside the arena
        corners = {tuple(p) for wall in g["walls"] for p in wall}
        assert corners == {(0.0, 0.0), (12.0, 0.0), (12.0, 9.0), (0.0, 9.0)}


def test_fixed_scenario_file(tmp_path):
    text = """
name = "corridor"
dt_s = 0.02
duration_s = 3.0
[world]
arena = { width_m = 12.0, height_m = 4.0 }
obstacles = [{ kind = "circle", center_m = [6.0, 3.2], radius_m = 0.4 }]
goals = [{ at_m = [10.0, 2.0], reach_radius_m = 0.4 }]
[robot]
start = { x_m = 1.0, y_m = 2.0 }
[sensors]
obstacle = "wide_front"
[[behaviors]]
type = "move_to_goal"
[coordinator]
type = "adder"
limits = { max_speed_mps = 0.5 }
"""
    path = tmp_path / "corridor.toml"
    path.write_text(text)
    env = bgym.NavigateEnv(path, frame_skip=5)
    assert env.max_speed_mps == 0.5 and env.dt_s == 0.02 and env.max_episode_s == 3.0
    assert env.command([1.0, 0.5]) == pytest.approx((0.5, math.pi / 4))
    obs, info = env.reset(seed=0)
    assert (info["x_m"], info["y_m"], info["goal_x_m"]) == (1.0, 2.0, 10.0)
    steps, term, trunc = 0, False, False
    while not (term or trunc):
        obs, r, term, trunc, info = env.step(goal_seeker(env, info))
        steps += 1
    # 0.5 m/s for 3 s, after the physical drive's 1 m/s^2 ramp (0.02 m/s more each 20 ms
    # tick for 25 ticks: 0.13 m), then 2.5 s at 0.5 m/s; the time limit truncates after
    # 3 s / 0.1 s.
    assert trunc and not term and steps == 30
    assert info["x_m"] == pytest.approx(1.0 + 0.13 + 0.5 * 2.5, abs=1e-9)
    # Same scenario object, same result.
    env2 = bgym.NavigateEnv(sim.Scenario.load(str(path)), frame_skip=5)
    o2, _ = env2.reset(seed=0)
    np.testing.assert_array_equal(o2, env.reset(seed=0)[0])


def test_render_frame():
    env = bgym.NavigateEnv(obstacles=4, render_mode="rgb_array", render_size_px=200)
    env.reset(seed=2)
    a = env.render()
    assert a.dtype == np.uint8 and a.shape == (200, 200, 3)
    for _ in range(10):
        env.step(np.array([1.0, 0.3], dtype=np.float32))
    b = env.render()
    assert b.shape == a.shape and np.count_nonzero(np.any(a != b, axis=2)) > 50
    assert a.std() > 10  # not a blank frame
    env.close()
    env.close()
    assert bgym.NavigateEnv(obstacles=0).render() is None


def test_bad_input_is_refused_with_clear_errors():
    with pytest.raises(ValueError, match="render_mode: 'ansi' is not supported; use None, 'rgb_array' or 'human'"):
        bgym.NavigateEnv(render_mode="ansi")
    with pytest.raises(ValueError, match="frame_skip"):
        bgym.NavigateEnv(frame_skip=0)
    with pytest.raises(ValueError, match="arena_m"):
        bgym.NavigateEnv(arena_m=(10.0, -1.0))
    with pytest.raises(ValueError, match="obstacle_radius_m"):
        bgym.NavigateEnv(obstacle_radius_m=(0.5, 0.2))
    env = bgym.NavigateEnv(obstacles=40, arena_m=(3.0, 3.0), obstacle_radius_m=(0.5, 0.6), min_goal_distance_m=1.0)
    with pytest.raises(ValueError, match="cannot place 40 obstacles"):
        env.reset(seed=0)
    env = bgym.NavigateEnv(obstacles=0)
    with pytest.raises(RuntimeError, match="reset"):
        env.step([0.5, 0.0])
    env.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        env.step([math.nan, 0.0])
    with pytest.raises(ValueError, match="shape"):
        env.step([0.5, 0.0, 1.0])
    with pytest.raises(ValueError, match="unknown key"):
        env.reset(options={"begin": (1, 1, 0)})
    with pytest.raises(ValueError, match="start"):
        env.reset(options={"start": (1.0, 1.0)})
    # Out-of-range actions are clipped to the robot's limits.
    assert env.command([3.0, -7.0]) == (1.0, -math.pi / 2)
    np.testing.assert_allclose(env.action_for(0.25, 0.5), [0.25, 0.5 / (math.pi / 2)], rtol=1e-6)


def test_human_render_mode_shows_every_frame_at_render_fps(monkeypatch):
    plt = pytest.importorskip("matplotlib.pyplot")
    pauses: list[float] = []
    monkeypatch.setattr(bgym, "_backend_has_windows", lambda: True)  # as on a desktop
    monkeypatch.setattr(plt, "pause", pauses.append)
    monkeypatch.setattr(plt, "show", lambda *a, **k: None)
    human = gymnasium.make(bgym.ENV_ID, render_mode="human", obstacles=3, render_size_px=120)
    frames = bgym.NavigateEnv(render_mode="rgb_array", obstacles=3, render_size_px=120)
    assert "human" in human.metadata["render_modes"]
    human.reset(seed=4)
    frames.reset(seed=4)
    assert pauses == [pytest.approx(0.1)]  # one frame per 0.1 s step (10 ticks of 0.01 s)
    window = human.unwrapped._window[0]
    image = window.axes[0].images[0]
    np.testing.assert_array_equal(image.get_array(), frames.render())
    for _ in range(3):
        human.step(np.array([1.0, 0.2], dtype=np.float32))
        frames.step(np.array([1.0, 0.2], dtype=np.float32))
    assert len(pauses) == 4
    np.testing.assert_array_equal(image.get_array(), frames.render())
    assert human.render() is None and len(pauses) == 5
    human.close()
    assert not plt.fignum_exists(window.number)
    human.close()
    frames.close()


def test_human_render_mode_without_windows_draws_quietly(monkeypatch):
    plt = pytest.importorskip("matplotlib.pyplot")
    import matplotlib

    monkeypatch.setattr(matplotlib, "get_backend", lambda: "agg")  # headless
    assert not bgym._backend_has_windows()
    monkeypatch.setattr(plt, "pause", lambda interval: pytest.fail("paused without a window"))
    env = bgym.NavigateEnv(render_mode="human", obstacles=2, render_size_px=64)
    env.reset(seed=0)  # no warning: warnings are errors here
    env.step([0.5, 0.0])
    assert env.render() is None
    frame = env._window[0].axes[0].images[0].get_array()
    assert frame.shape == (64, 64, 3) and frame.std() > 10
    env.close()
    monkeypatch.setattr(matplotlib, "get_backend", lambda: "TkAgg")
    assert bgym._backend_has_windows()


def _fresh(code: str, **env: str) -> "subprocess.CompletedProcess[str]":
    import os
    import subprocess
    import sys

    return subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        timeout=120,
        env={**os.environ, **env},
    )


def test_make_needs_no_import_of_braitenberg():
    """In a fresh interpreter, ``gymnasium.make`` of the bare id works with nothing of
    braitenberg imported: the installed start-up line registered it when gymnasium was
    imported (``make python-build`` installs the line into the development venv as a wheel
    does). The module-qualified id works too."""
    code = (
        "import sys, gymnasium\n"
        "assert 'braitenberg' not in sys.modules\n"
        "env = gymnasium.make('braitenberg/Navigate-v0', obstacles=2)\n"
        "obs, info = env.reset(seed=1)\n"
        "print(type(env.unwrapped).__name__, obs.dtype, obs.shape)\n"
        "env = gymnasium.make('braitenberg.gym:braitenberg/Navigate-v0', obstacles=2)\n"
        "print(env.spec.id)\n"
    )
    out = _fresh(code)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split("\n")[:2] == ["NavigateEnv float32 (8,)", bgym.ENV_ID]
    assert "Overriding environment" not in out.stderr, out.stderr


def test_the_start_up_hook_is_what_registers_and_imports_nothing():
    import _braitenberg_gym

    assert _braitenberg_gym.ENVIRONMENTS == {bgym.ENV_ID: "braitenberg.gym:NavigateEnv"}
    # Without the hook the bare id is unknown until braitenberg.gym is imported.
    out = _fresh(
        "import gymnasium\n"
        "try:\n"
        "    gymnasium.make('braitenberg/Navigate-v0')\n"
        "except gymnasium.error.NamespaceNotFound as e:\n"
        "    print('not found')\n",
        BRAITENBERG_NO_GYM_HOOK="1",
    )
    assert out.returncode == 0 and out.stdout.strip() == "not found", out.stdout + out.stderr
    # Start-up imports nothing: neither gymnasium nor numpy nor braitenberg.
    out = _fresh("import sys; print(sorted(m for m in ('gymnasium', 'numpy', 'braitenberg') if m in sys.modules))")
    assert out.returncode == 0 and out.stdout.strip() == "[]", out.stdout + out.stderr
    # Gymnasium keeps its own loader once imported.
    out = _fresh("import gymnasium; print(type(gymnasium.__spec__.loader).__name__, type(gymnasium.__loader__).__name__)")
    assert out.stdout.split() == ["SourceFileLoader", "SourceFileLoader"], out.stdout + out.stderr


def test_a_failed_registration_is_a_warning_not_a_failed_import():
    code = (
        "import warnings, _braitenberg_gym\n"
        "_braitenberg_gym.ENVIRONMENTS['not an id!'] = 'nowhere:Nothing'\n"
        "with warnings.catch_warnings(record=True) as caught:\n"
        "    warnings.simplefilter('always')\n"
        "    import gymnasium\n"
        "print(gymnasium.__name__, [str(w.message).split('(')[0] for w in caught])\n"
    )
    out = _fresh(code)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == (
        "gymnasium ['braitenberg could not register its Gymnasium environments ']"
    ), out.stdout


def test_missing_gymnasium_is_a_clear_import_error():
    import subprocess
    import sys

    code = (
        "import sys; sys.modules['gymnasium'] = None\n"
        "import braitenberg\n"  # the package itself never needs gymnasium
        "try:\n"
        "    import braitenberg.gym\n"
        "except ImportError as e:\n"
        "    print(e)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True)
    assert "braitenberg.gym needs the gymnasium package" in out.stdout
    assert "pip install" in out.stdout


def test_replaying_the_simulators_commands_gives_its_run():
    """The environment drives and senses like the simulator: the coordinated commands of a
    Rust run (fuzzy avoid + move to goal, the adder with head-on), replayed as actions one
    tick per step, give the same postures, sonar readings and goal tick."""
    scn = sim.Scenario.load(SCENARIOS / "goal_around_obstacle.toml").with_overrides(
        {"coordinator.head_on_gain_per_s": 1.0}
    )
    rec = sim.run(scn)
    assert rec.end == "goals_reached"
    env = bgym.NavigateEnv(scn, frame_skip=1, turn_rate_per_s=1.0)
    obs, info = env.reset(seed=0)
    speed, steer = rec["cmd.speed_mps"], rec["cmd.steer_rad"]
    sonars = np.column_stack([rec[f"sonar.{n}_m"] for n in env.sonar_names])
    for i in range(len(rec)):
        # The reading the simulator's behaviours saw at tick i is the one the agent sees.
        np.testing.assert_allclose(obs[:6] * 10.0, sonars[i], rtol=1e-6, atol=1e-6)
        action = np.array([speed[i] / env.max_speed_mps, steer[i] / env.steer_limit_rad])
        obs, _, term, trunc, info = env.step(action)
        assert info["x_m"] == pytest.approx(rec["x_m"][i], abs=1e-9)
        assert info["y_m"] == pytest.approx(rec["y_m"][i], abs=1e-9)
        assert wrap_angle(info["heading_rad"] - rec["heading_rad"][i]) == pytest.approx(0.0, abs=1e-9)
        if term or trunc:
            break
    assert i == len(rec) - 1 and term and info["goal_reached"]
