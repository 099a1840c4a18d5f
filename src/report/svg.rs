//! A small SVG writer and the plot frame shared by every figure.
//!
//! Coordinates are written with one decimal (a tenth of a pixel is below what any viewer
//! resolves) through [`num`], which never prints `-0.0`, so the same data gives the same
//! bytes on every run and machine. Non-finite data points are skipped (a trace with a gap,
//! never a path with `NaN` in it).
//!
//! No element carries an `id`: several figures are inlined into one HTML page, where ids
//! would collide.

use std::fmt::Write as _;

/// The font stack of every label: generic families only, so nothing depends on a font file.
const FONT: &str = "Helvetica, Arial, sans-serif";

/// Formats a coordinate with one decimal, without `-0.0`, dropping a trailing `.0`.
pub(crate) fn num(x: f64) -> String {
    if !x.is_finite() {
        return "0".to_owned();
    }
    let r = (x * 10.0).round() / 10.0;
    let r = if r == 0.0 { 0.0 } else { r };
    let s = format!("{r:.1}");
    match s.strip_suffix(".0") {
        Some(int) => int.to_owned(),
        None => s,
    }
}

/// Escapes text for an SVG/XML text node or attribute value.
pub(crate) fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            // Control characters are not allowed in XML 1.0 text.
            c if (c as u32) < 0x20 && c != '\t' && c != '\n' && c != '\r' => {}
            c => out.push(c),
        }
    }
    out
}

/// Text anchor of a label.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Anchor {
    Start,
    Middle,
    End,
}

impl Anchor {
    fn as_str(self) -> &'static str {
        match self {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        }
    }
}

/// An SVG document being written.
pub(crate) struct Svg {
    buf: String,
}

impl Svg {
    /// Starts a document of `w × h` pixels with a white background.
    pub(crate) fn new(w: f64, h: f64) -> Svg {
        let mut buf = String::with_capacity(16 * 1024);
        let _ = write!(
            buf,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" \
             viewBox=\"0 0 {w} {h}\" font-family=\"{FONT}\" font-size=\"12\">\n\
             <rect x=\"0\" y=\"0\" width=\"{w}\" height=\"{h}\" fill=\"#ffffff\"/>\n",
            w = num(w),
            h = num(h),
        );
        Svg { buf }
    }

    /// A text label; `rotate` turns it by −90° about its anchor (for a y-axis title).
    pub(crate) fn text(&mut self, x: f64, y: f64, anchor: Anchor, size: f64, s: &str) {
        let _ = writeln!(
            self.buf,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"{}\" font-size=\"{}\">{}</text>",
            num(x),
            num(y),
            anchor.as_str(),
            num(size),
            esc(s)
        );
    }

    /// A text label turned by −90° about its anchor point (a y-axis title).
    pub(crate) fn text_vertical(&mut self, x: f64, y: f64, size: f64, s: &str) {
        let _ = writeln!(
            self.buf,
            "<text x=\"{x}\" y=\"{y}\" text-anchor=\"middle\" font-size=\"{}\" \
             transform=\"rotate(-90 {x} {y})\">{}</text>",
            num(size),
            esc(s),
            x = num(x),
            y = num(y),
        );
    }

    /// A bold title.
    pub(crate) fn title(&mut self, x: f64, y: f64, anchor: Anchor, s: &str) {
        let _ = writeln!(
            self.buf,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"{}\" font-size=\"14\" font-weight=\"bold\">{}</text>",
            num(x),
            num(y),
            anchor.as_str(),
            esc(s)
        );
    }

    /// A straight line.
    pub(crate) fn line(&mut self, x1: f64, y1: f64, x2: f64, y2: f64, stroke: &str, width: f64) {
        let _ = writeln!(
            self.buf,
            "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{stroke}\" stroke-width=\"{}\"/>",
            num(x1),
            num(y1),
            num(x2),
            num(y2),
            num(width)
        );
    }

