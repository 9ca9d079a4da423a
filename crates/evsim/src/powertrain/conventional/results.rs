//! What a conventional drive's run adds to its summary: the fuel burned, in the units labels
//! and the EPA's list use.

use serde::{Deserialize, Serialize};

use super::fuel::{Fuel, L_PER_US_GALLON};

/// Metres in a mile (exact).
const M_PER_MI: f64 = 1_609.344;

/// A run's fuel (`fuel` in `summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FuelSummary {
    /// The fuel (`gasoline`, `diesel`, `e85`).
    pub fuel: String,
    /// Mass, kg.
    pub fuel_kg: f64,
    /// Volume, L.
    pub fuel_l: f64,
    /// Chemical energy at the lower heating value, Wh.
    pub fuel_energy_wh: f64,
    /// Miles per US gallon of the fuel, unadjusted (0 where none was burned or no distance
    /// covered): on the FTP-75 the composite the EPA weighs (see `fuel_economy_basis`).
    pub fuel_economy_mpg: f64,
    /// What `fuel_economy_mpg` is of: `"cycle"` (the whole run), or `"ftp_composite"` (43 %
    /// the cold-start UDDS, bags 1 and 2; 57 % the hot-start, bags 3 and 2; 40 CFR 600.113).
    pub fuel_economy_basis: String,
    /// Litres per 100 km (of the same basis as `fuel_economy_mpg`).
    pub fuel_l_per_100km: f64,
    /// CO2 from burning it completely, g per mile (of the same basis).
    pub co2_g_per_mi: f64,
    /// Steps in each gear, first gear first.
    pub steps_in_gear: Vec<usize>,
    /// Upshifts and downshifts.
    pub shifts: usize,
    /// The engine's temperatures.
    pub engine: EngineTemperatures,
    /// On the FTP-75, each bag's miles per gallon (cold start, stabilised, hot start).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ftp_bags_mpg: Option<[f64; 3]>,
}

/// The engine's thermal node over a run (`fuel.engine` in `summary.json`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct EngineTemperatures {
    /// At the start, °C.
    pub start_c: f64,
    /// At the end, °C.
    pub end_c: f64,
    /// When its thermostat first opened, s from the start (0: warm from the start; absent:
    /// never).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub warm_after_s: Option<f64>,
}

impl EngineTemperatures {
    /// Of the node at a run's end.
    pub fn of(n: &super::warmup::Node) -> Self {
        EngineTemperatures {
            start_c: n.start_c,
            end_c: n.engine_c,
            warm_after_s: n.warm_after_s,
        }
    }
}

impl FuelSummary {
    /// The figures of `kg` of `fuel` over `distance_m`.
    pub fn of(
        fuel: &Fuel,
        kg: f64,
        distance_m: f64,
        steps_in_gear: Vec<usize>,
        shifts: usize,
    ) -> Self {
        let l = fuel.litres(kg);
        let per = |x: f64| if distance_m > 0.0 { x } else { 0.0 };
        FuelSummary {
            fuel: fuel.name.to_string(),
            fuel_kg: kg,
            fuel_l: l,
            fuel_energy_wh: kg * fuel.lower_heating_value_j_per_kg / 3600.0,
            fuel_economy_basis: "cycle".to_string(),
            fuel_economy_mpg: match fuel.gallon_kg {
                _ if l <= 0.0 => 0.0,
                Some(g) => per(distance_m / M_PER_MI / (kg / g)),
                None => per(distance_m / M_PER_MI / (l / L_PER_US_GALLON)),
            },
            fuel_l_per_100km: per(l / (distance_m / 1e5)),
            co2_g_per_mi: per(fuel.co2_g(kg) / (distance_m / M_PER_MI)),
            steps_in_gear,
            shifts,
            engine: EngineTemperatures::default(),
            ftp_bags_mpg: None,
        }
    }
}

