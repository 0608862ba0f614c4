//! The report of one user study (the `study` binary) from its run
//! ([`crate::run::study::StudyRun`]): `results.json` (the `report/` row contract plus
//! a `modes` array per row), `report.md`, `index.html` and a figure, and optionally
//! the pencils of every case.

use super::format;
use super::plots::{complex_plane, root_locus, Marker, PlotStyle, Series};
use super::render::RenderError;
use super::study_modes::{prepare, ModalOutputs};
use crate::results::{CaseResult, ModeResult, Status};
use crate::run::study::StudyRun;
use faer::c64;
use minijinja::{Environment, UndefinedBehavior};
use serde::Serialize;
use std::path::{Path, PathBuf};

const MD: &str = include_str!("../../templates/study.md.j2");
const HTML: &str = include_str!("../../templates/study.html.j2");
const CSS: &str = include_str!("../../templates/style.css");

/// Errors writing a study's outputs.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error("json: {0}")]
    Json(#[from] serde_json::Error),
}

fn io<T>(r: std::io::Result<T>, p: &Path) -> Result<T, WriteError> {
    r.map_err(|source| WriteError::Io {
        path: p.display().to_string(),
        source,
    })
}

#[derive(Serialize)]
struct ModeRow {
    index: usize,
    name: String,
    frequency: String,
    per_rev: String,
    ground: String,
    damping: String,
    residual: String,
    /// The figure of the mode's shape (relative path), if drawn.
    shape: String,
}

/// The modes table of a case (modes within the limit) and its figures' paths.
#[derive(Serialize)]
struct ModesContext {
    rows: Vec<ModeRow>,
    /// Number of modes of the case (all rows, `modes.csv`).
    total: usize,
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
    /// The mode table (non-sweep studies, and the last point of each case of a
    /// sweep); `None` elsewhere.
    modes: Option<ModesContext>,
}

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
    /// Rotor-speed sweeps: per case, the Campbell figures and the compact table.
    campbell: Vec<CampbellContext>,
    /// The limit of the mode tables, in words.
    mode_limit: String,
}

#[derive(Serialize)]
struct CampbellContext {
    rotating: String,
    ground: String,
    table: super::campbell::Table,
}

fn c(v: &[f64; 2]) -> c64 {
    c64::new(v[0], v[1])
}

/// A mode's damping ratio as shown: the value in %, or 0 with the bound below which
/// it is not resolved; "—" for λ = 0.
fn damping_text(m: &ModeResult) -> String {
    match (m.damping_ratio, m.damping_bound) {
        (None, _) => "—".into(),
        (Some(z), _) if m.damping_resolved => format::real(100.0 * z, 3),
        (Some(_), Some(b)) => format!("0 (|ζ| < {} %)", format::real(100.0 * b, 1)),
        (Some(_), None) => "0".into(),
    }
}

/// The rows of a case's mode table; `shapes` maps a mode index to its figure.
fn mode_rows(r: &CaseResult, shapes: &[(usize, String)], zero: f64) -> Option<ModesContext> {
    let modes = r.modes.as_ref()?;
    let rows = modes
        .iter()
        .map(|m| ModeRow {
            index: m.index,
            name: m.name.clone(),
            frequency: if m.real {
                format!("real (λ = {})", format::real(m.lambda.0[0], 6))
            } else {
                format::real(m.frequency_hz, 5)
            },
            per_rev: m
                .per_rev
                .filter(|_| !m.real)
                .map(|x| format::real(x, 4))
                .unwrap_or_default(),
            ground: if m.real || (m.ground_frequency_hz - m.frequency_hz).abs() <= zero {
                String::new()
            } else {
                format::real(m.ground_frequency_hz, 5)
            },
            damping: damping_text(m),
            residual: format::real(m.residual, 2),
            shape: shapes
                .iter()
                .find(|(i, _)| *i == m.index)
                .map(|(_, p)| p.clone())
                .unwrap_or_default(),
        })
        .collect();
    Some(ModesContext {
        rows,
        total: r.mode_count.unwrap_or(modes.len()),
    })
}

