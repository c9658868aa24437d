//! Many runs in parallel (rayon): a list of scenarios, or one scenario swept over a parameter.
//!
//! Results come back in input order, and every run is a pure function of its scenario, so a
//! batch gives the same results on any number of threads.
//!
//! ```no_run
//! use braitenberg_sim::batch;
//! use braitenberg_sim::scenario::Scenario;
//! let base = Scenario::load("scenarios/wall_gain.toml")?;
//! let runs = batch::sweep(&base, "gains.wall_following", &[0.0, 0.5, 1.0, 1.5, 2.0, 2.5])?;
//! for run in runs {
//!     let run = run?;
//!     println!("{}: {} collisions", run.name, run.summary.collisions);
//! }
//! # Ok::<(), braitenberg_sim::SimError>(())
//! ```

use core::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rayon::prelude::*;

use crate::error::SimError;
use crate::recording::{EndReason, Event, Recording, RunSummary};
use crate::scenario::{Document, Scenario};
use crate::simulation::StepOutcome;

/// One finished run.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// The scenario's name.
    pub name: String,
    /// Aggregates.
    pub summary: RunSummary,
    /// Every signal and event.
    pub recording: Recording,
}

/// Builds and runs one scenario to its time limit or end condition.
///
/// # Errors
/// Those of [`Scenario::build`] and [`crate::Simulation::run`].
pub fn run_scenario(scenario: &Scenario) -> Result<RunOutput, SimError> {
    let mut sim = scenario.build()?;
    sim.run()?;
    let recording = sim.take_recording();
    Ok(RunOutput {
        name: scenario.name.clone(),
        summary: recording.summary(),
        recording,
    })
}

/// Progress and cancellation shared between a running batch and whoever watches it (a
/// progress bar, a Ctrl-C handler on another thread).
///
/// ```
/// use braitenberg_sim::batch::{self, BatchWatch};
/// use braitenberg_sim::scenario::Scenario;
/// use braitenberg_sim::TextFormat;
/// let s = Scenario::from_str(
///     "duration_s = 1.0\n[world]\narena = { width_m = 5.0, height_m = 5.0 }\n[robot]\n\
///      start = { x_m = 1.0, y_m = 1.0, heading_deg = 0.0 }\n\
///      [[behaviors]]\ntype = \"wander\"\n[coordinator]\ntype = \"adder\"\n",
///     TextFormat::Toml,
/// )?;
/// let watch = BatchWatch::new();
/// let runs = batch::run_all_watched(None, &[s.clone(), s], &watch)?;
/// assert_eq!(watch.done(), 2);
/// assert!(runs.iter().all(|r| matches!(r, Ok(Some(_)))));
/// # Ok::<(), braitenberg_sim::SimError>(())
/// ```
#[derive(Debug, Default)]
pub struct BatchWatch {
    done: AtomicUsize,
    cancel: AtomicBool,
}

impl BatchWatch {
    /// Nothing done, not cancelled.
    pub fn new() -> Self {
        Self::default()
    }

    /// Runs finished so far (successfully or with an error; cancelled runs do not count).
    pub fn done(&self) -> usize {
        self.done.load(Ordering::Relaxed)
    }

