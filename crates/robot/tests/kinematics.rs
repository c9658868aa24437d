//! Kinematics with values worked out by hand.
//!
//! Thesis layout (table 5-1), l = 0.21 m:
//! p1 = 0.21 (cos 0.69, sin 0.69) = (0.16196, 0.13367), p2 = 0.21 (cos 2.44, sin 2.44) =
//! (-0.16040, 0.13554), p3 = (-0.16040, -0.13554), p4 = (0.16196, -0.13367).

use core::f64::consts::{FRAC_PI_2, PI};

use braitenberg_robot::{BodyTwist, ChassisConfig, ChassisGeometry, Icr, WheelConfig, WheelId};

use crate::{axle_distance, same_line, thesis};

#[test]
fn wheel_positions_match_table_5_1() {
    let c = thesis();
    let (x1, y1) = c.wheel_position_m(WheelId::FrontLeft);
    assert!((x1 - 0.161_96).abs() < 1e-5 && (y1 - 0.133_67).abs() < 1e-5);
    let (x2, y2) = c.wheel_position_m(WheelId::RearLeft);
    assert!((x2 + 0.160_40).abs() < 1e-5 && (y2 - 0.135_54).abs() < 1e-5);
    // Trapezoid: gamma_1 + gamma_2 = 3.13 != pi.
    assert!((0.69_f64 + 2.44 - PI).abs() > 0.01);
}

#[test]
fn sigma_straight_ahead_by_hand() {
    // beta_1 = beta_2 = 0: Sigma = (x1 - x2, 0, 0) = (0.16196 + 0.16040, 0, 0) = (0.32236, 0, 0).
    let s = thesis().sigma(0.0, 0.0);
    assert!((s.x - 0.322_36).abs() < 1e-5 && s.y == 0.0 && s.z == 0.0);
}

#[test]
fn translation_sigma_vanishes_sideways_at_1_565_rad() {
    // For beta_1 = beta_2 = b, Sigma_xy = ((p1 - p2) . u(b)) u(b); p1 - p2 = (0.32236, -0.00187)
    // is perpendicular to u(b) at b = atan2(-0.00187, 0.32236) + pi/2 = 1.5650 rad.
    let c = thesis();
    let (x1, y1) = c.wheel_position_m(WheelId::FrontLeft);
    let (x2, y2) = c.wheel_position_m(WheelId::RearLeft);
    let b = (y1 - y2).atan2(x1 - x2) + FRAC_PI_2;
    assert!((b - 1.565).abs() < 1e-3);
    assert!(c.sigma(b, b).norm() < 1e-15);
    assert_eq!(c.icr(b, b), Icr::Undetermined);
    assert_eq!(c.icr_geometric(b, b), Icr::Undetermined);
    let m = c.pair_motion(b, b);
    assert!(m.degenerate);
    assert!((m.unit_twist.vx_mps - b.cos()).abs() < 1e-15);
    assert!((m.unit_twist.vy_mps - b.sin()).abs() < 1e-15);
    // Just beside it the normalised motion is the same translation, Sigma's eta is not reported.
    let m2 = c.pair_motion(b + 1e-7, b + 1e-7);
    assert!(!m2.degenerate);
    assert!(
        (m2.unit_twist.vy_mps - b.sin()).abs() < 1e-6 && m2.unit_twist.yaw_rate_radps.abs() < 1e-12
    );
    assert!(c.eta_of(b + 1e-7, b + 1e-7, &m2.unit_twist).is_none());
}

#[test]
fn translation_sign_does_not_flip_past_sideways() {
    // The thesis's Sigma flips sign at 1.565 rad; the normalised motion keeps moving along beta.
    let c = thesis();
    for b in [1.4, 1.56, 1.57, 1.7, 2.5, -2.5, -1.57] {
        let m = c.pair_motion(b, b);
        assert!((m.unit_twist.vx_mps - f64::cos(b)).abs() < 1e-9, "{b}");
        assert!((m.unit_twist.vy_mps - f64::sin(b)).abs() < 1e-9, "{b}");
    }
}

