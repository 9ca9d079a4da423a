//! The sizing file (TOML): a base vehicle, the requirements a design must meet, the design
//! variables with their bounds, how the mass follows them, and what to minimise.
//!
//! ```toml
//! vehicle = "../vehicles/chevrolet-bolt-ev-2017.toml"   # relative to this file
//! objective = "mass"          # or "cost", "consumption" (on objective_cycle), or "pareto"
//! # pareto = ["mass", "range"] # with objective = "pareto": two of mass, cost, consumption, range
//!
//! [requirements]              # any of them
//! range_km = 300.0
//! range_cycle = "udds"
//! range_basis = "unadjusted"  # or "label" (0.7 times the unadjusted range)
//! zero_to_100_kmh_max_s = 8.0
//! top_speed_min_kmh = 150.0
//! grade_pct = 30.0            # held for 10 s at grade_speed_kmh
//! grade_speed_kmh = 10.0
//! max_mass_kg = 1900.0
//! follow_cycle = "us06"       # followed forward-facing within the EPA's ±2 mph / ±1 s band
//! battery_power_margin_pct = 10.0  # the pack's 10 s power when empty over the drive's peak
//!
//! [[variable]]
//! key = "battery.cells_parallel"
//! min = 2
//! max = 6
//! step = 1                    # discrete; without a step the variable is continuous
//!
//! [mass_model]                # mass_key = glider + Σ kg_per_unit × key, compounded
//! glider_kg = 1000.0
//! compounding = 0.1           # secondary mass (structure, brakes) per kg of vehicle
//! [[mass_model.per_unit]]
//! key = "battery.cells_parallel"
//! kg_per_unit = 110.0
//!
//! [energy_management]         # a second stage over control keys at the chosen size
//! cycle = "udds"
//! [[energy_management.variable]]
//! key = "brakes.regen_full_speed_kmh"
//! min = 5.0
//! max = 20.0
//! ```

use std::path::{Path, PathBuf};
use std::sync::LazyLock;

use crate::keys::schema::{section, Schema};
use crate::keys::{Key, Reader};

use super::objective::Objective;
pub(super) use super::variable::variables;
pub use super::variable::Variable;
use crate::error::{Error, Result};

section! {
    /// A sizing file, as written.
    #[derive(Debug)]
    struct SizingFile, defaults SizingFileDefaults {
        vehicle: PathBuf => (required) ["", "a vehicle file's path, relative to this file", None, "the base vehicle: every key the variables and the mass model do not set", Set("\"vehicle.toml\"")];
        objective: String => (default "mass".to_string(), shown "\"mass\"") ["", "\"mass\", \"cost\", \"consumption\" or \"pareto\"", None, "what the search minimises (consumption: battery Wh/km on objective_cycle; pareto: the front over the two criteria of `pareto`, its knee chosen)", Set("\"mass\"")];
        objective_cycle: String => (optional "with a consumption objective only") ["", "a built-in cycle or a CSV path", None, "the cycle of a consumption objective (or Pareto axis)", Commented("\"udds\"")];
        pareto: Vec<String> => (optional "with objective = \"pareto\" only") ["", "two different of \"mass\", \"cost\", \"consumption\", \"range\"", None, "the front's two criteria (range: the range requirement's, maximised)", Commented("[\"mass\", \"range\"]")];
        levels: usize => (default 9) ["", "2 to 65", None, "a continuous variable's values on the search's grid (a Pareto front's resolution)", Commented("9")];
        requirements: RequirementsFile => (section default) [];
        variables as "variable": VariableFile => (sections default) [];
        mass_model: MassFile => (section) [];
        cost: CostFile => (sections default) [];
        energy_management: super::control::ControlFile => (section optional) [];
    }
}

