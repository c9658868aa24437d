//! Bindings of `braitenberg-sim`: scenarios, runs (one, a batch on rayon's threads), and the
//! stepwise simulation of the viewer and the gym environment.
//!
//! The pure-Python module `braitenberg.sim` subclasses `Scenario` and `Simulation` (so each
//! has one declaration of its methods, here) and adds what Python does: numpy `Recording`
//! objects made from the raw dicts that runs return, sweeps on executors, files, pandas and
//! live logging. Everything here is conversion (numbers, names, dicts) and error mapping; the
//! simulator decides.

use std::path::PathBuf;
use std::sync::{Mutex, PoisonError};

use braitenberg_sim::SonarReading;
use braitenberg_sim::TextFormat;
use braitenberg_sim::batch::{self, Kept};
use braitenberg_sim::behavior::Coordinated;
use braitenberg_sim::names;
use braitenberg_sim::recording::{EndReason, Event, Recording};
use braitenberg_sim::robot::Posture;
use braitenberg_sim::scenario::{Document, RingChoice, Scenario};
use braitenberg_sim::simulation::{Simulation, StepOutcome, StopAt};
use braitenberg_sim::sonar::SonarRingSpec;
use braitenberg_sim::world::WorldSpec;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyMapping, PyString, PyTuple, PyType};
use pythonize::{depythonize, pythonize};

use crate::errors::{Raise, sim_argument_err, sim_err, type_name};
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

/// A simulation scenario (world, robot, sensors, behaviours, coordination, gains or
/// emotions, run settings), validated on demand (:meth:`validate`, or by running it).
/// Immutable: :meth:`with_overrides` returns a new one.
///
/// Build one with :meth:`load`, :meth:`from_str` or :meth:`from_dict`; the structure is that
/// of the scenario files (``braitenberg.data.scenario_text(name)`` shows the built-in ones;
/// the format is documented in ``crates/sim/src/scenario.rs`` of the source repository).
/// ``Scenario(other)`` copies one. Equal scenarios compare equal and hash alike (by their
/// JSON text); scenarios pickle as their TOML text.
///
/// ``braitenberg.sim.Scenario`` is this class with Python's additions (``builtin``, ``run``,
/// numpy values in dicts); the constructors and :meth:`with_overrides` return the class they
/// are called on.
#[pyclass(
    name = "Scenario",
    module = "braitenberg._native",
    frozen,
    eq,
    subclass
)]
#[derive(Clone, PartialEq)]
pub(crate) struct PyScenario {
    pub(crate) inner: Scenario,
}

/// `obj` as a scenario, or a TypeError that says how to make one.
fn scenario_arg<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyScenario>> {
    obj.cast::<PyScenario>().cloned().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(format!(
            "expected a braitenberg.sim.Scenario, got {} (make one with Scenario.load(path), \
             Scenario.from_str(text) or Scenario.from_dict(d))",
            type_name(obj)
        ))
    })
}

/// A new instance of `cls` (this class or a Python subclass) holding `inner`.
fn new_of<'py>(cls: &Bound<'py, PyType>, inner: Scenario) -> PyResult<Bound<'py, PyAny>> {
    let native = Bound::new(cls.py(), PyScenario { inner })?;
    if cls.is(native.get_type()) {
        Ok(native.into_any())
    } else {
        cls.call1((native,))
    }
}

#[pymethods]
impl PyScenario {
    /// A copy of ``scenario`` (make a new one with :meth:`load`, :meth:`from_str` or
    /// :meth:`from_dict`).
    ///
    /// Raises:
    ///     TypeError: ``scenario`` is not a Scenario.
    #[new]
    fn new(scenario: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(scenario_arg(scenario)?.get().clone())
    }

