//! What the control stack reads each tick: what a robot has, nothing a simulator knows only.
//!
//! - [`SonarReading`]: one range sensor's measurement (a range, or no echo), and
//!   [`SonarMount`], where that sensor sits on the body and what it covers;
//! - [`GoalView`]: the goal as a distance and a bearing from the body (table 3-2's inputs);
//! - [`Perception`]: one tick's view (time, odometry, readings, goal), borrowed, built by the
//!   caller without allocating: by the simulator from its ray casts, or by a robot's driver
//!   from its sonar ring and odometry (see `examples/robot_loop.rs`).
//!
//! There are no object identities, true ranges or world geometry here: anything a simulator
//! wants to record about ground truth stays in the simulator.

use braitenberg_robot::Posture;
use serde::{Deserialize, Serialize};

/// One range sensor's measurement.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SonarReading {
    /// Measured range \[m\], in `[0, max_range_m]`; the sensor's `max_range_m` when there is
    /// no echo.
    pub range_m: f64,
    /// `true` when nothing echoed inside the range (then `range_m` is the maximum range).
    pub no_echo: bool,
}

impl SonarReading {
    /// An echo at `range_m`.
    pub const fn echo(range_m: f64) -> Self {
        Self {
            range_m,
            no_echo: false,
        }
    }

    /// No echo: the range reads `max_range_m`.
    pub const fn none(max_range_m: f64) -> Self {
        Self {
            range_m: max_range_m,
            no_echo: true,
        }
    }
}

/// Where a range sensor sits on the body and what it covers.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SonarMount {
    /// Forward offset from the body origin \[m\].
    pub x_m: f64,
    /// Leftward offset from the body origin \[m\].
    pub y_m: f64,
    /// Direction of the beam axis, counter-clockwise from body x \[rad\].
    pub yaw_rad: f64,
    /// Full opening angle of the beam \[rad\].
    pub beam_width_rad: f64,
    /// Range reported when there is no echo \[m\].
    pub max_range_m: f64,
}

/// The goal as the robot sees it.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct GoalView {
    /// World position \[m\].
    pub position_m: [f64; 2],
    /// Distance from the body origin \[m\] (table 3-2's `del_xy`).
    pub distance_m: f64,
    /// Bearing in the body frame, counter-clockwise from body x, in `[-pi, pi]` \[rad\]
    /// (table 3-2's `del_theta`).
    pub bearing_rad: f64,
}

impl GoalView {
    /// The view of a goal at `position_m` from `posture`.
    ///
    /// ```
    /// use braitenberg_control::GoalView;
    /// use braitenberg_control::robot::Posture;
    /// let g = GoalView::from_posture(&Posture::new(0.0, 0.0, core::f64::consts::FRAC_PI_2), [0.0, 2.0]);
    /// assert!((g.distance_m - 2.0).abs() < 1e-12 && g.bearing_rad.abs() < 1e-12);
    /// ```
    pub fn from_posture(posture: &Posture, position_m: [f64; 2]) -> Self {
        let dx = position_m[0] - posture.x_m;
        let dy = position_m[1] - posture.y_m;
        let distance_m = libm::hypot(dx, dy);
        let bearing_rad = braitenberg_robot::wrap_angle(libm::atan2(dy, dx) - posture.heading_rad);
        Self {
            position_m,
            distance_m,
            bearing_rad,
        }
    }
}

/// Everything a behaviour may read this tick. Borrowed views; built by the simulator (or by a
/// real robot's driver) without allocating.
#[derive(Debug, Clone, Copy)]
pub struct Perception<'a> {
    /// Time since the start \[s\].
    pub t_s: f64,
    /// Length of this tick \[s\].
    pub dt_s: f64,
    /// Posture in the frame the goal is given in: odometry on a real robot (dead reckoning
    /// from the wheels, or a localiser's estimate), the world frame in the simulator.
    pub posture: Posture,
    /// Speed of the body origin in the previous tick \[m/s\].
    pub speed_mps: f64,
    /// Readings of the obstacle sonar ring, in ring order (thesis: left to right).
    pub obstacle_sonars: &'a [SonarReading],
    /// Where each obstacle sonar sits and what it covers, in the order of `obstacle_sonars`
    /// (may be empty when no behaviour needs it; the thesis's behaviours read ranges only).
    pub obstacle_mounts: &'a [SonarMount],
    /// Readings of the wall-following sensors (thesis: front, left, right).
    pub wall_sonars: &'a [SonarReading],
    /// The wall-following sensors' mounts, in the order of `wall_sonars` (may be empty).
    pub wall_mounts: &'a [SonarMount],
    /// The goal (or the tracked target's current position), if any.
    pub goal: Option<GoalView>,
    /// The nearest obstacle point in the body frame \[m\], for behaviours that use "the
    /// relative place of the obstacle directly calculated" (section 5.4.2), if the robot has
    /// such an estimate (a scanning rangefinder, a map); `None` on a sonar-only robot. The
    /// simulator fills it from its world every tick, as a perfect rangefinder would; only
    /// section 5.4.2's contrast (potential avoid with `source = "nearest"`) and the proximity
    /// triggers of action selection and subsumption read it.
    pub nearest_obstacle_body_m: Option<[f64; 2]>,
    /// The steer angle the coordinator produced last tick \[rad\] (head-on reads it).
    pub previous_steer_rad: f64,
}
