//! One results row from an analysed case: the listed values, the comparison with the
//! printed ones, the labels of the model, and the diagnostics of every stage.

use super::{compare, CaseResult, Complex2, ModeResult, SpeedModeCheck, SweepPoint};
use crate::analysis::{euler_closed_form, hub_stiffness, tip_deflection, Analysis};
use crate::eigen::modes::listed;
use crate::eigen::sparse::Solver;
use crate::linearize::{Formulation, Include};
use crate::model::samples::BodyFreedom;
use crate::model::Model;
use crate::study::description::{CaseSpec, ModelSpec, StudyError, StudySpec};
use crate::study::paper_value::{self, Printed};
use faer::c64;

/// Where a row comes from: case `index` of `study`, at sweep value `sweep`, whose
/// merged model spec is `spec` and built model `model`.
pub struct RowSource<'a> {
    pub study: &'a StudySpec,
    pub index: usize,
    pub sweep: Option<f64>,
    pub spec: &'a ModelSpec,
    pub model: &'a Model,
    pub include: &'a Include,
    /// The formulation the case was analysed with.
    pub formulation: Formulation,
}

/// The printed values of one field, if given.
type PrintedField = Option<Vec<Printed>>;

/// The printed values of a case: the paper's (`paper`) and other references
/// (`reference`); errors name the field.
fn printed(case: &CaseSpec, index: usize) -> Result<(PrintedField, PrintedField), StudyError> {
    let paper = match &case.paper {
        Some(p) => Some(paper_value::parse(p).map_err(|e| StudyError::Invalid {
            field: format!("case[{index}].paper"),
            rule: e.to_string(),
        })?),
        None => None,
    };
    let reference = match &case.reference {
        Some(r) => Some(r.printed().map_err(|e| StudyError::Invalid {
            field: format!("case[{index}].reference"),
            rule: e.to_string(),
        })?),
        None => None,
    };
    Ok((paper, reference))
}

/// The row labels of a model spec: (model kind, freedom, inertia, angular velocity).
type Labels = (&'static str, &'static str, Option<[f64; 3]>, [f64; 3]);

fn labels(spec: &ModelSpec) -> Result<Labels, StudyError> {
    Ok(match spec {
        ModelSpec::RigidBody(r) => (
            "rigid-body",
            match r.freedom {
                BodyFreedom::Free => "three-axes",
                BodyFreedom::XAxis => "x-axis",
            },
            Some(r.inertia),
            r.spin,
        ),
        ModelSpec::Rotor(r) => (
            if r.blade.is_some() {
                "flexible-rotor"
            } else {
                "rigid-rotor"
            },
            r.root.label(),
            None,
            [spec.speed_rad_s()?, 0.0, 0.0],
        ),
    })
}

fn complex(v: &[Printed]) -> Vec<Complex2> {
    v.iter().map(|p| Complex2::from(&p.value)).collect()
}

/// Attainable accuracy of the free rotation values [1/s]: per value from
/// Krylov–Schur (condition-based, Jordan-limited where the pair is defective), the
/// worst of the free rotation values; on the dense path `√(ε‖A‖/‖E‖)`.
fn attainable_accuracy(a: &Analysis) -> f64 {
    match &a.krylov {
        Some(k) => k
            .attainable_accuracy
            .iter()
            .take(a.free_rotation.len())
            .copied()
            .fold(0.0, f64::max),
        None => a.spectrum.jordan_accuracy(),
    }
}

/// The row of an analysed case, with the optional per-mode table and speed-mode
/// check. Errors: unreadable printed values or speed, naming the field.
pub fn case_result(
    src: &RowSource,
    a: &Analysis,
    modes: Option<Vec<ModeResult>>,
    speed_mode: Option<SpeedModeCheck>,
) -> Result<CaseResult, StudyError> {
    let (study, index, spec, model) = (src.study, src.index, src.spec, src.model);
    let case = &study.cases[index];
    let values = listed(
        &a.free_rotation,
        case.listed.unwrap_or(a.free_rotation.len()),
    );
    let (paper, reference) = printed(case, index)?;
    let comparison = paper
        .as_ref()
        .or(reference.as_ref())
        .map(|p| compare(&values, p, &study.tolerance));
    let (model_kind, free, inertia, omega) = labels(spec)?;
    let loads = match spec {
        ModelSpec::Rotor(r) => r.loads.label(),
        _ => "none",
    };
    let closed_form: Option<Vec<c64>> = match spec {
        ModelSpec::RigidBody(r) if r.freedom == BodyFreedom::Free => {
            Some(euler_closed_form(&r.inertia, &r.spin))
        }
        _ => None,
    };
    let rotor = model.blade_count > 0;
    Ok(CaseResult {
        table: study.table,
        subcase: case.subcase.clone(),
        model: model_kind.into(),
        free: free.into(),
        include: src.include.labels().into_iter().map(String::from).collect(),
        loads: loads.into(),
        omega,
        inertia,
        eigenvalues: values.iter().map(Complex2::from).collect(),
        paper: paper.as_deref().map(complex).unwrap_or_default(),
        reference: reference.as_deref().map(complex).unwrap_or_default(),
        free_rotation: a.free_rotation.iter().map(Complex2::from).collect(),
        closed_form: closed_form.map(|v| v.iter().map(Complex2::from).collect()),
        comparison,
        max_residual: a.spectrum.residuals.iter().copied().fold(0.0, f64::max),
        attainable_accuracy: attainable_accuracy(a),
        finite_eigenvalues: a.spectrum.finite_count,
        infinite_eigenvalues: a.spectrum.infinite_count,
        blocks: a.blocks,
        newton_iterations: a.op.newton.iterations,
        newton_relative_residual: a.op.newton.relative_residual,
        newton_residual: a.op.newton.residual,
        released: a.op.released.clone(),
        tip_deflection: tip_deflection(model, &a.op),
        qz_deviation: a.qz_deviation,
        hub_stiffness: rotor.then(|| hub_stiffness(model, a)),
        speed_mode,
        rotation_symmetry: if rotor {
            a.symmetry.iter().find(|s| s.axis == 0).copied()
        } else {
            None
        },
        solver: if a.krylov.is_some() {
            Solver::KrylovSchur
        } else {
            Solver::Dense
        },
        formulation: src.formulation,
        sweep: match (src.sweep, &study.sweep) {
            (Some(v), Some(s)) => Some(SweepPoint {
                parameter: s.parameter.label().into(),
                value: v,
            }),
            _ => None,
        },
        modes,
        mode_count: None,
        import_notes: Vec::new(),
    })
}
