//! Every definition error names what is wrong; input policies; no-rule policies; length and
//! scratch errors.

use braitenberg_fuzzy::{
    Consequent, Definition, Defuzzifier, FixedScratch, FuzzyError, FuzzySystem, Hedge, Hedges,
    InputVariable, MembershipFunction as Mf, NoRuleFired, Node, OutOfRange, OutputVariable, Rule,
    Scratch, Seq, SystemBuilder, Term, Universe,
};

use super::common::{gap_system, tri};

const NAN: f64 = f64::NAN;
static ANTE: [Node; 1] = [Node::is(0, 0)];
static CONS: [Consequent; 1] = [Consequent::new(0, 0)];
const INF: f64 = f64::INFINITY;

/// Bad parameters for every shape; each must be refused naming the variable and the term.
fn bad_shapes() -> Vec<(&'static str, Mf<'static, f64>)> {
    vec![
        ("triangle order", tri(2.0, 1.0, 3.0)),
        ("triangle order right", tri(0.0, 3.0, 2.0)),
        ("triangle zero width", tri(1.0, 1.0, 1.0)),
        ("triangle NaN", tri(0.0, NAN, 1.0)),
        ("triangle inf", tri(0.0, 1.0, INF)),
        (
            "trapezoid order",
            Mf::Trapezoid {
                a: 0.0,
                b: 2.0,
                c: 1.0,
                d: 3.0,
            },
        ),
        (
            "trapezoid d < c",
            Mf::Trapezoid {
                a: 0.0,
                b: 1.0,
                c: 3.0,
                d: 2.0,
            },
        ),
        (
            "trapezoid NaN",
            Mf::Trapezoid {
                a: 0.0,
                b: 1.0,
                c: NAN,
                d: 3.0,
            },
        ),
        (
            "trapezoid half-open shoulder",
            Mf::Trapezoid {
                a: -INF,
                b: 0.0,
                c: 1.0,
                d: 3.0,
            },
        ),
        (
            "trapezoid open both sides",
            Mf::Trapezoid {
                a: -INF,
                b: -INF,
                c: INF,
                d: INF,
            },
        ),
        (
            "rectangle order",
            Mf::Rectangle {
                start: 2.0,
                end: 1.0,
            },
        ),
        (
            "rectangle NaN",
            Mf::Rectangle {
                start: NAN,
                end: 1.0,
            },
        ),
        (
            "ramp flat",
            Mf::Ramp {
                start: 1.0,
                end: 1.0,
            },
        ),
        (
            "ramp inf",
            Mf::Ramp {
                start: 1.0,
                end: INF,
            },
        ),
        ("singleton NaN", Mf::Singleton { value: NAN }),
        (
            "gaussian sigma 0",
            Mf::Gaussian {
                mean: 1.0,
                sigma: 0.0,
            },
        ),
        (
            "gaussian sigma < 0",
            Mf::Gaussian {
                mean: 1.0,
                sigma: -1.0,
            },
        ),
        (
            "gaussian NaN",
            Mf::Gaussian {
                mean: NAN,
                sigma: 1.0,
            },
        ),
        (
            "gaussian2 sigma",
            Mf::Gaussian2 {
                mean1: 0.0,
                sigma1: 1.0,
                mean2: 1.0,
                sigma2: 0.0,
            },
        ),
        (
            "gaussian2 NaN",
            Mf::Gaussian2 {
                mean1: NAN,
                sigma1: 1.0,
                mean2: 1.0,
                sigma2: 1.0,
            },
        ),
        (
            "bell width 0",
            Mf::Bell {
                center: 0.0,
                width: 0.0,
                slope: 1.0,
            },
        ),
        (
            "bell NaN",
            Mf::Bell {
                center: 0.0,
                width: 1.0,
                slope: NAN,
            },
        ),
        (
            "sigmoid inf",
            Mf::Sigmoid {
                center: 0.0,
                slope: INF,
            },
        ),
        (
            "dsigmoid NaN",
            Mf::SigmoidDifference {
                slope1: 1.0,
                center1: NAN,
                slope2: 1.0,
                center2: 0.0,
            },
        ),
        (
            "psigmoid inf",
            Mf::SigmoidProduct {
                slope1: 1.0,
                center1: 0.0,
                slope2: -INF,
                center2: 0.0,
            },
        ),
        (
            "s-shape NaN",
            Mf::SShape {
                start: NAN,
                end: 1.0,
            },
        ),
        (
            "z-shape inf",
            Mf::ZShape {
                start: 0.0,
                end: INF,
            },
        ),
        (
            "pi-shape NaN",
            Mf::PiShape {
                a: 0.0,
                b: 1.0,
                c: NAN,
                d: 3.0,
            },
        ),
        (
            "points empty",
            Mf::PiecewiseLinear {
                points: Seq::Owned(vec![]),
            },
        ),
        (
            "points decreasing",
            Mf::PiecewiseLinear {
                points: Seq::Owned(vec![(1.0, 0.0), (0.5, 1.0)]),
            },
        ),
        (
            "points degree > 1",
            Mf::PiecewiseLinear {
                points: Seq::Owned(vec![(0.0, 0.0), (1.0, 1.5)]),
            },
        ),
        (
            "points NaN",
            Mf::PiecewiseLinear {
                points: Seq::Owned(vec![(0.0, NAN)]),
            },
        ),
        ("constant NaN", Mf::Constant { value: NAN }),
        (
            "linear inf",
            Mf::Linear {
                coefficients: Seq::Owned(vec![1.0, INF]),
            },
        ),
    ]
}

