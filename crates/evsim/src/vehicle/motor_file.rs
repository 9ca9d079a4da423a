//! The `[motor]` section of a vehicle file.

use crate::keys::schema::section;

use super::file::RPM;
use super::DcTraction;
use crate::components::machine::{Machine, Unit};
use crate::components::map_motor::try_drive_map;
use crate::components::{DcMotor, MapMotor};
use crate::control::PiGain;
use crate::error::{require_non_negative, require_positive, Error, Result};
use crate::table::Table2;

/// The traction motor a `[motor]` section builds.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Motor {
    /// Map-based motor.
    Map(MapMotor),
    /// The paper's DC machine with an ideal controller.
    Dc(DcTraction),
}

section! {
    /// `[motor]`: the traction machines, a generic or measured map, or the paper's DC machine.
    #[derive(Debug, Clone)]
    pub(super) struct MotorFile, defaults MotorFileDefaults {
        kind as "type": String => (required) ["", "\"map\" or \"dc\"", None, "an efficiency-map machine, or the paper's separately excited DC machine", Set("\"map\"")];
        peak_power_kw: f64 => (required) ["kW", "> 0", Some((1.0, 2_000.0)), "peak mechanical power (all machines together)", Set("300.0")];
        peak_torque_nm: f64 => (required) ["N·m", "> 0", None, "peak torque at the motor shaft", Set("510.0")];
        max_speed_rpm: f64 => (required) ["rpm", "> 0", None, "top motor speed", Set("18000.0")];
        regen_peak_power_kw: f64 => (optional "the same as peak_power_kw") ["kW", "> 0", None, "peak regenerative (braking) power, map motors", Set("75.0")];
        regen_peak_torque_nm: f64 => (optional "the same as peak_torque_nm") ["N·m", "> 0", None, "peak regenerative torque, map motors", Set("300.0")];
        rotor_inertia_kg_m2: f64 => (default 0.0) ["kg·m²", "≥ 0", None, "rotor inertia, at motor speed (reflected through the gear ratio)", Commented("0.0")];
        generic_map_power_kw: f64 => (optional "peak_power_kw") ["kW", "> 0", None, "the rating the generic loss map is scaled to (the continuous rating of a machine whose peak is short-term)", Set("211.0")];
        machine: String => (given_or "permanent_magnet".to_string(), shown "\"permanent_magnet\"") ["", "\"permanent_magnet\", \"induction\" or \"separately_excited\"", None, "the kind of machine the generic map models", Commented("\"permanent_magnet\"")];
        loss_scale: f64 => (given_or 1.0) ["", "≥ 0", None, "a factor on every loss term of the generic map", Commented("1.0")];
        inverter_linear_loss_fraction: f64 => (given_or 0.0) ["", "0 to 1", None, "the inverter's loss ∝ phase current (switching, an IGBT's knee), folded into the generic map: its share of each machine's peak power at its peak current (the current taken as the torque's share of the peak); then [inverter] is usually efficiency 1, and the ledger's motor line holds both", Commented("0.015")];
        inverter_quadratic_loss_fraction: f64 => (given_or 0.0) ["", "0 to 1", None, "the inverter's resistive conduction loss ∝ current², folded into the generic map as the linear one", Commented("0.01")];
        pub(super) drag_in_road_load: bool => (default false) ["", "true or false; true needs a coastdown road load", None, "the coastdown was run with this drive turning unpowered, so its force already holds the machines' drag (their loss at zero torque: a PM rotor's iron loss, windage): the generic map then counts only the losses above it", Set("true")];
        efficiency_speed_rpm: Vec<f64> => (optional "the generic map") ["rpm", "rising", None, "a measured map's speeds (with efficiency_torque_nm and efficiency)", Commented("[0.0, 6000.0, 12000.0, 18000.0]")];
        efficiency_torque_nm: Vec<f64> => (optional "the generic map") ["N·m", "rising, ≥ 0", None, "a measured map's torques (|torque|: the map serves both directions)", Commented("[0.0, 250.0, 510.0]")];
        efficiency: Vec<Vec<f64>> => (optional "the generic map") ["", "more than 0, at most 1; one row per speed", None, "a measured map: efficiency at each speed (rows) and torque (columns)", Commented("[[0.80, 0.85, 0.84], [0.85, 0.95, 0.94], [0.85, 0.95, 0.93], [0.85, 0.94, 0.92]]")];
        torque_constant_nm_per_a: f64 => (optional "type = \"dc\" needs it") ["N·m/A", "> 0", None, "DC machine: torque per armature ampere (= back-EMF per rad/s)", Commented("1.7")];
        armature_resistance_ohm: f64 => (optional "type = \"dc\" needs it") ["Ω", "> 0", None, "DC machine: armature resistance", Commented("0.05")];
        armature_inductance_h: f64 => (optional "type = \"dc\" needs it") ["H", "> 0", None, "DC machine: armature inductance", Commented("0.01")];
        max_voltage_v: f64 => (optional "what drives peak torque at top speed") ["V", "> 0", None, "DC machine: the converter's highest armature voltage", Commented("400.0")];
        current_loop_time_constant_s: f64 => (given_or 0.005) ["s", "> 0", None, "DC machine: time constant of the chopper's current loop", Commented("0.005")];
        gain_controller: PiGain => (section optional) [commented];
        unit: UnitFile => (sections) [];
    }
}

