//! A run of steps along the trace in every lane of a group.
//!
//! `x4` and `x8` call [`follow_in`] from a function compiled for their instruction set, with the
//! number of RC pairs fixed at compile time.

use super::books::Sums;
use super::kernel;
use super::lookup::Lookup;
use super::map::Maps;
use super::v::{Avx, V};
use super::window::Windows;
use super::{Lane, Runner, LANES};
use crate::components::battery::{carried_source_voltage, current, Carry, Piece, StepConstants};
use crate::components::inverter::Inverter;
use crate::lane::{Lane as _, Mask as _};
use crate::sim::prepared::{PreparedCycle, Trace};
use crate::vehicle::chain::Chain;

/// Follows the trace from `cycle.steps[first]` on in every lane, for as long as each lane's drive
/// train delivers it with no limit binding (the motor's, the tyres', the battery's or the
/// auxiliaries') and the steps keep the length of the first. Returns the number of steps taken,
/// or `None` where the lanes must part: a lane behind the trace, or figures that came out
/// non-finite (the lanes are then left as they were).
#[inline(always)]
pub(super) fn follow_in<const A: usize>(
    avx: Avx,
    runners: &mut [Runner<'_>; LANES],
    lanes: &[Lane<'_>; LANES],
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
    let kc: [StepConstants; LANES] = std::array::from_fn(|l| runners[l].constants);
    let k = kernel::Constants::new(avx, lanes, &kc);
    let inverter = runners.each_ref().map(|r| r.ctx.inverter());
    let mut state = runners.each_ref().map(|r| r.state);
    let mut hint = runners.each_ref().map(|r| r.ctx.map_hint.get());
    let mut totals = runners.each_ref().map(|r| r.totals);
    let mut sums = Sums::of(avx, &totals);
    let mut soc = avx.each(|l| state[l].soc);
    let mut v_rc = [0, 1].map(|j| avx.each(|l| state[l].v_rc[j]));
    let maps = Maps::new(avx, lanes, &inverter);
    let mut ocv_hint = state.map(|s| s.hint[0]);
    let mut r0_hint = state.map(|s| s.hint[1]);
    let mut ocv_table = Lookup::new(avx, lanes.map(|lane| &lane.pack.ocv), &ocv_hint);
    let mut r0_table = Lookup::new(avx, lanes.map(|lane| &lane.pack.r0), &r0_hint);
    // `1/r` and `0.5/r` once, where R0 (and so `r`) is constant.
    let inverses = |r: V| (1.0 / r, 0.5 / r);
    let constant_inverses = r0_table
        .constant()
        .map(|r0| inverses(k.pack.resistance(r0)));
    let end = trace.len().min(cycle.steps.len());
    let mut j = first;
    let mut windows = Windows::none(avx);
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
    let of = |f: fn(&Carry) -> f64| avx.each(|l| f(&state[l].carry));
    let mut carry = of(|c| c.e);
    let mut piece = [of(|c| c.piece.x0), of(|c| c.piece.x1), of(|c| c.piece.g)];
    let mut carrying = avx.mask(carried);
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
            carrying.select(carry, k.pack.source_voltage(ocv, &v_rc, A))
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
                windows.refill(lanes, &q_over_h, soc, e, r, held);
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
                on.select(x0, avx.splat(f64::NAN)),
                x1,
                k.pack.piece_g(slope),
            ];
            piece = std::array::from_fn(|n| carrying.select(piece[n], table[n]));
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
        s.soc = soc.get(l);
        s.v_rc = [v_rc[0].get(l), v_rc[1].get(l)];
        s.carry = if carrying.get(l) {
            Carry {
                e: carry.get(l),
                soc: s.soc,
                h,
                piece: Piece {
                    x0: piece[0].get(l),
                    x1: piece[1].get(l),
                    g: piece[2].get(l),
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
            r.ctx.map_hint.set(hint[l]);
            r.ctx.dc_current_prev = 0.0;
            r.v = steps[taken - 1].v;
        }
    }
    Some(taken)
}

/// What a step's drive train needs, up to the inverter: it waits on nothing the battery does.
struct Drive<'a, 'v> {
    k: &'a kernel::Constants,
    maps: Option<&'a Maps<'v>>,
    lanes: &'a [Lane<'v>; LANES],
    inverter: &'a [Inverter<'v>; LANES],
    trace: &'a Trace,
}

impl Drive<'_, '_> {
    /// Step `j`'s chain, the motor's electrical power and the inverter's DC-side power in every
    /// lane.
    #[inline(always)]
    fn step(&self, j: usize, hint: &mut [[usize; 2]; LANES]) -> (Chain<V>, V, V) {
        let t = self.trace;
        let avx = self.k.avx;
        let at = |x: &[f64]| avx.splat(x[j]);
        let c = self
            .k
            .chain
            .chain(at(&t.v_mean), at(&t.accel), at(&t.sin), at(&t.cos));
        // The motor map and the inverter: all lanes at once where their maps' axes are even and
        // their inverters have one efficiency, else lane by lane.
        let (electrical, dc) = match self.maps {
            Some(maps) => maps.electrical(c.k.motor_speed, c.torque),
            None => {
                let (mut electrical, mut dc) = ([0.0; LANES], [0.0; LANES]);
                for l in 0..LANES {
                    let (w, torque) = (c.k.motor_speed.get(l), c.torque.get(l));
                    let motor = self.lanes[l].motor;
                    let (p, _eta) = motor.electrical_power_hinted(w, torque, &mut hint[l]);
                    electrical[l] = p;
                    dc[l] = self.inverter[l].dc_side(p);
                }
                (avx.lanes(electrical), avx.lanes(dc))
            }
        };
        (c, electrical, dc)
    }
}
