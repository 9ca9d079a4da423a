//! The parallel hybrid's split (by hand from its parts' formulas) and its runs (the ledger, the
//! charge, the modes).

use super::*;
use crate::cycle::builtin;
use crate::run::{run, PreparedCycle, RunSpec};
use crate::vehicle::Vehicle;

const ELANTRA: &str = include_str!("../../../../../vehicles/hyundai-elantra-hybrid-blue-2022.toml");

fn vehicle(overrides: &[&str]) -> Vehicle {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Vehicle::from_toml_str("elantra", ELANTRA, &o).unwrap()
}

fn drive(v: &Vehicle) -> &Parallel {
    match &v.powertrain {
        crate::powertrain::Powertrain::Parallel(p) => p,
        _ => panic!("not a parallel hybrid"),
    }
}

const ROOM: PackRoom = PackRoom {
    discharge: 1e6,
    charge: -1e6,
};

/// Driving in third (1.949, a dual clutch's 0.96): the input torque is t_out/(1.949·0.96), the
/// machine gives all of it, its electrical power is its map's, the inverter's 0.97 above it, and
/// the gearbox's output is the demand again.
#[test]
fn the_machine_alone_drives_with_the_engine_off() {
    let v = vehicle(&[]);
    let d = drive(&v);
    let (w_out, t_out) = (100.0, 80.0);
    let s = d.split(2, (w_out, t_out), None, 1.0, ROOM).unwrap();
    let t_in = 80.0 / (1.949 * 0.96);
    assert!((s.motor_torque - t_in).abs() < 1e-12, "{}", s.motor_torque);
    assert_eq!(s.motor_speed, 100.0 * 1.949);
    assert_eq!(
        (s.engine.fuel, s.engine_torque, s.mode),
        (0.0, 0.0, Mode::Electric)
    );
    let (e, _) = d.motor.electrical_power(194.9, t_in);
    assert!((s.electrical - e).abs() < 1e-9 && (s.dc - e / 0.97).abs() < 1e-9);
    assert!((s.shaft - t_out * w_out).abs() < 1e-9, "{}", s.shaft);
    assert!((s.gearbox_in - t_in * 194.9).abs() < 1e-9);
}

/// Braking, the machine takes the input's (negative) torque, t_out·0.96/1.949, within its
/// regenerating envelope; the inverter passes 0.97 of what it makes.
#[test]
fn braking_the_machine_regenerates_within_its_envelope() {
    let v = vehicle(&[]);
    let d = drive(&v);
    let s = d.split(2, (100.0, -80.0), None, 1.0, ROOM).unwrap();
    let t_in = -80.0 * 0.96 / 1.949;
    assert!((s.motor_torque - t_in).abs() < 1e-12);
    assert_eq!(s.mode, Mode::Regen);
    assert!(s.dc < 0.0 && (s.dc - 0.97 * s.electrical).abs() < 1e-9);
    // A harder stop than the machine's 170 N·m: it regenerates at its envelope and says so.
    let s = d.split(2, (100.0, -2000.0), None, 1.0, ROOM).unwrap();
    assert_eq!(s.motor_torque, -d.motor.max_regen_torque(194.9));
    assert_eq!(s.regen_limit, crate::powertrain::Limit::Motor);
}

/// The engine running in fifth at 2,500 rpm gives the input's torque and 3 kW more: the
/// machine's shaft takes exactly 3 kW, the engine's fuel is its own map's at that torque.
#[test]
fn the_engine_gives_the_input_and_the_charge_and_the_machine_takes_the_charge() {
    let v = vehicle(&[]);
    let d = drive(&v);
    let w_in = 2500.0 * std::f64::consts::PI / 30.0;
    let w_out = w_in / 1.019;
    let t_out = 60.0;
    let t_in = d.engine.gearbox.input_torque(4, t_out);
    let t_e = d.torque_to_charge(w_in, t_in, 3000.0);
    assert!((t_e - (t_in + 3000.0 / w_in)).abs() < 1e-12);
    let s = d.split(4, (w_out, t_out), Some(t_e), 1.0, ROOM).unwrap();
    assert!(
        (s.motor_torque * s.motor_speed + 3000.0).abs() < 1e-6,
        "{}",
        s.motor_torque
    );
    assert!((s.engine_torque - t_e).abs() < 1e-12 && s.slip == 0.0);
    let e = &d.engine.engine;
    let op = e.at_most(w_in, t_e, 1.0, e.max_torque(w_in));
    assert_eq!(s.engine, op);
    assert!((s.shaft - t_out * w_out).abs() < 1e-6);
}

