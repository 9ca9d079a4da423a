//! What a sweep found, gathered as its rows stream past: per cycle, each main figure's lowest,
//! median and highest value, and each parameter's sensitivity on it (the least-squares slope of
//! the figure on the parameter, and their correlation).

use serde::Serialize;

use super::run::{figures, Row, FIGURES};
use super::spec::Sweep;

/// The figures a sweep's summary studies.
pub const MAIN_FIGURES: [&str; 3] = ["consumption_wh_per_km", "range_km", "regen_energy_wh"];

/// The rows of one cycle, kept for the summary.
#[derive(Debug, Clone, Default)]
struct CycleRows {
    /// Per main figure, its value in each case that ran.
    figures: Vec<Vec<f64>>,
    /// Per parameter, its value in each case that ran (in the same order).
    parameters: Vec<Vec<f64>>,
    failed: usize,
}

/// Gathers a sweep's rows (about 8 bytes per row for each main figure and parameter).
#[derive(Debug, Clone)]
pub struct Study {
    parameters: Vec<String>,
    cycles: Vec<String>,
    rows: Vec<CycleRows>,
    index: [usize; MAIN_FIGURES.len()],
}

/// A figure's spread over a cycle's cases.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FigureStats {
    /// The figure's column name.
    pub figure: &'static str,
    /// Lowest value.
    pub min: f64,
    /// Median (the mean of the middle two of an even count).
    pub median: f64,
    /// Highest value.
    pub max: f64,
}

/// How a figure moves with a parameter over a cycle's cases.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sensitivity {
    /// The parameter's key.
    pub parameter: String,
    /// The figure's column name.
    pub figure: &'static str,
    /// Least-squares slope of the figure on the parameter, figure units per parameter unit.
    pub slope: f64,
    /// Pearson correlation, −1 to 1 (0 where either does not vary).
    pub correlation: f64,
}

/// One cycle's findings.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CycleStudy {
    /// The cycle's name.
    pub cycle: String,
    /// Cases that ran.
    pub cases: usize,
    /// Cases that could not run.
    pub failed: usize,
    /// Each main figure's spread.
    pub figures: Vec<FigureStats>,
    /// Each parameter's sensitivity on each main figure.
    pub sensitivity: Vec<Sensitivity>,
}

impl Study {
    /// An empty study of `sweep`'s rows.
    pub fn new(sweep: &Sweep) -> Self {
        let index = MAIN_FIGURES.map(|f| FIGURES.iter().position(|&g| g == f).unwrap_or(0));
        Self {
            parameters: sweep.parameters.iter().map(|p| p.key.clone()).collect(),
            cycles: sweep.cycles.iter().map(|c| c.name.clone()).collect(),
            rows: vec![
                CycleRows {
                    figures: vec![Vec::new(); MAIN_FIGURES.len()],
                    parameters: vec![Vec::new(); sweep.parameters.len()],
                    failed: 0,
                };
                sweep.cycles.len()
            ],
            index,
        }
    }

    /// Takes in rows.
    pub fn add(&mut self, rows: &[Row]) {
        for row in rows {
            let Some(c) = self.rows.get_mut(row.case.cycle) else {
                continue;
            };
            match &row.outcome {
                Ok(s) => {
                    let all = figures(s);
                    for (k, &i) in self.index.iter().enumerate() {
                        c.figures[k].push(all[i]);
                    }
                    for (p, &v) in c.parameters.iter_mut().zip(&row.case.values) {
                        p.push(v);
                    }
                }
                Err(_) => c.failed += 1,
            }
        }
    }

    /// The findings, cycle by cycle (cycles with no row left out).
    pub fn report(&self) -> Vec<CycleStudy> {
        self.rows
            .iter()
            .zip(&self.cycles)
            .filter(|(c, _)| c.failed > 0 || !c.figures[0].is_empty())
            .map(|(c, name)| CycleStudy {
                cycle: name.clone(),
                cases: c.figures[0].len(),
                failed: c.failed,
                figures: MAIN_FIGURES
                    .iter()
                    .zip(&c.figures)
                    .filter_map(|(&f, v)| {
                        spread(v).map(|(min, median, max)| FigureStats {
                            figure: f,
                            min,
                            median,
                            max,
                        })
                    })
                    .collect(),
                sensitivity: self
                    .parameters
                    .iter()
                    .zip(&c.parameters)
                    .flat_map(|(p, x)| {
                        MAIN_FIGURES.iter().zip(&c.figures).map(move |(&f, y)| {
                            let (slope, correlation) = regression(x, y);
                            Sensitivity {
                                parameter: p.clone(),
                                figure: f,
                                slope,
                                correlation,
                            }
                        })
                    })
                    .collect(),
            })
            .collect()
    }
}

