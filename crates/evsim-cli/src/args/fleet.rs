//! The arguments of the EPA fleet's commands: import, validate, calibrate.

use std::path::PathBuf;

use clap::{Args, Subcommand};

#[derive(Debug, Args)]
pub struct ImportArgs {
    #[command(subcommand)]
    pub source: ImportSource,
}

#[derive(Debug, Subcommand)]
pub enum ImportSource {
    /// The EPA's test car list (CSV, any model year with its usual columns): one vehicle file
    /// per BEV configuration and `index.csv`.
    EpaTestCarList {
        /// The list's CSV file.
        file: PathBuf,
        /// Output folder for the vehicle files and index.csv.
        #[arg(long)]
        out: PathBuf,
        /// Change a default of imported vehicles, `NAME=VALUE` (repeatable; the names are the
        /// fields of `evsim::epa::Defaults`, e.g. `aux_w=300`).
        #[arg(long = "default", value_name = "NAME=VALUE")]
        defaults: Vec<String>,
        /// Print nothing (the files are still written).
        #[arg(short, long)]
        quiet: bool,
    },
}

#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Folder holding index.csv and the vehicle files it names.
    pub dir: PathBuf,
    /// Override a key of every vehicle file (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Output folder for validation.csv, validation.json and the plots (default: DIR).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Skip the plots.
    #[arg(long)]
    pub no_plots: bool,
    /// Print the summary only, not a line per vehicle.
    #[arg(long)]
    pub summary_only: bool,
    /// Calibrate each vehicle to its UDDS result first (by the key `evsim calibrate` varies
    /// by default), so that the HWFET errors are those of a one-cycle calibration; one the key
    /// cannot bring to its result keeps the closest value (its UDDS error says how far).
    #[arg(long)]
    pub calibrate_on_udds: bool,
    /// Print nothing (the files are still written).
    #[arg(short, long)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// Vehicle file (TOML).
    #[arg(long)]
    pub vehicle: PathBuf,
    /// A measured unadjusted wall consumption, `CYCLE=WH_PER_MI` (repeatable; a built-in
    /// cycle or a CSV file).
    #[arg(long = "measured", value_name = "CYCLE=WH_PER_MI", required = true)]
    pub measured: Vec<String>,
    /// A numeric key to fit (repeatable); without one, the key docs/vehicle-model.md
    /// recommends for a single measured cycle.
    #[arg(long = "vary", value_name = "KEY")]
    pub vary: Vec<String>,
    /// Override a key of the vehicle file before fitting (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// The fitted vehicle file to write.
    #[arg(long)]
    pub out: PathBuf,
    /// Print nothing (the file is still written).
    #[arg(short, long)]
    pub quiet: bool,
}
