//! Fuzzes the scenario readers (TOML, YAML, JSON) with arbitrary bytes; what reads is written
//! back, built and run for a few ticks.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    braitenberg_sim_fuzz::check(data);
});
