//! MATLAB Fuzzy Logic Toolbox `.fis` files (as `writefis` writes them).
//!
//! ```text
//! [System]
//! Name='tipper'
//! Type='mamdani'
//! Version=2.0
//! NumInputs=1
//! NumOutputs=1
//! NumRules=2
//! AndMethod='min'
//! OrMethod='max'
//! ImpMethod='min'
//! AggMethod='max'
//! DefuzzMethod='centroid'
//!
//! [Input1]
//! Name='service'
//! Range=[0 10]
//! NumMFs=2
//! MF1='poor':'trimf',[0 0 5]
//! MF2='good':'trapmf',[0 5 10 10]
//!
//! [Output1]
//! Name='tip'
//! Range=[0 30]
//! NumMFs=2
//! MF1='cheap':'trimf',[0 5 10]
//! MF2='generous':'trimf',[20 25 30]
//!
//! [Rules]
//! 1, 1 (1) : 1
//! -1, 2 (0.5) : 1
//! ```
//!
//! # Mapping
//! | `.fis` | engine | notes |
//! |---|---|---|
//! | `trimf [a b c]` | `Triangle { left: a, peak: b, right: c }` | |
//! | `trapmf [a b c d]` | `Trapezoid { a, b, c, d }` | `-Inf`/`Inf` open shoulders, which `trapmf`'s formula evaluates as shoulders |
//! | `gaussmf [sigma mean]` | `Gaussian` | |
//! | `gauss2mf [s1 m1 s2 m2]` | `Gaussian2` | |
//! | `gbellmf [a b c]` | `Bell { width: a, slope: b, center: c }` | |
//! | `sigmf [a c]` | `Sigmoid { slope: a, center: c }` | |
//! | `dsigmf`, `psigmf [a1 c1 a2 c2]` | `SigmoidDifference`, `SigmoidProduct` | |
//! | `smf`, `zmf [a b]`, `pimf [a b c d]` | `SShape`, `ZShape`, `PiShape` | |
//! | `linsmf [a b]`, `linzmf [a b]` (read only) | `Ramp { a -> b }`, `Ramp { b -> a }` | |
//! | `constant [c]`, `linear [c1 .. cn c0]` | `Constant`, `Linear` | Sugeno outputs |
//! | (written) `trapmf [-Inf -Inf a b]` / `[a b Inf Inf]` | `Ramp` | same degrees and shape; reads back as `Trapezoid` |
//! | (written) `trapmf [s s e e]` | `Rectangle` | same degrees and shape; reads back as `Trapezoid` |
//! | — | `Singleton`, `PiecewiseLinear` | write error |
//! | `AndMethod` `min`/`prod` | `TNorm::Minimum`/`AlgebraicProduct` | others: error |
//! | `OrMethod` `max`/`probor` | `SNorm::Maximum`/`AlgebraicSum` | others: error |
//! | `ImpMethod` `min`/`prod` | implication | others: error |
//! | `AggMethod` `max`/`probor` | aggregation | `sum` on a Mamdani system: error (MATLAB's sum is unbounded, the engine's `BoundedSum` is not); on a Sugeno system `sum` is unused by MATLAB and reads as `BoundedSum` |
//! | `DefuzzMethod` `centroid`/`bisector`/`mom` | `Centroid`/`Bisector`/`MeanOfMaximum` | MATLAB evaluates on 101 samples; `mom` is the mean of the maximising samples, the engine's the length-weighted mean of the maxima (the same on a plateau; where the maximum is reached only at isolated points the engine takes the midpoint of the outermost) |
//! | `som`/`lom` | `SmallestOfMaximum`/`LargestOfMaximum` on outputs with range in `[0, inf)`, swapped on `(-inf, 0]` | MATLAB picks by absolute value; a range across 0: error |
//! | `wtaver`/`wtsum` | `WeightedAverage`/`WeightedSum` | Sugeno |
//! | rule `i1 .. in, o1 .. om (w) : c` | an AND (`c = 1`) or OR (`c = 2`) chain of the non-zero clauses in input order; negative index = NOT; 0 = absent | a rule that is not such a chain: write error naming the rule |
//! | fuzzylite's hedge fractions of an input index (`-2.3`), in a file with fuzzylite's `Version` | `.01` `Seldom`, `.05` `Somewhat`, `.2` `Very`, `.3` `Intensify` (fuzzylite's `extremely`), `.4` `Very Very`, `.99` `Any` (`0.99`: `x is any`, read as the first term under `Any`); negative: `Not` over them | fuzzylite's `FisImporter` table (tolerance 1e-6); another fraction, `k.99` with a term (fuzzylite cannot load `any t`), any hedge or NOT of a consequent (fuzzylite applies it to the activation degree), and any fraction in a MATLAB file: error naming it; written only in the fuzzylite dialect |
//!
//! MATLAB's own semantics where the format has no field: inputs outside their range are used
//! as they are ([`OutOfRange::Allow`]), an output whose rules do not fire is the middle of its
//! range ([`NoRuleFired::Default`]; in a file fuzzylite wrote, with a fuzzylite `Version`,
//! fuzzylite's `default: nan`: [`NoRuleFired::Error`], as fuzzylite reads it back), Sugeno
//! outputs are not clamped. A definition that differs
//! stores the difference in comment lines MATLAB ignores (`%` in the first column):
//!
//! | comment line | section | engine |
//! |---|---|---|
//! | `%braitenberg-fuzzy: Resolution=1000` | `[System]` | `Definition::resolution` (absent: [`DEFAULT_RESOLUTION`]) |
//! | `%braitenberg-fuzzy: OutOfRange='clamp'` (or `'reject'`, `'allow'`) | `[InputN]` | [`OutOfRange`] |
//! | `%braitenberg-fuzzy: NoRuleFired='default',0` (or `'hold',0`, `'error'`) | `[OutputN]` | [`NoRuleFired`] |
//! | `%braitenberg-fuzzy: ClampToUniverse=1` | `[OutputN]` | `OutputVariable::clamp_to_universe` |
//!
//! Other comment lines (`%`, and `#` and `//` as fuzzylite writes them, also inside `[Rules]`)
//! are ignored; `Version` is accepted and written as `2.0` (`6.0` in fuzzylite's dialect). The connective of a
//! one-clause rule is not kept (it is written as `1`).
//!
//! # Generations and writers
//! - MATLAB `writefis`/`writeFIS` from R2006 on: files without `Version`, `Version=2.0` and
//!   `3.0`; `DisableStructuralChecks` (R2018b and later, no effect on evaluation) is accepted;
//!   type-2 systems (`TypeReductionMethod`, `Type='mamdanitype2'`) and custom functions
//!   (`AndMethod='myand'`, `MF1='a':'mymf',[..]`) are refused by name.
//! - fuzzylite's `.fis` export (`#Code automatically generated with fuzzylite`, `Version=` 5
//!   and later): its norm names (`bounded_difference`, `drastic_product`, `einstein_product`,
//!   `hamacher_product`, `nilpotent_minimum`, `bounded_sum`, `drastic_sum`, `einstein_sum`,
//!   `hamacher_sum`, `nilpotent_maximum`; `normalized_sum`, `sum`: error) and term types
//!   `rampmf`, `rectmf`, `discretemf`. With a fuzzylite `Version`, every term means
//!   fuzzylite's class (`trimf` is `Triangle`, ...), refused where fuzzylite and the engine
//!   differ (S/Z/Pi shapes with a step, a repeated x). `binarymf`, `concavemf`, `cosinemf`,
//!   `spikemf`, `function`: error; whole indices written with decimals (`2.000 1.000 , 3.000
//!   (1.000) : 1`, as fuzzylite writes them) are read, and its hedge fractions (above).
//!
//! # Writing: two dialects
//! [`write()`] ([`Dialect::Standard`]) writes what MATLAB reads: `Version=2.0`, whole rule
//! indices, NOT as the only hedge (a negative index). MATLAB's rule indices are membership
//! function numbers (`readfis` keeps them as numbers, `fisrule` takes integers, its
//! evaluation uses them as indices); it has no hedges, so a hedged rule is an error naming
//! the hedge, never a fraction MATLAB would misread. [`write_dialect`] with
//! [`Dialect::Fuzzylite`] writes what fuzzylite's `FisImporter` reads with the same meaning:
//! `Version=6.0` (read back as fuzzylite's file), every norm of the engine by fuzzylite's
//! name, `rectmf`/`rampmf`, the hedge fractions above on inputs (`x is any` as `0.99`).
//! It refuses what fuzzylite would read otherwise: consequent hedges (NOT included), the
//! engine's cube `Extremely`, other hedge chains, `Clamp`/`Reject` inputs, an output with a
//! value when no rule fires or clamped (fuzzylite reads a `.fis` output with `default: nan`),
//! and terms whose fuzzylite class is another function. fuzzylite ignores the `%` comment
//! lines (`Resolution` is kept for this reader; fuzzylite samples a `.fis` at 100).

// File parsing is not a hot path; the error carries owned text for its message.
#![allow(clippy::result_large_err)]

use alloc::string::String;
use alloc::vec::Vec;
use alloc::{format, vec};

use super::shapes::{self, ShapeError};
use super::{
    Dialect, Expr, FormatError, MAX_ITEMS, check_text, excerpt, num, parse_num, tree, validate,
    with_char_columns, without_bom, words,
};
use crate::Hedge;
use crate::defuzz::Defuzzifier;
use crate::membership::MembershipFunction as Mf;
use crate::operators::{SNorm, TNorm};
use crate::real::Real;
use crate::rule::{Consequent, Hedges, Node, Rule};
use crate::seq::{Seq, Text};
use crate::system::{DEFAULT_RESOLUTION, Definition, Operators};
use crate::variable::{InputVariable, NoRuleFired, OutOfRange, OutputVariable, Term, Universe};

