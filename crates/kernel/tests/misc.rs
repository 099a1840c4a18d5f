//! Divergence, graded and electrical synapses, AnimatLab mode, validation, inputs, noise.

mod common;
use common::*;
use spinal_kernel::*;

#[test]
fn divergence_names_the_neuron_and_time() {
    let dt = 1e-4;
    let mut s = net(dt);
    let mut wild = passive(10e-9, 1e-6, -60e-3);
    wild.i_tonic = 10e-6; // v∞ = 9.94 V
    s.neurons = vec![passive(10e-9, 1e-6, -60e-3), wild];
    let mut k = Kernel::new(&s).unwrap();
    let v_inf: f64 = -60e-3 + 10.0;
    let d = (-dt * 1e-6 / 10e-9f64).exp();
    // First n with v_n = v∞ + (v0 − v∞) dⁿ > 1 V.
    let n = ((v_inf - 1.0) / (v_inf + 60e-3)).ln() / d.ln();
    let expect_step = n.ceil() as u64;
    let err = loop {
        match k.step() {
            Ok(()) => assert!(k.steps() < 10_000, "no divergence"),
            Err(e) => break e,
        }
    };
    assert_eq!(err.neuron, NeuronId(1));
    assert_eq!(k.steps(), expect_step);
    assert!(rel(err.time_s, expect_step as f64 * dt) < 1e-15);
    assert!(err.v > 1.0);
    assert!(err.to_string().contains("neuron 1"));

    // A NaN sensor value diverges at the next step.
    let mut s = net(dt);
    s.neurons = vec![passive(10e-9, 1e-6, -60e-3)];
    s.inputs = vec![InputSpec {
        neuron: NeuronId(0),
        source: spinal_kernel::InputSource::Caller,
        transfer: Transfer::Linear {
            gain: 1e-9,
            offset: 0.0,
        },
    }];
    let mut k = Kernel::new(&s).unwrap();
    k.step().unwrap();
    k.set_input(InputId(0), f64::NAN);
    let e = k.step().unwrap_err();
    assert_eq!((e.neuron, k.steps()), (NeuronId(0), 2));
    assert!(e.v.is_nan());
}

fn one_step_v(v0: f64, c: f64, g: f64, j: f64, dt: f64) -> f64 {
    let v_inf = j / g;
    v_inf + (v0 - v_inf) * (-g * dt / c).exp()
}

#[test]
fn graded_synapse_matches_hand_computation() {
    let dt = 1e-4;
    let (c, gl) = (1e-9, 50e-9);
    for (v_pre, frac) in [(-60e-3, 0.0), (-45e-3, 0.25), (-40e-3, 0.5), (-10e-3, 1.0)] {
        let mut s = net(dt);
        let mut pre = passive(c, gl, v_pre);
        pre.v_init = v_pre;
        s.neurons = vec![pre, passive(c, gl, -60e-3)];
        s.graded = vec![GradedSynSpec {
            pre: NeuronId(0),
            post: NeuronId(1),
            e_syn: -90e-3,
            g_max: 30e-9,
            v_lo: -50e-3,
            v_hi: -30e-3,
            i_max: 0.0,
        }];
        let mut k = Kernel::new(&s).unwrap();
        k.step().unwrap();
        let g = 30e-9 * frac;
        let expect = one_step_v(-60e-3, c, gl + g, gl * -60e-3 + g * -90e-3, dt);
        assert!(rel(k.voltage(NeuronId(1)), expect) < 1e-14, "v_pre {v_pre}");
        assert_eq!(
            k.voltage(NeuronId(0)),
            v_pre,
            "the presynaptic side is unaffected"
        );
    }
}

/// With no conductance and a current `i_max`, a graded synapse injects `i_max` times its
/// transmission whatever the target's potential (AnimatLab's firing-rate synapse).
#[test]
fn a_current_graded_synapse_injects_the_same_current_at_any_target_potential() {
    let dt = 1e-4;
    let (c, gl) = (1e-9, 50e-9);
    for (v_pre, frac) in [(-60e-3, 0.0), (-45e-3, 0.25), (-10e-3, 1.0)] {
        for v_post in [-90e-3, -60e-3, 0.0] {
            let mut s = net(dt);
            let mut pre = passive(c, gl, v_pre);
            pre.v_init = v_pre;
            let mut post = passive(c, gl, -60e-3);
            post.v_init = v_post;
            s.neurons = vec![pre, post];
            s.graded = vec![GradedSynSpec {
                pre: NeuronId(0),
                post: NeuronId(1),
                e_syn: 0.0,
                g_max: 0.0,
                v_lo: -50e-3,
                v_hi: -30e-3,
                i_max: -3e-9,
            }];
            let mut k = Kernel::new(&s).unwrap();
            k.step().unwrap();
            let expect = one_step_v(v_post, c, gl, gl * -60e-3 + frac * -3e-9, dt);
            assert!(
                rel(k.voltage(NeuronId(1)), expect) < 1e-14,
                "v_pre {v_pre} v_post {v_post}"
            );
        }
    }
}

