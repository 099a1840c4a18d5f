//! The half-centre oscillator of the measured starting point (shared/reference/
//! hco-starting-point.md): two LIF neurons, reciprocal depressing inhibition.

mod common;
use common::*;
use spinal_kernel::*;

fn hco_spec(depression: bool) -> NetworkSpec {
    let mut s = net(1e-4);
    let mut n = NeuronSpec::lif(10e-9, 1e-6, -60e-3, -60e-3, -50e-3, 2e-3);
    n.i_tonic = 15e-9;
    let mut a = n.clone();
    a.v_init = -55e-3; // 5 mV above the other
    s.neurons = vec![a, n];
    s.classes = vec![SynClassSpec {
        kind: SynKind::Conductance { e_syn: -80e-3 },
        tau: 10e-3,
        stp: depression.then_some(Stp {
            factor: 0.95,
            tau: 1.0,
            mode: StpMode::Multiplicative,
        }),
        volt_dep: None,
    }];
    for (pre, post) in [(0, 1), (1, 0)] {
        s.spiking.push(SpikingSynSpec {
            pre: NeuronId(pre),
            post: NeuronId(post),
            class: SynClassId(0),
            g_max: 1e-6,
            delay_steps: 0,
        });
    }
    s
}

/// Spike times of both neurons over `seconds`.
fn run(k: &mut Kernel, seconds: f64) -> [Vec<f64>; 2] {
    let mut out = [Vec::new(), Vec::new()];
    let steps = (seconds / k.dt()).round() as u64;
    for _ in 0..steps {
        k.step().unwrap();
        for &NeuronId(i) in k.spikes() {
            out[i as usize].push(k.time());
        }
    }
    out
}

/// Burst onsets: spikes preceded by a silence of more than 100 ms in the same neuron's train
/// (in a burst the interspike interval is ~13 ms; between bursts it is the other neuron's
/// burst, ~0.4 s).
fn onsets(train: &[f64]) -> Vec<f64> {
    let mut prev = f64::NEG_INFINITY;
    let mut out = Vec::new();
    for &t in train {
        if t - prev > 0.1 {
            out.push(t);
        }
        prev = t;
    }
    out
}

#[test]
fn bursts_alternate_with_a_stable_period_and_without_depression_one_wins() {
    let mut k = Kernel::new(&hco_spec(true)).unwrap();
    let trains = run(&mut k, 10.0);
    // Skip the first second, as the reference measurement does.
    let on: Vec<f64> = onsets(&trains[0])
        .into_iter()
        .filter(|&t| t >= 1.0)
        .collect();
    let on_b: Vec<f64> = onsets(&trains[1])
        .into_iter()
        .filter(|&t| t >= 1.0)
        .collect();
    let periods: Vec<f64> = on.windows(2).map(|w| w[1] - w[0]).collect();
    assert!(
        periods.len() >= 4,
        "only {} cycles after 1 s",
        periods.len()
    );
    let mean = periods.iter().sum::<f64>() / periods.len() as f64;
    let sd =
        (periods.iter().map(|p| (p - mean).powi(2)).sum::<f64>() / periods.len() as f64).sqrt();
    let cv = sd / mean;
    // Bursts, not spike-by-spike alternation: several spikes per burst.
    let spikes_after = trains[0].iter().filter(|&&t| t >= 1.0).count();
    let per_burst = spikes_after as f64 / on.len() as f64;
    println!(
        "HCO: period {mean:.4} s (CV {cv:.4}) over {} cycles, {per_burst:.1} spikes per burst, \
         {} / {} spikes",
        periods.len(),
        trains[0].len(),
        trains[1].len()
    );
    assert!(cv < 0.1, "CV {cv}");
    assert!(per_burst >= 3.0, "{per_burst} spikes per burst");
    assert!((0.3..3.0).contains(&mean), "period {mean}");
    // In turn: between two onsets of A there is exactly one onset of B.
    for w in on.windows(2) {
        let b_between = on_b.iter().filter(|&&t| t > w[0] && t < w[1]).count();
        assert_eq!(b_between, 1, "between {} and {}", w[0], w[1]);
    }

    let mut k = Kernel::new(&hco_spec(false)).unwrap();
    let trains = run(&mut k, 10.0);
    let late: Vec<usize> = trains
        .iter()
        .map(|t| t.iter().filter(|&&x| x >= 1.0).count())
        .collect();
    println!("HCO without depression: spikes after 1 s: {late:?}");
    assert!(
        (late[0] == 0) != (late[1] == 0),
        "exactly one neuron fires for good: {late:?}"
    );
    // The same with depression present but switched off.
    let mut k = Kernel::new(&hco_spec(true)).unwrap();
    k.set_stp_enabled(false);
    let off = run(&mut k, 10.0);
    assert_eq!(off, trains);
}
