//! Results: histories (structure of arrays), summaries, and their writers (CSV, JSON, plots).

pub mod csv_writer;
pub mod paper;
pub mod paper_plots;
pub mod plot;
mod save;

pub use paper::{PaperHistory, PaperSummary};
pub use save::{save_paper_run, SaveOptions};