    /// Asks every run of the batch to stop: runs not started are skipped, runs in flight stop
    /// within [`CANCEL_CHECK_TICKS`] ticks; both come back as `Ok(None)`.
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Counts one more run done (for runners outside this module, such as the navigation
    /// benchmark's).
    pub fn count_done(&self) {
        self.done.fetch_add(1, Ordering::Relaxed);
    }

    /// Whether [`BatchWatch::cancel`] was called.
    pub fn is_cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
}

/// How often a watched run looks at its [`BatchWatch`]'s cancel flag \[ticks\].
pub const CANCEL_CHECK_TICKS: u64 = 256;

/// [`run_scenario`] that counts itself done in `watch` and stops when `watch` is cancelled
/// (`Ok(None)`: skipped, or stopped before its end). A run that finishes is bit-identical to
/// [`run_scenario`]'s.
///
/// # Errors
/// As [`run_scenario`].
pub fn run_scenario_watched(
    scenario: &Scenario,
    watch: &BatchWatch,
) -> Result<Option<RunOutput>, SimError> {
    if watch.is_cancelled() {
        return Ok(None);
    }
    let out = (|| {
        let mut sim = scenario.build()?;
        let mut ticks = 0u64;
        loop {
            if let StepOutcome::Ended(_) = sim.step()? {
                break;
            }
            ticks += 1;
            if ticks.is_multiple_of(CANCEL_CHECK_TICKS) && watch.is_cancelled() {
                return Ok(None);
            }
        }
        let recording = sim.take_recording();
        Ok(Some(RunOutput {
            name: scenario.name.clone(),
            summary: recording.summary(),
            recording,
        }))
    })();
    if !matches!(out, Ok(None)) {
        watch.count_done();
    }
    out
}

/// Every scenario through [`run_scenario_watched`] in parallel (on rayon's global pool, or on
/// a pool of `threads`); results in input order.
///
/// # Errors
/// [`SimError::InvalidField`] (`threads`) as [`run_all_on`].
pub fn run_all_watched(
    threads: Option<usize>,
    scenarios: &[Scenario],
    watch: &BatchWatch,
) -> Result<Vec<Result<Option<RunOutput>, SimError>>, SimError> {
    run_all_watched_with(threads, scenarios, watch, Ok)
}

/// [`run_all_watched`] that hands each finished run to `keep` on its worker thread, so a large
/// batch holds only what `keep` returns (a summary, a few signals) instead of every full
/// recording at once.
///
/// # Errors
/// [`SimError::InvalidField`] (`threads`) as [`run_all_on`]; a run's own error, or `keep`'s,
/// in its slot.
pub fn run_all_watched_with<T: Send>(
    threads: Option<usize>,
    scenarios: &[Scenario],
    watch: &BatchWatch,
    keep: impl Fn(RunOutput) -> Result<T, SimError> + Sync + Send,
) -> Result<Vec<Result<Option<T>, SimError>>, SimError> {
    let work = || {
        scenarios
            .par_iter()
            .map(|s| match run_scenario_watched(s, watch) {
                Ok(Some(run)) => keep(run).map(Some),
                Ok(None) => Ok(None),
                Err(e) => Err(e),
            })
            .collect()
    };
    on_threads(threads, work)
}

/// What a batch keeps of a finished run: the summary, the events, and all its signals or the
/// ones asked for (the time `t_s` always). Made on the worker thread, so a large batch never holds
/// every full recording at once.
#[derive(Debug, Clone)]
pub struct Kept {
    /// The run's summary (of the whole recording).
    pub summary: RunSummary,
    /// The signal names kept, in recording order.
    pub names: Vec<String>,
    /// Their columns, one value per tick.
    pub columns: Vec<Vec<f64>>,
    /// Every event.
    pub events: Vec<Event>,
    /// The behaviours' names.
    pub behaviors: Vec<String>,
    /// The emotions' names.
    pub emotions: Vec<String>,
    /// Why the run ended.
    pub end: EndReason,
}

impl Kept {
    /// Everything of `rec`, with its `summary`.
    pub fn whole(summary: RunSummary, rec: Recording) -> Self {
        // moved, not copied: a batch of long runs hands over every event and column once
        let p = rec.into_parts();
        Self {
            summary,
            names: p.names,
            columns: p.columns,
            events: p.events,
            behaviors: p.behaviors,
            emotions: p.emotions,
            end: p.end,
        }
    }

