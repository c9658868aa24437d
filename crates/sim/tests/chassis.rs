//! The thesis robot's parameters in a scenario (section 5.1.2: "any 4x4x4 mobile robot can be
//! simulated" by changing them): `robot.drive = { kind = "four_wheel_steer", chassis = ... }`.
#![allow(missing_docs, clippy::print_stderr, clippy::float_cmp)]

use std::path::PathBuf;

use braitenberg_robot::ChassisConfig;
use braitenberg_sim::CommandFilter;
use braitenberg_sim::TextFormat;
use braitenberg_sim::recording::{EndReason, Recording};
use braitenberg_sim::scenario::{Actuators, DriveSpec, Scenario};

fn goal_around_obstacle() -> Scenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join("goal_around_obstacle.toml");
    let mut s = Scenario::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    // These tests are about table 5-1's parameters: the idealised robot, without the
    // physical defaults' motors, ramp and command filter (tested at the end).
    s.robot.drive = DriveSpec::FourWheelSteer {
        chassis: None,
        max_steer_rate_radps: None,
        actuators: Actuators::IDEAL,
    };
    s.command_filter = CommandFilter::OFF;
    s
}

fn with_chassis(chassis: &ChassisConfig) -> Scenario {
    let mut s = goal_around_obstacle();
    s.robot.drive = DriveSpec::FourWheelSteer {
        chassis: Some(Box::new(*chassis)),
        max_steer_rate_radps: None,
        actuators: Actuators::IDEAL,
    };
    s
}

/// Names the first column (and tick) where two recordings differ, if any.
fn first_difference(a: &Recording, b: &Recording) -> Option<(String, usize)> {
    if a.names() != b.names() {
        return Some(("<column names>".into(), 0));
    }
    for (name, (x, y)) in a.names().iter().zip(a.columns().iter().zip(b.columns())) {
        if x.len() != y.len() {
            return Some((name.clone(), x.len().min(y.len())));
        }
        if let Some(i) = x
            .iter()
            .zip(y)
            .position(|(p, q)| p.to_bits() != q.to_bits())
        {
            return Some((name.clone(), i));
        }
    }
    None
}

/// Table 5-1's chassis with every steering joint limited to `rate` \[rad/s\], wheel by wheel.
fn thesis_with_steer_rate(rate: f64) -> ChassisConfig {
    let mut c = ChassisConfig::thesis();
    for w in &mut c.wheels {
        w.steer.max_rate_radps = Some(rate);
    }
    c
}

fn run(s: &Scenario) -> Recording {
    let mut sim = s.build().unwrap_or_else(|e| panic!("{}: {e}", s.name));
    sim.run().unwrap_or_else(|e| panic!("{}: {e}", s.name));
    sim.take_recording()
}

#[test]
fn table_5_1_given_explicitly_is_the_default_robot_bit_for_bit() {
    let default = run(&goal_around_obstacle());
    let explicit = run(&with_chassis(&ChassisConfig::thesis()));
    assert_eq!(first_difference(&default, &explicit), None);
    assert_eq!(default.summary().end, EndReason::GoalsReached);
}

#[test]
fn a_steer_rate_limit_bounds_every_wheel_angle_step() {
    let rate = 1.5;
    let c = thesis_with_steer_rate(rate);
    let s = with_chassis(&c);
    let limited = run(&s);
    let free = run(&goal_around_obstacle());
    let step_max = |r: &Recording, i: usize| {
        let a = r.signal(&format!("steer_angle_{i}_rad")).unwrap();
        a.windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max)
    };
    for i in 1..=4 {
        let (l, f) = (step_max(&limited, i), step_max(&free, i));
        eprintln!("wheel {i}: largest steer step {l:.5} rad limited, {f:.5} rad free");
        assert!(l <= rate * s.dt_s + 1e-12, "wheel {i}: {l}");
        assert!(
            f > 2.0 * rate * s.dt_s,
            "wheel {i}: the free robot steers faster ({f})"
        );
    }
    let sum = limited.summary();
    eprintln!(
        "rate-limited robot: {:?} at {:.2} s",
        sum.end, sum.duration_s
    );
    assert_eq!(sum.end, EndReason::GoalsReached);
    assert_eq!(sum.collisions, 0);
}

