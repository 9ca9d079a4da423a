//! The sweep file (TOML): a base vehicle, one or more cycles, and the parameters to vary.
//!
//! ```toml
//! vehicle = "../vehicles/tesla-model-3-lr-awd-2022.toml"   # relative to this file
//! cycles = ["udds", "hwfet"]
//!
//! [design]                 # for random parameters
//! samples = 1000
//! method = "latin_hypercube"   # or "random"
//! seed = 42
//!
//! [[parameter]]
//! key = "body.mass_kg"
//! start = 1500.0
//! stop = 2500.0
//! step = 100.0             # or: values = [1500, 1800, 2100]
//!
//! [[parameter]]
//! key = "road_load.c_n_per_mps2"
//! uniform = [0.28, 0.36]   # or: normal = [mean, standard deviation]
//! ```
//!
//! Grid parameters combine in full factorial; random parameters are drawn `samples` times for
//! each grid point; every combination runs on every cycle. Case `i` is
//! `((cycle · grid_points) + grid_point) · samples + sample`, and its values follow from `i`
//! alone.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::Deserialize;

use super::derived::{Derived, DerivedFile};
use super::design::{normal_quantile, permutation, unit, Axis, Method};
use crate::cycle::resolve_cycle;
use crate::error::{Error, Result};
use crate::sim::PreparedCycle;
use crate::vehicle::{Vehicle, VehicleTemplate};

/// The most cases one sweep may define.
pub const MAX_CASES: usize = 1_000_000_000;

/// Vehicle keys (or sections) that only a forward-facing run reads (`sim::dc_drive`).
const FORWARD_ONLY: [&str; 4] = [
    "motor.gain_controller",
    "motor.armature_inductance_h",
    "motor.current_loop_time_constant_s",
    "motor.max_voltage_v",
];

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    vehicle: PathBuf,
    cycles: Vec<String>,
    #[serde(default)]
    mode: crate::RunMode,
    time_step_s: Option<f64>,
    #[serde(default)]
    design: DesignFile,
    #[serde(default, rename = "parameter")]
    parameters: Vec<ParameterFile>,
    #[serde(default, rename = "derived")]
    derived: Vec<DerivedFile>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct DesignFile {
    samples: Option<usize>,
    method: Option<String>,
    #[serde(default)]
    seed: u64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ParameterFile {
    key: String,
    values: Option<Vec<f64>>,
    start: Option<f64>,
    stop: Option<f64>,
    step: Option<f64>,
    uniform: Option<[f64; 2]>,
    normal: Option<[f64; 2]>,
}

/// One varied parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Dotted key in the vehicle file.
    pub key: String,
    /// Its values.
    pub axis: Axis,
}

/// A loaded sweep.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The sweep file, for messages.
    pub origin: String,
    /// The base vehicle file, for messages.
    pub vehicle_origin: String,
    /// The base vehicle, read once; each case reads anew only the sections it changes.
    base: VehicleTemplate,
    /// The cycles, prepared once and shared by every case.
    pub cycles: Vec<Arc<PreparedCycle>>,
    /// The varied parameters, in file order.
    pub parameters: Vec<Parameter>,
    /// The keys that follow them, in file order.
    pub derived: Vec<Derived>,
    /// Backward-facing (the default; cases run side by side) or forward-facing.
    pub mode: crate::RunMode,
    /// The forward-facing run's step, s.
    pub time_step_s: f64,
    grid_sizes: Vec<usize>,
    grid_points: usize,
    samples: usize,
    method: Method,
    seed: u64,
    /// Latin hypercube strata order per random parameter.
    strata: Vec<Vec<u32>>,
    /// The design's identity: see [`Sweep::design_id`].
    design: u64,
}

/// One case's inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Index in the whole sweep.
    pub index: usize,
    /// The design point: the same for a point's cases on every cycle (the index within a
    /// cycle's cases), so that a point's UDDS row joins its HWFET row.
    pub sample: usize,
    /// Index into [`Sweep::cycles`].
    pub cycle: usize,
    /// One value per parameter, in [`Sweep::parameters`] order.
    pub values: Vec<f64>,
}

