//! `evsim run --vehicle`, `evsim cycles` and `evsim label` end to end.

mod common;

use common::{stderr, summary, Sandbox};

const MODEL3: &str = include_str!("../../../vehicles/tesla-model-3-lr-awd-2022.toml");
const MODEL3_PATH: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../vehicles/tesla-model-3-lr-awd-2022.toml"
);

#[test]
fn a_vehicle_run_writes_its_outputs() {
    let sb = Sandbox::new();
    let o = sb.evsim(&[
        "run",
        "--vehicle",
        MODEL3_PATH,
        "--cycle",
        "hwfet",
        "--out",
        "hw",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&sb.path("hw"));
    for key in [
        "distance_km",
        "duration_s",
        "consumption_wh_per_km",
        "consumption_wh_per_mi_wall",
        "wheel_energy_positive_wh",
        "wheel_energy_negative_wh",
        "regen_energy_wh",
        "friction_brake_energy_wh",
        "soc_initial",
        "soc_final",
        "range_km",
        "trace_miss_max_kmh",
    ] {
        assert!(s[key].is_number(), "summary.json lacks {key}");
    }
    for key in [
        "aero_wh",
        "rolling_wh",
        "grade_wh",
        "kinetic_wh",
        "driveline_wh",
        "motor_wh",
        "inverter_wh",
        "battery_resistive_wh",
        "aux_wh",
        "friction_brake_wh",
        "battery_out_wh",
        "battery_in_wh",
        "closure_relative_error",
    ] {
        assert!(s["ledger"][key].is_number(), "ledger lacks {key}");
    }
    // HWFET is 765 s at 1 Hz: 766 rows and a header.
    let csv = std::fs::read_to_string(sb.path("hw/timeseries.csv")).unwrap();
    assert_eq!(csv.lines().count(), 767);
    assert!(csv.starts_with("time_s,target_speed_kmh,speed_kmh,"));
    for name in ["speed", "power", "battery"] {
        assert!(sb.path(&format!("hw/{name}.png")).exists(), "{name}.png");
    }
    let table = String::from_utf8(o.stdout).unwrap();
    assert!(
        table.contains("Wh/km") && table.contains("ledger closure"),
        "{table}"
    );
}

#[test]
fn a_cycle_file_and_set_overrides_work() {
    let sb = Sandbox::new();
    sb.write(
        "c.csv",
        "time_s,speed_kmh,grade_pct\n0,0,0\n10,36,2\n20,36,2\n30,0,0\n",
    );
    let o = sb.evsim(&[
        "run",
        "--vehicle",
        MODEL3_PATH,
        "--cycle",
        "c.csv",
        "--set",
        "body.mass_kg=2500",
        "-q",
        "--no-plots",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The vehicle's and cycle's own folder.
    let s = summary(&sb.path("out/tesla-model-3-lr-awd-2022-c"));
    // 0→10 m/s in 10 s, 10 s at 10 m/s, 10→0 in 10 s: 200 m.
    assert!((s["distance_km"].as_f64().unwrap() - 0.2).abs() < 1e-12);
}

#[test]
fn cycles_lists_and_shows() {
    let sb = Sandbox::new();
    let o = sb.evsim(&["cycles"]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    for name in [
        "udds",
        "hwfet",
        "us06",
        "ftp75",
        "nedc",
        "wltc3b",
        "wltc3a-extra-high",
    ] {
        assert!(
            text.lines().any(|l| l.starts_with(name)),
            "{name} missing:\n{text}"
        );
    }
    let udds = text.lines().find(|l| l.starts_with("udds ")).unwrap();
    assert!(
        udds.contains("1369") && udds.contains("11.990") && udds.contains("91.2"),
        "{udds}"
    );
    let o = sb.evsim(&["cycles", "show", "nedc", "--out", "c"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(sb.path("c/nedc.csv")).unwrap();
    assert_eq!(csv.lines().next().unwrap(), "time_s,speed_kmh,grade_pct");
    assert_eq!(csv.lines().count(), 1182);
    assert!(sb.path("c/nedc.png").exists() && sb.path("c/nedc.svg").exists());
    let o = sb.evsim(&["cycles", "show", "nosuch"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("udds"), "{}", stderr(&o));
}

#[test]
fn label_prints_and_writes_the_figures() {
    let sb = Sandbox::new();
    let o = sb.evsim(&["label", "--vehicle", MODEL3_PATH, "--out", "l"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let l: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(sb.path("l/label.json")).unwrap()).unwrap();
    let city = l["city"]["mpge_unadjusted"].as_f64().unwrap();
    let hwy = l["highway"]["mpge_unadjusted"].as_f64().unwrap();
    // The label is 0.7 × unadjusted, combined 55/45 harmonically.
    assert!((l["city"]["mpge_adjusted"].as_f64().unwrap() - 0.7 * city).abs() < 1e-9);
    let combined = 1.0 / (0.55 / (0.7 * city) + 0.45 / (0.7 * hwy));
    assert!((l["combined_mpge_adjusted"].as_f64().unwrap() - combined).abs() < 1e-9);
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains("MPGe") && text.contains("range"), "{text}");
}

/// Runs the Model 3 file with `from` replaced by `to`; expects exit 2 naming every fragment.
fn expect_bad(from: &str, to: &str, fragments: &[&str]) {
    let sb = Sandbox::new();
    let text = MODEL3.replacen(from, to, 1);
    assert_ne!(text, MODEL3, "`{from}` not in the vehicle file");
    sb.write("v.toml", &text);
    let o = sb.evsim(&["run", "--vehicle", "v.toml", "-q", "--no-plots"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{to}: {e}");
    for f in fragments {
        assert!(e.contains(f), "message for `{to}` lacks `{f}`:\n{e}");
    }
}

#[test]
fn bad_vehicle_files_name_the_key() {
    expect_bad(
        "mass_kg = 1927.8",
        "mass_lb = 4250",
        &["v.toml", "unknown field `mass_lb`", "mass_kg", "line"],
    );
    expect_bad(
        "gear_ratio = 9.0",
        "gear_ratoi = 9.0",
        &["unknown field `gear_ratoi`"],
    );
    expect_bad(
        "mass_kg = 1927.8",
        "mass_kg = -1927.8",
        &["body.mass_kg", "greater than 0"],
    );
    expect_bad(
        "gear_ratio = 9.0",
        "gear_ratio = 0",
        &["driveline.gear_ratio"],
    );
    expect_bad(
        "soc_initial = 0.95",
        "soc_initial = 95",
        &["battery.soc_initial", "fraction", "not a percentage"],
    );
    expect_bad(
        "soc_initial = 0.95",
        "soc_initial = -0.1",
        &["battery.soc_initial"],
    );
    expect_bad(
        "efficiency = 0.97\n",
        "efficiency = 97\n",
        &["driveline.efficiency", "not a percentage"],
    );
    expect_bad(
        "generic_map_power_kw = 211.0\ndrag_in_road_load = true",
        "efficiency_speed_rpm = []\nefficiency_torque_nm = []\nefficiency = []",
        &["motor.efficiency_speed_rpm", "empty"],
    );
    expect_bad("3.52, 3.60", "3.60, 3.52", &["battery.ocv_v", "falls"]);
    expect_bad(
        "ocv_soc = [0.0, 0.05, 0.1,",
        "ocv_soc = [0.0, 0.05, 0.05,",
        &["battery.ocv_soc", "not increasing"],
    );
    expect_bad(
        "type = \"map\"",
        "type = \"induction\"",
        &["motor.type", "\"map\" or \"dc\""],
    );
    expect_bad(
        "a_n = 155.60",
        "drag_coefficient = 0.23",
        &["road_load", "not both"],
    );
    expect_bad(
        "rc_capacitance_f = [3000.0]",
        "rc_capacitance_f = [3000.0, 1.0]",
        &["battery.rc_resistance_ohm", "RC pairs"],
    );
}

#[test]
fn bad_set_values_name_the_key() {
    let sb = Sandbox::new();
    for (set, fragment) in [
        ("body.mass_kg=-5", "body.mass_kg"),
        ("battery.soc_initial=1.5", "battery.soc_initial"),
        ("driveline.gear_ratio=abc", "driveline.gear_ratio"),
        ("motor.colour=red", "unknown field `colour`"),
    ] {
        let o = sb.evsim(&["run", "--vehicle", MODEL3_PATH, "--set", set, "-q"]);
        assert_eq!(o.status.code(), Some(2), "{set}");
        assert!(stderr(&o).contains(fragment), "{set}: {}", stderr(&o));
    }
}

#[test]
fn forward_runs_and_perf_write_their_reports() {
    let sb = Sandbox::new();
    let o = sb.evsim(&[
        "run",
        "--vehicle",
        MODEL3_PATH,
        "--cycle",
        "hwfet",
        "--mode",
        "forward",
        "--out",
        "fw",
        "--no-plots",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&sb.path("fw"));
    assert_eq!(s["mode"], "forward");
    assert_eq!(s["epa_tolerance"]["violations"], 0);
    assert!(
        s["trace_error_max_kmh"].as_f64().unwrap() < 3.2,
        "within 2 mph"
    );
    // 765 s at 0.1 s: 7,650 rows and t = 0, plus the header.
    let csv = std::fs::read_to_string(sb.path("fw/timeseries.csv")).unwrap();
    assert_eq!(csv.lines().count(), 7_652);
    assert!(String::from_utf8(o.stdout).unwrap().contains("EPA"));
    let o = sb.evsim(&["perf", "--vehicle", MODEL3_PATH, "--out", "p"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let p: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(sb.path("p/perf.json")).unwrap()).unwrap();
    assert!(p["zero_to_100_kmh_s"].as_f64().unwrap() > 3.0);
    assert!(sb.path("p/acceleration.png").exists());
    let table = String::from_utf8(o.stdout).unwrap();
    assert!(
        table.contains("0-100 km/h") && table.contains("top speed"),
        "{table}"
    );
}

#[test]
fn a_drive_scenario_runs_forward_with_the_dc_drive_train() {
    let sb = Sandbox::new();
    let scenario = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/paper-dc-hwfet-forward.toml"
    );
    let o = sb.evsim(&[
        "run",
        scenario,
        "--set",
        "simulation.save_interval=10",
        "--out",
        "dc",
        "--no-plots",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&sb.path("dc"));
    assert_eq!(s["mode"], "forward", "the scenario's mode");
    let d = &s["dc_drive"];
    assert_eq!(d["gain_controller"], true);
    // At rest the loop sees the pack's source voltage alone: 54 cells × 3.85 V.
    assert!((d["battery_error_initial_v"].as_f64().unwrap() + 207.9).abs() < 1e-9);
    // 7,650 steps of 0.1 s, every 10th (765 rows), t = 0, and the header.
    let csv = std::fs::read_to_string(sb.path("dc/dc_drive.csv")).unwrap();
    assert_eq!(csv.lines().count(), 767);
    assert!(csv.starts_with("time_s,armature_voltage_v,armature_current_a,"));
    assert!(String::from_utf8(o.stdout).unwrap().contains("gain loop"));
    // --mode overrides the scenario's.
    let o = sb.evsim(&[
        "run",
        scenario,
        "--mode",
        "backward",
        "--out",
        "b",
        "--no-plots",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(summary(&sb.path("b")).get("mode").is_none());
    // The paper scenario has no vehicle to drive forward.
    let o = sb.evsim(&["run", "--mode", "forward"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--mode"), "{}", stderr(&o));
}

#[test]
fn bench_takes_set_and_says_which_paths_the_steps_took() {
    let sb = Sandbox::new();
    let bench = |set: &[&str]| {
        let mut args = vec!["bench", "--vehicle", MODEL3_PATH, "--runs", "3"];
        for s in set {
            args.extend(["--set", s]);
        }
        sb.evsim(&args)
    };
    let json = |o: &std::process::Output| -> serde_json::Value {
        assert!(o.status.success(), "{}", stderr(o));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let plain = json(&bench(&[]));
    let heavy = json(&bench(&["body.mass_kg=2500"]));
    // A heavier car uses more: the override took.
    let per_km = |v: &serde_json::Value| v["consumption_wh_per_km"].as_f64().unwrap();
    assert!(per_km(&heavy) > per_km(&plain) * 1.05, "{plain} {heavy}");
    // Every one of UDDS's 1,369 steps on one path or another, nearly all along the trace.
    let p = &plain["paths"];
    let n = |k: &str| p[k].as_u64().unwrap();
    assert_eq!(n("step") + n("stretch") + n("block"), 1369, "{p}");
    // A mistyped key is a usage error naming it, as for `run`.
    let bad = bench(&["battery.capacity_kw=1"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr(&bad).contains("capacity_kw"), "{}", stderr(&bad));
}

#[test]
fn quiet_commands_print_nothing_and_still_write_their_files() {
    let sb = Sandbox::new();
    let runs: [(&[&str], &str); 3] = [
        (
            &["label", "--vehicle", MODEL3_PATH, "--out", "l", "-q"],
            "l/label.json",
        ),
        (
            &["perf", "--vehicle", MODEL3_PATH, "--out", "p", "--quiet"],
            "p/perf.json",
        ),
        (
            &["cycles", "show", "hwfet", "--out", "c", "-q"],
            "c/hwfet.csv",
        ),
    ];
    for (args, file) in runs {
        let o = sb.evsim(args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        assert!(
            o.stdout.is_empty() && o.stderr.is_empty(),
            "{args:?} printed"
        );
        assert!(sb.path(file).exists(), "{args:?}: no {file}");
    }
}

#[test]
fn an_implausible_value_warns_and_strict_refuses_it() {
    let sb = Sandbox::new();
    let run = |extra: &[&str]| {
        let mut args = vec![
            "run",
            "--vehicle",
            MODEL3_PATH,
            "--no-plots",
            "--set",
            "body.mass_kg=1.2",
        ];
        args.extend(extra);
        sb.evsim(&args)
    };
    let o = run(&[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("warning") && stderr(&o).contains("body.mass_kg = 1.2 kg"),
        "{}",
        stderr(&o)
    );
    let o = run(&["--strict"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("typical 300 to 40000 kg"),
        "{}",
        stderr(&o)
    );
    // Quiet still warns (the warning is about the input); the shipped file alone does not.
    assert!(stderr(&run(&["-q"])).contains("warning"));
    let o = sb.evsim(&["label", "--vehicle", MODEL3_PATH, "--strict"]);
    assert!(o.status.success() && o.stderr.is_empty(), "{}", stderr(&o));
}
