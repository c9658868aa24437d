//! Membership degrees against MATLAB's definitions (Fuzzy Logic Toolbox `*mf.m`), computed
//! independently here, and against values printed by scikit-fuzzy.

use braitenberg_fuzzy::{MembershipFunction as Mf, Seq};

use super::common::to_f32;

// ---- Independent reference implementations -----------------------------------------------
// Each one transcribes the MATLAB source literally: start from zeros (or ones) and apply the
// index assignments in MATLAB's order, so the last assignment wins on ties.

/// trimf.m: `y = 0 where x <= a | c <= x; if a ~= b, y = (x-a)/(b-a) where a < x < b;
/// if b ~= c, y = (c-x)/(c-b) where b < x < c; y = 1 where x == b`.
fn ref_trimf(x: f64, a: f64, b: f64, c: f64) -> f64 {
    let mut y = 0.0;
    if a != b && a < x && x < b {
        y = (x - a) / (b - a);
    }
    if b != c && b < x && x < c {
        y = (c - x) / (c - b);
    }
    if x == b {
        y = 1.0;
    }
    y
}

/// trapmf.m: `y1 = 1 where x >= b; 0 where x < a; (x-a)/(b-a) where a <= x < b`;
/// `y2 = 1 where x <= c; 0 where x > d; (d-x)/(d-c) where c < x <= d`; `y = min(y1, y2)`.
fn ref_trapmf(x: f64, a: f64, b: f64, c: f64, d: f64) -> f64 {
    let mut y1 = 0.0;
    if x >= b {
        y1 = 1.0;
    }
    if x < a {
        y1 = 0.0;
    }
    if a <= x && x < b {
        y1 = (x - a) / (b - a);
    }
    let mut y2 = 0.0;
    if x <= c {
        y2 = 1.0;
    }
    if x > d {
        y2 = 0.0;
    }
    if c < x && x <= d {
        y2 = (d - x) / (d - c);
    }
    f64::min(y1, y2)
}

/// gaussmf.m: `exp(-(x - c)^2 / (2 sigma^2))`.
fn ref_gaussmf(x: f64, sigma: f64, c: f64) -> f64 {
    (-(x - c).powi(2) / (2.0 * sigma * sigma)).exp()
}

/// gauss2mf.m: `y1 = gauss(x; s1, c1) where x <= c1 else 1`, `y2 = gauss(x; s2, c2) where
/// x >= c2 else 1`, `y = y1 .* y2`.
fn ref_gauss2mf(x: f64, s1: f64, c1: f64, s2: f64, c2: f64) -> f64 {
    let y1 = if x <= c1 { ref_gaussmf(x, s1, c1) } else { 1.0 };
    let y2 = if x >= c2 { ref_gaussmf(x, s2, c2) } else { 1.0 };
    y1 * y2
}

/// gbellmf.m: `tmp = ((x - c)/a).^2; if tmp == 0 & b == 0, 0.5; elseif tmp == 0 & b < 0, 0;
/// else 1 ./ (1 + tmp.^b)`.
fn ref_gbellmf(x: f64, a: f64, b: f64, c: f64) -> f64 {
    let tmp = ((x - c) / a).powi(2);
    if tmp == 0.0 && b == 0.0 {
        0.5
    } else if tmp == 0.0 && b < 0.0 {
        0.0
    } else {
        1.0 / (1.0 + tmp.powf(b))
    }
}

/// sigmf.m: `1 ./ (1 + exp(-a (x - c)))`.
fn ref_sigmf(x: f64, a: f64, c: f64) -> f64 {
    1.0 / (1.0 + (-a * (x - c)).exp())
}

