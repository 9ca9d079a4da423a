//! Pass 1 of a block: each step's drive chain from the wheels to the inverter with the battery's
//! limits open, a column per figure, as `Ctx::evaluate` works it out for a step along the trace.
//!
//! Along the trace each step starts at the trace's own speed, so no step depends on another.
//! The forces, speeds, torques and limits of every step come first, in one loop free of
//! branches (both the driving and the braking torque are worked out and one is kept), which the
//! compiler runs several steps to an instruction; then the motor map and the inverter, up to the
//! first step at which the motor's envelope or the tyres' grip binds: in vector lanes, a step a
//! lane (`lanes::map_columns`), where the CPU has them, the map's axes are even and the inverter
//! has one efficiency, else a step at a time.

use super::super::lanes::{map_columns, MapColumns, Width};
use super::{first_where, BLOCK};
use crate::components::map_motor::{envelope_torque, MapMotor};
use crate::sim::backward::{Ctx, Inverter};
use crate::sim::prepared::Trace;
use crate::vehicle::{Driveline, RegenBlend, RoadCoefficients, Vehicle, G};

/// The drive chain over a block of steps.
#[derive(Debug, Clone)]
pub(in crate::sim::runner) struct ChainColumns {
    /// Step length, s, and mean speed, m/s.
    pub h: [f64; BLOCK],
    pub v_mean: [f64; BLOCK],
    /// Road-load forces and the inertial force, N.
    pub aero: [f64; BLOCK],
    pub rolling: [f64; BLOCK],
    pub grade: [f64; BLOCK],
    pub inertia: [f64; BLOCK],
    /// Tractive force, N, and wheel power, W.
    pub force: [f64; BLOCK],
    pub wheel: [f64; BLOCK],
    /// Motor speed, rad/s, and torque, N·m.
    pub motor_speed: [f64; BLOCK],
    pub torque: [f64; BLOCK],
    /// Friction-brake power at the wheels, W (≤ 0).
    pub friction: [f64; BLOCK],
    /// Motor efficiency, its electrical power and the inverter's DC-side power, W.
    pub eta: [f64; BLOCK],
    pub electrical: [f64; BLOCK],
    pub dc: [f64; BLOCK],
    /// Whether the step drives (tractive force ≥ 0) rather than brakes.
    pub driving: [bool; BLOCK],
    /// Whether the motor's regeneration envelope bound.
    pub regen_limited: [bool; BLOCK],
    /// Whether the motor's envelope or the tyres' grip binds while driving.
    bound: [bool; BLOCK],
}

impl Default for ChainColumns {
    fn default() -> Self {
        let zero = [0.0; BLOCK];
        Self {
            h: zero,
            v_mean: zero,
            aero: zero,
            rolling: zero,
            grade: zero,
            inertia: zero,
            force: zero,
            wheel: zero,
            motor_speed: zero,
            torque: zero,
            friction: zero,
            eta: zero,
            electrical: zero,
            dc: zero,
            driving: [false; BLOCK],
            regen_limited: [false; BLOCK],
            bound: [false; BLOCK],
        }
    }
}

/// What a step's chain along the trace needs of the vehicle, held by value so that a loop over
/// steps loads nothing through a reference that might alias a column.
#[derive(Debug, Clone, Copy)]
pub(in crate::sim::runner) struct Constants {
    pub(in crate::sim::runner) road: RoadCoefficients,
    pub(in crate::sim::runner) inertial_mass_kg: f64,
    pub(in crate::sim::runner) driveline: Driveline,
    pub(in crate::sim::runner) regen: RegenBlend,
    pub(in crate::sim::runner) traction_arm: f64,
    pub(in crate::sim::runner) regen_arm: f64,
    /// The grip force on the level, N.
    pub(in crate::sim::runner) grip_n: f64,
    /// The motor's peak torque, N·m.
    pub(in crate::sim::runner) peak_torque_nm: f64,
    /// `P − |P|·10⁻⁹` of its peak power, W: see [`Constants::step`].
    pub(in crate::sim::runner) peak_power_slack_w: f64,
    /// Its regeneration envelope (peak torque and power) and its top speed.
    pub(in crate::sim::runner) regen_torque_nm: f64,
    pub(in crate::sim::runner) regen_power_w: f64,
    pub(in crate::sim::runner) max_speed_rad_s: f64,
}

