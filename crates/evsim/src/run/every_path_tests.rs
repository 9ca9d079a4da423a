//! Thermal and forward runs on every path: the fast paths (the widest lanes this CPU has, and
//! the build's own target) give each run as the powertrain's own step alone does, to the bit,
//! history included; and a cold pack, whose resistances a thermal run scales, still takes the
//! stretch along the trace.

use super::api::{run, Mode, Paths, Record, RunSpec};
use super::prepared::PreparedCycle;
use crate::cycle::builtin;
use crate::thermal::Ambient;
use crate::vehicle::Vehicle;

const BOLT_2020: &str = include_str!("../../../../vehicles/chevrolet-bolt-ev-2020.toml");
const MODEL3: &str = include_str!("../../../../vehicles/tesla-model-3-lr-awd-2022.toml");

fn vehicle(text: &str) -> Vehicle {
    Vehicle::from_toml_str("t", text, &[]).unwrap()
}

fn cycle(name: &str) -> PreparedCycle {
    PreparedCycle::new(&builtin(name).unwrap())
}

/// `spec`'s run of `v` on `c` on each path, compared through `Debug` (which tells −0.0 from
/// 0.0) with the paths' counts cleared; the one-at-a-time run returned.
fn same_on_every_path(v: &Vehicle, c: &PreparedCycle, spec: RunSpec, what: &str) -> String {
    let alone = run(v, c, &spec.on(Paths::OneAtATime)).map(|r| r.without_paths());
    let want = format!("{alone:?}");
    for paths in [Paths::Fast, Paths::Portable] {
        let got = run(v, c, &spec.on(paths)).map(|r| r.without_paths());
        assert!(format!("{got:?}") == want, "{what} on {paths:?} differs");
    }
    want
}

fn at(ambient_c: f64, soak_c: Option<f64>) -> Option<Ambient> {
    Some(Ambient { ambient_c, soak_c })
}

#[test]
fn thermal_runs_are_the_same_on_every_path() {
    let bolt = vehicle(BOLT_2020);
    for name in ["udds", "us06", "ftp75"] {
        let c = cycle(name);
        for ambient in [at(-7.0, None), at(35.0, None), at(-7.0, Some(22.0))] {
            let spec = RunSpec::backward().at(ambient).recording(Record::every(1));
            let what = format!("Bolt on {name} at {ambient:?}");
            let run = same_on_every_path(&bolt, &c, spec, &what);
            assert!(run.starts_with("Ok("), "{what}: {run}");
        }
    }
}

#[test]
fn forward_runs_are_the_same_on_every_path() {
    let cases = [
        ("Model 3", vehicle(MODEL3), None),
        ("Bolt cold", vehicle(BOLT_2020), at(-7.0, None)),
        ("Bolt hot", vehicle(BOLT_2020), at(35.0, None)),
    ];
    for (what, v, ambient) in &cases {
        for name in ["udds", "us06"] {
            let spec = RunSpec {
                mode: Mode::forward(0.1),
                ambient: *ambient,
                record: Record::every(7),
                paths: Paths::Fast,
            };
            let what = format!("{what} forward on {name}");
            let run = same_on_every_path(v, &cycle(name), spec, &what);
            assert!(run.starts_with("Ok("), "{what}: {run}");
        }
    }
}

/// At −7 °C the pack's resistances are the 22 °C ones times an Arrhenius factor well above 1
/// (`thermal.pack.activation_energy_j_per_mol`); a path that held only for the resistances as
/// written would take these steps one at a time or in the block's slower form.
#[test]
fn a_cold_pack_still_takes_the_stretch() {
    let bolt = vehicle(BOLT_2020);
    let factor = bolt.thermal.as_ref().unwrap().pack.resistance_factor(-7.0);
    assert!(factor > 1.5, "resistance factor at −7 °C {factor}");
    let c = cycle("udds");
    for paths in [Paths::Fast, Paths::Portable] {
        let spec = RunSpec::backward().at(at(-7.0, None)).on(paths);
        let p = run(&bolt, &c, &spec).unwrap().paths;
        assert_eq!(p.total(), c.steps.len());
        assert!(
            p.stretch as f64 > 0.9 * c.steps.len() as f64,
            "{paths:?}: {p:?}"
        );
    }
}
