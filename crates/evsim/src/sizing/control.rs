//! The energy-management stage: at the chosen size, the control keys the model has
//! (regeneration blending, the P-I gains of the paper's gain loop on a DC drive, any numeric
//! key) set to what uses the least energy on a cycle, every requirement still met. A grid over
//! the keys, then each continuous key by golden-section search within a grid interval of the
//! grid's best.

use rayon::prelude::*;
use serde::Serialize;

use super::evaluate::{Design, Evaluator};
use super::spec::{variables, SizingSpec, Variable, VariableFile};
use crate::error::{Error, Result};
use crate::keys::schema::section;
use crate::run::{run, RunSpec};
use crate::RunMode;

/// The most candidates the stage's grid may hold.
const MAX_GRID: usize = 20_000;

/// Golden-section steps on a continuous key (the interval shrinks by 0.618 each).
const GOLDEN_STEPS: usize = 24;

section! {
    /// `[energy_management]` as the file gives it.
    #[derive(Debug)]
    pub(super) struct ControlFile, defaults ControlFileDefaults {
        cycle: String => (optional "the consumption objective's cycle, else range_cycle") ["", "a built-in cycle or a CSV path", None, "the cycle whose battery Wh/km the second stage minimises at the chosen size ([energy_management]: optional)", Commented("\"udds\"")];
        mode: String => (given_or "backward".to_string(), shown "\"backward\"") ["", "\"backward\" or \"forward\" (needed for the DC drive's gain-loop keys)", None, "how that cycle runs", Commented("\"backward\"")];
        levels: usize => (default 5) ["", "2 to 33", None, "a continuous control key's values on the stage's grid", Commented("5")];
        variables as "variable": ControlVariableFile => (sections default) [];
    }
}

section! {
    /// An `[[energy_management.variable]]`: a control key and its bounds, read as a sizing
    /// variable is.
    #[derive(Debug)]
    pub(super) struct ControlVariableFile, defaults ControlVariableFileDefaults {
        key: String => (required) ["", "a numeric vehicle key that no variable or mass term names", None, "a control key ([[energy_management.variable]]): regeneration blending, the gain loop's gains", Commented("\"brakes.regen_full_speed_kmh\"")];
        min: f64 => (required) ["", "finite, below max", None, "its lowest value", Commented("5.0")];
        max: f64 => (required) ["", "finite", None, "its highest value", Commented("20.0")];
        step: f64 => (optional "continuous") ["", "> 0, within the bounds", None, "a discrete control key's step", Commented("1.0")];
    }
}

impl ControlVariableFile {
    /// The control key as a sizing variable.
    fn as_variable(&self) -> VariableFile {
        VariableFile {
            key: self.key.clone(),
            min: self.min,
            max: self.max,
            step: self.step,
        }
    }
}

/// The energy-management stage, read and checked.
#[derive(Debug, Clone, PartialEq)]
pub struct EnergyManagement {
    /// The cycle whose consumption (battery energy per km) it minimises.
    pub cycle: String,
    /// How that cycle runs.
    pub mode: RunMode,
    /// The control keys, with their bounds.
    pub variables: Vec<Variable>,
    /// A continuous key's values on the stage's grid.
    pub levels: usize,
}

