"""What the viewer shows: a live simulation driven from the page, or a recorded run.

:class:`LiveSession` owns one :class:`braitenberg.sim.Simulation` and a thread that steps it
(real time, ten times real time or as fast as the core goes) and publishes a drawing frame at
most :data:`FRAME_INTERVAL_S` apart; every access to the simulation happens in that thread,
commands included (they are queued and answered). :class:`ReplaySession` serves a
:class:`braitenberg.sim.Recording` for the page to play back.
"""

from __future__ import annotations

import json
import math
import queue
import sys
import threading
import time
import traceback
from collections import deque
from concurrent.futures import Future
from typing import Any, Callable

from braitenberg.viewer.protocol import SPEEDS, Command, ProtocolError

#: Shortest wall-clock interval between two published frames [s] (at most ~30 frames/s).
FRAME_INTERVAL_S = 1.0 / 30.0
#: Longest stretch the simulation thread steps before it looks at commands again [s].
STEP_BUDGET_S = 1.0 / 60.0
#: A trail point is added once the robot has moved this far from the previous one [m].
TRAIL_SPACING_M = 0.01
#: Most trail points kept; beyond, the older half is dropped.
TRAIL_CAPACITY = 200_000
#: Simulated time between two samples of the side panel's plots [s].
PLOT_SAMPLE_S = 0.1
#: Most plot samples kept; beyond, the older half is dropped.
SAMPLE_CAPACITY = 20_000
#: How long a command waits for the simulation thread [s].
COMMAND_TIMEOUT_S = 30.0
#: Events kept for the page.
EVENT_HISTORY = 50

_SPEED_FACTOR = {"realtime": 1.0, "x10": 10.0}


class ConflictError(Exception):
    """A valid command that the session's current state does not allow (HTTP 409)."""


class CoreRejected(Exception):
    """The simulation core refused a command (HTTP 422); the message is the core's."""


