//! File formats: MATLAB `.fis`, fuzzylite `.fll`, IEC 61131-7 `.fcl`.
#![cfg(feature = "std")]
#![allow(
    clippy::float_cmp,
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::needless_range_loop,
    clippy::unreadable_literal,
    clippy::too_many_lines,
    unreachable_pub
)]

use std::path::PathBuf;

use braitenberg_fuzzy::formats::{self, ErrorKind, Format, FormatError, fcl, fis, fll};
use braitenberg_fuzzy::{
    Consequent, Definition, Defuzzifier, FuzzySystem, Hedge, Hedges, InputVariable,
    MembershipFunction as Mf, NoRuleFired, Node, Operators, OutOfRange, OutputVariable, Rule,
    SNorm, Seq, TNorm, Term, Text, Universe, thesis,
};

type Def = Definition<'static, f64>;

const SYSTEMS: [&str; 5] = [
    "two_sensor_example",
    "obstacle_avoidance",
    "move_to_goal",
    "move_to_goal_clear_ahead",
    "wall_following",
];

fn builtin(name: &str) -> FuzzySystem<'static, f64> {
    match name {
        "two_sensor_example" => thesis::two_sensor_example(),
        "obstacle_avoidance" => thesis::obstacle_avoidance(),
        "move_to_goal" => thesis::move_to_goal(),
        "move_to_goal_clear_ahead" => thesis::move_to_goal_clear_ahead(),
        "wall_following" => thesis::wall_following(),
        _ => unreachable!(),
    }
    .unwrap()
}

fn data(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("data")
        .join(rel)
}

const FORMATS: [(Format, &str); 3] = [
    (Format::Fis, "fis"),
    (Format::Fll, "fll"),
    (Format::Fcl, "fcl"),
];

/// The shipped thesis files are what the writers produce now (`UPDATE_GOLDEN=1` rewrites them).
#[test]
fn thesis_files_are_up_to_date() {
    let update = std::env::var_os("UPDATE_GOLDEN").is_some();
    for name in SYSTEMS {
        let sys = builtin(name);
        for (format, ext) in FORMATS {
            let text = format
                .write(sys.definition())
                .unwrap_or_else(|e| panic!("{name}.{ext}: {e}"));
            let path = data(&format!("thesis/{name}.{ext}"));
            if update {
                std::fs::create_dir_all(path.parent().unwrap()).unwrap();
                std::fs::write(&path, &text).unwrap();
            } else {
                let on_disk = std::fs::read_to_string(&path).unwrap_or_else(|e| {
                    panic!("{}: {e} (run with UPDATE_GOLDEN=1)", path.display())
                });
                assert_eq!(
                    on_disk,
                    text,
                    "{} is stale; run with UPDATE_GOLDEN=1",
                    path.display()
                );
            }
        }
    }
}

/// Grid points over every input's universe (and a little beyond it).
fn grid(sys: &FuzzySystem<'static, f64>, per_axis: usize) -> Vec<Vec<f64>> {
    let n = sys.inputs().len();
    let axes: Vec<Vec<f64>> = sys
        .inputs()
        .iter()
        .map(|v| {
            let (lo, hi) = (v.universe.min, v.universe.max);
            let w = hi - lo;
            (0..per_axis)
                .map(|i| lo - 0.05 * w + 1.1 * w * i as f64 / (per_axis - 1) as f64)
                .collect()
        })
        .collect();
    let mut out = Vec::new();
    let total = per_axis.pow(n as u32);
    for mut k in 0..total {
        let mut p = Vec::with_capacity(n);
        for a in &axes {
            p.push(a[k % per_axis]);
            k /= per_axis;
        }
        out.push(p);
    }
    out
}

/// Loading each shipped file gives the built-in system's outputs on a grid of inputs.
#[test]
fn thesis_files_evaluate_like_the_builtin_systems() {
    for name in SYSTEMS {
        let reference = builtin(name);
        let per_axis = if reference.inputs().len() > 3 { 4 } else { 9 };
        let points = grid(&reference, per_axis);
        for (_, ext) in FORMATS {
            let def = formats::load(data(&format!("thesis/{name}.{ext}"))).unwrap();
            let sys = FuzzySystem::new(def).unwrap();
            for p in &points {
                let a = reference.evaluate_to_vec(p).unwrap();
                let b = sys.evaluate_to_vec(p).unwrap();
                for (x, y) in a.iter().zip(&b) {
                    assert!((x - y).abs() <= 1e-12, "{name}.{ext} at {p:?}: {x} vs {y}");
                }
            }
        }
    }
}

// ---- round trips ------------------------------------------------------------------------

fn tri(l: f64, p: f64, r: f64) -> Mf<'static, f64> {
    Mf::Triangle {
        left: l,
        peak: p,
        right: r,
    }
}

fn term(name: &str, m: Mf<'static, f64>) -> Term<'static, f64> {
    Term {
        name: Text::Owned(name.into()),
        membership: m,
    }
}

fn input(
    name: &str,
    lo: f64,
    hi: f64,
    terms: Vec<Term<'static, f64>>,
    oor: OutOfRange,
) -> InputVariable<'static, f64> {
    InputVariable {
        name: Text::Owned(name.into()),
        universe: Universe::new(lo, hi),
        terms: Seq::Owned(terms),
        out_of_range: oor,
    }
}

