//! The built-in standard drive cycles, all at 1 Hz and starting at t = 0:
//!
//! - `udds`, `hwfet`, `us06`: the EPA schedules, embedded from `data/cycles/` (mph to 0.1);
//! - `ftp75`: UDDS followed directly by its first 505 s (1874 s). The test's 10-minute hot soak
//!   between the two, with the vehicle parked, is *not* included;
//! - `nedc`: generated from its definition in UN ECE R83 (1180 s);
//! - `wltc3b`, `wltc3a`: the WLTC for class 3b and 3a vehicles (GTR 15, 1800 s, km/h to 0.1),
//!   and their phases `-low`, `-medium`, `-high` and `-extra-high` as slices of the whole cycle
//!   (589, 433, 455 and 323 s), which share their boundary points and so add up exactly.
//!
//! Sources, licences and checks are in `data/cycles/PROVENANCE.md`.

use std::path::Path;
use std::sync::OnceLock;

use super::nedc::nedc;
use super::SpeedCycle;
use crate::error::{Error, Result};

const NAMES: [&str; 15] = [
    "udds",
    "hwfet",
    "us06",
    "ftp75",
    "nedc",
    "wltc3b",
    "wltc3b-low",
    "wltc3b-medium",
    "wltc3b-high",
    "wltc3b-extra-high",
    "wltc3a",
    "wltc3a-low",
    "wltc3a-medium",
    "wltc3a-high",
    "wltc3a-extra-high",
];

/// WLTC class 3 phases: suffix, start and end in the whole cycle, s.
const WLTC_PHASES: [(&str, f64, f64); 4] = [
    ("low", 0.0, 589.0),
    ("medium", 589.0, 1022.0),
    ("high", 1022.0, 1477.0),
    ("extra-high", 1477.0, 1800.0),
];

/// The first part of the FTP-75 repeated after the UDDS (the "cold transient" bag), s.
const FTP75_REPEAT_S: f64 = 505.0;

/// The names [`builtin`] knows, in lower case.
pub fn builtin_names() -> &'static [&'static str] {
    &NAMES
}

/// A built-in cycle by name (case-insensitive), or `None` for a name not in [`builtin_names`].
pub fn builtin(name: &str) -> Option<SpeedCycle> {
    let name = name.to_ascii_lowercase();
    match name.as_str() {
        "udds" => udds(),
        "hwfet" => embedded(
            &HWFET,
            "hwfet",
            include_str!("../../../../data/cycles/hwfet.csv"),
        ),
        "us06" => embedded(
            &US06,
            "us06",
            include_str!("../../../../data/cycles/us06.csv"),
        ),
        "ftp75" => {
            let udds = udds()?;
            let repeat = udds.slice("udds-505", 0.0, FTP75_REPEAT_S);
            Some(SpeedCycle::concat("ftp75", &[&udds, &repeat]))
        }
        "nedc" => nedc(),
        _ => {
            let (class, phase) = match name.split_once('-') {
                Some((class, phase)) => (class, Some(phase)),
                None => (name.as_str(), None),
            };
            let whole = match class {
                "wltc3b" => embedded(
                    &WLTC3B,
                    "wltc3b",
                    include_str!("../../../../data/cycles/wltc3b.csv"),
                ),
                "wltc3a" => embedded(
                    &WLTC3A,
                    "wltc3a",
                    include_str!("../../../../data/cycles/wltc3a.csv"),
                ),
                _ => None,
            }?;
            let Some(phase) = phase else {
                return Some(whole);
            };
            let &(_, start, end) = WLTC_PHASES.iter().find(|(p, _, _)| *p == phase)?;
            Some(whole.slice(&name, start, end))
        }
    }
}

/// A built-in name (see [`builtin_names`]), or else a path to a CSV file read with
/// [`SpeedCycle::from_csv_file`]. A built-in name wins over a file of the same name (write
/// `./udds` for the file). An unknown name that is not an existing file gives an error listing
/// the built-in names.
pub fn resolve_cycle(name_or_path: &str) -> Result<SpeedCycle> {
    if let Some(cycle) = builtin(name_or_path) {
        return Ok(cycle);
    }
    let path = Path::new(name_or_path);
    if path.exists() {
        return SpeedCycle::from_csv_file(path);
    }
    let hint = crate::files::suggest::nearest(name_or_path, NAMES.iter().copied())
        .map(|n| format!(" (did you mean `{n}`?)"))
        .unwrap_or_default();
    Err(Error::invalid(
        name_or_path,
        "cycle",
        format!(
            "not a built-in cycle and no such file{hint}; the built-in cycles are {}",
            NAMES.join(", ")
        ),
    ))
}

static UDDS: OnceLock<Option<SpeedCycle>> = OnceLock::new();
static HWFET: OnceLock<Option<SpeedCycle>> = OnceLock::new();
static US06: OnceLock<Option<SpeedCycle>> = OnceLock::new();
static WLTC3B: OnceLock<Option<SpeedCycle>> = OnceLock::new();
static WLTC3A: OnceLock<Option<SpeedCycle>> = OnceLock::new();

fn udds() -> Option<SpeedCycle> {
    embedded(
        &UDDS,
        "udds",
        include_str!("../../../../data/cycles/udds.csv"),
    )
}

/// Parses an embedded file once; `None` only if the embedded data were broken (the tests read
/// every built-in).
fn embedded(
    cell: &'static OnceLock<Option<SpeedCycle>>,
    name: &str,
    text: &str,
) -> Option<SpeedCycle> {
    cell.get_or_init(|| {
        let origin = format!("<embedded data/cycles/{name}.csv>");
        SpeedCycle::from_csv_bytes(name, &origin, text.as_bytes()).ok()
    })
    .clone()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_resolves_and_lookup_ignores_case() {
        for name in builtin_names() {
            let c = builtin(name).unwrap_or_else(|| panic!("{name}"));
            assert_eq!(c.name(), *name);
            assert_eq!(c.time_s()[0], 0.0, "{name}");
            assert_eq!(c.speed_mps()[0], 0.0, "{name}");
            assert_eq!(c.speed_mps()[c.len() - 1], 0.0, "{name}");
        }
        assert_eq!(builtin("UDDS"), builtin("udds"));
        assert_eq!(builtin("WLTC3B-Extra-High"), builtin("wltc3b-extra-high"));
        assert!(builtin("wltc3c").is_none() && builtin("wltc3b-fast").is_none());
        assert!(builtin("").is_none() && builtin("wltc3b-").is_none());
    }

    #[test]
    fn embedded_files_are_1_hz() {
        for name in ["udds", "hwfet", "us06", "wltc3b", "wltc3a", "nedc", "ftp75"] {
            let c = builtin(name).unwrap();
            assert!(c.time_s().windows(2).all(|w| w[1] - w[0] == 1.0), "{name}");
            assert!(c.grade().iter().all(|&g| g == 0.0), "{name}");
        }
    }
}
