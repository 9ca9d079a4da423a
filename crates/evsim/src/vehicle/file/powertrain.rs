//! Which sections each kind of powertrain reads, the checks that a file has its kind's and no
//! other's, and the powertrains built from them (the electric and DC drives, the ideal drive,
//! the conventional drive and the parallel hybrid).

use super::super::battery_file::BatteryFile;
use super::super::charger_file::ChargerFile;
use super::super::inverter_file::InverterFile;
use super::super::motor_file::{Motor, MotorFile};
use super::{VehicleFile, VehicleFileDefaults};
use crate::chassis::road::Driveline;
use crate::components::battery::Pack;
use crate::error::{Error, Result};
use crate::keys::schema::from_empty;
use crate::powertrain::conventional::file::FuelFile;
use crate::powertrain::conventional::Fuel;
use crate::powertrain::parallel::control::{Control, Strategy};
use crate::powertrain::parallel::file::HybridFile;
use crate::powertrain::two_motor::Coupling;
use crate::powertrain::{Conventional, Electric, FuelCell, Ideal, Parallel, Powertrain, TwoMotor};
use crate::table::Table1;

/// The sections only some kinds of powertrain read, with those kinds.
pub(super) const POWERTRAIN_SECTIONS: [(&str, &[&str]); 13] = [
    (
        "motor",
        &["electric", "parallel", "power_split", "series", "fuel_cell"],
    ),
    (
        "inverter",
        &["electric", "parallel", "power_split", "series", "fuel_cell"],
    ),
    (
        "battery",
        &["electric", "parallel", "power_split", "series", "fuel_cell"],
    ),
    ("charger", &["electric"]),
    ("ideal", &["ideal"]),
    (
        "engine",
        &["conventional", "parallel", "power_split", "series"],
    ),
    ("transmission", &["conventional", "parallel"]),
    (
        "fuel",
        &["conventional", "parallel", "power_split", "series"],
    ),
    (
        "hybrid",
        &["parallel", "power_split", "series", "fuel_cell"],
    ),
    ("generator", &["power_split", "series"]),
    ("planetary", &["power_split"]),
    ("series", &["series"]),
    ("fuel_cell", &["fuel_cell"]),
];

/// Each kind's sections: those it needs, and those it may have (with defaults).
fn kind_sections(kind: &str) -> Option<(&'static [&'static str], &'static [&'static str])> {
    Some(match kind {
        "electric" => (&["motor", "battery"], &["inverter", "charger"]),
        "ideal" => (&["ideal"], &[]),
        "conventional" => (&["engine", "transmission"], &["fuel"]),
        "parallel" => (
            &["engine", "transmission", "motor", "battery"],
            &["fuel", "inverter", "hybrid"],
        ),
        "power_split" => (
            &["engine", "motor", "generator", "planetary", "battery"],
            &["fuel", "inverter", "hybrid"],
        ),
        "series" => (
            &["engine", "motor", "generator", "series", "battery"],
            &["fuel", "inverter", "hybrid"],
        ),
        "fuel_cell" => (&["fuel_cell", "motor", "battery"], &["inverter", "hybrid"]),
        _ => return None,
    })
}

impl VehicleFile {
    /// The powertrain of the sections built: an electric drive's machine and its inverter and
    /// pack, or an ideal drive.
    pub(super) fn powertrain(
        &self,
        o: &str,
        motor: Option<Motor>,
        ideal: Option<Ideal>,
        pack: Option<(Table1, (Pack, f64))>,
    ) -> Result<Powertrain> {
        match (motor, ideal, pack) {
            (Some(motor), None, Some((inverter, (battery, soc_initial)))) => {
                let charger_efficiency = self.charger.efficiency(o)?;
                Ok(match motor {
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
                })
            }
            (None, Some(ideal), None) => Ok(Powertrain::Ideal(ideal)),
            _ => Err(Error::invalid(
                o,
                "powertrain",
                "has neither its sections nor a kind",
            )),
        }
    }

    /// The file's powertrain kind.
    pub(super) fn kind(&self) -> String {
        self.powertrain
            .clone()
            .unwrap_or_else(VehicleFileDefaults::powertrain)
    }

