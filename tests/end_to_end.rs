//! The thesis's results, reproduced as tests with numbers (scenario files in `scenarios/`).
//!
//! World geometry (the thesis gives none): a 20 m x 20 m arena with four walls, lower-left
//! corner at the origin, and one point obstacle, as in section 5.1.5. Each test prints the
//! numbers it measured (`cargo test -p braitenberg-e2e -- --nocapture`).
#![allow(clippy::print_stderr, clippy::float_cmp, missing_docs)]

use std::path::PathBuf;

use braitenberg_sim::analysis::{self, Orbit};
use braitenberg_sim::batch::{self, RunOutput};
use braitenberg_sim::recording::EndReason;
use braitenberg_sim::scenario::Scenario;
use braitenberg_sim::{Obstacle, SimError};

fn scenario_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("scenarios")
        .join(format!("{name}.toml"))
}

fn load(name: &str) -> Scenario {
    Scenario::load(scenario_path(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn ok(runs: Vec<Result<RunOutput, SimError>>) -> Vec<RunOutput> {
    runs.into_iter().map(Result::unwrap).collect()
}

fn signal<'a>(run: &'a RunOutput, name: &str) -> &'a [f64] {
    run.recording
        .signal(name)
        .unwrap_or_else(|| panic!("no signal {name}"))
}

fn mean(xs: &[f64]) -> f64 {
    xs.iter().sum::<f64>() / xs.len() as f64
}

#[test]
fn workspace_links_all_crates() {
    let p = braitenberg_robot::Posture::new(1.0, 2.0, 0.0);
    assert!((p.x_m - 1.0).abs() < 1e-12);
}

/// Item 1 — Figure 2-17: avoid-obstacle gain 0, 2, 3.5. Gain 0 drives into the obstacle; the
/// minimum clearance grows with the gain. Checked for three obstacle offsets.
#[test]
fn fig_2_17_avoid_gain_grows_clearance() {
    let base = load("avoid_gain");
    for offset_m in [10.1, 10.3, 9.8] {
        let mut s = base.clone();
        s.world.obstacles = vec![Obstacle::point([10.0, offset_m])];
        let runs = ok(batch::sweep(&s, "gains.avoid_obstacle", &[0.0, 2.0, 3.5]).unwrap());
        let clear: Vec<f64> = runs
            .iter()
            .map(|r| r.summary.min_obstacle_clearance_m)
            .collect();
        eprintln!(
            "fig 2-17, obstacle y = {offset_m}: min clearance {clear:.3?}, collisions {:?}, ends {:?}",
            runs.iter()
                .map(|r| r.summary.collisions)
                .collect::<Vec<_>>(),
            runs.iter().map(|r| r.summary.end).collect::<Vec<_>>()
        );
        assert_eq!(runs[0].summary.end, EndReason::Collision);
        assert_eq!(clear[0], 0.0);
        assert!(clear[1] > 0.5, "gain 2 keeps clear: {}", clear[1]);
        assert!(clear[2] > clear[1], "3.5 clears more than 2: {clear:?}");
        for r in &runs[1..] {
            assert_eq!(r.summary.collisions, 0);
            assert_eq!(r.summary.end, EndReason::GoalsReached);
        }
    }
}

/// Item 2 — Figure 3-13: fuzzy avoid + fuzzy move-to-goal reach the goal round the obstacle, for
/// obstacles up to 0.4 m either side of the straight line.
#[test]
fn fig_3_13_avoid_and_move_to_goal_reach_the_goal() {
    let base = load("goal_around_obstacle");
    let offsets = [9.6, 9.8, 9.9, 10.1, 10.2, 10.4];
    let runs = ok(batch::sweep(&base, "world.obstacles.0.at_m.1", &offsets).unwrap());
    for (y, r) in offsets.iter().zip(&runs) {
        let s = &r.summary;
        eprintln!(
            "fig 3-13, obstacle y = {y}: goal at {:?} s, min clearance {:.3} m, {} collisions",
            s.first_goal_s, s.min_obstacle_clearance_m, s.collisions
        );
        assert_eq!(s.end, EndReason::GoalsReached);
        assert_eq!(s.collisions, 0);
        assert!(s.min_obstacle_clearance_m > 0.1);
        assert!(s.first_goal_s.unwrap() < 30.0);
    }
}

/// How `run` went round the point obstacle at `(ox, oy)` (laps, distance band in the second
/// half).
fn orbit(run: &RunOutput, ox: f64, oy: f64) -> Orbit {
    analysis::orbit(signal(run, "x_m"), signal(run, "y_m"), [ox, oy]).unwrap()
}

/// How often per second the avoid behaviour switched between silent and steering.
fn avoid_switches_per_s(run: &RunOutput) -> f64 {
    analysis::switches_per_s(
        signal(run, "raw.avoid_obstacle.steer_rad"),
        run.summary.duration_s,
    )
    .unwrap()
}

/// The placements of figure 3-14's test: the point obstacle 0.1..0.4 m to either side of the
/// start-goal line, the goal 0.8 or 1 m behind it.
fn loop_placements() -> Vec<(f64, f64)> {
    [10.8, 11.0]
        .into_iter()
        .flat_map(|gx| [9.6, 9.7, 9.8, 9.9, 10.1, 10.2, 10.3, 10.4].map(|oy| (gx, oy)))
        .collect()
}

/// The thesis's idealised controller and robot: no command filter, no body ramp, table 5-1's
/// chassis without motor limits (a steering-rate override in the scenario stays).
fn idealised(s: &mut Scenario) {
    if let braitenberg_sim::scenario::DriveSpec::FourWheelSteer { actuators, .. } =
        &mut s.robot.drive
    {
        *actuators = braitenberg_sim::scenario::Actuators::IDEAL;
    }
    s.command_filter = braitenberg_sim::CommandFilter::OFF;
}

fn placed(base: &Scenario, gx: f64, oy: f64) -> Scenario {
    let mut s = base.clone();
    s.world.goals[0].at_m = [gx, 10.0];
    s.world.obstacles = vec![Obstacle::point([10.0, oy])];
    s
}

/// Item 3 — Figures 3-14 and 3-16: avoid + move-to-goal + head-on round a point obstacle with
/// the goal close behind it (`scenarios/goal_loop.toml`: steering motors of 2 rad/s, avoid
/// gain 7, head-on 0.5 /s). With the narrow "ahead" the robot gets into the loop "detect
/// obstacle - move away from obstacle - move to the goal - detect obstacle" and "cannot move
/// away from the obstacle": in each of 16 placements it reaches the time limit (120 s)
/// without touching the obstacle and without reaching the goal, stays 1.5..4 m from the
/// obstacle through the second half of the run, goes a third of a lap or more round it, and
/// its avoid behaviour switches on and off more than 10 times a second (measured: 0.65..0.85
/// laps, 2.7..3.4 m, about 94 switches a second: the robot is held at the edge of its
/// +-46 degree sonar cover). With the clear "ahead" it reaches the goal without a collision in
/// every placement (13.2..13.9 s).
///
/// That loop is the idealised controller's: it passes on a command that flips every tick (the
/// steer reverses at about the tick rate), so the test runs with the command filter off and
/// the idealised actuators. [`fig_3_14_on_the_physical_drive_the_loop_is_gone`] runs the
/// scenario as it is, on the physical defaults.
#[test]
fn fig_3_14_3_16_narrow_ahead_loops_clear_ahead_reaches() {
    let mut base = load("goal_loop");
    idealised(&mut base);
    for (gx, oy) in loop_placements() {
        let s = placed(&base, gx, oy);
        let runs = ok(batch::run_all(&[
            s.clone(),
            batch::with_param(&s, "behaviors.1.variant", serde_json::json!("clear_ahead")).unwrap(),
        ]));
        let (narrow, clear) = (&runs[0], &runs[1]);
        let o = orbit(narrow, 10.0, oy);
        let (laps, far) = (o.laps, o.farthest_m);
        let switches = avoid_switches_per_s(narrow);
        let n = &narrow.summary;
        eprintln!(
            "fig 3-14/3-16, goal x {gx}, obstacle y {oy}: narrow {:?} at {:.0} s, {} collisions, \
             {laps:+.2} laps round the obstacle, {:.2}..{far:.2} m from it in the second half \
             (min clearance {:.2} m), avoid switching {switches:.0} /s; clear ahead {:?} at \
             {:.2} s, {} collisions",
            n.end,
            n.duration_s,
            n.collisions,
            o.nearest_m,
            n.min_obstacle_clearance_m,
            clear.summary.end,
            clear.summary.duration_s,
            clear.summary.collisions,
        );
        assert_eq!(n.end, EndReason::TimeLimit, "goal x {gx}, obstacle y {oy}");
        assert!(
            analysis::is_loop(n, &o),
            "goal x {gx}, obstacle y {oy}: no loop: {n:?}, {o:?}"
        );
        assert!(n.min_obstacle_clearance_m > 1.5, "{n:?}");
        // Mirrored placements loop the other way round.
        assert_eq!(laps > 0.0, oy > 10.0, "{laps} laps");
        assert!(switches > 10.0, "{switches} switches a second");
        // The loop is tick chatter: the commanded steer reverses on most ticks.
        let tick_rate = 1.0 / s.dt_s;
        assert!(
            n.steer_reversals_per_s > 0.5 * tick_rate,
            "{} reversals a second at {tick_rate} ticks a second",
            n.steer_reversals_per_s
        );
        assert_eq!(clear.summary.end, EndReason::GoalsReached);
        assert_eq!(clear.summary.collisions, 0);
    }
}

/// Figure 3-14 on the physical defaults (`scenarios/goal_loop.toml` as it is: the command
/// filter of 0.1 s, the 1 m/s² ramp, 10 N m motors, its 2 rad/s steering): the narrow-ahead
/// robot no longer loops. In no placement does it reach the time limit: where the obstacle is
/// 0.2 m or more off the line it goes round and reaches the goal, and where it is 0.1 m off it
/// drives into it (the thesis's narrow "ahead" with a cone that loses the obstacle); the commanded steer reverses a few times a second, not at the tick
/// rate; the peak wheel torque stays within the motors' 10 N m; and halving and quartering
/// the tick gives the same outcome, its time within 3 % and reversal rates within 10 %.
#[test]
fn fig_3_14_on_the_physical_drive_the_loop_is_gone() {
    let base = load("goal_loop");
    let mut reached = 0;
    let mut hit = 0;
    for (gx, oy) in loop_placements() {
        let s = placed(&base, gx, oy);
        let runs = ok(batch::run_all(&[0.01, 0.005, 0.0025].map(|dt| {
            let mut r = s.clone();
            r.dt_s = dt;
            r
        })));
        let m: Vec<_> = runs.iter().map(|r| &r.summary).collect();
        eprintln!(
            "fig 3-14 physical, goal x {gx}, obstacle y {oy}: {:?} at {:.2} s, {} collisions, \
             peak {:.2} N m, steer reversals {:.2} {:.2} {:.2} /s, wheel reversals {:.2} /s",
            m[0].end,
            m[0].duration_s,
            m[0].collisions,
            m[0].peak_wheel_torque_nm,
            m[0].steer_reversals_per_s,
            m[1].steer_reversals_per_s,
            m[2].steer_reversals_per_s,
            m[0].wheel_reversals_per_s,
        );
        match m[0].end {
            EndReason::GoalsReached => reached += 1,
            EndReason::Collision => hit += 1,
            other => panic!("goal x {gx}, obstacle y {oy}: {other:?} (a loop)"),
        }
        let (t0, r0) = (m[0].duration_s, m[0].steer_reversals_per_s);
        for x in &m {
            assert_eq!(
                (x.end, x.collisions),
                (m[0].end, m[0].collisions),
                "goal x {gx}, obstacle y {oy}: the outcome depends on dt"
            );
            assert!(x.peak_wheel_torque_nm < 10.0, "{}", x.peak_wheel_torque_nm);
            assert!(x.steer_reversals_per_s < 5.0, "{}", x.steer_reversals_per_s);
            assert_eq!(x.wheel_reversals_per_s, 0.0);
            assert!(
                (x.duration_s - t0).abs() < 0.03 * t0,
                "end {} s vs {t0} s",
                x.duration_s
            );
            assert!(
                (x.steer_reversals_per_s - r0).abs() <= 0.1 * r0,
                "reversals {} vs {r0}",
                x.steer_reversals_per_s
            );
        }
    }
    eprintln!(
        "fig 3-14 physical: of 16 placements {reached} reach the goal, {hit} hit the obstacle"
    );
    assert_eq!((reached, hit), (12, 4));
}

/// Figure 3-14's loop needs steering motors that take time to turn the wheels. With table
/// 5-1's instant steering (everything else as in the test above) no narrow-ahead run loops:
/// the robot drives into the obstacle or reaches the goal. Earlier searches with instant
/// steering found no loop either (`--example loop_search -- 3000 1`: 3000 runs over obstacle
/// offsets, goals 0.8..6 m behind, starts, head-on gains 0.3..8 /s, avoid gains 1..3.5 and goal
/// speed scales: 1950 reach the goal cleanly, 480 touch the obstacle and still reach it, 533
/// stay stuck against it, 37 time out without touching it, none of them circling it (at most
/// 0.33 of a lap within 4 m of it; two drift off 11-13 m after 0.4 of a lap), 0 loop;
/// `--example loop_barrier_search -- 1200 6` and `-- 1200 7`: 2400 runs round circles, bars and cups, 0 loops). With a steering-rate limit of 0.5..8
/// rad/s and an avoid behaviour that overrides move to goal the loop appears, and persists
/// as the step shrinks (`--example loop_orbit_search -- placements [dt]`: 80, 80 and 82 of
/// 160 runs loop at dt = 10, 5 and 2.5 ms), so it belongs to the model, not to the step.
#[test]
fn fig_3_14_the_loop_needs_steering_motors_that_take_time() {
    let mut base = load("goal_loop");
    base.robot.drive = braitenberg_sim::scenario::DriveSpec::default();
    idealised(&mut base);
    base.stop_on_collision = false;
    let list: Vec<Scenario> = loop_placements()
        .into_iter()
        .map(|(gx, oy)| placed(&base, gx, oy))
        .collect();
    let runs = ok(batch::run_all(&list));
    let loops = runs
        .iter()
        .filter(|r| analysis::is_loop_candidate(&r.summary))
        .count();
    let hit = runs.iter().filter(|r| r.summary.collisions > 0).count();
    eprintln!(
        "fig 3-14 with instant steering: of {} narrow runs {loops} loop, {hit} touch the obstacle",
        runs.len()
    );
    assert_eq!(loops, 0);
    assert!(hit > 0);
}

/// Fraction of the run 0.2..1.5 m from a wall.
fn in_wall_band(r: &RunOutput) -> f64 {
    let wall = signal(r, "wall_clearance_m");
    wall.iter().filter(|&&d| (0.2..=1.5).contains(&d)).count() as f64 / wall.len() as f64
}

/// Item 4 — Figure 3-19: wall following + wander + head-on at constant speed follows the walls.
/// Over six wander seeds the wall clearance stays within 0.2..1.5 m for at least 90 % of the
/// run in every seed, without touching a wall, and the robot travels round at least two
/// corners (more than 45 m in 120 s). This is table 3-3 with its hard turns whole
/// (`hard_turns = "whole"`, the default for wall following): with the fuzzy crate's cut
/// steer universe (`"cut"`) the robot scrapes along the wall ahead at some corners (left wall
/// "far", wall ahead: keep, go-left and a half hard-right cancel), which the second half of
/// the test shows.
#[test]
fn fig_3_19_wall_following_keeps_to_the_walls() {
    let base = load("wall_following");
    let seeds = [0, 1, 2, 3, 4, 5];
    let runs = ok(batch::seeds(&base, &seeds));
    for r in &runs {
        let in_band = in_wall_band(r);
        eprintln!(
            "fig 3-19, {}: {:.1} % of ticks 0.2..1.5 m from a wall, mean {:.2} m, {:.1} m travelled, {} wall contacts",
            r.name,
            100.0 * in_band,
            r.summary.mean_wall_clearance_m,
            r.summary.distance_m,
            r.summary.collisions
        );
        assert!(in_band >= 0.9, "{}: in band {in_band}", r.name);
        assert_eq!(r.summary.collisions, 0, "{}", r.name);
        assert!(r.summary.distance_m > 45.0, "{}", r.name);
    }
    let cut = batch::with_param(&base, "behaviors.0.hard_turns", serde_json::json!("cut")).unwrap();
    let cut_runs = ok(batch::seeds(&cut, &seeds));
    let contacts: Vec<usize> = cut_runs.iter().map(|r| r.summary.collisions).collect();
    let bands: Vec<f64> = cut_runs.iter().map(|r| 100.0 * in_wall_band(r)).collect();
    eprintln!("fig 3-19, cut hard turns: wall contacts {contacts:?}, in band {bands:.1?} %");
    assert!(
        contacts.iter().filter(|&&c| c > 0).count() >= 3,
        "{contacts:?}"
    );
}

/// Item 5 — Figure 5-8: wall gain 0 to 2.5 in 5 runs; the time spent following the wall (within
/// 1 m of it) rises with the gain.
#[test]
fn fig_5_8_wall_gain_raises_time_at_the_wall() {
    let base = load("wall_gain");
    let gains = [0.0, 0.625, 1.25, 1.875, 2.5];
    let runs = ok(batch::sweep(&base, "gains.wall_following", &gains).unwrap());
    let times: Vec<f64> = runs
        .iter()
        .map(|r| {
            let wall = signal(r, "wall_clearance_m");
            wall.iter().filter(|&&d| d < 1.0).count() as f64 * base.dt_s
        })
        .collect();
    eprintln!(
        "fig 5-8: gains {gains:?} -> time within 1 m of the wall {times:.2?} s, goal at {:?}",
        runs.iter()
            .map(|r| r.summary.first_goal_s)
            .collect::<Vec<_>>()
    );
    for w in times.windows(2) {
        assert!(w[1] > w[0], "{times:?}");
    }
    for r in &runs {
        assert_eq!(r.summary.end, EndReason::GoalsReached);
    }
}

/// Item 6 — Figures 5-9, 5-10: wander gain 0.4 takes the robot further from the walls than 0.2
/// (mean wall distance), averaged over ten seeds and in at least eight of them: about 0.72 m
/// at 0.2 against 1.43 m at 0.4, wander steering over the whole +-pi/2 (see the scenario).
#[test]
fn fig_5_9_5_10_wander_gain_leaves_the_walls() {
    let base = load("wander_gain");
    let seeds = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9];
    let mut low = base.clone();
    low.gains.insert("wander".into(), 0.2);
    let mut high = base;
    high.gains.insert("wander".into(), 0.4);
    let lo = ok(batch::seeds(&low, &seeds));
    let hi = ok(batch::seeds(&high, &seeds));
    let m_lo: Vec<f64> = lo.iter().map(|r| r.summary.mean_wall_clearance_m).collect();
    let m_hi: Vec<f64> = hi.iter().map(|r| r.summary.mean_wall_clearance_m).collect();
    let wins = m_lo.iter().zip(&m_hi).filter(|(a, b)| b > a).count();
    eprintln!(
        "fig 5-9/5-10: mean wall distance, wander 0.2: {m_lo:.2?} (mean {:.2}); 0.4: {m_hi:.2?} (mean {:.2}); 0.4 further in {wins}/10 seeds",
        mean(&m_lo),
        mean(&m_hi)
    );
    assert!(mean(&m_hi) > mean(&m_lo) + 0.3);
    assert!(wins >= 8, "{wins}");
}

