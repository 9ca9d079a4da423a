//! The DC drive train's electrical dynamics in a forward-facing run.
//!
//! The backward run treats the armature current as whatever the torque needs (`I = T/K_m`, an
//! infinitely fast current loop). Here the current is a state of its own: each step a current
//! controller aims at the current the driver's torque needs and holds the armature voltage that
//! gets there at the step's end, within the voltage limit; the current follows its exact RL
//! exponential under that voltage (see [`DcMotor::current_controlled_step`]), and the vehicle's
//! speed follows from the mean torque it gives. The armature time constant L/R (milliseconds to
//! a few hundred) is thus integrated exactly however long the step, while the vehicle's speed
//! keeps the implicit midpoint rule of the rest of the forward run.
//!
//! The paper's P-I controller of the converter gain K runs beside it when the vehicle has one.
//! The converter is ideal, as in the paper: K only splits the power between battery-side voltage
//! and current (`V_L = V_H/K`, `I_L = K·I_H`), so it shapes no energy; the battery error
//! `B_err = V_L + I_L·R − E` measures how far K is from the value that matches the pack's
//! source voltage E and resistance R over the step (the pack's own law, `V = E − I·R`, is the
//! paper's equation (6) with R_A = −R).

use super::DcTraction;
use crate::components::battery::Circuit;
use crate::components::dc_motor::{ArmatureStep, ArmatureWeights};
use crate::control::{gain_loop::Unbounded, LoopPoint, PiGain, PiGainState};
use crate::error::{Error, Result};
use crate::powertrain::dc::results::{DcDriveHistory, DcDriveSample, DcDriveSummary};
use crate::powertrain::electric::step::{power_ratio, Ctx, Step};
use crate::run::prepared::CycleStep;

/// The longest step of the gain loop, s: the paper's own step (its time constant K/(K_I·E) is
/// about 20 ms per unit of K with the paper's gains).
const GAIN_STEP_S: f64 = 1e-3;

/// The most gain-loop sub-steps in one vehicle step.
const MAX_GAIN_STEPS: f64 = 100_000.0;

/// The paper's gain loop inside a vehicle.
struct GainLoop {
    pi: PiGain,
    state: PiGainState,
    gain: f64,
    error_v: f64,
}

/// The DC drive train's state in a forward run.
pub(crate) struct DcDrive {
    /// Armature current at the end of the last step, A.
    current_a: f64,
    /// The last step's armature figures, for the gain loop and the record, and its start current.
    last: ArmatureStep,
    start_current_a: f64,
    target_a: f64,
    /// The armature's weights and the current loop's e^{−h/τ_c} for the last step length.
    weights: Option<(ArmatureWeights, f64)>,
    gain: Option<GainLoop>,
    history: Option<DcDriveHistory>,
    summary: DcDriveSummary,
    settled: bool,
    /// Time with K free, and within ±1 V of it, s.
    free_s: f64,
    within_s: f64,
    steps: usize,
    t0: f64,
}

impl DcDrive {
    /// At rest with no current, recording a history if `record`.
    pub(super) fn new(motor: &DcTraction, t0: f64, record: bool) -> Self {
        Self {
            current_a: 0.0,
            last: ArmatureStep::default(),
            start_current_a: 0.0,
            target_a: 0.0,
            weights: None,
            gain: motor.gain_controller.map(|pi| GainLoop {
                state: pi.initial_state(),
                pi,
                gain: 0.0,
                error_v: f64::NAN,
            }),
            history: record.then(DcDriveHistory::default),
            summary: DcDriveSummary {
                gain_controller: motor.gain_controller.is_some(),
                gain_min: f64::INFINITY,
                gain_max: f64::NEG_INFINITY,
                ..DcDriveSummary::default()
            },
            settled: false,
            free_s: 0.0,
            within_s: 0.0,
            steps: 0,
            t0,
        }
    }

