//! Pass 2 of a block: the battery and the books, one step after the other.
//!
//! Each step's circuit and limits; then, where the demand lies within them, the current, the
//! pack's state at the step's end, the flows and the books. This is what [`Runner::step`] does
//! for a step along the trace, with the same operations in the same order, so the figures are
//! its own to the bit.
//!
//! Only the battery's recurrence makes a step wait on the last one: each step's SOC waits on the
//! last one's current, through a square root. Everything else in a step runs while the
//! recurrence waits: with the books in loops of their own after this one, as they were, a UDDS
//! run took 49.2 µs against 44.3 (see `docs/performance.md`).
//!
//! [`Runner::step`]: super::super::Runner::step

use super::chain::ChainColumns;
use super::BLOCK;
use crate::components::battery::{Pack, PackState, StepConstants, Window};
use crate::sim::runner::totals::{DriveFigures, Totals};

/// What a history records of the pack over a block, once pass 2 has run with a record.
#[derive(Debug, Clone)]
pub(super) struct Recorded {
    /// State of charge at each step's end.
    pub soc_end: [f64; BLOCK],
    /// Current, A; terminal voltage, V; terminal power, W.
    pub current_a: [f64; BLOCK],
    pub terminal_v: [f64; BLOCK],
    pub power_w: [f64; BLOCK],
}

impl Default for Recorded {
    fn default() -> Self {
        let zero = [0.0; BLOCK];
        Self {
            soc_end: zero,
            current_a: zero,
            terminal_v: zero,
            power_w: zero,
        }
    }
}

/// The pack over a block, and the auxiliaries' load (W), served in full along the trace.
pub(super) struct Battery<'a> {
    pub pack: &'a Pack,
    pub k: &'a StepConstants,
    pub aux_w: f64,
    /// The last window (see [`Pack::window`]): kept from block to block, as it holds for any
    /// state in its box (and is dropped with the constants where the step length changes).
    pub window: Window,
}

impl Battery<'_> {
    /// Takes `m` steps of `c` from row `from` on (within [`BLOCK`]) from `state`, books them in
    /// `t` and, with `record`, writes what a history records of them in `r`'s same rows. Returns
    /// how many it took: all, or those before the first step whose demand lies beyond the
    /// battery's limits (the state is then at that step's start).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn follow(
        &mut self,
        c: &ChainColumns,
        from: usize,
        m: usize,
        state: &mut PackState,
        t: &mut Totals,
        record: bool,
        r: &mut Recorded,
    ) -> usize {
        // The number of RC pairs and whether to record, fixed at compile time.
        match (self.k.active, record) {
            (0, false) => self.steps::<0, false>(c, from, m, state, t, r),
            (1, false) => self.steps::<1, false>(c, from, m, state, t, r),
            (_, false) => self.steps::<2, false>(c, from, m, state, t, r),
            (0, true) => self.steps::<0, true>(c, from, m, state, t, r),
            (1, true) => self.steps::<1, true>(c, from, m, state, t, r),
            (_, true) => self.steps::<2, true>(c, from, m, state, t, r),
        }
    }

    #[inline(always)]
    fn steps<const A: usize, const RECORD: bool>(
        &mut self,
        c: &ChainColumns,
        from: usize,
        m: usize,
        state: &mut PackState,
        t: &mut Totals,
        r: &mut Recorded,
    ) -> usize {
        let (pack, k, aux) = (self.pack, self.k, self.aux_w);
        let mut taken = 0;
        let from = from.min(BLOCK);
        let mut window = self.window;
        for j in from..(from + m).min(BLOCK) {
            let dc = c.dc[j];
            let terminal = dc + aux;
            let soc = state.soc;
            let v0 = state.v_rc;
            let circuit = pack.circuit_of(state, k, A);
            // What `Ctx::evaluate` checks with the limits in place: the auxiliaries served in
            // full, traction within the discharge limit, regeneration within the charge limit.
            // Most steps' demands lie well inside them: the window passes those without working
            // the limits out (and only what the limits pass).
            let driving = c.driving[j];
            if !(window.holds(soc, &circuit) && window.passes(terminal, driving)) {
                if !window.holds(soc, &circuit) {
                    window = pack.window(soc, circuit.e, circuit.r, k.q_over_h);
                }
                if !window.passes(terminal, driving)
                    && !pack.within_limits(soc, &circuit, dc, aux, driving)
                {
                    break;
                }
            }
            let i = pack.advance(state, k, &circuit, terminal, A);
            let f = pack.flows(k, &circuit, i, &v0, &state.v_rc, A);
            let d = DriveFigures {
                h: c.h[j],
                v_mean: c.v_mean[j],
                aero: c.aero[j],
                rolling: c.rolling[j],
                grade: c.grade[j],
                inertia: c.inertia[j],
                wheel: c.wheel[j],
                friction: c.friction[j],
                torque: c.torque[j],
                motor_speed: c.motor_speed[j],
                electrical: c.electrical[j],
                dc,
            };
            let q = t.steps + (j - from);
            t.limits.regen_motor += usize::from(c.regen_limited[j]);
            t.book_drive(q, &d, aux);
            t.book_pack(q, d.h, &f);
            if RECORD {
                r.soc_end[j] = state.soc;
                r.current_a[j] = f.current_a;
                r.terminal_v[j] = f.terminal_v;
                r.power_w[j] = f.power_w;
            }
            taken = j + 1 - from;
        }
        self.window = window;
        taken
    }
}