#[test]
fn electrical_synapse_matches_hand_computation() {
    let dt = 1e-4;
    let (c, gl) = (1e-9, 50e-9);
    let (g_lo, g_hi, on, sat) = (10e-9, 30e-9, 10e-3, 30e-3);
    // (v_a, v_b, expected g): below turn-on, halfway, saturated; and a non-rectifying junction.
    for (va, vb, g_expect, rectifying) in [
        (-60e-3, -65e-3, g_lo, true),
        (-40e-3, -60e-3, 20e-9, true),
        (-20e-3, -60e-3, g_hi, true),
        (-20e-3, -60e-3, g_lo, false),
    ] {
        let mut s = net(dt);
        let mut a = passive(c, gl, -60e-3);
        a.v_init = va;
        let mut b = passive(c, gl, -60e-3);
        b.v_init = vb;
        s.neurons = vec![a, b];
        s.electrical = vec![ElectricalSynSpec {
            a: NeuronId(0),
            b: NeuronId(1),
            g_lo,
            g_hi: if rectifying { g_hi } else { g_lo },
            v_turn_on: on,
            v_saturate: sat,
        }];
        let mut k = Kernel::new(&s).unwrap();
        k.step().unwrap();
        let ea = one_step_v(va, c, gl + g_expect, gl * -60e-3 + g_expect * vb, dt);
        let eb = one_step_v(vb, c, gl + g_expect, gl * -60e-3 + g_expect * va, dt);
        assert!(
            rel(k.voltage(NeuronId(0)), ea) < 1e-14,
            "a, j = {}",
            va - vb
        );
        assert!(
            rel(k.voltage(NeuronId(1)), eb) < 1e-14,
            "b, j = {}",
            va - vb
        );
    }
}

/// AnimatLab mode: no reset, AHP repolarisation, accommodation, refractory blocking.
#[test]
fn animatlab_mode_neuron() {
    let dt = 2e-4;
    let make = |acc: bool| {
        let mut s = net(dt);
        let mut n = NeuronSpec::lif(10e-9, 1e-6, -60e-3, -60e-3, -50e-3, 2e-3);
        n.reset = false;
        n.v_peak = 20e-3;
        n.i_tonic = 20e-9; // v∞ = −40 mV without the AHP
        n.ahp = Some(Ahp {
            g: 2e-6,
            tau: 5e-3,
            e: -70e-3,
        });
        if acc {
            n.accommodation = Some(Accommodation {
                tau: 50e-3,
                rel: 0.5,
            });
        }
        s.neurons = vec![n];
        Kernel::new(&s).unwrap()
    };
    let run = |k: &mut Kernel| {
        let mut spikes = Vec::new();
        let mut v_min_between = Vec::new();
        let mut v_min = f64::INFINITY;
        let mut v_prev = -60e-3;
        let mut th_prev = -50e-3;
        for _ in 0..5000 {
            k.step().unwrap();
            let v = k.voltage(NeuronId(0));
            if k.spikes().is_empty() {
                v_min = v_min.min(v);
            } else {
                assert_eq!(v, 20e-3, "v_peak on the spike step");
                assert!(v_prev < th_prev, "spikes need a new threshold crossing");
                spikes.push(k.steps());
                v_min_between.push(v_min);
                v_min = f64::INFINITY;
            }
            v_prev = v;
            th_prev = k.threshold(NeuronId(0));
        }
        (spikes, v_min_between)
    };
    let (plain, mins) = run(&mut make(false));
    assert!(plain.len() > 10, "{} spikes", plain.len());
    // Without reset the AHP must take v below threshold between spikes, and far below rest
    // of the threshold: to within a few mV of the AHP reversal side.
    assert!(mins[1..].iter().all(|&m| m < -50e-3), "{mins:?}");
    let isi: Vec<u64> = plain.windows(2).map(|w| w[1] - w[0]).collect();
    assert!(isi.iter().all(|&d| d > 10), "refractory 10 steps: {isi:?}");
    let (adapted, _) = run(&mut make(true));
    assert!(
        adapted.len() < plain.len(),
        "accommodation slows firing: {} vs {}",
        adapted.len(),
        plain.len()
    );

    // Accommodation formula after one step: θ = θ0 + rel E + (θ − θ0 − rel E) e^(−dt/τ).
    let mut k = make(true);
    k.step().unwrap();
    let v1 = k.voltage(NeuronId(0));
    let e = 0.5 * (v1 + 60e-3);
    let expect = -50e-3 + e + (0.0 - e) * (-dt / 50e-3f64).exp();
    assert!(rel(k.threshold(NeuronId(0)), expect) < 1e-13);
}

