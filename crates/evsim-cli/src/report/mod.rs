//! The terminal summary.

use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::time::Duration;

mod hybrid;
mod studies;

use evsim::paper::PaperSummary;
use evsim::Scenario;
pub use studies::{cycles_table, label_table};

/// Prints the paper-model summary as a short aligned table.
pub fn paper_table(
    out: &mut impl Write,
    scenario: &Scenario,
    s: &PaperSummary,
    elapsed: Duration,
    dir: &Path,
    written: &[PathBuf],
) -> io::Result<()> {
    // The scenario's reference figures beside the run's, where it gives them.
    let r = &scenario.reference;
    let label = if r.source.is_some() || !r.is_empty() {
        "reference"
    } else {
        ""
    };
    let reference = |key: &str, unit: &str| {
        r.get(key)
            .map(|v| format!("   {label}: {v} {unit}").trim_end().to_string())
            .unwrap_or_default()
    };
    writeln!(out, "evsim · {}", scenario.name)?;
    if let Some(source) = &r.source {
        writeln!(out, "reference: {source}")?;
    }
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
            format!(
                "{:>9.1} Wh{}",
                s.motoring_energy_wh,
                reference("motoring_energy_wh", "Wh")
            ),
        ),
        (
            "regen energy",
            format!(
                "{:>9.1} Wh{}",
                s.regen_energy_wh,
                reference("regen_energy_wh", "Wh")
            ),
        ),
        (
            "net energy",
            format!(
                "{:>9.1} Wh{}",
                s.net_energy_wh,
                reference("net_energy_wh", "Wh")
            ),
        ),
        (
            "gain K",
            format!(
                "{:.3} to {:.3}{}",
                s.gain_min,
                s.gain_max,
                match (r.gain_min, r.gain_max) {
                    (Some(a), Some(b)) => format!("   {label}: {a} to {b}"),
                    _ => String::new(),
                }
            ),
        ),
        (
            "battery error at t=0",
            format!(
                "{:.1} V{}",
                s.battery_error_initial_v,
                reference("battery_error_initial_v", "V")
            ),
        ),
        (
            "peak error after start",
            format!(
                "{:.1} V{}{}",
                s.battery_error_peak_after_start_v,
                s.battery_error_peak_after_start_time_s
                    .map(|t| format!(" at t = {t:.3} s"))
                    .unwrap_or_default(),
                reference("battery_error_peak_after_start_v", "V")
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
    print_rows(out, &rows)?;
    print_written(
        out,
        dir,
        written,
        rows.iter().map(|r| r.0.len()).max().unwrap_or(0),
    )
}

/// The ledger's relative closure, readable when it is exact to rounding.
fn closure(relative: f64) -> String {
    if relative < 1e-15 {
        "exact to rounding (relative error < 1e-15)".to_string()
    } else {
        format!("{relative:.1e} (relative)")
    }
}

/// An engine vehicle's rows in place of the store's: its fuel, economy and CO2, its gears,
/// and its engine's and gearbox's losses.
fn fuel_rows(
    rows: &mut Vec<(&str, String)>,
    s: &evsim::results::VehicleSummary,
    f: &evsim::powertrain::conventional::results::FuelSummary,
) {
    let wh = |key: &str| s.ledger.wh(key).unwrap_or(0.0);
    let basis = if f.fuel_economy_basis == "ftp_composite" {
        " (the FTP composite: 0.43 cold-start, 0.57 hot-start UDDS)"
    } else {
        ""
    };
    let replace = |rows: &mut Vec<(&str, String)>, name: &str, new: (&'static str, String)| {
        if let Some(r) = rows.iter_mut().find(|r| r.0 == name) {
            *r = new;
        }
    };
    let hydrogen = f.fuel == "hydrogen";
    let (fuel, economy) = if hydrogen {
        // A kilogram counted as a gallon: kg/100 km from the (composite) figure.
        let per_100km = 100.0 / (f.fuel_economy_mpg * 1.609_344).max(1e-9);
        (
            format!("{:.3} kg of hydrogen ({:.1} Wh)", f.fuel_kg, f.fuel_energy_wh),
            format!(
                "{:.2} mi/kg unadjusted{basis} (a kilogram counted as a gallon), {:.3} kg/100 km, no CO2",
                f.fuel_economy_mpg, per_100km
            ),
        )
    } else {
        (
            format!(
                "{:.3} L of {} ({:.3} kg, {:.1} Wh)",
                f.fuel_l, f.fuel, f.fuel_kg, f.fuel_energy_wh
            ),
            format!(
                "{:.2} mpg unadjusted{basis}, {:.2} L/100 km, {:.1} g CO2/mi",
                f.fuel_economy_mpg, f.fuel_l_per_100km, f.co2_g_per_mi
            ),
        )
    };
    replace(rows, "battery energy", ("fuel", fuel));
    replace(rows, "wall energy", ("economy", economy));
    replace(
        rows,
        "regenerated",
        (
            "braking",
            format!(
                "friction brakes {:.1} Wh (the engine's drag takes the rest, its fuel cut off)",
                s.friction_brake_energy_wh
            ),
        ),
    );
    let gears: Vec<String> = f.steps_in_gear.iter().map(|n| n.to_string()).collect();
    let gears = if hydrogen {
        "none: a fuel-cell car".to_string()
    } else if gears.is_empty() {
        "none: the engine's speed is free (a power split or a series hybrid)".to_string()
    } else {
        format!(
            "steps in each gear {}; {} shifts",
            gears.join(" / "),
            f.shifts
        )
    };
    replace(rows, "SOC", ("gears", gears));
    replace(
        rows,
        "range",
        (
            "range",
            format!("{:.0} km on a full tank at this consumption", s.range_km),
        ),
    );
    replace(rows, "losses", ("losses", format!(
        "engine heat {:.1}, friction {:.1}, pumping {:.1}, gearbox {:.1}, clutch {:.1}, final drive {:.1}, alternator {:.1}, aux {:.1} Wh",
        wh("engine_heat_wh"), wh("engine_friction_wh"), wh("engine_pumping_wh"), wh("gearbox_wh"),
        wh("clutch_slip_wh"), wh("driveline_wh"), wh("alternator_wh"), wh("aux_wh")
    )));
}

/// Prints a vehicle run's summary.
pub fn vehicle_table(
    out: &mut impl Write,
    s: &evsim::results::VehicleSummary,
    elapsed: Duration,
    dir: &Path,
    written: &[PathBuf],
) -> io::Result<()> {
    writeln!(out, "evsim · {} on {}", s.vehicle, s.cycle)?;
    let l = &s.ledger;
    let wh = |key: &str| l.wh(key).unwrap_or(0.0);
    let rows: Vec<(&str, String)> = vec![
        (
            "distance",
            format!(
                "{:.3} km of {:.3} km in {:.0} s",
                s.distance_km, s.target_distance_km, s.duration_s
            ),
        ),
        (
            "battery energy",
            format!(
                "{:.1} Wh/km  ({:.1} Wh/mi)",
                s.consumption_wh_per_km, s.consumption_wh_per_mi
            ),
        ),
        (
            "wall energy",
            format!(
                "{:.1} Wh/mi  ({:.1} MPGe unadjusted)",
                s.consumption_wh_per_mi_wall, s.mpge_unadjusted
            ),
        ),
        (
            "wheel energy",
            format!(
                "+{:.1} / {:.1} Wh",
                s.wheel_energy_positive_wh, s.wheel_energy_negative_wh
            ),
        ),
        (
            "regenerated",
            format!(
                "{:.1} Wh into the battery; friction brakes {:.1} Wh",
                -s.regen_energy_wh, s.friction_brake_energy_wh
            ),
        ),
        ("SOC", format!("{:.4} → {:.4}", s.soc_initial, s.soc_final)),
        (
            "range",
            format!(
                "{:.0} km: the {:.1} kWh usable at this cycle's consumption, unadjusted (`evsim label` gives the label's)",
                s.range_km, s.usable_energy_kwh
            ),
        ),
        (
            "trace",
            if s.trace_miss_max_kmh > 0.1 {
                format!(
                    "missed by up to {:.1} km/h for {:.0} s",
                    s.trace_miss_max_kmh, s.trace_miss_seconds
                )
            } else {
                "followed".to_string()
            },
        ),
        (
            "losses",
            format!(
                "motor {:.1}, inverter {:.1}, driveline {:.1}, battery {:.1}, aux {:.1} Wh",
                wh("motor_wh"),
                wh("inverter_wh"),
                wh("driveline_wh"),
                wh("battery_resistive_wh"),
                wh("aux_wh")
            ),
        ),
        ("ledger closure", closure(l.closure_relative_error)),
        ("run time", format!("{:.3} ms", elapsed.as_secs_f64() * 1e3)),
    ];
    let mut rows = rows;
    if let Some(f) = &s.fuel {
        fuel_rows(&mut rows, s, f);
        if let Some(h) = &s.hybrid {
            hybrid::rows(&mut rows, s, h);
        }
    } else if let Some(w) = s.ftp_weighted_wh_per_mi_wall {
        rows.insert(
            3,
            (
                "FTP weighted",
                format!("{w:.1} Wh/mi wall (0.43 cold-start, 0.57 hot-start UDDS)"),
            ),
        );
    }
    if let Some(t) = &s.thermal {
        let at = rows.len() - 2;
        rows.splice(
            at..at,
            [
                (
                    "ambient",
                    format!(
                        "{:.1} °C; cabin {:.1} → {:.1} °C, pack {:.1} → {:.1} °C (resistance ×{:.2} → ×{:.2})",
                        t.ambient_c,
                        t.cabin_start_c,
                        t.cabin_end_c,
                        t.pack_start_c,
                        t.pack_end_c,
                        t.resistance_factor_start,
                        t.resistance_factor_end
                    ),
                ),
                (
                    "HVAC",
                    format!(
                        "heating {:.1} Wh (heat pump {:.1}, resistance {:.1}), cooling {:.1} Wh; {:.1} Wh of heat into the cabin",
                        t.heat_pump_wh + t.resistance_heater_wh,
                        t.heat_pump_wh,
                        t.resistance_heater_wh,
                        t.air_conditioning_wh,
                        t.cabin_hvac_heat_wh
                    ),
                ),
            ],
        );
        if let (Some(a), Some(b)) = (t.charge_limit_start_kw, t.charge_limit_end_kw) {
            let at = rows.len() - 2;
            rows.insert(
                at,
                (
                    "regen limit",
                    format!("{a:.1} → {b:.1} kW by the pack's temperature"),
                ),
            );
        }
    }
    print_rows(out, &rows)?;
    print_written(
        out,
        dir,
        written,
        rows.iter().map(|r| r.0.len()).max().unwrap_or(0),
    )
}

fn print_rows(out: &mut impl Write, rows: &[(&str, String)]) -> io::Result<()> {
    let width = rows.iter().map(|r| r.0.len()).max().unwrap_or(0);
    for (k, v) in rows {
        let v = no_negative_zero(v);
        writeln!(out, "  {k:<width$}  {v}")?;
    }
    Ok(())
}

/// `text` with the sign dropped from every number that prints as zero ("-0.0 Wh" is "0.0 Wh":
/// a figure rounded to nothing has no sign worth showing).
pub fn no_negative_zero(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    for (i, ch) in text.char_indices() {
        if ch == '-' && (i == 0 || !b[i - 1].is_ascii_alphanumeric()) {
            // The number that follows: digits, a point, digits.
            let end = b[i + 1..]
                .iter()
                .position(|c| !(c.is_ascii_digit() || *c == b'.'))
                .map_or(b.len(), |n| i + 1 + n);
            let number = &text[i + 1..end];
            if !number.is_empty()
                && number.bytes().any(|c| c.is_ascii_digit())
                && number.bytes().all(|c| c == b'0' || c == b'.')
            {
                continue;
            }
        }
        out.push(ch);
    }
    out
}

fn print_written(
    out: &mut impl Write,
    dir: &Path,
    written: &[PathBuf],
    width: usize,
) -> io::Result<()> {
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
    )
}

