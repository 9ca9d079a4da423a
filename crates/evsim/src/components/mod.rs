//! Drive-train components: each is a plain parameter struct and pure functions of it.

pub mod dc_motor;
pub mod ideal_controller;
pub mod paper_battery;

pub use dc_motor::DcMotor;
pub use ideal_controller::IdealController;
pub use paper_battery::PaperBattery;
