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
//! # Dialects
//! The reader takes IEC 61131-7 and the extensions of the two tools that write most FCL files,
//! fuzzylite 6 to 8 (`FclExporter`) and jFuzzyLogic, in one file or mixed; a construct whose
//! meaning differs between them, or from the engine, is an error naming it (with its line and
//! column), never an approximation. The writer writes the dialect asked for ([`Dialect`]:
//! the standard by default, [`Dialect::Fuzzylite`], [`Dialect::JFuzzyLogic`]).
//!
//! # Mapping
//! | FCL | engine | notes |
//! |---|---|---|
//! | `TERM t := (x1, y1) (x2, y2) ..;` | `PiecewiseLinear` | flat beyond the first and last point, as IEC 61131-7 says (jFuzzyLogic too) |
//! | `TERM t := 3.0;` | `Singleton` (`Constant` in an output defuzzified by `COGS`/`COGSS` without `ACCU`: fuzzylite's Takagi-Sugeno) | two singletons of one output at the same value: error (IEC accumulates per term, the engine per position) |
//! | fuzzylite classes `Triangle`, `Trapezoid` (`-inf`/`inf` shoulders), `Rectangle`, `Ramp`, `Gaussian`, `GaussianProduct`, `Bell`, `Sigmoid`, `SigmoidDifference`, `SigmoidProduct`, `SShape`, `ZShape`, `PiShape`, `Discrete`, `Constant`, `Linear` | as in [`fll`](super::fll) | a last extra parameter (height) must be 1; S/Z/Pi shapes with a step: error; `Linear` without its constant term gets 0 |
//! | jFuzzyLogic `trian a b c`, `trape a b c d`, `gauss m s`, `gauss2 m1 s1 m2 s2`, `gbell a b m`, `sigm g c` | `Triangle`, `Trapezoid`, `Gaussian`, `Gaussian2`, `Bell { width: a, slope: b, center: m }`, `Sigmoid { slope: g, center: c }` | `trape` with a vertical edge on an input: error (jFuzzyLogic gives 0 at the edge, the engine 1; on an output the one point does not change the integral) |
//! | jFuzzyLogic `dsigm g1 c1 g2 c2` | `SigmoidDifference` | only with `g1 == g2` and the second sigmoid behind the first (jFuzzyLogic clips `s1 - s2` at 0, the engine takes `abs`) |
//! | jFuzzyLogic `singletons (x, 1)` | `Singleton` | several points or another degree: error |
//! | `cosine`, `function`, fuzzylite `Cosine`, `Concave`, `Spike`, `Function`, ...; variables in place of numbers | — | error naming the shape |
//! | `RANGE := (a .. b);` | the universe | in `DEFUZZIFY` (IEC), `FUZZIFY` (fuzzylite, jFuzzyLogic), after a declaration in `VAR_INPUT`/`VAR_OUTPUT` (jFuzzyLogic); absent: the extent of the terms' points |
//! | `METHOD : COG` / `COGS` | `Centroid` | `COG` needs non-singleton terms and `COGS` singletons (else error) |
//! | `METHOD : COGS` / `COGSS` without an `ACCU` for the output | `WeightedAverage` / `WeightedSum` (fuzzylite's Takagi-Sugeno) | numbers, `Constant` and `Linear` terms only; `COGSS` with `ACCU`: error |
//! | `METHOD : COA`, `LM`, `RM` | `Bisector`, `SmallestOfMaximum`, `LargestOfMaximum` | `MM`, `COGF` and others: error |
//! | `DEFAULT := v` / `NC` | `NoRuleFired::Default(v)` / `HoldPrevious(0)` | `NC` keeps the last value; before the first it is 0, the IEC 61131-3 initial value of a REAL; a missing `DEFAULT`: error |
//! | fuzzylite `DEFAULT := nan` / `v \| NC` / `LOCK : PREVIOUS` | `NoRuleFired::Error` / `HoldPrevious(v)` | `nan \| NC`: error |
//! | fuzzylite `LOCK : RANGE` | `clamp_to_universe` | with a default outside the range: error |
//! | fuzzylite `ENABLED : TRUE` | — | `FALSE`: error |
//! | `AND : MIN`/`PROD`/`BDIF` (fuzzylite also `DPROD`/`EPROD`/`HPROD`/`NMIN`) | the t-norms of the same names | jFuzzyLogic's `DMIN`, `NIPMIN`, `HAMACHER`: error (not checked against the engine's) |
//! | `OR : MAX`/`ASUM`/`BSUM` (fuzzylite also `DSUM`/`ESUM`/`HSUM`/`NMAX`) | the s-norms | only one of `AND`/`OR` given: the other is its De Morgan dual |
//! | `ACT : MIN`/`PROD` (fuzzylite: any t-norm above) | implication | |
//! | `ACCU : MAX`/`BSUM`/`ASUM` (jFuzzyLogic `PROBOR`; fuzzylite's s-norms), in the `RULEBLOCK` (IEC, jFuzzyLogic) or the `DEFUZZIFY` block (fuzzylite) | aggregation | `NSUM`, jFuzzyLogic's unbounded `SUM`: error; outputs with different `ACCU`s: error |
//! | `IF a IS t AND b IS NOT u ...` | antecedent | `NOT (..)` allowed; `AND` and `OR` mixed without parentheses: error (IEC gives no precedence, fuzzylite binds `and` tighter, jFuzzyLogic reads left to right) |
//! | fuzzylite's rule text (`if a is very t then ...`, no `;`) | hedges `very`, `somewhat`, `extremely` (`Intensify`), `seldom`, `any` | as in [`fll`](super::fll); a rule ends at `;` or where the next `RULE` starts |
//! | `THEN y IS t, z IS u WITH w` (fuzzylite: `and` between conclusions) | consequents, weight | |
//! | inputs | `OutOfRange::Allow` | IEC evaluates the terms at the given value |
//! | comments `(* *)`, `//`; `#` and lines starting with `%` (fuzzylite); `/* */` (jFuzzyLogic) | — | |
//! | `OPTION`, `VAR`, a second `FUNCTION_BLOCK` | — | error naming the construct |
//!
//! Writing, in every dialect, refuses a `Clamp` input unless clamping cannot change any degree
//! (every term flat beyond the universe), a `Reject` input and hedges in conclusions. The
//! standard and jFuzzyLogic dialects also refuse `NoRuleFired::Error`, `HoldPrevious` with a
//! value other than 0, Sugeno outputs, hedges, and shapes they have no exact form for
//! (standard: anything but point lists and singletons; jFuzzyLogic adds its `trian`, `trape`,
//! `gauss`, `gauss2`, `gbell`, `sigm`). The fuzzylite dialect refuses singletons of inputs (a
//! number is a constant function there), `MeanOfMaximum`, point lists with a vertical edge,
//! `NOT` over a parenthesised expression, and a singleton output (`COGS` with `ACCU`) whose
//! term two rules conclude (fuzzylite 6 weighs every rule's activation on its own, fuzzylite 7
//! and the engine merge them: the file would mean different things in the two); the resolution
//! of curved sets is not written (fuzzylite's FCL has none).

// File parsing is not a hot path; the error carries owned text for its message.
#![allow(clippy::result_large_err)]

use alloc::string::String;
use alloc::vec::Vec;
use alloc::{format, vec};

