//! Bad scenarios are refused with an error that names the field (full path), in TOML, JSON
//! and YAML, with the line and column where the format gives them; nothing half-built runs.
#![allow(missing_docs, clippy::print_stderr)]

use braitenberg_sim::scenario::Scenario;
use braitenberg_sim::{SimError, TextFormat};

/// A valid scenario: avoid, move to goal and head-on round a point obstacle.
const TOML: &str = r#"
name = "ok"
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

[[behaviors]]
type = "move_to_goal"
variant = "narrow"

[[behaviors]]
type = "head_on"
gain_per_s = 1.5

[coordinator]
type = "adder"
"#;

fn formats() -> Vec<(TextFormat, String)> {
    let s = Scenario::from_str(TOML, TextFormat::Toml).unwrap();
    vec![
        (TextFormat::Toml, TOML.to_string()),
        (TextFormat::Json, s.to_string(TextFormat::Json).unwrap()),
        (TextFormat::Yaml, s.to_string(TextFormat::Yaml).unwrap()),
    ]
}

/// The field an error names (`InvalidField`), else its text.
fn field_of(e: &SimError) -> String {
    match e {
        SimError::InvalidField { field, .. } => field.clone(),
        other => format!("not a field error: {other}"),
    }
}

/// Parses `text`, which must fail, and returns the error.
fn refused(format: TextFormat, text: &str) -> SimError {
    match Scenario::from_str(text, format) {
        Ok(s) => s.build().map(drop).expect_err("should be refused"),
        Err(e) => e,
    }
}

/// Edits a scenario as a JSON document, then writes it back in `format`.
fn edited(format: TextFormat, edit: impl Fn(&mut serde_json::Value)) -> String {
    let s = Scenario::from_str(TOML, TextFormat::Toml).unwrap();
    let mut doc = serde_json::to_value(&s).unwrap();
    edit(&mut doc);
    match format {
        TextFormat::Toml => toml::to_string(&doc).unwrap(),
        TextFormat::Json => serde_json::to_string_pretty(&doc).unwrap(),
        TextFormat::Yaml => serde_yaml_ng::to_string(&doc).unwrap(),
    }
}

#[test]
fn the_valid_scenario_builds_in_every_format() {
    for (f, text) in formats() {
        Scenario::from_str(&text, f).unwrap().validate().unwrap();
    }
}

type Edit = fn(&mut serde_json::Value);

/// (what, edit, the field the error must name).
const CASES: [(&str, Edit, &str); 18] = [
    (
        "unknown behaviour",
        |d| d["behaviors"][1]["type"] = "teleport".into(),
        "behaviors[1].type",
    ),
    (
        "a string for a number in a behaviour",
        |d| d["behaviors"][2]["gain_per_s"] = "fast".into(),
        "behaviors[2].gain_per_s",
    ),
    (
        "unknown key in a behaviour",
        |d| d["behaviors"][2]["gian"] = 1.0.into(),
        "behaviors[2].gian",
    ),
    (
        "unknown variant value",
        |d| d["behaviors"][1]["variant"] = "wide".into(),
        "behaviors[1].variant",
    ),
    (
        "unknown top-level key",
        |d| d["duraton_s"] = 1.0.into(),
        "duraton_s",
    ),
    (
        "unknown nested key",
        |d| d["robot"]["start"]["z_m"] = 1.0.into(),
        "robot.start.z_m",
    ),
    (
        "a string in a point",
        |d| d["world"]["obstacles"][0]["at_m"][1] = "x".into(),
        "world.obstacles[0].at_m[1]",
    ),
    (
        "unknown obstacle kind",
        |d| d["world"]["obstacles"][0]["kind"] = "blob".into(),
        "world.obstacles[0].kind",
    ),
    ("dt < 0", |d| d["dt_s"] = (-0.01).into(), "dt_s"),
    ("dt = 0", |d| d["dt_s"] = 0.0.into(), "dt_s"),
    ("a string for dt", |d| d["dt_s"] = "x".into(), "dt_s"),
    (
        "a string in the coordinator",
        |d| d["coordinator"]["head_on_gain_per_s"] = "x".into(),
        "coordinator.head_on_gain_per_s",
    ),
    (
        "negative sonar range",
        |d| d["sensors"]["obstacle"] = serde_json::json!({"sonars": [{"name": "a", "beam_width_rad": 0.2, "max_range_m": -1.0}]}),
        "sensors.obstacle.sonars[0].max_range_m",
    ),
    (
        "unknown key in the thesis drive",
        |d| d["robot"]["drive"] = serde_json::json!({"kind": "four_wheel_steer", "chasis": {}}),
        "robot.drive.chasis",
    ),
    (
        "unknown key in a chassis wheel",
        |d| {
            let mut c = serde_json::to_value(braitenberg_robot::ChassisConfig::thesis()).unwrap();
            c["wheels"][2]["radius"] = 0.3.into();
            d["robot"]["drive"] = serde_json::json!({"kind": "four_wheel_steer", "chassis": c});
        },
        "robot.drive.chassis.wheels[2].radius",
    ),
    (
        "a negative wheel radius",
        |d| {
            let mut c = serde_json::to_value(braitenberg_robot::ChassisConfig::thesis()).unwrap();
            c["wheels"][2]["radius_m"] = (-0.2).into();
            d["robot"]["drive"] = serde_json::json!({"kind": "four_wheel_steer", "chassis": c});
        },
        "robot.drive.chassis",
    ),
    (
        "a key that `always` does not take",
        |d| {
            d["coordinator"] = serde_json::json!({"type": "subsumption", "layers": [
                {"behavior": "avoid_obstacle", "trigger": {"kind": "always", "range_m": 2.0}}
            ]});
        },
        "coordinator.layers[0].trigger.range_m",
    ),
    (
        "a key that a constant emotion does not take",
        |d| {
            d["motivation"] = serde_json::json!({"type": "emotions", "emotions": [
                {"name": "calm", "initial": 1.0, "rule": {"kind": "constant", "rate_per_s": 0.1},
                 "gains": {"avoid_obstacle": 1.0}}
            ]});
        },
        "motivation.emotions[0].rule.rate_per_s",
    ),
];