fn output(
    name: &str,
    lo: f64,
    hi: f64,
    terms: Vec<Term<'static, f64>>,
    d: Defuzzifier,
    nrf: NoRuleFired<f64>,
) -> OutputVariable<'static, f64> {
    OutputVariable {
        name: Text::Owned(name.into()),
        universe: Universe::new(lo, hi),
        terms: Seq::Owned(terms),
        defuzzifier: d,
        no_rule_fired: nrf,
        clamp_to_universe: false,
    }
}

fn rule(nodes: Vec<Node>, cons: Vec<Consequent>, w: f64) -> Rule<'static, f64> {
    Rule {
        antecedent: Seq::Owned(nodes),
        consequents: Seq::Owned(cons),
        weight: w,
    }
}

/// The second input of the all-shapes systems: `y` on `[-1, 1]`, two triangles, clamped.
fn y_input() -> InputVariable<'static, f64> {
    input(
        "y",
        -1.0,
        1.0,
        vec![
            term("lo", tri(-1.0, -1.0, 0.0)),
            term("hi", tri(0.0, 1.0, 1.0)),
        ],
        OutOfRange::Clamp,
    )
}

/// Every MATLAB-named shape on inputs, as one Mamdani system.
fn all_matlab_shapes() -> Vec<Term<'static, f64>> {
    vec![
        term("tri", tri(0.0, 1.0, 2.0)),
        term(
            "trap",
            Mf::Trapezoid {
                a: 1.0,
                b: 2.0,
                c: 3.0,
                d: 4.0,
            },
        ),
        term(
            "shoulder",
            Mf::Trapezoid {
                a: f64::NEG_INFINITY,
                b: f64::NEG_INFINITY,
                c: 1.0,
                d: 2.5,
            },
        ),
        term(
            "gauss",
            Mf::Gaussian {
                mean: 5.0,
                sigma: 1.25,
            },
        ),
        term(
            "gauss2",
            Mf::Gaussian2 {
                mean1: 4.0,
                sigma1: 0.5,
                mean2: 6.0,
                sigma2: 2.0,
            },
        ),
        term(
            "bell",
            Mf::Bell {
                center: 6.0,
                width: 2.0,
                slope: 4.0,
            },
        ),
        term(
            "sig",
            Mf::Sigmoid {
                center: 7.0,
                slope: -3.0,
            },
        ),
        term(
            "dsig",
            Mf::SigmoidDifference {
                slope1: 5.0,
                center1: 2.0,
                slope2: 5.0,
                center2: 7.0,
            },
        ),
        term(
            "psig",
            Mf::SigmoidProduct {
                slope1: 2.0,
                center1: 3.0,
                slope2: -5.0,
                center2: 8.0,
            },
        ),
        term(
            "s",
            Mf::SShape {
                start: 1.0,
                end: 8.0,
            },
        ),
        term(
            "z",
            Mf::ZShape {
                start: 3.0,
                end: 7.0,
            },
        ),
        term(
            "pi",
            Mf::PiShape {
                a: 1.0,
                b: 4.0,
                c: 5.0,
                d: 10.0,
            },
        ),
    ]
}

fn mamdani_all_shapes() -> Def {
    let shapes = all_matlab_shapes();
    let n = shapes.len();
    let mut outs = all_matlab_shapes();
    outs.retain(|t| !matches!(t.membership, Mf::Trapezoid { a, .. } if a.is_infinite()));
    let no = outs.len();
    Definition {
        name: Text::Owned("shapes".into()),
        inputs: Seq::Owned(vec![
            input("x", 0.0, 10.0, shapes, OutOfRange::Allow),
            y_input(),
        ]),
        outputs: Seq::Owned(vec![output(
            "out",
            0.0,
            10.0,
            outs,
            Defuzzifier::Centroid,
            NoRuleFired::Default(0.25),
        )]),
        rules: Seq::Owned(
            (0..n)
                .map(|k| {
                    let nodes = if k % 3 == 0 {
                        vec![
                            Node::is(0, k as u8),
                            Node::is(1, (k % 2) as u8),
                            Node::Not,
                            Node::And,
                        ]
                    } else {
                        vec![Node::is(0, k as u8)]
                    };
                    let mut c = Consequent::new(0, (k % no) as u8);
                    if k == 4 {
                        c.hedges = Hedges::new(&[Hedge::Not]).unwrap();
                    }
                    rule(nodes, vec![c], if k == 2 { 0.5 } else { 1.0 })
                })
                .collect(),
        ),
        operators: Operators {
            conjunction: TNorm::AlgebraicProduct,
            disjunction: SNorm::AlgebraicSum,
            implication: TNorm::AlgebraicProduct,
            aggregation: SNorm::AlgebraicSum,
        },
        resolution: 321,
    }
}

