//! One study file run (the `study` binary): every case at every sweep value, in
//! parallel, results in case-major then sweep order.

use super::campbell::campbells;
use super::progress::Progress;
use super::sweep::curves;
use super::{run_point, CaseRun, PointOutputs, RunError};
use crate::analysis::AnalysisOptions;
use crate::results::campbell::Campbell;
use crate::results::SweepResult;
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
    /// With a `[sweep]`: one curve per case (case order); else empty.
    pub curves: Vec<SweepResult>,
    /// With a sweep over the rotor speed and modes: one Campbell diagram per case.
    pub campbell: Vec<Campbell>,
    /// The modes shown (mode tables, Campbell lines).
    pub mode_limit: crate::modal::ModeLimit,
}

/// Parses a study file's text (`file` names it in messages).
pub fn parse(text: &str, file: &str) -> Result<StudySpec, StudyRunError> {
    StudySpec::parse(text, file).map_err(|source| StudyRunError::Study {
        file: file.into(),
        source: Box::new(source),
    })
}

/// Runs every case of a parsed study at every sweep value (in parallel), then the
/// curves of a sweep study ([`super::sweep::curves`]).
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
    let case_error = |c: usize, at: String, source: RunError| StudyRunError::Case {
        file: file.into(),
        case: c,
        subcase: spec.cases[c].subcase.clone(),
        at,
        field: source.field(),
        source: Box::new(source),
    };
    let progress = Progress::new(file, "points", jobs.len(), outputs.quiet);
    let results: Vec<Result<(usize, CaseRun), StudyRunError>> = jobs
        .par_iter()
        .map(|&(c, p)| {
            let r = run_point(&spec, c, p, opts, outputs).map(|r| (c, r));
            progress.tick();
            r.map_err(|source| {
                let at = match (p, &spec.sweep) {
                    (Some(v), Some(s)) => format!(" at sweep {} = {v}", s.parameter.label()),
                    _ => String::new(),
                };
                case_error(c, at, source)
            })
        })
        .collect();
    progress.finish();
    let runs = results.into_iter().collect::<Result<Vec<_>, _>>()?;
    let curves = curves(&spec, &runs, opts)
        .map_err(|(c, source)| case_error(c, " along the sweep".into(), source))?;
    let campbell = campbells(&spec, &runs, opts, outputs);
    let refined: usize = campbell.iter().map(|c| c.refinements).sum();
    if refined > 0 && !outputs.quiet {
        eprintln!(
            "{file}: mode tracking analysed {refined} midpoint(s) to resolve uncertain steps"
        );
    }
    Ok(StudyRun {
        file: file.into(),
        spec,
        runs,
        curves,
        campbell,
        mode_limit: outputs.mode_limit,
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