    /// Reads a scenario file (``.toml``, ``.json``, ``.yaml`` / ``.yml``).
    ///
    /// Raises:
    ///     FileNotFoundError, PermissionError, IsADirectoryError, OSError: the file cannot be
    ///         read (``filename`` is the path), as for every file the package reads;
    ///     ScenarioError: unknown extension (``kind == "unknown_format"``), malformed text or
    ///         unknown key (``"parse"``), a NaN or infinite number (``"invalid_field"``,
    ///         ``field`` its path).
    #[classmethod]
    fn load<'py>(cls: &Bound<'py, PyType>, path: PathBuf) -> PyResult<Bound<'py, PyAny>> {
        let py = cls.py();
        let inner = Scenario::load(path).map_err(|e| sim_err(py, &e))?;
        new_of(cls, inner)
    }

    /// Parses scenario text in ``format`` (``"toml"``, ``"json"`` or ``"yaml"``).
    ///
    /// Raises:
    ///     ScenarioError: as :meth:`load`.
    #[classmethod]
    #[pyo3(signature = (text, format = "toml"))]
    fn from_str<'py>(
        cls: &Bound<'py, PyType>,
        text: &str,
        format: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = cls.py();
        let f = format_arg(py, format)?;
        let inner = Scenario::from_str(text, f).map_err(|e| sim_err(py, &e))?;
        new_of(cls, inner)
    }

    /// A scenario from a dict of the same structure as the TOML file.
    ///
    /// Raises:
    ///     ScenarioError: an unknown or missing key, a wrong type, a NaN or infinite number
    ///         (``kind == "invalid_field"``, ``field`` its path).
    ///     TypeError: ``d`` is not a mapping.
    #[classmethod]
    fn from_dict<'py>(
        cls: &Bound<'py, PyType>,
        d: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = cls.py();
        if d.cast::<PyMapping>().is_err() {
            return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "Scenario.from_dict takes a mapping with the structure of a scenario file, \
                 not {}; for a file use Scenario.load(path)",
                type_name(d)
            )));
        }
        let doc: Document = depythonize(d).map_err(|e| {
            Raise::scenario_parse(None, format!("the scenario dict: {e}")).into_pyerr(py)
        })?;
        let inner = Scenario::from_document(&doc).map_err(|e| sim_err(py, &e))?;
        new_of(cls, inner)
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
    fn with_overrides<'py>(
        slf: &Bound<'py, Self>,
        overrides: &Bound<'py, PyDict>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let mut values = Vec::with_capacity(overrides.len());
        for (k, v) in overrides.iter() {
            let path: String = k.extract().map_err(|_| {
                sim_argument_err(
                    py,
                    None,
                    format!("override keys must be str paths (got {k})"),
                )
            })?;
            let value: Document = depythonize(&v).map_err(|e| {
                sim_argument_err(
                    py,
                    Some(&path),
                    format!("{path}: cannot convert the value {v}: {e}"),
                )
            })?;
            values.push((path, value));
        }
        let s = batch::with_overrides(
            &slf.get().inner,
            values.iter().map(|(p, v)| (p.as_str(), v)),
        )
        .map_err(|e| sim_err(py, &e))?;
        new_of(&slf.get_type(), s)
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

    /// Runs the scenario to its end without the GIL; the raw recording dict
    /// (``braitenberg.sim.run`` makes a ``Recording`` of it).
    ///
    /// Raises:
    ///     ScenarioError: the scenario does not validate.
    ///     SimulationError: the drive refused a command.
    #[pyo3(name = "_run_raw")]
    fn run_raw<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let out = py
            .detach(|| batch::run_scenario(&self.inner))
            .map_err(|e| sim_err(py, &e))?;
        recording_dict(py, out.recording, &self.inner)
    }

    /// The hash of the JSON text (equal scenarios hash alike).
    fn __hash__(&self, py: Python<'_>) -> PyResult<u64> {
        use std::hash::{Hash, Hasher};
        let text = self
            .inner
            .to_string(TextFormat::Json)
            .map_err(|e| sim_err(py, &e))?;
        let mut h = std::collections::hash_map::DefaultHasher::new();
        text.hash(&mut h);
        Ok(h.finish())
    }

    /// Pickles as the TOML text, read back by the class's :meth:`from_str`.
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (String, &'static str))> {
        let py = slf.py();
        let text = slf
            .get()
            .inner
            .to_string(TextFormat::Toml)
            .map_err(|e| sim_err(py, &e))?;
        Ok((slf.get_type().getattr("from_str")?, (text, "toml")))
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

/// A simulation of a scenario at its start posture, t = 0, stepped by the caller (the viewer,
/// the gym environment), with live changes (posture, obstacles, goals, gains) and
/// :meth:`state` snapshots for drawing.
///
/// ``record=False`` keeps no per-tick signals (events are still kept), so a simulation can
/// step forever in constant memory.
///
/// ``braitenberg.sim.Simulation`` is this class with Python's additions (``recording()`` as
/// a ``Recording``, live logging to rerun).
///
/// Raises:
///     ScenarioError: the scenario does not validate.
///     TypeError: ``scenario`` is not a Scenario.
#[pyclass(name = "Simulation", module = "braitenberg._native", subclass)]
pub(crate) struct PySimulation {
    // `Simulation` is `Send` but not `Sync`; the mutex makes the class shareable. Methods take
    // `&mut self`, so `get_mut` reaches it without locking.
    sim: Mutex<Simulation>,
    /// The scenario object it was built from (returned as it is by `scenario`).
    scenario: Py<PyScenario>,
    events_seen: usize,
}

impl PySimulation {
    fn sim(&mut self) -> &mut Simulation {
        self.sim.get_mut().unwrap_or_else(PoisonError::into_inner)
    }

    fn sim_ref(&self) -> std::sync::MutexGuard<'_, Simulation> {
        self.sim.lock().unwrap_or_else(PoisonError::into_inner)
    }

    fn scenario_ref(&self) -> &Scenario {
        &self.scenario.get().inner
    }

    /// The core's [`Simulation::step_many`] of `ticks`, in chunks without the GIL with a
    /// check for Ctrl-C between them.
    fn steps(
        &mut self,
        py: Python<'_>,
        ticks: u64,
        command: Option<Coordinated>,
        stop: StopAt,
    ) -> PyResult<StepOutcome> {
        let mut left = ticks;
        loop {
            let chunk = left.min(SIGNAL_CHECK_TICKS);
            left -= chunk;
            let sim = self.sim();
            let mut run = move || sim.step_many(chunk, command, stop);
            // A few ticks take less time than releasing and taking back the GIL (an agent
            // stepping tick by tick).
            let done = if chunk <= INLINE_TICKS {
                run()
            } else {
                py.detach(run)
            }
            .map_err(|e| sim_err(py, &e))?;
            if left == 0 || done.stopped() {
                return Ok(done.outcome);
            }
            py.check_signals()?;
        }
    }
}

