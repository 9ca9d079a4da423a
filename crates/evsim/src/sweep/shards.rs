//! A sweep's results files and their shards: which slice of which design a file holds (a
//! [`Marker`], in `NAME.meta` beside it), running a slice into a file (CSV, appended to on
//! `resume`; or Parquet, see `shards_parquet`), and joining the shards of one design into the
//! whole, refusing shards of another design and a missing or duplicated case.

use std::fs::{self, File, OpenOptions};
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::ops::Range;
use std::path::{Path, PathBuf};

use super::run::{shard_range, Row};
use super::spec::Sweep;
use crate::error::{Error, Result};

/// Which slice of which sweep a results file holds: the design's identity
/// ([`Sweep::design_id`]), the number of cases, the slice and its cases.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Marker {
    /// The design's identity ("" in a file written before the markers carried it).
    pub design: String,
    /// Cases of the whole sweep.
    pub total: usize,
    /// The slice, `(i, n)`: the `i`-th of `n`, from 1.
    pub shard: (usize, usize),
    /// The slice's first case.
    pub start: usize,
    /// The case after its last.
    pub end: usize,
}

impl Marker {
    /// The marker of slice `shard` (`(i, n)`, from 1) of `sweep`.
    pub fn of(sweep: &Sweep, shard: (usize, usize)) -> Self {
        let total = sweep.total_cases();
        let range = shard_range(total, shard.0 - 1, shard.1);
        Marker {
            design: sweep.design_id(),
            total,
            shard,
            start: range.start,
            end: range.end,
        }
    }

    /// Its cases.
    pub fn range(&self) -> Range<usize> {
        self.start..self.end
    }

    /// The line it is written as.
    pub fn line(&self) -> String {
        format!(
            "evsim-sweep design={} total={} shard={}/{} start={} end={}",
            self.design, self.total, self.shard.0, self.shard.1, self.start, self.end
        )
    }

    /// A marker's line, read back.
    pub fn parse(line: &str) -> Option<Self> {
        let rest = line.trim().strip_prefix("evsim-sweep ")?;
        let field = |k: &str| {
            rest.split(' ')
                .find_map(|kv| kv.strip_prefix(k)?.strip_prefix('='))
        };
        let get = |k: &str| field(k)?.parse::<usize>().ok();
        let shard = field("shard")
            .and_then(|s| s.split_once('/'))
            .and_then(|(i, n)| Some((i.parse().ok()?, n.parse().ok()?)))
            .unwrap_or((1, 1));
        Some(Marker {
            design: field("design").unwrap_or_default().to_string(),
            total: get("total")?,
            shard,
            start: get("start")?,
            end: get("end")?,
        })
    }

    /// Whether `m` (of file `f`) belongs to the same design and sweep as this one (the first
    /// shard's): an error saying how it differs.
    fn same_design(&self, f: &Path, m: &Marker) -> Result<()> {
        let name = |d: &str| {
            if d.is_empty() {
                "none".to_string()
            } else {
                d.to_string()
            }
        };
        if m.design != self.design {
            return Err(shards(
                f,
                format!(
                    "belongs to another sweep design ({}, the first file's is {}): a different sweep file, base vehicle, cycle or evsim version",
                    name(&m.design),
                    name(&self.design)
                ),
            ));
        }
        if m.total != self.total {
            return Err(shards(
                f,
                format!(
                    "belongs to a sweep of {} cases, the others to one of {}",
                    m.total, self.total
                ),
            ));
        }
        Ok(())
    }
}

/// A results file's problem.
pub(super) fn shards(path: &Path, message: impl Into<String>) -> Error {
    Error::Results {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

/// The slice `I/N` (from 1) a `--shard` argument names; the error says what is wrong with it.
pub fn parse_shard(s: &str) -> std::result::Result<(usize, usize), String> {
    let bad = |why: &str| format!("--shard {s}: {why}");
    let (i, n) = s
        .split_once('/')
        .ok_or_else(|| bad("expected I/N, e.g. 3/16"))?;
    let (i, n): (usize, usize) = match (i.trim().parse(), n.trim().parse()) {
        (Ok(i), Ok(n)) => (i, n),
        _ => return Err(bad("expected two whole numbers I/N, e.g. 3/16")),
    };
    if n == 0 || i == 0 || i > n {
        return Err(bad("expected 1 ≤ I ≤ N"));
    }
    Ok((i, n))
}

/// `NAME.meta`, beside results file `NAME`.
pub fn meta_path(results: &Path) -> PathBuf {
    let mut name = results.as_os_str().to_owned();
    name.push(".meta");
    PathBuf::from(name)
}

/// Writes `marker` into `.meta` beside results file `path`.
pub fn write_meta(path: &Path, marker: &Marker) -> Result<()> {
    let meta = meta_path(path);
    fs::write(&meta, format!("{}\n", marker.line())).map_err(|source| Error::Write {
        path: meta.clone(),
        source,
    })
}

/// The formats a results file is written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// One header row and one row per case.
    Csv,
    /// Columns, with the marker in the footer (feature `parquet`).
    Parquet,
}

impl Format {
    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Csv => "csv",
            Format::Parquet => "parquet",
        }
    }

    /// The format's name.
    pub fn name(self) -> &'static str {
        match self {
            Format::Csv => "CSV",
            Format::Parquet => "Parquet",
        }
    }

    /// The format of the file at `path`, by its first bytes (Parquet's magic, else CSV).
    pub fn of_file(path: &Path) -> Result<Self> {
        use std::io::Read as _;
        let text = path.to_string_lossy();
        if !path.exists() && (text.contains('*') || text.contains('?')) {
            return Err(shards(
                path,
                "no file matches (the shell passes a pattern that matches nothing as it is)",
            ));
        }
        let mut magic = [0u8; 4];
        let mut f = File::open(path).map_err(|source| Error::Read {
            path: path.to_path_buf(),
            source,
        })?;
        let parquet = f.read_exact(&mut magic).is_ok() && &magic == b"PAR1";
        Ok(if parquet {
            Format::Parquet
        } else {
            Format::Csv
        })
    }
}

