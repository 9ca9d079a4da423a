//! `evsim size`: the shipped examples size their vehicles, the designs run as written, and a
//! specification that cannot be met fails saying why.

mod common;

use common::{stderr, Sandbox};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

fn json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn the_examples_size_their_vehicles_and_the_designs_meet_them_when_run() {
    let sb = Sandbox::new();
    let spec = format!("{ROOT}/examples/size-wltc-400km.toml");
    let o = sb.evsim(&["size", &spec, "--out", "s"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(
        table.contains("range_km") && table.contains("zero_to_100_kmh_s"),
        "{table}"
    );
    let s = json(&sb.path("s/sizing.json"));
    assert_eq!(s["feasible"], true);
    for key in [
        "battery-cells_parallel",
        "motor-peak_power_kw",
        "driveline-gear_ratio",
    ] {
        assert!(sb.path(&format!("s/margins-{key}.png")).exists(), "{key}");
    }
    let checks = s["best"]["checks"].as_array().unwrap();
    assert!(checks.iter().all(|c| c["margin"].as_f64().unwrap() >= 0.0));
    let range = checks.iter().find(|c| c["name"] == "range_km").unwrap();
    // The design's own file, run as `evsim run` runs it: the range sizing.json reports.
    let o = sb.evsim(&[
        "run",
        "--vehicle",
        "s/design.toml",
        "--cycle",
        "wltc3b",
        "--out",
        "r",
        "--summary-only",
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let run = json(&sb.path("r/summary.json"));
    assert_eq!(run["range_km"], range["value"]);
    assert!(run["range_km"].as_f64().unwrap() >= 400.0);
    let o = sb.evsim(&["perf", "--vehicle", "s/design.toml", "--out", "p", "-q"]);
    assert!(o.status.success());
    let perf = json(&sb.path("p/perf.json"));
    assert!(perf["zero_to_100_kmh_s"].as_f64().unwrap() <= 6.0);
}

#[test]
fn a_specification_that_cannot_be_met_fails_naming_the_requirement() {
    let sb = Sandbox::new();
    let spec = sb.write(
        "far.toml",
        &format!(
            "vehicle = \"{ROOT}/vehicles/chevrolet-bolt-ev-2017.toml\"\n\
             [requirements]\nrange_km = 900.0\nrange_cycle = \"udds\"\n\
             [[variable]]\nkey = \"battery.capacity_ah\"\nmin = 15.0\nmax = 60.0\n\
             [mass_model]\nglider_kg = 997.0\n\
             [[mass_model.per_unit]]\nkey = \"battery.capacity_ah\"\nkg_per_unit = 7.5\n"
        ),
    );
    let o = sb.evsim(&["size", spec.to_str().unwrap(), "--out", "f"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("no design within the variables' bounds"));
    assert!(String::from_utf8_lossy(&o.stdout).contains("range_km"));
    let s = json(&sb.path("f/sizing.json"));
    assert_eq!(s["feasible"], false);
    assert_eq!(s["unmet"][0]["name"], "range_km");
    assert!(!sb.path("f/design.toml").exists());
}

#[test]
fn a_pareto_sizing_writes_its_front_and_the_city_ev_its_energy_management() {
    let sb = Sandbox::new();
    let spec = format!("{ROOT}/examples/size-pareto-range.toml");
    let o = sb.evsim(&["size", &spec, "--out", "f", "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(sb.path("f/pareto-front.svg").exists() && sb.path("f/pareto-front.png").exists());
    let s = json(&sb.path("f/sizing.json"));
    let front = s["front"]["designs"].as_array().unwrap();
    let chosen = s["front"]["chosen"].as_u64().unwrap() as usize;
    assert_eq!(s["best"]["values"], front[chosen]["values"]);
    assert_eq!(s["front"]["criteria"], serde_json::json!(["mass", "range"]));
    // The city EV: its design file carries the stage's blending, and runs.
    let spec = format!("{ROOT}/examples/size-city-ev.toml");
    let o = sb.evsim(&["size", &spec, "--out", "c", "--no-plots"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("energy management on udds"));
    let s = json(&sb.path("c/sizing.json"));
    let em = &s["energy_management"];
    assert_eq!(
        em["keys"],
        serde_json::json!(["brakes.regen_full_speed_kmh"])
    );
    let kmh = em["values"][0].as_f64().unwrap();
    let design = std::fs::read_to_string(sb.path("c/design.toml")).unwrap();
    assert!(
        design.contains(&format!("regen_full_speed_kmh = {kmh}")),
        "{design}"
    );
    // `evsim keys sizing` lists the file's keys.
    let o = sb.evsim(&["keys", "sizing"]);
    assert!(o.status.success());
    let keys = String::from_utf8_lossy(&o.stdout);
    assert!(
        keys.contains("requirements.battery_power_margin_pct")
            && keys.contains("energy_management.variable[].key")
    );
}
