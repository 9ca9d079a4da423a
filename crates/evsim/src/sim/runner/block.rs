//! The backward run's fast path while the vehicle follows the trace: blocks of steps in three
//! passes, the same run as [`Runner::step`] would give, to the bit.
//!
//! - Pass 1 runs each step's chain from the wheels to the inverter with the battery's limits
//!   open. Along the trace each step starts at the trace's own speed, so no step of it depends
//!   on another, and its kinematics come ready from the prepared cycle. It stops at the first
//!   step at which the motor's envelope or the tyres' grip binds.
//! - Pass 2 runs the battery's recurrence and checks each step's demand against the battery's
//!   limits, up to the first step at which one binds.
//! - Pass 3 books the steps taken (the ledger, the summary's sums and statistics), then records
//!   the history a column at a time.
//!
//! The chain and the books repeat what `Ctx::evaluate` and `Runner::book` do, specialised to a
//! step along the trace: sharing them cost 7.5 % more instructions (15 % with a history; see
//! `docs/performance.md`). `sim::follow_tests` holds the two paths to the same run, to the bit.
//!
//! Everything the passes add up is held in locals and written back once per block, and so is
//! the battery's state. A block whose sums come out non-finite is dropped whole, and its steps go
//! one at a time through [`Runner::step`], whose check names the step and the signal.

use super::Runner;
use crate::components::battery::{PackFlows, PackState};
use crate::quadrant::quadrant;
use crate::sim::prepared::{CycleStep, TraceKinematics};
use crate::vehicle::{Motor, G};

/// Steps per block: enough to amortise the block's set-up, few enough that the plan stays in the
/// first-level cache.
const BLOCK: usize = 32;

/// What pass 1 works out for one step.
#[derive(Debug, Clone, Copy, Default)]
struct Planned {
    /// Power asked of the battery's terminals (auxiliaries included), W.
    terminal: f64,
    /// Inverter DC-side power, W.
    dc: f64,
    /// Whether the step drives (tractive force ≥ 0) rather than brakes.
    driving: bool,
    /// Whether the motor's regeneration envelope bound.
    regen_limited: bool,
    // The step's terms of the ledger, J (distance in m), as `Runner::book` forms them.
    aero_j: f64,
    rolling_j: f64,
    grade_j: f64,
    kinetic_j: f64,
    driveline_j: f64,
    motor_j: f64,
    inverter_j: f64,
    aux_j: f64,
    friction_j: f64,
    wheel_j: f64,
    distance_m: f64,
    // For the history only.
    force: f64,
    wheel: f64,
    motor_speed: f64,
    torque: f64,
    eta: f64,
    electrical: f64,
    friction: f64,
}

