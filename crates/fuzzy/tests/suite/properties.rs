//! Properties over random shapes, systems and inputs.

use braitenberg_fuzzy::{
    Defuzzifier, FixedScratch, FuzzySystem, MembershipFunction as Mf, NoRuleFired, OutOfRange,
    SNorm, Scratch, Seq, SystemBuilder, TNorm, format_rule, thesis,
};
use proptest::prelude::*;

use super::common::thesis_systems;

/// Any finite f64, weighted towards the interesting range.
fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -20.0..20.0f64,
        1 => proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL | proptest::num::f64::ZERO,
        1 => Just(f64::MAX),
        1 => Just(f64::MIN),
    ]
}

fn p() -> impl Strategy<Value = f64> {
    -1e3..1e3f64
}

fn pos() -> impl Strategy<Value = f64> {
    1e-3..1e3f64
}

fn sorted<const K: usize>(mut v: [f64; K]) -> [f64; K] {
    v.sort_by(f64::total_cmp);
    v
}

/// A valid shape of every kind.
fn any_shape() -> impl Strategy<Value = Mf<'static, f64>> {
    prop_oneof![
        (p(), p(), p()).prop_filter_map("zero width", |(a, b, c)| {
            let [left, peak, right] = sorted([a, b, c]);
            (left < right).then_some(Mf::Triangle { left, peak, right })
        }),
        (p(), p(), p(), p()).prop_map(|(a, b, c, d)| {
            let [a, b, c, d] = sorted([a, b, c, d]);
            Mf::Trapezoid { a, b, c, d }
        }),
        (p(), p()).prop_map(|(c, d)| {
            let [c, d] = sorted([c, d]);
            Mf::Trapezoid {
                a: f64::NEG_INFINITY,
                b: f64::NEG_INFINITY,
                c,
                d,
            }
        }),
        (p(), p()).prop_map(|(a, b)| {
            let [start, end] = sorted([a, b]);
            Mf::Rectangle { start, end }
        }),
        (p(), p())
            .prop_filter("flat", |(a, b)| a != b)
            .prop_map(|(start, end)| Mf::Ramp { start, end }),
        p().prop_map(|value| Mf::Singleton { value }),
        (p(), pos()).prop_map(|(mean, sigma)| Mf::Gaussian { mean, sigma }),
        (p(), pos(), p(), pos()).prop_map(|(mean1, sigma1, mean2, sigma2)| Mf::Gaussian2 {
            mean1,
            sigma1,
            mean2,
            sigma2
        }),
        (p(), p().prop_filter("zero", |w| *w != 0.0), -20.0..20.0f64).prop_map(
            |(center, width, slope)| Mf::Bell {
                center,
                width,
                slope
            }
        ),
        (p(), p()).prop_map(|(center, slope)| Mf::Sigmoid { center, slope }),
        (p(), p(), p(), p()).prop_map(|(slope1, center1, slope2, center2)| Mf::SigmoidDifference {
            slope1,
            center1,
            slope2,
            center2
        }),
        (p(), p(), p(), p()).prop_map(|(slope1, center1, slope2, center2)| Mf::SigmoidProduct {
            slope1,
            center1,
            slope2,
            center2
        }),
        (p(), p()).prop_map(|(start, end)| Mf::SShape { start, end }),
        (p(), p()).prop_map(|(start, end)| Mf::ZShape { start, end }),
        (p(), p(), p(), p()).prop_map(|(a, b, c, d)| Mf::PiShape { a, b, c, d }),
        proptest::collection::vec((p(), 0.0..=1.0f64), 1..8).prop_map(|mut pts| {
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            Mf::PiecewiseLinear {
                points: Seq::Owned(pts),
            }
        }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn every_degree_lies_in_the_unit_interval(mf in any_shape(), xs in proptest::collection::vec(finite(), 16)) {
        prop_assert!(braitenberg_fuzzy::Term::new("t", mf.clone()).is_ok(), "{:?} refused", mf);
        for x in xs {
            let y = mf.degree(x);
            prop_assert!((0.0..=1.0).contains(&y), "{:?} at {}: {}", mf, x, y);
        }
    }
}

/// A random Mamdani system: two inputs, one output, random shapes, rules, operators.
#[derive(Debug, Clone)]
struct RandomSystem {
    in_terms: Vec<Vec<Mf<'static, f64>>>,
    out_terms: Vec<Mf<'static, f64>>,
    /// (input 0 term, input 1 term, connective, output term, negate, weight)
    rules: Vec<(usize, usize, usize, usize, bool, f64)>,
    ops: (usize, usize, usize, usize),
    defuzzifier: usize,
    policy: usize,
}

fn universe_shape() -> impl Strategy<Value = Mf<'static, f64>> {
    any_shape().prop_map(|mf| scale(&mf))
}

