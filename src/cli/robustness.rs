//! `spinal run --robustness N`: how much of a walk survives small changes of the tuned
//! values. A closed loop with contacts and spiking neurons is chaotic: one set of values can
//! walk the whole run while its neighbours fall, and a single run cannot tell a stable gait
//! from a lucky trajectory. This runs `N` copies of the network on the same terrain, each
//! with every `tune(...)` value moved by Gaussian noise of `scale` times its range (seeded
//! by the network's `sim { seed }`), and reports how many walk the whole time.

use super::run::Prepared;
use crate::sim::{ClosedLoop, Push, RunOptions, Wiring};
use crate::tune::cmaes::Xoshiro;
use rayon::prelude::*;
use spinal_body::{BodyConfig, Terrain};
use std::path::Path;

/// One jittered copy's outcome.
struct Draw {
    walked_s: f64,
    fell: bool,
    distance_m: f64,
    /// The lowest mid-swing sole height of its strides, m (how near it came to stubbing).
    min_swing_clearance_m: Option<f64>,
}

/// The values of `n` jittered copies, drawn in order so that they do not depend on threads.
fn draws(tunables: &[spinal_net::Tunable], n: usize, scale: f64, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = Xoshiro::seeded(seed);
    (0..n)
        .map(|_| {
            tunables
                .iter()
                .map(|t| (t.init + scale * (t.hi - t.lo) * rng.normal()).clamp(t.lo, t.hi))
                .collect()
        })
        .collect()
}

fn run_one(
    p: &Prepared,
    values: &[f64],
    body: &BodyConfig,
    terrain: &Terrain,
    duration: f64,
    pushes: &[Push],
) -> Result<Draw, String> {
    let checked = p
        .front
        .checked
        .as_ref()
        .ok_or("the network did not check")?;
    let ck = spinal_net::compile_with(checked, values).map_err(|e| e.to_string())?;
    let wiring = Wiring::from_compiled(&ck).map_err(|e| e.to_string())?;
    let mut lp = ClosedLoop::new(&ck.spec, wiring, body, terrain).map_err(|e| e.to_string())?;
    let mut opts = RunOptions::scoring(duration);
    opts.pushes = pushes.to_vec();
    let out = lp.run(&opts, &mut |_| {}).map_err(|e| e.to_string())?;
    Ok(Draw {
        walked_s: out.walked_s,
        fell: out.fell,
        distance_m: out.x_end - out.x_start,
        min_swing_clearance_m: out.gait(None).min_swing_clearance_m,
    })
}

/// The most copies one run makes.
const MAX_COPIES: usize = 10_000;

/// Checks `--robustness` and its scale before anything runs.
pub(crate) fn check_args(n: usize, scale: f64) -> Result<(), String> {
    if n > MAX_COPIES {
        return Err(format!("--robustness {n}: at most {MAX_COPIES} copies"));
    }
    super::check_fraction("--robustness-scale", scale)
}

/// Runs the `n` copies and writes `robustness.json` into `dir`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn robustness(
    file: &Path,
    dir: &Path,
    p: &Prepared,
    body: &BodyConfig,
    terrain: &Terrain,
    duration: f64,
    pushes: &[Push],
    n: usize,
    scale: f64,
    quiet: bool,
) -> Result<(), String> {
    check_args(n, scale)?;
    let tunables = &p.compiled.tunables;
    if tunables.is_empty() {
        return Err(format!(
            "--robustness: {} has no tune(...) values to vary",
            file.display()
        ));
    }
    let seed = p.compiled.spec.seed;
    let values = draws(tunables, n, scale, seed);
    let bar = if quiet {
        indicatif::ProgressBar::hidden()
    } else {
        let b = indicatif::ProgressBar::new(n as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "robustness [{bar:30}] {pos}/{len} copies ({elapsed}, eta {eta})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    };
    let outs: Vec<Draw> = values
        .par_iter()
        .map(|v| {
            let d = run_one(p, v, body, terrain, duration, pushes);
            bar.inc(1);
            d
        })
        .collect::<Result<_, _>>()
        .map_err(|e| format!("{}: --robustness: {e}", file.display()))?;
    bar.finish_and_clear();
    let walked = outs.iter().filter(|d| !d.fell).count();
    let mut times: Vec<f64> = outs.iter().map(|d| d.walked_s).collect();
    times.sort_by(f64::total_cmp);
    let median = times.get(n / 2).copied().unwrap_or(0.0);
    let rows: Vec<serde_json::Value> = outs
        .iter()
        .map(|d| {
            serde_json::json!({
                "fell": d.fell,
                "walked_s": d.walked_s,
                "distance_m": d.distance_m,
                "min_swing_clearance_m": d.min_swing_clearance_m,
            })
        })
        .collect();
    let json = serde_json::to_string_pretty(&serde_json::json!({
        "terrain": terrain.to_string(),
        "duration_s": duration,
        "pushes": pushes
            .iter()
            .map(|p| serde_json::json!({"at_s": p.at_s, "duration_s": p.duration_s, "force_n": p.force_n}))
            .collect::<Vec<_>>(),
        "scale": scale,
        "seed": seed,
        "copies": n,
        "walked": walked,
        "median_walked_s": median,
        "runs": rows,
    }))
    .map_err(|e| e.to_string())?;
    crate::cli::write_atomic(&dir.join("robustness.json"), format!("{json}\n").as_bytes())?;
    eprintln!(
        "robustness: {walked} of {n} copies with every tune(...) value moved by {} % of its range walked the {duration} s{}; median time up {median:.2} s",
        scale * 100.0,
        if pushes.is_empty() { "" } else { ", pushed as the main run" }
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_are_seeded_and_stay_in_range() {
        let t = spinal_net::Tunable {
            path: "x".into(),
            init: 0.5,
            lo: 0.0,
            hi: 1.0,
            unit: String::new(),
        };
        let tun = vec![t.clone(), spinal_net::Tunable { init: 0.99, ..t }];
        let a = draws(&tun, 50, 0.1, 7);
        assert_eq!(a, draws(&tun, 50, 0.1, 7));
        assert_ne!(a, draws(&tun, 50, 0.1, 8));
        assert!(a.iter().flatten().all(|v| (0.0..=1.0).contains(v)));
        // Some draws near the upper bound are clamped to it; the spread is about the scale.
        assert!(a.iter().any(|v| v[1] == 1.0));
        let mean = a.iter().map(|v| v[0]).sum::<f64>() / 50.0;
        let sd = (a.iter().map(|v| (v[0] - mean).powi(2)).sum::<f64>() / 49.0).sqrt();
        assert!(
            (mean - 0.5).abs() < 0.05 && (0.05..0.2).contains(&sd),
            "{mean} {sd}"
        );
    }
}
