//! The property the `scenario` fuzz target checks, shared with the corpus replay test
//! (`crates/sim/tests/scenario_corpus.rs` includes this file).
//!
//! For one input, read as text (lossy UTF-8) in each of the three scenario formats, [`check`]
//! asserts that:
//! - [`Scenario::from_str`] never panics, and every error it returns has a message;
//! - whatever reads writes back in its own format and in JSON (or refuses with
//!   [`SimError::Serialize`]), and the written text reads back to an equal scenario;
//! - building it never panics: it is a [`Simulation`] or an error with a message;
//! - a built simulation steps [`STEPS`] ticks (or until it ends) without a panic, every step
//!   is a result or an error with a message, and the robot's posture stays finite.
//!
//! Any violation panics with the input and what differed.

use braitenberg_sim::scenario::Scenario;
use braitenberg_sim::simulation::StepOutcome;
use braitenberg_sim::{SimError, TextFormat};

/// The three scenario formats, in a fixed order.
pub const FORMATS: [TextFormat; 3] = [TextFormat::Toml, TextFormat::Yaml, TextFormat::Json];

/// Ticks a built simulation runs per input.
pub const STEPS: usize = 64;

/// Runs every check of this module on `data` in every format; panics on a violation.
pub fn check(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    for format in FORMATS {
        check_format(&text, format);
    }
}

/// The checks for one format; returns whether the text read as a scenario.
pub fn check_format(text: &str, format: TextFormat) -> bool {
    let scenario = match Scenario::from_str(text, format) {
        Ok(s) => s,
        Err(e) => {
            assert!(
                !e.to_string().trim().is_empty(),
                "{format}: an error without a message"
            );
            return false;
        }
    };
    for target in [format, TextFormat::Json] {
        match scenario.to_string(target) {
            Ok(written) => match Scenario::from_str(&written, target) {
                Ok(back) => assert!(
                    back == scenario,
                    "{format} -> {target}: the written scenario reads back differently\n\
                     {written}\nbefore: {scenario:?}\nafter:  {back:?}"
                ),
                Err(e) => panic!(
                    "{format} -> {target}: the written scenario does not read: {e}\n{written}"
                ),
            },
            Err(SimError::Serialize { .. }) => {}
            Err(e) => panic!("{format} -> {target}: writing failed with {e:?}"),
        }
    }
    match scenario.build() {
        Ok(mut sim) => {
            for _ in 0..STEPS {
                match sim.step() {
                    Ok(StepOutcome::Running) => {}
                    Ok(StepOutcome::Ended(_)) => break,
                    Err(e) => {
                        assert!(
                            !e.to_string().trim().is_empty(),
                            "a step error without a message"
                        );
                        break;
                    }
                }
                let p = sim.posture();
                assert!(
                    p.x_m.is_finite() && p.y_m.is_finite() && p.heading_rad.is_finite(),
                    "{format}: the posture is not finite after {} ticks: {p:?}",
                    sim.ticks()
                );
            }
        }
        Err(e) => assert!(
            !e.to_string().trim().is_empty(),
            "a build error without a message"
        ),
    }
    true
}
