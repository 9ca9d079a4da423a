//! The vehicle file (TOML). Keys carry units; unknown keys are errors; every check names its key.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::battery_file::BatteryFile;
use super::inverter_file::InverterFile;
use super::motor_file::{Motor, MotorFile};
use super::{Chassis, Driveline, RegenBlend, RoadLoad, Vehicle};
use crate::components::battery::Pack;
use crate::error::{require_non_negative, require_positive, Error, Result};
use crate::files::check::{fraction, one};
use crate::files::path::apply_override;
use crate::keys::{self, Kind};
use crate::powertrain::{Electric, Ideal, Powertrain};
use crate::table::Table1;
use crate::thermal::file::ThermalFile;

pub(super) const RPM: f64 = std::f64::consts::PI / 30.0;

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct VehicleFile {
    name: String,
    #[serde(default)]
    description: Option<String>,
    /// The kind of powertrain (`electric` when left out).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    powertrain: Option<String>,
    body: BodyFile,
    road_load: RoadLoadFile,
    driveline: DrivelineFile,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    motor: Option<MotorFile>,
    #[serde(default)]
    inverter: InverterFile,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    battery: Option<BatteryFile>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    ideal: Option<IdealFile>,
    #[serde(default)]
    brakes: BrakesFile,
    #[serde(default)]
    aux: AuxFile,
    #[serde(default)]
    charger: ChargerFile,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    thermal: Option<ThermalFile>,
}

/// The costly components of a vehicle file (the motor's map, the inverter's, the battery's
/// tables), built once for a template.
#[derive(Debug, Clone, Default)]
pub(super) struct Reuse {
    motor: Option<(Motor, f64)>,
    inverter: Option<Table1>,
    battery: Option<(Pack, f64)>,
}

/// `[ideal]`: a drive of fixed efficiency (`powertrain = "ideal"`).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct IdealFile {
    efficiency: f64,
    regen_efficiency: Option<f64>,
    capacity_kwh: f64,
    #[serde(default = "one")]
    soc_initial: f64,
}