def finite_or_none(value: Any) -> Any:
    """``value`` with every non-finite float (recursively) replaced by ``None``, for JSON."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {str(k): finite_or_none(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite_or_none(v) for v in value]
    if hasattr(value, "tolist"):  # numpy scalars and arrays
        return finite_or_none(value.tolist())
    if value is None or isinstance(value, (bool, int, str)):
        return value
    if hasattr(value, "x_m") and hasattr(value, "y_m"):  # a Posture
        return finite_or_none(list(xyh(value)))
    return str(value)


def to_json(value: Any) -> str:
    """Compact JSON of ``value`` (non-finite numbers become ``null``)."""
    return json.dumps(finite_or_none(value), separators=(",", ":"), allow_nan=False)


def xyh(posture: Any) -> tuple[float, float, float]:
    """``(x, y, heading)`` of a posture given as a sequence, a mapping or an object."""
    if isinstance(posture, dict):
        return (
            float(posture["x_m"]),
            float(posture["y_m"]),
            float(posture.get("heading_rad", 0.0)),
        )
    if hasattr(posture, "x_m"):
        return float(posture.x_m), float(posture.y_m), float(posture.heading_rad)
    x, y, h = posture
    return float(x), float(y), float(h)


def wrap_angle(a: float) -> float:
    """``a`` wrapped to (-pi, pi]."""
    w = math.fmod(a + math.pi, 2.0 * math.pi)
    if w <= 0.0:
        w += 2.0 * math.pi
    return w - math.pi


class Log:
    """An append-only list that stream readers follow with a cursor ``(epoch, index)``.

    Thread-safe; ``epoch`` changes whenever items are removed (a clear, or the older half
    dropped beyond ``capacity``), so a reader that saw an older epoch starts over."""

    def __init__(self, capacity: int) -> None:
        self._lock = threading.Lock()
        self._items: list[Any] = []
        self._epoch = 0
        self._capacity = capacity

    def append(self, item: Any) -> None:
        """Appends ``item``."""
        with self._lock:
            self._append(item)

    def _append(self, item: Any) -> None:
        self._items.append(item)
        if len(self._items) > self._capacity:
            del self._items[: self._capacity // 2]
            self._epoch += 1
            self._dropped()

    def _dropped(self) -> None:
        """Called (under the lock) after the older half was dropped."""

    def clear(self) -> None:
        """Removes every item."""
        with self._lock:
            self._items.clear()
            self._epoch += 1
            self._dropped()

    def since(self, epoch: int, start: int) -> tuple[int, int, bool, list[Any]]:
        """Items a reader that has seen ``start`` items of ``epoch`` has not seen yet:
        ``(epoch, end, reset, items)``; ``reset`` means "drop what you have first"."""
        with self._lock:
            if epoch != self._epoch or start > len(self._items):
                return self._epoch, len(self._items), True, list(self._items)
            return self._epoch, len(self._items), False, self._items[start:]


class Trail(Log):
    """The robot's path as the page draws it: points ``[x, y]`` and ``None`` for breaks
    (a reset or a teleport), one point per :data:`TRAIL_SPACING_M` of motion."""

    def __init__(self) -> None:
        super().__init__(TRAIL_CAPACITY)
        self._last: tuple[float, float] | None = None
        self._count = 0

    def add(self, x: float, y: float) -> None:
        """Adds the robot position if it moved at least :data:`TRAIL_SPACING_M`."""
        with self._lock:
            last = self._last
            if last is not None and math.hypot(x - last[0], y - last[1]) < TRAIL_SPACING_M:
                return
            self._last = (x, y)
            self._count += 1
            self._append([round(x, 4), round(y, 4)])

    def _dropped(self) -> None:
        self._count = sum(p is not None for p in self._items)
        if not self._items:
            self._last = None

    def cut(self) -> None:
        """Ends the current stroke (the next point starts a new one)."""
        with self._lock:
            if self._items and self._items[-1] is not None:
                self._items.append(None)
            self._last = None

    def __len__(self) -> int:
        """Number of points (breaks not counted)."""
        with self._lock:
            return self._count


class Broadcaster:
    """The latest frame (a dict and its JSON text) and a sequence number readers wait on."""

    def __init__(self) -> None:
        self._cond = threading.Condition()
        self._seq = 0
        self._frame: dict[str, Any] = {}
        self._text = "{}"
        self.closed = False

    def publish(self, frame: dict[str, Any]) -> None:
        """Replaces the latest frame and wakes every reader."""
        text = to_json(frame)
        with self._cond:
            self._seq += 1
            self._frame = frame
            self._text = text
            self._cond.notify_all()

    def latest(self) -> tuple[int, dict[str, Any], str]:
        """``(seq, frame, json_text)`` of the latest frame."""
        with self._cond:
            return self._seq, self._frame, self._text

    def wait(self, after: int, timeout: float) -> tuple[int, str] | None:
        """Waits until a frame newer than ``after`` exists (``None`` on timeout or close)."""
        with self._cond:
            ok = self._cond.wait_for(lambda: self._seq > after or self.closed, timeout)
            if not ok or self.closed:
                return None
            return self._seq, self._text

    def close(self) -> None:
        """Wakes every reader for good (the server is stopping)."""
        with self._cond:
            self.closed = True
            self._cond.notify_all()


def _robot_drawing(scenario: Any) -> dict[str, Any]:
    """Footprint and wheel layout of the scenario's robot, in the body frame."""
    radius = float(scenario.footprint_radius_m)
    robot = scenario.to_dict().get("robot", {}) or {}
    footprint = robot.get("footprint") or {"kind": "circle", "radius_m": radius}
    drive = robot.get("drive") or {"kind": "four_wheel_steer"}
    kind = drive.get("kind", "four_wheel_steer") if isinstance(drive, dict) else str(drive)
    wheels: list[list[float]]
    wheel_radius = 0.1
    if kind == "four_wheel_steer":
        from braitenberg.robot import Chassis

        chassis = Chassis.thesis()
        wheels = [[float(x), float(y)] for x, y in chassis.wheel_positions_m]
        wheel_radius = float(chassis.radii_m[0])
    else:
        # Table 5-1 order (front left, rear left, rear right, front right), inside the body.
        a = 0.45 * radius
        wheels = [[a, a], [-a, a], [-a, -a], [a, -a]]
    return {
        "radius_m": radius,
        "footprint": footprint,
        "drive": kind,
        "wheels_m": wheels,
        "wheel_radius_m": wheel_radius,
    }