    /// The machine's and the pack's sections (`[motor]` and `[battery]`), where the file's
    /// powertrain has them (electric, parallel); `None` for another kind. Checks that the file
    /// has its kind's sections and none of another's.
    pub(super) fn electric(&self, o: &str) -> Result<Option<(&MotorFile, &BatteryFile)>> {
        let kind = self.kind();
        let Some((needs, may)) = kind_sections(&kind) else {
            return Err(Error::invalid(
                o,
                "powertrain",
                format!("found \"{kind}\", expected \"electric\", \"conventional\", \"parallel\", \"power_split\", \"series\", \"fuel_cell\" or \"ideal\""),
            ));
        };
        // The sections with defaults count as given where they differ from them.
        let inverter = from_empty::<InverterFile, toml::de::Error>().ok();
        let charger = from_empty::<ChargerFile, toml::de::Error>().ok();
        let given = |name: &str| match name {
            "motor" => self.motor.is_some(),
            "battery" => self.battery.is_some(),
            "ideal" => self.ideal.is_some(),
            "engine" => self.engine.is_some(),
            "transmission" => self.transmission.is_some(),
            "fuel" => self.fuel.is_some(),
            "hybrid" => self.hybrid.is_some(),
            "generator" => self.generator.is_some(),
            "planetary" => self.planetary.is_some(),
            "series" => self.series.is_some(),
            "fuel_cell" => self.fuel_cell.is_some(),
            "inverter" => inverter.as_ref() != Some(&self.inverter),
            "charger" => charger.as_ref() != Some(&self.charger),
            _ => false,
        };
        for (name, _) in POWERTRAIN_SECTIONS {
            if given(name) && !needs.contains(&name) && !may.contains(&name) {
                return Err(Error::invalid(
                    o,
                    name,
                    format!("belongs to another powertrain; this vehicle's is \"{kind}\": leave the section out or set `powertrain`"),
                ));
            }
        }
        if let Some(name) = needs.iter().find(|n| !given(n)) {
            return Err(Error::invalid(
                o,
                name,
                format!("missing: a vehicle whose powertrain is \"{kind}\" needs [{name}]"),
            ));
        }
        match (&self.motor, &self.battery) {
            (Some(m), Some(b)) => Ok(Some((m, b))),
            _ => Ok(None),
        }
    }
}

impl VehicleFile {
    /// The parallel hybrid of the conventional drive `engine`, the machine `motor` (of rotor
    /// inertia `rotor`) and the inverter and pack `pack`, with its `[hybrid]` controller.
    pub(super) fn parallel(
        &self,
        o: &str,
        engine: Conventional,
        motor: Option<Motor>,
        rotor: f64,
        pack: Option<(Table1, (Pack, f64))>,
    ) -> Result<Powertrain> {
        let (Some(motor), Some((inverter, (battery, soc_initial)))) = (motor, pack) else {
            return Err(Error::invalid(
                o,
                "motor",
                "missing: a parallel hybrid needs [motor] and [battery]",
            ));
        };
        let Motor::Map(motor) = motor else {
            return Err(Error::invalid(
                o,
                "motor.type",
                "found \"dc\": a parallel hybrid's machine is a map machine (\"map\")",
            ));
        };
        if rotor != 0.0 {
            return Err(Error::invalid(
                o,
                "motor.rotor_inertia_kg_m2",
                format!("{rotor} given: a parallel hybrid's machine turns with the gearbox's input, whose ratio changes; give its inertia at wheel speed in body.rotating_inertia_kg_m2"),
            ));
        }
        if engine.gearbox.converter.is_some() {
            return Err(Error::invalid(
                o,
                "transmission.converter",
                "true: a parallel hybrid here joins its engine to the gears by a clutch (its machine launches the car); set it false",
            ));
        }
        let control = self.control(o, &engine.fuel, None)?;
        Ok(Powertrain::Parallel(Parallel {
            engine,
            motor,
            inverter,
            battery,
            soc_initial,
            control,
        }))
    }

