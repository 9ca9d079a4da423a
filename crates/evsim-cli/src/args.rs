//! Command-line arguments.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

/// Electric-vehicle drive-train simulation.
#[derive(Debug, Parser)]
#[command(name = "evsim", version, about, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a scenario (the embedded paper scenario when none is given).
    Run(RunArgs),
}

#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario file (TOML); default: the embedded scenarios/paper.toml.
    pub scenario: Option<PathBuf>,
    /// Output folder for timeseries.csv, summary.json and the plots.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Override a scenario key, e.g. --set motor.armature_inductance_h=0.02 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Record nothing per step: write summary.json only.
    #[arg(long)]
    pub summary_only: bool,
    /// Skip the plots.
    #[arg(long)]
    pub no_plots: bool,
    /// Print nothing on success.
    #[arg(long, short)]
    pub quiet: bool,
}