#[test]
fn rotation_in_place_exact_angles() {
    // beta_i = gamma_i - pi/2 in [-pi/2, pi/2): 0.69 - 1.5708 = -0.8808, 2.44 - 1.5708 = 0.8692.
    let c = thesis();
    let r = c.rotation_in_place_angles();
    assert!((r[0] + 0.8808).abs() < 1e-4);
    assert!((r[1] - 0.8692).abs() < 1e-4);
    assert!((r[2] + 0.8692).abs() < 1e-4);
    assert!((r[3] - 0.8808).abs() < 1e-4);
    let Icr::Point { x_m, y_m } = c.icr(r[0], r[1]) else {
        panic!("rotation must have a finite ICR");
    };
    assert!(x_m.abs() < 1e-12 && y_m.abs() < 1e-12);
    // The printed rule beta_2 = -beta_1 misses the centre by 2.48 mm.
    let Icr::Point { x_m, y_m } = c.icr(r[0], -r[0]) else {
        panic!()
    };
    assert!((x_m.hypot(y_m) - 0.002_48).abs() < 1e-5);
    // beta_3, beta_4 from the pair are perpendicular to their mounts too.
    let b = c.betas_from_pair(r[0], r[1]);
    assert!(same_line(b[2], r[2], 1e-12) && same_line(b[3], r[3], 1e-12));
}

#[test]
fn icr_left_right_ahead_by_hand() {
    let c = thesis();
    // (vx, vy, w) = (1, 0, 1): ICR at (-vy/w, vx/w) = (0, 1). Wheel 1 moves at
    // (1 - 1 * 0.13367, 1 * 0.16196) = (0.86633, 0.16196): heading atan2 = 0.18482 rad.
    // (0, 0, ...) and (1, 0, -1): ICR (0, -1). (0, -1, 0.5): ICR (2, 0) ahead.
    for (t, icr) in [
        (BodyTwist::new(1.0, 0.0, 1.0), (0.0, 1.0)),
        (BodyTwist::new(1.0, 0.0, -1.0), (0.0, -1.0)),
        (BodyTwist::new(0.0, -1.0, 0.5), (2.0, 0.0)),
    ] {
        let ik = c.inverse_kinematics(&t, &[0.0; 4], None).unwrap();
        let b = ik.wheels.map(|w| w.steer_angle_rad);
        for id in WheelId::ALL {
            assert!(
                axle_distance(&c, id, b[id.index()], icr) < 1e-12,
                "{t:?} {id:?}"
            );
        }
        let Icr::Point { x_m, y_m } = c.icr(b[0], b[1]) else {
            panic!()
        };
        assert!((x_m - icr.0).abs() < 1e-12 && (y_m - icr.1).abs() < 1e-12);
        let Icr::Point { x_m, y_m } = c.icr_geometric(b[0], b[1]) else {
            panic!()
        };
        assert!((x_m - icr.0).abs() < 1e-12 && (y_m - icr.1).abs() < 1e-12);
    }
    let ik = c
        .inverse_kinematics(&BodyTwist::new(1.0, 0.0, 1.0), &[0.0; 4], None)
        .unwrap();
    assert!((ik.wheels[0].steer_angle_rad - 0.184_82).abs() < 1e-5);
}

