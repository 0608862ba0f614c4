//! SVG plotting for the report.
//!
//! This module knows no physics: it takes plain data (series of points, labels, ranges) and
//! returns SVG documents as strings. It is built on `plotters` with only its SVG backend, so no
//! font library is involved: text is written as SVG `<text>` elements and rendered by whatever
//! views the SVG (layout uses a fixed average glyph-width estimate).
//!
//! Three kinds of figure are provided:
//!
//! * [`xy_plot`]: scatter/line chart of several series with a legend, optionally log–log;
//! * [`complex_plane`]: eigenvalues in the complex plane, with zero axes and symmetric ranges;
//! * [`root_locus`]: points coloured by a parameter (viridis) with a colour bar, plus overlays.
//!
//! All output is deterministic: identical inputs give byte-identical SVG. Non-finite points are
//! skipped, empty inputs still give a valid (empty) figure.

use std::ops::Range;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// An sRGB colour (8 bits per channel).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    fn to_plotters(self) -> RGBColor {
        RGBColor(self.0, self.1, self.2)
    }

    /// Linear interpolation between two colours, `t` in `[0, 1]`.
    fn lerp(self, other: Rgb, t: f64) -> Rgb {
        let mix = |a: u8, b: u8| (f64::from(a) + (f64::from(b) - f64::from(a)) * t).round() as u8;
        Rgb(
            mix(self.0, other.0),
            mix(self.1, other.1),
            mix(self.2, other.2),
        )
    }
}

/// The Okabe–Ito colour-blind-safe palette, ordered for use on a white background
/// (blue, vermillion, bluish green, orange, reddish purple, sky blue, black, yellow).
pub const OKABE_ITO: [Rgb; 8] = [
    Rgb(0x00, 0x72, 0xB2),
    Rgb(0xD5, 0x5E, 0x00),
    Rgb(0x00, 0x9E, 0x73),
    Rgb(0xE6, 0x9F, 0x00),
    Rgb(0xCC, 0x79, 0xA7),
    Rgb(0x56, 0xB4, 0xE9),
    Rgb(0x00, 0x00, 0x00),
    Rgb(0xF0, 0xE4, 0x42),
];

/// Control points of the viridis colour map at t = 0, 1/8, ..., 1.
const VIRIDIS: [Rgb; 9] = [
    Rgb(0x44, 0x01, 0x54),
    Rgb(0x48, 0x28, 0x78),
    Rgb(0x3E, 0x49, 0x89),
    Rgb(0x31, 0x68, 0x8E),
    Rgb(0x26, 0x82, 0x8E),
    Rgb(0x1F, 0x9E, 0x89),
    Rgb(0x35, 0xB7, 0x79),
    Rgb(0x6E, 0xCE, 0x58),
    Rgb(0xFD, 0xE7, 0x25),
];

/// The viridis colour map (perceptually uniform, colour-blind friendly), piecewise-linear
/// between nine control points. `t` is clamped to `[0, 1]`; NaN maps to the low end.
pub fn viridis(t: f64) -> Rgb {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let s = t * (VIRIDIS.len() - 1) as f64;
    let i = (s.floor() as usize).min(VIRIDIS.len() - 2);
    VIRIDIS[i].lerp(VIRIDIS[i + 1], s - i as f64)
}

const GRID: RGBColor = RGBColor(0xDD, 0xDD, 0xDD);
const GRID_LIGHT: RGBColor = RGBColor(0xF0, 0xF0, 0xF0);
const ZERO_AXIS: RGBColor = RGBColor(0x55, 0x55, 0x55);
const LEGEND_BORDER: RGBColor = RGBColor(0xAA, 0xAA, 0xAA);

/// Where the legend goes inside the plotting area.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LegendPosition {
    /// The corner that covers the fewest data points (ties: upper right, upper left,
    /// lower right, lower left).
    #[default]
    Auto,
    /// Upper right corner.
    UpperRight,
    /// Upper left corner.
    UpperLeft,
    /// Lower right corner.
    LowerRight,
    /// Lower left corner.
    LowerLeft,
    /// Outside the plotting area, to its right, top-aligned (the plot gets narrower).
    OutsideRight,
    /// No legend.
    Hidden,
}

/// Aspect policy of the complex-plane figures ([`complex_plane`], [`root_locus`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Aspect {
    /// Equal scale on both axes unless the real and imaginary extents differ by more than a
    /// factor of 10 (in pixels), in which case each axis is scaled to its own data so that
    /// e.g. real parts of 1e-4 next to imaginary parts of 4 stay readable.
    #[default]
    Auto,
    /// Always one unit per pixel on both axes.
    Equal,
    /// Each axis scaled to its own data (still symmetric about zero); if one extent is
    /// zero, the equal scale of the other is used.
    Free,
}

/// Visual settings shared by all figures.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotStyle {
    /// Figure width in pixels.
    pub width: u32,
    /// Figure height in pixels.
    pub height: u32,
    /// CSS font family written into the SVG.
    pub font_family: &'static str,
    /// Font size of tick and axis labels in SVG pixels (the title is 1.25 times larger).
    pub font_size: u32,
    /// Series colours; [`Series::color`] indexes this (modulo 8).
    pub palette: [Rgb; 8],
    /// Marker radius in pixels.
    pub marker_size: u32,
    /// Width of series lines in pixels.
    pub line_width: u32,
    /// Legend placement.
    pub legend: LegendPosition,
    /// Aspect policy for complex-plane figures.
    pub aspect: Aspect,
}

impl Default for PlotStyle {
    fn default() -> Self {
        PlotStyle {
            width: 720,
            height: 480,
            font_family: "sans-serif",
            font_size: 14,
            palette: OKABE_ITO,
            marker_size: 4,
            line_width: 2,
            legend: LegendPosition::Auto,
            aspect: Aspect::Auto,
        }
    }
}

impl PlotStyle {
    /// Sets the figure size in pixels.
    pub fn with_size(mut self, width: u32, height: u32) -> Self {
        self.width = width;
        self.height = height;
        self
    }

    /// Sets the font family and size.
    pub fn with_font(mut self, family: &'static str, size: u32) -> Self {
        self.font_family = family;
        self.font_size = size;
        self
    }

    /// Sets the legend placement.
    pub fn with_legend(mut self, legend: LegendPosition) -> Self {
        self.legend = legend;
        self
    }

    /// Sets the aspect policy of complex-plane figures.
    pub fn with_aspect(mut self, aspect: Aspect) -> Self {
        self.aspect = aspect;
        self
    }

    /// Sets the marker radius in pixels.
    pub fn with_marker_size(mut self, radius: u32) -> Self {
        self.marker_size = radius;
        self
    }

    /// Sets the line width in pixels.
    pub fn with_line_width(mut self, width: u32) -> Self {
        self.line_width = width;
        self
    }

    fn color(&self, index: usize) -> RGBColor {
        self.palette[index % self.palette.len()].to_plotters()
    }
}

/// Marker shape of a series.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Marker {
    /// Filled circle (`<circle>`).
    Circle,
    /// Diagonal cross, drawn as one filled outline (`<polygon>`).
    Cross,
    /// Filled square (`<rect>`).
    Square,
    /// Filled upward triangle (`<polygon>`).
    Triangle,
    /// Circle outline (`<circle>` with no fill).
    HollowCircle,
}

/// One data series.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend label; an empty label keeps the series out of the legend.
    pub label: String,
    /// Data points `(x, y)`; non-finite points are skipped (and break lines).
    pub points: Vec<(f64, f64)>,
    /// Marker drawn at each point, if any. A series with neither marker nor line is drawn
    /// with circles so that it never vanishes.
    pub marker: Option<Marker>,
    /// Whether consecutive points are joined by a line.
    pub line: bool,
    /// Whether that line is dashed (dashes and gaps of a few line widths, in pixels).
    pub dashed: bool,
    /// Index into [`PlotStyle::palette`] (taken modulo its length).
    pub color: usize,
}

impl Series {
    /// A scatter series with circle markers in palette colour 0.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            label: label.into(),
            points,
            marker: Some(Marker::Circle),
            line: false,
            dashed: false,
            color: 0,
        }
    }

    /// A line series without markers in palette colour 0.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            marker: None,
            line: true,
            ..Series::new(label, points)
        }
    }

    /// Sets the marker (or none).
    pub fn with_marker(mut self, marker: Option<Marker>) -> Self {
        self.marker = marker;
        self
    }

    /// Sets whether points are joined by a line.
    pub fn with_line(mut self, line: bool) -> Self {
        self.line = line;
        self
    }

    /// Draws the line dashed (implies a line).
    pub fn with_dash(mut self, dashed: bool) -> Self {
        self.dashed = dashed;
        self.line |= dashed;
        self
    }

    /// Sets the palette index.
    pub fn with_color(mut self, color: usize) -> Self {
        self.color = color;
        self
    }

    fn effective_marker(&self) -> Option<Marker> {
        match (self.marker, self.line) {
            (None, false) => Some(Marker::Circle),
            (m, _) => m,
        }
    }
}

