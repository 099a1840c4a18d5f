//! The figures and page of `spinal run`: fig3a.svg (stick frames), fig5.svg (over an
//! obstacle), fig3b.svg (joint angles
//! against the human band), fig4.svg (sensor and CPG potentials), contacts.svg and
//! report.html, every one written atomically.

use super::gait::{
    cycle_band, cycle_panels_svg, cycle_pct, joint_angles_svg, CyclePanel, GaitCycle,
};
use super::html::{report_html, Figure, ReportPage};
use super::lines::{contact_forces_svg, Line};
use super::potentials::{potentials_svg, PotentialPanel, Potentials, VoltageRow};
use crate::cli::write_atomic;
use serde_json::Value;
use std::path::Path;

/// Joint angles of one leg (°, in the human reference's conventions: hip and knee flexion,
/// ankle dorsiflexion positive), one value per sample time.
#[derive(Clone, Copy, Debug, Default)]
pub struct LegAngles<'a> {
    /// Hip flexion (°).
    pub hip: &'a [f64],
    /// Knee flexion (°).
    pub knee: &'a [f64],
    /// Ankle dorsiflexion (°).
    pub ankle: &'a [f64],
}

/// What a closed-loop run hands to the report: borrowed slices of its trace.
#[derive(Clone, Debug, Default)]
pub struct RunData<'a> {
    /// Page title (e.g. the network file's name and the terrain).
    pub title: &'a str,
    /// Sample times (s) of the joint angles and contact forces.
    pub t: &'a [f64],
    /// The right leg's joint angles (the leg of Fig. 3b).
    pub right: LegAngles<'a>,
    /// The right foot's ground reaction force, heel and toe together, in body weights, at
    /// [`RunData::t`] (empty for none).
    pub right_grf_bw: &'a [f64],
    /// Heel-strike times of the right leg (s): the gait cycles.
    pub right_heel_strikes: &'a [f64],
    /// Contact forces (N) at [`RunData::t`], one labelled line per sensor.
    pub contacts: Vec<Line<'a>>,
    /// Sample times (s) of the membrane potentials.
    pub v_t: &'a [f64],
    /// Fig. 4's panels: right sensors, left sensors, right RG and PF neurons.
    pub potentials: Vec<PotentialPanel<'a>>,
    /// Fig. 3a: the stick frames, an SVG document made by the body, if any.
    pub stick_frames_svg: Option<&'a str>,
    /// Fig. 5a: frames of the walk over an obstacle, an SVG document made by the body, if any.
    pub obstacle_frames_svg: Option<&'a str>,
    /// The walk as an animated SVG document made by the body, if any.
    pub animation_svg: Option<&'a str>,
    /// The human reference for Fig. 3b; `None` draws the model alone.
    pub reference: Option<&'a GaitCycle>,
}

/// Writes fig3b.svg, grf.svg, fig4.svg, contacts.svg, fig3a.svg and fig5.svg (when given) and report.html
/// into `dir`.
///
/// Fig. 3b averages the right leg's angles over its whole gait cycles (mean ± SD). Fig. 4
/// shows two gait cycles from the second-to-last complete pair of cycles (or the whole run
/// when it has fewer than two cycles).
///
/// # Errors
/// A file that cannot be written, naming its path.
pub fn write_run_report(dir: &Path, run: &RunData<'_>, summary: &Value) -> Result<(), String> {
    let points = 101;
    let model = model_cycle(run, points);
    let fig3b = joint_angles_svg(
        "Joint angles over the gait cycle: model and human",
        model.as_ref(),
        run.reference,
    );
    write_atomic(&dir.join("fig3b.svg"), fig3b.as_bytes())?;
    let grf = grf_svg(run, points);
    write_atomic(&dir.join("grf.svg"), grf.as_bytes())?;

    let (w0, w1) = fig4_window(run.right_heel_strikes, run.v_t);
    let (i0, i1) = index_window(run.v_t, w0, w1);
    let panels: Vec<PotentialPanel<'_>> = run
        .potentials
        .iter()
        .map(|p| PotentialPanel {
            title: p.title,
            rows: p
                .rows
                .iter()
                .map(|r| VoltageRow {
                    name: r.name,
                    v: &r.v[i0.min(r.v.len())..i1.min(r.v.len())],
                    spikes: r.spikes,
                })
                .collect(),
        })
        .collect();
    let fig4 = potentials_svg(&Potentials {
        title: "Sensor and CPG neuron membrane potentials",
        t: &run.v_t[i0..i1],
        panels,
        marks: &[],
    });
    write_atomic(&dir.join("fig4.svg"), fig4.as_bytes())?;

    let contacts = contact_forces_svg(run.t, &run.contacts);
    write_atomic(&dir.join("contacts.svg"), contacts.as_bytes())?;

    if let Some(s) = run.stick_frames_svg {
        write_atomic(&dir.join("fig3a.svg"), s.as_bytes())?;
    }
    if let Some(s) = run.obstacle_frames_svg {
        write_atomic(&dir.join("fig5.svg"), s.as_bytes())?;
    }

    let mut figures = Vec::new();
    if let Some(s) = run.stick_frames_svg {
        figures.push(Figure {
            caption: "Fig. 3a: the model and a human at the same points of the gait cycle",
            svg: s,
        });
    }
    if let Some(s) = run.obstacle_frames_svg {
        figures.push(Figure {
            caption: "Fig. 5a: over the obstacle",
            svg: s,
        });
    }
    figures.push(Figure {
        caption: "Fig. 3b: hip, knee and ankle angles over the gait cycle",
        svg: &fig3b,
    });
    figures.push(Figure {
        caption: "Ground reaction force of the right foot over the gait cycle",
        svg: &grf,
    });
    figures.push(Figure {
        caption: "Fig. 4: sensor and CPG neuron membrane potentials",
        svg: &fig4,
    });
    figures.push(Figure {
        caption: "Ground contact forces",
        svg: &contacts,
    });
    let html = report_html(&ReportPage {
        title: run.title,
        subtitle: "spinal run",
        summary,
        animation: run.animation_svg,
        figures: &figures,
    });
    write_atomic(&dir.join("report.html"), html.as_bytes())
}

