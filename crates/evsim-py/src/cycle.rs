//! `evsim.Cycle`: a speed trace, built in, read from a file or given as arrays.

use std::sync::Arc;

use numpy::{AllowTypeChange, PyArray1, PyArrayLike1};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyTuple};

use crate::convert::{evsim_err, path_arg, to_py, to_py_err};
use evsim::cycle::SpeedCycle;
use evsim::PreparedCycle;

/// A cycle and its steps, prepared once for every run over it.
pub struct CycleData {
    pub cycle: SpeedCycle,
    pub prepared: PreparedCycle,
    /// Its identity in a summary's `inputs` (its data's hash), worked out once.
    identity: std::sync::OnceLock<evsim::results::CycleInputs>,
}

impl CycleData {
    pub fn identity(&self) -> evsim::results::CycleInputs {
        self.identity
            .get_or_init(|| evsim::results::CycleInputs::of(&self.cycle))
            .clone()
    }
}

/// A drive cycle: speed and grade against time, linear between points.
///
/// >>> import evsim
/// >>> udds = evsim.Cycle.builtin("udds")
/// >>> round(udds.duration_s), round(udds.distance_m / 1609.344, 2)
/// (1369, 7.45)
/// >>> udds.speed_mps.dtype, len(udds.time_s)
/// (dtype('float64'), 1370)
#[pyclass(module = "evsim", frozen)]
pub struct Cycle {
    pub(crate) data: Arc<CycleData>,
}

impl Cycle {
    pub(crate) fn new(cycle: SpeedCycle) -> Self {
        let prepared = PreparedCycle::new(&cycle);
        Self {
            data: Arc::new(CycleData {
                cycle,
                prepared,
                identity: std::sync::OnceLock::new(),
            }),
        }
    }

    /// A `Cycle`, a built-in name or a CSV path, as the cycle of a run.
    pub(crate) fn from_arg(obj: &Bound<'_, PyAny>) -> PyResult<Arc<CycleData>> {
        if let Ok(c) = obj.cast::<Cycle>() {
            return Ok(c.get().data.clone());
        }
        let name = path_arg(obj).map_err(|_| {
            evsim_err(
                "a cycle is an evsim.Cycle, a built-in name (see evsim.cycles()) or a CSV path",
            )
        })?;
        let cycle = evsim::cycle::resolve_cycle(&name.to_string_lossy()).map_err(to_py_err)?;
        Ok(Cycle::new(cycle).data)
    }
}

