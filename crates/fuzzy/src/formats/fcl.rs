//! IEC 61131-7 Fuzzy Control Language (FCL).
//!
//! ```text
//! FUNCTION_BLOCK tipper
//! VAR_INPUT
//!     service : REAL;
//! END_VAR
//! VAR_OUTPUT
//!     tip : REAL;
//! END_VAR
//! FUZZIFY service
//!     TERM poor := (0, 1) (4, 0);
//!     TERM good := (1, 0) (4, 1) (6, 1) (9, 0);
//! END_FUZZIFY
//! DEFUZZIFY tip
//!     TERM cheap := 5;
//!     TERM generous := 25;
//!     METHOD : COGS;
//!     DEFAULT := 0;
//!     RANGE := (0 .. 30);
//! END_DEFUZZIFY
//! RULEBLOCK rules
//!     AND : MIN;
//!     ACCU : MAX;
//!     RULE 1 : IF service IS poor THEN tip IS cheap;
//!     RULE 2 : IF service IS NOT poor THEN tip IS generous WITH 0.5;
//! END_RULEBLOCK
//! END_FUNCTION_BLOCK
//! ```
//!
//! # Mapping
//! | FCL | engine | notes |
//! |---|---|---|
//! | `TERM t := (x1, y1) (x2, y2) ..;` | `PiecewiseLinear` | flat beyond the first and last point, as IEC 61131-7 says |
//! | `TERM t := 3.0;` | `Singleton` | two singletons of one output at the same value: error (IEC accumulates per term, the engine per position) |
//! | (written) `Triangle`, `Trapezoid`, `Rectangle`, `Ramp` | their point lists | read back as `PiecewiseLinear` (the same function; interpolation may round differently, by an ulp); curved shapes and Sugeno terms: write error |
//! | `RANGE := (a .. b);` | the universe | in `DEFUZZIFY` (IEC) and `FUZZIFY` (jFuzzyLogic); absent: the extent of the terms' points |
//! | `METHOD : COG` / `COGS` | `Centroid` | `COG` needs non-singleton terms and `COGS` singletons (else error) |
//! | `METHOD : COA`, `LM`, `RM` | `Bisector`, `SmallestOfMaximum`, `LargestOfMaximum` | `MOM` and others: error |
//! | `DEFAULT := v` / `NC` | `NoRuleFired::Default(v)` / `HoldPrevious(0)` | `NC` keeps the last value; before the first it is 0, the IEC 61131-3 initial value of a REAL; a missing `DEFAULT`: error |
//! | `AND : MIN`/`PROD`/`BDIF` | `TNorm::Minimum`/`AlgebraicProduct`/`BoundedDifference` | |
//! | `OR : MAX`/`ASUM`/`BSUM` | `SNorm::Maximum`/`AlgebraicSum`/`BoundedSum` | only one of `AND`/`OR` given: the other is its De Morgan dual |
//! | `ACT : MIN`/`PROD` | implication | |
//! | `ACCU : MAX`/`BSUM` | aggregation | `NSUM`: error |
//! | `IF a IS t AND b IS NOT u ...` | antecedent | `NOT (..)` allowed; `AND` and `OR` mixed without parentheses: error (IEC gives no precedence) |
//! | `THEN y IS t, z IS u WITH w` | consequents, weight | |
//! | inputs | `OutOfRange::Allow` | IEC evaluates the terms at the given value |
//! | `OPTION`, `VAR`, hedges, jFuzzyLogic shapes (`trian`, `gauss`, ...) | — | error naming the construct |
//!
//! Writing also refuses a `Clamp` input unless clamping cannot change any degree (every term
//! flat beyond the universe), a `Reject` input, `NoRuleFired::Error`, `HoldPrevious` with a
//! value other than 0, Sugeno outputs and hedges.

// File parsing is not a hot path; the error carries owned text for its message.
#![allow(clippy::result_large_err)]

use alloc::string::String;
use alloc::vec::Vec;
use alloc::{format, vec};

use super::{Expr, FormatError, MAX_ITEMS, check_text, excerpt, num, tree, validate, without_bom};
use crate::defuzz::Defuzzifier;
use crate::membership::MembershipFunction as Mf;
use crate::operators::{SNorm, TNorm};
use crate::real::Real;
use crate::rule::{Consequent, Node, Rule};
use crate::seq::{Seq, Text};
use crate::system::{DEFAULT_RESOLUTION, Definition, Operators};
use crate::variable::{InputVariable, NoRuleFired, OutOfRange, OutputVariable, Term, Universe};

const F: &str = "fcl";

#[derive(Clone, Copy, PartialEq, Debug)]
enum Tok<'s> {
    Ident(&'s str),
    Num(f64),
    Sym(&'static str),
    End,
}

#[derive(Clone, Copy)]
struct T<'s> {
    tok: Tok<'s>,
    line: usize,
    col: usize,
    text: &'s str,
}

