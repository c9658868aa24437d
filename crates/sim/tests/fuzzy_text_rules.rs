//! Fuzzy systems in scenario and system files may give their rules as text
//! (`"if front_left is near then steer is right"`), read like the postfix form; a rule text
//! that does not parse is refused naming the behaviour, the rule and the column.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use braitenberg_sim::fuzzy::{FuzzySystem, format_rule, thesis};
use braitenberg_sim::scenario::Scenario;
use braitenberg_sim::{BehaviorSpec, SimError, TextFormat};

const SCENARIO: &str = r#"
name = "inline"
dt_s = 0.01
duration_s = 5.0

[world]
arena = { width_m = 20.0, height_m = 20.0 }
obstacles = [{ kind = "point", at_m = [10.0, 10.2] }]
goals = [{ at_m = [15.0, 10.0], reach_radius_m = 0.5 }]

[robot]
start = { x_m = 3.0, y_m = 10.0, heading_deg = 0.0 }

[[behaviors]]
type = "avoid_obstacle"

[coordinator]
type = "adder"
"#;

fn rule_texts(s: &FuzzySystem<'static, f64>) -> Vec<String> {
    s.rules()
        .iter()
        .map(|r| format_rule(r, s.inputs(), s.outputs()))
        .collect()
}

/// `s` as a TOML table with its rules as text.
fn toml_with_text_rules(s: &FuzzySystem<'static, f64>) -> toml::Value {
    let mut v = toml::Value::try_from(s.definition()).unwrap();
    v["rules"] = toml::Value::Array(rule_texts(s).into_iter().map(toml::Value::String).collect());
    v
}

/// Evaluations over a grid of each input's universe.
fn outputs_over_a_grid(s: &FuzzySystem<'static, f64>) -> Vec<Result<Vec<f64>, String>> {
    (0..25)
        .map(|k| {
            let x: Vec<f64> = s
                .inputs()
                .iter()
                .enumerate()
                .map(|(i, v)| {
                    let t = f64::from(u8::try_from((k * 7 + i * 3) % 11).unwrap()) / 10.0;
                    v.universe.min + t * v.universe.width()
                })
                .collect();
            s.evaluate_to_vec(&x).map_err(|e| e.to_string())
        })
        .collect()
}

#[test]
fn system_files_with_text_rules_read_like_postfix_rules() {
    for postfix in [
        thesis::two_sensor_example::<f64>().unwrap(),
        thesis::move_to_goal::<f64>().unwrap(),
        thesis::wall_following::<f64>().unwrap(),
    ] {
        let toml_text = toml::to_string(&toml_with_text_rules(&postfix)).unwrap();
        let mut json = serde_json::to_value(postfix.definition()).unwrap();
        json["rules"] = rule_texts(&postfix).into();
        let json_text = serde_json::to_string_pretty(&json).unwrap();
        let first = format!("{:?}", rule_texts(&postfix)[0]);
        for (format, text) in [(TextFormat::Toml, toml_text), (TextFormat::Json, json_text)] {
            assert!(text.contains(&first), "{format:?}: {text}");
            let read: FuzzySystem<'static, f64> = format.parse(&text).unwrap();
            assert_eq!(read.definition(), postfix.definition(), "{format:?}");
            assert_eq!(outputs_over_a_grid(&read), outputs_over_a_grid(&postfix));
        }
    }
}

#[test]
fn scenarios_hold_inline_systems_with_text_rules() {
    // The thesis system as it is: open shoulders (`-inf`/`inf`) are the fuzzy crate's to
    // check, not refused as non-finite scenario numbers.
    let avoid = thesis::obstacle_avoidance::<f64>().unwrap();
    let mut doc: toml::Value = toml::from_str(SCENARIO).unwrap();
    doc["behaviors"][0]
        .as_table_mut()
        .unwrap()
        .insert("system".into(), toml_with_text_rules(&avoid));
    let text = toml::to_string(&doc).unwrap();
    let scenario = Scenario::from_str(&text, TextFormat::Toml).unwrap();
    let BehaviorSpec::AvoidObstacle(spec) = &scenario.behaviors[0] else {
        panic!("not avoid_obstacle: {:?}", scenario.behaviors[0]);
    };
    let inline = spec.system.as_ref().expect("the inline system");
    assert_eq!(inline.definition(), avoid.definition());
    assert_eq!(outputs_over_a_grid(inline), outputs_over_a_grid(&avoid));
    scenario.build().unwrap();
    // Written back (TOML writes the shoulders as -inf/inf, JSON as null) and read again.
    for format in [TextFormat::Toml, TextFormat::Json, TextFormat::Yaml] {
        let again = Scenario::from_str(&scenario.to_string(format).unwrap(), format).unwrap();
        assert_eq!(again, scenario, "{format:?}");
    }

    // A rule text that does not parse: the field is the behaviour's system, the message
    // names the rule, its text and the column.
    let bad = "if front_left is nearby then steer is hard_right";
    doc["behaviors"][0]["system"]["rules"][3] = toml::Value::String(bad.into());
    let text = toml::to_string(&doc).unwrap();
    let e = Scenario::from_str(&text, TextFormat::Toml).unwrap_err();
    let SimError::InvalidField { field, reason } = &e else {
        panic!("not a field error: {e}");
    };
    assert_eq!(field, "behaviors[0].system.rules[3]", "{reason}");
    assert!(
        reason.contains(&format!(
            "rules[3] `{bad}`: rule text, column 18: expected a term of that input variable, found `nearby`"
        )),
        "{reason}"
    );
}
