//! fuzzylite Language (FLL) files, as fuzzylite 6 writes them (fuzzylite 5 keys read too).
//!
//! ```text
//! Engine: tipper
//! InputVariable: service
//!   enabled: true
//!   range: 0 10
//!   lock-range: false
//!   term: poor Triangle 0 0 5
//!   term: good Trapezoid 0 5 10 10
//! OutputVariable: tip
//!   enabled: true
//!   range: 0 30
//!   lock-range: false
//!   aggregation: Maximum
//!   defuzzifier: Centroid 100
//!   default: nan
//!   lock-previous: false
//!   term: cheap Triangle 0 5 10
//!   term: generous Triangle 20 25 30
//! RuleBlock: mamdani
//!   enabled: true
//!   conjunction: Minimum
//!   disjunction: Maximum
//!   implication: Minimum
//!   activation: General
//!   rule: if service is poor then tip is cheap
//!   rule: if service is very good then tip is generous with 0.5
//! ```
//!
//! # Mapping
//! | FLL | engine | notes |
//! |---|---|---|
//! | `Triangle a b c`, `Trapezoid a b c d`, `Rectangle s e`, `Ramp s e` | same names | `-inf`/`inf` trapezoid shoulders allowed |
//! | `Gaussian mean sd`, `GaussianProduct m1 s1 m2 s2`, `Bell c w s` | `Gaussian`, `Gaussian2`, `Bell` | |
//! | `Sigmoid c s`, `SigmoidDifference l r f rt`, `SigmoidProduct l r f rt` | `Sigmoid`, `SigmoidDifference`, `SigmoidProduct` | (left, rising, falling, right) = (center1, slope1, slope2, center2) |
//! | `SShape s e`, `ZShape s e`, `PiShape a b c d` | same | `s >= e` (or `a >= b`, `c >= d`): error — fuzzylite steps at the start, MATLAB (and the engine) at the midpoint |
//! | `Discrete x1 y1 x2 y2 ..` | `PiecewiseLinear` | repeated `x`: error (fuzzylite takes the last point, the engine the largest degree) |
//! | `Constant v`, `Linear c1 .. cn [c0]` | `Constant`, `Linear` | a missing constant is 0 |
//! | a last extra parameter (height) | — | 1 is accepted; any other height: error |
//! | `Spike`, `Concave`, `Cosine`, `Binary`, `Function`, `SemiEllipse`, `Arc`, ... | — | error naming the class |
//! | — | `Singleton` | write error |
//! | T-norms `Minimum`, `AlgebraicProduct`, `BoundedDifference`, `DrasticProduct`, `EinsteinProduct`, `HamacherProduct`, `NilpotentMinimum` | same names | |
//! | S-norms `Maximum`, `AlgebraicSum`, `BoundedSum`, `DrasticSum`, `EinsteinSum`, `HamacherSum`, `NilpotentMaximum` | same names | `NormalizedSum`, `UnboundedSum`: error |
//! | `aggregation:` (`accumulation:`) per output | `Operators::aggregation` | Mamdani outputs must agree; Sugeno outputs need `none` |
//! | `implication:` (or fuzzylite 5 `activation: <TNorm>`) | `Operators::implication` | `none` is written for systems without Mamdani outputs |
//! | `activation: General` | — | other activation methods: error |
//! | `defuzzifier: Centroid N`, `Bisector N`, `SmallestOfMaximum N`, `LargestOfMaximum N` | same, `resolution = N` | all outputs must agree on `N` (no `N`: fuzzylite's 100) |
//! | `MeanOfMaximum` | — | error: fuzzylite takes (smallest + largest)/2, the engine the length-weighted mean of the maxima |
//! | `WeightedAverage`, `WeightedSum` (`TakagiSugeno`/`Automatic`) | same | `Tsukamoto`: error |
//! | `default: v`, `lock-previous: false` / `true` | `NoRuleFired::Default(v)` / `HoldPrevious(v)` | |
//! | `default: nan`, `lock-previous: false` | `NoRuleFired::Error` | fuzzylite outputs NaN; the engine reports [`FuzzyError::NoRuleFired`](crate::FuzzyError::NoRuleFired). With `lock-previous: true`: error |
//! | input `lock-range: true` / `false` | `OutOfRange::Clamp` / `Allow` | `Reject`: write error |
//! | output `lock-range` | `clamp_to_universe` | with a default outside the range: error (fuzzylite clamps it) |
//! | `enabled: false` | — | error |
//! | hedges `not`, `very`, `somewhat`, `seldom`, `any` | `Node::Not`, `Hedge::Very`, `Somewhat`, `Seldom`, `Any` | `x is any` reads as the first term under `Any` |
//! | hedge `extremely` | `Hedge::Intensify` | the engine's `Hedge::Extremely` (cube): write error |
//! | hedges in a consequent | — | error: fuzzylite applies them to the activation degree, the engine to the term's membership |
//! | `rule: if .. then .. with w` | `Rule` with weight `w` | `and` binds tighter than `or`, as in fuzzylite; NOT or a hedge over a parenthesised expression: write error |
//! | several `RuleBlock`s | one rule list | their connectives must agree |
//!
//! Rule-block names and `description:` lines are not kept.

// File parsing is not a hot path; the error carries owned text for its message.
#![allow(clippy::result_large_err)]

use alloc::string::String;
use alloc::vec::Vec;
use alloc::{format, vec};

use super::rule_text::{self, rule_text};
use super::shapes;
use super::{
    FormatError, MAX_ITEMS, check_text, col, excerpt, num, parse_num, validate, without_bom, words,
};
use crate::defuzz::Defuzzifier;
use crate::membership::MembershipFunction as Mf;
use crate::operators::{Hedge, SNorm, TNorm};
use crate::real::Real;
use crate::rule::{Consequent, Node, Rule};
use crate::seq::{Seq, Text};
use crate::system::{Definition, Operators};
use crate::variable::{InputVariable, NoRuleFired, OutOfRange, OutputVariable, Term, Universe};

const F: &str = "fll";

fn syn(line: usize, column: usize, construct: &str, expected: &str, found: &str) -> FormatError {
    FormatError::syntax(F, line, column, construct, expected, excerpt(found))
}

fn unsup(line: usize, column: usize, construct: &str, reason: &str) -> FormatError {
    FormatError::unsupported(F, line, column, construct, reason)
}

#[derive(Clone, Copy)]
struct Kv<'t> {
    line: usize,
    text: &'t str,
    key: &'t str,
    value: &'t str,
    /// Byte offset of the value in `text`.
    voff: usize,
}

