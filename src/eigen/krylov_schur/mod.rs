//! Krylov–Schur shift-and-invert eigensolver for large sparse, real,
//! non-symmetric generalized eigenproblems
//!
//! ```text
//!     A x = λ E x ,        A, E ∈ ℝⁿˣⁿ sparse,  E possibly singular.
//! ```
//!
//! # Spectral transformation
//!
//! With a (real or complex) shift σ the pencil is turned into the standard
//! eigenproblem of the shift-and-invert operator
//!
//! ```text
//!     OP = (A − σE)⁻¹ E ,      OP x = θ x ,      θ = 1 / (λ − σ) ,
//!     λ = σ + 1/θ .
//! ```
//!
//! The eigenvalues λ nearest to σ become the eigenvalues θ of largest modulus,
//! which Krylov methods find first.  `A − σE` is factored **once** with faer's
//! sparse LU (a real LU when σ is real, a complex LU otherwise) and every
//! application of `OP` costs one sparse mat-vec with `E` plus one pair of
//! triangular solves.
//!
//! Infinite eigenvalues of the pencil (the null space of a singular `E`, e.g.
//! Lagrange multipliers of constrained mechanical systems with
//! `E = diag(I, M, 0)`) are mapped to θ = 0.  The start vector is the image of
//! a seeded pseudo-random vector under `OP`, which removes its components in
//! `ker E`; Ritz values with |θ| ≤ √ε · max|θ| are never selected nor
//! reported.
//!
//! # Krylov–Schur iteration
//!
//! The method maintains a Krylov decomposition
//!
//! ```text
//!     OP V_k = V_k S_k + v_{k+1} bᴴ ,     V_{k+1}ᴴ V_{k+1} = I ,
//! ```
//!
//! extends it to order `m = ncv` by Arnoldi steps with full
//! re-orthogonalisation (classical Gram–Schmidt applied twice, DGKS
//! criterion for a third pass), computes the complex Schur form
//! `S_m = Q T Qᴴ` of the Rayleigh quotient, reorders it so that the wanted
//! Ritz values (largest |θ|) lead, and truncates to `p < m` Schur vectors:
//!
//! ```text
//!     OP (V_m Q_p) = (V_m Q_p) T_p + v_{m+1} (bᴴ Q_p) .
//! ```
//!
//! Converged leading Schur vectors are *locked* (their coupling entries in
//! `b` are set to zero and they are no longer touched by the Schur
//! decomposition of the active block); unwanted Ritz values are purged by the
//! truncation.  Convergence of a Ritz pair `(θ, x)` is judged on the **true**
//! residual of the original pencil
//!
//! ```text
//!     ‖(A − λE) x‖ / ((‖A‖₁ + |λ| ‖E‖₁) ‖x‖) ≤ tol ,
//! ```
//!
//! which is first evaluated cheaply through the identity
//! `(A − λE) x = −θ⁻¹ (bᴴ z) (A − σE) v_{m+1}` and then confirmed with two
//! explicit sparse mat-vecs (for a pair about to be locked, and for every pair
//! once all pass the estimate: the confirmation that ends the iteration),
//! **and** on the Ritz residual of the operator,
//!
//! ```text
//!     ‖OP y − θ y‖ / (|θ| ‖y‖) = |bᴴ z| / (|θ| ‖z‖) ≤ 10³ · tol
//! ```
//!
//! (ARPACK's and SLEPc's relative criterion, looser by 10³). The pencil residual alone is not
//! enough: where `A − λE` is nearly singular relative to `‖A‖₁ + |λ|‖E‖₁` for
//! *every* λ of a region, any unconverged Ritz pair there passes it. On the
//! exported pencil of the flexible paper rotor at 1000 elements per blade
//! (order 36 125) an arbitrary λ = 0.5 + 10i has a normwise backward error of
//! 9e-11 < 1e-10, and the pencil test alone accepted two spurious conjugate
//! pairs near ±19.4i (operator residuals 5e-6; the true values nearest σ have
//! 1e-8 and less) — the values on which every peer "disagreed" with ours
//! (bench/README.md).
//!
//! A pair is locked only once its Schur residual is below `tol / 100`, so
//! that the deflation (zeroing its entry of `b`) cannot put a floor on the
//! residuals of the pairs that are still converging.
//!
//! A single-vector Krylov space only ever contains one direction of a
//! semi-simple multiple eigenvalue.  Once all wanted pairs have converged the
//! solver therefore locks them, restarts the active part with a fresh
//! (operator-filtered, orthogonalised) random vector and runs one more cycle;
//! only if no new Ritz value closer to σ shows up does it stop. (A half-length
//! check cycle was tried: on the flexible rotor at 300 elements per blade, whose
//! blade cluster has three conjugate pairs within 1e-3 of one another, the short
//! space's Ritz value of the third pair overshot the wanted set and the solve took
//! 26 operator applications instead of 24.)  This recovers
//! every copy of a repeated eigenvalue (e.g. symmetric rotors, identical
//! decoupled substructures).  Defective (Jordan) eigenvalues are only
//! determined to about `√(ε‖A‖)`, but their Ritz pairs have small backward
//! error and are accepted by the residual test like any other pair.
//!
//! # Real arithmetic for a real shift
//!
//! For real σ the operator is real, and the Krylov basis `V` and the
//! decomposition `(S, b)` are kept real: the small Rayleigh quotient is still
//! brought to complex Schur form for selection and convergence tests, but at
//! a restart the kept invariant subspace (never splitting a
//! complex-conjugate pair) receives a real orthonormal basis, so that the new
//! `S_p` is real and block upper triangular (locked / active) rather than
//! triangular.  This halves memory traffic and needs one real triangular
//! solve per operator application.
//!
//! # References
//!
//! G. W. Stewart, *A Krylov–Schur algorithm for large eigenproblems*,
//! SIAM J. Matrix Anal. Appl. 23(3), 601–614, 2001.

