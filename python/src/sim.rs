//! Bindings of `braitenberg-sim`: scenarios, runs (one, a batch on rayon's threads), and the
//! stepwise simulation of the viewer and the gym environment.
//!
//! The pure-Python module `braitenberg.sim` wraps these classes: it turns the raw dicts that
//! runs return into `Recording` objects and adds sweeps, files and pandas. Everything here is
//! conversion (numbers, names, dicts) and error mapping; the simulator decides.

use std::path::PathBuf;
use std::sync::{Mutex, PoisonError};

use braitenberg_sim::SimError;
use braitenberg_sim::SonarReading;
use braitenberg_sim::TextFormat;
use braitenberg_sim::batch::{self, Kept};
use braitenberg_sim::behavior::Coordinated;
use braitenberg_sim::names;
use braitenberg_sim::recording::{EndReason, Event, Recording};
use braitenberg_sim::robot::Posture;
use braitenberg_sim::scenario::{RingChoice, Scenario};
use braitenberg_sim::simulation::{Simulation, StepOutcome};
use braitenberg_sim::sonar::SonarRingSpec;
use braitenberg_sim::world::WorldSpec;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyList, PyMapping, PyString, PyTuple};
use pythonize::{depythonize, pythonize};

use crate::errors::{Raise, sim_argument_err, sim_err};
use crate::watch::{run_watched, with_partial};

/// Ticks run between two checks for Ctrl-C (each check takes the GIL back briefly).
const SIGNAL_CHECK_TICKS: u64 = 4096;

/// Up to this many ticks run with the GIL held (cheaper than releasing it).
const INLINE_TICKS: u64 = 4;

fn format_arg(py: Python<'_>, format: &str) -> PyResult<TextFormat> {
    TextFormat::from_name(format).ok_or_else(|| {
        sim_argument_err(
            py,
            Some("format"),
            format!(
                "unknown scenario format {:?} (expected {})",
                format.to_ascii_lowercase(),
                names::quoted_list(names::names_of::<TextFormat>())
            ),
        )
    })
}

fn pythonize_err(py: Python<'_>, what: &str, e: &pythonize::PythonizeError) -> PyErr {
    sim_argument_err(py, None, format!("cannot convert {what}: {e}"))
}

/// A serde value as plain Python data: dicts, lists (fixed-size arrays too, which pythonize
/// makes tuples), numbers, strings, None.
pub(crate) fn to_py<'py, T: serde::Serialize + ?Sized>(
    py: Python<'py>,
    what: &str,
    value: &T,
) -> PyResult<Bound<'py, PyAny>> {
    let obj = pythonize(py, value).map_err(|e| pythonize_err(py, what, &e))?;
    tuples_to_lists(obj)
}

fn tuples_to_lists(obj: Bound<'_, PyAny>) -> PyResult<Bound<'_, PyAny>> {
    if let Ok(t) = obj.cast::<PyTuple>() {
        let items = t
            .iter()
            .map(tuples_to_lists)
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(PyList::new(obj.py(), items)?.into_any());
    }
    if let Ok(l) = obj.cast::<PyList>() {
        for i in 0..l.len() {
            l.set_item(i, tuples_to_lists(l.get_item(i)?)?)?;
        }
    } else if let Ok(d) = obj.cast::<PyDict>() {
        for (k, v) in d.iter() {
            d.set_item(k, tuples_to_lists(v)?)?;
        }
    }
    Ok(obj)
}

/// The path (`robot.start.x_m`, `behaviors[1].gain`) of the first NaN or infinite float in a
/// Python object made of dicts, lists and tuples, and the value.
///
/// This walk stays in the binding because the core's dict input is a `serde_json::Value`,
/// which cannot hold NaN or infinity: converting the Python object turns them into `null`
/// (an "invalid type: null" error, or worse, an accepted `None` for an optional field) before
/// the core could see them. The core's own walkers (`scenario.rs`, for TOML and YAML text)
/// work on value types that do hold NaN; one core walker for all three would take a core
/// input type that keeps non-finite floats (e.g. `Scenario::from_value` over a YAML value).
fn find_non_finite(obj: &Bound<'_, PyAny>, path: &str) -> Option<(String, f64)> {
    if let Ok(f) = obj.cast::<PyFloat>() {
        let v = f.value();
        return (!v.is_finite()).then(|| (path.to_string(), v));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        return d.iter().find_map(|(k, v)| {
            let key = k
                .cast::<PyString>()
                .map_or_else(|_| k.to_string(), ToString::to_string);
            let p = if path.is_empty() {
                key
            } else {
                format!("{path}.{key}")
            };
            find_non_finite(&v, &p)
        });
    }
    let items: Option<Vec<Bound<'_, PyAny>>> = if let Ok(l) = obj.cast::<PyList>() {
        Some(l.iter().collect())
    } else if let Ok(t) = obj.cast::<PyTuple>() {
        Some(t.iter().collect())
    } else {
        None
    };
    items?
        .iter()
        .enumerate()
        .find_map(|(i, v)| find_non_finite(v, &format!("{path}[{i}]")))
}

