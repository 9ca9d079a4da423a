//! Each lane's battery window (`components::battery::Window`): a step whose demand every lane's
//! window passes is within every lane's limits, and the lanes skip working them out.

use super::v::{Avx, M, V};
use super::{Lane, LANES};
use crate::components::battery::Window;
use crate::lane::{Lane as _, Mask as _};

/// The lanes' windows, one number per lane per figure.
pub(super) struct Windows {
    soc: [V; 2],
    e: [V; 2],
    r: V,
    discharge_w: V,
    charge_w: V,
}

impl Windows {
    /// The lanes' windows, lane `l`'s from `w[l]`.
    fn of(avx: Avx, w: &[Window; LANES]) -> Self {
        Windows {
            soc: [avx.each(|l| w[l].soc[0]), avx.each(|l| w[l].soc[1])],
            e: [avx.each(|l| w[l].e[0]), avx.each(|l| w[l].e[1])],
            r: avx.each(|l| w[l].r),
            discharge_w: avx.each(|l| w[l].discharge_w),
            charge_w: avx.each(|l| w[l].charge_w),
        }
    }

    /// Lane `l`'s window.
    fn lane(&self, l: usize) -> Window {
        Window {
            soc: self.soc.map(|x| x.get(l)),
            e: self.e.map(|x| x.get(l)),
            r: self.r.get(l),
            discharge_w: self.discharge_w.get(l),
            charge_w: self.charge_w.get(l),
        }
    }

    /// Windows that hold for no state.
    pub(super) fn none(avx: Avx) -> Self {
        Self::of(avx, &[Window::NONE; LANES])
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
        let w = std::array::from_fn(|l| {
            if held.get(l) {
                self.lane(l)
            } else {
                lanes[l]
                    .pack
                    .window(soc.get(l), e.get(l), r.get(l), q_over_h[l])
            }
        });
        *self = Self::of(soc.avx(), &w);
    }
}