/// Prints the performance figures.
pub fn perf_table(
    out: &mut impl Write,
    p: &evsim::run::perf::Performance,
    dir: &Path,
    written: &[PathBuf],
) -> io::Result<()> {
    writeln!(out, "evsim perf · {}", p.vehicle)?;
    if let Some(t) = p.ambient_c {
        writeln!(out, "  the pack soaked at {t:.1} °C")?;
    }
    let secs = |v: Option<f64>| v.map_or("not reached".to_string(), |s| format!("{s:.2} s"));
    let rows: Vec<(&str, String)> = vec![
        ("0-100 km/h", secs(p.zero_to_100_kmh_s)),
        ("0-60 mph", secs(p.zero_to_60_mph_s)),
        ("80-120 km/h", secs(p.passing_80_120_kmh_s)),
        ("top speed", format!("{:.1} km/h", p.top_speed_kmh)),
        (
            "grade held at 50 km/h",
            format!("{:.1} %", p.max_grade_at_50_kmh_pct),
        ),
        ("hill start", format!("{:.1} %", p.hill_start_grade_pct)),
    ];
    print_rows(out, &rows)?;
    print_written(
        out,
        dir,
        written,
        rows.iter().map(|r| r.0.len()).max().unwrap_or(0),
    )
}

/// The DC drive train's lines after a forward run.
pub fn dc_drive_lines(
    out: &mut impl Write,
    d: &evsim::powertrain::dc::results::DcDriveSummary,
) -> io::Result<()> {
    writeln!(
        out,
        "  DC drive: armature up to {:.0} A and {:.0} V; voltage limit reached on {} step(s)",
        d.armature_current_peak_a, d.armature_voltage_peak_v, d.voltage_limited_steps
    )?;
    if d.gain_controller {
        writeln!(
            out,
            "  gain loop: B_err {:.1} V at the start, within 1 V after {:.2} s and {:.1} % of the time K is free; \
             peak {:.2} V at t = {:.1} s; K {:.3} to {:.3}; K at its floor {:.0} s",
            d.battery_error_initial_v,
            d.battery_error_settling_s,
            100.0 * d.battery_error_fraction_within_1v,
            d.battery_error_peak_after_settling_v,
            d.battery_error_peak_time_s,
            d.gain_min,
            d.gain_max,
            d.gain_saturated_s
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::no_negative_zero;

    #[test]
    fn numbers_that_print_as_zero_lose_their_sign() {
        assert_eq!(no_negative_zero("-0.0 Wh"), "0.0 Wh");
        assert_eq!(no_negative_zero("+12.5 / -0.0 Wh"), "+12.5 / 0.0 Wh");
        assert_eq!(no_negative_zero("-0 km"), "0 km");
        assert_eq!(no_negative_zero("-0.05 Wh"), "-0.05 Wh");
        assert_eq!(no_negative_zero("-413.5 Wh"), "-413.5 Wh");
        assert_eq!(no_negative_zero("0.100 to 2.920"), "0.100 to 2.920");
        assert_eq!(no_negative_zero("UDDS-0.0"), "UDDS-0.0");
        assert_eq!(no_negative_zero("a - b"), "a - b");
    }
}
