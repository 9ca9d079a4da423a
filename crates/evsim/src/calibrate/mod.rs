//! Calibration: the values of a few numeric keys of a vehicle file for which its predicted
//! unadjusted wall consumption meets measured figures on named cycles.
//!
//! One key and one measurement: a bracketed root search. From the file's value the bracket
//! widens geometrically (×2, ÷2, and through zero to negative values where the key takes them)
//! until the residual changes sign, stopping where the vehicle refuses the value (the key's valid
//! range is the model's own check); then bisection and secant steps (Illinois) to a relative
//! residual of 10⁻⁶. More keys or measurements: damped Gauss-Newton (Levenberg-Marquardt) on the
//! relative residuals, with finite-difference derivatives, each step held within the values the
//! vehicle accepts. Every evaluation is a backward run per cycle, so a fit takes milliseconds.

use crate::cycle::SpeedCycle;
use crate::error::{Error, Result};
use crate::run::{run, PreparedCycle, RunSpec};
use crate::vehicle::VehicleTemplate;

mod text;
pub use text::{calibrate_text, set_in_text, Calibration};

/// The key the docs recommend for fitting a vehicle to one measured cycle: the driveline's
/// efficiency (`driveline.efficiency`, which the regeneration's takes too unless a file gives
/// it), a share of every watt between the motor and the wheels. Across the 2022 EPA fleet, what
/// the model misses from maker to maker is mostly a loss in proportion to the drive's work,
/// about as large on the highway as in the city; fitted on UDDS, this key carries over to HWFET
/// best of the keys tried (see `docs/vehicle-model.md`). It cannot exceed 1, so a vehicle the
/// model over-predicts by more than the default's 3 % stays above its measurement.
pub const RECOMMENDED_KEY: &str = "driveline.efficiency";

/// The largest trace miss a calibration run may have, km/h: a value at which the vehicle no
/// longer drives the cycle (a draw the pack cannot serve) is outside the fit's range.
pub const MAX_TRACE_MISS_KMH: f64 = 0.5;

/// A measured consumption on a cycle.
#[derive(Debug, Clone)]
pub struct Measurement {
    /// Name shown in reports.
    pub name: String,
    /// The cycle.
    pub cycle: SpeedCycle,
    /// Unadjusted wall consumption, Wh/mi.
    pub wh_per_mi: f64,
}

/// A fit's result.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Fit {
    /// Each key and its fitted value.
    pub values: Vec<(String, f64)>,
    /// Each measurement: name, measured and predicted Wh/mi.
    pub residuals: Vec<(String, f64, f64)>,
    /// Vehicles built and run.
    pub evaluations: usize,
}

impl Fit {
    /// The largest |predicted/measured − 1|.
    pub fn worst_relative_residual(&self) -> f64 {
        self.residuals
            .iter()
            .map(|r| (r.2 / r.1 - 1.0).abs())
            .fold(0.0, f64::max)
    }
}

struct Problem<'a> {
    template: &'a VehicleTemplate,
    origin: &'a str,
    keys: &'a [String],
    targets: Vec<(PreparedCycle, f64)>,
    evaluations: usize,
}

impl Problem<'_> {
    /// Relative residuals at `x`, or the vehicle's error for values it refuses.
    fn residuals(&mut self, x: &[f64]) -> Result<Vec<f64>> {
        self.evaluations += 1;
        let values: Vec<(&str, f64)> = self
            .keys
            .iter()
            .map(|k| k.as_str())
            .zip(x.iter().copied())
            .collect();
        let vehicle = self.template.build(self.origin, &values)?;
        self.targets
            .iter()
            .map(|(cycle, measured)| {
                let run = run(&vehicle, cycle, &RunSpec::backward())?;
                if run.summary.trace_miss_max_kmh > MAX_TRACE_MISS_KMH {
                    return Err(Error::invalid(
                        self.origin,
                        &self.keys.join(", "),
                        format!(
                            "at {x:?} the vehicle misses its cycle by {:.1} km/h",
                            run.summary.trace_miss_max_kmh
                        ),
                    ));
                }
                Ok(run.summary.consumption_wh_per_mi_wall / measured - 1.0)
            })
            .collect()
    }
}

