//! A step along the trace in every lane at once, one value per lane per figure.
//!
//! Each figure is the one of the single run's step, in the same order of operations: the chain
//! of `block::chain::Constants::step`, the limits of `Pack::available_discharge` and
//! `Pack::available_charge`, the current of `Pack::current_for_power`, `Pack::advance` and
//! `Pack::flows` (`RcConstants::flows`). Where lanes would take different branches, each branch is worked out (only
//! where some lane takes it) and each lane keeps its own. The test of the motor's power limit is
//! a superset of the block's (see [`Constants::chain`]). The books are in `books`, the look-ups
//! in `map` (the motor map and the inverter) and `lookup` (the OCV and R0).

use super::v::{Avx, M, V};
use super::{Lane, LANES};
use crate::components::battery::{Limits, StepConstants};
use crate::lane::{Lane as _, Mask as _};
use crate::sim::runner::block::chain::power_slack;

/// The lanes' vehicles, one value per lane per figure.
pub(super) struct Constants {
    pub avx: Avx,
    // The chain.
    aero: V,
    a_n: V,
    b_n_per_mps: V,
    per_cos: V,
    physical: M,
    weight: V,
    inertial_mass_kg: V,
    wheel_radius_m: V,
    gear_ratio: V,
    regen_efficiency: V,
    regen_max: V,
    regen_zero_mps: V,
    regen_full_mps: V,
    traction_arm: V,
    regen_arm: V,
    grip_n: V,
    peak_torque_nm: V,
    /// `P − |P|·10⁻⁹` of the motor's peak and regeneration power: see [`Constants::chain`].
    peak_power_slack_w: V,
    regen_torque_nm: V,
    regen_power_w: V,
    regen_power_slack_w: V,
    /// Whether the regeneration envelope is at least 0 everywhere (its torque and power are).
    regen_envelope_positive: M,
    max_speed_rad_s: V,
    pub aux_w: V,
    /// The packs' limits, and their constants over the step length.
    pub limits: Limits<V>,
    pub pack: StepConstants<V>,
}

