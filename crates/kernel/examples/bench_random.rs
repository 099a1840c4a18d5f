//! Runs the benchmark random network (`spinal_kernel::bench_networks::random_network`) and
//! prints wall time, spike count and neuron-updates per second as one JSON object.
//!
//! ```text
//! cargo run --release -p spinal-kernel --example bench_random -- N K T SEED \
//!     [--conductance] [--spikes FILE.csv] [--spec FILE.json]
//! ```
//! N neurons, in-degree K, T simulated seconds. `neuron_updates_per_s` and `ns_per_step` use
//! the thread's CPU time (`cpu_s`) where Linux provides it, else wall time. `--spikes` writes `time_s,neuron` rows;
//! `--spec` writes the exact network (every source, delay and initial potential) as JSON for
//! running the same network elsewhere. Exit code 2 on bad arguments.

use spinal_kernel::bench_networks::{random_network, random_network_conductance};
use spinal_kernel::Kernel;
use std::io::Write;
use std::process::ExitCode;
use std::time::Instant;

struct Args {
    n: usize,
    k: usize,
    t: f64,
    seed: u64,
    conductance: bool,
    spikes: Option<String>,
    spec: Option<String>,
}

fn parse() -> Result<Args, String> {
    let mut pos = Vec::new();
    let mut a = Args {
        n: 0,
        k: 0,
        t: 0.0,
        seed: 0,
        conductance: false,
        spikes: None,
        spec: None,
    };
    let mut it = std::env::args().skip(1);
    while let Some(x) = it.next() {
        match x.as_str() {
            "--conductance" => a.conductance = true,
            "--spikes" => a.spikes = Some(it.next().ok_or("--spikes needs a file")?),
            "--spec" => a.spec = Some(it.next().ok_or("--spec needs a file")?),
            _ if x.starts_with("--") => return Err(format!("unknown option {x}")),
            _ => pos.push(x),
        }
    }
    if pos.len() != 4 {
        return Err(
            "usage: bench_random N K T SEED [--conductance] [--spikes FILE] [--spec FILE]".into(),
        );
    }
    a.n = pos[0].parse().map_err(|e| format!("N: {e}"))?;
    a.k = pos[1].parse().map_err(|e| format!("K: {e}"))?;
    a.t = pos[2].parse().map_err(|e| format!("T: {e}"))?;
    a.seed = pos[3].parse().map_err(|e| format!("SEED: {e}"))?;
    if a.n < 2 || a.k >= a.n || !(a.t > 0.0 && a.t.is_finite()) {
        return Err("need N ≥ 2, K < N, T > 0".into());
    }
    Ok(a)
}

/// CPU time of the calling thread (ns), from Linux's `/proc/thread-self/schedstat`.
fn thread_cpu_ns() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    text.split_whitespace().next()?.parse().ok()
}

fn main() -> ExitCode {
    let a = match parse() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("bench_random: {e}");
            return ExitCode::from(2);
        }
    };
    let t0 = Instant::now();
    let spec = if a.conductance {
        random_network_conductance(a.n, a.k, a.seed)
    } else {
        random_network(a.n, a.k, a.seed)
    };
    if let Some(path) = &a.spec {
        let text = serde_json::to_string(&spec).expect("a spec always serialises");
        if let Err(e) = std::fs::write(path, text) {
            eprintln!("bench_random: cannot write {path}: {e}");
            return ExitCode::from(2);
        }
    }
    let mut k = match Kernel::new(&spec) {
        Ok(k) => k,
        Err(e) => {
            eprintln!("bench_random: {e}");
            return ExitCode::from(1);
        }
    };
    let dt = spec.dt;
    drop(spec);
    let build_s = t0.elapsed().as_secs_f64();
    let steps = (a.t / dt).round() as u64;
    let mut spike_log: Vec<(u64, u32)> = Vec::new();
    let mut spikes = 0u64;
    let t1 = Instant::now();
    let cpu0 = thread_cpu_ns();
    for _ in 0..steps {
        if let Err(e) = k.step() {
            eprintln!("bench_random: {e}");
            return ExitCode::from(1);
        }
        spikes += k.spikes().len() as u64;
        if a.spikes.is_some() {
            let s = k.steps();
            spike_log.extend(k.spikes().iter().map(|id| (s, id.0)));
        }
    }
    let wall_s = t1.elapsed().as_secs_f64();
    // CPU time of this thread: on a shared machine wall time also counts other processes.
    let cpu_s = match (cpu0, thread_cpu_ns()) {
        (Some(a), Some(b)) => Some((b - a) as f64 * 1e-9),
        _ => None,
    };
    let busy_s = cpu_s.unwrap_or(wall_s);
    let mem = k.memory();
    if let Some(path) = &a.spikes {
        let write = || -> std::io::Result<()> {
            let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
            writeln!(f, "time_s,neuron")?;
            for (s, i) in &spike_log {
                writeln!(f, "{},{}", *s as f64 * dt, i)?;
            }
            f.flush()
        };
        if let Err(e) = write() {
            eprintln!("bench_random: cannot write {path}: {e}");
            return ExitCode::from(2);
        }
    }
    let out = serde_json::json!({
        "simulator": "spinal-kernel",
        "synapses_kind": if a.conductance { "conductance" } else { "current" },
        "n": a.n, "k": a.k, "t_s": a.t, "seed": a.seed, "dt_s": dt,
        "build_s": build_s, "wall_s": wall_s, "steps": steps,
        "spikes": spikes, "rate_hz": spikes as f64 / a.n as f64 / a.t,
        "cpu_s": cpu_s,
        "neuron_updates_per_s": a.n as f64 * steps as f64 / busy_s,
        "ns_per_step": busy_s / steps as f64 * 1e9,
        "synapses": mem.synapses,
        "synapse_table_bytes": mem.synapse_table_bytes,
        "bytes_per_synapse": mem.synapse_table_bytes as f64 / mem.synapses.max(1) as f64,
        "ring_bytes": mem.ring_bytes, "neuron_bytes": mem.neuron_bytes,
        "total_bytes_per_synapse": (mem.synapse_table_bytes + mem.ring_bytes + mem.neuron_bytes) as f64
            / mem.synapses.max(1) as f64,
    });
    println!("{out}");
    ExitCode::SUCCESS
}
