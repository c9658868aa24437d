//! Looks for the loop of figure 3-14: runs `scenarios/goal_loop.toml` (narrow "ahead", head-on
//! on, run not stopped by a collision) over random obstacle, goal, start, head-on gain, avoid
//! gain, goal speed and avoid hard-turn settings, and counts how the runs end. A loop
//! candidate is a run that reaches the time limit without touching the obstacle; it loops if
//! it also circles the obstacle ([`analysis::is_loop`]: more than a third of a lap, staying
//! within 4 m); the others stop short of it (stalled in front).
//!
//! `cargo run --release -p braitenberg-sim --example loop_search -- [RUNS] [SEED]`
#![allow(clippy::print_stdout)]

mod common;

use braitenberg_sim::analysis;
use braitenberg_sim::batch::{run_all, with_param};
use braitenberg_sim::recording::EndReason;
use braitenberg_sim::rng::SimRng;
use serde_json::json;

fn pick<T: Copy>(rng: &mut SimRng, xs: &[T]) -> T {
    // Truncation is the point: a uniform index.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let i = (rng.next_f64() * xs.len() as f64) as usize;
    xs[i.min(xs.len() - 1)]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let runs: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(2000);
    let seed: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1);
    let base = common::goal_loop_with_instant_steering()?;
    let mut rng = SimRng::seed_from_u64(seed);
    let u = |lo: f64, hi: f64, rng: &mut SimRng| lo + (hi - lo) * rng.next_f64();
    let mut list = Vec::with_capacity(runs);
    for _ in 0..runs {
        let oy = 10.0 + u(-0.5, 0.5, &mut rng);
        let (gd, ga) = (u(0.8, 6.0, &mut rng), u(-0.8, 0.8, &mut rng));
        let (sx, sy) = (u(2.0, 7.0, &mut rng), 10.0 + u(-1.5, 1.5, &mut rng));
        let heading = (10.0 - sy).atan2(10.0 - sx).to_degrees() + u(-20.0, 20.0, &mut rng);
        let mut s = base.clone();
        for (p, v) in [
            ("world.obstacles.0.at_m", json!([10.0, oy])),
            (
                "world.goals.0.at_m",
                json!([10.0 + gd * ga.cos(), 10.0 + gd * ga.sin()]),
            ),
            ("robot.start.x_m", json!(sx)),
            ("robot.start.y_m", json!(sy)),
            ("robot.start.heading_deg", json!(heading)),
            (
                "coordinator.head_on_gain_per_s",
                json!(pick(&mut rng, &[0.3, 0.5, 1.0, 2.0, 4.0, 8.0])),
            ),
            (
                "behaviors.1.speed_scale",
                json!(pick(&mut rng, &[0.5, 1.0, 1.5])),
            ),
            (
                "behaviors.0.hard_turns",
                json!(pick(&mut rng, &["cut", "whole"])),
            ),
        ] {
            s = with_param(&s, p, v)?;
        }
        s.gains.insert(
            "avoid_obstacle".into(),
            pick(&mut rng, &[1.0, 1.5, 2.0, 3.5]),
        );
        list.push(s);
    }
    let (mut goal, mut hit, mut clean_timeout, mut timeout_after_hit) = (0, 0, 0, 0);
    let mut loops = 0;
    for (i, r) in run_all(&list).into_iter().enumerate() {
        let r = r?;
        let s = &r.summary;
        match (s.end, s.collisions) {
            _ if analysis::is_loop_candidate(s) => {
                clean_timeout += 1;
                let at = list[i].world.obstacles[0].reference_point_m();
                let signal = |name| r.recording.signal(name).unwrap_or(&[]);
                let orbit = analysis::orbit(signal("x_m"), signal("y_m"), at)?;
                let looped = analysis::is_loop(s, &orbit);
                loops += usize::from(looped);
                println!(
                    "loop candidate {i}: {:.2} laps, {:.2}..{:.2} m from the obstacle{}",
                    orbit.laps,
                    orbit.nearest_m,
                    orbit.farthest_m,
                    if looped { ": a loop" } else { "" }
                );
            }
            (EndReason::GoalsReached, 0) => goal += 1,
            (EndReason::TimeLimit, _) => timeout_after_hit += 1,
            _ => hit += 1,
        }
    }
    println!(
        "{runs} narrow-ahead runs: {goal} reached the goal cleanly, {hit} touched the obstacle and \
         still reached it, {timeout_after_hit} got stuck against it, {clean_timeout} timed out \
         without touching it, of which {loops} loop round it"
    );
    Ok(())
}
