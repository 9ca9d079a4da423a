//! `key=value` lines as `--set` overrides on the Model 3 file and the paper scenario; see
//! `harness::set_overrides`.
#![no_main]

#[path = "../harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::set_overrides(data));
