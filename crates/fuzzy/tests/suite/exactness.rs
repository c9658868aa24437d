//! The exact centroid, bisector and maxima against numerical integration and known answers.

use braitenberg_fuzzy::{
    Defuzzifier, FuzzySystem, MembershipFunction as Mf, Real, SNorm, Scratch, Seq, TNorm,
};
use proptest::prelude::*;

use super::common::{assert_close, direct_system, eval1, rect, to_f32, trap, tri};

const N: usize = 100_000;

/// Midpoint-rule area and moment of the aggregated set on `[lo, hi]` with `n` cells.
fn integrate(
    s: &FuzzySystem<'static, f64>,
    sc: &Scratch<f64>,
    lo: f64,
    hi: f64,
    n: usize,
) -> (f64, f64) {
    let h = (hi - lo) / n as f64;
    let (mut a, mut m) = (0.0, 0.0);
    for i in 0..n {
        let x = lo + (i as f64 + 0.5) * h;
        let y = s.aggregated_degree(sc, 0, x).unwrap();
        a += y;
        m += x * y;
    }
    (a * h, m * h)
}

/// The numerical bisector: the midpoint-rule cumulative area on `n` cells, refined with 1000
/// midpoints inside the cell where it passes half the total.
fn numeric_bisector(
    s: &FuzzySystem<'static, f64>,
    sc: &Scratch<f64>,
    lo: f64,
    hi: f64,
    n: usize,
) -> f64 {
    let h = (hi - lo) / n as f64;
    let deg = |x: f64| s.aggregated_degree(sc, 0, x).unwrap();
    let ys: Vec<f64> = (0..n).map(|i| deg(lo + (i as f64 + 0.5) * h)).collect();
    let half = ys.iter().sum::<f64>() * h / 2.0;
    let mut cum = 0.0;
    for (i, &y) in ys.iter().enumerate() {
        if y > 0.0 && cum + y * h >= half {
            let left = lo + i as f64 * h;
            let sub = 1000;
            let hs = h / f64::from(sub);
            let mut c2 = cum;
            for j in 0..sub {
                let xj = left + (f64::from(j) + 0.5) * hs;
                let yj = deg(xj);
                if yj > 0.0 && c2 + yj * hs >= half {
                    return left + f64::from(j) * hs + (half - c2) / yj;
                }
                c2 += yj * hs;
            }
            return left + h;
        }
        cum += y * h;
    }
    hi
}

const IMPLICATIONS: [TNorm; 2] = [TNorm::Minimum, TNorm::AlgebraicProduct];
const AGGREGATIONS: [SNorm; 3] = [SNorm::Maximum, SNorm::BoundedSum, SNorm::AlgebraicSum];

/// Continuous piecewise-linear shapes, mostly inside `[0, 10]`, none steeper than 1 / 1.2.
fn continuous_shape() -> impl Strategy<Value = Mf<'static, f64>> {
    prop_oneof![
        (-2.0..10.0f64, 1.2..5.0f64, 1.2..5.0f64).prop_map(|(a, w1, w2)| Mf::Triangle {
            left: a,
            peak: a + w1,
            right: a + w1 + w2
        }),
        (-2.0..9.0f64, 1.2..4.0f64, 0.0..4.0f64, 1.2..4.0f64).prop_map(|(a, w1, w2, w3)| {
            Mf::Trapezoid {
                a,
                b: a + w1,
                c: a + w1 + w2,
                d: a + w1 + w2 + w3,
            }
        }),
        (0.0..9.0f64, 1.2..4.0f64, any::<bool>()).prop_map(|(c, w, left)| if left {
            Mf::Trapezoid {
                a: f64::NEG_INFINITY,
                b: f64::NEG_INFINITY,
                c,
                d: c + w,
            }
        } else {
            Mf::Trapezoid {
                a: c,
                b: c + w,
                c: f64::INFINITY,
                d: f64::INFINITY,
            }
        }),
        (-1.0..10.0f64, 1.2..6.0f64, any::<bool>()).prop_map(|(a, w, up)| if up {
            Mf::Ramp {
                start: a,
                end: a + w,
            }
        } else {
            Mf::Ramp {
                start: a + w,
                end: a,
            }
        }),
        (
            -1.0..6.0f64,
            proptest::collection::vec((1.2..3.0f64, 0.0..=1.0f64), 2..6)
        )
            .prop_map(|(x0, steps)| {
                let mut x = x0;
                let pts: Vec<(f64, f64)> = steps
                    .into_iter()
                    .map(|(dx, y)| {
                        x += dx;
                        (x, y)
                    })
                    .collect();
                Mf::PiecewiseLinear {
                    points: Seq::Owned(pts),
                }
            }),
        // Rectangles whose edges lie on the integration grid (multiples of 1/4), so the
        // midpoint rule sees their jumps exactly.
        (0u8..36, 4u8..20).prop_map(|(s, w)| Mf::Rectangle {
            start: f64::from(s) / 4.0,
            end: (f64::from(s) + f64::from(w)) / 4.0
        }),
    ]
}