impl FuelSummary {
    /// The FTP-75's composite (economy, litres per 100 km and CO2) in place of the whole run's
    /// figures, from the fuel energy weighted over its bags, `weighted_wh_per_mi` (`run::ftp`'s weighting of the store's energy), and
    /// each bag's figure from its fuel energy, J, and distance, m (`bags`).
    pub fn weigh_ftp(&mut self, fuel: &Fuel, weighted_wh_per_mi: f64, bags: [(f64, f64); 3]) {
        // A gallon's mass and volume: a US gallon of a liquid, or the mass a test counts as
        // one (hydrogen's kilogram) and its volume.
        let (gallon_kg, gallon_l) = match fuel.gallon_kg {
            Some(g) => (g, g / fuel.density_kg_per_l),
            None => (L_PER_US_GALLON * fuel.density_kg_per_l, L_PER_US_GALLON),
        };
        let j_per_gallon = match fuel.gallon_kg {
            Some(g) => g * fuel.lower_heating_value_j_per_kg,
            None => L_PER_US_GALLON * fuel.density_kg_per_l * fuel.lower_heating_value_j_per_kg,
        };
        if weighted_wh_per_mi > 0.0 {
            let mpg = j_per_gallon / 3600.0 / weighted_wh_per_mi;
            self.fuel_economy_mpg = mpg;
            self.fuel_l_per_100km = gallon_l * 100.0 / (mpg * M_PER_MI / 1e3);
            self.co2_g_per_mi = fuel.co2_g(gallon_kg) / mpg;
            self.fuel_economy_basis = "ftp_composite".to_string();
        }
        let mpg = |(j, m): (f64, f64)| {
            if j > 0.0 {
                m / M_PER_MI / (j / j_per_gallon)
            } else {
                0.0
            }
        };
        self.ftp_bags_mpg = Some(bags.map(mpg));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One US gallon of gasoline over 30 miles: 30 mpg, 7.8405 L/100 km (235.215/30), and the
    /// gallon's CO2 over 30 miles.
    #[test]
    fn a_gallon_over_thirty_miles() {
        let f = Fuel::named("gasoline").unwrap();
        let kg = L_PER_US_GALLON * f.density_kg_per_l;
        let s = FuelSummary::of(&f, kg, 30.0 * M_PER_MI, vec![], 0);
        assert!((s.fuel_economy_mpg - 30.0).abs() < 1e-9);
        assert!((s.fuel_l_per_100km - 235.214_583 / 30.0).abs() < 1e-6);
        assert!((s.co2_g_per_mi - f.co2_g(kg) / 30.0).abs() < 1e-9);
        // Weighted at the gallon's energy over 25 miles: 25 mpg, the composite.
        let mut w = s.clone();
        let gallon_j = kg * f.lower_heating_value_j_per_kg;
        let bags = [
            (gallon_j, 20.0 * M_PER_MI),
            (2.0 * gallon_j, 50.0 * M_PER_MI),
            (0.0, 1.0),
        ];
        w.weigh_ftp(&f, gallon_j / 3600.0 / 25.0, bags);
        assert!((w.fuel_economy_mpg - 25.0).abs() < 1e-9);
        assert!((w.fuel_l_per_100km - 235.214_583 / 25.0).abs() < 1e-6);
        assert!((w.co2_g_per_mi - f.co2_g(kg) / 25.0).abs() < 1e-9);
        let [b1, b2, b3] = w.ftp_bags_mpg.unwrap();
        assert!((b1 - 20.0).abs() < 1e-9 && (b2 - 25.0).abs() < 1e-9 && b3 == 0.0);
        assert_eq!(w.fuel_economy_basis, "ftp_composite");
        let none = FuelSummary::of(&f, 0.0, 0.0, vec![], 0);
        assert_eq!(
            (
                none.fuel_economy_mpg,
                none.fuel_l_per_100km,
                none.co2_g_per_mi
            ),
            (0.0, 0.0, 0.0)
        );
    }
}
