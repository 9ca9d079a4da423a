//! Forward-facing runs against the backward runs, the EPA speed tolerance, and analytic
//! references: coast-down with road load alone, constant-power acceleration.

use evsim::cycle::builtin;
use evsim::run::coast_down;
use evsim::{run, PreparedCycle, RunSpec, Vehicle};

const MODEL3: &str = include_str!("../../../vehicles/tesla-model-3-lr-awd-2022.toml");
const BOLT: &str = include_str!("../../../vehicles/chevrolet-bolt-ev-2017.toml");

fn vehicle(text: &str, set: &[&str]) -> Vehicle {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    Vehicle::from_toml_str("test", text, &set).unwrap()
}

#[test]
fn forward_agrees_with_backward_and_stays_in_the_epa_band() {
    for text in [MODEL3, BOLT] {
        let v = vehicle(text, &[]);
        for name in ["udds", "hwfet"] {
            let c = PreparedCycle::new(&builtin(name).unwrap());
            let back = run(&v, &c, &RunSpec::backward()).unwrap().summary;
            let fwd = evsim::run(
                &v,
                &c,
                &evsim::RunSpec {
                    mode: evsim::run::Mode::Forward {
                        time_step_s: evsim::run::FORWARD_STEP_S,
                        driver: evsim::control::Driver::default(),
                    },
                    record: evsim::Record::every(0),
                    ..evsim::RunSpec::backward()
                },
            )
            .unwrap();
            let f = &fwd.summary;
            let diff = f.consumption_wh_per_km / back.consumption_wh_per_km - 1.0;
            eprintln!("{} {name}: forward {:.2} vs backward {:.2} Wh/km ({:+.3} %), max trace error {:.3} km/h", v.name, f.consumption_wh_per_km, back.consumption_wh_per_km, 100.0 * diff, fwd.forward.as_ref().unwrap().trace_error_max_kmh);
            assert!(diff.abs() < 0.02, "{name}: {diff}");
            assert_eq!(
                fwd.forward.as_ref().unwrap().tolerance.violations,
                0,
                "{name}: {:?}",
                fwd.forward.as_ref().unwrap().tolerance
            );
            assert!(f.ledger.closure_relative_error < 1e-9);
            assert!((f.distance_km / back.distance_km - 1.0).abs() < 0.01);
        }
    }
}

#[test]
fn a_weak_vehicle_falls_behind_and_the_report_says_when() {
    let v = vehicle(
        MODEL3,
        &["motor.peak_power_kw=40", "motor.peak_torque_nm=200"],
    );
    let c = PreparedCycle::new(&builtin("us06").unwrap());
    let f = evsim::run(
        &v,
        &c,
        &evsim::RunSpec {
            mode: evsim::run::Mode::Forward {
                time_step_s: evsim::run::FORWARD_STEP_S,
                driver: evsim::control::Driver::default(),
            },
            record: evsim::Record::every(0),
            ..evsim::RunSpec::backward()
        },
    )
    .unwrap();
    assert!(
        f.forward.as_ref().unwrap().tolerance.violations > 10
            && f.forward.as_ref().unwrap().tolerance.worst_time_s.is_some(),
        "{:?}",
        f.forward.as_ref().unwrap().tolerance
    );
    assert!(f.forward.as_ref().unwrap().trace_error_max_kmh > 10.0);
    assert!(f.summary.ledger.closure_relative_error < 1e-9);
}

#[test]
fn coast_down_with_road_load_alone_matches_the_analytic_solution() {
    // With B = 0 and no rotating inertia: m·dv/dt = −(A + C·v²), so
    // v(t) = √(A/C)·tan(atan(v₀·√(C/A)) − t·√(A·C)/m).
    let v = vehicle(MODEL3, &["road_load.b_n_per_mps=0"]);
    let (a, c, m) = (155.60f64, 0.32942f64, 1927.8f64);
    let v0 = 30.0;
    let exact =
        |t: f64| (a / c).sqrt() * ((v0 * (c / a).sqrt()).atan() - t * (a * c).sqrt() / m).tan();
    let mut errors = Vec::new();
    for dt in [1.0, 0.5, 0.25] {
        let speeds = coast_down(&v, v0, 60.0, dt).unwrap();
        let err = (speeds.last().unwrap() - exact(60.0)).abs();
        errors.push(err);
    }
    assert!(errors[2] < 1e-4, "{errors:?}");
    // The implicit midpoint rule is second order: halving the step quarters the error.
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!((3.5..4.5).contains(&ratio), "{errors:?}");
    }
}

