//! The two figures of the performance section: time per operating point against the
//! pencil order (`bench/scaling.json`) and the eigen solve of ours against the peers'
//! best configurations (`bench/peers.json`). Both log–log, times in s.

use super::data::{BenchmarkError, Benchmarks, Peers, Pencil, Scaling, ScalingCase};
use super::{PEERS_FIGURE, REFERENCE_EXPONENT, SCALING_FIGURE};
use crate::report::plots::{xy_plot, Axes, LegendPosition, Marker, PlotError, PlotStyle, Series};

/// `(path relative to the report directory, SVG)` of every figure the data allow.
pub fn figures(b: Option<&Benchmarks>) -> Result<Vec<(String, String)>, BenchmarkError> {
    let mut out = vec![];
    if let Some(s) = b.and_then(|b| b.scaling.as_ref()) {
        out.push((SCALING_FIGURE.to_string(), scaling_figure(s)?));
    }
    if let Some(p) = b.and_then(|b| b.peers.as_ref()) {
        out.push((PEERS_FIGURE.to_string(), peers_figure(p)?));
    }
    Ok(out)
}

fn style() -> PlotStyle {
    PlotStyle::default()
        .with_legend(LegendPosition::OutsideRight)
        .with_size(940, 520)
}

const ORDER_LABEL: &str = "pencil order (state-space unknowns)";
const TIME_LABEL: &str = "time (s)";

/// Labels of the scaling figure's series, in drawing order.
pub const SCALING_SERIES: [&str; 5] = [
    "Krylov–Schur, total per operating point",
    "Krylov–Schur, eigen stage",
    "lower bound (one LU + 2·nev solves)",
    "dense path, total",
    "reference slope ∝ order^1.2",
];

/// Log–log time against pencil order: the Krylov–Schur total and eigen stage, the
/// lower bound, the dense total where measured, and a dashed order^1.2 line through
/// the first Krylov–Schur point.
pub fn scaling_figure(s: &Scaling) -> Result<String, PlotError> {
    let pts = |f: &dyn Fn(&ScalingCase) -> Option<f64>| -> Vec<(f64, f64)> {
        s.cases
            .iter()
            .filter_map(|c| Some((c.order as f64, f(c)?)))
            .collect()
    };
    let total = pts(&|c| Some(c.krylov.total));
    let mut series = vec![
        Series::line(SCALING_SERIES[0], total.clone())
            .with_marker(Some(Marker::Circle))
            .with_color(0),
        Series::line(SCALING_SERIES[1], pts(&|c| Some(c.krylov.eigen)))
            .with_marker(Some(Marker::Square))
            .with_color(1),
        Series::line(SCALING_SERIES[2], pts(&|c| Some(c.lower_bound)))
            .with_marker(Some(Marker::Triangle))
            .with_color(2),
        Series::line(
            SCALING_SERIES[3],
            pts(&|c| c.dense.as_ref().map(|d| d.total)),
        )
        .with_marker(Some(Marker::Cross))
        .with_color(3),
    ];
    if let (Some(&(n0, t0)), Some(n1)) = (total.first(), total.iter().map(|p| p.0).reduce(f64::max))
    {
        let line = [n0, n1]
            .iter()
            .map(|&n| (n, t0 * (n / n0).powf(REFERENCE_EXPONENT)))
            .collect();
        series.push(
            Series::line(SCALING_SERIES[4], line)
                .with_dash(true)
                .with_color(6),
        );
    }
    let axes = Axes::new(
        "Time per operating point against pencil order (bench/scaling.json)",
        ORDER_LABEL,
        TIME_LABEL,
    )
    .with_log(true, true);
    xy_plot(&style(), &axes, &series)
}

/// Labels of the peers figure's series, in drawing order.
pub const PEERS_SERIES: [&str; 7] = [
    "ours, Krylov–Schur",
    "ARPACK (SciPy eigs), best configuration",
    "SLEPc Krylov–Schur, best configuration",
    "ARPACK, SciPy defaults (naive)",
    "SLEPc, MUMPS automatic ordering (naive)",
    "ours, dense eigen",
    "LAPACK QZ (scipy.linalg.eig)",
];

/// Log–log eigen-solve time against pencil order for ours, the peers' best
/// configurations, the naive configurations (dashed) and the dense solvers.
pub fn peers_figure(p: &Peers) -> Result<String, PlotError> {
    let pts = |f: &dyn Fn(&Pencil) -> Option<f64>| -> Vec<(f64, f64)> {
        p.pencils
            .iter()
            .filter_map(|c| Some((c.order as f64, f(c)?)))
            .collect()
    };
    let series = vec![
        Series::line(PEERS_SERIES[0], pts(&|c| Some(c.ours_krylov_schur)))
            .with_marker(Some(Marker::Circle))
            .with_color(0),
        Series::line(PEERS_SERIES[1], pts(&|c| c.arpack_best))
            .with_marker(Some(Marker::Square))
            .with_color(1),
        Series::line(PEERS_SERIES[2], pts(&|c| c.slepc_best))
            .with_marker(Some(Marker::Triangle))
            .with_color(2),
        Series::line(PEERS_SERIES[3], pts(&|c| c.naive_arpack))
            .with_marker(Some(Marker::Square))
            .with_dash(true)
            .with_color(1),
        Series::line(PEERS_SERIES[4], pts(&|c| c.naive_slepc))
            .with_marker(Some(Marker::Triangle))
            .with_dash(true)
            .with_color(2),
        Series::line(PEERS_SERIES[5], pts(&|c| c.ours_dense_eigen))
            .with_marker(Some(Marker::HollowCircle))
            .with_color(3),
        Series::line(PEERS_SERIES[6], pts(&|c| c.scipy_eig_lapack))
            .with_marker(Some(Marker::Cross))
            .with_color(4),
    ];
    let axes = Axes::new(
        "Eigenvalue solve on the same pencils (bench/peers.json)",
        ORDER_LABEL,
        TIME_LABEL,
    )
    .with_log(true, true);
    xy_plot(&style(), &axes, &series)
}
