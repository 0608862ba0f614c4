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
//! A pair is locked only once its Schur residual is below `tol / 100`, so
//! that the deflation (zeroing its entry of `b`) cannot put a floor on the
//! residuals of the pairs that are still converging.
//!
//! which is first evaluated cheaply through the identity
//! `(A − λE) x = −θ⁻¹ (bᴴ z) (A − σE) v_{m+1}` and then confirmed with two
//! explicit sparse mat-vecs.
//!
//! A single-vector Krylov space only ever contains one direction of a
//! semi-simple multiple eigenvalue.  Once all wanted pairs have converged the
//! solver therefore locks them, restarts the active part with a fresh
//! (operator-filtered, orthogonalised) random vector and runs one more cycle;
//! only if no new Ritz value closer to σ shows up does it stop.  This recovers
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

use crate::linalg::sparse_lu::{SparseLu, SparseLuError};
use faer::linalg::matmul::matmul;
use faer::sparse::{SparseColMat, SparseColMatRef, Triplet};
use faer::{Accum, Mat, MatMut, MatRef, Par};
pub use num_complex::Complex64;

type C = Complex64;
const ZERO: C = C::new(0.0, 0.0);
const ONE: C = C::new(1.0, 0.0);

/// Ritz values with `|θ| <= THETA_FLOOR * max|θ|` are treated as images of
/// infinite eigenvalues and are never selected (`√ε`).
const THETA_FLOOR: f64 = 1.4901161193847656e-8;

/// A converged pair is locked (its coupling to the residual vector is set to
/// zero) once its Schur residual is below `LOCK_FACTOR * tol`.
const LOCK_FACTOR: f64 = 1e-2;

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

// ---------------------------------------------------------------------------
// Shift-and-invert operator
// ---------------------------------------------------------------------------

enum Factor {
    Real(SparseLu<f64>),
    Complex(SparseLu<C>),
}

/// The shift-and-invert operator `OP = (A − σE)⁻¹ E` with `A − σE` factored
/// once by faer's sparse LU.
///
/// For real σ a real LU is used and complex right-hand sides are solved as
/// two real columns; for complex σ the shifted matrix is assembled and
/// factored in complex arithmetic.
pub struct ShiftInvertOperator<'a> {
    e: SparseColMatRef<'a, usize, f64>,
    sigma: C,
    factor: Factor,
    rhs_real: Mat<f64>,
}

impl<'a> ShiftInvertOperator<'a> {
    /// Assembles `A − σE` and computes its sparse LU factorisation.
    pub fn new(
        a: SparseColMatRef<'a, usize, f64>,
        e: SparseColMatRef<'a, usize, f64>,
        sigma: Complex64,
    ) -> Result<Self, KrylovSchurError> {
        let n = a.nrows();
        if a.ncols() != n || e.nrows() != n || e.ncols() != n {
            return Err(KrylovSchurError::InvalidInput {
                what: format!(
                    "A is {}x{}, E is {}x{}: both must be square of the same order",
                    a.nrows(),
                    a.ncols(),
                    e.nrows(),
                    e.ncols()
                ),
            });
        }
        let map_err = |err: SparseLuError| match err {
            SparseLuError::StructurallySingular(index) => KrylovSchurError::SingularShift {
                shift: sigma,
                detail: format!("structurally singular at pivot {index}"),
            },
            other => KrylovSchurError::Factorization {
                detail: other.to_string(),
            },
        };
        // SparseLu: faer's sparse LU, bordered by dense rows/columns (the hub of a
        // floating-frame rotor), which would otherwise make the factor dense
        let factor = if sigma.im == 0.0 {
            let s = sigma.re;
            let k = assemble_shifted(a, e, |v| v, |v| -s * v, s != 0.0)?;
            Factor::Real(SparseLu::new(k.as_ref()).map_err(map_err)?)
        } else {
            let k = assemble_shifted(a, e, |v| C::new(v, 0.0), |v| -sigma * v, true)?;
            Factor::Complex(SparseLu::new(k.as_ref()).map_err(map_err)?)
        };
        let rhs_real = match factor {
            Factor::Real(_) => Mat::zeros(n, 2),
            Factor::Complex(_) => Mat::zeros(0, 0),
        };
        Ok(Self {
            e,
            sigma,
            factor,
            rhs_real,
        })
    }

    /// Order `n` of the operator.
    pub fn dim(&self) -> usize {
        self.e.nrows()
    }

    /// The shift σ.
    pub fn shift(&self) -> Complex64 {
        self.sigma
    }

    /// `true` if a real LU factorisation is used (σ real).
    pub fn is_real(&self) -> bool {
        matches!(self.factor, Factor::Real(_))
    }

    /// `y ← (A − σE)⁻¹ y` in place.
    pub fn solve_in_place(&mut self, y: &mut [Complex64]) {
        let n = self.dim();
        assert_eq!(y.len(), n);
        match &self.factor {
            Factor::Real(lu) => {
                for (i, yi) in y.iter().enumerate() {
                    self.rhs_real[(i, 0)] = yi.re;
                    self.rhs_real[(i, 1)] = yi.im;
                }
                if y.iter().all(|v| v.im == 0.0) {
                    lu.solve_in_place(self.rhs_real.as_mut().subcols_mut(0, 1));
                } else {
                    lu.solve_in_place(self.rhs_real.as_mut());
                }
                for (i, yi) in y.iter_mut().enumerate() {
                    *yi = C::new(self.rhs_real[(i, 0)], self.rhs_real[(i, 1)]);
                }
            }
            Factor::Complex(lu) => {
                lu.solve_in_place(MatMut::from_column_major_slice_mut(y, n, 1));
            }
        }
    }

    /// `y ← OP x = (A − σE)⁻¹ E x`.
    pub fn apply(&mut self, x: &[Complex64], y: &mut [Complex64]) {
        spmv(self.e, x, y);
        self.solve_in_place(y);
    }

    /// `y ← (A − σE)⁻¹ y` in place for a real `y`.
    ///
    /// # Panics
    /// If σ is not real.
    pub fn solve_in_place_real(&mut self, y: &mut [f64]) {
        let n = self.dim();
        assert_eq!(y.len(), n);
        match &self.factor {
            Factor::Real(lu) => lu.solve_in_place(MatMut::from_column_major_slice_mut(y, n, 1)),
            Factor::Complex(_) => panic!("solve_in_place_real requires a real shift"),
        }
    }

    /// `y ← OP x` for a real `x` (real σ only, see
    /// [`Self::solve_in_place_real`]).
    pub fn apply_real(&mut self, x: &[f64], y: &mut [f64]) {
        spmv(self.e, x, y);
        self.solve_in_place_real(y);
    }
}

/// Builds `A + f(E)` entrywise (duplicates are summed by faer).
fn assemble_shifted<T, FA, FE>(
    a: SparseColMatRef<'_, usize, f64>,
    e: SparseColMatRef<'_, usize, f64>,
    fa: FA,
    fe: FE,
    with_e: bool,
) -> Result<SparseColMat<usize, T>, KrylovSchurError>
where
    T: faer::traits::ComplexField,
    FA: Fn(f64) -> T,
    FE: Fn(f64) -> T,
{
    let n = a.nrows();
    let cap = a.compute_nnz() + if with_e { e.compute_nnz() } else { 0 };
    let mut trip = Vec::with_capacity(cap);
    for j in 0..n {
        for (&i, &v) in a.row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
            trip.push(Triplet::new(i, j, fa(v)));
        }
        if with_e {
            for (&i, &v) in e.row_idx_of_col_raw(j).iter().zip(e.val_of_col(j)) {
                trip.push(Triplet::new(i, j, fe(v)));
            }
        }
    }
    SparseColMat::try_new_from_triplets(n, n, &trip).map_err(|err| {
        KrylovSchurError::Factorization {
            detail: format!("assembling A - sigma*E: {err:?}"),
        }
    })
}

/// `y = A x` for a real sparse `A`.
fn spmv<T: Field>(a: SparseColMatRef<'_, usize, f64>, x: &[T], y: &mut [T]) {
    let zero = T::from_f64(0.0);
    y.fill(zero);
    for (j, &xj) in x.iter().enumerate().take(a.ncols()) {
        if xj == zero {
            continue;
        }
        for (&i, &v) in a.row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
            y[i] += xj.scale(v);
        }
    }
}

