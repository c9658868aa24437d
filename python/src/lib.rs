//! Python bindings of braitenberg: conversions and error mapping only, no decisions.
//!
//! The pure-Python package `braitenberg` (in `py_src/`) re-exports what this module defines.
// Doc comments on Python-facing items are Python docstrings (reST: ``code``, :meth:`x`),
// not rustdoc, so rustdoc's markdown lint does not apply to them.
#![allow(clippy::doc_markdown)]

use pyo3::prelude::*;

mod analysis;
mod errors;
mod fuzzy;
mod nav;
mod robot;
mod sim;
mod watch;

/// `json.dumps(value, indent=indent)`, with `indent` taken as `json.dumps` takes it (an int,
/// negative ones included, or a str); anything else is a `TypeError` that names `indent`.
pub(crate) fn dumps_json(
    py: Python<'_>,
    value: &Bound<'_, PyAny>,
    indent: Option<&Bound<'_, PyAny>>,
) -> PyResult<String> {
    let kwargs = pyo3::types::PyDict::new(py);
    if let Some(i) = indent.filter(|i| !i.is_none()) {
        let is_int =
            i.is_instance_of::<pyo3::types::PyInt>() && !i.is_instance_of::<pyo3::types::PyBool>();
        if !(is_int || i.is_instance_of::<pyo3::types::PyString>()) {
            return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "indent must be an int or a str, as for json.dumps (got {})",
                i.get_type().name()?
            )));
        }
        kwargs.set_item("indent", i)?;
    }
    py.import("json")?
        .call_method("dumps", (value,), Some(&kwargs))?
        .extract()
}

/// The native extension module `braitenberg._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    fuzzy::register(m)?;
    robot::register(m)?;
    sim::register(m)?;
    nav::register(m)?;
    analysis::register(m)?;
    Ok(())
}
