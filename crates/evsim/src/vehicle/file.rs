//! The vehicle file (TOML). Keys carry units; unknown keys are errors; every check names its key.

use std::path::Path;

use serde::Deserialize;

use super::{DcTraction, Driveline, Motor, RegenBlend, RoadLoad, Vehicle};
use crate::components::battery::RcPair;
use crate::components::map_motor::generic_map;
use crate::components::{DcMotor, MapMotor, Pack};
use crate::error::{require_non_negative, require_positive, Error, Result};
use crate::scenario::apply_override;
use crate::table::{Table1, Table2};

const RPM: f64 = std::f64::consts::PI / 30.0;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct VehicleFile {
    name: String,
    #[serde(default)]
    description: Option<String>,
    body: BodyFile,
    road_load: RoadLoadFile,
    driveline: DrivelineFile,
    motor: MotorFile,
    #[serde(default)]
    inverter: InverterFile,
    battery: BatteryFile,
    #[serde(default)]
    brakes: BrakesFile,
    #[serde(default)]
    aux: AuxFile,
    #[serde(default)]
    charger: ChargerFile,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BodyFile {
    mass_kg: f64,
    #[serde(default)]
    rotating_inertia_kg_m2: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RoadLoadFile {
    a_n: Option<f64>,
    b_n_per_mps: Option<f64>,
    c_n_per_mps2: Option<f64>,
    drag_coefficient: Option<f64>,
    frontal_area_m2: Option<f64>,
    rolling_resistance_coefficient: Option<f64>,
    air_density_kg_m3: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DrivelineFile {
    gear_ratio: f64,
    wheel_radius_m: f64,
    efficiency: f64,
    regen_efficiency: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MotorFile {
    #[serde(rename = "type")]
    kind: String,
    peak_power_kw: f64,
    peak_torque_nm: f64,
    max_speed_rpm: f64,
    regen_peak_power_kw: Option<f64>,
    regen_peak_torque_nm: Option<f64>,
    #[serde(default)]
    rotor_inertia_kg_m2: f64,
    generic_map_power_kw: Option<f64>,
    efficiency_speed_rpm: Option<Vec<f64>>,
    efficiency_torque_nm: Option<Vec<f64>>,
    efficiency: Option<Vec<Vec<f64>>>,
    torque_constant_nm_per_a: Option<f64>,
    armature_resistance_ohm: Option<f64>,
    armature_inductance_h: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct InverterFile {
    #[serde(default = "one")]
    efficiency: f64,
}

impl Default for InverterFile {
    fn default() -> Self {
        Self { efficiency: 1.0 }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BatteryFile {
    capacity_kwh: Option<f64>,
    capacity_ah: Option<f64>,
    soc_initial: f64,
    #[serde(default)]
    soc_min: f64,
    #[serde(default = "one")]
    soc_max: f64,
    ocv_soc: Vec<f64>,
    ocv_v: Vec<f64>,
    resistance_ohm: Option<f64>,
    resistance_soc: Option<Vec<f64>>,
    resistance_table_ohm: Option<Vec<f64>>,
    #[serde(default)]
    rc_resistance_ohm: Vec<f64>,
    #[serde(default)]
    rc_capacitance_f: Vec<f64>,
    cells_series: Option<u32>,
    cells_parallel: Option<u32>,
    max_discharge_current_a: Option<f64>,
    max_charge_current_a: Option<f64>,
    max_discharge_power_kw: Option<f64>,
    max_charge_power_kw: Option<f64>,
    min_voltage_v: Option<f64>,
    max_voltage_v: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BrakesFile {
    #[serde(default = "one")]
    regen_max_fraction: f64,
    #[serde(default = "default_zero_kmh")]
    regen_zero_speed_kmh: f64,
    #[serde(default = "default_full_kmh")]
    regen_full_speed_kmh: f64,
}

impl Default for BrakesFile {
    fn default() -> Self {
        Self {
            regen_max_fraction: 1.0,
            regen_zero_speed_kmh: default_zero_kmh(),
            regen_full_speed_kmh: default_full_kmh(),
        }
    }
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct AuxFile {
    #[serde(default)]
    power_w: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ChargerFile {
    #[serde(default = "one")]
    efficiency: f64,
}

impl Default for ChargerFile {
    fn default() -> Self {
        Self { efficiency: 1.0 }
    }
}

fn one() -> f64 {
    1.0
}
fn default_zero_kmh() -> f64 {
    3.0
}
fn default_full_kmh() -> f64 {
    12.0
}

fn fraction(origin: &str, key: &str, v: f64, allow_zero: bool) -> Result<()> {
    let ok = v.is_finite() && v <= 1.0 && if allow_zero { v >= 0.0 } else { v > 0.0 };
    if ok {
        Ok(())
    } else {
        let lo = if allow_zero { "0" } else { "more than 0" };
        let hint = if v > 1.0 && v <= 100.0 {
            " (a fraction, not a percentage)"
        } else {
            ""
        };
        Err(Error::invalid(
            origin,
            key,
            format!("found {v}, expected a fraction from {lo} to 1{hint}"),
        ))
    }
}

fn optional_positive(origin: &str, key: &str, v: Option<f64>) -> Result<f64> {
    match v {
        Some(v) => require_positive(origin, key, v).map(|_| v),
        None => Ok(f64::INFINITY),
    }
}

impl Vehicle {
    /// Loads a vehicle file, applying `key.path=value` overrides.
    pub fn from_file(path: &Path, overrides: &[String]) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_toml_str(&path.display().to_string(), &text, overrides)
    }

    /// Parses and validates a vehicle from TOML text.
    pub fn from_toml_str(origin: &str, text: &str, overrides: &[String]) -> Result<Self> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let toml_error = |origin: &str, e: toml::de::Error| Error::Toml {
            origin: origin.to_string(),
            message: e.to_string().trim_end().to_string(),
        };
        let file: VehicleFile = if overrides.is_empty() {
            toml::from_str(text).map_err(|e| toml_error(origin, e))?
        } else {
            let mut table: toml::Table = toml::from_str(text).map_err(|e| toml_error(origin, e))?;
            for a in overrides {
                apply_override(&mut table, a)?;
            }
            toml::Value::Table(table)
                .try_into()
                .map_err(|e| toml_error(&format!("{origin} (with --set)"), e))?
        };
        let origin = if overrides.is_empty() {
            origin.to_string()
        } else {
            format!("{origin} (with --set)")
        };
        file.build(&origin)
    }
}

impl VehicleFile {
    fn build(self, o: &str) -> Result<Vehicle> {
        let _ = &self.description;
        require_positive(o, "body.mass_kg", self.body.mass_kg)?;
        require_non_negative(
            o,
            "body.rotating_inertia_kg_m2",
            self.body.rotating_inertia_kg_m2,
        )?;
        let d = &self.driveline;
        require_positive(o, "driveline.gear_ratio", d.gear_ratio)?;
        require_positive(o, "driveline.wheel_radius_m", d.wheel_radius_m)?;
        fraction(o, "driveline.efficiency", d.efficiency, false)?;
        let regen_eff = d.regen_efficiency.unwrap_or(d.efficiency);
        fraction(o, "driveline.regen_efficiency", regen_eff, false)?;
        let driveline = Driveline {
            gear_ratio: d.gear_ratio,
            wheel_radius_m: d.wheel_radius_m,
            efficiency: d.efficiency,
            regen_efficiency: regen_eff,
        };
        let road_load = self.road_load.build(o)?;
        let (motor, rotor) = self.motor.build(o)?;
        let r = d.wheel_radius_m;
        let inertial_mass_kg = self.body.mass_kg
            + (self.body.rotating_inertia_kg_m2 + rotor * d.gear_ratio * d.gear_ratio) / (r * r);
        fraction(o, "inverter.efficiency", self.inverter.efficiency, false)?;
        let (battery, soc_initial) = self.battery.build(o)?;
        let b = &self.brakes;
        fraction(o, "brakes.regen_max_fraction", b.regen_max_fraction, true)?;
        require_non_negative(o, "brakes.regen_zero_speed_kmh", b.regen_zero_speed_kmh)?;
        if !(b.regen_full_speed_kmh.is_finite() && b.regen_full_speed_kmh > b.regen_zero_speed_kmh)
        {
            return Err(Error::invalid(
                o,
                "brakes.regen_full_speed_kmh",
                format!(
                    "found {}, expected a speed above brakes.regen_zero_speed_kmh ({})",
                    b.regen_full_speed_kmh, b.regen_zero_speed_kmh
                ),
            ));
        }
        let regen = RegenBlend {
            max_fraction: b.regen_max_fraction,
            zero_speed_mps: b.regen_zero_speed_kmh / 3.6,
            full_speed_mps: b.regen_full_speed_kmh / 3.6,
        };
        require_non_negative(o, "aux.power_w", self.aux.power_w)?;
        fraction(o, "charger.efficiency", self.charger.efficiency, false)?;
        Ok(Vehicle {
            name: self.name,
            mass_kg: self.body.mass_kg,
            inertial_mass_kg,
            road_load,
            driveline,
            motor,
            inverter_efficiency: self.inverter.efficiency,
            battery,
            soc_initial,
            regen,
            aux_power_w: self.aux.power_w,
            charger_efficiency: self.charger.efficiency,
        })
    }
}

impl RoadLoadFile {
    fn build(&self, o: &str) -> Result<RoadLoad> {
        let coast = [self.a_n, self.b_n_per_mps, self.c_n_per_mps2];
        let phys = [
            self.drag_coefficient,
            self.frontal_area_m2,
            self.rolling_resistance_coefficient,
        ];
        let any_coast = coast.iter().any(Option::is_some);
        let any_phys = phys.iter().any(Option::is_some) || self.air_density_kg_m3.is_some();
        match (any_coast, any_phys) {
            (true, false) => {
                let names = ["road_load.a_n", "road_load.b_n_per_mps", "road_load.c_n_per_mps2"];
                let mut v = [0.0; 3];
                for (k, (x, name)) in coast.iter().zip(names).enumerate() {
                    let x = x.ok_or_else(|| Error::invalid(o, name, "missing: coastdown road load needs a_n, b_n_per_mps and c_n_per_mps2"))?;
                    require_non_negative(o, name, x)?;
                    v[k] = x;
                }
                Ok(RoadLoad::Coastdown { a_n: v[0], b_n_per_mps: v[1], c_n_per_mps2: v[2] })
            }
            (false, true) => {
                let names = ["road_load.drag_coefficient", "road_load.frontal_area_m2", "road_load.rolling_resistance_coefficient"];
                let mut v = [0.0; 3];
                for (k, (x, name)) in phys.iter().zip(names).enumerate() {
                    let x = x.ok_or_else(|| Error::invalid(o, name, "missing: physical road load needs drag_coefficient, frontal_area_m2 and rolling_resistance_coefficient"))?;
                    require_non_negative(o, name, x)?;
                    v[k] = x;
                }
                let rho = self.air_density_kg_m3.unwrap_or(1.2);
                require_positive(o, "road_load.air_density_kg_m3", rho)?;
                Ok(RoadLoad::Physical { drag_area_m2: v[0] * v[1], rolling_resistance_coefficient: v[2], air_density_kg_m3: rho })
            }
            (true, true) => Err(Error::invalid(o, "road_load", "give either coastdown coefficients (a_n, b_n_per_mps, c_n_per_mps2) or physical ones (drag_coefficient, frontal_area_m2, rolling_resistance_coefficient), not both")),
            (false, false) => Err(Error::invalid(o, "road_load", "is empty: give a_n, b_n_per_mps, c_n_per_mps2 or drag_coefficient, frontal_area_m2, rolling_resistance_coefficient")),
        }
    }
}

impl MotorFile {
    fn build(&self, o: &str) -> Result<(Motor, f64)> {
        require_positive(o, "motor.peak_power_kw", self.peak_power_kw)?;
        require_positive(o, "motor.peak_torque_nm", self.peak_torque_nm)?;
        require_positive(o, "motor.max_speed_rpm", self.max_speed_rpm)?;
        require_non_negative(o, "motor.rotor_inertia_kg_m2", self.rotor_inertia_kg_m2)?;
        let (p, t, w) = (
            self.peak_power_kw * 1e3,
            self.peak_torque_nm,
            self.max_speed_rpm * RPM,
        );
        let motor = match self.kind.as_str() {
            "map" => {
                for (key, present) in [
                    (
                        "motor.torque_constant_nm_per_a",
                        self.torque_constant_nm_per_a.is_some(),
                    ),
                    (
                        "motor.armature_resistance_ohm",
                        self.armature_resistance_ohm.is_some(),
                    ),
                    (
                        "motor.armature_inductance_h",
                        self.armature_inductance_h.is_some(),
                    ),
                ] {
                    if present {
                        return Err(Error::invalid(
                            o,
                            key,
                            "belongs to type = \"dc\"; this motor is type = \"map\"",
                        ));
                    }
                }
                let rp = self.regen_peak_power_kw.map_or(Ok(p), |v| {
                    require_positive(o, "motor.regen_peak_power_kw", v).map(|_| v * 1e3)
                })?;
                let rt = self.regen_peak_torque_nm.map_or(Ok(t), |v| {
                    require_positive(o, "motor.regen_peak_torque_nm", v).map(|_| v)
                })?;
                let efficiency = match (&self.efficiency_speed_rpm, &self.efficiency_torque_nm, &self.efficiency) {
                    (None, None, None) => {
                        let loss_power = match self.generic_map_power_kw {
                            Some(v) => require_positive(o, "motor.generic_map_power_kw", v).map(|_| v * 1e3)?,
                            None => p,
                        };
                        generic_map(loss_power, t, w)
                    }
                    (Some(s), Some(q), Some(rows)) => {
                        if self.generic_map_power_kw.is_some() {
                            return Err(Error::invalid(o, "motor.generic_map_power_kw", "applies to the generic map only; this motor gives its own efficiency map"));
                        }
                        let table = Table2::new(o, ["motor.efficiency_speed_rpm", "motor.efficiency_torque_nm", "motor.efficiency"], s.iter().map(|v| v * RPM).collect(), q.clone(), rows)?;
                        let (lo, hi) = table.range();
                        if !(lo > 0.0 && hi <= 1.0) {
                            return Err(Error::invalid(o, "motor.efficiency", format!("holds values from {lo} to {hi}; expected fractions above 0 and at most 1")));
                        }
                        if q.iter().any(|&v| v < 0.0) {
                            return Err(Error::invalid(o, "motor.efficiency_torque_nm", "holds a negative torque; the map is over |torque| and serves both directions"));
                        }
                        table
                    }
                    _ => return Err(Error::invalid(o, "motor.efficiency", "a map needs all three of efficiency_speed_rpm, efficiency_torque_nm and efficiency (rows per speed)")),
                };
                Motor::Map(MapMotor {
                    peak_power_w: p,
                    peak_torque_nm: t,
                    regen_power_w: rp,
                    regen_torque_nm: rt,
                    max_speed_rad_s: w,
                    efficiency,
                })
            }
            "dc" => {
                let get = |key: &str, v: Option<f64>| {
                    v.ok_or_else(|| Error::invalid(o, key, "missing: type = \"dc\" needs torque_constant_nm_per_a, armature_resistance_ohm and armature_inductance_h"))
                };
                let machine = DcMotor {
                    torque_constant_nm_per_a: get(
                        "motor.torque_constant_nm_per_a",
                        self.torque_constant_nm_per_a,
                    )?,
                    armature_resistance_ohm: get(
                        "motor.armature_resistance_ohm",
                        self.armature_resistance_ohm,
                    )?,
                    armature_inductance_h: get(
                        "motor.armature_inductance_h",
                        self.armature_inductance_h,
                    )?,
                };
                machine.validate(o, "motor")?;
                Motor::Dc(DcTraction {
                    machine,
                    peak_power_w: p,
                    peak_torque_nm: t,
                    max_speed_rad_s: w,
                })
            }
            other => {
                return Err(Error::invalid(
                    o,
                    "motor.type",
                    format!("found \"{other}\", expected \"map\" or \"dc\""),
                ))
            }
        };
        Ok((motor, self.rotor_inertia_kg_m2))
    }
}

impl BatteryFile {
    fn build(&self, o: &str) -> Result<(Pack, f64)> {
        let (ns, np) = match (self.cells_series, self.cells_parallel) {
            (None, None) => (1.0, 1.0),
            (Some(s), Some(p)) if s > 0 && p > 0 => (f64::from(s), f64::from(p)),
            (Some(_), Some(_)) => return Err(Error::invalid(o, "battery.cells_series", "cells_series and cells_parallel must be at least 1")),
            _ => return Err(Error::invalid(o, "battery.cells_series", "give both cells_series and cells_parallel (then OCV, resistance and capacity_ah are per cell), or neither")),
        };
        let ocv_v: Vec<f64> = self.ocv_v.iter().map(|v| v * ns).collect();
        let ocv = Table1::new(
            o,
            "battery.ocv_soc",
            "battery.ocv_v",
            self.ocv_soc.clone(),
            ocv_v,
        )?;
        if ocv.x()[0] < 0.0 || ocv.x()[ocv.x().len() - 1] > 1.0 {
            return Err(Error::invalid(
                o,
                "battery.ocv_soc",
                "holds values outside 0 to 1 (SOC is a fraction)",
            ));
        }
        if let Some(i) = ocv.y().windows(2).position(|w| w[1] < w[0]) {
            return Err(Error::invalid(o, "battery.ocv_v", format!("falls from {} to {} (entries {} and {}); open-circuit voltage must not fall as SOC rises", self.ocv_v[i], self.ocv_v[i + 1], i + 1, i + 2)));
        }
        if ocv.y()[0] <= 0.0 {
            return Err(Error::invalid(o, "battery.ocv_v", "must be above 0 V"));
        }
        let scale_r = ns / np;
        let r0 = match (
            self.resistance_ohm,
            &self.resistance_soc,
            &self.resistance_table_ohm,
        ) {
            (Some(r), None, None) => {
                require_positive(o, "battery.resistance_ohm", r)?;
                Table1::constant(r * scale_r)
            }
            (None, Some(s), Some(r)) => {
                if let Some(v) = r.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
                    return Err(Error::invalid(
                        o,
                        "battery.resistance_table_ohm",
                        format!("holds {v}; expected resistances above 0"),
                    ));
                }
                Table1::new(
                    o,
                    "battery.resistance_soc",
                    "battery.resistance_table_ohm",
                    s.clone(),
                    r.iter().map(|v| v * scale_r).collect(),
                )?
            }
            _ => return Err(Error::invalid(
                o,
                "battery.resistance_ohm",
                "give resistance_ohm (one value) or both resistance_soc and resistance_table_ohm",
            )),
        };
        if self.rc_resistance_ohm.len() != self.rc_capacitance_f.len()
            || self.rc_resistance_ohm.len() > 2
        {
            return Err(Error::invalid(o, "battery.rc_resistance_ohm", format!("has {} values and rc_capacitance_f {}; give 0, 1 or 2 RC pairs, one value each", self.rc_resistance_ohm.len(), self.rc_capacitance_f.len())));
        }
        let mut rc = Vec::new();
        for (k, (&r, &c)) in self
            .rc_resistance_ohm
            .iter()
            .zip(&self.rc_capacitance_f)
            .enumerate()
        {
            require_positive(o, &format!("battery.rc_resistance_ohm[{k}]"), r)?;
            require_positive(o, &format!("battery.rc_capacitance_f[{k}]"), c)?;
            rc.push(RcPair {
                resistance_ohm: r * scale_r,
                capacitance_f: c * np / ns,
            });
        }
        let capacity_ah = match (self.capacity_kwh, self.capacity_ah) {
            (Some(kwh), None) => {
                require_positive(o, "battery.capacity_kwh", kwh)?;
                kwh * 1e3 / ocv.mean(0.0, 1.0)
            }
            (None, Some(ah)) => {
                require_positive(o, "battery.capacity_ah", ah)?;
                ah * np
            }
            _ => return Err(Error::invalid(o, "battery.capacity_kwh", "give capacity_kwh (pack energy at the mean open-circuit voltage) or capacity_ah, one of them")),
        };
        fraction(o, "battery.soc_initial", self.soc_initial, true)?;
        fraction(o, "battery.soc_min", self.soc_min, true)?;
        fraction(o, "battery.soc_max", self.soc_max, false)?;
        if self.soc_min >= self.soc_max {
            return Err(Error::invalid(
                o,
                "battery.soc_min",
                format!("{} is not below soc_max ({})", self.soc_min, self.soc_max),
            ));
        }
        let kw = |key: &str, v: Option<f64>| optional_positive(o, key, v.map(|x| x * 1e3));
        let pack = Pack {
            capacity_c: capacity_ah * 3600.0,
            ocv,
            r0,
            rc,
            soc_min: self.soc_min,
            soc_max: self.soc_max,
            max_discharge_current_a: optional_positive(
                o,
                "battery.max_discharge_current_a",
                self.max_discharge_current_a,
            )?,
            max_charge_current_a: optional_positive(
                o,
                "battery.max_charge_current_a",
                self.max_charge_current_a,
            )?,
            max_discharge_power_w: kw(
                "battery.max_discharge_power_kw",
                self.max_discharge_power_kw,
            )?,
            max_charge_power_w: kw("battery.max_charge_power_kw", self.max_charge_power_kw)?,
            min_voltage_v: match self.min_voltage_v {
                Some(v) => require_non_negative(o, "battery.min_voltage_v", v).map(|_| v * ns)?,
                None => 0.0,
            },
            max_voltage_v: optional_positive(o, "battery.max_voltage_v", self.max_voltage_v)? * ns,
        };
        Ok((pack, self.soc_initial))
    }
}