mod arnoldi;
mod iteration;
mod operator;
mod restart;
mod scalar;
mod schur;
#[cfg(test)]
mod tests;

pub use operator::ShiftInvertOperator;
pub use scalar::Complex64;

use arnoldi::Krylov;
use faer::sparse::{SparseColMat, SparseColMatRef};
use faer::Mat;
use operator::{norm1, spmv};
use scalar::{norm2_t, Field, SplitMix64, C, ZERO};

/// Ritz values with `|θ| <= THETA_FLOOR * max|θ|` are treated as images of
/// infinite eigenvalues and are never selected (`√ε`).
const THETA_FLOOR: f64 = 1.4901161193847656e-8;

/// A converged pair is locked (its coupling to the residual vector is set to
/// zero) once its Schur residual is below `LOCK_FACTOR * tol`.
const LOCK_FACTOR: f64 = 1e-2;

/// A Ritz pair converges only when its operator residual
/// `‖OP y − θy‖ / (|θ| ‖y‖)` is at most `OP_TOL_FACTOR * tol` (besides its pencil
/// residual `≤ tol`). Spurious pairs that pass the pencil test on badly scaled
/// pencils have operator residuals ≥ 2e-6 (bench/README.md); true ones reach the
/// pencil tolerance with ≤ 2e-8. Requiring `≤ tol` itself cost accuracy on
/// near-double pairs (tests/elastodyn_dofs.rs).
const OP_TOL_FACTOR: f64 = 1e3;

/// DGKS constant: a Gram–Schmidt pass that keeps more than this fraction of
/// the norm leaves a vector orthogonal to working precision.
const DGKS: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// Row-block height used when the basis is multiplied in place by the small
/// Schur vector matrix at a restart.
const ROW_BLOCK: usize = 2048;

/// Parameters of [`krylov_schur`].
#[derive(Clone, Debug, PartialEq)]
pub struct KrylovSchurParams {
    /// Number of wanted eigenvalues (nearest to `shift`).
    pub nev: usize,
    /// Shift σ; the eigenvalues λ minimising |λ − σ| are computed.
    pub shift: Complex64,
    /// Maximum dimension `m` of the Krylov space.  Default
    /// `max(2·nev + 1, 20)`, capped at `n`.
    pub ncv: Option<usize>,
    /// Tolerance on the relative pencil residual
    /// `‖(A − λE)x‖ / ((‖A‖₁ + |λ|‖E‖₁)‖x‖)`.  Default `1e-10`.
    pub tol: f64,
    /// Maximum number of restarts.  Default 300.
    pub max_restarts: usize,
    /// Seed of the deterministic start-vector generator.  Default 1.
    pub seed: u64,
}

