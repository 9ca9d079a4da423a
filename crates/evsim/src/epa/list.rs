//! Reading the EPA test car list ("Data on Cars Used for Testing Fuel Economy"): its BEV rows,
//! grouped into configurations, each with its measured results and what is wrong with them.

use std::collections::BTreeMap;

use crate::error::{Error, Result};

/// The columns the importer reads, by their names in the official files.
pub mod col {
    /// Model year.
    pub const YEAR: &str = "Model Year";
    /// Manufacturer.
    pub const MANUFACTURER: &str = "Vehicle Manufacturer Name";
    /// Make.
    pub const MAKE: &str = "Represented Test Veh Make";
    /// Model.
    pub const MODEL: &str = "Represented Test Veh Model";
    /// Test vehicle.
    pub const VEHICLE_ID: &str = "Test Vehicle ID";
    /// Configuration number.
    pub const CONFIGURATION: &str = "Test Veh Configuration #";
    /// Rated power, hp.
    pub const RATED_HP: &str = "Rated Horsepower";
    /// Drive system.
    pub const DRIVE: &str = "Drive System Description";
    /// Gear count.
    pub const GEARS: &str = "# of Gears";
    /// Equivalent test weight, lb.
    pub const WEIGHT_LB: &str = "Equivalent Test Weight (lbs.)";
    /// Motor (engine) rpm per mph in top gear.
    pub const NV: &str = "N/V Ratio";
    /// Test procedure.
    pub const PROCEDURE: &str = "Test Procedure Description";
    /// Fuel type (`Electricity` for a BEV).
    pub const FUEL: &str = "Test Fuel Type Description";
    /// The unadjusted result.
    pub const RESULT: &str = "RND_ADJ_FE";
    /// Its unit as written (always `MPG`).
    pub const UNIT: &str = "FE_UNIT";
    /// Target coastdown A.
    pub const A_LBF: &str = "Target Coef A (lbf)";
    /// Target coastdown B.
    pub const B_LBF_MPH: &str = "Target Coef B (lbf/mph)";
    /// Target coastdown C.
    pub const C_LBF_MPH2: &str = "Target Coef C (lbf/mph**2)";
    /// All of them, in the order they are looked for.
    pub const ALL: [&str; 18] = [
        YEAR,
        MANUFACTURER,
        MAKE,
        MODEL,
        VEHICLE_ID,
        CONFIGURATION,
        RATED_HP,
        DRIVE,
        GEARS,
        WEIGHT_LB,
        NV,
        PROCEDURE,
        FUEL,
        RESULT,
        UNIT,
        A_LBF,
        B_LBF_MPH,
        C_LBF_MPH2,
    ];
}

/// The procedures a configuration's results come from.
pub const UDDS: &str = "Charge Depleting UDDS";
/// The highway test.
pub const HIGHWAY: &str = "Charge Depleting Highway";
/// The cold (20 °F) FTP.
pub const COLD_FTP: &str = "Charge Depleting 20 Degree F FTP";

/// Energy of a US gallon of gasoline by the EPA's MPGe convention, Wh.
pub const WH_PER_GALLON_EQUIVALENT: f64 = 33_705.0;
/// Results below this are kWh per 100 mi, at or above it MPGe: no BEV uses 60 kWh/100 mi on
/// these tests, and none reaches only 60 MPGe (560 Wh/mi) on them either.
pub const UNIT_THRESHOLD: f64 = 60.0;

/// How a result was written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ResultUnit {
    /// Miles per gallon equivalent.
    Mpge,
    /// kWh per 100 mi.
    KwhPer100Mi,
}

impl ResultUnit {
    /// The unit a value of `RND_ADJ_FE` is in (see [`UNIT_THRESHOLD`]).
    pub fn of(value: f64) -> Self {
        if value < UNIT_THRESHOLD {
            Self::KwhPer100Mi
        } else {
            Self::Mpge
        }
    }

    /// Wall energy per mile for a value in this unit, Wh/mi.
    pub fn wh_per_mi(self, value: f64) -> f64 {
        match self {
            Self::Mpge => WH_PER_GALLON_EQUIVALENT / value,
            Self::KwhPer100Mi => 10.0 * value,
        }
    }

    /// Its name in comments.
    pub fn name(self) -> &'static str {
        match self {
            Self::Mpge => "MPGe",
            Self::KwhPer100Mi => "kWh/100 mi",
        }
    }
}

/// One measured result of a configuration: the mean of its tests.
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    /// Unadjusted wall energy, Wh/mi (the mean over the tests).
    pub wh_per_mi: f64,
    /// The values as written, with their units and their lines in the file.
    pub tests: Vec<(f64, ResultUnit, usize)>,
}

