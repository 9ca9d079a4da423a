//! A run's results files as text, without a folder: what `summary.json` and `timeseries.csv`
//! hold, for a shell that has no file system (the browser) and for [`super::save`].

use std::borrow::Cow;

use crate::error::{Error, Result};
use crate::results::{ForwardSummary, Run};

/// The text of a vehicle run's `summary.json`: pretty-printed, with a final line end; a
/// forward run's adds `mode`, the trace error and the EPA tolerance report.
pub fn summary_json(run: &Run) -> Result<String> {
    match &run.forward {
        None => json_text("summary.json", &run.summary),
        Some(forward) => json_text("summary.json", &ForwardSummary::of(&run.summary, forward)),
    }
}

/// A value as the JSON text evsim writes: pretty-printed, with a final line end; `file` names
/// it in the error of a value JSON cannot hold.
pub fn json_text(file: &str, value: &impl serde::Serialize) -> Result<String> {
    serde_json::to_string_pretty(value)
        .map(|j| j + "\n")
        .map_err(|e| Error::Write {
            path: file.into(),
            source: std::io::Error::other(e),
        })
}

/// Named columns, borrowed from a history or worked out for it.
pub type Columns<'a> = Vec<(&'static str, Cow<'a, [f64]>)>;

/// The columns of a vehicle run's `timeseries.csv`: the history's, and a thermal run's
/// temperatures, HVAC and resistance factor beside each row. `None` without a history.
pub fn timeseries_columns(run: &Run) -> Option<Columns<'_>> {
    let history = run.history.as_ref()?;
    let mut columns: Columns<'_> = history
        .columns()
        .into_iter()
        .map(|(name, v)| (name, Cow::Borrowed(v)))
        .collect();
    if let Some(thermal) = &run.thermal {
        let at = thermal.at_times(history.time_s());
        columns.extend(at.into_iter().map(|(name, v)| (name, Cow::Owned(v))));
    }
    Some(columns)
}

/// One column of [`timeseries_columns`] by name, working out the thermal ones only when it is
/// one of them.
pub fn timeseries_column<'a>(run: &'a Run, name: &str) -> Option<Cow<'a, [f64]>> {
    let history = run.history.as_ref()?;
    if let Some(c) = history.column(name) {
        return Some(Cow::Borrowed(c));
    }
    let thermal = run.thermal.as_ref()?.at_times(history.time_s());
    let (_, values) = thermal.into_iter().find(|(n, _)| *n == name)?;
    Some(Cow::Owned(values))
}

/// Named columns as the CSV text [`super::write_csv`] writes.
pub fn columns_csv(columns: &[(&str, &[f64])]) -> String {
    let mut out = Vec::new();
    // Writing into memory cannot fail.
    let _ = super::csv_writer::write_columns_csv(columns, &mut out);
    String::from_utf8(out).unwrap_or_default()
}

/// Borrowed views of owned-or-borrowed columns, as the writers take them.
pub fn views<'a>(columns: &'a [(&'a str, Cow<'_, [f64]>)]) -> Vec<(&'a str, &'a [f64])> {
    columns.iter().map(|(n, v)| (*n, v.as_ref())).collect()
}
