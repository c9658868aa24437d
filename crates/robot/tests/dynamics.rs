//! Dynamics (4.2): computed torque, distribution, power.

use braitenberg_robot::{
    BodyTwist, ChassisConfig, ChassisGeometry, Drive, DriveCommand, FourWheelSteer,
    TorqueDistribution, distribute_torque, printed_even_distribution,
};

use crate::thesis;

#[test]
fn mass_matrix_by_hand() {
    // 4.12: m = 25 + 4 x 2 = 33 kg; I = I_f + 4 m_w l^2 = 25 x 0.0441 / 2 + 8 x 0.0441
    // = 0.55125 + 0.3528 = 0.90405 kg m^2.
    let m = thesis().mass_matrix();
    assert_eq!(m[(0, 0)], 33.0);
    assert_eq!(m[(1, 1)], 33.0);
    assert!((m[(2, 2)] - 0.904_05).abs() < 1e-12);
}

#[test]
fn straight_acceleration_torques_by_hand() {
    // 1 m/s^2 forward: force 33 N plus wheel spin inertia 4 x I_w phi_ddot / r... per wheel
    // torque = r F / 4 + I_w phi_ddot = 0.2 x 33 / 4 + 0.04 x 5 = 1.65 + 0.2 = 1.85 N m.
    let mut r = FourWheelSteer::thesis();
    r.step(&DriveCommand::Twist(BodyTwist::new(1.0, 0.0, 0.0)), 0.1)
        .unwrap();
    let rec = r
        .step(&DriveCommand::Twist(BodyTwist::new(1.1, 0.0, 0.0)), 0.1)
        .unwrap();
    for t in rec.wheel_torques_nm {
        assert!((t - 1.85).abs() < 1e-9, "{t}");
    }
    // Power = 4 x 1.85 x 5.5 rad/s = 40.7 W.
    assert!((rec.power_w - 40.7).abs() < 1e-9);
}

#[test]
fn tick_torques_equal_h1_eta_dot_for_constant_steer() {
    let c = thesis();
    let (b1, b2) = (0.3, -0.1);
    let s = c.sigma(b1, b2);
    let mut r = FourWheelSteer::thesis();
    let dt = 0.01;
    let (eta0, eta1) = (1.0, 1.02);
    r.step(
        &DriveCommand::Twist(BodyTwist::from_vector(&(s * eta0))),
        dt,
    )
    .unwrap();
    let rec = r
        .step(
            &DriveCommand::Twist(BodyTwist::from_vector(&(s * eta1))),
            dt,
        )
        .unwrap();
    let expect = c
        .computed_torques(
            b1,
            b2,
            eta1,
            (eta1 - eta0) / dt,
            [0.0; 2],
            TorqueDistribution::EqualMagnitude,
        )
        .unwrap();
    // The tick projects on the twist (parallel to Sigma): same torques whatever the scale.
    for (a, b) in rec.wheel_torques_nm.iter().zip(expect.torques_nm) {
        assert!((a.abs() - b.abs()).abs() < 1e-9, "{a} {b}");
    }
    assert!((rec.eta.unwrap() - eta1).abs() < 1e-12);
}

#[test]
fn tick_effort_matches_h1_and_phi1_with_steering_moving() {
    // beta_c(t) = (0.2 + 0.5 t, 0.1 - 0.3 t), eta(t) = 1 + 2 t; compare the tick's effort with
    // h1 eta_dot + Phi1 zeta eta at the midpoint, in the tick's normalisation.
    let c = thesis();
    let dt = 1e-4;
    let at = |t: f64| {
        let (b1, b2, eta) = (0.2 + 0.5 * t, 0.1 - 0.3 * t, 1.0 + 2.0 * t);
        (
            b1,
            b2,
            eta,
            BodyTwist::from_vector(&(c.sigma(b1, b2) * eta)),
        )
    };
    let mut r = FourWheelSteer::thesis();
    let (.., t0) = at(0.0);
    r.step(&DriveCommand::Twist(t0), dt).unwrap();
    let (b1, b2, eta, t1) = at(dt);
    let rec = r.step(&DriveCommand::Twist(t1), dt).unwrap();
    let l = c.drive_effort(b1, b2, eta, 2.0, [0.5, -0.3]).unwrap();
    let tick = rec.effort_nm.unwrap();
    assert!((tick - l).abs() / l.abs() < 1e-3, "tick {tick} thesis {l}");
}

