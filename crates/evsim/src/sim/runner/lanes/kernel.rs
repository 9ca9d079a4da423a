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
use crate::components::battery::StepConstants;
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
    // The pack's limits.
    soc_min: V,
    soc_max: V,
    max_discharge_current_a: V,
    max_charge_current_a: V,
    max_discharge_power_w: V,
    max_charge_power_w: V,
    min_voltage_v: V,
    max_voltage_v: V,
    voltage_capped: M,
    // The pack over one step length.
    pub h: V,
    h_over_q: V,
    q_over_h: V,
    decay: [V; 2],
    phi: [V; 2],
    r_rc: V,
    phi_decay: [V; 2],
    g_rc: V,
    rc_resistance_ohm: [V; 2],
    rc_capacitance_f: [V; 2],
}

impl Constants {
    #[inline(always)]
    pub(super) fn new(avx: Avx, lanes: &[Lane<'_>; LANES], kc: &[StepConstants; LANES]) -> Self {
        let v = |f: &dyn Fn(&Lane<'_>) -> f64| avx.each(|l| f(&lanes[l]));
        let k = |f: &dyn Fn(&StepConstants) -> f64| avx.each(|l| f(&kc[l]));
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
            soc_min: v(&|x| x.pack.soc_min),
            soc_max: v(&|x| x.pack.soc_max),
            max_discharge_current_a: v(&|x| x.pack.max_discharge_current_a),
            max_charge_current_a: v(&|x| x.pack.max_charge_current_a),
            max_discharge_power_w: v(&|x| x.pack.max_discharge_power_w),
            max_charge_power_w: v(&|x| x.pack.max_charge_power_w),
            min_voltage_v: v(&|x| x.pack.min_voltage_v),
            max_voltage_v: v(&|x| x.pack.max_voltage_v),
            voltage_capped: avx.mask(|l| lanes[l].pack.max_voltage_v.is_finite()),
            h: k(&|c| c.h),
            h_over_q: k(&|c| c.h_over_q),
            q_over_h: k(&|c| c.q_over_h),
            decay: [k(&|c| c.decay[0]), k(&|c| c.decay[1])],
            phi: [k(&|c| c.phi[0]), k(&|c| c.phi[1])],
            r_rc: k(&|c| c.r_rc),
            phi_decay: [k(&|c| c.phi_decay[0]), k(&|c| c.phi_decay[1])],
            g_rc: k(&|c| c.g_rc),
            rc_resistance_ohm: [
                v(&|x| x.pack.rc[0].resistance_ohm),
                v(&|x| x.pack.rc[1].resistance_ohm),
            ],
            rc_capacitance_f: [
                v(&|x| x.pack.rc[0].capacitance_f),
                v(&|x| x.pack.rc[1].capacitance_f),
            ],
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

    /// Whether each lane's demand lies beyond its battery's limits over the step (as the block
    /// checks it): `e`, `r` are the circuit's (`inv_r` is `1/r`), `dc` the inverter's DC-side
    /// power. The charge limit is worked out only where some lane brakes.
    #[inline(always)]
    pub(super) fn beyond(&self, soc: V, e: V, r: V, inv_r: V, dc: V, driving: M) -> M {
        let zero = self.avx.splat(0.0);
        // `Pack::available_discharge`.
        let i = self
            .max_discharge_current_a
            .lesser((e - self.min_voltage_v) * inv_r);
        let i = i.lesser(0.5 * e * inv_r);
        let i = i.lesser((soc - self.soc_min) * self.q_over_h);
        let p = ((e - i * r) * i)
            .lesser(self.max_discharge_power_w)
            .greater(zero);
        let empty = soc.le(self.soc_min) | e.le(self.min_voltage_v);
        let dis = empty.select(zero, p);
        let aux = self.aux_w;
        let served = (dis - dc).ge(aux);
        let traction = dc.le((dis - aux).max(zero));
        if driving.all() {
            return !(served & traction);
        }
        // `Pack::available_charge`.
        let i = (-self.max_charge_current_a).greater(-(self.soc_max - soc) * self.q_over_h);
        let by_voltage = (e - self.max_voltage_v) / r;
        let i = self.voltage_capped.select(i.greater(by_voltage), i);
        let p = ((e - i * r) * i)
            .greater(-self.max_charge_power_w)
            .lesser(zero);
        let full = soc.ge(self.soc_max) | e.ge(self.max_voltage_v);
        let charge_w = full.select(zero, p);
        let charge = (dc + aux).ge(charge_w);
        let within = served & ((driving & traction) | (!driving & charge));
        !within
    }

    /// The current for terminal power `p` through `V = e − i·r` (as `Pack::advance` takes it from
    /// `Pack::current_and_root`), and the square root of the discriminant (0 where it is
    /// negative, for the carried source voltage); `half_inv_r` is `0.5/r`. Each root is worked
    /// out only where some lane takes it.
    #[inline(always)]
    pub(super) fn current(&self, e: V, r: V, half_inv_r: V, p: V) -> (V, V) {
        let four_rp = 4.0 * r * p;
        let d = e * e - four_rp;
        let zero = self.avx.splat(0.0);
        let none = d.lt(zero) | e.le(zero);
        let root = d.sqrt();
        let big = four_rp.abs().ge(1e-3 * e * e);
        let large = (e - root) * half_inv_r;
        let i = if big.all() {
            large
        } else {
            big.select(large, 2.0 * p / (e + root))
        };
        if none.any() {
            (none.select(0.5 * e / r, i), none.select(zero, root))
        } else {
            (i, root)
        }
    }

    /// The `G` of a piece of the OCV with slope `slope` (as `Pack::piece`).
    #[inline(always)]
    pub(super) fn piece_g(&self, slope: V) -> V {
        slope * self.h_over_q + self.g_rc
    }

    /// The next step's source voltage from this step's (as `Pack::carry`): its OCV, RC
    /// voltages, its piece's `G`, `e`, `0.5/r` and root.
    #[inline(always)]
    pub(super) fn carry<const A: usize>(
        &self,
        ocv: V,
        v0: &[V; 2],
        piece_g: V,
        e: V,
        half_inv_r: V,
        root: V,
    ) -> V {
        let mut q = ocv;
        for (v, phi_decay) in v0.iter().zip(&self.phi_decay).take(A) {
            q = q - *v * *phi_decay;
        }
        let g = piece_g * half_inv_r;
        (q - g * e) + g * root
    }

    /// The circuit's effective source voltage and resistance from the OCV, R0 and the first `A`
    /// RC voltages (as `Pack::circuit_of`).
    #[inline(always)]
    pub(super) fn circuit<const A: usize>(&self, ocv: V, r0: V, v_rc: &[V; 2]) -> (V, V) {
        let mut e = ocv;
        for (v, phi) in v_rc.iter().zip(&self.phi).take(A) {
            e = e - *v * *phi;
        }
        (e, self.resistance(r0))
    }

    /// The circuit's effective resistance with R0 `r0`.
    #[inline(always)]
    pub(super) fn resistance(&self, r0: V) -> V {
        r0 + self.r_rc
    }

    /// Moves the first `A` RC voltages and the SOC over the step under current `i` (as
    /// `Pack::advance`).
    #[inline(always)]
    pub(super) fn advance<const A: usize>(&self, soc: &mut V, v_rc: &mut [V; 2], i: V) {
        for (j, v) in v_rc.iter_mut().enumerate().take(A) {
            let ir = i * self.rc_resistance_ohm[j];
            *v = ir + (*v - ir) * self.decay[j];
        }
        *soc = *soc - i * self.h_over_q;
    }
}

/// The flows of a step in every lane (as `Pack::flows`).
#[derive(Debug, Clone, Copy)]
pub(super) struct Flows {
    pub terminal_v: V,
    pub power_w: V,
    pub chemical_j: V,
    pub r0_loss_j: V,
    pub rc_loss_j: V,
    pub rc_stored_j: V,
}

impl Constants {
    /// What the lanes' flows take of these constants.
    #[inline(always)]
    pub(super) fn rc(&self) -> RcConstants {
        RcConstants {
            h: self.h,
            phi: self.phi,
            resistance_ohm: self.rc_resistance_ohm,
            capacitance_f: self.rc_capacitance_f,
        }
    }
}

/// What `Pack::flows` takes of the pack and the step length, one value per lane: the step
/// length, s, and each RC pair's `φ`, resistance, Ω, and capacitance, F.
#[derive(Debug, Clone, Copy)]
pub(super) struct RcConstants {
    pub h: V,
    pub phi: [V; 2],
    pub resistance_ohm: [V; 2],
    pub capacitance_f: [V; 2],
}

impl RcConstants {
    /// What current `i` through the circuit (`ocv`, `e`, `r`, `r0`) gives over the step, the
    /// first `A` RC voltages going from `v0` to `v1` (as `Pack::flows`).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn flows<const A: usize>(
        &self,
        ocv: V,
        e: V,
        r: V,
        r0: V,
        i: V,
        v0: &[V; 2],
        v1: &[V; 2],
    ) -> Flows {
        let h = self.h;
        let mut rc_total = i.avx().splat(0.0);
        let mut stored = rc_total;
        for j in 0..A.min(2) {
            let ir = i * self.resistance_ohm[j];
            let mean = ir * (1.0 - self.phi[j]) + v0[j] * self.phi[j];
            rc_total = rc_total + i * mean * h;
            stored = stored + 0.5 * self.capacitance_f[j] * (v1[j] * v1[j] - v0[j] * v0[j]);
        }
        let terminal_v = e - i * r;
        Flows {
            terminal_v,
            power_w: terminal_v * i,
            chemical_j: ocv * i * h,
            r0_loss_j: i * i * r0 * h,
            rc_loss_j: rc_total - stored,
            rc_stored_j: stored,
        }
    }
}
