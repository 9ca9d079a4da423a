//! The paper's drive train, stepped at a fixed interval: cycle → DC motor → ideal controller
//! (gain K) → battery, with the P-I controller closing K on the battery error.
//!
//! Time convention: the sample at the end of each step is the left limit there (at a knot of
//! the torque table the inductive voltage `L_H·dI/dt` jumps; the sample belongs to the step that
//! ends). The first sample is the drive at rest before the cycle starts: zero current and, the
//! current having been constant before, `dI/dt = 0`, which is what gives the paper's −200 V error
//! at t = 0.
//!
//! Work is split by what it depends on. The motor side (current, voltage, power) is fixed by the
//! cycle, linear or quadratic in time on each piece of the table: its energies are exact
//! integrals computed once per piece, and its voltage and current are evaluated at the step ends
//! from per-piece coefficients. Only the P-I loop and the battery side are stepped; the P-I
//! integral is trapezoidal (second order).

use super::quadrature::split_quadratic;
use super::{IdealController, PaperBattery};
use crate::components::DcMotor;
use crate::control::{gain_loop::Unbounded, LoopPoint, LoopSolution, PiGain, PiGainState};
use crate::cycle::{Segment, TorqueCycle};

use crate::error::{check_finite, Error, Result};
use crate::paper::ledger::{PaperAccumulator, PaperLedger};
use crate::paper::results::{PaperHistory, PaperSample, PaperSummary};
use crate::quadrant::quadrant;
use crate::results::ledger::J_PER_WH;

use super::stats::Stats;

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

#[inline]
fn point(battery: &PaperBattery, voltage_v: f64, current_a: f64) -> LoopPoint {
    LoopPoint {
        motor_voltage_v: voltage_v,
        motor_current_a: current_a,
        internal_voltage_v: battery.internal_voltage_v,
        resistance_ohm: battery.resistance_ohm,
    }
}

/// One piece of the cycle with the motor's linear signals on it, relative to `t0`.
#[derive(Debug, Clone, Copy)]
struct Piece {
    t0: f64,
    t1: f64,
    speed0: f64,
    speed_rate: f64,
    torque0: f64,
    torque_rate: f64,
    vh0: f64,
    vh_rate: f64,
    ih0: f64,
    ih_rate: f64,
}

impl Piece {
    fn new(motor: &DcMotor, s: &Segment) -> Self {
        let at0 = motor.operating_point(s.torque0, s.torque_slope, s.speed0);
        let at1 = motor.operating_point(s.torque(s.t1), s.torque_slope, s.speed(s.t1));
        let h = s.t1 - s.t0;
        Self {
            t0: s.t0,
            t1: s.t1,
            speed0: s.speed0,
            speed_rate: s.speed_slope,
            torque0: s.torque0,
            torque_rate: s.torque_slope,
            vh0: at0.voltage_v,
            vh_rate: (at1.voltage_v - at0.voltage_v) / h,
            ih0: at0.current_a,
            ih_rate: (at1.current_a - at0.current_a) / h,
        }
    }
}