/// The Ca current's first two steps against the AnimatLab formulas computed by hand.
#[test]
fn ca_current_matches_hand_computation() {
    let dt = 1e-4;
    let (c, gl, el) = (10e-9, 1e-6, -60e-3);
    let ca = CaCurrent {
        g_max: 1e-6,
        e: 50e-3,
        m_mid: -40e-3,
        m_slope: 45.81,
        m_tau: 2e-3,
        h_mid: -60e-3,
        h_slope: -45.81,
        h_tau: 0.581,
        m_init: 0.0945,
        h_init: 0.0208,
    };
    let mut n = passive(c, gl, el);
    n.v_init = el + 7.408e-3;
    n.ca = Some(ca);
    let mut s = net(dt);
    s.neurons = vec![n];
    let mut k = Kernel::new(&s).unwrap();
    let (mut v, mut m, mut h) = (el + 7.408e-3, ca.m_init, ca.h_init);
    for step in 0..2 {
        let g = ca.g_max * m * h;
        let v_new = one_step_v(v, c, gl + g, gl * el + g * ca.e, dt);
        let z = (-ca.m_slope * (v - ca.m_mid)).exp();
        let mi = 1.0 / (1.0 + z);
        m = mi + (m - mi) * (-dt / (mi * z.sqrt() * ca.m_tau)).exp();
        let z = 0.5 * (-ca.h_slope * (v - ca.h_mid)).exp();
        let hi = 1.0 / (1.0 + z);
        h = hi + (h - hi) * (-dt / (hi * z.sqrt() * ca.h_tau)).exp();
        v = v_new;
        k.step().unwrap();
        assert!(rel(k.voltage(NeuronId(0)), v) < 1e-14, "step {step}");
    }
}

#[test]
fn voltage_dependence_scales_the_pool() {
    let dt = 1e-4;
    let mut s = net(dt);
    let mut pre = NeuronSpec::lif(1e-9, 50e-9, -70e-3, -70e-3, -50e-3, 2e-3);
    pre.v_init = -40e-3;
    let mut post = passive(1e-9, 50e-9, -40e-3);
    post.v_init = -40e-3;
    s.neurons = vec![pre, post];
    s.classes = vec![SynClassSpec {
        kind: SynKind::Conductance { e_syn: 0.0 },
        tau: 50e-3,
        stp: None,
        volt_dep: Some(VoltDep {
            max_rel: 3.0,
            v_thresh: -60e-3,
            v_sat: -20e-3,
        }),
    }];
    s.spiking = vec![SpikingSynSpec {
        pre: NeuronId(0),
        post: NeuronId(1),
        class: SynClassId(0),
        g_max: 10e-9,
        delay_steps: 0,
    }];
    let mut k = Kernel::new(&s).unwrap();
    k.step().unwrap();
    let v0 = k.voltage(NeuronId(1));
    assert_eq!(v0, -40e-3, "no conductance yet: stays at rest");
    let g = k.conductance(NeuronId(1), SynClassId(0));
    k.step().unwrap();
    // v = −40 mV is halfway from −60 to −20: factor 1 + 3 · 0.5.
    let ge = g * 2.5;
    let expect = one_step_v(v0, 1e-9, 50e-9 + ge, 50e-9 * -40e-3, dt);
    assert!(rel(k.voltage(NeuronId(1)), expect) < 1e-14);
}

