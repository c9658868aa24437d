//! Columnar recordings of a run: one `Vec<f64>` per signal, preallocated to the number of
//! ticks, plus a list of events.
//!
//! Row `k` describes tick `k`: the inputs (sonar ranges, behaviour responses, gains,
//! emotions, coordinated command) were sensed and computed at `t_s - dt_s`; the motion
//! (twist, wheel angles, speeds, torques, power) lasted the tick; the posture and the
//! clearances are those at `t_s`, the end of the tick.
//!
//! # Signal names
//!
//! | Name | Meaning |
//! |------|---------|
//! | `t_s` | end of the tick \[s\] |
//! | `x_m`, `y_m`, `heading_rad` | posture at `t_s` |
//! | `vx_mps`, `vy_mps`, `yaw_rate_radps` | body twist during the tick |
//! | `steer_angle_{1..4}_rad`, `wheel_speed_{1..4}_radps`, `wheel_torque_{1..4}_nm` | wheels in table 5-1 order (1 front left, 2 rear left, 3 rear right, 4 front right) |
//! | `power_w` | mechanical power of the drive torques |
//! | `cmd.speed_mps`, `cmd.steer_rad`, `cmd.yaw_rate_radps` | the command the steering stage passed on: the coordinated command after the command filter |
//! | `clearance_m`, `obstacle_clearance_m`, `wall_clearance_m` | footprint distance to the nearest object / obstacle / wall (infinity if none) |
//! | `goal_distance_m`, `goal_index` | distance to and index of the current goal (NaN without a goal) |
//! | `sonar.{name}_m`, `wall_sonar.{name}_m` | every sonar range of the obstacle ring and of the wall sensors |
//! | `raw.{behaviour}.{speed_mps,steer_rad,yaw_rate_radps}` | raw response (NaN where the behaviour commands nothing) |
//! | `gained.{behaviour}.{speed_mps,steer_rad,yaw_rate_radps}` | response times gain |
//! | `gain.{behaviour}`, `emotion.{name}` | gains and emotion levels |
//!
//! ```
//! use braitenberg_sim::recording::Recording;
//! let rec = Recording::new(&["avoid".into()], &[], &["left".into()], &[], 100);
//! assert!(rec.names().iter().any(|n| n == "raw.avoid.steer_rad"));
//! assert_eq!(rec.signal("t_s").unwrap().len(), 0);
//! ```

// A std crate: `alloc` is not declared separately, so `BTreeMap` comes from std.
#![allow(clippy::std_instead_of_alloc)]

use core::fmt::Write as _;
use std::collections::{BTreeMap, HashMap};

use braitenberg_robot::{Posture, TickRecord};
use serde::{Deserialize, Serialize};

use crate::world::ObjectId;
use braitenberg_control::{Coordinated, MotionCommand, SonarReading};

/// What happened at an event.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum EventKind {
    /// The footprint touched an object (one event per contact episode).
    Collision {
        /// Contact point in the world \[m\].
        at_m: [f64; 2],
        /// The robot's position when it touched \[m\].
        robot_m: [f64; 2],
        /// What was hit.
        object: ObjectId,
    },
    /// The robot came within the reach radius of the current goal.
    GoalReached {
        /// Index of the goal reached (into the world's goals; the target index when tracking).
        goal: usize,
        /// The goal's position \[m\].
        at_m: [f64; 2],
    },
    /// An emotion became dominant.
    EmotionSwitch {
        /// Index into [`Recording::emotion_names`].
        emotion: usize,
    },
}

/// One event: its time and what happened.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Event {
    /// Time \[s\] (end of the tick in which it happened).
    pub t_s: f64,
    /// What happened.
    #[serde(flatten)]
    pub kind: EventKind,
}

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EndReason {
    /// The time limit was reached.
    TimeLimit,
    /// The robot collided and the scenario stops on collision (the thesis's kinematics block).
    Collision,
    /// The last goal was reached and the scenario stops then.
    GoalsReached,
    /// Still running (or stopped by the caller).
    Running,
}

