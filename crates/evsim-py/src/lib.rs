//! `import evsim`: the evsim library in Python, over its public API only (no physics here).
//! Runs release the GIL; results come back as numpy arrays without copying the signals.

use std::ffi::CString;
use std::sync::Arc;

use pyo3::prelude::*;
use pyo3::types::PyDict;

mod batch;
mod convert;
mod cycle;
mod results;
mod vehicle;

use convert::{evsim_err, path_arg, py_to_toml, to_py, to_py_err, EvsimError};
use cycle::Cycle;
use results::{Column, Run, Summary, Table};
use vehicle::Vehicle;

/// Warns (a `UserWarning`, as the command line's note) that the history is thinned.
fn warn(py: Python<'_>, message: &str) -> PyResult<()> {
    let message = CString::new(message).unwrap_or_default();
    PyErr::warn(
        py,
        &py.get_type::<pyo3::exceptions::PyUserWarning>(),
        &message,
        1,
    )
}

/// The recording interval for `steps` steps: as asked, but raised (with a warning) where the
/// history would pass the library's cap, as the command line does.
fn recording(py: Python<'_>, save_interval: usize, steps: usize) -> PyResult<usize> {
    let cap = evsim::run::MAX_HISTORY_ROWS;
    if save_interval > 0 && evsim::run::history_rows(steps, save_interval) > cap {
        let k = evsim::run::save_interval_for(steps, cap);
        warn(
            py,
            &format!("{steps} steps: recording every {k}-th step to keep the history within {cap} rows (save_interval to choose)"),
        )?;
        return Ok(k);
    }
    Ok(save_interval)
}

/// Runs a vehicle over a cycle and returns a :class:`Run`.
///
/// ``cycle`` is a :class:`Cycle`, a built-in name or a CSV path. ``mode`` is ``"backward"``
/// (quasi-static: the vehicle follows the trace exactly where it can) or ``"forward"`` (a
/// driver model follows the trace, with a time step of ``time_step_s``, 0.1 s by default).
/// ``save_interval`` records every n-th step (0: the summary only). The GIL is released while
/// the run goes.
///
/// >>> import evsim
/// >>> tesla = evsim.Vehicle.from_file("vehicles/tesla-model-3-lr-awd-2022.toml")
/// >>> run = evsim.run(tesla, evsim.Cycle.builtin("hwfet"), save_interval=0)
/// >>> run.history
/// {}
/// >>> round(run.summary["distance_km"], 2)
/// 16.51
/// >>> evsim.run(tesla, "udds", mode="sideways")
/// Traceback (most recent call last):
/// ...
/// evsim.EvsimError: mode "sideways": expected "backward" or "forward"
#[pyfunction]
#[pyo3(signature = (vehicle, cycle, mode = "backward", time_step_s = None, save_interval = 1, ambient_c = None, soak_c = None))]
#[allow(clippy::too_many_arguments)]
fn run(
    py: Python<'_>,
    vehicle: &Bound<'_, Vehicle>,
    cycle: &Bound<'_, PyAny>,
    mode: &str,
    time_step_s: Option<f64>,
    save_interval: usize,
    ambient_c: Option<f64>,
    soak_c: Option<f64>,
) -> PyResult<Run> {
    let v = vehicle.get().inner.clone();
    let c = Cycle::from_arg(cycle)?;
    let owner = vehicle.clone().unbind();
    let ambient = match (ambient_c, soak_c) {
        (None, Some(_)) => {
            return Err(evsim_err(
                "soak_c applies to a run at an ambient temperature (ambient_c)",
            ))
        }
        (None, None) => None,
        (Some(ambient_c), soak_c) => Some(evsim::thermal::Ambient { ambient_c, soak_c }),
    };
    let thermal = ambient.filter(|_| v.thermal.is_some());
    let pending = |c: Arc<cycle::CycleData>,
                   mode: &'static str,
                   step: Option<f64>|
     -> results::PendingInputs {
        Box::new(move || {
            let inputs = owner.get().inputs(c.identity(), mode, step)?;
            Ok(match thermal {
                Some(a) => inputs.with_ambient(a),
                None => inputs,
            })
        })
    };
    let spec = match mode {
        "backward" => {
            if time_step_s.is_some() {
                return Err(evsim_err(
                    "time_step_s applies to forward runs; a backward run takes the cycle's own steps",
                ));
            }
            evsim::RunSpec::backward()
        }
        "forward" => {
            let dt = time_step_s.unwrap_or(evsim::run::FORWARD_STEP_S);
            if !(dt.is_finite() && dt > 0.0) {
                return Err(evsim_err(format!(
                    "time_step_s = {dt}: expected a positive number of seconds"
                )));
            }
            evsim::RunSpec::forward(dt)
        }
        other => {
            return Err(evsim_err(format!(
                "mode {other:?}: expected \"backward\" or \"forward\""
            )))
        }
    }
    .at(ambient);
    let every = recording(py, save_interval, spec.steps(&c.prepared))?;
    let spec = spec.recording(evsim::Record::every(every));
    let mut r = py
        .detach(|| evsim::run(&v, &c.prepared, &spec))
        .map_err(to_py_err)?;
    let history = results::run_columns(&mut r);
    let extra = r
        .forward
        .as_mut()
        .and_then(|f| f.dc_history.take())
        .map(|h| {
            h.into_columns()
                .into_iter()
                .map(|(n, v)| (n, Column::F64(v)))
                .collect()
        })
        .unwrap_or_default();
    let step = match spec.mode {
        evsim::run::Mode::Forward { time_step_s, .. } => Some(time_step_s),
        evsim::run::Mode::Backward => None,
    };
    let inputs = pending(c.clone(), spec.mode.name(), step);
    Ok(Run::new(
        Summary::Vehicle(Box::new(r)),
        Some(inputs),
        history,
        extra,
    ))
}

