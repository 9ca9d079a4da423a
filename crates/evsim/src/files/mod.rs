//! What every evsim file shares: dotted key paths in its TOML table (`path`).

pub mod path;