    /// `signals`: `None` keeps every signal; `Some(names)` keeps `t_s` and those (each
    /// must exist); `Some([])` keeps `t_s` only.
    ///
    /// # Errors
    /// [`SimError::InvalidField`] (`signals`) naming a signal the run does not have.
    pub fn of(run: RunOutput, signals: Option<&[String]>) -> Result<Self, SimError> {
        let mut k = Self::whole(run.summary, run.recording);
        if let Some(wanted) = signals {
            for w in wanted {
                if !k.names.iter().any(|n| n == w) {
                    return Err(SimError::field(
                        "signals",
                        format!(
                            "{w:?} is not a signal of {:?}; its signals are {}",
                            run.name,
                            k.names.join(", ")
                        ),
                    ));
                }
            }
            // the time column (`t_s`, always the first) stays
            let (names, columns): (Vec<String>, Vec<Vec<f64>>) = k
                .names
                .into_iter()
                .zip(k.columns)
                .enumerate()
                .filter(|(i, (n, _))| *i == 0 || wanted.iter().any(|w| w == n))
                .map(|(_, nc)| nc)
                .unzip();
            k.names = names;
            k.columns = columns;
        }
        Ok(k)
    }
}

/// Runs every scenario on rayon's global pool; results in input order.
pub fn run_all(scenarios: &[Scenario]) -> Vec<Result<RunOutput, SimError>> {
    scenarios.par_iter().map(run_scenario).collect()
}

/// Runs every scenario on a dedicated pool of `threads` threads (1 = sequential on one
/// worker); results in input order.
///
/// # Errors
/// [`SimError::InvalidField`] (`threads`) when `threads` is 0 or the pool cannot be created.
pub fn run_all_on(
    threads: usize,
    scenarios: &[Scenario],
) -> Result<Vec<Result<RunOutput, SimError>>, SimError> {
    on_pool(threads, || run_all(scenarios))
}

/// Runs `work` on a dedicated pool of `threads` threads (rayon's parallel iterators inside it
/// use that pool).
///
/// # Errors
/// [`SimError::InvalidField`] (`threads`) when `threads` is 0 or the pool cannot be created.
pub fn on_pool<R: Send>(threads: usize, work: impl FnOnce() -> R + Send) -> Result<R, SimError> {
    if threads == 0 {
        return Err(SimError::field("threads", "must be >= 1"));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| SimError::field("threads", e.to_string()))?;
    Ok(pool.install(work))
}

/// Runs `work` on `threads` threads: a dedicated pool of that many ([`on_pool`]), or rayon's
/// global pool (one thread per core) for `None`.
///
/// ```
/// use braitenberg_sim::batch::on_threads;
/// assert_eq!(on_threads(None, || 1 + 1)?, 2);
/// assert_eq!(on_threads(Some(2), rayon::current_num_threads)?, 2);
/// assert!(on_threads(Some(0), || ()).is_err());
/// # Ok::<(), braitenberg_sim::SimError>(())
/// ```
///
/// # Errors
/// [`SimError::InvalidField`] (`threads`) as [`on_pool`].
pub fn on_threads<R: Send>(
    threads: Option<usize>,
    work: impl FnOnce() -> R + Send,
) -> Result<R, SimError> {
    match threads {
        None => Ok(work()),
        Some(t) => on_pool(t, work),
    }
}

/// A copy of `base` with the value at `path` replaced.
///
/// `path` is a dotted path into the scenario's JSON form, list entries by index:
/// `gains.wall_following`, `seed`, `duration_s`, `world.obstacles.0.at_m.1`,
/// `behaviors.2.seed`. An index may also be written in brackets, `behaviors[2].seed`,
/// `world.obstacles[0].at_m[1]` (the same path: every `[` reads as `.` and every `]` is
/// dropped). Keys that do not exist yet are created in tables (so a gain may be set for a
/// behaviour that had the default 1). A whole float (`3.0`, what numpy sweeps give) also
/// fits an integer parameter (`seed`).
///
/// ```
/// use braitenberg_sim::{batch, Scenario, TextFormat};
/// let base = Scenario::from_str(
///     "[world]\n[robot]\nstart = { x_m = 1.0, y_m = 1.0 }\n[[behaviors]]\ntype = \"wander\"\n",
///     TextFormat::Toml,
/// )?;
/// let s = batch::with_param(&base, "seed", serde_json::json!(7.0))?;
/// assert_eq!(s.seed, 7);
/// let e = batch::with_param(&base, "behaviors[3].seed", 1.into()).unwrap_err();
/// assert!(e.to_string().starts_with("behaviors[3].seed: index 3 past the end"), "{e}");
/// # Ok::<(), braitenberg_sim::SimError>(())
/// ```
///
/// # Errors
/// [`SimError::InvalidField`] naming `path` (as given) when it runs through a non-table or
/// past the end of a list, or the changed scenario no longer deserializes (with a whole
/// float, the error of the float).
pub fn with_param(
    base: &Scenario,
    path: &str,
    value: serde_json::Value,
) -> Result<Scenario, SimError> {
    let whole = value
        .as_f64()
        .filter(|x| value.is_f64() && x.fract() == 0.0 && x.abs() < 9.0e15);
    match set_param(base, path, value) {
        // An integer parameter (`seed`, `behaviors.2.seed`) given as a whole float.
        Err(e) if whole.is_some() => {
            let as_int = serde_json::Value::from(whole.unwrap_or_default() as i64);
            set_param(base, path, as_int).map_err(|_| e)
        }
        other => other,
    }
}

/// [`with_param`] with a [`Document`] value (what a Python value deserializes to): a NaN or
/// infinite number in it is refused naming its path (`path` itself, or `path[1]` inside a
/// list), as the text formats refuse theirs, instead of becoming a JSON `null`.
///
/// ```
/// use braitenberg_sim::{batch, Scenario, TextFormat};
/// use braitenberg_sim::scenario::Document;
/// let base = Scenario::from_str(
///     "[world]\n[robot]\nstart = { x_m = 1.0, y_m = 1.0 }\n[[behaviors]]\ntype = \"wander\"\n",
///     TextFormat::Toml,
/// )?;
/// assert_eq!(batch::with_document(&base, "dt_s", &Document::from(0.02))?.dt_s, 0.02);
/// let e = batch::with_document(&base, "dt_s", &Document::from(f64::NAN)).unwrap_err();
/// assert_eq!(e.to_string(), "dt_s: must be finite (got NaN)");
/// # Ok::<(), braitenberg_sim::SimError>(())
/// ```
///
/// # Errors
/// [`SimError::InvalidField`] naming the non-finite number; otherwise as [`with_param`].
pub fn with_document(base: &Scenario, path: &str, value: &Document) -> Result<Scenario, SimError> {
    with_param(base, path, value.to_json(path)?)
}

/// `base` with every `(path, value)` of `overrides` applied in order ([`with_document`]),
/// then validated ([`Scenario::validate`]): what Python's `Scenario.with_overrides` returns.
///
/// # Errors
/// The first override's error (as [`with_document`]), then the changed scenario's own.
pub fn with_overrides<'a>(
    base: &Scenario,
    overrides: impl IntoIterator<Item = (&'a str, &'a Document)>,
) -> Result<Scenario, SimError> {
    let mut s = base.clone();
    for (path, value) in overrides {
        s = with_document(&s, path, value)?;
    }
    s.validate()?;
    Ok(s)
}

