"""Type stubs of the native module ``braitenberg._native`` (built from ``python/src``)."""

import os
from collections.abc import Callable, Mapping, Sequence
from typing import Any, Literal, final, overload

from typing_extensions import Self, disjoint_base

import numpy as np
import numpy.typing as npt

__all__ = [
    "ETA_SIGMA_MIN",
    "HOLD_THRESHOLD_MPS",
    "LOOP_MAX_FARTHEST_M",
    "LOOP_MIN_LAPS",
    "MAX_DT_S",
    "MAX_INPUT_MAGNITUDE",
    "MIN_WHEEL_SEPARATION_M",
    "BodyTwist",
    "BraitenbergError",
    "CarLike",
    "Chassis",
    "DifferentialDrive",
    "FourWheelSteer",
    "Icr",
    "IkSolution",
    "Posture",
    "RobotError",
    "RobotValueError",
    "Scenario",
    "ScenarioError",
    "Simulation",
    "SimulationError",
    "TickRecord",
    "DefinitionError",
    "FuzzyError",
    "FuzzySystem",
    "InputError",
    "NoRuleFiredError",
    "Orbit",
    "ParseError",
    "__version__",
    "barn_metric",
    "builtin_scenarios",
    "distribute_torque",
    "integrate_arc",
    "integrate_rk4",
    "move_to_goal",
    "move_to_goal_clear_ahead",
    "nav_run",
    "nav_scenario",
    "nav_table",
    "nav_worlds",
    "obstacle_avoidance",
    "orbit",
    "printed_even_distribution",
    "run_batch_raw",
    "switches_per_s",
    "two_sensor_example",
    "wall_following",
    "wrap_angle",
]

__version__: str

class BraitenbergError(Exception):
    """Base class of every error raised by braitenberg."""

class FuzzyError(BraitenbergError):
    """An error of the fuzzy engine; ``kind`` names the variant, its fields are attributes."""

    kind: str

class DefinitionError(FuzzyError, ValueError):
    """A system description the engine refuses."""

class ParseError(DefinitionError):
    """Rule text, or a .fis/.fll/.fcl file or text, that does not parse."""

    column: int
    expected: str
    found: str
    # set for .fis/.fll/.fcl text (FuzzySystem.load / from_string)
    line: int
    format: str
    construct: str
    path: str | None

class InputError(FuzzyError, ValueError):
    """An input value or argument an evaluation refuses."""

class NoRuleFiredError(FuzzyError):
    """No rule fired for an output whose no-rule-fired policy is "error"."""

    output: str

class RobotError(BraitenbergError):
    """An error of the robot model; ``kind`` names the variant, its fields are attributes."""

    kind: str

class RobotValueError(RobotError, ValueError):
    """A value the robot model refuses (configuration, NaN/out-of-range input, time step)."""

class ScenarioError(BraitenbergError, ValueError):
    """A scenario, or a value given to a simulation, that the simulator refuses."""

    kind: str
    field: str | None

class SimulationError(BraitenbergError):
    """A simulation that cannot go on (the drive refused a command)."""

    kind: str

_Rules = Sequence[str | Mapping[str, Any]]
# An input value: a float, an integer (exact within 2**53) or a numpy real scalar; not a bool.
_Number = float | int | np.floating[Any] | np.integer[Any]
_Values = Sequence[_Number] | npt.NDArray[Any]

