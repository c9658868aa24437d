//! [`FuzzyError`]: every way a definition or an evaluation can fail.
//!
//! The error is a plain `Copy` value with no heap data, so firmware can return it from an
//! interrupt handler. Names of variables and terms are carried in a fixed [`Name`] buffer
//! (truncated to [`Name::CAPACITY`] bytes, marked with `~`).

use core::fmt;

/// A short, inline copy of a variable, term or rule name, for error messages.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Name {
    len: u8,
    truncated: bool,
    bytes: [u8; Name::CAPACITY],
}

impl Name {
    /// How many bytes of a name are kept.
    pub const CAPACITY: usize = 40;

    /// Copies (a prefix of) `s`.
    ///
    /// ```
    /// use braitenberg_fuzzy::Name;
    /// assert_eq!(Name::new("front_left").as_str(), "front_left");
    /// ```
    pub fn new(s: &str) -> Self {
        let mut end = s.len().min(Self::CAPACITY);
        while !s.is_char_boundary(end) {
            end -= 1;
        }
        let mut bytes = [0u8; Self::CAPACITY];
        bytes[..end].copy_from_slice(&s.as_bytes()[..end]);
        Self {
            len: end as u8,
            truncated: end < s.len(),
            bytes,
        }
    }

    /// The kept text.
    pub fn as_str(&self) -> &str {
        // The bytes were copied from a `&str` up to a char boundary.
        core::str::from_utf8(&self.bytes[..self.len as usize]).unwrap_or("?")
    }
}

impl fmt::Debug for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self.as_str(), f)
    }
}

impl fmt::Display for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())?;
        if self.truncated {
            f.write_str("~")?;
        }
        Ok(())
    }
}

impl From<&str> for Name {
    fn from(s: &str) -> Self {
        Self::new(s)
    }
}

/// Everything that can go wrong when defining or evaluating a fuzzy system.
///
/// Every variant says *what* is wrong and *where*; its `Display` adds *how to fix it*.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum FuzzyError {
    /// A universe of discourse is empty, reversed or not finite.
    InvalidUniverse {
        /// The variable.
        variable: Name,
        /// Lower bound given.
        min: f64,
        /// Upper bound given.
        max: f64,
    },
    /// A membership function's parameters are out of order, non-positive or not finite.
    InvalidMembership {
        /// The variable the term belongs to (empty for a free-standing term).
        variable: Name,
        /// The term.
        term: Name,
        /// What is wrong, e.g. `"needs left <= peak <= right"`.
        reason: &'static str,
    },
    /// A variable has no terms, or an output mixes term kinds that cannot be defuzzified together.
    InvalidVariable {
        /// The variable.
        variable: Name,
        /// What is wrong.
        reason: &'static str,
    },
    /// A variable or term name that rule text could not refer to.
    InvalidName {
        /// The name.
        name: Name,
    },
    /// Two variables, or two terms of one variable, share a name.
    DuplicateName {
        /// The repeated name.
        name: Name,
    },
    /// A rule refers to a variable or term that does not exist, or is malformed.
    InvalidRule {
        /// Index of the rule (0-based).
        rule: usize,
        /// What is wrong.
        reason: &'static str,
    },
    /// A rule weight outside `[0, 1]` or NaN.
    InvalidWeight {
        /// Index of the rule (0-based).
        rule: usize,
        /// The weight given.
        weight: f64,
    },
    /// A setting that does not fit the system (e.g. a Sugeno defuzzifier on a Mamdani output).
    InvalidConfiguration {
        /// What is wrong.
        reason: &'static str,
    },
    /// A definition exceeds a fixed capacity of the engine.
    CapacityExceeded {
        /// What overflowed, e.g. `"terms per variable"`.
        what: &'static str,
        /// The limit.
        limit: usize,
    },
    /// An input value is NaN or infinite.
    InputNotFinite {
        /// The input variable.
        variable: Name,
    },
    /// An input value lies outside its universe and the variable's policy is
    /// [`OutOfRange::Reject`](crate::OutOfRange::Reject).
    InputOutOfRange {
        /// The input variable.
        variable: Name,
        /// The value given.
        value: f64,
        /// Lower bound of the universe.
        min: f64,
        /// Upper bound of the universe.
        max: f64,
    },
    /// An output came out NaN or infinite from finite inputs: an input far outside its
    /// universe under [`OutOfRange::Allow`](crate::OutOfRange::Allow), or a Sugeno consequent
    /// that overflows. Refused rather than passed on.
    OutputNotFinite {
        /// The output variable.
        output: Name,
    },
    /// No rule fired for an output whose policy is
    /// [`NoRuleFired::Error`](crate::NoRuleFired::Error).
    NoRuleFired {
        /// The output variable.
        output: Name,
    },
    /// The slices passed to an evaluation have the wrong length.
    WrongLength {
        /// `"inputs"` or `"outputs"`.
        what: &'static str,
        /// The length the system needs.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// The scratch space is smaller than the system needs.
    ScratchTooSmall {
        /// Which buffer.
        what: &'static str,
        /// How many slots it needs.
        needed: usize,
        /// How many it has.
        available: usize,
    },
    /// A name given to a lookup does not exist.
    UnknownName {
        /// What kind of thing was looked up (`"variable"`, `"term"`).
        kind: &'static str,
        /// The name.
        name: Name,
    },
    /// Rule text could not be parsed.
    Parse {
        /// 1-based column of the offending token in the rule text.
        column: usize,
        /// What the parser expected there.
        expected: &'static str,
        /// What it found.
        found: Name,
    },
}