fn lex(text: &str) -> Result<Vec<T<'_>>, FormatError> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let (mut i, mut line, mut ls) = (0usize, 1usize, 0usize);
    // The column (in characters, from 1) of byte `i` on the line starting at byte `ls`,
    // counted on from the last position asked for on that line: linear in the line's length
    // (recounting from the line start for every token was quadratic on long lines).
    let mut cursor = (usize::MAX, 0usize, 1usize); // (line start, byte, its column)
    let mut colof = |i: usize, ls: usize| -> usize {
        if cursor.0 != ls || i < cursor.1 {
            cursor = (ls, ls, 1);
        }
        cursor.2 += text[cursor.1..i].chars().count();
        cursor.1 = i;
        cursor.2
    };
    while i < b.len() {
        let c = b[i];
        if c == b'\n' {
            line += 1;
            i += 1;
            ls = i;
            continue;
        }
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        if c == b'(' && b.get(i + 1) == Some(&b'*') {
            let (sl, sc) = (line, colof(i, ls));
            i += 2;
            loop {
                if i + 1 >= b.len() {
                    return Err(FormatError::syntax(
                        F,
                        sl,
                        sc,
                        "comment",
                        "`*)` closing this comment",
                        "",
                    ));
                }
                if b[i] == b'*' && b[i + 1] == b')' {
                    i += 2;
                    break;
                }
                if b[i] == b'\n' {
                    line += 1;
                    ls = i + 1;
                }
                i += 1;
            }
            continue;
        }
        if c == b'/' && b.get(i + 1) == Some(&b'/') {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
            continue;
        }
        let start = i;
        let column = colof(i, ls);
        if out.len() >= 8 * MAX_ITEMS {
            return Err(FormatError::unsupported(
                F,
                line,
                column,
                "file",
                "too many tokens",
            ));
        }
        let tok = if c.is_ascii_alphabetic() || c == b'_' {
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            Tok::Ident(&text[start..i])
        } else if c.is_ascii_digit()
            || ((c == b'-' || c == b'+' || c == b'.')
                && b.get(i + 1).is_some_and(u8::is_ascii_digit))
        {
            i += 1;
            while i < b.len() {
                let d = b[i];
                if d.is_ascii_digit() || (d == b'.' && b.get(i + 1) != Some(&b'.')) {
                    i += 1;
                } else if (d == b'e' || d == b'E')
                    && (b.get(i + 1).is_some_and(u8::is_ascii_digit)
                        || (matches!(b.get(i + 1), Some(b'+' | b'-'))
                            && b.get(i + 2).is_some_and(u8::is_ascii_digit)))
                {
                    i += 2;
                } else {
                    break;
                }
            }
            let s = &text[start..i];
            match s.parse::<f64>() {
                Ok(v) if v.is_finite() => Tok::Num(v),
                _ => {
                    return Err(FormatError::syntax(
                        F,
                        line,
                        column,
                        "number",
                        "a finite number",
                        s,
                    ));
                }
            }
        } else {
            let two = text.get(i..i + 2).unwrap_or("");
            let sym = match two {
                ":=" => Some(":="),
                ".." => Some(".."),
                _ => None,
            };
            if let Some(s) = sym {
                i += 2;
                Tok::Sym(s)
            } else {
                let s = match c {
                    b':' => ":",
                    b';' => ";",
                    b'(' => "(",
                    b')' => ")",
                    b',' => ",",
                    _ => {
                        let ch = text[i..].chars().next().unwrap_or('?');
                        return Err(FormatError::syntax(
                            F,
                            line,
                            column,
                            "input",
                            "a name, a number or one of := : ; ( ) , ..",
                            ch.to_string_lossy(),
                        ));
                    }
                };
                i += 1;
                Tok::Sym(s)
            }
        };
        out.push(T {
            tok,
            line,
            col: column,
            text: &text[start..i],
        });
    }
    out.push(T {
        tok: Tok::End,
        line,
        col: colof(b.len(), ls),
        text: "",
    });
    Ok(out)
}

trait Lossy {
    fn to_string_lossy(self) -> String;
}
impl Lossy for char {
    fn to_string_lossy(self) -> String {
        let mut s = String::new();
        s.push(self);
        s
    }
}

struct P<'s> {
    toks: Vec<T<'s>>,
    pos: usize,
}

impl<'s> P<'s> {
    fn peek(&self) -> T<'s> {
        self.toks[self.pos.min(self.toks.len() - 1)]
    }
    fn bump(&mut self) -> T<'s> {
        let t = self.peek();
        if self.pos < self.toks.len() - 1 {
            self.pos += 1;
        }
        t
    }
    fn err(&self, construct: &str, expected: &str) -> FormatError {
        let t = self.peek();
        FormatError::syntax(F, t.line, t.col, construct, expected, excerpt(t.text))
    }
    fn unsup(&self, construct: &str, reason: &str) -> FormatError {
        let t = self.peek();
        FormatError::unsupported(F, t.line, t.col, construct, reason)
    }
    fn is_kw(&self, kw: &str) -> bool {
        matches!(self.peek().tok, Tok::Ident(w) if w.eq_ignore_ascii_case(kw))
    }
    fn kw(&mut self, kw: &str) -> bool {
        if self.is_kw(kw) {
            self.pos += 1;
            true
        } else {
            false
        }
    }
    fn expect_kw(&mut self, kw: &str, construct: &str) -> Result<(), FormatError> {
        if self.kw(kw) {
            Ok(())
        } else {
            Err(self.err(construct, &format!("`{kw}`")))
        }
    }
    fn sym(&mut self, s: &str) -> bool {
        if self.peek().tok
            == Tok::Sym(match s {
                ":=" => ":=",
                ".." => "..",
                ":" => ":",
                ";" => ";",
                "(" => "(",
                ")" => ")",
                _ => ",",
            })
        {
            self.pos += 1;
            true
        } else {
            false
        }
    }
    fn expect_sym(&mut self, s: &str, construct: &str) -> Result<(), FormatError> {
        if self.sym(s) {
            Ok(())
        } else {
            Err(self.err(construct, &format!("`{s}`")))
        }
    }
    fn ident(&mut self, construct: &str, expected: &str) -> Result<(&'s str, T<'s>), FormatError> {
        let t = self.peek();
        match t.tok {
            Tok::Ident(w) if !is_reserved(w) => {
                self.pos += 1;
                Ok((w, t))
            }
            _ => Err(self.err(construct, expected)),
        }
    }
    fn number(&mut self, construct: &str) -> Result<f64, FormatError> {
        match self.peek().tok {
            Tok::Num(v) => {
                self.pos += 1;
                Ok(v)
            }
            Tok::Ident(_) => {
                Err(self.unsup(construct, "variables in place of numbers are not supported"))
            }
            _ => Err(self.err(construct, "a number")),
        }
    }
}

fn is_reserved(w: &str) -> bool {
    [
        "IF",
        "THEN",
        "IS",
        "AND",
        "OR",
        "NOT",
        "WITH",
        "TERM",
        "END_FUZZIFY",
        "END_DEFUZZIFY",
        "END_RULEBLOCK",
        "END_VAR",
        "END_FUNCTION_BLOCK",
        "RULE",
        "METHOD",
        "DEFAULT",
        "RANGE",
        "ACCU",
        "ACT",
    ]
    .iter()
    .any(|k| k.eq_ignore_ascii_case(w))
}

/// A rule block's `AND`, `OR`, `ACT`, `ACCU` and its line.
type BlockOps = (
    Option<TNorm>,
    Option<SNorm>,
    Option<TNorm>,
    Option<SNorm>,
    usize,
);

struct RawVar<'s> {
    name: &'s str,
    terms: Vec<(String, Mf<'static, f64>)>,
    range: Option<(f64, f64, usize)>,
    method: Option<(&'s str, usize, usize)>,
    default: Option<NoRuleFired<f64>>,
    line: usize,
}

/// Reads an FCL file.
///
/// # Errors
/// A [`FormatError`] with the line and column of a syntax error, naming an unsupported
/// construct, or carrying the engine's error for an invalid system.
pub fn read(text: &str) -> Result<Definition<'static, f64>, FormatError> {
    read_as(text)
}

