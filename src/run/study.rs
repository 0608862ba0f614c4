//! One study file run (the `study` binary): every case at every sweep value, in
//! parallel, results in case-major then sweep order.

use super::{run_point, CaseRun, PointOutputs, RunError};
use crate::analysis::AnalysisOptions;
use crate::study::description::{StudyError, StudySpec};
use rayon::prelude::*;
use std::path::Path;

/// Errors of a study run.
#[derive(Debug, thiserror::Error)]
pub enum StudyRunError {
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("{}", match source.as_ref() {
        StudyError::Parse { .. } => source.to_string(),
        other => format!("{file}: {other}"),
    })]
    Study {
        file: String,
        source: Box<StudyError>,
    },
    #[error("{file}: case[{case}] (\"{subcase}\"){at}: {}{source}", field.map(|f| format!("{f}: ")).unwrap_or_default())]
    Case {
        file: String,
        case: usize,
        subcase: String,
        /// " at sweep speed = 3" or empty.
        at: String,
        /// The study field that controls the failure, if known.
        field: Option<&'static str>,
        source: Box<RunError>,
    },
}

fn io<T>(r: std::io::Result<T>, p: &Path) -> Result<T, StudyRunError> {
    r.map_err(|source| StudyRunError::Io {
        path: p.display().to_string(),
        source,
    })
}

/// A study and the runs of its cases (case-major, then sweep order).
#[derive(Clone, Debug)]
pub struct StudyRun {
    pub file: String,
    pub spec: StudySpec,
    /// `(case index, run)`.
    pub runs: Vec<(usize, CaseRun)>,
}

/// Parses a study file's text (`file` names it in messages).
pub fn parse(text: &str, file: &str) -> Result<StudySpec, StudyRunError> {
    StudySpec::parse(text, file).map_err(|source| StudyRunError::Study {
        file: file.into(),
        source: Box::new(source),
    })
}

/// Runs every case of a parsed study at every sweep value (in parallel).
pub fn run(
    spec: StudySpec,
    file: &str,
    opts: &AnalysisOptions,
    outputs: PointOutputs,
) -> Result<StudyRun, StudyRunError> {
    let points = spec.points();
    let jobs: Vec<(usize, Option<f64>)> = (0..spec.cases.len())
        .flat_map(|c| points.iter().map(move |p| (c, *p)))
        .collect();
    let results: Vec<Result<(usize, CaseRun), StudyRunError>> = jobs
        .par_iter()
        .map(|&(c, p)| {
            run_point(&spec, c, p, opts, outputs)
                .map(|r| (c, r))
                .map_err(|source| StudyRunError::Case {
                    file: file.into(),
                    case: c,
                    subcase: spec.cases[c].subcase.clone(),
                    at: match (p, &spec.sweep) {
                        (Some(v), Some(s)) => format!(" at sweep {} = {v}", s.parameter.label()),
                        _ => String::new(),
                    },
                    field: source.field(),
                    source: Box::new(source),
                })
        })
        .collect();
    let runs = results.into_iter().collect::<Result<Vec<_>, _>>()?;
    Ok(StudyRun {
        file: file.into(),
        spec,
        runs,
    })
}

/// Reads, parses and runs a study file.
pub fn run_file(
    path: &Path,
    opts: &AnalysisOptions,
    outputs: PointOutputs,
) -> Result<StudyRun, StudyRunError> {
    let text = io(std::fs::read_to_string(path), path)?;
    let file = path.display().to_string();
    let spec = parse(&text, &file)?;
    run(spec, &file, opts, outputs)
}
