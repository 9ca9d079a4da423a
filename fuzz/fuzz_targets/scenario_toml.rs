//! Bytes as a scenario file and as a vehicle file; see `harness::scenario_toml`.
#![no_main]

#[path = "../harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::scenario_toml(data));