const F: &str = "fis";

/// While parsing, columns are 1-based *byte* columns (offsets within a line add up without
/// recounting characters); [`read_as`] turns them into character columns once, at the end.
fn col(_line: &str, at: usize) -> usize {
    at + 1
}
const EXT: &str = "braitenberg-fuzzy:";

fn syn(line: usize, column: usize, construct: &str, expected: &str, found: &str) -> FormatError {
    FormatError::syntax(F, line, column, construct, expected, excerpt(found))
}

fn unsup(line: usize, column: usize, construct: &str, reason: &str) -> FormatError {
    FormatError::unsupported(F, line, column, construct, reason)
}

/// One `Key=Value` line.
struct Entry<'t> {
    line: usize,
    key: &'t str,
    value: &'t str,
    /// Column of the value.
    vcol: usize,
    ext: bool,
}

struct Section<'t> {
    name: &'t str,
    line: usize,
    entries: Vec<Entry<'t>>,
}

impl<'t> Section<'t> {
    fn get(&self, key: &str) -> Option<&Entry<'t>> {
        self.entries
            .iter()
            .find(|e| !e.ext && e.key.eq_ignore_ascii_case(key))
    }
    fn ext(&self, key: &str) -> Option<&Entry<'t>> {
        self.entries
            .iter()
            .find(|e| e.ext && e.key.eq_ignore_ascii_case(key))
    }
    fn need(&self, key: &str) -> Result<&Entry<'t>, FormatError> {
        self.get(key).ok_or_else(|| {
            syn(
                self.line,
                1,
                &format!("[{}]", self.name),
                &format!("a `{key}=` line"),
                "",
            )
        })
    }
}

/// The sections and the (line number, text) of each rule line.
type Parsed<'t> = (Vec<Section<'t>>, Vec<(usize, &'t str)>);

fn sections(text: &str) -> Result<Parsed<'_>, FormatError> {
    let mut secs: Vec<Section<'_>> = Vec::new();
    let mut rules = Vec::new();
    let mut in_rules = false;
    for (i, raw) in text.split('\n').enumerate() {
        let ln = i + 1;
        let line = raw.strip_suffix('\r').unwrap_or(raw);
        let t = line.trim();
        if t.is_empty() {
            continue;
        }
        let lead = line.len() - line.trim_start().len();
        if t.starts_with('#') || t.starts_with("//") {
            // fuzzylite's export starts with a `#` comment and marks rule blocks in [Rules]
            // with `# RuleBlock name`; its importer, like MATLAB's, skips comment lines.
            continue;
        }
        if let Some(c) = t.strip_prefix('%') {
            let c = c.trim_start();
            if let Some(rest) = c.strip_prefix(EXT) {
                if in_rules {
                    return Err(unsup(ln, 1, "extension line", "not allowed in [Rules]"));
                }
                let off = line.len() - rest.len();
                let e = entry(ln, line, rest, off, true)?;
                match secs.last_mut() {
                    Some(s) => push_entry(s, e)?,
                    None => return Err(syn(ln, 1, "extension line", "a section first", t)),
                }
            }
            continue;
        }
        if t.starts_with('[') {
            let Some(end) = t.find(']') else {
                return Err(syn(ln, lead + 1, "section header", "`]`", t));
            };
            if !t[end + 1..].trim().is_empty() {
                return Err(syn(
                    ln,
                    lead + end + 2,
                    "section header",
                    "the end of the line",
                    &t[end + 1..],
                ));
            }
            let name = t[1..end].trim();
            if secs.len() > 2 * 255 + 2 {
                return Err(unsup(ln, 1, "sections", "too many sections"));
            }
            in_rules = name.eq_ignore_ascii_case("Rules");
            secs.push(Section {
                name,
                line: ln,
                entries: Vec::new(),
            });
            continue;
        }
        if in_rules {
            if rules.len() >= MAX_ITEMS {
                return Err(unsup(ln, 1, "[Rules]", "too many rules"));
            }
            rules.push((ln, line));
            continue;
        }
        let e = entry(ln, line, line, 0, false)?;
        match secs.last_mut() {
            Some(s) => {
                if s.entries.len() >= 1024 {
                    return Err(unsup(ln, 1, s.name, "too many lines"));
                }
                push_entry(s, e)?;
            }
            None => return Err(syn(ln, lead + 1, "file", "`[System]`", t)),
        }
    }
    Ok((secs, rules))
}

fn push_entry<'t>(s: &mut Section<'t>, e: Entry<'t>) -> Result<(), FormatError> {
    if s.entries
        .iter()
        .any(|o| o.ext == e.ext && o.key.eq_ignore_ascii_case(e.key))
    {
        return Err(syn(
            e.line,
            1,
            &format!("[{}]", s.name),
            &format!("one `{}=` line", e.key),
            "a second one",
        ));
    }
    s.entries.push(e);
    Ok(())
}

fn entry<'t>(
    ln: usize,
    line: &'t str,
    s: &'t str,
    off: usize,
    ext: bool,
) -> Result<Entry<'t>, FormatError> {
    let Some(eq) = s.find('=') else {
        return Err(syn(ln, col(line, off), "line", "`Key=Value`", s.trim()));
    };
    let key = s[..eq].trim();
    if key.is_empty() || !key.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_') {
        return Err(syn(
            ln,
            col(line, off),
            "line",
            "a key name before `=`",
            s.trim(),
        ));
    }
    let vstart = off + eq + 1;
    let value = s[eq + 1..].trim();
    let lead = s[eq + 1..].len() - s[eq + 1..].trim_start().len();
    Ok(Entry {
        line: ln,
        key,
        value,
        vcol: col(line, vstart + lead),
        ext,
    })
}

fn quoted<'t>(e: &Entry<'t>, what: &str) -> Result<&'t str, FormatError> {
    let v = e.value;
    if v.len() >= 2 && v.starts_with('\'') && v.ends_with('\'') {
        Ok(&v[1..v.len() - 1])
    } else {
        Err(syn(
            e.line,
            e.vcol,
            what,
            "a quoted string such as 'name'",
            v,
        ))
    }
}

fn integer(e: &Entry<'_>, what: &str, max: usize) -> Result<usize, FormatError> {
    match e.value.parse::<usize>() {
        Ok(n) if n <= max => Ok(n),
        Ok(_) => Err(unsup(
            e.line,
            e.vcol,
            what,
            &format!("at most {max} are supported"),
        )),
        Err(_) => Err(syn(e.line, e.vcol, what, "a whole number", e.value)),
    }
}

/// `[a b c]` (spaces or commas) starting at `s`; column of `s` is `c0`.
fn array(ln: usize, c0: usize, s: &str, what: &str) -> Result<Vec<f64>, FormatError> {
    let t = s.trim();
    let inner = t
        .strip_prefix('[')
        .and_then(|r| r.strip_suffix(']'))
        .ok_or_else(|| {
            syn(
                ln,
                c0,
                what,
                "a list of numbers in brackets, e.g. [0 1 2]",
                t,
            )
        })?;
    let mut out = Vec::new();
    let lead = s.len() - s.trim_start().len() + 1;
    let cleaned: String = inner
        .chars()
        .map(|c| if c == ',' { ' ' } else { c })
        .collect();
    for (off, w) in words(&cleaned) {
        if out.len() >= MAX_ITEMS {
            return Err(unsup(ln, c0, what, "too many parameters"));
        }
        let v = parse_num(w)
            .filter(|v| !v.is_nan())
            .ok_or_else(|| syn(ln, c0 + lead + off, what, "a number", w))?;
        out.push(v);
    }
    Ok(out)
}

fn method<'t>(sys: &Section<'t>, key: &str) -> Result<(&'t str, usize, usize), FormatError> {
    let e = sys.need(key)?;
    Ok((quoted(e, key)?, e.line, e.vcol))
}

/// Reads a `.fis` file.
///
/// # Errors
/// A [`FormatError`] with the line and column of a syntax error, naming an unsupported
/// construct, or carrying the engine's error for an invalid system.
pub fn read(text: &str) -> Result<Definition<'static, f64>, FormatError> {
    read_as(text)
}

/// Reads a `.fis` file into a definition of any precision.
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
    parse(text).map_err(|e| with_char_columns(e, text))
}

fn parse<T: Real>(text: &str) -> Result<Definition<'static, T>, FormatError> {
    let (secs, rule_lines) = sections(text)?;
    let system = System::read(system_section(&secs)?)?;
    check_section_indexes(&secs, &system)?;
    let mut inputs = Vec::new();
    for i in 1..=system.num_inputs {
        inputs.push(input::<T>(numbered(&secs, &system, "Input", i)?, &system)?);
    }
    let mut outputs = Vec::new();
    for i in 1..=system.num_outputs {
        outputs.push(output::<T>(
            numbered(&secs, &system, "Output", i)?,
            &system,
        )?);
    }
    let rules = read_rules::<T>(&rule_lines, &system, &inputs, &outputs)?;
    let def = Definition {
        name: Text::Owned(String::from(system.name)),
        inputs: Seq::Owned(inputs),
        outputs: Seq::Owned(outputs),
        rules: Seq::Owned(rules),
        operators: system.operators,
        resolution: system.resolution,
    };
    validate(F, def)
}