#[test]
fn icr_exactly_on_a_wheel() {
    let c = thesis();
    let (x1, y1) = c.wheel_position_m(WheelId::FrontLeft);
    // Rotation about p1 at w = 1: (vx, vy) = (w y1, -w x1).
    let t = BodyTwist::new(y1, -x1, 1.0);
    let current = [0.3, 0.0, 0.0, 0.0];
    let ik = c.inverse_kinematics(&t, &current, None).unwrap();
    assert_eq!(ik.wheels[0].steer_angle_rad, 0.3); // held
    assert_eq!(ik.wheels[0].wheel_speed_radps, 0.0);
    for i in 1..4 {
        assert!(ik.wheels[i].wheel_speed_radps.abs() > 0.5);
    }
    // The pair form: wheel 2's axle through p1 (beta_2 perpendicular to p1 - p2), any beta_1.
    let (x2, y2) = c.wheel_position_m(WheelId::RearLeft);
    let b2 = (y1 - y2).atan2(x1 - x2) + FRAC_PI_2;
    let Icr::Point { x_m, y_m } = c.icr(0.4, b2) else {
        panic!()
    };
    assert!((x_m - x1).abs() < 1e-12 && (y_m - y1).abs() < 1e-12);
    let m = c.pair_motion(0.4, b2);
    assert!(m.unit_twist.is_finite() && !m.degenerate);
    // Sign from wheel 2: rolls forward along beta_2.
    let (vx, vy) = m.unit_twist.point_velocity(x2, y2);
    assert!(vx * b2.cos() + vy * b2.sin() > 0.0);
}

#[test]
fn geometric_icr_agrees_with_sigma() {
    let c = thesis();
    let mut n = 0;
    for i in -10..=10 {
        for j in -10..=10 {
            let (b1, b2) = (f64::from(i) * 0.15, f64::from(j) * 0.15);
            match (c.icr(b1, b2), c.icr_geometric(b1, b2)) {
                (Icr::Point { x_m: a, y_m: b }, Icr::Point { x_m: p, y_m: q }) => {
                    let scale = 1.0 + a.hypot(b);
                    assert!((a - p).abs() < 1e-9 * scale && (b - q).abs() < 1e-9 * scale);
                    n += 1;
                }
                (Icr::AtInfinity { direction_rad: d }, Icr::AtInfinity { direction_rad: e }) => {
                    assert!(same_line(d, e, 1e-12));
                }
                (x, y) => panic!("{b1} {b2}: {x:?} vs {y:?}"),
            }
        }
    }
    assert!(n > 400);
}

#[test]
fn printed_4_5_4_6_hold_only_for_clockwise_rectangle() {
    // Rectangle 0.6 m x 0.4 m numbered clockwise from the front right: 1 FR, 2 RR, 3 RL, 4 FL.
    let (a, b) = (0.3_f64, 0.2_f64);
    let polar = |x: f64, y: f64| {
        let mut w = WheelConfig::thesis(y.atan2(x));
        w.mount_distance_m = x.hypot(y);
        w
    };
    let mut cfg = ChassisConfig::thesis();
    cfg.wheels = [polar(a, -b), polar(-a, -b), polar(-a, b), polar(a, b)];
    let cw = ChassisGeometry::new(cfg).unwrap();
    let (d12, d14) = (2.0 * a, 2.0 * b);
    for (b1, b2) in [(0.1, 0.3), (-0.4, 0.2), (0.7, 0.5)] {
        let exact = cw.betas_from_pair(b1, b2);
        let (p3, p4) = ChassisGeometry::printed_beta_3_4(b1, b2, d14, d12).unwrap();
        assert!(same_line(exact[2], p3, 1e-12) && same_line(exact[3], p4, 1e-12));
    }
    // Table 5-1's layout (counter-clockwise trapezoid): the printed form is wrong.
    let c = thesis();
    let (x1, y1) = c.wheel_position_m(WheelId::FrontLeft);
    let (x2, y2) = c.wheel_position_m(WheelId::RearLeft);
    let (x4, y4) = c.wheel_position_m(WheelId::FrontRight);
    let (d12, d14) = ((x1 - x2).hypot(y1 - y2), (x1 - x4).hypot(y1 - y4));
    let exact = c.betas_from_pair(0.3, 0.1);
    let (p3, _) = ChassisGeometry::printed_beta_3_4(0.3, 0.1, d14, d12).unwrap();
    assert!(!same_line(exact[2], p3, 1e-3));
}

