//! Pass 2 of a block: the battery and the books.
//!
//! First the steps one after the other: each step's circuit and limits, then, where the demand
//! lies within them, the current and the pack's state at the step's end, each kept in a column.
//! This is what [`Runner::step`] does for a step along the trace, with the same operations in the
//! same order, so the figures are its own to the bit. Only the battery's recurrence makes a step
//! wait on the last one: each step's SOC waits on the last one's current, through a square root,
//! and this loop holds little else.
//!
//! Then the flows and books of the steps taken, from those columns and pass 1's: four steps to
//! a vector instruction where the CPU has AVX2 (`books::book_rows`), a step and a part of each
//! sum a lane (see `totals`), else one step at a time ([`Battery::book_row`]), the same sums
//! with the same operations either way.
//!
//! [`Runner::step`]: super::super::Runner::step

use super::chain::ChainColumns;
use super::BLOCK;
use crate::components::battery::{
    carried_source_voltage, current, Carry, Circuit, Pack, PackState, StepConstants, Window,
};
use crate::run::paths::Width;
use crate::run::totals::{book_drive, book_pack, DriveFigures, Totals, PARTS};
use crate::table::segment_value;

/// The fewest groups of four steps the books take in vector lanes: they load and store every
/// sum's four parts, and their loads wait on the stores of the books before them (one step at
/// a time, or `Runner::step`'s), which cost more than a few steps' books.
const VECTOR_GROUPS: usize = 8;

/// What pass 2 keeps of each step it takes: the current and the circuit, for the books, and
/// what a history records of the pack.
#[derive(Debug, Clone)]
pub(in crate::powertrain::electric) struct PackColumns {
    /// Current, A.
    pub current_a: [f64; BLOCK],
    /// Open-circuit voltage, effective source voltage, V, and R0, Ω.
    pub ocv: [f64; BLOCK],
    pub e: [f64; BLOCK],
    pub r0: [f64; BLOCK],
    /// Each RC pair's voltage at each step's start, V, and, in the row after the last step
    /// taken, at its end.
    pub v_rc: [[f64; BLOCK + 1]; 2],
    /// State of charge at each step's end (kept for a history only).
    pub soc_end: [f64; BLOCK],
}

/// What a history records of the pack's flows over a block: terminal voltage, V, and power, W.
#[derive(Debug, Clone)]
pub(in crate::powertrain::electric) struct FlowColumns {
    pub terminal_v: [f64; BLOCK],
    pub power_w: [f64; BLOCK],
}

impl Default for PackColumns {
    fn default() -> Self {
        let zero = [0.0; BLOCK];
        Self {
            current_a: zero,
            ocv: zero,
            e: zero,
            r0: zero,
            v_rc: [[0.0; BLOCK + 1]; 2],
            soc_end: zero,
        }
    }
}

impl Default for FlowColumns {
    fn default() -> Self {
        Self {
            terminal_v: [0.0; BLOCK],
            power_w: [0.0; BLOCK],
        }
    }
}

/// What a block's books read: pass 1's columns and pass 2's, the pack, its constants over the
/// step length and the auxiliaries' load (W, served in full along the trace).
pub(super) struct BookColumns<'a> {
    pub chain: &'a ChainColumns,
    pub pack: &'a PackColumns,
    pub k: &'a StepConstants,
    pub aux_w: f64,
}

/// The pack over a block, and the auxiliaries' load (W), served in full along the trace.
pub(super) struct Battery<'a> {
    pub pack: &'a Pack,
    pub k: &'a StepConstants,
    pub aux_w: f64,
    /// The last window (see [`Pack::window`]): kept from block to block, as it holds for any
    /// state in its box (and is dropped with the constants where the step length changes).
    pub window: Window,
    /// Whether the books may run in vector lanes ([`Width::Alone`]: one step at a time).
    pub width: Width,
    /// How many of the steps taken the stretch took (see [`Battery::stretch`]).
    pub stretched: usize,
}

