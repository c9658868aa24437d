//! Bad input: clear errors, never NaN or panic.

use braitenberg_robot::{
    BodyTwist, ChassisConfig, ChassisGeometry, Drive, DriveCommand, FourWheelSteer, RobotError,
    WheelCommand, WheelId, integrate_arc,
};

#[test]
fn geometry_errors_name_the_wheel_and_value() {
    let mut cfg = ChassisConfig::thesis();
    cfg.wheels[2].radius_m = -0.1;
    assert_eq!(
        ChassisGeometry::new(cfg),
        Err(RobotError::InvalidWheel {
            wheel: WheelId::RearRight,
            field: "radius_m",
            value: -0.1,
            requirement: "finite and > 0",
        })
    );
    let mut cfg = ChassisConfig::thesis();
    cfg.wheels[1].mount_angle_rad = f64::NAN;
    assert!(matches!(
        ChassisGeometry::new(cfg),
        Err(RobotError::InvalidWheel {
            wheel: WheelId::RearLeft,
            field: "mount_angle_rad",
            ..
        })
    ));
    let mut cfg = ChassisConfig::thesis();
    cfg.frame_mass_kg = 0.0;
    assert!(matches!(
        ChassisGeometry::new(cfg),
        Err(RobotError::InvalidParameter { .. })
    ));
    let mut cfg = ChassisConfig::thesis();
    cfg.wheels[0].steer.min_rad = 1.0;
    cfg.wheels[0].steer.max_rad = 0.5;
    let e = ChassisGeometry::new(cfg).unwrap_err();
    assert!(e.to_string().contains("steer.max_rad"));
    let mut cfg = ChassisConfig::thesis();
    for w in &mut cfg.wheels {
        w.driven = false;
    }
    let e = ChassisGeometry::new(cfg).unwrap_err();
    assert!(e.to_string().contains("at least one driven wheel"), "{e}");
    cfg.wheels[2].driven = true;
    ChassisGeometry::new(cfg).unwrap();
    let mut cfg = ChassisConfig::thesis();
    cfg.wheels[3].mount_distance_m = 0.0;
    cfg.wheels[0].mount_distance_m = 0.0;
    assert!(matches!(
        ChassisGeometry::new(cfg),
        Err(RobotError::CoincidentWheels {
            first: WheelId::FrontLeft,
            second: WheelId::FrontRight,
            ..
        })
    ));
}

#[test]
fn command_errors() {
    let c = ChassisGeometry::thesis();
    assert!(matches!(
        c.inverse_kinematics(&BodyTwist::new(f64::INFINITY, 0.0, 0.0), &[0.0; 4], None),
        Err(RobotError::NonFinite { .. })
    ));
    assert!(matches!(
        c.inverse_kinematics(&BodyTwist::new(1.0, 0.0, 0.0), &[f64::NAN; 4], None),
        Err(RobotError::NonFinite { .. })
    ));
    assert!(matches!(
        c.inverse_kinematics(&BodyTwist::new(1.0, 0.0, 0.0), &[0.0; 4], Some(-1.0)),
        Err(RobotError::InvalidTimeStep { .. })
    ));
    assert!(
        c.forward_kinematics(&[WheelCommand::new(f64::NAN, 0.0); 4])
            .is_err()
    );
    let mut r = FourWheelSteer::thesis();
    let e = r
        .step(
            &DriveCommand::Steer {
                speed_mps: 1.0,
                beta_1_rad: f64::NAN,
                beta_2_rad: 0.0,
            },
            0.1,
        )
        .unwrap_err();
    assert!(e.to_string().contains("beta_1_rad"));
    assert!(
        integrate_arc(
            &braitenberg_robot::Posture::default(),
            &BodyTwist::ZERO,
            f64::NAN
        )
        .is_err()
    );
    assert!(c.drive_effort(0.0, 0.0, f64::NAN, 0.0, [0.0; 2]).is_err());
}

#[test]
fn singular_pairs_give_no_nan() {
    let c = ChassisGeometry::thesis();
    let mut r = FourWheelSteer::thesis();
    for i in -400..=400 {
        let b = f64::from(i) * 0.01;
        for b2 in [b, b + core::f64::consts::PI, -b] {
            let m = c.pair_motion(b, b2);
            assert!(m.unit_twist.is_finite() && m.eta_per_mps.is_finite());
            let rec = r
                .step(
                    &DriveCommand::Steer {
                        speed_mps: 1.0,
                        beta_1_rad: b,
                        beta_2_rad: b2,
                    },
                    0.01,
                )
                .unwrap();
            assert!(rec.twist.is_finite() && rec.wheel_torques_nm.iter().all(|t| t.is_finite()));
            assert!(rec.eta.is_none_or(|e| e.abs() < 1e4 / 0.32));
        }
    }
}

#[test]
fn absurd_magnitudes_are_rejected() {
    let c = ChassisGeometry::thesis();
    assert!(matches!(
        c.inverse_kinematics(&BodyTwist::new(1e200, 0.0, 0.0), &[0.0; 4], None),
        Err(RobotError::OutOfRange { .. })
    ));
    let mut r = FourWheelSteer::thesis();
    assert!(matches!(
        r.step(&DriveCommand::Twist(BodyTwist::new(1.0, 0.0, 0.0)), 1e300),
        Err(RobotError::InvalidTimeStep { .. })
    ));
    assert!(matches!(
        r.step(
            &DriveCommand::SteerEta {
                eta_per_s: 1e9,
                beta_1_rad: 0.0,
                beta_2_rad: 0.0
            },
            0.01
        ),
        Err(RobotError::OutOfRange { .. })
    ));
}