/// What `[System]` says.
struct System<'t> {
    /// The line of `[System]`, where a missing section or rule is reported.
    line: usize,
    name: &'t str,
    /// The file's `Version` is fuzzylite's (see [`written_by_fuzzylite`]).
    by_fuzzylite: bool,
    sugeno: bool,
    num_inputs: usize,
    num_outputs: usize,
    num_rules: usize,
    operators: Operators,
    /// `DefuzzMethod`, with the line and column of its value (each output maps it).
    defuzz_method: (&'t str, usize, usize),
    resolution: usize,
}

/// The `[System]` section, once every section is known to be one this reader reads.
fn system_section<'s, 't>(secs: &'s [Section<'t>]) -> Result<&'s Section<'t>, FormatError> {
    let sys = secs
        .iter()
        .find(|s| s.name.eq_ignore_ascii_case("System"))
        .ok_or_else(|| syn(1, 1, "file", "a [System] section", ""))?;
    for s in secs {
        let known = s.name.eq_ignore_ascii_case("System")
            || s.name.eq_ignore_ascii_case("Rules")
            || index_of(s.name, "Input").is_some()
            || index_of(s.name, "Output").is_some();
        if !known {
            return Err(unsup(
                s.line,
                1,
                &format!("section [{}]", s.name),
                "unknown section",
            ));
        }
    }
    Ok(sys)
}

/// Refuses any key of `[System]` this reader does not know (naming type-2 systems).
fn check_system_keys(sys: &Section<'_>) -> Result<(), FormatError> {
    for e in &sys.entries {
        let known = if e.ext {
            ["Resolution"].iter().any(|k| k.eq_ignore_ascii_case(e.key))
        } else {
            [
                "Name",
                "Type",
                "Version",
                "NumInputs",
                "NumOutputs",
                "NumRules",
                "AndMethod",
                "OrMethod",
                "ImpMethod",
                "AggMethod",
                "DefuzzMethod",
                // MATLAB R2018b and later (`mamfis`/`sugfis` objects): no effect on evaluation.
                "DisableStructuralChecks",
            ]
            .iter()
            .any(|k| k.eq_ignore_ascii_case(e.key))
        };
        if e.key.eq_ignore_ascii_case("TypeReductionMethod") {
            return Err(unsup(
                e.line,
                1,
                &format!("key `{}` in [System] (a type-2 system)", e.key),
                "the engine has type-1 fuzzy sets only",
            ));
        }
        if !known {
            return Err(unsup(
                e.line,
                1,
                &format!("key `{}` in [System]", e.key),
                "unknown key",
            ));
        }
    }
    Ok(())
}

impl<'t> System<'t> {
    /// Reads `[System]`: its keys, the type, the counts, the methods and the resolution.
    fn read(sys: &Section<'t>) -> Result<Self, FormatError> {
        check_system_keys(sys)?;
        let name = quoted(sys.need("Name")?, "Name")?;
        let by_fuzzylite = written_by_fuzzylite(sys);
        let (ty, tl, tc) = method(sys, "Type")?;
        let sugeno = match ty.to_ascii_lowercase().as_str() {
            "mamdani" => false,
            "sugeno" => true,
            _ => {
                return Err(unsup(
                    tl,
                    tc,
                    &format!("Type '{ty}'"),
                    "only 'mamdani' and 'sugeno'",
                ));
            }
        };
        let num_inputs = integer(sys.need("NumInputs")?, "NumInputs", 255)?;
        let num_outputs = integer(sys.need("NumOutputs")?, "NumOutputs", 255)?;
        let num_rules = integer(sys.need("NumRules")?, "NumRules", MAX_ITEMS)?;
        let conjunction = tnorm_method(sys, "AndMethod")?;
        let disjunction = snorm_of("OrMethod", method(sys, "OrMethod")?)?;
        let implication = tnorm_method(sys, "ImpMethod")?;
        let aggregation = aggregation_method(sys, sugeno)?;
        let defuzz_method = method(sys, "DefuzzMethod")?;
        let resolution = match sys.ext("Resolution") {
            Some(e) => integer(e, "Resolution", 10_000_000)?,
            None => DEFAULT_RESOLUTION,
        };
        Ok(Self {
            line: sys.line,
            name,
            by_fuzzylite,
            sugeno,
            num_inputs,
            num_outputs,
            num_rules,
            operators: Operators {
                conjunction,
                disjunction,
                implication,
                aggregation,
            },
            defuzz_method,
            resolution,
        })
    }
}

/// `AndMethod` or `ImpMethod`: MATLAB's `min`/`prod` or a fuzzylite t-norm name.
fn tnorm_method(sys: &Section<'_>, key: &str) -> Result<TNorm, FormatError> {
    let (m, l, c) = method(sys, key)?;
    match m {
        "min" => Ok(TNorm::Minimum),
        "prod" => Ok(TNorm::AlgebraicProduct),
        x => fuzzylite_tnorm(x).ok_or_else(|| {
            unsup(
                l,
                c,
                &format!("{key} '{m}'"),
                "only 'min', 'prod' and fuzzylite's t-norm names (a custom MATLAB function cannot be mapped)",
            )
        }),
    }
}

/// The value of `OrMethod` or `AggMethod` (`key`), with its line and column: MATLAB's
/// `max`/`probor` or a fuzzylite s-norm name.
fn snorm_of(key: &str, (m, l, c): (&str, usize, usize)) -> Result<SNorm, FormatError> {
    match m {
        "max" => Ok(SNorm::Maximum),
        "probor" => Ok(SNorm::AlgebraicSum),
        x => fuzzylite_snorm(x).ok_or_else(|| {
            unsup(
                l,
                c,
                &format!("{key} '{m}'"),
                "only 'max', 'probor' and fuzzylite's s-norm names (a custom MATLAB function cannot be mapped)",
            )
        }),
    }
}

/// `AggMethod`: as [`snorm_of`], and MATLAB's `sum`, which a Sugeno system does not use (read
/// as `BoundedSum`) and a Mamdani system cannot have (unbounded).
fn aggregation_method(sys: &Section<'_>, sugeno: bool) -> Result<SNorm, FormatError> {
    let (m, l, c) = method(sys, "AggMethod")?;
    match m {
        "sum" if sugeno => Ok(SNorm::BoundedSum),
        "sum" if fuzzylite_snorm(m).is_none() => Err(unsup(
            l,
            c,
            "AggMethod 'sum'",
            "MATLAB's sum aggregation is unbounded; the engine's BoundedSum caps at 1",
        )),
        _ => snorm_of("AggMethod", (m, l, c)),
    }
}

/// Refuses an `[InputN]`/`[OutputN]` section numbered 0 or beyond `NumInputs`/`NumOutputs`.
fn check_section_indexes(secs: &[Section<'_>], system: &System<'_>) -> Result<(), FormatError> {
    for s in secs {
        let over = index_of(s.name, "Input").is_some_and(|i| i == 0 || i > system.num_inputs)
            || index_of(s.name, "Output").is_some_and(|i| i == 0 || i > system.num_outputs);
        if over {
            return Err(syn(
                s.line,
                1,
                &format!("[{}]", s.name),
                "a section index within NumInputs/NumOutputs",
                s.name,
            ));
        }
    }
    Ok(())
}

/// The `[{kind}{i}]` section (`[Input2]`), which `NumInputs`/`NumOutputs` say is there.
fn numbered<'s, 't>(
    secs: &'s [Section<'t>],
    system: &System<'_>,
    kind: &str,
    i: usize,
) -> Result<&'s Section<'t>, FormatError> {
    secs.iter()
        .find(|s| index_of(s.name, kind) == Some(i))
        .ok_or_else(|| {
            syn(
                system.line,
                1,
                "file",
                &format!("a [{kind}{i}] section (NumInputs/NumOutputs say so)"),
                "",
            )
        })
}

/// Reads an `[InputN]` section: the variable and its `OutOfRange` extension line.
fn input<T: Real>(
    s: &Section<'_>,
    system: &System<'_>,
) -> Result<InputVariable<'static, T>, FormatError> {
    let (vname, universe, terms) = variable::<T>(s, false, system.sugeno, system.by_fuzzylite)?;
    let mut out_of_range = OutOfRange::Allow;
    if let Some(e) = s.ext("OutOfRange") {
        out_of_range = match quoted(e, "OutOfRange")? {
            "clamp" => OutOfRange::Clamp,
            "reject" => OutOfRange::Reject,
            "allow" => OutOfRange::Allow,
            other => {
                return Err(syn(
                    e.line,
                    e.vcol,
                    "OutOfRange",
                    "'clamp', 'reject' or 'allow'",
                    other,
                ));
            }
        };
    }
    Ok(InputVariable {
        name: Text::Owned(vname),
        universe,
        terms: Seq::Owned(terms),
        out_of_range,
    })
}

/// Reads an `[OutputN]` section: the variable, its defuzzifier, and its `NoRuleFired` and
/// `ClampToUniverse` extension lines (without them, MATLAB's or fuzzylite's semantics).
fn output<T: Real>(
    s: &Section<'_>,
    system: &System<'_>,
) -> Result<OutputVariable<'static, T>, FormatError> {
    let (vname, universe, terms) = variable::<T>(s, true, system.sugeno, system.by_fuzzylite)?;
    let defuzzifier = defuzzifier(
        system,
        &vname,
        (universe.min.to_f64(), universe.max.to_f64()),
    )?;
    let mid = (universe.min + universe.max) * T::HALF;
    // fuzzylite reads the `.fis` it wrote with `default: nan` (no value when no rule
    // fires), MATLAB with the middle of the range.
    let mut no_rule_fired = if system.by_fuzzylite {
        NoRuleFired::Error
    } else {
        NoRuleFired::Default(mid)
    };
    if let Some(e) = s.ext("NoRuleFired") {
        no_rule_fired = no_rule(e)?;
    }
    let mut clamp = false;
    if let Some(e) = s.ext("ClampToUniverse") {
        clamp = match e.value {
            "1" => true,
            "0" => false,
            v => return Err(syn(e.line, e.vcol, "ClampToUniverse", "0 or 1", v)),
        };
    }
    Ok(OutputVariable {
        name: Text::Owned(vname),
        universe,
        terms: Seq::Owned(terms),
        defuzzifier,
        no_rule_fired,
        clamp_to_universe: clamp,
    })
}

