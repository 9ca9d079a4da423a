//! A run of steps along the trace in every lane of a group: the vehicle step's formulas
//! (`vehicle::chain`, `components::battery::formulas`, `totals`), a run a lane.
//!
//! Each width's entry point ([`Vector::follow`](super::Vector::follow)) calls [`follow_in`]
//! from a function compiled for its instruction set, with the number of RC pairs fixed at
//! compile time.

use super::books::Sums;
use super::lookup::Lookup;
use super::window::refill;
use super::{Lane, Runner};
use crate::components::battery::{
    carried_source_voltage, current, Carry, Limits, Piece, StepConstants, Window,
};
use crate::components::inverter::Inverter;
use crate::lane::{Mask, Wide};
use crate::sim::prepared::{PreparedCycle, Trace};
use crate::sim::runner::maps::Maps;
use crate::vehicle::chain::{Chain, ChainConstants};

/// The lanes' vehicles, a value per lane: what their drive chains and packs need.
pub(super) struct Vehicles<L: Wide<N>, const N: usize> {
    pub p: L::Proof,
    pub chain: ChainConstants<L>,
    pub aux_w: L,
    /// The packs' limits, and their constants over the step length.
    pub limits: Limits<L>,
    pub pack: StepConstants<L>,
}

impl<L: Wide<N>, const N: usize> Vehicles<L, N> {
    #[inline(always)]
    fn new(p: L::Proof, lanes: &[Lane<'_>; N], kc: &[StepConstants; N]) -> Self {
        Vehicles {
            p,
            chain: ChainConstants::of(p, lanes.each_ref().map(|l| &l.chain)),
            aux_w: L::each(p, |l| lanes[l].aux_w),
            limits: Limits::of(p, lanes.map(|l| l.pack)),
            pack: StepConstants::of(p, kc.each_ref()),
        }
    }
}

/// Follows the trace from `cycle.steps[first]` on in every lane, for as long as each lane's drive
/// train delivers it with no limit binding (the motor's, the tyres', the battery's or the
/// auxiliaries') and the steps keep the length of the first. Returns the number of steps taken,
/// or `None` where the lanes must part: a lane behind the trace, or figures that came out
/// non-finite (the lanes are then left as they were).
#[inline(always)]
pub(super) fn follow_in<L: Wide<N>, const N: usize, const A: usize>(
    p: L::Proof,
    runners: &mut [Runner<'_>; N],
    lanes: &[Lane<'_>; N],
    cycle: &PreparedCycle,
    first: usize,
) -> Option<usize> {
    let trace = &cycle.trace;
    let steps = cycle.steps.get(first..)?;
    let v_start = steps.first()?.v_start;
    let h = *trace.h.get(first)?;
    if runners.iter().any(|r| {
        r.v != v_start
            || r.totals.steps != runners[0].totals.steps
            || !r.totals.is_finite()
            || !r.state.soc.is_finite()
    }) {
        return None;
    }
    for (r, lane) in runners.iter_mut().zip(lanes) {
        if r.constants.h() != h {
            r.constants = lane.pack.constants(h);
        }
    }
    let kc: [StepConstants; N] = std::array::from_fn(|l| runners[l].constants);
    let k = Vehicles::<L, N>::new(p, lanes, &kc);
    let inverter = runners.each_ref().map(|r| r.ctx.inverter());
    let mut state = runners.each_ref().map(|r| r.state);
    let mut hint = runners.each_ref().map(|r| r.ctx.map_hint.get());
    let mut totals = runners.each_ref().map(|r| r.totals);
    let mut sums = Sums::<L, N>::of(p, &totals);
    let mut soc = L::each(p, |l| state[l].soc);
    let mut v_rc = [0, 1].map(|j| L::each(p, |l| state[l].v_rc[j]));
    let maps = inverter
        .iter()
        .map(Inverter::constant)
        .collect::<Option<Vec<_>>>()
        .and_then(|inverters| Maps::new(p, lanes.map(|l| l.motor), inverters.try_into().ok()?));
    let mut ocv_hint = state.map(|s| s.hint[0]);
    let mut r0_hint = state.map(|s| s.hint[1]);
    let mut ocv_table = Lookup::<L, N>::new(p, lanes.map(|lane| &lane.pack.ocv), &ocv_hint);
    let mut r0_table = Lookup::<L, N>::new(p, lanes.map(|lane| &lane.pack.r0), &r0_hint);
    // `1/r` and `0.5/r` once, where R0 (and so `r`) is constant.
    let inverses = |r: L| (L::splat(p, 1.0) / r, L::splat(p, 0.5) / r);
    let constant_inverses = r0_table
        .constant()
        .map(|r0| inverses(k.pack.resistance(r0)));
    let end = trace.len().min(cycle.steps.len());
    let mut j = first;
    let mut windows = Window::<L>::of(p, &[Window::NONE; N]);
    let q_over_h = kc.map(|c| c.q_over_h);
    let drive = Drive {
        k: &k,
        maps: maps.as_ref(),
        lanes,
        inverter: &inverter,
        trace,
    };
    // Each lane's carried source voltage, where its state holds one (see `battery::carry`).
    let carried = |l: usize| state[l].carry.holds(state[l].soc, &kc[l]);
    let of = |f: fn(&Carry) -> f64| L::each(p, |l| f(&state[l].carry));
    let mut carry = of(|c| c.e);
    let mut piece = [of(|c| c.piece.x0), of(|c| c.piece.x1), of(|c| c.piece.g)];
    let mut carrying = L::mask_each(p, carried);
    let mut next = drive.step(first, &mut hint);
    while j < end && trace.h[j] == h {
        let vm = trace.v_mean[j];
        let (c, electrical, dc) = next;
        let ocv = ocv_table.eval(soc, &mut ocv_hint);
        let r0 = r0_table.eval(soc, &mut r0_hint);
        let r = k.pack.resistance(r0);
        // The carried source voltage where it holds, else the fresh one (as `Pack::circuit_of`).
        let e = if carrying.all() {
            carry
        } else {
            L::select(carrying, carry, k.pack.source_voltage(ocv, &v_rc, A))
        };
        let (inv_r, half_inv_r) = constant_inverses.unwrap_or_else(|| inverses(r));
        if c.bound.any() {
            break;
        }
        // The battery's limits, worked out only where some lane's window does not pass its
        // demand.
        let terminal = dc + k.aux_w;
        let held = windows.holds(soc, e, r);
        if !(held & windows.passes(terminal, c.driving)).all() {
            if !held.all() {
                refill(&mut windows, lanes, &q_over_h, (soc, e, r), held);
            }
            if !windows.passes(terminal, c.driving).all()
                && (!k
                    .limits
                    .within(soc, e, r, inv_r, k.pack.q_over_h, dc, k.aux_w, c.driving))
                .any()
            {
                break;
            }
        }
        let v0 = v_rc;
        let (i, root, _) = current(e, r, half_inv_r, dc + k.aux_w);
        let start = soc;
        k.pack.advance(&mut soc, &mut v_rc, i, A);
        // The next step's source voltage, where the SOC stays on its piece of the OCV: the
        // carry's piece where it held, else the table's.
        // (A carried piece holds the step's start; the table's, where it does not, is none.)
        if !carrying.all() {
            let [x0, x1, slope] = ocv_table.piece(start, &ocv_hint);
            let on = x0.le(start) & start.lt(x1);
            let table = [
                L::select(on, x0, L::splat(p, f64::NAN)),
                x1,
                k.pack.piece_g(slope),
            ];
            piece = std::array::from_fn(|n| L::select(carrying, piece[n], table[n]));
        }
        let [x0, x1, g] = piece;
        carrying = x0.le(soc) & soc.lt(x1);
        carry = carried_source_voltage(k.pack.carry_base(ocv, &v0, A), g, half_inv_r, e, root);
        // The next step's drive train, here so that it runs while this step's battery waits on
        // its square root (a step's instructions outnumber what the CPU looks ahead over).
        if j + 1 < end {
            next = drive.step(j + 1, &mut hint);
        }
        let f = k.pack.flows(ocv, e, r, r0, i, &v0, &v_rc, A);
        sums.book(&k, vm, &c, electrical, dc, &f);
        j += 1;
    }
    let taken = j - first;
    sums.put(&mut totals);
    for (l, s) in state.iter_mut().enumerate() {
        s.hint = [ocv_hint[l], r0_hint[l]];
        s.soc = soc.lane(l);
        s.v_rc = [v_rc[0].lane(l), v_rc[1].lane(l)];
        s.carry = if L::mask_lane(carrying, l) {
            Carry {
                e: carry.lane(l),
                soc: s.soc,
                h,
                piece: Piece {
                    x0: piece[0].lane(l),
                    x1: piece[1].lane(l),
                    g: piece[2].lane(l),
                },
            }
        } else {
            Carry::NONE
        };
    }
    if totals.iter().any(|t| !t.is_finite()) || state.iter().any(|s| !s.soc.is_finite()) {
        return None;
    }
    if taken > 0 {
        for (l, r) in runners.iter_mut().enumerate() {
            r.state = state[l];
            r.totals = totals[l];
            r.totals.steps += taken;
            r.paths.lanes += taken;
            r.ctx.map_hint.set(hint[l]);
            r.ctx.dc_current_prev = 0.0;
            r.v = steps[taken - 1].v;
        }
    }
    Some(taken)
}

/// What a step's drive train needs, up to the inverter: it waits on nothing the battery does.
struct Drive<'a, 'v, L: Wide<N>, const N: usize> {
    k: &'a Vehicles<L, N>,
    maps: Option<&'a Maps<'v, L, N>>,
    lanes: &'a [Lane<'v>; N],
    inverter: &'a [Inverter<'v>; N],
    trace: &'a Trace,
}

impl<L: Wide<N>, const N: usize> Drive<'_, '_, L, N> {
    /// Step `j`'s chain, the motor's electrical power and the inverter's DC-side power in every
    /// lane.
    #[inline(always)]
    fn step(&self, j: usize, hint: &mut [[usize; 2]; N]) -> (Chain<L>, L, L) {
        let t = self.trace;
        let p = self.k.p;
        let at = |x: &[f64]| L::splat(p, x[j]);
        let c = self
            .k
            .chain
            .chain(at(&t.v_mean), at(&t.accel), at(&t.sin), at(&t.cos));
        // The motor map and the inverter: all lanes at once where their maps' axes are even and
        // their inverters have one efficiency, else lane by lane.
        let (electrical, dc) = match self.maps {
            Some(maps) => {
                let (_, electrical, dc) = maps.figures(c.k.motor_speed, c.torque);
                (electrical, dc)
            }
            None => {
                let (mut electrical, mut dc) = ([0.0; N], [0.0; N]);
                for l in 0..N {
                    let (w, torque) = (c.k.motor_speed.lane(l), c.torque.lane(l));
                    let motor = self.lanes[l].motor;
                    let (e, _eta) = motor.electrical_power_hinted(w, torque, &mut hint[l]);
                    electrical[l] = e;
                    dc[l] = self.inverter[l].dc_side(e);
                }
                (L::from_array(p, electrical), L::from_array(p, dc))
            }
        };
        (c, electrical, dc)
    }
}
