//! The `[inverter]` section of a vehicle file: one efficiency, a map over power, or a loss model
//! (switching and conduction) built into a map.

use serde::{Deserialize, Serialize};

use crate::error::{require_non_negative, require_positive, Error, Result};
use crate::files::check::{fraction, one};

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct InverterFile {
    #[serde(default = "one")]
    efficiency: f64,
    /// A map over the power through the inverter (either direction), instead of one value.
    efficiency_power_kw: Option<Vec<f64>>,
    efficiency_table: Option<Vec<f64>>,
    /// A loss model instead: switching loss, a share of the power through the inverter (∝ the
    /// current at a given pack voltage), and conduction loss ∝ current², a share of the power
    /// at `rated_power_kw`.
    switching_loss_fraction: Option<f64>,
    conduction_loss_fraction: Option<f64>,
    rated_power_kw: Option<f64>,
    /// The drive's draw while the vehicle is on (gate drivers, controllers, coolant pump), W;
    /// served with the auxiliaries.
    #[serde(default)]
    pub(super) standby_w: f64,
}

impl Default for InverterFile {
    fn default() -> Self {
        Self {
            efficiency: 1.0,
            efficiency_power_kw: None,
            efficiency_table: None,
            switching_loss_fraction: None,
            conduction_loss_fraction: None,
            rated_power_kw: None,
            standby_w: 0.0,
        }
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
