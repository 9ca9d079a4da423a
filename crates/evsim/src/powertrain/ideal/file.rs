//! The ideal drive's file section, `[ideal]`.

use super::Ideal;
use crate::error::{require_positive, Result};
use crate::files::check::fraction;
use crate::keys::schema::section;

section! {
    /// `[ideal]`: a drive of fixed efficiency (`powertrain = "ideal"`).
    #[derive(Debug, Clone)]
    pub(crate) struct IdealFile, defaults IdealFileDefaults {
        efficiency: f64 => (required) ["", "more than 0, at most 1", None, "an ideal drive's efficiency from its store to the driven shaft (the final drive's input)", Commented("0.9")];
        regen_efficiency: f64 => (optional "the same as efficiency") ["", "more than 0, at most 1", None, "from the driven shaft back to the store while regenerating", Commented("0.9")];
        capacity_kwh: f64 => (required) ["kWh", "> 0", Some((0.5, 1_000.0)), "the ideal store's usable energy", Commented("75.0")];
        soc_initial: f64 => (default 1.0) ["", "0 to 1", None, "the store's state of charge at the start", Commented("1.0")];
    }
}

impl IdealFile {
    /// The ideal drive, checked.
    pub(crate) fn build(&self, o: &str) -> Result<Ideal> {
        fraction(o, "ideal.efficiency", self.efficiency, false)?;
        let regen = self.regen_efficiency.unwrap_or(self.efficiency);
        fraction(o, "ideal.regen_efficiency", regen, false)?;
        require_positive(o, "ideal.capacity_kwh", self.capacity_kwh)?;
        fraction(o, "ideal.soc_initial", self.soc_initial, true)?;
        Ok(Ideal {
            efficiency: self.efficiency,
            regen_efficiency: regen,
            capacity_j: self.capacity_kwh * 3.6e6,
            soc_initial: self.soc_initial,
        })
    }
}
