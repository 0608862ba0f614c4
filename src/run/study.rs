//! One study file run (the `study` binary): every case at every sweep value, in
//! parallel, results in case-major then sweep order.
//!
//! A row that fails does not stop the others: the run keeps the rows that worked
//! and records the failed ones ([`FailedRow`]); [`StudyRun::complete`] turns any
//! failure into an error for callers that need every row (the paper report). Rows
//! are independent: each runs on one worker thread from start to end (see
//! [`super::pool`]), and an optional [`RowSink`] takes each row as soon as it is
//! done (the `study` binary writes its pencil to disk and drops it), so the memory
//! of a study is that of the rows in flight plus the kept results.

use super::campbell::campbells;
use super::progress::Progress;
use super::sweep::curves;
use super::{run_point_cached, CaseRun, PointOutputs, RunError};
use crate::analysis::AnalysisOptions;
use crate::host::{read_text_capped, ReadError};
use crate::math::Short;
use crate::operating_point::OperatingPointCache;
use crate::results::campbell::Campbell;
use crate::results::{FailedRow, SweepPoint, SweepResult};
use crate::study::description::{StudyError, StudySpec};
use rayon::prelude::*;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

/// Largest study file read [bytes] (a study file is a few kB; 300 cases are 8 kB).
pub const MAX_STUDY_FILE_BYTES: u64 = 1 << 20;

/// Errors of a study run.
#[derive(Debug, thiserror::Error)]
pub enum StudyRunError {
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error(transparent)]
    Read(#[from] ReadError),
    #[error("{}", match source.as_ref() {
        StudyError::Parse { .. } => source.to_string(),
        other => format!("{file}: {other}"),
    })]
    Study {
        file: String,
        source: Box<StudyError>,
    },
    #[error("{file}: {}", case_message(*case, subcase, at, *field, source))]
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
    /// Every row failed: nothing to write.
    #[error("{file}: every row failed:\n{}", failed.iter().map(|f| format!("  {}", f.error)).collect::<Vec<_>>().join("\n"))]
    AllFailed {
        file: String,
        failed: Vec<FailedRow>,
    },
    /// The row sink (e.g. writing a row's pencil) failed: the run stops.
    #[error("{0}")]
    Sink(String),
}

/// The message of a failed case, without the file: `case[3] ("label") at sweep
/// speed = 3: FIELD: cause`.
fn case_message(
    case: usize,
    subcase: &str,
    at: &str,
    field: Option<&'static str>,
    source: &RunError,
) -> String {
    let text = source.to_string();
    // a stage label that the message's own field path repeats is dropped
    // (`model: model.joints[0]: …` → `model.joints[0]: …`)
    let text = match text.split_once(": ") {
        Some((stage, rest)) if rest.starts_with(&format!("{stage}.")) => rest.to_string(),
        _ => text,
    };
    // the field is a prefix unless the message already starts with it; a bare
    // `model` names no field the user wrote (the message says the cause)
    let prefix = match field {
        Some(f) if f != "model" && !text.starts_with(f) => format!("{f}: "),
        _ => String::new(),
    };
    format!("case[{case}] (\"{subcase}\"){at}: {prefix}{text}")
}

/// A study and the runs of its cases (case-major, then sweep order).
#[derive(Clone, Debug)]
pub struct StudyRun {
    pub file: String,
    pub spec: StudySpec,
    /// `(case index, run)` of every row that worked, in row order.
    pub runs: Vec<(usize, CaseRun)>,
    /// The position of each entry of `runs` in the study's row order.
    pub row_numbers: Vec<usize>,
    /// The rows (and sweep curves) that failed, in row order, curves last.
    pub failed: Vec<FailedRow>,
    /// With a `[sweep]`: one curve per case whose rows all worked (case order).
    pub curves: Vec<SweepResult>,
    /// Number of rows of the study (worked + failed).
    pub total_rows: usize,
    /// With a sweep over the rotor speed and modes: one Campbell diagram per case
    /// with rows that worked.
    pub campbell: Vec<Campbell>,
    /// The modes shown (mode tables, Campbell lines).
    pub mode_limit: crate::modal::ModeLimit,
}

