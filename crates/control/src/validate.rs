//! Checks of spec values; every error names the field.
//!
//! Each check returns the value when it passes and an [`Invalid`] naming the field and the
//! rule otherwise; `?` turns that into a [`ControlError`] (or braitenberg-sim's `SimError`),
//! so a spec's `validate` reads as a list of rules. There is one wording per rule:
//!
//! | check | passes | reason when it fails |
//! |---|---|---|
//! | [`finite`] | not NaN or infinite | `must be finite (got NaN)` |
//! | [`positive`] | finite and `> 0` | `must be finite and > 0 (got 0)` |
//! | [`non_negative`] | finite and `>= 0` | `must be finite and >= 0 (got -1)` |
//! | [`in_range`] | in `[min, max]` (so finite) | `must be in [0, 1] (got 2)` |
//! | [`point`] | both coordinates finite | `at_m[1]: must be finite (got inf)` |
//! | [`points`] | at least `min` finite points | `needs at least 3 points (got 2)` |
//! | [`positive_or_none`] | absent, or [`positive`] | as [`positive`] |
//!
//! A call site that knows how to fix the value adds it with [`Invalid::with_hint`]
//! (`must be finite and > 0 (got 0); omit it for unlimited steering`).
//!
//! The field is anything [`Display`], formatted only for an error: pass
//! `format_args!("gains[{i}]")` where a check runs live and must not allocate.
//!
//! ```
//! use braitenberg_control::validate;
//! assert_eq!(validate::positive("dt_s", 0.01), Ok(0.01));
//! let e = validate::positive("dt_s", 0.0).unwrap_err();
//! assert_eq!(e.to_string(), "dt_s: must be finite and > 0 (got 0)");
//! let e = validate::non_negative(format_args!("behaviors[{}].gain", 2), f64::NAN).unwrap_err();
//! assert_eq!((e.field(), e.reason()), ("behaviors[2].gain", "must be finite and >= 0 (got NaN)"));
//! let e = validate::positive("update_hz", -1.0)
//!     .map_err(|e| e.with_hint("leave it out to read every tick"))
//!     .unwrap_err();
//! assert_eq!(e.to_string(), "update_hz: must be finite and > 0 (got -1); leave it out to read every tick");
//! ```

use core::fmt::Display;

use crate::error::ControlError;
use crate::prelude::*;

/// A spec value that breaks a rule: the field (in serde's path notation, e.g.
/// `behaviors[1].period_s`) and what is wrong with it. Displays as `FIELD: REASON`, like
/// [`ControlError::InvalidField`], which it converts into.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{field}: {reason}")]
pub struct Invalid {
    field: String,
    reason: String,
}

impl Invalid {
    /// An error of a rule of the caller's own (`field`, then what is wrong with it).
    pub fn new(field: impl Display, reason: impl Into<String>) -> Self {
        Self {
            field: field.to_string(),
            reason: reason.into(),
        }
    }

    /// The same error with how to fix the value put after the reason (`; hint`).
    #[must_use]
    pub fn with_hint(mut self, hint: &str) -> Self {
        self.reason.push_str("; ");
        self.reason.push_str(hint);
        self
    }

    /// The path of the value, e.g. `behaviors[1].period_s`.
    pub fn field(&self) -> &str {
        &self.field
    }

    /// What is wrong with it, e.g. `must be finite and > 0 (got 0)`.
    pub fn reason(&self) -> &str {
        &self.reason
    }

    /// The field and the reason.
    pub fn into_parts(self) -> (String, String) {
        (self.field, self.reason)
    }
}

impl From<Invalid> for ControlError {
    fn from(e: Invalid) -> Self {
        Self::InvalidField {
            field: e.field,
            reason: e.reason,
        }
    }
}

/// `value` if it is finite (not NaN or infinite).
///
/// # Errors
/// [`Invalid`] naming `field`: `must be finite (got NaN)`.
pub fn finite(field: impl Display, value: f64) -> Result<f64, Invalid> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Invalid::new(field, format!("must be finite (got {value})")))
    }
}

/// `value` if it is finite and `> 0`.
///
/// # Errors
/// [`Invalid`] naming `field`: `must be finite and > 0 (got 0)`.
pub fn positive(field: impl Display, value: f64) -> Result<f64, Invalid> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Invalid::new(
            field,
            format!("must be finite and > 0 (got {value})"),
        ))
    }
}

/// `value` if it is finite and `>= 0`.
///
/// # Errors
/// [`Invalid`] naming `field`: `must be finite and >= 0 (got -1)`.
pub fn non_negative(field: impl Display, value: f64) -> Result<f64, Invalid> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(Invalid::new(
            field,
            format!("must be finite and >= 0 (got {value})"),
        ))
    }
}

/// `value` if it is in `[min, max]` (NaN is in no range; the bounds should be finite).
///
/// # Errors
/// [`Invalid`] naming `field`: `must be in [0, 1] (got 2)`.
pub fn in_range(field: impl Display, value: f64, min: f64, max: f64) -> Result<f64, Invalid> {
    if value.is_finite() && (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(Invalid::new(
            field,
            format!("must be in [{min}, {max}] (got {value})"),
        ))
    }
}