#[test]
fn every_bad_shape_is_refused_naming_variable_and_term() {
    let shapes = bad_shapes();
    assert_eq!(shapes.len(), 34);
    for (what, mf) in shapes {
        // Free-standing term: names the term.
        let e = Term::new("wobbly", mf.clone()).unwrap_err();
        assert!(
            matches!(e, FuzzyError::InvalidMembership { term, .. } if term.as_str() == "wobbly"),
            "{what}: {e:?}"
        );
        assert!(e.to_string().contains("`wobbly`"), "{what}: {e}");
        // Through the builder: names the variable and the term.
        let mut b = SystemBuilder::<f64>::new("s");
        let e = b
            .input("distance", 0.0, 10.0)
            .term("wobbly", mf.clone())
            .err()
            .unwrap();
        match e {
            FuzzyError::InvalidMembership {
                variable,
                term,
                reason,
            } => {
                assert_eq!(variable.as_str(), "distance", "{what}");
                assert_eq!(term.as_str(), "wobbly", "{what}");
                assert!(!reason.is_empty());
            }
            other => panic!("{what}: {other:?}"),
        }
        let s = e.to_string();
        assert!(
            s.contains("`distance`") && s.contains("`wobbly`"),
            "{what}: {s}"
        );
        // Through a borrowed definition checked by FuzzySystem::new.
        let terms = [Term {
            name: "wobbly".into(),
            membership: mf,
        }];
        let inputs = [InputVariable::borrowed(
            "distance",
            Universe::new(0.0, 10.0),
            &terms,
        )];
        let out_terms = [Term::borrowed("t", tri(0.0, 1.0, 2.0))];
        let outputs = [OutputVariable::borrowed(
            "y",
            Universe::new(0.0, 2.0),
            &out_terms,
        )];
        let rules = [Rule::borrowed(&ANTE, &CONS, 1.0)];
        let e = FuzzySystem::new(Definition::borrowed("s", &inputs, &outputs, &rules)).unwrap_err();
        let ok = match e {
            // Sugeno terms on an input are refused as a variable error first or as a bad
            // membership; both name the variable.
            FuzzyError::InvalidMembership { variable, term, .. } => {
                variable.as_str() == "distance" && term.as_str() == "wobbly"
            }
            FuzzyError::InvalidVariable { variable, .. } => variable.as_str() == "distance",
            _ => false,
        };
        assert!(ok, "{what}: {e:?}");
    }
}