    /// A rectangle outline (`fill` "none") or a filled one.
    pub(crate) fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, fill: &str, stroke: &str) {
        let _ = writeln!(
            self.buf,
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{fill}\" stroke=\"{stroke}\"/>",
            num(x),
            num(y),
            num(w),
            num(h)
        );
    }

    /// A path with the given `d`; `fill` is "none" for a line.
    pub(crate) fn path(&mut self, d: &str, stroke: &str, width: f64, fill: &str, opacity: f64) {
        if d.is_empty() {
            return;
        }
        let _ = write!(
            self.buf,
            "<path d=\"{d}\" stroke=\"{stroke}\" stroke-width=\"{}\" fill=\"{fill}\"",
            num(width)
        );
        if opacity < 1.0 {
            let _ = write!(self.buf, " fill-opacity=\"{}\"", opacity.clamp(0.0, 1.0));
        }
        self.buf.push_str(" stroke-linejoin=\"round\"/>\n");
    }

    /// Raw markup written by a caller that escaped it already (an embedded figure).
    pub(crate) fn raw(&mut self, s: &str) {
        self.buf.push_str(s);
    }

    /// Ends the document.
    pub(crate) fn finish(mut self) -> String {
        self.buf.push_str("</svg>\n");
        self.buf
    }
}

/// A linear map from a data interval onto a pixel interval.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Scale {
    d0: f64,
    d1: f64,
    p0: f64,
    p1: f64,
}

impl Scale {
    /// Maps `[d0, d1]` onto `[p0, p1]`. A degenerate data interval is widened so that the map
    /// stays finite.
    pub(crate) fn new(d0: f64, d1: f64, p0: f64, p1: f64) -> Scale {
        let (d0, d1) = widen(d0, d1);
        Scale { d0, d1, p0, p1 }
    }

    /// The pixel coordinate of `d`.
    pub(crate) fn at(&self, d: f64) -> f64 {
        self.p0 + (d - self.d0) / (self.d1 - self.d0) * (self.p1 - self.p0)
    }

    /// The data interval (after widening).
    pub(crate) fn domain(&self) -> (f64, f64) {
        (self.d0, self.d1)
    }
}

/// Makes `[lo, hi]` a usable, finite, non-empty interval.
pub(crate) fn widen(lo: f64, hi: f64) -> (f64, f64) {
    let (lo, hi) = match (lo.is_finite(), hi.is_finite()) {
        (true, true) => (lo.min(hi), lo.max(hi)),
        (true, false) => (lo, lo),
        (false, true) => (hi, hi),
        (false, false) => (0.0, 1.0),
    };
    if hi - lo > 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        (lo, hi)
    } else {
        let pad = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
        (lo - pad, hi + pad)
    }
}

/// The finite minimum and maximum of some values (`None` when there is no finite one).
pub(crate) fn extent<'a>(values: impl IntoIterator<Item = &'a f64>) -> Option<(f64, f64)> {
    let mut out: Option<(f64, f64)> = None;
    for &v in values {
        if v.is_finite() {
            out = Some(match out {
                None => (v, v),
                Some((lo, hi)) => (lo.min(v), hi.max(v)),
            });
        }
    }
    out
}

/// Round tick positions covering `[lo, hi]`, about `target` of them, in steps of 1, 2 or 5
/// times a power of ten; and the number of decimals their labels need.
pub(crate) fn ticks(lo: f64, hi: f64, target: usize) -> (Vec<f64>, usize) {
    let (lo, hi) = widen(lo, hi);
    let target = target.max(1) as f64;
    let raw = (hi - lo) / target;
    let mag = 10f64.powf(raw.log10().floor());
    // The round step whose tick count is closest to the target (the smaller step on a tie).
    let mut step = mag;
    let mut best = f64::INFINITY;
    for m in [1.0, 2.0, 5.0, 10.0] {
        let s = m * mag;
        let miss = ((hi - lo) / s - target).abs();
        if miss < best - 1e-9 {
            best = miss;
            step = s;
        }
    }
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    // A guard against absurd ranges: never more than a few hundred ticks.
    let last = last.min(first + 500);
    let v = (first..=last).map(|k| k as f64 * step).collect();
    (v, decimals)
}

/// A tick label with `decimals` decimals and without `-0`.
pub(crate) fn tick_label(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_owned()
    } else {
        s
    }
}

/// A rectangular plot area with its two scales.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Frame {
    pub(crate) left: f64,
    pub(crate) top: f64,
    pub(crate) width: f64,
    pub(crate) height: f64,
    pub(crate) x: Scale,
    pub(crate) y: Scale,
}

