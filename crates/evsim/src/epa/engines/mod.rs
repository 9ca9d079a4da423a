//! The test car list's engine vehicles: reading their configurations ([`list`]), writing them
//! as conventional vehicle files with typical ratio sets ([`ratios`], [`import`]), and checking
//! the conventional drive against their FTP, highway, US06 and 20 °F FTP results
//! ([`validate`]).

pub mod import;
pub mod list;
pub mod ratios;
pub mod validate;

pub use import::{import, EngineImported};
pub use list::{parse, EngineConfiguration};

#[cfg(test)]
mod tests;
