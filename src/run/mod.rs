//! Running studies: every case of a study file at every sweep value (in parallel,
//! results in a deterministic order), through [`crate::analysis`], into
//! [`crate::results`] rows. The only layer that runs analyses for the binaries and
//! the report; the report only lays out what this returns.
//!
//! - [`run_point`]: one case at one sweep value → one [`CaseRun`].
//! - [`study`]: a whole study file (the `study` binary, and every paper study file).
//! - [`sweep`]: the curves of a sweep study (crossing search, line fit).
//! - [`paper`]: the paper's study files and the open-question reruns (the `report`).
//! - [`time_domain`]: the linear predictions checked against the simulated nonlinear
//!   model ([`crate::integrate`]).

pub mod campbell;
pub mod open_question;
pub mod paper;
pub mod pool;
pub mod progress;
pub mod study;
pub mod sweep;
pub mod time_domain;

use crate::analysis::{free_hub_dofs, speed_mode, speed_pole, Analysis};
use crate::analysis::{AnalysisError, AnalysisOptions};
use crate::linearize::Formulation;
use crate::modal::{ModalSet, ModeLimit};
use crate::model::{Model, ModelError};
use crate::operating_point::OperatingPointCache;
use crate::results::export::PencilExport;
use crate::results::row::{case_result, RowSource};
use crate::results::{CaseResult, SpeedModeCheck};
use crate::study::build::{build_model, options_for_case, BuildError};
use crate::study::description::{include_of, StudyError, StudySpec};

/// Errors of running a case: the study (a field), the model, or the analysis.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("study: {0}")]
    Study(#[from] StudyError),
    #[error("model: {0}")]
    Model(#[from] ModelError),
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
    /// A numerical failure with inputs of extreme magnitude in the case's model.
    #[error("{source}; likely cause: {} (far outside physical magnitudes)", inputs.join(", "))]
    LikelyCause {
        source: Box<AnalysisError>,
        inputs: Vec<String>,
    },
}

impl From<BuildError> for RunError {
    fn from(e: BuildError) -> Self {
        match e {
            BuildError::Study(s) => RunError::Study(s),
            BuildError::Model(m) => RunError::Model(m),
        }
    }
}

impl RunError {
    /// The study field that most likely controls this failure, for messages.
    pub fn field(&self) -> Option<&'static str> {
        match self {
            RunError::Study(_) => None,
            RunError::Model(_) => Some("model"),
            RunError::Analysis(e) => e.field(),
            RunError::LikelyCause { source, .. } => source.field(),
        }
    }
}

/// What to produce besides the results row.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointOutputs {
    /// Per-mode table (one row per mode: name, frequencies, damping, participation)
    /// of the modes within `mode_limit`, and the [`ModalSet`] for tracking.
    pub modes: bool,
    /// The modes shown (and, widened, the modes tracked along a sweep).
    pub mode_limit: ModeLimit,
    /// No progress report on standard error.
    pub quiet: bool,
    /// The pencil (A, E) and its row map.
    pub pencil: bool,
    /// Rotors free about X, consistent formulation: the speed pole against its closed
    /// form from quasi-static snapshots ([`crate::analysis::speed_mode()`]).
    pub speed_mode: bool,
}

/// One analysed case (at one sweep value).
#[derive(Clone, Debug)]
pub struct CaseRun {
    pub result: CaseResult,
    pub pencil: Option<PencilExport>,
    /// With [`PointOutputs::modes`]: every mode, eigenvectors kept for the modes
    /// within the widened mode limit (tracking, shapes).
    pub modal: Option<ModalSet>,
}

/// The speed pole of `a` against its closed form, for a rotor free about X with the
/// consistent formulation (else a typed error naming the case). `model` is the case's
/// model; the closed form is taken on it with the torque law `a` was analysed with
/// (balancing torque included).
fn speed_mode_check(
    model: &Model,
    a: &Analysis,
    opts: &AnalysisOptions,
    index: usize,
) -> Result<SpeedModeCheck, RunError> {
    let x_only = free_hub_dofs(model) == vec![6 * model.hub + 3];
    if model.blade_count == 0 || !x_only || opts.linearize.formulation != Formulation::Consistent {
        return Err(RunError::Study(StudyError::Invalid {
            field: format!("case[{index}]"),
            rule: "the speed-mode check needs a rotor free about X only (root = \"x-axis\") and `solver.formulation = \"consistent\"`".into(),
        }));
    }
    let mut m = model.clone();
    m.hub_torque = a.hub_torque;
    let sm = speed_mode(&m, opts)?;
    let pole = speed_pole(a);
    Ok(SpeedModeCheck {
        pole: pole.re,
        relative_deviation: (sm.pole != 0.0).then(|| (pole.re - sm.pole).abs() / sm.pole.abs()),
        closed_form: sm,
    })
}

