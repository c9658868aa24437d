"""Pictures of fuzzy systems and simulation runs (matplotlib).

Every function returns the :class:`matplotlib.figure.Figure` it drew on, draws into ``ax=``
(one panel) or ``axes=`` (the time-series figures, one axes per panel) when given, otherwise
into a new figure, and writes the figure to ``save=`` when a path is given (the format follows
the extension: ``.png``, ``.svg`` or ``.pdf``; the saved image is cropped to what was drawn,
legends outside the axes included). :func:`animate` writes a file and returns its path.

Every axis is labelled with its quantity and unit (``x [m]``, ``time [s]``, ``steer [rad]``,
``wheel speed [rad/s]``, ``torque [N m]``, ``power [W]``; ``[-]`` for a dimensionless level
or gain; membership degrees are ``membership μ``). Signal units come from the signal names
(``_m``, ``_rad``, ``_radps``, ``_mps``, ``_nm``, ``_w`` ...); fuzzy variables take the units
of the thesis systems (sonar ranges, ``del_xy`` in m, ``del_theta`` and the steer outputs in
rad, ``speed`` in m/s), a unit suffix of their name, or ``units=`` / ``unit=``; a variable
whose unit cannot be known is labelled by its name alone. Legends are drawn outside the axes
(to the right), never over the data, and every figure has a title that says what is shown
(``title=`` replaces it; ``title=""`` draws none).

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
- :func:`overlay`: the trails of several runs on one world, each labelled by the parameters
  in which the runs differ (gain sweeps, figures 2-17 and 5-8); many runs are drawn thin and
  coloured by the varying parameter, without a legend entry each.
- :func:`timeseries`, :func:`sensor_outputs` (figures 3-11, 3-18), :func:`emotions`
  (figure 5-11) and :func:`kinematics` (figure 5-15: wheel angles, speeds, torques, body
  velocity, yaw rate, power; a start-up peak is clipped and said so on the panel).
- :func:`animate`: a run as a GIF (Pillow) or MP4 (ffmpeg: the system's, else the one
  bundled with imageio-ffmpeg) with optional trail.
"""

from __future__ import annotations

import json
import math
import os
import re
import shutil
import sys
import textwrap
from collections import Counter
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Union

import numpy as np

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from matplotlib.legend import Legend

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
    "install it with `pip install 'braitenberg[plot]'` (or `pip install matplotlib`)"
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


def _legend_outside(
    ax: Axes,
    handles: Sequence[Any] | None = None,
    labels: Sequence[str] | None = None,
    *,
    fontsize: float = 8,
    title: str | None = None,
) -> Legend | None:
    """The axes' legend to the right of its data area (None when nothing is labelled)."""
    if handles is None or labels is None:
        handles, labels = ax.get_legend_handles_labels()
    if not handles:
        return None
    legend = ax.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.02, 1.0),
                       borderaxespad=0.0, fontsize=fontsize, title=title,
                       title_fontsize=fontsize)
    legend.set_zorder(20)
    return legend


def _tight(fig: Figure) -> None:
    """``tight_layout`` of a figure of our own (legends outside the axes included)."""
    fig.tight_layout()


# --- units ------------------------------------------------------------------------------------

# Unit suffixes of signal and variable names (the recording's conventions), longest first.
_SUFFIX_UNITS = (
    ("_radps", "rad/s"),
    ("_mps", "m/s"),
    ("_nm", "N m"),
    ("_rad", "rad"),
    ("_deg", "deg"),
    ("_m", "m"),
    ("_s", "s"),
    ("_w", "W"),
    ("_j", "J"),
)
# The fuzzy systems of the thesis (braitenberg.fuzzy.thesis) and their variables' units.
_THESIS_SYSTEMS = frozenset(
    {"two_sensor_example", "obstacle_avoidance", "move_to_goal", "move_to_goal_clear_ahead",
     "wall_following", "age_groups"}
)
_THESIS_UNITS = {
    "left": "m", "mid_left": "m", "front_left": "m", "front_right": "m", "mid_right": "m",
    "right": "m", "front": "m", "del_xy": "m", "del_theta": "rad", "steer": "rad",
    "wallsteer": "rad", "speed": "m/s", "age": "years",
}
_MU = "membership μ"


def _suffix_unit(name: str) -> tuple[str, str | None]:
    """``(stem, unit)`` of a name with a unit suffix (``"wheel_speed_1_radps"`` ->
    ``("wheel_speed_1", "rad/s")``), ``(name, None)`` without one."""
    low = name.lower()
    for suffix, unit in _SUFFIX_UNITS:
        if low.endswith(suffix) and len(low) > len(suffix):
            return name[: -len(suffix)], unit
    return name, None


def _label(quantity: str, unit: str | None) -> str:
    return f"{quantity} [{unit}]" if unit else quantity


def _fuzzy_unit(system: Any, variable: str, units: Mapping[str, str] | None = None) -> str | None:
    """The unit of a fuzzy variable: ``units``, the thesis systems' units, a name suffix."""
    if units is not None and variable in units:
        return units[variable] or None
    if getattr(system, "name", None) in _THESIS_SYSTEMS and variable in _THESIS_UNITS:
        return _THESIS_UNITS[variable]
    return _suffix_unit(variable)[1]


# What a signal's stem (its name without the unit suffix and a wheel number) measures.
_QUANTITIES = {
    "t": "time", "x": "position", "y": "position", "heading": "heading", "vx": "velocity",
    "vy": "velocity", "yaw_rate": "yaw rate", "steer_angle": "wheel angle",
    "wheel_speed": "wheel speed", "wheel_torque": "torque", "power": "power",
    "energy": "energy", "goal_distance": "goal distance", "steer": "steer", "speed": "speed",
}


def _signal_quantity(name: str) -> tuple[str, str | None]:
    """``(quantity, unit)`` of a recording signal (``"sonar.left_m"`` -> ``("range", "m")``);
    the unit is None when the name does not tell it."""
    if name.startswith("emotion."):
        return "emotion level", "-"
    if name.startswith("gain."):
        return "gain", "-"
    if name == "goal_index":
        return "goal index", "-"
    base = name.rsplit(".", 1)[-1]
    stem, unit = _suffix_unit(base)
    if name.startswith(("sonar.", "wall_sonar.")):
        return "range", unit or "m"
    stem = re.sub(r"_\d+$", "", stem)
    if stem.endswith("clearance"):
        return "clearance", unit
    return _QUANTITIES.get(stem, stem.replace("_", " ")), unit


