//! The conventional drive against hand-computed references: a steady cruise through the final
//! drive, the gearbox and the Willans line; idling; a stop with the fuel cut off; the books
//! closing on every standard cycle; its file's checks.

use std::f64::consts::PI;

use crate::cycle::{builtin, SpeedCycle};
use crate::run::{run, PreparedCycle, Record, RunSpec};
use crate::vehicle::Vehicle;

/// A small car on a physical road load: 1,200 kg, C_d·A 0.6 m², C_rr 0.01, a 4:1 final drive
/// of 0.97 on 0.3 m wheels; a 1.6 L engine of 90 kW at 6,000 rpm and 150 N·m, idling at
/// 800 rpm, gross indicated efficiency 0.4, friction 80 + 15 N + 5 N² kPa, pumping 60 kPa;
/// five gears of 0.95; 400 W of accessories through a 0.5 alternator.
const CAR: &str = r#"
name = "car"
powertrain = "conventional"
[body]
mass_kg = 1200.0
[road_load]
drag_coefficient = 0.3
frontal_area_m2 = 2.0
rolling_resistance_coefficient = 0.01
[driveline]
gear_ratio = 4.0
wheel_radius_m = 0.3
efficiency = 0.97
[engine]
displacement_l = 1.6
rated_power_kw = 90.0
rated_speed_rpm = 6000.0
peak_torque_nm = 150.0
idle_speed_rpm = 800.0
indicated_efficiency = 0.4
friction_kpa = [80.0, 15.0, 5.0]
pumping_kpa = 60.0
alternator_efficiency = 0.5
[transmission]
ratios = [3.5, 2.0, 1.4, 1.0, 0.8]
efficiency = 0.95
[fuel]
kind = "gasoline"
tank_l = 50.0
[brakes]
regen_max_fraction = 1.0
regen_zero_speed_kmh = 0.0
regen_full_speed_kmh = 0.1
[aux]
power_w = 400.0
"#;

const CAMRY: &str = include_str!("../../../../../vehicles/toyota-camry-le-2.5-8at-2022.toml");

fn car(set: &[&str]) -> Vehicle {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    Vehicle::from_toml_str("car", CAR, &set).unwrap()
}

fn trace(name: &str, speeds_mps: &[f64]) -> PreparedCycle {
    let mut csv = String::from("time_s,speed_mps\n");
    for (t, v) in speeds_mps.iter().enumerate() {
        csv.push_str(&format!("{t},{v}\n"));
    }
    PreparedCycle::new(&SpeedCycle::from_csv_bytes(name, "t.csv", csv.as_bytes()).unwrap())
}

/// The Willans line by hand for the test car at engine speed `rpm` and brake torque `t` (N·m),
/// its full load there `most` (N·m): fuel power, W.
fn fuel_w(rpm: f64, t: f64, most: f64) -> f64 {
    let n = rpm / 1000.0;
    let w = rpm * PI / 30.0;
    let k = 1.6e-3 / (4.0 * PI);
    let fmep = 80e3 + 15e3 * n + 5e3 * n * n;
    let load = ((t / k + fmep) / (most / k + fmep)).clamp(0.0, 1.0);
    let pmep = 60e3 * (1.0 - load);
    (t * w + (fmep + pmep) * k * w) / 0.4
}

