//! The pipeline, one function for every model: operating point → linearization →
//! floating frame + MBC → pencil → eigensolver → free rotation mode.

use super::description::{include_of, CaseSpec, ModelSpec, StudyError, StudySpec};
use super::export::PencilExport;
use super::results::{compare, CaseResult, Complex2, SweepPoint, TipDeflection};
use crate::eigen::dense::{qz_reduced, EigenError, Spectrum};
use crate::eigen::modes::{free_rotation, listed, solve_blocks_with};
use crate::eigen::pencil::SecondOrder;
use crate::eigen::sparse::{
    free_rotation_krylov_with, FreeRotationParams, KrylovResult, Solver, SparseEigenError,
};
use crate::linearize::{linearize, Include, LinearizeOptions, Terms};
use crate::model::beam_euler::BeamForce;
use crate::model::samples::rigid_body;
use crate::model::{Model, ModelError};
use crate::operating_point::{solve, NewtonParams, OperatingPoint, OperatingPointError};
use crate::transform::mbc::{Harmonic, Mbc, MbcError};
use crate::transform::rotation_symmetry::{deflate, undo, RotationDeflation, RotationSymmetry};
use faer::c64;
use nalgebra::Vector3;
use std::borrow::Cow;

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
    #[error("non-finite entries in the linearized matrices ({0}): the model data overflow")]
    NonFinite(String),
    #[error("sparse eigen: {0}")]
    SparseEigen(#[from] SparseEigenError),
}

impl AnalysisError {
    /// The study field that most likely controls this failure, for messages.
    pub fn field(&self) -> Option<&'static str> {
        match self {
            AnalysisError::Study(_) => None,
            AnalysisError::Model(_) => Some("model"),
            AnalysisError::OperatingPoint(OperatingPointError::NotConverged { .. }) => {
                Some("solver.newton_max_iterations")
            }
            AnalysisError::OperatingPoint(OperatingPointError::RedundantJoints { .. }) => {
                Some("model.joints")
            }
            AnalysisError::OperatingPoint(OperatingPointError::UnsteadyLoad { .. }) => {
                Some("model.loads")
            }
            AnalysisError::OperatingPoint(_) => Some("model"),
            AnalysisError::Mbc(_) => Some("solver.mbc"),
            AnalysisError::Eigen(EigenError::SingularMass { .. }) => Some("model"),
            AnalysisError::Eigen(_) => Some("solver"),
            AnalysisError::NonFinite(_) => Some("model"),
            AnalysisError::SparseEigen(_) => Some("solver"),
        }
    }
}

