//! Potential-field behaviours (chapter 2's vectors; motor schemas, section 2.3.2).
//!
//! Each outputs its vector as a travel direction (`steer_rad`, the vector's angle in the body
//! frame) and a magnitude (`speed_mps`), to be summed by
//! [`VectorSum`](crate::coordination::VectorSum).

use crate::behavior::{Behavior, MotionCommand, Perception};
use crate::prelude::*;

/// The attractive vector of move-to-goal (section 2.1.2.2, figure 2-7): pointing at the goal,
/// magnitude `min(gain_per_s * (distance - dead_zone_m), max_speed_mps)`, zero inside the dead
/// zone. No goal: [`MotionCommand::NONE`].
///
/// ```
/// use braitenberg_control::behaviors::PotentialMoveToGoal;
/// let g = PotentialMoveToGoal::new(0.5, 1.0, 0.0);
/// assert_eq!(g.magnitude_for(1.0), 0.5);
/// assert_eq!(g.magnitude_for(10.0), 1.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PotentialMoveToGoal {
    name: String,
    gain_per_s: f64,
    max_speed_mps: f64,
    dead_zone_m: f64,
}

impl PotentialMoveToGoal {
    /// Slope `gain_per_s` \[1/s\], cap `max_speed_mps` \[m/s\], dead zone `dead_zone_m` \[m\].
    pub fn new(gain_per_s: f64, max_speed_mps: f64, dead_zone_m: f64) -> Self {
        Self {
            name: "potential_move_to_goal".into(),
            gain_per_s,
            max_speed_mps,
            dead_zone_m,
        }
    }

    /// Renames the behaviour.
    pub fn with_name(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }

    /// The vector's magnitude \[m/s\] at `distance_m`.
    pub fn magnitude_for(&self, distance_m: f64) -> f64 {
        (self.gain_per_s * (distance_m - self.dead_zone_m).max(0.0)).min(self.max_speed_mps)
    }
}

impl Behavior for PotentialMoveToGoal {
    fn name(&self) -> &str {
        &self.name
    }

    fn respond(&mut self, perception: &Perception<'_>) -> MotionCommand {
        perception.goal.map_or(MotionCommand::NONE, |g| {
            MotionCommand::speed_steer(self.magnitude_for(g.distance_m), g.bearing_rad)
        })
    }
}

/// Where [`PotentialAvoidObstacle`] finds obstacles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObstacleSource {
    /// Each echoing obstacle sonar is a point at its range along its axis (the axes are the
    /// behaviour's `sonar_axes_rad`); the repulsions are summed.
    #[default]
    Sonar,
    /// The exact nearest obstacle point ([`Perception::nearest_obstacle_body_m`], "the relative
    /// place of the obstacle directly calculated", section 5.4.2).
    Nearest,
}

/// The repulsive vector of avoid-obstacle (section 2.1.2.3, figure 2-9): pointing away from
/// the obstacle, magnitude `max_speed_mps * (1 - d / influence_m)` for `d < influence_m`, zero
/// beyond. With several sonar echoes the vectors are summed and the sum's magnitude capped at
/// `max_speed_mps`. Nothing within the influence distance: [`MotionCommand::NONE`].
///
/// ```
/// use braitenberg_control::behaviors::{ObstacleSource, PotentialAvoidObstacle};
/// let a = PotentialAvoidObstacle::new(2.0, 1.0, ObstacleSource::Nearest);
/// assert_eq!(a.magnitude_for(1.0), 0.5);
/// assert_eq!(a.magnitude_for(3.0), 0.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PotentialAvoidObstacle {
    name: String,
    influence_m: f64,
    max_speed_mps: f64,
    source: ObstacleSource,
    sonar_axes_rad: Vec<f64>,
}

/// The thesis's obstacle-ring axes, left to right \[deg\].
const THESIS_AXES_DEG: [f64; 6] = [38.0, 23.0, 8.0, -8.0, -23.0, -38.0];

impl PotentialAvoidObstacle {
    /// Influence distance `influence_m` \[m\], largest magnitude `max_speed_mps` \[m/s\]; with
    /// [`ObstacleSource::Sonar`] the thesis ring's axes (+38 ... -38 degrees).
    pub fn new(influence_m: f64, max_speed_mps: f64, source: ObstacleSource) -> Self {
        Self {
            name: "potential_avoid_obstacle".into(),
            influence_m,
            max_speed_mps,
            source,
            sonar_axes_rad: THESIS_AXES_DEG.iter().map(|d| d.to_radians()).collect(),
        }
    }

    /// Uses other sonar axes \[rad\], in ring order.
    pub fn with_sonar_axes(mut self, axes_rad: Vec<f64>) -> Self {
        self.sonar_axes_rad = axes_rad;
        self
    }

    /// Renames the behaviour.
    pub fn with_name(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }

    /// The sonar axes \[rad\].
    pub fn sonar_axes_rad(&self) -> &[f64] {
        &self.sonar_axes_rad
    }

    /// The repulsion's magnitude \[m/s\] for an obstacle at `distance_m`.
    pub fn magnitude_for(&self, distance_m: f64) -> f64 {
        if distance_m >= self.influence_m {
            0.0
        } else {
            self.max_speed_mps * (1.0 - distance_m.max(0.0) / self.influence_m)
        }
    }

    fn push(&self, sum: &mut [f64; 2], point: [f64; 2]) {
        let d = libm::hypot(point[0], point[1]);
        let m = self.magnitude_for(d);
        if m > 0.0 && d > 0.0 {
            sum[0] -= m * point[0] / d;
            sum[1] -= m * point[1] / d;
        }
    }
}

impl Behavior for PotentialAvoidObstacle {
    fn name(&self) -> &str {
        &self.name
    }

    fn respond(&mut self, perception: &Perception<'_>) -> MotionCommand {
        let mut sum = [0.0; 2];
        match self.source {
            ObstacleSource::Nearest => {
                if let Some(p) = perception.nearest_obstacle_body_m {
                    self.push(&mut sum, p);
                }
            }
            ObstacleSource::Sonar => {
                for (r, &a) in perception.obstacle_sonars.iter().zip(&self.sonar_axes_rad) {
                    if !r.no_echo {
                        let (s, c) = libm::sincos(a);
                        self.push(&mut sum, [r.range_m * c, r.range_m * s]);
                    }
                }
            }
        }
        let m = libm::hypot(sum[0], sum[1]);
        if m <= 0.0 {
            return MotionCommand::NONE;
        }
        MotionCommand::speed_steer(m.min(self.max_speed_mps), libm::atan2(sum[1], sum[0]))
    }
}
