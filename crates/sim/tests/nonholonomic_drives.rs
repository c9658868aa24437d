//! The default behaviours drive a differential and a car-like robot: without a `steering`
//! the scenario picks a strategy that turns the body toward the wanted direction
//! (`turn_toward`, `front_wheels_toward`) instead of the 4-wheel-steered robot's sideways
//! twist, which these drives refuse.
#![allow(missing_docs, clippy::print_stderr, clippy::float_cmp)]

use std::path::PathBuf;

use braitenberg_sim::control::Steering;
use braitenberg_sim::recording::{EndReason, RunSummary};
use braitenberg_sim::scenario::{Actuators, DriveSpec, Scenario};
use braitenberg_sim::{SimError, TextFormat};

fn goal_around_obstacle() -> Scenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join("goal_around_obstacle.toml");
    Scenario::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn with_drive(drive: DriveSpec) -> Scenario {
    let mut s = goal_around_obstacle();
    s.robot.drive = drive;
    s
}

fn differential() -> DriveSpec {
    DriveSpec::Differential {
        config: None,
        actuators: Actuators::default(),
    }
}

fn car_like() -> DriveSpec {
    DriveSpec::CarLike {
        config: None,
        actuators: Actuators::default(),
    }
}

/// Runs `s` to its end; returns the summary and the recorded `vy_mps`.
fn run(s: &Scenario) -> (RunSummary, Vec<f64>) {
    let mut sim = s.build().unwrap_or_else(|e| panic!("{}: {e}", s.name));
    let end = sim.run().unwrap_or_else(|e| panic!("{}: {e}", s.name));
    let rec = sim.take_recording();
    assert_eq!(rec.end(), end);
    let vy = rec.signal("vy_mps").expect("vy_mps recorded").to_vec();
    (rec.summary(), vy)
}

/// The run of `goal_around_obstacle` ended at its one goal, in a plausible time, without
/// touching anything.
fn assert_reached_the_goal_cleanly(sum: &RunSummary) {
    assert_eq!(sum.end, EndReason::GoalsReached);
    assert_eq!(sum.collisions, 0);
    assert_eq!(sum.goals_reached, 1);
    let t = sum.first_goal_s.expect("goal time");
    // 14 m straight at <= 1 m/s takes >= 13.5 s (reach radius 0.5 m); the detour adds little.
    assert!((13.5..30.0).contains(&t), "{t}");
    assert!(sum.min_obstacle_clearance_m > 0.0);
}

fn field_of(e: &SimError) -> String {
    match e {
        SimError::InvalidField { field, .. } => field.clone(),
        other => format!("not a field error: {other}"),
    }
}

#[test]
fn default_steering_follows_the_drive() {
    assert_eq!(DriveSpec::default().default_steering(), Steering::BodyTwist);
    assert_eq!(
        differential().default_steering(),
        Steering::TurnToward {
            turn_rate_per_s: 2.0
        }
    );
    assert_eq!(car_like().default_steering(), Steering::FrontWheelsToward);
    // Not given in the file: stays unset (the drive decides at build time) and is not written
    // back, so the thesis scenarios read and write exactly as before.
    let s = goal_around_obstacle();
    assert_eq!(s.steering, None);
    assert!(!s.to_string(TextFormat::Toml).unwrap().contains("steering"));
    let sim = s.build().unwrap();
    assert_eq!(sim.control().steering(), Steering::BodyTwist);
    let sim = with_drive(differential()).build().unwrap();
    assert_eq!(sim.control().steering(), Steering::TURN_TOWARD);
    let sim = with_drive(car_like()).build().unwrap();
    assert_eq!(sim.control().steering(), Steering::FrontWheelsToward);
}

#[test]
fn differential_drive_reaches_the_goal_around_the_obstacle_without_sliding() {
    let (sum, vy) = run(&with_drive(differential()));
    eprintln!(
        "differential: end {:?} at {:.2} s, goal at {:?} s, collisions {}, min obstacle \
         clearance {:.3} m, path {:.2} m",
        sum.end,
        sum.duration_s,
        sum.first_goal_s,
        sum.collisions,
        sum.min_obstacle_clearance_m,
        sum.distance_m
    );
    assert_reached_the_goal_cleanly(&sum);
    assert!(sum.final_posture.x_m > 16.0, "{:?}", sum.final_posture);
    assert_eq!(vy.len(), sum.ticks);
    assert!(
        vy.iter().all(|&v| v == 0.0),
        "a differential drive never slides"
    );
}

#[test]
fn car_like_drive_reaches_the_goal_around_the_obstacle() {
    let (sum, vy) = run(&with_drive(car_like()));
    eprintln!(
        "car-like: end {:?} at {:.2} s, goal at {:?} s, collisions {}, min obstacle clearance \
         {:.3} m, path {:.2} m, max |vy| {:.3} m/s",
        sum.end,
        sum.duration_s,
        sum.first_goal_s,
        sum.collisions,
        sum.min_obstacle_clearance_m,
        sum.distance_m,
        vy.iter().fold(0.0f64, |m, v| m.max(v.abs()))
    );
    assert_reached_the_goal_cleanly(&sum);
}

