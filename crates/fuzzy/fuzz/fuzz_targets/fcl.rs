//! Fuzzes the fcl reader with arbitrary bytes and checks the round trip of what it accepts.
#![no_main]

use braitenberg_fuzzy::formats::Format;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    braitenberg_fuzzy_fuzz::check(Format::Fcl, data);
});