section! {
    /// `[requirements]`: what every design must meet.
    #[derive(Debug)]
    struct RequirementsFile, defaults RequirementsFileDefaults {
        range_km: f64 => (optional "no range asked for") ["km", "> 0", None, "the least range on range_cycle", Set("500.0")];
        range_cycle: String => (optional "with range_km only; then required") ["", "a built-in cycle or a CSV path", None, "the range's cycle, driven from full to the bottom of the window", Set("\"udds\"")];
        range_basis: String => (given_or "unadjusted".to_string(), shown "\"unadjusted\"") ["", "\"unadjusted\" or \"label\"", None, "the range as `evsim run` reports it, or the label's (0.7 times it)", Commented("\"label\"")];
        zero_to_100_kmh_max_s: f64 => (optional "not asked for") ["s", "> 0", None, "the longest 0-100 km/h at full throttle", Set("6.0")];
        top_speed_min_kmh: f64 => (optional "not asked for") ["km/h", "> 0", None, "the lowest top speed", Commented("180.0")];
        grade_pct: f64 => (optional "not asked for") ["%", "> 0; with grade_speed_kmh", None, "a grade held for 10 s at grade_speed_kmh", Commented("30.0")];
        grade_speed_kmh: f64 => (optional "with grade_pct only; then required") ["km/h", "> 0", None, "the speed the grade is held at", Commented("10.0")];
        max_mass_kg: f64 => (optional "no limit") ["kg", "> 0", None, "the heaviest design", Commented("2100.0")];
        follow_cycle: String => (optional "not asked for") ["", "a built-in cycle or a CSV path", None, "a cycle followed forward-facing (the default driver, 0.1 s) within the EPA's ±2 mph band", Commented("\"us06\"")];
        battery_power_margin_pct: f64 => (optional "not asked for") ["%", "above -100", None, "the least margin of the pack's 10 s power at the bottom of its window (soc_min) over the most the drive draws at full torque", Commented("10.0")];
    }
}

section! {
    /// A `[[variable]]`: a design variable and its bounds.
    #[derive(Debug)]
    pub(super) struct VariableFile, defaults VariableFileDefaults {
        pub(super) key: String => (required) ["", "a numeric key of the base vehicle (`evsim keys vehicle`), not the mass model's key", None, "a design variable ([[variable]], once per key)", Set("\"battery.cells_parallel\"")];
        pub(super) min: f64 => (required) ["", "finite, below max", None, "its lowest value (in the key's unit)", Set("30")];
        pub(super) max: f64 => (required) ["", "finite", None, "its highest value", Set("60")];
        pub(super) step: f64 => (optional "continuous") ["", "> 0, within the bounds", None, "a discrete variable's step (values min + k·step)", Set("2")];
    }
}

section! {
    /// `[mass_model]`: the design's mass from its sizes.
    #[derive(Debug)]
    struct MassFile, defaults MassFileDefaults {
        mass_key: String => (default "body.mass_kg".to_string(), shown "\"body.mass_kg\"") ["", "a numeric vehicle key", None, "the key the design's mass is written to", Commented("\"body.mass_kg\"")];
        glider_kg: f64 => (required) ["kg", "> 0", None, "everything the variables do not size (body, interior, driver and load as tested)", Set("1250.0")];
        compounding: f64 => (default 0.0) ["", "0 to 0.9", None, "secondary mass (structure, suspension, brakes) per kg of the vehicle: the mass is the fixed point of m = glider + Σ terms + compounding·m", Set("0.1")];
        per_unit: MassTermFile => (sections default) [];
    }
}

section! {
    /// A `[[mass_model.per_unit]]` term.
    #[derive(Debug)]
    struct MassTermFile, defaults MassTermFileDefaults {
        key: String => (required) ["", "a variable's key or a numeric key of the base vehicle", None, "a mass term ([[mass_model.per_unit]])", Set("\"battery.cells_parallel\"")];
        kg_per_unit: f64 => (required) ["kg", "≥ 0", None, "kg per unit of the key's value", Set("10.4")];
    }
}

section! {
    /// A `[[cost]]` term.
    #[derive(Debug)]
    struct CostFile, defaults CostFileDefaults {
        key: String => (required) ["", "a variable's key or a numeric key of the base vehicle", None, "a cost term ([[cost]]; with a cost objective or axis only)", Commented("\"battery.cells_parallel\"")];
        per_unit: f64 => (required) ["", "≥ 0", None, "cost per unit of the key's value", Commented("1400.0")];
    }
}

/// The sizing file's keys as its reader takes them.
pub(crate) fn reader() -> Reader {
    static KEYS: LazyLock<Vec<Key>> = LazyLock::new(|| {
        let mut keys = Vec::new();
        SizingFile::keys("", &mut keys);
        keys
    });
    Reader::every_key("sizing", &KEYS)
}

/// How the range requirement counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RangeBasis {
    /// The range `evsim run` reports (`range_km`).
    Unadjusted,
    /// The label's: 0.7 times the unadjusted range.
    Label,
}