#[test]
fn every_bad_input_names_its_field_in_every_format() {
    for format in [TextFormat::Toml, TextFormat::Json, TextFormat::Yaml] {
        for (what, edit, field) in CASES {
            let text = edited(format, edit);
            let e = refused(format, &text);
            eprintln!("{format}, {what}: {e}");
            assert_eq!(field_of(&e), field, "{format}, {what}: {e}");
        }
    }
}

#[test]
fn parse_errors_give_line_and_column() {
    for format in [TextFormat::Toml, TextFormat::Json, TextFormat::Yaml] {
        let text = edited(format, |d| d["behaviors"][2]["gain_per_s"] = "fast".into());
        let e = refused(format, &text);
        let SimError::InvalidField { reason, .. } = &e else {
            panic!("{e}")
        };
        assert!(reason.contains("expected f64"), "{e}");
        assert!(reason.contains(&format!("({format} line ")), "{e}");
    }
    // The TOML type error of `dt_s` sits on line 3 of this text, its value at column 8.
    let e = refused(
        TextFormat::Toml,
        &TOML.replace("dt_s = 0.01", "dt_s = \"x\""),
    );
    assert_eq!(
        e.to_string(),
        "dt_s: invalid type: string \"x\", expected f64 (TOML line 3, column 8)"
    );
    // Malformed text has no field: a parse error with the place.
    let e = refused(TextFormat::Toml, "name = \n");
    assert!(
        matches!(&e, SimError::Parse { message, .. } if message.contains("line 1")),
        "{e}"
    );
    let e = refused(TextFormat::Json, "{\"name\": }");
    assert!(
        matches!(&e, SimError::Parse { message, .. } if message.contains("(JSON line 1, column 10)")),
        "{e}"
    );
    let e = refused(TextFormat::Yaml, "name: [\n");
    assert!(
        matches!(&e, SimError::Parse { message, .. } if message.contains("(YAML line 2, column 1)")),
        "{e}"
    );
}

#[test]
fn nan_anywhere_is_refused() {
    // In the text: TOML and YAML have NaN literals; JSON has none, so "NaN" is malformed.
    let e = refused(
        TextFormat::Toml,
        &TOML.replace("gain_per_s = 1.5", "gain_per_s = nan"),
    );
    assert_eq!(field_of(&e), "behaviors[2].gain_per_s", "{e}");
    let e = refused(
        TextFormat::Toml,
        &TOML.replace("[10.0, 10.2]", "[10.0, -inf]"),
    );
    assert_eq!(field_of(&e), "world.obstacles[0].at_m[1]", "{e}");
    let yaml = edited(TextFormat::Yaml, |d| {
        d["robot"]["start"]["y_m"] = 1234.5.into();
    });
    let e = refused(TextFormat::Yaml, &yaml.replace("1234.5", ".nan"));
    assert_eq!(field_of(&e), "robot.start.y_m", "{e}");
    let json = edited(TextFormat::Json, |d| d["duration_s"] = 1234.5.into());
    let e = refused(TextFormat::Json, &json.replace("1234.5", "NaN"));
    assert!(matches!(e, SimError::Parse { .. }), "{e}");
    // Built in code: every number is checked before anything is built.
    let base = Scenario::from_str(TOML, TextFormat::Toml).unwrap();
    let mut s = base.clone();
    s.gains.insert("head_on".into(), f64::NAN);
    assert_eq!(field_of(&s.build().unwrap_err()), "gains.head_on");
    let mut s = base.clone();
    s.robot.start.x_m = f64::NAN;
    assert_eq!(field_of(&s.build().unwrap_err()), "robot.start.x_m");
    let mut s = base.clone();
    s.world.obstacles = vec![braitenberg_sim::Obstacle::point([10.0, f64::NAN])];
    assert!(field_of(&s.build().unwrap_err()).starts_with("world.obstacles[0]"));
    let mut s = base;
    s.duration_s = f64::NAN;
    assert_eq!(field_of(&s.build().unwrap_err()), "duration_s");
}