/// Options of one analysis.
#[derive(Clone, Copy, Debug)]
pub struct AnalysisOptions {
    pub linearize: LinearizeOptions,
    pub newton: NewtonParams,
    /// Apply the MBC transformation (rotors with N ≥ 3) and solve harmonics separately
    /// (dense solver only: [`Solver::KrylovSchur`] works on the physical pencil, whose
    /// spectrum is the same and which has half the nonzeros).
    pub mbc: bool,
    /// Cross-check with QZ (on the reduced pencil) on every independent block with at
    /// most this many structural DOFs (0: no cross-check).
    pub qz_max_size: usize,
    /// Couplings below this fraction of a matrix's largest entry separate blocks.
    pub coupling_tol: f64,
    /// Solve only the independent blocks that contain the hub's free DOFs (where the
    /// free rotation mode lives); used by sweeps. The spectrum is then partial.
    pub free_rotation_only: bool,
    /// Balance the loads' driving torque with a hub torque before linearizing, so the
    /// freed rotor is at a relative equilibrium (not the paper's procedure).
    pub balance_hub_torque: bool,
    /// Base time limit [s] of the dense eigensolver's guard against a stalled Schur
    /// iteration (see [`crate::eigen::dense`]); the limit grows with the block size.
    pub eigen_stall_limit_s: f64,
    /// Eigensolver of the free rotation mode. [`Solver::Dense`] (default): all finite
    /// eigenvalues, block by block. [`Solver::KrylovSchur`]: only the eigenvalues
    /// nearest a small shift, sparse throughout (see [`Analysis::spectrum`]).
    pub solver: Solver,
    /// Parameters of the Krylov–Schur path.
    pub krylov: FreeRotationParams,
    /// Deflate the known zero of the rigid rotation about X when the linearization
    /// has that symmetry (consistent formulation; see
    /// [`crate::transform::rotation_symmetry`]).
    pub rotation_deflation: RotationDeflation,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        Self {
            linearize: LinearizeOptions::default(),
            newton: NewtonParams::default(),
            mbc: true,
            qz_max_size: 0,
            coupling_tol: 1e-13,
            free_rotation_only: false,
            balance_hub_torque: false,
            eigen_stall_limit_s: crate::eigen::dense::STALL_LIMIT_S,
            solver: Solver::Dense,
            krylov: FreeRotationParams::default(),
            rotation_deflation: RotationDeflation::default(),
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
    /// values first; vectors in physical floating-frame coordinates, no MBC), with
    /// the counts and norms of the full pencil.
    pub spectrum: Spectrum,
    /// Number of independent blocks solved.
    pub blocks: usize,
    /// The free rotation eigenvalues (the `2·d` smallest).
    pub free_rotation: Vec<c64>,
    /// Rigid-body DOFs d left free by the root joint.
    pub rigid_dofs: usize,
    /// Largest distance of a free-rotation eigenvalue to the nearest QZ eigenvalue.
    pub qz_deviation: Option<f64>,
    /// The second-order system that was solved (MBC coordinates if `harmonics` is set).
    pub solved: SecondOrder,
    /// Harmonic of each coordinate of `solved` when MBC was applied.
    pub harmonics: Option<Vec<Harmonic>>,
    /// Diagnostics of the Krylov–Schur solve (attainable accuracy per value, shift,
    /// certificate); `None` on the dense path, and when the pencil is too small for
    /// Krylov–Schur, where [`Solver::KrylovSchur`] falls back to the dense solver.
    pub krylov: Option<KrylovResult>,
    /// Rotors: how well the rigid rotation about each free hub axis (X first) is a
    /// null vector of the linearization, and whether its zero was deflated.
    pub symmetry: Vec<RotationSymmetry>,
    /// The hub torque law of the analysed model, with the balancing torque when
    /// [`AnalysisOptions::balance_hub_torque`] added one.
    pub hub_torque: crate::model::HubTorque,
}

/// Rigid-body DOFs of the hub left free by its root joint.
pub fn rigid_dofs(model: &Model) -> usize {
    match model.root_joint {
        None => 6,
        Some(j) => 6 - model.joints[j].mask.count(),
    }
}

/// The hub DOFs (system numbering) that the root joint leaves free: the free rotation
/// mode lives in the blocks that contain them.
pub fn free_hub_dofs(model: &Model) -> Vec<usize> {
    let h = 6 * model.hub;
    match model.root_joint {
        None => (h..h + 6).collect(),
        Some(j) => {
            let m = &model.joints[j].mask;
            (0..6)
                .filter(|&k| {
                    if k < 3 {
                        !m.translation[k]
                    } else {
                        !m.rotation[k - 3]
                    }
                })
                .map(|k| h + k)
                .collect()
        }
    }
}

/// Runs the pipeline on a model with the given included terms.
pub fn analyze(
    model: &Model,
    include: &Include,
    opts: &AnalysisOptions,
) -> Result<Analysis, AnalysisError> {
    model.validate()?;
    let model = &model_for(model, opts);
    if opts.balance_hub_torque {
        let (balanced, op, _) = balance_hub_torque(model, opts)?;
        return analyze_at(&balanced, op, include, opts);
    }
    let op = solve(model, &opts.newton)?;
    analyze_at(model, op, include, opts)
}

/// The model as the formulation of `opts` sees it: the consistent formulation uses
/// self-equilibrated beam end forces ([`BeamForce::Equilibrated`]) for the operating
/// point and the linearization alike; the paper's formulation the paper's forces.
/// Borrows `model` when it already has them (the common case: no copy).
pub fn model_for<'m>(model: &'m Model, opts: &AnalysisOptions) -> Cow<'m, Model> {
    let force = match opts.linearize.formulation {
        crate::linearize::Formulation::Paper => BeamForce::Paper,
        crate::linearize::Formulation::Consistent => BeamForce::Equilibrated,
    };
    if model.beams.iter().all(|e| e.force == force) {
        Cow::Borrowed(model)
    } else {
        Cow::Owned(model.with_beam_force(force))
    }
}

