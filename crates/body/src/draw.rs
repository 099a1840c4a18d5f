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

/// One row of [`frame_strips_svg`]: posture frames side by side, each over its own piece of
/// terrain, with a title above and a label under each frame.
#[derive(Debug, Clone, Copy)]
pub struct FrameStrip<'a> {
    /// Written above the row; empty for none.
    pub title: &'a str,
    /// The frames, left to right.
    pub poses: &'a [Pose],
    /// One label per frame, written under it (missing labels give the frame's time).
    pub labels: &'a [String],
    /// The ground each frame is drawn on.
    pub terrain: &'a Terrain,
}

/// Rows of posture frames (the paper's Fig. 3a: the model and a human at the same points of
/// the gait cycle), one row under the other, frame `i` of every row in the same column.
pub fn frame_strips_svg(strips: &[FrameStrip<'_>]) -> String {
    const TITLE_PX: f64 = 28.0;
    // Wide enough for the longest step drawn: no frame reaches into its neighbour's column.
    let widest = strips
        .iter()
        .flat_map(|s| s.poses)
        .map(|p| {
            let (lo, hi) = x_extent(p);
            hi - lo
        })
        .fold(0.6, f64::max);
    let spacing = widest + 0.15;
    let columns = strips.iter().map(|s| s.poses.len()).max().unwrap_or(0);
    let width = columns.max(1) as f64 * spacing * SCALE;
    let mut rows = String::new();
    let mut top = 0.0; // px, where the next row begins
    for s in strips {
        let (ylo, yhi) = bounds(s.poses);
        // World y is up and SVG y down: the row's origin sits `yhi + 0.1` m under its title.
        let origin = top + TITLE_PX + (yhi + 0.1) * SCALE;
        let _ = writeln!(rows, r#"<g transform="translate(0,{origin:.1})">"#);
        if !s.title.is_empty() {
            let _ = writeln!(
                rows,
                r##"<text x="10" y="{:.1}" font-family="sans-serif" font-size="15" font-weight="bold" fill="#333">{}</text>"##,
                -(yhi + 0.1) * SCALE - 10.0,
                escape(s.title)
            );
        }
        for (i, p) in s.poses.iter().enumerate() {
            let (lo, hi) = x_extent(p);
            let (mid, centre) = ((lo + hi) / 2.0, (i as f64 + 0.5) * spacing);
            let dx = centre - mid;
            terrain_svg(
                &mut rows,
                s.terrain,
                mid - spacing * 0.47,
                mid + spacing * 0.47,
                dx,
            );
            for (pts, colour, filled) in shapes(&p.shifted(dx, 0.0)) {
                let _ = writeln!(rows, "{}", shape_element(&pts, colour, filled, ""));
            }
            let label = s
                .labels
                .get(i)
                .map_or_else(|| format!("{:.2} s", p.time), |l| escape(l));
            let _ = writeln!(
                rows,
                r##"<text x="{:.1}" y="{:.1}" font-family="sans-serif" font-size="14" text-anchor="middle" fill="#555">{label}</text>"##,
                centre * SCALE,
                -(ylo - 0.12) * SCALE,
            );
        }
        rows.push_str("</g>\n");
        top = origin - (ylo - 0.17) * SCALE;
    }
    let height = top.max(1.0);
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {width:.1} {height:.1}" width="{width:.0}" height="{height:.0}">"#
    );
    let _ = writeln!(
        out,
        r##"<rect x="0" y="0" width="{width:.1}" height="{height:.1}" fill="#ffffff"/>"##
    );
    out.push_str(&rows);
    out.push_str("</svg>\n");
    out
}

/// The horizontal extent of a pose, m.
fn x_extent(p: &Pose) -> (f64, f64) {
    p.pelvis
        .iter()
        .chain(
            p.legs
                .iter()
                .flat_map(|l| [&l.hip, &l.knee, &l.ankle, &l.heel, &l.toe, &l.toe_top]),
        )
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), q| {
            (lo.min(q[0]), hi.max(q[0]))
        })
}

/// Text for an SVG element's content.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{BodyConfig, LegAngles};
    use crate::posture::posture;

    fn legs(hip: f64, knee: f64) -> LegAngles {
        LegAngles {
            hip_deg: hip,
            knee_deg: knee,
            ankle_deg: 0.0,
            toe_deg: 0.0,
        }
    }

    /// The x coordinates (px) of every point of every shape in `svg`, frame by frame: a frame
    /// is what comes before its label.
    fn frame_xs(row: &str) -> Vec<Vec<f64>> {
        row.split(r#"text-anchor="middle""#)
            .filter(|f| f.contains("points="))
            .map(|f| {
                f.split("points=\"")
                    .skip(1)
                    .flat_map(|p| p.split('"').next().unwrap_or("").split(' '))
                    .filter_map(|xy| xy.split(',').next()?.parse::<f64>().ok())
                    .collect()
            })
            .collect()
    }

    #[test]
    fn frames_keep_to_their_columns_and_rows_keep_their_labels() {
        let cfg = BodyConfig::default();
        let wide = posture(&cfg, legs(-35.0, 0.0), legs(40.0, 10.0)).expect("pose");
        let narrow = posture(&cfg, legs(0.0, 0.0), legs(5.0, 20.0)).expect("pose");
        let flat = Terrain::flat();
        let labels = ["a <1>".to_owned(), "b".to_owned()];
        let poses = [wide, narrow];
        let svg = frame_strips_svg(&[
            FrameStrip {
                title: "first & only",
                poses: &poses,
                labels: &labels,
                terrain: &flat,
            },
            FrameStrip {
                title: "",
                poses: &poses[..1],
                labels: &[],
                terrain: &flat,
            },
        ]);
        assert!(svg.contains("first &amp; only") && svg.contains("a &lt;1&gt;"));
        // The second row has no labels: its frame is labelled with its time.
        assert!(svg.contains(">0.00 s</text>"));
        let width: f64 = svg
            .split("viewBox=\"0 0 ")
            .nth(1)
            .and_then(|v| v.split(' ').next())
            .and_then(|w| w.parse().ok())
            .expect("viewBox");
        let column = width / 2.0;
        let rows: Vec<&str> = svg.split("<g transform").skip(1).collect();
        assert_eq!(rows.len(), 2);
        for row in rows {
            for (i, xs) in frame_xs(row).iter().enumerate() {
                let (lo, hi) = (i as f64 * column, (i + 1) as f64 * column);
                assert!(
                    xs.iter().all(|&x| x >= lo && x <= hi),
                    "frame {i} leaves its column [{lo}, {hi}]: {xs:?}"
                );
            }
        }
    }
}
