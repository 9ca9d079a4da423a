//! The parallel hybrid's rule-based energy management: when the engine runs, and how much the
//! machine charges or assists while it does.
//!
//! - The engine is off while braking or at rest, and while driving slowly and lightly: below
//!   `ev_max_speed` and an on-threshold of power at the gearbox's output. Once running it stays
//!   on until the power falls below a lower off-threshold (hysteresis), so it does not start
//!   and stop on every ripple of the trace.
//! - Below `soc_low` the engine runs whatever the demand (the pack is not drawn down further)
//!   until the state of charge is back half way to its target.
//! - While the engine runs, the machine charges at `charge_power` times how far the state of
//!   charge lies below its target, as a fraction of the band from `soc_low` to the target, and
//!   assists by the same rule above it (the band's fraction held within ±1): the pack is
//!   sustained around the target, the engine's load levelled.
//! - Each start costs `start_fuel` (the fuel of the first combustion cycles, booked as heat).
//!
//! Or, by the equivalent consumption minimisation strategy (`Strategy::Ecms`, after Paganelli
//! et al. 2002 and, for the adaptive factor, Onori, Serrao & Rizzoni, *Hybrid Electric
//! Vehicles: Energy Management Strategies*, 2016, §5): each step takes the split of least
//! fuel power plus `s` times the pack's source power, among the engine off and the engine
//! running at each of [`ECMS_LEVELS`] torques from none to its full load, a start's fuel added
//! to the running ones where the engine was off. The factor `s` rises as the state of charge
//! falls below its target and falls above it (`s = s₀·(1 + k·(target − soc)/band)`, held
//! within a quarter and four times `s₀`), which sustains the charge without a rule.
//!
//! Either way, a gear's cost is that sum, and the gear of least cost is taken.

/// The engine torques ECMS tries in each gear, evenly from none to the full load.
pub const ECMS_LEVELS: usize = 8;

/// How the controller decides.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Strategy {
    /// Thresholds of speed, power and state of charge, and a charge band.
    RuleBased,
    /// The equivalent consumption minimisation strategy with an adaptive factor.
    Ecms,
}

impl Strategy {
    /// Its name in a file (`hybrid.controller`) and a summary.
    pub fn name(self) -> &'static str {
        match self {
            Strategy::RuleBased => "rule_based",
            Strategy::Ecms => "ecms",
        }
    }
}

/// The energy management's parameters (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Control {
    /// How it decides.
    pub strategy: Strategy,
    /// Above this road speed the engine runs, m/s.
    pub ev_max_speed_mps: f64,
    /// The engine starts above this power at the gearbox's output, W.
    pub engine_on_power_w: f64,
    /// A running engine stops below this power (≤ the on-threshold), W.
    pub engine_off_power_w: f64,
    /// Below this state of charge the engine runs.
    pub soc_low: f64,
    /// The state of charge the controller sustains.
    pub soc_target: f64,
    /// The machine's charging power at `soc_low` and below, W.
    pub charge_power_w: f64,
    /// Fuel power per watt of the pack's source power at the target state of charge, `s₀`.
    pub equivalence: f64,
    /// ECMS: how the factor follows the state of charge, `k`.
    pub equivalence_soc_gain: f64,
    /// The fuel of an engine start, J.
    pub start_fuel_j: f64,
    /// Once started, the engine runs at least this long while the car drives, s.
    pub min_on_s: f64,
}

impl Control {
    /// Whether the engine runs in a step asking `p_out` W at the gearbox's output at road speed
    /// `v` (m/s), the pack at `soc`, the engine running in the step before (`was_on`).
    pub fn engine_on(&self, was_on: bool, v: f64, p_out: f64, soc: f64) -> bool {
        if p_out <= 0.0 {
            return false;
        }
        let depleted = if was_on {
            soc < self.soc_low + 0.5 * (self.soc_target - self.soc_low)
        } else {
            soc < self.soc_low
        };
        let threshold = if was_on {
            self.engine_off_power_w
        } else {
            self.engine_on_power_w
        };
        depleted || v >= self.ev_max_speed_mps || p_out >= threshold
    }

    /// The equivalence factor at `soc`: `s₀` for the rule-based controller (which uses it only
    /// for the gear), adapted to the state of charge for ECMS.
    pub fn equivalence_at(&self, soc: f64) -> f64 {
        match self.strategy {
            Strategy::RuleBased => self.equivalence,
            Strategy::Ecms => {
                let band = (self.soc_target - self.soc_low).max(1e-9);
                let k = 1.0 + self.equivalence_soc_gain * (self.soc_target - soc) / band;
                self.equivalence * k.clamp(0.25, 4.0)
            }
        }
    }