/// smf.m: `if x0 >= x1, y = x >= (x0+x1)/2; else 0 where x <= x0; 2((x-x0)/(x1-x0))^2 where
/// x0 < x <= mid; 1 - 2((x1-x)/(x1-x0))^2 where mid < x <= x1; 1 where x1 <= x`.
fn ref_smf(x: f64, x0: f64, x1: f64) -> f64 {
    if x0 >= x1 {
        return if x >= (x0 + x1) / 2.0 { 1.0 } else { 0.0 };
    }
    let mid = (x0 + x1) / 2.0;
    let mut y = 0.0;
    if x <= x0 {
        y = 0.0;
    }
    if x0 < x && x <= mid {
        y = 2.0 * ((x - x0) / (x1 - x0)).powi(2);
    }
    if mid < x && x <= x1 {
        y = 1.0 - 2.0 * ((x1 - x) / (x1 - x0)).powi(2);
    }
    if x1 <= x {
        y = 1.0;
    }
    y
}

/// zmf.m: `if x0 >= x1, y = x <= (x0+x1)/2; else 1 where x <= x0; 1 - 2((x-x0)/(x1-x0))^2
/// where x0 < x <= mid; 2((x1-x)/(x1-x0))^2 where mid < x <= x1; 0 where x1 <= x`.
fn ref_zmf(x: f64, x0: f64, x1: f64) -> f64 {
    if x0 >= x1 {
        return if x <= (x0 + x1) / 2.0 { 1.0 } else { 0.0 };
    }
    let mid = (x0 + x1) / 2.0;
    let mut y = 0.0;
    if x <= x0 {
        y = 1.0;
    }
    if x0 < x && x <= mid {
        y = 1.0 - 2.0 * ((x - x0) / (x1 - x0)).powi(2);
    }
    if mid < x && x <= x1 {
        y = 2.0 * ((x1 - x) / (x1 - x0)).powi(2);
    }
    if x1 <= x {
        y = 0.0;
    }
    y
}

/// One MATLAB-parameterised shape: the crate's variant and the reference formula.
struct Case {
    name: &'static str,
    mf: Mf<'static, f64>,
    reference: Box<dyn Fn(f64) -> f64>,
    /// The parameters, which are always probed exactly (ties).
    params: Vec<f64>,
}

