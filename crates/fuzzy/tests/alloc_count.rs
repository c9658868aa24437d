//! Zero heap allocations per `evaluate` after set-up, proven with a counting global allocator.
//!
//! The counter is per thread (the test harness runs tests on several threads), so only the
//! allocations of the evaluating thread are seen.
#![allow(clippy::unwrap_used, clippy::float_cmp, clippy::std_instead_of_core)]

use braitenberg_fuzzy::{
    Defuzzifier, FixedScratch, FuzzySystem, MembershipFunction as Mf, NoRuleFired, SNorm, Scratch,
    ScratchSpace, SystemBuilder, TNorm, thesis,
};
use braitenberg_test_support::{CountingAllocator, allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// Inputs for system `s`, case `k`: a deterministic sweep over (and a bit beyond) the universes.
fn inputs_into(s: &FuzzySystem<'_, f64>, k: usize, buf: &mut [f64]) {
    for (i, (v, x)) in s.inputs().iter().zip(buf.iter_mut()).enumerate() {
        let u = v.universe;
        let t = ((k * 37 + i * 11) % 101) as f64 / 100.0;
        *x = u.min - 0.1 * (u.max - u.min) + 1.2 * (u.max - u.min) * t;
    }
}

/// Evaluates `s` on 300 inputs with `scratch`, returning the allocations counted meanwhile.
fn count<S: ScratchSpace<f64>>(s: &FuzzySystem<'_, f64>, scratch: &mut S) -> u64 {
    let mut x = [0.0; 8];
    let mut out = [0.0; 4];
    let (x, out) = (&mut x[..s.inputs().len()], &mut out[..s.outputs().len()]);
    let mut checksum = 0.0;
    let before = allocations();
    for k in 0..300 {
        inputs_into(s, k, x);
        s.evaluate(x, scratch, out).unwrap();
        checksum += out[0];
    }
    let used = allocations() - before;
    assert!(checksum.is_finite());
    used
}

fn check(s: &FuzzySystem<'_, f64>) {
    let mut fixed = Box::new(FixedScratch::<f64, 4096, 256, 64, 2>::new());
    check_with(s, &mut *fixed);
}

/// Zero allocations with a `Scratch` and with the given fixed scratch.
fn check_with<F: ScratchSpace<f64>>(s: &FuzzySystem<'_, f64>, fixed: &mut F) {
    let mut scratch = Scratch::new(s);
    assert_eq!(count(s, &mut scratch), 0, "{} with Scratch", s.name());
    let mut out = vec![0.0; s.outputs().len()];
    let mut x = vec![0.0; s.inputs().len()];
    inputs_into(s, 0, &mut x);
    // The fixed scratch must be big enough, or `count` would fail on ScratchTooSmall.
    s.evaluate(&x, fixed, &mut out).unwrap();
    assert_eq!(count(s, fixed), 0, "{} with FixedScratch", s.name());
}

#[test]
fn the_counter_sees_allocations() {
    let before = allocations();
    let v: Vec<u64> = Vec::with_capacity(16);
    assert!(allocations() > before);
    drop(v);
}

#[test]
fn thesis_systems_do_not_allocate() {
    for s in [
        thesis::two_sensor_example::<f64>().unwrap(),
        thesis::obstacle_avoidance::<f64>().unwrap(),
        thesis::move_to_goal::<f64>().unwrap(),
        thesis::move_to_goal_clear_ahead::<f64>().unwrap(),
        thesis::wall_following::<f64>().unwrap(),
    ] {
        check(&s);
    }
    // f32 too.
    let s = thesis::obstacle_avoidance::<f32>().unwrap();
    let mut fixed = FixedScratch::<f32, 256, 64, 16, 1>::new();
    let mut out = [0.0f32];
    let before = allocations();
    for k in 0..200 {
        let x = (k % 23) as f32 * 0.5;
        s.evaluate(&[x, 10.0 - x, x * 0.3, 1.0, x, 2.0], &mut fixed, &mut out)
            .unwrap();
    }
    assert_eq!(allocations() - before, 0);
}

/// 4 inputs x 7 terms, all 7^4 = 2401 rules, built by name from rule text.
fn big_system(aggregation: SNorm, defuzzifier: Defuzzifier) -> FuzzySystem<'static, f64> {
    let mut b = SystemBuilder::<f64>::new("big");
    let tri = |p: f64| Mf::Triangle {
        left: p - 1.0,
        peak: p,
        right: p + 1.0,
    };
    for v in ["a", "b", "c", "d"] {
        let mut vb = b.input(v, 0.0, 6.0);
        for t in 0..7 {
            vb = vb.term(&format!("t{t}"), tri(f64::from(t))).unwrap();
        }
    }
    let mut ob = b.output("out", 0.0, 6.0);
    for t in 0..7 {
        ob = ob.term(&format!("o{t}"), tri(f64::from(t))).unwrap();
    }
    ob.defuzzifier(defuzzifier)
        .no_rule_fired(NoRuleFired::HoldPrevious(3.0));
    for i in 0..7 {
        for j in 0..7 {
            for k in 0..7 {
                for l in 0..7 {
                    let o = (i + j + k + l) / 4;
                    b.rule(&format!(
                        "if a is t{i} and b is t{j} and c is t{k} and d is t{l} then out is o{o}"
                    ))
                    .unwrap();
                }
            }
        }
    }
    b.aggregation(aggregation).implication(TNorm::Minimum);
    b.build().unwrap()
}