impl Runner<'_> {
    /// Follows the trace over `steps` (numbered from `first + 1` of `total`) for as long as the
    /// drive train delivers it, in one block of at most [`BLOCK`] steps. Returns how many steps
    /// it took, and whether it stopped before a step that [`Runner::step`] must take: one at
    /// which a limit binds (the motor's, the tyres', the battery's or the auxiliaries'), the
    /// first after a step that fell short of the trace, or one of a block whose figures came out
    /// non-finite.
    pub(in crate::sim) fn follow(
        &mut self,
        steps: &[CycleStep],
        trace: &[TraceKinematics],
        first: usize,
        total: usize,
    ) -> crate::Result<(usize, bool)> {
        let veh = self.veh;
        // The DC machine's magnetic energy links each step to the last one's current; and a step
        // that does not start at the trace's speed has kinematics of its own.
        let Motor::Map(motor) = &veh.motor else {
            return Ok((0, true));
        };
        // Totals already non-finite would make every block fall back.
        if steps.first().is_some_and(|s| s.v_start != self.v)
            || !self.totals.is_finite()
            || !self.state.soc.is_finite()
        {
            return Ok((0, true));
        }
        let n = steps.len().min(trace.len()).min(BLOCK);
        let mut plan = [Planned::default(); BLOCK];

        // Pass 1: the drive chain, as `Ctx::evaluate` runs it with the battery's limits open.
        let ctx = &self.ctx;
        let d = &veh.driveline;
        let mut hint = ctx.map_hint.get();
        let mut m = 0;
        for ((s, k), p) in steps.iter().zip(trace).zip(plan.iter_mut()).take(n) {
            let (h, vm) = (s.h, k.v_mean);
            let f = if vm > 0.0 {
                veh.road_load.forces(veh.mass_kg, vm, s.sin, s.cos)
            } else {
                crate::vehicle::Forces {
                    aero: 0.0,
                    rolling: 0.0,
                    grade: 0.0,
                }
            };
            let inertia = veh.inertial_mass_kg * k.accel;
            let force = inertia + f.aero + f.rolling + f.grade;
            let wheel = force * vm;
            let w = d.motor_speed(vm);
            let (torque, friction) = if force >= 0.0 {
                let torque = force * ctx.traction_arm;
                if w > motor.max_speed_rad_s
                    || torque > motor.max_torque(w) * (1.0 + 1e-12)
                    || force > veh.grip * veh.mass_kg * G * s.cos
                {
                    break;
                }
                (torque, 0.0)
            } else {
                let ask = veh.regen.fraction(vm) * force * ctx.regen_arm;
                let cap = motor.max_regen_torque(w);
                p.regen_limited = ask < -cap;
                let torque = ask.max(-cap);
                (torque, wheel - torque * w / d.regen_efficiency)
            };
            let shaft = torque * w;
            let (electrical, eta) = motor.electrical_power_hinted(w, torque, &mut hint);
            let dc = ctx.dc_side(electrical);
            // With the limits open the auxiliaries are served in full.
            let aux = veh.aux_power_w;
            let vh = vm * h;
            p.terminal = dc + aux;
            p.dc = dc;
            p.driving = force >= 0.0;
            p.aero_j = f.aero * vh;
            p.rolling_j = f.rolling * vh;
            p.grade_j = f.grade * vh;
            p.kinetic_j = inertia * vh;
            p.driveline_j = (shaft - (wheel - friction)) * h;
            p.motor_j = (electrical - shaft) * h;
            p.inverter_j = (dc - electrical) * h;
            p.aux_j = aux * h;
            p.friction_j = friction * h;
            p.wheel_j = wheel * h;
            p.distance_m = vh;
            p.force = force;
            p.wheel = wheel;
            p.motor_speed = w;
            p.torque = torque;
            p.eta = eta;
            p.electrical = electrical;
            p.friction = friction;
            m += 1;
        }
        ctx.map_hint.set(hint);

        // Pass 2: the battery, in a local state.
        let pack = &veh.battery;
        let aux_power = veh.aux_power_w;
        let mut state: PackState = self.state;
        let mut t = self.totals;
        let mut taken = m;
        let mut flows = [(PackFlows::default(), 0.0); BLOCK];
        for (j, ((s, p), out)) in steps
            .iter()
            .zip(&plan)
            .zip(flows.iter_mut())
            .take(m)
            .enumerate()
        {
            if self.constants.h() != s.h {
                self.constants = pack.constants(s.h);
            }
            let kc = &self.constants;
            let circuit = pack.circuit(&mut state, kc);
            let dis = pack.available_discharge(state.soc, &circuit);
            // What `Ctx::evaluate` checks with the limits in place: the auxiliaries served in
            // full, traction within the discharge limit, regeneration within the charge limit.
            let within = dis - p.dc >= aux_power
                && if p.driving {
                    p.dc <= (dis - aux_power).max(0.0)
                } else {
                    p.terminal >= pack.available_charge(state.soc, &circuit)
                };
            if !within {
                taken = j;
                break;
            }
            let f = pack.step(&mut state, kc, &circuit, p.terminal);
            *out = (f, state.soc);
        }

        // Pass 3: the books of the steps taken, the drive train's and the battery's apart (each
        // loop's sums then fit in registers).
        for p in plan.iter().take(taken) {
            t.limits.regen_motor += usize::from(p.regen_limited);
            t.acc.aero_j += p.aero_j;
            t.acc.rolling_j += p.rolling_j;
            t.acc.grade_j += p.grade_j;
            t.acc.kinetic_j += p.kinetic_j;
            t.acc.driveline_j += p.driveline_j;
            t.acc.motor_j += p.motor_j;
            t.acc.inverter_j += p.inverter_j;
            t.acc.aux_j += p.aux_j;
            t.acc.friction_brake_j -= p.friction_j;
            if p.wheel_j >= 0.0 {
                t.wheel_pos += p.wheel_j
            } else {
                t.wheel_neg += p.wheel_j
            }
            t.distance += p.distance_m;
        }
        for (s, (flows, _)) in steps.iter().zip(&flows).take(taken) {
            t.acc.battery_r0_j += flows.r0_loss_j;
            t.acc.battery_rc_j += flows.rc_loss_j;
            t.acc.battery_rc_stored_j += flows.rc_stored_j;
            if flows.chemical_j >= 0.0 {
                t.acc.battery_chemical_out_j += flows.chemical_j
            } else {
                t.acc.battery_chemical_in_j += flows.chemical_j
            }
            if flows.power_w >= 0.0 {
                t.terminal_out += flows.power_w * s.h
            } else {
                t.regen += flows.power_w * s.h
            }
            if flows.current_a > t.i_range[0] {
                t.i_range[0] = flows.current_a;
            }
            if flows.current_a < t.i_range[1] {
                t.i_range[1] = flows.current_a;
            }
            if flows.terminal_v > t.v_range[0] {
                t.v_range[0] = flows.terminal_v;
            }
            if flows.terminal_v < t.v_range[1] {
                t.v_range[1] = flows.terminal_v;
            }
        }
        if !t.is_finite() || !state.soc.is_finite() {
            // `Runner::step` finds and names the first step at fault, one step at a time.
            return Ok((0, true));
        }
        if let Some(hist) = &mut self.history {
            // The steps recorded: every `save`-th, counting on from the last block, and the
            // cycle's last. Then each column at once (one reservation, one tight loop each).
            let mut pick = [0usize; BLOCK];
            let mut picked = 0;
            for j in 0..taken {
                self.until_save -= 1;
                if self.until_save == 0 || first + j + 1 == total {
                    self.until_save = self.save;
                    pick[picked] = j;
                    picked += 1;
                }
            }
            let pick = &pick[..picked];
            // Cut to the steps taken, so that indexing them needs no check.
            let (steps, plan, flows) = (&steps[..taken], &plan[..taken], &flows[..taken]);
            // Every step, or the ones picked; each column in one loop.
            macro_rules! record {
                ($($column:ident: |$j:ident| $value:expr;)*) => {
                    if picked == taken {
                        $(hist.$column.extend((0..taken).map(|$j| $value));)*
                    } else {
                        $(hist.$column.extend(pick.iter().map(|&$j| $value));)*
                    }
                };
            }
            record! {
                time_s: |j| steps[j].t;
                target_speed_kmh: |j| steps[j].v * 3.6;
                speed_kmh: |j| steps[j].v * 3.6;
                trace_shortfall_kmh: |_j| 0.0;
                grade_pct: |j| steps[j].grade * 100.0;
                tractive_force_n: |j| plan[j].force;
                wheel_power_w: |j| plan[j].wheel;
                motor_speed_rpm: |j| plan[j].motor_speed * 30.0 / std::f64::consts::PI;
                motor_torque_nm: |j| plan[j].torque;
                motor_efficiency: |j| plan[j].eta;
                quadrant: |j| f64::from(quadrant(plan[j].motor_speed, plan[j].torque));
                motor_power_w: |j| plan[j].electrical;
                inverter_power_w: |j| plan[j].dc;
                battery_power_w: |j| flows[j].0.power_w;
                battery_current_a: |j| flows[j].0.current_a;
                battery_voltage_v: |j| flows[j].0.terminal_v;
                soc: |j| flows[j].1;
                friction_brake_power_w: |j| -plan[j].friction;
            }
        }

        t.steps += taken;
        self.state = state;
        self.totals = t;
        if taken > 0 {
            self.v = steps[taken - 1].v;
            self.ctx.dc_current_prev = 0.0;
        }
        Ok((taken, taken < n))
    }
}
