//! Fuzzy move-to-goal (section 3.3, table 3-2, figure 3-15).

use crate::prelude::*;
use braitenberg_fuzzy::{FuzzySystem, thesis};

use super::fuzzy_core::FuzzyCore;
use crate::behavior::{Behavior, GoalView, MotionCommand, Perception};
use crate::error::ControlError;

/// Goal distance \[m\] and bearing \[rad\] to a speed \[m/s\] and a steer \[rad\].
///
/// Slow near the goal, fast far from it; the steer follows the bearing's sign. Without a goal,
/// or when the system cannot be evaluated (a NaN distance), the response is
/// [`MotionCommand::NONE`].
///
/// The system's outputs are found by name (`speed`, `steer`), else taken as outputs 0 and 1.
/// The speed output is multiplied by [`speed_scale`](Self::with_speed_scale) (1 by default:
/// the thesis's speed universe is `[0, 1]` m/s).
///
/// ```
/// use braitenberg_control::behaviors::MoveToGoal;
/// let mut goal = MoveToGoal::thesis_narrow();
/// let near = goal.command_for(0.3, 0.0).unwrap();
/// let far = goal.command_for(10.0, 0.0).unwrap();
/// assert!(near.0 < far.0);
/// ```
#[derive(Debug, Clone)]
pub struct MoveToGoal {
    name: String,
    core: FuzzyCore,
    speed_output: usize,
    steer_output: usize,
    speed_scale: f64,
}

impl MoveToGoal {
    /// Table 3-2 with the narrow "ahead" ([`thesis::move_to_goal`]).
    ///
    /// # Panics
    /// Never: the thesis definition is checked by the fuzzy crate's tests.
    pub fn thesis_narrow() -> Self {
        let system = thesis::move_to_goal::<f64>().expect("thesis system is valid");
        Self::new(system).expect("thesis system has 2 inputs and 2 outputs")
    }

    /// Table 3-2 with figure 3-15's clear "ahead" ([`thesis::move_to_goal_clear_ahead`]).
    ///
    /// # Panics
    /// Never: the thesis definition is checked by the fuzzy crate's tests.
    pub fn thesis_clear_ahead() -> Self {
        let system = thesis::move_to_goal_clear_ahead::<f64>().expect("thesis system is valid");
        Self::new(system).expect("thesis system has 2 inputs and 2 outputs")
    }

    /// Any system with two inputs (distance \[m\], bearing \[rad\]) and two outputs (speed,
    /// steer).
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] naming `move_to_goal.system` for other counts.
    pub fn new(system: FuzzySystem<'static, f64>) -> Result<Self, ControlError> {
        Self::named("move_to_goal", system)
    }

    pub(crate) fn named(
        behavior: &str,
        system: FuzzySystem<'static, f64>,
    ) -> Result<Self, ControlError> {
        let core = FuzzyCore::new(behavior, system, 2, 2)?;
        let speed_output = core.output_or("speed", 0);
        let mut steer_output = core.output_or("steer", usize::from(speed_output == 0));
        if steer_output == speed_output {
            steer_output = 1 - speed_output;
        }
        Ok(Self {
            name: behavior.into(),
            core,
            speed_output,
            steer_output,
            speed_scale: 1.0,
        })
    }

    /// Renames the behaviour.
    pub fn with_name(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }

    /// Multiplies the speed output by `scale`.
    pub fn with_speed_scale(mut self, scale: f64) -> Self {
        self.speed_scale = scale;
        self
    }

    /// The fuzzy system.
    pub fn system(&self) -> &FuzzySystem<'static, f64> {
        self.core.system()
    }

    /// `(speed [m/s], steer [rad])` for a goal at `distance_m` and `bearing_rad`.
    pub fn command_for(&mut self, distance_m: f64, bearing_rad: f64) -> Option<(f64, f64)> {
        let mut out = [0.0; 2];
        self.core.eval(&[distance_m, bearing_rad], &mut out)?;
        Some((
            out[self.speed_output] * self.speed_scale,
            out[self.steer_output],
        ))
    }

    /// The command for a goal view.
    pub fn respond_to_goal(&mut self, goal: &GoalView) -> MotionCommand {
        self.command_for(goal.distance_m, goal.bearing_rad)
            .map_or(MotionCommand::NONE, |(v, s)| {
                MotionCommand::speed_steer(v, s)
            })
    }
}

impl Behavior for MoveToGoal {
    fn name(&self) -> &str {
        &self.name
    }

    fn respond(&mut self, perception: &Perception<'_>) -> MotionCommand {
        match perception.goal {
            Some(goal) => self.respond_to_goal(&goal),
            None => MotionCommand::NONE,
        }
    }
}
