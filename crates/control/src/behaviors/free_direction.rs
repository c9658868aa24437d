//! Free-direction navigation: a fuzzy choice of the travel direction over the whole direction
//! universe (gap seeking), and a fuzzy speed control.
//!
//! Each tick, for each of [`DIRECTIONS`] candidate directions `phi` around the body:
//! 1. the *free distance* `d(phi)`: how far a disc of the robot's radius (plus a margin) can
//!    travel straight along `phi` before it touches an echo. Each reading becomes points in
//!    the body frame (one at the range on the beam axis for a narrow beam; several across the
//!    cone for a wide sonar beam, since the echo may come from anywhere in it);
//! 2. fuzzy memberships: `free(phi)` ramps from 0 at `stop_m` to 1 at `clear_m` (or at the
//!    goal distance, when the goal is nearer), once for the corridor of the robot's radius
//!    plus `hard_margin_m` and once for the wider `soft_margin_m`; `toward(phi)` falls
//!    linearly with the angle between `phi` and the goal's bearing; `steady(phi)` with the
//!    angle from last tick's choice;
//! 3. the rule *IF phi IS free AND phi IS toward the goal AND phi IS steady THEN phi IS
//!    desirable*, with the product t-norm, evaluated pointwise over the direction universe;
//!    the steer is the direction of maximum desirability (mean of maxima).
//!
//! Directions no sensor covers (behind a 270 degree lidar, outside the thesis's front ring)
//! count as blocked: unknown space is not free space.
//!
//! The speed comes from a Mamdani system (the behaviour's `system`, replaceable by file) of
//! three inputs, the free distance along the chosen direction, the size of the turn and the
//! goal distance, so the robot slows near obstacles, in sharp turns and at the goal (the
//! thesis's move-to-goal sets speed from the goal distance only).

use crate::prelude::*;
use braitenberg_fuzzy::{FuzzySystem, MembershipFunction as Mf, SystemBuilder};
use core::f64::consts::{PI, TAU};
use serde::{Deserialize, Serialize};

use super::fuzzy_core::FuzzyCore;
use crate::behavior::{Behavior, MotionCommand, Perception};
use crate::error::ControlError;
use crate::validate::{in_range, non_negative, positive};

/// Candidate directions, evenly spaced over the full turn (5 degrees apart).
pub const DIRECTIONS: usize = 72;

/// Widest angle between the points a wide beam's echo is spread over \[rad\].
const BEAM_POINT_STEP_RAD: f64 = 5.0 * PI / 180.0;

/// [`FreeDirection`]'s parameters (scenario keys of `type = "free_direction"`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FreeDirectionParams {
    /// Radius of the robot's footprint \[m\] (> 0; default 0.3).
    pub robot_radius_m: f64,
    /// Clearance a direction must leave beyond the radius to count at all \[m\] (>= 0;
    /// default 0.05).
    pub hard_margin_m: f64,
    /// Clearance beyond the radius that is preferred \[m\] (>= `hard_margin_m`; default 0.2).
    pub soft_margin_m: f64,
    /// Free distance at which a direction is blocked \[m\] (>= 0; default 0.1).
    pub stop_m: f64,
    /// Free distance at which a direction is wholly free \[m\] (> `stop_m`; default 0.7).
    pub clear_m: f64,
    /// What a direction keeps that is free for the hard margin only, in `[0, 1]` (default 0.7).
    pub soft_weight: f64,
    /// How much a direction loses per half-turn away from the goal, in `[0, 1]` (default 0.8).
    pub goal_weight: f64,
    /// How much a direction loses per half-turn away from last tick's choice, in `[0, 1]`
    /// (default 0.3).
    pub steady_weight: f64,
    /// Speed at the top of the speed system's output \[m/s\] (> 0; default 1).
    pub max_speed_mps: f64,
    /// Deceleration the robot can count on \[m/s²\] (> 0; default 0.8): the speed never
    /// exceeds `sqrt(2 brake d)`, `d` the free distance left (along the choice and along
    /// the way the robot is already going), so it can always stop in the free space it sees.
    pub brake_mps2: f64,
    /// How long echoes are remembered for the directions the sensors do not cover now \[s\]
    /// (>= 0; default 3; 0 forgets at once).
    pub memory_s: f64,
    /// Progress toward the goal that counts \[m\] (> 0; default 0.25).
    pub progress_m: f64,
    /// Frustration rises once the goal distance has not improved by `progress_m` for this
    /// long \[s\] (> 0; default 4), and is full `patience_s` later; full frustration
    /// releases boundary following (see [`Mode`]).
    pub patience_s: f64,
    /// Longest boundary following before the side is switched \[s\] (> 0; default 30).
    pub follow_max_s: f64,
}

