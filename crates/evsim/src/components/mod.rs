//! Drive-train components: each is a plain parameter struct and pure functions of it.

pub mod battery;
pub mod dc_motor;
pub(crate) mod inverter;
pub mod machine;
pub mod map_motor;

pub use battery::{Pack, PackState};
pub use dc_motor::DcMotor;
pub use map_motor::MapMotor;