impl Frame {
    /// A frame at `(left, top)` of `width × height` pixels showing `x_dom × y_dom`.
    pub(crate) fn new(
        left: f64,
        top: f64,
        width: f64,
        height: f64,
        x_dom: (f64, f64),
        y_dom: (f64, f64),
    ) -> Frame {
        Frame {
            left,
            top,
            width,
            height,
            x: Scale::new(x_dom.0, x_dom.1, left, left + width),
            y: Scale::new(y_dom.0, y_dom.1, top + height, top),
        }
    }

    /// The bottom edge in pixels.
    pub(crate) fn bottom(&self) -> f64 {
        self.top + self.height
    }

    /// The right edge in pixels.
    pub(crate) fn right(&self) -> f64 {
        self.left + self.width
    }

    /// The border of the frame.
    pub(crate) fn border(&self, svg: &mut Svg) {
        svg.rect(
            self.left,
            self.top,
            self.width,
            self.height,
            "none",
            "#000000",
        );
    }

    /// Ticks and labels along the bottom edge, and the axis title below them. With
    /// `labels` false only the tick marks are drawn (a panel above another that has them).
    pub(crate) fn x_axis(&self, svg: &mut Svg, title: &str, labels: bool) {
        let (lo, hi) = self.x.domain();
        let (ts, dec) = ticks(lo, hi, (self.width / 80.0).max(2.0) as usize);
        for t in ts {
            let px = self.x.at(t);
            svg.line(px, self.bottom(), px, self.bottom() + 4.0, "#000000", 1.0);
            if labels {
                svg.text(
                    px,
                    self.bottom() + 16.0,
                    Anchor::Middle,
                    11.0,
                    &tick_label(t, dec),
                );
            }
        }
        if labels && !title.is_empty() {
            svg.text(
                self.left + self.width / 2.0,
                self.bottom() + 34.0,
                Anchor::Middle,
                12.0,
                title,
            );
        }
    }

    /// Ticks, labels and light grid lines along the left edge, and the axis title.
    pub(crate) fn y_axis(&self, svg: &mut Svg, title: &str) {
        let (lo, hi) = self.y.domain();
        let (ts, dec) = ticks(lo, hi, (self.height / 40.0).max(2.0) as usize);
        for t in ts {
            let py = self.y.at(t);
            svg.line(self.left, py, self.right(), py, "#e6e6e6", 1.0);
            svg.line(self.left - 4.0, py, self.left, py, "#000000", 1.0);
            svg.text(
                self.left - 6.0,
                py + 4.0,
                Anchor::End,
                11.0,
                &tick_label(t, dec),
            );
        }
        if !title.is_empty() {
            svg.text_vertical(self.left - 42.0, self.top + self.height / 2.0, 12.0, title);
        }
    }

    /// A polyline through the finite points `(x[i], y[i])`, broken at non-finite ones, as
    /// the `d` of a path.
    pub(crate) fn polyline(&self, x: &[f64], y: &[f64]) -> String {
        let mut d = String::new();
        let mut pen_down = false;
        for (&xi, &yi) in x.iter().zip(y) {
            if !(xi.is_finite() && yi.is_finite()) {
                pen_down = false;
                continue;
            }
            let c = if pen_down { 'L' } else { 'M' };
            let _ = write!(d, "{c}{} {}", num(self.x.at(xi)), num(self.y.at(yi)));
            pen_down = true;
        }
        d
    }

    /// A closed area between `lo` and `hi` over `x`, as the `d` of a path. Points where any
    /// value is not finite are skipped.
    pub(crate) fn band(&self, x: &[f64], lo: &[f64], hi: &[f64]) -> String {
        let pts: Vec<(f64, f64, f64)> = x
            .iter()
            .zip(lo)
            .zip(hi)
            .filter(|((a, b), c)| a.is_finite() && b.is_finite() && c.is_finite())
            .map(|((a, b), c)| (*a, *b, *c))
            .collect();
        if pts.len() < 2 {
            return String::new();
        }
        let mut d = String::new();
        for (i, (xi, _, h)) in pts.iter().enumerate() {
            let c = if i == 0 { 'M' } else { 'L' };
            let _ = write!(d, "{c}{} {}", num(self.x.at(*xi)), num(self.y.at(*h)));
        }
        for (xi, l, _) in pts.iter().rev() {
            let _ = write!(d, "L{} {}", num(self.x.at(*xi)), num(self.y.at(*l)));
        }
        d.push('Z');
        d
    }
}

