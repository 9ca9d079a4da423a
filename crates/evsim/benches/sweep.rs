//! Sweep throughput: the first 1,000 cases of `examples/sweep-10k.toml` (UDDS, the Model 3 over
//! mass and drag), summary only, on one thread and on every core. Criterion reports cases per
//! second (`thrpt`); the target is 40,000 on two cores.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use evsim::sweep::Sweep;
use std::path::Path;

const CASES: usize = 1_000;

fn sweep(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let text = std::fs::read_to_string(dir.join("sweep-10k.toml")).unwrap();
    let sweep = Sweep::from_toml_str("sweep-10k.toml", &text, Some(&dir)).unwrap();
    let mut g = c.benchmark_group("sweep_udds");
    g.throughput(Throughput::Elements(CASES as u64));
    g.sample_size(20);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    for threads in [1, cores] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        g.bench_function(format!("{threads}_threads"), |b| {
            b.iter(|| {
                let mut rows = 0;
                pool.install(|| {
                    sweep
                        .run_range(0..CASES, 4096, |r| {
                            rows += r.len();
                            Ok(())
                        })
                        .unwrap()
                });
                assert_eq!(rows, CASES);
            })
        });
    }
    g.finish();
}

criterion_group!(benches, sweep);
criterion_main!(benches);
