//! The pipeline, one function for every model: operating point → linearization →
//! floating frame + MBC → pencil → eigensolver → free rotation mode.

use super::description::{include_of, CaseSpec, ModelSpec, StudyError, StudySpec};
use super::results::{compare, CaseResult, Complex2, TipDeflection};
use crate::eigen::dense::{qz_reduced, EigenError, Spectrum};
use crate::eigen::modes::{free_rotation, listed, solve_blocks};
use crate::eigen::pencil::SecondOrder;
use crate::eigen::sparse::{
    free_rotation_krylov, FreeRotationParams, KrylovResult, Solver, SparseEigenError,
};
use crate::linearize::{linearize, Include, LinearizeOptions, Terms};
use crate::model::samples::rigid_body;
use crate::model::{Model, ModelError};
use crate::operating_point::{solve, NewtonParams, OperatingPoint, OperatingPointError};
use crate::transform::mbc::{Mbc, MbcError};
use faer::c64;
use nalgebra::Vector3;

/// Errors of the pipeline, by stage.
#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    #[error("study: {0}")]
    Study(#[from] StudyError),
    #[error("model: {0}")]
    Model(#[from] ModelError),
    #[error("operating point: {0}")]
    OperatingPoint(#[from] OperatingPointError),
    #[error("MBC: {0}")]
    Mbc(#[from] MbcError),
    #[error("eigen: {0}")]
    Eigen(#[from] EigenError),
    #[error("sparse eigen: {0}")]
    SparseEigen(#[from] SparseEigenError),
}

/// Options of one analysis.
#[derive(Clone, Copy, Debug)]
pub struct AnalysisOptions {
    pub linearize: LinearizeOptions,
    pub newton: NewtonParams,
    /// Apply the MBC transformation (rotors with N ≥ 3) and solve harmonics separately.
    pub mbc: bool,
    /// Cross-check with QZ (on the reduced pencil) on every independent block with at
    /// most this many structural DOFs (0: no cross-check).
    pub qz_max_size: usize,
    /// Couplings below this fraction of a matrix's largest entry separate blocks.
    pub coupling_tol: f64,
    /// Eigensolver of the free rotation mode. [`Solver::Dense`] (default): all finite
    /// eigenvalues, block by block. [`Solver::KrylovSchur`]: only the eigenvalues
    /// nearest a small shift, sparse throughout (see [`Analysis::spectrum`]).
    pub solver: Solver,
    /// Parameters of the Krylov–Schur path.
    pub krylov: FreeRotationParams,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        Self {
            linearize: LinearizeOptions::default(),
            newton: NewtonParams::default(),
            mbc: true,
            qz_max_size: 0,
            coupling_tol: 1e-13,
            solver: Solver::Dense,
            krylov: FreeRotationParams::default(),
        }
    }
}

/// Everything one analysis produced.
#[derive(Clone, Debug)]
pub struct Analysis {
    pub op: OperatingPoint,
    pub terms: Terms,
    /// With [`Solver::Dense`] every finite eigenvalue; with [`Solver::KrylovSchur`]
    /// only the computed ones nearest the shift (sorted by |λ|, the free rotation
    /// values first), with the counts and norms of the full pencil.
    pub spectrum: Spectrum,
    /// Number of independent blocks solved.
    pub blocks: usize,
    /// The free rotation eigenvalues (the `2·d` smallest).
    pub free_rotation: Vec<c64>,
    /// Rigid-body DOFs d left free by the root joint.
    pub rigid_dofs: usize,
    /// Largest distance of a free-rotation eigenvalue to the nearest QZ eigenvalue.
    pub qz_deviation: Option<f64>,
    /// Diagnostics of the Krylov–Schur solve (attainable accuracy per value, shift,
    /// certificate); `None` on the dense path, and when the pencil is too small for
    /// Krylov–Schur (order ≤ `2d + extra + 1`, e.g. the free rigid body), where
    /// [`Solver::KrylovSchur`] falls back to the dense solver.
    pub krylov: Option<KrylovResult>,
}

/// Rigid-body DOFs of the hub left free by its root joint.
pub fn rigid_dofs(model: &Model) -> usize {
    match model.root_joint {
        None => 6,
        Some(j) => 6 - model.joints[j].mask.count(),
    }
}

/// Runs the pipeline on a model with the given included terms.
pub fn analyze(
    model: &Model,
    include: &Include,
    opts: &AnalysisOptions,
) -> Result<Analysis, AnalysisError> {
    model.validate()?;
    let op = solve(model, &opts.newton)?;
    let terms = linearize(model, &op, &opts.linearize);
    let mut so = SecondOrder {
        mass: terms.mass.clone(),
        damping: terms.damping(include),
        stiffness: terms.stiffness(include),
        cq: terms.cq.clone(),
    };
    if opts.mbc && model.blade_count >= 3 && opts.linearize.blade_frames {
        let mbc = Mbc::new(model, &op.constraints)?;
        so = mbc.transform(&so);
    }
    let d = rigid_dofs(model);
    let krylov = match opts.solver {
        Solver::Dense => None,
        Solver::KrylovSchur => match free_rotation_krylov(&so, 2 * d, &opts.krylov) {
            Ok(k) => Some(k),
            Err(SparseEigenError::TooSmall { .. }) => None,
            Err(e) => return Err(e.into()),
        },
    };
    let (spectrum, blocks) = match &krylov {
        Some(k) => (k.spectrum(so.n(), so.m()), 1),
        None => solve_blocks(&so, opts.coupling_tol)?,
    };
    let fr = free_rotation(&spectrum, d);
    let qz_deviation = if opts.qz_max_size > 0 {
        let mut all = vec![];
        for (dofs, rows) in so.components(opts.coupling_tol) {
            if dofs.len() <= opts.qz_max_size {
                all.extend(qz_reduced(&so.subsystem(&dofs, &rows))?);
            }
        }
        if all.is_empty() {
            None
        } else {
            Some(
                fr.iter()
                    .map(|l| {
                        all.iter()
                            .map(|q| (q - l).norm())
                            .fold(f64::INFINITY, f64::min)
                    })
                    .fold(0.0, f64::max),
            )
        }
    } else {
        None
    };
    Ok(Analysis {
        op,
        terms,
        spectrum,
        blocks,
        free_rotation: fr,
        rigid_dofs: d,
        qz_deviation,
        krylov,
    })
}

/// Builds the model of a spec.
pub fn build_model(spec: &ModelSpec) -> Result<Model, AnalysisError> {
    match spec {
        ModelSpec::RigidBody {
            mass,
            inertia,
            spin,
            freedom,
        } => Ok(rigid_body(*mass, *inertia, Vector3::from(*spin), *freedom)?),
        ModelSpec::Rotor { .. } => {
            let p = spec.rotor_params()?.expect("rotor spec");
            Ok(crate::model::rotor::build_rotor(&p)?)
        }
    }
}

/// Tip deflection of blade 1 at the operating point, in its blade frame.
pub fn tip_deflection(model: &Model, op: &OperatingPoint) -> Option<TipDeflection> {
    let tip = model
        .bodies
        .iter()
        .enumerate()
        .filter(|(_, b)| {
            b.blade == Some(0) && b.role == crate::model::rigid_body::BodyRole::BeamNode
        })
        .map(|(k, _)| k)
        .next_back()?;
    let d = op.state.x[tip] - model.bodies[tip].position;
    let frame = model.bodies[tip].orientation;
    let local = frame.transpose() * d;
    Some(TipDeflection {
        out_of_plane: local.z,
        in_plane: local.y,
        radial: local.x,
    })
}

/// Runs one case of a study.
pub fn run_case(
    study: &StudySpec,
    index: usize,
    opts: &AnalysisOptions,
) -> Result<CaseResult, AnalysisError> {
    let case: &CaseSpec = &study.cases[index];
    let spec = study.case_model(index)?;
    let model = build_model(&spec)?;
    let include = include_of(&case.include);
    let mut o = *opts;
    o.linearize.kg_length = study.kg_length;
    let a = analyze(&model, &include, &o)?;
    let values = listed(&a.free_rotation, case.listed);
    let paper = match &case.paper {
        Some(p) => Some(
            super::paper_value::parse(p).map_err(|e| StudyError::Invalid {
                field: format!("case[{index}].paper"),
                rule: e.to_string(),
            })?,
        ),
        None => None,
    };
    let cmp = paper
        .as_ref()
        .map(|p| compare(&values, p, &study.tolerance));
    let (model_kind, free, inertia, omega) = match &spec {
        ModelSpec::RigidBody {
            inertia,
            spin,
            freedom,
            ..
        } => (
            "rigid-body",
            match freedom {
                crate::model::samples::BodyFreedom::Free => "three-axes",
                crate::model::samples::BodyFreedom::XAxis => "x-axis",
            },
            Some(*inertia),
            *spin,
        ),
        ModelSpec::Rotor { blade, root, .. } => (
            if blade.is_some() {
                "flexible-rotor"
            } else {
                "rigid-rotor"
            },
            match root {
                crate::model::rotor::RootFreedom::ThreeAxes => "three-axes",
                crate::model::rotor::RootFreedom::XAxis => "x-axis",
            },
            None,
            [spec.speed()?, 0.0, 0.0],
        ),
    };
    let loads = match &spec {
        ModelSpec::Rotor { loads, .. } => loads.label(),
        _ => "none",
    };
    let closed_form = match &spec {
        ModelSpec::RigidBody {
            inertia,
            spin,
            freedom: crate::model::samples::BodyFreedom::Free,
            ..
        } => Some(euler_closed_form(inertia, spin)),
        _ => None,
    };
    let max_residual = a.spectrum.residuals.iter().copied().fold(0.0, f64::max);
    Ok(CaseResult {
        table: study.table,
        subcase: case.subcase.clone(),
        model: model_kind.into(),
        free: free.into(),
        include: include.labels().into_iter().map(String::from).collect(),
        loads: loads.into(),
        omega,
        inertia,
        eigenvalues: values.iter().map(Complex2::from).collect(),
        paper: paper
            .as_ref()
            .map(|p| p.iter().map(|v| Complex2::from(&v.value)).collect())
            .unwrap_or_default(),
        free_rotation: a.free_rotation.iter().map(Complex2::from).collect(),
        closed_form: closed_form.map(|v| v.iter().map(Complex2::from).collect()),
        comparison: cmp,
        max_residual,
        attainable_accuracy: a.spectrum.jordan_accuracy(),
        finite_eigenvalues: a.spectrum.finite_count,
        infinite_eigenvalues: a.spectrum.infinite_count,
        blocks: a.blocks,
        newton_iterations: a.op.newton.iterations,
        newton_relative_residual: a.op.newton.relative_residual,
        released: a.op.released.clone(),
        tip_deflection: tip_deflection(&model, &a.op),
        qz_deviation: a.qz_deviation,
        formulation: "paper".into(),
    })
}

/// Closed form of the torque-free rigid body spinning about a principal axis k:
/// `λ² = −ω² (J_k − J_a)(J_k − J_b)/(J_a J_b)` (Euler's equations, body frame),
/// returned as the non-trivial pair; the other ten of the 12 eigenvalues are zero.
pub fn euler_closed_form(j: &[f64; 3], w: &[f64; 3]) -> Vec<c64> {
    let k = (0..3)
        .max_by(|&a, &b| w[a].abs().total_cmp(&w[b].abs()))
        .unwrap_or(0);
    let (a, b) = ((k + 1) % 3, (k + 2) % 3);
    let l2 = -w[k] * w[k] * (j[k] - j[a]) * (j[k] - j[b]) / (j[a] * j[b]);
    let l = if l2 >= 0.0 {
        c64::new(l2.sqrt(), 0.0)
    } else {
        c64::new(0.0, (-l2).sqrt())
    };
    vec![-l, l]
}

/// Runs every case of a study, in order.
pub fn run_study(
    study: &StudySpec,
    opts: &AnalysisOptions,
) -> Result<Vec<CaseResult>, AnalysisError> {
    (0..study.cases.len())
        .map(|i| run_case(study, i, opts))
        .collect()
}
