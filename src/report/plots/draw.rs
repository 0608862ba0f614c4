//! Drawing on a chart: markers, clipped and dashed lines, series, the legend and the
//! zero axes.

use super::*;

pub(super) fn draw_marker(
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
pub(super) fn clip_segment(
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
pub(super) fn clipped_runs(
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
pub(super) fn dash_pieces(px: &[(i32, i32)], on: f64, off: f64) -> Vec<Vec<(i32, i32)>> {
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
pub(super) fn stroke(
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

/// Draws the series' lines on the chart and queues their markers as one layer per
/// series (on top of every line, in series order: a later series covers an earlier
/// one); returns the pixel positions they cover (for the legend).
pub(super) fn draw_series(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    chart: &Chart<'_, '_>,
    style: &PlotStyle,
    layout: &Layout,
    series: &[Series],
    layers: &mut Vec<Layer>,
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
            let px: Vec<(i32, i32)> = pts
                .iter()
                .flatten()
                .filter(|p| p.0 >= xr.0 && p.0 <= xr.1 && p.1 >= yr.0 && p.1 <= yr.1)
                .map(|p| chart.backend_coord(p))
                .collect();
            if px.is_empty() {
                continue;
            }
            covered.extend(px.iter().copied());
            let radius = s.size.unwrap_or(style.marker_size);
            let class = format!("series {}", s.class);
            layers.push(Layer::new(class.trim(), s.label.clone(), move |root| {
                for p in px {
                    draw_marker(root, p, marker, radius, color)?;
                }
                Ok(())
            }));
        }
    }
    Ok(covered)
}

/// One legend row.
#[derive(Clone)]
pub(super) struct LegendEntry {
    pub(super) label: String,
    pub(super) marker: Option<Marker>,
    pub(super) size: u32,
    pub(super) line: bool,
    pub(super) dashed: bool,
    pub(super) color: RGBColor,
}

pub(super) fn legend_entries(style: &PlotStyle, series: &[Series]) -> Vec<LegendEntry> {
    series
        .iter()
        .filter(|s| !s.label.is_empty())
        .map(|s| LegendEntry {
            label: s.label.clone(),
            marker: s.effective_marker(),
            size: s
                .size
                .unwrap_or(style.marker_size)
                .min(style.font_size / 2 + 1),
            line: s.line,
            dashed: s.dashed,
            color: style.color(s.color),
        })
        .collect()
}

/// Legend box geometry: padding, sample width, row height.
pub(super) struct LegendGeometry {
    pub(super) pad: i32,
    pub(super) sample: i32,
    pub(super) row: i32,
    pub(super) w: i32,
    pub(super) h: i32,
}

pub(super) fn legend_geometry(style: &PlotStyle, entries: &[LegendEntry]) -> LegendGeometry {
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
pub(super) fn legend_reserve(style: &PlotStyle, entries: &[LegendEntry]) -> u32 {
    if style.legend == LegendPosition::OutsideRight && !entries.is_empty() {
        (legend_geometry(style, entries).w + style.font_size as i32 / 2 + 4) as u32
    } else {
        0
    }
}

/// Columns and rows of a [`LegendPosition::Below`] legend `width` pixels wide, and
/// the width of one column.
pub(super) fn below_grid(
    style: &PlotStyle,
    entries: &[LegendEntry],
    width: i32,
) -> (i32, i32, i32) {
    let g = legend_geometry(style, entries);
    let col = g.w - g.pad + style.font_size as i32;
    let cols = (width / col.max(1)).clamp(1, entries.len().max(1) as i32);
    let rows = (entries.len() as i32 + cols - 1) / cols;
    (cols, rows, col)
}

/// Height to keep free below the chart for a [`LegendPosition::Below`] legend.
pub(super) fn below_reserve(style: &PlotStyle, entries: &[LegendEntry], width: u32) -> u32 {
    if style.legend != LegendPosition::Below || entries.is_empty() {
        return 0;
    }
    let g = legend_geometry(style, entries);
    let (_, rows, _) = below_grid(style, entries, width as i32 - 2 * style.font_size as i32);
    (g.pad + rows * g.row + style.font_size as i32 / 2) as u32
}

/// Where a legend outside the plot goes: its left edge, its top (`None`: the top of
/// the plot) and the width it may take.
#[derive(Clone, Copy, Debug)]
pub(super) struct Outside {
    pub(super) x: i32,
    pub(super) y: Option<i32>,
    pub(super) width: i32,
}

/// Splits `body` into the chart area and the strips for an outside legend (right or
/// below) and `extra` pixels on the right (a colour bar). Returns the chart area, the
/// left edge of the right strips, and where an outside legend goes.
pub(super) fn legend_area<'b>(
    body: &DrawingArea<SVGBackend<'b>, Shift>,
    style: &PlotStyle,
    entries: &[LegendEntry],
    extra: u32,
) -> Result<(DrawingArea<SVGBackend<'b>, Shift>, i32, Outside), PlotError> {
    let (w, h) = area_size(body);
    let (xs, ys) = body.get_pixel_range();
    let below = below_reserve(style, entries, w);
    if below > 0 {
        if below + 100 > h {
            return Err(PlotError::InvalidStyle(
                "figure too low for the legend below it".to_string(),
            ));
        }
        let (top, _) = body.split_vertically(h - below);
        let (main, edge) = keep_right(&top, extra)?;
        let fs = style.font_size as i32;
        let spot = Outside {
            x: xs.start + fs,
            y: Some(ys.start + (h - below) as i32),
            width: w as i32 - 2 * fs,
        };
        return Ok((main, edge, spot));
    }
    let right = legend_reserve(style, entries);
    let (main, edge) = keep_right(body, right + extra)?;
    Ok((
        main,
        edge,
        Outside {
            x: edge,
            y: None,
            width: right as i32,
        },
    ))
}

/// Queues the legend as the top layer: inside the plot rectangle `rect` (avoiding
/// `covered` pixels when automatic), or outside it at `outside`.
pub(super) fn queue_legend(
    layers: &mut Vec<Layer>,
    style: &PlotStyle,
    rect: (i32, i32, i32, i32),
    entries: Vec<LegendEntry>,
    covered: Vec<(i32, i32)>,
    outside: Outside,
) {
    if entries.is_empty() || style.legend == LegendPosition::Hidden {
        return;
    }
    let style = style.clone();
    layers.push(Layer::new("legend", "", move |root| {
        draw_legend(root, &style, rect, &entries, &covered, outside)
    }));
}

/// One legend row's sample (line and marker) and text at the left edge `sx`,
/// centre line `cy`.
fn legend_row(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    style: &PlotStyle,
    e: &LegendEntry,
    sx: i32,
    cy: i32,
    sample: i32,
) -> Result<(), PlotError> {
    let fs = style.font_size as i32;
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
        draw_marker(root, (sx + sample / 2, cy), m, e.size, e.color)?;
    }
    let ts = text_style(style, style.font_size).pos(Pos::new(HPos::Left, VPos::Center));
    root.draw_text(&e.label, &ts, (sx + sample + fs / 2, cy))
        .map_err(draw_err)
}

/// Draws the legend inside the plot rectangle `rect` (avoiding `covered` pixels when
/// automatic), or at `outside` for [`LegendPosition::OutsideRight`] and
/// [`LegendPosition::Below`] (in columns, without a box).
pub(super) fn draw_legend(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    style: &PlotStyle,
    rect: (i32, i32, i32, i32),
    entries: &[LegendEntry],
    covered: &[(i32, i32)],
    outside: Outside,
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
    if style.legend == LegendPosition::Below {
        let (_, rows, col) = below_grid(style, entries, outside.width);
        let y0 = outside.y.unwrap_or(rect.3) + pad;
        for (i, e) in entries.iter().enumerate() {
            // column-major: read down the first column, then the next
            let (c, r) = (i as i32 / rows, i as i32 % rows);
            legend_row(
                root,
                style,
                e,
                outside.x + c * col,
                y0 + fs / 2 + r * row,
                sample,
            )?;
        }
        return Ok(());
    }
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
        LegendPosition::OutsideRight => (outside.x, outside.y.unwrap_or(y0)),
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
    for (i, e) in entries.iter().enumerate() {
        let cy = by + pad + fs / 2 + row * i as i32;
        legend_row(root, style, e, bx + pad, cy, sample)?;
    }
    Ok(())
}

/// Thin lines x = 0 and y = 0 where they fall inside the ranges (linear axes only).
pub(super) fn draw_zero_axes(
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