/// At 90 km/h (25 m/s) the road asks ½·1.2·0.6·25² + 1200·9.80665·0.01 = 225 + 117.68 N; the
/// final drive's input turns at 25/0.3·4 = 333.3 rad/s and takes F·0.3/(4·0.97) N·m. In fourth
/// (1.0) the engine turns at 3,183 rpm, in fifth (0.8) at 2,546 rpm: with a fifth of its torque
/// in reserve both qualify and fifth burns less. The engine gives the gearbox's input torque
/// and the accessories' 400/0.5 W.
#[test]
fn a_steady_cruise_burns_what_the_willans_line_gives_in_top_gear() {
    let v = car(&[]);
    let c = trace("cruise", &[25.0; 601]);
    let r = run(&v, &c, &RunSpec::backward().recording(Record::every(1))).unwrap();
    let force = 0.5 * 1.2 * 0.6 * 25.0 * 25.0 + 1200.0 * 9.80665 * 0.01;
    let w_out = 25.0 / 0.3 * 4.0;
    let t_out = force * 0.3 / (4.0 * 0.97);
    let rpm = w_out * 0.8 * 30.0 / PI;
    let t_engine = t_out / (0.8 * 0.95) + 800.0 / (w_out * 0.8);
    // The generic full load above its knee (2,400 rpm): the peak, below the rated power's.
    let want_j = fuel_w(rpm, t_engine, 150.0f64.min(90e3 / (w_out * 0.8))) * 600.0;
    let s = &r.summary;
    let got_j = s.ledger.wh("fuel_wh").unwrap() * 3600.0;
    assert!(
        (got_j / want_j - 1.0).abs() < 1e-9,
        "{got_j} J against {want_j}"
    );
    let f = s.fuel.as_ref().unwrap();
    assert_eq!(f.steps_in_gear, vec![0, 0, 0, 0, 600]);
    // The fuel's mass and economy from the table's gasoline.
    let kg = want_j / 42.914_706e6;
    assert!((f.fuel_kg / kg - 1.0).abs() < 1e-6);
    let mpg = 15.0 / 1.609_344 / (kg / 0.743 / 3.785_411_784);
    assert!(
        (f.fuel_economy_mpg / mpg - 1.0).abs() < 1e-6,
        "{} mpg",
        f.fuel_economy_mpg
    );
    // The gearbox loses 5 % of its input, the alternator half the accessories' draw.
    let gearbox = s.ledger.wh("gearbox_wh").unwrap();
    assert!((gearbox - t_out / 0.95 * 0.05 * w_out * 600.0 / 3600.0).abs() < 1e-9 * gearbox);
    let alternator = s.ledger.wh("alternator_wh").unwrap();
    assert!((alternator - 400.0 * 600.0 / 3600.0).abs() < 1e-9);
    assert!(s.ledger.closure_relative_error < 1e-12);
}

/// At rest the engine idles in first with the clutch open: it burns its friction and
/// pumping at 800 rpm and the accessories' 800 W at the crankshaft, and nothing reaches the
/// wheels.
#[test]
fn idling_burns_the_losses_and_the_accessories() {
    let v = car(&[]);
    let r = run(&v, &trace("idle", &[0.0; 101]), &RunSpec::backward()).unwrap();
    let t_acc = 800.0 / (800.0 * PI / 30.0);
    // The generic full load at idle: 75 % of the peak.
    let want_j = fuel_w(800.0, t_acc, 0.75 * 150.0) * 100.0;
    let got_j = r.summary.ledger.wh("fuel_wh").unwrap() * 3600.0;
    assert!(
        (got_j / want_j - 1.0).abs() < 1e-9,
        "{got_j} against {want_j}"
    );
    let f = r.summary.fuel.as_ref().unwrap();
    assert_eq!((f.steps_in_gear[0], f.shifts), (100, 0));
    assert_eq!(r.summary.distance_km, 0.0);
}

/// Braking from 25 m/s at 2.5 m/s² asks more of the engine than its drag: the fuel is cut off
/// on every braking step above idle, and the friction brakes take the rest.
#[test]
fn braking_cuts_the_fuel_off() {
    let v = car(&["aux.power_w=0"]);
    let speeds: Vec<f64> = (0..=10).map(|t| 25.0 - 2.5 * t as f64).collect();
    let r = run(
        &v,
        &trace("stop", &speeds),
        &RunSpec::backward().recording(Record::every(1)),
    )
    .unwrap();
    let h = r.history.as_ref().unwrap();
    let (fuel, rpm) = (
        h.column("fuel_rate_g_per_s").unwrap(),
        h.column("engine_speed_rpm").unwrap(),
    );
    let mut cut = 0;
    for (f, n) in fuel.iter().zip(rpm).skip(1) {
        if *n > 1.5 * 800.0 {
            assert_eq!(*f, 0.0, "at {n} rpm");
            cut += 1;
        }
    }
    assert!(cut >= 5, "{cut} steps cut off");
    assert!(r.summary.ledger.wh("friction_brake_wh").unwrap() > 0.0);
    assert!(r.summary.ledger.closure_relative_error < 1e-12);
}

/// On every standard cycle the Camry's books close: the fuel's energy is every sink's, each
/// sink at least 0; the trace is followed; on the FTP-75 the economy is the composite.
#[test]
fn the_books_close_on_every_standard_cycle() {
    let v = Vehicle::from_toml_str("camry", CAMRY, &[]).unwrap();
    for name in ["udds", "hwfet", "us06", "ftp75", "wltc3b", "nedc"] {
        let c = PreparedCycle::new(&builtin(name).unwrap());
        let s = run(&v, &c, &RunSpec::backward()).unwrap().summary;
        assert!(s.ledger.closure_relative_error < 1e-9, "{name}");
        for key in [
            "engine_friction_wh",
            "engine_pumping_wh",
            "engine_heat_wh",
            "gearbox_wh",
            "clutch_slip_wh",
            "alternator_wh",
        ] {
            assert!(s.ledger.wh(key).unwrap() >= 0.0, "{name}: {key}");
        }
        assert!(
            s.trace_miss_max_kmh < 0.5,
            "{name}: {}",
            s.trace_miss_max_kmh
        );
        let f = s.fuel.unwrap();
        assert!(
            (10.0..80.0).contains(&f.fuel_economy_mpg),
            "{name}: {} mpg",
            f.fuel_economy_mpg
        );
        let basis = if name == "ftp75" {
            "ftp_composite"
        } else {
            "cycle"
        };
        assert_eq!(f.fuel_economy_basis, basis);
    }
}

