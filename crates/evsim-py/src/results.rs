//! What a run gives Python: `Run` (summary, ledger, history) and `Table` (many runs' figures).

use std::sync::Mutex;

use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyModule, PyTuple};

use crate::convert::{evsim_err, json_to_py, to_py};

/// A run's figures, kept as the library's own until Python asks for them.
pub enum Summary {
    /// A vehicle run (its histories taken out).
    Vehicle(Box<evsim::Run>),
    /// A paper-model run.
    Paper(Box<evsim::paper::PaperSummary>),
    /// A run read back from a pickle.
    Json(serde_json::Value),
}

impl Summary {
    /// The summary as Python objects, the keys `summary.json` holds, with `inputs` where given.
    fn into_py<'py>(
        self,
        py: Python<'py>,
        inputs: Option<evsim::results::Inputs>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let inputs = inputs.map(Box::new);
        match self {
            Summary::Vehicle(mut r) => {
                r.summary.inputs = inputs;
                match &r.forward {
                    None => to_py(py, &r.summary),
                    Some(f) => to_py(py, &evsim::results::ForwardSummary::of(&r.summary, f)),
                }
            }
            Summary::Paper(mut s) => {
                s.inputs = inputs;
                to_py(py, s.as_ref())
            }
            Summary::Json(v) => json_to_py(py, &v),
        }
    }
}

/// What made a run, worked out when its summary is first read (the vehicle's keys are resolved
/// once per vehicle, the cycle's hash once per cycle).
pub type PendingInputs = Box<dyn FnOnce() -> PyResult<evsim::results::Inputs> + Send>;

/// One recorded signal.
pub enum Column {
    F64(Vec<f64>),
    U8(Vec<u8>),
}

/// Recorded signals, named as the CSV files' columns.
pub type Columns = Vec<(&'static str, Column)>;

/// Moves a vehicle history's vectors out as columns.
pub fn vehicle_columns(h: evsim::results::History) -> Columns {
    h.into_columns()
        .into_iter()
        .map(|(n, v)| (n, Column::F64(v)))
        .collect()
}

/// A run's signals as `timeseries.csv` holds them: [`vehicle_columns`], then a thermal run's
/// temperatures, HVAC and resistance factor at each row.
pub fn run_columns(run: &mut evsim::Run) -> Columns {
    let Some(h) = run.history.take() else {
        return Columns::default();
    };
    let thermal = run.thermal.as_ref().map(|t| t.at_times(h.time_s()));
    let mut columns = vehicle_columns(h);
    for (name, v) in thermal.into_iter().flatten() {
        columns.push((name, Column::F64(v)));
    }
    columns
}

/// The result of one run: ``summary`` (the keys of ``summary.json``), ``ledger`` (the energy
/// ledger, which closes to rounding error) and ``history`` (the signals of ``timeseries.csv``,
/// one numpy array each; empty when nothing was recorded).
///
/// >>> import evsim
/// >>> run = evsim.run(evsim.Vehicle.from_file("vehicles/chevrolet-bolt-ev-2017.toml"), "udds")
/// >>> s = run.summary  # at the wall, the charger's loss comes on top of the battery's energy
/// >>> s["consumption_wh_per_mi_wall"] > s["consumption_wh_per_mi"] > 0
/// True
/// >>> run.history["battery_power_w"].shape == run.history["time_s"].shape
/// True
/// >>> run.ledger["closure_relative_error"] < 1e-9
/// True
#[pyclass(module = "evsim", frozen)]
pub struct Run {
    summary: Mutex<Option<(Summary, Option<PendingInputs>)>>,
    summary_cache: PyOnceLock<Py<PyDict>>,
    history: Mutex<Option<Columns>>,
    history_cache: PyOnceLock<Py<PyDict>>,
    extra: Mutex<Option<Columns>>,
    extra_cache: PyOnceLock<Py<PyDict>>,
}

impl Run {
    /// A run of these figures and signals (`extra`: the DC drive's signals of a forward run).
    pub fn new(
        summary: Summary,
        inputs: Option<PendingInputs>,
        history: Columns,
        extra: Columns,
    ) -> Self {
        Self {
            summary: Mutex::new(Some((summary, inputs))),
            summary_cache: PyOnceLock::new(),
            history: Mutex::new(Some(history)),
            history_cache: PyOnceLock::new(),
            extra: Mutex::new(Some(extra)),
            extra_cache: PyOnceLock::new(),
        }
    }

    fn summary_dict<'py>(&self, py: Python<'py>) -> PyResult<&Py<PyDict>> {
        self.summary_cache.get_or_try_init(py, || {
            let (s, inputs) = self
                .summary
                .lock()
                .map_err(|_| evsim_err("a run's summary is unavailable"))?
                .take()
                .ok_or_else(|| evsim_err("a run's summary is unavailable"))?;
            let inputs = inputs.map(|f| f()).transpose()?;
            Ok(s.into_py(py, inputs)?.cast_into::<PyDict>()?.unbind())
        })
    }
}

