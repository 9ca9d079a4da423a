//! The ideal drive against hand-computed references.

use crate::cycle::builtin;
use crate::run::{run, PreparedCycle, RunSpec};
use crate::vehicle::Vehicle;

/// A small car on a physical road load with the ideal drive: 1,000 kg, C_d·A 0.5 m², C_rr 0.01,
/// a 10:1 final drive of 0.95 on 0.3 m wheels, a 90 % drive (80 % back), 300 W of auxiliaries
/// and 50 kWh.
const IDEAL: &str = r#"
name = "ideal"
powertrain = "ideal"
[body]
mass_kg = 1000.0
[road_load]
drag_coefficient = 0.25
frontal_area_m2 = 2.0
rolling_resistance_coefficient = 0.01
[driveline]
gear_ratio = 10.0
wheel_radius_m = 0.3
efficiency = 0.95
[brakes]
regen_max_fraction = 1.0
regen_zero_speed_kmh = 0.0
regen_full_speed_kmh = 0.1
[aux]
power_w = 300.0
[ideal]
efficiency = 0.9
regen_efficiency = 0.8
capacity_kwh = 50.0
"#;

fn cruise(kmh: f64, seconds: usize) -> PreparedCycle {
    let mut csv = String::from("time_s,speed_kmh\n");
    for t in 0..=seconds {
        csv.push_str(&format!("{t},{kmh}\n"));
    }
    let c =
        crate::cycle::SpeedCycle::from_csv_bytes("cruise", "cruise.csv", csv.as_bytes()).unwrap();
    PreparedCycle::new(&c)
}

#[test]
fn a_steady_cruise_draws_the_road_load_through_both_efficiencies_and_the_auxiliaries() {
    let v = Vehicle::from_toml_str("t", IDEAL, &[]).unwrap();
    let (vel, t) = (25.0, 600.0);
    let run = run(&v, &cruise(90.0, 600), &RunSpec::backward()).unwrap();
    // F = ½·1.2·0.5·25² + 1000·9.80665·0.01 = 187.5 + 98.0665 N; the store gives F·v/(0.95·0.9)
    // and 300 W for 600 s.
    let force = 0.5 * 1.2 * 0.5 * vel * vel + 1000.0 * 9.80665 * 0.01;
    let store_wh = (force * vel / (0.95 * 0.9) + 300.0) * t / 3600.0;
    let s = &run.summary;
    let drawn = s.ledger.wh("store_out_wh").unwrap() + s.ledger.wh("store_in_wh").unwrap();
    assert!(
        (drawn - store_wh).abs() < 1e-9 * store_wh,
        "{drawn} against {store_wh}"
    );
    // The drive's loss is a tenth of what it draws for traction; the final drive's 5 % of the
    // shaft.
    let shaft_wh = force * vel / 0.95 * t / 3600.0;
    let drive = s.ledger.wh("drive_wh").unwrap();
    assert!((drive - shaft_wh * (1.0 / 0.9 - 1.0)).abs() < 1e-9 * drive);
    let driveline = s.ledger.wh("driveline_wh").unwrap();
    assert!((driveline - shaft_wh * 0.05).abs() < 1e-9 * driveline);
    assert!(s.ledger.closure_relative_error < 1e-12);
    assert!((s.soc_final - (1.0 - store_wh / 50_000.0)).abs() < 1e-12);
    assert!((s.distance_km - 15.0).abs() < 1e-12);
}

#[test]
fn braking_returns_the_kinetic_energy_through_the_final_drive_and_the_regeneration_efficiency() {
    // From 90 km/h to rest at 1 m/s² with no road load (a coastdown of zeros) and no
    // auxiliaries: the store takes back ½·m·v²·0.95·0.8.
    let text = IDEAL
        .replace(
            "drag_coefficient = 0.25\nfrontal_area_m2 = 2.0\nrolling_resistance_coefficient = 0.01",
            "a_n = 0.0\nb_n_per_mps = 0.0\nc_n_per_mps2 = 0.0",
        )
        .replace("power_w = 300.0", "power_w = 0.0");
    let v = Vehicle::from_toml_str("t", &text, &[]).unwrap();
    let csv: String = std::iter::once("time_s,speed_mps\n".to_string())
        .chain((0..=25).map(|t| format!("{t},{}\n", 25 - t)))
        .collect();
    let c = crate::cycle::SpeedCycle::from_csv_bytes("brake", "brake.csv", csv.as_bytes()).unwrap();
    let run = run(&v, &PreparedCycle::new(&c), &RunSpec::backward()).unwrap();
    let kinetic_wh = 0.5 * 1000.0 * 25.0 * 25.0 / 3600.0;
    let back = -run.summary.ledger.wh("store_in_wh").unwrap();
    assert!(
        (back - kinetic_wh * 0.95 * 0.8).abs() < 1e-9 * back,
        "{back}"
    );
    assert!(run.summary.ledger.wh("friction_brake_wh").unwrap().abs() < 1e-9);
}

#[test]
fn an_ideal_drive_uses_less_than_the_real_drive_of_the_same_car() {
    // The Model 3's chassis with a perfect drive (efficiency 1 both ways, its pack's usable
    // energy) on UDDS: less than its battery-electric drive, more than its wheels' positive
    // energy less what the final drive returns when braking.
    let m3 = include_str!("../../../../../vehicles/tesla-model-3-lr-awd-2022.toml");
    let real = Vehicle::from_toml_str("m3", m3, &[]).unwrap();
    let start = m3.find("[motor]").unwrap();
    let end = m3.find("[brakes]").unwrap();
    let ideal_text = format!(
        "{}[ideal]\nefficiency = 1.0\ncapacity_kwh = 75.0\n\n{}",
        &m3[..start],
        &m3[end..]
    )
    .replace("[charger]\nefficiency = 0.90\n", "")
    .replace("name = \"2022", "powertrain = \"ideal\"\nname = \"2022");
    let ideal = Vehicle::from_toml_str("ideal m3", &ideal_text, &[]).unwrap();
    let c = PreparedCycle::new(&builtin("udds").unwrap());
    let o = RunSpec::backward();
    let (r, i) = (run(&real, &c, &o).unwrap(), run(&ideal, &c, &o).unwrap());
    let (real_wh, ideal_wh) = (
        r.summary.consumption_wh_per_km,
        i.summary.consumption_wh_per_km,
    );
    assert!(ideal_wh < 0.85 * real_wh, "{ideal_wh} against {real_wh}");
    assert_eq!(i.summary.trace_miss_seconds, 0.0);
    assert!(i.summary.ledger.closure_relative_error < 1e-12);
}