/// The driving torque the root lock carries about X at the operating point [N·m]
/// (the torque the freed rotor would accelerate under), 0 without a root joint.
pub fn driving_torque(op: &OperatingPoint) -> f64 {
    op.released
        .iter()
        .filter(|r| r.component == "rx")
        .map(|r| r.value)
        .sum()
}

/// Adds a hub torque (a generator reaction) that balances the driving torque of the
/// loads, so that the freed rotor is at a relative equilibrium. The lock's reaction
/// torque about X enters the residual as `+γ_rx`, so the balancing applied torque is
/// `−γ_rx`, minus the driving torque. Returns the balanced model, its operating point
/// (whose released reaction about X is then at round-off) and the driving torque.
pub fn balance_hub_torque(
    model: &Model,
    opts: &AnalysisOptions,
) -> Result<(Model, OperatingPoint, f64), AnalysisError> {
    let mut m = model_for(model, opts).into_owned();
    let op = solve(&m, &opts.newton)?;
    let q = driving_torque(&op);
    m.hub_torque.torque -= q;
    let op = solve(&m, &opts.newton)?;
    Ok((m, op, q))
}

/// The pipeline from a solved operating point on (linearization → MBC → eigen).
/// `op` must have been solved on [`model_for`]`(model, opts)`.
pub fn analyze_at(
    model: &Model,
    op: OperatingPoint,
    include: &Include,
    opts: &AnalysisOptions,
) -> Result<Analysis, AnalysisError> {
    let model = &model_for(model, opts);
    let terms = linearize(model, &op, &opts.linearize);
    let mut so = SecondOrder {
        mass: terms.mass.clone(),
        damping: terms.damping(include),
        stiffness: terms.stiffness(include),
        cq: terms.cq.clone(),
    };
    for (name, t) in [
        ("M", &so.mass),
        ("R", &so.damping),
        ("K", &so.stiffness),
        ("C_q", &so.cq),
    ] {
        if t.entries.iter().any(|e| !e.2.is_finite()) {
            return Err(AnalysisError::NonFinite(name.into()));
        }
    }
    let mut harmonics = None;
    let mut hub_free = free_hub_dofs(model);
    let mut cyclic: Vec<usize> = vec![];
    let mut undeflated: Option<SecondOrder> = None;
    let mut changes: Vec<(Vec<f64>, usize)> = vec![];
    let symmetry = if model.dof_count() > 0 {
        let t = &terms;
        let parts = [&t.km, &t.kg, &t.ksm, &t.ki, &t.kc, &t.kf];
        let d = deflate(model, &op, &so, &parts, opts.rotation_deflation, &hub_free);
        if let Some(x) = d.system {
            undeflated = Some(std::mem::replace(&mut so, x));
            cyclic = d.changes.iter().map(|c| c.1).collect();
            changes = d.changes;
        }
        d.checks
    } else {
        vec![]
    };
    // MBC is a similarity (same spectrum); it only serves the block-wise dense
    // solver. Krylov–Schur works on the physical pencil, which has half the nonzeros.
    if opts.mbc
        && opts.solver == Solver::Dense
        && model.blade_count >= 3
        && opts.linearize.blade_frames
    {
        let mbc = Mbc::new(model, &op.constraints)?;
        so = mbc.transform(&so);
        undeflated = undeflated.map(|u| mbc.transform(&u));
        for (w, p) in changes.iter_mut() {
            *w = mbc.dofs.to_mbc(w);
            *p = mbc
                .dofs
                .non_blade_coordinate(*p)
                .expect("hub DOFs are non-blade coordinates");
        }
        harmonics = Some(mbc.dofs.harmonic.clone());
        cyclic = cyclic
            .iter()
            .filter_map(|&c| mbc.dofs.non_blade_coordinate(c))
            .collect();
        hub_free = hub_free
            .iter()
            .filter_map(|&d| mbc.dofs.non_blade_coordinate(d))
            .collect();
    }
    let keep = if opts.free_rotation_only {
        Some(hub_free.as_slice())
    } else {
        None
    };
    let d = rigid_dofs(model);
    let krylov = match opts.solver {
        Solver::Dense => None,
        Solver::KrylovSchur => match free_rotation_krylov_with(&so, 2 * d, &opts.krylov, &cyclic) {
            Ok(k) => Some(k),
            Err(SparseEigenError::TooSmall { .. }) => None,
            Err(e) => return Err(e.into()),
        },
    };
    let (mut spectrum, blocks) = match &krylov {
        Some(k) => (k.spectrum(so.n(), so.m()), 1),
        None => solve_blocks_with(
            &so,
            opts.coupling_tol,
            keep,
            opts.eigen_stall_limit_s,
            &cyclic,
        )?,
    };
    // eigenvectors back to the coordinates of the undeflated system
    for v in spectrum.vectors.iter_mut().filter(|v| v.len() == so.n()) {
        undo(&changes, v);
        let nv = v.iter().map(|x| x.norm_sqr()).sum::<f64>().sqrt();
        if nv > 0.0 {
            v.iter_mut().for_each(|x| *x /= nv);
        }
    }
    let fr = free_rotation(&spectrum, d);
    let qz_deviation = if opts.qz_max_size > 0 {
        let mut all = vec![];
        for (dofs, rows) in so.components(opts.coupling_tol) {
            // cross-check the blocks that hold the free rotation mode
            if dofs.len() <= opts.qz_max_size && dofs.iter().any(|x| hub_free.contains(x)) {
                let local: Vec<usize> = cyclic
                    .iter()
                    .filter_map(|c| dofs.iter().position(|d| d == c))
                    .collect();
                all.extend(qz_reduced(&so.subsystem(&dofs, &rows), &local)?);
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
        solved: undeflated.unwrap_or(so),
        harmonics,
        krylov,
        symmetry,
        hub_torque: model.hub_torque,
    })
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
) -> Result<super::results::SpeedModeCheck, AnalysisError> {
    let x_only = free_hub_dofs(model) == vec![6 * model.hub + 3];
    if model.blade_count == 0
        || !x_only
        || opts.linearize.formulation != crate::linearize::Formulation::Consistent
    {
        return Err(AnalysisError::Study(StudyError::Invalid {
            field: format!("case[{index}]"),
            rule: "the speed-mode check needs a rotor free about X only (root = \"x-axis\") and `solver.formulation = \"consistent\"`".into(),
        }));
    }
    let mut m = model.clone();
    m.hub_torque = a.hub_torque;
    let sm = super::open_question::speed_mode(&m, opts)?;
    let pole = super::open_question::speed_pole(a);
    Ok(super::results::SpeedModeCheck {
        pole: pole.re,
        relative_deviation: (sm.pole != 0.0).then(|| (pole.re - sm.pole).abs() / sm.pole.abs()),
        closed_form: sm,
    })
}

/// Builds the model of a spec.
pub fn build_model(spec: &ModelSpec) -> Result<Model, AnalysisError> {
    let mut model = match spec {
        ModelSpec::RigidBody(r) => rigid_body(r.mass, r.inertia, Vector3::from(r.spin), r.freedom)?,
        ModelSpec::Rotor(_) => match spec.rotor_params()? {
            Some(p) => crate::model::rotor::build_rotor(&p)?,
            None => {
                return Err(AnalysisError::Study(StudyError::Invalid {
                    field: "model.kind".into(),
                    rule: "not a rotor".into(),
                }))
            }
        },
    };
    if let ModelSpec::Rotor(r) = spec {
        model.hub_torque = crate::model::HubTorque {
            torque: r.hub_torque.torque,
            slope: r.hub_torque.slope,
            reference_speed: r.hub_torque.reference_speed,
        };
    }
    let extra = spec.extra_joints();
    if !extra.is_empty() {
        crate::model::extra_joint::attach(&mut model, &extra, "model.joints")?;
    }
    Ok(model)
}

/// Tip deflection of blade 1 at the operating point, in its blade frame.
pub fn tip_deflection(model: &Model, op: &OperatingPoint) -> Option<TipDeflection> {
    let tip = model.bodies.iter().rposition(|b| {
        b.blade == Some(0) && b.role == crate::model::rigid_body::BodyRole::BeamNode
    })?;
    let d = op.state.x[tip] - model.bodies[tip].position;
    let frame = model.bodies[tip].orientation;
    let local = frame.transpose() * d;
    Some(TipDeflection {
        out_of_plane: local.z,
        in_plane: local.y,
        radial: local.x,
    })
}

pub use crate::transform::rotation_symmetry::rigid_rotation_mode;

/// `φᵀXφ` of every named term along the rigid rotation about X.
pub fn hub_stiffness(model: &Model, a: &Analysis) -> super::results::HubStiffness {
    let phi = rigid_rotation_mode(model, &a.op);
    let q = |t: &crate::linalg::Triplets| {
        t.entries
            .iter()
            .map(|&(r, c, v)| phi[r] * v * phi[c])
            .sum::<f64>()
    };
    let t = &a.terms;
    super::results::HubStiffness {
        km: q(&t.km),
        kg: q(&t.kg),
        ki: q(&t.ki),
        kc: q(&t.kc),
        kf: q(&t.kf),
        shear_moment: q(&t.ksm),
        inertia: q(&t.mass),
    }
}

/// The analysis options of a study: `base` with the study's `[solver]` overrides and
/// its `kg_length`.
pub fn options_for(study: &StudySpec, base: &AnalysisOptions) -> AnalysisOptions {
    let mut o = *base;
    let s = &study.solver;
    if let Some(x) = s.newton_tolerance {
        o.newton.tolerance = x;
    }
    if let Some(x) = s.newton_max_iterations {
        o.newton.max_iterations = x;
    }
    if let Some(x) = s.mbc {
        o.mbc = x;
    }
    if let Some(x) = s.eigensolver {
        o.solver = x;
    }
    if let Some(x) = s.rotation_deflation {
        o.rotation_deflation = x;
    }
    if let Some(x) = s.qz_check_max_size {
        o.qz_max_size = x;
    }
    if let Some(x) = s.coupling_tolerance {
        o.coupling_tol = x;
    }
    if let Some(x) = s.formulation {
        o.linearize.formulation = x;
    }
    if let Some(x) = s.balance_hub_torque {
        o.balance_hub_torque = x;
    }
    o.linearize.kg_length = study.kg_length;
    o
}

/// What to produce besides the results row.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PointOutputs {
    /// Per-mode table (λ, frequency, damping ratio, class) of every finite eigenvalue.
    pub modes: bool,
    /// The pencil (A, E) and its row map.
    pub pencil: bool,
    /// Rotors free about X, consistent formulation: the speed pole against its closed
    /// form from quasi-static snapshots ([`crate::study::open_question::speed_mode`]).
    pub speed_mode: bool,
}

