//! File formats (`std`): MATLAB `.fis`, fuzzylite `.fll` and IEC 61131-7 `.fcl`.
//!
//! | format | module | read | write |
//! |---|---|---|---|
//! | MATLAB Fuzzy Logic Toolbox `.fis` (`writefis`/`writeFIS`, no `Version` to `3.0`) and fuzzylite's `.fis` export | [`fis`] | yes | yes |
//! | fuzzylite 6 FLL `.fll` (and the fuzzylite 5 keys `accumulation:`, `activation: <TNorm>`) | [`fll`] | yes | yes |
//! | IEC 61131-7 Fuzzy Control Language `.fcl`, with fuzzylite's and jFuzzyLogic's extensions | [`fcl`] | yes | yes, in a [`Dialect`]: standard (point lists), `fuzzylite`, `jfuzzylogic` |
//!
//! [`load`] and [`save`] pick the format by the file extension; [`Format`] does the same for
//! text in memory. Every reader has a generic `read_as::<T>` for `f32` definitions.
//!
//! ```no_run
//! use braitenberg_fuzzy::{formats, FuzzySystem};
//! let def = formats::load("crates/fuzzy/data/thesis/obstacle_avoidance.fll")?;
//! let system = FuzzySystem::new(def).expect("the reader checked it");
//! formats::save("obstacle_avoidance.fis", system.definition())?;
//! # Ok::<(), formats::FormatError>(())
//! ```
//!
//! Engine settings that MATLAB's format has no field for (out-of-range and no-rule policies,
//! resolution) are kept in `%braitenberg-fuzzy:` comment lines, which MATLAB skips; see
//! [`fis`]. The thesis systems ship as files under `crates/fuzzy/data/thesis/`.
//!
//! # Exactness
//! Every construct a reader accepts means exactly what it means in the source tool, and every
//! definition a writer accepts means exactly the same in the file. Where the engine and a
//! format differ (a norm that is unbounded in MATLAB, a defuzzifier defined differently in
//! fuzzylite, ...) the reader or writer returns an [`ErrorKind::Unsupported`] error that names
//! the construct instead of approximating it. Each module documents its mapping table.
//!
//! Two differences are *numerical* rather than semantic and are not errors:
//! - MATLAB and fuzzylite defuzzify Mamdani outputs on a grid of samples (MATLAB: 101 points;
//!   fuzzylite: the defuzzifier's resolution); this engine integrates piecewise-linear sets in
//!   closed form and samples only curved sets (at the definition's `resolution`). The results
//!   are the same integrals, computed more precisely.
//! - fuzzylite compares with a tolerance of `1e-6` (`fl::Op::isEq`); this engine compares
//!   exactly, so degrees can differ for inputs within `1e-6` of a breakpoint.
//!
//! # Errors
//! Every error is a [`FormatError`]: for syntax errors the 1-based line and column, what was
//! expected and what was found; for unsupported constructs their name and the reason; for
//! definition errors the [`FuzzyError`] of the engine. Input larger than [`MAX_INPUT_BYTES`],
//! binary input (NUL bytes, invalid UTF-8), and more than [`MAX_ITEMS`] variables, terms, rules
//! or parameters are errors, never panics or hangs.

// File parsing is not a hot path; the error carries owned text for its message.
#![allow(clippy::result_large_err)]

use alloc::string::{String, ToString};
use alloc::vec::Vec;
use core::fmt;
use std::path::Path;

use crate::error::FuzzyError;
use crate::real::Real;
use crate::system::{Definition, FuzzySystem};

pub mod fcl;
pub mod fis;
pub mod fll;
mod shapes;

pub use fcl::Dialect;

/// The largest file the readers accept (16 MiB).
pub const MAX_INPUT_BYTES: usize = 16 << 20;

/// The most variables, terms per variable, rules, or parameters per term a reader accepts.
pub const MAX_ITEMS: usize = 100_000;

