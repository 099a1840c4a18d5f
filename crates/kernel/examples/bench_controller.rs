//! Times `Kernel::step` on the 40-neuron controller network
//! (`spinal_kernel::bench_networks::controller_network`) and prints one JSON object.
//!
//! ```text
//! cargo run --release -p spinal-kernel --example bench_controller -- [STEPS] [REPEATS]
//! ```
//! After 1 s of simulated warm-up and one batch that hashes every potential (FNV-1a over the
//! bits; equal hashes from two builds mean bit-identical trajectories), runs REPEATS (default 21) batches of STEPS (default
//! 200 000) steps each and reports the median, minimum and maximum per step, in the thread's
//! CPU time (Linux `/proc/thread-self/schedstat`) and in wall time.

use spinal_kernel::bench_networks::controller_network;
use spinal_kernel::Kernel;
use std::hint::black_box;
use std::process::ExitCode;
use std::time::Instant;

/// CPU time of the calling thread (ns), from Linux's `/proc/thread-self/schedstat`.
fn thread_cpu_ns() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    text.split_whitespace().next()?.parse().ok()
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let parse = |i: usize, d: u64| args.get(i).map_or(Ok(d), |s| s.parse::<u64>());
    let (steps, repeats) = match (parse(0, 200_000), parse(1, 21)) {
        (Ok(s), Ok(r)) if s > 0 && r > 0 => (s, r),
        _ => {
            eprintln!("usage: bench_controller [STEPS] [REPEATS]");
            return ExitCode::from(2);
        }
    };
    let spec = controller_network();
    let mut k = Kernel::new(&spec).expect("the controller spec is valid");
    for _ in 0..10_000 {
        k.step().expect("the controller does not diverge");
    }
    let mut cpu = Vec::new();
    let mut wall = Vec::new();
    let mut spikes = 0u64;
    // FNV-1a over the bits of every potential after the warm-up and the first batch: equal
    // hashes mean bit-identical trajectories (for comparing two builds of the kernel).
    let mut hash = 0xcbf2_9ce4_8422_2325u64;
    for _ in 0..steps {
        k.step().expect("the controller does not diverge");
        for v in k.voltages() {
            hash = (hash ^ v.to_bits()).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    for _ in 0..repeats {
        let c0 = thread_cpu_ns();
        let t0 = Instant::now();
        for _ in 0..steps {
            k.step().expect("the controller does not diverge");
            spikes += black_box(k.spikes().len()) as u64;
        }
        let w = t0.elapsed().as_nanos() as f64 / steps as f64;
        wall.push(w);
        cpu.push(match (c0, thread_cpu_ns()) {
            (Some(a), Some(b)) => (b - a) as f64 / steps as f64,
            _ => w,
        });
    }
    let (cmin, cmax) = (
        cpu.iter().copied().fold(f64::INFINITY, f64::min),
        cpu.iter().copied().fold(0.0, f64::max),
    );
    let out = serde_json::json!({
        "network": "controller_40",
        "steps_per_batch": steps,
        "batches": repeats,
        "cpu_ns_per_step_median": median(&mut cpu),
        "cpu_ns_per_step_min": cmin,
        "cpu_ns_per_step_max": cmax,
        "wall_ns_per_step_median": median(&mut wall),
        "spikes": spikes,
        "trajectory_hash": format!("{hash:016x}"),
    });
    println!("{out}");
    ExitCode::SUCCESS
}
