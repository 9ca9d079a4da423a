//! Reading cycles from CSV: a header row naming columns with their units, `#` comment lines
//! allowed, a UTF-8 byte-order mark and Windows line endings accepted. Torque cycles have
//! `time_s,speed_rad_s,torque_nm`; speed cycles `time_s`, one of `speed_kmh`, `speed_mps` or
//! `speed_mph`, and optionally `grade_pct`.

use std::path::Path;

use super::speed::{validate, Column, Rows};
use super::{SpeedCycle, TorqueCycle};
use crate::error::{Error, Result};

const PAPER_COLUMNS: [&str; 3] = ["time_s", "speed_rad_s", "torque_nm"];

impl TorqueCycle {
    /// Reads a paper-form cycle (`time_s,speed_rad_s,torque_nm`) from a CSV file.
    pub fn from_csv_file(path: &Path) -> Result<Self> {
        let text = std::fs::read(path).map_err(|source| Error::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_csv_bytes(&path.display().to_string(), &text)
    }

    /// Reads a paper-form cycle from CSV text; `origin` names it in error messages.
    pub fn from_csv_bytes(origin: &str, bytes: &[u8]) -> Result<Self> {
        let mut columns = read_columns(origin, bytes, &PAPER_COLUMNS)?;
        let first_line = columns.first_line;
        let torque = std::mem::take(&mut columns.values[2]);
        let speed = std::mem::take(&mut columns.values[1]);
        let time = std::mem::take(&mut columns.values[0]);
        TorqueCycle::new(origin, first_line, time, speed, torque).map_err(|e| match e {
            // Row indices inside `new` are positions; map them to file lines.
            Error::Csv {
                origin,
                line,
                column,
                message,
            } if line > 0 => Error::Csv {
                origin,
                line: columns
                    .lines
                    .get(line - first_line)
                    .copied()
                    .unwrap_or(line),
                column,
                message,
            },
            other => other,
        })
    }
}

/// Speed columns a CSV file may have: name, unit in messages, and m/s = value × `.2` / `.3`
/// (0.44704 m/s to the mile per hour is exact by definition).
const SPEED_COLUMNS: [(&str, &str, f64, f64); 3] = [
    ("speed_kmh", "km/h", 1.0, 3.6),
    ("speed_mps", "m/s", 1.0, 1.0),
    ("speed_mph", "mph", 0.44704, 1.0),
];

const ALLOWED: [&str; 5] = ["time_s", "speed_kmh", "speed_mps", "speed_mph", "grade_pct"];

const EXPECTED: &str = "a header of `time_s`, one of `speed_kmh`, `speed_mps` or `speed_mph`, \
                        and optionally `grade_pct` (e.g. `time_s,speed_kmh`)";

impl SpeedCycle {
    /// Reads a cycle from a CSV file; its name is the file's stem.
    pub fn from_csv_file(path: &Path) -> Result<Self> {
        let bytes = std::fs::read(path).map_err(|source| Error::Read {
            path: path.to_path_buf(),
            source,
        })?;
        let name = path
            .file_stem()
            .map_or_else(|| "cycle".into(), |s| s.to_string_lossy());
        Self::from_csv_bytes(&name, &path.display().to_string(), &bytes)
    }

