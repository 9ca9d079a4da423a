//! What the search minimises: one criterion (mass, cost, consumption on a cycle), or a Pareto
//! front over two of them and range.

use super::spec::PerUnit;
use crate::error::{Error, Result};

/// One figure a design is judged by.
#[derive(Debug, Clone, PartialEq)]
pub enum Criterion {
    /// The design's mass, kg (minimised).
    Mass,
    /// Σ cost per unit × key (minimised).
    Cost(Vec<PerUnit>),
    /// Wall consumption on a cycle, Wh/km (minimised).
    Consumption(String),
    /// The range requirement's range, km, as it counts it (maximised; a Pareto axis only).
    Range,
}

impl Criterion {
    /// Its name in the sizing file and the outputs.
    pub fn name(&self) -> &'static str {
        match self {
            Criterion::Mass => "mass",
            Criterion::Cost(_) => "cost",
            Criterion::Consumption(_) => "consumption",
            Criterion::Range => "range",
        }
    }

    /// Its axis label, with its unit.
    pub fn label(&self) -> &'static str {
        match self {
            Criterion::Mass => "mass (kg)",
            Criterion::Cost(_) => "cost",
            Criterion::Consumption(_) => "consumption (Wh/km)",
            Criterion::Range => "range (km)",
        }
    }

    /// Whether more of it is better.
    pub fn maximised(&self) -> bool {
        matches!(self, Criterion::Range)
    }

    /// The value as minimised: the figure, or its negative where more is better.
    pub fn minimised(&self, value: f64) -> f64 {
        if self.maximised() {
            -value
        } else {
            value
        }
    }
}

/// What the search minimises.
#[derive(Debug, Clone, PartialEq)]
pub enum Objective {
    /// One criterion (not range).
    Single(Criterion),
    /// The designs no other beats on both criteria; the chosen one the front's knee.
    Pareto(Criterion, Criterion),
}

impl Objective {
    /// The criteria, in order.
    pub fn criteria(&self) -> Vec<&Criterion> {
        match self {
            Objective::Single(c) => vec![c],
            Objective::Pareto(a, b) => vec![a, b],
        }
    }
}

/// What the file gives for the objective.
pub(super) struct ObjectiveFile<'a> {
    pub objective: &'a str,
    pub objective_cycle: Option<&'a str>,
    pub pareto: Option<&'a [String]>,
    pub cost: Vec<PerUnit>,
    pub has_range: bool,
}

/// The objective of a sizing file, each misuse named by its key.
pub(super) fn parse(origin: &str, f: ObjectiveFile<'_>) -> Result<Objective> {
    let bad = |key: &str, m: &str| Error::invalid(origin, key, m);
    let criterion = |name: &str, key: &str| -> Result<Criterion> {
        match name {
            "mass" => Ok(Criterion::Mass),
            "cost" if f.cost.is_empty() => Err(bad(
                "cost",
                "a cost objective needs [[cost]] entries (key, per_unit)",
            )),
            "cost" => Ok(Criterion::Cost(f.cost.clone())),
            "consumption" => match f.objective_cycle {
                Some(c) => Ok(Criterion::Consumption(c.to_string())),
                None => Err(bad(
                    "objective_cycle",
                    "is needed with a consumption objective",
                )),
            },
            "range" if key == "objective" => Err(bad(
                "objective",
                "range is a Pareto axis only (objective = \"pareto\", pareto = [\"mass\", \"range\"]); a single objective is minimised",
            )),
            "range" if !f.has_range => Err(bad(
                "pareto",
                "a range axis needs requirements.range_km (the least range a design must have) and its range_cycle",
            )),
            "range" => Ok(Criterion::Range),
            o => Err(Error::invalid(
                origin,
                key,
                format!("found \"{o}\", expected \"mass\", \"cost\", \"consumption\"{}", if key == "objective" { " or \"pareto\"" } else { " or \"range\"" }),
            )),
        }
    };
    let objective =
        match (f.objective, f.pareto) {
            ("pareto", Some([a, b])) if a != b => {
                Objective::Pareto(criterion(a, "pareto")?, criterion(b, "pareto")?)
            }
            ("pareto", Some(_)) => {
                return Err(bad(
                    "pareto",
                    "expected two different criteria of mass, cost, consumption and range",
                ))
            }
            ("pareto", None) => return Err(bad(
                "pareto",
                "is needed with objective = \"pareto\": two of mass, cost, consumption and range",
            )),
            (_, Some(_)) => return Err(bad("pareto", "applies with objective = \"pareto\"")),
            (o, None) => Objective::Single(criterion(o, "objective")?),
        };
    let uses_cycle = objective
        .criteria()
        .iter()
        .any(|c| matches!(c, Criterion::Consumption(_)));
    if f.objective_cycle.is_some() && !uses_cycle {
        return Err(bad("objective_cycle", "applies to a consumption objective"));
    }
    let uses_cost = objective
        .criteria()
        .iter()
        .any(|c| matches!(c, Criterion::Cost(_)));
    if !f.cost.is_empty() && !uses_cost {
        return Err(bad("cost", "applies to a cost objective"));
    }
    Ok(objective)
}
