//! The `[inverter]` section of a vehicle file: one efficiency, a map over power, or a loss model
//! (switching and conduction) built into a map.

use crate::keys::schema::section;

use crate::error::{require_non_negative, require_positive, Error, Result};
use crate::files::check::fraction;

section! {
    /// `[inverter]`: one efficiency, a map over the power through it (either direction), or a
    /// loss model: switching loss, a share of the power through it (∝ the current at a given
    /// pack voltage), and conduction loss ∝ current², a share of the power at `rated_power_kw`.
    #[derive(Debug, Clone, PartialEq)]
    pub(super) struct InverterFile, defaults InverterFileDefaults {
        efficiency: f64 => (default 1.0) ["", "more than 0, at most 1", Some((0.8, 1.0)), "one efficiency for every power", Set("0.975")];
        efficiency_power_kw: Vec<f64> => (optional "one efficiency") ["kW", "rising, ≥ 0", None, "a map over |power| through the inverter (with efficiency_table)", Commented("[0.0, 10.0, 50.0, 300.0]")];
        efficiency_table: Vec<f64> => (optional "one efficiency") ["", "more than 0, at most 1", None, "the map's efficiencies", Commented("[0.90, 0.96, 0.98, 0.97]")];
        switching_loss_fraction: f64 => (optional "one efficiency") ["", "0 to 1", None, "a loss model instead (with conduction_loss_fraction and rated_power_kw): switching loss as a share of the power through it", Commented("0.012")];
        conduction_loss_fraction: f64 => (optional "one efficiency") ["", "0 to 1", None, "conduction loss (∝ current²) as a share of the power at rated_power_kw", Commented("0.01")];
        rated_power_kw: f64 => (optional "one efficiency") ["kW", "> 0", None, "the power at which conduction_loss_fraction applies", Commented("300.0")];
        pub(super) standby_w: f64 => (default 0.0) ["W", "≥ 0", Some((0.0, 3_000.0)), "the drive's draw while the vehicle is on (gate drivers, controllers, coolant pump), served with the auxiliaries", Commented("0.0")];
    }
}

/// Points of the inverter's loss model on its table, from no power to `RATED_SPAN` × rated.
const LOSS_POINTS: usize = 41;
const RATED_SPAN: f64 = 1.5;

impl InverterFile {
    /// The efficiency over |power| in W: one value, or the map (linear, held beyond its ends).
    pub(super) fn build(&self, o: &str) -> Result<crate::table::Table1> {
        require_non_negative(o, "inverter.standby_w", self.standby_w)?;
        let model = [
            self.switching_loss_fraction,
            self.conduction_loss_fraction,
            self.rated_power_kw,
        ];
        if model.iter().any(Option::is_some) {
            if self.efficiency_power_kw.is_some()
                || self.efficiency_table.is_some()
                || self.efficiency != 1.0
            {
                return Err(Error::invalid(o, "inverter.switching_loss_fraction", "give either efficiency (or its table) or the loss model (switching_loss_fraction, conduction_loss_fraction, rated_power_kw), not both"));
            }
            let names = [
                "inverter.switching_loss_fraction",
                "inverter.conduction_loss_fraction",
                "inverter.rated_power_kw",
            ];
            let mut v = [0.0; 3];
            for (k, (x, name)) in model.iter().zip(names).enumerate() {
                let x = x.ok_or_else(|| Error::invalid(o, name, "missing: the inverter's loss model needs switching_loss_fraction, conduction_loss_fraction and rated_power_kw"))?;
                if k < 2 {
                    fraction(o, name, x, true)?;
                } else {
                    require_positive(o, name, x)?;
                }
                v[k] = x;
            }
            let [switching, conduction, rated_kw] = v;
            let rated = rated_kw * 1e3;
            let power: Vec<f64> = (0..LOSS_POINTS)
                .map(|i| RATED_SPAN * rated * i as f64 / (LOSS_POINTS - 1) as f64)
                .collect();
            let eta = power
                .iter()
                .map(|&p| 1.0 / (1.0 + switching + conduction * p / rated))
                .collect();
            return crate::table::Table1::new(
                o,
                "inverter.rated_power_kw",
                "inverter.conduction_loss_fraction",
                power,
                eta,
            );
        }
        match (&self.efficiency_power_kw, &self.efficiency_table) {
            (None, None) => {
                fraction(o, "inverter.efficiency", self.efficiency, false)?;
                Ok(crate::table::Table1::constant(self.efficiency))
            }
            (Some(p), Some(e)) => {
                for &v in e {
                    fraction(o, "inverter.efficiency_table", v, false)?;
                }
                if p.iter().any(|&v| v < 0.0) {
                    return Err(Error::invalid(o, "inverter.efficiency_power_kw", "holds a negative power; the map is over |power| and serves both directions"));
                }
                crate::table::Table1::new(
                    o,
                    "inverter.efficiency_power_kw",
                    "inverter.efficiency_table",
                    p.iter().map(|v| v * 1e3).collect(),
                    e.clone(),
                )
            }
            _ => Err(Error::invalid(
                o,
                "inverter.efficiency_table",
                "a map needs both efficiency_power_kw and efficiency_table",
            )),
        }
    }
}
