"""A Gymnasium environment: drive the thesis robot to a goal without touching anything.

``NavigateEnv`` (registered as ``"braitenberg/Navigate-v0"`` when this module is imported)
puts the 4-wheel-steered robot of chapter 4 in a walled arena with obstacles and a goal.
The agent plays the part of the behaviours and the coordinator: every step it sets the
speed and the steer (the direction of travel in the body frame) that the adder would send to
the drive.

- **Observation** (``float32``): the range of every sonar of the obstacle ring (the
  scenario's, by default the thesis's six front sonars), then the goal's bearing and its
  distance. Normalised by default: ranges divided by each sonar's ``max_range_m`` (in
  ``[0, 1]``), bearing divided by pi (in ``[-1, 1]``, counter-clockwise positive), distance
  divided by the diagonal of the world's bounds (the arena's for random worlds; in
  ``[0, 1]``). With ``normalize_observation=False`` the
  same entries are in metres and radians and the Box has those bounds.
- **Action** (``float32``): ``[speed, steer]`` as fractions of the robot's limits (Gymnasium's
  checker asks for normalised Box actions): ``speed`` in ``[0, 1]`` (``[-1, 1]`` when the
  limits allow reversing) scales ``[min_speed_mps, max_speed_mps]``, ``steer`` in ``[-1, 1]``
  scales ``steer_limit_rad``. Values outside the Box are clipped; NaN or a wrong shape is a
  ``ValueError``. :meth:`NavigateEnv.command` converts an action to m/s and rad and
  :meth:`NavigateEnv.action_for` back. The body twist driven is
  ``(v cos steer, v sin steer, turn_rate_per_s * steer)``: the thesis adder's translation with
  its built-in head-on turn.
- **Reward**: ``progress_reward_per_m`` times the metres gained towards the goal this step,
  minus ``step_penalty``; ``+ goal_bonus`` and termination when the robot is within the goal's
  reach radius; ``- collision_penalty`` and termination when its footprint touches a wall or
  an obstacle; truncation at ``max_episode_s``.
- **Worlds**: without ``scenario``, every ``reset`` draws a new world from the episode's seed
  (start posture, goal, ``obstacles`` circles in an arena of ``arena_m``); with a scenario
  (a path, text via :class:`braitenberg.sim.Scenario`, or a ``Scenario``), its world, start,
  first goal, obstacle ring, footprint, tick, time limit and coordinator limits are used as
  they are. ``reset(options={"start": (x, y, heading), "goal": (x, y)})`` places either by
  hand. The same seed and actions give bit-identical episodes.
- **Rendering**: ``render_mode="rgb_array"`` draws the world, the sonar rays, the goal and
  the trail with matplotlib's Agg canvas and :meth:`NavigateEnv.render` returns the frame;
  ``render_mode="human"`` shows the same frame in a matplotlib window, updated by every
  ``reset`` and ``step`` at ``metadata["render_fps"]`` (one frame per step of simulated time;
  a backend without windows, such as Agg on a headless machine, only draws into the pyplot
  figure). matplotlib is needed only for rendering.

Physics and sensing are the simulator's: every tick of ``dt_s`` is one
:meth:`braitenberg.sim.Simulation.step` with the action's command in place of the behaviours
(the core's steering, 4-wheel-steer kinematics and wheel limits, collision and goal checks).
Contact is the core's: the first tick whose footprint touches a wall or an obstacle ends the
episode (the simulator slides the robot along the contact, so it stays outside); the goal is
reached when the core's goal check says so. The observation's ranges are
:meth:`braitenberg.sim.Simulation.obstacle_ranges` at the posture reached, the reading the next
tick uses. This module only converts actions to commands and computes the reward.

Gymnasium 1.0 removed the entry-point plugins through which a package could register its
environments when Gymnasium is imported. The installed package registers the id all the same:
its ``braitenberg_gym.pth`` start-up line puts a finder on ``sys.meta_path`` (top-level module
``_braitenberg_gym``, which imports nothing else) that registers the ids the moment Gymnasium
is imported, so no import of this module is needed. Importing this module registers them too
(for a checkout on ``PYTHONPATH``, where the ``.pth`` line does not run), and
``gymnasium.make("braitenberg.gym:braitenberg/Navigate-v0")`` imports it itself.

Example::

    import gymnasium

    env = gymnasium.make("braitenberg/Navigate-v0", obstacles=4)
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

try:
    import gymnasium
    from gymnasium import spaces
except ImportError as _error:  # pragma: no cover - exercised only without gymnasium
    raise ImportError(
        "braitenberg.gym needs the gymnasium package (>= 1.0), which is not installed: "
        "pip install 'braitenberg[gym]' (or 'gymnasium>=1.0'). "
        "The rest of braitenberg works without it."
    ) from _error

import _braitenberg_gym
from braitenberg import sim as _sim
from braitenberg.robot import wrap_angle

__all__ = ["ENV_ID", "NavigateEnv"]

#: The id under which :class:`NavigateEnv` is registered with Gymnasium.
ENV_ID = "braitenberg/Navigate-v0"

# A scenario needs a behaviour; the environment's simulations never evaluate it (every tick
# is driven by the agent's command), and its gain is 0 all the same.
_IDLE = "idle"


def _finite_positive(name: str, value: float) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name}: expected a number, got {type(value).__name__}") from None
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"{name}: must be finite and > 0 (got {value!r})")
    return v


def _finite_non_negative(name: str, value: float) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name}: expected a number, got {type(value).__name__}") from None
    if not (math.isfinite(v) and v >= 0.0):
        raise ValueError(f"{name}: must be finite and >= 0 (got {value!r})")
    return v


def _point(name: str, value: Any, length: int) -> tuple[float, ...]:
    """A tuple of ``length`` finite floats, or a ValueError naming ``name``."""
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected {length} numbers, got {value!r}") from None
    if arr.shape != (length,):
        raise ValueError(f"{name}: expected {length} numbers, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: every value must be finite (got {arr.tolist()})")
    return tuple(float(x) for x in arr)


class NavigateEnv(gymnasium.Env):
    """Goal navigation with the thesis robot; see the module docstring for the spaces,
    the reward and the options.

    Args:
        scenario: a fixed world (path of a .toml/.json/.yaml scenario, or a
            :class:`braitenberg.sim.Scenario`); ``None`` draws a world per reset.
        arena_m: ``(width, height)`` of the random arena [m].
        obstacles: number of random circular obstacles.
        obstacle_radius_m: ``(smallest, largest)`` radius of a random obstacle [m].
        goal_radius_m: reach radius of a random goal [m].
        min_goal_distance_m: least start-to-goal distance of a random world [m].
        sensors: the obstacle ring of a random world: a preset name (``"thesis_front"``,
            ``"wide_front"``) or a ring description as in scenario files
            (``{"fan": {"count": 16, "spread_deg": 180, "beam_width_deg": 0,
            "rays_per_beam": 1}}``).
        dt_s: simulation tick of a random world [s] (a scenario brings its own).
        frame_skip: ticks per environment step (the agent's control period is
            ``frame_skip * dt_s``).
        max_episode_s: time limit [s]; default 60 for random worlds, the scenario's
            ``duration_s`` otherwise.
        max_speed_mps, min_speed_mps, steer_limit_rad: the robot's command limits; default
            the scenario coordinator's limits (1 m/s, 0, pi/2 without a scenario).
        turn_rate_per_s: yaw rate per radian of steer (the adder's built-in head-on; the
            thesis uses 1/s). 0 keeps the heading fixed (pure translation).
        normalize_observation: observation in ``[0, 1]``/``[-1, 1]`` (default) or in metres
            and radians.
        progress_reward_per_m, goal_bonus, collision_penalty, step_penalty: the reward terms.
        render_mode: ``None``, ``"rgb_array"`` (:meth:`render` returns the frame) or
            ``"human"`` (a matplotlib window, updated by ``reset`` and ``step``).
        render_size_px: side of the square frame [px].
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 10}

    def __init__(
        self,
        scenario: str | os.PathLike[str] | Any | None = None,
        *,
        arena_m: Sequence[float] = (10.0, 10.0),
        obstacles: int = 5,
        obstacle_radius_m: Sequence[float] = (0.2, 0.6),
        goal_radius_m: float = 0.5,
        min_goal_distance_m: float = 4.0,
        sensors: str | Mapping[str, Any] = "thesis_front",
        dt_s: float = 0.01,
        frame_skip: int = 10,
        max_episode_s: float | None = None,
        max_speed_mps: float | None = None,
        min_speed_mps: float | None = None,
        steer_limit_rad: float | None = None,
        turn_rate_per_s: float = 1.0,
        normalize_observation: bool = True,
        progress_reward_per_m: float = 1.0,
        goal_bonus: float = 10.0,
        collision_penalty: float = 10.0,
        step_penalty: float = 0.0,
        render_mode: str | None = None,
        render_size_px: int = 400,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode: {render_mode!r} is not supported; use None, 'rgb_array' or 'human'"
            )
        self.render_mode = render_mode
        if render_mode is not None:
            try:
                import matplotlib  # noqa: F401
            except ImportError as e:
                raise ImportError(
                    f"render_mode={render_mode!r} needs matplotlib: pip install 'braitenberg[plot]' "
                    "(or pip install matplotlib)"
                ) from e
        if not isinstance(frame_skip, (int, np.integer)) or isinstance(frame_skip, bool) or frame_skip < 1:
            raise ValueError(f"frame_skip: must be an integer >= 1 (got {frame_skip!r})")
        self.frame_skip = int(frame_skip)
        self.turn_rate_per_s = _finite_non_negative("turn_rate_per_s", turn_rate_per_s)
        self.normalize_observation = bool(normalize_observation)
        self.progress_reward_per_m = float(progress_reward_per_m)
        self.goal_bonus = float(goal_bonus)
        self.collision_penalty = float(collision_penalty)
        self.step_penalty = float(step_penalty)
        for name in ("progress_reward_per_m", "goal_bonus", "collision_penalty", "step_penalty"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"{name}: must be finite (got {getattr(self, name)!r})")
        if not isinstance(render_size_px, (int, np.integer)) or not 16 <= render_size_px <= 4096:
            raise ValueError(f"render_size_px: must be an integer in [16, 4096] (got {render_size_px!r})")
        self.render_size_px = int(render_size_px)

        if scenario is None:
            self._fixed: Any | None = None
            w, h = _point("arena_m", arena_m, 2)
            self.arena_m = (_finite_positive("arena_m[0]", w), _finite_positive("arena_m[1]", h))
            if not isinstance(obstacles, (int, np.integer)) or isinstance(obstacles, bool) or obstacles < 0:
                raise ValueError(f"obstacles: must be an integer >= 0 (got {obstacles!r})")
            self.obstacles = int(obstacles)
            r_lo, r_hi = _point("obstacle_radius_m", obstacle_radius_m, 2)
            if not (0.0 < r_lo <= r_hi):
                raise ValueError(
                    f"obstacle_radius_m: expected 0 < smallest <= largest (got {(r_lo, r_hi)})"
                )
            self.obstacle_radius_m = (r_lo, r_hi)
            self.goal_radius_m = _finite_positive("goal_radius_m", goal_radius_m)
            self.min_goal_distance_m = _finite_non_negative("min_goal_distance_m", min_goal_distance_m)
            self.dt_s = _finite_positive("dt_s", dt_s)
            self.max_episode_s = 60.0 if max_episode_s is None else _finite_positive("max_episode_s", max_episode_s)
            self._sensors: Any = sensors if isinstance(sensors, str) else dict(sensors)
            limits: dict[str, Any] = {}
            # A template world, to learn the sensor layout and footprint (and to check the
            # sensor description once, with the scenario's own error messages).
            template = _sim.Scenario.from_dict(self._random_world_dict(None, 0))
        else:
            original = scenario if isinstance(scenario, _sim.Scenario) else _sim.Scenario.load(os.fspath(scenario))
            limits = _scenario_limits(original)
            self._fixed = self._idle_scenario(original)
            template = self._fixed
            d = template.to_dict()
            if not d.get("world", {}).get("goals"):
                raise ValueError(
                    f"scenario {template.name!r}: world.goals is empty; the navigation task needs a goal"
                )
            self.dt_s = float(template.dt_s)
            self.max_episode_s = (
                float(template.duration_s) if max_episode_s is None else _finite_positive("max_episode_s", max_episode_s)
            )

        # Frames come once per step: the control rate.
        self.metadata = {**self.metadata, "render_fps": 1.0 / (self.frame_skip * self.dt_s)}
        self.footprint_radius_m = float(template.footprint_radius_m)
        layout = template.sensor_layout()["obstacle"]
        self.sonar_names: tuple[str, ...] = tuple(s["name"] for s in layout)
        self.max_ranges_m = np.array([s["max_range_m"] for s in layout], dtype=np.float64)
        bounds = template.world_geometry()["bounds"]
        self.goal_distance_scale_m = float(math.hypot(bounds[2] - bounds[0], bounds[3] - bounds[1]))
        if not (math.isfinite(self.goal_distance_scale_m) and self.goal_distance_scale_m > 0):
            raise ValueError(
                "scenario: the world has no finite extent (bounds "
                f"{bounds}); add an arena or walls so distances can be bounded"
            )

        self.max_speed_mps = _finite_positive(
            "max_speed_mps", limits.get("max_speed_mps", 1.0) if max_speed_mps is None else max_speed_mps
        )
        lo = limits.get("min_speed_mps", 0.0) if min_speed_mps is None else min_speed_mps
        if not (math.isfinite(float(lo)) and float(lo) <= self.max_speed_mps):
            raise ValueError(f"min_speed_mps: must be finite and <= max_speed_mps ({self.max_speed_mps}) (got {lo!r})")
        self.min_speed_mps = float(lo)
        self.steer_limit_rad = _finite_positive(
            "steer_limit_rad", limits.get("steer_limit_rad", math.pi / 2) if steer_limit_rad is None else steer_limit_rad
        )
        if self.steer_limit_rad > math.pi:
            raise ValueError(f"steer_limit_rad: must be <= pi (got {self.steer_limit_rad})")

        speed_lo = -1.0 if self.min_speed_mps < 0 else 0.0
        self.action_space: spaces.Box = spaces.Box(
            low=np.array([speed_lo, -1.0], dtype=np.float32),
            high=np.array([1.0, 1.0], dtype=np.float32),
            dtype=np.float32,
        )
        n = len(self.sonar_names)
        if self.normalize_observation:
            low = np.concatenate([np.zeros(n), [-1.0, 0.0]])
            high = np.concatenate([np.ones(n), [1.0, 1.0]])
        else:
            low = np.concatenate([np.zeros(n), [-math.pi, 0.0]])
            high = np.concatenate([self.max_ranges_m, [math.pi, self.goal_distance_scale_m]])
        self.observation_space: spaces.Box = spaces.Box(
            low=low.astype(np.float32), high=high.astype(np.float32), dtype=np.float32
        )

        self._sim_: Any | None = None
        self._goal = (0.0, 0.0)
        self._goal_radius = 0.0
        self._ticks = 0
        self._posture = (0.0, 0.0, 0.0)
        self._distance_m = 0.0
        self._done = False
        self._trail: list[tuple[float, float]] = []
        self._geometry: dict[str, Any] | None = None
        self._figure: Any | None = None
        self._window: Any | None = None  # render_mode="human": (pyplot figure, image, shows)

    # ----------------------------------------------------------------------------- worlds

    @staticmethod
    def _idle_scenario(scenario: Any) -> Any:
        """``scenario`` with its behaviours replaced by one idle behaviour at gain 0 (the agent
        drives every tick), a plain adder, no wall sensors, the body-twist steering, its first
        goal only with ``after_goal = "stop"`` (the core ends the run there) and no stop at
        contact (the robot slides; the episode ends at the first contact all the same)."""
        d = scenario.to_dict()
        drive = d.get("robot", {}).get("drive", {"kind": "four_wheel_steer"})
        kind = drive.get("kind", "four_wheel_steer") if isinstance(drive, Mapping) else drive
        if kind != "four_wheel_steer":
            raise ValueError(
                f"scenario {scenario.name!r}: robot.drive.kind is {kind!r}; NavigateEnv drives the "
                "thesis's four_wheel_steer robot only"
            )
        d["behaviors"] = [{"type": "back_up", "name": _IDLE}]
        d["gains"] = {_IDLE: 0.0}
        d.pop("motivation", None)
        d["coordinator"] = {"type": "adder"}
        d.pop("track_target", None)
        sensors = dict(d.get("sensors") or {})
        sensors["wall"] = "none"
        d["sensors"] = sensors
        d["stop_on_collision"] = False
        d["after_goal"] = "stop"
        d["steering"] = "body_twist"
        world = d.get("world") or {}
        if world.get("goals"):
            world["goals"] = world["goals"][:1]
        return _sim.Scenario.from_dict(d)

    def _random_world_dict(self, rng: np.random.Generator | None, seed: int) -> dict[str, Any]:
        """A world drawn from ``rng`` (or an empty template for ``None``)."""
        w, h = self.arena_m
        obstacles: list[dict[str, Any]] = []
        start = (w / 2, h / 2, 0.0)
        goal = (w / 2, h / 2)
        if rng is not None:
            start, goal, obstacles = self._draw(rng)
        return {
            "name": "navigate",
            "dt_s": self.dt_s,
            "duration_s": self.max_episode_s + 1.0,
            "seed": int(seed),
            "stop_on_collision": False,
            "after_goal": "stop",
            "steering": "body_twist",
            "world": {
                "arena": {"width_m": w, "height_m": h},
                "obstacles": obstacles,
                "goals": [{"at_m": [goal[0], goal[1]], "reach_radius_m": self.goal_radius_m}],
            },
            "robot": {"start": {"x_m": start[0], "y_m": start[1], "heading_rad": start[2]}},
            "sensors": {"obstacle": self._sensors, "wall": "none"},
            "behaviors": [{"type": "back_up", "name": _IDLE}],
            "gains": {_IDLE: 0.0},
        }

    def _draw(
        self, rng: np.random.Generator
    ) -> tuple[tuple[float, float, float], tuple[float, float], list[dict[str, Any]]]:
        """Start, goal and obstacles: the footprint clear of the walls, the goal at least
        ``min_goal_distance_m`` away, every obstacle clear of the start by 0.3 m and of the
        goal disc, obstacles not overlapping."""
        w, h = self.arena_m
        fr = self.footprint_radius_m
        margin = fr + 0.1
        if 2 * margin >= min(w, h):
            raise ValueError(f"arena_m: {self.arena_m} is too small for a robot of radius {fr} m")
        for _ in range(1000):
            sx, sy = rng.uniform(margin, w - margin), rng.uniform(margin, h - margin)
            gx, gy = rng.uniform(margin, w - margin), rng.uniform(margin, h - margin)
            if math.hypot(gx - sx, gy - sy) >= self.min_goal_distance_m:
                break
        else:
            raise ValueError(
                f"min_goal_distance_m: {self.min_goal_distance_m} m cannot be drawn in an arena of "
                f"{w} x {h} m; lower it or enlarge arena_m"
            )
        heading = float(rng.uniform(-math.pi, math.pi))
        placed: list[tuple[float, float, float]] = []
        r_lo, r_hi = self.obstacle_radius_m
        attempts = 0
        while len(placed) < self.obstacles:
            attempts += 1
            if attempts > 2000 * max(1, self.obstacles):
                raise ValueError(
                    f"obstacles: cannot place {self.obstacles} obstacles of radius {r_lo}..{r_hi} m in "
                    f"an arena of {w} x {h} m clear of the start and goal; use fewer, smaller "
                    "obstacles or a larger arena"
                )
            r = float(rng.uniform(r_lo, r_hi))
            if 2 * r >= min(w, h):
                continue
            x, y = float(rng.uniform(r, w - r)), float(rng.uniform(r, h - r))
            if math.hypot(x - sx, y - sy) < r + fr + 0.3:
                continue
            if math.hypot(x - gx, y - gy) < r + max(fr, self.goal_radius_m) + 0.1:
                continue
            if any(math.hypot(x - px, y - py) < r + pr for px, py, pr in placed):
                continue
            placed.append((x, y, r))
        obstacles = [{"kind": "circle", "center_m": [x, y], "radius_m": r} for x, y, r in placed]
        return (float(sx), float(sy), heading), (float(gx), float(gy)), obstacles

    # ------------------------------------------------------------------------- actions

    def command(self, action: Any) -> tuple[float, float]:
        """The ``(speed_mps, steer_rad)`` an action commands (clipped to the Box).

        Raises:
            ValueError: the action is not two finite numbers.
        """
        try:
            a = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"action: expected two numbers [speed, steer], got {action!r}") from None
        if a.shape != (2,):
            raise ValueError(f"action: expected shape (2,) [speed, steer], got shape {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action: every value must be finite (got {a.tolist()})")
        low, high = self.action_space.low.astype(np.float64), self.action_space.high.astype(np.float64)
        a = np.clip(a, low, high)
        s = float(a[0])
        if self.min_speed_mps >= 0:
            speed = self.min_speed_mps + s * (self.max_speed_mps - self.min_speed_mps)
        else:
            speed = s * self.max_speed_mps if s >= 0 else -s * self.min_speed_mps
        return speed, float(a[1]) * self.steer_limit_rad

    def action_for(self, speed_mps: float, steer_rad: float) -> np.ndarray:
        """The action that commands ``speed_mps`` and ``steer_rad`` (clipped to the limits)."""
        v = min(max(float(speed_mps), self.min_speed_mps), self.max_speed_mps)
        if self.min_speed_mps >= 0:
            span = self.max_speed_mps - self.min_speed_mps
            s = (v - self.min_speed_mps) / span if span > 0 else 0.0
        else:
            s = v / self.max_speed_mps if v >= 0 else -v / self.min_speed_mps
        steer = min(max(float(steer_rad) / self.steer_limit_rad, -1.0), 1.0)
        return np.array([s, steer], dtype=np.float32)

    # ------------------------------------------------------------------------ episodes

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Starts an episode: a new world drawn from the seed (or the fixed scenario), with
        ``options`` ``start=(x, y, heading)`` and ``goal=(x, y)`` overriding the placement."""
        super().reset(seed=seed)
        options = dict(options or {})
        unknown = sorted(set(options) - {"start", "goal"})
        if unknown:
            raise ValueError(f"options: unknown key(s) {unknown}; use 'start' and/or 'goal'")
        sim_seed = int(self.np_random.integers(0, 2**62))
        if self._fixed is None:
            d = self._random_world_dict(self.np_random, sim_seed)
        else:
            d = self._fixed.to_dict()
            d["seed"] = sim_seed
            d["duration_s"] = self.max_episode_s + 1.0
        if "start" in options:
            x, y, th = _point("options['start']", options["start"], 3)
            d["robot"]["start"] = {"x_m": x, "y_m": y, "heading_rad": th}
        if "goal" in options:
            gx, gy = _point("options['goal']", options["goal"], 2)
            d["world"]["goals"][0]["at_m"] = [gx, gy]
        scenario = _sim.Scenario.from_dict(d)
        self._sim_ = _sim.Simulation(scenario, record=False)
        goal = scenario.world_geometry()["goals"][0]
        self._goal = (float(goal["at"][0]), float(goal["at"][1]))
        self._goal_radius = float(goal["radius"])
        x, y, heading = self._sim_.posture
        self._posture = (float(x), float(y), float(heading))
        self._ticks = 0
        self._done = False
        self._distance_m = math.hypot(self._goal[0] - x, self._goal[1] - y)
        self._trail = [(x, y)]
        self._geometry = scenario.world_geometry()
        obs = self._sense()
        if self.render_mode == "human":
            self._show(self._frame())
        return obs, self._info(collision=False, reached=self._distance_m <= self._goal_radius, command=(0.0, 0.0))

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Drives ``frame_skip`` ticks under ``action``; returns ``(observation, reward,
        terminated, truncated, info)``.

        Raises:
            RuntimeError: before :meth:`reset`, or after the episode ended.
            ValueError: a malformed action.
        """
        if self._sim_ is None:
            raise RuntimeError("NavigateEnv.step: call reset() first")
        if self._done:
            raise RuntimeError("NavigateEnv.step: the episode has ended; call reset()")
        speed, steer = self.command(action)
        # The thesis adder's output with its built-in head-on turn.
        command = (speed, steer, self.turn_rate_per_s * steer)
        sim = self._sim_
        # frame_skip ticks, fewer when the core reports contact or ends the run at the goal.
        sim.step(self.frame_skip, command, until_contact=True)
        collision = sim.in_contact
        reached = not collision and sim.ended == "goals_reached"
        self._ticks = sim.ticks
        x, y, heading = sim.posture
        self._posture = (x, y, heading)
        self._trail.append((x, y))
        obs = self._sense()
        distance = math.hypot(self._goal[0] - x, self._goal[1] - y)
        reward = self.progress_reward_per_m * (self._distance_m - distance) - self.step_penalty
        self._distance_m = distance
        if reached:
            reward += self.goal_bonus
        if collision:
            reward -= self.collision_penalty
        terminated = collision or reached
        truncated = not terminated and self._ticks * self.dt_s >= self.max_episode_s - 1e-9
        self._done = terminated or truncated
        if self.render_mode == "human":
            self._show(self._frame())
        return (
            obs,
            float(reward),
            bool(terminated),
            bool(truncated),
            self._info(collision=collision, reached=reached, command=(speed, steer)),
        )

    def _sense(self) -> np.ndarray:
        """The observation at the current posture (the simulator's sonar reading there)."""
        assert self._sim_ is not None
        ranges = self._sim_.obstacle_ranges()
        x, y, heading = self._posture
        bearing = wrap_angle(math.atan2(self._goal[1] - y, self._goal[0] - x) - heading)
        distance = math.hypot(self._goal[0] - x, self._goal[1] - y)
        if self.normalize_observation:
            values = np.concatenate(
                [ranges / self.max_ranges_m, [bearing / math.pi, distance / self.goal_distance_scale_m]]
            )
        else:
            values = np.concatenate([ranges, [bearing, distance]])
        obs = values.astype(np.float32)
        # Rounding to float32 must not leave the Box.
        return np.clip(obs, self.observation_space.low, self.observation_space.high)

    def _info(self, *, collision: bool, reached: bool, command: tuple[float, float]) -> dict[str, Any]:
        x, y, heading = self._posture
        return {
            "t_s": self._ticks * self.dt_s,
            "x_m": float(x),
            "y_m": float(y),
            "heading_rad": float(wrap_angle(heading)),
            "goal_x_m": self._goal[0],
            "goal_y_m": self._goal[1],
            "goal_distance_m": float(math.hypot(self._goal[0] - x, self._goal[1] - y)),
            "goal_bearing_rad": float(wrap_angle(math.atan2(self._goal[1] - y, self._goal[0] - x) - heading)),
            "collision": bool(collision),
            "goal_reached": bool(reached),
            "speed_mps": float(command[0]),
            "steer_rad": float(command[1]),
        }

    # ----------------------------------------------------------------------- rendering

    def render(self) -> np.ndarray | None:
        """The current frame as an ``(H, W, 3)`` ``uint8`` array (``render_mode="rgb_array"``);
        with ``render_mode="human"`` shows it in the window and returns ``None`` (``reset``
        and ``step`` do that already); ``None`` without a render mode."""
        if self.render_mode is None:
            return None
        if self._sim_ is None or self._geometry is None:
            raise RuntimeError("NavigateEnv.render: call reset() first")
        frame = self._frame()
        if self.render_mode == "human":
            self._show(frame)
            return None
        return frame

    def _show(self, frame: np.ndarray) -> None:
        """``render_mode="human"``: the frame in a pyplot figure, shown and paced at
        ``render_fps`` on a backend with windows."""
        import matplotlib.pyplot as plt

        if self._window is None or not plt.fignum_exists(self._window[0].number):
            size = self.render_size_px / 100
            fig = plt.figure(ENV_ID, figsize=(size, size), dpi=100)
            fig.clear()
            ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
            ax.set_axis_off()
            image = ax.imshow(frame)
            # Agg and the file backends open no window: the frames are drawn into the
            # figure all the same (for plt.savefig), without pausing. Gymnasium's checker
            # makes a "human" environment too, so this is quiet.
            self._window = (fig, image, _backend_has_windows())
        else:
            self._window[1].set_data(frame)
        fig, image, shows = self._window
        if shows:
            fig.canvas.draw_idle()
            plt.figure(fig.number)  # plt.pause runs the event loop of the current figure
            plt.pause(1.0 / float(self.metadata["render_fps"]))
        else:
            fig.canvas.draw()

    def _frame(self) -> np.ndarray:
        """The current frame, drawn on the Agg canvas."""
        assert self._sim_ is not None and self._geometry is not None
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
        from matplotlib.patches import Circle, Polygon

        if self._figure is None:
            dpi = 100
            fig = Figure(figsize=(self.render_size_px / dpi, self.render_size_px / dpi), dpi=dpi)
            self._figure = (fig, FigureCanvasAgg(fig))
        fig, canvas = self._figure
        fig.clear()
        ax = fig.add_axes((0.02, 0.02, 0.96, 0.96))
        g = self._geometry
        xmin, ymin, xmax, ymax = g["bounds"]
        pad = 0.02 * max(xmax - xmin, ymax - ymin)
        ax.set_xlim(xmin - pad, xmax + pad)
        ax.set_ylim(ymin - pad, ymax + pad)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        for (x0, y0), (x1, y1) in g["walls"]:
            ax.plot([x0, x1], [y0, y1], color="black", linewidth=2)
        for o in g["obstacles"]:
            if o["kind"] == "polygon":
                ax.add_patch(Polygon(o["points"], closed=True, color="dimgray"))
            else:
                ax.add_patch(Circle(o["center"], o["radius"], color="dimgray"))
        ax.add_patch(Circle(self._goal, self._goal_radius, color="tab:green", alpha=0.4))
        state = self._sim_.state()
        for s in state["obstacle_sonars"]:
            a = s["angle_rad"]
            ax.plot(
                [s["x_m"], s["x_m"] + s["range_m"] * math.cos(a)],
                [s["y_m"], s["y_m"] + s["range_m"] * math.sin(a)],
                color="tab:orange",
                linewidth=0.8,
            )
        trail = np.array(self._trail)
        ax.plot(trail[:, 0], trail[:, 1], color="tab:blue", linewidth=1)
        x, y, heading = self._posture
        ax.add_patch(Circle((x, y), self.footprint_radius_m, fill=False, color="tab:blue", linewidth=1.5))
        ax.plot([x, x + self.footprint_radius_m * math.cos(heading)],
                [y, y + self.footprint_radius_m * math.sin(heading)], color="tab:blue", linewidth=1.5)
        canvas.draw()
        return np.asarray(canvas.buffer_rgba())[:, :, :3].copy()

    def close(self) -> None:
        """Releases the figure and closes the window (calling it twice is fine)."""
        self._figure = None
        if self._window is not None:
            import matplotlib.pyplot as plt

            plt.close(self._window[0])
            self._window = None


def _backend_has_windows() -> bool:
    """Whether matplotlib's backend shows figures (not Agg, PDF, SVG, ... on a headless run)."""
    import matplotlib

    backend = matplotlib.get_backend().lower()
    try:
        from matplotlib.backends import BackendFilter, backend_registry
    except ImportError:  # matplotlib < 3.9: its list of the built-in backends without windows
        return backend not in {"agg", "cairo", "pdf", "pgf", "ps", "svg", "template"}
    return backend not in backend_registry.list_builtin(BackendFilter.NON_INTERACTIVE)


def _scenario_limits(scenario: Any) -> dict[str, float]:
    """The command limits of a scenario's coordinator (``max_speed_mps``, ``min_speed_mps``,
    ``steer_limit_rad``), with the simulator's defaults for what it leaves out."""
    coordinator = scenario.to_dict().get("coordinator") or {}
    limits = dict(coordinator.get("limits") or {})
    return {
        "max_speed_mps": float(limits.get("max_speed_mps", 1.0)),
        "min_speed_mps": float(limits.get("min_speed_mps", 0.0)),
        "steer_limit_rad": float(limits.get("steer_limit_rad", math.pi / 2)),
    }


_braitenberg_gym.register()
