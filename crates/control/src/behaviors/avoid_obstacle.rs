//! Fuzzy obstacle avoidance (section 3.2, table 3-1).

use crate::prelude::*;
use braitenberg_fuzzy::{FuzzySystem, thesis};

use super::fuzzy_core::FuzzyCore;
use super::{Ring, check_ring};
use crate::behavior::{Behavior, MotionCommand, Perception};
use crate::error::ControlError;

/// Six obstacle-sonar ranges (left to right: `left`, `mid_left`, `front_left`, `front_right`,
/// `mid_right`, `right`) to a steer angle; commands steer only (table 3-1).
///
/// Angles are counter-clockwise positive, so an obstacle on the left gives a negative (right)
/// steer. When the perception does not hold exactly six obstacle readings, or the system
/// cannot be evaluated (a NaN range), the response is [`MotionCommand::NONE`].
///
/// ```
/// use braitenberg_control::behaviors::AvoidObstacle;
/// let mut avoid = AvoidObstacle::thesis();
/// assert_eq!(avoid.steer_for([10.0, 10.0, 1.0, 10.0, 10.0, 10.0]).map(|s| s < -0.2), Some(true));
/// ```
#[derive(Debug, Clone)]
pub struct AvoidObstacle {
    name: String,
    core: FuzzyCore,
    inputs: [f64; 6],
}

impl AvoidObstacle {
    /// The number of obstacle sonars the behaviour reads.
    pub const SONARS: usize = 6;

    /// The thesis system ([`thesis::obstacle_avoidance`]).
    ///
    /// # Panics
    /// Never: the thesis definition is checked by the fuzzy crate's tests.
    pub fn thesis() -> Self {
        let system = thesis::obstacle_avoidance::<f64>().expect("thesis system is valid");
        Self::new(system).expect("thesis system has 6 inputs and 1 output")
    }

    /// Any system with six inputs (sonar ranges \[m\], left to right) and one output (steer
    /// \[rad\], CCW positive), such as one loaded from a file.
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] naming `avoid_obstacle.system` for other input/output counts.
    pub fn new(system: FuzzySystem<'static, f64>) -> Result<Self, ControlError> {
        Ok(Self {
            name: "avoid_obstacle".into(),
            core: FuzzyCore::new("avoid_obstacle", system, Self::SONARS, 1)?,
            inputs: [0.0; 6],
        })
    }

    /// Renames the behaviour (its key in recordings and gain tables).
    pub fn with_name(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }

    /// Checks that a ring has the six sonars this behaviour reads.
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] naming `avoid_obstacle.obstacle_sonars`.
    pub fn check_ring(sonars: usize) -> Result<(), ControlError> {
        check_ring("avoid_obstacle", Ring::Obstacle, sonars, Self::SONARS)
    }

    /// The fuzzy system.
    pub fn system(&self) -> &FuzzySystem<'static, f64> {
        self.core.system()
    }

    /// The steer for six ranges \[m\], `None` if the system cannot be evaluated.
    pub fn steer_for(&mut self, ranges_m: [f64; 6]) -> Option<f64> {
        self.core.eval1(&ranges_m)
    }
}

impl Behavior for AvoidObstacle {
    fn name(&self) -> &str {
        &self.name
    }

    fn respond(&mut self, perception: &Perception<'_>) -> MotionCommand {
        if perception.obstacle_sonars.len() != Self::SONARS {
            return MotionCommand::NONE;
        }
        for (x, r) in self.inputs.iter_mut().zip(perception.obstacle_sonars) {
            *x = r.range_m;
        }
        let inputs = self.inputs;
        self.steer_for(inputs)
            .map_or(MotionCommand::NONE, MotionCommand::steer)
    }
}
