//! A sweep's results in Parquet (feature `parquet`): a slice written into a file, and the
//! shards of one design joined.
//!
//! A Parquet file is only readable once its footer is written, so it cannot be appended to: the
//! rows go to `NAME.part`, renamed to `NAME` when the footer is written. A resumed slice keeps a
//! finished file of the same slice (the footer's `evsim-sweep` key holds the same marker as the
//! `.meta` sidecar) and runs an unfinished slice again from its first case.

use std::fs;
use std::path::{Path, PathBuf};

use super::parquet::{Columns, ParquetReader, ParquetWriter};
use super::run::Row;
use super::shards::{shards, write_meta, Design, Marker, Writing, Written};
use super::spec::Sweep;
use crate::error::{Error, Result};

/// The footer key holding the slice marker.
const MARKER_KEY: &str = "evsim-sweep";

/// `NAME.part`, where a Parquet file is written until its footer is.
pub fn part_path(path: &Path) -> PathBuf {
    let mut name = path.as_os_str().to_owned();
    name.push(".part");
    PathBuf::from(name)
}

fn rename(from: &Path, to: &Path) -> Result<()> {
    fs::rename(from, to).map_err(|source| Error::Write {
        path: to.to_path_buf(),
        source,
    })
}

/// Runs slice `marker` into the Parquet file `path`: see [`Sweep::write_results`].
pub(super) fn write(
    sweep: &Sweep,
    path: &Path,
    marker: &Marker,
    how: Writing,
    mut progress: impl FnMut(&[Row], usize),
) -> Result<Written> {
    let range = marker.range();
    let meta = marker.line();
    let part = part_path(path);
    if how.resume && path.exists() {
        let reader = ParquetReader::open(path).map_err(|e| {
            shards(
                path,
                format!("--resume: cannot be read (remove it or drop --resume): {e}"),
            )
        })?;
        if reader.key_value(MARKER_KEY) != Some(meta.as_str()) {
            return Err(shards(
                path,
                format!("was written by another sweep or shard (its footer's {MARKER_KEY} marker differs); remove it or drop --resume"),
            ));
        }
        if reader.num_rows() == range.len() {
            progress(&[], range.len());
            return Ok(Written::default());
        }
    }
    write_meta(path, marker)?;
    let mut w = ParquetWriter::for_sweep(&part, sweep, &[(MARKER_KEY.into(), meta)])?;
    let mut done = Written {
        ran: range.len(),
        ..Written::default()
    };
    let mut cases = 0;
    sweep.run_range(range, how.chunk, |rows| {
        for row in rows {
            if let Err(e) = &row.outcome {
                done.failed += 1;
                done.first_error.get_or_insert_with(|| e.clone());
            }
        }
        w.write_rows(sweep, rows)?;
        cases += rows.len();
        progress(rows, cases);
        Ok(())
    })?;
    w.finish()?;
    rename(&part, path)?;
    Ok(done)
}

/// Joins Parquet shards into `out`, refusing a missing or duplicated case; the shards are read
/// in the order of their slices, a row group at a time, so memory stays bounded. Returns the
/// number of cases.
pub(super) fn merge(files: &[PathBuf], out: &Path) -> Result<usize> {
    let mut design = Design::new();
    let mut inputs = Vec::new();
    for f in files {
        let reader = ParquetReader::open(f)?;
        let m = reader
            .key_value(MARKER_KEY)
            .and_then(Marker::parse)
            .ok_or_else(|| {
                shards(
                    f,
                    format!(
                        "no {MARKER_KEY} marker in its footer: not an evsim sweep results file"
                    ),
                )
            })?;
        let slice = (m.start, m.end);
        design.take(f, m)?;
        if let Some((_, _, first)) = inputs.first() {
            if ParquetReader::parameters(first) != reader.parameters()
                || first.figures() != reader.figures()
            {
                return Err(shards(f, "its columns differ from the other files'"));
            }
        }
        inputs.push((slice, f, reader));
    }
    let whole = design.whole();
    inputs.sort_by_key(|i| i.0);
    let (parameters, figures) = inputs
        .first()
        .map_or((Vec::new(), super::Figures::Vehicle), |i| {
            (i.2.parameters().to_vec(), i.2.figures())
        });
    let part = part_path(out);
    let mut w = ParquetWriter::create(
        &part,
        &parameters,
        figures,
        &[(MARKER_KEY.into(), whole.line())],
    )?;
    let copied = copy_cases(&inputs, whole.total, out, &mut w);
    if let Err(e) = copied {
        drop(w);
        let _ = fs::remove_file(&part);
        return Err(e);
    }
    w.finish()?;
    rename(&part, out)?;
    write_meta(out, &whole)?;
    Ok(whole.total)
}

/// Copies each case once into `w`, in case order; fails on a duplicated or missing case.
fn copy_cases(
    inputs: &[((usize, usize), &PathBuf, ParquetReader)],
    total: usize,
    out: &Path,
    w: &mut ParquetWriter,
) -> Result<()> {
    let mut check = Check::default();
    for (_, f, reader) in inputs {
        for g in 0..reader.num_row_groups() {
            let columns = reader.read_row_group(g)?;
            let mut keep = Columns::new(reader.parameters().len(), reader.figures().len());
            for (i, &case) in columns.case.iter().enumerate() {
                let case = usize::try_from(case)
                    .ok()
                    .filter(|&c| c < total)
                    .ok_or_else(|| shards(f, format!("case {case} is not one of 0..{total}")))?;
                if check.next(case) {
                    keep.push_from(&columns, i);
                }
            }
            w.write_columns(&keep)?;
        }
    }
    check.next_bound(total);
    check.result(out, total)
}

/// Cases seen in increasing order of slice: duplicates and gaps, in bounded memory.
#[derive(Default)]
struct Check {
    expected: usize,
    duplicates: usize,
    duplicate: Option<usize>,
    missing: usize,
    examples: Vec<usize>,
}

impl Check {
    /// Records `case`; false when it was seen already.
    fn next(&mut self, case: usize) -> bool {
        if case < self.expected {
            self.duplicates += 1;
            self.duplicate.get_or_insert(case);
            return false;
        }
        self.next_bound(case);
        self.expected = case + 1;
        true
    }

    /// Records the cases from the next expected one up to `bound` (excluded) as missing.
    fn next_bound(&mut self, bound: usize) {
        if bound > self.expected {
            self.missing += bound - self.expected;
            let room = 5usize.saturating_sub(self.examples.len());
            self.examples.extend((self.expected..bound).take(room));
        }
    }

    fn result(&self, out: &Path, total: usize) -> Result<()> {
        if let Some(case) = self.duplicate {
            return Err(shards(
                out,
                format!("{} case(s) appear twice, e.g. case {case}", self.duplicates),
            ));
        }
        if self.missing > 0 {
            return Err(shards(
                out,
                format!(
                    "{} of {total} cases are missing, e.g. {:?}: is a shard missing or unfinished?",
                    self.missing, self.examples
                ),
            ));
        }
        Ok(())
    }
}
