"""Recordings in the robotics log formats people already open: MCAP (Foxglove) and rerun.

:func:`to_mcap` writes a :class:`~braitenberg.sim.Recording` as an MCAP file (the ``mcap``
package: ``pip install 'braitenberg[logs]'``) with JSON messages that Foxglove shows without
plugins:

- ``/tf`` (``foxglove.FrameTransform``): ``map`` -> ``odom`` (identity: the simulator's odometry
  is exact) once, and ``odom`` -> ``base_link`` every tick (ROS REP 105 frame names; REP 103
  axes: x forward, y left, z up, angles counter-clockwise);
- ``/odom`` (``foxglove.PoseInFrame``): the body pose in ``odom`` every tick;
- ``/world`` (``foxglove.SceneUpdate``): walls, obstacles and goals in ``map``, once;
- ``/signals/<name>`` (one channel per recorded signal, schema ``braitenberg.Signal``):
  ``{"value": ...}`` every tick, so a plot panel can pick any signal. Sonar ranges
  (``sonar.*_m``, ``wall_sonar.*_m``) follow ROS REP 117 in meaning: where a sensor had no
  echo (it read its maximum range) the value is "no return", written ``{"value": null,
  "no_return": true}`` because JSON has no infinity.

Log times are the simulated times (nanoseconds from 0).

:func:`to_rerun` logs a recording to rerun (the ``rerun-sdk`` package: ``pip install
'braitenberg[rerun]'``): saved as an ``.rrd`` file, or shown in a spawned viewer, on the
timeline ``sim_time``: the world (``world/walls``, ``world/obstacles``, ``world/goals``,
static), the robot's position and trail (``world/robot``, ``world/trail``) and every signal as
a scalar series (``signals/<name>``; a sonar's "no return" is +inf, as ROS REP 117 has it).
"""

from __future__ import annotations

import json
import math
import os
from typing import Any

__all__ = ["RerunLive", "to_mcap", "to_rerun"]

_NS = 1_000_000_000

_SIGNAL_SCHEMA = {
    "title": "braitenberg.Signal",
    "type": "object",
    "properties": {"value": {"type": ["number", "null"]},
                   "no_return": {"type": "boolean"}},
}
_TIME = {"type": "object", "properties": {"sec": {"type": "integer"},
                                          "nsec": {"type": "integer"}}}
_VEC3 = {"type": "object", "properties": {k: {"type": "number"} for k in "xyz"}}
_QUAT = {"type": "object", "properties": {k: {"type": "number"} for k in "xyzw"}}
_POSE = {"type": "object", "properties": {"position": _VEC3, "orientation": _QUAT}}
_SCHEMAS: dict[str, dict[str, Any]] = {
    "foxglove.FrameTransform": {
        "title": "foxglove.FrameTransform", "type": "object",
        "properties": {"timestamp": _TIME, "parent_frame_id": {"type": "string"},
                       "child_frame_id": {"type": "string"}, "translation": _VEC3,
                       "rotation": _QUAT}},
    "foxglove.PoseInFrame": {
        "title": "foxglove.PoseInFrame", "type": "object",
        "properties": {"timestamp": _TIME, "frame_id": {"type": "string"}, "pose": _POSE}},
    "foxglove.SceneUpdate": {
        "title": "foxglove.SceneUpdate", "type": "object",
        "properties": {"deletions": {"type": "array"}, "entities": {"type": "array"}}},
}