impl SizingSpec {
    /// The spec with its energy-management stage read from `file`.
    pub(super) fn with_control(mut self, file: Option<&ControlFile>) -> Result<Self> {
        let Some(f) = file else {
            return Ok(self);
        };
        let origin = self.origin.clone();
        let bad = |key: &str, m: &str| Error::invalid(&origin, key, m);
        let consumption_cycle = self.objective.criteria().into_iter().find_map(|c| match c {
            super::objective::Criterion::Consumption(c) => Some(c.clone()),
            _ => None,
        });
        let cycle = match (&f.cycle, consumption_cycle, self.requirements.range_km) {
            (Some(c), _, _) => c.clone(),
            (None, Some(c), _) => c,
            (None, None, Some(_)) => self.requirements.range_cycle.clone(),
            (None, None, None) => {
                return Err(bad(
                    "energy_management.cycle",
                    "is needed: no consumption objective or range requirement names a cycle",
                ))
            }
        };
        let mode = f.mode.clone().unwrap_or_else(ControlFileDefaults::mode);
        let mode = match mode.as_str() {
            "backward" => RunMode::Backward,
            "forward" => RunMode::Forward,
            o => {
                return Err(Error::invalid(
                    &origin,
                    "energy_management.mode",
                    format!("found \"{o}\", expected \"backward\" or \"forward\""),
                ))
            }
        };
        if f.variables.is_empty() {
            return Err(bad(
                "energy_management.variable",
                "none given: at least one [[energy_management.variable]]",
            ));
        }
        let mut taken: Vec<&str> = self.variables.iter().map(|v| v.key.as_str()).collect();
        taken.push(&self.mass.mass_key);
        taken.extend(self.mass.terms.iter().map(|t| t.key.as_str()));
        let files: Vec<VariableFile> = f.variables.iter().map(|v| v.as_variable()).collect();
        let vars = variables(&origin, "energy_management.variable", &files, &taken)?;
        for (k, v) in vars.iter().enumerate() {
            if mode == RunMode::Backward && crate::sweep::forward_only(&v.key) {
                return Err(Error::invalid(
                    &origin,
                    &format!("energy_management.variable[{k}] ({})", v.key),
                    "is read by forward-facing runs only (the DC drive's armature and gain loop): set energy_management.mode = \"forward\"",
                ));
            }
        }
        if !(2..=33).contains(&f.levels) {
            return Err(Error::invalid(
                &origin,
                "energy_management.levels",
                format!("found {}, expected 2 to 33", f.levels),
            ));
        }
        self.energy_management = Some(EnergyManagement {
            cycle,
            mode,
            variables: vars,
            levels: f.levels,
        });
        Ok(self)
    }
}

/// What the stage found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ControlResult {
    /// The control keys, in order.
    pub keys: Vec<String>,
    /// The cycle and how it ran.
    pub cycle: String,
    /// `backward` or `forward`.
    pub mode: &'static str,
    /// The base file's values of the keys.
    pub base: Vec<f64>,
    /// The consumption with them at the chosen size, Wh/km (whether or not they meet every
    /// requirement there).
    pub base_wh_per_km: f64,
    /// The best values found.
    pub values: Vec<f64>,
    /// The consumption with them, Wh/km.
    pub wh_per_km: f64,
    /// The design at the chosen size with them, every requirement checked.
    pub design: Design,
    /// Each key's effect: the consumption over its grid values, the others at the grid's best
    /// (requirements not checked), the lowest and the highest, Wh/km. A key whose span is
    /// within 10⁻⁶ of the consumption keeps the value it had.
    pub spans: Vec<(f64, f64)>,
    /// Candidates evaluated.
    pub evaluations: usize,
}

/// One control candidate: its design (every requirement) and its battery consumption, Wh/km
/// (infinite where it misses one or cannot be built).
fn consumption(ev: &Evaluator<'_>, size: &Design, controls: &[f64]) -> (f64, Option<Design>) {
    let run = || -> Result<(f64, Design)> {
        let design = ev.evaluate_at(&size.values, controls, true)?;
        if !design.feasible() {
            return Ok((f64::INFINITY, design));
        }
        Ok((energy(ev, size, controls)?, design))
    };
    match run() {
        Ok((wh, d)) if wh.is_finite() => (wh, Some(d)),
        Ok((_, d)) => (f64::INFINITY, Some(d)),
        Err(_) => (f64::INFINITY, None),
    }
}

/// The battery consumption on the stage's cycle with `controls`, Wh/km, whether or not the
/// requirements hold.
fn energy(ev: &Evaluator<'_>, size: &Design, controls: &[f64]) -> Result<f64> {
    let (Some(em), Some(cycle)) = (&ev.spec.energy_management, &ev.control_cycle) else {
        return Err(Error::invalid(
            &ev.spec.origin,
            "energy_management",
            "was not read",
        ));
    };
    let v = ev.controlled_vehicle(&size.values, size.mass_kg, controls)?;
    let spec = match em.mode {
        RunMode::Backward => RunSpec::backward(),
        RunMode::Forward => RunSpec::forward(crate::run::FORWARD_STEP_S),
    };
    Ok(run(&v, cycle, &spec)?.summary.consumption_wh_per_km)
}

/// Whether `a` is lower than `b` by more than 10⁻⁶ of it (far below what a measurement
/// resolves): a key that does not move the consumption keeps the value first taken.
fn lower(a: f64, b: f64) -> bool {
    a < b - 1e-6 * b.abs()
}

