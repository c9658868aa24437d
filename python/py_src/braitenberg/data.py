"""The scenarios and thesis fuzzy systems that ship with braitenberg, by name.

Everything here is inside the installed package (the scenario files are built into the native
module, the thesis systems are the fuzzy crate's), so it works after ``pip install``, without
a checkout of the repository::

    from braitenberg import data

    data.scenarios()                          # ['avoid_gain', 'blind_spot', ...]
    scenario = data.scenario("avoid_gain")    # a braitenberg.sim.Scenario
    data.scenario_text("navigate")            # the TOML file as shipped, comments included
    data.fuzzy_systems()                      # ['move_to_goal', ..., 'wall_following']
    avoid = data.fuzzy_system("obstacle_avoidance")       # a FuzzySystem
    data.fuzzy_system_text("two_sensor_example", "fis")   # the system as a .fis file
    data.export("examples")   # examples/scenarios/*.toml, examples/fuzzy/*.{fis,fll,fcl}

The scenarios are the source repository's ``scenarios/*.toml`` (their results and the
world geometry are described in ``scenarios/README.md`` there); the fuzzy systems are
tables 3-1 to 3-3 and the two-sensor example of Şirin (2005), the same as
:mod:`braitenberg.fuzzy.thesis` builds and the source repository's
``crates/fuzzy/data/thesis/`` files hold. An unknown name raises :class:`UnknownNameError`,
which says which names exist. ``sim.Scenario.builtin(name)`` and ``FuzzySystem.builtin(name)``
are the same as :func:`scenario` and :func:`fuzzy_system`.
"""

from __future__ import annotations

import difflib
import os
from pathlib import Path

from braitenberg import _native, sim
from braitenberg.fuzzy import FuzzySystem, thesis

__all__ = [
    "FUZZY_FORMATS",
    "UnknownNameError",
    "export",
    "fuzzy_system",
    "fuzzy_system_text",
    "fuzzy_systems",
    "scenario",
    "scenario_text",
    "scenarios",
]

#: The file formats a thesis system can be written in: MATLAB, fuzzylite, IEC 61131-7.
FUZZY_FORMATS = ("fis", "fll", "fcl")

# The thesis systems the fuzzy crate ships as files (crates/fuzzy/data/thesis/ in the source
# repository), each built by the function of the same name in braitenberg.fuzzy.thesis.
_FUZZY_SYSTEMS = (
    "move_to_goal",
    "move_to_goal_clear_ahead",
    "obstacle_avoidance",
    "two_sensor_example",
    "wall_following",
)


class UnknownNameError(KeyError, ValueError):
    """A scenario or fuzzy system name that does not ship; the message lists those that do."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else ""


def _unknown(what: str, name: object, known: list[str]) -> UnknownNameError:
    close = difflib.get_close_matches(str(name), known, n=1)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    return UnknownNameError(
        f"no built-in {what} named {name!r}{hint}; the built-in {what}s are: "
        + ", ".join(known)
    )


def _scenario_files() -> dict[str, str]:
    return {
        Path(file).stem: text for file, text in sorted(_native.builtin_scenarios().items())
    }


def scenarios() -> list[str]:
    """The names of the built-in scenarios, sorted (``"avoid_gain"``, ``"navigate"``, ...)."""
    return sorted(_scenario_files())


def scenario_text(name: str) -> str:
    """The TOML text of the built-in scenario ``name`` as shipped (with its comments).

    ``name`` may carry the file's ``.toml`` suffix. Write it to a file to edit it and run it
    with ``braitenberg run FILE``.

    Raises:
        UnknownNameError: no such scenario (the message lists those that exist).
    """
    files = _scenario_files()
    stem = name[: -len(".toml")] if isinstance(name, str) and name.endswith(".toml") else name
    try:
        return files[stem]
    except (KeyError, TypeError):
        raise _unknown("scenario", name, sorted(files)) from None


def scenario(name: str) -> sim.Scenario:
    """The built-in scenario ``name`` (e.g. ``"avoid_gain"``) as a :class:`sim.Scenario`.

    Raises:
        UnknownNameError: no such scenario (the message lists those that exist).
    """
    return sim.Scenario.from_str(scenario_text(name), "toml")


def fuzzy_systems() -> list[str]:
    """The names of the thesis fuzzy systems that ship, sorted.

    ``"obstacle_avoidance"`` (table 3-1), ``"move_to_goal"`` (table 3-2) and
    ``"move_to_goal_clear_ahead"`` (its clear "ahead"), ``"wall_following"`` (table 3-3),
    ``"two_sensor_example"`` (section 3.1.3's worked example). Section 3.1.1's age sets,
    a calibration of lost figures, are :func:`braitenberg.fuzzy.thesis.age_groups`.
    """
    return list(_FUZZY_SYSTEMS)


def _fuzzy_name(name: object) -> str:
    stem = name
    if isinstance(name, str):
        for fmt in FUZZY_FORMATS:
            if name.endswith("." + fmt):
                stem = name[: -len(fmt) - 1]
    if stem not in _FUZZY_SYSTEMS:
        raise _unknown("fuzzy system", name, list(_FUZZY_SYSTEMS))
    return str(stem)


def fuzzy_system(name: str) -> FuzzySystem:
    """A new thesis fuzzy system ``name`` (e.g. ``"obstacle_avoidance"``).

    ``name`` may carry a file suffix (``"two_sensor_example.fis"``): every format holds the
    same system.

    Raises:
        UnknownNameError: no such system (the message lists those that exist).
    """
    system: FuzzySystem = getattr(thesis, _fuzzy_name(name))()
    return system


def fuzzy_system_text(name: str, format: str = "fis") -> str:
    """The thesis system ``name`` as the text of a ``format`` file (``"fis"``, ``"fll"`` or
    ``"fcl"``): the file of that name the fuzzy crate ships, which
    ``FuzzySystem.from_string(text, format)`` reads back.

    Raises:
        UnknownNameError: no such system.
        ValueError: ``format`` is not one of :data:`FUZZY_FORMATS`.
    """
    stem = _fuzzy_name(name)
    if format not in FUZZY_FORMATS:
        raise ValueError(
            f"format must be one of {', '.join(map(repr, FUZZY_FORMATS))} (got {format!r})"
        )
    return fuzzy_system(stem).to_string(format)


def export(directory: str | os.PathLike[str], *, overwrite: bool = False) -> list[Path]:
    """Writes every built-in scenario and thesis system as files into ``directory``.

    ``directory/scenarios/NAME.toml`` for each scenario and ``directory/fuzzy/NAME.fis``,
    ``.fll`` and ``.fcl`` for each system (the folders are created), so that the command
    line and file-based examples run outside a checkout, e.g.
    ``braitenberg run examples/scenarios/goal_loop.toml``.

    Returns:
        The paths written, scenarios first.

    Raises:
        FileExistsError: a file is already there and ``overwrite`` is false (nothing is
            written then).
    """
    root = Path(directory)
    files: dict[Path, str] = {
        root / "scenarios" / f"{name}.toml": text for name, text in _scenario_files().items()
    }
    for name in _FUZZY_SYSTEMS:
        for fmt in FUZZY_FORMATS:
            files[root / "fuzzy" / f"{name}.{fmt}"] = fuzzy_system_text(name, fmt)
    if not overwrite:
        existing = [str(p) for p in files if p.exists()]
        if existing:
            raise FileExistsError(
                f"{len(existing)} file(s) already exist, e.g. {existing[0]}; "
                "pass overwrite=True to replace them"
            )
    for path, text in files.items():
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return list(files)
