//! Drawing the biped: segment endpoints ([`Pose`]), a strip of posture frames side by side
//! (like the paper's Fig. 3a) and a self-contained SVG animation (SMIL, no script).
//!
//! World coordinates are metres (x forward, y up); the SVG uses 250 px per metre with y down.

use crate::terrain::Terrain;
use std::fmt::Write;

/// One leg's drawing points, world coordinates, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegPose {
    /// Hip axis.
    pub hip: [f64; 2],
    /// Knee axis.
    pub knee: [f64; 2],
    /// Ankle axis.
    pub ankle: [f64; 2],
    /// Back-bottom corner of the heel.
    pub heel: [f64; 2],
    /// Heel–toe hinge, on the sole.
    pub mtp: [f64; 2],
    /// Toe tip, on the sole.
    pub toe: [f64; 2],
    /// Toe tip, on the top of the toe block.
    pub toe_top: [f64; 2],
}

/// The body's posture at one instant, for drawing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Simulated time, s.
    pub time: f64,
    /// Pelvis corners (bottom-back, bottom-front, top-front, top-back).
    pub pelvis: [[f64; 2]; 4],
    /// Left then right leg.
    pub legs: [LegPose; 2],
}

impl Pose {
    /// The hip axis position.
    pub fn hip(&self) -> [f64; 2] {
        self.legs[0].hip
    }

    /// The same pose moved by `(dx, dy)`.
    fn shifted(&self, dx: f64, dy: f64) -> Pose {
        let s = |p: [f64; 2]| [p[0] + dx, p[1] + dy];
        Pose {
            time: self.time,
            pelvis: self.pelvis.map(s),
            legs: self.legs.map(|l| LegPose {
                hip: s(l.hip),
                knee: s(l.knee),
                ankle: s(l.ankle),
                heel: s(l.heel),
                mtp: s(l.mtp),
                toe: s(l.toe),
                toe_top: s(l.toe_top),
            }),
        }
    }
}

const SCALE: f64 = 250.0;
const LEG_COLOURS: [&str; 2] = ["#1f4e9c", "#c0392b"];

fn pt(p: [f64; 2]) -> String {
    format!("{:.1},{:.1}", p[0] * SCALE, -p[1] * SCALE)
}

fn points(ps: &[[f64; 2]]) -> String {
    ps.iter().map(|&p| pt(p)).collect::<Vec<_>>().join(" ")
}

/// The polylines of a pose: pelvis outline, then per leg (right first, drawn behind)
/// the leg chain and the foot outline.
fn shapes(p: &Pose) -> [(String, &'static str, bool); 5] {
    let leg = |l: &LegPose| vec![l.hip, l.knee, l.ankle];
    let foot = |l: &LegPose| vec![l.ankle, l.heel, l.mtp, l.toe, l.toe_top, l.mtp, l.ankle];
    let mut pelvis = p.pelvis.to_vec();
    pelvis.push(p.pelvis[0]);
    [
        (points(&leg(&p.legs[1])), LEG_COLOURS[1], false),
        (points(&foot(&p.legs[1])), LEG_COLOURS[1], false),
        (points(&leg(&p.legs[0])), LEG_COLOURS[0], false),
        (points(&foot(&p.legs[0])), LEG_COLOURS[0], false),
        (points(&pelvis), "#333333", true),
    ]
}

fn terrain_svg(out: &mut String, terrain: &Terrain, x0: f64, x1: f64, dx: f64) {
    let prof: Vec<[f64; 2]> = terrain
        .profile(x0, x1)
        .iter()
        .map(|p| [p[0] + dx, p[1]])
        .collect();
    let _ = writeln!(
        out,
        r##"<polyline points="{}" fill="none" stroke="#6b4f2a" stroke-width="2"/>"##,
        points(&prof)
    );
    for o in &terrain.obstacles {
        let c = terrain.obstacle_corners(o);
        if c[1][0] < x0 || c[0][0] > x1 {
            continue;
        }
        let c: Vec<[f64; 2]> = c.iter().map(|p| [p[0] + dx, p[1]]).collect();
        let _ = writeln!(
            out,
            r##"<polygon points="{}" fill="#a0825a"/>"##,
            points(&c)
        );
    }
}

fn bounds(poses: &[Pose]) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for p in poses {
        for q in p.pelvis.iter().chain(
            p.legs
                .iter()
                .flat_map(|l| [&l.hip, &l.knee, &l.ankle, &l.heel, &l.toe]),
        ) {
            lo = lo.min(q[1]);
            hi = hi.max(q[1]);
        }
    }
    if !lo.is_finite() {
        (0.0, 1.0)
    } else {
        (lo.min(0.0), hi)
    }
}

