//! The spike raster: one row per neuron (top to bottom in the order given), a tick per spike,
//! time in seconds along x.

use super::svg::{num, Anchor, Frame, Svg};
use super::{Spike, PALETTE};
use std::fmt::Write as _;

/// What a raster shows.
#[derive(Clone, Copy, Debug)]
pub struct Raster<'a> {
    /// Figure title.
    pub title: &'a str,
    /// Row labels, top to bottom; [`Spike::row`] indexes this.
    pub names: &'a [String],
    /// The spikes, in any order. Spikes with a row past `names` or a time outside the
    /// window are not drawn.
    pub spikes: &'a [Spike],
    /// The time window (s).
    pub t_start: f64,
    /// End of the time window (s).
    pub t_end: f64,
}

/// Plot width in pixels.
const WIDTH: f64 = 900.0;
const LEFT: f64 = 150.0;
const RIGHT: f64 = 20.0;
const TOP: f64 = 36.0;
const BOTTOM: f64 = 50.0;

/// Renders a spike raster as an SVG document.
#[must_use]
pub fn raster_svg(r: &Raster<'_>) -> String {
    let rows = r.names.len().max(1);
    // Rows shrink as they multiply, but stay readable; the figure grows instead.
    let row_h = (480.0 / rows as f64).clamp(10.0, 28.0);
    let plot_h = row_h * rows as f64;
    let height = TOP + plot_h + BOTTOM;
    let mut svg = Svg::new(WIDTH, height);
    let frame = Frame::new(
        LEFT,
        TOP,
        WIDTH - LEFT - RIGHT,
        plot_h,
        (r.t_start, r.t_end),
        (0.0, rows as f64),
    );
    svg.title(LEFT, 22.0, Anchor::Start, r.title);
    frame.x_axis(&mut svg, "time (s)", true);

    let label_size = (row_h - 2.0).min(11.0);
    for (i, name) in r.names.iter().enumerate() {
        let y_mid = TOP + (i as f64 + 0.5) * row_h;
        if i % 2 == 1 {
            svg.rect(
                LEFT,
                TOP + i as f64 * row_h,
                frame.width,
                row_h,
                "#f4f4f4",
                "none",
            );
        }
        svg.text(
            LEFT - 6.0,
            y_mid + label_size * 0.35,
            Anchor::End,
            label_size,
            name,
        );
    }
    svg.text_vertical(16.0, TOP + plot_h / 2.0, 12.0, "neuron");

    // One path per row: each spike a vertical tick filling 80 % of the row.
    let mut paths: Vec<String> = vec![String::new(); r.names.len()];
    let (t0, t1) = (r.t_start.min(r.t_end), r.t_start.max(r.t_end));
    for s in r.spikes {
        if s.row >= r.names.len() || !(s.time_s >= t0 && s.time_s <= t1) {
            continue;
        }
        let x = frame.x.at(s.time_s);
        let y = TOP + (s.row as f64 + 0.1) * row_h;
        let _ = write!(paths[s.row], "M{} {}v{}", num(x), num(y), num(row_h * 0.8));
    }
    for (i, d) in paths.iter().enumerate() {
        svg.path(d, PALETTE[i % PALETTE.len()], 1.2, "none", 1.0);
    }
    frame.border(&mut svg);
    svg.finish()
}