/// What the direction choice is after (the frustration motivation switches it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// The goal: desirability falls with the angle from the goal's bearing.
    Goal,
    /// Boundary following with the obstacle on the left (`side = 1`) or right (`-1`): the
    /// most desirable direction is the first free one met turning from the goal's bearing
    /// toward `side`, so the robot goes round the obstacle that keeps it from the goal.
    /// Left when the goal is nearer than where following began by `progress_m` twice and
    /// its bearing is free, as Bug2 leaves an obstacle.
    Follow,
}

impl Default for FreeDirectionParams {
    fn default() -> Self {
        Self {
            robot_radius_m: 0.3,
            hard_margin_m: 0.05,
            soft_margin_m: 0.2,
            stop_m: 0.1,
            clear_m: 0.7,
            soft_weight: 0.7,
            goal_weight: 0.8,
            steady_weight: 0.5,
            max_speed_mps: 1.0,
            brake_mps2: 0.8,
            memory_s: 3.0,
            progress_m: 0.25,
            patience_s: 4.0,
            follow_max_s: 30.0,
        }
    }
}

impl FreeDirectionParams {
    /// Checks every value; the error names `<prefix>.<field>`.
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] naming the first bad field.
    pub fn validate(&self, prefix: &str) -> Result<(), ControlError> {
        let f = |n: &str| format!("{prefix}.{n}");
        positive(f("robot_radius_m"), self.robot_radius_m)?;
        non_negative(f("hard_margin_m"), self.hard_margin_m)?;
        in_range(
            f("soft_margin_m"),
            self.soft_margin_m,
            self.hard_margin_m,
            1e3,
        )?;
        non_negative(f("stop_m"), self.stop_m)?;
        in_range(f("clear_m"), self.clear_m, self.stop_m + 1e-6, 1e3)?;
        in_range(f("soft_weight"), self.soft_weight, 0.0, 1.0)?;
        in_range(f("goal_weight"), self.goal_weight, 0.0, 1.0)?;
        in_range(f("steady_weight"), self.steady_weight, 0.0, 1.0)?;
        positive(f("max_speed_mps"), self.max_speed_mps)?;
        positive(f("brake_mps2"), self.brake_mps2)?;
        in_range(f("memory_s"), self.memory_s, 0.0, 60.0)?;
        positive(f("progress_m"), self.progress_m)?;
        positive(f("patience_s"), self.patience_s)?;
        positive(f("follow_max_s"), self.follow_max_s)?;
        Ok(())
    }
}