/// One-input one-output definition pieces for the structural checks below.
struct Parts {
    in_terms: Vec<Term<'static, f64>>,
    out_terms: Vec<Term<'static, f64>>,
}

fn parts() -> Parts {
    Parts {
        in_terms: vec![
            Term::borrowed("near", tri(0.0, 0.0, 5.0)),
            Term::borrowed("far", tri(0.0, 5.0, 5.0)),
        ],
        out_terms: vec![
            Term::borrowed("slow", tri(0.0, 0.0, 1.0)),
            Term::borrowed("fast", tri(0.0, 1.0, 1.0)),
        ],
    }
}

fn system(
    inputs: Vec<InputVariable<'static, f64>>,
    outputs: Vec<OutputVariable<'static, f64>>,
    rules: Vec<Rule<'static, f64>>,
) -> Result<FuzzySystem<'static, f64>, FuzzyError> {
    FuzzySystem::new(Definition {
        name: "s".into(),
        inputs: Seq::Owned(inputs),
        outputs: Seq::Owned(outputs),
        rules: Seq::Owned(rules),
        operators: braitenberg_fuzzy::Operators::MAMDANI,
        resolution: 100,
    })
}

fn input(name: &'static str, terms: Vec<Term<'static, f64>>) -> InputVariable<'static, f64> {
    InputVariable {
        name: name.into(),
        universe: Universe::new(0.0, 5.0),
        terms: Seq::Owned(terms),
        out_of_range: OutOfRange::Clamp,
    }
}

fn output(name: &'static str, terms: Vec<Term<'static, f64>>) -> OutputVariable<'static, f64> {
    OutputVariable {
        name: name.into(),
        universe: Universe::new(0.0, 1.0),
        terms: Seq::Owned(terms),
        defuzzifier: Defuzzifier::Centroid,
        no_rule_fired: NoRuleFired::Error,
        clamp_to_universe: false,
    }
}

fn rule(ante: &[Node], cons: &[Consequent], weight: f64) -> Rule<'static, f64> {
    Rule {
        antecedent: Seq::Owned(ante.to_vec()),
        consequents: Seq::Owned(cons.to_vec()),
        weight,
    }
}

fn ok_rule() -> Rule<'static, f64> {
    rule(&[Node::is(0, 0)], &[Consequent::new(0, 0)], 1.0)
}

#[test]
fn the_reference_definition_is_valid() {
    let p = parts();
    assert!(
        system(
            vec![input("dist", p.in_terms)],
            vec![output("speed", p.out_terms)],
            vec![ok_rule()]
        )
        .is_ok()
    );
}

