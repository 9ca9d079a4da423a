//! The series-parallel coupling (Honda's two-motor hybrid) by hand, its clutch, its runs and
//! its refusals.
use super::tests::{drive, ROOM};
use crate::cycle::builtin;
use crate::run::{run, PreparedCycle, RunSpec};
use crate::vehicle::Vehicle;

const ACCORD: &str = include_str!("../../../../../vehicles/honda-accord-hybrid-2022.toml");

fn vehicle(overrides: &[&str]) -> Vehicle {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Vehicle::from_toml_str("accord", ACCORD, &o).unwrap()
}

const RPM: f64 = std::f64::consts::PI / 30.0;

/// In series the engine's torque all goes to the generator (at the engine's speed: ratio 1)
/// and none to the ring; MG2 gives the ring's torque through its 2.454 reduction. With the
/// clutch closed the engine turns at 0.806 times the ring, gives 0.806·T_e to it, MG2 the
/// rest, and the generator turns idle.
#[test]
fn a_series_point_and_a_locked_one_by_hand() {
    let v = vehicle(&[]);
    let d = drive(&v);
    assert_eq!(d.coupling.kind(), "series");
    let (w_r, t_r) = (3000.0 * RPM, 120.0);
    let p = d
        .point((w_r, t_r), Some((2000.0 * RPM, 100.0)), false, 1.0, ROOM)
        .unwrap();
    assert!((p.generator_speed - 2000.0 * RPM).abs() < 1e-12);
    assert_eq!(p.generator_torque, -100.0);
    assert!((p.motor_speed - 2.454 * w_r).abs() < 1e-9);
    assert!((p.motor_torque - 120.0 / 2.454).abs() < 1e-12);
    assert!((p.ring_torque - 120.0).abs() < 1e-9 && !p.locked);
    let g = d.generator.electrical_power(p.generator_speed, -100.0).0;
    let m = d.motor.electrical_power(p.motor_speed, p.motor_torque).0;
    assert!(g < -0.8 * 100.0 * 2000.0 * RPM, "{g}");
    let dc = |e: f64| if e >= 0.0 { e / 0.97 } else { e * 0.97 };
    assert!((p.dc - (dc(g) + dc(m))).abs() < 1e-9);
    // Locked: the engine at the ring's speed times the ratio.
    let w_e = 0.806 * w_r;
    let l = d
        .point((w_r, t_r), Some((w_e, 100.0)), true, 1.0, ROOM)
        .unwrap();
    assert!(l.locked && l.generator_torque == 0.0);
    assert!((l.generator_speed - w_e).abs() < 1e-12);
    assert!((l.motor_torque - (120.0 - 80.6) / 2.454).abs() < 1e-12);
    assert!((l.ring_torque - 120.0).abs() < 1e-9);
    assert_eq!(l.engine, d.engine.at(w_e, 100.0, 1.0));
    // The engine off: the generator stands.
    let off = d.point((w_r, t_r), None, false, 1.0, ROOM).unwrap();
    assert!(off.generator_speed == 0.0 && off.generator_electrical == 0.0);
}

