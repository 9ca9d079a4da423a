//! The search: every candidate of a grid (each discrete variable at its steps, each continuous
//! one at `levels` values) evaluated in parallel, the best feasible one taken, and then each
//! continuous variable moved from it toward its better neighbour by bisection on the boundary
//! of feasibility (requirements are monotone in a size where a move lowers the objective, so
//! the boundary is where the best design lies), as long as that lowers the objective.

use rayon::prelude::*;
use serde::Serialize;

use super::evaluate::{Design, Evaluator};
use super::objective::{Criterion, Objective};
use crate::error::{Error, Result};

/// The most candidates a grid may hold.
pub const MAX_GRID: usize = 200_000;

/// Bisection steps on a continuous variable's boundary (a 2⁻²⁰ share of a grid interval).
const BISECTIONS: usize = 20;

/// A requirement no design within the bounds meets, and the best it reached.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Unmet {
    /// The requirement.
    pub name: &'static str,
    /// Its limit.
    pub limit: f64,
    /// The best value over the designs evaluated.
    pub best_value: f64,
    /// Its margin (negative).
    pub best_margin: f64,
    /// The variables' values of the design that reached it.
    pub at: Vec<f64>,
}

/// What the search found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sizing {
    /// The variables' keys, in order.
    pub keys: Vec<String>,
    /// The best feasible design (`None`: no design within the bounds meets every requirement).
    pub best: Option<Design>,
    /// Where no design is feasible: each requirement that no design meets, with the best
    /// reached.
    pub unmet: Vec<Unmet>,
    /// Designs evaluated, on the grid and in the refinement.
    pub evaluations: usize,
    /// The grid's size.
    pub grid: usize,
    /// The refinement's steps that lowered the objective.
    pub refinements: usize,
    /// For a Pareto objective, the front (the chosen design its knee).
    pub front: Option<super::pareto::Front>,
    /// The energy-management stage, where the spec asks for it.
    pub control: Option<super::control::ControlResult>,
    /// Rounds of sizing and energy management (1 without the stage).
    pub rounds: usize,
}

/// The grid's candidates: the full factorial of each variable's values, the first variable
/// slowest.
fn grid(ev: &Evaluator<'_>) -> Result<Vec<Vec<f64>>> {
    factorial(
        &ev.spec.variables,
        ev.spec.levels,
        MAX_GRID,
        &ev.spec.origin,
        "variable",
    )
}

/// The full factorial of `variables`' grids at `levels` (the first variable slowest), at most
/// `max` candidates (else an error on `key` of `origin`).
pub(super) fn factorial(
    variables: &[super::spec::Variable],
    levels: usize,
    max: usize,
    origin: &str,
    key: &str,
) -> Result<Vec<Vec<f64>>> {
    let axes: Vec<Vec<f64>> = variables.iter().map(|v| v.grid(levels)).collect();
    let total = axes
        .iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.len()))
        .filter(|&n| n <= max)
        .ok_or_else(|| {
            Error::invalid(
                origin,
                key,
                format!(
                    "the grid holds more than {max} candidates: take coarser steps or fewer levels"
                ),
            )
        })?;
    Ok((0..total)
        .map(|i| {
            let mut rest = i;
            let mut values = vec![0.0; axes.len()];
            for (k, a) in axes.iter().enumerate().rev() {
                values[k] = a[rest % a.len()];
                rest /= a.len();
            }
            values
        })
        .collect())
}

fn better(a: &Design, b: &Design) -> bool {
    a.feasible() && (!b.feasible() || a.objective < b.objective)
}

