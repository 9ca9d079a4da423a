//! The paper's drive train, stepped at a fixed interval: cycle → DC motor → ideal controller
//! (gain K) → battery, with the P-I controller closing K on the battery error.
//!
//! Time convention: the sample at the end of each step is the left limit there (at a knot of
//! the torque table the inductive voltage `L_H·dI/dt` jumps; the sample belongs to the step that
//! ends). The first sample is the drive at rest before the cycle starts: zero current and, the
//! current having been constant before, `dI/dt = 0`, which is what gives the paper's −200 V error
//! at t = 0. Motor-side energies are exact integrals over the pieces of each step (the table's
//! knots split a step); the P-I integral is trapezoidal (second order).

use super::quadrature::split_quadratic;
use crate::components::{DcMotor, IdealController, PaperBattery};
use crate::control::{gain_loop::Unbounded, LoopPoint, LoopSolution, PiGain, PiGainState};
use crate::cycle::{Segment, TorqueCycle};
use crate::error::{Error, Result};
use crate::ledger::{PaperAccumulator, PaperLedger};
use crate::output::paper::{PaperHistory, PaperSample, PaperSummary};
use crate::quadrant::quadrant;

/// Everything the paper's model needs.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperModel {
    /// Motor speed and torque over time.
    pub cycle: TorqueCycle,
    /// The DC machine.
    pub motor: DcMotor,
    /// The battery.
    pub battery: PaperBattery,
    /// The P-I gain controller.
    pub controller: PiGain,
    /// Fixed step, s.
    pub time_step_s: f64,
}

/// What to record.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunOptions {
    /// Record every n-th step (and the first and last); 0 records nothing (summary only).
    pub save_interval: usize,
}

/// The result of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperRun {
    /// Whole-run figures.
    pub summary: PaperSummary,
    /// Recorded signals, if asked for.
    pub history: Option<PaperHistory>,
    /// The controller's state at the end of the run.
    pub final_controller: PiGainState,
}

/// The most steps a run may take (a 100 s cycle at 1 µs is 10⁸).
pub const MAX_STEPS: usize = 2_000_000_000;

impl PaperModel {
    /// Checks the parameters and that the step divides the cycle; returns the number of steps.
    pub fn validate(&self, origin: &str) -> Result<usize> {
        self.motor.validate(origin, "motor")?;
        self.battery.validate(origin, "battery")?;
        self.controller.validate(origin, "controller")?;
        crate::error::require_positive(origin, "simulation.time_step_s", self.time_step_s)?;
        let duration = self.cycle.duration_s();
        let n = (duration / self.time_step_s).round();
        if n < 1.0 || (n * self.time_step_s - duration).abs() > 1e-9 * duration {
            return Err(Error::invalid(
                origin,
                "simulation.time_step_s",
                format!(
                    "{} s does not divide the cycle's {duration} s into a whole number of steps",
                    self.time_step_s
                ),
            ));
        }
        if n > MAX_STEPS as f64 {
            return Err(Error::invalid(
                origin,
                "simulation.time_step_s",
                format!(
                    "{} s makes {n} steps; at most {MAX_STEPS} are allowed",
                    self.time_step_s
                ),
            ));
        }
        Ok(n as usize)
    }
}

/// Running statistics of the battery error and the other extremes.
struct Stats {
    gain_min: f64,
    gain_max: f64,
    error_initial: f64,
    settle_time: Option<f64>,
    peak_after: f64,
    peak_after_time: Option<f64>,
    within_1v: usize,
    samples: usize,
    last_error: f64,
    vh_max: f64,
    ih_max_abs: f64,
    il_max: f64,
    il_min: f64,
    quadrant_steps: [usize; 5],
}

impl Stats {
    fn new(error_initial: f64) -> Self {
        Self {
            gain_min: f64::INFINITY,
            gain_max: f64::NEG_INFINITY,
            error_initial,
            settle_time: None,
            peak_after: 0.0,
            peak_after_time: None,
            within_1v: 0,
            samples: 0,
            last_error: error_initial,
            vh_max: f64::NEG_INFINITY,
            ih_max_abs: 0.0,
            il_max: f64::NEG_INFINITY,
            il_min: f64::INFINITY,
            quadrant_steps: [0; 5],
        }
    }

    #[inline]
    fn add(&mut self, t: f64, vh: f64, ih: f64, sol: &LoopSolution) {
        let (k, e) = (sol.gain, sol.battery_error_v);
        self.gain_min = self.gain_min.min(k);
        self.gain_max = self.gain_max.max(k);
        let abs = e.abs();
        if abs < 1.0 {
            self.within_1v += 1;
        }
        if self.settle_time.is_some() {
            if abs > self.peak_after {
                self.peak_after = abs;
                self.peak_after_time = Some(t);
            }
        } else if abs <= 1.0 || (self.samples > 0 && e.signum() != self.last_error.signum()) {
            // Within 1 V, or across zero since the last sample (it passed through the band).
            self.settle_time = Some(t);
        }
        self.last_error = e;
        self.samples += 1;
        self.vh_max = self.vh_max.max(vh);
        self.ih_max_abs = self.ih_max_abs.max(ih.abs());
        let il = k * ih;
        self.il_max = self.il_max.max(il);
        self.il_min = self.il_min.min(il);
    }
}

