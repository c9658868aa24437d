//! One control tick of robot work: inverse kinematics + posture rate/integration + computed
//! torques, i.e. one `Drive::step` of the thesis's 4WS4WD robot. Target: < 300 ns median.
#![allow(missing_docs)]
use std::hint::black_box;

use braitenberg_robot::{
    BodyTwist, ChassisConfig, ChassisGeometry, Drive, DriveCommand, FourWheelSteer, Posture,
};
use criterion::{Criterion, criterion_group, criterion_main};

fn robot_tick(c: &mut Criterion) {
    let mut group = c.benchmark_group("robot_tick");

    // The thesis's command: speed eta plus the steer pair from the behaviours' adder.
    let mut robot = FourWheelSteer::thesis();
    let mut k = 0u32;
    group.bench_function("four_wheel_steer_steer_command", |b| {
        b.iter(|| {
            k = k.wrapping_add(1);
            let phase = f64::from(k % 1000) * 1e-3;
            let cmd = DriveCommand::Steer {
                speed_mps: 0.6,
                beta_1_rad: 0.4 + 0.1 * phase,
                beta_2_rad: 0.1 - 0.1 * phase,
            };
            black_box(robot.step(black_box(&cmd), black_box(0.01)))
        });
    });

    // A body-twist command (swerve-style controller).
    let mut robot = FourWheelSteer::thesis();
    let mut k = 0u32;
    group.bench_function("four_wheel_steer_twist_command", |b| {
        b.iter(|| {
            k = k.wrapping_add(1);
            let phase = f64::from(k % 1000) * 1e-3;
            let cmd = DriveCommand::Twist(BodyTwist::new(0.5, 0.2 * phase, 0.8 - phase));
            black_box(robot.step(black_box(&cmd), black_box(0.01)))
        });
    });

    // Figure 3-14's loop: the command flips between two twists every tick. With steering
    // motors of 2 rad/s (scenario `goal_loop.toml`) the wheels cannot follow, and the drive
    // solves the least-squares twist of the wheels as they are; without a limit it does not.
    let flip = [
        DriveCommand::Twist(BodyTwist::new(0.45, 0.40, 0.45)),
        DriveCommand::Twist(BodyTwist::new(0.30, 0.55, -0.55)),
    ];
    for (name, rate) in [
        ("four_wheel_steer_flipping_twist_unlimited", None),
        ("four_wheel_steer_flipping_twist_rate_limited", Some(2.0)),
    ] {
        let mut config = ChassisConfig::thesis();
        for w in &mut config.wheels {
            w.steer.max_rate_radps = rate;
        }
        let chassis = ChassisGeometry::new(config).expect("valid chassis");
        let mut robot = FourWheelSteer::new(chassis, Posture::default());
        let mut k = 0usize;
        group.bench_function(name, |b| {
            b.iter(|| {
                k = k.wrapping_add(1);
                black_box(robot.step(black_box(&flip[k % 2]), black_box(0.01)))
            });
        });
    }

    // Inverse kinematics alone.
    let chassis = ChassisGeometry::thesis();
    group.bench_function("inverse_kinematics", |b| {
        b.iter(|| {
            black_box(chassis.inverse_kinematics(
                black_box(&BodyTwist::new(0.5, 0.2, 0.8)),
                black_box(&[0.1, 0.2, 0.3, 0.4]),
                Some(0.01),
            ))
        });
    });
    group.finish();
}

criterion_group!(benches, robot_tick);
criterion_main!(benches);
