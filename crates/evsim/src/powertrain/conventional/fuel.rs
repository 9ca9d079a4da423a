//! Fuels: heating value, density and carbon, from one table with its sources, so that a run's
//! fuel mass gives its volume, energy, economy and CO2 alike.
//!
//! Sources:
//! - Gasoline: the EPA's Tier 2 certification fuel (40 CFR 1065.710, the test car list's
//!   `Tier 2 Cert Gasoline`): specific gravity 0.7430 and carbon weight fraction 0.8640
//!   (midpoints of the specification's ranges, as the EPA's own fuel-economy calculation of
//!   40 CFR 600.113-12 uses them), net heating value 18,450 BTU/lb (42.92 MJ/kg).
//! - Diesel: the US DOE Alternative Fuels Data Center's "Fuel Properties Comparison" (2021):
//!   lower heating value 42.6 MJ/kg (128,488 BTU/gal at 0.846 kg/L), density 0.846 kg/L, carbon
//!   0.87 by mass.
//! - E85: the same table's E85 (about 74 % ethanol as sold): lower heating value 29.2 MJ/kg,
//!   density 0.781 kg/L, carbon 0.576 by mass.
//!
//! - Hydrogen: the US DOE Hydrogen Program's "Hydrogen Fuel Cell" and HyARC property tables:
//!   lower heating value 119.96 MJ/kg, 0.0402 kg/L compressed to 70 MPa at 15 °C, no carbon;
//!   the EPA's test car list gives a fuel-cell car's economy in miles per kilogram (a kilogram
//!   holds about a gallon of gasoline's energy, 33.3 kWh against 33.7), so a hydrogen "gallon"
//!   here is a kilogram: `fuel_economy_mpg` is miles per kilogram, the litres are the
//!   compressed gas's.
//!
//! The EPA's own CO2 factors (8,887 g a gallon of gasoline, 10,180 of diesel, for retail fuels)
//! serve as the tests' check: the table gives 8,904 and 10,209 (0.2 % and 0.3 % above them).

/// A fuel's physical constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fuel {
    /// Its name as a vehicle file gives it (`fuel.kind`).
    pub name: &'static str,
    /// Lower heating value, J/kg.
    pub lower_heating_value_j_per_kg: f64,
    /// Density, kg/L.
    pub density_kg_per_l: f64,
    /// Carbon, by mass.
    pub carbon_fraction: f64,
    /// The mass a test counts as a gallon where that is not a volume (hydrogen's kilogram),
    /// kg; `None`: a US gallon of the liquid.
    pub gallon_kg: Option<f64>,
}

/// Litres in a US gallon (exact).
pub const L_PER_US_GALLON: f64 = 3.785_411_784;
/// The molar masses of CO2 and of carbon, g/mol.
const CO2_PER_C: f64 = 44.009 / 12.011;

/// Every fuel a vehicle file names.
pub const FUELS: [Fuel; 3] = [
    Fuel {
        name: "gasoline",
        lower_heating_value_j_per_kg: 18_450.0 * 1055.056 / 0.453_592_37,
        density_kg_per_l: 0.7430,
        carbon_fraction: 0.8640,
        gallon_kg: None,
    },
    Fuel {
        name: "diesel",
        lower_heating_value_j_per_kg: 42.6e6,
        density_kg_per_l: 0.846,
        carbon_fraction: 0.87,
        gallon_kg: None,
    },
    Fuel {
        name: "e85",
        lower_heating_value_j_per_kg: 29.2e6,
        density_kg_per_l: 0.781,
        carbon_fraction: 0.576,
        gallon_kg: None,
    },
];

/// Hydrogen, as a fuel-cell car stores it (not a `[fuel]` kind: a fuel-cell car's tank is
/// `fuel_cell.tank_kg`).
pub const HYDROGEN: Fuel = Fuel {
    name: "hydrogen",
    lower_heating_value_j_per_kg: 119.96e6,
    density_kg_per_l: 0.0402,
    carbon_fraction: 0.0,
    gallon_kg: Some(1.0),
};

impl Fuel {
    /// The fuel named `name`.
    pub fn named(name: &str) -> Option<Fuel> {
        FUELS.iter().copied().find(|f| f.name == name)
    }

    /// The mass of fuel holding chemical energy `j` (J), kg.
    pub fn kg_of_j(&self, j: f64) -> f64 {
        j / self.lower_heating_value_j_per_kg
    }

    /// The volume of `kg` of fuel, L.
    pub fn litres(&self, kg: f64) -> f64 {
        kg / self.density_kg_per_l
    }

    /// The CO2 from burning `kg` of fuel completely, g.
    pub fn co2_g(&self, kg: f64) -> f64 {
        kg * 1e3 * self.carbon_fraction * CO2_PER_C
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table's CO2 a gallon against the EPA's factors for retail fuels, within 0.5 %.
    #[test]
    fn co2_a_gallon_is_the_epas() {
        for (name, epa_g) in [("gasoline", 8_887.0), ("diesel", 10_180.0)] {
            let f = Fuel::named(name).unwrap();
            let g = f.co2_g(L_PER_US_GALLON * f.density_kg_per_l);
            assert!((g / epa_g - 1.0).abs() < 0.005, "{name}: {g} g/gal");
        }
    }

    /// A gallon of the certification gasoline holds about the 33.705 kWh the EPA counts a
    /// gallon for MPGe (within 1.5 %: the MPGe figure is retail gasoline's).
    #[test]
    fn a_gallon_of_gasoline_is_about_33_7_kwh() {
        let f = Fuel::named("gasoline").unwrap();
        let kwh = L_PER_US_GALLON * f.density_kg_per_l * f.lower_heating_value_j_per_kg / 3.6e6;
        assert!((kwh / 33.705 - 1.0).abs() < 0.015, "{kwh} kWh");
        assert!(Fuel::named("kerosene").is_none());
    }
}
