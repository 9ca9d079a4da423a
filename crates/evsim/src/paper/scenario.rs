//! Scenario files (TOML): what to simulate and how. Keys carry their units; unknown keys are
//! errors. Any key can be overridden with `key.path=value` assignments (the CLI's `--set`).

use std::path::{Path, PathBuf};
use std::sync::LazyLock;

use crate::keys::schema::{section, Schema};
use crate::keys::{Key, Reader};

use super::PaperBattery;
use super::{PaperModel, PaperReference, RunOptions};
use crate::components::DcMotor;
use crate::control::PiGain;
use crate::cycle::TorqueCycle;
use crate::error::{Error, Result};
use crate::files::path::{apply_override, get_value, set_value};

/// The paper scenario shipped with evsim (`scenarios/paper.toml`).
pub const PAPER_TOML: &str = include_str!("../../../../scenarios/paper.toml");

/// The name the embedded paper scenario goes by in messages.
pub const PAPER_ORIGIN: &str = "<embedded scenarios/paper.toml>";

section! {
    /// A scenario file, as written.
    #[derive(Debug, Clone)]
    struct ScenarioFile, defaults ScenarioFileDefaults {
        name: String => (optional "the file's stem") ["", "text", None, "the scenario's name, in outputs", Set("\"My DC drive\"")];
        description: String => (optional "none") ["", "text", None, "free text", Commented("\"what it is for\"")];
        simulation: SimulationSection => (section default) [];
        motor: DcMotor => (section) [];
        battery: PaperBattery => (section) [];
        controller: PiGain => (section) [];
        cycle: CycleSection => (section) [];
        reference: PaperReference => (section default) [];
    }
}

section! {
    /// `[simulation]`: the fixed step and what to record.
    #[derive(Debug, Clone)]
    struct SimulationSection, defaults SimulationSectionDefaults {
        time_step_s: f64 => (default 0.001) ["s", "> 0; divides the cycle's span", None, "the fixed step", Set("0.001")];
        save_interval: usize => (default 1) ["", "a whole number ≥ 0 (0: the summary only)", None, "record every n-th step in timeseries.csv", Set("10")];
    }
}

/// The cycle's two forms.
const INLINE: &str = "file, or time_s with speed_rad_s and torque_nm";

section! {
    /// `[cycle]`: a CSV file (relative to the scenario file) or the three columns inline.
    #[derive(Debug, Clone, Default)]
    struct CycleSection, defaults CycleSectionDefaults {
        file: PathBuf => (alternative INLINE) ["", "a CSV path, relative to the scenario", None, "a cycle file with the columns time_s, speed_rad_s, torque_nm", Commented("\"my-cycle.csv\"")];
        time_s: Vec<f64> => (alternative INLINE) ["s", "rising", None, "the cycle's times (linear between points)", Set("[0.0, 2.0, 10.0, 12.0, 20.0]")];
        speed_rad_s: Vec<f64> => (alternative INLINE) ["rad/s", "one per time_s", None, "motor shaft speed", Set("[0.0, 150.0, 150.0, 150.0, 150.0]")];
        torque_nm: Vec<f64> => (alternative INLINE) ["N·m", "one per time_s", None, "shaft torque (negative: regeneration)", Set("[0.0, 200.0, 200.0, -150.0, -150.0]")];
    }
}

/// The scenario file's keys as its reader takes them.
pub(crate) fn reader() -> Reader {
    static KEYS: LazyLock<Vec<Key>> = LazyLock::new(|| {
        let mut keys = Vec::new();
        ScenarioFile::keys("", &mut keys);
        keys
    });
    Reader::every_key("scenario", &KEYS)
}

/// A loaded, validated paper-model scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Display name.
    pub name: String,
    /// Free text from the file.
    pub description: String,
    /// Where it came from (a path or `<embedded ...>`), for messages.
    pub origin: String,
    /// The model to run.
    pub model: PaperModel,
    /// What to record.
    pub options: RunOptions,
    /// The figures the file gives to compare the run with (its `[reference]`).
    pub reference: PaperReference,
}

impl Scenario {
    /// The embedded paper scenario.
    pub fn paper() -> Result<Self> {
        Self::from_toml_str(PAPER_ORIGIN, PAPER_TOML, None, &[])
    }

