//! The engine import on a small list written by hand: each kind of row classified as it should
//! be, the results averaged and attached, the ratios scaled to the N/V, and the files it writes
//! runnable; the index read back by both validations.

use super::{import, list, parse};
use crate::epa::import::{Status, MPH_MPS};
use crate::epa::index::index_csv;
use crate::vehicle::Vehicle;

const HEADER: &str = "Model Year,Vehicle Manufacturer Name,Represented Test Veh Make,Represented Test Veh Model,Test Vehicle ID,Test Veh Configuration #,Rated Horsepower,Drive System Description,# of Gears,Equivalent Test Weight (lbs.),N/V Ratio,Test Procedure Description,Test Fuel Type Description,RND_ADJ_FE,FE_UNIT,Target Coef A (lbf),Target Coef B (lbf/mph),Target Coef C (lbf/mph**2),Test Veh Displacement (L),# of Cylinders and Rotors,Tested Transmission Type Code,Transmission Lockup?,Axle Ratio,Vehicle Type,Test Category,CO2 (g/mi),FE Bag 1,FE Bag 2,FE Bag 3,Analytically Derived FE?";

/// A row: vehicle, configuration, make, model, transmission code, gears, fuel, procedure,
/// category, mpg, derived.
#[allow(clippy::too_many_arguments)]
fn row(
    id: &str,
    make: &str,
    model: &str,
    tr: &str,
    gears: u32,
    fuel: &str,
    cat: &str,
    mpg: f64,
    derived: bool,
) -> String {
    let procedure = match cat {
        "FTP" if fuel.starts_with("Cold") => "Cold CO",
        "FTP" => "Federal fuel 2-day exhaust (w/can load)",
        "HWY" => "HWFE",
        "CD" => "Charge Depleting UDDS",
        other => other,
    };
    format!(
        "2022,{make} Motor,{make},{model},{id},0,203,\"2-Wheel Drive, Front\",{gears},3625,25.1,{procedure},{fuel},{mpg},MPG,25.587,0.19688,0.016371,2.487,4,{tr},Y,2.8,Car,{cat},250.0,34.9,35.1,39.9,{}",
        if derived { "Yes" } else { "No" }
    )
}

const GAS: &str = "Tier 2 Cert Gasoline";

fn list_text() -> String {
    let mut rows = vec![HEADER.to_string()];
    // A car: two FTPs, a highway test, a US06 and a 20 °F FTP on the cold test fuel.
    rows.push(row(
        "CAR", "Acme", "SEDAN", "SA", 8, GAS, "FTP", 36.0, false,
    ));
    rows.push(row(
        "CAR", "Acme", "SEDAN", "SA", 8, GAS, "FTP", 37.0, false,
    ));
    rows.push(row(
        "CAR", "Acme", "SEDAN", "SA", 8, GAS, "HWY", 57.0, false,
    ));
    rows.push(row(
        "CAR", "Acme", "SEDAN", "SA", 8, GAS, "US06", 30.0, false,
    ));
    rows.push(row(
        "CAR",
        "Acme",
        "SEDAN",
        "SA",
        8,
        "Cold CO Regular (Tier 2)",
        "FTP",
        28.0,
        false,
    ));
    // A CVT car.
    rows.push(row(
        "CVT", "Acme", "HATCH", "CVT", 1, GAS, "FTP", 40.0, false,
    ));
    rows.push(row(
        "CVT", "Acme", "HATCH", "CVT", 1, GAS, "HWY", 50.0, false,
    ));
    // A hybrid by name, a plug-in by its charge-depleting test, a Lexus h.
    rows.push(row(
        "HEV",
        "Acme",
        "SEDAN HYBRID",
        "CVT",
        1,
        GAS,
        "FTP",
        60.0,
        false,
    ));
    rows.push(row(
        "HEV",
        "Acme",
        "SEDAN HYBRID",
        "CVT",
        1,
        GAS,
        "HWY",
        55.0,
        false,
    ));
    rows.push(row("PHV", "Acme", "WAGON", "SA", 6, GAS, "CD", 40.0, false));
    rows.push(row(
        "PHV", "Acme", "WAGON", "SA", 6, GAS, "FTP", 40.0, false,
    ));
    rows.push(row(
        "PHV", "Acme", "WAGON", "SA", 6, GAS, "HWY", 40.0, false,
    ));
    rows.push(row(
        "LEX", "Lexus", "ES 300h", "CVT", 1, GAS, "FTP", 60.0, false,
    ));
    // A hybrid by its results alone: its FTP above its highway.
    rows.push(row("FHV", "Acme", "UTE", "CVT", 1, GAS, "FTP", 56.0, false));
    rows.push(row("FHV", "Acme", "UTE", "CVT", 1, GAS, "HWY", 50.0, false));
    // Derived by analysis only; another transmission; a fuel not in the table.
    rows.push(row("ADF", "Acme", "COUPE", "A", 6, GAS, "FTP", 30.0, true));
    rows.push(row("ADF", "Acme", "COUPE", "A", 6, GAS, "HWY", 40.0, true));
    rows.push(row("OTH", "Acme", "VAN", "OT", 6, GAS, "FTP", 30.0, false));
    rows.push(row("OTH", "Acme", "VAN", "OT", 6, GAS, "HWY", 40.0, false));
    let e10 = "Tier 3 E10 Premium Gasoline (9 RVP @Low Alt.)";
    rows.push(row("E10", "Acme", "GT", "A", 6, e10, "FTP", 30.0, false));
    rows.join("\n") + "\n"
}