#[test]
fn explicit_turn_rate_is_used_and_a_bad_one_is_refused() {
    let mut s = with_drive(differential());
    s.steering = Some(Steering::TurnToward {
        turn_rate_per_s: 4.0,
    });
    assert_eq!(
        s.build().unwrap().control().steering(),
        Steering::TurnToward {
            turn_rate_per_s: 4.0
        }
    );
    for k in [0.0, -1.0, f64::NAN] {
        s.steering = Some(Steering::TurnToward { turn_rate_per_s: k });
        let e = s.build().map(drop).unwrap_err();
        assert_eq!(field_of(&e), "steering.turn_toward.turn_rate_per_s", "{e}");
        assert!(e.to_string().contains("> 0"), "{e}");
    }
    // From text: a zero rate names the field; a NaN is caught by the parser, same path.
    let base = goal_around_obstacle().to_string(TextFormat::Toml).unwrap();
    let text = format!(
        "steering = {{ turn_toward = {{ turn_rate_per_s = 0.0 }} }}\n{}",
        base.replace("kind = \"four_wheel_steer\"", "kind = \"differential\"")
    );
    let e = Scenario::from_str(&text, TextFormat::Toml)
        .unwrap()
        .build()
        .map(drop)
        .unwrap_err();
    assert_eq!(field_of(&e), "steering.turn_toward.turn_rate_per_s", "{e}");
    let e = Scenario::from_str(&text.replace("= 0.0 }", "= nan }"), TextFormat::Toml)
        .map(drop)
        .unwrap_err();
    assert_eq!(field_of(&e), "steering.turn_toward.turn_rate_per_s", "{e}");
}

#[test]
fn sideways_steering_with_a_non_holonomic_drive_is_refused_naming_steering() {
    for (drive, kind, fix) in [
        (differential(), "differential", "turn_toward"),
        (car_like(), "car_like", "front_wheels_toward"),
    ] {
        for steering in [Steering::BodyTwist, Steering::ThesisSteerPair] {
            let mut s = with_drive(drive.clone());
            s.steering = Some(steering);
            let e = s.build().map(drop).unwrap_err();
            assert_eq!(field_of(&e), "steering", "{e}");
            let msg = e.to_string();
            eprintln!("{kind} + {}: {msg}", steering.name());
            assert!(msg.contains(steering.name()), "{msg}");
            assert!(msg.contains(kind), "{msg}");
            assert!(msg.contains(fix), "{msg}");
        }
    }
    // Each non-holonomic strategy on the other non-holonomic drive, too.
    let mut s = with_drive(differential());
    s.steering = Some(Steering::FrontWheelsToward);
    assert_eq!(field_of(&s.build().map(drop).unwrap_err()), "steering");
    let mut s = with_drive(car_like());
    s.steering = Some(Steering::TURN_TOWARD);
    assert_eq!(field_of(&s.build().map(drop).unwrap_err()), "steering");
    // The same from a file: the refusal comes at build time, naming `steering`.
    let base = goal_around_obstacle().to_string(TextFormat::Toml).unwrap();
    let text = format!(
        "steering = \"body_twist\"\n{}",
        base.replace("kind = \"four_wheel_steer\"", "kind = \"differential\"")
    );
    let s = Scenario::from_str(&text, TextFormat::Toml).unwrap();
    assert_eq!(s.robot.drive, differential());
    assert_eq!(s.steering, Some(Steering::BodyTwist));
    assert_eq!(field_of(&s.validate().unwrap_err()), "steering");
    // The thesis robot keeps accepting every strategy.
    for steering in [
        Steering::BodyTwist,
        Steering::ThesisSteerPair,
        Steering::TURN_TOWARD,
        Steering::FrontWheelsToward,
    ] {
        let mut s = goal_around_obstacle();
        s.steering = Some(steering);
        s.validate().unwrap();
    }
}

#[test]
fn both_drives_pass_obstacles_off_the_line_as_the_thesis_robot_does() {
    for offset_m in [10.3, 9.8, 10.5] {
        for drive in [differential(), car_like()] {
            let mut s = with_drive(drive.clone());
            s.world.obstacles = vec![braitenberg_sim::Obstacle::point([10.0, offset_m])];
            let (sum, _) = run(&s);
            eprintln!(
                "{} obstacle y = {offset_m}: {:?} at {:.2} s, min clearance {:.3} m",
                drive.kind(),
                sum.end,
                sum.duration_s,
                sum.min_obstacle_clearance_m
            );
            assert_eq!(sum.end, EndReason::GoalsReached, "{offset_m}");
            assert_eq!(sum.collisions, 0);
            assert!(sum.min_obstacle_clearance_m > 0.1, "{offset_m}");
        }
    }
}