fn refuse_non_finite(py: Python<'_>, obj: &Bound<'_, PyAny>, path: &str) -> PyResult<()> {
    match find_non_finite(obj, path) {
        Some((p, v)) => Err(sim_err(
            py,
            &SimError::InvalidField {
                field: p,
                reason: format!("must be finite (got {v})"),
            },
        )),
        None => Ok(()),
    }
}

/// The serde name of why a run ended (`"time_limit"`, `"collision"`, ...).
fn end_name(end: EndReason) -> String {
    names::name_of(&end).unwrap_or_default()
}

fn ring_names(ring: &RingChoice, field: &str) -> Vec<String> {
    ring.to_spec(field)
        .map(|s| s.sonars.into_iter().map(|s| s.name).collect())
        .unwrap_or_default()
}

/// A recording as the raw dict `braitenberg.sim.Recording` is made from: `names`, `columns`
/// (float64 arrays, one per name), `events`, `summary`, `end` and the name lists.
///
/// The recording is consumed: each column's buffer becomes its numpy array's memory.
fn recording_dict<'py>(
    py: Python<'py>,
    rec: Recording,
    scenario: &Scenario,
) -> PyResult<Bound<'py, PyDict>> {
    kept_dict(py, Kept::whole(rec.summary(), rec), scenario)
}

fn kept_dict<'py>(py: Python<'py>, k: Kept, scenario: &Scenario) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("names", &k.names)?;
    d.set_item("events", events_list(py, &k.events)?)?;
    d.set_item("summary", to_py(py, "the run summary", &k.summary)?)?;
    d.set_item("end", end_name(k.end))?;
    d.set_item("behavior_names", &k.behaviors)?;
    d.set_item("emotion_names", &k.emotions)?;
    let columns = PyList::empty(py);
    for c in k.columns {
        columns.append(PyArray1::from_vec(py, c))?;
    }
    d.set_item("columns", columns)?;
    d.set_item(
        "obstacle_sonar_names",
        ring_names(&scenario.sensors.obstacle, "sensors.obstacle"),
    )?;
    d.set_item(
        "wall_sonar_names",
        ring_names(&scenario.sensors.wall, "sensors.wall"),
    )?;
    d.set_item("dt_s", scenario.dt_s)?;
    Ok(d)
}

fn summary_dict<'py>(py: Python<'py>, k: &Kept) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("events", events_list(py, &k.events)?)?;
    d.set_item("summary", to_py(py, "the run summary", &k.summary)?)?;
    d.set_item("end", end_name(k.end))?;
    Ok(d)
}

fn events_list<'py>(py: Python<'py>, events: &[Event]) -> PyResult<Bound<'py, PyAny>> {
    to_py(py, "the events", events)
}

fn point(p: [f64; 2]) -> Vec<f64> {
    p.to_vec()
}

/// The drawing form of a world (see `Scenario.world_geometry`): the core's [`WorldSpec::drawing`].
fn geometry<'py>(
    py: Python<'py>,
    spec: &WorldSpec,
    t_s: f64,
    robot_m: [f64; 2],
    robot_radius_m: f64,
) -> PyResult<Bound<'py, PyAny>> {
    to_py(py, "the world", &spec.drawing(t_s, robot_m, robot_radius_m))
}

fn layout<'py>(py: Python<'py>, spec: &SonarRingSpec) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for s in &spec.sonars {
        let d = PyDict::new(py);
        d.set_item("name", &s.name)?;
        d.set_item("x_m", s.mount_in_body.x_m)?;
        d.set_item("y_m", s.mount_in_body.y_m)?;
        d.set_item("angle_rad", s.mount_in_body.yaw_rad)?;
        d.set_item("beam_rad", s.beam_width_rad)?;
        d.set_item("max_range_m", s.max_range_m)?;
        list.append(d)?;
    }
    Ok(list)
}

/// A validated simulation scenario (world, robot, sensors, behaviours, coordination, gains or
/// emotions, run settings). Immutable: :meth:`with_overrides` returns a new one.
///
/// Use ``braitenberg.sim.Scenario``, which wraps this class.
#[pyclass(name = "Scenario", module = "braitenberg._native", frozen, eq)]
#[derive(Clone, PartialEq)]
pub(crate) struct PyScenario {
    pub(crate) inner: Scenario,
}

