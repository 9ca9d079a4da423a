//! The vehicle file's `[thermal]` section: the lumped pack, the cabin and the HVAC that a run at
//! an ambient temperature steps (`run::thermal`). A vehicle without it runs at one implicit
//! temperature, as the isothermal runs always have.

use crate::keys::schema::section;

use crate::error::{require_non_negative, require_positive, Error, Result};
use crate::files::check::optional_positive;
use crate::table::Table1;
use crate::thermal::model::{Cabin, Coolant, HeatSource, Hvac, PackConditioning, PackThermal};

/// The thermal model a run at an ambient temperature steps.
#[derive(Debug, Clone, PartialEq)]
pub struct ThermalModel {
    /// The thermal step, s: the pack's resistances and the HVAC's power are held over it.
    pub step_s: f64,
    /// The pack.
    pub pack: PackThermal,
    /// The coolant loop, where the file gives one (`[thermal.coolant]`).
    pub coolant: Option<Coolant>,
    /// The pack's heater and chiller, where the file gives either a capacity.
    pub conditioning: Option<PackConditioning>,
    /// The pack's charge (regeneration) power limit over its temperature (°C → W), where the
    /// file gives one: a run takes the lesser of it and `[battery]`'s limit.
    pub charge_limit_w: Option<Table1>,
    /// The cabin.
    pub cabin: Cabin,
    /// Heat into the cabin from the sun and the occupants, W.
    pub cabin_other_heat_w: f64,
    /// The HVAC.
    pub hvac: Hvac,
}

// The values of the keys' examples are FASTSim 3.1.0's thermal 2020 Bolt's.
section! {
    /// `[thermal]`: stepped by a run at an ambient temperature (`--ambient-c`).
    #[derive(Debug, Clone)]
    pub(crate) struct ThermalFile, defaults ThermalFileDefaults {
        step_s: f64 => (default 60.0) ["s", "> 0", Some((0.1, 600.0)), "the thermal step: the pack's resistances and the HVAC's power are held over it (a cycle step at least)", Commented("60.0")];
        pack: PackFile => (section) [];
        cabin: CabinFile => (section) [];
        coolant: CoolantFile => (section optional) [];
        hvac: HvacFile => (section) [];
    }
}

section! {
    /// `[thermal.pack]`: the lumped pack and its conditioning.
    #[derive(Debug, Clone)]
    struct PackFile, defaults PackFileDefaults {
        heat_capacity_j_per_k: f64 => (required) ["J/K", "> 0", Some((1e4, 2e6)), "the pack's heat capacity (cell mass × specific heat, with its structure)", Commented("193522.0")];
        conductance_to_ambient_w_per_k: f64 => (required) ["W/K", "≥ 0", Some((0.0, 500.0)), "the pack's conductance to ambient", Commented("58.28")];
        conductance_to_cabin_w_per_k: f64 => (default 0.0) ["W/K", "≥ 0", Some((0.0, 100.0)), "the pack's conductance to the cabin", Commented("1.208")];
        activation_energy_j_per_mol: f64 => (default 0.0) ["J/mol", "≥ 0", Some((0.0, 100_000.0)), "the Arrhenius activation energy of the pack's resistances, from the cells' data (0: the resistances do not change with temperature)", Commented("0.0")];
        reference_c: f64 => (default 25.0) ["°C", "-100 to 100", None, "the temperature at which [battery] gives the resistances", Commented("25.0")];
        charge_limit_c: Vec<f64> => (optional "no limit by temperature") ["°C", "rising, -100 to 100", None, "the temperatures of the pack's charge (regeneration) power limit", Commented("[-10.0, 0.0, 10.0, 25.0]")];
        charge_limit_kw: Vec<f64> => (optional "with charge_limit_c") ["kW", "≥ 0, one per charge_limit_c", None, "the pack's charge power limit at each charge_limit_c (held beyond the ends; the lesser of it and battery.max_charge_power_kw holds)", Commented("[10.0, 30.0, 80.0, 150.0]")];
        heater_capacity_w: f64 => (default 0.0) ["W", "≥ 0", Some((0.0, 20_000.0)), "the pack heater's most heat (a resistance; 0: none), on while the key is", Commented("0.0")];
        heater_set_point_c: f64 => (optional "needed with heater_capacity_w above 0") ["°C", "-100 to 100, below chiller_set_point_c", None, "the heater keeps the pack at or above it", Commented("5.0")];
        chiller_capacity_w: f64 => (default 0.0) ["W", "≥ 0", Some((0.0, 20_000.0)), "the pack chiller's most heat taken (0: none)", Commented("0.0")];
        chiller_set_point_c: f64 => (optional "needed with chiller_capacity_w above 0") ["°C", "-100 to 100", None, "the chiller keeps the pack at or below it", Commented("35.0")];
        chiller_cop: f64 => (optional "needed with chiller_capacity_w above 0") ["", "> 0", Some((0.5, 10.0)), "heat the chiller takes per electrical watt", Commented("3.0")];
    }
}