/// Item 7 — Section 5.4.2: an obstacle outside the -46..+46 degree cover is hit from the side; the
/// wide ring (-90..+90 degrees) avoids it. Three obstacle positions along the path.
#[test]
fn sec_5_4_2_blind_spot_and_wider_ring() {
    let base = load("blind_spot");
    for dx in [-0.2, 0.0, 0.2] {
        let mut s = base.clone();
        s.world.obstacles = vec![Obstacle::point([7.0 + dx, 10.7 + 1.3 * dx])];
        let narrow = batch::run_scenario(&s).unwrap();
        let mut wide = s.clone();
        wide.sensors.obstacle = serde_json::from_value(serde_json::json!("wide_front")).unwrap();
        let wide = batch::run_scenario(&wide).unwrap();
        let bearing = signal(&narrow, "heading_rad")[0];
        eprintln!(
            "5.4.2, obstacle shift {dx}: thesis ring {:?} after {:.2} s (heading {bearing}); wide ring {:?}, min clearance {:.3} m",
            narrow.summary.end,
            narrow.summary.duration_s,
            wide.summary.end,
            wide.summary.min_obstacle_clearance_m
        );
        assert_eq!(narrow.summary.end, EndReason::Collision);
        // Hit from the side: the contact is more than 46 degrees off the body axis.
        let ev = narrow.recording.events()[0];
        if let braitenberg_sim::EventKind::Collision { at_m, robot_m, .. } = ev.kind {
            let off = (at_m[1] - robot_m[1]).atan2(at_m[0] - robot_m[0]);
            eprintln!("   contact bearing {:.1} deg", off.to_degrees());
            assert!(off.to_degrees().abs() > 46.0);
        } else {
            panic!("first event is not a collision");
        }
        assert_eq!(wide.summary.end, EndReason::GoalsReached);
        assert_eq!(wide.summary.collisions, 0);
    }
}

