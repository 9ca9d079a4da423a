//! Vehicle runs against the public validation case (shared/DATA.md), analytic references, and
//! the invariants every run must keep.

use evsim::cycle::{builtin, builtin_names, SpeedCycle};
use evsim::{PreparedCycle, Record, Run as VehicleRun, RunSpec, Vehicle};

const MODEL3: &str = include_str!("../../../vehicles/tesla-model-3-lr-awd-2022.toml");
const BOLT: &str = include_str!("../../../vehicles/chevrolet-bolt-ev-2017.toml");
const MI: f64 = 1.609_344;

fn vehicle(text: &str, set: &[&str]) -> Vehicle {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    Vehicle::from_toml_str("test vehicle", text, &set).unwrap()
}

fn run(v: &Vehicle, cycle: &SpeedCycle, save: usize) -> VehicleRun {
    evsim::run(
        v,
        &PreparedCycle::new(cycle),
        &RunSpec::backward().recording(Record::every(save)),
    )
    .unwrap()
}

fn cycle(name: &str) -> SpeedCycle {
    builtin(name).unwrap()
}

#[test]
fn wheel_energy_matches_the_public_road_load_case() {
    // DATA.md: from the coastdown coefficients and test mass alone, per mile of the trace.
    let v = vehicle(MODEL3, &[]);
    for (name, pos, neg) in [("udds", 220.9, -113.8), ("hwfet", 181.2, -26.8)] {
        let s = run(&v, &cycle(name), 0).summary;
        let miles = s.target_distance_km / MI;
        let (p, n) = (
            s.wheel_energy_positive_wh / miles,
            s.wheel_energy_negative_wh / miles,
        );
        assert!(
            (p / pos - 1.0).abs() < 0.005,
            "{name}: +{p:.2} Wh/mi vs +{pos}"
        );
        assert!(
            (n / neg - 1.0).abs() < 0.005,
            "{name}: {n:.2} Wh/mi vs {neg}"
        );
        assert_eq!(s.trace_miss_max_kmh, 0.0, "{name} is followed exactly");
    }
}

#[test]
fn model_3_predicts_the_epa_wall_consumption_within_8_percent() {
    let v = vehicle(MODEL3, &[]);
    for (name, epa) in [("udds", 182.7), ("hwfet", 194.4)] {
        let s = run(&v, &cycle(name), 0).summary;
        let err = s.consumption_wh_per_mi_wall / epa - 1.0;
        eprintln!(
            "{name}: {:.1} Wh/mi at the wall vs EPA {epa} ({:+.1} %)",
            s.consumption_wh_per_mi_wall,
            100.0 * err
        );
        assert!(
            err.abs() < 0.08,
            "{name}: {:.1} vs {epa}",
            s.consumption_wh_per_mi_wall
        );
    }
}

#[test]
fn ledger_closes_on_every_built_in_cycle() {
    for text in [MODEL3, BOLT] {
        let v = vehicle(text, &[]);
        for name in builtin_names() {
            let s = run(&v, &cycle(name), 0).summary;
            assert!(
                s.ledger.closure_relative_error < 1e-9,
                "{} on {name}: {}",
                v.name,
                s.ledger.closure_relative_error
            );
            // Regeneration never returns more than the braking demand at the wheels.
            assert!(
                -s.regen_energy_wh <= -s.wheel_energy_negative_wh + 1e-9,
                "{name}"
            );
            assert!(s.friction_brake_energy_wh >= 0.0);
        }
    }
}

#[test]
fn soc_falls_monotonically_without_regeneration() {
    let v = vehicle(MODEL3, &["brakes.regen_max_fraction=0"]);
    let r = run(&v, &cycle("udds"), 1);
    let h = r.history.unwrap();
    assert!(
        h.column("soc").unwrap().windows(2).all(|w| w[1] <= w[0]),
        "SOC never rises"
    );
    assert!(h.column("soc").unwrap().windows(2).any(|w| w[1] < w[0]));
    assert!(r.summary.regen_energy_wh == 0.0);
    // All braking then goes to the friction brakes: friction = −(negative wheel energy).
    let s = r.summary;
    assert!((s.friction_brake_energy_wh + s.wheel_energy_negative_wh).abs() < 1e-9);
}

#[test]
fn constant_speed_matches_the_analytic_road_load() {
    // 72 km/h = 20 m/s for 100 s on the flat: F = A + B·v + C·v² = 155.60 + 17.2146 + 131.768
    // = 304.583 N; P = F·v = 6091.65 W; wheel energy 609,165 J = 169.212 Wh.
    let v = vehicle(MODEL3, &[]);
    let t: Vec<f64> = (0..=100).map(f64::from).collect();
    let c = SpeedCycle::new("cruise", "test", 0, t, vec![20.0; 101], vec![0.0; 101]).unwrap();
    let r = run(&v, &c, 1);
    let f = 155.60 + 0.86073 * 20.0 + 0.32942 * 400.0;
    let h = r.history.unwrap();
    assert!(h.column("tractive_force_n").unwrap()[1..]
        .iter()
        .all(|x| (x - f).abs() < 1e-9));
    assert!((r.summary.wheel_energy_positive_wh - f * 20.0 * 100.0 / 3600.0).abs() < 1e-9);
    assert!((r.summary.distance_km - 2.0).abs() < 1e-12);
    // On a 3 % grade the extra force is m·g·sin(atan 0.03).
    let g = SpeedCycle::new(
        "hill",
        "test",
        0,
        (0..=100).map(f64::from).collect(),
        vec![20.0; 101],
        vec![0.03; 101],
    )
    .unwrap();
    let hill = run(&v, &g, 1).history.unwrap();
    let extra = 1927.8 * 9.80665 * 0.03 / (1.0f64 + 0.0009).sqrt();
    assert!((hill.column("tractive_force_n").unwrap()[50] - f - extra).abs() < 1e-9);
}

