//! The paper's DC drive train in a vehicle, forward-facing: the armature current as a state of
//! its own under a current controller with a voltage limit, and the paper's P-I gain loop.

use evsim::cycle::builtin;

use evsim::{run, PreparedCycle, RunSpec, Vehicle};

const PAPER_DC: &str = include_str!("../../../vehicles/paper-dc-ev.toml");

fn vehicle(set: &[&str]) -> Vehicle {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    Vehicle::from_toml_str("paper-dc-ev.toml", PAPER_DC, &set).unwrap()
}

fn forward(v: &Vehicle, cycle: &str, dt: f64, save: usize) -> evsim::Run {
    let c = PreparedCycle::new(&builtin(cycle).unwrap());
    evsim::run(
        v,
        &c,
        &evsim::RunSpec {
            mode: evsim::run::Mode::Forward {
                time_step_s: dt,
                driver: evsim::control::Driver::default(),
            },
            record: evsim::Record::every(save),
            ..evsim::RunSpec::backward()
        },
    )
    .unwrap()
}

/// The pack's source voltage at the file's initial SOC (0.9): 54 cells at 3.85 V.
const E_START: f64 = 54.0 * 3.85;

#[test]
fn the_dc_drive_train_follows_udds_and_hwfet_as_the_backward_run_does() {
    let v = vehicle(&[]);
    for name in ["udds", "hwfet"] {
        let c = PreparedCycle::new(&builtin(name).unwrap());
        let back = run(&v, &c, &RunSpec::backward()).unwrap().summary;
        let f = forward(&v, name, 0.1, 0);
        let s = &f.summary;
        let diff = s.consumption_wh_per_km / back.consumption_wh_per_km - 1.0;
        assert!(diff.abs() < 0.005, "{name}: {diff}");
        assert_eq!(
            f.forward.as_ref().unwrap().tolerance.violations,
            0,
            "{name}"
        );
        assert!(s.ledger.closure_relative_error < 1e-9, "{name}");
        let d = f.forward.as_ref().unwrap().dc_summary.unwrap();
        // Unlimited, the closed current loop (τ_c = 5 ms against 0.1 s steps) ends each step on
        // its target: e^{−20} of the change is left.
        assert_eq!(d.voltage_limited_steps, 0, "{name}");
        assert!(
            d.current_error_max_a < 1e-6 * d.armature_current_peak_a,
            "{d:?}"
        );
        assert!(d.armature_voltage_peak_v < 600.0);
    }
}

#[test]
fn the_papers_gain_loop_in_a_vehicle_is_stable_and_its_error_is_large_only_at_the_start_and_at_sharp_changes(
) {
    let v = vehicle(&[]);
    let f = forward(&v, "hwfet", 0.1, 1);
    let d = f.forward.as_ref().unwrap().dc_summary.unwrap();
    let h = f.forward.as_ref().unwrap().dc_history.as_ref().unwrap();
    // At rest no gain matches the pack: the error is −E, as the paper's −200 V at t = 0.
    assert!((d.battery_error_initial_v + E_START).abs() < 1e-9, "{d:?}");
    assert!((h.battery_error_v[0] + E_START).abs() < 1e-9);
    // It settles within seconds of the start and stays within ±1 V nearly all the time.
    assert!(d.battery_error_settling_s < 5.0, "{d:?}");
    assert!(d.battery_error_fraction_within_1v > 0.99, "{d:?}");
    // Bounded: K stays between its floor and the ratio the voltage limit allows over the pack.
    assert!(d.gain_min >= 0.1 && d.gain_max < 600.0 / 190.0, "{d:?}");
    // Large only at sharp changes: every step whose error exceeds 1 V (K free, after settling)
    // has the armature voltage step by more than 1 V from the step before, or follows such a
    // step within 0.3 s; in steady driving the error is a fraction of a volt.
    let mut quiet = Vec::new();
    for k in 4..h.len() {
        if h.time_s[k] < d.battery_error_settling_s + 1.0 || h.controller_gain[k] <= 0.1 + 1e-12 {
            continue;
        }
        let jumped = (k - 3..=k)
            .any(|j| (h.armature_voltage_v[j] - h.armature_voltage_v[j - 1]).abs() > 1.0);
        if !jumped {
            quiet.push(h.battery_error_step_peak_v[k].abs());
        }
    }
    let worst_quiet = quiet.iter().cloned().fold(0.0, f64::max);
    assert!(quiet.len() > h.len() / 2, "{} of {}", quiet.len(), h.len());
    assert!(worst_quiet < 1.0, "{worst_quiet}");
    // The largest error after settling is where the trace's deceleration steps, well above that.
    assert!(d.battery_error_peak_after_settling_v > 2.0, "{d:?}");
    // On UDDS, with its 17 stops (each a fresh start from K's floor), still most of the time.
    let u = forward(&v, "udds", 0.1, 0)
        .forward
        .unwrap()
        .dc_summary
        .unwrap();
    assert!(u.battery_error_fraction_within_1v > 0.95, "{u:?}");
    assert!(u.gain_saturated_s > 200.0, "{u:?}");
}