/// `‖A‖₁ = max_j Σ_i |a_ij|`.
fn norm1(a: SparseColMatRef<'_, usize, f64>) -> f64 {
    (0..a.ncols())
        .map(|j| a.val_of_col(j).iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

fn norm2(x: &[C]) -> f64 {
    x.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt()
}

/// SplitMix64 pseudo-random generator (deterministic start vectors).
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[-1, 1)`.
    fn next_signed(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (2.0 / (1u64 << 53) as f64) - 1.0
    }
}

// ---------------------------------------------------------------------------
// Small dense complex Schur machinery (Rayleigh quotient of order ≤ ncv)
// ---------------------------------------------------------------------------

fn abs1(z: C) -> f64 {
    z.re.abs() + z.im.abs()
}

/// Complex plane rotation `G = [c s; −s̄ c]` with `G [f; g] = [r; 0]`,
/// `c` real.
fn givens(f: C, g: C) -> (f64, C, C) {
    if g == ZERO {
        return (1.0, ZERO, f);
    }
    if f == ZERO {
        let ga = g.norm();
        return (0.0, g.conj() / ga, C::new(ga, 0.0));
    }
    let fa = f.norm();
    let ga = g.norm();
    let nrm = fa.hypot(ga);
    let phase = f / fa;
    (fa / nrm, phase * g.conj() / nrm, phase * nrm)
}

/// Rows `i`, `k` of `m` (columns `cols`) ← `G` applied from the left.
fn rot_rows(m: &mut Mat<C>, i: usize, k: usize, cols: std::ops::Range<usize>, c: f64, s: C) {
    for j in cols {
        let x = m[(i, j)];
        let y = m[(k, j)];
        m[(i, j)] = x * c + s * y;
        m[(k, j)] = y * c - s.conj() * x;
    }
}

/// Columns `i`, `k` of `m` (rows `rows`) ← multiplied from the right by `Gᴴ`.
fn rot_cols(m: &mut Mat<C>, i: usize, k: usize, rows: std::ops::Range<usize>, c: f64, s: C) {
    for r in rows {
        let x = m[(r, i)];
        let y = m[(r, k)];
        m[(r, i)] = x * c + y * s.conj();
        m[(r, k)] = y * c - x * s;
    }
}

/// Householder reduction `A ← Hᴴ A H` to upper Hessenberg form, `Z ← Z H`.
fn hessenberg_reduce(a: &mut Mat<C>, z: &mut Mat<C>) {
    let n = a.nrows();
    if n < 3 {
        return;
    }
    let mut v = vec![ZERO; n];
    for c in 0..n - 2 {
        let len = n - c - 1;
        let tail: f64 = (c + 2..n).map(|i| a[(i, c)].norm_sqr()).sum();
        if tail == 0.0 {
            continue;
        }
        let alpha = a[(c + 1, c)];
        let xnorm = (alpha.norm_sqr() + tail).sqrt();
        let phase = if alpha == ZERO {
            ONE
        } else {
            alpha / alpha.norm()
        };
        let beta = -phase * xnorm;
        v[0] = alpha - beta;
        for i in c + 2..n {
            v[i - c - 1] = a[(i, c)];
        }
        let tau = 2.0 / v[..len].iter().map(|x| x.norm_sqr()).sum::<f64>();
        for j in c..n {
            let mut s = ZERO;
            for (i, vi) in v[..len].iter().enumerate() {
                s += vi.conj() * a[(c + 1 + i, j)];
            }
            s *= tau;
            for (i, vi) in v[..len].iter().enumerate() {
                a[(c + 1 + i, j)] -= vi * s;
            }
        }
        for m in [&mut *a, &mut *z] {
            for r in 0..n {
                let mut s = ZERO;
                for (i, vi) in v[..len].iter().enumerate() {
                    s += m[(r, c + 1 + i)] * vi;
                }
                s *= tau;
                for (i, vi) in v[..len].iter().enumerate() {
                    m[(r, c + 1 + i)] -= s * vi.conj();
                }
            }
        }
        a[(c + 1, c)] = beta;
        for i in c + 2..n {
            a[(i, c)] = ZERO;
        }
    }
}

/// Eigenvalue of `[a b; c d]` closest to `d` (Wilkinson shift).
fn wilkinson(a: C, b: C, c: C, d: C) -> C {
    let p = (a - d) * 0.5;
    let bc = b * c;
    let mut sq = (p * p + bc).sqrt();
    if (p + sq).norm() < (p - sq).norm() {
        sq = -sq;
    }
    let den = p + sq;
    if den == ZERO {
        d
    } else {
        d - bc / den
    }
}

/// Single-shift complex QR algorithm on an upper Hessenberg matrix: on
/// return `h` is upper triangular (the Schur form) and `z ← z Q`.
/// Returns `false` if the iteration did not converge.
fn hessenberg_qr(h: &mut Mat<C>, z: &mut Mat<C>) -> bool {
    let n = h.nrows();
    let eps = f64::EPSILON;
    let mut hnorm = 0.0f64;
    for j in 0..n {
        for i in 0..n {
            hnorm = hnorm.max(abs1(h[(i, j)]));
        }
    }
    if hnorm == 0.0 {
        return true;
    }
    let max_total = 60 * n.max(10);
    let mut total = 0usize;
    let mut its = 0usize;
    let mut ihi = n;
    while ihi > 0 {
        let mut lo = ihi - 1;
        while lo > 0 {
            let sub = abs1(h[(lo, lo - 1)]);
            let mut s = abs1(h[(lo - 1, lo - 1)]) + abs1(h[(lo, lo)]);
            if s == 0.0 {
                s = hnorm;
            }
            if sub <= eps * s {
                h[(lo, lo - 1)] = ZERO;
                break;
            }
            lo -= 1;
        }
        if lo + 1 == ihi {
            ihi -= 1;
            its = 0;
            continue;
        }
        total += 1;
        its += 1;
        if total > max_total {
            return false;
        }
        let d = h[(ihi - 1, ihi - 1)];
        let c = h[(ihi - 1, ihi - 2)];
        let mu = if its.is_multiple_of(10) {
            // exceptional shift to break stagnation
            d + C::new(0.75 * abs1(c), 0.25 * abs1(c))
        } else {
            wilkinson(h[(ihi - 2, ihi - 2)], h[(ihi - 2, ihi - 1)], c, d)
        };
        for k in lo..ihi - 1 {
            let (x, y) = if k == lo {
                (h[(lo, lo)] - mu, h[(lo + 1, lo)])
            } else {
                (h[(k, k - 1)], h[(k + 1, k - 1)])
            };
            let (cs, sn, r) = givens(x, y);
            let start = if k == lo { lo } else { k - 1 };
            rot_rows(h, k, k + 1, start..n, cs, sn);
            if k > lo {
                h[(k, k - 1)] = r;
                h[(k + 1, k - 1)] = ZERO;
            }
            rot_cols(h, k, k + 1, 0..(k + 3).min(ihi), cs, sn);
            rot_cols(z, k, k + 1, 0..n, cs, sn);
        }
    }
    for j in 0..n {
        for i in j + 1..n {
            h[(i, j)] = ZERO;
        }
    }
    true
}

/// Complex Schur form of the diagonal block `t[lo..hi, lo..hi]` of the block
/// upper triangular `t` (`t[lo..hi, 0..lo] = 0`).  The unitary factor `Z`
/// is applied to the rest of `t` (`t[0..lo, lo..hi] ← t[0..lo, lo..hi] Z`,
/// `t[lo..hi, hi..] ← Zᴴ t[lo..hi, hi..]`), to the residual row `bt` and to
/// the columns `lo..hi` of `q`.
fn schur_block(
    t: &mut Mat<C>,
    q: &mut Mat<C>,
    bt: &mut [C],
    lo: usize,
    hi: usize,
) -> Result<(), KrylovSchurError> {
    let mm = t.nrows();
    let na = hi - lo;
    if na == 0 {
        return Ok(());
    }
    let mut sa = Mat::from_fn(na, na, |i, j| t[(lo + i, lo + j)]);
    if (0..na).all(|j| (j + 1..na).all(|i| sa[(i, j)] == ZERO)) {
        return Ok(()); // already triangular
    }
    let mut za = Mat::<C>::identity(na, na);
    hessenberg_reduce(&mut sa, &mut za);
    if !hessenberg_qr(&mut sa, &mut za) {
        return Err(KrylovSchurError::DenseSchur { size: na });
    }
    for j in 0..na {
        for i in 0..na {
            t[(lo + i, lo + j)] = sa[(i, j)];
        }
    }
    if lo > 0 {
        let top = t.as_ref().get(0..lo, lo..hi) * &za;
        t.as_mut().get_mut(0..lo, lo..hi).copy_from(&top);
    }
    if hi < mm {
        let right = za.adjoint() * t.as_ref().get(lo..hi, hi..mm);
        t.as_mut().get_mut(lo..hi, hi..mm).copy_from(&right);
    }
    let brow = Mat::from_fn(1, na, |_, j| bt[lo + j]) * &za;
    for j in 0..na {
        bt[lo + j] = brow[(0, j)];
    }
    let qcols = q.as_ref().get(0..mm, lo..hi) * &za;
    q.as_mut().get_mut(0..mm, lo..hi).copy_from(&qcols);
    Ok(())
}

/// Swaps the adjacent diagonal entries `i`, `i+1` of the upper triangular
/// `t` by a unitary rotation, updating `q` and the residual row `bt`.
fn swap_adjacent(t: &mut Mat<C>, q: &mut Mat<C>, bt: &mut [C], i: usize) {
    let mm = t.nrows();
    let t11 = t[(i, i)];
    let t22 = t[(i + 1, i + 1)];
    let (c, s, _) = givens(t[(i, i + 1)], t22 - t11);
    rot_rows(t, i, i + 1, i..mm, c, s);
    rot_cols(t, i, i + 1, 0..i + 2, c, s);
    rot_cols(q, i, i + 1, 0..q.nrows(), c, s);
    let x = bt[i];
    let y = bt[i + 1];
    bt[i] = x * c + y * s.conj();
    bt[i + 1] = y * c - x * s;
    t[(i + 1, i)] = ZERO;
    t[(i, i)] = t22;
    t[(i + 1, i + 1)] = t11;
}

/// Stable insertion sort of the diagonal block `lo..hi` by |θ| descending.
fn sort_desc(t: &mut Mat<C>, q: &mut Mat<C>, bt: &mut [C], lo: usize, hi: usize) {
    for i in lo + 1..hi {
        let mut j = i;
        while j > lo && t[(j - 1, j - 1)].norm() < t[(j, j)].norm() {
            swap_adjacent(t, q, bt, j - 1);
            j -= 1;
        }
    }
}

/// Moves the flagged entries of the diagonal block `0..flags.len()` to its
/// front (stable).
fn partition_front(t: &mut Mat<C>, q: &mut Mat<C>, bt: &mut [C], flags: &mut [bool]) {
    for i in 1..flags.len() {
        let mut j = i;
        while j > 0 && flags[j] && !flags[j - 1] {
            swap_adjacent(t, q, bt, j - 1);
            flags.swap(j - 1, j);
            j -= 1;
        }
    }
}

/// Eigenvector `z` (entries `0..=i`, `z_i = 1`) of the upper triangular `t`
/// for the eigenvalue `t_ii`, by back substitution with perturbed
/// denominators (as LAPACK's `ztrevc`).
fn tri_eigvec(t: &Mat<C>, i: usize, z: &mut [C]) {
    z.fill(ZERO);
    z[i] = ONE;
    let lam = t[(i, i)];
    let smin = (f64::EPSILON * lam.norm()).max(f64::MIN_POSITIVE * 1e20);
    for r in (0..i).rev() {
        let mut s = ZERO;
        for (cidx, zc) in z.iter().enumerate().take(i + 1).skip(r + 1) {
            s += t[(r, cidx)] * zc;
        }
        let mut d = t[(r, r)] - lam;
        if d.norm() < smin {
            d = C::new(smin, 0.0);
        }
        z[r] = -s / d;
        let big = z[..=i].iter().map(|v| abs1(*v)).fold(0.0, f64::max);
        if big > 1e100 {
            for v in z[..=i].iter_mut() {
                *v /= big;
            }
        }
    }
}

/// `‖Im(Q_k Q_kᴴ)‖_max` small: the span of the first `k` columns of the
/// unitary `q` is closed under complex conjugation (it has a real basis).
fn conj_closed(q: &Mat<C>, k: usize) -> bool {
    let mm = q.nrows();
    for i in 0..mm {
        for j in 0..i {
            let mut s = 0.0;
            for c in 0..k {
                let (a, b) = (q[(i, c)], q[(j, c)]);
                s += a.im * b.re - a.re * b.im;
            }
            if s.abs() > 1e-10 {
                return false;
            }
        }
    }
    true
}

/// Real orthonormal basis `U` (`mm × p`, returned with zero imaginary parts)
/// of the conjugation-closed span of `q[:, 0..p]`, with `U[:, 0..nl]`
/// spanning `q[:, 0..nl]`.  Pivoted Gram–Schmidt on the real and imaginary
/// parts of the columns.
fn real_basis(q: &Mat<C>, nl: usize, p: usize) -> Mat<C> {
    let mm = q.nrows();
    let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(a, b)| a * b).sum::<f64>();
    let axpy = |y: &mut [f64], a: f64, x: &[f64]| {
        for (yi, xi) in y.iter_mut().zip(x) {
            *yi += a * xi;
        }
    };
    let mut basis: Vec<Vec<f64>> = Vec::with_capacity(p);
    for (lo, hi) in [(0, nl), (nl, p)] {
        let mut cands: Vec<Vec<f64>> = Vec::with_capacity(2 * (hi - lo));
        for j in lo..hi {
            cands.push((0..mm).map(|i| q[(i, j)].re).collect());
            cands.push((0..mm).map(|i| q[(i, j)].im).collect());
        }
        for c in cands.iter_mut() {
            for _ in 0..2 {
                for b in &basis {
                    let d = dot(b, c);
                    axpy(c, -d, b);
                }
            }
        }
        for _ in lo..hi {
            let imax = (0..cands.len())
                .max_by(|&x, &y| dot(&cands[x], &cands[x]).total_cmp(&dot(&cands[y], &cands[y])))
                .unwrap_or(0);
            let mut c = cands.swap_remove(imax);
            for b in &basis {
                let d = dot(b, &c);
                axpy(&mut c, -d, b);
            }
            let nc = dot(&c, &c).sqrt();
            if nc > 0.0 {
                for ci in c.iter_mut() {
                    *ci /= nc;
                }
            }
            for other in cands.iter_mut() {
                let d = dot(&c, other);
                axpy(other, -d, &c);
            }
            basis.push(c);
        }
    }
    Mat::from_fn(mm, p, |i, j| C::new(basis[j][i], 0.0))
}

// ---------------------------------------------------------------------------
// The iteration
// ---------------------------------------------------------------------------

/// Scalar of the Krylov basis: `f64` for a real shift (the operator is then
/// real and so is the basis), `Complex64` otherwise.
trait Field: crate::linalg::sparse_lu::Scalar {
    const REAL: bool;
    fn from_c(z: C) -> Self;
    fn to_c(self) -> C;
    fn scale(self, s: f64) -> Self;
    fn abs2(self) -> f64;
    fn finite(self) -> bool;
    /// `y ← OP x`.
    fn op_apply(op: &mut ShiftInvertOperator<'_>, x: &[Self], y: &mut [Self]);
    /// `x ← V y` for a complex coefficient vector `y`.
    fn combine(v: MatRef<'_, Self>, y: &[C], x: &mut [C]);
}

impl Field for f64 {
    const REAL: bool = true;
    fn from_c(z: C) -> Self {
        z.re
    }
    fn to_c(self) -> C {
        C::new(self, 0.0)
    }
    fn scale(self, s: f64) -> Self {
        self * s
    }
    fn abs2(self) -> f64 {
        self * self
    }
    fn finite(self) -> bool {
        self.is_finite()
    }
    fn op_apply(op: &mut ShiftInvertOperator<'_>, x: &[Self], y: &mut [Self]) {
        op.apply_real(x, y);
    }
    fn combine(v: MatRef<'_, Self>, y: &[C], x: &mut [C]) {
        let mm = y.len();
        let y2 = Mat::from_fn(mm, 2, |i, j| if j == 0 { y[i].re } else { y[i].im });
        let mut x2 = Mat::<f64>::zeros(v.nrows(), 2);
        matmul(
            x2.as_mut(),
            Accum::Replace,
            v,
            y2.as_ref(),
            1.0,
            faer::get_global_parallelism(),
        );
        for (i, xi) in x.iter_mut().enumerate() {
            *xi = C::new(x2[(i, 0)], x2[(i, 1)]);
        }
    }
}

impl Field for C {
    const REAL: bool = false;
    fn from_c(z: C) -> Self {
        z
    }
    fn to_c(self) -> C {
        self
    }
    fn scale(self, s: f64) -> Self {
        self * s
    }
    fn abs2(self) -> f64 {
        self.norm_sqr()
    }
    fn finite(self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }
    fn op_apply(op: &mut ShiftInvertOperator<'_>, x: &[Self], y: &mut [Self]) {
        op.apply(x, y);
    }
    fn combine(v: MatRef<'_, Self>, y: &[C], x: &mut [C]) {
        let n = v.nrows();
        matmul(
            MatMut::from_column_major_slice_mut(x, n, 1),
            Accum::Replace,
            v,
            MatRef::from_column_major_slice(y, y.len(), 1),
            ONE,
            faer::get_global_parallelism(),
        );
    }
}

fn norm2_t<T: Field>(x: &[T]) -> f64 {
    x.iter().map(|v| v.abs2()).sum::<f64>().sqrt()
}

struct Krylov<'a, T: Field> {
    a: SparseColMatRef<'a, usize, f64>,
    e: SparseColMatRef<'a, usize, f64>,
    op: ShiftInvertOperator<'a>,
    n: usize,
    m: usize,
    sigma: C,
    norm_a: f64,
    norm_e: f64,
    /// Orthonormal basis, `n × (m+1)`.
    v: Mat<T>,
    /// Krylov decomposition coefficients, `(m+1) × m`.
    h: Mat<T>,
    w: Vec<T>,
    coef: Mat<T>,
    gs: Mat<T>,
    block: Mat<T>,
    r: Vec<T>,
    ta: Vec<T>,
    te: Vec<T>,
    x: Vec<C>,
    ax: Vec<C>,
    ex: Vec<C>,
    rng: SplitMix64,
    opapps: usize,
}

impl<T: Field> Krylov<'_, T> {
    fn op_error(&self) -> KrylovSchurError {
        KrylovSchurError::SingularShift {
            shift: self.sigma,
            detail: "the solve with A - sigma*E produced non-finite values".into(),
        }
    }

    /// `w ← OP v_j`.
    fn apply_op(&mut self, j: usize) -> Result<(), KrylovSchurError> {
        T::op_apply(&mut self.op, self.v.col_as_slice(j), &mut self.w);
        self.opapps += 1;
        if self.w.iter().all(|v| v.finite()) {
            Ok(())
        } else {
            Err(self.op_error())
        }
    }

    /// Orthogonalises `w` against `v[:, 0..j]` by classical Gram–Schmidt,
    /// twice (a third and fourth pass only if the DGKS test asks for it).
    /// The coefficients are accumulated in `coef[0..j]`.  Returns the norm
    /// of `w` before and after, and whether the result is numerically
    /// orthogonal.
    fn orthogonalize(&mut self, j: usize) -> (f64, f64, bool) {
        let n = self.n;
        let norm0 = norm2_t(&self.w);
        for i in 0..j {
            self.coef[(i, 0)] = T::from_f64(0.0);
        }
        if j == 0 {
            return (norm0, norm0, true);
        }
        let par = faer::get_global_parallelism();
        let mut prev = norm0;
        let mut norm = norm0;
        let mut ok = false;
        for pass in 0..4 {
            let vj = self.v.as_ref().subcols(0, j);
            matmul(
                self.gs.as_mut().subrows_mut(0, j),
                Accum::Replace,
                vj.adjoint(),
                MatRef::from_column_major_slice(&self.w, n, 1),
                T::from_f64(1.0),
                par,
            );
            matmul(
                MatMut::from_column_major_slice_mut(&mut self.w, n, 1),
                Accum::Add,
                vj,
                self.gs.as_ref().subrows(0, j),
                T::from_f64(-1.0),
                par,
            );
            for i in 0..j {
                let g = self.gs[(i, 0)];
                self.coef[(i, 0)] += g;
            }
            norm = norm2_t(&self.w);
            if pass >= 1 && norm > DGKS * prev {
                ok = true;
                break;
            }
            prev = norm;
        }
        (norm0, norm, ok)
    }

    fn set_col_scaled(&mut self, j: usize, scale: f64) {
        let col = self.v.col_as_slice_mut(j);
        for (dst, src) in col.iter_mut().zip(&self.w) {
            *dst = src.scale(scale);
        }
    }

    fn zero_col(&mut self, j: usize) {
        self.v.col_as_slice_mut(j).fill(T::from_f64(0.0));
    }

    /// Puts a fresh unit vector `OP r` (r pseudo-random), orthogonal to
    /// `v[:, 0..j]`, into column `j`.  Returns `false` if the range of `OP`
    /// appears exhausted.
    fn fresh_vector(&mut self, j: usize) -> Result<bool, KrylovSchurError> {
        for _ in 0..3 {
            for ri in self.r.iter_mut() {
                *ri = T::from_f64(self.rng.next_signed());
            }
            T::op_apply(&mut self.op, &self.r, &mut self.w);
            self.opapps += 1;
            if !self.w.iter().all(|v| v.finite()) {
                return Err(self.op_error());
            }
            let (n0, n1, ok) = self.orthogonalize(j);
            if ok && n0 > 0.0 && n1 > 1e-10 * n0 {
                self.set_col_scaled(j, 1.0 / n1);
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// Arnoldi expansion of the Krylov decomposition from order `k` to `m`.
    /// Returns the order reached (smaller than `m` only if no new direction
    /// could be found).
    fn expand(&mut self, k: usize) -> Result<usize, KrylovSchurError> {
        if k == self.m {
            return Ok(k);
        }
        if norm2_t(self.v.col_as_slice(k)) < 0.5 && !self.fresh_vector(k)? {
            self.zero_col(k);
            return Ok(k);
        }
        for j in k..self.m {
            self.apply_op(j)?;
            let (n0, beta, ok) = self.orthogonalize(j + 1);
            for i in 0..=j {
                self.h[(i, j)] = self.coef[(i, 0)];
            }
            let floor = 100.0 * f64::EPSILON * ((j + 1) as f64).sqrt();
            if ok && n0 > 0.0 && beta > floor * n0 {
                self.h[(j + 1, j)] = T::from_f64(beta);
                self.set_col_scaled(j + 1, 1.0 / beta);
            } else {
                // invariant subspace: continue with a fresh direction
                self.h[(j + 1, j)] = T::from_f64(0.0);
                if j + 1 < self.m {
                    if !self.fresh_vector(j + 1)? {
                        self.zero_col(j + 1);
                        return Ok(j + 1);
                    }
                } else {
                    self.zero_col(j + 1);
                }
            }
        }
        Ok(self.m)
    }

    /// Relative pencil residual of `(λ, self.x)`.
    fn residual_of_x(&mut self, lambda: C) -> f64 {
        spmv(self.a, &self.x, &mut self.ax);
        spmv(self.e, &self.x, &mut self.ex);
        let r = self
            .ax
            .iter()
            .zip(&self.ex)
            .map(|(p, q)| (p - lambda * q).norm_sqr())
            .sum::<f64>()
            .sqrt();
        let xn = norm2(&self.x);
        r / ((self.norm_a + lambda.norm() * self.norm_e) * xn)
    }

    /// `‖(A − σE) v_mm‖`.
    fn shifted_norm_of_col(&mut self, mm: usize) -> f64 {
        spmv(self.a, self.v.col_as_slice(mm), &mut self.ta);
        spmv(self.e, self.v.col_as_slice(mm), &mut self.te);
        let s = self.sigma;
        self.ta
            .iter()
            .zip(&self.te)
            .map(|(p, q)| (p.to_c() - s * q.to_c()).norm_sqr())
            .sum::<f64>()
            .sqrt()
    }

    /// Ritz vector `x = V Q z` of the `i`-th Schur position into `self.x`.
    fn ritz_vector(&mut self, t: &Mat<C>, q: &Mat<C>, i: usize, z: &mut [C]) {
        let mm = t.nrows();
        tri_eigvec(t, i, &mut z[..mm]);
        let y: Vec<C> = (0..mm)
            .map(|r| (0..=i).map(|c| q[(r, c)] * z[c]).sum())
            .collect();
        T::combine(self.v.as_ref().subcols(0, mm), &y, &mut self.x);
    }

    /// `V[:, 0..p] ← V[:, 0..mm] Z` (in place, by row blocks) and
    /// `v_p ← v_mm`.
    fn truncate_basis(&mut self, z: MatRef<'_, T>, mm: usize, p: usize) {
        let n = self.n;
        if p > 0 {
            let mut r0 = 0;
            while r0 < n {
                let nr = ROW_BLOCK.min(n - r0);
                matmul(
                    self.block.as_mut().get_mut(0..nr, 0..p),
                    Accum::Replace,
                    self.v.as_ref().get(r0..r0 + nr, 0..mm),
                    z,
                    T::from_f64(1.0),
                    Par::Seq,
                );
                self.v
                    .as_mut()
                    .get_mut(r0..r0 + nr, 0..p)
                    .copy_from(self.block.as_ref().get(0..nr, 0..p));
                r0 += nr;
            }
        }
        if p != mm {
            for i in 0..n {
                let val = self.v[(i, mm)];
                self.v[(i, p)] = val;
            }
        }
    }

    /// Truncates the Krylov–Schur decomposition of order `mm` to the
    /// invariant subspace spanned by the first `p` Schur vectors, the first
    /// `nlock` of which are locked (zero coupling to the residual vector).
    /// In real arithmetic the subspace is given a real orthonormal basis
    /// (it must be closed under conjugation) and the new Rayleigh quotient is
    /// block upper triangular instead of triangular.
    fn restart(&mut self, t: &Mat<C>, q: &Mat<C>, bt: &[C], mm: usize, nlock: usize, p: usize) {
        let (z, sn, bn) = if T::REAL {
            let u = real_basis(q, nlock, p);
            let s = Mat::from_fn(mm, mm, |i, j| self.h[(i, j)].to_c());
            let mut sn = u.adjoint() * &s * &u;
            for j in 0..nlock {
                for i in nlock..p {
                    sn[(i, j)] = ZERO;
                }
            }
            let mut bn: Vec<C> = (0..p)
                .map(|j| (0..mm).map(|r| self.h[(mm, r)].to_c() * u[(r, j)]).sum())
                .collect();
            for b in bn.iter_mut().take(nlock) {
                *b = ZERO;
            }
            (u, sn, bn)
        } else {
            (
                q.as_ref().get(0..mm, 0..p).to_owned(),
                t.as_ref().get(0..p, 0..p).to_owned(),
                bt[..p].to_vec(),
            )
        };
        let zt = Mat::<T>::from_fn(mm, p, |i, j| T::from_c(z[(i, j)]));
        self.truncate_basis(zt.as_ref(), mm, p);
        for j in 0..self.m {
            for i in 0..=self.m {
                self.h[(i, j)] = T::from_f64(0.0);
            }
        }
        for j in 0..p {
            for i in 0..p {
                self.h[(i, j)] = T::from_c(sn[(i, j)]);
            }
            self.h[(p, j)] = T::from_c(bn[j]);
        }
    }

    /// Eigenpairs of the Schur positions `0..count`; the `nev` nearest to σ
    /// are returned.
    fn finalize(
        &mut self,
        t: &Mat<C>,
        q: &Mat<C>,
        count: usize,
        nev: usize,
        restarts: usize,
    ) -> KrylovSchurResult {
        let mut z = vec![ZERO; t.nrows()];
        let mut pos: Vec<usize> = (0..count).collect();
        pos.sort_by(|&x, &y| t[(y, y)].norm().total_cmp(&t[(x, x)].norm()));
        pos.truncate(nev);
        let mut pairs: Vec<(C, Vec<C>, f64)> = Vec::with_capacity(nev);
        for i in pos {
            let theta = t[(i, i)];
            let lambda = self.sigma + ONE / theta;
            self.ritz_vector(t, q, i, &mut z);
            let xn = norm2(&self.x);
            let imax = self
                .x
                .iter()
                .enumerate()
                .max_by(|p, q| p.1.norm().total_cmp(&q.1.norm()))
                .map(|p| p.0)
                .unwrap_or(0);
            let ph = if self.x[imax] == ZERO {
                ONE
            } else {
                self.x[imax].conj() / self.x[imax].norm()
            };
            let scale = ph / xn;
            for xi in self.x.iter_mut() {
                *xi *= scale;
            }
            let res = self.residual_of_x(lambda);
            pairs.push((lambda, self.x.clone(), res));
        }
        let sigma = self.sigma;
        pairs.sort_by(|p, q| (p.0 - sigma).norm().total_cmp(&(q.0 - sigma).norm()));
        let mut out = KrylovSchurResult {
            eigenvalues: Vec::with_capacity(nev),
            vectors: Vec::with_capacity(nev),
            residuals: Vec::with_capacity(nev),
            restarts,
            operator_applications: self.opapps,
        };
        for (l, x, r) in pairs {
            out.eigenvalues.push(l);
            out.vectors.push(x);
            out.residuals.push(r);
        }
        out
    }

    fn run(&mut self, params: &KrylovSchurParams) -> Result<KrylovSchurResult, KrylovSchurError> {
        let nev = params.nev;
        let tol = params.tol;
        let closed = |q: &Mat<C>, k: usize| !T::REAL || conj_closed(q, k);
        let mut k = 0usize;
        let mut nlock = 0usize;
        let mut restarts = 0usize;
        let mut check_pending = false;
        let mut checks = 0usize;
        let mut best_max_residual = f64::INFINITY;
        let mut z = vec![ZERO; self.m];
        loop {
            let mm = self.expand(k)?;
            let progressed = mm > k;
            let mut t = Mat::from_fn(mm, mm, |i, j| self.h[(i, j)].to_c());
            let mut bt: Vec<C> = (0..mm).map(|j| self.h[(mm, j)].to_c()).collect();
            let mut q = Mat::<C>::identity(mm, mm);
            schur_block(&mut t, &mut q, &mut bt, 0, nlock)?;
            schur_block(&mut t, &mut q, &mut bt, nlock, mm)?;

            // wanted set: the nev largest |θ| above the infinite-eigenvalue floor
            let theta_max = (0..mm).map(|i| t[(i, i)].norm()).fold(0.0, f64::max);
            let floor = THETA_FLOOR * theta_max;
            let mut order: Vec<usize> = (0..mm).filter(|&i| t[(i, i)].norm() > floor).collect();
            order.sort_by(|&x, &y| t[(y, y)].norm().total_cmp(&t[(x, x)].norm()));
            let wcount = order.len().min(nev);
            // members: everything at least as close to σ as the nev-th value
            // (ties, e.g. conjugate pairs or multiple copies, all count)
            let mut in_w = vec![false; mm];
            if wcount > 0 {
                let thr = t[(order[wcount - 1], order[wcount - 1])].norm() * (1.0 - 1e-8);
                for &i in &order {
                    in_w[i] = t[(i, i)].norm() >= thr;
                }
            }
            // unlock locked pairs that are no longer wanted
            let kept = in_w[..nlock].iter().filter(|&&f| f).count();
            if kept < nlock {
                partition_front(&mut t, &mut q, &mut bt, &mut in_w[..nlock]);
                nlock = kept;
                check_pending = false;
            }
            while nlock > 0 && !closed(&q, nlock) {
                nlock -= 1;
            }
            sort_desc(&mut t, &mut q, &mut bt, nlock, mm);
            // the wanted window: all members (locked ones first, then the
            // leading active ones); in real arithmetic never split a
            // complex-conjugate pair
            let mut wx = in_w.iter().filter(|&&f| f).count();
            while wx < mm && !closed(&q, wx) {
                wx += 1;
            }

            // convergence of the wanted, unlocked Ritz pairs
            let kv = if bt[nlock..].iter().any(|b| *b != ZERO) {
                self.shifted_norm_of_col(mm)
            } else {
                0.0
            };
            let mut resid = vec![0.0f64; wx];
            let mut schur_res = vec![0.0f64; wx];
            let mut conv = vec![false; wx];
            for c in conv.iter_mut().take(nlock.min(wx)) {
                *c = true;
            }
            for i in nlock..wx {
                let theta = t[(i, i)];
                let lambda = self.sigma + ONE / theta;
                tri_eigvec(&t, i, &mut z[..mm]);
                let zn = norm2(&z[..=i]);
                let bz: C = (0..=i).map(|r| bt[r] * z[r]).sum();
                let scale = self.norm_a + lambda.norm() * self.norm_e;
                let cheap = bz.norm() * kv / (theta.norm() * zn * scale);
                resid[i] = cheap;
                schur_res[i] = cheap;
                if cheap <= tol {
                    self.ritz_vector(&t, &q, i, &mut z);
                    let r = self.residual_of_x(lambda);
                    resid[i] = r;
                    conv[i] = r <= tol;
                }
            }
            if wcount == nev {
                let worst = resid.iter().cloned().fold(0.0, f64::max);
                best_max_residual = best_max_residual.min(worst);
            }
            // lock (deflate) the leading converged pairs whose Schur residual
            // is well below tol, so that zeroing their coupling does not
            // limit the accuracy of the others; keep the set
            // conjugation-closed
            let mut newlock = nlock;
            while newlock < wx && conv[newlock] && schur_res[newlock] <= LOCK_FACTOR * tol {
                newlock += 1;
            }
            while newlock > nlock && !closed(&q, newlock) {
                newlock -= 1;
            }
            for b in bt.iter_mut().take(newlock).skip(nlock) {
                *b = ZERO;
            }
            nlock = newlock;

            if wcount == nev && conv.iter().all(|&c| c) {
                if check_pending || restarts >= params.max_restarts || checks > nev {
                    return Ok(self.finalize(&t, &q, wx, nev, restarts));
                }
                // all wanted converged: deflate all of them and look for
                // missed copies of multiple eigenvalues with a fresh start
                // vector
                for b in bt.iter_mut().take(wx).skip(nlock) {
                    *b = ZERO;
                }
                nlock = wx;
                restarts += 1;
                self.restart(&t, &q, &bt, mm, nlock, nlock);
                if !self.fresh_vector(nlock)? {
                    self.zero_col(nlock);
                }
                check_pending = true;
                checks += 1;
                k = nlock;
                continue;
            }
            if restarts >= params.max_restarts || !progressed {
                return Err(KrylovSchurError::NotConverged {
                    converged: conv[..wcount].iter().filter(|&&c| c).count(),
                    wanted: nev,
                    max_residual: best_max_residual,
                });
            }
            restarts += 1;
            let mut p = (nlock + (mm - nlock) / 2)
                .max(wx.max(nev) + 1)
                .min(mm.saturating_sub(1))
                .max(nlock);
            // do not split a cluster of (nearly) equal |θ|
            while p > nlock && p + 1 < mm && {
                let a = t[(p - 1, p - 1)].norm();
                (a - t[(p, p)].norm()).abs() <= 1e-6 * a
            } {
                p += 1;
            }
            if !closed(&q, p) {
                let p0 = p;
                while p + 1 < mm && !closed(&q, p) {
                    p += 1;
                }
                if !closed(&q, p) {
                    p = p0;
                    while p > nlock && !closed(&q, p) {
                        p -= 1;
                    }
                }
            }
            self.restart(&t, &q, &bt, mm, nlock, p);
            k = p;
        }
    }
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
    if !a.val().iter().chain(e.val()).all(|v| v.is_finite()) {
        return invalid("A or E has non-finite entries".into());
    }
    let norm_a = norm1(a.as_ref());
    let norm_e = norm1(e.as_ref());
    if norm_e == 0.0 {
        return invalid("E = 0: the pencil has no finite eigenvalues".into());
    }
    let op = ShiftInvertOperator::new(a.as_ref(), e.as_ref(), sigma)?;
    if op.is_real() {
        solve_with::<f64>(a.as_ref(), e.as_ref(), op, m, norm_a, norm_e, params)
    } else {
        solve_with::<C>(a.as_ref(), e.as_ref(), op, m, norm_a, norm_e, params)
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
) -> Result<KrylovSchurResult, KrylovSchurError> {
    let n = a.nrows();
    let sigma = params.shift;
    let zero = T::from_f64(0.0);
    let mut ks = Krylov::<T> {
        a,
        e,
        op,
        n,
        m,
        sigma,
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

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;

    fn sparse(n: usize, trips: &[(usize, usize, f64)]) -> SparseColMat<usize, f64> {
        let t: Vec<Triplet<usize, usize, f64>> = trips
            .iter()
            .map(|&(i, j, v)| Triplet::new(i, j, v))
            .collect();
        SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
    }

    /// Finite eigenvalues of the dense pencil (A, E) via faer's QZ.
    fn dense_eigs(a: &SparseColMat<usize, f64>, e: &SparseColMat<usize, f64>) -> Vec<C> {
        let ad: Mat<f64> = a.to_dense();
        let ed: Mat<f64> = e.to_dense();
        dense_eigs_mat(&ad, &ed)
    }

    /// (The complex QZ is used: faer 0.24.4's real QZ relies on wrapping
    /// `usize` arithmetic in its aggressive early deflation and panics with
    /// overflow checks enabled.)
    fn dense_eigs_mat(ad: &Mat<f64>, ed: &Mat<f64>) -> Vec<C> {
        let n = ad.nrows();
        let ac = Mat::from_fn(n, n, |i, j| C::new(ad[(i, j)], 0.0));
        let ec = Mat::from_fn(n, n, |i, j| C::new(ed[(i, j)], 0.0));
        let ge = ac.generalized_eigen(&ec).unwrap();
        let sa = ge.S_a();
        let sb = ge.S_b();
        (0..n)
            .filter_map(|i| {
                let (al, be) = (sa[i], sb[i]);
                if be.norm() > 1e-9 * al.norm() {
                    Some(al / be)
                } else {
                    None
                }
            })
            .collect()
    }

    fn nearest(mut ev: Vec<C>, sigma: C, k: usize) -> Vec<C> {
        ev.sort_by(|p, q| (p - sigma).norm().total_cmp(&(q - sigma).norm()));
        ev.truncate(k);
        ev
    }

    /// Every computed eigenvalue must match a dense one, and the k-th
    /// distance to σ must equal the dense k-th distance.
    fn assert_agree(got: &[C], dense: &[C], sigma: C, rtol: f64) {
        let want = nearest(dense.to_vec(), sigma, got.len());
        for (k, g) in got.iter().enumerate() {
            let d = dense
                .iter()
                .map(|x| (x - g).norm())
                .fold(f64::INFINITY, f64::min);
            let s = g.norm().max(1.0);
            assert!(
                d <= rtol * s,
                "eigenvalue {g} has no dense match (distance {d:e})"
            );
            let dg = (g - sigma).norm();
            let dw = (want[k] - sigma).norm();
            assert!(
                (dg - dw).abs() <= rtol * s,
                "position {k}: |{g} - s| = {dg} but dense has {dw} ({})",
                want[k]
            );
        }
    }

    fn check_result(
        r: &KrylovSchurResult,
        a: &SparseColMat<usize, f64>,
        e: &SparseColMat<usize, f64>,
        sigma: C,
        tol: f64,
    ) {
        let na = norm1(a.as_ref());
        let ne = norm1(e.as_ref());
        let n = a.nrows();
        if std::env::var("KS_VERBOSE").is_ok() {
            eprintln!(
                "n={n} sigma={sigma} restarts={} opapps={}\n  eig={:?}\n  res={:?}",
                r.restarts, r.operator_applications, r.eigenvalues, r.residuals
            );
        }
        for ((l, x), res) in r.eigenvalues.iter().zip(&r.vectors).zip(&r.residuals) {
            assert_eq!(x.len(), n);
            assert!((norm2(x) - 1.0).abs() < 1e-12);
            let mut ax = vec![ZERO; n];
            let mut ex = vec![ZERO; n];
            spmv(a.as_ref(), x, &mut ax);
            spmv(e.as_ref(), x, &mut ex);
            let rr: f64 = ax
                .iter()
                .zip(&ex)
                .map(|(p, q)| (p - l * q).norm_sqr())
                .sum::<f64>()
                .sqrt()
                / (na + l.norm() * ne);
            assert!(
                (rr - res).abs() <= 1e-3 * rr.max(1e-300) + 1e-16,
                "{rr} vs {res}"
            );
            assert!(*res <= tol, "residual {res} > {tol}");
        }
        for w in r.eigenvalues.windows(2) {
            assert!((w[0] - sigma).norm() <= (w[1] - sigma).norm(), "not sorted");
        }
    }

    /// Second-order mass–spring chain data: (M, K, D) diagonal/tridiagonal.
    struct Chain {
        mass: Vec<f64>,
        k: Vec<(usize, usize, f64)>,
        d: Vec<(usize, usize, f64)>,
    }

    /// Chain of `nq` masses; springs between neighbours, optionally to the
    /// ground at both ends; damping `alpha M + beta K`.
    fn chain(nq: usize, grounded: bool, alpha: f64, beta: f64, seed: u64) -> Chain {
        let mut rng = SplitMix64(seed);
        let mass: Vec<f64> = (0..nq).map(|_| 1.5 + 0.5 * rng.next_signed()).collect();
        let mut kd = vec![0.0; nq];
        let mut k = Vec::new();
        for i in 0..nq - 1 {
            let s = 75.0 + 25.0 * rng.next_signed();
            kd[i] += s;
            kd[i + 1] += s;
            k.push((i, i + 1, -s));
            k.push((i + 1, i, -s));
        }
        if grounded {
            kd[0] += 60.0;
            kd[nq - 1] += 40.0;
        }
        for (i, &v) in kd.iter().enumerate() {
            k.push((i, i, v));
        }
        let mut d: Vec<(usize, usize, f64)> = k.iter().map(|&(i, j, v)| (i, j, beta * v)).collect();
        for (i, &mi) in mass.iter().enumerate() {
            d.push((i, i, alpha * mi));
        }
        Chain { mass, k, d }
    }

    /// First-order pencil of the chain (no constraint): `x = [q, v]`,
    /// `E = diag(I, M)`, `A = [[0, I], [-K, -D]]`, placed at `offset`.
    fn chain_first_order(
        c: &Chain,
        offset: usize,
        ta: &mut Vec<(usize, usize, f64)>,
        te: &mut Vec<(usize, usize, f64)>,
    ) {
        let nq = c.mass.len();
        for i in 0..nq {
            te.push((offset + i, offset + i, 1.0));
            te.push((offset + nq + i, offset + nq + i, c.mass[i]));
            ta.push((offset + i, offset + nq + i, 1.0));
        }
        for &(i, j, v) in &c.k {
            ta.push((offset + nq + i, offset + j, -v));
        }
        for &(i, j, v) in &c.d {
            ta.push((offset + nq + i, offset + nq + j, -v));
        }
    }

    #[test]
    fn diagonal_pencil() {
        let n = 60;
        let mut ta = Vec::new();
        let mut te = Vec::new();
        let mut exact = Vec::new();
        for i in 0..n {
            let lam = 0.5 * i as f64 - 3.0 + 0.01 * (i % 3) as f64;
            let ei = 1.0 + (i % 4) as f64;
            ta.push((i, i, lam * ei));
            te.push((i, i, ei));
            exact.push(C::new(lam, 0.0));
        }
        let a = sparse(n, &ta);
        let e = sparse(n, &te);
        let sigma = C::new(3.3, 0.0);
        let params = KrylovSchurParams {
            nev: 5,
            shift: sigma,
            ..Default::default()
        };
        let r = krylov_schur(&a, &e, &params).unwrap();
        check_result(&r, &a, &e, params.shift, params.tol);
        let want = nearest(exact, sigma, 5);
        for (g, w) in r.eigenvalues.iter().zip(&want) {
            assert!((g - w).norm() < 1e-9, "{g} vs {w}");
        }
    }

    /// Random sparse non-symmetric pencil with a near-identity `E`.
    fn random_pencil(n: usize, seed: u64) -> (SparseColMat<usize, f64>, SparseColMat<usize, f64>) {
        let mut rng = SplitMix64(seed);
        let mut ta = Vec::new();
        let mut te = Vec::new();
        for i in 0..n {
            ta.push((i, i, 5.0 * rng.next_signed()));
            te.push((i, i, 1.0 + 0.3 * rng.next_signed()));
            for _ in 0..3 {
                let j = (rng.next_u64() % n as u64) as usize;
                ta.push((i, j, 0.6 * rng.next_signed()));
            }
            let j = (rng.next_u64() % n as u64) as usize;
            te.push((i, j, 0.1 * rng.next_signed()));
        }
        (sparse(n, &ta), sparse(n, &te))
    }

    #[test]
    fn random_nonsymmetric_vs_dense() {
        let (a, e) = random_pencil(300, 7);
        let dense = dense_eigs(&a, &e);
        let sigma = C::new(0.3, 0.0);
        let params = KrylovSchurParams {
            nev: 8,
            shift: sigma,
            ..Default::default()
        };
        let r = krylov_schur(&a, &e, &params).unwrap();
        check_result(&r, &a, &e, params.shift, params.tol);
        assert_eq!(r.eigenvalues.len(), 8);
        assert_agree(&r.eigenvalues, &dense, sigma, 1e-8);
    }

    #[test]
    fn complex_shift() {
        let (a, e) = random_pencil(300, 11);
        let dense = dense_eigs(&a, &e);
        let sigma = C::new(1.0, 0.7);
        let params = KrylovSchurParams {
            nev: 6,
            shift: sigma,
            ..Default::default()
        };
        let r = krylov_schur(&a, &e, &params).unwrap();
        check_result(&r, &a, &e, params.shift, params.tol);
        assert_agree(&r.eigenvalues, &dense, sigma, 1e-8);
    }

    #[test]
    fn descriptor_with_constraint() {
        // E = diag(I, M, 0), A = [[0, I, 0], [-K, -D, -Cᵀ], [-C, 0, 0]],
        // constraint q_4 − q_17 = 0
        let nq = 30;
        let c = chain(nq, true, 0.02, 0.001, 3);
        let (ia, ib) = (4, 17);
        let n = 2 * nq + 1;
        let mut ta = Vec::new();
        let mut te = Vec::new();
        chain_first_order(&c, 0, &mut ta, &mut te);
        let mu = 2 * nq;
        ta.push((nq + ia, mu, -1.0));
        ta.push((nq + ib, mu, 1.0));
        ta.push((mu, ia, -1.0));
        ta.push((mu, ib, 1.0));
        let a = sparse(n, &ta);
        let e = sparse(n, &te);

        // reduced dense solution: q = Z p, Z = [e_i (i ≠ a, b), e_a + e_b]
        let mut zcols: Vec<Vec<f64>> = Vec::new();
        for i in 0..nq {
            if i != ia && i != ib {
                let mut col = vec![0.0; nq];
                col[i] = 1.0;
                zcols.push(col);
            }
        }
        let mut col = vec![0.0; nq];
        col[ia] = 1.0;
        col[ib] = 1.0;
        zcols.push(col);
        let nr = zcols.len();
        let z = Mat::from_fn(nq, nr, |i, j| zcols[j][i]);
        let dense_of = |tr: &[(usize, usize, f64)]| {
            let mut m = Mat::<f64>::zeros(nq, nq);
            for &(i, j, v) in tr {
                m[(i, j)] += v;
            }
            m
        };
        let km = dense_of(&c.k);
        let dm = dense_of(&c.d);
        let mm = Mat::from_fn(nq, nq, |i, j| if i == j { c.mass[i] } else { 0.0 });
        let kr = z.transpose() * &km * &z;
        let dr = z.transpose() * &dm * &z;
        let mr = z.transpose() * &mm * &z;
        let delta = |i: usize, j: usize| if i == j { 1.0 } else { 0.0 };
        let ar = Mat::from_fn(2 * nr, 2 * nr, |i, j| match (i < nr, j < nr) {
            (true, true) => 0.0,
            (true, false) => delta(i, j - nr),
            (false, true) => -kr[(i - nr, j)],
            (false, false) => -dr[(i - nr, j - nr)],
        });
        let er = Mat::from_fn(2 * nr, 2 * nr, |i, j| match (i < nr, j < nr) {
            (true, true) => delta(i, j),
            (false, false) => mr[(i - nr, j - nr)],
            _ => 0.0,
        });
        let dense = dense_eigs_mat(&ar, &er);
        assert_eq!(dense.len(), 2 * nr);
        let lmax = dense.iter().map(|l| l.norm()).fold(0.0, f64::max);

        for (sigma, nev) in [(C::new(0.5, 0.0), 10), (C::new(0.0, 8.0), 6)] {
            let params = KrylovSchurParams {
                nev,
                shift: sigma,
                ..Default::default()
            };
            let r = krylov_schur(&a, &e, &params).unwrap();
            check_result(&r, &a, &e, params.shift, params.tol);
            for l in &r.eigenvalues {
                assert!(l.norm() <= 1.01 * lmax, "spurious eigenvalue {l}");
            }
            assert_agree(&r.eigenvalues, &dense, sigma, 1e-8);
        }
    }

    #[test]
    fn repeated_eigenvalue_two_identical_blocks() {
        let nq = 25;
        let c = chain(nq, true, 0.05, 0.002, 5);
        let mut ta = Vec::new();
        let mut te = Vec::new();
        chain_first_order(&c, 0, &mut ta, &mut te);
        let mut tb = Vec::new();
        let mut tbe = Vec::new();
        chain_first_order(&c, 0, &mut tb, &mut tbe);
        let block_a = sparse(2 * nq, &tb);
        let block_e = sparse(2 * nq, &tbe);
        chain_first_order(&c, 2 * nq, &mut ta, &mut te);
        let a = sparse(4 * nq, &ta);
        let e = sparse(4 * nq, &te);
        let sigma = C::new(0.1, 9.0);
        let single = nearest(dense_eigs(&block_a, &block_e), sigma, 3);
        let params = KrylovSchurParams {
            nev: 6,
            shift: sigma,
            ..Default::default()
        };
        let r = krylov_schur(&a, &e, &params).unwrap();
        check_result(&r, &a, &e, params.shift, params.tol);
        for (k, w) in single.iter().enumerate() {
            let copies = r
                .eigenvalues
                .iter()
                .filter(|l| (*l - w).norm() <= 1e-8 * w.norm())
                .count();
            assert_eq!(
                copies, 2,
                "eigenvalue {w} (#{k}) found {copies} times: {:?}",
                r.eigenvalues
            );
            // the two eigenvectors must be independent
            let idx: Vec<usize> = (0..6)
                .filter(|&i| (r.eigenvalues[i] - w).norm() <= 1e-8 * w.norm())
                .collect();
            let ip: C = r.vectors[idx[0]]
                .iter()
                .zip(&r.vectors[idx[1]])
                .map(|(p, q)| p.conj() * q)
                .sum();
            assert!(
                ip.norm() < 0.999,
                "copies of {w} have parallel eigenvectors"
            );
        }
    }

    #[test]
    fn repeated_eigenvalue_real_shift() {
        // real σ: every eigenvalue λ appears as λ, λ, λ̄, λ̄ at the same
        // distance from σ; the real-arithmetic path must keep all copies
        let nq = 25;
        let c = chain(nq, true, 0.05, 0.002, 5);
        let mut ta = Vec::new();
        let mut te = Vec::new();
        chain_first_order(&c, 0, &mut ta, &mut te);
        chain_first_order(&c, 2 * nq, &mut ta, &mut te);
        let a = sparse(4 * nq, &ta);
        let e = sparse(4 * nq, &te);
        // (faer's dense QZ is very slow on the exactly doubled pencil: use
        // the spectrum of one block, twice)
        let mut tb = Vec::new();
        let mut tbe = Vec::new();
        chain_first_order(&c, 0, &mut tb, &mut tbe);
        let single = dense_eigs(&sparse(2 * nq, &tb), &sparse(2 * nq, &tbe));
        let dense: Vec<C> = single.iter().chain(&single).cloned().collect();
        for (sigma, nev) in [(C::new(0.3, 0.0), 8), (C::new(-0.2, 0.0), 4)] {
            let params = KrylovSchurParams {
                nev,
                shift: sigma,
                ..Default::default()
            };
            let r = krylov_schur(&a, &e, &params).unwrap();
            check_result(&r, &a, &e, sigma, params.tol);
            assert_agree(&r.eigenvalues, &dense, sigma, 1e-8);
            for l in &r.eigenvalues {
                let copies = r
                    .eigenvalues
                    .iter()
                    .filter(|x| (*x - l).norm() <= 1e-8 * l.norm())
                    .count();
                assert_eq!(copies, 2, "{l} appears {copies} times: {:?}", r.eigenvalues);
            }
        }
    }

    #[test]
    fn odd_nev_splits_conjugate_pair() {
        // real σ with nev odd: the nev-th value has its conjugate partner
        // just outside the wanted set
        let nq = 30;
        let c = chain(nq, true, 0.02, 0.001, 3);
        let mut ta = Vec::new();
        let mut te = Vec::new();
        chain_first_order(&c, 0, &mut ta, &mut te);
        let a = sparse(2 * nq, &ta);
        let e = sparse(2 * nq, &te);
        let dense = dense_eigs(&a, &e);
        let sigma = C::new(0.4, 0.0);
        let params = KrylovSchurParams {
            nev: 5,
            shift: sigma,
            ncv: Some(12),
            ..Default::default()
        };
        let r = krylov_schur(&a, &e, &params).unwrap();
        check_result(&r, &a, &e, sigma, params.tol);
        assert_eq!(r.eigenvalues.len(), 5);
        assert_agree(&r.eigenvalues, &dense, sigma, 1e-8);
    }

    #[test]
    fn not_converged_is_reported() {
        let (a, e) = random_pencil(300, 11);
        let params = KrylovSchurParams {
            nev: 6,
            shift: C::new(1.0, 0.7),
            max_restarts: 1,
            ..Default::default()
        };
        match krylov_schur(&a, &e, &params) {
            Err(KrylovSchurError::NotConverged {
                converged,
                wanted,
                max_residual,
            }) => {
                assert_eq!(wanted, 6);
                assert!(converged < 6);
                assert!(max_residual > params.tol && max_residual.is_finite());
            }
            other => panic!("expected NotConverged, got {other:?}"),
        }
    }

    #[test]
    fn jordan_block_at_zero() {
        // free–free chain with stiffness-proportional damping: rigid-body
        // mode gives a 2×2 Jordan block at λ = 0
        let nq = 12;
        let c = chain(nq, false, 0.0, 0.01, 9);
        let mut ta = Vec::new();
        let mut te = Vec::new();
        chain_first_order(&c, 0, &mut ta, &mut te);
        let a = sparse(2 * nq, &ta);
        let e = sparse(2 * nq, &te);
        let sigma = C::new(0.2, 0.0);
        let params = KrylovSchurParams {
            nev: 4,
            shift: sigma,
            ncv: Some(12),
            ..Default::default()
        };
        let r = krylov_schur(&a, &e, &params).unwrap();
        check_result(&r, &a, &e, params.shift, params.tol);
        let zeros = r.eigenvalues.iter().filter(|l| l.norm() <= 1e-6).count();
        assert_eq!(zeros, 2, "{:?}", r.eigenvalues);
        let dense = dense_eigs(&a, &e);
        let elastic: Vec<C> = dense.iter().cloned().filter(|l| l.norm() > 1e-4).collect();
        let others: Vec<C> = r
            .eigenvalues
            .iter()
            .cloned()
            .filter(|l| l.norm() > 1e-6)
            .collect();
        assert_agree(&others, &elastic, sigma, 1e-8);
    }

    /// 250 random and descriptor pencils, real and complex shifts, random
    /// `nev`, against faer's dense QZ (`cargo test --release -- --ignored`).
    #[test]
    #[ignore]
    fn stress_against_dense() {
        let mut fails = 0;
        let mut total = 0;
        let mut maxops = 0;
        for seed in 0..40u64 {
            let (a, e) = random_pencil(120, 100 + seed);
            let dense = dense_eigs(&a, &e);
            let mut rng = SplitMix64(seed);
            for trial in 0..4 {
                let sigma = if trial % 2 == 0 {
                    C::new(3.0 * rng.next_signed(), 0.0)
                } else {
                    C::new(3.0 * rng.next_signed(), 2.0 * rng.next_signed())
                };
                let nev = 1 + (rng.next_u64() % 9) as usize;
                let params = KrylovSchurParams {
                    nev,
                    shift: sigma,
                    seed,
                    ..Default::default()
                };
                total += 1;
                match krylov_schur(&a, &e, &params) {
                    Ok(r) => {
                        maxops = maxops.max(r.operator_applications);
                        let want = nearest(dense.clone(), sigma, nev);
                        let ok = r.eigenvalues.iter().enumerate().all(|(k, g)| {
                            let d = dense
                                .iter()
                                .map(|x| (x - g).norm())
                                .fold(f64::INFINITY, f64::min);
                            d <= 1e-7 * g.norm().max(1.0)
                                && ((g - sigma).norm() - (want[k] - sigma).norm()).abs()
                                    <= 1e-7 * g.norm().max(1.0)
                        });
                        if !ok {
                            fails += 1;
                            eprintln!(
                                "MISMATCH seed {seed} sigma {sigma} nev {nev}: {:?} vs {:?}",
                                r.eigenvalues, want
                            );
                        }
                    }
                    Err(err) => {
                        fails += 1;
                        eprintln!("ERR seed {seed} sigma {sigma} nev {nev}: {err}");
                    }
                }
            }
        }
        // descriptor pencils
        for seed in 0..30u64 {
            let nq = 20 + (seed as usize % 7);
            let c = chain(nq, seed % 3 != 0, 0.02, 0.001, seed);
            let mut ta = Vec::new();
            let mut te = Vec::new();
            chain_first_order(&c, 0, &mut ta, &mut te);
            let mu = 2 * nq;
            let (ia, ib) = (1 + seed as usize % 5, nq - 2);
            ta.push((nq + ia, mu, -1.0));
            ta.push((nq + ib, mu, 1.0));
            ta.push((mu, ia, -1.0));
            ta.push((mu, ib, 1.0));
            let a = sparse(2 * nq + 1, &ta);
            let e = sparse(2 * nq + 1, &te);
            let dense = dense_eigs(&a, &e);
            let mut rng = SplitMix64(seed + 1000);
            for trial in 0..3 {
                let sigma = if trial == 0 {
                    C::new(0.1 + rng.next_signed().abs(), 0.0)
                } else {
                    C::new(0.2 * rng.next_signed(), 10.0 * rng.next_signed())
                };
                let nev = 1 + (rng.next_u64() % 10) as usize;
                let params = KrylovSchurParams {
                    nev,
                    shift: sigma,
                    seed,
                    ..Default::default()
                };
                total += 1;
                match krylov_schur(&a, &e, &params) {
                    Ok(r) => {
                        maxops = maxops.max(r.operator_applications);
                        let want = nearest(dense.clone(), sigma, nev);
                        let ok = r.eigenvalues.iter().enumerate().all(|(k, g)| {
                            let d = dense
                                .iter()
                                .map(|x| (x - g).norm())
                                .fold(f64::INFINITY, f64::min);
                            d <= 1e-7 * g.norm().max(1.0)
                                && ((g - sigma).norm() - (want[k] - sigma).norm()).abs()
                                    <= 1e-7 * g.norm().max(1.0)
                        });
                        if !ok {
                            fails += 1;
                            eprintln!(
                                "DMISMATCH seed {seed} sigma {sigma} nev {nev}: {:?} vs {:?}",
                                r.eigenvalues, want
                            );
                        }
                    }
                    Err(err) => {
                        fails += 1;
                        eprintln!("DERR seed {seed} sigma {sigma} nev {nev}: {err}");
                    }
                }
            }
        }
        eprintln!("stress: {fails} failures of {total}, max opapps {maxops}");
        assert_eq!(fails, 0);
    }

    #[test]
    fn singular_shift_is_reported() {
        let n = 10;
        let ta: Vec<_> = (0..n).map(|i| (i, i, i as f64)).collect();
        let te: Vec<_> = (0..n).map(|i| (i, i, 1.0)).collect();
        let a = sparse(n, &ta);
        let e = sparse(n, &te);
        let params = KrylovSchurParams {
            nev: 2,
            shift: C::new(3.0, 0.0),
            ..Default::default()
        };
        let err = krylov_schur(&a, &e, &params).unwrap_err();
        assert!(
            matches!(err, KrylovSchurError::SingularShift { .. }),
            "{err}"
        );
    }

    #[test]
    fn invalid_input() {
        let a = sparse(4, &[(0, 0, 1.0)]);
        let e = sparse(4, &[(0, 0, 1.0)]);
        let bad = KrylovSchurParams {
            nev: 4,
            ..Default::default()
        };
        assert!(matches!(
            krylov_schur(&a, &e, &bad),
            Err(KrylovSchurError::InvalidInput { .. })
        ));
        let e3 = sparse(3, &[(0, 0, 1.0)]);
        let ok = KrylovSchurParams {
            nev: 1,
            ..Default::default()
        };
        assert!(matches!(
            krylov_schur(&a, &e3, &ok),
            Err(KrylovSchurError::InvalidInput { .. })
        ));
    }

    #[test]
    fn small_schur_is_accurate() {
        let mut rng = SplitMix64(42);
        for n in [1usize, 2, 3, 7, 25, 60] {
            let s = Mat::from_fn(n, n, |_, _| C::new(rng.next_signed(), rng.next_signed()));
            let mut t = s.clone();
            let mut q = Mat::<C>::identity(n, n);
            hessenberg_reduce(&mut t, &mut q);
            assert!(hessenberg_qr(&mut t, &mut q));
            let back = &q * &t * q.adjoint();
            let err = (&back - &s).norm_max();
            assert!(err < 1e-13 * n as f64, "n={n}: {err}");
            let orth = (q.adjoint() * &q - Mat::<C>::identity(n, n)).norm_max();
            assert!(orth < 1e-13 * n as f64);
            // reorder by |θ| descending and check again
            let mut bt = vec![ZERO; n];
            sort_desc(&mut t, &mut q, &mut bt, 0, n);
            for i in 1..n {
                assert!(t[(i - 1, i - 1)].norm() >= t[(i, i)].norm());
            }
            let back = &q * &t * q.adjoint();
            assert!((&back - &s).norm_max() < 1e-12 * n as f64);
        }
    }
}
