//! The paper's study files (`studies/table*.toml`, `studies/figure*.toml`) run for
//! the report through the same functions as any study file: every case in parallel,
//! results in file/case order.

use super::study::{run, StudyRunError};
use super::{run_point_memo, PointOutputs, RunError};
use crate::analysis::{AnalysisOptions, QzMemo};
pub use crate::host::process_cpu_seconds;
pub use crate::operating_point::cache::CacheStats;
pub use crate::operating_point::OperatingPointCache;
use crate::results::{CaseResult, SweepResult};
use crate::study::description::{StudyError, StudySpec};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Errors of running the paper's studies.
#[derive(Debug, thiserror::Error)]
pub enum PaperRunError {
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error(transparent)]
    Study(#[from] StudyError),
    #[error(transparent)]
    StudyRun(#[from] StudyRunError),
    #[error("{file} case {case}: {source}")]
    Run {
        file: String,
        case: usize,
        source: RunError,
    },
}

fn io<T>(r: std::io::Result<T>, p: &Path) -> Result<T, PaperRunError> {
    r.map_err(|source| PaperRunError::Io {
        path: p.display().to_string(),
        source,
    })
}

/// A study and its results.
pub struct StudyOutcome {
    pub file: String,
    pub spec: StudySpec,
    pub results: Vec<CaseResult>,
}

/// A sweep study (Figs. 6–7) and its curves, one per case.
pub struct SweepOutcome {
    pub file: String,
    pub spec: StudySpec,
    pub results: Vec<SweepResult>,
}

/// The files `studies/{prefix}*.toml`, sorted, with their display names.
fn study_files(root: &Path, prefix: &str) -> Result<Vec<(String, PathBuf)>, PaperRunError> {
    let dir = root.join("studies");
    let mut files: Vec<PathBuf> = io(std::fs::read_dir(&dir), &dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.extension().is_some_and(|e| e == "toml")
                && p.file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with(prefix))
        })
        .collect();
    files.sort();
    Ok(files
        .into_iter()
        .map(|f| {
            (
                format!(
                    "studies/{}",
                    f.file_name().unwrap_or_default().to_string_lossy()
                ),
                f,
            )
        })
        .collect())
}

/// The paper studies (`studies/table*.toml`), parsed, in file order.
pub fn paper_studies(root: &Path) -> Result<Vec<(String, StudySpec)>, PaperRunError> {
    study_files(root, "table")?
        .into_iter()
        .map(|(name, f)| {
            let text = io(std::fs::read_to_string(&f), &f)?;
            Ok((name.clone(), StudySpec::parse(&text, &name)?))
        })
        .collect()
}

/// Runs all paper studies (cases in parallel, results in file/case order); also
/// returns the time of every case [s].
pub fn run_paper_studies(
    root: &Path,
    opts: &AnalysisOptions,
) -> Result<(Vec<StudyOutcome>, Vec<f64>), PaperRunError> {
    run_paper_studies_with(root, opts, &OperatingPointCache::new(), None)
}

/// [`run_paper_studies`] with the operating points from `cache` and, when given,
/// the QZ cross-checks from `qz` (shared with the other analyses of the report;
/// bitwise the same results).
pub fn run_paper_studies_with(
    root: &Path,
    opts: &AnalysisOptions,
    cache: &OperatingPointCache,
    qz: Option<&QzMemo>,
) -> Result<(Vec<StudyOutcome>, Vec<f64>), PaperRunError> {
    let specs = paper_studies(root)?;
    let jobs: Vec<(usize, usize)> = specs
        .iter()
        .enumerate()
        .flat_map(|(s, (_, sp))| (0..sp.cases.len()).map(move |c| (s, c)))
        .collect();
    // the cases of a table at one speed share its Newton solve
    let results: Vec<_> = jobs
        .par_iter()
        .map(|&(s, c)| {
            let t = Instant::now();
            let r = run_point_memo(
                &specs[s].1,
                c,
                None,
                opts,
                PointOutputs::default(),
                Some(cache),
                qz,
            )
            .map(|r| r.result)
            .map_err(|source| PaperRunError::Run {
                file: specs[s].0.clone(),
                case: c,
                source,
            });
            (r, t.elapsed().as_secs_f64())
        })
        .collect();
    let mut outcomes: Vec<StudyOutcome> = specs
        .iter()
        .map(|(f, s)| StudyOutcome {
            file: f.clone(),
            spec: s.clone(),
            results: vec![],
        })
        .collect();
    let mut times = vec![];
    for (&(s, _), (r, t)) in jobs.iter().zip(results) {
        outcomes[s].results.push(r?);
        times.push(t);
    }
    Ok((outcomes, times))
}

/// The paper's sweeps (`studies/figure*.toml`), run in file order, each as any study
/// file is ([`super::study::run`]); the report keeps their curves.
pub fn run_paper_sweeps(
    root: &Path,
    opts: &AnalysisOptions,
) -> Result<Vec<SweepOutcome>, PaperRunError> {
    study_files(root, "figure")?
        .into_iter()
        .map(|(name, f)| {
            let spec = StudySpec::parse(&io(std::fs::read_to_string(&f), &f)?, &name)?;
            let r = run(spec, &name, opts, PointOutputs::default())?.complete()?;
            Ok(SweepOutcome {
                file: name,
                spec: r.spec,
                results: r.curves,
            })
        })
        .collect()
}
