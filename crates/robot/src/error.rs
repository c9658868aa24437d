//! The one error type of the crate.

use crate::Posture;
use crate::wheel::WheelId;

/// Everything that can go wrong in this crate, with the values involved and how to fix it.
///
/// Every variant is `Copy` and carries its context as fields, so callers can match on it and
/// report it without allocating.
///
/// ```
/// use braitenberg_robot::{RobotError, WheelId};
/// let e = RobotError::InvalidWheel {
///     wheel: WheelId::FrontLeft,
///     field: "radius_m",
///     value: 0.0,
///     requirement: "finite and > 0",
/// };
/// assert!(e.to_string().contains("radius_m"));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RobotError {
    /// A wheel's configuration value is not usable.
    #[error("wheel {wheel:?}: {field} = {value} is invalid; it must be {requirement}")]
    InvalidWheel {
        /// Which wheel.
        wheel: WheelId,
        /// Which field of [`crate::WheelConfig`].
        field: &'static str,
        /// The offending value.
        value: f64,
        /// What the value must satisfy.
        requirement: &'static str,
    },
    /// A chassis-wide parameter is not usable.
    #[error("{field} = {value} is invalid; it must be {requirement}")]
    InvalidParameter {
        /// Which parameter.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// What the value must satisfy.
        requirement: &'static str,
    },
    /// Two wheels share (almost) the same contact point.
    #[error(
        "wheels {first:?} and {second:?} are only {distance_m} m apart (minimum {min_distance_m} m); \
         give each wheel its own mount (l_i, gamma_i)"
    )]
    CoincidentWheels {
        /// First wheel of the pair.
        first: WheelId,
        /// Second wheel of the pair.
        second: WheelId,
        /// Distance between their contact points \[m\].
        distance_m: f64,
        /// The smallest accepted distance \[m\].
        min_distance_m: f64,
    },
    /// An input value is NaN or infinite.
    #[error("{what} = {value} is not finite; pass a finite number")]
    NonFinite {
        /// Which input.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// An input is finite but absurdly large (beyond [`MAX_INPUT_MAGNITUDE`]).
    #[error("{what} = {value:e} is out of range; its magnitude must be at most {limit:e}")]
    OutOfRange {
        /// Which input.
        what: &'static str,
        /// The offending value.
        value: f64,
        /// The largest accepted magnitude.
        limit: f64,
    },
    /// The time step is not usable.
    #[error("dt_s = {dt_s} is invalid; the time step must be finite, > 0 s and <= 1000 s")]
    InvalidTimeStep {
        /// The offending time step \[s\].
        dt_s: f64,
    },
    /// No representation of the wanted wheel heading (it or its reverse) fits the steer limits.
    #[error(
        "wheel {wheel:?}: heading {heading_rad} rad and its reverse lie outside the steer limits \
         [{min_rad}, {max_rad}] rad; widen the limits to at least pi rad"
    )]
    SteerLimit {
        /// Which wheel.
        wheel: WheelId,
        /// The wanted rolling direction in the body frame \[rad\].
        heading_rad: f64,
        /// Lower steer limit \[rad\].
        min_rad: f64,
        /// Upper steer limit \[rad\].
        max_rad: f64,
    },
    /// The drive cannot follow this kind of command.
    #[error("{drive} cannot follow a {command} command: {reason}")]
    UnsupportedCommand {
        /// The drive type.
        drive: &'static str,
        /// The command kind.
        command: &'static str,
        /// Why, and what to send instead.
        reason: &'static str,
    },
    /// The commanded twist violates the drive's non-holonomic constraint.
    #[error(
        "{drive} cannot realise the twist (vx {vx_mps} m/s, vy {vy_mps} m/s, yaw rate \
         {yaw_rate_radps} rad/s): {reason}"
    )]
    NonHolonomic {
        /// The drive type.
        drive: &'static str,
        /// Forward speed \[m/s\].
        vx_mps: f64,
        /// Lateral speed \[m/s\].
        vy_mps: f64,
        /// Yaw rate \[rad/s\].
        yaw_rate_radps: f64,
        /// Why, and what to send instead.
        reason: &'static str,
    },
}

/// Largest magnitude accepted for a command or measurement (m/s, rad/s, rad, 1/s). Far beyond
/// any robot, small enough that nothing downstream overflows to infinity or NaN.
pub const MAX_INPUT_MAGNITUDE: f64 = 1e6;

/// Longest accepted time step \[s\].
pub const MAX_DT_S: f64 = 1e3;

