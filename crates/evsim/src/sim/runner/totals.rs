//! What a vehicle run adds up step by step: the ledger, the summary's energies and statistics,
//! and how often each limit bound.
//!
//! Each sum along the trace is kept in [`PARTS`] parts: the run's `k`-th step (counting from 0)
//! adds to part `k mod 4`, and the run's figure is `(p₀ + p₁) + (p₂ + p₃)` (for the extremes,
//! the greatest or least of the parts). Every path adds each step to the same part, with the
//! same operations, in step order within the part: `Runner::book` one step at a time, the block
//! path four steps to a vector instruction (a step a lane), the sweep's lanes a case a lane. So
//! a figure does not depend on which path took which step, and the block's books need not wait
//! on one another from step to step.

use crate::components::battery::PackFlows;
use crate::ledger::VehicleAccumulator;
use crate::output::vehicle::LimitCounts;

/// The parts each sum is kept in.
pub(super) const PARTS: usize = 4;

/// Where each sum sits in [`Totals::parts`]: energies in J, distance in m, current in A,
/// voltage in V.
pub(super) mod at {
    pub(in crate::sim::runner) const AERO: usize = 0;
    pub(in crate::sim::runner) const ROLLING: usize = 1;
    pub(in crate::sim::runner) const GRADE: usize = 2;
    pub(in crate::sim::runner) const KINETIC: usize = 3;
    pub(in crate::sim::runner) const DRIVELINE: usize = 4;
    pub(in crate::sim::runner) const MOTOR: usize = 5;
    pub(in crate::sim::runner) const INVERTER: usize = 6;
    pub(in crate::sim::runner) const AUX: usize = 7;
    pub(in crate::sim::runner) const FRICTION: usize = 8;
    /// Wheel energy driving (≥ 0) and braking (≤ 0).
    pub(in crate::sim::runner) const WHEEL_POS: usize = 9;
    pub(in crate::sim::runner) const WHEEL_NEG: usize = 10;
    pub(in crate::sim::runner) const DISTANCE: usize = 11;
    pub(in crate::sim::runner) const R0: usize = 12;
    pub(in crate::sim::runner) const RC: usize = 13;
    pub(in crate::sim::runner) const RC_STORED: usize = 14;
    pub(in crate::sim::runner) const CHEM_OUT: usize = 15;
    pub(in crate::sim::runner) const CHEM_IN: usize = 16;
    /// Battery terminal energy out (≥ 0) and in (≤ 0).
    pub(in crate::sim::runner) const TERMINAL_OUT: usize = 17;
    pub(in crate::sim::runner) const REGEN: usize = 18;
    /// The energies above end here: the rest are extremes.
    pub(in crate::sim::runner) const ENERGIES: usize = 19;
    /// Highest and lowest battery current and terminal voltage.
    pub(in crate::sim::runner) const I_MAX: usize = 19;
    pub(in crate::sim::runner) const I_MIN: usize = 20;
    pub(in crate::sim::runner) const V_MAX: usize = 21;
    pub(in crate::sim::runner) const V_MIN: usize = 22;
    pub(in crate::sim::runner) const SUMS: usize = 23;
}

/// The running sums of a vehicle run.
#[derive(Debug, Clone, Copy)]
pub(super) struct Totals {
    /// The sums along the trace, each in its parts (see the module's notes), by [`at`].
    pub(super) parts: [[f64; PARTS]; at::SUMS],
    /// What only `Runner::book` adds to, one step at a time: the DC machine's magnetic
    /// energy, J; the auxiliary energy the pack could not serve, J; the largest shortfall behind
    /// the trace, m/s, and the time more than 0.1 km/h behind, s.
    pub(super) motor_magnetic: f64,
    pub(super) aux_unserved: f64,
    pub(super) miss_max: f64,
    pub(super) miss_time: f64,
    pub(super) limits: LimitCounts,
    /// Steps booked: the next step adds to part `steps mod 4`.
    pub(super) steps: usize,
}