#[test]
fn constant_power_acceleration_matches_the_energy_balance() {
    // No road load, lossless drive train, a motor limited by power alone: m·v·dv/dt = P, so
    // v(t) = √(v₀² + 2·P·t/m). The midpoint step conserves kinetic energy exactly, at any step.
    let without_generic = MODEL3.replace("generic_map_power_kw = 211.0\n", "");
    let v = vehicle(
        &without_generic,
        &[
            "road_load.a_n=0",
            "road_load.b_n_per_mps=0",
            "road_load.c_n_per_mps2=0",
            "driveline.efficiency=1",
            "inverter.efficiency=1",
            "motor.peak_torque_nm=1000000",
            "motor.peak_power_kw=100",
            "motor.max_speed_rpm=100000",
            "motor.efficiency_speed_rpm=[0, 100000]",
            "motor.efficiency_torque_nm=[0, 1000000]",
            "motor.efficiency=[[1.0, 1.0], [1.0, 1.0]]",
            "motor.drag_in_road_load=false",
            "aux.power_w=0",
            // Tyres that never slip: the test is about power, not grip.
            "body.tyre_friction_coefficient=100",
        ],
    );
    // A trace no vehicle could follow: full power from the first step to the last.
    let text = "time_s,speed_mps\n0,5\n1,60\n20,60\n";
    let cycle =
        evsim::cycle::SpeedCycle::from_csv_bytes("flat out", "test", text.as_bytes()).unwrap();
    let c = PreparedCycle::new(&cycle);
    for dt in [0.5, 0.1] {
        let f = evsim::run(
            &v,
            &c,
            &evsim::RunSpec {
                mode: evsim::run::Mode::Forward {
                    time_step_s: dt,
                    driver: evsim::control::Driver::default(),
                },
                record: evsim::Record::every(1),
                ..evsim::RunSpec::backward()
            },
        )
        .unwrap();
        let h = f.history.unwrap();
        let m = 1927.8;
        for (t, kmh) in h.time_s().iter().zip(h.column("speed_kmh").unwrap()) {
            let exact = (25.0 + 2.0 * 100_000.0 * t / m).sqrt();
            assert!(
                (kmh / 3.6 - exact).abs() < 1e-6 * exact,
                "t = {t}: {} vs {exact}",
                kmh / 3.6
            );
        }
    }
}

#[test]
fn the_result_converges_as_the_step_shrinks() {
    let v = vehicle(MODEL3, &[]);
    let c = PreparedCycle::new(&builtin("us06").unwrap());
    let e = |dt: f64| {
        evsim::run(
            &v,
            &c,
            &evsim::RunSpec {
                mode: evsim::run::Mode::Forward {
                    time_step_s: dt,
                    driver: evsim::control::Driver::default(),
                },
                record: evsim::Record::every(0),
                ..evsim::RunSpec::backward()
            },
        )
        .unwrap()
        .summary
        .consumption_wh_per_km
    };
    let (a, b, d) = (e(0.5), e(0.25), e(0.125));
    assert!((c_diff(b, d)) < c_diff(a, b), "{a} {b} {d}");
    fn c_diff(x: f64, y: f64) -> f64 {
        (x - y).abs()
    }
}