#[inline]
fn point(battery: &PaperBattery, voltage_v: f64, current_a: f64) -> LoopPoint {
    LoopPoint {
        motor_voltage_v: voltage_v,
        motor_current_a: current_a,
        internal_voltage_v: battery.internal_voltage_v,
        resistance_ohm: battery.resistance_ohm,
    }
}

/// Adds the exact integrals over `[a, b]` inside one piece of the cycle.
#[inline]
fn integrate_piece(motor: &DcMotor, seg: &Segment, a: f64, b: f64, acc: &mut PaperAccumulator) {
    let h = b - a;
    if h <= 0.0 {
        return;
    }
    let m = 0.5 * (a + b);
    let (ta, tm, tb) = (seg.torque(a), seg.torque(m), seg.torque(b));
    let (wa, wm, wb) = (seg.speed(a), seg.speed(m), seg.speed(b));
    let pa = motor.operating_point(ta, seg.torque_slope, wa);
    let pm = motor.operating_point(tm, seg.torque_slope, wm);
    let pb = motor.operating_point(tb, seg.torque_slope, wb);
    let (pos, neg) = split_quadratic(
        pa.voltage_v * pa.current_a,
        pm.voltage_v * pm.current_a,
        pb.voltage_v * pb.current_a,
        h,
    );
    acc.battery_positive_j += pos;
    acc.battery_negative_j += neg;
    let (pos, neg) = split_quadratic(ta * wa, tm * wm, tb * wb, h);
    acc.road_positive_j += pos;
    acc.road_negative_j += neg;
    let (ia, im, ib) = (pa.current_a, pm.current_a, pb.current_a);
    acc.copper_j += h / 6.0 * motor.armature_resistance_ohm * (ia * ia + 4.0 * im * im + ib * ib);
    acc.magnetic_j += motor.magnetic_energy(ib) - motor.magnetic_energy(ia);
}

fn loop_error(step: usize, t: f64, p: &LoopPoint) -> impl FnOnce(Unbounded) -> Error {
    let message = format!(
        "V_H = {} V, I_H = {} A; lower controller.kp_per_v or battery.resistance_ohm",
        p.motor_voltage_v, p.motor_current_a
    );
    move |_| Error::GainLoop {
        step,
        time_s: t,
        message,
    }
}

