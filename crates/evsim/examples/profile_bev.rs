//! Runs the Model 3 on UDDS many times, summary only: a target for `perf record` or
//! `valgrind --tool=callgrind` when profiling the backward-facing step loop.

use evsim::cycle::builtin;
use evsim::{run_backward, PreparedCycle, Vehicle, VehicleRunOptions};

const MODEL3: &str = include_str!("../../../vehicles/tesla-model-3-lr-awd-2022.toml");

fn main() {
    let runs: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(2000);
    let v = Vehicle::from_toml_str("model 3", MODEL3, &[]).unwrap();
    let cycle = PreparedCycle::new(&builtin("udds").unwrap());
    let mut total = 0.0;
    let started = std::time::Instant::now();
    for _ in 0..runs {
        total += run_backward(&v, &cycle, VehicleRunOptions { save_interval: 0 })
            .unwrap()
            .summary
            .consumption_wh_per_km;
    }
    let per_run = started.elapsed().as_secs_f64() / runs as f64;
    println!(
        "{runs} runs, {:.1} µs per run, mean {:.3} Wh/km",
        per_run * 1e6,
        total / runs as f64
    );
}
