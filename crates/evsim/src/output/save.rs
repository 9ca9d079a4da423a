//! Writing a run's results into an output folder.

use std::fs;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use super::csv_writer::write_paper_csv;
use super::paper_plots::paper_figures;
use crate::error::{Error, Result};
use crate::sim::paper::PaperRun;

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

fn write_error(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Write {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes `summary.json`, `timeseries.csv` and the plots into `dir` (created if missing);
/// returns the files written.
pub fn save_paper_run(run: &PaperRun, dir: &Path, options: SaveOptions) -> Result<Vec<PathBuf>> {
    fs::create_dir_all(dir).map_err(write_error(dir))?;
    let mut written = Vec::new();
    let path = dir.join("summary.json");
    let json = serde_json::to_string_pretty(&run.summary).map_err(|e| Error::Write {
        path: path.clone(),
        source: std::io::Error::other(e),
    })?;
    fs::write(&path, json + "\n").map_err(write_error(&path))?;
    written.push(path);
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
            let svg = dir.join(format!("{}.svg", figure.name));
            fs::write(&svg, figure.to_svg()?).map_err(write_error(&svg))?;
            let png = dir.join(format!("{}.png", figure.name));
            fs::write(&png, figure.to_png()?).map_err(write_error(&png))?;
            written.push(svg);
            written.push(png);
        }
    }
    Ok(written)
}
