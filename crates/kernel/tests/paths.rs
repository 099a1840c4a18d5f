//! The step's specialised paths (networks without noise or accommodation; current-only
//! networks; uniform spiking-with-reset populations) give the general path's results bit for
//! bit. A zero accommodation (`rel = 0`) leaves θ at θ0 exactly but sends the whole network
//! down the general, one-neuron-at-a-time path, so the two runs must agree exactly.

use spinal_kernel::bench_networks::{
    controller_network, random_network, random_network_conductance,
};
use spinal_kernel::*;

/// The same network, forced onto the general path.
fn general(spec: &NetworkSpec) -> NetworkSpec {
    let mut s = spec.clone();
    s.neurons[0].accommodation = Some(Accommodation {
        tau: 0.01,
        rel: 0.0,
    });
    s
}

/// Every reported potential (as bits), every spike (step, neuron), and the divergence
/// (neuron, potential bits) that ended the run, if one did.
type Trace = (Vec<u64>, Vec<(u64, u32)>, Option<(u32, u64)>);

/// Runs `steps` steps with a sensor pattern on the inputs; stops at the first divergence.
fn run(spec: &NetworkSpec, steps: u64) -> Trace {
    let mut k = Kernel::new(spec).expect("valid spec");
    let mut vs = Vec::new();
    let mut spikes = Vec::new();
    for t in 0..steps {
        for i in 0..spec.inputs.len() {
            k.set_input(InputId(i as u32), ((t * 7 + i as u64 * 131) % 400) as f64);
        }
        if let Err(e) = k.step() {
            return (vs, spikes, Some((e.neuron.0, e.v.to_bits())));
        }
        vs.extend(k.voltages().iter().map(|v| v.to_bits()));
        spikes.extend(k.spikes().iter().map(|s| (t, s.0)));
    }
    (vs, spikes, None)
}

fn same(spec: &NetworkSpec, steps: u64) -> usize {
    let (a, sa, da) = run(spec, steps);
    let (b, sb, db) = run(&general(spec), steps);
    assert_eq!(da, db, "divergence");
    assert_eq!(sa, sb, "spikes");
    assert!(a == b, "potentials differ");
    sa.len()
}

#[test]
fn controller() {
    assert!(same(&controller_network(), 5_000) > 50);
}

#[test]
fn current_network() {
    assert!(same(&random_network(300, 30, 2), 3_000) > 300);
}

#[test]
fn conductance_network_with_mixed_neurons() {
    let mut spec = random_network_conductance(300, 30, 5);
    spec.classes[0].volt_dep = Some(VoltDep {
        max_rel: 0.5,
        v_thresh: -60e-3,
        v_sat: -50e-3,
    });
    for (i, n) in spec.neurons.iter_mut().enumerate() {
        match i % 7 {
            // AnimatLab-style: no reset, v_peak reported, refractory only blocks firing.
            1 => {
                n.reset = false;
                n.v_peak = 20e-3;
            }
            2 => n.spiking = false,
            3 => n.t_ref = 0.0,
            // Heterogeneous parameters (no shared θ0, g_leak, C).
            4 => {
                n.g_leak *= 1.3;
                n.c *= 0.9;
                n.v_th += 1e-3;
            }
            _ => {}
        }
    }
    assert!(same(&spec, 3_000) > 300);
}

#[test]
fn current_network_with_mixed_neurons() {
    // Shared parameters, but not every neuron spikes with reset.
    let mut spec = random_network(301, 30, 6);
    for (i, n) in spec.neurons.iter_mut().enumerate() {
        match i % 5 {
            1 => {
                n.reset = false;
                n.v_peak = 20e-3;
            }
            2 => n.spiking = false,
            3 => n.t_ref = 0.0,
            _ => {}
        }
    }
    assert!(same(&spec, 3_000) > 300);
}

#[test]
fn current_network_heterogeneous() {
    let mut spec = random_network(300, 30, 8);
    for n in spec.neurons.iter_mut().step_by(5) {
        n.g_leak *= 0.8;
        n.v_th -= 2e-3;
    }
    assert!(same(&spec, 3_000) > 300);
}

#[test]
fn network_with_ahp() {
    let mut spec = random_network(200, 20, 9);
    for n in spec.neurons.iter_mut().step_by(3) {
        n.ahp = Some(Ahp {
            g: 2e-9,
            tau: 20e-3,
            e: -80e-3,
        });
    }
    assert!(same(&spec, 3_000) > 100);
}

#[test]
fn divergence_names_the_same_neuron() {
    let mut spec = random_network(100, 10, 4);
    for i in [37, 61] {
        spec.neurons[i].i_tonic = 1.0;
    }
    let (_, _, d) = run(&spec, 10);
    assert_eq!(d.map(|d| d.0), Some(37));
    same(&spec, 10);
}

#[test]
fn every_tail_length_of_a_small_network() {
    // A network of n neurons ends in a block of n mod 8 (the plain pass's tail): each length
    // from 1 to 7, current and conductance synapses.
    for n in 33..=39 {
        let spiked = same(&random_network(n, 10, n as u64), 3_000)
            + same(&random_network_conductance(n, 10, n as u64), 3_000);
        assert!(spiked > 50, "{n} neurons: {spiked} spikes");
    }
}

#[test]
fn divergence_in_the_tail_names_the_same_neuron() {
    let mut spec = random_network(38, 10, 12);
    for i in [37, 35] {
        spec.neurons[i].i_tonic = 1.0;
    }
    let (_, _, d) = run(&spec, 10);
    assert_eq!(d.map(|d| d.0), Some(35));
    same(&spec, 10);
}
