//! What `spinal tune` minimises: a candidate's cost, from its rollouts over every condition
//! and its `--jitter` copies.

use crate::sim::{
    alternates, fictive_spikes, ClosedLoop, GaitMetrics, GaitReference, Push, RunOptions, Summary,
};
use crate::tune::cost::{combine, Stages};
use spinal_body::{BodyConfig, Terrain};
use spinal_kernel::NeuronId;

/// Everything a rollout needs, shared by the workers.
pub(super) struct Problem<'a> {
    pub(super) checked: &'a spinal_net::CheckedNetwork,
    pub(super) lo: Vec<f64>,
    pub(super) hi: Vec<f64>,
    /// The unit factor each value is written in ([`spinal_net::as_written`]).
    pub(super) factors: Vec<f64>,
    /// Every condition a candidate is rolled out in, from each launch.
    pub(super) conditions: Vec<Condition>,
    /// The body once per launch speed.
    pub(super) bodies: Vec<BodyConfig>,
    pub(super) duration: f64,
    /// Rollout length of the `--survive` and `--push` conditions.
    pub(super) survive_duration: f64,
    /// `--min-speed` on the scored conditions.
    pub(super) min_speed: Option<f64>,
    /// `--max-stride-cv` on the scored conditions.
    pub(super) max_stride_cv: Option<f64>,
    pub(super) reference: Option<GaitReference>,
    /// Neurons that must alternate with the afferents silent (`--alternate`).
    pub(super) alternate: Option<(NeuronId, NeuronId)>,
    /// `--worst`: how the conditions' costs are combined.
    pub(super) worst: bool,
    /// `--jitter`: offsets (in the unit cube) of the copies a candidate is scored as; the
    /// first is zero.
    pub(super) offsets: Vec<Vec<f64>>,
}

/// One condition of the search: a terrain, whether only the time walked on it counts
/// (`--survive`, `--push`), and a push.
pub(super) struct Condition {
    pub(super) terrain: Terrain,
    pub(super) survive_only: bool,
    pub(super) push: Option<Push>,
}

impl Condition {
    /// The conditions of `--terrains`, then of `--survive`, then the first terrain pushed by
    /// each `--push`.
    pub(super) fn all(scored: &[Terrain], survive: &[Terrain], pushes: &[Push]) -> Vec<Condition> {
        let plain = |survive_only| {
            move |t: &Terrain| Condition {
                terrain: t.clone(),
                survive_only,
                push: None,
            }
        };
        let mut all: Vec<Condition> = scored.iter().map(plain(false)).collect();
        all.extend(survive.iter().map(plain(true)));
        if let Some(first) = scored.first() {
            all.extend(pushes.iter().map(|&p| Condition {
                terrain: first.clone(),
                survive_only: true,
                push: Some(p),
            }));
        }
        all
    }
}

/// Seconds of the network alone in which `--alternate` looks for the rhythm.
const FICTIVE_S: f64 = 4.0;

