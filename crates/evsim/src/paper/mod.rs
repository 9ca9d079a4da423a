//! The seed paper's model in one room: Mohd, Hassan & Aziz, "Mathematical Modeling and
//! Simulation of an Electric Vehicle", J. Mech. Eng. Sci. 8 (2015). Its DC machine
//! (`components::dc_motor`, shared with the DC drive in a car), the ideal controller of gain K
//! (`controller`), the battery of internal resistance (`battery`), the P-I loop on the battery
//! error (`control::gain_loop`, shared too), the fixed-step run with its exact per-piece
//! integrals (`run`, `quadrature`, `stats`), its ledger, its scenario file (`scenario`), its
//! results and figures (`results`, `plots`).

pub mod battery;
pub mod controller;
pub mod ledger;
pub mod plots;
mod quadrature;
pub mod results;
pub mod run;
pub mod save;
pub mod scenario;
mod stats;

pub use battery::PaperBattery;
pub use controller::IdealController;
pub use quadrature::split_quadratic;
pub use results::{PaperHistory, PaperReference, PaperSummary, QuadrantTimes};
pub use run::{run_paper, PaperModel, PaperRun, RunOptions};
pub use save::save_paper_run;
pub use scenario::{Scenario, ScenarioTemplate};