/// One row of a [`StudyRun`], in row order.
#[derive(Clone, Copy, Debug)]
pub enum RowRef<'a> {
    Done { case: usize, run: &'a CaseRun },
    Failed(&'a FailedRow),
}

impl StudyRun {
    /// Rows whose comparison with reference values is a deviation.
    pub fn deviations(&self) -> usize {
        self.runs
            .iter()
            .filter(|(_, r)| {
                r.result
                    .comparison
                    .as_ref()
                    .is_some_and(|c| c.row_status == crate::results::Status::Deviation)
            })
            .count()
    }
    /// Every row in row order, the failed ones included.
    pub fn rows(&self) -> Vec<(usize, RowRef<'_>)> {
        let mut out: Vec<(usize, RowRef<'_>)> = self
            .runs
            .iter()
            .zip(&self.row_numbers)
            .map(|((case, run), &k)| (k, RowRef::Done { case: *case, run }))
            .chain(
                self.failed
                    .iter()
                    .filter_map(|f| f.row.map(|k| (k, RowRef::Failed(f)))),
            )
            .collect();
        out.sort_by_key(|(k, _)| *k);
        out
    }

    /// The run if every row and curve worked, else the first failure as an error.
    pub fn complete(self) -> Result<StudyRun, StudyRunError> {
        match self.failed.first() {
            None => Ok(self),
            Some(f) => Err(StudyRunError::Sink(format!("{}: {}", self.file, f.error))),
        }
    }
}

/// Parses a study file's text (`file` names it in messages).
pub fn parse(text: &str, file: &str) -> Result<StudySpec, StudyRunError> {
    StudySpec::parse(text, file).map_err(|source| StudyRunError::Study {
        file: file.into(),
        source: Box::new(source),
    })
}

/// Takes each row as soon as it is done: `(row number, case index, run)`; it may
/// take the row's pencil (`run.pencil.take()`) to write it and free its memory. An
/// error stops the study ([`StudyRunError::Sink`]).
pub type RowSink<'a> = &'a (dyn Fn(usize, usize, &mut CaseRun) -> Result<(), String> + Sync);

/// Runs every case of a parsed study at every sweep value (in parallel), then the
/// curves of a sweep study ([`super::sweep::curves`]). Failed rows are recorded,
/// not fatal; see [`run_with`].
pub fn run(
    spec: StudySpec,
    file: &str,
    opts: &AnalysisOptions,
    outputs: PointOutputs,
) -> Result<StudyRun, StudyRunError> {
    run_with(spec, file, opts, outputs, None)
}

/// The sweep point of case `c`'s row at `p`, and its text for messages.
fn sweep_at(spec: &StudySpec, p: Option<f64>) -> (Option<SweepPoint>, String) {
    match (p, &spec.sweep) {
        (Some(v), Some(s)) => (
            Some(SweepPoint {
                parameter: s.parameter.label().into(),
                value: v,
            }),
            format!(" at sweep {} = {}", s.parameter.label(), Short(v)),
        ),
        _ => (None, String::new()),
    }
}

/// A row's outcome: its run or its failure, or a sink error (empty: stopped early).
type Outcome = Result<Result<CaseRun, FailedRow>, String>;

/// The rows' outcomes (sorted by row number `k`, `jobs[k]` = (case, point)) split into
/// the runs with their case and row number and the failed rows; a sink error wins.
#[allow(clippy::type_complexity)]
fn split_outcomes(
    outcomes: Vec<(usize, Outcome)>,
    jobs: &[(usize, Option<f64>)],
) -> Result<(Vec<(usize, CaseRun)>, Vec<usize>, Vec<FailedRow>), StudyRunError> {
    let mut runs = vec![];
    let mut row_numbers = vec![];
    let mut failed = vec![];
    let mut sink_error = None;
    for ((k, o), &(c, _)) in outcomes.into_iter().zip(jobs) {
        match o {
            Ok(Ok(r)) => {
                runs.push((c, r));
                row_numbers.push(k);
            }
            Ok(Err(f)) => failed.push(f),
            Err(e) if !e.is_empty() => sink_error = sink_error.or(Some(e)),
            Err(_) => {}
        }
    }
    match sink_error {
        Some(e) => Err(StudyRunError::Sink(e)),
        None => Ok((runs, row_numbers, failed)),
    }
}

/// [`run`] with a [`RowSink`]. Errors: only a failing sink and a study in which
/// every row failed ([`StudyRunError::AllFailed`]); other failures are in
/// [`StudyRun::failed`].
pub fn run_with(
    spec: StudySpec,
    file: &str,
    opts: &AnalysisOptions,
    outputs: PointOutputs,
    sink: Option<RowSink>,
) -> Result<StudyRun, StudyRunError> {
    // the study's `[modes]` (a case's `modes` for its own rows)
    let outputs = PointOutputs {
        mode_limit: spec.modes.map_or(outputs.mode_limit, |m| m.limit()),
        ..outputs
    };
    let case_outputs = |c: usize| PointOutputs {
        mode_limit: spec.cases[c]
            .modes
            .map_or(outputs.mode_limit, |m| m.limit()),
        ..outputs
    };
    let points = spec.points();
    let jobs: Vec<(usize, Option<f64>)> = (0..spec.cases.len())
        .flat_map(|c| points.iter().map(move |p| (c, *p)))
        .collect();
    let stop = AtomicBool::new(false);
    // cases that differ only in their linearization share each point's Newton solve:
    // the rows run point-major (the cases of one sweep value one after another), so
    // the cache, which keeps only recent points, answers them
    let cache = OperatingPointCache::new();
    let n_points = points.len();
    let order: Vec<usize> = (0..n_points)
        .flat_map(|p| (0..spec.cases.len()).map(move |c| c * n_points + p))
        .collect();
    let progress = Progress::new(file, "points", jobs.len(), outputs.quiet);
    let row = |k: usize| -> Outcome {
        let (c, p) = jobs[k];
        if stop.load(Ordering::Relaxed) {
            return Err(String::new());
        }
        let r = run_point_cached(&spec, c, p, opts, case_outputs(c), Some(&cache));
        progress.tick();
        match r {
            Ok(mut run) => {
                if let Some(s) = sink {
                    if let Err(e) = s(k, c, &mut run) {
                        stop.store(true, Ordering::Relaxed);
                        return Err(e);
                    }
                }
                Ok(Ok(run))
            }
            Err(source) => {
                let (sweep, at) = sweep_at(&spec, p);
                let subcase = spec.cases[c].subcase.clone();
                let field = source.field();
                Ok(Err(FailedRow {
                    row: Some(k),
                    case: c,
                    error: case_message(c, &subcase, &at, field, &source),
                    subcase,
                    sweep,
                    field,
                }))
            }
        }
    };
    let mut outcomes: Vec<(usize, Outcome)> = order.par_iter().map(|&k| (k, row(k))).collect();
    progress.finish();
    outcomes.sort_by_key(|(k, _)| *k);
    let (runs, row_numbers, mut failed) = split_outcomes(outcomes, &jobs)?;
    if runs.is_empty() {
        return Err(StudyRunError::AllFailed {
            file: file.into(),
            failed,
        });
    }
    let mut kept_curves = vec![];
    for (c, curve) in curves(&spec, &runs, opts).into_iter().enumerate() {
        let Some(curve) = curve else { continue };
        match curve {
            Ok(cv) => kept_curves.push(cv),
            Err(source) => {
                let subcase = spec.cases[c].subcase.clone();
                let field = source.field();
                failed.push(FailedRow {
                    row: None,
                    case: c,
                    error: case_message(c, &subcase, " along the sweep", field, &source),
                    subcase,
                    sweep: None,
                    field,
                });
            }
        }
    }
    let campbell = campbells(&spec, &runs, opts, outputs);
    let refined: usize = campbell.iter().map(|c| c.refinements).sum();
    if refined > 0 && !outputs.quiet {
        eprintln!(
            "{file}: mode tracking analysed {refined} midpoint(s) to resolve uncertain steps"
        );
    }
    Ok(StudyRun {
        file: file.into(),
        total_rows: jobs.len(),
        spec,
        runs,
        row_numbers,
        failed,
        curves: kept_curves,
        campbell,
        mode_limit: outputs.mode_limit,
    })
}

/// Reads a study file: a regular file of at most [`MAX_STUDY_FILE_BYTES`].
pub fn read_study_file(path: &Path) -> Result<String, StudyRunError> {
    Ok(read_text_capped(path, MAX_STUDY_FILE_BYTES)?)
}

/// Reads, parses and runs a study file.
pub fn run_file(
    path: &Path,
    opts: &AnalysisOptions,
    outputs: PointOutputs,
) -> Result<StudyRun, StudyRunError> {
    let text = read_study_file(path)?;
    let file = path.display().to_string();
    let spec = parse(&text, &file)?;
    run(spec, &file, opts, outputs)
}
