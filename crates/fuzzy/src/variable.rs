//! Linguistic variables: a universe of discourse and named terms.

use crate::Real;
use crate::defuzz::Defuzzifier;
use crate::error::{FuzzyError, Name};
use crate::membership::MembershipFunction;
use crate::seq::{Seq, Text};

/// The range `[min, max]` a variable's values live in.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(
        bound(
            deserialize = "T: serde::Deserialize<'de>",
            serialize = "T: serde::Serialize"
        ),
        deny_unknown_fields
    )
)]
pub struct Universe<T> {
    /// Lower bound.
    pub min: T,
    /// Upper bound.
    pub max: T,
}

impl<T: Real> Universe<T> {
    /// A universe; checked when the system is built (`min < max`, both finite).
    pub const fn new(min: T, max: T) -> Self {
        Self { min, max }
    }

    /// `max - min`.
    pub fn width(&self) -> T {
        self.max - self.min
    }

    /// `true` if `x` lies in `[min, max]`.
    pub fn contains(&self, x: T) -> bool {
        self.min <= x && x <= self.max
    }

    pub(crate) fn check(&self, variable: &str) -> Result<(), FuzzyError> {
        if self.min.is_finite() && self.max.is_finite() && self.min < self.max {
            Ok(())
        } else {
            Err(FuzzyError::InvalidUniverse {
                variable: Name::new(variable),
                min: self.min.to_f64(),
                max: self.max.to_f64(),
            })
        }
    }
}

/// A named fuzzy set of a variable.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        deserialize = "T: serde::Deserialize<'de>",
        serialize = "T: serde::Serialize"
    ))
)]
pub struct Term<'a, T> {
    /// The term's name, e.g. `"near"`.
    pub name: Text<'a>,
    /// Its membership function.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub membership: MembershipFunction<'a, T>,
}

impl<'a, T: Real> Term<'a, T> {
    /// A term from borrowed parts, unchecked (a `const fn`, for `static` definitions; the
    /// system checks it when built).
    pub const fn borrowed(name: &'a str, membership: MembershipFunction<'a, T>) -> Self {
        Self {
            name: Text::borrowed(name),
            membership,
        }
    }

    /// A checked term.
    ///
    /// # Errors
    /// [`FuzzyError::InvalidMembership`] naming the term when the parameters are wrong.
    ///
    /// ```
    /// use braitenberg_fuzzy::{Term, MembershipFunction as Mf};
    /// let bad = Term::new("near", Mf::Triangle { left: 2.0, peak: 1.0, right: 3.0 });
    /// assert!(bad.unwrap_err().to_string().contains("near"));
    /// ```
    pub fn new(
        name: impl Into<Text<'a>>,
        membership: MembershipFunction<'a, T>,
    ) -> Result<Self, FuzzyError> {
        let term = Self {
            name: name.into(),
            membership,
        };
        term.check("")?;
        Ok(term)
    }

    pub(crate) fn check(&self, variable: &str) -> Result<(), FuzzyError> {
        self.membership
            .check()
            .map_err(|reason| FuzzyError::InvalidMembership {
                variable: Name::new(variable),
                term: Name::new(&self.name),
                reason,
            })
    }

    /// The degree of membership of `x`.
    pub fn degree(&self, x: T) -> T {
        self.membership.degree(x)
    }
}

/// What to do with an input value outside its universe.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum OutOfRange {
    /// Move it to the nearest bound (a sonar that reads beyond its range reads its range).
    #[default]
    Clamp,
    /// Refuse it with [`FuzzyError::InputOutOfRange`].
    Reject,
    /// Use it as it is (MATLAB's and fuzzylite's behaviour).
    Allow,
}

/// What an output becomes when no rule fires for it.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        deserialize = "T: serde::Deserialize<'de>",
        serialize = "T: serde::Serialize"
    ))
)]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum NoRuleFired<T> {
    /// This value.
    Default(T),
    /// The output of the previous evaluation (this value before the first).
    HoldPrevious(T),
    /// [`FuzzyError::NoRuleFired`].
    Error,
}