impl Kv<'_> {
    fn vcol(&self) -> usize {
        col(self.text, self.voff)
    }
    fn at(&self, off_in_value: usize) -> usize {
        col(self.text, self.voff + off_in_value)
    }
}

fn lines(text: &str) -> Result<Vec<Kv<'_>>, FormatError> {
    let mut out = Vec::new();
    for (i, raw) in text.split('\n').enumerate() {
        let ln = i + 1;
        let line = raw.strip_suffix('\r').unwrap_or(raw);
        let content = line.find('#').map_or(line, |h| &line[..h]);
        if content.trim().is_empty() {
            continue;
        }
        let Some(colon) = content.find(':') else {
            let lead = content.len() - content.trim_start().len();
            return Err(syn(
                ln,
                col(line, lead),
                "line",
                "`key: value`",
                content.trim(),
            ));
        };
        let key = content[..colon].trim();
        let after = &content[colon + 1..];
        let lead = after.len() - after.trim_start().len();
        if out.len() >= 4 * MAX_ITEMS {
            return Err(unsup(ln, 1, "file", "too many lines"));
        }
        out.push(Kv {
            line: ln,
            text: line,
            key,
            value: after.trim(),
            voff: colon + 1 + lead,
        });
    }
    Ok(out)
}

fn boolean(kv: &Kv<'_>) -> Result<bool, FormatError> {
    match kv.value {
        "true" => Ok(true),
        "false" => Ok(false),
        v => Err(syn(kv.line, kv.vcol(), kv.key, "`true` or `false`", v)),
    }
}

fn enabled(kv: &Kv<'_>, what: &str) -> Result<(), FormatError> {
    if boolean(kv)? {
        Ok(())
    } else {
        Err(unsup(
            kv.line,
            kv.vcol(),
            &format!("`enabled: false` on {what}"),
            "disabled variables and rule blocks",
        ))
    }
}

fn range(kv: &Kv<'_>) -> Result<(f64, f64), FormatError> {
    let ws = words(kv.value);
    if ws.len() != 2 {
        return Err(syn(
            kv.line,
            kv.vcol(),
            "range",
            "two numbers `min max`",
            kv.value,
        ));
    }
    let a = parse_num(ws[0].1)
        .ok_or_else(|| syn(kv.line, kv.at(ws[0].0), "range", "a number", ws[0].1))?;
    let b = parse_num(ws[1].1)
        .ok_or_else(|| syn(kv.line, kv.at(ws[1].0), "range", "a number", ws[1].1))?;
    Ok((a, b))
}

fn tnorm(kv: &Kv<'_>) -> Result<Option<TNorm>, FormatError> {
    Ok(Some(match kv.value {
        "none" | "" => return Ok(None),
        "Minimum" => TNorm::Minimum,
        "AlgebraicProduct" => TNorm::AlgebraicProduct,
        "BoundedDifference" => TNorm::BoundedDifference,
        "DrasticProduct" => TNorm::DrasticProduct,
        "EinsteinProduct" => TNorm::EinsteinProduct,
        "HamacherProduct" => TNorm::HamacherProduct,
        "NilpotentMinimum" => TNorm::NilpotentMinimum,
        v => {
            return Err(unsup(
                kv.line,
                kv.vcol(),
                &format!("T-norm `{v}`"),
                "not one of Minimum, AlgebraicProduct, BoundedDifference, DrasticProduct, EinsteinProduct, HamacherProduct, NilpotentMinimum",
            ));
        }
    }))
}

fn snorm(kv: &Kv<'_>) -> Result<Option<SNorm>, FormatError> {
    Ok(Some(match kv.value {
        "none" | "" => return Ok(None),
        "Maximum" => SNorm::Maximum,
        "AlgebraicSum" => SNorm::AlgebraicSum,
        "BoundedSum" => SNorm::BoundedSum,
        "DrasticSum" => SNorm::DrasticSum,
        "EinsteinSum" => SNorm::EinsteinSum,
        "HamacherSum" => SNorm::HamacherSum,
        "NilpotentMaximum" => SNorm::NilpotentMaximum,
        v => {
            return Err(unsup(
                kv.line,
                kv.vcol(),
                &format!("S-norm `{v}`"),
                "not one of Maximum, AlgebraicSum, BoundedSum, DrasticSum, EinsteinSum, HamacherSum, NilpotentMaximum",
            ));
        }
    }))
}

const fn tnorm_name(t: TNorm) -> &'static str {
    match t {
        TNorm::Minimum => "Minimum",
        TNorm::AlgebraicProduct => "AlgebraicProduct",
        TNorm::BoundedDifference => "BoundedDifference",
        TNorm::DrasticProduct => "DrasticProduct",
        TNorm::EinsteinProduct => "EinsteinProduct",
        TNorm::HamacherProduct => "HamacherProduct",
        TNorm::NilpotentMinimum => "NilpotentMinimum",
    }
}

const fn snorm_name(s: SNorm) -> &'static str {
    match s {
        SNorm::Maximum => "Maximum",
        SNorm::AlgebraicSum => "AlgebraicSum",
        SNorm::BoundedSum => "BoundedSum",
        SNorm::DrasticSum => "DrasticSum",
        SNorm::EinsteinSum => "EinsteinSum",
        SNorm::HamacherSum => "HamacherSum",
        SNorm::NilpotentMaximum => "NilpotentMaximum",
    }
}

/// A term as read; `Linear` coefficients are completed once the inputs are known.
struct RawTerm<T: 'static> {
    term: Term<'static, T>,
    line: usize,
}