/// What a fit of one key to one measurement does when no value the vehicle accepts meets it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unmet {
    /// Fail, naming the closest value and how far it leaves the prediction.
    Fail,
    /// Take the closest accepted value; the fit's residual says by how much it misses.
    Closest,
}

/// Fits `keys` of the vehicle `template` (from `origin`) to `measured`; `start` holds each key's
/// value in the file. A key the file lacks and its default (`start` none) starts at 1, or 0 for
/// keys that end in `_w`.
pub fn calibrate(
    template: &VehicleTemplate,
    origin: &str,
    keys: &[String],
    start: &[f64],
    measured: &[Measurement],
    unmet: Unmet,
) -> Result<Fit> {
    if keys.is_empty() || measured.is_empty() {
        return Err(Error::invalid(
            origin,
            "--vary",
            "a fit needs at least one key and one measurement",
        ));
    }
    let mut problem = Problem {
        template,
        origin,
        keys,
        targets: measured
            .iter()
            .map(|m| (PreparedCycle::new(&m.cycle), m.wh_per_mi))
            .collect(),
        evaluations: 0,
    };
    let x = if keys.len() == 1 && measured.len() == 1 {
        vec![bracketed(&mut problem, start[0], unmet)?]
    } else {
        levenberg_marquardt(&mut problem, start.to_vec())?
    };
    let r = problem.residuals(&x)?;
    Ok(Fit {
        values: keys.iter().cloned().zip(x).collect(),
        residuals: measured
            .iter()
            .zip(r)
            .map(|(m, e)| (m.name.clone(), m.wh_per_mi, m.wh_per_mi * (1.0 + e)))
            .collect(),
        evaluations: problem.evaluations,
    })
}

/// The value of the one key at which the one residual is 0 (or, with [`Unmet::Closest`], the
/// accepted value nearest to it where none meets it).
fn bracketed(p: &mut Problem<'_>, x0: f64, unmet: Unmet) -> Result<f64> {
    let f0 = p.residuals(&[x0])?[0];
    if f0 == 0.0 {
        return Ok(x0);
    }
    // Widen towards where the residual shrinks (the other way if that way is refused) until
    // its sign changes or the vehicle refuses the value.
    let mut best: (f64, f64) = (x0, f0);
    let mut bracket = None;
    let first_step = if x0 != 0.0 { 0.5 * x0.abs() } else { 1.0 };
    let probe = 1e-3 * first_step;
    let toward = match p.residuals(&[x0 + probe]) {
        Ok(r) if (r[0].abs() < f0.abs()) == (f0.signum() == r[0].signum()) => 1.0,
        Ok(_) => -1.0,
        Err(_) => -1.0,
    };
    'outer: for direction in [toward, -toward] {
        let mut step = first_step;
        let mut last = (x0, f0);
        let mut refused = 0;
        for _ in 0..120 {
            let x = last.0 + direction * step;
            let f = match p.residuals(&[x]) {
                Ok(r) => r[0],
                // Refused: close in on the edge of the accepted values.
                Err(_) if refused < 40 => {
                    refused += 1;
                    step *= 0.5;
                    continue;
                }
                Err(_) => break,
            };
            if f.abs() < best.1.abs() {
                best = (x, f);
            }
            if f.signum() != last.1.signum() {
                bracket = Some((last, (x, f)));
                break 'outer;
            }
            last = (x, f);
            if refused == 0 {
                step *= 2.0;
            }
        }
    }
    let Some((mut a, mut b)) = bracket else {
        if unmet == Unmet::Closest {
            return Ok(best.0);
        }
        return Err(Error::invalid(
            p.origin,
            &p.keys[0],
            format!(
                "cannot meet the measurement within the values the vehicle accepts: the closest, {:.6}, leaves the prediction {:+.2} % off",
                best.0,
                100.0 * best.1
            ),
        ));
    };
    // Illinois: secant steps that halve the stale end's weight, so the bracket always shrinks.
    let mut side = 0;
    for _ in 0..100 {
        let x = (a.0 * b.1 - b.0 * a.1) / (b.1 - a.1);
        let x = if x.is_finite() && x > a.0.min(b.0) && x < a.0.max(b.0) {
            x
        } else {
            0.5 * (a.0 + b.0)
        };
        let f = p.residuals(&[x])?[0];
        if f.abs() < 1e-6 || (b.0 - a.0).abs() <= 1e-12 * x.abs().max(1e-12) {
            return Ok(x);
        }
        if f.signum() == b.1.signum() {
            b = (x, f);
            if side == 1 {
                a.1 *= 0.5;
            }
            side = 1;
        } else {
            a = (x, f);
            if side == -1 {
                b.1 *= 0.5;
            }
            side = -1;
        }
    }
    Ok(if a.1.abs() < b.1.abs() { a.0 } else { b.0 })
}

