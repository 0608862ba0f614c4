//! Renders the context with the minijinja templates of `templates/` (strict
//! undefined behaviour) and writes the figures.

use super::context::{ReportContext, StudyOutcome};
use super::plots::{complex_plane, root_locus, xy_plot, Axes, Marker, PlotStyle, Series};
use crate::results::{SweepResult, SweepVariant};
use crate::study::description::{ModelSpec, StudySpec};
use crate::study::sweep::SweepParameter;
use minijinja::{Environment, UndefinedBehavior};

/// Rendering errors.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("template: {0}")]
    Template(#[from] minijinja::Error),
    #[error("plot: {0}")]
    Plot(#[from] super::plots::PlotError),
}

const MD: &str = include_str!("../../templates/report.md.j2");
const HTML: &str = include_str!("../../templates/index.html.j2");
const CSS: &str = include_str!("../../templates/style.css");
const TIME_DOMAIN_MD: &str = include_str!("../../templates/time_domain.md.j2");
const TIME_DOMAIN_HTML: &str = include_str!("../../templates/time_domain.html.j2");

/// `(report.md, index.html)`.
pub fn render(ctx: &ReportContext) -> Result<(String, String), RenderError> {
    let mut env = Environment::new();
    env.set_undefined_behavior(UndefinedBehavior::Strict);
    env.add_template("report.md", MD)?;
    env.add_template("index.html", HTML)?;
    env.add_template("time_domain.md", TIME_DOMAIN_MD)?;
    env.add_template("time_domain.html", TIME_DOMAIN_HTML)?;
    let value = minijinja::Value::from(minijinja::value::Serde(ctx));
    let md = env
        .get_template("report.md")?
        .render(minijinja::context! { r => value.clone() })?;
    let html = env
        .get_template("index.html")?
        .render(minijinja::context! { r => value, css => CSS })?;
    Ok((md, html))
}

/// The complex-plane figure of one table: computed free-rotation values and the
/// paper's values.
pub fn table_figure(o: &StudyOutcome) -> Result<String, RenderError> {
    let mut ours = vec![];
    let mut paper = vec![];
    for r in &o.results {
        ours.extend(r.eigenvalues.iter().map(|v| (v.0[0], v.0[1])));
        paper.extend(r.paper.iter().map(|v| (v.0[0], v.0[1])));
    }
    let series = vec![
        Series::new("computed", ours)
            .with_marker(Some(Marker::Circle))
            .with_color(0),
        Series::new("paper", paper)
            .with_marker(Some(Marker::Cross))
            .with_color(1),
    ];
    let title = format!(
        "Table {} — free rotation eigenvalues",
        o.spec.table.unwrap_or(0)
    );
    Ok(complex_plane(&PlotStyle::default(), &title, &series)?)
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
        SweepVariant::Reference => "Kg on unstretched length (paper)",
        SweepVariant::Current => "Kg on current length",
        SweepVariant::Consistent => "consistent, balanced",
    }
}

/// The sweep figures: root locus of the first variant coloured by the parameter,
/// with the paper's points; and Re λ, Im λ of every variant against the parameter.
/// Returns `(root locus SVG, parts SVG)`.
pub fn sweep_figures(
    spec: &StudySpec,
    results: &[SweepResult],
) -> Result<(String, String), RenderError> {
    let style = PlotStyle::default();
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
    let overlays = vec![Series::new("paper", paper)
        .with_marker(Some(Marker::Cross))
        .with_color(1)];
    let title = format!("Figure {figure} — root locus, {}", variant_label(first));
    let locus = root_locus(&style, &title, &pts, &label, &overlays)?;
    let mut series = vec![];
    for (k, r) in results.iter().enumerate() {
        let re: Vec<(f64, f64)> = r
            .values
            .iter()
            .zip(&r.eigenvalues)
            .map(|(x, p)| (*x, p[0].0[0].abs().max(p[1].0[0].abs())))
            .collect();
        let im: Vec<(f64, f64)> = r
            .values
            .iter()
            .zip(&r.eigenvalues)
            .map(|(x, p)| (*x, p[0].0[1].abs().max(p[1].0[1].abs())))
            .collect();
        series.push(Series::line(format!("|Re λ|, {}", variant_label(r)), re).with_color(2 * k));
        series.push(
            Series::line(format!("|Im λ|, {}", variant_label(r)), im)
                .with_color(2 * k + 1)
                .with_marker(Some(Marker::Circle)),
        );
    }
    let pp: Vec<(f64, f64)> = sweep
        .paper
        .iter()
        .map(|p| (p.value, p.re.abs().max(p.im.abs())))
        .collect();
    series.push(
        Series::new("paper |λ|", pp)
            .with_marker(Some(Marker::Cross))
            .with_color(6),
    );
    let axes = Axes::new(
        format!("Figure {figure} — free rotation pair"),
        label,
        "|Re λ|, |Im λ| (1/s)",
    );
    let parts = xy_plot(
        &style
            .with_legend(super::plots::LegendPosition::OutsideRight)
            .with_size(900, 480),
        &axes,
        &series,
    )?;
    Ok((locus, parts))
}