fn cases() -> Vec<Case> {
    let mut v: Vec<Case> = Vec::new();
    let mut add = |name, mf, params: &[f64], reference: Box<dyn Fn(f64) -> f64>| {
        v.push(Case {
            name,
            mf,
            reference,
            params: params.to_vec(),
        });
    };
    // trimf [a b c], including vertical edges a == b, b == c.
    for &(a, b, c) in &[
        (3.0, 6.0, 8.0),
        (0.0, 0.0, 2.0),
        (-1.0, 4.0, 4.0),
        (-5.0, -2.5, 1.25),
    ] {
        add(
            "trimf",
            Mf::Triangle {
                left: a,
                peak: b,
                right: c,
            },
            &[a, b, c],
            Box::new(move |x| ref_trimf(x, a, b, c)),
        );
    }
    // trapmf [a b c d], including a == b, c == d, b == c (a triangle) and all equal but a.
    for &(a, b, c, d) in &[
        (1.0, 5.0, 7.0, 8.0),
        (2.0, 2.0, 4.0, 6.0),
        (0.0, 3.0, 6.0, 6.0),
        (0.0, 3.0, 3.0, 6.0),
        (1.0, 1.0, 1.0, 4.0),
    ] {
        add(
            "trapmf",
            Mf::Trapezoid { a, b, c, d },
            &[a, b, c, d],
            Box::new(move |x| ref_trapmf(x, a, b, c, d)),
        );
    }
    for &(sigma, c) in &[(2.0, 5.0), (0.3, -1.0)] {
        add(
            "gaussmf",
            Mf::Gaussian { mean: c, sigma },
            &[c, c + sigma, c - sigma],
            Box::new(move |x| ref_gaussmf(x, sigma, c)),
        );
    }
    // gauss2mf with c1 < c2 (flat top) and c1 > c2 (product below 1 in the middle).
    for &(s1, c1, s2, c2) in &[(1.0, 4.0, 2.0, 6.0), (1.0, 6.0, 0.5, 4.0)] {
        add(
            "gauss2mf",
            Mf::Gaussian2 {
                mean1: c1,
                sigma1: s1,
                mean2: c2,
                sigma2: s2,
            },
            &[c1, c2],
            Box::new(move |x| ref_gauss2mf(x, s1, c1, s2, c2)),
        );
    }
    // gbellmf [a b c], with b > 0, b == 0 and b < 0 (MATLAB's special cases at x == c).
    for &(a, b, c) in &[
        (2.0, 4.0, 6.0),
        (1.5, 0.0, 0.0),
        (1.0, -2.0, 3.0),
        (-2.0, 1.5, 1.0),
    ] {
        add(
            "gbellmf",
            Mf::Bell {
                center: c,
                width: a,
                slope: b,
            },
            &[c, c + a, c - a],
            Box::new(move |x| ref_gbellmf(x, a, b, c)),
        );
    }
    for &(a, c) in &[(2.0, 4.0), (-5.0, 1.0), (0.0, 3.0)] {
        add(
            "sigmf",
            Mf::Sigmoid {
                center: c,
                slope: a,
            },
            &[c],
            Box::new(move |x| ref_sigmf(x, a, c)),
        );
    }
    // dsigmf.m: `abs(sigmf(x, [a1 c1]) - sigmf(x, [a2 c2]))`; the second case is negative
    // without the abs.
    for &(a1, c1, a2, c2) in &[(5.0, 2.0, 5.0, 7.0), (1.0, 6.0, 3.0, 2.0)] {
        add(
            "dsigmf",
            Mf::SigmoidDifference {
                slope1: a1,
                center1: c1,
                slope2: a2,
                center2: c2,
            },
            &[c1, c2],
            Box::new(move |x| (ref_sigmf(x, a1, c1) - ref_sigmf(x, a2, c2)).abs()),
        );
    }
    // psigmf.m: `sigmf(x, [a1 c1]) .* sigmf(x, [a2 c2])`.
    for &(a1, c1, a2, c2) in &[(2.0, 3.0, -5.0, 8.0), (1.0, 0.0, 1.0, 4.0)] {
        add(
            "psigmf",
            Mf::SigmoidProduct {
                slope1: a1,
                center1: c1,
                slope2: a2,
                center2: c2,
            },
            &[c1, c2],
            Box::new(move |x| ref_sigmf(x, a1, c1) * ref_sigmf(x, a2, c2)),
        );
    }
    // smf / zmf, including the step cases x0 == x1 and x0 > x1.
    for &(x0, x1) in &[(1.0, 8.0), (-2.0, 0.5), (3.0, 3.0), (4.0, 2.0)] {
        add(
            "smf",
            Mf::SShape { start: x0, end: x1 },
            &[x0, x1, (x0 + x1) / 2.0],
            Box::new(move |x| ref_smf(x, x0, x1)),
        );
        add(
            "zmf",
            Mf::ZShape { start: x0, end: x1 },
            &[x0, x1, (x0 + x1) / 2.0],
            Box::new(move |x| ref_zmf(x, x0, x1)),
        );
    }
    // pimf.m: `smf(x, [a b]) .* zmf(x, [c d])`, including b == c and steps a == b.
    for &(a, b, c, d) in &[
        (1.0, 4.0, 5.0, 10.0),
        (0.0, 2.0, 2.0, 4.0),
        (1.0, 1.0, 3.0, 3.0),
    ] {
        add(
            "pimf",
            Mf::PiShape { a, b, c, d },
            &[a, b, c, d, (a + b) / 2.0, (c + d) / 2.0],
            Box::new(move |x| ref_smf(x, a, b) * ref_zmf(x, c, d)),
        );
    }
    v
}

