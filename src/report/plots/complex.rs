//! The complex-plane figure: eigenvalues with zero axes and symmetric ranges.

use super::*;

/// Largest finite |x| and |y| over the points.
pub(super) fn extents(points: impl Iterator<Item = (f64, f64)>) -> (f64, f64) {
    points
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .fold((0.0f64, 0.0f64), |(ex, ey), (x, y)| {
            (ex.max(x.abs()), ey.max(y.abs()))
        })
}

/// Symmetric complex-plane ranges for a plot area of `pw` x `ph` pixels; extents
/// below `floor` are raised to it.
pub(super) fn complex_ranges(
    (ex, ey): (f64, f64),
    pw: f64,
    ph: f64,
    aspect: Aspect,
    floor: f64,
) -> ((f64, f64), (f64, f64)) {
    const PAD: f64 = 1.15;
    // Extents below 1e-9 of the other one are numerical noise: treat them as zero.
    let scale = ex.max(ey);
    let ex = if ex <= 1e-9 * scale { 0.0 } else { ex };
    let ey = if ey <= 1e-9 * scale { 0.0 } else { ey };
    let (ex, ey) = if floor > 0.0 {
        (ex.max(floor), ey.max(floor))
    } else {
        (ex, ey)
    };
    let scale = ex.max(ey);
    if scale == 0.0 {
        let u = PAD / (pw.min(ph) / 2.0);
        return ((-u * pw / 2.0, u * pw / 2.0), (-u * ph / 2.0, u * ph / 2.0));
    }
    let ux = ex / (pw / 2.0);
    let uy = ey / (ph / 2.0);
    let equal = match aspect {
        Aspect::Equal => true,
        Aspect::Free => ex == 0.0 || ey == 0.0,
        Aspect::Auto => ex == 0.0 || ey == 0.0 || (ux / uy <= 10.0 && uy / ux <= 10.0),
    };
    if equal {
        let u = ux.max(uy) * PAD;
        ((-u * pw / 2.0, u * pw / 2.0), (-u * ph / 2.0, u * ph / 2.0))
    } else {
        ((-ex * PAD, ex * PAD), (-ey * PAD, ey * PAD))
    }
}

/// Eigenvalues in the complex plane (x = Re λ, y = Im λ, in 1/s).
///
/// Ranges are symmetric about zero with padding; the scale follows [`PlotStyle::aspect`]
/// (equal by default unless real and imaginary extents are very different). Thin zero axes
/// are drawn. All-zero data gets ±1 (on the shorter side).
pub fn complex_plane(
    style: &PlotStyle,
    title: &str,
    series: &[Series],
) -> Result<String, PlotError> {
    let (ex, ey) = extents(series.iter().flat_map(|s| s.points.iter().copied()));
    render(style, |root, layers| {
        let body = titled(root, style, title)?;
        let entries = legend_entries(style, series);
        let (main, _, outside) = legend_area(&body, style, &entries, 0)?;
        let (w, h) = area_size(&main);
        let layout = Layout::compute(style, w, h, (false, false), false, &|pw, ph| {
            complex_ranges((ex, ey), pw, ph, style.aspect, style.floor)
        })?;
        let chart = build_chart(&main, style, &layout, RE_LABEL, IM_LABEL)?;
        draw_zero_axes(root, &chart, &layout)?;
        let covered = draw_series(root, &chart, style, &layout, series, layers)?;
        let rect = plot_rect(&chart);
        draw_frame(root, rect)?;
        queue_legend(layers, style, rect, entries, covered, outside);
        Ok(())
    })
}

/// Axis label of the real part in the complex-plane figures.
pub const RE_LABEL: &str = "Re λ (1/s)";
/// Axis label of the imaginary part in the complex-plane figures.
pub const IM_LABEL: &str = "Im λ (1/s)";
