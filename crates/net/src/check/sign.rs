//! Arrow and reversal potential disagree (W0003, W0004).
//!
//! **What it checks.** An inhibitory synapse (`-|`) whose reversal potential `E_syn` is
//! above the resting potential of its target (W0003), and an excitatory one (`->`) whose
//! `E_syn` is below it (W0004). Spiking and graded synapses; gap junctions have no sign.
//!
//! **Why it matters.** A conductance synapse pulls the target towards `E_syn` whatever the
//! arrow says: `a -| b` with `E_syn = 0 mV` excites `b`. The arrow is documentation the
//! simulation does not read, so a mismatch is almost always a typo in one of them.
//!
//! **Example.**
//! ```text
//! synapse exc : spiking { E_syn = 0 mV  g_max = 0.5 uS  tau = 5 ms }
//! a -| b : exc
//! ```
//!
//! **Instead.** `a -> b : exc`, or an inhibitory type (`E_syn = -80 mV`).

use super::ranges::show;
use super::Emitter;
use crate::graph::{Arrow, Network, NeuronParam as P, SynKind, SynParam as S};
use spinal_syntax::diag::{Code, Diagnostic};

pub(super) fn check(net: &Network, e: &mut Emitter<'_>) {
    for s in net.synapses() {
        let ty = s.ty();
        if ty.kind == SynKind::Electrical {
            continue;
        }
        let e_syn = s.param(S::ESyn);
        let post = net.neuron(s.post());
        let rest = post.param(P::ERest);
        let (code, word, rel) = match s.arrow() {
            Arrow::Inhibitory if e_syn > rest => {
                (Code::INHIBITORY_DEPOLARISES, "inhibitory", "above")
            }
            Arrow::Excitatory if e_syn < rest => {
                (Code::EXCITATORY_HYPERPOLARISES, "excitatory", "below")
            }
            _ => continue,
        };
        let name = format!(
            "{} {} {}",
            net.neuron(s.pre()).name,
            s.arrow().symbol(),
            post.name
        );
        let mut d = Diagnostic::new(
            code,
            s.data().decl,
            format!(
                "{word} synapse of type `{}` reverses {rel} its target's resting potential",
                ty.name
            ),
        )
        .with_label(format!(
            "`E_syn` = {} is {rel} `E_rest` = {} of `{}`",
            show(e_syn, S::ESyn.ty()),
            show(rest, P::ERest.ty()),
            post.name
        ));
        if let Some(sp) = s.value_span(S::ESyn) {
            d = d.with_secondary(sp, "reversal potential set here");
        }
        let d = if s.arrow() == Arrow::Inhibitory {
            d.with_help("write `->` if it is meant to excite, or use a type with a low `E_syn` (e.g. -80 mV)")
        } else {
            d.with_help("write `-|` if it is meant to inhibit, or use a type with a high `E_syn` (e.g. 0 mV)")
        };
        e.entity(d, "", &name, s.data().ctx);
    }
}
