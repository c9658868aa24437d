//! Sugeno outputs against hand-computed values.

use braitenberg_fuzzy::{
    Defuzzifier, FuzzyError, FuzzySystem, MembershipFunction as Mf, NoRuleFired, Scratch, Seq,
    SystemBuilder, TNorm,
};

use super::common::{assert_close, ramp};

/// Two inputs on [0, 10]: `low = Ramp(10 -> 0)` (degree (10 - v) / 10) and
/// `high = Ramp(0 -> 10)` (degree v / 10). Output `z` on [-50, 20] with `c = 2` and
/// `lin = x + 2 y + 3`.
fn two_input(d: Defuzzifier, conjunction: TNorm, clamp: bool) -> FuzzySystem<'static, f64> {
    let mut b = SystemBuilder::<f64>::new("sugeno");
    for v in ["x", "y"] {
        b.input(v, 0.0, 10.0)
            .term("low", ramp(10.0, 0.0))
            .unwrap()
            .term("high", ramp(0.0, 10.0))
            .unwrap();
    }
    b.output("z", -50.0, 20.0)
        .term("c", Mf::Constant { value: 2.0 })
        .unwrap()
        .term(
            "lin",
            Mf::Linear {
                coefficients: Seq::Owned(vec![1.0, 2.0, 3.0]),
            },
        )
        .unwrap()
        .defuzzifier(d)
        .clamp_to_universe(clamp)
        .no_rule_fired(NoRuleFired::Default(-7.0));
    b.rule("if x is low and y is low then z is c").unwrap();
    b.rule("if x is high or y is high then z is lin with 0.5")
        .unwrap();
    b.conjunction(conjunction);
    b.build().unwrap()
}

#[test]
fn weighted_average_and_sum_by_hand() {
    // x = 2, y = 6: low_x = 0.8, high_x = 0.2, low_y = 0.4, high_y = 0.6.
    // Rule 1: min(0.8, 0.4) = 0.4, z = 2. Rule 2: max(0.2, 0.6) * 0.5 = 0.3, z = 2 + 12 + 3 = 17.
    let wa = two_input(Defuzzifier::WeightedAverage, TNorm::Minimum, false);
    let v = wa.evaluate_to_vec(&[2.0, 6.0]).unwrap()[0];
    assert_close(v, (0.4 * 2.0 + 0.3 * 17.0) / 0.7, 1e-12, "wtaver");
    let ws = two_input(Defuzzifier::WeightedSum, TNorm::Minimum, false);
    let v = ws.evaluate_to_vec(&[2.0, 6.0]).unwrap()[0];
    assert_close(v, 0.4 * 2.0 + 0.3 * 17.0, 1e-12, "wtsum");
    // Product AND: rule 1 fires at 0.32.
    let wa = two_input(Defuzzifier::WeightedAverage, TNorm::AlgebraicProduct, false);
    let v = wa.evaluate_to_vec(&[2.0, 6.0]).unwrap()[0];
    assert_close(v, (0.32 * 2.0 + 0.3 * 17.0) / 0.62, 1e-12, "wtaver prod");
    let mut sc = Scratch::new(&wa);
    wa.evaluate(&[2.0, 6.0], &mut sc, &mut [0.0]).unwrap();
    let f = wa.firing_strengths(&sc);
    assert_close(f[0], 0.32, 1e-15, "firing 1");
    assert_close(f[1], 0.3, 1e-15, "firing 2");
    // x = 10, y = 10: only rule 2 (at 0.5): z = 10 + 20 + 3 = 33 (average) / 16.5 (sum).
    let wa = two_input(Defuzzifier::WeightedAverage, TNorm::Minimum, false);
    assert_close(
        wa.evaluate_to_vec(&[10.0, 10.0]).unwrap()[0],
        33.0,
        1e-12,
        "only linear",
    );
    let ws = two_input(Defuzzifier::WeightedSum, TNorm::Minimum, false);
    assert_close(
        ws.evaluate_to_vec(&[10.0, 10.0]).unwrap()[0],
        16.5,
        1e-12,
        "only linear sum",
    );
    // x = 0, y = 0: only rule 1: 2.
    assert_close(
        wa.evaluate_to_vec(&[0.0, 0.0]).unwrap()[0],
        2.0,
        1e-12,
        "only constant",
    );
    // A Sugeno output is not a fuzzy set.
    assert!(wa.is_sugeno_output(0));
    assert_eq!(wa.aggregated_degree(&sc, 0, 1.0).unwrap(), 0.0);
}

#[test]
fn clamping_the_output_and_the_inputs() {
    // 33 is outside [-50, 20]: clamped to 20 when asked, not otherwise.
    let c = two_input(Defuzzifier::WeightedAverage, TNorm::Minimum, true);
    assert_eq!(c.evaluate_to_vec(&[10.0, 10.0]).unwrap()[0], 20.0);
    // Inputs beyond the universe are clamped (default policy) before the linear consequent:
    // x = 14 acts as 10.
    let wa = two_input(Defuzzifier::WeightedAverage, TNorm::Minimum, false);
    assert_close(
        wa.evaluate_to_vec(&[14.0, 10.0]).unwrap()[0],
        33.0,
        1e-12,
        "clamped input",
    );
}

