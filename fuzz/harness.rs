//! The fuzz targets' logic, shared by `fuzz/fuzz_targets/*.rs` (through libFuzzer) and by
//! `crates/evsim/tests/fuzz_regressions.rs` (over the files in `fuzz/regressions/`), so that a
//! regression file means the same thing in both.
//!
//! The invariant, for every target: every input gives a result or a typed [`evsim::Error`];
//! never a panic, never a non-finite number in a result. (Endless or enormous runs are caught by
//! libFuzzer's `-timeout` and `-rss_limit_mb`.) Each function panics when the invariant breaks.
//!
//! Only evsim and its own dependencies (`serde_json`, `toml`) are used here, so that the normal
//! test suite can include this file. Structured inputs are decoded from bytes by
//! [`Bytes`], a small deterministic decoder defined here; the fuzz crate exposes it to libFuzzer
//! as an `arbitrary::Arbitrary` implementation.
#![allow(dead_code)]

use std::path::{Component, Path};

use evsim::cycle::{SpeedCycle, TorqueCycle};
use evsim::files::path::apply_override;
use evsim::paper::scenario::{PAPER_ORIGIN, PAPER_TOML};
use evsim::{PaperModel, PreparedCycle, Record, RunOptions, RunSpec, Scenario, Vehicle};

/// The shipped Model 3 file, the base of the vehicle targets.
pub const MODEL_3: &str = include_str!("../vehicles/tesla-model-3-lr-awd-2022.toml");

/// Origin used in messages for the Model 3 file.
pub const MODEL_3_ORIGIN: &str = "vehicles/tesla-model-3-lr-awd-2022.toml";

/// The largest number of steps a fuzzed paper-model run may take (others are skipped).
pub const MAX_PAPER_STEPS: f64 = 20_000.0;

/// The most `key=value` lines `set_overrides` applies.
pub const MAX_OVERRIDES: usize = 32;

// ---------------------------------------------------------------------------------------------
// Checks

/// Panics unless a library error renders to a message (every variant must).
fn check_error(context: &str, e: &evsim::Error) {
    let message = e.to_string();
    assert!(
        !message.is_empty(),
        "{context}: an error with an empty message: {e:?}"
    );
}

/// Paths of every null (a NaN or an infinity, as serde_json writes them) in a JSON value.
fn nulls(value: &serde_json::Value, path: &str, out: &mut Vec<String>) {
    match value {
        serde_json::Value::Null => out.push(path.to_string()),
        serde_json::Value::Number(n) => {
            if !n.as_f64().is_some_and(f64::is_finite) {
                out.push(path.to_string())
            }
        }
        serde_json::Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                nulls(v, &format!("{path}[{i}]"), out);
            }
        }
        serde_json::Value::Object(map) => {
            for (k, v) in map {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                nulls(v, &p, out);
            }
        }
        serde_json::Value::Bool(_) | serde_json::Value::String(_) => {}
    }
}

/// The fields of a serialisable result that are not finite numbers, except `allowed_null`
/// (fields that are `Option`s and may legitimately be absent).
fn non_finite_fields(
    value: serde_json::Result<serde_json::Value>,
    allowed: &[&str],
) -> Vec<String> {
    let value = value.expect("a summary serialises to JSON");
    let mut out = Vec::new();
    nulls(&value, "", &mut out);
    out.retain(|p| !allowed.contains(&p.as_str()));
    out
}

/// Names of history columns holding a non-finite value, with the first offending row.
fn non_finite_columns<'a>(columns: impl IntoIterator<Item = (&'a str, &'a [f64])>) -> Vec<String> {
    columns
        .into_iter()
        .filter_map(|(name, values)| {
            values
                .iter()
                .position(|v| !v.is_finite())
                .map(|i| format!("{name}[{i}] = {}", values[i]))
        })
        .collect()
}

/// Runs a vehicle over a speed cycle and checks every number in the result.
pub fn check_vehicle_run(context: &str, vehicle: &Vehicle, cycle: &SpeedCycle) {
    let prepared = PreparedCycle::new(cycle);
    let spec = RunSpec::backward().recording(Record::every(1));
    match evsim::run(vehicle, &prepared, &spec) {
        Ok(run) => {
            let bad = non_finite_fields(serde_json::to_value(&run.summary), &[]);
            assert!(
                bad.is_empty(),
                "{context}: non-finite summary fields {bad:?}\nsummary: {:?}",
                run.summary
            );
            let history = run.history.expect("save_interval 1 records a history");
            let bad = non_finite_columns(history.columns());
            assert!(bad.is_empty(), "{context}: non-finite history {bad:?}");
        }
        Err(e) => check_error(context, &e),
    }
}

/// The paper summary's optional fields, null when the event never happens.
const PAPER_OPTIONAL: [&str; 2] = [
    "battery_error_settle_time_s",
    "battery_error_peak_after_start_time_s",
];

/// Runs the paper model (when its step count is small) and checks every number in the result.
pub fn check_paper_run(context: &str, model: &PaperModel) {
    let (span, step) = (model.cycle.duration_s(), model.time_step_s);
    if step.is_finite() && step > 0.0 && span / step > MAX_PAPER_STEPS {
        return;
    }
    match evsim::run_paper(model, RunOptions { save_interval: 1 }, "fuzz") {
        Ok(run) => {
            let s = &run.summary;
            let bad = non_finite_fields(serde_json::to_value(s), &PAPER_OPTIONAL);
            assert!(
                bad.is_empty(),
                "{context}: non-finite summary fields {bad:?}\nsummary: {s:?}"
            );
            for (name, v) in [
                (PAPER_OPTIONAL[0], s.battery_error_settle_time_s),
                (PAPER_OPTIONAL[1], s.battery_error_peak_after_start_time_s),
            ] {
                assert!(
                    v.into_iter().all(f64::is_finite),
                    "{context}: summary field {name} is {v:?}"
                );
            }
            let history = run.history.expect("save_interval 1 records a history");
            let bad = non_finite_columns(history.columns());
            assert!(bad.is_empty(), "{context}: non-finite history {bad:?}");
        }
        Err(e) => check_error(context, &e),
    }
}

