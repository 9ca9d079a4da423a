//! One candidate design: its mass at the fixed point of its own components' sizes, the vehicle
//! built with it, each requirement's value and margin, and the objective.

use serde::Serialize;

use super::objective::{Criterion, Objective};
use super::spec::{RangeBasis, SizingSpec};
use crate::error::{Error, Result};
use crate::run::perf::{acceleration_run, holds, steepest_within, time_between};
use crate::run::{run, PreparedCycle, RunSpec};
use crate::vehicle::{Vehicle, VehicleTemplate};

/// The EPA's speed tolerance, ±2 mph, in km/h: the scale of the cycle-following margin.
const BAND_KMH: f64 = 2.0 * 1.609_344;

/// The mass fixed point's tolerance, kg.
pub const MASS_TOLERANCE_KG: f64 = 1e-6;

/// One requirement's outcome.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// What it is (`range_km`, `zero_to_100_kmh_s`, `top_speed_kmh`, `grade_pct`, `mass_kg`,
    /// `follow_cycle_outside_kmh`: the largest distance outside the EPA band, its margin that
    /// over the band's 2 mph, negative).
    pub name: &'static str,
    /// The design's value.
    pub value: f64,
    /// The requirement's limit.
    pub limit: f64,
    /// How far it is met, relative: ≥ 0 met, < 0 missed by that share (for a maximum,
    /// `limit/value − 1`; for a minimum, `value/limit − 1`).
    pub margin: f64,
}

/// A candidate evaluated.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Design {
    /// The variables' values, in the spec's order.
    pub values: Vec<f64>,
    /// Its mass at the fixed point, kg.
    pub mass_kg: f64,
    /// The fixed point's iterations.
    pub mass_iterations: usize,
    /// The mass by term: the glider, each per-unit term, the secondary (compounded) mass, kg.
    pub mass_breakdown: Vec<(String, f64)>,
    /// Each requirement asked for.
    pub checks: Vec<Check>,
    /// What the search minimises: the objective's (first) criterion as minimised (kg, cost,
    /// Wh/km, or the negative of a range in km).
    pub objective: f64,
    /// Each criterion of the objective, as it is (a range positive; a consumption infinite
    /// where the evaluation stopped at a missed requirement).
    pub criteria: Vec<f64>,
    /// The energy-management stage's control values, where it ran (in its variables' order).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub controls: Vec<f64>,
}

impl Design {
    /// Whether every requirement is met.
    pub fn feasible(&self) -> bool {
        self.checks.iter().all(|c| c.margin >= 0.0)
    }
}

/// What evaluates candidates: the spec with its base vehicle and cycles read once.
#[derive(Debug, Clone)]
pub struct Evaluator<'a> {
    /// The specification.
    pub spec: &'a SizingSpec,
    template: VehicleTemplate,
    /// The base file's values of the per-unit keys that are not variables.
    fixed: Vec<(String, f64)>,
    range_cycle: Option<PreparedCycle>,
    objective_cycle: Option<PreparedCycle>,
    follow_cycle: Option<PreparedCycle>,
    /// The energy-management stage's cycle.
    pub(super) control_cycle: Option<PreparedCycle>,
    /// The base file's values of the energy-management stage's keys.
    pub(super) control_base: Vec<f64>,
    /// The values of those keys that candidates are evaluated with (as `control_base` at
    /// first; the stage's result on a later round of the search).
    pub(super) controls: Vec<f64>,
    /// Candidates evaluated so far, by this evaluator and its clones (for progress).
    evaluated: std::sync::Arc<std::sync::atomic::AtomicUsize>,
}

