//! Graded chemical and electrical synapses: conductances set by the potentials at the start
//! of the step and held over it.
//!
//! - Graded, with `s = clamp((v_pre − v_lo)/(v_hi − v_lo), 0, 1)` and `g = g_max · s`: the
//!   postsynaptic neuron gets `G += g`, `J += g · e_syn + s · i_max` (i.e. `I = g (e_syn −
//!   v_post) + s · i_max`).
//! - Electrical, `j = v_a − v_b`: `g = g_lo` if non-rectifying (`g_lo == g_hi`) or
//!   `j ≤ v_turn_on`; `g_hi` if `j > v_saturate`; linear in between. Each side sees the other's
//!   potential as a reversal potential: `G_b += g, J_b += g v_a` and `G_a += g, J_a += g v_b`.

use crate::spec::{ElectricalSynSpec, GradedSynSpec};

/// The graded synapse's transmission (0 to 1) for presynaptic potential `v_pre`.
#[inline]
pub(crate) fn graded_s(s: &GradedSynSpec, v_pre: f64) -> f64 {
    ((v_pre - s.v_lo) / (s.v_hi - s.v_lo)).clamp(0.0, 1.0)
}

/// The electrical-synapse conductance (S) for junction potential `j = v_a − v_b`.
#[inline]
pub(crate) fn electrical_g(s: &ElectricalSynSpec, j: f64) -> f64 {
    if s.g_lo == s.g_hi || j <= s.v_turn_on {
        s.g_lo
    } else if j > s.v_saturate {
        s.g_hi
    } else {
        s.g_lo + (s.g_hi - s.g_lo) * (j - s.v_turn_on) / (s.v_saturate - s.v_turn_on)
    }
}

/// Adds every graded and electrical synapse's contribution to `g`/`j`.
pub(crate) fn contribute(
    graded: &[GradedSynSpec],
    electrical: &[ElectricalSynSpec],
    v: &[f64],
    g: &mut [f64],
    j: &mut [f64],
) {
    for s in graded {
        let tr = graded_s(s, v[s.pre.index()]);
        let gs = s.g_max * tr;
        let post = s.post.index();
        g[post] += gs;
        j[post] += gs * s.e_syn + tr * s.i_max;
    }
    for s in electrical {
        let (a, b) = (s.a.index(), s.b.index());
        let ge = electrical_g(s, v[a] - v[b]);
        g[b] += ge;
        j[b] += ge * v[a];
        g[a] += ge;
        j[a] += ge * v[b];
    }
}