use super::rule_text::{self, rule_text};
use super::shapes::{self, ShapeError, Vocabulary};
use super::{FormatError, MAX_ITEMS, check_text, excerpt, num, validate, without_bom};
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
        if let Some(skip) = comment_len(text, i, ls) {
            // Line comments end at the line end; `/* */` may span lines.
            for &d in &b[i..i + skip] {
                if d == b'\n' {
                    line += 1;
                }
            }
            if let Some(nl) = text[i..i + skip].rfind('\n') {
                ls = i + nl + 1;
            }
            i += skip;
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
        let tok = if let Some((len, v)) = signed_infinity(&text[i..]) {
            i += len;
            Tok::Num(v)
        } else if c.is_ascii_alphabetic() || c == b'_' {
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
                    b'|' => "|",
                    _ => {
                        let ch = text[i..].chars().next().unwrap_or('?');
                        return Err(FormatError::syntax(
                            F,
                            line,
                            column,
                            "input",
                            "a name, a number or one of := : ; ( ) , .. |",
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

/// The length of a comment starting at byte `i` (line start `ls`), if one starts there:
/// `// ..` (IEC, fuzzylite, jFuzzyLogic) and `# ..` (fuzzylite) to the end of the line, a line
/// whose first non-blank character is `%` (fuzzylite skips those), and `/* .. */`
/// (jFuzzyLogic). `(* .. *)` is handled by the lexer (its error names an unclosed comment).
fn comment_len(text: &str, i: usize, ls: usize) -> Option<usize> {
    let rest = &text[i..];
    let to_eol = || rest.find('\n').unwrap_or(rest.len());
    if rest.starts_with("//") || rest.starts_with('#') {
        return Some(to_eol());
    }
    if rest.starts_with('%') && text[ls..i].trim().is_empty() {
        return Some(to_eol());
    }
    if rest.starts_with("/*") {
        let body = rest.strip_prefix("/*").unwrap_or(rest);
        return Some(body.find("*/").map_or(rest.len(), |e| e + 4));
    }
    None
}

/// `-inf`, `+inf` (fuzzylite writes open trapezoid shoulders so) as a number token.
fn signed_infinity(rest: &str) -> Option<(usize, f64)> {
    let sign = match rest.as_bytes().first()? {
        b'-' => -1.0,
        b'+' => 1.0,
        _ => return None,
    };
    let word = rest.get(1..4)?;
    let next = rest.as_bytes().get(4);
    if word.eq_ignore_ascii_case("inf")
        && !next.is_some_and(|b| b.is_ascii_alphanumeric() || *b == b'_')
    {
        Some((4, sign * f64::INFINITY))
    } else {
        None
    }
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
                "|" => "|",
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
    /// `ACCU` inside this `DEFUZZIFY` block (fuzzylite's placement).
    accu: Option<SNorm>,
    /// fuzzylite's `DEFAULT := v | NC` or `LOCK : PREVIOUS`.
    lock_previous: bool,
    /// fuzzylite's `LOCK : RANGE`.
    lock_range: bool,
    line: usize,
}

/// The blocks of a function block, before the variables are assembled.
#[derive(Default)]
struct Raw<'s> {
    in_names: Vec<(&'s str, usize)>,
    out_names: Vec<(&'s str, usize)>,
    /// jFuzzyLogic's `RANGE` after a declaration in `VAR_INPUT`/`VAR_OUTPUT`.
    var_ranges: Vec<(&'s str, (f64, f64, usize))>,
    fuzz: Vec<RawVar<'s>>,
    defuzz: Vec<RawVar<'s>>,
    blocks: Vec<BlockOps>,
    /// An `ACCU` line in a `RULEBLOCK` (IEC and jFuzzyLogic's placement).
    rule_block_accu: bool,
    /// Token ranges of the rules.
    rule_toks: Vec<(usize, usize)>,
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
pub fn read_as<R: Real>(text: &str) -> Result<Definition<'static, R>, FormatError> {
    read_unmarked(without_bom(text))
}

/// [`read_as`] of text whose byte-order mark, if it had one, is skipped already
/// ([`Format::load`](super::Format::load)).
pub(crate) fn read_unmarked<R: Real>(text: &str) -> Result<Definition<'static, R>, FormatError> {
    check_text(F, text)?;
    let (p, name, raw) = function_block(text)?;
    let declared = merged_operators(&raw.blocks)?;
    let inputs = inputs_of::<R>(raw.fuzz, &raw.in_names, &raw.var_ranges)?;
    let outputs = outputs_of::<R>(
        raw.defuzz,
        &raw.out_names,
        &raw.var_ranges,
        raw.rule_block_accu,
        raw.in_names.len(),
    )?;
    let operators = operators_of(declared, &raw.blocks, &outputs)?;
    let rules = rules_of(&p, &raw.rule_toks, &inputs, &outputs, declared)?;
    let def = Definition {
        name: Text::Owned(String::from(name)),
        inputs: Seq::Owned(inputs),
        outputs: Seq::Owned(outputs),
        rules: Seq::Owned(rules),
        operators,
        resolution: DEFAULT_RESOLUTION,
    };
    validate(F, def)
}

// ---- the steps of `read_as`: blocks -> operators -> variables -> rules -------------------

/// Lexes `text` and reads its one `FUNCTION_BLOCK`: the tokens (the rules are parsed from
/// them once the variables are known), the block's name and its raw blocks.
fn function_block(text: &str) -> Result<(P<'_>, &str, Raw<'_>), FormatError> {
    let mut p = P {
        toks: lex(text)?,
        pos: 0,
    };
    let (name, raw) = sections(&mut p)?;
    if p.peek().tok != Tok::End {
        return Err(p.unsup("a second FUNCTION_BLOCK", "one function block per file"));
    }
    Ok((p, name, raw))
}

/// The operators the rule blocks (and fuzzylite's `ACCU` in `DEFUZZIFY`) name, merged into
/// one set; `None` where none names one.
#[derive(Clone, Copy)]
struct Declared {
    and: Option<TNorm>,
    or: Option<SNorm>,
    act: Option<TNorm>,
    accu: Option<SNorm>,
}

impl Declared {
    /// `AND`, or the De Morgan dual of `OR`.
    fn conjunction(self) -> Option<TNorm> {
        self.and.or(self.or.map(dual_and))
    }
    /// `OR`, or the De Morgan dual of `AND`.
    fn disjunction(self) -> Option<SNorm> {
        self.or.or(self.and.map(dual_or))
    }
}

/// Merges the operators of the blocks, in file order; two blocks naming different operators
/// for one slot are an error at the second.
fn merged_operators(blocks: &[BlockOps]) -> Result<Declared, FormatError> {
    fn merge<X: Copy + PartialEq>(
        slot: &mut Option<X>,
        given: Option<X>,
        what: &str,
        line: usize,
    ) -> Result<(), FormatError> {
        if let Some(x) = given {
            if slot.is_some_and(|s| s != x) {
                return Err(FormatError::unsupported(
                    F,
                    line,
                    1,
                    what,
                    "rule blocks with different operators",
                ));
            }
            *slot = Some(x);
        }
        Ok(())
    }
    let mut d = Declared {
        and: None,
        or: None,
        act: None,
        accu: None,
    };
    for &(and, or, act, accu, line) in blocks {
        merge(&mut d.and, and, "AND", line)?;
        merge(&mut d.or, or, "OR", line)?;
        merge(&mut d.act, act, "ACT", line)?;
        merge(&mut d.accu, accu, "ACCU", line)?;
    }
    Ok(d)
}

/// The engine's operators: `AND`/`OR` (each the dual of the other when only one is given),
/// `ACT` (required when a Mamdani output has point-list terms, else `MIN`) and `ACCU`
/// (required when any output is Mamdani, else `MAX`); errors at the first rule block.
fn operators_of<R: Real>(
    declared: Declared,
    blocks: &[BlockOps],
    outputs: &[OutputVariable<'static, R>],
) -> Result<Operators, FormatError> {
    let mamdani = outputs.iter().any(|o| !o.defuzzifier.is_sugeno());
    let mamdani_curves = outputs.iter().any(|o| {
        !o.defuzzifier.is_sugeno()
            && o.terms
                .iter()
                .any(|t| !matches!(t.membership, Mf::Singleton { .. }))
    });
    let bline = blocks.first().map_or(1, |b| b.4);
    let implication = match declared.act {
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
    let aggregation = match declared.accu {
        Some(a) => a,
        None if mamdani => {
            return Err(FormatError::syntax(
                F,
                bline,
                1,
                "RULEBLOCK",
                "an `ACCU :` line",
                "",
            ));
        }
        None => SNorm::Maximum,
    };
    Ok(Operators {
        conjunction: declared.conjunction().unwrap_or(TNorm::Minimum),
        disjunction: declared.disjunction().unwrap_or(SNorm::Maximum),
        implication,
        aggregation,
    })
}

/// The rules, each parsed from its token range (set aside by [`rule_block`]) now that the
/// variables and their terms are known.
fn rules_of<R: Real>(
    p: &P<'_>,
    spans: &[(usize, usize)],
    inputs: &[InputVariable<'static, R>],
    outputs: &[OutputVariable<'static, R>],
    declared: Declared,
) -> Result<Vec<Rule<'static, R>>, FormatError> {
    let mut rules = Vec::new();
    for (r, &(start, end)) in spans.iter().enumerate() {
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
            inputs,
            outputs,
            declared.conjunction().is_some(),
            declared.disjunction().is_some(),
        )?);
    }
    Ok(rules)
}

// ---- reading, step by step: sections -> variables -> terms -> rules ----------------------

const SECTIONS: &str = "VAR_INPUT, VAR_OUTPUT, FUZZIFY, DEFUZZIFY, RULEBLOCK or END_FUNCTION_BLOCK";

fn is_section(w: &str) -> bool {
    [
        "VAR_INPUT",
        "VAR_OUTPUT",
        "FUZZIFY",
        "DEFUZZIFY",
        "RULEBLOCK",
    ]
    .iter()
    .any(|k| k.eq_ignore_ascii_case(w))
}

/// `FUNCTION_BLOCK [name] .. END_FUNCTION_BLOCK`: the name (empty if none, as jFuzzyLogic and
/// fuzzylite allow) and the blocks.
fn sections<'s>(p: &mut P<'s>) -> Result<(&'s str, Raw<'s>), FormatError> {
    p.expect_kw("FUNCTION_BLOCK", "file")?;
    let name = match p.peek().tok {
        Tok::Ident(w) if !is_section(w) && !is_reserved(w) => {
            p.bump();
            w
        }
        Tok::Ident(w) if is_section(w) || w.eq_ignore_ascii_case("END_FUNCTION_BLOCK") => "",
        _ => return Err(p.err("FUNCTION_BLOCK", "a function block name")),
    };
    let mut raw = Raw::default();
    loop {
        let t = p.peek();
        let word = |k: &str| matches!(t.tok, Tok::Ident(w) if w.eq_ignore_ascii_case(k));
        if p.kw("END_FUNCTION_BLOCK") {
            break;
        }
        if p.kw("VAR_INPUT") || p.kw("VAR_OUTPUT") {
            var_decls(p, word("VAR_OUTPUT"), &mut raw)?;
        } else if p.kw("FUZZIFY") || p.kw("DEFUZZIFY") {
            let output = word("DEFUZZIFY");
            let v = var_block(p, output, t.line, &mut raw)?;
            if output {
                raw.defuzz.push(v);
            } else {
                raw.fuzz.push(v);
            }
        } else if p.kw("RULEBLOCK") {
            rule_block(p, t.line, &mut raw)?;
        } else if let Tok::Ident(w) = t.tok {
            return Err(p.unsup(&format!("`{w}`"), &format!("expected {SECTIONS}")));
        } else {
            return Err(p.err("FUNCTION_BLOCK", SECTIONS));
        }
    }
    Ok((name, raw))
}

/// The declarations of a `VAR_INPUT`/`VAR_OUTPUT` block, after its keyword.
fn var_decls<'s>(p: &mut P<'s>, output: bool, raw: &mut Raw<'s>) -> Result<(), FormatError> {
    while !p.kw("END_VAR") {
        let (name, nt) = p.ident("variable declaration", "a variable name or END_VAR")?;
        p.expect_sym(":", "variable declaration")?;
        if !p.kw("REAL") {
            return Err(p.unsup("variable type", "only REAL variables"));
        }
        if p.peek().tok == Tok::Sym(":=") {
            return Err(p.unsup("initial value of a variable", "initial values are not used"));
        }
        p.expect_sym(";", "variable declaration")?;
        if p.is_kw("RANGE") {
            // jFuzzyLogic: `x : REAL; RANGE := (a .. b);`
            let r = range(p)?;
            raw.var_ranges.push((name, r));
        }
        let list = if output {
            &mut raw.out_names
        } else {
            &mut raw.in_names
        };
        if list.len() >= 255 {
            return Err(p.unsup("variables", "at most 255 inputs and 255 outputs"));
        }
        list.push((name, nt.line));
    }
    Ok(())
}

/// `RANGE := (a .. b);` (at `RANGE`).
fn range(p: &mut P<'_>) -> Result<(f64, f64, usize), FormatError> {
    let kt = p.bump();
    p.expect_sym(":=", "RANGE")?;
    p.expect_sym("(", "RANGE")?;
    let a = p.number("RANGE")?;
    p.expect_sym("..", "RANGE")?;
    let b = p.number("RANGE")?;
    p.expect_sym(")", "RANGE")?;
    p.expect_sym(";", "RANGE")?;
    Ok((a, b, kt.line))
}

fn once<X>(slot: Option<&X>, kt: T<'_>, var: &str) -> Result<(), FormatError> {
    if slot.is_some() {
        Err(FormatError::syntax(
            F,
            kt.line,
            kt.col,
            var,
            "one such line per block",
            kt.text,
        ))
    } else {
        Ok(())
    }
}

/// A `FUZZIFY`/`DEFUZZIFY` block, after its keyword.
fn var_block<'s>(
    p: &mut P<'s>,
    output: bool,
    line: usize,
    raw: &mut Raw<'s>,
) -> Result<RawVar<'s>, FormatError> {
    let block = if output { "DEFUZZIFY" } else { "FUZZIFY" };
    let end = if output {
        "END_DEFUZZIFY"
    } else {
        "END_FUZZIFY"
    };
    let (name, _) = p.ident(block, "a variable name")?;
    let mut v = RawVar {
        name,
        terms: Vec::new(),
        range: None,
        method: None,
        default: None,
        accu: None,
        lock_previous: false,
        lock_range: false,
        line,
    };
    while !p.kw(end) {
        let kt = p.peek();
        if p.kw("TERM") {
            if v.terms.len() >= 255 {
                return Err(p.unsup("terms", "at most 255 terms per variable"));
            }
            let (tname, mf) = term_def(p, name, output)?;
            let term = Term {
                name: Text::Owned(String::from(tname)),
                membership: mf,
            };
            if !matches!(term.membership, Mf::Linear { .. }) {
                term.check(name).map_err(|e| {
                    FormatError::definition(F, kt.line, format!("term `{tname}` of `{name}`"), e)
                })?;
            }
            v.terms.push((String::from(tname), term.membership));
        } else if p.is_kw("RANGE") {
            once(v.range.as_ref(), kt, name)?;
            v.range = Some(range(p)?);
        } else if p.is_kw("ENABLED") {
            enabled(p, block)?;
        } else if output && p.kw("METHOD") {
            p.expect_sym(":", "METHOD")?;
            let (m, mt) = p.ident("METHOD", "COG, COGS, COA, LM or RM")?;
            p.expect_sym(";", "METHOD")?;
            once(v.method.as_ref(), kt, name)?;
            v.method = Some((m, mt.line, mt.col));
        } else if output && p.kw("DEFAULT") {
            once(v.default.as_ref(), kt, name)?;
            let (d, nc) = default_value(p)?;
            v.default = Some(d);
            v.lock_previous |= nc;
        } else if output && p.is_kw("ACCU") {
            once(v.accu.as_ref(), kt, name)?;
            if let Some(b) = blocks_accu(p)? {
                raw.blocks.push((None, None, None, Some(b), kt.line));
                v.accu = Some(b);
            }
        } else if output && p.kw("LOCK") {
            lock(p, &mut v)?;
        } else {
            let expected = if output {
                "TERM, METHOD, DEFAULT, RANGE, ACCU, LOCK or END_DEFUZZIFY"
            } else {
                "TERM, RANGE or END_FUZZIFY"
            };
            if let Tok::Ident(w) = kt.tok {
                return Err(p.unsup(
                    &format!("`{w}` in {block}"),
                    &format!("expected {expected}"),
                ));
            }
            return Err(p.err(block, expected));
        }
    }
    Ok(v)
}

/// `ENABLED : TRUE;` (fuzzylite 6); `FALSE` is refused.
fn enabled(p: &mut P<'_>, block: &str) -> Result<(), FormatError> {
    let kt = p.bump();
    p.expect_sym(":", "ENABLED")?;
    if p.kw("TRUE") {
        p.expect_sym(";", "ENABLED")
    } else if p.is_kw("FALSE") {
        Err(FormatError::unsupported(
            F,
            kt.line,
            kt.col,
            format!("ENABLED : FALSE in {block}"),
            "the engine has no disabled variables or rule blocks",
        ))
    } else {
        Err(p.err("ENABLED", "TRUE or FALSE"))
    }
}

/// fuzzylite's `LOCK : PREVIOUS | RANGE;` (after `LOCK`).
fn lock(p: &mut P<'_>, v: &mut RawVar<'_>) -> Result<(), FormatError> {
    p.expect_sym(":", "LOCK")?;
    loop {
        if p.kw("PREVIOUS") || p.kw("VALID") {
            v.lock_previous = true;
        } else if p.kw("RANGE") {
            v.lock_range = true;
        } else {
            return Err(p.err("LOCK", "PREVIOUS or RANGE"));
        }
        if !p.sym("|") {
            break;
        }
    }
    p.expect_sym(";", "LOCK")
}

/// `DEFAULT := v | NC | nan [| NC];` (after `DEFAULT`): the policy and whether `| NC` locks
/// the previous value (fuzzylite).
fn default_value(p: &mut P<'_>) -> Result<(NoRuleFired<f64>, bool), FormatError> {
    p.expect_sym(":=", "DEFAULT")?;
    let at = p.peek();
    if p.kw("NC") {
        p.expect_sym(";", "DEFAULT")?;
        return Ok((NoRuleFired::HoldPrevious(0.0), false));
    }
    let value = if p.kw("NAN") {
        f64::NAN
    } else {
        p.number("DEFAULT")?
    };
    let nc = if p.sym("|") {
        if !p.kw("NC") {
            return Err(p.err("DEFAULT", "NC after `|`"));
        }
        true
    } else {
        false
    };
    p.expect_sym(";", "DEFAULT")?;
    if value.is_nan() {
        if nc {
            return Err(FormatError::unsupported(
                F,
                at.line,
                at.col,
                "DEFAULT := nan | NC",
                "fuzzylite keeps the last value and gives NaN before the first; the engine has no such policy",
            ));
        }
        return Ok((NoRuleFired::Error, false));
    }
    Ok((NoRuleFired::Default(value), nc))
}

/// `TERM name := shape;` after `TERM`: the name and the shape. Shapes: IEC point lists and
/// singletons, fuzzylite's term classes, jFuzzyLogic's functions.
fn term_def<'s>(
    p: &mut P<'s>,
    var: &str,
    output: bool,
) -> Result<(&'s str, Mf<'static, f64>), FormatError> {
    let (tname, _) = p.ident("TERM", "a term name")?;
    p.expect_sym(":=", "TERM")?;
    let at = p.peek();
    let construct = format!("term `{tname}` of `{var}`");
    let mf = match at.tok {
        Tok::Num(x) => {
            p.bump();
            Mf::Singleton { value: x }
        }
        Tok::Sym("(") => Mf::PiecewiseLinear {
            points: Seq::Owned(point_list(p)?),
        },
        Tok::Ident(w) => {
            let shape_err = |e: ShapeError| match e {
                ShapeError::Syntax(expected, found) => {
                    FormatError::syntax(F, at.line, at.col, &construct, expected, found)
                }
                ShapeError::Unsupported(what, why) => FormatError::unsupported(
                    F,
                    at.line,
                    at.col,
                    format!("{what} in {construct}"),
                    why,
                ),
            };
            if let Some(e) = shapes::refused(w) {
                return Err(shape_err(e));
            }
            let Some(vocabulary) = shapes::vocabulary(w) else {
                return Err(p.unsup(
                    &format!("membership function `{w}` of term `{tname}`"),
                    "not a point list, a singleton, a fuzzylite term class or a jFuzzyLogic function",
                ));
            };
            p.bump();
            let params = if p.peek().tok == Tok::Sym("(") {
                // jFuzzyLogic's `singletons (x, y) ..`, fuzzylite's `Discrete` as points.
                point_list(p)?
                    .into_iter()
                    .flat_map(|(x, y)| [x, y])
                    .collect()
            } else {
                parameters(p, &construct)?
            };
            match vocabulary {
                Vocabulary::Fuzzylite => shapes::fuzzylite(w, &params),
                Vocabulary::JFuzzyLogic => shapes::jfuzzylogic(w, &params, !output),
            }
            .map_err(shape_err)?
        }
        _ => return Err(p.err("TERM", "a number, a list of points or a shape name")),
    };
    p.expect_sym(";", "TERM")?;
    Ok((tname, mf))
}

/// `(x, y) (x, y) ..` at `(`.
fn point_list(p: &mut P<'_>) -> Result<Vec<(f64, f64)>, FormatError> {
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
    Ok(pts)
}

/// The numbers of a named shape, up to `;` (`inf`, `-inf` and `nan` as fuzzylite writes them).
fn parameters(p: &mut P<'_>, construct: &str) -> Result<Vec<f64>, FormatError> {
    let mut out = Vec::new();
    loop {
        match p.peek().tok {
            Tok::Num(v) => out.push(v),
            Tok::Ident(w) if w.eq_ignore_ascii_case("inf") => out.push(f64::INFINITY),
            Tok::Ident(w) if w.eq_ignore_ascii_case("nan") => {
                return Err(p.err(construct, "a number (not nan)"));
            }
            Tok::Ident(_) => {
                return Err(p.unsup(construct, "variables in place of numbers are not supported"));
            }
            _ => return Ok(out),
        }
        if out.len() > MAX_ITEMS {
            return Err(p.unsup(construct, "too many parameters"));
        }
        p.bump();
    }
}

/// A `RULEBLOCK` (after the keyword): its operators and the token ranges of its rules. A rule
/// ends at `;` or, as fuzzylite writes them, where the next `RULE` or `END_RULEBLOCK` starts.
fn rule_block(p: &mut P<'_>, line: usize, raw: &mut Raw<'_>) -> Result<(), FormatError> {
    if matches!(p.peek().tok, Tok::Ident(w) if !is_reserved(w))
        && p.toks.get(p.pos + 1).is_none_or(|t| t.tok != Tok::Sym(":"))
    {
        p.bump(); // the name (optional: fuzzylite writes blocks without one)
    }
    let (mut and, mut or, mut act, mut accu) = (None, None, None, None);
    let norm = |p: &mut P<'_>, key: &str| -> Result<Option<&'static str>, FormatError> {
        p.expect_sym(":", key)?;
        let (m, mt) = p.ident(key, "an operator name")?;
        p.expect_sym(";", key)?;
        if m.eq_ignore_ascii_case("NONE") {
            return Ok(None);
        }
        let u = m.to_ascii_uppercase();
        let known = [
            "MIN", "PROD", "BDIF", "DPROD", "EPROD", "HPROD", "NMIN", "MAX", "ASUM", "PROBOR",
            "BSUM", "DSUM", "ESUM", "HSUM", "NMAX",
        ];
        let name = known.iter().find(|k| **k == u).copied().ok_or_else(|| {
            FormatError::unsupported(
                F,
                mt.line,
                mt.col,
                format!("{key} : {m}"),
                if key == "OR" { SNORMS } else { TNORMS },
            )
        })?;
        Ok(Some(name))
    };
    while !p.kw("END_RULEBLOCK") {
        let kt = p.peek();
        let bad = |key: &str, m: &str| {
            FormatError::unsupported(
                F,
                kt.line,
                kt.col,
                format!("{key} : {m}"),
                if key == "OR" { SNORMS } else { TNORMS },
            )
        };
        if p.kw("AND") || p.kw("ACT") {
            let key = if matches!(kt.tok, Tok::Ident(w) if w.eq_ignore_ascii_case("AND")) {
                "AND"
            } else {
                "ACT"
            };
            if let Some(m) = norm(p, key)? {
                let t = tnorm_named(m).ok_or_else(|| bad(key, m))?;
                if key == "AND" {
                    and = Some(t);
                } else {
                    act = Some(t);
                }
            }
        } else if p.kw("OR") {
            if let Some(m) = norm(p, "OR")? {
                or = Some(snorm_named(m).ok_or_else(|| bad("OR", m))?);
            }
        } else if p.is_kw("ACCU") {
            accu = blocks_accu(p)?;
            raw.rule_block_accu |= accu.is_some();
        } else if p.is_kw("ENABLED") {
            enabled(p, "RULEBLOCK")?;
        } else if p.kw("RULE") {
            let start = p.pos;
            loop {
                let t = p.peek();
                match t.tok {
                    Tok::Sym(";") => break,
                    Tok::End => return Err(p.err("RULE", "`;` ending the rule")),
                    Tok::Ident(w)
                        if w.eq_ignore_ascii_case("RULE")
                            || w.eq_ignore_ascii_case("END_RULEBLOCK") =>
                    {
                        break;
                    }
                    _ => {
                        p.bump();
                    }
                }
                if p.pos - start > 100_000 {
                    return Err(p.unsup("RULE", "too long"));
                }
            }
            if raw.rule_toks.len() >= MAX_ITEMS {
                return Err(p.unsup("rules", "too many rules"));
            }
            raw.rule_toks.push((start, p.pos));
            p.sym(";");
        } else if let Tok::Ident(w) = kt.tok {
            return Err(p.unsup(
                &format!("`{w}` in RULEBLOCK"),
                "expected AND, OR, ACT, ACCU, RULE or END_RULEBLOCK",
            ));
        } else {
            return Err(p.err("RULEBLOCK", "AND, OR, ACT, ACCU, RULE or END_RULEBLOCK"));
        }
    }
    raw.blocks.push((and, or, act, accu, line));
    Ok(())
}

/// The range declared with the variable (jFuzzyLogic), if any.
fn declared_range(ranges: &[(&str, (f64, f64, usize))], name: &str) -> Option<(f64, f64, usize)> {
    ranges
        .iter()
        .find(|(n, _)| n.eq_ignore_ascii_case(name))
        .map(|&(_, r)| r)
}

/// The input variables, in declaration order.
fn inputs_of<R: Real>(
    fuzz: Vec<RawVar<'_>>,
    names: &[(&str, usize)],
    ranges: &[(&str, (f64, f64, usize))],
) -> Result<Vec<InputVariable<'static, R>>, FormatError> {
    let input = ["input", "FUZZIFY", "VAR_INPUT"];
    each_declared(fuzz, names, ranges, input, |name, v| {
        Ok(InputVariable {
            name: Text::Owned(String::from(name)),
            universe: universe_of::<R>(&v)?,
            terms: Seq::Owned(terms_of(v.terms)),
            out_of_range: OutOfRange::Allow,
        })
    })
}

/// The output variables, in declaration order, each from its `DEFUZZIFY` block (with the
/// range declared in `VAR_OUTPUT` if the block gives none); `rule_block_accu` if a
/// `RULEBLOCK` has an `ACCU` (which then applies to every output).
fn outputs_of<R: Real>(
    defuzz: Vec<RawVar<'_>>,
    names: &[(&str, usize)],
    ranges: &[(&str, (f64, f64, usize))],
    rule_block_accu: bool,
    n_inputs: usize,
) -> Result<Vec<OutputVariable<'static, R>>, FormatError> {
    let output = ["output", "DEFUZZIFY", "VAR_OUTPUT"];
    each_declared(defuzz, names, ranges, output, |_, v| {
        let aggregated = v.accu.is_some() || rule_block_accu;
        output_of::<R>(v, aggregated, n_inputs)
    })
}