    /// The two-machine hybrid (a power split, or a series or series-parallel hybrid) of the
    /// `[engine]`, `[fuel]`, `[generator]`, `[planetary]` or `[series]` and `[hybrid]`
    /// sections, the machine `motor` (MG2) and the inverter and pack `pack`.
    pub(super) fn two_motor(
        &self,
        o: &str,
        motor: Option<Motor>,
        rotor: f64,
        pack: Option<(Table1, (Pack, f64))>,
    ) -> Result<Powertrain> {
        let kind = self.kind();
        let coupling = match (&self.planetary, &self.series) {
            (Some(pl), _) if kind == "power_split" => Coupling::Planetary(pl.build(o)?),
            (_, Some(s)) if kind == "series" => Coupling::Series(s.build(o)?),
            _ => {
                let section = if kind == "series" {
                    "series"
                } else {
                    "planetary"
                };
                return Err(Error::invalid(
                    o,
                    section,
                    format!("missing: a \"{kind}\" hybrid needs [{section}]"),
                ));
            }
        };
        let (Some(motor), Some((inverter, (battery, soc_initial))), Some(e), Some(g)) =
            (motor, pack, &self.engine, &self.generator)
        else {
            return Err(Error::invalid(
                o,
                "powertrain",
                format!("a \"{kind}\" hybrid needs [engine], [motor], [generator] and [battery]"),
            ));
        };
        let map = |m: Motor, key: &str| match m {
            Motor::Map(m) => Ok(m),
            Motor::Dc(_) => Err(Error::invalid(
                o,
                key,
                "found \"dc\": a two-machine hybrid's machines are map machines (\"map\")",
            )),
        };
        let motor = map(motor, "motor.type")?;
        let (generator, generator_rotor) =
            g.build(o).map_err(|e| e.in_section("motor", "generator"))?;
        let generator = map(generator, "generator.type")?;
        refuse_rotor(
            o,
            "motor.rotor_inertia_kg_m2",
            rotor,
            "a two-machine hybrid's",
        )?;
        let key = "generator.rotor_inertia_kg_m2";
        refuse_rotor(o, key, generator_rotor, "a two-machine hybrid's")?;
        let fuel = match &self.fuel {
            Some(f) => f.clone(),
            None => from_empty::<FuelFile, toml::de::Error>()
                .map_err(|e| Error::invalid(o, "fuel", e.to_string()))?,
        };
        let (fuel, tank_kg) = fuel.build(o)?;
        let why = format!("a \"{kind}\" hybrid takes \"ecms\" (its engine's speed is free: the rule-based controller has no rule for it)");
        let control = self.control(o, &fuel, Some(&why))?;
        let engine = e.build(o)?;
        let line = crate::powertrain::two_motor::operating_line(&engine)?;
        refuse_infeasible(o, &coupling, &engine, &generator)?;
        Ok(Powertrain::TwoMotor(TwoMotor {
            line,
            engine,
            warmup: e.warmup(o)?,
            fuel,
            tank_kg,
            generator,
            motor,
            inverter,
            battery,
            soc_initial,
            coupling,
            control,
        }))
    }

    /// The fuel-cell car of the `[fuel_cell]` and `[hybrid]` sections, the machine `motor` and
    /// the inverter and pack `pack`.
    pub(super) fn fuel_cell_car(
        &self,
        o: &str,
        motor: Option<Motor>,
        rotor: f64,
        pack: Option<(Table1, (Pack, f64))>,
    ) -> Result<Powertrain> {
        let (Some(motor), Some((inverter, (battery, soc_initial))), Some(f)) =
            (motor, pack, &self.fuel_cell)
        else {
            return Err(Error::invalid(
                o,
                "powertrain",
                "a fuel-cell car needs [fuel_cell], [motor] and [battery]",
            ));
        };
        let Motor::Map(motor) = motor else {
            return Err(Error::invalid(
                o,
                "motor.type",
                "found \"dc\": a fuel-cell car's machine is a map machine (\"map\")",
            ));
        };
        refuse_rotor(o, "motor.rotor_inertia_kg_m2", rotor, "a fuel-cell car's")?;
        let fuel = crate::powertrain::conventional::fuel::HYDROGEN;
        let why = "a fuel-cell car takes \"ecms\" (the rule-based controller's thresholds are an engine's)";
        let control = self.control(o, &fuel, Some(why))?;
        let (stack, dc_dc_efficiency, tank_kg) = f.build(o)?;
        Ok(Powertrain::FuelCell(FuelCell {
            stack,
            dc_dc_efficiency,
            fuel,
            tank_kg,
            motor,
            inverter,
            battery,
            soc_initial,
            control,
        }))
    }

