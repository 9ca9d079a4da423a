//! The thermal run's figures: the temperatures and the HVAC over a run, and consumption and
//! range against the ambient temperature.

use super::results::ThermalHistory;

/// The thermal figure: the pack's and the cabin's temperatures, the HVAC's heat and electrical
/// power, and the factor on the pack's resistances, over the thermal steps.
pub fn thermal_figure<'a>(
    h: &'a ThermalHistory,
    vehicle: &str,
    cycle: &str,
) -> crate::output::plot::Figure<'a> {
    use crate::output::plot::{Figure, Panel, Series};
    Figure {
        name: "thermal".into(),
        title: format!("Thermal: {vehicle} on {cycle}"),
        x_label: "time (s)".into(),
        x: &h.time_s,
        panels: vec![
            Panel::new(
                "temperature (°C)",
                vec![
                    Series::new("cabin", &h.cabin_c, 1.0),
                    Series::new("pack", &h.pack_c, 1.0),
                ],
            ),
            Panel::new(
                "HVAC (kW)",
                vec![
                    Series::new("heat into the cabin", &h.hvac_heat_w, 1e-3),
                    Series::new("electrical", &h.hvac_electrical_w, 1e-3),
                ],
            ),
            Panel::new(
                "resistance factor",
                vec![Series::new("", &h.resistance_factor, 1.0)],
            ),
        ],
    }
}

/// A temperature sweep's figure: consumption, range and the HVAC's energy against ambient
/// temperature (`x`, °C), one point a run.
pub fn temperature_sweep_figure<'a>(
    x: &'a [f64],
    wall_wh_per_mi: &'a [f64],
    range_km: &'a [f64],
    hvac_wh: &'a [f64],
    title: String,
) -> crate::output::plot::Figure<'a> {
    use crate::output::plot::{Figure, Panel, Series};
    Figure {
        name: "temperature_sweep".into(),
        title,
        x_label: "ambient temperature (°C)".into(),
        x,
        panels: vec![
            Panel::new(
                "wall energy (Wh/mi)",
                vec![Series::new("", wall_wh_per_mi, 1.0)],
            ),
            Panel::new("range (km)", vec![Series::new("", range_km, 1.0)]),
            Panel::new("HVAC electrical (Wh)", vec![Series::new("", hvac_wh, 1.0)]),
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_timeseries_takes_the_temperatures_between_step_ends_and_the_powers_of_its_step() {
        // Steps ending at 60 and 120 s, a soak after the second (its row at 120 s as well).
        let h = ThermalHistory {
            time_s: vec![0.0, 60.0, 120.0, 120.0, 180.0],
            pack_c: vec![0.0, 6.0, 12.0, 10.0, 16.0],
            cabin_c: vec![0.0, 30.0, 60.0, 40.0, 70.0],
            hvac_heat_w: vec![0.0, 100.0, 200.0, 0.0, 300.0],
            hvac_electrical_w: vec![0.0, 50.0, 100.0, 0.0, 150.0],
            resistance_factor: vec![2.0, 2.0, 1.5, 1.4, 1.2],
        };
        let [pack, cabin, heat, power, factor] =
            h.at_times(&[0.0, 30.0, 60.0, 120.0, 150.0, 999.0]);
        assert_eq!(pack.1, [0.0, 3.0, 6.0, 12.0, 13.0, 16.0]);
        assert_eq!(cabin.1, [0.0, 15.0, 30.0, 60.0, 55.0, 70.0]);
        assert_eq!(heat.1, [0.0, 100.0, 100.0, 200.0, 300.0, 300.0]);
        assert_eq!(power.1, [0.0, 50.0, 50.0, 100.0, 150.0, 150.0]);
        assert_eq!(factor.1, [2.0, 2.0, 2.0, 1.5, 1.2, 1.2]);
        assert_eq!(
            [pack.0, cabin.0, heat.0, power.0, factor.0],
            [
                "pack_c",
                "cabin_c",
                "hvac_heat_w",
                "hvac_electrical_w",
                "resistance_factor"
            ]
        );
    }
}
