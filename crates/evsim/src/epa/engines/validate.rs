//! The conventional drive against the list's engine vehicles: each usable vehicle of an
//! `index.csv` on the FTP-75 (cold start, the composite), the HWFET, the US06 where the list has
//! one and the 20 °F FTP where it has one, its unadjusted mpg against the measured, with the
//! errors' statistics over the training half (manufacturers A to M), the held-out half and by
//! transmission kind.

use std::collections::BTreeMap;
use std::path::Path;

use rayon::prelude::*;
use serde::Serialize;

use crate::cycle::builtin;
use crate::epa::validate::Stats;
use crate::error::{Error, Result};
use crate::run::{run, PreparedCycle, RunSpec};
use crate::thermal::Ambient;
use crate::vehicle::Vehicle;

/// The cycles, in the order of [`Entry::measured`].
pub const CYCLES: [&str; 4] = ["ftp75", "hwfet", "us06", "ftp75 at 20 °F"];

/// The 20 °F FTP's ambient, °C.
pub const COLD_C: f64 = -6.7;

/// One engine vehicle of an index.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// Vehicle file, relative to the index.
    pub file: String,
    /// Manufacturer, make, model, status and transmission kind as written.
    pub manufacturer: String,
    /// Make.
    pub make: String,
    /// Model.
    pub model: String,
    /// Status.
    pub status: String,
    /// Transmission kind.
    pub transmission: String,
    /// Measured mpg: FTP composite, highway, US06, 20 °F FTP (0: none).
    pub measured: [f64; 4],
    /// Measured FTP CO2, g/mi (0: none).
    pub co2_g_per_mi: f64,
    /// The measured FTP's bags, mpg (`None`: not given).
    pub bags: Option<[f64; 3]>,
}

/// The index's columns an engine vehicle is read from.
const COLUMNS: [&str; 12] = [
    "file",
    "manufacturer",
    "make",
    "model",
    "status",
    "transmission",
    "ftp_mpg",
    "hwfet_mpg",
    "us06_mpg",
    "cold_ftp_mpg",
    "ftp_co2_g_per_mi",
    "ftp_bags_mpg",
];

/// The engine vehicles of an `index.csv` (rows whose `powertrain` is `conventional`, that name
/// a file and have a measured FTP and highway result).
pub fn read_index(origin: &str, text: &str) -> Result<Vec<Entry>> {
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let err = |line: usize, column: Option<&str>, message: String| Error::Csv {
        origin: origin.into(),
        line,
        column: column.map(str::to_string),
        message,
    };
    let headers = reader
        .headers()
        .map_err(|e| err(1, None, e.to_string()))?
        .clone();
    let find = |name: &str| headers.iter().position(|h| h == name);
    let Some(pt) = find("powertrain") else {
        return Ok(Vec::new());
    };
    let mut at = [0usize; COLUMNS.len()];
    for (k, name) in COLUMNS.iter().enumerate() {
        at[k] = find(name).ok_or_else(|| {
            err(
                1,
                Some(name),
                format!("the header lacks the column `{name}`"),
            )
        })?;
    }
    let mut out = Vec::new();
    for (i, record) in reader.records().enumerate() {
        let line = i + 2;
        let record = record.map_err(|e| err(line, None, e.to_string()))?;
        let get = |k: usize| record.get(at[k]).unwrap_or("").to_string();
        if record.get(pt) != Some("conventional") || get(0).is_empty() {
            continue;
        }
        let number = |k: usize| -> Result<f64> {
            let s = get(k);
            if s.is_empty() {
                return Ok(0.0);
            }
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v > 0.0)
                .ok_or_else(|| {
                    err(
                        line,
                        Some(COLUMNS[k]),
                        format!("`{s}` is not a positive number"),
                    )
                })
        };
        let measured = [number(6)?, number(7)?, number(8)?, number(9)?];
        if measured[0] == 0.0 || measured[1] == 0.0 {
            // Only derived by analysis: nothing measured to hold the model to.
            continue;
        }
        out.push(Entry {
            file: get(0),
            manufacturer: get(1),
            make: get(2),
            model: get(3),
            status: get(4),
            transmission: get(5),
            measured,
            co2_g_per_mi: number(10)?,
            bags: bags(&get(11)),
        });
    }
    Ok(out)
}