impl Study {
    /// For each varied parameter, the first main figure against it, one group per cycle:
    /// the sweep's own plots (`sweep-PARAMETER`).
    pub fn charts(&self) -> Vec<crate::output::scatter::ScatterChart> {
        self.parameters
            .iter()
            .enumerate()
            .map(|(k, key)| {
                let groups = self
                    .rows
                    .iter()
                    .zip(&self.cycles)
                    .filter(|(c, _)| !c.figures[0].is_empty())
                    .map(|(c, name)| {
                        let points = c.parameters[k]
                            .iter()
                            .copied()
                            .zip(c.figures[0].iter().copied())
                            .collect();
                        (name.clone(), points)
                    })
                    .collect();
                crate::output::scatter::ScatterChart::new(
                    &format!("sweep-{}", key.replace(['.', '[', ']'], "_")),
                    &format!("{} against {key}", MAIN_FIGURES[0]),
                    key,
                    MAIN_FIGURES[0],
                    groups,
                )
            })
            .collect()
    }
}

/// A results CSV read back: its header and its rows as text (quoted fields unquoted).
pub fn read_results_csv(path: &std::path::Path) -> crate::Result<(Vec<String>, Vec<Vec<String>>)> {
    let bad = |e: csv::Error| crate::Error::Csv {
        origin: path.display().to_string(),
        line: e.position().map_or(0, |p| p.line() as usize),
        column: None,
        message: e.to_string(),
    };
    let mut reader = csv::ReaderBuilder::new()
        .flexible(false)
        .from_path(path)
        .map_err(bad)?;
    let header = reader
        .headers()
        .map_err(bad)?
        .iter()
        .map(str::to_string)
        .collect();
    let rows = reader
        .records()
        .map(|r| r.map(|r| r.iter().map(str::to_string).collect()))
        .collect::<std::result::Result<_, _>>()
        .map_err(bad)?;
    Ok((header, rows))
}

/// Lowest, median and highest of the finite values (`None` where there are none).
fn spread(v: &[f64]) -> Option<(f64, f64, f64)> {
    let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if s.is_empty() {
        return None;
    }
    s.sort_by(f64::total_cmp);
    let n = s.len();
    let median = if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    };
    Some((s[0], median, s[n - 1]))
}

/// The least-squares slope of `y` on `x` and their correlation, over the pairs both finite;
/// (0, 0) where either does not vary.
fn regression(x: &[f64], y: &[f64]) -> (f64, f64) {
    let pairs: Vec<(f64, f64)> = x
        .iter()
        .zip(y)
        .map(|(&a, &b)| (a, b))
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .collect();
    let n = pairs.len() as f64;
    if pairs.len() < 2 {
        return (0.0, 0.0);
    }
    let (mx, my) = pairs
        .iter()
        .fold((0.0, 0.0), |(sx, sy), (a, b)| (sx + a / n, sy + b / n));
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for (a, b) in &pairs {
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
        sxy += (a - mx) * (b - my);
    }
    if sxx <= 0.0 || syy <= 0.0 {
        return (0.0, 0.0);
    }
    (sxy / sxx, sxy / (sxx * syy).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_and_regression_by_hand() {
        assert_eq!(spread(&[3.0, 1.0, 2.0]), Some((1.0, 2.0, 3.0)));
        assert_eq!(spread(&[4.0, 1.0, 2.0, 3.0]), Some((1.0, 2.5, 4.0)));
        assert_eq!(spread(&[f64::NAN]), None);
        // y = 2x + 1 exactly: slope 2, correlation 1; y = -x: correlation -1.
        let x = [0.0, 1.0, 2.0, 3.0];
        let (s, r) = regression(&x, &[1.0, 3.0, 5.0, 7.0]);
        assert!((s - 2.0).abs() < 1e-12 && (r - 1.0).abs() < 1e-12);
        let (s, r) = regression(&x, &[0.0, -1.0, -2.0, -3.0]);
        assert!((s + 1.0).abs() < 1e-12 && (r + 1.0).abs() < 1e-12);
        // A constant figure: no sensitivity.
        assert_eq!(regression(&x, &[5.0; 4]), (0.0, 0.0));
    }
}