fn lookup(table: &toml::Table, path: &str) -> Option<f64> {
    match crate::files::path::get_value(table, path)? {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

impl<'a> Evaluator<'a> {
    /// Reads the spec's base vehicle and cycles.
    pub fn new(spec: &'a SizingSpec) -> Result<Self> {
        let origin = spec.vehicle_file.display().to_string();
        let text = &spec.vehicle_text;
        let table: toml::Table = toml::from_str(text.strip_prefix('\u{feff}').unwrap_or(text))
            .map_err(|e| Error::toml(&origin, &e))?;
        let template = VehicleTemplate::new(&origin, table)?;
        let resolved = Vehicle::resolved_keys(&origin, text, &[])?;
        let mut keys: Vec<&str> = spec.mass.terms.iter().map(|t| t.key.as_str()).collect();
        for c in spec.objective.criteria() {
            if let Criterion::Cost(terms) = c {
                keys.extend(terms.iter().map(|t| t.key.as_str()));
            }
        }
        let mut fixed = Vec::new();
        for key in keys {
            if spec.variables.iter().any(|v| v.key == key) || fixed.iter().any(|(k, _)| k == key) {
                continue;
            }
            let v = lookup(&resolved, key).ok_or_else(|| {
                Error::invalid(
                    &spec.origin,
                    key,
                    format!("is neither a variable nor a numeric key of {origin}"),
                )
            })?;
            fixed.push((key.to_string(), v));
        }
        let cycle = |name: &str| -> Result<PreparedCycle> {
            Ok(PreparedCycle::new(&crate::cycle::resolve_cycle(name)?))
        };
        let range_cycle = match spec.requirements.range_km {
            Some(_) => Some(cycle(&spec.requirements.range_cycle)?),
            None => None,
        };
        let follow_cycle = match &spec.requirements.follow_cycle {
            Some(c) => Some(cycle(c)?),
            None => None,
        };
        let objective_cycle = match spec.objective.criteria().into_iter().find_map(|c| match c {
            Criterion::Consumption(c) => Some(c),
            _ => None,
        }) {
            Some(c) => Some(cycle(c)?),
            None => None,
        };
        let (control_cycle, control_base) = match &spec.energy_management {
            Some(em) => {
                let base = em
                    .variables
                    .iter()
                    .map(|v| {
                        lookup(&resolved, &v.key).ok_or_else(|| {
                            Error::invalid(
                                &spec.origin,
                                &format!("energy_management.variable ({})", v.key),
                                format!("is not a numeric key of {origin}"),
                            )
                        })
                    })
                    .collect::<Result<Vec<f64>>>()?;
                (Some(cycle(&em.cycle)?), base)
            }
            None => (None, Vec::new()),
        };
        Ok(Self {
            spec,
            template,
            fixed,
            range_cycle,
            objective_cycle,
            follow_cycle,
            control_cycle,
            controls: control_base.clone(),
            control_base,
            evaluated: Default::default(),
        })
    }

    /// A key's value in a candidate: the variable's, else the base file's.
    fn value_of(&self, key: &str, values: &[f64]) -> f64 {
        match self.spec.variables.iter().position(|v| v.key == key) {
            Some(i) => values[i],
            None => self
                .fixed
                .iter()
                .find(|(k, _)| k == key)
                .map_or(0.0, |(_, v)| *v),
        }
    }

    /// The mass of a candidate: the fixed point of `m = glider + Σ terms + compounding · m`,
    /// iterated from `glider + Σ terms` until a step changes it by less than
    /// [`MASS_TOLERANCE_KG`]; with its iterations and its breakdown.
    pub fn mass(&self, values: &[f64]) -> (f64, usize, Vec<(String, f64)>) {
        let m = &self.spec.mass;
        let mut breakdown = vec![("glider".to_string(), m.glider_kg)];
        for t in &m.terms {
            breakdown.push((t.key.clone(), t.per_unit * self.value_of(&t.key, values)));
        }
        let base: f64 = breakdown.iter().map(|(_, kg)| kg).sum();
        let (mut mass, mut iterations) = (base, 0);
        loop {
            let next = base + m.compounding * mass;
            iterations += 1;
            let done = (next - mass).abs() < MASS_TOLERANCE_KG || iterations >= 1000;
            mass = next;
            if done {
                break;
            }
        }
        breakdown.push(("secondary".to_string(), mass - base));
        (mass, iterations, breakdown)
    }

    /// The vehicle of a candidate, its mass set.
    pub fn vehicle(&self, values: &[f64], mass_kg: f64) -> Result<Vehicle> {
        self.controlled_vehicle(values, mass_kg, &self.controls)
    }

    /// [`Evaluator::vehicle`] with the energy-management stage's keys set to `controls`.
    pub fn controlled_vehicle(
        &self,
        values: &[f64],
        mass_kg: f64,
        controls: &[f64],
    ) -> Result<Vehicle> {
        let mut settings: Vec<(&str, f64)> = self
            .spec
            .variables
            .iter()
            .zip(values)
            .map(|(v, &x)| (v.key.as_str(), x))
            .collect();
        settings.push((self.spec.mass.mass_key.as_str(), mass_kg));
        if let Some(em) = &self.spec.energy_management {
            settings.extend(
                em.variables
                    .iter()
                    .zip(controls)
                    .map(|(v, &x)| (v.key.as_str(), x)),
            );
        }
        self.template.build(&self.spec.origin, &settings)
    }

    /// The objective where it follows from the sizes alone (mass and cost: no run needed).
    pub fn sizes_objective(&self, values: &[f64]) -> Option<f64> {
        match &self.spec.objective {
            Objective::Single(c) => self.sizes_criterion(c, values),
            Objective::Pareto(..) => None,
        }
    }

    /// A criterion's value where it follows from the sizes alone.
    fn sizes_criterion(&self, c: &Criterion, values: &[f64]) -> Option<f64> {
        match c {
            Criterion::Mass => Some(self.mass(values).0),
            Criterion::Cost(terms) => Some(
                terms
                    .iter()
                    .map(|t| t.per_unit * self.value_of(&t.key, values))
                    .sum(),
            ),
            Criterion::Consumption(_) | Criterion::Range => None,
        }
    }

    /// Evaluates a candidate: every requirement asked for, and the objective.
    pub fn evaluate(&self, values: &[f64]) -> Result<Design> {
        self.evaluate_to(values, false)
    }

    /// [`Evaluator::evaluate`], stopping at the first requirement missed where `stop` (the
    /// checks after it left out: the design is infeasible whatever they give).
    pub fn evaluate_to(&self, values: &[f64], stop: bool) -> Result<Design> {
        self.evaluate_at(values, &self.controls, stop)
    }

    /// Candidates evaluated so far by this evaluator and its clones (another thread may read
    /// it while a search runs, for progress).
    pub fn evaluated(&self) -> usize {
        self.evaluated.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// [`Evaluator::evaluate_to`] with the energy-management stage's keys at `controls`.
    pub fn evaluate_at(&self, values: &[f64], controls: &[f64], stop: bool) -> Result<Design> {
        self.evaluated
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let (mass_kg, mass_iterations, mass_breakdown) = self.mass(values);
        let v = self.controlled_vehicle(values, mass_kg, controls)?;
        let r = &self.spec.requirements;
        let mut checks = Vec::new();
        let at_least = |name, value: f64, limit: f64| Check {
            name,
            value,
            limit,
            margin: value / limit - 1.0,
        };
        let at_most = |name, value: f64, limit: f64| Check {
            name,
            value,
            limit,
            margin: if value > 0.0 {
                limit / value - 1.0
            } else {
                f64::INFINITY
            },
        };
        let none = RunSpec::backward();
        if let (Some(limit), Some(cycle)) = (r.range_km, &self.range_cycle) {
            let range = run(&v, cycle, &none)?.summary.range_km;
            let factor = match r.range_basis {
                RangeBasis::Unadjusted => 1.0,
                RangeBasis::Label => crate::label::ADJUSTMENT,
            };
            checks.push(at_least("range_km", range * factor, limit));
        }
        let missed = |checks: &Vec<Check>| stop && checks.iter().any(|c| c.margin < 0.0);
        let kmh = |x: f64| x / 3.6;
        if let Some(limit) = r.max_mass_kg {
            checks.push(at_most("mass_kg", mass_kg, limit));
        }
        if !missed(&checks) && (r.zero_to_100_kmh_max_s.is_some() || r.top_speed_min_kmh.is_some())
        {
            // To 100 km/h alone where the top speed is not asked for.
            let stop = r.top_speed_min_kmh.map_or(Some(kmh(100.0)), |_| None);
            let run = acceleration_run(&v, stop)?;
            if let Some(limit) = r.zero_to_100_kmh_max_s {
                let t = time_between(&run, 0.0, kmh(100.0)).unwrap_or(f64::INFINITY);
                checks.push(at_most("zero_to_100_kmh_s", t, limit));
            }
            if let Some(limit) = r.top_speed_min_kmh {
                let top = run.iter().map(|p| p.1).fold(0.0, f64::max) * 3.6;
                checks.push(at_least("top_speed_kmh", top, limit));
            }
        }
        if let (Some((grade_pct, speed_kmh)), false) = (r.grade, missed(&checks)) {
            let speed = kmh(speed_kmh);
            // To 2⁻¹⁴ of a rise over run of 1 (0.006 %).
            let steepest = steepest_within(|g| holds(&v, speed, g), 14)? * 100.0;
            checks.push(at_least("grade_pct", steepest, grade_pct));
        }
        if let (Some(cycle), false) = (&self.follow_cycle, missed(&checks)) {
            // The largest distance outside the band, over the band's 2 mph: 0 within it.
            let spec = RunSpec::forward(crate::run::FORWARD_STEP_S);
            let forward = run(&v, cycle, &spec)?.forward;
            let worst = forward.map_or(0.0, |f| f.tolerance.worst_kmh);
            checks.push(Check {
                name: "follow_cycle_outside_kmh",
                value: worst,
                limit: 0.0,
                margin: if worst > 0.0 { -worst / BAND_KMH } else { 0.0 },
            });
        }
        if let (Some(pct), false) = (r.battery_power_margin_pct, missed(&checks)) {
            // A powertrain without a pack has no such limit: the margin is as large as can be.
            let (available, demand) =
                crate::run::perf::battery_power_w(&v).unwrap_or((f64::INFINITY, 0.0));
            let ratio = available / demand.max(1e-9);
            checks.push(Check {
                name: "battery_power_margin_pct",
                value: 100.0 * (ratio - 1.0),
                limit: pct,
                margin: ratio / (1.0 + pct / 100.0) - 1.0,
            });
        }
        let mut criteria = Vec::new();
        for c in self.spec.objective.criteria() {
            let value = match (self.sizes_criterion(c, values), c) {
                (Some(x), _) => x,
                (None, Criterion::Range) => checks
                    .iter()
                    .find(|c| c.name == "range_km")
                    .map_or(0.0, |c| c.value),
                // A candidate stopped at a miss is infeasible whatever it uses: no run.
                (None, _) if missed(&checks) => f64::INFINITY,
                (None, _) => {
                    let cycle = self.objective_cycle.as_ref().ok_or_else(|| {
                        Error::invalid(&self.spec.origin, "objective_cycle", "was not read")
                    })?;
                    run(&v, cycle, &none)?.summary.consumption_wh_per_km
                }
            };
            criteria.push(value);
        }
        let first = self.spec.objective.criteria()[0];
        Ok(Design {
            values: values.to_vec(),
            mass_kg,
            mass_iterations,
            mass_breakdown,
            checks,
            objective: first.minimised(criteria[0]),
            criteria,
            controls: controls.to_vec(),
        })
    }
}