#[pymethods]
impl PyScenario {
    /// Reads a scenario file (``.toml``, ``.json``, ``.yaml``/``.yml``).
    ///
    /// Raises:
    ///     OSError: the file cannot be read (``FileNotFoundError``, ... ; ``filename`` is the
    ///         path);
    ///     ScenarioError: unknown extension (``kind == "unknown_format"``), malformed text or
    ///         unknown key (``"parse"``), a NaN or infinite number (``"invalid_field"``,
    ///         ``field`` its path).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let inner = Scenario::load(path).map_err(|e| sim_err(py, &e))?;
        Ok(Self { inner })
    }

    /// Parses scenario text in ``format`` (``"toml"``, ``"json"`` or ``"yaml"``).
    ///
    /// Raises:
    ///     ScenarioError: as :meth:`load`.
    #[staticmethod]
    #[pyo3(signature = (text, format = "toml"))]
    fn from_str(py: Python<'_>, text: &str, format: &str) -> PyResult<Self> {
        let f = format_arg(py, format)?;
        let inner = Scenario::from_str(text, f).map_err(|e| sim_err(py, &e))?;
        Ok(Self { inner })
    }

    /// A scenario from a dict of the same structure as the TOML file.
    ///
    /// Raises:
    ///     ScenarioError: an unknown or missing key, a wrong type, a NaN or infinite number
    ///         (``kind == "invalid_field"``, ``field`` its path).
    #[staticmethod]
    fn from_dict(py: Python<'_>, d: &Bound<'_, PyAny>) -> PyResult<Self> {
        refuse_non_finite(py, d, "")?;
        let doc: serde_json::Value = depythonize(d).map_err(|e| {
            Raise::scenario_parse(None, format!("the scenario dict: {e}")).into_pyerr(py)
        })?;
        let inner = Scenario::from_value(&doc).map_err(|e| sim_err(py, &e))?;
        Ok(Self { inner })
    }

    /// The scenario as a dict (the structure of the TOML file, defaults filled in).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, "the scenario", &self.inner)
    }

    /// The scenario as text in ``format`` (``"toml"``, ``"json"`` or ``"yaml"``).
    ///
    /// Raises:
    ///     ScenarioError: an unknown format, or a value the format cannot write.
    #[pyo3(signature = (format = "toml"))]
    fn to_string(&self, py: Python<'_>, format: &str) -> PyResult<String> {
        let f = format_arg(py, format)?;
        self.inner.to_string(f).map_err(|e| sim_err(py, &e))
    }

    /// A new, validated scenario with values replaced: keys are dotted and indexed paths into
    /// :meth:`to_dict` (``"gains.avoid_obstacle"``, ``"seed"``, ``"behaviors[1].variant"``,
    /// ``"world.obstacles[0].at_m[1]"``); missing table keys are created.
    ///
    /// Raises:
    ///     ScenarioError: a path that runs through a non-table or past the end of a list, a
    ///         value of the wrong type, or a scenario that no longer validates; ``field``
    ///         names the path.
    fn with_overrides(&self, py: Python<'_>, overrides: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut s = self.inner.clone();
        for (k, v) in overrides.iter() {
            let path: String = k.extract().map_err(|_| {
                sim_argument_err(
                    py,
                    None,
                    format!("override keys must be str paths (got {k})"),
                )
            })?;
            refuse_non_finite(py, &v, &path)?;
            let value: serde_json::Value = pythonize::depythonize(&v).map_err(|e| {
                sim_argument_err(
                    py,
                    Some(&path),
                    format!("{path}: cannot convert the value {v}: {e}"),
                )
            })?;
            s = batch::with_param(&s, &path, value).map_err(|e| sim_err(py, &e))?;
        }
        s.validate().map_err(|e| sim_err(py, &e))?;
        Ok(Self { inner: s })
    }

    /// Checks everything by building the simulation (and dropping it).
    ///
    /// Raises:
    ///     ScenarioError: the first problem, ``field`` naming it (``dt_s``,
    ///         ``gains.wall_folowing``, ``robot.start`` for a robot inside an object, ...).
    fn validate(&self, py: Python<'_>) -> PyResult<()> {
        self.inner.validate().map_err(|e| sim_err(py, &e))
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// The scenario's free-text description.
    #[getter]
    fn description(&self) -> &str {
        &self.inner.description
    }

    /// The fixed step [s].
    #[getter]
    fn dt_s(&self) -> f64 {
        self.inner.dt_s
    }

    /// The time limit [s].
    #[getter]
    fn duration_s(&self) -> f64 {
        self.inner.duration_s
    }

    /// The seed (sonar noise, wander behaviours).
    #[getter]
    fn seed(&self) -> u64 {
        self.inner.seed
    }

    /// The radius [m] of the smallest disc around the body origin that holds the footprint.
    #[getter]
    fn footprint_radius_m(&self) -> f64 {
        self.inner.robot.footprint.bounding_radius_m()
    }

    /// The world for drawing: ``walls`` (every wall as ``[[x0, y0], [x1, y1]]`` segments),
    /// ``obstacles`` (``kind``, ``center``, ``radius``, ``points``), ``goals`` (``at``,
    /// ``radius``), ``targets`` (their description and ``position`` at t = 0) and
    /// ``bounds`` ``[xmin, ymin, xmax, ymax]`` (the robot's start included).
    fn world_geometry<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let s = &self.inner.robot.start;
        geometry(
            py,
            &self.inner.world.to_spec(),
            0.0,
            [s.x_m, s.y_m],
            self.inner.robot.footprint.bounding_radius_m(),
        )
    }

    /// The sonars in the body frame: ``{"obstacle": [...], "wall": [...]}``, each
    /// ``{"name", "x_m", "y_m", "angle_rad", "beam_rad", "max_range_m"}``.
    ///
    /// Raises:
    ///     ScenarioError: a bad sonar fan (``field`` names it).
    fn sensor_layout<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (key, ring, field) in [
            ("obstacle", &self.inner.sensors.obstacle, "sensors.obstacle"),
            ("wall", &self.inner.sensors.wall, "sensors.wall"),
        ] {
            let spec = ring.to_spec(field).map_err(|e| sim_err(py, &e))?;
            d.set_item(key, layout(py, &spec)?)?;
        }
        Ok(d)
    }

    /// Runs the scenario to its end without the GIL; the raw recording dict.
    ///
    /// Raises:
    ///     ScenarioError: the scenario does not validate.
    ///     SimulationError: the drive refused a command.
    fn run_raw<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let out = py
            .detach(|| batch::run_scenario(&self.inner))
            .map_err(|e| sim_err(py, &e))?;
        recording_dict(py, out.recording, &self.inner)
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario(name={:?}, dt_s={}, duration_s={}, seed={}, behaviors={})",
            self.inner.name,
            self.inner.dt_s,
            self.inner.duration_s,
            self.inner.seed,
            self.inner.behaviors.len()
        )
    }
}

