//! Spiking-synapse tables in compressed sparse rows, one row per presynaptic neuron.
//!
//! Synapses of classes without plasticity go to [`PlainCsr`]: one 64-bit word per synapse
//! (target pool, delay, and the index of its weight in a table of the distinct weights), 8
//! bytes per synapse, so that delivering a spike reads one short contiguous run of memory;
//! where a network has more than 65 536 distinct weights, the weights are kept per synapse
//! instead (16 bytes per synapse). Those with short-term plasticity go to [`StpCsr`], which
//! also keeps each connection's relative factor `x`. Within a row, synapses keep their order in the spec
//! (a stable sort by `pre`), so the order in which increments are summed is fixed and runs
//! are bit-for-bit reproducible.

use crate::spec::NetworkSpec;

/// Rows of plain synapses. Row `p` is `off[p]..off[p + 1]`.
#[derive(Clone, Debug)]
pub(crate) struct PlainCsr {
    pub(crate) off: Vec<usize>,
    /// Per synapse: pool index `class · n + post` (bits 0–31), delay in steps (bits 32–47),
    /// index into `weights` (bits 48–63; 0 when `weights` is empty).
    pub(crate) syn: Vec<u64>,
    /// The distinct increments per spike (S, or A for a current class), at most 65 536; empty
    /// when there are more, and then `weight` holds each synapse's.
    pub(crate) weights: Vec<f64>,
    pub(crate) weight: Vec<f64>,
}

/// Distinct weights a [`PlainCsr`] table can index.
const MAX_WEIGHTS: usize = 1 << 16;

/// Packs a plain synapse into its table word.
#[inline]
pub(crate) fn pack(target: u32, delay: u16, weight_index: u16) -> u64 {
    target as u64 | (delay as u64) << 32 | (weight_index as u64) << 48
}

/// Target pool of a packed synapse.
#[inline(always)]
pub(crate) fn target(w: u64) -> u32 {
    w as u32
}

/// Delay (steps) of a packed synapse.
#[inline(always)]
pub(crate) fn delay(w: u64) -> usize {
    (w >> 32) as u16 as usize
}

/// Weight index of a packed synapse.
#[inline(always)]
pub(crate) fn weight_index(w: u64) -> usize {
    (w >> 48) as usize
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
    // The distinct plain weights (by bit pattern), in order of first appearance, unless
    // there are too many to index.
    let mut index: std::collections::BTreeMap<u64, u16> = std::collections::BTreeMap::new();
    let mut weights: Vec<f64> = Vec::new();
    for s in spec.spiking.iter().filter(|s| !is_stp(s)) {
        if weights.len() > MAX_WEIGHTS {
            break;
        }
        index.entry(s.g_max.to_bits()).or_insert_with(|| {
            weights.push(s.g_max);
            (weights.len() - 1) as u16
        });
    }
    let dict = weights.len() <= MAX_WEIGHTS;
    if !dict {
        weights.clear();
        index.clear();
    }
    let mut plain = PlainCsr {
        syn: vec![0; np],
        weights,
        weight: if dict { Vec::new() } else { vec![0.0; np] },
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
            if dict {
                plain.syn[j] = pack(pool(s), d, index[&s.g_max.to_bits()]);
            } else {
                plain.syn[j] = pack(pool(s), d, 0);
                plain.weight[j] = s.g_max;
            }
        }
    }
    (plain, stp)
}

impl PlainCsr {
    /// Number of synapses.
    pub(crate) fn len(&self) -> usize {
        self.syn.len()
    }

    /// Heap bytes held.
    pub(crate) fn heap_bytes(&self) -> usize {
        (self.off.len() + self.syn.len() + self.weights.len() + self.weight.len()) * 8
    }
}

impl StpCsr {
    pub(crate) fn heap_bytes(&self) -> usize {
        self.off.len() * 8 + self.target.len() * (4 + 8 + 2 + 4 + 8)
    }
}
