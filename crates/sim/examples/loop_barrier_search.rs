//! Looks for the loop of figure 3-14 in front of an obstacle the robot cannot slip past: a
//! circle (radius 0.5..2 m) or a wall-like bar (2..6 m wide, 0.2 m thick) across the line to
//! the goal, the goal close behind it. Runs `scenarios/goal_loop.toml` (narrow "ahead",
//! head-on on; collisions do not stop the run) with that obstacle and counts how the runs end;
//! every run that times out without touching anything (a loop) is printed with the number of
//! approach-retreat cycles (obstacle clearance falling below 1.5 m and rising back above
//! 2.5 m) and whether the clear-ahead robot in the same world reaches the goal cleanly.
//!
//! With `LOOP_BIG_POINT` set, the circles are point obstacles with that collision radius
//! (seen by the thesis's point-echo model rather than by ray casts); with `LOOP_VERBOSE`
//! set, every run with a contact is printed too.
//!
//! `cargo run --release -p braitenberg-sim --example loop_barrier_search -- [RUNS] [SEED]`
#![allow(clippy::print_stdout)]

mod common;

use braitenberg_sim::analysis;
use braitenberg_sim::batch::{RunOutput, run_all, with_param};
use braitenberg_sim::recording::EndReason;
use braitenberg_sim::rng::SimRng;
use braitenberg_sim::scenario::Scenario;
use braitenberg_sim::{Obstacle, SimError};
use serde_json::json;

/// Approach-retreat cycles: the obstacle clearance drops below `near` and climbs back above
/// `far`.
fn cycles(run: &RunOutput, near: f64, far: f64) -> usize {
    let c = run.recording.signal("obstacle_clearance_m").unwrap_or(&[]);
    let (mut n, mut close) = (0, false);
    for &d in c {
        if !close && d < near {
            close = true;
        } else if close && d > far {
            close = false;
            n += 1;
        }
    }
    n
}

/// The largest distance the robot ever gains back from the obstacle after having come within
/// 3 m of it: `max over t of (clearance(t) - min clearance before t)` \[m\].
fn rebound(run: &RunOutput) -> f64 {
    let c = run.recording.signal("obstacle_clearance_m").unwrap_or(&[]);
    let (mut low, mut best) = (f64::INFINITY, 0.0_f64);
    for &d in c {
        low = low.min(d);
        if low < 3.0 {
            best = best.max(d - low);
        }
    }
    best
}

fn pick<T: Copy>(rng: &mut SimRng, xs: &[T]) -> T {
    // Truncation is the point: a uniform index.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let i = (rng.next_f64() * xs.len() as f64) as usize;
    xs[i.min(xs.len() - 1)]
}

