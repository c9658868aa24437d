//! A watched batch: progress counts finished runs, cancellation stops runs in flight and skips
//! the rest, and a finished watched run is bit-identical to an unwatched one.

use std::time::{Duration, Instant};

use braitenberg_sim::TextFormat;
use braitenberg_sim::batch::{self, BatchWatch};
use braitenberg_sim::scenario::Scenario;

fn scenario(duration_s: f64) -> Scenario {
    let text = format!(
        "duration_s = {duration_s}\n[world]\narena = {{ width_m = 20.0, height_m = 20.0 }}\n\
         obstacles = [{{ kind = \"point\", at_m = [10.0, 10.1] }}]\n\
         goals = [{{ at_m = [17.0, 10.0], reach_radius_m = 0.5 }}]\n[robot]\n\
         start = {{ x_m = 3.0, y_m = 10.0, heading_deg = 0.0 }}\n\
         [[behaviors]]\ntype = \"avoid_obstacle\"\n[[behaviors]]\ntype = \"move_to_goal\"\n\
         [coordinator]\ntype = \"adder\"\n"
    );
    Scenario::from_str(&text, TextFormat::Toml).unwrap()
}

#[test]
fn a_watched_run_equals_an_unwatched_one_and_counts() {
    let s = scenario(8.0);
    let watch = BatchWatch::new();
    let runs = batch::run_all_watched(Some(2), &[s.clone(), s.clone(), s.clone()], &watch).unwrap();
    assert_eq!(watch.done(), 3);
    let plain = batch::run_scenario(&s).unwrap();
    for r in runs {
        let r = r.unwrap().expect("not cancelled");
        assert_eq!(r.summary, plain.summary);
        assert_eq!(r.recording.len(), plain.recording.len());
        let bits = |c: &[Vec<f64>]| -> Vec<Vec<u64>> {
            c.iter()
                .map(|v| v.iter().map(|x| x.to_bits()).collect())
                .collect()
        };
        assert!(bits(r.recording.columns()) == bits(plain.recording.columns()));
    }
}

#[test]
fn cancelling_before_the_start_skips_every_run() {
    let watch = BatchWatch::new();
    watch.cancel();
    let runs = batch::run_all_watched(None, &[scenario(5.0), scenario(5.0)], &watch).unwrap();
    assert!(runs.iter().all(|r| matches!(r, Ok(None))));
    assert_eq!(watch.done(), 0);
}

#[test]
fn cancelling_stops_runs_in_flight() {
    // 4 runs of 10 000 simulated seconds (a million ticks each): minutes of work uncancelled.
    let long: Vec<Scenario> = (0..4).map(|_| scenario(10_000.0)).collect();
    let watch = BatchWatch::new();
    let started = Instant::now();
    let runs = std::thread::scope(|scope| {
        let h = scope.spawn(|| batch::run_all_watched(Some(2), &long, &watch));
        std::thread::sleep(Duration::from_millis(200));
        watch.cancel();
        h.join().unwrap()
    })
    .unwrap();
    assert!(
        started.elapsed() < Duration::from_secs(20),
        "{:?}",
        started.elapsed()
    );
    assert!(runs.iter().all(|r| matches!(r, Ok(None))));
    assert_eq!(watch.done(), 0);
}

#[test]
fn a_failing_run_counts_as_done_and_keeps_its_error() {
    let mut bad = scenario(5.0);
    bad.dt_s = -1.0;
    let watch = BatchWatch::new();
    let runs = batch::run_all_watched(None, &[bad, scenario(1.0)], &watch).unwrap();
    assert!(runs[0].is_err() && matches!(runs[1], Ok(Some(_))));
    assert_eq!(watch.done(), 2);
}
