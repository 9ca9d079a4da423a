//! `evsim sweep`: run a sweep (or one shard of it) into a CSV file, resumably, with a progress
//! bar; `evsim sweep merge`: join shards and check the join.

use std::fs::{self, File, OpenOptions};
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context};
use evsim::sweep::{shard_range, Sweep};
use indicatif::{ProgressBar, ProgressStyle};

use crate::args::{SweepArgs, SweepCommand};

/// Which slice of which sweep a results file holds, in `NAME.meta` beside it (the CSV itself is
/// one header row and one row per case).
fn marker(total: usize, shard: (usize, usize), start: usize, end: usize) -> String {
    format!(
        "evsim-sweep total={total} shard={}/{} start={start} end={end}",
        shard.0, shard.1
    )
}

fn parse_marker(line: &str) -> Option<(usize, usize, usize)> {
    let rest = line.trim().strip_prefix("evsim-sweep ")?;
    let get = |k: &str| {
        rest.split(' ')
            .find_map(|kv| kv.strip_prefix(k)?.strip_prefix('=')?.parse::<usize>().ok())
    };
    Some((get("total")?, get("start")?, get("end")?))
}

fn meta_path(csv: &Path) -> PathBuf {
    let mut name = csv.as_os_str().to_owned();
    name.push(".meta");
    PathBuf::from(name)
}

fn parse_shard(s: &str) -> anyhow::Result<(usize, usize)> {
    let (i, n) = s
        .split_once('/')
        .ok_or_else(|| anyhow!("--shard {s}: expected I/N, e.g. 3/16"))?;
    let (i, n): (usize, usize) = (i.trim().parse()?, n.trim().parse()?);
    if n == 0 || i == 0 || i > n {
        bail!("--shard {s}: expected 1 ≤ I ≤ N");
    }
    Ok((i, n))
}

pub fn sweep(args: SweepArgs) -> anyhow::Result<()> {
    if let Some(SweepCommand::Merge { files, out }) = args.command {
        return merge(&files, &out);
    }
    let file = args
        .file
        .as_ref()
        .ok_or_else(|| anyhow!("give a sweep file: evsim sweep SWEEP.toml"))?;
    let sweep = Sweep::from_file(file)?;
    let total = sweep.total_cases();
    let shard = match &args.shard {
        Some(s) => parse_shard(s).map_err(|e| evsim::Error::Override {
            assignment: s.clone(),
            message: e.to_string(),
        })?,
        None => (1, 1),
    };
    let range = shard_range(total, shard.0 - 1, shard.1);
    fs::create_dir_all(&args.out).map_err(|source| evsim::Error::Write {
        path: args.out.clone(),
        source,
    })?;
    let name = if shard.1 == 1 {
        "results.csv".to_string()
    } else {
        format!("results-shard-{}-of-{}.csv", shard.0, shard.1)
    };
    let path = args.out.join(name);
    let meta = marker(total, shard, range.start, range.end);
    let header = sweep.csv_header();
    let start = if args.resume && path.exists() {
        resume_point(&path, &meta, &header, range.start)?
    } else {
        range.start
    };
    let meta_file = meta_path(&path);
    fs::write(&meta_file, format!("{meta}\n")).map_err(|source| evsim::Error::Write {
        path: meta_file.clone(),
        source,
    })?;
    let file = if start > range.start {
        OpenOptions::new().append(true).open(&path)
    } else {
        File::create(&path)
    }
    .map_err(|source| evsim::Error::Write {
        path: path.clone(),
        source,
    })?;
    let mut w = BufWriter::with_capacity(1 << 20, file);
    if start == range.start {
        writeln!(w, "{header}")?;
    }
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new((range.end - range.start) as u64)
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} cases, {per_sec}, {eta} left")
            .expect("the template is valid")
            .progress_chars("=> "),
    );
    bar.set_position((start - range.start) as u64);
    let started = std::time::Instant::now();
    let mut failed = 0usize;
    sweep.run_range(start..range.end, args.chunk, |rows| {
        for row in rows {
            failed += usize::from(row.outcome.is_err());
            writeln!(w, "{}", sweep.csv_line(row)).map_err(|source| evsim::Error::Write {
                path: path.clone(),
                source,
            })?;
        }
        w.flush().map_err(|source| evsim::Error::Write {
            path: path.clone(),
            source,
        })?;
        bar.inc(rows.len() as u64);
        Ok(())
    })?;
    bar.finish_and_clear();
    if !args.quiet {
        let ran = range.end - start;
        let secs = started.elapsed().as_secs_f64();
        eprintln!(
            "evsim sweep: {ran} cases in {secs:.2} s ({:.0} per second){}; wrote {}",
            ran as f64 / secs.max(1e-9),
            if failed > 0 {
                format!(", {failed} could not run (see the error column)")
            } else {
                String::new()
            },
            path.display()
        );
    }
    Ok(())
}

