//! Sweeps at an ambient temperature: `ambient_c` for every case, or varied as a parameter; each
//! case is the thermal run of its vehicle at its ambient.

use evsim::run;
use std::path::Path;

use evsim::sweep::Sweep;
use evsim::thermal::Ambient;
use evsim::{PreparedCycle, RunSpec, Vehicle};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

fn sweep(text: &str) -> evsim::Result<Sweep> {
    Sweep::from_toml_str("sweep.toml", text, Some(Path::new(ROOT)))
}

fn bolt(set: &[String]) -> Vehicle {
    let path = Path::new(ROOT).join("vehicles/chevrolet-bolt-ev-2020.toml");
    let text = std::fs::read_to_string(path).unwrap();
    Vehicle::from_toml_str("bolt", &text, set).unwrap()
}

fn consumption(s: &Sweep, row: &evsim::sweep::Row) -> f64 {
    let k = s
        .figures
        .names()
        .iter()
        .position(|n| *n == "consumption_wh_per_km")
        .unwrap();
    row.outcome.as_ref().unwrap()[k]
}

fn at(ambient_c: f64) -> Ambient {
    Ambient {
        ambient_c,
        soak_c: None,
    }
}

#[test]
fn each_case_is_the_thermal_run_at_its_ambient() {
    let s = sweep(
        "vehicle = \"vehicles/chevrolet-bolt-ev-2020.toml\"\ncycles = [\"udds\"]\n\
         [[parameter]]\nkey = \"ambient_c\"\nvalues = [-10.0, 0.0, 22.0]\n",
    )
    .unwrap();
    let rows = s.run_cases(0..s.total_cases());
    let udds = PreparedCycle::new(&evsim::cycle::resolve_cycle("udds").unwrap());
    let none = RunSpec::backward();
    let v = bolt(&[]);
    let mut last = f64::INFINITY;
    for (row, t) in rows.iter().zip([-10.0, 0.0, 22.0]) {
        let direct = run(&v, &udds, &none.at(Some(at(t)))).unwrap().summary;
        assert_eq!(consumption(&s, row), direct.consumption_wh_per_km, "{t}");
        assert!(consumption(&s, row) < last);
        last = consumption(&s, row);
    }
    // A fixed ambient beside a vehicle key.
    let s = sweep(
        "vehicle = \"vehicles/chevrolet-bolt-ev-2020.toml\"\ncycles = [\"udds\"]\nambient_c = -6.7\n\
         [[parameter]]\nkey = \"body.mass_kg\"\nvalues = [1700.0]\n",
    )
    .unwrap();
    let row = s.run_case(0);
    let v = bolt(&["body.mass_kg=1700.0".to_string()]);
    let direct = run(&v, &udds, &none.at(Some(at(-6.7)))).unwrap().summary;
    assert_eq!(consumption(&s, &row), direct.consumption_wh_per_km);
    // The command line's ambient is part of the design: shards at two ambients do not merge.
    let plain = sweep(
        "vehicle = \"vehicles/chevrolet-bolt-ev-2020.toml\"\ncycles = [\"udds\"]\n\
         [[parameter]]\nkey = \"body.mass_kg\"\nvalues = [1700.0]\n",
    )
    .unwrap();
    let id = plain.design_id();
    let cold = plain.with_ambient(-6.7).unwrap();
    assert_ne!(cold.design_id(), id);
    assert_eq!(
        consumption(&cold, &cold.run_case(0)),
        direct.consumption_wh_per_km
    );
}

#[test]
fn an_ambient_that_cannot_apply_is_refused_by_name() {
    let cases = [
        (
            "vehicle = \"vehicles/tesla-model-3-lr-awd-2022.toml\"\ncycles = [\"udds\"]\nambient_c = 0.0\n",
            "no [thermal] section",
        ),
        (
            "scenario = \"paper\"\n[[parameter]]\nkey = \"ambient_c\"\nvalues = [0.0]\n",
            "paper's model has no thermal part",
        ),
        (
            "vehicle = \"vehicles/chevrolet-bolt-ev-2020.toml\"\ncycles = [\"udds\"]\nambient_c = 0.0\n\
             [[parameter]]\nkey = \"ambient_c\"\nvalues = [0.0]\n",
            "give it once",
        ),
        (
            "vehicle = \"vehicles/chevrolet-bolt-ev-2020.toml\"\ncycles = [\"udds\"]\n\
             [[parameter]]\nkey = \"ambient_c\"\nvalues = [-10.0, 150.0]\n",
            "expected a temperature from -100 to 100",
        ),
    ];
    for (text, why) in cases {
        let e = sweep(text).unwrap_err().to_string();
        assert!(e.contains(why) && e.contains("ambient_c"), "{e}");
    }
}
