//! `spinal tune FILE`: CMA-ES over the network's `tune(...)` parameters, each scaled to
//! `[0, 1]` over its bounds; rollouts run in parallel (rayon) and stop at a fall; the
//! state is checkpointed atomically after every generation (`--resume` goes on from it),
//! with a record of each generation, drawn beside it as `CHECKPOINT.svg`;
//! the best values are written into a copy of the network file (`-o`), with a header
//! comment recording the command, seed, evaluations and wall time.

mod checkpoint;
mod problem;
mod progress;

use super::run::{body_config, launch_speed, parse_pushes, prepare};
use crate::tune::cmaes::{default_population, Cmaes, CmaesState};
use crate::tune::schedule::{assist_at, perturbed};
use checkpoint::{Checkpoint, Expected, FORMAT};
use problem::{jitter_offsets, terrain_list, Condition, Problem, WORST};
use rayon::prelude::*;
use spinal_body::{BodyConfig, Terrain};
use spinal_kernel::NeuronId;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `spinal tune`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// The network file (its `tune(init, lo .. hi)` values are searched).
    file: PathBuf,
    /// Generations to run (in total, counting those of a resumed checkpoint).
    #[arg(long, default_value_t = 50)]
    generations: u64,
    /// Random seed of the search (default: the network's sim seed).
    #[arg(long)]
    seed: Option<u64>,
    /// Checkpoint file, rewritten atomically after every generation.
    #[arg(long, default_value = "out/tune/checkpoint.json")]
    checkpoint: PathBuf,
    /// Go on from the checkpoint instead of starting afresh.
    #[arg(long)]
    resume: bool,
    /// The tuned network file to write (default: FILE with `.tuned.snn`).
    #[arg(short = 'o', long = "output")]
    output: Option<PathBuf>,
    /// Simulated time of one rollout, s.
    #[arg(long, default_value_t = 10.0)]
    duration: f64,
    /// Conditions every candidate is scored on, comma-separated terrains (mean cost; see
    /// `--worst`).
    #[arg(long, default_value = "flat")]
    terrains: String,
    /// Conditions scored on the time walked alone, comma-separated terrains added to
    /// `--terrains`: a candidate must walk them for the whole rollout, but their distance,
    /// speed, gait shape and effort do not count, so that a slope on which any gait is
    /// slower does not pull the speed of the walk on the terrains that score it.
    #[arg(long, default_value = "")]
    survive: String,
    /// Simulated time of a `--survive` or `--push` rollout, s (default: `--duration`): the
    /// walk may be asked to last longer on the terrains that score it than on those it must
    /// only survive, as a flat walk of 30 s and slopes of 20 s.
    #[arg(long)]
    survive_duration: Option<f64>,
    /// A push to survive, `FORCE@TIME` as in `spinal run --push` (N forward, for 0.1 s from
    /// TIME s); repeat for several. Each is a condition of its own, scored on the time walked
    /// alone like `--survive`: the first of `--terrains`, from every launch, pushed once for
    /// a `--survive-duration` rollout, so that the search prefers a gait that recovers from
    /// being pushed over one that only repeats its own trajectory.
    #[arg(long, value_name = "FORCE@TIME", allow_hyphen_values = true)]
    push: Vec<String>,
    /// A speed floor, m/s, on the conditions of `--terrains`: a rollout whose mean speed is
    /// under it has the fraction it falls short added to its time-walked stage, as if it
    /// had stopped walking that much sooner, so that a search for a sturdier gait cannot
    /// buy it by walking slower (the distance stage alone weighs 100× less than a fall).
    #[arg(long, allow_negative_numbers = true)]
    min_speed: Option<f64>,
    /// A ceiling on stride-to-stride variability on the conditions of `--terrains`: a
    /// rollout whose stride periods vary more (standard deviation over mean, as
    /// `stride_period_cv` in summary.json) adds the excess to its time-walked stage, so that
    /// 0.01 over costs as much as stopping 1 % of the rollout early. A chaotic walk that
    /// happens to stay up varies from stride to stride long before it falls; this lets a
    /// search for a sturdier gait see that in short rollouts.
    #[arg(long, allow_negative_numbers = true)]
    max_stride_cv: Option<f64>,
    /// Launch speeds (m/s of the hip axis), comma-separated: every terrain is scored from
    /// each, so that a gait must settle from more than one initial state (default: the
    /// body file's).
    #[arg(long, value_delimiter = ',')]
    launch_speeds: Vec<f64>,
    /// Robust search: every generation, score each candidate from this many launch speeds
    /// drawn afresh (seeded) within 0.1 m/s of each `--launch-speeds` entry, so that no
    /// candidate can fit one trajectory; the result is then the search mean, not the best
    /// sample (0: fixed launches).
    #[arg(long, default_value_t = 0)]
    perturb: usize,
    /// Score a candidate by the mean of its worst condition's cost and its mean cost, instead
    /// of the mean alone, so that the search cannot buy one terrain with another.
    #[arg(long)]
    worst: bool,
    /// Robust scoring: a candidate's cost is its mean over this many copies, the candidate
    /// itself and copies moved by fixed Gaussian offsets (`--jitter-scale` of each range,
    /// drawn once from the seed), so that the search selects values whose neighbours walk
    /// too rather than one lucky trajectory (0 or 1: the candidate alone).
    #[arg(long, default_value_t = 0)]
    jitter: usize,
    /// The offsets of `--jitter`, as a fraction of each range.
    #[arg(long, default_value_t = 0.001)]
    jitter_scale: f64,
    /// Population size (default 4 + 3 ln n).
    #[arg(long)]
    population: Option<usize>,
    /// Initial step size, as a fraction of each parameter's range.
    #[arg(long, default_value_t = 0.25)]
    sigma: f64,
    /// Body description (TOML); default: the built-in biped.
    #[arg(long)]
    body: Option<PathBuf>,
    /// Shaping: score against a stricter fall, the pelvis pitch (degrees from its launch
    /// pitch) past which a rollout has fallen, instead of the body's `fall.pitch_deg`; a gait
    /// tuned to keep its pelvis within it has that margin where `spinal run` judges it.
    #[arg(long)]
    fall_pitch: Option<f64>,
    /// Shaping: score against a higher fall, the fraction of its launch height above the
    /// ground below which the hip axis has fallen, instead of the body's
    /// `fall.height_fraction`; the lowest point of a stride is at double support, so a
    /// higher floor asks for shorter steps.
    #[arg(long)]
    fall_height: Option<f64>,
    /// The human gait reference (folder or CSV) for the gait-shape stage.
    #[arg(long)]
    gait_reference: Option<PathBuf>,
    /// Keep the fictive rhythm: two neurons (`rg[L],rg[R]`) that must alternate in bursts
    /// over 4 s of the network alone, every input at 0; a candidate that breaks it gets
    /// the worst cost without a rollout.
    #[arg(long, value_delimiter = ',')]
    alternate: Vec<String>,
    /// Curriculum: a pitch assist on the pelvis (N·m/rad toward its launch pitch, damping
    /// 0.1 s of it) for the first generations, annealed linearly to 0 by `--anneal`; only
    /// generations without it count for the best, so the tuned network walks unaided.
    #[arg(long, default_value_t = 0.0)]
    assist: f64,
    /// Generation by which the assist has reached 0 (default: half of `--generations`).
    #[arg(long)]
    anneal: Option<u64>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Do not show a progress bar.
    #[arg(long)]
    quiet: bool,
}