impl Default for KrylovSchurParams {
    fn default() -> Self {
        Self {
            nev: 6,
            shift: ZERO,
            ncv: None,
            tol: 1e-10,
            max_restarts: 300,
            seed: 1,
        }
    }
}

/// Converged eigenpairs returned by [`krylov_schur`], sorted by `|λ − σ|`
/// ascending.
#[derive(Clone, Debug)]
pub struct KrylovSchurResult {
    /// Eigenvalues λ of the pencil `(A, E)`.
    pub eigenvalues: Vec<Complex64>,
    /// Right eigenvectors (length `n`, unit 2-norm, largest entry real
    /// positive).
    pub vectors: Vec<Vec<Complex64>>,
    /// `‖(A − λE)x‖ / ((‖A‖₁ + |λ| ‖E‖₁) ‖x‖)` for every pair.
    pub residuals: Vec<f64>,
    /// Number of restarts performed.
    pub restarts: usize,
    /// Number of applications of `OP = (A − σE)⁻¹E` (= sparse LU solves).
    pub operator_applications: usize,
}

/// Errors of [`krylov_schur`].
#[derive(thiserror::Error, Debug)]
pub enum KrylovSchurError {
    /// `A − σE` is (numerically) singular: σ is an eigenvalue, or the pencil
    /// is singular.
    #[error("shift {shift} makes A - sigma*E singular: {detail}")]
    SingularShift {
        /// The offending shift.
        shift: Complex64,
        /// What was detected.
        detail: String,
    },
    /// Not all wanted eigenpairs reached the tolerance within `max_restarts`.
    #[error(
        "Krylov-Schur did not converge: {converged} of {wanted} eigenpairs reached the \
         tolerance, worst residual {max_residual:e}"
    )]
    NotConverged {
        /// Number of wanted pairs that converged.
        converged: usize,
        /// Number of wanted pairs (`nev`).
        wanted: usize,
        /// Smallest value (over all restarts) of the largest residual of the
        /// wanted Ritz pairs.
        max_residual: f64,
    },
    /// Inconsistent dimensions, non-finite data or parameters.
    #[error("invalid input: {what}")]
    InvalidInput {
        /// Description of the problem.
        what: String,
    },
    /// The sparse LU factorisation failed for a reason other than
    /// singularity (e.g. out of memory).
    #[error("sparse LU factorisation failed: {detail}")]
    Factorization {
        /// faer's error message.
        detail: String,
    },
    /// The dense QR algorithm on the small Rayleigh quotient did not
    /// converge.
    #[error("dense Schur decomposition of the {size}x{size} Rayleigh quotient did not converge")]
    DenseSchur {
        /// Order of the Rayleigh quotient.
        size: usize,
    },
}

/// Computes the `nev` eigenvalues of the real sparse pencil `A x = λ E x`
/// nearest to the shift σ (`params.shift`), with right eigenvectors, by the
/// Krylov–Schur method applied to `OP = (A − σE)⁻¹E`, `θ = 1/(λ − σ)`.
///
/// `E` may be singular; infinite eigenvalues are never returned.  The
/// results are sorted by `|λ − σ|` ascending and every returned pair
/// satisfies `‖(A − λE)x‖ / ((‖A‖₁ + |λ|‖E‖₁)‖x‖) ≤ tol`.  For a real σ the
/// Krylov basis is kept real (real LU, real Gram–Schmidt), for a complex σ
/// everything is complex.
///
/// # Errors
/// * [`KrylovSchurError::InvalidInput`] for inconsistent dimensions,
///   non-finite data, `nev == 0`, `nev >= n` or a too small `ncv`;
/// * [`KrylovSchurError::SingularShift`] if `A − σE` is (numerically)
///   singular;
/// * [`KrylovSchurError::NotConverged`] if the wanted pairs did not all
///   converge within `max_restarts` restarts.
///
/// # References
/// G. W. Stewart, *A Krylov–Schur algorithm for large eigenproblems*,
/// SIAM J. Matrix Anal. Appl. 23(3), 601–614, 2001.
pub fn krylov_schur(
    a: &SparseColMat<usize, f64>,
    e: &SparseColMat<usize, f64>,
    params: &KrylovSchurParams,
) -> Result<KrylovSchurResult, KrylovSchurError> {
    let (m, norm_a, norm_e) = validate(a.as_ref(), e.as_ref(), params)?;
    let op = ShiftInvertOperator::new(a.as_ref(), e.as_ref(), params.shift)?;
    dispatch(a.as_ref(), e.as_ref(), op, m, norm_a, norm_e, params).0
}