#[test]
fn a_robot_starting_inside_an_obstacle_is_refused() {
    let text = TOML.replace("x_m = 3.0, y_m = 10.0", "x_m = 10.0, y_m = 10.1");
    let e = refused(TextFormat::Toml, &text);
    assert!(
        matches!(
            e,
            SimError::StartInCollision {
                object: braitenberg_sim::ObjectId::Obstacle { index: 0 },
                ..
            }
        ),
        "{e}"
    );
    assert!(
        e.to_string()
            .starts_with("start posture (10 m, 10.1 m) overlaps"),
        "{e}"
    );
}

/// Issue "hostile input": a mistyped duration or tick is an error naming the field and the
/// limit before anything is allocated (it was an allocation abort or a `capacity overflow`
/// panic), and a tick long enough to tunnel through obstacles is refused.
#[test]
fn run_lengths_and_ticks_beyond_the_limits_are_refused_before_allocating() {
    let base = Scenario::from_str(TOML, TextFormat::Toml).unwrap();
    for (duration_s, dt_s, field, words) in [
        (1e9, 0.01, "duration_s", "more than max_ticks = 10000000"),
        (1e30, 0.01, "duration_s", "raise max_ticks"),
        (1e308, 0.01, "duration_s", "max_ticks"),
        (5.0, 1e-300, "duration_s", "max_ticks"),
        (5.0, 5e-324, "duration_s", "max_ticks"),
        (60.0, 1.2, "dt_s", "must be at most 0.1 s"),
        (1000.0, 1000.0, "dt_s", "pass through thin obstacles"),
    ] {
        let mut s = base.clone();
        s.duration_s = duration_s;
        s.dt_s = dt_s;
        let e = s.build().map(drop).unwrap_err();
        eprintln!("duration {duration_s} s, dt {dt_s} s: {e}");
        assert_eq!(field_of(&e), field, "{e}");
        assert!(e.to_string().contains(words), "{e}");
    }
    // max_ticks raises (or lowers) the limit, and is checked itself.
    let mut s = base.clone();
    s.duration_s = 2e5; // 2e7 ticks
    assert_eq!(field_of(&s.build().map(drop).unwrap_err()), "duration_s");
    s.max_ticks = Some(20_000_000);
    s.validate().unwrap();
    s.max_ticks = Some(100);
    let e = s.build().map(drop).unwrap_err();
    assert!(e.to_string().contains("more than max_ticks = 100"), "{e}");
    s.max_ticks = Some(0);
    assert_eq!(field_of(&s.build().map(drop).unwrap_err()), "max_ticks");
    // The limits are scenario keys.
    let text = TOML.replace("duration_s = 5.0", "duration_s = 5.0\nmax_ticks = 400");
    let e = Scenario::from_str(&text, TextFormat::Toml)
        .unwrap()
        .build()
        .map(drop)
        .unwrap_err();
    assert!(
        e.to_string().contains("500 ticks") || e.to_string().contains("5e2 ticks"),
        "{e}"
    );
}

/// Stepping honours the time limit: `while step() is running` ends, at the tick `run` ends.
#[test]
fn stepping_ends_at_the_time_limit_as_run_does() {
    use braitenberg_sim::recording::EndReason;
    use braitenberg_sim::simulation::StepOutcome;
    let mut s = Scenario::from_str(TOML, TextFormat::Toml).unwrap();
    s.world.goals.clear();
    s.duration_s = 1.0;
    let mut stepped = s.build().unwrap();
    let mut steps = 0;
    while stepped.step().unwrap() == StepOutcome::Running {
        steps += 1;
        assert!(steps <= 100, "stepping ran past the 1 s limit");
    }
    assert_eq!((steps + 1, stepped.ticks()), (100, 100));
    assert_eq!(stepped.ended(), Some(EndReason::TimeLimit));
    assert_eq!(
        stepped.step().unwrap(),
        StepOutcome::Ended(EndReason::TimeLimit)
    );
    assert_eq!(stepped.ticks(), 100);
    let mut ran = s.build().unwrap();
    assert_eq!(ran.run().unwrap(), EndReason::TimeLimit);
    let bits = |r: &braitenberg_sim::recording::Recording| -> Vec<Vec<u64>> {
        r.columns()
            .iter()
            .map(|c| c.iter().map(|x| x.to_bits()).collect())
            .collect()
    };
    assert!(bits(ran.recording()) == bits(stepped.recording()));
}

