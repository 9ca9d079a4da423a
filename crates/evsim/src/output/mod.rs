//! Results: histories (structure of arrays), summaries, and their writers (CSV, JSON, plots).

pub mod charts;
pub mod compare;
pub mod csv_writer;
pub mod dc_drive;
pub mod folder;
mod inputs;
mod ledger_chart;
pub mod plot;
pub(crate) mod save;
pub mod scatter;
pub mod sensitivity_chart;
pub mod validation_charts;
pub mod vehicle;
pub mod vehicle_plots;

pub use dc_drive::{DcDriveHistory, DcDriveSample, DcDriveSummary};
pub use inputs::{CycleInputs, Inputs};
pub use save::{
    create_folder, save_cycle, save_performance, save_vehicle_run, write_chart, write_csv,
    write_json, SaveOptions,
};
pub use validation_charts::save_validation_plots;
pub use vehicle::{ForwardSummary, History, VehicleSummary, ELECTRIC_COLUMNS};
