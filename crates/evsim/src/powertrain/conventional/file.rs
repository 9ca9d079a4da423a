//! The conventional drive's file sections: `[engine]` and `[fuel]` (`[transmission]` in
//! `transmission_file`), and the engine technologies a file names.

use super::engine::Engine;
use super::fuel::{Fuel, FUELS};
use super::gearbox::rad_s;
pub(crate) use super::transmission_file::TransmissionFile;
use super::warmup::Warmup;
use super::Conventional;
use crate::chassis::road::Driveline;
use crate::error::{require_positive, Error, Result};
use crate::files::check::fraction;
use crate::keys::schema::section;
use crate::table::Table1;

/// An engine technology's constants: the starting values of a class of engine where its own
/// are not known (a file may set each).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Technology {
    /// Its name in a file (`engine.technology`).
    pub name: &'static str,
    /// Gross indicated efficiency.
    pub indicated_efficiency: f64,
    /// Friction mean effective pressure's terms, kPa (`f₀ + f₁·N + f₂·N²`, N in 1000 rpm).
    pub friction_kpa: [f64; 3],
    /// Pumping mean effective pressure with the throttle closed, kPa.
    pub pumping_kpa: f64,
    /// Peak brake mean effective pressure, kPa: the peak torque where a file gives none.
    pub peak_bmep_kpa: f64,
}

/// The technologies. Sources (J. B. Heywood, *Internal Combustion Engine Fundamentals*, 1988):
/// friction after §13.6 (spark ignition 0.97 + 0.15 N + 0.05 N² bar with about 0.2 bar of
/// wide-open-throttle pumping taken out; diesels higher, §13.6.3); gross indicated
/// efficiencies in the ranges of §9.2 and §10.7 (spark ignition at compression ratios of 10 to
/// 13, 0.36 to 0.41; a diesel 0.45 to 0.50); closed-throttle pumping from an idle manifold of
/// about 35 kPa (§13.2); peak BMEP, §2.7 (naturally aspirated spark ignition 0.85 to 1.05 MPa
/// at their torque peak; turbocharged and diesel 1.25 to 2.0). An Atkinson-cycle engine (late
/// intake closing, compression 13 to 14) throttles less and converts more: Toyota gives 40 %
/// peak brake efficiency for its 2.5 L A25A-FKS (2017). These are starting values, before a fit
/// on the EPA list's training makers.
pub const TECHNOLOGIES: [Technology; 5] = [
    Technology {
        name: "port_injection",
        indicated_efficiency: 0.37,
        friction_kpa: [75.0, 15.0, 5.0],
        pumping_kpa: 70.0,
        peak_bmep_kpa: 1000.0,
    },
    Technology {
        name: "direct_injection",
        indicated_efficiency: 0.428,
        friction_kpa: [83.0, 16.6, 5.5],
        pumping_kpa: 35.0,
        peak_bmep_kpa: 1100.0,
    },
    Technology {
        name: "turbo_direct_injection",
        indicated_efficiency: 0.419,
        friction_kpa: [110.5, 19.5, 6.5],
        pumping_kpa: 29.4,
        peak_bmep_kpa: 1800.0,
    },
    Technology {
        name: "atkinson",
        indicated_efficiency: 0.428,
        friction_kpa: [78.9, 15.8, 5.3],
        pumping_kpa: 43.0,
        peak_bmep_kpa: 1000.0,
    },
    Technology {
        name: "diesel",
        indicated_efficiency: 0.493,
        friction_kpa: [130.0, 26.0, 7.8],
        pumping_kpa: 15.0,
        peak_bmep_kpa: 1800.0,
    },
];

