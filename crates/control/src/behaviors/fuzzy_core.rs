//! The fuzzy engine a fuzzy behaviour owns: a checked system and its scratch.

use braitenberg_fuzzy::{FuzzySystem, Scratch};

use crate::error::ControlError;
use crate::prelude::*;

/// A fuzzy system with its own scratch, evaluated without allocating.
#[derive(Debug, Clone)]
pub(crate) struct FuzzyCore {
    system: FuzzySystem<'static, f64>,
    scratch: Scratch<f64>,
}

impl FuzzyCore {
    /// Checks that `system` has `inputs` inputs and `outputs` outputs; the error names
    /// `behavior`.
    pub(crate) fn new(
        behavior: &str,
        system: FuzzySystem<'static, f64>,
        inputs: usize,
        outputs: usize,
    ) -> Result<Self, ControlError> {
        let req = system.requirements();
        let wrong_count = |what: &str, has: usize, needs: usize| {
            ControlError::field(
                format!("{behavior}.system"),
                format!(
                    "system {:?} has {has} {what} but {behavior} needs {needs}",
                    system.name()
                ),
            )
        };
        if req.inputs != inputs {
            return Err(wrong_count("inputs", req.inputs, inputs));
        }
        if req.outputs != outputs {
            return Err(wrong_count("outputs", req.outputs, outputs));
        }
        let scratch = Scratch::new(&system);
        Ok(Self { system, scratch })
    }

    /// The system.
    pub(crate) fn system(&self) -> &FuzzySystem<'static, f64> {
        &self.system
    }

    /// Evaluates; `None` on any evaluation error (a NaN input, say).
    pub(crate) fn eval(&mut self, inputs: &[f64], outputs: &mut [f64]) -> Option<()> {
        self.system
            .evaluate(inputs, &mut self.scratch, outputs)
            .ok()
    }

    /// The one output of a one-output system; `None` on any evaluation error.
    pub(crate) fn eval1(&mut self, inputs: &[f64]) -> Option<f64> {
        let mut out = [0.0];
        self.eval(inputs, &mut out)?;
        Some(out[0])
    }

    /// The index of output `name`, or `fallback` when the system has no output of that name.
    pub(crate) fn output_or(&self, name: &str, fallback: usize) -> usize {
        self.system.output_index(name).unwrap_or(fallback)
    }
}

/// Resolves the `system` / `system_file` pair of a fuzzy behaviour's spec.
pub(crate) fn resolve_system(
    behavior: &str,
    system: Option<&FuzzySystem<'static, f64>>,
    system_file: Option<&String>,
) -> Result<Option<FuzzySystem<'static, f64>>, ControlError> {
    match (system, system_file) {
        (Some(_), Some(_)) => Err(ControlError::field(
            format!("{behavior}.system_file"),
            "give either `system` or `system_file`, not both",
        )),
        (Some(s), None) => Ok(Some(s.clone())),
        (None, Some(p)) => Err(unloaded_file(&format!("{behavior}.system_file"), p)),
        (None, None) => Ok(None),
    }
}

/// The error for a `system_file` that reached a spec's `build`: this crate reads no files
/// (it runs without an operating system); the caller loads them first.
pub(crate) fn unloaded_file(field: &str, path: &str) -> ControlError {
    ControlError::field(
        field,
        format!(
            "{path:?} was not loaded: braitenberg-control reads no files; load the system \
             (braitenberg-sim's Scenario does) and give it as `system`"
        ),
    )
}
