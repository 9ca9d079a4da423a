//! The backward-facing (quasi-static) vehicle run: from the speed the cycle asks for at each
//! step, the force at the wheels, then back through driveline, motor, inverter and battery, each
//! within its limits. Where the drive train cannot deliver, the vehicle does what it can: the
//! step's end speed is lowered to the highest speed it can reach and the shortfall is recorded;
//! the next step starts from the achieved speed.
//!
//! Over a step of length h from achieved speed v₀ to v₁, the vehicle moves at the mean speed
//! v̄ = (v₀ + v₁)/2 with acceleration (v₁ − v₀)/h, so that `m·a·v̄·h = ½·m·(v₁² − v₀²)` exactly and
//! the energies of each step add up with no residual.

use super::prepared::{CycleStep, PreparedCycle};
use crate::components::battery::{Circuit, StepConstants};
use crate::error::{Error, Result};
use crate::ledger::{VehicleAccumulator, VehicleLedger, J_PER_WH};
use crate::output::vehicle::{LimitCounts, VehicleHistory, VehicleSample, VehicleSummary};
use crate::quadrant::quadrant;
use crate::vehicle::{Motor, Vehicle};

/// What to record.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct VehicleRunOptions {
    /// Record every n-th step (and the first and last); 0 records nothing.
    pub save_interval: usize,
}

/// The result of a vehicle run.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleRun {
    /// Whole-run figures.
    pub summary: VehicleSummary,
    /// Recorded signals, if asked for.
    pub history: Option<VehicleHistory>,
}

/// Which limit shaped a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
enum Limit {
    #[default]
    None,
    Motor,
    Battery,
}

/// Everything about one step at a candidate end speed.
#[derive(Debug, Clone, Copy, Default)]
struct Step {
    v: f64,
    v_mean: f64,
    aero: f64,
    rolling: f64,
    grade: f64,
    inertia: f64,
    force: f64,
    wheel: f64,
    friction: f64,
    motor_speed: f64,
    motor_torque: f64,
    shaft: f64,
    electrical: f64,
    magnetic: f64,
    eta: f64,
    dc: f64,
    terminal: f64,
    aux: f64,
    dc_current: f64,
    limit: Limit,
    regen_limit: Limit,
}

struct Ctx<'a> {
    veh: &'a Vehicle,
    /// Largest terminal discharge and charge power over this step, W.
    available: (f64, f64),
    /// Largest terminal discharge power over this step, auxiliaries included, W.
    discharge_total: f64,
    /// DC machine current at the end of the previous step, A.
    dc_current_prev: f64,
    /// Efficiency-map look-up hint.
    map_hint: std::cell::Cell<[usize; 2]>,
    /// Motor torque per newton at the wheels while driving, r/(G·η), m.
    traction_arm: f64,
    /// Motor torque per newton at the wheels while regenerating, r·η/G, m.
    regen_arm: f64,
    /// 1 / inverter efficiency.
    inv_inverter: f64,
}

impl<'a> Ctx<'a> {
    fn new(veh: &'a Vehicle) -> Self {
        let d = &veh.driveline;
        Ctx {
            veh,
            available: (0.0, 0.0),
            discharge_total: 0.0,
            dc_current_prev: 0.0,
            map_hint: std::cell::Cell::new([0, 0]),
            traction_arm: d.wheel_radius_m / (d.gear_ratio * d.efficiency),
            regen_arm: d.wheel_radius_m * d.regen_efficiency / d.gear_ratio,
            inv_inverter: 1.0 / veh.inverter_efficiency,
        }
    }
}