#[derive(Debug, Clone)]
struct Case {
    terms: Vec<Mf<'static, f64>>,
    /// (term index, negated, firing level)
    rules: Vec<(usize, bool, f64)>,
    implication: usize,
    aggregation: usize,
}

fn case() -> impl Strategy<Value = Case> {
    (
        proptest::collection::vec(continuous_shape(), 1..5),
        proptest::collection::vec(
            (0usize..8, proptest::bool::weighted(0.2), 0.05..=1.0f64),
            1..7,
        ),
        0usize..2,
        0usize..3,
    )
        .prop_map(|(terms, rules, implication, aggregation)| {
            let n = terms.len();
            Case {
                rules: rules
                    .into_iter()
                    .map(|(t, neg, l)| (t % n, neg, l))
                    .collect(),
                terms,
                implication,
                aggregation,
            }
        })
}

/// More than 12 active implied sets (the limit of the cursor sweeps), so the general
/// breakpoint sweep runs.
fn many_sets_case() -> impl Strategy<Value = Case> {
    (
        proptest::collection::vec(continuous_shape(), 13..16),
        proptest::collection::vec(
            (0usize..16, proptest::bool::weighted(0.3), 0.05..=1.0f64),
            13..20,
        ),
        0usize..2,
        0usize..3,
    )
        .prop_map(|(terms, rules, implication, aggregation)| {
            let n = terms.len();
            Case {
                // Every term used at least once, so Maximum has more than 12 slots too.
                rules: rules
                    .into_iter()
                    .enumerate()
                    .map(|(i, (t, neg, l))| (if i < n { i } else { t % n }, neg, l))
                    .collect(),
                terms,
                implication,
                aggregation,
            }
        })
}

/// The case's system on `[0, 10]` with `terms` (the case's shapes in `T`).
fn build_with<T: Real>(
    case: &Case,
    terms: &[Mf<'static, T>],
    defuzzifier: Defuzzifier,
) -> FuzzySystem<'static, T> {
    let rules: Vec<(usize, &str)> = case
        .rules
        .iter()
        .map(|&(t, neg, _)| (t, if neg { "not" } else { "" }))
        .collect();
    direct_system(
        (T::ZERO, T::from_f64(10.0)),
        terms,
        &rules,
        IMPLICATIONS[case.implication],
        AGGREGATIONS[case.aggregation],
        defuzzifier,
        1000,
    )
}