/// The defuzzifier `DefuzzMethod` means for output `vname` with range `lo..hi` (MATLAB's
/// `som`/`lom` pick by absolute value, so their engine counterpart depends on the sign).
fn defuzzifier(
    system: &System<'_>,
    vname: &str,
    (lo, hi): (f64, f64),
) -> Result<Defuzzifier, FormatError> {
    let (dm, dl, dc) = system.defuzz_method;
    let cons = format!("DefuzzMethod '{dm}'");
    Ok(match (dm, system.sugeno) {
        ("centroid", false) => Defuzzifier::Centroid,
        ("bisector", false) => Defuzzifier::Bisector,
        ("mom", false) => Defuzzifier::MeanOfMaximum,
        ("som" | "lom", false) => {
            let som = dm == "som";
            if lo >= 0.0 {
                if som {
                    Defuzzifier::SmallestOfMaximum
                } else {
                    Defuzzifier::LargestOfMaximum
                }
            } else if hi <= 0.0 {
                if som {
                    Defuzzifier::LargestOfMaximum
                } else {
                    Defuzzifier::SmallestOfMaximum
                }
            } else {
                return Err(unsup(
                    dl,
                    dc,
                    &format!("{cons} on output `{vname}`"),
                    "MATLAB picks the maximum of smallest/largest absolute value; with a range across 0 that is neither the leftmost nor the rightmost maximum",
                ));
            }
        }
        ("wtaver", true) => Defuzzifier::WeightedAverage,
        ("wtsum", true) => Defuzzifier::WeightedSum,
        (_, false) => {
            return Err(unsup(
                dl,
                dc,
                &cons,
                "a Mamdani system needs 'centroid', 'bisector', 'mom', 'som' or 'lom'",
            ));
        }
        (_, true) => {
            return Err(unsup(
                dl,
                dc,
                &cons,
                "a Sugeno system needs 'wtaver' or 'wtsum'",
            ));
        }
    })
}

/// Reads the `[Rules]` lines, as many as `NumRules` says.
fn read_rules<T: Real>(
    rule_lines: &[(usize, &str)],
    system: &System<'_>,
    inputs: &[InputVariable<'static, T>],
    outputs: &[OutputVariable<'static, T>],
) -> Result<Vec<Rule<'static, T>>, FormatError> {
    let nr = system.num_rules;
    if rule_lines.len() != nr {
        let ln = rule_lines.last().map_or(system.line, |r| r.0);
        return Err(syn(
            ln,
            1,
            "[Rules]",
            &format!("{nr} rules (NumRules)"),
            &format!("{} rules", rule_lines.len()),
        ));
    }
    let mut rules = Vec::new();
    for (r, &(ln, line)) in rule_lines.iter().enumerate() {
        rules.push(rule::<T>(
            r,
            ln,
            line,
            inputs,
            outputs,
            system.by_fuzzylite,
        )?);
    }
    Ok(rules)
}

/// fuzzylite's names for the t-norms MATLAB lacks (its `.fis` export writes them).
fn fuzzylite_tnorm(name: &str) -> Option<TNorm> {
    Some(match name {
        "bounded_difference" => TNorm::BoundedDifference,
        "drastic_product" => TNorm::DrasticProduct,
        "einstein_product" => TNorm::EinsteinProduct,
        "hamacher_product" => TNorm::HamacherProduct,
        "nilpotent_minimum" => TNorm::NilpotentMinimum,
        _ => return None,
    })
}

/// fuzzylite's names for the s-norms MATLAB lacks (`normalized_sum` and `sum` have no
/// bounded engine norm).
fn fuzzylite_snorm(name: &str) -> Option<SNorm> {
    Some(match name {
        "bounded_sum" => SNorm::BoundedSum,
        "drastic_sum" => SNorm::DrasticSum,
        "einstein_sum" => SNorm::EinsteinSum,
        "hamacher_sum" => SNorm::HamacherSum,
        "nilpotent_maximum" => SNorm::NilpotentMaximum,
        _ => return None,
    })
}

/// `true` for a file written by fuzzylite (its `Version=` is fuzzylite's own, 4 and later;
/// MATLAB writes 2.0 or 3.0): its terms mean fuzzylite's term classes.
fn written_by_fuzzylite(sys: &Section<'_>) -> bool {
    sys.get("Version")
        .and_then(|e| e.value.split('.').next()?.trim().parse::<u32>().ok())
        .is_some_and(|major| major >= 4)
}

fn no_rule<T: Real>(e: &Entry<'_>) -> Result<NoRuleFired<T>, FormatError> {
    let v = e.value;
    let bad = || {
        syn(
            e.line,
            e.vcol,
            "NoRuleFired",
            "'default',<number>, 'hold',<number> or 'error'",
            v,
        )
    };
    if v == "'error'" {
        return Ok(NoRuleFired::Error);
    }
    let (kind, rest) = v.split_once(',').ok_or_else(bad)?;
    let x = parse_num(rest).filter(|x| x.is_finite()).ok_or_else(bad)?;
    match kind.trim() {
        "'default'" => Ok(NoRuleFired::Default(T::from_f64(x))),
        "'hold'" => Ok(NoRuleFired::HoldPrevious(T::from_f64(x))),
        _ => Err(bad()),
    }
}

fn index_of(section: &str, kind: &str) -> Option<usize> {
    let n = section.get(..kind.len())?;
    if !n.eq_ignore_ascii_case(kind) {
        return None;
    }
    let digits = &section[kind.len()..];
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) || digits.len() > 6 {
        return None;
    }
    digits.parse().ok()
}

