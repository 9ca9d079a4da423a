//! Calibration of a vehicle file's text: the keys' values written in place (comments kept)
//! and the fit's residuals in comments at its end.

use super::{calibrate, Fit, Measurement, Unmet, RECOMMENDED_KEY};
use crate::error::{Error, Result};
use crate::vehicle::VehicleTemplate;

/// `text` (a vehicle file) with each `section.key = value` of `values` set: the key's line
/// replaced (keeping its comment), or added under its section's header (the section added at
/// the end if the file has none; `section.subsection.key` in `[section.subsection]`). Keys in
/// arrays of tables (`motor.unit[].…`) are refused.
pub fn set_in_text(text: &str, values: &[(String, f64)]) -> Result<String> {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    for (key, value) in values {
        // The last dot splits the section (`motor.gain_controller`) from the key's name.
        let Some((section, name)) = key.rsplit_once('.').filter(|_| !key.contains('[')) else {
            return Err(Error::invalid(
                "--vary",
                key,
                "calibration writes keys of the form section.key (or section.subsection.key)",
            ));
        };
        let header = format!("[{section}]");
        let array = format!("[{header}]");
        if lines
            .iter()
            .any(|l| l.split('#').next().unwrap_or("").trim() == array)
        {
            return Err(Error::invalid(
                "--vary",
                key,
                format!("{array} is an array of tables: calibration writes a section's key"),
            ));
        }
        let start = lines
            .iter()
            .position(|l| l.split('#').next().unwrap_or("").trim() == header);
        // A whole number where the file writes an integer (cells in series, say).
        let formatted_like = |existing: Option<&str>| {
            let integer = existing.is_some_and(|e| {
                let v = e.split('#').next().unwrap_or("").trim();
                v.parse::<i64>().is_ok()
            });
            if integer && value.fract() == 0.0 && value.abs() < 9e15 {
                format!("{name} = {}", *value as i64)
            } else {
                format!("{name} = {}", ryu::Buffer::new().format(*value))
            }
        };
        let formatted = formatted_like(None);
        match start {
            None => {
                lines.push(String::new());
                lines.push(header);
                lines.push(formatted);
            }
            Some(s) => {
                let end = (s + 1..lines.len())
                    .find(|&i| lines[i].trim_start().starts_with('['))
                    .unwrap_or(lines.len());
                let found = (s + 1..end)
                    .find(|&i| lines[i].split('=').next().is_some_and(|k| k.trim() == name));
                match found {
                    Some(i) => {
                        let comment = lines[i].find('#').map(|c| lines[i][c..].to_string());
                        let formatted = formatted_like(lines[i].split_once('=').map(|(_, v)| v));
                        lines[i] = match comment {
                            Some(c) => format!("{formatted}   {c}"),
                            None => formatted,
                        };
                    }
                    None => lines.insert(s + 1, formatted),
                }
            }
        }
    }
    Ok(lines.join("\n") + "\n")
}

/// The documented numeric default of a vehicle key (`evsim keys vehicle`), if it has one.
fn documented_default(key: &str) -> Option<f64> {
    match crate::keys::find(crate::keys::Kind::Vehicle, key)?.need {
        crate::keys::Need::Default(v) => v.parse().ok(),
        _ => None,
    }
}

/// A calibrated vehicle file.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// The fit.
    pub fit: Fit,
    /// Each key's value before it (the file's, or where the file lacks it, the start used).
    pub start: Vec<f64>,
    /// The vehicle file with the fitted values and the fit in comments at its end.
    pub text: String,
}

/// Fits `keys` (none: [`RECOMMENDED_KEY`]) of the vehicle file `text` (from `origin`, with
/// `overrides` as `--set` applies them) to `measured`, and writes the file anew; `unmet` says
/// what one key that cannot meet its one measurement does.
pub fn calibrate_text(
    origin: &str,
    text: &str,
    overrides: &[String],
    keys: &[String],
    measured: &[Measurement],
    unmet: Unmet,
) -> Result<Calibration> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut table: toml::Table = toml::from_str(text).map_err(|e| Error::toml(origin, &e))?;
    for a in overrides {
        crate::files::path::apply_override(&mut table, a)?;
    }
    let keys: Vec<String> = if keys.is_empty() {
        vec![RECOMMENDED_KEY.to_string()]
    } else {
        keys.to_vec()
    };
    let start = keys
        .iter()
        .map(|k| {
            let mut node = Some(&table).map(|t| t as &toml::Table).and_then(|t| {
                let mut parts = k.split('.');
                let first = t.get(parts.next()?)?;
                parts.try_fold(first, |n, p| n.get(p))
            });
            match node.take() {
                Some(v) => v
                    .as_float()
                    .or_else(|| v.as_integer().map(|i| i as f64))
                    .ok_or_else(|| {
                        Error::invalid(origin, k, "is not a number, so it cannot be fitted")
                    }),
                // The key's documented default, else 0 for a draw (W) and 1 otherwise.
                None => {
                    Ok(documented_default(k).unwrap_or(if k.ends_with("_w") { 0.0 } else { 1.0 }))
                }
            }
        })
        .collect::<Result<Vec<f64>>>()?;
    let template = VehicleTemplate::new(origin, table)?;
    let fit = calibrate(&template, origin, &keys, &start, measured, unmet)?;
    let mut out = set_in_text(text, &fit.values)?;
    out.push_str(&format!(
        "\n# Calibrated by `evsim calibrate` ({} evaluations):\n",
        fit.evaluations
    ));
    for ((k, v), s) in fit.values.iter().zip(&start) {
        out.push_str(&format!("#   {k} = {v} (was {s})\n"));
    }
    for (name, m, p) in &fit.residuals {
        out.push_str(&format!(
            "#   {name}: measured {m:.2} Wh/mi, predicted {p:.2} ({:+.3} %)\n",
            100.0 * (p / m - 1.0)
        ));
    }
    // The file written must build with the values fitted (with the overrides, which the file
    // does not hold: a key set by --set and not fitted is the caller's to keep).
    crate::vehicle::Vehicle::from_toml_str(origin, &out, overrides)?;
    Ok(Calibration {
        fit,
        start,
        text: out,
    })
}