/// The default speed system: free distance \[m\], turn \[rad\] and goal distance \[m\] to a
/// speed as a fraction of `max_speed_mps`.
///
/// | free distance | turn | goal | speed |
/// |---|---|---|---|
/// | blocked | | | stop |
/// | | large | | stop |
/// | close | small or medium | | slow |
/// | open | medium | | slow |
/// | open | small | near | medium |
/// | open | small | far | fast |
///
/// # Panics
/// Never: the definition is fixed and checked by this module's tests.
pub fn default_speed_system() -> FuzzySystem<'static, f64> {
    let build = || -> Result<FuzzySystem<'static, f64>, braitenberg_fuzzy::FuzzyError> {
        let mut b = SystemBuilder::<f64>::new("free_direction_speed");
        b.input("free_m", 0.0, 3.0)
            .term(
                "blocked",
                Mf::Trapezoid {
                    a: 0.0,
                    b: 0.0,
                    c: 0.15,
                    d: 0.5,
                },
            )?
            .term(
                "close",
                Mf::Triangle {
                    left: 0.15,
                    peak: 0.7,
                    right: 1.6,
                },
            )?
            .term(
                "open",
                Mf::Trapezoid {
                    a: 0.8,
                    b: 2.0,
                    c: 3.0,
                    d: 3.0,
                },
            )?;
        b.input("turn_rad", 0.0, PI)
            .term(
                "small",
                Mf::Trapezoid {
                    a: 0.0,
                    b: 0.0,
                    c: 0.2,
                    d: 0.6,
                },
            )?
            .term(
                "medium",
                Mf::Triangle {
                    left: 0.3,
                    peak: 0.8,
                    right: 1.4,
                },
            )?
            .term(
                "large",
                Mf::Trapezoid {
                    a: 1.0,
                    b: 1.6,
                    c: PI,
                    d: PI,
                },
            )?;
        b.input("goal_m", 0.0, 5.0)
            .term(
                "near",
                Mf::Trapezoid {
                    a: 0.0,
                    b: 0.0,
                    c: 0.3,
                    d: 1.5,
                },
            )?
            .term(
                "far",
                Mf::Trapezoid {
                    a: 0.5,
                    b: 2.5,
                    c: 5.0,
                    d: 5.0,
                },
            )?;
        b.output("speed", 0.0, 1.0)
            .term(
                "stop",
                Mf::Triangle {
                    left: 0.0,
                    peak: 0.0,
                    right: 0.2,
                },
            )?
            .term(
                "slow",
                Mf::Triangle {
                    left: 0.1,
                    peak: 0.3,
                    right: 0.5,
                },
            )?
            .term(
                "medium",
                Mf::Triangle {
                    left: 0.35,
                    peak: 0.6,
                    right: 0.85,
                },
            )?
            .term(
                "fast",
                Mf::Triangle {
                    left: 0.7,
                    peak: 1.0,
                    right: 1.0,
                },
            )?;
        b.rule("if free_m is blocked then speed is stop")?
            .rule("if turn_rad is large then speed is stop")?
            .rule("if free_m is close and turn_rad is small then speed is slow")?
            .rule("if free_m is close and turn_rad is medium then speed is slow")?
            .rule("if free_m is open and turn_rad is medium then speed is slow")?
            .rule(
                "if free_m is open and turn_rad is small and goal_m is near then speed is medium",
            )?
            .rule("if free_m is open and turn_rad is small and goal_m is far then speed is fast")?;
        b.build()
    };
    build().expect("the default speed system is valid")
}

/// Free-direction navigation (see the module docs): commands speed and steer.
#[derive(Debug, Clone)]
pub struct FreeDirection {
    name: String,
    params: FreeDirectionParams,
    speed: FuzzyCore,
    /// Direction `k`'s angle \[rad\] and unit vector, computed once.
    angle: [f64; DIRECTIONS],
    unit: [[f64; 2]; DIRECTIONS],
    seen: [bool; DIRECTIONS],
    seen_for: Option<usize>,
    hard: [f64; DIRECTIONS],
    soft: [f64; DIRECTIONS],
    /// Last choice as a world heading (so it stays put while the body turns).
    previous_world_rad: Option<f64>,
    /// Echo memory: per slot, the nearest echo in each direction bin, world frame (NaN: none).
    memory: Vec<[[f64; 2]; DIRECTIONS]>,
    /// Time each slot was written \[s\] (NaN: never).
    memory_t: Vec<f64>,
    /// Next slot to write.
    memory_next: usize,
    /// When each world direction bin was last inside the sensors' cover \[s\].
    seen_world_t: [f64; DIRECTIONS],
    /// This tick's nearest echo per body direction bin (scratch).
    nearest: [[f64; 2]; DIRECTIONS],
    motive: Motive,
}

/// The frustration motivation's state.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Motive {
    mode: Mode,
    /// Side of boundary following: 1 left, -1 right.
    side: f64,
    /// Best goal distance since the last progress \[m\].
    best_goal_m: f64,
    /// When the goal distance last improved by `progress_m` \[s\].
    progress_t: f64,
    /// Goal distance when following began \[m\].
    entry_goal_m: f64,
    /// When following began \[s\].
    entry_t: f64,
    /// Frustration in `[0, 1]`.
    frustration: f64,
}

impl Motive {
    const START: Self = Self {
        mode: Mode::Goal,
        side: 1.0,
        best_goal_m: f64::INFINITY,
        progress_t: 0.0,
        entry_goal_m: f64::INFINITY,
        entry_t: 0.0,
        frustration: 0.0,
    };
}

/// Memory slots (one every [`MEMORY_PERIOD_S`]).
const MEMORY_SLOTS: usize = 32;
/// Time between memory slots \[s\].
const MEMORY_PERIOD_S: f64 = 0.1;

fn wrap(a: f64) -> f64 {
    braitenberg_robot::wrap_angle(a)
}

