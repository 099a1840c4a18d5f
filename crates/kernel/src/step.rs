//! One integration step. The order of events is documented in the crate docs; the numbered
//! phases below follow it.

use crate::fastexp::exp_neg;
use crate::kernel::Kernel;
use crate::models::gap;
use crate::spec::NeuronId;
use crate::state::{F_ACC, F_NOISE_UNIFORM, F_NOISE_WHITE, F_RESET, F_SPIKING};

/// Advances `k` by one step; returns the lowest-index diverged neuron and its potential.
pub(crate) fn step(k: &mut Kernel) -> Option<(u32, f64)> {
    let n = k.n;
    let dt = k.dt;

    // 1. Sparse contributions, from the potentials at the start of the step.
    for &i in &k.extra {
        k.ex_g[i as usize] = 0.0;
        k.ex_j[i as usize] = 0.0;
    }
    if !k.extra.is_empty() {
        gap::contribute(&k.graded, &k.electrical, &k.v, &mut k.ex_g, &mut k.ex_j);
        for s in 0..k.ahp.neuron.len() {
            let i = k.ahp.neuron[s] as usize;
            k.ex_g[i] += k.ahp.g[s];
            k.ex_j[i] += k.ahp.g[s] * k.ahp.e[s];
        }
        k.ca.contribute(dt, &k.v, &mut k.ex_g, &mut k.ex_j);
    }

    // 2.–4. Per neuron: totals, membrane update, accommodation, detection, reset; pools decay
    // and take this step's arrivals from the ring.
    k.spikes.clear();
    let nk = k.cls.decay.len();
    let has_ring = k.rings.slots > 0;
    let mut diverged: Option<(u32, f64)> = None;
    let p = &k.p;
    let mut ring = if has_ring {
        Some(k.rings.current_mut())
    } else {
        None
    };
    // Local slices: the compiler then knows that stores to one array cannot change another
    // array's base pointer or length, and keeps them in registers.
    let (v, v_out, theta, ref_cnt, pool) = (
        &mut k.v[..n],
        &mut k.v_out[..n],
        &mut k.theta[..n],
        &mut k.ref_cnt[..n],
        &mut k.pool[..nk * n],
    );
    let (ex_g, ex_j, j_base) = (&k.ex_g[..n], &k.ex_j[..n], &k.j_base[..n]);
    let cls = &k.cls;
    let (vd_max, vd_th, vd_inv, cg, cj, decay) = (
        &cls.vd_max[..nk],
        &cls.vd_th[..nk],
        &cls.vd_inv[..nk],
        &cls.cg[..nk],
        &cls.cj[..nk],
        &cls.decay[..nk],
    );
    let rng = &mut k.rng;
    let spikes = &mut k.spikes;
    for i in 0..n {
        let v0 = v[i];
        let mut gt = p.g_leak[i] + ex_g[i];
        let mut jt = j_base[i] + ex_j[i];
        for c in 0..nk {
            let q = c * n + i;
            let g = pool[q];
            let f = 1.0 + vd_max[c] * ((v0 - vd_th[c]) * vd_inv[c]).clamp(0.0, 1.0);
            let ge = g * f;
            gt += ge * cg[c];
            jt += ge * cj[c];
            let arrive = match ring.as_deref_mut() {
                Some(r) => std::mem::take(&mut r[q]),
                None => 0.0,
            };
            pool[q] = g * decay[c] + arrive;
        }
        let flags = p.flags[i];
        if flags & F_NOISE_WHITE != 0 {
            jt += p.noise_amp[i] * rng.normal();
        }
        let refractory = ref_cnt[i] > 0;
        if refractory {
            ref_cnt[i] -= 1;
        }
        let mut v1 = if refractory && flags & F_RESET != 0 {
            p.v_reset[i]
        } else {
            // Exact for G and J held over the step: v → v∞ with time constant C/G.
            // Only the leak conducts (current synapses, no input conductance): the decay
            // factor and 1/G are constants.
            let (d, v_inf) = if gt == p.g_leak[i] {
                (p.d_leak[i], jt * p.inv_g_leak[i])
            } else {
                (exp_neg(-gt * p.dt_over_c[i]), jt / gt)
            };
            let mut v1 = v_inf + (v0 - v_inf) * d;
            if flags & F_NOISE_UNIFORM != 0 {
                v1 += p.noise_amp[i] * (rng.uniform() - 0.5);
            }
            v1
        };
        if flags & F_ACC != 0 {
            let e = p.acc_rel[i] * (v1 - p.e_rest[i]);
            let th0 = p.theta0[i];
            theta[i] = th0 + e + (theta[i] - th0 - e) * p.acc_d[i];
        }
        if (v1.is_nan() || v1.abs() > 1.0) && diverged.is_none() {
            diverged = Some((i as u32, v1));
        }
        let mut out = v1;
        if flags & F_SPIKING != 0 && !refractory && v1 >= theta[i] {
            spikes.push(NeuronId(i as u32));
            ref_cnt[i] = p.ref_steps[i];
            if flags & F_RESET != 0 {
                v1 = p.v_reset[i];
            }
            out = p.v_peak[i];
        }
        v[i] = v1;
        v_out[i] = out;
    }

    // 5. Deliver this step's spikes: increments into the pools (delay 0) or the rings.
    let step_index = k.steps;
    for &NeuronId(pre) in &k.spikes {
        let pre = pre as usize;
        let pl = &k.plain;
        for s in pl.off[pre]..pl.off[pre + 1] {
            let d = pl.delay[s] as usize;
            if d == 0 {
                k.pool[pl.target[s] as usize] += pl.weight[s];
            } else {
                k.rings.push(pl.target[s], d, pl.weight[s]);
            }
        }
        let st = &mut k.stp;
        let elapsed = (step_index - k.last_spike[pre]) as f64;
        for s in st.off[pre]..st.off[pre + 1] {
            let amp = if k.stp_enabled {
                let c = st.class[s] as usize;
                // Recovery since the last spike of `pre`, exact: x → 1 with τ_rec.
                let x = 1.0 + (st.x[s] - 1.0) * (-elapsed * k.cls.stp_dt_over_tau[c]).exp();
                let f = k.cls.stp_factor[c];
                st.x[s] = if k.cls.stp_mult[c] {
                    x * f
                } else {
                    x + (f - 1.0)
                };
                st.weight[s] * x.max(0.0)
            } else {
                st.weight[s]
            };
            let d = st.delay[s] as usize;
            if d == 0 {
                k.pool[st.target[s] as usize] += amp;
            } else {
                k.rings.push(st.target[s], d, amp);
            }
        }
        k.last_spike[pre] = step_index;
    }

    // 6. AHP conductances decay, and jump at this step's spikes.
    for s in 0..k.ahp.neuron.len() {
        k.ahp.g[s] *= k.ahp.decay[s];
    }
    for &NeuronId(i) in &k.spikes {
        let s = k.ahp.slot[i as usize];
        if s != u32::MAX {
            k.ahp.g[s as usize] += k.ahp.g_inc[s as usize];
        }
    }

    k.rings.advance();
    k.steps += 1;
    diverged
}
