//! The fuel-cell car's own file section, `[fuel_cell]`: the stack's rating and efficiency, its
//! converter and the tank. Its machine, inverter and pack are the electric drive's sections, its
//! energy management the hybrids' `[hybrid]` (ECMS).
//!
//! The default efficiency curve is the fuel-cell curve (`H2FC`) of FASTSim's vehicle table
//! (National Renewable Energy Laboratory, BSD-3-Clause), a net system efficiency peaking at
//! 60 % near a fifth of the rated power, on FASTSim's fixed power fractions.

use super::Stack;
use crate::error::{require_positive, Error, Result};
use crate::keys::schema::section;
use crate::table::Table1;

section! {
    /// `[fuel_cell]`: a fuel-cell car's stack and tank.
    #[derive(Debug, Clone, PartialEq)]
    pub(crate) struct FuelCellFile, defaults FuelCellFileDefaults {
        max_power_kw: f64 => (required) ["kW", "> 0", Some((50.0, 200.0)), "the stack's rated net power (its auxiliaries served)", Set("128.0")];
        power_fraction: Vec<f64> => (default vec![0.0, 0.005, 0.015, 0.04, 0.06, 0.10, 0.14, 0.20, 0.40, 0.60, 0.80, 1.00], shown "[0.0, 0.005, 0.015, 0.04, 0.06, 0.1, 0.14, 0.2, 0.4, 0.6, 0.8, 1.0]") ["", "0 to 1, rising, from 0 to 1", None, "the net power, as a fraction of the rated, at which efficiency is given", Commented("[0.0, 0.2, 1.0]")];
        efficiency: Vec<f64> => (default vec![0.10, 0.30, 0.36, 0.45, 0.50, 0.56, 0.58, 0.60, 0.58, 0.57, 0.55, 0.54], shown "[0.1, 0.3, 0.36, 0.45, 0.5, 0.56, 0.58, 0.6, 0.58, 0.57, 0.55, 0.54]") ["", "0 to 1 each, one per power_fraction", Some((0.3, 0.7)), "the net system efficiency (net electrical power over hydrogen's, lower heating value) at each power_fraction", Commented("[0.1, 0.6, 0.54]")];
        dc_dc_efficiency: f64 => (default 0.97) ["", "0 to 1", Some((0.9, 0.99)), "the stack's boost converter to the DC link", Commented("0.97")];
        tank_kg: f64 => (required) ["kg", "> 0", Some((1.0, 10.0)), "the hydrogen the tanks hold", Set("5.6")];
    }
}

impl FuelCellFile {
    /// The stack, its converter's efficiency and the tank's hydrogen, kg, checked.
    pub(crate) fn build(&self, o: &str) -> Result<(Stack, f64, f64)> {
        require_positive(o, "fuel_cell.max_power_kw", self.max_power_kw)?;
        require_positive(o, "fuel_cell.tank_kg", self.tank_kg)?;
        let fraction = &self.power_fraction;
        if fraction.first() != Some(&0.0) || fraction.last() != Some(&1.0) {
            return Err(Error::invalid(
                o,
                "fuel_cell.power_fraction",
                format!("{fraction:?}: runs from 0 to 1 (none to the rated power)"),
            ));
        }
        for (key, v) in std::iter::once(("fuel_cell.dc_dc_efficiency", self.dc_dc_efficiency))
            .chain(self.efficiency.iter().map(|&e| ("fuel_cell.efficiency", e)))
        {
            if !(v > 0.0 && v <= 1.0) {
                return Err(Error::invalid(
                    o,
                    key,
                    format!("{v}: expected above 0, at most 1"),
                ));
            }
        }
        let efficiency = Table1::new(
            o,
            "fuel_cell.power_fraction",
            "fuel_cell.efficiency",
            fraction.clone(),
            self.efficiency.clone(),
        )?;
        let stack = Stack {
            max_power_w: self.max_power_kw * 1e3,
            efficiency,
        };
        Ok((stack, self.dc_dc_efficiency, self.tank_kg))
    }
}
