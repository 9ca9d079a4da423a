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
    let found: Vec<String> = vehicle
        .implausible()
        .iter()
        .map(|i| i.to_string())
        .collect();
    warn_or_refuse(&origin.display().to_string(), found, strict)
}

/// Warns of a cycle no road vehicle drives (`--strict`: refuses it), as of a vehicle's values.
pub(crate) fn check_plausible_cycle(
    cycle: &evsim::cycle::SpeedCycle,
    strict: bool,
) -> anyhow::Result<()> {
    warn_or_refuse(
        &format!("cycle {}", cycle.name()),
        cycle.implausible(),
        strict,
    )
}

/// What is implausible about `what`: a warning each, or with `strict` one error naming all.
fn warn_or_refuse(what: &str, found: Vec<String>, strict: bool) -> anyhow::Result<()> {
    if strict && !found.is_empty() {
        let all = found.join("; ");
        return Err(crate::args::UsageError(format!("{what} (--strict): {all}")).into());
    }
    for line in found {
        eprintln!("evsim: warning: {what}: {line} (--strict makes this an error)");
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
