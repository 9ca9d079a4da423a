//! Simulation loops.

pub mod backward;
pub mod paper;
mod paper_stats;
pub mod prepared;
mod quadrature;

pub use backward::{run_backward, VehicleRun, VehicleRunOptions};
pub use paper::{run_paper, PaperModel, RunOptions};
pub use prepared::PreparedCycle;
pub use quadrature::split_quadratic;