/// Maps a shape from the `[-1000, 1000]` parameter range into roughly `[-12, 12]`.
fn scale(mf: &Mf<'static, f64>) -> Mf<'static, f64> {
    let s = |v: f64| v / 80.0;
    match mf {
        Mf::Triangle { .. }
        | Mf::Trapezoid { .. }
        | Mf::Rectangle { .. }
        | Mf::Ramp { .. }
        | Mf::Gaussian { .. } => mf.map(s),
        Mf::Singleton { .. } => Mf::Triangle {
            left: -3.0,
            peak: 0.0,
            right: 3.0,
        },
        Mf::PiecewiseLinear { points } => Mf::PiecewiseLinear {
            points: Seq::Owned(points.iter().map(|&(x, y)| (s(x), y)).collect()),
        },
        other => other.clone(),
    }
}

fn random_system() -> impl Strategy<Value = RandomSystem> {
    (
        proptest::collection::vec(proptest::collection::vec(universe_shape(), 1..4), 2),
        proptest::collection::vec(universe_shape(), 1..5),
        proptest::collection::vec(
            (
                0usize..4,
                0usize..4,
                0usize..3,
                0usize..5,
                any::<bool>(),
                0.0..=1.0f64,
            ),
            1..8,
        ),
        (0usize..7, 0usize..7, 0usize..7, 0usize..7),
        0usize..5,
        0usize..3,
    )
        .prop_map(
            |(in_terms, out_terms, rules, ops, defuzzifier, policy)| RandomSystem {
                in_terms,
                out_terms,
                rules,
                ops,
                defuzzifier,
                policy,
            },
        )
}

const DEFUZZ: [Defuzzifier; 5] = [
    Defuzzifier::Centroid,
    Defuzzifier::Bisector,
    Defuzzifier::MeanOfMaximum,
    Defuzzifier::SmallestOfMaximum,
    Defuzzifier::LargestOfMaximum,
];
const POLICIES: [OutOfRange; 3] = [OutOfRange::Clamp, OutOfRange::Allow, OutOfRange::Reject];

fn build(r: &RandomSystem) -> FuzzySystem<'static, f64> {
    let mut b = SystemBuilder::<f64>::new("random");
    for (i, terms) in r.in_terms.iter().enumerate() {
        let mut v = b
            .input(&format!("x{i}"), -10.0, 10.0)
            .out_of_range(POLICIES[r.policy]);
        for (k, t) in terms.iter().enumerate() {
            v = v.term(&format!("t{k}"), t.clone()).unwrap();
        }
    }
    let mut o = b.output("y", -5.0, 5.0);
    for (k, t) in r.out_terms.iter().enumerate() {
        o = o.term(&format!("o{k}"), t.clone()).unwrap();
    }
    o.defuzzifier(DEFUZZ[r.defuzzifier])
        .no_rule_fired(NoRuleFired::Default(0.0));
    for &(a, c, conn, t, neg, w) in &r.rules {
        let a = a % r.in_terms[0].len();
        let c = c % r.in_terms[1].len();
        let t = t % r.out_terms.len();
        let not = if neg { "not " } else { "" };
        let text = match conn {
            0 => format!("if x0 is t{a} then y is {not}o{t} with {w}"),
            1 => format!("if x0 is t{a} and x1 is {not}t{c} then y is o{t} with {w}"),
            _ => format!("if not (x0 is t{a} or x1 is very t{c}) then y is o{t} with {w}"),
        };
        b.rule(&text).unwrap();
    }
    b.operators(braitenberg_fuzzy::Operators {
        conjunction: TNorm::ALL[r.ops.0],
        disjunction: SNorm::ALL[r.ops.1],
        implication: TNorm::ALL[r.ops.2],
        aggregation: SNorm::ALL[r.ops.3],
    })
    .resolution(200);
    b.build().unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// Mamdani outputs lie in the output universe and are never NaN, for any finite input;
    /// the only errors are out-of-range inputs under Reject.
    #[test]
    fn mamdani_outputs_stay_in_the_universe(r in random_system(), inputs in proptest::collection::vec(finite(), 2)) {
        let s = build(&r);
        let mut sc = Scratch::new(&s);
        let mut out = [f64::NAN];
        match s.evaluate(&inputs, &mut sc, &mut out) {
            Ok(()) => {
                prop_assert!(out[0].is_finite(), "{:?}", out);
                prop_assert!((-5.0..=5.0).contains(&out[0]), "{} outside [-5, 5]", out[0]);
            }
            Err(e) => {
                prop_assert!(POLICIES[r.policy] == OutOfRange::Reject, "{:?}", e);
                let out_of_range = matches!(e, braitenberg_fuzzy::FuzzyError::InputOutOfRange { .. });
                prop_assert!(out_of_range, "{:?}", e);
                prop_assert!(inputs.iter().any(|x| x.abs() > 10.0));
            }
        }
    }

    /// Mirror symmetry of table 3-1: reversed readings give the negated steer.
    #[test]
    fn obstacle_avoidance_is_mirror_symmetric(x in proptest::collection::vec(-1.0..12.0f64, 6)) {
        let s = thesis::obstacle_avoidance::<f64>().unwrap();
        let a = s.evaluate_to_vec(&x).unwrap()[0];
        let rev: Vec<f64> = x.iter().rev().copied().collect();
        let b = s.evaluate_to_vec(&rev).unwrap()[0];
        prop_assert!((a + b).abs() <= 1e-12, "{} vs {}", a, b);
    }

    /// f32 and f64 builds of every thesis system agree within 1e-4.
    #[test]
    fn f32_and_f64_agree(x in proptest::collection::vec(-1.0..21.0f64, 6)) {
        let pairs: [(FuzzySystem<'static, f32>, FuzzySystem<'static, f64>); 5] = [
            (thesis::two_sensor_example().unwrap(), thesis::two_sensor_example().unwrap()),
            (thesis::obstacle_avoidance().unwrap(), thesis::obstacle_avoidance().unwrap()),
            (thesis::move_to_goal().unwrap(), thesis::move_to_goal().unwrap()),
            (thesis::move_to_goal_clear_ahead().unwrap(), thesis::move_to_goal_clear_ahead().unwrap()),
            (thesis::wall_following().unwrap(), thesis::wall_following().unwrap()),
        ];
        for (s32, s64) in &pairs {
            let n = s64.inputs().len();
            let mut x64 = x[..n].to_vec();
            if s64.name().starts_with("move_to_goal") {
                x64[1] = x64[1] / 7.0 - 1.5; // a bearing in about [-1.6, 1.5]
            }
            let x32: Vec<f32> = x64.iter().map(|&v| v as f32).collect();
            let x64: Vec<f64> = x32.iter().map(|&v| f64::from(v)).collect();
            let a = s32.evaluate_to_vec(&x32).unwrap();
            let b = s64.evaluate_to_vec(&x64).unwrap();
            for (p, q) in a.iter().zip(&b) {
                prop_assert!((f64::from(*p) - q).abs() <= 1e-4, "{}: f32 {} vs f64 {} at {:?}", s64.name(), p, q, x64);
            }
        }
    }

    /// Static (slice-backed) and SystemBuilder (Vec-backed) copies of a system, with Scratch
    /// and FixedScratch, give bit-identical results.
    #[test]
    fn storage_and_scratch_kinds_agree(x in proptest::collection::vec(-1.0..12.0f64, 6)) {
        for (stat, owned) in static_and_owned() {
            let n = stat.inputs().len();
            let mut outs = Vec::new();
            let mut s1 = Scratch::new(&stat);
            let mut s2 = Scratch::new(&owned);
            let mut f1 = FixedScratch::<f64, 128, 64, 32, 2>::new();
            let mut f2 = FixedScratch::<f64, 128, 64, 32, 2>::new();
            for (sys, sc) in [(&stat, &mut s1 as &mut dyn braitenberg_fuzzy::ScratchSpace<f64>), (&owned, &mut s2), (&stat, &mut f1), (&owned, &mut f2)] {
                let mut out = vec![0.0; sys.outputs().len()];
                sys.evaluate(&x[..n], sc, &mut out).unwrap();
                outs.push(out);
            }
            for o in &outs[1..] {
                prop_assert_eq!(o, &outs[0], "{}", stat.name());
            }
        }
    }
}