fn bytes_of(v: &[f64]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

fn f64s_of(b: &[u8]) -> PyResult<Vec<f64>> {
    if !b.len().is_multiple_of(8) {
        return Err(evsim_err("a pickled cycle's arrays are not whole numbers"));
    }
    Ok(b.chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
        .collect())
}

#[pymethods]
impl Cycle {
    /// A built-in cycle by name (``evsim.cycles()`` lists them: ``"udds"``, ``"hwfet"``, ...).
    ///
    /// >>> evsim.Cycle.builtin("ud")
    /// Traceback (most recent call last):
    /// ...
    /// evsim.EvsimError: ud: not a built-in cycle; the built-in cycles are udds, hwfet, ...
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        evsim::cycle::builtin(name).map(Cycle::new).ok_or_else(|| {
            evsim_err(format!(
                "{name}: not a built-in cycle; the built-in cycles are {}",
                evsim::cycle::builtin_names().join(", ")
            ))
        })
    }

    /// Reads a cycle CSV file (``time_s`` and ``speed_mps`` or ``speed_kmh`` or ``speed_mph``,
    /// optionally ``grade_pct``; ``#`` comment lines allowed), as ``--cycle FILE`` does.
    #[staticmethod]
    fn from_file(path: &Bound<'_, PyAny>) -> PyResult<Self> {
        let path = path_arg(path)?;
        SpeedCycle::from_csv_file(&path)
            .map(Cycle::new)
            .map_err(to_py_err)
    }

    /// A cycle from arrays (numpy arrays or lists): time in s (strictly increasing), speed in
    /// m/s (0 or more) and optionally grade in percent (rise over run × 100).
    ///
    /// >>> c = evsim.Cycle.from_arrays([0, 10, 20], [0.0, 10.0, 0.0], name="ramp")
    /// >>> c.distance_m
    /// 100.0
    /// >>> evsim.Cycle.from_arrays([0, 10, 5], [0, 1, 0])
    /// Traceback (most recent call last):
    /// ...
    /// evsim.EvsimError: ...time_s...
    #[staticmethod]
    #[pyo3(signature = (time_s, speed_mps, grade_pct = None, name = "custom"))]
    fn from_arrays(
        time_s: PyArrayLike1<'_, f64, AllowTypeChange>,
        speed_mps: PyArrayLike1<'_, f64, AllowTypeChange>,
        grade_pct: Option<PyArrayLike1<'_, f64, AllowTypeChange>>,
        name: &str,
    ) -> PyResult<Self> {
        let t = time_s.as_array().to_vec();
        let v = speed_mps.as_array().to_vec();
        let g: Vec<f64> = match &grade_pct {
            Some(g) => g.as_array().iter().map(|x| x / 100.0).collect(),
            None => Vec::new(),
        };
        let n = t.len();
        if v.len() != n || (!g.is_empty() && g.len() != n) {
            return Err(evsim_err(format!(
                "{name}: time_s has {n} values, speed_mps {}{}; they must be as long",
                v.len(),
                if g.is_empty() {
                    String::new()
                } else {
                    format!(", grade_pct {}", g.len())
                }
            )));
        }
        SpeedCycle::new(name, name, 0, t, v, g)
            .map(Cycle::new)
            .map_err(to_py_err)
    }

    /// The cycle's name.
    #[getter]
    fn name(&self) -> &str {
        self.data.cycle.name()
    }

    /// Time of each point, s.
    #[getter]
    fn time_s<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.data.cycle.time_s())
    }

    /// Speed at each point, m/s.
    #[getter]
    fn speed_mps<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.data.cycle.speed_mps())
    }

    /// Grade at each point, percent.
    #[getter]
    fn grade_pct<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let g: Vec<f64> = self.data.cycle.grade().iter().map(|x| x * 100.0).collect();
        PyArray1::from_vec(py, g)
    }

    /// Distance the trace covers, m.
    #[getter]
    fn distance_m(&self) -> f64 {
        self.data.cycle.stats().distance_m
    }

    /// Span from the first point to the last, s.
    #[getter]
    fn duration_s(&self) -> f64 {
        self.data.cycle.duration_s()
    }

    /// The figures ``evsim cycles`` prints: duration, distance, top and mean speed, idle share,
    /// steepest acceleration and deceleration (SI units).
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.data.cycle.stats())
    }

    fn __len__(&self) -> usize {
        self.data.cycle.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Cycle({:?}, {} points, {:.0} s, {:.2} km)",
            self.data.cycle.name(),
            self.data.cycle.len(),
            self.data.cycle.duration_s(),
            self.data.cycle.stats().distance_m / 1e3
        )
    }

    /// Pickling: the name and the three arrays as raw little-endian doubles (exact).
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let restore = py.get_type::<Cycle>().getattr("_restore")?;
        let c = &self.data.cycle;
        let args = (
            c.name().to_string(),
            PyBytes::new(py, &bytes_of(c.time_s())),
            PyBytes::new(py, &bytes_of(c.speed_mps())),
            PyBytes::new(py, &bytes_of(c.grade())),
        );
        PyTuple::new(py, [restore, args.into_pyobject(py)?.into_any()])
    }

    #[staticmethod]
    fn _restore(name: &str, time: &[u8], speed: &[u8], grade: &[u8]) -> PyResult<Self> {
        SpeedCycle::new(
            name,
            name,
            0,
            f64s_of(time)?,
            f64s_of(speed)?,
            f64s_of(grade)?,
        )
        .map(Cycle::new)
        .map_err(to_py_err)
    }
}
