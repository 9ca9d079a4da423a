//! `evsim.Vehicle`: a vehicle file, read and checked, with its overrides.

use std::sync::{Arc, OnceLock};

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::convert::{evsim_err, path_arg, py_to_toml, to_py_err, toml_to_py};

/// A vehicle: a vehicle file's text, read and checked as ``evsim run --vehicle`` reads it,
/// with any overrides (the keys and checks of ``--set``).
///
/// Build one with :meth:`Vehicle.from_file` or :meth:`Vehicle.from_toml`. A vehicle does not
/// change; :meth:`with_overrides` returns a new one. It pickles (as its text and overrides), so
/// it can go to worker processes.
///
/// >>> import evsim
/// >>> v = evsim.Vehicle.from_file("vehicles/tesla-model-3-lr-awd-2022.toml")
/// >>> v.name
/// '2022 Tesla Model 3 Long Range AWD'
/// >>> heavier = v.with_overrides({"body.mass_kg": 2100.0})
/// >>> heavier.get("body.mass_kg")
/// 2100.0
#[pyclass(module = "evsim", frozen)]
pub struct Vehicle {
    origin: String,
    text: Arc<str>,
    overrides: Vec<String>,
    /// The overrides as numbers, while every one is a number: a template of the text builds
    /// those vehicles (the same vehicle as reading the text again, in a fraction of the time).
    numeric: Option<Vec<(String, f64)>>,
    /// The text read once, shared by the vehicles derived from it (`None`: it does not read).
    template: Arc<OnceLock<Option<evsim::vehicle::VehicleTemplate>>>,
    /// Every key with the value a run takes (for a summary's `inputs`), worked out once.
    resolved: OnceLock<Result<toml::Table, String>>,
    pub(crate) inner: Arc<evsim::Vehicle>,
}

impl Vehicle {
    fn build(origin: String, text: Arc<str>, overrides: Vec<String>) -> PyResult<Self> {
        let inner = evsim::Vehicle::from_toml_str(&origin, &text, &overrides).map_err(to_py_err)?;
        Ok(Self {
            origin,
            text,
            numeric: overrides.is_empty().then(Vec::new),
            overrides,
            template: Arc::new(OnceLock::new()),
            resolved: OnceLock::new(),
            inner: Arc::new(inner),
        })
    }

    /// What a summary's `inputs` says of a run of this vehicle over `cycle`.
    pub(crate) fn inputs(
        &self,
        cycle: evsim::results::CycleInputs,
        mode: &'static str,
        time_step_s: Option<f64>,
    ) -> PyResult<evsim::results::Inputs> {
        let resolved = self
            .resolved
            .get_or_init(|| {
                evsim::Vehicle::resolved_keys(&self.origin, &self.text, &self.overrides)
                    .map_err(|e| e.to_string())
            })
            .clone()
            .map_err(evsim_err)?;
        Ok(evsim::results::Inputs::vehicle_resolved(
            &self.origin,
            resolved,
            &self.overrides,
            cycle,
            mode,
            time_step_s,
        ))
    }

    /// This vehicle's text with `numeric` set, through the template; `None` where the template
    /// cannot build it (the text path then gives the vehicle, or the error the command line
    /// gives).
    fn templated(&self, numeric: &[(String, f64)]) -> Option<evsim::Vehicle> {
        let template = self.template.get_or_init(|| {
            let table: toml::Table =
                toml::from_str(self.text.strip_prefix('\u{feff}').unwrap_or(&self.text)).ok()?;
            evsim::vehicle::VehicleTemplate::new(&self.origin, table).ok()
        });
        let values: Vec<(&str, f64)> = numeric.iter().map(|(k, v)| (k.as_str(), *v)).collect();
        let origin = format!("{} (with --set)", self.origin);
        template.as_ref()?.build(&origin, &values).ok()
    }
}

/// A Python number (not a bool) as a float.
fn number(v: &Bound<'_, PyAny>) -> Option<f64> {
    use pyo3::types::{PyBool, PyFloat, PyInt};
    if v.is_instance_of::<PyBool>()
        || !(v.is_instance_of::<PyFloat>() || v.is_instance_of::<PyInt>())
    {
        return None;
    }
    v.extract().ok()
}

#[pymethods]
impl Vehicle {
    /// Reads a vehicle file (TOML). Unknown keys, missing keys and values out of range raise
    /// :class:`EvsimError` naming the file and the key.
    ///
    /// >>> evsim.Vehicle.from_file("no-such-file.toml")
    /// Traceback (most recent call last):
    /// ...
    /// evsim.EvsimError: no-such-file.toml: cannot read: No such file or directory (os error 2)
    #[staticmethod]
    fn from_file(path: &Bound<'_, PyAny>) -> PyResult<Self> {
        let path = path_arg(path)?;
        let text = evsim::read_text(&path).map_err(to_py_err)?;
        Self::build(path.display().to_string(), text.into(), Vec::new())
    }