fn build(case: &Case, defuzzifier: Defuzzifier) -> FuzzySystem<'static, f64> {
    build_with(case, &case.terms, defuzzifier)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// Exact centroid == 100 000-point midpoint integration of `aggregated_degree`, within
    /// 1e-9 of the output range.
    #[test]
    fn exact_centroid_matches_numerical_integration(case in case()) {
        let s = build(&case, Defuzzifier::Centroid);
        let levels: Vec<f64> = case.rules.iter().map(|r| r.2).collect();
        let (c, sc) = eval1(&s, &levels);
        let (a, m) = integrate(&s, &sc, 0.0, 10.0, N);
        if a < 0.05 {
            // (Almost) nothing inside the universe: the default (-1) or a sliver. On a sliver
            // the midpoint rule's error at a kink (~slope h^2 / 8) is divided by the tiny area,
            // so the *reference* misses 1e-9; seen: a ramp foot at 9.93 in [0, 10], area 0.002,
            // reference off by 1.5e-8.
            prop_assume!(false);
        }
        let num = m / a;
        prop_assert!((c - num).abs() <= 1e-9 * 10.0, "exact {c} vs numerical {num} (diff {:e})", (c - num).abs());
    }

    /// Exact bisector == numerical bisector of the same aggregated set.
    #[test]
    fn exact_bisector_matches_numerical_integration(case in case()) {
        let s = build(&case, Defuzzifier::Bisector);
        let levels: Vec<f64> = case.rules.iter().map(|r| r.2).collect();
        let (b, sc) = eval1(&s, &levels);
        let (a, _) = integrate(&s, &sc, 0.0, 10.0, 1000);
        prop_assume!(a > 1e-3);
        // Where the set is ~0 at the bisector the split point is not unique; skip those.
        prop_assume!(s.aggregated_degree(&sc, 0, b).unwrap() > 1e-3);
        let num = numeric_bisector(&s, &sc, 0.0, 10.0, N);
        prop_assert!((b - num).abs() <= 1e-9 * 10.0, "exact {b} vs numerical {num} (diff {:e})", (b - num).abs());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// The same with many overlapping sets (general sweep; for the probabilistic OR a
    /// polynomial of high degree per cut).
    #[test]
    fn exact_centroid_and_bisector_with_many_sets(case in many_sets_case()) {
        let levels: Vec<f64> = case.rules.iter().map(|r| r.2).collect();
        let s = build(&case, Defuzzifier::Centroid);
        let (c, sc) = eval1(&s, &levels);
        let (a, m) = integrate(&s, &sc, 0.0, 10.0, N);
        prop_assume!(a > 1e-3);
        prop_assert!((c - m / a).abs() <= 1e-9 * 10.0, "centroid {c} vs {} (diff {:e})", m / a, (c - m / a).abs());
        let s = build(&case, Defuzzifier::Bisector);
        let (b, sc) = eval1(&s, &levels);
        prop_assume!(s.aggregated_degree(&sc, 0, b).unwrap() > 1e-3);
        let num = numeric_bisector(&s, &sc, 0.0, 10.0, N);
        prop_assert!((b - num).abs() <= 1e-9 * 10.0, "bisector {b} vs {num} (diff {:e})", (b - num).abs());
    }
}