#[test]
fn the_voltage_limit_caps_the_armature_and_the_vehicle_falls_behind() {
    // 300 V is the back-EMF at 176 rad/s, 63 km/h: HWFET goes faster.
    let v = vehicle(&["motor.max_voltage_v=300"]);
    let f = forward(&v, "hwfet", 0.1, 0);
    let d = f.forward.as_ref().unwrap().dc_summary.unwrap();
    assert!(d.voltage_limited_steps > 100, "{d:?}");
    assert!(d.armature_voltage_peak_v <= 300.0 + 1e-9, "{d:?}");
    assert!(f.summary.trace_miss_max_kmh > 10.0);
    assert!(f.forward.as_ref().unwrap().tolerance.violations > 0);
    assert!(f.summary.ledger.closure_relative_error < 1e-9);
}

#[test]
fn energy_converges_as_the_step_is_halved() {
    let v = vehicle(&[]);
    let e: Vec<f64> = [0.2, 0.1, 0.05]
        .iter()
        .map(|&dt| forward(&v, "udds", dt, 0).summary.consumption_wh_per_km)
        .collect();
    let (d1, d2) = ((e[0] - e[1]).abs(), (e[1] - e[2]).abs());
    assert!(d2 < d1 && d2 < 1e-3 * e[2], "{e:?}");
}

#[test]
fn full_throttle_acceleration_of_the_dc_car_matches_its_torque_and_power_limits() {
    let v = vehicle(&[]);
    let p = evsim::run::perf::performance(&v).unwrap();
    // By hand: 350 N·m × 3.0 × 0.97 / 0.30 m = 3,395 N at the wheels, less 106 N of rolling
    // resistance, on 1,200 + 2.0/0.30² = 1,222 kg: 2.69 m/s² up to the corner speed
    // (85 kW / 350 N·m = 242.9 rad/s, 24.3 m/s): 9.0 s; then at 85 kW × 0.97 to 27.78 m/s:
    // 1,222·(27.78² − 24.3²)/(2·82,450) = 1.34 s. 10.4 s in all, before drag (about 3 %).
    let by_hand = 10.4;
    let t = p.zero_to_100_kmh_s.expect("reaches 100 km/h");
    assert!(t > by_hand && t < by_hand * 1.06, "{t}");
    // Top speed: the motor's 3,300 rpm at 3.0:1 on 0.30 m wheels.
    let top = 3300.0 * std::f64::consts::PI / 30.0 * 0.30 / 3.0 * 3.6;
    assert!(
        (p.top_speed_kmh - top).abs() < 0.01 * top,
        "{} vs {top}",
        p.top_speed_kmh
    );
}

