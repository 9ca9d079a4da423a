//! The books of a step along the trace in every lane at once: the sums of `Totals::book_drive`
//! and `Totals::book_pack`, one value per lane per sum, in the same order of operations.

use super::kernel::{Chain, Constants, Flows};
use super::v::{Avx, V};
use super::LANES;
use crate::sim::runner::totals::Totals;

/// The lanes' sums (those a step along the trace adds to; see `Totals`).
pub(super) struct Sums {
    sum: [V; 21],
    regen_motor: [usize; LANES],
}

// Where each sum sits in `Sums::sum`.
const AERO: usize = 0;
const ROLLING: usize = 1;
const GRADE: usize = 2;
const KINETIC: usize = 3;
const DRIVELINE: usize = 4;
const MOTOR: usize = 5;
const INVERTER: usize = 6;
const AUX: usize = 7;
const FRICTION: usize = 8;
const WHEEL_POS: usize = 9;
const WHEEL_NEG: usize = 10;
const DISTANCE: usize = 11;
const R0: usize = 12;
const RC: usize = 13;
const RC_STORED: usize = 14;
const CHEM_OUT: usize = 15;
const CHEM_IN: usize = 16;
const TERMINAL_OUT: usize = 17;
const REGEN: usize = 18;
const I_MAX: usize = 19;
const I_MIN: usize = 20;

/// A sum's field in `Totals`, by its place in `Sums::sum`, and the voltage range apart.
macro_rules! fields {
    ($t:ident, $f:ident) => {
        $f!(AERO, $t.acc.aero_j);
        $f!(ROLLING, $t.acc.rolling_j);
        $f!(GRADE, $t.acc.grade_j);
        $f!(KINETIC, $t.acc.kinetic_j);
        $f!(DRIVELINE, $t.acc.driveline_j);
        $f!(MOTOR, $t.acc.motor_j);
        $f!(INVERTER, $t.acc.inverter_j);
        $f!(AUX, $t.acc.aux_j);
        $f!(FRICTION, $t.acc.friction_brake_j);
        $f!(WHEEL_POS, $t.wheel_pos);
        $f!(WHEEL_NEG, $t.wheel_neg);
        $f!(DISTANCE, $t.distance);
        $f!(R0, $t.acc.battery_r0_j);
        $f!(RC, $t.acc.battery_rc_j);
        $f!(RC_STORED, $t.acc.battery_rc_stored_j);
        $f!(CHEM_OUT, $t.acc.battery_chemical_out_j);
        $f!(CHEM_IN, $t.acc.battery_chemical_in_j);
        $f!(TERMINAL_OUT, $t.terminal_out);
        $f!(REGEN, $t.regen);
        $f!(I_MAX, $t.i_range[0]);
        $f!(I_MIN, $t.i_range[1]);
    };
}

impl Sums {
    /// The lanes' totals, one value per lane per sum; the voltage ranges in `v_range`.
    pub(super) fn of(avx: Avx, totals: &[Totals; LANES], v_range: &mut [V; 2]) -> Self {
        let mut sum = [[0.0; LANES]; 21];
        let mut range = [[0.0; LANES]; 2];
        for (l, t) in totals.iter().enumerate() {
            macro_rules! get {
                ($i:expr, $field:expr) => {
                    sum[$i][l] = $field
                };
            }
            fields!(t, get);
            range[0][l] = t.v_range[0];
            range[1][l] = t.v_range[1];
        }
        *v_range = range.map(|x| avx.lanes(x));
        Sums {
            sum: sum.map(|x| avx.lanes(x)),
            regen_motor: [0; LANES],
        }
    }

    /// Writes the sums back into the lanes' totals.
    pub(super) fn put(&self, totals: &mut [Totals; LANES], v_range: &[V; 2]) {
        for (l, t) in totals.iter_mut().enumerate() {
            macro_rules! put {
                ($i:expr, $field:expr) => {
                    $field = self.sum[$i].get(l)
                };
            }
            fields!(t, put);
            t.v_range = [v_range[0].get(l), v_range[1].get(l)];
            t.limits.regen_motor += self.regen_motor[l];
        }
    }

    /// Books a step of length `h` at mean speed `vm` (as `Totals::book_drive` and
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
        v_range: &mut [V; 2],
    ) {
        let s = &mut self.sum;
        let h = k.h;
        let vh = vm * h;
        let zero = k.avx.splat(0.0);
        let shaft = c.torque * c.motor_speed;
        if c.regen_limited.any() {
            for l in 0..LANES {
                self.regen_motor[l] += usize::from(c.regen_limited.get(l));
            }
        }
        s[AERO] = s[AERO] + c.aero * vh;
        s[ROLLING] = s[ROLLING] + c.rolling * vh;
        s[GRADE] = s[GRADE] + c.grade * vh;
        s[KINETIC] = s[KINETIC] + c.inertia * vh;
        s[DRIVELINE] = s[DRIVELINE] + (shaft - (c.wheel - c.friction)) * h;
        s[MOTOR] = s[MOTOR] + (electrical - shaft) * h;
        s[INVERTER] = s[INVERTER] + (dc - electrical) * h;
        s[AUX] = s[AUX] + k.aux_w * h;
        s[FRICTION] = s[FRICTION] - c.friction * h;
        let wheel = c.wheel * h;
        let pos = wheel.ge(zero);
        s[WHEEL_POS] = pos.select(s[WHEEL_POS] + wheel, s[WHEEL_POS]);
        s[WHEEL_NEG] = pos.select(s[WHEEL_NEG], s[WHEEL_NEG] + wheel);
        s[DISTANCE] = s[DISTANCE] + vh;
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
        v_range[0] = v.gt(v_range[0]).select(v, v_range[0]);
        v_range[1] = v.lt(v_range[1]).select(v, v_range[1]);
    }
}