/// Evaluates a direct system (rule i fires at `levels[i]` on term `rules[i]`).
fn run(
    terms: &[Mf<'static, f64>],
    rules: &[usize],
    levels: &[f64],
    implication: TNorm,
    aggregation: SNorm,
    d: Defuzzifier,
) -> f64 {
    let r: Vec<(usize, &str)> = rules.iter().map(|&t| (t, "")).collect();
    let s = direct_system((0.0, 10.0), terms, &r, implication, aggregation, d, 1000);
    eval1(&s, levels).0
}

#[test]
fn rectangles_by_hand() {
    use Defuzzifier::{Bisector, Centroid, LargestOfMaximum, MeanOfMaximum, SmallestOfMaximum};
    for imp in IMPLICATIONS {
        for agg in AGGREGATIONS {
            let one = |d| run(&[rect(2.0, 5.0)], &[0], &[0.6], imp, agg, d);
            assert_close(one(Centroid), 3.5, 1e-12, "rect centroid");
            assert_close(one(Bisector), 3.5, 1e-12, "rect bisector");
            assert_close(one(MeanOfMaximum), 3.5, 1e-12, "rect mom");
            assert_close(one(SmallestOfMaximum), 2.0, 1e-12, "rect som");
            assert_close(one(LargestOfMaximum), 5.0, 1e-12, "rect lom");
            // Two disjoint rectangles: areas 2 (x 2) and 1.5 (x 7.5).
            let two = |d| {
                run(
                    &[rect(1.0, 3.0), rect(6.0, 9.0)],
                    &[0, 1],
                    &[1.0, 0.5],
                    imp,
                    agg,
                    d,
                )
            };
            assert_close(two(Centroid), 15.25 / 3.5, 1e-12, "two rects centroid");
            assert_close(two(Bisector), 2.75, 1e-12, "two rects bisector");
            assert_close(two(MeanOfMaximum), 2.0, 1e-12, "two rects mom");
            // A rectangle [2, 6] and a triangle (4, 7, 10) at level 1: the triangle shows from
            // 6 (at 2/3). Areas 4 + 5/6 + 3/2 = 19/3, moments 16 + 49/9 + 12 = 301/9.
            let rt = |d| {
                run(
                    &[rect(2.0, 6.0), tri(4.0, 7.0, 10.0)],
                    &[0, 1],
                    &[1.0, 1.0],
                    imp,
                    SNorm::Maximum,
                    d,
                )
            };
            assert_close(rt(Centroid), 301.0 / 57.0, 1e-12, "rect+tri centroid");
            assert_close(rt(Bisector), 31.0 / 6.0, 1e-12, "rect+tri bisector");
        }
        // Overlapping rectangles [2, 6] at 0.5 and [4, 8] at 0.75.
        let ov = |agg, d| {
            run(
                &[rect(2.0, 6.0), rect(4.0, 8.0)],
                &[0, 1],
                &[0.5, 0.75],
                imp,
                agg,
                d,
            )
        };
        // Max: 0.5 on [2, 4], 0.75 on [4, 8]: area 1 + 3, moment 3 + 18.
        assert_close(ov(SNorm::Maximum, Centroid), 21.0 / 4.0, 1e-12, "max");
        // Bounded sum: 1 on [4, 6]: area 1 + 2 + 1.5, moment 3 + 10 + 10.5.
        assert_close(ov(SNorm::BoundedSum, Centroid), 23.5 / 4.5, 1e-12, "bsum");
        // Probabilistic sum: 0.875 on [4, 6]: area 1 + 1.75 + 1.5, moment 3 + 8.75 + 10.5.
        assert_close(
            ov(SNorm::AlgebraicSum, Centroid),
            22.25 / 4.25,
            1e-12,
            "psum",
        );
        // Bisector under bounded sum: half = 2.25, reached at 4 + 1.25 / 1 = 5.25.
        assert_close(
            ov(SNorm::BoundedSum, Bisector),
            5.25,
            1e-12,
            "bsum bisector",
        );
        // Max of 1 under bounded sum on [4, 6].
        assert_close(ov(SNorm::BoundedSum, MeanOfMaximum), 5.0, 1e-12, "bsum mom");
        assert_close(
            ov(SNorm::BoundedSum, SmallestOfMaximum),
            4.0,
            1e-12,
            "bsum som",
        );
        assert_close(
            ov(SNorm::BoundedSum, LargestOfMaximum),
            6.0,
            1e-12,
            "bsum lom",
        );
    }
}

#[test]
fn maxima_single_plateau() {
    use Defuzzifier::{LargestOfMaximum, MeanOfMaximum, SmallestOfMaximum};
    for agg in AGGREGATIONS {
        // Trap(2, 4, 6, 8) clipped at 0.5: the top is [3, 7].
        let t = [trap(2.0, 4.0, 6.0, 8.0)];
        let m = |d| run(&t, &[0], &[0.5], TNorm::Minimum, agg, d);
        assert_close(m(MeanOfMaximum), 5.0, 1e-12, "mom");
        assert_close(m(SmallestOfMaximum), 3.0, 1e-12, "som");
        assert_close(m(LargestOfMaximum), 7.0, 1e-12, "lom");
        // Scaled by 0.5: the top is [4, 6].
        let p = |d| run(&t, &[0], &[0.5], TNorm::AlgebraicProduct, agg, d);
        assert_close(p(MeanOfMaximum), 5.0, 1e-12, "mom prod");
        assert_close(p(SmallestOfMaximum), 4.0, 1e-12, "som prod");
        assert_close(p(LargestOfMaximum), 6.0, 1e-12, "lom prod");
        // A triangle's peak is an isolated maximum.
        let tr = |d| run(&[tri(2.0, 5.0, 6.0)], &[0], &[1.0], TNorm::Minimum, agg, d);
        assert_close(tr(MeanOfMaximum), 5.0, 1e-12, "peak mom");
        assert_close(tr(SmallestOfMaximum), 5.0, 1e-12, "peak som");
        assert_close(tr(LargestOfMaximum), 5.0, 1e-12, "peak lom");
    }
}

#[test]
fn maxima_two_plateaus() {
    use Defuzzifier::{LargestOfMaximum, MeanOfMaximum, SmallestOfMaximum};
    let t = [trap(1.0, 2.0, 3.0, 4.0), trap(6.0, 7.0, 9.0, 10.0)];
    for agg in AGGREGATIONS {
        // Both at 0.8: tops [1.8, 3.2] and [6.8, 9.2]; the mean weights them by length.
        let m = |d| run(&t, &[0, 1], &[0.8, 0.8], TNorm::Minimum, agg, d);
        assert_close(
            m(MeanOfMaximum),
            (1.4 * 2.5 + 2.4 * 8.0) / 3.8,
            1e-12,
            &format!("mom {agg:?}"),
        );
        assert_close(m(SmallestOfMaximum), 1.8, 1e-12, "som");
        assert_close(m(LargestOfMaximum), 9.2, 1e-12, "lom");
        // Product implication: tops [2, 3] and [7, 9].
        let p = |d| run(&t, &[0, 1], &[0.8, 0.8], TNorm::AlgebraicProduct, agg, d);
        assert_close(
            p(MeanOfMaximum),
            (2.5 + 2.0 * 8.0) / 3.0,
            1e-12,
            &format!("mom prod {agg:?}"),
        );
        assert_close(p(SmallestOfMaximum), 2.0, 1e-12, "som prod");
        assert_close(p(LargestOfMaximum), 9.0, 1e-12, "lom prod");
        // Different levels: only the higher plateau counts.
        let h = |d| run(&t, &[0, 1], &[0.8, 0.5], TNorm::Minimum, agg, d);
        assert_close(h(MeanOfMaximum), 2.5, 1e-12, "mom higher");
        assert_close(h(SmallestOfMaximum), 1.8, 1e-12, "som higher");
        assert_close(h(LargestOfMaximum), 3.2, 1e-12, "lom higher");
    }
}

/// Three lines meeting in one point inside a cut: the upper envelope must switch to the
/// steepest one. A = Trap(-1, 0, 3, 4) clipped at 0.5, B = Tri(0, 2, 4) and C = Tri(0.5, 1.5,
/// 2.5) rise through (1, 0.5) together; right of x = 1, C is on top.
#[test]
fn max_envelope_with_three_lines_through_one_point() {
    let terms = [
        trap(-1.0, 0.0, 3.0, 4.0),
        tri(0.0, 2.0, 4.0),
        tri(0.5, 1.5, 2.5),
    ];
    for (d, n) in [(Defuzzifier::Centroid, 0), (Defuzzifier::Bisector, 1)] {
        let r: Vec<(usize, &str)> = vec![(0, ""), (1, ""), (2, "")];
        let s = direct_system(
            (0.0, 5.0),
            &terms,
            &r,
            TNorm::Minimum,
            SNorm::Maximum,
            d,
            1000,
        );
        let (v, sc) = eval1(&s, &[0.5, 1.0, 1.0]);
        let want = if n == 0 {
            let (a, m) = integrate(&s, &sc, 0.0, 5.0, N);
            m / a
        } else {
            numeric_bisector(&s, &sc, 0.0, 5.0, N)
        };
        assert_close(v, want, 1e-9 * 5.0, &format!("{d:?}"));
    }
}

/// Curved sets are sampled at `resolution` midpoints: the result equals the midpoint-rule
/// centroid (and bisector, maxima) on exactly those points.
#[test]
fn curved_sets_fall_back_to_sampling() {
    let terms = [
        Mf::Gaussian {
            mean: 3.0,
            sigma: 1.0,
        },
        Mf::Gaussian {
            mean: 7.0,
            sigma: 0.5,
        },
        tri(4.0, 6.0, 8.0),
    ];
    for res in [50, 1000, 4321] {
        for imp in IMPLICATIONS {
            for agg in AGGREGATIONS {
                let r: Vec<(usize, &str)> = vec![(0, ""), (1, ""), (2, "")];
                let system = |d| direct_system((0.0, 10.0), &terms, &r, imp, agg, d, res);
                let levels = [0.7, 0.4, 0.9];
                let dx = 10.0 / res as f64;
                let xs: Vec<f64> = (0..res).map(|i| (i as f64 + 0.5) * dx).collect();
                // Centroid.
                let s = system(Defuzzifier::Centroid);
                let (c, sc) = eval1(&s, &levels);
                let ys: Vec<f64> = xs
                    .iter()
                    .map(|&x| s.aggregated_degree(&sc, 0, x).unwrap())
                    .collect();
                let (a, m) = xs
                    .iter()
                    .zip(&ys)
                    .fold((0.0, 0.0), |(a, m), (x, y)| (a + y, m + x * y));
                assert_close(
                    c,
                    m / a,
                    1e-12,
                    &format!("sampled centroid res {res} {imp:?} {agg:?}"),
                );
                // And the sampled value is not the fine-grained one at coarse resolution.
                if res == 50 {
                    let (fa, fm) = integrate(&s, &sc, 0.0, 10.0, N);
                    assert!(
                        (c - fm / fa).abs() > 1e-6,
                        "res 50 looks exact: {c} vs {}",
                        fm / fa
                    );
                }
                // Bisector: first sample where the running sum passes half, interpolated in it.
                let s = system(Defuzzifier::Bisector);
                let (b, _) = eval1(&s, &levels);
                let half = a / 2.0;
                let mut cum = 0.0;
                let mut want = 10.0;
                for (i, &y) in ys.iter().enumerate() {
                    if y > 0.0 && cum + y >= half {
                        want = (i as f64 + (half - cum) / y) * dx;
                        break;
                    }
                    cum += y;
                }
                assert_close(b, want, 1e-12, "sampled bisector");
                // Smallest / largest of maximum: the first / last sample at the maximum.
                let max = ys.iter().copied().fold(0.0, f64::max);
                let at_max: Vec<f64> = xs
                    .iter()
                    .zip(&ys)
                    .filter(|(_, y)| **y >= max * (1.0 - 1e-12))
                    .map(|(x, _)| *x)
                    .collect();
                let s = system(Defuzzifier::SmallestOfMaximum);
                assert_close(eval1(&s, &levels).0, at_max[0], 1e-12, "sampled som");
                let s = system(Defuzzifier::LargestOfMaximum);
                assert_close(
                    eval1(&s, &levels).0,
                    *at_max.last().unwrap(),
                    1e-12,
                    "sampled lom",
                );
                let s = system(Defuzzifier::MeanOfMaximum);
                let mean = at_max.iter().sum::<f64>() / at_max.len() as f64;
                assert_close(eval1(&s, &levels).0, mean, 1e-12, "sampled mom");
            }
        }
    }
}

/// Other norms (not closed-form) are sampled too.
#[test]
fn other_norms_are_sampled() {
    let terms = [tri(1.0, 3.0, 5.0), tri(4.0, 6.0, 9.0)];
    for (imp, agg) in [
        (TNorm::EinsteinProduct, SNorm::Maximum),
        (TNorm::Minimum, SNorm::EinsteinSum),
        (TNorm::HamacherProduct, SNorm::HamacherSum),
    ] {
        let r: Vec<(usize, &str)> = vec![(0, ""), (1, "")];
        let s = direct_system(
            (0.0, 10.0),
            &terms,
            &r,
            imp,
            agg,
            Defuzzifier::Centroid,
            500,
        );
        let (c, sc) = eval1(&s, &[0.6, 0.9]);
        // The midpoint rule on the 500 sampling points.
        let (a, m) = integrate(&s, &sc, 0.0, 10.0, 500);
        assert_close(c, m / a, 1e-12, &format!("{imp:?} {agg:?}"));
    }
}

/// Singleton outputs are point masses (IEC 61131-7 COGS).
#[test]
fn singletons_are_point_masses() {
    let terms = [
        Mf::Singleton { value: 1.0 },
        Mf::Singleton { value: 4.0 },
        Mf::Singleton { value: 9.0 },
    ];
    let r = |d| {
        run(
            &terms,
            &[0, 1, 2],
            &[0.5, 1.0, 0.25],
            TNorm::Minimum,
            SNorm::Maximum,
            d,
        )
    };
    assert_close(
        r(Defuzzifier::Centroid),
        (0.5 + 4.0 + 2.25) / 1.75,
        1e-12,
        "cogs",
    );
    assert_close(r(Defuzzifier::MeanOfMaximum), 4.0, 1e-12, "mom");
    assert_close(r(Defuzzifier::Bisector), 4.0, 1e-12, "bisector");
}

fn build_f32(case: &Case, defuzzifier: Defuzzifier) -> FuzzySystem<'static, f32> {
    let terms: Vec<Mf<'static, f32>> = case.terms.iter().map(to_f32).collect();
    build_with(case, &terms, defuzzifier)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The exact paths in f32 agree with f64 within 1e-4 of the range, with few and with many
    /// overlapping sets.
    #[test]
    fn exact_f32_agrees_with_f64(case in prop_oneof![case(), many_sets_case()], bisector in any::<bool>()) {
        let d = if bisector { Defuzzifier::Bisector } else { Defuzzifier::Centroid };
        let levels: Vec<f64> = case.rules.iter().map(|r| f64::from(r.2 as f32)).collect();
        let levels32: Vec<f32> = levels.iter().map(|&l| l as f32).collect();
        let s64 = build(&case, d);
        let s32 = build_f32(&case, d);
        let (v64, sc) = eval1(&s64, &levels);
        let (a, _) = integrate(&s64, &sc, 0.0, 10.0, 1000);
        prop_assume!(a > 1e-2);
        if bisector {
            // Near-ambiguous split points move a lot with rounding; skip them.
            prop_assume!(s64.aggregated_degree(&sc, 0, v64).unwrap() > 1e-2);
        }
        let v32 = s32.evaluate_to_vec(&levels32).unwrap()[0];
        prop_assert!((f64::from(v32) - v64).abs() <= 1e-4 * 10.0, "f32 {} vs f64 {}", v32, v64);
    }
}