    /// The `[hybrid]` controller (its defaults where the section is absent) burning `fuel`;
    /// where `ecms_only` says why, any but ECMS is refused.
    fn control(&self, o: &str, fuel: &Fuel, ecms_only: Option<&str>) -> Result<Control> {
        let hybrid = match &self.hybrid {
            Some(h) => h.clone(),
            None => from_empty::<HybridFile, toml::de::Error>()
                .map_err(|e| Error::invalid(o, "hybrid", e.to_string()))?,
        };
        let control = hybrid.build(o, fuel)?;
        match ecms_only {
            Some(why) if control.strategy != Strategy::Ecms => {
                Err(Error::invalid(o, "hybrid.controller", why))
            }
            _ => Ok(control),
        }
    }

    /// The conventional drive, where the file's sections are a conventional drive's (the kind
    /// checked by [`VehicleFile::electric`]); `[fuel]` defaults to gasoline.
    pub(super) fn conventional(
        &self,
        o: &str,
        driveline: &Driveline,
    ) -> Result<Option<Conventional>> {
        match (&self.engine, &self.transmission) {
            (Some(e), Some(t)) => {
                let fuel = match &self.fuel {
                    Some(f) => f.clone(),
                    None => from_empty::<FuelFile, toml::de::Error>()
                        .map_err(|e| Error::invalid(o, "fuel", e.to_string()))?,
                };
                crate::powertrain::conventional::file::build(o, e, t, &fuel, driveline).map(Some)
            }
            _ => Ok(None),
        }
    }
}

/// Refuses a coupling whose generator cannot turn the engine where it must: a power split's
/// MG1 starts the engine with the car at rest, turning `1 + k` times its speed, so it must
/// reach `(1 + k)` times idle; a series hybrid's generator must let the engine reach the speed
/// of its peak power.
fn refuse_infeasible(
    o: &str,
    coupling: &Coupling,
    engine: &crate::powertrain::conventional::Engine,
    generator: &crate::components::map_motor::MapMotor,
) -> Result<()> {
    let rpm = 30.0 / std::f64::consts::PI;
    let w_g = generator.max_speed_rad_s;
    let (need, why, keys) = match coupling {
        Coupling::Planetary(pl) => (
            (1.0 + pl.ring_over_sun) * engine.idle_speed,
            "to start the engine at rest it turns (1 + ring/sun teeth) times the engine's idle speed",
            "planetary.ring_teeth and planetary.sun_teeth, or the generator's top speed",
        ),
        Coupling::Series(s) => {
            let (x, y) = (engine.full_load.x(), engine.full_load.y());
            let w_peak = x
                .iter()
                .zip(y)
                .fold((0.0, 0.0), |b, (&w, &t)| if w * t > b.0 { (w * t, w) } else { b })
                .1;
            (
                s.generator_ratio * w_peak,
                "the engine's speed of peak power times series.generator_ratio",
                "series.generator_ratio or the generator's top speed",
            )
        }
    };
    if need > w_g * (1.0 + 1e-12) {
        return Err(Error::invalid(
            o,
            "generator.max_speed_rpm",
            format!(
                "{:.0} rpm: the generator must reach {:.0} rpm ({why}); change {keys}",
                w_g * rpm,
                need * rpm
            ),
        ));
    }
    Ok(())
}

/// Refuses a machine's rotor inertia `rotor` (at `key`) where its drive (`whose` machine)
/// does not model it.
fn refuse_rotor(o: &str, key: &str, rotor: f64, whose: &str) -> Result<()> {
    if rotor == 0.0 {
        return Ok(());
    }
    Err(Error::invalid(o, key, format!("{rotor} given: {whose} machines' inertias are not modelled; give it at wheel speed in body.rotating_inertia_kg_m2")))
}