/// A dict of numpy arrays from columns, the vectors handed to numpy without a copy.
fn columns_dict<'py>(py: Python<'py>, cell: &Mutex<Option<Columns>>) -> PyResult<Py<PyDict>> {
    let cols = cell
        .lock()
        .map_err(|_| evsim_err("a run's history is unavailable"))?
        .take()
        .unwrap_or_default();
    let d = PyDict::new(py);
    for (name, col) in cols {
        match col {
            Column::F64(v) => d.set_item(name, v.into_pyarray(py))?,
            Column::U8(v) => d.set_item(name, v.into_pyarray(py))?,
        }
    }
    Ok(d.unbind())
}

/// The library `module` (pandas or polars), with a message saying it is not a dependency.
fn import_frame_library<'py>(py: Python<'py>, module: &str) -> PyResult<Bound<'py, PyModule>> {
    py.import(module).map_err(|e| {
        pyo3::exceptions::PyImportError::new_err(format!(
            "{module} is not installed (evsim does not depend on it; pip install {module}): {e}"
        ))
    })
}

/// A DataFrame of the columns in `dict` with the library `module` (pandas or polars). Columns
/// all of float64 go to pandas as one two-dimensional block (one copy, no consolidation by
/// pandas: about a third of the time of a dict of columns).
fn frame<'py>(
    py: Python<'py>,
    module: &str,
    dict: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyAny>> {
    let m = import_frame_library(py, module)?;
    if module == "pandas" && !dict.is_empty() {
        let values: Vec<Bound<'py, PyAny>> = dict.values().iter().collect();
        let all_f64 = values
            .iter()
            .all(|v| v.cast::<numpy::PyArray1<f64>>().is_ok());
        if all_f64 {
            let np = py.import("numpy")?;
            let block = np.call_method1("stack", (values,))?.getattr("T")?;
            let kwargs = PyDict::new(py);
            kwargs.set_item("columns", dict.keys())?;
            kwargs.set_item("copy", false)?;
            return m.getattr("DataFrame")?.call((block,), Some(&kwargs));
        }
    }
    m.getattr("DataFrame")?.call1((dict,))
}

#[pymethods]
impl Run {
    /// The run's figures: the keys and values of ``summary.json``.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        Ok(self.summary_dict(py)?.bind(py).clone())
    }

    /// The energy ledger (``summary["ledger"]``): every watt-hour from the battery's chemistry
    /// to the road and the brakes, and its closure error.
    #[getter]
    fn ledger<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        match self.summary_dict(py)?.bind(py).get_item("ledger")? {
            Some(l) => Ok(l),
            None => Ok(py.None().into_bound(py)),
        }
    }

    /// The recorded signals, one numpy array (float64; ``quadrant`` uint8 in a paper run) per
    /// column of ``timeseries.csv``; empty with ``save_interval=0``.
    #[getter]
    fn history<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = self
            .history_cache
            .get_or_try_init(py, || columns_dict(py, &self.history))?;
        Ok(d.bind(py).clone())
    }

    /// A forward run of the paper's DC drive train: its armature and gain-loop signals (the
    /// columns of ``dc_drive.csv``); empty otherwise.
    #[getter]
    fn dc_drive_history<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = self
            .extra_cache
            .get_or_try_init(py, || columns_dict(py, &self.extra))?;
        Ok(d.bind(py).clone())
    }

    /// The history as a pandas DataFrame (pandas must be installed).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        frame(py, "pandas", &self.history(py)?)
    }

    /// The history as a polars DataFrame (polars must be installed).
    fn to_polars<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        frame(py, "polars", &self.history(py)?)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let s = self.summary(py)?;
        let get = |k: &str| -> PyResult<String> {
            Ok(match s.get_item(k)? {
                Some(v) => v.str()?.to_string(),
                None => "?".into(),
            })
        };
        Ok(format!(
            "Run(vehicle={}, cycle={}, {} samples)",
            get("vehicle")?,
            get("cycle")?,
            self.history(py)?
                .values()
                .get_item(0)
                .map(|a| a.len().unwrap_or(0))
                .unwrap_or(0)
        ))
    }

    /// Pickling: the summary as JSON text and the histories as numpy arrays.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let restore = py.get_type::<Run>().getattr("_restore")?;
        let json = py
            .import("json")?
            .call_method1("dumps", (self.summary(py)?,))?;
        let args = (json, self.history(py)?, self.dc_drive_history(py)?);
        PyTuple::new(py, [restore, args.into_pyobject(py)?.into_any()])
    }

    #[staticmethod]
    fn _restore(
        py: Python<'_>,
        summary: &str,
        history: Bound<'_, PyDict>,
        dc_drive: Bound<'_, PyDict>,
    ) -> PyResult<Self> {
        let v: serde_json::Value =
            serde_json::from_str(summary).map_err(|e| evsim_err(e.to_string()))?;
        let run = Run::new(Summary::Json(v), None, Vec::new(), Vec::new());
        let _ = run.history_cache.set(py, history.unbind());
        let _ = run.extra_cache.set(py, dc_drive.unbind());
        Ok(run)
    }
}

