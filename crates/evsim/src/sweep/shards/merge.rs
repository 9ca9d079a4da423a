//! Joining the shards of one design into the whole: refusing shards of another design and a
//! missing or duplicated case, nothing left at the output where it fails.

use super::*;

/// What a merge joined.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Merged {
    /// Cases of the whole sweep, each once.
    pub total: usize,
    /// The format of the shards and of the merged file.
    pub format: Format,
}

/// Joins the shard files `files` of one design, all CSV or all Parquet, into `out` (in the same
/// format), refusing shards of another design and a missing or duplicated case; nothing is
/// left at `out` where it fails.
pub fn merge(files: &[PathBuf], out: &Path) -> Result<Merged> {
    let formats = files
        .iter()
        .map(|f| Format::of_file(f))
        .collect::<Result<Vec<_>>>()?;
    let format = match formats.first() {
        Some(&f) if formats.iter().all(|&g| g == f) => f,
        Some(_) => {
            return Err(shards(
                out,
                "the files mix CSV and Parquet; merge each format on its own",
            ))
        }
        None => return Err(shards(out, "no shard files given")),
    };
    let (wanted, other) = match format {
        Format::Csv => ("csv", "parquet"),
        Format::Parquet => ("parquet", "csv"),
    };
    if out.extension().is_some_and(|e| e == other) {
        return Err(shards(
            out,
            format!(
                "the shards are {}, the merged file is too: name it .{wanted}",
                format.name()
            ),
        ));
    }
    let total = match format {
        Format::Csv => merge_csv(files, out)?,
        #[cfg(feature = "parquet")]
        Format::Parquet => crate::sweep::shards_parquet::merge(files, out)?,
        #[cfg(not(feature = "parquet"))]
        Format::Parquet => return Err(no_parquet(out)),
    };
    Ok(Merged { total, format })
}

/// The marker of the first shard, and whether each later one's design matches it.
pub(in crate::sweep) struct Design {
    first: Option<Marker>,
}

impl Design {
    pub(in crate::sweep) fn new() -> Self {
        Design { first: None }
    }

    /// Takes shard `f`'s marker `m`: the first sets the design, the others must match it.
    pub(in crate::sweep) fn take(&mut self, f: &Path, m: Marker) -> Result<()> {
        match &self.first {
            Some(first) => first.same_design(f, &m),
            None => {
                self.first = Some(m);
                Ok(())
            }
        }
    }

    /// The whole sweep's marker: its design and every case.
    pub(in crate::sweep) fn whole(&self) -> Marker {
        let (design, total) = self
            .first
            .as_ref()
            .map_or((String::new(), 0), |m| (m.design.clone(), m.total));
        Marker {
            design,
            total,
            shard: (1, 1),
            start: 0,
            end: total,
        }
    }
}

/// Duplicated and missing cases among the rows' case numbers, sorted.
pub(super) fn check_cases(out: &Path, cases: &[usize], total: usize) -> Result<()> {
    let duplicates: Vec<usize> = cases
        .windows(2)
        .filter(|w| w[0] == w[1])
        .map(|w| w[0])
        .collect();
    if !duplicates.is_empty() {
        return Err(shards(
            out,
            format!(
                "{} case(s) appear twice, e.g. case {}",
                duplicates.len(),
                duplicates[0]
            ),
        ));
    }
    if cases.len() != total || cases.iter().enumerate().any(|(i, &c)| c != i) {
        let present: std::collections::HashSet<usize> = cases.iter().copied().collect();
        let missing: Vec<usize> = (0..total)
            .filter(|i| !present.contains(i))
            .take(5)
            .collect();
        return Err(shards(
            out,
            format!(
                "{} of {total} cases are missing, e.g. {missing:?}: is a shard missing or unfinished?",
                total.saturating_sub(cases.len())
            ),
        ));
    }
    Ok(())
}

fn merge_csv(files: &[PathBuf], out: &Path) -> Result<usize> {
    let mut design = Design::new();
    let mut header: Option<String> = None;
    let mut rows: Vec<(usize, String)> = Vec::new();
    for f in files {
        let meta = fs::read_to_string(meta_path(f)).unwrap_or_default();
        let m = Marker::parse(&meta).ok_or_else(|| {
            shards(
                f,
                format!(
                    "no {} beside it: not an evsim sweep results file",
                    meta_path(f).display()
                ),
            )
        })?;
        design.take(f, m)?;
        let read_error = |source| Error::Read {
            path: f.clone(),
            source,
        };
        let reader = BufReader::new(File::open(f).map_err(read_error)?);
        let mut lines = reader.lines();
        let h = lines
            .next()
            .transpose()
            .map_err(read_error)?
            .unwrap_or_default();
        if *header.get_or_insert_with(|| h.clone()) != h {
            return Err(shards(f, "its columns differ from the other files'"));
        }
        for line in lines {
            let line = line.map_err(read_error)?;
            let index = line
                .split(',')
                .next()
                .and_then(|s| s.parse().ok())
                .ok_or_else(|| shards(f, "a row has no case number"))?;
            rows.push((index, line));
        }
    }
    let whole = design.whole();
    rows.sort_by_key(|r| r.0);
    let cases: Vec<usize> = rows.iter().map(|r| r.0).collect();
    check_cases(out, &cases, whole.total)?;
    let write_error = |source| Error::Write {
        path: out.to_path_buf(),
        source,
    };
    let mut w = BufWriter::new(File::create(out).map_err(write_error)?);
    writeln!(w, "{}", header.unwrap_or_default()).map_err(write_error)?;
    for (_, line) in rows {
        writeln!(w, "{line}").map_err(write_error)?;
    }
    w.flush().map_err(write_error)?;
    write_meta(out, &whole)?;
    Ok(whole.total)
}