impl Measured {
    fn of(tests: Vec<(f64, ResultUnit, usize)>) -> Option<Self> {
        if tests.is_empty() {
            return None;
        }
        let wh = tests.iter().map(|&(v, u, _)| u.wh_per_mi(v)).sum::<f64>() / tests.len() as f64;
        Some(Self {
            wh_per_mi: wh,
            tests,
        })
    }

    /// The tests as a comment reads them: `184.5 MPGe (line 3012)`.
    pub fn describe(&self) -> String {
        let each: Vec<String> = self
            .tests
            .iter()
            .map(|&(v, u, line)| format!("{v} {} (line {line})", u.name()))
            .collect();
        if each.len() > 1 {
            format!("mean of {} tests: {}", each.len(), each.join(", "))
        } else {
            each.join("")
        }
    }

    /// Whether the tests are written in more than one unit.
    fn mixed_units(&self) -> bool {
        self.tests.windows(2).any(|w| w[0].1 != w[1].1)
    }
}

/// A BEV test configuration: what the list says of the vehicle and its results.
#[derive(Debug, Clone, PartialEq)]
pub struct Configuration {
    /// Model year.
    pub model_year: String,
    /// Manufacturer, as written.
    pub manufacturer: String,
    /// The make as written (the Lucid rows carry the year there; see [`Configuration::make`]).
    pub make_as_written: String,
    /// Model, as written.
    pub model: String,
    /// Test vehicle ID.
    pub test_vehicle_id: String,
    /// Configuration number within the test vehicle.
    pub configuration: String,
    /// The first line of the file (1-based, the header is line 1) of this configuration.
    pub line: usize,
    /// Rated power, hp.
    pub rated_hp: Option<f64>,
    /// Drive system, as written.
    pub drive: String,
    /// Gear count.
    pub gears: Option<f64>,
    /// Equivalent test weight, lb.
    pub weight_lb: Option<f64>,
    /// Motor rpm per mph.
    pub nv_rpm_per_mph: Option<f64>,
    /// Target coastdown coefficients: lbf, lbf/mph, lbf/mph².
    pub target: [Option<f64>; 3],
    /// The charge-depleting UDDS result.
    pub udds: Option<Measured>,
    /// The charge-depleting highway result.
    pub highway: Option<Measured>,
    /// The 20 °F FTP result, where there is one.
    pub cold_ftp: Option<Measured>,
    /// Other procedures listed for this configuration (FTP, HWFE, SC03, ...), with a result or
    /// none.
    pub other_tests: Vec<String>,
}

impl Configuration {
    /// The make: as written, or the manufacturer's first word where the make is a number (the
    /// Lucid rows say `2022`).
    pub fn make(&self) -> String {
        let m = self.make_as_written.trim();
        if m.is_empty() || m.chars().all(|c| c.is_ascii_digit()) {
            self.manufacturer
                .split_whitespace()
                .next()
                .unwrap_or("")
                .to_string()
        } else {
            m.to_string()
        }
    }

    /// Whether the drive powers both axles.
    pub fn all_wheel_drive(&self) -> bool {
        let d = self.drive.to_ascii_lowercase();
        d.contains("all wheel") || d.contains("4-wheel") || d.contains("four wheel")
    }

    /// Whether the first letter of the manufacturer's name is A to M (the fit's training half).
    pub fn in_training_half(&self) -> bool {
        in_training_half(&self.manufacturer)
    }

    /// Problems of the results that the file does not say: units mixed within a result or
    /// between the two, which leaves the reading of at least one in doubt.
    pub fn unit_problem(&self) -> Option<String> {
        let (u, h) = (self.udds.as_ref()?, self.highway.as_ref()?);
        if u.mixed_units() || h.mixed_units() {
            return Some("its repeated tests are written in different units".into());
        }
        let (uu, hu) = (u.tests[0].1, h.tests[0].1);
        (uu != hu).then(|| {
            format!(
                "its UDDS result reads as {} ({}) and its highway result as {} ({}): one of the two is in neither unit",
                uu.name(),
                u.tests[0].0,
                hu.name(),
                h.tests[0].0
            )
        })
    }
}

/// A configuration's tests as read: UDDS, highway and cold FTP, each value with its unit and
/// line.
type Tests = [Vec<(f64, ResultUnit, usize)>; 3];

/// Whether a manufacturer's name starts with A to M: the half the imported defaults were
/// fitted on (N to Z is held out).
pub fn in_training_half(manufacturer: &str) -> bool {
    manufacturer
        .trim()
        .chars()
        .next()
        .is_some_and(|c| c.to_ascii_uppercase() <= 'M')
}

/// A whole list's BEV configurations, in the order of their first rows.
#[derive(Debug, Clone, PartialEq)]
pub struct TestCarList {
    /// The configurations.
    pub configurations: Vec<Configuration>,
    /// Rows read in all, and BEV rows among them.
    pub rows: usize,
    /// BEV rows among them.
    pub bev_rows: usize,
}