def _group_ylabel(names: Sequence[str]) -> str:
    """One y label for signals drawn together: ``"range [m]"``, ``"steer [rad], speed [m/s]"``."""
    parts = list(dict.fromkeys(_label(*_signal_quantity(n)) for n in names))
    return ", ".join(parts)


def _fmt_value(v: Any) -> str:
    """A parameter value for a legend: ``2``, ``0.625``, ``wide_front``, ``[1, 2]``."""
    if isinstance(v, bool) or v is None:
        return str(v).lower() if isinstance(v, bool) else "unset"
    if isinstance(v, float):
        return f"{v:g}"
    if isinstance(v, (int, str)):
        return str(v)
    return json.dumps(v, separators=(",", ":"))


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
    unit: str | None = None,
) -> Figure:
    """The membership functions of one variable of ``system`` (figures 3-6, 3-9, 3-10, 3-12).

    The x axis is the variable with its unit, the y axis the membership degree μ; the legend
    of the terms is to the right of the plot.

    Args:
        system: a :class:`~braitenberg.fuzzy.FuzzySystem`.
        variable: the name of an input or an output.
        points: samples across the universe.
        title: default ``"<system>: membership functions of <variable>"``.
        mark: an optional crisp value to mark with a vertical line and its degrees.
        unit: the variable's unit for the x label (default: the thesis systems' units or a
            unit suffix of the name; ``""`` for none).
    """
    if points < 2:
        raise ValueError(f"points must be at least 2, got {points}")
    role, v = _variable(system, variable)
    lo, hi = _universe(v)
    own = ax is None
    fig, ax = _figure_and_axes(ax, (7.0, 2.8))
    xs = np.linspace(lo, hi, points)
    for name, mu in membership_degrees(system, variable, xs).items():
        ax.plot(xs, mu, label=name, lw=1.8)
    for t in v["terms"]:
        if t["type"] in _POINT_TERMS:
            at = float(t["value"])
            ax.vlines([at], 0, 1, lw=2.2, colors="C7")
            ax.plot([at], [1], "o", label=f"{t['name']} ({t['type']})")
    if unit is None:
        unit = _fuzzy_unit(system, variable)
    unit = unit or None
    if mark is not None:
        ax.axvline(mark, color="k", ls="--", lw=1,
                   label=f"{variable} = {mark:g}" + (f" {unit}" if unit else ""))
        for name, mu in membership_degrees(system, variable, [mark]).items():
            if float(mu[0]) <= 0.0:  # the zero degrees are plain from the curves
                continue
            ax.annotate(f"{name} {float(mu[0]):.2f}", (mark, float(mu[0])), fontsize=8,
                        xytext=(4, 0), textcoords="offset points")
    ax.set_xlim(lo, hi)
    ax.set_ylim(-0.02, 1.08)
    ax.set_xlabel(f"{_label(variable, unit)} ({role})")
    ax.set_ylabel(_MU)
    ax.set_title(title if title is not None
                 else f"{system.name}: membership functions of {variable}")
    _legend_outside(ax, title="terms")
    ax.grid(alpha=0.3)
    if own:
        _tight(fig)
    return _finish(fig, save)


def memberships(
    system: Any,
    variables: Sequence[str] | None = None,
    *,
    points: int = 801,
    save: PathLike | None = None,
    title: str | None = None,
    ncols: int = 2,
    units: Mapping[str, str] | None = None,
) -> Figure:
    """Every variable of ``system`` (or those named), one panel each (figures 3-12, 3-17).

    ``units`` maps variable names to units for the x labels (see :func:`membership`); the
    title defaults to ``"Membership functions of <system>"``.
    """
    if variables is None:
        variables = list(system.inputs) + list(system.outputs)
    if not variables:
        raise ValueError("memberships: no variables to draw")
    n = len(variables)
    ncols = max(1, min(ncols, n))
    nrows = math.ceil(n / ncols)
    fig = _new_figure((6.2 * ncols, 2.7 * nrows + 0.4))
    for i, name in enumerate(variables):
        ax = fig.add_subplot(nrows, ncols, i + 1)
        membership(system, name, points=points, ax=ax, title=name,
                   unit=_fuzzy_unit(system, name, units) or "")
    if title != "":
        fig.suptitle(title if title is not None else f"Membership functions of {system.name}")
    _tight(fig)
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


