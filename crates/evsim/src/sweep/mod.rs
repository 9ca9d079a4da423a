//! Sweeps: many cases of one base vehicle (or paper scenario), with parameters varied over grids and random
//! designs, run in parallel and streamed out in case order; shardable across machines.

pub mod ambient;
mod cases;
mod checks;
mod columns;
mod derived;
pub mod design;
mod figures;
#[cfg(feature = "parquet")]
pub mod parquet;
#[cfg(feature = "parquet")]
mod parquet_read;
mod run;
pub mod shards;
#[cfg(feature = "parquet")]
pub mod shards_parquet;
pub mod source;
pub(crate) mod spec;
pub mod study;

pub(crate) use checks::forward_only;
pub use columns::{column_names, Columns};
pub use derived::Derived;
pub use figures::{figures, Figures, Values, FIGURES};
pub use run::{shard_range, Row};
pub use spec::{Case, Parameter, Sweep, MAX_CASES};
