//! The paper model's energy accounting by mechanism.
//!
//! Energy leaves the battery terminals and goes to the shaft ("road"), into the armature
//! resistance (copper loss) and into the armature inductance (stored magnetic energy); the
//! ideal controller loses nothing. Per step every term is the exact integral of a polynomial in
//! time (the cycle is piecewise linear), so `battery = road + copper + magnetic` holds to
//! rounding error.

use serde::Serialize;

use crate::results::ledger::J_PER_WH;

/// Running sums of a paper-model run, in joules.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PaperAccumulator {
    /// ∫ V_H·I_H dt where positive (battery motoring), J.
    pub battery_positive_j: f64,
    /// ∫ V_H·I_H dt where negative (regeneration), J.
    pub battery_negative_j: f64,
    /// ∫ T·ω dt where positive, J.
    pub road_positive_j: f64,
    /// ∫ T·ω dt where negative, J.
    pub road_negative_j: f64,
    /// ∫ R_a·I_H² dt, J.
    pub copper_j: f64,
    /// ½·L_H·I_H² at the end minus at the start, J.
    pub magnetic_j: f64,
    /// ∫ R_A·I_L² dt (trapezoidal rule over the steps), J.
    pub battery_resistive_j: f64,
}

/// The paper model's ledger, in Wh.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PaperLedger {
    /// Net energy out of the battery terminals, Wh.
    pub battery_terminal_wh: f64,
    /// Net shaft energy (motoring minus braking), Wh.
    pub road_wh: f64,
    /// Shaft energy while motoring, Wh.
    pub road_motoring_wh: f64,
    /// Shaft energy while braking, Wh (negative).
    pub road_braking_wh: f64,
    /// Armature copper loss, Wh.
    pub motor_copper_loss_wh: f64,
    /// Change of the energy stored in the armature inductance, Wh.
    pub magnetic_stored_wh: f64,
    /// Controller loss, Wh (zero: the paper's controller is ideal).
    pub controller_loss_wh: f64,
    /// Loss in the battery's internal resistance, Wh. Reported, not part of the closure: the
    /// paper's battery reports terminal energy.
    pub battery_resistive_loss_wh: f64,
    /// |battery − (road + copper + magnetic + controller)| ÷ (battery motoring + |regeneration|).
    pub closure_relative_error: f64,
}

impl PaperLedger {
    /// Converts running sums into the ledger.
    pub fn from_accumulator(a: &PaperAccumulator) -> Self {
        let battery = a.battery_positive_j + a.battery_negative_j;
        let road = a.road_positive_j + a.road_negative_j;
        let sinks = road + a.copper_j + a.magnetic_j;
        let gross = a.battery_positive_j - a.battery_negative_j;
        let closure = if gross > 0.0 {
            (battery - sinks).abs() / gross
        } else {
            (battery - sinks).abs()
        };
        Self {
            battery_terminal_wh: battery / J_PER_WH,
            road_wh: road / J_PER_WH,
            road_motoring_wh: a.road_positive_j / J_PER_WH,
            road_braking_wh: a.road_negative_j / J_PER_WH,
            motor_copper_loss_wh: a.copper_j / J_PER_WH,
            magnetic_stored_wh: a.magnetic_j / J_PER_WH,
            controller_loss_wh: 0.0,
            battery_resistive_loss_wh: a.battery_resistive_j / J_PER_WH,
            closure_relative_error: closure,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closure_is_relative_to_gross_throughput() {
        let a = PaperAccumulator {
            battery_positive_j: 3600.0,
            battery_negative_j: -1800.0,
            road_positive_j: 3000.0,
            road_negative_j: -2000.0,
            copper_j: 790.0,
            magnetic_j: 0.0,
            battery_resistive_j: 0.0,
        };
        // battery 1800 J, sinks 1790 J: error 10 J over gross 5400 J.
        let l = PaperLedger::from_accumulator(&a);
        assert!((l.closure_relative_error - 10.0 / 5400.0).abs() < 1e-15);
        assert_eq!(l.battery_terminal_wh, 0.5);
    }
}
