//! serde round trips of definitions through `serde_json` (feature `serde`).

use braitenberg_fuzzy::{
    Definition, DefinitionSpec, Defuzzifier, FuzzyError, FuzzySystem, MembershipFunction as Mf,
    NoRuleFired, Operators, OutOfRange, SNorm, Seq, SystemBuilder, TNorm, format_rule, thesis,
};

fn every_shape_system() -> FuzzySystem<'static, f64> {
    let mut b = SystemBuilder::<f64>::new("every shape");
    let shapes: Vec<Mf<'static, f64>> = vec![
        Mf::Triangle {
            left: 0.0,
            peak: 1.0,
            right: 2.0,
        },
        Mf::Trapezoid {
            a: f64::NEG_INFINITY,
            b: f64::NEG_INFINITY,
            c: 1.0,
            d: 3.0,
        },
        Mf::Trapezoid {
            a: 1.0,
            b: 3.0,
            c: f64::INFINITY,
            d: f64::INFINITY,
        },
        Mf::Rectangle {
            start: 2.0,
            end: 4.0,
        },
        Mf::Ramp {
            start: 5.0,
            end: 1.0,
        },
        Mf::Singleton { value: 3.0 },
        Mf::Gaussian {
            mean: 5.0,
            sigma: 1.5,
        },
        Mf::Gaussian2 {
            mean1: 2.0,
            sigma1: 1.0,
            mean2: 4.0,
            sigma2: 0.5,
        },
        Mf::Bell {
            center: 5.0,
            width: 2.0,
            slope: 3.0,
        },
        Mf::Sigmoid {
            center: 5.0,
            slope: -2.0,
        },
        Mf::SigmoidDifference {
            slope1: 2.0,
            center1: 2.0,
            slope2: 2.0,
            center2: 7.0,
        },
        Mf::SigmoidProduct {
            slope1: 2.0,
            center1: 2.0,
            slope2: -2.0,
            center2: 7.0,
        },
        Mf::SShape {
            start: 1.0,
            end: 8.0,
        },
        Mf::ZShape {
            start: 1.0,
            end: 8.0,
        },
        Mf::PiShape {
            a: 0.0,
            b: 3.0,
            c: 5.0,
            d: 10.0,
        },
        Mf::PiecewiseLinear {
            points: Seq::Owned(vec![(0.0, 0.1), (2.0, 1.0), (2.0, 0.4), (9.0, 0.0)]),
        },
    ];
    let mut v = b.input("x", 0.0, 10.0).out_of_range(OutOfRange::Reject);
    for (i, s) in shapes.into_iter().enumerate() {
        v = v.term(&format!("t{i}"), s).unwrap();
    }
    b.output("m", 0.0, 10.0)
        .term(
            "lo",
            Mf::Triangle {
                left: 0.0,
                peak: 2.0,
                right: 5.0,
            },
        )
        .unwrap()
        .term(
            "hi",
            Mf::Gaussian {
                mean: 7.0,
                sigma: 1.0,
            },
        )
        .unwrap()
        .defuzzifier(Defuzzifier::Bisector)
        .no_rule_fired(NoRuleFired::HoldPrevious(1.5));
    b.output("s", -10.0, 10.0)
        .term("c", Mf::Constant { value: 2.0 })
        .unwrap()
        .term(
            "lin",
            Mf::Linear {
                coefficients: Seq::Owned(vec![0.5, -1.0]),
            },
        )
        .unwrap()
        .defuzzifier(Defuzzifier::WeightedSum)
        .clamp_to_universe(true);
    b.rule("if x is t0 or x is very t6 then m is lo and s is c with 0.75")
        .unwrap();
    b.rule("if not (x is t3 and x is somewhat t15) then m is not hi and s is lin")
        .unwrap();
    b.rule("if x is t8 then m is hi").unwrap();
    b.implication(TNorm::AlgebraicProduct)
        .aggregation(SNorm::AlgebraicSum)
        .conjunction(TNorm::HamacherProduct)
        .disjunction(SNorm::EinsteinSum)
        .resolution(333);
    b.build().unwrap()
}

