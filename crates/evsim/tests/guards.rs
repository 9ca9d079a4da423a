//! Numerical guards and extreme but valid inputs: a NaN arising inside a run stops it with an
//! error naming the step, time and signal; long cycles, tiny steps and huge cycles either run
//! correctly or are refused with a reason.

use evsim::cycle::{builtin, SpeedCycle, TorqueCycle};
use evsim::{
    run, run_paper, Error, PaperModel, PreparedCycle, Record, RunOptions, RunSpec, Scenario,
    Vehicle,
};

const MODEL3: &str = include_str!("../../../vehicles/tesla-model-3-lr-awd-2022.toml");

fn model3() -> Vehicle {
    Vehicle::from_toml_str("model 3", MODEL3, &[]).unwrap()
}

const SUMMARY: RunSpec = RunSpec::backward();

#[test]
fn a_nan_inside_a_run_is_an_error_naming_step_time_and_signal() {
    // The file would refuse a NaN mass; built in code it reaches the step loop.
    let mut v = model3();
    v.chassis.mass_kg = f64::NAN;
    let c = PreparedCycle::new(&builtin("udds").unwrap());
    match run(&v, &c, &SUMMARY) {
        Err(Error::NonFinite {
            step,
            time_s,
            signal,
            ..
        }) => {
            // UDDS idles for its first 20 s (at rest nothing is computed from the mass); the
            // first step that moves is the one that reports it, at 1 Hz step n ends at n s.
            assert_eq!(step, 21, "{signal}");
            assert_eq!(time_s, step as f64);
            assert_eq!(signal, "tractive_force_n");
        }
        other => panic!("expected a NonFinite error, got {other:?}"),
    }
    // An infinite capacity is finite arithmetic until SOC: 0/∞ is fine, but an infinite
    // resistance gives no current: also reported, not passed on.
    let mut v = model3();
    v.powertrain.battery_mut().unwrap().r0 = evsim::table::Table1::constant(f64::INFINITY);
    assert!(matches!(
        run(&v, &c, &SUMMARY),
        Err(Error::NonFinite { .. })
    ));
}

#[test]
fn a_ten_hour_cycle_runs_the_battery_down_and_says_so() {
    // 10 h at 100 km/h with a start from rest: about 1,000 km, more than the pack holds.
    let n = 36_000;
    let t: Vec<f64> = (0..=n).map(f64::from).collect();
    let v: Vec<f64> = (0..=n)
        .map(|i| {
            if i < 20 {
                i as f64 * 100.0 / 3.6 / 20.0
            } else {
                100.0 / 3.6
            }
        })
        .collect();
    let c = SpeedCycle::new("ten hours", "test", 0, t, v, vec![]).unwrap();
    let veh = model3();
    let s = run(&veh, &PreparedCycle::new(&c), &SUMMARY)
        .unwrap()
        .summary;
    assert!(s.ledger.closure_relative_error < 1e-9);
    // Empty, it stops at the bottom of its window, and even the auxiliaries go unserved.
    assert!(
        (s.soc_final - veh.battery().unwrap().soc_min).abs() < 1e-9,
        "{}",
        s.soc_final
    );
    assert!(s.aux_unserved_wh > 0.0);
    assert!(s.distance_km < s.target_distance_km && s.trace_miss_seconds > 3_600.0);
    // The distance it did cover is what the usable energy allows at its consumption.
    assert!(
        s.distance_km > 300.0 && s.distance_km < 700.0,
        "{}",
        s.distance_km
    );
}

#[test]
fn a_microsecond_step_matches_the_exact_energies() {
    // One second of a ramp at 1 µs (10⁶ steps): the motor-side energies are exact integrals.
    let s = Scenario::paper().unwrap();
    let cycle = TorqueCycle::new(
        "ramp",
        0,
        vec![0.0, 1.0],
        vec![100.0, 200.0],
        vec![50.0, 50.0],
    )
    .unwrap();
    let model = PaperModel {
        cycle,
        time_step_s: 1e-6,
        ..s.model
    };
    let r = run_paper(&model, RunOptions { save_interval: 0 }, "test")
        .unwrap()
        .summary;
    assert_eq!(r.steps, 1_000_000);
    // ∫T·ω = 50·150 = 7500 J; copper loss (50/1.7)²·0.05 J.
    assert!((r.ledger.road_wh * 3600.0 - 7500.0).abs() < 1e-9);
    let copper = (50.0f64 / 1.7).powi(2) * 0.05;
    assert!((r.ledger.motor_copper_loss_wh * 3600.0 - copper).abs() < 1e-9);
    // Recording every step would be 10⁶ rows: allowed; a 100 s cycle at 1 µs every step would
    // not be, and is refused with a reason.
    let long = PaperModel {
        time_step_s: 1e-6,
        ..Scenario::paper().unwrap().model
    };
    let e = run_paper(&long, RunOptions { save_interval: 1 }, "paper")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("simulation.save_interval") && e.contains("record every"),
        "{e}"
    );
}

#[test]
fn a_ten_million_point_cycle_runs_in_bounded_memory() {
    let n = 10_000_000usize;
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.1).collect();
    let v: Vec<f64> = (0..n)
        .map(|i| 15.0 + 5.0 * ((i as f64) * 1e-3).sin())
        .collect();
    let c = SpeedCycle::new("huge", "test", 0, t, v, vec![]).unwrap();
    let p = PreparedCycle::new(&c);
    let veh =
        Vehicle::from_toml_str("m3", MODEL3, &["battery.capacity_ah=4000".to_string()]).unwrap();
    let e = run(&veh, &p, &RunSpec::backward().recording(Record::every(1)))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("save_interval") && e.contains("record every"),
        "{e}"
    );
    let k = evsim::run::save_interval_for(p.steps.len(), evsim::run::MAX_HISTORY_ROWS);
    let r = run(&veh, &p, &RunSpec::backward().recording(Record::every(k))).unwrap();
    assert!(r.history.unwrap().len() <= evsim::run::MAX_HISTORY_ROWS);
    assert!(r.summary.ledger.closure_relative_error < 1e-9);
}

#[test]
fn at_the_edge_of_top_speed() {
    // The Model 3's top speed: 18,000 rpm through 9:1 on 0.334 m, 251.8 km/h. A cruise at it is
    // followed; 1 % faster is not, and the shortfall says so.
    let veh = model3();
    let top = 18_000.0 * std::f64::consts::PI / 30.0 * 0.334 / 9.0;
    let cruise = |v: f64| {
        let t: Vec<f64> = (0..=60).map(f64::from).collect();
        SpeedCycle::new("cruise", "test", 0, t, vec![v; 61], vec![]).unwrap()
    };
    let at = run(
        &veh,
        &PreparedCycle::new(&cruise(top * (1.0 - 1e-9))),
        &SUMMARY,
    )
    .unwrap()
    .summary;
    assert_eq!(at.trace_miss_max_kmh, 0.0);
    let over = run(&veh, &PreparedCycle::new(&cruise(top * 1.01)), &SUMMARY)
        .unwrap()
        .summary;
    assert!(over.trace_miss_max_kmh > 0.0 && over.limited_steps.motor > 0);
}
