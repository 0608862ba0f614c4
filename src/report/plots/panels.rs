//! The stacked-panels figure: several charts one above the other sharing the
//! horizontal axis (a Campbell diagram's frequency and damping; a mode shape's flap,
//! edge and torsion), short text notes at data positions (line numbers, nP labels),
//! and one legend right of the panels.

use super::*;

/// A text note at a data position of a panel (drawn only inside the plot area).
#[derive(Clone, Debug, PartialEq)]
pub struct Note {
    pub x: f64,
    pub y: f64,
    pub text: String,
    /// Palette index of the text colour; `None`: black.
    pub color: Option<usize>,
}

/// One panel of a [`stacked`] figure.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Panel {
    /// Label of the vertical axis.
    pub y_label: String,
    pub series: Vec<Series>,
    /// Fixed vertical range; `None` fits the panel's data in the shared x range.
    pub y_range: Option<(f64, f64)>,
    pub notes: Vec<Note>,
}

/// Panels stacked vertically with the shared horizontal axis `x_label` (fixed range
/// `x_range` or fitted to all data), the legend of `legend` right of them (series
/// with an empty label are left out). Deterministic; non-finite points are skipped.
pub fn stacked(
    style: &PlotStyle,
    title: &str,
    x_label: &str,
    x_range: Option<(f64, f64)>,
    panels: &[Panel],
    legend: &[Series],
) -> Result<String, PlotError> {
    if panels.is_empty() {
        return Err(PlotError::InvalidStyle(
            "a stacked figure needs a panel".into(),
        ));
    }
    let xr = match x_range {
        Some(r) => check_range("x", r, false)?,
        None => auto_range(
            panels
                .iter()
                .flat_map(|p| p.series.iter())
                .flat_map(|s| s.points.iter())
                .map(|p| p.0)
                .filter(|x| x.is_finite()),
            false,
        ),
    };
    let ranges: Vec<(f64, f64)> = panels
        .iter()
        .map(|p| match p.y_range {
            Some(r) => check_range("y", r, false),
            None => Ok(auto_range(
                p.series
                    .iter()
                    .flat_map(|s| s.points.iter())
                    .filter(|q| q.0.is_finite() && q.1.is_finite() && q.0 >= xr.0 && q.0 <= xr.1)
                    .map(|q| q.1),
                false,
            )),
        })
        .collect::<Result<_, _>>()?;
    let legend_style = style.clone().with_legend(LegendPosition::OutsideRight);
    render(style, |root, layers| {
        let body = titled(root, style, title)?;
        let entries = legend_entries(style, legend);
        let (main, _, outside) = legend_area(&body, &legend_style, &entries, 0)?;
        let (_, h) = area_size(&main);
        let each = h / panels.len() as u32;
        let mut areas = vec![];
        let mut rest = main.clone();
        for k in 0..panels.len() {
            if k + 1 == panels.len() {
                areas.push(rest.clone());
            } else {
                let (top, bottom) = rest.split_vertically(each);
                rest = bottom;
                areas.push(top);
            }
        }
        // one layout per panel, then the widest tick labels for all (aligned plot
        // areas); the axis description only under the last panel
        let mut layouts = vec![];
        for (k, (area, yr)) in areas.iter().zip(&ranges).enumerate() {
            let (w, ah) = area_size(area);
            let mut l = Layout::compute(style, w, ah, (false, false), false, &|_, _| (xr, *yr))?;
            if k + 1 < panels.len() {
                l.x_area = 2 * TICK + style.font_size + style.font_size / 3;
            }
            layouts.push(l);
        }
        let y_area = layouts.iter().map(|l| l.y_area).max().unwrap_or(0);
        let mut first_rect = None;
        for (k, ((panel, area), layout)) in panels.iter().zip(&areas).zip(&mut layouts).enumerate()
        {
            layout.y_area = y_area;
            let label = if k + 1 == panels.len() { x_label } else { " " };
            let chart = build_chart(area, style, layout, label, &panel.y_label)?;
            draw_series(root, &chart, style, layout, &panel.series, layers)?;
            let rect = plot_rect(&chart);
            draw_frame(root, rect)?;
            let (x0, y0, x1, y1) = rect;
            for n in &panel.notes {
                if !(n.x.is_finite() && n.y.is_finite()) {
                    continue;
                }
                let (px, py) = chart.backend_coord(&(n.x, n.y));
                let tw = text_width(&n.text, style.font_size * 4 / 5) as i32;
                if px < x0 || px + tw > x1 || py < y0 || py > y1 {
                    continue;
                }
                let color = n.color.map_or(BLACK, |c| style.color(c));
                let ts = text_style(style, style.font_size * 4 / 5)
                    .color(&color)
                    .pos(Pos::new(HPos::Left, VPos::Center));
                root.draw_text(&n.text, &ts, (px + 3, py))
                    .map_err(draw_err)?;
            }
            first_rect.get_or_insert(rect);
        }
        if let Some(rect) = first_rect {
            queue_legend(layers, &legend_style, rect, entries, vec![], outside);
        }
        Ok(())
    })
}