#[test]
fn universes_and_names() {
    let p = parts();
    for (min, max) in [(1.0, 1.0), (2.0, 1.0), (NAN, 1.0), (0.0, INF)] {
        let mut i = input("dist", p.in_terms.clone());
        i.universe = Universe::new(min, max);
        let e = system(
            vec![i],
            vec![output("speed", p.out_terms.clone())],
            vec![ok_rule()],
        );
        assert!(
            matches!(e, Err(FuzzyError::InvalidUniverse { variable, .. }) if variable.as_str() == "dist"),
            "{e:?}"
        );
        let mut o = output("speed", p.out_terms.clone());
        o.universe = Universe::new(min, max);
        let e = system(
            vec![input("dist", p.in_terms.clone())],
            vec![o],
            vec![ok_rule()],
        );
        assert!(
            matches!(e, Err(FuzzyError::InvalidUniverse { variable, .. }) if variable.as_str() == "speed"),
            "{e:?}"
        );
    }
    // Duplicate variable names (input/input and input/output).
    let e = system(
        vec![
            input("dist", p.in_terms.clone()),
            input("dist", p.in_terms.clone()),
        ],
        vec![output("speed", p.out_terms.clone())],
        vec![ok_rule()],
    );
    assert!(matches!(e, Err(FuzzyError::DuplicateName { name }) if name.as_str() == "dist"));
    let e = system(
        vec![input("speed", p.in_terms.clone())],
        vec![output("speed", p.out_terms.clone())],
        vec![ok_rule()],
    );
    assert!(matches!(e, Err(FuzzyError::DuplicateName { name }) if name.as_str() == "speed"));
    // Duplicate term names.
    let mut terms = p.in_terms.clone();
    terms.push(Term::borrowed("near", tri(1.0, 2.0, 3.0)));
    let e = system(
        vec![input("dist", terms)],
        vec![output("speed", p.out_terms.clone())],
        vec![ok_rule()],
    );
    assert!(matches!(e, Err(FuzzyError::DuplicateName { name }) if name.as_str() == "near"));
    let e = e.unwrap_err().to_string();
    assert!(e.contains("`near`"), "{e}");
    // A variable without terms names it.
    let e = system(
        vec![input("dist", vec![])],
        vec![output("speed", p.out_terms.clone())],
        vec![ok_rule()],
    );
    assert!(
        matches!(e, Err(FuzzyError::InvalidVariable { variable, .. }) if variable.as_str() == "dist")
    );
}

#[test]
fn bad_rules_name_the_rule() {
    let p = parts();
    let check = |rules: Vec<Rule<'static, f64>>| {
        system(
            vec![input("dist", p.in_terms.clone())],
            vec![output("speed", p.out_terms.clone())],
            rules,
        )
    };
    let bad_structures: Vec<Rule<'static, f64>> = vec![
        rule(&[Node::is(1, 0)], &[Consequent::new(0, 0)], 1.0), // no input 1
        rule(&[Node::is(0, 2)], &[Consequent::new(0, 0)], 1.0), // no term 2
        rule(&[Node::is(0, 0)], &[Consequent::new(1, 0)], 1.0), // no output 1
        rule(&[Node::is(0, 0)], &[Consequent::new(0, 5)], 1.0), // no output term 5
        rule(&[], &[Consequent::new(0, 0)], 1.0),               // empty antecedent
        rule(&[Node::is(0, 0)], &[], 1.0),                      // no consequent
        rule(&[Node::is(0, 0), Node::And], &[Consequent::new(0, 0)], 1.0),
        rule(&[Node::Not], &[Consequent::new(0, 0)], 1.0),
        rule(
            &[Node::is(0, 0), Node::is(0, 1)],
            &[Consequent::new(0, 0)],
            1.0,
        ),
    ];
    for bad in bad_structures {
        let e = check(vec![ok_rule(), ok_rule(), bad.clone()]);
        assert!(
            matches!(e, Err(FuzzyError::InvalidRule { rule: 2, .. })),
            "{bad:?}: {e:?}"
        );
        assert!(e.unwrap_err().to_string().starts_with("rule 3:"));
    }
    // Too deep an antecedent: 33 pending operands.
    let mut deep: Vec<Node> = vec![Node::is(0, 0); 33];
    deep.extend(vec![Node::Or; 32]);
    let e = check(vec![rule(&deep, &[Consequent::new(0, 0)], 1.0)]);
    assert!(
        matches!(e, Err(FuzzyError::InvalidRule { rule: 0, .. })),
        "{e:?}"
    );
    let mut ok_deep: Vec<Node> = vec![Node::is(0, 0); 32];
    ok_deep.extend(vec![Node::Or; 31]);
    assert!(check(vec![rule(&ok_deep, &[Consequent::new(0, 0)], 1.0)]).is_ok());
    // Weights outside [0, 1] or NaN.
    for w in [-0.1, 1.0 + 1e-12, NAN, INF] {
        let e = check(vec![
            ok_rule(),
            rule(&[Node::is(0, 0)], &[Consequent::new(0, 0)], w),
        ]);
        match e {
            Err(FuzzyError::InvalidWeight { rule: 1, weight }) => {
                assert!(weight.is_nan() || weight == w);
            }
            other => panic!("{w}: {other:?}"),
        }
    }
    for w in [0.0, 0.5, 1.0] {
        assert!(check(vec![rule(&[Node::is(0, 0)], &[Consequent::new(0, 0)], w)]).is_ok());
    }
    // A hedge on a Sugeno consequent.
    let mut sugeno = output(
        "speed",
        vec![Term::borrowed("c", Mf::Constant { value: 0.5 })],
    );
    sugeno.defuzzifier = Defuzzifier::WeightedAverage;
    let hedged = Consequent {
        output: 0,
        term: 0,
        hedges: Hedges::new(&[Hedge::Very]).unwrap(),
    };
    let e = system(
        vec![input("dist", p.in_terms.clone())],
        vec![sugeno],
        vec![rule(&[Node::is(0, 0)], &[hedged], 1.0)],
    );
    assert!(
        matches!(e, Err(FuzzyError::InvalidRule { rule: 0, .. })),
        "{e:?}"
    );
}