impl fmt::Display for FuzzyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidUniverse { variable, min, max } => write!(
                f,
                "variable `{variable}`: invalid universe [{min}, {max}]; give finite bounds with min < max"
            ),
            Self::InvalidMembership {
                variable,
                term,
                reason,
            } => {
                if variable.as_str().is_empty() {
                    write!(f, "term `{term}`: invalid membership function: {reason}")
                } else {
                    write!(
                        f,
                        "variable `{variable}`, term `{term}`: invalid membership function: {reason}"
                    )
                }
            }
            Self::InvalidVariable { variable, reason } => {
                write!(f, "variable `{variable}`: {reason}")
            }
            Self::InvalidName { name } => write!(
                f,
                "name `{name}` cannot be used in rule text; start with a letter or `_`, use only letters, digits, `_`, `-` and `.`, and avoid the keywords if, then, is, and, or, not, with"
            ),
            Self::DuplicateName { name } => {
                write!(
                    f,
                    "name `{name}` is used twice; give each variable (and each term of a variable) its own name"
                )
            }
            Self::InvalidRule { rule, reason } => write!(f, "rule {}: {reason}", rule + 1),
            Self::InvalidWeight { rule, weight } => write!(
                f,
                "rule {}: weight {weight} is outside [0, 1]; use a weight between 0 and 1",
                rule + 1
            ),
            Self::InvalidConfiguration { reason } => write!(f, "invalid configuration: {reason}"),
            Self::CapacityExceeded { what, limit } => {
                write!(f, "too many {what}: the engine supports at most {limit}")
            }
            Self::InputNotFinite { variable } => write!(
                f,
                "input `{variable}` is NaN or infinite; pass a finite number"
            ),
            Self::InputOutOfRange {
                variable,
                value,
                min,
                max,
            } => write!(
                f,
                "input `{variable}` = {value} is outside its universe [{min}, {max}]; pass a value inside it or set the variable's out-of-range policy to Clamp"
            ),
            Self::OutputNotFinite { output } => write!(
                f,
                "output `{output}` came out NaN or infinite (an input far outside its universe with the out-of-range policy Allow, or a Sugeno consequent that overflows); keep the inputs in range or set their out-of-range policy to Clamp or Reject"
            ),
            Self::NoRuleFired { output } => write!(
                f,
                "no rule fired for output `{output}`; add rules that cover this input, or set its no-rule policy to a default value or to hold the previous output"
            ),
            Self::WrongLength {
                what,
                expected,
                found,
            } => write!(f, "{what}: expected {expected} values, got {found}"),
            Self::ScratchTooSmall {
                what,
                needed,
                available,
            } => write!(
                f,
                "scratch buffer `{what}` holds {available} slots but the system needs {needed}; size the scratch with the system's requirements"
            ),
            Self::UnknownName { kind, name } => write!(f, "unknown {kind} `{name}`"),
            Self::Parse {
                column,
                expected,
                found,
            } => {
                if found.as_str().is_empty() {
                    write!(
                        f,
                        "rule text, column {column}: expected {expected}, found the end of the rule"
                    )
                } else {
                    write!(
                        f,
                        "rule text, column {column}: expected {expected}, found `{found}`"
                    )
                }
            }
        }
    }
}

impl core::error::Error for FuzzyError {}

#[cfg(test)]
mod tests {
    extern crate alloc;
    use super::*;
    use alloc::string::ToString;

    #[test]
    fn names_truncate_on_char_boundaries() {
        let long = "ü".repeat(30);
        let n = Name::new(&long);
        assert_eq!(n.as_str().len(), 40);
        assert!(n.to_string().ends_with('~'));
    }

    #[test]
    fn messages_say_what_where_and_how() {
        let e = FuzzyError::InputOutOfRange {
            variable: "front_left".into(),
            value: 12.0,
            min: 0.0,
            max: 10.0,
        };
        let s = e.to_string();
        assert!(
            s.contains("front_left") && s.contains("12") && s.contains("Clamp"),
            "{s}"
        );
        let p = FuzzyError::Parse {
            column: 7,
            expected: "`is`",
            found: "near".into(),
        };
        assert_eq!(
            p.to_string(),
            "rule text, column 7: expected `is`, found `near`"
        );
    }
}
