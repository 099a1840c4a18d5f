//! Spiking synapses: conductance time course, delay, PSP, plasticity.

mod common;
use common::*;
use spinal_kernel::*;

/// Neuron 0 fires once, in step 1 (it starts above threshold and is reset far below).
fn one_shot() -> NeuronSpec {
    let mut n = NeuronSpec::lif(1e-9, 50e-9, -70e-3, -70e-3, -50e-3, 2e-3);
    n.v_init = -40e-3;
    n
}

fn class(kind: SynKind, tau: f64, stp: Option<Stp>) -> SynClassSpec {
    SynClassSpec {
        kind,
        tau,
        stp,
        volt_dep: None,
    }
}

/// The conductance follows eq. 4 sampled at the step starts: zero until the delay has passed,
/// then g_max e^(−j dt/τ); the postsynaptic potential matches an independent step-by-step
/// exact solution of the linear membrane equation with that conductance held over each step.
#[test]
fn conductance_and_psp_time_course_with_exact_delay() {
    let dt = 1e-4;
    let (tau, g_max, e_syn, delay) = (5e-3, 20e-9, 0.0, 7u32);
    let (c, gl, el) = (1e-9, 50e-9, -65e-3);
    let mut s = net(dt);
    s.neurons = vec![one_shot(), passive(c, gl, el)];
    s.classes = vec![class(SynKind::Conductance { e_syn }, tau, None)];
    s.spiking = vec![SpikingSynSpec {
        pre: NeuronId(0),
        post: NeuronId(1),
        class: SynClassId(0),
        g_max,
        delay_steps: delay,
    }];
    let mut k = Kernel::new(&s).unwrap();
    k.step().unwrap();
    assert_eq!(k.spikes(), &[NeuronId(0)], "pre fires in step 1");
    let mut v = el;
    for n in 2..=400u64 {
        // The conductance held in step n: present from step 1 + 1 + delay on.
        let g_held = k.conductance(NeuronId(1), SynClassId(0));
        let j = n as i64 - 2 - delay as i64;
        let expect = if j < 0 {
            0.0
        } else {
            g_max * (-(j as f64) * dt / tau).exp()
        };
        assert!(
            rel(g_held, expect) < 1e-12,
            "step {n}: g {g_held:e} vs {expect:e}"
        );
        k.step().unwrap();
        // Independent exact update with g held over the step.
        let gt = gl + g_held;
        let v_inf = (gl * el + g_held * e_syn) / gt;
        v = v_inf + (v - v_inf) * (-gt * dt / c).exp();
        let got = k.voltage(NeuronId(1));
        assert!(
            rel(got - el, v - el) < 1e-10 || (v == el && got == el),
            "step {n}"
        );
        if j < 0 {
            assert_eq!(got, el, "no effect before the delay has passed");
        }
    }
    assert!(k.voltage(NeuronId(1)) > el);
}

/// A current synapse with the current held over each step converges, at first order in dt,
/// to the continuous PSP V(t) = E + R w τs/(τm − τs) (e^(−t/τm) − e^(−t/τs)).
#[test]
fn current_psp_converges_to_the_continuous_solution_at_first_order() {
    let (tau_s, w, c, gl, el) = (5e-3, 50e-12, 1e-9, 50e-9, -65e-3);
    let tau_m = c / gl;
    let max_err = |dt: f64| {
        let mut s = net(dt);
        s.neurons = vec![one_shot(), passive(c, gl, el)];
        s.classes = vec![class(SynKind::Current, tau_s, None)];
        s.spiking = vec![SpikingSynSpec {
            pre: NeuronId(0),
            post: NeuronId(1),
            class: SynClassId(0),
            g_max: w,
            delay_steps: 0,
        }];
        let mut k = Kernel::new(&s).unwrap();
        let mut worst = 0.0f64;
        let steps = (0.1 / dt).round() as u64;
        for _ in 0..steps {
            k.step().unwrap();
            // The current flows from the end of step 1 (t0 = dt).
            let t = k.time() - dt;
            let exact =
                w / gl * tau_s / (tau_m - tau_s) * ((-t / tau_m).exp() - (-t / tau_s).exp());
            worst = worst.max((k.voltage(NeuronId(1)) - el - exact).abs());
        }
        worst
    };
    let e1 = max_err(2e-4);
    let e2 = max_err(1e-4);
    let e3 = max_err(0.5e-4);
    let (r1, r2) = (e1 / e2, e2 / e3);
    assert!(
        (1.9..2.1).contains(&r1) && (1.9..2.1).contains(&r2),
        "ratios {r1} {r2}"
    );
    // And it is small: peak PSP ≈ 0.24 mV, error at dt = 0.1 ms ≈ 1 %.
    assert!(e2 < 5e-6, "error {e2:e}");
}

