//! Generated `.snn` programs of a given size, for benchmarks and the memory example.

use std::fmt::Write as _;

const HEADER: &str = "network generated
body none {}
sim { dt = 0.1 ms  duration = 1 s  seed = 1 }
params cell : lif { C = 10 nF  g_leak = 1 uS  E_rest = -60 mV  V_th = -50 mV  t_ref = 2 ms  I = 12 nA }
synapse exc : spiking { E_syn = 0 mV  g_max = 1 nS  tau = 5 ms  delay = 1 ms }
synapse inh : spiking { E_syn = -80 mV  g_max = 2 nS  tau = 10 ms  delay = 1 ms }
";

/// `n` neurons in blocks of `k`, each neuron connected to all `k` of its block (every fifth
/// neuron inhibitory): a module of `k` neurons and `k * k` connections, instantiated
/// `n / k` times. Small text, `n * k` synapses after expansion.
pub(crate) fn modular(n: usize, k: usize) -> String {
    let mut s = String::from(HEADER);
    s.push_str("module blk() {\n");
    for i in 0..k {
        let _ = writeln!(s, "  neuron n{i} : cell");
    }
    for i in 0..k {
        let (arrow, ty) = if i % 5 == 0 {
            ("-|", "inh")
        } else {
            ("->", "exc")
        };
        for j in 0..k {
            let _ = writeln!(s, "  n{i} {arrow} n{j} : {ty}");
        }
    }
    s.push_str("}\n");
    for b in 0..n / k {
        let _ = writeln!(s, "instance b{b} = blk()");
    }
    s
}

/// `n` neurons, each with `k` outgoing connections to pseudo-random targets, all written
/// out: `n * k` connection lines.
pub(crate) fn explicit(n: usize, k: usize) -> String {
    let mut s = String::from(HEADER);
    for i in 0..n {
        let _ = writeln!(s, "neuron n{i} : cell");
    }
    for i in 0..n {
        let (arrow, ty) = if i % 5 == 0 {
            ("-|", "inh")
        } else {
            ("->", "exc")
        };
        for j in 0..k {
            let t = (i.wrapping_mul(7919) + j.wrapping_mul(104_729) + 1) % n;
            let _ = writeln!(s, "n{i} {arrow} n{t} : {ty}");
        }
    }
    s
}
