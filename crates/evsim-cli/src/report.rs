//! The terminal summary.

use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::time::Duration;

use evsim::output::PaperSummary;
use evsim::Scenario;

/// Prints the paper-model summary as a short aligned table.
pub fn paper_table(
    out: &mut impl Write,
    scenario: &Scenario,
    s: &PaperSummary,
    elapsed: Duration,
    dir: &Path,
    written: &[PathBuf],
) -> io::Result<()> {
    let paper = scenario.origin == evsim::scenario::PAPER_ORIGIN;
    let reference = |text: &str| {
        if paper {
            format!("   paper: {text}")
        } else {
            String::new()
        }
    };
    writeln!(out, "evsim · {}", scenario.name)?;
    let rows: Vec<(&str, String)> = vec![
        (
            "cycle",
            format!(
                "{:.1} s, {} steps of {} ms",
                s.duration_s,
                s.steps,
                s.time_step_s * 1e3
            ),
        ),
        (
            "motoring energy",
            format!("{:>9.1} Wh{}", s.motoring_energy_wh, reference("745 Wh")),
        ),
        (
            "regen energy",
            format!("{:>9.1} Wh{}", s.regen_energy_wh, reference("-413 Wh")),
        ),
        ("net energy", format!("{:>9.1} Wh", s.net_energy_wh)),
        (
            "gain K",
            format!(
                "{:.3} to {:.3}{}",
                s.gain_min,
                s.gain_max,
                reference("0.1 to 2.93")
            ),
        ),
        (
            "battery error at t=0",
            format!("{:.1} V{}", s.battery_error_initial_v, reference("-200 V")),
        ),
        (
            "peak error after start",
            format!(
                "{:.1} V{}{}",
                s.battery_error_peak_after_start_v,
                s.battery_error_peak_after_start_time_s
                    .map(|t| format!(" at t = {t:.3} s"))
                    .unwrap_or_default(),
                reference("23.5 V")
            ),
        ),
        (
            "time within 1 V",
            format!("{:.1} %", 100.0 * s.battery_error_within_1v_fraction),
        ),
        (
            "motor copper loss",
            format!("{:.1} Wh", s.ledger.motor_copper_loss_wh),
        ),
        ("ledger closure", closure(s.ledger_closure_relative_error)),
        ("run time", format!("{:.2} ms", elapsed.as_secs_f64() * 1e3)),
    ];
    let width = rows.iter().map(|r| r.0.len()).max().unwrap_or(0);
    for (k, v) in rows {
        writeln!(out, "  {k:<width$}  {v}")?;
    }
    let names: Vec<String> = written
        .iter()
        .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
        .collect();
    writeln!(
        out,
        "  {:<width$}  {}: {}",
        "wrote",
        dir.display(),
        names.join(", ")
    )?;
    Ok(())
}

/// The ledger's relative closure, readable when it is exact to rounding.
fn closure(relative: f64) -> String {
    if relative < 1e-15 {
        "exact to rounding (relative error < 1e-15)".to_string()
    } else {
        format!("{relative:.1e} (relative)")
    }
}