/// An analysis error, with the case's inputs of extreme magnitude named as its
/// likely cause where the error is a numerical one (overflow, singular or badly
/// scaled matrices, divergence).
fn likely_cause(study: &StudySpec, index: usize, sweep: Option<f64>, e: AnalysisError) -> RunError {
    use crate::operating_point::OperatingPointError as Op;
    let numerical = !matches!(
        e,
        AnalysisError::Model(_)
            | AnalysisError::OperatingPoint(Op::UnsteadyLoad { .. } | Op::RedundantJoints { .. })
    );
    let inputs = if numerical {
        study.extreme_inputs(index, sweep)
    } else {
        vec![]
    };
    if inputs.is_empty() {
        RunError::Analysis(e)
    } else {
        RunError::LikelyCause {
            source: Box::new(e),
            inputs,
        }
    }
}

/// Runs one case of a study.
pub fn run_case(
    study: &StudySpec,
    index: usize,
    opts: &AnalysisOptions,
) -> Result<CaseResult, RunError> {
    run_point(study, index, None, opts, PointOutputs::default()).map(|r| r.result)
}

/// Runs case `index` of a study at sweep value `sweep` (`None`: no sweep applied):
/// the case's model and options from the study, [`analyze`], the results row.
pub fn run_point(
    study: &StudySpec,
    index: usize,
    sweep: Option<f64>,
    opts: &AnalysisOptions,
    outputs: PointOutputs,
) -> Result<CaseRun, RunError> {
    run_point_cached(study, index, sweep, opts, outputs, None)
}

/// [`run_point`] with the operating point from `cache` when given (the same row,
/// bitwise: see [`OperatingPointCache`]).
pub fn run_point_cached(
    study: &StudySpec,
    index: usize,
    sweep: Option<f64>,
    opts: &AnalysisOptions,
    outputs: PointOutputs,
    cache: Option<&OperatingPointCache>,
) -> Result<CaseRun, RunError> {
    run_point_memo(study, index, sweep, opts, outputs, cache, None)
}

/// [`run_point_cached`] with the QZ cross-check's values from `qz` when given (the
/// same row, bitwise: see [`crate::analysis::QzMemo`]).
pub fn run_point_memo(
    study: &StudySpec,
    index: usize,
    sweep: Option<f64>,
    opts: &AnalysisOptions,
    outputs: PointOutputs,
    cache: Option<&OperatingPointCache>,
    qz: Option<&crate::analysis::QzMemo>,
) -> Result<CaseRun, RunError> {
    let case = study.cases.get(index).ok_or_else(|| StudyError::Invalid {
        field: format!("case[{index}]"),
        rule: format!("the study has {} cases", study.cases.len()),
    })?;
    let (spec, import_notes) = study.case_model_with_notes(index, sweep)?;
    let model = build_model(&spec)?;
    let include = include_of(&case.include);
    let o = options_for_case(study, index, opts);
    let a = crate::analysis::analyze_memo(&model, &include, &o, cache, qz)
        .map_err(|e| likely_cause(study, index, sweep, e))?;
    let modal = outputs
        .modes
        .then(|| crate::analysis::modes::modal_set(&a, &model, o.linearize.blade_frames));
    let modes = modal
        .as_ref()
        .map(|m| crate::results::modes::mode_results(m, &outputs.mode_limit, false));
    let pencil = outputs
        .pencil
        .then(|| crate::results::export::pencil(&model, &a, &include));
    let speed_mode = if outputs.speed_mode {
        Some(speed_mode_check(&model, &a, &o, index)?)
    } else {
        None
    };
    let src = RowSource {
        study,
        index,
        sweep,
        spec: &spec,
        model: &model,
        include: &include,
        formulation: o.linearize.formulation,
    };
    let mut result = case_result(&src, &a, modes, speed_mode)?;
    result.mode_count = modal.as_ref().map(|m| m.modes.len());
    result.import_notes = import_notes;
    let modal = modal.map(|mut m| {
        m.keep_vectors(&outputs.mode_limit.widened());
        m
    });
    Ok(CaseRun {
        result,
        pencil,
        modal,
    })
}

/// Runs every case of a study, in order.
pub fn run_study(study: &StudySpec, opts: &AnalysisOptions) -> Result<Vec<CaseResult>, RunError> {
    (0..study.cases.len())
        .map(|i| run_case(study, i, opts))
        .collect()
}
