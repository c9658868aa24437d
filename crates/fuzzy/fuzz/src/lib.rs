//! The property the fuzz targets check, shared with the corpus replay test
//! (`crates/fuzzy/tests/formats_corpus.rs` includes this file).
//!
//! For one input and one reader, [`check`] asserts that:
//! - the byte entry ([`formats::text_of`], then the reader) and the text entry (the bytes as
//!   lossy UTF-8) never panic, and every error they return is well formed: a non-empty message,
//!   a line inside the text and a column inside that line;
//! - whatever reads (as `f64`, and as `f32`) is a valid system;
//! - writing it back in the same format gives text that reads back to the same definition, and
//!   writing that again gives the same text (the writer is a fixpoint);
//! - writing it in each other format (and FCL dialect: standard, fuzzylite, jFuzzyLogic) that
//!   can hold it gives text that reads back to a system with the same outputs on a grid of
//!   inputs (errors included), and writing that again gives the same text.
//!
//! Any violation panics with the input, the written text and what differed.

use braitenberg_fuzzy::formats::{self, Dialect, Format, FormatError, fcl, fis, fll};
use braitenberg_fuzzy::{Definition, FuzzySystem};

type Def = Definition<'static, f64>;

/// The three formats, in a fixed order.
pub const FORMATS: [Format; 3] = [Format::Fis, Format::Fll, Format::Fcl];

/// Most evaluations per comparison of two systems.
const MAX_POINTS: usize = 48;

/// Resolution used when comparing outputs (files may ask for up to ten million samples).
const COMPARE_RESOLUTION: usize = 257;

/// The short name of a format (`"fis"`, `"fll"`, `"fcl"`).
pub fn name(format: Format) -> &'static str {
    match format {
        Format::Fis => "fis",
        Format::Fll => "fll",
        Format::Fcl => "fcl",
    }
}

/// Runs every check of this module on `data` read with `format`'s reader; panics on a
/// violation.
pub fn check(format: Format, data: &[u8]) {
    match formats::text_of(name(format), data) {
        Ok(text) => check_text(format, text),
        Err(e) => {
            let lossy = String::from_utf8_lossy(data);
            well_formed(&e, &lossy);
        }
    }
    if std::str::from_utf8(data).is_err() {
        // The text entry sees what an editor would show for the same bytes.
        check_text(format, &String::from_utf8_lossy(data));
    }
}

/// [`check`] for text already in memory.
pub fn check_text(format: Format, text: &str) {
    let f32_result = match format {
        Format::Fis => fis::read_as::<f32>(text),
        Format::Fll => fll::read_as::<f32>(text),
        Format::Fcl => fcl::read_as::<f32>(text),
    };
    match f32_result {
        Ok(def) => {
            if let Err(e) = FuzzySystem::new(def) {
                panic!(
                    "{}: the f32 reader returned an invalid system: {e}",
                    name(format)
                );
            }
        }
        Err(e) => well_formed(&e, text),
    }
    match format.read(text) {
        Ok(def) => round_trips(format, &def),
        Err(e) => well_formed(&e, text),
    }
}

/// An error has a message, and its position (if any) is inside `text`.
fn well_formed(e: &FormatError, text: &str) {
    let msg = e.to_string();
    assert!(!msg.trim().is_empty(), "empty error message: {e:?}");
    if e.line == 0 {
        assert_eq!(e.column, 0, "a column without a line: {e:?}");
        return;
    }
    let lines: Vec<&str> = text.split('\n').collect();
    assert!(
        e.line <= lines.len(),
        "line {} of a text with {} lines: {msg}",
        e.line,
        lines.len()
    );
    let chars = lines[e.line - 1].chars().count();
    assert!(
        e.column <= chars + 1,
        "column {} of line {} with {chars} characters: {msg}",
        e.column,
        e.line
    );
}

/// Two definitions are the same (`NaN` equal to itself; `-0.0` and `0.0` distinct).
fn without_mamdani_output_locks(def: &Def) -> Def {
    let mut def = def.clone();
    let mut outputs = def.outputs.to_vec();
    for o in &mut outputs {
        if !o.defuzzifier.is_sugeno() {
            o.clamp_to_universe = false;
        }
    }
    def.outputs = outputs.into();
    def
}