/// `build` of each variable declared in `names`, in declaration order, from its block in
/// `blocks` (with the range declared with the variable if the block gives none). `[kind,
/// block, section]` name them in the errors: a declared variable without a block, a block
/// without a declared variable.
fn each_declared<'s, X>(
    blocks: Vec<RawVar<'s>>,
    names: &[(&str, usize)],
    ranges: &[(&str, (f64, f64, usize))],
    [kind, block, section]: [&str; 3],
    mut build: impl FnMut(&str, RawVar<'s>) -> Result<X, FormatError>,
) -> Result<Vec<X>, FormatError> {
    let mut left = blocks;
    let mut built = Vec::new();
    for &(name, line) in names {
        let mut v = var_of(&mut left, name).ok_or_else(|| {
            FormatError::syntax(
                F,
                line,
                1,
                format!("{kind} `{name}`"),
                format!("a {block} block for it"),
                "",
            )
        })?;
        if v.range.is_none() {
            v.range = declared_range(ranges, name);
        }
        built.push(build(name, v)?);
    }
    if let Some(v) = left.first() {
        return Err(FormatError::syntax(
            F,
            v.line,
            1,
            format!("{block} {}", v.name),
            format!("a variable declared in {section}"),
            v.name,
        ));
    }
    Ok(built)
}

