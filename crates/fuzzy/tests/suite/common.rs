//! Helpers shared by the test modules.

use braitenberg_fuzzy::{
    Defuzzifier, FuzzySystem, MembershipFunction as Mf, NoRuleFired, Real, SNorm, Scratch,
    SystemBuilder, TNorm, thesis,
};

/// `Triangle(left, peak, right)`.
pub fn tri(left: f64, peak: f64, right: f64) -> Mf<'static, f64> {
    Mf::Triangle { left, peak, right }
}

/// `Trapezoid(a, b, c, d)`.
pub fn trap(a: f64, b: f64, c: f64, d: f64) -> Mf<'static, f64> {
    Mf::Trapezoid { a, b, c, d }
}

/// `Rectangle(start, end)`.
pub fn rect(start: f64, end: f64) -> Mf<'static, f64> {
    Mf::Rectangle { start, end }
}

/// `Ramp(start -> end)`.
pub fn ramp<T: Real>(start: T, end: T) -> Mf<'static, T> {
    Mf::Ramp { start, end }
}

/// The f32 copy of a shape (every parameter rounded to f32).
pub fn to_f32(mf: &Mf<'static, f64>) -> Mf<'static, f32> {
    mf.map(|v| v as f32)
}

/// The five thesis systems, in the order of chapter 5.
pub fn thesis_systems() -> [FuzzySystem<'static, f64>; 5] {
    [
        thesis::two_sensor_example().unwrap(),
        thesis::obstacle_avoidance().unwrap(),
        thesis::move_to_goal().unwrap(),
        thesis::move_to_goal_clear_ahead().unwrap(),
        thesis::wall_following().unwrap(),
    ]
}

/// `|a - b| <= tol`, with a message.
#[track_caller]
pub fn assert_close(a: f64, b: f64, tol: f64, what: &str) {
    assert!(
        (a - b).abs() <= tol,
        "{what}: {a} vs {b} (diff {:e}, tol {tol:e})",
        (a - b).abs()
    );
}

/// One input `x` on `[0, 10]` with the terms `low = Tri(0, 1, 2)` and `high = Tri(8, 9, 10)`,
/// one output `y` on `[0, 10]` with `a = Tri(0, 2, 4)` and `b = Tri(6, 8, 10)`, rules
/// `x is low -> y is a`, `x is high -> y is b`. Inputs in `(2, 8)` fire no rule.
pub fn gap_system(policy: NoRuleFired<f64>) -> FuzzySystem<'static, f64> {
    let mut b = SystemBuilder::<f64>::new("gap");
    b.input("x", 0.0, 10.0)
        .term(
            "low",
            Mf::Triangle {
                left: 0.0,
                peak: 1.0,
                right: 2.0,
            },
        )
        .unwrap()
        .term(
            "high",
            Mf::Triangle {
                left: 8.0,
                peak: 9.0,
                right: 10.0,
            },
        )
        .unwrap();
    b.output("y", 0.0, 10.0)
        .term(
            "a",
            Mf::Triangle {
                left: 0.0,
                peak: 2.0,
                right: 4.0,
            },
        )
        .unwrap()
        .term(
            "b",
            Mf::Triangle {
                left: 6.0,
                peak: 8.0,
                right: 10.0,
            },
        )
        .unwrap()
        .no_rule_fired(policy);
    b.rule("if x is low then y is a").unwrap();
    b.rule("if x is high then y is b").unwrap();
    b.build().unwrap()
}

/// A Mamdani system whose firing strengths are set directly: input `in{i}` on `[0, 1]` has the
/// one term `t = Ramp(0 -> 1)`, so rule `i` (`if in{i} is t then out is [hedges] term`) fires at
/// exactly the value given to input `i`.
pub fn direct_system<T: Real>(
    universe: (T, T),
    terms: &[Mf<'static, T>],
    rules: &[(usize, &str)],
    implication: TNorm,
    aggregation: SNorm,
    defuzzifier: Defuzzifier,
    resolution: usize,
) -> FuzzySystem<'static, T> {
    let mut b = SystemBuilder::<T>::new("direct");
    for i in 0..rules.len() {
        b.input(&format!("in{i}"), T::ZERO, T::ONE)
            .term("t", ramp(T::ZERO, T::ONE))
            .unwrap();
    }
    let mut out = b.output("out", universe.0, universe.1);
    for (k, t) in terms.iter().enumerate() {
        out = out.term(&format!("s{k}"), t.clone()).unwrap();
    }
    out.defuzzifier(defuzzifier)
        .no_rule_fired(NoRuleFired::Default(-T::ONE));
    for (i, (term, hedges)) in rules.iter().enumerate() {
        b.rule(&format!("if in{i} is t then out is {hedges} s{term}"))
            .unwrap();
    }
    b.implication(implication)
        .aggregation(aggregation)
        .resolution(resolution);
    b.build().unwrap()
}

/// Evaluates a one-output system with a fresh [`Scratch`], returning the output and the scratch.
pub fn eval1(system: &FuzzySystem<'static, f64>, inputs: &[f64]) -> (f64, Scratch<f64>) {
    let mut scratch = Scratch::new(system);
    let mut out = [0.0];
    system.evaluate(inputs, &mut scratch, &mut out).unwrap();
    (out[0], scratch)
}
