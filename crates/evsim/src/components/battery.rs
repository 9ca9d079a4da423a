//! An equivalent-circuit battery pack: open-circuit voltage over state of charge, a series
//! resistance R0 (constant or over SOC), and 0, 1 or 2 parallel RC pairs (Thevenin branches).
//!
//! Over a step of length h the current is held constant, so each RC voltage follows its exact
//! exponential, `v(h) = I·R + (v₀ − I·R)·e^{−h/τ}`, and its mean over the step is
//! `I·R·(1 − φ) + v₀·φ` with `φ = (τ/h)·(1 − e^{−h/τ})`. The mean terminal voltage is then affine
//! in the current, `V = E − I·R_eff` with `E = OCV − Σ v₀·φ` and `R_eff = R0 + Σ R·(1 − φ)`, and the
//! current for a power P is the stable root of `R_eff·I² − E·I + P = 0`. Energies per step follow
//! from the same expressions, so the battery's own ledger (chemical = terminal + R0 loss + RC
//! loss + RC stored) closes exactly.
//!
//! Currents are positive when discharging; powers positive out of the terminals.

mod carry;
mod formulas;
mod window;

use crate::table::Table1;
pub use carry::{Carry, Piece};
pub(crate) use formulas::{carried_source_voltage, current, Limits};
pub(crate) use window::Window;

/// The source voltage `OCV − Σ v·φ` over the first `active` RC pairs, looked up afresh (out of
/// line, so that taking the carried one stays a branch).
#[cold]
#[inline(never)]
fn source_voltage(ocv: f64, v_rc: &[f64; 2], k: &StepConstants, active: usize) -> f64 {
    k.source_voltage(ocv, v_rc, active)
}

/// One RC pair.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RcPair {
    /// Resistance, Ω.
    pub resistance_ohm: f64,
    /// Capacitance, F.
    pub capacitance_f: f64,
}

/// A validated pack (pack-level values; cell values are scaled when the file is read).
#[derive(Debug, Clone, PartialEq)]
pub struct Pack {
    /// Charge capacity, C.
    pub capacity_c: f64,
    /// Open-circuit voltage over SOC, V.
    pub ocv: Table1,
    /// Series resistance over SOC, Ω.
    pub r0: Table1,
    /// RC pairs; an unused pair has zero resistance and capacitance (and then carries no
    /// voltage), so that every step runs the same branch-free code.
    pub rc: [RcPair; 2],
    /// Usable window: no traction draw below `soc_min`, no charge above `soc_max`.
    pub soc_min: f64,
    /// Upper end of the usable window.
    pub soc_max: f64,
    /// Largest discharge current, A.
    pub max_discharge_current_a: f64,
    /// Largest charge current (a positive number), A.
    pub max_charge_current_a: f64,
    /// Largest discharge power at the terminals, W.
    pub max_discharge_power_w: f64,
    /// Largest charge power at the terminals (a positive number), W.
    pub max_charge_power_w: f64,
    /// Lowest terminal voltage, V (0 when not limited).
    pub min_voltage_v: f64,
    /// Highest terminal voltage, V (infinite when not limited).
    pub max_voltage_v: f64,
}

impl Pack {
    /// The pack with its resistances (R0 and the RC pairs') `factor` times those of `base` (a
    /// temperature's, see [`crate::thermal::model::PackThermal::resistance_factor`]); the
    /// capacitances stay, so the RC time constants grow with the resistances.
    pub fn set_resistance_factor(&mut self, base: &Pack, factor: f64) {
        self.r0 = base.r0.scaled(factor);
        for (pair, b) in self.rc.iter_mut().zip(&base.rc) {
            pair.resistance_ohm = b.resistance_ohm * factor;
        }
    }
}

/// What changes over time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PackState {
    /// State of charge, 0 to 1.
    pub soc: f64,
    /// Voltage across each RC pair, V.
    pub v_rc: [f64; 2],
    /// Where the OCV and R0 look-ups found SOC last time (a search hint; never changes a
    /// result).
    pub hint: [usize; 2],
    /// The next step's source voltage, where the last step worked it out (see `carry`): it
    /// holds only for the SOC it names, so a state whose SOC was set by hand looks it up (one
    /// whose RC voltages alone were set by hand needs `Carry::NONE` here).
    pub carry: Carry,
}

/// Constants of one step length, computed once per distinct step: a value per lane (`f64`, one
/// pack, by default).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepConstants<L = f64> {
    pub(crate) h: L,
    /// h / capacity: the SOC change per ampere, computed once.
    pub(crate) h_over_q: L,
    /// capacity / h, its inverse.
    pub(crate) q_over_h: L,
    pub(crate) decay: [L; 2],
    pub(crate) phi: [L; 2],
    /// The RC pairs' share of the effective resistance, Σ R·(1 − φ), Ω.
    pub(crate) r_rc: L,
    /// Each pair's `φ·e^{−h/τ}`, and `Σ φ·R·(1 − e^{−h/τ})`, Ω: the carried source voltage's
    /// terms (see `carry`).
    pub(crate) phi_decay: [L; 2],
    pub(crate) g_rc: L,
    /// Each RC pair's resistance, Ω, and capacitance, F (the pack's, kept here for the flows).
    pub(crate) rc_resistance_ohm: [L; 2],
    pub(crate) rc_capacitance_f: [L; 2],
    /// Pairs that carry voltage: all from the first up to the last with a time constant (an
    /// unused pair would only add zeros). The same in every lane.
    pub(crate) active: usize,
}

