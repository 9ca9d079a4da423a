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
use evsim::scenario::{apply_override, PAPER_ORIGIN, PAPER_TOML};
use evsim::{PaperModel, PreparedCycle, RunOptions, Scenario, Vehicle, VehicleRunOptions};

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
    let options = VehicleRunOptions { save_interval: 1 };
    match evsim::run_backward(vehicle, &prepared, options) {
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

/// Reads values from fuzz bytes; past the end every byte reads as 0, so any input decodes, and
/// an empty input decodes to "keep every value of the file".
#[derive(Debug, Clone)]
pub struct Bytes<'a> {
    data: &'a [u8],
    pos: usize,
}

/// Values a parameter may take besides those near its nominal value.
pub const SPECIAL: [f64; 20] = [
    0.0,
    -0.0,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::MIN_POSITIVE,
    5e-324,
    f64::MAX,
    -f64::MAX,
    1e-300,
    1e300,
    -1.0,
    1.0,
    1e-12,
    1e12,
    0.5,
    1e-6,
    1e6,
    1e20,
    -1e-9,
];

impl<'a> Bytes<'a> {
    /// A decoder over `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Self { data, pos: 0 }
    }

    /// The next byte (0 past the end).
    pub fn byte(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }

    /// The next two bytes, little-endian.
    pub fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.byte(), self.byte()])
    }

    /// The next eight bytes, little-endian.
    pub fn u64(&mut self) -> u64 {
        let mut b = [0u8; 8];
        for x in &mut b {
            *x = self.byte();
        }
        u64::from_le_bytes(b)
    }

    /// A parameter around `nominal`: `None` (keep the file's value) for half the tag values,
    /// else a special value, raw bits, a scaled or negated nominal, an integer or a power of ten.
    pub fn param(&mut self, nominal: f64) -> Option<f64> {
        let tag = self.byte();
        let octaves = |b: u8| (b as i8) as f64 / 4.0;
        Some(match tag % 16 {
            0..=7 => return None,
            8 => SPECIAL[self.byte() as usize % SPECIAL.len()],
            9 => f64::from_bits(self.u64()),
            10 | 11 => nominal * octaves(self.byte()).exp2(),
            12 => -nominal * octaves(self.byte()).exp2(),
            13 => nominal * (1.0 + (self.byte() as i8) as f64 / 256.0),
            14 => (self.u16() as i16) as f64,
            _ => 10f64.powf((self.byte() as i8) as f64 / 8.0),
        })
    }

    /// [`Bytes::param`], or `fallback` where it keeps the value.
    pub fn value(&mut self, nominal: f64, fallback: f64) -> f64 {
        self.param(nominal).unwrap_or(fallback)
    }

    /// A flag, true for one tag value in `one_in`.
    pub fn flag(&mut self, one_in: u8) -> bool {
        self.byte() % one_in.max(1) == one_in.max(1) - 1
    }

    /// A count from `lo` to `hi` inclusive.
    pub fn count(&mut self, lo: usize, hi: usize) -> usize {
        lo + self.byte() as usize % (hi - lo + 1)
    }
}

/// Formats a number as TOML spells it (`nan`, `inf`, `-inf`, else Rust's shortest round trip).
pub fn toml_f64(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v == f64::INFINITY {
        "inf".into()
    } else if v == f64::NEG_INFINITY {
        "-inf".into()
    } else {
        format!("{v:?}")
    }
}

fn toml_list(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|&v| toml_f64(v)).collect();
    format!("[{}]", items.join(", "))
}

/// The Model 3 file's open-circuit voltage curve, per cell.
const OCV_SOC: [f64; 12] = [0.0, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0];
const OCV_V: [f64; 12] = [
    3.00, 3.30, 3.42, 3.52, 3.60, 3.66, 3.72, 3.80, 3.88, 3.96, 4.06, 4.18,
];

