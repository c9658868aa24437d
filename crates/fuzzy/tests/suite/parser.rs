//! Rule text: `format_rule` / `parse_rule` round trips and parse-error columns.

use braitenberg_fuzzy::{
    Consequent, FuzzyError, Hedge, Hedges, Node, Rule, Seq, format_rule, parse_rule, thesis,
};
use proptest::prelude::*;

use super::common::thesis_systems;

fn avoid() -> braitenberg_fuzzy::FuzzySystem<'static, f64> {
    thesis::obstacle_avoidance::<f64>().unwrap()
}

#[test]
fn every_thesis_rule_round_trips() {
    let systems = thesis_systems();
    let mut n = 0;
    for s in &systems {
        for rule in s.rules() {
            let text = format_rule(rule, s.inputs(), s.outputs());
            let back = parse_rule(&text, s.inputs(), s.outputs())
                .unwrap_or_else(|e| panic!("{}: `{text}`: {e}", s.name()));
            assert_eq!(&back, rule, "{}: `{text}`", s.name());
            n += 1;
        }
    }
    assert_eq!(n, 3 + 18 + 6 + 6 + 12);
    // Spot checks of the text itself.
    let g = thesis::move_to_goal::<f64>().unwrap();
    assert_eq!(
        format_rule(&g.rules()[5], g.inputs(), g.outputs()),
        "if del_xy is not close then speed is fast"
    );
    let t = thesis::two_sensor_example::<f64>().unwrap();
    assert_eq!(
        format_rule(&t.rules()[0], t.inputs(), t.outputs()),
        "if right is close and left is far then steer is left"
    );
}

fn rule(nodes: &[Node], cons: &[Consequent], weight: f64) -> Rule<'static, f64> {
    Rule {
        antecedent: Seq::Owned(nodes.to_vec()),
        consequents: Seq::Owned(cons.to_vec()),
        weight,
    }
}

fn is(i: u8, t: u8) -> Node {
    Node::Is { input: i, term: t }
}

#[track_caller]
fn round_trip(r: &Rule<'static, f64>) -> String {
    let s = avoid();
    let text = format_rule(r, s.inputs(), s.outputs());
    let back = parse_rule(&text, s.inputs(), s.outputs())
        .unwrap_or_else(|e| panic!("`{text}` does not parse: {e}"));
    assert_eq!(&back, r, "`{text}`");
    text
}

#[test]
fn nested_expressions_round_trip() {
    use Node::{And, Hedge as H, Not, Or};
    let c = [Consequent::new(0, 1)];
    let cases: Vec<Vec<Node>> = vec![
        // a and b or c
        vec![is(0, 0), is(1, 1), And, is(2, 2), Or],
        // a and (b or c)
        vec![is(0, 0), is(1, 1), is(2, 2), Or, And],
        // (a or b) and (c or d)
        vec![is(0, 0), is(1, 1), Or, is(2, 2), is(3, 0), Or, And],
        // a or (b or c): right-nested
        vec![is(0, 0), is(1, 1), is(2, 2), Or, Or],
        // a and (b and c)
        vec![is(0, 0), is(1, 1), is(2, 2), And, And],
        // not (a and b)
        vec![is(0, 0), is(1, 1), And, Not],
        // not not a
        vec![is(0, 0), Not, Not],
        // very a, not very a, very not a
        vec![is(0, 0), H(Hedge::Very)],
        vec![is(0, 0), H(Hedge::Very), Not],
        vec![is(0, 0), Not, H(Hedge::Very)],
        // somewhat (a or b): a hedge on a compound expression
        vec![is(0, 0), is(1, 1), Or, H(Hedge::Somewhat)],
        // not (somewhat (a or b)): the NOT must not slip inside the parenthesis
        vec![is(0, 0), is(1, 1), Or, H(Hedge::Somewhat), Not],
        // very (very (a and b)), and a hedge on a hedged proposition
        vec![is(0, 0), is(1, 1), And, H(Hedge::Very), H(Hedge::Very)],
        // extremely (not (a and b)) or seldom c
        vec![
            is(0, 0),
            is(1, 1),
            And,
            Not,
            H(Hedge::Extremely),
            is(2, 0),
            H(Hedge::Seldom),
            Or,
        ],
        // every hedge on one proposition
        vec![
            is(4, 2),
            H(Hedge::Any),
            H(Hedge::Intensify),
            H(Hedge::Seldom),
            H(Hedge::Extremely),
            H(Hedge::Somewhat),
            H(Hedge::Very),
            Not,
        ],
        // ((a or b) and not c) or (d and (e or not f))
        vec![
            is(0, 0),
            is(1, 1),
            Or,
            is(2, 2),
            Not,
            And,
            is(3, 0),
            is(4, 1),
            is(5, 2),
            Not,
            Or,
            And,
            Or,
        ],
    ];
    for nodes in &cases {
        round_trip(&rule(nodes, &c, 1.0));
    }
    // Weights and several (hedged) consequents.
    let hedged = Consequent {
        output: 0,
        term: 4,
        hedges: Hedges::new(&[Hedge::Not, Hedge::Very]).unwrap(),
    };
    let t = round_trip(&rule(&[is(0, 0)], &[hedged, Consequent::new(0, 2)], 0.25));
    assert_eq!(
        t,
        "if left is near then steer is not very hard_left and steer is ahead with 0.25"
    );
    round_trip(&rule(&[is(0, 0)], &[Consequent::new(0, 0)], 0.0));
    round_trip(&rule(&[is(0, 0)], &[Consequent::new(0, 0)], 0.1 + 0.2));
    round_trip(&rule(&[is(0, 0)], &[Consequent::new(0, 0)], 1e-7));
}

