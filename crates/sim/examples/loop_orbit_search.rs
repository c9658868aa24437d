//! Figure 3-14's loop with rate-limited steering: runs `scenarios/goal_loop.toml` (narrow
//! "ahead", head-on built into the adder, collisions not ending the run) over avoid output
//! sets, steering-rate limits, avoid gains, head-on gains and placements of the obstacle and
//! the goal, counts how the runs end, and runs every loop again with the clear "ahead".
//!
//! A loop is a run that reaches the time limit without touching the obstacle and without
//! reaching the goal (`analysis::is_loop_candidate`). For each one the example prints how far
//! round the obstacle the robot went, how far from it it got in the second half of the run,
//! and how often the avoid behaviour switched on or off per second (`analysis::orbit`,
//! `analysis::switches_per_s`).
//!
//! `cargo run --release -p braitenberg-sim --example loop_orbit_search -- [grid] [dt_s]`,
//! where `grid` is `wide` (the default: every combination, 3240 runs) or
//! `placements` (five looping settings over 32 placements each), and `dt_s` replaces the
//! scenario's step (0.01 s) to check that the loops are not an artefact of the step.
#![allow(clippy::print_stdout)]

use std::collections::BTreeMap;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
use std::path::PathBuf;

use braitenberg_fuzzy::thesis;
use braitenberg_sim::analysis;
use braitenberg_sim::batch::{RunOutput, run_all, with_param};
use braitenberg_sim::recording::EndReason;
use braitenberg_sim::scenario::Scenario;
use serde_json::{Value, json};

/// The avoid behaviour's steer output sets: universe half-width, hard-turn peak and
/// turn peak \[rad\] (triangles; "ahead" spans `-turn..turn`).
#[derive(Clone, Copy)]
struct Steer {
    name: &'static str,
    half: f64,
    hard: f64,
    turn: f64,
}

const CUT: Steer = Steer {
    name: "cut",
    half: FRAC_PI_2,
    hard: FRAC_PI_2,
    turn: FRAC_PI_4,
};
const WHOLE: Steer = Steer {
    name: "whole",
    half: 3.0 * FRAC_PI_4,
    hard: FRAC_PI_2,
    turn: FRAC_PI_4,
};
const WIDE: Steer = Steer {
    name: "wide",
    half: PI,
    hard: 0.9 * PI,
    turn: FRAC_PI_2,
};

/// Table 3-1 with `steer`'s output sets.
fn avoid_system(steer: Steer) -> Value {
    let sys = thesis::obstacle_avoidance::<f64>().expect("thesis system is valid");
    let mut v = serde_json::to_value(&sys).expect("a system serialises");
    v["outputs"][0]["universe"] = json!({"min": -steer.half, "max": steer.half});
    let (hard, turn) = (steer.hard, steer.turn);
    let w = hard - turn;
    let shapes = [
        [-hard - w, -hard, -hard + w],
        [-2.0 * turn, -turn, 0.0],
        [-turn, 0.0, turn],
        [0.0, turn, 2.0 * turn],
        [hard - w, hard, hard + w],
    ];
    let terms = v["outputs"][0]["terms"]
        .as_array_mut()
        .expect("steer has terms");
    for (t, [l, p, r]) in terms.iter_mut().zip(shapes) {
        let name = t["name"].clone();
        *t = json!({"name": name, "type": "triangle", "left": l, "peak": p, "right": r});
    }
    v
}

/// Table 5-1's robot with its steering motors limited to `rate` \[rad/s\] (0: instant).
fn drive(rate: f64) -> Value {
    if rate > 0.0 {
        json!({"kind": "four_wheel_steer", "max_steer_rate_radps": rate})
    } else {
        json!({"kind": "four_wheel_steer"})
    }
}

/// One setting of the search.
#[derive(Clone, Copy)]
struct Setting {
    steer: Steer,
    rate: f64,
    avoid_gain: f64,
    head_on: f64,
}

impl Setting {
    fn label(self) -> String {
        format!(
            "{} steer sets, steer rate {} rad/s, avoid gain {}, head-on {} /s",
            self.steer.name, self.rate, self.avoid_gain, self.head_on
        )
    }

    fn scenario(self, base: &Scenario, obstacle_y: f64, goal_x: f64) -> Scenario {
        let mut s = base.clone();
        for (path, value) in [
            ("behaviors.0.system", avoid_system(self.steer)),
            ("coordinator.head_on_gain_per_s", json!(self.head_on)),
            ("world.obstacles.0.at_m", json!([10.0, obstacle_y])),
            ("world.goals.0.at_m", json!([goal_x, 10.0])),
            ("robot.drive", drive(self.rate)),
        ] {
            s = with_param(&s, path, value).expect("the search edits valid paths");
        }
        s.gains.insert("avoid_obstacle".into(), self.avoid_gain);
        s
    }
}

