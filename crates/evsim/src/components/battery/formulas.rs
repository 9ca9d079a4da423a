//! The pack's formulas over a step, written once over a [`Lane`] type: the circuit, the limits,
//! the current, the state at the step's end, the carried source voltage and the flows. `Pack`'s
//! own methods call them with `f64`; a block's books with four of its steps in one vector.

use super::{Pack, PackFlows, StepConstants};
use crate::lane::{Lane, Mask, Wide};

/// The pack's limits (see [`Pack`]'s fields of the same names), a value per lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Limits<L: Lane> {
    pub soc_min: L,
    pub soc_max: L,
    pub max_discharge_current_a: L,
    pub max_charge_current_a: L,
    pub max_discharge_power_w: L,
    pub max_charge_power_w: L,
    pub min_voltage_v: L,
    pub max_voltage_v: L,
    /// Whether the highest voltage is finite, and so limits the charge current.
    pub voltage_capped: L::Mask,
}

impl<L: Lane> Limits<L> {
    /// Lane `l`'s limits from `packs[l]`.
    #[inline(always)]
    pub(crate) fn of<const N: usize>(p: L::Proof, packs: [&Pack; N]) -> Self
    where
        L: Wide<N>,
    {
        macro_rules! each {
            ($($field:ident),*) => {
                Limits {
                    $($field: L::each(p, |l| packs[l].$field),)*
                    voltage_capped: L::mask_each(p, |l| packs[l].max_voltage_v.is_finite()),
                }
            };
        }
        each!(
            soc_min,
            soc_max,
            max_discharge_current_a,
            max_charge_current_a,
            max_discharge_power_w,
            max_charge_power_w,
            min_voltage_v,
            max_voltage_v
        )
    }

    /// The largest terminal power the pack can deliver over the step (W, ≥ 0) from state of
    /// charge `soc` through the circuit `V = e − i·r` (`inv_r` is `1/r`), for steps of capacity
    /// over length `q_over_h` (A): within its current, power, voltage and SOC limits, the SOC
    /// window bounding the current so that one step cannot carry the SOC across it.
    ///
    /// Selects rather than early returns, so that a loop over steps runs several to an
    /// instruction.
    #[inline(always)]
    pub(crate) fn discharge(&self, soc: L, e: L, r: L, inv_r: L, q_over_h: L) -> L {
        let zero = soc.like(0.0);
        let i = self
            .max_discharge_current_a
            .lesser((e - self.min_voltage_v) * inv_r);
        let i = i.lesser(e * 0.5 * inv_r);
        let i = i.lesser((soc - self.soc_min) * q_over_h);
        let p = ((e - i * r) * i)
            .lesser(self.max_discharge_power_w)
            .greater(zero);
        let empty = soc.le(self.soc_min) | e.le(self.min_voltage_v);
        L::select(empty, zero, p)
    }

    /// The largest terminal power the pack can take over the step (W, ≤ 0): see
    /// [`Limits::discharge`].
    #[inline(always)]
    pub(crate) fn charge(&self, soc: L, e: L, r: L, q_over_h: L) -> L {
        let p = self.charge_power(e, r, self.charge_current(soc, e, r, q_over_h));
        let full = soc.ge(self.soc_max) | e.ge(self.max_voltage_v);
        L::select(full, soc.like(0.0), p)
    }

    /// The most charge current (A, ≤ 0) from state of charge `soc` through `V = e − i·r`: within
    /// the current limit, the room left below `soc_max` over the step and the highest voltage.
    #[inline(always)]
    pub(crate) fn charge_current(&self, soc: L, e: L, r: L, q_over_h: L) -> L {
        let i = (-self.max_charge_current_a).greater(-(self.soc_max - soc) * q_over_h);
        let by_voltage = (e - self.max_voltage_v) / r;
        L::select(self.voltage_capped, i.greater(by_voltage), i)
    }

    /// The terminal power (W, ≤ 0) of charge current `i` through `V = e − i·r`, within the
    /// charge power limit.
    #[inline(always)]
    pub(crate) fn charge_power(&self, e: L, r: L, i: L) -> L {
        ((e - i * r) * i)
            .greater(-self.max_charge_power_w)
            .lesser(e.like(0.0))
    }

    /// Whether a step of DC-side power `dc` with the auxiliaries (`aux`, W) served in full lies
    /// within the limits (as `Ctx::evaluate` checks a step along the trace): the auxiliaries
    /// served, traction within the discharge limit and, where the step brakes (not `driving`),
    /// regeneration within the charge limit, which is worked out only where some lane brakes.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn within(
        &self,
        soc: L,
        e: L,
        r: L,
        inv_r: L,
        q_over_h: L,
        dc: L,
        aux: L,
        driving: L::Mask,
    ) -> L::Mask {
        let discharge = self.discharge(soc, e, r, inv_r, q_over_h);
        let served = (discharge - dc).ge(aux);
        let traction = dc.le((discharge - aux).max(soc.like(0.0)));
        if driving.all() {
            return served & traction;
        }
        let charge = (dc + aux).ge(self.charge(soc, e, r, q_over_h));
        served & ((driving & traction) | (!driving & charge))
    }
}

// The lane type is the crate's own; these methods are too (`pub(crate)`).
#[allow(private_bounds)]
impl<L: Lane> StepConstants<L> {
    /// Lane `l`'s constants from `k[l]`.
    #[inline(always)]
    pub(crate) fn of<const N: usize>(p: L::Proof, k: [&StepConstants; N]) -> Self
    where
        L: Wide<N>,
    {
        macro_rules! each {
            ($($one:ident),*; $($pair:ident),*) => {
                StepConstants {
                    $($one: L::each(p, |l| k[l].$one),)*
                    $($pair: [L::each(p, |l| k[l].$pair[0]), L::each(p, |l| k[l].$pair[1])],)*
                    active: k[0].active,
                }
            };
        }
        each!(h, h_over_q, q_over_h, r_rc, g_rc; decay, phi, phi_decay, rc_resistance_ohm, rc_capacitance_f)
    }

