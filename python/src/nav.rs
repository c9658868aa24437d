//! Bindings of `braitenberg_sim::nav`: world families, BARN scoring and parallel runs.
//! Conversions and error mapping only; every decision is the core's.

use braitenberg_sim::batch::{self, BatchWatch};
use braitenberg_sim::nav::{self, Family, NavParams, NavRun, NavWorld};
use pyo3::prelude::*;
use pyo3::types::PyList;
use pythonize::depythonize;

use crate::errors::{sim_argument_err, sim_err};
use crate::sim::{PyScenario, to_py};
use crate::watch::{run_watched, with_partial};

fn params_arg(py: Python<'_>, params: Option<&Bound<'_, PyAny>>) -> PyResult<NavParams> {
    let Some(p) = params else {
        return Ok(NavParams::default());
    };
    let p: NavParams = depythonize(p)
        .map_err(|e| sim_argument_err(py, Some("params"), format!("the nav params: {e}")))?;
    p.validate().map_err(|e| sim_err(py, &e))?;
    Ok(p)
}

fn worlds_arg(py: Python<'_>, worlds: &Bound<'_, PyAny>) -> PyResult<Vec<NavWorld>> {
    depythonize(worlds).map_err(|e| {
        sim_argument_err(
            py,
            Some("worlds"),
            format!("not a list of worlds from nav_worlds: {e}"),
        )
    })
}

fn on_threads<R: Send>(
    py: Python<'_>,
    threads: Option<usize>,
    work: impl FnOnce() -> Result<R, braitenberg_sim::SimError> + Send,
) -> PyResult<R> {
    py.detach(|| batch::on_threads(threads, work).and_then(|r| r))
        .map_err(|e| sim_err(py, &e))
}

/// ``count`` worlds of ``family`` (``"barn"``, ``"clutter"``, ``"traps"``) from the set seeded
/// ``seed``, generated in parallel: a list of dicts (``family``, ``seed``, ``layout``,
/// ``world``, ``start``, ``goal_m``, ``path_length_m``, ``path_m``, ``difficulty``).
///
/// Raises:
///     SimulationError: an unknown family, a bad count or parameter, no passable world.
#[pyfunction]
#[pyo3(signature = (family, count, seed = 0, params = None, threads = None))]
fn nav_worlds<'py>(
    py: Python<'py>,
    family: &str,
    count: usize,
    seed: u64,
    params: Option<&Bound<'py, PyAny>>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    let f = Family::from_name(family).map_err(|e| sim_err(py, &e))?;
    let p = params_arg(py, params)?;
    let worlds = on_threads(py, threads, || nav::worlds(f, count, seed, &p))?;
    to_py(py, "the worlds", &worlds)
}

/// Runs ``preset`` in every world (from :func:`nav_worlds`) in parallel, recording off; one
/// dict per run (``family``, ``seed``, ``outcome``, ``time_s``, ``path_length_m``, ``metric``,
/// ``final_goal_distance_m``, ``difficulty``).
///
/// ``progress(done, total)`` is called as runs finish; Ctrl-C (or an exception from
/// ``progress``) stops the runs and raises with ``partial``: the list of run dicts, ``None``
/// for the worlds whose run did not finish.
///
/// Raises:
///     ScenarioError, SimulationError: a preset that does not build, a bad world.
#[pyfunction]
#[pyo3(signature = (preset, worlds, params = None, threads = None, progress = None))]
fn nav_run<'py>(
    py: Python<'py>,
    preset: &Bound<'py, PyScenario>,
    worlds: &Bound<'py, PyAny>,
    params: Option<&Bound<'py, PyAny>>,
    threads: Option<usize>,
    progress: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let p = params_arg(py, params)?;
    let ws = worlds_arg(py, worlds)?;
    let preset = preset.get().inner.clone();
    let watch = BatchWatch::new();
    let work = || nav::run_worlds_watched(&preset, &ws, &p, &watch);
    let (runs, stopped) = run_watched(py, progress, ws.len(), &watch, || {
        batch::on_threads(threads, work).and_then(|r| r)
    });
    match stopped {
        None => {
            let runs = runs.map_err(|e| sim_err(py, &e))?;
            let done: Vec<NavRun> = runs.into_iter().flatten().collect();
            to_py(py, "the runs", &done)
        }
        Some(e) => {
            let partial: Vec<Option<NavRun>> = runs.unwrap_or_default();
            let list = to_py(py, "the runs", &partial)?;
            Err(with_partial(py, e, &list))
        }
    }
}

/// ``preset`` placed in ``world`` as :func:`nav_run` runs it (to record a run and plot it).
///
/// Raises:
///     SimulationError: a bad world or parameter.
#[pyfunction]
#[pyo3(signature = (preset, world, params = None))]
fn nav_scenario(
    py: Python<'_>,
    preset: &Bound<'_, PyScenario>,
    world: &Bound<'_, PyAny>,
    params: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyScenario> {
    let p = params_arg(py, params)?;
    let list = PyList::new(py, [world])?;
    let w = worlds_arg(py, list.as_any())?.remove(0);
    Ok(PyScenario {
        inner: nav::scenario_for(&preset.get().inner, &w, &p),
    })
}

/// The run table of ``runs`` (dicts from :func:`nav_run`): ``runs``, ``success``,
/// ``collision``, ``timeout``, ``metric``, ``success_time_s``.
#[pyfunction]
fn nav_table<'py>(py: Python<'py>, runs: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let runs: Vec<nav::NavRun> = depythonize(runs).map_err(|e| {
        sim_argument_err(
            py,
            Some("runs"),
            format!("not a list of runs from nav_run: {e}"),
        )
    })?;
    to_py(py, "the table", &nav::Table::of(&runs))
}

/// BARN's metric of one run: ``success * (L/2) / clip(t, L, 4 L)``.
#[pyfunction]
fn barn_metric(success: bool, path_length_m: f64, time_s: f64) -> f64 {
    nav::barn_metric(success, path_length_m, time_s)
}

/// Adds the navigation benchmark's functions to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(nav_worlds, m)?)?;
    m.add_function(wrap_pyfunction!(nav_run, m)?)?;
    m.add_function(wrap_pyfunction!(nav_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(nav_table, m)?)?;
    m.add_function(wrap_pyfunction!(barn_metric, m)?)?;
    Ok(())
}