impl Totals {
    pub(super) fn new() -> Self {
        let mut parts = [[0.0; PARTS]; at::SUMS];
        parts[at::I_MAX] = [f64::NEG_INFINITY; PARTS];
        parts[at::V_MAX] = [f64::NEG_INFINITY; PARTS];
        parts[at::I_MIN] = [f64::INFINITY; PARTS];
        parts[at::V_MIN] = [f64::INFINITY; PARTS];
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

    /// The part the next step adds to.
    #[inline(always)]
    pub(super) fn part(&self) -> usize {
        self.steps % PARTS
    }

    /// A sum's figure for the run: `(p₀ + p₁) + (p₂ + p₃)`.
    pub(super) fn sum(&self, at: usize) -> f64 {
        let p = &self.parts[at];
        (p[0] + p[1]) + (p[2] + p[3])
    }

    /// The highest current and voltage, and the lowest, over the run's steps:
    /// `[[i_max, i_min], [v_max, v_min]]`.
    pub(super) fn ranges(&self) -> [[f64; 2]; 2] {
        // The first part's, then each later part's where it lies beyond (as a step's own
        // figure replaces the part's only where it lies beyond).
        let greatest = |at: usize| {
            let p = &self.parts[at];
            p[1..].iter().fold(p[0], |m, &x| if x > m { x } else { m })
        };
        let least = |at: usize| {
            let p = &self.parts[at];
            p[1..].iter().fold(p[0], |m, &x| if x < m { x } else { m })
        };
        [
            [greatest(at::I_MAX), least(at::I_MIN)],
            [greatest(at::V_MAX), least(at::V_MIN)],
        ]
    }

    /// The ledger's sums.
    pub(super) fn accumulator(&self) -> VehicleAccumulator {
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
    pub(super) fn is_finite(&self) -> bool {
        let energies = self.parts[..at::ENERGIES].iter().flatten();
        energies.fold(self.motor_magnetic.is_finite(), |all, x| {
            all & x.is_finite()
        })
    }
}

/// What the books take of a step along the trace, up to the inverter (see `Runner::book`).
#[derive(Debug, Clone, Copy)]
pub(super) struct DriveFigures {
    /// Step length, s, and mean speed, m/s.
    pub h: f64,
    pub v_mean: f64,
    /// Road-load forces and the inertial force, N.
    pub aero: f64,
    pub rolling: f64,
    pub grade: f64,
    pub inertia: f64,
    /// Wheel power and friction-brake power at the wheels (≤ 0), W.
    pub wheel: f64,
    pub friction: f64,
    /// Motor torque, N·m, and speed, rad/s.
    pub torque: f64,
    pub motor_speed: f64,
    /// The motor's electrical power and the inverter's DC-side power, W.
    pub electrical: f64,
    pub dc: f64,
}

impl Totals {
    /// Books the drive train's part of a step along the trace in part `q`, with the
    /// auxiliaries (`aux`, W) served in full, as `Runner::book` does: the same sums with the
    /// same operations.
    #[inline(always)]
    pub(super) fn book_drive(&mut self, q: usize, d: &DriveFigures, aux: f64) {
        let (h, vh) = (d.h, d.v_mean * d.h);
        let shaft = d.torque * d.motor_speed;
        let q = q % PARTS;
        let p = &mut self.parts;
        p[at::AERO][q] += d.aero * vh;
        p[at::ROLLING][q] += d.rolling * vh;
        p[at::GRADE][q] += d.grade * vh;
        p[at::KINETIC][q] += d.inertia * vh;
        p[at::DRIVELINE][q] += (shaft - (d.wheel - d.friction)) * h;
        p[at::MOTOR][q] += (d.electrical - shaft) * h;
        p[at::INVERTER][q] += (d.dc - d.electrical) * h;
        p[at::AUX][q] += aux * h;
        p[at::FRICTION][q] -= d.friction * h;
        self.book_wheel(q, d.wheel * h, vh);
    }

    /// Books a step's wheel energy (`wheel`, J) and distance (`vh`, m) in part `q`.
    #[inline(always)]
    pub(super) fn book_wheel(&mut self, q: usize, wheel: f64, vh: f64) {
        let q = q % PARTS;
        let p = &mut self.parts;
        if wheel >= 0.0 {
            p[at::WHEEL_POS][q] += wheel
        } else {
            p[at::WHEEL_NEG][q] += wheel
        }
        p[at::DISTANCE][q] += vh;
    }

    /// Books the battery's part of a step of length `h` in part `q`: `Runner::book` and the
    /// block path both call it.
    #[inline(always)]
    pub(super) fn book_pack(&mut self, q: usize, h: f64, f: &PackFlows) {
        let q = q % PARTS;
        let p = &mut self.parts;
        p[at::R0][q] += f.r0_loss_j;
        p[at::RC][q] += f.rc_loss_j;
        p[at::RC_STORED][q] += f.rc_stored_j;
        if f.chemical_j >= 0.0 {
            p[at::CHEM_OUT][q] += f.chemical_j
        } else {
            p[at::CHEM_IN][q] += f.chemical_j
        }
        if f.power_w >= 0.0 {
            p[at::TERMINAL_OUT][q] += f.power_w * h
        } else {
            p[at::REGEN][q] += f.power_w * h
        }
        if f.current_a > p[at::I_MAX][q] {
            p[at::I_MAX][q] = f.current_a;
        }
        if f.current_a < p[at::I_MIN][q] {
            p[at::I_MIN][q] = f.current_a;
        }
        if f.terminal_v > p[at::V_MAX][q] {
            p[at::V_MAX][q] = f.terminal_v;
        }
        if f.terminal_v < p[at::V_MIN][q] {
            p[at::V_MIN][q] = f.terminal_v;
        }
    }
}