/// What one refinement can gain at most on the sizes objective from `x`: each continuous
/// variable's largest drop of the objective over one grid interval, summed (0 for an objective
/// that needs a run; the objective is taken as additive over the variables, as mass and cost
/// terms are).
fn reach(ev: &Evaluator<'_>, x: &[f64]) -> f64 {
    let Some(here) = ev.sizes_objective(x) else {
        return 0.0;
    };
    let mut gain = 0.0;
    for (i, var) in ev.spec.variables.iter().enumerate() {
        let Some(h) = var.interval(ev.spec.levels) else {
            continue;
        };
        // This variable's largest drop over one interval either way.
        let mut drop = 0.0f64;
        for side in [-1.0, 1.0] {
            let mut y = x.to_vec();
            y[i] = (x[i] + side * h).clamp(var.min, var.max);
            if let Some(there) = ev.sizes_objective(&y) {
                drop = drop.max(here - there);
            }
        }
        gain += drop;
    }
    gain
}

/// The discrete variables' values of a candidate, as a key.
fn discrete(ev: &Evaluator<'_>, x: &[f64]) -> Vec<u64> {
    ev.spec
        .variables
        .iter()
        .zip(x)
        .filter(|(v, _)| v.step.is_some())
        .map(|(_, x)| x.to_bits())
        .collect()
}

/// The grid's best feasible design of each combination of the discrete variables that the
/// refinement could still make the best, best first, and the evaluations it took. Where the
/// objective follows from the sizes alone (mass, cost), candidates are evaluated in order of
/// it, a chunk at a time in parallel, until no later one can beat the first feasible one even
/// refined; each stops at its first requirement missed.
fn grid_bests(ev: &Evaluator<'_>, candidates: &[Vec<f64>]) -> (Vec<Design>, usize, Option<Error>) {
    let chunk = 4 * rayon::current_num_threads().max(1);
    let sorted = ev.sizes_objective(&candidates[0]).is_some();
    let mut order: Vec<(f64, usize)> = candidates
        .iter()
        .enumerate()
        .map(|(i, c)| (ev.sizes_objective(c).unwrap_or(0.0), i))
        .collect();
    if sorted {
        order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    }
    let (mut evaluations, mut error) = (0, None);
    let mut bests: Vec<(Vec<u64>, Design)> = Vec::new();
    let mut bound = f64::INFINITY;
    for part in order.chunks(if sorted { chunk } else { order.len().max(1) }) {
        if sorted && part[0].0 >= bound {
            break;
        }
        let results: Vec<Result<Design>> = part
            .par_iter()
            .map(|&(_, i)| ev.evaluate_to(&candidates[i], true))
            .collect();
        evaluations += part.len();
        for r in results {
            match r {
                Ok(d) if d.feasible() => {
                    let key = discrete(ev, &d.values);
                    match bests.iter_mut().find(|(k, _)| *k == key) {
                        Some((_, b)) if better(&d, b) => *b = d,
                        Some(_) => {}
                        None => {
                            if bests.is_empty() {
                                bound = d.objective + reach(ev, &d.values) * (1.0 + 1e-9);
                            }
                            bests.push((key, d));
                        }
                    }
                }
                Ok(_) => {}
                Err(e) => {
                    error.get_or_insert(e);
                }
            }
        }
    }
    let mut out: Vec<Design> = bests.into_iter().map(|(_, d)| d).collect();
    out.sort_by(|a, b| a.objective.total_cmp(&b.objective));
    (out, evaluations, error)
}

/// The most rounds of sizing and energy management.
const MAX_ROUNDS: usize = 4;

/// Runs the search, and the energy-management stage at the chosen size; where the stage
/// changes the control keys, the search again with them, until a round leaves each within a
/// thousandth of its range of where it was (the size and its control values then agree), at
/// most [`MAX_ROUNDS`] rounds.
pub fn size(ev: &Evaluator<'_>) -> Result<Sizing> {
    let mut ev = ev.clone();
    let (mut evaluations, mut round) = (0, 0);
    loop {
        round += 1;
        let mut sizing = match &ev.spec.objective {
            Objective::Pareto(a, b) => pareto(&ev, a, b)?,
            Objective::Single(_) => single(&ev)?,
        };
        evaluations += sizing.evaluations;
        sizing.evaluations = evaluations;
        sizing.rounds = round;
        let Some(best) = &sizing.best else {
            return Ok(sizing);
        };
        let Some(c) = super::control::manage(&ev, best)? else {
            return Ok(sizing);
        };
        sizing.evaluations += c.evaluations;
        evaluations = sizing.evaluations;
        // Settled where no key moved by more than a thousandth of its range.
        let settled = ev.spec.energy_management.as_ref().is_some_and(|em| {
            em.variables
                .iter()
                .zip(c.values.iter().zip(&ev.controls))
                .all(|(v, (a, b))| (a - b).abs() <= 1e-3 * (v.max - v.min))
        });
        // The design as written: its sizes with the stage's control values.
        sizing.best = Some(c.design.clone());
        if settled || round == MAX_ROUNDS {
            sizing.control = Some(c);
            return Ok(sizing);
        }
        ev.controls = c.values;
    }
}

