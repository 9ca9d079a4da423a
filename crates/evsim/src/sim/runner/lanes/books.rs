//! The books of a step along the trace in every lane at once: `totals::book_drive` and
//! `totals::book_pack`, a run a lane.

use super::step::Vehicles;
use crate::components::battery::PackFlows;
use crate::lane::{Mask, Wide};
use crate::sim::runner::totals::{at, book_drive, book_pack, DriveFigures, Totals, PARTS};
use crate::vehicle::chain::Chain;

/// The lanes' sums (those a step along the trace adds to; see `Totals`), in their parts.
pub(super) struct Sums<L, const N: usize> {
    parts: [[L; at::SUMS]; PARTS],
    regen_motor: [usize; N],
    /// The part the next step adds to: the same in every lane, whose runs have all taken the
    /// steps before the group's first.
    q: usize,
}

impl<L: Wide<N>, const N: usize> Sums<L, N> {
    /// The lanes' totals, one value per lane per sum and part.
    pub(super) fn of(p: L::Proof, totals: &[Totals; N]) -> Self {
        Sums {
            parts: std::array::from_fn(|q| {
                std::array::from_fn(|at| L::each(p, |l| totals[l].parts[q][at]))
            }),
            regen_motor: [0; N],
            q: totals[0].part(),
        }
    }

    /// Writes the sums back into the lanes' totals.
    pub(super) fn put(&self, totals: &mut [Totals; N]) {
        for (l, t) in totals.iter_mut().enumerate() {
            for (q, part) in self.parts.iter().enumerate() {
                for (at, sum) in part.iter().enumerate() {
                    t.parts[q][at] = sum.lane(l);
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
        k: &Vehicles<L, N>,
        vm: f64,
        c: &Chain<L>,
        electrical: L,
        dc: L,
        f: &PackFlows<L>,
    ) {
        let q = self.q % PARTS;
        self.q = (q + 1) % PARTS;
        if c.regen_limited.any() {
            for (l, limited) in L::mask_to_array(c.regen_limited).into_iter().enumerate() {
                self.regen_motor[l] += usize::from(limited);
            }
        }
        let (s, h) = (&mut self.parts[q], k.pack.h);
        let zero = h.like(0.0);
        let d = DriveFigures {
            h,
            v_mean: h.like(vm),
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