/// Damped Gauss-Newton on the relative residuals.
fn levenberg_marquardt(p: &mut Problem<'_>, mut x: Vec<f64>) -> Result<Vec<f64>> {
    let n = x.len();
    let cost = |r: &[f64]| r.iter().map(|e| e * e).sum::<f64>();
    let mut r = p.residuals(&x)?;
    let mut lambda = 1e-3;
    for _ in 0..50 {
        if cost(&r) < 1e-14 {
            break;
        }
        // Jacobian by forward differences.
        let mut jac = vec![vec![0.0; n]; r.len()];
        for j in 0..n {
            let h = 1e-4 * x[j].abs().max(1e-2);
            let mut xh = x.clone();
            xh[j] += h;
            let rh = match p.residuals(&xh) {
                Ok(rh) => rh,
                Err(_) => {
                    xh[j] = x[j] - h;
                    p.residuals(&xh)?
                        .iter()
                        .zip(&r)
                        .map(|(v, ri)| 2.0 * ri - v)
                        .collect::<Vec<_>>()
                }
            };
            for (i, row) in jac.iter_mut().enumerate() {
                row[j] = (rh[i] - r[i]) / h;
            }
        }
        // (JᵀJ + λ·diag) δ = −Jᵀr
        let mut improved = false;
        for _ in 0..20 {
            let mut a = vec![vec![0.0; n]; n];
            let mut g = vec![0.0; n];
            for (i, row) in jac.iter().enumerate() {
                for j in 0..n {
                    g[j] -= row[j] * r[i];
                    for k in 0..n {
                        a[j][k] += row[j] * row[k];
                    }
                }
            }
            for (j, a_row) in a.iter_mut().enumerate() {
                a_row[j] *= 1.0 + lambda;
                a_row[j] += 1e-12;
            }
            let Some(delta) = solve(a, g) else { break };
            let candidate: Vec<f64> = x.iter().zip(&delta).map(|(x, d)| x + d).collect();
            match p.residuals(&candidate) {
                Ok(rc) if cost(&rc) < cost(&r) => {
                    x = candidate;
                    r = rc;
                    lambda = (lambda * 0.3).max(1e-9);
                    improved = true;
                    break;
                }
                _ => lambda *= 10.0,
            }
        }
        if !improved {
            break;
        }
    }
    Ok(x)
}

/// Solves `a·x = b` by Gaussian elimination with partial pivoting (`None` if singular).
fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    for c in 0..n {
        let pivot = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[pivot][c].abs() < 1e-300 {
            return None;
        }
        a.swap(c, pivot);
        b.swap(c, pivot);
        for i in c + 1..n {
            let f = a[i][c] / a[c][c];
            let (upper, lower) = a.split_at_mut(i);
            for (x, y) in lower[0][c..].iter_mut().zip(&upper[c][c..]) {
                *x -= f * y;
            }
            b[i] -= f * b[c];
        }
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|k| a[i][k] * x[k]).sum();
        x[i] = (b[i] - s) / a[i][i];
    }
    Some(x)
}