fn set_param(base: &Scenario, path: &str, value: serde_json::Value) -> Result<Scenario, SimError> {
    let bad = |why: String| SimError::field(path, why);
    let mut doc = serde_json::to_value(base).map_err(|e| bad(e.to_string()))?;
    let mut node = &mut doc;
    let dotted = path.replace('[', ".").replace(']', "");
    let keys: Vec<&str> = dotted.split('.').collect();
    for (i, key) in keys.iter().enumerate() {
        let last = i + 1 == keys.len();
        node = match node {
            serde_json::Value::Object(map) => {
                if last {
                    map.insert((*key).to_string(), value);
                    break;
                }
                map.entry((*key).to_string())
                    .or_insert_with(|| serde_json::Value::Object(serde_json::Map::new()))
            }
            serde_json::Value::Array(list) => {
                let k: usize = key
                    .parse()
                    .map_err(|_| bad(format!("{key:?} is not a list index")))?;
                let n = list.len();
                let slot = list
                    .get_mut(k)
                    .ok_or_else(|| bad(format!("index {k} past the end (length {n})")))?;
                if last {
                    *slot = value;
                    break;
                }
                slot
            }
            other => return Err(bad(format!("{key:?} is inside a non-table value {other}"))),
        };
    }
    serde_json::from_value(doc).map_err(|e| bad(e.to_string()))
}

