//! A box of states within which a terminal power is certainly within the pack's limits, so that
//! a run of steps can skip working the limits out for most of them.
//!
//! [`Pack::available_discharge`] does not fall as the SOC or the source voltage `E` rises (with
//! `R` fixed): every term of its current is non-decreasing in both, and its power `(E − I·R)·I`
//! rises with `E` and, up to the maximum-power current `E/(2R)` that bounds that current, with
//! `I`. So over a box `SOC ∈ [s₀, s₁]`, `E ∈ [e₀, e₁]` it is at least its value at `(s₀, e₀)`.
//! The charge limit's magnitude `min(P_c, (E + A·R)·A)`, with `A = min(I_c, (s_max − SOC)·Q/h,
//! (V_max − E)/R)`, is at least `min(P_c, (e₀ + a₀·R)·a₀)` with `a₀` the current at `(s₁, e₁)`.
//! Both bounds leave a margin (10⁻⁹ of themselves and a microwatt) far beyond the roundings of
//! either function, so a power the window passes is one that the limits pass, to the bit, and a
//! step taken through the window is the same step.

use super::{Circuit, Pack};
use crate::lane::Lane;

/// See the module's notes: a value per lane (`f64`, one pack, by default).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Window<L = f64> {
    /// The box: its SOC and source voltage (V) from and to, and its resistance, Ω.
    pub(crate) soc: [L; 2],
    pub(crate) e: [L; 2],
    pub(crate) r: L,
    /// Terminal powers up to this are within the discharge limit, W.
    pub(crate) discharge_w: L,
    /// Terminal powers from this up are within the charge limit, W.
    pub(crate) charge_w: L,
}

/// Half the box's width in SOC, and in `E` as a fraction of it and in volts; at most half the
/// way to the pack's window of SOC and voltage, where the state lies inside it.
const SOC_HALF_WIDTH: f64 = 5e-3;
const E_HALF_WIDTH: f64 = 2e-2;
const E_HALF_WIDTH_V: f64 = 1.0;

/// The margin on each bound: a fraction of it, and watts.
const MARGIN: f64 = 1e-9;
const MARGIN_W: f64 = 1e-6;

impl Window {
    /// A window that holds for no state.
    pub(crate) const NONE: Window = Window {
        soc: [f64::INFINITY, f64::NEG_INFINITY],
        e: [f64::INFINITY, f64::NEG_INFINITY],
        r: f64::NAN,
        discharge_w: f64::NEG_INFINITY,
        charge_w: f64::INFINITY,
    };

    /// Whether the state of charge `soc` and circuit `c` lie in the box.
    #[inline(always)]
    pub(crate) fn holds_circuit(&self, soc: f64, c: &Circuit) -> bool {
        self.holds(soc, c.e, c.r)
    }
}

impl<L: Lane> Window<L> {
    /// Whether the state of charge `soc`, source voltage `e` and resistance `r` lie in the box.
    #[inline(always)]
    pub(crate) fn holds(&self, soc: L, e: L, r: L) -> L::Mask {
        self.soc[0].le(soc) & soc.le(self.soc[1]) & self.e[0].le(e) & e.le(self.e[1]) & r.eq(self.r)
    }

    /// Whether terminal power `p` is within the limits from any state of the box: the
    /// discharge limit, and for a step that brakes (not `driving`) the charge limit as well.
    #[inline(always)]
    pub(crate) fn passes(&self, p: L, driving: L::Mask) -> L::Mask {
        p.le(self.discharge_w) & (driving | p.ge(self.charge_w))
    }
}

impl Pack {
    /// Whether a step of DC-side power `dc`, with the auxiliaries (`aux`, W) served in full,
    /// lies within the pack's limits from `soc` over circuit `c`, as `Ctx::evaluate` checks it
    /// along the trace: the auxiliaries served, traction within the discharge limit,
    /// regeneration within the charge limit (worked out only for a step that brakes).
    #[inline(always)]
    pub(crate) fn within_limits(
        &self,
        soc: f64,
        c: &Circuit,
        dc: f64,
        aux: f64,
        driving: bool,
    ) -> bool {
        self.limits()
            .within(soc, c.e, c.r, 1.0 / c.r, c.q_over_h, dc, aux, driving)
    }