/// Item 8 — Section 5.4.3: the emotion run, 150 s. The thesis: Hunger activated 7 times, the goal
/// reached every time, one hit of the obstacle. Here (six seeds): Hunger activates 6 or 7
/// times, every activation but possibly the last (cut by the time limit) ends at the goal,
/// at most one collision.
#[test]
fn sec_5_4_3_emotion_run() {
    let base = load("emotions");
    let runs = ok(batch::seeds(&base, &[0, 1, 2, 3, 4, 5]));
    for r in &runs {
        let s = &r.summary;
        let hunger = s.emotion_activations["hunger"];
        eprintln!(
            "5.4.3, {}: hunger activated {hunger} times, goal reached {} times, {} collisions, {:.1} m",
            r.name, s.goals_reached, s.collisions, s.distance_m
        );
        assert!((6..=7).contains(&hunger), "{hunger}");
        assert!(s.goals_reached + 1 >= hunger && s.goals_reached <= hunger);
        assert!(s.collisions <= 1);
        assert_eq!(s.duration_s, 150.0);
    }
}

/// Determinism: the same scenario and seed give bit-identical recordings on any thread and
/// in a batch of 1 or 2 threads.
#[test]
fn recordings_are_bit_identical_across_threads() {
    let mut s = load("emotions");
    s.duration_s = 30.0;
    let here = batch::run_scenario(&s).unwrap();
    let s2 = s.clone();
    let there = std::thread::spawn(move || batch::run_scenario(&s2).unwrap())
        .join()
        .unwrap();
    assert!(here.recording.bit_identical(&there.recording));
    let list = vec![s.clone(), load("wall_following"), s];
    let one = ok(batch::run_all_on(1, &list).unwrap());
    let two = ok(batch::run_all_on(2, &list).unwrap());
    for (a, b) in one.iter().zip(&two) {
        assert!(a.recording.bit_identical(&b.recording), "{}", a.name);
    }
    assert!(one[0].recording.bit_identical(&here.recording));
}

