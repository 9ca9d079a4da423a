//! Cycle-derived quantities, computed once per cycle and shared by every run on it.

use crate::cycle::SpeedCycle;

/// One step of a prepared cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleStep {
    /// Time at the end of the step, s.
    pub t: f64,
    /// Step length, s.
    pub h: f64,
    /// Target speed at the end of the step, m/s.
    pub v: f64,
    /// Speed the trace starts the step at, m/s.
    pub v_start: f64,
    /// Mean grade over the step (rise over run).
    pub grade: f64,
    /// sin θ of that grade.
    pub sin: f64,
    /// cos θ of that grade.
    pub cos: f64,
}

/// The cycle's steps as columns, for a vehicle that follows the trace over them (starts each
/// step at the trace's own speed): the same for every vehicle, so worked out once, and laid out
/// a column per figure so that a loop over steps reads each in order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trace {
    /// Step length, s.
    pub h: Vec<f64>,
    /// Mean speed, `(v_start + v)/2`, m/s.
    pub v_mean: Vec<f64>,
    /// Acceleration, `(v − v_start)/h`, m/s².
    pub accel: Vec<f64>,
    /// sin θ of the step's grade.
    pub sin: Vec<f64>,
    /// cos θ of the step's grade.
    pub cos: Vec<f64>,
}

impl Trace {
    /// Steps.
    pub fn len(&self) -> usize {
        self.h.len()
    }

    /// Whether there is no step.
    pub fn is_empty(&self) -> bool {
        self.h.is_empty()
    }
}

/// A cycle as steps, with its target distance.
#[derive(Debug, Clone, PartialEq)]
pub struct PreparedCycle {
    /// Cycle name.
    pub name: String,
    /// Time of the first sample, s.
    pub t0: f64,
    /// Speed at the first sample, m/s.
    pub v0: f64,
    /// The steps.
    pub steps: Vec<CycleStep>,
    /// The steps along the trace, as columns.
    pub trace: Trace,
    /// Distance of the trace (trapezoid rule), m.
    pub distance_m: f64,
}

impl PreparedCycle {
    /// Prepares a cycle.
    pub fn new(cycle: &SpeedCycle) -> Self {
        let (t, v, g) = (cycle.time_s(), cycle.speed_mps(), cycle.grade());
        let mut steps = Vec::with_capacity(t.len().saturating_sub(1));
        let mut trace = Trace::default();
        let mut distance_m = 0.0;
        for i in 1..t.len() {
            let h = t[i] - t[i - 1];
            let grade = 0.5 * (g[i - 1] + g[i]);
            let norm = (1.0 + grade * grade).sqrt();
            distance_m += 0.5 * (v[i - 1] + v[i]) * h;
            steps.push(CycleStep {
                t: t[i],
                h,
                v: v[i],
                v_start: v[i - 1],
                grade,
                sin: grade / norm,
                cos: 1.0 / norm,
            });
            // The very expressions of `Ctx::kinematics`, so that a run taking them from here
            // is the run that works them out, to the bit.
            trace.h.push(h);
            trace.v_mean.push(0.5 * (v[i - 1] + v[i]));
            trace.accel.push((v[i] - v[i - 1]) / h);
            trace.sin.push(grade / norm);
            trace.cos.push(1.0 / norm);
        }
        Self {
            name: cycle.name().to_string(),
            t0: t[0],
            v0: v[0],
            steps,
            trace,
            distance_m,
        }
    }

    /// Span, s.
    pub fn duration_s(&self) -> f64 {
        self.steps.last().map_or(0.0, |s| s.t - self.t0)
    }
}
