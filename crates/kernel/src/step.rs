//! One integration step. The order of events is documented in the crate docs; the numbered
//! phases below follow it.

use crate::csr;
use crate::fastexp::{self, exp_neg};
use crate::kernel::Kernel;
use crate::models::gap;
use crate::spec::NeuronId;
use crate::state::{F_ACC, F_NOISE_UNIFORM, F_NOISE_WHITE, F_RESET, F_SPIKING};

/// Advances `k` by one step; returns the lowest-index diverged neuron and its potential.
pub(crate) fn step(k: &mut Kernel) -> Option<(u32, f64)> {
    let dt = k.dt;

    // The neurons that spiked in the last step report v_peak in `v`; their state returns.
    for (&NeuronId(i), &vs) in k.spikes.iter().zip(&k.spike_v) {
        k.v[i as usize] = vs;
    }
    k.spikes.clear();
    k.spike_v.clear();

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
    k.rings.consume();
    totals(k);
    let diverged = if k.plain_mode {
        membrane_plain(k)
    } else {
        membrane_general(k)
    };

    // 5. Deliver this step's spikes: increments into the pools (delay 0) or the rings.
    let step_index = k.steps;
    let mut tx = k.rings.sender();
    let pool = &mut k.pool[..];
    let pl = &k.plain;
    let (p_off, p_syn, p_weights, p_weight) =
        (&pl.off[..], &pl.syn[..], &pl.weights[..], &pl.weight[..]);
    let st = &mut k.stp;
    let (s_off, s_target, s_weight, s_delay, s_class, s_x) = (
        &st.off[..],
        &st.target[..],
        &st.weight[..],
        &st.delay[..],
        &st.class[..],
        &mut st.x[..],
    );
    let last_spike = &mut k.last_spike[..];
    for batch in k.spikes.chunks(TOUCH_BATCH) {
        touch_rows(p_off, p_syn, batch);
        for &NeuronId(pre) in batch {
            let pre = pre as usize;
            let row = p_off[pre]..p_off[pre + 1];
            if p_weight.is_empty() {
                for &w in &p_syn[row] {
                    let amp = p_weights[csr::weight_index(w)];
                    let d = csr::delay(w);
                    if d == 0 {
                        pool[csr::target(w) as usize] += amp;
                    } else {
                        tx.push(csr::target(w), d, amp);
                    }
                }
            } else {
                for (&w, &amp) in p_syn[row.clone()].iter().zip(&p_weight[row]) {
                    let d = csr::delay(w);
                    if d == 0 {
                        pool[csr::target(w) as usize] += amp;
                    } else {
                        tx.push(csr::target(w), d, amp);
                    }
                }
            }
            let row = s_off[pre]..s_off[pre + 1];
            if row.is_empty() {
                last_spike[pre] = step_index;
                continue;
            }
            let elapsed = (step_index - last_spike[pre]) as f64;
            for s in row {
                let amp = if k.stp_enabled {
                    let c = s_class[s] as usize;
                    // Recovery since the last spike of `pre`, exact: x → 1 with τ_rec.
                    let x = 1.0 + (s_x[s] - 1.0) * (-elapsed * k.cls.stp_dt_over_tau[c]).exp();
                    let f = k.cls.stp_factor[c];
                    s_x[s] = if k.cls.stp_mult[c] {
                        x * f
                    } else {
                        x + (f - 1.0)
                    };
                    s_weight[s] * x.max(0.0)
                } else {
                    s_weight[s]
                };
                let d = s_delay[s] as usize;
                if d == 0 {
                    pool[s_target[s] as usize] += amp;
                } else {
                    tx.push(s_target[s], d, amp);
                }
            }
            last_spike[pre] = step_index;
        }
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

/// Spikes whose synapse rows [`touch_rows`] reads ahead at a time.
const TOUCH_BATCH: usize = 32;

/// Reads one word per cache line of the plain synapse rows of `spikes`. The rows are cold
/// (the table is far larger than the cache and the firing neurons random); these loads are
/// independent of each other, so the memory system serves many at once, while the
/// delivery loop, one synapse at a time, would wait for each line in turn. A software
/// prefetch, written as plain loads.
#[inline]
fn touch_rows(off: &[usize], syn: &[u64], spikes: &[NeuronId]) {
    const WORDS_PER_LINE: usize = 64 / std::mem::size_of::<u64>();
    let mut acc = 0u64;
    for &NeuronId(pre) in spikes {
        let row = &syn[off[pre as usize]..off[pre as usize + 1]];
        for &w in row.iter().step_by(WORDS_PER_LINE) {
            acc ^= w;
        }
        if let Some(&w) = row.last() {
            acc ^= w;
        }
    }
    std::hint::black_box(acc);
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
    let cls = &k.cls;
    let nk = cls.decay.len();
    // The first class, without voltage dependence and where no sparse contribution exists
    // (ex_g = ex_j = 0), starts the totals itself instead of adding to a copy of the base.
    let fused = k.extra.is_empty() && nk > 0 && cls.vd_max[0] == 0.0;
    if fused {
        let pool = &mut k.pool[..n];
        let arrive = &mut k.rings.arrive[..n];
        let (decay, cj) = (cls.decay[0], cls.cj[0]);
        if cls.cg[0] == 0.0 {
            for (((p, a), j), &b) in pool
                .iter_mut()
                .zip(arrive.iter_mut())
                .zip(j_tot.iter_mut())
                .zip(j_base)
            {
                let g = *p;
                *j = b + g;
                *p = g * decay + std::mem::take(a);
            }
            if !leak_only {
                g_tot.copy_from_slice(g_leak);
            }
        } else {
            for (((((p, a), j), &b), g_t), &l) in pool
                .iter_mut()
                .zip(arrive.iter_mut())
                .zip(j_tot.iter_mut())
                .zip(j_base)
                .zip(g_tot.iter_mut())
                .zip(g_leak)
            {
                let g = *p;
                *g_t = l + g;
                *j = b + g * cj;
                *p = g * decay + std::mem::take(a);
            }
        }
    } else if k.extra.is_empty() {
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
    let v = &k.v[..n];
    for c in usize::from(fused)..nk {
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

/// The membrane pass when no neuron has noise or accommodation (no random numbers, no
/// threshold dynamics), specialised on whether only the leak conducts and on whether every
/// neuron spikes and resets (then the flags are not read).
///
/// Blocks of [`BLOCK`] neurons are integrated without a branch, as if none were refractory;
/// only a block where some potential reaches threshold or leaves ±1 V takes the per-neuron
/// path (refractoriness, reset, spike, divergence). The refractory neurons with reset, listed
/// in `refractory`, then get `v_reset`. The results are those of the one-neuron-at-a-time
/// order of events in the crate docs, bit for bit.
fn membrane_plain(k: &mut Kernel) -> Option<(u32, f64)> {
    match (k.leak_only, k.uniform_lif) {
        (true, true) => membrane_blocks::<true, true>(k),
        (true, false) => membrane_blocks::<true, false>(k),
        (false, true) => membrane_blocks::<false, true>(k),
        (false, false) => membrane_blocks::<false, false>(k),
    }
}

/// Neurons per block of the plain membrane pass.
const BLOCK: usize = 8;

/// Whether a potential is a divergence (NaN or beyond ±1 V): one comparison, false for NaN.
#[inline(always)]
#[allow(clippy::neg_cmp_op_on_partial_ord)]
fn bad(v: f64) -> bool {
    !(v.abs() <= 1.0)
}

/// The lower-index of two divergences.
#[inline]
fn first(a: Option<(u32, f64)>, b: Option<(u32, f64)>) -> Option<(u32, f64)> {
    match (a, b) {
        (Some(x), Some(y)) => Some(if y.0 < x.0 { y } else { x }),
        (x, None) => x,
        (None, y) => y,
    }
}

#[inline(always)]
fn membrane_blocks<const LEAK_ONLY: bool, const UNIFORM: bool>(
    k: &mut Kernel,
) -> Option<(u32, f64)> {
    let n = k.n;
    let t = k.steps;
    let p = &k.p;
    let (v, until) = (&mut k.v[..n], &mut k.ref_until[..n]);
    let (theta, j_tot) = (&k.theta[..n], &k.j_tot[..n]);
    let g_tot = if LEAK_ONLY { &[][..] } else { &k.g_tot[..n] };
    let (g_leak, inv_g_leak, d_leak, dt_over_c, v_reset, flags) = (
        &p.g_leak[..n],
        &p.inv_g_leak[..n],
        &p.d_leak[..n],
        &p.dt_over_c[..n],
        &p.v_reset[..n],
        &p.flags[..n],
    );
    let (ref_steps, v_peak) = (&p.ref_steps[..n], &p.v_peak[..n]);
    let (spikes, spike_v) = (&mut k.spikes, &mut k.spike_v);
    let mut diverged = None;

    // The exact update for G and J held over the step: v → v∞ with time constant C/G; where
    // only the leak conducts, the decay factor and 1/G are constants.
    #[inline(always)]
    fn integrate<const LEAK_ONLY: bool>(
        v0: f64,
        jt: f64,
        gt: f64,
        gl: f64,
        ig: f64,
        dl: f64,
        dc: f64,
    ) -> f64 {
        let (d, v_inf) = if LEAK_ONLY {
            (dl, jt * ig)
        } else {
            let leak = gt == gl;
            let e = exp_neg(-gt * dc);
            (
                if leak { dl } else { e },
                if leak { jt * ig } else { jt / gt },
            )
        };
        v_inf + (v0 - v_inf) * d
    }

    // The per-neuron path for neuron i, whose branch-free update left v1 in v[i].
    let mut careful = |i: usize, v: &mut [f64], until: &mut [u64]| {
        let refractory = t < until[i];
        let (reset, spiking) = if UNIFORM {
            (true, true)
        } else {
            (flags[i] & F_RESET != 0, flags[i] & F_SPIKING != 0)
        };
        let v1 = if refractory && reset {
            v_reset[i]
        } else {
            v[i]
        };
        if bad(v1) && diverged.is_none() {
            diverged = Some((i as u32, v1));
        }
        if spiking && !refractory && v1 >= theta[i] {
            spikes.push(NeuronId(i as u32));
            spike_v.push(if reset { v_reset[i] } else { v1 });
            until[i] = t + 1 + ref_steps[i] as u64;
            v[i] = v_peak[i];
        } else {
            v[i] = v1;
        }
    };

    let full = n / BLOCK * BLOCK;
    for base in (0..full).step_by(BLOCK) {
        let r = base..base + BLOCK;
        let mut hit = false;
        {
            let vb: &mut [f64; BLOCK] = (&mut v[r.clone()]).try_into().expect("block");
            let blk = |a: &[f64]| -> [f64; BLOCK] { a[r.clone()].try_into().expect("block") };
            let (jb, th, gl, ig, dl, dc) = (
                blk(j_tot),
                blk(theta),
                blk(g_leak),
                blk(inv_g_leak),
                blk(d_leak),
                blk(dt_over_c),
            );
            if LEAK_ONLY {
                for j in 0..BLOCK {
                    let v_inf = jb[j] * ig[j];
                    let v1 = v_inf + (vb[j] - v_inf) * dl[j];
                    vb[j] = v1;
                    hit |= (v1 >= th[j]) | bad(v1);
                }
            } else {
                // exp in three stages over the block: the arithmetic stages vectorise, the
                // table loads between them do not need to.
                let gb = blk(g_tot);
                let mut kk = [0i64; BLOCK];
                let mut rr = [0.0f64; BLOCK];
                for j in 0..BLOCK {
                    (kk[j], rr[j]) = fastexp::reduce(-gb[j] * dc[j]);
                }
                let mut tj = [0.0f64; BLOCK];
                for j in 0..BLOCK {
                    tj[j] = fastexp::table(kk[j]);
                }
                for j in 0..BLOCK {
                    // Where only the leak conducts, d is d_leak already (same argument), and
                    // 1/G is a constant.
                    let d = fastexp::finish(kk[j], rr[j], tj[j]);
                    let gt = gb[j];
                    let v_inf = if gt == gl[j] {
                        jb[j] * ig[j]
                    } else {
                        jb[j] / gt
                    };
                    let v1 = v_inf + (vb[j] - v_inf) * d;
                    vb[j] = v1;
                    hit |= (v1 >= th[j]) | bad(v1);
                }
            }
        }
        if hit {
            for i in r {
                if (v[i] >= theta[i]) | bad(v[i]) {
                    careful(i, v, until);
                }
            }
        }
    }
    for i in full..n {
        let gt = if LEAK_ONLY { 0.0 } else { g_tot[i] };
        let v1 = integrate::<LEAK_ONLY>(
            v[i],
            j_tot[i],
            gt,
            g_leak[i],
            inv_g_leak[i],
            d_leak[i],
            dt_over_c[i],
        );
        v[i] = v1;
        if (v1 >= theta[i]) | bad(v1) {
            careful(i, v, until);
        }
    }

    // Refractory neurons with reset are held at v_reset; those still refractory in the next
    // step stay listed, and this step's spikes with a refractory period join them.
    let refr = &mut k.refractory;
    let mut held = None;
    for &i in refr.iter() {
        let i = i as usize;
        v[i] = v_reset[i];
        if bad(v_reset[i]) {
            held = first(held, Some((i as u32, v_reset[i])));
        }
    }
    refr.retain(|&i| until[i as usize] > t + 1);
    for &NeuronId(i) in spikes.iter() {
        if ref_steps[i as usize] > 0 && (UNIFORM || flags[i as usize] & F_RESET != 0) {
            refr.push(i);
        }
    }
    first(diverged, held)
}

/// The membrane pass for networks with noise or accommodation: one neuron at a time, in index
/// order (the noise stream is drawn in that order).
fn membrane_general(k: &mut Kernel) -> Option<(u32, f64)> {
    let n = k.n;
    let mut diverged: Option<(u32, f64)> = None;
    let p = &k.p;
    let t = k.steps;
    let (v, theta, until) = (&mut k.v[..n], &mut k.theta[..n], &mut k.ref_until[..n]);
    let (g_tot, j_tot) = (&k.g_tot[..n], &k.j_tot[..n]);
    let leak_only = k.leak_only;
    let rng = &mut k.rng;
    let (spikes, spike_v) = (&mut k.spikes, &mut k.spike_v);
    for i in 0..n {
        let v0 = v[i];
        let gt = if leak_only { p.g_leak[i] } else { g_tot[i] };
        let mut jt = j_tot[i];
        let flags = p.flags[i];
        if flags & F_NOISE_WHITE != 0 {
            jt += p.noise_amp[i] * rng.normal();
        }
        let refractory = t < until[i];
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
        if flags & F_SPIKING != 0 && !refractory && v1 >= theta[i] {
            spikes.push(NeuronId(i as u32));
            until[i] = t + 1 + p.ref_steps[i] as u64;
            if flags & F_RESET != 0 {
                v1 = p.v_reset[i];
            }
            spike_v.push(v1);
            v1 = p.v_peak[i];
        }
        v[i] = v1;
    }
    diverged
}