fn term<T: Real>(kv: &Kv<'_>, var: &str) -> Result<RawTerm<T>, FormatError> {
    let ws = words(kv.value);
    if ws.len() < 2 {
        return Err(syn(
            kv.line,
            kv.vcol(),
            "term",
            "`name Class parameters`",
            kv.value,
        ));
    }
    let name = ws[0].1;
    let class = ws[1].1;
    let construct = format!("term `{name}` of `{var}`");
    if ws.len() - 2 > MAX_ITEMS {
        return Err(unsup(kv.line, kv.vcol(), &construct, "too many parameters"));
    }
    let pc = kv.at(ws[1].0);
    if !shapes::is_class(class) {
        return Err(unsup(
            kv.line,
            pc,
            &format!("term class `{class}`"),
            shapes::NOT_A_CLASS,
        ));
    }
    // After the class, so that a class with non-numeric parameters (`Function`) is named.
    let mut p = Vec::with_capacity(ws.len() - 2);
    for &(o, w) in &ws[2..] {
        let v = parse_num(w)
            .filter(|v| !v.is_nan())
            .ok_or_else(|| syn(kv.line, kv.at(o), &construct, "a number", w))?;
        p.push(v);
    }
    let height_ok = |h: f64| -> Result<(), FormatError> {
        if (h - 1.0).abs() == 0.0 {
            Ok(())
        } else {
            Err(unsup(
                kv.line,
                pc,
                &format!("height {h} of {construct}"),
                "the engine's terms have height 1",
            ))
        }
    };
    // Fixed parameter counts; one more is the height.
    if shapes::has_height(class, p.len())
        && let Some(h) = p.pop()
    {
        height_ok(h)?;
    }
    if let Some(fixed) = shapes::arity(class)
        && p.len() != fixed
    {
        return Err(syn(
            kv.line,
            pc,
            &construct,
            &format!("{fixed} parameters for {class}"),
            &format!("{} parameters", p.len()),
        ));
    }
    if let Some((_, _, what)) = shapes::step(class, &p) {
        return Err(unsup(
            kv.line,
            pc,
            &format!("{class} {construct} with {what}"),
            "fuzzylite steps at the start, MATLAB and the engine at the midpoint",
        ));
    }
    // The x values are compared in the definition's number type, where two can round to one.
    let membership = shapes::cast::<T>(&shapes::shape(class, p));
    if let Mf::PiecewiseLinear { points } = &membership
        && shapes::repeated_x(points)
    {
        return Err(unsup(
            kv.line,
            pc,
            &format!("repeated x in {construct}"),
            "fuzzylite takes the last point at a repeated x, the engine the largest degree",
        ));
    }
    let term = Term {
        name: Text::Owned(String::from(name)),
        membership,
    };
    if !matches!(term.membership, Mf::Linear { .. }) {
        term.check(var)
            .map_err(|e| FormatError::definition(F, kv.line, construct.clone(), e))?;
    }
    Ok(RawTerm {
        term,
        line: kv.line,
    })
}

/// A rule block's conjunction, disjunction and implication, as written (`none`: `None`).
type Connectives = (Option<TNorm>, Option<SNorm>, Option<TNorm>);

/// One `RuleBlock:` section: its connectives, its line and its `rule:` lines (parsed once
/// every variable is known).
struct Block<'t> {
    connectives: Connectives,
    line: usize,
    rules: Vec<Kv<'t>>,
}

/// The lines of one `InputVariable:`/`OutputVariable:` section, as read (the output keys stay
/// at their defaults on an input).
struct VarLines<T: 'static> {
    /// `(min, max)` and the line of `range:`.
    range: Option<((f64, f64), usize)>,
    terms: Vec<RawTerm<T>>,
    lock_range: bool,
    /// The value of `default:`, its line and column.
    default: Option<(f64, usize, usize)>,
    lock_previous: bool,
    /// The defuzzifier and its resolution `N`, if written.
    defuzzifier: Option<(Defuzzifier, Option<usize>)>,
    aggregation: Option<SNorm>,
}

/// What an output says for the whole system (its aggregation and resolution, checked across
/// outputs), and where.
struct OutputMeta {
    aggregation: Option<SNorm>,
    resolution: Option<usize>,
    /// The line of `OutputVariable:`.
    line: usize,
    sugeno: bool,
    /// The line of each term, in term order.
    term_lines: Vec<usize>,
}

/// The sections of a file as read, in file order; the rules are parsed from it once every
/// variable is known.
struct Sections<'t, T: 'static> {
    name: String,
    inputs: Vec<InputVariable<'static, T>>,
    outputs: Vec<OutputVariable<'static, T>>,
    /// One per output, in output order (inputs and outputs may interleave in the file).
    meta: Vec<OutputMeta>,
    blocks: Vec<Block<'t>>,
}

/// Reads an FLL file.
///
/// # Errors
/// A [`FormatError`] with the line and column of a syntax error, naming an unsupported
/// construct, or carrying the engine's error for an invalid system.
pub fn read(text: &str) -> Result<Definition<'static, f64>, FormatError> {
    read_as(text)
}

/// Reads an FLL file into a definition of any precision.
///
/// # Errors
/// As [`read`].
pub fn read_as<T: Real>(text: &str) -> Result<Definition<'static, T>, FormatError> {
    read_unmarked(without_bom(text))
}

/// [`read_as`] of text whose byte-order mark, if it had one, is skipped already
/// ([`Format::load`](super::Format::load)).
pub(crate) fn read_unmarked<T: Real>(text: &str) -> Result<Definition<'static, T>, FormatError> {
    check_text(F, text)?;
    let kvs = lines(text)?;
    let mut file = Sections::<T>::read(&kvs)?;
    file.complete_linear_terms()?;
    let (conj, disj, imp) = file.agreed_connectives()?;
    let implication = file.implication(imp)?;
    let (aggregation, resolution) = file.aggregation_and_resolution()?;
    let rules = file.rules()?;
    file.require_connectives(&rules, conj, disj)?;
    let def = Definition {
        name: Text::Owned(file.name),
        inputs: Seq::Owned(file.inputs),
        outputs: Seq::Owned(file.outputs),
        rules: Seq::Owned(rules),
        operators: Operators {
            conjunction: conj.unwrap_or(TNorm::Minimum),
            disjunction: disj.unwrap_or(SNorm::Maximum),
            implication,
            aggregation,
        },
        resolution: resolution.unwrap_or(crate::DEFAULT_RESOLUTION),
    };
    validate(F, def)
}

/// `true` for the keys that start a section (and end the one before).
fn starts_section(key: &str) -> bool {
    matches!(
        key,
        "InputVariable" | "OutputVariable" | "RuleBlock" | "Engine"
    )
}

