//! Report generation: runs every paper study in `studies/` ([`crate::run::paper`],
//! [`crate::run::open_question`]) and writes `{index.html, report.md, results.json,
//! figures/}` (pure functions of the code and the study files) plus `timing.json`
//! (run-dependent).

use super::context::build;
use super::render::{table_figure, RenderError};
use crate::analysis::AnalysisOptions;
use crate::run::paper::{run_paper_studies, run_paper_sweeps, PaperRunError};
use crate::run::RunError;
use crate::study::description::StudySpec;
use std::path::Path;
use std::time::Instant;

/// Errors of report generation.
#[derive(Debug, thiserror::Error)]
pub enum GenerateError {
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error(transparent)]
    Run(#[from] PaperRunError),
    #[error("{file} case {case}: {source}")]
    Analysis {
        file: String,
        case: usize,
        source: RunError,
    },
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error("page: {0}")]
    Html(#[from] super::document::HtmlError),
    #[error("json: {0}")]
    Json(#[from] serde_json::Error),
    #[error("time-domain checks: {0}")]
    TimeDomain(#[from] super::time_domain::SectionError),
    #[error(transparent)]
    Benchmarks(#[from] super::benchmarks::BenchmarkError),
}

fn io<T>(r: std::io::Result<T>, p: &Path) -> Result<T, GenerateError> {
    r.map_err(|source| GenerateError::Io {
        path: p.display().to_string(),
        source,
    })
}

/// FNV-1a digest of the files under `dirs` (paths and contents, sorted).
pub fn source_digest(root: &Path, dirs: &[&str]) -> Result<String, GenerateError> {
    let mut files = vec![];
    for d in dirs {
        let mut stack = vec![root.join(d)];
        while let Some(p) = stack.pop() {
            if p.is_dir() {
                for e in io(std::fs::read_dir(&p), &p)? {
                    stack.push(io(e, &p)?.path());
                }
            } else if p.exists() {
                files.push(p);
            }
        }
    }
    files.sort();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for f in files {
        let rel = f
            .strip_prefix(root)
            .unwrap_or(&f)
            .to_string_lossy()
            .replace('\\', "/");
        for b in rel.bytes().chain(io(std::fs::read(&f), &f)?) {
            h ^= b as u64;
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    Ok(format!("{h:016x}"))
}

/// Counts of the comparison with the paper.
pub type Summary = super::context::Summary;

/// Regenerates the whole report into `out`; returns the summary.
pub fn generate(root: &Path, out: &Path) -> Result<Summary, GenerateError> {
    let t0 = Instant::now();
    // The free rotation mode of every paper case from Krylov–Schur (shift-invert,
    // sparse), cross-checked by QZ on the reduced pencil; the models too small for
    // Krylov–Schur (Table 1) fall back to the dense solver.
    let opts = AnalysisOptions {
        qz_max_size: 400,
        solver: crate::eigen::sparse::Solver::KrylovSchur,
        ..AnalysisOptions::default()
    };
    let (outcomes, case_times) = run_paper_studies(root, &opts)?;
    let t_studies = t0.elapsed().as_secs_f64();
    let sweeps = run_paper_sweeps(
        root,
        &AnalysisOptions {
            solver: crate::eigen::sparse::Solver::KrylovSchur,
            ..AnalysisOptions::default()
        },
    )?;
    let t_sweeps = t0.elapsed().as_secs_f64() - t_studies;
    io(std::fs::create_dir_all(out.join("figures")), out)?;
    let digest = source_digest(root, &["src", "studies", "templates"])?;
    let t_open = Instant::now();
    // the specs already parsed for the tables (no second read of the study files)
    let studies: Vec<(String, StudySpec)> = outcomes
        .iter()
        .map(|o| (o.file.clone(), o.spec.clone()))
        .collect();
    let (consistent, paper_all_terms) = crate::run::open_question::consistent_rows(&studies, &opts)
        .map_err(|source| GenerateError::Analysis {
            file: "consistent reruns".into(),
            case: 0,
            source,
        })?;
    let poles =
        crate::run::open_question::torque_poles().map_err(|source| GenerateError::Analysis {
            file: "Q(Ω) poles".into(),
            case: 0,
            source,
        })?;
    let t_open = t_open.elapsed().as_secs_f64();
    let mut ctx = build(&outcomes, &sweeps, digest);
    ctx.open = Some(super::context::open_question(
        &outcomes,
        &consistent,
        &paper_all_terms,
        &poles,
    ));
    let bench = super::benchmarks::load(root)?;
    ctx.performance = Some(super::benchmarks::context(bench.as_ref()));
    let td = super::time_domain::section(&crate::run::time_domain::suite::SuiteSettings::report())?;
    ctx.time_domain = Some(td.context);
    let mut figures = paper_figures(&outcomes, &sweeps)?;
    for (name, svg) in td
        .figures
        .into_iter()
        .chain(super::benchmarks::figures(bench.as_ref())?)
    {
        figures.insert(name, svg);
    }
    let doc = super::paper::document(&super::paper::PaperReport {
        ctx: &ctx,
        outcomes: &outcomes,
        sweeps: &sweeps,
        poles: &poles,
        figures: &figures,
    });
    let write = |name: &str, text: String| {
        let p = out.join(name);
        io(std::fs::write(&p, text), &p)
    };
    write("report.md", super::document::to_markdown(&doc) + "\n")?;
    write("index.html", super::document::to_html(&doc)?)?;
    for (name, svg) in figures {
        write(&name, svg)?;
    }
    let cases: Vec<_> = outcomes.iter().flat_map(|o| o.results.iter()).collect();
    let sweep_rows: Vec<_> = sweeps.iter().flat_map(|s| s.results.iter()).collect();
    let cases: Vec<_> = cases.into_iter().chain(consistent.iter()).collect();
    let json = serde_json::json!({ "cases": cases, "sweeps": sweep_rows, "torque_poles": poles, "time_domain": td.checks });
    write("results.json", serde_json::to_string_pretty(&json)? + "\n")?;
    let commit = std::process::Command::new("git")
        .args(["rev-parse", "HEAD"])
        .current_dir(root)
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    let mut slowest: Vec<(String, f64)> = outcomes
        .iter()
        .flat_map(|o| {
            o.results
                .iter()
                .map(move |r| format!("{} {} ω={:.3}", o.file, r.subcase, r.omega[0]))
        })
        .zip(case_times.iter().copied())
        .collect();
    slowest.sort_by(|a, b| b.1.total_cmp(&a.1));
    slowest.truncate(5);
    let timing = serde_json::json!({
        "total_s": t0.elapsed().as_secs_f64(),
        "studies_s": t_studies,
        "sweeps_s": t_sweeps,
        "open_question_s": t_open,
        "time_domain_s": td.seconds,
        "time_domain_checks_s": td.times,
        "cases": case_times.len(),
        "case_s_max": case_times.iter().copied().fold(0.0, f64::max),
        "slowest_cases": slowest,
        "git_commit": commit,
        "threads": rayon::current_num_threads(),
    });
    write("timing.json", serde_json::to_string_pretty(&timing)? + "\n")?;
    Ok(ctx.summary)
}

/// The SVG of each table's complex-plane figure and of each sweep's root locus and
/// parts figure, by file name relative to the report directory.
fn paper_figures(
    outcomes: &[super::context::StudyOutcome],
    sweeps: &[super::context::SweepOutcome],
) -> Result<std::collections::BTreeMap<String, String>, GenerateError> {
    let mut figures = std::collections::BTreeMap::new();
    for o in outcomes {
        figures.insert(
            format!("figures/table{}.svg", o.spec.table.unwrap_or(0)),
            table_figure(o)?,
        );
    }
    for s in sweeps {
        let (locus, parts) = super::render::sweep_figures(&s.spec, &s.results)?;
        let figure = s.spec.figure.unwrap_or(0);
        figures.insert(format!("figures/figure{figure}_root_locus.svg"), locus);
        figures.insert(format!("figures/figure{figure}_parts.svg"), parts);
    }
    Ok(figures)
}
