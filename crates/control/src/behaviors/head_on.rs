//! Head-on (section 2.1.2.5): turn the body so that the steer angle decays to 0.

use crate::behavior::{Behavior, MotionCommand, Perception};
use crate::prelude::*;

/// Yaw rate `k * steer` \[rad/s\], where `steer` is the coordinated steer of the previous tick
/// ([`Perception::previous_steer_rad`]); commands yaw rate only.
///
/// Turning the body towards the direction of travel at rate `k * steer` makes the steer angle
/// decay like `exp(-k t)` for a constant travel direction. The thesis builds head-on into the
/// adder "because it uses the resulting wheel angles"; the [`Adder`](crate::coordination::Adder)
/// can do the same on the current tick's summed steer (its `head_on_gain_per_s`, optionally
/// scaled by this behaviour's gain when named as its `head_on_behavior`).
///
/// ```
/// use braitenberg_control::behaviors::HeadOn;
/// let h = HeadOn::new(2.0);
/// assert_eq!(h.yaw_rate_for(0.25), 0.5);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct HeadOn {
    name: String,
    gain_per_s: f64,
}

impl HeadOn {
    /// Head-on with rate constant `gain_per_s` \[1/s\].
    pub fn new(gain_per_s: f64) -> Self {
        Self {
            name: "head_on".into(),
            gain_per_s,
        }
    }

    /// Renames the behaviour.
    pub fn with_name(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }

    /// The rate constant \[1/s\].
    pub fn gain_per_s(&self) -> f64 {
        self.gain_per_s
    }

    /// The yaw rate \[rad/s\] for a steer angle \[rad\].
    pub fn yaw_rate_for(&self, steer_rad: f64) -> f64 {
        self.gain_per_s * steer_rad
    }
}

impl Default for HeadOn {
    /// Rate constant 1/s.
    fn default() -> Self {
        Self::new(1.0)
    }
}

impl Behavior for HeadOn {
    fn name(&self) -> &str {
        &self.name
    }

    fn respond(&mut self, perception: &Perception<'_>) -> MotionCommand {
        MotionCommand {
            speed_mps: None,
            steer_rad: None,
            yaw_rate_radps: Some(self.yaw_rate_for(perception.previous_steer_rad)),
        }
    }
}
