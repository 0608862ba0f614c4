//! The root-locus figure: points coloured by a parameter (viridis) with a colour
//! bar, plus overlays.

use super::*;

/// Width of the colour-bar strip to the right of a root-locus chart.
pub(super) fn colorbar_width(style: &PlotStyle, ticks: &AxisSpec) -> u32 {
    let fs = style.font_size;
    let bar = fs + fs / 4;
    fs + bar + TICK + 4 + ticks.max_label_width(fs) + fs / 2 + fs + fs / 2
}

/// Draws the colour bar for parameter range `(p0, p1)` next to the plot rectangle `rect`.
pub(super) fn draw_colorbar(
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
    root_locus_with_notes(style, title, points, param_label, overlays, &[])
}

/// [`root_locus`] with notes pointing at points of the plane. The overlays are drawn
/// first, the locus on top of them (class `series locus`), the notes and the legend
/// on top of everything.
pub fn root_locus_with_notes(
    style: &PlotStyle,
    title: &str,
    points: &[(f64, f64, f64)],
    param_label: &str,
    overlays: &[Series],
    notes: &[Note],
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
    render(style, |root, layers| {
        let body = titled(root, style, title)?;
        let (_, h) = area_size(&body);
        let bar_target = ((f64::from(h) / (2.6 * f64::from(style.font_size))) as usize).clamp(2, 8);
        let bar_ticks = AxisSpec::linear(p0, p1, bar_target);
        let entries = legend_entries(style, overlays);
        let right_legend = legend_reserve(style, &entries);
        let (main, edge, outside) =
            legend_area(&body, style, &entries, colorbar_width(style, &bar_ticks))?;
        let (mw, mh) = area_size(&main);
        let layout = Layout::compute(style, mw, mh, (false, false), false, &|pw, ph| {
            complex_ranges((ex, ey), pw, ph, style.aspect, style.floor)
        })?;
        let chart = build_chart(&main, style, &layout, RE_LABEL, IM_LABEL)?;
        draw_zero_axes(root, &chart, &layout)?;
        let mut covered = draw_series(root, &chart, style, &layout, overlays, layers)?;
        let (xr, yr) = ((layout.x.lo, layout.x.hi), (layout.y.lo, layout.y.hi));
        let mut locus = Vec::new();
        for &(re, im, p) in &finite {
            if re < xr.0 || re > xr.1 || im < yr.0 || im > yr.1 {
                continue;
            }
            let px = chart.backend_coord(&(re, im));
            covered.push(px);
            locus.push((px, viridis((p - p0) / (p1 - p0)).to_plotters()));
        }
        let radius = style.marker_size;
        layers.push(Layer::new("series locus", "", move |root| {
            for (px, c) in locus {
                draw_marker(root, px, Marker::Circle, radius, c)?;
            }
            Ok(())
        }));
        let rect = plot_rect(&chart);
        draw_frame(root, rect)?;
        queue_notes(layers, &chart, style, &layout, rect, notes);
        queue_legend(layers, style, rect, entries, covered, outside);
        draw_colorbar(
            root,
            style,
            edge + right_legend as i32,
            rect,
            (p0, p1),
            &bar_ticks,
            param_label,
        )?;
        Ok(())
    })
}
