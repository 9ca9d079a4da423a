//! Each requirement's margin against each design variable, the others held at the chosen
//! design's values: where the binding requirement turns, and how much room the others have.

use super::evaluate::{Design, Evaluator};
use crate::error::Result;
use crate::output::plot::{Figure, Panel, Series};

/// Points along a continuous variable.
const POINTS: usize = 41;

/// The margins along one variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Margins {
    /// The variable's key.
    pub key: String,
    /// Its values.
    pub x: Vec<f64>,
    /// Each requirement's margin at each value, % (held within −100 and 300 for the plot).
    pub margins: Vec<(&'static str, Vec<f64>)>,
    /// The mass at each value, kg.
    pub mass_kg: Vec<f64>,
}

/// The margins along every variable from `best`, its control values held (values that cannot
/// be built are left out).
pub fn margins(ev: &Evaluator<'_>, best: &Design) -> Result<Vec<Margins>> {
    let mut out = Vec::new();
    for (i, var) in ev.spec.variables.iter().enumerate() {
        let x: Vec<f64> = match var.step {
            Some(_) => var.grid(0),
            None => var.grid(POINTS),
        };
        let designs: Vec<Design> = {
            use rayon::prelude::*;
            x.par_iter()
                .filter_map(|&xi| {
                    let mut values = best.values.clone();
                    values[i] = xi;
                    ev.evaluate_at(&values, &best.controls, false).ok()
                })
                .collect()
        };
        let mut m = Margins {
            key: var.key.clone(),
            x: designs.iter().map(|d| d.values[i]).collect(),
            margins: best.checks.iter().map(|c| (c.name, Vec::new())).collect(),
            mass_kg: designs.iter().map(|d| d.mass_kg).collect(),
        };
        for d in &designs {
            for (name, values) in &mut m.margins {
                let margin = d
                    .checks
                    .iter()
                    .find(|c| c.name == *name)
                    .map_or(0.0, |c| c.margin);
                values.push((100.0 * margin).clamp(-100.0, 300.0));
            }
        }
        out.push(m);
    }
    Ok(out)
}

impl Margins {
    /// Its figure: the margins (0 is the limit) over the variable, and the mass.
    pub fn figure(&self, chosen: f64) -> Figure<'_> {
        Figure {
            name: format!("margins-{}", self.key.replace('.', "-")),
            title: format!(
                "Requirement margins against {} (the chosen design at {chosen:.4}, the other variables held)",
                self.key
            ),
            x_label: self.key.clone(),
            x: &self.x,
            panels: vec![
                Panel::new(
                    "margin (%; below 0: missed)",
                    self.margins
                        .iter()
                        .map(|(name, v)| Series::new(name, v, 1.0))
                        .collect(),
                ),
                Panel::new("mass (kg)", vec![Series::new("", &self.mass_kg, 1.0)]),
            ],
        }
    }
}
