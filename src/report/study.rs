//! The report of one user study (the `study` binary) from its run
//! ([`crate::run::study::StudyRun`]): `results.json` (the `report/` row contract plus
//! a `modes` array per row), `report.md`, `index.html` and a figure, and optionally
//! the pencils of every case.

use super::format;
use super::plots::{complex_plane, root_locus, Marker, PlotStyle, Series};
use super::render::RenderError;
use crate::results::output_set::{OutputDir, OutputError, OutputSet};
use crate::results::{CaseResult, FailedRow, Status};
use crate::run::study::{RowRef, StudyRun};
use faer::c64;
use minijinja::{Environment, UndefinedBehavior};
use serde::Serialize;

const MD: &str = include_str!("../../templates/study.md.j2");
const HTML: &str = include_str!("../../templates/study.html.j2");
const CSS: &str = include_str!("../../templates/style.css");

/// Errors writing a study's outputs.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error("json: {0}")]
    Json(#[from] serde_json::Error),
}

#[derive(Serialize)]
struct ModeRow {
    index: usize,
    lambda: String,
    frequency: String,
    damping: String,
    class: &'static str,
    harmonic: String,
    hub: String,
    blades: String,
}

#[derive(Serialize)]
struct CaseContext {
    number: usize,
    subcase: String,
    sweep: String,
    include: String,
    omega: String,
    loads: String,
    listed: String,
    reference: String,
    deviation: String,
    status: &'static str,
    status_class: &'static str,
    newton: String,
    counts: String,
    residual: String,
    accuracy: String,
    /// `--check-speed-mode`: the computed speed pole against its closed form.
    speed_mode: String,
    modes: Vec<ModeRow>,
    /// Modes of the row not shown (beyond [`MAX_REPORT_MODES`]; all are in
    /// results.json).
    more_modes: usize,
}

/// Most modes listed per row in report.md and index.html (the smallest |λ| first;
/// results.json has every one): a 1000-value sweep of a 1000-DOF model would
/// otherwise write two million table rows.
pub const MAX_REPORT_MODES: usize = 50;

#[derive(Serialize)]
struct StudyContext {
    title: String,
    description: String,
    file: String,
    version: &'static str,
    sweep: String,
    rows: usize,
    compared: usize,
    deviations: usize,
    figure: String,
    /// What the sweep's crossing searches and line fits found, one line per case.
    curves: Vec<String>,
    cases: Vec<CaseContext>,
    /// The failed rows and sweep curves, one message each.
    failed: Vec<String>,
}

fn c(v: &[f64; 2]) -> c64 {
    c64::new(v[0], v[1])
}

fn pct(x: f64) -> String {
    format!("{:.1} %", 100.0 * x)
}