/// A scenario file saved as "UTF-8 with BOM" reads as the same scenario in every format (YAML
/// took the mark for a second document, TOML and JSON refused it).
#[test]
fn a_byte_order_mark_is_skipped_in_every_format() {
    for (format, text) in formats() {
        let plain = Scenario::from_str(&text, format).unwrap();
        let marked = Scenario::from_str(&format!("\u{FEFF}{text}"), format)
            .unwrap_or_else(|e| panic!("{format}: {e}"));
        assert_eq!(marked, plain, "{format}");
    }
}

/// Deeply nested YAML is refused in one pass with the line and column where it goes too deep
/// (10^5 nested `[` took the YAML parser 85 s); brackets inside quotes and comments do not
/// count, and 64 levels are still read.
#[test]
fn deeply_nested_yaml_is_refused_quickly() {
    let deep = format!("name: {}", "[".repeat(100_000));
    let e = Scenario::from_str(&deep, TextFormat::Yaml).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("nested more than 64 deep (yaml line 1, column 71)"),
        "{msg}"
    );
    // Quoted and commented brackets are text.
    let text = format!(
        "{}\nnotes: \"{}\" # {}\n",
        Scenario::from_str(TOML, TextFormat::Toml)
            .unwrap()
            .to_string(TextFormat::Yaml)
            .unwrap(),
        "[".repeat(100),
        "{".repeat(100)
    );
    let e = Scenario::from_str(&text, TextFormat::Yaml).unwrap_err();
    // The stray key is the error now, not the nesting.
    assert!(!e.to_string().contains("nested"), "{e}");
    assert!(e.to_string().contains("notes"), "{e}");
}

/// Values that make no sense are refused naming the field: a start outside the arena's
/// walls (it was accepted and the robot drove in empty space), an arena too thin to hold it,
/// and a gain that turns every response into infinity.
#[test]
fn a_start_outside_the_arena_and_absurd_gains_are_refused() {
    let base = Scenario::from_str(TOML, TextFormat::Toml).unwrap();
    let mut s = base.clone();
    s.robot.start.x_m = 25.0;
    let e = s.build().map(drop).unwrap_err();
    assert_eq!(field_of(&e), "robot.start", "{e}");
    assert!(
        e.to_string()
            .contains("outside world.arena (0..20 x 0..20 m)"),
        "{e}"
    );
    let mut s = base.clone();
    s.world.arena.as_mut().unwrap().width_m = 5e-324;
    assert_eq!(field_of(&s.build().map(drop).unwrap_err()), "robot.start");
    let mut s = base.clone();
    s.gains.insert("avoid_obstacle".into(), 1e308);
    let e = s.build().map(drop).unwrap_err();
    assert_eq!(field_of(&e), "gains.avoid_obstacle", "{e}");
    assert!(e.to_string().contains("within +-1e6"), "{e}");
    s.gains.insert("avoid_obstacle".into(), -1e6);
    s.validate().unwrap();
}

/// A `track` behaviour follows a moving target: without `track_target` it used to steer for
/// the goals (or do nothing without any), silently. The scenario is refused, naming the key
/// and the behaviour, in every format; with the key and a target it builds and tracks.
#[test]
fn a_track_behaviour_without_track_target_is_refused_naming_the_key() {
    for format in [TextFormat::Toml, TextFormat::Json, TextFormat::Yaml] {
        let text = edited(format, |doc| {
            doc["behaviors"][2] = serde_json::json!({"type": "track", "name": "follow"});
        });
        let e = refused(format, &text);
        assert_eq!(field_of(&e), "track_target", "{format}: {e}");
        let msg = e.to_string();
        for part in [
            "track_target: behaviors[2] (\"follow\") is a track behaviour",
            "sets no track_target",
            "add `track_target = 0`",
            "world.targets",
            "or remove the behaviour",
        ] {
            assert!(msg.contains(part), "{format}: {part:?} not in {msg}");
        }
    }
    let mut s = Scenario::from_str(TOML, TextFormat::Toml).unwrap();
    s.behaviors[2] = serde_json::from_value(serde_json::json!({"type": "track"})).unwrap();
    s.world.targets = vec![braitenberg_sim::Target::Linear {
        start_m: [10.0, 5.0],
        velocity_mps: [0.0, 0.3],
    }];
    assert_eq!(field_of(&s.build().map(drop).unwrap_err()), "track_target");
    s.track_target = Some(0);
    s.validate().unwrap();
    // A target index the world does not have is refused as before.
    s.track_target = Some(1);
    assert_eq!(field_of(&s.build().map(drop).unwrap_err()), "track_target");
}
