//! # evsim
//!
//! Electric-vehicle drive-train simulation. This release reproduces the model of Mohd, Hassan &
//! Aziz, "Mathematical Modeling and Simulation of an Electric Vehicle", J. Mech. Eng. Sci. 8
//! (2015): a DC motor, an ideal controller of gain K, a battery with internal resistance and a
//! P-I controller that sets K from the battery-voltage error, driven by a speed/torque cycle.
//!
//! The library does the physics and builds the results; it prints nothing and touches the file
//! system only in explicit load and save functions.
//!
//! ```
//! use evsim::{run_paper, Scenario};
//!
//! let scenario = Scenario::paper()?;
//! let run = run_paper(&scenario.model, scenario.options, &scenario.origin)?;
//! let s = &run.summary;
//! assert!((s.motoring_energy_wh - 745.0).abs() < 7.45);
//! assert!((s.regen_energy_wh + 413.0).abs() < 4.13);
//! assert!(s.ledger_closure_relative_error < 1e-9);
//! # Ok::<(), evsim::Error>(())
//! ```
#![deny(missing_docs)]
// The vector lanes (AVX2, AVX-512) and the block paths built on them are x86 code; elsewhere (the
// browser's wasm32) the portable path takes the steps and parts of them go unused.
#![cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]

pub mod calibrate;
pub mod chassis;
pub mod components;
pub mod control;
pub mod cycle;
pub mod drive_scenario;
pub mod epa;
mod error;
pub mod files;
mod hash;
pub mod keys;
pub mod label;
mod lane;
pub mod output;
pub mod paper;
pub mod powertrain;
pub mod quadrant;
pub mod results;
pub mod run;
pub mod sizing;
pub mod sweep;
pub mod table;
pub mod thermal;
pub mod vehicle;

pub use drive_scenario::{DriveScenario, RunMode};
pub use error::{read_text, Error, Result};
pub use paper::{run_paper, PaperModel, PaperRun, RunOptions, Scenario};
pub use run::{run, PreparedCycle, Record, Run, RunSpec};
pub use vehicle::Vehicle;