/// Asked beyond the engine's full load, the engine gives its most and the machine the rest;
/// beyond both, the split fails; the pack's room bounds the machine's assist.
#[test]
fn the_machine_assists_beyond_the_engines_full_load_within_the_packs_room() {
    let v = vehicle(&[]);
    let d = drive(&v);
    let e = &d.engine.engine;
    let w_in: f64 = 300.0;
    let most = e.max_torque(w_in);
    let ratio = d.engine.gearbox.ratios[1];
    let t_out = (most + 100.0) * ratio * 0.96;
    let s = d
        .split(1, (w_in / ratio, t_out), Some(1e9), 1.0, ROOM)
        .unwrap();
    assert_eq!(s.engine_torque, most);
    assert!((s.motor_torque - 100.0).abs() < 1e-9 && !s.beyond);
    let too_much = (most + d.motor.max_torque(w_in) + 1.0) * ratio * 0.96;
    assert!(
        d.split(1, (w_in / ratio, too_much), Some(1e9), 1.0, ROOM)
            .unwrap()
            .beyond
    );
    let tight = PackRoom {
        discharge: 5e3,
        charge: -1e6,
    };
    let s = d
        .split(1, (w_in / ratio, t_out), Some(1e9), 1.0, tight)
        .unwrap();
    assert!(
        s.beyond,
        "100 N·m at 300 rad/s is 30 kW of shaft, more than 5 kW of pack"
    );
    // Charging faster than the pack takes, the engine gives less.
    let slow = PackRoom {
        discharge: 1e6,
        charge: -2e3,
    };
    let t_in = d.engine.gearbox.input_torque(1, 50.0);
    let s = d
        .split(1, (w_in / ratio, 50.0), Some(t_in + 20e3 / w_in), 1.0, slow)
        .unwrap();
    assert!(s.dc >= -2e3 - 1e-6 && s.dc < -2e3 + 1.0, "{}", s.dc);
    assert!((s.engine_torque + s.motor_torque - t_in).abs() < 1e-9);
}

/// Every run's ledger closes to rounding (fuel and the pack's chemical energy in, every loss
/// out), the fuel line is the summary's kilograms at the fuel's heating value, and the pack
/// ends within its window near the target: both controllers, the EPA's cycles.
#[test]
fn every_run_closes_its_ledger_and_sustains_its_charge() {
    for controller in ["rule_based", "ecms"] {
        let v = vehicle(&[&format!("hybrid.controller=\"{controller}\"")]);
        let lhv = drive(&v).engine.fuel.lower_heating_value_j_per_kg;
        for cycle in ["udds", "hwfet", "us06", "ftp75"] {
            let c = PreparedCycle::new(&builtin(cycle).unwrap());
            let s = run(&v, &c, &RunSpec::backward()).unwrap().summary;
            let at = format!("{controller} {cycle}");
            assert!(s.ledger.closure_relative_error < 1e-9, "{at}");
            let f = s.fuel.as_ref().unwrap();
            let fuel_wh = s.ledger.wh("fuel_wh").unwrap();
            assert!(
                (f.fuel_kg * lhv / 3600.0 - fuel_wh).abs() < 1e-9 * fuel_wh,
                "{at}"
            );
            assert!((0.2..=0.8).contains(&s.soc_final), "{at}: {}", s.soc_final);
            assert!((s.soc_final - 0.55).abs() < 0.15, "{at}: {}", s.soc_final);
            let h = s.hybrid.as_ref().unwrap();
            assert_eq!(h.controller, controller);
            assert!(h.engine_starts > 0 && h.engine_on_s > 0.0, "{at}");
            assert!(s.trace_miss_max_kmh < 0.5, "{at}: {}", s.trace_miss_max_kmh);
        }
    }
}

/// Braking burns no fuel: the engine is off wherever the wheels brake, and the machine puts
/// energy back into the pack.
#[test]
fn braking_burns_no_fuel_and_charges_the_pack() {
    let v = vehicle(&["hybrid.controller=\"ecms\""]);
    let c = PreparedCycle::new(&builtin("udds").unwrap());
    let spec = RunSpec {
        record: crate::run::Record::Every(1),
        ..RunSpec::backward()
    };
    let r = run(&v, &c, &spec).unwrap();
    let h = r.history.unwrap();
    let col = |name: &str| h.column(name).unwrap();
    let (wheel, fuel, mode, battery) = (
        col("wheel_power_w"),
        col("fuel_rate_g_per_s"),
        col("mode"),
        col("battery_power_w"),
    );
    let mut regen = 0.0;
    for i in 1..wheel.len() {
        if wheel[i] < -1.0 {
            assert_eq!(fuel[i], 0.0, "row {i}");
            assert!(
                mode[i] == 3.0 || mode[i] == 0.0,
                "row {i}: mode {}",
                mode[i]
            );
            regen += battery[i];
        }
    }
    assert!(regen < -100e3, "{regen}");
}

/// J1711's net energy verdict by hand: 10 Wh of pack against 1,500 Wh of fuel is 0.67 %,
/// within the 1 % tolerance; 20 Wh is 1.33 %, not.
#[test]
fn the_net_energy_verdict() {
    use results::HybridSummary;
    let (r, ok) = HybridSummary::net_energy(10.0, 1500.0);
    assert!((r - 10.0 / 1500.0).abs() < 1e-15 && ok);
    assert!(!HybridSummary::net_energy(-20.0, 1500.0).1);
}

