//! File formats (`std`): MATLAB `.fis`, fuzzylite `.fll` and IEC 61131-7 `.fcl`.
//!
//! | format | module | read | write |
//! |---|---|---|---|
//! | MATLAB Fuzzy Logic Toolbox `.fis` (`writefis`/`writeFIS`, no `Version` to `3.0`) and fuzzylite's `.fis` export | [`fis`] | yes | yes |
//! | fuzzylite 6 FLL `.fll` (and the fuzzylite 5 keys `accumulation:`, `activation: <TNorm>`) | [`fll`] | yes | yes |
//! | IEC 61131-7 Fuzzy Control Language `.fcl`, with fuzzylite's and jFuzzyLogic's extensions | [`fcl`] | yes | yes, in a [`Dialect`]: standard (point lists), `fuzzylite`, `jfuzzylogic` |
//!
//! [`load`] and [`save`] pick the format by the file extension; [`Format`] does the same for
//! text in memory, and [`Format::load`] reads a file keeping the system's I/O error (a
//! [`LoadError`]). Every reader has a generic `read_as::<T>` for `f32` definitions.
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
use std::path::{Path, PathBuf};

use crate::error::FuzzyError;
use crate::fs::NotUtf8;
use crate::real::Real;
use crate::system::{Definition, FuzzySystem};

pub mod fcl;
pub mod fis;
pub mod fll;
mod rule_text;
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

/// An error of [`Format::load`]: the file could not be read (the system's error, kept whole),
/// or its content is not a system in the format.
#[derive(Debug)]
pub enum LoadError {
    /// The file could not be read: `source` is the I/O error with its kind and `errno`
    /// (missing, a folder, no permission, ...) or, with no `errno`, a device, FIFO or socket
    /// refused before it was opened ([`std::io::ErrorKind::InvalidInput`]).
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// The content: over [`MAX_INPUT_BYTES`], not UTF-8 text, or the format's errors.
    Format(FormatError),
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Io { path, source } => write!(f, "{}: {source}", path.display()),
            Self::Format(e) => e.fmt(f),
        }
    }
}

impl core::error::Error for LoadError {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        match self {
            Self::Io { source, .. } => Some(source),
            // The message is the format error's own: its source is the next in the chain.
            Self::Format(e) => core::error::Error::source(e),
        }
    }
}

impl From<FormatError> for LoadError {
    fn from(e: FormatError) -> Self {
        Self::Format(e)
    }
}