#[test]
fn one_very_long_step_stays_finite() {
    // A two-point cycle of 20,000 s run as one step: the armature and the gain loop (capped at
    // 100,000 sub-steps) stay finite and the books close.
    let csv = b"time_s,speed_kmh\n0,0\n20000,0\n";
    let cycle = evsim::cycle::SpeedCycle::from_csv_bytes("long", "long.csv", csv).unwrap();
    let c = PreparedCycle::new(&cycle);
    let f = evsim::run(
        &vehicle(&[]),
        &c,
        &evsim::RunSpec {
            mode: evsim::run::Mode::Forward {
                time_step_s: 1e5,
                driver: evsim::control::Driver::default(),
            },
            record: evsim::Record::every(1),
            ..evsim::RunSpec::backward()
        },
    )
    .unwrap();
    let d = f.forward.as_ref().unwrap().dc_summary.unwrap();
    assert!(d.gain_min.is_finite() && d.gain_max.is_finite(), "{d:?}");
    assert!(f.summary.ledger.closure_relative_error < 1e-9);
    assert_eq!(
        f.forward
            .as_ref()
            .unwrap()
            .dc_history
            .as_ref()
            .unwrap()
            .len(),
        2
    );
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]

    /// Random DC machines, current loops, voltage limits, gain-loop gains, steps and traces: a
    /// run either ends with a typed error or with every figure finite, the voltage within its
    /// limit and the books closed.
    #[test]
    fn random_dc_drive_trains_stay_finite_and_within_their_limits(
        km in 0.5f64..3.0,
        r in 0.01f64..0.5,
        l in 1e-4f64..0.1,
        vmax in 50.0f64..1000.0,
        tau_c in 1e-4f64..0.1,
        kp in 0.0f64..0.01,
        ki in 0.0f64..2.0,
        dt in 0.01f64..1.0,
        speeds in proptest::collection::vec(0.0f64..120.0, 2..30),
    ) {
        let set: Vec<String> = vec![
            format!("motor.torque_constant_nm_per_a={km}"),
            format!("motor.armature_resistance_ohm={r}"),
            format!("motor.armature_inductance_h={l}"),
            format!("motor.max_voltage_v={vmax}"),
            format!("motor.current_loop_time_constant_s={tau_c}"),
            format!("motor.gain_controller.kp_per_v={kp}"),
            format!("motor.gain_controller.ki_per_v_s={ki}"),
        ];
        let v = Vehicle::from_toml_str("paper-dc-ev.toml", PAPER_DC, &set).unwrap();
        let mut csv = String::from("time_s,speed_kmh\n0,0\n");
        for (k, s) in speeds.iter().enumerate() {
            csv.push_str(&format!("{},{s}\n", 2 * (k + 1)));
        }
        let cycle = evsim::cycle::SpeedCycle::from_csv_bytes("random", "random.csv", csv.as_bytes()).unwrap();
        let options = evsim::RunSpec { mode: evsim::run::Mode::Forward { time_step_s: dt, driver: evsim::control::Driver::default() }, record: evsim::Record::every(1), ..evsim::RunSpec::backward() };
        match evsim::run(&v, &PreparedCycle::new(&cycle), &options) {
            Ok(f) => {
                let s = &f.summary;
                proptest::prop_assert!(s.ledger.closure_relative_error < 1e-9, "{:?}", s.ledger);
                let d = f.forward.as_ref().unwrap().dc_summary.unwrap();
                proptest::prop_assert!(d.armature_voltage_peak_v <= vmax * (1.0 + 1e-12), "{d:?}");
                let json = serde_json::to_string(&d).unwrap();
                proptest::prop_assert!(!json.contains("null"), "{json}");
                let h = f.forward.as_ref().unwrap().dc_history.as_ref().unwrap();
                for (name, col) in h.columns() {
                    proptest::prop_assert!(col.iter().all(|x| x.is_finite()), "{name}");
                }
            }
            Err(e) => {
                let m = e.to_string();
                proptest::prop_assert!(m.contains("step") || m.contains("key"), "{m}");
            }
        }
    }
}