#[test]
fn sugeno_and_mamdani_do_not_mix() {
    let p = parts();
    let with_out = |o: OutputVariable<'static, f64>| {
        system(
            vec![input("dist", p.in_terms.clone())],
            vec![o],
            vec![ok_rule()],
        )
    };
    let names_speed = |e: Result<FuzzySystem<'static, f64>, FuzzyError>| match e {
        Err(FuzzyError::InvalidVariable { variable, .. }) => variable.as_str() == "speed",
        Err(FuzzyError::InvalidMembership { variable, .. }) => variable.as_str() == "speed",
        _ => false,
    };
    // A Sugeno defuzzifier on a triangle.
    let mut o = output("speed", p.out_terms.clone());
    o.defuzzifier = Defuzzifier::WeightedAverage;
    assert!(names_speed(with_out(o)));
    // A Constant in a centroid output.
    let mut terms = p.out_terms.clone();
    terms.push(Term::borrowed("c", Mf::Constant { value: 0.5 }));
    assert!(names_speed(with_out(output("speed", terms))));
    // Singletons mixed with other shapes.
    let mut terms = p.out_terms.clone();
    terms.push(Term::borrowed("s", Mf::Singleton { value: 0.5 }));
    assert!(names_speed(with_out(output("speed", terms))));
    // A singleton outside the universe.
    let o = output(
        "speed",
        vec![Term::borrowed("s", Mf::Singleton { value: 2.0 })],
    );
    assert!(names_speed(with_out(o)));
    // Linear coefficient count: one input needs 2 coefficients.
    for n in [1, 3] {
        let mut o = output(
            "speed",
            vec![Term::borrowed(
                "lin",
                Mf::Linear {
                    coefficients: Seq::Owned(vec![0.5; n]),
                },
            )],
        );
        o.defuzzifier = Defuzzifier::WeightedSum;
        let e = with_out(o);
        assert!(
            matches!(e, Err(FuzzyError::InvalidMembership { variable, term, .. }) if variable.as_str() == "speed" && term.as_str() == "lin"),
            "{n}: {e:?}"
        );
    }
    let mut o = output(
        "speed",
        vec![Term::borrowed(
            "lin",
            Mf::Linear {
                coefficients: Seq::Owned(vec![0.5; 2]),
            },
        )],
    );
    o.defuzzifier = Defuzzifier::WeightedSum;
    assert!(with_out(o).is_ok());
    // A Sugeno term on an input.
    let e = system(
        vec![input(
            "dist",
            vec![Term::borrowed("c", Mf::Constant { value: 1.0 })],
        )],
        vec![output("speed", p.out_terms.clone())],
        vec![ok_rule()],
    );
    assert!(
        matches!(e, Err(FuzzyError::InvalidVariable { variable, .. }) if variable.as_str() == "dist"),
        "{e:?}"
    );
    // A non-finite no-rule value.
    let mut o = output("speed", p.out_terms.clone());
    o.no_rule_fired = NoRuleFired::HoldPrevious(NAN);
    assert!(names_speed(with_out(o)));
}