#[test]
fn definitions_round_trip_through_json() {
    let mut systems = vec![
        thesis::two_sensor_example::<f64>().unwrap(),
        thesis::obstacle_avoidance::<f64>().unwrap(),
        thesis::move_to_goal::<f64>().unwrap(),
        thesis::move_to_goal_clear_ahead::<f64>().unwrap(),
        thesis::wall_following::<f64>().unwrap(),
    ];
    systems.push(every_shape_system());
    for s in &systems {
        let json = serde_json::to_string(s.definition()).unwrap();
        let back: Definition<'static, f64> = serde_json::from_str(&json).unwrap();
        // JSON has no infinity: open shoulders are written as `null` and must come back as
        // -inf / +inf.
        if s.name() != "two_sensor_example" {
            assert!(json.contains("null"), "{json}");
        }
        assert_eq!(&back, s.definition(), "{}: {json}", s.name());
        // The whole system (checked again on the way in) evaluates identically.
        let sys: FuzzySystem<'static, f64> =
            serde_json::from_str(&serde_json::to_string(s).unwrap()).unwrap();
        assert_eq!(sys.definition(), s.definition());
        let n = s.inputs().len();
        for k in 0..20 {
            let x: Vec<f64> = (0..n)
                .map(|i| f64::from((k * 5 + i as i32 * 3) % 11) * 0.9)
                .collect();
            assert_eq!(
                sys.evaluate_to_vec(&x),
                s.evaluate_to_vec(&x),
                "{} at {x:?}",
                s.name()
            );
        }
    }
}

#[test]
fn f32_definitions_round_trip() {
    let s = thesis::obstacle_avoidance::<f32>().unwrap();
    let json = serde_json::to_string(s.definition()).unwrap();
    let back: Definition<'static, f32> = serde_json::from_str(&json).unwrap();
    assert_eq!(&back, s.definition());
}