/// Three bags written `b1;b2;b3`, each above 0.
fn bags(text: &str) -> Option<[f64; 3]> {
    let v: Vec<f64> = text
        .split(';')
        .filter_map(|x| x.trim().parse().ok())
        .collect();
    match v[..] {
        [a, b, c] if a > 0.0 && b > 0.0 && c > 0.0 => Some([a, b, c]),
        _ => None,
    }
}

/// One vehicle's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    /// Vehicle file, relative to the index.
    pub file: String,
    /// Manufacturer, make, model, status, transmission as in the index.
    pub manufacturer: String,
    /// Make.
    pub make: String,
    /// Model.
    pub model: String,
    /// Status.
    pub status: String,
    /// Transmission kind.
    pub transmission: String,
    /// Whether it is in the training half.
    pub training: bool,
    /// FTP composite mpg, measured and predicted, and predicted over measured less 1.
    pub ftp_measured_mpg: f64,
    /// Predicted.
    pub ftp_predicted_mpg: f64,
    /// Error.
    pub ftp_error: f64,
    /// Highway.
    pub hwfet_measured_mpg: f64,
    /// Predicted.
    pub hwfet_predicted_mpg: f64,
    /// Error.
    pub hwfet_error: f64,
    /// US06 (0 and no error: not measured).
    pub us06_measured_mpg: f64,
    /// Predicted.
    pub us06_predicted_mpg: f64,
    /// Error.
    pub us06_error: Option<f64>,
    /// 20 °F FTP.
    pub cold_ftp_measured_mpg: f64,
    /// Predicted.
    pub cold_ftp_predicted_mpg: f64,
    /// Error.
    pub cold_ftp_error: Option<f64>,
    /// The FTP's cold-start penalty, bag 1 over bag 3 mpg, measured and predicted, and the
    /// predicted penalty (1 − ratio) over the measured less 1 (absent: no bags).
    pub bag1_over_bag3_measured: Option<f64>,
    /// Predicted.
    pub bag1_over_bag3_predicted: Option<f64>,
    /// FTP CO2, g/mi, measured and predicted, and the error.
    pub co2_measured_g_per_mi: f64,
    /// Predicted.
    pub co2_predicted_g_per_mi: f64,
    /// Error.
    pub co2_error: Option<f64>,
}

/// Statistics of each cycle over a set of vehicles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EngineStats {
    /// FTP composite, highway, US06, 20 °F FTP, FTP CO2.
    pub ftp: Stats,
    /// Highway.
    pub hwfet: Stats,
    /// US06.
    pub us06: Stats,
    /// 20 °F FTP.
    pub cold_ftp: Stats,
    /// FTP CO2.
    pub co2: Stats,
    /// Bag 1 over bag 3: predicted less measured (not a ratio's error: the penalty's
    /// difference, in points).
    pub bag1_over_bag3: Stats,
}

/// A validation of the engine vehicles.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EngineValidation {
    /// Each vehicle.
    pub rows: Vec<Row>,
    /// Over the usable ones, the training half, the held-out half.
    pub all: EngineStats,
    /// Training half.
    pub training: EngineStats,
    /// Held-out half.
    pub held_out: EngineStats,
    /// By transmission kind, over all usable ones.
    pub by_transmission: BTreeMap<String, EngineStats>,
    /// Vehicles left out for their status.
    pub left_out: usize,
}

fn stats(rows: &[&Row]) -> EngineStats {
    let of = |f: &dyn Fn(&Row) -> Option<f64>| {
        Stats::of(&rows.iter().filter_map(|r| f(r)).collect::<Vec<_>>())
    };
    EngineStats {
        ftp: of(&|r| Some(r.ftp_error)),
        hwfet: of(&|r| Some(r.hwfet_error)),
        us06: of(&|r| r.us06_error),
        cold_ftp: of(&|r| r.cold_ftp_error),
        co2: of(&|r| r.co2_error),
        bag1_over_bag3: of(&|r| Some(r.bag1_over_bag3_predicted? - r.bag1_over_bag3_measured?)),
    }
}

impl EngineValidation {
    fn of(rows: Vec<Row>) -> Self {
        let usable: Vec<&Row> = rows.iter().filter(|r| r.status == "ok").collect();
        let pick = |f: &dyn Fn(&Row) -> bool| {
            stats(&usable.iter().copied().filter(|r| f(r)).collect::<Vec<_>>())
        };
        let mut kinds: Vec<&str> = usable.iter().map(|r| r.transmission.as_str()).collect();
        kinds.sort_unstable();
        kinds.dedup();
        let by_transmission = kinds
            .iter()
            .map(|k| (k.to_string(), pick(&|r| r.transmission == *k)))
            .collect();
        Self {
            all: pick(&|_| true),
            training: pick(&|r| r.training),
            held_out: pick(&|r| !r.training),
            by_transmission,
            left_out: rows.len() - usable.len(),
            rows,
        }
    }

