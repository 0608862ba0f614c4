//! Time integration of the *nonlinear* model — the same bodies, corotational beams,
//! joints with Lagrange multipliers, loads and hub torque law that the eigenanalysis
//! linearizes — and the perturbation experiments that measure eigenvalues from it.
//!
//! # The scheme
//! The Lie-group generalized-α method (Chung & Hulbert 1993; Arnold & Brüls 2007;
//! Brüls & Cardona 2010) for the index-3 DAE of [`equations`]:
//!
//! ```text
//! q_{n+1} = q_n ∘ exp(h Δq_n),        Δq_n = v_n + h(½ − β) a_n + h β a_{n+1}
//! v_{n+1} = v_n + h(1 − γ) a_n + h γ a_{n+1}
//! (1 − α_m) a_{n+1} + α_m a_n = (1 − α_f) v̇_{n+1} + α_f v̇_n
//! r(q_{n+1}, v_{n+1}, v̇_{n+1}, γ_{n+1}) = 0,      C(q_{n+1}) = 0
//! ```
//! `q` is the configuration (absolute poses; rotations are updated as
//! `R ← R exp(δθ̃)` on SO(3), never added as vectors), `v` the left-trivialized
//! velocities (angular velocities in body-local components), `a` the scheme's
//! pseudo-acceleration, `γ` the joint multipliers. The equations of motion and the
//! constraints hold exactly (to the Newton tolerance) at every step: position-level
//! constraints do not drift; the velocity-level constraint `(C_qB)v = 0` is satisfied
//! only to O(h²) and stays bounded.
//!
//! Parameters: the spectral radius at infinity ρ∞ ∈ [0, 1] ([`scheme`]) sets
//! `α_m = (2ρ∞ − 1)/(ρ∞ + 1)`, `α_f = ρ∞/(ρ∞ + 1)`, `γ = ½ + α_f − α_m`,
//! `β = ¼(γ + ½)²`. ρ∞ = 1 is the trapezoidal rule (no numerical dissipation:
//! energy is conserved up to a bounded O(h²) oscillation on conservative models);
//! ρ∞ < 1 damps the unresolved high-frequency modes (the stiff axial and torsional
//! beam modes, ~10⁴ rad/s) while leaving the resolved ones almost untouched
//! (algorithmic damping O((ωh)³)). Default ρ∞ = 0.9.
//!
//! Order: second order in h for positions and velocities (Arnold & Brüls 2007 show
//! global O(h²) convergence of the index-3 variant for q, v and, with perturbed
//! starting values, also for v̇ and γ; with the plain start a = v̇(0) used here the
//! multipliers carry an O(h) transient that ρ∞ < 1 damps out). The tests measure
//! the order on closed forms (`tests/integrate_*.rs`).
//!
//! # Frames of the measured signals
//! The eigenanalysis works in the rotating floating frame: its spectra are those of
//! perturbations relative to the steadily spinning rotor. The experiments
//! ([`experiment`]) measure exactly that: the rotor angle and speed relative to the
//! steady spin Ω₀ t, tip deflections in the (rotating) blade frame, angular
//! velocities in body-local components.
//!
//! # References
//! * J. Chung, G. M. Hulbert, J. Appl. Mech. 60 (1993) 371–375.
//! * M. Arnold, O. Brüls, "Convergence of the generalized-α scheme for constrained
//!   mechanical systems", Multibody Syst. Dyn. 18 (2007) 185–202.
//! * O. Brüls, A. Cardona, "On the use of Lie group time integrators in multibody
//!   dynamics", J. Comput. Nonlinear Dyn. 5 (2010) 031002.

pub mod diagnostics;
pub mod equations;
pub mod experiment;
pub mod fit;
pub mod probe;
pub mod saddle;
pub mod scheme;
pub mod stepper;

pub use equations::Equations;
pub use stepper::{consistent_start, project, DynamicState, Integrator, StepParams};

use crate::operating_point::OperatingPointError;

/// Errors of the time integration.
#[derive(Debug, thiserror::Error)]
pub enum IntegrateError {
    #[error("{0}")]
    Scheme(#[from] scheme::SchemeError),
    #[error("{field}: {rule}, got {value}")]
    Invalid {
        field: String,
        rule: String,
        value: f64,
    },
    #[error("Newton did not converge at t = {time:.6} s in {iterations} iterations: residual {residual:.3e} (relative {relative:.3e}), constraint violation {constraint:.3e}; reduce the time step")]
    NotConverged {
        time: f64,
        iterations: usize,
        residual: f64,
        relative: f64,
        constraint: f64,
    },
    #[error("singular iteration matrix at t = {time:.6} s: {detail}")]
    Singular { time: f64, detail: String },
    #[error("non-finite residual at t = {time:.6} s (the motion diverged; reduce the time step)")]
    NonFinite { time: f64 },
    #[error("consistent start: {0}")]
    InitialAccelerations(String),
    #[error("operating point: {0}")]
    OperatingPoint(#[from] OperatingPointError),
}
