//! The contract between perception, behaviours and coordination.
//!
//! One control tick flows one way:
//! **sense** ([`Perception`]) → **behaviours** ([`Behavior::respond`] → [`MotionCommand`]) →
//! **gains** ([`BehaviorGain`], possibly driven by motivation) → **coordination**
//! ([`Coordinator`] → [`Coordinated`]) → steering strategy → kinematics → dynamics → record.
//!
//! # What a command means
//! A [`MotionCommand`] is a *desired motion relative to the body*: a travel speed and a steer
//! angle, the direction of travel in the body frame (x forward, y left, counter-clockwise
//! positive). For the thesis's 4-wheel-steered robot, steering both wheel pairs to
//! `steer_rad` (`beta_1 = beta_2`, section 4.3.1) translates the body in that direction
//! without turning it; the head-on behaviour (section 2.1.2.5) then adds a yaw rate that turns
//! the body towards the direction of travel, so the steer angle decays to 0. A coordinator
//! therefore produces a [`Coordinated`] command: speed, steer and yaw rate, which the steering
//! strategy turns into a body twist `(v cos steer, v sin steer, yaw_rate)` for the drive.
//!
//! Behaviours that do not command a quantity leave it `None` (table 3-1's obstacle avoidance
//! outputs only a steer; wander and move-to-goal output both).

pub use crate::perception::{GoalView, Perception};

/// What one behaviour asks for, relative to the body (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct MotionCommand {
    /// Travel speed \[m/s\], if this behaviour commands one.
    pub speed_mps: Option<f64>,
    /// Direction of travel in the body frame \[rad\], if this behaviour commands one.
    pub steer_rad: Option<f64>,
    /// Yaw rate \[rad/s\], if this behaviour commands one (head-on).
    pub yaw_rate_radps: Option<f64>,
}

impl MotionCommand {
    /// No command at all.
    pub const NONE: Self = Self {
        speed_mps: None,
        steer_rad: None,
        yaw_rate_radps: None,
    };

    /// A steer-only command.
    pub const fn steer(steer_rad: f64) -> Self {
        Self {
            speed_mps: None,
            steer_rad: Some(steer_rad),
            yaw_rate_radps: None,
        }
    }

    /// A speed-and-steer command.
    pub const fn speed_steer(speed_mps: f64, steer_rad: f64) -> Self {
        Self {
            speed_mps: Some(speed_mps),
            steer_rad: Some(steer_rad),
            yaw_rate_radps: None,
        }
    }

    /// Every present component multiplied by `gain` (section 2.1.3: the gain scales the
    /// response vector).
    pub fn scaled(self, gain: f64) -> Self {
        Self {
            speed_mps: self.speed_mps.map(|v| v * gain),
            steer_rad: self.steer_rad.map(|v| v * gain),
            yaw_rate_radps: self.yaw_rate_radps.map(|v| v * gain),
        }
    }
}

/// A behaviour: a direct coupling of perception to a motion request (section 2.1.2).
///
/// Implementations must not allocate in [`respond`](Behavior::respond) and must be
/// deterministic given their own seeded state.
pub trait Behavior: Send {
    /// A short name, used as the behaviour's key in recordings and scenario files
    /// (`"avoid_obstacle"`, `"move_to_goal"`, ...).
    fn name(&self) -> &str;
    /// The behaviour's raw (un-gained) response to this tick's perception.
    fn respond(&mut self, perception: &Perception<'_>) -> MotionCommand;
    /// Back to the initial state (seeded generators restart).
    fn reset(&mut self) {}
}

/// A behaviour's gain (section 2.1.3): 0 shuts it down, larger values strengthen it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BehaviorGain(pub f64);

impl Default for BehaviorGain {
    fn default() -> Self {
        Self(1.0)
    }
}

/// The coordinated result of one tick: what the steering strategy turns into wheel commands.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Coordinated {
    /// Travel speed \[m/s\].
    pub speed_mps: f64,
    /// Direction of travel in the body frame \[rad\].
    pub steer_rad: f64,
    /// Yaw rate \[rad/s\].
    pub yaw_rate_radps: f64,
}

/// Combines the gained responses of several behaviours into one command (section 2.2).
///
/// `responses[i]` is behaviour `i`'s raw response and `gains[i]` its current gain; both slices
/// have one entry per behaviour, in the order the behaviours were registered.
pub trait Coordinator: Send {
    /// A short name (`"adder"`, `"priority"`, ...).
    fn name(&self) -> &str;
    /// The coordinated command.
    fn coordinate(
        &mut self,
        perception: &Perception<'_>,
        responses: &[MotionCommand],
        gains: &[f64],
    ) -> Coordinated;
    /// Back to the initial state.
    fn reset(&mut self) {}
}
