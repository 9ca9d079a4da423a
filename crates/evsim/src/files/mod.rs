//! What every evsim file shares: dotted key paths in its TOML table (`path`), and the checks of
//! values several sections share (`check`).

pub(crate) mod check;
pub mod path;
pub mod suggest;