/// Every candidate of the grid evaluated (each to its first miss), the feasible ones' front
/// taken and its knee chosen.
fn pareto(ev: &Evaluator<'_>, a: &Criterion, b: &Criterion) -> Result<Sizing> {
    let candidates = grid(ev)?;
    let keys = ev.spec.variables.iter().map(|v| v.key.clone()).collect();
    let designs: Vec<Result<Design>> = candidates
        .par_iter()
        .map(|c| ev.evaluate_to(c, true))
        .collect();
    let mut error = None;
    let mut feasible = Vec::new();
    for d in designs {
        match d {
            Ok(d) if d.feasible() => feasible.push(d),
            Ok(_) => {}
            Err(e) => {
                error.get_or_insert(e);
            }
        }
    }
    let Some(grid_front) = super::pareto::front(feasible.clone(), a, b) else {
        return infeasible(ev, &candidates, candidates.len(), error);
    };
    // Each design of the grid's front refined by the moves that lower the first criterion and
    // leave the second no worse (less motor where the acceleration has room, say), and the
    // front taken again over them and the grid's.
    let refined: Vec<(Design, usize, usize)> = grid_front
        .designs
        .par_iter()
        .map(|d| {
            let second = b.minimised(d.criteria[1]);
            refine(ev, d.clone(), move |x: &Design| {
                x.feasible() && b.minimised(x.criteria[1]) <= second
            })
        })
        .collect();
    let mut evaluations = candidates.len() + 1;
    let mut refinements = 0;
    for (d, n, r) in refined {
        evaluations += n;
        refinements += r;
        feasible.push(d);
    }
    let front = super::pareto::front(feasible, a, b).unwrap_or(grid_front);
    let best = ev.evaluate(&front.designs[front.chosen].values)?;
    Ok(Sizing {
        keys,
        best: Some(best),
        unmet: Vec::new(),
        evaluations,
        grid: candidates.len(),
        refinements,
        front: Some(front),
        control: None,
        rounds: 1,
    })
}

/// No candidate feasible: every candidate evaluated in full, for the best each requirement
/// reached.
fn infeasible(
    ev: &Evaluator<'_>,
    candidates: &[Vec<f64>],
    evaluations: usize,
    error: Option<Error>,
) -> Result<Sizing> {
    let designs: Vec<Design> = candidates
        .par_iter()
        .filter_map(|c| ev.evaluate(c).ok())
        .collect();
    if designs.is_empty() {
        return Err(error.unwrap_or_else(|| {
            Error::invalid(&ev.spec.origin, "variable", "no candidate could be built")
        }));
    }
    Ok(Sizing {
        keys: ev.spec.variables.iter().map(|v| v.key.clone()).collect(),
        best: None,
        unmet: unmet(&designs),
        evaluations: evaluations + candidates.len(),
        grid: candidates.len(),
        refinements: 0,
        front: None,
        control: None,
        rounds: 1,
    })
}