/// One analysed case (at one sweep value).
#[derive(Clone, Debug)]
pub struct CaseRun {
    pub result: CaseResult,
    pub pencil: Option<PencilExport>,
}

/// Runs one case of a study.
pub fn run_case(
    study: &StudySpec,
    index: usize,
    opts: &AnalysisOptions,
) -> Result<CaseResult, AnalysisError> {
    run_point(study, index, None, opts, PointOutputs::default()).map(|r| r.result)
}

/// Runs case `index` of a study at sweep value `sweep` (`None`: no sweep applied).
pub fn run_point(
    study: &StudySpec,
    index: usize,
    sweep: Option<f64>,
    opts: &AnalysisOptions,
    outputs: PointOutputs,
) -> Result<CaseRun, AnalysisError> {
    let case: &CaseSpec = study.cases.get(index).ok_or_else(|| {
        AnalysisError::Study(StudyError::Invalid {
            field: format!("case[{index}]"),
            rule: format!("the study has {} cases", study.cases.len()),
        })
    })?;
    let spec = study.case_model_at(index, sweep)?;
    let model = build_model(&spec)?;
    let include = include_of(&case.include);
    let o = options_for(study, opts);
    let a = analyze(&model, &include, &o)?;
    let values = listed(
        &a.free_rotation,
        case.listed.unwrap_or(a.free_rotation.len()),
    );
    let paper = match &case.paper {
        Some(p) => Some(
            super::paper_value::parse(p).map_err(|e| StudyError::Invalid {
                field: format!("case[{index}].paper"),
                rule: e.to_string(),
            })?,
        ),
        None => None,
    };
    let reference = match &case.reference {
        Some(r) => Some(r.printed().map_err(|e| StudyError::Invalid {
            field: format!("case[{index}].reference"),
            rule: e.to_string(),
        })?),
        None => None,
    };
    let cmp = paper
        .as_ref()
        .or(reference.as_ref())
        .map(|p| compare(&values, p, &study.tolerance));
    let (model_kind, free, inertia, omega) = match &spec {
        ModelSpec::RigidBody(r) => (
            "rigid-body",
            match r.freedom {
                crate::model::samples::BodyFreedom::Free => "three-axes",
                crate::model::samples::BodyFreedom::XAxis => "x-axis",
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
    };
    let loads = match &spec {
        ModelSpec::Rotor(r) => r.loads.label(),
        _ => "none",
    };
    let closed_form = match &spec {
        ModelSpec::RigidBody(r) if r.freedom == crate::model::samples::BodyFreedom::Free => {
            Some(euler_closed_form(&r.inertia, &r.spin))
        }
        _ => None,
    };
    let max_residual = a.spectrum.residuals.iter().copied().fold(0.0, f64::max);
    let modes = outputs.modes.then(|| super::modes::classify(&a, &model));
    let pencil = outputs
        .pencil
        .then(|| super::export::pencil(&model, &a, &include));
    let speed_mode = if outputs.speed_mode {
        Some(speed_mode_check(&model, &a, &o, index)?)
    } else {
        None
    };
    let result = CaseResult {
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
        reference: reference
            .as_ref()
            .map(|p| p.iter().map(|v| Complex2::from(&v.value)).collect())
            .unwrap_or_default(),
        free_rotation: a.free_rotation.iter().map(Complex2::from).collect(),
        closed_form: closed_form.map(|v| v.iter().map(Complex2::from).collect()),
        comparison: cmp,
        max_residual,
        attainable_accuracy: match &a.krylov {
            // per value from Krylov–Schur (condition-based, Jordan-limited where the
            // pair is defective), the worst of the free rotation values
            Some(k) => k
                .attainable_accuracy
                .iter()
                .take(a.free_rotation.len())
                .copied()
                .fold(0.0, f64::max),
            None => a.spectrum.jordan_accuracy(),
        },
        finite_eigenvalues: a.spectrum.finite_count,
        infinite_eigenvalues: a.spectrum.infinite_count,
        blocks: a.blocks,
        newton_iterations: a.op.newton.iterations,
        newton_relative_residual: a.op.newton.relative_residual,
        newton_residual: a.op.newton.residual,
        released: a.op.released.clone(),
        tip_deflection: tip_deflection(&model, &a.op),
        qz_deviation: a.qz_deviation,
        hub_stiffness: if model.blade_count > 0 {
            Some(hub_stiffness(&model, &a))
        } else {
            None
        },
        speed_mode,
        rotation_symmetry: if model.blade_count > 0 {
            a.symmetry.iter().find(|s| s.axis == 0).copied()
        } else {
            None
        },
        solver: if a.krylov.is_some() {
            "krylov-schur".into()
        } else {
            "dense".into()
        },
        formulation: match o.linearize.formulation {
            crate::linearize::Formulation::Paper => "paper".into(),
            crate::linearize::Formulation::Consistent => "consistent".into(),
        },
        sweep: match (sweep, &study.sweep) {
            (Some(v), Some(s)) => Some(SweepPoint {
                parameter: s.parameter.label().into(),
                value: v,
            }),
            _ => None,
        },
        modes,
    };
    Ok(CaseRun { result, pencil })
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
