//! What a vehicle run adds up step by step: the ledger, the summary's energies and statistics,
//! and how often each limit bound. `Runner::book` adds to it one step at a time, the block path
//! a block at a time in a local copy.

use crate::ledger::VehicleAccumulator;
use crate::output::vehicle::LimitCounts;

/// The running sums of a vehicle run.
#[derive(Debug, Clone, Copy)]
pub(super) struct Totals {
    pub(super) acc: VehicleAccumulator,
    pub(super) limits: LimitCounts,
    /// Wheel energy driving (≥ 0) and braking (≤ 0), J.
    pub(super) wheel_pos: f64,
    pub(super) wheel_neg: f64,
    /// Battery terminal energy out (≥ 0) and in (≤ 0), J.
    pub(super) terminal_out: f64,
    pub(super) regen: f64,
    /// Largest shortfall behind the trace, m/s, and the time more than 0.1 km/h behind, s.
    pub(super) miss_max: f64,
    pub(super) miss_time: f64,
    /// Distance driven, m.
    pub(super) distance: f64,
    /// Auxiliary energy the pack could not serve, J.
    pub(super) aux_unserved: f64,
    /// Highest and lowest battery current, A, and terminal voltage, V.
    pub(super) i_range: [f64; 2],
    pub(super) v_range: [f64; 2],
    /// Steps booked.
    pub(super) steps: usize,
}

impl Totals {
    pub(super) fn new() -> Self {
        Self {
            acc: VehicleAccumulator::default(),
            limits: LimitCounts::default(),
            wheel_pos: 0.0,
            wheel_neg: 0.0,
            terminal_out: 0.0,
            regen: 0.0,
            miss_max: 0.0,
            miss_time: 0.0,
            distance: 0.0,
            aux_unserved: 0.0,
            i_range: [f64::NEG_INFINITY, f64::INFINITY],
            v_range: [f64::NEG_INFINITY, f64::INFINITY],
            steps: 0,
        }
    }

    /// Whether every sum is finite. Every figure of a step feeds one of them (the tractive force
    /// its parts, the current the chemical energy), so a NaN or infinity anywhere shows in their
    /// plain sum.
    pub(super) fn is_finite(&self) -> bool {
        let a = &self.acc;
        let sum = a.aero_j
            + a.rolling_j
            + a.grade_j
            + a.kinetic_j
            + a.driveline_j
            + a.motor_j
            + a.inverter_j
            + a.aux_j
            + a.friction_brake_j
            + a.battery_r0_j
            + a.battery_rc_j
            + a.battery_chemical_out_j
            + a.battery_chemical_in_j
            + self.wheel_pos
            + self.wheel_neg
            + self.terminal_out
            + self.regen
            + self.distance;
        sum.is_finite()
    }
}