fn main() -> Result<(), SimError> {
    let mut args = std::env::args().skip(1);
    let runs: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(500);
    let seed: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1);
    let mut base = common::goal_loop_with_instant_steering()?;
    base.duration_s = 60.0;
    let mut rng = SimRng::seed_from_u64(seed);
    let u = |lo: f64, hi: f64, rng: &mut SimRng| lo + (hi - lo) * rng.next_f64();
    let mut list = Vec::with_capacity(runs);
    let mut labels = Vec::with_capacity(runs);
    for _ in 0..runs {
        let pick_kind = rng.next_f64();
        let circle = pick_kind < 0.33;
        let big_point = std::env::var_os("LOOP_BIG_POINT").is_some();
        // The obstacle's lower edge is `e` off the start-goal line (y = 10); it extends
        // `size` upwards; the goal is `gd` behind it at `f` of its extent.
        let (e, f, gd) = (
            u(-0.8, 0.8, &mut rng),
            u(0.0, 1.0, &mut rng),
            u(0.5, 3.0, &mut rng),
        );
        let tilt = u(-45.0, 45.0, &mut rng);
        let (size, obstacle, goal) = if circle {
            let r = u(0.5, 2.0, &mut rng);
            let c = [10.0, 10.0 + e + r];
            let gy = 10.0 + e + 2.0 * r * f;
            let gx = 10.0 + (r * r - (gy - c[1]).powi(2)).max(0.0).sqrt() + gd;
            let obstacle = if big_point {
                // The thesis's point model with a large body: each sonar sees it only when
                // its centre's bearing is inside the cone, at the distance to its surface.
                Obstacle::Point {
                    at_m: c,
                    collision_radius_m: r,
                }
            } else {
                Obstacle::Circle {
                    center_m: c,
                    radius_m: r,
                }
            };
            (r, obstacle, [gx, gy])
        } else if pick_kind > 0.67 {
            // A cup open towards the robot: `size` wide, 1..2.5 m deep, walls 0.2 m thick,
            // its centre `e` off the line; the goal `gd` behind its back.
            let (w, depth) = (u(2.0, 5.0, &mut rng), u(1.0, 2.5, &mut rng));
            let (y0, y1, xb) = (10.0 + e - w / 2.0, 10.0 + e + w / 2.0, 10.0);
            let xo = xb - depth;
            (
                w,
                Obstacle::Polygon {
                    points_m: vec![
                        [xo, y0],
                        [xb + 0.2, y0],
                        [xb + 0.2, y1],
                        [xo, y1],
                        [xo, y1 - 0.2],
                        [xb, y1 - 0.2],
                        [xb, y0 + 0.2],
                        [xo, y0 + 0.2],
                    ],
                },
                [xb + 0.2 + gd, 10.0 + e + (f - 0.5) * w * 0.5],
            )
        } else {
            // A bar `size` long, 0.2 m thick, hinged at its lower end and tilted by `tilt`
            // (positive: the upper end leans towards the robot).
            let w = u(2.0, 6.0, &mut rng);
            let (sn, cs) = tilt.to_radians().sin_cos();
            let p0 = [10.0, 10.0 + e];
            let p1 = [10.0 - sn * w, 10.0 + e + cs * w];
            let (tx, ty) = (cs * 0.2, sn * 0.2);
            let gy = 10.0 + e + cs * w * f;
            let gx = 10.0 - sn * w * f + 0.2 + gd;
            (
                w,
                Obstacle::Polygon {
                    points_m: vec![p0, [p0[0] + tx, p0[1] + ty], [p1[0] + tx, p1[1] + ty], p1],
                },
                [gx, gy],
            )
        };
        let kind = if circle {
            0
        } else if pick_kind > 0.67 {
            2
        } else {
            1
        };
        let k = pick(&mut rng, &[0.5, 1.0, 2.0, 4.0, 8.0]);
        let heading = u(-15.0, 15.0, &mut rng);
        let avoid = pick(&mut rng, &[1.0, 1.5, 2.0, 3.5]);
        let speed = pick(&mut rng, &[0.5, 1.0, 1.5]);
        let hard = if rng.next_f64() < 0.5 { "cut" } else { "whole" };
        // Start 3 m left of the line's obstacle crossing, up to 2 m off the line, facing
        // the goal's side of the obstacle within the heading spread.
        let sy = 10.0 + u(-2.0, 2.0, &mut rng);
        let heading = heading + (10.0 - sy).atan2(7.0).to_degrees();
        let mut s = base.clone();
        s.world.obstacles = vec![obstacle];
        for (p, v) in [
            ("world.goals.0.at_m", json!(goal)),
            ("robot.start.heading_deg", json!(heading)),
            ("coordinator.head_on_gain_per_s", json!(k)),
            ("behaviors.1.speed_scale", json!(speed)),
            ("behaviors.0.hard_turns", json!(hard)),
            ("robot.start.y_m", json!(sy)),
        ] {
            s = with_param(&s, p, v)?;
        }
        s.gains.insert("avoid_obstacle".into(), avoid);
        labels.push(format!(
            "{} size {size:.2} edge {e:.2} tilt {tilt:.0} goal {:.2},{:.2} head_on {k} heading {heading:.1} avoid gain {avoid} speed scale {speed} {hard} start y {sy:.2}",
            ["circle", "bar", "cup"][kind],
            goal[0],
            goal[1]
        ));
        list.push(s);
    }
    let clear: Vec<Scenario> = list
        .iter()
        .map(|s| with_param(s, "behaviors.1.variant", json!("clear_ahead")))
        .collect::<Result<_, _>>()?;
    // [kind][narrow outcome: goal clean, contact, loop] and clear-ahead clean goals among them.
    let mut table = [[[0_usize; 2]; 3]; 3];
    let (mut goal, mut hit, mut loops) = (0, 0, 0);
    let (mut most_cycles, mut cycled) = (0, 0);
    let mut rebounds = Vec::with_capacity(runs);
    for (i, (n, c)) in run_all(&list).into_iter().zip(run_all(&clear)).enumerate() {
        let (n, c) = (n?, c?);
        let (s, cs) = (&n.summary, &c.summary);
        let nc = cycles(&n, 1.5, 2.5);
        most_cycles = most_cycles.max(nc);
        if s.goals_reached == 0 {
            rebounds.push(rebound(&n));
        }
        cycled += usize::from(nc >= 1);
        let clear_ok = cs.end == EndReason::GoalsReached && cs.collisions == 0;
        let outcome = match (s.end, s.collisions) {
            (EndReason::GoalsReached, 0) => {
                goal += 1;
                0
            }
            _ if analysis::is_loop_candidate(s) => {
                loops += 1;
                println!(
                    "loop: {} | cycles {}, min clearance {:.2} | clear ahead {:?} at {:.1} s, {} contacts",
                    labels[i],
                    cycles(&n, 1.5, 2.5),
                    s.min_obstacle_clearance_m,
                    cs.end,
                    cs.duration_s,
                    cs.collisions
                );
                2
            }
            _ => {
                hit += 1;
                if std::env::var_os("LOOP_VERBOSE").is_some() {
                    println!(
                        "contact: {} | first at {:?} s, {:?}; clear ahead clean goal: {clear_ok}",
                        labels[i], s.first_collision_s, s.end
                    );
                }
                1
            }
        };
        let kind = ["circle", "bar", "cup"]
            .iter()
            .position(|k| labels[i].starts_with(k))
            .unwrap_or(0);
        table[kind][outcome][0] += 1;
        table[kind][outcome][1] += usize::from(clear_ok);
    }
    println!(
        "narrow runs that came within 1.5 m and retreated beyond 2.5 m at least once: {cycled}; \
         most such cycles in one run: {most_cycles}"
    );
    rebounds.sort_by(f64::total_cmp);
    if let (Some(&max), Some(&med)) = (rebounds.last(), rebounds.get(rebounds.len() / 2)) {
        println!(
            "runs without the goal: distance won back from the obstacle after coming within 3 m: median {med:.3} m, \
             99th percentile {:.3} m, max {max:.3} m",
            rebounds[rebounds.len() * 99 / 100]
        );
    }
    for (k, name) in ["circle", "bar", "cup"].iter().enumerate() {
        println!(
            "{name}: narrow goal {} (clear ahead clean in {}), contact {} ({}), loop {} ({})",
            table[k][0][0],
            table[k][0][1],
            table[k][1][0],
            table[k][1][1],
            table[k][2][0],
            table[k][2][1]
        );
    }
    println!(
        "{runs} narrow-ahead runs: {goal} reached the goal cleanly, {hit} touched something, \
         {loops} timed out without contact (loops)"
    );
    Ok(())
}