/// Many sets overlapping on one cut under the probabilistic OR: the closed form expands
/// `1 - prod(1 - l_i(s))` as a polynomial, whose coefficients grow like binomials.
#[test]
fn probabilistic_or_with_many_overlapping_sets() {
    for n in [2usize, 8, 16, 20, 24, 30, 36, 40, 48] {
        // n rules on the same ramp 0 -> 1 across the whole universe, at levels near 1.
        let case = Case {
            terms: vec![
                Mf::Ramp {
                    start: 0.0,
                    end: 10.0,
                },
                tri(-10.0, 10.0, 30.0),
            ],
            rules: (0..n)
                .map(|i| (i % 2, false, 1.0 - (i as f64) * 0.01))
                .collect(),
            implication: 1,
            aggregation: 2,
        };
        let levels: Vec<f64> = case.rules.iter().map(|r| r.2).collect();
        for d in [Defuzzifier::Centroid, Defuzzifier::Bisector] {
            let s = build(&case, d);
            let (v, sc) = eval1(&s, &levels);
            let want = if d == Defuzzifier::Centroid {
                let (a, m) = integrate(&s, &sc, 0.0, 10.0, N);
                m / a
            } else {
                numeric_bisector(&s, &sc, 0.0, 10.0, N)
            };
            assert_close(v, want, 1e-9 * 10.0, &format!("f64 n = {n} {d:?}"));
            let v32 = build_f32(&case, d)
                .evaluate_to_vec(&levels.iter().map(|&l| l as f32).collect::<Vec<_>>())
                .unwrap()[0];
            // f32 loses accuracy as the expansion grows (measured: 3e-6 at n = 16, 3e-4 at
            // n = 36, 5e-3 at n = 48 for the centroid); up to 40 sets it keeps 1e-4 of the range.
            if n <= 40 {
                assert_close(
                    f64::from(v32),
                    want,
                    1e-4 * 10.0,
                    &format!("f32 n = {n} {d:?}"),
                );
            }
        }
    }
}

