//! How long the battery's recurrence alone takes per step, against the whole backward run: the
//! Model 3 pack under the terminal powers of its own UDDS run, one step at a time (`Pack::step`,
//! the functions a run's blocks call).
//!
//! `recurrence_floor RUNS BATCHES` prints the best batch's time per step of each. The
//! recurrence is latency-bound (each step's SOC waits on the last one's current), so its time
//! per step is a floor under the whole run's.

use evsim::cycle::builtin;
use evsim::{PreparedCycle, Record, RunSpec, Vehicle};
use std::hint::black_box;
use std::time::Instant;

const MODEL3: &str = include_str!("../../../vehicles/tesla-model-3-lr-awd-2022.toml");

fn best<F: FnMut() -> f64>(batches: usize, runs: usize, steps: usize, mut f: F) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..batches {
        let t = Instant::now();
        let mut sink = 0.0;
        for _ in 0..runs {
            sink += f();
        }
        black_box(sink);
        best = best.min(t.elapsed().as_secs_f64() / (runs * steps) as f64 * 1e9);
    }
    best
}

fn main() {
    let mut args = std::env::args().skip(1).map(|a| a.parse::<usize>().ok());
    let runs = args.next().flatten().unwrap_or(200);
    let batches = args.next().flatten().unwrap_or(20).max(1);
    let v = Vehicle::from_toml_str("model 3", MODEL3, &[]).unwrap();
    let cycle = PreparedCycle::new(&builtin("udds").unwrap());
    let history = evsim::run(&v, &cycle, &RunSpec::backward().recording(Record::every(1))).unwrap();
    // The history's first row is the start; each later row is a step's terminal power.
    let power: Vec<f64> = history.history.unwrap().column("battery_power_w").unwrap()[1..].to_vec();
    let n = power.len();
    let pack = v.battery().unwrap();
    let soc_initial = v.powertrain.soc_initial();
    let k = pack.constants(1.0);
    let steps = best(batches, runs, n, || {
        let mut s = pack.initial_state(soc_initial);
        for &p in &power {
            let c = pack.circuit(&mut s, &k);
            pack.step(&mut s, &k, &c, black_box(p));
        }
        s.soc
    });
    // Two cases' recurrences in one loop (the second under 90 % of the power): independent
    // chains, which the core overlaps. Per step of each case.
    let pair = best(batches, runs, 2 * n, || {
        let mut s = pack.initial_state(soc_initial);
        let mut t = pack.initial_state(soc_initial);
        for &p in &power {
            let c = pack.circuit(&mut s, &k);
            pack.step(&mut s, &k, &c, black_box(p));
            let d = pack.circuit(&mut t, &k);
            pack.step(&mut t, &k, &d, black_box(0.9 * p));
        }
        s.soc + t.soc
    });
    let whole = best(batches, runs.div_ceil(10), n, || {
        evsim::run(&v, &cycle, &RunSpec::backward())
            .unwrap()
            .summary
            .soc_final
    });
    println!(
        "ns per step, best of {batches} batches: recurrence {steps:.1}, \
         two cases in one loop {pair:.1} per case, whole run {whole:.1} \
         ({:.0} % of it the recurrence)",
        100.0 * steps / whole
    );
}
