//! One integration step. The order of events is documented in the crate docs; the numbered
//! phases below follow it.

use crate::fastexp::exp_neg;
use crate::kernel::Kernel;
use crate::models::gap;
use crate::spec::NeuronId;
use crate::state::{F_ACC, F_NOISE_UNIFORM, F_NOISE_WHITE, F_RESET, F_SPIKING};

/// Advances `k` by one step; returns the lowest-index diverged neuron and its potential.
pub(crate) fn step(k: &mut Kernel) -> Option<(u32, f64)> {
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

    // 2.–4. Totals per neuron, with the pools' decay and this step's arrivals; then the
    // membrane update, accommodation, detection and reset.
    k.spikes.clear();
    k.rings.consume();
    totals(k);
    let diverged = if k.plain_mode {
        membrane_plain(k)
    } else {
        membrane_general(k)
    };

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

/// G and J of every neuron into `g_tot`/`j_tot` (G only where some conductance can reach a
/// neuron besides its leak), summed in a fixed order: leak, sparse contributions, then the
/// classes in order. Each pool then decays and takes its arrivals (`rings.arrive`, zeroed).
///
/// One pass per class over contiguous slices, specialised on the class: no voltage
/// dependence → no per-neuron factor (it would be exactly 1); current class → no G term (it
/// would add exactly 0). Same results as the general formula, bit for bit.
fn totals(k: &mut Kernel) {
    let n = k.n;
    let leak_only = k.leak_only;
    let g_tot = &mut k.g_tot[..n];
    let j_tot = &mut k.j_tot[..n];
    let j_base = &k.j_base[..n];
    let g_leak = &k.p.g_leak[..n];
    if k.extra.is_empty() {
        // ex_g = ex_j = 0 everywhere: adding them would change nothing.
        j_tot.copy_from_slice(j_base);
        if !leak_only {
            g_tot.copy_from_slice(g_leak);
        }
    } else {
        for ((j, &b), &e) in j_tot.iter_mut().zip(j_base).zip(&k.ex_j[..n]) {
            *j = b + e;
        }
        for ((g, &l), &e) in g_tot.iter_mut().zip(g_leak).zip(&k.ex_g[..n]) {
            *g = l + e;
        }
    }
    let cls = &k.cls;
    let v = &k.v[..n];
    for c in 0..cls.decay.len() {
        let pool = &mut k.pool[c * n..(c + 1) * n];
        let arrive = &mut k.rings.arrive[c * n..(c + 1) * n];
        let (decay, cg, cj) = (cls.decay[c], cls.cg[c], cls.cj[c]);
        let (vd_max, vd_th, vd_inv) = (cls.vd_max[c], cls.vd_th[c], cls.vd_inv[c]);
        if vd_max != 0.0 {
            for ((((p, a), j), g_t), &v0) in pool
                .iter_mut()
                .zip(arrive.iter_mut())
                .zip(j_tot.iter_mut())
                .zip(g_tot.iter_mut())
                .zip(v)
            {
                let g = *p;
                let f = 1.0 + vd_max * ((v0 - vd_th) * vd_inv).clamp(0.0, 1.0);
                let ge = g * f;
                if !leak_only {
                    *g_t += ge * cg;
                }
                *j += ge * cj;
                *p = g * decay + std::mem::take(a);
            }
        } else if cg == 0.0 {
            // Current class: J += g.
            for ((p, a), j) in pool.iter_mut().zip(arrive.iter_mut()).zip(j_tot.iter_mut()) {
                let g = *p;
                *j += g;
                *p = g * decay + std::mem::take(a);
            }
        } else {
            // Conductance class: G += g, J += g e_syn.
            for (((p, a), j), g_t) in pool
                .iter_mut()
                .zip(arrive.iter_mut())
                .zip(j_tot.iter_mut())
                .zip(g_tot.iter_mut())
            {
                let g = *p;
                *g_t += g;
                *j += g * cj;
                *p = g * decay + std::mem::take(a);
            }
        }
    }
}

/// The membrane pass when no neuron has noise or accommodation: branch-free over all neurons
/// (the threshold crossings are marked in `fire`), then a sparse pass over the crossings that
/// records the spikes in index order and applies refractoriness, reset and `v_peak`.
fn membrane_plain(k: &mut Kernel) -> Option<(u32, f64)> {
    let n = k.n;
    let p = &k.p;
    let (v, v_out, ref_cnt, fire) = (
        &mut k.v[..n],
        &mut k.v_out[..n],
        &mut k.ref_cnt[..n],
        &mut k.fire[..n],
    );
    let (theta, j_tot, g_tot) = (&k.theta[..n], &k.j_tot[..n], &k.g_tot[..n]);
    let (g_leak, inv_g_leak, d_leak, dt_over_c, v_reset, flags) = (
        &p.g_leak[..n],
        &p.inv_g_leak[..n],
        &p.d_leak[..n],
        &p.dt_over_c[..n],
        &p.v_reset[..n],
        &p.flags[..n],
    );
    let mut bad = false;
    if k.leak_only {
        for i in 0..n {
            let v0 = v[i];
            let r = ref_cnt[i];
            let refractory = r > 0;
            let f = flags[i];
            let v_inf = j_tot[i] * inv_g_leak[i];
            let vi = v_inf + (v0 - v_inf) * d_leak[i];
            let v1 = if refractory & (f & F_RESET != 0) {
                v_reset[i]
            } else {
                vi
            };
            ref_cnt[i] = r - refractory as u32;
            fire[i] = (!refractory & (f & F_SPIKING != 0) & (v1 >= theta[i])) as u8;
            bad |= !(v1.abs() <= 1.0);
            v[i] = v1;
            v_out[i] = v1;
        }
    } else {
        for i in 0..n {
            let v0 = v[i];
            let r = ref_cnt[i];
            let refractory = r > 0;
            let f = flags[i];
            let gt = g_tot[i];
            let jt = j_tot[i];
            // Exact for G and J held over the step: v → v∞ with time constant C/G; where
            // only the leak conducts the decay factor and 1/G are constants.
            let leak = gt == g_leak[i];
            let e = exp_neg(-gt * dt_over_c[i]);
            let d = if leak { d_leak[i] } else { e };
            let v_inf = if leak { jt * inv_g_leak[i] } else { jt / gt };
            let vi = v_inf + (v0 - v_inf) * d;
            let v1 = if refractory & (f & F_RESET != 0) {
                v_reset[i]
            } else {
                vi
            };
            ref_cnt[i] = r - refractory as u32;
            fire[i] = (!refractory & (f & F_SPIKING != 0) & (v1 >= theta[i])) as u8;
            bad |= !(v1.abs() <= 1.0);
            v[i] = v1;
            v_out[i] = v1;
        }
    }
    // v_out holds every v1 until the crossings below overwrite theirs.
    let diverged = if bad {
        v_out
            .iter()
            .position(|x| !(x.abs() <= 1.0))
            .map(|i| (i as u32, v_out[i]))
    } else {
        None
    };
    let (ref_steps, v_peak) = (&p.ref_steps[..n], &p.v_peak[..n]);
    let spikes = &mut k.spikes;
    for (c, chunk) in fire.chunks(8).enumerate() {
        if chunk.iter().all(|&x| x == 0) {
            continue;
        }
        for (j, &x) in chunk.iter().enumerate() {
            if x != 0 {
                let i = c * 8 + j;
                spikes.push(NeuronId(i as u32));
                ref_cnt[i] = ref_steps[i];
                if flags[i] & F_RESET != 0 {
                    v[i] = v_reset[i];
                }
                v_out[i] = v_peak[i];
            }
        }
    }
    diverged
}

/// The membrane pass for networks with noise or accommodation: one neuron at a time, in index
/// order (the noise stream is drawn in that order).
fn membrane_general(k: &mut Kernel) -> Option<(u32, f64)> {
    let n = k.n;
    let mut diverged: Option<(u32, f64)> = None;
    let p = &k.p;
    let (v, v_out, theta, ref_cnt) = (
        &mut k.v[..n],
        &mut k.v_out[..n],
        &mut k.theta[..n],
        &mut k.ref_cnt[..n],
    );
    let (g_tot, j_tot) = (&k.g_tot[..n], &k.j_tot[..n]);
    let leak_only = k.leak_only;
    let rng = &mut k.rng;
    let spikes = &mut k.spikes;
    for i in 0..n {
        let v0 = v[i];
        let gt = if leak_only { p.g_leak[i] } else { g_tot[i] };
        let mut jt = j_tot[i];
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
    diverged
}
