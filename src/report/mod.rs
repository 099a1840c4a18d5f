//! Plots and the HTML report.
//!
//! Every figure is a function from plain data (slices and small structs, never file paths)
//! to an SVG document as a `String`. The same data always gives the same bytes: numbers are
//! printed with fixed precision, nothing depends on a clock, a font file, or hash order.
//!
//! The SVG is written by hand rather than with a plotting crate: the figures are simple
//! (lines, bands, ticks), and a plotting crate lays out text by measuring glyphs from system
//! font files, which ties the output bytes to the machine and pulls in a font stack. Here,
//! labels are `<text>` elements with generic font families, laid out by fixed offsets.
//!
//! Units: time in seconds, membrane potentials handed in as volts (drawn in mV), angles in
//! degrees, forces in newtons.

mod entrainment;
mod gait;
mod html;
mod lines;
mod potentials;
mod raster;
mod run;
mod svg;
#[cfg(test)]
mod tests;

pub use entrainment::{entrainment_svg, EntrainmentRun};
pub use gait::{
    cycle_band, cycle_panels_svg, cycle_pct, joint_angles_svg, parse_gait_reference, Band,
    CyclePanel, GaitCycle,
};
pub use html::{report_html, Figure, ReportPage};
pub use lines::{contact_forces_svg, line_plot_svg, Line, LinePlot};
pub use potentials::{potentials_svg, PotentialPanel, Potentials, VoltageRow};
pub use raster::{raster_svg, Raster};
pub use run::{cycle_frames, write_run_report, LegAngles, RunData};

/// One spike of a raster: its time and its row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spike {
    /// Time of the spike (s).
    pub time_s: f64,
    /// Row of the raster (index into its names).
    pub row: usize,
}

/// Line colours, cycled per row or series (colour-blind-safe Tableau 10).
const PALETTE: [&str; 10] = [
    "#4e79a7", "#e15759", "#59a14f", "#f28e2b", "#b07aa1", "#76b7b2", "#edc948", "#ff9da7",
    "#9c755f", "#bab0ac",
];