    /// Loads a scenario file, applying `key.path=value` overrides.
    pub fn from_file(path: &Path, overrides: &[String]) -> Result<Self> {
        let text = crate::error::read_text(path)?;
        Self::from_toml_str(&path.display().to_string(), &text, path.parent(), overrides)
    }

    /// Parses a scenario from TOML text; relative cycle files are resolved against `base_dir`.
    pub fn from_toml_str(
        origin: &str,
        text: &str,
        base_dir: Option<&Path>,
        overrides: &[String],
    ) -> Result<Self> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        // A vehicle file where a scenario is expected.
        let hint = |t: &toml::Table| {
            ["body", "road_load", "driveline"]
                .iter()
                .any(|k| t.contains_key(*k))
                .then_some("this looks like a vehicle file: run it with `evsim run --vehicle FILE`")
        };
        let toml = |e: toml::de::Error| {
            let error = Error::toml(origin, &e);
            match text.parse::<toml::Table>() {
                Ok(t) if hint(&t).is_some() => error.with_kind_hint(text, hint),
                Ok(t) => crate::keys::or_missing(reader(), origin, &t, error),
                Err(_) => error,
            }
        };
        let file: ScenarioFile = if overrides.is_empty() {
            toml::from_str(text).map_err(toml)?
        } else {
            let mut table: toml::Table =
                toml::from_str(text).map_err(|e| Error::toml(origin, &e))?;
            for assignment in overrides {
                apply_override(&mut table, assignment)?;
            }
            let origin = format!("{origin} (with --set)");
            toml::Value::Table(table.clone()).try_into().map_err(|e| {
                let error = Error::toml(&origin, &e);
                crate::keys::or_missing(reader(), &origin, &table, error)
            })?
        };
        file.into_scenario(origin, base_dir)
    }
}

impl ScenarioFile {
    fn into_scenario(mut self, origin: &str, base_dir: Option<&Path>) -> Result<Scenario> {
        let cycle = std::mem::take(&mut self.cycle).load(origin, base_dir)?;
        self.with_cycle(origin, cycle)
    }

    /// The scenario with `cycle` as its cycle (the file's own, loaded already).
    fn with_cycle(self, origin: &str, cycle: TorqueCycle) -> Result<Scenario> {
        let model = PaperModel {
            cycle,
            motor: self.motor,
            battery: self.battery,
            controller: self.controller,
            time_step_s: self.simulation.time_step_s,
        };
        model.validate(origin)?;
        self.reference.check(origin)?;
        Ok(Scenario {
            name: self.name.unwrap_or_else(|| "unnamed scenario".into()),
            description: self.description.unwrap_or_default(),
            origin: origin.to_string(),
            model,
            options: RunOptions {
                save_interval: self.simulation.save_interval,
            },
            reference: self.reference,
        })
    }
}

impl CycleSection {
    fn load(self, origin: &str, base_dir: Option<&Path>) -> Result<TorqueCycle> {
        match (self.file, self.time_s, self.speed_rad_s, self.torque_nm) {
            (Some(file), None, None, None) => {
                let path = match base_dir {
                    Some(dir) if file.is_relative() => dir.join(file),
                    _ => file,
                };
                TorqueCycle::from_csv_file(&path)
            }
            (None, Some(t), Some(w), Some(q)) => {
                for (key, len) in [("cycle.speed_rad_s", w.len()), ("cycle.torque_nm", q.len())] {
                    if len != t.len() {
                        return Err(Error::invalid(
                            origin,
                            key,
                            format!("has {len} values but cycle.time_s has {}", t.len()),
                        ));
                    }
                }
                TorqueCycle::new(origin, 0, t, w, q).map_err(|e| match e {
                    Error::Csv {
                        column,
                        message,
                        line,
                        ..
                    } => Error::invalid(
                        origin,
                        &format!("cycle.{}", column.unwrap_or_else(|| "time_s".into())),
                        if line > 0 {
                            format!("value {line}: {message}")
                        } else {
                            message
                        },
                    ),
                    other => other,
                })
            }
            _ => Err(Error::invalid(
                origin,
                "cycle",
                "give either `file` (a CSV with time_s,speed_rad_s,torque_nm) or all three of \
                 `time_s`, `speed_rad_s` and `torque_nm`",
            )),
        }
    }
}