impl Problem<'_> {
    /// The SI values of a candidate, as the tuned file will hold them: every candidate is
    /// scored at values the output can write exactly, so the file reproduces the search.
    pub(super) fn si(&self, u: &[f64]) -> Vec<f64> {
        u.iter()
            .zip(self.lo.iter().zip(&self.hi).zip(&self.factors))
            .map(|(x, ((&l, &h), &f))| {
                let v = spinal_net::as_written(l + x.clamp(0.0, 1.0) * (h - l), f);
                // A value rounded past a bound goes a hair inside it instead.
                if v < l {
                    spinal_net::as_written(l + 1e-9 * (h - l), f)
                } else if v > h {
                    spinal_net::as_written(h - 1e-9 * (h - l), f)
                } else {
                    v
                }
            })
            .collect()
    }

    /// Cost of one compiled candidate in one condition from one launch; a loop that cannot
    /// be built or diverges gets the worst cost of every stage.
    fn rollout(
        &self,
        ck: &spinal_net::CompiledKernel,
        wiring: &crate::sim::Wiring,
        body: &BodyConfig,
        condition: &Condition,
        assist: f64,
    ) -> f64 {
        let Ok(mut lp) = ClosedLoop::new(&ck.spec, wiring.clone(), body, &condition.terrain) else {
            return WORST.cost();
        };
        lp.set_pitch_assist(assist);
        let survive_only = condition.survive_only;
        let duration = if survive_only {
            self.survive_duration
        } else {
            self.duration
        };
        let mut opts = RunOptions::scoring(duration);
        opts.pushes.extend(condition.push);
        let Ok(out) = lp.run(&opts, &mut |_| {}) else {
            return WORST.cost();
        };
        let (_, gait): (Summary, GaitMetrics) = Summary::new(
            &out,
            duration,
            String::new(),
            0,
            None,
            self.reference.as_ref().ok_or_else(String::new),
        );
        let stages = Stages::of(&out, &gait, duration);
        if survive_only {
            return stages.time_walked_only().cost();
        }
        let mut stages = stages;
        if let Some(floor) = self.min_speed {
            stages = stages.with_speed_floor(crate::tune::cost::mean_speed(&out, duration), floor);
        }
        if let Some(ceiling) = self.max_stride_cv {
            stages = stages.with_variability_ceiling(gait.stride_period_cv, ceiling);
        }
        stages.cost()
    }

    /// Mean cost of the candidate's `--jitter` copies ([`Problem::copy_cost`]).
    pub(super) fn cost(&self, u: &[f64], assist: f64, bodies: &[BodyConfig]) -> f64 {
        let costs: Vec<f64> = self
            .offsets
            .iter()
            .map(|d| {
                let v: Vec<f64> = u.iter().zip(d).map(|(x, dx)| x + dx).collect();
                self.copy_cost(&v, assist, bodies)
            })
            .collect();
        costs.iter().sum::<f64>() / costs.len() as f64
    }

    /// Cost over the terrains and launches ([`combine`]). The candidate is compiled and
    /// wired, and its fictive rhythm checked, once: none of it depends on the condition.
    fn copy_cost(&self, u: &[f64], assist: f64, bodies: &[BodyConfig]) -> f64 {
        let Ok(ck) = spinal_net::compile_with(self.checked, &self.si(u)) else {
            return WORST.cost();
        };
        if let Some((a, b)) = self.alternate {
            match fictive_spikes(&ck.spec, a, b, FICTIVE_S) {
                Some((sa, sb)) if alternates(&sa, &sb) => {}
                _ => return WORST.cost(),
            }
        }
        let Ok(wiring) = crate::sim::Wiring::from_compiled(&ck) else {
            return WORST.cost();
        };
        let costs: Vec<f64> = self
            .conditions
            .iter()
            .flat_map(|c| bodies.iter().map(move |b| (c, b)))
            .map(|(c, b)| self.rollout(&ck, &wiring, b, c, assist))
            .collect();
        combine(&costs, self.worst)
    }
}

/// The terrains of a comma-separated list, as given.
pub(super) fn terrain_list(list: &str) -> Vec<String> {
    list.split(',')
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect()
}

/// The offsets of `--jitter` copies in the unit cube: zero first (the candidate itself),
/// then `n - 1` Gaussian ones of standard deviation `scale`, drawn once from `seed` so that
/// the robust cost is a fixed function of the candidate.
pub(super) fn jitter_offsets(n: usize, scale: f64, dim: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = crate::tune::cmaes::Xoshiro::seeded(seed ^ 0x6A09_E667_F3BC_C908);
    let mut offsets = vec![vec![0.0; dim]];
    for _ in 1..n {
        offsets.push((0..dim).map(|_| scale * rng.normal()).collect());
    }
    offsets
}

/// What `--jitter` and `--jitter-scale` mean for the cost: one copy or none is the
/// candidate alone, at any scale (checkpoints from before `--jitter` hold 0 and 0).
pub(super) fn jitter_key(n: usize, scale: f64) -> (usize, f64) {
    if n <= 1 {
        (0, 0.0)
    } else {
        (n, scale)
    }
}

/// The score of a candidate that cannot be built, breaks its rhythm or diverges.
pub(super) const WORST: Stages = Stages {
    survival: 1.0,
    distance: 1.0,
    speed: 1.0,
    shape: 1.0,
    effort: 1.0,
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jitter_offsets_start_at_the_candidate_and_are_fixed_by_the_seed() {
        let o = jitter_offsets(5, 0.01, 200, 3);
        assert_eq!(o.len(), 5);
        assert!(o[0].iter().all(|&d| d == 0.0));
        assert_eq!(o, jitter_offsets(5, 0.01, 200, 3));
        assert_ne!(o, jitter_offsets(5, 0.01, 200, 4));
        let rest: Vec<f64> = o[1..].iter().flatten().copied().collect();
        let sd = (rest.iter().map(|d| d * d).sum::<f64>() / rest.len() as f64).sqrt();
        assert!((0.008..0.012).contains(&sd), "{sd}");
        assert_eq!(jitter_offsets(0, 0.01, 3, 1), vec![vec![0.0; 3]]);
    }

    #[test]
    fn no_jitter_is_the_same_search_at_any_scale() {
        assert_eq!(jitter_key(0, 0.0), jitter_key(1, 0.001));
        assert_ne!(jitter_key(4, 0.001), jitter_key(4, 0.002));
        assert_ne!(jitter_key(4, 0.001), jitter_key(3, 0.001));
    }
}
