//! Stacked membrane-potential traces in the style of the paper's Fig. 4: panels (e.g. right
//! sensors, left sensors, right CPG) of one labelled row per neuron over a shared time axis,
//! each row with its own potential scale (mV), and a tick above the trace for every spike so
//! spikes stay visible after the trace is thinned for drawing.
//!
//! Potentials come in volts and are drawn in millivolts.

use super::svg::{extent, minmax_decimate, num, tick_label, Anchor, Frame, Svg};
use super::PALETTE;
use std::fmt::Write as _;

/// One neuron's trace.
#[derive(Clone, Copy, Debug)]
pub struct VoltageRow<'a> {
    /// Row label.
    pub name: &'a str,
    /// Membrane potential (V) at each time of [`Potentials::t`].
    pub v: &'a [f64],
    /// The neuron's spike times (s).
    pub spikes: &'a [f64],
}

/// A titled group of rows (Fig. 4 (a), (b), (c)).
#[derive(Clone, Debug)]
pub struct PotentialPanel<'a> {
    /// Panel title; empty for none.
    pub title: &'a str,
    /// Rows, top to bottom.
    pub rows: Vec<VoltageRow<'a>>,
}

/// What a potentials figure shows.
#[derive(Clone, Debug)]
pub struct Potentials<'a> {
    /// Figure title.
    pub title: &'a str,
    /// Sample times (s), increasing, shared by every row.
    pub t: &'a [f64],
    /// The panels, top to bottom.
    pub panels: Vec<PotentialPanel<'a>>,
    /// Optional event marks across every panel: (time (s), label), e.g. the paper's A–E.
    pub marks: &'a [(f64, String)],
}

const WIDTH: f64 = 900.0;
const LEFT: f64 = 190.0;
const RIGHT: f64 = 20.0;
const TOP: f64 = 36.0;
const BOTTOM: f64 = 50.0;
const ROW_H: f64 = 46.0;
const ROW_GAP: f64 = 6.0;
const PANEL_TITLE_H: f64 = 22.0;

/// Renders stacked membrane-potential traces as an SVG document.
#[must_use]
pub fn potentials_svg(p: &Potentials<'_>) -> String {
    let n_rows: usize = p.panels.iter().map(|pa| pa.rows.len()).sum();
    let n_titles = p.panels.iter().filter(|pa| !pa.title.is_empty()).count();
    let plot_h = n_rows.max(1) as f64 * (ROW_H + ROW_GAP) + n_titles as f64 * PANEL_TITLE_H;
    let height = TOP + plot_h + BOTTOM;
    let mut svg = Svg::new(WIDTH, height);
    svg.title(LEFT, 22.0, Anchor::Start, p.title);

    let (t0, t1) = match (p.t.first(), p.t.last()) {
        (Some(&a), Some(&b)) => (a, b),
        _ => (0.0, 1.0),
    };
    let plot_w = WIDTH - LEFT - RIGHT;
    let columns = plot_w as usize;
    let mut y = TOP;
    let mut colour = 0usize;
    for panel in &p.panels {
        if !panel.title.is_empty() {
            svg.text(30.0, y + 15.0, Anchor::Start, 12.0, panel.title);
            svg.line(
                LEFT,
                y + PANEL_TITLE_H - 4.0,
                LEFT + plot_w,
                y + PANEL_TITLE_H - 4.0,
                "#999999",
                0.5,
            );
            y += PANEL_TITLE_H;
        }
        for row in &panel.rows {
            let n = row.v.len().min(p.t.len());
            let mv: Vec<f64> = row.v[..n].iter().map(|v| v * 1e3).collect();
            let (lo, hi) = extent(&mv).unwrap_or((-70.0, -50.0));
            // Leave room above the trace for the spike ticks.
            let pad = (hi - lo).max(1.0) * 0.08;
            let frame = Frame::new(
                LEFT,
                y + 6.0,
                plot_w,
                ROW_H - 6.0,
                (t0, t1),
                (lo - pad, hi + pad),
            );
            let stroke = PALETTE[colour % PALETTE.len()];
            colour += 1;
            // Row label and its scale: the lowest and highest potential in mV.
            svg.text(
                LEFT - 60.0,
                y + ROW_H / 2.0 + 4.0,
                Anchor::End,
                11.0,
                row.name,
            );
            for tv in [lo, hi] {
                let py = frame.y.at(tv);
                svg.line(LEFT - 3.0, py, LEFT, py, "#000000", 1.0);
                svg.text(LEFT - 5.0, py + 3.5, Anchor::End, 9.0, &tick_label(tv, 0));
            }
            svg.line(LEFT, frame.top, LEFT, frame.bottom(), "#000000", 1.0);
            let (dt, dv) = minmax_decimate(&p.t[..n], &mv, columns);
            svg.path(&frame.polyline(&dt, &dv), stroke, 1.0, "none", 1.0);
            let mut ticks_d = String::new();
            for &s in row.spikes {
                if s >= t0 && s <= t1 {
                    let _ = write!(ticks_d, "M{} {}v5", num(frame.x.at(s)), num(y + 1.0));
                }
            }
            svg.path(&ticks_d, "#000000", 1.0, "none", 1.0);
            y += ROW_H + ROW_GAP;
        }
    }
    svg.text_vertical(14.0, TOP + plot_h / 2.0, 12.0, "membrane potential (mV)");

    // A shared time axis below the last row, and the event marks through every row.
    let axis = Frame::new(LEFT, TOP, plot_w, y - TOP - ROW_GAP, (t0, t1), (0.0, 1.0));
    svg.line(
        LEFT,
        axis.bottom(),
        LEFT + plot_w,
        axis.bottom(),
        "#000000",
        1.0,
    );
    axis.x_axis(&mut svg, "time (s)", true);
    for (t, label) in p.marks {
        if *t >= t0 && *t <= t1 {
            let px = axis.x.at(*t);
            svg.path(
                &format!("M{} {}V{}", num(px), num(TOP), num(axis.bottom())),
                "#666666",
                0.8,
                "none",
                1.0,
            );
            svg.text(px, TOP - 4.0, Anchor::Middle, 11.0, label);
        }
    }
    svg.finish()
}
