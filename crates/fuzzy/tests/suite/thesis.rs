//! The systems of Şirin (2005) behave as the thesis describes.

use braitenberg_fuzzy::{FixedScratch, FuzzySystem, Scratch, thesis};

use super::common::{assert_close, thesis_systems};

fn eval(s: &FuzzySystem<'static, f64>, inputs: &[f64]) -> Vec<f64> {
    s.evaluate_to_vec(inputs).unwrap()
}

/// Section 3.2 worked by hand. `left = 8`: close = 12/20 = 0.6, far = 0.4; `right = 20`:
/// close = 0, far = 1. Rule 2 (left close, right far -> right) fires at 0.6, rule 3 (both far ->
/// straight) at 0.4, rule 1 at 0. On the universe [-pi/2, pi/2] the `right` set
/// Tri(-pi, -pi/2, 0) shows its falling half, clipped at 0.6; `straight` is Tri(-0.15, 0, 0.15)
/// clipped at 0.4.
#[test]
fn two_sensor_example_matches_the_thesis() {
    let s = thesis::two_sensor_example::<f64>().unwrap();
    let v = eval(&s, &[8.0, 20.0])[0];
    assert_close(v, -0.8686, 5e-5, "left 8, right 20");
    assert!((v + 0.87).abs() < 0.005);
    // Independent integral of max(min(0.6, right(x)), min(0.4, straight(x))) on 10^6 cells.
    let pi = core::f64::consts::PI;
    let right = |x: f64| {
        if x <= -pi / 2.0 {
            ((x + pi) / (pi / 2.0)).max(0.0)
        } else {
            (-x / (pi / 2.0)).max(0.0)
        }
    };
    let straight = |x: f64| (1.0 - x.abs() / 0.15).max(0.0);
    let n = 1_000_000;
    let h = pi / f64::from(n);
    let (mut a, mut m) = (0.0, 0.0);
    for i in 0..n {
        let x = -pi / 2.0 + (f64::from(i) + 0.5) * h;
        let y = right(x).min(0.6).max(straight(x).min(0.4));
        a += y;
        m += x * y;
    }
    assert_close(v, m / a, 1e-9, "independent centroid");
    // Mirrored.
    let w = eval(&s, &[20.0, 8.0])[0];
    assert_close(w, 0.8686, 5e-5, "left 20, right 8");
    assert_close(w, -v, 1e-12, "mirror");
    // Both far: straight ahead.
    assert_close(eval(&s, &[20.0, 20.0])[0], 0.0, 1e-12, "both far");
}

#[test]
fn obstacle_avoidance_turns_away() {
    let s = thesis::obstacle_avoidance::<f64>().unwrap();
    // Everything far: straight ahead.
    assert_close(eval(&s, &[10.0; 6])[0], 0.0, 1e-12, "all far");
    assert_close(
        eval(&s, &[6.0; 6])[0],
        0.0,
        1e-12,
        "all beyond the far shoulders",
    );
    // A near obstacle seen by one left sonar: turn right (negative).
    for (i, near) in [(0, 0.3), (1, 0.5), (2, 1.0)] {
        let mut x = [10.0; 6];
        x[i] = near;
        let v = eval(&s, &x)[0];
        assert!(v < -0.2, "left sonar {i} near: {v}");
        // And by the mirrored right sonar: turn left.
        let mut y = [10.0; 6];
        y[5 - i] = near;
        let w = eval(&s, &y)[0];
        assert!(w > 0.2, "right sonar {} near: {w}", 5 - i);
        assert_close(w, -v, 1e-12, "mirror");
    }
    // Closer is a harder turn (front-left sonar).
    let at = |d: f64| eval(&s, &[10.0, 10.0, d, 10.0, 10.0, 10.0])[0];
    assert!(at(0.5) < at(2.0) && at(2.0) < at(4.0) && at(4.0) < at(6.0) + 1e-12);
    // Obstacles on the left side and far on the right: clearly right.
    assert!(eval(&s, &[0.6, 1.0, 3.0, 10.0, 10.0, 10.0])[0] < -0.2);
    assert!(eval(&s, &[10.0, 10.0, 10.0, 3.0, 1.0, 0.6])[0] > 0.2);
    // Out-of-range readings are clamped to the sonar range.
    assert_eq!(eval(&s, &[25.0; 6]), eval(&s, &[10.0; 6]));
}

