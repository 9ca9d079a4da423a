//! A vehicle file read once, from which vehicles with some numeric keys changed are built
//! without reading the whole file again: only the sections those keys fall in are read anew.
//! A sweep builds each case's vehicle this way; reading the whole table again for every case
//! was about two thirds of the cost of building it.

use super::file::{Reuse, VehicleFile};
use super::Vehicle;
use crate::error::Result;
use crate::files::path::set_value;

/// A parsed vehicle-file table and the file read from it.
#[derive(Debug, Clone)]
pub struct VehicleTemplate {
    table: toml::Table,
    file: VehicleFile,
    /// The file's motor, inverter and battery, built once: a case that leaves their sections
    /// as they are takes a copy instead of building them again.
    reuse: Reuse,
}

impl VehicleTemplate {
    /// Reads the table once (`origin` names it in errors).
    pub fn new(origin: &str, table: toml::Table) -> Result<Self> {
        let file = VehicleFile::from_table(origin, table.clone())?;
        let reuse = file.reusable();
        Ok(Self { table, file, reuse })
    }

    /// The vehicle with each `(key, value)` of `values` set: the vehicle, or the error, that
    /// [`Vehicle::from_table`] gives for the table with those values set.
    pub fn build(&self, origin: &str, values: &[(&str, f64)]) -> Result<Vehicle> {
        match self.with_sections(values) {
            Some((file, fresh)) => file.build_reusing(origin, &self.reuse, &fresh),
            // A key outside the sections, or a value a section refuses: the whole table again,
            // whose error names the key in full.
            None => {
                let mut table = self.table.clone();
                for &(key, value) in values {
                    let v = numeric(&table, key, value);
                    set_value(&mut table, key, v)
                        .map_err(|m| crate::Error::invalid(origin, key, m))?;
                }
                Vehicle::from_table(origin, table)
            }
        }
    }

    /// The file with the sections that `values` change read anew, and their names, or `None`
    /// where that cannot stand for reading the whole table.
    fn with_sections<'k>(&self, values: &[(&'k str, f64)]) -> Option<(VehicleFile, Vec<&'k str>)> {
        let mut file = self.file.clone();
        let mut done: Vec<&str> = Vec::with_capacity(values.len());
        for &(key, _) in values {
            let (section, _) = key.split_once('.')?;
            if done.contains(&section) {
                continue;
            }
            done.push(section);
            let mut table = match self.table.get(section) {
                Some(v) => v.as_table()?.clone(),
                None => toml::Table::new(),
            };
            for &(k, v) in values {
                if let Some(rest) = k.strip_prefix(section).and_then(|r| r.strip_prefix('.')) {
                    let v = numeric(&table, rest, v);
                    set_value(&mut table, rest, v).ok()?;
                }
            }
            file.set_section(section, table).ok()?;
        }
        Some((file, done))
    }
}

/// `value` as the table holds the key: a whole number where the file writes an integer there
/// (cells in series, say), else a float.
fn numeric(table: &toml::Table, path: &str, value: f64) -> toml::Value {
    match crate::files::path::get_value(table, path) {
        Some(toml::Value::Integer(_)) if value.fract() == 0.0 && value.abs() < 9e15 => {
            toml::Value::Integer(value as i64)
        }
        _ => toml::Value::Float(value),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MODEL3: &str = include_str!("../../../../vehicles/tesla-model-3-lr-awd-2022.toml");
    const PAPER_DC: &str = include_str!("../../../../vehicles/paper-dc-ev.toml");

    /// The template against setting the values in the whole table and reading it again;
    /// whether the sections alone were read (`Some`) must be `sections_only`.
    fn check(text: &str, values: &[(&str, f64)], sections_only: bool) -> bool {
        let table: toml::Table = toml::from_str(text).unwrap();
        let t = VehicleTemplate::new("v", table.clone()).unwrap();
        assert_eq!(
            t.with_sections(values).is_some(),
            sections_only,
            "{values:?}"
        );
        let fast = t.build("v (case 1)", values);
        let mut whole = table;
        let slow = values
            .iter()
            .try_for_each(|&(k, v)| {
                set_value(&mut whole, k, toml::Value::Float(v))
                    .map_err(|m| crate::Error::invalid("v (case 1)", k, m))
            })
            .and_then(|()| Vehicle::from_table("v (case 1)", whole));
        match (&fast, &slow) {
            (Ok(a), Ok(b)) => assert_eq!(a, b, "{values:?}"),
            (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string(), "{values:?}"),
            _ => panic!("{values:?}: {fast:?} against {slow:?}"),
        }
        fast.is_ok()
    }

    #[test]
    fn sections_read_anew_give_the_vehicle_the_whole_table_gives() {
        // One key in every section, keys in two sections at once, a nested section (the paper
        // car's gain controller), and a section the file leaves out.
        for (text, values) in [
            (PAPER_DC, &[("motor.gain_controller.kp_per_v", 0.003)][..]),
            (
                PAPER_DC,
                &[
                    ("road_load.drag_coefficient", 0.25),
                    ("body.mass_kg", 1300.0),
                ],
            ),
        ]
        .into_iter()
        .chain(EACH_SECTION.iter().map(|v| (MODEL3, *v)))
        {
            assert!(check(text, values, true), "{values:?} was refused");
        }
        let mut no_aux: toml::Table = toml::from_str(MODEL3).unwrap();
        no_aux.remove("aux");
        let no_aux = toml::to_string(&no_aux).unwrap();
        assert!(check(&no_aux, &[("aux.power_w", 500.0)], true));
    }

    /// One key in each section of the Model 3 file (two in some).
    const EACH_SECTION: [&[(&str, f64)]; 9] = [
        &[("body.mass_kg", 1500.0)],
        &[("road_load.c_n_per_mps2", 0.3), ("body.mass_kg", 2100.0)],
        &[("driveline.gear_ratio", 8.0)],
        &[
            ("motor.peak_power_kw", 150.0),
            ("motor.peak_torque_nm", 300.0),
        ],
        &[("inverter.efficiency", 0.95)],
        &[
            ("battery.capacity_ah", 5.0),
            ("battery.resistance_ohm", 0.025),
        ],
        &[("brakes.regen_max_fraction", 0.5)],
        &[("aux.power_w", 1200.0)],
        &[("charger.efficiency", 0.85)],
    ];

    #[test]
    fn refused_values_give_the_whole_tables_error() {
        // A float where a count is due, an unknown key, a key outside every section: the
        // whole table is read again, for its error.
        for values in [
            &[("battery.cells_series", 96.5)][..],
            &[("body.no_such_key", 1.0)],
            &[("name", 1.0)],
            &[("no_section.key", 1.0)],
        ] {
            assert!(!check(MODEL3, values, false), "{values:?} was accepted");
        }
    }

    #[test]
    fn a_value_the_checks_refuse_is_refused_from_the_sections_alone() {
        // The section reads; the vehicle's own checks refuse the value, naming the key in full.
        assert!(!check(MODEL3, &[("body.mass_kg", -5.0)], true));
    }
}
