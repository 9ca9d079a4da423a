//! Controllers: the paper's P-I gain controller and its algebraic loop.

pub mod driver;
pub mod gain_loop;
pub mod pi_gain;

pub use driver::{Driver, DriverState};
pub use gain_loop::{solve_gain, LoopPoint, LoopSolution};
pub use pi_gain::{PiGain, PiGainState};
