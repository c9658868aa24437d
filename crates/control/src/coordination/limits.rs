//! The output stage every coordinator shares: limits on speed, steer and yaw rate.

use crate::prelude::*;
use core::f64::consts::FRAC_PI_2;

use serde::{Deserialize, Serialize};

use crate::behavior::Coordinated;
use crate::error::ControlError;
use crate::validate::{finite, positive, positive_or_none};

/// Limits applied to a coordinated command ("the resulting response may need to be limited,
/// normalized or modified to avoid extreme conditions", section 2.2.1.2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Limits {
    /// Highest speed \[m/s\] (> 0; default 1).
    pub max_speed_mps: f64,
    /// Lowest speed \[m/s\] (<= `max_speed_mps`; default 0; negative lets a reverse through).
    pub min_speed_mps: f64,
    /// Steer limited to `[-steer_limit_rad, steer_limit_rad]` \[rad\] (in `(0, pi]`; default
    /// pi/2).
    pub steer_limit_rad: f64,
    /// Yaw rate limited to `±max_yaw_rate_radps` \[rad/s\] if given (> 0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_yaw_rate_radps: Option<f64>,
}

impl Default for Limits {
    /// Speed in `[0, 1]` m/s, steer in `[-pi/2, pi/2]`, yaw rate unlimited.
    fn default() -> Self {
        Self {
            max_speed_mps: 1.0,
            min_speed_mps: 0.0,
            steer_limit_rad: FRAC_PI_2,
            max_yaw_rate_radps: None,
        }
    }
}

impl Limits {
    /// Default limits with another top speed.
    pub fn with_max_speed(max_speed_mps: f64) -> Self {
        Self {
            max_speed_mps,
            ..Self::default()
        }
    }

    /// Checks every value; `prefix` starts the field names (`adder.limits`).
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] naming the first bad field.
    pub fn validate(&self, prefix: &str) -> Result<(), ControlError> {
        positive(format_args!("{prefix}.max_speed_mps"), self.max_speed_mps)?;
        finite(format_args!("{prefix}.min_speed_mps"), self.min_speed_mps)?;
        if self.min_speed_mps > self.max_speed_mps {
            return Err(ControlError::field(
                format!("{prefix}.min_speed_mps"),
                format!(
                    "must be <= max_speed_mps ({}) (got {})",
                    self.max_speed_mps, self.min_speed_mps
                ),
            ));
        }
        let s = positive(
            format_args!("{prefix}.steer_limit_rad"),
            self.steer_limit_rad,
        )?;
        if s > core::f64::consts::PI {
            return Err(ControlError::field(
                format!("{prefix}.steer_limit_rad"),
                format!("must be <= pi (got {s})"),
            ));
        }
        positive_or_none(
            format_args!("{prefix}.max_yaw_rate_radps"),
            self.max_yaw_rate_radps,
        )?;
        Ok(())
    }

    /// The steer limited to `±steer_limit_rad` (a non-finite steer becomes 0).
    pub fn limit_steer(&self, steer_rad: f64) -> f64 {
        if steer_rad.is_finite() {
            steer_rad.clamp(-self.steer_limit_rad, self.steer_limit_rad)
        } else {
            0.0
        }
    }

    /// Applies every limit; non-finite values become 0 before limiting.
    ///
    /// ```
    /// use braitenberg_control::coordination::Limits;
    /// let c = Limits::default().apply(2.0, -3.0, 0.5);
    /// assert_eq!((c.speed_mps, c.steer_rad, c.yaw_rate_radps), (1.0, -core::f64::consts::FRAC_PI_2, 0.5));
    /// ```
    pub fn apply(&self, speed_mps: f64, steer_rad: f64, yaw_rate_radps: f64) -> Coordinated {
        let fin = |x: f64| if x.is_finite() { x } else { 0.0 };
        let yaw = fin(yaw_rate_radps);
        Coordinated {
            speed_mps: fin(speed_mps).clamp(self.min_speed_mps, self.max_speed_mps),
            steer_rad: self.limit_steer(steer_rad),
            yaw_rate_radps: match self.max_yaw_rate_radps {
                Some(m) => yaw.clamp(-m, m),
                None => yaw,
            },
        }
    }

    /// [`apply`](Self::apply) to the channels `[speed, steer, yaw rate]` a channel-wise
    /// coordinator chose; a channel no response claimed is 0.
    pub(crate) fn apply_channels(&self, channels: [Option<f64>; 3]) -> Coordinated {
        let [v, s, w] = channels.map(|c| c.unwrap_or(0.0));
        self.apply(v, s, w)
    }
}
