//! A run, and its results as the command line writes them.

use evsim::output::text;
use evsim::results::Inputs;
use evsim::thermal::Ambient;
use evsim::{Record, Run, RunSpec};
use wasm_bindgen::prelude::*;

use crate::js_error;
use crate::vehicle::{WebCycle, WebVehicle};

/// Runs `vehicle` on `cycle`: `mode` is `"backward"` or `"forward"` (at steps of
/// `time_step_s`), recording a history row every `every` steps (0: the summary alone), at
/// `ambient_c` soaked at it (`undefined`: isothermal), as `evsim run --vehicle FILE --cycle
/// NAME --mode MODE [--ambient-c T]` runs it.
#[wasm_bindgen]
pub fn run(
    vehicle: &WebVehicle,
    cycle: &WebCycle,
    mode: &str,
    time_step_s: f64,
    every: usize,
    ambient_c: Option<f64>,
) -> Result<WebRun, JsError> {
    let spec = match mode {
        "backward" => RunSpec::backward(),
        "forward" => RunSpec::forward(time_step_s),
        other => {
            return Err(JsError::new(&format!(
                "mode: `{other}` is not a mode; the modes are backward and forward"
            )))
        }
    };
    let steps = spec.steps(&cycle.prepared);
    let cap = evsim::run::MAX_HISTORY_ROWS;
    let every = if every > 0 && evsim::run::history_rows(steps, every) > cap {
        evsim::run::save_interval_for(steps, cap)
    } else {
        every
    };
    let ambient = ambient_c.map(|ambient_c| Ambient {
        ambient_c,
        soak_c: None,
    });
    let spec = spec.recording(Record::every(every)).at(ambient);
    let run = evsim::run(&vehicle.inner, &cycle.prepared, &spec).map_err(js_error)?;
    let step = matches!(spec.mode, evsim::run::Mode::Forward { .. }).then_some(time_step_s);
    Ok(WebRun {
        run,
        context: Some(Context {
            origin: vehicle.origin.clone(),
            text: vehicle.text.clone(),
            overrides: vehicle.overrides.clone(),
            cycle: cycle.identity(),
            mode: spec.mode.name(),
            step,
            // The summary names the ambient of a vehicle it acts on through a thermal model.
            ambient: ambient.filter(|_| vehicle.inner.thermal.is_some()),
        }),
    })
}

/// What the summary's `inputs` are made of, kept until they are asked for: the run is timed
/// without them, as the command line's is.
struct Context {
    origin: String,
    text: std::sync::Arc<str>,
    overrides: Vec<String>,
    cycle: evsim::results::CycleInputs,
    mode: &'static str,
    step: Option<f64>,
    ambient: Option<Ambient>,
}

/// A run's results.
#[wasm_bindgen]
pub struct WebRun {
    run: Run,
    context: Option<Context>,
}

#[wasm_bindgen]
impl WebRun {
    /// The text of its `summary.json`.
    pub fn summary_json(&mut self) -> Result<String, JsError> {
        if let Some(c) = self.context.take() {
            let resolved = evsim::Vehicle::resolved_keys(&c.origin, &c.text, &c.overrides)
                .map_err(js_error)?;
            let inputs = Inputs::vehicle_resolved(
                &c.origin,
                resolved,
                &c.overrides,
                c.cycle,
                c.mode,
                c.step,
            );
            let inputs = match c.ambient {
                Some(a) => inputs.with_ambient(a),
                None => inputs,
            };
            self.run.summary.inputs = Some(Box::new(inputs));
        }
        text::summary_json(&self.run).map_err(js_error)
    }

    /// The names of its `timeseries.csv` columns (none without a history).
    pub fn column_names(&self) -> Vec<String> {
        text::timeseries_columns(&self.run)
            .unwrap_or_default()
            .iter()
            .map(|(name, _)| name.to_string())
            .collect()
    }

    /// One column of its time series (`speed_kmh`, `soc`, ...), or `undefined`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        text::timeseries_column(&self.run, name).map(|v| v.into_owned())
    }

    /// The text of a thermal run's `thermal.csv` (its thermal steps), or `undefined`.
    pub fn thermal_csv(&self) -> Option<String> {
        let thermal = self.run.thermal.as_ref()?;
        Some(text::columns_csv(&thermal.columns()))
    }

    /// The text of its `timeseries.csv` (empty without a history).
    pub fn timeseries_csv(&self) -> String {
        let columns = text::timeseries_columns(&self.run).unwrap_or_default();
        text::columns_csv(&text::views(&columns))
    }
}