/// Title, labels and scales of an [`xy_plot`].
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Axes {
    /// Figure title (may be empty).
    pub title: String,
    /// Label of the horizontal axis (an empty label is shown as "x").
    pub x_label: String,
    /// Label of the vertical axis (an empty label is shown as "y").
    pub y_label: String,
    /// Fixed horizontal range; `None` fits the data with a little padding.
    pub x_range: Option<(f64, f64)>,
    /// Fixed vertical range; `None` fits the data with a little padding.
    pub y_range: Option<(f64, f64)>,
    /// Logarithmic horizontal axis (non-positive x values are skipped).
    pub log_x: bool,
    /// Logarithmic vertical axis (non-positive y values are skipped).
    pub log_y: bool,
}

impl Axes {
    /// Linear axes with the given title and labels and automatic ranges.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Axes {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Axes::default()
        }
    }

    /// Fixes the horizontal range.
    pub fn with_x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x_range = Some((lo, hi));
        self
    }

    /// Fixes the vertical range.
    pub fn with_y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }

    /// Sets logarithmic scales.
    pub fn with_log(mut self, log_x: bool, log_y: bool) -> Self {
        self.log_x = log_x;
        self.log_y = log_y;
        self
    }
}

/// Errors of the plotting functions.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum PlotError {
    /// The style cannot produce a figure (e.g. too small, zero font size).
    #[error("invalid plot style: {0}")]
    InvalidStyle(String),
    /// A fixed axis range is empty, non-finite, or non-positive on a log axis.
    #[error("invalid {axis} range ({lo}, {hi}): {reason}")]
    InvalidRange {
        /// "x" or "y".
        axis: &'static str,
        /// Requested lower bound.
        lo: f64,
        /// Requested upper bound.
        hi: f64,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// The drawing backend failed.
    #[error("drawing failed: {0}")]
    Drawing(String),
}

fn draw_err<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Drawing(e.to_string())
}

// ---------------------------------------------------------------------------------------------
// Text helpers

/// Average glyph advance of digits and Latin text in common sans-serif fonts, in em.
const GLYPH_EM: f64 = 0.6;

fn text_width(text: &str, px: u32) -> u32 {
    (text.chars().count() as f64 * GLYPH_EM * f64::from(px)).ceil() as u32
}

/// The plotters font size for `px` SVG pixels: the SVG backend writes `size / 1.24`.
/// The quotient is not always exactly `px` in floating point; [`tidy_font_sizes`] fixes that.
fn plotters_font_size(px: u32) -> f64 {
    f64::from(px) * 1.24
}

/// Rounds `font-size="13.000000000000002"` style attributes to the integer they stand for.
fn tidy_font_sizes(svg: &str) -> String {
    const KEY: &str = "font-size=\"";
    let mut out = String::with_capacity(svg.len());
    let mut rest = svg;
    while let Some(i) = rest.find(KEY) {
        let (head, tail) = rest.split_at(i + KEY.len());
        out.push_str(head);
        let end = tail.find('"').unwrap_or(tail.len());
        let value = &tail[..end];
        match value.parse::<f64>() {
            Ok(v) if (v - v.round()).abs() < 1e-9 => out.push_str(&format!("{}", v.round())),
            _ => out.push_str(value),
        }
        rest = &tail[end..];
    }
    out.push_str(rest);
    out
}

fn text_style(style: &PlotStyle, px: u32) -> TextStyle<'static> {
    TextStyle::from(FontDesc::new(
        FontFamily::Name(style.font_family),
        plotters_font_size(px),
        FontStyle::Normal,
    ))
    .color(&BLACK)
}

// ---------------------------------------------------------------------------------------------
// Ticks and number formatting

/// A 1-2-5 step giving about `target` intervals over `span`.
fn nice_step(span: f64, target: usize) -> f64 {
    let raw = span / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    let m = if f < 1.5 {
        1.0
    } else if f < 3.0 {
        2.0
    } else if f < 7.0 {
        5.0
    } else {
        10.0
    };
    m * mag
}

/// Removes trailing zeros (and a trailing point) of a fixed-point number.
fn trim_zeros(s: String) -> String {
    if !s.contains('.') {
        return s;
    }
    let t = s.trim_end_matches('0').trim_end_matches('.');
    t.to_string()
}

