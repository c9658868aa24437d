//! Motor schemas / potential fields (sections 2.2.1.2 and 2.3.2): vector superposition.

use super::Limits;
use crate::behavior::{Coordinated, MotionCommand};

/// Each gained command is a vector in the body frame, angle = steer, length = speed; the
/// vectors are summed and the sum's angle is the steer, its length the speed.
///
/// A steer-only command (obstacle avoidance, wall following) becomes a vector of length
/// `steer_only_speed_mps`; a speed-only command points straight ahead. Yaw rates are summed
/// (gained). A zero sum gives speed 0 and steer 0. Then [`Limits`] apply (the steer is clamped,
/// so with the default `±pi/2` a backward sum becomes a sideways one).
///
/// ```
/// use braitenberg_control::coordination::{Limits, VectorSum};
/// use braitenberg_control::MotionCommand;
/// let r = [MotionCommand::speed_steer(0.6, 0.0), MotionCommand::speed_steer(0.6, core::f64::consts::FRAC_PI_2)];
/// let c = VectorSum::new(Limits::default(), 0.5).sum(&r, &[1.0, 1.0]);
/// assert!((c.steer_rad - core::f64::consts::FRAC_PI_4).abs() < 1e-12);
/// assert!((c.speed_mps - 0.6 * 2f64.sqrt()).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct VectorSum {
    limits: Limits,
    steer_only_speed_mps: f64,
}

impl VectorSum {
    /// Vector summation with `limits`; steer-only commands have length `steer_only_speed_mps`.
    pub fn new(limits: Limits, steer_only_speed_mps: f64) -> Self {
        Self {
            limits,
            steer_only_speed_mps,
        }
    }

    /// The coordinated command.
    pub fn sum(&self, responses: &[MotionCommand], gains: &[f64]) -> Coordinated {
        let (mut x, mut y, mut w) = (0.0, 0.0, 0.0);
        for (cmd, &g) in responses.iter().zip(gains) {
            if cmd.speed_mps.is_some() || cmd.steer_rad.is_some() {
                let m = g * cmd.speed_mps.unwrap_or(self.steer_only_speed_mps);
                let (s, c) = libm::sincos(cmd.steer_rad.unwrap_or(0.0));
                x += m * c;
                y += m * s;
            }
            if let Some(r) = cmd.yaw_rate_radps {
                w += g * r;
            }
        }
        let len = libm::hypot(x, y);
        let steer = if len > 1e-12 { libm::atan2(y, x) } else { 0.0 };
        self.limits.apply(len, steer, w)
    }
}

coordinator_from_responses!(VectorSum, "vector_sum", sum);