/// Aggregates of a run, for reports and batch tables (JSON via [`Recording::summary_json`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// Ticks recorded.
    pub ticks: usize,
    /// Simulated time \[s\].
    pub duration_s: f64,
    /// Why the run ended.
    pub end: EndReason,
    /// Number of collision events.
    pub collisions: usize,
    /// Time of the first collision \[s\].
    pub first_collision_s: Option<f64>,
    /// Number of goal-reached events.
    pub goals_reached: usize,
    /// Time of the first goal reached \[s\].
    pub first_goal_s: Option<f64>,
    /// How often each emotion became dominant.
    pub emotion_activations: BTreeMap<String, usize>,
    /// Smallest clearance to anything \[m\].
    pub min_clearance_m: f64,
    /// Smallest clearance to an obstacle \[m\] (infinity without obstacles).
    pub min_obstacle_clearance_m: f64,
    /// Mean clearance to the walls \[m\].
    pub mean_wall_clearance_m: f64,
    /// Path length of the body origin \[m\].
    pub distance_m: f64,
    /// Sum of `|power| dt` \[J\].
    pub energy_j: f64,
    /// Largest drive torque of any wheel on any tick \[N m\] (0 without ticks).
    pub peak_wheel_torque_nm: f64,
    /// Reversals of the commanded steer angle (`cmd.steer_rad`) per second of run: a turn of
    /// direction counts once the steer has gone back by more than
    /// [`STEER_REVERSAL_HYSTERESIS_RAD`] from its last extreme (a ripple below that does not
    /// count). A command flipping every tick gives the tick rate.
    pub steer_reversals_per_s: f64,
    /// Reversals of wheel 1's spin per second of run (a sign change between spins of more
    /// than [`SPIN_REVERSAL_THRESHOLD_RADPS`] each way).
    pub wheel_reversals_per_s: f64,
    /// Posture at the end.
    pub final_posture: Posture,
}

/// The hysteresis of [`RunSummary::steer_reversals_per_s`] \[rad\] (about 3 degrees).
pub const STEER_REVERSAL_HYSTERESIS_RAD: f64 = 0.05;

/// The spin a wheel must pass each way for [`RunSummary::wheel_reversals_per_s`] \[rad/s\].
pub const SPIN_REVERSAL_THRESHOLD_RADPS: f64 = 0.1;

/// Direction changes of an angle signal by more than `hysteresis` from its last extreme
/// (followed through its shortest way round, so `pi` to `-pi` is no change).
fn reversals(angles: &[f64], hysteresis: f64) -> usize {
    let Some(&first) = angles.first() else {
        return 0;
    };
    let (mut unwrapped, mut previous) = (first, first);
    let mut extreme = first;
    let mut direction = 0i8;
    let mut count = 0;
    for &x in &angles[1..] {
        if !x.is_finite() {
            continue;
        }
        unwrapped += braitenberg_robot::wrap_angle(x - previous);
        previous = x;
        match direction {
            1 if unwrapped > extreme => extreme = unwrapped,
            -1 if unwrapped < extreme => extreme = unwrapped,
            1 if extreme - unwrapped > hysteresis => {
                (direction, extreme, count) = (-1, unwrapped, count + 1);
            }
            -1 if unwrapped - extreme > hysteresis => {
                (direction, extreme, count) = (1, unwrapped, count + 1);
            }
            0 if (unwrapped - extreme).abs() > hysteresis => {
                direction = if unwrapped > extreme { 1 } else { -1 };
                extreme = unwrapped;
            }
            _ => {}
        }
    }
    count
}

/// Sign changes of a spin between values beyond `threshold` each way.
fn sign_reversals(spins: &[f64], threshold: f64) -> usize {
    let mut last = 0i8;
    let mut count = 0;
    for &w in spins {
        let sign = if w > threshold {
            1
        } else if w < -threshold {
            -1
        } else {
            continue;
        };
        if last != 0 && sign != last {
            count += 1;
        }
        last = sign;
    }
    count
}