type Var<T> = (String, Universe<T>, Vec<Term<'static, T>>);

fn variable<T: Real>(
    s: &Section<'_>,
    output: bool,
    sugeno: bool,
    fuzzylite: bool,
) -> Result<Var<T>, FormatError> {
    let kind = if output { "Output" } else { "Input" };
    for e in &s.entries {
        let ok = if e.ext {
            let keys: &[&str] = if output {
                &["NoRuleFired", "ClampToUniverse"]
            } else {
                &["OutOfRange"]
            };
            keys.iter().any(|k| k.eq_ignore_ascii_case(e.key))
        } else {
            ["Name", "Range", "NumMFs"]
                .iter()
                .any(|k| k.eq_ignore_ascii_case(e.key))
                || index_of(e.key, "MF").is_some()
        };
        if !ok {
            return Err(unsup(
                e.line,
                1,
                &format!("key `{}` in [{}]", e.key, s.name),
                "unknown key",
            ));
        }
    }
    let name = String::from(quoted(s.need("Name")?, "Name")?);
    let re = s.need("Range")?;
    let r = array(re.line, re.vcol, re.value, "Range")?;
    if r.len() != 2 {
        return Err(syn(
            re.line,
            re.vcol,
            "Range",
            "two numbers [min max]",
            re.value,
        ));
    }
    let universe = Universe::new(T::from_f64(r[0]), T::from_f64(r[1]));
    universe
        .check(&name)
        .map_err(|e| FormatError::definition(F, re.line, format!("Range of `{name}`"), e))?;
    let nm = integer(s.need("NumMFs")?, "NumMFs", 255)?;
    let mut terms = Vec::new();
    for k in 1..=nm {
        let e = s
            .entries
            .iter()
            .find(|e| !e.ext && index_of(e.key, "MF") == Some(k))
            .ok_or_else(|| {
                syn(
                    s.line,
                    1,
                    &format!("[{}]", s.name),
                    &format!("an `MF{k}=` line (NumMFs={nm})"),
                    "",
                )
            })?;
        terms.push(mf::<T>(e, &name, (output, sugeno, fuzzylite), kind)?);
    }
    if let Some(e) = s
        .entries
        .iter()
        .find(|e| !e.ext && index_of(e.key, "MF").is_some_and(|k| k == 0 || k > nm))
    {
        return Err(syn(
            e.line,
            1,
            "MF line",
            &format!("MF1..MF{nm} (NumMFs={nm})"),
            e.key,
        ));
    }
    Ok((name, universe, terms))
}

fn mf<T: Real>(
    e: &Entry<'_>,
    var: &str,
    (output, sugeno, fuzzylite): (bool, bool, bool),
    kind: &str,
) -> Result<Term<'static, T>, FormatError> {
    let v = e.value;
    let bad =
        |c: usize, exp: &str, f: &str| syn(e.line, c, &format!("{} of `{var}`", e.key), exp, f);
    // 'name':'type',[params]
    let rest = v
        .strip_prefix('\'')
        .ok_or_else(|| bad(e.vcol, "'name':'type',[params]", v))?;
    let q = rest
        .find('\'')
        .ok_or_else(|| bad(e.vcol, "a closing quote", v))?;
    let tname = &rest[..q];
    let rest = &rest[q + 1..];
    let lead = rest.len() - rest.trim_start().len();
    let rest = rest
        .trim_start()
        .strip_prefix(':')
        .ok_or_else(|| {
            bad(
                e.vcol + q + 2 + lead,
                "`:` after the term name",
                rest.trim(),
            )
        })?
        .trim_start();
    let tstart = v.len() - rest.len();
    let r2 = rest
        .strip_prefix('\'')
        .ok_or_else(|| bad(e.vcol + tstart, "a quoted type such as 'trimf'", rest))?;
    let q2 = r2
        .find('\'')
        .ok_or_else(|| bad(e.vcol + tstart, "a closing quote", rest))?;
    let ty = &r2[..q2];
    let after = r2[q2 + 1..].trim_start();
    let pstart = v.len() - after.len();
    let after = after
        .strip_prefix(',')
        .ok_or_else(|| bad(e.vcol + pstart, "`,` and the parameters", after))?;
    let pcol = e.vcol + v.len() - after.len();
    let p = array(e.line, pcol, after, &format!("parameters of `{tname}`"))?;
    let t = |x: f64| T::from_f64(x);
    let need = |n: usize| -> Result<(), FormatError> {
        if p.len() == n {
            Ok(())
        } else {
            Err(syn(
                e.line,
                pcol,
                &format!("'{ty}' parameters of `{tname}`"),
                &format!("{n} numbers"),
                &format!("{} numbers", p.len()),
            ))
        }
    };
    let by_fuzzylite = if fuzzylite || matches!(ty, "rampmf" | "rectmf" | "discretemf") {
        fuzzylite_term(ty, &p)
    } else {
        None
    };
    if let Some(r) = by_fuzzylite {
        let membership = r.map_err(|err| match err {
            ShapeError::Syntax(exp, found) => syn(
                e.line,
                pcol,
                &format!("'{ty}' parameters of `{tname}`"),
                &exp,
                &found,
            ),
            ShapeError::Unsupported(what, why) => unsup(
                e.line,
                e.vcol + tstart,
                &format!("{what} ('{ty}' term `{tname}` of `{var}`)"),
                &why,
            ),
        })?;
        let term = Term {
            name: Text::Owned(String::from(tname)),
            membership: shapes::cast(&membership),
        };
        term.check(var).map_err(|err| {
            FormatError::definition(F, e.line, format!("{} of `{var}`", e.key), err)
        })?;
        return Ok(term);
    }
    let membership = match ty {
        "constant" | "linear" if !(output && sugeno) => {
            return Err(unsup(
                e.line,
                e.vcol + tstart,
                &format!("'{ty}' term `{tname}` of {kind} `{var}`"),
                "constant and linear terms belong to the outputs of a Sugeno system",
            ));
        }
        "constant" => {
            need(1)?;
            Mf::Constant { value: t(p[0]) }
        }
        "linear" => Mf::Linear {
            coefficients: Seq::Owned(p.iter().map(|&x| t(x)).collect()),
        },
        _ => {
            let Some((class, n, order)) = as_class(ty) else {
                return Err(unsup(
                    e.line,
                    e.vcol + tstart,
                    &format!("membership function type '{ty}'"),
                    "not one of trimf, trapmf, gaussmf, gauss2mf, gbellmf, sigmf, dsigmf, psigmf, smf, zmf, pimf, linsmf, linzmf, constant, linear",
                ));
            };
            need(n)?;
            // MATLAB's meaning: `smf`, `zmf` and `pimf` step at the midpoint, as the engine does.
            shapes::cast(&shapes::shape(class, shapes::in_order(&p, order)))
        }
    };
    let term = Term {
        name: Text::Owned(String::from(tname)),
        membership,
    };
    term.check(var)
        .map_err(|err| FormatError::definition(F, e.line, format!("{} of `{var}`", e.key), err))?;
    Ok(term)
}

/// A `.fis` term type written by fuzzylite, as fuzzylite's term class (its semantics): the
/// class and the parameters in fuzzylite's order. `None` for the types MATLAB's meaning
/// covers (constant, linear) and unknown ones.
fn fuzzylite_term(ty: &str, p: &[f64]) -> Option<Result<Mf<'static, f64>, ShapeError>> {
    if ty == "discretemf" {
        return Some(shapes::fuzzylite("Discrete", p));
    }
    let (class, n, order) = as_class(ty)?;
    if p.len() != n {
        return Some(Err(ShapeError::Syntax(
            format!("{n} numbers"),
            format!("{} numbers", p.len()),
        )));
    }
    Some(shapes::fuzzylite(class, &shapes::in_order(p, order)))
}

/// A `.fis` term type as the fuzzylite class of the same shape: the class, the number of
/// parameters and where fuzzylite's order takes each from. `None` for `constant`, `linear`,
/// `discretemf` and unknown types.
fn as_class(ty: &str) -> Option<(&'static str, usize, &'static [usize])> {
    Some(match ty {
        "trimf" => ("Triangle", 3, &[0, 1, 2]),
        "trapmf" => ("Trapezoid", 4, &[0, 1, 2, 3]),
        "gaussmf" => ("Gaussian", 2, &[1, 0]),
        "gauss2mf" => ("GaussianProduct", 4, &[1, 0, 3, 2]),
        "gbellmf" => ("Bell", 3, &[2, 0, 1]),
        "sigmf" => ("Sigmoid", 2, &[1, 0]),
        "dsigmf" => ("SigmoidDifference", 4, &[1, 0, 2, 3]),
        "psigmf" => ("SigmoidProduct", 4, &[1, 0, 2, 3]),
        "smf" => ("SShape", 2, &[0, 1]),
        "zmf" => ("ZShape", 2, &[0, 1]),
        "pimf" => ("PiShape", 4, &[0, 1, 2, 3]),
        "rampmf" | "linsmf" => ("Ramp", 2, &[0, 1]),
        "linzmf" => ("Ramp", 2, &[1, 0]),
        "rectmf" => ("Rectangle", 2, &[0, 1]),
        _ => return None,
    })
}

