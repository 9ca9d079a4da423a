//! The test car list's engine configurations: every row burning a liquid fuel, grouped by test
//! vehicle, configuration and fuel, with its FTP, highway, US06 and 20 °F FTP results.

use std::collections::BTreeMap;

use crate::epa::list::{col, column_index, decode};
use crate::error::{Error, Result};

/// The columns an engine configuration needs beyond [`col::ALL`].
pub mod more {
    /// Displacement, L.
    pub const DISPLACEMENT_L: &str = "Test Veh Displacement (L)";
    /// Cylinders.
    pub const CYLINDERS: &str = "# of Cylinders and Rotors";
    /// Transmission type code (A, SA, AM, AMS, M, CVT, SCV, OT).
    pub const TRANSMISSION: &str = "Tested Transmission Type Code";
    /// Whether the transmission locks up (Y or N).
    pub const LOCKUP: &str = "Transmission Lockup?";
    /// Axle (final drive) ratio.
    pub const AXLE: &str = "Axle Ratio";
    /// Car, Truck or Both.
    pub const VEHICLE_TYPE: &str = "Vehicle Type";
    /// The test's category (FTP, HWY, US06, SC03, CD).
    pub const CATEGORY: &str = "Test Category";
    /// CO2, g/mi.
    pub const CO2: &str = "CO2 (g/mi)";
    /// The FTP's bags, mpg.
    pub const BAGS: [&str; 3] = ["FE Bag 1", "FE Bag 2", "FE Bag 3"];
    /// Whether the result was derived by analysis rather than measured.
    pub const DERIVED: &str = "Analytically Derived FE?";
    /// All of them.
    pub const ALL: [&str; 12] = [
        DISPLACEMENT_L,
        CYLINDERS,
        TRANSMISSION,
        LOCKUP,
        AXLE,
        VEHICLE_TYPE,
        CATEGORY,
        CO2,
        BAGS[0],
        BAGS[1],
        BAGS[2],
        DERIVED,
    ];
}

/// A liquid test fuel as the list names it, and the fuels table's name for it (`None`: not in
/// the table).
pub const FUELS: [(&str, Option<&str>); 4] = [
    ("Tier 2 Cert Gasoline", Some("gasoline")),
    ("Federal Cert Diesel 7-15 PPM Sulfur", Some("diesel")),
    ("E85 (85% Ethanol 15% EPA Unleaded Gasoline)", Some("e85")),
    ("Tier 3 E10 Premium Gasoline (9 RVP @Low Alt.)", None),
];

/// The 20 °F FTP's fuels, and the certification fuel whose configuration each belongs to.
pub const COLD_FUELS: [(&str, &str); 4] = [
    ("Cold CO Regular (Tier 2)", "Tier 2 Cert Gasoline"),
    ("Cold CO Premium (Tier 2)", "Tier 2 Cert Gasoline"),
    (
        "Cold CO Diesel 7-15 ppm Sulfur",
        "Federal Cert Diesel 7-15 PPM Sulfur",
    ),
    (
        "Cold CO E10 Premium Gasoline (Tier 3)",
        "Tier 3 E10 Premium Gasoline (9 RVP @Low Alt.)",
    ),
];

/// One measured result: the mean of its measured tests (those derived by analysis are kept
/// apart), mpg, with CO2 g/mi and the FTP's bags where given, and the lines it is read from.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Result1 {
    /// Measured tests: (mpg, CO2 g/mi or 0, bags or none, line).
    pub measured: Vec<(f64, f64, Option<[f64; 3]>, usize)>,
    /// Tests derived by analysis (ADFE): mpg and line.
    pub derived: Vec<(f64, usize)>,
}

impl Result1 {
    /// The mean measured mpg (`None`: no measured test).
    pub fn mpg(&self) -> Option<f64> {
        let n = self.measured.len();
        (n > 0).then(|| self.measured.iter().map(|t| t.0).sum::<f64>() / n as f64)
    }

    /// The mean measured CO2, g/mi (`None`: none given).
    pub fn co2_g_per_mi(&self) -> Option<f64> {
        let v: Vec<f64> = self
            .measured
            .iter()
            .map(|t| t.1)
            .filter(|c| *c > 0.0)
            .collect();
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    }

    /// The first measured test's bags.
    pub fn bags(&self) -> Option<[f64; 3]> {
        self.measured.iter().find_map(|t| t.2)
    }

    /// The tests as a comment reads them: `36.2 mpg (line 3012)`.
    pub fn describe(&self) -> String {
        let mut each: Vec<String> = self
            .measured
            .iter()
            .map(|t| format!("{} mpg (line {})", t.0, t.3))
            .collect();
        each.extend(
            self.derived
                .iter()
                .map(|t| format!("{} mpg derived, not measured (line {})", t.0, t.1)),
        );
        each.join(", ")
    }
}