/// The circuit over one step: `V = e − i·r`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Circuit {
    /// Open-circuit voltage at the step's start, V.
    pub ocv_v: f64,
    /// Effective source voltage, V.
    pub e: f64,
    /// Effective resistance, Ω.
    pub r: f64,
    pub(crate) r0: f64,
    /// Capacity over step length: the current that moves the SOC by 1 in one step, A.
    q_over_h: f64,
}

impl Circuit {
    /// The circuit of a step with OCV `ocv_v`, source voltage `e` and R0 `r0` (V, V, Ω), as
    /// [`Pack::circuit_of`] makes it.
    #[inline(always)]
    pub(crate) fn of(ocv_v: f64, e: f64, r0: f64, k: &StepConstants) -> Self {
        Circuit {
            ocv_v,
            e,
            r: k.resistance(r0),
            r0,
            q_over_h: k.q_over_h,
        }
    }
}

/// The result of a step: a value per lane (`f64`, one pack, by default).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PackFlows<L = f64> {
    /// Current, A (positive discharging).
    pub current_a: L,
    /// Mean terminal voltage, V.
    pub terminal_v: L,
    /// Terminal power, W.
    pub power_w: L,
    /// Chemical energy released (OCV·I·h), J.
    pub chemical_j: L,
    /// Loss in R0, J.
    pub r0_loss_j: L,
    /// Loss in the RC resistors, J.
    pub rc_loss_j: L,
    /// Change of the energy stored in the RC capacitors, J.
    pub rc_stored_j: L,
}

impl StepConstants {
    /// The step length these constants are for, s.
    pub fn h(&self) -> f64 {
        self.h
    }

    /// The RC pairs that carry voltage (see [`Pack::circuit_of`]).
    pub(crate) fn active(&self) -> usize {
        self.active
    }
}

impl Pack {
    /// The state at a given SOC with relaxed RC pairs.
    pub fn initial_state(&self, soc: f64) -> PackState {
        PackState {
            soc,
            v_rc: [0.0; 2],
            hint: [0; 2],
            carry: Carry::NONE,
        }
    }

    /// Step constants for a step of length `h`.
    pub fn constants(&self, h: f64) -> StepConstants {
        let mut c = StepConstants {
            h,
            h_over_q: h / self.capacity_c,
            q_over_h: self.capacity_c / h,
            decay: [0.0; 2],
            phi: [0.0; 2],
            r_rc: 0.0,
            phi_decay: [0.0; 2],
            g_rc: 0.0,
            rc_resistance_ohm: self.rc.map(|p| p.resistance_ohm),
            rc_capacitance_f: self.rc.map(|p| p.capacitance_f),
            active: self
                .rc
                .iter()
                .rposition(|p| p.resistance_ohm * p.capacitance_f > 0.0)
                .map_or(0, |k| k + 1),
        };
        for (k, p) in self.rc.iter().enumerate().take(c.active) {
            let tau = p.resistance_ohm * p.capacitance_f;
            let x = h / tau;
            let decay = (-x).exp();
            c.decay[k] = decay;
            // φ = (1 − e^{−x})/x, with its series for small x.
            c.phi[k] = if x < 1e-6 {
                1.0 - 0.5 * x
            } else {
                -(-x).exp_m1() / x
            };
            c.r_rc += p.resistance_ohm * (1.0 - c.phi[k]);
            c.phi_decay[k] = c.phi[k] * decay;
            c.g_rc += c.phi[k] * p.resistance_ohm * (1.0 - decay);
        }
        c
    }

    /// The circuit seen over the next step from `state`.
    #[inline(always)]
    pub fn circuit(&self, state: &mut PackState, k: &StepConstants) -> Circuit {
        self.circuit_of(state, k, k.active)
    }

    /// [`Pack::circuit`] with the first `active` RC pairs (`k.active`, passed apart so that a
    /// caller can fix it at compile time).
    #[inline(always)]
    pub(crate) fn circuit_of(
        &self,
        state: &mut PackState,
        k: &StepConstants,
        active: usize,
    ) -> Circuit {
        let ocv = self.ocv.eval_hinted(state.soc, &mut state.hint[0]);
        let r0 = self.r0.eval_hinted(state.soc, &mut state.hint[1]);
        // The carried source voltage, where the last step left one for this SOC: a branch, so
        // that the next step waits on the carry alone and not on the look-up as well.
        let e = if state.carry.holds(state.soc, k) {
            state.carry.e
        } else {
            source_voltage(ocv, &state.v_rc, k, active)
        };
        Circuit::of(ocv, e, r0, k)
    }