/// Many runs' figures, column by column: numpy arrays (float64 figures, NaN where a case could
/// not run and ``error`` says why), in case order.
///
/// >>> import evsim
/// >>> t = evsim.run_many([evsim.Vehicle.from_file("vehicles/chevrolet-bolt-ev-2017.toml")], ["udds", "hwfet"])
/// >>> len(t), t["cycle"].tolist()
/// (2, ['udds', 'hwfet'])
#[pyclass(module = "evsim", frozen)]
pub struct Table {
    columns: Py<PyDict>,
    rows: usize,
}

impl Table {
    /// A table of these columns, each `rows` long.
    pub fn new(columns: Bound<'_, PyDict>, rows: usize) -> Self {
        Self {
            columns: columns.unbind(),
            rows,
        }
    }
}

#[pymethods]
impl Table {
    /// The columns, by name, in order.
    #[getter]
    fn columns<'py>(&self, py: Python<'py>) -> Bound<'py, PyDict> {
        self.columns.bind(py).clone()
    }

    /// The column names, in order.
    fn keys<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(self.columns.bind(py).keys().into_any())
    }

    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        self.columns
            .bind(py)
            .get_item(name)?
            .ok_or_else(|| pyo3::exceptions::PyKeyError::new_err(name.to_string()))
    }

    fn __len__(&self) -> usize {
        self.rows
    }

    fn __contains__(&self, py: Python<'_>, name: &str) -> PyResult<bool> {
        self.columns.bind(py).contains(name)
    }

    /// The table as a pandas DataFrame (pandas must be installed).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        frame(py, "pandas", self.columns.bind(py))
    }

    /// The table as a polars DataFrame (polars must be installed).
    fn to_polars<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        frame(py, "polars", self.columns.bind(py))
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let names: Vec<String> = self
            .columns
            .bind(py)
            .keys()
            .iter()
            .map(|k| k.str().map(|s| s.to_string()))
            .collect::<PyResult<_>>()?;
        Ok(format!("Table({} rows: {})", self.rows, names.join(", ")))
    }

    /// Pickling: the columns.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let restore = py.get_type::<Table>().getattr("_restore")?;
        let args = (self.columns.bind(py).clone(), self.rows);
        PyTuple::new(py, [restore, args.into_pyobject(py)?.into_any()])
    }

    #[staticmethod]
    fn _restore(columns: Bound<'_, PyDict>, rows: usize) -> Self {
        Table::new(columns, rows)
    }
}

/// A float column with NaN where a value is missing.
pub fn nan_column<'py>(py: Python<'py>, v: &[Option<f64>]) -> Bound<'py, PyArray1<f64>> {
    v.iter()
        .map(|x| x.unwrap_or(f64::NAN))
        .collect::<Vec<f64>>()
        .into_pyarray(py)
}

/// A numpy array of Python objects (strings, or None), as pandas keeps text.
pub fn object_column<'py>(
    py: Python<'py>,
    items: Vec<Option<String>>,
) -> PyResult<Bound<'py, PyAny>> {
    let list = pyo3::types::PyList::new(py, items)?;
    let np = py.import("numpy")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", "O")?;
    np.call_method("array", (list,), Some(&kwargs))
}