/// What a design must meet; each `None` is not asked for.
#[derive(Debug, Clone, PartialEq)]
pub struct Requirements {
    /// Range, km, on `range_cycle`, counted by `range_basis`.
    pub range_km: Option<f64>,
    /// The range's cycle (a built-in name or a CSV path).
    pub range_cycle: String,
    /// How the range counts.
    pub range_basis: RangeBasis,
    /// The longest 0-100 km/h, s.
    pub zero_to_100_kmh_max_s: Option<f64>,
    /// The lowest top speed, km/h.
    pub top_speed_min_kmh: Option<f64>,
    /// A grade held for 10 s (%, at km/h).
    pub grade: Option<(f64, f64)>,
    /// The heaviest design, kg.
    pub max_mass_kg: Option<f64>,
    /// A cycle the design follows forward-facing (the default driver, 0.1 s) within the EPA's
    /// speed tolerance (a built-in name or a CSV path).
    pub follow_cycle: Option<String>,
    /// The least margin, %, of the pack's power over a 10 s pulse at the bottom of its window
    /// (`soc_min`) over the most the drive draws at full torque anywhere on its speed range.
    pub battery_power_margin_pct: Option<f64>,
}

/// A term `per_unit × key` (kg, or cost).
#[derive(Debug, Clone, PartialEq)]
pub struct PerUnit {
    /// The key whose value it multiplies.
    pub key: String,
    /// Per unit of the key's value.
    pub per_unit: f64,
}

/// How the design's mass follows its components: `m = glider + Σ terms + compounding · m`.
#[derive(Debug, Clone, PartialEq)]
pub struct MassModel {
    /// The key the mass is written to.
    pub mass_key: String,
    /// Everything the variables do not size, kg.
    pub glider_kg: f64,
    /// Secondary mass (structure, suspension, brakes) per kg of the vehicle, below 1.
    pub compounding: f64,
    /// kg per unit of each key.
    pub terms: Vec<PerUnit>,
}

/// A sizing specification, read and checked.
#[derive(Debug, Clone)]
pub struct SizingSpec {
    /// Where it came from.
    pub origin: String,
    /// The base vehicle's file and text.
    pub vehicle_file: PathBuf,
    /// The base vehicle's text.
    pub vehicle_text: String,
    /// What to minimise.
    pub objective: Objective,
    /// What to meet.
    pub requirements: Requirements,
    /// The design variables.
    pub variables: Vec<Variable>,
    /// How the mass follows them.
    pub mass: MassModel,
    /// A continuous variable's values on the first grid.
    pub levels: usize,
    /// The second stage over control keys at the chosen size, if asked for.
    pub energy_management: Option<super::control::EnergyManagement>,
}