    /// Reads a cycle from CSV text: a header of `time_s`, exactly one of `speed_kmh`,
    /// `speed_mps` or `speed_mph`, and optionally `grade_pct` (percent), in any order; `#`
    /// comment lines, a UTF-8 byte-order mark and CRLF line endings are accepted. `origin` names
    /// the text in errors, which give the line and column at fault.
    pub fn from_csv_bytes(name: &str, origin: &str, bytes: &[u8]) -> Result<Self> {
        let check = |names: &[&str], line| check_header(origin, names, line);
        let mut table = read_table(origin, bytes, &ALLOWED, EXPECTED, check)?;
        let (speed_name, unit, times, per) = SPEED_COLUMNS
            .into_iter()
            .find(|(n, ..)| table.names.iter().any(|c| c == n))
            .unwrap_or(SPEED_COLUMNS[1]);
        let (time, speed) = (table.take("time_s"), table.take(speed_name));
        let mut grade_pct = table.take("grade_pct");
        grade_pct.resize(time.len(), 0.0);
        let speed_column = Column::new(speed_name, unit, &speed);
        let grade_column = Column::new("grade_pct", " %", &grade_pct);
        let rows = Rows::Lines(&table.lines);
        validate(origin, rows, &time, &speed_column, &grade_column, 100.0)?;
        check_speed_unit(origin, &table.lines, speed_name, &speed)?;
        let speed_mps = speed.iter().map(|&v| v * times / per).collect();
        let grade = grade_pct.iter().map(|&g| g / 100.0).collect();
        Ok(Self::from_valid(name, time, speed_mps, grade))
    }
}

/// The fastest a road vehicle's drive cycle goes, in each speed column's unit (70 m/s, 252 km/h;
/// the fastest standard cycle, US06, reaches 129 km/h), and the unit a column over it looks like.
const FASTEST_CYCLE: [(&str, f64, &str); 2] = [
    ("speed_mps", 70.0, "km/h (name the column `speed_kmh`)"),
    ("speed_mph", 160.0, "km/h (name the column `speed_kmh`)"),
];

/// Rejects a speed column whose numbers are implausible for its unit: over the fastest drive
/// cycle's speed, they look like numbers of a smaller unit (km/h under `speed_mps`).
fn check_speed_unit(origin: &str, lines: &[usize], name: &str, speed: &[f64]) -> Result<()> {
    let Some(&(_, fastest, looks)) = FASTEST_CYCLE.iter().find(|(n, ..)| *n == name) else {
        return Ok(());
    };
    match speed.iter().position(|&v| v > fastest) {
        Some(i) => Err(csv_error(
            origin,
            lines.get(i).copied().unwrap_or(0),
            Some(name),
            format!(
                "{} is faster than any drive cycle (at most {fastest} in this column's unit): \
                 the numbers look like {looks}",
                speed[i]
            ),
        )),
        None => Ok(()),
    }
}

/// Rejects a header without `time_s` or without exactly one speed column.
fn check_header(origin: &str, names: &[&str], line: usize) -> Result<()> {
    let found = names.join(",");
    if !names.contains(&"time_s") {
        return Err(csv_error(
            origin,
            line,
            Some("time_s"),
            format!("missing column; expected {EXPECTED}, found `{found}`"),
        ));
    }
    let speeds: Vec<&str> = names
        .iter()
        .copied()
        .filter(|n| n.starts_with("speed_"))
        .collect();
    match speeds.as_slice() {
        [_] => Ok(()),
        [] => Err(csv_error(
            origin,
            line,
            None,
            format!("missing the speed column; expected {EXPECTED}, found `{found}`"),
        )),
        [first, second, ..] => Err(csv_error(
            origin,
            line,
            Some(second),
            format!("a second speed column (the file already has `{first}`); expected {EXPECTED}"),
        )),
    }
}

/// Numeric columns read from a CSV file, in the order asked for.
pub(crate) struct Columns {
    pub values: Vec<Vec<f64>>,
    /// File line of each data row.
    pub lines: Vec<usize>,
    /// Line of the first data row (the value `TorqueCycle::new` expects).
    pub first_line: usize,
}

/// Reads the named columns (all required, no others allowed) as finite-or-not floats; the
/// physical checks are the caller's.
pub(crate) fn read_columns(origin: &str, bytes: &[u8], wanted: &[&str]) -> Result<Columns> {
    let expected = format!("the header `{}`", wanted.join(","));
    let check = |names: &[&str], line| match wanted.iter().find(|w| !names.contains(w)) {
        Some(w) => Err(csv_error(
            origin,
            line,
            Some(w),
            format!(
                "missing column; expected {expected}, found `{}`",
                names.join(",")
            ),
        )),
        None => Ok(()),
    };
    let mut table = read_table(origin, bytes, wanted, &expected, check)?;
    let values = wanted.iter().map(|w| table.take(w)).collect();
    Ok(Columns {
        values,
        lines: table.lines,
        first_line: table.first_line,
    })
}

/// Every column of a CSV file, in the file's order, as finite-or-not floats.
pub(crate) struct Table {
    /// Column names as in the header.
    pub names: Vec<String>,
    /// One vector per column, in the order of `names`.
    pub values: Vec<Vec<f64>>,
    /// File line of each data row.
    pub lines: Vec<usize>,
    /// Line of the first data row (the header's line + 1 when there are none).
    pub first_line: usize,
}

impl Table {
    /// Takes a column out by name (empty if the file has none).
    pub fn take(&mut self, name: &str) -> Vec<f64> {
        match self.names.iter().position(|n| n == name) {
            Some(i) => std::mem::take(&mut self.values[i]),
            None => Vec::new(),
        }
    }
}

/// Builds a CSV error at `line` (0: the whole file), naming `column` where one is at fault.
pub(crate) fn csv_error(origin: &str, line: usize, column: Option<&str>, message: String) -> Error {
    Error::Csv {
        origin: origin.to_string(),
        line,
        column: column.map(str::to_string),
        message,
    }
}

/// Reads a CSV file whose header names only columns from `allowed` (each at most once), every
/// field a number. `expected` describes the accepted header in messages (e.g. "the header
/// `a,b`"); `check_header` gets the header's names and line to reject a set of columns before
/// any row is read.
pub(crate) fn read_table(
    origin: &str,
    bytes: &[u8],
    allowed: &[&str],
    expected: &str,
    check_header: impl FnOnce(&[&str], usize) -> Result<()>,
) -> Result<Table> {
    let err = |line: usize, column: Option<&str>, message: String| {
        csv_error(origin, line, column, message)
    };
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    if bytes.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(err(
            0,
            None,
            format!("the file is empty; expected {expected} and data rows"),
        ));
    }
    if std::str::from_utf8(bytes).is_err() || bytes.contains(&0) {
        return Err(err(
            0,
            None,
            "the file is not text (it is not valid UTF-8)".to_string(),
        ));
    }
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(bytes);
    let mut counter = LineCounter::new(bytes);
    let headers = reader
        .headers()
        .map_err(|e| err(1, None, format!("cannot read the header: {e}")))?
        .clone();
    let header_line = headers.position().map_or(1, |p| counter.line(p.byte()));
    let names: Vec<&str> = headers.iter().collect();
    for (k, name) in names.iter().enumerate() {
        if !allowed.contains(name) {
            let hint = if name.parse::<f64>().is_ok() {
                " (the file seems to have no header row)"
            } else if name.contains(';') {
                " (the file seems to use `;` between fields; evsim reads comma-separated values with a point as the decimal mark)"
            } else if name.contains('\t') {
                " (the file seems to use tabs between fields; evsim reads comma-separated values)"
            } else {
                ""
            };
            // A known quantity in another unit (`time_min`, `speed_kph`): say which names exist.
            let stem = name.split('_').next().unwrap_or(name);
            let same: Vec<&str> = allowed
                .iter()
                .copied()
                .filter(|a| a.split('_').next() == Some(stem) && *a != *name)
                .collect();
            let unit_hint = if !same.is_empty() && hint.is_empty() {
                format!(
                    " (the unit is part of the name: use {}, converting the values)",
                    same.iter()
                        .map(|a| format!("`{a}`"))
                        .collect::<Vec<_>>()
                        .join(" or ")
                )
            } else {
                String::new()
            };
            let hint = format!("{hint}{unit_hint}");
            return Err(err(
                header_line,
                Some(name),
                format!("unknown column; expected {expected}{hint}"),
            ));
        }
        if names[..k].contains(name) {
            return Err(err(
                header_line,
                Some(name),
                format!("the column appears twice; expected {expected}"),
            ));
        }
    }
    check_header(&names, header_line)?;
    let header_text = names.join(",");
    let mut values = vec![Vec::new(); names.len()];
    let mut lines = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| {
            let line = e.position().map_or(0, |p| counter.line(p.byte()));
            err(line, None, format!("cannot read the row: {e}"))
        })?;
        let line = record.position().map_or(0, |p| counter.line(p.byte()));
        if record.len() != names.len() {
            return Err(err(
                line,
                None,
                format!(
                    "found {} field(s), the header has {} (`{header_text}`){}",
                    record.len(),
                    names.len(),
                    if record.len() > names.len() {
                        "; is a comma used as the decimal separator? use a point"
                    } else {
                        ""
                    }
                ),
            ));
        }
        for (k, field) in record.iter().enumerate() {
            let v: f64 = field.parse().map_err(|_| {
                err(
                    line,
                    Some(names[k]),
                    format!("found `{field}`, expected a number"),
                )
            })?;
            values[k].push(v);
        }
        lines.push(line);
    }
    let first_line = lines.first().copied().unwrap_or(header_line + 1);
    Ok(Table {
        names: names.iter().map(|n| n.to_string()).collect(),
        values,
        lines,
        first_line,
    })
}