#[test]
fn a_2401_rule_system_does_not_allocate() {
    let s = big_system(SNorm::Maximum, Defuzzifier::Centroid);
    assert_eq!(s.rules().len(), 2401);
    check(&s);
    // The mid-point reading fires rules and gives the middle value.
    let out = s.evaluate_to_vec(&[3.0, 3.0, 3.0, 3.0]).unwrap();
    assert!((out[0] - 3.0).abs() < 1e-12, "{out:?}");
}

#[test]
fn other_paths_do_not_allocate() {
    // Unmerged aggregation (one slot per consequent), bisector and maxima, sampled curves,
    // Sugeno.
    // Without merging, one implied slot per consequent: 2401 slots, 6 cut points each.
    let mut fixed = Box::new(FixedScratch::<f64, 17_000, 14_500, 2401, 1>::new());
    for (agg, d) in [
        (SNorm::BoundedSum, Defuzzifier::Bisector),
        (SNorm::AlgebraicSum, Defuzzifier::MeanOfMaximum),
    ] {
        let s = big_system(agg, d);
        let req = s.requirements();
        assert!(
            req.reals() <= 17_000 && req.pairs <= 14_500 && req.implied() <= 2401,
            "{req:?}"
        );
        check_with(&s, &mut *fixed);
    }
    let mut b = SystemBuilder::<f64>::new("curved");
    b.input("x", 0.0, 10.0)
        .term(
            "lo",
            Mf::Gaussian {
                mean: 2.0,
                sigma: 2.0,
            },
        )
        .unwrap()
        .term(
            "hi",
            Mf::Bell {
                center: 8.0,
                width: 2.0,
                slope: 2.0,
            },
        )
        .unwrap();
    b.output("y", 0.0, 10.0)
        .term(
            "a",
            Mf::Gaussian {
                mean: 3.0,
                sigma: 1.0,
            },
        )
        .unwrap()
        .term(
            "b",
            Mf::SShape {
                start: 5.0,
                end: 9.0,
            },
        )
        .unwrap()
        .no_rule_fired(NoRuleFired::Default(0.0));
    b.output("z", -10.0, 10.0)
        .term(
            "lin",
            Mf::Linear {
                coefficients: braitenberg_fuzzy::Seq::Owned(vec![0.5, 1.0]),
            },
        )
        .unwrap()
        .defuzzifier(Defuzzifier::WeightedAverage)
        .no_rule_fired(NoRuleFired::Default(0.0));
    b.rule("if x is lo or x is not very hi then y is a and z is lin")
        .unwrap();
    b.rule("if x is hi then y is somewhat b and z is lin with 0.5")
        .unwrap();
    check(&b.build().unwrap());
}