/// Runs every scenario on rayon's threads (``threads`` of them, default one per core) without
/// the GIL; raw recording dicts in input order (with ``keep_recordings=False`` only
/// ``events``, ``summary`` and ``end``; with ``signals``, a list of names, only ``t_s`` and
/// those columns, dropped on the worker as each run ends so memory stays bounded).
///
/// ``progress``, if given, is called as ``progress(done, total)`` with the GIL held each time
/// more runs have finished (and once at the end). Ctrl-C (or an exception from ``progress``)
/// cancels the batch: runs not started are skipped, runs in flight stop within a few hundred
/// ticks, and the ``KeyboardInterrupt`` (or that exception) is raised with the attribute
/// ``partial``: the list of raw results in input order, ``None`` for every run that did not
/// finish.
///
/// Raises:
///     ScenarioError, SimulationError: the first run that failed (``index`` names it).
#[pyfunction]
#[pyo3(signature = (scenarios, threads = None, keep_recordings = true, progress = None, signals = None))]
fn run_batch_raw<'py>(
    py: Python<'py>,
    scenarios: Vec<PyRef<'py, PyScenario>>,
    threads: Option<usize>,
    keep_recordings: bool,
    progress: Option<&Bound<'py, PyAny>>,
    signals: Option<Vec<String>>,
) -> PyResult<Bound<'py, PyList>> {
    let list: Vec<Scenario> = scenarios.into_iter().map(|s| s.inner.clone()).collect();
    let watch = batch::BatchWatch::new();
    // without recordings only the summary and events are kept: `t_s` alone
    let signals = if keep_recordings {
        signals
    } else {
        Some(Vec::new())
    };
    let (outcome, stopped) = run_watched(py, progress, list.len(), &watch, || {
        batch::run_all_watched_with(threads, &list, &watch, |run| {
            Kept::of(run, signals.as_deref())
        })
    });
    let results = outcome.map_err(|e| sim_err(py, &e))?;
    let out = PyList::empty(py);
    for (i, (r, s)) in results.into_iter().zip(&list).enumerate() {
        let run = match r {
            Ok(Some(run)) => run,
            Ok(None) => {
                out.append(py.None())?;
                continue;
            }
            // interrupted: a run that failed is reported as not finished
            Err(_) if stopped.is_some() => {
                out.append(py.None())?;
                continue;
            }
            Err(e) => {
                return Err(Raise::sim(&e)
                    .within(&format!("scenarios[{i}] {:?}", s.name))
                    .with_attr_int("index", i)
                    .into_pyerr(py));
            }
        };
        if keep_recordings {
            out.append(kept_dict(py, run, s)?)?;
        } else {
            out.append(summary_dict(py, &run)?)?;
        }
    }
    if let Some(e) = stopped {
        return Err(with_partial(py, e, out.as_any()));
    }
    Ok(out)
}

/// `"running"` or `"ended"`: the outcome's serde name, taken once (the stepping methods run
/// every tick of an agent's loop; `name_of` serializes the value).
fn outcome_name(o: StepOutcome) -> &'static str {
    static NAMES: std::sync::OnceLock<[String; 2]> = std::sync::OnceLock::new();
    let [running, ended] = NAMES.get_or_init(|| {
        [
            StepOutcome::Running,
            StepOutcome::Ended(EndReason::TimeLimit),
        ]
        .map(|o| names::name_of(&o).unwrap_or_default())
    });
    match o {
        StepOutcome::Running => running,
        StepOutcome::Ended(_) => ended,
    }
}

fn reading_dicts<'py>(
    py: Python<'py>,
    spec: &SonarRingSpec,
    readings: &[SonarReading],
    posture: &Posture,
) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for (s, r) in spec.sonars.iter().zip(readings) {
        let at = s.mount_in_body.in_world(posture);
        let d = PyDict::new(py);
        d.set_item("name", &s.name)?;
        d.set_item("range_m", r.range_m)?;
        d.set_item("no_echo", r.no_echo)?;
        d.set_item("x_m", at.x_m)?;
        d.set_item("y_m", at.y_m)?;
        d.set_item("angle_rad", at.heading_rad)?;
        d.set_item("beam_rad", s.beam_width_rad)?;
        d.set_item("max_range_m", s.max_range_m)?;
        list.append(d)?;
    }
    Ok(list)
}