impl FreeDirection {
    /// With `params` and the [`default_speed_system`].
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] naming the bad parameter (`free_direction.clear_m`).
    pub fn new(params: FreeDirectionParams) -> Result<Self, ControlError> {
        Self::with_speed_system(params, default_speed_system())
    }

    /// With `params` and a speed system of three inputs (free distance \[m\], turn \[rad\],
    /// goal distance \[m\]) and one output (speed as a fraction of `max_speed_mps`).
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] naming the bad parameter or `free_direction.system`.
    pub fn with_speed_system(
        params: FreeDirectionParams,
        system: FuzzySystem<'static, f64>,
    ) -> Result<Self, ControlError> {
        params.validate("free_direction")?;
        let speed = FuzzyCore::new("free_direction", system, 3, 1)?;
        let angle: [f64; DIRECTIONS] = core::array::from_fn(direction);
        let unit = angle.map(|a| {
            let (s, c) = libm::sincos(a);
            [c, s]
        });
        Ok(Self {
            name: "free_direction".into(),
            params,
            speed,
            angle,
            unit,
            seen: [false; DIRECTIONS],
            seen_for: None,
            hard: [0.0; DIRECTIONS],
            soft: [0.0; DIRECTIONS],
            previous_world_rad: None,
            memory: vec![[[f64::NAN; 2]; DIRECTIONS]; MEMORY_SLOTS],
            memory_t: vec![f64::NAN; MEMORY_SLOTS],
            memory_next: 0,
            seen_world_t: [f64::NEG_INFINITY; DIRECTIONS],
            nearest: [[f64::NAN; 2]; DIRECTIONS],
            motive: Motive::START,
        })
    }

    /// Renames the behaviour.
    pub fn with_name(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }

    /// The parameters.
    pub fn params(&self) -> &FreeDirectionParams {
        &self.params
    }

    /// What the direction choice is after now.
    pub fn mode(&self) -> Mode {
        self.motive.mode
    }

    /// Frustration in `[0, 1]`: 0 while the goal distance improves, rising after
    /// `patience_s` without progress.
    pub fn frustration(&self) -> f64 {
        self.motive.frustration
    }

    /// Updates the frustration motivation and the mode (before the direction choice).
    fn motivate(&mut self, t_s: f64, goal_m: f64, bearing_free: bool) {
        let prm = self.params;
        let m = &mut self.motive;
        if !goal_m.is_finite() {
            *m = Motive::START;
            return;
        }
        if goal_m < m.best_goal_m - prm.progress_m || !m.best_goal_m.is_finite() {
            m.best_goal_m = goal_m;
            m.progress_t = t_s;
        }
        m.frustration = ((t_s - m.progress_t - prm.patience_s) / prm.patience_s).clamp(0.0, 1.0);
        match m.mode {
            Mode::Goal if m.frustration >= 1.0 => {
                m.mode = Mode::Follow;
                m.entry_goal_m = goal_m;
                m.entry_t = t_s;
            }
            Mode::Follow => {
                if goal_m < m.entry_goal_m - 2.0 * prm.progress_m && bearing_free {
                    m.mode = Mode::Goal;
                    m.best_goal_m = goal_m;
                    m.progress_t = t_s;
                    m.frustration = 0.0;
                } else if t_s - m.entry_t > prm.follow_max_s {
                    // Tie-break: this side has not led anywhere; try the other.
                    m.side = -m.side;
                    m.entry_t = t_s;
                }
            }
            Mode::Goal => {}
        }
    }

    /// The speed system.
    pub fn speed_system(&self) -> &FuzzySystem<'static, f64> {
        self.speed.system()
    }

    /// Free distance along each candidate direction for the hard margin, as of the last
    /// [`respond`](Behavior::respond) \[m\] (direction `k` is `k * 5` degrees, counter-
    /// clockwise from body x; unseen directions read 0).
    pub fn free_distances(&self) -> &[f64; DIRECTIONS] {
        &self.hard
    }

    fn update_coverage(&mut self, p: &Perception<'_>) {
        if self.seen_for == Some(p.obstacle_mounts.len()) {
            return;
        }
        let half_step = PI / DIRECTIONS as f64;
        for k in 0..DIRECTIONS {
            let phi = self.angle[k];
            self.seen[k] = p.obstacle_mounts.iter().any(|m| {
                wrap(phi - m.yaw_rad).abs() <= (0.5 * m.beam_width_rad).max(half_step) + 1e-9
            });
        }
        self.seen_for = Some(p.obstacle_mounts.len());
    }

    /// Shrinks the free distances by one obstacle point `q` (body frame) whose bearing is
    /// `bearing` ([`bearing_of`]).
    ///
    /// Only the directions within `asin(rs / |q|)` of the point's bearing can pass within
    /// `rs` of it ahead; those are visited (bounded by `(pi/2) rs / |q|`, which is wider), so
    /// the result is the same as testing all of them.
    fn add_point(&mut self, q: [f64; 2], bearing: f64) {
        let rh = self.params.robot_radius_m + self.params.hard_margin_m;
        let rs = self.params.robot_radius_m + self.params.soft_margin_m;
        let cap = self.params.clear_m + rs;
        let d2 = q[0] * q[0] + q[1] * q[1];
        if d2 > cap * cap {
            return;
        }
        let step = TAU / DIRECTIONS as f64;
        let (first, count) = if d2 <= rs * rs {
            (0, DIRECTIONS)
        } else {
            let half = (core::f64::consts::FRAC_PI_2 * rs / libm::sqrt(d2) + 1e-4).min(PI);
            let centre = bearing;
            let lo = libm::floor((centre - half) / step) as i64;
            let hi = libm::ceil((centre + half) / step) as i64;
            let n = usize::try_from(hi - lo + 1)
                .unwrap_or(DIRECTIONS)
                .min(DIRECTIONS);
            // `lo` is in [-72, 36] (centre and half within pi): shift it by two turns.
            (usize::try_from(lo + 144).unwrap_or(0) % DIRECTIONS, n)
        };
        for j in 0..count {
            let k = (first + j) % DIRECTIONS;
            let u = self.unit[k];
            let along = q[0] * u[0] + q[1] * u[1];
            if along <= 0.0 {
                continue;
            }
            let lat = (q[1] * u[0] - q[0] * u[1]).abs();
            if lat < rs {
                let d = (along - libm::sqrt(rs * rs - lat * lat)).max(0.0);
                if d < self.soft[k] {
                    self.soft[k] = d;
                }
                if lat < rh {
                    let d = (along - libm::sqrt(rh * rh - lat * lat)).max(0.0);
                    if d < self.hard[k] {
                        self.hard[k] = d;
                    }
                }
            }
        }
    }

    /// Writes this tick's nearest echoes to memory (every [`MEMORY_PERIOD_S`]) and adds the
    /// remembered echoes that lie where the sensors do not cover now; `hb` is the heading's
    /// direction index.
    fn remember_and_recall(&mut self, p: &Perception<'_>, hb: usize) {
        let pose = p.posture;
        let (s, c) = libm::sincos(pose.heading_rad);
        for k in 0..DIRECTIONS {
            if self.seen[k] {
                self.seen_world_t[(k + hb) % DIRECTIONS] = p.t_s;
            }
        }
        if self.params.memory_s <= 0.0 {
            return;
        }
        let last = (self.memory_next + MEMORY_SLOTS - 1) % MEMORY_SLOTS;
        let due =
            self.memory_t[last].is_nan() || p.t_s - self.memory_t[last] >= MEMORY_PERIOD_S - 1e-9;
        if due {
            let slot = &mut self.memory[self.memory_next];
            for (w, q) in slot.iter_mut().zip(&self.nearest) {
                *w = if q[0].is_nan() {
                    [f64::NAN; 2]
                } else {
                    [
                        pose.x_m + c * q[0] - s * q[1],
                        pose.y_m + s * q[0] + c * q[1],
                    ]
                };
            }
            self.memory_t[self.memory_next] = p.t_s;
            self.memory_next = (self.memory_next + 1) % MEMORY_SLOTS;
        }
        for i in 0..MEMORY_SLOTS {
            let t = self.memory_t[i];
            if t.is_nan() || p.t_s - t > self.params.memory_s {
                continue;
            }
            for j in 0..DIRECTIONS {
                let w = self.memory[i][j];
                if w[0].is_nan() {
                    continue;
                }
                let (dx, dy) = (w[0] - pose.x_m, w[1] - pose.y_m);
                let q = [c * dx + s * dy, -s * dx + c * dy];
                let bearing = bearing_of(q);
                if !self.seen[direction_index(bearing)] {
                    self.add_point(q, bearing);
                }
            }
        }
    }

    fn free_membership(&self, d: f64, goal_m: f64) -> f64 {
        let stop = self.params.stop_m;
        let clear = self.params.clear_m.min(goal_m.max(stop + 1e-3));
        ((d - stop) / (clear - stop)).clamp(0.0, 1.0)
    }
}