#[test]
fn sugeno_no_rule_fired() {
    // One rule on a ramp that is 0 at x = 0.
    let mut b = SystemBuilder::<f64>::new("s");
    b.input("x", 0.0, 1.0).term("t", ramp(0.0, 1.0)).unwrap();
    b.output("z", 0.0, 1.0)
        .term("c", Mf::Constant { value: 0.5 })
        .unwrap()
        .defuzzifier(Defuzzifier::WeightedAverage);
    b.rule("if x is t then z is c").unwrap();
    let s = b.build().unwrap();
    // x = 0: the ramp is 0, no rule fires, the policy is Error.
    assert_eq!(
        s.evaluate_to_vec(&[0.0]),
        Err(FuzzyError::NoRuleFired { output: "z".into() })
    );
    assert_eq!(s.evaluate_to_vec(&[0.3]).unwrap()[0], 0.5);
}

/// A Sugeno and a Mamdani output in one system, one rule feeding both.
#[test]
fn mixed_outputs() {
    let mut b = SystemBuilder::<f64>::new("mixed");
    b.input("x", 0.0, 10.0).term("up", ramp(0.0, 10.0)).unwrap();
    b.output("m", 0.0, 10.0)
        .term(
            "mid",
            Mf::Triangle {
                left: 4.0,
                peak: 5.0,
                right: 6.0,
            },
        )
        .unwrap();
    b.output("s", 0.0, 10.0)
        .term(
            "lin",
            Mf::Linear {
                coefficients: Seq::Owned(vec![0.5, 1.0]),
            },
        )
        .unwrap()
        .defuzzifier(Defuzzifier::WeightedAverage);
    b.rule("if x is up then m is mid and s is lin").unwrap();
    let sys = b.build().unwrap();
    let out = sys.evaluate_to_vec(&[4.0]).unwrap();
    assert_close(out[0], 5.0, 1e-12, "mamdani");
    assert_close(out[1], 3.0, 1e-12, "sugeno 0.5 * 4 + 1");
}

mod random {
    use braitenberg_fuzzy::{
        Defuzzifier, MembershipFunction as Mf, NoRuleFired, OutOfRange, Scratch, Seq, SystemBuilder,
    };
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        /// Random 2-input Sugeno systems: the output is `sum(w z) / sum(w)` (or `sum(w z)`)
        /// of the rules' firing strengths and their linear consequents evaluated at the
        /// (clamped or raw) inputs, recomputed here independently.
        #[test]
        fn sugeno_is_the_weighted_mean_of_the_consequents(
            coeffs in proptest::collection::vec(proptest::collection::vec(-5.0..5.0f64, 3), 1..4),
            rules in proptest::collection::vec((0usize..3, 0usize..3, 0usize..4, 0.0..=1.0f64), 1..6),
            x in proptest::collection::vec(-30.0..30.0f64, 2),
            allow in any::<bool>(),
            sum in any::<bool>(),
        ) {
            let mut b = SystemBuilder::<f64>::new("sugeno");
            let policy = if allow { OutOfRange::Allow } else { OutOfRange::Clamp };
            for v in ["x0", "x1"] {
                b.input(v, -10.0, 10.0)
                    .term("lo", Mf::Trapezoid { a: f64::NEG_INFINITY, b: f64::NEG_INFINITY, c: -5.0, d: 5.0 })
                    .unwrap()
                    .term("mid", Mf::Gaussian { mean: 0.0, sigma: 4.0 })
                    .unwrap()
                    .term("hi", Mf::Ramp { start: -5.0, end: 5.0 })
                    .unwrap()
                    .out_of_range(policy);
            }
            let d = if sum { Defuzzifier::WeightedSum } else { Defuzzifier::WeightedAverage };
            let mut o = b.output("z", -100.0, 100.0).defuzzifier(d).no_rule_fired(NoRuleFired::Default(0.5));
            for (k, c) in coeffs.iter().enumerate() {
                o = o.term(&format!("l{k}"), Mf::Linear { coefficients: Seq::Owned(c.clone()) }).unwrap();
            }
            let names = ["lo", "mid", "hi"];
            for &(a, c, t, w) in &rules {
                let t = t % coeffs.len();
                b.rule(&format!("if x0 is {} and x1 is {} then z is l{t} with {w}", names[a], names[c])).unwrap();
            }
            let s = b.build().unwrap();
            let mut sc = Scratch::new(&s);
            let mut out = [f64::NAN];
            s.evaluate(&x, &mut sc, &mut out).unwrap();
            prop_assert!(out[0].is_finite());
            let eff: Vec<f64> = x.iter().map(|&v| if allow { v } else { v.clamp(-10.0, 10.0) }).collect();
            let firing = s.firing_strengths(&sc).to_vec();
            let (mut num, mut den) = (0.0, 0.0);
            for (&(_, _, t, _), &w) in rules.iter().zip(&firing) {
                let c = &coeffs[t % coeffs.len()];
                num += w * (c[0] * eff[0] + c[1] * eff[1] + c[2]);
                den += w;
            }
            let want = if den <= 0.0 { 0.5 } else if sum { num } else { num / den };
            prop_assert!((out[0] - want).abs() <= 1e-9 * (1.0 + want.abs()), "{} vs {}", out[0], want);
            // And each firing strength is min(degree, degree) * weight of that rule.
            for (&(a, c, _, w), &f) in rules.iter().zip(&firing) {
                let deg = |i: usize, t: usize| s.inputs()[i].terms[t].degree(eff[i]);
                prop_assert!((f - deg(0, a).min(deg(1, c)) * w).abs() <= 1e-15);
            }
        }
    }
}
