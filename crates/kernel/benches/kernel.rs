//! Kernel speed: a controller-sized network (ns per step) and random networks of 10k and 100k
//! LIF neurons with 100 synapses each at ~30 Hz (neuron-updates per second).
//! Run: `cargo bench -p spinal-kernel --bench kernel`. 1M neurons: the `bench_random` example.
//!
//! Times are the benchmark thread's CPU time (Linux `/proc/thread-self/schedstat`, ns), not
//! wall time: on a shared machine wall time mostly measures the other processes. Where that
//! file is missing, wall time is used. The kernel updates that counter at scheduler ticks
//! (≤ 4 ms stale at either end of a sample), so samples are flat and long (≥ 100 ms), which
//! keeps that error to a few per cent per sample and unbiased over many.

// criterion_group! defines an undocumented public function.
#![allow(missing_docs)]

use criterion::measurement::{Measurement, ValueFormatter, WallTime};
use criterion::{
    criterion_group, criterion_main, BenchmarkId, Criterion, SamplingMode, Throughput,
};
use spinal_kernel::bench_networks::{
    controller_network, random_network, random_network_conductance,
};
use spinal_kernel::{InputId, Kernel, NetworkSpec};
use std::hint::black_box;
use std::time::Duration;

/// CPU time of the calling thread, ns.
struct CpuTime;

static WALL: WallTime = WallTime;

fn thread_cpu_ns() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    text.split_whitespace().next()?.parse().ok()
}

impl Measurement for CpuTime {
    type Intermediate = (Option<u64>, std::time::Instant);
    type Value = u64;
    fn start(&self) -> Self::Intermediate {
        (thread_cpu_ns(), std::time::Instant::now())
    }
    fn end(&self, i: Self::Intermediate) -> u64 {
        match (i.0, thread_cpu_ns()) {
            (Some(a), Some(b)) => b - a,
            _ => i.1.elapsed().as_nanos() as u64,
        }
    }
    fn add(&self, a: &u64, b: &u64) -> u64 {
        a + b
    }
    fn zero(&self) -> u64 {
        0
    }
    fn to_f64(&self, v: &u64) -> f64 {
        *v as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        WALL.formatter()
    }
}

fn warmed(spec: &NetworkSpec, seconds: f64) -> Kernel {
    let mut k = Kernel::new(spec).expect("benchmark spec is valid");
    let steps = (seconds / spec.dt).round() as u64;
    for _ in 0..steps {
        k.step().expect("benchmark network does not diverge");
    }
    k
}

fn controller(c: &mut Criterion<CpuTime>) {
    let spec = controller_network();
    let mut k = warmed(&spec, 1.0);
    let mut g = c.benchmark_group("controller_40");
    g.sampling_mode(SamplingMode::Flat);
    g.sample_size(40);
    g.measurement_time(Duration::from_secs(8));
    g.throughput(Throughput::Elements(1));
    g.bench_function("step", |b| {
        b.iter(|| {
            k.step().expect("no divergence");
            black_box(k.voltages()[0])
        })
    });
    // The closed loop's pattern: set every input, step, read every output.
    let mut t = 0u64;
    g.bench_function("set_inputs_step_read_outputs", |b| {
        b.iter(|| {
            t += 1;
            for i in 0..6 {
                k.set_input(InputId(i), ((t + i as u64) % 500) as f64);
            }
            k.step().expect("no divergence");
            let mut s = 0.0;
            for o in 0..12 {
                s += k.output(spinal_kernel::OutputId(o));
            }
            black_box(s)
        })
    });
    g.finish();
}

fn random(c: &mut Criterion<CpuTime>) {
    let mut g = c.benchmark_group("random_k100");
    g.sampling_mode(SamplingMode::Flat);
    g.sample_size(20);
    g.measurement_time(Duration::from_secs(8));
    for (name, n, make) in [
        (
            "current",
            10_000usize,
            random_network as fn(usize, usize, u64) -> NetworkSpec,
        ),
        ("conductance", 10_000, random_network_conductance),
        ("current", 100_000, random_network),
    ] {
        let spec = make(n, 100, 1);
        let mut k = warmed(&spec, 0.2);
        g.throughput(Throughput::Elements(n as u64));
        g.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
            b.iter(|| {
                k.step().expect("no divergence");
                black_box(k.spikes().len())
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().with_measurement(CpuTime);
    targets = controller, random
}
criterion_main!(benches);