def _with_unit(value: float, unit: str | None) -> str:
    return f"{value:.3g} {unit}" if unit else f"{value:.3g}"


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
    units: Mapping[str, str] | None = None,
) -> Figure:
    """The crisp ``output`` over a grid of the inputs ``x`` and ``y`` (a 3-D surface).

    Other inputs are held at ``fixed`` (default: the middle of their universe). ``x``, ``y``
    and ``output`` default to the first two inputs and the first output. Given a 2-D ``ax``,
    a filled contour plot is drawn instead, with a colour bar of the output. Axes carry the
    variables' units (``units`` overrides them, see :func:`membership`).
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
    x_label = _label(x, _fuzzy_unit(system, x, units))
    y_label = _label(y, _fuzzy_unit(system, y, units))
    z_label = _label(output, _fuzzy_unit(system, output, units))
    own = ax is None
    if ax is None:
        fig = _new_figure((6.4, 5.0))
        ax3 = fig.add_subplot(projection="3d")
        ax3.plot_surface(gx, gy, z, cmap="viridis", linewidth=0, antialiased=True)
        from matplotlib.ticker import MaxNLocator

        for axis in (ax3.xaxis, ax3.yaxis, ax3.zaxis):
            axis.set_major_locator(MaxNLocator(5))
        ax3.set_zlabel(z_label, labelpad=10)
        ax3.set_box_aspect(None, zoom=0.88)  # room for the z label inside the figure
        ax = ax3
    else:
        fig = ax.figure  # type: ignore[assignment]
        if getattr(ax, "name", "") == "3d":
            ax.plot_surface(gx, gy, z, cmap="viridis", linewidth=0)  # type: ignore[attr-defined]
            ax.set_zlabel(z_label)  # type: ignore[attr-defined]
        else:
            cs = ax.contourf(gx, gy, z, levels=20, cmap="viridis")
            fig.colorbar(cs, ax=ax, label=z_label)
    ax.set_xlabel(x_label)
    ax.set_ylabel(y_label)
    if title is None:
        others = [n for n in names if n not in (x, y)]
        held = ", ".join(f"{n} = {_with_unit(base[names.index(n)], _fuzzy_unit(system, n, units))}"
                         for n in others)
        title = f"{system.name}: control surface {output}({x}, {y})" + (
            f"\n{held}" if held else "")
    ax.set_title(title)
    if own:
        _tight(fig)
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
    units: Mapping[str, str] | None = None,
) -> Figure:
    """One evaluation of ``system`` at ``inputs``: each rule's firing strength (left), each
    rule's implied set, the aggregated set and the crisp value of ``output`` (right).

    The inference view of figure 3-7. Inputs not given take the middle of their universe.
    ``ax`` may be a pair ``(strengths_ax, output_ax)`` or one axes for the output panel only.
    The strengths are membership degrees μ; the output axis carries the output's unit
    (``units`` overrides, see :func:`membership`); the legend is right of the output panel.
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
    out_unit = _fuzzy_unit(system, output, units)
    if ax is None:
        fig = _new_figure((12.5, max(3.2, 0.28 * len(rules) + 1.4)))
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
        ax_rules.set_xlabel("firing strength μ")
        ax_rules.set_ylabel("rule")
        ax_rules.set_title("rule firing strengths")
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
    ax_out.axvline(crisp, color="C3", lw=2,
                   label=f"{output} = {crisp:.4g}" + (f" {out_unit}" if out_unit else ""))
    ax_out.set_xlim(lo, hi)
    ax_out.set_ylim(0, 1.05)
    ax_out.set_xlabel(f"{_label(output, out_unit)} (output)")
    ax_out.set_ylabel(_MU)
    _legend_outside(ax_out, fontsize=7)
    shown = ", ".join(f"{n} = {_with_unit(vec[i], _fuzzy_unit(system, n, units))}"
                      for i, n in enumerate(sys_.inputs))
    ax_out.set_title(title if title is not None else f"{sys_.name}: inference at {shown}")
    if ax is None:
        _tight(fig)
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
    """Walls, obstacles, goals and targets, each kind labelled once for the legend."""
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Circle, Polygon

    walls = geom.get("walls") or []
    if walls:
        segments = list(np.asarray(walls, dtype=float))
        ax.add_collection(LineCollection(segments, colors="0.15", lw=2.2, zorder=2,
                                         label="wall"))
    for i, ob in enumerate(geom.get("obstacles") or []):
        label = "obstacle" if i == 0 else None
        kind = ob.get("kind")
        if kind == "polygon":
            ax.add_patch(Polygon(np.asarray(ob["points"], dtype=float), closed=True, fc="0.55",
                                 ec="0.2", zorder=2, label=label))
        else:
            cx, cy = ob["center"]
            r = float(ob.get("radius") or 0.0)
            ax.add_patch(Circle((cx, cy), max(r, 0.05), fc="0.25" if kind == "point" else "0.55",
                                ec="0.1", zorder=3, label=label))
            if kind == "point":
                ax.plot([cx], [cy], marker="o", ms=6, color="0.2", zorder=3)
    for i, g in enumerate(geom.get("goals") or []):
        gx, gy = g["at"]
        ax.add_patch(Circle((gx, gy), float(g.get("radius") or 0.0), fc="none", ec="C2",
                            ls="--", lw=1.2, zorder=2))
        ax.plot([gx], [gy], marker="*", ms=13, color="C2", zorder=4, ls="none",
                label="goal" if i == 0 else None)
    for i, t in enumerate(geom.get("targets") or []):
        at = t.get("position") or t.get("at") or t.get("at_m")
        if at is not None:
            ax.plot([at[0]], [at[1]], marker="P", ms=10, color="C4", zorder=4, ls="none",
                    label="target" if i == 0 else None)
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
    label: str | None = None,
) -> list[Any]:
    """Footprint, heading and wheels at ``posture``; returns the artists."""
    from matplotlib.patches import Circle

    x, y, th = (float(p) for p in posture)
    artists: list[Any] = []
    body = Circle((x, y), radius_m, fc=color, ec="k", alpha=0.35, zorder=5, label=label)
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


def _draw_cones(
    ax: Axes, cones: Sequence[Mapping[str, Any]], color: str, label: str | None = None
) -> list[Any]:
    """Sonar cones: each ``{x_m, y_m, angle_rad (world), beam_rad, range_m, max_range_m}``;
    the first drawn carries ``label``."""
    from matplotlib.patches import Wedge

    artists: list[Any] = []
    for c in cones:
        rng = float(c["range_m"])
        if not math.isfinite(rng):
            continue
        max_r = float(c.get("max_range_m", rng))
        echo = rng < max_r - 1e-9
        half = math.degrees(max(float(c["beam_rad"]), math.radians(1.0))) / 2
        mid = math.degrees(float(c["angle_rad"]))
        wedge = Wedge((float(c["x_m"]), float(c["y_m"])), rng, mid - half, mid + half,
                      fc=color, ec=color, alpha=0.28 if echo else 0.07, lw=0.6, zorder=3,
                      label=None if artists else label)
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


def _behaviours_text(names: Sequence[str]) -> str:
    return " + ".join(names) if names else "no behaviours"


def _outcome_text(summary: Mapping[str, Any]) -> str:
    """``"goal reached at 19.9 s"``, ``"collision at 3.1 s"``, ``"time limit, 2 goals"``."""
    end = str(summary.get("end", ""))
    goals = int(summary.get("goals_reached") or 0)
    hits = int(summary.get("collisions") or 0)
    bits = []
    if end == "goals_reached":
        first = summary.get("first_goal_s")
        bits.append(("goal reached" if goals <= 1 else f"{goals} goals reached") +
                    (f" at {float(first):.1f} s" if first is not None and goals <= 1 else ""))
    elif end == "collision":
        first = summary.get("first_collision_s")
        bits.append("ended by a collision" + (f" at {float(first):.1f} s" if first is not None
                                              else ""))
    elif end:
        bits.append(end.replace("_", " "))
    if end != "goals_reached" and goals:
        bits.append(f"{goals} goal(s) reached")
    if end != "collision" and hits:
        bits.append(f"{hits} collision(s)")
    return ", ".join(bits)