/// Where each of `names` stands in a list's header `headers`, by its trimmed name; a missing one
/// is an error naming it and who `needs` it.
pub(crate) fn column_index(
    origin: &str,
    headers: &csv::StringRecord,
    names: &[&'static str],
    needs: &str,
) -> Result<BTreeMap<&'static str, usize>> {
    names
        .iter()
        .map(|&name| {
            let i = headers
                .iter()
                .position(|h| h.trim() == name)
                .ok_or_else(|| Error::Csv {
                    origin: origin.to_string(),
                    line: 1,
                    column: Some(name.to_string()),
                    message: format!("the header lacks the column `{name}`, which {needs}"),
                })?;
            Ok((name, i))
        })
        .collect()
}

/// Text of a file that is UTF-8 (with or without a byte-order mark) or, failing that, Latin-1.
pub fn decode(bytes: &[u8]) -> String {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    match std::str::from_utf8(bytes) {
        Ok(s) => s.to_string(),
        Err(_) => bytes.iter().map(|&b| b as char).collect(),
    }
}

impl TestCarList {
    /// Reads a test car list (the bytes of the official CSV file of any model year with the
    /// columns in [`col::ALL`]); `origin` names it in errors. A missing column is an error
    /// naming it.
    pub fn parse(origin: &str, bytes: &[u8]) -> Result<Self> {
        let text = decode(bytes);
        let mut reader = csv::ReaderBuilder::new()
            .flexible(true)
            .from_reader(text.as_bytes());
        let csv_error = |line: usize, message: String| Error::Csv {
            origin: origin.to_string(),
            line,
            column: None,
            message,
        };
        let headers = reader
            .headers()
            .map_err(|e| csv_error(1, e.to_string()))?
            .clone();
        let reads = col::ALL.map(|c| format!("`{c}`")).join(", ");
        let index = column_index(
            origin,
            &headers,
            &col::ALL,
            &format!("the importer needs (it reads {reads})"),
        )?;
        let mut rows = 0;
        let mut bev_rows = 0;
        let mut order: Vec<(String, String)> = Vec::new();
        let mut by_key: BTreeMap<(String, String), (Configuration, Tests)> = BTreeMap::new();
        for (i, record) in reader.records().enumerate() {
            let line = i + 2;
            let record = record.map_err(|e| csv_error(line, e.to_string()))?;
            rows += 1;
            let get = |name: &str| record.get(index[name]).unwrap_or("").trim().to_string();
            if get(col::FUEL) != "Electricity" {
                continue;
            }
            bev_rows += 1;
            let number = |name: &str| get(name).parse::<f64>().ok().filter(|v| v.is_finite());
            let key = (get(col::VEHICLE_ID), get(col::CONFIGURATION));
            let entry = by_key.entry(key.clone()).or_insert_with(|| {
                order.push(key.clone());
                (
                    Configuration {
                        model_year: get(col::YEAR),
                        manufacturer: get(col::MANUFACTURER),
                        make_as_written: get(col::MAKE),
                        model: get(col::MODEL),
                        test_vehicle_id: key.0.clone(),
                        configuration: key.1.clone(),
                        line,
                        rated_hp: number(col::RATED_HP),
                        drive: get(col::DRIVE),
                        gears: number(col::GEARS),
                        weight_lb: number(col::WEIGHT_LB),
                        nv_rpm_per_mph: number(col::NV),
                        target: [
                            number(col::A_LBF),
                            number(col::B_LBF_MPH),
                            number(col::C_LBF_MPH2),
                        ],
                        udds: None,
                        highway: None,
                        cold_ftp: None,
                        other_tests: Vec::new(),
                    },
                    [Vec::new(), Vec::new(), Vec::new()],
                )
            });
            let procedure = get(col::PROCEDURE);
            let slot = [UDDS, HIGHWAY, COLD_FTP]
                .iter()
                .position(|p| *p == procedure);
            let result = number(col::RESULT).filter(|&v| v > 0.0);
            match (slot, result) {
                (Some(k), Some(v)) => entry.1[k].push((v, ResultUnit::of(v), line)),
                _ => {
                    let listed = if result.is_some() {
                        procedure.clone()
                    } else {
                        format!("{procedure} (no result)")
                    };
                    if !entry.0.other_tests.contains(&listed) {
                        entry.0.other_tests.push(listed);
                    }
                }
            }
        }
        let configurations = order
            .into_iter()
            .filter_map(|key| by_key.remove(&key))
            .map(|(mut c, tests)| {
                let [u, h, f] = tests;
                c.udds = Measured::of(u);
                c.highway = Measured::of(h);
                c.cold_ftp = Measured::of(f);
                c
            })
            .collect();
        Ok(Self {
            configurations,
            rows,
            bev_rows,
        })
    }
}