/// Runs the stage at the chosen size `size` (`None` where the spec has none).
pub fn manage(ev: &Evaluator<'_>, size: &Design) -> Result<Option<ControlResult>> {
    let Some(em) = &ev.spec.energy_management else {
        return Ok(None);
    };
    let candidates = super::search::factorial(
        &em.variables,
        em.levels,
        MAX_GRID,
        &ev.spec.origin,
        "energy_management.variable",
    )?;
    let results: Vec<(f64, Option<Design>)> = candidates
        .par_iter()
        .map(|c| consumption(ev, size, c))
        .collect();
    // The values the size was found with, where they lie within the bounds (the file's, on
    // the first round), so that keys that do not move the consumption stay as they were.
    let base_wh = energy(ev, size, &ev.control_base)?;
    let (now_wh, now_design) = consumption(ev, size, &ev.controls);
    let within = em
        .variables
        .iter()
        .zip(&ev.controls)
        .all(|(v, &x)| (v.min..=v.max).contains(&x));
    let mut evaluations = candidates.len() + 2;
    let (mut best, mut best_wh) = match (within, now_design) {
        (true, Some(d)) if now_wh.is_finite() => (Some((ev.controls.clone(), d)), now_wh),
        _ => (None, f64::INFINITY),
    };
    for (c, (wh, d)) in candidates.iter().zip(results) {
        if lower(wh, best_wh) {
            (best, best_wh) = (d.map(|d| (c.clone(), d)), wh);
        }
    }
    let Some((mut values, mut design)) = best else {
        return Err(Error::invalid(
            &ev.spec.origin,
            "energy_management.variable",
            "no values of the control keys within their bounds meet every requirement at the chosen size",
        ));
    };
    // Each key over its grid, the others at the grid's best.
    let mut spans = Vec::new();
    for (i, var) in em.variables.iter().enumerate() {
        let xs = var.grid(em.levels);
        let whs: Vec<f64> = xs
            .par_iter()
            .map(|&x| {
                let mut c = values.clone();
                c[i] = x;
                energy(ev, size, &c).unwrap_or(f64::NAN)
            })
            .filter(|w| w.is_finite())
            .collect();
        evaluations += xs.len();
        let lo = whs.iter().copied().fold(best_wh, f64::min);
        let hi = whs.iter().copied().fold(best_wh, f64::max);
        spans.push((lo, hi));
    }
    // Keys that do not move the consumption back to the values the size was found with.
    let flat: Vec<bool> = spans.iter().map(|&(lo, hi)| !lower(lo, hi)).collect();
    if within && flat.contains(&true) {
        let kept: Vec<f64> = (0..values.len())
            .map(|i| if flat[i] { ev.controls[i] } else { values[i] })
            .collect();
        let (wh, d) = consumption(ev, size, &kept);
        evaluations += 1;
        if let (false, Some(d)) = (lower(best_wh, wh), d) {
            (best_wh, values, design) = (wh, kept, d);
        }
    }
    // Each continuous key that moves the consumption, by golden section within a grid
    // interval of the best.
    const INV_PHI: f64 = 0.618_033_988_749_894_9;
    for (i, var) in em.variables.iter().enumerate() {
        let Some(h) = var.interval(em.levels) else {
            continue;
        };
        if flat[i] {
            continue;
        }
        let (mut a, mut b) = ((values[i] - h).max(var.min), (values[i] + h).min(var.max));
        let at = |from: &[f64], x: f64| {
            let mut c = from.to_vec();
            c[i] = x;
            let (wh, d) = consumption(ev, size, &c);
            (wh, d, c)
        };
        for _ in 0..GOLDEN_STEPS {
            let (x1, x2) = (b - INV_PHI * (b - a), a + INV_PHI * (b - a));
            let from = values.clone();
            let ((w1, d1, c1), (w2, d2, c2)) = rayon::join(|| at(&from, x1), || at(&from, x2));
            evaluations += 2;
            for (w, d, c) in [(w1, d1, c1), (w2, d2, c2)] {
                if let (true, Some(d)) = (lower(w, best_wh), d) {
                    (best_wh, values, design) = (w, c, d);
                }
            }
            if w1 <= w2 {
                b = x2;
            } else {
                a = x1;
            }
        }
    }
    // The chosen values' design in full (the candidates stopped at their first miss).
    let design = ev
        .evaluate_at(&size.values, &values, false)
        .unwrap_or(design);
    Ok(Some(ControlResult {
        keys: em.variables.iter().map(|v| v.key.clone()).collect(),
        cycle: em.cycle.clone(),
        mode: match em.mode {
            RunMode::Backward => "backward",
            RunMode::Forward => "forward",
        },
        base: ev.control_base.clone(),
        base_wh_per_km: base_wh,
        values,
        wh_per_km: best_wh,
        design,
        spans,
        evaluations,
    }))
}
