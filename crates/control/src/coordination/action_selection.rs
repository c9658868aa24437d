//! Action selection (section 2.2.1.1, Maes): no fixed hierarchy; the situation and the
//! motivation choose.

use crate::prelude::*;
use serde::{Deserialize, Serialize};

use super::{Limits, channels};
use crate::behavior::{Coordinated, Coordinator, MotionCommand, Perception};

/// How urgent a behaviour is in the present situation, in `[0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Urgency {
    /// Always `value`.
    Constant {
        /// The urgency (finite, >= 0).
        value: f64,
    },
    /// `1 - d / influence_m` (clamped to `[0, 1]`), `d` the closest echoing obstacle sonar or
    /// the exact nearest obstacle, whichever is closer; 0 when nothing is seen.
    ObstacleProximity {
        /// Distance at which the urgency reaches 0 \[m\] (> 0).
        influence_m: f64,
    },
    /// As `obstacle_proximity`, over the wall sensors.
    WallProximity {
        /// Distance at which the urgency reaches 0 \[m\] (> 0).
        influence_m: f64,
    },
    /// `distance / full_at_m` (clamped to `[0, 1]`); 0 without a goal.
    GoalDistance {
        /// Distance at which the urgency reaches 1 \[m\] (> 0).
        full_at_m: f64,
    },
    /// `|steer| / full_at_rad` of the behaviour's own response (clamped to `[0, 1]`).
    SteerMagnitude {
        /// Steer at which the urgency reaches 1 \[rad\] (> 0).
        full_at_rad: f64,
    },
}

impl Default for Urgency {
    fn default() -> Self {
        Self::Constant { value: 1.0 }
    }
}

fn closest_echo(readings: &[crate::perception::SonarReading]) -> Option<f64> {
    readings
        .iter()
        .filter(|r| !r.no_echo)
        .map(|r| r.range_m)
        .reduce(f64::min)
}

impl Urgency {
    /// The urgency for this perception and the behaviour's response.
    pub fn evaluate(&self, perception: &Perception<'_>, response: &MotionCommand) -> f64 {
        let prox = |d: Option<f64>, infl: f64| d.map_or(0.0, |d| (1.0 - d / infl).clamp(0.0, 1.0));
        match *self {
            Self::Constant { value } => value,
            Self::ObstacleProximity { influence_m } => {
                let sonar = closest_echo(perception.obstacle_sonars);
                let exact = perception
                    .nearest_obstacle_body_m
                    .map(|p| libm::hypot(p[0], p[1]));
                let d = match (sonar, exact) {
                    (Some(a), Some(b)) => Some(a.min(b)),
                    (a, b) => a.or(b),
                };
                prox(d, influence_m)
            }
            Self::WallProximity { influence_m } => {
                prox(closest_echo(perception.wall_sonars), influence_m)
            }
            Self::GoalDistance { full_at_m } => perception
                .goal
                .map_or(0.0, |g| (g.distance_m / full_at_m).clamp(0.0, 1.0)),
            Self::SteerMagnitude { full_at_rad } => response
                .steer_rad
                .map_or(0.0, |s| (s.abs() / full_at_rad).clamp(0.0, 1.0)),
        }
    }
}

/// The behaviour with the highest activation `gain * urgency` wins (ties: the lower index);
/// behaviours with activation <= 0 or no command never win. Channels the winner does not
/// command come from the other behaviours in order of decreasing activation. Behaviours
/// beyond the urgency list have urgency 1. Then [`Limits`] apply.
///
/// ```
/// use braitenberg_control::coordination::{ActionSelection, Limits, Urgency};
/// let s = ActionSelection::new(vec![Urgency::ObstacleProximity { influence_m: 2.0 }], Limits::default());
/// assert_eq!(s.winner(), None);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ActionSelection {
    urgencies: Vec<Urgency>,
    limits: Limits,
    activations: Vec<f64>,
    winner: Option<usize>,
}

impl ActionSelection {
    /// One urgency per behaviour (registration order).
    pub fn new(urgencies: Vec<Urgency>, limits: Limits) -> Self {
        let activations = vec![0.0; urgencies.len()];
        Self {
            urgencies,
            limits,
            activations,
            winner: None,
        }
    }

    /// The winner of the last tick.
    pub fn winner(&self) -> Option<usize> {
        self.winner
    }

    /// The activations of the last tick (one per listed urgency).
    pub fn activations(&self) -> &[f64] {
        &self.activations
    }

    fn activation(&self, p: &Perception<'_>, i: usize, cmd: &MotionCommand, g: f64) -> f64 {
        if *cmd == MotionCommand::NONE {
            return 0.0;
        }
        let u = self.urgencies.get(i).map_or(1.0, |u| u.evaluate(p, cmd));
        g * u
    }

    /// The coordinated command.
    pub fn select(
        &mut self,
        perception: &Perception<'_>,
        responses: &[MotionCommand],
        gains: &[f64],
    ) -> Coordinated {
        let mut out = [None; 3];
        let mut best: [Option<(f64, usize)>; 3] = [None; 3];
        let mut winner: Option<(f64, usize)> = None;
        for (i, (cmd, &g)) in responses.iter().zip(gains).enumerate() {
            let a = self.activation(perception, i, cmd, g);
            if let Some(slot) = self.activations.get_mut(i) {
                *slot = a;
            }
            if a <= 0.0 {
                continue;
            }
            if winner.is_none_or(|(b, _)| a > b) {
                winner = Some((a, i));
            }
            for (b, c) in best.iter_mut().zip(channels(cmd)) {
                if c.is_some() && b.is_none_or(|(x, _)| a > x) {
                    *b = Some((a, i));
                }
            }
        }
        self.winner = winner.map(|(_, i)| i);
        if let Some(w) = self.winner {
            let gained = channels(&responses[w].scaled(gains[w]));
            for (k, (o, c)) in out.iter_mut().zip(gained).enumerate() {
                *o = c.or_else(|| {
                    best[k].and_then(|(_, j)| channels(&responses[j].scaled(gains[j]))[k])
                });
            }
        }
        self.limits.apply_channels(out)
    }
}

impl Coordinator for ActionSelection {
    fn name(&self) -> &str {
        "action_selection"
    }

    fn coordinate(
        &mut self,
        perception: &Perception<'_>,
        responses: &[MotionCommand],
        gains: &[f64],
    ) -> Coordinated {
        self.select(perception, responses, gains)
    }

    fn reset(&mut self) {
        self.winner = None;
        self.activations.iter_mut().for_each(|a| *a = 0.0);
    }
}