fn fix_negative_zero(s: String) -> String {
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// `v` in scientific notation with enough mantissa digits to resolve `step`, e.g. `1.5e-4`.
fn format_scientific(v: f64, step: f64) -> String {
    let mut e = v.abs().log10().floor() as i32;
    let step_e = (step.abs().log10() + 1e-9).floor() as i32;
    let digits = (e - step_e).clamp(0, 12) as usize;
    let mut m = format!("{:.*}", digits, v / 10f64.powi(e));
    if m.trim_start_matches('-').starts_with("10") {
        e += 1;
        m = format!("{:.*}", digits.saturating_sub(1), v / 10f64.powi(e));
    }
    format!("{}e{}", trim_zeros(m), e)
}

/// Compact label of a linear tick at `v` on an axis with tick spacing `step`.
fn format_tick(v: f64, step: f64, scientific: bool) -> String {
    if v.abs() < step.abs() * 1e-6 {
        return "0".to_string();
    }
    if scientific {
        return format_scientific(v, step);
    }
    let decimals = (-(step.log10() + 1e-9).floor()).clamp(0.0, 15.0) as usize;
    fix_negative_zero(trim_zeros(format!("{:.*}", decimals, v)))
}

/// Whether the ticks of a linear axis over `[lo, hi]` with `step` read better in scientific
/// notation (very small steps or very large values).
fn wants_scientific(lo: f64, hi: f64, step: f64) -> bool {
    let max_abs = lo.abs().max(hi.abs());
    step < 1e-3 || max_abs >= 1e5
}

/// Label of a log-axis tick at `m * 10^d` (m a small integer).
fn format_decade_multiple(m: u32, d: i32) -> String {
    if (0..=3).contains(&d) {
        (u64::from(m) * 10u64.pow(d as u32)).to_string()
    } else if (-3..0).contains(&d) {
        format!("{:.*}", (-d) as usize, f64::from(m) * 10f64.powi(d))
    } else {
        format!("{m}e{d}")
    }
}

/// One axis in plot space (log10 of the data for log axes) with its ticks.
#[derive(Clone, Debug)]
struct AxisSpec {
    lo: f64,
    hi: f64,
    log: bool,
    /// Major ticks (plot-space position, label); these get grid lines and labels.
    ticks: Vec<(f64, String)>,
    /// Minor grid lines (plot-space positions).
    minor: Vec<f64>,
}

impl AxisSpec {
    fn linear(lo: f64, hi: f64, target: usize) -> AxisSpec {
        let step = nice_step(hi - lo, target);
        let sci = wants_scientific(lo, hi, step);
        let (k0, k1) = if step.is_finite() && step > 0.0 {
            (
                (lo / step - 1e-9).ceil() as i64,
                (hi / step + 1e-9).floor() as i64,
            )
        } else {
            (1, 0) // degenerate (overflowing) range: no ticks rather than garbage
        };
        let k1 = k1.min(k0.saturating_add(100));
        let ticks = (k0..=k1)
            .map(|k| {
                let v = k as f64 * step;
                (v, format_tick(v, step, sci))
            })
            .collect();
        AxisSpec {
            lo,
            hi,
            log: false,
            ticks,
            minor: Vec::new(),
        }
    }

    /// `lo`, `hi` are log10 of the data range; `minor_ok` allows grid lines at 2..9 × 10^d.
    fn logarithmic(lo: f64, hi: f64, target: usize, minor_ok: bool) -> AxisSpec {
        let inside = |p: f64| p >= lo - 1e-9 && p <= hi + 1e-9;
        let d_lo = lo.floor() as i32;
        let d_hi = hi.ceil() as i32;
        let decades: Vec<i32> = (d_lo..=d_hi).filter(|&d| inside(f64::from(d))).collect();
        let mut ticks = Vec::new();
        let mut minor = Vec::new();
        if decades.len() >= 2 {
            let every = decades.len().div_ceil(target.max(1)).max(1) as i32;
            for &d in &decades {
                if d.rem_euclid(every) == 0 {
                    ticks.push((f64::from(d), format_decade_multiple(1, d)));
                } else {
                    minor.push(f64::from(d));
                }
            }
            if every == 1 && minor_ok {
                for d in d_lo..=d_hi {
                    for m in 2..=9u32 {
                        let p = f64::from(d) + f64::from(m).log10();
                        if inside(p) {
                            minor.push(p);
                        }
                    }
                }
            }
        } else {
            for d in d_lo..=d_hi {
                for m in 1..=9u32 {
                    let p = f64::from(d) + f64::from(m).log10();
                    if !inside(p) {
                        continue;
                    }
                    if matches!(m, 1 | 2 | 5) {
                        ticks.push((p, format_decade_multiple(m, d)));
                    } else {
                        minor.push(p);
                    }
                }
            }
            if ticks.len() < 3 {
                // Less than about a decade: plain linear ticks of the data values read better.
                let (a, b) = (10f64.powf(lo), 10f64.powf(hi));
                // Log compression crowds the upper ticks: use fewer of them.
                let lin = AxisSpec::linear(a, b, (target / 2).max(3));
                ticks = lin
                    .ticks
                    .into_iter()
                    .filter(|(v, _)| *v > 0.0)
                    .map(|(v, s)| (v.log10(), s))
                    .collect();
                minor.clear();
            }
        }
        AxisSpec {
            lo,
            hi,
            log: true,
            ticks,
            minor,
        }
    }

    /// Data value to plot space, `None` if not representable (non-finite, or ≤ 0 on log).
    fn to_plot(&self, v: f64) -> Option<f64> {
        if !v.is_finite() {
            None
        } else if self.log {
            (v > 0.0).then(|| v.log10())
        } else {
            Some(v)
        }
    }

    fn label_for(&self, p: f64) -> String {
        self.ticks
            .iter()
            .min_by(|a, b| (a.0 - p).abs().total_cmp(&(b.0 - p).abs()))
            .map(|t| t.1.clone())
            .unwrap_or_default()
    }

    fn max_label_width(&self, px: u32) -> u32 {
        self.ticks
            .iter()
            .map(|t| text_width(&t.1, px))
            .max()
            .unwrap_or(0)
    }

    fn coord(&self) -> TickedRange {
        TickedRange {
            lo: self.lo,
            hi: self.hi,
            major: self.ticks.iter().map(|t| t.0).collect(),
            minor: self.minor.clone(),
        }
    }
}

/// A linear plotters coordinate whose key points (grid lines, ticks) are given explicitly.
#[derive(Clone, Debug)]
struct TickedRange {
    lo: f64,
    hi: f64,
    major: Vec<f64>,
    minor: Vec<f64>,
}

impl Ranged for TickedRange {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let frac = (value - self.lo) / (self.hi - self.lo);
        let len = f64::from(limit.1 - limit.0);
        // Saturating conversion keeps far-away values harmless.
        limit.0 + (len * frac).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.minor.clone()
        } else {
            self.major.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

/// Validates a fixed data range of one axis and converts it to plot space.
fn check_range(axis: &'static str, range: (f64, f64), log: bool) -> Result<(f64, f64), PlotError> {
    let (lo, hi) = range;
    let err = |reason| PlotError::InvalidRange {
        axis,
        lo,
        hi,
        reason,
    };
    if !lo.is_finite() || !hi.is_finite() {
        return Err(err("bounds must be finite"));
    }
    if lo >= hi {
        return Err(err("lower bound must be below upper bound"));
    }
    if log {
        if lo <= 0.0 {
            return Err(err("log axis bounds must be positive"));
        }
        Ok((lo.log10(), hi.log10()))
    } else {
        Ok((lo, hi))
    }
}

/// Padded plot-space range around finite plot-space values.
fn auto_range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        // No data: 0..1 (linear) or 1..10 (log).
        return (0.0, 1.0);
    }
    if hi - lo <= f64::EPSILON * lo.abs().max(hi.abs()) {
        let half = if log {
            0.5
        } else if lo == 0.0 {
            1.0
        } else {
            0.1 * lo.abs()
        };
        return (lo - half, hi + half);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

// ---------------------------------------------------------------------------------------------
// Layout

/// Pixel layout of one chart inside its drawing area.
#[derive(Clone, Debug)]
struct Layout {
    top: u32,
    bottom: u32,
    left: u32,
    right: u32,
    x_area: u32,
    y_area: u32,
    x: AxisSpec,
    y: AxisSpec,
}

/// Tick mark length in pixels (plotters puts tick labels at twice this distance).
const TICK: u32 = 5;

impl Layout {
    /// Computes margins and ticks for an area of `w` x `h` pixels. `ranges` gives plot-space
    /// ranges for a plot area of the given pixel size (used for equal aspect).
    fn compute(
        style: &PlotStyle,
        w: u32,
        h: u32,
        log: (bool, bool),
        ranges: &dyn Fn(f64, f64) -> ((f64, f64), (f64, f64)),
    ) -> Result<Layout, PlotError> {
        let fs = style.font_size;
        let top = fs / 2 + 2;
        let bottom = fs / 3 + 2;
        let left = fs / 3 + 2;
        // tick labels + gap + axis description
        let x_area = 2 * TICK + fs + fs / 2 + fs + fs / 4;
        let desc = fs + fs / 3;
        let mut y_area = 2 * TICK + 4 * fs + desc;
        let mut right = fs;
        let mut result = None;
        for _ in 0..4 {
            let plot_w = w.saturating_sub(left + right + y_area);
            let plot_h = h.saturating_sub(top + bottom + x_area);
            if plot_w < 40 || plot_h < 40 {
                return Err(PlotError::InvalidStyle(format!(
                    "{w}x{h} pixels leave no room for the plotting area"
                )));
            }
            let ((x0, x1), (y0, y1)) = ranges(f64::from(plot_w), f64::from(plot_h));
            let y_target = ((f64::from(plot_h) / (2.6 * f64::from(fs))) as usize).clamp(2, 10);
            let y = axis_spec(y0, y1, log.1, y_target, plot_h, fs);
            let x = x_axis_spec(x0, x1, log.0, plot_w, fs);
            let new_y_area = 2 * TICK + y.max_label_width(fs) + fs / 2 + desc;
            let last_half = x
                .ticks
                .last()
                .filter(|t| t.0 >= x1 - 0.02 * (x1 - x0))
                .map(|t| text_width(&t.1, fs) / 2)
                .unwrap_or(0);
            let new_right = fs.max(last_half + 4);
            let stable = new_y_area == y_area && new_right == right;
            y_area = new_y_area;
            right = new_right;
            result = Some((x, y));
            if stable {
                break;
            }
        }
        let (x, y) = result.expect("loop runs at least once");
        Ok(Layout {
            top,
            bottom,
            left,
            right,
            x_area,
            y_area,
            x,
            y,
        })
    }
}

/// Ticks for an axis of `pixels` length; log axes get minor grid lines only where decades
/// are long enough for them not to crowd.
fn axis_spec(lo: f64, hi: f64, log: bool, target: usize, pixels: u32, fs: u32) -> AxisSpec {
    if log {
        let per_decade = f64::from(pixels) / (hi - lo);
        AxisSpec::logarithmic(lo, hi, target, per_decade >= 6.0 * f64::from(fs))
    } else {
        AxisSpec::linear(lo, hi, target)
    }
}

/// Horizontal axis: as many ticks as fit without the labels crowding each other.
fn x_axis_spec(lo: f64, hi: f64, log: bool, plot_w: u32, fs: u32) -> AxisSpec {
    let mut target = ((f64::from(plot_w) / (6.0 * f64::from(fs))) as usize).clamp(2, 10);
    loop {
        let spec = axis_spec(lo, hi, log, target, plot_w, fs);
        let n = spec.ticks.len().max(1) as u32;
        let needed = n * (spec.max_label_width(fs) + fs * 3 / 2);
        if needed <= plot_w || target <= 2 {
            return spec;
        }
        target -= 1;
    }
}

type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<TickedRange, TickedRange>>;

/// Builds a chart with grid, ticks, tick labels and axis descriptions.
fn build_chart<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    style: &PlotStyle,
    layout: &Layout,
    x_label: &str,
    y_label: &str,
) -> Result<Chart<'a, 'b>, PlotError> {
    let mut chart = ChartBuilder::on(area)
        .margin_top(layout.top)
        .margin_bottom(layout.bottom)
        .margin_left(layout.left)
        .margin_right(layout.right)
        .x_label_area_size(layout.x_area)
        .y_label_area_size(layout.y_area)
        .build_cartesian_2d(layout.x.coord(), layout.y.coord())
        .map_err(draw_err)?;
    let x_fmt = |v: &f64| layout.x.label_for(*v);
    let y_fmt = |v: &f64| layout.y.label_for(*v);
    let x_label = if x_label.is_empty() { "x" } else { x_label };
    let y_label = if y_label.is_empty() { "y" } else { y_label };
    chart
        .configure_mesh()
        .bold_line_style(GRID.stroke_width(1))
        .light_line_style(GRID_LIGHT.stroke_width(1))
        .axis_style(BLACK.stroke_width(1))
        .set_all_tick_mark_size(TICK)
        .label_style(text_style(style, style.font_size))
        .axis_desc_style(text_style(style, style.font_size))
        .x_desc(x_label)
        .y_desc(y_label)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .draw()
        .map_err(draw_err)?;
    Ok(chart)
}

/// Plot-area rectangle in absolute pixels: (x0, y0, x1, y1), inclusive.
fn plot_rect(chart: &Chart<'_, '_>) -> (i32, i32, i32, i32) {
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    (xr.start, yr.start, xr.end - 1, yr.end - 1)
}

/// Black frame around the plotting area.
fn draw_frame(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    rect: (i32, i32, i32, i32),
) -> Result<(), PlotError> {
    // plotters draws the left and bottom axis lines just outside the plotting area;
    // the frame goes there too so that all four sides coincide.
    let (x0, y0, x1, y1) = rect;
    root.draw(&Rectangle::new(
        [(x0 - 1, y0 - 1), (x1 + 1, y1 + 1)],
        BLACK.stroke_width(1),
    ))
    .map_err(draw_err)
}

/// Draws the title and returns the area below it.
fn titled<'b>(
    root: &DrawingArea<SVGBackend<'b>, Shift>,
    style: &PlotStyle,
    title: &str,
) -> Result<DrawingArea<SVGBackend<'b>, Shift>, PlotError> {
    if title.is_empty() {
        return Ok(root.margin(style.font_size / 2, 0, 0, 0));
    }
    let px = (f64::from(style.font_size) * 1.25).round() as u32;
    let top = style.font_size * 2 / 3;
    let ts = text_style(style, px).pos(Pos::new(HPos::Center, VPos::Top));
    root.draw_text(title, &ts, ((style.width / 2) as i32, top as i32))
        .map_err(draw_err)?;
    Ok(root.split_vertically(top + px + style.font_size / 4).1)
}

