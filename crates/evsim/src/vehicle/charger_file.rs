//! The vehicle file's `[charger]` section: wall to battery.

use crate::error::{require_non_negative, require_positive, Error, Result};
use crate::files::check::fraction;
use crate::keys::schema::section;

section! {
    /// `[charger]`: wall to battery.
    #[derive(Debug, Clone, PartialEq)]
    pub(super) struct ChargerFile, defaults ChargerFileDefaults {
        efficiency: f64 => (default 1.0) ["", "more than 0, at most 1", Some((0.6, 1.0)), "wall to battery (of the conversion alone when standby_w is given)", Set("0.90")];
        power_kw: f64 => (optional "needed with standby_w") ["kW", "> 0", None, "power into the battery while charging", Commented("7.0")];
        standby_w: f64 => (optional "none") ["W", "≥ 0", None, "what the vehicle draws from the wall while it charges besides the conversion's loss", Commented("100.0")];
    }
}

impl ChargerFile {
    /// Wall-to-battery efficiency at the charging power: `P_batt / (P_batt/η + P_standby)`.
    pub(super) fn efficiency(&self, o: &str) -> Result<f64> {
        fraction(o, "charger.efficiency", self.efficiency, false)?;
        match (self.power_kw, self.standby_w) {
            (None, None) => Ok(self.efficiency),
            (Some(p), Some(standby)) => {
                require_positive(o, "charger.power_kw", p)?;
                require_non_negative(o, "charger.standby_w", standby)?;
                Ok(1.0 / (1.0 / self.efficiency + standby / (p * 1e3)))
            }
            (None, Some(_)) => Err(Error::invalid(
                o,
                "charger.power_kw",
                "missing: a charger's standby_w needs the charging power power_kw",
            )),
            (Some(_), None) => Err(Error::invalid(
                o,
                "charger.standby_w",
                "missing: power_kw matters only with the standby draw standby_w",
            )),
        }
    }
}
