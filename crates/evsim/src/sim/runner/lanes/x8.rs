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
/// The lane types.
mod v {
    pub(super) use crate::lane::{Avx512 as Avx, F64x8 as V, M8 as M};
}
#[path = "window.rs"]
#[allow(clippy::duplicate_mod)]
mod window;

#[cfg(test)]
pub(super) use group::probe;
pub(super) use group::{detect, run_groups};

use super::{alone, lanes, runner, Lane, MapColumns, Runner};
use super::{EvenGrid, Inverter, MapMotor, BLOCK};
use crate::sim::prepared::PreparedCycle;

/// Runs stepped side by side.
const LANES: usize = 8;

follow_compiled_for!("avx512f,avx512dq");