pub(crate) fn run(a: &Args) -> u8 {
    match run_inner(a) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {e}");
            1
        }
    }
}

fn run_inner(a: &Args) -> Result<(), String> {
    if !(a.duration.is_finite() && a.duration > 0.0 && a.duration <= 600.0) {
        return Err(format!(
            "--duration {}: must be positive, at most 600 s",
            a.duration
        ));
    }
    let survive_duration = a.survive_duration.unwrap_or(a.duration);
    if !(survive_duration.is_finite() && survive_duration > 0.0 && survive_duration <= 600.0) {
        return Err(format!(
            "--survive-duration {survive_duration}: must be positive, at most 600 s"
        ));
    }
    if let Some(v) = a.min_speed {
        if !(v.is_finite() && v > 0.0 && v <= 5.0) {
            return Err(format!("--min-speed {v}: must be a speed in (0, 5] m/s"));
        }
    }
    if let Some(v) = a.max_stride_cv {
        if !(v.is_finite() && (0.0..1.0).contains(&v)) {
            return Err(format!(
                "--max-stride-cv {v}: must be a fraction in [0, 1), e.g. 0.02"
            ));
        }
    }
    if !(a.sigma.is_finite() && a.sigma > 0.0 && a.sigma <= 1.0) {
        return Err(format!("--sigma {}: must be in (0, 1]", a.sigma));
    }
    if a.jitter > 64 {
        return Err(format!("--jitter {}: at most 64 copies", a.jitter));
    }
    super::check_fraction("--jitter-scale", a.jitter_scale)?;
    if !(a.assist.is_finite() && a.assist >= 0.0) {
        return Err(format!(
            "--assist {}: must be a stiffness >= 0 N m/rad",
            a.assist
        ));
    }
    let mut anneal = if a.assist > 0.0 {
        a.anneal.unwrap_or(a.generations / 2)
    } else {
        0
    };
    if a.assist > 0.0 && anneal >= a.generations {
        return Err(format!(
            "--anneal {anneal}: the assist must end before --generations {}, or no generation scores the network unaided",
            a.generations
        ));
    }
    let terrain_names = terrain_list(&a.terrains);
    let survive_names = terrain_list(&a.survive);
    // Checked on the parsed list: `--survive ,` names no condition either.
    if a.survive_duration.is_some() && survive_names.is_empty() && a.push.is_empty() {
        return Err(
            "--survive-duration: there are no --survive or --push conditions to apply it to".into(),
        );
    }
    if terrain_names.is_empty() {
        return Err("--terrains: give at least one terrain".into());
    }
    let parse = |flag: &str, names: &[String]| -> Result<Vec<Terrain>, String> {
        names
            .iter()
            .map(|t| t.parse::<Terrain>().map_err(|e| format!("{flag} {t}: {e}")))
            .collect()
    };
    let scored = parse("--terrains", &terrain_names)?;
    let survived = parse("--survive", &survive_names)?;
    let conditions = Condition::all(
        &scored,
        &survived,
        &parse_pushes(&a.push, survive_duration)?,
    );
    let mut body = body_config(a.body.as_deref())?;
    if let Some(p) = a.fall_pitch {
        if !(p.is_finite() && p > 0.0 && p < 180.0) {
            return Err(format!("--fall-pitch {p}: must be in 0..180 degrees"));
        }
        body.fall.pitch_deg = p;
    }
    if let Some(h) = a.fall_height {
        if !(h.is_finite() && h > 0.0 && h < 1.0) {
            return Err(format!(
                "--fall-height {h}: must be a fraction of the launch height in 0..1"
            ));
        }
        body.fall.height_fraction = h;
    }
    let body_id = body_digest(&body);
    let mut bodies = Vec::new();
    for &v in &a.launch_speeds {
        let mut b = body.clone();
        b.launch.forward_velocity = launch_speed("--launch-speeds", v)?;
        bodies.push(b);
    }
    if bodies.is_empty() {
        bodies.push(body);
    }
    let p = prepare(&a.file)?;
    let checked = p
        .front
        .checked
        .as_ref()
        .ok_or("the network did not check")?;
    let tun = &p.compiled.tunables;
    if tun.is_empty() {
        return Err(format!(
            "{}: the network has no tune(...) values to search",
            a.file.display()
        ));
    }
    let reference = crate::cli::gait_reference(a.gait_reference.as_deref())?.ok();
    if reference.is_none() {
        eprintln!(
            "note: no gait reference; the gait-shape stage scores only stance and knee timing"
        );
    }
    let alternate = match a.alternate.as_slice() {
        [] => None,
        [x, y] => {
            let find = |n: &str| {
                p.compiled
                    .neuron_names
                    .iter()
                    .position(|m| m == n)
                    .map(|i| NeuronId(i as u32))
                    .ok_or_else(|| {
                        format!("--alternate {n}: no such neuron in {}", a.file.display())
                    })
            };
            Some((find(x)?, find(y)?))
        }
        _ => return Err("--alternate: give two neurons, e.g. `rg[L],rg[R]`".into()),
    };
    let seed = a.seed.unwrap_or(p.compiled.spec.seed);
    let factors = spinal_net::written_factors(&load_asts(&a.file)?, checked)?;
    let mut problem = Problem {
        alternate,
        checked,
        factors,
        lo: tun.iter().map(|t| t.lo).collect(),
        hi: tun.iter().map(|t| t.hi).collect(),
        conditions,
        bodies,
        duration: a.duration,
        survive_duration,
        min_speed: a.min_speed,
        max_stride_cv: a.max_stride_cv,
        reference,
        worst: a.worst,
        offsets: jitter_offsets(a.jitter, a.jitter_scale, tun.len(), seed),
    };
    let paths: Vec<String> = tun.iter().map(|t| t.path.clone()).collect();
    let hash = p.canon.hash.clone();
    let out_path = a
        .output
        .clone()
        .unwrap_or_else(|| a.file.with_extension("tuned.snn"));
    // Both are written only after generations of rollouts: their folders must take them.
    for path in [&a.checkpoint, &out_path] {
        crate::cli::check_writable_dir(crate::cli::parent_dir(path))?;
    }

    let (mut es, mut wall_before, mut history) = if a.resume {
        let ck = Checkpoint::read(&a.checkpoint)?;
        // Without --anneal a resumed search keeps its own schedule (its default was half
        // of the --generations it started with).
        if a.anneal.is_none() && a.assist > 0.0 {
            anneal = ck.anneal;
        }
        ck.check_resumable(
            a,
            &Expected {
                hash: &hash,
                tunables: &paths,
                terrains: &terrain_names,
                survive: &survive_names,
                survive_duration,
                pushes: &a.push,
                body: &body_id,
                anneal,
            },
        )?;
        // The copies' offsets come from the search's own seed, whatever --seed says now.
        problem.offsets = jitter_offsets(a.jitter, a.jitter_scale, tun.len(), ck.cmaes.seed);
        (
            Cmaes::from_state(ck.cmaes).map_err(|e| format!("{}: {e}", a.checkpoint.display()))?,
            ck.wall_s,
            ck.history,
        )
    } else {
        let x0: Vec<f64> = tun
            .iter()
            .map(|t| {
                if t.hi > t.lo {
                    (t.init - t.lo) / (t.hi - t.lo)
                } else {
                    0.5
                }
            })
            .collect();
        let lambda = a
            .population
            .unwrap_or_else(|| default_population(x0.len()))
            .max(2);
        let mut es = Cmaes::new(&x0, a.sigma, lambda, seed);
        // The start is scored too when it can be compared with what the search finds (no
        // assist in the first generation, fixed launches), so the output is never worse
        // than the input: refining a walking network cannot lose it.
        if assist_at(a.assist, anneal, 0) == 0.0 && a.perturb == 0 {
            let c = problem.cost(&x0, 0.0, &problem.bodies);
            eprintln!("start: cost {c:.3}");
            es.consider(&x0, c);
        }
        (es, 0.0, Vec::new())
    };

    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(a.threads.unwrap_or(0))
        .build()
        .map_err(|e| format!("cannot start worker threads: {e}"))?;
    let start_gen = es.state().generation;
    let bar = if a.quiet {
        indicatif::ProgressBar::hidden()
    } else {
        let b = indicatif::ProgressBar::new(a.generations.saturating_sub(start_gen));
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "tune [{bar:30}] gen {pos}/{len} {msg} ({elapsed}, eta {eta})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    };
    eprintln!(
        "tuning {} parameters of {}: population {}, seed {}, {} s rollouts on {}{}",
        paths.len(),
        a.file.display(),
        es.state().lambda,
        es.state().seed,
        a.duration,
        terrain_names.join(","),
        if survive_names.is_empty() {
            String::new()
        } else {
            format!(
                ", time walked alone on {} ({survive_duration} s)",
                survive_names.join(",")
            )
        } + &if a.push.is_empty() {
            String::new()
        } else {
            format!(
                ", time walked alone on {} pushed by {} ({survive_duration} s)",
                terrain_names[0],
                a.push.join(", ")
            )
        } + &a
            .min_speed
            .map_or_else(String::new, |v| format!(", speed floor {v} m/s"))
            + &a.max_stride_cv
                .map_or_else(String::new, |v| format!(", stride variability ceiling {v}"))
    );
    let started = Instant::now();
    while es.state().generation < a.generations {
        let g = es.state().generation;
        let assist = assist_at(a.assist, anneal, g);
        let drawn;
        let bodies: &[BodyConfig] = if a.perturb > 0 {
            drawn = perturbed(&problem.bodies, a.perturb, es.state().seed, g);
            &drawn
        } else {
            &problem.bodies
        };
        let mut worst = 0usize;
        let gen_best = es.step(|xs| {
            let costs: Vec<f64> = pool.install(|| {
                xs.par_iter()
                    .map(|x| problem.cost(x, assist, bodies))
                    .collect()
            });
            worst = costs.iter().filter(|&&c| c >= WORST.cost()).count();
            costs
        });
        if assist > 0.0 || a.perturb > 0 {
            es.forget_best();
        }
        let wall = wall_before + started.elapsed().as_secs_f64();
        history.push(progress::Generation {
            generation: es.state().generation,
            best: es.best().map(|b| b.cost),
            generation_best: gen_best,
            sigma: es.state().sigma,
            wall_s: wall,
        });
        let ck = Checkpoint {
            format: FORMAT.into(),
            network_hash: hash.clone(),
            tunables: paths.clone(),
            terrains: terrain_names.clone(),
            survive: survive_names.clone(),
            survive_duration: a.survive_duration,
            pushes: a.push.clone(),
            min_speed: a.min_speed,
            max_stride_cv: a.max_stride_cv,
            launch_speeds: a.launch_speeds.clone(),
            perturb: a.perturb,
            worst: a.worst,
            jitter: a.jitter,
            jitter_scale: a.jitter_scale,
            duration: a.duration,
            body: body_id.clone(),
            assist: a.assist,
            anneal,
            wall_s: wall,
            history: history.clone(),
            cmaes: es.state().clone(),
        };
        let json = serde_json::to_string_pretty(&ck).map_err(|e| e.to_string())?;
        crate::cli::write_atomic(&a.checkpoint, json.as_bytes())?;
        let title = format!("spinal tune {}: cost by generation", a.file.display());
        crate::cli::write_atomic(
            &progress::plot_path(&a.checkpoint),
            progress::progress_svg(&title, &history).as_bytes(),
        )?;
        let best = es.best().map_or(f64::INFINITY, |b| b.cost);
        bar.set_message(format!(
            "best {best:.2} (this gen {gen_best:.2}, {worst} unbuildable or arrhythmic, sigma {:.3}, assist {assist:.0})",
            es.state().sigma
        ));
        bar.inc(1);
        if a.quiet {
            eprintln!(
                "gen {} best {best:.3} gen {gen_best:.3} worst-scored {worst} sigma {:.4} assist {assist:.1}",
                es.state().generation,
                es.state().sigma
            );
        }
    }
    bar.finish_and_clear();
    wall_before += started.elapsed().as_secs_f64();

    // With fresh launches every generation no two costs are comparable, so the result is
    // where the search ended up: its mean.
    let (x, cost) = if a.perturb > 0 {
        (es.state().mean.clone(), f64::NAN)
    } else {
        let Some(best) = es.best() else {
            return Err(
                "no generation without assist was run (already at --generations, or --anneal too late?)"
                    .into(),
            );
        };
        (best.x.clone(), best.cost)
    };
    let values = problem.si(&x);
    write_tuned(
        &a.file,
        &out_path,
        checked,
        &values,
        a,
        es.state(),
        cost,
        anneal,
        wall_before,
    )?;
    eprintln!(
        "{} {:.3} after {} generations, {} evaluations, {:.0} s; wrote {} (the search's progress: {})",
        if a.perturb > 0 {
            "search mean (costs of perturbed launches are not comparable)"
        } else {
            "best cost"
        },
        cost,
        es.state().generation,
        es.state().evaluations,
        wall_before,
        out_path.display(),
        progress::plot_path(&a.checkpoint).display()
    );
    for (t, v) in tun.iter().zip(&values) {
        eprintln!("  {} = {v:.6e} {}", t.path, t.unit);
    }
    Ok(())
}

/// A digest of every number of a body: a resumed search must run in the body it started in,
/// and a body file (or the built-in body) may change between the two.
fn body_digest(body: &BodyConfig) -> String {
    use sha2::{Digest, Sha256};
    let d = Sha256::digest(format!("{body:?}").as_bytes());
    let hex: String = d.iter().map(|b| format!("{b:02x}")).collect();
    format!("sha256:{hex}")
}

/// The command line that reproduces a search: the file and every option that changes what
/// is searched or how it is scored (the body among them: the same values walk differently
/// in another body).
fn search_flags(file: &Path, a: &Args, seed: u64) -> String {
    let mut f = format!(
        "{} --generations {} --seed {} --duration {} --terrains {}",
        file.display(),
        a.generations,
        seed,
        a.duration,
        a.terrains
    );
    if !a.survive.trim().is_empty() {
        f += &format!(" --survive {}", a.survive);
    }
    if let Some(d) = a.survive_duration {
        f += &format!(" --survive-duration {d}");
    }
    for p in &a.push {
        f += &format!(" --push {p}");
    }
    if let Some(v) = a.min_speed {
        f += &format!(" --min-speed {v}");
    }
    if let Some(v) = a.max_stride_cv {
        f += &format!(" --max-stride-cv {v}");
    }
    if let Some(body) = &a.body {
        f += &format!(" --body {}", body.display());
    }
    if let Some(p) = a.fall_pitch {
        f += &format!(" --fall-pitch {p}");
    }
    if let Some(h) = a.fall_height {
        f += &format!(" --fall-height {h}");
    }
    if !a.launch_speeds.is_empty() {
        let v: Vec<String> = a.launch_speeds.iter().map(f64::to_string).collect();
        f += &format!(" --launch-speeds {}", v.join(","));
    }
    if a.perturb > 0 {
        f += &format!(" --perturb {}", a.perturb);
    }
    if a.worst {
        f += " --worst";
    }
    if a.jitter > 1 {
        f += &format!(" --jitter {} --jitter-scale {}", a.jitter, a.jitter_scale);
    }
    if !a.alternate.is_empty() {
        f += &format!(" --alternate '{}'", a.alternate.join(","));
    }
    f
}

/// The syntax trees of `file` and its includes, for writing tuned values back.
fn load_asts(file: &Path) -> Result<Vec<spinal_syntax::ast::Ast>, String> {
    let mut sources = spinal_syntax::source::SourceMap::new();
    let (program, _) = spinal_syntax::load(file, &mut sources);
    let program = program.ok_or_else(|| format!("{}: cannot reload", file.display()))?;
    Ok(program.files.iter().map(|f| f.ast.clone()).collect())
}

#[allow(clippy::too_many_arguments)]
fn write_tuned(
    file: &Path,
    out: &Path,
    checked: &spinal_net::CheckedNetwork,
    values: &[f64],
    a: &Args,
    st: &CmaesState,
    cost: f64,
    anneal: u64,
    wall: f64,
) -> Result<(), String> {
    let asts = load_asts(file)?;
    let texts = spinal_net::retune_source(&asts, checked, values)?;
    if texts.len() > 1 {
        let originals: Vec<String> = asts.iter().map(spinal_syntax::print).collect();
        if texts[1..] != originals[1..] {
            return Err(
                "some tune(...) values live in included files; only the root file can be written"
                    .into(),
            );
        }
    }
    let header = format!(
        "// Tuned by: spinal tune {} (population {}, sigma0 {})\n// {}{} evaluations, {:.0} s wall time, {}.\n",
        search_flags(file, a, st.seed),
        st.lambda,
        a.sigma,
        if a.assist > 0.0 {
            format!(
                "curriculum: pelvis pitch assist {} N m/rad annealed to 0 by generation {}, unaided after; ",
                a.assist, anneal
            )
        } else {
            String::new()
        },
        st.evaluations,
        wall,
        if cost.is_finite() {
            format!("best staged cost {cost:.3}")
        } else {
            "the values are the search mean".to_string()
        }
    );
    let mut text = header;
    text.push_str(&texts[0]);
    crate::cli::write_atomic(out, text.as_bytes())
}
