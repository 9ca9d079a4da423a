//! The parallel hybrid's own file section, `[hybrid]`: its energy management. Its engine,
//! gearbox and fuel are the conventional drive's sections (`[engine]`, `[transmission]`,
//! `[fuel]`), its machine, inverter and pack the electric drive's (`[motor]`, `[inverter]`,
//! `[battery]`).

use super::control::Strategy;
use super::Control;
use crate::error::{require_non_negative, require_positive, Error, Result};
use crate::files::check::fraction;
use crate::keys::schema::section;
use crate::powertrain::conventional::Fuel;

section! {
    /// `[hybrid]`: the energy management of a parallel hybrid.
    #[derive(Debug, Clone, PartialEq)]
    pub(crate) struct HybridFile, defaults HybridFileDefaults {
        controller: String => (default "ecms".to_string(), shown "\"ecms\"") ["", "\"rule_based\" or \"ecms\"", None, "the energy management: thresholds and a charge band, or the equivalent consumption minimisation strategy with its factor adapted to the state of charge", Commented("\"rule_based\"")];
        ev_max_speed_kmh: f64 => (default 50.0) ["km/h", "≥ 0", Some((0.0, 130.0)), "above this speed the engine runs", Commented("50.0")];
        engine_on_power_kw: f64 => (default 10.0) ["kW", "≥ 0", Some((0.0, 60.0)), "the engine starts above this power at the gearbox's output", Commented("10.0")];
        engine_off_power_kw: f64 => (default 6.0) ["kW", "≥ 0, at most engine_on_power_kw", Some((0.0, 60.0)), "a running engine stops below this power (the hysteresis below the on-threshold)", Commented("6.0")];
        soc_low: f64 => (default 0.45) ["", "0 to 1, below soc_target", Some((0.2, 0.6)), "below this state of charge the engine runs, charging", Commented("0.45")];
        soc_target: f64 => (default 0.55) ["", "0 to 1, above soc_low", Some((0.4, 0.7)), "the state of charge the controller sustains", Commented("0.55")];
        charge_power_kw: f64 => (default 6.0) ["kW", "≥ 0", Some((0.0, 50.0)), "the charging power at soc_low and below, falling to 0 at soc_target (assisting by the same rule above it)", Commented("6.0")];
        equivalence: f64 => (default 2.6) ["", "> 0", Some((1.5, 4.0)), "fuel power per watt of the pack's source power at soc_target, in choosing a gear and (ecms) the split: about 1 over the engine's and the machine's efficiency in charging", Commented("2.6")];
        equivalence_soc_gain: f64 => (default 1.0) ["", "≥ 0", Some((0.2, 3.0)), "ecms: the factor times 1 + this × (soc_target − soc)/(soc_target − soc_low), within a quarter and four times equivalence", Commented("1.0")];
        engine_start_fuel_g: f64 => (default 0.1) ["g", "≥ 0", Some((0.0, 1.0)), "the fuel of each engine start", Commented("0.1")];
        engine_min_on_s: f64 => (default 30.0) ["s", "≥ 0", Some((0.0, 60.0)), "once started, the engine runs at least this long while the car drives (it may stop braking or at rest): FASTSim's min_fc_time_on for every hybrid of its vehicle table", Commented("30.0")];
    }
}

impl HybridFile {
    /// The energy management, checked, its start's fuel of `fuel`.
    pub(crate) fn build(&self, o: &str, fuel: &Fuel) -> Result<Control> {
        let strategy = match self.controller.as_str() {
            "rule_based" => Strategy::RuleBased,
            "ecms" => Strategy::Ecms,
            other => {
                return Err(Error::invalid(
                    o,
                    "hybrid.controller",
                    format!("found \"{other}\", expected \"rule_based\" or \"ecms\""),
                ))
            }
        };
        require_non_negative(o, "hybrid.equivalence_soc_gain", self.equivalence_soc_gain)?;
        require_non_negative(o, "hybrid.ev_max_speed_kmh", self.ev_max_speed_kmh)?;
        require_non_negative(o, "hybrid.engine_on_power_kw", self.engine_on_power_kw)?;
        require_non_negative(o, "hybrid.engine_off_power_kw", self.engine_off_power_kw)?;
        if self.engine_off_power_kw > self.engine_on_power_kw {
            return Err(Error::invalid(
                o,
                "hybrid.engine_off_power_kw",
                format!(
                    "{} is above engine_on_power_kw ({}): the engine would stop at once",
                    self.engine_off_power_kw, self.engine_on_power_kw
                ),
            ));
        }
        fraction(o, "hybrid.soc_low", self.soc_low, true)?;
        fraction(o, "hybrid.soc_target", self.soc_target, false)?;
        if self.soc_low >= self.soc_target {
            return Err(Error::invalid(
                o,
                "hybrid.soc_low",
                format!(
                    "{} is not below soc_target ({})",
                    self.soc_low, self.soc_target
                ),
            ));
        }
        require_non_negative(o, "hybrid.charge_power_kw", self.charge_power_kw)?;
        require_positive(o, "hybrid.equivalence", self.equivalence)?;
        require_non_negative(o, "hybrid.engine_start_fuel_g", self.engine_start_fuel_g)?;
        require_non_negative(o, "hybrid.engine_min_on_s", self.engine_min_on_s)?;
        Ok(Control {
            strategy,
            equivalence_soc_gain: self.equivalence_soc_gain,
            ev_max_speed_mps: self.ev_max_speed_kmh / 3.6,
            engine_on_power_w: self.engine_on_power_kw * 1e3,
            engine_off_power_w: self.engine_off_power_kw * 1e3,
            soc_low: self.soc_low,
            soc_target: self.soc_target,
            charge_power_w: self.charge_power_kw * 1e3,
            equivalence: self.equivalence,
            start_fuel_j: self.engine_start_fuel_g * 1e-3 * fuel.lower_heating_value_j_per_kg,
            min_on_s: self.engine_min_on_s,
        })
    }
}