/// The search for one criterion: the grid's best of each combination of the discrete
/// variables, refined on the boundary of feasibility.
fn single(ev: &Evaluator<'_>) -> Result<Sizing> {
    let candidates = grid(ev)?;
    let keys = ev.spec.variables.iter().map(|v| v.key.clone()).collect();
    let (bests, mut evaluations, error) = grid_bests(ev, &candidates);
    if bests.is_empty() {
        return infeasible(ev, &candidates, evaluations, error);
    }
    // Each combination's best refined, in order, while it could still win.
    let mut best: Option<Design> = None;
    let mut refinements = 0;
    for start in bests.into_iter().take(MAX_REFINED) {
        if let Some(b) = &best {
            if start.objective - reach(ev, &start.values) >= b.objective {
                continue;
            }
        }
        let (d, n, r) = refine(ev, start, Design::feasible);
        evaluations += n;
        refinements += r;
        if best.as_ref().is_none_or(|b| better(&d, b)) {
            best = Some(d);
        }
    }
    let Some(best) = best else {
        return Err(Error::invalid(
            &ev.spec.origin,
            "variable",
            "no feasible design was refined",
        ));
    };
    // The chosen design in full (the grid's stopped at its first miss: it had none).
    let best = ev.evaluate(&best.values)?;
    Ok(Sizing {
        keys,
        best: Some(best),
        unmet: Vec::new(),
        evaluations: evaluations + 1,
        grid: candidates.len(),
        refinements,
        front: None,
        control: None,
        rounds: 1,
    })
}

/// The most combinations of the discrete variables refined.
const MAX_REFINED: usize = 64;

/// Each continuous variable of `best` moved toward the neighbour the objective favours, to the
/// boundary of what `holds` (feasibility; for a Pareto front, feasibility and the second
/// criterion no worse) by bisection, twice over the variables: the design, the evaluations and
/// the moves that lowered the objective.
fn refine(
    ev: &Evaluator<'_>,
    mut best: Design,
    holds: impl Fn(&Design) -> bool,
) -> (Design, usize, usize) {
    let better = |a: &Design, b: &Design| holds(a) && a.objective < b.objective;
    let (mut evaluations, mut refinements) = (0, 0);
    for _round in 0..2 {
        for (i, var) in ev.spec.variables.iter().enumerate() {
            let Some(h) = var.interval(ev.spec.levels) else {
                continue;
            };
            for side in [-1.0, 1.0] {
                let mut far = best.values.clone();
                far[i] = (best.values[i] + side * h).clamp(var.min, var.max);
                if far[i] == best.values[i] {
                    continue;
                }
                let Ok(edge) = ev.evaluate(&far) else {
                    continue;
                };
                evaluations += 1;
                if better(&edge, &best) {
                    best = edge;
                    refinements += 1;
                    continue;
                }
                if edge.objective >= best.objective {
                    continue;
                }
                // The feasible `near` and the infeasible, better `far` bracket the boundary.
                let (mut near, mut far) = (best.values[i], far[i]);
                for _ in 0..BISECTIONS {
                    let mut mid = best.values.clone();
                    mid[i] = 0.5 * (near + far);
                    let Ok(d) = ev.evaluate(&mid) else {
                        far = mid[i];
                        continue;
                    };
                    evaluations += 1;
                    if holds(&d) {
                        near = mid[i];
                        if better(&d, &best) {
                            best = d;
                            refinements += 1;
                        }
                    } else {
                        far = mid[i];
                    }
                }
            }
        }
    }
    (best, evaluations, refinements)
}

/// Each requirement that no design meets, with the best value reached.
fn unmet(designs: &[Design]) -> Vec<Unmet> {
    let mut out: Vec<Unmet> = Vec::new();
    for d in designs {
        for c in &d.checks {
            match out.iter_mut().find(|u| u.name == c.name) {
                Some(u) if c.margin > u.best_margin => {
                    (u.best_value, u.best_margin, u.at) = (c.value, c.margin, d.values.clone());
                }
                Some(_) => {}
                None => out.push(Unmet {
                    name: c.name,
                    limit: c.limit,
                    best_value: c.value,
                    best_margin: c.margin,
                    at: d.values.clone(),
                }),
            }
        }
    }
    out.retain(|u| u.best_margin < 0.0);
    out
}
