//! The one writer of rule text, for the formats that spell rules as words: `.fll` and `.fcl`
//! (all three dialects). A [`RuleSyntax`] is a format's spelling (keywords and their case, the
//! precedence of `and` over `or`, how NOT and hedges are written, the weight keyword);
//! [`rule_text`] walks a rule's antecedent tree into infix text in it and appends the
//! conclusions and the weight.
//!
//! MATLAB's `.fis` writes rules as index rows (`1 -2, 1 (0.5) : 1`), not as words: they hold
//! only an AND or an OR chain of one clause per input, so `fis` has its own writer for them.

// File writing is not a hot path; the error carries owned text for its message.
#![allow(clippy::result_large_err)]

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

use super::{Expr, FormatError, num, tree};
use crate::operators::Hedge;
use crate::real::Real;
use crate::rule::Rule;
use crate::system::Definition;

/// How a format writes NOT and hedges.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Modifiers {
    /// fuzzylite's rule text: NOT and the hedges are words between `is` and the term
    /// (`a is not very near`; `any` innermost and without a term), on a proposition only;
    /// the engine's cube ([`Hedge::Extremely`]) has no word.
    Fuzzylite,
    /// IEC 61131-7: no hedges (`no_hedges` says so); NOT on a proposition is `a IS NOT near`,
    /// on anything else `NOT (...)`.
    NotOnly {
        /// Why a hedge is refused.
        no_hedges: &'static str,
    },
}

/// A format's spelling of rules.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RuleSyntax {
    /// The format the errors name (`"fll"`, `"fcl"`).
    pub format: &'static str,
    /// `if`, `then`, `is`, `not`, `and`, `or` and `with` in the format's case.
    pub if_: &'static str,
    pub then: &'static str,
    pub is: &'static str,
    pub not: &'static str,
    pub and: &'static str,
    pub or: &'static str,
    pub with: &'static str,
    /// What separates two conclusions (`" and "`, IEC's `", "`).
    pub also: &'static str,
    /// `and` binds tighter than `or` (fuzzylite), so `a and b or c` needs no parentheses;
    /// otherwise (IEC 61131-7 gives the two no precedence) an operand that is a connective
    /// other than its parent's, and every right operand that is a connective, is
    /// parenthesised.
    pub and_first: bool,
    /// How NOT and hedges are written.
    pub modifiers: Modifiers,
    /// Why a conclusion with hedges cannot be written.
    pub consequent_hedges: &'static str,
}

/// fuzzylite's `.fll`.
pub(crate) const FLL: RuleSyntax = RuleSyntax {
    format: "fll",
    if_: "if",
    then: "then",
    is: "is",
    not: "not",
    and: "and",
    or: "or",
    with: "with",
    also: " and ",
    and_first: true,
    modifiers: Modifiers::Fuzzylite,
    consequent_hedges: "fuzzylite applies consequent hedges to the activation degree, the engine to the term's membership",
};

/// IEC 61131-7 `.fcl` (the standard and jFuzzyLogic dialects).
pub(crate) const FCL_IEC: RuleSyntax = RuleSyntax {
    format: "fcl",
    if_: "IF",
    then: "THEN",
    is: "IS",
    not: "NOT",
    and: "AND",
    or: "OR",
    with: "WITH",
    also: ", ",
    and_first: false,
    modifiers: Modifiers::NotOnly {
        no_hedges: "FCL has no hedges",
    },
    consequent_hedges: "FCL conclusions name a term",
};

/// `.fcl` in fuzzylite's dialect: fuzzylite's own rule text (as in `.fll`).
pub(crate) const FCL_FUZZYLITE: RuleSyntax = RuleSyntax {
    format: "fcl",
    consequent_hedges: "FCL conclusions name a term",
    ..FLL
};

impl RuleSyntax {
    fn unsupported(&self, construct: String, reason: &str) -> FormatError {
        FormatError::unsupported(self.format, 0, 0, construct, reason)
    }
}

/// `if <antecedent> then <conclusions>[ with <weight>]` of rule `r` (0-based) in `syntax`.
///
/// # Errors
/// An unsupported error naming the rule: an antecedent of more than
/// [`MAX_TREE_NODES`](super::MAX_TREE_NODES) nodes, a NOT or hedge the format cannot write
/// there, a hedge it does not have, or a conclusion with hedges.
pub(crate) fn rule_text<T: Real>(
    syntax: &RuleSyntax,
    def: &Definition<'_, T>,
    r: usize,
    rule: &Rule<'_, T>,
) -> Result<String, FormatError> {
    use core::fmt::Write;
    let e = tree(&rule.antecedent).ok_or_else(|| {
        syntax.unsupported(
            format!("rule {}", r + 1),
            "an antecedent of more than 1024 nodes (or a malformed one)",
        )
    })?;
    let (antecedent, _) = infix(syntax, &e, def, r)?;
    let mut line = format!("{} {antecedent} {} ", syntax.if_, syntax.then);
    for (k, c) in rule.consequents.iter().enumerate() {
        if !c.hedges.is_empty() {
            return Err(syntax.unsupported(
                format!("rule {}: consequent hedges", r + 1),
                syntax.consequent_hedges,
            ));
        }
        let o = &def.outputs[c.output as usize];
        if k > 0 {
            line.push_str(syntax.also);
        }
        let _ = write!(
            line,
            "{} {} {}",
            o.name, syntax.is, o.terms[c.term as usize].name
        );
    }
    if rule.weight != T::ONE {
        let _ = write!(line, " {} {}", syntax.with, num(rule.weight, "inf", "nan"));
    }
    Ok(line)
}

