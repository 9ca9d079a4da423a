//! Simulation loops.

pub mod paper;
mod paper_stats;
mod quadrature;

pub use paper::{run_paper, PaperModel, RunOptions};
pub use quadrature::split_quadratic;
