//! What changes from one generation of a search to the next: the curriculum's assist and
//! the perturbed launches of a robust search. Pure functions of the generation and seed, so
//! a resumed search scores as an uninterrupted one.

use spinal_body::BodyConfig;

/// `--perturb`: `k` launch speeds for generation `g`, each drawn uniformly within
/// [`PERTURB_MPS`] of one of `bodies`' launch speeds; the same seed and generation give the
/// same draws (a resumed search scores as an uninterrupted one).
pub fn perturbed(bodies: &[BodyConfig], k: usize, seed: u64, g: u64) -> Vec<BodyConfig> {
    let mut state = seed ^ g.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    let mut unit = || {
        // splitmix64
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        (z ^ (z >> 31)) as f64 / u64::MAX as f64
    };
    let mut out = Vec::with_capacity(bodies.len() * k);
    for b in bodies {
        for _ in 0..k {
            let mut c = b.clone();
            c.launch.forward_velocity =
                (b.launch.forward_velocity + PERTURB_MPS * (2.0 * unit() - 1.0)).max(0.0);
            out.push(c);
        }
    }
    out
}

/// Half-width of the `--perturb` launch-speed draws, m/s.
pub const PERTURB_MPS: f64 = 0.1;

/// The curriculum's pitch assist in generation `g`: `kp0` falling linearly to 0 at
/// generation `anneal`, and 0 from then on.
pub fn assist_at(kp0: f64, anneal: u64, g: u64) -> f64 {
    if anneal == 0 || g >= anneal {
        0.0
    } else {
        kp0 * (1.0 - g as f64 / anneal as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn perturbed_launches_are_seeded_and_within_range() {
        let b = vec![spinal_body::BodyConfig::default()];
        let v = |seed, g| -> Vec<f64> {
            perturbed(&b, 4, seed, g)
                .iter()
                .map(|c| c.launch.forward_velocity)
                .collect()
        };
        let base = b[0].launch.forward_velocity;
        assert_eq!(v(1, 7), v(1, 7));
        assert_ne!(v(1, 7), v(1, 8));
        assert_ne!(v(1, 7), v(2, 7));
        assert!(v(1, 7).iter().all(|x| (x - base).abs() <= PERTURB_MPS));
    }

    #[test]
    fn the_assist_anneals_to_zero_and_stays_there() {
        assert_eq!(assist_at(100.0, 10, 0), 100.0);
        assert_eq!(assist_at(100.0, 10, 5), 50.0);
        assert_eq!(assist_at(100.0, 10, 10), 0.0);
        assert_eq!(assist_at(100.0, 10, 11), 0.0);
        assert_eq!(assist_at(100.0, 0, 0), 0.0);
    }
}