def _scenario_info(scenario: Any) -> dict[str, Any]:
    return {
        "name": scenario.name,
        "dt_s": float(scenario.dt_s),
        "duration_s": float(scenario.duration_s),
        "robot": _robot_drawing(scenario),
        "sensors": scenario.sensor_layout(),
    }


def _gained(behaviors: dict[str, Any]) -> dict[str, dict[str, Any]]:
    out: dict[str, dict[str, Any]] = {}
    for name, resp in behaviors.items():
        g = resp.get("gained") if isinstance(resp, dict) else None
        if not isinstance(g, dict):
            g = {}  # before the first tick
        out[name] = {k: g.get(k) for k in ("speed_mps", "steer_rad", "yaw_rate_radps")}
    return out


class LiveSession:
    """A simulation of ``scenario`` stepped by its own thread and steered by commands.

    States (``run``): ``stopped`` (at the initial posture, t = 0), ``running``, ``paused``,
    ``ended`` (the core ended the run or its time limit passed; ``end`` says why) and
    ``error`` (the core raised while stepping; ``error`` holds the message).
    """

    mode = "live"

    def __init__(self, scenario: Any) -> None:
        from braitenberg import sim

        self.scenario = scenario
        # The page is fed from `state()` samples; a recording of every tick would only grow
        # (4 GB in 70 s at full speed on a long scenario).
        self._sim = sim.Simulation(scenario, record=False)
        self.dt_s = float(scenario.dt_s)
        self.max_ticks = max(1, round(float(scenario.duration_s) / self.dt_s))
        self.run = "stopped"
        self.end: str | None = None
        self.error: str | None = None
        self.speed = "realtime"
        self.world = self._sim.world_geometry()
        self.world_version = 0
        self.behaviors = list(self._sim.gains)
        self.gains_settable = self._probe_gains()
        first = self._sim.state()
        self.emotions = list(first.get("emotions", {}))
        self._sonar_names = {
            "obstacle": [s["name"] for s in scenario.sensor_layout().get("obstacle", [])],
            "wall": [s["name"] for s in scenario.sensor_layout().get("wall", [])],
        }
        self._info = _scenario_info(scenario)
        self.events: deque[dict[str, Any]] = deque(maxlen=EVENT_HISTORY)
        self.event_count = 0
        self.trail = Trail()
        x, y, _ = xyh(self._sim.posture)
        self.trail.add(x, y)
        self.samples = Log(SAMPLE_CAPACITY)
        self._sample_every = max(1, round(PLOT_SAMPLE_S / self.dt_s))
        self.broadcaster = Broadcaster()
        self._queue: queue.Queue[tuple[Callable[[], Any], Future[Any]]] = queue.Queue()
        self._quit = threading.Event()
        self._dirty = True
        self._last_publish = 0.0
        self._anchor_wall = time.monotonic()
        self._anchor_ticks = 0
        self._publish(first)
        self._thread = threading.Thread(
            target=self._loop, name="braitenberg-viewer-simulation", daemon=True
        )

    def _probe_gains(self) -> bool:
        """Whether ``set_gain`` works here (fixed gains) or the emotions own the gains."""
        gains = self._sim.gains
        if not gains:
            return False
        name, value = next(iter(gains.items()))
        try:
            self._sim.set_gain(name, value)  # the same value: changes nothing
        except Exception:  # the core refuses: a motivation sets the gains
            return False
        return True

    # ------------------------------------------------------------------ public

    def start(self) -> None:
        """Starts the simulation thread."""
        self._thread.start()

    def close(self) -> None:
        """Stops the simulation thread and wakes every stream reader."""
        self._quit.set()
        self._queue.put((lambda: None, Future()))  # wake the thread if it waits for commands
        if self._thread.is_alive():
            self._thread.join(timeout=5.0)
        self.broadcaster.close()

    def info(self) -> dict[str, Any]:
        """What the page needs once: scenario, robot drawing, sensors, world, names, limits."""
        info = dict(self._info)
        info.update(
            mode=self.mode,
            behaviors=self.behaviors,
            gains_settable=self.gains_settable,
            emotions=self.emotions,
            speeds=list(SPEEDS),
            world=self.world,
            world_version=self.world_version,
        )
        return info

    def world_geometry(self) -> dict[str, Any]:
        """The current world (obstacles and goals where they were dragged)."""
        return self.world

    def submit(self, command: Command) -> dict[str, Any]:
        """Runs ``command`` in the simulation thread and returns the reply body.

        Raises:
            ProtocolError: a value the scenario does not allow (no such obstacle, ...).
            ConflictError: not allowed in the current state (dragging while running, ...).
            CoreRejected: the core refused (a posture in collision, gains owned by emotions).
            TimeoutError: the simulation thread did not answer in time.
        """
        handler = getattr(self, f"_cmd_{command.type}")

        def run() -> Any:
            result = handler(**command.args)
            self._publish()  # the reply and the page see the command's effect at once
            return result

        result = self.call(run)
        return {"ok": True, "result": result, "status": self.status()}

    def call(self, fn: Callable[[], Any]) -> Any:
        """Runs ``fn()`` in the simulation thread (between ticks) and returns its result."""
        if threading.current_thread() is self._thread:
            return fn()
        if not self._thread.is_alive():
            raise ConflictError("the viewer's simulation thread is not running")
        fut: Future[Any] = Future()
        self._queue.put((fn, fut))
        return fut.result(timeout=COMMAND_TIMEOUT_S)

    def inspect(self, fn: Callable[[Any], Any]) -> Any:
        """Runs ``fn(simulation)`` in the simulation thread; for tests and scripting."""
        return self.call(lambda: fn(self._sim))

    def status(self) -> dict[str, Any]:
        """The latest published frame (a dict)."""
        return self.broadcaster.latest()[1]

    # ------------------------------------------------------------------ thread

    def _loop(self) -> None:
        while not self._quit.is_set():
            try:
                self._drain(self._wait_time())
                if self.run == "running":
                    self._advance()
                now = time.monotonic()
                if self._dirty and now - self._last_publish >= FRAME_INTERVAL_S:
                    self._publish()
            except Exception as e:  # noqa: BLE001 -- a viewer must not die; show it instead
                traceback.print_exc(file=sys.stderr)
                self.run = "error"
                self.error = f"{type(e).__name__}: {e}"
                self._dirty = True

    def _wait_time(self) -> float:
        now = time.monotonic()
        to_frame = max(0.0, FRAME_INTERVAL_S - (now - self._last_publish))
        if self.run != "running":
            return to_frame if self._dirty else 0.5
        if self.speed == "max":
            return 0.0
        factor = _SPEED_FACTOR[self.speed]
        next_tick_wall = self._anchor_wall + (
            self._sim.ticks - self._anchor_ticks + 1
        ) * self.dt_s / factor
        wait = max(0.0, next_tick_wall - now)
        return min(wait, to_frame) if self._dirty else min(wait, 0.5)

    def _drain(self, timeout: float) -> None:
        try:
            item = self._queue.get(timeout=timeout) if timeout > 0 else self._queue.get_nowait()
        except queue.Empty:
            return
        while True:
            fn, fut = item
            if fut.set_running_or_notify_cancel():
                try:
                    fut.set_result(fn())
                except BaseException as e:  # noqa: BLE001 -- handed to the waiting request
                    fut.set_exception(e)
                self._dirty = True
            try:
                item = self._queue.get_nowait()
            except queue.Empty:
                return

    def _reanchor(self) -> None:
        self._anchor_wall = time.monotonic()
        self._anchor_ticks = self._sim.ticks

    def _advance(self) -> None:
        start = time.monotonic()
        if self.speed == "max":
            due = self.max_ticks
        else:
            factor = _SPEED_FACTOR[self.speed]
            due = (
                self._anchor_ticks
                + int((start - self._anchor_wall) * factor / self.dt_s)
                - self._sim.ticks
            )
            if due <= 0:
                return
        while due > 0 and self.run == "running":
            self._tick()
            due -= 1
            if time.monotonic() - start >= STEP_BUDGET_S:
                break
        if due > 0 and self.speed != "max":
            self._reanchor()  # the core cannot keep up with this speed: do not pile up

    def _tick(self) -> None:
        outcome = self._sim.step(1)
        x, y, _ = xyh(self._sim.posture)
        self.trail.add(x, y)
        self._dirty = True
        if self._sim.ticks % self._sample_every == 0:
            self._sample()
        if outcome != "running" or self._sim.ended is not None:
            self.run = "ended"
            self.end = str(self._sim.ended or "running")
        elif self._sim.ticks >= self.max_ticks:
            self.run = "ended"
            self.end = "time_limit"

    def _harvest(self, st: dict[str, Any]) -> None:
        for ev in st.get("events_since_last_state", []) or []:
            self.event_count += 1
            self.events.append({"id": self.event_count, **finite_or_none(ev)})

    def _sample(self) -> None:
        """One point of the side panel's plots (every :data:`PLOT_SAMPLE_S` simulated)."""
        st = self._sim.state()
        self._harvest(st)
        steer = {k: v.get("steer_rad") for k, v in _gained(st.get("behaviors", {})).items()}
        self.samples.append(
            finite_or_none(
                {
                    "t_s": float(st.get("t_s", self._sim.time_s)),
                    "gains": dict(st.get("gains", {})),
                    "emotions": dict(st.get("emotions", {})),
                    "steer_rad": steer,
                }
            )
        )

    def _publish(self, state: dict[str, Any] | None = None) -> None:
        st = state if state is not None else self._sim.state()
        self._harvest(st)
        sonar: dict[str, list[Any]] = {}
        sensed = self._sim.ticks > 0  # before the first tick nothing has been measured
        for key, names in self._sonar_names.items():
            by_name = {
                s["name"]: (s.get("range_m") if sensed and not s.get("no_echo") else None)
                for s in st.get(f"{key}_sonars", [])
            }
            sonar[key] = [by_name.get(n) for n in names]
        x, y, h = xyh(st.get("posture", self._sim.posture))
        frame = {
            "mode": self.mode,
            "run": self.run,
            "end": self.end,
            "error": self.error,
            "speed": self.speed,
            "t_s": float(st.get("t_s", self._sim.time_s)),
            "ticks": int(self._sim.ticks),
            "max_ticks": self.max_ticks,
            "posture": [float(x), float(y), float(h)],
            "steer_rad": list(st.get("steer_angles_rad", [0.0] * 4)),
            "wheel_speeds_radps": list(st.get("wheel_speeds_radps", [0.0] * 4)),
            "sonar": sonar,
            "goal_index": st.get("goal_index"),
            "goal": st.get("goal"),
            "gains": dict(st.get("gains", {})),
            "emotions": dict(st.get("emotions", {})),
            "behaviors": _gained(st.get("behaviors", {})),
            "cmd": dict(st.get("cmd", {})),
            "events": list(self.events)[-20:],
            "event_count": self.event_count,
            "world_version": self.world_version,
            "trail_points": len(self.trail),
        }
        self.broadcaster.publish(finite_or_none(frame))
        self._last_publish = time.monotonic()
        self._dirty = False

    # ------------------------------------------------------------------ commands

    def _restart(self, what: str) -> None:
        try:
            self._sim.reset()
        except Exception as e:  # the initial posture now overlaps a moved obstacle
            raise CoreRejected(
                f"{what}: cannot go back to the initial posture ({e}); move the obstacle away, "
                "or pause and drag the robot to a free place"
            ) from None
        self.end = None
        self.error = None
        self.samples.clear()
        self.trail.cut()
        x, y, _ = xyh(self._sim.posture)
        self.trail.add(x, y)

    def _cmd_start(self) -> str:
        if self.run == "running":
            return "already running"
        if self.run in ("ended", "error"):
            self._restart("start")
        self.run = "running"
        self._reanchor()
        return "running"

    def _cmd_stop(self) -> str:
        if self.run == "running":
            self.run = "paused"  # stays so if the reset is refused
        self._restart("stop")
        self.run = "stopped"
        return "stopped at the initial posture"

    def _cmd_pause(self) -> str:
        if self.run == "running":
            self.run = "paused"
            return "paused"
        return f"not running ({self.run})"

    def _cmd_step(self, n: int) -> int:
        if self.run == "running":
            raise ConflictError("the simulation is running: pause it before stepping")
        if self.run in ("ended", "error"):
            raise ConflictError(
                f"the run has {'ended' if self.run == 'ended' else 'failed'}: press stop "
                "(back to the initial posture) or start (a new run) before stepping"
            )
        self.run = "paused"
        done = 0
        while done < n and self.run == "paused":
            self._tick()
            done += 1
        return done

    def _cmd_speed(self, value: str) -> str:
        self.speed = value
        self._reanchor()
        return value

    def _check_inside(self, what: str, x: float, y: float) -> None:
        bounds = self.world.get("bounds")
        if not bounds:
            return
        x0, y0, x1, y1 = bounds
        if not (x0 <= x <= x1 and y0 <= y <= y1):
            raise ProtocolError(
                f"{what}: ({x:g}, {y:g}) is outside the world [{x0:g}, {x1:g}] x "
                f"[{y0:g}, {y1:g}] m"
            )

    def _cmd_set_posture(self, x_m: float, y_m: float, heading_rad: float) -> list[float]:
        if self.run == "running":
            raise ConflictError(
                "the simulation is running: stop it before moving the robot to a new initial "
                "posture"
            )
        self._check_inside("set_posture", x_m, y_m)
        h = wrap_angle(heading_rad)
        try:
            self._sim.set_posture(x_m, y_m, h)
        except Exception as e:  # the core's refusal (in collision, ...), with its message
            raise CoreRejected(f"set_posture: {e}") from None
        self._restart("set_posture")
        self.run = "stopped"
        return list(xyh(self._sim.posture))

    def _move(self, what: str, key: str, index: int, x_m: float, y_m: float) -> list[float]:
        count = len(self.world.get(key, []))
        if index >= count:
            raise ProtocolError(
                f"{what}: no {key[:-1]} {index} (the world has {count}; indices 0 .. "
                f"{count - 1})"
                if count
                else f"{what}: the world has no {key}"
            )
        self._check_inside(what, x_m, y_m)
        try:
            getattr(self._sim, what)(index, x_m, y_m)
        except Exception as e:  # the core's refusal, with its message
            raise CoreRejected(f"{what}: {e}") from None
        self.world = self._sim.world_geometry()
        self.world_version += 1
        return [x_m, y_m]

    def _cmd_move_obstacle(self, index: int, x_m: float, y_m: float) -> list[float]:
        return self._move("move_obstacle", "obstacles", index, x_m, y_m)

    def _cmd_move_goal(self, index: int, x_m: float, y_m: float) -> list[float]:
        return self._move("move_goal", "goals", index, x_m, y_m)

    def _cmd_set_gain(self, name: str, value: float) -> float:
        if name not in self.behaviors:
            raise ProtocolError(
                f"set_gain: unknown behaviour {name!r}; this scenario has "
                f"{', '.join(self.behaviors) or 'none'}"
            )
        try:
            self._sim.set_gain(name, value)
        except Exception as e:  # the core's refusal (emotions own the gains, ...)
            raise CoreRejected(f"set_gain: {e}") from None
        return float(self._sim.gains[name])

    def _cmd_clear_trail(self) -> str:
        self.trail.clear()
        x, y, _ = xyh(self._sim.posture)
        self.trail.add(x, y)
        return "cleared"


