//! A vehicle file and a cycle, read from text as the command line reads them from files.

use std::sync::Arc;

use evsim::cycle::SpeedCycle;
use evsim::{PreparedCycle, Vehicle};
use wasm_bindgen::prelude::*;

use crate::js_error;

/// A vehicle file's text, its `--set` overrides, and the vehicle they build.
#[wasm_bindgen]
pub struct WebVehicle {
    pub(crate) origin: String,
    pub(crate) text: Arc<str>,
    pub(crate) overrides: Vec<String>,
    pub(crate) inner: Arc<Vehicle>,
}

#[wasm_bindgen]
impl WebVehicle {
    /// Reads a vehicle file's text; `origin` names it in errors (its file name).
    #[wasm_bindgen(constructor)]
    pub fn new(origin: &str, text: &str) -> Result<WebVehicle, JsError> {
        Self::build(origin.to_string(), text.into(), Vec::new())
    }

    fn build(origin: String, text: Arc<str>, overrides: Vec<String>) -> Result<Self, JsError> {
        let inner = Vehicle::from_toml_str(&origin, &text, &overrides).map_err(js_error)?;
        Ok(WebVehicle {
            origin,
            text,
            overrides,
            inner: Arc::new(inner),
        })
    }

    /// The same vehicle with `key = value` set, as `--set key=value` sets it (the value read as
    /// TOML); an unknown key or a value out of range is refused with the command line's message.
    pub fn with(&self, key: &str, value: &str) -> Result<WebVehicle, JsError> {
        let mut overrides: Vec<String> = self
            .overrides
            .iter()
            .filter(|o| o.split_once('=').is_none_or(|(k, _)| k.trim() != key))
            .cloned()
            .collect();
        overrides.push(format!("{key}={value}"));
        Self::build(self.origin.clone(), self.text.clone(), overrides)
    }

    /// The vehicle's name.
    #[wasm_bindgen(getter)]
    pub fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// Its powertrain's kind (`electric`, `conventional`, `dc`, `ideal`).
    #[wasm_bindgen(getter)]
    pub fn powertrain(&self) -> String {
        self.inner.powertrain.kind().to_string()
    }

    /// The overrides set, as `key=value`.
    #[wasm_bindgen(getter)]
    pub fn overrides(&self) -> Vec<String> {
        self.overrides.clone()
    }

    /// The file with the overrides set, as TOML text to save (the text itself without them).
    pub fn to_toml(&self) -> Result<String, JsError> {
        evsim::files::path::text_with_overrides(&self.origin, &self.text, &self.overrides)
            .map_err(js_error)
    }

    /// Every key the run takes, with its value and what `evsim keys vehicle` says of it: a JSON
    /// array of `{path, value, unit, need, valid, typical, meaning}`.
    pub fn keys_json(&self) -> Result<String, JsError> {
        let table =
            Vehicle::resolved_keys(&self.origin, &self.text, &self.overrides).map_err(js_error)?;
        Ok(crate::keys::keys_json(&table))
    }

    /// Warnings for values outside their typical ranges, as the command line prints them.
    pub fn implausible(&self) -> Vec<String> {
        self.inner
            .implausible()
            .iter()
            .map(|i| i.to_string())
            .collect()
    }

    /// The EPA label (`evsim label`): the text of `label.json`.
    pub fn label_json(&self) -> Result<String, JsError> {
        let label = evsim::label::label_at(&self.inner, None).map_err(js_error)?;
        evsim::output::text::json_text("label.json", &label).map_err(js_error)
    }
}

/// A cycle, prepared once for any number of runs.
#[wasm_bindgen]
pub struct WebCycle {
    cycle: SpeedCycle,
    identity: evsim::results::CycleInputs,
    pub(crate) prepared: PreparedCycle,
}

#[wasm_bindgen]
impl WebCycle {
    /// A built-in cycle (`udds`, `hwfet`, `us06`, ...).
    pub fn builtin(name: &str) -> Result<WebCycle, JsError> {
        let cycle = evsim::cycle::builtin(name).ok_or_else(|| {
            JsError::new(&format!(
                "{name}: not a built-in cycle; the built-in cycles are {}",
                evsim::cycle::builtin_names().join(", ")
            ))
        })?;
        Ok(Self::of(cycle))
    }

    /// A cycle from CSV text (`time_s`, one speed column, an optional `grade_pct`), checked as
    /// `--cycle FILE` checks it; `name` is its name and names it in errors.
    pub fn from_csv(name: &str, text: &str) -> Result<WebCycle, JsError> {
        let stem = name.strip_suffix(".csv").unwrap_or(name);
        SpeedCycle::from_csv_bytes(stem, name, text.as_bytes())
            .map(Self::of)
            .map_err(js_error)
    }

    fn of(cycle: SpeedCycle) -> Self {
        let prepared = PreparedCycle::new(&cycle);
        let identity = evsim::results::CycleInputs::of(&cycle);
        WebCycle {
            cycle,
            identity,
            prepared,
        }
    }

    /// Its identity in a summary's `inputs` (name, points, duration, data hash).
    pub(crate) fn identity(&self) -> evsim::results::CycleInputs {
        self.identity.clone()
    }

    /// The cycle's name.
    #[wasm_bindgen(getter)]
    pub fn name(&self) -> String {
        self.cycle.name().to_string()
    }

    /// Its times, s.
    pub fn time_s(&self) -> Vec<f64> {
        self.cycle.time_s().to_vec()
    }

    /// Its speeds, m/s.
    pub fn speed_mps(&self) -> Vec<f64> {
        self.cycle.speed_mps().to_vec()
    }
}
