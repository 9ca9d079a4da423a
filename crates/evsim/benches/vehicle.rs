//! A map-motor BEV (the Model 3 file) backward-facing on UDDS and HWFET: summary only and with
//! the full history. The cycle is prepared once, outside the timing, as a batch would share it.
//!
//! The 2020 Bolt on UDDS isothermal and at −6.7 °C with its [thermal] model (60 s thermal steps,
//! the default, 10 s and 1 s), summary only.
//!
//! Then the same car where its limits bind often, summary only: on UDDS with a 10 kW charge
//! limit (112 braking steps at it, the trace still followed), and on US06 with a 40 kW motor
//! (90 steps at its envelope, the car behind the trace after them).
//!
//! A conventional car (the 2022 Camry LE 2.5 8AT) on UDDS, HWFET and the FTP-75, summary only.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use evsim::cycle::builtin;
use evsim::{PreparedCycle, Record, RunSpec, Vehicle};

const MODEL3: &str = include_str!("../../../vehicles/tesla-model-3-lr-awd-2022.toml");
const BOLT: &str = include_str!("../../../vehicles/chevrolet-bolt-ev-2020.toml");
const CAMRY: &str = include_str!("../../../vehicles/toyota-camry-le-2.5-8at-2022.toml");

/// Times `v`'s run on `cycle`, recording every `save`-th step (0: none).
fn run(b: &mut criterion::Bencher<'_>, v: &Vehicle, cycle: &PreparedCycle, save: usize) {
    let options = RunSpec::backward().recording(Record::every(save));
    b.iter(|| evsim::run(black_box(v), black_box(cycle), &options).unwrap())
}

fn vehicle(c: &mut Criterion) {
    let v = Vehicle::from_toml_str("model 3", MODEL3, &[]).unwrap();
    let mut g = c.benchmark_group("bev");
    for name in ["udds", "hwfet"] {
        let cycle = PreparedCycle::new(&builtin(name).unwrap());
        for (label, save) in [("summary_only", 0), ("full_history", 1)] {
            g.bench_function(format!("{name}/{label}"), |b| run(b, &v, &cycle, save));
        }
    }
    g.finish();
    let mut g = c.benchmark_group("bev_thermal");
    let cycle = PreparedCycle::new(&builtin("udds").unwrap());
    let none = RunSpec::backward();
    let cold = evsim::thermal::Ambient {
        ambient_c: -6.7,
        soak_c: None,
    };
    for (name, set) in [
        ("udds/isothermal", None),
        ("udds/cold_60s", Some("60.0")),
        ("udds/cold_10s", Some("10.0")),
        ("udds/cold_1s", Some("1.0")),
    ] {
        let set: Vec<String> = set.iter().map(|s| format!("thermal.step_s={s}")).collect();
        let v = Vehicle::from_toml_str("bolt", BOLT, &set).unwrap();
        let thermal = name != "udds/isothermal";
        g.bench_function(name, |b| {
            b.iter(|| {
                if thermal {
                    evsim::run(black_box(&v), black_box(&cycle), &none.at(Some(cold))).unwrap()
                } else {
                    evsim::run(black_box(&v), black_box(&cycle), &none).unwrap()
                }
            })
        });
    }
    g.finish();
    let mut g = c.benchmark_group("bev_limited");
    for (name, set, cycle) in [
        (
            "udds/charge_10kw",
            &["battery.max_charge_power_kw=10"][..],
            "udds",
        ),
        (
            "us06/motor_40kw",
            &["motor.peak_power_kw=40", "motor.regen_peak_power_kw=20"][..],
            "us06",
        ),
    ] {
        let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        let v = Vehicle::from_toml_str("model 3", MODEL3, &set).unwrap();
        let cycle = PreparedCycle::new(&builtin(cycle).unwrap());
        g.bench_function(name, |b| run(b, &v, &cycle, 0));
    }
    g.finish();
    let v = Vehicle::from_toml_str("camry", CAMRY, &[]).unwrap();
    let mut g = c.benchmark_group("conventional");
    for name in ["udds", "hwfet", "ftp75"] {
        let cycle = PreparedCycle::new(&builtin(name).unwrap());
        g.bench_function(format!("{name}/summary_only"), |b| run(b, &v, &cycle, 0));
    }
    g.finish();
}

criterion_group!(benches, vehicle);
criterion_main!(benches);
