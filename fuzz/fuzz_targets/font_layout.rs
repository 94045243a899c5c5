//! Fuzz target `font_layout`: see `harness::font_layout`.
#![no_main]

#[path = "harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::font_layout(data));
