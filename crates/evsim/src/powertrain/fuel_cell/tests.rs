//! The fuel-cell car: its stack and point by hand, its runs' ledgers and its refusals.
use super::*;
use crate::cycle::builtin;
use crate::run::{run, PreparedCycle, RunSpec};
use crate::vehicle::Vehicle;

const MIRAI: &str = include_str!("../../../../../vehicles/toyota-mirai-2022.toml");

fn vehicle(overrides: &[&str]) -> Vehicle {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Vehicle::from_toml_str("mirai", MIRAI, &o).unwrap()
}

fn drive(v: &Vehicle) -> &FuelCell {
    match &v.powertrain {
        crate::powertrain::Powertrain::FuelCell(p) => p,
        _ => panic!("not a fuel-cell car"),
    }
}

/// FASTSim's curve: 60 % at a fifth of the rating (25.6 kW of 128 burns 42.67 kW of
/// hydrogen), 59 % halfway from a fifth to two fifths (38.4 kW burns 65.08 kW); none at none.
#[test]
fn the_stack_burns_its_net_power_over_its_efficiency() {
    let v = vehicle(&[]);
    let s = &drive(&v).stack;
    assert!((s.hydrogen_w(25.6e3) - 25.6e3 / 0.60).abs() < 1e-6);
    assert!((s.hydrogen_w(38.4e3) - 38.4e3 / 0.59).abs() < 1e-6);
    assert_eq!(s.hydrogen_w(0.0), 0.0);
}

/// The stack's 20 kW pass the converter at 97 % into the link; the machine's inverter draws
/// its electrical power over 97 %; the pack gives the difference.
#[test]
fn a_point_by_hand() {
    let v = vehicle(&[]);
    let d = drive(&v);
    let room = PackRoom {
        discharge: 1e6,
        charge: -1e6,
    };
    let rpm = std::f64::consts::PI / 30.0;
    let (w, t) = (4000.0 * rpm, 80.0);
    let p = d.point((w, t), 20e3, room).unwrap();
    let e = d.motor.electrical_power(w, t).0;
    assert!((p.generator_electrical + 19.4e3).abs() < 1e-9);
    assert!((p.dc - (e / 0.97 - 19.4e3)).abs() < 1e-9);
    assert!((p.engine.fuel - d.stack.hydrogen_w(20e3)).abs() < 1e-9);
    assert_eq!(p.mode, Mode::Engine);
    assert!((p.shaft - 80.0 * w).abs() < 1e-9);
    let off = d.point((w, t), 0.0, room).unwrap();
    assert_eq!((off.mode, off.engine.fuel), (Mode::Electric, 0.0));
}

/// Every run's ledger closes with the stack's heat and the converter's loss in it, its
/// hydrogen's figures are miles per kilogram and no CO2, and the trace is followed.
#[test]
fn every_run_closes_its_ledger_in_hydrogen() {
    let v = vehicle(&[]);
    for cycle in ["udds", "hwfet", "us06", "ftp75"] {
        let c = PreparedCycle::new(&builtin(cycle).unwrap());
        let s = run(&v, &c, &RunSpec::backward()).unwrap().summary;
        assert!(s.ledger.closure_relative_error < 1e-9, "{cycle}");
        assert!(
            s.trace_miss_max_kmh < 1.0,
            "{cycle}: {}",
            s.trace_miss_max_kmh
        );
        assert!((s.soc_final - 0.55).abs() < 0.15, "{cycle}");
        let line = |k: &str| s.ledger.wh(k).unwrap();
        let fuel = line("fuel_wh");
        // The stack's heat is its hydrogen less its net power: 40 to 60 % on these loads.
        let heat = line("fuel_cell_wh") / fuel;
        assert!((0.4..0.6).contains(&heat), "{cycle}: {heat}");
        assert!(line("dc_dc_wh") > 0.0);
        let f = s.fuel.as_ref().unwrap();
        assert_eq!(f.fuel, "hydrogen");
        if cycle != "ftp75" {
            let mi_per_kg = s.distance_km / 1.609344 / f.fuel_kg;
            assert!(
                (f.fuel_economy_mpg / mi_per_kg - 1.0).abs() < 1e-12,
                "{cycle}"
            );
        }
        assert_eq!(f.co2_g_per_mi, 0.0);
    }
}

/// A curve that does not run from none to the rating, an efficiency above 1, a missing
/// [fuel_cell], another kind's [engine] and the rule-based controller are refused by key.
#[test]
fn bad_fuel_cell_files_are_refused_with_their_key() {
    let refused = |text: &str, set: &[&str], key: &str| {
        let o: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        let e = Vehicle::from_toml_str("x", text, &o)
            .unwrap_err()
            .to_string();
        assert!(e.contains(key), "{set:?}: {e}");
    };
    refused(
        MIRAI,
        &[
            "fuel_cell.power_fraction=[0.1, 1.0]",
            "fuel_cell.efficiency=[0.5, 0.5]",
        ],
        "fuel_cell.power_fraction",
    );
    refused(
        MIRAI,
        &["fuel_cell.dc_dc_efficiency=1.2"],
        "fuel_cell.dc_dc_efficiency",
    );
    refused(
        MIRAI,
        &["hybrid.controller=\"rule_based\""],
        "hybrid.controller",
    );
    refused(&MIRAI.replace("[fuel_cell]", "[unused]"), &[], "");
    let with_engine = format!("{MIRAI}\n[engine]\ndisplacement_l = 2.0\n");
    refused(&with_engine, &[], "engine");
}
