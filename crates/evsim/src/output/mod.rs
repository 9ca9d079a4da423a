//! Results: histories (structure of arrays), summaries, and their writers (CSV, JSON, plots).

pub mod charts;
pub mod compare;
pub mod csv_writer;
pub mod folder;
mod ledger_chart;
pub mod plot;
pub(crate) mod save;
pub mod scatter;
pub mod sensitivity_chart;
pub mod text;

pub mod vehicle_plots;

pub use save::{
    create_folder, save_cycle, save_performance, save_vehicle_run, write_chart, write_csv,
    write_json, SaveOptions,
};