/// What went wrong in a [`FormatError`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The text does not follow the format's grammar.
    Syntax,
    /// A construct that the engine (reading) or the format (writing) cannot express exactly.
    Unsupported,
    /// The definition is not a valid system.
    Definition(FuzzyError),
    /// The file could not be read or written, or its type is unknown.
    Io,
}

/// An error reading or writing a file format.
#[derive(Debug, Clone, PartialEq)]
pub struct FormatError {
    /// What went wrong.
    pub kind: ErrorKind,
    /// `"fis"`, `"fll"` or `"fcl"` (or `"file"` for I/O errors).
    pub format: &'static str,
    /// 1-based line in the text, 0 when the error has no position (writing, whole-file checks).
    pub line: usize,
    /// 1-based column (in characters), 0 when the error has no position.
    pub column: usize,
    /// The construct concerned, e.g. `"AggMethod"`, `"term `near` of `left`"`, `"rule 3"`.
    pub construct: String,
    /// What was expected there (syntax errors) or why it cannot be mapped (unsupported).
    pub expected: String,
    /// What was found.
    pub found: String,
}

impl FormatError {
    pub(crate) fn syntax(
        format: &'static str,
        line: usize,
        column: usize,
        construct: impl Into<String>,
        expected: impl Into<String>,
        found: impl Into<String>,
    ) -> Self {
        Self {
            kind: ErrorKind::Syntax,
            format,
            line,
            column,
            construct: construct.into(),
            expected: expected.into(),
            found: found.into(),
        }
    }

    pub(crate) fn unsupported(
        format: &'static str,
        line: usize,
        column: usize,
        construct: impl Into<String>,
        reason: impl Into<String>,
    ) -> Self {
        Self {
            kind: ErrorKind::Unsupported,
            format,
            line,
            column,
            construct: construct.into(),
            expected: reason.into(),
            found: String::new(),
        }
    }

    pub(crate) fn definition(
        format: &'static str,
        line: usize,
        construct: impl Into<String>,
        e: FuzzyError,
    ) -> Self {
        Self {
            kind: ErrorKind::Definition(e),
            format,
            line,
            column: 0,
            construct: construct.into(),
            expected: String::new(),
            found: e.to_string(),
        }
    }

    fn io(construct: impl Into<String>, what: impl Into<String>) -> Self {
        Self {
            kind: ErrorKind::Io,
            format: "file",
            line: 0,
            column: 0,
            construct: construct.into(),
            expected: String::new(),
            found: what.into(),
        }
    }
}

impl fmt::Display for FormatError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if matches!(self.kind, ErrorKind::Io) {
            return write!(f, "{}: {}", self.construct, self.found);
        }
        write!(f, "{}", self.format)?;
        if self.line > 0 {
            write!(f, ", line {}", self.line)?;
            if self.column > 0 {
                write!(f, ", column {}", self.column)?;
            }
        }
        write!(f, ": {}", self.construct)?;
        match &self.kind {
            ErrorKind::Syntax => {
                if self.found.is_empty() {
                    write!(f, ": expected {}, found the end of the line", self.expected)
                } else {
                    write!(f, ": expected {}, found `{}`", self.expected, self.found)
                }
            }
            ErrorKind::Unsupported => write!(f, " cannot be mapped exactly: {}", self.expected),
            ErrorKind::Definition(e) => write!(f, ": {e}"),
            ErrorKind::Io => Ok(()),
        }
    }
}

impl core::error::Error for FormatError {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        match &self.kind {
            ErrorKind::Definition(e) => Some(e),
            _ => None,
        }
    }
}

/// A file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// MATLAB `.fis`.
    Fis,
    /// fuzzylite `.fll`.
    Fll,
    /// IEC 61131-7 `.fcl`.
    Fcl,
}