/// `def` as MATLAB `.fis` writes it: rectangles and ramps become the `trapmf` of the same
/// degrees (MATLAB has neither), which read back as trapezoids.
pub fn as_matlab_writes(def: &Def) -> Def {
    use braitenberg_fuzzy::MembershipFunction as Mf;
    use braitenberg_fuzzy::Term;
    let fix = |terms: &[Term<'static, f64>]| -> Vec<Term<'static, f64>> {
        let mut terms = terms.to_vec();
        for t in &mut terms {
            t.membership = match t.membership {
                Mf::Rectangle { start, end } => Mf::Trapezoid {
                    a: start,
                    b: start,
                    c: end,
                    d: end,
                },
                Mf::Ramp { start, end } if start < end => Mf::Trapezoid {
                    a: start,
                    b: end,
                    c: f64::INFINITY,
                    d: f64::INFINITY,
                },
                Mf::Ramp { start, end } => Mf::Trapezoid {
                    a: f64::NEG_INFINITY,
                    b: f64::NEG_INFINITY,
                    c: end,
                    d: start,
                },
                ref m => m.clone(),
            };
        }
        terms
    };
    let mut def = def.clone();
    let mut inputs = def.inputs.to_vec();
    for v in &mut inputs {
        v.terms = fix(&v.terms).into();
    }
    let mut outputs = def.outputs.to_vec();
    for v in &mut outputs {
        v.terms = fix(&v.terms).into();
    }
    def.inputs = inputs.into();
    def.outputs = outputs.into();
    def
}

/// Whether two definitions are the same, field for field.
pub fn same_definition(a: &Def, b: &Def) -> bool {
    format!("{a:?}") == format!("{b:?}")
}

fn round_trips(format: Format, def: &Def) {
    let own = name(format);
    if let Err(e) = FuzzySystem::new(def.clone()) {
        panic!("{own}: the reader returned an invalid system: {e}\n{def:?}");
    }
    let targets = FORMATS.iter().map(|&f| (f, Dialect::Standard)).chain([
        (Format::Fcl, Dialect::Fuzzylite),
        (Format::Fcl, Dialect::JFuzzyLogic),
    ]);
    for (target, dialect) in targets {
        let to = if dialect == Dialect::Standard {
            name(target)
        } else {
            dialect.name()
        };
        let text = match target.write_dialect(def, dialect) {
            Ok(text) => text,
            Err(e) => {
                well_formed(&e, "");
                continue;
            }
        };
        let back = match target.read(&text) {
            Ok(back) => back,
            Err(e) => panic!("{own} -> {to}: the written text does not read back: {e}\n{text}"),
        };
        // The same format keeps the definition: FCL in the fuzzylite dialect (it names every
        // shape), or in the others when the shapes are IEC's own (point lists, singletons).
        let keeps = match (target, dialect) {
            (Format::Fcl, Dialect::Fuzzylite) => true,
            (Format::Fcl, _) => iec_shapes(def),
            (_, d) => d == Dialect::Standard,
        };
        if target == format && keeps {
            // MATLAB has no rectangle or ramp (fuzzylite's `.fis` has them): `.fis` writes them
            // as `trapmf` (`[s s e e]`, `[s e inf inf]`), the same degrees, which read back
            // as trapezoids (documented in `fis`).
            let expected = match (target, dialect) {
                (Format::Fis, _) => as_matlab_writes(def),
                (Format::Fcl, Dialect::Fuzzylite) => def.clone(),
                // Only fuzzylite's dialect writes `LOCK : RANGE`: a Mamdani output is
                // defuzzified within its range with or without it (the readers refuse a
                // locked default outside the range), so the others leave it out.
                (Format::Fcl, _) => without_mamdani_output_locks(def),
                _ => def.clone(),
            };
            assert!(
                same_definition(&expected, &back),
                "{own}: read(write(x)) differs from x\n{text}\nbefore: {def:?}\nafter:  {back:?}"
            );
        }
        match target.write_dialect(&back, dialect) {
            Ok(again) => assert_eq!(
                again, text,
                "{own} -> {to}: writing the read-back definition gives other text"
            ),
            Err(e) => panic!("{own} -> {to}: the read-back definition does not write: {e}\n{text}"),
        }
        same_outputs(def, &back, &format!("{own} -> {to}\n{text}"));
    }
}

/// Only IEC 61131-7's shapes (point lists and singletons).
pub fn iec_shapes(def: &Def) -> bool {
    use braitenberg_fuzzy::MembershipFunction as Mf;
    let iec = |m: &Mf<'_, f64>| matches!(m, Mf::PiecewiseLinear { .. } | Mf::Singleton { .. });
    def.inputs
        .iter()
        .all(|v| v.terms.iter().all(|t| iec(&t.membership)))
        && def
            .outputs
            .iter()
            .all(|v| v.terms.iter().all(|t| iec(&t.membership)))
}

/// `k` of `n` evenly spaced fractions of a universe, without overflow for huge universes.
fn between(lo: f64, hi: f64, t: f64) -> f64 {
    lo * (1.0 - t) + hi * t
}

/// Input points: a full grid when small, else a deterministic scatter.
fn points(def: &Def) -> Vec<Vec<f64>> {
    const FRACTIONS: [f64; 7] = [-0.05, 0.0, 0.17, 0.5, 0.62, 1.0, 1.05];
    let n = def.inputs.len();
    if n == 0 {
        return vec![Vec::new()];
    }
    let mut per_axis = FRACTIONS.len();
    while per_axis > 1
        && per_axis
            .checked_pow(n as u32)
            .is_none_or(|t| t > MAX_POINTS)
    {
        per_axis -= 1;
    }
    let total = per_axis.pow(n as u32);
    let mut out = Vec::new();
    if per_axis >= 2 {
        for mut k in 0..total {
            let mut p = Vec::with_capacity(n);
            for v in def.inputs.iter() {
                let t = FRACTIONS[(k % per_axis) * (FRACTIONS.len() - 1) / (per_axis - 1)];
                p.push(between(v.universe.min, v.universe.max, t));
                k /= per_axis;
            }
            out.push(p);
        }
    } else {
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        for _ in 0..MAX_POINTS {
            let p = def
                .inputs
                .iter()
                .map(|v| {
                    x ^= x << 13;
                    x ^= x >> 7;
                    x ^= x << 17;
                    let t = FRACTIONS[(x % FRACTIONS.len() as u64) as usize];
                    between(v.universe.min, v.universe.max, t)
                })
                .collect();
            out.push(p);
        }
    }
    out
}

/// Both definitions give the same outputs (or the same error) on a grid of inputs.
fn same_outputs(a: &Def, b: &Def, what: &str) {
    let mut a = a.clone();
    let mut b = b.clone();
    a.resolution = a.resolution.min(COMPARE_RESOLUTION);
    b.resolution = a.resolution;
    let (sa, sb) = match (FuzzySystem::new(a), FuzzySystem::new(b)) {
        (Ok(sa), Ok(sb)) => (sa, sb),
        (x, y) => panic!("{what}: not both valid: {:?} / {:?}", x.err(), y.err()),
    };
    for p in points(sa.definition()) {
        match (sa.evaluate_to_vec(&p), sb.evaluate_to_vec(&p)) {
            (Ok(x), Ok(y)) => {
                for (k, (u, v)) in x.iter().zip(&y).enumerate() {
                    let out = &sa.outputs()[k].universe;
                    let scale = out.max.abs().max(out.min.abs()).max(1.0);
                    let same = u.to_bits() == v.to_bits()
                        || (u.is_nan() && v.is_nan())
                        || (u - v).abs() <= 1e-9 * scale;
                    assert!(same, "{what}\nat {p:?}, output {k}: {u} vs {v}");
                }
            }
            (Err(x), Err(y)) => assert_eq!(x, y, "{what}\nat {p:?}"),
            (x, y) => panic!("{what}\nat {p:?}: {x:?} vs {y:?}"),
        }
    }
}