/// What writing a slice did: cases run, and how many of them could not run.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Written {
    /// Cases run (those a resumed file already held are not counted).
    pub ran: usize,
    /// Cases that could not run.
    pub failed: usize,
    /// The first failing case's reason.
    pub first_error: Option<String>,
}

impl Written {
    fn count(&mut self, rows: &[Row]) {
        for row in rows {
            if let Err(e) = &row.outcome {
                self.failed += 1;
                self.first_error.get_or_insert_with(|| e.clone());
            }
        }
    }
}

/// How a slice is written: the format, whether to resume a file already there, the cases run
/// at a time between writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Writing {
    /// The file's format.
    pub format: Format,
    /// Whether to keep what a file of the same slice already holds and run only the rest.
    pub resume: bool,
    /// Cases run between two writes (and two calls of the progress function).
    pub chunk: usize,
}

impl Sweep {
    /// Runs slice `marker` of this sweep into the results file `path` (and its `.meta`), as
    /// `how` says, handing each chunk's rows to `progress` (case order) as it is written.
    pub fn write_results(
        &self,
        path: &Path,
        marker: &Marker,
        how: Writing,
        progress: impl FnMut(&[Row], usize),
    ) -> Result<Written> {
        match how.format {
            Format::Csv => self.write_csv(path, marker, how, progress),
            #[cfg(feature = "parquet")]
            Format::Parquet => super::shards_parquet::write(self, path, marker, how, progress),
            #[cfg(not(feature = "parquet"))]
            Format::Parquet => Err(no_parquet(path)),
        }
    }

    /// [`Sweep::write_results`] in CSV: with `how.resume`, after the rows a file of the same
    /// slice already holds (a half-written last line cut off). `progress` gets each chunk's
    /// rows and the cases done so far.
    fn write_csv(
        &self,
        path: &Path,
        marker: &Marker,
        how: Writing,
        mut progress: impl FnMut(&[Row], usize),
    ) -> Result<Written> {
        let range = marker.range();
        let header = self.csv_header();
        let start = if how.resume && path.exists() {
            resume_point(path, marker, &header, range.start)?
        } else {
            range.start
        };
        write_meta(path, marker)?;
        let write_error = |source| Error::Write {
            path: path.to_path_buf(),
            source,
        };
        let file = if start > range.start {
            OpenOptions::new().append(true).open(path)
        } else {
            File::create(path)
        }
        .map_err(write_error)?;
        let mut w = BufWriter::with_capacity(1 << 20, file);
        if start == range.start {
            writeln!(w, "{header}").map_err(write_error)?;
        }
        let mut done = Written {
            ran: range.end - start,
            ..Written::default()
        };
        let mut cases = start - range.start;
        progress(&[], cases);
        self.run_range(start..range.end, how.chunk, |rows| {
            done.count(rows);
            w.write_all(self.csv_lines(rows).as_bytes())
                .map_err(write_error)?;
            w.flush().map_err(write_error)?;
            cases += rows.len();
            progress(rows, cases);
            Ok(())
        })?;
        Ok(done)
    }
}

#[cfg(not(feature = "parquet"))]
fn no_parquet(path: &Path) -> Error {
    shards(
        path,
        "this evsim was built without Parquet support: build it with `--features parquet` (e.g. cargo build --release --features parquet)",
    )
}

/// Checks an existing results file against this slice and returns the first case not yet in
/// it, cutting off a half-written last line.
fn resume_point(path: &Path, marker: &Marker, header: &str, start: usize) -> Result<usize> {
    let other = |what: &str| {
        shards(
            path,
            format!("was written by another sweep or shard ({what} differs); remove it or drop --resume"),
        )
    };
    let old = fs::read_to_string(meta_path(path)).unwrap_or_default();
    if old.trim() != marker.line() {
        return Err(other("its .meta file"));
    }
    let text = crate::error::read_text(path)?;
    let mut lines = text.split_inclusive('\n');
    if lines.next().unwrap_or("").trim_end() != header {
        return Err(other("the header"));
    }
    let (mut keep, mut last) = (header.len() + 1, None);
    for line in lines {
        if !line.ends_with('\n') {
            break;
        }
        let index: usize = line
            .split(',')
            .next()
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| shards(path, "a row has no case number"))?;
        keep += line.len();
        last = Some(index);
    }
    OpenOptions::new()
        .write(true)
        .open(path)
        .and_then(|f| f.set_len(keep as u64))
        .map_err(|source| Error::Write {
            path: path.to_path_buf(),
            source,
        })?;
    Ok(last.map_or(start, |i| i + 1))
}

mod merge;
#[cfg(feature = "parquet")]
pub(super) use merge::Design;
pub use merge::{merge, Merged};

#[cfg(test)]
mod tests;