impl Format {
    /// The format for a file name's extension (case-insensitive), if known.
    pub fn from_path(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "fis" => Some(Self::Fis),
            "fll" => Some(Self::Fll),
            "fcl" => Some(Self::Fcl),
            _ => None,
        }
    }

    /// Reads a definition from text in this format.
    ///
    /// # Errors
    /// See the format's module.
    pub fn read(self, text: &str) -> Result<Definition<'static, f64>, FormatError> {
        match self {
            Self::Fis => fis::read(text),
            Self::Fll => fll::read(text),
            Self::Fcl => fcl::read(text),
        }
    }

    /// Writes a definition as text in this format.
    ///
    /// # Errors
    /// See the format's module.
    pub fn write<T: Real>(self, def: &Definition<'_, T>) -> Result<String, FormatError> {
        self.write_dialect(def, Dialect::Standard)
    }

    /// Writes a definition as text in this format and `dialect` (FCL: see [`Dialect`]; `.fis`:
    /// [`Dialect::Standard`] for MATLAB or [`Dialect::Fuzzylite`], see [`fis`]; `.fll` has
    /// one dialect, [`Dialect::Standard`]).
    ///
    /// # Errors
    /// See the format's module; another dialect than [`Dialect::Standard`] for `.fll`, or
    /// [`Dialect::JFuzzyLogic`] for `.fis`, is an [`ErrorKind::Unsupported`] error.
    pub fn write_dialect<T: Real>(
        self,
        def: &Definition<'_, T>,
        dialect: Dialect,
    ) -> Result<String, FormatError> {
        match (self, dialect) {
            (Self::Fis, d @ (Dialect::Standard | Dialect::Fuzzylite)) => fis::write_dialect(def, d),
            (Self::Fll, Dialect::Standard) => fll::write(def),
            (Self::Fcl, d) => fcl::write_dialect(def, d),
            (f, d) => Err(FormatError::unsupported(
                format_name(f),
                0,
                0,
                alloc::format!("dialect `{}`", d.name()),
                "dialects are for .fcl and .fis files; .fll has one dialect (standard)",
            )),
        }
    }
}

fn format_of(path: &Path) -> Result<Format, FormatError> {
    Format::from_path(path).ok_or_else(|| {
        FormatError::io(
            path.display().to_string(),
            "unknown file type; use the extension .fis, .fll or .fcl",
        )
    })
}