impl Sweep {
    /// Reads a sweep file and everything it names.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = crate::error::read_text(path)?;
        Self::from_toml_str(&path.display().to_string(), &text, path.parent())
    }

    /// Parses a sweep; relative paths are resolved against `base_dir`.
    pub fn from_toml_str(origin: &str, text: &str, base_dir: Option<&Path>) -> Result<Self> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let file: SweepFile = toml::from_str(text).map_err(|e| {
            let error = Error::toml(origin, &e);
            crate::keys::text_or_missing(crate::keys::Kind::Sweep, origin, text, error)
        })?;
        let vehicle_path = match base_dir {
            Some(d) if file.vehicle.is_relative() => d.join(&file.vehicle),
            _ => file.vehicle.clone(),
        };
        let vehicle_text =
            std::fs::read_to_string(&vehicle_path).map_err(|source| Error::Read {
                path: vehicle_path.clone(),
                source,
            })?;
        let vehicle_origin = vehicle_path.display().to_string();
        let base: toml::Table = toml::from_str(
            vehicle_text
                .strip_prefix('\u{feff}')
                .unwrap_or(&vehicle_text),
        )
        .map_err(|e| Error::toml(&vehicle_origin, &e))?;
        // The base must be a valid vehicle on its own.
        Vehicle::from_table(&vehicle_origin, base.clone())?;
        let base = VehicleTemplate::new(&vehicle_origin, base)?;
        if file.cycles.is_empty() {
            return Err(Error::invalid(
                origin,
                "cycles",
                "is empty; name at least one cycle",
            ));
        }
        let mut cycles = Vec::new();
        for name in &file.cycles {
            let resolved = match base_dir {
                Some(d)
                    if crate::cycle::builtin(name).is_none() && Path::new(name).is_relative() =>
                {
                    d.join(name).display().to_string()
                }
                _ => name.clone(),
            };
            cycles.push(Arc::new(PreparedCycle::new(&resolve_cycle(&resolved)?)));
        }
        let mut parameters = Vec::new();
        for (k, p) in file.parameters.iter().enumerate() {
            parameters.push(p.axis(origin, k)?);
        }
        let random = parameters.iter().any(|p| !matches!(p.axis, Axis::Grid(_)));
        let samples = match (random, file.design.samples) {
            (true, Some(0)) | (true, None) => {
                return Err(Error::invalid(
                    origin,
                    "design.samples",
                    "random parameters need design.samples (at least 1)",
                ))
            }
            (true, Some(n)) => n,
            (false, Some(_)) => {
                return Err(Error::invalid(
                    origin,
                    "design.samples",
                    "there are no random parameters (uniform or normal) to sample",
                ))
            }
            (false, None) => 1,
        };
        let method = match file.design.method.as_deref() {
            None | Some("latin_hypercube") => Method::LatinHypercube,
            Some("random") => Method::Random,
            Some(other) => {
                return Err(Error::invalid(
                    origin,
                    "design.method",
                    format!("found \"{other}\", expected \"latin_hypercube\" or \"random\""),
                ))
            }
        };
        let grid_sizes: Vec<usize> = parameters
            .iter()
            .filter_map(|p| {
                if let Axis::Grid(v) = &p.axis {
                    Some(v.len())
                } else {
                    None
                }
            })
            .collect();
        let mut total: u128 = cycles.len() as u128 * samples as u128;
        let mut grid_points = 1usize;
        for &n in &grid_sizes {
            total *= n as u128;
            grid_points = grid_points.saturating_mul(n);
        }
        if total > MAX_CASES as u128 {
            return Err(Error::invalid(
                origin,
                "parameter",
                format!("the sweep defines {total} cases; at most {MAX_CASES} are allowed"),
            ));
        }
        let seed = file.design.seed;
        let strata = if method == Method::LatinHypercube {
            parameters
                .iter()
                .enumerate()
                .filter(|(_, p)| !matches!(p.axis, Axis::Grid(_)))
                .map(|(k, _)| permutation(samples, seed, k as u64))
                .collect()
        } else {
            Vec::new()
        };
        let derived = super::derived::read(origin, &file.derived, &parameters)?;
        let time_step_s = match (file.mode, file.time_step_s) {
            (_, Some(h)) if !(h.is_finite() && h > 0.0) => {
                return Err(Error::invalid(origin, "time_step_s", format!("found {h}, expected a positive step in s")))
            }
            (crate::RunMode::Backward, Some(_)) => {
                return Err(Error::invalid(origin, "time_step_s", "applies to mode = \"forward\"; a backward-facing sweep takes the cycle's own steps"))
            }
            (_, h) => h.unwrap_or(0.1),
        };
        let design = design_hash(text, &vehicle_text, &cycles);
        let sweep = Self {
            mode: file.mode,
            time_step_s,
            origin: origin.to_string(),
            vehicle_origin,
            base,
            cycles,
            parameters,
            derived,
            grid_sizes,
            grid_points,
            samples,
            method,
            seed,
            strata,
            design,
        };
        sweep.check_extremes()?;
        Ok(sweep)
    }

    /// Number of cases.
    pub fn total_cases(&self) -> usize {
        self.cycles.len() * self.grid_points * self.samples
    }

    /// The inputs of case `index` (< [`Sweep::total_cases`]).
    pub fn case(&self, index: usize) -> Case {
        let sample = index % self.samples;
        let rest = index / self.samples;
        let mut grid = rest % self.grid_points;
        let cycle = rest / self.grid_points;
        // Grid digits: the last grid parameter varies fastest.
        let mut digits = vec![0usize; self.grid_sizes.len()];
        for (d, &n) in digits.iter_mut().zip(&self.grid_sizes).rev() {
            *d = grid % n;
            grid /= n;
        }
        let (mut g, mut r) = (0, 0);
        let values = self
            .parameters
            .iter()
            .enumerate()
            .map(|(k, p)| match &p.axis {
                Axis::Grid(v) => {
                    g += 1;
                    v[digits[g - 1]]
                }
                random => {
                    r += 1;
                    let u = match self.method {
                        Method::Random => unit(self.seed, sample as u64, k as u64),
                        Method::LatinHypercube => {
                            (f64::from(self.strata[r - 1][sample])
                                + unit(self.seed, sample as u64, k as u64))
                                / self.samples as f64
                        }
                    };
                    match random {
                        Axis::Uniform(lo, hi) => lo + (hi - lo) * u,
                        Axis::Normal(mean, sd) => mean + sd * normal_quantile(u),
                        Axis::Grid(_) => unreachable!(),
                    }
                }
            })
            .collect();
        Case {
            index,
            sample: index % (self.grid_points * self.samples),
            cycle,
            values,
        }
    }

    /// The design's identity, 16 hexadecimal digits: a hash of the sweep file, the base
    /// vehicle's file, every cycle's steps and this version of evsim. Shards of one design carry
    /// the same, so that `sweep merge` can refuse shards of different designs.
    pub fn design_id(&self) -> String {
        format!("{:016x}", self.design)
    }

    /// Builds the base vehicle with each parameter alone at its lowest and at its highest value
    /// (over the cases, for a random one): a key that the vehicle file does not take, or a range
    /// that reaches values it refuses, is an error before the first case runs, naming the
    /// parameter, the value and why. (Cases that combine values into a vehicle that cannot be
    /// built still run, with the reason in their error column.)
    fn check_extremes(&self) -> Result<()> {
        // A key that only the forward-facing run reads would give the same figures in every row.
        let backward = self.mode == crate::RunMode::Backward;
        for (k, p) in self.parameters.iter().enumerate() {
            // The gain loop changes the battery error, which no results column shows.
            if p.key.starts_with("motor.gain_controller.") {
                return Err(Error::invalid(
                    &self.origin,
                    &format!("parameter[{k}] ({})", p.key),
                    "moves the gain loop's battery error and settling, which no column of a sweep's results shows (every row would be the same); run the cases with evsim run --mode forward --set, whose summary.json has a dc_drive block",
                ));
            }
        }
        for (k, p) in self.parameters.iter().enumerate().filter(|_| backward) {
            if FORWARD_ONLY
                .iter()
                .any(|f| p.key == *f || p.key.starts_with(&format!("{f}.")))
            {
                return Err(Error::invalid(
                    &self.origin,
                    &format!("parameter[{k}] ({})", p.key),
                    "is read by forward-facing runs only (the DC drive's armature dynamics and gain loop), and this sweep runs backward-facing, so every row would be the same: set mode = \"forward\"",
                ));
            }
        }
        let mut low = vec![f64::INFINITY; self.parameters.len()];
        let mut high = vec![f64::NEG_INFINITY; self.parameters.len()];
        for (k, p) in self.parameters.iter().enumerate() {
            if let Axis::Grid(v) = &p.axis {
                low[k] = v.iter().copied().fold(f64::INFINITY, f64::min);
                high[k] = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            }
        }
        // The random parameters' extremes over the samples (the grid varies the rest).
        if self
            .parameters
            .iter()
            .any(|p| !matches!(p.axis, Axis::Grid(_)))
        {
            for sample in 0..self.samples {
                let case = self.case(sample);
                for (k, p) in self.parameters.iter().enumerate() {
                    if !matches!(p.axis, Axis::Grid(_)) {
                        low[k] = low[k].min(case.values[k]);
                        high[k] = high[k].max(case.values[k]);
                    }
                }
            }
        }
        for (k, p) in self.parameters.iter().enumerate() {
            for (which, value) in [("lowest", low[k]), ("highest", high[k])] {
                let origin = format!("{} ({} = {value})", self.vehicle_origin, p.key);
                // With the keys that follow it.
                let mut set = vec![(p.key.as_str(), value)];
                set.extend(
                    self.derived
                        .iter()
                        .filter(|d| d.from == k)
                        .map(|d| (d.key.as_str(), d.value(value))),
                );
                if let Err(e) = self.base.build(&origin, &set) {
                    return Err(Error::invalid(
                        &self.origin,
                        &format!("parameter[{k}] ({})", p.key),
                        format!("at its {which} value, {value}, the vehicle cannot be built: {e}"),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The derived keys' values for the parameters' `values`.
    pub fn derived_values<'s>(
        &'s self,
        values: &'s [f64],
    ) -> impl Iterator<Item = (&'s str, f64)> + 's {
        self.derived.iter().map(move |d| {
            (
                d.key.as_str(),
                d.value(values.get(d.from).copied().unwrap_or(0.0)),
            )
        })
    }

    /// The vehicle of a case: the base file with the case's values set.
    pub fn vehicle(&self, case: &Case) -> Result<Vehicle> {
        let mut values: Vec<(&str, f64)> = self
            .parameters
            .iter()
            .zip(&case.values)
            .map(|(p, &v)| (p.key.as_str(), v))
            .collect();
        values.extend(self.derived_values(&case.values));
        self.base.build(
            &format!("{} (case {})", self.vehicle_origin, case.index),
            &values,
        )
    }
}

impl ParameterFile {
    fn axis(&self, origin: &str, k: usize) -> Result<Parameter> {
        let key = format!("parameter[{k}] ({})", self.key);
        let finite = |v: f64, what: &str| {
            if v.is_finite() {
                Ok(v)
            } else {
                Err(Error::invalid(
                    origin,
                    &key,
                    format!("{what} is {v}; expected a finite number"),
                ))
            }
        };
        let axis = match (&self.values, self.start, self.stop, self.step, self.uniform, self.normal) {
            (Some(v), None, None, None, None, None) => {
                if v.is_empty() {
                    return Err(Error::invalid(origin, &key, "values is empty"));
                }
                for &x in v {
                    finite(x, "a value")?;
                }
                Axis::Grid(v.clone())
            }
            (None, Some(a), Some(b), Some(h), None, None) => {
                let (a, b, h) = (finite(a, "start")?, finite(b, "stop")?, finite(h, "step")?);
                if h <= 0.0 || b < a {
                    return Err(Error::invalid(origin, &key, "needs step > 0 and stop ≥ start"));
                }
                let n = ((b - a) / h + 1e-9).floor() as usize + 1;
                if n > 100_000_000 {
                    return Err(Error::invalid(origin, &key, format!("makes {n} values")));
                }
                Axis::Grid((0..n).map(|i| a + h * i as f64).collect())
            }
            (None, None, None, None, Some([lo, hi]), None) => {
                let (lo, hi) = (finite(lo, "uniform's low end")?, finite(hi, "uniform's high end")?);
                if hi <= lo {
                    return Err(Error::invalid(origin, &key, "uniform = [low, high] needs high > low"));
                }
                Axis::Uniform(lo, hi)
            }
            (None, None, None, None, None, Some([m, sd])) => {
                let (m, sd) = (finite(m, "normal's mean")?, finite(sd, "normal's standard deviation")?);
                if sd <= 0.0 {
                    return Err(Error::invalid(origin, &key, "normal = [mean, sd] needs sd > 0"));
                }
                Axis::Normal(m, sd)
            }
            _ => {
                return Err(Error::invalid(
                    origin,
                    &key,
                    "give exactly one of: values = [...], start/stop/step, uniform = [low, high], normal = [mean, sd]",
                ))
            }
        };
        Ok(Parameter {
            key: self.key.clone(),
            axis,
        })
    }
}

/// FNV-1a over the sweep file's text, the vehicle file's, each cycle's name and steps (time,
/// speed and grade, bit for bit) and evsim's version (see [`Sweep::design_id`]).
fn design_hash(sweep: &str, vehicle: &str, cycles: &[Arc<PreparedCycle>]) -> u64 {
    let mut h = crate::hash::Fnv1a::new();
    h.eat(env!("CARGO_PKG_VERSION").as_bytes());
    for text in [sweep, vehicle] {
        h.eat(&(text.len() as u64).to_le_bytes());
        h.eat(text.as_bytes());
    }
    for c in cycles {
        h.eat(c.name.as_bytes());
        h.eat(&(c.steps.len() as u64).to_le_bytes());
        for s in &c.steps {
            for x in [s.t, s.v, s.grade] {
                h.eat(&x.to_bits().to_le_bytes());
            }
        }
    }
    h.finish()
}
