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
    /// Marker radius in pixels; `None` takes [`PlotStyle::marker_size`](super::PlotStyle::marker_size).
    pub size: Option<u32>,
    /// Extra CSS class of the SVG group holding the series' markers (the group is
    /// `<g class="series {class}" data-label="{label}">`), e.g. "computed" or
    /// "reference", so that a page can tell the marker kinds apart.
    pub class: String,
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
            size: None,
            class: String::new(),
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

    /// Sets the marker radius in pixels.
    pub fn with_size(mut self, radius: u32) -> Self {
        self.size = Some(radius);
        self
    }

    /// Sets the CSS class of the series' marker group.
    pub fn with_class(mut self, class: impl Into<String>) -> Self {
        self.class = class.into();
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
    /// Labelled vertical lines across the plot (e.g. where a curve crosses zero).
    pub marks: Vec<Mark>,
    /// A second horizontal axis along the top: the same positions in another unit.
    pub top: Option<TopAxis>,
}

/// A labelled vertical line at `x` (data units), drawn dashed across the plot with
/// its label at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Mark {
    pub x: f64,
    pub label: String,
}

/// A secondary horizontal axis along the top of an [`xy_plot`](super::xy_plot): the
/// value shown at position `x` is `x * scale` (linear axes only).
#[derive(Clone, Debug, PartialEq)]
pub struct TopAxis {
    pub scale: f64,
    pub label: String,
}

/// A text note pointing at a point of a complex-plane figure (data units): a ring
/// around the point and the text beside it.
#[derive(Clone, Debug, PartialEq)]
pub struct Note {
    pub at: (f64, f64),
    pub text: String,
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

    /// Adds a labelled vertical line at `x`.
    pub fn with_mark(mut self, x: f64, label: impl Into<String>) -> Self {
        self.marks.push(Mark {
            x,
            label: label.into(),
        });
        self
    }

    /// Adds a top axis showing `x * scale`, labelled `label`.
    pub fn with_top_axis(mut self, scale: f64, label: impl Into<String>) -> Self {
        self.top = Some(TopAxis {
            scale,
            label: label.into(),
        });
        self
    }
}
