//! Drive cycles.
//!
//! The paper's model is driven by a *torque cycle*: motor shaft speed ω (rad/s) and shaft torque T
//! (N·m) as time-indexed tables, piecewise linear in time ([`TorqueCycle`]).

pub mod builtin;
mod csv_file;
mod nedc;
pub mod speed;
pub mod tolerance;
mod torque;

pub use builtin::{builtin, builtin_names, resolve_cycle};
pub use speed::{CycleStats, SpeedCycle};
pub use torque::{Segment, TorqueCycle};
