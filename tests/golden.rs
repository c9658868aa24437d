//! Golden recordings: every scenario in `scenarios/*.toml` (the thesis's, the Braitenberg
//! vehicles and the navigation preset), run to its end, must give
//! the recording whose hashes are committed in `tests/golden/`, bit for bit.
//!
//! # Why bit-identical
//!
//! Every transcendental function on the simulation path (sin, cos, atan2, exp, hypot, ...) goes
//! through `libm`, a pure-Rust port of musl's maths library, in every crate below the simulator
//! (`braitenberg-fuzzy`, `-robot` and `-control` are built with their `libm` feature, and libm
//! wins over their `std` feature when both are on). The rest is IEEE 754 arithmetic that Rust
//! does not reassociate or fuse. So a recording does not depend on the platform's C maths
//! library, the operating system, the CPU or the float backend the lower crates are built
//! with: the same scenario gives the same bits everywhere. This test pins those bits, and
//! `make test` runs it twice, once with and once without the crates' std backend
//! (`--features std-float`), against the same committed hashes.
//!
//! The hash is FNV-1a 64, written here, over every signal name in column order, every value's
//! `f64::to_bits` (NaN canonicalised, see [`value_bits`]), every event and the summary's
//! fields; not `std`'s `DefaultHasher`, whose algorithm may change between Rust releases.
//! `tests/golden/recordings.txt` holds one line per scenario (`file_name hash_hex ticks
//! columns`); `tests/golden/columns.txt` one line per column (`file_name column hash_hex`,
//! plus the pseudo-columns `#events` and `#summary`), so a failure names the first column that
//! differs.
//!
//! # Re-blessing
//!
//! A change that is meant to change the behaviour (a new drive limit, a filter, a rule) changes
//! the recordings; check it with the other tests, then rewrite both files and commit them:
//!
//! ```text
//! BLESS=1 cargo test -p braitenberg-e2e --test golden
//! ```
#![allow(clippy::print_stderr, missing_docs)]

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};

use braitenberg_sim::ObjectId;
use braitenberg_sim::batch::{RunOutput, run_scenario};
use braitenberg_sim::recording::{EndReason, EventKind, Recording, RunSummary};
use braitenberg_sim::scenario::Scenario;

/// The thesis scenarios, every file of `scenarios/` (the test fails if the directory differs).
const SCENARIOS: [&str; 11] = [
    "avoid_gain.toml",
    "blind_spot.toml",
    "emotions.toml",
    "goal_around_obstacle.toml",
    "goal_loop.toml",
    "navigate.toml",
    "subsumption_problem.toml",
    "vehicles.toml",
    "wall_following.toml",
    "wall_gain.toml",
    "wander_gain.toml",
];

const RECORDINGS: &str = "golden/recordings.txt";
const COLUMNS: &str = "golden/columns.txt";
const BLESS_HINT: &str = "if the change is intended, re-bless: \
     BLESS=1 cargo test -p braitenberg-e2e --test golden";

/// FNV-1a, 64 bits: a fixed, documented algorithm, so the hashes mean the same on every
/// platform and toolchain.
#[derive(Clone, Copy)]
struct Fnv1a(u64);

impl Fnv1a {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;

    fn new() -> Self {
        Self(Self::OFFSET)
    }

    fn bytes(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(Self::PRIME);
        }
    }

    fn u64(&mut self, v: u64) {
        self.bytes(&v.to_le_bytes());
    }

    fn usize(&mut self, v: usize) {
        self.u64(v as u64);
    }

    fn f64(&mut self, v: f64) {
        self.u64(value_bits(v));
    }

    fn opt_f64(&mut self, v: Option<f64>) {
        match v {
            None => self.u64(0),
            Some(v) => {
                self.u64(1);
                self.f64(v);
            }
        }
    }

    /// A length-prefixed string (so `"ab","c"` and `"a","bc"` differ).
    fn str(&mut self, s: &str) {
        self.usize(s.len());
        self.bytes(s.as_bytes());
    }
}

/// `v.to_bits()`, except that every NaN is the canonical quiet NaN: IEEE 754 and Rust leave the
/// sign and payload of a NaN that an operation produces unspecified (x86 makes `0.0 / 0.0`
/// negative, aarch64 positive), while a NaN in a recording only means "no value".
fn value_bits(v: f64) -> u64 {
    if v.is_nan() {
        f64::NAN.to_bits()
    } else {
        v.to_bits()
    }
}

fn column_hash(name: &str, values: &[f64]) -> u64 {
    let mut h = Fnv1a::new();
    h.str(name);
    h.usize(values.len());
    for &v in values {
        h.f64(v);
    }
    h.0
}

