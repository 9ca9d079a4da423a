//! EPA-style label figures from the city (UDDS) and highway (HWFET) cycles.
//!
//! - Unadjusted consumption per cycle: battery energy per mile, and wall (AC) energy per mile
//!   (battery energy ÷ charger efficiency); MPGe = 33,705 Wh/gal ÷ wall Wh/mi.
//! - Adjusted (label) MPGe: 0.7 × unadjusted, the EPA's option for BEVs in place of the
//!   five-cycle test.
//! - Combined: 55 % city, 45 % highway, harmonically (on fuel economy: `1/(0.55/c + 0.45/h)`).
//! - Range: usable battery energy ÷ adjusted battery energy per mile, per cycle, and combined
//!   55/45 arithmetically (the EPA combines ranges by distance share). EPA's own range test
//!   drives the multi-cycle procedure to depletion; this uses the single-cycle consumption.

use serde::Serialize;

use crate::cycle::builtin;
use crate::error::{Error, Result};
use crate::run::backward::{MI_KM, WH_PER_GALLON};
use crate::run::{run, PreparedCycle, RunSpec};
use crate::thermal::Ambient;
use crate::vehicle::Vehicle;

/// The EPA's factor from unadjusted to label values for BEVs.
pub const ADJUSTMENT: f64 = 0.7;
/// Share of city driving in the combined figures.
pub const CITY_SHARE: f64 = 0.55;

/// Figures for one cycle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CycleFigures {
    /// Battery energy per mile, unadjusted, Wh/mi.
    pub battery_wh_per_mi: f64,
    /// Wall energy per mile, unadjusted, Wh/mi.
    pub wall_wh_per_mi: f64,
    /// Unadjusted MPGe.
    pub mpge_unadjusted: f64,
    /// Adjusted (label) MPGe.
    pub mpge_adjusted: f64,
    /// Label range on this cycle's consumption, mi.
    pub range_mi: f64,
}

/// The label.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Label {
    /// Vehicle name.
    pub vehicle: String,
    /// City (UDDS).
    pub city: CycleFigures,
    /// Highway (HWFET).
    pub highway: CycleFigures,
    /// Combined unadjusted MPGe.
    pub combined_mpge_unadjusted: f64,
    /// Combined adjusted (label) MPGe.
    pub combined_mpge_adjusted: f64,
    /// Combined adjusted wall consumption, kWh per 100 mi (the label's figure).
    pub combined_kwh_per_100mi: f64,
    /// Combined label range, mi.
    pub range_mi: f64,
    /// Combined label range, km.
    pub range_km: f64,
    /// Usable battery energy, kWh.
    pub usable_energy_kwh: f64,
    /// The ambient temperature the cycles were run at, soaked at it, °C (`None`: isothermal).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ambient_c: Option<f64>,
}

/// The cycle's figures, and the usable energy the range is of, kWh.
fn figures(vehicle: &Vehicle, cycle: &str, ambient_c: Option<f64>) -> Result<(CycleFigures, f64)> {
    let c = builtin(cycle)
        .ok_or_else(|| Error::invalid("<label>", "cycle", format!("{cycle} is not built in")))?;
    let soaked = ambient_c.map(|ambient_c| Ambient {
        ambient_c,
        soak_c: None,
    });
    let run = run(
        vehicle,
        &PreparedCycle::new(&c),
        &RunSpec::backward().at(soaked),
    )?;
    let s = run.summary;
    let usable_wh = s.usable_energy_kwh * 1e3;
    let adjusted_battery = s.consumption_wh_per_mi / ADJUSTMENT;
    let f = CycleFigures {
        battery_wh_per_mi: s.consumption_wh_per_mi,
        wall_wh_per_mi: s.consumption_wh_per_mi_wall,
        mpge_unadjusted: s.mpge_unadjusted,
        mpge_adjusted: ADJUSTMENT * s.mpge_unadjusted,
        range_mi: if adjusted_battery > 0.0 {
            usable_wh / adjusted_battery
        } else {
            0.0
        },
    };
    Ok((f, s.usable_energy_kwh))
}

/// Runs the city and highway cycles and derives the label.
pub fn label(vehicle: &Vehicle) -> Result<Label> {
    label_at(vehicle, None)
}

/// [`label`] with each cycle run at `ambient_c` (soaked at it), for a vehicle with a thermal
/// model (`[thermal]`): winter's or summer's figures and range, the HVAC included.
pub fn label_at(vehicle: &Vehicle, ambient_c: Option<f64>) -> Result<Label> {
    let (city, usable_energy_kwh) = figures(vehicle, "udds", ambient_c)?;
    let (highway, _) = figures(vehicle, "hwfet", ambient_c)?;
    let harmonic = |c: f64, h: f64| {
        if c > 0.0 && h > 0.0 {
            1.0 / (CITY_SHARE / c + (1.0 - CITY_SHARE) / h)
        } else {
            0.0
        }
    };
    let combined_mpge_unadjusted = harmonic(city.mpge_unadjusted, highway.mpge_unadjusted);
    let combined_mpge_adjusted = harmonic(city.mpge_adjusted, highway.mpge_adjusted);
    let range_mi = CITY_SHARE * city.range_mi + (1.0 - CITY_SHARE) * highway.range_mi;
    Ok(Label {
        vehicle: vehicle.name.clone(),
        city,
        highway,
        combined_mpge_unadjusted,
        combined_mpge_adjusted,
        combined_kwh_per_100mi: if combined_mpge_adjusted > 0.0 {
            WH_PER_GALLON / combined_mpge_adjusted / 10.0
        } else {
            0.0
        },
        range_mi,
        range_km: range_mi * MI_KM,
        usable_energy_kwh,
        ambient_c: ambient_c.filter(|_| vehicle.thermal.is_some()),
    })
}
