//! Four lanes of AVX2: the lanes' code compiled with `v4`'s types (`x8` compiles
//! the same files eight lanes wide).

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
#[path = "v4.rs"]
mod v;

#[cfg(test)]
pub(super) use group::probe;
pub(super) use group::{detect, run_groups};

use super::{alone, lanes, runner, Lane, Runner};
use crate::sim::prepared::PreparedCycle;

/// Runs stepped side by side.
const LANES: usize = 4;

/// Follows the trace from step `first` in every lane; see [`step::follow_in`].
fn follow(
    avx: v::Avx,
    runners: &mut [Runner<'_>; LANES],
    lanes: &[Lane<'_>; LANES],
    cycle: &PreparedCycle,
    first: usize,
) -> Option<usize> {
    // SAFETY: `avx` proves that the CPU has AVX2.
    unsafe { follow_avx2(avx, runners, lanes, cycle, first) }
}

/// [`step::follow_in`] compiled for AVX2, with the number of RC pairs fixed at compile time.
#[target_feature(enable = "avx2")]
fn follow_avx2(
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
