//! Annotations on a chart: labelled vertical marks, a secondary top axis, notes
//! pointing at a point.

use super::*;

/// Grey of marks and notes.
const ANNOTATION: RGBColor = RGBColor(0x44, 0x44, 0x44);

/// Pixel x of data value `x` on the chart, `None` outside the x range.
fn pixel_x(layout: &Layout, rect: (i32, i32, i32, i32), x: f64) -> Option<i32> {
    let p = layout.x.to_plot(x)?;
    if p < layout.x.lo || p > layout.x.hi {
        return None;
    }
    let t = (p - layout.x.lo) / (layout.x.hi - layout.x.lo);
    Some(rect.0 + (t * f64::from(rect.2 - rect.0)).round() as i32)
}

/// A dashed vertical line at `m.x` across the plot, its label at the top (on a
/// white box, in a layer of its own so that data do not cover it).
pub(super) fn draw_mark(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    style: &PlotStyle,
    layout: &Layout,
    rect: (i32, i32, i32, i32),
    m: &Mark,
    layers: &mut Vec<Layer>,
) -> Result<(), PlotError> {
    let Some(x) = pixel_x(layout, rect, m.x) else {
        return Ok(());
    };
    let thin = PlotStyle {
        line_width: 1,
        ..style.clone()
    };
    stroke(root, &[(x, rect.1), (x, rect.3)], true, &thin, ANNOTATION)?;
    if m.label.is_empty() {
        return Ok(());
    }
    let style = style.clone();
    let label = m.label.clone();
    layers.push(Layer::new("mark", label.clone(), move |root| {
        let fs = style.font_size as i32;
        let w = text_width(&label, style.font_size) as i32;
        // right of the line when it fits, else left of it
        let left = if x + 6 + w + 4 <= rect.2 {
            x + 4
        } else {
            x - 8 - w
        };
        let top = rect.1 + 4;
        root.draw(&Rectangle::new(
            [(left, top), (left + w + 4, top + fs + 4)],
            WHITE.mix(0.85).filled(),
        ))
        .map_err(draw_err)?;
        let ts = text_style(&style, style.font_size).pos(Pos::new(HPos::Left, VPos::Top));
        root.draw_text(&label, &ts, (left + 2, top + 2))
            .map_err(draw_err)
    }));
    Ok(())
}

/// Extra top margin of a chart with a top axis: tick labels and the axis label.
pub(super) fn top_axis_height(fs: u32) -> u32 {
    2 * TICK + fs + fs / 2 + fs + fs / 4
}

/// The secondary axis along the top of the plot: ticks of `x · scale` at their
/// positions, labels above them, the axis label above those.
pub(super) fn draw_top_axis(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    style: &PlotStyle,
    layout: &Layout,
    rect: (i32, i32, i32, i32),
    top: &TopAxis,
) -> Result<(), PlotError> {
    let (lo, hi) = (layout.x.lo * top.scale, layout.x.hi * top.scale);
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    let fs = style.font_size;
    let width = u32::try_from(rect.2 - rect.0).unwrap_or(0);
    let spec = x_axis_spec(lo, hi, false, width, fs);
    let labels = text_style(style, fs).pos(Pos::new(HPos::Center, VPos::Bottom));
    for (v, text) in &spec.ticks {
        let Some(x) = pixel_x(layout, rect, v / top.scale) else {
            continue;
        };
        root.draw(&PathElement::new(
            vec![(x, rect.1 - 1), (x, rect.1 - 1 - TICK as i32)],
            BLACK.stroke_width(1),
        ))
        .map_err(draw_err)?;
        root.draw_text(text, &labels, (x, rect.1 - 2 * TICK as i32))
            .map_err(draw_err)?;
    }
    let label = text_style(style, fs).pos(Pos::new(HPos::Center, VPos::Bottom));
    root.draw_text(
        &top.label,
        &label,
        (
            (rect.0 + rect.2) / 2,
            rect.1 - 2 * TICK as i32 - fs as i32 - fs as i32 / 3,
        ),
    )
    .map_err(draw_err)
}

/// Queues the notes as a top layer: a ring around each point and its text beside
/// it, on a white box, placed towards the emptier side of the plot.
pub(super) fn queue_notes(
    layers: &mut Vec<Layer>,
    chart: &Chart<'_, '_>,
    style: &PlotStyle,
    layout: &Layout,
    rect: (i32, i32, i32, i32),
    notes: &[Note],
) {
    let placed: Vec<((i32, i32), String)> = notes
        .iter()
        .filter_map(|n| {
            let (x, y) = (layout.x.to_plot(n.at.0)?, layout.y.to_plot(n.at.1)?);
            let inside =
                x >= layout.x.lo && x <= layout.x.hi && y >= layout.y.lo && y <= layout.y.hi;
            inside.then(|| (chart.backend_coord(&(x, y)), n.text.clone()))
        })
        .collect();
    if placed.is_empty() {
        return;
    }
    let style = style.clone();
    layers.push(Layer::new("note", "", move |root| {
        let fs = style.font_size as i32;
        for ((x, y), text) in placed {
            let r = 9;
            root.draw(&Circle::new((x, y), r, ANNOTATION.stroke_width(2)))
                .map_err(draw_err)?;
            let w = text_width(&text, style.font_size) as i32;
            // beside the ring, to the right unless that leaves the plot; a little up
            let left = if x + r + 8 + w + 6 <= rect.2 {
                x + r + 6
            } else {
                x - r - 10 - w
            };
            let top = (y - r - fs - 6).max(rect.1 + 2);
            root.draw(&Rectangle::new(
                [(left, top), (left + w + 6, top + fs + 6)],
                WHITE.mix(0.9).filled(),
            ))
            .map_err(draw_err)?;
            root.draw(&Rectangle::new(
                [(left, top), (left + w + 6, top + fs + 6)],
                LEGEND_BORDER.stroke_width(1),
            ))
            .map_err(draw_err)?;
            let ts = text_style(&style, style.font_size).pos(Pos::new(HPos::Left, VPos::Top));
            root.draw_text(&text, &ts, (left + 3, top + 3))
                .map_err(draw_err)?;
        }
        Ok(())
    }));
}