impl<'t, T: Real> Sections<'t, T> {
    /// Reads the lines in order: `Engine:`, `description:`, and each variable or rule block
    /// with the lines under it.
    fn read(kvs: &[Kv<'t>]) -> Result<Self, FormatError> {
        let mut file = Self {
            name: String::new(),
            inputs: Vec::new(),
            outputs: Vec::new(),
            meta: Vec::new(),
            blocks: Vec::new(),
        };
        let mut i = 0;
        while let Some(&kv) = kvs.get(i) {
            i += 1;
            match kv.key {
                "Engine" => file.name = String::from(kv.value),
                "description" => {}
                "InputVariable" | "OutputVariable" | "RuleBlock" => {
                    let end = kvs[i..]
                        .iter()
                        .position(|k| starts_section(k.key))
                        .map_or(kvs.len(), |p| i + p);
                    let body = &kvs[i..end];
                    i = end;
                    if kv.key == "RuleBlock" {
                        file.blocks.push(rule_block(kv, body)?);
                    } else {
                        file.variable(kv, body)?;
                    }
                }
                k => {
                    return Err(unsup(
                        kv.line,
                        1,
                        &format!("key `{k}`"),
                        "expected Engine, InputVariable, OutputVariable or RuleBlock",
                    ));
                }
            }
        }
        Ok(file)
    }

    /// Reads one `InputVariable:` or `OutputVariable:` section (`head`, and the lines under
    /// it in `body`) and adds the variable.
    fn variable(&mut self, head: Kv<'t>, body: &[Kv<'t>]) -> Result<(), FormatError> {
        let output = head.key == "OutputVariable";
        let vname = head.value;
        if vname.is_empty() || words(vname).len() != 1 {
            return Err(syn(
                head.line,
                head.vcol(),
                head.key,
                "a variable name",
                vname,
            ));
        }
        if self.inputs.len() + self.outputs.len() >= 2 * 255 {
            return Err(unsup(
                head.line,
                1,
                "variables",
                "at most 255 inputs and 255 outputs",
            ));
        }
        let lines = variable_lines::<T>(head, body, output)?;
        let ((lo, hi), rline) = lines
            .range
            .ok_or_else(|| syn(head.line, 1, &format!("`{vname}`"), "a `range:` line", ""))?;
        let universe = Universe::new(T::from_f64(lo), T::from_f64(hi));
        universe
            .check(vname)
            .map_err(|e| FormatError::definition(F, rline, format!("range of `{vname}`"), e))?;
        if output {
            let (var, meta) = output_variable(head, lines, universe, (lo, hi))?;
            self.meta.push(meta);
            self.outputs.push(var);
        } else {
            self.inputs.push(InputVariable {
                name: Text::Owned(String::from(vname)),
                universe,
                terms: Seq::Owned(lines.terms.into_iter().map(|t| t.term).collect()),
                out_of_range: if lines.lock_range {
                    OutOfRange::Clamp
                } else {
                    OutOfRange::Allow
                },
            });
        }
        Ok(())
    }

