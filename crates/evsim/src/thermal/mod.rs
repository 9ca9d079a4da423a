//! The thermal model in one room: the pack's, the cabin's, the coolant's and the HVAC's lumped
//! nodes and their exact steps (`model`), the vehicle file's `[thermal]` section (`file`), the
//! loop that steps them beside a run's drive (`run`), and what a thermal run reports and draws
//! (`results`, `charts`). `docs/thermal-model.md` has the model, its checks and its
//! comparisons.

pub mod charts;
pub mod file;
pub mod model;
pub mod results;
pub mod run;

pub(crate) use file::celsius as check_celsius;
pub use file::ThermalModel;
pub use model::Ambient;
pub use results::{CoolantSummary, ThermalHistory, ThermalSummary};
pub use run::{soaked, temperature_sweep};