/// The clutch closes only above its road speed, and on the highway it pays: with it, the
/// HWFET burns less than in pure series (the engine's power reaches the wheels without the
/// generator's, the inverters' and MG2's losses). Every run's ledger closes.
#[test]
fn the_clutch_closes_above_its_speed_and_saves_fuel_on_the_highway() {
    let c = PreparedCycle::new(&builtin("hwfet").unwrap());
    let spec = RunSpec::backward().recording(crate::run::Record::Every(1));
    let r = run(&vehicle(&[]), &c, &spec).unwrap();
    let h = r.history.as_ref().unwrap();
    let (mode, speed) = (h.column("mode").unwrap(), h.column("speed_kmh").unwrap());
    let locked: Vec<f64> = (0..mode.len())
        .filter(|&i| mode[i] == 4.0)
        .map(|i| speed[i])
        .collect();
    assert!(locked.len() > 100, "{}", locked.len());
    // The engine's power column is its speed times its torque.
    let (n, t_e, p_e) = (
        h.column("engine_speed_rpm").unwrap(),
        h.column("engine_torque_nm").unwrap(),
        h.column("engine_power_w").unwrap(),
    );
    for i in 0..n.len() {
        assert!(
            (p_e[i] - n[i] * RPM * t_e[i]).abs() < 1e-6 * (1.0 + p_e[i].abs()),
            "{i}"
        );
    }
    // Each locked row's speed is the step's end; its mean speed was at least 70 km/h.
    assert!(locked.iter().all(|&v| v > 68.0), "{locked:?}");
    let series = vehicle(&["series.lockup_min_speed_kmh=1000.0"]);
    let s = run(&series, &c, &spec).unwrap();
    let ms = s.history.as_ref().unwrap().column("mode").unwrap();
    assert!(ms.iter().all(|&m| m != 4.0));
    let mpg = |r: &crate::results::Run| r.summary.test_fuel_economy().unwrap().0;
    assert!(mpg(&r) > 1.03 * mpg(&s), "{} against {}", mpg(&r), mpg(&s));
    for r in [&r, &s] {
        assert!(r.summary.ledger.closure_relative_error < 1e-9);
    }
}

/// Every run's ledger closes and the pack is sustained; the trace is followed.
#[test]
fn every_run_closes_its_ledger_and_follows_the_trace() {
    let v = vehicle(&[]);
    for cycle in ["udds", "us06", "ftp75"] {
        let c = PreparedCycle::new(&builtin(cycle).unwrap());
        let s = run(&v, &c, &RunSpec::backward()).unwrap().summary;
        assert!(s.ledger.closure_relative_error < 1e-9, "{cycle}");
        assert!((s.soc_final - 0.55).abs() < 0.15, "{cycle}");
        assert!(
            s.trace_miss_max_kmh < 1.0,
            "{cycle}: {}",
            s.trace_miss_max_kmh
        );
    }
}

/// A generator too slow for the engine's peak-power speed, a missing [series], another
/// kind's [planetary], and a power split whose MG1 cannot start the engine at rest are
/// refused with the key and what to change.
#[test]
fn inconsistent_two_machine_hybrids_are_refused_at_load() {
    let refused = |text: &str, set: &[&str], key: &str, says: &str| {
        let o: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        let e = Vehicle::from_toml_str("x", text, &o)
            .unwrap_err()
            .to_string();
        assert!(e.contains(key) && e.contains(says), "{set:?}: {e}");
    };
    // The engine's peak power is near its rated 6,200 rpm: at ratio 1 a 5,000 rpm generator
    // cannot turn it there, a 6,200 rpm one can.
    refused(
        ACCORD,
        &["generator.max_speed_rpm=5000.0"],
        "generator.max_speed_rpm",
        "peak power",
    );
    assert!(
        Vehicle::from_toml_str("x", ACCORD, &["generator.max_speed_rpm=6200.0".into()]).is_ok()
    );
    refused(
        ACCORD,
        &["series.generator_ratio=0.0"],
        "series.generator_ratio",
        "",
    );
    let no_series = ACCORD.replace("[series]", "[unused]");
    assert!(Vehicle::from_toml_str("x", &no_series, &[]).is_err());
    let with_planetary = format!("{ACCORD}\n[planetary]\nsun_teeth = 30\nring_teeth = 78\n");
    refused(&with_planetary, &[], "planetary", "another powertrain");
    // The Prius's MG1 at 3,000 rpm cannot turn 3.6 × its 1,000 rpm idle.
    let prius = include_str!("../../../../../vehicles/toyota-prius-2022.toml");
    refused(
        prius,
        &["generator.max_speed_rpm=3000.0"],
        "generator.max_speed_rpm",
        "3600 rpm",
    );
}