fn events_hash(rec: &Recording) -> u64 {
    let mut h = Fnv1a::new();
    h.usize(rec.events().len());
    for e in rec.events() {
        h.f64(e.t_s);
        match e.kind {
            EventKind::Collision {
                at_m,
                robot_m,
                object,
            } => {
                h.u64(0);
                for &v in at_m.iter().chain(&robot_m) {
                    h.f64(v);
                }
                match object {
                    ObjectId::Wall { index, segment } => {
                        h.u64(0);
                        h.u64(index.into());
                        h.u64(segment.into());
                    }
                    ObjectId::Obstacle { index } => {
                        h.u64(1);
                        h.u64(index.into());
                    }
                }
            }
            EventKind::GoalReached { goal, at_m } => {
                h.u64(1);
                h.usize(goal);
                for &v in &at_m {
                    h.f64(v);
                }
            }
            EventKind::EmotionSwitch { emotion } => {
                h.u64(2);
                h.usize(emotion);
            }
        }
    }
    h.0
}

/// Every field of the summary (destructured without `..`: a new field does not compile until
/// it is hashed here too).
fn summary_hash(s: &RunSummary) -> u64 {
    let RunSummary {
        ticks,
        duration_s,
        end,
        collisions,
        first_collision_s,
        goals_reached,
        first_goal_s,
        emotion_activations,
        min_clearance_m,
        min_obstacle_clearance_m,
        mean_wall_clearance_m,
        distance_m,
        energy_j,
        peak_wheel_torque_nm,
        steer_reversals_per_s,
        wheel_reversals_per_s,
        final_posture,
    } = s;
    let mut h = Fnv1a::new();
    h.usize(*ticks);
    h.f64(*duration_s);
    h.u64(match end {
        EndReason::TimeLimit => 0,
        EndReason::Collision => 1,
        EndReason::GoalsReached => 2,
        EndReason::Running => 3,
    });
    h.usize(*collisions);
    h.opt_f64(*first_collision_s);
    h.usize(*goals_reached);
    h.opt_f64(*first_goal_s);
    h.usize(emotion_activations.len());
    for (name, &n) in emotion_activations {
        h.str(name);
        h.usize(n);
    }
    for v in [
        *min_clearance_m,
        *min_obstacle_clearance_m,
        *mean_wall_clearance_m,
        *distance_m,
        *energy_j,
        *peak_wheel_torque_nm,
        *steer_reversals_per_s,
        *wheel_reversals_per_s,
        final_posture.x_m,
        final_posture.y_m,
        final_posture.heading_rad,
    ] {
        h.f64(v);
    }
    h.0
}

/// One scenario's hashes.
struct Golden {
    file: String,
    ticks: usize,
    /// Every column in recording order, then `#events` and `#summary`.
    parts: Vec<(String, u64)>,
    /// Over everything: the column count, then each part's name and hash in order.
    total: u64,
}

impl Golden {
    fn of(file: &str, run: &RunOutput) -> Self {
        let rec = &run.recording;
        let mut parts: Vec<(String, u64)> = rec
            .names()
            .iter()
            .zip(rec.columns())
            .map(|(name, values)| (name.clone(), column_hash(name, values)))
            .collect();
        parts.push(("#events".into(), events_hash(rec)));
        parts.push(("#summary".into(), summary_hash(&run.summary)));
        let mut h = Fnv1a::new();
        h.usize(rec.names().len());
        for (name, hash) in &parts {
            h.str(name);
            h.u64(*hash);
        }
        Self {
            file: file.into(),
            ticks: rec.len(),
            parts,
            total: h.0,
        }
    }

    fn columns(&self) -> usize {
        self.parts.len() - 2
    }

    fn recordings_line(&self) -> String {
        format!(
            "{} {:016x} {} {}",
            self.file,
            self.total,
            self.ticks,
            self.columns()
        )
    }
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn run(file: &str) -> Golden {
    let path = root().join("..").join("scenarios").join(file);
    let scenario = Scenario::load(&path).unwrap_or_else(|e| panic!("{file}: {e}"));
    let out = run_scenario(&scenario).unwrap_or_else(|e| panic!("{file}: {e}"));
    Golden::of(file, &out)
}

/// `file_name hash ticks columns` per scenario.
fn read_recordings(path: &Path) -> BTreeMap<String, (String, String, String)> {
    let text = fs::read_to_string(path).unwrap_or_else(|e| {
        panic!(
            "{}: {e}; create it with: BLESS=1 cargo test -p braitenberg-e2e --test golden",
            path.display()
        )
    });
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            assert_eq!(f.len(), 4, "{}: bad line {l:?}", path.display());
            (f[0].into(), (f[1].into(), f[2].into(), f[3].into()))
        })
        .collect()
}

/// `file_name column hash` per column; per scenario in file order.
fn read_columns(path: &Path) -> BTreeMap<String, Vec<(String, String)>> {
    let text = fs::read_to_string(path).unwrap_or_else(|e| {
        panic!(
            "{}: {e}; create it with: BLESS=1 cargo test -p braitenberg-e2e --test golden",
            path.display()
        )
    });
    let mut out: BTreeMap<String, Vec<(String, String)>> = BTreeMap::new();
    for l in text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
    {
        let (file, rest) = l
            .split_once(' ')
            .unwrap_or_else(|| panic!("{}: bad line {l:?}", path.display()));
        let (column, hash) = rest
            .rsplit_once(' ')
            .unwrap_or_else(|| panic!("{}: bad line {l:?}", path.display()));
        out.entry(file.into())
            .or_default()
            .push((column.into(), hash.into()));
    }
    out
}

