"""Pictures of fuzzy systems and simulation runs (matplotlib).

Every function returns the :class:`matplotlib.figure.Figure` it drew on, draws into ``ax=``
(one panel) or ``axes=`` (the time-series figures, one axes per panel) when given, otherwise
into a new figure, and writes the figure to ``save=`` when a path is given (the format follows
the extension: ``.png``, ``.svg`` or ``.pdf``). :func:`animate` writes a file and returns its
path.

matplotlib is an optional dependency (``pip install braitenberg[plot]``); it is imported on
the first call. Without a display (no ``DISPLAY``/``WAYLAND_DISPLAY``, no ``MPLBACKEND``)
the non-interactive Agg backend is selected. New figures are plain
:class:`~matplotlib.figure.Figure` objects on an Agg canvas, never registered with
:mod:`matplotlib.pyplot`, so a loop that draws many pictures keeps no figure alive after the
caller drops it (and pyplot's "more than 20 figures" warning never comes from here). A
notebook displays the returned figure inline; to show one in a pyplot window, draw into
pyplot's axes: ``fig, ax = plt.subplots(); plot.world(rec, ax=ax); plt.show()``.

Fuzzy systems (any :class:`~braitenberg.fuzzy.FuzzySystem`):

- :func:`membership`: the terms of one variable (thesis figures 3-6, 3-9, 3-10, 3-12, 3-17);
  :func:`memberships`: every variable of a system on one figure.
- :func:`control_surface`: one output over two inputs.
- :func:`rule_firing`: for one input, each rule's firing strength, the implied and the
  aggregated output set and the crisp output (figure 3-7).

Simulation runs (:class:`braitenberg.sim.Recording`, :class:`~braitenberg.sim.Scenario`,
:class:`~braitenberg.sim.Simulation`):

- :func:`world`: walls, obstacles and goals, the robot's footprint with its wheel angles,
  its sonar cones and its trail (figures 3-13, 3-16, 3-19, 5-8 .. 5-14).
- :func:`overlay`: the trails of several runs on one world, labelled by a parameter (gain
  sweeps, figures 2-17 and 5-8).
- :func:`timeseries`, :func:`sensor_outputs` (figures 3-11, 3-18), :func:`emotions`
  (figure 5-11) and :func:`kinematics` (figure 5-15: wheel angles, speeds, torques, power).
- :func:`animate`: a run as a GIF (Pillow) or MP4 (ffmpeg: the system's, else the one
  bundled with imageio-ffmpeg) with optional trail.
"""

from __future__ import annotations

import math
import os
import re
import shutil
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Union

import numpy as np

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "animate",
    "control_surface",
    "emotions",
    "kinematics",
    "membership",
    "membership_degrees",
    "memberships",
    "overlay",
    "rule_firing",
    "sensor_outputs",
    "timeseries",
    "world",
]

PathLike = Union[str, "os.PathLike[str]"]

_INSTALL_HINT = (
    "braitenberg.plot needs matplotlib, which is not installed; "
    "install it with `pip install braitenberg[plot]` (or `pip install matplotlib`)"
)
_SAVE_FORMATS = (".png", ".svg", ".pdf")
# Wheel positions of the thesis robot (table 5-1), used when a recording has wheel angles
# but no chassis is at hand; body frame [m], wheels 1 front left .. 4 front right.
_DEFAULT_WHEEL_RADIUS_M = 0.2


def _mpl() -> Any:
    """Imports matplotlib (selecting Agg without a display) or raises a clear ImportError."""
    try:
        import matplotlib
    except ImportError as e:  # pragma: no cover - exercised only without matplotlib
        raise ImportError(_INSTALL_HINT) from e
    if (
        "matplotlib.pyplot" not in sys.modules
        and not os.environ.get("MPLBACKEND")
        and not os.environ.get("DISPLAY")
        and not os.environ.get("WAYLAND_DISPLAY")
        and sys.platform not in ("darwin", "win32")
    ):
        matplotlib.use("Agg")
    return matplotlib


def _new_figure(figsize: tuple[float, float]) -> Figure:
    """A new free-standing figure on an Agg canvas (not registered with pyplot)."""
    _mpl()
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize)
    FigureCanvasAgg(fig)
    return fig


def _figure_and_axes(ax: Axes | None, figsize: tuple[float, float]) -> tuple[Figure, Axes]:
    if ax is not None:
        return ax.figure, ax  # type: ignore[return-value]
    fig = _new_figure(figsize)
    return fig, fig.add_subplot()


def _finish(fig: Figure, save: PathLike | None, dpi: int = 110) -> Figure:
    """Writes ``fig`` to ``save`` (by extension) and returns it."""
    if save is not None:
        path = Path(save)
        suffix = path.suffix.lower()
        if suffix not in _SAVE_FORMATS:
            raise ValueError(
                f"save={str(path)!r}: unknown image format {suffix or '(no extension)'!r}; "
                f"use one of {', '.join(_SAVE_FORMATS)}"
            )
        if not path.parent.is_dir():
            raise FileNotFoundError(
                f"save={str(path)!r}: folder {str(path.parent)!r} does not exist; create it first"
            )
        fig.savefig(path, dpi=dpi, bbox_inches="tight")
    return fig


# --- fuzzy systems ----------------------------------------------------------------------------


def _variable(system: Any, name: str) -> tuple[str, dict[str, Any]]:
    """``(role, description)`` of the variable ``name`` of ``system``."""
    d = system.to_dict()
    for role in ("input", "output"):
        for v in d[role + "s"]:
            if v["name"] == name:
                return role, v
    names = [v["name"] for v in d["inputs"]] + [v["name"] for v in d["outputs"]]
    raise ValueError(
        f"system {system.name!r} has no variable {name!r}; its variables are {', '.join(names)}"
    )