/// Sugeno terms of an output defuzzified by `COGS`/`COGSS` without aggregation (fuzzylite's
/// weighted average/sum per rule): numbers are constants, `Linear` gets its constant term.
fn sugeno_terms(v: &mut RawVar<'_>, n_inputs: usize) -> Result<(), FormatError> {
    for (tname, m) in &mut v.terms {
        match m {
            Mf::Singleton { value } => *m = Mf::Constant { value: *value },
            Mf::Constant { .. } => {}
            Mf::Linear { coefficients } => {
                let mut c = coefficients.to_vec();
                if c.len() == n_inputs {
                    c.push(0.0);
                }
                if c.len() != n_inputs + 1 {
                    return Err(FormatError::syntax(
                        F,
                        v.line,
                        1,
                        format!("Linear term `{tname}` of `{}`", v.name),
                        format!("{n_inputs} or {} coefficients", n_inputs + 1),
                        format!("{} coefficients", c.len()),
                    ));
                }
                *m = Mf::Linear {
                    coefficients: Seq::Owned(c),
                };
            }
            _ => {
                return Err(FormatError::unsupported(
                    F,
                    v.line,
                    1,
                    format!(
                        "term `{tname}` of `{}` with METHOD COGS/COGSS and no ACCU",
                        v.name
                    ),
                    "a weighted average or sum per rule needs constant or Linear terms",
                ));
            }
        }
    }
    Ok(())
}