    /// Replaces `step` (the step the driver's torque would give with an instant current) by the
    /// step as the drive train delivers it: the current controller aims at that step's torque,
    /// and the end speed is the one at which the force balances the mean torque the armature
    /// current gives, plus the friction brakes' force, which answers at once and stays as the
    /// asked step has it.
    #[inline(never)]
    pub(super) fn respond(
        &mut self,
        m: &DcTraction,
        ctx: &Ctx<'_, DcTraction>,
        s: &CycleStep,
        v0: f64,
        step: &mut Step,
    ) {
        let asked = *step;
        let k = &m.machine;
        let (w, follow) = match self.weights {
            Some(w) if w.0.h == s.h => w,
            _ => *self.weights.insert((
                k.armature_weights(s.h),
                (-s.h / m.current_loop_time_constant_s).exp(),
            )),
        };
        let (i0, target) = (self.current_a, k.current(asked.motor_torque));
        // The closed current loop answers as a first-order lag: where the current should be at
        // the step's end (the controller holds the voltage that puts it there).
        let aim = target + (i0 - target) * follow;
        let friction_force = if asked.w.v_mean > 0.0 {
            asked.w.friction / asked.w.v_mean
        } else {
            0.0
        };
        // Force the speed `v` needs beyond what the drive train gives there; it rises with v.
        let at = |v: f64| {
            let out = ctx.kinematics(s, v0, v);
            let arm = k.current_controlled_step(&w, i0, aim, out.motor_speed, m.max_voltage_v);
            let torque = k.torque_constant_nm_per_a * arm.mean_current_a;
            let excess = out.w.force - ctx.wheel_force(torque) - friction_force;
            (out, arm, excess)
        };
        let (mut lo, mut hi) = (0.0, asked.w.v.max(v0) + 1.0);
        let (mut out, mut arm, start) = at(0.0);
        if start < 0.0 {
            for _ in 0..200 {
                if at(hi).2 >= 0.0 {
                    break;
                }
                lo = hi;
                hi *= 2.0;
            }
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if at(mid).2 < 0.0 {
                    lo = mid
                } else {
                    hi = mid
                }
                if hi - lo <= 1e-12 * hi.max(1.0) {
                    break;
                }
            }
            (out, arm, _) = at(lo);
        }
        // The step with that torque: the friction brakes take what the motor does not (so the
        // books close exactly), and the electrical side is the armature's own.
        let torque = k.torque_constant_nm_per_a * arm.mean_current_a;
        out.motor_torque = torque;
        out.shaft = torque * out.motor_speed;
        let drive_wheel = ctx.wheel_force(torque) * out.w.v_mean;
        out.w.friction = if torque < 0.0 || friction_force < 0.0 {
            out.w.wheel - drive_wheel
        } else {
            0.0
        };
        out.electrical = arm.voltage_v * arm.mean_current_a;
        out.magnetic = (k.magnetic_energy(arm.end_current_a) - k.magnetic_energy(i0)) / s.h;
        out.dc_current = arm.end_current_a;
        out.eta = power_ratio(out.shaft, out.electrical);
        out.limit = asked.limit;
        out.regen_limit = asked.regen_limit;
        ctx.supply(&mut out);
        self.start_current_a = i0;
        self.current_a = arm.end_current_a;
        self.target_a = target;
        self.last = arm;
        *step = out;
    }

    /// After the battery's step (its circuit was `c`): steps the gain loop and records the step
    /// that ended at `t`, number `index`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn after_pack(
        &mut self,
        motor: &DcTraction,
        c: &Circuit,
        t: f64,
        h: f64,
        index: usize,
        record: bool,
    ) -> Result<()> {
        let arm = self.last;
        let i0 = self.start_current_a;
        let point = LoopPoint {
            motor_voltage_v: arm.voltage_v,
            motor_current_a: i0,
            internal_voltage_v: c.e,
            resistance_ohm: -c.r,
        };
        let k = &motor.machine;
        let fail = |_: Unbounded| Error::GainLoop {
            step: index,
            time_s: t,
            message: format!(
                "V_H = {} V, I_H = {} A; lower motor.gain_controller.kp_per_v",
                point.motor_voltage_v, point.motor_current_a
            ),
        };
        if self.steps == 0 {
            if let Some(hist) = &mut self.history {
                hist.push(&DcDriveSample {
                    time_s: self.t0,
                    ..DcDriveSample::default()
                });
            }
        }
        let t_start = t - h - self.t0;
        let (gain, error, peak) = match &mut self.gain {
            Some(g) => {
                if g.error_v.is_nan() {
                    // The first instant: the loop at rest, before any current flows.
                    let rest = LoopPoint {
                        motor_voltage_v: 0.0,
                        motor_current_a: 0.0,
                        ..point
                    };
                    let sol = g.pi.solve_now(&g.state, &rest).map_err(fail)?;
                    (g.gain, g.error_v) = (sol.gain, sol.battery_error_v);
                    self.summary.battery_error_initial_v = sol.battery_error_v;
                    (self.summary.gain_min, self.summary.gain_max) = (sol.gain, sol.gain);
                    if let Some(first) = self.history.as_mut().filter(|h| h.len() == 1) {
                        first.controller_gain[0] = sol.gain;
                        first.battery_error_v[0] = sol.battery_error_v;
                        first.battery_error_step_peak_v[0] = sol.battery_error_v;
                    }
                }
                // The loop's own time constant, K/(K_I·E), is tens of milliseconds, shorter than
                // a vehicle step: it is stepped at most GAIN_STEP_S at a time, with the armature
                // current along its exponential (the voltage and the pack's E and R hold over
                // the vehicle step). The error at each sub-step's start is the last one's end,
                // but for the first, where the voltage has just stepped (at the old K).
                // (At most MAX_GAIN_STEPS a vehicle step: the solve is exact and stable at any
                // step, so a very long step only resolves the loop more coarsely.)
                let n = (h / GAIN_STEP_S).ceil().clamp(1.0, MAX_GAIN_STEPS);
                let hs = h / n;
                let decay = (-hs * k.armature_resistance_ohm / k.armature_inductance_h).exp();
                let mut start = point.battery_error(g.gain);
                let mut p = point;
                let sum = &mut self.summary;
                let mut peak = 0.0f64;
                for j in 1..=n as usize {
                    p.motor_current_a =
                        arm.steady_current_a + (p.motor_current_a - arm.steady_current_a) * decay;
                    let sol = g.pi.step(&mut g.state, start, &p, hs).map_err(fail)?;
                    let e = sol.battery_error_v;
                    (g.gain, g.error_v, start) = (sol.gain, e, e);
                    if e.abs() > peak.abs() {
                        peak = e;
                    }
                    sum.gain_min = sum.gain_min.min(sol.gain);
                    sum.gain_max = sum.gain_max.max(sol.gain);
                    // At K's floor (at rest, creeping) no gain can match the pack: V_H/K_min is
                    // below its voltage, and the error is about −E, as at the paper's t = 0.
                    // The statistics are of the time with K free.
                    let at = t_start + j as f64 * hs;
                    if sol.saturated {
                        sum.gain_saturated_s += hs;
                        continue;
                    }
                    self.free_s += hs;
                    if e.abs() < 1.0 {
                        self.within_s += hs;
                        if !self.settled {
                            self.settled = true;
                            sum.battery_error_settling_s = at;
                        }
                    } else if self.settled && e.abs() > sum.battery_error_peak_after_settling_v {
                        sum.battery_error_peak_after_settling_v = e.abs();
                        sum.battery_error_peak_time_s = at;
                    }
                }
                (g.gain, g.error_v, peak)
            }
            None => (0.0, 0.0, 0.0),
        };
        let sum = &mut self.summary;
        sum.armature_current_peak_a = sum.armature_current_peak_a.max(arm.mean_current_a.abs());
        sum.armature_voltage_peak_v = sum.armature_voltage_peak_v.max(arm.voltage_v.abs());
        sum.voltage_limited_steps += usize::from(arm.voltage_limited);
        sum.current_error_max_a = sum
            .current_error_max_a
            .max((arm.end_current_a - self.target_a).abs());
        self.steps += 1;
        if let Some(hist) = self.history.as_mut().filter(|_| record) {
            hist.push(&DcDriveSample {
                time_s: t,
                armature_voltage_v: arm.voltage_v,
                armature_current_a: arm.mean_current_a,
                armature_current_end_a: arm.end_current_a,
                armature_current_target_a: self.target_a,
                controller_gain: gain,
                battery_error_v: error,
                battery_error_step_peak_v: peak,
            });
        }
        Ok(())
    }

    /// The record and the summary.
    pub(super) fn finish(mut self, t_end: f64) -> (Option<DcDriveHistory>, DcDriveSummary) {
        let sum = &mut self.summary;
        if self.gain.is_some() && self.steps > 0 {
            if !self.settled {
                sum.battery_error_settling_s = t_end - self.t0;
            }
            sum.battery_error_fraction_within_1v = if self.free_s > 0.0 {
                self.within_s / self.free_s
            } else {
                0.0
            };
        } else {
            (sum.gain_min, sum.gain_max) = (0.0, 0.0);
        }
        (self.history, self.summary)
    }
}