impl IdealFile {
    fn build(&self, o: &str) -> Result<Ideal> {
        fraction(o, "ideal.efficiency", self.efficiency, false)?;
        let regen = self.regen_efficiency.unwrap_or(self.efficiency);
        fraction(o, "ideal.regen_efficiency", regen, false)?;
        require_positive(o, "ideal.capacity_kwh", self.capacity_kwh)?;
        fraction(o, "ideal.soc_initial", self.soc_initial, true)?;
        Ok(Ideal {
            efficiency: self.efficiency,
            regen_efficiency: regen,
            capacity_j: self.capacity_kwh * 3.6e6,
            soc_initial: self.soc_initial,
        })
    }
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct BodyFile {
    mass_kg: f64,
    #[serde(default)]
    rotating_inertia_kg_m2: f64,
    #[serde(default = "default_friction")]
    tyre_friction_coefficient: f64,
    #[serde(default = "one")]
    driven_axle_weight_fraction: f64,
}

fn default_friction() -> f64 {
    0.9
}

#[derive(Debug, Clone, Deserialize, Serialize)]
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

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct DrivelineFile {
    gear_ratio: f64,
    wheel_radius_m: f64,
    efficiency: f64,
    regen_efficiency: Option<f64>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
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

#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct AuxFile {
    #[serde(default)]
    power_w: f64,
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct ChargerFile {
    /// Wall to battery, of the conversion alone when `standby_w` is given.
    #[serde(default = "one")]
    efficiency: f64,
    /// Power into the battery while charging, kW (needed with `standby_w`).
    power_kw: Option<f64>,
    /// What the vehicle draws from the wall while it charges besides the conversion's loss
    /// (controllers, battery management, coolant pump), W.
    standby_w: Option<f64>,
}

impl Default for ChargerFile {
    fn default() -> Self {
        Self {
            efficiency: 1.0,
            power_kw: None,
            standby_w: None,
        }
    }
}

impl ChargerFile {
    /// Wall-to-battery efficiency at the charging power: `P_batt / (P_batt/η + P_standby)`.
    fn efficiency(&self, o: &str) -> Result<f64> {
        fraction(o, "charger.efficiency", self.efficiency, false)?;
        match (self.power_kw, self.standby_w) {
            (None, None) => Ok(self.efficiency),
            (Some(p), Some(standby)) => {
                require_positive(o, "charger.power_kw", p)?;
                require_non_negative(o, "charger.standby_w", standby)?;
                Ok(1.0 / (1.0 / self.efficiency + standby / (p * 1e3)))
            }
            (None, Some(_)) => Err(Error::invalid(
                o,
                "charger.power_kw",
                "missing: a charger's standby_w needs the charging power power_kw",
            )),
            (Some(_), None) => Err(Error::invalid(
                o,
                "charger.standby_w",
                "missing: power_kw matters only with the standby draw standby_w",
            )),
        }
    }
}

fn default_zero_kmh() -> f64 {
    3.0
}
fn default_full_kmh() -> f64 {
    12.0
}

impl Vehicle {
    /// Loads a vehicle file, applying `key.path=value` overrides.
    pub fn from_file(path: &Path, overrides: &[String]) -> Result<Self> {
        let text = crate::error::read_text(path)?;
        Self::from_toml_str(&path.display().to_string(), &text, overrides)
    }

    /// Parses and validates a vehicle from TOML text.
    pub fn from_toml_str(origin: &str, text: &str, overrides: &[String]) -> Result<Self> {
        let (file, origin) = VehicleFile::parse(origin, text, overrides)?;
        file.build(&origin)
    }

    /// Every key of a vehicle file with the value a run takes: those the file and `overrides`
    /// set, and the defaults of those it leaves out (an optional key without a default, such as
    /// `battery.max_charge_power_kw`, stays out). The text is read as [`Vehicle::from_toml_str`]
    /// reads it (unknown keys are errors), but its values are not checked.
    pub fn resolved_keys(origin: &str, text: &str, overrides: &[String]) -> Result<toml::Table> {
        let (file, origin) = VehicleFile::parse(origin, text, overrides)?;
        match toml::Value::try_from(&file) {
            Ok(toml::Value::Table(t)) => Ok(t),
            Ok(_) => Err(Error::invalid(&origin, "name", "the file is not a table")),
            Err(e) => Err(Error::invalid(&origin, "name", e.to_string())),
        }
    }
}

impl VehicleFile {
    /// Reads a vehicle file's text with its overrides; returns it and the origin to name in
    /// errors (marked when overrides apply).
    fn parse(origin: &str, text: &str, overrides: &[String]) -> Result<(Self, String)> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        // A scenario where a vehicle file is expected.
        let hint = |t: &toml::Table| {
            if t.contains_key("vehicle") && t.contains_key("cycle") {
                Some("this looks like a drive scenario: run it with `evsim run FILE`, without --vehicle")
            } else if t.contains_key("controller") || t.contains_key("simulation") {
                Some("this looks like a paper scenario: run it with `evsim run FILE`, without --vehicle")
            } else {
                None
            }
        };
        // A file of another kind gets the hint; one of this kind that leaves out required keys
        // gets them all listed at once.
        let toml = |e: toml::de::Error| {
            let error = Error::toml(origin, &e);
            match text.parse::<toml::Table>() {
                Ok(t) if hint(&t).is_some() => error.with_kind_hint(text, hint),
                Ok(t) => keys::or_missing(Kind::Vehicle, origin, &t, error),
                Err(_) => error,
            }
        };
        let file: VehicleFile = if overrides.is_empty() {
            toml::from_str(text).map_err(toml)?
        } else {
            let mut table: toml::Table =
                toml::from_str(text).map_err(|e| Error::toml(origin, &e))?;
            for a in overrides {
                apply_override(&mut table, a)?;
            }
            let with_set = format!("{origin} (with --set)");
            toml::Value::Table(table.clone()).try_into().map_err(|e| {
                keys::or_missing(Kind::Vehicle, &with_set, &table, Error::toml(&with_set, &e))
            })?
        };
        let origin = if overrides.is_empty() {
            origin.to_string()
        } else {
            format!("{origin} (with --set)")
        };
        Ok((file, origin))
    }
}

impl Vehicle {
    /// Builds a vehicle from an already parsed vehicle-file table (a sweep parses its base file
    /// once and changes values in a copy of the table for each case).
    pub fn from_table(origin: &str, table: toml::Table) -> Result<Self> {
        VehicleFile::from_table(origin, table)?.build(origin)
    }
}

impl VehicleFile {
    /// Reads a whole vehicle-file table.
    pub(super) fn from_table(origin: &str, table: toml::Table) -> Result<Self> {
        toml::Value::Table(table.clone())
            .try_into()
            .map_err(|e: toml::de::Error| {
                keys::or_missing(Kind::Vehicle, origin, &table, Error::toml(origin, &e))
            })
    }