/// Every path gives the same run (the conventional drive has no fast path of its own: each
/// takes its steps one at a time), forward-facing too.
#[test]
fn every_path_gives_the_same_run() {
    use crate::run::Paths;
    let v = Vehicle::from_toml_str("camry", CAMRY, &[]).unwrap();
    let c = PreparedCycle::new(&builtin("us06").unwrap());
    for spec in [RunSpec::backward(), RunSpec::forward(0.1)] {
        let alone = run(&v, &c, &spec.on(Paths::OneAtATime))
            .unwrap()
            .without_paths();
        let fast = run(&v, &c, &spec.on(Paths::Fast)).unwrap().without_paths();
        assert_eq!(format!("{alone:?}"), format!("{fast:?}"));
    }
}

/// Bad inputs are refused with the key and the value.
#[test]
fn bad_inputs_name_their_key() {
    for (set, key) in [
        ("engine.displacement_l=-1.6", "engine.displacement_l"),
        ("transmission.ratios=[]", "transmission.ratios"),
        ("transmission.ratios=[1.0, 2.0]", "transmission.ratios"),
        ("fuel.kind=\"kerosene\"", "fuel.kind"),
        ("engine.technology=\"steam\"", "engine.technology"),
        ("engine.rated_speed_rpm=500", "engine.rated_speed_rpm"),
        (
            "engine.indicated_efficiency=0.9",
            "engine.indicated_efficiency",
        ),
        (
            "transmission.torque_reserve=1.0",
            "transmission.torque_reserve",
        ),
        (
            "engine.full_load_speed_rpm=[1000.0, 3000.0]",
            "engine.full_load_torque_nm",
        ),
        ("transmission.kind=\"dsg\"", "transmission.kind"),
        ("transmission.kind=\"cvt\"", "transmission.ratios"),
        (
            "transmission.ratio_range=[2.5, 0.4]",
            "transmission.ratio_range",
        ),
        ("engine.warm_c=200", "engine.warm_c"),
        (
            "engine.thermal_mass_kj_per_k_l=0",
            "engine.thermal_mass_kj_per_k_l",
        ),
        ("engine.coolant_heat_share=1.5", "engine.coolant_heat_share"),
        (
            "engine.friction_viscosity_exponent=-1",
            "engine.friction_viscosity_exponent",
        ),
    ] {
        let e = Vehicle::from_toml_str("car", CAR, &[set.to_string()])
            .unwrap_err()
            .to_string();
        assert!(e.contains(key), "{set}: {e}");
    }
    // Another kind's sections.
    let e = Vehicle::from_toml_str(
        "car",
        &format!("{CAR}\n[ideal]\nefficiency = 0.9\ncapacity_kwh = 50.0\n"),
        &[],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("ideal"), "{e}");
}

/// A CVT takes its range as 24 ratios spaced evenly on a logarithmic scale, first and last the
/// range's ends; a range that rises is refused.
#[test]
fn a_cvt_takes_its_range() {
    let cvt = |range: &str| {
        let text = CAR.replace(
            "ratios = [3.5, 2.0, 1.4, 1.0, 0.8]\nefficiency = 0.95",
            &format!("kind = \"cvt\"\nratio_range = {range}"),
        );
        Vehicle::from_toml_str("cvt", &text, &[])
    };
    let v = cvt("[2.6, 0.4]").unwrap();
    let crate::powertrain::Powertrain::Conventional(p) = &v.powertrain else {
        panic!("conventional")
    };
    let r = &p.gearbox.ratios;
    assert_eq!(r.len(), 24);
    assert!((r[0] - 2.6).abs() < 1e-12 && (r[23] - 0.4).abs() < 1e-12);
    let step = (0.4_f64 / 2.6).powf(1.0 / 23.0);
    assert!(r.windows(2).all(|w| (w[1] / w[0] - step).abs() < 1e-12));
    assert_eq!((p.gearbox.hysteresis, p.gearbox.efficiency), (0.0, 0.90));
    let e = cvt("[0.4, 2.6]").unwrap_err().to_string();
    assert!(e.contains("transmission.ratio_range"), "{e}");
}

