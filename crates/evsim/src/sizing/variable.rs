//! A design variable of a sizing file (`[[variable]]`, and `[[energy_management.variable]]`):
//! its bounds, its grid, and the checks on a file's list of them.

use super::spec::VariableFile;
use crate::error::{Error, Result};

/// A design variable: a numeric key of the vehicle file within bounds, discrete with a step.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// The key.
    pub key: String,
    /// Its lowest value.
    pub min: f64,
    /// Its highest value.
    pub max: f64,
    /// Its step, for a discrete variable (values `min + k·step`).
    pub step: Option<f64>,
}

impl Variable {
    /// A continuous variable's grid interval at `levels` values (`None` for a discrete one).
    pub fn interval(&self, levels: usize) -> Option<f64> {
        match self.step {
            Some(_) => None,
            None => Some((self.max - self.min) / (levels.max(2) - 1) as f64),
        }
    }

    /// The values the search's grid takes: every step of a discrete variable, `levels` evenly
    /// spaced of a continuous one.
    pub fn grid(&self, levels: usize) -> Vec<f64> {
        match self.step {
            Some(step) => {
                let n = ((self.max - self.min) / step + 1e-9).floor() as usize;
                (0..=n).map(|k| self.min + k as f64 * step).collect()
            }
            None => {
                let n = levels.max(2) - 1;
                // (`min + k·interval`, the last at `max` exactly.)
                (0..=n)
                    .map(|k| self.min + (self.max - self.min) * k as f64 / n as f64)
                    .collect()
            }
        }
    }
}

/// The variables of `files` (named `what[k] (key)` in errors), none of them a key of
/// `forbidden` (the mass model's key, or the sizes' variables) nor given twice.
pub(super) fn variables(
    origin: &str,
    what: &str,
    files: &[VariableFile],
    forbidden: &[&str],
) -> Result<Vec<Variable>> {
    let mut out = Vec::new();
    for (k, v) in files.iter().enumerate() {
        let bad = |m: String| {
            Err(Error::invalid(
                origin,
                &format!("{what}[{k}] ({})", v.key),
                m,
            ))
        };
        if !(v.min.is_finite() && v.max.is_finite() && v.min < v.max) {
            return bad(format!(
                "min {} and max {}: expected finite bounds, min below max",
                v.min, v.max
            ));
        }
        if let Some(s) = v.step {
            if !(s.is_finite() && s > 0.0 && s <= v.max - v.min) {
                return bad(format!(
                    "step {s}: expected a positive step within the bounds"
                ));
            }
        }
        if forbidden.contains(&v.key.as_str()) {
            return bad(format!(
                "is the mass model's key or a sizing variable: {what} cannot set it"
            ));
        }
        if files[..k].iter().any(|w| w.key == v.key) {
            return bad("is given twice".into());
        }
        out.push(Variable {
            key: v.key.clone(),
            min: v.min,
            max: v.max,
            step: v.step,
        });
    }
    Ok(out)
}