/// A simulation of a scenario, stepped by the caller (the viewer, the gym environment).
///
/// Use ``braitenberg.sim.Simulation``, which wraps this class.
///
/// Raises:
///     ScenarioError: the scenario does not validate.
#[pyclass(name = "Simulation", module = "braitenberg._native")]
pub(crate) struct PySimulation {
    // `Simulation` is `Send` but not `Sync`; the mutex makes the class shareable. Methods take
    // `&mut self`, so `get_mut` reaches it without locking.
    sim: Mutex<Simulation>,
    scenario: Scenario,
    start: Posture,
    start_changed: bool,
    events_seen: usize,
}

impl PySimulation {
    fn sim(&mut self) -> &mut Simulation {
        self.sim.get_mut().unwrap_or_else(PoisonError::into_inner)
    }

    fn sim_ref(&self) -> std::sync::MutexGuard<'_, Simulation> {
        self.sim.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Up to `ticks` steps without the GIL (Ctrl-C checked between chunks), driven by the
    /// behaviours or, with `command`, by that coordinated command; with `until_contact`,
    /// none after the first tick that ends in contact.
    fn steps(
        &mut self,
        py: Python<'_>,
        ticks: u64,
        command: Option<Coordinated>,
        until_contact: bool,
    ) -> PyResult<StepOutcome> {
        let mut left = ticks;
        let mut outcome = match self.sim().ended() {
            Some(e) => return Ok(StepOutcome::Ended(e)),
            None => StepOutcome::Running,
        };
        while left > 0 {
            let chunk = left.min(SIGNAL_CHECK_TICKS);
            left -= chunk;
            let sim = self.sim();
            let mut run = move || {
                let mut o = StepOutcome::Running;
                for _ in 0..chunk {
                    o = match command {
                        Some(c) => sim.step_command(c)?,
                        None => sim.step()?,
                    };
                    if matches!(o, StepOutcome::Ended(_)) || (until_contact && sim.in_contact()) {
                        break;
                    }
                }
                Ok::<_, SimError>(o)
            };
            // A few ticks take less time than releasing and taking back the GIL (an agent
            // stepping tick by tick).
            let result = if chunk <= INLINE_TICKS {
                run()
            } else {
                py.detach(run)
            };
            outcome = result.map_err(|e| sim_err(py, &e))?;
            if matches!(outcome, StepOutcome::Ended(_))
                || (until_contact && self.sim().in_contact())
            {
                break;
            }
            if left > 0 {
                py.check_signals()?;
            }
        }
        Ok(outcome)
    }
}

#[pymethods]
impl PySimulation {
    #[new]
    #[pyo3(signature = (scenario, record = true))]
    fn new(py: Python<'_>, scenario: &Bound<'_, PyScenario>, record: bool) -> PyResult<Self> {
        let s = scenario.get().inner.clone();
        let mut sim = s.build().map_err(|e| sim_err(py, &e))?;
        sim.set_record(record);
        let start = s.robot.start.posture().map_err(|e| sim_err(py, &e))?;
        Ok(Self {
            sim: Mutex::new(sim),
            scenario: s,
            start,
            start_changed: false,
            events_seen: 0,
        })
    }

