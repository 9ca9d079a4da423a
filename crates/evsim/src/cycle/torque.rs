//! The paper-form cycle: time, motor speed, motor torque, piecewise linear in time.

use crate::error::{Error, Result};

/// A time-indexed table of motor shaft speed and torque, linear between points.
///
/// Invariants (checked by [`TorqueCycle::new`]): at least two points, all values finite, time
/// strictly increasing.
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueCycle {
    time_s: Vec<f64>,
    speed_rad_s: Vec<f64>,
    torque_nm: Vec<f64>,
}

/// One linear piece of a [`TorqueCycle`]: values at its start and their rates of change.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Start time of the piece, s.
    pub t0: f64,
    /// End time of the piece, s.
    pub t1: f64,
    /// Speed at `t0`, rad/s.
    pub speed0: f64,
    /// Speed slope, rad/s².
    pub speed_slope: f64,
    /// Torque at `t0`, N·m.
    pub torque0: f64,
    /// Torque slope, N·m/s.
    pub torque_slope: f64,
}

impl Segment {
    /// Speed at time `t` (extrapolated linearly outside the piece).
    #[inline]
    pub fn speed(&self, t: f64) -> f64 {
        self.speed0 + self.speed_slope * (t - self.t0)
    }

    /// Torque at time `t` (extrapolated linearly outside the piece).
    #[inline]
    pub fn torque(&self, t: f64) -> f64 {
        self.torque0 + self.torque_slope * (t - self.t0)
    }
}

impl TorqueCycle {
    /// The three columns: time (s), speed (rad/s), torque (N·m).
    pub fn columns(&self) -> [&[f64]; 3] {
        [&self.time_s, &self.speed_rad_s, &self.torque_nm]
    }

