//! What a figure draws: series (points, marker, line, colour) and axes (title,
//! labels, fixed ranges, log scales).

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
    /// Index into [`PlotStyle::palette`](super::PlotStyle::palette) (taken modulo its length).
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

    pub(super) fn effective_marker(&self) -> Option<Marker> {
        match (self.marker, self.line) {
            (None, false) => Some(Marker::Circle),
            (m, _) => m,
        }
    }
}

/// Title, labels and scales of an [`xy_plot`](super::xy_plot).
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