/// The bearing of `q` \[rad\], within 2e-5 rad of `atan2(q[1], q[0])` (a polynomial: this
/// runs for every echo and remembered echo, and only bins and bounds use it).
fn bearing_of(q: [f64; 2]) -> f64 {
    let (x, y) = (q[0], q[1]);
    let (ax, ay) = (x.abs(), y.abs());
    if ax == 0.0 && ay == 0.0 {
        return 0.0;
    }
    let (a, swapped) = if ax >= ay {
        (ay / ax, false)
    } else {
        (ax / ay, true)
    };
    let s = a * a;
    let mut r =
        ((((0.020_835_1 * s - 0.085_133) * s + 0.180_141) * s - 0.330_299_5) * s + 0.999_866) * a;
    if swapped {
        r = core::f64::consts::FRAC_PI_2 - r;
    }
    if x < 0.0 {
        r = PI - r;
    }
    if y < 0.0 { -r } else { r }
}

/// Free distance assumed in a direction that no sensor covers and memory does not hold \[m\].
const UNKNOWN_M: f64 = 0.5;

/// The candidate direction nearest to `angle_rad`.
fn direction_index(angle_rad: f64) -> usize {
    let k = libm::round(wrap(angle_rad) / TAU * DIRECTIONS as f64);
    // k is in [-36, 36]: shift to [0, 72] and wrap.
    ((k + DIRECTIONS as f64) as usize) % DIRECTIONS
}