def _run_brief(rec: Any) -> str:
    """``"avoid_obstacle + move_to_goal, 19.9 s"``."""
    dur = float(rec.summary.get("duration_s", rec.t[-1] if len(rec) else 0.0))
    return f"{_behaviours_text(rec.behavior_names)}, {dur:.1f} s"


def _wrap(text: str, width: int = 70) -> str:
    return "\n".join(textwrap.wrap(text, width)) if len(text) > width else text


def _world_title(source: Any, recording: Any, state: Mapping[str, Any] | None,
                 scenario: Any) -> str:
    name = getattr(scenario, "name", None)
    if recording is not None and len(recording) > 0:
        first = f"Trajectory: {_run_brief(recording)}"
        rest = [_outcome_text(recording.summary)]
        if name:
            rest.append(f"scenario {name}")
        return _wrap(first) + "\n" + ", ".join(b for b in rest if b)
    if state is not None:
        behaviours = _behaviours_text(list((state.get("behaviors") or {}).keys()))
        t = float(state.get("t_s", 0.0))
        return _wrap(f"Simulation at t = {t:.1f} s: {behaviours}") + (
            f"\nscenario {name}" if name else "")
    geom = _geometry(source)
    n_ob, n_goal = len(geom.get("obstacles") or []), len(geom.get("goals") or [])
    what = f"{n_ob} obstacle{'s' if n_ob != 1 else ''}, {n_goal} goal{'s' if n_goal != 1 else ''}"
    return f"World: {what}" + (f"\nscenario {name}" if name else "")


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
    legend: bool = True,
    limits: Sequence[float] | None = None,
) -> Figure:
    """The world with walls, obstacles and goals, and the robot (figures 3-13, 5-8 .. 5-14).

    The legend (right of the plot) names each kind once: wall, obstacle, goal, start, trail,
    collision, the robot and its sonar cones. The default title says what is shown:
    ``"Trajectory: avoid_obstacle + move_to_goal, 19.9 s"`` and the outcome for a recording,
    ``"World: 1 obstacle, 1 goal"`` for a scenario.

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
        legend: draw the legend (``False`` for small panels in a grid).
        limits: ``(xmin, xmax, ymin, ymax)`` [m] to zoom in (default the whole world).
    """
    if recording is None and hasattr(source, "events") and hasattr(source, "names"):
        recording = source
    if state is None and hasattr(source, "state") and callable(source.state):
        state = source.state()
    geom = _geometry(source)
    scenario = _scenario_of(source if recording is None else recording) or _scenario_of(source)
    radius = float(getattr(scenario, "footprint_radius_m", 0.35) or 0.35)
    own = ax is None
    fig, ax = _figure_and_axes(ax, (8.4, 6.4))
    _draw_geometry(ax, geom)
    wheels = _wheel_positions(scenario)
    if recording is not None and len(recording) > 0:
        if trail:
            ax.plot([recording["x_m"][0]], [recording["y_m"][0]], "o", color=color, ms=6,
                    mec="k", zorder=4, ls="none", label="start")
            ax.plot(recording["x_m"], recording["y_m"], color=color, lw=1.4, zorder=4,
                    label="trail")
            _draw_events(ax, recording)
        if at is not None and state is None:
            k = at % len(recording)
            if sensors and scenario is not None:
                layout = scenario.sensor_layout()
                cones = _recording_cones(recording, k, layout)
                _draw_cones(ax, cones.get("obstacle", []), "C0", "obstacle sonars")
                _draw_cones(ax, cones.get("wall", []), "C1", "wall sensors")
            if robot:
                posture = [float(recording[n][k]) for n in ("x_m", "y_m", "heading_rad")]
                _draw_robot(ax, posture, radius_m=radius, steer_rad=_steer_at(recording, k),
                            wheels_m=wheels, color=color,
                            label=f"robot at t = {float(recording.t[k]):.1f} s")
    elif trail and scenario is not None and hasattr(scenario, "to_dict"):
        start = _lookup(scenario.to_dict(), "robot.start")
        if isinstance(start, Mapping) and "x_m" in start and "y_m" in start:
            ax.plot([float(start["x_m"])], [float(start["y_m"])], "o", color=color, ms=6,
                    mec="k", zorder=4, ls="none", label="start")
    if state is not None:
        if sensors:
            _draw_cones(ax, state.get("obstacle_sonars") or [], "C0", "obstacle sonars")
            _draw_cones(ax, state.get("wall_sonars") or [], "C1", "wall sensors")
        if robot:
            _draw_robot(ax, state["posture"], radius_m=radius,
                        steer_rad=state.get("steer_angles_rad"), wheels_m=wheels, color=color,
                        label=f"robot at t = {float(state.get('t_s', 0.0)):.1f} s")
    if title is None:
        title = _world_title(source, recording, state, scenario)
    ax.set_title(title, fontsize=10)
    _set_limits(ax, limits)
    if legend:
        from matplotlib.patches import Patch

        handles, texts = ax.get_legend_handles_labels()
        for text, c in (("obstacle sonars", "C0"), ("wall sensors", "C1")):
            if text in texts:  # the first cone may be a pale one without an echo
                handles[texts.index(text)] = Patch(fc=c, ec=c, alpha=0.3)
        _legend_outside(ax, handles, texts)
    if own:
        _tight(fig)
    return _finish(fig, save)


def _set_limits(ax: Axes, limits: Sequence[float] | None) -> None:
    if limits is None:
        return
    if len(limits) != 4:
        raise ValueError(f"limits must be (xmin, xmax, ymin, ymax), got {tuple(limits)!r}")
    xmin, xmax, ymin, ymax = (float(v) for v in limits)
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)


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


