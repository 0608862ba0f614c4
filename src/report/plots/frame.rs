//! The layout of a chart in its drawing area, the chart with its ticked axes, the
//! frame and the title.

use super::*;

/// Pixel layout of one chart inside its drawing area.
#[derive(Clone, Debug)]
pub(super) struct Layout {
    pub(super) top: u32,
    pub(super) bottom: u32,
    pub(super) left: u32,
    pub(super) right: u32,
    pub(super) x_area: u32,
    pub(super) y_area: u32,
    pub(super) x: AxisSpec,
    pub(super) y: AxisSpec,
}

/// Tick mark length in pixels (plotters puts tick labels at twice this distance).
pub(super) const TICK: u32 = 5;

impl Layout {
    /// Computes margins and ticks for an area of `w` x `h` pixels. `ranges` gives plot-space
    /// ranges for a plot area of the given pixel size (used for equal aspect).
    pub(super) fn compute(
        style: &PlotStyle,
        w: u32,
        h: u32,
        log: (bool, bool),
        top_axis: bool,
        ranges: &dyn Fn(f64, f64) -> ((f64, f64), (f64, f64)),
    ) -> Result<Layout, PlotError> {
        let fs = style.font_size;
        let top = fs / 2 + 2 + if top_axis { top_axis_height(fs) } else { 0 };
        let bottom = fs / 3 + 2;
        let left = fs / 3 + 2;
        // tick labels + gap + axis description
        let x_area = 2 * TICK + fs + fs / 2 + fs + fs / 4;
        let desc = fs + fs / 3;
        let mut y_area = 2 * TICK + 4 * fs + desc;
        let mut right = fs;
        let mut result = None;
        for _ in 0..4 {
            let plot_w = w.saturating_sub(left + right + y_area);
            let plot_h = h.saturating_sub(top + bottom + x_area);
            if plot_w < 40 || plot_h < 40 {
                return Err(PlotError::InvalidStyle(format!(
                    "{w}x{h} pixels leave no room for the plotting area"
                )));
            }
            let ((x0, x1), (y0, y1)) = ranges(f64::from(plot_w), f64::from(plot_h));
            let y_target = ((f64::from(plot_h) / (2.6 * f64::from(fs))) as usize).clamp(2, 10);
            let y = axis_spec(y0, y1, log.1, y_target, plot_h, fs);
            let x = x_axis_spec(x0, x1, log.0, plot_w, fs);
            let new_y_area = 2 * TICK + y.max_label_width(fs) + fs / 2 + desc;
            let last_half = x
                .ticks
                .last()
                .filter(|t| t.0 >= x1 - 0.02 * (x1 - x0))
                .map(|t| text_width(&t.1, fs) / 2)
                .unwrap_or(0);
            let new_right = fs.max(last_half + 4);
            let stable = new_y_area == y_area && new_right == right;
            y_area = new_y_area;
            right = new_right;
            result = Some((x, y));
            if stable {
                break;
            }
        }
        let (x, y) = result.expect("loop runs at least once");
        Ok(Layout {
            top,
            bottom,
            left,
            right,
            x_area,
            y_area,
            x,
            y,
        })
    }
}

/// Ticks for an axis of `pixels` length; log axes get minor grid lines only where decades
/// are long enough for them not to crowd.
pub(super) fn axis_spec(
    lo: f64,
    hi: f64,
    log: bool,
    target: usize,
    pixels: u32,
    fs: u32,
) -> AxisSpec {
    if log {
        let per_decade = f64::from(pixels) / (hi - lo);
        AxisSpec::logarithmic(lo, hi, target, per_decade >= 6.0 * f64::from(fs))
    } else {
        AxisSpec::linear(lo, hi, target)
    }
}

/// Horizontal axis: as many ticks as fit without the labels crowding each other.
pub(super) fn x_axis_spec(lo: f64, hi: f64, log: bool, plot_w: u32, fs: u32) -> AxisSpec {
    let mut target = ((f64::from(plot_w) / (6.0 * f64::from(fs))) as usize).clamp(2, 10);
    loop {
        let spec = axis_spec(lo, hi, log, target, plot_w, fs);
        let n = spec.ticks.len().max(1) as u32;
        let needed = n * (spec.max_label_width(fs) + fs * 3 / 2);
        if needed <= plot_w || target <= 2 {
            return spec;
        }
        target -= 1;
    }
}

pub(super) type Chart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<TickedRange, TickedRange>>;

/// Builds a chart with grid, ticks, tick labels and axis descriptions.
pub(super) fn build_chart<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    style: &PlotStyle,
    layout: &Layout,
    x_label: &str,
    y_label: &str,
) -> Result<Chart<'a, 'b>, PlotError> {
    let mut chart = ChartBuilder::on(area)
        .margin_top(layout.top)
        .margin_bottom(layout.bottom)
        .margin_left(layout.left)
        .margin_right(layout.right)
        .x_label_area_size(layout.x_area)
        .y_label_area_size(layout.y_area)
        .build_cartesian_2d(layout.x.coord(), layout.y.coord())
        .map_err(draw_err)?;
    let x_fmt = |v: &f64| layout.x.label_for(*v);
    let y_fmt = |v: &f64| layout.y.label_for(*v);
    let x_label = if x_label.is_empty() { "x" } else { x_label };
    let y_label = if y_label.is_empty() { "y" } else { y_label };
    chart
        .configure_mesh()
        .bold_line_style(GRID.stroke_width(1))
        .light_line_style(GRID_LIGHT.stroke_width(1))
        .axis_style(BLACK.stroke_width(1))
        .set_all_tick_mark_size(TICK)
        .label_style(text_style(style, style.font_size))
        .axis_desc_style(text_style(style, style.font_size))
        .x_desc(x_label)
        .y_desc(y_label)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .draw()
        .map_err(draw_err)?;
    Ok(chart)
}

/// Plot-area rectangle in absolute pixels: (x0, y0, x1, y1), inclusive.
pub(super) fn plot_rect(chart: &Chart<'_, '_>) -> (i32, i32, i32, i32) {
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    (xr.start, yr.start, xr.end - 1, yr.end - 1)
}

/// Black frame around the plotting area.
pub(super) fn draw_frame(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    rect: (i32, i32, i32, i32),
) -> Result<(), PlotError> {
    // plotters draws the left and bottom axis lines just outside the plotting area;
    // the frame goes there too so that all four sides coincide.
    let (x0, y0, x1, y1) = rect;
    root.draw(&Rectangle::new(
        [(x0 - 1, y0 - 1), (x1 + 1, y1 + 1)],
        BLACK.stroke_width(1),
    ))
    .map_err(draw_err)
}

/// Draws the title and returns the area below it.
pub(super) fn titled<'b>(
    root: &DrawingArea<SVGBackend<'b>, Shift>,
    style: &PlotStyle,
    title: &str,
) -> Result<DrawingArea<SVGBackend<'b>, Shift>, PlotError> {
    if title.is_empty() {
        return Ok(root.margin(style.font_size / 2, 0, 0, 0));
    }
    let px = (f64::from(style.font_size) * 1.25).round() as u32;
    let top = style.font_size * 2 / 3;
    let ts = text_style(style, px).pos(Pos::new(HPos::Center, VPos::Top));
    root.draw_text(title, &ts, ((style.width / 2) as i32, top as i32))
        .map_err(draw_err)?;
    Ok(root.split_vertically(top + px + style.font_size / 4).1)
}
