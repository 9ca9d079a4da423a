//! The books of a step along the trace in every lane at once: the sums of `Totals::book_drive`
//! and `Totals::book_pack`, one value per lane per sum and part, in the same order of
//! operations.

use super::kernel::{Chain, Constants, Flows};
use super::v::{Avx, V};
use super::LANES;
use crate::lane::{Lane as _, Mask as _};
use crate::sim::runner::totals::at::*;
use crate::sim::runner::totals::{at, Totals, PARTS};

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
                std::array::from_fn(|at| avx.each(|l| totals[l].parts[at][q]))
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
                    t.parts[at][q] = sum.get(l);
                }
            }
            t.limits.regen_motor += self.regen_motor[l];
        }
    }

    /// Books a step of length `k.h` at mean speed `vm` (as `Totals::book_drive` and
    /// `Totals::book_pack`): `electrical` is the motor's electrical power, `dc` the inverter's.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn book(
        &mut self,
        k: &Constants,
        vm: f64,
        c: &Chain,
        electrical: V,
        dc: V,
        current: V,
        f: &Flows,
    ) {
        let q = self.q % PARTS;
        self.q = (q + 1) % PARTS;
        if c.regen_limited.any() {
            for l in 0..LANES {
                self.regen_motor[l] += usize::from(c.regen_limited.get(l));
            }
        }
        let (s, h) = (&mut self.parts[q], k.h);
        book_drive(s, h, vm * h, k.aux_w, c, electrical, dc);
        book_pack(s, h, current, f);
    }
}

/// Adds the drive train's part of a step of length `h` at `vh` metres (mean speed times `h`) to
/// one part of the sums, one value per lane, as `Totals::book_drive` adds to its: with the
/// auxiliaries (`aux_w`, W) served in full, the chain `c`, the motor's electrical power and the
/// inverter's DC-side power. The sweep's lanes add a case a lane; a block's books
/// (`x4::rows`) four steps of one run, a step and a part a lane.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn book_drive(
    s: &mut [V; at::SUMS],
    h: V,
    vh: V,
    aux_w: V,
    c: &Chain,
    electrical: V,
    dc: V,
) {
    let zero = h.avx().splat(0.0);
    let shaft = c.torque * c.motor_speed;
    s[AERO] = s[AERO] + c.aero * vh;
    s[ROLLING] = s[ROLLING] + c.rolling * vh;
    s[GRADE] = s[GRADE] + c.grade * vh;
    s[KINETIC] = s[KINETIC] + c.inertia * vh;
    s[DRIVELINE] = s[DRIVELINE] + (shaft - (c.wheel - c.friction)) * h;
    s[MOTOR] = s[MOTOR] + (electrical - shaft) * h;
    s[INVERTER] = s[INVERTER] + (dc - electrical) * h;
    s[AUX] = s[AUX] + aux_w * h;
    s[FRICTION] = s[FRICTION] - c.friction * h;
    let wheel = c.wheel * h;
    let pos = wheel.ge(zero);
    s[WHEEL_POS] = pos.select(s[WHEEL_POS] + wheel, s[WHEEL_POS]);
    s[WHEEL_NEG] = pos.select(s[WHEEL_NEG], s[WHEEL_NEG] + wheel);
    s[DISTANCE] = s[DISTANCE] + vh;
}

/// Adds the battery's part of a step of length `h` to one part of the sums, one value per lane,
/// as `Totals::book_pack` adds to its: the current and the pack's flows.
#[inline(always)]
pub(super) fn book_pack(s: &mut [V; at::SUMS], h: V, current: V, f: &Flows) {
    let zero = h.avx().splat(0.0);
    s[R0] = s[R0] + f.r0_loss_j;
    s[RC] = s[RC] + f.rc_loss_j;
    s[RC_STORED] = s[RC_STORED] + f.rc_stored_j;
    let out = f.chemical_j.ge(zero);
    s[CHEM_OUT] = out.select(s[CHEM_OUT] + f.chemical_j, s[CHEM_OUT]);
    s[CHEM_IN] = out.select(s[CHEM_IN], s[CHEM_IN] + f.chemical_j);
    let out = f.power_w.ge(zero);
    let energy = f.power_w * h;
    s[TERMINAL_OUT] = out.select(s[TERMINAL_OUT] + energy, s[TERMINAL_OUT]);
    s[REGEN] = out.select(s[REGEN], s[REGEN] + energy);
    s[I_MAX] = current.gt(s[I_MAX]).select(current, s[I_MAX]);
    s[I_MIN] = current.lt(s[I_MIN]).select(current, s[I_MIN]);
    let v = f.terminal_v;
    s[V_MAX] = v.gt(s[V_MAX]).select(v, s[V_MAX]);
    s[V_MIN] = v.lt(s[V_MIN]).select(v, s[V_MIN]);
}
