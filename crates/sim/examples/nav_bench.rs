//! Runs a controller preset over generated worlds and prints BARN's scores.
//!
//! `cargo run --release -p braitenberg-sim --example nav_bench -- scenarios/navigate.toml barn 50 0`
#![allow(clippy::print_stdout)] // a command-line tool
use braitenberg_sim::Scenario;
use braitenberg_sim::nav::{self, Family, NavParams, Outcome};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let preset = Scenario::load(
        args.first()
            .map_or("scenarios/navigate.toml", String::as_str),
    )?;
    let family = Family::from_name(args.get(1).map_or("barn", String::as_str))?;
    let count: usize = args.get(2).map_or(Ok(50), |s| s.parse())?;
    let seed: u64 = args.get(3).map_or(Ok(0), |s| s.parse())?;
    let params = NavParams {
        footprint_radius_m: std::env::var("NAV_RADIUS").map_or(Ok(0.3), |v| v.parse())?,
        ..NavParams::default()
    };
    let t0 = std::time::Instant::now();
    let worlds = nav::worlds(family, count, seed, &params)?;
    let t1 = std::time::Instant::now();
    let runs = nav::run_worlds(&preset, &worlds, &params)?;
    let t2 = std::time::Instant::now();
    for (w, r) in worlds.iter().zip(&runs) {
        if r.outcome != Outcome::Success || args.iter().any(|a| a == "-v") {
            println!(
                "{:>20} {:?} t={:.1} L={:.2} goal {:.2} m | {} | closest {:.2} cd {:.2}",
                w.seed,
                r.outcome,
                r.time_s,
                r.path_length_m,
                r.final_goal_distance_m,
                w.layout,
                w.difficulty.closest_obstacle_m,
                w.difficulty.characteristic_dimension_m
            );
        }
    }
    if let Ok(path) = std::env::var("NAV_DUMP") {
        std::fs::write(path, serde_json::to_string(&(&worlds, &runs))?)?;
    }
    if let Some(seed) = args.iter().find_map(|a| a.strip_prefix("trace=")) {
        let seed: u64 = seed.parse()?;
        let w = worlds
            .iter()
            .find(|w| w.seed == seed)
            .ok_or("no such world")?;
        let mut sim = nav::scenario_for(&preset, w, &params).build()?;
        loop {
            let out = sim.step()?;
            let p = sim.posture();
            let tw = sim.last_tick().twist;
            let c = sim.control().previous();
            if sim.ticks() % 5 == 0 || matches!(out, braitenberg_sim::StepOutcome::Ended(_)) {
                println!(
                    "t={:.2} x={:.3} y={:.3} th={:.2} | cmd v={:.2} st={:.2} w={:.2} | tw {:.2} {:.2} {:.2}",
                    sim.time_s(),
                    p.x_m,
                    p.y_m,
                    p.heading_rad,
                    c.speed_mps,
                    c.steer_rad,
                    c.yaw_rate_radps,
                    tw.vx_mps,
                    tw.vy_mps,
                    tw.yaw_rate_radps
                );
            }
            if let braitenberg_sim::StepOutcome::Ended(e) = out {
                println!("{e:?}");
                break;
            }
        }
    }
    let t = nav::Table::of(&runs);
    println!(
        "{} {}: success {:.3} collision {:.3} timeout {:.3} metric {:.4} time {:.1} s | generate {:.2} s, run {:.2} s",
        family.name(),
        t.runs,
        t.success,
        t.collision,
        t.timeout,
        t.metric,
        t.success_time_s,
        (t1 - t0).as_secs_f64(),
        (t2 - t1).as_secs_f64()
    );
    Ok(())
}
