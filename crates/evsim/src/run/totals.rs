//! What a vehicle run adds up step by step: the ledger, the summary's energies and statistics,
//! and how often each limit bound.
//!
//! Each sum along the trace is kept in [`PARTS`] parts: the run's `k`-th step (counting from 0)
//! adds to part `k mod 4`, and the run's figure is `(p₀ + p₁) + (p₂ + p₃)` (for the extremes,
//! the greatest or least of the parts). Every path adds each step to the same part, with the
//! same operations, in step order within the part: `Runner::book` one step at a time, the block
//! path four steps to a vector instruction (a step a lane). So
//! a figure does not depend on which path took which step, and the block's books need not wait
//! on one another from step to step.

use crate::components::battery::PackFlows;
use crate::lane::Lane;
use crate::results::ledger::VehicleAccumulator;
use crate::results::vehicle::LimitCounts;

/// The parts each sum is kept in.
pub(crate) const PARTS: usize = 4;

/// Where each sum sits in [`Totals::parts`]: energies in J, distance in m, current in A,
/// voltage in V.
pub(crate) mod at {
    pub(crate) const AERO: usize = 0;
    pub(crate) const ROLLING: usize = 1;
    pub(crate) const GRADE: usize = 2;
    pub(crate) const KINETIC: usize = 3;
    pub(crate) const DRIVELINE: usize = 4;
    pub(crate) const MOTOR: usize = 5;
    pub(crate) const INVERTER: usize = 6;
    pub(crate) const AUX: usize = 7;
    pub(crate) const FRICTION: usize = 8;
    /// Wheel energy driving (≥ 0) and braking (≤ 0).
    pub(crate) const WHEEL_POS: usize = 9;
    pub(crate) const WHEEL_NEG: usize = 10;
    pub(crate) const DISTANCE: usize = 11;
    pub(crate) const R0: usize = 12;
    pub(crate) const RC: usize = 13;
    pub(crate) const RC_STORED: usize = 14;
    pub(crate) const CHEM_OUT: usize = 15;
    pub(crate) const CHEM_IN: usize = 16;
    /// Battery terminal energy out (≥ 0) and in (≤ 0).
    pub(crate) const TERMINAL_OUT: usize = 17;
    pub(crate) const REGEN: usize = 18;
    /// The energies above end here: the rest are extremes.
    pub(crate) const ENERGIES: usize = 19;
    /// Highest and lowest battery current and terminal voltage.
    pub(crate) const I_MAX: usize = 19;
    pub(crate) const I_MIN: usize = 20;
    pub(crate) const V_MAX: usize = 21;
    pub(crate) const V_MIN: usize = 22;
    /// A hybrid's fuel, J (its pack's energies are in the slots above).
    pub(crate) const FUEL: usize = 23;
    pub(crate) const SUMS: usize = 24;
}

/// The running sums of a vehicle run.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Totals {
    /// The sums along the trace in their parts (see the module's notes): part `q`'s sums,
    /// by [`at`].
    pub(crate) parts: [[f64; at::SUMS]; PARTS],
    /// What only `Runner::book` adds to, one step at a time: the DC machine's magnetic
    /// energy, J; the auxiliary energy the pack could not serve, J; the largest shortfall behind
    /// the trace, m/s, and the time more than 0.1 km/h behind, s.
    pub(crate) motor_magnetic: f64,
    pub(crate) aux_unserved: f64,
    pub(crate) miss_max: f64,
    pub(crate) miss_time: f64,
    pub(crate) limits: LimitCounts,
    /// Steps booked: the next step adds to part `steps mod 4`.
    pub(crate) steps: usize,
}

impl Totals {
    pub(crate) fn new() -> Self {
        let mut part = [0.0; at::SUMS];
        part[at::I_MAX] = f64::NEG_INFINITY;
        part[at::V_MAX] = f64::NEG_INFINITY;
        part[at::I_MIN] = f64::INFINITY;
        part[at::V_MIN] = f64::INFINITY;
        let parts = [part; PARTS];
        Self {
            parts,
            motor_magnetic: 0.0,
            aux_unserved: 0.0,
            miss_max: 0.0,
            miss_time: 0.0,
            limits: LimitCounts::default(),
            steps: 0,
        }
    }

