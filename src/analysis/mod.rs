//! The analysis pipeline, one stage function per step, for any model:
//!
//! | stage | function | input → output | paper |
//! |---|---|---|---|
//! | 1 operating point | [`crate::operating_point::solve`] (via [`analyze`]) | [`Model`] → [`OperatingPoint`] | Sec. 2.2, hub locked |
//! | 2 linearization | [`crate::linearize::linearize`] | [`OperatingPoint`] → [`Terms`] (M, R_i, K_m, K_g, K_i, K_c, K_f, K_sm, C_q) | Eqs. 3, 9; Sec. 2.3 |
//! | 3 second-order system | [`second_order::second_order`] | [`Terms`] + [`Include`] → [`SecondOrder`] | Eq. 10 |
//! | 4a rotation deflation | [`reduce::deflate_rotations`] | [`SecondOrder`] → [`Reduced`] | (consistent formulation) |
//! | 4b coordinates | [`reduce::mbc_coordinates`] | [`Reduced`] → [`Reduced`] in MBC | Sec. 2.4 |
//! | 5 spectrum | [`spectrum::solve`] | [`Reduced`] → [`Solved`] | Eq. 12, Sec. 2.5 |
//! | 6 back-mapped modes | [`spectrum::restore`], [`free_rotation`] | eigenvectors → undeflated coordinates; the 2·d smallest values | Sec. 2.5 |
//! | 7 checks | [`check::qz_deviation`] (residuals come with every pair) | → [`Analysis::qz_deviation`] | |
//!
//! [`analyze`] runs them all; [`analyze_at`] starts from a solved operating point.
//! This module knows no study file and no output format: `study` builds the model
//! and the options, `results` turns an [`Analysis`] into rows.

pub mod check;
pub mod derived;
pub mod modes;
pub mod operating;
pub mod options;
pub mod reduce;
pub mod second_order;
pub mod spectrum;
pub mod speed_mode;
pub mod sweep;

pub use check::QzMemo;
pub use derived::{euler_closed_form, hub_stiffness, tip_deflection, HubStiffness, TipDeflection};
pub use operating::{balance_hub_torque, driving_torque, free_hub_dofs, model_for, rigid_dofs};
pub use options::AnalysisOptions;
pub use reduce::Reduced;
pub use spectrum::Solved;
pub use speed_mode::{speed_mode, speed_pole, SpeedMode};

use crate::eigen::dense::{EigenError, Spectrum};
use crate::eigen::modes::free_rotation;
use crate::eigen::sparse::{KrylovResult, SparseEigenError};
use crate::linearize::{linearize, Include, Terms};
use crate::model::{HubTorque, Model, ModelError};
use crate::operating_point::{OperatingPoint, OperatingPointCache, OperatingPointError};
use crate::system::SecondOrder;
use crate::transform::mbc::{Harmonic, MbcError};
use crate::transform::rotation_symmetry::RotationSymmetry;
use faer::c64;