fn case_context(k: usize, r: &CaseResult, zero: f64) -> CaseContext {
    let ours: Vec<c64> = r
        .comparison
        .as_ref()
        .map(|cm| cm.matched.iter().map(|v| c(&v.0)).collect())
        .unwrap_or_else(|| r.eigenvalues.iter().map(|v| c(&v.0)).collect());
    let refs: Vec<c64> = r
        .paper
        .iter()
        .chain(r.reference.iter())
        .map(|v| c(&v.0))
        .collect();
    let (status, status_class, deviation) = match &r.comparison {
        Some(cm) => (
            cm.row_status.mark(),
            match cm.row_status {
                Status::Exact | Status::Noise => "ok",
                Status::Within => "near",
                Status::Deviation => "bad",
            },
            format::real(cm.deviation.iter().copied().fold(0.0, f64::max), 2),
        ),
        None => ("", "", String::new()),
    };
    let omega = if r.model == "rigid-body" {
        format!(
            "({}, {}, {})",
            format::real(r.omega[0], 5),
            format::real(r.omega[1], 5),
            format::real(r.omega[2], 5)
        )
    } else {
        format::real(r.omega[0], 6)
    };
    let all_modes = r.modes.as_ref().map_or(0, |m| m.len());
    let modes = r
        .modes
        .iter()
        .flatten()
        .take(MAX_REPORT_MODES)
        .map(|m| ModeRow {
            index: m.index,
            lambda: format::complex(c(&m.lambda.0), 6, zero),
            frequency: format::real(m.frequency_hz, 5),
            damping: m
                .damping_ratio
                .map(|d| format::real(d, 3))
                .unwrap_or_else(|| "—".into()),
            class: m.class.label(),
            harmonic: m.harmonic.clone(),
            hub: pct(m.participation.hub),
            blades: format!(
                "{} / {} / {}",
                pct(m.participation.collective),
                pct(m.participation.cyclic),
                pct(m.participation.reactionless)
            ),
        })
        .collect();
    let speed_mode = r
        .speed_mode
        .as_ref()
        .map(|s| {
            let m = &s.closed_form;
            format!(
                "computed {} 1/s; closed form {} 1/s (relative deviation {}): Q_Ω = {} N·m·s/rad (law slope {}), H_Ω = J + Ω dJ/dΩ = {} kg·m², Q_Ω̇ = {} kg·m², first order Q_Ω/(H_Ω − Q_Ω̇) = {} 1/s",
                format::real(s.pole, 8),
                format::real(m.pole, 8),
                s.relative_deviation
                    .map(|d| format::real(d, 2))
                    .unwrap_or_else(|| "— (the closed form is 0)".into()),
                format::real(m.slope + m.load_torque_slope, 6),
                format::real(m.slope, 6),
                format::real(m.momentum_slope, 8),
                format::real(m.lag_torque_slope, 4),
                format::real(m.first_order_pole, 8),
            )
        })
        .unwrap_or_default();
    CaseContext {
        number: k,
        subcase: r.subcase.clone(),
        speed_mode,
        sweep: r
            .sweep
            .as_ref()
            .map(|s| format!("{} = {}", s.parameter, s.value))
            .unwrap_or_default(),
        include: r.include.join(", "),
        omega,
        loads: r.loads.clone(),
        listed: format::values(&ours, 5, zero),
        reference: if refs.is_empty() {
            String::new()
        } else {
            format::values(&refs, 5, 0.0)
        },
        deviation,
        status,
        status_class,
        newton: format!(
            "{} it., rel. residual {}",
            r.newton_iterations,
            format::real(r.newton_relative_residual, 2)
        ),
        counts: format!("{} / {}", r.finite_eigenvalues, r.infinite_eigenvalues),
        residual: format::real(r.max_residual, 2),
        accuracy: format::real(r.attainable_accuracy, 2),
        modes,
        more_modes: all_modes.saturating_sub(MAX_REPORT_MODES),
    }
}

/// The table row of a failed row: its labels and "failed" (the error is listed
/// under the table).
fn failed_context(k: usize, f: &FailedRow) -> CaseContext {
    CaseContext {
        number: k,
        subcase: f.subcase.clone(),
        sweep: f
            .sweep
            .as_ref()
            .map(|s| format!("{} = {}", s.parameter, crate::math::short(s.value)))
            .unwrap_or_default(),
        include: String::new(),
        omega: String::new(),
        loads: String::new(),
        listed: "failed (see Failed rows)".into(),
        reference: String::new(),
        deviation: String::new(),
        status: "✗ failed",
        status_class: "bad",
        newton: String::new(),
        counts: String::new(),
        residual: String::new(),
        accuracy: String::new(),
        speed_mode: String::new(),
        modes: vec![],
        more_modes: 0,
    }
}

/// The figure of a study: free-rotation eigenvalues in the complex plane (a root
/// locus coloured by the swept parameter for sweeps), reference values as crosses.
pub fn figure(run: &StudyRun) -> Result<String, RenderError> {
    let style = PlotStyle::default();
    let refs: Vec<(f64, f64)> = run
        .runs
        .iter()
        .flat_map(|(_, r)| r.result.paper.iter().chain(r.result.reference.iter()))
        .map(|v| (v.0[0], v.0[1]))
        .collect();
    let overlays = if refs.is_empty() {
        vec![]
    } else {
        vec![Series::new("reference", refs)
            .with_marker(Some(Marker::Cross))
            .with_color(1)]
    };
    let title = format!("{} — free rotation eigenvalues", run.spec.title);
    match &run.spec.sweep {
        Some(s) => {
            let pts: Vec<(f64, f64, f64)> = run
                .runs
                .iter()
                .flat_map(|(_, r)| {
                    let v = r.result.sweep.as_ref().map_or(0.0, |p| p.value);
                    r.result
                        .free_rotation
                        .iter()
                        .map(move |z| (z.0[0], z.0[1], v))
                })
                .collect();
            let unit = s.parameter.unit();
            let label = if unit.is_empty() {
                s.parameter.label().to_string()
            } else {
                format!("{} ({unit})", s.parameter.label())
            };
            Ok(root_locus(&style, &title, &pts, &label, &overlays)?)
        }
        None => {
            let ours: Vec<(f64, f64)> = run
                .runs
                .iter()
                .flat_map(|(_, r)| r.result.free_rotation.iter().map(|z| (z.0[0], z.0[1])))
                .collect();
            let mut series = vec![Series::new("computed", ours)
                .with_marker(Some(Marker::Circle))
                .with_color(0)];
            series.extend(overlays);
            Ok(complex_plane(&style, &title, &series)?)
        }
    }
}