fn ramp_system(policy: OutOfRange) -> FuzzySystem<'static, f64> {
    // One input on [0, 10] with `up = Ramp(-1 -> 30)` (fires everywhere) and a Sugeno output
    // `y = x`, so the output is the effective (clamped or raw) input value.
    let mut b = SystemBuilder::<f64>::new("ramp");
    b.input("x", 0.0, 10.0)
        .term(
            "up",
            Mf::Ramp {
                start: -1.0,
                end: 30.0,
            },
        )
        .unwrap()
        .out_of_range(policy);
    b.output("y", -100.0, 100.0)
        .term(
            "lin",
            Mf::Linear {
                coefficients: Seq::Owned(vec![1.0, 0.0]),
            },
        )
        .unwrap()
        .defuzzifier(Defuzzifier::WeightedAverage);
    b.rule("if x is up then y is lin").unwrap();
    b.build().unwrap()
}

#[test]
fn input_policies() {
    let mut out = [0.0];
    // Clamp: 12 acts as 10, -3 as 0.
    let s = ramp_system(OutOfRange::Clamp);
    let mut sc = Scratch::new(&s);
    s.evaluate(&[12.0], &mut sc, &mut out).unwrap();
    assert_eq!(out[0], 10.0);
    s.evaluate(&[-3.0], &mut sc, &mut out).unwrap();
    assert_eq!(out[0], 0.0);
    s.evaluate(&[4.0], &mut sc, &mut out).unwrap();
    assert_eq!(out[0], 4.0);
    // Allow: the raw value is used.
    let s = ramp_system(OutOfRange::Allow);
    let mut sc = Scratch::new(&s);
    s.evaluate(&[12.0], &mut sc, &mut out).unwrap();
    assert_eq!(out[0], 12.0);
    // And fuzzified raw: up(12) = 13/31.
    assert!((s.firing_strengths(&sc)[0] - 13.0 / 31.0).abs() < 1e-15);
    // Reject: an error with the variable, the value and the bounds; outputs untouched.
    let s = ramp_system(OutOfRange::Reject);
    let mut sc = Scratch::new(&s);
    out[0] = 77.0;
    let e = s.evaluate(&[12.5], &mut sc, &mut out).unwrap_err();
    assert_eq!(
        e,
        FuzzyError::InputOutOfRange {
            variable: "x".into(),
            value: 12.5,
            min: 0.0,
            max: 10.0
        }
    );
    let msg = e.to_string();
    assert!(
        msg.contains("12.5") && msg.contains("[0, 10]") && msg.contains("`x`"),
        "{msg}"
    );
    assert_eq!(out[0], 77.0);
    // The bounds themselves are inside.
    s.evaluate(&[10.0], &mut sc, &mut out).unwrap();
    assert_eq!(out[0], 10.0);
    s.evaluate(&[0.0], &mut sc, &mut out).unwrap();
    assert_eq!(out[0], 0.0);
    // NaN and infinities are errors under every policy.
    for policy in [OutOfRange::Clamp, OutOfRange::Reject, OutOfRange::Allow] {
        let s = ramp_system(policy);
        let mut sc = Scratch::new(&s);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            out[0] = 5.5;
            let e = s.evaluate(&[bad], &mut sc, &mut out).unwrap_err();
            assert_eq!(
                e,
                FuzzyError::InputNotFinite {
                    variable: "x".into()
                },
                "{policy:?}"
            );
            assert_eq!(out[0], 5.5);
        }
    }
}

