//! Design of experiments: grids and random designs, computed from a case's index alone (no
//! table of cases is stored), so any slice of a sweep can be computed anywhere, in any order.
//!
//! Randomness is counter-based: the value of parameter `p` in sample `s` comes from a
//! SplitMix64 hash of `(seed, s, p)`, so it does not depend on which machine, thread or shard
//! computes it. Latin hypercube designs permute the strata of each parameter with a
//! seeded shuffle, computed once per sweep.

use crate::keys::schema::section;

use super::spec::Parameter;
use crate::error::{Error, Result};

/// A parameter's values across the design.
#[derive(Debug, Clone, PartialEq)]
pub enum Axis {
    /// Grid values, taken in full-factorial combination with the other grid parameters.
    Grid(Vec<f64>),
    /// Uniform on `[lo, hi)`.
    Uniform(f64, f64),
    /// Normal with mean and standard deviation.
    Normal(f64, f64),
}

/// How random parameters are sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Independent draws.
    Random,
    /// Latin hypercube: each parameter's range split into `samples` strata, one draw in each.
    LatinHypercube,
}

/// SplitMix64: a fast, well-mixed 64-bit hash of a counter.
#[inline]
pub fn splitmix64(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    x ^ (x >> 31)
}

/// A uniform number in (0, 1) from `(seed, a, b)`.
#[inline]
pub fn unit(seed: u64, a: u64, b: u64) -> f64 {
    let h = splitmix64(seed ^ splitmix64(a.wrapping_mul(0x1000_0000_01B3) ^ splitmix64(b)));
    ((h >> 11) as f64 + 0.5) / (1u64 << 53) as f64
}

/// The standard normal quantile (inverse CDF): Acklam's rational approximation, relative error
/// below 1.2e-9 over (0, 1).
pub fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969683028665376e1,
        2.209460984245205e2,
        -2.759285104469687e2,
        1.38357751867269e2,
        -3.066479806614716e1,
        2.506628277459239,
    ];
    const B: [f64; 5] = [
        -5.447609879822406e1,
        1.615858368580409e2,
        -1.556989798598866e2,
        6.680131188771972e1,
        -1.328068155288572e1,
    ];
    const C: [f64; 6] = [
        -7.784894002430293e-3,
        -3.223964580411365e-1,
        -2.400758277161838,
        -2.549732539343734,
        4.374664141464968,
        2.938163982698783,
    ];
    const D: [f64; 4] = [
        7.784695709041462e-3,
        3.224671290700398e-1,
        2.445134137142996,
        3.754408661907416,
    ];
    let p = p.clamp(1e-300, 1.0 - 1e-16);
    if p < 0.02425 {
        let q = (-2.0 * p.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    } else if p <= 1.0 - 0.02425 {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        let q = (-2.0 * (1.0 - p).ln()).sqrt();
        -(((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    }
}

/// A seeded permutation of `0..n` (Fisher–Yates).
pub fn permutation(n: usize, seed: u64, stream: u64) -> Vec<u32> {
    let mut p: Vec<u32> = (0..n as u32).collect();
    for i in (1..n).rev() {
        let j = (splitmix64(seed ^ splitmix64(stream ^ splitmix64(i as u64))) % (i as u64 + 1))
            as usize;
        p.swap(i, j);
    }
    p
}

/// A parameter's forms.
const AXIS: &str = "values; start, stop and step; uniform; or normal";

section! {
    /// A `[[parameter]]` of the sweep file, as written.
    #[derive(Debug)]
    pub(super) struct ParameterFile, defaults ParameterFileDefaults {
        pub(super) key: String => (required) ["", "a numeric key of the base file (`evsim keys vehicle`, `evsim keys scenario`), or \"ambient_c\" (the runs' ambient temperature)", None, "the key varied ([[parameter]], once per key)", Set("\"body.mass_kg\"")];
        values: Vec<f64> => (alternative AXIS) ["", "finite, at least one", None, "a grid of these values", Commented("[1700.0, 1900.0, 2100.0]")];
        start: f64 => (alternative AXIS) ["", "finite", None, "a grid from start to stop by step", Set("1700.0")];
        stop: f64 => (alternative AXIS) ["", "≥ start", None, "the grid's end (included)", Set("2100.0")];
        step: f64 => (alternative AXIS) ["", "> 0", None, "the grid's step", Set("200.0")];
        uniform: [f64; 2] => (alternative AXIS) ["", "[low, high], high > low", None, "random, uniform between low and high", Commented("[200.0, 1200.0]")];
        normal: [f64; 2] => (alternative AXIS) ["", "[mean, sd], sd > 0", None, "random, normal", Commented("[0.9, 0.03]")];
    }
}

impl ParameterFile {
    /// The parameter's values, checked (`k` numbers it in messages).
    pub(super) fn axis(&self, origin: &str, k: usize) -> Result<Parameter> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_by_hand() {
        // Φ⁻¹(0.5) = 0, Φ⁻¹(0.975) = 1.959964, Φ⁻¹(0.001) = −3.090232.
        assert!(normal_quantile(0.5).abs() < 1e-7);
        assert!((normal_quantile(0.975) - 1.959_963_985).abs() < 1e-6);
        assert!((normal_quantile(0.001) + 3.090_232_306).abs() < 1e-6);
        assert!((normal_quantile(0.999) - 3.090_232_306).abs() < 1e-6);
    }

    #[test]
    fn uniforms_are_uniform_and_repeatable() {
        let n = 100_000;
        let xs: Vec<f64> = (0..n).map(|i| unit(7, i, 3)).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        assert!((mean - 0.5).abs() < 0.005, "{mean}");
        assert!(xs.iter().all(|&x| x > 0.0 && x < 1.0));
        assert_eq!(unit(7, 123, 3), xs[123]);
        assert_ne!(unit(8, 123, 3), xs[123]);
        // Each decile holds about a tenth.
        for d in 0..10 {
            let c = xs.iter().filter(|&&x| (x * 10.0) as usize == d).count();
            assert!((c as f64 / n as f64 - 0.1).abs() < 0.005);
        }
    }

    #[test]
    fn permutations_are_permutations() {
        let p = permutation(1000, 5, 1);
        let mut s = p.clone();
        s.sort_unstable();
        assert_eq!(s, (0..1000).collect::<Vec<u32>>());
        assert_ne!(p, permutation(1000, 5, 2));
        assert_eq!(p, permutation(1000, 5, 1));
    }
}
