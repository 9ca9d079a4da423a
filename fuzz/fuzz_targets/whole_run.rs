//! A vehicle (overrides on the Model 3 file) over a short fuzzed speed cycle; see
//! `harness::whole_run`.
#![no_main]

#[path = "../harness.rs"]
mod harness;

use arbitrary::{Arbitrary, Unstructured};
use harness::WholeRunInput;

/// The input is decoded by the harness's own decoder, which the regression test shares, so that
/// a crash file means the same thing there; `Arbitrary` only hands it the bytes.
impl<'a> Arbitrary<'a> for WholeRunInput {
    fn arbitrary(u: &mut Unstructured<'a>) -> arbitrary::Result<Self> {
        let n = u.len();
        Ok(WholeRunInput::from_bytes(u.bytes(n)?))
    }

    fn arbitrary_take_rest(u: Unstructured<'a>) -> arbitrary::Result<Self> {
        Ok(WholeRunInput::from_bytes(u.take_rest()))
    }
}

libfuzzer_sys::fuzz_target!(|input: WholeRunInput| harness::whole_run(&input));