impl Battery<'_> {
    /// Takes `m` steps of `c` from row `from` on (within [`BLOCK`]) from `state`, keeps them in
    /// `p`'s same rows and books them in `t`; with `record`, writes their terminal voltages
    /// and powers in `out`. Returns how many it took: all, or those before the first step whose
    /// demand lies beyond the battery's limits (the state is then at that step's start).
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
        p: &mut PackColumns,
        out: &mut FlowColumns,
    ) -> usize {
        // The number of RC pairs and whether to record, fixed at compile time.
        let taken = match (self.k.active, record) {
            (0, false) => self.steps::<0, false>(c, from, m, state, p),
            (1, false) => self.steps::<1, false>(c, from, m, state, p),
            (_, false) => self.steps::<2, false>(c, from, m, state, p),
            (0, true) => self.steps::<0, true>(c, from, m, state, p),
            (1, true) => self.steps::<1, true>(c, from, m, state, p),
            (_, true) => self.steps::<2, true>(c, from, m, state, p),
        };
        let out = record.then_some(out);
        match self.k.active {
            0 => self.book::<0>(c, p, from, taken, t, out),
            1 => self.book::<1>(c, p, from, taken, t, out),
            _ => self.book::<2>(c, p, from, taken, t, out),
        }
        taken
    }

    /// The steps themselves: see [`Battery::follow`].
    #[inline(always)]
    fn steps<const A: usize, const RECORD: bool>(
        &mut self,
        c: &ChainColumns,
        from: usize,
        m: usize,
        state: &mut PackState,
        p: &mut PackColumns,
    ) -> usize {
        let (pack, k, aux) = (self.pack, self.k, self.aux_w);
        let mut taken = 0;
        let from = from.min(BLOCK);
        let mut window = self.window;
        let end = (from + m).min(BLOCK);
        let mut j = from;
        while j < end {
            // As many steps as the fast stretch takes, then one here (if any are left).
            let stretched = self.stretch::<A, RECORD>(c, j, end, state, p, &window);
            self.stretched += stretched;
            j += stretched;
            taken = j - from;
            if j >= end {
                break;
            }
            let dc = c.dc[j];
            let terminal = dc + aux;
            let soc = state.soc;
            let circuit = pack.circuit_of(state, k, A);
            // What `Ctx::evaluate` checks with the limits in place: the auxiliaries served in
            // full, traction within the discharge limit, regeneration within the charge limit.
            // Most steps' demands lie well inside them: the window passes those without working
            // the limits out (and only what the limits pass).
            let driving = c.force[j] >= 0.0;
            if !(window.holds_circuit(soc, &circuit) && window.passes(terminal, driving)) {
                if !window.holds_circuit(soc, &circuit) {
                    window = pack.window(soc, circuit.e, circuit.r, k.q_over_h);
                }
                if !window.passes(terminal, driving)
                    && !pack.within_limits(soc, &circuit, dc, aux, driving)
                {
                    break;
                }
            }
            for (v, column) in state.v_rc.iter().zip(&mut p.v_rc).take(A) {
                column[j] = *v;
            }
            let i = pack.advance(state, k, &circuit, terminal, A);
            p.current_a[j] = i;
            p.ocv[j] = circuit.ocv_v;
            p.e[j] = circuit.e;
            p.r0[j] = circuit.r0;
            if RECORD {
                p.soc_end[j] = state.soc;
            }
            j += 1;
            taken = j - from;
        }
        self.window = window;
        // The RC voltages at the last step's end, for its flows.
        for (v, column) in state.v_rc.iter().zip(&mut p.v_rc).take(A) {
            column[(from + taken).min(BLOCK)] = *v;
        }
        taken
    }

    /// Takes steps `j..end` of `c` for as long as they need nothing but the carried source
    /// voltage (see `battery::carry`), the window `w` and the OCV's present interval, with
    /// everything they carry from step to step in registers: the steps [`Battery::steps`] takes
    /// with [`Pack::circuit_of`] and [`Pack::advance`], with the same operations. Returns how
    /// many it took; it stops before a step whose state leaves the window or whose demand it
    /// does not pass, or one whose discriminant is negative, and after one that leaves the
    /// OCV's interval. Packs whose R0 changes with the SOC, or whose OCV is on an even axis,
    /// take none.
    #[inline(always)]
    fn stretch<const A: usize, const RECORD: bool>(
        &self,
        c: &ChainColumns,
        from: usize,
        end: usize,
        state: &mut PackState,
        p: &mut PackColumns,
        w: &Window,
    ) -> usize {
        let (pack, k, aux) = (self.pack, self.k, self.aux_w);
        let carry = state.carry;
        let (Some(r0), Some([x0, x1, y0, slope])) =
            (pack.r0.constant_value(), pack.ocv.segment(state.hint[0]))
        else {
            return 0;
        };
        let r = k.resistance(r0);
        // The carry's piece is the OCV's interval the hint names (both hold for the SOC).
        let piece = carry.piece;
        if !(carry.holds(state.soc, k) && w.r == r && piece.x0 == x0 && piece.x1 == x1) {
            return 0;
        }
        let half_inv_r = 0.5 / r;
        let (mut soc, mut e, mut v) = (state.soc, carry.e, state.v_rc);
        let mut j = from;
        let mut carried = true;
        while j < end.min(BLOCK) {
            let terminal = c.dc[j] + aux;
            if !(w.holds(soc, e, r) && w.passes(terminal, c.force[j] >= 0.0)) {
                break;
            }
            let (i, root, none) = current(e, r, half_inv_r, terminal);
            if none {
                break;
            }
            // `Pack::advance`: q, the RC voltages, the SOC and the carry.
            let ocv = segment_value(x0, y0, slope, soc);
            let q = k.carry_base(ocv, &v, A);
            for (n, column) in p.v_rc.iter_mut().enumerate().take(A) {
                column[j] = v[n];
            }
            k.advance(&mut soc, &mut v, i, A);
            p.current_a[j] = i;
            p.ocv[j] = ocv;
            p.e[j] = e;
            p.r0[j] = r0;
            if RECORD {
                p.soc_end[j] = soc;
            }
            j += 1;
            if !piece.holds(soc) {
                carried = false;
                break;
            }
            e = carried_source_voltage(q, piece.g, half_inv_r, e, root);
        }
        if j > from {
            state.soc = soc;
            state.v_rc = v;
            state.carry = if carried {
                Carry {
                    e,
                    soc,
                    h: k.h,
                    piece,
                }
            } else {
                Carry::NONE
            };
        }
        j - from
    }

    /// Books the `taken` steps of rows `from` on in `t`, the first in part `t.steps mod 4`:
    /// the rows up to the first whose step adds to part 0 one at a time, then four to an
    /// instruction where the CPU and `self.width` allow, and those left over one at a time.
    #[inline(always)]
    fn book<const A: usize>(
        &self,
        c: &ChainColumns,
        p: &PackColumns,
        from: usize,
        taken: usize,
        t: &mut Totals,
        mut out: Option<&mut FlowColumns>,
    ) {
        let end = (from + taken).min(BLOCK);
        let from = from.min(end);
        t.limits.regen_motor += c.regen_limited[from..end].iter().filter(|&&b| b).count();
        let steps = t.steps;
        let first = (from + (PARTS - steps % PARTS) % PARTS).min(end);
        let groups = (end - first) / PARTS;
        let part = |j: usize| steps + (j - from);
        for j in from..first {
            self.book_row::<A>(c, p, j, part(j), t, out.as_deref_mut());
        }
        let cols = BookColumns {
            chain: c,
            pack: p,
            k: self.k,
            aux_w: self.aux_w,
        };
        let vector = groups >= VECTOR_GROUPS
            && self.width != Width::Alone
            && vector_books(&cols, first, groups, &mut t.parts, out.as_deref_mut());
        let rest = if vector {
            first + PARTS * groups
        } else {
            first
        };
        for j in rest..end {
            self.book_row::<A>(c, p, j, part(j), t, out.as_deref_mut());
        }
    }

    /// Books row `j`'s step in part `q` of `t`'s sums (and writes what a history records of its
    /// flows in `out`), as `Runner::book` does.
    #[inline(always)]
    fn book_row<const A: usize>(
        &self,
        c: &ChainColumns,
        p: &PackColumns,
        j: usize,
        q: usize,
        t: &mut Totals,
        out: Option<&mut FlowColumns>,
    ) {
        let j = j.min(BLOCK - 1);
        let circuit = Circuit::of(p.ocv[j], p.e[j], p.r0[j], self.k);
        let v0 = [p.v_rc[0][j], p.v_rc[1][j]];
        let v1 = [p.v_rc[0][j + 1], p.v_rc[1][j + 1]];
        let f = self
            .pack
            .flows(self.k, &circuit, p.current_a[j], &v0, &v1, A);
        let d = DriveFigures {
            h: c.h[j],
            v_mean: c.v_mean[j],
            aero: c.aero[j],
            rolling: c.rolling[j],
            grade: c.grade[j],
            inertia: c.inertia[j],
            wheel: c.wheel[j],
            friction: c.friction[j],
            shaft: c.torque[j] * c.motor_speed[j],
            electrical: c.electrical[j],
            magnetic: 0.0,
            dc: c.dc[j],
            aux: self.aux_w,
        };
        let part = &mut t.parts[q % PARTS];
        book_drive(part, &d);
        book_pack(part, d.h, &f);
        if let Some(o) = out {
            o.terminal_v[j] = f.terminal_v;
            o.power_w[j] = f.power_w;
        }
    }
}

/// [`super::books::book_rows`] where the CPU has AVX2; false, with nothing booked, elsewhere.
#[allow(unused_variables)]
fn vector_books(
    cols: &BookColumns<'_>,
    first: usize,
    groups: usize,
    parts: &mut [[f64; crate::run::totals::at::SUMS]; PARTS],
    out: Option<&mut FlowColumns>,
) -> bool {
    #[cfg(target_arch = "x86_64")]
    return super::books::book_rows(cols, first, groups, parts, out);
    #[cfg(not(target_arch = "x86_64"))]
    false
}
