//! What the loop-search examples share.

use std::path::PathBuf;

use braitenberg_sim::SimError;
use braitenberg_sim::batch::with_param;
use braitenberg_sim::scenario::{DriveSpec, Scenario};

/// `scenarios/goal_loop.toml` as the searches before the steering-rate limit ran it:
/// instant steering (table 5-1 as given), head-on 1 /s, all gains 1, collisions not ending
/// the run.
pub(crate) fn goal_loop_with_instant_steering() -> Result<Scenario, SimError> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/goal_loop.toml");
    let mut base = Scenario::load(path)?;
    base.stop_on_collision = false;
    base.robot.drive = DriveSpec::default();
    base.coordinator = with_param(
        &base,
        "coordinator.head_on_gain_per_s",
        serde_json::json!(1.0),
    )?
    .coordinator;
    base.gains.clear();
    Ok(base)
}
