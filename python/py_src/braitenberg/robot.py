"""The 4-wheel-steered, 4-wheel-driven robot of thesis chapter 4, and two more drives.

The model is the Rust crate ``braitenberg-robot``; this module re-exports its bindings.
Conventions (derived equation by equation in ``crates/robot/CONVENTIONS.md`` of the source
repository): body frame x forward, y left; angles
counter-clockwise in radians; SI units in every name (``_m``, ``_rad``, ``_mps``, ``_radps``,
``_nm``, ``_kg``, ``_kgm2``, ``_s``, ``_w``); wheels in table 5-1 order, index 0 front left,
1 rear left, 2 rear right, 3 front right; ``beta_i`` is a wheel's rolling direction in the
body frame and its spin is positive rolling forward along it.

- Values: :class:`Posture` ``(x_m, y_m, heading_rad)``, :class:`BodyTwist`
  ``(vx_mps, vy_mps, yaw_rate_radps)``, :class:`Icr`. Wherever one is expected, three
  numbers do too.
- :class:`Chassis`: geometry and masses (``Chassis.thesis()``, ``from_dict`` / ``from_toml``
  / ``from_json``), the matrices of chapter 4 (``j1``, ``c1``, ``sigma``, ``mass_matrix``,
  ``h1``, ``phi1``, ...), ICR and exact ``beta_3``, ``beta_4``
  (:meth:`Chassis.wheel_angles_from_pair`), inverse and forward kinematics (also over numpy
  arrays: :meth:`Chassis.inverse_kinematics_array`, :meth:`Chassis.forward_kinematics_array`),
  computed torques.
- Integration: :func:`integrate_arc` (exact), :func:`integrate_rk4` (a twist or a callable).
- Drives: :class:`FourWheelSteer`, :class:`DifferentialDrive`, :class:`CarLike` with
  ``step(command, dt_s) -> TickRecord`` and ``run(commands, dt_s, kind=...) -> dict`` of numpy
  time series (computed in Rust, without the GIL).
- Errors: :class:`RobotError` (a ``BraitenbergError``) for what the model cannot do (steer
  limits, unsupported or non-holonomic commands) and :class:`RobotValueError` (also a
  ``ValueError``) for bad values: configurations, NaN/infinite or out-of-range inputs, bad
  time steps, wrong shapes. ``kind`` names the variant; its fields are attributes.

Example::

    from braitenberg.robot import FourWheelSteer

    robot = FourWheelSteer.thesis()
    rec = robot.step(("steer", 0.5, 0.3, 0.3), 0.1)   # translate at 0.3 rad, 0.5 m/s
    rec.wheel_speeds_radps                              # array([2.5, 2.5, 2.5, 2.5])
"""

from __future__ import annotations

from braitenberg._native import (
    ETA_SIGMA_MIN,
    HOLD_THRESHOLD_MPS,
    MAX_DT_S,
    MAX_INPUT_MAGNITUDE,
    MIN_WHEEL_SEPARATION_M,
    BodyTwist,
    CarLike,
    Chassis,
    DifferentialDrive,
    FourWheelSteer,
    Icr,
    IkSolution,
    Posture,
    RobotError,
    RobotValueError,
    TickRecord,
    distribute_torque,
    integrate_arc,
    integrate_rk4,
    printed_even_distribution,
    wrap_angle,
)

__all__ = [
    "ETA_SIGMA_MIN",
    "HOLD_THRESHOLD_MPS",
    "MAX_DT_S",
    "MAX_INPUT_MAGNITUDE",
    "MIN_WHEEL_SEPARATION_M",
    "BodyTwist",
    "CarLike",
    "Chassis",
    "DifferentialDrive",
    "FourWheelSteer",
    "Icr",
    "IkSolution",
    "Posture",
    "RobotError",
    "RobotValueError",
    "TickRecord",
    "distribute_torque",
    "integrate_arc",
    "integrate_rk4",
    "printed_even_distribution",
    "wrap_angle",
]
