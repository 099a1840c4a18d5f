//! Struct-of-arrays neuron parameters and state.
//!
//! Index `i` of every per-neuron vector is neuron `i` of the spec. Sparse extensions (AHP, Ca
//! current) live in short vectors of their own, indexed through a slot list, so that plain
//! neurons pay nothing for them.

use crate::fastexp::exp_neg;
use crate::spec::{NetworkSpec, Noise};

/// Per-neuron flags.
pub(crate) const F_SPIKING: u8 = 1;
pub(crate) const F_RESET: u8 = 2;
pub(crate) const F_NOISE_UNIFORM: u8 = 4;
pub(crate) const F_NOISE_WHITE: u8 = 8;
pub(crate) const F_AHP: u8 = 16;
pub(crate) const F_ACC: u8 = 32;

/// Constant per-neuron parameters, precomputed for the step.
#[derive(Clone, Debug)]
pub(crate) struct Params {
    /// dt / C (s/F).
    pub(crate) dt_over_c: Vec<f64>,
    /// g_leak (S).
    pub(crate) g_leak: Vec<f64>,
    /// g_leak · e_rest + i_tonic (A): the constant part of the current numerator.
    pub(crate) j_const: Vec<f64>,
    /// 1 / g_leak (1/S).
    pub(crate) inv_g_leak: Vec<f64>,
    /// e^(−g_leak dt / C): the membrane decay factor when only the leak conducts.
    pub(crate) d_leak: Vec<f64>,
    pub(crate) e_rest: Vec<f64>,
    pub(crate) v_reset: Vec<f64>,
    pub(crate) v_peak: Vec<f64>,
    pub(crate) v_init: Vec<f64>,
    /// Resting threshold θ0 (V).
    pub(crate) theta0: Vec<f64>,
    /// Accommodation: relative gain and per-step factor e^(−dt/τ) (0 and 1 without it).
    pub(crate) acc_rel: Vec<f64>,
    pub(crate) acc_d: Vec<f64>,
    pub(crate) ref_steps: Vec<u32>,
    pub(crate) flags: Vec<u8>,
    /// Noise amplitude: uniform width (V), or σ/√dt (A) for white current.
    pub(crate) noise_amp: Vec<f64>,
}

/// AHP conductances of the neurons that have one.
#[derive(Clone, Debug)]
pub(crate) struct AhpTable {
    /// AHP slot of each neuron (`u32::MAX`: none).
    pub(crate) slot: Vec<u32>,
    pub(crate) neuron: Vec<u32>,
    pub(crate) g_inc: Vec<f64>,
    pub(crate) decay: Vec<f64>,
    pub(crate) e: Vec<f64>,
    /// State: the conductance (S).
    pub(crate) g: Vec<f64>,
}

impl Params {
    pub(crate) fn new(spec: &NetworkSpec) -> Params {
        let dt = spec.dt;
        let ns = &spec.neurons;
        let col = |f: &dyn Fn(&crate::spec::NeuronSpec) -> f64| ns.iter().map(f).collect();
        Params {
            dt_over_c: col(&|n| dt / n.c),
            g_leak: col(&|n| n.g_leak),
            j_const: col(&|n| n.g_leak * n.e_rest + n.i_tonic),
            inv_g_leak: col(&|n| 1.0 / n.g_leak),
            d_leak: col(&|n| exp_neg(-n.g_leak * (dt / n.c))),
            e_rest: col(&|n| n.e_rest),
            v_reset: col(&|n| n.v_reset),
            v_peak: col(&|n| n.v_peak),
            v_init: col(&|n| n.v_init),
            theta0: col(&|n| n.v_th),
            acc_rel: col(&|n| n.accommodation.map_or(0.0, |a| a.rel)),
            acc_d: col(&|n| n.accommodation.map_or(1.0, |a| (-dt / a.tau).exp())),
            ref_steps: ns.iter().map(|n| (n.t_ref / dt).round() as u32).collect(),
            flags: ns
                .iter()
                .map(|n| {
                    let mut f = 0;
                    if n.spiking {
                        f |= F_SPIKING;
                    }
                    if n.reset {
                        f |= F_RESET;
                    }
                    match n.noise {
                        Noise::UniformVoltage { width } if width > 0.0 => f |= F_NOISE_UNIFORM,
                        Noise::WhiteCurrent { sigma } if sigma > 0.0 => f |= F_NOISE_WHITE,
                        _ => {}
                    }
                    if n.ahp.is_some() {
                        f |= F_AHP;
                    }
                    if n.accommodation.is_some() {
                        f |= F_ACC;
                    }
                    f
                })
                .collect(),
            noise_amp: col(&|n| match n.noise {
                Noise::None => 0.0,
                Noise::UniformVoltage { width } => width,
                Noise::WhiteCurrent { sigma } => sigma / dt.sqrt(),
            }),
        }
    }
}

impl AhpTable {
    pub(crate) fn new(spec: &NetworkSpec) -> AhpTable {
        let mut t = AhpTable {
            slot: vec![u32::MAX; spec.neurons.len()],
            neuron: Vec::new(),
            g_inc: Vec::new(),
            decay: Vec::new(),
            e: Vec::new(),
            g: Vec::new(),
        };
        for (i, n) in spec.neurons.iter().enumerate() {
            if let Some(a) = n.ahp {
                t.slot[i] = t.neuron.len() as u32;
                t.neuron.push(i as u32);
                t.g_inc.push(a.g);
                t.decay.push((-spec.dt / a.tau).exp());
                t.e.push(a.e);
                t.g.push(0.0);
            }
        }
        t
    }
}