/// Runs the paper's model (Mohd, Hassan & Aziz 2015): the embedded scenario by default, or a
/// paper scenario file, with ``overrides`` (``{"controller.ki_per_v_s": 0.1}``, the keys and
/// checks of ``--set``). ``save_interval`` overrides the scenario's recording interval.
///
/// >>> import evsim
/// >>> p = evsim.run_paper(save_interval=0)
/// >>> round(p.summary["motoring_energy_wh"]), round(p.summary["regen_energy_wh"])
/// (744, -414)
#[pyfunction]
#[pyo3(signature = (scenario = None, overrides = None, save_interval = None))]
fn run_paper(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    overrides: Option<&Bound<'_, PyDict>>,
    save_interval: Option<usize>,
) -> PyResult<Run> {
    let mut set = Vec::new();
    if let Some(d) = overrides {
        for (k, v) in d.iter() {
            let key: String = k.extract()?;
            let value = py_to_toml(&v, &key)?;
            set.push(format!("{key}={value}"));
        }
    }
    let s = match scenario {
        None => evsim::Scenario::from_toml_str(
            evsim::paper::scenario::PAPER_ORIGIN,
            evsim::paper::scenario::PAPER_TOML,
            None,
            &set,
        ),
        Some(p) => {
            let path = path_arg(p)?;
            let text = evsim::read_text(&path).map_err(to_py_err)?;
            if evsim::DriveScenario::is_drive_scenario(&text) {
                return Err(evsim_err(format!(
                    "{}: a drive scenario (a vehicle on a cycle), not a paper scenario: load its vehicle with evsim.Vehicle and use evsim.run",
                    path.display()
                )));
            }
            evsim::Scenario::from_toml_str(&path.display().to_string(), &text, path.parent(), &set)
        }
    }
    .map_err(to_py_err)?;
    let mut options = s.options;
    let steps = s.model.validate(&s.origin).map_err(to_py_err)?;
    options.save_interval = recording(py, save_interval.unwrap_or(options.save_interval), steps)?;
    let inputs = evsim::results::Inputs::paper(&s, &set).map_err(to_py_err)?;
    let model = Arc::new(s.model);
    let origin = s.origin.clone();
    let mut r = py
        .detach(|| evsim::run_paper(&model, options, &origin))
        .map_err(to_py_err)?;
    r.summary.reference = s.reference;
    let history = match r.history.take() {
        Some(h) => {
            let (numeric, quadrant) = h.into_columns();
            let mut cols: Vec<(&'static str, Column)> = numeric
                .into_iter()
                .map(|(n, v)| (n, Column::F64(v)))
                .collect();
            cols.push(("quadrant", Column::U8(quadrant)));
            cols
        }
        None => Vec::new(),
    };
    let pending: results::PendingInputs = Box::new(move || Ok(inputs));
    Ok(Run::new(
        Summary::Paper(Box::new(r.summary)),
        Some(pending),
        history,
        Vec::new(),
    ))
}

/// The vehicle's EPA-style label figures (``evsim label``): the city and highway cycles, the
/// adjusted consumption, MPGe and range, as a dict (the keys of ``label.json``).
///
/// >>> import evsim
/// >>> lab = evsim.label(evsim.Vehicle.from_file("vehicles/tesla-model-3-lr-awd-2022.toml"))
/// >>> lab["city"]["wall_wh_per_mi"] < lab["highway"]["wall_wh_per_mi"]
/// True
/// >>> lab["range_km"] > 400
/// True
#[pyfunction]
#[pyo3(signature = (vehicle, ambient_c = None))]
fn label<'py>(
    py: Python<'py>,
    vehicle: &Bound<'py, Vehicle>,
    ambient_c: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let v = vehicle.get().inner.clone();
    let l = py
        .detach(|| evsim::label::label_at(&v, ambient_c))
        .map_err(to_py_err)?;
    to_py(py, &l)
}