    /// Reads section `name` anew from `table`, as reading the whole file would.
    pub(super) fn set_section(
        &mut self,
        name: &str,
        table: toml::Table,
    ) -> std::result::Result<(), toml::de::Error> {
        let v = toml::Value::Table(table);
        match name {
            "body" => self.body = v.try_into()?,
            "road_load" => self.road_load = v.try_into()?,
            "driveline" => self.driveline = v.try_into()?,
            "motor" => self.motor = Some(v.try_into()?),
            "inverter" => self.inverter = v.try_into()?,
            "battery" => self.battery = Some(v.try_into()?),
            "ideal" => self.ideal = Some(v.try_into()?),
            "brakes" => self.brakes = v.try_into()?,
            "aux" => self.aux = v.try_into()?,
            "charger" => self.charger = v.try_into()?,
            "thermal" => self.thermal = Some(v.try_into()?),
            _ => return Err(serde::de::Error::custom(format!("no section `{name}`"))),
        }
        Ok(())
    }

    pub(super) fn build(self, o: &str) -> Result<Vehicle> {
        self.build_reusing(o, &Reuse::default(), &[])
    }

    /// The components of the motor, inverter and battery sections as built from this file, for
    /// a template to reuse (`None` for a section that does not build).
    pub(super) fn reusable(&self) -> Reuse {
        Reuse {
            motor: self.motor.as_ref().and_then(|m| m.build("").ok()),
            inverter: self.inverter.build("").ok(),
            battery: self.battery.as_ref().and_then(|b| b.build("").ok()),
        }
    }