impl Ctx<'_> {
    /// Electrical power and (for the DC machine) current, copper-loss share and magnetic energy
    /// change rate, for a motor operating point over a step of length `h`.
    #[inline(always)]
    fn electrical(&self, speed: f64, torque: f64, h: f64) -> (f64, f64, f64, f64) {
        match &self.veh.motor {
            Motor::Map(m) => {
                let mut hint = self.map_hint.get();
                let (p, eta) = m.electrical_power_hinted(speed, torque, &mut hint);
                self.map_hint.set(hint);
                (p, eta, 0.0, 0.0)
            }
            Motor::Dc(d) => {
                let k = &d.machine;
                let i = k.current(torque);
                let magnetic = (k.magnetic_energy(i) - k.magnetic_energy(self.dc_current_prev)) / h;
                let p = torque * speed + k.copper_loss(i) + magnetic;
                let eta = if p.abs() > 0.0 {
                    (torque * speed / p)
                        .abs()
                        .min(1.0 / (torque * speed / p).abs())
                } else {
                    0.0
                };
                (p, eta, i, magnetic)
            }
        }
    }

    fn dc_side(&self, electrical: f64) -> f64 {
        if electrical >= 0.0 {
            electrical * self.inv_inverter
        } else {
            electrical * self.veh.inverter_efficiency
        }
    }

    /// The step from `v0` to `v` under `s`. Traction beyond the limits is flagged, not clipped.
    #[inline(always)]
    fn evaluate(&self, s: &CycleStep, v0: f64, v: f64) -> Step {
        let veh = self.veh;
        let d = &veh.driveline;
        let h = s.h;
        let v_mean = 0.5 * (v0 + v);
        let accel = (v - v0) / h;
        // Standing still over the whole step, the brakes hold the vehicle: no force, no power.
        let f = if v_mean > 0.0 {
            veh.road_load.forces(veh.mass_kg, v_mean, s.sin, s.cos)
        } else {
            crate::vehicle::Forces {
                aero: 0.0,
                rolling: 0.0,
                grade: 0.0,
            }
        };
        let inertia = veh.inertial_mass_kg * accel;
        let force = inertia + f.aero + f.rolling + f.grade;
        let wheel = force * v_mean;
        let motor_speed = d.motor_speed(v_mean);
        let mut out = Step {
            v,
            v_mean,
            aero: f.aero,
            rolling: f.rolling,
            grade: f.grade,
            inertia,
            force,
            wheel,
            motor_speed,
            ..Step::default()
        };
        if force >= 0.0 {
            let torque = force * self.traction_arm;
            out.motor_torque = torque;
            out.shaft = torque * motor_speed;
            if motor_speed > veh.motor.max_speed()
                || torque > veh.motor.max_torque(motor_speed) * (1.0 + 1e-12)
            {
                out.limit = Limit::Motor;
            }
        } else {
            // Braking: ask the motor for the regeneration fraction, within its envelope.
            let ask = veh.regen.fraction(v_mean) * force * self.regen_arm;
            let cap = veh.motor.max_regen_torque(motor_speed);
            if ask < -cap {
                out.regen_limit = Limit::Motor;
            }
            out.motor_torque = ask.max(-cap);
        }
        self.finish(&mut out, h);
        if force < 0.0 && out.terminal < self.available.1 {
            // The battery cannot take it all: lower the regeneration torque until it can.
            out.regen_limit = Limit::Battery;
            let (mut lo, mut hi) = (out.motor_torque, 0.0);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                out.motor_torque = mid;
                self.finish(&mut out, h);
                if out.terminal < self.available.1 {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            out.motor_torque = hi;
            self.finish(&mut out, h);
        }
        if force >= 0.0 && out.limit == Limit::None && out.dc > self.available.0 {
            out.limit = Limit::Battery;
        }
        out
    }

    /// Fills in the powers downstream of the motor torque.
    #[inline(always)]
    fn finish(&self, out: &mut Step, h: f64) {
        let d = &self.veh.driveline;
        out.shaft = out.motor_torque * out.motor_speed;
        if out.force < 0.0 {
            // Regenerated share at the wheels; friction takes the rest of the braking power.
            let regen_wheel = out.shaft / d.regen_efficiency;
            out.friction = out.wheel - regen_wheel;
        } else {
            out.friction = 0.0;
        }
        let (p, eta, i, magnetic) = self.electrical(out.motor_speed, out.motor_torque, h);
        out.electrical = p;
        out.eta = eta;
        out.dc_current = i;
        out.magnetic = magnetic;
        out.dc = self.dc_side(p);
        // Auxiliaries are served in full whenever the pack can; a pack at the bottom of its window
        // serves what it has left (regenerated power included), and the rest goes unserved.
        out.aux = self
            .veh
            .aux_power_w
            .min((self.discharge_total - out.dc).max(0.0));
        out.terminal = out.dc + out.aux;
    }
}

