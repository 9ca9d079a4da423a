//! The EPA speed tolerance for dynamometer tests (40 CFR 86.115): the driven speed must stay
//! within 2 mph of the highest and lowest trace speed within ±1 s of each instant.

/// 2 mph, m/s.
pub const TOLERANCE_MPS: f64 = 2.0 * 0.447_04;
/// Half-width of the time window, s.
pub const WINDOW_S: f64 = 1.0;

/// Violations of the tolerance band.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct ToleranceReport {
    /// Instants outside the band.
    pub violations: usize,
    /// Time outside the band (sum of the steps ending outside it), s.
    pub violation_seconds: f64,
    /// Largest distance outside the band, km/h.
    pub worst_kmh: f64,
    /// Time of the largest, s.
    pub worst_time_s: Option<f64>,
}

/// Checks driven speeds `v` at times `t` against a trace (`trace_t`, `trace_v`, linear between
/// points). All times in s, speeds in m/s.
pub fn check(trace_t: &[f64], trace_v: &[f64], t: &[f64], v: &[f64]) -> ToleranceReport {
    let mut r = ToleranceReport::default();
    let interp = |x: f64| -> f64 {
        let n = trace_t.len();
        if x <= trace_t[0] {
            return trace_v[0];
        }
        if x >= trace_t[n - 1] {
            return trace_v[n - 1];
        }
        let i = trace_t.partition_point(|&p| p <= x).max(1) - 1;
        trace_v[i]
            + (trace_v[i + 1] - trace_v[i]) * (x - trace_t[i]) / (trace_t[i + 1] - trace_t[i])
    };
    for k in 0..t.len().min(v.len()) {
        let (a, b) = (t[k] - WINDOW_S, t[k] + WINDOW_S);
        // Extremes of a piecewise-linear trace over [a, b]: at the ends or at knots inside.
        let (mut lo, mut hi) = (interp(a).min(interp(b)), interp(a).max(interp(b)));
        let first = trace_t.partition_point(|&p| p <= a);
        for i in first..trace_t.len() {
            if trace_t[i] >= b {
                break;
            }
            lo = lo.min(trace_v[i]);
            hi = hi.max(trace_v[i]);
        }
        let out = (lo - TOLERANCE_MPS - v[k]).max(v[k] - hi - TOLERANCE_MPS);
        if out > 0.0 {
            r.violations += 1;
            r.violation_seconds += if k > 0 { t[k] - t[k - 1] } else { 0.0 };
            if out * 3.6 > r.worst_kmh {
                r.worst_kmh = out * 3.6;
                r.worst_time_s = Some(t[k]);
            }
        }
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn band_by_hand() {
        // Trace: 0 → 10 m/s over 10 s. At t = 5 the window [4, 6] spans 4..6 m/s: the band is
        // [4 − 0.894, 6 + 0.894] m/s.
        let (tt, tv) = (vec![0.0, 10.0], vec![0.0, 10.0]);
        assert_eq!(check(&tt, &tv, &[5.0], &[3.2]).violations, 0);
        let r = check(&tt, &tv, &[5.0], &[3.0]);
        assert_eq!(r.violations, 1);
        assert!((r.worst_kmh - (4.0 - TOLERANCE_MPS - 3.0) * 3.6).abs() < 1e-9);
        assert_eq!(check(&tt, &tv, &[5.0], &[6.85]).violations, 0);
        assert_eq!(check(&tt, &tv, &[5.0], &[6.95]).violations, 1);
        // A knot inside the window counts: a peak at t = 5 of a 0 → 10 → 0 trace.
        let (tt, tv) = (vec![0.0, 5.0, 10.0], vec![0.0, 10.0, 0.0]);
        assert_eq!(check(&tt, &tv, &[4.5], &[10.5]).violations, 0);
    }
}
