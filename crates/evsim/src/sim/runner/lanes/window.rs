//! Each lane's battery window (`components::battery::Window`): a step whose demand every lane's
//! window passes is within every lane's limits, and the lanes skip working them out.

use super::v::{Avx, M, V};
use super::{Lane, LANES};
use crate::components::battery::{Circuit, Window};

/// The lanes' windows, one number per lane per figure.
pub(super) struct Windows {
    soc: [V; 2],
    e: [V; 2],
    r: V,
    discharge_w: V,
    charge_w: V,
}

impl Windows {
    /// Windows that hold for no state.
    pub(super) fn none(avx: Avx) -> Self {
        let w = Window::NONE;
        Windows {
            soc: w.soc.map(|x| avx.splat(x)),
            e: w.e.map(|x| avx.splat(x)),
            r: avx.splat(w.r),
            discharge_w: avx.splat(w.discharge_w),
            charge_w: avx.splat(w.charge_w),
        }
    }

    /// Whether each lane's state (SOC `soc`, source voltage `e`, resistance `r`) lies in its box.
    #[inline(always)]
    pub(super) fn holds(&self, soc: V, e: V, r: V) -> M {
        self.soc[0].le(soc) & soc.le(self.soc[1]) & self.e[0].le(e) & e.le(self.e[1]) & r.eq(self.r)
    }

    /// Whether each lane's terminal power `p` is certainly within its limits from its box
    /// (`Window::passes`).
    #[inline(always)]
    pub(super) fn passes(&self, p: V, driving: M) -> M {
        p.le(self.discharge_w) & (driving | p.ge(self.charge_w))
    }

    /// New windows around the lanes' states for the lanes where `held` is false.
    #[cold]
    #[inline(never)]
    pub(super) fn refill(
        &mut self,
        lanes: &[Lane<'_>; LANES],
        q_over_h: &[f64; LANES],
        soc: V,
        e: V,
        r: V,
        held: M,
    ) {
        let avx = soc.avx();
        let old = [self.soc[0], self.soc[1], self.e[0], self.e[1], self.r];
        let old = old.map(|x| x.to_array());
        let (old_d, old_c) = (self.discharge_w.to_array(), self.charge_w.to_array());
        let w: [Window; LANES] = std::array::from_fn(|l| {
            if held.get(l) {
                Window {
                    soc: [old[0][l], old[1][l]],
                    e: [old[2][l], old[3][l]],
                    r: old[4][l],
                    discharge_w: old_d[l],
                    charge_w: old_c[l],
                }
            } else {
                let c = Circuit {
                    ocv_v: e.get(l),
                    e: e.get(l),
                    r: r.get(l),
                    r0: r.get(l),
                    q_over_h: q_over_h[l],
                };
                lanes[l].pack.window(soc.get(l), &c)
            }
        });
        *self = Windows {
            soc: [avx.each(|l| w[l].soc[0]), avx.each(|l| w[l].soc[1])],
            e: [avx.each(|l| w[l].e[0]), avx.each(|l| w[l].e[1])],
            r: avx.each(|l| w[l].r),
            discharge_w: avx.each(|l| w[l].discharge_w),
            charge_w: avx.each(|l| w[l].charge_w),
        };
    }
}