macro_rules! scalar_params {
    ($(#[$doc:meta])* $name:ident { $($field:ident: $key:literal = $nominal:expr,)* }) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Default, PartialEq)]
        pub struct $name {
            $(#[doc = concat!("`", $key, "`; `None` keeps the file's value.")]
            pub $field: Option<f64>,)*
        }

        impl $name {
            /// Decodes every field in order.
            pub fn decode(b: &mut Bytes<'_>) -> Self {
                Self { $($field: b.param($nominal),)* }
            }

            /// `key=value` assignments for the fields that are set.
            pub fn overrides(&self) -> Vec<String> {
                let mut out = Vec::new();
                $(if let Some(v) = self.$field {
                    out.push(format!("{}={}", $key, toml_f64(v)));
                })*
                out
            }
        }
    };
}

scalar_params! {
    /// Scalar vehicle parameters, as `--set` overrides on the Model 3 file.
    VehicleScalars {
        mass_kg: "body.mass_kg" = 1927.8,
        rotating_inertia_kg_m2: "body.rotating_inertia_kg_m2" = 1.0,
        a_n: "road_load.a_n" = 155.6,
        b_n_per_mps: "road_load.b_n_per_mps" = 0.86,
        c_n_per_mps2: "road_load.c_n_per_mps2" = 0.33,
        gear_ratio: "driveline.gear_ratio" = 9.0,
        wheel_radius_m: "driveline.wheel_radius_m" = 0.334,
        driveline_efficiency: "driveline.efficiency" = 0.97,
        regen_efficiency: "driveline.regen_efficiency" = 0.97,
        peak_power_kw: "motor.peak_power_kw" = 300.0,
        peak_torque_nm: "motor.peak_torque_nm" = 510.0,
        max_speed_rpm: "motor.max_speed_rpm" = 18000.0,
        regen_peak_power_kw: "motor.regen_peak_power_kw" = 75.0,
        regen_peak_torque_nm: "motor.regen_peak_torque_nm" = 300.0,
        rotor_inertia_kg_m2: "motor.rotor_inertia_kg_m2" = 0.05,
        generic_map_power_kw: "motor.generic_map_power_kw" = 211.0,
        inverter_efficiency: "inverter.efficiency" = 0.975,
        capacity_ah: "battery.capacity_ah" = 4.8,
        soc_initial: "battery.soc_initial" = 0.95,
        soc_min: "battery.soc_min" = 0.03,
        soc_max: "battery.soc_max" = 0.97,
        resistance_ohm: "battery.resistance_ohm" = 0.02,
        max_discharge_current_a: "battery.max_discharge_current_a" = 1000.0,
        max_charge_current_a: "battery.max_charge_current_a" = 500.0,
        max_discharge_power_kw: "battery.max_discharge_power_kw" = 300.0,
        max_charge_power_kw: "battery.max_charge_power_kw" = 100.0,
        min_voltage_v: "battery.min_voltage_v" = 2.7,
        max_voltage_v: "battery.max_voltage_v" = 4.2,
        regen_max_fraction: "brakes.regen_max_fraction" = 1.0,
        regen_zero_speed_kmh: "brakes.regen_zero_speed_kmh" = 3.0,
        regen_full_speed_kmh: "brakes.regen_full_speed_kmh" = 12.0,
        aux_power_w: "aux.power_w" = 250.0,
        charger_efficiency: "charger.efficiency" = 0.9,
    }
}

scalar_params! {
    /// Paper-model parameters, as `--set` overrides on the paper scenario.
    PaperScalars {
        torque_constant_nm_per_a: "motor.torque_constant_nm_per_a" = 1.7,
        armature_resistance_ohm: "motor.armature_resistance_ohm" = 0.05,
        armature_inductance_h: "motor.armature_inductance_h" = 0.01,
        internal_voltage_v: "battery.internal_voltage_v" = 200.0,
        resistance_ohm: "battery.resistance_ohm" = 0.02,
        kp_per_v: "controller.kp_per_v" = 0.002,
        ki_per_v_s: "controller.ki_per_v_s" = 0.25,
        integrator_initial: "controller.integrator_initial" = 0.1,
        gain_min: "controller.gain_min" = 0.1,
    }
}

/// Vehicle parameters for `whole_run`: scalars plus the tables and switches of the file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct VehicleParams {
    /// Scalar values.
    pub scalars: VehicleScalars,
    /// Cells in series and in parallel (TOML integers; may be out of range).
    pub cells: Option<(i64, i64)>,
    /// Replaces `battery.ocv_soc`.
    pub ocv_soc: Option<Vec<f64>>,
    /// Replaces `battery.ocv_v`.
    pub ocv_v: Option<Vec<f64>>,
    /// Replaces the RC pairs: `(resistance Ω, capacitance F)` each.
    pub rc: Option<Vec<(f64, f64)>>,
    /// Makes the motor `type = "dc"` with torque constant, armature resistance and inductance.
    pub dc_motor: Option<[f64; 3]>,
}