fn rule<T: Real>(
    r: usize,
    ln: usize,
    line: &str,
    inputs: &[InputVariable<'static, T>],
    outputs: &[OutputVariable<'static, T>],
    fuzzylite: bool,
) -> Result<Rule<'static, T>, FormatError> {
    let construct = format!("rule {}", r + 1);
    let form = "`in1 .. inN, out1 .. outM (weight) : connective`";
    let Some(comma) = line.find(',') else {
        return Err(syn(ln, 1, &construct, form, line.trim()));
    };
    let Some(open) = line[comma..].find('(').map(|i| i + comma) else {
        return Err(syn(ln, col(line, line.len()), &construct, "`(weight)`", ""));
    };
    let Some(close) = line[open..].find(')').map(|i| i + open) else {
        return Err(syn(ln, col(line, line.len()), &construct, "`)`", ""));
    };
    let Some(colon) = line[close..].find(':').map(|i| i + close) else {
        return Err(syn(
            ln,
            col(line, line.len()),
            &construct,
            "`: connective`",
            "",
        ));
    };
    let ints = |from: usize, to: usize, n: usize, what: &str| -> Result<Vec<Index>, FormatError> {
        let seg = &line[from..to];
        let ws = words(seg);
        if ws.len() != n {
            let c = ws.get(n).map_or(col(line, to), |w| col(line, from + w.0));
            return Err(syn(
                ln,
                c,
                &construct,
                &format!("{n} {what} indices"),
                &format!("{} indices", ws.len()),
            ));
        }
        ws.iter()
            .map(|&(o, w)| {
                let at = col(line, from + o);
                if let Ok(k) = w.parse::<i64>() {
                    return Ok(Index::whole(k, at));
                }
                // fuzzylite writes every index with its decimals (`2.000 1.000 , 3.000`): a
                // whole number so written is that index.
                let value = parse_num(w).filter(|v| -1e9 < *v && *v < 1e9);
                // Exactly whole (the comparison is meant exact).
                #[allow(clippy::float_cmp)]
                if let Some(v) = value.filter(|v| (*v as i64) as f64 == *v) {
                    return Ok(Index::whole(v as i64, at));
                }
                let Some(v) = value.filter(|_| w.contains('.')) else {
                    return Err(syn(ln, at, &construct, "a whole-number index", w));
                };
                let hedge = fuzzylite_hedge(v);
                match hedge {
                    Some((name, hedges)) if fuzzylite => {
                        let whole = if v < 0.0 { -v } else { v } as i64;
                        Ok(Index {
                            k: if v < 0.0 { -whole } else { whole },
                            negative: v < 0.0,
                            hedges,
                            name,
                            at,
                        })
                    }
                    Some((name, _)) => Err(unsup(
                        ln,
                        at,
                        &format!("{construct}: index {w} (fuzzylite's hedge `{name}`)"),
                        "a fractional index is a fuzzylite hedge, read only in a file with \
                         fuzzylite's `Version` (4 and later); MATLAB's indices are whole numbers",
                    )),
                    None => Err(unsup(
                        ln,
                        at,
                        &format!("{construct}: index {w}"),
                        if fuzzylite {
                            "fuzzylite's .fis hedges are the fractions .01 (seldom), .05 \
                             (somewhat), .2 (very), .3 (extremely), .4 (very very) and .99 (any)"
                        } else {
                            "fractional indices are not MATLAB's rule format"
                        },
                    )),
                }
            })
            .collect()
    };
    let ante = ints(0, comma, inputs.len(), "input")?;
    let cons = ints(comma + 1, open, outputs.len(), "output")?;
    let wtext = line[open + 1..close].trim();
    let weight = parse_num(wtext)
        .filter(|w| (0.0..=1.0).contains(w))
        .ok_or_else(|| {
            syn(
                ln,
                col(line, open + 1),
                &construct,
                "a weight between 0 and 1",
                wtext,
            )
        })?;
    let ctext = line[colon + 1..].trim();
    let conn = match ctext {
        "1" => Node::And,
        "2" => Node::Or,
        _ => {
            let lead = line[colon + 1..].len() - line[colon + 1..].trim_start().len();
            return Err(syn(
                ln,
                col(line, colon + 1 + lead),
                &construct,
                "connective 1 (AND) or 2 (OR)",
                ctext,
            ));
        }
    };
    if !line[close + 1..colon].trim().is_empty() {
        return Err(syn(
            ln,
            col(line, close + 1),
            &construct,
            "`:`",
            line[close + 1..colon].trim(),
        ));
    }
    let mut nodes = Vec::new();
    for (i, x) in ante.iter().enumerate() {
        let k = x.k;
        if k == 0 && x.hedges.is_empty() {
            continue;
        }
        let nt = i64::from(inputs[i].terms.len() as u8);
        // fuzzylite's `x is any` is the index 0.99 (no term): read as the first term under
        // `Any`, as the FLL reader does.
        let any_alone = k == 0 && x.hedges == [Hedge::Any];
        if k != 0 && x.hedges == [Hedge::Any] {
            // fuzzylite's importer makes `x is any t` of it, which its rule parser does not
            // load (the rule is dropped); its exporter writes `x is any` as 0.99.
            return Err(unsup(
                ln,
                x.at,
                &format!("{construct}: index {k}.99 (fuzzylite's hedge `any` with a term)"),
                "fuzzylite cannot load `any` followed by a term and drops the rule; `x is any` is 0.99",
            ));
        }
        if k.abs() > nt || (k == 0 && !any_alone) {
            return Err(syn(
                ln,
                x.at,
                &construct,
                &format!("a term index of input {} between -{nt} and {nt}", i + 1),
                &format!(
                    "{k}{}",
                    if k == 0 {
                        format!(" ({})", x.name)
                    } else {
                        String::new()
                    }
                ),
            ));
        }
        let first = nodes.is_empty();
        nodes.push(Node::Is {
            input: i as u8,
            term: (k.abs() - 1).max(0) as u8,
        });
        // fuzzylite reads `-2.3` as `not extremely` of term 2: the hedge applies first, NOT
        // last (outermost).
        nodes.extend(x.hedges.iter().map(|&h| Node::Hedge(h)));
        if x.negative || k < 0 {
            nodes.push(Node::Not);
        }
        if !first {
            nodes.push(conn);
        }
    }
    if nodes.is_empty() {
        return Err(syn(
            ln,
            1,
            &construct,
            "at least one non-zero input index",
            "only zeros",
        ));
    }
    let mut consequents = Vec::new();
    for (o, x) in cons.iter().enumerate() {
        let k = x.k;
        if k == 0 && x.hedges.is_empty() {
            continue;
        }
        if fuzzylite && (x.negative || k < 0 || !x.hedges.is_empty()) {
            let name = if x.hedges.is_empty() {
                "not"
            } else if x.negative {
                match x.name {
                    "seldom" => "not seldom",
                    "somewhat" => "not somewhat",
                    "very" => "not very",
                    "extremely" => "not extremely",
                    "very very" => "not very very",
                    _ => "not any",
                }
            } else {
                x.name
            };
            return Err(unsup(
                ln,
                x.at,
                &format!("{construct}: hedge `{name}` in a consequent"),
                "fuzzylite applies consequent hedges to the activation degree, the engine to the term's membership",
            ));
        }
        let nt = i64::from(outputs[o].terms.len() as u8);
        if k.abs() > nt {
            return Err(syn(
                ln,
                col(line, comma + 1),
                &construct,
                &format!("a term index of output {} between -{nt} and {nt}", o + 1),
                &format!("{k}"),
            ));
        }
        let hedges = if k < 0 {
            Hedges::new(&[Hedge::Not]).unwrap_or_default()
        } else {
            Hedges::NONE
        };
        consequents.push(Consequent {
            output: o as u8,
            term: (k.abs() - 1) as u8,
            hedges,
        });
    }
    if consequents.is_empty() {
        return Err(syn(
            ln,
            col(line, comma + 1),
            &construct,
            "at least one non-zero output index",
            "only zeros",
        ));
    }
    Ok(Rule {
        antecedent: Seq::Owned(nodes),
        consequents: Seq::Owned(consequents),
        weight: T::from_f64(weight),
    })
}

// ---- writing ----------------------------------------------------------------------------

/// One rule index: the signed term index (0: absent) and, in a file fuzzylite wrote, the
/// hedges of its fraction (innermost first) and whether it was negative (NOT, outermost).
struct Index {
    k: i64,
    negative: bool,
    hedges: Vec<Hedge>,
    /// fuzzylite's name of the hedges, for errors.
    name: &'static str,
    at: usize,
}

impl Index {
    fn whole(k: i64, at: usize) -> Self {
        Self {
            k,
            negative: k < 0,
            hedges: Vec::new(),
            name: "",
            at,
        }
    }
}

/// fuzzylite's `.fis` hedges: the fraction of a rule index (its `FisExporter` adds them up,
/// its `FisImporter` reads these, within fuzzylite's tolerance 1e-6; a negative index adds
/// `not`, outermost), fuzzylite's name and the engine's hedges, innermost first. Every one
/// has its exact engine hedge; fuzzylite's `extremely` is contrast intensification.
const FUZZYLITE_HEDGES: [(&str, &str, &[Hedge]); 6] = [
    ("01", "seldom", &[Hedge::Seldom]),
    ("05", "somewhat", &[Hedge::Somewhat]),
    ("2", "very", &[Hedge::Very]),
    ("3", "extremely", &[Hedge::Intensify]),
    ("4", "very very", &[Hedge::Very, Hedge::Very]),
    ("99", "any", &[Hedge::Any]),
];

/// The hedges fuzzylite's `.fis` encodes in the fraction of a rule index (`1.05` is
/// `somewhat` of the first term): fuzzylite's name and the engine's hedges, innermost first;
/// `None` for a fraction that is no hedge of fuzzylite's.
fn fuzzylite_hedge(index: f64) -> Option<(&'static str, Vec<Hedge>)> {
    let magnitude = if index < 0.0 { -index } else { index };
    let fraction = magnitude - (magnitude as i64) as f64;
    FUZZYLITE_HEDGES.iter().find_map(|&(digits, name, hedges)| {
        let x = parse_num(&format!("0.{digits}")).unwrap_or(f64::NAN);
        (-1e-6 < fraction - x && fraction - x < 1e-6).then(|| (name, hedges.to_vec()))
    })
}

fn wunsup(construct: String, reason: &str) -> FormatError {
    FormatError::unsupported(F, 0, 0, construct, reason)
}

fn n<T: Real>(v: T) -> String {
    num(v, "Inf", "NaN")
}

fn params<T: Real>(p: &[T]) -> String {
    let v: Vec<String> = p.iter().map(|&x| n(x)).collect();
    format!("[{}]", v.join(" "))
}

fn mf_text<T: Real>(
    m: &Mf<'_, T>,
    var: &str,
    term: &str,
) -> Result<(String, &'static str), FormatError> {
    let (ty, p): (&str, Vec<T>) = match m {
        Mf::Triangle { left, peak, right } => ("trimf", vec![*left, *peak, *right]),
        Mf::Trapezoid { a, b, c, d } => ("trapmf", vec![*a, *b, *c, *d]),
        Mf::Rectangle { start, end } => ("trapmf", vec![*start, *start, *end, *end]),
        Mf::Ramp { start, end } => {
            if start < end {
                ("trapmf", vec![*start, *end, T::INFINITY, T::INFINITY])
            } else {
                (
                    "trapmf",
                    vec![T::NEG_INFINITY, T::NEG_INFINITY, *end, *start],
                )
            }
        }
        Mf::Gaussian { mean, sigma } => ("gaussmf", vec![*sigma, *mean]),
        Mf::Gaussian2 {
            mean1,
            sigma1,
            mean2,
            sigma2,
        } => ("gauss2mf", vec![*sigma1, *mean1, *sigma2, *mean2]),
        Mf::Bell {
            center,
            width,
            slope,
        } => ("gbellmf", vec![*width, *slope, *center]),
        Mf::Sigmoid { center, slope } => ("sigmf", vec![*slope, *center]),
        Mf::SigmoidDifference {
            slope1,
            center1,
            slope2,
            center2,
        } => ("dsigmf", vec![*slope1, *center1, *slope2, *center2]),
        Mf::SigmoidProduct {
            slope1,
            center1,
            slope2,
            center2,
        } => ("psigmf", vec![*slope1, *center1, *slope2, *center2]),
        Mf::SShape { start, end } => ("smf", vec![*start, *end]),
        Mf::ZShape { start, end } => ("zmf", vec![*start, *end]),
        Mf::PiShape { a, b, c, d } => ("pimf", vec![*a, *b, *c, *d]),
        Mf::Constant { value } => ("constant", vec![*value]),
        Mf::Linear { coefficients } => ("linear", coefficients.to_vec()),
        Mf::Singleton { .. } | Mf::PiecewiseLinear { .. } => {
            return Err(wunsup(
                format!("term `{term}` of `{var}`"),
                "MATLAB has no singleton or point-list membership function",
            ));
        }
    };
    Ok((format!("'{ty}',{}", params(&p)), ty))
}

fn quote_ok(s: &str, what: String) -> Result<(), FormatError> {
    if s.contains('\'') || s.contains('\n') || s.contains('\r') {
        Err(wunsup(
            what,
            "a name with a quote or a line break cannot be written",
        ))
    } else {
        Ok(())
    }
}

/// One clause of MATLAB's index form: input, term, NOT (outermost) and the hedges under it,
/// outermost first.
type Clause = (u8, u8, bool, Vec<Hedge>);

/// Collects the clauses of a rule that MATLAB's index form can hold: an AND or OR chain of
/// (possibly negated and hedged) propositions; the hedges are checked by the caller.
fn clauses(e: &Expr, op: &mut Option<bool>, out: &mut Vec<Clause>, left_deep: &mut bool) -> bool {
    match e {
        Expr::Is { .. } | Expr::Not(_) | Expr::Hedge(..) => {
            let mut hedges = Vec::new();
            let mut at = e;
            loop {
                match at {
                    Expr::Is { input, term } => {
                        let neg = hedges.first() == Some(&Hedge::Not);
                        if neg {
                            hedges.remove(0);
                        }
                        out.push((*input, *term, neg, hedges));
                        return true;
                    }
                    Expr::Not(inner) => {
                        hedges.push(Hedge::Not);
                        at = inner;
                    }
                    Expr::Hedge(h, inner) => {
                        hedges.push(*h);
                        at = inner;
                    }
                    Expr::And(..) | Expr::Or(..) => return false,
                }
            }
        }
        Expr::And(a, b) | Expr::Or(a, b) => {
            let is_and = matches!(e, Expr::And(..));
            if *op.get_or_insert(is_and) != is_and {
                return false;
            }
            if matches!(**b, Expr::And(..) | Expr::Or(..)) {
                *left_deep = false;
            }
            clauses(a, op, out, left_deep) && clauses(b, op, out, left_deep)
        }
    }
}

/// The fraction fuzzylite's `.fis` encodes the hedges under a clause's NOT with (outermost
/// first), or the error naming them.
fn fuzzylite_fraction(
    hedges: &[Hedge],
    r: usize,
    var: &str,
    fuzzylite: bool,
) -> Result<&'static str, FormatError> {
    if hedges.is_empty() {
        return Ok("");
    }
    let words: Vec<&str> = hedges.iter().map(|h| h.keyword()).collect();
    let construct = format!("rule {}: hedge `{}` on `{var}`", r + 1, words.join(" "));
    if !fuzzylite {
        return Err(wunsup(
            construct,
            "MATLAB's rule indices are whole numbers (NOT is a negative index) and have no \
             hedges; fuzzylite's .fis dialect writes them as index fractions",
        ));
    }
    let inner_first: Vec<Hedge> = hedges.iter().rev().copied().collect();
    FUZZYLITE_HEDGES
        .iter()
        .find(|h| h.2 == inner_first.as_slice())
        .map(|h| h.0)
        .ok_or_else(|| {
            wunsup(
                construct,
                if hedges.contains(&Hedge::Extremely) {
                    "fuzzylite's `extremely` (.3) is contrast intensification (the engine's \
                     Intensify); it has no cube"
                } else {
                    "fuzzylite's .fis hedges are NOT (outermost) over one of seldom (.01), \
                     somewhat (.05), very (.2), intensify (fuzzylite's extremely, .3), very \
                     very (.4) and any (.99)"
                },
            )
        })
}

