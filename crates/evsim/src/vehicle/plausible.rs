//! Typical ranges of a road vehicle's parameters: a value outside them is allowed (a test
//! vehicle may be anything) but is most often a mistake of unit or magnitude (a mass in
//! tonnes, an area in cm², a pack in Wh), so the binary warns, or with `--strict` refuses.

use super::{RoadLoad, Vehicle};

/// A parameter outside its typical range.
#[derive(Debug, Clone, PartialEq)]
pub struct Implausible {
    /// The vehicle file's key (or the figure, for one worked out from several keys).
    pub key: &'static str,
    /// Its value, in `unit`.
    pub value: f64,
    /// The typical range, in `unit`.
    pub typical: (f64, f64),
    /// The unit, as the key names it.
    pub unit: &'static str,
}

impl std::fmt::Display for Implausible {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (lo, hi) = self.typical;
        write!(
            f,
            "{} = {} {} lies outside the typical {lo} to {hi} {} of a road vehicle",
            self.key, self.value, self.unit, self.unit
        )
    }
}

impl Vehicle {
    /// The parameters that lie outside their typical ranges (none for the shipped vehicles).
    pub fn implausible(&self) -> Vec<Implausible> {
        // (key, value, unit); the typical range is the key's in `keys` (one for a figure
        // worked out from several keys, named after the key it stands for).
        let ch = &self.chassis;
        let mut checks: Vec<(&'static str, &'static str, f64, &'static str)> = vec![
            ("body.mass_kg", "body.mass_kg", ch.mass_kg, "kg"),
            (
                "driveline.gear_ratio",
                "driveline.gear_ratio",
                ch.driveline.gear_ratio,
                "",
            ),
            (
                "driveline.wheel_radius_m",
                "driveline.wheel_radius_m",
                ch.driveline.wheel_radius_m,
                "m",
            ),
            ("aux.power_w", "aux.power_w", ch.aux_power_w, "W"),
        ];
        if let Some(b) = self.battery() {
            checks.push((
                "battery capacity (at mean OCV)",
                "battery.capacity_kwh",
                b.capacity_c * b.ocv.mean(0.0, 1.0) / 3.6e6,
                "kWh",
            ));
        }
        match ch.road_load {
            RoadLoad::Physical {
                drag_area_m2,
                rolling_resistance_coefficient,
                air_density_kg_m3,
            } => checks.extend([
                (
                    "road_load: drag_coefficient × frontal_area_m2",
                    DRAG_AREA,
                    drag_area_m2,
                    "m²",
                ),
                (
                    "road_load.rolling_resistance_coefficient",
                    "road_load.rolling_resistance_coefficient",
                    rolling_resistance_coefficient,
                    "",
                ),
                (
                    "road_load.air_density_kg_m3",
                    "road_load.air_density_kg_m3",
                    air_density_kg_m3,
                    "kg/m³",
                ),
            ]),
            RoadLoad::Coastdown {
                a_n, c_n_per_mps2, ..
            } => checks.extend([
                ("road_load.a_n", "road_load.a_n", a_n, "N"),
                (
                    "road_load.c_n_per_mps2",
                    "road_load.c_n_per_mps2",
                    c_n_per_mps2,
                    "N/(m/s)²",
                ),
            ]),
        }
        if let Some(p) = self.powertrain.peak_power_w() {
            checks.push(("motor.peak_power_kw", "motor.peak_power_kw", p / 1e3, "kW"));
        }
        checks
            .into_iter()
            .filter_map(|(key, range_of, value, unit)| {
                let typical = if range_of == DRAG_AREA {
                    DRAG_AREA_TYPICAL
                } else {
                    super::file::reader().typical(range_of)?
                };
                let (lo, hi) = typical;
                (!(lo..=hi).contains(&value)).then_some(Implausible {
                    key,
                    value,
                    typical,
                    unit,
                })
            })
            .collect()
    }
}

/// The drag area, C_d × A, a figure of two keys (`keys` says its range in their meaning).
const DRAG_AREA: &str = "drag area";
const DRAG_AREA_TYPICAL: (f64, f64) = (0.15, 10.0);

#[cfg(test)]
mod tests {
    use super::*;

    const MODEL3: &str = include_str!("../../../../vehicles/tesla-model-3-lr-awd-2022.toml");

    fn with(set: &[&str]) -> Vec<&'static str> {
        let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        let v = Vehicle::from_toml_str("t", MODEL3, &set).unwrap();
        v.implausible().into_iter().map(|i| i.key).collect()
    }

    #[test]
    fn the_shipped_vehicles_are_plausible_and_mistakes_of_magnitude_are_not() {
        for text in [
            MODEL3,
            include_str!("../../../../vehicles/chevrolet-bolt-ev-2017.toml"),
            include_str!("../../../../vehicles/chevrolet-bolt-ev-2020.toml"),
            include_str!("../../../../vehicles/paper-dc-ev.toml"),
        ] {
            let v = Vehicle::from_toml_str("t", text, &[]).unwrap();
            assert_eq!(v.implausible(), [], "{}", v.name);
        }
        assert_eq!(with(&["body.mass_kg=1.2"]), ["body.mass_kg"]);
        assert_eq!(with(&["aux.power_w=250000"]), ["aux.power_w"]);
        // 46 cells in parallel of 4800 Ah (mAh taken for Ah): about 80 MWh.
        assert_eq!(
            with(&["battery.capacity_ah=4800"]),
            ["battery capacity (at mean OCV)"]
        );
        assert_eq!(
            with(&["motor.peak_power_kw=300000"]),
            ["motor.peak_power_kw"]
        );
        // A drag coefficient of 30 on a physical road load: 30 × 2.22 m².
        let physical = MODEL3.replace(
            "a_n = 155.60\nb_n_per_mps = 0.86073\nc_n_per_mps2 = 0.32942\n",
            "drag_coefficient = 30\nfrontal_area_m2 = 2.22\nrolling_resistance_coefficient = 0.0085\n",
        )
        .replace("drag_in_road_load = true", "drag_in_road_load = false");
        let v = Vehicle::from_toml_str("t", &physical, &[]).unwrap();
        let keys: Vec<_> = v.implausible().into_iter().map(|i| i.key).collect();
        assert_eq!(keys, ["road_load: drag_coefficient × frontal_area_m2"]);
        let i = Vehicle::from_toml_str("t", MODEL3, &["body.mass_kg=1.2".into()])
            .unwrap()
            .implausible();
        assert_eq!(
            i[0].to_string(),
            "body.mass_kg = 1.2 kg lies outside the typical 300 to 40000 kg of a road vehicle"
        );
    }
}
