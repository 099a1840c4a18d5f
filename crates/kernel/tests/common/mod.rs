//! Helpers shared by the kernel tests.
#![allow(dead_code)]

use spinal_kernel::*;

pub(crate) fn net(dt: f64) -> NetworkSpec {
    NetworkSpec::empty(dt, 1)
}

/// A neuron that never spikes, at rest.
pub(crate) fn passive(c: f64, g: f64, e: f64) -> NeuronSpec {
    let mut n = NeuronSpec::lif(c, g, e, e, 1.0, 0.0);
    n.spiking = false;
    n
}

pub(crate) fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}