/// File lines of records. The csv reader's own line count is off after CRLF line ends and
/// comment lines (it reports where it resumed reading, before them), so this skips line ends and
/// comment lines from the reported byte and counts line ends (`\r\n`, `\n` or a lone `\r`) up to
/// there, incrementally since records come in order.
struct LineCounter<'a> {
    bytes: &'a [u8],
    /// Bytes before `pos` hold `line - 1` line ends.
    pos: usize,
    line: usize,
}

impl<'a> LineCounter<'a> {
    fn new(bytes: &'a [u8]) -> Self {
        Self {
            bytes,
            pos: 0,
            line: 1,
        }
    }

    /// The 1-based line of the record the reader reports at byte `from`.
    fn line(&mut self, from: u64) -> usize {
        let b = self.bytes;
        let mut i = usize::try_from(from).map_or(b.len(), |f| f.min(b.len()));
        loop {
            match b.get(i) {
                Some(b'\r' | b'\n') => i += 1,
                Some(b'#') => {
                    while b.get(i).is_some_and(|&c| c != b'\n' && c != b'\r') {
                        i += 1;
                    }
                }
                _ => break,
            }
        }
        if i < self.pos {
            // Out of order (not expected): count from the start.
            (self.pos, self.line) = (0, 1);
        }
        for k in self.pos..i {
            let lone_cr = b[k] == b'\r' && b.get(k + 1) != Some(&b'\n');
            if b[k] == b'\n' || lone_cr {
                self.line += 1;
            }
        }
        self.pos = i;
        self.line
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_header_comments_bom_and_crlf() {
        let text =
            b"\xEF\xBB\xBF# a comment\r\ntime_s,speed_rad_s,torque_nm\r\n0,0,0\r\n1.5, 10 ,-2\r\n";
        let c = TorqueCycle::from_csv_bytes("c.csv", text).unwrap();
        assert_eq!(c.time_s(), &[0.0, 1.5]);
        assert_eq!(c.speed_rad_s(), &[0.0, 10.0]);
        assert_eq!(c.torque_nm(), &[0.0, -2.0]);
    }

    #[test]
    fn columns_may_come_in_any_order() {
        let c =
            TorqueCycle::from_csv_bytes("c.csv", b"torque_nm,time_s,speed_rad_s\n1,0,2\n3,1,4\n")
                .unwrap();
        assert_eq!(c.torque_nm(), &[1.0, 3.0]);
        assert_eq!(c.speed_rad_s(), &[2.0, 4.0]);
    }

    fn message(text: &str) -> String {
        TorqueCycle::from_csv_bytes("c.csv", text.as_bytes())
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn errors_name_the_line_and_column() {
        let e = message("time_s,speed_rad_s,torque_nm\n0,0,0\n1,abc,0\n");
        assert!(
            e.contains("c.csv: line 3, column `speed_rad_s`: found `abc`"),
            "{e}"
        );
        let e = message("time_s,speed_rad_s,torque_nm\n0,0,0\n1,0\n");
        assert!(e.contains("line 3") && e.contains("2 field(s)"), "{e}");
        let e = message("time_s,speed_kmh,torque_nm\n0,0,0\n");
        assert!(
            e.contains("line 1, column `speed_kmh`: unknown column"),
            "{e}"
        );
        let e = message("0,0,0\n1,0,0\n");
        assert!(e.contains("no header row"), "{e}");
        let e = message("# only\ntime_s,speed_rad_s,torque_nm\n0,0,0\n0,1,1\n");
        assert!(
            e.contains("line 4") && e.contains("does not increase"),
            "{e}"
        );
        let e = message("time_s,speed_rad_s,torque_nm\n0,0,inf\n1,0,0\n");
        assert!(
            e.contains("line 2") && e.contains("torque_nm") && e.contains("finite"),
            "{e}"
        );
        let e = message("time_s,speed_rad_s,torque_nm\r\n0,0,0\r\n# c\r\n\r\n1,x,0\r\n");
        assert!(e.contains("line 5, column `speed_rad_s`"), "{e}");
        let e = message("# a\r\n# b\r\ntime_s,speed_rad_s\r\n");
        assert!(e.contains("line 3, column `torque_nm`: missing"), "{e}");
        assert!(message("").contains("empty"));
        assert!(message("time_s,speed_rad_s,torque_nm\n").contains("at least 2"));
        assert!(message("time_s,torque_nm\n0,0\n").contains("missing column"));
    }
}
