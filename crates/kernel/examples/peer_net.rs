//! The spinal side of the peer comparison (`benches/peers/compare.py`).
//!
//! ```text
//! peer_net export N K SEED DIR [--conductance]
//!     writes the network of `bench_networks::random_network[_conductance](N, K, SEED)` to DIR
//!     for the peer simulators: net.json (neuron and class parameters, synapse count) and raw
//!     little-endian columns v_init.f64, pre.u32, post.u32, class.u8, weight.f64, delay.u16
//!     (delays in steps of dt), one row per spiking synapse in spec order.
//! peer_net bench N K SEED --steps S [--reps R] [--conductance] [--io NIN NOUT]
//! peer_net bench controller --steps S [--reps R] [--io NIN NOUT]
//!     builds the same network (or the 40-neuron controller network), runs S steps R times
//!     (reset in between) and prints one JSON object: build time, the run times, spikes, the
//!     median µs per step and neuron-updates per second. `--io NIN NOUT`: each step first sets
//!     NIN inputs (linear, added to neurons 0..NIN; the controller network's own inputs) and
//!     afterwards reads NOUT potentials, as a closed-loop controller does.
//! ```
//!
//! Only the stepping loop is timed; building the kernel (CSR, rings) is reported apart. Both
//! wall time and the thread's CPU time (from /proc/thread-self/schedstat, Linux) are reported:
//! on a machine with more runnable processes than cores the wall time mostly measures the
//! scheduler, the CPU time the work.

use std::io::Write;
use std::process::ExitCode;
use std::time::Instant;

use spinal_kernel::bench_networks::{
    controller_network, random_network, random_network_conductance,
};
use spinal_kernel::{
    InputId, InputSpec, Kernel, NetworkSpec, NeuronId, OutputId, OutputSpec, SynKind, Transfer,
};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let r = match args.first().map(String::as_str) {
        Some("export") => export(&args[1..]),
        Some("bench") => bench(&args[1..]),
        _ => Err(USAGE.to_string()),
    };
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("peer_net: {e}");
            ExitCode::FAILURE
        }
    }
}

const USAGE: &str = "usage: peer_net export N K SEED DIR [--conductance] | \
peer_net bench (N K SEED | controller) --steps S [--reps R] [--conductance] [--io NIN NOUT]";

fn num<T: std::str::FromStr>(s: Option<&String>, what: &str) -> Result<T, String> {
    let s = s.ok_or_else(|| format!("missing {what}; {USAGE}"))?;
    s.parse()
        .map_err(|_| format!("{what}: '{s}' is not a valid number"))
}

/// The value after flag `name`, parsed.
fn flag<T: std::str::FromStr>(args: &[String], name: &str) -> Result<Option<T>, String> {
    match args.iter().position(|a| a == name) {
        None => Ok(None),
        Some(i) => num(args.get(i + 1), name).map(Some),
    }
}

fn network(args: &[String]) -> Result<NetworkSpec, String> {
    let n: usize = num(args.first(), "N")?;
    let k: usize = num(args.get(1), "K")?;
    let seed: u64 = num(args.get(2), "SEED")?;
    if n < 2 || k == 0 {
        return Err("N must be at least 2 and K at least 1".into());
    }
    Ok(if args.iter().any(|a| a == "--conductance") {
        random_network_conductance(n, k, seed)
    } else {
        random_network(n, k, seed)
    })
}

fn export(args: &[String]) -> Result<(), String> {
    let spec = network(args)?;
    let dir = std::path::PathBuf::from(args.get(3).ok_or_else(|| format!("missing DIR; {USAGE}"))?);
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let n0 = &spec.neurons[0];
    // The generator gives every neuron the same parameters except v_init; say so if not.
    if spec.neurons.iter().any(|x| {
        (
            x.c, x.g_leak, x.e_rest, x.v_reset, x.v_th, x.t_ref, x.i_tonic,
        ) != (
            n0.c, n0.g_leak, n0.e_rest, n0.v_reset, n0.v_th, n0.t_ref, n0.i_tonic,
        )
    }) {
        return Err("the network's neurons differ in more than v_init".into());
    }
    let classes: Vec<serde_json::Value> = spec
        .classes
        .iter()
        .map(|c| match c.kind {
            SynKind::Conductance { e_syn } => {
                serde_json::json!({"kind": "conductance", "e_syn": e_syn, "tau": c.tau})
            }
            SynKind::Current => serde_json::json!({"kind": "current", "tau": c.tau}),
        })
        .collect();
    let header = serde_json::json!({
        "n": spec.neurons.len(),
        "synapses": spec.spiking.len(),
        "dt": spec.dt,
        "neuron": {
            "c": n0.c, "g_leak": n0.g_leak, "e_rest": n0.e_rest, "v_reset": n0.v_reset,
            "v_th": n0.v_th, "t_ref": n0.t_ref, "i_tonic": n0.i_tonic,
        },
        "classes": classes,
    });
    let write = |name: &str, bytes: &[u8]| -> Result<(), String> {
        let p = dir.join(name);
        std::fs::File::create(&p)
            .and_then(|mut f| f.write_all(bytes))
            .map_err(|e| format!("{}: {e}", p.display()))
    };
    write("net.json", header.to_string().as_bytes())?;
    let col = |f: &dyn Fn(&mut Vec<u8>, usize)| {
        let mut b = Vec::new();
        for i in 0..spec.spiking.len() {
            f(&mut b, i);
        }
        b
    };
    let mut vi = Vec::new();
    for x in &spec.neurons {
        vi.extend_from_slice(&x.v_init.to_le_bytes());
    }
    write("v_init.f64", &vi)?;
    let s = &spec.spiking;
    write(
        "pre.u32",
        &col(&|b, i| b.extend_from_slice(&s[i].pre.0.to_le_bytes())),
    )?;
    write(
        "post.u32",
        &col(&|b, i| b.extend_from_slice(&s[i].post.0.to_le_bytes())),
    )?;
    write("class.u8", &col(&|b, i| b.push(s[i].class.0 as u8)))?;
    write(
        "weight.f64",
        &col(&|b, i| b.extend_from_slice(&s[i].g_max.to_le_bytes())),
    )?;
    write(
        "delay.u16",
        &col(&|b, i| b.extend_from_slice(&(s[i].delay_steps as u16).to_le_bytes())),
    )?;
    Ok(())
}