/// Indices of the fixed columns.
mod col {
    pub(super) const T: usize = 0;
    pub(super) const X: usize = 1;
    pub(super) const Y: usize = 2;
    pub(super) const HEADING: usize = 3;
    pub(super) const VX: usize = 4;
    pub(super) const VY: usize = 5;
    pub(super) const YAW: usize = 6;
    pub(super) const STEER: usize = 7;
    pub(super) const SPEED: usize = 11;
    pub(super) const TORQUE: usize = 15;
    pub(super) const POWER: usize = 19;
    pub(super) const CMD: usize = 20;
    pub(super) const CLEARANCE: usize = 23;
    pub(super) const OBSTACLE_CLEARANCE: usize = 24;
    pub(super) const WALL_CLEARANCE: usize = 25;
    pub(super) const GOAL_DISTANCE: usize = 26;
    pub(super) const GOAL_INDEX: usize = 27;
    pub(super) const FIXED: usize = 28;
}

/// One tick's values, borrowed from the simulator (what [`Recording::push`] stores).
#[derive(Debug, Clone, Copy)]
pub struct Row<'a> {
    /// End of the tick \[s\].
    pub t_s: f64,
    /// Posture at `t_s` (after a collision block, the actual one).
    pub posture: Posture,
    /// The drive's record of the tick.
    pub drive: &'a TickRecord,
    /// Obstacle sonar readings.
    pub obstacle_sonars: &'a [SonarReading],
    /// Wall sensor readings.
    pub wall_sonars: &'a [SonarReading],
    /// Raw behaviour responses.
    pub responses: &'a [MotionCommand],
    /// Gained behaviour responses.
    pub gained: &'a [MotionCommand],
    /// Gains.
    pub gains: &'a [f64],
    /// Emotions.
    pub emotions: &'a [f64],
    /// Coordinated command.
    pub coordinated: Coordinated,
    /// Clearance to anything \[m\].
    pub clearance_m: f64,
    /// Clearance to obstacles \[m\].
    pub obstacle_clearance_m: f64,
    /// Clearance to walls \[m\].
    pub wall_clearance_m: f64,
    /// Distance to the current goal \[m\] (NaN without one).
    pub goal_distance_m: f64,
    /// Index of the current goal (NaN without one).
    pub goal_index: f64,
}

/// A run's signals (columns) and events.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    names: Vec<String>,
    index: HashMap<String, usize>,
    columns: Vec<Vec<f64>>,
    events: Vec<Event>,
    behaviors: Vec<String>,
    emotions: Vec<String>,
    obstacle_sonars: usize,
    wall_sonars: usize,
    end: EndReason,
}

/// What [`Recording::into_parts`] returns.
pub(crate) struct RecordingParts {
    pub(crate) names: Vec<String>,
    pub(crate) columns: Vec<Vec<f64>>,
    pub(crate) events: Vec<Event>,
    pub(crate) behaviors: Vec<String>,
    pub(crate) emotions: Vec<String>,
    pub(crate) end: EndReason,
}

const COMPONENTS: [&str; 3] = ["speed_mps", "steer_rad", "yaw_rate_radps"];

/// Room for this many events before pushing one allocates.
pub const EVENT_CAPACITY: usize = 4096;

