//! Bytes as a cycle CSV file (both forms); see `harness::cycle_csv`.
#![no_main]

#[path = "../harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::cycle_csv(data));