/// One line per sweep curve with a crossing search or a line fit.
fn curve_lines(run: &StudyRun) -> Vec<String> {
    let Some(sw) = &run.spec.sweep else {
        return vec![];
    };
    let unit = sw.parameter.unit();
    let with_unit = |x: f64, digits: usize| {
        let v = format::real(x, digits);
        if unit.is_empty() {
            v
        } else {
            format!("{v} {unit}")
        }
    };
    let mut out = vec![];
    for c in &run.curves {
        let name = format!("case {} ({})", c.case, c.subcase);
        if c.find_crossing {
            out.push(match c.crossing {
                Some(x) => format!(
                    "{name}: λ² of the free rotation pair changes sign (real → imaginary) at {} = {} (root finding between the bracketing sweep values).",
                    sw.parameter.label(),
                    with_unit(x, 6)
                ),
                None => format!(
                    "{name}: no sign change of λ² from + to − between {} = {} and {}{}.",
                    sw.parameter.label(),
                    sw.from,
                    sw.to,
                    if unit.is_empty() {
                        String::new()
                    } else {
                        format!(" {unit}")
                    }
                ),
            });
        }
        if let (Some(sl), Some(r2)) = (c.slope, c.r_squared) {
            out.push(format!(
                "{name}: |Re λ| against {}: slope {} 1/s per {}, R² = {}.",
                sw.parameter.label(),
                format::real(sl, 6),
                if unit.is_empty() { "unit" } else { unit },
                format::real(r2, 9)
            ));
        }
    }
    out
}

/// Escapes a string for a Markdown table cell.
fn md_cell(s: String) -> String {
    s.replace('|', "\\|").replace(['\n', '\r'], " ")
}

/// `(report.md, index.html)` of a study run; `figure` is the figure's relative path.
pub fn render(run: &StudyRun, figure: &str) -> Result<(String, String), RenderError> {
    let zero = 1e-12;
    let cases: Vec<CaseContext> = run
        .rows()
        .into_iter()
        .map(|(k, r)| match r {
            RowRef::Done { run: r, .. } => case_context(k, &r.result, zero),
            RowRef::Failed(f) => failed_context(k, f),
        })
        .collect();
    let compared = run
        .runs
        .iter()
        .filter(|(_, r)| r.result.comparison.is_some())
        .count();
    let deviations = run
        .runs
        .iter()
        .filter(|(_, r)| {
            r.result
                .comparison
                .as_ref()
                .is_some_and(|c| c.row_status == Status::Deviation)
        })
        .count();
    let ctx = StudyContext {
        title: run.spec.title.clone(),
        description: run.spec.description.clone(),
        file: run.file.clone(),
        version: env!("CARGO_PKG_VERSION"),
        sweep: run
            .spec
            .sweep
            .as_ref()
            .map(|s| {
                format!(
                    "{} from {} to {} ({} values)",
                    s.parameter.label(),
                    s.from,
                    s.to,
                    s.count
                )
            })
            .unwrap_or_default(),
        rows: cases.len(),
        compared,
        deviations,
        figure: figure.into(),
        curves: curve_lines(run),
        cases,
        failed: run.failed.iter().map(|f| f.error.clone()).collect(),
    };
    let mut env = Environment::new();
    env.set_undefined_behavior(UndefinedBehavior::Strict);
    env.add_filter("md", md_cell);
    env.add_template("study.md", MD)?;
    env.add_template("study.html", HTML)?;
    let value = minijinja::Value::from(minijinja::value::Serde(&ctx));
    let md = env
        .get_template("study.md")?
        .render(minijinja::context! { s => value.clone() })?;
    let html = env
        .get_template("study.html")?
        .render(minijinja::context! { s => value, css => CSS })?;
    Ok((md, html))
}

