//! What a vehicle run adds up step by step: the ledger, the summary's energies and statistics,
//! and how often each limit bound. `Runner::book` adds to it one step at a time, the block path
//! a block at a time in a local copy.

use crate::components::battery::PackFlows;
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
    /// Whether the motor's regeneration envelope bound.
    pub regen_limited: bool,
}

impl Totals {
    /// Books the drive train's part of a step along the trace with the auxiliaries (`aux`, W)
    /// served in full, as `Runner::book` does: the same sums in the same order.
    #[inline(always)]
    pub(super) fn book_drive(&mut self, d: &DriveFigures, aux: f64) {
        let (h, vh) = (d.h, d.v_mean * d.h);
        let shaft = d.torque * d.motor_speed;
        let a = &mut self.acc;
        self.limits.regen_motor += usize::from(d.regen_limited);
        a.aero_j += d.aero * vh;
        a.rolling_j += d.rolling * vh;
        a.grade_j += d.grade * vh;
        a.kinetic_j += d.inertia * vh;
        a.driveline_j += (shaft - (d.wheel - d.friction)) * h;
        a.motor_j += (d.electrical - shaft) * h;
        a.inverter_j += (d.dc - d.electrical) * h;
        a.aux_j += aux * h;
        a.friction_brake_j -= d.friction * h;
        let wheel = d.wheel * h;
        if wheel >= 0.0 {
            self.wheel_pos += wheel
        } else {
            self.wheel_neg += wheel
        }
        self.distance += vh;
    }

    /// Books the battery's part of a step of length `h`: `Runner::book` and the block path both
    /// call it.
    #[inline(always)]
    pub(super) fn book_pack(&mut self, h: f64, f: &PackFlows) {
        let a = &mut self.acc;
        a.battery_r0_j += f.r0_loss_j;
        a.battery_rc_j += f.rc_loss_j;
        a.battery_rc_stored_j += f.rc_stored_j;
        if f.chemical_j >= 0.0 {
            a.battery_chemical_out_j += f.chemical_j
        } else {
            a.battery_chemical_in_j += f.chemical_j
        }
        if f.power_w >= 0.0 {
            self.terminal_out += f.power_w * h
        } else {
            self.regen += f.power_w * h
        }
        if f.current_a > self.i_range[0] {
            self.i_range[0] = f.current_a;
        }
        if f.current_a < self.i_range[1] {
            self.i_range[1] = f.current_a;
        }
        if f.terminal_v > self.v_range[0] {
            self.v_range[0] = f.terminal_v;
        }
        if f.terminal_v < self.v_range[1] {
            self.v_range[1] = f.terminal_v;
        }
    }
}