// ---------------------------------------------------------------------------------------------
// Markers, lines, legend

fn draw_marker(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    (x, y): (i32, i32),
    marker: Marker,
    radius: u32,
    color: RGBColor,
) -> Result<(), PlotError> {
    let r = radius.max(1) as i32;
    let res = match marker {
        Marker::Circle => root.draw(&Circle::new((x, y), r, color.filled())),
        Marker::HollowCircle => root.draw(&Circle::new((x, y), r, color.stroke_width(2))),
        Marker::Square => {
            let s = ((f64::from(r) * 0.85).round() as i32).max(1);
            root.draw(&Rectangle::new(
                [(x - s, y - s), (x + s, y + s)],
                color.filled(),
            ))
        }
        Marker::Triangle => {
            let a = (f64::from(r) * 1.25).round() as i32;
            let b = (f64::from(r) * 0.75).round() as i32;
            let half = (f64::from(r) * 1.1).round() as i32;
            root.draw(&Polygon::new(
                vec![(x, y - a), (x + half, y + b), (x - half, y + b)],
                color.filled(),
            ))
        }
        Marker::Cross => {
            // A diagonal cross outline with integer vertices: reach a, half-thickness t.
            let a = r + 1;
            let t = (r / 2).max(1);
            let outline = [
                (0, -t),
                (a - t, -a),
                (a, -a + t),
                (t, 0),
                (a, a - t),
                (a - t, a),
                (0, t),
                (-a + t, a),
                (-a, a - t),
                (-t, 0),
                (-a, -a + t),
                (-a + t, -a),
            ];
            root.draw(&Polygon::new(
                outline
                    .iter()
                    .map(|&(dx, dy)| (x + dx, y + dy))
                    .collect::<Vec<_>>(),
                color.filled(),
            ))
        }
    };
    res.map_err(draw_err)
}

/// Liang–Barsky clipping of segment `p`–`q` to a rectangle; returns the parameters `(t0, t1)`.
fn clip_segment(
    p: (f64, f64),
    q: (f64, f64),
    xr: (f64, f64),
    yr: (f64, f64),
) -> Option<(f64, f64)> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (pk, qk) in [
        (-dx, p.0 - xr.0),
        (dx, xr.1 - p.0),
        (-dy, p.1 - yr.0),
        (dy, yr.1 - p.1),
    ] {
        if pk == 0.0 {
            if qk < 0.0 {
                return None;
            }
        } else {
            let r = qk / pk;
            if pk < 0.0 {
                if r > t1 {
                    return None;
                }
                t0 = t0.max(r);
            } else {
                if r < t0 {
                    return None;
                }
                t1 = t1.min(r);
            }
        }
    }
    Some((t0, t1))
}

/// Splits a plot-space polyline (with `None` gaps) into visible runs clipped to the ranges.
fn clipped_runs(
    points: &[Option<(f64, f64)>],
    xr: (f64, f64),
    yr: (f64, f64),
) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut open = false;
    for pair in points.windows(2) {
        let (Some(p), Some(q)) = (pair[0], pair[1]) else {
            open = false;
            continue;
        };
        let Some((t0, t1)) = clip_segment(p, q, xr, yr) else {
            open = false;
            continue;
        };
        let at = |t: f64| (p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1));
        if !(open && t0 == 0.0) {
            runs.push(vec![at(t0)]);
        }
        if let Some(run) = runs.last_mut() {
            run.push(at(t1));
        }
        open = t1 == 1.0;
    }
    runs
}

/// Splits a pixel polyline into dashes of length `on` separated by gaps of length `off`
/// (pixels, measured along the line; the pattern continues across vertices).
fn dash_pieces(px: &[(i32, i32)], on: f64, off: f64) -> Vec<Vec<(i32, i32)>> {
    let mut pieces: Vec<Vec<(i32, i32)>> = vec![];
    // position within the current period [0, on + off)
    let mut phase = 0.0;
    let round = |x: f64, y: f64| (x.round() as i32, y.round() as i32);
    for w in px.windows(2) {
        let (ax, ay) = (f64::from(w[0].0), f64::from(w[0].1));
        let (dx, dy) = (f64::from(w[1].0) - ax, f64::from(w[1].1) - ay);
        let len = dx.hypot(dy);
        let mut t = 0.0;
        while t < len {
            let drawing = phase < on;
            let left = if drawing {
                on - phase
            } else {
                on + off - phase
            };
            let step = left.min(len - t);
            if drawing {
                let a = round(ax + dx * t / len, ay + dy * t / len);
                let b = round(ax + dx * (t + step) / len, ay + dy * (t + step) / len);
                match pieces.last_mut() {
                    // the dash continues from the previous segment
                    Some(p) if phase > 0.0 && t == 0.0 => p.push(b),
                    _ => pieces.push(vec![a, b]),
                }
            }
            t += step;
            phase = (phase + step) % (on + off);
        }
    }
    pieces
}

/// Strokes a pixel polyline, solid or dashed, with the style's line width.
fn stroke(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    px: &[(i32, i32)],
    dashed: bool,
    style: &PlotStyle,
    color: RGBColor,
) -> Result<(), PlotError> {
    let lw = style.line_width.max(1);
    let pieces = if dashed {
        let lw = f64::from(lw);
        dash_pieces(px, 4.0 * lw + 2.0, 2.0 * lw + 2.0)
    } else {
        vec![px.to_vec()]
    };
    for p in pieces {
        root.draw(&PathElement::new(p, color.stroke_width(lw)))
            .map_err(draw_err)?;
    }
    Ok(())
}

/// Draws the series on the chart; returns the pixel positions it covered (for the legend).
fn draw_series(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    chart: &Chart<'_, '_>,
    style: &PlotStyle,
    layout: &Layout,
    series: &[Series],
) -> Result<Vec<(i32, i32)>, PlotError> {
    let xr = (layout.x.lo, layout.x.hi);
    let yr = (layout.y.lo, layout.y.hi);
    let mut covered = Vec::new();
    for s in series {
        let color = style.color(s.color);
        let pts: Vec<Option<(f64, f64)>> = s
            .points
            .iter()
            .map(|&(x, y)| Some((layout.x.to_plot(x)?, layout.y.to_plot(y)?)))
            .collect();
        if s.line {
            for run in clipped_runs(&pts, xr, yr) {
                let px: Vec<(i32, i32)> = run.iter().map(|p| chart.backend_coord(p)).collect();
                for w in px.windows(2) {
                    for k in 0..=8 {
                        let t = f64::from(k) / 8.0;
                        covered.push((
                            w[0].0 + (f64::from(w[1].0 - w[0].0) * t).round() as i32,
                            w[0].1 + (f64::from(w[1].1 - w[0].1) * t).round() as i32,
                        ));
                    }
                }
                stroke(root, &px, s.dashed, style, color)?;
            }
        }
        if let Some(marker) = s.effective_marker() {
            for p in pts.iter().flatten() {
                if p.0 < xr.0 || p.0 > xr.1 || p.1 < yr.0 || p.1 > yr.1 {
                    continue;
                }
                let px = chart.backend_coord(p);
                covered.push(px);
                draw_marker(root, px, marker, style.marker_size, color)?;
            }
        }
    }
    Ok(covered)
}

/// One legend row.
struct LegendEntry {
    label: String,
    marker: Option<Marker>,
    line: bool,
    dashed: bool,
    color: RGBColor,
}

fn legend_entries(style: &PlotStyle, series: &[Series]) -> Vec<LegendEntry> {
    series
        .iter()
        .filter(|s| !s.label.is_empty())
        .map(|s| LegendEntry {
            label: s.label.clone(),
            marker: s.effective_marker(),
            line: s.line,
            dashed: s.dashed,
            color: style.color(s.color),
        })
        .collect()
}

/// Legend box geometry: padding, sample width, row height.
struct LegendGeometry {
    pad: i32,
    sample: i32,
    row: i32,
    w: i32,
    h: i32,
}

fn legend_geometry(style: &PlotStyle, entries: &[LegendEntry]) -> LegendGeometry {
    let fs = style.font_size as i32;
    let pad = fs / 2 + 2;
    let sample = 2 * fs;
    let row = (f64::from(style.font_size) * 1.5).round() as i32;
    let text_w = entries
        .iter()
        .map(|e| text_width(&e.label, style.font_size) as i32)
        .max()
        .unwrap_or(0);
    LegendGeometry {
        pad,
        sample,
        row,
        w: pad + sample + fs / 2 + text_w + pad,
        h: pad + row * entries.len() as i32 + pad - (row - fs),
    }
}