#[test]
fn no_rule_fired_default() {
    let s = gap_system(NoRuleFired::Default(3.5));
    let mut sc = Scratch::new(&s);
    let mut out = [0.0];
    s.evaluate(&[5.0], &mut sc, &mut out).unwrap();
    assert_eq!(out[0], 3.5);
    assert!(!s.output_fired(&sc, 0));
    s.evaluate(&[1.0], &mut sc, &mut out).unwrap();
    assert!((out[0] - 2.0).abs() < 1e-12);
    assert!(s.output_fired(&sc, 0));
    s.evaluate(&[5.0], &mut sc, &mut out).unwrap();
    assert_eq!(out[0], 3.5);
}

#[test]
fn no_rule_fired_hold_previous() {
    let s = gap_system(NoRuleFired::HoldPrevious(0.25));
    let mut sc = Scratch::new(&s);
    let mut out = [0.0];
    // Before any output: the initial value.
    s.evaluate(&[5.0], &mut sc, &mut out).unwrap();
    assert_eq!(out[0], 0.25);
    s.evaluate(&[4.0], &mut sc, &mut out).unwrap();
    assert_eq!(out[0], 0.25);
    // A rule fires: x = 9 is `high` -> y is b, centroid 8.
    s.evaluate(&[9.0], &mut sc, &mut out).unwrap();
    assert!((out[0] - 8.0).abs() < 1e-12);
    let held = out[0];
    // Then nothing fires: the previous output is held.
    out[0] = -1.0;
    s.evaluate(&[5.0], &mut sc, &mut out).unwrap();
    assert_eq!(out[0], held);
    s.evaluate(&[1.0], &mut sc, &mut out).unwrap();
    assert!((out[0] - 2.0).abs() < 1e-12);
    let held = out[0];
    s.evaluate(&[6.0], &mut sc, &mut out).unwrap();
    assert_eq!(out[0], held);
    // A fresh scratch starts again from the initial value.
    let mut fresh = Scratch::new(&s);
    s.evaluate(&[6.0], &mut fresh, &mut out).unwrap();
    assert_eq!(out[0], 0.25);
    // An error in between (here: NaN input) does not disturb the held value.
    s.evaluate(&[9.0], &mut sc, &mut out).unwrap();
    assert!(s.evaluate(&[f64::NAN], &mut sc, &mut out).is_err());
    s.evaluate(&[5.0], &mut sc, &mut out).unwrap();
    assert!((out[0] - 8.0).abs() < 1e-12);
}

#[test]
fn no_rule_fired_error() {
    let s = gap_system(NoRuleFired::Error);
    let mut sc = Scratch::new(&s);
    let mut out = [42.0];
    let e = s.evaluate(&[5.0], &mut sc, &mut out).unwrap_err();
    assert_eq!(e, FuzzyError::NoRuleFired { output: "y".into() });
    assert!(e.to_string().contains("`y`"));
    assert_eq!(out[0], 42.0);
    s.evaluate(&[1.0], &mut sc, &mut out).unwrap();
    assert!((out[0] - 2.0).abs() < 1e-12);
    // Under every defuzzifier (a zero-weight rule does not count as fired either).
    for d in [
        Defuzzifier::Bisector,
        Defuzzifier::MeanOfMaximum,
        Defuzzifier::SmallestOfMaximum,
        Defuzzifier::LargestOfMaximum,
    ] {
        let mut b = SystemBuilder::<f64>::new("gap");
        b.input("x", 0.0, 10.0)
            .term("low", tri(0.0, 1.0, 2.0))
            .unwrap();
        b.output("y", 0.0, 10.0)
            .term("a", tri(0.0, 2.0, 4.0))
            .unwrap()
            .defuzzifier(d);
        b.rule("if x is low then y is a").unwrap();
        b.rule("if x is not low then y is a with 0").unwrap();
        let s = b.build().unwrap();
        let mut sc = Scratch::new(&s);
        assert_eq!(
            s.evaluate(&[5.0], &mut sc, &mut out),
            Err(FuzzyError::NoRuleFired { output: "y".into() }),
            "{d:?}"
        );
    }
}