/// The defuzzifier of an output from its `METHOD`; `sugeno` when the output is a weighted
/// average/sum per rule (`COGS`/`COGSS` without `ACCU`).
fn defuzzifier_of(v: &RawVar<'_>, aggregated: bool) -> Result<Defuzzifier, FormatError> {
    let name = v.name;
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
    let singletons = v.terms.iter().all(|t| matches!(t.1, Mf::Singleton { .. }));
    let unsup = |what: String, why: &str| FormatError::unsupported(F, ml, mc, what, why);
    Ok(match m.to_ascii_uppercase().as_str() {
        "COGS" if !aggregated => Defuzzifier::WeightedAverage,
        "COGSS" if !aggregated => Defuzzifier::WeightedSum,
        "COG" if !singletons => Defuzzifier::Centroid,
        "COGS" if singletons => Defuzzifier::Centroid,
        "COG" => {
            return Err(unsup(
                format!("METHOD COG on the singletons of `{name}`"),
                "IEC 61131-7 defuzzifies singletons with COGS",
            ));
        }
        "COGS" => {
            return Err(unsup(
                format!("METHOD COGS on `{name}`"),
                "COGS with ACCU needs singleton terms only (fuzzylite's weighted average grouped by term)",
            ));
        }
        "COGSS" => {
            return Err(unsup(
                format!("METHOD COGSS with ACCU on `{name}`"),
                "fuzzylite's weighted sum grouped by term has no engine defuzzifier",
            ));
        }
        "COA" => Defuzzifier::Bisector,
        "LM" => Defuzzifier::SmallestOfMaximum,
        "RM" => Defuzzifier::LargestOfMaximum,
        "MM" => {
            return Err(unsup(
                format!("METHOD MM of `{name}`"),
                "fuzzylite takes (smallest + largest maximum) / 2 and jFuzzyLogic the mean of its maximising samples; the engine the length-weighted mean of the maxima",
            ));
        }
        _ => {
            return Err(unsup(
                format!("METHOD {m}"),
                "only COG, COGS, COA, LM, RM and fuzzylite's COGSS",
            ));
        }
    })
}