@final
class FuzzySystem:
    """A fuzzy inference system (Mamdani or Sugeno), ready to evaluate."""

    @classmethod
    def build(
        cls,
        *,
        name: str,
        inputs: Sequence[Any],
        outputs: Sequence[Any],
        rules: _Rules,
        conjunction: str | None = None,
        disjunction: str | None = None,
        implication: str | None = None,
        aggregation: str | None = None,
        resolution: int | None = None,
    ) -> FuzzySystem:
        """Builds a system from keyword arguments."""
    @classmethod
    def from_dict(cls, description: Mapping[str, Any]) -> FuzzySystem:
        """Builds a system from a description (as :meth:`to_dict` returns it)."""
    @classmethod
    def from_json(cls, text: str) -> FuzzySystem:
        """Builds a system from JSON text (as :meth:`to_json` writes it)."""
    @classmethod
    def builtin(cls, name: str) -> FuzzySystem:
        """A thesis system that ships, by name: ``braitenberg.data.fuzzy_system(name)``."""
    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> FuzzySystem:
        """Reads a ``.fis``, ``.fll`` or ``.fcl`` file (format by extension)."""
    def save(
        self,
        path: str | os.PathLike[str],
        dialect: Literal["standard", "fuzzylite", "jfuzzylogic"] = "standard",
    ) -> None:
        """Writes a ``.fis``, ``.fll`` or ``.fcl`` file (format by extension; FCL in ``dialect``)."""
    @classmethod
    def from_string(cls, text: str, format: str) -> FuzzySystem:
        """Reads a system from text in ``format`` (``"fis"``, ``"fll"`` or ``"fcl"``)."""
    def to_string(
        self, format: str, dialect: Literal["standard", "fuzzylite", "jfuzzylogic"] = "standard"
    ) -> str:
        """The system as text in ``format`` (``"fis"``, ``"fll"`` or ``"fcl"``; FCL in ``dialect``)."""
    def to_dict(self, rule_format: Literal["text", "postfix"] = "text") -> dict[str, Any]:
        """The description of this system."""
    def to_json(
        self, indent: int | str | None = None, rule_format: Literal["text", "postfix"] = "text"
    ) -> str:
        """The description as JSON text."""
    @overload
    def evaluate(self, **inputs: _Number) -> dict[str, float]: ...
    @overload
    def evaluate(self, inputs: Mapping[str, _Number], /) -> dict[str, float]: ...
    @overload
    def evaluate(self, values: _Values, /) -> dict[str, float]: ...
    @overload
    def evaluate(self, *values: _Number) -> dict[str, float]:
        """Evaluates the system and returns ``{output name: value}``.

        Inputs by keyword, as one mapping, as one sequence (list, tuple, 1-D array of any real
        dtype) or as one number per input in order (``evaluate(8.0, 20.0)``); bools are refused.
        """
    @overload
    def __call__(self, **inputs: _Number) -> dict[str, float]: ...
    @overload
    def __call__(self, inputs: Mapping[str, _Number], /) -> dict[str, float]: ...
    @overload
    def __call__(self, values: _Values, /) -> dict[str, float]: ...
    @overload
    def __call__(self, *values: _Number) -> dict[str, float]:
        """Same as :meth:`evaluate`."""
    def evaluate_values(self, values: _Values) -> tuple[float, ...]:
        """The fast path for one evaluation: input values in order to output values in order."""
    def evaluate_array(
        self, array: npt.ArrayLike, *, threads: int | None = None
    ) -> npt.NDArray[np.float64]:
        """Evaluates ``(n_inputs,)`` or ``(n_rows, n_inputs)`` arrays, without the GIL.

        ``array``: any real dtype or array-like (lists, tuples, nested lists), converted to
        float64 where that is exact (float16/32, integers within 2**53); bool, complex and
        ``longdouble`` arrays are refused. ``threads``: at most this many threads for a 2-D
        batch (``None``: every core)."""
    def firing_strengths(self) -> npt.NDArray[np.float64]:
        """The firing strength of every rule in the last evaluation."""
    def aggregated_set(self, output: str, xs: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """The degree of ``output``'s aggregated set at each of ``xs`` (last evaluation)."""
    def output_fired(self, output: str) -> bool:
        """Whether any rule fired for ``output`` in the last evaluation."""
    def reset(self) -> None:
        """Forgets the last evaluation."""
    def copy(self) -> FuzzySystem:
        """An independent copy with fresh working memory."""
    def __copy__(self) -> FuzzySystem: ...
    def __deepcopy__(self, memo: Any) -> FuzzySystem: ...
    def __reduce__(self) -> tuple[Any, tuple[dict[str, Any]]]: ...
    def __eq__(self, value: object, /) -> bool: ...
    @property
    def name(self) -> str:
        """The system's name."""
    @property
    def inputs(self) -> dict[str, tuple[float, float]]:
        """``{input name: (min, max)}``, in input order."""
    @property
    def outputs(self) -> dict[str, tuple[float, float]]:
        """``{output name: (min, max)}``, in output order."""
    @property
    def rules(self) -> list[str]:
        """The rules as text, in order."""

def two_sensor_example() -> FuzzySystem:
    """Section 3.2's two-sensor example."""

def obstacle_avoidance() -> FuzzySystem:
    """Table 3-1: six sonar ranges to a steer angle."""

def move_to_goal() -> FuzzySystem:
    """Table 3-2, narrow "ahead"."""

def move_to_goal_clear_ahead() -> FuzzySystem:
    """Table 3-2 with the wide "clear ahead"."""

def wall_following() -> FuzzySystem:
    """Table 3-3: front, left and right sonar ranges to a wall-following steer angle."""

# --- braitenberg.robot --------------------------------------------------------------------

MAX_INPUT_MAGNITUDE: float
MAX_DT_S: float
HOLD_THRESHOLD_MPS: float
ETA_SIGMA_MIN: float
MIN_WHEEL_SEPARATION_M: float

_F64 = npt.NDArray[np.float64]
_Vec = Sequence[float] | npt.NDArray[Any]
_Rows = Sequence[Sequence[float]] | npt.NDArray[Any]
_PostureLike = Posture | _Vec
_TwistLike = BodyTwist | _Vec
_Command = (
    BodyTwist
    | tuple[Literal["twist"], float, float, float]
    | tuple[Literal["steer"], float, float, float]
    | tuple[Literal["steer_eta"], float, float, float]
)
_Kind = Literal["twist", "steer", "steer_eta"]
_Distribution = Literal["equal_magnitude", "minimum_norm"]
_Integrator = Literal["exact_arc", "rk4"]

@final
class Posture:
    """Position and heading of the body in the world frame (equation 4.1)."""

    def __new__(cls, x_m: float = 0.0, y_m: float = 0.0, heading_rad: float = 0.0) -> Posture: ...
    @property
    def x_m(self) -> float:
        """World x of the body origin [m]."""
    @property
    def y_m(self) -> float:
        """World y of the body origin [m]."""
    @property
    def heading_rad(self) -> float:
        """Heading of the body x axis, counter-clockwise from world x [rad]."""
    def to_array(self) -> _F64:
        """``(x_m, y_m, heading_rad)`` as a float64 array of shape ``(3,)``."""
    def rotation_matrix(self) -> _F64:
        """``R(theta)`` of equation 4.2, shape ``(3, 3)``."""
    def world_rate(self, twist: _TwistLike) -> _F64:
        """The posture rate ``R(theta)^T twist``, shape ``(3,)``."""
    def wrapped(self) -> Posture:
        """The same posture with the heading wrapped into ``[-pi, pi)``."""
    def world_to_body(self, x_world_m: float, y_world_m: float) -> tuple[float, float]:
        """A world point expressed in the body frame [m]."""
    def __eq__(self, other: object, /) -> bool: ...
    def __ne__(self, other: object, /) -> bool: ...
    def __hash__(self) -> int: ...
    def __reduce__(self) -> tuple[type[Posture], tuple[float, float, float]]: ...

@final
class BodyTwist:
    """Velocity of the body in the body frame (x forward, y left)."""

    def __new__(
        cls, vx_mps: float = 0.0, vy_mps: float = 0.0, yaw_rate_radps: float = 0.0
    ) -> BodyTwist: ...
    @property
    def vx_mps(self) -> float:
        """Forward speed of the body origin [m/s]."""
    @property
    def vy_mps(self) -> float:
        """Lateral (leftward) speed of the body origin [m/s]."""
    @property
    def yaw_rate_radps(self) -> float:
        """Yaw rate, counter-clockwise positive [rad/s]."""
    def to_array(self) -> _F64:
        """``(vx_mps, vy_mps, yaw_rate_radps)`` as a float64 array of shape ``(3,)``."""
    def scaled(self, k: float) -> BodyTwist:
        """The twist multiplied by ``k``."""
    def point_velocity(self, x_m: float, y_m: float) -> tuple[float, float]:
        """Velocity of a body point, in the body frame [m/s]."""
    def icr(self) -> Icr:
        """The instantaneous centre of rotation of this twist."""
    def __eq__(self, other: object, /) -> bool: ...
    def __ne__(self, other: object, /) -> bool: ...
    def __hash__(self) -> int: ...
    def __reduce__(self) -> tuple[type[BodyTwist], tuple[float, float, float]]: ...

@final
class Icr:
    """Instantaneous centre of rotation, in the body frame."""

    @property
    def kind(self) -> Literal["point", "at_infinity", "undetermined"]:
        """``"point"``, ``"at_infinity"`` or ``"undetermined"``."""
    @property
    def x_m(self) -> float | None:
        """Body x of the ICR [m]."""
    @property
    def y_m(self) -> float | None:
        """Body y of the ICR [m]."""
    @property
    def direction_rad(self) -> float | None:
        """Direction of the translation in the body frame [rad]."""
    def __eq__(self, other: object, /) -> bool: ...
    def __ne__(self, other: object, /) -> bool: ...

@final
class IkSolution:
    """Result of :meth:`Chassis.inverse_kinematics`."""

    @property
    def steer_angles_rad(self) -> _F64:
        """Steer angle of each wheel [rad], shape ``(4,)``."""
    @property
    def wheel_speeds_radps(self) -> _F64:
        """Spin rate of each wheel [rad/s], shape ``(4,)``."""
    @property
    def twist(self) -> BodyTwist:
        """The twist the wheels realise."""
    @property
    def speed_scale(self) -> float:
        """Factor applied to every spin rate for the wheel speed limits."""
    @property
    def steer_rate_limited(self) -> bool:
        """Whether a steer-rate limit held some wheel back."""
    @property
    def held(self) -> bool:
        """Whether the command was zero and the wheels kept their angles."""
    @property
    def reversed(self) -> tuple[bool, bool, bool, bool]:
        """Per wheel, whether shortest steering chose the reverse heading."""

@final
class TickRecord:
    """Everything one drive tick produced."""

    @property
    def dt_s(self) -> float:
        """Length of the tick [s]."""
    @property
    def posture(self) -> Posture:
        """Posture at the end of the tick."""
    @property
    def twist(self) -> BodyTwist:
        """Body twist during the tick."""
    @property
    def eta(self) -> float | None:
        """The thesis's ``eta`` [1/s], or ``None``."""
    @property
    def icr(self) -> Icr:
        """ICR of the twist."""
    @property
    def wheel_count(self) -> int:
        """Number of meaningful entries in the wheel arrays."""
    @property
    def steer_angles_rad(self) -> _F64:
        """Steer angle of each wheel [rad], shape ``(4,)``."""
    @property
    def wheel_speeds_radps(self) -> _F64:
        """Spin rate of each wheel [rad/s], shape ``(4,)``."""
    @property
    def wheel_torques_nm(self) -> _F64:
        """Drive torque of each wheel [N m], shape ``(4,)``."""
    @property
    def effort_nm(self) -> float | None:
        """The computed-torque effort [N m], or ``None``."""
    @property
    def power_w(self) -> float:
        """Mechanical power of the drive torques [W]."""
    @property
    def speed_scale(self) -> float:
        """Factor applied to the command for the wheel speed limits."""
    @property
    def steer_rate_limited(self) -> bool:
        """Whether a steer-rate limit held some wheel back."""
    @property
    def steer_saturated(self) -> bool:
        """Whether a steer-angle limit cut the command."""
    @property
    def torque_saturated(self) -> bool:
        """Whether a wheel torque limit cut the torques."""
    @property
    def slip_residual_mps(self) -> float:
        """Largest lateral slip speed of a wheel [m/s]."""
    def to_dict(self) -> dict[str, Any]:
        """The record as a dict of plain Python values."""

@final
class Chassis:
    """A validated 4WS4WD chassis with the kinematics and dynamics of chapter 4."""

    def __new__(cls, config: Mapping[str, Any] | None = None) -> Chassis: ...
    @staticmethod
    def thesis() -> Chassis:
        """The thesis robot of table 5-1."""
    @staticmethod
    def from_dict(config: Mapping[str, Any]) -> Chassis:
        """A chassis from a configuration dict."""
    @staticmethod
    def from_toml(text: str) -> Chassis:
        """A chassis from TOML text."""
    @staticmethod
    def from_json(text: str) -> Chassis:
        """A chassis from JSON text."""
    def to_dict(self) -> dict[str, Any]:
        """The configuration as a dict."""
    def to_toml(self) -> str:
        """The configuration as TOML text."""
    def to_json(self, indent: int | str | None = None) -> str:
        """The configuration as JSON text."""
    def __reduce__(self) -> tuple[Any, tuple[dict[str, Any]]]: ...
    def __eq__(self, other: object, /) -> bool: ...
    def __ne__(self, other: object, /) -> bool: ...
    @property
    def mount_distances_m(self) -> _F64:
        """Mount distances ``l_i`` [m], shape ``(4,)``."""
    @property
    def mount_angles_rad(self) -> _F64:
        """Mount angles ``gamma_i`` [rad], shape ``(4,)``."""
    @property
    def radii_m(self) -> _F64:
        """Wheel radii [m], shape ``(4,)``."""
    @property
    def wheel_masses_kg(self) -> _F64:
        """Wheel masses [kg], shape ``(4,)``."""
    @property
    def spin_inertias_kgm2(self) -> _F64:
        """Wheel spin inertias [kg m^2], shape ``(4,)``."""
    @property
    def wheel_positions_m(self) -> _F64:
        """Body-frame contact points [m], shape ``(4, 2)``."""
    @property
    def frame_mass_kg(self) -> float:
        """Frame mass [kg]."""
    @property
    def frame_yaw_inertia_kgm2(self) -> float:
        """Frame yaw inertia [kg m^2]."""
    @property
    def total_mass_kg(self) -> float:
        """Frame plus wheel masses [kg]."""
    @property
    def yaw_inertia_kgm2(self) -> float:
        """Total yaw inertia about the body origin [kg m^2]."""
    @property
    def reference_length_m(self) -> float:
        """Mean mount distance [m]."""
    def icr(self, beta_1_rad: float, beta_2_rad: float) -> Icr:
        """The ICR fixed by the steer pair, from Sigma."""
    def icr_geometric(self, beta_1_rad: float, beta_2_rad: float) -> Icr:
        """The ICR as the intersection of the axle lines of wheels 1 and 2."""
    def sigma(self, beta_1_rad: float, beta_2_rad: float) -> _F64:
        """``Sigma(beta_c)`` of equation 4.10, shape ``(3,)``."""
    def sigma_derivative(self, beta_1_rad: float, beta_2_rad: float) -> _F64:
        """``dSigma/dbeta_c``, shape ``(3, 2)``."""
    def wheel_angles_from_pair(self, beta_1_rad: float, beta_2_rad: float) -> _F64:
        """The four wheel angles for the pair (exact beta_3, beta_4), shape ``(4,)``."""
    @staticmethod
    def printed_beta_3_4(
        beta_1_rad: float, beta_2_rad: float, *, d14_m: float, d12_m: float
    ) -> tuple[float, float] | None:
        """Equations 4.5/4.6 as printed."""
    def rotation_in_place_angles(self) -> _F64:
        """Exact rotation-in-place angles, shape ``(4,)``."""
    def j1(self, angles: _Vec) -> _F64:
        """``J1(beta)``, shape ``(4, 3)``."""
    def c1(self, angles: _Vec) -> _F64:
        """``C1(beta)``, shape ``(4, 3)``."""
    def j2(self) -> _F64:
        """``J2 = diag(r_i)``, shape ``(4, 4)``."""
    def spin_rates(self, angles: _Vec, twist: _TwistLike) -> _F64:
        """Spin rates ``J2^-1 J1(beta) twist``, shape ``(4,)``."""
    def slip_residual_mps(self, angles: _Vec, twist: _TwistLike) -> float:
        """Largest no-slip residual [m/s]."""
    def robot_type(self, angles: _Vec) -> tuple[int, int]:
        """``(mobility, steerability)`` at four wheel angles."""
    def pair_motion(self, beta_1_rad: float, beta_2_rad: float) -> tuple[BodyTwist, float, bool]:
        """``(unit_twist, eta_per_mps, degenerate)`` of the steer pair."""
    def eta_of(
        self, beta_1_rad: float, beta_2_rad: float, *, twist: _TwistLike
    ) -> float | None:
        """The thesis's ``eta`` of a twist for the pair [1/s]."""
    def contact_heading(self, wheel: int, twist: _TwistLike) -> float | None:
        """Heading of a wheel's contact-point velocity [rad]."""
    def wheel_velocities(self, twist: _TwistLike) -> _F64:
        """Wheel contact-point velocities [m/s], shape ``(4, 2)``."""
    def posture_rate(self, posture: _PostureLike, twist: _TwistLike) -> _F64:
        """The posture rate of equation 4.11, shape ``(3,)``."""
    def inverse_kinematics(
        self, twist: _TwistLike, previous_angles: _Vec | None = None, *, dt_s: float | None = None
    ) -> IkSolution:
        """Inverse kinematics: a body twist to wheel angles and spin rates."""
    def forward_kinematics(self, angles: _Vec, speeds: _Vec) -> tuple[BodyTwist, float]:
        """Forward kinematics: ``(twist, residual_rms_mps)``."""
    def inverse_kinematics_array(
        self, twists: _Rows, previous_angles: _Vec | None = None, *, dt_s: float | None = None
    ) -> tuple[_F64, _F64]:
        """Inverse kinematics of ``(n, 3)`` twists: ``(angles (n, 4), speeds (n, 4))``."""
    def forward_kinematics_array(self, angles: _Rows, speeds: _Rows) -> tuple[_F64, _F64]:
        """Forward kinematics of ``(n, 4)`` rows: ``(twists (n, 3), residuals (n,))``."""
    def mass_matrix(self) -> _F64:
        """The mass matrix of equation 4.12, shape ``(3, 3)``."""
    def e_matrix(self, angles: _Vec) -> _F64:
        """``E = J1^T J2^-1``, shape ``(3, 4)``."""
    def effort_coefficients(self, beta_1_rad: float, beta_2_rad: float) -> _F64:
        """``a = Sigma^T E``, shape ``(4,)``."""
    def h1(self, beta_1_rad: float, beta_2_rad: float) -> float:
        """``h1(beta)`` of equation 4.14."""
    def phi1(self, beta_1_rad: float, beta_2_rad: float) -> _F64:
        """``Phi1(beta)`` of equation 4.15, shape ``(2,)``."""
    def drive_effort(
        self,
        beta_1_rad: float,
        beta_2_rad: float,
        *,
        eta: float,
        eta_dot: float,
        zeta_radps: tuple[float, float] = ...,
    ) -> float:
        """The effort ``L = h1 eta_dot + Phi1 zeta eta`` [N m]."""
    def computed_torques(
        self,
        beta_1_rad: float,
        beta_2_rad: float,
        *,
        eta: float,
        eta_dot: float,
        zeta_radps: tuple[float, float] = ...,
        distribution: _Distribution = "equal_magnitude",
    ) -> tuple[_F64, bool]:
        """Computed-torque wheel torques: ``(torques_nm (4,), saturated)``."""

def integrate_arc(posture: _PostureLike, twist: _TwistLike, dt_s: float) -> Posture:
    """Exact posture after ``dt_s`` at a constant body twist."""

def integrate_rk4(
    posture: _PostureLike,
    twist: _TwistLike | Callable[[float, Posture], _TwistLike],
    dt_s: float,
) -> Posture:
    """One RK4 step of the posture rate."""

def wrap_angle(angle_rad: float) -> float:
    """Wraps an angle into ``[-pi, pi)``."""

def distribute_torque(
    a: _Vec,
    effort_nm: float,
    *,
    distribution: _Distribution = "equal_magnitude",
    max_torque_nm: float | Sequence[float | None] | None = None,
) -> tuple[_F64, bool]:
    """Splits an effort over the wheels: ``(torques_nm (4,), saturated)``."""

def printed_even_distribution(a: _Vec, effort_nm: float) -> _F64 | None:
    """Equations 4.19-4.20 as printed, or ``None`` where they divide by zero."""

@final
class FourWheelSteer:
    """The thesis's 4-wheel-steered, 4-wheel-driven robot."""

    def __new__(
        cls,
        chassis: Chassis | None = None,
        posture: _PostureLike | None = None,
        *,
        distribution: _Distribution = "equal_magnitude",
        integrator: _Integrator = "exact_arc",
    ) -> FourWheelSteer: ...
    @staticmethod
    def thesis() -> FourWheelSteer:
        """The thesis robot at the origin."""
    @property
    def chassis(self) -> Chassis:
        """The chassis (a copy)."""
    @property
    def twist(self) -> BodyTwist:
        """The body twist of the last tick."""
    @property
    def distribution(self) -> _Distribution:
        """How the effort is split over the wheels."""
    @distribution.setter
    def distribution(self, distribution: _Distribution) -> None: ...
    def set_wheels(self, angles: _Vec, speeds: _Vec) -> None:
        """Sets the wheel state from angles and spin rates."""
    @property
    def name(self) -> str:
        """Short name of the drive type."""
    @property
    def posture(self) -> Posture:
        """Current posture in the world frame (assignable)."""
    @posture.setter
    def posture(self, posture: _PostureLike) -> None: ...
    @property
    def wheels(self) -> tuple[_F64, _F64]:
        """Current wheel angles [rad] and spin rates [rad/s]."""
    @property
    def integrator(self) -> _Integrator:
        """The posture integrator."""
    @integrator.setter
    def integrator(self, integrator: _Integrator) -> None: ...
    def step(self, command: _Command, dt_s: float) -> TickRecord:
        """Advances one tick under ``command``."""
    def run(self, commands: _Rows, dt_s: float, *, kind: _Kind = "twist") -> dict[str, _F64]:
        """Steps once per row of ``commands`` and returns the time series."""
    def copy(self) -> FourWheelSteer:
        """An independent copy."""
    def __copy__(self) -> FourWheelSteer: ...
    def __deepcopy__(self, memo: Any, /) -> FourWheelSteer: ...

@final
class DifferentialDrive:
    """A differential drive (two coaxial driven wheels)."""

    def __new__(
        cls,
        config: Mapping[str, Any] | None = None,
        posture: _PostureLike | None = None,
        *,
        integrator: _Integrator = "exact_arc",
    ) -> DifferentialDrive: ...
    @property
    def config(self) -> dict[str, Any]:
        """The configuration as a dict."""
    @property
    def name(self) -> str:
        """Short name of the drive type."""
    @property
    def posture(self) -> Posture:
        """Current posture in the world frame (assignable)."""
    @posture.setter
    def posture(self, posture: _PostureLike) -> None: ...
    @property
    def wheels(self) -> tuple[_F64, _F64]:
        """Current wheel angles [rad] and spin rates [rad/s]."""
    @property
    def integrator(self) -> _Integrator:
        """The posture integrator."""
    @integrator.setter
    def integrator(self, integrator: _Integrator) -> None: ...
    def step(self, command: _Command, dt_s: float) -> TickRecord:
        """Advances one tick under ``command``."""
    def run(self, commands: _Rows, dt_s: float, *, kind: _Kind = "twist") -> dict[str, _F64]:
        """Steps once per row of ``commands`` and returns the time series."""
    def copy(self) -> DifferentialDrive:
        """An independent copy."""
    def __copy__(self) -> DifferentialDrive: ...
    def __deepcopy__(self, memo: Any, /) -> DifferentialDrive: ...

@final
class CarLike:
    """A car-like robot (bicycle with Ackermann front wheels)."""

    def __new__(
        cls,
        config: Mapping[str, Any] | None = None,
        posture: _PostureLike | None = None,
        *,
        integrator: _Integrator = "exact_arc",
    ) -> CarLike: ...
    @property
    def config(self) -> dict[str, Any]:
        """The configuration as a dict."""
    def ackermann_angles(self, delta_rad: float) -> tuple[float, float]:
        """Front wheel angles ``(left, right)`` for a bicycle steer angle."""
    @property
    def name(self) -> str:
        """Short name of the drive type."""
    @property
    def posture(self) -> Posture:
        """Current posture in the world frame (assignable)."""
    @posture.setter
    def posture(self, posture: _PostureLike) -> None: ...
    @property
    def wheels(self) -> tuple[_F64, _F64]:
        """Current wheel angles [rad] and spin rates [rad/s]."""
    @property
    def integrator(self) -> _Integrator:
        """The posture integrator."""
    @integrator.setter
    def integrator(self, integrator: _Integrator) -> None: ...
    def step(self, command: _Command, dt_s: float) -> TickRecord:
        """Advances one tick under ``command``."""
    def run(self, commands: _Rows, dt_s: float, *, kind: _Kind = "twist") -> dict[str, _F64]:
        """Steps once per row of ``commands`` and returns the time series."""
    def copy(self) -> CarLike:
        """An independent copy."""
    def __copy__(self) -> CarLike: ...
    def __deepcopy__(self, memo: Any, /) -> CarLike: ...

# Simulator (subclassed by braitenberg.sim)

_Format = Literal["toml", "json", "yaml", "yml"] | str

@disjoint_base
class Scenario:
    """A simulation scenario (immutable); subclassed by ``braitenberg.sim.Scenario``."""

    def __new__(cls, scenario: Scenario) -> Self:
        """A copy of ``scenario``."""
    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Self:
        """Reads a scenario file (``.toml``, ``.json``, ``.yaml``/``.yml``)."""
    @classmethod
    def from_str(cls, text: str, format: _Format = "toml") -> Self:
        """Parses scenario text."""
    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Self:
        """A scenario from a dict of the TOML structure."""
    def to_dict(self) -> dict[str, Any]:
        """The scenario as a dict."""
    def to_string(self, format: _Format = "toml") -> str:
        """The scenario as text."""
    def with_overrides(self, overrides: Mapping[str, Any]) -> Self:
        """A new, validated scenario with values replaced by path."""
    def validate(self) -> None:
        """Checks everything by building the simulation."""
    @property
    def name(self) -> str:
        """The scenario's name."""
    @property
    def description(self) -> str:
        """The scenario's description."""
    @property
    def dt_s(self) -> float:
        """The fixed step [s]."""
    @property
    def duration_s(self) -> float:
        """The time limit [s]."""
    @property
    def seed(self) -> int:
        """The seed."""
    @property
    def footprint_radius_m(self) -> float:
        """Radius of the disc that holds the footprint [m]."""
    def world_geometry(self) -> dict[str, Any]:
        """The world for drawing."""
    def sensor_layout(self) -> dict[str, list[dict[str, Any]]]:
        """The sonars in the body frame."""
    def _run_raw(self) -> dict[str, Any]:
        """Runs the scenario; the raw recording dict."""
    def __eq__(self, other: object, /) -> bool: ...
    def __ne__(self, other: object, /) -> bool: ...
    def __hash__(self) -> int: ...
    def __reduce__(self) -> tuple[Callable[[str, str], Self], tuple[str, str]]: ...

def run_batch_raw(
    scenarios: Sequence[Scenario],
    threads: int | None = None,
    keep_recordings: bool = True,
    progress: Callable[[int, int], object] | None = None,
    signals: Sequence[str] | None = None,
) -> list[dict[str, Any]]:
    """Runs every scenario on Rust threads; raw recording dicts in input order (``signals``:
    only ``t_s`` and those columns). ``progress``
    is called ``(done, total)``; Ctrl-C raises ``KeyboardInterrupt`` with ``partial`` (the
    list of results, ``None`` where a run did not finish)."""

def builtin_scenarios() -> dict[str, str]:
    """The repository's scenario files built into the module: ``{file name: TOML text}``."""

def nav_worlds(
    family: str,
    count: int,
    seed: int = 0,
    params: Mapping[str, float] | None = None,
    threads: int | None = None,
) -> list[dict[str, Any]]:
    """Generated worlds of a navigation family (``barn``, ``clutter``, ``traps``)."""

def nav_run(
    preset: Scenario,
    worlds: Sequence[Mapping[str, Any]],
    params: Mapping[str, float] | None = None,
    threads: int | None = None,
    progress: Callable[[int, int], object] | None = None,
) -> list[dict[str, Any]]:
    """Runs a preset in every world; one scored run dict each. ``progress(done, total)``;
    Ctrl-C raises ``KeyboardInterrupt`` with ``partial``."""

def nav_scenario(
    preset: Scenario, world: Mapping[str, Any], params: Mapping[str, float] | None = None
) -> Scenario:
    """The preset placed in one world, as ``nav_run`` runs it."""

def nav_table(runs: Sequence[Mapping[str, Any]]) -> dict[str, float]:
    """Success, collision and timeout rates, mean metric and time of successes."""

def barn_metric(success: bool, path_length_m: float, time_s: float) -> float:
    """BARN's metric of one run."""

# Run measures (braitenberg_sim::analysis).

LOOP_MIN_LAPS: float
LOOP_MAX_FARTHEST_M: float

@final
class Orbit:
    """How a run went round a point: see :func:`orbit`."""

    @property
    def laps(self) -> float:
        """Turns round the centre over the whole run, positive counter-clockwise [laps]."""
    @property
    def nearest_m(self) -> float:
        """Nearest distance from the centre in the second half of the run [m]."""
    @property
    def farthest_m(self) -> float:
        """Farthest distance from the centre in the second half of the run [m]."""

def orbit(x: _Values, y: _Values, centre: _Values) -> Orbit:
    """Laps of the path ``(x, y)`` round ``centre`` over the run and its distance band from it
    over the samples from ``len(x) // 2`` on. Raises ``ScenarioError``."""

def switches_per_s(values: _Values, duration_s: float) -> float:
    """Switches between 0 and non-zero of ``values`` per second. Raises ``ScenarioError``."""

@disjoint_base
class Simulation:
    """A stepwise simulation; subclassed by ``braitenberg.sim.Simulation``."""

    def __new__(cls, scenario: Scenario, record: bool = True) -> Self: ...
    def step(
        self,
        n: int = 1,
        command: Sequence[float] | npt.NDArray[Any] | Mapping[str, float] | None = None,
        until_contact: bool = False,
    ) -> str:
        """``n`` ticks (driven by ``command`` if given; stopping at contact with
        ``until_contact``): ``"running"`` or ``"ended"``."""
    def obstacle_ranges(self) -> npt.NDArray[np.float64]:
        """The obstacle sonar ranges at the current posture."""
    def wall_ranges(self) -> npt.NDArray[np.float64]:
        """The wall sensor ranges at the current posture."""
    @property
    def in_contact(self) -> bool:
        """Whether the footprint touched an object on the last tick."""
    def run_for(self, seconds: float) -> str:
        """Steps for ``seconds``: ``"running"`` or ``"ended"``."""
    def run(self) -> str:
        """Steps to the end; why it ended."""
    def reset(self) -> None:
        """Back to t = 0 at the initial posture."""
    def set_posture(self, x_m: float, y_m: float, heading_rad: float) -> None:
        """Places the robot (also the posture reset returns to)."""
    def move_obstacle(self, index: int, x_m: float, y_m: float) -> None:
        """Moves an obstacle."""
    def move_goal(self, index: int, x_m: float, y_m: float) -> None:
        """Moves a goal."""
    def set_gain(self, name: str, value: float) -> None:
        """Sets a behaviour's gain."""
    @property
    def gains(self) -> dict[str, float]:
        """Each behaviour's gain."""
    @property
    def time_s(self) -> float:
        """Simulated time [s]."""
    @property
    def ticks(self) -> int:
        """Ticks done."""
    @property
    def posture(self) -> tuple[float, float, float]:
        """The robot's posture."""
    @property
    def ended(self) -> str | None:
        """Why the run ended, or None."""
    @property
    def scenario(self) -> Scenario:
        """The scenario."""
    def state(self) -> dict[str, Any]:
        """A snapshot of the last tick."""
    def world_geometry(self) -> dict[str, Any]:
        """The current world for drawing."""
    def _recording_raw(self) -> dict[str, Any]:
        """A copy of the recording so far (raw dict)."""
