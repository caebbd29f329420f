//! Fuzz target: see `graspwell_fuzz::evaluator` (fuzz/src/lib.rs) for the contract checked.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| graspwell_fuzz::evaluator(data));
