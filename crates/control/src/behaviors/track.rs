//! Track: move-to-goal towards a moving target, with lead (section 2.1.2.4).

use crate::prelude::*;
use braitenberg_fuzzy::FuzzySystem;

use super::move_to_goal::MoveToGoal;
use crate::behavior::{Behavior, GoalView, MotionCommand, Perception};
use crate::error::ControlError;

/// Follows a moving target: the simulator fills [`Perception::goal`] with the target's current
/// position; this behaviour estimates the target's velocity from successive positions
/// (finite difference, first-order filtered with time constant `velocity_filter_s`) and
/// steers for the predicted position `position + velocity * lead_time_s`, the lead being
/// capped at `max_lead_m`. The prediction is then fed to a move-to-goal fuzzy system.
///
/// No target: [`MotionCommand::NONE`] (and the velocity estimate restarts). A braitenberg-sim
/// scenario with a `track` behaviour must name its target (`track_target`, an index into
/// `world.targets`); without one it is refused.
///
/// ```
/// use braitenberg_control::behaviors::Track;
/// let track = Track::thesis(1.0, 2.0, 0.2);
/// assert_eq!(track.estimated_velocity_mps(), [0.0, 0.0]);
/// ```
#[derive(Debug, Clone)]
pub struct Track {
    goal: MoveToGoal,
    lead_time_s: f64,
    max_lead_m: f64,
    velocity_filter_s: f64,
    previous: Option<([f64; 2], f64)>,
    velocity_mps: [f64; 2],
}

impl Track {
    /// Track with the thesis's clear-ahead move-to-goal system.
    pub fn thesis(lead_time_s: f64, max_lead_m: f64, velocity_filter_s: f64) -> Self {
        let goal = MoveToGoal::thesis_clear_ahead().with_name("track");
        Self::from_goal(goal, lead_time_s, max_lead_m, velocity_filter_s)
    }

    /// Track with any move-to-goal system (two inputs, two outputs).
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] naming `track.system` for other counts.
    pub fn new(
        system: FuzzySystem<'static, f64>,
        lead_time_s: f64,
        max_lead_m: f64,
        velocity_filter_s: f64,
    ) -> Result<Self, ControlError> {
        let goal = MoveToGoal::named("track", system)?;
        Ok(Self::from_goal(
            goal,
            lead_time_s,
            max_lead_m,
            velocity_filter_s,
        ))
    }

    fn from_goal(
        goal: MoveToGoal,
        lead_time_s: f64,
        max_lead_m: f64,
        velocity_filter_s: f64,
    ) -> Self {
        Self {
            goal,
            lead_time_s,
            max_lead_m,
            velocity_filter_s,
            previous: None,
            velocity_mps: [0.0; 2],
        }
    }

    /// Renames the behaviour.
    pub fn with_name(mut self, name: impl Into<String>) -> Self {
        self.goal = self.goal.with_name(name);
        self
    }

    /// Multiplies the speed output by `scale`.
    pub fn with_speed_scale(mut self, scale: f64) -> Self {
        self.goal = self.goal.with_speed_scale(scale);
        self
    }

    /// The current estimate of the target's world velocity \[m/s\].
    pub fn estimated_velocity_mps(&self) -> [f64; 2] {
        self.velocity_mps
    }

    /// The point steered for: the target's position plus the (capped) lead \[m\].
    pub fn predicted_position_m(&self, position_m: [f64; 2]) -> [f64; 2] {
        let mut lead = [
            self.velocity_mps[0] * self.lead_time_s,
            self.velocity_mps[1] * self.lead_time_s,
        ];
        let len = libm::hypot(lead[0], lead[1]);
        if len > self.max_lead_m && len > 0.0 {
            let k = self.max_lead_m / len;
            lead = [lead[0] * k, lead[1] * k];
        }
        [position_m[0] + lead[0], position_m[1] + lead[1]]
    }
}

impl Behavior for Track {
    fn name(&self) -> &str {
        self.goal.name()
    }

    fn respond(&mut self, perception: &Perception<'_>) -> MotionCommand {
        let Some(goal) = perception.goal else {
            self.previous = None;
            self.velocity_mps = [0.0; 2];
            return MotionCommand::NONE;
        };
        let p = goal.position_m;
        if let Some((q, t)) = self.previous {
            let dt = perception.t_s - t;
            if dt > 0.0 {
                let raw = [(p[0] - q[0]) / dt, (p[1] - q[1]) / dt];
                let alpha = if self.velocity_filter_s > 0.0 {
                    dt / (self.velocity_filter_s + dt)
                } else {
                    1.0
                };
                for (v, r) in self.velocity_mps.iter_mut().zip(raw) {
                    *v += alpha * (r - *v);
                }
            }
        }
        self.previous = Some((p, perception.t_s));
        let aim = GoalView::from_posture(&perception.posture, self.predicted_position_m(p));
        self.goal.respond_to_goal(&aim)
    }

    fn reset(&mut self) {
        self.previous = None;
        self.velocity_mps = [0.0; 2];
    }
}
