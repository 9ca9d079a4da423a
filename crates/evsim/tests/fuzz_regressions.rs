//! The fuzz targets' invariants in the normal test suite: every input in
//! `fuzz/regressions/<target>/` (inputs that once crashed, hung or gave a non-finite result) and a
//! few hand-written edge cases go through the same functions as the fuzz targets
//! (`fuzz/harness.rs`): each must give a result or a typed error, with every number finite.

#[path = "../../../fuzz/harness.rs"]
mod harness;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use evsim::Vehicle;
use harness::{PaperRunInput, PaperScalars, SpeedCycleInput, TorqueCycleInput, WholeRunInput};

/// Far more than any input needs at opt-level 2 (the slowest takes milliseconds); a run this
/// slow is the "takes far too long" failure.
const TOO_SLOW: Duration = Duration::from_secs(30);

fn regression_files(target: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/regressions")
        .join(target);
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return Vec::new();
    };
    let mut files: Vec<PathBuf> = entries
        .map(|e| e.expect("a readable folder").path())
        .filter(|p| p.is_file())
        .filter(|p| !p.file_name().unwrap().to_string_lossy().starts_with('.'))
        .collect();
    files.sort();
    files
}

/// Runs `check` on each case, collecting panics and slow cases, and fails naming them all.
fn run_cases<T: std::panic::RefUnwindSafe>(cases: &[(String, T)], check: impl Fn(&T)) {
    let check = std::panic::AssertUnwindSafe(check);
    let mut failures = Vec::new();
    for (name, input) in cases {
        let start = Instant::now();
        let outcome = std::panic::catch_unwind(|| check(input));
        let elapsed = start.elapsed();
        if outcome.is_err() {
            failures.push(format!("{name}: panicked (message above)"));
        } else if elapsed > TOO_SLOW {
            failures.push(format!("{name}: took {elapsed:?}"));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} case(s) failed:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

fn file_cases(target: &str) -> Vec<(String, Vec<u8>)> {
    regression_files(target)
        .into_iter()
        .map(|p| {
            let data = std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            (p.display().to_string(), data)
        })
        .collect()
}

fn text_cases(target: &str, texts: &[&str]) -> Vec<(String, Vec<u8>)> {
    let mut cases = file_cases(target);
    cases.extend(
        texts
            .iter()
            .map(|t| (format!("hand-written {t:?}"), t.as_bytes().to_vec())),
    );
    cases
}

#[test]
fn cycle_csv_regressions_and_edge_cases() {
    let cases = text_cases(
        "cycle_csv",
        &[
            "",
            "\u{feff}",
            "\r",
            "time_s,speed_mph,grade_pct\n0,0,100\n1e300,1e300,-100\n",
            "time_s,speed_kmh\n0,nan\n1,inf\n",
            "time_s,speed_rad_s,torque_nm\n0,0,0\n1e-320,1,1\n",
            "time_s,speed_rad_s,torque_nm,time_s\n0,0,0,0\n",
            "#\n#\ntime_s,speed_kmh\n\"0\",\"1\"\n1,2,3\n",
        ],
    );
    run_cases(&cases, |d| harness::cycle_csv(d));
}

#[test]
fn scenario_toml_regressions_and_edge_cases() {
    let paper = evsim::paper::scenario::PAPER_TOML;
    let step = |s: &str| paper.replace("time_step_s = 0.001", s);
    let owned = [
        step("time_step_s = nan"),
        step("time_step_s = inf"),
        step("time_step_s = 5e-324"),
        step("time_step_s = 100.0"),
        paper.replace("internal_voltage_v = 200.0", "internal_voltage_v = 1e308"),
        paper.replace(
            "[cycle]",
            "[cycle]\nfile = \"/dev/zero\"\n[not_read_by_the_harness]",
        ),
    ];
    let mut texts: Vec<&str> = vec!["", "\u{feff}", "[cycle]\nfile = \"missing.csv\"", "=", "[["];
    texts.extend(owned.iter().map(String::as_str));
    let cases = text_cases("scenario_toml", &texts);
    run_cases(&cases, |d| harness::scenario_toml(d));
}

#[test]
fn set_overrides_regressions_and_edge_cases() {
    let cases = text_cases(
        "set_overrides",
        &[
            "",
            "=",
            "a..b=1",
            "body.mass_kg=nan",
            "body.mass_kg=inf\nbody.mass_kg=1500.0",
            "body=1\nbody.mass_kg=1",
            "battery.cells_series=-1\nbattery.cells_parallel=4294967296",
            "battery.ocv_v=[]\nbattery.ocv_soc=[]",
            "battery.rc_resistance_ohm=[1e300, 1e300]\nbattery.rc_capacitance_f=[1e300, 5e-324]",
            "battery.capacity_ah=5e-324",
            "aux.power_w=1e300",
            "motor.type=\"dc\"\nmotor.torque_constant_nm_per_a=1e-300\nmotor.armature_resistance_ohm=1e300\nmotor.armature_inductance_h=1e300",
            "simulation.time_step_s=0.01",
            "simulation.time_step_s=0.01\ncontroller.kp_per_v=1e300\nbattery.resistance_ohm=1e300",
            "cycle={file=\"/dev/zero\"}",
            "cycle.time_s=[0.0, 1e-300]\ncycle.speed_rad_s=[0.0, 1.0]\ncycle.torque_nm=[0.0, 1.0]",
        ],
    );
    run_cases(&cases, |d| harness::set_overrides(d));
}

fn bytes_cases(target: &str) -> Vec<(String, Vec<u8>)> {
    let mut cases = file_cases(target);
    cases.push(("empty input".into(), Vec::new()));
    cases.push(("all 0xff".into(), vec![0xff; 400]));
    cases.push(("all 0x08".into(), vec![0x08; 400]));
    cases
}

#[test]
fn whole_run_regressions() {
    run_cases(&bytes_cases("whole_run"), |d| harness::whole_run_bytes(d));
}

#[test]
fn whole_run_paper_regressions() {
    run_cases(&bytes_cases("whole_run_paper"), |d| {
        harness::whole_run_paper_bytes(d)
    });
}

/// A level trace: rest, a climb to `v` m/s, a cruise and a stop, in steps of `h` s.
fn trace(v: f64, h: f64) -> SpeedCycleInput {
    let speeds = [0.0, 0.5 * v, v, v, 0.25 * v, 0.0];
    SpeedCycleInput {
        time_s: (0..speeds.len()).map(|i| i as f64 * h).collect(),
        speed_mps: speeds.to_vec(),
        grade: Vec::new(),
    }
}

#[test]
fn whole_run_edge_cases() {
    let mut cases: Vec<(String, WholeRunInput)> = Vec::new();
    let mut add = |name: &str, f: &dyn Fn(&mut WholeRunInput)| {
        let mut input = WholeRunInput {
            cycle: trace(30.0, 2.0),
            ..WholeRunInput::default()
        };
        f(&mut input);
        cases.push((name.to_string(), input));
    };
    add("the shipped vehicle", &|_| {});
    add("a tiny mass", &|i| i.vehicle.scalars.mass_kg = Some(5e-324));
    add("a huge mass", &|i| i.vehicle.scalars.mass_kg = Some(1e300));
    add("a huge rolling force", &|i| {
        i.vehicle.scalars.a_n = Some(1e300)
    });
    add("a tiny wheel", &|i| {
        i.vehicle.scalars.wheel_radius_m = Some(1e-300)
    });
    add("a huge gear ratio", &|i| {
        i.vehicle.scalars.gear_ratio = Some(1e300)
    });
    add("a tiny capacity", &|i| {
        i.vehicle.scalars.capacity_ah = Some(5e-324)
    });
    add("huge auxiliaries", &|i| {
        i.vehicle.scalars.aux_power_w = Some(1e300)
    });
    add("a huge resistance", &|i| {
        i.vehicle.scalars.resistance_ohm = Some(1e300)
    });
    add("huge RC pairs", &|i| {
        i.vehicle.rc = Some(vec![(1e300, 1e300); 2])
    });
    add("a tiny RC pair", &|i| {
        i.vehicle.rc = Some(vec![(5e-324, 5e-324)])
    });
    add("an extreme DC motor", &|i| {
        i.vehicle.dc_motor = Some([1e-300, 1e300, 1e300])
    });
    add("a flat OCV of 1e300 V", &|i| {
        i.vehicle.ocv_v = Some(vec![1e300; 12])
    });
    add("steps of 1e-300 s", &|i| i.cycle = trace(30.0, 1e-300));
    add("steps of 1e300 s", &|i| i.cycle = trace(30.0, 1e300));
    add("a speed of 1e300 m/s", &|i| i.cycle = trace(1e300, 1.0));
    add("a steep climb", &|i| {
        i.cycle.grade = vec![1.0; 6];
    });
    run_cases(&cases, harness::whole_run);
}

#[test]
fn whole_run_paper_edge_cases() {
    let cycle = TorqueCycleInput {
        time_s: vec![0.0, 0.2, 5.0, 9.0, 10.0],
        speed_rad_s: vec![0.0, 150.0, 300.0, 300.0, 150.0],
        torque_nm: vec![0.0, 230.0, 100.0, -275.0, 0.0],
    };
    let base = PaperRunInput {
        params: PaperScalars::default(),
        cycle,
        time_step_s: 1e-3,
    };
    let mut cases: Vec<(String, PaperRunInput)> = Vec::new();
    let mut add = |name: &str, f: &dyn Fn(&mut PaperRunInput)| {
        let mut input = base.clone();
        f(&mut input);
        cases.push((name.to_string(), input));
    };
    add("the paper's parameters", &|_| {});
    add("a step that does not divide the span", &|i| {
        i.time_step_s = 0.3
    });
    add("a NaN step", &|i| i.time_step_s = f64::NAN);
    add("a zero step", &|i| i.time_step_s = 0.0);
    add("a huge proportional gain", &|i| {
        i.params.kp_per_v = Some(1e300)
    });
    add("a huge integral gain", &|i| {
        i.params.ki_per_v_s = Some(1e300)
    });
    add("a huge minimum gain", &|i| i.params.gain_min = Some(1e300));
    add("a tiny minimum gain", &|i| i.params.gain_min = Some(5e-324));
    add("a huge battery resistance", &|i| {
        i.params.resistance_ohm = Some(1e300)
    });
    add("a huge inductance", &|i| {
        i.params.armature_inductance_h = Some(1e300)
    });
    add("a tiny torque constant", &|i| {
        i.params.torque_constant_nm_per_a = Some(5e-324)
    });
    add("a speed of 1e300 rad/s", &|i| {
        i.cycle.speed_rad_s = vec![0.0, 1e300, 1e300, 1e300, 0.0]
    });
    add("a torque of 1e300 N·m", &|i| {
        i.cycle.torque_nm = vec![0.0, 1e300, -1e300, 1e300, 0.0]
    });
    add("a step of 1e-300 s in the cycle", &|i| {
        i.cycle.time_s = vec![0.0, 1e-300, 5.0, 9.0, 10.0];
        i.time_step_s = 1.0;
    });
    run_cases(&cases, harness::whole_run_paper);
}

#[test]
fn the_decoders_are_deterministic_and_an_empty_input_keeps_the_files() {
    let empty = WholeRunInput::from_bytes(&[]);
    assert!(empty.vehicle.overrides().is_empty());
    assert_eq!(empty.cycle.time_s, vec![0.0, 1.0]);
    assert!(PaperRunInput::from_bytes(&[]).params.overrides().is_empty());
    let data: Vec<u8> = (0..=255u8).cycle().take(2000).collect();
    assert_eq!(
        WholeRunInput::from_bytes(&data),
        WholeRunInput::from_bytes(&data)
    );
    assert_eq!(harness::toml_f64(f64::NAN), "nan");
    assert_eq!(harness::toml_f64(f64::NEG_INFINITY), "-inf");
    assert_eq!(harness::toml_f64(1e300), "1e300");
    assert_eq!(
        harness::override_lines(b"a=1\r\nb=2"),
        vec!["a=1".to_string(), "b=2".to_string()]
    );
}

/// What the fixes for the fuzzers' findings answer: errors that name the place at fault.
#[test]
fn the_findings_are_refused_naming_the_place_at_fault() {
    use evsim::cycle::{SpeedCycle, TorqueCycle};
    use evsim::Error;

    let e = SpeedCycle::from_csv_bytes("c", "c.csv", b"time_s,speed_mps\n0,0\n5e-324,100\n")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("line 3, column `speed_mps`") && e.contains("acceleration"),
        "{e}"
    );
    let e = SpeedCycle::new(
        "c",
        "code",
        0,
        vec![-1e308, 1e308],
        vec![0.0; 2],
        Vec::new(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("time_s") && e.contains("point 2"), "{e}");
    let e = SpeedCycle::new("c", "code", 0, vec![0.0, 1.0], vec![0.0, 1e308], Vec::new())
        .unwrap_err()
        .to_string();
    assert!(e.contains("point 2") && e.contains("km/h"), "{e}");
    let e = TorqueCycle::new("t.csv", 2, vec![0.0, 1e-320], vec![0.0, 1e10], vec![0.0; 2])
        .unwrap_err()
        .to_string();
    assert!(e.contains("line 3, column `speed_rad_s`"), "{e}");

    let vehicle = |set: &[&str]| {
        let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        Vehicle::from_toml_str("m3", harness::MODEL_3, &set)
    };
    for (set, key) in [
        ("motor.peak_torque_nm=1.7e308", "motor.peak_torque_nm"),
        ("motor.peak_torque_nm=5e-324", "motor.peak_torque_nm"),
        ("motor.max_speed_rpm=1e308", "motor.max_speed_rpm"),
        (
            "motor.generic_map_power_kw=1e306",
            "motor.generic_map_power_kw",
        ),
        (
            "battery.capacity_ah=2.789136904505854e304",
            "battery.capacity_ah",
        ),
    ] {
        match vehicle(&[set]) {
            Err(Error::InvalidValue { key: k, .. }) => assert_eq!(k, key, "{set}"),
            other => panic!("{set}: expected an invalid value, got {other:?}"),
        }
    }

    let cycle = evsim::PreparedCycle::new(&harness::short_cycle());
    let options = evsim::RunSpec::backward();
    for (set, signal) in [
        ("charger.efficiency=1e-307", "consumption_wh_per_mi_wall"),
        ("aux.power_w=1.7976931348623157e308", "aux_unserved_wh"),
    ] {
        match evsim::run(&vehicle(&[set]).unwrap(), &cycle, &options) {
            Err(Error::NonFinite { signal: s, .. }) => assert_eq!(s, signal, "{set}"),
            other => panic!("{set}: expected a non-finite error, got {other:?}"),
        }
    }

    let mut model = evsim::Scenario::paper().unwrap().model;
    model.cycle = TorqueCycle::new(
        "t",
        0,
        vec![0.0, 1.0, 2.0],
        vec![0.0, 1e200, 0.0],
        vec![0.0, 1e200, 0.0],
    )
    .unwrap();
    model.time_step_s = 0.01;
    match evsim::run_paper(&model, evsim::RunOptions { save_interval: 0 }, "t") {
        Err(Error::NonFinite { .. }) => {}
        other => panic!("expected a non-finite error, got {other:?}"),
    }
}
