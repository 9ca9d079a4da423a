//! Drive scenarios (TOML): a vehicle file on a cycle, and how to run it.
//!
//! ```toml
//! name = "Paper DC drive train on HWFET, forward-facing"
//! vehicle = "../vehicles/paper-dc-ev.toml"   # relative to this file
//! cycle = "hwfet"                            # a built-in name or a CSV file (relative)
//! [simulation]
//! mode = "forward"          # or "backward" (the default)
//! time_step_s = 0.1         # forward only
//! save_interval = 1         # record every n-th step; 0: summary only
//! ambient_c = -6.7          # a run at an ambient temperature (a vehicle with [thermal])
//! soak_c = 20.0             # the pack and the cabin at the start (default: ambient_c)
//! [driver]                  # forward only; the defaults shown
//! kp_per_s = 2.0
//! ki_per_s2 = 0.2
//! look_ahead_s = 0.0
//! ```
//!
//! Overrides (`--set`) whose key starts with `simulation.` or `driver.`, or is `name`,
//! `vehicle` or `cycle`, set the scenario; any other sets the vehicle file.

use std::path::{Path, PathBuf};
use std::sync::LazyLock;

use serde::Deserialize;

use crate::control::Driver;
use crate::cycle::{builtin, resolve_cycle, SpeedCycle};
use crate::error::{require_positive, Error, Result};
use crate::files::path::apply_override;
use crate::keys::schema::{section, Schema};
use crate::keys::{Key, Reader};
use crate::vehicle::Vehicle;

/// Backward- or forward-facing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum RunMode {
    /// Quasi-static: the trace is followed where the drive train can.
    #[default]
    Backward,
    /// A driver follows the trace; the speed is what the physics gives.
    Forward,
}

section! {
    /// A drive scenario file, as written.
    #[derive(Debug)]
    struct DriveFile, defaults DriveFileDefaults {
        name: String => (optional "the vehicle's and cycle's names") ["", "text", None, "the scenario's name", Set("\"My car on HWFET\"")];
        description: String => (optional "none") ["", "text", None, "free text", Commented("\"what it is for\"")];
        vehicle: PathBuf => (required) ["", "a vehicle file's path, relative to this file", None, "the vehicle (`evsim new vehicle --out vehicle.toml` writes one)", Set("\"vehicle.toml\"")];
        cycle: String => (required) ["", "a built-in name (`evsim cycles`) or a CSV path, relative to this file", None, "the drive cycle", Set("\"hwfet\"")];
        simulation: SimulationSection => (section default) [];
        driver: Driver => (section default) [];
    }
}

section! {
    /// `[simulation]`: how the vehicle runs.
    #[derive(Debug)]
    struct SimulationSection, defaults SimulationSectionDefaults {
        mode: RunMode => (default RunMode::Backward, shown "\"backward\"") ["", "\"backward\" or \"forward\"", None, "quasi-static (the trace followed exactly where it can be) or a driver in the loop", Set("\"forward\"")];
        time_step_s: f64 => (default crate::run::FORWARD_STEP_S, shown "0.1") ["s", "> 0", None, "the forward run's step", Set("0.1")];
        save_interval: usize => (default 1) ["", "a whole number ≥ 0 (0: the summary only)", None, "record every n-th step", Set("1")];
        ambient_c: f64 => (optional "isothermal") ["°C", "-100 to 100", None, "run at this ambient temperature: the vehicle's [thermal] pack, cabin and HVAC stepped beside the drive", Commented("-6.7")];
        soak_c: f64 => (optional "soaked at ambient_c") ["°C", "-100 to 100", None, "the pack's and the cabin's temperature at the start", Commented("20.0")];
    }
}

/// The drive scenario's keys as its reader takes them.
pub(crate) fn reader() -> Reader {
    static KEYS: LazyLock<Vec<Key>> = LazyLock::new(|| {
        let mut keys = Vec::new();
        DriveFile::keys("", &mut keys);
        keys
    });
    Reader::every_key("drive", &KEYS)
}

/// A loaded drive scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveScenario {
    /// Display name (the vehicle's and the cycle's when the file gives none).
    pub name: String,
    /// Free text from the file.
    pub description: String,
    /// Where it came from, for messages.
    pub origin: String,
    /// The vehicle, with its overrides applied.
    pub vehicle: Vehicle,
    /// The vehicle's file (relative paths taken from the scenario's folder).
    pub vehicle_file: PathBuf,
    /// The overrides that went to the vehicle (the others set the scenario).
    pub vehicle_overrides: Vec<String>,
    /// The cycle.
    pub cycle: SpeedCycle,
    /// Backward- or forward-facing.
    pub mode: RunMode,
    /// Step of a forward run, s.
    pub time_step_s: f64,
    /// Record every n-th step; 0 records nothing.
    pub save_interval: usize,
    /// The driver of a forward run.
    pub driver: Driver,
    /// The ambient the run is at, for a vehicle with a thermal model (`None`: isothermal).
    pub ambient: Option<crate::thermal::Ambient>,
}

/// Whether an override sets the scenario (rather than the vehicle).
fn is_scenario_key(assignment: &str) -> bool {
    let key = assignment.split('=').next().unwrap_or("").trim();
    key.starts_with("simulation.")
        || key.starts_with("driver.")
        || matches!(key, "name" | "description" | "vehicle" | "cycle")
}

