//! The `[motor]` section of a vehicle file.

use serde::Deserialize;

use super::file::RPM;
use super::{DcTraction, Motor};
use crate::components::map_motor::try_generic_map;
use crate::components::{DcMotor, MapMotor};
use crate::control::PiGain;
use crate::error::{require_non_negative, require_positive, Error, Result};
use crate::table::Table2;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct MotorFile {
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
    max_voltage_v: Option<f64>,
    current_loop_time_constant_s: Option<f64>,
    gain_controller: Option<PiGain>,
}

impl MotorFile {
    pub(super) fn build(&self, o: &str) -> Result<(Motor, f64)> {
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
                    ("motor.max_voltage_v", self.max_voltage_v.is_some()),
                    (
                        "motor.current_loop_time_constant_s",
                        self.current_loop_time_constant_s.is_some(),
                    ),
                    ("motor.gain_controller", self.gain_controller.is_some()),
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
                        // Ratings near the limits of f64 overflow the grid or its efficiencies.
                        try_generic_map(loss_power, t, w).map_err(|e| match e {
                            Error::InvalidValue { key, message, .. } => {
                                let file_key = match key.as_str() {
                                    "speed" => "motor.max_speed_rpm",
                                    "torque" => "motor.peak_torque_nm",
                                    _ if self.generic_map_power_kw.is_some() => "motor.generic_map_power_kw",
                                    _ => "motor.peak_power_kw",
                                };
                                Error::invalid(o, file_key, format!("is too extreme for the generic efficiency map (its {key} {message})"))
                            }
                            other => other,
                        })?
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
                // By default, the voltage that drives peak torque at top speed: the back-EMF
                // there plus the resistive drop of the peak current.
                let max_voltage_v = match self.max_voltage_v {
                    Some(v) => require_positive(o, "motor.max_voltage_v", v).map(|_| v)?,
                    None => {
                        machine.back_emf(w) + machine.armature_resistance_ohm * machine.current(t)
                    }
                };
                // A chopper's current loop: a few milliseconds.
                let tau_c = match self.current_loop_time_constant_s {
                    Some(v) => {
                        require_positive(o, "motor.current_loop_time_constant_s", v).map(|_| v)?
                    }
                    None => 0.005,
                };
                if let Some(g) = &self.gain_controller {
                    g.validate(o, "motor.gain_controller")?;
                }
                Motor::Dc(DcTraction {
                    machine,
                    peak_power_w: p,
                    peak_torque_nm: t,
                    max_speed_rad_s: w,
                    max_voltage_v,
                    current_loop_time_constant_s: tau_c,
                    gain_controller: self.gain_controller,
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