/// Adds the exact motor-side integrals over one whole piece of the cycle. On a piece the
/// current and voltage are linear in time, so power, shaft power and copper loss are quadratics:
/// Simpson's rule and the sign split of [`split_quadratic`] are exact for them.
fn integrate_piece(motor: &DcMotor, seg: &Segment, acc: &mut PaperAccumulator) {
    let (a, b) = (seg.t0, seg.t1);
    let h = b - a;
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

/// The error for a loop with no solution; built only when it happens (never per step).
#[cold]
fn loop_error(step: usize, t: f64, p: &LoopPoint) -> Error {
    Error::GainLoop {
        step,
        time_s: t,
        message: format!(
            "V_H = {} V, I_H = {} A; lower controller.kp_per_v or battery.resistance_ohm",
            p.motor_voltage_v, p.motor_current_a
        ),
    }
}

/// Records one instant into the history.
fn record(
    h: &mut PaperHistory,
    t: f64,
    speed: f64,
    torque: f64,
    vh: f64,
    ih: f64,
    s: &LoopSolution,
) {
    let (vl, il) = IdealController::low_side(s.gain, vh, ih);
    h.push(&PaperSample {
        time_s: t,
        speed_rad_s: speed,
        torque_nm: torque,
        motor_voltage_v: vh,
        motor_current_a: ih,
        battery_voltage_v: vl,
        battery_current_a: il,
        battery_error_v: s.battery_error_v,
        gain: s.gain,
    });
}

/// Runs the paper's model. The model is validated first (`origin` names it in errors).
pub fn run_paper(model: &PaperModel, options: RunOptions, origin: &str) -> Result<PaperRun> {
    let steps = model.validate(origin)?;
    crate::run::check_history(
        origin,
        "simulation.save_interval",
        steps,
        options.save_interval,
    )?;
    let PaperModel {
        cycle,
        motor,
        battery,
        controller,
        time_step_s: dt,
    } = model;
    let dt = *dt;
    let segs = cycle.segments();
    let mut acc = PaperAccumulator::default();
    for seg in &segs {
        integrate_piece(motor, seg, &mut acc);
    }
    let pieces: Vec<Piece> = segs.iter().map(|s| Piece::new(motor, s)).collect();
    let (t0, t_end) = (cycle.start_s(), cycle.end_s());
    let eps = 1e-9 * dt;
    let save = options.save_interval;
    let mut history = (save > 0).then(|| PaperHistory::with_capacity(steps / save + 2));
    let signals = |vh: f64, ih: f64, s: &LoopSolution| {
        [
            ("motor_voltage_v", vh),
            ("motor_current_a", ih),
            ("gain", s.gain),
            ("battery_error_v", s.battery_error_v),
        ]
    };

    // The initial instant: at rest before the cycle, so dI/dt = 0.
    let mut state: PiGainState = controller.initial_state();
    let first = &pieces[0];
    let op = motor.operating_point(first.torque0, 0.0, first.speed0);
    let p = point(battery, op.voltage_v, op.current_a);
    let sol = controller
        .solve_now(&state, &p)
        .map_err(|_: Unbounded| loop_error(0, t0, &p))?;
    check_finite(0, t0, &signals(op.voltage_v, op.current_a, &sol))?;
    let mut stats = Stats::new(sol.battery_error_v);
    stats.add(t0, op.voltage_v, op.current_a, &sol);
    if let Some(h) = &mut history {
        record(
            h,
            t0,
            first.speed0,
            first.torque0,
            op.voltage_v,
            op.current_a,
            &sol,
        );
    }

    // Just after t0 the first piece's slope applies.
    let mut error_plus = sol.battery_error_v;
    let mut il_plus = sol.gain * op.current_a;
    if first.vh0 != op.voltage_v {
        let p = point(battery, first.vh0, first.ih0);
        let s = controller
            .solve_now(&state, &p)
            .map_err(|_: Unbounded| loop_error(0, t0, &p))?;
        error_plus = s.battery_error_v;
        il_plus = s.gain * first.ih0;
    }
    let half_r = 0.5 * dt * battery.resistance_ohm;
    let mut resistive = 0.0;
    let mut j = 0usize;
    let last = pieces.len() - 1;
    let mut until_save = save;

    for n in 1..=steps {
        let t_b = if n == steps {
            t_end
        } else {
            t0 + n as f64 * dt
        };
        // Knots strictly inside the step are passed over: the step ends on the piece after them.
        while j < last && pieces[j].t1 < t_b - eps {
            j += 1;
        }
        let pc = &pieces[j];
        let since = t_b - pc.t0;
        let vh = pc.vh0 + pc.vh_rate * since;
        let ih = pc.ih0 + pc.ih_rate * since;
        let p = point(battery, vh, ih);
        let sol = controller
            .step(&mut state, error_plus, &p, dt)
            .map_err(|_: Unbounded| loop_error(n, t_b, &p))?;
        check_finite(n, t_b, &signals(vh, ih, &sol))?;
        let il = sol.gain * ih;
        resistive += half_r * (il_plus * il_plus + il * il);
        stats.add(t_b, vh, ih, &sol);
        let speed = pc.speed0 + pc.speed_rate * since;
        let torque = pc.torque0 + pc.torque_rate * since;
        stats.quadrant_steps[quadrant(speed, torque) as usize] += 1;
        if let Some(h) = &mut history {
            until_save -= 1;
            if until_save == 0 || n == steps {
                record(h, t_b, speed, torque, vh, ih, &sol);
                until_save = save;
            }
        }

        // The start of the next step (right limit): a new piece if t_b is its knot, with a jump
        // of L_H·dI/dt in the motor voltage if the torque's slope changes there.
        error_plus = sol.battery_error_v;
        il_plus = il;
        if j < last && pc.t1 <= t_b + eps {
            j += 1;
            let next = &pieces[j];
            if next.torque_rate != pc.torque_rate {
                let p = point(battery, next.vh0, next.ih0);
                let s = controller
                    .solve_now(&state, &p)
                    .map_err(|_: Unbounded| loop_error(n, t_b, &p))?;
                error_plus = s.battery_error_v;
                il_plus = s.gain * next.ih0;
            }
        }
    }
    acc.battery_resistive_j = resistive;

    let ledger = PaperLedger::from_accumulator(&acc);
    let summary = PaperSummary {
        duration_s: t_end - t0,
        steps,
        time_step_s: dt,
        motoring_energy_wh: acc.battery_positive_j / J_PER_WH,
        regen_energy_wh: acc.battery_negative_j / J_PER_WH,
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
        quadrant_time_s: super::QuadrantTimes::from_array(
            stats.quadrant_steps.map(|c| c as f64 * dt),
        ),
        ledger_closure_relative_error: ledger.closure_relative_error,
        ledger,
        reference: Default::default(),
        inputs: None,
    };
    // The energies (per piece) and the battery current (K·I_H) are products the step check does
    // not see: extreme but finite inputs can overflow them. Every closure term feeds the ledger.
    let s = &summary;
    check_finite(
        steps,
        t_end,
        &[
            ("ledger", s.ledger_closure_relative_error),
            (
                "battery_resistive_loss_wh",
                s.ledger.battery_resistive_loss_wh,
            ),
            ("battery_current_a", s.battery_current_max_a),
            ("battery_current_a", s.battery_current_min_a),
        ],
    )?;
    Ok(PaperRun {
        summary,
        history,
        final_controller: state,
    })
}
