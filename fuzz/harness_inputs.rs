//! The structured inputs of the whole-run fuzz targets and the deterministic byte decoder that
//! builds them, so that a saved input means the same to libFuzzer and to the test suite.

#![allow(dead_code)]

use super::*;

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
