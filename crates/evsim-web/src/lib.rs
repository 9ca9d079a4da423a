//! evsim in the browser: `wasm-bindgen` bindings over the library's one run API. A shell, as
//! the command line and the Python binding are: it parses, calls and converts, and holds no
//! physics and no file handling of its own. Errors reach JavaScript as `Error`s carrying the
//! library's own message; results come back as the text of the files the command line writes
//! (`summary.json`, `timeseries.csv`, `label.json`, a sweep's `results.csv`) and as
//! `Float64Array` columns.

mod keys;
mod run;
mod sweep;
mod vehicle;

use wasm_bindgen::prelude::*;

pub use run::{run, WebRun};
pub use sweep::WebSweep;
pub use vehicle::{WebCycle, WebVehicle};

/// The version (the workspace's, as `evsim --version` prints it).
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// The built-in cycles' names.
#[wasm_bindgen]
pub fn cycles() -> Vec<String> {
    evsim::cycle::builtin_names()
        .iter()
        .map(|s| s.to_string())
        .collect()
}

/// The library's error, as JavaScript's `Error` with its message.
pub(crate) fn js_error(e: evsim::Error) -> JsError {
    JsError::new(&e.to_string())
}