// Derived `Default` would require `T: Default`, which serde's `default` then demands of `T`.
#[allow(clippy::derivable_impls)]
impl<T> Default for NoRuleFired<T> {
    fn default() -> Self {
        Self::Error
    }
}

/// An input variable.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(
        bound(
            deserialize = "T: serde::Deserialize<'de>",
            serialize = "T: serde::Serialize"
        ),
        deny_unknown_fields
    )
)]
pub struct InputVariable<'a, T> {
    /// Name, e.g. `"front_left"`.
    pub name: Text<'a>,
    /// Universe of discourse.
    pub universe: Universe<T>,
    /// Terms.
    pub terms: Seq<'a, Term<'a, T>>,
    /// Policy for values outside the universe (NaN is always an error).
    #[cfg_attr(feature = "serde", serde(default))]
    pub out_of_range: OutOfRange,
}

impl<'a, T: Real> InputVariable<'a, T> {
    /// An input from borrowed parts (a `const fn`; clamps out-of-range values).
    pub const fn borrowed(name: &'a str, universe: Universe<T>, terms: &'a [Term<'a, T>]) -> Self {
        Self {
            name: Text::borrowed(name),
            universe,
            terms: Seq::borrowed(terms),
            out_of_range: OutOfRange::Clamp,
        }
    }

    /// The same variable with another out-of-range policy.
    pub fn with_out_of_range(mut self, policy: OutOfRange) -> Self {
        self.out_of_range = policy;
        self
    }

    /// The index of the term called `name`.
    pub fn term_index(&self, name: &str) -> Option<usize> {
        self.terms.iter().position(|t| &*t.name == name)
    }
}

/// An output variable.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(
        bound(
            deserialize = "T: serde::Deserialize<'de>",
            serialize = "T: serde::Serialize"
        ),
        deny_unknown_fields
    )
)]
pub struct OutputVariable<'a, T> {
    /// Name, e.g. `"steer"`.
    pub name: Text<'a>,
    /// Universe of discourse (the defuzzified value lies in it).
    pub universe: Universe<T>,
    /// Terms (membership functions for Mamdani, `Constant`/`Linear` for Sugeno).
    pub terms: Seq<'a, Term<'a, T>>,
    /// How the aggregated set becomes a number.
    #[cfg_attr(feature = "serde", serde(default))]
    pub defuzzifier: Defuzzifier,
    /// What the output becomes when no rule fires.
    #[cfg_attr(feature = "serde", serde(default))]
    pub no_rule_fired: NoRuleFired<T>,
    /// Limit a Sugeno output to the universe (Mamdani outputs always lie in it).
    #[cfg_attr(feature = "serde", serde(default))]
    pub clamp_to_universe: bool,
}

impl<'a, T: Real> OutputVariable<'a, T> {
    /// An output from borrowed parts (a `const fn`): centroid, error when no rule fires.
    pub const fn borrowed(name: &'a str, universe: Universe<T>, terms: &'a [Term<'a, T>]) -> Self {
        Self {
            name: Text::borrowed(name),
            universe,
            terms: Seq::borrowed(terms),
            defuzzifier: Defuzzifier::Centroid,
            no_rule_fired: NoRuleFired::Error,
            clamp_to_universe: false,
        }
    }

    /// The same output with another defuzzifier.
    pub const fn with_defuzzifier(mut self, defuzzifier: Defuzzifier) -> Self {
        self.defuzzifier = defuzzifier;
        self
    }

    /// The same output with another no-rule policy.
    pub const fn with_no_rule_fired(mut self, policy: NoRuleFired<T>) -> Self {
        self.no_rule_fired = policy;
        self
    }

    /// The index of the term called `name`.
    pub fn term_index(&self, name: &str) -> Option<usize> {
        self.terms.iter().position(|t| &*t.name == name)
    }
}
