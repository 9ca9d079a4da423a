//! The EPA's 20 °F FTP: the 2022 test car list's eight Teslas with a cold result, run as
//! `evsim run --vehicle FILE --cycle ftp75 --ambient-c -6.7` runs them, on the files the
//! importer writes (their heat pumps from `data/epa/heaters.csv`, the thermal defaults of
//! docs/thermal-model.md, "Imported vehicles"; the one fitted value, the cabin's fresh air, on
//! the Model 3 and Model Y alone).

use evsim::epa::{self, Facts, Status, TestCarList};
use evsim::thermal::Ambient;
use evsim::{run, PreparedCycle, RunSpec, Vehicle};

const LIST: &[u8] = include_bytes!("../../../data/epa/22-tstcar-bev.csv");
const NONE: RunSpec = RunSpec::backward();

struct Cold {
    model: String,
    training: bool,
    measured_75f_udds: f64,
    measured_cold: f64,
    isothermal: f64,
    cold: f64,
}

fn teslas() -> Vec<Cold> {
    let list = TestCarList::parse("22-tstcar-bev.csv", LIST).unwrap();
    let ftp = PreparedCycle::new(&evsim::cycle::resolve_cycle("ftp75").unwrap());
    let at = Ambient {
        ambient_c: -6.7,
        soak_c: None,
    };
    epa::import(&list, &Facts::embedded(), &epa::DEFAULTS)
        .into_iter()
        .filter(|i| i.status == Status::Ok && i.configuration.make() == "Tesla")
        .filter_map(|i| {
            let c = &i.configuration;
            let measured = c.cold_ftp.as_ref()?.wh_per_mi;
            let (name, text) = i.file.as_ref().unwrap();
            let v = Vehicle::from_toml_str(name, text, &[]).unwrap();
            let weighted =
                |s: evsim::results::VehicleSummary| s.ftp_weighted_wh_per_mi_wall.unwrap();
            Some(Cold {
                model: c.model.clone(),
                training: c.model.starts_with("Model 3") || c.model.starts_with("Model Y"),
                measured_75f_udds: c.udds.as_ref().unwrap().wh_per_mi,
                measured_cold: measured,
                isothermal: weighted(run(&v, &ftp, &NONE).unwrap().summary),
                cold: weighted(run(&v, &ftp, &NONE.at(Some(at))).unwrap().summary),
            })
        })
        .collect()
}

fn mae(e: impl Iterator<Item = f64>) -> f64 {
    let e: Vec<f64> = e.collect();
    e.iter().map(|x| x.abs()).sum::<f64>() / e.len() as f64
}

#[test]
fn the_eight_teslas_20f_ftp_is_predicted_within_8_percent() {
    let cars = teslas();
    assert_eq!(cars.len(), 8, "the 2022 list's Teslas with a 20 °F FTP");
    for c in &cars {
        eprintln!(
            "{:32} {} measured {:5.1} (75 °F UDDS {:5.1}, ×{:.3}) predicted {:5.1} (×{:.3}): {:+.1} %",
            c.model,
            if c.training { "training" } else { "held out" },
            c.measured_cold,
            c.measured_75f_udds,
            c.measured_cold / c.measured_75f_udds,
            c.cold,
            c.cold / c.isothermal,
            100.0 * (c.cold / c.measured_cold - 1.0)
        );
    }
    // Unadjusted wall consumption: the check.
    let absolute = mae(cars.iter().map(|c| c.cold / c.measured_cold - 1.0));
    assert!(absolute < 0.08, "MAE {absolute}");
    // What the thermal model owns: the cold's factor on the 75 °F consumption, measured
    // (cold FTP over the 75 °F UDDS) against predicted (over the isothermal FTP), on the half
    // the fresh air was fitted on and on the half held out.
    let ratio = |training: bool| {
        mae(cars
            .iter()
            .filter(|c| c.training == training)
            .map(|c| (c.cold / c.isothermal) / (c.measured_cold / c.measured_75f_udds) - 1.0))
    };
    let (train, held_out) = (ratio(true), ratio(false));
    eprintln!("absolute MAE {absolute:.4}; factor MAE training {train:.4}, held out {held_out:.4}");
    assert!(train < 0.03 && held_out < 0.05, "{train} {held_out}");
}

#[test]
fn every_imported_vehicle_runs_in_the_cold_and_the_heat() {
    let list = TestCarList::parse("22-tstcar-bev.csv", LIST).unwrap();
    let udds = PreparedCycle::new(&evsim::cycle::resolve_cycle("udds").unwrap());
    let (mut heat_pumps, mut resistance) = (0, 0);
    for i in epa::import(&list, &Facts::embedded(), &epa::DEFAULTS) {
        let (name, text) = i.file.as_ref().unwrap();
        let v = Vehicle::from_toml_str(name, text, &[]).unwrap();
        let th = v
            .thermal
            .as_ref()
            .expect("every imported vehicle has [thermal]");
        match th.hvac.source {
            evsim::thermal::model::HeatSource::HeatPump { .. } => heat_pumps += 1,
            evsim::thermal::model::HeatSource::Resistance => resistance += 1,
        }
        for ambient_c in [-6.7, 35.0] {
            let at = Ambient {
                ambient_c,
                soak_c: None,
            };
            let s = run(&v, &udds, &NONE.at(Some(at))).unwrap().summary;
            assert!(
                s.ledger.closure_relative_error < 1e-9,
                "{name} at {ambient_c}"
            );
            let t = s.thermal.unwrap();
            assert!(
                t.heat_closure_relative_error < 1e-9,
                "{name} at {ambient_c}"
            );
            let hvac = t.heat_pump_wh + t.resistance_heater_wh + t.air_conditioning_wh;
            assert!(hvac > 0.0, "{name} at {ambient_c}");
        }
    }
    // The 2022 list's Teslas (13 configurations) with heat pumps; the rest resistance heaters.
    assert_eq!((heat_pumps, resistance), (13, 84));
}