fn bless(goldens: &[Golden]) {
    let mut rec = String::from(
        "# Golden recordings (tests/golden.rs): file_name fnv1a64_hex ticks columns.\n\
         # Regenerate after an intended change: BLESS=1 cargo test -p braitenberg-e2e --test golden\n",
    );
    let mut col = String::from(
        "# Per-column hashes of the golden recordings (tests/golden.rs): file_name column fnv1a64_hex.\n\
         # Regenerate after an intended change: BLESS=1 cargo test -p braitenberg-e2e --test golden\n",
    );
    for g in goldens {
        rec.push_str(&g.recordings_line());
        rec.push('\n');
        for (name, hash) in &g.parts {
            let _ = writeln!(col, "{} {name} {hash:016x}", g.file);
        }
    }
    fs::create_dir_all(root().join("golden")).expect("create tests/golden");
    fs::write(root().join(RECORDINGS), rec).expect("write recordings.txt");
    fs::write(root().join(COLUMNS), col).expect("write columns.txt");
    eprintln!(
        "blessed {} scenarios into tests/{RECORDINGS} and tests/{COLUMNS}",
        goldens.len()
    );
}

/// What differs between a run and its committed hashes, or `None`.
fn compare(
    g: &Golden,
    recordings: &BTreeMap<String, (String, String, String)>,
    columns: &BTreeMap<String, Vec<(String, String)>>,
) -> Option<String> {
    let Some((hash, ticks, ncols)) = recordings.get(&g.file) else {
        return Some(format!("{}: not in tests/{RECORDINGS}", g.file));
    };
    let now = (
        format!("{:016x}", g.total),
        g.ticks.to_string(),
        g.columns().to_string(),
    );
    if (hash, ticks, ncols) == (&now.0, &now.1, &now.2) {
        return None;
    }
    let mut why = format!(
        "{}: hash {} (committed {hash}), {} ticks (committed {ticks}), {} columns (committed {ncols})",
        g.file, now.0, now.1, now.2
    );
    let committed = columns.get(&g.file).map_or(&[][..], Vec::as_slice);
    let first = g.parts.iter().enumerate().find_map(|(i, (name, hash))| {
        let hex = format!("{hash:016x}");
        match committed.get(i) {
            Some((c, h)) if c == name && *h == hex => None,
            Some((c, h)) if c == name => Some(format!(
                "first differing column: {name} (column {i}: {hex}, committed {h})"
            )),
            Some((c, _)) => Some(format!(
                "first differing column: {name} (column {i}; committed has {c} there)"
            )),
            None => Some(format!(
                "first differing column: {name} (column {i}; not in tests/{COLUMNS})"
            )),
        }
    });
    let _ = write!(
        why,
        "\n    {}",
        first.unwrap_or_else(|| format!(
            "every column hash matches tests/{COLUMNS}; it is stale against tests/{RECORDINGS}"
        ))
    );
    Some(why)
}

#[test]
fn recordings_match_the_committed_hashes() {
    let mut files: Vec<String> = fs::read_dir(root().join("../scenarios"))
        .expect("scenarios/")
        .map(|e| e.expect("scenarios/ entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| {
            p.file_name()
                .expect("a file")
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    files.sort();
    assert_eq!(
        files, SCENARIOS,
        "scenarios/*.toml changed: list every scenario in SCENARIOS (tests/golden.rs)"
    );

    // One thread per scenario (each run is a pure function of its file).
    let goldens: Vec<Golden> = std::thread::scope(|s| {
        let handles: Vec<_> = SCENARIOS.iter().map(|&f| s.spawn(move || run(f))).collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("scenario run panicked"))
            .collect()
    });

    if std::env::var("BLESS").is_ok_and(|v| v == "1") {
        bless(&goldens);
        return;
    }

    let recordings = read_recordings(&root().join(RECORDINGS));
    let columns = read_columns(&root().join(COLUMNS));
    let mut failures: Vec<String> = goldens
        .iter()
        .filter_map(|g| compare(g, &recordings, &columns))
        .collect();
    for stale in recordings
        .keys()
        .filter(|k| !SCENARIOS.contains(&k.as_str()))
    {
        failures.push(format!(
            "{stale}: in tests/{RECORDINGS} but not a scenario any more"
        ));
    }
    assert!(
        failures.is_empty(),
        "{} of {} recordings differ from the committed hashes (lower crates' std features {}):\n  {}\n{BLESS_HINT}",
        failures.len(),
        SCENARIOS.len(),
        if cfg!(feature = "std-float") {
            "on"
        } else {
            "off"
        },
        failures.join("\n  ")
    );
}
