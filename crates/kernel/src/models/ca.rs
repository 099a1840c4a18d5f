//! AnimatLab's endogenous-burster calcium current (IntegrateFireSim, SI units here).
//!
//! `g = g_max · m · h`, `I = g (e − v)`. Gating, with v in V and slopes in 1/V:
//! - activation: `z = exp(−m_slope (v − m_mid))`, `m∞ = 1/(1 + z)`, `τm = m∞ √z · m_tau`
//! - inactivation: `z = 0.5 exp(−h_slope (v − h_mid))`, `h∞ = 1/(1 + z)`, `τh = h∞ √z · h_tau`
//!
//! Each step, `m ← m∞ + (m − m∞) e^(−dt/τm)` (likewise h), exact for v held over the step; the
//! gating uses the potential at the start of the step, the same one the conductance is held at.

use crate::spec::NetworkSpec;

#[derive(Clone, Debug)]
pub(crate) struct CaTable {
    pub(crate) neuron: Vec<u32>,
    g_max: Vec<f64>,
    e: Vec<f64>,
    m_mid: Vec<f64>,
    m_slope: Vec<f64>,
    m_tau: Vec<f64>,
    h_mid: Vec<f64>,
    h_slope: Vec<f64>,
    h_tau: Vec<f64>,
    m_init: Vec<f64>,
    h_init: Vec<f64>,
    pub(crate) m: Vec<f64>,
    pub(crate) h: Vec<f64>,
}

impl CaTable {
    pub(crate) fn new(spec: &NetworkSpec) -> CaTable {
        let mut t = CaTable {
            neuron: Vec::new(),
            g_max: Vec::new(),
            e: Vec::new(),
            m_mid: Vec::new(),
            m_slope: Vec::new(),
            m_tau: Vec::new(),
            h_mid: Vec::new(),
            h_slope: Vec::new(),
            h_tau: Vec::new(),
            m_init: Vec::new(),
            h_init: Vec::new(),
            m: Vec::new(),
            h: Vec::new(),
        };
        for (i, n) in spec.neurons.iter().enumerate() {
            if let Some(c) = n.ca {
                t.neuron.push(i as u32);
                t.g_max.push(c.g_max);
                t.e.push(c.e);
                t.m_mid.push(c.m_mid);
                t.m_slope.push(c.m_slope);
                t.m_tau.push(c.m_tau);
                t.h_mid.push(c.h_mid);
                t.h_slope.push(c.h_slope);
                t.h_tau.push(c.h_tau);
                t.m_init.push(c.m_init);
                t.h_init.push(c.h_init);
            }
        }
        t.reset();
        t
    }

    pub(crate) fn reset(&mut self) {
        self.m.clone_from(&self.m_init);
        self.h.clone_from(&self.h_init);
    }

    /// Adds each Ca current's conductance and numerator for this step to `g`/`j`, then
    /// advances the gating over the step. `v` is the potential at the start of the step.
    pub(crate) fn contribute(&mut self, dt: f64, v: &[f64], g: &mut [f64], j: &mut [f64]) {
        for s in 0..self.neuron.len() {
            let i = self.neuron[s] as usize;
            let vi = v[i];
            let gc = self.g_max[s] * self.m[s] * self.h[s];
            g[i] += gc;
            j[i] += gc * self.e[s];

            let z = (-self.m_slope[s] * (vi - self.m_mid[s])).exp();
            let m_inf = 1.0 / (1.0 + z);
            let tau_m = m_inf * z.sqrt() * self.m_tau[s];
            self.m[s] = m_inf + (self.m[s] - m_inf) * (-dt / tau_m).exp();

            let z = 0.5 * (-self.h_slope[s] * (vi - self.h_mid[s])).exp();
            let h_inf = 1.0 / (1.0 + z);
            let tau_h = h_inf * z.sqrt() * self.h_tau[s];
            self.h[s] = h_inf + (self.h[s] - h_inf) * (-dt / tau_h).exp();
        }
    }
}