impl DriveScenario {
    /// Whether TOML text is a drive scenario (it names a vehicle file) rather than a paper
    /// scenario.
    pub fn is_drive_scenario(text: &str) -> bool {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        toml::from_str::<toml::Table>(text).is_ok_and(|t| t.contains_key("vehicle"))
    }

    /// Loads a drive scenario file; relative vehicle and cycle paths are taken from its folder.
    pub fn from_file(path: &Path, overrides: &[String]) -> Result<Self> {
        let text = crate::error::read_text(path)?;
        Self::from_toml_str(&path.display().to_string(), &text, path.parent(), overrides)
    }

    /// Parses a drive scenario from TOML text.
    pub fn from_toml_str(
        origin: &str,
        text: &str,
        base_dir: Option<&Path>,
        overrides: &[String],
    ) -> Result<Self> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let (own, for_vehicle): (Vec<String>, Vec<String>) =
            overrides.iter().cloned().partition(|a| is_scenario_key(a));
        let mut table: toml::Table = toml::from_str(text).map_err(|e| Error::toml(origin, &e))?;
        for assignment in &own {
            apply_override(&mut table, assignment)?;
        }
        let file: DriveFile = toml::Value::Table(table.clone()).try_into().map_err(|e| {
            let error = Error::toml(origin, &e);
            crate::keys::or_missing(reader(), origin, &table, error)
        })?;
        let sim = &file.simulation;
        require_positive(origin, "simulation.time_step_s", sim.time_step_s)?;
        let ambient = match (sim.ambient_c, sim.soak_c) {
            (None, Some(_)) => {
                return Err(Error::invalid(
                    origin,
                    "simulation.soak_c",
                    "applies to a run at an ambient temperature (simulation.ambient_c)",
                ))
            }
            (None, None) => None,
            (Some(ambient_c), soak_c) => {
                crate::thermal::check_celsius(origin, "simulation.ambient_c", ambient_c)?;
                if let Some(t) = soak_c {
                    crate::thermal::check_celsius(origin, "simulation.soak_c", t)?;
                }
                Some(crate::thermal::Ambient { ambient_c, soak_c })
            }
        };
        file.driver.validate(origin, "driver")?;
        let base = base_dir.unwrap_or_else(|| Path::new(""));
        let vehicle_file = base.join(&file.vehicle);
        let vehicle = Vehicle::from_file(&vehicle_file, &for_vehicle)?;
        let cycle = match builtin(&file.cycle) {
            Some(c) => c,
            None => resolve_cycle(&base.join(&file.cycle).display().to_string())
                .map_err(|e| Error::invalid(origin, "cycle", e.to_string()))?,
        };
        Ok(Self {
            name: file
                .name
                .unwrap_or_else(|| format!("{} on {}", vehicle.name, cycle.name())),
            description: file.description.unwrap_or_default(),
            origin: origin.to_string(),
            vehicle,
            vehicle_file,
            vehicle_overrides: for_vehicle,
            cycle,
            mode: sim.mode,
            time_step_s: sim.time_step_s,
            save_interval: sim.save_interval,
            ambient,
            driver: file.driver,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scenario_dir() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
    }

    #[test]
    fn reads_mode_step_driver_and_splits_the_overrides() {
        let text = "vehicle = \"../vehicles/paper-dc-ev.toml\"\ncycle = \"hwfet\"\n\
                    [simulation]\nmode = \"forward\"\ntime_step_s = 0.05\n[driver]\nkp_per_s = 3.0\n";
        assert!(DriveScenario::is_drive_scenario(text));
        let set = vec![
            "simulation.save_interval=5".to_string(),
            "body.mass_kg=1500".to_string(),
        ];
        let s = DriveScenario::from_toml_str("t.toml", text, Some(&scenario_dir()), &set).unwrap();
        assert_eq!(s.mode, RunMode::Forward);
        assert_eq!((s.time_step_s, s.save_interval), (0.05, 5));
        assert_eq!(s.driver.kp_per_s, 3.0);
        assert_eq!(s.vehicle.chassis.mass_kg, 1500.0);
        assert_eq!(s.cycle.name(), "hwfet");
    }

    #[test]
    fn errors_name_the_key() {
        let bad = "vehicle = \"../vehicles/paper-dc-ev.toml\"\ncycle = \"hwfet\"\n\
                   [simulation]\nmode = \"sideways\"\n";
        let e = DriveScenario::from_toml_str("t.toml", bad, Some(&scenario_dir()), &[])
            .unwrap_err()
            .to_string();
        assert!(e.contains("t.toml") && e.contains("sideways"), "{e}");
        let bad = "vehicle = \"../vehicles/paper-dc-ev.toml\"\ncycle = \"nope\"\n";
        let e = DriveScenario::from_toml_str("t.toml", bad, Some(&scenario_dir()), &[])
            .unwrap_err()
            .to_string();
        assert!(e.contains("t.toml") && e.contains("cycle"), "{e}");
        assert!(!DriveScenario::is_drive_scenario(
            crate::paper::scenario::PAPER_TOML
        ));
    }
}