    /// Largest terminal power the pack can deliver over the step (W, ≥ 0) and largest it can
    /// take (W, ≤ 0), within its current, power, voltage and SOC limits. The SOC window bounds
    /// the current too, so that one step cannot carry the SOC across either end of it.
    #[inline]
    pub fn available(&self, state: &PackState, c: &Circuit) -> (f64, f64) {
        (
            self.available_discharge(state.soc, c),
            self.available_charge(state.soc, c),
        )
    }

    /// The pack's limits, as [`Limits`] takes them.
    #[inline(always)]
    pub(crate) fn limits(&self) -> Limits<f64> {
        Limits::of((), [self])
    }

    /// The discharge half of [`Pack::available`] at state of charge `soc`, W (≥ 0): see
    /// [`Limits::discharge`].
    #[inline(always)]
    pub fn available_discharge(&self, soc: f64, c: &Circuit) -> f64 {
        self.limits()
            .discharge(soc, c.e, c.r, 1.0 / c.r, c.q_over_h)
    }

    /// [`Pack::available_discharge`] over circuit `c` with the SOC window's own bound left out
    /// (a pulse judged by the circuit and the current, power and voltage limits alone), W.
    pub fn pulse_discharge(&self, c: &Circuit) -> f64 {
        self.limits()
            .discharge(f64::INFINITY, c.e, c.r, 1.0 / c.r, c.q_over_h)
    }

    /// The charge half of [`Pack::available`] at state of charge `soc`, W (≤ 0).
    #[inline(always)]
    pub fn available_charge(&self, soc: f64, c: &Circuit) -> f64 {
        self.limits().charge(soc, c.e, c.r, c.q_over_h)
    }

    /// Current for a terminal power `p` (W), the stable root; `None` beyond the circuit's maximum.
    #[inline]
    pub fn current_for_power(c: &Circuit, p: f64) -> Option<f64> {
        let (i, root) = Self::current_and_root(c, p);
        root.map(|_| i)
    }

    /// [`Pack::current_for_power`], with the square root of the discriminant it took; beyond the
    /// circuit's maximum, the maximum-power current `E/(2R)` and no root (see [`current`]).
    #[inline(always)]
    fn current_and_root(c: &Circuit, p: f64) -> (f64, Option<f64>) {
        let (i, root, none) = current(c.e, c.r, 0.5 / c.r, p);
        (i, (!none).then_some(root))
    }

    /// Draws terminal power `p` for one step and updates the state. `p` must lie within
    /// [`Pack::available`] plus any load the caller chooses to serve regardless (auxiliaries);
    /// beyond the circuit's maximum the current is held at the maximum-power point.
    #[inline(always)]
    pub fn step(&self, state: &mut PackState, k: &StepConstants, c: &Circuit, p: f64) -> PackFlows {
        let v0 = state.v_rc;
        let i = self.advance(state, k, c, p, k.active);
        self.flows(k, c, i, &v0, &state.v_rc, k.active)
    }

    /// The state half of [`Pack::step`]: takes the current for terminal power `p`, moves the
    /// first `active` RC voltages and the SOC to the step's end, works out the next step's
    /// source voltage where it can (`carry`), and returns the current.
    /// (`active` is `k.active`, passed apart so that a caller can fix it at compile time.)
    #[inline(always)]
    pub(crate) fn advance(
        &self,
        state: &mut PackState,
        k: &StepConstants,
        c: &Circuit,
        p: f64,
        active: usize,
    ) -> f64 {
        let (i, root) = Self::current_and_root(c, p);
        let q = k.carry_base(c.ocv_v, &state.v_rc, active);
        let mut soc = state.soc;
        k.advance(&mut soc, &mut state.v_rc, i, active);
        // The piece of the OCV this step starts on: the carry's, where it holds, else the
        // table's.
        let piece = if state.carry.holds(state.soc, k) {
            state.carry.piece
        } else {
            self.piece(state.soc, state.hint[0], k)
        };
        state.soc = soc;
        state.carry = Self::carry(k, c, q, root.unwrap_or(0.0), piece, state.soc);
        i
    }

    /// The flows half of [`Pack::step`]: what current `i` through circuit `c` gives over the
    /// step, the RC voltages going from `v0` to `v1`.
    #[inline(always)]
    pub(crate) fn flows(
        &self,
        k: &StepConstants,
        c: &Circuit,
        i: f64,
        v0: &[f64; 2],
        v1: &[f64; 2],
        active: usize,
    ) -> PackFlows {
        k.flows(c.ocv_v, c.e, c.r, c.r0, i, v0, v1, active)
    }

    /// Usable energy between `soc_min` and `soc_max` at open circuit, J.
    pub fn usable_energy_j(&self) -> f64 {
        self.capacity_c * self.ocv.mean(self.soc_min, self.soc_max) * (self.soc_max - self.soc_min)
    }
}

#[cfg(test)]
pub(super) mod tests;
