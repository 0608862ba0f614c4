//! The report of one user study (the `study` binary) from its run
//! ([`crate::run::study::StudyRun`]): `results.json` (the `report/` row format plus
//! a `modes` array per row), `report.md` and `index.html` (one document,
//! [`super::study_page`]), the figures, and optionally the pencils of every case.

use super::document::{to_html, to_markdown, Figure};
use super::format;
use super::plots::{complex_plane, root_locus, Marker, PlotStyle, Series};
use super::render::RenderError;
use super::study_modes::{prepare, ModalOutputs};
use crate::results::output_set::{OutputDir, OutputError, OutputSet};
use crate::run::study::StudyRun;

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
pub(super) fn curve_lines(run: &StudyRun) -> Vec<String> {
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

/// `(report.md, index.html)` of a study run; `figure` is the free-rotation figure's
/// relative path, `modal` its prepared modal outputs ([`super::study_modes::prepare`]).
pub fn render(
    run: &StudyRun,
    figure: &str,
    modal: &ModalOutputs,
) -> Result<(String, String), RenderError> {
    let fig = Figure {
        file: figure.into(),
        svg: self::figure(run)?,
        alt: "free rotation eigenvalues".into(),
        caption: format!(
            "Free-rotation eigenvalues of every row{}; reference values as crosses.",
            if run.spec.sweep.is_some() {
                ", coloured by the swept parameter"
            } else {
                ""
            }
        ),
        kind: "study",
    };
    let doc = super::study_page::document(run, fig, modal);
    Ok((to_markdown(&doc), to_html(&doc)?))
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
    let modal = prepare(run)?;
    // the rows with a mode table carry their modes' shapes
    let mut cases = run.runs.iter().zip(&modal.rows).map(|((_, r), m)| match m {
        Some(m) => {
            let mut c = r.result.clone();
            c.modes = Some(m.modes.clone());
            serde_json::to_value(&c)
        }
        None => serde_json::to_value(&r.result),
    });
    let mut campbell = run.campbell.iter().map(serde_json::to_value);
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
    if !run.campbell.is_empty() {
        arrays.push(("campbell", &mut campbell));
    }
    let mut f = set.create(out, "results.json")?;
    write_json_arrays(&mut f, &mut arrays)?;
    f.finish()?;
    let fig = "figures/free_rotation.svg";
    set.write(out, fig, figure(run)?)?;
    for m in modal.rows.iter().flatten() {
        for (_, path, svg) in &m.figures {
            set.write(out, path, svg)?;
        }
    }
    for c in &modal.campbell {
        for (path, svg) in [&c.rotating, &c.ground] {
            set.write(out, path, svg)?;
        }
        for (name, text) in &c.files {
            set.write(out, name, text)?;
        }
    }
    if let Some(t) = &modal.modes_csv {
        set.write(out, "modes.csv", t)?;
    }
    let (md, html) = render(run, fig, &modal)?;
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