def _flatten(node: Any, prefix: str, out: dict[str, Any]) -> dict[str, Any]:
    """``{"gains.avoid_obstacle": 2.0, "behaviors[1].variant": "narrow", ...}``."""
    if isinstance(node, Mapping):
        for k, v in node.items():
            _flatten(v, f"{prefix}.{k}" if prefix else str(k), out)
    elif isinstance(node, (list, tuple)) and node and any(
            isinstance(v, (Mapping, list, tuple)) for v in node):
        for i, v in enumerate(node):
            _flatten(v, f"{prefix}[{i}]", out)
    else:
        out[prefix] = node
    return out


_MISSING = object()
# Keys that name a scenario rather than set it: used only when nothing else differs.
_NAME_KEYS = ("name", "description")


def _differing(runs: Sequence[Any]) -> list[dict[str, Any]] | None:
    """Per run, the scenario values in which the runs differ (``{path: value}``, in path
    order), or None when a run has no scenario. A gain that one run sets and another leaves
    out has its default, 1."""
    if len(runs) < 2 or any(getattr(r, "scenario", None) is None for r in runs):
        return None
    flat = [_flatten(r.scenario.to_dict(), "", {}) for r in runs]
    keys: list[str] = []
    for f in flat:
        keys.extend(k for k in f if k not in keys)

    def value(f: Mapping[str, Any], k: str) -> Any:
        if k in f:
            return f[k]
        return 1.0 if k.startswith("gains.") else _MISSING

    def same_key(v: Any) -> str:  # 2 and 2.0 are the same setting
        if isinstance(v, int) and not isinstance(v, bool):
            v = float(v)
        return json.dumps(v, sort_keys=True, default=repr)

    differ = [k for k in keys if len({same_key(value(f, k)) for f in flat}) > 1]
    if any(k not in _NAME_KEYS for k in differ):
        differ = [k for k in differ if k not in _NAME_KEYS]
    return [{k: (None if value(f, k) is _MISSING else value(f, k)) for k in differ}
            for f in flat]


def _params_label(p: Mapping[str, Any], limit: int = 3) -> str:
    items = list(p.items())
    text = ", ".join(f"{k}={_fmt_value(v)}" for k, v in items[:limit])
    return text + (", …" if len(items) > limit else "")


def _numeric_key(varying: Sequence[Mapping[str, Any]]) -> str | None:
    """The varying parameter to colour many runs by: numeric, not all equal, not the seed
    unless nothing else varies."""
    if not varying:
        return None
    keys = [k for k in varying[0]]
    good = []
    for k in keys:
        vals = [p.get(k) for p in varying]
        if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals) and len(
                set(vals)) > 1:
            good.append(k)
    if not good:
        return None
    others = [k for k in good if k != "seed"]
    return (others or good)[0]