impl Constants {
    #[inline(always)]
    pub(super) fn new(avx: Avx, lanes: &[Lane<'_>; LANES], kc: &[StepConstants; LANES]) -> Self {
        let v = |f: &dyn Fn(&Lane<'_>) -> f64| avx.each(|l| f(&lanes[l]));
        Constants {
            avx,
            aero: v(&|x| x.chain.road.aero),
            a_n: v(&|x| x.chain.road.a_n),
            b_n_per_mps: v(&|x| x.chain.road.b_n_per_mps),
            per_cos: v(&|x| x.chain.road.per_cos),
            physical: avx.mask(|l| lanes[l].chain.road.physical),
            weight: v(&|x| x.chain.road.weight),
            inertial_mass_kg: v(&|x| x.chain.inertial_mass_kg),
            wheel_radius_m: v(&|x| x.chain.driveline.wheel_radius_m),
            gear_ratio: v(&|x| x.chain.driveline.gear_ratio),
            regen_efficiency: v(&|x| x.chain.driveline.regen_efficiency),
            regen_max: v(&|x| x.chain.regen.max_fraction),
            regen_zero_mps: v(&|x| x.chain.regen.zero_speed_mps),
            regen_full_mps: v(&|x| x.chain.regen.full_speed_mps),
            traction_arm: v(&|x| x.chain.traction_arm),
            regen_arm: v(&|x| x.chain.regen_arm),
            grip_n: v(&|x| x.chain.grip_n),
            peak_torque_nm: v(&|x| x.chain.peak_torque_nm),
            peak_power_slack_w: v(&|x| x.chain.peak_power_slack_w),
            regen_torque_nm: v(&|x| x.chain.regen_torque_nm),
            regen_power_w: v(&|x| x.chain.regen_power_w),
            regen_power_slack_w: v(&|x| power_slack(x.chain.regen_power_w)),
            regen_envelope_positive: avx.mask(|l| {
                let c = &lanes[l].chain;
                c.regen_torque_nm >= 0.0 && c.regen_power_w >= 0.0
            }),
            max_speed_rad_s: v(&|x| x.chain.max_speed_rad_s),
            aux_w: v(&|x| x.aux_w),
            limits: Limits::of(avx, lanes.map(|l| l.pack)),
            pack: StepConstants::of(avx, kc.each_ref()),
        }
    }
}

/// The torque envelope `min(T_peak, P_peak/|ω|)` up to top speed, nothing beyond (as
/// `map_motor::envelope_torque`).
#[inline(always)]
fn envelope(avx: Avx, peak_torque: V, peak_power: V, max_speed: V, speed: V) -> V {
    let by_power = peak_power / speed.abs().max(avx.splat(1e-9));
    let within = by_power.lt(peak_torque).select(by_power, peak_torque);
    speed.gt(max_speed).select(avx.splat(0.0), within)
}

/// A step's chain in every lane (as `block::chain::Constants::step`).
#[derive(Debug, Clone, Copy)]
pub(super) struct Chain {
    pub aero: V,
    pub rolling: V,
    pub grade: V,
    pub inertia: V,
    pub wheel: V,
    pub motor_speed: V,
    pub torque: V,
    pub friction: V,
    pub driving: M,
    pub regen_limited: M,
    pub bound: M,
}

impl Constants {
    /// The chain of a step at mean speed `vm` and acceleration `accel` on a slope with `sin θ`,
    /// `cos θ`, in every lane.
    ///
    /// Two of the block's figures are found without its divisions, which cost as much as the
    /// rest of the chain (a division takes eight times a multiplication's turn of the divider):
    /// - Whether the motor's envelope binds, as a superset: `traction > (P/ω)·(1 + 10⁻¹²)` is
    ///   tested as `traction·ω > P − |P|·10⁻⁹`, which holds wherever the block's test does
    ///   (the slack is far beyond the roundings), and within 10⁻⁹ of the limit besides. A
    ///   step flagged is taken through `Runner::step`, which gives the bits of a step alone
    ///   whether or not a limit binds; the slack costs a handful of steps in a million.
    /// - The regeneration torque where it is the motor's share of the force, as
    ///   `max(ask, −cap) = ask` wherever `−ask ≤ cap` can be shown without dividing; the
    ///   envelope's cap is worked out only where it may bind.
    ///
    /// What only braking lanes use (the regeneration fraction's ramp, the friction brake's
    /// share) is worked out only where a lane brakes.
    #[inline(always)]
    pub(super) fn chain(&self, vm: f64, accel: f64, sin: f64, cos: f64) -> Chain {
        let zero = self.avx.splat(0.0);
        let v = self.avx.splat(vm);
        let moving = v.gt(zero);
        let coastdown = self.a_n + self.b_n_per_mps * vm;
        let physical = self.per_cos * cos;
        let aero = moving.select(self.aero * vm * vm, zero);
        let rolling = moving.select(self.physical.select(physical, coastdown), zero);
        let grade = moving.select(self.weight * sin, zero);
        let inertia = self.inertial_mass_kg * accel;
        let force = inertia + aero + rolling + grade;
        let wheel = force * vm;
        let w = vm / self.wheel_radius_m * self.gear_ratio;
        let driving = force.ge(zero);
        let traction = force * self.traction_arm;
        // `envelope_torque`'s speed floor.
        let floor = w.abs().max(self.avx.splat(1e-9));
        let binds = w.gt(self.max_speed_rad_s)
            | traction.gt(self.peak_torque_nm * (1.0 + 1e-12))
            | (traction * floor).gt(self.peak_power_slack_w)
            | force.gt(self.grip_n * cos);
        let mut chain = Chain {
            aero,
            rolling,
            grade,
            inertia,
            wheel,
            motor_speed: w,
            torque: traction,
            friction: zero,
            driving,
            regen_limited: self.avx.mask(|_| false),
            bound: driving & binds,
        };
        if driving.all() {
            return chain;
        }
        // The regeneration fraction of `RegenBlend::fraction`: nothing at or below its zero
        // speed, all of it at or above its full speed, a ramp between.
        let (low, high) = (v.le(self.regen_zero_mps), v.ge(self.regen_full_mps));
        let ramp = if (!(low | high) & !driving).any() {
            self.regen_max * (v - self.regen_zero_mps) / (self.regen_full_mps - self.regen_zero_mps)
        } else {
            // No braking lane is on the ramp.
            zero
        };
        let fraction = low.select(zero, high.select(self.regen_max, ramp));
        let ask = fraction * force * self.regen_arm;
        // `max(ask, −cap)` is `ask` where `ask ≥ 0` (the cap being at least 0), or where `−ask`
        // lies within the envelope's torque and, with slack as above, its power.
        let less = -ask;
        let within = (ask.ge(zero) & self.regen_envelope_positive)
            | (w.le(self.max_speed_rad_s)
                & less.le(self.regen_torque_nm)
                & (less * floor).le(self.regen_power_slack_w));
        let regen = if (within | driving).all() {
            ask
        } else {
            let cap = envelope(
                self.avx,
                self.regen_torque_nm,
                self.regen_power_w,
                self.max_speed_rad_s,
                w,
            );
            chain.regen_limited = !driving & ask.lt(-cap);
            ask.max(-cap)
        };
        chain.torque = driving.select(traction, regen);
        chain.friction = driving.select(zero, wheel - regen * w / self.regen_efficiency);
        chain
    }
}
