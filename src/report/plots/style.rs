//! Colours, styles and text metrics shared by every figure kind.

use super::*;

/// An sRGB colour (8 bits per channel).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    pub(super) fn to_plotters(self) -> RGBColor {
        RGBColor(self.0, self.1, self.2)
    }

    /// Linear interpolation between two colours, `t` in `[0, 1]`.
    pub(super) fn lerp(self, other: Rgb, t: f64) -> Rgb {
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
pub(super) const VIRIDIS: [Rgb; 9] = [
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

pub(super) const GRID: RGBColor = RGBColor(0xDD, 0xDD, 0xDD);
pub(super) const GRID_LIGHT: RGBColor = RGBColor(0xF0, 0xF0, 0xF0);
pub(super) const ZERO_AXIS: RGBColor = RGBColor(0x55, 0x55, 0x55);
pub(super) const LEGEND_BORDER: RGBColor = RGBColor(0xAA, 0xAA, 0xAA);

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
    /// Below the plotting area, in as many columns as fit (the plot gets lower).
    Below,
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
    /// Smallest half-range of the complex-plane axes in data units: extents below it
    /// (values that are all numerical noise) are shown on ±`floor`, never magnified
    /// to a span of 1e-35. 0 keeps the data's own extents.
    pub floor: f64,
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
            floor: 0.0,
        }
    }
}

/// The font of the report figures: the pages' own sans-serif stack (no quotes, so
/// that it can sit in an SVG attribute).
pub const REPORT_FONT: &str =
    "system-ui, -apple-system, Segoe UI, Roboto, Helvetica Neue, Noto Sans, Liberation Sans, DejaVu Sans, Arial, sans-serif";

/// Marker radius of reference (published) values in the report figures [px].
pub const REFERENCE_RADIUS: u32 = 4;
/// Ring radius of computed values in the report figures [px]: larger than the
/// reference dot, so that agreement reads as a dot inside a ring.
pub const COMPUTED_RADIUS: u32 = 7;

/// A series of reference values (published, printed): filled dots, to be drawn
/// before (under) the computed values, class `reference`.
pub fn reference_series(label: impl Into<String>, points: Vec<(f64, f64)>, color: usize) -> Series {
    Series::new(label, points)
        .with_marker(Some(Marker::Circle))
        .with_size(REFERENCE_RADIUS)
        .with_color(color)
        .with_class("reference")
}

/// A series of computed values: open rings, to be drawn after (on top of) the
/// reference values, class `computed`.
pub fn computed_series(label: impl Into<String>, points: Vec<(f64, f64)>, color: usize) -> Series {
    Series::new(label, points)
        .with_marker(Some(Marker::HollowCircle))
        .with_size(COMPUTED_RADIUS)
        .with_color(color)
        .with_class("computed")
}

impl PlotStyle {
    /// The style of every report figure (paper report and study pages): the pages'
    /// font, 15 px text, light markers, the legend below the plot, 760 × 500 px
    /// (figures scale down with the page; this size keeps text legible at half).
    pub fn report() -> Self {
        PlotStyle {
            width: 760,
            height: 500,
            font_family: REPORT_FONT,
            font_size: 15,
            marker_size: 3,
            line_width: 2,
            legend: LegendPosition::Below,
            ..PlotStyle::default()
        }
    }

    /// Sets the smallest half-range of the complex-plane axes (data units).
    pub fn with_floor(mut self, floor: f64) -> Self {
        self.floor = if floor.is_finite() {
            floor.max(0.0)
        } else {
            0.0
        };
        self
    }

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

    pub(super) fn color(&self, index: usize) -> RGBColor {
        self.palette[index % self.palette.len()].to_plotters()
    }
}
