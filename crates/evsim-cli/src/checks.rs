//! What `run` says of inputs that are legal but unlikely (a vehicle's values, a cycle outside
//! what road vehicles drive) and of a cycle given without a vehicle.

use std::path::Path;

use evsim::Vehicle;

use crate::args::RunArgs;

/// Says which of `vehicle`'s parameters lie outside their typical ranges: a warning on
/// standard error each (`--quiet` prints them too, as cargo's does: they are about the input,
/// not progress), or, with `strict`, an error that lists them.
pub(crate) fn check_plausible(
    vehicle: &Vehicle,
    origin: &Path,
    strict: bool,
) -> anyhow::Result<()> {
    let found = vehicle.implausible();
    if found.is_empty() {
        return Ok(());
    }
    let lines: Vec<String> = found.iter().map(|i| i.to_string()).collect();
    if strict {
        return Err(crate::args::UsageError(format!(
            "{} (--strict): {}",
            origin.display(),
            lines.join("; ")
        ))
        .into());
    }
    for line in lines {
        eprintln!(
            "evsim: warning: {}: {line} (--strict makes this an error)",
            origin.display()
        );
    }
    Ok(())
}

/// Warns of a cycle no road vehicle drives (`--strict`: refuses it), as of a vehicle's values.
pub(crate) fn check_plausible_cycle(
    cycle: &evsim::cycle::SpeedCycle,
    strict: bool,
) -> anyhow::Result<()> {
    let found = cycle.implausible();
    if strict && !found.is_empty() {
        return Err(crate::args::UsageError(format!(
            "cycle {} (--strict): {}",
            cycle.name(),
            found.join("; ")
        ))
        .into());
    }
    for line in found {
        eprintln!(
            "evsim: warning: cycle {}: {line} (--strict makes this an error)",
            cycle.name()
        );
    }
    Ok(())
}

/// Why `--cycle` without `--vehicle` does not run, and the vehicle files there are to give.
pub(crate) fn no_vehicle_message(args: &RunArgs) -> String {
    if let Some(scenario) = &args.scenario {
        return format!(
            "--cycle runs a vehicle file (--vehicle); {} names its own cycle",
            scenario.display()
        );
    }
    let mut found: Vec<String> = std::fs::read_dir("vehicles")
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| p.display().to_string())
        .collect();
    found.sort();
    let there = if found.is_empty() {
        "no vehicles/ folder here".to_string()
    } else {
        format!("the vehicle files in vehicles/: {}", found.join(", "))
    };
    format!(
        "--cycle runs a vehicle: give its file with --vehicle FILE ({there}; `evsim new vehicle \
         --out car.toml` writes a template)"
    )
}