/// Transmission of the n-th spike of a regular train, period P: with r = e^(−P/τ_rec),
/// multiplicative: x_{n+1} = 1 + (f x_n − 1) r, so x_n = x* + (1 − x*)(r f)^(n−1),
/// x* = (1 − r)/(1 − r f); additive: x_{n+1} = 1 + (x_n + f − 2) r, i.e.
/// x_{n+1} = r x_n + (f − 1) r + 1 − r, so x_n = x* + (1 − x*) r^(n−1), x* = 1 + (f − 1) r/(1 − r).
#[test]
fn stp_transmission_follows_the_closed_form() {
    for (mode, f) in [
        (StpMode::Multiplicative, 0.8),
        (StpMode::Multiplicative, 1.5),
        (StpMode::Additive, 0.9),
        (StpMode::Additive, 1.2),
    ] {
        let dt = 1e-4;
        let (tau_rec, g_max, tau_syn) = (0.1, 10e-9, 1e-3);
        // Pre fires regularly: LIF with T_free = 79.5 steps → grid ISI 20 + 80 = 100 steps.
        let (c, g, el, th, tref): (f64, f64, f64, f64, f64) =
            (200e-12, 10e-9, -70e-3, -50e-3, 2e-3);
        let q = ((79.5 * dt) / (c / g)).exp();
        let v_inf = (q * th - el) / (q - 1.0);
        let mut pre = NeuronSpec::lif(c, g, el, el, th, tref);
        pre.i_tonic = (v_inf - el) * g;
        let mut s = net(dt);
        s.neurons = vec![pre, passive(1e-9, 50e-9, -65e-3)];
        s.classes = vec![class(
            SynKind::Conductance { e_syn: -80e-3 },
            tau_syn,
            Some(Stp {
                factor: f,
                tau: tau_rec,
                mode,
            }),
        )];
        s.spiking = vec![SpikingSynSpec {
            pre: NeuronId(0),
            post: NeuronId(1),
            class: SynClassId(0),
            g_max,
            delay_steps: 0,
        }];
        let decay = (-dt / tau_syn).exp();
        let period = 100.0 * dt;
        let r = (-period / tau_rec).exp();
        for enabled in [true, false] {
            let mut k = Kernel::new(&s).unwrap();
            k.set_stp_enabled(enabled);
            let mut amps = Vec::new();
            let mut spike_steps = Vec::new();
            for _ in 0..3000 {
                let before = k.conductance(NeuronId(1), SynClassId(0));
                k.step().unwrap();
                let after = k.conductance(NeuronId(1), SynClassId(0));
                if !k.spikes().is_empty() {
                    amps.push((after - before * decay) / g_max);
                    spike_steps.push(k.steps());
                }
            }
            assert!(amps.len() >= 25);
            assert!(spike_steps.windows(2).all(|w| w[1] - w[0] == 100));
            for (i, &a) in amps.iter().enumerate() {
                let expect = if !enabled {
                    1.0
                } else {
                    match mode {
                        StpMode::Multiplicative => {
                            let xs = (1.0 - r) / (1.0 - r * f);
                            xs + (1.0 - xs) * (r * f).powi(i as i32)
                        }
                        StpMode::Additive => {
                            let xs = 1.0 + (f - 1.0) * r / (1.0 - r);
                            xs + (1.0 - xs) * r.powi(i as i32)
                        }
                    }
                };
                assert!(
                    rel(a, expect) < 1e-9,
                    "{mode:?} f {f} spike {i}: {a} vs {expect}"
                );
            }
        }
    }
}

/// Increments of one class onto one neuron pool (add), and a delay longer than the ring
/// needs for the other synapse still arrives on time.
#[test]
fn pooling_and_mixed_delays() {
    let dt = 1e-4;
    let mut s = net(dt);
    s.neurons = vec![one_shot(), one_shot(), passive(1e-9, 50e-9, -65e-3)];
    s.classes = vec![class(SynKind::Conductance { e_syn: 0.0 }, 2e-3, None)];
    for (pre, d, g) in [(0, 3, 1e-9), (1, 3, 2e-9), (1, 12, 4e-9)] {
        s.spiking.push(SpikingSynSpec {
            pre: NeuronId(pre),
            post: NeuronId(2),
            class: SynClassId(0),
            g_max: g,
            delay_steps: d,
        });
    }
    let mut k = Kernel::new(&s).unwrap();
    let decay = (-dt / 2e-3f64).exp();
    let mut expect = 0.0;
    for n in 1..=30u64 {
        k.step().unwrap();
        expect *= decay;
        if n == 4 {
            expect += 3e-9;
        }
        if n == 13 {
            expect += 4e-9;
        }
        assert!(
            rel(k.conductance(NeuronId(2), SynClassId(0)), expect) < 1e-12,
            "step {n}"
        );
    }
}
