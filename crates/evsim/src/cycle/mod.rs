//! Drive cycles.
//!
//! The paper's model is driven by a *torque cycle*: motor shaft speed ω (rad/s) and shaft torque T
//! (N·m) as time-indexed tables, piecewise linear in time ([`TorqueCycle`]).

mod csv_file;
mod torque;

pub use torque::{Segment, TorqueCycle};