section! {
    /// `[engine]`: a conventional drive's engine.
    #[derive(Debug, Clone, PartialEq)]
    pub(crate) struct EngineFile, defaults EngineFileDefaults {
        displacement_l: f64 => (required) ["L", "> 0", Some((0.6, 8.5)), "the engine's swept volume", Commented("2.5")];
        rated_power_kw: f64 => (required) ["kW", "> 0", Some((30.0, 600.0)), "the engine's rated (peak) power", Commented("150.0")];
        rated_speed_rpm: f64 => (required) ["rpm", "above idle_speed_rpm", Some((2500.0, 8500.0)), "the speed of the rated power", Commented("6600.0")];
        peak_torque_nm: f64 => (optional "the technology's peak BMEP over the displacement") ["N·m", "> 0", Some((50.0, 1000.0)), "the full-load curve's peak torque (from idle it rises from 75 % of it to all of it at 40 % of the rated speed; the rated power bounds it above)", Commented("250.0")];
        idle_speed_rpm: f64 => (default 700.0) ["rpm", "> 0", Some((500.0, 1200.0)), "idle speed: the engine turns at least this fast, the launch clutch or the torque converter slipping below it", Commented("700.0")];
        max_speed_rpm: f64 => (optional "5 % above the rated speed") ["rpm", "at least rated_speed_rpm", None, "the highest engine speed (the full load falls to 85 % of the rated power there)", Commented("6900.0")];
        full_load_speed_rpm: Vec<f64> => (optional "the generic curve") ["rpm", "rising, from idle_speed_rpm", None, "a measured full-load curve's speeds", Commented("[1000.0, 2000.0, 4000.0, 6000.0]")];
        full_load_torque_nm: Vec<f64> => (optional "with full_load_speed_rpm only") ["N·m", "> 0, one per full_load_speed_rpm", None, "its brake torque at each speed", Commented("[200.0, 230.0, 250.0, 230.0]")];
        technology: String => (given_or "direct_injection".to_string(), shown "\"direct_injection\"") ["", "\"port_injection\", \"direct_injection\", \"turbo_direct_injection\", \"atkinson\" or \"diesel\"", None, "the engine's class: the source of the constants below where the file leaves them out (the default is the EPA list's fitted class of a naturally aspirated engine)", Commented("\"direct_injection\"")];
        indicated_efficiency: f64 => (optional "the technology's") ["", "more than 0, at most 0.6", Some((0.3, 0.52)), "gross indicated efficiency (fuel to indicated work), the Willans line's slope", Commented("0.385")];
        friction_kpa: Vec<f64> => (optional "the technology's") ["kPa", "three values ≥ 0", None, "friction mean effective pressure f₀ + f₁·N + f₂·N², N in 1000 rpm", Commented("[75.0, 15.0, 5.0]")];
        pumping_kpa: f64 => (optional "the technology's") ["kPa", "≥ 0", Some((0.0, 100.0)), "pumping mean effective pressure with the throttle closed (falling to 0 at full load)", Commented("70.0")];
        warm_c: f64 => (default 90.0) ["°C", "above 0, at most 130", Some((80.0, 110.0)), "the thermostat's temperature: the engine's when warm, its friction the friction_kpa there", Commented("90.0")];
        thermal_mass_kj_per_k_l: f64 => (default THERMAL_MASS_KJ_PER_K_L, shown "68.0") ["kJ/(K·L)", "> 0", Some((10.0, 100.0)), "the heat capacity of the engine's thermal node (the block, its oil and coolant: the friction follows the oil) per litre of displacement", Commented("68.0")];
        coolant_heat_share: f64 => (default 0.3) ["", "0 to 1", Some((0.2, 0.4)), "the share of the fuel's energy the node gains while it warms (friction included)", Commented("0.3")];
        heat_loss_w_per_k: f64 => (default 20.0) ["W/K", "≥ 0", Some((5.0, 60.0)), "the node's conductance to the air around it", Commented("20.0")];
        friction_viscosity_exponent: f64 => (default FRICTION_VISCOSITY_EXPONENT, shown "0.32") ["", "0 to 1", Some((0.15, 0.35)), "the power of the oil's viscosity over a warm engine's that the friction scales by (0: no warm-up)", Commented("0.32")];
        alternator_efficiency: f64 => (default 0.6) ["", "more than 0, at most 1", Some((0.4, 0.8)), "the alternator's: the accessories' electrical draw ([aux]) over what it takes of the crankshaft", Commented("0.6")];
    }
}

section! {
    /// `[fuel]`: what a conventional drive burns.
    #[derive(Debug, Clone, PartialEq)]
    pub(crate) struct FuelFile, defaults FuelFileDefaults {
        kind: String => (default "gasoline".to_string(), shown "\"gasoline\"") ["", "\"gasoline\" (the EPA's Tier 2 certification fuel), \"diesel\" or \"e85\"", None, "the fuel", Commented("\"gasoline\"")];
        tank_l: f64 => (default 60.0) ["L", "> 0", Some((10.0, 200.0)), "the tank's usable volume", Commented("60.0")];
    }
}