/// Laps round `(ox, oy)`, the farthest distance from it in the second half \[m\], and the
/// avoid behaviour's on/off switches per second.
fn loop_shape(r: &RunOutput, ox: f64, oy: f64) -> (f64, f64, f64) {
    let signal = |n: &str| r.recording.signal(n).expect("recorded");
    let o = analysis::orbit(signal("x_m"), signal("y_m"), [ox, oy]).expect("a run has samples");
    let switches =
        analysis::switches_per_s(signal("raw.avoid_obstacle.steer_rad"), r.summary.duration_s)
            .expect("a run lasts");
    (o.laps, o.farthest_m, switches)
}

fn main() {
    let grid = std::env::args().nth(1).unwrap_or_else(|| "wide".into());
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/goal_loop.toml");
    let mut base = Scenario::load(path).expect("goal_loop.toml loads");
    base.stop_on_collision = false;
    if let Some(dt) = std::env::args().nth(2).and_then(|a| a.parse().ok()) {
        base.dt_s = dt;
    }
    let mut settings = Vec::new();
    let placements: Vec<(f64, f64)> = if grid == "placements" {
        for (steer, rate, avoid_gain, head_on) in [
            (CUT, 2.0, 5.0, 0.5),
            (CUT, 2.0, 7.0, 0.5),
            (CUT, 1.0, 7.0, 1.0),
            (WIDE, 2.0, 3.5, 0.5),
            (WIDE, 2.0, 3.5, 1.0),
        ] {
            settings.push(Setting {
                steer,
                rate,
                avoid_gain,
                head_on,
            });
        }
        [9.6, 9.7, 9.8, 9.9, 10.1, 10.2, 10.3, 10.4]
            .into_iter()
            .flat_map(|oy| [10.8, 11.0, 11.5, 12.0].map(|gx| (oy, gx)))
            .collect()
    } else {
        for steer in [CUT, WHOLE, WIDE] {
            for rate in [0.0, 0.5, 1.0, 2.0, 4.0, 8.0] {
                for avoid_gain in [1.0, 2.0, 3.5, 5.0, 7.0] {
                    for head_on in [0.5, 1.0, 2.0] {
                        settings.push(Setting {
                            steer,
                            rate,
                            avoid_gain,
                            head_on,
                        });
                    }
                }
            }
        }
        [9.9, 10.1, 10.2, 10.4]
            .into_iter()
            .flat_map(|oy| [11.0, 12.0, 14.0].map(|gx| (oy, gx)))
            .collect()
    };
    let mut list = Vec::new();
    let mut keys = Vec::new();
    for &setting in &settings {
        for &(oy, gx) in &placements {
            list.push(setting.scenario(&base, oy, gx));
            keys.push((setting, oy, gx));
        }
    }
    let mut ends = [0usize; 4];
    let mut loops = Vec::new();
    let mut per_setting: BTreeMap<String, usize> = BTreeMap::new();
    for (r, &(setting, oy, gx)) in run_all(&list).into_iter().zip(&keys) {
        let r = r.expect("every scenario of the search is valid");
        let s = &r.summary;
        let k = match (s.end, s.collisions) {
            _ if analysis::is_loop_candidate(s) => 1,
            (EndReason::GoalsReached, 0) => 0,
            (EndReason::TimeLimit, _) => 2,
            _ => 3,
        };
        ends[k] += 1;
        if k == 1 {
            *per_setting.entry(setting.label()).or_default() += 1;
            let shape = loop_shape(&r, 10.0, oy);
            loops.push((setting, oy, gx, shape));
        }
    }
    let clear: Vec<Scenario> = loops
        .iter()
        .map(|&(setting, oy, gx, _)| {
            let s = setting.scenario(&base, oy, gx);
            with_param(&s, "behaviors.1.variant", json!("clear_ahead")).expect("valid path")
        })
        .collect();
    let mut clear_ok = 0;
    for (&(setting, oy, gx, (laps, far, switches)), r) in loops.iter().zip(run_all(&clear)) {
        let c = r.expect("valid").summary;
        let ok = c.end == EndReason::GoalsReached && c.collisions == 0;
        clear_ok += usize::from(ok);
        println!(
            "loop: {}, obstacle y {oy}, goal x {gx}: {laps:+.2} laps round the obstacle, at most \
             {far:.2} m from it in the 2nd half, avoid switching {switches:.0} /s; clear ahead: \
             {:?} at {:.2} s, {} collisions",
            setting.label(),
            c.end,
            c.duration_s,
            c.collisions
        );
    }
    for (label, n) in &per_setting {
        println!("{label}: {n} of {} placements loop", placements.len());
    }
    println!(
        "{} narrow runs: {} reach the goal cleanly, {} loop, {} stay against the obstacle, {} \
         touch it and still reach the goal; the clear ahead reaches the goal cleanly in {clear_ok} \
         of the {} loops",
        list.len(),
        ends[0],
        ends[1],
        ends[2],
        ends[3],
        loops.len()
    );
}
