//! The pack over a block of steps, a column per figure: the backward run's fast path.
//!
//! [`Pack::step`] comes apart into three loops over the block:
//! - the recurrence ([`Pack::run_columns`]): each step's circuit, current and end state, one
//!   step after the other, the only part in which a step waits on the last;
//! - the limits of each step's circuit, which the caller checks with [`PackColumns::circuit`]
//!   and [`Pack::available_discharge`] once the whole block has run, rewinding to the first
//!   step at fault ([`Pack::rewind`]);
//! - the flows ([`Pack::flows_columns`]).
//!
//! No step of the last two depends on another, so the compiler runs them several steps to an
//! instruction. Each loop calls the functions `Pack::step` is made of, with the number of RC pairs
//! fixed at compile time, so a block gives the figures of `Pack::step`, to the bit.

use super::{Circuit, Pack, PackState, StepConstants};

/// Steps per block.
pub const BLOCK: usize = 32;

/// The pack's figures over a block of up to [`BLOCK`] steps.
#[derive(Debug, Clone, PartialEq)]
pub struct PackColumns {
    /// State of charge at the start of each step; `soc[j + 1]` is step `j`'s end.
    pub soc: [f64; BLOCK + 1],
    /// The RC pairs' voltages at the start of each step, pair by pair, V.
    v_rc: [[f64; BLOCK + 1]; 2],
    /// Each step's circuit: open-circuit voltage, effective source voltage, effective
    /// resistance and series resistance.
    ocv: [f64; BLOCK],
    e: [f64; BLOCK],
    r: [f64; BLOCK],
    r0: [f64; BLOCK],
    q_over_h: f64,
    /// Current, A (positive discharging).
    pub current_a: [f64; BLOCK],
    /// The flows of [`PackFlows`](super::PackFlows), once [`Pack::flows_columns`] has run.
    pub terminal_v: [f64; BLOCK],
    /// Terminal power, W.
    pub power_w: [f64; BLOCK],
    /// Chemical energy released, J.
    pub chemical_j: [f64; BLOCK],
    /// Loss in R0, J.
    pub r0_loss_j: [f64; BLOCK],
    /// Loss in the RC resistors, J.
    pub rc_loss_j: [f64; BLOCK],
    /// Change of the energy stored in the RC capacitors, J.
    pub rc_stored_j: [f64; BLOCK],
    /// Largest terminal power each step's circuit can deliver (≥ 0) and take (≤ 0), W, once
    /// [`Pack::limits_columns`] has run.
    pub discharge_w: [f64; BLOCK],
    /// See `discharge_w`.
    pub charge_w: [f64; BLOCK],
    /// Steps the recurrence ran.
    len: usize,
}

impl Default for PackColumns {
    fn default() -> Self {
        Self {
            soc: [0.0; BLOCK + 1],
            v_rc: [[0.0; BLOCK + 1]; 2],
            ocv: [0.0; BLOCK],
            e: [0.0; BLOCK],
            r: [0.0; BLOCK],
            r0: [0.0; BLOCK],
            q_over_h: 0.0,
            current_a: [0.0; BLOCK],
            terminal_v: [0.0; BLOCK],
            power_w: [0.0; BLOCK],
            chemical_j: [0.0; BLOCK],
            r0_loss_j: [0.0; BLOCK],
            rc_loss_j: [0.0; BLOCK],
            rc_stored_j: [0.0; BLOCK],
            discharge_w: [0.0; BLOCK],
            charge_w: [0.0; BLOCK],
            len: 0,
        }
    }
}

impl PackColumns {
    /// The circuit of step `j` (`j` below the steps run).
    #[inline(always)]
    pub fn circuit(&self, j: usize) -> Circuit {
        Circuit {
            ocv_v: self.ocv[j],
            e: self.e[j],
            r: self.r[j],
            r0: self.r0[j],
            q_over_h: self.q_over_h,
        }
    }

    /// Steps the recurrence ran.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the recurrence ran no step.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

impl Pack {
    /// Draws the terminal powers `power` (at most [`BLOCK`] of them), a step of `k` each, from
    /// `state`, as [`Pack::step`] would one after the other, and records each step's circuit,
    /// current and start state in `cols`. The flows follow from [`Pack::flows_columns`].
    #[inline(always)]
    pub fn run_columns(
        &self,
        state: &mut PackState,
        k: &StepConstants,
        power: &[f64],
        cols: &mut PackColumns,
    ) {
        match k.active {
            0 => self.recur::<0>(state, k, power, cols),
            1 => self.recur::<1>(state, k, power, cols),
            _ => self.recur::<2>(state, k, power, cols),
        }
    }

    #[inline(always)]
    fn recur<const A: usize>(
        &self,
        state: &mut PackState,
        k: &StepConstants,
        power: &[f64],
        cols: &mut PackColumns,
    ) {
        let n = power.len().min(BLOCK);
        for (j, &p) in power.iter().enumerate().take(n) {
            cols.soc[j] = state.soc;
            cols.v_rc[0][j] = state.v_rc[0];
            cols.v_rc[1][j] = state.v_rc[1];
            let c = self.circuit_of(state, k, A);
            cols.ocv[j] = c.ocv_v;
            cols.e[j] = c.e;
            cols.r[j] = c.r;
            cols.r0[j] = c.r0;
            cols.current_a[j] = self.advance(state, k, &c, p, A);
        }
        cols.soc[n] = state.soc;
        cols.v_rc[0][n] = state.v_rc[0];
        cols.v_rc[1][n] = state.v_rc[1];
        cols.q_over_h = k.q_over_h;
        cols.len = n;
    }

