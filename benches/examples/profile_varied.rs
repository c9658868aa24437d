//! The `varied_inputs` bench's calls without criterion, for profilers:
//! `profile_varied SYSTEM [N]`, `SYSTEM` one of `avoid`, `goal`, `wall`; `N` calls (default
//! 100 000) over the bench's 20 000 rows in turn; the fastest and median time per call of
//! each pass over the rows go to stderr. Instructions per call: run under
//! `valgrind --tool=callgrind` (or cachegrind) with `N` and with `0` and divide the difference
//! by `N` (see benches/README.md).
#![allow(clippy::print_stdout, clippy::unwrap_used)]

use braitenberg_benches::varied_rows;
use braitenberg_fuzzy::{Scratch, thesis};
use core::hint::black_box;

const ROWS: usize = 20_000;

fn main() {
    let mut args = std::env::args().skip(1);
    let which = args.next().unwrap_or_else(|| "goal".into());
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(100_000);
    let system = match which.as_str() {
        "avoid" => thesis::obstacle_avoidance::<f64>(),
        "goal" => thesis::move_to_goal::<f64>(),
        "wall" => thesis::wall_following::<f64>(),
        other => {
            eprintln!("unknown system {other:?}: one of avoid, goal, wall");
            std::process::exit(2);
        }
    }
    .unwrap();
    let ni = system.inputs().len();
    let rows = varied_rows(&system, ROWS);
    let mut scratch = Scratch::new(&system);
    let mut out = vec![0.0; system.outputs().len()];
    let mut acc = 0.0;
    // Rounds of one pass over the rows each; the fastest and the median round go to stderr.
    let mut rounds = Vec::new();
    let mut k = 0usize;
    while k < n {
        let len = (n - k).min(ROWS);
        let t = std::time::Instant::now();
        for i in 0..len {
            system
                .evaluate(black_box(&rows[i * ni..][..ni]), &mut scratch, &mut out)
                .unwrap();
            acc += out[0];
        }
        rounds.push(t.elapsed().as_secs_f64() * 1e9 / len as f64);
        k += len;
    }
    rounds.sort_by(f64::total_cmp);
    if let (Some(min), Some(med)) = (rounds.first(), rounds.get(rounds.len() / 2)) {
        eprintln!(
            "{which}: {min:.1} ns fastest, {med:.1} ns median of {} rounds",
            rounds.len()
        );
    }
    println!("{acc}");
}