#[test]
fn every_matlab_shape_matches_its_reference_on_a_grid_and_at_its_parameters() {
    let mut checked = 0;
    for case in cases() {
        let mut xs: Vec<f64> = (0..=400).map(|i| -10.0 + 0.05 * f64::from(i)).collect();
        for &p in &case.params {
            xs.extend([p, p - 1e-9, p + 1e-9, p.next_up(), p.next_down()]);
        }
        xs.extend([-1e12, 1e12, f64::MAX, f64::MIN]);
        for &x in &xs {
            let got = case.mf.degree(x);
            let want = (case.reference)(x);
            assert!(
                (got - want).abs() <= 1e-13,
                "{} {:?} at x = {x}: got {got}, MATLAB formula {want}",
                case.name,
                case.mf
            );
            assert!((0.0..=1.0).contains(&got));
            checked += 1;
        }
    }
    assert!(checked > 10_000);
}

/// Each `(shape, x, degree)`: the shape's degree at `x` is that degree within 1e-12.
fn assert_degrees(table: &[(Mf<'_, f64>, f64, f64)]) {
    for (mf, x, want) in table {
        assert!(
            (mf.degree(*x) - want).abs() < 1e-12,
            "{mf:?} at {x}: {} != {want}",
            mf.degree(*x)
        );
    }
}

#[test]
fn ties_and_vertical_edges_by_hand() {
    // (shape, x, degree by hand)
    let table: &[(Mf<'static, f64>, f64, f64)] = &[
        // trimf: x == b is 1 even on a vertical edge; the feet are 0.
        (tri(3.0, 6.0, 8.0), 3.0, 0.0),
        (tri(3.0, 6.0, 8.0), 6.0, 1.0),
        (tri(3.0, 6.0, 8.0), 8.0, 0.0),
        (tri(3.0, 6.0, 8.0), 4.5, 0.5),
        (tri(3.0, 6.0, 8.0), 7.5, 0.25),
        (tri(0.0, 0.0, 2.0), 0.0, 1.0),
        (tri(0.0, 0.0, 2.0), -1e-12, 0.0),
        (tri(0.0, 0.0, 2.0), 0.5, 0.75),
        (tri(0.0, 2.0, 2.0), 2.0, 1.0),
        (tri(0.0, 2.0, 2.0), 2.0 + 1e-12, 0.0),
        // trapmf: vertical edges a == b and c == d are 1 at the edge.
        (trap(2.0, 2.0, 4.0, 6.0), 2.0, 1.0),
        (trap(2.0, 2.0, 4.0, 6.0), 1.999, 0.0),
        (trap(2.0, 2.0, 4.0, 6.0), 5.0, 0.5),
        (trap(0.0, 3.0, 6.0, 6.0), 6.0, 1.0),
        (trap(0.0, 3.0, 6.0, 6.0), 6.0001, 0.0),
        (trap(0.0, 3.0, 6.0, 6.0), 0.0, 0.0),
        (trap(0.0, 3.0, 6.0, 6.0), 1.5, 0.5),
        // smf / zmf / pimf at the feet, the midpoint and the shoulders.
        (
            Mf::SShape {
                start: 1.0,
                end: 5.0,
            },
            1.0,
            0.0,
        ),
        (
            Mf::SShape {
                start: 1.0,
                end: 5.0,
            },
            2.0,
            0.125,
        ),
        (
            Mf::SShape {
                start: 1.0,
                end: 5.0,
            },
            3.0,
            0.5,
        ),
        (
            Mf::SShape {
                start: 1.0,
                end: 5.0,
            },
            4.0,
            0.875,
        ),
        (
            Mf::SShape {
                start: 1.0,
                end: 5.0,
            },
            5.0,
            1.0,
        ),
        (
            Mf::ZShape {
                start: 1.0,
                end: 5.0,
            },
            1.0,
            1.0,
        ),
        (
            Mf::ZShape {
                start: 1.0,
                end: 5.0,
            },
            2.0,
            0.875,
        ),
        (
            Mf::ZShape {
                start: 1.0,
                end: 5.0,
            },
            3.0,
            0.5,
        ),
        (
            Mf::ZShape {
                start: 1.0,
                end: 5.0,
            },
            4.0,
            0.125,
        ),
        (
            Mf::ZShape {
                start: 1.0,
                end: 5.0,
            },
            5.0,
            0.0,
        ),
        // smf/zmf with x0 >= x1: a step at the midpoint, both 1 exactly at it.
        (
            Mf::SShape {
                start: 4.0,
                end: 2.0,
            },
            3.0,
            1.0,
        ),
        (
            Mf::SShape {
                start: 4.0,
                end: 2.0,
            },
            2.999,
            0.0,
        ),
        (
            Mf::ZShape {
                start: 4.0,
                end: 2.0,
            },
            3.0,
            1.0,
        ),
        (
            Mf::ZShape {
                start: 4.0,
                end: 2.0,
            },
            3.001,
            0.0,
        ),
        (
            Mf::SShape {
                start: 3.0,
                end: 3.0,
            },
            3.0,
            1.0,
        ),
        (
            Mf::SShape {
                start: 3.0,
                end: 3.0,
            },
            2.9,
            0.0,
        ),
        (
            Mf::ZShape {
                start: 3.0,
                end: 3.0,
            },
            3.0,
            1.0,
        ),
        (
            Mf::ZShape {
                start: 3.0,
                end: 3.0,
            },
            3.1,
            0.0,
        ),
        // pimf [1 1 3 3]: the product of two steps is 1 on [1, 3].
        (
            Mf::PiShape {
                a: 1.0,
                b: 1.0,
                c: 3.0,
                d: 3.0,
            },
            1.0,
            1.0,
        ),
        (
            Mf::PiShape {
                a: 1.0,
                b: 1.0,
                c: 3.0,
                d: 3.0,
            },
            3.0,
            1.0,
        ),
        (
            Mf::PiShape {
                a: 1.0,
                b: 1.0,
                c: 3.0,
                d: 3.0,
            },
            3.5,
            0.0,
        ),
        // gbellmf special cases at x == c.
        (
            Mf::Bell {
                center: 2.0,
                width: 1.0,
                slope: 0.0,
            },
            2.0,
            0.5,
        ),
        (
            Mf::Bell {
                center: 2.0,
                width: 1.0,
                slope: -1.0,
            },
            2.0,
            0.0,
        ),
        (
            Mf::Bell {
                center: 2.0,
                width: 1.0,
                slope: 3.0,
            },
            3.0,
            0.5,
        ),
        // sigmf: 0.5 at the centre, slope 0 is 0.5 everywhere.
        (
            Mf::Sigmoid {
                center: 4.0,
                slope: 7.0,
            },
            4.0,
            0.5,
        ),
        (
            Mf::Sigmoid {
                center: 4.0,
                slope: 0.0,
            },
            -100.0,
            0.5,
        ),
        // gauss2mf: exactly 1 between the means.
        (
            Mf::Gaussian2 {
                mean1: 1.0,
                sigma1: 1.0,
                mean2: 3.0,
                sigma2: 1.0,
            },
            2.0,
            1.0,
        ),
        (
            Mf::Gaussian2 {
                mean1: 1.0,
                sigma1: 1.0,
                mean2: 3.0,
                sigma2: 1.0,
            },
            3.0,
            1.0,
        ),
    ];
    assert_degrees(table);
}

#[test]
fn non_matlab_shapes_by_hand() {
    let pts = [(0.0, 0.2), (2.0, 1.0), (2.0, 0.4), (4.0, 0.0)];
    let pwl = Mf::PiecewiseLinear {
        points: Seq::borrowed(&pts),
    };
    let table: &[(Mf<'_, f64>, f64, f64)] = &[
        (
            Mf::Ramp {
                start: 2.0,
                end: 6.0,
            },
            1.0,
            0.0,
        ),
        (
            Mf::Ramp {
                start: 2.0,
                end: 6.0,
            },
            2.0,
            0.0,
        ),
        (
            Mf::Ramp {
                start: 2.0,
                end: 6.0,
            },
            3.0,
            0.25,
        ),
        (
            Mf::Ramp {
                start: 2.0,
                end: 6.0,
            },
            6.0,
            1.0,
        ),
        (
            Mf::Ramp {
                start: 2.0,
                end: 6.0,
            },
            60.0,
            1.0,
        ),
        (
            Mf::Ramp {
                start: 6.0,
                end: 2.0,
            },
            3.0,
            0.75,
        ),
        (
            Mf::Ramp {
                start: 6.0,
                end: 2.0,
            },
            6.0,
            0.0,
        ),
        (
            Mf::Ramp {
                start: 6.0,
                end: 2.0,
            },
            -6.0,
            1.0,
        ),
        (
            Mf::Rectangle {
                start: 1.0,
                end: 2.0,
            },
            1.0,
            1.0,
        ),
        (
            Mf::Rectangle {
                start: 1.0,
                end: 2.0,
            },
            0.99,
            0.0,
        ),
        (
            Mf::Rectangle {
                start: 1.0,
                end: 2.0,
            },
            2.0,
            1.0,
        ),
        (Mf::Singleton { value: 3.0 }, 3.0, 1.0),
        (Mf::Singleton { value: 3.0 }, 3.0000001, 0.0),
        (
            Mf::Trapezoid {
                a: f64::NEG_INFINITY,
                b: f64::NEG_INFINITY,
                c: 1.0,
                d: 3.0,
            },
            -1e300,
            1.0,
        ),
        (
            Mf::Trapezoid {
                a: f64::NEG_INFINITY,
                b: f64::NEG_INFINITY,
                c: 1.0,
                d: 3.0,
            },
            2.5,
            0.25,
        ),
        (
            Mf::Trapezoid {
                a: 1.0,
                b: 3.0,
                c: f64::INFINITY,
                d: f64::INFINITY,
            },
            1e300,
            1.0,
        ),
        (pwl.clone(), -5.0, 0.2),
        (pwl.clone(), 1.0, 0.6),
        // The vertical edge at x = 2: the larger degree counts.
        (pwl.clone(), 2.0, 1.0),
        (pwl.clone(), 3.0, 0.2),
        (pwl.clone(), 9.0, 0.0),
        (Mf::Constant { value: 3.0 }, 3.0, 0.0),
    ];
    assert_degrees(table);
}

/// Values printed by scikit-fuzzy 0.5.0 (numpy 1.26.4), `repr(float(y))`, at
/// `x = [-2, 0, 1, 2.5, 3, 4, 4.5, 5, 6, 7.25, 8, 10]`, with the calls
/// `trimf(x, [1, 4, 8])`, `trapmf(x, [0, 2.5, 4.5, 8])`, `gaussmf(x, 4, 1.5)`,
/// `gauss2mf(x, 2.5, 1, 6, 2)`, `gbellmf(x, 2, 3, 4)`, `sigmf(x, 4, 1.5)`,
/// `dsigmf(x, 2.5, 2, 7.25, 3)`, `psigmf(x, 2.5, 2, 7.25, -3)`, `smf(x, 1, 8)`,
/// `zmf(x, 1, 8)`, `pimf(x, 0, 3, 5, 10)` (skfuzzy orders sigmoid parameters centre first).
///
/// Differences from MATLAB (and so from this crate), none of which these cases touch:
/// skfuzzy's `dsigmf` has no `abs` (it goes negative when the second sigmoid is larger; the
/// `dsigmf_is_absolute` test covers that), and its `smf`/`zmf` assert `a <= b` and divide by
/// zero at `a == b`, where MATLAB (and this crate) switch to a step at the midpoint. Its
/// `smf` also uses `<=` on both sides of the midpoint (the same value there, so no
/// difference).
#[test]
fn scikit_fuzzy_reference_values() {
    const XS: [f64; 12] = [
        -2.0, 0.0, 1.0, 2.5, 3.0, 4.0, 4.5, 5.0, 6.0, 7.25, 8.0, 10.0,
    ];
    let table: &[(&str, Mf<'static, f64>, [f64; 12])] = &[
        (
            "trimf",
            Mf::Triangle {
                left: 1.0,
                peak: 4.0,
                right: 8.0,
            },
            [
                0.0,
                0.0,
                0.0,
                0.5,
                0.6666666666666666,
                1.0,
                0.875,
                0.75,
                0.5,
                0.1875,
                0.0,
                0.0,
            ],
        ),
        (
            "trimf",
            Mf::Triangle {
                left: 3.0,
                peak: 3.0,
                right: 6.0,
            },
            [
                0.0,
                0.0,
                0.0,
                0.0,
                1.0,
                0.6666666666666666,
                0.5,
                0.3333333333333333,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
        ),
        (
            "trimf",
            Mf::Triangle {
                left: 0.0,
                peak: 5.0,
                right: 5.0,
            },
            [0.0, 0.0, 0.2, 0.5, 0.6, 0.8, 0.9, 1.0, 0.0, 0.0, 0.0, 0.0],
        ),
        (
            "trapmf",
            Mf::Trapezoid {
                a: 0.0,
                b: 2.5,
                c: 4.5,
                d: 8.0,
            },
            [
                0.0,
                0.0,
                0.4,
                1.0,
                1.0,
                1.0,
                1.0,
                0.8571428571428571,
                0.5714285714285714,
                0.21428571428571427,
                0.0,
                0.0,
            ],
        ),
        (
            "trapmf",
            Mf::Trapezoid {
                a: 1.0,
                b: 1.0,
                c: 5.0,
                d: 5.0,
            },
            [0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0],
        ),
        (
            "gaussmf",
            Mf::Gaussian {
                mean: 4.0,
                sigma: 1.5,
            },
            [
                0.0003354626279025118,
                0.02856550078455038,
                0.13533528323661267,
                0.6065306597126334,
                0.8007374029168081,
                1.0,
                0.9459594689067654,
                0.8007374029168081,
                0.41111229050718745,
                0.0956344448325386,
                0.02856550078455038,
                0.0003354626279025118,
            ],
        ),
        (
            "gauss2mf",
            Mf::Gaussian2 {
                mean1: 2.5,
                sigma1: 1.0,
                mean2: 6.0,
                sigma2: 2.0,
            },
            [
                4.006529739295107e-05,
                0.04393693362340741,
                0.32465246735834974,
                1.0,
                1.0,
                1.0,
                1.0,
                1.0,
                1.0,
                0.8225775623986646,
                0.6065306597126334,
                0.13533528323661267,
            ],
        ),
        (
            "gbellmf",
            Mf::Bell {
                center: 4.0,
                width: 2.0,
                slope: 3.0,
            },
            [
                0.0013698630136986301,
                0.015384615384615385,
                0.0807061790668348,
                0.8489119170984456,
                0.9846153846153847,
                1.0,
                0.9997559189650964,
                0.9846153846153847,
                0.5,
                0.051512364134626516,
                0.015384615384615385,
                0.0013698630136986301,
            ],
        ),
        (
            "sigmf",
            Mf::Sigmoid {
                center: 4.0,
                slope: 1.5,
            },
            [
                0.00012339457598623172,
                0.0024726231566347743,
                0.01098694263059318,
                0.09534946489910949,
                0.18242552380635632,
                0.5,
                0.679178699175393,
                0.8175744761936437,
                0.9525741268224334,
                0.9924227587321393,
                0.9975273768433653,
                0.9998766054240137,
            ],
        ),
        (
            "sigmf",
            Mf::Sigmoid {
                center: 5.0,
                slope: -2.0,
            },
            [
                0.9999991684719722,
                0.9999546021312976,
                0.9996646498695336,
                0.9933071490757153,
                0.9820137900379085,
                0.8807970779778825,
                0.7310585786300049,
                0.5,
                0.11920292202211755,
                0.01098694263059318,
                0.0024726231566347743,
                4.5397868702434395e-05,
            ],
        ),
        (
            "dsigmf",
            Mf::SigmoidDifference {
                slope1: 2.0,
                center1: 2.5,
                slope2: 3.0,
                center2: 7.25,
            },
            [
                0.00012339457509840518,
                0.006692850566110063,
                0.047425865983433804,
                0.49999935240520177,
                0.7310556763180197,
                0.9525158355567722,
                0.9817525997188127,
                0.9921376388106597,
                0.9761115788955738,
                0.4999251537724895,
                0.0953327634772615,
                0.0002608844168686675,
            ],
        ),
        (
            "psigmf",
            Mf::SigmoidProduct {
                slope1: 2.0,
                center1: 2.5,
                slope2: -3.0,
                center2: 7.25,
            },
            [
                0.0001233945759861222,
                0.0066928509218876445,
                0.04742587283637874,
                0.49999967620260083,
                0.7310564568699303,
                0.9525186000709448,
                0.9817572975427321,
                0.9921454661685182,
                0.9761325124558745,
                0.49996257688624474,
                0.09534787242747324,
                0.00026119023919701914,
            ],
        ),
        (
            "smf",
            Mf::SShape {
                start: 1.0,
                end: 8.0,
            },
            [
                0.0,
                0.0,
                0.0,
                0.09183673469387754,
                0.16326530612244897,
                0.36734693877551017,
                0.5,
                0.6326530612244898,
                0.8367346938775511,
                0.9770408163265306,
                1.0,
                1.0,
            ],
        ),
        (
            "zmf",
            Mf::ZShape {
                start: 1.0,
                end: 8.0,
            },
            [
                1.0,
                1.0,
                1.0,
                0.9081632653061225,
                0.8367346938775511,
                0.6326530612244898,
                0.5,
                0.36734693877551017,
                0.16326530612244897,
                0.022959183673469385,
                0.0,
                0.0,
            ],
        ),
        (
            "pimf",
            Mf::PiShape {
                a: 0.0,
                b: 3.0,
                c: 5.0,
                d: 10.0,
            },
            [
                0.0,
                0.0,
                0.2222222222222222,
                0.9444444444444444,
                1.0,
                1.0,
                1.0,
                1.0,
                0.9199999999999999,
                0.595,
                0.32000000000000006,
                0.0,
            ],
        ),
    ];
    for (name, mf, want) in table {
        for (x, w) in XS.iter().zip(want) {
            let got = mf.degree(*x);
            assert!(
                (got - w).abs() < 1e-14,
                "{name} {mf:?} at {x}: {got} vs skfuzzy {w}"
            );
        }
    }
}

/// MATLAB's dsigmf takes the absolute value; skfuzzy 0.5.0 `dsigmf(x, 6, 1, 2, 3)` would
/// give `sigmf(x, 6, 1) - sigmf(x, 2, 3)`, negative where the second sigmoid is larger.
#[test]
fn dsigmf_is_absolute() {
    let mf = Mf::SigmoidDifference {
        slope1: 1.0,
        center1: 6.0,
        slope2: 3.0,
        center2: 2.0,
    };
    let x = 4.0;
    let s1 = 1.0 / (1.0 + (-(4.0f64 - 6.0)).exp()); // 0.1192...
    let s2 = 1.0 / (1.0 + (-3.0f64 * 2.0).exp()); // 0.9975...
    assert!(s1 - s2 < -0.8);
    assert!((mf.degree(x) - (s2 - s1)).abs() < 1e-15);
}

#[test]
fn f32_degrees_agree_with_f64() {
    for case in cases() {
        let mf32 = to_f32(&case.mf);
        for i in 0..=200 {
            let x = -10.0 + 0.1 * f64::from(i);
            let (a, b) = (f64::from(mf32.degree(x as f32)), case.mf.degree(x));
            // Steps (smf with x0 >= x1) may flip at a rounded threshold; skip exact ties.
            if case.params.iter().any(|p| (p - x).abs() < 1e-6) {
                continue;
            }
            assert!(
                (a - b).abs() < 2e-5,
                "{} at {x}: f32 {a} vs f64 {b}",
                case.name
            );
        }
    }
}

const fn tri(left: f64, peak: f64, right: f64) -> Mf<'static, f64> {
    Mf::Triangle { left, peak, right }
}

const fn trap(a: f64, b: f64, c: f64, d: f64) -> Mf<'static, f64> {
    Mf::Trapezoid { a, b, c, d }
}
