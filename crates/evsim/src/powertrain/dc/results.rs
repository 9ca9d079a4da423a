//! What a forward-facing run of a DC drive train records beyond the vehicle's signals: the
//! armature's voltage and current, and the paper's converter gain K and battery error.

use serde::Serialize;

use crate::results::vehicle::signals;

signals! {
    DcDriveSample, DcDriveHistory, "a DC drive train in a forward-facing run";
    /// Time at the end of the step, s.
    time_s: "time_s",
    /// Armature voltage V_H applied over the step, V.
    armature_voltage_v: "armature_voltage_v",
    /// Mean armature current over the step, A.
    armature_current_a: "armature_current_a",
    /// Armature current at the step's end, A.
    armature_current_end_a: "armature_current_end_a",
    /// Current the controller aimed at for the step's end, A.
    armature_current_target_a: "armature_current_target_a",
    /// Converter gain K from the P-I controller (0 without one).
    controller_gain: "controller_gain",
    /// Battery error B_err at the step's end, V (0 without a gain controller).
    battery_error_v: "battery_error_v",
    /// The error of largest magnitude within the step (the loop is stepped at 1 ms), V.
    battery_error_step_peak_v: "battery_error_step_peak_v",
}

impl DcDriveHistory {
    /// Number of recorded samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// True when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }
}

/// Figures of the DC drive train over a forward-facing run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct DcDriveSummary {
    /// Largest armature current magnitude (step mean), A.
    pub armature_current_peak_a: f64,
    /// Largest armature voltage magnitude, V.
    pub armature_voltage_peak_v: f64,
    /// Steps on which the voltage limit held the current short of its target.
    pub voltage_limited_steps: usize,
    /// Largest |end current − target| over the run, A.
    pub current_error_max_a: f64,
    /// Whether the vehicle has the paper's P-I gain controller (the figures below are 0 if not).
    pub gain_controller: bool,
    /// Battery error at the start, V.
    pub battery_error_initial_v: f64,
    /// Time with K held at its lower limit, s (at rest or creeping, V_H/K_min is below the
    /// pack's voltage and no gain can match it; the error there is about −E, as at the paper's
    /// t = 0). The figures below are of the time with K free, at the loop's 1 ms resolution.
    pub gain_saturated_s: f64,
    /// Time the error first comes within ±1 V, s from the start (the run's length if never).
    pub battery_error_settling_s: f64,
    /// Largest |battery error| after it first came within ±1 V, V.
    pub battery_error_peak_after_settling_v: f64,
    /// Time of that peak, s from the start.
    pub battery_error_peak_time_s: f64,
    /// Fraction of the time with K free that |battery error| < 1 V.
    pub battery_error_fraction_within_1v: f64,
    /// Smallest gain K.
    pub gain_min: f64,
    /// Largest gain K.
    pub gain_max: f64,
}
