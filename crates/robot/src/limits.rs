//! Motion limits of a drive: how fast the body may speed up, slow down and change its turn.
//!
//! Table 5-1 gives none, and a drive without them follows any command in one tick (0 to
//! 0.86 m/s in 10 ms is 86 m/s², a 159 N m torque spike on the thesis robot). Real motors have
//! a torque limit, and a motor controller ramps its set-point: [`MotionLimits`] is that ramp,
//! applied to the commanded body twist before inverse kinematics, so that the torques the
//! dynamics compute stay within what the motors can give. The limits are
//! the same for every drive (a body acceleration is a body acceleration); their values for the
//! thesis robot and why are in [`MotionLimits::thesis_physical`].

use crate::error::RobotError;
use crate::math;
use crate::twist::BodyTwist;

/// Largest body accelerations a drive follows; `None` is unlimited (the thesis's idealised
/// robot).
///
/// ```
/// use braitenberg_robot::{BodyTwist, MotionLimits};
/// let lim = MotionLimits { max_accel_mps2: Some(1.0), max_yaw_accel_radps2: Some(2.0) };
/// let (t, limited) = lim.apply(&BodyTwist::ZERO, &BodyTwist::new(0.86, 0.0, 1.0), 0.01);
/// assert!(limited);
/// assert!((t.vx_mps - 0.01).abs() < 1e-15 && (t.yaw_rate_radps - 0.02).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct MotionLimits {
    /// Largest change of the body origin's velocity vector per second \[m/s²\] (finite, > 0),
    /// speeding up, braking and turning the travel direction alike.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub max_accel_mps2: Option<f64>,
    /// Largest change of the yaw rate per second \[rad/s²\] (finite, > 0).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub max_yaw_accel_radps2: Option<f64>,
}

impl MotionLimits {
    /// No limits: the thesis's idealised robot follows every command at once.
    pub const NONE: Self = Self {
        max_accel_mps2: None,
        max_yaw_accel_radps2: None,
    };

    /// The thesis robot's physical defaults (table 5-1 gives none; chosen here, documented in
    /// ARCHITECTURE.md "Physical drive"):
    ///
    /// - 1 m/s²: a 33 kg robot on four 0.2 m wheels needs `m a r / 4 = 1.65 N m` a wheel for
    ///   it, well inside the 10 N m of a small geared hub motor (the torque limit of
    ///   [`crate::ChassisConfig::thesis_physical`]), and it reaches the thesis's 0.86 m/s in
    ///   0.86 s, about what a mobile-robot motor controller's ramp gives (Pioneer-class robots
    ///   ship with 0.3-2 m/s²);
    /// - 3 rad/s²: the wheels' tangential acceleration `l alpha = 0.63 m/s²` at the mounts,
    ///   below the linear limit, so turning never needs more torque than driving.
    pub const fn thesis_physical() -> Self {
        Self {
            max_accel_mps2: Some(1.0),
            max_yaw_accel_radps2: Some(3.0),
        }
    }

    /// Whether any limit is set.
    pub fn is_limited(&self) -> bool {
        self.max_accel_mps2.is_some() || self.max_yaw_accel_radps2.is_some()
    }

    /// Checks the values.
    ///
    /// # Errors
    /// [`RobotError::InvalidParameter`] naming `limits.max_accel_mps2` or
    /// `limits.max_yaw_accel_radps2` when set and not finite and > 0.
    pub fn validate(&self) -> Result<(), RobotError> {
        for (field, v) in [
            ("limits.max_accel_mps2", self.max_accel_mps2),
            ("limits.max_yaw_accel_radps2", self.max_yaw_accel_radps2),
        ] {
            if let Some(v) = v
                && !(v.is_finite() && v > 0.0)
            {
                return Err(RobotError::InvalidParameter {
                    field,
                    value: v,
                    requirement: "finite and > 0 (or absent)",
                });
            }
        }
        Ok(())
    }

    /// The twist the drive follows this tick: `target` moved toward from `previous` by at most
    /// the limits times `dt_s`; `true` when a limit held it back.
    pub fn apply(&self, previous: &BodyTwist, target: &BodyTwist, dt_s: f64) -> (BodyTwist, bool) {
        let mut out = *target;
        let mut limited = false;
        if let Some(a) = self.max_accel_mps2 {
            let dx = target.vx_mps - previous.vx_mps;
            let dy = target.vy_mps - previous.vy_mps;
            let step = math::hypot(dx, dy);
            let max = a * dt_s;
            if step > max {
                let k = max / step;
                out.vx_mps = previous.vx_mps + dx * k;
                out.vy_mps = previous.vy_mps + dy * k;
                limited = true;
            }
        }
        if let Some(alpha) = self.max_yaw_accel_radps2 {
            let d = target.yaw_rate_radps - previous.yaw_rate_radps;
            let max = alpha * dt_s;
            if d.abs() > max {
                out.yaw_rate_radps = previous.yaw_rate_radps + max.copysign(d);
                limited = true;
            }
        }
        (out, limited)
    }

    /// A speed along a fixed direction moved toward `target_mps` from `previous_mps` by at most
    /// `max_accel_mps2 * dt_s` (the car-like drive's speed ramp); `true` when held back.
    pub fn apply_speed(&self, previous_mps: f64, target_mps: f64, dt_s: f64) -> (f64, bool) {
        match self.max_accel_mps2 {
            Some(a) if (target_mps - previous_mps).abs() > a * dt_s => (
                previous_mps + (a * dt_s).copysign(target_mps - previous_mps),
                true,
            ),
            _ => (target_mps, false),
        }
    }
}
