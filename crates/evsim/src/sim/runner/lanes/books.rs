//! The books of a step along the trace in every lane at once: `totals::book_drive` and
//! `totals::book_pack`, a run a lane.

use super::kernel::Constants;
use super::v::{Avx, V};
use super::LANES;
use crate::components::battery::PackFlows;
use crate::lane::{Lane as _, Mask as _};
use crate::sim::runner::totals::{at, book_drive, book_pack, DriveFigures, Totals, PARTS};
use crate::vehicle::chain::Chain;

/// The lanes' sums (those a step along the trace adds to; see `Totals`), in their parts.
pub(super) struct Sums {
    parts: [[V; at::SUMS]; PARTS],
    regen_motor: [usize; LANES],
    /// The part the next step adds to: the same in every lane, whose runs have all taken the
    /// steps before the group's first.
    q: usize,
}

impl Sums {
    /// The lanes' totals, one value per lane per sum and part.
    pub(super) fn of(avx: Avx, totals: &[Totals; LANES]) -> Self {
        Sums {
            parts: std::array::from_fn(|q| {
                std::array::from_fn(|at| avx.each(|l| totals[l].parts[q][at]))
            }),
            regen_motor: [0; LANES],
            q: totals[0].part(),
        }
    }

    /// Writes the sums back into the lanes' totals.
    pub(super) fn put(&self, totals: &mut [Totals; LANES]) {
        for (l, t) in totals.iter_mut().enumerate() {
            for (q, part) in self.parts.iter().enumerate() {
                for (at, sum) in part.iter().enumerate() {
                    t.parts[q][at] = sum.get(l);
                }
            }
            t.limits.regen_motor += self.regen_motor[l];
        }
    }

    /// Books a step of length `k.h` at mean speed `vm` (as `Runner::book`): `electrical` is
    /// the motor's electrical power, `dc` the inverter's, `f` the pack's flows.
    #[inline(always)]
    pub(super) fn book(
        &mut self,
        k: &Constants,
        vm: f64,
        c: &Chain<V>,
        electrical: V,
        dc: V,
        f: &PackFlows<V>,
    ) {
        let q = self.q % PARTS;
        self.q = (q + 1) % PARTS;
        if c.regen_limited.any() {
            for l in 0..LANES {
                self.regen_motor[l] += usize::from(c.regen_limited.get(l));
            }
        }
        let (s, h) = (&mut self.parts[q], k.pack.h);
        let zero = h.avx().splat(0.0);
        let d = DriveFigures {
            h,
            v_mean: h.avx().splat(vm),
            aero: c.k.aero,
            rolling: c.k.rolling,
            grade: c.k.grade,
            inertia: c.k.inertia,
            wheel: c.k.wheel,
            friction: c.friction,
            shaft: c.torque * c.k.motor_speed,
            electrical,
            magnetic: zero,
            dc,
            aux: k.aux_w,
        };
        book_drive(s, &d);
        book_pack(s, h, f);
    }
}