impl EngineFile {
    fn technology(&self, o: &str) -> Result<Technology> {
        let name = self
            .technology
            .clone()
            .unwrap_or_else(EngineFileDefaults::technology);
        TECHNOLOGIES
            .iter()
            .copied()
            .find(|t| t.name == name)
            .ok_or_else(|| {
                let names: Vec<&str> = TECHNOLOGIES.iter().map(|t| t.name).collect();
                Error::invalid(
                    o,
                    "engine.technology",
                    format!("found \"{name}\", expected one of {}", names.join(", ")),
                )
            })
    }

    /// The engine, checked.
    pub(crate) fn build(&self, o: &str) -> Result<Engine> {
        let t = self.technology(o)?;
        require_positive(o, "engine.displacement_l", self.displacement_l)?;
        require_positive(o, "engine.rated_power_kw", self.rated_power_kw)?;
        require_positive(o, "engine.idle_speed_rpm", self.idle_speed_rpm)?;
        if !(self.rated_speed_rpm.is_finite() && self.rated_speed_rpm > self.idle_speed_rpm) {
            return Err(Error::invalid(
                o,
                "engine.rated_speed_rpm",
                format!(
                    "{}: expected above idle_speed_rpm ({})",
                    self.rated_speed_rpm, self.idle_speed_rpm
                ),
            ));
        }
        let max_rpm = self.max_speed_rpm.unwrap_or(1.05 * self.rated_speed_rpm);
        if !(max_rpm.is_finite() && max_rpm >= self.rated_speed_rpm) {
            return Err(Error::invalid(
                o,
                "engine.max_speed_rpm",
                format!(
                    "{max_rpm}: expected at least rated_speed_rpm ({})",
                    self.rated_speed_rpm
                ),
            ));
        }
        let displacement_m3 = self.displacement_l * 1e-3;
        let k = displacement_m3 / (4.0 * std::f64::consts::PI);
        let peak = self.peak_torque_nm.unwrap_or(t.peak_bmep_kpa * 1e3 * k);
        require_positive(o, "engine.peak_torque_nm", peak)?;
        let (idle, rated, top) = (
            rad_s(self.idle_speed_rpm),
            rad_s(self.rated_speed_rpm),
            rad_s(max_rpm),
        );
        let full_load = match (&self.full_load_speed_rpm, &self.full_load_torque_nm) {
            (Some(x), Some(y)) => {
                if y.iter().any(|t| !(t.is_finite() && *t > 0.0)) {
                    return Err(Error::invalid(
                        o,
                        "engine.full_load_torque_nm",
                        "expected every torque above 0",
                    ));
                }
                let x = x.iter().map(|r| rad_s(*r)).collect();
                Table1::new(
                    o,
                    "engine.full_load_speed_rpm",
                    "engine.full_load_torque_nm",
                    x,
                    y.clone(),
                )?
            }
            (None, None) => {
                let (x, y) =
                    Engine::generic_full_load(peak, self.rated_power_kw * 1e3, idle, rated, top);
                Table1::new(o, "engine.rated_speed_rpm", "engine.peak_torque_nm", x, y)?
            }
            (Some(_), None) => {
                return Err(Error::invalid(
                    o,
                    "engine.full_load_torque_nm",
                    "missing: full_load_speed_rpm needs it",
                ))
            }
            (None, Some(_)) => {
                return Err(Error::invalid(
                    o,
                    "engine.full_load_speed_rpm",
                    "missing: full_load_torque_nm needs it",
                ))
            }
        };
        let eta = self.indicated_efficiency.unwrap_or(t.indicated_efficiency);
        if !(eta.is_finite() && eta > 0.0 && eta <= 0.6) {
            return Err(Error::invalid(
                o,
                "engine.indicated_efficiency",
                format!("{eta}: expected more than 0, at most 0.6"),
            ));
        }
        let friction = match &self.friction_kpa {
            Some(f) if f.len() == 3 && f.iter().all(|x| x.is_finite() && *x >= 0.0) => {
                [f[0], f[1], f[2]]
            }
            Some(f) => {
                return Err(Error::invalid(
                    o,
                    "engine.friction_kpa",
                    format!("{f:?}: expected three values ≥ 0"),
                ))
            }
            None => t.friction_kpa,
        };
        let pumping = self.pumping_kpa.unwrap_or(t.pumping_kpa);
        if !(pumping.is_finite() && pumping >= 0.0) {
            return Err(Error::invalid(
                o,
                "engine.pumping_kpa",
                format!("{pumping}: expected ≥ 0"),
            ));
        }
        Ok(Engine {
            displacement_m3,
            full_load,
            idle_speed: idle,
            max_speed: top,
            indicated_efficiency: eta,
            friction_pa: friction.map(|f| f * 1e3),
            pumping_pa: pumping * 1e3,
        })
    }
}