/// Every scenario file loads and builds.
#[test]
fn every_scenario_file_builds() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            Scenario::load(&path)
                .and_then(|s| s.validate())
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            n += 1;
        }
    }
    assert!(n >= 8, "{n}");
}

/// The text of `scenarios/<name>.toml`, after checking that it writes out every key of `spec`
/// (a spec serialized, as `key = ` at the start of a line).
fn assert_spells_out(name: &str, spec: &serde_json::Value) -> String {
    let text = std::fs::read_to_string(scenario_path(name)).unwrap();
    for key in spec.as_object().unwrap().keys() {
        assert!(
            text.contains(&format!("\n{key} = ")),
            "{name}.toml lacks {key}"
        );
    }
    text
}

fn field_of(e: &SimError) -> String {
    match e {
        SimError::InvalidField { field, .. } => field.clone(),
        other => format!("{other}"),
    }
}

/// Validation names the field; nothing half-built runs.
#[test]
fn bad_scenarios_are_refused_naming_the_field() {
    let base = load("avoid_gain");
    let toml_text = std::fs::read_to_string(scenario_path("avoid_gain")).unwrap();
    let parse = |t: &str| Scenario::from_str(t, braitenberg_sim::TextFormat::Toml);

    let mut s = base.clone();
    s.gains.insert("wall_folowing".into(), 1.0);
    assert_eq!(field_of(&s.build().unwrap_err()), "gains.wall_folowing");

    let mut s = base.clone();
    s.dt_s = 0.0;
    assert_eq!(field_of(&s.build().unwrap_err()), "dt_s");

    let mut s = base.clone();
    s.robot.start.x_m = 10.0;
    s.robot.start.y_m = 10.1;
    assert!(matches!(
        s.build().unwrap_err(),
        SimError::StartInCollision { .. }
    ));

    let nan = toml_text.replace("duration_s = 40.0", "duration_s = nan");
    assert_ne!(nan, toml_text);
    assert_eq!(field_of(&parse(&nan).unwrap_err()), "duration_s");
    let nan_deep = toml_text.replace("at_m = [10.0, 10.1]", "at_m = [10.0, nan]");
    assert_ne!(nan_deep, toml_text);
    assert_eq!(
        field_of(&parse(&nan_deep).unwrap_err()),
        "world.obstacles[0].at_m[1]"
    );

    let ring = r#"
name = "r"
[world]
arena = { width_m = 20.0, height_m = 20.0 }
[robot]
start = { x_m = 3.0, y_m = 3.0 }
[sensors]
obstacle = { sonars = [{ name = "a", beam_width_rad = 0.2, max_range_m = -1.0 }] }
[[behaviors]]
type = "wander"
"#;
    assert_eq!(
        field_of(&parse(ring).unwrap().build().unwrap_err()),
        "sensors.obstacle.sonars[0].max_range_m"
    );

    let unknown = "name = \"u\"\n[world]\n[[behaviors]]\ntype = \"teleport\"\n";
    assert_eq!(field_of(&parse(unknown).unwrap_err()), "behaviors[0].type");

    let avoid_on_wide_wall_ring = r#"
[world]
arena = { width_m = 20.0, height_m = 20.0 }
[robot]
start = { x_m = 3.0, y_m = 3.0 }
[sensors]
obstacle = "none"
[[behaviors]]
type = "avoid_obstacle"
"#;
    let e = parse(avoid_on_wide_wall_ring).unwrap().build().unwrap_err();
    assert!(field_of(&e).starts_with("behaviors[0]."), "{e}");
}