def _stamp(t_s: float) -> dict[str, int]:
    ns = int(round(t_s * _NS))
    return {"sec": ns // _NS, "nsec": ns % _NS}


def _yaw(theta: float) -> dict[str, float]:
    return {"x": 0.0, "y": 0.0, "z": math.sin(theta / 2.0), "w": math.cos(theta / 2.0)}


def _scene(geometry: dict[str, Any]) -> dict[str, Any]:
    """Walls as lines, obstacles as cylinders (or polygon outlines), goals as discs."""
    ts = _stamp(0.0)
    grey = {"r": 0.2, "g": 0.2, "b": 0.2, "a": 1.0}
    entities: list[dict[str, Any]] = []
    lines = [{"type": 0, "pose": {"position": {"x": 0, "y": 0, "z": 0},
                                  "orientation": _yaw(0.0)},
              "thickness": 0.05, "scale_invariant": False,
              "points": [{"x": a[0], "y": a[1], "z": 0.0}, {"x": b[0], "y": b[1], "z": 0.0}],
              "color": grey, "colors": [], "indices": []}
             for a, b in geometry.get("walls", [])]
    entities.append({"timestamp": ts, "frame_id": "map", "id": "walls", "lifetime": _stamp(0),
                     "frame_locked": False, "metadata": [], "lines": lines})
    for i, o in enumerate(geometry.get("obstacles", [])):
        e: dict[str, Any] = {"timestamp": ts, "frame_id": "map", "id": f"obstacle_{i}",
                             "lifetime": _stamp(0), "frame_locked": False, "metadata": []}
        if o.get("points"):
            pts = [{"x": p[0], "y": p[1], "z": 0.0} for p in o["points"]]
            e["lines"] = [{"type": 1, "pose": {"position": {"x": 0, "y": 0, "z": 0},
                                               "orientation": _yaw(0.0)},
                           "thickness": 0.05, "scale_invariant": False, "points": pts,
                           "color": grey, "colors": [], "indices": []}]
        else:
            d = 2.0 * float(o.get("radius") or 0.05)
            cx, cy = o["center"]
            e["cylinders"] = [{"pose": {"position": {"x": cx, "y": cy, "z": 0.25},
                                        "orientation": _yaw(0.0)},
                               "size": {"x": d, "y": d, "z": 0.5}, "bottom_scale": 1.0,
                               "top_scale": 1.0, "color": grey}]
        entities.append(e)
    for i, g in enumerate(geometry.get("goals", [])):
        d = 2.0 * float(g["radius"])
        entities.append({"timestamp": ts, "frame_id": "map", "id": f"goal_{i}",
                         "lifetime": _stamp(0), "frame_locked": False, "metadata": [],
                         "cylinders": [{"pose": {"position": {"x": g["at"][0], "y": g["at"][1],
                                                              "z": 0.005},
                                                 "orientation": _yaw(0.0)},
                                        "size": {"x": d, "y": d, "z": 0.01},
                                        "bottom_scale": 1.0, "top_scale": 1.0,
                                        "color": {"r": 0.1, "g": 0.7, "b": 0.2, "a": 0.5}}]})
    return {"deletions": [], "entities": entities}


def _max_ranges(rec: Any) -> dict[str, float]:
    """The maximum range of every sonar signal (``sonar.<name>_m``), from the scenario."""
    out: dict[str, float] = {}
    scn = getattr(rec, "scenario", None)
    if scn is None:
        return out
    try:
        from braitenberg import sim

        s = sim.Simulation(scn, record=False)
        state = s.state()
        for prefix, readings in (("sonar", state.get("obstacle_sonars", [])),
                                 ("wall_sonar", state.get("wall_sonars", []))):
            for r in readings:
                out[f"{prefix}.{r['name']}_m"] = float(r["max_range_m"])
    except Exception:  # noqa: BLE001 -- no ranges known: no REP 117 marking
        return {}
    return out


def to_mcap(rec: Any, path: str | os.PathLike[str]) -> None:
    """Writes ``rec`` (a :class:`~braitenberg.sim.Recording`) to the MCAP file ``path``
    (see the module docs for the channels).

    Raises:
        ImportError: the ``mcap`` package is missing (``pip install 'braitenberg[logs]'``).
        ValueError: the recording has no ``x_m``/``y_m``/``heading_rad`` signals.
        OSError: the file cannot be written.
    """
    try:
        from mcap.writer import Writer
    except ImportError as e:
        raise ImportError("to_mcap needs the mcap package: pip install 'braitenberg[logs]'"
                          ) from e
    for n in ("x_m", "y_m", "heading_rad"):
        if n not in rec.names:
            raise ValueError(f"to_mcap: the recording has no {n!r} signal (record the run "
                             "with its posture; sim.run_batch(signals=...) must keep it)")
    t = [float(v) for v in rec.t]
    x, y, th = (rec[n] for n in ("x_m", "y_m", "heading_rad"))
    max_range = _max_ranges(rec)
    geometry: dict[str, Any] = {}
    if getattr(rec, "scenario", None) is not None:
        from braitenberg import sim

        geometry = sim.Simulation(rec.scenario, record=False).world_geometry()
    with open(path, "wb") as stream:
        w = Writer(stream)
        w.start(profile="", library="braitenberg")
        schema_ids = {name: w.register_schema(name=name, encoding="jsonschema",
                                               data=json.dumps(s).encode())
                      for name, s in _SCHEMAS.items()}
        sig_schema = w.register_schema(name="braitenberg.Signal", encoding="jsonschema",
                                       data=json.dumps(_SIGNAL_SCHEMA).encode())
        tf = w.register_channel(topic="/tf", message_encoding="json",
                                schema_id=schema_ids["foxglove.FrameTransform"])
        odom = w.register_channel(topic="/odom", message_encoding="json",
                                  schema_id=schema_ids["foxglove.PoseInFrame"])
        world = w.register_channel(topic="/world", message_encoding="json",
                                   schema_id=schema_ids["foxglove.SceneUpdate"])
        channels = {n: w.register_channel(topic=f"/signals/{n}", message_encoding="json",
                                          schema_id=sig_schema)
                    for n in rec.names if n != "t_s"}

        def put(channel: int, t_s: float, msg: dict[str, Any], seq: int = 0) -> None:
            ns = int(round(t_s * _NS))
            w.add_message(channel_id=channel, log_time=ns, publish_time=ns, sequence=seq,
                          data=json.dumps(msg, allow_nan=False).encode())

        put(tf, 0.0, {"timestamp": _stamp(0.0), "parent_frame_id": "map",
                      "child_frame_id": "odom", "translation": {"x": 0, "y": 0, "z": 0},
                      "rotation": _yaw(0.0)})
        if geometry:
            put(world, 0.0, _scene(geometry))
        columns = {n: rec[n] for n in channels}
        for k, tk in enumerate(t):
            pose = {"position": {"x": float(x[k]), "y": float(y[k]), "z": 0.0},
                    "orientation": _yaw(float(th[k]))}
            put(tf, tk, {"timestamp": _stamp(tk), "parent_frame_id": "odom",
                         "child_frame_id": "base_link", "translation": pose["position"],
                         "rotation": pose["orientation"]}, k)
            put(odom, tk, {"timestamp": _stamp(tk), "frame_id": "odom", "pose": pose}, k)
            for n, ch in channels.items():
                v = float(columns[n][k])
                msg: dict[str, Any]
                if n in max_range and v >= max_range[n]:
                    msg = {"value": None, "no_return": True}  # REP 117: inf, no echo
                elif math.isfinite(v):
                    msg = {"value": v}
                else:
                    msg = {"value": None}
                put(ch, tk, msg, k)
        w.finish()


def to_rerun(rec: Any, path: str | os.PathLike[str] | None = None, *,
             spawn: bool = False, application_id: str = "braitenberg") -> None:
    """Logs ``rec`` to rerun: saved to the ``.rrd`` file ``path``, and/or shown in a viewer
    started for it (``spawn``); see the module docs for the entities.

    Raises:
        ImportError: the ``rerun-sdk`` package is missing (``pip install 'braitenberg[rerun]'``).
        ValueError: neither ``path`` nor ``spawn``, or no ``x_m``/``y_m`` signals.
    """
    try:
        import rerun as rr
    except ImportError as e:
        raise ImportError("to_rerun needs the rerun-sdk package: pip install "
                          "'braitenberg[rerun]'") from e
    if path is None and not spawn:
        raise ValueError("to_rerun: give a path to save the .rrd to, or spawn=True for a viewer")
    for n in ("x_m", "y_m"):
        if n not in rec.names:
            raise ValueError(f"to_rerun: the recording has no {n!r} signal")
    import numpy as np

    stream = rr.RecordingStream(application_id)
    if path is not None:
        stream.save(os.fspath(path))
    if spawn:
        stream.spawn()
    if getattr(rec, "scenario", None) is not None:
        from braitenberg import sim

        g = sim.Simulation(rec.scenario, record=False).world_geometry()
        if g.get("walls"):
            stream.log("world/walls", rr.LineStrips2D([list(w) for w in g["walls"]]),
                       static=True)
        obstacles = g.get("obstacles", [])
        circles = [o for o in obstacles if not o.get("points")]
        if circles:
            stream.log("world/obstacles",
                       rr.Points2D([o["center"] for o in circles],
                                   radii=[float(o.get("radius") or 0.05) for o in circles]),
                       static=True)
        polygons = [o["points"] + o["points"][:1] for o in obstacles if o.get("points")]
        if polygons:
            stream.log("world/polygons", rr.LineStrips2D(polygons), static=True)
        if g.get("goals"):
            stream.log("world/goals",
                       rr.Points2D([gl["at"] for gl in g["goals"]],
                                   radii=[gl["radius"] for gl in g["goals"]],
                                   colors=[[40, 170, 60]] * len(g["goals"])), static=True)
    t = np.asarray(rec.t, dtype=np.float64)
    times = [rr.TimeColumn("sim_time", duration=t)]
    xy = np.column_stack([np.asarray(rec["x_m"]), np.asarray(rec["y_m"])])
    stream.send_columns("world/robot", indexes=times,
                        columns=rr.Points2D.columns(positions=xy))
    stream.log("world/trail", rr.LineStrips2D([xy]), static=True)
    max_range = _max_ranges(rec)
    for n in rec.names:
        if n == "t_s":
            continue
        v = np.asarray(rec[n], dtype=np.float64)
        if n in max_range:
            v = np.where(v >= max_range[n], np.inf, v)  # REP 117: no return is +inf
        stream.send_columns(f"signals/{n}", indexes=times,
                            columns=rr.Scalars.columns(scalars=v))
    stream.flush()
    if path is not None:
        stream.disconnect()


class RerunLive:
    """Live logging of a :class:`~braitenberg.sim.Simulation` to rerun, what
    ``sim.Simulation(scenario, rerun=...)`` sets up: the world once, then after every
    ``step``/``run_for``/``run`` call the state the simulation is in (robot position on the
    ``sim_time`` timeline, speed, steer, yaw rate, the sonar ranges with +inf for no return).
    Step in small chunks to watch the motion.

    ``target``: ``True`` starts a viewer for it, a path saves an ``.rrd`` file.
    """

    def __init__(self, sim: Any, target: bool | str | os.PathLike[str]) -> None:
        try:
            import rerun as rr
        except ImportError as e:
            raise ImportError("Simulation(rerun=...) needs the rerun-sdk package: pip install "
                              "'braitenberg[rerun]'") from e
        self._rr = rr
        self.stream = rr.RecordingStream("braitenberg")
        if target is True:
            self.stream.spawn()
        elif isinstance(target, (str, os.PathLike)):
            self.stream.save(os.fspath(target))
        else:
            raise TypeError(f"rerun must be True (a viewer) or a path of an .rrd file, got "
                            f"{target!r}")
        g = sim.world_geometry()
        if g.get("walls"):
            self.stream.log("world/walls", rr.LineStrips2D([list(w) for w in g["walls"]]),
                            static=True)
        circles = [o for o in g.get("obstacles", []) if not o.get("points")]
        if circles:
            self.stream.log("world/obstacles", rr.Points2D(
                [o["center"] for o in circles],
                radii=[float(o.get("radius") or 0.05) for o in circles]), static=True)
        if g.get("goals"):
            self.stream.log("world/goals", rr.Points2D(
                [gl["at"] for gl in g["goals"]], radii=[gl["radius"] for gl in g["goals"]],
                colors=[[40, 170, 60]] * len(g["goals"])), static=True)
        self.log(sim)

    def log(self, sim: Any) -> None:
        """Logs the state ``sim`` is in now."""
        rr = self._rr
        st = sim.state()
        self.stream.set_time("sim_time", duration=float(st["t_s"]))
        x, y = (float(v) for v in st["posture"][:2])
        self.stream.log("world/robot", rr.Points2D([[x, y]], radii=[0.1]))
        for k in ("speed_mps", "steer_rad", "yaw_rate_radps"):
            v = st.get("cmd", {}).get(k)
            if v is not None and math.isfinite(float(v)):
                self.stream.log(f"signals/cmd.{k}", rr.Scalars(float(v)))
        for ring in ("obstacle_sonars", "wall_sonars"):
            for r in st.get(ring, []):
                v = math.inf if r.get("no_echo") else float(r["range_m"])
                self.stream.log(f"signals/{ring}.{r['name']}_m", rr.Scalars(v))

    def close(self) -> None:
        """Flushes and ends the stream."""
        self.stream.flush()
        self.stream.disconnect()
