//! Writing a paper run into an output folder: `summary.json`, `timeseries.csv` (the paper's
//! five signal groups, the quadrant last) and the figures.

use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use super::plots::paper_figures;
use super::{PaperHistory, PaperRun};
use crate::error::Result;
use crate::output::save::write_error;
use crate::output::{create_folder, write_chart, write_json, SaveOptions};

/// Writes `summary.json`, `timeseries.csv` and the plots into `dir` (created if missing);
/// returns the files written.
pub fn save_paper_run(run: &PaperRun, dir: &Path, options: SaveOptions) -> Result<Vec<PathBuf>> {
    create_folder(dir)?;
    let mut written = Vec::new();
    written.push(write_json(&dir.join("summary.json"), &run.summary)?);
    let Some(history) = &run.history else {
        return Ok(written);
    };
    if options.timeseries {
        let path = dir.join("timeseries.csv");
        let file = fs::File::create(&path).map_err(write_error(&path))?;
        write_paper_csv(history, BufWriter::new(file)).map_err(write_error(&path))?;
        written.push(path);
    }
    if options.plots {
        for figure in paper_figures(history) {
            written.extend(write_chart(dir, &figure)?);
        }
    }
    Ok(written)
}

/// Writes a paper-model history as CSV (numeric columns, then `quadrant`).
pub fn write_paper_csv<W: Write>(history: &PaperHistory, mut out: W) -> std::io::Result<()> {
    let columns = history.columns();
    let header: Vec<&str> = columns.iter().map(|c| c.0).chain(["quadrant"]).collect();
    writeln!(out, "{}", header.join(","))?;
    let mut line = String::with_capacity(256);
    for i in 0..history.len() {
        line.clear();
        for (_, values) in &columns {
            use std::fmt::Write as _;
            let _ = write!(line, "{},", values[i]);
        }
        line.push_str(&history.quadrant[i].to_string());
        line.push('\n');
        out.write_all(line.as_bytes())?;
    }
    out.flush()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::paper::results::PaperSample;

    #[test]
    fn header_and_rows() {
        let mut h = PaperHistory::default();
        h.push(&PaperSample {
            time_s: 0.5,
            speed_rad_s: 10.0,
            torque_nm: -2.0,
            motor_voltage_v: 30.0,
            motor_current_a: -1.0,
            battery_voltage_v: 200.0,
            battery_current_a: -0.15,
            battery_error_v: 0.25,
            gain: 0.15,
        });
        let mut out = Vec::new();
        write_paper_csv(&h, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next().unwrap(),
            "time_s,speed_rad_s,torque_nm,road_power_w,motor_voltage_v,motor_current_a,motor_power_w,\
             battery_voltage_v,battery_current_a,battery_power_w,battery_error_v,gain,quadrant"
        );
        assert_eq!(
            lines.next().unwrap(),
            "0.5,10,-2,-20,30,-1,-30,200,-0.15,-30,0.25,0.15,4"
        );
    }
}
