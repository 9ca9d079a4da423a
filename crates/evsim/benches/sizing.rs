//! Sizing time: `examples/size-city-ev.toml` (three continuous variables and one discrete,
//! 6,561 grid candidates, the energy-management stage and its second round; the target is
//! under 10 s on two cores), `examples/size-wltc-400km.toml` and the Pareto front of
//! `examples/size-pareto-range.toml`, each the whole search on every core.

use criterion::{criterion_group, criterion_main, Criterion};
use evsim::sizing::{size, Evaluator, SizingSpec};
use std::path::Path;

fn sizing(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut g = c.benchmark_group("size");
    g.sample_size(10);
    for name in ["size-city-ev", "size-wltc-400km", "size-pareto-range"] {
        let spec = SizingSpec::from_file(&dir.join(format!("{name}.toml"))).unwrap();
        let ev = Evaluator::new(&spec).unwrap();
        g.bench_function(name, |b| {
            b.iter(|| assert!(size(&ev).unwrap().best.is_some()))
        });
    }
    g.finish();
}

criterion_group!(benches, sizing);
criterion_main!(benches);