    /// A window around the state of charge `soc`, source voltage `e` (V) and resistance `r`
    /// (Ω), for steps of capacity over length `q_over_h` (A; see [`Window`]).
    #[cold]
    #[inline(never)]
    pub(crate) fn window(&self, soc: f64, e: f64, r: f64, q_over_h: f64) -> Window {
        // A window holds for one resistance: where R0 changes with the SOC it would hold for
        // one step, and the limits are worked out instead.
        if self.r0.constant_value().is_none() {
            return Window::NONE;
        }
        let lesser = f64::lesser;
        let de = E_HALF_WIDTH * e.abs() + E_HALF_WIDTH_V;
        // At most half the way to the edge of the pack's window, where the state lies inside.
        let below = |x: f64, edge: f64, half: f64| {
            if x > edge {
                lesser(half, 0.5 * (x - edge))
            } else {
                half
            }
        };
        let above = |x: f64, edge: f64, half: f64| {
            if x < edge {
                lesser(half, 0.5 * (edge - x))
            } else {
                half
            }
        };
        let s0 = soc - below(soc, self.soc_min, SOC_HALF_WIDTH);
        let s1 = soc + above(soc, self.soc_max, SOC_HALF_WIDTH);
        let e0 = e - below(e, self.min_voltage_v, de);
        let e1 = e + above(e, self.max_voltage_v, de);
        let shrink = |x: f64| x - x.abs() * MARGIN - MARGIN_W;
        let usable = r > 0.0 && r.is_finite() && e0 > 0.0;
        let limits = self.limits();
        // `available_discharge` at (s₀, e₀); nothing where the box reaches an empty pack.
        let discharge_w = if usable && s0 > self.soc_min && e0 > self.min_voltage_v {
            shrink(limits.discharge(s0, e0, r, 1.0 / r, q_over_h))
        } else {
            f64::NEG_INFINITY
        };
        // The charge limit's least magnitude over the box: the current at (s₁, e₁) through the
        // source voltage e₀. Where the box reaches a full pack, only powers out of the pack (at
        // least 0) are certainly within it.
        let charge_w = if usable && s1 < self.soc_max && e1 < self.max_voltage_v {
            let i = limits.charge_current(s1, e1, r, q_over_h);
            lesser(-shrink(-limits.charge_power(e0, r, i)), 0.0)
        } else {
            0.0
        };
        Window {
            soc: [s0, s1],
            e: [e0, e1],
            r,
            discharge_w,
            charge_w,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::pack;
    use super::super::RcPair;
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]
        /// Any power the window passes, from any state in its box, the limits pass: packs with
        /// and without current, power and voltage limits, states near every edge.
        #[test]
        fn what_the_window_passes_the_limits_pass(
            soc in 0.0..1.0f64,
            r in 0.01..0.5f64,
            e_frac in 0.0..1.0f64,
            ds in -1.0..1.0f64,
            de in -1.0..1.0f64,
            p_frac in -1.5..1.5f64,
            aux in 0.0..2000.0f64,
            driving: bool,
            limits in 0u8..16,
        ) {
            let mut pk = pack([RcPair::default(); 2]);
            pk.min_voltage_v = 280.0;
            pk.max_voltage_v = if limits & 1 == 0 { 405.0 } else { f64::INFINITY };
            if limits & 2 == 0 {
                pk.max_discharge_current_a = f64::INFINITY;
                pk.max_charge_current_a = f64::INFINITY;
            }
            if limits & 4 == 0 {
                pk.max_discharge_power_w = 150_000.0;
                pk.max_charge_power_w = 60_000.0;
            }
            let e = 250.0 + 170.0 * e_frac;
            let c = Circuit { ocv_v: e, e, r, r0: r, q_over_h: pk.capacity_c };
            let w = pk.window(soc, e, r, c.q_over_h);
            prop_assert!(w.holds_circuit(soc, &c) || !e.is_finite());
            // A state anywhere in the box, its edges included.
            let within_box = |[lo, hi]: [f64; 2], x: f64, f: f64| {
                (if f < 0.0 { x + (x - lo) * f } else { x + (hi - x) * f }).clamp(lo, hi)
            };
            let soc2 = within_box(w.soc, soc, ds);
            let e2 = within_box(w.e, e, de);
            let c2 = Circuit { e: e2, ..c };
            prop_assert!(w.holds_circuit(soc2, &c2));
            // Powers across both limits, and exactly at each of the window's bounds.
            let scale = e2 * e2 / (4.0 * r);
            for p in [p_frac * scale, w.discharge_w, w.charge_w] {
                if !p.is_finite() {
                    continue;
                }
                let dc = p - aux;
                let terminal = dc + aux;
                if w.passes(terminal, driving) {
                    prop_assert!(
                        pk.within_limits(soc2, &c2, dc, aux, driving),
                        "p {terminal}, window {w:?}, soc {soc2}, e {e2}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_window_passes_ordinary_demands_and_not_the_edges() {
        // 100 Ah, 300 to 400 V, 0.1 Ω, 500 A out and 200 A in (see `tests::pack`): at SOC 0.5
        // (350 V) the box reaches 342 V (2 % and 1 V below), where 500 A gives (342 − 50)·500 =
        // 146 kW, and 200 A in (342 + 20)·200 = 72.4 kW.
        let p = pack([RcPair::default(); 2]);
        let mut s = p.initial_state(0.5);
        let c = p.circuit(&mut s, &p.constants(1.0));
        let w = p.window(0.5, c.e, c.r, c.q_over_h);
        assert!((w.discharge_w - 146_000.0).abs() < 1.0, "{w:?}");
        assert!((w.charge_w + 72_400.0).abs() < 1.0, "{w:?}");
        assert!(w.passes(100_000.0, true) && w.passes(-50_000.0, false));
        assert!(!w.passes(150_000.0, true) && !w.passes(-75_000.0, false));
        // Driving, a power below the charge limit is no matter.
        assert!(w.passes(-80_000.0, true));
        let at = |soc: f64| {
            let mut s = p.initial_state(soc);
            let c = p.circuit(&mut s, &p.constants(1.0));
            p.window(soc, c.e, c.r, c.q_over_h)
        };
        // Near empty the box reaches half way to SOC 0.05, 0.05025, where the SOC's room bounds
        // the current: 0.00025 of 100 Ah in a second is 90 A, and at 305.05 V less 7.101 V,
        // (297.949 − 9)·90 = 26.0 kW.
        let near = at(0.0505);
        assert!((near.discharge_w - 26_005.41).abs() < 0.1, "{near:?}");
        // Where R0 changes with the SOC there is no window: it would hold for one step.
        let mut over_soc = pack([RcPair::default(); 2]);
        over_soc.r0 =
            crate::table::Table1::new("t", "s", "r", vec![0.0, 1.0], vec![0.2, 0.1]).unwrap();
        let mut s = over_soc.initial_state(0.5);
        let c = over_soc.circuit(&mut s, &over_soc.constants(1.0));
        let none = over_soc.window(0.5, c.e, c.r, c.q_over_h);
        assert!(
            !none.holds_circuit(0.5, &c) && !none.passes(0.0, true) && !none.passes(0.0, false)
        );
        // At the window's edges nothing drawn passes, or nothing put in.
        assert!(!at(0.05).passes(1.0, true));
        assert!(!at(0.95).passes(-1.0, false) && at(0.95).passes(0.0, false));
    }
}