impl EngineFile {
    /// The engine's warm-up, checked.
    pub(crate) fn warmup(&self, o: &str) -> Result<Warmup> {
        if !(self.warm_c.is_finite() && self.warm_c > 0.0 && self.warm_c <= 130.0) {
            return Err(Error::invalid(
                o,
                "engine.warm_c",
                format!("{}: expected above 0, at most 130", self.warm_c),
            ));
        }
        require_positive(
            o,
            "engine.thermal_mass_kj_per_k_l",
            self.thermal_mass_kj_per_k_l,
        )?;
        let mass = self.thermal_mass_kj_per_k_l * self.displacement_l;
        fraction(
            o,
            "engine.coolant_heat_share",
            self.coolant_heat_share,
            true,
        )?;
        if !(self.heat_loss_w_per_k.is_finite() && self.heat_loss_w_per_k >= 0.0) {
            return Err(Error::invalid(
                o,
                "engine.heat_loss_w_per_k",
                format!("{}: expected ≥ 0", self.heat_loss_w_per_k),
            ));
        }
        let n = self.friction_viscosity_exponent;
        fraction(o, "engine.friction_viscosity_exponent", n, true)?;
        Ok(Warmup {
            warm_c: self.warm_c,
            heat_capacity_j_per_k: mass * 1e3,
            heat_share: self.coolant_heat_share,
            loss_w_per_k: self.heat_loss_w_per_k,
            friction_exponent: n,
        })
    }
}

/// The engine's thermal node's heat capacity per litre of displacement where a file gives none,
/// kJ/(K·L): fitted on the EPA 2022 list's training makers to each car's FTP bag 1 over bag 3
/// and its 20 °F FTP (`bench/fit_engines.py`): 68, for a 2.5 L engine 170 kJ/K, about its
/// whole mass (100 to 150 kg of iron and aluminium, its oil and coolant): the friction follows
/// the oil, which warms with the block, not with the coolant at the thermostat.
pub const THERMAL_MASS_KJ_PER_K_L: f64 = 68.0;

/// The power of the oil's viscosity ratio the friction scales by: fitted with the heat
/// capacity above, within the 0.15 to 0.35 of Shayler, Leong and Murphy (2005).
pub const FRICTION_VISCOSITY_EXPONENT: f64 = 0.32;

impl FuelFile {
    /// The fuel and the tank's mass of it, kg.
    pub(crate) fn build(&self, o: &str) -> Result<(Fuel, f64)> {
        let fuel = Fuel::named(&self.kind).ok_or_else(|| {
            let names: Vec<&str> = FUELS.iter().map(|f| f.name).collect();
            Error::invalid(
                o,
                "fuel.kind",
                format!(
                    "found \"{}\", expected one of {}",
                    self.kind,
                    names.join(", ")
                ),
            )
        })?;
        require_positive(o, "fuel.tank_l", self.tank_l)?;
        Ok((fuel, self.tank_l * fuel.density_kg_per_l))
    }
}

/// The conventional drive of its three sections, checked.
pub(crate) fn build(
    o: &str,
    engine: &EngineFile,
    transmission: &TransmissionFile,
    fuel: &FuelFile,
    driveline: &Driveline,
) -> Result<Conventional> {
    let e = engine.build(o)?;
    fraction(
        o,
        "engine.alternator_efficiency",
        engine.alternator_efficiency,
        false,
    )?;
    let gearbox = transmission.build(o, &e, driveline)?;
    let (fuel, tank_kg) = fuel.build(o)?;
    let warmup = engine.warmup(o)?;
    Ok(Conventional {
        engine: e,
        gearbox,
        fuel,
        tank_kg,
        alternator_efficiency: engine.alternator_efficiency,
        warmup,
    })
}
