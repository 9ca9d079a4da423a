//! What a vehicle run gives: its history (named columns) and summary (`vehicle`), its energy
//! ledger (`ledger`), the run as a whole (`run`) and what made it (`inputs`). Plain data, below
//! the runs that fill it and the writers that save it.

pub mod inputs;
pub mod ledger;
pub mod run;
pub mod vehicle;

pub use inputs::{CycleInputs, Inputs};
pub use ledger::{LedgerLine, VehicleLedger, J_PER_WH};
pub use run::{ForwardFigures, PathCounts, Run};
pub use vehicle::{ForwardSummary, History, LimitCounts, VehicleSummary, ELECTRIC_COLUMNS};