section! {
    /// `[thermal.cabin]`: the cabin's air and trim, and its shell.
    #[derive(Debug, Clone)]
    struct CabinFile, defaults CabinFileDefaults {
        heat_capacity_j_per_k: f64 => (required) ["J/K", "> 0", Some((1e4, 1e6)), "the cabin's heat capacity (air, seats, trim)", Commented("74366.5")];
        shell_w_per_m2_k: f64 => (required) ["W/(m²·K)", "> 0", Some((0.5, 50.0)), "the shell's heat transfer coefficient (glass, panels), in series with the outer film", Commented("15.03")];
        film_at_rest_w_per_m2_k: f64 => (required) ["W/(m²·K)", "> 0", Some((1.0, 500.0)), "the outer film's coefficient at rest (free convection; forced convection at speed is a flat plate's)", Commented("234.8")];
        length_m: f64 => (required) ["m", "> 0", Some((1.0, 20.0)), "the cabin's length along the flow, for the film at speed", Commented("5.703")];
        area_m2: f64 => (required) ["m²", "> 0", Some((1.0, 60.0)), "the area the cabin exchanges heat with ambient through", Commented("10.07")];
        fresh_air_kg_per_s: f64 => (default 0.0) ["kg/s", "≥ 0", Some((0.0, 0.2)), "outside air the HVAC draws through the cabin while it runs (the rest recirculated): a load ṁ·c_p·(cabin − ambient)", Commented("0.02")];
        other_heat_w: f64 => (default 0.0) ["W", "≥ 0", Some((0.0, 2_000.0)), "heat into the cabin from the sun and the occupants", Commented("0.0")];
    }
}

section! {
    /// `[thermal.coolant]`: the drive's coolant loop, heated by the motors' and inverters'
    /// losses (no loop where the section is left out).
    #[derive(Debug, Clone)]
    struct CoolantFile, defaults CoolantFileDefaults {
        heat_capacity_j_per_k: f64 => (required) ["J/K", "> 0", Some((1e3, 1e6)), "the coolant loop's heat capacity (coolant, drive units, pump), heated by the motors' and inverters' losses", Commented("40000.0")];
        conductance_to_pack_w_per_k: f64 => (required) ["W/K", "≥ 0", Some((0.0, 500.0)), "the loop's conductance to the pack (its cold plate)", Commented("30.0")];
        radiator_w_per_k: f64 => (required) ["W/K", "≥ 0", Some((0.0, 2_000.0)), "the radiator's conductance to ambient", Commented("70.0")];
    }
}

