//! The LIF neuron under constant current: trajectory and interspike interval in closed form.

mod common;
use common::*;
use spinal_kernel::*;

/// T = t_ref + τ ln((R I + E_L − V_reset)/(R I + E_L − V_th)).
///
/// On a step grid a spike is seen at the first step end where v ≥ V_th, and the neuron is
/// released from reset on the grid, so the grid ISI is t_ref + ⌈T_free/dt⌉ dt. We choose I so
/// that the free run T_free = (M − ½) dt: the grid ISI is then exactly t_ref + M dt, with no
/// rounding ambiguity. Within the crossing step the exact crossing time follows from the
/// exact solution: t_c = t_k + τ ln((v∞ − v_k)/(v∞ − V_th)); t_c − t_release must equal
/// T − t_ref to 1e-9 relative.
#[test]
fn isi_matches_closed_form() {
    let dt = 1e-4;
    let (c, g, e_l, v_reset, v_th, t_ref) = (200e-12, 10e-9, -65e-3, -70e-3, -50e-3, 2e-3);
    let tau = c / g;
    let m = 150u64;
    let t_free = (m as f64 - 0.5) * dt;
    // Solve T_free = τ ln((v∞ − V_reset)/(v∞ − V_th)) for v∞ = E_L + R I.
    let q = (t_free / tau).exp();
    let v_inf = (q * v_th - v_reset) / (q - 1.0);
    let i = (v_inf - e_l) * g;
    let t_closed = t_ref + tau * ((v_inf - v_reset) / (v_inf - v_th)).ln();
    assert!(rel(t_closed, t_ref + t_free) < 1e-12);

    let mut s = net(dt);
    let mut nr = NeuronSpec::lif(c, g, e_l, v_reset, v_th, t_ref);
    nr.i_tonic = i;
    nr.v_init = v_reset;
    nr.v_peak = 0.03;
    s.neurons.push(nr);
    let mut k = Kernel::new(&s).unwrap();

    let ref_steps = (t_ref / dt).round() as u64;
    let mut spikes = Vec::new();
    let mut release_step = 0u64; // the neuron starts free at v_reset
    let mut v_prev = v_reset;
    let mut worst_traj = 0.0f64;
    let mut worst_cross = 0.0f64;
    for _ in 0..10_000 {
        k.step().unwrap();
        let n = k.steps();
        if k.spikes().is_empty() {
            let free = n.saturating_sub(release_step);
            if n > release_step {
                // Exact trajectory since release.
                let expect = v_inf + (v_reset - v_inf) * (-(free as f64) * dt / tau).exp();
                worst_traj = worst_traj.max(rel(k.voltage(NeuronId(0)) - v_inf, expect - v_inf));
            } else {
                assert_eq!(
                    k.voltage(NeuronId(0)),
                    v_reset,
                    "held during refractoriness"
                );
            }
            v_prev = k.voltage(NeuronId(0));
        } else {
            assert_eq!(
                k.voltage(NeuronId(0)),
                0.03,
                "v_peak reported on the spike step"
            );
            spikes.push(n);
            let t_k = (n - 1) as f64 * dt;
            let t_c = t_k + tau * ((v_inf - v_prev) / (v_inf - v_th)).ln();
            let t_release = release_step as f64 * dt;
            worst_cross = worst_cross.max(rel(t_ref + (t_c - t_release), t_closed));
            release_step = n + ref_steps;
            v_prev = v_reset;
        }
    }
    assert_eq!(spikes[0], m, "first spike after M free steps");
    for w in spikes.windows(2) {
        assert_eq!(w[1] - w[0], ref_steps + m, "grid ISI = t_ref + M dt");
    }
    assert!(spikes.len() >= 50, "{} spikes", spikes.len());
    assert!(worst_traj < 1e-11, "trajectory error {worst_traj:e}");
    assert!(worst_cross < 1e-9, "crossing-time error {worst_cross:e}");
    println!(
        "LIF: closed-form T = {t_closed} s, grid ISI = {} s, crossing error {worst_cross:e}",
        (ref_steps + m) as f64 * dt
    );
}

/// Without refractoriness or reset mode subtleties: a neuron below threshold relaxes to v∞
/// exactly, and a graded neuron never fires even far above its threshold.
#[test]
fn subthreshold_relaxation_and_graded_neuron() {
    let dt = 2e-4;
    let mut s = net(dt);
    let mut a = NeuronSpec::lif(1e-9, 50e-9, -60e-3, -60e-3, -40e-3, 0.0);
    a.i_tonic = 0.5e-9; // v∞ = −50 mV
    let mut b = a.clone();
    b.spiking = false;
    b.i_tonic = 5e-9; // v∞ = +40 mV, far above threshold
    s.neurons = vec![a, b];
    let mut k = Kernel::new(&s).unwrap();
    for n in 1..=2000u32 {
        k.step().unwrap();
        let d = (-(n as f64) * dt * 50e-9 / 1e-9).exp();
        // Absolute: 1e-15 V is ~150 ulp of the potentials, far below any model effect.
        assert!((k.voltage(NeuronId(0)) - (-50e-3 + (-60e-3 + 50e-3) * d)).abs() < 1e-15);
        assert!((k.voltage(NeuronId(1)) - (40e-3 + (-60e-3 - 40e-3) * d)).abs() < 1e-15);
        assert!(k.spikes().is_empty());
    }
}