/// Runs a vehicle over a prepared cycle, backward-facing.
pub fn run_backward(
    veh: &Vehicle,
    cycle: &PreparedCycle,
    options: VehicleRunOptions,
) -> Result<VehicleRun> {
    super::check_history(
        &cycle.name,
        "save_interval",
        cycle.steps.len(),
        options.save_interval,
    )?;
    let pack = &veh.battery;
    let mut state = pack.initial_state(veh.soc_initial);
    let mut constants: Option<StepConstants> = None;
    let mut ctx = Ctx::new(veh);
    let mut acc = VehicleAccumulator::default();
    let mut limits = LimitCounts::default();
    let save = options.save_interval;
    let n = cycle.steps.len();
    let mut history = (save > 0).then(|| VehicleHistory::with_capacity(n / save.max(1) + 2));
    let mut v_prev = cycle.v0;
    let (mut wheel_pos, mut wheel_neg, mut terminal_out, mut regen) = (0.0, 0.0, 0.0, 0.0);
    let (mut miss_max, mut miss_time, mut distance) = (0.0f64, 0.0, 0.0);
    let mut aux_unserved = 0.0;
    let (mut i_range, mut v_range) = (
        [f64::NEG_INFINITY, f64::INFINITY],
        [f64::NEG_INFINITY, f64::INFINITY],
    );
    if let Some(h) = &mut history {
        let c = pack.circuit(&mut state, &pack.constants(1.0));
        h.push(&VehicleSample {
            time_s: cycle.t0,
            target_speed_kmh: cycle.v0 * 3.6,
            speed_kmh: cycle.v0 * 3.6,
            battery_voltage_v: c.ocv_v,
            soc: state.soc,
            ..VehicleSample::default()
        });
    }
    let mut until_save = save;

    for (k, s) in cycle.steps.iter().enumerate() {
        let kc = match constants {
            Some(c) if c_h(&c) == s.h => c,
            _ => {
                let c = pack.constants(s.h);
                constants = Some(c);
                c
            }
        };
        let circuit: Circuit = pack.circuit(&mut state, &kc);
        let (dis, chg) = pack.available(&state, &circuit);
        ctx.available = ((dis - veh.aux_power_w).max(0.0), chg);
        ctx.discharge_total = dis;
        let mut step = ctx.evaluate(s, v_prev, s.v);
        if step.limit != Limit::None {
            match step.limit {
                Limit::Motor => limits.motor += 1,
                Limit::Battery => limits.battery += 1,
                Limit::None => {}
            }
            step = highest_reachable(&ctx, s, v_prev);
        }
        match step.regen_limit {
            Limit::Motor => limits.regen_motor += 1,
            Limit::Battery => limits.regen_battery += 1,
            Limit::None => {}
        }
        let flows = pack.step(&mut state, &kc, &circuit, step.terminal);
        ctx.dc_current_prev = step.dc_current;
        check(
            k + 1,
            s.t,
            &[
                ("tractive_force_n", step.force),
                ("wheel_power_w", step.wheel),
                ("motor_torque_nm", step.motor_torque),
                ("battery_current_a", flows.current_a),
                ("speed_kmh", step.v),
                ("motor_power_w", step.electrical),
                ("soc", state.soc),
            ],
        )?;

        let h = s.h;
        let vh = step.v_mean * h;
        acc.aero_j += step.aero * vh;
        acc.rolling_j += step.rolling * vh;
        acc.grade_j += step.grade * vh;
        acc.kinetic_j += step.inertia * vh;
        let drive_wheel = step.wheel - step.friction;
        acc.driveline_j += (step.shaft - drive_wheel) * h;
        acc.motor_j += (step.electrical - step.shaft - step.magnetic) * h;
        acc.motor_magnetic_j += step.magnetic * h;
        acc.inverter_j += (step.dc - step.electrical) * h;
        acc.aux_j += step.aux * h;
        aux_unserved += (veh.aux_power_w - step.aux) * h;
        acc.friction_brake_j -= step.friction * h;
        acc.battery_r0_j += flows.r0_loss_j;
        acc.battery_rc_j += flows.rc_loss_j;
        acc.battery_rc_stored_j += flows.rc_stored_j;
        if flows.chemical_j >= 0.0 {
            acc.battery_chemical_out_j += flows.chemical_j
        } else {
            acc.battery_chemical_in_j += flows.chemical_j
        }
        if step.wheel >= 0.0 {
            wheel_pos += step.wheel * h
        } else {
            wheel_neg += step.wheel * h
        }
        if flows.power_w >= 0.0 {
            terminal_out += flows.power_w * h
        } else {
            regen += flows.power_w * h
        }
        distance += vh;
        let shortfall = s.v - step.v;
        miss_max = miss_max.max(shortfall);
        if shortfall > 0.1 / 3.6 {
            miss_time += h;
        }
        if flows.current_a > i_range[0] {
            i_range[0] = flows.current_a;
        }
        if flows.current_a < i_range[1] {
            i_range[1] = flows.current_a;
        }
        if flows.terminal_v > v_range[0] {
            v_range[0] = flows.terminal_v;
        }
        if flows.terminal_v < v_range[1] {
            v_range[1] = flows.terminal_v;
        }
        v_prev = step.v;

        if let Some(hist) = &mut history {
            until_save -= 1;
            if until_save == 0 || k + 1 == n {
                until_save = save;
                hist.push(&VehicleSample {
                    time_s: s.t,
                    target_speed_kmh: s.v * 3.6,
                    speed_kmh: step.v * 3.6,
                    trace_shortfall_kmh: shortfall * 3.6,
                    grade_pct: s.grade * 100.0,
                    tractive_force_n: step.force,
                    wheel_power_w: step.wheel,
                    motor_speed_rpm: step.motor_speed * 30.0 / std::f64::consts::PI,
                    motor_torque_nm: step.motor_torque,
                    motor_efficiency: step.eta,
                    quadrant: f64::from(quadrant(step.motor_speed, step.motor_torque)),
                    motor_power_w: step.electrical,
                    inverter_power_w: step.dc,
                    battery_power_w: flows.power_w,
                    battery_current_a: flows.current_a,
                    battery_voltage_v: flows.terminal_v,
                    soc: state.soc,
                    friction_brake_power_w: -step.friction,
                });
            }
        }
    }

    let ledger = VehicleLedger::from_accumulator(&acc);
    let net_chem_wh = (acc.battery_chemical_out_j + acc.battery_chemical_in_j) / J_PER_WH;
    let km = distance / 1000.0;
    let per_km = if km > 0.0 { net_chem_wh / km } else { 0.0 };
    let per_mi = per_km * MI_KM;
    let wall = per_mi / veh.charger_efficiency;
    let usable_kwh = pack.usable_energy_j() / 3.6e6;
    let summary = VehicleSummary {
        vehicle: veh.name.clone(),
        cycle: cycle.name.clone(),
        duration_s: cycle.duration_s(),
        distance_km: km,
        target_distance_km: cycle.distance_m / 1000.0,
        consumption_wh_per_km: per_km,
        consumption_wh_per_mi: per_mi,
        consumption_wh_per_mi_wall: wall,
        mpge_unadjusted: if wall > 0.0 {
            WH_PER_GALLON / wall
        } else {
            0.0
        },
        wheel_energy_positive_wh: wheel_pos / J_PER_WH,
        wheel_energy_negative_wh: wheel_neg / J_PER_WH,
        battery_terminal_out_wh: terminal_out / J_PER_WH,
        regen_energy_wh: regen / J_PER_WH,
        friction_brake_energy_wh: ledger.friction_brake_wh,
        soc_initial: veh.soc_initial,
        soc_final: state.soc,
        usable_energy_kwh: usable_kwh,
        range_km: if per_km > 0.0 {
            usable_kwh * 1e3 / per_km
        } else {
            0.0
        },
        trace_miss_max_kmh: miss_max * 3.6,
        trace_miss_seconds: miss_time,
        aux_unserved_wh: aux_unserved / J_PER_WH,
        limited_steps: limits,
        battery_current_range_a: if n > 0 { i_range } else { [0.0; 2] },
        battery_voltage_range_v: if n > 0 { v_range } else { [0.0; 2] },
        ledger,
    };
    // Every ledger term feeds the closure, so one test covers them all.
    let last = cycle.steps.last().map_or(cycle.t0, |s| s.t);
    check(
        n,
        last,
        &[
            ("ledger", summary.ledger.closure_relative_error),
            ("consumption_wh_per_km", summary.consumption_wh_per_km),
            ("wheel_energy_negative_wh", summary.wheel_energy_negative_wh),
            ("soc", summary.soc_final),
        ],
    )?;
    Ok(VehicleRun { summary, history })
}

