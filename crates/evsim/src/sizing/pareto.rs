//! A Pareto objective: every candidate of the grid evaluated, the feasible designs no other
//! beats on both criteria kept as the front, and its knee chosen: the point nearest the ideal
//! (each criterion's best over the front) once both are scaled to the front's span.

use serde::Serialize;

use super::evaluate::Design;
use super::objective::Criterion;
use crate::output::scatter::ScatterChart;

/// The front and what it was taken from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Front {
    /// The two criteria's names.
    pub criteria: [&'static str; 2],
    /// The two criteria's axis labels.
    #[serde(skip)]
    pub labels: [&'static str; 2],
    /// The front's designs, in order of the first criterion as minimised.
    pub designs: Vec<Design>,
    /// The index in `designs` of the chosen one (the knee).
    pub chosen: usize,
    /// Every feasible design's two criteria (the front's among them).
    pub feasible: Vec<[f64; 2]>,
}

/// The front of `feasible` designs over criteria `a` and `b`, its knee chosen (`None` where
/// there is none).
pub fn front(feasible: Vec<Design>, a: &Criterion, b: &Criterion) -> Option<Front> {
    let points: Vec<[f64; 2]> = feasible
        .iter()
        .map(|d| [d.criteria[0], d.criteria[1]])
        .collect();
    let key = |d: &Design| [a.minimised(d.criteria[0]), b.minimised(d.criteria[1])];
    let mut sorted = feasible;
    sorted.sort_by(|x, y| {
        let (p, q) = (key(x), key(y));
        p[0].total_cmp(&q[0]).then(p[1].total_cmp(&q[1]))
    });
    // Sorted by the first criterion, a design is on the front where it beats every design
    // before it on the second.
    let mut designs: Vec<Design> = Vec::new();
    let mut lowest = f64::INFINITY;
    for d in sorted {
        let k = key(&d);
        if k[1] < lowest {
            lowest = k[1];
            designs.push(d);
        }
    }
    if designs.is_empty() {
        return None;
    }
    let span = |i: usize| {
        let values: Vec<f64> = designs.iter().map(|d| key(d)[i]).collect();
        let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo, (hi - lo).max(f64::MIN_POSITIVE))
    };
    let (s0, s1) = (span(0), span(1));
    let distance = |d: &Design| {
        let k = key(d);
        let (z0, z1) = ((k[0] - s0.0) / s0.1, (k[1] - s1.0) / s1.1);
        z0 * z0 + z1 * z1
    };
    let chosen = (0..designs.len())
        .min_by(|&i, &j| distance(&designs[i]).total_cmp(&distance(&designs[j])))
        .unwrap_or(0);
    Some(Front {
        criteria: [a.name(), b.name()],
        labels: [a.label(), b.label()],
        designs,
        chosen,
        feasible: points,
    })
}

impl Front {
    /// Its chart: the feasible designs, the front and the chosen design, the second criterion
    /// against the first.
    pub fn chart(&self) -> ScatterChart {
        let pair = |d: &Design| (d.criteria[0], d.criteria[1]);
        ScatterChart::new(
            "pareto-front",
            &format!(
                "Pareto front: {} against {} ({} feasible designs, {} on the front, the knee chosen)",
                self.criteria[1],
                self.criteria[0],
                self.feasible.len(),
                self.designs.len()
            ),
            self.labels[0],
            self.labels[1],
            vec![
                (
                    "feasible designs".into(),
                    self.feasible.iter().map(|p| (p[0], p[1])).collect(),
                ),
                ("front".into(), self.designs.iter().map(pair).collect()),
                (
                    "chosen".into(),
                    vec![pair(&self.designs[self.chosen])],
                ),
            ],
        )
    }
}
