//! parse + lower + check + compile, for the biped network and for generated networks of
//! 1k, 10k and 100k neurons with 100 synapses each (see `gen/`). The goal: 100k neurons
//! and 10M synapses within 10 s, and cost linear in size.

// criterion_group! generates an undocumented function.
#![allow(missing_docs)]

mod gen;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use spinal_syntax::source::SourceMap;
use std::path::Path;
use std::time::Duration;

fn pipeline(name: &str, text: &str, path: &Path) -> usize {
    let mut sources = SourceMap::new();
    let (program, _) = spinal_syntax::load_source(name, text.to_string(), path, &mut sources);
    let program = program.expect("generated text parses");
    let (net, _) = spinal_net::lower(&program, &sources);
    let checked = spinal_net::check(net.expect("lowers")).expect("checks");
    spinal_net::compile(&checked).spec.spiking.len()
}

fn bench(c: &mut Criterion) {
    let biped = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../networks/biped.snn"
    ));
    if let Ok(text) = std::fs::read_to_string(biped) {
        c.bench_function("pipeline/biped.snn", |b| {
            b.iter(|| pipeline("biped.snn", &text, biped))
        });
    } else {
        println!("networks/biped.snn not found; skipping its benchmark");
    }
    let mut g = c.benchmark_group("pipeline/modular");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(20));
    for n in [1_000usize, 10_000, 100_000] {
        let text = gen::modular(n, 100);
        g.bench_with_input(BenchmarkId::from_parameter(n), &text, |b, t| {
            b.iter(|| pipeline("generated.snn", t, Path::new("generated.snn")));
        });
    }
    g.finish();
    let mut g = c.benchmark_group("pipeline/explicit");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(10));
    for n in [1_000usize, 5_000] {
        let text = gen::explicit(n, 100);
        g.bench_with_input(BenchmarkId::from_parameter(n), &text, |b, t| {
            b.iter(|| pipeline("generated.snn", t, Path::new("generated.snn")));
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