/// Errors of the pipeline, by stage.
#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    #[error("model: {0}")]
    Model(#[from] ModelError),
    #[error("operating point: {0}")]
    OperatingPoint(#[from] OperatingPointError),
    #[error("MBC: {0}")]
    Mbc(#[from] MbcError),
    #[error(transparent)]
    Eigen(#[from] EigenError),
    #[error("non-finite entries in the linearized matrices ({0}): the model data overflow")]
    NonFinite(String),
    #[error(transparent)]
    SparseEigen(#[from] SparseEigenError),
    #[error("failed QZ cross-check: a free rotation value is {deviation:.3e} 1/s from the nearest QZ eigenvalue, above the tolerance {tolerance:.3e} 1/s (10 × the Jordan accuracy √(ε‖A‖/‖E‖) + 1e-10·|λ|); the eigenvalues of this model cannot be trusted")]
    QzDeviation { deviation: f64, tolerance: f64 },
    /// `detail` starts with the cause: "massless unconstrained DOFs" (a mechanism
    /// without inertia) or "badly scaled model".
    #[error("{detail}{}", if *ratio > 0.0 { format!(" (the reduced mass matrix is singular: smallest/largest eigenvalue {})", crate::math::short(*ratio)) } else { String::new() })]
    Mass { ratio: f64, detail: String },
    #[error("{stage}: non-finite value ({what}); a physical input of extreme magnitude overflows")]
    NotFinite { stage: &'static str, what: String },
}

impl AnalysisError {
    /// The study field that most likely controls this failure, for messages.
    pub fn field(&self) -> Option<&'static str> {
        match self {
            AnalysisError::Model(_) => Some("model"),
            AnalysisError::OperatingPoint(OperatingPointError::NotConverged {
                diverged: false,
                ..
            }) => Some("solver.newton_max_iterations"),
            AnalysisError::OperatingPoint(OperatingPointError::RedundantJoints { .. }) => {
                Some("model.joints")
            }
            AnalysisError::OperatingPoint(OperatingPointError::UnsteadyLoad { .. }) => {
                Some("model.loads")
            }
            AnalysisError::OperatingPoint(_) => Some("model"),
            AnalysisError::Mbc(_) => Some("solver.mbc"),
            AnalysisError::Eigen(EigenError::SingularMass { .. }) => Some("model"),
            // the residual check fails on the model's data, not on a solver setting
            AnalysisError::Eigen(EigenError::Inaccurate { .. }) => Some("model"),
            AnalysisError::Eigen(_) => Some("solver"),
            AnalysisError::NonFinite(_) => Some("model"),
            AnalysisError::SparseEigen(_) => Some("solver"),
            AnalysisError::QzDeviation { .. } => Some("solver.qz_check_max_size"),
            AnalysisError::Mass { .. } | AnalysisError::NotFinite { .. } => Some("model"),
        }
    }
}

/// Everything one analysis produced.
#[derive(Clone, Debug)]
pub struct Analysis {
    pub op: OperatingPoint,
    pub terms: Terms,
    /// With [`crate::eigen::sparse::Solver::Dense`] every finite eigenvalue; with
    /// [`crate::eigen::sparse::Solver::KrylovSchur`] only the computed ones nearest
    /// the shift (sorted by |λ|, the free rotation values first; vectors in physical
    /// floating-frame coordinates, no MBC), with the counts and norms of the full
    /// pencil.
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
    /// Krylov–Schur, where the Krylov–Schur option falls back to the dense solver.
    pub krylov: Option<KrylovResult>,
    /// Rotors: how well the rigid rotation about each free hub axis (X first) is a
    /// null vector of the linearization, and whether its zero was deflated.
    pub symmetry: Vec<RotationSymmetry>,
    /// The hub torque law of the analysed model, with the balancing torque when
    /// [`AnalysisOptions::balance_hub_torque`] added one.
    pub hub_torque: HubTorque,
}

/// Why the reduced mass matrix is singular: `Ok`: DOFs without mass that no joint
/// removes (named by body); `Err`: nothing is massless, the mass matrix is badly
/// scaled (the ratio of its largest to its smallest diagonal entry).
fn mass_diagnosis(model: &Model, terms: &Terms) -> Result<String, String> {
    let n = terms.n;
    let mut diag = vec![0.0_f64; n];
    for &(i, j, v) in &terms.mass.entries {
        if i == j {
            diag[i] += v;
        }
    }
    let mut constrained = vec![false; n];
    for &(_, j, v) in &terms.cq.entries {
        if v != 0.0 {
            constrained[j] = true;
        }
    }
    let label = |i: usize| {
        format!(
            "`{}` {}",
            model.bodies.get(i / 6).map_or("?", |b| b.name.as_str()),
            crate::operating_point::COMPONENT_LABELS[i % 6]
        )
    };
    let massless: Vec<usize> = (0..n)
        .filter(|&i| diag[i] == 0.0 && !constrained[i])
        .collect();
    if !massless.is_empty() {
        return Ok(format!(
            "massless unconstrained DOFs: {}{} have no mass or rotary inertia and no joint (e.g. zero rotary inertias leave a blade node's rotations massless)",
            massless.iter().take(3).map(|&i| label(i)).collect::<Vec<_>>().join(", "),
            if massless.len() > 3 {
                format!(" and {} more", massless.len() - 3)
            } else {
                String::new()
            }
        ));
    }
    let (mut hi, mut lo) = ((0usize, 0.0_f64), (0usize, f64::INFINITY));
    for (i, &d) in diag.iter().enumerate() {
        if d > hi.1 {
            hi = (i, d);
        }
        if d > 0.0 && d < lo.1 {
            lo = (i, d);
        }
    }
    Err(format!(
        "badly scaled model: the mass matrix's largest diagonal entry ({} kg or kg·m² at {}) is {} times its smallest ({} at {}); nothing is massless, but the dense eigensolver needs inertias within about 1e13 of each other",
        crate::math::short(hi.1),
        label(hi.0),
        crate::math::short(hi.1 / lo.1),
        crate::math::short(lo.1),
        label(lo.0)
    ))
}

/// Every computed eigenvalue, eigenvector entry and residual must be finite, and so
/// must the pencil norms.
fn check_spectrum(s: &Spectrum) -> Result<(), AnalysisError> {
    let bad = |what: String| {
        Err(AnalysisError::NotFinite {
            stage: "eigen",
            what,
        })
    };
    if !(s.norm_a.is_finite() && s.norm_e.is_finite()) {
        return bad(format!(
            "pencil norms ‖A‖ = {}, ‖E‖ = {}",
            crate::math::short(s.norm_a),
            crate::math::short(s.norm_e)
        ));
    }
    for (k, (l, r)) in s.eigenvalues.iter().zip(&s.residuals).enumerate() {
        if !(l.re.is_finite() && l.im.is_finite()) {
            return bad(format!("eigenvalue {k}"));
        }
        if !r.is_finite() {
            return bad(format!("residual of eigenpair {k}"));
        }
    }
    if let Some(k) = s
        .vectors
        .iter()
        .position(|v| v.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())))
    {
        return bad(format!("eigenvector {k}"));
    }
    Ok(())
}

/// Runs the pipeline on a model with the given included terms (stage 1, then
/// [`analyze_at`]).
pub fn analyze(
    model: &Model,
    include: &Include,
    opts: &AnalysisOptions,
) -> Result<Analysis, AnalysisError> {
    analyze_cached(model, include, opts, None)
}

/// [`analyze`] with the operating point from `cache` when given (the same
/// analysis, bitwise: see [`crate::operating_point::OperatingPointCache`]).
pub fn analyze_cached(
    model: &Model,
    include: &Include,
    opts: &AnalysisOptions,
    cache: Option<&OperatingPointCache>,
) -> Result<Analysis, AnalysisError> {
    analyze_memo(model, include, opts, cache, None)
}

/// [`analyze_cached`] with the QZ cross-check's values from `qz` when given and
/// the pencil was checked before (the same analysis, bitwise: see [`QzMemo`]).
pub fn analyze_memo(
    model: &Model,
    include: &Include,
    opts: &AnalysisOptions,
    cache: Option<&OperatingPointCache>,
    qz: Option<&QzMemo>,
) -> Result<Analysis, AnalysisError> {
    model.validate()?;
    let model = &model_for(model, opts);
    if opts.balance_hub_torque {
        let (balanced, op, _) = operating::balance_hub_torque_with(model, opts, cache)?;
        return analyze_at_memo(&balanced, op, include, opts, qz);
    }
    let op = operating::solve_with(model, opts, cache)?;
    analyze_at_memo(model, op, include, opts, qz)
}

/// The pipeline from a solved operating point on (stages 2–7). `op` must have been
/// solved on [`model_for`]`(model, opts)`.
pub fn analyze_at(
    model: &Model,
    op: OperatingPoint,
    include: &Include,
    opts: &AnalysisOptions,
) -> Result<Analysis, AnalysisError> {
    analyze_at_memo(model, op, include, opts, None)
}

/// [`analyze_at`] with the QZ cross-check from `qz` when given (see [`QzMemo`]).
pub fn analyze_at_memo(
    model: &Model,
    op: OperatingPoint,
    include: &Include,
    opts: &AnalysisOptions,
    qz: Option<&QzMemo>,
) -> Result<Analysis, AnalysisError> {
    let model = &model_for(model, opts);
    let opts = &opts.resolved(6 * model.bodies.len(), model.blade_count);
    let terms = linearize(model, &op, &opts.linearize);
    let so = second_order::second_order(&terms, include)?;
    let reduced = reduce::deflate_rotations(model, &op, &terms, so, opts);
    let reduced = reduce::mbc_coordinates(model, &op, reduced, opts)?;
    let d = rigid_dofs(model);
    let Solved {
        mut spectrum,
        blocks,
        krylov,
    } = spectrum::solve(&reduced, d, opts).map_err(|e| match e {
        AnalysisError::Eigen(EigenError::SingularMass { ratio }) => AnalysisError::Mass {
            ratio,
            detail: mass_diagnosis(model, &terms).unwrap_or_else(|scaled| scaled),
        },
        // "massless" directions of a mass matrix in which nothing is massless: a
        // badly scaled model (e.g. a hub inertia of 1e300 kg·m²)
        AnalysisError::Eigen(EigenError::Massless(m)) => match mass_diagnosis(model, &terms) {
            Err(scaled) => AnalysisError::Mass {
                ratio: 0.0,
                detail: scaled,
            },
            Ok(_) => AnalysisError::Eigen(EigenError::Massless(m)),
        },
        other => other,
    })?;
    check_spectrum(&spectrum)?;
    spectrum::restore(&reduced, &mut spectrum);
    let fr = free_rotation(&spectrum, d);
    let qz_deviation = check::qz_deviation(&reduced, &fr, opts, qz)?;
    if let Some(deviation) = qz_deviation {
        let tolerance = check::qz_tolerance(&spectrum, &fr);
        if !(deviation <= tolerance) {
            return Err(AnalysisError::QzDeviation {
                deviation,
                tolerance,
            });
        }
    }
    let harmonics = reduced.harmonics.clone();
    let symmetry = reduced.symmetry.clone();
    Ok(Analysis {
        op,
        terms,
        spectrum,
        blocks,
        free_rotation: fr,
        rigid_dofs: d,
        qz_deviation,
        solved: reduced.solved(),
        harmonics,
        krylov,
        symmetry,
        hub_torque: model.hub_torque,
    })
}