/// The physical defaults in every thesis scenario (issue "braitenberg-control"): the peak
/// wheel torque stays within the motors' 10 N m (the idealised drive: 93-160 N m at 10 ms,
/// doubling as the tick halves), the commanded steer reverses far below the tick rate (at
/// most 2 a second against 100-400 ticks a second), the wheels never reverse, and the run does
/// not depend on the tick: at 10, 5 and 2.5 ms the same end, collisions and goals, the end
/// within 3 % (2.5 % of a 120 s limit is under a tick's drift), the energy within 5 % and the
/// reversal rates within 10 % (or 0.05 a second when they are near 0).
#[test]
fn physical_drive_is_sane_and_independent_of_the_tick_in_every_thesis_scenario() {
    let names = [
        "avoid_gain",
        "blind_spot",
        "emotions",
        "goal_around_obstacle",
        "goal_loop",
        "wall_following",
        "wall_gain",
        "wander_gain",
    ];
    for name in names {
        let base = load(name);
        let runs = ok(batch::run_all(&[0.01, 0.005, 0.0025].map(|dt| {
            let mut s = base.clone();
            s.dt_s = dt;
            s
        })));
        let m: Vec<_> = runs.iter().map(|r| &r.summary).collect();
        eprintln!(
            "{name}: {:?} at {:.2} / {:.2} / {:.2} s, peak {:.2} N m, energy {:.1} / {:.1} / {:.1} J, \
             steer reversals {:.2} / {:.2} / {:.2} a second",
            m[0].end,
            m[0].duration_s,
            m[1].duration_s,
            m[2].duration_s,
            m[0].peak_wheel_torque_nm,
            m[0].energy_j,
            m[1].energy_j,
            m[2].energy_j,
            m[0].steer_reversals_per_s,
            m[1].steer_reversals_per_s,
            m[2].steer_reversals_per_s,
        );
        let r0 = m[0];
        for x in &m {
            assert_eq!(
                (x.end, x.collisions, x.goals_reached),
                (r0.end, r0.collisions, r0.goals_reached),
                "{name}"
            );
            assert!(
                x.peak_wheel_torque_nm < 10.0,
                "{name}: {}",
                x.peak_wheel_torque_nm
            );
            assert!(
                x.steer_reversals_per_s < 2.0,
                "{name}: {}",
                x.steer_reversals_per_s
            );
            assert_eq!(x.wheel_reversals_per_s, 0.0, "{name}");
            assert!(
                (x.duration_s - r0.duration_s).abs() <= 0.03 * r0.duration_s,
                "{name}"
            );
            assert!(
                (x.energy_j - r0.energy_j).abs() <= 0.05 * r0.energy_j,
                "{name}"
            );
            assert!(
                (x.steer_reversals_per_s - r0.steer_reversals_per_s).abs()
                    <= (0.1 * r0.steer_reversals_per_s).max(0.05),
                "{name}: {} vs {}",
                x.steer_reversals_per_s,
                r0.steer_reversals_per_s
            );
        }
    }
}

