//! `summary.json` of `spinal run`: the run's outcome and gait numbers.

use super::coupling::Outcome;
use super::gait::{metrics, GaitMetrics, GaitReference};
use serde::Serialize;
use std::collections::BTreeMap;

/// Hip, knee and ankle values.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Joints {
    /// Hip.
    pub hip: f64,
    /// Knee.
    pub knee: f64,
    /// Ankle.
    pub ankle: f64,
}

impl From<[f64; 3]> for Joints {
    fn from(v: [f64; 3]) -> Joints {
        Joints {
            hip: v[0],
            knee: v[1],
            ankle: v[2],
        }
    }
}

/// The lowest, highest and mean of a quantity over a run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Extent {
    /// Lowest.
    pub min: f64,
    /// Highest.
    pub max: f64,
    /// Mean.
    pub mean: f64,
}

impl Extent {
    /// The extent of `v` in one pass, `None` when it is empty.
    #[must_use]
    pub fn of(v: impl Iterator<Item = f64>) -> Option<Extent> {
        let (n, min, max, sum) = v.fold(
            (0usize, f64::INFINITY, f64::NEG_INFINITY, 0.0),
            |(n, lo, hi, sum), x| (n + 1, lo.min(x), hi.max(x), sum + x),
        );
        (n > 0).then(|| Extent {
            min,
            max,
            mean: sum / n as f64,
        })
    }
}

/// The summary of one closed-loop run. Field names are part of the command-line contract.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Whether the body fell before the end.
    pub fell: bool,
    /// Simulated time until the fall or the end, s.
    pub walked_s: f64,
    /// Requested duration, s.
    pub duration_s: f64,
    /// Forward displacement of the hip axis, m (horizontal).
    pub distance_m: f64,
    /// `distance_m / walked_s`, m/s.
    pub mean_speed_mps: f64,
    /// Heel strikes per leg.
    pub heel_strikes: BTreeMap<String, usize>,
    /// Strides measured (both legs, launch stride excluded).
    pub strides: usize,
    /// Mean stride period, s.
    pub stride_period_s: Option<f64>,
    /// Standard deviation of the stride periods over their mean: how settled the gait is.
    pub stride_period_cv: Option<f64>,
    /// Steps per minute.
    pub cadence_steps_per_min: Option<f64>,
    /// Mean stance fraction of the stride.
    pub stance_fraction: Option<f64>,
    /// Phase of the knee's peak flexion, fraction of the cycle.
    pub knee_peak_flexion_phase: Option<f64>,
    /// Mean over strides of the lowest sole height in mid-swing (the minimum toe
    /// clearance), m.
    pub swing_clearance_m: Option<f64>,
    /// The lowest of those, m: how near the worst swing came to stubbing the ground.
    pub min_swing_clearance_m: Option<f64>,
    /// The pelvis pitch over the run, degrees, + tilted back: with no torso only the hip
    /// muscles hold the pelvis, and how far it rocks is how near the gait is to the fall
    /// limit (`fall.pitch_deg` from its launch pitch).
    pub pelvis_pitch_deg: Option<Extent>,
    /// Correlation of the mean cycle with the human reference.
    pub joint_angle_correlation: Option<Joints>,
    /// RMS difference from the human reference, degrees.
    pub joint_angle_rms_deg: Option<Joints>,
    /// Mean over strides of each foot's largest ground reaction force, body weights: the
    /// heel-strike impact (a human's is about 1.1–1.3).
    pub grf_peak_bw: Option<f64>,
    /// Correlation of the feet's mean ground reaction force over the cycle with the human
    /// reference's vertical force (`null` when the reference has none).
    pub grf_correlation: Option<f64>,
    /// Simulated seconds per wall-clock second.
    pub realtime_factor: f64,
    /// Wall-clock time of the loop, s.
    pub wall_s: f64,
    /// Terrain, in its canonical text form.
    pub terrain: String,
    /// The network's seed.
    pub seed: u64,
    /// Content hash of the compiled network.
    pub network_hash: Option<String>,
    /// Where the reference came from, or why there is none.
    pub notes: Vec<String>,
}

impl Summary {
    /// Builds the summary of `out`. Without a reference the shape fields are `null` and a
    /// note says why.
    #[must_use]
    pub fn new(
        out: &Outcome,
        duration_s: f64,
        terrain: String,
        seed: u64,
        network_hash: Option<String>,
        reference: Result<&GaitReference, String>,
    ) -> (Summary, GaitMetrics) {
        let mut notes = Vec::new();
        let r = match reference {
            Ok(r) => {
                notes.push(format!("gait reference: {}", r.path.display()));
                Some(r)
            }
            Err(why) => {
                notes.push(format!(
                    "no gait reference ({why}): joint-angle fields are null"
                ));
                None
            }
        };
        let m = metrics(&out.contacts, &out.trace, r);
        let distance = out.x_end - out.x_start;
        let s = Summary {
            fell: out.fell,
            walked_s: out.walked_s,
            duration_s,
            distance_m: distance,
            mean_speed_mps: if out.walked_s > 0.0 {
                distance / out.walked_s
            } else {
                0.0
            },
            heel_strikes: [
                ("L".to_string(), m.heel_strikes[0]),
                ("R".to_string(), m.heel_strikes[1]),
            ]
            .into_iter()
            .collect(),
            strides: m.strides,
            stride_period_s: m.stride_period_s,
            stride_period_cv: m.stride_period_cv,
            cadence_steps_per_min: m.cadence_steps_per_min,
            stance_fraction: m.stance_fraction,
            knee_peak_flexion_phase: m.knee_peak_flexion_phase,
            swing_clearance_m: m.swing_clearance_m,
            min_swing_clearance_m: m.min_swing_clearance_m,
            pelvis_pitch_deg: Extent::of(out.trace.pelvis.iter().map(|p| p[2].to_degrees())),
            joint_angle_correlation: m.correlation.map(Joints::from),
            joint_angle_rms_deg: m.rms_deg.map(Joints::from),
            grf_peak_bw: m.grf_peak_bw,
            grf_correlation: m.grf_correlation,
            realtime_factor: if out.wall_s > 0.0 {
                out.walked_s / out.wall_s
            } else {
                0.0
            },
            wall_s: out.wall_s,
            terrain,
            seed,
            network_hash,
            notes,
        };
        (s, m)
    }

    /// Pretty JSON with a trailing newline.
    #[must_use]
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self)
            .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
        s.push('\n');
        s
    }
}

#[cfg(test)]
mod tests {
    use super::Extent;

    #[test]
    fn an_extent_is_the_lowest_highest_and_mean() {
        let s = Extent::of([2.0, -1.0, 5.0, 2.0].into_iter()).expect("values");
        assert_eq!((s.min, s.max, s.mean), (-1.0, 5.0, 2.0));
        assert_eq!(Extent::of(std::iter::empty()), None);
    }
}