/// An engine configuration: what the list says of the vehicle, and its results.
#[derive(Debug, Clone, PartialEq)]
pub struct EngineConfiguration {
    /// Model year, manufacturer, make and model as written.
    pub model_year: String,
    /// Manufacturer.
    pub manufacturer: String,
    /// Make.
    pub make: String,
    /// Model.
    pub model: String,
    /// Test vehicle and configuration.
    pub test_vehicle_id: String,
    /// Configuration number.
    pub configuration: String,
    /// The list's name of the test fuel.
    pub fuel: String,
    /// The configuration's first line in the file.
    pub line: usize,
    /// Displacement, L; cylinders; rated power, hp.
    pub displacement_l: Option<f64>,
    /// Cylinders.
    pub cylinders: Option<f64>,
    /// Rated power, hp.
    pub rated_hp: Option<f64>,
    /// Transmission type code, gears, lockup.
    pub transmission: String,
    /// Gears.
    pub gears: Option<f64>,
    /// Whether the transmission locks up.
    pub lockup: bool,
    /// Drive system as written; vehicle type (Car, Truck, Both).
    pub drive: String,
    /// Vehicle type.
    pub vehicle_type: String,
    /// Equivalent test weight, lb.
    pub weight_lb: Option<f64>,
    /// Axle ratio; engine rpm per mph in top gear.
    pub axle_ratio: Option<f64>,
    /// N/V.
    pub nv_rpm_per_mph: Option<f64>,
    /// Target coastdown coefficients: lbf, lbf/mph, lbf/mph².
    pub target: [Option<f64>; 3],
    /// The FTP (the composite), highway, US06 and 20 °F FTP results.
    pub ftp: Result1,
    /// Highway.
    pub highway: Result1,
    /// US06.
    pub us06: Result1,
    /// The 20 °F FTP.
    pub cold_ftp: Result1,
    /// Procedures with a charge-depleting test (a plug-in hybrid's).
    pub charge_depleting: bool,
}

impl EngineConfiguration {
    /// The fuels table's name of the test fuel (`None`: not in it).
    pub fn fuel_kind(&self) -> Option<&'static str> {
        FUELS.iter().find(|f| f.0 == self.fuel).and_then(|f| f.1)
    }

    /// Whether the manufacturer sorts from A to M.
    pub fn in_training_half(&self) -> bool {
        crate::epa::list::in_training_half(&self.manufacturer)
    }
}

/// The engine configurations of a test car list, in the order of their first rows.
pub fn parse(origin: &str, bytes: &[u8]) -> Result<Vec<EngineConfiguration>> {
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
    let names: Vec<&'static str> = col::ALL.iter().chain(more::ALL.iter()).copied().collect();
    let index = column_index(origin, &headers, &names, "the engine import needs")?;
    let mut order = Vec::new();
    let mut by_key: BTreeMap<(String, String, String), EngineConfiguration> = BTreeMap::new();
    let mut cold = Vec::new();
    for (i, record) in reader.records().enumerate() {
        let line = i + 2;
        let record = record.map_err(|e| csv_error(line, e.to_string()))?;
        let get = |name: &str| record.get(index[name]).unwrap_or("").trim().to_string();
        let number = |name: &str| get(name).parse::<f64>().ok().filter(|v| v.is_finite());
        let fuel = get(col::FUEL);
        let mpg = number(col::RESULT).filter(|v| *v > 0.0);
        let derived = get(more::DERIVED) == "Yes";
        let co2 = number(more::CO2).unwrap_or(0.0);
        let bags = more::BAGS.map(|b| number(b).filter(|v| *v > 0.0));
        let bags = match bags {
            [Some(a), Some(b), Some(c)] => Some([a, b, c]),
            _ => None,
        };
        let (id, cfg) = (get(col::VEHICLE_ID), get(col::CONFIGURATION));
        if let Some((_, base)) = COLD_FUELS.iter().find(|c| c.0 == fuel) {
            if let Some(v) = mpg {
                cold.push(((id, cfg, base.to_string()), v, co2, derived, line));
            }
            continue;
        }
        if !FUELS.iter().any(|f| f.0 == fuel) {
            continue;
        }
        let key = (id.clone(), cfg.clone(), fuel.clone());
        let entry = by_key.entry(key.clone()).or_insert_with(|| {
            order.push(key.clone());
            EngineConfiguration {
                model_year: get(col::YEAR),
                manufacturer: get(col::MANUFACTURER),
                make: get(col::MAKE),
                model: get(col::MODEL),
                test_vehicle_id: id,
                configuration: cfg,
                fuel: fuel.clone(),
                line,
                displacement_l: number(more::DISPLACEMENT_L),
                cylinders: number(more::CYLINDERS),
                rated_hp: number(col::RATED_HP),
                transmission: get(more::TRANSMISSION),
                gears: number(col::GEARS),
                lockup: get(more::LOCKUP) == "Y",
                drive: get(col::DRIVE),
                vehicle_type: get(more::VEHICLE_TYPE),
                weight_lb: number(col::WEIGHT_LB),
                axle_ratio: number(more::AXLE),
                nv_rpm_per_mph: number(col::NV),
                target: [
                    number(col::A_LBF),
                    number(col::B_LBF_MPH),
                    number(col::C_LBF_MPH2),
                ],
                ftp: Result1::default(),
                highway: Result1::default(),
                us06: Result1::default(),
                cold_ftp: Result1::default(),
                charge_depleting: false,
            }
        });
        let slot = match get(more::CATEGORY).as_str() {
            "FTP" => &mut entry.ftp,
            "HWY" => &mut entry.highway,
            "US06" => &mut entry.us06,
            "CD" => {
                entry.charge_depleting = true;
                continue;
            }
            _ => continue,
        };
        if let Some(v) = mpg {
            if derived {
                slot.derived.push((v, line));
            } else {
                slot.measured.push((v, co2, bags, line));
            }
        }
    }
    for (key, v, co2, derived, line) in cold {
        if let Some(c) = by_key.get_mut(&key) {
            if derived {
                c.cold_ftp.derived.push((v, line));
            } else {
                c.cold_ftp.measured.push((v, co2, None, line));
            }
        }
    }
    Ok(order
        .into_iter()
        .filter_map(|k| by_key.remove(&k))
        .collect())
}