#[pymethods]
impl PySimulation {
    /// Builds the simulation of ``scenario`` at its start posture, t = 0.
    #[new]
    #[pyo3(signature = (scenario, record = true))]
    fn new(scenario: &Bound<'_, PyAny>, record: bool) -> PyResult<Self> {
        let py = scenario.py();
        let scenario = scenario_arg(scenario)?;
        let mut sim = scenario.get().inner.build().map_err(|e| sim_err(py, &e))?;
        sim.set_record(record);
        Ok(Self {
            sim: Mutex::new(sim),
            scenario: scenario.unbind(),
            events_seen: 0,
        })
    }

    /// ``n`` ticks (fewer if the run ends), without the GIL: ``"running"`` or ``"ended"``
    /// (why: :attr:`ended`). With ``until_contact`` no tick follows one that ends in contact
    /// (:attr:`in_contact`), so an agent can stop at the first contact in one call (the
    /// first tick always runs, so that it can back off).
    ///
    /// ``command`` lets the caller (a learning agent, a replay) drive instead of the
    /// behaviours: ``(speed_mps, steer_rad[, yaw_rate_radps])`` or a dict of those keys
    /// (yaw rate 0 when left out) is the coordinated command of every one of the ``n``
    /// ticks. The simulator senses, steers, moves, checks collisions and goals and records
    /// as usual; the behaviour, gain and emotion columns of those ticks are NaN and the
    /// ``cmd.*`` columns hold the command. The coordinator's limits are not applied. (The
    /// core's ``Simulation::step_many``.)
    ///
    /// Raises:
    ///     ScenarioError: a command of the wrong length, an unknown or missing key, a
    ///         non-number, NaN or an infinite value (``field`` names the entry).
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
        let stop = if until_contact {
            StopAt::Contact
        } else {
            StopAt::End
        };
        self.steps(py, n, command, stop).map(outcome_name)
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
        self.steps(py, ticks, None, StopAt::End).map(outcome_name)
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
    ///     ScenarioError: the initial posture now overlaps a moved obstacle
    ///         (``kind == "start_in_collision"``; nothing is reset).
    fn reset(&mut self, py: Python<'_>) -> PyResult<()> {
        self.sim().reset().map_err(|e| sim_err(py, &e))?;
        self.events_seen = 0;
        Ok(())
    }