    /// ``n`` ticks (fewer if the run ends), without the GIL: ``"running"`` or ``"ended"``
    /// (why: :attr:`ended`). With ``command`` (``(speed_mps, steer_rad[, yaw_rate_radps])``
    /// or a dict of those keys) every tick drives that coordinated command instead of the
    /// behaviours (``Simulation::step_command`` of the core). With ``until_contact`` no tick
    /// follows one that ends in contact (:attr:`in_contact`).
    ///
    /// Raises:
    ///     ScenarioError: a malformed or non-finite command (``field`` names the entry).
    ///     SimulationError: the drive refused a command.
    #[pyo3(signature = (n = 1, command = None, until_contact = false))]
    fn step(
        &mut self,
        py: Python<'_>,
        n: i64,
        command: Option<&Bound<'_, PyAny>>,
        until_contact: bool,
    ) -> PyResult<&'static str> {
        let n = u64::try_from(n).map_err(|_| {
            sim_argument_err(
                py,
                Some("n"),
                format!("the number of ticks must be >= 0 (got {n})"),
            )
        })?;
        let command = command
            .filter(|c| !c.is_none())
            .map(|c| command_arg(py, c))
            .transpose()?;
        self.steps(py, n, command, until_contact).map(outcome_name)
    }

    /// The obstacle sonar ranges [m] at the current posture, in ring order (read now if not
    /// read there yet; the next tick uses the same reading).
    ///
    /// Raises:
    ///     ScenarioError: the posture is not finite.
    fn obstacle_ranges<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let sim = self.sim();
        sim.sense().map_err(|e| sim_err(py, &e))?;
        Ok(PyArray1::from_iter(
            py,
            sim.obstacle_readings().iter().map(|r| r.range_m),
        ))
    }

    /// The wall sensor ranges [m] at the current posture, in ring order (as
    /// :meth:`obstacle_ranges`).
    ///
    /// Raises:
    ///     ScenarioError: the posture is not finite.
    fn wall_ranges<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let sim = self.sim();
        sim.sense().map_err(|e| sim_err(py, &e))?;
        Ok(PyArray1::from_iter(
            py,
            sim.wall_readings().iter().map(|r| r.range_m),
        ))
    }

    /// Whether the footprint touched an object on the last tick (a contact episode, marked
    /// by one ``"collision"`` event at its start, is going on).
    #[getter]
    fn in_contact(&self) -> bool {
        self.sim_ref().in_contact()
    }

    /// Steps for ``seconds`` (rounded to whole ticks; the scenario's time limit does not
    /// apply) or until the run ends: ``"running"`` or ``"ended"``.
    ///
    /// Raises:
    ///     ScenarioError: ``seconds`` is negative, NaN or infinite.
    ///     SimulationError: the drive refused a command.
    fn run_for(&mut self, py: Python<'_>, seconds: f64) -> PyResult<&'static str> {
        let ticks = self
            .sim_ref()
            .ticks_for(seconds)
            .map_err(|e| sim_err(py, &e))?;
        self.steps(py, ticks, None, false).map(outcome_name)
    }

    /// Steps to the scenario's time limit or until the run ends, without the GIL; why it
    /// ended (``"time_limit"``, ``"collision"``, ``"goals_reached"``).
    ///
    /// Raises:
    ///     SimulationError: the drive refused a command.
    fn run(&mut self, py: Python<'_>) -> PyResult<String> {
        let sim = self.sim();
        py.detach(|| sim.run())
            .map(end_name)
            .map_err(|e| sim_err(py, &e))
    }

    /// Back to t = 0 at the initial posture (the scenario's start, or the last
    /// :meth:`set_posture`): time, goals, behaviours, emotions, sonar noise and recording.
    /// Moved obstacles and goals stay where they are.
    ///
    /// Raises:
    ///     ScenarioError: the initial posture now overlaps a moved obstacle.
    fn reset(&mut self, py: Python<'_>) -> PyResult<()> {
        let (start, changed) = (self.start, self.start_changed);
        let sim = self.sim();
        sim.reset().map_err(|e| sim_err(py, &e))?;
        if changed {
            sim.set_posture(start).map_err(|e| sim_err(py, &e))?;
        }
        self.events_seen = 0;
        Ok(())
    }

    /// Places the robot at ``(x_m, y_m, heading_rad)``; also the posture :meth:`reset`
    /// returns to.
    ///
    /// Raises:
    ///     ScenarioError: a NaN/infinite value, or the footprint would overlap an object
    ///         (``kind == "start_in_collision"``).
    fn set_posture(
        &mut self,
        py: Python<'_>,
        x_m: f64,
        y_m: f64,
        heading_rad: f64,
    ) -> PyResult<()> {
        let p = Posture::new(x_m, y_m, heading_rad);
        self.sim().set_posture(p).map_err(|e| sim_err(py, &e))?;
        self.start = p;
        self.start_changed = true;
        Ok(())
    }

    /// Moves obstacle ``index`` so that its reference point (centre; vertex average of a
    /// polygon) is at ``(x_m, y_m)``.
    ///
    /// Raises:
    ///     ScenarioError: no such obstacle (``kind == "no_such_object"``) or a bad position.
    fn move_obstacle(&mut self, py: Python<'_>, index: i64, x_m: f64, y_m: f64) -> PyResult<()> {
        let i = index_arg(py, index, "obstacle")?;
        self.sim()
            .move_obstacle(i, [x_m, y_m])
            .map_err(|e| sim_err(py, &e))
    }

    /// Moves goal ``index`` to ``(x_m, y_m)``.
    ///
    /// Raises:
    ///     ScenarioError: no such goal (``kind == "no_such_object"``) or a bad position.
    fn move_goal(&mut self, py: Python<'_>, index: i64, x_m: f64, y_m: f64) -> PyResult<()> {
        let i = index_arg(py, index, "goal")?;
        self.sim()
            .move_goal(i, [x_m, y_m])
            .map_err(|e| sim_err(py, &e))
    }

    /// Sets the gain of behaviour ``name`` from the next tick on (fixed gains only).
    ///
    /// Raises:
    ///     ScenarioError: an unknown behaviour, a NaN/infinite gain, or emotions that own the
    ///         gains.
    fn set_gain(&mut self, py: Python<'_>, name: &str, value: f64) -> PyResult<()> {
        self.sim()
            .set_gain(name, value)
            .map_err(|e| sim_err(py, &e))
    }

    /// Each behaviour's gain (of the last tick; the initial gains before the first).
    #[getter]
    fn gains(&self) -> Vec<(String, f64)> {
        let sim = self.sim_ref();
        let names = sim.recording().behavior_names();
        names
            .iter()
            .cloned()
            .zip(sim.control().gains().iter().copied())
            .collect()
    }

    /// Simulated time [s].
    #[getter]
    fn time_s(&self) -> f64 {
        self.sim_ref().time_s()
    }

    /// Ticks done.
    #[getter]
    fn ticks(&self) -> u64 {
        self.sim_ref().ticks()
    }

    /// The robot's posture ``(x_m, y_m, heading_rad)``.
    #[getter]
    fn posture(&self) -> (f64, f64, f64) {
        let p = self.sim_ref().posture();
        (p.x_m, p.y_m, p.heading_rad)
    }

    /// Why the run ended (``"time_limit"``, ``"collision"``, ``"goals_reached"``), or None.
    #[getter]
    fn ended(&self) -> Option<String> {
        self.sim_ref().ended().map(end_name)
    }

    /// The scenario this simulation was built from.
    #[getter]
    fn scenario(&self) -> PyScenario {
        PyScenario {
            inner: self.scenario.clone(),
        }
    }

    /// A snapshot of the last tick for drawing (see ``braitenberg.sim.Simulation.state``).
    fn state<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let seen = self.events_seen;
        let sim = self.sim();
        let d = PyDict::new(py);
        let p = sim.posture();
        let t_s = sim.time_s();
        d.set_item("t_s", t_s)?;
        d.set_item("ticks", sim.ticks())?;
        d.set_item("posture", (p.x_m, p.y_m, p.heading_rad))?;
        let last = sim.last_tick();
        d.set_item("steer_angles_rad", last.steer_angles_rad.to_vec())?;
        d.set_item("wheel_speeds_radps", last.wheel_speeds_radps.to_vec())?;
        d.set_item("wheel_torques_nm", last.wheel_torques_nm.to_vec())?;
        d.set_item(
            "twist",
            (
                last.twist.vx_mps,
                last.twist.vy_mps,
                last.twist.yaw_rate_radps,
            ),
        )?;
        d.set_item(
            "obstacle_sonars",
            reading_dicts(
                py,
                sim.obstacle_sonars().spec(),
                sim.obstacle_readings(),
                &p,
            )?,
        )?;
        d.set_item(
            "wall_sonars",
            reading_dicts(py, sim.wall_sonars().spec(), sim.wall_readings(), &p)?,
        )?;
        let goal =
            sim.world()
                .spec()
                .current_goal(sim.config().track_target, sim.goal_index(), t_s);
        d.set_item("goal_index", goal.map(|g| g.0))?;
        d.set_item("goal", goal.map(|g| point(g.1)))?;
        let rec = sim.recording();
        let control = sim.control();
        let gains = PyDict::new(py);
        for (n, g) in rec.behavior_names().iter().zip(control.gains()) {
            gains.set_item(n, g)?;
        }
        d.set_item("gains", gains)?;
        let emotions = PyDict::new(py);
        for (n, e) in control
            .motivation()
            .emotion_names()
            .iter()
            .zip(control.emotions())
        {
            emotions.set_item(n, e)?;
        }
        d.set_item("emotions", emotions)?;
        let behaviors = PyDict::new(py);
        let ticked = sim.ticks() > 0;
        for ((b, raw), gained) in rec
            .behavior_names()
            .iter()
            .zip(control.responses())
            .zip(control.gained())
        {
            let stages = PyDict::new(py);
            for (stage, m) in [("raw", raw), ("gained", gained)] {
                if ticked {
                    let values = PyDict::new(py);
                    values.set_item("speed_mps", m.speed_mps)?;
                    values.set_item("steer_rad", m.steer_rad)?;
                    values.set_item("yaw_rate_radps", m.yaw_rate_radps)?;
                    stages.set_item(stage, values)?;
                } else {
                    stages.set_item(stage, py.None())?;
                }
            }
            behaviors.set_item(b, stages)?;
        }
        d.set_item("behaviors", behaviors)?;
        let c = control.previous();
        let cmd = PyDict::new(py);
        cmd.set_item("speed_mps", c.speed_mps)?;
        cmd.set_item("steer_rad", c.steer_rad)?;
        cmd.set_item("yaw_rate_radps", c.yaw_rate_radps)?;
        d.set_item("cmd", cmd)?;
        let events = rec.events();
        let from = seen.min(events.len());
        d.set_item("events_since_last_state", events_list(py, &events[from..])?)?;
        d.set_item("ended", sim.ended().map(end_name))?;
        self.events_seen = events.len();
        Ok(d)
    }

    /// The current world for drawing (moved obstacles and goals, targets at the current
    /// time), in the form of ``Scenario.world_geometry``.
    fn world_geometry<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let sim = self.sim_ref();
        let p = sim.posture();
        geometry(
            py,
            sim.world().spec(),
            sim.time_s(),
            [p.x_m, p.y_m],
            sim.footprint().spec().bounding_radius_m(),
        )
    }

    /// A copy of what was recorded so far, as the raw recording dict.
    fn recording_raw<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let sim = self.sim_ref();
        recording_dict(py, sim.recording().clone(), &self.scenario)
    }

    fn __repr__(&self) -> String {
        let sim = self.sim_ref();
        format!(
            "Simulation(scenario={:?}, t_s={}, ended={:?})",
            self.scenario.name,
            sim.time_s(),
            sim.ended().map(end_name)
        )
    }
}