/// `Ok(())` if `value` is finite and within [`MAX_INPUT_MAGNITUDE`].
#[inline]
pub(crate) fn finite(what: &'static str, value: f64) -> Result<(), RobotError> {
    if value.is_finite() {
        if value.abs() <= MAX_INPUT_MAGNITUDE {
            Ok(())
        } else {
            Err(RobotError::OutOfRange {
                what,
                value,
                limit: MAX_INPUT_MAGNITUDE,
            })
        }
    } else {
        Err(RobotError::NonFinite { what, value })
    }
}

/// Checks an input the way the model's own entry points do: `Ok(())` if `value` is finite,
/// else [`RobotError::NonFinite`] naming `what`. For callers that hand numbers to the
/// model's pure helpers (which compute NaN from NaN rather than checking every input).
///
/// ```
/// assert!(braitenberg_robot::check_finite("beta_1_rad", 0.3).is_ok());
/// let e = braitenberg_robot::check_finite("beta_1_rad", f64::NAN).unwrap_err();
/// assert_eq!(e.to_string(), "beta_1_rad = NaN is not finite; pass a finite number");
/// ```
///
/// # Errors
/// [`RobotError::NonFinite`].
pub fn check_finite(what: &'static str, value: f64) -> Result<(), RobotError> {
    finite_any(what, value)
}

/// Checks four wheel angles (named `beta_rad[0]` .. `beta_rad[3]`): finite and within
/// [`MAX_INPUT_MAGNITUDE`] (an angle of 1e308 rad is no angle: its sine has no bits left).
///
/// # Errors
/// [`RobotError::NonFinite`] or [`RobotError::OutOfRange`] naming the first bad angle.
pub fn check_wheel_angles(beta_rad: &[f64; 4]) -> Result<(), RobotError> {
    const NAMES: [&str; 4] = ["beta_rad[0]", "beta_rad[1]", "beta_rad[2]", "beta_rad[3]"];
    for (name, &b) in NAMES.iter().zip(beta_rad) {
        finite(name, b)?;
    }
    Ok(())
}

/// Checks a steer pair (named `beta_1_rad`, `beta_2_rad`) as [`check_wheel_angles`] does.
///
/// # Errors
/// [`RobotError::NonFinite`] or [`RobotError::OutOfRange`] naming the first bad angle.
pub fn check_steer_pair(beta_1_rad: f64, beta_2_rad: f64) -> Result<(), RobotError> {
    finite("beta_1_rad", beta_1_rad)?;
    finite("beta_2_rad", beta_2_rad)
}

/// `Ok(())` if `value` is finite (any magnitude: positions far from the origin are fine).
pub(crate) fn finite_any(what: &'static str, value: f64) -> Result<(), RobotError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(RobotError::NonFinite { what, value })
    }
}

/// `Ok(())` if every coordinate of `p` is finite (`posture.x_m`, `posture.y_m`,
/// `posture.heading_rad`; any magnitude).
pub(crate) fn check_posture(p: &Posture) -> Result<(), RobotError> {
    finite_any("posture.x_m", p.x_m)?;
    finite_any("posture.y_m", p.y_m)?;
    finite_any("posture.heading_rad", p.heading_rad)
}

/// `Ok(())` if the configuration value `value` is finite and `> 0`, else
/// [`RobotError::InvalidParameter`] naming `field`.
pub(crate) fn check_positive(field: &'static str, value: f64) -> Result<(), RobotError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(RobotError::InvalidParameter {
            field,
            value,
            requirement: "finite and > 0",
        })
    }
}

/// `Ok(())` if `value` is absent (no limit) or [`check_positive`].
pub(crate) fn check_optional_positive(
    field: &'static str,
    value: Option<f64>,
) -> Result<(), RobotError> {
    value.map_or(Ok(()), |v| check_positive(field, v))
}

/// `Ok(())` if the configuration value `value` is finite and `>= 0`, else
/// [`RobotError::InvalidParameter`] naming `field`.
pub(crate) fn check_non_negative(field: &'static str, value: f64) -> Result<(), RobotError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(RobotError::InvalidParameter {
            field,
            value,
            requirement: "finite and >= 0",
        })
    }
}

/// `Ok(())` if `dt_s` is finite, positive and at most [`MAX_DT_S`].
#[inline]
pub(crate) fn check_dt(dt_s: f64) -> Result<(), RobotError> {
    if dt_s.is_finite() && dt_s > 0.0 && dt_s <= MAX_DT_S {
        Ok(())
    } else {
        Err(RobotError::InvalidTimeStep { dt_s })
    }
}