/// Posture frames side by side (like the paper's Fig. 3a), each over its own piece of terrain.
pub fn stick_figure_svg(poses: &[Pose], terrain: &Terrain) -> String {
    let spacing = 0.9;
    let (ylo, yhi) = bounds(poses);
    let width = (poses.len().max(1) as f64 * spacing) * SCALE;
    let top = -(yhi + 0.1) * SCALE;
    let height = (yhi - ylo + 0.25) * SCALE;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 {top:.1} {width:.1} {height:.1}" width="{width:.0}" height="{height:.0}">"#
    );
    let _ = writeln!(
        out,
        r##"<rect x="0" y="{top:.1}" width="{width:.1}" height="{height:.1}" fill="#ffffff"/>"##
    );
    for (i, p) in poses.iter().enumerate() {
        let hx = p.hip()[0];
        let dx = (i as f64 + 0.5) * spacing - hx;
        terrain_svg(
            &mut out,
            terrain,
            hx - spacing * 0.45,
            hx + spacing * 0.45,
            dx,
        );
        let q = p.shifted(dx, 0.0);
        for (pts, colour, filled) in shapes(&q) {
            let _ = writeln!(out, "{}", shape_element(&pts, colour, filled, ""));
        }
        let _ = writeln!(
            out,
            r##"<text x="{:.1}" y="{:.1}" font-family="sans-serif" font-size="14" text-anchor="middle" fill="#555">{:.2} s</text>"##,
            (i as f64 + 0.5) * spacing * SCALE,
            -(ylo - 0.12) * SCALE,
            p.time
        );
    }
    out.push_str("</svg>\n");
    out
}

fn shape_element(pts: &str, colour: &str, filled: bool, inner: &str) -> String {
    let (tag, fill) = if filled {
        ("polygon", colour)
    } else {
        ("polyline", "none")
    };
    if inner.is_empty() {
        format!(
            r#"<{tag} points="{pts}" fill="{fill}" fill-opacity="0.6" stroke="{colour}" stroke-width="5" stroke-linejoin="round" stroke-linecap="round"/>"#
        )
    } else {
        format!(
            r#"<{tag} points="{pts}" fill="{fill}" fill-opacity="0.6" stroke="{colour}" stroke-width="5" stroke-linejoin="round" stroke-linecap="round">{inner}</{tag}>"#
        )
    }
}

/// An SVG animation of a recorded sequence of poses (SMIL `<animate>`, plays offline in a
/// browser with no script). The view follows the hip horizontally; the animation runs in
/// simulated time and repeats.
pub fn animation_svg(poses: &[Pose], terrain: &Terrain) -> String {
    let (ylo, yhi) = bounds(poses);
    let view_w = 3.0 * SCALE;
    let top = -(yhi + 0.1) * SCALE;
    let height = (yhi - ylo + 0.2) * SCALE;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 {top:.1} {view_w:.1} {height:.1}" width="{view_w:.0}" height="{height:.0}">"#
    );
    let _ = writeln!(
        out,
        r##"<rect x="0" y="{top:.1}" width="{view_w:.1}" height="{height:.1}" fill="#ffffff"/>"##
    );
    let Some(first) = poses.first() else {
        out.push_str("</svg>\n");
        return out;
    };
    let last = poses[poses.len() - 1];
    let t0 = first.time;
    let dur = (last.time - t0).max(1e-3);
    let key_times = poses
        .iter()
        .map(|p| format!("{:.4}", ((p.time - t0) / dur).clamp(0.0, 1.0)))
        .collect::<Vec<_>>()
        .join(";");
    let anim = |attr: &str, values: &str| {
        format!(
            r#"<animate attributeName="{attr}" dur="{dur:.3}s" repeatCount="indefinite" keyTimes="{key_times}" values="{values}"/>"#
        )
    };
    // Camera: keep the hip 1 m from the left edge.
    let tx: Vec<String> = poses
        .iter()
        .map(|p| format!("{:.1},0", (1.0 - p.hip()[0]) * SCALE))
        .collect();
    let _ = writeln!(out, r#"<g transform="translate({})">"#, tx[0]);
    let _ = writeln!(
        out,
        r#"<animateTransform attributeName="transform" type="translate" dur="{dur:.3}s" repeatCount="indefinite" keyTimes="{key_times}" values="{}"/>"#,
        tx.join(";")
    );
    let xmin = poses
        .iter()
        .map(|p| p.hip()[0])
        .fold(f64::INFINITY, f64::min)
        - 2.0;
    let xmax = poses
        .iter()
        .map(|p| p.hip()[0])
        .fold(f64::NEG_INFINITY, f64::max)
        + 2.0;
    terrain_svg(&mut out, terrain, xmin, xmax, 0.0);
    let frames: Vec<[(String, &'static str, bool); 5]> = poses.iter().map(shapes).collect();
    for k in 0..5 {
        let values = frames
            .iter()
            .map(|f| f[k].0.as_str())
            .collect::<Vec<_>>()
            .join(";");
        let (pts, colour, filled) = &frames[0][k];
        let _ = writeln!(
            out,
            "{}",
            shape_element(pts, colour, *filled, &anim("points", &values))
        );
    }
    out.push_str("</g>\n");
    let _ = writeln!(
        out,
        r##"<text x="10" y="{:.1}" font-family="sans-serif" font-size="14" fill="#555">{:.2} s to {:.2} s, simulated time</text>"##,
        top + 20.0,
        t0,
        last.time
    );
    out.push_str("</svg>\n");
    out
}