#[test]
fn mobility_and_steerability() {
    let c = thesis();
    let ik = c
        .inverse_kinematics(&BodyTwist::new(0.4, 0.1, 0.8), &[0.0; 4], None)
        .unwrap();
    let t = c.robot_type(&ik.wheels.map(|w| w.steer_angle_rad)).unwrap();
    assert_eq!((t.mobility, t.steerability), (1, 2));
}

#[test]
fn sigma_derivative_matches_finite_difference() {
    let c = thesis();
    let h = 1e-6;
    for (b1, b2) in [(0.2, -0.3), (1.0, 0.4), (-1.2, 2.0)] {
        let n = c.sigma_derivative(b1, b2);
        let d1 = (c.sigma(b1 + h, b2) - c.sigma(b1 - h, b2)) / (2.0 * h);
        let d2 = (c.sigma(b1, b2 + h) - c.sigma(b1, b2 - h)) / (2.0 * h);
        assert!((n.column(0) - d1).norm() < 1e-9 && (n.column(1) - d2).norm() < 1e-9);
    }
}

#[test]
fn posture_rate_is_rotation_transpose_sigma_eta() {
    // 4.11: xi_dot = R(theta)^T Sigma eta.
    let c = thesis();
    let p = braitenberg_robot::Posture::new(0.0, 0.0, 0.7);
    let s = c.sigma(0.3, -0.2);
    let eta = 2.0;
    let rate = p.world_rate(&BodyTwist::from_vector(&(s * eta)));
    let expect = p.rotation_matrix().transpose() * s * eta;
    assert!((rate - expect).norm() < 1e-15);
}

#[test]
fn betas_3_4_from_pair_agree_with_geometry() {
    // Geometric: wheel i's axle passes through the ICR c, so its rolling line is perpendicular
    // to p_i - c.
    let c = thesis();
    for (b1, b2) in [(0.3, 0.1), (-0.5, 0.4), (1.0, 0.9), (0.2, -1.1)] {
        let Icr::Point { x_m, y_m } = c.icr_geometric(b1, b2) else {
            panic!()
        };
        let b = c.betas_from_pair(b1, b2);
        for id in [WheelId::RearRight, WheelId::FrontRight] {
            let (x, y) = c.wheel_position_m(id);
            let geometric = (y - y_m).atan2(x - x_m) + FRAC_PI_2;
            assert!(
                same_line(b[id.index()], geometric, 1e-12),
                "{b1} {b2} {id:?}"
            );
            assert!((-FRAC_PI_2..FRAC_PI_2).contains(&b[id.index()]));
        }
    }
}

#[test]
fn steer_eta_is_the_thesis_model_verbatim() {
    use braitenberg_robot::{Drive, DriveCommand, FourWheelSteer};
    let c = thesis();
    let mut r = FourWheelSteer::thesis();
    let rec = r
        .step(
            &DriveCommand::SteerEta {
                eta_per_s: 2.0,
                beta_1_rad: 0.3,
                beta_2_rad: -0.2,
            },
            0.01,
        )
        .unwrap();
    let s = c.sigma(0.3, -0.2) * 2.0;
    assert!((rec.twist.to_vector() - s).amax() < 1e-12);
    assert!((rec.eta.unwrap() - 2.0).abs() < 1e-12);
    // Where Sigma vanishes (sideways on this layout) the thesis's robot does not move.
    let (x1, y1) = c.wheel_position_m(WheelId::FrontLeft);
    let (x2, y2) = c.wheel_position_m(WheelId::RearLeft);
    let b = (y1 - y2).atan2(x1 - x2) + FRAC_PI_2;
    let rec = r
        .step(
            &DriveCommand::SteerEta {
                eta_per_s: 2.0,
                beta_1_rad: b,
                beta_2_rad: b,
            },
            0.01,
        )
        .unwrap();
    assert!(rec.twist.to_vector().amax() < 1e-14 && rec.twist.is_finite());
}
