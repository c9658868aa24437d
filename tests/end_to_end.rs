//! The thesis's results, reproduced as tests with numbers (scenario files in `scenarios/`).
//!
//! World geometry (the thesis gives none): a 20 m x 20 m arena with four walls, lower-left
//! corner at the origin, and one point obstacle, as in section 5.1.5. Each test prints the
//! numbers it measured (`cargo test -p braitenberg-e2e -- --nocapture`).
#![allow(clippy::print_stderr, clippy::float_cmp, missing_docs)]

use std::path::PathBuf;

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

/// Item 3 — Figures 3-14 and 3-16: avoid + move-to-goal + head-on. With the narrow "ahead"
/// the robot does not reach the goal in the time limit; with the clear "ahead" it does.
/// Reproduced only in part: the narrow robot fails by driving into the obstacle (the run
/// stops there, as the thesis's kinematics block does), not by the loop of figure 3-14; see
/// [`fig_3_14_loop_not_reproduced`]. It fails only while the obstacle is within 0.2 m of the
/// start-goal line (at 0.3 m off it the narrow robot squeezes past); the clear-ahead robot
/// reaches the goal for every offset from -0.3 to +0.3 m.
#[test]
fn fig_3_14_3_16_narrow_ahead_fails_clear_ahead_reaches() {
    let base = load("goal_loop");
    for (gx, oy) in [11.0, 12.0]
        .into_iter()
        .flat_map(|gx| [9.8, 9.9, 10.1, 10.2].map(|oy| (gx, oy)))
    {
        let mut s = base.clone();
        s.world.goals[0].at_m = [gx, 10.0];
        s.world.obstacles = vec![Obstacle::point([10.0, oy])];
        let runs = ok(batch::run_all(&[
            s.clone(),
            batch::with_param(&s, "behaviors.1.variant", serde_json::json!("clear_ahead")).unwrap(),
        ]));
        let (narrow, clear) = (&runs[0].summary, &runs[1].summary);
        eprintln!(
            "fig 3-14/3-16, goal x {gx}, obstacle y {oy}: narrow {:?} at {:.2} s ({} goals); clear ahead {:?} at {:.2} s, min clearance {:.3} m",
            narrow.end,
            narrow.duration_s,
            narrow.goals_reached,
            clear.end,
            clear.duration_s,
            clear.min_obstacle_clearance_m
        );
        assert_eq!(narrow.goals_reached, 0);
        assert_eq!(clear.end, EndReason::GoalsReached);
        assert_eq!(clear.collisions, 0);
    }
}

/// The loop itself (figure 3-14: no collision, no goal, time runs out) is **not reproduced**.
/// `cargo run --release -p braitenberg-sim --example loop_search -- 3000 1` runs this
/// scenario (collisions not stopping the run) over random obstacle offsets (±0.5 m), goals
/// 0.8..6 m behind the obstacle (±0.8 rad), starts 3..8 m before it (±20 degrees), head-on
/// gains 0.3..8 /s, avoid gains 1..3.5, goal speed scales 0.5..1.5 and both avoid hard-turn
/// readings: of 3000 runs 2645 reach the goal cleanly, 54 touch the obstacle and still reach
/// it, 301 stay stuck against it, and **0** time out without touching it. Earlier searches
/// with avoid membership functions stretched 1.5..3 times (sensing from further away, 2000
/// runs), with a car-like drive instead of the 4-wheel-steered one (1500 runs) and with the
/// steer limited to 0.4, 0.6 or 0.78 rad so that the robot never moves outside its sonar
/// cone (2400 runs) found no loop either.
///
/// Why, as far as the numbers show: (1) with the obstacle in view, table 3-1's five "far ->
/// ahead" rules dilute the hard turn of the sixth sonar, so avoid steers about -0.47 rad at
/// 1 m while the narrow move-to-goal, saturated once the bearing passes 0.3 rad, steers
/// +0.48 rad: the two cancel and the robot drives on into the obstacle (the collision at
/// 10 s); (2) once the obstacle leaves the +-46 degree cone, the 4-wheel-steered robot does
/// not turn its body back towards the goal (which would bring the obstacle back into view,
/// the thesis's "detect obstacle - move away - move to the goal" cycle) but crabs: its
/// wheels point up to 1.05 rad off the body axis at once, so it moves towards the goal
/// sideways, into its blind side, and touches the obstacle there (section 5.4.2's blind
/// spot) or slips past it. A bigger avoid gain lets it pass and reach the goal.
///
/// Obstacles the robot cannot slip past do not loop either. `cargo run --release -p braitenberg-sim
/// --example loop_barrier_search -- 1200 6` (and `-- 1200 7`) puts a circle (radius 0.5..2 m), a
/// bar 2..6 m long (0.2 m thick, tilted -45..45 degrees) or a cup open towards the robot (2..5 m
/// wide, 1..2.5 m deep) with its edge -0.8..0.8 m off the line, the goal 0.5..3 m behind it, starts
/// up to 2 m off the line, head-on gains 0.5..8 /s, avoid gains 1..3.5, both hard-turn readings,
/// goal speed scales 0.5..1.5: of 2400 narrow runs 339 reach the goal cleanly, 2061 touch the
/// obstacle and **0** time out without contact; **no** run ever comes within 1.5 m of the obstacle
/// and then gets back beyond 2.5 m (the approach-retreat cycle of the loop), and among the runs
/// that miss the goal the distance won back after coming within 3 m is 0 m in the median and at
/// most 0.30 m at the 99th percentile (largest 1.65 m). Two more reasons show here: (3) table 3-1
/// has no rule for an obstacle seen on both sides, so a bar or circle straight ahead (both front
/// sonars near) gives steer 0 (the hard-left and hard-right sets cancel) and the robot drives into
/// it; (4) with max aggregation the avoid steer (hard turns cut) is about 0.44..0.49 rad however
/// many sonars on one side see the obstacle, and the robot turns away only while the obstacle is
/// inside the +-46 degree cone, so it never turns far enough to move away from it: the cycle "move
/// away - move to the goal" becomes a slide along the cone's edge into the obstacle. In the same
/// worlds the clear-ahead robot reaches the goal cleanly in 469 of the 539 circle runs where the
/// narrow one touches the circle (the 3-14/3-16 contrast by collision, as in the test above). Run
/// with `--ignored` to see this test fail.
#[test]
#[ignore = "not reproduced: the narrow-ahead robot hits the obstacle instead of looping"]
fn fig_3_14_loop_not_reproduced() {
    let mut s = load("goal_loop");
    s.stop_on_collision = false;
    let run = batch::run_scenario(&s).unwrap();
    eprintln!("fig 3-14 loop: {:?}", run.summary);
    assert_eq!(run.summary.end, EndReason::TimeLimit);
    assert_eq!(run.summary.collisions, 0);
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
    let parse = |t: &str| Scenario::from_str(t, braitenberg_sim::WorldFormat::Toml);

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