/// Direction `k` of the candidate set \[rad\], in `(-pi, pi]`.
fn direction(k: usize) -> f64 {
    wrap(TAU * k as f64 / DIRECTIONS as f64)
}

impl Behavior for FreeDirection {
    fn name(&self) -> &str {
        &self.name
    }

    fn respond(&mut self, p: &Perception<'_>) -> MotionCommand {
        if p.obstacle_mounts.len() != p.obstacle_sonars.len() {
            return MotionCommand::NONE;
        }
        self.update_coverage(p);
        let far = f64::INFINITY;
        self.hard = [far; DIRECTIONS];
        self.soft = [far; DIRECTIONS];
        self.nearest = [[f64::NAN; 2]; DIRECTIONS];
        for (r, m) in p.obstacle_sonars.iter().zip(p.obstacle_mounts) {
            if r.no_echo || !r.range_m.is_finite() {
                continue;
            }
            let n = libm::ceil(m.beam_width_rad / BEAM_POINT_STEP_RAD).max(0.0) as usize;
            for i in 0..=n {
                let off = if n == 0 {
                    0.0
                } else {
                    m.beam_width_rad * (i as f64 / n as f64 - 0.5)
                };
                let (s, c) = libm::sincos(m.yaw_rad + off);
                let q = [m.x_m + r.range_m * c, m.y_m + r.range_m * s];
                let bearing = bearing_of(q);
                self.add_point(q, bearing);
                let bin = &mut self.nearest[direction_index(bearing)];
                let d2 = q[0] * q[0] + q[1] * q[1];
                if bin[0].is_nan() || d2 < bin[0] * bin[0] + bin[1] * bin[1] {
                    *bin = q;
                }
            }
        }
        let heading = p.posture.heading_rad;
        let hb = direction_index(heading);
        self.remember_and_recall(p, hb);
        let (goal_m, bearing) = p
            .goal
            .map_or((f64::INFINITY, 0.0), |g| (g.distance_m, g.bearing_rad));
        let previous = self.previous_world_rad.map(|w| wrap(w - heading));
        let prm = self.params;
        let mut best = (f64::NEG_INFINITY, 0usize);
        let mut freest = (f64::NEG_INFINITY, 0usize);
        for k in 0..DIRECTIONS {
            if !self.seen[k] {
                // Not covered now: what memory holds if this direction was seen lately,
                // else unknown (short).
                let recent = p.t_s - self.seen_world_t[(k + hb) % DIRECTIONS] <= prm.memory_s;
                if !recent {
                    self.hard[k] = self.hard[k].min(UNKNOWN_M);
                    self.soft[k] = self.soft[k].min(UNKNOWN_M);
                }
            }
        }
        let g = direction_index(bearing);
        let bearing_free = self.seen[g] && self.hard[g] >= goal_m.min(prm.clear_m);
        self.motivate(p.t_s, goal_m, bearing_free);
        let (mode, side) = (self.motive.mode, self.motive.side);
        for k in 0..DIRECTIONS {
            let phi = self.angle[k];
            let free_hard = self.free_membership(self.hard[k], goal_m);
            let free_soft = self.free_membership(self.soft[k], goal_m);
            let free = free_hard * (prm.soft_weight + (1.0 - prm.soft_weight) * free_soft);
            let toward = match mode {
                Mode::Goal => 1.0 - prm.goal_weight * wrap(phi - bearing).abs() / PI,
                // The angle turned from the bearing toward `side`, in [0, 2 pi).
                Mode::Follow => {
                    let x = side * (phi - bearing);
                    // `x.rem_euclid(TAU)` (std only): fmod is exact, so the same bits.
                    let r = libm::fmod(x, TAU);
                    let turned = if r < 0.0 { r + TAU } else { r };
                    1.0 - prm.goal_weight * turned / TAU
                }
            };
            let steady =
                previous.map_or(1.0, |q| 1.0 - prm.steady_weight * wrap(phi - q).abs() / PI);
            let desirable = free * toward * steady;
            if desirable > best.0 {
                best = (desirable, k);
            }
            let h = self.hard[k].min(1e6) - 1e-3 * phi.abs();
            if h > freest.0 {
                freest = (h, k);
            }
        }
        let (steer, blocked) = if best.0 > 1e-9 {
            (self.angle[best.1], false)
        } else {
            (self.angle[freest.1], true)
        };
        self.previous_world_rad = Some(wrap(heading + steer));
        let k = if blocked { freest.1 } else { best.1 };
        // The free distance the robot has: along the choice, and along the way it is going
        // now (it keeps going that way while it turns and brakes).
        let going = direction_index(p.previous_steer_rad);
        let free_m = if self.seen[going] {
            self.hard[k].min(self.hard[going])
        } else {
            self.hard[k]
        }
        .min(3.0);
        let speed = if blocked || !self.seen[k] {
            // Turn to look before driving into a direction not covered now.
            0.0
        } else if let Some(fraction) = self.speed.eval1(&[free_m, steer.abs(), goal_m.min(5.0)]) {
            let envelope = libm::sqrt(2.0 * prm.brake_mps2 * free_m);
            (fraction.clamp(0.0, 1.0) * prm.max_speed_mps).min(envelope)
        } else {
            0.0
        };
        MotionCommand::speed_steer(speed, steer)
    }