_REPLAY_DECIMALS = 5


def _column(rec: Any, name: str) -> list[Any]:
    import numpy as np

    values = np.asarray(rec[name], dtype=float)
    out: list[Any] = np.round(values, _REPLAY_DECIMALS).tolist()
    return [v if math.isfinite(v) else None for v in out]


class ReplaySession:
    """A recorded run for the page to play back (no simulation, no commands)."""

    mode = "replay"

    def __init__(self, recording: Any, scenario: Any = None) -> None:
        scn = scenario if scenario is not None else recording.scenario
        if scn is None:
            raise ValueError(
                "the recording carries no scenario, so the world cannot be drawn; save it as "
                ".npz from a run of a scenario, or pass scenario= as well"
            )
        if len(recording) == 0:
            raise ValueError("the recording has no rows: nothing to replay")
        self.recording = recording
        self.scenario = scn
        self.broadcaster = Broadcaster()
        self._data: str | None = None
        self._world = scn.world_geometry()
        self._info = _scenario_info(scn)

    def start(self) -> None:
        """Nothing to start: a replay runs in the page."""

    def close(self) -> None:
        """Wakes every stream reader for good."""
        self.broadcaster.close()

    def info(self) -> dict[str, Any]:
        """What the page needs once: scenario, robot drawing, sensors, world, names."""
        rec = self.recording
        info = dict(self._info)
        info.update(
            mode=self.mode,
            behaviors=list(rec.behavior_names),
            gains_settable=False,
            emotions=list(rec.emotion_names),
            speeds=[],
            world=self._world,
            world_version=0,
            rows=len(rec),
            end=rec.end,
            summary=finite_or_none(rec.summary),
        )
        return info

    def world_geometry(self) -> dict[str, Any]:
        """The world of the recorded scenario."""
        return self._world

    def data_json(self) -> str:
        """The recorded signals the page draws, column by column, as JSON (built once)."""
        if self._data is None:
            rec = self.recording
            names = set(rec.names)
            layout = self.scenario.sensor_layout()

            def col(name: str) -> list[Any] | None:
                return _column(rec, name) if name in names else None

            data = {
                "t_s": col("t_s"),
                "x_m": col("x_m"),
                "y_m": col("y_m"),
                "heading_rad": col("heading_rad"),
                "steer_rad": [col(f"steer_angle_{i}_rad") for i in range(1, 5)],
                "sonar": {
                    "obstacle": [col(f"sonar.{s['name']}_m") for s in layout.get("obstacle", [])],
                    "wall": [col(f"wall_sonar.{s['name']}_m") for s in layout.get("wall", [])],
                },
                "goal_index": col("goal_index"),
                "gains": {b: col(f"gain.{b}") for b in rec.behavior_names},
                "emotions": {e: col(f"emotion.{e}") for e in rec.emotion_names},
                "behaviors": {
                    b: {"steer_rad": col(f"gained.{b}.steer_rad")} for b in rec.behavior_names
                },
                "events": finite_or_none(list(rec.events)),
            }
            self._data = to_json(data)
        return self._data

    def submit(self, command: Command) -> dict[str, Any]:
        """Commands drive a live simulation; a replay has none."""
        raise ConflictError(
            f"command {command.type!r}: this viewer replays a recording; start it with a "
            "scenario to drive a simulation"
        )

    def status(self) -> dict[str, Any]:
        """A fixed status (the replay's position lives in the page)."""
        return {"mode": self.mode, "rows": len(self.recording), "end": self.recording.end}
