//! Where a sweep's named files come from: the file system, or files given by name (the browser,
//! which has none).

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

use crate::cycle::{resolve_cycle, SpeedCycle};
use crate::error::{Error, Result};
use crate::run::PreparedCycle;

/// The files a sweep names: its base vehicle or scenario, and its cycles.
pub trait Source {
    /// The text of the file at `path`.
    fn text(&self, path: &Path) -> Result<String>;
    /// A built-in cycle's name, or the path of a cycle CSV.
    fn cycle(&self, name_or_path: &str) -> Result<SpeedCycle>;
}

/// The file system.
#[derive(Debug, Clone, Copy, Default)]
pub struct Disk;

impl Source for Disk {
    fn text(&self, path: &Path) -> Result<String> {
        crate::error::read_text(path)
    }

    fn cycle(&self, name_or_path: &str) -> Result<SpeedCycle> {
        resolve_cycle(name_or_path)
    }
}

/// Files given by name (their text), and the built-in cycles.
#[derive(Debug, Clone, Default)]
pub struct Given(pub BTreeMap<String, String>);

impl Given {
    fn get(&self, path: &Path) -> Result<&str> {
        let name = path.to_string_lossy();
        self.0
            .get(name.as_ref())
            .map(String::as_str)
            .ok_or_else(|| Error::Read {
                path: path.to_path_buf(),
                source: std::io::Error::new(
                    std::io::ErrorKind::NotFound,
                    format!("no file of that name is given (given: {})", self.names()),
                ),
            })
    }

    fn names(&self) -> String {
        let names: Vec<&str> = self.0.keys().map(String::as_str).collect();
        if names.is_empty() {
            "none".into()
        } else {
            names.join(", ")
        }
    }
}

impl Source for Given {
    fn text(&self, path: &Path) -> Result<String> {
        self.get(path).map(str::to_string)
    }

    fn cycle(&self, name_or_path: &str) -> Result<SpeedCycle> {
        if let Some(cycle) = crate::cycle::builtin(name_or_path) {
            return Ok(cycle);
        }
        let path = Path::new(name_or_path);
        let text = self.get(path)?;
        let stem = path
            .file_stem()
            .map_or_else(|| "cycle".into(), |s| s.to_string_lossy());
        SpeedCycle::from_csv_bytes(&stem, name_or_path, text.as_bytes())
    }
}

/// The sweep's cycles, each prepared once; a relative path is taken from `base_dir`.
pub(super) fn read_cycles(
    origin: &str,
    names: &[String],
    base_dir: Option<&Path>,
    source: &dyn Source,
) -> Result<Vec<Arc<PreparedCycle>>> {
    if names.is_empty() {
        return Err(Error::invalid(
            origin,
            "cycles",
            "is empty or missing; name at least one cycle",
        ));
    }
    names
        .iter()
        .map(|name| {
            let resolved = match base_dir {
                Some(d)
                    if crate::cycle::builtin(name).is_none() && Path::new(name).is_relative() =>
                {
                    d.join(name).display().to_string()
                }
                _ => name.clone(),
            };
            Ok(Arc::new(PreparedCycle::new(&source.cycle(&resolved)?)))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn given_files_are_read_by_name_and_a_missing_one_names_those_given() {
        let given = Given(BTreeMap::from([(
            "hill.csv".to_string(),
            "time_s,speed_kmh\n0,0\n10,36\n".to_string(),
        )]));
        let hill = given.cycle("hill.csv").unwrap();
        assert_eq!(hill.name(), "hill");
        assert_eq!(hill.speed_mps(), &[0.0, 10.0]);
        assert_eq!(given.cycle("udds").unwrap().name(), "udds");
        let e = given.text(Path::new("car.toml")).unwrap_err().to_string();
        assert!(
            e.contains("car.toml") && e.contains("given: hill.csv"),
            "{e}"
        );
    }

    #[test]
    fn a_sweep_of_given_files_runs_the_cases_of_the_same_files_on_disk() {
        let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
        let vehicle =
            std::fs::read_to_string(format!("{root}/vehicles/tesla-model-3-lr-awd-2022.toml"))
                .unwrap();
        let hill = "time_s,speed_kmh,grade_pct\n0,0,0\n20,60,2\n40,60,2\n60,0,0\n";
        let sweep = "vehicle = \"car.toml\"\ncycles = [\"udds\", \"hill.csv\"]\n\
                     [[parameter]]\nkey = \"body.mass_kg\"\nvalues = [1600.0, 2100.0]\n";
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("car.toml"), &vehicle).unwrap();
        std::fs::write(dir.path().join("hill.csv"), hill).unwrap();
        let on_disk =
            crate::sweep::Sweep::from_toml_str("s.toml", sweep, Some(dir.path())).unwrap();
        let given = Given(BTreeMap::from([
            ("car.toml".to_string(), vehicle),
            ("hill.csv".to_string(), hill.to_string()),
        ]));
        let in_memory =
            crate::sweep::Sweep::from_toml_str_in("s.toml", sweep, None, &given).unwrap();
        assert_eq!(in_memory.total_cases(), 4);
        assert_eq!(in_memory.cycle_names, on_disk.cycle_names);
        assert_eq!(in_memory.run_cases(0..4), on_disk.run_cases(0..4));
        assert!(in_memory.run_case(3).outcome.is_ok());
    }
}
