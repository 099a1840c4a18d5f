//! The checkpoint of a search, rewritten after every generation, and what a resumed search
//! must have in common with it.

use super::problem::jitter_key;
use super::progress::Generation;
use super::Args;
use crate::tune::cmaes::CmaesState;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// What the checkpoint file holds: the search state and what it is a search of.
#[derive(Debug, Serialize, Deserialize)]
pub(super) struct Checkpoint {
    pub(super) format: String,
    pub(super) network_hash: String,
    pub(super) tunables: Vec<String>,
    pub(super) terrains: Vec<String>,
    /// `--survive` (empty in checkpoints written before it existed: none).
    #[serde(default)]
    pub(super) survive: Vec<String>,
    /// `--survive-duration` (absent in checkpoints written before it existed: `duration`).
    #[serde(default)]
    pub(super) survive_duration: Option<f64>,
    /// `--push`, as given (empty in checkpoints written before it existed: none).
    #[serde(default)]
    pub(super) pushes: Vec<String>,
    /// `--min-speed` (absent in checkpoints written before it existed: none).
    #[serde(default)]
    pub(super) min_speed: Option<f64>,
    /// `--max-stride-cv` (absent in checkpoints written before it existed: none).
    #[serde(default)]
    pub(super) max_stride_cv: Option<f64>,
    /// `--launch-speeds` (empty: the body file's).
    #[serde(default)]
    pub(super) launch_speeds: Vec<f64>,
    /// `--perturb`.
    #[serde(default)]
    pub(super) perturb: usize,
    /// `--worst`.
    #[serde(default)]
    pub(super) worst: bool,
    /// `--jitter` and `--jitter-scale` (0: none).
    #[serde(default)]
    pub(super) jitter: usize,
    #[serde(default)]
    pub(super) jitter_scale: f64,
    pub(super) duration: f64,
    /// Digest of the body the rollouts ran in (`--body` or the built-in one); empty in
    /// checkpoints written before it was recorded, which resume in any body.
    #[serde(default)]
    pub(super) body: String,
    /// The curriculum's initial pitch assist and the generation it ends (0, 0: none).
    #[serde(default)]
    pub(super) assist: f64,
    #[serde(default)]
    pub(super) anneal: u64,
    /// Wall time spent so far, s (over all sessions of this search).
    pub(super) wall_s: f64,
    /// One record a generation (empty in checkpoints written before it was kept).
    #[serde(default)]
    pub(super) history: Vec<Generation>,
    pub(super) cmaes: CmaesState,
}

pub(super) const FORMAT: &str = "spinal-tune-checkpoint/1";

/// What a resumed search must have in common with its checkpoint, as this run was asked for
/// (the rest is compared with the flags themselves).
pub(super) struct Expected<'a> {
    pub(super) hash: &'a str,
    pub(super) tunables: &'a [String],
    pub(super) terrains: &'a [String],
    pub(super) survive: &'a [String],
    pub(super) survive_duration: f64,
    pub(super) pushes: &'a [String],
    pub(super) body: &'a str,
    pub(super) anneal: u64,
}

impl Checkpoint {
    /// Reads a checkpoint file of this format.
    pub(super) fn read(path: &Path) -> Result<Checkpoint, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let ck: Checkpoint = serde_json::from_str(&text)
            .map_err(|e| format!("{}: not a tune checkpoint: {e}", path.display()))?;
        if ck.format != FORMAT {
            return Err(format!(
                "{}: format `{}`, expected `{FORMAT}`",
                path.display(),
                ck.format
            ));
        }
        Ok(ck)
    }

    /// Refuses to go on with anything that would make the resumed run another search; each
    /// message names the flags to give again.
    pub(super) fn check_resumable(&self, a: &Args, want: &Expected<'_>) -> Result<(), String> {
        if self.network_hash != want.hash || self.tunables != want.tunables {
            return Err(format!(
                "{}: the checkpoint is of another network (hash or tunables differ)",
                a.checkpoint.display()
            ));
        }
        if self.assist != a.assist || self.anneal != want.anneal {
            return Err(format!(
                "{}: the checkpoint's curriculum is --assist {} --anneal {}; resume with the same",
                a.checkpoint.display(),
                self.assist,
                self.anneal
            ));
        }
        if jitter_key(self.jitter, self.jitter_scale) != jitter_key(a.jitter, a.jitter_scale) {
            return Err(format!(
                "{}: the checkpoint scored --jitter {} --jitter-scale {}; resume with the same",
                a.checkpoint.display(),
                self.jitter,
                self.jitter_scale
            ));
        }
        if self.worst != a.worst {
            return Err(format!(
                "{}: the checkpoint {} the worst condition; resume {} --worst",
                a.checkpoint.display(),
                if self.worst {
                    "scored"
                } else {
                    "did not score"
                },
                if self.worst { "with" } else { "without" }
            ));
        }
        if self.launch_speeds != a.launch_speeds || self.perturb != a.perturb {
            return Err(format!(
                "{}: the checkpoint scored from launch speeds {:?}, perturbed {} times; resume with the same --launch-speeds and --perturb",
                a.checkpoint.display(),
                self.launch_speeds,
                self.perturb
            ));
        }
        if self.terrains != want.terrains || self.duration != a.duration {
            return Err(format!(
                "{}: the checkpoint scored on {} for {} s; resume with the same --terrains and --duration",
                a.checkpoint.display(),
                self.terrains.join(","),
                self.duration
            ));
        }
        if self.survive != want.survive
            || self.survive_duration.unwrap_or(self.duration) != want.survive_duration
        {
            return Err(format!(
                "{}: the checkpoint scored the time walked alone on `{}` for {} s; resume with the same --survive and --survive-duration",
                a.checkpoint.display(),
                self.survive.join(","),
                self.survive_duration.unwrap_or(self.duration)
            ));
        }
        if self.pushes != want.pushes {
            return Err(format!(
                "{}: the checkpoint scored the pushes `{}`; resume with the same --push",
                a.checkpoint.display(),
                self.pushes.join(" ")
            ));
        }
        if self.min_speed != a.min_speed {
            return Err(format!(
                "{}: the checkpoint's speed floor was {}; resume with the same --min-speed",
                a.checkpoint.display(),
                self.min_speed
                    .map_or_else(|| "none".to_string(), |v| format!("{v} m/s"))
            ));
        }
        if self.max_stride_cv != a.max_stride_cv {
            return Err(format!(
                "{}: the checkpoint's stride variability ceiling was {}; resume with the same --max-stride-cv",
                a.checkpoint.display(),
                self.max_stride_cv
                    .map_or_else(|| "none".to_string(), |v| v.to_string())
            ));
        }
        if !self.body.is_empty() && self.body != want.body {
            return Err(format!(
                "{}: the checkpoint's rollouts ran in another body; resume with the same --body, --fall-pitch and --fall-height",
                a.checkpoint.display()
            ));
        }
        Ok(())
    }
}