/// Reads an FCL file into a definition of any precision.
///
/// # Errors
/// As [`read`].
#[allow(clippy::too_many_lines)]
pub fn read_as<R: Real>(text: &str) -> Result<Definition<'static, R>, FormatError> {
    let text = without_bom(text);
    check_text(F, text)?;
    let mut p = P {
        toks: lex(text)?,
        pos: 0,
    };
    p.expect_kw("FUNCTION_BLOCK", "file")?;
    let (fb_name, _) = p.ident("FUNCTION_BLOCK", "a function block name")?;
    let mut in_names: Vec<(&str, usize)> = Vec::new();
    let mut out_names: Vec<(&str, usize)> = Vec::new();
    let mut fuzz: Vec<RawVar<'_>> = Vec::new();
    let mut defuzz: Vec<RawVar<'_>> = Vec::new();
    // (and, or, act, accu, line)
    let mut blocks: Vec<BlockOps> = Vec::new();
    let mut rule_toks: Vec<(usize, usize)> = Vec::new(); // token ranges of rules
    loop {
        let t = p.peek();
        if p.kw("END_FUNCTION_BLOCK") {
            break;
        }
        if p.kw("VAR_INPUT") || p.kw("VAR_OUTPUT") {
            let output = matches!(t.tok, Tok::Ident(w) if w.eq_ignore_ascii_case("VAR_OUTPUT"));
            while !p.kw("END_VAR") {
                let (name, nt) = p.ident("variable declaration", "a variable name or END_VAR")?;
                p.expect_sym(":", "variable declaration")?;
                if !p.kw("REAL") {
                    return Err(p.unsup("variable type", "only REAL variables"));
                }
                if p.peek().tok == Tok::Sym(":=") {
                    return Err(
                        p.unsup("initial value of a variable", "initial values are not used")
                    );
                }
                p.expect_sym(";", "variable declaration")?;
                let list = if output {
                    &mut out_names
                } else {
                    &mut in_names
                };
                if list.len() >= 255 {
                    return Err(p.unsup("variables", "at most 255 inputs and 255 outputs"));
                }
                list.push((name, nt.line));
            }
            continue;
        }
        if p.kw("FUZZIFY") || p.kw("DEFUZZIFY") {
            let output = matches!(t.tok, Tok::Ident(w) if w.eq_ignore_ascii_case("DEFUZZIFY"));
            let end = if output {
                "END_DEFUZZIFY"
            } else {
                "END_FUZZIFY"
            };
            let (name, _) = p.ident(
                if output { "DEFUZZIFY" } else { "FUZZIFY" },
                "a variable name",
            )?;
            let mut v = RawVar {
                name,
                terms: Vec::new(),
                range: None,
                method: None,
                default: None,
                line: t.line,
            };
            while !p.kw(end) {
                let kt = p.peek();
                if p.kw("TERM") {
                    let (tname, _) = p.ident("TERM", "a term name")?;
                    p.expect_sym(":=", "TERM")?;
                    let mf = if let Tok::Num(x) = p.peek().tok {
                        p.bump();
                        Mf::Singleton { value: x }
                    } else if p.peek().tok == Tok::Sym("(") {
                        let mut pts = Vec::new();
                        while p.sym("(") {
                            if pts.len() >= MAX_ITEMS {
                                return Err(p.unsup("TERM", "too many points"));
                            }
                            let x = p.number("point")?;
                            p.expect_sym(",", "point")?;
                            let y = p.number("point")?;
                            p.expect_sym(")", "point")?;
                            pts.push((x, y));
                        }
                        Mf::PiecewiseLinear {
                            points: Seq::Owned(pts),
                        }
                    } else if let Tok::Ident(w) = p.peek().tok {
                        return Err(p.unsup(
                            &format!("membership function `{w}` of term `{tname}`"),
                            "only point lists and singletons (IEC 61131-7)",
                        ));
                    } else {
                        return Err(p.err("TERM", "a number or a list of points"));
                    };
                    p.expect_sym(";", "TERM")?;
                    if v.terms.len() >= 255 {
                        return Err(p.unsup("terms", "at most 255 terms per variable"));
                    }
                    let term = Term {
                        name: Text::Owned(String::from(tname)),
                        membership: mf,
                    };
                    term.check(name).map_err(|e| {
                        FormatError::definition(
                            F,
                            kt.line,
                            format!("term `{tname}` of `{name}`"),
                            e,
                        )
                    })?;
                    v.terms.push((String::from(tname), term.membership));
                } else if p.kw("RANGE") {
                    p.expect_sym(":=", "RANGE")?;
                    p.expect_sym("(", "RANGE")?;
                    let a = p.number("RANGE")?;
                    p.expect_sym("..", "RANGE")?;
                    let b = p.number("RANGE")?;
                    p.expect_sym(")", "RANGE")?;
                    p.expect_sym(";", "RANGE")?;
                    if v.range.is_some() {
                        return Err(FormatError::syntax(
                            F,
                            kt.line,
                            kt.col,
                            name,
                            "one such line per block",
                            kt.text,
                        ));
                    }
                    v.range = Some((a, b, kt.line));
                } else if output && p.kw("METHOD") {
                    p.expect_sym(":", "METHOD")?;
                    let (m, mt) = p.ident("METHOD", "COG, COGS, COA, LM or RM")?;
                    p.expect_sym(";", "METHOD")?;
                    if v.method.is_some() {
                        return Err(FormatError::syntax(
                            F,
                            kt.line,
                            kt.col,
                            name,
                            "one such line per block",
                            kt.text,
                        ));
                    }
                    v.method = Some((m, mt.line, mt.col));
                } else if output && p.kw("DEFAULT") {
                    p.expect_sym(":=", "DEFAULT")?;
                    if v.default.is_some() {
                        return Err(FormatError::syntax(
                            F,
                            kt.line,
                            kt.col,
                            name,
                            "one DEFAULT line per block",
                            kt.text,
                        ));
                    }
                    if p.kw("NC") {
                        v.default = Some(NoRuleFired::HoldPrevious(0.0));
                    } else {
                        v.default = Some(NoRuleFired::Default(p.number("DEFAULT")?));
                    }
                    p.expect_sym(";", "DEFAULT")?;
                } else if output && p.is_kw("ACCU") {
                    let b = blocks_accu(&mut p)?;
                    blocks.push((None, None, None, Some(b), kt.line));
                } else {
                    let expected = if output {
                        "TERM, METHOD, DEFAULT, RANGE, ACCU or END_DEFUZZIFY"
                    } else {
                        "TERM, RANGE or END_FUZZIFY"
                    };
                    if let Tok::Ident(w) = kt.tok {
                        return Err(p.unsup(
                            &format!("`{w}` in {}", if output { "DEFUZZIFY" } else { "FUZZIFY" }),
                            &format!("expected {expected}"),
                        ));
                    }
                    return Err(p.err(if output { "DEFUZZIFY" } else { "FUZZIFY" }, expected));
                }
            }
            if output {
                defuzz.push(v);
            } else {
                fuzz.push(v);
            }
            continue;
        }
        if p.kw("RULEBLOCK") {
            let _ = p.ident("RULEBLOCK", "a rule block name")?;
            let (mut and, mut or, mut act, mut accu) = (None, None, None, None);
            while !p.kw("END_RULEBLOCK") {
                let kt = p.peek();
                if p.kw("AND") {
                    p.expect_sym(":", "AND")?;
                    let (m, _) = p.ident("AND", "MIN, PROD or BDIF")?;
                    and = Some(match m.to_ascii_uppercase().as_str() {
                        "MIN" => TNorm::Minimum,
                        "PROD" => TNorm::AlgebraicProduct,
                        "BDIF" => TNorm::BoundedDifference,
                        _ => {
                            return Err(FormatError::unsupported(
                                F,
                                kt.line,
                                kt.col,
                                format!("AND : {m}"),
                                "only MIN, PROD and BDIF",
                            ));
                        }
                    });
                    p.expect_sym(";", "AND")?;
                } else if p.kw("OR") {
                    p.expect_sym(":", "OR")?;
                    let (m, _) = p.ident("OR", "MAX, ASUM or BSUM")?;
                    or = Some(match m.to_ascii_uppercase().as_str() {
                        "MAX" => SNorm::Maximum,
                        "ASUM" => SNorm::AlgebraicSum,
                        "BSUM" => SNorm::BoundedSum,
                        _ => {
                            return Err(FormatError::unsupported(
                                F,
                                kt.line,
                                kt.col,
                                format!("OR : {m}"),
                                "only MAX, ASUM and BSUM",
                            ));
                        }
                    });
                    p.expect_sym(";", "OR")?;
                } else if p.kw("ACT") {
                    p.expect_sym(":", "ACT")?;
                    let (m, _) = p.ident("ACT", "MIN or PROD")?;
                    act = Some(match m.to_ascii_uppercase().as_str() {
                        "MIN" => TNorm::Minimum,
                        "PROD" => TNorm::AlgebraicProduct,
                        _ => {
                            return Err(FormatError::unsupported(
                                F,
                                kt.line,
                                kt.col,
                                format!("ACT : {m}"),
                                "only MIN and PROD",
                            ));
                        }
                    });
                    p.expect_sym(";", "ACT")?;
                } else if p.is_kw("ACCU") {
                    accu = Some(blocks_accu(&mut p)?);
                } else if p.kw("RULE") {
                    let start = p.pos;
                    let mut guard = 0usize;
                    while p.peek().tok != Tok::Sym(";") {
                        if p.peek().tok == Tok::End {
                            return Err(p.err("RULE", "`;` ending the rule"));
                        }
                        p.bump();
                        guard += 1;
                        if guard > 100_000 {
                            return Err(p.unsup("RULE", "too long"));
                        }
                    }
                    if rule_toks.len() >= MAX_ITEMS {
                        return Err(p.unsup("rules", "too many rules"));
                    }
                    rule_toks.push((start, p.pos));
                    p.bump();
                } else {
                    if let Tok::Ident(w) = kt.tok {
                        return Err(p.unsup(
                            &format!("`{w}` in RULEBLOCK"),
                            "expected AND, OR, ACT, ACCU, RULE or END_RULEBLOCK",
                        ));
                    }
                    return Err(p.err("RULEBLOCK", "AND, OR, ACT, ACCU, RULE or END_RULEBLOCK"));
                }
            }
            blocks.push((and, or, act, accu, t.line));
            continue;
        }
        if let Tok::Ident(w) = t.tok {
            return Err(p.unsup(&format!("`{w}`"), "expected VAR_INPUT, VAR_OUTPUT, FUZZIFY, DEFUZZIFY, RULEBLOCK or END_FUNCTION_BLOCK"));
        }
        return Err(p.err(
            "FUNCTION_BLOCK",
            "VAR_INPUT, VAR_OUTPUT, FUZZIFY, DEFUZZIFY, RULEBLOCK or END_FUNCTION_BLOCK",
        ));
    }
    if p.peek().tok != Tok::End {
        return Err(p.unsup("a second FUNCTION_BLOCK", "one function block per file"));
    }
    // Operators: merge the blocks.
    let (mut and, mut or, mut act, mut accu) = (None, None, None, None);
    for &(a, o, m, c, line) in &blocks {
        let clash = |what: &str| {
            FormatError::unsupported(F, line, 1, what, "rule blocks with different operators")
        };
        if let Some(a) = a {
            if and.is_some_and(|x| x != a) {
                return Err(clash("AND"));
            }
            and = Some(a);
        }
        if let Some(o) = o {
            if or.is_some_and(|x| x != o) {
                return Err(clash("OR"));
            }
            or = Some(o);
        }
        if let Some(m) = m {
            if act.is_some_and(|x| x != m) {
                return Err(clash("ACT"));
            }
            act = Some(m);
        }
        if let Some(c) = c {
            if accu.is_some_and(|x| x != c) {
                return Err(clash("ACCU"));
            }
            accu = Some(c);
        }
    }
    let dual_or = |t: TNorm| match t {
        TNorm::AlgebraicProduct => SNorm::AlgebraicSum,
        TNorm::BoundedDifference => SNorm::BoundedSum,
        _ => SNorm::Maximum,
    };
    let dual_and = |s: SNorm| match s {
        SNorm::AlgebraicSum => TNorm::AlgebraicProduct,
        SNorm::BoundedSum => TNorm::BoundedDifference,
        _ => TNorm::Minimum,
    };
    let conjunction = and.or(or.map(dual_and));
    let disjunction = or.or(and.map(dual_or));
    // Variables.
    let mut fuzz_left = fuzz;
    let mut inputs = Vec::new();
    for &(name, line) in &in_names {
        let v = var_of(&mut fuzz_left, name).ok_or_else(|| {
            FormatError::syntax(
                F,
                line,
                1,
                format!("input `{name}`"),
                "a FUZZIFY block for it",
                "",
            )
        })?;
        let universe = universe_of::<R>(&v)?;
        inputs.push(InputVariable {
            name: Text::Owned(String::from(name)),
            universe,
            terms: Seq::Owned(terms_of(v.terms)),
            out_of_range: OutOfRange::Allow,
        });
    }
    if let Some(v) = fuzz_left.first() {
        return Err(FormatError::syntax(
            F,
            v.line,
            1,
            format!("FUZZIFY {}", v.name),
            "a variable declared in VAR_INPUT",
            v.name,
        ));
    }
    let mut defuzz_left = defuzz;
    let mut outputs = Vec::new();
    let mut mamdani_curves = false;
    for &(name, line) in &out_names {
        let v = var_of(&mut defuzz_left, name).ok_or_else(|| {
            FormatError::syntax(
                F,
                line,
                1,
                format!("output `{name}`"),
                "a DEFUZZIFY block for it",
                "",
            )
        })?;
        let universe = universe_of::<R>(&v)?;
        let singletons = v.terms.iter().all(|t| matches!(t.1, Mf::Singleton { .. }));
        mamdani_curves |= !singletons;
        if singletons {
            let vals: Vec<f64> = v
                .terms
                .iter()
                .filter_map(|t| {
                    if let Mf::Singleton { value } = t.1 {
                        Some(value)
                    } else {
                        None
                    }
                })
                .collect();
            if vals
                .iter()
                .enumerate()
                .any(|(i, a)| vals[i + 1..].contains(a))
            {
                return Err(FormatError::unsupported(
                    F,
                    v.line,
                    1,
                    format!("two singleton terms of `{name}` at one value"),
                    "IEC accumulates per term; the engine merges singletons at one position",
                ));
            }
        }
        let (m, ml, mc) = v.method.ok_or_else(|| {
            FormatError::syntax(
                F,
                v.line,
                1,
                format!("DEFUZZIFY {name}"),
                "a METHOD line",
                "",
            )
        })?;
        let defuzzifier = match m.to_ascii_uppercase().as_str() {
            "COG" if !singletons => Defuzzifier::Centroid,
            "COGS" if singletons => Defuzzifier::Centroid,
            "COG" => {
                return Err(FormatError::unsupported(
                    F,
                    ml,
                    mc,
                    format!("METHOD COG on the singletons of `{name}`"),
                    "IEC 61131-7 defuzzifies singletons with COGS",
                ));
            }
            "COGS" => {
                return Err(FormatError::unsupported(
                    F,
                    ml,
                    mc,
                    format!("METHOD COGS on `{name}`"),
                    "COGS needs singleton terms only",
                ));
            }
            "COA" => Defuzzifier::Bisector,
            "LM" => Defuzzifier::SmallestOfMaximum,
            "RM" => Defuzzifier::LargestOfMaximum,
            _ => {
                return Err(FormatError::unsupported(
                    F,
                    ml,
                    mc,
                    format!("METHOD {m}"),
                    "only COG, COGS, COA, LM and RM",
                ));
            }
        };
        let nrf = v.default.ok_or_else(|| {
            FormatError::syntax(
                F,
                v.line,
                1,
                format!("DEFUZZIFY {name}"),
                "a DEFAULT line",
                "",
            )
        })?;
        let no_rule_fired = match nrf {
            NoRuleFired::Default(d) => NoRuleFired::Default(R::from_f64(d)),
            NoRuleFired::HoldPrevious(d) => NoRuleFired::HoldPrevious(R::from_f64(d)),
            NoRuleFired::Error => NoRuleFired::Error,
        };
        outputs.push(OutputVariable {
            name: Text::Owned(String::from(name)),
            universe,
            terms: Seq::Owned(terms_of(v.terms)),
            defuzzifier,
            no_rule_fired,
            clamp_to_universe: false,
        });
    }
    if let Some(v) = defuzz_left.first() {
        return Err(FormatError::syntax(
            F,
            v.line,
            1,
            format!("DEFUZZIFY {}", v.name),
            "a variable declared in VAR_OUTPUT",
            v.name,
        ));
    }
    let bline = blocks.first().map_or(1, |b| b.4);
    let implication = match act {
        Some(a) => a,
        None if mamdani_curves => {
            return Err(FormatError::syntax(
                F,
                bline,
                1,
                "RULEBLOCK",
                "an `ACT :` line (outputs with point-list terms need an activation method)",
                "",
            ));
        }
        None => TNorm::Minimum,
    };
    let aggregation =
        accu.ok_or_else(|| FormatError::syntax(F, bline, 1, "RULEBLOCK", "an `ACCU :` line", ""))?;
    // Rules.
    let mut rules = Vec::new();
    for (r, &(start, end)) in rule_toks.iter().enumerate() {
        let mut sub = P {
            toks: p.toks[start..end].to_vec(),
            pos: 0,
        };
        let last = p.toks[end];
        sub.toks.push(T {
            tok: Tok::End,
            line: last.line,
            col: last.col,
            text: "",
        });
        rules.push(rule::<R>(
            &mut sub,
            r,
            &inputs,
            &outputs,
            conjunction.is_some(),
            disjunction.is_some(),
        )?);
    }
    let def = Definition {
        name: Text::Owned(String::from(fb_name)),
        inputs: Seq::Owned(inputs),
        outputs: Seq::Owned(outputs),
        rules: Seq::Owned(rules),
        operators: Operators {
            conjunction: conjunction.unwrap_or(TNorm::Minimum),
            disjunction: disjunction.unwrap_or(SNorm::Maximum),
            implication,
            aggregation,
        },
        resolution: DEFAULT_RESOLUTION,
    };
    validate(F, def)
}

