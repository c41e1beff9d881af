//! Fuzz target `scenario`: the body is [`croc_tests::fuzz::scenario_bytes`], which the
//! stable test `tests/problems/fuzz_regressions.rs` also runs on every stored input.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| croc_tests::fuzz::scenario_bytes(data));