#[test]
fn rotation_in_place_distribution_is_finite_where_printed_is_0_over_0() {
    let c = thesis();
    let r = c.rotation_in_place_angles();
    let a = c.effort_coefficients(r[0], r[1]);
    // Front wheels roll backward, rear forward: sum a_i = 0 (to rounding: the layout is a
    // trapezoid, but l is equal).
    assert!(a.iter().sum::<f64>().abs() < 1e-12);
    // As printed, H_i = L sign(a_i) / sigma divides by sum a_i = 0 (exactly 0 for the
    // symmetric split; here rounding leaves ~1e-17 and H_i ~ 1e17).
    let sym = [-a[1], a[1], a[1], -a[1]];
    assert!(printed_even_distribution(&sym, 1.0).is_none());
    let s = distribute_torque(&a, 1.0, TorqueDistribution::EqualMagnitude, &[None; 4]);
    let mags = s.torques_nm.map(f64::abs);
    assert!(
        mags.iter()
            .all(|m| (m - mags[0]).abs() < 1e-12 && m.is_finite())
    );
    let l: f64 = a.iter().zip(&s.torques_nm).map(|(x, y)| x * y).sum();
    assert!((l - 1.0).abs() < 1e-12);
}

#[test]
fn minimum_norm_has_smaller_norm() {
    let a = [1.0, 2.0, 3.0, 0.5];
    let e = distribute_torque(&a, 6.0, TorqueDistribution::EqualMagnitude, &[None; 4]);
    let m = distribute_torque(&a, 6.0, TorqueDistribution::MinimumNorm, &[None; 4]);
    let dot = |t: &[f64; 4]| a.iter().zip(t).map(|(x, y)| x * y).sum::<f64>();
    assert!((dot(&e.torques_nm) - 6.0).abs() < 1e-12 && (dot(&m.torques_nm) - 6.0).abs() < 1e-12);
    let n2 = |t: &[f64; 4]| t.iter().map(|x| x * x).sum::<f64>();
    assert!(n2(&m.torques_nm) < n2(&e.torques_nm));
}

#[test]
fn torque_limit_saturates_and_flags() {
    let mut cfg = ChassisConfig::thesis();
    for w in &mut cfg.wheels {
        w.max_torque_nm = Some(1.0);
    }
    let mut r = FourWheelSteer::new(
        ChassisGeometry::new(cfg).unwrap(),
        braitenberg_robot::Posture::default(),
    );
    r.step(&DriveCommand::Twist(BodyTwist::new(1.0, 0.0, 0.0)), 0.1)
        .unwrap();
    let rec = r
        .step(&DriveCommand::Twist(BodyTwist::new(1.1, 0.0, 0.0)), 0.1)
        .unwrap();
    assert!(rec.torque_saturated);
    assert!(rec.wheel_torques_nm.iter().all(|t| (t - 1.0).abs() < 1e-12));
}

#[test]
fn power_integrates_to_kinetic_energy() {
    // Spin up from rest in a steady turn: sum P dt = 1/2 nu^T M nu + 1/2 sum I_w phi_dot^2.
    let c = thesis();
    let mut r = FourWheelSteer::thesis();
    let dir = BodyTwist::new(0.6, 0.2, 0.9);
    let dt = 1e-3;
    let mut energy = 0.0;
    let mut last = None;
    for k in 1..=1000 {
        let rec = r
            .step(&DriveCommand::Twist(dir.scaled(f64::from(k) / 1000.0)), dt)
            .unwrap();
        energy += rec.power_w * dt;
        last = Some(rec);
    }
    let rec = last.unwrap();
    let nu = rec.twist.to_vector();
    let mut t = 0.5 * (nu.transpose() * c.mass_matrix() * nu)[0];
    for w in rec.wheel_speeds_radps {
        t += 0.5 * 0.04 * w * w;
    }
    assert!((energy - t).abs() / t < 2e-3, "{energy} vs {t}");
}

