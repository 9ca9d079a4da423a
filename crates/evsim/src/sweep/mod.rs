//! Sweeps: many cases of one base vehicle, with parameters varied over grids and random
//! designs, run in parallel and streamed out in case order; shardable across machines.

mod columns;
mod derived;
pub mod design;
#[cfg(feature = "parquet")]
pub mod parquet;
#[cfg(feature = "parquet")]
mod parquet_read;
mod run;
mod spec;
pub mod study;

pub use columns::{column_names, Columns};
pub use derived::Derived;
pub use run::{figures, shard_range, Row, FIGURES};
pub use spec::{Case, Parameter, Sweep, MAX_CASES};