#[test]
fn defaults_and_validation_on_deserialize() {
    // Only the required fields: operators, resolution, policies and defuzzifier default.
    let json = r#"{
        "name": "tiny",
        "inputs": [{"name": "x", "universe": {"min": 0.0, "max": 1.0},
                    "terms": [{"name": "t", "type": "triangle", "left": 0.0, "peak": 0.5, "right": 1.0}]}],
        "outputs": [{"name": "y", "universe": {"min": 0.0, "max": 1.0},
                     "terms": [{"name": "u", "type": "ramp", "start": 0.0, "end": 1.0}]}],
        "rules": [{"antecedent": [{"is": {"input": 0, "term": 0}}],
                   "consequents": [{"output": 0, "term": 0}], "weight": 1.0}]
    }"#;
    let d: Definition<'static, f64> = serde_json::from_str(json).unwrap();
    assert_eq!(d.resolution, braitenberg_fuzzy::DEFAULT_RESOLUTION);
    assert_eq!(d.operators, braitenberg_fuzzy::Operators::MAMDANI);
    assert_eq!(d.outputs[0].defuzzifier, Defuzzifier::Centroid);
    assert_eq!(d.outputs[0].no_rule_fired, NoRuleFired::Error);
    assert_eq!(d.inputs[0].out_of_range, OutOfRange::Clamp);
    let s = FuzzySystem::new(d).unwrap();
    // x = 0.25 fires at 0.5; min(y, 0.5) on [0, 1] has area 1/8 + 1/4 = 3/8 and moment
    // 1/24 + 3/16 = 11/48: centroid 11/18.
    let v = s.evaluate_to_vec(&[0.25]).unwrap()[0];
    assert!((v - 11.0 / 18.0).abs() < 1e-12, "{v}");
    // A bad definition is refused by FuzzySystem's Deserialize, naming the term.
    let bad = json.replace(r#""peak": 0.5"#, r#""peak": 5.0"#);
    let e = serde_json::from_str::<FuzzySystem<'static, f64>>(&bad)
        .unwrap_err()
        .to_string();
    assert!(e.contains("`x`") && e.contains("`t`"), "{e}");
    // Unknown shapes and too many hedges are refused by serde.
    let bad = json.replace(r#""type": "ramp""#, r#""type": "blob""#);
    assert!(serde_json::from_str::<Definition<'static, f64>>(&bad).is_err());
    let bad = json.replace(
        r#""term": 0}], "weight""#,
        r#""term": 0, "hedges": ["very", "very", "very", "very", "very"]}], "weight""#,
    );
    assert!(serde_json::from_str::<Definition<'static, f64>>(&bad).is_err());
}

/// Two inputs with hedges, NOT, OR, parentheses and weights: every construct of rule text.
fn nested_system() -> FuzzySystem<'static, f64> {
    let mut b = SystemBuilder::<f64>::new("nested");
    for name in ["a", "b"] {
        b.input(name, 0.0, 1.0)
            .term(
                "lo",
                Mf::Ramp {
                    start: 1.0,
                    end: 0.0,
                },
            )
            .unwrap()
            .term(
                "hi",
                Mf::Ramp {
                    start: 0.0,
                    end: 1.0,
                },
            )
            .unwrap();
    }
    b.output("y", 0.0, 1.0)
        .term(
            "n",
            Mf::Triangle {
                left: 0.0,
                peak: 0.0,
                right: 1.0,
            },
        )
        .unwrap()
        .term(
            "p",
            Mf::Triangle {
                left: 0.0,
                peak: 1.0,
                right: 1.0,
            },
        )
        .unwrap();
    b.rule("if (a is lo or b is very lo) and not a is hi then y is n with 0.5")
        .unwrap();
    b.rule("if a is somewhat hi then y is not very p").unwrap();
    b.rule("if very (a is hi or b is hi) then y is p with 0.25")
        .unwrap();
    b.build().unwrap()
}

fn systems_with_every_rule_form() -> Vec<FuzzySystem<'static, f64>> {
    vec![
        thesis::two_sensor_example::<f64>().unwrap(),
        thesis::obstacle_avoidance::<f64>().unwrap(),
        thesis::move_to_goal::<f64>().unwrap(),
        thesis::move_to_goal_clear_ahead::<f64>().unwrap(),
        thesis::wall_following::<f64>().unwrap(),
        every_shape_system(),
        nested_system(),
    ]
}

/// The definition as JSON with its rules as text (every rule, or every other one).
fn with_text_rules(s: &FuzzySystem<'static, f64>, every: usize) -> serde_json::Value {
    let mut v = serde_json::to_value(s.definition()).unwrap();
    let rules = v["rules"].as_array_mut().unwrap();
    for (i, r) in rules.iter_mut().enumerate() {
        if i % every == 0 {
            *r = format_rule(&s.rules()[i], s.inputs(), s.outputs()).into();
        }
    }
    v
}

#[test]
fn rule_text_written_by_format_rule_reads_back_like_the_postfix_form() {
    for s in &systems_with_every_rule_form() {
        for every in [1, 2] {
            let v = with_text_rules(s, every);
            assert!(v["rules"][0].is_string(), "{v}");
            let back: Definition<'static, f64> = serde_json::from_value(v.clone()).unwrap();
            assert_eq!(&back, s.definition(), "{}: {v}", s.name());
            // The two-step form reads the same.
            let spec: DefinitionSpec<'static, f64> = serde_json::from_value(v.clone()).unwrap();
            assert_eq!(&spec.resolve().unwrap(), s.definition());
            let sys: FuzzySystem<'static, f64> = serde_json::from_value(v).unwrap();
            for k in 0..20 {
                let x: Vec<f64> = s
                    .inputs()
                    .iter()
                    .enumerate()
                    .map(|(i, var)| {
                        let t = f64::from(((k * 7 + i * 3) % 11) as u8) / 10.0;
                        var.universe.min + t * var.universe.width()
                    })
                    .collect();
                assert_eq!(sys.evaluate_to_vec(&x), s.evaluate_to_vec(&x), "{x:?}");
            }
        }
    }
}

#[test]
fn a_bad_rule_text_is_refused_with_its_index_and_column() {
    let s = nested_system();
    let mut v = with_text_rules(&s, 1);
    v["rules"][2] = "if a is nearby then y is n".into();
    let e = serde_json::from_value::<FuzzySystem<'static, f64>>(v.clone())
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("rules[2] `if a is nearby then y is n`: rule text, column 9: expected a term of that input variable, found `nearby`"),
        "{e}"
    );
    // The same, as values.
    let spec: DefinitionSpec<'static, f64> = serde_json::from_value(v).unwrap();
    let e = spec.resolve().unwrap_err();
    assert_eq!(
        (e.index, e.text.as_str()),
        (2, "if a is nearby then y is n")
    );
    assert_eq!(
        e.error,
        FuzzyError::Parse {
            column: 9,
            expected: "a term of that input variable",
            found: "nearby".into()
        }
    );
    // An output named where an input belongs; a weight out of range.
    let mut v = with_text_rules(&s, 1);
    v["rules"][0] = "if y is n then y is n".into();
    let e = serde_json::from_value::<Definition<'static, f64>>(v)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("rules[0] ") && e.contains("column 4") && e.contains("input variable"),
        "{e}"
    );
    // A rule that is neither text nor a table says what a rule is.
    let mut v = with_text_rules(&s, 1);
    v["rules"][1] = 3.into();
    let e = serde_json::from_value::<Definition<'static, f64>>(v)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("expected a rule: its text") && e.contains("postfix form"),
        "{e}"
    );
}

