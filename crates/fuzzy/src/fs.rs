//! Bounded file reading (`fs`): the one loader of the workspace's text files (fuzzy-system
//! files here, scenario, world and fuzzy-system files in the simulator).
//!
//! [`read_text`] reads a regular file of at most a given size as UTF-8 text without a leading
//! byte-order mark; [`read_bounded`] reads its bytes. Both refuse a device, FIFO or socket
//! before opening it and stop reading one byte past the limit, so `/dev/zero` or a growing
//! file cannot exhaust memory. Errors are [`std::io::Error`]s with the system's kind and
//! `errno` kept, so a caller can tell a missing file from a folder or a permission problem.
//!
//! The feature needs `std` (the crate's `std` feature implies it) but leaves the float
//! backend alone: with `libm` and `fs` on, the maths is still `libm`'s.
//!
//! ```no_run
//! let text = braitenberg_fuzzy::fs::read_text("scenario.toml".as_ref(), 1 << 20)?;
//! # Ok::<(), std::io::Error>(())
//! ```

use alloc::string::String;
use alloc::vec::Vec;
use core::fmt;
use std::io;
use std::path::Path;

/// Reads at most `limit` bytes of the regular file at `path`.
///
/// A device, FIFO, socket or directory is refused before it is opened (reading `/dev/zero`
/// would never end, opening a FIFO waits for a writer), and the read stops one byte past
/// `limit` whatever size the file reports (some report 0).
///
/// # Errors
/// The I/O error (a directory: the system's own, `EISDIR`), or
/// [`io::ErrorKind::InvalidInput`] ("not a regular file ...") or
/// [`io::ErrorKind::FileTooLarge`] ("... over the limit of `limit` bytes").
pub fn read_bounded(path: &Path, limit: usize) -> io::Result<Vec<u8>> {
    use std::io::Read as _;
    let meta = std::fs::metadata(path)?;
    // a directory fails below with the system's own error (EISDIR); a device or FIFO
    // must not be opened at all
    if !meta.is_file() && !meta.is_dir() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "not a regular file (a device, FIFO or socket); give the path of a file",
        ));
    }
    let too_large = |n: u64| {
        io::Error::new(
            io::ErrorKind::FileTooLarge,
            alloc::format!("{n} bytes or more, over the limit of {limit} bytes"),
        )
    };
    // (a directory's size is its listing's, not a file's: it gets EISDIR below whatever it is)
    if meta.is_file() && meta.len() > limit as u64 {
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

/// Reads the regular file at `path` ([`read_bounded`] to `limit` bytes) as UTF-8 text,
/// without a leading byte-order mark (Excel's and some editors' "UTF-8"; it is not part of
/// any text format). Only one mark is skipped: a second one is text.
///
/// # Errors
/// As [`read_bounded`], and [`io::ErrorKind::InvalidData`] for bytes that are not UTF-8:
/// the error's inner error is a [`NotUtf8`] (`io::Error::get_ref` and `downcast_ref`) with
/// the position of the first bad byte.
pub fn read_text(path: &Path, limit: usize) -> io::Result<String> {
    let mut bytes = read_bounded(path, limit)?;
    let bom = if bytes.starts_with(BOM) { BOM.len() } else { 0 };
    bytes.drain(..bom);
    String::from_utf8(bytes).map_err(|e| {
        let bad = NotUtf8::at(e.as_bytes(), e.utf8_error().valid_up_to(), bom);
        io::Error::new(io::ErrorKind::InvalidData, bad)
    })
}

/// The UTF-8 byte-order mark.
const BOM: &[u8] = b"\xEF\xBB\xBF";

/// Bytes that are not UTF-8 text: where the first bad byte is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NotUtf8 {
    /// Byte offset in the file (a byte-order mark included).
    pub offset: usize,
    /// 1-based line of the bad byte.
    pub line: usize,
    /// 1-based column of the bad byte, in characters of its line (after the byte-order
    /// mark on the first line).
    pub column: usize,
}

impl NotUtf8 {
    /// The position of byte `valid` of `text` (which is UTF-8 before it), in a file where
    /// `text` starts at byte `start`.
    pub(crate) fn at(text: &[u8], valid: usize, start: usize) -> Self {
        let good = core::str::from_utf8(&text[..valid]).unwrap_or_default();
        let line_start = good.rfind('\n').map_or(0, |i| i + 1);
        Self {
            offset: start + valid,
            line: good.bytes().filter(|&b| b == b'\n').count() + 1,
            column: good[line_start..].chars().count() + 1,
        }
    }
}

impl fmt::Display for NotUtf8 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "not UTF-8 text (invalid byte at offset {}, line {}, column {})",
            self.offset, self.line, self.column
        )
    }
}

impl core::error::Error for NotUtf8 {}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::string::ToString;

    fn temp(name: &str, bytes: &[u8]) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(alloc::format!("fuzzy-fs-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    }

    #[test]
    fn read_text_skips_one_byte_order_mark() {
        let p = temp("bom.txt", b"\xEF\xBB\xBFa\xEF\xBB\xBFb");
        assert_eq!(read_text(&p, 100).unwrap(), "a\u{FEFF}b");
        let p = temp("two.txt", b"\xEF\xBB\xBF\xEF\xBB\xBFc");
        assert_eq!(read_text(&p, 100).unwrap(), "\u{FEFF}c");
        let p = temp("plain.txt", b"plain");
        assert_eq!(read_text(&p, 5).unwrap(), "plain");
    }

    #[test]
    fn bad_bytes_are_named_by_offset_line_and_column() {
        let p = temp("bad.txt", b"\xEF\xBB\xBFab\ncd\xC3\xA9e\xFFf");
        let e = read_text(&p, 100).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidData);
        let bad = e.get_ref().and_then(|i| i.downcast_ref::<NotUtf8>());
        // offset: 3 (mark) + "ab\ncd" (5) + "é" (2) + "e" (1)
        assert_eq!(
            bad,
            Some(&NotUtf8 {
                offset: 11,
                line: 2,
                column: 5
            })
        );
        assert_eq!(
            e.to_string(),
            "not UTF-8 text (invalid byte at offset 11, line 2, column 5)"
        );
    }

    #[test]
    fn limits_devices_and_missing_files_are_io_errors() {
        let p = temp("six.txt", b"123456");
        let e = read_text(&p, 5).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::FileTooLarge);
        assert!(e.to_string().contains("over the limit of 5 bytes"), "{e}");
        assert_eq!(read_bounded(&p, 6).unwrap(), b"123456");
        let e = read_text(&p.with_file_name("missing.txt"), 5).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::NotFound);
        assert!(e.raw_os_error().is_some());
        #[cfg(unix)]
        {
            let e = read_bounded(Path::new("/dev/zero"), 5).unwrap_err();
            assert_eq!(e.kind(), io::ErrorKind::InvalidInput);
            assert!(e.to_string().contains("not a regular file"), "{e}");
            let e = read_bounded(p.parent().unwrap(), 5).unwrap_err();
            assert_eq!(e.kind(), io::ErrorKind::IsADirectory);
        }
    }
}