/// [`krylov_schur`] with the operator `op` already factored, which is handed back
/// for further solves: the left eigenvectors of a two-sided method run on
/// `(Aᵀ, Eᵀ)` with [`ShiftInvertOperator::into_transposed`] (the same LU solved
/// transposed), and a second solve at the same shift skips the factorization.
///
/// `op` must be the operator of `(a, e)` at `params.shift`: built by
/// [`ShiftInvertOperator::new`] from `a`, `e`, or the transpose of the operator of
/// `(aᵀ, eᵀ)`. Same results and errors as [`krylov_schur`] on `(a, e)`, plus
/// [`KrylovSchurError::InvalidInput`] if the operator's order or shift differ.
pub fn krylov_schur_with_operator<'a>(
    a: SparseColMatRef<'a, usize, f64>,
    e: SparseColMatRef<'a, usize, f64>,
    op: ShiftInvertOperator<'a>,
    params: &KrylovSchurParams,
) -> (
    Result<KrylovSchurResult, KrylovSchurError>,
    ShiftInvertOperator<'a>,
) {
    let checked = validate(a, e, params).and_then(|v| {
        if op.dim() != a.nrows() || op.shift() != params.shift {
            Err(KrylovSchurError::InvalidInput {
                what: format!(
                    "the operator (order {}, shift {}) is not that of the pencil (order {}) at shift {}",
                    op.dim(),
                    op.shift(),
                    a.nrows(),
                    params.shift
                ),
            })
        } else {
            Ok(v)
        }
    });
    match checked {
        Ok((m, norm_a, norm_e)) => dispatch(a, e, op, m, norm_a, norm_e, params),
        Err(err) => (Err(err), op),
    }
}

/// Checks `(a, e, params)` as [`krylov_schur`] does and factors the operator
/// `(A − σE)⁻¹E` at `params.shift`, for [`krylov_schur_with_operator`].
///
/// # Errors
/// As [`krylov_schur`] before its iteration: [`KrylovSchurError::InvalidInput`],
/// [`KrylovSchurError::SingularShift`] (structurally singular `A − σE`),
/// [`KrylovSchurError::Factorization`].
pub fn shift_invert_operator<'a>(
    a: SparseColMatRef<'a, usize, f64>,
    e: SparseColMatRef<'a, usize, f64>,
    params: &KrylovSchurParams,
) -> Result<ShiftInvertOperator<'a>, KrylovSchurError> {
    validate(a, e, params)?;
    ShiftInvertOperator::new(a, e, params.shift)
}

/// Checks the input of [`krylov_schur`]; returns `(ncv, ‖A‖₁, ‖E‖₁)`.
fn validate(
    a: SparseColMatRef<'_, usize, f64>,
    e: SparseColMatRef<'_, usize, f64>,
    params: &KrylovSchurParams,
) -> Result<(usize, f64, f64), KrylovSchurError> {
    let invalid = |what: String| Err(KrylovSchurError::InvalidInput { what });
    let n = a.nrows();
    if a.ncols() != n || e.nrows() != n || e.ncols() != n {
        return invalid(format!(
            "A is {}x{}, E is {}x{}: both must be square of the same order",
            a.nrows(),
            a.ncols(),
            e.nrows(),
            e.ncols()
        ));
    }
    let nev = params.nev;
    if nev == 0 || nev >= n {
        return invalid(format!("nev = {nev} must satisfy 1 <= nev < n = {n}"));
    }
    let m = params.ncv.unwrap_or((2 * nev + 1).max(20)).min(n);
    if m < nev + 1 {
        return invalid(format!(
            "ncv = {m} (capped at n = {n}) must be at least nev + 1 = {}",
            nev + 1
        ));
    }
    if !(params.tol > 0.0 && params.tol.is_finite()) {
        return invalid(format!("tol = {} must be positive and finite", params.tol));
    }
    let sigma = params.shift;
    if !(sigma.re.is_finite() && sigma.im.is_finite()) {
        return invalid(format!("shift {sigma} is not finite"));
    }
    let values = |m: SparseColMatRef<'_, usize, f64>| {
        (0..m.ncols()).all(|j| m.val_of_col(j).iter().all(|v| v.is_finite()))
    };
    if !(values(a) && values(e)) {
        return invalid("A or E has non-finite entries".into());
    }
    let norm_a = norm1(a);
    let norm_e = norm1(e);
    if norm_e == 0.0 {
        return invalid("E = 0: the pencil has no finite eigenvalues".into());
    }
    Ok((m, norm_a, norm_e))
}

