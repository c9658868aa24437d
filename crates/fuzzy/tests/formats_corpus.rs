//! Replays the fuzzing corpus without fuzzing: every file under `fuzz/corpus/` and
//! `fuzz/artifacts/` (inputs that once crashed a reader, kept after the fix), and every shipped
//! file under `data/`, goes through all three readers with the fuzz targets' checks (no panic,
//! well-formed errors, and a round trip through every writer that reads back to the same
//! definition and the same outputs).
#![cfg(feature = "std")]
#![allow(unreachable_pub, clippy::missing_panics_doc)]

use std::path::{Path, PathBuf};

#[path = "../fuzz/src/lib.rs"]
mod check;

fn crate_dir(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// Replays every file under `dir`; returns (files, files that some reader accepts).
fn replay(dir: &str) -> (usize, usize) {
    let files = braitenberg_test_support::files_under(&crate_dir(dir));
    let mut accepted = 0;
    for path in &files {
        let data = std::fs::read(path).unwrap();
        let text = String::from_utf8_lossy(&data);
        if check::FORMATS.iter().any(|f| f.read(&text).is_ok()) {
            accepted += 1;
        }
        for format in check::FORMATS {
            let outcome = std::panic::catch_unwind(|| check::check(format, &data));
            assert!(
                outcome.is_ok(),
                "{} through the {} reader failed (message above)",
                path.display(),
                check::name(format)
            );
        }
    }
    eprintln!(
        "{dir}: {} files, {accepted} read by some reader",
        files.len()
    );
    (files.len(), accepted)
}

/// Every committed corpus file of every target, through every reader.
#[test]
fn fuzz_corpus_replays_through_every_reader() {
    let (n, accepted) = replay("fuzz/corpus");
    // The three targets' minimised corpora are committed (a few hundred files each), and many
    // of them are valid systems, so the round trips run too.
    assert!(n >= 300, "only {n} corpus files under fuzz/corpus");
    assert!(accepted >= 50, "only {accepted} of {n} corpus files read");
}

/// Every input that once crashed a fuzz target, through every reader.
#[test]
fn fixed_crashes_stay_fixed() {
    let (n, _) = replay("fuzz/artifacts");
    assert!(
        n >= 1,
        "the fixed crash inputs are committed under fuzz/artifacts"
    );
}

/// The shipped files (thesis systems, examples, fuzzylite's examples) pass the same checks.
#[test]
fn shipped_files_pass_the_fuzz_checks() {
    let (n, accepted) = replay("data");
    assert!(n >= 100, "only {n} files under data/");
    assert!(
        accepted >= 80,
        "only {accepted} of {n} files under data/ read"
    );
}

/// Crash found by the `fis` target (`artifacts/fis/crash-1298c341...`): a section header after
/// non-ASCII text gave a column counted in bytes, past the end of the line. Columns count
/// characters.
#[test]
fn fis_columns_count_characters_not_bytes() {
    use braitenberg_fuzzy::formats::fis;
    let e = fis::read("[S[\u{fffd}\u{fffd}\u{fffd}[Input1]]").unwrap_err();
    assert_eq!((e.line, e.column), (1, 15), "{e}");
    let e = fis::read("[System]\nName='\u{e9}\u{e9}' x\n").unwrap_err();
    assert_eq!(e.line, 2, "{e}");
    let e = fis::read("\u{3000}[System] x").unwrap_err();
    assert_eq!((e.line, e.column), (1, 10), "{e}");
}

/// Crash found by the `fis` target (`artifacts/fis/crash-ea133362...`): a MATLAB system name with
/// leading tabs (`Name='\t\ttipper'`) was written to FLL as `Engine: \t\ttipper`, which reads
/// back as `tipper`. The FLL writer now refuses names it cannot keep.
#[test]
fn fll_writer_refuses_names_it_would_trim() {
    use braitenberg_fuzzy::formats::{ErrorKind, fis, fll};
    let text = std::fs::read_to_string(crate_dir("data/examples/tipper.fis")).unwrap();
    for name in ["\t\ttipper", "tipper ", " tipper"] {
        let def = fis::read(&text.replace("Name='tipper'", &format!("Name='{name}'"))).unwrap();
        assert_eq!(&*def.name, name);
        let e = fll::write(&def).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Unsupported, "{e}");
        assert!(e.to_string().contains("system name"), "{e}");
    }
    let def = fis::read(&text.replace("Name='tipper'", "Name='the tipper'")).unwrap();
    let back = fll::read(&fll::write(&def).unwrap()).unwrap();
    assert_eq!(&*back.name, "the tipper");
}

/// Crash found by the `fll` target (`artifacts/fll/crash-0da4227c...`): with an input variable
/// after an output, an output's `Linear` term with too few coefficients was reported at line 0
/// (the term lines were looked up as if every input came first). The error names its line.
#[test]
fn fll_linear_coefficient_errors_name_their_line_when_inputs_follow_outputs() {
    use braitenberg_fuzzy::formats::fll;
    let text = "Engine: e\n\
        InputVariable: a\n  range: 0 1\n  term: t Triangle 0 0.5 1\n\
        OutputVariable: y\n  range: 0 1\n  defuzzifier: WeightedAverage TakagiSugeno\n\
        \x20 term: c Linear 1 2 3\n\
        \x20 term: d Linear 1\n\
        InputVariable: b\n  range: 0 1\n  term: t Triangle 0 0.5 1\n\
        RuleBlock: r\n  rule: if a is t then y is c\n";
    let e = fll::read(text).unwrap_err();
    assert_eq!((e.line, e.column), (9, 1), "{e}");
    assert!(e.to_string().contains("Linear term `d` of `y`"), "{e}");
    assert!(e.to_string().contains("2 or 3 coefficients"), "{e}");
}