    /// The power the machine puts into the pack while the engine runs, at `soc`, W (negative:
    /// assisting, out of the pack).
    pub fn charge_w(&self, soc: f64) -> f64 {
        let band = (self.soc_target - self.soc_low).max(1e-9);
        self.charge_power_w * ((self.soc_target - soc) / band).clamp(-1.0, 1.0)
    }
}

/// What the equivalent-consumption cost works with over a step: the factor, a start's fuel
/// over the step, W, whether the engine is held on (started less than its minimum on-time
/// ago: no electric driving), and the pack's circuit with the auxiliaries it serves, W.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Costing {
    pub equivalence: f64,
    pub start_w: f64,
    pub held: bool,
    pub circuit: crate::components::battery::Circuit,
    pub aux: f64,
}

impl Costing {
    /// The cost of an operating point burning `fuel` W with the machines' DC side at `dc` W,
    /// the engine starting in it (`starts`): fuel, the start's, and the factor times the pack's
    /// source power for that terminal power (`e·i`, its resistive loss counted); infinite
    /// beyond the most the circuit gives.
    pub(crate) fn cost(&self, fuel: f64, dc: f64, starts: bool) -> f64 {
        let start = if starts { self.start_w } else { 0.0 };
        let source =
            match crate::components::battery::Pack::current_for_power(&self.circuit, dc + self.aux)
            {
                Some(i) => self.circuit.e * i,
                None => f64::INFINITY,
            };
        fuel + start + self.equivalence * source
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn control() -> Control {
        Control {
            strategy: Strategy::RuleBased,
            equivalence_soc_gain: 1.0,
            ev_max_speed_mps: 50.0 / 3.6,
            engine_on_power_w: 10e3,
            engine_off_power_w: 6e3,
            soc_low: 0.45,
            soc_target: 0.55,
            charge_power_w: 6e3,
            equivalence: 2.6,
            start_fuel_j: 0.0,
            min_on_s: 0.0,
        }
    }

    #[test]
    fn the_engine_starts_and_stops_on_its_two_thresholds() {
        let c = control();
        let v = 30.0 / 3.6;
        // Off, it starts at 10 kW, not at 8; on, it keeps running at 8 and stops below 6.
        assert!(!c.engine_on(false, v, 8e3, 0.5));
        assert!(c.engine_on(false, v, 10e3, 0.5));
        assert!(c.engine_on(true, v, 8e3, 0.5));
        assert!(!c.engine_on(true, v, 5.9e3, 0.5));
        // Above the electric speed it runs at any driving power; braking, never.
        assert!(c.engine_on(false, 60.0 / 3.6, 1.0, 0.5));
        assert!(!c.engine_on(true, 60.0 / 3.6, -1.0, 0.5));
        // A low pack starts it and keeps it on until half way back to the target (0.50).
        assert!(c.engine_on(false, v, 1.0, 0.44));
        assert!(c.engine_on(true, v, 1.0, 0.49));
        assert!(!c.engine_on(true, v, 1.0, 0.51));
    }

    #[test]
    fn the_charge_follows_the_band_and_is_held_within_it() {
        let c = control();
        // 6 kW × (0.55 − soc)/0.10.
        assert!((c.charge_w(0.50) - 3e3).abs() < 1e-9);
        assert!((c.charge_w(0.55)).abs() < 1e-9);
        assert!((c.charge_w(0.60) + 3e3).abs() < 1e-9);
        assert_eq!(c.charge_w(0.2), 6e3);
        assert_eq!(c.charge_w(0.9), -6e3);
    }

    #[test]
    fn the_ecms_factor_rises_as_the_pack_empties() {
        let c = Control {
            strategy: Strategy::Ecms,
            ..control()
        };
        // 2.6 × (1 + (0.55 − soc)/0.10), within 0.65 and 10.4.
        assert!((c.equivalence_at(0.55) - 2.6).abs() < 1e-12);
        assert!((c.equivalence_at(0.50) - 3.9).abs() < 1e-12);
        assert!((c.equivalence_at(0.60) - 1.3).abs() < 1e-12);
        assert!((c.equivalence_at(0.90) - 0.65).abs() < 1e-12);
        assert!((c.equivalence_at(0.0) - 10.4).abs() < 1e-12);
        assert_eq!(control().equivalence_at(0.3), 2.6);
    }
}