/// Real or complex basis, as the operator's factorization.
fn dispatch<'a>(
    a: SparseColMatRef<'a, usize, f64>,
    e: SparseColMatRef<'a, usize, f64>,
    op: ShiftInvertOperator<'a>,
    m: usize,
    norm_a: f64,
    norm_e: f64,
    params: &KrylovSchurParams,
) -> (
    Result<KrylovSchurResult, KrylovSchurError>,
    ShiftInvertOperator<'a>,
) {
    if op.is_real() {
        solve_with::<f64>(a, e, op, m, norm_a, norm_e, params)
    } else {
        solve_with::<C>(a, e, op, m, norm_a, norm_e, params)
    }
}

fn solve_with<'a, T: Field>(
    a: SparseColMatRef<'a, usize, f64>,
    e: SparseColMatRef<'a, usize, f64>,
    op: ShiftInvertOperator<'a>,
    m: usize,
    norm_a: f64,
    norm_e: f64,
    params: &KrylovSchurParams,
) -> (
    Result<KrylovSchurResult, KrylovSchurError>,
    ShiftInvertOperator<'a>,
) {
    let n = a.nrows();
    let zero = T::from_f64(0.0);
    let mut ks = Krylov::<T> {
        a,
        e,
        op,
        n,
        m,
        sigma: params.shift,
        norm_a,
        norm_e,
        v: Mat::zeros(n, m + 1),
        h: Mat::zeros(m + 1, m),
        w: vec![zero; n],
        coef: Mat::zeros(m + 1, 1),
        gs: Mat::zeros(m + 1, 1),
        block: Mat::zeros(ROW_BLOCK.min(n), m),
        r: vec![zero; n],
        ta: vec![zero; n],
        te: vec![zero; n],
        x: vec![ZERO; n],
        ax: vec![ZERO; n],
        ex: vec![ZERO; n],
        rng: SplitMix64(params.seed),
        opapps: 0,
    };

    let res = start_and_run(&mut ks, params);
    (res, ks.op)
}

/// The start vector, the condition estimate of `A − σE` and the iteration.
fn start_and_run<T: Field>(
    ks: &mut Krylov<'_, T>,
    params: &KrylovSchurParams,
) -> Result<KrylovSchurResult, KrylovSchurError> {
    let (sigma, norm_a, norm_e) = (ks.sigma, ks.norm_a, ks.norm_e);
    // start vector v₀ = OP r / ‖OP r‖ (purges ker E); the same solve gives a
    // one-sided estimate of cond₁(A − σE)
    for ri in ks.r.iter_mut() {
        *ri = T::from_f64(ks.rng.next_signed());
    }
    spmv(ks.e, &ks.r, &mut ks.te);
    let er_norm1: f64 = ks.te.iter().map(|v| v.abs2().sqrt()).sum();
    T::op_apply(&mut ks.op, &ks.r, &mut ks.w);
    ks.opapps += 1;
    if !ks.w.iter().all(|v| v.finite()) {
        return Err(ks.op_error());
    }
    let y_norm1: f64 = ks.w.iter().map(|v| v.abs2().sqrt()).sum();
    if er_norm1 > 0.0 {
        let cond = y_norm1 * (norm_a + sigma.norm() * norm_e) / er_norm1;
        if cond > 0.25 / f64::EPSILON {
            return Err(KrylovSchurError::SingularShift {
                shift: sigma,
                detail: format!("estimated condition number of A - sigma*E is {cond:.3e}"),
            });
        }
    }
    let nw = norm2_t(&ks.w);
    if nw > 0.0 {
        ks.set_col_scaled(0, 1.0 / nw);
    }
    ks.run(params)
}