#[test]
fn unknown_keys_are_refused_with_the_expected_ones() {
    let s = nested_system();
    let v = with_text_rules(&s, 2);
    let refused = |edit: &dyn Fn(&mut serde_json::Value)| {
        let mut v = v.clone();
        edit(&mut v);
        serde_json::from_value::<Definition<'static, f64>>(v)
            .unwrap_err()
            .to_string()
    };
    let e = refused(&|v| v["resolutoin"] = 10.into());
    assert!(
        e.starts_with("unknown field `resolutoin`, expected one of `name`, `inputs`, `outputs`, `rules`, `operators`, `resolution`"),
        "{e}"
    );
    let e = refused(&|v| v["operators"]["and"] = "minimum".into());
    assert!(
        e.contains("unknown field `and`, expected one of `conjunction`"),
        "{e}"
    );
    let e = refused(&|v| v["inputs"][0]["out_of_rnage"] = "reject".into());
    assert!(
        e.contains("unknown field `out_of_rnage`") && e.contains("`out_of_range`"),
        "{e}"
    );
    let e = refused(&|v| v["outputs"][0]["defuzifier"] = "bisector".into());
    assert!(
        e.contains("unknown field `defuzifier`") && e.contains("`defuzzifier`"),
        "{e}"
    );
    let e = refused(&|v| v["inputs"][0]["universe"]["mid"] = 0.5.into());
    assert!(
        e.contains("unknown field `mid`, expected `min` or `max`"),
        "{e}"
    );
    let e = refused(&|v| v["rules"][1]["wieght"] = 0.5.into());
    assert!(
        e.contains("unknown field `wieght`") && e.contains("`weight`"),
        "{e}"
    );
    let e = refused(&|v| v["rules"][1]["consequents"][0]["hedge"] = serde_json::json!([]));
    assert!(
        e.contains("unknown field `hedge`") && e.contains("`hedges`"),
        "{e}"
    );
    // A term's shape fields: a misspelt parameter is refused naming the shape's own fields
    // (the term's `name` is not among them, it is the term's).
    let term = v["inputs"][0]["terms"][0].clone();
    let (shape, field) = (term["type"].as_str().unwrap().to_owned(), {
        let keys: Vec<&String> = term.as_object().unwrap().keys().collect();
        keys.iter()
            .find(|k| !["name", "type"].contains(&k.as_str()))
            .map(|k| (*k).clone())
            .unwrap()
    });
    let e = refused(&|v| v["inputs"][0]["terms"][0]["peek"] = 0.5.into());
    assert!(
        e.contains("unknown field `peek`") && e.contains(&format!("`{field}`")),
        "{shape}: {e}"
    );
    let e = refused(&|v| {
        v.as_object_mut().unwrap().remove("rules");
    });
    assert_eq!(e, "missing field `rules`");
}

#[test]
fn operators_and_resolution_default_when_absent_or_null() {
    let s = nested_system();
    let mut v = with_text_rules(&s, 1);
    v["operators"] = serde_json::Value::Null;
    v["resolution"] = serde_json::Value::Null;
    let d: Definition<'static, f64> = serde_json::from_value(v.clone()).unwrap();
    assert_eq!(d.operators, Operators::MAMDANI);
    assert_eq!(d.resolution, braitenberg_fuzzy::DEFAULT_RESOLUTION);
    // One connective given, another null: the rest take their defaults.
    v["operators"] = serde_json::json!({"conjunction": "algebraic_product", "aggregation": null});
    v["resolution"] = 77.into();
    let d: Definition<'static, f64> = serde_json::from_value(v).unwrap();
    assert_eq!(
        d.operators,
        Operators {
            conjunction: TNorm::AlgebraicProduct,
            ..Operators::MAMDANI
        }
    );
    assert_eq!(d.resolution, 77);
}

#[test]
fn rule_text_before_the_variables_reads_the_same() {
    // Text is parsed as it is read when the variables come first; rules written before
    // them are parsed once the whole table is read, with the same result and errors.
    let s = nested_system();
    let v = with_text_rules(&s, 2);
    let keys = ["rules", "name", "outputs", "inputs"];
    let text = format!(
        "{{{}}}",
        keys.map(|k| format!("{k:?}: {}", v[k])).join(", ")
    );
    assert!(text.starts_with(r#"{"rules": ["if "#), "{text}");
    let back: Definition<'static, f64> = serde_json::from_str(&text).unwrap();
    assert_eq!(&back, s.definition());
    let bad = text.replacen("a is lo", "a is low", 1);
    let e = serde_json::from_str::<Definition<'static, f64>>(&bad)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("rules[0] `if (a is low or "), "{e}");
    assert!(
        e.contains("column 10: expected a term of that input variable, found `low`"),
        "{e}"
    );
    // A key given twice is refused.
    let twice = text.replacen(r#""name": "nested""#, r#""name": "a", "name": "b""#, 1);
    let e = serde_json::from_str::<Definition<'static, f64>>(&twice)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("duplicate field `name`"), "{e}");
}