// --- navigation (issue: navigation that gets through clutter) ---------------------------------

/// The navigation preset against the thesis's own stack (avoid obstacle + move to goal, adder)
/// in the same generated worlds of the test seed (2; the preset was tuned on seed 1): the
/// preset gets through BARN-style worlds and out of traps, the thesis stack mostly does not.
#[test]
fn the_navigation_preset_gets_through_worlds_the_thesis_stack_does_not() {
    use braitenberg_sim::nav::{self, Family, NavParams, Outcome};
    let params = NavParams::default();
    let navigate = load("navigate");
    let thesis = load("goal_around_obstacle");
    let barn = nav::worlds(Family::Barn, 6, 2, &params).unwrap();
    let traps = nav::worlds(Family::Traps, 4, 2, &params).unwrap();
    let successes = |preset: &Scenario, worlds: &[nav::NavWorld]| {
        nav::run_worlds(preset, worlds, &params)
            .unwrap()
            .iter()
            .filter(|r| r.outcome == Outcome::Success)
            .count()
    };
    let nav_barn = successes(&navigate, &barn);
    let nav_traps = successes(&navigate, &traps);
    let thesis_barn = successes(&thesis, &barn);
    let thesis_traps = successes(&thesis, &traps);
    assert!(nav_barn >= 5, "navigate: {nav_barn} of 6 barn worlds");
    assert!(nav_traps >= 3, "navigate: {nav_traps} of 4 traps");
    assert!(
        thesis_barn + thesis_traps + 4 <= nav_barn + nav_traps,
        "thesis stack {thesis_barn} + {thesis_traps}, navigate {nav_barn} + {nav_traps}"
    );
}

