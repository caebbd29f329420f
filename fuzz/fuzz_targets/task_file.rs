//! Fuzz target: see `graspwell_fuzz::task_file` (fuzz/src/lib.rs) for the contract checked.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| graspwell_fuzz::task_file(data));
