//! Runs Model 3s of 50 masses (1,500 to 2,480 kg) on UDDS, summary only, alone or side by
//! side (eight lanes with AVX-512, four with AVX2; valgrind runs the four): a target for
//! `valgrind --tool=callgrind` and for timing the sweep's lanes against the single run.
//!
//! `profile_lanes RUNS [BATCHES [MODE]]`: MODE 0 runs each alone (`run_backward`), 1 side by
//! side (`run_backward_lanes`, the default), 2 checks that both give the same summaries. Prints
//! the median and the best batch's time per run.

use evsim::cycle::builtin;
use evsim::sim::run_backward_lanes;
use evsim::{run_backward, PreparedCycle, Vehicle, VehicleRunOptions};

const MODEL3: &str = include_str!("../../../vehicles/tesla-model-3-lr-awd-2022.toml");

fn main() {
    let mut args = std::env::args().skip(1).map(|a| a.parse::<usize>().ok());
    let runs = args.next().flatten().unwrap_or(200);
    let batches = args.next().flatten().unwrap_or(1).max(1);
    let mode = args.next().flatten().unwrap_or(1);
    let vehicles: Vec<Vehicle> = (0..runs)
        .map(|i| {
            let mass = format!("body.mass_kg={}", 1500.0 + (i % 50) as f64 * 20.0);
            Vehicle::from_toml_str("model 3", MODEL3, &[mass]).unwrap()
        })
        .collect();
    let refs: Vec<&Vehicle> = vehicles.iter().collect();
    let cycle = PreparedCycle::new(&builtin("udds").unwrap());
    let alone = |v: &Vehicle| {
        run_backward(v, &cycle, VehicleRunOptions { save_interval: 0 })
            .unwrap()
            .summary
    };
    if mode == 2 {
        for (v, side_by_side) in vehicles.iter().zip(run_backward_lanes(&refs, &cycle)) {
            let (a, b) = (alone(v), side_by_side.unwrap().summary);
            assert_eq!(format!("{a:?}"), format!("{b:?}"));
        }
        println!("{runs} runs: the same summaries alone and side by side");
        return;
    }
    let mut per_run = Vec::with_capacity(batches);
    let mut total = 0.0;
    for _ in 0..batches {
        let started = std::time::Instant::now();
        if mode == 1 {
            for r in run_backward_lanes(&refs, &cycle) {
                total += r.unwrap().summary.consumption_wh_per_km;
            }
        } else {
            for v in &vehicles {
                total += alone(v).consumption_wh_per_km;
            }
        }
        per_run.push(started.elapsed().as_secs_f64() / runs as f64 * 1e6);
    }
    per_run.sort_by(f64::total_cmp);
    println!(
        "{runs} runs × {batches}: median {:.1} µs, best {:.1} µs per run, mean {:.3} Wh/km",
        per_run[batches / 2],
        per_run[0],
        total / (runs * batches) as f64
    );
}
