//! The navigation benchmark: world families ([`Family`]), BARN's scoring, and a runner that
//! puts a controller preset (any scenario: `scenarios/navigate.toml`, the thesis's stack)
//! into every world in parallel.
//!
//! ```no_run
//! use braitenberg_sim::nav::{self, Family, NavParams};
//! use braitenberg_sim::Scenario;
//! let preset = Scenario::load("scenarios/navigate.toml")?;
//! let worlds = nav::worlds(Family::Barn, 300, 0, &NavParams::default())?;
//! let runs = nav::run_worlds(&preset, &worlds, &NavParams::default())?;
//! let table = nav::Table::of(&runs);
//! println!("success {:.3}, metric {:.4}", table.success, table.metric);
//! # Ok::<(), braitenberg_sim::SimError>(())
//! ```
//!
//! Scoring as BARN's script does it: a run succeeds when the robot comes within
//! [`NavParams::goal_radius_m`] (1 m) of the goal within [`TIME_LIMIT_S`] (100 s) without a
//! collision; its metric is `success * (L/2) / clip(t, L, 4 L)` (`L / 2` is the time of the
//! shortest path `L` at BARN's 2 m/s; the clip bounds run times between 2 and 8 times that),
//! so a success scores between 0.125 and 0.5.

mod families;
mod grid;

pub use families::{
    BARN_CELL_M, BARN_CELLS, BARN_CYLINDER_RADIUS_M, BARN_START_M, Difficulty, Family, NavParams,
    NavWorld, generate,
};
pub use grid::{ClearanceGrid, GridPath, MAX_GRID_CELLS};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::batch::{BatchWatch, CANCEL_CHECK_TICKS};
use crate::behaviors::BehaviorSpec;
use crate::collision::FootprintSpec;
use crate::error::SimError;
use crate::recording::EndReason;
use crate::scenario::Scenario;
use crate::simulation::{AfterGoal, StepOutcome};

/// BARN's time limit \[s\].
pub const TIME_LIMIT_S: f64 = 100.0;

/// The most worlds one call generates or runs.
pub const MAX_WORLDS: usize = 100_000;

/// The seed of world `index` of a set seeded `seed` (distinct sets for distinct seeds).
pub fn world_seed(seed: u64, index: usize) -> u64 {
    // SplitMix64's finaliser over (seed, index): neighbouring indices give unrelated seeds.
    let mut z = seed
        .wrapping_mul(0x9E37_79B9_7F4A_7C15)
        .wrapping_add((index as u64).wrapping_mul(0xD1B5_4A32_D192_ED03));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// `count` worlds of `family` from the set seeded `seed`, generated in parallel.
///
/// # Errors
/// [`SimError::InvalidField`] (`worlds`) for 0 or more than [`MAX_WORLDS`], and those of
/// [`generate`].
pub fn worlds(
    family: Family,
    count: usize,
    seed: u64,
    params: &NavParams,
) -> Result<Vec<NavWorld>, SimError> {
    if count == 0 || count > MAX_WORLDS {
        return Err(SimError::field(
            "worlds",
            format!("must be in 1..={MAX_WORLDS} (got {count})"),
        ));
    }
    (0..count)
        .into_par_iter()
        .map(|i| generate(family, world_seed(seed, i), params))
        .collect()
}

/// How a run ended, as BARN counts it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Within the goal radius in time, no collision.
    Success,
    /// Touched an object.
    Collision,
    /// Still out of reach at the time limit.
    Timeout,
}

/// One run of a preset in one world.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NavRun {
    /// The world's family.
    pub family: Family,
    /// The world's seed.
    pub seed: u64,
    /// How it ended.
    pub outcome: Outcome,
    /// Time to the goal, the collision or the limit \[s\].
    pub time_s: f64,
    /// The shortest path `L` \[m\].
    pub path_length_m: f64,
    /// BARN's metric (0 unless a success).
    pub metric: f64,
    /// Distance from the goal at the end \[m\].
    pub final_goal_distance_m: f64,
    /// The world's difficulty metrics.
    pub difficulty: Difficulty,
}

/// BARN's metric of a run: `success * (L/2) / clip(t, L, 4 L)`.
///
/// ```
/// use braitenberg_sim::nav::barn_metric;
/// assert_eq!(barn_metric(true, 10.0, 5.0), 0.5); // faster than L/2 * 2: clipped
/// assert_eq!(barn_metric(true, 10.0, 20.0), 0.25);
/// assert_eq!(barn_metric(true, 10.0, 99.0), 0.125);
/// assert_eq!(barn_metric(false, 10.0, 5.0), 0.0);
/// ```
pub fn barn_metric(success: bool, path_length_m: f64, time_s: f64) -> f64 {
    if !success {
        return 0.0;
    }
    let optimal = path_length_m / 2.0;
    optimal / time_s.clamp(2.0 * optimal, 8.0 * optimal)
}