/// A power limit less a margin far beyond the roundings of `P/ω` against `T`: `P − |P|·10⁻⁹`.
pub(in crate::sim::runner) fn power_slack(power_w: f64) -> f64 {
    power_w - power_w.abs() * 1e-9
}

/// A step's chain along the trace with the battery's limits open, up to the motor's shaft.
#[derive(Debug, Clone, Copy)]
struct ChainStep {
    aero: f64,
    rolling: f64,
    grade: f64,
    inertia: f64,
    force: f64,
    wheel: f64,
    motor_speed: f64,
    torque: f64,
    friction: f64,
    driving: bool,
    regen_limited: bool,
    /// Whether the motor's envelope or the tyres' grip binds while driving.
    bound: bool,
}

impl Constants {
    #[inline(always)]
    pub(in crate::sim::runner) fn new(veh: &Vehicle, ctx: &Ctx<'_>, motor: &MapMotor) -> Self {
        Constants {
            road: veh.road_load.coefficients(veh.mass_kg),
            inertial_mass_kg: veh.inertial_mass_kg,
            driveline: veh.driveline,
            regen: veh.regen,
            traction_arm: ctx.traction_arm,
            regen_arm: ctx.regen_arm,
            grip_n: veh.grip * veh.mass_kg * G,
            peak_torque_nm: motor.peak_torque_nm,
            peak_power_slack_w: power_slack(motor.peak_power_w),
            regen_torque_nm: motor.regen_torque_nm,
            regen_power_w: motor.regen_power_w,
            max_speed_rad_s: motor.max_speed_rad_s,
        }
    }

    /// The step at mean speed `vm` and acceleration `accel` on a slope with `sin θ`, `cos θ`, as
    /// `Ctx::evaluate` works it out along the trace. Free of branches: both the driving and the
    /// braking torque are worked out and one is kept.
    ///
    /// Whether the motor's envelope binds is tested without its division, as the sweep's lanes
    /// test it: `traction > (P/ω)·(1 + 10⁻¹²)` as `traction·ω > P − |P|·10⁻⁹`, which holds
    /// wherever the first does (the slack is far beyond the roundings) and within 10⁻⁹ of the
    /// limit besides. A step flagged goes through `Runner::step`, which gives it its bits whether
    /// or not the limit binds.
    #[inline(always)]
    fn step(&self, vm: f64, accel: f64, sin: f64, cos: f64) -> ChainStep {
        let k = self;
        // Standing still over the whole step, the brakes hold the vehicle: no force.
        let f = k.road.forces(vm, sin, cos);
        let (aero, rolling, grade) = if vm > 0.0 {
            (f.aero, f.rolling, f.grade)
        } else {
            (0.0, 0.0, 0.0)
        };
        let inertia = k.inertial_mass_kg * accel;
        let force = inertia + aero + rolling + grade;
        let wheel = force * vm;
        let w = k.driveline.motor_speed(vm);
        let driving = force >= 0.0;
        // Driving: the torque the force needs, and whether the motor or the tyres can give it.
        let traction = force * k.traction_arm;
        // `envelope_torque`'s speed floor.
        let floor = w.abs().max(1e-9);
        let binds = (w > k.max_speed_rad_s)
            | (traction > k.peak_torque_nm * (1.0 + 1e-12))
            | (traction * floor > k.peak_power_slack_w)
            | (force > k.grip_n * cos);
        // Braking: the motor's share of the force, within its regeneration envelope.
        let ask = k.regen.fraction(vm) * force * k.regen_arm;
        let cap = envelope_torque(k.regen_torque_nm, k.regen_power_w, k.max_speed_rad_s, w);
        let regen = ask.max(-cap);
        ChainStep {
            aero,
            rolling,
            grade,
            inertia,
            force,
            wheel,
            motor_speed: w,
            torque: if driving { traction } else { regen },
            friction: if driving {
                0.0
            } else {
                wheel - regen * w / k.driveline.regen_efficiency
            },
            driving,
            regen_limited: !driving & (ask < -cap),
            bound: driving & binds,
        }
    }
}