/// Width to keep free right of the chart for an [`LegendPosition::OutsideRight`] legend.
fn legend_reserve(style: &PlotStyle, entries: &[LegendEntry]) -> u32 {
    if style.legend == LegendPosition::OutsideRight && !entries.is_empty() {
        (legend_geometry(style, entries).w + style.font_size as i32 / 2 + 4) as u32
    } else {
        0
    }
}

/// Draws the legend inside the plot rectangle `rect` (avoiding `covered` pixels when
/// automatic), or with its left edge at `outside_x` for [`LegendPosition::OutsideRight`].
fn draw_legend(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    style: &PlotStyle,
    rect: (i32, i32, i32, i32),
    entries: &[LegendEntry],
    covered: &[(i32, i32)],
    outside_x: i32,
) -> Result<(), PlotError> {
    if entries.is_empty() || style.legend == LegendPosition::Hidden {
        return Ok(());
    }
    let fs = style.font_size as i32;
    let LegendGeometry {
        pad,
        sample,
        row,
        w,
        h,
    } = legend_geometry(style, entries);
    let inset = 8;
    let (x0, y0, x1, y1) = rect;
    let corners = [
        (LegendPosition::UpperRight, (x1 - inset - w, y0 + inset)),
        (LegendPosition::UpperLeft, (x0 + inset, y0 + inset)),
        (LegendPosition::LowerRight, (x1 - inset - w, y1 - inset - h)),
        (LegendPosition::LowerLeft, (x0 + inset, y1 - inset - h)),
    ];
    let slack = style.marker_size as i32 + 2;
    let cost = |(bx, by): (i32, i32)| {
        covered
            .iter()
            .filter(|&&(px, py)| {
                px >= bx - slack && px <= bx + w + slack && py >= by - slack && py <= by + h + slack
            })
            .count()
    };
    let (bx, by) = match style.legend {
        LegendPosition::OutsideRight => (outside_x, y0),
        LegendPosition::Auto => {
            let mut best = corners[0].1;
            let mut best_cost = cost(best);
            for &(_, c) in &corners[1..] {
                let k = cost(c);
                if k < best_cost {
                    best = c;
                    best_cost = k;
                }
            }
            best
        }
        pos => corners
            .iter()
            .find(|c| c.0 == pos)
            .map(|c| c.1)
            .unwrap_or(corners[0].1),
    };
    root.draw(&Rectangle::new(
        [(bx, by), (bx + w, by + h)],
        WHITE.mix(0.9).filled(),
    ))
    .map_err(draw_err)?;
    root.draw(&Rectangle::new(
        [(bx, by), (bx + w, by + h)],
        LEGEND_BORDER.stroke_width(1),
    ))
    .map_err(draw_err)?;
    let ts = text_style(style, style.font_size).pos(Pos::new(HPos::Left, VPos::Center));
    for (i, e) in entries.iter().enumerate() {
        let cy = by + pad + fs / 2 + row * i as i32;
        let sx = bx + pad;
        if e.line {
            stroke(
                root,
                &[(sx, cy), (sx + sample, cy)],
                e.dashed,
                style,
                e.color,
            )?;
        }
        if let Some(m) = e.marker {
            draw_marker(root, (sx + sample / 2, cy), m, style.marker_size, e.color)?;
        }
        root.draw_text(&e.label, &ts, (sx + sample + fs / 2, cy))
            .map_err(draw_err)?;
    }
    Ok(())
}