    /// Completes the `Linear` terms now that the inputs are known: a missing constant is 0.
    fn complete_linear_terms(&mut self) -> Result<(), FormatError> {
        let ni = self.inputs.len();
        for (out, meta) in self.outputs.iter_mut().zip(&self.meta) {
            let Seq::Owned(terms) = &mut out.terms else {
                continue;
            };
            for (k, t) in terms.iter_mut().enumerate() {
                if let Mf::Linear {
                    coefficients: Seq::Owned(c),
                } = &mut t.membership
                {
                    if c.len() == ni {
                        c.push(T::ZERO);
                    }
                    if c.len() != ni + 1 {
                        return Err(syn(
                            meta.term_lines.get(k).copied().unwrap_or(0),
                            1,
                            &format!("Linear term `{}` of `{}`", t.name, out.name),
                            &format!("{ni} or {} coefficients", ni + 1),
                            &format!("{}", c.len()),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// The line of the first rule block (1 without one): where a missing connective is
    /// reported.
    fn first_block_line(&self) -> usize {
        self.blocks.first().map_or(1, |b| b.line)
    }

    /// The connectives of the rule blocks, which must agree (all `None` without a block).
    fn agreed_connectives(&self) -> Result<Connectives, FormatError> {
        let mut first: Option<Connectives> = None;
        for b in &self.blocks {
            if first.is_some_and(|f| f != b.connectives) {
                return Err(unsup(
                    b.line,
                    1,
                    "RuleBlock",
                    "several rule blocks with different connectives",
                ));
            }
            first = Some(b.connectives);
        }
        Ok(first.unwrap_or((None, None, None)))
    }

    /// The implication: required when an output is Mamdani, else `Minimum` if not written.
    fn implication(&self, imp: Option<TNorm>) -> Result<TNorm, FormatError> {
        if self.meta.iter().any(|m| !m.sugeno) {
            imp.ok_or_else(|| {
                syn(
                    self.first_block_line(),
                    1,
                    "RuleBlock",
                    "an `implication:` T-norm (the system has Mamdani outputs)",
                    "none",
                )
            })
        } else {
            Ok(imp.unwrap_or(TNorm::Minimum))
        }
    }

    /// The one aggregation and resolution of the Mamdani outputs (Sugeno outputs must have
    /// none): `Maximum` and `None` without a Mamdani output.
    fn aggregation_and_resolution(&self) -> Result<(SNorm, Option<usize>), FormatError> {
        let mut agg: Option<SNorm> = None;
        let mut resolution: Option<usize> = None;
        for (out, meta) in self.outputs.iter().zip(&self.meta) {
            let vname = &out.name;
            let line = meta.line;
            if meta.sugeno {
                if meta.aggregation.is_some() {
                    return Err(unsup(
                        line,
                        1,
                        &format!("aggregation of Sugeno output `{vname}`"),
                        "the engine's weighted defuzzifiers take every rule's value unaggregated; use `aggregation: none`",
                    ));
                }
                continue;
            }
            let a = meta.aggregation.ok_or_else(|| {
                syn(
                    line,
                    1,
                    &format!("output `{vname}`"),
                    "an `aggregation:` S-norm",
                    "none",
                )
            })?;
            if agg.is_some_and(|g| g != a) {
                return Err(unsup(
                    line,
                    1,
                    &format!("aggregation of `{vname}`"),
                    "the engine has one aggregation for all outputs",
                ));
            }
            agg = Some(a);
            let r = meta.resolution.unwrap_or(100);
            if resolution.is_some_and(|x| x != r) {
                return Err(unsup(
                    line,
                    1,
                    &format!("defuzzifier resolution of `{vname}`"),
                    "the engine has one resolution for all outputs",
                ));
            }
            resolution = Some(r);
        }
        Ok((agg.unwrap_or(SNorm::Maximum), resolution))
    }

    /// Parses the rules of every block, in file order, numbered across blocks.
    fn rules(&self) -> Result<Vec<Rule<'static, T>>, FormatError> {
        let mut rules = Vec::new();
        for kv in self.blocks.iter().flat_map(|b| &b.rules) {
            rules.push(parse_rule::<T>(
                kv,
                &self.inputs,
                &self.outputs,
                rules.len(),
            )?);
        }
        Ok(rules)
    }

    /// Checks that a conjunction (disjunction) is written when a rule uses `and` (`or`).
    fn require_connectives(
        &self,
        rules: &[Rule<'static, T>],
        conj: Option<TNorm>,
        disj: Option<SNorm>,
    ) -> Result<(), FormatError> {
        for r in rules {
            let uses = |n: Node| r.antecedent.contains(&n);
            if uses(Node::And) && conj.is_none() {
                return Err(syn(
                    self.first_block_line(),
                    1,
                    "RuleBlock",
                    "a `conjunction:` T-norm (rules use `and`)",
                    "none",
                ));
            }
            if uses(Node::Or) && disj.is_none() {
                return Err(syn(
                    self.first_block_line(),
                    1,
                    "RuleBlock",
                    "a `disjunction:` S-norm (rules use `or`)",
                    "none",
                ));
            }
        }
        Ok(())
    }
}

/// Reads the lines under a variable's `head` (each key once, `term:` and `description:`
/// repeatable; the output keys only on an output).
fn variable_lines<T: Real>(
    head: Kv<'_>,
    body: &[Kv<'_>],
    output: bool,
) -> Result<VarLines<T>, FormatError> {
    let vname = head.value;
    let mut v = VarLines {
        range: None,
        terms: Vec::new(),
        lock_range: false,
        default: None,
        lock_previous: false,
        defuzzifier: None,
        aggregation: None,
    };
    for (j, kv) in body.iter().enumerate() {
        if !matches!(kv.key, "term" | "Term" | "description")
            && body[..j].iter().any(|o| o.key == kv.key)
        {
            return Err(syn(
                kv.line,
                1,
                &format!("`{vname}`"),
                &format!("one `{}:` line", kv.key),
                "a second one",
            ));
        }
        match (kv.key, output) {
            ("description", _) => {}
            ("enabled", _) => enabled(kv, &format!("`{vname}`"))?,
            ("range", _) => v.range = Some((range(kv)?, kv.line)),
            ("lock-range", _) => v.lock_range = boolean(kv)?,
            ("term" | "Term", _) => {
                if v.terms.len() >= 255 {
                    return Err(unsup(
                        kv.line,
                        1,
                        &format!("terms of `{vname}`"),
                        "at most 255 terms per variable",
                    ));
                }
                v.terms.push(term(kv, vname)?);
            }
            ("default", true) => {
                let d = parse_num(kv.value).ok_or_else(|| {
                    syn(kv.line, kv.vcol(), "default", "a number or nan", kv.value)
                })?;
                v.default = Some((d, kv.line, kv.vcol()));
            }
            ("lock-previous" | "lock-valid", true) => v.lock_previous = boolean(kv)?,
            ("aggregation" | "accumulation", true) => v.aggregation = snorm(kv)?,
            ("defuzzifier", true) => v.defuzzifier = defuzzifier(kv)?,
            (k, _) => {
                return Err(unsup(
                    kv.line,
                    1,
                    &format!("key `{k}` in {} `{vname}`", head.key),
                    "unknown key",
                ));
            }
        }
    }
    Ok(v)
}

/// Builds an output from its lines: the defuzzifier (required), the value when no rule fires
/// (`default:` with `lock-previous:` and `lock-range:`), and what the system-wide checks need.
fn output_variable<T: Real>(
    head: Kv<'_>,
    lines: VarLines<T>,
    universe: Universe<T>,
    (lo, hi): (f64, f64),
) -> Result<(OutputVariable<'static, T>, OutputMeta), FormatError> {
    let vname = head.value;
    let term_lines = lines.terms.iter().map(|t| t.line).collect();
    let terms: Vec<Term<'static, T>> = lines.terms.into_iter().map(|t| t.term).collect();
    let (defuzzifier, resolution) = lines.defuzzifier.ok_or_else(|| {
        syn(
            head.line,
            1,
            &format!("output `{vname}`"),
            "a `defuzzifier:` line",
            "",
        )
    })?;
    let (d, dl, dc) = lines.default.unwrap_or((f64::NAN, head.line, 1));
    let no_rule_fired = match (d.is_nan(), lines.lock_previous) {
        (true, false) => NoRuleFired::Error,
        (true, true) => {
            return Err(unsup(
                dl,
                dc,
                &format!("`default: nan` with `lock-previous: true` on `{vname}`"),
                "the engine holds a finite value before the first output",
            ));
        }
        (false, false) => NoRuleFired::Default(T::from_f64(d)),
        (false, true) => NoRuleFired::HoldPrevious(T::from_f64(d)),
    };
    if lines.lock_range && d.is_finite() && !(lo <= d && d <= hi) {
        return Err(unsup(
            dl,
            dc,
            &format!("default {d} outside the range of `{vname}` with `lock-range: true`"),
            "fuzzylite clamps the default, the engine does not",
        ));
    }
    if d.is_infinite() {
        return Err(syn(
            dl,
            dc,
            "default",
            "a finite number or nan",
            &format!("{d}"),
        ));
    }
    let meta = OutputMeta {
        aggregation: lines.aggregation,
        resolution,
        line: head.line,
        sugeno: defuzzifier.is_sugeno(),
        term_lines,
    };
    let var = OutputVariable {
        name: Text::Owned(String::from(vname)),
        universe,
        terms: Seq::Owned(terms),
        defuzzifier,
        no_rule_fired,
        clamp_to_universe: lines.lock_range,
    };
    Ok((var, meta))
}

/// Reads the lines under a `RuleBlock:` line: its connectives and its rule lines.
fn rule_block<'t>(head: Kv<'t>, body: &[Kv<'t>]) -> Result<Block<'t>, FormatError> {
    let (mut conj, mut disj, mut imp) = (None, None, None);
    let mut rules = Vec::new();
    for &kv in body {
        match kv.key {
            "description" => {}
            "enabled" => enabled(&kv, "a rule block")?,
            "conjunction" => conj = tnorm(&kv)?,
            "disjunction" => disj = snorm(&kv)?,
            "implication" => imp = tnorm(&kv)?,
            "activation" => {
                if kv.value != "General" && kv.value != "none" && !kv.value.is_empty() {
                    // fuzzylite 5: `activation: <TNorm>` is the implication.
                    imp = tnorm(&kv).map_err(|_| {
                        unsup(
                            kv.line,
                            kv.vcol(),
                            &format!("activation `{}`", kv.value),
                            "only the General activation (every rule, in order)",
                        )
                    })?;
                }
            }
            "rule" | "Rule" => {
                if rules.len() >= MAX_ITEMS {
                    return Err(unsup(kv.line, 1, "rules", "too many rules"));
                }
                rules.push(kv);
            }
            k => {
                return Err(unsup(
                    kv.line,
                    1,
                    &format!("key `{k}` in RuleBlock"),
                    "unknown key",
                ));
            }
        }
    }
    Ok(Block {
        connectives: (conj, disj, imp),
        line: head.line,
        rules,
    })
}

fn defuzzifier(kv: &Kv<'_>) -> Result<Option<(Defuzzifier, Option<usize>)>, FormatError> {
    let ws = words(kv.value);
    let Some(&(_, class)) = ws.first() else {
        return Ok(None);
    };
    let arg = ws.get(1);
    if ws.len() > 2 {
        return Err(syn(
            kv.line,
            kv.at(ws[2].0),
            "defuzzifier",
            "at most one parameter",
            ws[2].1,
        ));
    }
    let integral = |d: Defuzzifier| -> Result<Option<(Defuzzifier, Option<usize>)>, FormatError> {
        let res = match arg {
            None => None,
            Some(&(o, w)) => {
                let v = parse_num(w).ok_or_else(|| {
                    syn(
                        kv.line,
                        kv.at(o),
                        "defuzzifier resolution",
                        "a whole number",
                        w,
                    )
                })?;
                if !(v.fract() == 0.0 && (2.0..=10_000_000.0).contains(&v)) {
                    return Err(syn(
                        kv.line,
                        kv.at(o),
                        "defuzzifier resolution",
                        "a whole number from 2 to 10 000 000",
                        w,
                    ));
                }
                Some(v as usize)
            }
        };
        Ok(Some((d, res)))
    };
    let weighted = |d: Defuzzifier| -> Result<Option<(Defuzzifier, Option<usize>)>, FormatError> {
        match arg.map(|a| a.1) {
            None | Some("TakagiSugeno" | "Automatic") => Ok(Some((d, None))),
            Some(w) => Err(unsup(
                kv.line,
                kv.at(arg.map_or(0, |a| a.0)),
                &format!("{class} {w}"),
                "only Takagi-Sugeno weighted defuzzification",
            )),
        }
    };
    match class {
        "none" => Ok(None),
        "Centroid" => integral(Defuzzifier::Centroid),
        "Bisector" => integral(Defuzzifier::Bisector),
        "SmallestOfMaximum" => integral(Defuzzifier::SmallestOfMaximum),
        "LargestOfMaximum" => integral(Defuzzifier::LargestOfMaximum),
        "MeanOfMaximum" => Err(unsup(
            kv.line,
            kv.vcol(),
            "defuzzifier MeanOfMaximum",
            "fuzzylite takes (smallest + largest maximum) / 2; the engine takes the length-weighted mean of the maxima",
        )),
        "WeightedAverage" => weighted(Defuzzifier::WeightedAverage),
        "WeightedSum" => weighted(Defuzzifier::WeightedSum),
        c => Err(unsup(
            kv.line,
            kv.vcol(),
            &format!("defuzzifier `{c}`"),
            "not one of Centroid, Bisector, SmallestOfMaximum, LargestOfMaximum, WeightedAverage, WeightedSum",
        )),
    }
}

// ---- rule text --------------------------------------------------------------------------

#[derive(Clone, Copy, PartialEq, Debug)]
enum Tok<'s> {
    Word(&'s str),
    Open,
    Close,
}

struct P<'k, 's, T: 'static> {
    kv: &'k Kv<'s>,
    toks: Vec<(Tok<'s>, usize)>,
    pos: usize,
    inputs: &'k [InputVariable<'static, T>],
    outputs: &'k [OutputVariable<'static, T>],
    nodes: Vec<Node>,
    construct: String,
}

const HEDGES: [&str; 6] = ["not", "very", "somewhat", "extremely", "seldom", "any"];

pub(crate) fn hedge_of(w: &str) -> Option<Node> {
    Some(match w {
        "not" => Node::Not,
        "very" => Node::Hedge(Hedge::Very),
        "somewhat" => Node::Hedge(Hedge::Somewhat),
        "extremely" => Node::Hedge(Hedge::Intensify),
        "seldom" => Node::Hedge(Hedge::Seldom),
        "any" => Node::Hedge(Hedge::Any),
        _ => return None,
    })
}

impl<'s, T: Real> P<'_, 's, T> {
    fn peek(&self) -> Option<Tok<'s>> {
        self.toks.get(self.pos).map(|t| t.0)
    }
    fn column(&self) -> usize {
        match self.toks.get(self.pos) {
            Some(&(_, o)) => self.kv.at(o),
            None => self.kv.at(self.kv.value.len()),
        }
    }
    fn err(&self, expected: &str) -> FormatError {
        let found = match self.toks.get(self.pos) {
            Some((Tok::Word(w), _)) => String::from(*w),
            Some((Tok::Open, _)) => "(".into(),
            Some((Tok::Close, _)) => ")".into(),
            None => String::new(),
        };
        syn(
            self.kv.line,
            self.column(),
            &self.construct,
            expected,
            &found,
        )
    }
    fn word(&mut self, w: &str) -> bool {
        if self.peek() == Some(Tok::Word(w)) {
            self.pos += 1;
            true
        } else {
            false
        }
    }
    fn expr(&mut self, depth: usize) -> Result<(), FormatError> {
        self.conj(depth)?;
        while self.word("or") {
            self.conj(depth)?;
            self.nodes.push(Node::Or);
        }
        Ok(())
    }
    fn conj(&mut self, depth: usize) -> Result<(), FormatError> {
        self.atom(depth)?;
        while self.word("and") {
            self.atom(depth)?;
            self.nodes.push(Node::And);
        }
        Ok(())
    }
    fn atom(&mut self, depth: usize) -> Result<(), FormatError> {
        if depth > 30 {
            return Err(self.err("less nesting"));
        }
        if self.peek() == Some(Tok::Open) {
            self.pos += 1;
            self.expr(depth + 1)?;
            if self.peek() != Some(Tok::Close) {
                return Err(self.err("`)`"));
            }
            self.pos += 1;
            return Ok(());
        }
        let Some(Tok::Word(v)) = self.peek() else {
            return Err(self.err("an input variable or `(`"));
        };
        let Some(input) = self.inputs.iter().position(|x| &*x.name == v) else {
            if self.outputs.iter().any(|x| &*x.name == v) {
                return Err(unsup(
                    self.kv.line,
                    self.column(),
                    &format!("output variable `{v}` in an antecedent"),
                    "the engine does not chain outputs into rules",
                ));
            }
            return Err(self.err("the name of an input variable"));
        };
        self.pos += 1;
        if !self.word("is") {
            return Err(self.err("`is`"));
        }
        let mut hedges = Vec::new();
        loop {
            match self.peek() {
                Some(Tok::Word("any")) => {
                    self.pos += 1;
                    hedges.push(Node::Hedge(Hedge::Any));
                    if self.inputs[input].terms.is_empty() {
                        return Err(self.err("a variable with terms"));
                    }
                    self.nodes.push(Node::Is {
                        input: input as u8,
                        term: 0,
                    });
                    self.nodes.extend(hedges.iter().rev());
                    return Ok(());
                }
                Some(Tok::Word(w)) if hedge_of(w).is_some() => {
                    self.pos += 1;
                    hedges.push(hedge_of(w).unwrap_or(Node::Not));
                    if hedges.len() > 8 {
                        return Err(self.err("at most 8 hedges"));
                    }
                }
                _ => break,
            }
        }
        let Some(Tok::Word(t)) = self.peek() else {
            return Err(self.err("a hedge or a term"));
        };
        let Some(term) = self.inputs[input].term_index(t) else {
            return Err(self.err(&format!("a hedge or a term of `{v}`")));
        };
        self.pos += 1;
        self.nodes.push(Node::Is {
            input: input as u8,
            term: term as u8,
        });
        self.nodes.extend(hedges.iter().rev());
        Ok(())
    }
    fn conclusion(&mut self) -> Result<Consequent, FormatError> {
        let Some(Tok::Word(v)) = self.peek() else {
            return Err(self.err("an output variable"));
        };
        let Some(output) = self.outputs.iter().position(|x| &*x.name == v) else {
            return Err(self.err("the name of an output variable"));
        };
        self.pos += 1;
        if !self.word("is") {
            return Err(self.err("`is`"));
        }
        if let Some(Tok::Word(w)) = self.peek()
            && HEDGES.contains(&w)
        {
            return Err(unsup(
                self.kv.line,
                self.column(),
                &format!("hedge `{w}` in a consequent"),
                "fuzzylite applies consequent hedges to the activation degree, the engine to the term's membership",
            ));
        }
        let Some(Tok::Word(t)) = self.peek() else {
            return Err(self.err("a term"));
        };
        let Some(term) = self.outputs[output].term_index(t) else {
            return Err(self.err(&format!("a term of `{v}`")));
        };
        self.pos += 1;
        Ok(Consequent::new(output as u8, term as u8))
    }
}

fn parse_rule<T: Real>(
    kv: &Kv<'_>,
    inputs: &[InputVariable<'static, T>],
    outputs: &[OutputVariable<'static, T>],
    index: usize,
) -> Result<Rule<'static, T>, FormatError> {
    let mut toks = Vec::new();
    let v = kv.value;
    let mut start: Option<usize> = None;
    for (i, c) in v.char_indices() {
        let special = c == '(' || c == ')';
        if c.is_whitespace() || special {
            if let Some(s) = start.take() {
                toks.push((Tok::Word(&v[s..i]), s));
            }
            if special {
                toks.push((if c == '(' { Tok::Open } else { Tok::Close }, i));
            }
        } else if start.is_none() {
            start = Some(i);
        }
    }
    if let Some(s) = start {
        toks.push((Tok::Word(&v[s..]), s));
    }
    if toks.len() > 100_000 {
        return Err(unsup(kv.line, 1, "rule", "too long"));
    }
    let mut p = P {
        kv,
        toks,
        pos: 0,
        inputs,
        outputs,
        nodes: Vec::new(),
        construct: format!("rule {}", index + 1),
    };
    if !p.word("if") {
        return Err(p.err("`if`"));
    }
    p.expr(0)?;
    if !p.word("then") {
        return Err(p.err("`and`, `or` or `then`"));
    }
    let mut cons = vec![p.conclusion()?];
    while p.word("and") {
        if cons.len() >= 255 {
            return Err(p.err("at most 255 conclusions"));
        }
        cons.push(p.conclusion()?);
    }
    let mut weight = 1.0;
    if p.word("with") {
        let Some(Tok::Word(w)) = p.peek() else {
            return Err(p.err("a weight"));
        };
        weight = parse_num(w)
            .filter(|x| (0.0..=1.0).contains(x))
            .ok_or_else(|| p.err("a weight between 0 and 1"))?;
        p.pos += 1;
    }
    if p.pos < p.toks.len() {
        return Err(p.err("`and`, `with` or the end of the rule"));
    }
    Ok(Rule {
        antecedent: Seq::Owned(p.nodes),
        consequents: Seq::Owned(cons),
        weight: T::from_f64(weight),
    })
}

// ---- writing ----------------------------------------------------------------------------

fn wunsup(construct: String, reason: &str) -> FormatError {
    FormatError::unsupported(F, 0, 0, construct, reason)
}

fn n<T: Real>(v: T) -> String {
    num(v, "inf", "nan")
}

fn join<T: Real>(p: &[T]) -> String {
    p.iter().map(|&x| n(x)).collect::<Vec<_>>().join(" ")
}

pub(crate) fn term_text<T: Real>(
    m: &Mf<'_, T>,
    construct: &dyn Fn() -> String,
) -> Result<String, FormatError> {
    let step = |a: T, b: T| {
        if a < b {
            Ok(())
        } else {
            Err(wunsup(
                construct(),
                "S/Z/Pi shapes with a step: fuzzylite steps at the start, the engine at the midpoint",
            ))
        }
    };
    Ok(match m {
        Mf::Triangle { left, peak, right } => format!("Triangle {}", join(&[*left, *peak, *right])),
        Mf::Trapezoid { a, b, c, d } => format!("Trapezoid {}", join(&[*a, *b, *c, *d])),
        Mf::Rectangle { start, end } => format!("Rectangle {}", join(&[*start, *end])),
        Mf::Ramp { start, end } => format!("Ramp {}", join(&[*start, *end])),
        Mf::Gaussian { mean, sigma } => format!("Gaussian {}", join(&[*mean, *sigma])),
        Mf::Gaussian2 {
            mean1,
            sigma1,
            mean2,
            sigma2,
        } => format!(
            "GaussianProduct {}",
            join(&[*mean1, *sigma1, *mean2, *sigma2])
        ),
        Mf::Bell {
            center,
            width,
            slope,
        } => format!("Bell {}", join(&[*center, *width, *slope])),
        Mf::Sigmoid { center, slope } => format!("Sigmoid {}", join(&[*center, *slope])),
        Mf::SigmoidDifference {
            slope1,
            center1,
            slope2,
            center2,
        } => format!(
            "SigmoidDifference {}",
            join(&[*center1, *slope1, *slope2, *center2])
        ),
        Mf::SigmoidProduct {
            slope1,
            center1,
            slope2,
            center2,
        } => format!(
            "SigmoidProduct {}",
            join(&[*center1, *slope1, *slope2, *center2])
        ),
        Mf::SShape { start, end } => {
            step(*start, *end)?;
            format!("SShape {}", join(&[*start, *end]))
        }
        Mf::ZShape { start, end } => {
            step(*start, *end)?;
            format!("ZShape {}", join(&[*start, *end]))
        }
        Mf::PiShape { a, b, c, d } => {
            step(*a, *b)?;
            step(*c, *d)?;
            format!("PiShape {}", join(&[*a, *b, *c, *d]))
        }
        Mf::PiecewiseLinear { points } => {
            if points.windows(2).any(|w| w[0].0 == w[1].0) {
                return Err(wunsup(
                    construct(),
                    "a vertical edge (repeated x): fuzzylite takes the last point, the engine the largest degree",
                ));
            }
            let flat: Vec<T> = points.iter().flat_map(|&(x, y)| [x, y]).collect();
            format!("Discrete {}", join(&flat))
        }
        Mf::Constant { value } => format!("Constant {}", n(*value)),
        Mf::Linear { coefficients } => format!("Linear {}", join(coefficients)),
        Mf::Singleton { .. } => return Err(wunsup(construct(), "fuzzylite has no singleton term")),
    })
}

fn name_ok(s: &str, what: &dyn Fn() -> String) -> Result<(), FormatError> {
    let reserved = HEDGES.contains(&s) || ["if", "is", "then", "and", "or", "with"].contains(&s);
    if s.is_empty()
        || reserved
        || s.chars()
            .any(|c| c.is_whitespace() || c == '#' || c == ':' || c == '(' || c == ')')
    {
        Err(wunsup(
            what(),
            "an FLL name must be one word without `#`, `:` or parentheses, and not a keyword or hedge",
        ))
    } else {
        Ok(())
    }
}

/// Writes a definition as an FLL file.
///
/// # Errors
/// [`ErrorKind::Unsupported`](super::ErrorKind::Unsupported) naming the first construct FLL
/// cannot hold exactly (see the module docs), or a definition error.
pub fn write<T: Real>(def: &Definition<'_, T>) -> Result<String, FormatError> {
    use core::fmt::Write;
    crate::system::FuzzySystem::new(def.clone())
        .map_err(|e| FormatError::definition(F, 0, "system", e))?;
    // The reader trims the value of `Engine:` and ends it at `#` or the end of the line.
    if def.name.contains('\n') || def.name.contains('#') || def.name.trim() != &*def.name {
        return Err(wunsup(
            "system name".into(),
            "a line break, `#`, or white space at the start or end of the name",
        ));
    }
    let mamdani = def.outputs.iter().any(|o| !o.defuzzifier.is_sugeno());
    let mut s = String::new();
    let _ = writeln!(s, "Engine: {}", &*def.name);
    for v in def.inputs.iter() {
        name_ok(&v.name, &|| format!("input `{}`", v.name))?;
        let lock = match v.out_of_range {
            OutOfRange::Clamp => true,
            OutOfRange::Allow => false,
            OutOfRange::Reject => {
                return Err(wunsup(
                    format!("out-of-range policy Reject of `{}`", v.name),
                    "fuzzylite either clamps (lock-range) or uses the value",
                ));
            }
        };
        let _ = writeln!(s, "InputVariable: {}", v.name);
        let _ = writeln!(s, "  enabled: true");
        let _ = writeln!(s, "  range: {} {}", n(v.universe.min), n(v.universe.max));
        let _ = writeln!(s, "  lock-range: {lock}");
        for t in v.terms.iter() {
            name_ok(&t.name, &|| format!("term `{}`", t.name))?;
            let text = term_text(&t.membership, &|| {
                format!("term `{}` of `{}`", t.name, v.name)
            })?;
            let _ = writeln!(s, "  term: {} {text}", t.name);
        }
    }
    for v in def.outputs.iter() {
        name_ok(&v.name, &|| format!("output `{}`", v.name))?;
        let sugeno = v.defuzzifier.is_sugeno();
        let defuzz = match v.defuzzifier {
            Defuzzifier::Centroid => format!("Centroid {}", def.resolution),
            Defuzzifier::Bisector => format!("Bisector {}", def.resolution),
            Defuzzifier::SmallestOfMaximum => format!("SmallestOfMaximum {}", def.resolution),
            Defuzzifier::LargestOfMaximum => format!("LargestOfMaximum {}", def.resolution),
            Defuzzifier::MeanOfMaximum => {
                return Err(wunsup(
                    format!("defuzzifier MeanOfMaximum of `{}`", v.name),
                    "fuzzylite's MeanOfMaximum is (smallest + largest) / 2, the engine's the length-weighted mean",
                ));
            }
            Defuzzifier::WeightedAverage => "WeightedAverage TakagiSugeno".into(),
            Defuzzifier::WeightedSum => "WeightedSum TakagiSugeno".into(),
        };
        let (default, lock_prev) = match v.no_rule_fired {
            NoRuleFired::Error => (String::from("nan"), false),
            NoRuleFired::Default(d) => (n(d), false),
            NoRuleFired::HoldPrevious(d) => (n(d), true),
        };
        if let NoRuleFired::Default(d) | NoRuleFired::HoldPrevious(d) = v.no_rule_fired
            && v.clamp_to_universe
            && !v.universe.contains(d)
        {
            return Err(wunsup(
                format!("default of `{}`", v.name),
                "outside the range with clamping on: fuzzylite would clamp it, the engine does not",
            ));
        }
        let _ = writeln!(s, "OutputVariable: {}", v.name);
        let _ = writeln!(s, "  enabled: true");
        let _ = writeln!(s, "  range: {} {}", n(v.universe.min), n(v.universe.max));
        let _ = writeln!(s, "  lock-range: {}", v.clamp_to_universe);
        let _ = writeln!(
            s,
            "  aggregation: {}",
            if sugeno {
                "none"
            } else {
                snorm_name(def.operators.aggregation)
            }
        );
        let _ = writeln!(s, "  defuzzifier: {defuzz}");
        let _ = writeln!(s, "  default: {default}");
        let _ = writeln!(s, "  lock-previous: {lock_prev}");
        for t in v.terms.iter() {
            name_ok(&t.name, &|| format!("term `{}`", t.name))?;
            let text = term_text(&t.membership, &|| {
                format!("term `{}` of `{}`", t.name, v.name)
            })?;
            let _ = writeln!(s, "  term: {} {text}", t.name);
        }
    }
    let ops = def.operators;
    let _ = writeln!(s, "RuleBlock: ");
    let _ = writeln!(s, "  enabled: true");
    let _ = writeln!(s, "  conjunction: {}", tnorm_name(ops.conjunction));
    let _ = writeln!(s, "  disjunction: {}", snorm_name(ops.disjunction));
    let _ = writeln!(
        s,
        "  implication: {}",
        if mamdani {
            tnorm_name(ops.implication)
        } else {
            "none"
        }
    );
    let _ = writeln!(s, "  activation: General");
    for (r, rule) in def.rules.iter().enumerate() {
        let line = rule_text(&rule_text::FLL, def, r, rule)?;
        let _ = writeln!(s, "  rule: {line}");
    }
    Ok(s)
}
