//! Models whose contributions are sparse: the Ca current, graded and electrical synapses.
//! Each adds a conductance `G` and a current numerator `J` (A) to its neuron for the coming
//! step, so that the membrane update sees `v∞ = J_total / G_total`.

pub(crate) mod ca;
pub(crate) mod gap;