/// The scenarios of a sweep: `base` with `path` set to each value; names get `path=value`.
/// Whole values also fit integer parameters (`seed`), as in [`with_param`].
///
/// # Errors
/// As [`with_document`] (a NaN or infinite value is refused naming `path`).
pub fn sweep_scenarios(
    base: &Scenario,
    path: &str,
    values: &[f64],
) -> Result<Vec<Scenario>, SimError> {
    values
        .iter()
        .map(|&v| {
            let mut s = with_document(base, path, &Document::from(v))?;
            s.name = format!("{} [{path}={v}]", base.name);
            Ok(s)
        })
        .collect()
}

/// Runs `base` once per value of the parameter at `path`, in parallel; results in the order of
/// `values`.
///
/// # Errors
/// As [`with_param`] (before anything runs); each run's own error is in its slot.
pub fn sweep(
    base: &Scenario,
    path: &str,
    values: &[f64],
) -> Result<Vec<Result<RunOutput, SimError>>, SimError> {
    Ok(run_all(&sweep_scenarios(base, path, values)?))
}

/// The scenarios of a parameter grid: every combination of the axes' values (the last axis
/// varies fastest); names get `path=value` for each axis.
///
/// ```
/// use braitenberg_sim::batch;
/// use braitenberg_sim::scenario::Scenario;
/// use braitenberg_sim::TextFormat;
/// let base = Scenario::from_str(
///     "[world]\n[robot]\nstart = { x_m = 1.0, y_m = 1.0 }\n[[behaviors]]\ntype = \"wander\"\n",
///     TextFormat::Toml,
/// )?;
/// let grid = batch::grid_scenarios(&base, &[("gains.wander", &[0.2, 0.4]), ("seed", &[1.0, 2.0, 3.0])])?;
/// assert_eq!(grid.len(), 6);
/// assert_eq!(grid[4].seed, 2);
/// assert_eq!(grid[4].gains["wander"], 0.4);
/// assert!(grid[4].name.ends_with("[gains.wander=0.4] [seed=2]"));
/// # Ok::<(), braitenberg_sim::SimError>(())
/// ```
///
/// # Errors
/// As [`with_param`].
pub fn grid_scenarios(base: &Scenario, axes: &[(&str, &[f64])]) -> Result<Vec<Scenario>, SimError> {
    let mut out = vec![base.clone()];
    for (path, values) in axes {
        let mut next = Vec::with_capacity(out.len() * values.len());
        for s in &out {
            next.extend(sweep_scenarios(s, path, values)?);
        }
        out = next;
    }
    Ok(out)
}

/// Runs every combination of a parameter grid in parallel; results in
/// [`grid_scenarios`] order.
///
/// # Errors
/// As [`with_param`] (before anything runs); each run's own error is in its slot.
pub fn grid(
    base: &Scenario,
    axes: &[(&str, &[f64])],
) -> Result<Vec<Result<RunOutput, SimError>>, SimError> {
    Ok(run_all(&grid_scenarios(base, axes)?))
}