section! {
    /// `[thermal.hvac]`: the cabin's heating and cooling.
    #[derive(Debug, Clone)]
    struct HvacFile, defaults HvacFileDefaults {
        set_point_c: f64 => (default 22.0) ["°C", "-100 to 100", Some((15.0, 30.0)), "the cabin's set point", Commented("22.0")];
        heater: String => (default "resistance".to_string(), shown "\"resistance\"") ["", "\"resistance\" or \"heat_pump\"", None, "what heats the cabin: a resistance (PTC) heater, or a heat pump backed by one", Commented("\"resistance\"")];
        heating_capacity_w: f64 => (required) ["W", "≥ 0", Some((0.0, 20_000.0)), "the most heat into the cabin", Commented("15000.0")];
        cooling_capacity_w: f64 => (default 0.0) ["W", "≥ 0", Some((0.0, 20_000.0)), "the most heat the A/C takes out (0: none)", Commented("5000.0")];
        cooling_fraction_of_carnot: f64 => (optional "needed with cooling_capacity_w above 0") ["", "more than 0, at most 1", Some((0.05, 0.7)), "the A/C's COP as a fraction of Carnot's", Commented("0.1673")];
        heat_pump_fraction_of_carnot: f64 => (optional "needed with heater = \"heat_pump\"") ["", "more than 0, at most 1", Some((0.05, 0.7)), "the heat pump's COP as a fraction of Carnot's (cabin over ambient)", Commented("0.3")];
        heat_pump_capacity_w: f64 => (optional "needed with heater = \"heat_pump\"") ["W", "> 0", Some((500.0, 15_000.0)), "the most heat the heat pump gives; the resistance heater gives the rest", Commented("5000.0")];
        heat_pump_min_ambient_c: f64 => (optional "needed with heater = \"heat_pump\"") ["°C", "-100 to 100", None, "below this ambient the heat pump is off", Commented("-10.0")];
        cop_max: f64 => (default 10.0) ["", "≥ 1", Some((1.0, 20.0)), "the highest COP either way (Carnot's grows without bound as the temperatures meet)", Commented("10.0")];
    }
}

