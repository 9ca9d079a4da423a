//! What made a run, written as `inputs` in its `summary.json`: the file and its overrides, every
//! key with the value the run took (defaults filled in), the cycle and a hash of its data, the
//! mode and step, evsim's version and the command line.

use serde::Serialize;

use crate::cycle::SpeedCycle;

/// The identity of a run's cycle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CycleInputs {
    /// Its name (a built-in's, or a file's stem).
    pub name: String,
    /// Its points.
    pub points: usize,
    /// Its span, s.
    pub duration_s: f64,
    /// FNV-1a over its columns (time, speed, grade; or time, speed, torque), bit for bit: two
    /// runs with the same hash ran the same trace.
    pub data_hash: String,
}

/// What made a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Inputs {
    /// The version of evsim that ran it.
    pub evsim_version: &'static str,
    /// The command line, as given (empty where the run was not started from one).
    pub command: Vec<String>,
    /// The vehicle or scenario file (a path, or `<embedded ...>`).
    pub file: String,
    /// The `--set` overrides, as given.
    pub overrides: Vec<String>,
    /// `backward`, `forward` or `paper`.
    pub mode: &'static str,
    /// The forward run's step, s (the cycle's own steps otherwise; the paper's fixed step).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_step_s: Option<f64>,
    /// The ambient temperature of a thermal run, °C, and where it started (`soak_c`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ambient_c: Option<f64>,
    /// See `ambient_c`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub soak_c: Option<f64>,
    /// The cycle.
    pub cycle: CycleInputs,
    /// Every key with the value the run took, the file's, the overrides' and the defaults.
    pub resolved: toml::Table,
}

impl CycleInputs {
    /// A speed cycle's identity.
    pub fn of(cycle: &SpeedCycle) -> Self {
        Self {
            name: cycle.name().to_string(),
            points: cycle.len(),
            duration_s: cycle.duration_s(),
            data_hash: crate::hash::columns_hash(&[
                cycle.time_s(),
                cycle.speed_mps(),
                cycle.grade(),
            ]),
        }
    }
}

impl Inputs {
    /// [`Inputs::vehicle`] from the file's keys already resolved and the cycle's identity
    /// (which a caller running one vehicle or cycle many times keeps).
    pub fn vehicle_resolved(
        file: &str,
        resolved: toml::Table,
        overrides: &[String],
        cycle: CycleInputs,
        mode: &'static str,
        time_step_s: Option<f64>,
    ) -> Self {
        Self {
            evsim_version: env!("CARGO_PKG_VERSION"),
            command: Vec::new(),
            file: file.to_string(),
            overrides: overrides.to_vec(),
            mode,
            time_step_s,
            ambient_c: None,
            soak_c: None,
            cycle,
            resolved,
        }
    }

    /// The same, with the command line that started the run.
    pub fn with_command(mut self, command: Vec<String>) -> Self {
        self.command = command;
        self
    }

    /// The inputs of a run at `ambient`.
    pub fn with_ambient(mut self, ambient: crate::thermal::model::Ambient) -> Self {
        self.ambient_c = Some(ambient.ambient_c);
        self.soak_c = Some(ambient.soak_c.unwrap_or(ambient.ambient_c));
        self
    }
}