/// Each thesis system as its static definition and rebuilt by name with `SystemBuilder` (rules
/// going through `format_rule` / the parser).
fn static_and_owned() -> Vec<(FuzzySystem<'static, f64>, FuzzySystem<'static, f64>)> {
    let systems = thesis_systems();
    systems
        .into_iter()
        .map(|s| {
            let mut b = SystemBuilder::<f64>::new(s.name());
            for v in s.inputs() {
                let mut vb = b
                    .input(&v.name, v.universe.min, v.universe.max)
                    .out_of_range(v.out_of_range);
                for t in v.terms.iter() {
                    vb = vb.term(&t.name, t.membership.clone()).unwrap();
                }
            }
            for v in s.outputs() {
                let mut ob = b.output(&v.name, v.universe.min, v.universe.max);
                for t in v.terms.iter() {
                    ob = ob.term(&t.name, t.membership.clone()).unwrap();
                }
                ob.defuzzifier(v.defuzzifier).no_rule_fired(v.no_rule_fired);
            }
            for r in s.rules() {
                b.rule(&format_rule(r, s.inputs(), s.outputs())).unwrap();
            }
            b.operators(s.operators());
            let owned = b.build().unwrap();
            assert!(matches!(owned.definition().inputs, Seq::Owned(_)));
            assert!(matches!(s.definition().inputs, Seq::Borrowed(_)));
            assert_eq!(owned.definition(), s.definition());
            (s, owned)
        })
        .collect()
}
