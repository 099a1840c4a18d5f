//! Connectivity (W0005, W0006, W0007).
//!
//! **What it checks.** W0005: a neuron with no synapse at all and no sensor or motor
//! binding. W0006: a neuron that nothing reaches — no incoming synapse, no tonic drive
//! (`I`), no sensor — but that does reach others. W0007: a neuron that reaches nothing —
//! no outgoing synapse and no muscle — although something reaches it. A gap junction
//! counts in both directions.
//!
//! **Why it matters.** A neuron nothing reaches sits at rest forever; one that reaches
//! nothing cannot influence the body. Both are usually a misspelt connection or a
//! forgotten binding, and in a network of a few dozen neurons each one is a part of the
//! circuit that silently does not work.
//!
//! **Example.**
//! ```text
//! neuron a : lif { I = 15 nA }
//! neuron b : lif
//! neuron c : lif
//! a -> c : exc       // b is isolated; c reaches nothing
//! ```
//!
//! **Instead.** Connect `b` (or delete it), and bind `c` with `motor c -> hip_flexor[L]`
//! or connect it onwards.

use super::Emitter;
use crate::graph::{Network, NeuronParam as P};
use spinal_syntax::diag::{Code, Diagnostic};

pub(super) fn check(net: &Network, e: &mut Emitter<'_>) {
    let n = net.neuron_count();
    let mut sensed = vec![false; n];
    for s in net.sensors() {
        sensed[s.neuron.0 as usize] = true;
    }
    let mut motor = vec![false; n];
    for m in net.motors() {
        motor[m.neuron.0 as usize] = true;
    }
    // Degrees in one pass over the edges (per-node adjacency walks would be slower at 10M).
    let mut indeg = vec![0u32; n];
    let mut outdeg = vec![0u32; n];
    for s in net.synapses() {
        let (a, b) = (s.pre().0 as usize, s.post().0 as usize);
        outdeg[a] = outdeg[a].saturating_add(1);
        indeg[b] = indeg[b].saturating_add(1);
        if s.arrow() == crate::graph::Arrow::Electrical {
            outdeg[b] = outdeg[b].saturating_add(1);
            indeg[a] = indeg[a].saturating_add(1);
        }
    }
    for (id, neuron) in net.neurons() {
        let i = id.0 as usize;
        let drive = neuron.param(P::I) != 0.0;
        let reached = indeg[i] > 0 || drive || sensed[i];
        let reaches = outdeg[i] > 0 || motor[i];
        let d = if indeg[i] == 0 && outdeg[i] == 0 && !sensed[i] && !motor[i] {
            Diagnostic::new(
                Code::ISOLATED_NEURON,
                neuron.decl,
                "neuron has no synapse, sensor or muscle",
            )
            .with_label(format!("`{}` is not connected", neuron.name))
            .with_help("connect it, or remove it")
        } else if !reached {
            Diagnostic::new(
                Code::UNREACHED_NEURON,
                neuron.decl,
                "nothing reaches this neuron",
            )
            .with_label(format!(
                "`{}` has no input synapse, tonic drive or sensor",
                neuron.name
            ))
            .with_help(
                "connect something to it, bind a sensor with `sense`, or give it a drive `I = ...`",
            )
        } else if !reaches {
            Diagnostic::new(
                Code::DEAD_END_NEURON,
                neuron.decl,
                "this neuron reaches nothing",
            )
            .with_label(format!(
                "`{}` has no output synapse and drives no muscle",
                neuron.name
            ))
            .with_help("connect it onwards, or bind it to a muscle with `motor`")
        } else {
            continue;
        };
        e.entity(d, "", &neuron.name, neuron.ctx);
    }
}
