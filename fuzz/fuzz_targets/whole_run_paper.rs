//! The paper model (overrides on the paper scenario) over a short fuzzed torque cycle; see
//! `harness::whole_run_paper`.
#![no_main]

#[path = "../harness.rs"]
mod harness;

use arbitrary::{Arbitrary, Unstructured};
use harness::PaperRunInput;

/// The input is decoded by the harness's own decoder, which the regression test shares, so that
/// a crash file means the same thing there; `Arbitrary` only hands it the bytes.
impl<'a> Arbitrary<'a> for PaperRunInput {
    fn arbitrary(u: &mut Unstructured<'a>) -> arbitrary::Result<Self> {
        let n = u.len();
        Ok(PaperRunInput::from_bytes(u.bytes(n)?))
    }

    fn arbitrary_take_rest(u: Unstructured<'a>) -> arbitrary::Result<Self> {
        Ok(PaperRunInput::from_bytes(u.take_rest()))
    }
}

libfuzzer_sys::fuzz_target!(|input: PaperRunInput| harness::whole_run_paper(&input));