impl ThermalFile {
    pub(crate) fn build(&self, o: &str) -> Result<ThermalModel> {
        require_positive(o, "thermal.step_s", self.step_s)?;
        let p = &self.pack;
        require_positive(
            o,
            "thermal.pack.heat_capacity_j_per_k",
            p.heat_capacity_j_per_k,
        )?;
        for (key, v) in [
            (
                "thermal.pack.conductance_to_ambient_w_per_k",
                p.conductance_to_ambient_w_per_k,
            ),
            (
                "thermal.pack.conductance_to_cabin_w_per_k",
                p.conductance_to_cabin_w_per_k,
            ),
            (
                "thermal.pack.activation_energy_j_per_mol",
                p.activation_energy_j_per_mol,
            ),
        ] {
            require_non_negative(o, key, v)?;
        }
        celsius(o, "thermal.pack.reference_c", p.reference_c)?;
        let charge_limit_w = match (&p.charge_limit_c, &p.charge_limit_kw) {
            (None, None) => None,
            (Some(_), None) => {
                return Err(Error::invalid(
                    o,
                    "thermal.pack.charge_limit_kw",
                    "is needed with charge_limit_c",
                ))
            }
            (None, Some(_)) => {
                return Err(Error::invalid(
                    o,
                    "thermal.pack.charge_limit_c",
                    "is needed with charge_limit_kw",
                ))
            }
            (Some(t), Some(kw)) => {
                for &v in t {
                    celsius(o, "thermal.pack.charge_limit_c", v)?;
                }
                for &v in kw {
                    require_non_negative(o, "thermal.pack.charge_limit_kw", v)?;
                }
                Some(Table1::new(
                    o,
                    "thermal.pack.charge_limit_c",
                    "thermal.pack.charge_limit_kw",
                    t.clone(),
                    kw.iter().map(|kw| kw * 1e3).collect(),
                )?)
            }
        };
        let conditioning = conditioning(o, p)?;
        let coolant = match &self.coolant {
            None => None,
            Some(k) => {
                require_positive(
                    o,
                    "thermal.coolant.heat_capacity_j_per_k",
                    k.heat_capacity_j_per_k,
                )?;
                require_non_negative(
                    o,
                    "thermal.coolant.conductance_to_pack_w_per_k",
                    k.conductance_to_pack_w_per_k,
                )?;
                require_non_negative(o, "thermal.coolant.radiator_w_per_k", k.radiator_w_per_k)?;
                Some(Coolant {
                    heat_capacity_j_per_k: k.heat_capacity_j_per_k,
                    conductance_to_pack_w_per_k: k.conductance_to_pack_w_per_k,
                    radiator_w_per_k: k.radiator_w_per_k,
                })
            }
        };
        let c = &self.cabin;
        for (key, v) in [
            (
                "thermal.cabin.heat_capacity_j_per_k",
                c.heat_capacity_j_per_k,
            ),
            ("thermal.cabin.shell_w_per_m2_k", c.shell_w_per_m2_k),
            (
                "thermal.cabin.film_at_rest_w_per_m2_k",
                c.film_at_rest_w_per_m2_k,
            ),
            ("thermal.cabin.length_m", c.length_m),
            ("thermal.cabin.area_m2", c.area_m2),
        ] {
            require_positive(o, key, v)?;
        }
        let h = &self.hvac;
        celsius(o, "thermal.hvac.set_point_c", h.set_point_c)?;
        require_non_negative(o, "thermal.hvac.heating_capacity_w", h.heating_capacity_w)?;
        require_non_negative(o, "thermal.hvac.cooling_capacity_w", h.cooling_capacity_w)?;
        if !(h.cop_max.is_finite() && h.cop_max >= 1.0) {
            return Err(Error::invalid(
                o,
                "thermal.hvac.cop_max",
                format!("found {}, expected a COP of at least 1", h.cop_max),
            ));
        }
        let cooling = match (h.cooling_capacity_w > 0.0, h.cooling_fraction_of_carnot) {
            (true, None) => {
                return Err(Error::invalid(
                    o,
                    "thermal.hvac.cooling_fraction_of_carnot",
                    "is needed with a cooling_capacity_w above 0",
                ))
            }
            (_, Some(f)) => fraction_of_carnot(o, "thermal.hvac.cooling_fraction_of_carnot", f)?,
            (false, None) => 0.0,
        };
        let heat_pump_keys = [
            (
                "thermal.hvac.heat_pump_fraction_of_carnot",
                h.heat_pump_fraction_of_carnot,
            ),
            ("thermal.hvac.heat_pump_capacity_w", h.heat_pump_capacity_w),
            (
                "thermal.hvac.heat_pump_min_ambient_c",
                h.heat_pump_min_ambient_c,
            ),
        ];
        let source = match h.heater.as_str() {
            "resistance" => {
                if let Some((key, _)) = heat_pump_keys.iter().find(|(_, v)| v.is_some()) {
                    return Err(Error::invalid(o, key, "applies to heater = \"heat_pump\""));
                }
                HeatSource::Resistance
            }
            "heat_pump" => {
                if let Some((key, _)) = heat_pump_keys.iter().find(|(_, v)| v.is_none()) {
                    return Err(Error::invalid(
                        o,
                        key,
                        "is needed with heater = \"heat_pump\"",
                    ));
                }
                let capacity_w = optional_positive(
                    o,
                    "thermal.hvac.heat_pump_capacity_w",
                    h.heat_pump_capacity_w,
                )?;
                let min_ambient_c = h.heat_pump_min_ambient_c.unwrap_or(0.0);
                celsius(o, "thermal.hvac.heat_pump_min_ambient_c", min_ambient_c)?;
                HeatSource::HeatPump {
                    fraction_of_carnot: fraction_of_carnot(
                        o,
                        "thermal.hvac.heat_pump_fraction_of_carnot",
                        h.heat_pump_fraction_of_carnot.unwrap_or(0.0),
                    )?,
                    capacity_w,
                    min_ambient_c,
                }
            }
            other => {
                return Err(Error::invalid(
                    o,
                    "thermal.hvac.heater",
                    format!("found \"{other}\", expected \"resistance\" or \"heat_pump\""),
                ))
            }
        };
        require_non_negative(o, "thermal.cabin.other_heat_w", c.other_heat_w)?;
        require_non_negative(o, "thermal.cabin.fresh_air_kg_per_s", c.fresh_air_kg_per_s)?;
        Ok(ThermalModel {
            step_s: self.step_s,
            pack: PackThermal {
                heat_capacity_j_per_k: p.heat_capacity_j_per_k,
                conductance_to_ambient_w_per_k: p.conductance_to_ambient_w_per_k,
                conductance_to_cabin_w_per_k: p.conductance_to_cabin_w_per_k,
                activation_energy_j_per_mol: p.activation_energy_j_per_mol,
                reference_c: p.reference_c,
            },
            charge_limit_w,
            conditioning,
            coolant,
            cabin: Cabin {
                heat_capacity_j_per_k: c.heat_capacity_j_per_k,
                shell_w_per_m2_k: c.shell_w_per_m2_k,
                film_at_rest_w_per_m2_k: c.film_at_rest_w_per_m2_k,
                length_m: c.length_m,
                area_m2: c.area_m2,
                fresh_air_kg_per_s: c.fresh_air_kg_per_s,
            },
            cabin_other_heat_w: c.other_heat_w,
            hvac: Hvac {
                set_point_c: h.set_point_c,
                heating_capacity_w: h.heating_capacity_w,
                cooling_capacity_w: h.cooling_capacity_w,
                source,
                cooling_fraction_of_carnot: cooling,
                cop_max: h.cop_max,
            },
        })
    }
}