    /// The effective source voltage `OCV − Σ v·φ` over the first `active` RC pairs, from the
    /// OCV and the RC voltages at the step's start, V.
    #[inline(always)]
    pub(crate) fn source_voltage(&self, ocv: L, v_rc: &[L; 2], active: usize) -> L {
        let mut e = ocv;
        for (v, phi) in v_rc.iter().zip(&self.phi).take(active) {
            e = e - *v * *phi;
        }
        e
    }

    /// The effective resistance `R0 + Σ R·(1 − φ)` with R0 `r0`, Ω.
    #[inline(always)]
    pub(crate) fn resistance(&self, r0: L) -> L {
        r0 + self.r_rc
    }

    /// The carried source voltage's `q = OCV − Σ φ·e^{−h/τ}·v` (see `carry`), from the step's
    /// start.
    #[inline(always)]
    pub(crate) fn carry_base(&self, ocv: L, v_rc: &[L; 2], active: usize) -> L {
        let mut q = ocv;
        for (v, phi_decay) in v_rc.iter().zip(&self.phi_decay).take(active) {
            q = q - *v * *phi_decay;
        }
        q
    }

    /// The `G` of a straight piece of the OCV of slope `slope` (V per unit SOC), Ω: see `carry`.
    #[inline(always)]
    pub(crate) fn piece_g(&self, slope: L) -> L {
        slope * self.h_over_q + self.g_rc
    }

    /// Moves the first `active` RC voltages (each along its exact exponential) and the SOC over
    /// the step under current `i`.
    #[inline(always)]
    pub(crate) fn advance(&self, soc: &mut L, v_rc: &mut [L; 2], i: L, active: usize) {
        for (j, v) in v_rc.iter_mut().enumerate().take(active) {
            let ir = i * self.rc_resistance_ohm[j];
            *v = ir + (*v - ir) * self.decay[j];
        }
        *soc = *soc - i * self.h_over_q;
    }

    /// What current `i` through the circuit (OCV `ocv`, source voltage `e`, resistance `r`, R0
    /// `r0`) gives over the step, the first `active` RC voltages going from `v0` to `v1`: the
    /// battery's own ledger (chemical = terminal + R0 loss + RC loss + RC stored) closes
    /// exactly.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn flows(
        &self,
        ocv: L,
        e: L,
        r: L,
        r0: L,
        i: L,
        v0: &[L; 2],
        v1: &[L; 2],
        active: usize,
    ) -> PackFlows<L> {
        let h = self.h;
        let mut rc_total = i.like(0.0);
        let mut stored = rc_total;
        for j in 0..active.min(2) {
            let ir = i * self.rc_resistance_ohm[j];
            let mean = ir * (i.like(1.0) - self.phi[j]) + v0[j] * self.phi[j];
            rc_total = rc_total + i * mean * h;
            stored = stored + self.rc_capacitance_f[j] * 0.5 * (v1[j] * v1[j] - v0[j] * v0[j]);
        }
        let terminal_v = e - i * r;
        PackFlows {
            current_a: i,
            terminal_v,
            power_w: terminal_v * i,
            chemical_j: ocv * i * h,
            r0_loss_j: i * i * r0 * h,
            rc_loss_j: rc_total - stored,
            rc_stored_j: stored,
        }
    }
}

/// The current for terminal power `p` through the circuit `V = e − i·r` (`half_inv_r` is
/// `0.5/r`): the stable root of `r·i² − e·i + p = 0`, with the square root of the discriminant
/// it took, and the lanes where there is no root (beyond the circuit's maximum power, or with no
/// source voltage), whose current is the maximum-power current `e/(2r)` and root 0.
///
/// `(e − √D)/(2r)` keeps the division off the critical path (`0.5/r` does not wait for the
/// square root); where `4rp ≪ e²` it would cancel, and `2p/(e + √D)` is taken instead. Each
/// form is worked out only where some lane takes it.
#[inline(always)]
pub(crate) fn current<L: Lane>(e: L, r: L, half_inv_r: L, p: L) -> (L, L, L::Mask) {
    let four_rp = r * 4.0 * p;
    let d = e * e - four_rp;
    let zero = e.like(0.0);
    let none = d.lt(zero) | e.le(zero);
    let root = d.sqrt();
    let big = four_rp.abs().ge(e * 1e-3 * e);
    let large = (e - root) * half_inv_r;
    let i = if big.all() {
        large
    } else {
        L::select(big, large, p * 2.0 / (e + root))
    };
    if none.any() {
        (
            L::select(none, e * 0.5 / r, i),
            L::select(none, zero, root),
            none,
        )
    } else {
        (i, root, none)
    }
}

/// The next step's source voltage from this step's (see `carry`): `(q − g·e) + g·√D` with
/// `g = G·0.5/r`, from the step's `q` ([`StepConstants::carry_base`]), its piece's `G`, its
/// source voltage `e`, `0.5/r` and the square root its current took (0 where there was none).
#[inline(always)]
pub(crate) fn carried_source_voltage<L: Lane>(q: L, piece_g: L, half_inv_r: L, e: L, root: L) -> L {
    let g = piece_g * half_inv_r;
    (q - g * e) + g * root
}
