//! Writing a run's results into an output folder.

use std::fs;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// What to write besides `summary.json`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SaveOptions {
    /// Write `timeseries.csv` (needs a recorded history).
    pub timeseries: bool,
    /// Write the plots as SVG and PNG (needs a recorded history).
    pub plots: bool,
}

impl Default for SaveOptions {
    fn default() -> Self {
        Self {
            timeseries: true,
            plots: true,
        }
    }
}

/// Writes named columns as a CSV file at `path`.
pub fn write_csv(path: PathBuf, columns: &[(&str, &[f64])]) -> Result<PathBuf> {
    let file = fs::File::create(&path).map_err(write_error(&path))?;
    super::csv_writer::write_columns_csv(columns, BufWriter::new(file))
        .map_err(write_error(&path))?;
    Ok(path)
}

pub(crate) fn write_error(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Write {
        path: path.to_path_buf(),
        source,
    }
}

/// Creates the output folder `dir` (and its parents) where it does not exist; a file of that
/// name is an error saying so, where the system would say only that it exists.
pub fn create_folder(dir: &Path) -> Result<()> {
    if dir.is_file() {
        return Err(Error::Write {
            path: dir.to_path_buf(),
            source: std::io::Error::other("it is a file, not a folder"),
        });
    }
    fs::create_dir_all(dir).map_err(write_error(dir))
}

/// Writes a value as pretty-printed JSON (with a final line end) and returns the path.
pub fn write_json(path: &Path, value: &impl serde::Serialize) -> Result<PathBuf> {
    let json = super::text::json_text(&path.display().to_string(), value)?;
    write_text(path, &json)
}

/// Writes `text` at `path` and returns the path.
fn write_text(path: &Path, text: &str) -> Result<PathBuf> {
    fs::write(path, text).map_err(write_error(path))?;
    Ok(path.to_path_buf())
}

/// Writes a vehicle run's `summary.json`, `timeseries.csv` and plots into `dir`; a forward
/// run's `summary.json` adds `mode`, the trace error and the EPA tolerance report to the same
/// figures, and a DC drive's its own file and plot.
pub fn save_vehicle_run(
    run: &crate::results::Run,
    vehicle: &crate::vehicle::Vehicle,
    dir: &Path,
    options: SaveOptions,
) -> Result<Vec<PathBuf>> {
    let mut written = save_vehicle_files(run, vehicle, dir, options)?;
    let Some(forward) = &run.forward else {
        return Ok(written);
    };
    if let Some(h) = forward.dc_history.as_ref().filter(|h| !h.is_empty()) {
        if options.timeseries {
            written.push(write_csv(dir.join("dc_drive.csv"), &h.columns())?);
        }
        if options.plots {
            written.extend(write_chart(dir, &dc_drive_figure(h, &vehicle.name))?);
        }
    }
    Ok(written)
}

/// [`save_vehicle_run`] but for a forward run's DC drive files.
fn save_vehicle_files(
    run: &crate::results::Run,
    vehicle: &crate::vehicle::Vehicle,
    dir: &Path,
    options: SaveOptions,
) -> Result<Vec<PathBuf>> {
    create_folder(dir)?;
    let mut written = Vec::new();
    let summary = super::text::summary_json(run)?;
    written.push(write_text(&dir.join("summary.json"), &summary)?);
    if let Some(thermal) = &run.thermal {
        if options.timeseries {
            written.push(write_csv(dir.join("thermal.csv"), &thermal.columns())?);
        }
        if options.plots {
            let figure = crate::thermal::charts::thermal_figure(
                thermal,
                &run.summary.vehicle,
                &run.summary.cycle,
            );
            written.extend(write_chart(dir, &figure)?);
        }
    }
    let Some(history) = &run.history else {
        return Ok(written);
    };
    if let Some(columns) = super::text::timeseries_columns(run).filter(|_| options.timeseries) {
        let columns = super::text::views(&columns);
        written.push(write_csv(dir.join("timeseries.csv"), &columns)?);
    }
    if options.plots {
        for figure in super::vehicle_plots::vehicle_figures(history, &run.summary, vehicle) {
            written.extend(write_chart(dir, &figure)?);
        }
        let charts = super::vehicle_plots::vehicle_charts(history, &run.summary, vehicle);
        if let Some(map) = &charts.efficiency_map {
            written.extend(write_chart(dir, map)?);
        }
        written.extend(write_chart(dir, &charts.ledger)?);
    }
    Ok(written)
}