fn sugeno() -> Def {
    Definition {
        name: Text::Owned("sugeno".into()),
        inputs: Seq::Owned(vec![
            input(
                "a",
                0.0,
                1.0,
                vec![
                    term("lo", tri(0.0, 0.0, 1.0)),
                    term("hi", tri(0.0, 1.0, 1.0)),
                ],
                OutOfRange::Reject,
            ),
            input(
                "b",
                0.0,
                2.0,
                vec![term(
                    "mid",
                    Mf::Gaussian {
                        mean: 1.0,
                        sigma: 0.3,
                    },
                )],
                OutOfRange::Allow,
            ),
        ]),
        outputs: Seq::Owned(vec![
            OutputVariable {
                clamp_to_universe: true,
                ..output(
                    "z",
                    -5.0,
                    5.0,
                    vec![
                        term("c", Mf::Constant { value: 1.5 }),
                        term(
                            "l",
                            Mf::Linear {
                                coefficients: Seq::Owned(vec![2.0, -1.0, 0.125]),
                            },
                        ),
                    ],
                    Defuzzifier::WeightedAverage,
                    NoRuleFired::HoldPrevious(0.5),
                )
            },
            output(
                "w",
                0.0,
                1.0,
                vec![term("k", Mf::Constant { value: 0.75 })],
                Defuzzifier::WeightedAverage,
                NoRuleFired::Error,
            ),
        ]),
        rules: Seq::Owned(vec![
            rule(
                vec![Node::is(0, 0), Node::is(1, 0), Node::Or],
                vec![Consequent::new(0, 0), Consequent::new(1, 0)],
                1.0,
            ),
            rule(vec![Node::is(0, 1)], vec![Consequent::new(0, 1)], 0.25),
        ]),
        operators: Operators {
            conjunction: TNorm::Minimum,
            disjunction: SNorm::Maximum,
            implication: TNorm::AlgebraicProduct,
            aggregation: SNorm::BoundedSum,
        },
        resolution: braitenberg_fuzzy::DEFAULT_RESOLUTION,
    }
}

fn same_outputs(a: &Def, b: &Def) {
    let sa = FuzzySystem::new(a.clone()).unwrap();
    let sb = FuzzySystem::new(b.clone()).unwrap();
    for p in grid(&sa, 7) {
        let ra = sa.evaluate_to_vec(&p);
        let rb = sb.evaluate_to_vec(&p);
        match (ra, rb) {
            (Ok(x), Ok(y)) => {
                for (u, v) in x.iter().zip(&y) {
                    assert!((u - v).abs() <= 1e-12, "at {p:?}: {u} vs {v}");
                }
            }
            (Err(x), Err(y)) => assert_eq!(x, y),
            (x, y) => panic!("at {p:?}: {x:?} vs {y:?}"),
        }
    }
}