    /// Books a step's shortfall behind the trace (m/s) over its length `h` (s): the largest,
    /// and the time more than 0.1 km/h behind.
    #[inline(always)]
    pub(crate) fn book_shortfall(&mut self, shortfall: f64, h: f64) {
        if shortfall > self.miss_max {
            self.miss_max = shortfall;
        }
        if shortfall > 0.1 / 3.6 {
            self.miss_time += h;
        }
    }

    /// A sum's figure for the run: `(p₀ + p₁) + (p₂ + p₃)`.
    pub(crate) fn sum(&self, at: usize) -> f64 {
        let p = self.sum_parts(at);
        (p[0] + p[1]) + (p[2] + p[3])
    }

    /// A sum's parts.
    fn sum_parts(&self, at: usize) -> [f64; PARTS] {
        self.parts.map(|p| p[at])
    }

    /// The highest current and voltage, and the lowest, over the run's steps:
    /// `[[i_max, i_min], [v_max, v_min]]`.
    pub(crate) fn ranges(&self) -> [[f64; 2]; 2] {
        // The first part's, then each later part's where it lies beyond (as a step's own
        // figure replaces the part's only where it lies beyond).
        let greatest = |at: usize| {
            let p = &self.sum_parts(at);
            p[1..].iter().fold(p[0], |m, &x| if x > m { x } else { m })
        };
        let least = |at: usize| {
            let p = &self.sum_parts(at);
            p[1..].iter().fold(p[0], |m, &x| if x < m { x } else { m })
        };
        [
            [greatest(at::I_MAX), least(at::I_MIN)],
            [greatest(at::V_MAX), least(at::V_MIN)],
        ]
    }

    /// The ledger's sums.
    pub(crate) fn accumulator(&self) -> VehicleAccumulator {
        let s = |at| self.sum(at);
        VehicleAccumulator {
            aero_j: s(at::AERO),
            rolling_j: s(at::ROLLING),
            grade_j: s(at::GRADE),
            kinetic_j: s(at::KINETIC),
            driveline_j: s(at::DRIVELINE),
            motor_j: s(at::MOTOR),
            motor_magnetic_j: self.motor_magnetic,
            inverter_j: s(at::INVERTER),
            aux_j: s(at::AUX),
            friction_brake_j: s(at::FRICTION),
            battery_r0_j: s(at::R0),
            battery_rc_j: s(at::RC),
            battery_rc_stored_j: s(at::RC_STORED),
            battery_chemical_out_j: s(at::CHEM_OUT),
            battery_chemical_in_j: s(at::CHEM_IN),
        }
    }

    /// Whether every sum is finite. Every figure of a step feeds one of them (the tractive force
    /// its parts, the current the chemical energy), so a NaN or infinity anywhere shows in one.
    /// (Each tested on its own, which runs several to an instruction, where their plain sum
    /// would wait on each addition in turn: the block path asks twice a block.)
    #[inline]
    pub(crate) fn is_finite(&self) -> bool {
        /// Which of the parts' numbers, one after the other, are energies.
        const ENERGY: [bool; PARTS * at::SUMS] = {
            let mut energy = [false; PARTS * at::SUMS];
            let mut i = 0;
            while i < energy.len() {
                energy[i] = i % at::SUMS < at::ENERGIES || i % at::SUMS == at::FUEL;
                i += 1;
            }
            energy
        };
        let parts = self.parts.as_flattened().iter().zip(&ENERGY);
        parts.fold(self.motor_magnetic.is_finite(), |all, (x, &energy)| {
            all & (x.is_finite() | !energy)
        })
    }
}