impl ChainColumns {
    /// Works out steps `first..first + n` of `trace` (`n` at most [`BLOCK`]), the motor map and
    /// the inverter `width`'s lanes at a time where they can be. Returns how many of them the
    /// drive train delivers before the first at which the motor's envelope or the tyres' grip
    /// binds; the columns hold those.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn run(
        &mut self,
        veh: &Vehicle,
        ctx: &Ctx<'_>,
        motor: &MapMotor,
        trace: &Trace,
        first: usize,
        n: usize,
        width: Width,
    ) -> usize {
        let k = Constants::new(veh, ctx, motor);
        let end = (first + n.min(BLOCK)).min(trace.len());
        let r = first.min(end)..end;
        let n = self.forces(
            k,
            &trace.h[r.clone()],
            &trace.v_mean[r.clone()],
            &trace.accel[r.clone()],
            &trace.sin[r.clone()],
            &trace.cos[r],
        );
        let n = n.min(BLOCK);
        let out = MapColumns {
            eta: &mut self.eta,
            electrical: &mut self.electrical,
            dc: &mut self.dc,
        };
        let (speed, torque) = (&self.motor_speed, &self.torque);
        if !map_columns(width, motor, ctx.inverter(), speed, torque, n, out) {
            let mut hint = ctx.map_hint.get();
            self.electrical_in(motor, ctx.inverter(), n, &mut hint);
            ctx.map_hint.set(hint);
        }
        n
    }

    /// The motor map and the inverter over the first `n` steps, a step at a time. (`motor` and
    /// `inverter` come as arguments apart from `self`, so that the loop keeps their fields in
    /// registers.)
    #[inline(always)]
    fn electrical_in(
        &mut self,
        motor: &MapMotor,
        inverter: Inverter<'_>,
        n: usize,
        hint: &mut [usize; 2],
    ) {
        for j in 0..n.min(BLOCK) {
            let (electrical, eta) =
                motor.electrical_power_hinted(self.motor_speed[j], self.torque[j], hint);
            let dc = inverter.dc_side(electrical);
            self.eta[j] = eta;
            self.electrical[j] = electrical;
            self.dc[j] = dc;
        }
    }

    /// The forces, speeds, torques and limits of the steps given by their columns (of one
    /// length, at most [`BLOCK`]); returns the number before the first at which a limit binds.
    /// The columns come as arguments of their own, which tells the compiler that they overlap
    /// none of `self`'s.
    #[inline(always)]
    fn forces(
        &mut self,
        k: Constants,
        h: &[f64],
        v_mean: &[f64],
        accel: &[f64],
        sin: &[f64],
        cos: &[f64],
    ) -> usize {
        let n = h.len().min(BLOCK);
        let (v_mean, accel, sin, cos) = (&v_mean[..n], &accel[..n], &sin[..n], &cos[..n]);
        self.h[..n].copy_from_slice(&h[..n]);
        self.v_mean[..n].copy_from_slice(v_mean);
        for j in 0..n {
            let s = k.step(v_mean[j], accel[j], sin[j], cos[j]);
            self.aero[j] = s.aero;
            self.rolling[j] = s.rolling;
            self.grade[j] = s.grade;
            self.inertia[j] = s.inertia;
            self.force[j] = s.force;
            self.wheel[j] = s.wheel;
            self.motor_speed[j] = s.motor_speed;
            self.torque[j] = s.torque;
            self.friction[j] = s.friction;
            self.driving[j] = s.driving;
            self.regen_limited[j] = s.regen_limited;
            self.bound[j] = s.bound;
        }
        first_where(&self.bound[..n], |b| b)
    }
}