/// An output variable from its `DEFUZZIFY` block; `aggregated` if an `ACCU` applies to it.
fn output_of<R: Real>(
    mut v: RawVar<'_>,
    aggregated: bool,
    n_inputs: usize,
) -> Result<OutputVariable<'static, R>, FormatError> {
    let name = v.name;
    let defuzzifier = defuzzifier_of(&v, aggregated)?;
    if defuzzifier.is_sugeno() {
        sugeno_terms(&mut v, n_inputs)?;
    } else if let Some((tname, _)) = v.terms.iter().find(|t| t.1.is_sugeno()) {
        return Err(FormatError::unsupported(
            F,
            v.line,
            1,
            format!("term `{tname}` of `{name}`"),
            "constant and Linear terms need METHOD COGS or COGSS without ACCU",
        ));
    } else if v.terms.iter().all(|t| matches!(t.1, Mf::Singleton { .. })) {
        let vals: Vec<f64> = v
            .terms
            .iter()
            .filter_map(|t| match t.1 {
                Mf::Singleton { value } => Some(value),
                _ => None,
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
    let universe = universe_of::<R>(&v)?;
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
    let nrf = match nrf {
        NoRuleFired::Default(d) if v.lock_previous => NoRuleFired::HoldPrevious(d),
        NoRuleFired::Error if v.lock_previous => {
            return Err(FormatError::unsupported(
                F,
                v.line,
                1,
                format!("DEFAULT := nan with LOCK : PREVIOUS on `{name}`"),
                "fuzzylite keeps the last value and gives NaN before the first; the engine has no such policy",
            ));
        }
        other => other,
    };
    if let (true, NoRuleFired::Default(d) | NoRuleFired::HoldPrevious(d)) = (v.lock_range, nrf)
        && !(universe.min.to_f64() <= d && d <= universe.max.to_f64())
    {
        return Err(FormatError::unsupported(
            F,
            v.line,
            1,
            format!("LOCK : RANGE on `{name}` with a default outside the range"),
            "fuzzylite clamps the default too; the engine does not",
        ));
    }
    let no_rule_fired = match nrf {
        NoRuleFired::Default(d) => NoRuleFired::Default(R::from_f64(d)),
        NoRuleFired::HoldPrevious(d) => NoRuleFired::HoldPrevious(R::from_f64(d)),
        NoRuleFired::Error => NoRuleFired::Error,
    };
    Ok(OutputVariable {
        name: Text::Owned(String::from(name)),
        universe,
        terms: Seq::Owned(terms_of(v.terms)),
        defuzzifier,
        no_rule_fired,
        clamp_to_universe: v.lock_range,
    })
}

fn var_of<'s>(list: &mut Vec<RawVar<'s>>, name: &str) -> Option<RawVar<'s>> {
    list.iter()
        .position(|v| v.name.eq_ignore_ascii_case(name))
        .map(|i| list.remove(i))
}

/// `ACCU : name;` (at `ACCU`): the aggregation, `None` for fuzzylite's `NONE`.
fn blocks_accu(p: &mut P<'_>) -> Result<Option<SNorm>, FormatError> {
    let kt = p.peek();
    p.expect_kw("ACCU", "ACCU")?;
    p.expect_sym(":", "ACCU")?;
    let (m, _) = p.ident("ACCU", "MAX, BSUM, ASUM, PROBOR, NSUM or NONE")?;
    let s = match m.to_ascii_uppercase().as_str() {
        "NONE" => None,
        "NSUM" => {
            return Err(FormatError::unsupported(
                F,
                kt.line,
                kt.col,
                "ACCU : NSUM",
                "the normalised sum divides by the largest total, which the engine has no norm for",
            ));
        }
        "SUM" => {
            return Err(FormatError::unsupported(
                F,
                kt.line,
                kt.col,
                "ACCU : SUM",
                "jFuzzyLogic's sum is unbounded; the engine's norms stay in [0, 1]",
            ));
        }
        u => Some(snorm_named(u).ok_or_else(|| {
            FormatError::unsupported(F, kt.line, kt.col, format!("ACCU : {m}"), SNORMS)
        })?),
    };
    p.expect_sym(";", "ACCU")?;
    Ok(s)
}

const TNORMS: &str = "only MIN, PROD, BDIF and fuzzylite's DPROD, EPROD, HPROD, NMIN";
const SNORMS: &str = "only MAX, ASUM (PROBOR), BSUM and fuzzylite's DSUM, ESUM, HSUM, NMAX";

/// A t-norm by its FCL name (IEC 61131-7, fuzzylite's additions), upper case.
fn tnorm_named(m: &str) -> Option<TNorm> {
    Some(match m {
        "MIN" => TNorm::Minimum,
        "PROD" => TNorm::AlgebraicProduct,
        "BDIF" => TNorm::BoundedDifference,
        "DPROD" => TNorm::DrasticProduct,
        "EPROD" => TNorm::EinsteinProduct,
        "HPROD" => TNorm::HamacherProduct,
        "NMIN" => TNorm::NilpotentMinimum,
        _ => return None,
    })
}

/// An s-norm by its FCL name (IEC 61131-7, fuzzylite's additions, jFuzzyLogic's `PROBOR`).
fn snorm_named(m: &str) -> Option<SNorm> {
    Some(match m {
        "MAX" => SNorm::Maximum,
        "ASUM" | "PROBOR" => SNorm::AlgebraicSum,
        "BSUM" => SNorm::BoundedSum,
        "DSUM" => SNorm::DrasticSum,
        "ESUM" => SNorm::EinsteinSum,
        "HSUM" => SNorm::HamacherSum,
        "NMAX" => SNorm::NilpotentMaximum,
        _ => return None,
    })
}

/// The FCL name of a t-norm (the inverse of [`tnorm_named`]).
const fn tnorm_name(t: TNorm) -> &'static str {
    match t {
        TNorm::Minimum => "MIN",
        TNorm::AlgebraicProduct => "PROD",
        TNorm::BoundedDifference => "BDIF",
        TNorm::DrasticProduct => "DPROD",
        TNorm::EinsteinProduct => "EPROD",
        TNorm::HamacherProduct => "HPROD",
        TNorm::NilpotentMinimum => "NMIN",
    }
}

/// The FCL name of an s-norm (the inverse of [`snorm_named`]).
const fn snorm_name(s: SNorm) -> &'static str {
    match s {
        SNorm::Maximum => "MAX",
        SNorm::AlgebraicSum => "ASUM",
        SNorm::BoundedSum => "BSUM",
        SNorm::DrasticSum => "DSUM",
        SNorm::EinsteinSum => "ESUM",
        SNorm::HamacherSum => "HSUM",
        SNorm::NilpotentMaximum => "NMAX",
    }
}

/// The De Morgan dual of a t-norm (for a rule block that gives only `AND`).
const fn dual_or(t: TNorm) -> SNorm {
    match t {
        TNorm::Minimum => SNorm::Maximum,
        TNorm::AlgebraicProduct => SNorm::AlgebraicSum,
        TNorm::BoundedDifference => SNorm::BoundedSum,
        TNorm::DrasticProduct => SNorm::DrasticSum,
        TNorm::EinsteinProduct => SNorm::EinsteinSum,
        TNorm::HamacherProduct => SNorm::HamacherSum,
        TNorm::NilpotentMinimum => SNorm::NilpotentMaximum,
    }
}

/// The De Morgan dual of an s-norm (for a rule block that gives only `OR`).
const fn dual_and(s: SNorm) -> TNorm {
    match s {
        SNorm::Maximum => TNorm::Minimum,
        SNorm::AlgebraicSum => TNorm::AlgebraicProduct,
        SNorm::BoundedSum => TNorm::BoundedDifference,
        SNorm::DrasticSum => TNorm::DrasticProduct,
        SNorm::EinsteinSum => TNorm::EinsteinProduct,
        SNorm::HamacherSum => TNorm::HamacherProduct,
        SNorm::NilpotentMaximum => TNorm::NilpotentMinimum,
    }
}