/// The fields of a coordinated command, in tuple order.
const COMMAND_FIELDS: [&str; 3] = ["speed_mps", "steer_rad", "yaw_rate_radps"];

/// A `step(command=...)` argument: `(speed_mps, steer_rad[, yaw_rate_radps])` or a mapping of
/// those keys (the yaw rate defaults to 0). Finiteness is the core's check.
fn command_arg(py: Python<'_>, command: &Bound<'_, PyAny>) -> PyResult<Coordinated> {
    let number = |v: &Bound<'_, PyAny>, field: &str| -> PyResult<f64> {
        v.extract::<f64>().map_err(|_| {
            sim_argument_err(
                py,
                Some(field),
                format!(
                    "{field}: expected a number, got {}",
                    v.get_type()
                        .name()
                        .map_or_else(|_| "?".to_string(), |n| n.to_string())
                ),
            )
        })
    };
    let mut values = [f64::NAN, f64::NAN, 0.0];
    // Tuples and lists first: the Mapping check of other types is an isinstance against
    // collections.abc.Mapping, slow next to a tick.
    let sequence = command.cast::<PyTuple>().is_ok() || command.cast::<PyList>().is_ok();
    let mapping = if sequence {
        None
    } else {
        command.cast::<PyMapping>().ok()
    };
    if let Some(m) = mapping {
        let mut seen = [false; 3];
        for item in m.items()?.iter() {
            let (key, value) = item.extract::<(Bound<'_, PyAny>, Bound<'_, PyAny>)>()?;
            let key_text = key.str()?.to_string();
            let Some(i) = COMMAND_FIELDS.iter().position(|f| *f == key_text) else {
                return Err(sim_argument_err(
                    py,
                    Some("command"),
                    format!(
                        "command: unknown key {key_text:?}; use speed_mps, steer_rad and \
                         optionally yaw_rate_radps"
                    ),
                ));
            };
            values[i] = number(&value, &format!("command.{key_text}"))?;
            seen[i] = true;
        }
        for (i, field) in COMMAND_FIELDS.iter().enumerate().take(2) {
            if !seen[i] {
                return Err(sim_argument_err(
                    py,
                    Some(&format!("command.{field}")),
                    format!("command.{field}: missing (give speed_mps and steer_rad)"),
                ));
            }
        }
    } else {
        let shape_err = |what: String| {
            sim_argument_err(
                py,
                Some("command"),
                format!(
                    "command: expected (speed_mps, steer_rad[, yaw_rate_radps]) or a dict of \
                     those keys, got {what}"
                ),
            )
        };
        if command.cast::<PyString>().is_ok() {
            return Err(shape_err("a string".to_string()));
        }
        let items: Vec<Bound<'_, PyAny>> = command
            .try_iter()
            .map_err(|_| {
                shape_err(
                    command
                        .get_type()
                        .name()
                        .map_or_else(|_| "?".to_string(), |n| n.to_string()),
                )
            })?
            .collect::<PyResult<_>>()?;
        if !(2..=3).contains(&items.len()) {
            return Err(shape_err(format!("{} values", items.len())));
        }
        for (i, v) in items.iter().enumerate() {
            values[i] = number(v, &format!("command.{}", COMMAND_FIELDS[i]))?;
        }
    }
    Ok(Coordinated {
        speed_mps: values[0],
        steer_rad: values[1],
        yaw_rate_radps: values[2],
    })
}