/// Checks an existing results file against this run and returns the first case not yet in it,
/// cutting off a half-written last line.
fn resume_point(path: &Path, meta: &str, header: &str, start: usize) -> anyhow::Result<usize> {
    let other = |what: &str| {
        anyhow!("{}: was written by another sweep or shard ({what} differs); remove it or drop --resume", path.display())
    };
    let old_meta = fs::read_to_string(meta_path(path)).unwrap_or_default();
    if old_meta.trim() != meta {
        return Err(other("its .meta file"));
    }
    let text =
        fs::read_to_string(path).with_context(|| format!("{}: cannot read", path.display()))?;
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
            .ok_or_else(|| anyhow!("{}: a row has no case number", path.display()))?;
        keep += line.len();
        last = Some(index);
    }
    OpenOptions::new()
        .write(true)
        .open(path)?
        .set_len(keep as u64)?;
    Ok(last.map_or(start, |i| i + 1))
}

fn merge(files: &[PathBuf], out: &Path) -> anyhow::Result<()> {
    let mut total = None;
    let mut header: Option<String> = None;
    let mut rows: Vec<(usize, String)> = Vec::new();
    for f in files {
        let meta = fs::read_to_string(meta_path(f)).unwrap_or_default();
        let (t, _, _) = parse_marker(&meta).ok_or_else(|| {
            anyhow!(
                "{}: no {} beside it: not an evsim sweep results file",
                f.display(),
                meta_path(f).display()
            )
        })?;
        let reader = BufReader::new(File::open(f).map_err(|source| evsim::Error::Read {
            path: f.clone(),
            source,
        })?);
        let mut lines = reader.lines();
        if *total.get_or_insert(t) != t {
            bail!(
                "{}: belongs to a sweep of {t} cases, the others to one of {}",
                f.display(),
                total.unwrap_or(0)
            );
        }
        let h = lines.next().transpose()?.unwrap_or_default();
        if *header.get_or_insert_with(|| h.clone()) != h {
            bail!("{}: its columns differ from the other files'", f.display());
        }
        for line in lines {
            let line = line?;
            let index = line
                .split(',')
                .next()
                .and_then(|s| s.parse().ok())
                .ok_or_else(|| anyhow!("{}: a row has no case number", f.display()))?;
            rows.push((index, line));
        }
    }
    let total = total.unwrap_or(0);
    rows.sort_by_key(|r| r.0);
    let duplicates: Vec<usize> = rows
        .windows(2)
        .filter(|w| w[0].0 == w[1].0)
        .map(|w| w[0].0)
        .collect();
    if !duplicates.is_empty() {
        bail!(
            "{} case(s) appear twice, e.g. case {}",
            duplicates.len(),
            duplicates[0]
        );
    }
    if rows.len() != total || rows.iter().enumerate().any(|(i, r)| r.0 != i) {
        let present: std::collections::HashSet<usize> = rows.iter().map(|r| r.0).collect();
        let missing: Vec<usize> = (0..total)
            .filter(|i| !present.contains(i))
            .take(5)
            .collect();
        bail!(
            "{} of {total} cases are missing, e.g. {missing:?}: is a shard missing or unfinished?",
            total.saturating_sub(rows.len())
        );
    }
    let mut w = BufWriter::new(File::create(out).map_err(|source| evsim::Error::Write {
        path: out.to_path_buf(),
        source,
    })?);
    fs::write(
        meta_path(out),
        format!("{}\n", marker(total, (1, 1), 0, total)),
    )?;
    writeln!(w, "{}", header.unwrap_or_default())?;
    for (_, line) in rows {
        writeln!(w, "{line}")?;
    }
    w.flush()?;
    eprintln!(
        "evsim sweep merge: {total} cases from {} file(s) into {}",
        files.len(),
        out.display()
    );
    Ok(())
}