/// Runs `base` once per seed, in parallel; results in the order of `seeds`.
pub fn seeds(base: &Scenario, seeds: &[u64]) -> Vec<Result<RunOutput, SimError>> {
    let scenarios: Vec<Scenario> = seeds
        .iter()
        .map(|&s| {
            let mut c = base.clone();
            c.seed = s;
            c.name = format!("{} [seed={s}]", base.name);
            c
        })
        .collect();
    run_all(&scenarios)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::format::TextFormat;

    fn base() -> Scenario {
        Scenario::from_str(
            "[world]\n[robot]\nstart = { x_m = 1.0, y_m = 1.0 }\n\
             [[behaviors]]\ntype = \"wander\"\n[[behaviors]]\ntype = \"wander\"\n",
            TextFormat::Toml,
        )
        .unwrap()
    }

    #[test]
    fn bracket_and_dotted_indexes_are_one_path() {
        let b = base();
        let dotted = with_param(&b, "behaviors.1.seed", 5.into()).unwrap();
        let bracketed = with_param(&b, "behaviors[1].seed", 5.into()).unwrap();
        assert_eq!(dotted, bracketed);
        let e = with_param(&b, "behaviors[9].seed", 5.into()).unwrap_err();
        assert!(
            matches!(&e, SimError::InvalidField { field, reason }
                if field == "behaviors[9].seed" && reason.contains("past the end")),
            "{e}"
        );
    }

    #[test]
    fn whole_floats_fit_integers_and_fractions_keep_their_error() {
        let b = base();
        assert_eq!(
            with_param(&b, "seed", serde_json::json!(3.0)).unwrap().seed,
            3
        );
        let e = with_param(&b, "seed", serde_json::json!(3.5)).unwrap_err();
        assert!(
            matches!(&e, SimError::InvalidField { field, reason }
                if field == "seed" && reason.contains("invalid type")),
            "{e}"
        );
        // a whole float that fits no integer either keeps the float's error
        let e = with_param(&b, "name", serde_json::json!(2.0)).unwrap_err();
        assert!(e.to_string().contains("floating point `2.0`"), "{e}");
        let names: Vec<u64> = sweep_scenarios(&b, "seed", &[1.0, 2.0])
            .unwrap()
            .iter()
            .map(|s| s.seed)
            .collect();
        assert_eq!(names, [1, 2]);
    }

    #[test]
    fn documents_refuse_non_finite_numbers_naming_their_path() {
        use serde::Deserialize;
        use serde::de::value::{Error, SeqDeserializer};
        let b = base();
        // An optional float: NaN used to become a JSON null, read as "not given".
        let e = with_document(&b, "robot.start.heading_rad", &f64::NAN.into()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "robot.start.heading_rad: must be finite (got NaN)"
        );
        let pair = Document::deserialize(SeqDeserializer::<_, Error>::new(
            [1.5, f64::NEG_INFINITY].into_iter(),
        ))
        .unwrap();
        let e = with_document(&b, "world.obstacles[0].at_m", &pair).unwrap_err();
        assert!(
            matches!(&e, SimError::InvalidField { field, reason }
                if field == "world.obstacles[0].at_m[1]" && reason == "must be finite (got -inf)"),
            "{e}"
        );
        let e = sweep_scenarios(&b, "duration_s", &[1.0, f64::INFINITY]).unwrap_err();
        assert_eq!(e.to_string(), "duration_s: must be finite (got inf)");
        // Overrides apply in order, then the result is validated (`base` repeats a name).
        let (seed, dt) = (Document::from(4.0), Document::from(0.0));
        let e = with_overrides(&b, [("seed", &seed)]).unwrap_err();
        assert!(
            e.to_string().starts_with("behaviors[1].name: duplicate"),
            "{e}"
        );
        let one = Scenario::from_str(
            "[world]\n[robot]\nstart = { x_m = 1.0, y_m = 1.0 }\n[[behaviors]]\ntype = \"wander\"\n",
            TextFormat::Toml,
        )
        .unwrap();
        let s = with_overrides(&one, [("seed", &seed)]).unwrap();
        assert_eq!((s.seed, one.seed), (4, 0));
        let e = with_overrides(&one, [("seed", &seed), ("dt_s", &dt)]).unwrap_err();
        assert!(
            e.to_string().starts_with("dt_s: must be finite and > 0"),
            "{e}"
        );
    }

    #[test]
    fn on_threads_sizes_the_pool() {
        assert_eq!(on_threads(Some(3), rayon::current_num_threads).unwrap(), 3);
        assert!(on_threads(Some(0), || ()).is_err());
    }
}