fn terms_of<R: Real>(terms: Vec<(String, Mf<'static, f64>)>) -> Vec<Term<'static, R>> {
    terms
        .into_iter()
        .map(|(name, m)| Term {
            name: Text::Owned(name),
            membership: shapes::cast(&m),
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
    let hedges = hedges(p, |w| {
        inputs[i]
            .terms
            .iter()
            .any(|x| x.name.eq_ignore_ascii_case(w))
    });
    let k = if hedges.last() == Some(&Node::Hedge(crate::operators::Hedge::Any)) && !term_follows(p)
    {
        0 // fuzzylite's `x is any`: the hedge ignores the term
    } else {
        let (t, _) = p.ident(construct, "a term")?;
        let Some(k) = inputs[i]
            .terms
            .iter()
            .position(|x| x.name.eq_ignore_ascii_case(t))
        else {
            p.pos -= 1;
            return Err(p.err(construct, &format!("a term of `{v}`")));
        };
        k
    };
    nodes.push(Node::Is {
        input: i as u8,
        term: k as u8,
    });
    nodes.extend(hedges.iter().rev());
    Ok(())
}

/// `true` if the next token can be a term name.
fn term_follows(p: &P<'_>) -> bool {
    matches!(p.peek().tok, Tok::Ident(w) if !is_reserved(w))
}

/// The words between `IS` and the term: IEC's `NOT`, and fuzzylite's hedges (`very`,
/// `somewhat`, `extremely`, `seldom`, `any`, `not`), as in its rule text. A hedge word
/// directly before the end of the proposition is the term's name instead, when it is not
/// `any` or `not` (fuzzylite's `x is any`, IEC's `x IS NOT`) or when the variable has a term
/// of that name (`is_term`): IEC has no hedges, so its term names come first.
fn hedges(p: &mut P<'_>, is_term: impl Fn(&str) -> bool) -> Vec<Node> {
    let mut out = Vec::new();
    while let Tok::Ident(w) = p.peek().tok {
        let lower = w.to_ascii_lowercase();
        let Some(h) = super::fll::hedge_of(&lower) else {
            break;
        };
        let next = p.toks.get(p.pos + 1).map(|t| t.tok);
        let before_term =
            matches!(next, Some(Tok::Ident(n)) if !is_reserved(n) || n.eq_ignore_ascii_case("NOT"));
        if !(before_term || ((lower == "any" || lower == "not") && !is_term(w))) {
            break;
        }
        out.push(h);
        p.bump();
        if out.len() > 30 {
            break;
        }
    }
    out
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

/// The FCL dialect a file is written in.
///
/// Every dialect writes only what its tool reads with the same meaning; what it cannot hold
/// exactly is an [`ErrorKind::Unsupported`](super::ErrorKind::Unsupported) error naming the
/// construct.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Dialect {
    /// IEC 61131-7: point lists and singletons, `ACCU` in the `RULEBLOCK`.
    #[default]
    Standard,
    /// fuzzylite 6 to 8 (its `FclImporter`): fuzzylite's term classes (`Triangle a b c`, ...),
    /// `ACCU` in each `DEFUZZIFY` block, `DEFAULT := nan` and `v | NC`, `LOCK : RANGE`,
    /// fuzzylite's rule text (hedges, `and`/`or` precedence), Takagi-Sugeno outputs (`COGS`,
    /// `COGSS` without `ACCU`), every norm the engine has.
    Fuzzylite,
    /// jFuzzyLogic: its functions where they equal the engine's shapes (`trian`, `trape`,
    /// `gauss`, `gauss2`, `gbell`, `sigm`), point lists otherwise; `ACCU` in the `RULEBLOCK`.
    JFuzzyLogic,
}

impl Dialect {
    /// The dialect for a name: `"standard"` (or `"iec"`), `"fuzzylite"`, `"jfuzzylogic"`
    /// (case-insensitive).
    pub fn from_name(name: &str) -> Option<Self> {
        match name.to_ascii_lowercase().as_str() {
            "standard" | "iec" | "iec61131-7" => Some(Self::Standard),
            "fuzzylite" => Some(Self::Fuzzylite),
            "jfuzzylogic" => Some(Self::JFuzzyLogic),
            _ => None,
        }
    }

    /// The name [`from_name`](Self::from_name) reads.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Standard => "standard",
            Self::Fuzzylite => "fuzzylite",
            Self::JFuzzyLogic => "jfuzzylogic",
        }
    }
}

/// Writes a definition as an FCL file in the standard dialect (point-list and singleton
/// shapes only); see [`write_dialect`].
///
/// # Errors
/// [`ErrorKind::Unsupported`](super::ErrorKind::Unsupported) naming the first construct FCL
/// cannot hold exactly (see the module docs), or a definition error.
pub fn write<R: Real>(def: &Definition<'_, R>) -> Result<String, FormatError> {
    write_dialect(def, Dialect::Standard)
}

/// Writes a definition as an FCL file in `dialect`.
///
/// # Errors
/// [`ErrorKind::Unsupported`](super::ErrorKind::Unsupported) naming the first construct the
/// dialect cannot hold exactly, or a definition error.
pub fn write_dialect<R: Real>(
    def: &Definition<'_, R>,
    dialect: Dialect,
) -> Result<String, FormatError> {
    use core::fmt::Write;
    crate::system::FuzzySystem::new(def.clone())
        .map_err(|e| FormatError::definition(F, 0, "system", e))?;
    ident(&def.name, &|| String::from("system name"))?;
    let ops = block_operators(def, dialect)?;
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
    for v in def.inputs.iter() {
        fuzzify_text(&mut s, v, dialect)?;
    }
    for (o, v) in def.outputs.iter().enumerate() {
        if dialect == Dialect::Fuzzylite {
            fuzzylite6_singletons(def, o)?;
        }
        defuzzify_text(&mut s, v, def.operators.aggregation, dialect)?;
    }
    let _ = writeln!(s, "\nRULEBLOCK rules");
    for line in &ops {
        let _ = writeln!(s, "    {line}");
    }
    for (r, rule) in def.rules.iter().enumerate() {
        let _ = writeln!(s, "    {}", rule_line(def, r, rule, dialect)?);
    }
    let _ = writeln!(s, "END_RULEBLOCK\n\nEND_FUNCTION_BLOCK");
    Ok(s)
}

/// fuzzylite reads singletons with `METHOD : COGS` and an `ACCU` as its `WeightedAverage` with
/// that aggregation. fuzzylite 7 merges the activations of one term with the aggregation, as
/// the engine and IEC 61131-7 do; fuzzylite 6 (checked with its command-line tool, 6.0)
/// ignores the aggregation and weighs every rule's activation on its own. The two agree, and
/// so the file means the same in both, when no term of the output is concluded twice.
fn fuzzylite6_singletons<R: Real>(def: &Definition<'_, R>, o: usize) -> Result<(), FormatError> {
    let v = &def.outputs[o];
    let singletons = !v.terms.is_empty()
        && v.terms
            .iter()
            .all(|t| matches!(t.membership, Mf::Singleton { .. }));
    if !singletons || v.defuzzifier != Defuzzifier::Centroid {
        return Ok(());
    }
    let mut seen: Vec<u8> = Vec::new();
    for rule in def.rules.iter() {
        for c in rule
            .consequents
            .iter()
            .filter(|c| usize::from(c.output) == o)
        {
            if seen.contains(&c.term) {
                return Err(wunsup(
                    format!(
                        "term `{}` of `{}` concluded by two rules (singletons with COGS and ACCU)",
                        v.terms[usize::from(c.term)].name,
                        v.name
                    ),
                    "fuzzylite 6 weighs every rule's activation of a singleton on its own \
                     (fuzzylite 7 and the engine merge them with the aggregation)",
                ));
            }
            seen.push(c.term);
        }
    }
    Ok(())
}

/// An FCL name: letters, digits and `_`, not a keyword.
fn ident(s: &str, what: &dyn Fn() -> String) -> Result<(), FormatError> {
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
}

/// The operator lines of the rule block.
fn block_operators<R: Real>(
    def: &Definition<'_, R>,
    dialect: Dialect,
) -> Result<Vec<String>, FormatError> {
    let ops = def.operators;
    if dialect == Dialect::Fuzzylite {
        // fuzzylite has every norm of the engine; ACCU goes into the DEFUZZIFY blocks.
        return Ok(vec![
            format!("AND : {};", tnorm_name(ops.conjunction)),
            format!("OR : {};", snorm_name(ops.disjunction)),
            format!("ACT : {};", tnorm_name(ops.implication)),
        ]);
    }
    let and = match ops.conjunction {
        TNorm::Minimum | TNorm::AlgebraicProduct | TNorm::BoundedDifference => {
            tnorm_name(ops.conjunction)
        }
        t => {
            return Err(wunsup(
                format!("conjunction {t:?}"),
                "FCL's AND is MIN, PROD or BDIF",
            ));
        }
    };
    let or = match ops.disjunction {
        SNorm::Maximum | SNorm::AlgebraicSum | SNorm::BoundedSum => snorm_name(ops.disjunction),
        s => {
            return Err(wunsup(
                format!("disjunction {s:?}"),
                "FCL's OR is MAX, ASUM or BSUM",
            ));
        }
    };
    let act = match ops.implication {
        TNorm::Minimum | TNorm::AlgebraicProduct => tnorm_name(ops.implication),
        t => {
            return Err(wunsup(
                format!("implication {t:?}"),
                "FCL's ACT is MIN or PROD",
            ));
        }
    };
    let accu = match (ops.aggregation, dialect) {
        (SNorm::Maximum | SNorm::BoundedSum, _) => snorm_name(ops.aggregation),
        (SNorm::AlgebraicSum, Dialect::JFuzzyLogic) => "PROBOR",
        (s, _) => {
            return Err(wunsup(
                format!("aggregation {s:?}"),
                "FCL's ACCU is MAX or BSUM (and jFuzzyLogic's PROBOR)",
            ));
        }
    };
    Ok(vec![
        format!("AND : {and};"),
        format!("OR : {or};"),
        format!("ACT : {act};"),
        format!("ACCU : {accu};"),
    ])
}

/// The text after `TERM name :=` in `dialect`; `input` for the terms of an input.
fn shape_text<R: Real>(
    m: &Mf<'_, R>,
    construct: &dyn Fn() -> String,
    dialect: Dialect,
    input: bool,
) -> Result<String, FormatError> {
    let list = |pts: &[(R, R)]| {
        pts.iter()
            .map(|&(x, y)| format!("({}, {})", n(x), n(y)))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let join = |p: &[R]| p.iter().map(|&x| n(x)).collect::<Vec<_>>().join(" ");
    match dialect {
        Dialect::Fuzzylite => match m {
            Mf::Singleton { value } if !input => Ok(n(*value)),
            Mf::Singleton { .. } => Err(wunsup(
                construct(),
                "fuzzylite has no singleton term for an input (a number is a constant function there)",
            )),
            Mf::Constant { value } => Ok(n(*value)),
            Mf::PiecewiseLinear { points } => {
                if points.windows(2).any(|w| w[0].0 == w[1].0) {
                    return Err(wunsup(
                        construct(),
                        "a vertical edge (repeated x): fuzzylite takes the last point, the engine the largest degree",
                    ));
                }
                Ok(list(points))
            }
            _ => super::fll::term_text(m, construct).map_err(|mut e| {
                e.format = F;
                e
            }),
        },
        Dialect::JFuzzyLogic => match *m {
            Mf::Triangle { left, peak, right } => {
                Ok(format!("trian {}", join(&[left, peak, right])))
            }
            Mf::Trapezoid { a, b, c, d }
                if a.is_finite() && d.is_finite() && (!input || (a < b && c < d)) =>
            {
                Ok(format!("trape {}", join(&[a, b, c, d])))
            }
            Mf::Gaussian { mean, sigma } => Ok(format!("gauss {}", join(&[mean, sigma]))),
            Mf::Gaussian2 {
                mean1,
                sigma1,
                mean2,
                sigma2,
            } if mean1 <= mean2 => Ok(format!("gauss2 {}", join(&[mean1, sigma1, mean2, sigma2]))),
            Mf::Bell {
                center,
                width,
                slope,
            } if slope >= R::ZERO => Ok(format!("gbell {}", join(&[width, slope, center]))),
            Mf::Sigmoid { center, slope } => Ok(format!("sigm {}", join(&[slope, center]))),
            _ => standard_shape(m, construct, &list),
        },
        Dialect::Standard => standard_shape(m, construct, &list),
    }
}

/// Writes a point list.
type PointList<'f, R> = dyn Fn(&[(R, R)]) -> String + 'f;

fn standard_shape<R: Real>(
    m: &Mf<'_, R>,
    construct: &dyn Fn() -> String,
    list: &PointList<'_, R>,
) -> Result<String, FormatError> {
    match points(m) {
        Some(Err(v)) => Ok(n(v)),
        Some(Ok(pts)) => Ok(list(&pts)),
        None => Err(wunsup(
            construct(),
            "FCL has point lists and singletons only",
        )),
    }
}

fn fuzzify_text<R: Real>(
    s: &mut String,
    v: &InputVariable<'_, R>,
    dialect: Dialect,
) -> Result<(), FormatError> {
    use core::fmt::Write;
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
    terms_text(s, &v.name, &v.terms, dialect, true)?;
    let _ = writeln!(
        s,
        "    RANGE := ({} .. {});",
        n(v.universe.min),
        n(v.universe.max)
    );
    let _ = writeln!(s, "END_FUZZIFY");
    Ok(())
}

/// The `TERM name := shape;` lines of a FUZZIFY (`input`) or DEFUZZIFY block.
fn terms_text<R: Real>(
    s: &mut String,
    variable: &str,
    terms: &[Term<'_, R>],
    dialect: Dialect,
    input: bool,
) -> Result<(), FormatError> {
    use core::fmt::Write;
    for t in terms {
        ident(&t.name, &|| format!("term `{}`", t.name))?;
        let construct = || format!("term `{}` of `{variable}`", t.name);
        let shape = shape_text(&t.membership, &construct, dialect, input)?;
        let _ = writeln!(s, "    TERM {} := {shape};", t.name);
    }
    Ok(())
}

fn defuzzify_text<R: Real>(
    s: &mut String,
    v: &OutputVariable<'_, R>,
    aggregation: SNorm,
    dialect: Dialect,
) -> Result<(), FormatError> {
    use core::fmt::Write;
    let singletons = v
        .terms
        .iter()
        .all(|t| matches!(t.membership, Mf::Singleton { .. }));
    let vals: Vec<R> = v
        .terms
        .iter()
        .filter_map(|t| match t.membership {
            Mf::Singleton { value } => Some(value),
            _ => None,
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
    if !singletons && !vals.is_empty() && dialect == Dialect::Fuzzylite {
        return Err(wunsup(
            format!("singletons with other shapes in `{}`", v.name),
            "fuzzylite reads a number as a constant function, which is a singleton only under COGS",
        ));
    }
    let fuzzylite = dialect == Dialect::Fuzzylite;
    let method = match v.defuzzifier {
        Defuzzifier::Centroid if singletons => "COGS",
        Defuzzifier::Centroid => "COG",
        Defuzzifier::Bisector => "COA",
        Defuzzifier::SmallestOfMaximum => "LM",
        Defuzzifier::LargestOfMaximum => "RM",
        Defuzzifier::WeightedAverage if fuzzylite => "COGS",
        Defuzzifier::WeightedSum if fuzzylite => "COGSS",
        d => {
            return Err(wunsup(
                format!("defuzzifier {d:?} of `{}`", v.name),
                if fuzzylite {
                    "fuzzylite's MeanOfMaximum is (smallest + largest) / 2, the engine's the length-weighted mean"
                } else {
                    "FCL has COG, COGS, COA, LM and RM (fuzzylite's dialect also COGS and COGSS for Sugeno outputs)"
                },
            ));
        }
    };
    let default = match v.no_rule_fired {
        NoRuleFired::Default(d) => n(d),
        NoRuleFired::HoldPrevious(d) if fuzzylite => format!("{} | NC", n(d)),
        NoRuleFired::Error if fuzzylite => String::from("nan"),
        NoRuleFired::HoldPrevious(d) if d == R::ZERO => String::from("NC"),
        p => {
            return Err(wunsup(
                format!("no-rule policy {p:?} of `{}`", v.name),
                "FCL has DEFAULT := value and NC (hold, starting at 0)",
            ));
        }
    };
    // Without fuzzylite's `LOCK : RANGE`, clamping is not written: a Mamdani output (the only
    // kind the other dialects hold) is defuzzified within its range anyway.
    let _ = writeln!(s, "\nDEFUZZIFY {}", v.name);
    terms_text(s, &v.name, &v.terms, dialect, false)?;
    let _ = writeln!(s, "    METHOD : {method};");
    if fuzzylite && !v.defuzzifier.is_sugeno() {
        let _ = writeln!(s, "    ACCU : {};", snorm_name(aggregation));
    }
    let _ = writeln!(s, "    DEFAULT := {default};");
    if v.clamp_to_universe && fuzzylite {
        let _ = writeln!(s, "    LOCK : RANGE;");
    }
    let _ = writeln!(
        s,
        "    RANGE := ({} .. {});",
        n(v.universe.min),
        n(v.universe.max)
    );
    let _ = writeln!(s, "END_DEFUZZIFY");
    Ok(())
}

/// One `RULE n : ...;` line.
fn rule_line<R: Real>(
    def: &Definition<'_, R>,
    r: usize,
    rule: &Rule<'_, R>,
    dialect: Dialect,
) -> Result<String, FormatError> {
    let syntax = if dialect == Dialect::Fuzzylite {
        &rule_text::FCL_FUZZYLITE
    } else {
        &rule_text::FCL_IEC
    };
    Ok(format!(
        "RULE {} : {};",
        r + 1,
        rule_text(syntax, def, r, rule)?
    ))
}
