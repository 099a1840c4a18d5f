//! Parser throughput: the biped network, and a generated file of about 1 MB.

// The criterion macros generate undocumented items.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use spinal_syntax::source::FileId;
use spinal_syntax::{parse, print};
use std::hint::black_box;

const BIPED: &str = include_str!("../../../networks/biped.snn");

/// A large flat network: `n` neurons in a chain with parameter overrides.
fn generated(n: usize) -> String {
    let mut s = String::from(
        "network big\nparams p : lif { C = 10 nF  g_leak = 1 uS  E_rest = -60 mV  V_th = -50 mV }\n\
         synapse e : spiking { E_syn = 0 mV  g_max = 0.5 uS  tau = 5 ms }\n",
    );
    for i in 0..n {
        s.push_str(&format!(
            "// neuron {i}\nneuron n{i} : p {{ I = {}.5 nA  V_init = -55 mV }}\n",
            i % 20
        ));
        if i > 0 {
            s.push_str(&format!(
                "n{} -> n{i} : e {{ g_max = tune(0.5 uS, 0.1 uS .. 2 uS) }}\n",
                i - 1
            ));
        }
    }
    s
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("parse");
    g.throughput(Throughput::Bytes(BIPED.len() as u64));
    g.bench_function("biped", |b| {
        b.iter(|| parse(FileId(0), black_box(BIPED)).map(|a| a.items.len()))
    });
    let big = generated(10_000);
    g.throughput(Throughput::Bytes(big.len() as u64));
    g.sample_size(10);
    g.bench_function("generated_10k_neurons", |b| {
        b.iter(|| parse(FileId(0), black_box(&big)).map(|a| a.items.len()))
    });
    g.finish();
    let ast = parse(FileId(0), BIPED).ok();
    c.bench_function("print/biped", |b| {
        b.iter(|| ast.as_ref().map(|a| print(black_box(a)).len()))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