_POINT_TERMS = ("singleton", "constant")


def membership_degrees(
    system: Any, variable: str, xs: Sequence[float] | np.ndarray
) -> dict[str, np.ndarray]:
    """The degree of every term of ``variable`` at each of ``xs``, computed by the engine.

    Works for inputs and outputs (Mamdani). Sugeno consequents (``constant``, ``linear``) and
    singletons have no curve and are left out (:func:`membership` draws them as stems).

    Returns ``{term name: float64 array like xs}``.
    """
    from braitenberg.fuzzy import FuzzySystem

    _, v = _variable(system, variable)
    terms = [t for t in v["terms"] if t["type"] not in _POINT_TERMS + ("linear",)]
    xs = np.asarray(xs, dtype=np.float64)
    if not terms:
        return {}
    probe_input = {
        "name": v["name"],
        "universe": v["universe"],
        "terms": terms,
        "out_of_range": "allow",
    }
    probe = FuzzySystem.from_dict(
        {
            "name": "probe",
            "inputs": [probe_input],
            "outputs": [
                {
                    "name": "probe_out",
                    "universe": {"min": 0.0, "max": 1.0},
                    "terms": [{"name": "one", "type": "triangle", "left": 0.0, "peak": 0.5,
                               "right": 1.0}],
                    "no_rule_fired": {"default": 0.0},
                }
            ],
            "rules": [f"if {v['name']} is {t['name']} then probe_out is one" for t in terms],
        }
    )
    out = np.empty((len(terms), xs.size))
    for k, x in enumerate(xs.ravel()):
        probe.evaluate_values((float(x),))
        out[:, k] = probe.firing_strengths()
    return {t["name"]: out[i].reshape(xs.shape) for i, t in enumerate(terms)}


def _universe(v: Mapping[str, Any]) -> tuple[float, float]:
    u = v["universe"]
    return float(u["min"]), float(u["max"])


def membership(
    system: Any,
    variable: str,
    *,
    points: int = 801,
    ax: Axes | None = None,
    save: PathLike | None = None,
    title: str | None = None,
    mark: float | None = None,
) -> Figure:
    """The membership functions of one variable of ``system`` (figures 3-6, 3-9, 3-10, 3-12).

    Args:
        system: a :class:`~braitenberg.fuzzy.FuzzySystem`.
        variable: the name of an input or an output.
        points: samples across the universe.
        mark: an optional crisp value to mark with a vertical line and its degrees.
    """
    if points < 2:
        raise ValueError(f"points must be at least 2, got {points}")
    role, v = _variable(system, variable)
    lo, hi = _universe(v)
    fig, ax = _figure_and_axes(ax, (6.0, 2.8))
    xs = np.linspace(lo, hi, points)
    for name, mu in membership_degrees(system, variable, xs).items():
        ax.plot(xs, mu, label=name, lw=1.8)
    for t in v["terms"]:
        if t["type"] in _POINT_TERMS:
            at = float(t["value"])
            ax.vlines([at], 0, 1, lw=2.2, colors="C7")
            ax.plot([at], [1], "o", label=f"{t['name']} ({t['type']})")
    if mark is not None:
        ax.axvline(mark, color="k", ls="--", lw=1)
        for name, mu in membership_degrees(system, variable, [mark]).items():
            ax.annotate(f"{name} {float(mu[0]):.2f}", (mark, float(mu[0])), fontsize=8,
                        xytext=(4, 0), textcoords="offset points")
    ax.set_xlim(lo, hi)
    ax.set_ylim(-0.02, 1.08)
    ax.set_xlabel(f"{variable} ({role})")
    ax.set_ylabel("degree")
    ax.set_title(title if title is not None else f"{system.name}: {variable}")
    ax.legend(fontsize=8, loc="best", ncol=min(5, max(1, len(v["terms"]))))
    ax.grid(alpha=0.3)
    return _finish(fig, save)


def memberships(
    system: Any,
    variables: Sequence[str] | None = None,
    *,
    points: int = 801,
    save: PathLike | None = None,
    title: str | None = None,
    ncols: int = 2,
) -> Figure:
    """Every variable of ``system`` (or those named), one panel each (figures 3-12, 3-17)."""
    if variables is None:
        variables = list(system.inputs) + list(system.outputs)
    if not variables:
        raise ValueError("memberships: no variables to draw")
    n = len(variables)
    ncols = max(1, min(ncols, n))
    nrows = math.ceil(n / ncols)
    fig = _new_figure((5.2 * ncols, 2.6 * nrows))
    for i, name in enumerate(variables):
        ax = fig.add_subplot(nrows, ncols, i + 1)
        membership(system, name, points=points, ax=ax, title=name)
    fig.suptitle(title if title is not None else system.name)
    fig.tight_layout()
    return _finish(fig, save)


def _input_vector(system: Any, values: Mapping[str, float]) -> np.ndarray:
    names = list(system.inputs)
    unknown = [k for k in values if k not in system.inputs]
    if unknown:
        raise ValueError(
            f"system {system.name!r} has no input {unknown[0]!r}; its inputs are {', '.join(names)}"
        )
    vec = np.empty(len(names))
    for i, name in enumerate(names):
        lo, hi = system.inputs[name]
        vec[i] = float(values[name]) if name in values else 0.5 * (lo + hi)
    return vec