def overlay(
    runs: Any,
    *,
    labels: Sequence[str] | None = None,
    param: str | None = None,
    ax: Axes | None = None,
    save: PathLike | None = None,
    title: str | None = None,
    robot: bool = True,
    max_legend: int = 12,
    legend: bool = True,
    limits: Sequence[float] | None = None,
) -> Figure:
    """The trails of several runs on the world of the first (gain sweeps: figures 2-17, 5-8).

    ``runs`` is a list of recordings or a :class:`~braitenberg.sim.SweepResult`. Each line is
    labelled by ``labels``, else by the value of ``param`` (a dotted path into each run's
    scenario, e.g. ``"gains.wall_following"``), else by the sweep's parameters, else by the
    scenario values in which the runs differ (``"gains.avoid_obstacle=2"``; at most three,
    the scenario name when nothing else differs). The legend, right of the plot, also names
    the world's walls, obstacles, goals and the start.

    With more than ``max_legend`` runs the lines are drawn thin and half transparent, coloured
    by a numeric parameter that varies (with a colour bar) or all in one colour, and the
    legend has one entry "N runs" with their outcomes instead of one entry a run, so the
    figure keeps its size. ``limits`` ``(xmin, xmax, ymin, ymax)`` [m] zooms in.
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
    if param is not None:
        varying: list[dict[str, Any]] | None = [
            {param: _lookup(rec.scenario.to_dict(), param) if rec.scenario is not None else None}
            for rec in runs]
    elif params is not None:
        varying = [dict(p) for p in params]
    else:
        varying = _differing(runs)
    if labels is not None:
        names = list(labels)
    elif varying is not None and any(varying):
        names = [_params_label(p) or f"run {i + 1}" for i, p in enumerate(varying)]
    else:
        names = [f"run {i + 1}" for i in range(len(runs))]
    many = len(runs) > max_legend
    own = ax is None
    fig, ax = _figure_and_axes(ax, (8.6, 6.4) if not many else (8.6, 7.0))
    _draw_geometry(ax, _geometry(runs[0]))
    radius = float(getattr(runs[0].scenario, "footprint_radius_m", 0.35) or 0.35)
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle

    starts = {(round(float(r["x_m"][0]), 6), round(float(r["y_m"][0]), 6)) for r in runs
              if len(r)}
    for i, (sx, sy) in enumerate(sorted(starts)):
        ax.plot([sx], [sy], "o", color="w", mec="k", ms=6, zorder=8, ls="none",
                label="start" if i == 0 else None)
    colour_key = _numeric_key(varying) if (many and varying) else None
    colours: list[Any]
    if many and colour_key is not None and varying is not None:
        from matplotlib import colormaps
        from matplotlib.colors import Normalize

        values = [float(p[colour_key]) for p in varying]
        norm = Normalize(min(values), max(values))
        cmap = colormaps["viridis"]
        colours = [cmap(norm(v)) for v in values]
    elif many:
        colours = ["C0"] * len(runs)
    else:
        colours = [f"C{i % 10}" for i in range(len(runs))]
    alpha = 1.0 if not many else max(0.15, min(0.6, 12.0 / len(runs)))
    any_hit = False
    for i, rec in enumerate(runs):
        color = colours[i]
        s = rec.summary
        if many:
            ax.plot(rec["x_m"], rec["y_m"], color=color, lw=0.8, alpha=alpha, zorder=4)
        else:
            ax.plot(rec["x_m"], rec["y_m"], color=color, lw=1.5, zorder=4,
                    ls="-" if i < 10 else "--",
                    label=f"{names[i]} ({str(s.get('end', '')).replace('_', ' ')})")
        hits = [e for e in rec.events if e.get("kind") == "collision"]
        for e in hits:
            any_hit = True
            at = e.get("at_m", e.get("robot_m"))
            ax.plot([at[0]], [at[1]], "x", color=color if not many else "C3",
                    ms=10 if not many else 6, mew=2.5 if not many else 1.5, zorder=7)
        if len(rec):
            end_x, end_y = float(rec["x_m"][-1]), float(rec["y_m"][-1])
            if robot and not many:
                ax.add_patch(Circle((end_x, end_y), radius, fc=color, ec="k", alpha=0.3,
                                    zorder=5))
            elif robot:
                ax.plot([end_x], [end_y], ".", color=color, ms=4, alpha=min(1.0, 2 * alpha),
                        zorder=5)
    handles, texts = ax.get_legend_handles_labels()
    if many:
        ends = Counter(str(r.summary.get("end", "")) for r in runs)
        outcome = ", ".join(f"{n} {e.replace('_', ' ')}" for e, n in ends.most_common())
        handles.append(Line2D([], [], color="C0" if colour_key is None else "0.4", lw=0.8))
        texts.append(f"{len(runs)} runs\n({_wrap(outcome, 28)})")
    if any_hit:
        handles.append(Line2D([], [], color="k", marker="x", ls="none", ms=8, mew=2))
        texts.append("collision")
    if many and colour_key is not None:
        from matplotlib.cm import ScalarMappable

        fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=ax, orientation="horizontal",
                     location="bottom", shrink=0.7, pad=0.1, label=colour_key)
    if legend:
        _legend_outside(ax, handles, texts)
    if title is None:
        scn_names = {getattr(r.scenario, "name", None) for r in runs}
        scn = next(iter(scn_names)) if len(scn_names) == 1 else None
        title = f"Paths of {len(runs)} runs" + (f" of {scn}" if scn else "")
        keys = list(varying[0]) if varying else []
        if keys:
            title += f",\nvarying {', '.join(keys[:3])}" + (" …" if len(keys) > 3 else "")
    ax.set_title(title, fontsize=10)
    _set_limits(ax, limits)
    if own:
        _tight(fig)
    return _finish(fig, save)


def _signal(rec: Any, name: str) -> np.ndarray:
    if name not in rec.names:
        close = [n for n in rec.names if name.split(".")[-1].split("_")[0] in n][:6]
        hint = f"; similar: {', '.join(close)}" if close else ""
        raise ValueError(f"the recording has no signal {name!r}{hint} (see Recording.names)")
    return np.asarray(rec[name], dtype=float)


# Line styles of the lines in one panel, so that identical lines stay visible: a wide pale
# line under ever thinner dashes (dash patterns in points).
_STYLES: tuple[dict[str, Any], ...] = (
    {"lw": 3.4, "alpha": 0.45, "ls": "-"},
    {"lw": 2.0, "dashes": (7.0, 3.0)},
    {"lw": 1.6, "dashes": (3.0, 2.5)},
    {"lw": 1.3, "dashes": (9.0, 2.0, 1.5, 2.0)},
    {"lw": 1.1, "dashes": (1.2, 1.6)},
)


def _coincide(series: Sequence[np.ndarray], share: float = 0.2) -> bool:
    """Whether two of the lines lie on each other for at least ``share`` of the samples (then
    they are drawn in the layered styles of ``_STYLES``)."""
    for i in range(len(series)):
        for j in range(i + 1, len(series)):
            a, b = np.asarray(series[i], float), np.asarray(series[j], float)
            scale = max(float(np.nanmax(np.abs(a), initial=0.0)),
                        float(np.nanmax(np.abs(b), initial=0.0)), 1e-300)
            same = np.abs(a - b) <= 1e-9 * scale
            if a.size and float(np.mean(same | (np.isnan(a) & np.isnan(b)))) >= share:
                return True
    return False


# Values below this [in any of the recording's units] are rounding, not signal.
_ROUNDING = 1e-9


def _rounding_floor(ax: Axes, series: Sequence[np.ndarray], unit: str | None) -> None:
    """A panel whose values are all rounding noise (|y| < 1e-9, not all exactly 0) gets the
    limits of an all-zero panel and a note, instead of magnifying the noise to full scale."""
    data = np.concatenate([np.asarray(y, dtype=float).ravel() for y in series]) if series \
        else np.empty(0)
    data = data[np.isfinite(data)]
    if data.size == 0 or not np.any(data != 0.0) or float(np.max(np.abs(data))) >= _ROUNDING:
        return
    ax.set_ylim(-0.055, 0.055)
    ax.text(0.0, 1.02, f"all values within ±{_ROUNDING:g}{' ' + unit if unit else ''} "
            "(rounding): drawn as 0", transform=ax.transAxes, ha="left", va="bottom",
            fontsize=7, color="0.3")


def _fit_y(ax: Axes, series: Sequence[np.ndarray]) -> None:
    """y-limits that fit the (visible part of the) lines, 5 % padded."""
    data = np.concatenate([np.asarray(y, dtype=float).ravel() for y in series]) if series \
        else np.empty(0)
    data = data[np.isfinite(data)]
    if data.size == 0:
        return
    lo, hi = float(data.min()), float(data.max())
    pad = 0.05 * (hi - lo) if hi > lo else max(0.05 * abs(hi), 0.05)
    ax.set_ylim(lo - pad, hi + pad)


def _fmt_peak(v: float) -> str:
    return f"{v:.0f}" if abs(v) >= 1000 else f"{v:.3g}"


def _clip_startup(ax: Axes, t: np.ndarray, series: Sequence[np.ndarray], skip_s: float,
                  unit: str | None) -> str | None:
    """Sets the y-limits from the data after the first ``skip_s`` seconds when a start-up
    value reaches far beyond them (beyond the later range and more than twice the largest
    later magnitude), marks the clipped peak with a red triangle on the axes edge
    and says so above the panel; returns that note (None when nothing was clipped)."""
    if skip_s <= 0 or t.size < 3 or not series:
        return None
    early = t < t[0] + skip_s
    if not early.any() or early.all():
        return None
    data = np.vstack([np.asarray(y, dtype=float) for y in series])
    late, first = data[:, ~early], data[:, early]
    late_f, first_f = late[np.isfinite(late)], first[np.isfinite(first)]
    if late_f.size == 0 or first_f.size == 0:
        return None
    lo, hi = float(late_f.min()), float(late_f.max())
    span = hi - lo
    scale = max(abs(lo), abs(hi))
    tol = max(0.5 * span, 0.05 * scale, 1e-9)
    # A peak, not a ramp: beyond the later range and more than twice the later magnitude
    # (a ramp up from rest starts near 0 and is shown whole).
    top, bottom = float(first_f.max()), float(first_f.min())
    over = top > hi + tol and abs(top) > 2.0 * scale + tol
    under = bottom < lo - tol and abs(bottom) > 2.0 * scale + tol
    if not (over or under):
        return None
    pad = 0.08 * span if span > 0 else max(0.1 * max(abs(lo), abs(hi)), 0.1)
    ymin = lo - pad if under else min(lo, float(first_f.min())) - pad
    ymax = hi + pad if over else max(hi, float(first_f.max())) + pad
    ax.set_ylim(ymin, ymax)
    te = t[early]
    notes = []
    for clipped, pick, edge, marker in ((over, np.nanargmax, ymax, "^"),
                                        (under, np.nanargmin, ymin, "v")):
        if not clipped:
            continue
        flat = np.where(np.isfinite(first), first, np.nan)
        row, col = np.unravel_index(int(pick(flat)), flat.shape)
        value, at = float(first[row, col]), float(te[col])
        ax.plot([at], [edge], marker=marker, color="C3", ms=7, clip_on=False, zorder=9,
                ls="none", label="_start-up peak")
        notes.append(f"start-up peak {_fmt_peak(value)}{' ' + unit if unit else ''} at "
                     f"t = {at:.2f} s clipped")
    note = "; ".join(notes)
    ax.text(0.0, 1.02, "▲ " + note if over else "▼ " + note, transform=ax.transAxes,
            ha="left", va="bottom", fontsize=7, color="C3")
    return note


def _draw_timeseries(
    rec: Any,
    groups: Sequence[str | Sequence[str]],
    *,
    titles: Sequence[str] | None,
    ylabels: Sequence[str] | None,
    axes: Sequence[Axes] | None,
    events: bool,
    labels: Sequence[Sequence[str] | None] | None = None,
    legend_titles: Sequence[str | None] | None = None,
    skip_start_s: float = 0.0,
    width: float = 9.4,
    xlim: Sequence[float] | None = None,
) -> tuple[Figure, list[Axes], bool]:
    """The panels of :func:`timeseries`; returns ``(figure, axes, own figure)``."""
    if not groups:
        raise ValueError("timeseries: no signals to draw")
    if titles is not None and len(titles) != len(groups):
        raise ValueError(f"timeseries: {len(titles)} titles for {len(groups)} panels")
    if ylabels is not None and len(ylabels) != len(groups):
        raise ValueError(f"timeseries: {len(ylabels)} ylabels for {len(groups)} panels")
    if labels is not None and len(labels) != len(groups):
        raise ValueError(f"timeseries: {len(labels)} label lists for {len(groups)} panels")
    t = np.asarray(rec.t, dtype=float)
    own = axes is None
    if axes is None:
        fig = _new_figure((width, 2.05 * len(groups) + 0.8))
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
        shown = labels[i] if labels is not None and labels[i] is not None else names
        if len(shown) != len(names):  # type: ignore[arg-type]
            raise ValueError(f"timeseries: panel {i + 1} has {len(names)} signals and "
                             f"{len(shown)} labels")  # type: ignore[arg-type]
        series = [_signal(rec, n) for n in names]
        layered = _coincide(series)
        for k, (n, y) in enumerate(zip(shown, series)):  # type: ignore[arg-type]
            style = _STYLES[k % len(_STYLES)] if layered else {"lw": 1.4}
            a.plot(t, y, label=n, color=f"C{k % 10}", **style)
        marked = {"collision": False, "goal_reached": False}
        if events:
            for e in rec.events:
                kind = e.get("kind")
                if kind not in marked:
                    continue
                first = i == 0 and not marked[kind]
                marked[kind] = True
                a.axvline(float(e["t_s"]), color="C3" if kind == "collision" else "C2",
                          lw=0.9, alpha=0.75, zorder=1,
                          label=(("collision" if kind == "collision" else "goal reached")
                                 if first else None))
        a.grid(alpha=0.3)
        if titles is not None:
            a.set_title(titles[i], fontsize=9)
        a.set_ylabel(ylabels[i] if ylabels is not None else _group_ylabel(names), fontsize=9)
        a.set_xlabel("time [s]", fontsize=8)
        a.tick_params(labelsize=8)
        units = {_signal_quantity(n)[1] for n in names}
        unit = units.pop() if len(units) == 1 else None
        tt, shown_series = t, series
        if xlim is not None:
            lo, hi = (float(v) for v in xlim)
            a.set_xlim(lo, hi)
            window = (t >= lo) & (t <= hi)
            tt, shown_series = t[window], [y[window] for y in series]
            _fit_y(a, shown_series)
        if _clip_startup(a, tt, shown_series, skip_start_s, unit) is None:
            _rounding_floor(a, shown_series, unit)
        has_events = i == 0 and any(marked.values())
        if len(names) > 1 or titles is None or has_events:
            _legend_outside(a, fontsize=7,
                            title=legend_titles[i] if legend_titles is not None else None)
    return fig, axs, own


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
    labels: Sequence[Sequence[str] | None] | None = None,
    skip_start_s: float = 0.0,
    xlim: Sequence[float] | None = None,
) -> Figure:
    """Signals of a recording over time, one panel per group of signal names.

    ``groups`` is a list whose items are a signal name or a list of names drawn together
    (``[["sonar.left_m", "sonar.right_m"], "raw.avoid_obstacle.steer_rad"]``). Goals reached
    are marked with green and collisions with red vertical lines when ``events``.

    Each panel's y label is its quantity and unit from the signal names (``"range [m]"``,
    ``"steer [rad]"``) unless ``ylabels`` gives them; the x axes are ``time [s]``. Lines of
    one panel differ in width and dash pattern, so that identical lines stay visible; the
    legend is right of the panel (``labels`` gives the legend texts, a list per panel or None
    for the signal names). With ``skip_start_s`` > 0 a start-up peak in the first seconds that
    reaches far beyond the rest of the run is clipped, marked and noted above the panel.
    ``xlim`` ``(t0, t1)`` [s] shows that window, the y-limits fitted to the data in it. The
    default title (without ``axes``) names the run.
    """
    fig, _, own = _draw_timeseries(rec, groups, titles=titles, ylabels=ylabels, axes=axes,
                                   events=events, labels=labels, skip_start_s=skip_start_s,
                                   xlim=xlim)
    if title is None and own:
        title = f"Signals over time: {_run_brief(rec)}"
    return _finish_panels(fig, own, title, save)


def _finish_panels(fig: Figure, own: bool, title: str | None, save: PathLike | None) -> Figure:
    if title:
        fig.suptitle(_wrap(title, 90), fontsize=11)
    if own:
        _tight(fig)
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
        title: default ``"Sonar ranges and the <behaviour> steer output over time: ..."``.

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
    out_signal = f"raw.{behavior}.{output}"
    quantity, unit = _signal_quantity(out_signal)
    groups: list[str | Sequence[str]] = [*names, out_signal]

    def sonar_title(n: str) -> str:
        ring, _, rest = n.partition(".")
        what = "wall sensor" if ring == "wall_sonar" else "sonar"
        return f"{what} {_suffix_unit(rest)[0]}" if rest else n

    fig, _, own = _draw_timeseries(
        rec, groups, titles=[*(sonar_title(n) for n in names),
                             f"{behavior} output: {quantity} (before its gain)"],
        ylabels=[*(_label(*_signal_quantity(n)) for n in names), _label(quantity, unit)],
        axes=axes, events=True)
    if title is None and own:
        rings = sorted({"wall sensor" if n.startswith("wall_sonar.") else "sonar"
                        for n in names})
        title = (f"{' and '.join(r + ' ranges' for r in rings)} and the {behavior} {quantity} "
                 f"output over time: {_run_brief(rec)}")
        title = title[0].upper() + title[1:]
    return _finish_panels(fig, own, title, save)


def emotions(
    rec: Any,
    *,
    gains: bool = False,
    save: PathLike | None = None,
    title: str | None = None,
    axes: Sequence[Axes] | None = None,
) -> Figure:
    """Emotion levels over time (figure 5-11), optionally with the behaviour gains below.

    Levels and gains are dimensionless (``[-]``); the legends name the emotions and the
    behaviours (the signal names ``emotion.<name>``, ``gain.<behaviour>``)."""
    if not rec.emotion_names:
        raise ValueError("the recording has no emotions (its scenario has no [motivation] "
                         "with emotions)")
    groups: list[str | Sequence[str]] = [[f"emotion.{n}" for n in rec.emotion_names]]
    titles = ["emotions"]
    ylabels = ["emotion level [-]"]
    if gains:
        groups.append([f"gain.{n}" for n in rec.behavior_names])
        titles.append("behaviour gains")
        ylabels.append("gain [-]")
    fig, _, own = _draw_timeseries(rec, groups, titles=titles, ylabels=ylabels, axes=axes,
                                   events=True)
    if title is None and own:
        title = ("Emotion levels and behaviour gains over time" if gains
                 else "Emotion levels over time") + f": {_run_brief(rec)}"
    return _finish_panels(fig, own, title, save)


def _wheel_names(scenario: Any) -> list[str]:
    """``["1 front left", "2 rear left", ...]`` from the body-frame wheel positions."""
    out = []
    for i, (bx, by) in enumerate(_wheel_positions(scenario)[:4]):
        out.append(f"{i + 1} {'front' if bx >= 0 else 'rear'} {'left' if by >= 0 else 'right'}")
    return out


def kinematics(
    rec: Any,
    *,
    save: PathLike | None = None,
    title: str | None = None,
    axes: Sequence[Axes] | None = None,
    skip_start_s: float = 0.5,
) -> Figure:
    """Kinematic and dynamic variables (figure 5-15) in six panels (``axes`` may give them):
    wheel angles [rad], wheel speeds [rad/s], wheel torques [N m], the body velocity vx, vy
    [m/s], the yaw rate [rad/s] and the mechanical power [W].

    The four wheels of a panel are drawn in different widths and dash patterns, so that
    identical lines stay visible; the legend ("wheels 1-4") says when all four are equal. The
    y-limits come from the run after its first ``skip_start_s`` seconds: a start-up peak that
    reaches far beyond them (an ideal drive's first-tick torque) is clipped, marked with a red
    triangle and noted above its panel (``skip_start_s=0`` shows everything)."""
    if axes is not None and len(axes) != 6:
        raise ValueError(f"kinematics: {len(axes)} axes for 6 panels (wheel angles, speeds, "
                         "torques, body velocity, yaw rate, power)")
    wheels = range(1, 5)
    names = _wheel_names(getattr(rec, "scenario", None))
    groups: list[str | Sequence[str]] = [
        [f"steer_angle_{i}_rad" for i in wheels],
        [f"wheel_speed_{i}_radps" for i in wheels],
        [f"wheel_torque_{i}_nm" for i in wheels],
        ["vx_mps", "vy_mps"],
        ["yaw_rate_radps"],
        ["power_w"],
    ]
    wheel_title = []
    for g in groups[:3]:
        cols = np.vstack([_signal(rec, n) for n in g])
        same = bool(np.allclose(cols, cols[0], rtol=1e-9, atol=1e-12, equal_nan=True))
        wheel_title.append("wheels 1-4" + (" (all four equal)" if same else ""))
    fig, _, own = _draw_timeseries(
        rec, groups,
        titles=["wheel steering angles", "wheel speeds", "wheel torques",
                "body velocity (body frame)", "body yaw rate", "mechanical power"],
        ylabels=["wheel angle [rad]", "wheel speed [rad/s]", "torque [N m]", "velocity [m/s]",
                 "yaw rate [rad/s]", "power [W]"],
        labels=[names, names, names, ["vx (forward)", "vy (left)"], None, None],
        legend_titles=[*wheel_title, None, None, None],
        axes=axes, events=True, skip_start_s=skip_start_s)
    if title is None and own:
        title = ("Wheel angles, speeds and torques, body velocity, yaw rate and power over "
                 f"time: {_run_brief(rec)}")
    return _finish_panels(fig, own, title, save)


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