impl Recording {
    /// An empty recording with room for `capacity` ticks. Behaviour names should be unique
    /// (repeated names get a `#2`, `#3` suffix in the signal names).
    pub fn new(
        behaviors: &[String],
        emotions: &[String],
        obstacle_sonars: &[String],
        wall_sonars: &[String],
        capacity: usize,
    ) -> Self {
        let mut names: Vec<String> = [
            "t_s",
            "x_m",
            "y_m",
            "heading_rad",
            "vx_mps",
            "vy_mps",
            "yaw_rate_radps",
        ]
        .iter()
        .map(ToString::to_string)
        .collect();
        for kind in ["steer_angle", "wheel_speed", "wheel_torque"] {
            let unit = match kind {
                "steer_angle" => "rad",
                "wheel_speed" => "radps",
                _ => "nm",
            };
            for i in 1..=4 {
                names.push(format!("{kind}_{i}_{unit}"));
            }
        }
        names.push("power_w".into());
        for c in COMPONENTS {
            names.push(format!("cmd.{c}"));
        }
        for n in [
            "clearance_m",
            "obstacle_clearance_m",
            "wall_clearance_m",
            "goal_distance_m",
            "goal_index",
        ] {
            names.push(n.into());
        }
        debug_assert_eq!(names.len(), col::FIXED);
        for s in obstacle_sonars {
            names.push(format!("sonar.{s}_m"));
        }
        for s in wall_sonars {
            names.push(format!("wall_sonar.{s}_m"));
        }
        let behaviors = unique_names(behaviors);
        for stage in ["raw", "gained"] {
            for b in &behaviors {
                for c in COMPONENTS {
                    names.push(format!("{stage}.{b}.{c}"));
                }
            }
        }
        for b in &behaviors {
            names.push(format!("gain.{b}"));
        }
        for e in emotions {
            names.push(format!("emotion.{e}"));
        }
        let index = names
            .iter()
            .enumerate()
            .map(|(i, n)| (n.clone(), i))
            .collect();
        let columns = names.iter().map(|_| Vec::with_capacity(capacity)).collect();
        Self {
            names,
            index,
            columns,
            events: Vec::with_capacity(EVENT_CAPACITY),
            behaviors,
            emotions: emotions.to_vec(),
            obstacle_sonars: obstacle_sonars.len(),
            wall_sonars: wall_sonars.len(),
            end: EndReason::Running,
        }
    }

    /// Appends one tick. Allocation-free while within the capacity given to [`Recording::new`].
    ///
    /// # Panics
    /// If the row's slices are shorter than the layout (a broken simulator invariant).
    pub fn push(&mut self, row: &Row<'_>) {
        let c = &mut self.columns;
        let d = row.drive;
        c[col::T].push(row.t_s);
        c[col::X].push(row.posture.x_m);
        c[col::Y].push(row.posture.y_m);
        c[col::HEADING].push(row.posture.heading_rad);
        c[col::VX].push(d.twist.vx_mps);
        c[col::VY].push(d.twist.vy_mps);
        c[col::YAW].push(d.twist.yaw_rate_radps);
        for i in 0..4 {
            c[col::STEER + i].push(d.steer_angles_rad[i]);
            c[col::SPEED + i].push(d.wheel_speeds_radps[i]);
            c[col::TORQUE + i].push(d.wheel_torques_nm[i]);
        }
        c[col::POWER].push(d.power_w);
        c[col::CMD].push(row.coordinated.speed_mps);
        c[col::CMD + 1].push(row.coordinated.steer_rad);
        c[col::CMD + 2].push(row.coordinated.yaw_rate_radps);
        c[col::CLEARANCE].push(row.clearance_m);
        c[col::OBSTACLE_CLEARANCE].push(row.obstacle_clearance_m);
        c[col::WALL_CLEARANCE].push(row.wall_clearance_m);
        c[col::GOAL_DISTANCE].push(row.goal_distance_m);
        c[col::GOAL_INDEX].push(row.goal_index);
        let mut k = col::FIXED;
        for r in &row.obstacle_sonars[..self.obstacle_sonars] {
            c[k].push(r.range_m);
            k += 1;
        }
        for r in &row.wall_sonars[..self.wall_sonars] {
            c[k].push(r.range_m);
            k += 1;
        }
        let nb = self.behaviors.len();
        for stage in [&row.responses[..nb], &row.gained[..nb]] {
            for m in stage {
                c[k].push(m.speed_mps.unwrap_or(f64::NAN));
                c[k + 1].push(m.steer_rad.unwrap_or(f64::NAN));
                c[k + 2].push(m.yaw_rate_radps.unwrap_or(f64::NAN));
                k += 3;
            }
        }
        for &g in &row.gains[..nb] {
            c[k].push(g);
            k += 1;
        }
        for &e in &row.emotions[..self.emotions.len()] {
            c[k].push(e);
            k += 1;
        }
    }

