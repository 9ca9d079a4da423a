//! Which paths the standard cases' steps take (`PathCounts`): a fast path that stops taking
//! the steps it took when these figures were written down (a new parameter it does not
//! handle, a test that no longer holds) fails here instead of only slowing the run.
//!
//! The figures are those of the build the fast paths were written for. The block's choice of
//! steps does not hang on the lanes it runs in, so every CPU holds the build's own target
//! (`Paths::Portable`) to them, and a CPU with AVX2 or AVX-512 its widest lanes too.

use super::api::Paths;
use super::backward::run_backward_on;
use super::follow_tests::two_rc_pairs;
use super::paths::{Choice, Kernel, PathCounts};
use super::prepared::PreparedCycle;
use crate::cycle::builtin;
use crate::sweep::Sweep;
use crate::vehicle::Vehicle;

const MODEL3: &str = include_str!("../../../../vehicles/tesla-model-3-lr-awd-2022.toml");
const BOLT: &str = include_str!("../../../../vehicles/chevrolet-bolt-ev-2017.toml");
const BOLT_2020: &str = include_str!("../../../../vehicles/chevrolet-bolt-ev-2020.toml");

/// The counts of `text` with `set` on `cycle` on `paths`, summary only.
fn counts(text: &str, set: &[&str], cycle: &str, paths: Choice) -> PathCounts {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    let v = Vehicle::from_toml_str("t", text, &set).unwrap();
    let c = PreparedCycle::new(&builtin(cycle).unwrap());
    let paths = run_backward_on(&v, &c, 0, paths).unwrap().paths;
    assert_eq!(
        paths.total(),
        c.steps.len(),
        "{cycle}: every step counted once"
    );
    paths
}

/// An OCV on an evenly spaced axis (the Model 3's is not).
const EVEN_OCV: [&str; 2] = [
    "battery.ocv_soc=[0.0, 0.25, 0.5, 0.75, 1.0]",
    "battery.ocv_v=[3.0, 3.5, 3.7, 3.9, 4.2]",
];

/// A case: what it is, its vehicle file and overrides, its cycle and its `(step, stretch,
/// block)`.
type Case<'a> = (&'a str, &'a str, &'a [&'a str], &'a str, [usize; 3]);

/// `(step, stretch, block)` of each standard single run, as written down for the fast paths:
/// along the trace every step goes in blocks, all but a few with the battery's recurrence in
/// registers (the rest: where the carry starts again after a breakpoint of the OCV or a new
/// window), except on an even OCV axis, which the stretch does not take; where the charge limit
/// binds, its steps go one at a time.
#[test]
fn the_standard_runs_take_the_fast_paths_they_took() {
    let mut on = vec![("the build's target", Paths::Portable.choice())];
    if Kernel::detect() != Kernel::Portable {
        on.push(("this CPU's widest lanes", Choice::detect()));
    }
    let two = two_rc_pairs(MODEL3);
    let cases: [Case<'_>; 10] = [
        ("Model 3", MODEL3, &[], "udds", [0, 1366, 3]),
        ("Model 3", MODEL3, &[], "hwfet", [0, 759, 6]),
        ("Model 3", MODEL3, &[], "us06", [0, 584, 16]),
        ("Bolt", BOLT, &[], "udds", [0, 1365, 4]),
        ("Bolt", BOLT, &[], "hwfet", [0, 758, 7]),
        ("Bolt", BOLT, &[], "us06", [0, 584, 16]),
        ("no RC pair", BOLT_2020, &[], "udds", [0, 1325, 44]),
        ("two RC pairs", &two, &[], "udds", [0, 1366, 3]),
        ("even OCV axis", MODEL3, &EVEN_OCV, "udds", [0, 0, 1369]),
        (
            "10 kW charge limit",
            MODEL3,
            &["battery.max_charge_power_kw=10"],
            "udds",
            [113, 1252, 4],
        ),
    ];
    let mut wrong = Vec::new();
    for (what, text, set, cycle, want) in cases {
        for (lanes, paths) in &on {
            let p = counts(text, set, cycle, *paths);
            let got = [p.step, p.stretch, p.block];
            if got != want {
                wrong.push(format!(
                    "{what} on {cycle} in {lanes}: {got:?}, written down {want:?}"
                ));
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// Every 100th case of `examples/sweep-10k.toml` (the Model 3 over mass and drag on UDDS):
/// each follows the trace in blocks, none of its steps one at a time.
#[test]
fn the_10k_sweep_takes_the_blocks() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let text = std::fs::read_to_string(dir.join("sweep-10k.toml")).unwrap();
    let sweep = Sweep::from_toml_str("sweep-10k.toml", &text, Some(&dir)).unwrap();
    let cycle = PreparedCycle::new(&builtin("udds").unwrap());
    let mut all = PathCounts::default();
    for i in (0..sweep.total_cases()).step_by(100) {
        let v = sweep.vehicle(&sweep.case(i)).unwrap();
        let p = run_backward_on(&v, &cycle, 0, Choice::detect())
            .unwrap()
            .paths;
        all.step += p.step;
        all.stretch += p.stretch;
        all.block += p.block;
    }
    assert_eq!(all.total(), 100 * cycle.steps.len());
    assert_eq!(all.step, 0, "{all:?}");
}