def control_surface(
    system: Any,
    x: str | None = None,
    y: str | None = None,
    *,
    output: str | None = None,
    fixed: Mapping[str, float] | None = None,
    points: int = 41,
    ax: Axes | None = None,
    save: PathLike | None = None,
    title: str | None = None,
) -> Figure:
    """The crisp ``output`` over a grid of the inputs ``x`` and ``y`` (a 3-D surface).

    Other inputs are held at ``fixed`` (default: the middle of their universe). ``x``, ``y``
    and ``output`` default to the first two inputs and the first output. Given a 2-D ``ax``,
    a filled contour plot is drawn instead.
    """
    names = list(system.inputs)
    if len(names) < 2:
        raise ValueError(f"control_surface needs a system with two inputs; {system.name!r} has "
                         f"{len(names)}")
    x = names[0] if x is None else x
    y = names[1] if y is None else y
    outs = list(system.outputs)
    output = outs[0] if output is None else output
    for n in (x, y):
        if n not in system.inputs:
            raise ValueError(f"system {system.name!r} has no input {n!r}; its inputs are "
                             f"{', '.join(names)}")
    if output not in system.outputs:
        raise ValueError(f"system {system.name!r} has no output {output!r}; its outputs are "
                         f"{', '.join(outs)}")
    if points < 2:
        raise ValueError(f"points must be at least 2, got {points}")
    base = _input_vector(system, fixed or {})
    (x_lo, x_hi), (y_lo, y_hi) = system.inputs[x], system.inputs[y]
    xs = np.linspace(float(x_lo), float(x_hi), points)
    ys = np.linspace(float(y_lo), float(y_hi), points)
    gx, gy = np.meshgrid(xs, ys)
    rows = np.tile(base, (gx.size, 1))
    rows[:, names.index(x)] = gx.ravel()
    rows[:, names.index(y)] = gy.ravel()
    z = system.copy().evaluate_array(rows)[:, outs.index(output)].reshape(gx.shape)
    if ax is None:
        fig = _new_figure((6.0, 4.6))
        ax3 = fig.add_subplot(projection="3d")
        ax3.plot_surface(gx, gy, z, cmap="viridis", linewidth=0, antialiased=True)
        ax3.set_zlabel(output)
        ax = ax3
    else:
        fig = ax.figure  # type: ignore[assignment]
        if getattr(ax, "name", "") == "3d":
            ax.plot_surface(gx, gy, z, cmap="viridis", linewidth=0)  # type: ignore[attr-defined]
        else:
            cs = ax.contourf(gx, gy, z, levels=20, cmap="viridis")
            fig.colorbar(cs, ax=ax, label=output)
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    ax.set_title(title if title is not None else f"{system.name}: {output}({x}, {y})")
    return _finish(fig, save)


_CONSEQUENT = re.compile(r"\bthen\b(.*)$", re.IGNORECASE)
_ASSIGN = re.compile(r"^\s*(\w+)\s+is\s+(\w+)\s*(?:with\s+([0-9.eE+-]+))?\s*$", re.IGNORECASE)


def _consequents(rule: str) -> list[tuple[str, str, float]]:
    """``[(output, term, weight)]`` of a rule's plain consequents (hedged ones are skipped)."""
    m = _CONSEQUENT.search(rule)
    if not m:
        return []
    out = []
    for part in re.split(r"\band\b", m.group(1), flags=re.IGNORECASE):
        a = _ASSIGN.match(part)
        if a:
            out.append((a.group(1), a.group(2), float(a.group(3)) if a.group(3) else 1.0))
    return out


def rule_firing(
    system: Any,
    inputs: Mapping[str, float],
    *,
    output: str | None = None,
    points: int = 801,
    ax: Axes | Sequence[Axes] | None = None,
    save: PathLike | None = None,
    title: str | None = None,
) -> Figure:
    """One evaluation of ``system`` at ``inputs``: each rule's firing strength (left), each
    rule's implied set, the aggregated set and the crisp value of ``output`` (right).

    The inference view of figure 3-7. Inputs not given take the middle of their universe.
    ``ax`` may be a pair ``(strengths_ax, output_ax)`` or one axes for the output panel only.
    """
    outs = list(system.outputs)
    output = outs[0] if output is None else output
    if output not in system.outputs:
        raise ValueError(f"system {system.name!r} has no output {output!r}; its outputs are "
                         f"{', '.join(outs)}")
    sys_ = system.copy()
    vec = _input_vector(sys_, inputs)
    crisp = sys_.evaluate_values(vec)[outs.index(output)]
    strengths = np.asarray(sys_.firing_strengths(), dtype=float)
    rules = sys_.rules
    lo, hi = sys_.outputs[output]
    xs = np.linspace(lo, hi, points)
    aggregated = np.asarray(sys_.aggregated_set(output, xs), dtype=float)
    if ax is None:
        fig = _new_figure((11.0, max(3.2, 0.28 * len(rules) + 1.2)))
        ax_rules: Axes | None = fig.add_subplot(1, 2, 1)
        ax_out = fig.add_subplot(1, 2, 2)
    elif isinstance(ax, Sequence):
        ax_rules, ax_out = ax[0], ax[1]
        fig = ax_out.figure  # type: ignore[assignment]
    else:
        ax_rules, ax_out = None, ax
        fig = ax.figure  # type: ignore[assignment]
    if ax_rules is not None:
        ypos = np.arange(len(rules))[::-1]
        ax_rules.barh(ypos, strengths, color=["C1" if s > 0 else "C7" for s in strengths])
        ax_rules.set_yticks(ypos)
        ax_rules.set_yticklabels([f"{i + 1}. {r}" for i, r in enumerate(rules)], fontsize=7)
        ax_rules.set_xlim(0, 1.05)
        ax_rules.set_xlabel("firing strength")
        ax_rules.set_title("rules")
        ax_rules.grid(axis="x", alpha=0.3)
    degrees = membership_degrees(sys_, output, xs)
    implication = sys_.to_dict()["operators"].get("implication", "minimum")
    for i, rule in enumerate(rules):
        if strengths[i] <= 0:
            continue
        for out_name, term, weight in _consequents(rule):
            if out_name != output or term not in degrees:
                continue
            w = strengths[i] * weight
            implied = degrees[term] * w if implication == "product" else np.minimum(
                degrees[term], w)
            ax_out.fill_between(xs, implied, alpha=0.25, label=f"rule {i + 1}: {term} ({w:.2f})")
    ax_out.plot(xs, aggregated, color="k", lw=1.6, label="aggregated")
    ax_out.axvline(crisp, color="C3", lw=2, label=f"{output} = {crisp:.4g}")
    ax_out.set_xlim(lo, hi)
    ax_out.set_ylim(0, 1.05)
    ax_out.set_xlabel(output)
    ax_out.set_ylabel("degree")
    ax_out.legend(fontsize=7, loc="best")
    shown = ", ".join(f"{n}={vec[i]:.3g}" for i, n in enumerate(sys_.inputs))
    ax_out.set_title(title if title is not None else f"{sys_.name}: {shown}")
    if ax is None:
        fig.tight_layout()
    return _finish(fig, save)