/// `scenarios/navigate.toml` spells out every parameter of its free-direction behaviour, at
/// the behaviour's defaults, and its comments state the built-in speed system exactly.
#[test]
fn the_navigate_preset_file_holds_the_defaults_in_full() {
    use braitenberg_sim::behaviors::{
        BehaviorSpec, FreeDirectionParams, FreeDirectionSpec, default_speed_system,
    };
    use braitenberg_sim::fuzzy::MembershipFunction as Mf;
    let s = load("navigate");
    let BehaviorSpec::FreeDirection(f) = &s.behaviors[0] else {
        panic!("behaviour 0 is {}", s.behaviors[0].type_name());
    };
    assert_eq!(f.params(), FreeDirectionParams::default());
    assert!(f.system.is_none() && f.system_file.is_none());
    // Written out, not left to the defaults: every key of the spec but the optional ones.
    let text = assert_spells_out(
        "navigate",
        &serde_json::to_value(FreeDirectionSpec::default()).unwrap(),
    );
    // The speed system's terms and rules as the comments give them.
    let fmt = |x: f64| {
        if (x - core::f64::consts::PI).abs() < 1e-12 {
            "pi".to_string()
        } else {
            format!("{x}")
        }
    };
    let sys = default_speed_system();
    let def = sys.definition();
    let terms = def
        .inputs
        .iter()
        .flat_map(|v| v.terms.iter())
        .chain(def.outputs.iter().flat_map(|v| v.terms.iter()));
    {
        for t in terms {
            let shape = match t.membership {
                Mf::Triangle { left, peak, right } => {
                    format!("triangle({}, {}, {})", fmt(left), fmt(peak), fmt(right))
                }
                Mf::Trapezoid { a, b, c, d } => {
                    format!("trapezoid({}, {}, {}, {})", fmt(a), fmt(b), fmt(c), fmt(d))
                }
                ref other => panic!("unexpected shape {other:?}"),
            };
            let want = format!("{} {shape}", t.name);
            assert!(text.contains(&want), "navigate.toml does not state {want}");
        }
    }
    for (i, r) in sys.rules().iter().enumerate() {
        let r = braitenberg_sim::fuzzy::format_rule(r, &def.inputs, &def.outputs);
        let want = format!("#   {}. {r}", i + 1);
        assert!(
            text.contains(&want),
            "navigate.toml does not state rule {want}"
        );
    }
}

// --- Braitenberg vehicles (section 2.1.2.1, figure 2-5) -------------------------------------

/// What a vehicle run did relative to its light source (the goal).
#[derive(Debug)]
struct VehiclePath {
    start_m: f64,
    min_m: f64,
    final_m: f64,
    /// Speed of the body at the end \[m/s\].
    final_speed_mps: f64,
    /// Slowest after the first second (the start's ramp) \[m/s\].
    min_speed_after_1s_mps: f64,
    max_speed_mps: f64,
    /// The source's bearing from the body at the end \[deg\].
    final_bearing_deg: f64,
    /// The last time the speed was 0.05 m/s or more \[s\].
    last_moving_s: f64,
}

fn vehicle_path(run: &RunOutput, source: [f64; 2]) -> VehiclePath {
    let (t, x, y) = (signal(run, "t_s"), signal(run, "x_m"), signal(run, "y_m"));
    let (vx, vy, h) = (
        signal(run, "vx_mps"),
        signal(run, "vy_mps"),
        signal(run, "heading_rad"),
    );
    let d: Vec<f64> = x
        .iter()
        .zip(y)
        .map(|(x, y)| (source[0] - x).hypot(source[1] - y))
        .collect();
    let v: Vec<f64> = vx.iter().zip(vy).map(|(a, b)| a.hypot(*b)).collect();
    let n = d.len() - 1;
    let b = (source[1] - y[n]).atan2(source[0] - x[n]) - h[n];
    VehiclePath {
        start_m: f64::NAN,
        min_m: d.iter().copied().fold(f64::INFINITY, f64::min),
        final_m: d[n],
        final_speed_mps: v[n],
        min_speed_after_1s_mps: t
            .iter()
            .zip(&v)
            .filter(|&(&t, _)| t > 1.0)
            .map(|(_, &v)| v)
            .fold(f64::INFINITY, f64::min),
        max_speed_mps: v.iter().copied().fold(0.0, f64::max),
        final_bearing_deg: b.sin().atan2(b.cos()).to_degrees(),
        last_moving_s: t
            .iter()
            .zip(&v)
            .rev()
            .find(|&(_, &v)| v >= 0.05)
            .map_or(0.0, |(&t, _)| t),
    }
}

/// `scenarios/vehicles.toml` with `behaviors[0].kind` set, as the file's comments say.
fn vehicle(base: &Scenario, kind: &str) -> Scenario {
    batch::with_param(base, "behaviors.0.kind", kind.into()).unwrap()
}