/// Thins a sampled signal for drawing: keeps, for each of `columns` equal slices of the
/// time axis, the first sample and the minimum and maximum in time order, so that a spike
/// one sample wide still reaches its peak on the plot. Samples must be in time order.
pub(crate) fn minmax_decimate(t: &[f64], v: &[f64], columns: usize) -> (Vec<f64>, Vec<f64>) {
    let n = t.len().min(v.len());
    if n <= 3 * columns.max(1) {
        return (t[..n].to_vec(), v[..n].to_vec());
    }
    let (t0, t1) = (t[0], t[n - 1]);
    let span = (t1 - t0).max(f64::MIN_POSITIVE);
    let mut keep: Vec<usize> = Vec::with_capacity(3 * columns + 2);
    let mut i = 0;
    while i < n {
        let col = (((t[i] - t0) / span) * columns as f64).floor() as i64;
        let start = i;
        let (mut imin, mut imax) = (i, i);
        while i < n && (((t[i] - t0) / span) * columns as f64).floor() as i64 == col {
            if v[i] < v[imin] {
                imin = i;
            }
            if v[i] > v[imax] {
                imax = i;
            }
            i += 1;
        }
        let mut group = [start, imin, imax, i - 1];
        group.sort_unstable();
        for g in group {
            if keep.last() != Some(&g) {
                keep.push(g);
            }
        }
    }
    (
        keep.iter().map(|&k| t[k]).collect(),
        keep.iter().map(|&k| v[k]).collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_have_no_negative_zero() {
        assert_eq!(num(-0.01), "0");
        assert_eq!(num(3.0), "3");
        assert_eq!(num(2.25), "2.3");
        assert_eq!(num(-1.44), "-1.4");
        assert_eq!(num(f64::NAN), "0");
        assert_eq!(tick_label(-0.0, 1), "0.0");
        assert_eq!(tick_label(-0.5, 1), "-0.5");
    }

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        let (t, dec) = ticks(0.0, 2.0, 5);
        assert_eq!(t, vec![0.0, 0.5, 1.0, 1.5, 2.0]);
        assert_eq!(dec, 1);
        let (t, dec) = ticks(-70.0, 20.0, 4);
        assert_eq!(dec, 0);
        assert_eq!(t, vec![-60.0, -40.0, -20.0, 0.0, 20.0]);
        let (t, dec) = ticks(0.0, 0.0042, 4);
        assert_eq!(dec, 3);
        assert_eq!(t.len(), 5, "{t:?}");
    }

    #[test]
    fn widening_a_point_gives_an_interval() {
        let (lo, hi) = widen(5.0, 5.0);
        assert!(lo < 5.0 && hi > 5.0);
        let (lo, hi) = widen(f64::NAN, f64::INFINITY);
        assert_eq!((lo, hi), (0.0, 1.0));
    }

    #[test]
    fn escaping_covers_markup() {
        assert_eq!(esc("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
    }

    #[test]
    fn decimation_keeps_a_one_sample_spike() {
        let t: Vec<f64> = (0..10_000).map(|i| f64::from(i) * 1e-4).collect();
        let mut v = vec![-0.06; 10_000];
        v[4321] = 0.03;
        let (dt, dv) = minmax_decimate(&t, &v, 100);
        assert!(dt.len() <= 4 * 100 + 2, "{}", dt.len());
        assert!(dv.contains(&0.03));
        assert!(dt.windows(2).all(|w| w[0] <= w[1]));
    }

    #[test]
    fn polyline_breaks_at_nan() {
        let f = Frame::new(0.0, 0.0, 100.0, 100.0, (0.0, 1.0), (0.0, 1.0));
        let d = f.polyline(&[0.0, 0.5, 1.0], &[0.0, f64::NAN, 1.0]);
        assert_eq!(d, "M0 100M100 0");
    }
}