/// A random antecedent tree.
#[derive(Debug, Clone)]
enum Expr {
    Is(u8, u8),
    Not(Box<Expr>),
    Hedge(Hedge, Box<Expr>),
    And(Box<Expr>, Box<Expr>),
    Or(Box<Expr>, Box<Expr>),
}

impl Expr {
    fn postfix(&self, out: &mut Vec<Node>) {
        match self {
            Self::Is(i, t) => out.push(is(*i, *t)),
            Self::Not(e) => {
                e.postfix(out);
                out.push(Node::Not);
            }
            Self::Hedge(h, e) => {
                e.postfix(out);
                out.push(Node::Hedge(*h));
            }
            Self::And(a, b) => {
                a.postfix(out);
                b.postfix(out);
                out.push(Node::And);
            }
            Self::Or(a, b) => {
                a.postfix(out);
                b.postfix(out);
                out.push(Node::Or);
            }
        }
    }
}

fn expr() -> impl Strategy<Value = Expr> {
    let leaf = (0u8..6, 0u8..3).prop_map(|(i, t)| Expr::Is(i, t));
    leaf.prop_recursive(5, 24, 2, |inner| {
        prop_oneof![
            inner.clone().prop_map(|e| Expr::Not(Box::new(e))),
            (
                prop_oneof![
                    Just(Hedge::Very),
                    Just(Hedge::Somewhat),
                    Just(Hedge::Extremely),
                    Just(Hedge::Intensify),
                    Just(Hedge::Seldom),
                    Just(Hedge::Any)
                ],
                inner.clone()
            )
                .prop_map(|(h, e)| Expr::Hedge(h, Box::new(e))),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Expr::And(Box::new(a), Box::new(b))),
            (inner.clone(), inner).prop_map(|(a, b)| Expr::Or(Box::new(a), Box::new(b))),
        ]
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn random_expressions_round_trip(e in expr(), w in 0.0..=1.0f64, t in 0u8..5) {
        let mut nodes = Vec::new();
        e.postfix(&mut nodes);
        let r = rule(&nodes, &[Consequent::new(0, t)], w);
        let s = avoid();
        let text = format_rule(&r, s.inputs(), s.outputs());
        let back = parse_rule(&text, s.inputs(), s.outputs());
        prop_assert!(back.is_ok(), "`{}`: {:?}", text, back);
        prop_assert_eq!(back.unwrap(), r, "`{}`", text);
    }
}

#[track_caller]
fn parse_err(text: &str) -> (usize, &'static str, String) {
    let s = avoid();
    match parse_rule(text, s.inputs(), s.outputs()) {
        Err(FuzzyError::Parse {
            column,
            expected,
            found,
        }) => (column, expected, found.as_str().to_string()),
        other => panic!("`{text}`: {other:?}"),
    }
}

#[test]
fn parse_errors_point_at_the_right_column() {
    // unknown variable: "foo" starts at column 4.
    let (c, _, f) = parse_err("if foo is near then steer is left");
    assert_eq!((c, f.as_str()), (4, "foo"));
    // unknown term: "nearby" at column 12.
    let (c, _, f) = parse_err("if left is nearby then steer is left");
    assert_eq!((c, f.as_str()), (12, "nearby"));
    // unknown output and unknown output term.
    let (c, _, f) = parse_err("if left is near then speed is left");
    assert_eq!((c, f.as_str()), (22, "speed"));
    let (c, _, f) = parse_err("if left is near then steer is sideways");
    assert_eq!((c, f.as_str()), (31, "sideways"));
    // missing `is`: "near" at column 9 where `is` was expected.
    let (c, e, f) = parse_err("if left near then steer is left");
    assert_eq!((c, e, f.as_str()), (9, "`is`", "near"));
    // missing `then`: "steer" at column 17.
    let (c, e, f) = parse_err("if left is near steer is left");
    assert_eq!((c, f.as_str()), (17, "steer"));
    assert!(e.contains("then"), "{e}");
    // missing `if`.
    let (c, _, f) = parse_err("left is near then steer is left");
    assert_eq!((c, f.as_str()), (1, "left"));
    // bad weights: out of range, negative, not a number, missing.
    let (c, _, _) = parse_err("if left is near then steer is left with 1.5");
    assert_eq!(c, 41);
    let (c, _, _) = parse_err("if left is near then steer is left with -0.5");
    assert_eq!(c, 41);
    let (c, _, f) = parse_err("if left is near then steer is left with heavy");
    assert_eq!((c, f.as_str()), (41, "heavy"));
    let (c, _, f) = parse_err("if left is near then steer is left with");
    assert_eq!((c, f.as_str()), (40, ""));
    let (c, _, _) = parse_err("if left is near then steer is left with 1.2.3");
    assert_eq!(c, 41);
    // unbalanced parentheses: missing `)` reported at the end (column len + 1) ...
    let text = "if (left is near and (right is far) then steer is left";
    let (c, e, f) = parse_err(text);
    assert_eq!((c, e, f.as_str()), (37, "`)`", "then"));
    let text = "if (left is near then steer is left";
    let (c, e, _) = parse_err(text);
    assert_eq!((c, e), (18, "`)`"));
    // ... and an extra `)` where `then` was expected.
    let (c, _, f) = parse_err("if left is near) then steer is left");
    assert_eq!((c, f.as_str()), (16, ")"));
    // trailing garbage after the rule.
    let (c, _, f) = parse_err("if left is near then steer is left please");
    assert_eq!((c, f.as_str()), (36, "please"));
    let (c, _, f) = parse_err("if left is near then steer is left with 0.5 0.5");
    assert_eq!((c, f.as_str()), (45, "number"));
    // a stray character.
    let (c, _, f) = parse_err("if left is near then steer is left!");
    assert_eq!((c, f.as_str()), (35, "!"));
    // A character that cannot start a token.
    let (c, _, f) = parse_err("if left is near then steer is lëft");
    assert_eq!((c, f.as_str()), (32, "ë"));
}

#[test]
fn deep_nesting_is_an_error_not_a_stack_overflow() {
    let s = avoid();
    for depth in [100, 10_000] {
        let text = format!(
            "if {}left is near{} then steer is left",
            "(".repeat(depth),
            ")".repeat(depth)
        );
        let e = parse_rule(&text, s.inputs(), s.outputs()).unwrap_err();
        assert!(matches!(e, FuzzyError::Parse { .. }), "{e:?}");
        let text = format!("if {}left is near then steer is left", "not ".repeat(depth));
        assert!(parse_rule(&text, s.inputs(), s.outputs()).is_err());
    }
    // Unbalanced and deep.
    let text = format!("if {}", "(".repeat(10_000));
    assert!(parse_rule(&text, s.inputs(), s.outputs()).is_err());
    // Moderate nesting still parses.
    let text = format!(
        "if {}left is near{} then steer is left",
        "(".repeat(20),
        ")".repeat(20)
    );
    assert_eq!(
        &*parse_rule(&text, s.inputs(), s.outputs())
            .unwrap()
            .antecedent,
        &[is(0, 0)]
    );
}

#[test]
fn matlab_verbose_form_and_case() {
    let s = avoid();
    let r = parse_rule(
        "If (left is near) and (right is far) then (steer is right) (0.5)",
        s.inputs(),
        s.outputs(),
    )
    .unwrap();
    assert_eq!(&*r.antecedent, &[is(0, 0), is(5, 2), Node::And]);
    assert_eq!(&*r.consequents, &[Consequent::new(0, 1)]);
    assert_eq!(r.weight, 0.5);
    let r = parse_rule(
        "IF left IS VERY near OR right IS far THEN steer IS left WITH 1",
        s.inputs(),
        s.outputs(),
    )
    .unwrap();
    assert_eq!(
        &*r.antecedent,
        &[is(0, 0), Node::Hedge(Hedge::Very), is(5, 2), Node::Or]
    );
}