#[test]
fn limits_hold_at_every_step_and_misses_are_reported() {
    // A 40 kW motor cannot follow US06: the vehicle falls behind, and says by how much.
    let v = vehicle(
        MODEL3,
        &["motor.peak_power_kw=40", "motor.peak_torque_nm=200"],
    );
    let r = run(&v, &cycle("us06"), 1);
    let s = &r.summary;
    assert!(
        s.trace_miss_max_kmh > 10.0 && s.trace_miss_seconds > 30.0,
        "{s:?}"
    );
    assert!(s.distance_km < s.target_distance_km);
    assert!(s.limited_steps.motor > 0);
    assert!(s.ledger.closure_relative_error < 1e-9);
    let h = r.history.unwrap();
    let crate_motor = match &v.powertrain {
        evsim::vehicle::Powertrain::Electric(e) => e.motor.clone(),
        _ => unreachable!(),
    };
    for i in 0..h.len() {
        let w = h.column("motor_speed_rpm").unwrap()[i] * std::f64::consts::PI / 30.0;
        let t = h.column("motor_torque_nm").unwrap()[i];
        assert!(
            t <= crate_motor.max_torque(w) * (1.0 + 1e-6) + 1e-9,
            "torque {t} at {w} rad/s, step {i}"
        );
        assert!(-t <= crate_motor.max_regen_torque(w) * (1.0 + 1e-6) + 1e-9);
        assert!(
            h.column("speed_kmh").unwrap()[i] <= h.column("target_speed_kmh").unwrap()[i] + 1e-9
        );
        assert!(h.column("soc").unwrap()[i] > 0.0 && h.column("soc").unwrap()[i] <= 1.0);
        for x in [
            h.column("battery_current_a").unwrap()[i],
            h.column("battery_voltage_v").unwrap()[i],
            h.column("motor_power_w").unwrap()[i],
        ] {
            assert!(x.is_finite());
        }
    }
}

#[test]
fn battery_limits_bind_and_hold() {
    let v = vehicle(
        MODEL3,
        &[
            "battery.max_discharge_current_a=150",
            "battery.max_charge_current_a=60",
        ],
    );
    let r = run(&v, &cycle("us06"), 1);
    let h = r.history.unwrap();
    let (hi, lo) = h
        .column("battery_current_a")
        .unwrap()
        .iter()
        .fold((f64::MIN, f64::MAX), |(a, b), &x| (a.max(x), b.min(x)));
    assert!(hi > 149.0 && hi <= 150.0 * (1.0 + 1e-9), "{hi}");
    assert!((-60.0 * (1.0 + 1e-9)..-59.0).contains(&lo), "{lo}");
    // Where a limit binds, the search for the highest end speed (driving) or the most
    // regeneration (braking) lands on it, not merely within it: 10⁻⁹ of the end speed is some
    // 10⁻⁶ A here, 10⁻¹² of the regeneration torque far less.
    assert!((hi - 150.0).abs() < 1e-4, "{hi}");
    assert!((lo + 60.0).abs() < 1e-7, "{lo}");
    assert!(r.summary.limited_steps.battery > 0 && r.summary.limited_steps.regen_battery > 0);
    assert!(r.summary.ledger.closure_relative_error < 1e-9);
}

#[test]
fn the_papers_dc_drive_train_drives_a_vehicle() {
    let text = MODEL3.replace(
        "type = \"map\"",
        "type = \"dc\"\ntorque_constant_nm_per_a = 0.9\narmature_resistance_ohm = 0.02\narmature_inductance_h = 0.001",
    )
    .replace("generic_map_power_kw = 211.0\n", "")
    .replace("regen_peak_power_kw = 75.0\n", "")
    .replace("regen_peak_torque_nm = 300.0\n", "");
    let v = vehicle(&text, &[]);
    let s = run(&v, &cycle("udds"), 0).summary;
    assert!(s.ledger.closure_relative_error < 1e-9);
    // The machine's only loss is copper: ∫ I²·R_a, with I = T/K_m; the inductance returns all it stores.
    assert!(
        s.ledger.wh("motor_wh").unwrap() > 0.0
            && s.ledger.wh("motor_magnetic_wh").unwrap().abs() < 1e-6
    );
    assert!(
        s.consumption_wh_per_km > 80.0 && s.consumption_wh_per_km < 200.0,
        "{}",
        s.consumption_wh_per_km
    );
}

