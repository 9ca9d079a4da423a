//! A vehicle's keys as the page's key editor shows them: each value the run takes beside what
//! the library's key table says of it (unit, default, valid and typical range, meaning).

use evsim::keys::{find, reads, Kind, Need};
use serde_json::{json, Value};

/// Every value of `table` that `--set` can set (a number, a string, a bool, a list of numbers)
/// and the vehicle's powertrain reads, depth first in the table's (alphabetical) order, as a JSON
/// array of `{path, value, unit, need, valid, typical, meaning}`; a key the table does not
/// describe has its value alone.
pub fn keys_json(table: &toml::Table) -> String {
    let keys = evsim::files::path::leaves(table)
        .into_iter()
        // An array of tables (a motor's units) is not reachable by a dotted path.
        .filter(|(_, v)| {
            !v.as_array()
                .is_some_and(|a| a.iter().any(toml::Value::is_table))
        })
        // The sections of another powertrain that the resolved table fills with defaults (a
        // conventional car's `[charger]`) are not the vehicle's.
        .filter(|(path, _)| {
            find(Kind::Vehicle, path).is_none() || reads(Kind::Vehicle, table, path)
        })
        .map(|(path, v)| entry(&path, v))
        .collect();
    Value::Array(keys).to_string()
}

fn entry(path: &str, value: &toml::Value) -> Value {
    let mut e = json!({ "path": path, "value": value.to_string() });
    if let Some(key) = find(Kind::Vehicle, path) {
        let (need, default) = match key.need {
            Need::Required => ("required", None),
            Need::Default(d) => ("default", Some(d)),
            Need::Optional(what) => ("optional", Some(what)),
            Need::Alternative(what) => ("alternative", Some(what)),
        };
        e["unit"] = key.unit.into();
        e["need"] = need.into();
        e["default"] = default.into();
        e["valid"] = key.valid.into();
        e["typical"] = key.typical.map(|(a, b)| json!([a, b])).into();
        e["meaning"] = key.meaning.into();
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_key_carries_its_value_and_the_key_tables_unit_and_range() {
        let table: toml::Table = toml::from_str(
            "name = \"x\"\n[body]\nmass_kg = 1500.0\n[[motor.unit]]\nmachine = \"a\"\n",
        )
        .unwrap();
        let keys: Vec<Value> = serde_json::from_str(&keys_json(&table)).unwrap();
        let mass = keys.iter().find(|k| k["path"] == "body.mass_kg").unwrap();
        assert_eq!(mass["value"], "1500.0");
        assert_eq!(mass["unit"], "kg");
        assert_eq!(mass["need"], "required");
        assert!(mass["typical"][0].as_f64().unwrap() < 1500.0);
        assert!(!keys
            .iter()
            .any(|k| k["path"].as_str().unwrap().starts_with("motor")));
    }

    #[test]
    fn a_conventional_car_shows_no_electric_drives_keys() {
        let table: toml::Table = toml::from_str(
            "powertrain = \"conventional\"\n[body]\nmass_kg = 1500.0\n[charger]\nefficiency = 0.9\n",
        )
        .unwrap();
        let keys: Vec<Value> = serde_json::from_str(&keys_json(&table)).unwrap();
        let paths: Vec<&str> = keys.iter().map(|k| k["path"].as_str().unwrap()).collect();
        assert_eq!(paths, ["body.mass_kg", "powertrain"]);
    }
}
