//! Bindings of `braitenberg_sim::analysis`: measures of a recorded run (laps round a point and
//! the distance band, on/off switching, figure 3-14's loop thresholds). Conversions and error
//! mapping only; every definition is the core's.

use std::borrow::Cow;

use braitenberg_sim::analysis::{self, AnalysisError, Orbit};
use numpy::{AllowTypeChange, PyArrayLike1};
use pyo3::prelude::*;

use crate::errors::{sim_argument_err, type_name};

fn analysis_err(py: Python<'_>, e: &AnalysisError) -> PyErr {
    sim_argument_err(py, Some(e.field()), e.to_string())
}

/// A 1-D float64 array-like argument (a list, a tuple, any numeric numpy array).
fn series<'py>(
    obj: &Bound<'py, PyAny>,
    what: &str,
) -> PyResult<PyArrayLike1<'py, f64, AllowTypeChange>> {
    obj.extract().map_err(|_| {
        sim_argument_err(
            obj.py(),
            Some(what),
            format!(
                "{what}: expected a 1-D sequence of numbers, got {}",
                type_name(obj)
            ),
        )
    })
}

fn values<'a>(a: &'a PyArrayLike1<'_, f64, AllowTypeChange>) -> Cow<'a, [f64]> {
    a.as_slice().map_or_else(
        |_| Cow::Owned(a.as_array().iter().copied().collect()),
        Cow::Borrowed,
    )
}

/// How a run went round a point: see :func:`orbit`.
#[pyclass(name = "Orbit", module = "braitenberg._native", frozen)]
#[derive(Clone, Copy)]
pub(crate) struct PyOrbit {
    inner: Orbit,
}

#[pymethods]
impl PyOrbit {
    /// Turns round the centre over the whole run, positive counter-clockwise [laps].
    #[getter]
    fn laps(&self) -> f64 {
        self.inner.laps
    }

    /// Nearest distance from the centre in the second half of the run [m].
    #[getter]
    fn nearest_m(&self) -> f64 {
        self.inner.nearest_m
    }

    /// Farthest distance from the centre in the second half of the run [m].
    #[getter]
    fn farthest_m(&self) -> f64 {
        self.inner.farthest_m
    }

    fn __repr__(&self) -> String {
        format!(
            "Orbit(laps={}, nearest_m={}, farthest_m={})",
            self.inner.laps, self.inner.nearest_m, self.inner.farthest_m
        )
    }
}

/// How the path ``(x[i], y[i])`` went round ``centre`` (``[x, y]`` in metres).
///
/// ``laps``: the bearing from the centre followed sample to sample, each step the shorter turn,
/// summed over the whole run and divided by 2 pi (positive counter-clockwise; numpy's
/// ``sum(diff(unwrap(arctan2(y - cy, x - cx)))) / (2 pi)``). ``nearest_m`` and ``farthest_m``:
/// the distance band from the centre over the samples from ``len(x) // 2`` to the end.
///
/// Raises:
///     ScenarioError: ``x`` and ``y`` of different lengths or empty, not 1-D numbers, or a
///         NaN/infinite sample or centre (``field`` names it).
#[pyfunction]
fn orbit(
    x: &Bound<'_, PyAny>,
    y: &Bound<'_, PyAny>,
    centre: &Bound<'_, PyAny>,
) -> PyResult<PyOrbit> {
    let py = x.py();
    let (xs, ys) = (series(x, "x")?, series(y, "y")?);
    let c = series(centre, "centre")?;
    let c = values(&c);
    let &[cx, cy] = c.as_ref() else {
        return Err(sim_argument_err(
            py,
            Some("centre"),
            format!("centre: expected 2 numbers [x, y], got {}", c.len()),
        ));
    };
    let (xv, yv) = (values(&xs), values(&ys));
    analysis::orbit(&xv, &yv, [cx, cy])
        .map(|inner| PyOrbit { inner })
        .map_err(|e| analysis_err(py, &e))
}

/// How often per second ``values`` switched between 0 and non-zero (NaN counts as non-zero)
/// over a run of ``duration_s`` seconds.
///
/// Raises:
///     ScenarioError: ``values`` not 1-D numbers, ``duration_s`` not finite and > 0.
#[pyfunction]
fn switches_per_s(values: &Bound<'_, PyAny>, duration_s: f64) -> PyResult<f64> {
    let py = values.py();
    let v = series(values, "values")?;
    analysis::switches_per_s(&self::values(&v), duration_s).map_err(|e| analysis_err(py, &e))
}

/// Adds the run measures to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyOrbit>()?;
    m.add_function(wrap_pyfunction!(orbit, m)?)?;
    m.add_function(wrap_pyfunction!(switches_per_s, m)?)?;
    m.add("LOOP_MIN_LAPS", analysis::LOOP_MIN_LAPS)?;
    m.add("LOOP_MAX_FARTHEST_M", analysis::LOOP_MAX_FARTHEST_M)?;
    Ok(())
}