impl VehicleParams {
    /// Decodes the parameters.
    pub fn decode(b: &mut Bytes<'_>) -> Self {
        let scalars = VehicleScalars::decode(b);
        let cells = b.flag(8).then(|| {
            let (s, p) = (b.u16() as i16, b.u16() as i16);
            (i64::from(s), i64::from(p))
        });
        let ocv_soc = b
            .flag(8)
            .then(|| OCV_SOC.iter().map(|&x| b.value(x.max(0.05), x)).collect());
        let ocv_v = b
            .flag(4)
            .then(|| OCV_V.iter().map(|&v| b.value(v, v)).collect());
        let rc = b.flag(4).then(|| {
            (0..b.count(0, 3))
                .map(|_| (b.value(0.01, 0.01), b.value(3000.0, 3000.0)))
                .collect()
        });
        let dc_motor = b
            .flag(6)
            .then(|| [b.value(0.5, 0.5), b.value(0.01, 0.01), b.value(1e-4, 1e-4)]);
        Self {
            scalars,
            cells,
            ocv_soc,
            ocv_v,
            rc,
            dc_motor,
        }
    }

    /// The `--set` assignments these parameters make on the Model 3 file.
    pub fn overrides(&self) -> Vec<String> {
        let mut out = self.scalars.overrides();
        if let Some((s, p)) = self.cells {
            out.push(format!("battery.cells_series={s}"));
            out.push(format!("battery.cells_parallel={p}"));
        }
        if let Some(x) = &self.ocv_soc {
            out.push(format!("battery.ocv_soc={}", toml_list(x)));
        }
        if let Some(v) = &self.ocv_v {
            out.push(format!("battery.ocv_v={}", toml_list(v)));
        }
        if let Some(rc) = &self.rc {
            let (r, c): (Vec<f64>, Vec<f64>) = rc.iter().copied().unzip();
            out.push(format!("battery.rc_resistance_ohm={}", toml_list(&r)));
            out.push(format!("battery.rc_capacitance_f={}", toml_list(&c)));
        }
        if let Some([k, r, l]) = self.dc_motor {
            out.push("motor.type=\"dc\"".into());
            out.push(format!("motor.torque_constant_nm_per_a={}", toml_f64(k)));
            out.push(format!("motor.armature_resistance_ohm={}", toml_f64(r)));
            out.push(format!("motor.armature_inductance_h={}", toml_f64(l)));
        }
        out
    }
}

/// The columns of a fuzzed speed cycle, given to `SpeedCycle::new` as they are.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SpeedCycleInput {
    /// Times, s.
    pub time_s: Vec<f64>,
    /// Speeds, m/s.
    pub speed_mps: Vec<f64>,
    /// Grades (rise over run); empty for a level road.
    pub grade: Vec<f64>,
}

impl SpeedCycleInput {
    /// Decodes 2 to 60 points: a start time, then a time step, a speed and (with a grade) a
    /// grade per point.
    pub fn decode(b: &mut Bytes<'_>) -> Self {
        let n = b.count(2, 60);
        let graded = b.flag(3);
        let mut t = b.value(1.0, 0.0);
        let mut out = Self::default();
        for i in 0..n {
            if i > 0 {
                t += b.value(1.0, 1.0);
            }
            out.time_s.push(t);
            let fallback = f64::from(b.byte()) * 0.2;
            out.speed_mps.push(b.value(15.0, fallback));
            if graded {
                let fallback = f64::from(b.byte() as i8) / 1000.0;
                out.grade.push(b.value(0.05, fallback));
            }
        }
        out
    }

    /// The cycle, or the library's reason for refusing it.
    pub fn build(&self) -> evsim::Result<SpeedCycle> {
        SpeedCycle::new(
            "fuzz",
            "fuzz",
            0,
            self.time_s.clone(),
            self.speed_mps.clone(),
            self.grade.clone(),
        )
    }
}

/// The input of `whole_run`: a vehicle and a short speed cycle.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WholeRunInput {
    /// Overrides on the Model 3 file.
    pub vehicle: VehicleParams,
    /// The cycle.
    pub cycle: SpeedCycleInput,
}

impl WholeRunInput {
    /// Decodes an input from fuzz bytes (the format of `fuzz/regressions/whole_run/`).
    pub fn from_bytes(data: &[u8]) -> Self {
        let mut b = Bytes::new(data);
        let vehicle = VehicleParams::decode(&mut b);
        let cycle = SpeedCycleInput::decode(&mut b);
        Self { vehicle, cycle }
    }
}