fn var_of<'s>(list: &mut Vec<RawVar<'s>>, name: &str) -> Option<RawVar<'s>> {
    list.iter()
        .position(|v| v.name.eq_ignore_ascii_case(name))
        .map(|i| list.remove(i))
}

fn blocks_accu(p: &mut P<'_>) -> Result<SNorm, FormatError> {
    let kt = p.peek();
    p.expect_kw("ACCU", "ACCU")?;
    p.expect_sym(":", "ACCU")?;
    let (m, _) = p.ident("ACCU", "MAX or BSUM")?;
    let s = match m.to_ascii_uppercase().as_str() {
        "MAX" => SNorm::Maximum,
        "BSUM" => SNorm::BoundedSum,
        "NSUM" => {
            return Err(FormatError::unsupported(
                F,
                kt.line,
                kt.col,
                "ACCU : NSUM",
                "the normalised sum divides by the largest total, which the engine has no norm for",
            ));
        }
        _ => {
            return Err(FormatError::unsupported(
                F,
                kt.line,
                kt.col,
                format!("ACCU : {m}"),
                "only MAX and BSUM",
            ));
        }
    };
    p.expect_sym(";", "ACCU")?;
    Ok(s)
}

fn terms_of<R: Real>(terms: Vec<(String, Mf<'static, f64>)>) -> Vec<Term<'static, R>> {
    terms
        .into_iter()
        .map(|(name, m)| Term {
            name: Text::Owned(name),
            membership: match m {
                Mf::Singleton { value } => Mf::Singleton {
                    value: R::from_f64(value),
                },
                Mf::PiecewiseLinear { points } => Mf::PiecewiseLinear {
                    points: Seq::Owned(
                        points
                            .iter()
                            .map(|&(x, y)| (R::from_f64(x), R::from_f64(y)))
                            .collect(),
                    ),
                },
                _ => Mf::Singleton { value: R::ZERO },
            },
        })
        .collect()
}

fn universe_of<R: Real>(v: &RawVar<'_>) -> Result<Universe<R>, FormatError> {
    let (lo, hi, line) = if let Some(r) = v.range {
        r
    } else {
        {
            let mut lo = f64::INFINITY;
            let mut hi = f64::NEG_INFINITY;
            for (_, m) in &v.terms {
                match m {
                    Mf::Singleton { value } => {
                        lo = lo.min(*value);
                        hi = hi.max(*value);
                    }
                    Mf::PiecewiseLinear { points } => {
                        for &(x, _) in points.iter() {
                            lo = lo.min(x);
                            hi = hi.max(x);
                        }
                    }
                    _ => {}
                }
            }
            (lo, hi, v.line)
        }
    };
    let u = Universe::new(R::from_f64(lo), R::from_f64(hi));
    u.check(v.name).map_err(|e| {
        FormatError::definition(
            F,
            line,
            format!("range of `{}` (give RANGE := (min .. max))", v.name),
            e,
        )
    })?;
    Ok(u)
}

fn rule<R: Real>(
    p: &mut P<'_>,
    r: usize,
    inputs: &[InputVariable<'static, R>],
    outputs: &[OutputVariable<'static, R>],
    has_and: bool,
    has_or: bool,
) -> Result<Rule<'static, R>, FormatError> {
    let construct = format!("RULE {}", r + 1);
    // `RULE n :` — the number was consumed up to here by the caller? No: it starts after RULE.
    match p.peek().tok {
        Tok::Num(_) | Tok::Ident(_) => {
            p.bump();
        }
        _ => return Err(p.err(&construct, "a rule number")),
    }
    p.expect_sym(":", &construct)?;
    p.expect_kw("IF", &construct)?;
    let mut nodes = Vec::new();
    cond(p, &construct, inputs, &mut nodes, 0)?;
    if (nodes.contains(&Node::And) && !has_and) || (nodes.contains(&Node::Or) && !has_or) {
        return Err(p.err(
            &construct,
            "an AND or OR operator definition in the RULEBLOCK for this rule",
        ));
    }
    p.expect_kw("THEN", &construct)?;
    let mut cons = Vec::new();
    loop {
        let (v, _) = p.ident(&construct, "an output variable")?;
        let o = outputs
            .iter()
            .position(|x| x.name.eq_ignore_ascii_case(v))
            .ok_or_else(|| p.err(&construct, "an output variable"))?;
        p.expect_kw("IS", &construct)?;
        if p.is_kw("NOT") {
            return Err(p.unsup(
                &format!("{construct}: NOT in a conclusion"),
                "IEC 61131-7 conclusions name a term",
            ));
        }
        let (t, _) = p.ident(&construct, "a term")?;
        let k = outputs[o]
            .terms
            .iter()
            .position(|x| x.name.eq_ignore_ascii_case(t))
            .ok_or_else(|| {
                p.pos -= 1;
                p.err(&construct, &format!("a term of `{v}`"))
            })?;
        cons.push(Consequent::new(o as u8, k as u8));
        if cons.len() > 255 {
            return Err(p.unsup(&construct, "too many conclusions"));
        }
        if !(p.sym(",") || p.kw("AND")) {
            break;
        }
    }
    let mut weight = 1.0;
    if p.kw("WITH") {
        let w = p.number(&construct)?;
        if !(0.0..=1.0).contains(&w) {
            p.pos -= 1;
            return Err(p.err(&construct, "a weight between 0 and 1"));
        }
        weight = w;
    }
    if p.peek().tok != Tok::End {
        return Err(p.err(&construct, "`,`, WITH or `;`"));
    }
    Ok(Rule {
        antecedent: Seq::Owned(nodes),
        consequents: Seq::Owned(cons),
        weight: R::from_f64(weight),
    })
}

fn cond<R: Real>(
    p: &mut P<'_>,
    construct: &str,
    inputs: &[InputVariable<'static, R>],
    nodes: &mut Vec<Node>,
    depth: usize,
) -> Result<(), FormatError> {
    if depth > 30 {
        return Err(p.err(construct, "less nesting"));
    }
    unary(p, construct, inputs, nodes, depth)?;
    let mut op: Option<Node> = None;
    loop {
        let this = if p.is_kw("AND") {
            Node::And
        } else if p.is_kw("OR") {
            Node::Or
        } else {
            break;
        };
        if op.is_some_and(|o| o != this) {
            return Err(p.unsup(
                &format!("{construct}: AND and OR mixed without parentheses"),
                "IEC 61131-7 gives them no precedence; add parentheses",
            ));
        }
        op = Some(this);
        p.bump();
        unary(p, construct, inputs, nodes, depth)?;
        nodes.push(this);
    }
    Ok(())
}

fn unary<R: Real>(
    p: &mut P<'_>,
    construct: &str,
    inputs: &[InputVariable<'static, R>],
    nodes: &mut Vec<Node>,
    depth: usize,
) -> Result<(), FormatError> {
    if depth > 30 {
        return Err(p.err(construct, "less nesting"));
    }
    if p.kw("NOT") {
        unary(p, construct, inputs, nodes, depth + 1)?;
        nodes.push(Node::Not);
        return Ok(());
    }
    if p.sym("(") {
        cond(p, construct, inputs, nodes, depth + 1)?;
        p.expect_sym(")", construct)?;
        return Ok(());
    }
    let (v, _) = p.ident(construct, "an input variable, NOT or `(`")?;
    let Some(i) = inputs.iter().position(|x| x.name.eq_ignore_ascii_case(v)) else {
        p.pos -= 1;
        return Err(p.err(construct, "the name of an input variable"));
    };
    p.expect_kw("IS", construct)?;
    let neg = p.kw("NOT");
    let (t, _) = p.ident(construct, "a term")?;
    let Some(k) = inputs[i]
        .terms
        .iter()
        .position(|x| x.name.eq_ignore_ascii_case(t))
    else {
        p.pos -= 1;
        return Err(p.err(construct, &format!("a term of `{v}`")));
    };
    nodes.push(Node::Is {
        input: i as u8,
        term: k as u8,
    });
    if neg {
        nodes.push(Node::Not);
    }
    Ok(())
}

// ---- writing ----------------------------------------------------------------------------

fn wunsup(construct: String, reason: &str) -> FormatError {
    FormatError::unsupported(F, 0, 0, construct, reason)
}

fn n<R: Real>(v: R) -> String {
    num(v, "inf", "nan")
}

/// The point list of a piecewise-linear shape (flat ends as IEC says), or a singleton.
fn points<R: Real>(m: &Mf<'_, R>) -> Option<Result<Vec<(R, R)>, R>> {
    let (z, o) = (R::ZERO, R::ONE);
    Some(Ok(match *m {
        Mf::Singleton { value } => return Some(Err(value)),
        Mf::Triangle { left, peak, right } => vec![(left, z), (peak, o), (right, z)],
        Mf::Trapezoid { a, b, c, d } => {
            let mut v = Vec::new();
            if a.is_finite() {
                v.push((a, z));
            }
            if b.is_finite() {
                v.push((b, o));
            }
            if c.is_finite() {
                v.push((c, o));
            }
            if d.is_finite() {
                v.push((d, z));
            }
            v
        }
        Mf::Rectangle { start, end } => vec![(start, z), (start, o), (end, o), (end, z)],
        Mf::Ramp { start, end } => {
            if start < end {
                vec![(start, z), (end, o)]
            } else {
                vec![(end, o), (start, z)]
            }
        }
        Mf::PiecewiseLinear { ref points } => points.to_vec(),
        _ => return None,
    }))
}

/// `true` if clamping inputs to `u` cannot change this term's degree.
fn clamp_is_identity<R: Real>(m: &Mf<'_, R>, u: Universe<R>) -> bool {
    match points(m) {
        Some(Err(v)) => u.min < v && v < u.max,
        Some(Ok(pts)) => {
            let inside = pts.iter().all(|p| u.contains(p.0));
            let left = pts.first().map_or(R::ZERO, |p| p.1);
            let right = pts.last().map_or(R::ZERO, |p| p.1);
            inside && m.degree(u.min) == left && m.degree(u.max) == right
        }
        None => false,
    }
}

fn cond_text<R: Real>(
    e: &Expr,
    def: &Definition<'_, R>,
    r: usize,
) -> Result<(String, u8), FormatError> {
    Ok(match e {
        Expr::Is { input, term } => {
            let v = &def.inputs[*input as usize];
            (format!("{} IS {}", v.name, v.terms[*term as usize].name), 0)
        }
        Expr::Not(inner) => {
            if let Expr::Is { input, term } = **inner {
                let v = &def.inputs[input as usize];
                (
                    format!("{} IS NOT {}", v.name, v.terms[term as usize].name),
                    0,
                )
            } else {
                let (s, _) = cond_text(inner, def, r)?;
                (format!("NOT ({s})"), 0)
            }
        }
        Expr::Hedge(..) => {
            return Err(wunsup(
                format!("rule {}: hedge", r + 1),
                "FCL has no hedges",
            ));
        }
        Expr::And(a, b) | Expr::Or(a, b) => {
            let (word, me) = if matches!(e, Expr::And(..)) {
                ("AND", 1)
            } else {
                ("OR", 2)
            };
            let (sa, pa) = cond_text(a, def, r)?;
            let (sb, pb) = cond_text(b, def, r)?;
            let sa = if pa != 0 && pa != me {
                format!("({sa})")
            } else {
                sa
            };
            let sb = if pb != 0 { format!("({sb})") } else { sb };
            (format!("{sa} {word} {sb}"), me)
        }
    })
}

/// Writes a definition as an FCL file (point-list and singleton shapes only).
///
/// # Errors
/// [`ErrorKind::Unsupported`](super::ErrorKind::Unsupported) naming the first construct FCL
/// cannot hold exactly (see the module docs), or a definition error.
pub fn write<R: Real>(def: &Definition<'_, R>) -> Result<String, FormatError> {
    use core::fmt::Write;
    crate::system::FuzzySystem::new(def.clone())
        .map_err(|e| FormatError::definition(F, 0, "system", e))?;
    let ident = |s: &str, what: &dyn Fn() -> String| -> Result<(), FormatError> {
        let ok = s
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
            && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
            && !is_reserved(s);
        if ok {
            Ok(())
        } else {
            Err(wunsup(
                what(),
                "an FCL name has only letters, digits and `_` and is not a keyword",
            ))
        }
    };
    ident(&def.name, &|| String::from("system name"))?;
    let ops = def.operators;
    let and = match ops.conjunction {
        TNorm::Minimum => "MIN",
        TNorm::AlgebraicProduct => "PROD",
        TNorm::BoundedDifference => "BDIF",
        t => {
            return Err(wunsup(
                format!("conjunction {t:?}"),
                "FCL's AND is MIN, PROD or BDIF",
            ));
        }
    };
    let or = match ops.disjunction {
        SNorm::Maximum => "MAX",
        SNorm::AlgebraicSum => "ASUM",
        SNorm::BoundedSum => "BSUM",
        s => {
            return Err(wunsup(
                format!("disjunction {s:?}"),
                "FCL's OR is MAX, ASUM or BSUM",
            ));
        }
    };
    let act = match ops.implication {
        TNorm::Minimum => "MIN",
        TNorm::AlgebraicProduct => "PROD",
        t => {
            return Err(wunsup(
                format!("implication {t:?}"),
                "FCL's ACT is MIN or PROD",
            ));
        }
    };
    let accu = match ops.aggregation {
        SNorm::Maximum => "MAX",
        SNorm::BoundedSum => "BSUM",
        s => {
            return Err(wunsup(
                format!("aggregation {s:?}"),
                "FCL's ACCU is MAX or BSUM",
            ));
        }
    };
    let mut s = String::new();
    let _ = writeln!(s, "FUNCTION_BLOCK {}\n\nVAR_INPUT", &*def.name);
    for v in def.inputs.iter() {
        ident(&v.name, &|| format!("input `{}`", v.name))?;
        let _ = writeln!(s, "    {} : REAL;", v.name);
    }
    let _ = writeln!(s, "END_VAR\n\nVAR_OUTPUT");
    for v in def.outputs.iter() {
        ident(&v.name, &|| format!("output `{}`", v.name))?;
        let _ = writeln!(s, "    {} : REAL;", v.name);
    }
    let _ = writeln!(s, "END_VAR");
    let term_line = |s: &mut String, t: &Term<'_, R>, var: &str| -> Result<(), FormatError> {
        ident(&t.name, &|| format!("term `{}`", t.name))?;
        match points(&t.membership) {
            Some(Err(v)) => {
                let _ = writeln!(s, "    TERM {} := {};", t.name, n(v));
            }
            Some(Ok(pts)) => {
                let p: Vec<String> = pts
                    .iter()
                    .map(|&(x, y)| format!("({}, {})", n(x), n(y)))
                    .collect();
                let _ = writeln!(s, "    TERM {} := {};", t.name, p.join(" "));
            }
            None => {
                return Err(wunsup(
                    format!("term `{}` of `{var}`", t.name),
                    "FCL has point lists and singletons only",
                ));
            }
        }
        Ok(())
    };
    for v in def.inputs.iter() {
        match v.out_of_range {
            OutOfRange::Allow => {}
            OutOfRange::Clamp
                if v.terms
                    .iter()
                    .all(|t| clamp_is_identity(&t.membership, v.universe)) => {}
            p => {
                return Err(wunsup(
                    format!("out-of-range policy {p:?} of `{}`", v.name),
                    "FCL evaluates terms at the given value",
                ));
            }
        }
        let _ = writeln!(s, "\nFUZZIFY {}", v.name);
        for t in v.terms.iter() {
            term_line(&mut s, t, &v.name)?;
        }
        let _ = writeln!(
            s,
            "    RANGE := ({} .. {});",
            n(v.universe.min),
            n(v.universe.max)
        );
        let _ = writeln!(s, "END_FUZZIFY");
    }
    for v in def.outputs.iter() {
        let singletons = v
            .terms
            .iter()
            .all(|t| matches!(t.membership, Mf::Singleton { .. }));
        let vals: Vec<R> = v
            .terms
            .iter()
            .filter_map(|t| {
                if let Mf::Singleton { value } = t.membership {
                    Some(value)
                } else {
                    None
                }
            })
            .collect();
        if vals
            .iter()
            .enumerate()
            .any(|(i, a)| vals[i + 1..].contains(a))
        {
            return Err(wunsup(
                format!("two singleton terms of `{}` at one value", v.name),
                "IEC accumulates per term; the engine merges singletons at one position",
            ));
        }
        let method = match v.defuzzifier {
            Defuzzifier::Centroid if singletons => "COGS",
            Defuzzifier::Centroid => "COG",
            Defuzzifier::Bisector => "COA",
            Defuzzifier::SmallestOfMaximum => "LM",
            Defuzzifier::LargestOfMaximum => "RM",
            d => {
                return Err(wunsup(
                    format!("defuzzifier {d:?} of `{}`", v.name),
                    "FCL has COG, COGS, COA, LM and RM",
                ));
            }
        };
        let default = match v.no_rule_fired {
            NoRuleFired::Default(d) => n(d),
            NoRuleFired::HoldPrevious(d) if d == R::ZERO => String::from("NC"),
            p => {
                return Err(wunsup(
                    format!("no-rule policy {p:?} of `{}`", v.name),
                    "FCL has DEFAULT := value and NC (hold, starting at 0)",
                ));
            }
        };
        let _ = writeln!(s, "\nDEFUZZIFY {}", v.name);
        for t in v.terms.iter() {
            term_line(&mut s, t, &v.name)?;
        }
        let _ = writeln!(s, "    METHOD : {method};");
        let _ = writeln!(s, "    DEFAULT := {default};");
        let _ = writeln!(
            s,
            "    RANGE := ({} .. {});",
            n(v.universe.min),
            n(v.universe.max)
        );
        let _ = writeln!(s, "END_DEFUZZIFY");
    }
    let _ = writeln!(
        s,
        "\nRULEBLOCK rules\n    AND : {and};\n    OR : {or};\n    ACT : {act};\n    ACCU : {accu};"
    );
    for (r, rule) in def.rules.iter().enumerate() {
        let e = tree(&rule.antecedent).ok_or_else(|| {
            wunsup(
                format!("rule {}", r + 1),
                "an antecedent of more than 1024 nodes (or a malformed one)",
            )
        })?;
        let (c, _) = cond_text(&e, def, r)?;
        let mut line = format!("    RULE {} : IF {c} THEN ", r + 1);
        for (k, cs) in rule.consequents.iter().enumerate() {
            if !cs.hedges.is_empty() {
                return Err(wunsup(
                    format!("rule {}: consequent hedges", r + 1),
                    "FCL conclusions name a term",
                ));
            }
            let o = &def.outputs[cs.output as usize];
            if k > 0 {
                line.push_str(", ");
            }
            let _ = write!(line, "{} IS {}", o.name, o.terms[cs.term as usize].name);
        }
        if rule.weight != R::ONE {
            let _ = write!(line, " WITH {}", n(rule.weight));
        }
        line.push(';');
        let _ = writeln!(s, "{line}");
    }
    let _ = writeln!(s, "END_RULEBLOCK\n\nEND_FUNCTION_BLOCK");
    Ok(s)
}