fn case_context(k: usize, r: &CaseResult, zero: f64, modes: Option<ModesContext>) -> CaseContext {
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

/// The limit of the mode tables (`count`, `max_frequency_hz`), in words.
fn limit_text(count: Option<usize>, max_frequency_hz: Option<f64>) -> String {
    match (count, max_frequency_hz) {
        (Some(c), Some(f)) => format!("the first {c} modes up to {f} Hz"),
        (Some(c), None) => format!("the first {c} modes"),
        (None, Some(f)) => format!("every mode up to {f} Hz"),
        (None, None) => "the first modes".into(),
    }
}

/// `(report.md, index.html)` of a study run; `figure` is the figure's relative path,
/// `modal` its prepared modal outputs ([`super::study_modes::prepare`]).
pub fn render(
    run: &StudyRun,
    figure: &str,
    modal: &ModalOutputs,
) -> Result<(String, String), RenderError> {
    let zero = 1e-12;
    let cases: Vec<CaseContext> = run
        .runs
        .iter()
        .enumerate()
        .map(|(k, (_, r))| {
            let modes = modal.rows.get(k).and_then(|m| m.as_ref()).and_then(|m| {
                let shapes: Vec<(usize, String)> =
                    m.figures.iter().map(|f| (f.0, f.1.clone())).collect();
                let mut with = r.result.clone();
                with.modes = Some(m.modes.clone());
                mode_rows(&with, &shapes, zero)
            });
            case_context(k, &r.result, zero, modes)
        })
        .collect();
    let compared = cases.iter().filter(|c| !c.status.is_empty()).count();
    let deviations = cases.iter().filter(|c| c.status_class == "bad").count();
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
        campbell: modal
            .campbell
            .iter()
            .map(|c| CampbellContext {
                rotating: c.rotating.0.clone(),
                ground: c.ground.0.clone(),
                table: c.table.clone(),
            })
            .collect(),
        mode_limit: limit_text(run.mode_limit.count, run.mode_limit.max_frequency_hz),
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

/// A file-name-safe short form of a label.
fn slug(s: &str) -> String {
    let mut out = String::new();
    for ch in s.chars() {
        if ch.is_ascii_alphanumeric() {
            out.push(ch.to_ascii_lowercase());
        } else if !out.ends_with('-') && !out.is_empty() {
            out.push('-');
        }
        if out.len() >= 40 {
            break;
        }
    }
    out.trim_end_matches('-').to_string()
}

/// Writes `results.json`, `report.md`, `index.html`, `figures/free_rotation.svg`, the
/// modal outputs (`modes.csv`, mode-shape figures; for rotor-speed sweeps the Campbell
/// figures, `campbell.csv` and `.cmb` files; [`super::study_modes`]) into `out`, and
/// the pencils into `matrices` (if given). Returns the written paths.
pub fn write(
    run: &StudyRun,
    out: &Path,
    matrices: Option<&Path>,
) -> Result<Vec<PathBuf>, WriteError> {
    let mut written = vec![];
    io(std::fs::create_dir_all(out.join("figures")), out)?;
    let mut put = |p: PathBuf, text: String| -> Result<(), WriteError> {
        io(std::fs::write(&p, text), &p)?;
        written.push(p);
        Ok(())
    };
    let modal = prepare(run)?;
    // the rows with a mode table carry their modes' shapes
    let cases: Vec<CaseResult> = run
        .runs
        .iter()
        .zip(&modal.rows)
        .map(|((_, r), m)| {
            let mut c = r.result.clone();
            if let Some(m) = m {
                c.modes = Some(m.modes.clone());
            }
            c
        })
        .collect();
    let mut json = serde_json::json!({ "cases": cases });
    if run.spec.sweep.is_some() {
        let curves: Vec<_> = run.curves.iter().map(|c| c.with_case()).collect();
        json["sweeps"] = serde_json::to_value(curves)?;
    }
    if !run.campbell.is_empty() {
        json["campbell"] = serde_json::to_value(&run.campbell)?;
    }
    put(
        out.join("results.json"),
        serde_json::to_string_pretty(&json)? + "\n",
    )?;
    let fig = "figures/free_rotation.svg";
    put(out.join(fig), figure(run)?)?;
    for m in modal.rows.iter().flatten() {
        for (_, path, svg) in &m.figures {
            put(out.join(path), svg.clone())?;
        }
    }
    for c in &modal.campbell {
        for (path, svg) in [&c.rotating, &c.ground] {
            put(out.join(path), svg.clone())?;
        }
        for (name, text) in &c.files {
            put(out.join(name), text.clone())?;
        }
    }
    if let Some(t) = &modal.modes_csv {
        put(out.join("modes.csv"), t.clone())?;
    }
    let (md, html) = render(run, fig, &modal)?;
    put(out.join("report.md"), md)?;
    put(out.join("index.html"), html)?;
    if let Some(dir) = matrices {
        io(std::fs::create_dir_all(dir), dir)?;
        for (k, (case, r)) in run.runs.iter().enumerate() {
            let Some(p) = &r.pencil else { continue };
            let mut stem = format!("row{k:03}_case{case}_{}", slug(&r.result.subcase));
            if let Some(s) = &r.result.sweep {
                stem.push_str(&format!("_{}-{}", s.parameter, s.value));
            }
            put(dir.join(format!("{stem}_A.mtx")), p.a.clone())?;
            put(dir.join(format!("{stem}_E.mtx")), p.e.clone())?;
            put(
                dir.join(format!("{stem}_map.json")),
                serde_json::to_string_pretty(&p.map)? + "\n",
            )?;
        }
    }
    Ok(written)
}