/// True when a scenario table names a cycle file outside the working folder (an absolute path
/// or one with `..`): the targets never read such files (a fuzzer could name `/dev/zero`).
fn names_outside_file(table: &toml::Table) -> bool {
    let file = table
        .get("cycle")
        .and_then(|c| c.get("file"))
        .and_then(toml::Value::as_str);
    file.is_some_and(|f| {
        let p = Path::new(f);
        p.is_absolute() || p.components().any(|c| matches!(c, Component::ParentDir))
    })
}

// ---------------------------------------------------------------------------------------------
// Targets

/// `cycle_csv`: bytes as a torque-cycle CSV and as a speed-cycle CSV. On success the cycle
/// satisfies its documented invariants and the speed cycle's statistics are finite.
pub fn cycle_csv(data: &[u8]) {
    match TorqueCycle::from_csv_bytes("fuzz", data) {
        Ok(c) => {
            let t = c.time_s();
            assert!(c.len() >= 2, "a torque cycle with {} point(s)", c.len());
            assert!(
                t.iter()
                    .chain(c.speed_rad_s())
                    .chain(c.torque_nm())
                    .all(|v| v.is_finite()),
                "a torque cycle with a non-finite value"
            );
            assert!(
                t.windows(2).all(|w| w[1] > w[0]),
                "a torque cycle whose time does not increase"
            );
        }
        Err(e) => check_error("torque cycle", &e),
    }
    match SpeedCycle::from_csv_bytes("fuzz", "fuzz", data) {
        Ok(c) => {
            let stats = c.stats();
            let bad = non_finite_fields(serde_json::to_value(stats), &[]);
            assert!(
                bad.is_empty(),
                "speed cycle: non-finite statistics {bad:?}: {stats:?}"
            );
            let prepared = PreparedCycle::new(&c);
            assert!(
                prepared.distance_m.is_finite() && prepared.duration_s().is_finite(),
                "prepared cycle: distance {} m, duration {} s",
                prepared.distance_m,
                prepared.duration_s()
            );
        }
        Err(e) => check_error("speed cycle", &e),
    }
}

/// `scenario_toml`: bytes (when UTF-8) as a paper scenario and as a vehicle file.
pub fn scenario_toml(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let unbommed = text.strip_prefix('\u{feff}').unwrap_or(text);
    let outside = toml::from_str::<toml::Table>(unbommed).is_ok_and(|t| names_outside_file(&t));
    if !outside {
        if let Err(e) = Scenario::from_toml_str("fuzz", text, None, &[]) {
            check_error("scenario", &e);
        }
    }
    if let Err(e) = Vehicle::from_toml_str("fuzz", text, &[]) {
        check_error("vehicle", &e);
    }
}

/// The `key=value` lines of a `set_overrides` input: one per line (`\n`, a trailing `\r` is
/// dropped), invalid UTF-8 replaced, at most [`MAX_OVERRIDES`].
pub fn override_lines(data: &[u8]) -> Vec<String> {
    String::from_utf8_lossy(data)
        .split('\n')
        .take(MAX_OVERRIDES)
        .map(|l| l.strip_suffix('\r').unwrap_or(l).to_string())
        .collect()
}

/// A short speed cycle with a climb and a descent, for runs of vehicles built from overrides.
pub fn short_cycle() -> SpeedCycle {
    SpeedCycle::new(
        "short",
        "fuzz",
        0,
        vec![0.0, 5.0, 10.0, 20.0, 25.0, 30.0, 35.0],
        vec![0.0, 10.0, 30.0, 30.0, 12.0, 2.0, 0.0],
        vec![0.0, 0.0, 0.06, -0.08, 0.0, 0.0, 0.0],
    )
    .expect("a valid cycle")
}

/// `set_overrides`: `key=value` assignments (see [`override_lines`]) applied to the Model 3 file
/// and to the paper scenario. Loading must give a vehicle or scenario or an error; what loads is
/// also run (the vehicle over [`short_cycle`], the paper model when its steps are few) and its
/// results checked.
pub fn set_overrides(data: &[u8]) {
    set_overrides_list(&override_lines(data));
}

/// [`set_overrides`] on decoded assignments.
pub fn set_overrides_list(overrides: &[String]) {
    match Vehicle::from_toml_str(MODEL_3_ORIGIN, MODEL_3, overrides) {
        Ok(v) => check_vehicle_run("vehicle with overrides", &v, &short_cycle()),
        Err(e) => check_error("vehicle with overrides", &e),
    }
    let mut table: toml::Table = toml::from_str(PAPER_TOML).expect("the paper scenario parses");
    let applied = overrides
        .iter()
        .all(|a| apply_override(&mut table, a).is_ok());
    if applied && names_outside_file(&table) {
        return;
    }
    match Scenario::from_toml_str(PAPER_ORIGIN, PAPER_TOML, None, overrides) {
        Ok(s) => check_paper_run("paper scenario with overrides", &s.model),
        Err(e) => check_error("paper scenario with overrides", &e),
    }
}

// ---------------------------------------------------------------------------------------------
// Structured inputs and their decoder

// The byte decoder and the structured inputs of the whole-run targets, in their own file.
#[path = "harness_inputs.rs"]
mod inputs;
#[allow(unused_imports)] // the targets that do not decode structured inputs
pub use inputs::*;
