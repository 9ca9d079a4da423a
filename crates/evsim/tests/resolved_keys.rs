//! `Vehicle::resolved_keys`: the values a run takes, defaults included, and nothing else.

use evsim::cycle::builtin;
use evsim::{run, PreparedCycle, RunSpec, Vehicle};

const DC: &str = include_str!("../../../vehicles/paper-dc-ev.toml");
const BOLT: &str = include_str!("../../../vehicles/chevrolet-bolt-ev-2017.toml");

fn get<'a>(t: &'a toml::Table, path: &str) -> Option<&'a toml::Value> {
    let (section, key) = path.split_once('.').unwrap_or(("", path));
    if section.is_empty() {
        return t.get(key);
    }
    t.get(section)?.as_table()?.get(key)
}

#[test]
fn defaults_fill_the_keys_a_file_leaves_out() {
    // The DC vehicle without its last sections, [brakes], [aux] and [charger]: their documented
    // defaults (full regeneration from 12 km/h, fading to none at 3 km/h; no auxiliary draw; a
    // lossless charger) are what a run takes.
    let text = &DC[..DC.find("[brakes]").unwrap()];
    assert!(!text.contains("[aux]") && !text.contains("[charger]"));
    let t = Vehicle::resolved_keys("dc", text, &[]).unwrap();
    assert_eq!(
        get(&t, "brakes.regen_max_fraction").and_then(|v| v.as_float()),
        Some(1.0)
    );
    assert_eq!(
        get(&t, "brakes.regen_zero_speed_kmh").and_then(|v| v.as_float()),
        Some(3.0)
    );
    assert_eq!(
        get(&t, "brakes.regen_full_speed_kmh").and_then(|v| v.as_float()),
        Some(12.0)
    );
    assert_eq!(get(&t, "aux.power_w").and_then(|v| v.as_float()), Some(0.0));
    assert_eq!(
        get(&t, "charger.efficiency").and_then(|v| v.as_float()),
        Some(1.0)
    );
    // An optional key without a default stays out rather than appearing as a made-up value.
    assert!(get(&t, "charger.standby_w").is_none());
}

#[test]
fn overrides_show_and_unknown_keys_are_refused() {
    let set = ["body.mass_kg=1900".to_string()];
    let t = Vehicle::resolved_keys("bolt", BOLT, &set).unwrap();
    assert_eq!(
        get(&t, "body.mass_kg").and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64))),
        Some(1900.0)
    );
    let bad = ["body.mass_lb=1900".to_string()];
    let e = Vehicle::resolved_keys("bolt", BOLT, &bad)
        .unwrap_err()
        .to_string();
    assert!(e.contains("mass_lb"), "{e}");
}

#[test]
fn the_resolved_table_runs_exactly_as_the_file() {
    // Written out and read back, the resolved keys are the same vehicle: the same UDDS figures
    // to the last bit (so no default is missing or different).
    let cycle = PreparedCycle::new(&builtin("udds").unwrap());
    for (name, text) in [("dc", DC), ("bolt", BOLT)] {
        let t = Vehicle::resolved_keys(name, text, &[]).unwrap();
        let again = toml::to_string(&t).unwrap();
        let a = Vehicle::from_toml_str(name, text, &[]).unwrap();
        let b = Vehicle::from_toml_str(name, &again, &[]).unwrap();
        let o = RunSpec::backward();
        let (ra, rb) = (
            run(&a, &cycle, &o).unwrap().summary,
            run(&b, &cycle, &o).unwrap().summary,
        );
        assert_eq!(
            ra.consumption_wh_per_km.to_bits(),
            rb.consumption_wh_per_km.to_bits(),
            "{name}"
        );
        assert_eq!(
            ra.regen_energy_wh.to_bits(),
            rb.regen_energy_wh.to_bits(),
            "{name}"
        );
    }
}