    /// Records an event (allocation-free for the first [`EVENT_CAPACITY`] events).
    pub fn push_event(&mut self, event: Event) {
        self.events.push(event);
    }

    /// Sets why the run ended (the simulator calls this).
    pub fn set_end(&mut self, end: EndReason) {
        self.end = end;
    }

    /// Empties every column and the events (keeps the layout and the capacity).
    pub fn clear(&mut self) {
        self.columns.iter_mut().for_each(Vec::clear);
        self.events.clear();
        self.end = EndReason::Running;
    }

    /// The signal names, in column order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// One signal, by name, as a contiguous slice (one value per tick).
    pub fn signal(&self, name: &str) -> Option<&[f64]> {
        self.index.get(name).map(|&i| self.columns[i].as_slice())
    }

    /// Every column, in [`Recording::names`] order.
    pub fn columns(&self) -> &[Vec<f64>] {
        &self.columns
    }

    /// Every column, in [`Recording::names`] order, moved out of the recording (for callers
    /// that hand the buffers on without copying them, such as the Python bindings).
    #[must_use]
    pub fn into_columns(self) -> Vec<Vec<f64>> {
        self.columns
    }

    /// The recording taken apart without copying: names, columns, events, behaviour names,
    /// emotion names and end (for [`crate::batch::Kept`]).
    pub(crate) fn into_parts(self) -> RecordingParts {
        RecordingParts {
            names: self.names,
            columns: self.columns,
            events: self.events,
            behaviors: self.behaviors,
            emotions: self.emotions,
            end: self.end,
        }
    }

    /// Number of ticks recorded.
    pub fn len(&self) -> usize {
        self.columns[col::T].len()
    }

    /// Whether no tick was recorded.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The events, in time order.
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// The behaviour names used in the signal names, in registration order.
    pub fn behavior_names(&self) -> &[String] {
        &self.behaviors
    }

    /// The emotion names.
    pub fn emotion_names(&self) -> &[String] {
        &self.emotions
    }

    /// Why the run ended.
    pub fn end(&self) -> EndReason {
        self.end
    }

    /// The recording as CSV: a header of the signal names, one row per tick. Numbers are
    /// written in Rust's shortest round-trip form (`NaN`, `inf` for missing and unbounded).
    pub fn to_csv(&self) -> String {
        let mut s = String::with_capacity(self.len() * self.names.len() * 12 + 256);
        s.push_str(&self.names.join(","));
        s.push('\n');
        for row in 0..self.len() {
            for (i, c) in self.columns.iter().enumerate() {
                if i > 0 {
                    s.push(',');
                }
                let _ = write!(s, "{}", c[row]);
            }
            s.push('\n');
        }
        s
    }