fn check_finite(step: usize, t: f64, values: [(&'static str, f64); 4]) -> Result<()> {
    for (signal, value) in values {
        if !value.is_finite() {
            return Err(Error::NonFinite {
                step,
                time_s: t,
                signal,
                value,
            });
        }
    }
    Ok(())
}

/// Runs the paper's model. The model is validated first (`origin` names it in errors).
pub fn run_paper(model: &PaperModel, options: RunOptions, origin: &str) -> Result<PaperRun> {
    let steps = model.validate(origin)?;
    let PaperModel {
        cycle,
        motor,
        battery,
        controller,
        time_step_s: dt,
    } = model;
    let segs = cycle.segments();
    let t0 = cycle.start_s();
    let t_end = cycle.end_s();
    let eps = 1e-9 * dt;
    let save = options.save_interval;
    let mut history = (save > 0).then(|| PaperHistory::with_capacity(steps / save + 2));

    // The initial instant: at rest before the cycle, dI/dt = 0.
    let mut state: PiGainState = controller.initial_state();
    let first = &segs[0];
    let op = motor.operating_point(first.torque0, 0.0, first.speed0);
    let p = point(battery, op.voltage_v, op.current_a);
    let sol = controller
        .solve_now(&state, &p)
        .map_err(loop_error(0, t0, &p))?;
    check_finite(
        0,
        t0,
        [
            ("motor_voltage_v", op.voltage_v),
            ("motor_current_a", op.current_a),
            ("gain", sol.gain),
            ("battery_error_v", sol.battery_error_v),
        ],
    )?;
    let mut stats = Stats::new(sol.battery_error_v);
    stats.add(t0, op.voltage_v, op.current_a, &sol);
    let record = |h: &mut Option<PaperHistory>,
                  t: f64,
                  w: f64,
                  tq: f64,
                  vh: f64,
                  ih: f64,
                  s: &LoopSolution| {
        if let Some(h) = h {
            let (vl, il) = IdealController::low_side(s.gain, vh, ih);
            h.push(&PaperSample {
                time_s: t,
                speed_rad_s: w,
                torque_nm: tq,
                motor_voltage_v: vh,
                motor_current_a: ih,
                battery_voltage_v: vl,
                battery_current_a: il,
                battery_error_v: s.battery_error_v,
                gain: s.gain,
            });
        }
    };
    record(
        &mut history,
        t0,
        first.speed0,
        first.torque0,
        op.voltage_v,
        op.current_a,
        &sol,
    );

    // Just after t0 the first piece's slope applies.
    let start = motor.operating_point(first.torque0, first.torque_slope, first.speed0);
    let mut error_plus = if start.voltage_v == op.voltage_v {
        sol.battery_error_v
    } else {
        let p = point(battery, start.voltage_v, start.current_a);
        controller
            .solve_now(&state, &p)
            .map_err(loop_error(0, t0, &p))?
            .battery_error_v
    };
    let mut il_plus = sol.gain * op.current_a;
    let mut acc = PaperAccumulator::default();
    let mut j = 0usize;
    let mut t_a = t0;
    let last_seg = segs.len() - 1;

    for n in 1..=steps {
        let t_b = if n == steps {
            t_end
        } else {
            t0 + n as f64 * dt
        };
        // Exact motor-side integrals over [t_a, t_b], split at knots inside the step.
        let mut a = t_a;
        while j < last_seg && segs[j].t1 < t_b - eps {
            integrate_piece(motor, &segs[j], a, segs[j].t1, &mut acc);
            a = segs[j].t1;
            j += 1;
        }
        let seg = &segs[j];
        integrate_piece(motor, seg, a, t_b, &mut acc);

        // The end of the step (left limit) and the loop there.
        let (w, tq) = (seg.speed(t_b), seg.torque(t_b));
        let op = motor.operating_point(tq, seg.torque_slope, w);
        let p = point(battery, op.voltage_v, op.current_a);
        let sol = controller
            .step(&mut state, error_plus, &p, *dt)
            .map_err(loop_error(n, t_b, &p))?;
        check_finite(
            n,
            t_b,
            [
                ("motor_voltage_v", op.voltage_v),
                ("motor_current_a", op.current_a),
                ("gain", sol.gain),
                ("battery_error_v", sol.battery_error_v),
            ],
        )?;
        let il = sol.gain * op.current_a;
        acc.battery_resistive_j +=
            0.5 * dt * battery.resistance_ohm * (il_plus * il_plus + il * il);
        stats.add(t_b, op.voltage_v, op.current_a, &sol);
        stats.quadrant_steps[quadrant(w, tq) as usize] += 1;
        if save > 0 && (n % save == 0 || n == steps) {
            record(&mut history, t_b, w, tq, op.voltage_v, op.current_a, &sol);
        }

        // The start of the next step (right limit): a new piece if t_b is its knot.
        error_plus = sol.battery_error_v;
        il_plus = il;
        if j < last_seg && segs[j].t1 <= t_b + eps {
            j += 1;
            let next = &segs[j];
            if next.torque_slope != seg.torque_slope {
                let op = motor.operating_point(tq, next.torque_slope, w);
                let p = point(battery, op.voltage_v, op.current_a);
                let s = controller
                    .solve_now(&state, &p)
                    .map_err(loop_error(n, t_b, &p))?;
                error_plus = s.battery_error_v;
                il_plus = s.gain * op.current_a;
            }
        }
        t_a = t_b;
    }

    let ledger = PaperLedger::from_accumulator(&acc);
    let q = stats.quadrant_steps.map(|c| c as f64 * dt);
    let summary = PaperSummary {
        duration_s: t_end - t0,
        steps,
        time_step_s: *dt,
        motoring_energy_wh: ledger_wh(acc.battery_positive_j),
        regen_energy_wh: ledger_wh(acc.battery_negative_j),
        net_energy_wh: ledger.battery_terminal_wh,
        gain_min: stats.gain_min,
        gain_max: stats.gain_max,
        battery_error_initial_v: stats.error_initial,
        battery_error_settle_time_s: stats.settle_time,
        battery_error_peak_after_start_v: stats.peak_after,
        battery_error_peak_after_start_time_s: stats.peak_after_time,
        battery_error_within_1v_fraction: stats.within_1v as f64 / stats.samples as f64,
        motor_voltage_max_v: stats.vh_max,
        motor_current_max_abs_a: stats.ih_max_abs,
        battery_current_max_a: stats.il_max,
        battery_current_min_a: stats.il_min,
        quadrant_time_s: q,
        ledger_closure_relative_error: ledger.closure_relative_error,
        ledger,
    };
    Ok(PaperRun {
        summary,
        history,
        final_controller: state,
    })
}

#[inline]
fn ledger_wh(j: f64) -> f64 {
    j / crate::ledger::J_PER_WH
}
