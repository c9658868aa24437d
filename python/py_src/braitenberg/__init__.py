"""braitenberg: behaviour-based fuzzy control of mobile robots.

The heavy lifting is done by the Rust core (``braitenberg._native``); this package adds
Python conveniences, plots and the command line.

- :mod:`braitenberg.fuzzy`: fuzzy inference (:class:`~braitenberg.fuzzy.FuzzySystem`, term
  classes, :class:`~braitenberg.fuzzy.Variable`) and :mod:`braitenberg.fuzzy.thesis`.
- Exceptions: :class:`BraitenbergError` and, under it, :class:`FuzzyError` with
  :class:`DefinitionError` / :class:`ParseError` / :class:`InputError` (also ``ValueError``)
  and :class:`NoRuleFiredError`; :class:`RobotError` with :class:`RobotValueError` (also
  ``ValueError``).
- :mod:`braitenberg.robot`: the 4WS4WD robot of chapter 4 (:class:`~braitenberg.robot.Chassis`,
  kinematics, dynamics) and the drives (:class:`~braitenberg.robot.FourWheelSteer`,
  :class:`~braitenberg.robot.DifferentialDrive`, :class:`~braitenberg.robot.CarLike`).
- :mod:`braitenberg.sim`: scenarios, runs, recordings, sweeps.
- :mod:`braitenberg.data`: the scenarios and thesis fuzzy systems that ship, by name
  (``data.scenarios()``, ``data.scenario("avoid_gain")``, ``data.fuzzy_system(...)``).
"""

from braitenberg import data, fuzzy, robot, sim
from braitenberg._native import (
    BraitenbergError,
    DefinitionError,
    FuzzyError,
    InputError,
    NoRuleFiredError,
    ParseError,
    RobotError,
    RobotValueError,
    ScenarioError,
    SimulationError,
    __version__,
)

__all__ = [
    "BraitenbergError",
    "DefinitionError",
    "FuzzyError",
    "InputError",
    "NoRuleFiredError",
    "ParseError",
    "RobotError",
    "RobotValueError",
    "ScenarioError",
    "SimulationError",
    "__version__",
    "data",
    "fuzzy",
    "robot",
    "sim",
]