#[test]
fn inputs_transfer_and_sum() {
    let dt = 1e-4;
    let mut s = net(dt);
    s.neurons = vec![passive(1e-9, 50e-9, -60e-3)];
    let t = [
        Transfer::Linear {
            gain: 2e-9,
            offset: 1e-9,
        },
        Transfer::Sigmoid {
            max: 4e-9,
            mid: 1.0,
            slope: 3.0,
        },
        Transfer::Window {
            lo: 0.2,
            hi: 0.4,
            gain: 5e-9,
        },
    ];
    s.inputs = t
        .iter()
        .map(|&transfer| InputSpec {
            neuron: NeuronId(0),
            source: spinal_kernel::InputSource::Caller,
            transfer,
        })
        .collect();
    s.outputs = vec![OutputSpec {
        neuron: NeuronId(0),
    }];
    let mut k = Kernel::new(&s).unwrap();
    k.set_input(InputId(0), 0.5);
    k.set_input(InputId(1), 1.0);
    k.set_input(InputId(2), 0.3);
    assert!(rel(k.input_current(InputId(0)), 2e-9) < 1e-15);
    assert!(rel(k.input_current(InputId(1)), 2e-9) < 1e-15);
    assert_eq!(k.input_current(InputId(2)), 5e-9);
    k.step().unwrap();
    let expect = one_step_v(-60e-3, 1e-9, 50e-9, 50e-9 * -60e-3 + 9e-9, dt);
    assert!(rel(k.output(OutputId(0)), expect) < 1e-14);
    k.set_input(InputId(2), 0.5); // outside the window
    assert_eq!(k.input_current(InputId(2)), 0.0);
}

#[test]
fn noise_is_deterministic_and_reset_repeats_the_run() {
    let mut s = net(1e-4);
    for noise in [
        Noise::UniformVoltage { width: 2e-3 },
        Noise::WhiteCurrent {
            sigma: 1e-9 * 1e-3f64.sqrt(),
        },
    ] {
        let mut n = NeuronSpec::lif(1e-9, 50e-9, -60e-3, -60e-3, -50e-3, 2e-3);
        n.i_tonic = 0.45e-9;
        n.noise = noise;
        s.neurons.push(n);
    }
    let trace = |k: &mut Kernel| {
        (0..5000)
            .map(|_| {
                k.step().unwrap();
                k.voltages().to_vec()
            })
            .collect::<Vec<_>>()
    };
    let mut k = Kernel::new(&s).unwrap();
    let a = trace(&mut k);
    k.reset();
    let b = trace(&mut k);
    assert_eq!(a, b);
    s.seed = 2;
    let c = trace(&mut Kernel::new(&s).unwrap());
    assert_ne!(a, c);
    // The noise does move the potential: s.d. over the run well above rounding.
    let m: f64 = a.iter().map(|v| v[0]).sum::<f64>() / a.len() as f64;
    let sd = (a.iter().map(|v| (v[0] - m).powi(2)).sum::<f64>() / a.len() as f64).sqrt();
    assert!(sd > 1e-4, "sd {sd}");
}

#[test]
fn bad_specs_are_refused_with_the_place() {
    let good = {
        let mut s = net(1e-4);
        s.neurons = vec![passive(1e-9, 50e-9, -60e-3), passive(1e-9, 50e-9, -60e-3)];
        s.classes = vec![SynClassSpec {
            kind: SynKind::Conductance { e_syn: 0.0 },
            tau: 5e-3,
            stp: None,
            volt_dep: None,
        }];
        s.spiking = vec![SpikingSynSpec {
            pre: NeuronId(0),
            post: NeuronId(1),
            class: SynClassId(0),
            g_max: 1e-9,
            delay_steps: 3,
        }];
        s
    };
    assert!(Kernel::new(&good).is_ok());
    type Mutation = Box<dyn Fn(&mut NetworkSpec)>;
    let cases: Vec<(Mutation, Entity, &str)> = vec![
        (Box::new(|s| s.dt = 0.0), Entity::Network, "dt"),
        (Box::new(|s| s.neurons[1].c = -1.0), Entity::Neuron(1), "c"),
        (
            Box::new(|s| s.neurons[0].v_th = f64::NAN),
            Entity::Neuron(0),
            "v_th",
        ),
        (
            Box::new(|s| {
                s.neurons[0].ahp = Some(Ahp {
                    g: 1e-9,
                    tau: 0.0,
                    e: -0.07,
                })
            }),
            Entity::Neuron(0),
            "ahp.tau",
        ),
        (
            Box::new(|s| s.classes[0].tau = 0.0),
            Entity::Class(0),
            "tau",
        ),
        (
            Box::new(|s| s.spiking[0].post = NeuronId(2)),
            Entity::Spiking(0),
            "post",
        ),
        (
            Box::new(|s| s.spiking[0].class = SynClassId(1)),
            Entity::Spiking(0),
            "class",
        ),
        (
            Box::new(|s| s.spiking[0].g_max = -1e-9),
            Entity::Spiking(0),
            "g_max",
        ),
        (
            Box::new(|s| s.spiking[0].delay_steps = 70_000),
            Entity::Spiking(0),
            "delay_steps",
        ),
        (
            Box::new(|s| {
                s.outputs.push(OutputSpec {
                    neuron: NeuronId(9),
                })
            }),
            Entity::Output(0),
            "neuron",
        ),
        (
            Box::new(|s| {
                s.graded.push(GradedSynSpec {
                    pre: NeuronId(0),
                    post: NeuronId(1),
                    e_syn: 0.0,
                    g_max: 1e-9,
                    v_lo: -0.05,
                    v_hi: -0.05,
                    i_max: 0.0,
                })
            }),
            Entity::Graded(0),
            "v_hi",
        ),
    ];
    for (i, (mutate, entity, field)) in cases.iter().enumerate() {
        let mut s = good.clone();
        mutate(&mut s);
        let e = Kernel::new(&s).expect_err(&format!("case {i} accepted"));
        assert_eq!((e.entity, e.field), (*entity, *field), "case {i}: {e}");
        assert!(!e.to_string().is_empty());
    }
}

