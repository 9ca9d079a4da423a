//! The hybrids and the fuel-cell car end to end: their reports, their optimum, their figures.

mod common;

use common::{stderr, Sandbox};

/// A fuel-cell car reports hydrogen in miles per kilogram, its stack's and converter's losses
/// and no engine; its label in miles per kilogram. A hybrid run at an ambient is not warned
/// that the ambient changes nothing (its engine is soaked at it).
#[test]
fn a_fuel_cell_car_speaks_of_hydrogen_and_a_hybrid_of_its_engine() {
    let sb = Sandbox::new();
    let mirai = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../vehicles/toyota-mirai-2022.toml"
    );
    let o = sb.evsim(&[
        "run",
        "--vehicle",
        mirai,
        "--cycle",
        "hwfet",
        "--no-plots",
        "--out",
        "m",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    for says in [
        "kg of hydrogen",
        "mi/kg",
        "fuel cell heat",
        "DC/DC",
        "fuel cell on",
        "none: a fuel-cell car",
    ] {
        assert!(text.contains(says), "{says}: {text}");
    }
    assert!(!text.contains("engine"), "{text}");
    let o = sb.evsim(&["label", "--vehicle", mirai]);
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains("mi/kg (label)") && !text.contains("mpg"),
        "{text}"
    );
    let prius = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../vehicles/toyota-prius-2022.toml"
    );
    let o = sb.evsim(&[
        "run",
        "--vehicle",
        prius,
        "--cycle",
        "udds",
        "--ambient-c",
        "-7",
        "-q",
        "--no-plots",
        "--out",
        "p",
    ]);
    assert!(
        o.status.success() && !stderr(&o).contains("changes nothing"),
        "{}",
        stderr(&o)
    );
}

/// `optimum` sets the dynamic-programming optimum beside ECMS's runs for a power split, and
/// refuses a car it has none for, saying why.
#[test]
fn optimum_prints_the_bound_and_refuses_a_conventional_car() {
    let sb = Sandbox::new();
    let prius = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../vehicles/toyota-prius-2022.toml"
    );
    let o = sb.evsim(&[
        "optimum",
        "--vehicle",
        prius,
        "--cycle",
        "udds",
        "--nodes",
        "101",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    for says in [
        "optimum, no net change",
        "ecms, as run",
        "ecms, no minimum on-time, J1711-corrected",
    ] {
        assert!(text.contains(says), "{says}: {text}");
    }
    // As run, ECMS burns more than the optimum to its own final SOC.
    let line = text.lines().find(|l| l.contains("ecms, as run")).unwrap();
    assert!(line.contains("(+"), "{line}");
    let camry = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../vehicles/toyota-camry-le-2.5-8at-2022.toml"
    );
    let o = sb.evsim(&["optimum", "--vehicle", camry]);
    assert!(
        !o.status.success() && stderr(&o).contains("\"conventional\""),
        "{}",
        stderr(&o)
    );
}

/// A hybrid's run draws its modes and power flows, with each part it has and none it has not.
#[test]
fn a_hybrid_run_draws_its_modes_and_power_flows() {
    let sb = Sandbox::new();
    let accord = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../vehicles/honda-accord-hybrid-2022.toml"
    );
    let o = sb.evsim(&[
        "run",
        "--vehicle",
        accord,
        "--cycle",
        "udds",
        "-q",
        "--out",
        "a",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = std::fs::read_to_string(sb.path("a/hybrid.svg")).unwrap();
    for says in [
        "Modes and power flows",
        "engine",
        "generator (electrical)",
        "battery",
        "mode",
    ] {
        assert!(svg.contains(says), "{says}");
    }
    assert!(!svg.contains("fuel cell"));
    let csv = std::fs::read_to_string(sb.path("a/timeseries.csv")).unwrap();
    assert!(csv.lines().next().unwrap().ends_with("engine_power_w"));
}