/// `preset` with its world, start, goal, time limit and footprint replaced by `world`'s (the
/// behaviours, gains, sensors, drive and steering stay the preset's, except that a
/// free-direction behaviour is told the footprint's radius: the robot knows its own size).
pub fn scenario_for(preset: &Scenario, world: &NavWorld, params: &NavParams) -> Scenario {
    let mut s = preset.clone();
    for b in &mut s.behaviors {
        if let BehaviorSpec::FreeDirection(f) = b {
            f.robot_radius_m = params.footprint_radius_m;
        }
    }
    s.name = format!("{}-{}-{}", preset.name, world.family.name(), world.seed);
    s.world = world.world.clone();
    s.robot.start = world.start;
    s.robot.footprint = FootprintSpec::Circle {
        radius_m: params.footprint_radius_m,
    };
    s.duration_s = TIME_LIMIT_S;
    s.stop_on_collision = true;
    s.after_goal = AfterGoal::Stop;
    s.track_target = None;
    s
}

/// Runs `preset` in `world` (recording off) and scores the run.
///
/// # Errors
/// Those of [`Scenario::build`] and [`crate::Simulation::run`].
pub fn run_world(
    preset: &Scenario,
    world: &NavWorld,
    params: &NavParams,
) -> Result<NavRun, SimError> {
    // a watch nobody cancels: the run always finishes
    run_world_watched(preset, world, params, &BatchWatch::new())?
        .ok_or_else(|| SimError::field("run", "cancelled"))
}

/// [`run_world`] that counts itself done in `watch` and stops (`Ok(None)`) when `watch` is
/// cancelled, checking every [`CANCEL_CHECK_TICKS`] ticks. A run that finishes scores the
/// same as [`run_world`]'s.
///
/// # Errors
/// As [`run_world`].
pub fn run_world_watched(
    preset: &Scenario,
    world: &NavWorld,
    params: &NavParams,
    watch: &BatchWatch,
) -> Result<Option<NavRun>, SimError> {
    if watch.is_cancelled() {
        return Ok(None);
    }
    let out = score_world(preset, world, params, watch);
    if !matches!(out, Ok(None)) {
        watch.count_done();
    }
    out
}

fn score_world(
    preset: &Scenario,
    world: &NavWorld,
    params: &NavParams,
    watch: &BatchWatch,
) -> Result<Option<NavRun>, SimError> {
    let mut sim = scenario_for(preset, world, params).build()?;
    sim.set_record(false);
    let mut ticks = 0u64;
    let end = loop {
        if let StepOutcome::Ended(end) = sim.step()? {
            break end;
        }
        ticks += 1;
        if ticks.is_multiple_of(CANCEL_CHECK_TICKS) && watch.is_cancelled() {
            return Ok(None);
        }
    };
    let p = sim.posture();
    let final_goal_distance_m = libm::hypot(world.goal_m[0] - p.x_m, world.goal_m[1] - p.y_m);
    let outcome = match end {
        EndReason::GoalsReached => Outcome::Success,
        EndReason::Collision => Outcome::Collision,
        EndReason::TimeLimit | EndReason::Running => Outcome::Timeout,
    };
    let time_s = sim.time_s();
    Ok(Some(NavRun {
        family: world.family,
        seed: world.seed,
        outcome,
        time_s,
        path_length_m: world.path_length_m,
        metric: barn_metric(outcome == Outcome::Success, world.path_length_m, time_s),
        final_goal_distance_m,
        difficulty: world.difficulty,
    }))
}

/// Runs `preset` in every world on rayon's pool; results in world order.
///
/// # Errors
/// The first world's error (a preset that does not build stops the whole batch).
pub fn run_worlds(
    preset: &Scenario,
    worlds: &[NavWorld],
    params: &NavParams,
) -> Result<Vec<NavRun>, SimError> {
    worlds
        .par_iter()
        .map(|w| run_world(preset, w, params))
        .collect()
}

/// [`run_worlds`] watched: progress in `watch`, and `None` for every world whose run was
/// cancelled (see [`run_world_watched`]).
///
/// # Errors
/// The first run's error, as [`run_worlds`].
pub fn run_worlds_watched(
    preset: &Scenario,
    worlds: &[NavWorld],
    params: &NavParams,
    watch: &BatchWatch,
) -> Result<Vec<Option<NavRun>>, SimError> {
    worlds
        .par_iter()
        .map(|w| run_world_watched(preset, w, params, watch))
        .collect()
}

/// Rates and means over a set of runs.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Table {
    /// Runs.
    pub runs: usize,
    /// Fraction that succeeded.
    pub success: f64,
    /// Fraction that collided.
    pub collision: f64,
    /// Fraction that timed out.
    pub timeout: f64,
    /// Mean BARN metric (failures count 0).
    pub metric: f64,
    /// Mean time of the successful runs \[s\] (NaN without any).
    pub success_time_s: f64,
}

impl Table {
    /// The table of `runs` (all zero for none).
    pub fn of(runs: &[NavRun]) -> Self {
        let n = runs.len();
        if n == 0 {
            return Self::default();
        }
        let count = |o: Outcome| runs.iter().filter(|r| r.outcome == o).count();
        let ok: Vec<f64> = runs
            .iter()
            .filter(|r| r.outcome == Outcome::Success)
            .map(|r| r.time_s)
            .collect();
        Self {
            runs: n,
            success: count(Outcome::Success) as f64 / n as f64,
            collision: count(Outcome::Collision) as f64 / n as f64,
            timeout: count(Outcome::Timeout) as f64 / n as f64,
            metric: runs.iter().map(|r| r.metric).sum::<f64>() / n as f64,
            success_time_s: if ok.is_empty() {
                f64::NAN
            } else {
                ok.iter().sum::<f64>() / ok.len() as f64
            },
        }
    }
}