    /// [`VehicleFile::build`], with the components in `reuse` standing for those the sections
    /// not named in `fresh` would build (they were built from the same sections, so they are
    /// what building them again gives, and they built without error).
    pub(super) fn build_reusing(self, o: &str, reuse: &Reuse, fresh: &[&str]) -> Result<Vehicle> {
        let kept = |section: &str| !fresh.contains(&section);
        let _ = &self.description;
        require_positive(o, "body.mass_kg", self.body.mass_kg)?;
        require_non_negative(
            o,
            "body.rotating_inertia_kg_m2",
            self.body.rotating_inertia_kg_m2,
        )?;
        require_positive(
            o,
            "body.tyre_friction_coefficient",
            self.body.tyre_friction_coefficient,
        )?;
        fraction(
            o,
            "body.driven_axle_weight_fraction",
            self.body.driven_axle_weight_fraction,
            false,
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
        let electric = self.electric(o)?;
        if let Some((_, m, _)) = &electric {
            if m.drag_in_road_load && matches!(road_load, RoadLoad::Physical { .. }) {
                return Err(Error::invalid(
                    o,
                    "motor.drag_in_road_load",
                    "needs a coastdown road load (a_n, b_n_per_mps, c_n_per_mps2): a physical road load holds no drive drag",
                ));
            }
        }
        let (motor, rotor) = match &electric {
            Some((_, m, _)) => match &reuse.motor {
                Some(built) if kept("motor") => (Some(built.0.clone()), built.1),
                _ => {
                    let (motor, rotor) = m.build(o)?;
                    (Some(motor), rotor)
                }
            },
            None => (None, 0.0),
        };
        let ideal = self.ideal.as_ref().map(|i| i.build(o)).transpose()?;
        let top = match (&motor, &ideal) {
            (Some(m), _) => m.max_speed(),
            _ => f64::INFINITY,
        };
        if let Some((key, v)) = road_load.turns_negative(driveline.road_speed(top)) {
            return Err(Error::invalid(
                o,
                key,
                format!(
                    "makes the coastdown force A + B·v + C·v² negative at {:.1} km/h, within the vehicle's top speed ({:.1} km/h): a road load must resist motion at every speed a run reaches",
                    v * 3.6,
                    driveline.road_speed(top) * 3.6
                ),
            ));
        }
        let r = d.wheel_radius_m;
        let inertial_mass_kg = self.body.mass_kg
            + (self.body.rotating_inertia_kg_m2 + rotor * d.gear_ratio * d.gear_ratio) / (r * r);
        let pack = match &electric {
            Some((_, _, battery)) => {
                let inverter = match &reuse.inverter {
                    Some(built) if kept("inverter") => built.clone(),
                    _ => self.inverter.build(o)?,
                };
                let battery = match &reuse.battery {
                    Some(built) if kept("battery") => built.clone(),
                    _ => battery.build(o)?,
                };
                Some((inverter, battery))
            }
            None => None,
        };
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
        require_non_negative(o, "inverter.standby_w", self.inverter.standby_w)?;
        let powertrain = match (motor, ideal, pack) {
            (Some(motor), None, Some((inverter, (battery, soc_initial)))) => {
                let charger_efficiency = self.charger.efficiency(o)?;
                match motor {
                    Motor::Map(motor) => Powertrain::Electric(Electric {
                        motor,
                        inverter,
                        battery,
                        soc_initial,
                        charger_efficiency,
                    }),
                    Motor::Dc(motor) => Powertrain::Dc(Electric {
                        motor,
                        inverter,
                        battery,
                        soc_initial,
                        charger_efficiency,
                    }),
                }
            }
            (None, Some(ideal), None) => Powertrain::Ideal(ideal),
            _ => {
                return Err(Error::invalid(
                    o,
                    "powertrain",
                    "has neither its sections nor a kind",
                ))
            }
        };
        let thermal = self.thermal.as_ref().map(|t| t.build(o)).transpose()?;
        Ok(Vehicle {
            name: self.name,
            chassis: Chassis {
                mass_kg: self.body.mass_kg,
                inertial_mass_kg,
                grip: self.body.tyre_friction_coefficient * self.body.driven_axle_weight_fraction,
                road_load,
                driveline,
                regen,
                aux_power_w: self.aux.power_w + self.inverter.standby_w,
            },
            powertrain,
            thermal,
        })
    }

    /// The electric powertrain's sections (`[motor]` and `[battery]`), where the file's
    /// powertrain is electric; `None` for another kind, whose sections are the file's alone.
    #[allow(clippy::type_complexity)]
    fn electric(&self, o: &str) -> Result<Option<((), &MotorFile, &BatteryFile)>> {
        let kind = self.powertrain.as_deref().unwrap_or("electric");
        let (electric_sections, ideal_sections): (&[(&str, bool)], &[(&str, bool)]) = (
            &[
                ("motor", self.motor.is_some()),
                ("battery", self.battery.is_some()),
            ],
            &[("ideal", self.ideal.is_some())],
        );
        let refuse = |sections: &[(&str, bool)], what: &str| -> Result<()> {
            match sections.iter().find(|(_, given)| *given) {
                Some((name, _)) => Err(Error::invalid(
                    o,
                    name,
                    format!("belongs to another powertrain; this vehicle's is {what}: leave the section out or set `powertrain`"),
                )),
                None => Ok(()),
            }
        };
        let need = |sections: &[(&str, bool)], what: &str| -> Result<()> {
            match sections.iter().find(|(_, given)| !*given) {
                Some((name, _)) => Err(Error::invalid(
                    o,
                    name,
                    format!("missing: a vehicle whose powertrain is {what} needs [{name}]"),
                )),
                None => Ok(()),
            }
        };
        match kind {
            "electric" => {
                refuse(ideal_sections, "\"electric\"")?;
                need(electric_sections, "\"electric\"")?;
                match (&self.motor, &self.battery) {
                    (Some(m), Some(b)) => Ok(Some(((), m, b))),
                    _ => Ok(None),
                }
            }
            "ideal" => {
                refuse(electric_sections, "\"ideal\"")?;
                need(ideal_sections, "\"ideal\"")?;
                for (key, given) in [
                    ("inverter", self.inverter != InverterFile::default()),
                    ("charger", self.charger != ChargerFile::default()),
                ] {
                    if given {
                        refuse(&[(key, true)], "\"ideal\"")?;
                    }
                }
                Ok(None)
            }
            other => Err(Error::invalid(
                o,
                "powertrain",
                format!("found \"{other}\", expected \"electric\" or \"ideal\""),
            )),
        }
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
                    if !x.is_finite() {
                        return Err(Error::invalid(o, name, format!("found {x}, expected a finite number")));
                    }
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

impl crate::results::Inputs {
    /// A vehicle run's: `text` is the vehicle file read from `file`, with `overrides`.
    pub fn vehicle(
        file: &str,
        text: &str,
        overrides: &[String],
        cycle: &crate::cycle::SpeedCycle,
        mode: &'static str,
        time_step_s: Option<f64>,
    ) -> Result<Self> {
        let resolved = Vehicle::resolved_keys(file, text, overrides)?;
        Ok(Self::vehicle_resolved(
            file,
            resolved,
            overrides,
            crate::results::CycleInputs::of(cycle),
            mode,
            time_step_s,
        ))
    }
}
