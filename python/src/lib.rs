//! Python bindings of braitenberg: conversions and error mapping only, no decisions.
//!
//! The pure-Python package `braitenberg` (in `py_src/`) re-exports what this module defines.
// Doc comments on Python-facing items are Python docstrings (reST: ``code``, :meth:`x`),
// not rustdoc, so rustdoc's markdown lint does not apply to them.
#![allow(clippy::doc_markdown)]

use pyo3::prelude::*;

mod errors;
mod fuzzy;
mod robot;
mod sim;

/// The native extension module `braitenberg._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    fuzzy::register(m)?;
    robot::register(m)?;
    sim::register(m)?;
    Ok(())
}