#[test]
fn performance_figures_are_plausible_for_the_published_model_3() {
    // Published for the 2022 Model 3 Long Range AWD: 0-60 mph in 4.2 s, 145 mph (233.4 km/h:
    // the controller's limit, `limits.top_speed_kmh`); without it the model stops at the
    // motors' 18,000 rpm, 251.8 km/h.
    let p = evsim::run::perf::performance(&vehicle(MODEL3, &[])).unwrap();
    assert!(
        (p.top_speed_kmh - 233.4).abs() < 1e-9,
        "{}",
        p.top_speed_kmh
    );
    let p = evsim::run::perf::performance(&vehicle(MODEL3, &["limits.top_speed_kmh=400"])).unwrap();
    let z60 = p.zero_to_60_mph_s.unwrap();
    assert!((3.6..5.0).contains(&z60), "{z60}");
    assert!(
        p.zero_to_100_kmh_s.unwrap() > z60,
        "100 km/h is above 60 mph"
    );
    assert!((p.top_speed_kmh - 251.8).abs() < 0.5, "{}", p.top_speed_kmh);
    // Grip bounds the grade: μ = 0.9 on all wheels, tan θ < 0.9.
    assert!(
        p.max_grade_at_50_kmh_pct < 90.0 && p.max_grade_at_50_kmh_pct > 60.0,
        "{}",
        p.max_grade_at_50_kmh_pct
    );
    assert!(p.hill_start_grade_pct <= p.max_grade_at_50_kmh_pct + 5.0);
    // A front-wheel-drive car with 70 % of its weight on the driven axle and a smaller motor.
    let b = evsim::run::perf::performance(&vehicle(BOLT, &[])).unwrap();
    assert!(b.zero_to_60_mph_s.unwrap() > z60 && b.top_speed_kmh < p.top_speed_kmh);
}

#[test]
fn the_limiter_holds_a_forward_run_at_its_speed_and_the_driver_does_not_wind_up() {
    // A trace to 200 km/h held for a minute, then down to 100 km/h held: limited to 150 km/h,
    // the car holds 150 while the trace asks 200, and once the trace is at 100 it follows it
    // with no overshoot from an integral wound up while the limiter held it back.
    let text = "time_s,speed_kmh\n0,0\n60,200\n120,200\n150,100\n240,100\n";
    let c = evsim::cycle::SpeedCycle::from_csv_bytes("limit", "test", text.as_bytes()).unwrap();
    let c = PreparedCycle::new(&c);
    let spec = RunSpec::forward(0.1).recording(evsim::Record::every(1));
    let limited = vehicle(MODEL3, &["limits.top_speed_kmh=150"]);
    let r = run(&limited, &c, &spec).unwrap();
    let h = r.history.as_ref().unwrap();
    let at = |t0: f64, t1: f64| {
        h.time_s()
            .iter()
            .zip(h.column_or_empty("speed_kmh"))
            .filter(move |(t, _)| (t0..=t1).contains(*t))
            .map(|(_, v)| *v)
    };
    let top = at(0.0, 240.0).fold(0.0, f64::max);
    assert!(top <= 150.0 + 1e-9 && top > 149.9, "{top}");
    assert!(at(80.0, 120.0).all(|v| (v - 150.0).abs() < 0.1));
    assert!(
        at(160.0, 240.0).all(|v| (v - 100.0).abs() < 1.0),
        "no overshoot at 100 km/h"
    );
    assert!(
        r.summary.trace_miss_max_kmh > 49.0,
        "{}",
        r.summary.trace_miss_max_kmh
    );
    // Without a limit the same car follows the trace.
    let free = run(&vehicle(MODEL3, &["limits.top_speed_kmh=400"]), &c, &spec).unwrap();
    assert!(
        free.summary.trace_miss_max_kmh < 3.2,
        "{}",
        free.summary.trace_miss_max_kmh
    );
}

#[test]
fn a_limit_that_is_no_speed_is_refused_naming_its_key() {
    let set = ["limits.top_speed_kmh=-5".to_string()];
    let e = Vehicle::from_toml_str("car.toml", MODEL3, &set)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("limits.top_speed_kmh") && e.contains("-5"),
        "{e}"
    );
}