/// Reads at most `limit` bytes of the regular file at `path`.
///
/// A device, FIFO, socket or directory is refused before it is opened (reading `/dev/zero`
/// would never end, opening a FIFO waits for a writer), and the read stops one byte past
/// `limit` whatever size the file reports (some report 0).
///
/// # Errors
/// The I/O error, or [`std::io::ErrorKind::InvalidInput`] ("not a regular file ...") or
/// [`std::io::ErrorKind::FileTooLarge`] ("... over the limit of `limit` bytes").
pub fn read_bounded(path: &Path, limit: usize) -> std::io::Result<Vec<u8>> {
    use std::io::Read as _;
    let meta = std::fs::metadata(path)?;
    // a directory fails below with the system's own error (EISDIR); a device or FIFO
    // must not be opened at all
    if !meta.is_file() && !meta.is_dir() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file (a device, FIFO or socket); give the path of a file",
        ));
    }
    let too_large = |n: u64| {
        std::io::Error::new(
            std::io::ErrorKind::FileTooLarge,
            alloc::format!("{n} bytes or more, over the limit of {limit} bytes"),
        )
    };
    if meta.len() > limit as u64 {
        return Err(too_large(meta.len()));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(limit as u64 + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() > limit {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

/// Reads a file, picking the format by its extension (`.fis`, `.fll`, `.fcl`).
///
/// # Errors
/// I/O errors, an unknown extension, a file over [`MAX_INPUT_BYTES`], or the format's errors.
pub fn load(path: impl AsRef<Path>) -> Result<Definition<'static, f64>, FormatError> {
    let path = path.as_ref();
    let format = format_of(path)?;
    let bytes = read_bounded(path, MAX_INPUT_BYTES).map_err(|e| {
        if e.kind() == std::io::ErrorKind::FileTooLarge {
            too_large(format_name(format), MAX_INPUT_BYTES + 1)
        } else {
            FormatError::io(path.display().to_string(), e.to_string())
        }
    })?;
    let text = text_of(format_name(format), &bytes)?;
    format.read(text)
}

/// Writes a definition to a file, picking the format by its extension.
///
/// # Errors
/// I/O errors, an unknown extension, or the format's write errors.
pub fn save<T: Real>(path: impl AsRef<Path>, def: &Definition<'_, T>) -> Result<(), FormatError> {
    save_dialect(path, def, Dialect::Standard)
}

/// Writes a definition to a file in `dialect` (see [`Format::write_dialect`]), picking the
/// format by the extension.
///
/// # Errors
/// As [`save`], and a dialect the format does not have.
pub fn save_dialect<T: Real>(
    path: impl AsRef<Path>,
    def: &Definition<'_, T>,
    dialect: Dialect,
) -> Result<(), FormatError> {
    let path = path.as_ref();
    let text = format_of(path)?.write_dialect(def, dialect)?;
    std::fs::write(path, text)
        .map_err(|e| FormatError::io(path.display().to_string(), e.to_string()))
}

fn format_name(f: Format) -> &'static str {
    match f {
        Format::Fis => "fis",
        Format::Fll => "fll",
        Format::Fcl => "fcl",
    }
}

fn too_large(format: &'static str, len: usize) -> FormatError {
    FormatError::unsupported(
        format,
        0,
        0,
        "input",
        alloc::format!("{len} bytes is over the limit of {MAX_INPUT_BYTES} bytes"),
    )
}

/// Checks raw bytes: size, no NUL, valid UTF-8 (the error gives the line and column).
///
/// # Errors
/// A [`FormatError`] naming the problem.
pub fn text_of<'b>(format: &'static str, bytes: &'b [u8]) -> Result<&'b str, FormatError> {
    if bytes.len() > MAX_INPUT_BYTES {
        return Err(too_large(format, bytes.len()));
    }
    let valid = match core::str::from_utf8(bytes) {
        Ok(s) => s,
        Err(e) => {
            let good = &bytes[..e.valid_up_to()];
            let (line, column) = position(core::str::from_utf8(good).unwrap_or(""), good.len());
            return Err(FormatError::syntax(
                format,
                line,
                column,
                "input",
                "UTF-8 text",
                "binary data (invalid UTF-8)",
            ));
        }
    };
    check_text(format, valid)?;
    Ok(valid)
}

/// Size and NUL checks on text already in memory.
/// `text` without a leading UTF-8 byte-order mark (Excel's and Notepad's "UTF-8" files start
/// with one); the mark is not part of any format.
pub(crate) fn without_bom(text: &str) -> &str {
    text.strip_prefix('\u{FEFF}').unwrap_or(text)
}

pub(crate) fn check_text(format: &'static str, text: &str) -> Result<(), FormatError> {
    if text.len() > MAX_INPUT_BYTES {
        return Err(too_large(format, text.len()));
    }
    if let Some(i) = text.bytes().position(|b| b == 0) {
        let (line, column) = position(text, i);
        return Err(FormatError::syntax(
            format,
            line,
            column,
            "input",
            "text",
            "binary data (a NUL byte)",
        ));
    }
    Ok(())
}

/// 1-based line and column of byte offset `at`.
pub(crate) fn position(text: &str, at: usize) -> (usize, usize) {
    let at = at.min(text.len());
    let mut end = at;
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    let before = &text[..end];
    let line = before.bytes().filter(|&b| b == b'\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[start..].chars().count() + 1)
}

/// A number as the shortest text that reads back to the same value.
pub(crate) fn num<T: Real>(v: T, inf: &str, nan: &str) -> String {
    let x = v.to_f64();
    if x.is_nan() {
        return nan.to_string();
    }
    if x.is_infinite() {
        return if x > 0.0 {
            inf.to_string()
        } else {
            alloc::format!("-{inf}")
        };
    }
    let a = x.abs();
    if x == 0.0 || (1e-5..1e16).contains(&a) {
        // `Display` of f32/f64 is the shortest round-trip text of that precision.
        alloc::format!("{v}")
    } else {
        alloc::format!("{x:e}")
    }
}

/// Parses a decimal number (with `inf`/`nan` spellings accepted case-insensitively).
pub(crate) fn parse_num(s: &str) -> Option<f64> {
    let t = s.trim();
    let lower = t.to_ascii_lowercase();
    match lower.as_str() {
        "inf" | "+inf" | "infinity" => return Some(f64::INFINITY),
        "-inf" | "-infinity" => return Some(f64::NEG_INFINITY),
        "nan" => return Some(f64::NAN),
        _ => {}
    }
    let ok = !t.is_empty()
        && t.bytes()
            .all(|b| b.is_ascii_digit() || matches!(b, b'.' | b'-' | b'+' | b'e' | b'E'))
        && t.bytes().any(|b| b.is_ascii_digit());
    if !ok {
        return None;
    }
    t.parse().ok()
}

/// Checks the whole definition with the engine.
pub(crate) fn validate<T: Real>(
    format: &'static str,
    def: Definition<'static, T>,
) -> Result<Definition<'static, T>, FormatError> {
    let checked =
        FuzzySystem::new(def).map_err(|e| FormatError::definition(format, 0, "system", e))?;
    Ok(checked.into_definition())
}

/// Splits `s` into whitespace-separated words with their byte offsets.
pub(crate) fn words(s: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, c) in s.char_indices() {
        if c.is_whitespace() {
            if let Some(st) = start.take() {
                out.push((st, &s[st..i]));
            }
        } else if start.is_none() {
            start = Some(i);
        }
    }
    if let Some(st) = start {
        out.push((st, &s[st..]));
    }
    out
}

