//! The vehicle-form cycle: time, vehicle speed and road grade, piecewise linear in time, with its
//! statistics, joining and slicing. Its CSV reader is in `csv_file.rs`.

use super::csv_file::csv_error;
use crate::error::{Error, Result};

/// Speed below which the vehicle counts as standing still in [`CycleStats::idle_fraction`], m/s.
const IDLE_SPEED_MPS: f64 = 0.1;

/// A drive cycle: vehicle speed and road grade against time, linear between points.
///
/// Invariants (checked by [`SpeedCycle::new`]): at least two points, all values finite, time
/// strictly increasing, speed 0 or more, |grade| at most 1. Time steps may vary.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedCycle {
    name: String,
    time_s: Vec<f64>,
    speed_mps: Vec<f64>,
    grade: Vec<f64>,
}

/// Summary figures of a [`SpeedCycle`], in SI units.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CycleStats {
    /// Span from the first to the last point, s.
    pub duration_s: f64,
    /// Distance driven (trapezoid rule over the points, exact for the linear trace), m.
    pub distance_m: f64,
    /// Highest speed, m/s.
    pub max_speed_mps: f64,
    /// Distance over duration (standstills included), m/s.
    pub mean_speed_mps: f64,
    /// Share of the duration spent below 0.1 m/s (exact for the linear trace), 0 to 1.
    pub idle_fraction: f64,
    /// Steepest speed rise between two points (0 when speed never rises), m/s².
    pub max_acceleration_mps2: f64,
    /// Steepest speed fall between two points, negative (0 when speed never falls), m/s².
    pub max_deceleration_mps2: f64,
}

/// Where the points came from, so that errors name a file line or a point.
#[derive(Clone, Copy)]
pub(super) enum Rows<'a> {
    /// Data built in code: errors name the point (1-based).
    Points,
    /// Consecutive file lines starting at this one.
    From(usize),
    /// The file line of each point.
    Lines(&'a [usize]),
}

/// One column as the user wrote it, for validation messages.
pub(super) struct Column<'a> {
    pub name: &'a str,
    pub unit: &'a str,
    pub values: &'a [f64],
}

impl<'a> Column<'a> {
    pub(super) fn new(name: &'a str, unit: &'a str, values: &'a [f64]) -> Self {
        Self { name, unit, values }
    }
}

impl SpeedCycle {
    /// Builds a cycle from time (s), speed (m/s) and grade (rise over run; an empty vector means
    /// a level road). `origin` names the source in errors; `first_line` is the 1-based file line
    /// of the first point, so that errors name lines, or 0 for data without lines (errors then
    /// name the point). Errors name the column: `time_s`, `speed_mps`, and `grade_pct` (`grade`
    /// when `first_line` is 0).
    pub fn new(
        name: &str,
        origin: &str,
        first_line: usize,
        time_s: Vec<f64>,
        speed_mps: Vec<f64>,
        grade: Vec<f64>,
    ) -> Result<Self> {
        let grade = if grade.is_empty() {
            vec![0.0; time_s.len()]
        } else {
            grade
        };
        let rows = match first_line {
            0 => Rows::Points,
            n => Rows::From(n),
        };
        let speed = Column::new("speed_mps", "m/s", &speed_mps);
        let grade_name = if first_line == 0 {
            "grade"
        } else {
            "grade_pct"
        };
        let grade_column = Column::new(grade_name, "", &grade);
        validate(origin, rows, &time_s, &speed, &grade_column, 1.0)?;
        Ok(Self::from_valid(name, time_s, speed_mps, grade))
    }

    pub(super) fn from_valid(
        name: &str,
        time_s: Vec<f64>,
        speed_mps: Vec<f64>,
        grade: Vec<f64>,
    ) -> Self {
        Self {
            name: name.to_string(),
            time_s,
            speed_mps,
            grade,
        }
    }

    /// The cycle's name (a built-in's name, or a file's stem).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Sample times, s.
    pub fn time_s(&self) -> &[f64] {
        &self.time_s
    }

    /// Vehicle speed at each point, m/s.
    pub fn speed_mps(&self) -> &[f64] {
        &self.speed_mps
    }

