//! The output types: one [`CaseResult`] row per analysed case (serialized as
//! `results.json`, the contract described in the README), built from an
//! [`crate::analysis::Analysis`] by [`row::case_result`]; the comparison with printed
//! values ([`compare()`]); per-mode tables ([`modes`]); the pencil export ([`export`]).

pub mod amp;
pub mod campbell;
pub mod compare;
pub mod export;
pub mod modes;
pub mod output_set;
pub mod row;
pub mod sweep;

pub use crate::analysis::{HubStiffness, TipDeflection};
pub use compare::{compare, Comparison, Status};
pub use modes::ModeResult;
pub use sweep::{SweepResult, SweepVariant};

use crate::eigen::sparse::Solver;
use crate::linearize::Formulation;
use crate::operating_point::ReleasedReaction;
use faer::c64;
use serde::Serialize;

/// A complex number as `[re, im]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Complex2(pub [f64; 2]);

impl From<&c64> for Complex2 {
    fn from(z: &c64) -> Self {
        Complex2([z.re, z.im])
    }
}

/// One row of the results contract (see the README).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CaseResult {
    pub table: Option<u32>,
    pub subcase: String,
    pub model: String,
    pub free: String,
    pub include: Vec<String>,
    pub loads: String,
    /// Angular velocity [rad/s] (rigid body: body-local; rotor: about X).
    pub omega: [f64; 3],
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inertia: Option<[f64; 3]>,
    /// The computed counterparts of the values the paper's row lists.
    pub eigenvalues: Vec<Complex2>,
    /// The paper's printed values of the row.
    pub paper: Vec<Complex2>,
    /// A user study's reference values (`case.reference`), if any.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub reference: Vec<Complex2>,
    /// All free-rotation eigenvalues (the 2·d smallest).
    pub free_rotation: Vec<Complex2>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub closed_form: Option<Vec<Complex2>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub comparison: Option<Comparison>,
    /// Largest residual ‖(A−λE)x‖/((‖A‖+|λ|‖E‖)‖x‖) over all eigenpairs.
    pub max_residual: f64,
    /// Attainable accuracy of the free rotation values [1/s]: with Krylov–Schur the
    /// worst of its per-value estimates (condition number × backward error, or
    /// √(ε‖A‖/‖E‖) where the pair is defective); on the dense path √(ε‖A‖/‖E‖), the
    /// accuracy of a defective (Jordan) eigenvalue.
    pub attainable_accuracy: f64,
    pub finite_eigenvalues: usize,
    pub infinite_eigenvalues: usize,
    pub blocks: usize,
    pub newton_iterations: usize,
    pub newton_relative_residual: f64,
    /// Final Newton residual ∞-norm [N or N·m].
    pub newton_residual: f64,
    pub released: Vec<ReleasedReaction>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tip_deflection: Option<TipDeflection>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub qz_deviation: Option<f64>,
    /// "paper" or "consistent".
    pub formulation: Formulation,
    /// Eigensolver that produced the free rotation values: "krylov-schur" or "dense"
    /// (the dense solver where the pencil is too small for Krylov–Schur).
    pub solver: Solver,
    /// Rotors: the stiffness of each term along the rigid rotation about X, φᵀKφ
    /// [N·m/rad] (φ: hub rotation about X with every body turning rigidly with it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hub_stiffness: Option<HubStiffness>,
    /// `study --check-speed-mode`: the speed pole against its closed form.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed_mode: Option<SpeedModeCheck>,
    /// Rotors free about X: how exactly the rigid rotation about X is a null vector
    /// of the linearization, and whether its zero was deflated.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rotation_symmetry: Option<crate::transform::rotation_symmetry::RotationSymmetry>,
    /// The sweep value of this row, for studies with a `[sweep]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SweepPoint>,
    /// The modes within the study's mode limit, one entry per mode (conjugate pairs
    /// merged; `study` binary only; [`modes`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modes: Option<Vec<ModeResult>>,
    /// Number of modes of the case (rows of the full mode table, `modes.csv`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mode_count: Option<usize>,
}

/// The computed speed pole of a row against its closed form from quasi-static
/// snapshots of the nonlinear model.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpeedModeCheck {
    /// The computed pole: the free rotation value of largest magnitude [1/s].
    pub pole: f64,
    /// The closed form and its ingredients.
    pub closed_form: crate::analysis::SpeedMode,
    /// |pole − closed form| / |closed form|; `None` where the closed form is 0.
    pub relative_deviation: Option<f64>,
}

/// A row (one case at one sweep value) or a sweep curve that failed; the study's
/// other rows are still written (`results.json`: the `failed` array).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FailedRow {
    /// Position of the row in the study's row order (case-major, then sweep order);
    /// `null` for a sweep curve (its crossing search or line fit).
    pub row: Option<usize>,
    /// Index of the case in the study file.
    pub case: usize,
    pub subcase: String,
    /// The sweep value of the row (sweeps only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SweepPoint>,
    /// The study field that most likely controls the failure.
    pub field: Option<&'static str>,
    /// What went wrong, naming the case, the field and the cause.
    pub error: String,
}

/// The swept parameter and its value at one row.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepPoint {
    /// The `sweep.parameter` name (e.g. "speed-rpm").
    pub parameter: String,
    /// Its value, in the parameter's unit.
    pub value: f64,
}

/// One Q(Ω) experiment: the computed pole against its closed forms.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TorquePole {
    /// dQ/dΩ [N·m·s/rad].
    pub slope: f64,
    /// Rotor speed [rad/s].
    pub speed: f64,
    pub loads: String,
    /// Computed pole [1/s] (real part; imaginary part below).
    pub pole: f64,
    pub pole_imag: f64,
    /// (dQ/dΩ)/J with J = φᵀMφ [1/s] (the hub torque law's slope only).
    pub closed_form: f64,
    /// Relative deviation from `closed_form`; `None` where that is zero (no slope).
    pub relative_deviation: Option<f64>,
    /// First-order quasi-static pole Q_Ω/(H_Ω − Q_Ω̇) ([`crate::analysis::SpeedMode`]) [1/s].
    pub first_order: f64,
    pub first_order_deviation: f64,
    /// The cubic's root ([`crate::analysis::SpeedMode::pole`]) [1/s].
    pub quasi_static: f64,
    pub quasi_static_deviation: f64,
    /// Ω dJ/dΩ / J: how much the deformation's growth with speed adds to the inertia.
    pub inertia_growth: f64,
    /// −Q_Ω̇/J: how much the loads' torque under the blades' lag adds to the inertia.
    pub lag_inertia: f64,
}