/// Braitenberg's four vehicles from the same start (the source 5 m away, 30 degrees to the
/// left), on the differential drive, and love on the thesis's 4-wheel-steered robot with the
/// body twist. Measured (10 ms, 60 s): fear turns away, 5.00 -> closest 4.04 -> 11.79 m at
/// 0.20 m/s (0.25 m/s nearer the light), the source 160 degrees off at the end; aggression
/// hits the source (reach radius 0.35 m, the footprint) at 12.53 s at 0.536 m/s; love comes
/// to rest (below 0.05 m/s from 11.65 s) 0.905 m from it, facing it (0.0 degrees), on both
/// drives; the explorer passes 3.11 m from it (the closest a vehicle that only turns away can
/// come from this start is 5 sin 30 = 2.5 m), never slower than 0.572 m/s, turns away and is
/// 32.5 m off at 0.600 m/s. The bounds leave 20-30 % round those numbers.
#[test]
fn sec_2_1_2_1_braitenberg_vehicles_fear_aggression_love_explore() {
    use braitenberg_sim::behaviors::{BehaviorSpec, BraitenbergVehicleSpec};
    use braitenberg_sim::scenario::DriveSpec;
    let base = load("vehicles");
    // The file spells out every parameter, at the defaults, and runs 2a.
    let BehaviorSpec::BraitenbergVehicle(spec) = &base.behaviors[0] else {
        panic!("behaviour 0 is {}", base.behaviors[0].type_name());
    };
    assert_eq!(*spec, BraitenbergVehicleSpec::default());
    assert_spells_out(
        "vehicles",
        &serde_json::to_value(BraitenbergVehicleSpec::default()).unwrap(),
    );
    let source = base.world.goals[0].at_m;
    let start = base.robot.start.posture().unwrap();
    let start_m = (source[0] - start.x_m).hypot(source[1] - start.y_m);
    assert!((start_m - 5.0).abs() < 1e-3, "{start_m}");
    let mut love_4ws = vehicle(&base, "3a");
    love_4ws.robot.drive = DriveSpec::default();
    love_4ws.steering = Some(braitenberg_sim::Steering::BodyTwist);
    let scenarios = [
        vehicle(&base, "2a"),
        vehicle(&base, "2b"),
        vehicle(&base, "3a"),
        vehicle(&base, "3b"),
        love_4ws,
    ];
    let runs = ok(batch::run_all(&scenarios));
    let paths: Vec<VehiclePath> = runs
        .iter()
        .map(|r| VehiclePath {
            start_m,
            ..vehicle_path(r, source)
        })
        .collect();
    for (name, (r, p)) in ["2a", "2b", "3a", "3b", "3a on 4WS"]
        .iter()
        .zip(runs.iter().zip(&paths))
    {
        eprintln!(
            "vehicle {name}: {:?} at {:.2} s, goal at {:?} s; {p:.3?}",
            r.summary.end, r.summary.duration_s, r.summary.first_goal_s
        );
    }
    let [fear, aggression, love, explorer, love_4ws] = [0, 1, 2, 3, 4].map(|i| &paths[i]);
    let summary = |i: usize| &runs[i].summary;

    // 2a, fear: turns away and drives off, faster near the light than far from it.
    assert_eq!(summary(0).end, EndReason::TimeLimit);
    assert_eq!(summary(0).goals_reached, 0);
    assert!(fear.final_m > fear.start_m + 5.0, "{fear:?}");
    assert!(fear.min_m > 3.2, "{fear:?}");
    assert!(fear.final_bearing_deg.abs() > 130.0, "{fear:?}");
    assert!(
        fear.max_speed_mps > fear.final_speed_mps + 0.035,
        "{fear:?}"
    );

    // 2b, aggression: turns toward the source and hits it at speed (the run ends there).
    assert_eq!(summary(1).end, EndReason::GoalsReached);
    let hit_s = summary(1).first_goal_s.unwrap();
    assert!((9.5..15.5).contains(&hit_s), "{hit_s}");
    assert!(aggression.final_m <= 0.35, "{aggression:?}");
    assert!(aggression.final_speed_mps > 0.4, "{aggression:?}");

    // 3a, love: approaches, slows down and comes to rest close to the source, facing it; the
    // same on the 4-wheel-steered robot.
    for (i, love) in [(2, love), (4, love_4ws)] {
        assert_eq!(summary(i).end, EndReason::TimeLimit);
        assert_eq!(summary(i).goals_reached, 0);
        assert!((0.7..1.1).contains(&love.final_m), "{love:?}");
        assert!(love.final_speed_mps < 0.05, "{love:?}");
        assert!(love.final_bearing_deg.abs() < 10.0, "{love:?}");
        assert!(love.last_moving_s < 15.0, "{love:?}");
    }

    // 3b, explorer: passes close, turns away and keeps travelling, slower near the light.
    assert_eq!(summary(3).end, EndReason::TimeLimit);
    assert_eq!(summary(3).goals_reached, 0);
    assert!(explorer.min_m < 3.8, "{explorer:?}");
    assert!(explorer.final_m > 25.0, "{explorer:?}");
    assert!(explorer.min_speed_after_1s_mps > 0.45, "{explorer:?}");
    assert!(
        explorer.final_speed_mps > explorer.min_speed_after_1s_mps + 0.02,
        "{explorer:?}"
    );
    assert!(explorer.final_bearing_deg.abs() > 150.0, "{explorer:?}");
}
