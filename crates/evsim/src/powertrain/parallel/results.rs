//! What a hybrid's run adds to its summary (`hybrid` in `summary.json`): how the engine ran,
//! and the pack's net energy as SAE J1711 judges a charge-sustaining test by it.

use serde::{Deserialize, Serialize};

/// SAE J1711's tolerance: a charge-sustaining test whose pack's net energy change is within 1 %
/// of the fuel's energy counts as charge-neutral, uncorrected.
pub const NET_ENERGY_TOLERANCE: f64 = 0.01;

/// A hybrid run's figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HybridSummary {
    /// The energy management (`"rule_based"`).
    pub controller: String,
    /// Engine starts.
    pub engine_starts: usize,
    /// Time with the engine running, s.
    pub engine_on_s: f64,
    /// Time with the machine driving alone, s.
    pub electric_s: f64,
    /// Energy the machine gave at its shaft driving, Wh (≥ 0).
    pub motor_shaft_out_wh: f64,
    /// Energy the machine took at its shaft regenerating or charging, Wh (≤ 0).
    pub motor_shaft_in_wh: f64,
    /// The pack's net energy change at its terminals over the run (positive: drawn down), Wh.
    pub battery_net_wh: f64,
    /// That over the fuel's energy (J1711's net energy change ratio).
    pub net_energy_change_fraction: f64,
    /// Whether that lies within J1711's 1 % tolerance.
    pub charge_sustaining: bool,
    /// The fuel economy corrected to no net change of the pack's energy (set by the run API,
    /// which runs the cycle again for it where the first run is outside the tolerance).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub correction: Option<ChargeCorrection>,
}

/// A charge-sustaining result corrected as SAE J1711 corrects one outside its tolerance: a
/// straight line of fuel consumption against the pack's net energy change through two runs
/// from different states of charge, read at no change.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChargeCorrection {
    /// `"within_tolerance"` (no correction: the run's own figure) or `"regression"`.
    pub method: String,
    /// Miles per US gallon at no net change (of the run's basis: the FTP-75's composite).
    pub fuel_economy_mpg: f64,
    /// CO2 at no net change, g per mile.
    pub co2_g_per_mi: f64,
    /// The second run's starting state of charge and its pack's net energy change, Wh.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub second_soc_initial: Option<f64>,
    /// The second run's pack's net energy change, Wh.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub second_battery_net_wh: Option<f64>,
    /// The line's slope: US gallons per 100 miles per kWh of net change.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub slope_gal_per_100mi_per_kwh: Option<f64>,
}

impl ChargeCorrection {
    /// The correction of a run of `mpg` and `co2` whose pack's net change was `net_wh`, from a
    /// second run of `mpg2` with `net2_wh`: consumption (gal/mi) linear in the net change, read
    /// at 0. `None` where the two runs' net changes are too close to fit a line through.
    pub fn regression(
        (mpg, co2, net_wh): (f64, f64, f64),
        (soc2, mpg2, net2_wh): (f64, f64, f64),
    ) -> Option<Self> {
        if !(mpg > 0.0 && mpg2 > 0.0) || (net2_wh - net_wh).abs() < 1e-6 {
            return None;
        }
        let (c1, c2) = (1.0 / mpg, 1.0 / mpg2);
        let slope = (c2 - c1) / (net2_wh - net_wh);
        let c0 = c1 - slope * net_wh;
        (c0 > 0.0).then(|| ChargeCorrection {
            method: "regression".to_string(),
            fuel_economy_mpg: 1.0 / c0,
            co2_g_per_mi: co2 * c0 / c1,
            second_soc_initial: Some(soc2),
            second_battery_net_wh: Some(net2_wh),
            slope_gal_per_100mi_per_kwh: Some(slope * 100.0 * 1000.0),
        })
    }

    /// The run's own figures, within the tolerance.
    pub fn within_tolerance(mpg: f64, co2: f64) -> Self {
        ChargeCorrection {
            method: "within_tolerance".to_string(),
            fuel_economy_mpg: mpg,
            co2_g_per_mi: co2,
            second_soc_initial: None,
            second_battery_net_wh: None,
            slope_gal_per_100mi_per_kwh: None,
        }
    }
}

impl HybridSummary {
    /// The net energy ratio and its verdict, for `battery_net_wh` of pack energy against
    /// `fuel_wh` of fuel.
    pub fn net_energy(battery_net_wh: f64, fuel_wh: f64) -> (f64, bool) {
        let ratio = if fuel_wh > 0.0 {
            battery_net_wh / fuel_wh
        } else {
            0.0
        };
        (ratio, ratio.abs() <= NET_ENERGY_TOLERANCE)
    }
}