/// Thin lines x = 0 and y = 0 where they fall inside the ranges (linear axes only).
fn draw_zero_axes(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    chart: &Chart<'_, '_>,
    layout: &Layout,
) -> Result<(), PlotError> {
    let (x, y) = (&layout.x, &layout.y);
    let style = ZERO_AXIS.stroke_width(1);
    if !x.log && x.lo < 0.0 && x.hi > 0.0 {
        let a = chart.backend_coord(&(0.0, y.lo));
        let b = chart.backend_coord(&(0.0, y.hi));
        root.draw(&PathElement::new(vec![a, b], style))
            .map_err(draw_err)?;
    }
    if !y.log && y.lo < 0.0 && y.hi > 0.0 {
        let a = chart.backend_coord(&(x.lo, 0.0));
        let b = chart.backend_coord(&(x.hi, 0.0));
        root.draw(&PathElement::new(vec![a, b], style))
            .map_err(draw_err)?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Figures

fn validate(style: &PlotStyle) -> Result<(), PlotError> {
    if style.font_size == 0 || style.font_size > 200 {
        return Err(PlotError::InvalidStyle(format!(
            "font size {} out of range 1..=200",
            style.font_size
        )));
    }
    if style.width < 120 || style.height < 100 || style.width > 20_000 || style.height > 20_000 {
        return Err(PlotError::InvalidStyle(format!(
            "size {}x{} outside 120x100 ..= 20000x20000",
            style.width, style.height
        )));
    }
    if style.marker_size > 100 || style.line_width > 100 {
        return Err(PlotError::InvalidStyle(
            "marker size and line width must be at most 100 px".to_string(),
        ));
    }
    Ok(())
}

/// Runs `draw` on a white SVG canvas of the style's size and returns the document.
fn render<F>(style: &PlotStyle, draw: F) -> Result<String, PlotError>
where
    F: FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> Result<(), PlotError>,
{
    validate(style)?;
    let mut buf = String::new();
    {
        let root =
            SVGBackend::with_string(&mut buf, (style.width, style.height)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        draw(&root)?;
        root.present().map_err(draw_err)?;
    }
    Ok(tidy_font_sizes(&buf))
}

fn area_size(area: &DrawingArea<SVGBackend<'_>, Shift>) -> (u32, u32) {
    area.dim_in_pixel()
}

/// The part of `body` left of a strip `reserve` pixels wide, and the strip's left edge.
fn keep_right<'b>(
    body: &DrawingArea<SVGBackend<'b>, Shift>,
    reserve: u32,
) -> Result<(DrawingArea<SVGBackend<'b>, Shift>, i32), PlotError> {
    let (w, _) = area_size(body);
    if reserve + 100 > w {
        return Err(PlotError::InvalidStyle(
            "figure too narrow for the legend or colour bar".to_string(),
        ));
    }
    let main = if reserve == 0 {
        body.clone()
    } else {
        body.split_horizontally(w - reserve).0
    };
    let edge = main.get_pixel_range().0.end;
    Ok((main, edge))
}

/// Scatter/line chart of several series with legend.
///
/// Ranges not fixed in `axes` fit the finite data with 5 % padding (a flat or empty data set
/// gets a small default range). With `log_x`/`log_y` the axis is logarithmic with decade
/// ticks (1-2-5 ticks for narrow ranges) and non-positive values on it are skipped.
pub fn xy_plot(style: &PlotStyle, axes: &Axes, series: &[Series]) -> Result<String, PlotError> {
    let x_fixed = axes
        .x_range
        .map(|r| check_range("x", r, axes.log_x))
        .transpose()?;
    let y_fixed = axes
        .y_range
        .map(|r| check_range("y", r, axes.log_y))
        .transpose()?;
    let to_plot = |v: f64, log: bool| {
        if !v.is_finite() || (log && v <= 0.0) {
            None
        } else if log {
            Some(v.log10())
        } else {
            Some(v)
        }
    };
    let finite: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter_map(|&(x, y)| Some((to_plot(x, axes.log_x)?, to_plot(y, axes.log_y)?)))
        .collect();
    let xr = x_fixed.unwrap_or_else(|| auto_range(finite.iter().map(|p| p.0), axes.log_x));
    let yr = y_fixed.unwrap_or_else(|| {
        // Fit y to the points visible in the x range.
        auto_range(
            finite
                .iter()
                .filter(|p| p.0 >= xr.0 && p.0 <= xr.1)
                .map(|p| p.1),
            axes.log_y,
        )
    });
    render(style, |root| {
        let body = titled(root, style, &axes.title)?;
        let entries = legend_entries(style, series);
        let (main, edge) = keep_right(&body, legend_reserve(style, &entries))?;
        let (w, h) = area_size(&main);
        let layout = Layout::compute(style, w, h, (axes.log_x, axes.log_y), &|_, _| (xr, yr))?;
        let chart = build_chart(&main, style, &layout, &axes.x_label, &axes.y_label)?;
        let covered = draw_series(root, &chart, style, &layout, series)?;
        let rect = plot_rect(&chart);
        draw_frame(root, rect)?;
        draw_legend(root, style, rect, &entries, &covered, edge)?;
        Ok(())
    })
}

/// Largest finite |x| and |y| over the points.
fn extents(points: impl Iterator<Item = (f64, f64)>) -> (f64, f64) {
    points
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .fold((0.0f64, 0.0f64), |(ex, ey), (x, y)| {
            (ex.max(x.abs()), ey.max(y.abs()))
        })
}

/// Symmetric complex-plane ranges for a plot area of `pw` x `ph` pixels.
fn complex_ranges(ex: f64, ey: f64, pw: f64, ph: f64, aspect: Aspect) -> ((f64, f64), (f64, f64)) {
    const PAD: f64 = 1.15;
    // Extents below 1e-9 of the other one are numerical noise: treat them as zero.
    let scale = ex.max(ey);
    let ex = if ex <= 1e-9 * scale { 0.0 } else { ex };
    let ey = if ey <= 1e-9 * scale { 0.0 } else { ey };
    if scale == 0.0 {
        let u = PAD / (pw.min(ph) / 2.0);
        return ((-u * pw / 2.0, u * pw / 2.0), (-u * ph / 2.0, u * ph / 2.0));
    }
    let ux = ex / (pw / 2.0);
    let uy = ey / (ph / 2.0);
    let equal = match aspect {
        Aspect::Equal => true,
        Aspect::Free => ex == 0.0 || ey == 0.0,
        Aspect::Auto => ex == 0.0 || ey == 0.0 || (ux / uy <= 10.0 && uy / ux <= 10.0),
    };
    if equal {
        let u = ux.max(uy) * PAD;
        ((-u * pw / 2.0, u * pw / 2.0), (-u * ph / 2.0, u * ph / 2.0))
    } else {
        ((-ex * PAD, ex * PAD), (-ey * PAD, ey * PAD))
    }
}

/// Eigenvalues in the complex plane (x = Re λ, y = Im λ, in 1/s).
///
/// Ranges are symmetric about zero with padding; the scale follows [`PlotStyle::aspect`]
/// (equal by default unless real and imaginary extents are very different). Thin zero axes
/// are drawn. All-zero data gets ±1 (on the shorter side).
pub fn complex_plane(
    style: &PlotStyle,
    title: &str,
    series: &[Series],
) -> Result<String, PlotError> {
    let (ex, ey) = extents(series.iter().flat_map(|s| s.points.iter().copied()));
    render(style, |root| {
        let body = titled(root, style, title)?;
        let entries = legend_entries(style, series);
        let (main, edge) = keep_right(&body, legend_reserve(style, &entries))?;
        let (w, h) = area_size(&main);
        let layout = Layout::compute(style, w, h, (false, false), &|pw, ph| {
            complex_ranges(ex, ey, pw, ph, style.aspect)
        })?;
        let chart = build_chart(&main, style, &layout, RE_LABEL, IM_LABEL)?;
        draw_zero_axes(root, &chart, &layout)?;
        let covered = draw_series(root, &chart, style, &layout, series)?;
        let rect = plot_rect(&chart);
        draw_frame(root, rect)?;
        draw_legend(root, style, rect, &entries, &covered, edge)?;
        Ok(())
    })
}

/// Axis label of the real part in the complex-plane figures.
pub const RE_LABEL: &str = "Re λ (1/s)";
/// Axis label of the imaginary part in the complex-plane figures.
pub const IM_LABEL: &str = "Im λ (1/s)";

/// Width of the colour-bar strip to the right of a root-locus chart.
fn colorbar_width(style: &PlotStyle, ticks: &AxisSpec) -> u32 {
    let fs = style.font_size;
    let bar = fs + fs / 4;
    fs + bar + TICK + 4 + ticks.max_label_width(fs) + fs / 2 + fs + fs / 2
}

/// Draws the colour bar for parameter range `(p0, p1)` next to the plot rectangle `rect`.
fn draw_colorbar(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    style: &PlotStyle,
    x_left: i32,
    rect: (i32, i32, i32, i32),
    (p0, p1): (f64, f64),
    ticks: &AxisSpec,
    label: &str,
) -> Result<(), PlotError> {
    let fs = style.font_size as i32;
    let bar = fs + fs / 4;
    let bx0 = x_left + fs;
    let bx1 = bx0 + bar;
    let (_, y0, _, y1) = rect;
    let height = (y1 - y0).max(1);
    let strips = height.min(128);
    for k in 0..strips {
        let ya = y1 - height * k / strips;
        let yb = y1 - height * (k + 1) / strips;
        let t = (f64::from(k) + 0.5) / f64::from(strips);
        let c = viridis(t).to_plotters();
        root.draw(&Rectangle::new([(bx0, yb), (bx1, ya)], c.filled()))
            .map_err(draw_err)?;
    }
    root.draw(&Rectangle::new(
        [(bx0, y0), (bx1, y1)],
        BLACK.stroke_width(1),
    ))
    .map_err(draw_err)?;
    let ts = text_style(style, style.font_size).pos(Pos::new(HPos::Left, VPos::Center));
    let to_y = |p: f64| y1 - ((p - p0) / (p1 - p0) * f64::from(height)).round() as i32;
    for (p, text) in &ticks.ticks {
        let ty = to_y(*p);
        root.draw(&PathElement::new(
            vec![(bx1, ty), (bx1 + TICK as i32, ty)],
            BLACK.stroke_width(1),
        ))
        .map_err(draw_err)?;
        root.draw_text(text, &ts, (bx1 + TICK as i32 + 4, ty))
            .map_err(draw_err)?;
    }
    let label = if label.is_empty() { "parameter" } else { label };
    let lx = bx1 + TICK as i32 + 4 + ticks.max_label_width(style.font_size) as i32 + fs / 2;
    let ls = text_style(style, style.font_size)
        .pos(Pos::new(HPos::Center, VPos::Top))
        .transform(FontTransform::Rotate270);
    root.draw_text(label, &ls, (lx, (y0 + y1) / 2))
        .map_err(draw_err)?;
    Ok(())
}

/// Root locus: points `(re, im, parameter)` coloured by the parameter (viridis), with a
/// vertical colour bar labelled `param_label` (e.g. "rotor speed (rpm)") and optional overlay
/// series (e.g. reference points) listed in a legend. Axes are as in [`complex_plane`].
pub fn root_locus(
    style: &PlotStyle,
    title: &str,
    points: &[(f64, f64, f64)],
    param_label: &str,
    overlays: &[Series],
) -> Result<String, PlotError> {
    let finite: Vec<(f64, f64, f64)> = points
        .iter()
        .copied()
        .filter(|p| p.0.is_finite() && p.1.is_finite() && p.2.is_finite())
        .collect();
    let (ex, ey) = extents(
        finite
            .iter()
            .map(|p| (p.0, p.1))
            .chain(overlays.iter().flat_map(|s| s.points.iter().copied())),
    );
    let (mut p0, mut p1) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.2), b.max(p.2))
        });
    if p0 > p1 {
        (p0, p1) = (0.0, 1.0);
    } else if p1 - p0 <= f64::EPSILON * p0.abs().max(p1.abs()) {
        let half = if p0 == 0.0 { 1.0 } else { 0.05 * p0.abs() };
        (p0, p1) = (p0 - half, p1 + half);
    }
    render(style, |root| {
        let body = titled(root, style, title)?;
        let (_, h) = area_size(&body);
        let bar_target = ((f64::from(h) / (2.6 * f64::from(style.font_size))) as usize).clamp(2, 8);
        let bar_ticks = AxisSpec::linear(p0, p1, bar_target);
        let entries = legend_entries(style, overlays);
        let legend_w = legend_reserve(style, &entries);
        let (main, edge) = keep_right(&body, legend_w + colorbar_width(style, &bar_ticks))?;
        let (mw, mh) = area_size(&main);
        let layout = Layout::compute(style, mw, mh, (false, false), &|pw, ph| {
            complex_ranges(ex, ey, pw, ph, style.aspect)
        })?;
        let chart = build_chart(&main, style, &layout, RE_LABEL, IM_LABEL)?;
        draw_zero_axes(root, &chart, &layout)?;
        let (xr, yr) = ((layout.x.lo, layout.x.hi), (layout.y.lo, layout.y.hi));
        let mut covered = Vec::new();
        for &(re, im, p) in &finite {
            if re < xr.0 || re > xr.1 || im < yr.0 || im > yr.1 {
                continue;
            }
            let px = chart.backend_coord(&(re, im));
            covered.push(px);
            let c = viridis((p - p0) / (p1 - p0)).to_plotters();
            draw_marker(root, px, Marker::Circle, style.marker_size, c)?;
        }
        covered.extend(draw_series(root, &chart, style, &layout, overlays)?);
        let rect = plot_rect(&chart);
        draw_frame(root, rect)?;
        draw_legend(root, style, rect, &entries, &covered, edge)?;
        draw_colorbar(
            root,
            style,
            edge + legend_w as i32,
            rect,
            (p0, p1),
            &bar_ticks,
            param_label,
        )?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn count(svg: &str, needle: &str) -> usize {
        svg.matches(needle).count()
    }

    fn assert_valid(svg: &str) {
        assert!(svg.starts_with("<svg"), "{}", &svg[..svg.len().min(80)]);
        assert!(svg.trim_end().ends_with("</svg>"));
        assert_eq!(count(svg, "<text"), count(svg, "</text>"));
    }

    /// All tick-label-like text contents of the SVG.
    fn texts(svg: &str) -> Vec<String> {
        svg.split("</text>")
            .filter_map(|chunk| chunk.rsplit_once('>').map(|(_, t)| t.trim().to_string()))
            .filter(|t| !t.is_empty())
            .collect()
    }

    fn sample_series() -> Vec<Series> {
        vec![
            Series::new(
                "computed",
                vec![(0.0, 3.79), (0.0, -3.79), (1.75, 0.0), (-1.75, 0.0)],
            ),
            Series::new("reference", vec![(0.1, 3.7), (0.1, -3.7)])
                .with_marker(Some(Marker::Cross))
                .with_color(1),
        ]
    }

    #[test]
    fn default_style() {
        let s = PlotStyle::default();
        assert_eq!((s.width, s.height, s.font_family), (720, 480, "sans-serif"));
        assert_eq!(s.palette, OKABE_ITO);
    }

    #[test]
    fn xy_plot_has_title_labels_and_markers() {
        let axes = Axes::new(
            "Frequencies & speeds",
            "rotor speed (rpm)",
            "frequency (Hz)",
        );
        let series = vec![
            Series::new("a", vec![(0.0, 1.0), (100.0, 1.5), (200.0, 2.5)]).with_line(true),
            Series::new("b", vec![(0.0, 2.0), (200.0, 3.0)])
                .with_marker(Some(Marker::Triangle))
                .with_color(2),
        ];
        let svg = xy_plot(&PlotStyle::default(), &axes, &series).unwrap();
        assert_valid(&svg);
        assert!(svg.contains("Frequencies &amp; speeds"));
        assert!(svg.contains("rotor speed (rpm)"));
        assert!(svg.contains("frequency (Hz)"));
        // 3 data circles + 1 legend sample; 2 triangles + 1 legend sample.
        assert_eq!(count(&svg, "<circle"), 4);
        assert_eq!(count(&svg, "<polygon"), 3);
        // One data polyline and its legend sample, besides the tick marks.
        assert!(svg.contains("stroke=\"#0072B2\" stroke-width=\"2\""));
    }

    #[test]
    fn output_is_deterministic() {
        let style = PlotStyle::default();
        let a = complex_plane(&style, "λ", &sample_series()).unwrap();
        let b = complex_plane(&style, "λ", &sample_series()).unwrap();
        assert_eq!(a, b);
        let pts: Vec<(f64, f64, f64)> = (0..20)
            .map(|k| (0.1 * f64::from(k), 1.0, f64::from(k)))
            .collect();
        let a = root_locus(&style, "t", &pts, "p", &sample_series()).unwrap();
        let b = root_locus(&style, "t", &pts, "p", &sample_series()).unwrap();
        assert_eq!(a, b);
        let axes = Axes::new("t", "n", "s").with_log(true, true);
        let s = [Series::new("x", vec![(10.0, 1e-3), (1000.0, 2.0)])];
        assert_eq!(
            xy_plot(&style, &axes, &s).unwrap(),
            xy_plot(&style, &axes, &s).unwrap()
        );
    }

    #[test]
    fn complex_plane_labels_markers_and_zero_axes() {
        let svg = complex_plane(&PlotStyle::default(), "Eigenvalues", &sample_series()).unwrap();
        assert_valid(&svg);
        assert!(svg.contains("Eigenvalues"));
        assert!(svg.contains("Re λ (1/s)"));
        assert!(svg.contains("Im λ (1/s)"));
        assert_eq!(count(&svg, "<circle"), 4 + 1);
        assert_eq!(count(&svg, "<polygon"), 2 + 1);
        // Two zero axes.
        assert_eq!(count(&svg, "stroke=\"#555555\""), 2);
        // Symmetric ranges: "0" is a tick on both axes, and ticks come in ± pairs.
        let t = texts(&svg);
        assert!(t.iter().filter(|s| *s == "0").count() >= 2);
        for s in t.iter().filter(|s| s.starts_with('-')) {
            assert!(t.contains(&s[1..].to_string()), "missing mirror of {s}");
        }
    }

    #[test]
    fn complex_plane_all_zero_and_empty() {
        let style = PlotStyle::default();
        let zero = [Series::new("z", vec![(0.0, 0.0); 3])];
        let svg = complex_plane(&style, "zero", &zero).unwrap();
        assert_valid(&svg);
        assert_eq!(count(&svg, "<circle"), 3 + 1);
        let t = texts(&svg);
        assert!(
            t.contains(&"1".to_string()) && t.contains(&"-1".to_string()),
            "{t:?}"
        );
        let svg = complex_plane(&style, "empty", &[]).unwrap();
        assert_valid(&svg);
        assert_eq!(count(&svg, "<circle"), 0);
        assert!(svg.contains("Re λ (1/s)"));
    }

    #[test]
    fn non_finite_points_are_skipped() {
        let style = PlotStyle::default();
        let s = [Series::new(
            "n",
            vec![
                (1.0, 2.0),
                (f64::NAN, 1.0),
                (f64::INFINITY, 0.0),
                (0.5, f64::NEG_INFINITY),
                (2.0, 3.0),
            ],
        )
        .with_line(true)];
        let svg = xy_plot(&style, &Axes::new("t", "x", "y"), &s).unwrap();
        assert_valid(&svg);
        assert_eq!(count(&svg, "<circle"), 2 + 1);
        let svg = complex_plane(&style, "t", &s).unwrap();
        assert_eq!(count(&svg, "<circle"), 2 + 1);
        let pts = [
            (1.0, 1.0, 0.0),
            (f64::NAN, 0.0, 1.0),
            (0.0, 1.0, f64::NAN),
            (0.5, 0.5, 2.0),
        ];
        let svg = root_locus(&style, "t", &pts, "p", &[]).unwrap();
        assert_eq!(count(&svg, "<circle"), 2);
        let all_nan = [Series::new("n", vec![(f64::NAN, f64::NAN)])];
        assert_valid(&xy_plot(&style, &Axes::default(), &all_nan).unwrap());
    }

    #[test]
    fn empty_xy_plot_is_valid_and_labelled() {
        let svg = xy_plot(&PlotStyle::default(), &Axes::default(), &[]).unwrap();
        assert_valid(&svg);
        // Empty labels fall back to "x" and "y".
        let t = texts(&svg);
        assert!(t.contains(&"x".to_string()) && t.contains(&"y".to_string()));
        assert_eq!(count(&svg, "<circle"), 0);
    }

    #[test]
    fn loglog_axes() {
        let axes = Axes::new("Scaling", "problem size", "time (s)").with_log(true, true);
        let s = [Series::new(
            "t",
            vec![
                (10.0, 1e-4),
                (100.0, 0.01),
                (1000.0, 1.0),
                (-5.0, 1.0),
                (100.0, 0.0),
            ],
        )
        .with_line(true)];
        let svg = xy_plot(&PlotStyle::default(), &axes, &s).unwrap();
        assert_valid(&svg);
        let t = texts(&svg);
        for want in ["10", "100", "1000", "1e-4", "0.01", "1"] {
            assert!(t.contains(&want.to_string()), "missing tick {want}: {t:?}");
        }
        // Non-positive values cannot be shown on a log axis.
        assert_eq!(count(&svg, "<circle"), 3 + 1);
    }

    #[test]
    fn narrow_log_range_uses_125_ticks() {
        let spec = AxisSpec::logarithmic(2f64.log10(), 30f64.log10(), 6, true);
        let labels: Vec<&str> = spec.ticks.iter().map(|t| t.1.as_str()).collect();
        assert_eq!(labels, ["2", "5", "10", "20"]);
        let spec = AxisSpec::logarithmic(2f64.log10(), 3f64.log10(), 6, true);
        assert!(spec.ticks.len() >= 2, "{:?}", spec.ticks);
    }

    #[test]
    fn tick_labels_are_compact() {
        assert_eq!(format_tick(1e-4, 5e-5, true), "1e-4");
        assert_eq!(format_tick(-1.5e-4, 5e-5, true), "-1.5e-4");
        assert_eq!(format_tick(0.30000000000000004, 0.1, false), "0.3");
        assert_eq!(format_tick(-0.0, 0.1, false), "0");
        assert_eq!(format_tick(2.0, 0.5, false), "2");
        assert_eq!(format_tick(250000.0, 50000.0, true), "2.5e5");
        assert_eq!(format_decade_multiple(1, -3), "0.001");
        assert_eq!(format_decade_multiple(2, 5), "2e5");
        for (lo, hi) in [
            (-1.2e-4, 1.2e-4),
            (0.0, 1.0),
            (-4.6, 4.6),
            (0.0, 6e5),
            (1e-7, 3e-7),
            (99.0, 101.0),
        ] {
            let spec = AxisSpec::linear(lo, hi, 6);
            assert!(spec.ticks.len() >= 2, "{lo} {hi}");
            for (_, label) in &spec.ticks {
                assert!(label.len() <= 7, "label {label} for ({lo}, {hi})");
            }
        }
    }

    #[test]
    fn tiny_real_parts_get_their_own_scale() {
        let s = [Series::new("m", vec![(-1e-4, 4.0), (-1e-4, -4.0)])];
        let svg = complex_plane(&PlotStyle::default(), "t", &s).unwrap();
        let t = texts(&svg);
        assert!(t.contains(&"-1e-4".to_string()), "{t:?}");
        // Numerical noise is not magnified.
        let s = [Series::new("m", vec![(1e-15, 4.0), (-1e-15, -4.0)])];
        let svg = complex_plane(&PlotStyle::default(), "t", &s).unwrap();
        assert!(!svg.contains("e-15"));
        // Forced equal aspect.
        let style = PlotStyle::default().with_aspect(Aspect::Equal);
        let s = [Series::new("m", vec![(-1e-4, 4.0), (-1e-4, -4.0)])];
        let svg = complex_plane(&style, "t", &s).unwrap();
        assert!(!svg.contains("e-4"));
    }

    #[test]
    fn root_locus_colour_bar_and_overlays() {
        let pts: Vec<(f64, f64, f64)> = (0..=60)
            .flat_map(|k| {
                let w = 10.0 * f64::from(k);
                let a = 0.5625 - 4.5625 * w / 600.0;
                let r = a.abs().sqrt();
                if a >= 0.0 {
                    [(r, 0.0, w), (-r, 0.0, w)]
                } else {
                    [(0.0, r, w), (0.0, -r, w)]
                }
            })
            .collect();
        let overlay = Series::new("published", vec![(0.0, 2.0), (0.0, -2.0)])
            .with_marker(Some(Marker::Cross))
            .with_color(1);
        let svg = root_locus(
            &PlotStyle::default(),
            "Locus",
            &pts,
            "rotor speed (rpm)",
            &[overlay],
        )
        .unwrap();
        assert_valid(&svg);
        assert!(svg.contains("Locus") && svg.contains("rotor speed (rpm)"));
        assert!(svg.contains("Re λ (1/s)") && svg.contains("Im λ (1/s)"));
        assert_eq!(count(&svg, "<circle"), pts.len());
        assert_eq!(count(&svg, "<polygon"), 2 + 1);
        assert!(svg.contains("published"));
        // The ends of the colour map appear in the bar; ticks span the parameter range.
        let first = viridis(0.5 / 128.0).to_plotters();
        assert!(svg.contains(&format!(
            "fill=\"#{:02X}{:02X}{:02X}\"",
            first.0, first.1, first.2
        )));
        let t = texts(&svg);
        assert!(
            t.contains(&"0".to_string()) && t.contains(&"600".to_string()),
            "{t:?}"
        );
        // A constant parameter and no points at all are fine.
        let svg = root_locus(&PlotStyle::default(), "c", &[(1.0, 1.0, 5.0)], "p", &[]).unwrap();
        assert_eq!(count(&svg, "<circle"), 1);
        assert_valid(&root_locus(&PlotStyle::default(), "e", &[], "", &[]).unwrap());
    }

    /// Width of the plot frame (the first black unfilled rectangle).
    fn frame_width(svg: &str) -> u32 {
        let line = svg
            .lines()
            .find(|l| l.starts_with("<rect") && l.contains("fill=\"none\" stroke=\"#000000\""))
            .expect("frame");
        let w = line.split("width=\"").nth(1).unwrap();
        w[..w.find('"').unwrap()].parse().unwrap()
    }

    #[test]
    fn legend_outside_right_narrows_the_plot() {
        let series = sample_series();
        let inside = PlotStyle::default();
        let outside = PlotStyle::default().with_legend(LegendPosition::OutsideRight);
        let hidden = PlotStyle::default().with_legend(LegendPosition::Hidden);
        let a = complex_plane(&inside, "t", &series).unwrap();
        let b = complex_plane(&outside, "t", &series).unwrap();
        let c = complex_plane(&hidden, "t", &series).unwrap();
        assert!(frame_width(&b) + 100 < frame_width(&a));
        assert!(b.contains("computed") && b.contains("reference"));
        assert!(!c.contains("computed"));
        assert_eq!(count(&c, "<circle"), 4);
        let pts = [(0.0, 1.0, 0.0), (0.0, -1.0, 1.0)];
        let d = root_locus(&outside, "t", &pts, "p", &series).unwrap();
        assert_valid(&d);
        assert!(d.contains("reference"));
    }

    #[test]
    fn fixed_ranges_clip_and_validate() {
        let style = PlotStyle::default();
        let axes = Axes::new("t", "x", "y")
            .with_x_range(0.0, 1.0)
            .with_y_range(0.0, 1.0);
        let s = [
            Series::new("s", vec![(-1.0, 0.5), (0.5, 0.5), (2.0, 0.5), (0.5, 1e300)])
                .with_line(true),
        ];
        let svg = xy_plot(&style, &axes, &s).unwrap();
        assert_eq!(count(&svg, "<circle"), 1 + 1);
        let bad = Axes::new("t", "x", "y").with_x_range(1.0, 1.0);
        assert!(matches!(
            xy_plot(&style, &bad, &s),
            Err(PlotError::InvalidRange { axis: "x", .. })
        ));
        let bad = Axes::new("t", "x", "y")
            .with_y_range(0.0, 1.0)
            .with_log(false, true);
        assert!(matches!(
            xy_plot(&style, &bad, &s),
            Err(PlotError::InvalidRange { axis: "y", .. })
        ));
        let tiny = PlotStyle::default().with_size(10, 10);
        assert!(matches!(
            xy_plot(&tiny, &axes, &s),
            Err(PlotError::InvalidStyle(_))
        ));
    }

    #[test]
    fn extreme_values_do_not_panic() {
        let style = PlotStyle::default();
        let s = [Series::new("big", vec![(-1.7e308, 1e-300), (1.7e308, 1e300)]).with_line(true)];
        assert_valid(&xy_plot(&style, &Axes::new("t", "x", "y"), &s).unwrap());
        assert_valid(
            &xy_plot(&style, &Axes::new("t", "x", "y").with_log(false, true), &s).unwrap(),
        );
        assert_valid(&complex_plane(&style, "t", &s).unwrap());
        let flat = [Series::new("f", vec![(1e16, 5.0), (1e16, 5.0)])];
        assert_valid(&xy_plot(&style, &Axes::new("t", "x", "y"), &flat).unwrap());
    }

    #[test]
    fn clipping_keeps_segments_inside() {
        let runs = clipped_runs(
            &[
                Some((-1.0, 0.5)),
                Some((0.5, 0.5)),
                Some((2.0, 0.5)),
                None,
                Some((0.2, 0.2)),
                Some((0.4, 0.4)),
            ],
            (0.0, 1.0),
            (0.0, 1.0),
        );
        assert_eq!(
            runs,
            vec![
                vec![(0.0, 0.5), (0.5, 0.5), (1.0, 0.5)],
                vec![(0.2, 0.2), (0.4, 0.4)]
            ]
        );
        assert!(clip_segment((2.0, 2.0), (3.0, 3.0), (0.0, 1.0), (0.0, 1.0)).is_none());
    }

    #[test]
    fn viridis_ends_and_font_size() {
        assert_eq!(viridis(0.0), Rgb(0x44, 0x01, 0x54));
        assert_eq!(viridis(1.0), Rgb(0xFD, 0xE7, 0x25));
        assert_eq!(viridis(f64::NAN), viridis(0.0));
        assert_eq!(viridis(2.0), viridis(1.0));
        for px in 1..100 {
            let written = format!("font-size=\"{}\"", plotters_font_size(px) / 1.24);
            assert_eq!(tidy_font_sizes(&written), format!("font-size=\"{px}\""));
        }
        assert_eq!(
            tidy_font_sizes("a font-size=\"12.5\" b"),
            "a font-size=\"12.5\" b"
        );
        let style = PlotStyle::default().with_font("serif", 13);
        let svg = xy_plot(&style, &Axes::new("t", "x", "y"), &[]).unwrap();
        assert!(svg.contains("font-size=\"13\"") && svg.contains("font-size=\"16\""));
        assert!(!svg.contains("0000000"), "long float in SVG");
        assert!(svg.contains("font-family=\"serif\""));
    }

    #[test]
    fn dashes_follow_the_line_across_vertices() {
        // 30 px right then 30 px down, dashes 8 on / 4 off
        let pieces = dash_pieces(&[(0, 0), (30, 0), (30, 30)], 8.0, 4.0);
        assert_eq!(pieces[0], vec![(0, 0), (8, 0)]);
        assert_eq!(pieces[1], vec![(12, 0), (20, 0)]);
        // the third dash starts at 24 and turns the corner: 6 px right, 2 px down
        assert_eq!(pieces[2], vec![(24, 0), (30, 0), (30, 2)]);
        assert_eq!(pieces.len(), 5);
        let svg = xy_plot(
            &PlotStyle::default(),
            &Axes::new("t", "x", "y"),
            &[Series::line("ref", vec![(0.0, 0.0), (1.0, 1.0)]).with_dash(true)],
        )
        .unwrap();
        assert_valid(&svg);
        // many short strokes instead of one polyline (plus the legend sample's dashes)
        assert!(
            count(&svg, "<polyline") > 20,
            "{}",
            count(&svg, "<polyline")
        );
    }
}