# --- simulation runs --------------------------------------------------------------------------


def _geometry(source: Any) -> dict[str, Any]:
    """World geometry of a Scenario, Simulation, Recording (its scenario) or geometry dict."""
    if isinstance(source, Mapping):
        return dict(source)
    if hasattr(source, "world_geometry"):
        return dict(source.world_geometry())
    scn = getattr(source, "scenario", None)
    if scn is not None and hasattr(scn, "world_geometry"):
        return dict(scn.world_geometry())
    raise TypeError(
        f"cannot draw a world from {type(source).__name__}: pass a Scenario, Simulation, "
        "Recording with a scenario, or a world_geometry() dict"
    )


def _scenario_of(source: Any) -> Any:
    if hasattr(source, "sensor_layout"):
        return source
    return getattr(source, "scenario", None)


def _draw_geometry(ax: Axes, geom: Mapping[str, Any]) -> None:
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Circle, Polygon

    walls = geom.get("walls") or []
    if walls:
        segments = list(np.asarray(walls, dtype=float))
        ax.add_collection(LineCollection(segments, colors="0.15", lw=2.2, zorder=2))
    for ob in geom.get("obstacles") or []:
        kind = ob.get("kind")
        if kind == "polygon":
            ax.add_patch(Polygon(np.asarray(ob["points"], dtype=float), closed=True, fc="0.55",
                                 ec="0.2", zorder=2))
        else:
            cx, cy = ob["center"]
            r = float(ob.get("radius") or 0.0)
            ax.add_patch(Circle((cx, cy), max(r, 0.05), fc="0.25" if kind == "point" else "0.55",
                                ec="0.1", zorder=3))
            if kind == "point":
                ax.plot([cx], [cy], marker="o", ms=6, color="0.2", zorder=3)
    for i, g in enumerate(geom.get("goals") or []):
        gx, gy = g["at"]
        ax.add_patch(Circle((gx, gy), float(g.get("radius") or 0.0), fc="none", ec="C2",
                            ls="--", lw=1.2, zorder=2))
        ax.plot([gx], [gy], marker="*", ms=13, color="C2", zorder=4,
                label="goal" if i == 0 else None)
    for t in geom.get("targets") or []:
        at = t.get("position") or t.get("at") or t.get("at_m")
        if at is not None:
            ax.plot([at[0]], [at[1]], marker="P", ms=10, color="C4", zorder=4)
    bounds = geom.get("bounds")
    if bounds is not None and all(math.isfinite(float(b)) for b in bounds):
        xmin, ymin, xmax, ymax = (float(b) for b in bounds)
        pad = 0.03 * max(xmax - xmin, ymax - ymin, 1.0)
        ax.set_xlim(xmin - pad, xmax + pad)
        ax.set_ylim(ymin - pad, ymax + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")


def _wheel_positions(scenario: Any) -> np.ndarray:
    """Body-frame wheel contact points [m], shape (4, 2): the thesis chassis (table 5-1)."""
    try:
        from braitenberg.robot import Chassis

        return np.asarray(Chassis.thesis().wheel_positions_m, dtype=float)
    except Exception:  # pragma: no cover - the robot bindings are part of the package
        return np.array([[0.16, 0.135], [-0.16, 0.135], [-0.16, -0.135], [0.16, -0.135]])


def _draw_robot(
    ax: Axes,
    posture: Sequence[float],
    *,
    radius_m: float,
    steer_rad: Sequence[float] | None,
    wheels_m: np.ndarray | None,
    color: str = "C0",
) -> list[Any]:
    """Footprint, heading and wheels at ``posture``; returns the artists."""
    from matplotlib.patches import Circle

    x, y, th = (float(p) for p in posture)
    artists: list[Any] = []
    body = Circle((x, y), radius_m, fc=color, ec="k", alpha=0.35, zorder=5)
    ax.add_patch(body)
    artists.append(body)
    (head,) = ax.plot([x, x + radius_m * math.cos(th)], [y, y + radius_m * math.sin(th)],
                      color="k", lw=1.5, zorder=6)
    artists.append(head)
    if steer_rad is not None and wheels_m is not None:
        c, s = math.cos(th), math.sin(th)
        half = _DEFAULT_WHEEL_RADIUS_M * 0.6
        for (bx, by), beta in zip(wheels_m, steer_rad):
            wx, wy = x + c * bx - s * by, y + s * bx + c * by
            a = th + float(beta)
            (w,) = ax.plot([wx - half * math.cos(a), wx + half * math.cos(a)],
                           [wy - half * math.sin(a), wy + half * math.sin(a)],
                           color="k", lw=3.2, solid_capstyle="butt", zorder=6)
            artists.append(w)
    return artists


def _draw_cones(ax: Axes, cones: Sequence[Mapping[str, Any]], color: str) -> list[Any]:
    """Sonar cones: each ``{x_m, y_m, angle_rad (world), beam_rad, range_m, max_range_m}``."""
    from matplotlib.patches import Wedge

    artists = []
    for c in cones:
        rng = float(c["range_m"])
        if not math.isfinite(rng):
            continue
        max_r = float(c.get("max_range_m", rng))
        echo = rng < max_r - 1e-9
        half = math.degrees(max(float(c["beam_rad"]), math.radians(1.0))) / 2
        mid = math.degrees(float(c["angle_rad"]))
        wedge = Wedge((float(c["x_m"]), float(c["y_m"])), rng, mid - half, mid + half,
                      fc=color, ec=color, alpha=0.28 if echo else 0.07, lw=0.6, zorder=3)
        ax.add_patch(wedge)
        artists.append(wedge)
    return artists


def _recording_cones(rec: Any, k: int, layout: Mapping[str, Any]) -> dict[str, list[dict]]:
    """Sonar cones of tick ``k`` of a recording, in the world frame."""
    x, y, th = (float(rec[n][k]) for n in ("x_m", "y_m", "heading_rad"))
    c, s = math.cos(th), math.sin(th)
    out: dict[str, list[dict]] = {}
    for ring, prefix in (("obstacle", "sonar."), ("wall", "wall_sonar.")):
        cones = []
        for sn in layout.get(ring) or []:
            signal = f"{prefix}{sn['name']}_m"
            if signal not in rec.names:
                continue
            bx, by = float(sn.get("x_m", 0.0)), float(sn.get("y_m", 0.0))
            cones.append({
                "x_m": x + c * bx - s * by,
                "y_m": y + s * bx + c * by,
                "angle_rad": th + float(sn["angle_rad"]),
                "beam_rad": float(sn["beam_rad"]),
                "max_range_m": float(sn["max_range_m"]),
                "range_m": float(rec[signal][k]),
            })
        out[ring] = cones
    return out


def _steer_at(rec: Any, k: int) -> list[float] | None:
    names = [f"steer_angle_{i}_rad" for i in range(1, 5)]
    if all(n in rec.names for n in names):
        return [float(rec[n][k]) for n in names]
    return None


def _draw_events(ax: Axes, rec: Any) -> None:
    hits = [e for e in rec.events if e.get("kind") == "collision"]
    if hits:
        pts = np.array([e.get("at_m", e.get("robot_m", [np.nan, np.nan])) for e in hits], float)
        ax.plot(pts[:, 0], pts[:, 1], "x", color="C3", ms=10, mew=2.5, zorder=7,
                label=f"collision ({len(hits)})")


def world(
    source: Any,
    *,
    recording: Any = None,
    state: Mapping[str, Any] | None = None,
    at: int | None = -1,
    trail: bool = True,
    robot: bool = True,
    sensors: bool = True,
    ax: Axes | None = None,
    save: PathLike | None = None,
    title: str | None = None,
    color: str = "C0",
) -> Figure:
    """The world with walls, obstacles and goals, and the robot (figures 3-13, 5-8 .. 5-14).

    Args:
        source: a :class:`~braitenberg.sim.Recording` (its scenario gives the world), a
            :class:`~braitenberg.sim.Scenario`, a :class:`~braitenberg.sim.Simulation` (its
            current world and :meth:`~braitenberg.sim.Simulation.state`), or a
            ``world_geometry()`` dict.
        recording: the run to draw when ``source`` is not itself a recording.
        state: a ``Simulation.state()`` snapshot to draw the robot from (its sonar cones
            come in world coordinates); default the Simulation's own state.
        at: the tick of the recording at which the robot and its cones are drawn (default the
            last; ``None`` draws no robot from the recording).
        trail: draw the path of the body origin; collisions are marked with a red cross.
        robot: draw the footprint, heading and wheel angles.
        sensors: draw the sonar cones (obstacle ring blue, wall sensors orange), each as
            long as its reading.
    """
    if recording is None and hasattr(source, "events") and hasattr(source, "names"):
        recording = source
    if state is None and hasattr(source, "state") and callable(source.state):
        state = source.state()
    geom = _geometry(source)
    scenario = _scenario_of(source if recording is None else recording) or _scenario_of(source)
    radius = float(getattr(scenario, "footprint_radius_m", 0.35) or 0.35)
    fig, ax = _figure_and_axes(ax, (6.2, 6.0))
    _draw_geometry(ax, geom)
    wheels = _wheel_positions(scenario)
    if recording is not None and len(recording) > 0:
        if trail:
            ax.plot(recording["x_m"], recording["y_m"], color=color, lw=1.4, zorder=4,
                    label="trail")
            ax.plot([recording["x_m"][0]], [recording["y_m"][0]], "o", color=color, ms=5,
                    zorder=4)
            _draw_events(ax, recording)
        if at is not None and state is None:
            k = at % len(recording)
            if sensors and scenario is not None:
                layout = scenario.sensor_layout()
                cones = _recording_cones(recording, k, layout)
                _draw_cones(ax, cones.get("obstacle", []), "C0")
                _draw_cones(ax, cones.get("wall", []), "C1")
            if robot:
                posture = [float(recording[n][k]) for n in ("x_m", "y_m", "heading_rad")]
                _draw_robot(ax, posture, radius_m=radius, steer_rad=_steer_at(recording, k),
                            wheels_m=wheels, color=color)
    if state is not None:
        if sensors:
            _draw_cones(ax, state.get("obstacle_sonars") or [], "C0")
            _draw_cones(ax, state.get("wall_sonars") or [], "C1")
        if robot:
            _draw_robot(ax, state["posture"], radius_m=radius,
                        steer_rad=state.get("steer_angles_rad"), wheels_m=wheels, color=color)
    if title is None:
        name = getattr(scenario, "name", None)
        title = (name or "world") if recording is None else _run_title(recording, name)
    ax.set_title(title, fontsize=10)
    handles, labels = ax.get_legend_handles_labels()
    if labels:
        ax.legend(fontsize=8, loc="upper right")
    return _finish(fig, save)


def _run_title(rec: Any, name: str | None) -> str:
    s = rec.summary
    bits = [name or "run", f"{float(s.get('duration_s', 0.0)):.1f} s", str(s.get("end", ""))]
    if s.get("collisions"):
        bits.append(f"{s['collisions']} collision(s)")
    if s.get("goals_reached"):
        bits.append(f"{s['goals_reached']} goal(s)")
    return ", ".join(bits)


def _lookup(d: Any, path: str) -> Any:
    """The value at a dotted/indexed path (``gains.avoid_obstacle``, ``behaviors[1].variant``)."""
    node = d
    for key in re.findall(r"[^.\[\]]+", path):
        if isinstance(node, Mapping):
            if key not in node:
                return None
            node = node[key]
        elif isinstance(node, Sequence) and not isinstance(node, str) and key.isdigit():
            i = int(key)
            if i >= len(node):
                return None
            node = node[i]
        else:
            return None
    return node


def overlay(
    runs: Any,
    *,
    labels: Sequence[str] | None = None,
    param: str | None = None,
    ax: Axes | None = None,
    save: PathLike | None = None,
    title: str | None = None,
    robot: bool = True,
) -> Figure:
    """The trails of several runs on the world of the first (gain sweeps: figures 2-17, 5-8).

    ``runs`` is a list of recordings or a :class:`~braitenberg.sim.SweepResult` (then the
    legend shows its parameters). Otherwise the legend shows ``labels``, or the value of
    ``param`` (a dotted path into each run's scenario, e.g. ``"gains.wall_following"``).
    """
    params: list[Mapping[str, Any]] | None = None
    if hasattr(runs, "recordings") and hasattr(runs, "params"):
        params = list(runs.params)
        runs = list(runs.recordings)
    runs = list(runs)
    if not runs:
        raise ValueError("overlay: no runs to draw")
    if labels is not None and len(labels) != len(runs):
        raise ValueError(f"overlay: {len(labels)} labels for {len(runs)} runs")
    fig, ax = _figure_and_axes(ax, (6.2, 6.0))
    _draw_geometry(ax, _geometry(runs[0]))
    radius = float(getattr(runs[0].scenario, "footprint_radius_m", 0.35) or 0.35)
    for i, rec in enumerate(runs):
        if labels is not None:
            label = labels[i]
        elif param is not None:
            value = _lookup(rec.scenario.to_dict(), param) if rec.scenario is not None else None
            label = f"{param} = {value}"
        elif params is not None:
            label = ", ".join(f"{k} = {v}" for k, v in params[i].items())
        else:
            label = f"run {i + 1}"
        color = f"C{i % 10}"
        s = rec.summary
        ax.plot(rec["x_m"], rec["y_m"], color=color, lw=1.5, zorder=4,
                label=f"{label} ({s.get('end', '')})")
        hits = [e for e in rec.events if e.get("kind") == "collision"]
        for e in hits:
            at = e.get("at_m", e.get("robot_m"))
            ax.plot([at[0]], [at[1]], "x", color=color, ms=10, mew=2.5, zorder=7)
        if robot and len(rec):
            from matplotlib.patches import Circle

            ax.add_patch(Circle((float(rec["x_m"][-1]), float(rec["y_m"][-1])), radius,
                                fc=color, ec="k", alpha=0.3, zorder=5))
    ax.legend(fontsize=8, loc="upper right")
    ax.set_title(title if title is not None else (getattr(runs[0].scenario, "name", "") or
                                                  "runs"), fontsize=10)
    return _finish(fig, save)


def _signal(rec: Any, name: str) -> np.ndarray:
    if name not in rec.names:
        close = [n for n in rec.names if name.split(".")[-1].split("_")[0] in n][:6]
        hint = f"; similar: {', '.join(close)}" if close else ""
        raise ValueError(f"the recording has no signal {name!r}{hint} (see Recording.names)")
    return np.asarray(rec[name], dtype=float)


def timeseries(
    rec: Any,
    groups: Sequence[str | Sequence[str]],
    *,
    titles: Sequence[str] | None = None,
    ylabels: Sequence[str] | None = None,
    save: PathLike | None = None,
    axes: Sequence[Axes] | None = None,
    title: str | None = None,
    events: bool = True,
) -> Figure:
    """Signals of a recording over time, one panel per group of signal names.

    ``groups`` is a list whose items are a signal name or a list of names drawn together
    (``[["sonar.left_m", "sonar.right_m"], "raw.avoid_obstacle.steer_rad"]``). Goals reached
    are marked with green and collisions with red vertical lines when ``events``.
    """
    if not groups:
        raise ValueError("timeseries: no signals to draw")
    if titles is not None and len(titles) != len(groups):
        raise ValueError(f"timeseries: {len(titles)} titles for {len(groups)} panels")
    t = np.asarray(rec.t, dtype=float)
    if axes is None:
        fig = _new_figure((8.0, 1.9 * len(groups) + 0.6))
        axs = [fig.add_subplot(len(groups), 1, i + 1) for i in range(len(groups))]
        for a in axs[1:]:
            a.sharex(axs[0])
    else:
        if len(axes) != len(groups):
            raise ValueError(f"timeseries: {len(axes)} axes for {len(groups)} panels")
        axs = list(axes)
        fig = axs[0].figure  # type: ignore[assignment]
    for i, (a, group) in enumerate(zip(axs, groups)):
        names = [group] if isinstance(group, str) else list(group)
        for n in names:
            a.plot(t, _signal(rec, n), lw=1.2, label=n)
        if events:
            for e in rec.events:
                if e.get("kind") == "collision":
                    a.axvline(float(e["t_s"]), color="C3", lw=0.8, alpha=0.7)
                elif e.get("kind") == "goal_reached":
                    a.axvline(float(e["t_s"]), color="C2", lw=0.8, alpha=0.7)
        a.grid(alpha=0.3)
        if titles is not None:
            a.set_title(titles[i], fontsize=9)
        if ylabels is not None:
            a.set_ylabel(ylabels[i])
        if len(names) > 1 or titles is None:
            a.legend(fontsize=7, loc="upper right", ncol=min(4, len(names)))
    axs[-1].set_xlabel("t [s]")
    if title is not None:
        fig.suptitle(title)
    if axes is None:
        fig.tight_layout()
    return _finish(fig, save)


def sensor_outputs(
    rec: Any,
    sensors: Sequence[str] | None = None,
    behavior: str | None = None,
    *,
    output: str = "steer_rad",
    save: PathLike | None = None,
    title: str | None = None,
    axes: Sequence[Axes] | None = None,
) -> Figure:
    """Sonar ranges and a behaviour's fuzzy output over time (figures 3-11 and 3-18).

    Args:
        sensors: signal names or bare sonar names (``"front_right"`` means
            ``sonar.front_right_m``, or ``wall_sonar.front_right_m`` if only that exists);
            default every obstacle sonar.
        behavior: whose raw response to draw (default the first behaviour).
        output: ``"steer_rad"``, ``"speed_mps"`` or ``"yaw_rate_radps"``.

    Figure 3-11 is ``sensor_outputs(rec, ["front_right", "mid_right", "right"],
    "avoid_obstacle")``; figure 3-18 is ``sensor_outputs(rec, ["wall_sonar.front_m",
    "wall_sonar.left_m"], "wall_following")``.
    """
    if sensors is None:
        sensors = [f"sonar.{n}_m" for n in rec.obstacle_sonar_names]
    names = []
    for s in sensors:
        if s in rec.names:
            names.append(s)
        elif f"sonar.{s}_m" in rec.names:
            names.append(f"sonar.{s}_m")
        elif f"wall_sonar.{s}_m" in rec.names:
            names.append(f"wall_sonar.{s}_m")
        else:
            raise ValueError(
                f"the recording has no sensor {s!r}; its sonars are "
                f"{', '.join(rec.obstacle_sonar_names) or '(none)'} and wall sensors "
                f"{', '.join(rec.wall_sonar_names) or '(none)'}"
            )
    if behavior is None:
        if not rec.behavior_names:
            raise ValueError("the recording has no behaviours")
        behavior = rec.behavior_names[0]
    elif behavior not in rec.behavior_names:
        raise ValueError(f"the recording has no behaviour {behavior!r}; its behaviours are "
                         f"{', '.join(rec.behavior_names)}")
    groups: list[str | Sequence[str]] = [*names, f"raw.{behavior}.{output}"]
    return timeseries(rec, groups, titles=[*names, f"{behavior} output {output}"],
                      ylabels=["m"] * len(names) + [output.rsplit("_", 1)[-1]], save=save,
                      title=title, axes=axes)


def emotions(
    rec: Any,
    *,
    gains: bool = False,
    save: PathLike | None = None,
    title: str | None = None,
    axes: Sequence[Axes] | None = None,
) -> Figure:
    """Emotion levels over time (figure 5-11), optionally with the behaviour gains below."""
    if not rec.emotion_names:
        raise ValueError("the recording has no emotions (its scenario has no [motivation] "
                         "with emotions)")
    groups: list[str | Sequence[str]] = [[f"emotion.{n}" for n in rec.emotion_names]]
    titles = ["emotions"]
    if gains:
        groups.append([f"gain.{n}" for n in rec.behavior_names])
        titles.append("behaviour gains")
    return timeseries(rec, groups, titles=titles, save=save, title=title, axes=axes)


def kinematics(
    rec: Any,
    *,
    save: PathLike | None = None,
    title: str | None = None,
    axes: Sequence[Axes] | None = None,
) -> Figure:
    """Kinematic and dynamic variables (figure 5-15): wheel angles, wheel speeds, wheel
    torques, the body twist and the mechanical power (five panels; ``axes`` may give them)."""
    wheels = range(1, 5)
    groups: list[str | Sequence[str]] = [
        [f"steer_angle_{i}_rad" for i in wheels],
        [f"wheel_speed_{i}_radps" for i in wheels],
        [f"wheel_torque_{i}_nm" for i in wheels],
        ["vx_mps", "vy_mps", "yaw_rate_radps"],
        ["power_w"],
    ]
    titles = ["wheel angles [rad]", "wheel speeds [rad/s]", "wheel torques [N m]",
              "body twist", "power [W]"]
    return timeseries(rec, groups, titles=titles, save=save, title=title, axes=axes)


def animate(
    rec: Any,
    path: PathLike,
    *,
    fps: int = 20,
    max_frames: int = 200,
    trail: bool | float = True,
    sensors: bool = True,
    dpi: int = 80,
) -> Path:
    """Writes an animation of a recorded run to ``path`` (``.gif`` with Pillow, ``.mp4``
    with ffmpeg) and returns the path.

    Frames are taken evenly from the run, at most ``max_frames`` of them. ``trail`` draws the
    path so far (``True``), the last ``trail`` seconds of it (a number), or nothing.

    For ``.mp4`` the ffmpeg is matplotlib's ``animation.ffmpeg_path`` setting when that
    names a program found on PATH (by default ``ffmpeg``), otherwise the binary shipped with
    the imageio-ffmpeg package (part of ``pip install 'braitenberg[plot]'``); the global
    matplotlib settings are left unchanged. With neither, a :class:`RuntimeError` says so.
    """
    mpl = _mpl()
    from matplotlib.animation import FFMpegWriter, FuncAnimation, PillowWriter

    out = Path(path)
    suffix = out.suffix.lower()
    rc: dict[str, Any] = {}  # settings for the duration of save(), see below
    if suffix == ".gif":
        writer: Any = PillowWriter(fps=fps)
    elif suffix == ".mp4":
        ffmpeg = _ffmpeg_exe(mpl)
        if ffmpeg is None:
            raise RuntimeError(
                f"writing {str(out)!r} needs ffmpeg, which is neither on PATH nor bundled: "
                "pip install 'braitenberg[plot]' (or pip install imageio-ffmpeg), install "
                "ffmpeg, or write a .gif instead"
            )
        rc["animation.ffmpeg_path"] = ffmpeg
        writer = FFMpegWriter(fps=fps)
    else:
        raise ValueError(f"animate: unknown animation format {suffix or '(no extension)'!r} for "
                         f"{str(out)!r}; use .gif or .mp4")
    if not out.parent.is_dir():
        raise FileNotFoundError(f"animate: folder {str(out.parent)!r} does not exist")
    if fps <= 0 or max_frames <= 0:
        raise ValueError(f"animate: fps and max_frames must be positive, got {fps}, {max_frames}")
    n = len(rec)
    if n == 0:
        raise ValueError("animate: the recording is empty")
    frames = np.unique(np.linspace(0, n - 1, min(n, max_frames)).round().astype(int))
    scenario = rec.scenario
    layout = scenario.sensor_layout() if (sensors and scenario is not None) else {}
    radius = float(getattr(scenario, "footprint_radius_m", 0.35) or 0.35)
    wheels = _wheel_positions(scenario)
    fig = _new_figure((5.5, 5.5))
    ax = fig.add_subplot()
    _draw_geometry(ax, _geometry(rec))
    x, y, t = rec["x_m"], rec["y_m"], rec.t
    (line,) = ax.plot([], [], color="C0", lw=1.3, zorder=4)
    dynamic: list[Any] = []
    text = ax.set_title("")
    window = None if trail is True or trail is False else max(1, int(float(trail) / rec.dt_s))

    def draw(k: int) -> list[Any]:
        for a in dynamic:
            a.remove()
        dynamic.clear()
        if trail is not False:
            lo = 0 if window is None else max(0, k - window)
            line.set_data(x[lo:k + 1], y[lo:k + 1])
        if layout:
            cones = _recording_cones(rec, k, layout)
            dynamic.extend(_draw_cones(ax, cones.get("obstacle", []), "C0"))
            dynamic.extend(_draw_cones(ax, cones.get("wall", []), "C1"))
        posture = [float(rec[nm][k]) for nm in ("x_m", "y_m", "heading_rad")]
        dynamic.extend(_draw_robot(ax, posture, radius_m=radius, steer_rad=_steer_at(rec, k),
                                   wheels_m=wheels))
        text.set_text(f"{getattr(scenario, 'name', 'run')}  t = {float(t[k]):.2f} s")
        return [line, text, *dynamic]

    anim = FuncAnimation(fig, draw, frames=list(frames), blit=False, repeat=False)
    # The writer reads rcParams["animation.ffmpeg_path"] when it starts ffmpeg, inside save().
    with mpl.rc_context(rc):
        anim.save(str(out), writer=writer, dpi=dpi)
    return out


def _ffmpeg_exe(mpl: Any) -> str | None:
    """The ffmpeg program for MP4 output: matplotlib's ``animation.ffmpeg_path`` when it
    resolves on PATH, else imageio-ffmpeg's bundled binary, else None."""
    configured = shutil.which(str(mpl.rcParams["animation.ffmpeg_path"]))
    if configured is not None:
        return configured
    try:
        import imageio_ffmpeg  # type: ignore[import-untyped,import-not-found]
    except ImportError:
        return None
    try:
        exe = imageio_ffmpeg.get_ffmpeg_exe()
    except RuntimeError:  # installed, but no binary for this platform
        return None
    return str(exe) if exe else None