    /// Builds a cycle from its three columns. `origin` names the source in error messages and
    /// `first_line` is the line (1-based) of the first data row, so that errors point at the
    /// right place in a file; pass 0 for data that has no lines.
    pub fn new(
        origin: &str,
        first_line: usize,
        time_s: Vec<f64>,
        speed_rad_s: Vec<f64>,
        torque_nm: Vec<f64>,
    ) -> Result<Self> {
        let err = |line: usize, column: Option<&str>, message: String| Error::Csv {
            origin: origin.to_string(),
            line,
            column: column.map(str::to_string),
            message,
        };
        if time_s.len() != speed_rad_s.len() || time_s.len() != torque_nm.len() {
            return Err(err(
                0,
                None,
                format!(
                    "columns have different lengths (time_s {}, speed_rad_s {}, torque_nm {})",
                    time_s.len(),
                    speed_rad_s.len(),
                    torque_nm.len()
                ),
            ));
        }
        if time_s.len() < 2 {
            return Err(err(
                0,
                None,
                format!("found {} point(s), a cycle needs at least 2", time_s.len()),
            ));
        }
        let line_of = |i: usize| {
            if first_line == 0 {
                i + 1
            } else {
                first_line + i
            }
        };
        for (name, column) in [
            ("time_s", &time_s),
            ("speed_rad_s", &speed_rad_s),
            ("torque_nm", &torque_nm),
        ] {
            if let Some(i) = column.iter().position(|v| !v.is_finite()) {
                return Err(err(
                    line_of(i),
                    Some(name),
                    format!("found {}, expected a finite number", column[i]),
                ));
            }
        }
        if let Some(i) = time_s.windows(2).position(|w| w[1] <= w[0]) {
            return Err(err(
                line_of(i + 1),
                Some("time_s"),
                format!(
                    "time {} does not increase (previous point is at {})",
                    time_s[i + 1],
                    time_s[i]
                ),
            ));
        }
        // Values far apart (near f64::MAX, or a step of 1e-300 s) overflow the span or a slope.
        for i in 1..time_s.len() {
            let h = time_s[i] - time_s[i - 1];
            let (column, message) = if !(time_s[i] - time_s[0]).is_finite() {
                let (t0, t) = (time_s[0], time_s[i]);
                let m = format!("the span from {t0} s to {t} s is too large to represent");
                ("time_s", m)
            } else if let Some((name, a, b)) = [
                ("speed_rad_s", speed_rad_s[i - 1], speed_rad_s[i]),
                ("torque_nm", torque_nm[i - 1], torque_nm[i]),
            ]
            .into_iter()
            .find(|(_, a, b)| !((b - a) / h).is_finite())
            {
                let m = format!("{a} to {b} in {h} s: the slope is too large to represent");
                (name, m)
            } else {
                continue;
            };
            return Err(err(line_of(i), Some(column), message));
        }
        Ok(Self {
            time_s,
            speed_rad_s,
            torque_nm,
        })
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Always false: a valid cycle has at least two points.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Time of the first point, s.
    pub fn start_s(&self) -> f64 {
        self.time_s[0]
    }

    /// Time of the last point, s.
    pub fn end_s(&self) -> f64 {
        self.time_s[self.time_s.len() - 1]
    }

    /// Span of the cycle, s.
    pub fn duration_s(&self) -> f64 {
        self.end_s() - self.start_s()
    }

    /// Sample times, s.
    pub fn time_s(&self) -> &[f64] {
        &self.time_s
    }

    /// Motor speed at each point, rad/s.
    pub fn speed_rad_s(&self) -> &[f64] {
        &self.speed_rad_s
    }

    /// Motor torque at each point, N·m.
    pub fn torque_nm(&self) -> &[f64] {
        &self.torque_nm
    }

    /// Number of linear pieces (`len() - 1`).
    pub fn segment_count(&self) -> usize {
        self.time_s.len() - 1
    }

    /// The `i`-th linear piece, between points `i` and `i + 1`.
    ///
    /// # Panics
    /// If `i >= segment_count()`.
    pub fn segment(&self, i: usize) -> Segment {
        let (t0, t1) = (self.time_s[i], self.time_s[i + 1]);
        let h = t1 - t0;
        Segment {
            t0,
            t1,
            speed0: self.speed_rad_s[i],
            speed_slope: (self.speed_rad_s[i + 1] - self.speed_rad_s[i]) / h,
            torque0: self.torque_nm[i],
            torque_slope: (self.torque_nm[i + 1] - self.torque_nm[i]) / h,
        }
    }

    /// All pieces, in order. Computed once per run and shared by every step.
    pub fn segments(&self) -> Vec<Segment> {
        (0..self.segment_count()).map(|i| self.segment(i)).collect()
    }

    /// Speed and torque at time `t`, linear between points and held constant outside the span.
    pub fn sample(&self, t: f64) -> (f64, f64) {
        let n = self.time_s.len();
        if t <= self.time_s[0] {
            return (self.speed_rad_s[0], self.torque_nm[0]);
        }
        if t >= self.time_s[n - 1] {
            return (self.speed_rad_s[n - 1], self.torque_nm[n - 1]);
        }
        let i = self.time_s.partition_point(|&x| x <= t).max(1) - 1;
        let s = self.segment(i);
        (s.speed(t), s.torque(t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cycle() -> TorqueCycle {
        TorqueCycle::new(
            "test",
            0,
            vec![0.0, 2.0, 5.0],
            vec![0.0, 10.0, 10.0],
            vec![0.0, 4.0, -2.0],
        )
        .unwrap()
    }

    #[test]
    fn interpolates_linearly_and_holds_outside() {
        let c = cycle();
        assert_eq!(c.sample(1.0), (5.0, 2.0));
        assert_eq!(c.sample(3.5), (10.0, 1.0));
        assert_eq!(c.sample(-1.0), (0.0, 0.0));
        assert_eq!(c.sample(9.0), (10.0, -2.0));
        assert_eq!(c.duration_s(), 5.0);
    }

    #[test]
    fn segments_carry_slopes() {
        let s = cycle().segment(1);
        assert_eq!((s.speed_slope, s.torque_slope), (0.0, -2.0));
        assert_eq!(s.torque(5.0), -2.0);
    }

    #[test]
    fn rejects_bad_tables() {
        let bad = |t: Vec<f64>, w: Vec<f64>, q: Vec<f64>| {
            TorqueCycle::new("f.csv", 2, t, w, q)
                .unwrap_err()
                .to_string()
        };
        assert!(bad(vec![0.0], vec![0.0], vec![0.0]).contains("at least 2"));
        let e = bad(vec![0.0, 1.0, 1.0], vec![0.0; 3], vec![0.0; 3]);
        assert!(
            e.contains("line 4") && e.contains("time_s") && e.contains("does not increase"),
            "{e}"
        );
        let e = bad(vec![0.0, 1.0], vec![0.0, f64::NAN], vec![0.0; 2]);
        assert!(e.contains("line 3") && e.contains("speed_rad_s"), "{e}");
        assert!(bad(vec![0.0, 1.0], vec![0.0], vec![0.0; 2]).contains("different lengths"));
    }
}