    /// Aggregates of the run.
    pub fn summary(&self) -> RunSummary {
        let c = &self.columns;
        let count = |f: fn(&EventKind) -> bool| self.events.iter().filter(|e| f(&e.kind)).count();
        let first =
            |f: fn(&EventKind) -> bool| self.events.iter().find(|e| f(&e.kind)).map(|e| e.t_s);
        let is_collision = |k: &EventKind| matches!(k, EventKind::Collision { .. });
        let is_goal = |k: &EventKind| matches!(k, EventKind::GoalReached { .. });
        let mut emotion_activations: BTreeMap<String, usize> =
            self.emotions.iter().map(|e| (e.clone(), 0)).collect();
        for e in &self.events {
            if let EventKind::EmotionSwitch { emotion } = e.kind
                && let Some(name) = self.emotions.get(emotion)
            {
                *emotion_activations.entry(name.clone()).or_default() += 1;
            }
        }
        let min = |i: usize| c[i].iter().copied().fold(f64::INFINITY, f64::min);
        let n = self.len();
        let mean_wall = if n == 0 {
            f64::NAN
        } else {
            c[col::WALL_CLEARANCE].iter().sum::<f64>() / n as f64
        };
        let mut distance_m = 0.0;
        for k in 1..n {
            distance_m += libm::hypot(
                c[col::X][k] - c[col::X][k - 1],
                c[col::Y][k] - c[col::Y][k - 1],
            );
        }
        let mut energy_j = 0.0;
        for k in 0..n {
            let dt = if k == 0 {
                c[col::T][0]
            } else {
                c[col::T][k] - c[col::T][k - 1]
            };
            energy_j += c[col::POWER][k].abs() * dt;
        }
        let final_posture = if n == 0 {
            Posture::default()
        } else {
            Posture::new(c[col::X][n - 1], c[col::Y][n - 1], c[col::HEADING][n - 1])
        };
        let duration_s = if n == 0 { 0.0 } else { c[col::T][n - 1] };
        let per_s = |count: usize| {
            if duration_s > 0.0 {
                count as f64 / duration_s
            } else {
                0.0
            }
        };
        let peak_wheel_torque_nm = (col::TORQUE..col::TORQUE + 4)
            .flat_map(|i| c[i].iter())
            .map(|t| t.abs())
            .filter(|t| !t.is_nan())
            .fold(0.0, f64::max);
        RunSummary {
            ticks: n,
            duration_s,
            end: self.end,
            collisions: count(is_collision),
            first_collision_s: first(is_collision),
            goals_reached: count(is_goal),
            first_goal_s: first(is_goal),
            emotion_activations,
            min_clearance_m: min(col::CLEARANCE),
            min_obstacle_clearance_m: min(col::OBSTACLE_CLEARANCE),
            mean_wall_clearance_m: mean_wall,
            distance_m,
            energy_j,
            peak_wheel_torque_nm,
            steer_reversals_per_s: per_s(reversals(
                &c[col::CMD + 1],
                STEER_REVERSAL_HYSTERESIS_RAD,
            )),
            wheel_reversals_per_s: per_s(sign_reversals(
                &c[col::SPEED],
                SPIN_REVERSAL_THRESHOLD_RADPS,
            )),
            final_posture,
        }
    }

    /// [`Recording::summary`] plus the event list, as pretty JSON (infinite clearances are
    /// written as `null`).
    pub fn summary_json(&self) -> String {
        #[derive(Serialize)]
        struct Out<'a> {
            summary: RunSummary,
            emotions: &'a [String],
            events: &'a [Event],
        }
        serde_json::to_string_pretty(&Out {
            summary: self.summary(),
            emotions: &self.emotions,
            events: &self.events,
        })
        .unwrap_or_else(|e| format!("{{\"error\": {:?}}}", e.to_string()))
    }

    /// Whether two recordings hold bit-identical values and events (NaN equal to NaN).
    pub fn bit_identical(&self, other: &Self) -> bool {
        self.names == other.names
            && self.columns.len() == other.columns.len()
            && self.columns.iter().zip(&other.columns).all(|(a, b)| {
                a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
            })
            && self.events.len() == other.events.len()
            && self
                .events
                .iter()
                .zip(&other.events)
                .all(|(a, b)| a.t_s.to_bits() == b.t_s.to_bits() && a.kind == b.kind)
    }
}