#[test]
fn move_to_goal_slows_near_the_goal() {
    for s in [
        thesis::move_to_goal::<f64>().unwrap(),
        thesis::move_to_goal_clear_ahead::<f64>().unwrap(),
    ] {
        let near = eval(&s, &[0.2, 0.0]);
        let mid = eval(&s, &[3.0, 0.0]);
        let far = eval(&s, &[15.0, 0.0]);
        assert!(near[0] < 0.2, "{}: near speed {}", s.name(), near[0]);
        assert!(far[0] > 0.7, "{}: far speed {}", s.name(), far[0]);
        assert!(
            near[0] < mid[0] && mid[0] < far[0] + 1e-12,
            "{near:?} {mid:?} {far:?}"
        );
        // Monotone in the distance.
        let mut prev = -1.0;
        for i in 0..=40 {
            let v = eval(&s, &[0.5 * f64::from(i), 0.0])[0];
            assert!(
                v >= prev - 1e-12,
                "{}: speed drops at {}",
                s.name(),
                0.5 * f64::from(i)
            );
            prev = v;
        }
        // Goal straight ahead: no steer; to the left (positive bearing): steer left; right: right.
        assert_close(eval(&s, &[5.0, 0.0])[1], 0.0, 1e-12, "ahead");
        assert!(eval(&s, &[5.0, 1.5])[1] > 0.3);
        assert!(eval(&s, &[5.0, -1.5])[1] < -0.3);
        assert_close(
            eval(&s, &[5.0, 1.5])[1],
            -eval(&s, &[5.0, -1.5])[1],
            1e-12,
            "mirror",
        );
    }
    // The wide "ahead" keeps going straight for a bearing of 0.4, the narrow one turns.
    let narrow = eval(&thesis::move_to_goal::<f64>().unwrap(), &[5.0, 0.4])[1];
    let wide = eval(
        &thesis::move_to_goal_clear_ahead::<f64>().unwrap(),
        &[5.0, 0.4],
    )[1];
    assert!(
        narrow > 0.3 && wide.abs() < 1e-12,
        "narrow {narrow}, wide {wide}"
    );
}

#[test]
fn wall_following_keeps_its_distance() {
    let s = thesis::wall_following::<f64>().unwrap();
    // Wall on the right at the normal 1 m, nothing ahead or left: keep going.
    assert_close(
        eval(&s, &[10.0, 10.0, 1.0])[0],
        0.0,
        1e-12,
        "right wall normal",
    );
    assert_close(
        eval(&s, &[10.0, 1.0, 10.0])[0],
        0.0,
        1e-12,
        "left wall normal",
    );
    // Too close to the right wall: turn left (away); to the left wall: turn right.
    let r = eval(&s, &[10.0, 10.0, 0.3])[0];
    let l = eval(&s, &[10.0, 0.3, 10.0])[0];
    assert!(r > 0.3, "right wall too close: {r}");
    assert!(l < -0.3, "left wall too close: {l}");
    assert_close(r, -l, 1e-12, "mirror");
    // Drifting away from the right wall (far): turn back towards it (right).
    assert!(eval(&s, &[10.0, 10.0, 1.75])[0] < -0.3);
    // Both walls normal: keep.
    assert_close(eval(&s, &[10.0, 1.0, 1.0])[0], 0.0, 1e-12, "corridor");
}

/// The same answers with a `FixedScratch` sized by the requirements.
#[test]
fn fixed_scratch_fits_every_thesis_system() {
    let systems = thesis_systems();
    for s in &systems {
        let req = s.requirements();
        assert!(
            req.reals() <= 128 && req.pairs <= 64 && req.implied() <= 32 && req.outputs <= 2,
            "{req:?}"
        );
        let mut fixed = FixedScratch::<f64, 128, 64, 32, 2>::new();
        let mut scratch = Scratch::new(s);
        let n = s.inputs().len();
        let mut a = vec![0.0; s.outputs().len()];
        let mut b = a.clone();
        for k in 0..50 {
            let x: Vec<f64> = (0..n)
                .map(|i| f64::from((k * 7 + i as i32 * 3) % 23) * 0.45 - 1.0)
                .collect();
            s.evaluate(&x, &mut fixed, &mut a).unwrap();
            s.evaluate(&x, &mut scratch, &mut b).unwrap();
            assert_eq!(a, b, "{} at {x:?}", s.name());
        }
    }
}
