//! Runs the Model 3 on UDDS many times, summary only: a target for `perf record` or
//! `valgrind --tool=callgrind` when profiling the backward-facing step loop.
//!
//! `profile_bev RUNS [BATCHES [SAVE [CYCLE [KEY=VALUE...]]]]` times `BATCHES` batches of `RUNS`
//! runs (recording every `SAVE`-th step; 0, the default, records nothing) on `CYCLE` (UDDS by
//! default), with the vehicle file's keys overridden as `evsim run --set` takes them, and prints
//! the median and the best batch's time per run. On a shared machine the best batch is the
//! steadiest figure for comparing two builds (other tenants only ever add time).

use evsim::cycle::builtin;
use evsim::{run, PreparedCycle, RunSpec, Vehicle};

const MODEL3: &str = include_str!("../../../vehicles/tesla-model-3-lr-awd-2022.toml");

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let number = |k: usize| args.get(k).and_then(|a| a.parse::<usize>().ok());
    let runs = number(0).unwrap_or(2000);
    let batches = number(1).unwrap_or(1).max(1);
    let save_interval = number(2).unwrap_or(0);
    let cycle = args.get(3).map_or("udds", String::as_str);
    let set = args.get(4..).unwrap_or_default();
    let v = Vehicle::from_toml_str("model 3", MODEL3, set).unwrap();
    let cycle = PreparedCycle::new(&builtin(cycle).unwrap());
    let mut total = 0.0;
    let mut per_run = Vec::with_capacity(batches);
    for _ in 0..batches {
        let started = std::time::Instant::now();
        for _ in 0..runs {
            total += run(
                &v,
                &cycle,
                &RunSpec::backward().recording(evsim::Record::every(save_interval)),
            )
            .unwrap()
            .summary
            .consumption_wh_per_km;
        }
        per_run.push(started.elapsed().as_secs_f64() / runs as f64 * 1e6);
    }
    per_run.sort_by(f64::total_cmp);
    let limits = run(
        &v,
        &cycle,
        &RunSpec::backward().recording(evsim::Record::every(save_interval)),
    )
    .unwrap()
    .summary
    .limited_steps;
    println!(
        "{runs} runs × {batches}: median {:.1} µs, best {:.1} µs per run, mean {:.3} Wh/km, \
         limited steps {limits:?}",
        per_run[batches / 2],
        per_run[0],
        total / (runs * batches) as f64
    );
}
