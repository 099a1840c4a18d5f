//! The entrainment figure: one network run twice, with its contact afferents and without
//! them: how far the body got (pelvis forward position over time) above the rhythm
//! generator's spikes in both runs.

use super::lines::{line_plot_svg, Line, LinePlot};
use super::raster::{raster_svg, Raster};
use super::svg::{num, Svg};
use super::Spike;

/// One of the runs compared.
#[derive(Clone, Copy, Debug)]
pub struct EntrainmentRun<'a> {
    /// Legend label ("intact"), short enough for the legend and the raster rows.
    pub label: &'a str,
    /// Sample times, s.
    pub t: &'a [f64],
    /// Pelvis forward position, m, one per sample.
    pub x: &'a [f64],
    /// Spike times (s) of the rhythm generator's neurons, one slice per neuron.
    pub spikes: &'a [Vec<f64>],
    /// When the body fell, s (the run may go on after it: the network keeps its rhythm).
    pub fell_at: Option<f64>,
}

/// Renders the comparison: a line plot of the pelvis position of every run (on the time axis
/// of the longest), and below it a raster with one row per run and rhythm-generator neuron.
/// `neurons` names the spike slices of every run, in order.
#[must_use]
pub fn entrainment_svg(title: &str, neurons: &[String], runs: &[EntrainmentRun<'_>]) -> String {
    // The line plot needs one x for all lines: the longest run's, the shorter ones padded
    // with their last position (a fallen body stays where it fell).
    let longest = runs
        .iter()
        .map(|r| r.t)
        .max_by_key(|t| t.len())
        .unwrap_or(&[]);
    let padded: Vec<Vec<f64>> = runs
        .iter()
        .map(|r| {
            let last = r.x.last().copied().unwrap_or(0.0);
            (0..longest.len())
                .map(|i| r.x.get(i).copied().unwrap_or(last))
                .collect()
        })
        .collect();
    // The legend says when a body fell: its position line goes on, lying where it fell.
    let labels: Vec<String> = runs
        .iter()
        .map(|r| match r.fell_at {
            Some(t) => format!("{} (fell at {t:.1} s)", r.label),
            None => r.label.to_string(),
        })
        .collect();
    let lines: Vec<Line<'_>> = labels
        .iter()
        .zip(&padded)
        .map(|(label, y)| Line { label, y })
        .collect();
    let top = line_plot_svg(&LinePlot {
        title,
        x_label: "time (s)",
        y_label: "pelvis forward position (m)",
        x: longest,
        lines: &lines,
    });
    let mut names = Vec::new();
    let mut spikes = Vec::new();
    for r in runs {
        for (k, n) in neurons.iter().enumerate() {
            let row = names.len();
            names.push(format!("{n} ({})", r.label));
            if let Some(ts) = r.spikes.get(k) {
                spikes.extend(ts.iter().map(|&time_s| Spike { time_s, row }));
            }
        }
    }
    let t_end = longest.last().copied().unwrap_or(1.0);
    let bottom = raster_svg(&Raster {
        title: "Rhythm generator spikes",
        names: &names,
        spikes: &spikes,
        t_start: 0.0,
        t_end,
    });
    stack(&[top, bottom])
}

/// Stacks SVG documents vertically into one document as wide as the widest.
fn stack(parts: &[String]) -> String {
    let size = |doc: &str, attr: &str| -> f64 {
        let key = format!("{attr}=\"");
        doc.find(&key)
            .and_then(|i| {
                let rest = &doc[i + key.len()..];
                rest[..rest.find('"')?].parse().ok()
            })
            .unwrap_or(0.0)
    };
    let width = parts.iter().map(|p| size(p, "width")).fold(0.0, f64::max);
    let height: f64 = parts.iter().map(|p| size(p, "height")).sum();
    let mut svg = Svg::new(width, height);
    let mut y = 0.0;
    for p in parts {
        svg.raw(&format!("<g transform=\"translate(0 {})\">\n", num(y)));
        svg.raw(p);
        svg.raw("</g>\n");
        y += size(p, "height");
    }
    svg.finish()
}