#[test]
fn fis_round_trips_every_matlab_shape_exactly() {
    for def in [mamdani_all_shapes(), sugeno()] {
        let text = fis::write(&def).unwrap();
        let back = fis::read(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(back, def, "{text}");
        assert_eq!(fis::write(&back).unwrap(), text);
    }
}

/// `write(read(x))` reproduces each hand-written file line by line (every field).
#[test]
fn fis_write_read_reproduces_every_field() {
    for name in ["tipper.fis", "sugeno_tipper.fis", "negated.fis"] {
        let text = std::fs::read_to_string(data(&format!("examples/{name}"))).unwrap();
        let def = fis::read(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
        let again = fis::write(&def).unwrap();
        let a: Vec<&str> = text
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect();
        let b: Vec<&str> = again
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect();
        assert_eq!(a.len(), b.len(), "{name}:\n{again}");
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(x, y, "{name}");
        }
    }
}

#[test]
fn fis_reads_matlab_rules_with_not_absent_weights_and_or() {
    let text = std::fs::read_to_string(data("examples/negated.fis")).unwrap();
    let def = fis::read(&text).unwrap();
    // `1 0 -2, 3 (0.5) : 1`
    let r = &def.rules[0];
    assert_eq!(
        &*r.antecedent,
        &[Node::is(0, 0), Node::is(2, 1), Node::Not, Node::And]
    );
    assert_eq!(r.weight, 0.5);
    assert_eq!(r.consequents[0].term, 2);
    // `0 2 1, -1 (1) : 2`
    let r = &def.rules[1];
    assert_eq!(&*r.antecedent, &[Node::is(1, 1), Node::is(2, 0), Node::Or]);
    assert_eq!(r.consequents[0].hedges.as_slice(), &[Hedge::Not]);
    // MATLAB semantics where the file says nothing: inputs as they are, mid-range default.
    assert_eq!(def.inputs[0].out_of_range, OutOfRange::Allow);
    assert_eq!(def.outputs[0].no_rule_fired, NoRuleFired::Default(15.0));
}

#[test]
fn fll_round_trips_every_shape_and_construct() {
    let mut shapes = all_matlab_shapes();
    shapes.push(term(
        "ramp",
        Mf::Ramp {
            start: 9.0,
            end: 2.0,
        },
    ));
    shapes.push(term(
        "rect",
        Mf::Rectangle {
            start: 2.0,
            end: 3.0,
        },
    ));
    shapes.push(term(
        "pts",
        Mf::PiecewiseLinear {
            points: Seq::Owned(vec![(0.0, 0.0), (1.0, 1.0), (2.0, 0.5), (3.0, 0.0)]),
        },
    ));
    let n = shapes.len();
    let mut def = mamdani_all_shapes();
    def.inputs = Seq::Owned(vec![
        input("x", 0.0, 10.0, shapes, OutOfRange::Allow),
        y_input(),
    ]);
    let hedges = [
        Node::Not,
        Node::Hedge(Hedge::Very),
        Node::Hedge(Hedge::Somewhat),
        Node::Hedge(Hedge::Intensify),
        Node::Hedge(Hedge::Seldom),
    ];
    let no = def.outputs[0].terms.len();
    def.rules = Seq::Owned(
        (0..n)
            .map(|k| {
                let mut nodes = vec![Node::is(0, k as u8)];
                nodes.push(hedges[k % hedges.len()]);
                if k % 2 == 0 {
                    nodes.extend([
                        Node::is(1, 0),
                        Node::is(1, 1),
                        Node::Hedge(Hedge::Very),
                        Node::Or,
                        Node::And,
                    ]);
                }
                rule(
                    nodes,
                    vec![Consequent::new(0, (k % no) as u8)],
                    if k == 3 { 0.75 } else { 1.0 },
                )
            })
            .collect(),
    );
    def.operators = Operators {
        conjunction: TNorm::EinsteinProduct,
        disjunction: SNorm::HamacherSum,
        implication: TNorm::Minimum,
        aggregation: SNorm::Maximum,
    };
    def.outputs = Seq::Owned(vec![OutputVariable {
        clamp_to_universe: true,
        ..output(
            "out",
            0.0,
            10.0,
            all_matlab_shapes()
                .into_iter()
                .filter(|t| !matches!(t.membership, Mf::Trapezoid { a, .. } if a.is_infinite()))
                .collect(),
            Defuzzifier::Bisector,
            NoRuleFired::HoldPrevious(1.0),
        )
    }]);
    let mut sug = sugeno();
    sug.inputs = Seq::Owned(
        sug.inputs
            .iter()
            .cloned()
            .map(|v| v.with_out_of_range(OutOfRange::Clamp))
            .collect(),
    );
    sug.operators.implication = TNorm::Minimum;
    sug.operators.aggregation = SNorm::Maximum;
    for d in [def, sug] {
        let text = fll::write(&d).unwrap_or_else(|e| panic!("{e}"));
        let back = fll::read(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(back, d, "{text}");
        assert_eq!(fll::write(&back).unwrap(), text);
    }
}

#[test]
fn fll_reads_fuzzylite_examples() {
    for name in ["simple_dimmer.fll", "tipper_sugeno.fll"] {
        let text = std::fs::read_to_string(data(&format!("examples/{name}"))).unwrap();
        let def = fll::read(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
        let again = fll::write(&def).unwrap();
        assert_eq!(fll::read(&again).unwrap(), def, "{name}");
        same_outputs(&def, &fll::read(&again).unwrap());
    }
    let d =
        fll::read(&std::fs::read_to_string(data("examples/simple_dimmer.fll")).unwrap()).unwrap();
    assert_eq!(d.resolution, 200);
    assert_eq!(d.outputs[0].no_rule_fired, NoRuleFired::Error);
    // `extremely` is fuzzylite's contrast intensification.
    assert!(
        d.rules[3]
            .antecedent
            .contains(&Node::Hedge(Hedge::Intensify))
    );
    assert_eq!(d.rules[1].weight, 0.5);
}

#[test]
fn fcl_reads_points_singletons_and_round_trips() {
    let text = std::fs::read_to_string(data("examples/tipper.fcl")).unwrap();
    let def = fcl::read(&text).unwrap_or_else(|e| panic!("{e}"));
    assert!(matches!(def.outputs[0].terms[0].membership, Mf::Singleton { value } if value == 5.0));
    assert!(matches!(
        def.inputs[0].terms[0].membership,
        Mf::PiecewiseLinear { .. }
    ));
    assert_eq!(def.outputs[0].no_rule_fired, NoRuleFired::Default(0.0));
    assert_eq!(def.outputs[1].no_rule_fired, NoRuleFired::HoldPrevious(0.0));
    assert_eq!(def.operators.conjunction, TNorm::AlgebraicProduct);
    assert_eq!(
        def.operators.disjunction,
        SNorm::AlgebraicSum,
        "the De Morgan dual of PROD"
    );
    let w = fcl::write(&def).unwrap();
    assert_eq!(fcl::read(&w).unwrap(), def, "{w}");
    let sys = FuzzySystem::new(def).unwrap();
    let out = sys.evaluate_to_vec(&[3.0, 8.0]).unwrap();
    assert!(out[0] > 5.0 && out[0] < 25.0, "{out:?}");
}

#[test]
fn load_and_save_pick_the_format_by_extension() {
    let dir = std::env::temp_dir().join(format!("fuzzy-formats-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let def = builtin("wall_following").into_definition();
    for ext in ["fis", "fll", "fcl", "FIS"] {
        let p = dir.join(format!("w.{ext}"));
        formats::save(&p, &def).unwrap();
        same_outputs(&def, &formats::load(&p).unwrap());
    }
    let e = formats::save(dir.join("w.txt"), &def).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Io);
    assert!(e.to_string().contains(".fis"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

// ---- errors -----------------------------------------------------------------------------

fn err_at(e: &FormatError, line: usize, column: usize) {
    assert_eq!((e.line, e.column), (line, column), "{e}");
}

/// One edit of a good file, `(from, to)`, and the syntax error it must give: line, column and
/// a word of the message.
type SyntaxCase<'a> = (&'a str, &'a str, usize, usize, &'a str);

/// Each case's edit of the file `good` (`data/` path) makes `read` fail with that syntax error.
fn assert_syntax_errors(
    good: &str,
    read: fn(&str) -> Result<Def, FormatError>,
    cases: &[SyntaxCase<'_>],
) {
    let good = std::fs::read_to_string(data(good)).unwrap();
    for &(from, to, line, column, what) in cases {
        assert!(good.contains(from), "{from}");
        let bad = good.replacen(from, to, 1);
        let e = read(&bad).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Syntax, "{e}");
        err_at(&e, line, column);
        assert!(e.to_string().contains(what), "{e}");
    }
}

#[test]
fn fis_parse_errors_give_line_and_column() {
    let cases: [SyntaxCase<'_>; 6] = [
        ("Range=[0 10]", "Range=[0 ten]", 16, 10, "a number"),
        ("NumMFs=3", "NumMFs=three", 17, 8, "a whole number"),
        (
            "MF1='poor':'gaussmf',[1.5 0]",
            "MF1='poor' 'gaussmf',[1.5 0]",
            18,
            12,
            "`:`",
        ),
        ("1 1, 1 (1) : 2", "1 1, 1 (1) : 3", 38, 14, "connective"),
        ("2 0, 2 (1) : 1", "2 0, 2 (1.5) : 1", 39, 9, "weight"),
        ("Name='tipper'", "Name=tipper", 2, 6, "quoted"),
    ];
    assert_syntax_errors("examples/tipper.fis", fis::read, &cases);
}

#[test]
fn fll_parse_errors_give_line_and_column() {
    let cases: [SyntaxCase<'_>; 5] = [
        ("range: 0.000 1.000", "range: 0.000 one", 4, 16, "a number"),
        (
            "term: DARK Triangle 0.000 0.250 0.500",
            "term: DARK Triangle 0.000 0.250",
            6,
            14,
            "3 parameters",
        ),
        (
            "rule: if Ambient is DARK then Power is HIGH",
            "rule: if Ambient DARK then Power is HIGH",
            28,
            20,
            "`is`",
        ),
        (
            "rule: if Ambient is DARK then Power is HIGH",
            "rule: if Ambient is DIM then Power is HIGH",
            28,
            23,
            "a hedge or a term",
        ),
        (
            "lock-range: false",
            "lock-range: maybe",
            5,
            15,
            "`true` or `false`",
        ),
    ];
    assert_syntax_errors("examples/simple_dimmer.fll", fll::read, &cases);
}

#[test]
fn fcl_parse_errors_give_line_and_column() {
    let cases: [SyntaxCase<'_>; 4] = [
        (
            "TERM poor := (0, 1) (4, 0);",
            "TERM poor := (0, 1) (4 0);",
            15,
            28,
            "`,`",
        ),
        ("RANGE := (0 .. 30);", "RANGE := (0 30);", 32, 17, "`..`"),
        ("IF service IS poor", "IF service poor", 46, 25, "`IS`"),
        (
            "THEN tip IS cheap,",
            "THEN tip IS cheapest,",
            46,
            63,
            "a term of `tip`",
        ),
    ];
    assert_syntax_errors("examples/tipper.fcl", fcl::read, &cases);
}

#[test]
fn unknown_or_inexact_constructs_are_named() {
    let fis_text = std::fs::read_to_string(data("examples/tipper.fis")).unwrap();
    let fll_text = std::fs::read_to_string(data("examples/simple_dimmer.fll")).unwrap();
    let fcl_text = std::fs::read_to_string(data("examples/tipper.fcl")).unwrap();
    let cases: Vec<(Result<Def, FormatError>, &str)> = vec![
        (
            fis::read(&fis_text.replace("AggMethod='max'", "AggMethod='sum'")),
            "AggMethod 'sum'",
        ),
        (
            fis::read(&fis_text.replace("'gaussmf'", "'mygaussmf'")),
            "'mygaussmf'",
        ),
        (
            fis::read(
                &fis_text
                    .replace("DefuzzMethod='centroid'", "DefuzzMethod='som'")
                    .replace("Range=[0 30]", "Range=[-30 30]"),
            ),
            "som",
        ),
        (
            fis::read(&fis_text.replace("[System]", "[System]\nColour='red'")),
            "Colour",
        ),
        (
            fll::read(&fll_text.replace("Centroid 200", "MeanOfMaximum 200")),
            "MeanOfMaximum",
        ),
        (
            fll::read(&fll_text.replace("Triangle 0.000 0.250 0.500", "Cosine 0.25 0.5")),
            "Cosine",
        ),
        (
            fll::read(&fll_text.replace("Power is HIGH", "Power is very HIGH")),
            "hedge `very` in a consequent",
        ),
        (
            fll::read(&fll_text.replace("aggregation: Maximum", "aggregation: UnboundedSum")),
            "UnboundedSum",
        ),
        (
            fll::read(&fll_text.replace("activation: General", "activation: Highest")),
            "Highest",
        ),
        (
            fll::read(&fll_text.replace("Triangle 0.000 0.250 0.500", "SShape 0.5 0.5")),
            "SShape",
        ),
        (
            fcl::read(&fcl_text.replace("ACCU : MAX;", "ACCU : NSUM;")),
            "NSUM",
        ),
        (
            fcl::read(&fcl_text.replace("METHOD : COGS;", "METHOD : MOM;")),
            "MOM",
        ),
        (
            fcl::read(&fcl_text.replace(
                "END_FUNCTION_BLOCK",
                "OPTION\nEND_OPTION\nEND_FUNCTION_BLOCK",
            )),
            "OPTION",
        ),
        (
            fcl::read(&fcl_text.replace(
                "IF service IS poor OR",
                "IF service IS poor AND food IS rancid OR",
            )),
            "AND and OR mixed",
        ),
    ];
    for (r, name) in cases {
        let e = r.unwrap_err();
        assert!(matches!(e.kind, ErrorKind::Unsupported), "{e}");
        assert!(e.to_string().contains(name), "`{name}` not in: {e}");
        assert!(e.line > 0, "{e}");
    }
}

/// A writer refused the definition with an error that names `what`.
fn assert_refused(written: Result<String, FormatError>, what: &str) {
    let e = written.unwrap_err();
    assert!(e.to_string().contains(what), "`{what}` not in: {e}");
}

#[test]
fn writers_refuse_what_a_format_cannot_hold() {
    // MATLAB: bounded sum on a Mamdani system, singleton terms, nested rules.
    let mut d = builtin("two_sensor_example").into_definition();
    d.operators.aggregation = SNorm::BoundedSum;
    assert_refused(fis::write(&d), "BoundedSum");
    let mut d = builtin("two_sensor_example").into_definition();
    let mut rules = d.rules.to_vec();
    rules[0].antecedent = Seq::Owned(vec![
        Node::is(0, 0),
        Node::is(1, 0),
        Node::is(1, 1),
        Node::Or,
        Node::And,
    ]);
    d.rules = Seq::Owned(rules.clone());
    assert_refused(fis::write(&d), "rule 1");
    // ... which FLL writes with parentheses, and reads back as the same tree.
    let back = fll::read(&fll::write(&d).unwrap()).unwrap();
    assert_eq!(back.rules[0].antecedent, rules[0].antecedent);
    // FLL: the engine's cube hedge, consequent hedges, MeanOfMaximum.
    rules[0].antecedent = Seq::Owned(vec![Node::is(0, 0), Node::Hedge(Hedge::Extremely)]);
    d.rules = Seq::Owned(rules.clone());
    assert_refused(fll::write(&d), "Extremely");
    let mut d = builtin("two_sensor_example").into_definition();
    let mut outs = d.outputs.to_vec();
    outs[0].defuzzifier = Defuzzifier::MeanOfMaximum;
    d.outputs = Seq::Owned(outs);
    assert_refused(fll::write(&d), "MeanOfMaximum");
    assert!(
        fis::write(&d).is_ok(),
        "MATLAB's mom is the length-weighted mean"
    );
    // FCL: curved shapes.
    let mut d = mamdani_all_shapes();
    d.operators.aggregation = SNorm::Maximum;
    d.operators.disjunction = SNorm::Maximum;
    assert_refused(fcl::write(&d), "point lists");
    d.operators.aggregation = SNorm::AlgebraicSum;
    assert_refused(fcl::write(&d), "AlgebraicSum");
}

#[test]
fn truncated_binary_and_huge_inputs_are_errors() {
    let files = [
        (
            Format::Fis,
            std::fs::read_to_string(data("thesis/wall_following.fis")).unwrap(),
        ),
        (
            Format::Fll,
            std::fs::read_to_string(data("thesis/wall_following.fll")).unwrap(),
        ),
        (
            Format::Fcl,
            std::fs::read_to_string(data("thesis/wall_following.fcl")).unwrap(),
        ),
    ];
    for (format, text) in &files {
        // Every prefix: an error or (rarely) a smaller valid system, never a panic.
        let mut end = 0;
        while end < text.len() {
            let _ = format.read(&text[..end]);
            end += 3;
        }
        assert!(format.read(&text[..text.len() / 2]).is_err());
        let mut nul = text.clone();
        nul.insert(40, '\0');
        let e = format.read(&nul).unwrap_err();
        assert!(e.to_string().contains("NUL"), "{e}");
    }
    let e = formats::text_of("fis", &[0x5b, 0x53, 0xff, 0xfe, 0x00]).unwrap_err();
    assert!(e.to_string().contains("UTF-8"), "{e}");
    // Pseudo-random bytes decoded lossily: errors, no panic.
    let mut x: u64 = 0x9e3779b97f4a7c15;
    for _ in 0..200 {
        let bytes: Vec<u8> = (0..300)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x >> 24) as u8
            })
            .collect();
        let s = String::from_utf8_lossy(&bytes);
        for (format, _) in &files {
            assert!(format.read(&s).is_err());
        }
    }
    let huge = "%".repeat(formats::MAX_INPUT_BYTES + 1);
    for (format, _) in &files {
        let e = format.read(&huge).unwrap_err();
        assert!(e.to_string().contains("limit"), "{e}");
    }
    // Huge counts are refused before anything is allocated for them.
    let e = fis::read("[System]\nName='x'\nType='mamdani'\nNumInputs=99999999\n").unwrap_err();
    assert!(e.to_string().contains("NumInputs"), "{e}");
}

/// Every shipped file reads and writes back to the same text, in every format.
#[test]
fn shipped_files_read_and_write_back_unchanged() {
    for name in SYSTEMS {
        for (format, ext) in FORMATS {
            let text = std::fs::read_to_string(data(&format!("thesis/{name}.{ext}"))).unwrap();
            let def = format.read(&text).unwrap();
            assert_eq!(format.write(&def).unwrap(), text, "{name}.{ext}");
        }
    }
}

/// Shapes without a name in a format are written as an equivalent shape there: same degrees
/// everywhere (and the same straight pieces), read back as that format's shape.
#[test]
fn equivalent_shapes_keep_their_degrees() {
    let pl = |pts: Vec<(f64, f64)>| Mf::PiecewiseLinear {
        points: Seq::Owned(pts),
    };
    let shapes = vec![
        term("tri", tri(1.0, 2.0, 4.0)),
        term("edge", tri(1.0, 1.0, 4.0)),
        term(
            "trap",
            Mf::Trapezoid {
                a: 1.0,
                b: 2.0,
                c: 3.0,
                d: 5.0,
            },
        ),
        term(
            "lsh",
            Mf::Trapezoid {
                a: f64::NEG_INFINITY,
                b: f64::NEG_INFINITY,
                c: 2.0,
                d: 3.0,
            },
        ),
        term(
            "rsh",
            Mf::Trapezoid {
                a: 6.0,
                b: 8.0,
                c: f64::INFINITY,
                d: f64::INFINITY,
            },
        ),
        term(
            "up",
            Mf::Ramp {
                start: 2.0,
                end: 7.0,
            },
        ),
        term(
            "down",
            Mf::Ramp {
                start: 7.0,
                end: 2.0,
            },
        ),
        term(
            "rect",
            Mf::Rectangle {
                start: 3.0,
                end: 6.0,
            },
        ),
        term(
            "pts",
            pl(vec![(0.5, 0.2), (2.0, 1.0), (2.0, 0.4), (9.0, 0.4)]),
        ),
        term("one", Mf::Singleton { value: 5.0 }),
    ];
    let def = Definition {
        name: Text::Owned("eq".into()),
        inputs: Seq::Owned(vec![input(
            "x",
            0.0,
            10.0,
            shapes.clone(),
            OutOfRange::Allow,
        )]),
        outputs: Seq::Owned(vec![output(
            "y",
            0.0,
            10.0,
            vec![term("t", tri(0.0, 5.0, 10.0))],
            Defuzzifier::Centroid,
            NoRuleFired::Default(5.0),
        )]),
        rules: Seq::Owned(
            (0..shapes.len())
                .map(|k| rule(vec![Node::is(0, k as u8)], vec![Consequent::new(0, 0)], 1.0))
                .collect(),
        ),
        operators: Operators::MAMDANI,
        resolution: braitenberg_fuzzy::DEFAULT_RESOLUTION,
    };
    // FCL holds every one of them as points or a singleton.
    let text = fcl::write(&def).unwrap();
    let back = fcl::read(&text).unwrap();
    assert_eq!(fcl::write(&back).unwrap(), text);
    // MATLAB and fuzzylite hold all but the point lists with a vertical edge and the singleton.
    let mut fis_def = def.clone();
    fis_def.inputs = Seq::Owned(vec![input(
        "x",
        0.0,
        10.0,
        shapes[..8].to_vec(),
        OutOfRange::Allow,
    )]);
    fis_def.rules = Seq::Owned(def.rules[..8].to_vec());
    let fis_back = fis::read(&fis::write(&fis_def).unwrap()).unwrap();
    let fll_back = fll::read(&fll::write(&fis_def).unwrap()).unwrap();
    let mut x = -2.0;
    while x <= 12.0 {
        for (k, t) in shapes.iter().enumerate() {
            let d = t.degree(x);
            // Point lists interpolate in another order: equal up to rounding.
            let f = back.inputs[0].terms[k].degree(x);
            assert!((f - d).abs() <= 1e-15, "fcl {} at {x}: {f} vs {d}", t.name);
            if k < 8 {
                assert_eq!(
                    fis_back.inputs[0].terms[k].degree(x),
                    d,
                    "fis {} at {x}",
                    t.name
                );
                assert_eq!(
                    fll_back.inputs[0].terms[k].degree(x),
                    d,
                    "fll {} at {x}",
                    t.name
                );
            }
        }
        x += 0.125;
    }
    same_outputs(&def, &back);
    same_outputs(&fis_def, &fis_back);
    // What MATLAB cannot name is refused by name.
    for k in [8, 9] {
        let mut d = fis_def.clone();
        d.inputs = Seq::Owned(vec![input(
            "x",
            0.0,
            10.0,
            vec![shapes[k].clone()],
            OutOfRange::Allow,
        )]);
        d.rules = Seq::Owned(vec![rule(
            vec![Node::is(0, 0)],
            vec![Consequent::new(0, 0)],
            1.0,
        )]);
        let e = fis::write(&d).unwrap_err();
        assert!(e.to_string().contains(&*shapes[k].name), "{e}");
        if k == 8 {
            let e = fll::write(&d).unwrap_err();
            assert!(e.to_string().contains("vertical edge"), "{e}");
        }
    }
}

#[test]
fn readers_work_in_f32_too() {
    for (format, ext) in FORMATS {
        let text =
            std::fs::read_to_string(data(&format!("thesis/obstacle_avoidance.{ext}"))).unwrap();
        let def: Definition<'static, f32> = match format {
            Format::Fis => fis::read_as(&text),
            Format::Fll => fll::read_as(&text),
            Format::Fcl => fcl::read_as(&text),
        }
        .unwrap();
        let sys = FuzzySystem::new(def).unwrap();
        let out = sys
            .evaluate_to_vec(&[10.0, 10.0, 1.0, 10.0, 10.0, 10.0])
            .unwrap();
        assert!(out[0] < -0.2, "{ext}: {out:?}");
        let again = format.write(sys.definition()).unwrap();
        assert!(format.read(&again).is_ok(), "{ext}");
    }
}

#[test]
fn repeated_keys_are_errors() {
    let fis_text = std::fs::read_to_string(data("examples/tipper.fis")).unwrap();
    let e = fis::read(&fis_text.replace("NumMFs=2", "NumMFs=2\nNumMFs=2")).unwrap_err();
    assert!(e.to_string().contains("one `NumMFs=` line"), "{e}");
    let fll_text = std::fs::read_to_string(data("examples/simple_dimmer.fll")).unwrap();
    let e =
        fll::read(&fll_text.replace("  default: nan", "  default: nan\n  default: 0")).unwrap_err();
    assert!(e.to_string().contains("one `default:` line"), "{e}");
    assert_eq!(e.line, 16);
    let fcl_text = std::fs::read_to_string(data("examples/tipper.fcl")).unwrap();
    let e = fcl::read(&fcl_text.replace("METHOD : COG;", "METHOD : COG;\n    METHOD : COA;"))
        .unwrap_err();
    assert!(e.to_string().contains("one such line"), "{e}");
    let e = fcl::read(&fcl_text.replace("TERM average := 15;", "TERM average := 5;")).unwrap_err();
    assert!(e.to_string().contains("two singleton terms"), "{e}");
}

/// Deep nesting and long rules are refused or handled, never a stack overflow.
#[test]
fn deep_nesting_is_an_error_not_a_crash() {
    let fcl_text = std::fs::read_to_string(data("examples/tipper.fcl")).unwrap();
    let deep = fcl_text.replace(
        "IF service IS good",
        &format!("IF {}service IS good", "NOT ".repeat(50_000)),
    );
    let e = fcl::read(&deep).unwrap_err();
    assert!(e.to_string().contains("nesting"), "{e}");
    let deep = fcl_text.replace(
        "IF service IS good",
        &format!(
            "IF {}service IS good{}",
            "(".repeat(50_000),
            ")".repeat(50_000)
        ),
    );
    assert!(fcl::read(&deep).is_err());
    let fll_text = std::fs::read_to_string(data("examples/simple_dimmer.fll")).unwrap();
    let deep = fll_text.replace(
        "if Ambient is DARK then",
        &format!(
            "if {}Ambient is DARK{} then",
            "(".repeat(50_000),
            ")".repeat(50_000)
        ),
    );
    let e = fll::read(&deep).unwrap_err();
    assert!(e.line == 28, "{e}");
    let hedges = fll_text.replace(
        "if Ambient is DARK then",
        &format!("if Ambient is {}DARK then", "very ".repeat(50_000)),
    );
    assert!(fll::read(&hedges).is_err());
    // A long but flat rule reads; writing it back is refused by name, not by a crash.
    let long = fll_text.replace(
        "if Ambient is DARK then",
        &format!(
            "if {}Ambient is DARK then",
            "Ambient is DARK or ".repeat(3_000)
        ),
    );
    let def = fll::read(&long).unwrap();
    let e = fll::write(&def).unwrap_err();
    assert!(e.to_string().contains("rule 3"), "{e}");
}

/// Mutated files (characters replaced, lines dropped or repeated) never panic; whatever reads
/// back and can be written reads back again from the written text.
#[test]
fn mutated_files_never_panic_and_what_reads_round_trips() {
    let mut x: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = move |n: usize| {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x % n as u64) as usize
    };
    let alphabet: Vec<char> = "0123456789.-+eE ,;:()[]'=%#\nabcINFnanTERMISNOTandorifthen"
        .chars()
        .collect();
    let mut read_ok = 0;
    for name in ["two_sensor_example", "move_to_goal"] {
        for (format, ext) in FORMATS {
            let text = std::fs::read_to_string(data(&format!("thesis/{name}.{ext}"))).unwrap();
            let lines: Vec<&str> = text.lines().collect();
            for _ in 0..1000 {
                let mutated = match next(3) {
                    0 => {
                        let mut chars: Vec<char> = text.chars().collect();
                        for _ in 0..=next(3) {
                            let i = next(chars.len());
                            chars[i] = alphabet[next(alphabet.len())];
                        }
                        chars.into_iter().collect::<String>()
                    }
                    1 => {
                        let drop = next(lines.len());
                        lines
                            .iter()
                            .enumerate()
                            .filter(|&(i, _)| i != drop)
                            .map(|(_, l)| *l)
                            .collect::<Vec<_>>()
                            .join("\n")
                    }
                    _ => {
                        let dup = next(lines.len());
                        let mut v = lines.clone();
                        v.insert(dup, lines[dup]);
                        v.join("\n")
                    }
                };
                if let Ok(def) = format.read(&mutated) {
                    read_ok += 1;
                    if let Ok(again) = format.write(&def) {
                        let back = format
                            .read(&again)
                            .unwrap_or_else(|e| panic!("{e}\n{again}"));
                        assert_eq!(format.write(&back).unwrap(), again);
                    }
                }
            }
        }
    }
    assert!(read_ok > 0, "some mutations (e.g. of a number) still read");
}

/// A format's reader.
type Reader = fn(&str) -> Result<braitenberg_fuzzy::Definition<'static, f64>, FormatError>;

/// A UTF-8 byte-order mark (Excel's and Notepad's "UTF-8") is not part of any format: a file
/// that starts with one reads as the same system (it was refused at line 1), and errors keep
/// their line and column.
#[test]
fn a_byte_order_mark_is_skipped_in_every_format() {
    let def = braitenberg_fuzzy::thesis::obstacle_avoidance::<f64>()
        .unwrap()
        .definition()
        .clone();
    let cases: [(&str, Reader, String); 3] = [
        ("fis", fis::read, fis::write(&def).unwrap()),
        ("fll", fll::read, fll::write(&def).unwrap()),
        ("fcl", fcl::read, fcl::write(&def).unwrap()),
    ];
    for (name, read, text) in cases {
        let plain = read(&text).unwrap();
        let marked = read(&format!("\u{FEFF}{text}")).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(marked, plain, "{name}");
        // A second mark is not a mark but a stray character: still an error.
        assert!(read(&format!("\u{FEFF}\u{FEFF}{text}")).is_err(), "{name}");
    }
}
