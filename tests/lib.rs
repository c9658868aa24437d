//! Test-only package; the scenarios are in `end_to_end.rs` beside this file.

/// The Rust blocks of the repository's README.md, compiled and run as doctests (`cargo test
/// -p braitenberg-e2e --doc`), so the README's examples cannot rot.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
