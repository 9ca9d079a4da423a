//! Eight lanes of AVX-512 (F and DQ): the lanes' code compiled with `v8`'s types (`x4` compiles
//! the same files four lanes wide).

// `x4` and `x8` each compile these files, with their own `v` and `LANES`: on purpose.
#[path = "books.rs"]
#[allow(clippy::duplicate_mod)]
mod books;
#[path = "group.rs"]
#[allow(clippy::duplicate_mod)]
mod group;
#[path = "kernel.rs"]
#[allow(clippy::duplicate_mod)]
mod kernel;
#[path = "lookup.rs"]
#[allow(clippy::duplicate_mod)]
mod lookup;
#[path = "map.rs"]
#[allow(clippy::duplicate_mod)]
mod map;
#[path = "step.rs"]
#[allow(clippy::duplicate_mod)]
mod step;
#[path = "v8.rs"]
mod v;

#[cfg(test)]
pub(super) use group::probe;
pub(super) use group::{detect, run_groups};

use super::{alone, lanes, runner, Lane, Runner};
use crate::sim::prepared::PreparedCycle;

/// Runs stepped side by side.
const LANES: usize = 8;

/// Follows the trace from step `first` in every lane; see [`step::follow_in`].
fn follow(
    avx: v::Avx,
    runners: &mut [Runner<'_>; LANES],
    lanes: &[Lane<'_>; LANES],
    cycle: &PreparedCycle,
    first: usize,
) -> Option<usize> {
    // SAFETY: `avx` proves that the CPU has AVX-512 (F and DQ).
    unsafe { follow_avx512(avx, runners, lanes, cycle, first) }
}

/// [`step::follow_in`] compiled for AVX-512 (F and DQ), with the number of RC pairs fixed at compile time.
#[target_feature(enable = "avx512f,avx512dq")]
fn follow_avx512(
    avx: v::Avx,
    runners: &mut [Runner<'_>; LANES],
    lanes: &[Lane<'_>; LANES],
    cycle: &PreparedCycle,
    first: usize,
) -> Option<usize> {
    match lanes[0].active {
        0 => step::follow_in::<0>(avx, runners, lanes, cycle, first),
        1 => step::follow_in::<1>(avx, runners, lanes, cycle, first),
        _ => step::follow_in::<2>(avx, runners, lanes, cycle, first),
    }
}