/// Writes one chart as SVG and PNG; returns their paths.
pub fn write_chart(dir: &Path, chart: &impl super::plot::Chart) -> Result<[PathBuf; 2]> {
    let svg = dir.join(format!("{}.svg", chart.name()));
    fs::write(&svg, super::plot::to_svg(chart)?).map_err(write_error(&svg))?;
    let png = dir.join(format!("{}.png", chart.name()));
    fs::write(&png, super::plot::to_png(chart)?).map_err(write_error(&png))?;
    Ok([svg, png])
}

/// Writes a cycle's trace (`NAME.csv`: time, speed in km/h, grade in %) and its plot.
pub fn save_cycle(cycle: &crate::cycle::SpeedCycle, dir: &Path) -> Result<Vec<PathBuf>> {
    create_folder(dir)?;
    let kmh: Vec<f64> = cycle.speed_mps().iter().map(|v| v * 3.6).collect();
    let pct: Vec<f64> = cycle.grade().iter().map(|g| g * 100.0).collect();
    let columns = [
        ("time_s", cycle.time_s()),
        ("speed_kmh", &kmh[..]),
        ("grade_pct", &pct[..]),
    ];
    let path = write_csv(dir.join(format!("{}.csv", cycle.name())), &columns)?;
    let s = cycle.stats();
    let figure = super::plot::Figure {
        name: cycle.name().to_string(),
        title: format!(
            "{}: {:.0} s, {:.2} km, max {:.1} km/h",
            cycle.name(),
            s.duration_s,
            s.distance_m / 1000.0,
            s.max_speed_mps * 3.6
        ),
        x_label: "time (s)".into(),
        x: cycle.time_s(),
        panels: vec![super::plot::Panel::new(
            "speed (km/h)",
            vec![super::plot::Series::new("", &kmh, 1.0)],
        )],
    };
    let mut written = vec![path];
    written.extend(write_chart(dir, &figure)?);
    Ok(written)
}

/// The DC drive train over a forward run: armature voltage, current (mean and target), and the
/// gain loop's K and battery error (the error's in-step peaks, as the loop runs at 1 ms).
fn dc_drive_figure<'a>(
    h: &'a crate::powertrain::dc::results::DcDriveHistory,
    vehicle: &str,
) -> super::plot::Figure<'a> {
    use super::plot::{Figure, Panel, Series};
    Figure {
        name: "dc_drive".into(),
        title: format!("DC drive, forward: {vehicle}"),
        x_label: "time (s)".into(),
        x: &h.time_s,
        panels: vec![
            Panel::new(
                "armature voltage (V)",
                vec![Series::new("", &h.armature_voltage_v, 1.0)],
            ),
            Panel::new(
                "armature current (A)",
                vec![
                    Series::new("mean over step", &h.armature_current_a, 1.0),
                    Series::new("target", &h.armature_current_target_a, 1.0),
                ],
            ),
            Panel::new(
                "converter gain K",
                vec![Series::new("", &h.controller_gain, 1.0)],
            ),
            Panel::new(
                "battery error (V)",
                vec![Series::new(
                    "peak within step",
                    &h.battery_error_step_peak_v,
                    1.0,
                )],
            ),
        ],
    }
}

/// Writes `perf.json` and the acceleration run's plot.
pub fn save_performance(p: &crate::run::perf::Performance, dir: &Path) -> Result<Vec<PathBuf>> {
    create_folder(dir)?;
    let mut written = vec![write_json(&dir.join("perf.json"), p)?];
    let figure = super::plot::Figure {
        name: "acceleration".into(),
        title: format!("Full-throttle acceleration: {}", p.vehicle),
        x_label: "time (s)".into(),
        x: &p.acceleration_time_s,
        panels: vec![super::plot::Panel::new(
            "speed (km/h)",
            vec![super::plot::Series::new("", &p.acceleration_speed_kmh, 1.0)],
        )],
    };
    written.extend(write_chart(dir, &figure)?);
    Ok(written)
}
