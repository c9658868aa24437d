//! The thesis scenarios on the idealised drive (table 5-1 as printed, no command filter) and
//! on the physical defaults (steering motors, drive-motor torque, body ramp, command filter),
//! at three tick lengths: outcome, peak wheel torque, energy and reversals per second.
//!
//! ```sh
//! cargo run --release -p braitenberg-sim --example physical_drive [-- scenarios]
//! ```
#![allow(clippy::print_stdout)]

use braitenberg_sim::CommandFilter;
use braitenberg_sim::scenario::{Actuators, DriveSpec, Scenario};

fn idealised(s: &mut Scenario) {
    match &mut s.robot.drive {
        DriveSpec::FourWheelSteer { actuators, .. }
        | DriveSpec::Differential { actuators, .. }
        | DriveSpec::CarLike { actuators, .. } => *actuators = Actuators::IDEAL,
    }
    s.command_filter = CommandFilter::OFF;
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "scenarios".into());
    let mut files: Vec<_> = std::fs::read_dir(&dir)?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    println!(
        "{:<26} {:<9} {:>6} {:>8} {:>5} {:>5} {:>8} {:>9} {:>9} {:>8} {:>8}",
        "scenario",
        "drive",
        "dt_ms",
        "end",
        "coll",
        "goals",
        "goal_s",
        "peak_nm",
        "energy_j",
        "steer/s",
        "wheel/s"
    );
    for f in &files {
        let base = Scenario::load(f)?;
        for physical in [false, true] {
            for dt in [0.01, 0.005, 0.0025] {
                let mut s = base.clone();
                if !physical {
                    idealised(&mut s);
                }
                s.dt_s = dt;
                let run = braitenberg_sim::batch::run_scenario(&s)?;
                let m = &run.summary;
                println!(
                    "{:<26} {:<9} {:>6.1} {:>8} {:>5} {:>5} {:>8} {:>9.2} {:>9.1} {:>8.2} {:>8.2}",
                    f.file_stem().unwrap_or_default().to_string_lossy(),
                    if physical { "physical" } else { "ideal" },
                    dt * 1000.0,
                    format!("{:?}", m.end),
                    m.collisions,
                    m.goals_reached,
                    m.first_goal_s.map_or("-".into(), |t| format!("{t:.2}")),
                    m.peak_wheel_torque_nm,
                    m.energy_j,
                    m.steer_reversals_per_s,
                    m.wheel_reversals_per_s,
                );
            }
        }
    }
    Ok(())
}