/// A connective of the antecedent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Connective {
    And,
    Or,
}

/// The infix text of `e` and its connective (`None` for a proposition, a NOT or a hedge:
/// nothing that needs parentheses as an operand).
fn infix<T: Real>(
    syntax: &RuleSyntax,
    e: &Expr,
    def: &Definition<'_, T>,
    r: usize,
) -> Result<(String, Option<Connective>), FormatError> {
    let (op, word, a, b) = match e {
        Expr::And(a, b) => (Connective::And, syntax.and, a, b),
        Expr::Or(a, b) => (Connective::Or, syntax.or, a, b),
        _ => return Ok((modified(syntax, e, def, r)?, None)),
    };
    let (sa, ca) = infix(syntax, a, def, r)?;
    let (sb, cb) = infix(syntax, b, def, r)?;
    let binds_tighter =
        |inner: Connective| syntax.and_first && inner == Connective::And && op == Connective::Or;
    // The left operand is read first: the same connective groups to the left without
    // parentheses; the right operand needs them unless it binds tighter.
    let left = match ca {
        Some(c) if c != op && !binds_tighter(c) => format!("({sa})"),
        _ => sa,
    };
    let right = match cb {
        Some(c) if !binds_tighter(c) => format!("({sb})"),
        _ => sb,
    };
    Ok((format!("{left} {word} {right}"), Some(op)))
}

/// A proposition under its NOTs and hedges.
fn modified<T: Real>(
    syntax: &RuleSyntax,
    e: &Expr,
    def: &Definition<'_, T>,
    r: usize,
) -> Result<String, FormatError> {
    match syntax.modifiers {
        Modifiers::NotOnly { no_hedges } => match e {
            Expr::Is { input, term } => {
                let v = &def.inputs[*input as usize];
                Ok(format!(
                    "{} {} {}",
                    v.name, syntax.is, v.terms[*term as usize].name
                ))
            }
            Expr::Not(inner) => {
                if let Expr::Is { input, term } = **inner {
                    let v = &def.inputs[input as usize];
                    Ok(format!(
                        "{} {} {} {}",
                        v.name, syntax.is, syntax.not, v.terms[term as usize].name
                    ))
                } else {
                    let (s, _) = infix(syntax, inner, def, r)?;
                    Ok(format!("{} ({s})", syntax.not))
                }
            }
            Expr::Hedge(..) => Err(syntax.unsupported(format!("rule {}: hedge", r + 1), no_hedges)),
            Expr::And(..) | Expr::Or(..) => Ok(infix(syntax, e, def, r)?.0),
        },
        Modifiers::Fuzzylite => fuzzylite_words(syntax, e, def, r),
    }
}

/// fuzzylite's `a is <words> near`: the NOTs and hedges down to the proposition, outermost
/// first.
fn fuzzylite_words<T: Real>(
    syntax: &RuleSyntax,
    e: &Expr,
    def: &Definition<'_, T>,
    r: usize,
) -> Result<String, FormatError> {
    let mut words: Vec<&str> = Vec::new();
    let mut cur = e;
    loop {
        match cur {
            Expr::Not(inner) => {
                words.push(syntax.not);
                cur = inner;
            }
            Expr::Hedge(h, inner) => {
                words.push(match h {
                    Hedge::Not => syntax.not,
                    Hedge::Very => "very",
                    Hedge::Somewhat => "somewhat",
                    Hedge::Intensify => "extremely",
                    Hedge::Seldom => "seldom",
                    Hedge::Any => "any",
                    Hedge::Extremely => {
                        return Err(syntax.unsupported(
                            format!("rule {}: hedge Extremely (cube)", r + 1),
                            "fuzzylite's `extremely` is contrast intensification (the engine's Intensify); it has no cube",
                        ));
                    }
                });
                cur = inner;
            }
            Expr::Is { input, term } => {
                let v = &def.inputs[*input as usize];
                if let Some(pos) = words.iter().position(|w| *w == "any") {
                    if pos + 1 != words.len() {
                        return Err(syntax.unsupported(
                            format!("rule {}", r + 1),
                            "`any` must be the innermost hedge in fuzzylite's rule text",
                        ));
                    }
                    // `any` stands for the term: fuzzylite's `a is any`.
                    return Ok(format!("{} {} {}", v.name, syntax.is, words.join(" ")));
                }
                let mut s = format!("{} {} ", v.name, syntax.is);
                for w in &words {
                    s.push_str(w);
                    s.push(' ');
                }
                s.push_str(&v.terms[*term as usize].name);
                return Ok(s);
            }
            Expr::And(..) | Expr::Or(..) => {
                return Err(syntax.unsupported(
                    format!("rule {}", r + 1),
                    "fuzzylite's rule text (FLL, and FCL in its fuzzylite dialect) has no NOT or hedge over a parenthesised expression",
                ));
            }
        }
    }
}
