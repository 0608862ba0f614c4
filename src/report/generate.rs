//! Report generation: runs every paper study in `studies/` ([`crate::run::paper`],
//! [`crate::run::open_question`]) and writes `{index.html, report.md, results.json,
//! figures/}` (pure functions of the code and the study files) plus `timing.json`
//! (run-dependent).

use super::context::build;
use super::render::{table_figure, RenderError};
use super::timing::{cpu_since, load_average, Clock, Phase, RunTiming, TimingFile};
use crate::analysis::{AnalysisOptions, QzMemo};
use crate::results::CaseResult;
use crate::run::paper::{
    paper_studies, run_paper_studies_with, run_paper_sweeps, CacheStats, OperatingPointCache,
    PaperRunError,
};
use crate::run::time_domain::suite::SuiteSettings;
use crate::run::RunError;
use crate::study::description::StudySpec;
use std::path::Path;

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

/// Regenerates the whole report into `out` (with `timing.json` of this run);
/// returns the summary.
pub fn generate(root: &Path, out: &Path) -> Result<Summary, GenerateError> {
    let (summary, timing) = generate_timed(root, out)?;
    write_timing(root, out, vec![timing])?;
    Ok(summary)
}

/// The commit of the checkout at `root`, if it is a git checkout.
fn git_commit(root: &Path) -> Option<String> {
    std::process::Command::new("git")
        .args(["rev-parse", "HEAD"])
        .current_dir(root)
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
}

/// Writes `out/timing.json` for `runs` of [`generate_timed`].
pub fn write_timing(root: &Path, out: &Path, runs: Vec<RunTiming>) -> Result<(), GenerateError> {
    let file = TimingFile::new(git_commit(root), runs);
    let p = out.join("timing.json");
    io(
        std::fs::write(&p, serde_json::to_string_pretty(&file)? + "\n"),
        &p,
    )
}

/// The report's analyses, each phase's result with its timing.
struct Phases {
    studies: Result<(Vec<super::context::StudyOutcome>, Vec<f64>), PaperRunError>,
    sweeps: Result<Vec<super::context::SweepOutcome>, PaperRunError>,
    open: Result<(OpenRows, Vec<crate::results::TorquePole>), GenerateError>,
    td: Result<super::time_domain::Section, super::time_domain::SectionError>,
    phases: Vec<Phase>,
    cache: CacheStats,
}

/// The consistent reruns and the paper-formulation rows of the open question.
type OpenRows = (Vec<CaseResult>, Vec<CaseResult>);

/// The open question: the consistent reruns of the paper's tables and the Q(Ω)
/// poles.
fn open_question(
    root: &Path,
    opts: &AnalysisOptions,
    cache: &OperatingPointCache,
    qz: &QzMemo,
) -> Result<(OpenRows, Vec<crate::results::TorquePole>), GenerateError> {
    let studies: Vec<(String, StudySpec)> = paper_studies(root)?;
    let rows = crate::run::open_question::consistent_rows_with(&studies, opts, cache, Some(qz))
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
    Ok((rows, poles))
}

/// Runs the four phases concurrently (each in parallel inside; every result is
/// independent of the schedule and the thread count). The tables, the open question
/// and the time-domain checks share one operating-point cache (bitwise the same
/// points, see [`OperatingPointCache`]).
fn run_phases(root: &Path, clock: &Clock) -> Phases {
    // The free rotation mode of every paper case from Krylov–Schur (shift-invert,
    // sparse), cross-checked by QZ on the reduced pencil; the models too small for
    // Krylov–Schur (Table 1) fall back to the dense solver.
    let opts = AnalysisOptions {
        qz_max_size: 400,
        solver: crate::eigen::sparse::Solver::KrylovSchur,
        ..AnalysisOptions::default()
    };
    let sweep_opts = AnalysisOptions {
        solver: crate::eigen::sparse::Solver::KrylovSchur,
        ..AnalysisOptions::default()
    };
    let cache = OperatingPointCache::new();
    // a pencil cross-checked once (a table row, a consistent rerun) is not again
    let qz = QzMemo::new();
    let (((studies, p1), (sweeps, p2)), ((open, p3), (td, p4))) = rayon::join(
        || {
            rayon::join(
                || {
                    clock.phase("paper tables", || {
                        run_paper_studies_with(root, &opts, &cache, Some(&qz))
                    })
                },
                || clock.phase("sweeps", || run_paper_sweeps(root, &sweep_opts)),
            )
        },
        || {
            rayon::join(
                || clock.phase("open question", || open_question(root, &opts, &cache, &qz)),
                || {
                    clock.phase("time-domain checks", || {
                        super::time_domain::section_with(&SuiteSettings::report(), &cache)
                    })
                },
            )
        },
    );
    let stats = cache.stats();
    Phases {
        studies,
        sweeps,
        open,
        td,
        phases: vec![p1, p2, p3, p4],
        cache: stats,
    }
}

/// [`generate`] without writing `timing.json`: the summary and this run's timing.
pub fn generate_timed(root: &Path, out: &Path) -> Result<(Summary, RunTiming), GenerateError> {
    let clock = Clock::start();
    let cpu0 = crate::run::paper::process_cpu_seconds().unwrap_or((0.0, 0.0));
    let Phases {
        studies,
        sweeps,
        open,
        td,
        phases,
        cache,
    } = run_phases(root, &clock);
    let (outcomes, case_times) = studies?;
    let sweeps = sweeps?;
    let ((consistent, paper_all_terms), poles) = open?;
    let td = td?;
    let analyses_s = clock.now();
    let analyses_cpu = cpu_since(cpu0);
    io(std::fs::create_dir_all(out.join("figures")), out)?;
    let digest = source_digest(root, &["src", "studies", "templates"])?;
    let mut ctx = build(&outcomes, &sweeps, digest);
    ctx.open = Some(super::context::open_question(
        &outcomes,
        &consistent,
        &paper_all_terms,
        &poles,
    ));
    let bench = super::benchmarks::load(root)?;
    ctx.performance = Some(super::benchmarks::context(bench.as_ref()));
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
    let total_s = clock.now();
    let (cpu_user_s, cpu_sys_s) = cpu_since(cpu0);
    let timing = RunTiming {
        total_s,
        cpu_user_s,
        cpu_sys_s,
        cpu_s: cpu_user_s + cpu_sys_s,
        analyses_s,
        analyses_cpu_s: analyses_cpu.0 + analyses_cpu.1,
        cpu_over_wall: (cpu_user_s + cpu_sys_s) / total_s.max(1e-9),
        phases,
        time_domain_checks_s: td.times.iter().map(|t| (t.0.clone(), t.1)).collect(),
        time_domain_checks_cpu_s: td.times.iter().map(|t| (t.0.clone(), t.2)).collect(),
        cases: case_times.len(),
        case_s_max: case_times.iter().copied().fold(0.0, f64::max),
        slowest_cases: slowest,
        operating_point_hits: cache.hits,
        operating_point_solves: cache.solves,
        threads: rayon::current_num_threads(),
        load_average: load_average(),
    };
    Ok((ctx.summary, timing))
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