fn index_arg(py: Python<'_>, index: i64, kind: &'static str) -> PyResult<usize> {
    usize::try_from(index).map_err(|_| {
        sim_argument_err(
            py,
            Some("index"),
            format!("{kind} index must be >= 0 (got {index})"),
        )
    })
}

/// The repository's `scenarios/*.toml` files, built into the module so that an installed
/// package (which has no checkout beside it) has them (`braitenberg.data`, the thesis report,
/// the navigation preset). They are read from `python/scenarios/`, a copy of `scenarios/`
/// inside this crate, because an sdist holds the crate but not the repository root
/// (`make package-data` refreshes the copy; `python/tests/test_data.py` fails when it differs).
macro_rules! scenario_files {
    ($($name:literal),* $(,)?) => {
        [$(($name, include_str!(concat!("../scenarios/", $name)))),*]
    };
}
const SCENARIO_FILES: [(&str, &str); 11] = scenario_files![
    "avoid_gain.toml",
    "blind_spot.toml",
    "emotions.toml",
    "goal_around_obstacle.toml",
    "goal_loop.toml",
    "wall_following.toml",
    "wall_gain.toml",
    "wander_gain.toml",
    "navigate.toml",
    "vehicles.toml",
    "subsumption_problem.toml",
];

/// The scenario files of the repository's ``scenarios/`` folder as they were when this
/// module was built: ``{file name: TOML text}`` (``"avoid_gain.toml"``, ...). The thesis
/// report uses them when no ``scenarios/`` folder is given or found; ``braitenberg.data``
/// lists and loads them.
#[pyfunction]
fn builtin_scenarios() -> std::collections::BTreeMap<&'static str, &'static str> {
    SCENARIO_FILES.into_iter().collect()
}

/// Adds the simulator's classes and functions to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyScenario>()?;
    m.add_class::<PySimulation>()?;
    m.add_function(wrap_pyfunction!(run_batch_raw, m)?)?;
    m.add_function(wrap_pyfunction!(builtin_scenarios, m)?)?;
    Ok(())
}