#[test]
fn spec_round_trips_through_json() {
    let s = spinal_kernel::bench_networks::controller_network();
    let text = serde_json::to_string(&s).unwrap();
    let back: NetworkSpec = serde_json::from_str(&text).unwrap();
    assert_eq!(s, back);
}

/// A clock input reads the time at the start of each step: a `window` transfer is a current
/// pulse on exactly the steps whose start lies in it, and a reset starts the clock again.
#[test]
fn a_clock_input_is_a_pulse_on_the_steps_inside_its_window() {
    let dt = 1e-4;
    let mut s = net(dt);
    s.neurons = vec![passive(10e-9, 1e-6, -60e-3)];
    s.inputs = vec![InputSpec {
        neuron: NeuronId(0),
        source: spinal_kernel::InputSource::Clock,
        transfer: Transfer::Window {
            lo: 0.95e-3,
            hi: 2.05e-3,
            gain: 5e-9,
        },
    }];
    let mut k = Kernel::new(&s).unwrap();
    let on = |k: &mut Kernel| -> Vec<u64> {
        (0..40u64)
            .filter(|_| {
                k.step().unwrap();
                k.input_current(InputId(0)) > 0.0
            })
            .collect()
    };
    assert_eq!(on(&mut k), (10..=20).collect::<Vec<u64>>());
    // The membrane moved only while the pulse was on: at rest before it, above rest after.
    k.reset();
    for _ in 0..10 {
        k.step().unwrap();
    }
    assert_eq!(k.voltage(NeuronId(0)), -60e-3);
    for _ in 10..21 {
        k.step().unwrap();
    }
    assert!(k.voltage(NeuronId(0)) > -60e-3 + 1e-4);
    k.reset();
    assert_eq!(on(&mut k), (10..=20).collect::<Vec<u64>>());
}

/// `pulses` of the clock: on during the first `width` of every `period` from `lo`, within
/// `[lo, hi]`. Steps of 0.1 ms; a train from 1 ms to 5.5 ms, 2 ms period, 0.5 ms pulses (the
/// edges placed between steps, away from rounding): on at steps 10..=14, 30..=34, 50..=54.
#[test]
fn a_clock_pulse_train_is_on_the_first_width_of_every_period() {
    let dt = 1e-4;
    let mut s = net(dt);
    s.neurons = vec![passive(10e-9, 1e-6, -60e-3)];
    let train = |width: f64| Transfer::Pulses {
        lo: 0.95e-3,
        hi: 5.45e-3,
        period: 2e-3,
        width,
        gain: 5e-9,
    };
    s.inputs = vec![InputSpec {
        neuron: NeuronId(0),
        source: spinal_kernel::InputSource::Clock,
        transfer: train(0.5e-3),
    }];
    let mut k = Kernel::new(&s).unwrap();
    let on: Vec<u64> = (0..80u64)
        .filter(|_| {
            k.step().unwrap();
            k.input_current(InputId(0)) > 0.0
        })
        .collect();
    let want: Vec<u64> = [10..=14, 30..=34, 50..=54].into_iter().flatten().collect();
    assert_eq!(on, want);
    // A width past the period, no width, or no period, is refused.
    let no_period = Transfer::Pulses {
        lo: 0.0,
        hi: 1.0,
        period: 0.0,
        width: 0.0,
        gain: 1e-9,
    };
    for bad in [train(2.5e-3), train(0.0), no_period] {
        s.inputs[0].transfer = bad;
        assert!(Kernel::new(&s).is_err(), "{bad:?}");
    }
}