section! {
    /// `[[motor.unit]]`: one machine of a drive of several, with its share of the ratings.
    #[derive(Debug, Clone)]
    struct UnitFile, defaults UnitFileDefaults {
        machine: String => (required) ["", "as motor.machine", None, "a drive of several machines (one [[motor.unit]] each): this one's kind", Commented("\"permanent_magnet\"")];
        power_share: f64 => (required) ["", "more than 0, at most 1; the shares sum to 1", None, "its share of the combined peak power and torque", Commented("0.6")];
    }
}

fn machine(o: &str, key: &str, name: &str) -> Result<Machine> {
    Machine::from_name(name).ok_or_else(|| {
        Error::invalid(
            o,
            key,
            format!(
                "found \"{name}\", expected one of {}",
                Machine::NAMES.map(|n| format!("\"{n}\"")).join(", ")
            ),
        )
    })
}

impl MotorFile {
    /// The machines the generic map is built from: `[[motor.unit]]`, or one machine of kind
    /// `machine` at the motor's ratings (or `generic_map_power_kw`).
    fn units(&self, o: &str, p: f64, t: f64) -> Result<Vec<Unit>> {
        let mut inverter_loss = [
            MotorFileDefaults::inverter_linear_loss_fraction(),
            MotorFileDefaults::inverter_quadratic_loss_fraction(),
        ];
        for (k, (key, v)) in [
            (
                "motor.inverter_linear_loss_fraction",
                self.inverter_linear_loss_fraction,
            ),
            (
                "motor.inverter_quadratic_loss_fraction",
                self.inverter_quadratic_loss_fraction,
            ),
        ]
        .into_iter()
        .enumerate()
        {
            if let Some(v) = v {
                crate::files::check::fraction(o, key, v, true)?;
                inverter_loss[k] = v;
            }
        }
        match &self.unit {
            None => {
                let name = self
                    .machine
                    .clone()
                    .unwrap_or_else(MotorFileDefaults::machine);
                let kind = machine(o, "motor.machine", &name)?;
                let loss_power = match self.generic_map_power_kw {
                    Some(v) => {
                        require_positive(o, "motor.generic_map_power_kw", v).map(|_| v * 1e3)?
                    }
                    None => p,
                };
                Ok(vec![Unit {
                    machine: kind,
                    peak_power_w: loss_power,
                    peak_torque_nm: t,
                    inverter_loss,
                }])
            }
            Some(units) => {
                for (key, present) in [
                    ("motor.machine", self.machine.is_some()),
                    (
                        "motor.generic_map_power_kw",
                        self.generic_map_power_kw.is_some(),
                    ),
                ] {
                    if present {
                        return Err(Error::invalid(
                            o,
                            key,
                            "is given per machine by [[motor.unit]]; leave it out",
                        ));
                    }
                }
                let mut out = Vec::with_capacity(units.len());
                for (i, u) in units.iter().enumerate() {
                    let key = format!("motor.unit[{i}].power_share");
                    crate::files::check::fraction(o, &key, u.power_share, false)?;
                    let kind = machine(o, &format!("motor.unit[{i}].machine"), &u.machine)?;
                    out.push(Unit {
                        machine: kind,
                        peak_power_w: p * u.power_share,
                        peak_torque_nm: t * u.power_share,
                        inverter_loss,
                    });
                }
                let sum: f64 = units.iter().map(|u| u.power_share).sum();
                if (sum - 1.0).abs() > 1e-6 {
                    return Err(Error::invalid(
                        o,
                        "motor.unit",
                        format!("power shares add up to {sum}, expected 1"),
                    ));
                }
                Ok(out)
            }
        }
    }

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
                        let units = self.units(o, p, t)?;
                        let scale = match self.loss_scale {
                            Some(v) => require_non_negative(o, "motor.loss_scale", v).map(|_| v)?,
                            None => MotorFileDefaults::loss_scale(),
                        };
                        // Ratings near the limits of f64 overflow the grid or its efficiencies.
                        try_drive_map(&units, t, w, scale, self.drag_in_road_load).map_err(|e| match e {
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
                        for (key, present) in [
                            ("motor.generic_map_power_kw", self.generic_map_power_kw.is_some()),
                            ("motor.machine", self.machine.is_some()),
                            ("motor.loss_scale", self.loss_scale.is_some()),
                            ("motor.inverter_linear_loss_fraction", self.inverter_linear_loss_fraction.is_some()),
                            ("motor.inverter_quadratic_loss_fraction", self.inverter_quadratic_loss_fraction.is_some()),
                            ("motor.unit", self.unit.is_some()),
                            ("motor.drag_in_road_load", self.drag_in_road_load),
                        ] {
                            if present {
                                return Err(Error::invalid(o, key, "applies to the generic map only; this motor gives its own efficiency map"));
                            }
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
                let tau_c = match self.current_loop_time_constant_s {
                    Some(v) => {
                        require_positive(o, "motor.current_loop_time_constant_s", v).map(|_| v)?
                    }
                    None => MotorFileDefaults::current_loop_time_constant_s(),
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