/// A bad [hybrid] or a part the model does not take is refused with its key.
#[test]
fn bad_hybrid_files_are_refused_with_their_key() {
    let refused = |set: &str, key: &str| {
        let e = Vehicle::from_toml_str("elantra", ELANTRA, &[set.to_string()]).unwrap_err();
        assert!(e.to_string().contains(key), "{set}: {e}");
    };
    refused("hybrid.controller=\"dp\"", "hybrid.controller");
    refused("hybrid.soc_low=0.6", "hybrid.soc_low");
    refused(
        "hybrid.engine_off_power_kw=20.0",
        "hybrid.engine_off_power_kw",
    );
    refused("transmission.converter=true", "transmission.converter");
    refused(
        "motor.rotor_inertia_kg_m2=0.05",
        "motor.rotor_inertia_kg_m2",
    );
    refused("charger.efficiency=0.9", "charger");
    let no_motor = ELANTRA.replace("[motor]", "[unused]");
    assert!(Vehicle::from_toml_str("elantra", &no_motor, &[]).is_err());
}

/// The file's indicated efficiency gives Hyundai's published 40 % peak brake efficiency: the
/// best of brake over fuel power along the full load, scanned every 10 rpm.
#[test]
fn the_engine_peaks_at_its_makers_brake_efficiency() {
    let v = vehicle(&[]);
    let e = &drive(&v).engine.engine;
    let rpm = std::f64::consts::PI / 30.0;
    let best = (80..=630)
        .map(|n| {
            let w = f64::from(n) * 10.0 * rpm;
            let op = e.at(w, e.max_torque(w), 1.0);
            op.brake / op.fuel
        })
        .fold(0.0, f64::max);
    assert!((best - 0.40).abs() < 0.002, "{best}");
}

/// J1711's line by hand: 50 mpg with 100 Wh put into the pack (−100), and 52 mpg with 100 Wh
/// drawn from it (+100): at no change, the mean of 1/50 and 1/52 gal/mi,
/// 50.98 mpg; CO2 in proportion to the consumption; the slope (1/52 − 1/50)/200 Wh,
/// −0.3846 gal/100 mi per kWh.
#[test]
fn the_charge_correction_by_hand() {
    use results::ChargeCorrection;
    let c = ChargeCorrection::regression((50.0, 180.0, -100.0), (0.6, 52.0, 100.0)).unwrap();
    let c0 = 0.5 * (1.0 / 50.0 + 1.0 / 52.0);
    assert!(
        (c.fuel_economy_mpg - 1.0 / c0).abs() < 1e-9,
        "{}",
        c.fuel_economy_mpg
    );
    assert!((c.co2_g_per_mi - 180.0 * c0 * 50.0).abs() < 1e-9);
    let slope = (1.0 / 52.0 - 1.0 / 50.0) / 200.0 * 1e5;
    assert!((c.slope_gal_per_100mi_per_kwh.unwrap() - slope).abs() < 1e-12);
    assert!((slope + 0.3846).abs() < 1e-4);
    assert!(ChargeCorrection::regression((50.0, 180.0, 5.0), (0.6, 52.0, 5.0)).is_none());
}

/// The run API's correction is the line through the run and a run of the same car started at
/// the state of charge the first ended at, worked out here from two runs made by hand.
#[test]
fn the_run_apis_correction_is_the_line_through_two_runs() {
    let v = vehicle(&[]);
    let c = PreparedCycle::new(&builtin("hwfet").unwrap());
    let first = run(&v, &c, &RunSpec::backward()).unwrap().summary;
    let h = first.hybrid.as_ref().unwrap();
    assert!(!h.charge_sustaining, "{}", h.net_energy_change_fraction);
    let corr = h.correction.as_ref().unwrap();
    assert_eq!(corr.method, "regression");
    let soc2 = format!("battery.soc_initial={}", first.soc_final);
    let second = run(&vehicle(&[&soc2]), &c, &RunSpec::backward())
        .unwrap()
        .summary;
    let (n1, n2) = (
        h.battery_net_wh,
        second.hybrid.as_ref().unwrap().battery_net_wh,
    );
    let (c1, c2) = (
        1.0 / first.fuel.as_ref().unwrap().fuel_economy_mpg,
        1.0 / second.fuel.as_ref().unwrap().fuel_economy_mpg,
    );
    let at_zero = c1 - (c2 - c1) / (n2 - n1) * n1;
    assert!((corr.fuel_economy_mpg - 1.0 / at_zero).abs() < 1e-9 * corr.fuel_economy_mpg);
    assert_eq!(corr.second_battery_net_wh, Some(n2));
    assert_eq!(first.test_fuel_economy().unwrap().0, corr.fuel_economy_mpg);
}