#[test]
fn runs_are_bitwise_reproducible() {
    let v = vehicle(BOLT, &[]);
    let a = run(&v, &cycle("wltc3b"), 1);
    let b = run(&v, &cycle("wltc3b"), 1);
    assert_eq!(a, b);
}

#[test]
fn soc_stays_inside_its_window_at_both_ends() {
    // A small pack just below the top of its window, braking hard from 100 km/h: regeneration
    // fills it to soc_max and no further. Then the same pack just above the bottom: traction
    // empties it to soc_min and the vehicle falls behind the trace instead.
    let brake = SpeedCycle::new(
        "brake",
        "test",
        0,
        vec![0.0, 1.0, 11.0],
        vec![100.0 / 3.6, 100.0 / 3.6, 0.0],
        vec![],
    )
    .unwrap();
    let v = vehicle(
        BOLT,
        &[
            "battery.capacity_ah=0.5",
            "battery.soc_initial=0.9795",
            "aux.power_w=0",
        ],
    );
    let h = run(&v, &brake, 1).history.unwrap();
    let top = h
        .column("soc")
        .unwrap()
        .iter()
        .cloned()
        .fold(f64::MIN, f64::max);
    assert!(top <= 0.98 + 1e-12 && top > 0.9799, "{top}");
    let v = vehicle(
        BOLT,
        &[
            "battery.capacity_ah=0.5",
            "battery.soc_initial=0.0505",
            "aux.power_w=0",
        ],
    );
    let r = run(&v, &cycle("udds"), 1);
    let low = r
        .history
        .unwrap()
        .column("soc")
        .unwrap()
        .iter()
        .cloned()
        .fold(f64::MAX, f64::min);
    assert!(low >= 0.05 - 1e-12, "{low}");
    assert!(r.summary.trace_miss_max_kmh > 50.0 && r.summary.limited_steps.battery > 0);
}

#[test]
fn an_inverter_map_is_read_at_the_power_through_it() {
    // Efficiency 90 % at no load to 98 % at 10 kW, linear: η(P) = 0.90 + 0.008·P/kW.
    let text = MODEL3.replace(
        "[inverter]\nefficiency = 0.975",
        "[inverter]\nefficiency_power_kw = [0.0, 10.0]\nefficiency_table = [0.90, 0.98]",
    );
    assert_ne!(text, MODEL3);
    let v = vehicle(&text, &[]);
    let t: Vec<f64> = (0..=30).map(f64::from).collect();
    let c = SpeedCycle::new("cruise", "test", 0, t, vec![15.0; 31], vec![]).unwrap();
    let r = run(&v, &c, 1);
    let h = r.history.unwrap();
    for i in 1..h.len() {
        let p = h.column("motor_power_w").unwrap()[i];
        let eta = 0.90 + 0.008 * (p / 1000.0).min(10.0);
        assert!(
            (h.column("inverter_power_w").unwrap()[i] - p / eta).abs() < 1e-9 * p.abs(),
            "step {i}"
        );
    }
    assert!(r.summary.ledger.closure_relative_error < 1e-9);
    // A map without its power axis is refused, naming the key.
    let bad = MODEL3.replace(
        "[inverter]\nefficiency = 0.975",
        "[inverter]\nefficiency_table = [0.9, 0.98]",
    );
    let e = Vehicle::from_toml_str("v.toml", &bad, &[])
        .unwrap_err()
        .to_string();
    assert!(e.contains("inverter.efficiency_table"), "{e}");
}

#[test]
fn the_drive_drag_comes_off_a_coastdown_generic_map_only() {
    // The 2017 Bolt's road load is physical (C_d·A and C_rr): it holds no drive drag.
    let e = Vehicle::from_toml_str("bolt", BOLT, &["motor.drag_in_road_load=true".into()])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("motor.drag_in_road_load") && e.contains("coastdown"),
        "{e}"
    );
    // A measured map is the machine's own, with nothing to take off.
    let measured = MODEL3.replace(
        "generic_map_power_kw = 211.0\n",
        "efficiency_speed_rpm = [0.0, 18000.0]\nefficiency_torque_nm = [0.0, 510.0]\n\
         efficiency = [[0.9, 0.9], [0.9, 0.9]]\n",
    );
    let e = Vehicle::from_toml_str("m3", &measured, &[])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("motor.drag_in_road_load") && e.contains("generic map only"),
        "{e}"
    );
    // Taken off, the drag lowers the consumption on every cycle; the Model 3's coastdown holds
    // it, so its file says so.
    let with = vehicle(MODEL3, &[]);
    let without = vehicle(MODEL3, &["motor.drag_in_road_load=false"]);
    for name in ["udds", "hwfet", "us06"] {
        let (a, b) = (run(&with, &cycle(name), 0), run(&without, &cycle(name), 0));
        assert!(
            a.summary.consumption_wh_per_km < b.summary.consumption_wh_per_km,
            "{name}"
        );
    }
}