/// `value` if it is absent or [`positive`] (an optional limit: absent means none).
///
/// # Errors
/// As [`positive`].
pub fn positive_or_none(field: impl Display, value: Option<f64>) -> Result<Option<f64>, Invalid> {
    match value {
        Some(v) => positive(field, v).map(Some),
        None => Ok(None),
    }
}

/// `p` if both coordinates are finite; the error names the coordinate (`FIELD[0]`, `FIELD[1]`).
///
/// # Errors
/// [`Invalid`] naming `FIELD[k]`: `must be finite (got NaN)`.
pub fn point(field: impl Display, p: [f64; 2]) -> Result<[f64; 2], Invalid> {
    for (k, x) in p.into_iter().enumerate() {
        if !x.is_finite() {
            return Err(Invalid::new(
                format_args!("{field}[{k}]"),
                format!("must be finite (got {x})"),
            ));
        }
    }
    Ok(p)
}

/// `points` if there are at least `min` and each is a finite [`point`] (`FIELD[k][0]`).
///
/// # Errors
/// [`Invalid`] naming `field`: `needs at least 3 points (got 2)`; as [`point`] for a
/// non-finite coordinate.
pub fn points(
    field: impl Display,
    points: &[[f64; 2]],
    min: usize,
) -> Result<&[[f64; 2]], Invalid> {
    if points.len() < min {
        return Err(Invalid::new(
            field,
            format!("needs at least {min} points (got {})", points.len()),
        ));
    }
    for (k, p) in points.iter().enumerate() {
        point(format_args!("{field}[{k}]"), *p)?;
    }
    Ok(points)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_rule_has_one_wording_naming_the_field() {
        let reason = |r: Result<f64, Invalid>| r.unwrap_err().to_string();
        assert_eq!(
            reason(finite("a", f64::INFINITY)),
            "a: must be finite (got inf)"
        );
        assert_eq!(
            reason(positive("a", f64::NAN)),
            "a: must be finite and > 0 (got NaN)"
        );
        assert_eq!(
            reason(positive("a", -0.0)),
            "a: must be finite and > 0 (got -0)"
        );
        assert_eq!(
            reason(non_negative("a", -1.0)),
            "a: must be finite and >= 0 (got -1)"
        );
        assert_eq!(
            reason(in_range("a", 2.0, 0.0, 1.0)),
            "a: must be in [0, 1] (got 2)"
        );
        assert_eq!(
            reason(in_range("a", f64::NAN, 0.0, 1.0)),
            "a: must be in [0, 1] (got NaN)"
        );
        assert_eq!(
            reason(in_range("a", f64::INFINITY, 0.0, f64::INFINITY)),
            "a: must be in [0, inf] (got inf)"
        );
        assert_eq!(in_range("a", 1.0, 0.0, 1.0), Ok(1.0));
        assert_eq!(non_negative("a", 0.0), Ok(0.0));
    }

    #[test]
    fn optional_values_and_points() {
        assert_eq!(positive_or_none("a", None), Ok(None));
        assert_eq!(positive_or_none("a", Some(2.0)), Ok(Some(2.0)));
        let e = positive_or_none("a", Some(0.0)).unwrap_err();
        assert_eq!(e.to_string(), "a: must be finite and > 0 (got 0)");
        assert_eq!(point("p", [1.0, 2.0]), Ok([1.0, 2.0]));
        let e = point(format_args!("goals[{}].at_m", 3), [1.0, f64::NEG_INFINITY]).unwrap_err();
        assert_eq!(e.to_string(), "goals[3].at_m[1]: must be finite (got -inf)");
        let pts = [[0.0, 0.0], [1.0, 0.0]];
        assert_eq!(points("q", &pts, 2), Ok(&pts[..]));
        let e = points("q", &pts, 3).unwrap_err();
        assert_eq!(e.to_string(), "q: needs at least 3 points (got 2)");
        let e = points("q", &[[0.0, 0.0], [f64::NAN, 0.0]], 2).unwrap_err();
        assert_eq!(e.to_string(), "q[1][0]: must be finite (got NaN)");
    }

    #[test]
    fn hints_and_the_control_error() {
        let e = non_negative("t", -1.0)
            .unwrap_err()
            .with_hint("0 switches it off");
        assert_eq!(
            e.reason(),
            "must be finite and >= 0 (got -1); 0 switches it off"
        );
        assert_eq!(
            ControlError::from(e.clone()),
            ControlError::field("t", "must be finite and >= 0 (got -1); 0 switches it off")
        );
        assert_eq!(ControlError::from(e.clone()).to_string(), e.to_string());
        let (field, reason) = Invalid::new("x", "must be odd").into_parts();
        assert_eq!((field.as_str(), reason.as_str()), ("x", "must be odd"));
    }
}