/// The I/O error as text: an [`ErrorKind::Io`] error with the same message.
impl From<LoadError> for FormatError {
    fn from(e: LoadError) -> Self {
        match e {
            LoadError::Io { path, source } => {
                Self::io(path.display().to_string(), source.to_string())
            }
            LoadError::Format(e) => e,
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

    /// Reads a definition from the file at `path` in this format, whatever its extension:
    /// at most [`MAX_INPUT_BYTES`] of a regular file ([`fs::read_text`](crate::fs::read_text),
    /// one leading byte-order mark skipped), then [`read`](Self::read). [`load`] is this
    /// with the format picked by the extension and the error as a [`FormatError`].
    ///
    /// # Errors
    /// [`LoadError::Io`] with the system's error if the file cannot be read (or is not a
    /// regular file); [`LoadError::Format`] for a file over [`MAX_INPUT_BYTES`] (unsupported
    /// `input`), bytes that are not UTF-8 (a syntax error at the first bad byte), or the
    /// format's errors.
    pub fn load(self, path: impl AsRef<Path>) -> Result<Definition<'static, f64>, LoadError> {
        let path = path.as_ref();
        let name = format_name(self);
        let text = crate::fs::read_text(path, MAX_INPUT_BYTES).map_err(|e| {
            if e.kind() == std::io::ErrorKind::FileTooLarge {
                return LoadError::Format(too_large(name, MAX_INPUT_BYTES + 1));
            }
            match e
                .get_ref()
                .and_then(|inner| inner.downcast_ref::<NotUtf8>())
            {
                Some(bad) => LoadError::Format(not_utf8(name, bad)),
                None => LoadError::Io {
                    path: path.to_path_buf(),
                    source: e,
                },
            }
        })?;
        // `read_text` skipped the mark; the readers of text in memory skip one too, and a
        // second mark is a stray character either way.
        match self {
            Self::Fis => fis::read_unmarked(&text),
            Self::Fll => fll::read_unmarked(&text),
            Self::Fcl => fcl::read_unmarked(&text),
        }
        .map_err(LoadError::Format)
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

/// Reads a file, picking the format by its extension (`.fis`, `.fll`, `.fcl`): [`Format::load`]
/// with the error as a [`FormatError`] (use [`Format::load`] for the system's I/O error).
///
/// # Errors
/// I/O errors (as text, [`ErrorKind::Io`]), an unknown extension, a file over
/// [`MAX_INPUT_BYTES`], or the format's errors.
pub fn load(path: impl AsRef<Path>) -> Result<Definition<'static, f64>, FormatError> {
    let path = path.as_ref();
    Ok(format_of(path)?.load(path)?)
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

/// Checks raw bytes: size, no NUL, valid UTF-8 (the error gives the line and column). A
/// leading byte-order mark stays in the text (the readers skip it).
///
/// # Errors
/// A [`FormatError`] naming the problem.
pub fn text_of<'b>(format: &'static str, bytes: &'b [u8]) -> Result<&'b str, FormatError> {
    if bytes.len() > MAX_INPUT_BYTES {
        return Err(too_large(format, bytes.len()));
    }
    let valid = core::str::from_utf8(bytes)
        .map_err(|e| not_utf8(format, &NotUtf8::at(bytes, e.valid_up_to(), 0)))?;
    check_text(format, valid)?;
    Ok(valid)
}

/// The syntax error of bytes that are not UTF-8, at the first bad byte.
fn not_utf8(format: &'static str, bad: &NotUtf8) -> FormatError {
    FormatError::syntax(
        format,
        bad.line,
        bad.column,
        "input",
        "UTF-8 text",
        "binary data (invalid UTF-8)",
    )
}

/// `text` without a leading UTF-8 byte-order mark (Excel's and Notepad's "UTF-8" files start
/// with one); the mark is not part of any format.
pub(crate) fn without_bom(text: &str) -> &str {
    text.strip_prefix('\u{FEFF}').unwrap_or(text)
}

/// Size and NUL checks on text already in memory.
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::ErrorKind as IoKind;

    fn dir() -> PathBuf {
        let d = std::env::temp_dir().join(alloc::format!("fuzzy-load-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn fll_text() -> String {
        let def = crate::thesis::obstacle_avoidance::<f64>()
            .unwrap()
            .into_definition();
        fll::write(&def).unwrap()
    }

    #[test]
    fn load_keeps_the_io_error_of_the_system() {
        let missing = dir().join("missing.fll");
        let Err(LoadError::Io { path, source }) = Format::Fll.load(&missing) else {
            panic!("a missing file is an I/O error");
        };
        assert_eq!(
            (path.as_path(), source.kind()),
            (missing.as_path(), IoKind::NotFound)
        );
        assert!(source.raw_os_error().is_some());
        // `load` says the same as text, as before.
        let e = load(&missing).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Io);
        assert_eq!(
            e.to_string(),
            alloc::format!("{}: {source}", missing.display())
        );
        let folder = dir().join("folder.fis");
        std::fs::create_dir_all(&folder).unwrap();
        let Err(LoadError::Io { source, .. }) = Format::Fis.load(&folder) else {
            panic!("a folder is an I/O error");
        };
        assert_eq!(source.kind(), IoKind::IsADirectory);
    }

    #[test]
    fn load_refuses_content_as_a_format_error() {
        let big = dir().join("big.fcl");
        std::fs::File::create(&big)
            .unwrap()
            .set_len(MAX_INPUT_BYTES as u64 + 1)
            .unwrap();
        let Err(LoadError::Format(e)) = Format::Fcl.load(&big) else {
            panic!("too large is a format error");
        };
        assert_eq!((e.kind, e.format), (ErrorKind::Unsupported, "fcl"));
        assert_eq!(
            e.expected,
            alloc::format!(
                "{} bytes is over the limit of {MAX_INPUT_BYTES} bytes",
                MAX_INPUT_BYTES + 1
            )
        );
        let _ = std::fs::remove_file(&big);
        let bin = dir().join("bin.fll");
        std::fs::write(&bin, b"\xEF\xBB\xBFEngine: x\nab\xFF").unwrap();
        let Err(LoadError::Format(e)) = Format::Fll.load(&bin) else {
            panic!("invalid UTF-8 is a format error");
        };
        assert_eq!((e.kind, e.line, e.column), (ErrorKind::Syntax, 2, 3));
        assert_eq!(e.found, "binary data (invalid UTF-8)");
    }

    #[test]
    fn load_skips_one_byte_order_mark() {
        let text = fll_text();
        let p = dir().join("bom.fll");
        std::fs::write(&p, alloc::format!("\u{FEFF}{text}")).unwrap();
        assert_eq!(load(&p).unwrap(), fll::read(&text).unwrap());
        // A second mark is a stray character, as in `fll::read`.
        std::fs::write(&p, alloc::format!("\u{FEFF}\u{FEFF}{text}")).unwrap();
        let Err(LoadError::Format(e)) = Format::Fll.load(&p) else {
            panic!("a second mark is an error");
        };
        assert_eq!(
            Some(&e),
            fll::read(&alloc::format!("\u{FEFF}\u{FEFF}{text}"))
                .err()
                .as_ref()
        );
    }
}