    fn reset(&mut self) {
        self.previous_world_rad = None;
        self.motive = Motive::START;
        self.memory_t.fill(f64::NAN);
        self.memory_next = 0;
        self.seen_world_t = [f64::NEG_INFINITY; DIRECTIONS];
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;
    use crate::perception::{GoalView, SonarMount, SonarReading};
    use braitenberg_robot::Posture;

    fn lidar() -> Vec<SonarMount> {
        (0..=540)
            .map(|i| SonarMount {
                x_m: 0.0,
                y_m: 0.0,
                yaw_rad: (135.0 - 0.5 * f64::from(i)).to_radians(),
                beam_width_rad: 0.0,
                max_range_m: 30.0,
            })
            .collect()
    }

    fn respond(
        b: &mut FreeDirection,
        ranges: &[SonarReading],
        mounts: &[SonarMount],
        goal: [f64; 2],
    ) -> MotionCommand {
        let posture = Posture::new(0.0, 0.0, 0.0);
        let p = Perception {
            t_s: 0.0,
            dt_s: 0.02,
            posture,
            speed_mps: 0.0,
            obstacle_sonars: ranges,
            obstacle_mounts: mounts,
            wall_sonars: &[],
            wall_mounts: &[],
            goal: Some(GoalView::from_posture(&posture, goal)),
            nearest_obstacle_body_m: None,
            previous_steer_rad: 0.0,
        };
        b.respond(&p)
    }

    /// Ranges of a lidar at the origin facing +x in front of a wall at x = `wall_x` that
    /// spans y in `[lo, hi]`.
    fn wall_scan(mounts: &[SonarMount], wall_x: f64, lo: f64, hi: f64) -> Vec<SonarReading> {
        mounts
            .iter()
            .map(|m| {
                let (s, c) = libm::sincos(m.yaw_rad);
                if c > 1e-9 {
                    let t = wall_x / c;
                    let y = t * s;
                    if (lo..=hi).contains(&y) && t < m.max_range_m {
                        return SonarReading::echo(t);
                    }
                }
                SonarReading::none(m.max_range_m)
            })
            .collect()
    }

    #[test]
    fn an_open_world_goes_straight_to_the_goal_at_speed() {
        let mounts = lidar();
        let ranges: Vec<_> = mounts
            .iter()
            .map(|m| SonarReading::none(m.max_range_m))
            .collect();
        let mut b = FreeDirection::new(FreeDirectionParams::default()).unwrap();
        let c = respond(&mut b, &ranges, &mounts, [5.0, 0.0]);
        assert_eq!(c.steer_rad, Some(0.0));
        let v = c.speed_mps.unwrap();
        assert!(v > 0.8 && v <= 1.0, "{v}");
        // A goal 30 degrees to the left: that direction exactly (a multiple of 5 degrees).
        let mut b = FreeDirection::new(FreeDirectionParams::default()).unwrap();
        let g = [
            5.0 * 30f64.to_radians().cos(),
            5.0 * 30f64.to_radians().sin(),
        ];
        let c = respond(&mut b, &ranges, &mounts, g);
        assert!((c.steer_rad.unwrap() - 30f64.to_radians()).abs() < 1e-9);
    }

    #[test]
    fn a_wall_ahead_with_a_gap_to_the_left_sends_the_robot_through_the_gap() {
        // Wall at x = 0.9 m from y = -3 to y = 0.2, open above: the goal straight ahead is
        // blocked within `clear_m`, the gap starts 0.2 m left of the axis; the robot (0.3 m
        // radius) must aim left.
        let mounts = lidar();
        let ranges = wall_scan(&mounts, 0.9, -3.0, 0.2);
        let mut b = FreeDirection::new(FreeDirectionParams::default()).unwrap();
        let c = respond(&mut b, &ranges, &mounts, [4.0, 0.0]);
        let steer = c.steer_rad.unwrap();
        assert!(steer > 0.2 && steer < 1.2, "{steer}");
        // Straight ahead the disc of 0.3 + 0.05 m touches the wall after 0.9 - 0.35 m.
        let d = b.free_distances()[0];
        assert!((d - 0.55).abs() < 0.01, "{d}");
        // With the goal nearer than the wall, straight ahead is the choice.
        let mut b = FreeDirection::new(FreeDirectionParams::default()).unwrap();
        let c = respond(&mut b, &ranges, &mounts, [0.4, 0.0]);
        assert_eq!(c.steer_rad, Some(0.0));
    }

    #[test]
    fn unseen_directions_are_blocked_and_a_box_stops_the_robot() {
        let mounts = lidar();
        // Echoes at 0.3 m all round: nothing is free; the robot stops.
        let ranges: Vec<_> = mounts.iter().map(|_| SonarReading::echo(0.3)).collect();
        let mut b = FreeDirection::new(FreeDirectionParams::default()).unwrap();
        let c = respond(&mut b, &ranges, &mounts, [4.0, 0.0]);
        assert_eq!(c.speed_mps, Some(0.0));
        // A goal straight behind the robot in open space: 180 degrees is not covered and
        // never was, so it reads the unknown distance; whatever the choice, the robot does
        // not drive into a direction it cannot see (it turns first).
        let ranges: Vec<_> = mounts
            .iter()
            .map(|m| SonarReading::none(m.max_range_m))
            .collect();
        let mut b = FreeDirection::new(FreeDirectionParams::default()).unwrap();
        let c = respond(&mut b, &ranges, &mounts, [-4.0, 0.0]);
        let s = c.steer_rad.unwrap().abs();
        assert!(s > 2.0, "{s}");
        if s > 135f64.to_radians() + 1e-9 {
            assert_eq!(c.speed_mps, Some(0.0));
        }
        assert_eq!(b.free_distances()[36], UNKNOWN_M);
    }

    #[test]
    fn the_fast_bearing_is_atan2_within_2e5() {
        let mut worst: f64 = 0.0;
        for i in 0..3600 {
            let a = -PI + TAU * f64::from(i) / 3600.0;
            for r in [0.01, 1.0, 25.0] {
                let q = [r * libm::cos(a), r * libm::sin(a)];
                worst = worst.max(wrap(bearing_of(q) - libm::atan2(q[1], q[0])).abs());
            }
        }
        assert!(worst < 2e-5, "{worst}");
        assert_eq!(bearing_of([0.0, 0.0]), 0.0);
    }

    #[test]
    fn bad_parameters_are_refused_by_name() {
        let p = FreeDirectionParams {
            clear_m: 0.05,
            ..FreeDirectionParams::default()
        };
        let e = FreeDirection::new(p).unwrap_err();
        assert!(e.to_string().starts_with("free_direction.clear_m"), "{e}");
        let p = FreeDirectionParams {
            robot_radius_m: f64::NAN,
            ..FreeDirectionParams::default()
        };
        assert!(FreeDirection::new(p).is_err());
    }
}