fn tnorm_name(t: TNorm, fuzzylite: bool) -> Result<&'static str, TNorm> {
    Ok(match t {
        TNorm::Minimum => "min",
        TNorm::AlgebraicProduct => "prod",
        TNorm::BoundedDifference if fuzzylite => "bounded_difference",
        TNorm::DrasticProduct if fuzzylite => "drastic_product",
        TNorm::EinsteinProduct if fuzzylite => "einstein_product",
        TNorm::HamacherProduct if fuzzylite => "hamacher_product",
        TNorm::NilpotentMinimum if fuzzylite => "nilpotent_minimum",
        t => return Err(t),
    })
}

fn snorm_name(s: SNorm, fuzzylite: bool) -> Result<&'static str, SNorm> {
    Ok(match s {
        SNorm::Maximum => "max",
        SNorm::AlgebraicSum => "probor",
        SNorm::BoundedSum if fuzzylite => "bounded_sum",
        SNorm::DrasticSum if fuzzylite => "drastic_sum",
        SNorm::EinsteinSum if fuzzylite => "einstein_sum",
        SNorm::HamacherSum if fuzzylite => "hamacher_sum",
        SNorm::NilpotentMaximum if fuzzylite => "nilpotent_maximum",
        s => return Err(s),
    })
}

/// Writes a definition as a `.fis` file for MATLAB ([`Dialect::Standard`]).
///
/// # Errors
/// [`ErrorKind::Unsupported`](super::ErrorKind::Unsupported) naming the first construct the
/// format cannot hold exactly (see the module docs), or a definition error.
pub fn write<T: Real>(def: &Definition<'_, T>) -> Result<String, FormatError> {
    write_dialect(def, Dialect::Standard)
}

