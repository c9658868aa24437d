//! Back-up: reverse away after a collision (the lowest-level reflex of figure 2-29).

use crate::behavior::{Behavior, MotionCommand, Perception};
use crate::prelude::*;

/// Drives backwards: speed `-speed_mps`, steer 0 (straight back in the body frame).
///
/// Coordinators clamp speed to `[min_speed_mps, max_speed_mps]`; give them a negative
/// `min_speed_mps` to let the reverse through.
///
/// ```
/// use braitenberg_control::behaviors::BackUp;
/// assert_eq!(BackUp::new(0.3).speed_mps(), 0.3);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct BackUp {
    name: String,
    speed_mps: f64,
}

impl BackUp {
    /// Backs up at `speed_mps` \[m/s\] (> 0).
    pub fn new(speed_mps: f64) -> Self {
        Self {
            name: "back_up".into(),
            speed_mps,
        }
    }

    /// Renames the behaviour.
    pub fn with_name(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }

    /// The reverse speed \[m/s\].
    pub fn speed_mps(&self) -> f64 {
        self.speed_mps
    }
}

impl Behavior for BackUp {
    fn name(&self) -> &str {
        &self.name
    }

    fn respond(&mut self, _perception: &Perception<'_>) -> MotionCommand {
        MotionCommand::speed_steer(-self.speed_mps, 0.0)
    }
}