impl SizingSpec {
    /// Reads a sizing file and its base vehicle.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = crate::error::read_text(path)?;
        Self::from_toml_str(&path.display().to_string(), &text, path.parent())
    }

    /// Parses a sizing file; relative paths are resolved against `base_dir`.
    pub fn from_toml_str(origin: &str, text: &str, base_dir: Option<&Path>) -> Result<Self> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let f: SizingFile = toml::from_str(text).map_err(|e| {
            let error = Error::toml(origin, &e);
            crate::keys::text_or_missing(reader(), origin, text, error)
        })?;
        let bad = |key: &str, m: String| Error::invalid(origin, key, m);
        let vehicle_file = match base_dir {
            Some(d) if f.vehicle.is_relative() => d.join(&f.vehicle),
            _ => f.vehicle.clone(),
        };
        let vehicle_text = crate::error::read_text(&vehicle_file)?;
        let r = &f.requirements;
        let positive = |key: &str, v: Option<f64>| -> Result<Option<f64>> {
            match v {
                Some(x) if !(x.is_finite() && x > 0.0) => {
                    Err(bad(key, format!("found {x}, expected a positive number")))
                }
                v => Ok(v),
            }
        };
        let basis = r
            .range_basis
            .clone()
            .unwrap_or_else(RequirementsFileDefaults::range_basis);
        let range_basis = match basis.as_str() {
            "unadjusted" => RangeBasis::Unadjusted,
            "label" => RangeBasis::Label,
            o => {
                return Err(bad(
                    "requirements.range_basis",
                    format!("found \"{o}\", expected \"unadjusted\" or \"label\""),
                ))
            }
        };
        let range_km = positive("requirements.range_km", r.range_km)?;
        if range_km.is_none() && (r.range_cycle.is_some() || r.range_basis.is_some()) {
            return Err(bad(
                "requirements.range_cycle",
                "applies with requirements.range_km".into(),
            ));
        }
        let range_cycle = match (range_km, &r.range_cycle) {
            (Some(_), None) => {
                return Err(bad(
                    "requirements.range_cycle",
                    "is needed with range_km (a built-in name, `evsim cycles`, or a CSV path)"
                        .into(),
                ))
            }
            (_, c) => c.clone().unwrap_or_default(),
        };
        let grade = match (r.grade_pct, r.grade_speed_kmh) {
            (None, None) => None,
            (Some(g), Some(v)) => {
                positive("requirements.grade_pct", Some(g))?;
                positive("requirements.grade_speed_kmh", Some(v))?;
                Some((g, v))
            }
            (Some(_), None) => {
                return Err(bad(
                    "requirements.grade_speed_kmh",
                    "is needed with grade_pct".into(),
                ))
            }
            (None, Some(_)) => {
                return Err(bad(
                    "requirements.grade_pct",
                    "is needed with grade_speed_kmh".into(),
                ))
            }
        };
        let requirements = Requirements {
            range_km,
            range_cycle,
            range_basis,
            zero_to_100_kmh_max_s: positive(
                "requirements.zero_to_100_kmh_max_s",
                r.zero_to_100_kmh_max_s,
            )?,
            top_speed_min_kmh: positive("requirements.top_speed_min_kmh", r.top_speed_min_kmh)?,
            grade,
            max_mass_kg: positive("requirements.max_mass_kg", r.max_mass_kg)?,
            follow_cycle: r.follow_cycle.clone(),
            battery_power_margin_pct: match r.battery_power_margin_pct {
                Some(m) if !(m.is_finite() && m > -100.0) => {
                    return Err(bad(
                        "requirements.battery_power_margin_pct",
                        format!("found {m}, expected a margin above -100 %"),
                    ))
                }
                m => m,
            },
        };
        let asks = [
            requirements.range_km.is_some(),
            requirements.zero_to_100_kmh_max_s.is_some(),
            requirements.top_speed_min_kmh.is_some(),
            requirements.grade.is_some(),
            requirements.follow_cycle.is_some(),
            requirements.battery_power_margin_pct.is_some(),
        ];
        if !asks.contains(&true) {
            return Err(bad(
                "requirements",
                "asks for nothing a design must do: give range_km, zero_to_100_kmh_max_s, top_speed_min_kmh, grade_pct, follow_cycle or battery_power_margin_pct".into(),
            ));
        }
        if f.variables.is_empty() {
            return Err(bad(
                "variable",
                "none given: at least one [[variable]]".into(),
            ));
        }
        let variables = variables(
            origin,
            "variable",
            &f.variables,
            &[f.mass_model.mass_key.as_str()],
        )?;
        let terms = |entries: Vec<(&String, f64)>, what: &str| -> Result<Vec<PerUnit>> {
            entries
                .into_iter()
                .enumerate()
                .map(|(k, (key, per_unit))| {
                    let at = format!("{what}[{k}] ({key})");
                    if per_unit.is_finite() && per_unit >= 0.0 {
                        Ok(PerUnit {
                            key: key.clone(),
                            per_unit,
                        })
                    } else {
                        Err(bad(
                            &at,
                            format!("found {per_unit}, expected a per-unit value of at least 0"),
                        ))
                    }
                })
                .collect()
        };
        let m = &f.mass_model;
        if !(m.glider_kg.is_finite() && m.glider_kg > 0.0) {
            return Err(bad(
                "mass_model.glider_kg",
                format!("found {}, expected a positive mass", m.glider_kg),
            ));
        }
        if !(m.compounding.is_finite() && (0.0..0.9).contains(&m.compounding)) {
            return Err(bad(
                "mass_model.compounding",
                format!(
                    "found {}, expected 0 to 0.9 (kg of secondary mass per kg)",
                    m.compounding
                ),
            ));
        }
        let mass = MassModel {
            mass_key: m.mass_key.clone(),
            glider_kg: m.glider_kg,
            compounding: m.compounding,
            terms: terms(
                m.per_unit.iter().map(|t| (&t.key, t.kg_per_unit)).collect(),
                "mass_model.per_unit",
            )?,
        };
        let objective = super::objective::parse(
            origin,
            super::objective::ObjectiveFile {
                objective: &f.objective,
                objective_cycle: f.objective_cycle.as_deref(),
                pareto: f.pareto.as_deref(),
                cost: terms(
                    f.cost.iter().map(|c| (&c.key, c.per_unit)).collect(),
                    "cost",
                )?,
                has_range: requirements.range_km.is_some(),
            },
        )?;
        if f.levels < 2 || f.levels > 65 {
            return Err(bad(
                "levels",
                format!("found {}, expected 2 to 65", f.levels),
            ));
        }
        Self {
            origin: origin.to_string(),
            vehicle_file,
            vehicle_text,
            objective,
            requirements,
            variables,
            mass,
            levels: f.levels,
            energy_management: None,
        }
        .with_control(f.energy_management.as_ref())
    }
}