/// Maxima of negated sets (plateaus at the universe ends) and of isolated peaks.
#[test]
fn maxima_of_negated_sets_and_isolated_peaks() {
    use Defuzzifier::{LargestOfMaximum, MeanOfMaximum, SmallestOfMaximum};
    for agg in AGGREGATIONS {
        for imp in IMPLICATIONS {
            // not Tri(2, 3, 8) at 1: top 1 on [0, 2] and [8, 10]: mean (2 * 1 + 2 * 9) / 4 = 5.
            let r = |d, level| {
                let s = direct_system(
                    (0.0, 10.0),
                    &[tri(2.0, 3.0, 8.0)],
                    &[(0, "not")],
                    imp,
                    agg,
                    d,
                    1000,
                );
                eval1(&s, &[level]).0
            };
            assert_close(r(MeanOfMaximum, 1.0), 5.0, 1e-12, "mom not");
            assert_close(r(SmallestOfMaximum, 1.0), 0.0, 1e-12, "som not");
            assert_close(r(LargestOfMaximum, 1.0), 10.0, 1e-12, "lom not");
        }
        // Clipped at 0.5 (Minimum): 1 - tri >= 0.5 on [0, 2.5] and [5.5, 10].
        let s = direct_system(
            (0.0, 10.0),
            &[tri(2.0, 3.0, 8.0)],
            &[(0, "not")],
            TNorm::Minimum,
            agg,
            MeanOfMaximum,
            1000,
        );
        assert_close(eval1(&s, &[0.5]).0, 38.0 / 7.0, 1e-12, "mom not clipped");
        // Two isolated peaks of equal height: the mean of the first and the last.
        let peaks = |d| {
            run(
                &[tri(1.0, 2.0, 3.0), tri(6.0, 7.0, 8.0)],
                &[0, 1],
                &[1.0, 1.0],
                TNorm::Minimum,
                agg,
                d,
            )
        };
        assert_close(peaks(MeanOfMaximum), 4.5, 1e-12, "mom peaks");
        assert_close(peaks(SmallestOfMaximum), 2.0, 1e-12, "som peaks");
        assert_close(peaks(LargestOfMaximum), 7.0, 1e-12, "lom peaks");
    }
}