    /// The limits of [`Pack::available`] for each step the recurrence ran, at the step's start.
    #[inline(always)]
    pub fn limits_columns(&self, cols: &mut PackColumns) {
        // The step count and the capacity term in locals: read through `cols` inside the loop,
        // they would be read again after every store to it.
        let (n, q_over_h) = (cols.len.min(BLOCK), cols.q_over_h);
        for j in 0..n {
            let soc = cols.soc[j];
            let c = Circuit {
                q_over_h,
                ..cols.circuit(j)
            };
            let discharge = self.available_discharge(soc, &c);
            let charge = self.available_charge(soc, &c);
            cols.discharge_w[j] = discharge;
            cols.charge_w[j] = charge;
        }
    }

    /// Puts `state` back to the start of step `j` of `cols` (at most the steps run).
    pub fn rewind(&self, state: &mut PackState, cols: &PackColumns, j: usize) {
        let j = j.min(cols.len);
        state.soc = cols.soc[j];
        state.v_rc = [cols.v_rc[0][j], cols.v_rc[1][j]];
    }

    /// The flows of the first `n` steps the recurrence ran, into their columns.
    #[inline(always)]
    pub fn flows_columns(&self, k: &StepConstants, cols: &mut PackColumns, n: usize) {
        match k.active {
            0 => self.flows_of::<0>(k, cols, n),
            1 => self.flows_of::<1>(k, cols, n),
            _ => self.flows_of::<2>(k, cols, n),
        }
    }

    #[inline(always)]
    fn flows_of<const A: usize>(&self, k: &StepConstants, cols: &mut PackColumns, n: usize) {
        for j in 0..n.min(cols.len).min(BLOCK) {
            let v0 = [cols.v_rc[0][j], cols.v_rc[1][j]];
            let v1 = [cols.v_rc[0][j + 1], cols.v_rc[1][j + 1]];
            let f = self.flows(k, &cols.circuit(j), cols.current_a[j], &v0, &v1, A);
            cols.terminal_v[j] = f.terminal_v;
            cols.power_w[j] = f.power_w;
            cols.chemical_j[j] = f.chemical_j;
            cols.r0_loss_j[j] = f.r0_loss_j;
            cols.rc_loss_j[j] = f.rc_loss_j;
            cols.rc_stored_j[j] = f.rc_stored_j;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::components::battery::{PackFlows, RcPair};
    use crate::table::Table1;

    /// The battery tests' pack with `pairs` RC pairs, an uneven OCV and an R0 over SOC, so
    /// that every look-up of the recurrence is exercised.
    fn pack(pairs: usize) -> Pack {
        let mut rc = [RcPair::default(); 2];
        for (k, p) in rc.iter_mut().enumerate().take(pairs) {
            *p = RcPair {
                resistance_ohm: 0.01 * (k + 1) as f64,
                capacitance_f: 2000.0 * (k + 1) as f64,
            };
        }
        let ocv = (vec![0.0, 0.3, 1.0], vec![300.0, 350.0, 400.0]);
        Pack {
            capacity_c: 50.0 * 3600.0,
            ocv: Table1::new("t", "s", "v", ocv.0, ocv.1).unwrap(),
            r0: Table1::new("t", "s", "r", vec![0.0, 1.0], vec![0.12, 0.08]).unwrap(),
            ..super::super::tests::pack(rc)
        }
    }

    #[test]
    fn columns_are_the_steps_one_after_the_other_to_the_bit() {
        // Powers that discharge and charge, with 0, 1 and 2 RC pairs and two step lengths.
        let power: Vec<f64> = (0..BLOCK)
            .map(|j| 40_000.0 * ((j as f64) * 0.7).sin() - 5_000.0)
            .collect();
        for pairs in 0..=2 {
            for h in [1.0, 0.1] {
                let p = pack(pairs);
                let k = p.constants(h);
                let start = p.initial_state(0.6);
                let (mut one, mut block) = (start, start);
                let mut cols = PackColumns::default();
                p.run_columns(&mut block, &k, &power, &mut cols);
                p.flows_columns(&k, &mut cols, BLOCK);
                for (j, &pw) in power.iter().enumerate() {
                    let c = p.circuit(&mut one, &k);
                    assert_eq!(c, cols.circuit(j));
                    let f: PackFlows = p.step(&mut one, &k, &c, pw);
                    let got = [
                        cols.current_a[j],
                        cols.terminal_v[j],
                        cols.power_w[j],
                        cols.chemical_j[j],
                        cols.r0_loss_j[j],
                        cols.rc_loss_j[j],
                        cols.rc_stored_j[j],
                        cols.soc[j + 1],
                    ];
                    let want = [
                        f.current_a,
                        f.terminal_v,
                        f.power_w,
                        f.chemical_j,
                        f.r0_loss_j,
                        f.rc_loss_j,
                        f.rc_stored_j,
                        one.soc,
                    ];
                    assert_eq!(
                        got.map(f64::to_bits),
                        want.map(f64::to_bits),
                        "{pairs} {h} {j}"
                    );
                }
                assert_eq!((one.soc, one.v_rc), (block.soc, block.v_rc));
                // Rewinding to a step gives the state the steps had there.
                let mut again = start;
                for &pw in &power[..5] {
                    let c = p.circuit(&mut again, &k);
                    p.step(&mut again, &k, &c, pw);
                }
                p.rewind(&mut block, &cols, 5);
                assert_eq!((again.soc, again.v_rc), (block.soc, block.v_rc));
            }
        }
    }
}
