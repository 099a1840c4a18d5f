//! Line plots over time: the generic figure, and the contact forces of the feet.

use super::svg::{extent, minmax_decimate, Anchor, Frame, Svg};
use super::PALETTE;

/// One labelled series, sampled at [`LinePlot::x`].
#[derive(Clone, Copy, Debug)]
pub struct Line<'a> {
    /// Legend label.
    pub label: &'a str,
    /// Values, one per x.
    pub y: &'a [f64],
}

/// What a line plot shows.
#[derive(Clone, Copy, Debug)]
pub struct LinePlot<'a> {
    /// Figure title.
    pub title: &'a str,
    /// x-axis title, with its unit.
    pub x_label: &'a str,
    /// y-axis title, with its unit.
    pub y_label: &'a str,
    /// Sample positions, increasing.
    pub x: &'a [f64],
    /// The series.
    pub lines: &'a [Line<'a>],
}

const WIDTH: f64 = 900.0;
const HEIGHT: f64 = 320.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 170.0;
const TOP: f64 = 36.0;
const BOTTOM: f64 = 50.0;

/// Renders a line plot as an SVG document, with a legend on the right.
#[must_use]
pub fn line_plot_svg(p: &LinePlot<'_>) -> String {
    let mut svg = Svg::new(WIDTH, HEIGHT);
    svg.title(LEFT, 22.0, Anchor::Start, p.title);
    let x_ext = extent(p.x).unwrap_or((0.0, 1.0));
    let mut y_ext = extent(p.lines.iter().flat_map(|l| l.y.iter())).unwrap_or((0.0, 1.0));
    let pad = (y_ext.1 - y_ext.0).abs().max(1e-9) * 0.05;
    y_ext = (y_ext.0 - pad, y_ext.1 + pad);
    // The legend's column grows with its longest label (about 6.5 px a character at 11 px)
    // rather than letting the label run off the page; the frame gives up the width, but
    // keeps at least half of the figure.
    let right = p
        .lines
        .iter()
        .map(|l| 48.0 + 6.5 * l.label.chars().count() as f64)
        .fold(RIGHT, f64::max)
        .min(0.5 * WIDTH);
    let frame = Frame::new(
        LEFT,
        TOP,
        WIDTH - LEFT - right,
        HEIGHT - TOP - BOTTOM,
        x_ext,
        y_ext,
    );
    frame.y_axis(&mut svg, p.y_label);
    frame.x_axis(&mut svg, p.x_label, true);
    let columns = frame.width as usize;
    for (i, l) in p.lines.iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        let n = l.y.len().min(p.x.len());
        let (dx, dy) = minmax_decimate(&p.x[..n], &l.y[..n], columns);
        svg.path(&frame.polyline(&dx, &dy), colour, 1.2, "none", 1.0);
        let ly = TOP + 10.0 + i as f64 * 18.0;
        let lx = frame.right() + 12.0;
        svg.line(lx, ly, lx + 22.0, ly, colour, 2.0);
        svg.text(lx + 28.0, ly + 4.0, Anchor::Start, 11.0, l.label);
    }
    frame.border(&mut svg);
    svg.finish()
}

/// The contact forces of the feet (N) over time (s): one line per sensor.
#[must_use]
pub fn contact_forces_svg(t: &[f64], forces: &[Line<'_>]) -> String {
    line_plot_svg(&LinePlot {
        title: "Ground contact forces",
        x_label: "time (s)",
        y_label: "force (N)",
        x: t,
        lines: forces,
    })
}
