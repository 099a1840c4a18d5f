//! Import speed: a ~200 KB `.aproj` (AnimatLab's Stretch Reflex tutorial, 193 KB) from text
//! to printed `.snn` source. Target: ≤ 20 ms.

// criterion's macros generate undocumented public functions.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use spinal_animatlab::{import, read_model, ImportOptions};

fn load() -> (String, String) {
    let dir = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/animatlab-samples"
    );
    let name = "AnimatLabPublicSource_StretchReflex.aproj";
    match std::fs::read_to_string(format!("{dir}/{name}")) {
        Ok(t) => (name.to_string(), t),
        Err(_) => {
            println!("{dir}/{name} is not present; benchmarking the small fixture instead");
            let f = concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../tests/fixtures/animatlab/minimal.aproj"
            );
            (
                "minimal.aproj".to_string(),
                std::fs::read_to_string(f).unwrap_or_default(),
            )
        }
    }
}

fn bench(c: &mut Criterion) {
    let (name, text) = load();
    let opts = ImportOptions::default();
    c.bench_function(&format!("import {name} ({} bytes)", text.len()), |b| {
        b.iter(|| import(black_box(&name), black_box(&text), &opts).map(|i| i.text.len()))
    });
    c.bench_function(&format!("read_model {name}"), |b| {
        b.iter(|| read_model(black_box(&name), black_box(&text), &opts).map(|m| m.0.neurons.len()))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
