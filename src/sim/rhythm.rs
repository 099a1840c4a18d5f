//! The fictive rhythm: whether two neurons of a network alone (every input at 0) fire in
//! bursts that take turns, as a half-center does without sensory feedback.

use spinal_kernel::{Kernel, NetworkSpec, NeuronId};

/// Spike times (s) of `a` and `b` over `duration` seconds of the network alone, every
/// sensory input left at 0; `None` when the kernel refuses the spec or diverges.
#[must_use]
pub fn fictive_spikes(
    spec: &NetworkSpec,
    a: NeuronId,
    b: NeuronId,
    duration: f64,
) -> Option<(Vec<f64>, Vec<f64>)> {
    let mut k = Kernel::new(spec).ok()?;
    let (mut sa, mut sb) = (Vec::new(), Vec::new());
    for _ in 0..(duration / k.dt()).round() as usize {
        k.step().ok()?;
        for &s in k.spikes() {
            if s == a {
                sa.push(k.time());
            } else if s == b {
                sb.push(k.time());
            }
        }
    }
    Some((sa, sb))
}

/// Whether two spike trains alternate in bursts: at least two full cycles (four switches
/// from one neuron to the other) and on average at least four spikes per turn.
#[must_use]
pub fn alternates(a: &[f64], b: &[f64]) -> bool {
    if a.len() < 5 || b.len() < 5 {
        return false;
    }
    let mut all: Vec<(f64, u8)> = a
        .iter()
        .map(|&t| (t, 0))
        .chain(b.iter().map(|&t| (t, 1)))
        .collect();
    all.sort_by(|x, y| x.0.total_cmp(&y.0));
    let switches = all.windows(2).filter(|w| w[0].1 != w[1].1).count();
    switches >= 4 && all.len() >= 4 * switches
}

#[cfg(test)]
mod tests {
    use super::alternates;

    #[test]
    fn bursts_in_turn_alternate_and_interleaved_spikes_do_not() {
        let burst = |t0: f64| (0..6).map(move |i| t0 + 0.01 * f64::from(i));
        let a: Vec<f64> = [0.0, 1.0, 2.0].into_iter().flat_map(burst).collect();
        let b: Vec<f64> = [0.5, 1.5, 2.5].into_iter().flat_map(burst).collect();
        assert!(alternates(&a, &b));
        let a: Vec<f64> = (0..40).map(|i| 0.1 * f64::from(i)).collect();
        let b: Vec<f64> = (0..40).map(|i| 0.1 * f64::from(i) + 0.05).collect();
        assert!(!alternates(&a, &b), "tonic, interleaved");
        assert!(!alternates(&a, &[]), "one side silent");
    }
}