#[test]
fn wrong_lengths_and_small_scratch() {
    let s = gap_system(NoRuleFired::Error);
    let mut sc = Scratch::new(&s);
    let mut out = [0.0];
    assert_eq!(
        s.evaluate(&[1.0, 2.0], &mut sc, &mut out),
        Err(FuzzyError::WrongLength {
            what: "inputs",
            expected: 1,
            found: 2
        })
    );
    assert_eq!(
        s.evaluate(&[], &mut sc, &mut out),
        Err(FuzzyError::WrongLength {
            what: "inputs",
            expected: 1,
            found: 0
        })
    );
    assert_eq!(
        s.evaluate(&[1.0], &mut sc, &mut []),
        Err(FuzzyError::WrongLength {
            what: "outputs",
            expected: 1,
            found: 0
        })
    );
    let req = s.requirements();
    // reals = rules + inputs * terms + inputs + breakpoints.
    assert_eq!(req.rules, 2);
    assert_eq!(req.reals(), 2 + 2 + 1 + req.breakpoints);
    let mut tiny = FixedScratch::<f64, 1, 1, 1, 1>::new();
    let e = s.evaluate(&[1.0], &mut tiny, &mut out).unwrap_err();
    assert_eq!(
        e,
        FuzzyError::ScratchTooSmall {
            what: "reals",
            needed: req.reals(),
            available: 1
        }
    );
    assert!(e.to_string().contains("`reals`"));
    // Big enough reals, too few pairs / implied / outputs.
    assert!(req.pairs > 1 && req.implied() == 2 && req.reals() <= 64 && req.pairs <= 64);
    let mut few_pairs = FixedScratch::<f64, 64, 1, 64, 1>::new();
    assert_eq!(
        s.evaluate(&[1.0], &mut few_pairs, &mut out),
        Err(FuzzyError::ScratchTooSmall {
            what: "pairs",
            needed: req.pairs,
            available: 1
        })
    );
    let mut few_implied = FixedScratch::<f64, 64, 64, 1, 1>::new();
    assert!(matches!(
        s.evaluate(&[1.0], &mut few_implied, &mut out),
        Err(FuzzyError::ScratchTooSmall {
            what: "implied",
            needed: 2,
            available: 1
        })
    ));
    let mut no_outputs = FixedScratch::<f64, 64, 64, 8, 0>::new();
    assert!(matches!(
        s.evaluate(&[1.0], &mut no_outputs, &mut out),
        Err(FuzzyError::ScratchTooSmall {
            what: "outputs",
            needed: 1,
            available: 0
        })
    ));
    // A scratch sized for another (smaller) system is refused, not overrun.
    let small = ramp_system(OutOfRange::Clamp);
    let mut other = Scratch::new(&small);
    assert!(matches!(
        s.evaluate(&[1.0], &mut other, &mut out),
        Err(FuzzyError::ScratchTooSmall { .. })
    ));
    // Exactly the requirements is enough.
    let mut exact = Scratch::<f64>::with_requirements(req);
    s.evaluate(&[1.0], &mut exact, &mut out).unwrap();
    assert!((out[0] - 2.0).abs() < 1e-12);
}

#[test]
fn configuration_errors() {
    let p = parts();
    // No inputs.
    assert!(matches!(
        system(vec![], vec![output("speed", p.out_terms.clone())], vec![]),
        Err(FuzzyError::InvalidConfiguration { .. })
    ));
    // Bad resolution.
    let mut b = SystemBuilder::<f64>::new("s");
    b.input("x", 0.0, 1.0)
        .term("t", tri(0.0, 0.5, 1.0))
        .unwrap();
    b.output("y", 0.0, 1.0)
        .term("t", tri(0.0, 0.5, 1.0))
        .unwrap();
    b.rule("if x is t then y is t").unwrap();
    b.resolution(1);
    assert!(matches!(
        b.build(),
        Err(FuzzyError::InvalidConfiguration { .. })
    ));
    b.resolution(2);
    assert!(b.build().is_ok());
}