/// Writes a definition as a `.fis` file in `dialect`: [`Dialect::Standard`] for MATLAB,
/// [`Dialect::Fuzzylite`] for fuzzylite's `FisImporter` (see the module docs).
///
/// # Errors
/// [`ErrorKind::Unsupported`](super::ErrorKind::Unsupported) naming the first construct the
/// dialect cannot hold exactly (and for [`Dialect::JFuzzyLogic`], which has no `.fis`), or a
/// definition error.
pub fn write_dialect<T: Real>(
    def: &Definition<'_, T>,
    dialect: Dialect,
) -> Result<String, FormatError> {
    use core::fmt::Write;
    let fuzzylite = match dialect {
        Dialect::Standard => false,
        Dialect::Fuzzylite => true,
        d => {
            return Err(wunsup(
                format!("dialect `{}`", d.name()),
                ".fis files have the dialects standard (MATLAB) and fuzzylite",
            ));
        }
    };
    crate::system::FuzzySystem::new(def.clone())
        .map_err(|e| FormatError::definition(F, 0, "system", e))?;
    let ops = def.operators;
    let sugeno = def
        .outputs
        .first()
        .is_some_and(|o| o.defuzzifier.is_sugeno());
    if def
        .outputs
        .iter()
        .any(|o| o.defuzzifier.is_sugeno() != sugeno)
    {
        return Err(wunsup(
            "outputs".into(),
            "MATLAB systems are all Mamdani or all Sugeno",
        ));
    }
    let and = tnorm_name(ops.conjunction, fuzzylite).map_err(|t| {
        wunsup(
            format!("conjunction {t:?}"),
            "MATLAB's AndMethod is min or prod",
        )
    })?;
    let or = snorm_name(ops.disjunction, fuzzylite).map_err(|s| {
        wunsup(
            format!("disjunction {s:?}"),
            "MATLAB's OrMethod is max or probor",
        )
    })?;
    let imp = tnorm_name(ops.implication, fuzzylite).map_err(|t| {
        wunsup(
            format!("implication {t:?}"),
            "MATLAB's ImpMethod is min or prod",
        )
    })?;
    let agg = match ops.aggregation {
        SNorm::BoundedSum if sugeno && !fuzzylite => "sum",
        a => snorm_name(a, fuzzylite).map_err(|s| {
            wunsup(
                format!("aggregation {s:?}"),
                "MATLAB's AggMethod is max or probor (its sum is unbounded)",
            )
        })?,
    };
    let mut defuzz: Option<&str> = None;
    for o in def.outputs.iter() {
        let lo = o.universe.min.to_f64();
        let hi = o.universe.max.to_f64();
        let m = match o.defuzzifier {
            Defuzzifier::Centroid => "centroid",
            Defuzzifier::Bisector => "bisector",
            Defuzzifier::MeanOfMaximum => "mom",
            Defuzzifier::SmallestOfMaximum | Defuzzifier::LargestOfMaximum => {
                let smallest = o.defuzzifier == Defuzzifier::SmallestOfMaximum;
                if lo >= 0.0 {
                    if smallest { "som" } else { "lom" }
                } else if hi <= 0.0 {
                    if smallest { "lom" } else { "som" }
                } else {
                    return Err(wunsup(
                        format!("defuzzifier {:?} of `{}`", o.defuzzifier, o.name),
                        "MATLAB's som/lom pick by absolute value; on a range across 0 that is not the leftmost/rightmost maximum",
                    ));
                }
            }
            Defuzzifier::WeightedAverage => "wtaver",
            Defuzzifier::WeightedSum => "wtsum",
        };
        if defuzz.is_some_and(|d| d != m) {
            return Err(wunsup(
                "defuzzifiers".into(),
                "MATLAB has one DefuzzMethod for all outputs",
            ));
        }
        defuzz = Some(m);
    }
    quote_ok(&def.name, "system name".into())?;
    let mut s = String::new();
    let _ = writeln!(s, "[System]");
    let _ = writeln!(s, "Name='{}'", &*def.name);
    let _ = writeln!(s, "Type='{}'", if sugeno { "sugeno" } else { "mamdani" });
    // fuzzylite's `FisImporter` ignores `Version`; this reader takes 4 and later as
    // fuzzylite's (its term classes, no value when no rule fires).
    let _ = writeln!(s, "Version={}", if fuzzylite { "6.0" } else { "2.0" });
    let _ = writeln!(s, "NumInputs={}", def.inputs.len());
    let _ = writeln!(s, "NumOutputs={}", def.outputs.len());
    let _ = writeln!(s, "NumRules={}", def.rules.len());
    let _ = writeln!(s, "AndMethod='{and}'");
    let _ = writeln!(s, "OrMethod='{or}'");
    let _ = writeln!(s, "ImpMethod='{imp}'");
    let _ = writeln!(s, "AggMethod='{agg}'");
    let _ = writeln!(s, "DefuzzMethod='{}'", defuzz.unwrap_or("centroid"));
    if def.resolution != DEFAULT_RESOLUTION {
        let _ = writeln!(s, "%{EXT} Resolution={}", def.resolution);
    }
    for (i, v) in def.inputs.iter().enumerate() {
        if fuzzylite && v.out_of_range != OutOfRange::Allow {
            return Err(wunsup(
                format!("input `{}`: {:?}", v.name, v.out_of_range),
                "fuzzylite uses an input outside its range as it is",
            ));
        }
        let _ = writeln!(s, "\n[Input{}]", i + 1);
        var_text(&mut s, &v.name, v.universe, &v.terms, fuzzylite)?;
        match v.out_of_range {
            OutOfRange::Allow => {}
            OutOfRange::Clamp => {
                let _ = writeln!(s, "%{EXT} OutOfRange='clamp'");
            }
            OutOfRange::Reject => {
                let _ = writeln!(s, "%{EXT} OutOfRange='reject'");
            }
        }
    }
    for (i, v) in def.outputs.iter().enumerate() {
        if fuzzylite && (v.no_rule_fired != NoRuleFired::Error || v.clamp_to_universe) {
            return Err(wunsup(
                format!(
                    "output `{}`: {}",
                    v.name,
                    if v.clamp_to_universe {
                        "clamp_to_universe"
                    } else {
                        "a value when no rule fires"
                    }
                ),
                "fuzzylite reads a .fis output without a value when no rule fires (nan) and \
                 unclamped (NoRuleFired::Error, no clamping); its .fll and .fcl hold the others",
            ));
        }
        let _ = writeln!(s, "\n[Output{}]", i + 1);
        var_text(&mut s, &v.name, v.universe, &v.terms, fuzzylite)?;
        let mid = (v.universe.min + v.universe.max) * T::HALF;
        match v.no_rule_fired {
            NoRuleFired::Default(d) if d == mid => {}
            NoRuleFired::Default(d) => {
                let _ = writeln!(s, "%{EXT} NoRuleFired='default',{}", n(d));
            }
            NoRuleFired::HoldPrevious(d) => {
                let _ = writeln!(s, "%{EXT} NoRuleFired='hold',{}", n(d));
            }
            // fuzzylite's dialect: the reading of a file with fuzzylite's `Version`.
            NoRuleFired::Error if fuzzylite => {}
            NoRuleFired::Error => {
                let _ = writeln!(s, "%{EXT} NoRuleFired='error'");
            }
        }
        if v.clamp_to_universe {
            let _ = writeln!(s, "%{EXT} ClampToUniverse=1");
        }
    }
    let _ = writeln!(s, "\n[Rules]");
    for (r, rule) in def.rules.iter().enumerate() {
        let bad = || {
            wunsup(
                format!("rule {}", r + 1),
                "MATLAB's index form holds an AND or an OR of (possibly negated) propositions, one per input, and no hedges",
            )
        };
        let e = tree(&rule.antecedent).ok_or_else(bad)?;
        let mut op = None;
        let mut cl = Vec::new();
        let mut left_deep = true;
        if !clauses(&e, &mut op, &mut cl, &mut left_deep) {
            return Err(bad());
        }
        let is_and = op.unwrap_or(true);
        let mut ante = vec![String::new(); def.inputs.len()];
        for (i, t, neg, hedges) in &cl {
            let slot = &mut ante[*i as usize];
            if !slot.is_empty() {
                return Err(wunsup(
                    format!("rule {}", r + 1),
                    "an input appears twice; MATLAB's index form has one clause per input",
                ));
            }
            let var = &def.inputs[*i as usize].name;
            let frac = fuzzylite_fraction(hedges, r, var, fuzzylite)?;
            let sign = if *neg { "-" } else { "" };
            let dot = if frac.is_empty() { "" } else { "." };
            // fuzzylite's `x is any` has no term (0.99; it cannot load `any t`).
            let k = if frac == "99" { 0 } else { *t as i64 + 1 };
            *slot = format!("{sign}{k}{dot}{frac}");
        }
        for slot in &mut ante {
            if slot.is_empty() {
                slot.push('0');
            }
        }
        let in_order = left_deep && cl.windows(2).all(|w| w[0].0 < w[1].0);
        let exact_any_order = if is_and {
            ops.conjunction == TNorm::Minimum
                || (cl.len() <= 2 && ops.conjunction == TNorm::AlgebraicProduct)
        } else {
            ops.disjunction == SNorm::Maximum
                || (cl.len() <= 2 && ops.disjunction == SNorm::AlgebraicSum)
        };
        if !in_order && !exact_any_order {
            return Err(wunsup(
                format!("rule {}", r + 1),
                "MATLAB combines clauses left to right in input order; this rule's order differs and its norm is not exactly associative",
            ));
        }
        let mut outs = vec![0i64; def.outputs.len()];
        for c in rule.consequents.iter() {
            let neg = match c.hedges.as_slice() {
                [] => false,
                [Hedge::Not] if !fuzzylite => true,
                _ if fuzzylite => {
                    return Err(wunsup(
                        format!("rule {}: consequent hedges", r + 1),
                        "fuzzylite applies consequent hedges to the activation degree, the engine to the term's membership",
                    ));
                }
                _ => {
                    return Err(wunsup(
                        format!("rule {}", r + 1),
                        "MATLAB consequents take only NOT (a negative index), no other hedges",
                    ));
                }
            };
            let slot = &mut outs[c.output as usize];
            if *slot != 0 {
                return Err(wunsup(
                    format!("rule {}", r + 1),
                    "an output appears twice; MATLAB's index form has one conclusion per output",
                ));
            }
            *slot = (c.term as i64 + 1) * if neg { -1 } else { 1 };
        }
        let o: Vec<String> = outs.iter().map(|k| format!("{k}")).collect();
        let conn = if cl.len() > 1 && !is_and { 2 } else { 1 };
        let _ = writeln!(
            s,
            "{}, {} ({}) : {conn}",
            ante.join(" "),
            o.join(" "),
            n(rule.weight)
        );
    }
    Ok(s)
}

fn var_text<T: Real>(
    s: &mut String,
    name: &str,
    u: Universe<T>,
    terms: &[Term<'_, T>],
    fuzzylite: bool,
) -> Result<(), FormatError> {
    use core::fmt::Write;
    quote_ok(name, format!("variable `{name}`"))?;
    let _ = writeln!(s, "Name='{name}'");
    let _ = writeln!(s, "Range=[{} {}]", n(u.min), n(u.max));
    let _ = writeln!(s, "NumMFs={}", terms.len());
    for (k, t) in terms.iter().enumerate() {
        quote_ok(&t.name, format!("term `{}`", t.name))?;
        let text = if fuzzylite {
            fuzzylite_mf_text(&t.membership, name, &t.name)?
        } else {
            mf_text(&t.membership, name, &t.name)?.0
        };
        let _ = writeln!(s, "MF{}='{}':{text}", k + 1, &*t.name);
    }
    Ok(())
}

/// A term in fuzzylite's `.fis` dialect: fuzzylite's `rectmf`/`rampmf` for rectangles and
/// ramps, MATLAB's types otherwise (infinities as `inf`, which fuzzylite parses), each
/// checked to read back (as fuzzylite's class) as the same function.
fn fuzzylite_mf_text<T: Real>(m: &Mf<'_, T>, var: &str, term: &str) -> Result<String, FormatError> {
    let (ty, p): (&str, Vec<T>) = match m {
        Mf::Rectangle { start, end } => ("rectmf", vec![*start, *end]),
        Mf::Ramp { start, end } => ("rampmf", vec![*start, *end]),
        _ => {
            let (text, ty) = mf_text(m, var, term)?;
            let p = match m {
                Mf::Constant { .. } | Mf::Linear { .. } => return Ok(text),
                _ => params_of(&text),
            };
            // fuzzylite's number parser takes `inf`/`-inf`, not MATLAB's `Inf`.
            return check_fuzzylite(ty, &p, m, var, term).map(|()| text.replace("Inf", "inf"));
        }
    };
    let f: Vec<f64> = p.iter().map(|x| x.to_f64()).collect();
    check_fuzzylite(ty, &f, m, var, term)?;
    Ok(format!("'{ty}',{}", params(&p)).replace("Inf", "inf"))
}

/// The numbers of a written `'type',[a b c]`.
fn params_of(text: &str) -> Vec<f64> {
    let inner = text
        .split_once('[')
        .map_or("", |(_, r)| r.trim_end_matches(']'));
    inner.split_whitespace().filter_map(parse_num).collect()
}

/// `Ok` if fuzzylite's class of `ty` with parameters `p` is the function `m`.
fn check_fuzzylite<T: Real>(
    ty: &str,
    p: &[f64],
    m: &Mf<'_, T>,
    var: &str,
    term: &str,
) -> Result<(), FormatError> {
    let back = fuzzylite_term(ty, p).map(|r| r.map(|m| shapes::cast::<T>(&m)));
    match back {
        Some(Ok(b)) if format!("{b:?}") == format!("{m:?}") => Ok(()),
        _ => Err(wunsup(
            format!("term `{term}` of `{var}` ('{ty}')"),
            "fuzzylite's class of this type is another function (or has no such parameters)",
        )),
    }
}
