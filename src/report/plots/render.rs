//! Rendering a figure to an SVG string: style checks, the SVG backend, areas.

use super::*;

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

pub(super) fn draw_err<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Drawing(e.to_string())
}

pub(super) fn validate(style: &PlotStyle) -> Result<(), PlotError> {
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

/// The drawing area of one pass.
pub(super) type Root<'b> = DrawingArea<SVGBackend<'b>, Shift>;

/// The drawing of one [`Layer`].
pub(super) type LayerDraw = Box<dyn FnOnce(&Root<'_>) -> Result<(), PlotError>>;

/// A part of a figure drawn after the main pass, on top of it, into its own SVG
/// group `<g class="{class}" data-label="{label}">`: the data markers of a series
/// (so that they cover the grid and the lines, and a page can find them by class),
/// the legend and the notes (on top of everything).
pub(super) struct Layer {
    pub(super) class: String,
    pub(super) label: String,
    pub(super) draw: LayerDraw,
}

impl Layer {
    pub(super) fn new(
        class: impl Into<String>,
        label: impl Into<String>,
        draw: impl FnOnce(&Root<'_>) -> Result<(), PlotError> + 'static,
    ) -> Self {
        Layer {
            class: class.into(),
            label: label.into(),
            draw: Box::new(draw),
        }
    }
}

/// Escapes an SVG attribute value.
fn attr(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('"', "&quot;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The elements one drawing pass writes (the document without its `<svg>` wrapper).
fn pass(style: &PlotStyle, draw: LayerDraw) -> Result<String, PlotError> {
    let mut buf = String::new();
    {
        let root =
            SVGBackend::with_string(&mut buf, (style.width, style.height)).into_drawing_area();
        draw(&root)?;
        root.present().map_err(draw_err)?;
    }
    let start = buf.find('>').map_or(0, |i| i + 1);
    let end = buf.rfind("</svg>").unwrap_or(buf.len());
    Ok(buf[start..end].trim_start_matches('\n').to_string())
}

/// Runs `draw` on a white SVG canvas of the style's size, then the layers it queued,
/// in order, each on top of what came before; returns the document.
pub(super) fn render<F>(style: &PlotStyle, draw: F) -> Result<String, PlotError>
where
    F: FnOnce(&Root<'_>, &mut Vec<Layer>) -> Result<(), PlotError>,
{
    validate(style)?;
    let mut layers = vec![];
    let mut buf = String::new();
    {
        let root =
            SVGBackend::with_string(&mut buf, (style.width, style.height)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        draw(&root, &mut layers)?;
        root.present().map_err(draw_err)?;
    }
    let end = buf.rfind("</svg>").unwrap_or(buf.len());
    let mut out = buf[..end].to_string();
    for layer in layers {
        let inner = pass(style, layer.draw)?;
        let label = if layer.label.is_empty() {
            String::new()
        } else {
            format!(" data-label=\"{}\"", attr(&layer.label))
        };
        out.push_str(&format!(
            "<g class=\"{}\"{label}>\n{inner}</g>\n",
            attr(&layer.class)
        ));
    }
    out.push_str("</svg>\n");
    Ok(tidy_font_sizes(&out))
}

pub(super) fn area_size(area: &DrawingArea<SVGBackend<'_>, Shift>) -> (u32, u32) {
    area.dim_in_pixel()
}

/// The part of `body` left of a strip `reserve` pixels wide, and the strip's left edge.
pub(super) fn keep_right<'b>(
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
