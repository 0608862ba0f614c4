//! Text helpers: glyph-width estimates and the font sizes written into the SVG.

use super::*;

/// Average glyph advance of digits and Latin text in common sans-serif fonts, in em.
pub(super) const GLYPH_EM: f64 = 0.6;

pub(super) fn text_width(text: &str, px: u32) -> u32 {
    (text.chars().count() as f64 * GLYPH_EM * f64::from(px)).ceil() as u32
}

/// The plotters font size for `px` SVG pixels: the SVG backend writes `size / 1.24`.
/// The quotient is not always exactly `px` in floating point; [`tidy_font_sizes`] fixes that.
pub(super) fn plotters_font_size(px: u32) -> f64 {
    f64::from(px) * 1.24
}

/// Rounds `font-size="13.000000000000002"` style attributes to the integer they stand for.
pub(super) fn tidy_font_sizes(svg: &str) -> String {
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

pub(super) fn text_style(style: &PlotStyle, px: u32) -> TextStyle<'static> {
    TextStyle::from(FontDesc::new(
        FontFamily::Name(style.font_family),
        plotters_font_size(px),
        FontStyle::Normal,
    ))
    .color(&BLACK)
}
