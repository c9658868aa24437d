//! A counting global allocator proves that a simulation tick allocates nothing after set-up
//! (recording preallocated to the time limit): the thesis robot with six 16-degree sonars,
//! three wall sensors, fuzzy avoid / move-to-goal / wall following, wander, head-on, the
//! adder and the emotion gainer, in the thesis arena with an obstacle.
#![allow(missing_docs, clippy::print_stderr)]

use braitenberg_sim::scenario::Scenario;
use braitenberg_test_support::{CountingAllocator, allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn a_full_thesis_tick_allocates_nothing() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/emotions.toml");
    let mut scenario = Scenario::load(path).unwrap();
    scenario.duration_s = 40.0;
    let mut sim = scenario.build().unwrap();
    // Warm-up: the first ticks may touch lazily sized scratch (none should, but be fair).
    for _ in 0..10 {
        sim.step().unwrap();
    }
    let before = allocations();
    let mut events_before = sim.recording().events().len();
    for _ in 0..3_000 {
        sim.step().unwrap();
    }
    let during = allocations() - before;
    events_before = sim.recording().events().len() - events_before;
    eprintln!("3000 ticks (with {events_before} events): {during} allocations");
    assert!(
        events_before > 0,
        "the window should include emotion switches and goals"
    );
    assert_eq!(during, 0);
}