/// The drive on an irregular layout, commanded about an ICR on wheel `k`: two ticks from rest
/// (the second accelerates) after a straight one, returning the last tick's record.
fn icr_on_wheel(gamma: [f64; 4], l: [f64; 4], k: usize, w: f64) -> braitenberg_robot::TickRecord {
    use braitenberg_robot::{Posture, WheelConfig};
    let mut config = ChassisConfig::thesis();
    for (i, wheel) in config.wheels.iter_mut().enumerate() {
        *wheel = WheelConfig {
            mount_distance_m: l[i],
            mount_angle_rad: gamma[i],
            ..WheelConfig::thesis(gamma[i])
        };
    }
    let geometry = ChassisGeometry::new(config).unwrap();
    let mut drive = FourWheelSteer::new(geometry, Posture::new(0.0, 0.0, 0.0));
    let (x, y) = (l[k] * gamma[k].cos(), l[k] * gamma[k].sin());
    // The ICR on wheel k: the contact point's velocity (vx - w y, vy + w x) is 0.
    let about_k = |w: f64| DriveCommand::Twist(BodyTwist::new(w * y, -w * x, w));
    // Wheels first steered to 0.3 rad (a straight drive), which wheel k keeps on the ICR:
    // its a_k is then 0 only up to rounding.
    let (c, s) = (0.3_f64.cos(), 0.3_f64.sin());
    drive
        .step(
            &DriveCommand::Twist(BodyTwist::new(0.2 * c, 0.2 * s, 0.0)),
            0.01,
        )
        .unwrap();
    drive.step(&about_k(w), 0.01).unwrap();
    drive.step(&about_k(1.1 * w), 0.01).unwrap()
}

/// The even split gave the wheel on the ICR a full tau0 when its `a_i` was a rounding residue
/// (reported on this layout: 0.127 N m, and 24.17 N m in a drive run with the wheel's spin 0;
/// the property test below finds such residues on most random layouts without the threshold).
#[test]
fn the_wheel_on_the_icr_gets_no_torque_on_an_irregular_layout() {
    let rec = icr_on_wheel([0.75, 2.40, -2.47, -0.62], [0.20, 0.23, 0.19, 0.25], 2, 0.8);
    assert_eq!(rec.wheel_speeds_radps[2], 0.0, "{rec:?}");
    assert_eq!(rec.wheel_torques_nm[2], 0.0, "{rec:?}");
    let others = [0, 1, 3].map(|i| rec.wheel_torques_nm[i].abs());
    assert!(
        others
            .iter()
            .all(|&t| t > 0.01 && (t - others[0]).abs() < 1e-12),
        "{others:?}"
    );
}

#[test]
fn a_rounding_residue_is_not_a_driven_wheel() {
    // a_3 a residue of 0: no share, the others split the whole effort evenly.
    let a = [4.0, -2.5, 3e-17, 1.5];
    for d in [
        TorqueDistribution::EqualMagnitude,
        TorqueDistribution::MinimumNorm,
    ] {
        let s = distribute_torque(&a, 6.0, d, &[None; 4]);
        assert_eq!(s.torques_nm[2], 0.0, "{d:?}");
        let l: f64 = a.iter().zip(&s.torques_nm).map(|(x, t)| x * t).sum();
        assert!((l - 6.0).abs() < 1e-12, "{d:?}: {l}");
    }
    let s = distribute_torque(&a, 6.0, TorqueDistribution::EqualMagnitude, &[None; 4]);
    assert_eq!(s.torques_nm, [0.75, -0.75, 0.0, 0.75]);
    // Small but real coefficients keep their share.
    let s = distribute_torque(
        &[4.0, 1e-6, 0.0, 0.0],
        1.0,
        TorqueDistribution::EqualMagnitude,
        &[None; 4],
    );
    assert!(s.torques_nm[1] > 0.0);
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(800))]

    /// On random irregular layouts (each mount within 0.35 rad and 6 cm of the thesis's), with
    /// the ICR on any wheel and any yaw rate, that wheel neither spins nor takes torque, and
    /// the three others take the same magnitude.
    #[test]
    fn no_torque_at_the_icr_on_random_layouts(
        dg in proptest::array::uniform4(-0.35..0.35f64),
        dl in proptest::array::uniform4(-0.06..0.06f64),
        k in 0usize..4,
        w in proptest::prop_oneof![-3.0..-0.1f64, 0.1..3.0f64],
    ) {
        let gamma = [0.69 + dg[0], 2.44 + dg[1], -2.44 + dg[2], -0.69 + dg[3]];
        let l = dl.map(|d| 0.21 + d);
        let rec = icr_on_wheel(gamma, l, k, w);
        proptest::prop_assert_eq!(rec.wheel_speeds_radps[k], 0.0);
        proptest::prop_assert_eq!(rec.wheel_torques_nm[k], 0.0);
        let others: Vec<f64> = (0..4).filter(|&i| i != k).map(|i| rec.wheel_torques_nm[i].abs()).collect();
        proptest::prop_assert!(others.iter().all(|&t| (t - others[0]).abs() <= 1e-9 * others[0].max(1.0)), "{:?}", others);
    }
}
