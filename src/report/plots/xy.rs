//! The xy figure: scatter/line series with a legend, optionally log–log.

use super::*;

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
    let top_axis = axes
        .top
        .as_ref()
        .filter(|t| !axes.log_x && t.scale.is_finite() && t.scale != 0.0);
    render(style, |root, layers| {
        let body = titled(root, style, &axes.title)?;
        let entries = legend_entries(style, series);
        let (main, _, outside) = legend_area(&body, style, &entries, 0)?;
        let (w, h) = area_size(&main);
        let layout = Layout::compute(
            style,
            w,
            h,
            (axes.log_x, axes.log_y),
            top_axis.is_some(),
            &|_, _| (xr, yr),
        )?;
        let chart = build_chart(&main, style, &layout, &axes.x_label, &axes.y_label)?;
        let rect = plot_rect(&chart);
        for m in &axes.marks {
            draw_mark(root, style, &layout, rect, m, layers)?;
        }
        let covered = draw_series(root, &chart, style, &layout, series, layers)?;
        draw_frame(root, rect)?;
        if let Some(t) = top_axis {
            draw_top_axis(root, style, &layout, rect, t)?;
        }
        queue_legend(layers, style, rect, entries, covered, outside);
        Ok(())
    })
}