fn unique_names(names: &[String]) -> Vec<String> {
    let mut out: Vec<String> = Vec::with_capacity(names.len());
    for n in names {
        let mut candidate = n.clone();
        let mut k = 2;
        while out.contains(&candidate) {
            candidate = format!("{n}#{k}");
            k += 1;
        }
        out.push(candidate);
    }
    out
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn layout_push_csv_summary() {
        let mut r = Recording::new(
            &["a".into(), "a".into()],
            &["hunger".into()],
            &["l".into()],
            &["f".into()],
            4,
        );
        assert!(r.signal("gain.a#2").is_some());
        let drive = TickRecord {
            power_w: 2.0,
            ..TickRecord::default()
        };
        let resp = [MotionCommand::steer(0.5), MotionCommand::NONE];
        for k in 1..=2 {
            r.push(&Row {
                t_s: 0.5 * f64::from(k),
                posture: Posture::new(f64::from(k), 0.0, 0.0),
                drive: &drive,
                obstacle_sonars: &[SonarReading {
                    range_m: 3.0,
                    ..SonarReading::default()
                }],
                wall_sonars: &[SonarReading::default()],
                responses: &resp,
                gained: &resp,
                gains: &[1.0, 2.0],
                emotions: &[0.25],
                coordinated: Coordinated::default(),
                clearance_m: 1.0,
                obstacle_clearance_m: 1.0,
                wall_clearance_m: 3.0,
                goal_distance_m: f64::NAN,
                goal_index: f64::NAN,
            });
        }
        r.push_event(Event {
            t_s: 1.0,
            kind: EventKind::EmotionSwitch { emotion: 0 },
        });
        assert_eq!(r.len(), 2);
        assert_eq!(r.signal("sonar.l_m").unwrap(), &[3.0, 3.0]);
        assert_eq!(r.signal("raw.a.steer_rad").unwrap(), &[0.5, 0.5]);
        assert!(r.signal("raw.a#2.steer_rad").unwrap()[0].is_nan());
        assert_eq!(r.signal("emotion.hunger").unwrap(), &[0.25, 0.25]);
        let csv = r.to_csv();
        assert!(csv.starts_with("t_s,x_m,y_m,heading_rad"));
        assert_eq!(csv.lines().count(), 3);
        let s = r.summary();
        assert_eq!(s.distance_m, 1.0);
        assert_eq!(s.energy_j, 2.0);
        assert_eq!(s.emotion_activations["hunger"], 1);
        assert!(r.summary_json().contains("\"emotion_switch\""));
        assert!(r.bit_identical(&r.clone()));
        let x = r.signal("x_m").unwrap().to_vec();
        let names = r.names().to_vec();
        let columns = r.into_columns();
        assert_eq!(columns.len(), names.len());
        assert_eq!(columns[names.iter().position(|n| n == "x_m").unwrap()], x);
    }

    #[test]
    fn reversals_count_turns_beyond_the_hysteresis_only() {
        // A command flipping every tick: one reversal a tick after the first.
        let flip: Vec<f64> = (0..10)
            .map(|k| if k % 2 == 0 { -0.48 } else { 0.99 })
            .collect();
        assert_eq!(reversals(&flip, STEER_REVERSAL_HYSTERESIS_RAD), 8);
        // A ripple of 0.04 rad does not count; a slow sweep counts each turn.
        let ripple: Vec<f64> = (0..100).map(|k| 0.3 + 0.02 * f64::from(k % 2)).collect();
        assert_eq!(reversals(&ripple, STEER_REVERSAL_HYSTERESIS_RAD), 0);
        let sweep: Vec<f64> = (0..300)
            .map(|k| (f64::from(k) * core::f64::consts::TAU / 200.0).sin())
            .collect();
        // up, down at k = 50, up at 150, down at 250.
        assert_eq!(reversals(&sweep, STEER_REVERSAL_HYSTERESIS_RAD), 3);
        // Crossing pi is no reversal.
        assert_eq!(reversals(&[3.0, 3.1, -3.1, -3.0, -2.9], 0.05), 0);
        assert_eq!(sign_reversals(&[1.0, 0.05, -1.0, -0.05, 1.0, 2.0], 0.1), 2);
    }
}