/// A scenario file read once, from which scenarios with some numeric keys changed are built
/// without loading its cycle again (a sweep's cases).
#[derive(Debug, Clone)]
pub struct ScenarioTemplate {
    table: toml::Table,
    base: Scenario,
}

impl ScenarioTemplate {
    /// Reads a scenario file's text (`origin` names it in errors; a relative cycle file is
    /// resolved against `base_dir`).
    pub fn new(origin: &str, text: &str, base_dir: Option<&Path>) -> Result<Self> {
        let base = Scenario::from_toml_str(origin, text, base_dir, &[])?;
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let table = toml::from_str(text).map_err(|e| Error::toml(origin, &e))?;
        Ok(Self { table, base })
    }

    /// The scenario as the file gives it.
    pub fn scenario(&self) -> &Scenario {
        &self.base
    }

    /// The scenario with each `(key, value)` of `values` set: the scenario, or the error, that
    /// the file with those values set gives. The cycle is the file's; its keys cannot be set.
    pub fn build(&self, origin: &str, values: &[(&str, f64)]) -> Result<Scenario> {
        let mut table = self.table.clone();
        for &(key, value) in values {
            if key == "cycle" || key.starts_with("cycle.") {
                return Err(Error::invalid(
                    origin,
                    key,
                    "is part of the cycle, which a sweep of a scenario keeps as its file gives it",
                ));
            }
            // A whole number where the file takes one (`simulation.save_interval`).
            let value = match get_value(&self.table, key) {
                Some(toml::Value::Integer(_)) if value.fract() == 0.0 && value.abs() < 9e15 => {
                    toml::Value::Integer(value as i64)
                }
                _ => toml::Value::Float(value),
            };
            set_value(&mut table, key, value).map_err(|m| Error::invalid(origin, key, m))?;
        }
        let file: ScenarioFile = toml::Value::Table(table.clone()).try_into().map_err(|e| {
            let error = Error::toml(origin, &e);
            crate::keys::or_missing(reader(), origin, &table, error)
        })?;
        let mut scenario = file.with_cycle(origin, self.base.model.cycle.clone())?;
        scenario.origin = self.base.origin.clone();
        Ok(scenario)
    }
}

impl crate::results::Inputs {
    /// A paper-model run's, from the loaded scenario (its values are the ones it runs with).
    pub fn paper(scenario: &Scenario, overrides: &[String]) -> Result<Self> {
        use serde::Serialize;
        #[derive(Serialize)]
        struct Simulation {
            time_step_s: f64,
            save_interval: usize,
        }
        #[derive(Serialize)]
        struct Resolved<'a> {
            name: &'a str,
            description: &'a str,
            simulation: Simulation,
            motor: &'a crate::components::DcMotor,
            battery: &'a crate::paper::PaperBattery,
            controller: &'a crate::control::PiGain,
        }
        let m = &scenario.model;
        let resolved = Resolved {
            name: &scenario.name,
            description: &scenario.description,
            simulation: Simulation {
                time_step_s: m.time_step_s,
                save_interval: scenario.options.save_interval,
            },
            motor: &m.motor,
            battery: &m.battery,
            controller: &m.controller,
        };
        let resolved = match toml::Value::try_from(&resolved) {
            Ok(toml::Value::Table(t)) => t,
            other => {
                return Err(Error::invalid(
                    &scenario.origin,
                    "name",
                    format!("cannot be written as keys: {other:?}"),
                ))
            }
        };
        let columns = m.cycle.columns();
        Ok(Self {
            evsim_version: env!("CARGO_PKG_VERSION"),
            command: Vec::new(),
            file: scenario.origin.clone(),
            overrides: overrides.to_vec(),
            mode: "paper",
            time_step_s: Some(m.time_step_s),
            ambient_c: None,
            soak_c: None,
            cycle: crate::results::CycleInputs {
                name: "paper".to_string(),
                points: m.cycle.len(),
                duration_s: m.cycle.duration_s(),
                data_hash: crate::hash::columns_hash(&columns),
            },
            resolved,
        })
    }
}