    /// `validation-engines.csv`.
    pub fn csv(&self) -> Result<String> {
        let mut w = csv::Writer::from_writer(Vec::new());
        let io = |e: csv::Error| Error::invalid("validation-engines.csv", "", e.to_string());
        for r in &self.rows {
            w.serialize(r).map_err(io)?;
        }
        let bytes = w
            .into_inner()
            .map_err(|e| Error::invalid("validation-engines.csv", "", e.to_string()))?;
        Ok(String::from_utf8_lossy(&bytes).into_owned())
    }
}

/// A vehicle's predicted mpg on [`CYCLES`] (each only where `want` says), its FTP CO2, g/mi,
/// and its FTP's bags.
pub fn predict(vehicle: &Vehicle, want: [bool; 4]) -> Result<([f64; 4], f64, Option<[f64; 3]>)> {
    let mut out = [0.0; 4];
    let mut co2 = 0.0;
    let mut bags = None;
    for (k, name) in ["ftp75", "hwfet", "us06", "ftp75"].iter().enumerate() {
        if !want[k] {
            continue;
        }
        let cycle = PreparedCycle::new(&builtin(name).expect("built in"));
        let spec = if k == 3 {
            RunSpec::backward().at(Some(Ambient {
                ambient_c: COLD_C,
                soak_c: None,
            }))
        } else {
            RunSpec::backward()
        };
        let r = run(vehicle, &cycle, &spec)?;
        let fuel = r.summary.fuel.as_ref().ok_or_else(|| {
            Error::invalid(
                &vehicle.name,
                "powertrain",
                "an engine vehicle's file is not a conventional drive's",
            )
        })?;
        out[k] = fuel.fuel_economy_mpg;
        if k == 0 {
            (bags, co2) = (fuel.ftp_bags_mpg, fuel.co2_g_per_mi);
        }
    }
    Ok((out, co2, bags))
}

/// Validates every engine vehicle of `entries` (files relative to `dir`), each with `overrides`.
pub fn validate(dir: &Path, entries: &[Entry], overrides: &[String]) -> Result<EngineValidation> {
    let rows = entries
        .par_iter()
        .map(|e| {
            let v = Vehicle::from_file(&dir.join(&e.file), overrides)?;
            let want = [true, true, e.measured[2] > 0.0, e.measured[3] > 0.0];
            let (p, co2, predicted_bags) = predict(&v, want)?;
            let ratio = |b: Option<[f64; 3]>| b.filter(|b| b[2] > 0.0).map(|b| b[0] / b[2]);
            let err = |k: usize| (e.measured[k] > 0.0).then(|| p[k] / e.measured[k] - 1.0);
            Ok(Row {
                file: e.file.clone(),
                manufacturer: e.manufacturer.clone(),
                make: e.make.clone(),
                model: e.model.clone(),
                status: e.status.clone(),
                transmission: e.transmission.clone(),
                training: crate::epa::list::in_training_half(&e.manufacturer),
                ftp_measured_mpg: e.measured[0],
                ftp_predicted_mpg: p[0],
                ftp_error: p[0] / e.measured[0] - 1.0,
                hwfet_measured_mpg: e.measured[1],
                hwfet_predicted_mpg: p[1],
                hwfet_error: p[1] / e.measured[1] - 1.0,
                us06_measured_mpg: e.measured[2],
                us06_predicted_mpg: p[2],
                us06_error: err(2),
                cold_ftp_measured_mpg: e.measured[3],
                cold_ftp_predicted_mpg: p[3],
                cold_ftp_error: err(3),
                bag1_over_bag3_measured: ratio(e.bags),
                bag1_over_bag3_predicted: ratio(predicted_bags),
                co2_measured_g_per_mi: e.co2_g_per_mi,
                co2_predicted_g_per_mi: co2,
                co2_error: (e.co2_g_per_mi > 0.0).then(|| co2 / e.co2_g_per_mi - 1.0),
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(EngineValidation::of(rows))
}