/// Warm-up: on the FTP-75 the cold-start bag burns more than the hot-start bag over the same
/// trace (its friction higher while the engine warms), the node warming through the run; a
/// 20 °F FTP burns more again; on the HWFET the engine is warm from the start; with no
/// viscosity exponent, no warm-up cost.
#[test]
fn a_cold_start_costs_fuel() {
    let ftp = PreparedCycle::new(&builtin("ftp75").unwrap());
    let fuel = |v: &Vehicle, spec: RunSpec| run(v, &ftp, &spec).unwrap().summary.fuel.unwrap();
    let v = car(&[]);
    let warm = fuel(&v, RunSpec::backward());
    let [b1, _, b3] = warm.ftp_bags_mpg.unwrap();
    assert!(b1 < 0.97 * b3, "bags {b1} {b3}");
    assert_eq!(
        warm.engine.start_c,
        crate::powertrain::conventional::warmup::FTP_SOAK_C
    );
    assert!(warm.engine.end_c > 60.0, "{:?}", warm.engine);
    let cold = crate::thermal::Ambient {
        ambient_c: -6.7,
        soak_c: None,
    };
    let cold = fuel(&v, RunSpec::backward().at(Some(cold)));
    assert!(
        cold.fuel_economy_mpg < 0.995 * warm.fuel_economy_mpg,
        "{} {} {:?}",
        cold.fuel_economy_mpg,
        warm.fuel_economy_mpg,
        cold.engine
    );
    assert_eq!(cold.engine.start_c, -6.7);
    let hot = run(
        &v,
        &PreparedCycle::new(&builtin("hwfet").unwrap()),
        &RunSpec::backward(),
    );
    assert_eq!(
        hot.unwrap().summary.fuel.unwrap().engine.warm_after_s,
        Some(0.0)
    );
    let none = fuel(
        &car(&["engine.friction_viscosity_exponent=0"]),
        RunSpec::backward(),
    );
    let [n1, _, n3] = none.ftp_bags_mpg.unwrap();
    assert!((n1 / n3 - 1.0).abs() < 1e-12, "{n1} {n3}");
}

/// The schedule's fuel bound is never above a gear's fuel and rises as the gears fall, over a
/// grid of output speeds, torques (driving and braking) and cold factors, so that passing over
/// the gears below a bound above the best changes no choice.
#[test]
fn the_fuel_bound_bounds() {
    let v = Vehicle::from_toml_str("camry", CAMRY, &[]).unwrap();
    let crate::powertrain::Powertrain::Conventional(d) = &v.powertrain else {
        panic!("conventional")
    };
    let acc = d.accessories_w(300.0);
    for w_out in [0.0, 20.0, 60.0, 150.0, 300.0] {
        for t_out in [-300.0, 0.0, 50.0, 200.0, 600.0] {
            for cold in [1.0, 2.3] {
                let mut above = f64::NEG_INFINITY;
                for g in d.gearbox.gears().rev() {
                    let b = d.fuel_bound(g, w_out, t_out, acc, cold);
                    assert!(b >= above - 1e-9, "{w_out} {t_out} {g}");
                    above = b;
                    if let Some((_, _, fuel, _)) = d.candidate(g, w_out, t_out, acc, cold) {
                        assert!(b <= fuel + 1e-9, "{w_out} {t_out} {cold} {g}: {b} > {fuel}");
                    }
                }
            }
        }
    }
}

/// The shipped engine cars against their EPA list rows (unadjusted mpg, the FTP-75's composite
/// and the HWFET): each within 8 %, the fleet's spread (docs/engine-model.md).
#[test]
fn the_shipped_cars_meet_their_measurements() {
    let cars = [
        (CAMRY, 36.2, 57.1),
        (
            include_str!("../../../../../vehicles/honda-civic-2.0-cvt-2022.toml"),
            41.5,
            59.5,
        ),
        (
            include_str!("../../../../../vehicles/ford-f-150-3.5-ecoboost-10at-2022.toml"),
            20.3,
            27.3,
        ),
    ];
    for (text, ftp, hwfet) in cars {
        let v = Vehicle::from_toml_str("car", text, &[]).unwrap();
        for (cycle, measured) in [("ftp75", ftp), ("hwfet", hwfet)] {
            let c = PreparedCycle::new(&builtin(cycle).unwrap());
            let s = run(&v, &c, &RunSpec::backward()).unwrap().summary;
            let mpg = s.fuel.unwrap().fuel_economy_mpg;
            assert!(
                (mpg / measured - 1.0).abs() < 0.08,
                "{} {cycle}: {mpg}",
                v.name
            );
            assert_eq!(s.trace_miss_max_kmh, 0.0, "{} {cycle}", v.name);
        }
    }
}