#[test]
fn every_kind_of_row_is_classified() {
    let configurations = parse("list.csv", list_text().as_bytes()).unwrap();
    let ids: Vec<&str> = configurations
        .iter()
        .map(|c| c.test_vehicle_id.as_str())
        .collect();
    assert_eq!(
        ids,
        ["CAR", "CVT", "HEV", "PHV", "LEX", "FHV", "ADF", "OTH", "E10"]
    );
    let car = &configurations[0];
    assert_eq!(car.ftp.mpg(), Some(36.5));
    assert_eq!(car.highway.mpg(), Some(57.0));
    assert_eq!(car.us06.mpg(), Some(30.0));
    assert_eq!(
        car.cold_ftp.mpg(),
        Some(28.0),
        "the 20 °F FTP on its cold fuel belongs to the car"
    );
    assert_eq!(car.ftp.bags(), Some([34.9, 35.1, 39.9]));
    let imported = import(&configurations);
    let status = |id: &str| {
        imported
            .iter()
            .find(|i| i.configuration.test_vehicle_id == id)
            .unwrap()
            .status
            .clone()
    };
    assert_eq!(status("CAR"), Status::Ok);
    assert_eq!(status("CVT"), Status::Ok);
    for (id, why) in [
        ("HEV", "HYBRID"),
        ("PHV", "charge-depleting"),
        ("LEX", "sold only as one"),
        ("OTH", "`OT`"),
        ("E10", "fuels table"),
    ] {
        let Status::Unusable(w) = status(id) else {
            panic!("{id}: {:?}", status(id))
        };
        assert!(w.contains(why), "{id}: {w}");
    }
    assert!(matches!(status("ADF"), Status::Suspect(w) if w.contains("derived")));
    assert!(
        matches!(status("FHV"), Status::Suspect(ref w) if w.contains("hybrid")),
        "{:?}",
        status("FHV")
    );
}

/// The written files run, and their top gear turns the engine at the list's N/V: 25.1 rpm/mph
/// with the axle ratio 2.8 on the car's 0.33 m wheels.
#[test]
fn the_files_run_at_the_lists_nv() {
    let imported = import(&parse("list.csv", list_text().as_bytes()).unwrap());
    for id in ["CAR", "CVT"] {
        let i = imported
            .iter()
            .find(|i| i.configuration.test_vehicle_id == id)
            .unwrap();
        let (_, text) = i.file.as_ref().unwrap();
        let v = Vehicle::from_toml_str(id, text, &[]).unwrap();
        let crate::powertrain::Powertrain::Conventional(p) = &v.powertrain else {
            panic!("{id}")
        };
        let top = *p.gearbox.ratios.last().unwrap();
        let nv = top * 2.8 * 60.0 * MPH_MPS / (std::f64::consts::TAU * 0.33);
        assert!((nv - 25.1).abs() < 1e-3, "{id}: {nv}");
        let (kind, gears) = if id == "CAR" {
            ("automatic", 8)
        } else {
            ("cvt", 24)
        };
        assert_eq!((p.gearbox.kind, p.gearbox.ratios.len()), (kind, gears));
        let (mpg, _, bags) = super::validate::predict(&v, [true, true, false, false]).unwrap();
        assert!(bags.is_some_and(|b| b[0] < b[2]), "{id}: {bags:?}");
        assert!(mpg[0] > 15.0 && mpg[1] > mpg[0] * 0.9, "{id}: {mpg:?}");
    }
}

/// The index holds the engine rows beside the BEVs; the BEV validation passes over them and
/// the engine validation reads them (leaving out those with nothing measured).
#[test]
fn the_index_is_read_by_both_validations() {
    let engines = import(&parse("list.csv", list_text().as_bytes()).unwrap());
    let text = index_csv(&[], &engines).unwrap();
    assert!(crate::epa::validate::read_index("index.csv", &text)
        .unwrap()
        .is_empty());
    let rows = super::validate::read_index("index.csv", &text).unwrap();
    let files: Vec<&str> = rows.iter().map(|r| r.file.as_str()).collect();
    // The hybrids by name, the other transmission and the E10 car have no file; the derived
    // car nothing measured; the hybrid by its results is read, its status suspect.
    assert_eq!(
        files,
        [
            "acme-sedan-car-0-gasoline.toml",
            "acme-hatch-cvt-0-gasoline.toml",
            "acme-ute-fhv-0-gasoline.toml"
        ]
    );
    let car = rows.iter().find(|r| r.file.contains("sedan-car")).unwrap();
    assert_eq!(car.measured, [36.5, 57.0, 30.0, 28.0]);
    assert_eq!(
        (car.transmission.as_str(), car.co2_g_per_mi),
        ("automatic", 250.0)
    );
    assert!(list::FUELS.iter().any(|f| f.1 == Some("e85")));
}
