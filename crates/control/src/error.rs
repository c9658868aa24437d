//! Errors of the control crate.

use crate::prelude::*;

/// Everything that can go wrong while building or changing a control stack.
///
/// Every variant carries what is needed to fix the input: the field path in serde's notation
/// (`behaviors[2].gain`, `coordinator.layers[0].trigger.range_m`) and what is wrong with it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ControlError {
    /// A configuration value is out of its domain.
    #[error("{field}: {reason}")]
    InvalidField {
        /// Path of the offending value, e.g. `behaviors[1].period_s`.
        field: String,
        /// What is wrong with it, e.g. `must be finite and > 0 (got 0)`.
        reason: String,
    },
    /// An index that names no behaviour of the stack.
    #[error("no {kind} with index {index} (the stack has {count})")]
    NoSuchObject {
        /// What was looked up (`"behaviour"`).
        kind: &'static str,
        /// The index asked for.
        index: usize,
        /// How many there are.
        count: usize,
    },
}

impl ControlError {
    /// Shorthand for [`ControlError::InvalidField`].
    pub fn field(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::InvalidField {
            field: field.into(),
            reason: reason.into(),
        }
    }

    /// The same error with `prefix.` put before its field path (`behaviors[0]` + `gain`).
    #[must_use]
    pub fn prefixed(self, prefix: &str) -> Self {
        match self {
            Self::InvalidField { field, reason } => Self::InvalidField {
                field: format!("{prefix}.{field}"),
                reason,
            },
            other => other,
        }
    }
}
