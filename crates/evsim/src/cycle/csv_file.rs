//! Reading cycles from CSV: a header row naming columns with their units, `#` comment lines
//! allowed, a UTF-8 byte-order mark and Windows line endings accepted.

use std::path::Path;

use super::TorqueCycle;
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
    let err = |line: usize, column: Option<&str>, message: String| Error::Csv {
        origin: origin.to_string(),
        line,
        column: column.map(str::to_string),
        message,
    };
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    if bytes.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(err(
            0,
            None,
            format!(
                "the file is empty; expected a header `{}` and data rows",
                wanted.join(",")
            ),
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
    let header_line = reader.position().line().max(1) as usize;
    let headers = reader
        .headers()
        .map_err(|e| err(header_line, None, format!("cannot read the header: {e}")))?
        .clone();
    let header_line = headers.position().map_or(1, |p| p.line() as usize);
    let names: Vec<&str> = headers.iter().collect();
    let expected = wanted.join(",");
    for name in &names {
        if !wanted.contains(name) {
            let hint = if name.parse::<f64>().is_ok() {
                " (the file seems to have no header row)".to_string()
            } else {
                String::new()
            };
            return Err(err(
                header_line,
                Some(name),
                format!("unknown column; expected the header `{expected}`{hint}"),
            ));
        }
    }
    let mut index = Vec::with_capacity(wanted.len());
    for w in wanted {
        match names.iter().position(|n| n == w) {
            Some(i) => index.push(i),
            None => {
                return Err(err(
                    header_line,
                    Some(w),
                    format!(
                        "missing column; expected the header `{expected}`, found `{}`",
                        names.join(",")
                    ),
                ))
            }
        }
    }
    let mut values = vec![Vec::new(); wanted.len()];
    let mut lines = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| {
            let line = e.position().map_or(0, |p| p.line() as usize);
            err(line, None, format!("cannot read the row: {e}"))
        })?;
        let line = record.position().map_or(0, |p| p.line() as usize);
        if record.len() != names.len() {
            return Err(err(
                line,
                None,
                format!(
                    "found {} field(s), the header has {} (`{expected}`){}",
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
        for (k, &i) in index.iter().enumerate() {
            let field = &record[i];
            let v: f64 = field.parse().map_err(|_| {
                err(
                    line,
                    Some(wanted[k]),
                    format!("found `{field}`, expected a number"),
                )
            })?;
            values[k].push(v);
        }
        lines.push(line);
    }
    let first_line = lines.first().copied().unwrap_or(header_line + 1);
    Ok(Columns {
        values,
        lines,
        first_line,
    })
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
        assert!(message("").contains("empty"));
        assert!(message("time_s,speed_rad_s,torque_nm\n").contains("at least 2"));
        assert!(message("time_s,torque_nm\n0,0\n").contains("missing column"));
    }
}
