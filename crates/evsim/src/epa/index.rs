//! `index.csv`: one row per configuration of an import, BEV and engine alike, with its file,
//! its status and its measured results, and the writing of the import's files.

use super::import::Imported;

/// The header of `index.csv`: the columns the issue names, then the 20 °F result, the other
/// tests listed and the notes; then the test fuel, the powertrain and an engine vehicle's own
/// (its transmission kind, its measured mpg and CO2, and the FTP's bags as `b1;b2;b3`).
pub const INDEX_HEADER: [&str; 21] = [
    "file",
    "test_vehicle_id",
    "configuration",
    "manufacturer",
    "make",
    "model",
    "udds_wh_per_mi",
    "hwfet_wh_per_mi",
    "status",
    "cold_ftp_wh_per_mi",
    "other_tests",
    "notes",
    "test_fuel",
    "powertrain",
    "transmission",
    "ftp_mpg",
    "hwfet_mpg",
    "us06_mpg",
    "cold_ftp_mpg",
    "ftp_co2_g_per_mi",
    "ftp_bags_mpg",
];

/// `index.csv` of an import: the BEV configurations, then the engine configurations.
pub fn index_csv(
    imported: &[Imported],
    engines: &[super::engines::EngineImported],
) -> crate::Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let io = |e: csv::Error| crate::Error::invalid("index.csv", "", e.to_string());
    w.write_record(INDEX_HEADER).map_err(io)?;
    let wh = |m: &Option<super::list::Measured>| {
        m.as_ref()
            .map_or(String::new(), |m| format!("{:.2}", m.wh_per_mi))
    };
    for i in imported {
        let c = &i.configuration;
        let mut row = vec![
            i.file.as_ref().map_or("", |f| f.0.as_str()).to_string(),
            c.test_vehicle_id.clone(),
            c.configuration.clone(),
            c.manufacturer.clone(),
            c.make(),
            c.model.clone(),
            wh(&c.udds),
            wh(&c.highway),
            i.status.text(),
            wh(&c.cold_ftp),
            c.other_tests.join("; "),
            i.notes.join("; "),
            "electricity".into(),
            "electric".into(),
        ];
        row.resize(INDEX_HEADER.len(), String::new());
        w.write_record(&row).map_err(io)?;
    }
    let mpg = |m: Option<f64>| m.map_or(String::new(), |v| format!("{v:.4}"));
    for i in engines {
        let c = &i.configuration;
        let fuel = c.fuel_kind().unwrap_or(c.fuel.as_str());
        let row = [
            i.file.as_ref().map_or("", |f| f.0.as_str()).to_string(),
            c.test_vehicle_id.clone(),
            c.configuration.clone(),
            c.manufacturer.clone(),
            c.make.clone(),
            c.model.clone(),
            String::new(),
            String::new(),
            i.status.text(),
            String::new(),
            String::new(),
            i.notes.join("; "),
            fuel.to_string(),
            "conventional".into(),
            i.transmission.clone(),
            mpg(c.ftp.mpg()),
            mpg(c.highway.mpg()),
            mpg(c.us06.mpg()),
            mpg(c.cold_ftp.mpg()),
            mpg(c.ftp.co2_g_per_mi()),
            c.ftp
                .bags()
                .map_or(String::new(), |b| b.map(|v| format!("{v:.4}")).join(";")),
        ];
        w.write_record(&row).map_err(io)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| crate::Error::invalid("index.csv", "", e.to_string()))?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// Writes each vehicle file and `index.csv` into `dir` (which must exist); returns the paths.
pub fn save(
    dir: &std::path::Path,
    imported: &[Imported],
    engines: &[super::engines::EngineImported],
) -> crate::Result<Vec<std::path::PathBuf>> {
    let mut paths = Vec::new();
    let write = |path: std::path::PathBuf, text: &str| {
        std::fs::write(&path, text).map_err(|source| crate::Error::Write {
            path: path.clone(),
            source,
        })?;
        Ok::<_, crate::Error>(path)
    };
    let files = imported
        .iter()
        .filter_map(|i| i.file.as_ref())
        .chain(engines.iter().filter_map(|i| i.file.as_ref()));
    for (name, text) in files {
        paths.push(write(dir.join(name), text)?);
    }
    paths.push(write(
        dir.join("index.csv"),
        &index_csv(imported, engines)?,
    )?);
    Ok(paths)
}