/// Hedges other than NOT on a consequent make the set curved: it is sampled.
#[test]
fn hedged_consequents_are_sampled() {
    let terms = [tri(1.0, 4.0, 9.0)];
    for agg in AGGREGATIONS {
        let s = direct_system(
            (0.0, 10.0),
            &terms,
            &[(0, "very"), (0, "")],
            TNorm::Minimum,
            agg,
            Defuzzifier::Centroid,
            400,
        );
        let (c, sc) = eval1(&s, &[0.9, 0.3]);
        let dx = 10.0 / 400.0;
        let (a, m) = (0..400).fold((0.0, 0.0), |(a, m), i| {
            let x = (f64::from(i) + 0.5) * dx;
            let y = s.aggregated_degree(&sc, 0, x).unwrap();
            (a + y, m + x * y)
        });
        assert_close(c, m / a, 1e-12, &format!("{agg:?}"));
        // The hedge is applied: very tri(x) = tri(x)^2, clipped at 0.9.
        let x: f64 = 3.0;
        let t: f64 = (x - 1.0) / 3.0;
        let want = match agg {
            SNorm::Maximum => (t * t).min(0.9).max(t.min(0.3)),
            SNorm::BoundedSum => ((t * t).min(0.9) + t.min(0.3)).min(1.0),
            _ => {
                let (p, q) = ((t * t).min(0.9), t.min(0.3));
                p + q - p * q
            }
        };
        assert_close(
            s.aggregated_degree(&sc, 0, x).unwrap(),
            want,
            1e-15,
            "very at 3",
        );
    }
}
