//! The figures of the paper report (tables, sweeps) from the study outcomes.

use super::context::StudyOutcome;
use super::plots::{
    complex_plane, computed_series, reference_series, root_locus, xy_plot, Axes, Marker, PlotStyle,
    Series,
};
use crate::results::{SweepResult, SweepVariant};
use crate::study::description::{ModelSpec, StudySpec};
use crate::study::sweep::SweepParameter;

/// Rendering errors.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("template: {0}")]
    Template(#[from] minijinja::Error),
    #[error("plot: {0}")]
    Plot(#[from] super::plots::PlotError),
    #[error("page: {0}")]
    Html(#[from] super::document::HtmlError),
}

/// A row's label in figure legends: its number in the table and what sets it apart
/// from the other rows. A rigid body (Tables 1–2, every row with the same terms):
/// its terms, inertia case and the axis it spins about. A rotor: its terms and speed, and
/// its free axes when the table has rows with different ones (`tag_free`).
pub fn row_label(k: usize, r: &crate::results::CaseResult, tag_free: bool) -> String {
    let terms = if r.include.is_empty() {
        "K_m only".to_string()
    } else {
        r.include.join(" + ")
    };
    if r.model == "rigid-body" {
        let axis = (0..3)
            .max_by(|&a, &b| r.omega[a].abs().total_cmp(&r.omega[b].abs()))
            .unwrap_or(0);
        return format!(
            "{}. {terms}, {}, spin about {}",
            k + 1,
            r.subcase,
            ["X", "Y", "Z"][axis]
        );
    }
    let w = r.omega[0];
    let speed = if w == 0.0 {
        ", at rest".into()
    } else {
        format!(", ω = {}", super::format::real(w, 4))
    };
    let free = match (tag_free, r.free.as_str()) {
        (false, _) => String::new(),
        (true, "three-axes") => " (3 axes free)".into(),
        (true, "x-axis") => " (X free)".into(),
        (true, other) => format!(" ({other})"),
    };
    format!("{}. {terms}{speed}{free}", k + 1)
}

/// The complex-plane figure of one table: per row (one colour each) the paper's
/// values as filled dots under our values as open rings; axes floored at the
/// table's zero threshold.
pub fn table_figure(o: &StudyOutcome) -> Result<String, RenderError> {
    let mut series = vec![];
    let pt = |v: &crate::results::Complex2| (v.0[0], v.0[1]);
    for (k, r) in o.results.iter().enumerate() {
        series.push(reference_series("", r.paper.iter().map(pt).collect(), k));
    }
    let tag_free = o.results.iter().any(|r| r.free != o.results[0].free);
    for (k, r) in o.results.iter().enumerate() {
        series.push(computed_series(
            row_label(k, r, tag_free).replace('_', ""),
            r.eigenvalues.iter().map(pt).collect(),
            k,
        ));
    }
    series.push(reference_series("paper (filled dot)", vec![], 6));
    let title = format!(
        "Table {}: computed (rings) and published (dots)",
        o.spec.table.unwrap_or(0)
    );
    let rows = o.results.len().div_ceil(2) as u32 + 1;
    let style = PlotStyle::report()
        .with_floor(o.spec.tolerance.zero)
        .with_size(760, 420 + 22 * rows);
    Ok(complex_plane(&style, &title, &series)?)
}

/// The axis label of a sweep's parameter, "quantity (unit)".
fn param_label(spec: &StudySpec, p: SweepParameter) -> String {
    match p {
        SweepParameter::SpeedRpm => "rotor speed (rpm)".into(),
        SweepParameter::LoadFraction => {
            let loads = match spec.case_model(0) {
                Ok(ModelSpec::Rotor(r)) => r.loads.label(),
                _ => "none",
            };
            let what = if loads == "follower" {
                "follower-force"
            } else {
                "load"
            };
            format!("{what} amplitude (fraction of full load)")
        }
        other if other.unit().is_empty() => other.label().into(),
        other => format!("{} ({})", other.label(), other.unit()),
    }
}

fn variant_label(r: &SweepResult) -> &'static str {
    match r.variant {
        SweepVariant::Reference => "paper formulation, Kg on the unstretched length",
        SweepVariant::Current => "paper formulation, Kg on the current length",
        SweepVariant::Consistent => "consistent formulation, torque balanced",
    }
}

/// The full out-of-plane follower force per blade [N] of a load-fraction sweep.
fn full_force(spec: &StudySpec) -> Option<f64> {
    match spec.case_model(0) {
        Ok(ModelSpec::Rotor(r)) => match r.loads {
            crate::study::description::LoadSpec::Follower { out_of_plane, .. } => {
                out_of_plane.filter(|f| *f > 0.0)
            }
            _ => None,
        },
        _ => None,
    }
}

/// The sweep figures: the root locus of the first variant coloured by the parameter,
/// with the paper's points as filled dots; and log |λ| of the free-rotation pair of
/// every variant against the parameter (a load fraction shown as force in kN, the
/// fraction on a top axis), crossings marked. Returns `(root locus SVG, |λ| SVG)`.
pub fn sweep_figures(
    spec: &StudySpec,
    results: &[SweepResult],
) -> Result<(String, String), RenderError> {
    let style = PlotStyle::report();
    let Some(sweep) = &spec.sweep else {
        unreachable!("sweep figures come from studies with a [sweep]")
    };
    let figure = spec.figure.unwrap_or(0);
    let label = param_label(spec, sweep.parameter);
    let first = &results[0];
    let pts: Vec<(f64, f64, f64)> = first
        .values
        .iter()
        .zip(&first.eigenvalues)
        .flat_map(|(x, p)| p.iter().map(move |z| (z.0[0], z.0[1], *x)))
        .collect();
    let paper: Vec<(f64, f64)> = sweep
        .paper
        .iter()
        .flat_map(|p| [(p.re, p.im), (-p.re, -p.im)])
        .collect();
    let overlays = vec![reference_series("paper", paper, 1)];
    let title = format!("Figure {figure}: root locus, {}", variant_label(first));
    let locus = root_locus(
        &style.clone().with_size(760, 560),
        &title,
        &pts,
        &label,
        &overlays,
    )?;
    // force in kN for a load-fraction sweep, the fraction on the top axis
    let force = (sweep.parameter == SweepParameter::LoadFraction)
        .then(|| full_force(spec))
        .flatten();
    let (scale, x_label) = match force {
        Some(f) => (
            f / 1e3,
            "out-of-plane follower force per blade (kN)".to_string(),
        ),
        None => (1.0, label.clone()),
    };
    let mut series = vec![];
    let mut axes = Axes::new(
        format!("Figure {figure}: |λ| of the free-rotation pair (log scale)"),
        x_label,
        "|λ| (1/s)",
    )
    .with_log(false, true);
    if force.is_some() {
        axes = axes.with_top_axis(1.0 / scale, "fraction of the full load");
    }
    for (k, r) in results.iter().enumerate() {
        let mag: Vec<(f64, f64)> = r
            .values
            .iter()
            .zip(&r.eigenvalues)
            .map(|(x, p)| {
                let m = p[0].0[0].hypot(p[0].0[1]).max(p[1].0[0].hypot(p[1].0[1]));
                (x * scale, m)
            })
            .collect();
        series.push(
            Series::line(variant_label(r), mag)
                .with_color(k)
                .with_marker(Some(Marker::Circle))
                .with_size(2),
        );
        if let Some(x) = r.crossing {
            let unit = if sweep.parameter == SweepParameter::SpeedRpm {
                " rpm"
            } else {
                ""
            };
            axes = axes.with_mark(
                x * scale,
                format!("crossing {}{unit}", super::format::real(x, 4)),
            );
        }
    }
    let pp: Vec<(f64, f64)> = sweep
        .paper
        .iter()
        .map(|p| (p.value * scale, p.re.hypot(p.im)))
        .filter(|p| p.1 > 0.0)
        .collect();
    series.push(reference_series("paper", pp, 6));
    // exact zeros (round-off, below 1e-9 of the largest value) are not drawn on the
    // log axis: they would stretch it over twenty decades
    let top = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .fold(0.0_f64, f64::max);
    for s in &mut series {
        s.points.retain(|p| p.1 > 1e-9 * top);
    }
    let parts = xy_plot(&style.with_size(760, 540), &axes, &series)?;
    Ok((locus, parts))
}