/// The vehicle's performance (``evsim perf``): 0-100 km/h and other times, top speed, the
/// grades it holds, as a dict (the keys of ``perf.json``).
///
/// >>> import evsim
/// >>> p = evsim.perf(evsim.Vehicle.from_file("vehicles/tesla-model-3-lr-awd-2022.toml"))
/// >>> p["zero_to_60_mph_s"] < p["zero_to_100_kmh_s"]
/// True
#[pyfunction]
#[pyo3(signature = (vehicle, ambient_c = None))]
fn perf<'py>(
    py: Python<'py>,
    vehicle: &Bound<'py, Vehicle>,
    ambient_c: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let v = vehicle.get().inner.clone();
    let p = py
        .detach(|| evsim::run::perf::performance_at(&v, ambient_c))
        .map_err(to_py_err)?;
    to_py(py, &p)
}

/// Sizes a vehicle to its requirements (``evsim size SPEC``): the sizing file's search, and
/// its energy-management stage where it has one, as a dict with the keys of ``sizing.json``
/// and ``design_toml``, the chosen design's vehicle file (``None`` where no design within the
/// bounds meets every requirement; ``unmet`` then says which requirement, and the best
/// reached). Paths in the file are relative to it. The search runs with the GIL released.
///
/// >>> import evsim
/// >>> s = evsim.size("examples/size-wltc-400km.toml")
/// >>> s["feasible"], s["keys"][0]
/// (True, 'battery.cells_parallel')
/// >>> range_km = next(c for c in s["best"]["checks"] if c["name"] == "range_km")
/// >>> range_km["value"] >= 400.0
/// True
/// >>> design = evsim.Vehicle.from_toml(s["design_toml"])
/// >>> evsim.run(design, "wltc3b").summary["range_km"] == range_km["value"]
/// True
#[pyfunction]
fn size<'py>(py: Python<'py>, spec: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let path = path_arg(spec)?;
    let (mut report, design) = py
        .detach(|| -> evsim::Result<(serde_json::Value, Option<String>)> {
            let started = std::time::Instant::now();
            let spec = evsim::sizing::SizingSpec::from_file(&path)?;
            let ev = evsim::sizing::Evaluator::new(&spec)?;
            let sizing = evsim::sizing::size(&ev)?;
            let seconds = started.elapsed().as_secs_f64();
            let name = path.display().to_string();
            let design = match sizing.best {
                Some(_) => Some(evsim::sizing::design_text(&spec, &sizing, &name)?),
                None => None,
            };
            Ok((
                evsim::sizing::report(&name, &spec, &sizing, seconds),
                design,
            ))
        })
        .map_err(to_py_err)?;
    report["design_toml"] = design.map_or(serde_json::Value::Null, serde_json::Value::String);
    convert::json_to_py(py, &report)
}

/// The built-in cycles' names.
///
/// >>> import evsim
/// >>> "udds" in evsim.cycles() and "hwfet" in evsim.cycles()
/// True
#[pyfunction]
fn cycles() -> Vec<&'static str> {
    evsim::cycle::builtin_names().to_vec()
}

/// evsim: electric-vehicle drive-train simulation (backward- and forward-facing runs, sweeps,
/// EPA figures, the Mohd-Hassan-Aziz paper model), with results as numpy arrays.
///
/// >>> import evsim
/// >>> bolt = evsim.Vehicle.from_file("vehicles/chevrolet-bolt-ev-2017.toml")
/// >>> run = evsim.run(bolt, "udds")
/// >>> run.summary["distance_km"] > 11.9, len(run.history["speed_kmh"])
/// (True, 1370)
#[pymodule]
#[pyo3(name = "evsim")]
fn evsim_py(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("EvsimError", m.py().get_type::<EvsimError>())?;
    m.add_class::<Vehicle>()?;
    m.add_class::<Cycle>()?;
    m.add_class::<Run>()?;
    m.add_class::<Table>()?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(run_paper, m)?)?;
    m.add_function(wrap_pyfunction!(batch::run_many, m)?)?;
    m.add_function(wrap_pyfunction!(batch::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(batch::merge, m)?)?;
    m.add_function(wrap_pyfunction!(label, m)?)?;
    m.add_function(wrap_pyfunction!(perf, m)?)?;
    m.add_function(wrap_pyfunction!(size, m)?)?;
    m.add_function(wrap_pyfunction!(cycles, m)?)?;
    Ok(())
}