/// One item of a JSON array, as a value (or the error making it).
type JsonItem = Result<serde_json::Value, serde_json::Error>;

/// The pretty JSON text of `{"key": [items…], …}` with the keys sorted (as a
/// `serde_json::Value` object prints them), written item by item: each item is
/// turned into a `Value` and printed on its own, so the memory is that of one item.
fn write_json_arrays<W: std::io::Write>(
    w: &mut W,
    arrays: &mut [(&str, &mut dyn Iterator<Item = JsonItem>)],
) -> Result<(), WriteError> {
    arrays.sort_by(|a, b| a.0.cmp(b.0));
    let ioe = |e: std::io::Error| WriteError::Json(serde_json::Error::io(e));
    w.write_all(b"{\n").map_err(ioe)?;
    for (k, (key, items)) in arrays.iter_mut().enumerate() {
        if k > 0 {
            w.write_all(b",\n").map_err(ioe)?;
        }
        write!(w, "  {}: [", serde_json::to_string(key)?).map_err(ioe)?;
        let mut first = true;
        for item in items {
            w.write_all(if first { b"\n" } else { b",\n" })
                .map_err(ioe)?;
            first = false;
            let text = serde_json::to_string_pretty(&item?)?;
            for (i, line) in text.lines().enumerate() {
                if i > 0 {
                    w.write_all(b"\n").map_err(ioe)?;
                }
                write!(w, "    {line}").map_err(ioe)?;
            }
        }
        w.write_all(if first { b"]" } else { b"\n  ]" })
            .map_err(ioe)?;
    }
    w.write_all(b"\n}\n").map_err(ioe)?;
    Ok(())
}

/// Writes `results.json`, `figures/free_rotation.svg`, `report.md` and `index.html`
/// of a run into the directory `out` of an output set; the caller commits the set
/// with every other file of the run (the pencils, streamed while the rows ran), so
/// that all of them appear at once or none does ([`crate::results::output_set`]).
pub fn write(run: &StudyRun, set: &OutputSet, out: OutputDir) -> Result<(), WriteError> {
    let mut cases = run
        .runs
        .iter()
        .map(|(_, r)| serde_json::to_value(&r.result));
    let mut failed = run.failed.iter().map(serde_json::to_value);
    let mut sweeps = run
        .curves
        .iter()
        .map(|c| serde_json::to_value(c.with_case()));
    let mut arrays: Vec<(&str, &mut dyn Iterator<Item = JsonItem>)> = vec![("cases", &mut cases)];
    if run.spec.sweep.is_some() {
        arrays.push(("sweeps", &mut sweeps));
    }
    if !run.failed.is_empty() {
        arrays.push(("failed", &mut failed));
    }
    let mut f = set.create(out, "results.json")?;
    write_json_arrays(&mut f, &mut arrays)?;
    f.finish()?;
    let fig = "figures/free_rotation.svg";
    set.write(out, fig, figure(run)?)?;
    let (md, html) = render(run, fig)?;
    set.write(out, "report.md", md)?;
    set.write(out, "index.html", html)?;
    Ok(())
}

/// The pencil files of one row (`<stem>_A.mtx`, `<stem>_E.mtx`, `<stem>_map.json`,
/// [`crate::results::export::export_stem`]) into the directory `dir` of an output set.
pub fn write_pencil(
    set: &OutputSet,
    dir: OutputDir,
    row: usize,
    case: usize,
    run: &crate::run::CaseRun,
    pencil: &crate::results::export::PencilExport,
) -> Result<(), WriteError> {
    let stem = crate::results::export::export_stem(row, case, &run.result);
    set.write(dir, &format!("{stem}_A.mtx"), &pencil.a)?;
    set.write(dir, &format!("{stem}_E.mtx"), &pencil.e)?;
    set.write(
        dir,
        &format!("{stem}_map.json"),
        serde_json::to_string_pretty(&pencil.map)? + "\n",
    )?;
    Ok(())
}
