//! Replays the scenario fuzzing corpus without fuzzing: every file under `fuzz/corpus/` and
//! `fuzz/artifacts/` (inputs that once crashed the target, kept after the fix), and every
//! shipped scenario, goes through the `scenario` fuzz target's checks in all three formats
//! (no panic, errors with messages, written scenarios that read back equal, builds and a few
//! ticks with finite postures).
#![allow(unreachable_pub, dead_code, clippy::missing_panics_doc)]

use std::path::{Path, PathBuf};

#[path = "../fuzz/src/lib.rs"]
mod check;

/// Replays every file under `dir`; returns (files, files that read in some format).
fn replay(dir: &Path) -> (usize, usize) {
    let files = braitenberg_test_support::files_under(dir);
    let mut read = 0;
    for path in &files {
        let data = std::fs::read(path).unwrap();
        let text = String::from_utf8_lossy(&data).into_owned();
        let mut any = false;
        for format in check::FORMATS {
            let outcome = std::panic::catch_unwind(|| check::check_format(&text, format));
            let ok = outcome.unwrap_or_else(|_| {
                panic!("{} as {format} failed (message above)", path.display())
            });
            any |= ok;
        }
        read += usize::from(any);
    }
    eprintln!("{}: {} files, {read} read", dir.display(), files.len());
    (files.len(), read)
}

fn crate_dir(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// The committed corpus: the shipped scenarios in all three formats and what fuzzing added.
#[test]
fn scenario_fuzz_corpus_replays() {
    let (n, read) = replay(&crate_dir("fuzz/corpus"));
    assert!(n >= 33, "only {n} corpus files under fuzz/corpus");
    assert!(
        read >= 33,
        "only {read} of {n} corpus files read as scenarios"
    );
}

/// Every input that once crashed the target.
#[test]
fn fixed_scenario_crashes_stay_fixed() {
    let (n, _) = replay(&crate_dir("fuzz/artifacts"));
    assert!(
        n >= 1,
        "the fixed crash inputs are committed under fuzz/artifacts"
    );
}

/// Every shipped scenario passes the checks (and reads: it is the corpus's seed).
#[test]
fn shipped_scenarios_pass_the_fuzz_checks() {
    let (n, read) = replay(&crate_dir("../../scenarios"));
    assert!(n >= 11 && read == n - usize::from(crate_dir("../../scenarios/README.md").exists()));
}