/// `whole_run`: when both the vehicle and the cycle build, the run gives a result whose every
/// number (summary and history) is finite, or an error.
pub fn whole_run(input: &WholeRunInput) {
    let overrides = input.vehicle.overrides();
    let vehicle = match Vehicle::from_toml_str(MODEL_3_ORIGIN, MODEL_3, &overrides) {
        Ok(v) => v,
        Err(e) => return check_error("vehicle", &e),
    };
    let cycle = match input.cycle.build() {
        Ok(c) => c,
        Err(e) => return check_error("speed cycle", &e),
    };
    let bad = non_finite_fields(serde_json::to_value(cycle.stats()), &[]);
    assert!(bad.is_empty(), "speed cycle: non-finite statistics {bad:?}");
    check_vehicle_run(&format!("run with {overrides:?}"), &vehicle, &cycle);
}

/// [`whole_run`] on fuzz bytes.
pub fn whole_run_bytes(data: &[u8]) {
    whole_run(&WholeRunInput::from_bytes(data));
}

/// The columns of a fuzzed torque cycle, given to `TorqueCycle::new` as they are.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TorqueCycleInput {
    /// Times, s.
    pub time_s: Vec<f64>,
    /// Motor speeds, rad/s.
    pub speed_rad_s: Vec<f64>,
    /// Motor torques, N·m.
    pub torque_nm: Vec<f64>,
}

impl TorqueCycleInput {
    /// Decodes 2 to 60 points: a start time, then a time step, a speed and a torque per point.
    pub fn decode(b: &mut Bytes<'_>) -> Self {
        let n = b.count(2, 60);
        let mut t = b.value(1.0, 0.0);
        let mut out = Self::default();
        for i in 0..n {
            if i > 0 {
                t += b.value(1.0, 1.0);
            }
            out.time_s.push(t);
            let fallback = f64::from(b.byte()) * 1.5;
            out.speed_rad_s.push(b.value(150.0, fallback));
            let fallback = f64::from(b.byte() as i8) * 3.0;
            out.torque_nm.push(b.value(200.0, fallback));
        }
        out
    }

    /// The cycle, or the library's reason for refusing it.
    pub fn build(&self) -> evsim::Result<TorqueCycle> {
        TorqueCycle::new(
            "fuzz",
            0,
            self.time_s.clone(),
            self.speed_rad_s.clone(),
            self.torque_nm.clone(),
        )
    }
}

/// The input of `whole_run_paper`: paper-model parameters, a short torque cycle and a step.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PaperRunInput {
    /// Overrides on the paper scenario.
    pub params: PaperScalars,
    /// The cycle.
    pub cycle: TorqueCycleInput,
    /// The fixed step, s.
    pub time_step_s: f64,
}

impl PaperRunInput {
    /// Decodes an input from fuzz bytes (the format of `fuzz/regressions/whole_run_paper/`).
    /// Three times in four the step divides the cycle's span into 1 to 20,000 steps.
    pub fn from_bytes(data: &[u8]) -> Self {
        let mut b = Bytes::new(data);
        let params = PaperScalars::decode(&mut b);
        let cycle = TorqueCycleInput::decode(&mut b);
        let span = match (cycle.time_s.first(), cycle.time_s.last()) {
            (Some(a), Some(z)) => z - a,
            _ => 1.0,
        };
        let time_step_s = if b.byte() & 3 != 0 {
            span / f64::from(1 + b.u16() % 20_000)
        } else {
            b.value(1e-3, 1e-3)
        };
        Self {
            params,
            cycle,
            time_step_s,
        }
    }
}

/// `whole_run_paper`: when the scenario (with overrides) and the cycle build, the run of at most
/// [`MAX_PAPER_STEPS`] steps gives a result whose every number is finite (bar the two optional
/// times), or an error.
pub fn whole_run_paper(input: &PaperRunInput) {
    let overrides = input.params.overrides();
    let scenario = match Scenario::from_toml_str(PAPER_ORIGIN, PAPER_TOML, None, &overrides) {
        Ok(s) => s,
        Err(e) => return check_error("paper scenario", &e),
    };
    let cycle = match input.cycle.build() {
        Ok(c) => c,
        Err(e) => return check_error("torque cycle", &e),
    };
    let model = PaperModel {
        cycle,
        time_step_s: input.time_step_s,
        ..scenario.model
    };
    check_paper_run(&format!("paper run with {overrides:?}"), &model);
}

/// [`whole_run_paper`] on fuzz bytes.
pub fn whole_run_paper_bytes(data: &[u8]) {
    whole_run_paper(&PaperRunInput::from_bytes(data));
}