/// The pack's heater and chiller: each set point and the chiller's COP needed where its capacity
/// is above 0, and refused where it is 0.
fn conditioning(o: &str, p: &PackFile) -> Result<Option<PackConditioning>> {
    let part = |capacity: f64, keys: &[(&str, Option<f64>)], name: &str| -> Result<bool> {
        require_non_negative(o, &format!("thermal.pack.{name}_capacity_w"), capacity)?;
        for &(key, v) in keys {
            match (capacity > 0.0, v) {
                (true, None) => {
                    return Err(Error::invalid(
                        o,
                        key,
                        format!("is needed with a {name}_capacity_w above 0"),
                    ))
                }
                (false, Some(_)) => {
                    return Err(Error::invalid(
                        o,
                        key,
                        format!("applies to a {name} (a {name}_capacity_w above 0)"),
                    ))
                }
                _ => {}
            }
        }
        Ok(capacity > 0.0)
    };
    let heater = part(
        p.heater_capacity_w,
        &[("thermal.pack.heater_set_point_c", p.heater_set_point_c)],
        "heater",
    )?;
    let chiller = part(
        p.chiller_capacity_w,
        &[
            ("thermal.pack.chiller_set_point_c", p.chiller_set_point_c),
            ("thermal.pack.chiller_cop", p.chiller_cop),
        ],
        "chiller",
    )?;
    if !(heater || chiller) {
        return Ok(None);
    }
    let heat_at = p.heater_set_point_c.unwrap_or(-100.0);
    let cool_at = p.chiller_set_point_c.unwrap_or(100.0);
    celsius(o, "thermal.pack.heater_set_point_c", heat_at)?;
    celsius(o, "thermal.pack.chiller_set_point_c", cool_at)?;
    if heat_at >= cool_at {
        return Err(Error::invalid(
            o,
            "thermal.pack.chiller_set_point_c",
            format!("found {cool_at} °C, expected above the heater's set point, {heat_at} °C"),
        ));
    }
    let cop = p.chiller_cop.unwrap_or(1.0);
    if !(cop.is_finite() && cop > 0.0) {
        return Err(Error::invalid(
            o,
            "thermal.pack.chiller_cop",
            format!("found {cop}, expected a COP above 0"),
        ));
    }
    Ok(Some(PackConditioning {
        heater_capacity_w: p.heater_capacity_w,
        heater_set_point_c: heat_at,
        chiller_capacity_w: p.chiller_capacity_w,
        chiller_set_point_c: cool_at,
        chiller_cop: cop,
    }))
}

/// A temperature of the range a vehicle sees, °C.
pub(crate) fn celsius(origin: &str, key: &str, v: f64) -> Result<()> {
    if v.is_finite() && (-100.0..=100.0).contains(&v) {
        Ok(())
    } else {
        Err(Error::invalid(
            origin,
            key,
            format!("found {v}, expected a temperature from -100 to 100 °C"),
        ))
    }
}

fn fraction_of_carnot(origin: &str, key: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 && v <= 1.0 {
        Ok(v)
    } else {
        Err(Error::invalid(
            origin,
            key,
            format!("found {v}, expected a fraction of the Carnot COP, more than 0 and at most 1"),
        ))
    }
}