    /// Road grade at each point, rise over run (0.01 is 1 %).
    pub fn grade(&self) -> &[f64] {
        &self.grade
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Always false: a valid cycle has at least two points.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Span from the first to the last point, s.
    pub fn duration_s(&self) -> f64 {
        match (self.time_s.first(), self.time_s.last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }

    /// What in the trace lies outside a road vehicle's drive cycles, each as a sentence: a top
    /// speed over 300 km/h, or an acceleration or a deceleration beyond 6 m/s² (the US06, the
    /// hardest of the standard cycles, peaks at 3.8 m/s² rising; a hard stop is about 8 falling).
    pub fn implausible(&self) -> Vec<String> {
        let st = self.stats();
        let mut out = Vec::new();
        let top_kmh = st.max_speed_mps * 3.6;
        if top_kmh > 300.0 {
            out.push(format!(
                "its top speed, {top_kmh} km/h, lies outside the typical 0 to 300 km/h of a drive cycle"
            ));
        }
        if st.max_acceleration_mps2 > 6.0 {
            out.push(format!(
                "its steepest acceleration, {} m/s², lies outside the typical 0 to 6 m/s² of a drive cycle",
                st.max_acceleration_mps2
            ));
        }
        if st.max_deceleration_mps2 < -10.0 {
            out.push(format!(
                "its hardest deceleration, {} m/s², lies outside the typical -10 to 0 m/s² of a drive cycle (1 g)",
                st.max_deceleration_mps2
            ));
        }
        out
    }

    /// Duration, distance, speeds, idle share and extreme accelerations.
    pub fn stats(&self) -> CycleStats {
        let (t, v) = (&self.time_s, &self.speed_mps);
        let (mut distance, mut idle) = (0.0, 0.0);
        let (mut accel, mut decel) = (0.0_f64, 0.0_f64);
        for i in 1..t.len() {
            let (h, v0, v1) = (t[i] - t[i - 1], v[i - 1], v[i]);
            distance += 0.5 * (v0 + v1) * h;
            let slope = (v1 - v0) / h;
            accel = accel.max(slope);
            decel = decel.min(slope);
            let (lo, hi) = (v0.min(v1), v0.max(v1));
            idle += if hi < IDLE_SPEED_MPS {
                h
            } else if lo >= IDLE_SPEED_MPS {
                0.0
            } else {
                h * (IDLE_SPEED_MPS - lo) / (hi - lo)
            };
        }
        let duration = self.duration_s();
        let ratio = |x: f64| if duration > 0.0 { x / duration } else { 0.0 };
        CycleStats {
            duration_s: duration,
            distance_m: distance,
            max_speed_mps: v.iter().copied().fold(0.0, f64::max),
            mean_speed_mps: ratio(distance),
            idle_fraction: ratio(idle),
            max_acceleration_mps2: accel,
            max_deceleration_mps2: decel,
        }
    }

    /// Joins cycles end to end (each later one shifted to start where the previous ended; a
    /// shared end/start point at the seam is not duplicated when both are at the same speed,
    /// and the earlier part's point is kept). Where the speeds at a seam differ, the later part
    /// starts one of its own first time steps after the seam, so that the jump becomes a ramp.
    /// The first part keeps its times. With no parts the result is a one-second standstill.
    pub fn concat(name: &str, parts: &[&SpeedCycle]) -> SpeedCycle {
        let (mut time, mut speed, mut grade) = (Vec::new(), Vec::new(), Vec::new());
        for part in parts {
            let (t, v, g) = (&part.time_s, &part.speed_mps, &part.grade);
            let (Some(&t0), Some(&t1)) = (t.first(), t.get(1)) else {
                continue;
            };
            let (start, skip) = match (time.last(), speed.last()) {
                (Some(&te), Some(&ve)) if ve == v[0] => (te, 1),
                (Some(&te), _) => (te + (t1 - t0), 0),
                _ => (t0, 0),
            };
            for i in skip..t.len() {
                let ti = start + (t[i] - t0);
                if time.last().is_none_or(|&last| ti > last) {
                    time.push(ti);
                    speed.push(v[i]);
                    grade.push(g[i]);
                }
            }
        }
        if time.len() < 2 {
            return Self::from_valid(name, vec![0.0, 1.0], vec![0.0; 2], vec![0.0; 2]);
        }
        Self::from_valid(name, time, speed, grade)
    }

    /// The part between two times (inclusive), re-based to start at t = 0. Times between points
    /// get interpolated end points; times outside the cycle are clamped to it (NaN means the
    /// cycle's own start or end). When no time is left between the two, the result is the one
    /// step of the cycle that holds `t_start`.
    pub fn slice(&self, name: &str, t_start: f64, t_end: f64) -> SpeedCycle {
        let t = &self.time_s;
        let n = t.len();
        if n < 2 {
            return self.clone();
        }
        let (a, b) = (t[0], t[n - 1]);
        let clamp = |x: f64, nan: f64| if x.is_nan() { nan } else { x.clamp(a, b) };
        let (mut lo, mut hi) = (clamp(t_start, a), clamp(t_end, b));
        if hi <= lo {
            let i = t.partition_point(|&x| x <= lo).clamp(1, n - 1);
            (lo, hi) = (t[i - 1], t[i]);
        }
        let (mut time, mut speed, mut grade) = (Vec::new(), Vec::new(), Vec::new());
        let mut push = |ti: f64, (vi, gi): (f64, f64)| {
            if time.last().is_none_or(|&last| ti > last) {
                time.push(ti);
                speed.push(vi);
                grade.push(gi);
            }
        };
        push(0.0, self.at(lo));
        let inner = t.iter().zip(&self.speed_mps).zip(&self.grade);
        for ((&ti, &vi), &gi) in inner.filter(|((&ti, _), _)| ti > lo && ti < hi) {
            push(ti - lo, (vi, gi));
        }
        push(hi - lo, self.at(hi));
        Self::from_valid(name, time, speed, grade)
    }

    /// Speed and grade at time `t`, linear between points and held outside the span.
    fn at(&self, t: f64) -> (f64, f64) {
        let (x, v, g) = (&self.time_s, &self.speed_mps, &self.grade);
        let i = x.partition_point(|&xi| xi <= t);
        if i == 0 || i >= x.len() {
            let k = i.min(x.len()).saturating_sub(1);
            return (v[k], g[k]);
        }
        let f = (t - x[i - 1]) / (x[i] - x[i - 1]);
        let lerp = |y: &[f64]| y[i - 1] + (y[i] - y[i - 1]) * f;
        (lerp(v), lerp(g))
    }
}

/// Checks the invariants, naming the point or file line and the column at fault. `grade_limit`
/// is the largest |grade| in the grade column's own unit.
pub(super) fn validate(
    origin: &str,
    rows: Rows,
    time: &[f64],
    speed: &Column,
    grade: &Column,
    grade_limit: f64,
) -> Result<()> {
    let fail = |i: usize, column: &str, message: String| match rows {
        Rows::Points => Error::invalid(origin, column, format!("point {}: {message}", i + 1)),
        Rows::From(first) => csv_error(origin, first + i, Some(column), message),
        Rows::Lines(lines) => csv_error(
            origin,
            lines.get(i).copied().unwrap_or(0),
            Some(column),
            message,
        ),
    };
    let whole = |message: String| match rows {
        Rows::Points => Error::invalid(origin, "time_s", message),
        _ => csv_error(origin, 0, None, message),
    };
    let n = time.len();
    if speed.values.len() != n || grade.values.len() != n {
        return Err(whole(format!(
            "columns have different lengths (time_s {n}, {} {}, {} {})",
            speed.name,
            speed.values.len(),
            grade.name,
            grade.values.len()
        )));
    }
    if n < 2 {
        return Err(whole(format!(
            "found {n} point(s), a cycle needs at least 2"
        )));
    }
    let time_column = Column::new("time_s", " s", time);
    for c in [&time_column, speed, grade] {
        if let Some(i) = c.values.iter().position(|v| !v.is_finite()) {
            let message = format!("found {}, expected a finite number", c.values[i]);
            return Err(fail(i, c.name, message));
        }
    }
    if let Some(i) = time.windows(2).position(|w| w[1] <= w[0]) {
        let message = format!(
            "time {} does not increase (previous point is at {})",
            time[i + 1],
            time[i]
        );
        return Err(fail(i + 1, "time_s", message));
    }
    if let Some(i) = speed.values.iter().position(|&v| v < 0.0) {
        let message = format!(
            "found {} {}, expected a speed of 0 or more",
            speed.values[i], speed.unit
        );
        return Err(fail(i, speed.name, message));
    }
    // Results give speeds in km/h: m/s × 3.6 (larger than the km/h and mph columns' factors).
    if let Some(i) = speed.values.iter().position(|&v| !(v * 3.6).is_finite()) {
        let message = format!(
            "found {} {}, too large to represent in km/h",
            speed.values[i], speed.unit
        );
        return Err(fail(i, speed.name, message));
    }
    if let Some(i) = grade.values.iter().position(|g| g.abs() > grade_limit) {
        let message = format!(
            "found {}{}, expected a grade from -{grade_limit} to {grade_limit}{}",
            grade.values[i], grade.unit, grade.unit
        );
        return Err(fail(i, grade.name, message));
    }
    // Values far apart (near f64::MAX, or a step of 1e-300 s between two speeds) overflow the
    // span, an acceleration or the distance, and with them every figure of the cycle.
    let (v, unit) = (speed.values, speed.unit);
    let mut distance = 0.0;
    for i in 1..n {
        let h = time[i] - time[i - 1];
        distance += 0.5 * (v[i - 1] + v[i]) * h;
        let (column, message) = if !(time[i] - time[0]).is_finite() {
            let (t0, t) = (time[0], time[i]);
            (
                "time_s",
                format!("the span from {t0} s to {t} s is too large to represent"),
            )
        } else if !((v[i] - v[i - 1]) / h).is_finite() {
            let (a, b) = (v[i - 1], v[i]);
            let m = format!(
                "{a} {unit} to {b} {unit} in {h} s: the acceleration is too large to represent"
            );
            (speed.name, m)
        } else if !distance.is_finite() {
            let m = "the distance up to this point is too large to represent".to_string();
            (speed.name, m)
        } else {
            continue;
        };
        return Err(fail(i, column, message));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cycle(t: &[f64], v: &[f64]) -> SpeedCycle {
        SpeedCycle::new("c", "test", 0, t.to_vec(), v.to_vec(), Vec::new()).unwrap()
    }

    #[test]
    fn stats_of_a_small_trace() {
        // Trapezoids: 2·(0+4)/2 + 3·4 + 1·(4+0)/2 = 18 m in 6 s. Below 0.1 m/s: 0.1/4 of the
        // 2-s ramp up and 0.1/4 of the 1-s ramp down, 0.075 s of 6.
        let s = cycle(&[0.0, 2.0, 5.0, 6.0], &[0.0, 4.0, 4.0, 0.0]).stats();
        assert_eq!(
            (s.duration_s, s.distance_m, s.mean_speed_mps),
            (6.0, 18.0, 3.0)
        );
        assert_eq!((s.max_speed_mps, s.max_acceleration_mps2), (4.0, 2.0));
        assert_eq!(s.max_deceleration_mps2, -4.0);
        assert!((s.idle_fraction - 0.0125).abs() < 1e-15);
        let still = cycle(&[0.0, 10.0], &[0.0, 0.0]).stats();
        assert_eq!(
            (still.idle_fraction, still.max_deceleration_mps2),
            (1.0, 0.0)
        );
    }

    #[test]
    fn concat_joins_at_the_seam() {
        let a = cycle(&[0.0, 1.0, 2.0], &[0.0, 1.0, 0.0]);
        let c = SpeedCycle::concat("aa", &[&a, &a]);
        assert_eq!(c.time_s(), &[0.0, 1.0, 2.0, 3.0, 4.0]);
        assert_eq!(c.speed_mps(), &[0.0, 1.0, 0.0, 1.0, 0.0]);
        // Different speeds at the seam: the later part starts one of its steps later.
        let up = cycle(&[0.0, 1.0], &[0.0, 1.0]);
        let down = cycle(&[10.0, 12.0], &[2.0, 0.0]);
        let c = SpeedCycle::concat("ud", &[&up, &down]);
        assert_eq!(c.time_s(), &[0.0, 1.0, 3.0, 5.0]);
        assert_eq!(c.speed_mps(), &[0.0, 1.0, 2.0, 0.0]);
        assert_eq!(SpeedCycle::concat("none", &[]).duration_s(), 1.0);
    }

    #[test]
    fn slice_interpolates_clamps_and_rebases() {
        let c = cycle(&[0.0, 2.0, 5.0, 6.0], &[0.0, 4.0, 4.0, 0.0]);
        let s = c.slice("s", 1.0, 5.5);
        assert_eq!(s.time_s(), &[0.0, 1.0, 4.0, 4.5]);
        assert_eq!(s.speed_mps(), &[2.0, 4.0, 4.0, 2.0]);
        assert_eq!(c.slice("all", -10.0, f64::NAN).time_s(), c.time_s());
        let step = c.slice("empty", 3.0, 3.0);
        assert_eq!(
            (step.time_s(), step.speed_mps()),
            (&[0.0, 3.0][..], &[4.0, 4.0][..])
        );
        assert_eq!(c.slice("end", 9.0, 1.0).time_s(), &[0.0, 1.0]);
        assert_eq!(c.slice("nan", f64::NAN, f64::NAN).len(), 4);
    }
}