/// The column (1-based, in characters) of byte `at` within `line`.
pub(crate) fn col(line: &str, at: usize) -> usize {
    let mut end = at.min(line.len());
    while !line.is_char_boundary(end) {
        end -= 1;
    }
    line[..end].chars().count() + 1
}

/// An error whose column counts bytes of its line (1-based) with the column in characters.
pub(crate) fn with_char_columns(mut e: FormatError, text: &str) -> FormatError {
    if e.line > 0
        && e.column > 0
        && let Some(line) = text.split('\n').nth(e.line - 1)
    {
        e.column = col(line, e.column - 1);
    }
    e
}

/// A short, printable excerpt of found text.
pub(crate) fn excerpt(s: &str) -> String {
    let t: String = s.chars().take(40).collect();
    if s.chars().count() > 40 {
        alloc::format!("{t}...")
    } else {
        t
    }
}

/// An antecedent as a tree (built from the postfix nodes).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Expr {
    Is { input: u8, term: u8 },
    Not(alloc::boxed::Box<Expr>),
    Hedge(crate::operators::Hedge, alloc::boxed::Box<Expr>),
    And(alloc::boxed::Box<Expr>, alloc::boxed::Box<Expr>),
    Or(alloc::boxed::Box<Expr>, alloc::boxed::Box<Expr>),
}

/// The tree of a postfix antecedent; `None` if it is malformed.
/// The most antecedent nodes the writers turn into a tree (they recurse over it).
pub(crate) const MAX_TREE_NODES: usize = 1024;

pub(crate) fn tree(nodes: &[crate::rule::Node]) -> Option<Expr> {
    use crate::rule::Node;
    use alloc::boxed::Box;
    if nodes.len() > MAX_TREE_NODES {
        return None;
    }
    let mut stack: Vec<Expr> = Vec::new();
    for n in nodes {
        match *n {
            Node::Is { input, term } => stack.push(Expr::Is { input, term }),
            Node::Not => {
                let a = stack.pop()?;
                stack.push(Expr::Not(Box::new(a)));
            }
            Node::Hedge(h) => {
                let a = stack.pop()?;
                stack.push(Expr::Hedge(h, Box::new(a)));
            }
            Node::And | Node::Or => {
                let b = stack.pop()?;
                let a = stack.pop()?;
                stack.push(if *n == Node::And {
                    Expr::And(Box::new(a), Box::new(b))
                } else {
                    Expr::Or(Box::new(a), Box::new(b))
                });
            }
        }
    }
    if stack.len() == 1 { stack.pop() } else { None }
}
