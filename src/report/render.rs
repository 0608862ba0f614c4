//! Renders the context with the minijinja templates of `templates/` (strict
//! undefined behaviour) and writes the figures.

use super::context::{ReportContext, StudyOutcome};
use super::plots::{complex_plane, Marker, PlotStyle, Series};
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

/// `(report.md, index.html)`.
pub fn render(ctx: &ReportContext) -> Result<(String, String), RenderError> {
    let mut env = Environment::new();
    env.set_undefined_behavior(UndefinedBehavior::Strict);
    env.add_template("report.md", MD)?;
    env.add_template("index.html", HTML)?;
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
