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
//! - An engine vehicle (`fuel`): the EPA's derived five-cycle figures from the FTP-75's
//!   composite and the HWFET (40 CFR 600.210-12(a)(2)): city = 1/(0.003259 + 1.1805/FTP mpg),
//!   highway = 1/(0.001376 + 1.3466/HWFET mpg), combined 55/45 harmonically; CO2 55/45 of the
//!   two tests' grams per mile. A hybrid's test figures are corrected to no net change of its
//!   pack's energy, as SAE J1711 corrects them (`run::charge`).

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
    /// An engine vehicle's fuel economy label.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fuel: Option<FuelLabel>,
}

/// An engine vehicle's label: the derived five-cycle method on the FTP-75 and the HWFET.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FuelLabel {
    /// The method (`"derived 5-cycle"`).
    pub method: String,
    /// The fuel.
    pub fuel: String,
    /// Unadjusted: the FTP-75's composite and the HWFET's, mpg.
    pub ftp_mpg_unadjusted: f64,
    /// The HWFET's, mpg.
    pub hwfet_mpg_unadjusted: f64,
    /// The label's city figure, mpg.
    pub city_mpg: f64,
    /// The label's highway figure, mpg.
    pub highway_mpg: f64,
    /// The label's combined figure, mpg.
    pub combined_mpg: f64,
    /// CO2, 55 % the FTP-75's and 45 % the HWFET's grams per mile.
    pub co2_g_per_mi: f64,
}

impl FuelLabel {
    /// The label from the two tests' unadjusted mpg and grams of CO2 a mile.
    pub fn derived(fuel: &str, ftp: (f64, f64), hwfet: (f64, f64)) -> Self {
        let inv = |x: f64| if x > 0.0 { 1.0 / x } else { 0.0 };
        let city = inv(0.003259 + 1.1805 * inv(ftp.0));
        let highway = inv(0.001376 + 1.3466 * inv(hwfet.0));
        FuelLabel {
            method: "derived 5-cycle".to_string(),
            fuel: fuel.to_string(),
            ftp_mpg_unadjusted: ftp.0,
            hwfet_mpg_unadjusted: hwfet.0,
            city_mpg: city,
            highway_mpg: highway,
            combined_mpg: inv(CITY_SHARE * inv(city) + (1.0 - CITY_SHARE) * inv(highway)),
            co2_g_per_mi: CITY_SHARE * ftp.1 + (1.0 - CITY_SHARE) * hwfet.1,
        }
    }
}

/// The cycle's run.
fn cycle_run(
    vehicle: &Vehicle,
    cycle: &str,
    ambient_c: Option<f64>,
) -> Result<crate::results::vehicle::VehicleSummary> {
    let c = builtin(cycle)
        .ok_or_else(|| Error::invalid("<label>", "cycle", format!("{cycle} is not built in")))?;
    let soaked = ambient_c.map(|ambient_c| Ambient {
        ambient_c,
        soak_c: None,
    });
    Ok(run(
        vehicle,
        &PreparedCycle::new(&c),
        &RunSpec::backward().at(soaked),
    )?
    .summary)
}

/// The cycle's figures, the usable energy the range is of, kWh, and the run's fuel.
#[allow(clippy::type_complexity)]
fn figures(
    vehicle: &Vehicle,
    cycle: &str,
    ambient_c: Option<f64>,
) -> Result<(CycleFigures, f64, Option<(String, f64, f64)>)> {
    let s = cycle_run(vehicle, cycle, ambient_c)?;
    let fuel = s
        .fuel
        .as_ref()
        .zip(s.test_fuel_economy())
        .map(|(f, (mpg, co2))| (f.fuel.clone(), mpg, co2));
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
    Ok((f, s.usable_energy_kwh, fuel))
}

/// Runs the city and highway cycles and derives the label.
pub fn label(vehicle: &Vehicle) -> Result<Label> {
    label_at(vehicle, None)
}

/// [`label`] with each cycle run at `ambient_c` (soaked at it), for a vehicle with a thermal
/// model (`[thermal]`): winter's or summer's figures and range, the HVAC included.
pub fn label_at(vehicle: &Vehicle, ambient_c: Option<f64>) -> Result<Label> {
    let (city, usable_energy_kwh, city_fuel) = figures(vehicle, "udds", ambient_c)?;
    let (highway, _, highway_fuel) = figures(vehicle, "hwfet", ambient_c)?;
    // An engine vehicle's label: the FTP-75's composite (its cold start where the thermal
    // model has one) and the HWFET.
    let fuel = match (city_fuel, highway_fuel) {
        (Some(_), Some((name, hwfet_mpg, hwfet_co2))) => {
            let ftp = cycle_run(vehicle, "ftp75", ambient_c)?;
            let corrected = ftp.hybrid.is_some();
            ftp.test_fuel_economy().map(|t| {
                let mut l = FuelLabel::derived(&name, t, (hwfet_mpg, hwfet_co2));
                if corrected {
                    l.method = "derived 5-cycle of J1711-corrected tests".to_string();
                }
                l
            })
        }
        _ => None,
    };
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
        fuel,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// EPA's derived formulas by hand: FTP 36.2 mpg gives city 1/(0.003259 + 1.1805/36.2) =
    /// 27.879 mpg; HWFET 57.1 gives highway 1/(0.001376 + 1.3466/57.1) = 40.065; combined
    /// 1/(0.55/27.879 + 0.45/40.065) = 32.30.
    #[test]
    fn the_derived_five_cycle_formulas() {
        let l = FuelLabel::derived("gasoline", (36.2, 245.6), (57.1, 155.9));
        assert!((l.city_mpg - 27.879).abs() < 1e-3, "{}", l.city_mpg);
        assert!((l.highway_mpg - 40.065).abs() < 1e-3, "{}", l.highway_mpg);
        assert!((l.combined_mpg - 32.30).abs() < 1e-2, "{}", l.combined_mpg);
        assert!((l.co2_g_per_mi - (0.55 * 245.6 + 0.45 * 155.9)).abs() < 1e-9);
    }
}