/// The right leg's mean cycle, when there is at least one whole cycle.
fn model_cycle(run: &RunData<'_>, points: usize) -> Option<GaitCycle> {
    let s = run.right_heel_strikes;
    Some(GaitCycle {
        pct: cycle_pct(points),
        hip: cycle_band(run.t, run.right.hip, s, points)?,
        knee: cycle_band(run.t, run.right.knee, s, points)?,
        ankle: cycle_band(run.t, run.right.ankle, s, points)?,
        vgrf: None,
    })
}

/// The right foot's ground reaction force over its gait cycle against the reference's
/// vertical force, both in body weights.
fn grf_svg(run: &RunData<'_>, points: usize) -> String {
    let pct = cycle_pct(points);
    let model = cycle_band(run.t, run.right_grf_bw, run.right_heel_strikes, points);
    let reference = run
        .reference
        .and_then(|r| Some((r.pct.as_slice(), r.vgrf.as_ref()?)));
    cycle_panels_svg(
        "Ground reaction force over the gait cycle",
        &[CyclePanel {
            title: "Right foot",
            y_title: "force (body weights)",
            model: model.as_ref().map(|b| (pct.as_slice(), b)),
            reference,
        }],
    )
}

/// Two whole gait cycles near the end of the run (steady walking), or the whole run.
fn fig4_window(strikes: &[f64], t: &[f64]) -> (f64, f64) {
    let (t0, t1) = match (t.first(), t.last()) {
        (Some(&a), Some(&b)) => (a, b),
        _ => return (0.0, 0.0),
    };
    let inside: Vec<f64> = strikes
        .iter()
        .copied()
        .filter(|s| *s >= t0 && *s <= t1)
        .collect();
    if inside.len() >= 3 {
        let k = inside.len() - 3;
        (inside[k], inside[k + 2])
    } else {
        (t0, t1)
    }
}

/// The index range of `t` (increasing) inside `[a, b]`.
fn index_window(t: &[f64], a: f64, b: f64) -> (usize, usize) {
    let i0 = t.partition_point(|&x| x < a);
    let i1 = t.partition_point(|&x| x <= b).max(i0);
    (i0, i1)
}

/// Poses for Fig. 3a: `n` frames evenly spread over the last whole gait cycle of `strikes`
/// (heel-strike times, s), from one heel strike to just before the next, so that frame `k`
/// sits at `100 k / n` % of the cycle; `None` when the poses hold no whole cycle. `poses` must
/// be in time order; each frame is the pose nearest its time.
#[must_use]
pub fn cycle_frames(
    poses: &[spinal_body::Pose],
    strikes: &[f64],
    n: usize,
) -> Option<Vec<spinal_body::Pose>> {
    let (first, last) = (poses.first()?.time, poses.last()?.time);
    let whole: Vec<f64> = strikes
        .iter()
        .copied()
        .filter(|s| *s >= first && *s <= last)
        .collect();
    let [.., a, b] = whole[..] else {
        return None;
    };
    let at = |t: f64| -> spinal_body::Pose {
        let j = poses.partition_point(|p| p.time < t).min(poses.len() - 1);
        if j > 0 && (t - poses[j - 1].time) < (poses[j].time - t) {
            poses[j - 1]
        } else {
            poses[j]
        }
    };
    Some(
        (0..n)
            .map(|k| at(a + (b - a) * k as f64 / n as f64))
            .collect(),
    )
}