    /// Places the robot at ``(x_m, y_m, heading_rad)``; also the posture :meth:`reset`
    /// returns to from now on.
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
        self.sim()
            .set_posture(Posture::new(x_m, y_m, heading_rad))
            .map_err(|e| sim_err(py, &e))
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

    /// Each behaviour's gain, ``{name: gain}`` in registration order (of the last tick; the
    /// initial gains before the first).
    #[getter]
    fn gains<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let sim = self.sim_ref();
        let d = PyDict::new(py);
        for (name, gain) in sim
            .recording()
            .behavior_names()
            .iter()
            .zip(sim.control().gains())
        {
            d.set_item(name, gain)?;
        }
        Ok(d)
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

    /// The scenario this simulation was built from (the object given).
    #[getter]
    fn scenario(&self, py: Python<'_>) -> Py<PyScenario> {
        self.scenario.clone_ref(py)
    }

    /// A snapshot of the last tick for drawing.
    ///
    /// Keys: ``t_s``, ``ticks``, ``posture`` ``(x, y, heading)``, ``steer_angles_rad`` [4],
    /// ``wheel_speeds_radps`` [4], ``wheel_torques_nm`` [4], ``twist``,
    /// ``obstacle_sonars`` / ``wall_sonars`` (``[{"name", "range_m", "no_echo", "x_m",
    /// "y_m", "angle_rad" (world), "beam_rad", "max_range_m"}]``), ``goal_index`` and
    /// ``goal`` (position; None without goals), ``gains``, ``emotions``, ``behaviors``
    /// (``{name: {"raw": {...}, "gained": {...}}}``, components None where the behaviour
    /// commands nothing; ``"raw"``/``"gained"`` None before the first tick and after
    /// :meth:`reset`; the same with ``record=False``), ``cmd`` (the coordinated command),
    /// ``events_since_last_state`` and ``ended``. Every number is finite (JSON-ready) except
    /// infinite sonar ranges.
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

    /// A copy of what was recorded so far, as the raw recording dict
    /// (``braitenberg.sim.Simulation.recording`` makes a ``Recording`` of it).
    #[pyo3(name = "_recording_raw")]
    fn recording_raw<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let sim = self.sim_ref();
        recording_dict(py, sim.recording().clone(), self.scenario_ref())
    }

    fn __repr__(&self) -> String {
        let sim = self.sim_ref();
        format!(
            "Simulation(scenario={:?}, t_s={}, ended={:?})",
            self.scenario_ref().name,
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
                format!("{field}: expected a number, got {}", type_name(v)),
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
            .map_err(|_| shape_err(type_name(command)))?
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
