//! Checks of spec values; every error names the field.

use crate::error::ControlError;
use crate::prelude::*;

/// `value` is finite.
pub(crate) fn finite(field: &str, value: f64) -> Result<f64, ControlError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ControlError::field(
            field,
            format!("must be finite (got {value})"),
        ))
    }
}

/// `value` is finite and `> 0`.
pub(crate) fn positive(field: &str, value: f64) -> Result<f64, ControlError> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(ControlError::field(
            field,
            format!("must be > 0 (got {value})"),
        ))
    }
}

/// `value` is finite and `>= 0`.
pub(crate) fn non_negative(field: &str, value: f64) -> Result<f64, ControlError> {
    finite(field, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(ControlError::field(
            field,
            format!("must be >= 0 (got {value})"),
        ))
    }
}

/// `value` is finite and in `[min, max]`.
pub(crate) fn in_range(field: &str, value: f64, min: f64, max: f64) -> Result<f64, ControlError> {
    finite(field, value)?;
    if (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(ControlError::field(
            field,
            format!("must be in [{min}, {max}] (got {value})"),
        ))
    }
}

/// The index of `name` in `names`; the error names `field` and lists the known names.
pub(crate) fn resolve_name<S: AsRef<str>>(
    field: &str,
    name: &str,
    names: &[S],
) -> Result<usize, ControlError> {
    names
        .iter()
        .position(|n| n.as_ref() == name)
        .ok_or_else(|| {
            let known: Vec<&str> = names.iter().map(AsRef::as_ref).collect();
            ControlError::field(
                field,
                format!("unknown behaviour {name:?} (behaviours: {known:?})"),
            )
        })
}
