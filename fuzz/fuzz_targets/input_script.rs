//! Fuzz target `input_script`: see `harness::input_script`.
#![no_main]

#[path = "harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::input_script(data));