#[test]
fn bigger_wheels_turn_slower_for_the_same_path() {
    let mut c = ChassisConfig::thesis();
    for w in &mut c.wheels {
        w.radius_m = 0.4;
    }
    let big = run(&with_chassis(&c));
    let thesis = run(&goal_around_obstacle());
    let spin = |r: &Recording| {
        let w = r.signal("wheel_speed_1_radps").unwrap();
        w.iter().map(|x| x.abs()).fold(0.0, f64::max)
    };
    let (b, t) = (spin(&big), spin(&thesis));
    eprintln!("largest wheel-1 spin rate: radius 0.4 m {b:.3} rad/s, 0.2 m {t:.3} rad/s");
    // Same commands, same body path: half the spin rate at twice the radius.
    assert!((b - t / 2.0).abs() < 1e-9 * t, "{b} vs {t}");
    assert_eq!(
        big.signal("x_m").unwrap(),
        thesis.signal("x_m").unwrap(),
        "the body path does not depend on the wheel radius"
    );
}

#[test]
fn a_custom_chassis_round_trips_through_every_format() {
    let mut c = ChassisConfig::thesis();
    c.frame_mass_kg = 40.0;
    c.wheels[0].steer.max_rate_radps = Some(2.0);
    let s = with_chassis(&c);
    for f in [TextFormat::Toml, TextFormat::Json, TextFormat::Yaml] {
        let text = s.to_string(f).unwrap();
        let back = Scenario::from_str(&text, f).unwrap_or_else(|e| panic!("{f}: {e}\n{text}"));
        assert_eq!(back.robot.drive, s.robot.drive, "{f}");
    }
}

#[test]
fn max_steer_rate_limits_every_wheel_of_the_chassis() {
    let rate = 1.5;
    let c = thesis_with_steer_rate(rate);
    let per_wheel = run(&with_chassis(&c));
    let mut s = goal_around_obstacle();
    s.robot.drive = DriveSpec::FourWheelSteer {
        chassis: None,
        max_steer_rate_radps: Some(rate),
        actuators: Actuators::IDEAL,
    };
    assert_eq!(first_difference(&per_wheel, &run(&s)), None);
    // Over a chassis of its own, it replaces that chassis's rates.
    let mut slow = ChassisConfig::thesis();
    slow.wheels[0].steer.max_rate_radps = Some(0.1);
    s.robot.drive = DriveSpec::FourWheelSteer {
        chassis: Some(Box::new(slow)),
        max_steer_rate_radps: Some(rate),
        actuators: Actuators::IDEAL,
    };
    assert_eq!(first_difference(&per_wheel, &run(&s)), None);
    for bad in [0.0, -2.0] {
        s.robot.drive = DriveSpec::FourWheelSteer {
            chassis: None,
            max_steer_rate_radps: Some(bad),
            actuators: Actuators::IDEAL,
        };
        let e = s.build().map(drop).unwrap_err();
        eprintln!("max_steer_rate_radps = {bad}: {e}");
        assert!(
            matches!(&e, braitenberg_sim::SimError::InvalidField { field, .. } if field == "robot.drive.max_steer_rate_radps"),
            "{e}"
        );
    }
}

#[test]
fn the_physical_default_is_table_5_1_with_motors_a_ramp_and_a_filter() {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/goal_around_obstacle.toml");
    let default = Scenario::load(&path).unwrap();
    let mut explicit = default.clone();
    explicit.robot.drive = DriveSpec::FourWheelSteer {
        chassis: Some(Box::new(ChassisConfig::thesis_physical())),
        max_steer_rate_radps: None,
        actuators: Actuators::Ramp(braitenberg_robot::MotionLimits::thesis_physical()),
    };
    explicit.command_filter = CommandFilter::new(0.1).unwrap();
    let (a, b) = (run(&default), run(&explicit));
    assert_eq!(first_difference(&a, &b), None);
    // The ramp holds the start: 1 m/s^2 for 10 ms is 0.01 m/s (the idealised robot: 0.86).
    let v0 = a.signal("vx_mps").unwrap()[0].hypot(a.signal("vy_mps").unwrap()[0]);
    assert!((v0 - 0.01).abs() < 1e-9, "{v0}");
    let ideal = run(&goal_around_obstacle());
    let w0 = ideal.signal("vx_mps").unwrap()[0].hypot(ideal.signal("vy_mps").unwrap()[0]);
    assert!(w0 > 0.5, "{w0}");
    // Peak torque: 159 N m idealised, under 2 N m (of the motors' 10) physical.
    let (pa, pi) = (
        a.summary().peak_wheel_torque_nm,
        ideal.summary().peak_wheel_torque_nm,
    );
    assert!(pa < 2.0 && pi > 150.0, "physical {pa} N m, ideal {pi} N m");
}