/// CPU time (s) this thread has run, or `None` where /proc/thread-self/schedstat is missing.
fn thread_cpu_s() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: u64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns as f64 * 1e-9)
}

fn median(xs: &[f64]) -> f64 {
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}

fn bench(args: &[String]) -> Result<(), String> {
    let controller = args.first().map(String::as_str) == Some("controller");
    let mut spec = if controller {
        controller_network()
    } else {
        network(args)?
    };
    let steps: u64 = flag(args, "--steps")?.ok_or_else(|| format!("missing --steps; {USAGE}"))?;
    let reps: usize = flag(args, "--reps")?.unwrap_or(3).max(1);
    let io = match args.iter().position(|a| a == "--io") {
        None => None,
        Some(i) => Some((
            num::<usize>(args.get(i + 1), "--io NIN")?,
            num::<usize>(args.get(i + 2), "--io NOUT")?,
        )),
    };
    let n = spec.neurons.len();
    if let Some((nin, nout)) = io {
        if !controller {
            if nin > n || nout > n {
                return Err(format!("--io {nin} {nout}: the network has {n} neurons"));
            }
            for i in 0..nin {
                spec.inputs.push(InputSpec {
                    neuron: NeuronId(i as u32),
                    source: spinal_kernel::InputSource::Caller,
                    transfer: Transfer::Linear {
                        gain: 1e-12,
                        offset: 0.0,
                    },
                });
            }
            for i in 0..nout {
                spec.outputs.push(OutputSpec {
                    neuron: NeuronId((n - 1 - i) as u32),
                });
            }
        }
    }
    let (nin, nout) = (spec.inputs.len(), spec.outputs.len());
    let t0 = Instant::now();
    let mut kernel = Kernel::new(&spec).map_err(|e| format!("invalid spec: {e}"))?;
    let build_s = t0.elapsed().as_secs_f64();
    let mem = kernel.memory();
    let (syn_bytes, syn_count) = (mem.synapse_table_bytes + mem.ring_bytes, mem.synapses);
    let mut run_s = Vec::with_capacity(reps);
    let mut cpu_s = Vec::with_capacity(reps);
    let mut spikes = 0u64;
    let mut sink = 0.0f64;
    for rep in 0..reps {
        kernel.reset();
        let mut count = 0u64;
        let c0 = thread_cpu_s();
        let t = Instant::now();
        if io.is_some() {
            for s in 0..steps {
                // A slowly varying sensor value, like a joint angle, changed every step.
                let raw = (s % 1000) as f64 * 0.1;
                for i in 0..nin {
                    kernel.set_input(InputId(i as u32), raw);
                }
                kernel.step().map_err(|e| format!("diverged: {e:?}"))?;
                count += kernel.spikes().len() as u64;
                for o in 0..nout {
                    sink += kernel.output(OutputId(o as u32));
                }
            }
        } else {
            for _ in 0..steps {
                kernel.step().map_err(|e| format!("diverged: {e:?}"))?;
                count += kernel.spikes().len() as u64;
            }
        }
        run_s.push(t.elapsed().as_secs_f64());
        if let (Some(a), Some(b)) = (c0, thread_cpu_s()) {
            cpu_s.push(b - a);
        }
        if rep == 0 {
            spikes = count;
        } else if count != spikes {
            return Err(format!(
                "repetition {rep} gave {count} spikes, the first {spikes}"
            ));
        }
    }
    let med = median(&run_s);
    let cpu_med = (!cpu_s.is_empty()).then(|| median(&cpu_s));
    let sim_s = steps as f64 * spec.dt;
    let out = serde_json::json!({
        "network": if controller { "controller".to_string() } else { format!("random n={n}") },
        "n": n,
        "synapses": spec.spiking.len(),
        "steps": steps,
        "inputs_set_per_step": if io.is_some() { nin } else { 0 },
        "outputs_read_per_step": if io.is_some() { nout } else { 0 },
        "build_s": build_s,
        "run_s": run_s,
        "median_run_s": med,
        "us_per_step": med / steps as f64 * 1e6,
        "neuron_updates_per_s": (n as f64 * steps as f64) / med,
        "cpu_s": cpu_s,
        "median_cpu_s": cpu_med,
        "cpu_us_per_step": cpu_med.map(|c| c / steps as f64 * 1e6),
        "neuron_updates_per_cpu_s": cpu_med.map(|c| (n as f64 * steps as f64) / c),
        "spikes": spikes,
        "rate_hz": spikes as f64 / (n as f64 * sim_s),
        "synapse_bytes": syn_bytes,
        "synapse_count": syn_count,
        "checksum": sink,
    });
    println!("{out}");
    Ok(())
}
