//! Spiking-synapse tables in compressed sparse rows, one row per presynaptic neuron.
//!
//! Synapses of classes without plasticity go to [`PlainCsr`] (14 bytes per synapse: target
//! pool, weight, delay); those with short-term plasticity go to [`StpCsr`], which also keeps
//! each connection's relative factor `x`. Within a row, synapses keep their order in the spec
//! (a stable sort by `pre`), so the order in which increments are summed is fixed and runs
//! are bit-for-bit reproducible.

use crate::spec::NetworkSpec;

/// Rows of plain synapses. Row `p` is `off[p]..off[p + 1]`.
#[derive(Clone, Debug)]
pub(crate) struct PlainCsr {
    pub(crate) off: Vec<usize>,
    /// Pool index `class · n + post`.
    pub(crate) target: Vec<u32>,
    /// Increment per spike (S, or A for a current class).
    pub(crate) weight: Vec<f64>,
    /// Delay in steps.
    pub(crate) delay: Vec<u16>,
}

/// Rows of synapses with short-term plasticity.
#[derive(Clone, Debug)]
pub(crate) struct StpCsr {
    pub(crate) off: Vec<usize>,
    pub(crate) target: Vec<u32>,
    pub(crate) weight: Vec<f64>,
    pub(crate) delay: Vec<u16>,
    /// Class of each synapse (indexes the kernel's STP parameter table).
    pub(crate) class: Vec<u32>,
    /// Relative factor x (1 at time 0), as left by the last presynaptic spike.
    pub(crate) x: Vec<f64>,
}

fn offsets(n: usize, pres: impl Iterator<Item = usize>) -> Vec<usize> {
    let mut off = vec![0usize; n + 1];
    for p in pres {
        off[p + 1] += 1;
    }
    for i in 0..n {
        off[i + 1] += off[i];
    }
    off
}

/// Splits the spec's spiking synapses into the two tables. `has_stp[k]` says whether class
/// `k` is plastic. The spec must be valid.
pub(crate) fn build(spec: &NetworkSpec, has_stp: &[bool]) -> (PlainCsr, StpCsr) {
    let n = spec.neurons.len();
    let is_stp = |s: &crate::spec::SpikingSynSpec| has_stp[s.class.index()];
    let pool = |s: &crate::spec::SpikingSynSpec| (s.class.index() * n + s.post.index()) as u32;

    let poff = offsets(
        n,
        spec.spiking
            .iter()
            .filter(|s| !is_stp(s))
            .map(|s| s.pre.index()),
    );
    let np = poff[n];
    let mut plain = PlainCsr {
        target: vec![0; np],
        weight: vec![0.0; np],
        delay: vec![0; np],
        off: poff.clone(),
    };
    let soff = offsets(
        n,
        spec.spiking
            .iter()
            .filter(|s| is_stp(s))
            .map(|s| s.pre.index()),
    );
    let ns = soff[n];
    let mut stp = StpCsr {
        target: vec![0; ns],
        weight: vec![0.0; ns],
        delay: vec![0; ns],
        class: vec![0; ns],
        x: vec![1.0; ns],
        off: soff.clone(),
    };
    // Fill position per row; spec order within a row (a counting sort is stable).
    let mut pfill = poff;
    let mut sfill = soff;
    for s in &spec.spiking {
        let p = s.pre.index();
        // Validated: delay_steps ≤ u16::MAX.
        let d = s.delay_steps as u16;
        if is_stp(s) {
            let j = sfill[p];
            sfill[p] += 1;
            stp.target[j] = pool(s);
            stp.weight[j] = s.g_max;
            stp.delay[j] = d;
            stp.class[j] = s.class.0;
        } else {
            let j = pfill[p];
            pfill[p] += 1;
            plain.target[j] = pool(s);
            plain.weight[j] = s.g_max;
            plain.delay[j] = d;
        }
    }
    (plain, stp)
}

impl PlainCsr {
    /// Bytes held per synapse (row offsets amortised separately).
    pub(crate) fn heap_bytes(&self) -> usize {
        self.off.len() * 8 + self.target.len() * (4 + 8 + 2)
    }
}

impl StpCsr {
    pub(crate) fn heap_bytes(&self) -> usize {
        self.off.len() * 8 + self.target.len() * (4 + 8 + 2 + 4 + 8)
    }
}
