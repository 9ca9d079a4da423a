//! The paper scenario at 1 ms (100,001 instants): summary only, and with the full history.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use evsim::{run_paper, RunOptions, Scenario};

fn paper(c: &mut Criterion) {
    let s = Scenario::paper().unwrap();
    let mut g = c.benchmark_group("paper_1ms");
    g.sample_size(50);
    g.bench_function("summary_only", |b| {
        b.iter(|| {
            run_paper(
                black_box(&s.model),
                RunOptions { save_interval: 0 },
                &s.origin,
            )
            .unwrap()
        })
    });
    g.bench_function("full_history", |b| {
        b.iter(|| {
            run_paper(
                black_box(&s.model),
                RunOptions { save_interval: 1 },
                &s.origin,
            )
            .unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, paper);
criterion_main!(benches);