/// What the books take of a step, up to the inverter, a value per lane (see `Runner::book`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct DriveFigures<L> {
    /// Step length, s, and mean speed, m/s.
    pub h: L,
    pub v_mean: L,
    /// Road-load forces and the inertial force, N.
    pub aero: L,
    pub rolling: L,
    pub grade: L,
    pub inertia: L,
    /// Wheel power and friction-brake power at the wheels (≤ 0), W.
    pub wheel: L,
    pub friction: L,
    /// The motor's shaft power, its electrical power, the rate its magnetic energy changes
    /// (the DC machine's; 0 for a map motor) and the inverter's DC-side power, W.
    pub shaft: L,
    pub electrical: L,
    pub magnetic: L,
    pub dc: L,
    /// The auxiliaries' power served, W.
    pub aux: L,
}

/// Adds the drive train's part of a step to one part of the sums (`s`, by [`at`]), a value per
/// lane: every path's books (`Runner::book` one step at a time, a block's four steps a lane and
/// a part each).
#[inline(always)]
pub(crate) fn book_drive<L: Lane>(s: &mut [L; at::SUMS], d: &DriveFigures<L>) {
    use at::*;
    let (h, vh) = (d.h, d.v_mean * d.h);
    s[AERO] = s[AERO] + d.aero * vh;
    s[ROLLING] = s[ROLLING] + d.rolling * vh;
    s[GRADE] = s[GRADE] + d.grade * vh;
    s[KINETIC] = s[KINETIC] + d.inertia * vh;
    s[DRIVELINE] = s[DRIVELINE] + (d.shaft - (d.wheel - d.friction)) * h;
    s[MOTOR] = s[MOTOR] + (d.electrical - d.shaft - d.magnetic) * h;
    s[INVERTER] = s[INVERTER] + (d.dc - d.electrical) * h;
    s[AUX] = s[AUX] + d.aux * h;
    s[FRICTION] = s[FRICTION] - d.friction * h;
    let wheel = d.wheel * h;
    let pos = wheel.ge(h.like(0.0));
    s[WHEEL_POS] = L::select(pos, s[WHEEL_POS] + wheel, s[WHEEL_POS]);
    s[WHEEL_NEG] = L::select(pos, s[WHEEL_NEG], s[WHEEL_NEG] + wheel);
    s[DISTANCE] = s[DISTANCE] + vh;
}

/// Adds the battery's part of a step of length `h` (its flows `f`) to one part of the sums, a
/// value per lane, as [`book_drive`] adds the drive train's.
#[inline(always)]
pub(crate) fn book_pack<L: Lane>(s: &mut [L; at::SUMS], h: L, f: &PackFlows<L>) {
    use at::*;
    let zero = h.like(0.0);
    s[R0] = s[R0] + f.r0_loss_j;
    s[RC] = s[RC] + f.rc_loss_j;
    s[RC_STORED] = s[RC_STORED] + f.rc_stored_j;
    let out = f.chemical_j.ge(zero);
    s[CHEM_OUT] = L::select(out, s[CHEM_OUT] + f.chemical_j, s[CHEM_OUT]);
    s[CHEM_IN] = L::select(out, s[CHEM_IN], s[CHEM_IN] + f.chemical_j);
    let out = f.power_w.ge(zero);
    let energy = f.power_w * h;
    s[TERMINAL_OUT] = L::select(out, s[TERMINAL_OUT] + energy, s[TERMINAL_OUT]);
    s[REGEN] = L::select(out, s[REGEN], s[REGEN] + energy);
    let (i, v) = (f.current_a, f.terminal_v);
    s[I_MAX] = L::select(i.gt(s[I_MAX]), i, s[I_MAX]);
    s[I_MIN] = L::select(i.lt(s[I_MIN]), i, s[I_MIN]);
    s[V_MAX] = L::select(v.gt(s[V_MAX]), v, s[V_MAX]);
    s[V_MIN] = L::select(v.lt(s[V_MIN]), v, s[V_MIN]);
}