    /// Reads a vehicle from TOML text; ``origin`` names it in error messages.
    #[staticmethod]
    #[pyo3(signature = (text, origin = "<string>"))]
    fn from_toml(text: &str, origin: &str) -> PyResult<Self> {
        Self::build(origin.to_string(), text.into(), Vec::new())
    }

    /// The vehicle as TOML text: the file as read when there are no overrides, else its keys
    /// with the overrides set (comments are not kept), which :meth:`from_toml` reads back to the
    /// same vehicle.
    fn to_toml(&self) -> PyResult<String> {
        evsim::files::path::text_with_overrides(&self.origin, &self.text, &self.overrides)
            .map_err(to_py_err)
    }

    /// A new vehicle with keys set: ``{"body.mass_kg": 1900.0, "battery.soc_initial": 0.9}``,
    /// with the keys and checks of ``evsim run --set`` (an unknown key or a value out of range
    /// raises :class:`EvsimError` naming it). Values are numbers, strings, bools or lists.
    ///
    /// >>> v = evsim.Vehicle.from_file("vehicles/tesla-model-3-lr-awd-2022.toml")
    /// >>> v.with_overrides({"body.mass_lb": 4000})
    /// Traceback (most recent call last):
    /// ...
    /// evsim.EvsimError: vehicles/tesla-model-3-lr-awd-2022.toml (with --set): unknown field `mass_lb`, expected one of `mass_kg`, ...
    fn with_overrides(&self, overrides: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut all = self.overrides.clone();
        let mut numeric = self.numeric.clone();
        for (k, v) in overrides.iter() {
            let key: String = k.extract().map_err(|_| {
                evsim_err("with_overrides: every key is a dotted string such as \"body.mass_kg\"")
            })?;
            let value = py_to_toml(&v, &key)?;
            all.push(format!("{key}={value}"));
            numeric = match (numeric, number(&v)) {
                (Some(mut n), Some(x)) => {
                    n.push((key, x));
                    Some(n)
                }
                _ => None,
            };
        }
        let built = numeric.as_deref().and_then(|n| self.templated(n));
        let inner = match built {
            Some(v) => Arc::new(v),
            None => Self::build(self.origin.clone(), self.text.clone(), all.clone())?.inner,
        };
        Ok(Self {
            origin: self.origin.clone(),
            text: self.text.clone(),
            overrides: all,
            numeric,
            template: self.template.clone(),
            resolved: OnceLock::new(),
            inner,
        })
    }

    /// The value a run takes for a dotted key (``"battery.capacity_ah"``): the file's, an
    /// override's, or the default of a key the file leaves out. A section name gives a dict.
    /// A key that is not set and has no default raises :class:`EvsimError`.
    ///
    /// >>> v = evsim.Vehicle.from_file("vehicles/tesla-model-3-lr-awd-2022.toml")
    /// >>> v.get("body.mass_kg"), v.get("body.rotating_inertia_kg_m2")  # the second a default
    /// (1927.8, 0.0)
    fn get<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        let table = evsim::Vehicle::resolved_keys(&self.origin, &self.text, &self.overrides)
            .map_err(to_py_err)?;
        let mut current = &toml::Value::Table(table);
        let mut walked = Vec::new();
        for part in key.split('.') {
            walked.push(part);
            current = current
                .as_table()
                .and_then(|t| t.get(part))
                .ok_or_else(|| {
                    evsim_err(format!(
                        "{}: `{}` is not set and has no default (or is not a key of a vehicle file)",
                        self.origin,
                        walked.join(".")
                    ))
                })?;
        }
        toml_to_py(py, current)
    }

    /// The vehicle's name (the file's ``name``).
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// Where the vehicle came from (a path, or the ``origin`` given to :meth:`from_toml`).
    #[getter]
    fn origin(&self) -> &str {
        &self.origin
    }

    /// The overrides applied, as ``key=value`` strings.
    #[getter]
    fn overrides(&self) -> Vec<String> {
        self.overrides.clone()
    }

    /// Warnings for values outside their typical ranges (the command line prints them).
    fn implausible(&self) -> Vec<String> {
        self.inner
            .implausible()
            .iter()
            .map(|i| i.to_string())
            .collect()
    }

    fn __repr__(&self) -> String {
        format!("Vehicle({:?}, origin={:?})", self.inner.name, self.origin)
    }

    /// Pickling: the text and the overrides, checked again when read back.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let restore = py.get_type::<Vehicle>().getattr("_restore")?;
        let args = (
            self.origin.clone(),
            self.text.to_string(),
            self.overrides.clone(),
        );
        PyTuple::new(py, [restore, args.into_pyobject(py)?.into_any()])
    }

    #[staticmethod]
    fn _restore(origin: String, text: String, overrides: Vec<String>) -> PyResult<Self> {
        Self::build(origin, text.into(), overrides)
    }
}