/// Kilometres per mile.
pub const MI_KM: f64 = 1.609_344;
/// Energy content of a gallon of gasoline for MPGe, Wh.
pub const WH_PER_GALLON: f64 = 33_705.0;

#[inline]
fn c_h(c: &StepConstants) -> f64 {
    c.h()
}

/// The highest end speed in `[0, s.v]` the drive train can reach from `v0` (bisection).
fn highest_reachable(ctx: &Ctx<'_>, s: &CycleStep, v0: f64) -> Step {
    let mut best = ctx.evaluate(s, v0, 0.0);
    if best.limit != Limit::None {
        // Not even slowing to a stop within the step is possible under the limits (the battery
        // is empty, say): no traction at all, the vehicle coasts.
        return coast(ctx, s, v0);
    }
    let (mut lo, mut hi) = (0.0, s.v);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        let t = ctx.evaluate(s, v0, mid);
        if t.limit == Limit::None {
            lo = mid;
            best = t;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-9 * s.v.max(1.0) {
            break;
        }
    }
    best
}

/// The step with no tractive force: the end speed at which road load alone balances the
/// deceleration. If road load would stop the vehicle within the step, it ends at rest and the
/// road-load terms are scaled to the kinetic energy actually given up, so the books still close.
#[cold]
fn coast(ctx: &Ctx<'_>, s: &CycleStep, v0: f64) -> Step {
    let at_rest = ctx.evaluate(s, v0, 0.0);
    if at_rest.force > 0.0 {
        let mut t = at_rest;
        let road = t.aero + t.rolling + t.grade;
        let k = if road > 0.0 { -t.inertia / road } else { 0.0 };
        t.aero *= k;
        t.rolling *= k;
        t.grade *= k;
        t.force = 0.0;
        t.wheel = 0.0;
        t.motor_torque = 0.0;
        t.limit = Limit::None;
        ctx.finish(&mut t, s.h);
        return t;
    }
    // F(v) rises with v: bisect for F = 0 from below, keeping F ≤ 0 (no traction).
    let (mut lo, mut hi) = (0.0, v0.max(s.v));
    let mut best = at_rest;
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        let t = ctx.evaluate(s, v0, mid);
        if t.force <= 0.0 {
            lo = mid;
            best = t;
        } else {
            hi = mid;
        }
    }
    best.limit = Limit::None;
    best
}

#[cold]
fn non_finite(step: usize, t: f64, values: &[(&'static str, f64)]) -> Error {
    let (signal, value) = values
        .iter()
        .copied()
        .find(|v| !v.1.is_finite())
        .unwrap_or(("?", f64::NAN));
    Error::NonFinite {
        step,
        time_s: t,
        signal,
        value,
    }
}

#[inline]
fn check(step: usize, t: f64, values: &[(&'static str, f64)]) -> Result<()> {
    if values.iter().map(|v| v.1.abs()).sum::<f64>().is_finite() {
        Ok(())
    } else {
        Err(non_finite(step, t, values))
    }
}
