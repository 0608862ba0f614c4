//! Sparse path for the free rotation mode: Krylov–Schur shift-and-invert on the
//! descriptor pencil of Eq. (12), never forming a dense n×n matrix.
//!
//! # What is computed
//!
//! The free rotation eigenvalues are the `count = 2·d` finite eigenvalues of smallest
//! magnitude of `E y' = A y` (d: rigid-body DOFs left free by the root joint, paper
//! Sec. 2.5). [`free_rotation_krylov`] assembles `A`, `E` sparse from
//! [`SecondOrder::descriptor`], optionally equilibrates them (see *Balancing*),
//! factors `A − σE` once with a sparse LU ([`crate::linalg::sparse_lu::SparseLu`]: faer's,
//! bordered by the dense hub rows and columns) and runs
//! [`krylov_schur`] on `OP = (A − σE)⁻¹E` for the `nev = count + extra` eigenvalues
//! nearest a small **real** shift σ; it then keeps the `count` of smallest `|λ|`.
//!
//! # Why a small real shift, and why a few extra values
//!
//! * σ = 0 is forbidden: at a relative equilibrium the free rotation mode is a double
//!   zero eigenvalue (rotation angle and speed, a 2×2 Jordan block), so `A` itself is
//!   singular. A small σ ≠ 0 keeps `A − σE` regular while the wanted values stay the
//!   ones nearest σ.
//! * Real σ: the operator is real (one real LU, real Krylov basis, half the work of a
//!   complex shift) and the complex-conjugate pairs ±iω of the free rotation mode are
//!   equidistant from σ, so they are found together.
//! * With `|λ|` ranked and σ ≠ 0, "nearest σ" and "smallest |λ|" differ by at most
//!   |σ|. The result is certified: if `ρ = max |λ_k − σ|` over the `nev` computed
//!   values, every other eigenvalue has `|λ| ≥ ρ − |σ|`; the `count` smallest
//!   computed `|λ|` must lie below that bound, otherwise `extra` is doubled and the
//!   solve repeated. The certificate is reported as
//!   [`KrylovResult::separation`].
//! * If `A − σE` is (estimated) too ill-conditioned — σ hits an eigenvalue, or the
//!   Jordan block makes `‖(A − σE)⁻¹‖ ~ 1/σ²` too large — σ is enlarged by
//!   [`SHIFT_GROWTH`] and the solve repeated.
//!
//! # Attainable accuracy, and the defective pair
//!
//! At a true relative equilibrium without stiffness terms the free rotation mode is
//! a 2×2 Jordan block `λ² = μ`, μ = 0. A perturbation of the pencil of relative
//! size ε moves μ by `δμ ~ ε‖A‖/‖E‖` [1/s²] and hence λ by `√δμ`: the defective pair
//! is only determined to about
//!
//! ```text
//! √(ε ‖A‖∞ / ‖E‖∞)            ([`KrylovResult::jordan_accuracy`], 2.6e-5 1/s for the
//!                               paper's 10-element flexible rotor)
//! ```
//!
//! and the computed pair is the exact double zero split into `±√δμ` (real or
//! imaginary) by the rounding of the assembled matrices — also for an exact solver.
//! Simple eigenvalues born from that block (|λ| ≫ √δμ, e.g. ±0.757 with all four
//! terms) are far better determined.
//!
//! With `condition = true` (default) the left eigenvectors w are computed too
//! (Krylov–Schur on `(Aᵀ, Eᵀ)`, same shift) and per eigenvalue
//!
//! * the two-sided Rayleigh quotient `λ_rq = wᵀAx / wᵀEx` (error quadratic in the
//!   vector errors) replaces the Ritz value when the value is well determined;
//! * the componentwise condition number `κ_c = |w|ᵀ(|A| + |λ||E|)|x| / |wᵀEx|`
//!   [1/s] gives the first-order change `f = ε κ_c` of λ under relative
//!   perturbations ε of every assembled summand (what the rounding of assembly
//!   does; `|A|` is taken over the summands before duplicates are added, so that
//!   cancellation counts). The normwise `κ = ‖w‖‖x‖/|wᵀEx|` is reported too but is
//!   far too pessimistic here: ‖A‖ is dominated by stiff axial terms (1e10 N/m)
//!   that do not touch the rigid rotation.
//! * a value is *well determined* if `|λ| > JORDAN_FACTOR·√(ε‖A‖/‖E‖)`, the
//!   two-sided refinement moves it by at most 1 % and `f < |λ|/4` (with cyclic
//!   states removed, [`free_rotation_krylov_with`], the partners of their zeros are
//!   simple even near 0: there `|λ|` is replaced by `max(|λ|, √(ε‖A‖/‖E‖))` and the
//!   first condition dropped); then the
//!   refined value is reported with [`KrylovResult::attainable_accuracy`] =
//!   `max(f, |λ_rq − λ_ritz|)`: the data error, or the solver error estimated by the
//!   refinement step (it dominates on fine meshes, where κ grows: on the
//!   1000-element rotor the values from four different shifts spread by 1.4e-4
//!   while `f` = 1.3e-5 and the refinement step is 1.1e-4).
//!   Otherwise it is *Jordan-limited* ([`KrylovResult::jordan_limited`]): the Ritz
//!   value is kept and the attainable accuracy is
//!   `max(√(ε‖A‖/‖E‖), √(2|λ|(f + κ‖r‖)), |λ_rq − λ|)` — the 2×2 model `δμ = 2|λ|·f`
//!   with the data (`f`) and solver (normwise κ times the absolute residual)
//!   errors. For a structurally exact Jordan block (rigid cases) the Ritz values
//!   are limited by the solver tolerance (`~√tol`), which the `κ‖r‖` term covers.
//!   Complex-conjugate partners get the same classification and exactly conjugate
//!   values. Without `condition` the crude normwise model
//!   `δμ = η(‖A‖ + |λ|‖E‖)/‖E‖`, `|δλ| ≈ δμ/(|λ| + √δμ)` is used.
//!
//! On the paper cases (tests/krylov_schur_vs_qz.rs) `ε κ_c` is ≈ 1e-9 for the
//! simple values and 1e-5 … 6e-5 for the near-zero ones, and the values from
//! different shifts, with and without balancing, agree within it. Under mesh
//! refinement `κ_c` grows (the hub rows of the floating-frame matrices sum ever more
//! element terms that cancel): on the flexible rotor with all four terms the
//! attainable accuracy of ±0.745 grows from 1e-9 (10 elements per blade) to 1e-5
//! (1000), see bench/scaling.json.
//!
//! # Balancing
//!
//! With `balance = true` (default) the pencil is replaced by `(D_r A D_c, D_r E D_c)`
//! with power-of-two diagonal `D_r`, `D_c` from a few sweeps of Ruiz equilibration of
//! `|A| + |E|` (row and column max-norms driven towards 1). Eigenvalues are
//! unchanged (a strict equivalence, exact in floating point); eigenvectors are
//! mapped back (`x = D_c x̂`, `w = D_r ŵ`); residuals, norms and condition numbers
//! are always those of the original pencil. Measured on the paper cases: the raw
//! Ritz values of the simple free-rotation eigenvalues are about 20× more accurate
//! with balancing (errors ~5e-10 instead of ~1e-8); after the two-sided refinement
//! both reach the componentwise limit.

use super::by_magnitude;
use super::dense::Spectrum;
use super::krylov_schur::{krylov_schur, KrylovSchurError, KrylovSchurParams};
use crate::linalg::Triplets;
use crate::system::SecondOrder;
use faer::c64;
use faer::sparse::SparseColMat;

/// Which eigensolver computes the free rotation mode in the pipeline.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Solver {
    /// Deflated dense solver (all finite eigenvalues, O(n³)); see
    /// [`super::dense::deflated`].
    #[default]
    Dense,
    /// Sparse Krylov–Schur shift-and-invert for the free rotation values only
    /// ([`free_rotation_krylov`]); about O(n) for a rotor.
    KrylovSchur,
}

/// Values with `|λ| ≤ JORDAN_FACTOR · √(ε‖A‖/‖E‖)` are treated as Jordan-limited.
pub const JORDAN_FACTOR: f64 = 10.0;

/// `√(ε‖A‖/‖E‖)` [1/s]: the accuracy of a defective (2×2 Jordan) eigenvalue.
pub fn jordan_bound(norm_a: f64, norm_e: f64) -> f64 {
    (f64::EPSILON * norm_a / norm_e.max(f64::MIN_POSITIVE)).sqrt()
}

/// Default Krylov subspace dimension `ncv = DEFAULT_NCV_FACTOR · nev`. Measured on
/// the 1000-element rotor (nev = 6): ncv = 12 needs 27 operator applications,
/// the solver's generic default 20 needs 114.
pub const DEFAULT_NCV_FACTOR: usize = 2;

/// Smallest default Krylov subspace: with one or two wanted values (a deflated rigid
/// rotor), `2·nev` vectors cannot also resolve the nilpotent part of the infinite
/// eigenvalues (index-3 constraints), and the Ritz residual stalls near 1e-7.
pub const MIN_NCV: usize = 8;

fn default_ncv(nev: usize) -> usize {
    (DEFAULT_NCV_FACTOR * nev).max(MIN_NCV)
}

/// Factor by which the shift is enlarged when `A − σE` is too ill-conditioned.
pub const SHIFT_GROWTH: f64 = 7.3;

/// Parameters of [`free_rotation_krylov`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeRotationParams {
    /// Real shift σ [1/s], ≠ 0; small compared with the lowest elastic frequency.
    /// Default 0.05.
    pub shift: f64,
    /// Guard values computed beyond `count` (`nev = count + extra`). Default 4.
    pub extra: usize,
    /// Krylov–Schur tolerance on the relative residual (of the pencil that is
    /// factored). Default 1e-10: tighter values make clustered near-defective
    /// pairs converge very slowly and buy nothing after the two-sided refinement.
    pub tol: f64,
    /// Krylov subspace dimension; `None`: `max(DEFAULT_NCV_FACTOR · nev, MIN_NCV)`.
    pub ncv: Option<usize>,
    /// Restarts per solve. Default 300.
    pub max_restarts: usize,
    /// Seed of the start vector. Default 1.
    pub seed: u64,
    /// Equilibrate the pencil (Ruiz, powers of two) before factoring. Default true.
    pub balance: bool,
    /// Solves attempted (shift enlargements + `extra` doublings). Default 6.
    pub attempts: usize,
    /// Also compute the left eigenvectors (Krylov–Schur on `(Aᵀ, Eᵀ)`, one more
    /// factorization), giving condition numbers, the two-sided Rayleigh quotients
    /// and the attainable accuracy from them. Default true.
    pub condition: bool,
}

impl Default for FreeRotationParams {
    fn default() -> Self {
        Self {
            shift: 0.05,
            extra: 4,
            tol: 1e-10,
            ncv: None,
            max_restarts: 300,
            seed: 1,
            balance: true,
            attempts: 6,
            condition: true,
        }
    }
}

/// The free rotation eigenvalues computed by [`free_rotation_krylov`].
#[derive(Clone, Debug)]
pub struct KrylovResult {
    /// The `count` eigenvalues of smallest |λ| [1/s], sorted by (|λ|, Im, Re): the
    /// two-sided Rayleigh quotient where well determined, else the Ritz value.
    pub eigenvalues: Vec<c64>,
    /// Estimated attainable accuracy |δλ| [1/s] per eigenvalue (module docs).
    pub attainable_accuracy: Vec<f64>,
    /// `true` where the value is Jordan-limited (`ε κ_c ≥ |λ|/4`).
    pub jordan_limited: Vec<bool>,
    /// The Krylov–Schur Ritz values of the same eigenvalues.
    pub ritz_values: Vec<c64>,
    /// Relative residual `‖(A − λE)x‖₂ / ((‖A‖∞ + |λ|‖E‖∞)‖x‖₂)` of each Ritz pair
    /// on the original (unbalanced) pencil.
    pub residuals: Vec<f64>,
    /// Normwise absolute condition number `‖w‖₂‖x‖₂ / |wᵀEx|` (`None` without
    /// `condition` or if the left solve failed).
    pub condition: Vec<Option<f64>>,
    /// Componentwise condition number `|w|ᵀ(|A| + |λ||E|)|x| / |wᵀEx|` [1/s].
    pub componentwise_condition: Vec<Option<f64>>,
    /// Structural part `z` of each eigenvector (unit 2-norm), coordinates of `p`.
    pub vectors: Vec<Vec<c64>>,
    /// All `nev` computed Ritz values (sorted by |λ|) and their residuals.
    pub computed: Vec<c64>,
    pub computed_residuals: Vec<f64>,
    /// Structural parts of all `nev` computed eigenvectors (as `computed`).
    pub computed_vectors: Vec<Vec<c64>>,
    /// Shift σ [1/s] finally used.
    pub shift: f64,
    /// Certificate: every eigenvalue not in `computed` has `|λ| ≥ separation` [1/s]
    /// (infinite when all finite eigenvalues were computed).
    pub separation: f64,
    /// `√(ε‖A‖∞/‖E‖∞)` [1/s] of the original pencil: the accuracy to which a
    /// defective (Jordan) eigenvalue is determined.
    pub jordan_accuracy: f64,
    /// ∞-norms of the original A and E.
    pub norm_a: f64,
    pub norm_e: f64,
    /// Order `2n + m` of the pencil and stored entries of A and E.
    pub order: usize,
    pub nnz_a: usize,
    pub nnz_e: usize,
    /// Rank r of C_q; finite eigenvalues `2(n − r)`, infinite `m + 2r`.
    pub constraint_rank: usize,
    /// Krylov–Schur work of the final (right) solve and of the left solve.
    pub restarts: usize,
    pub operator_applications: usize,
    pub left_operator_applications: usize,
    /// Number of right solves (factorizations) performed (shift / nev retries).
    pub solves: usize,
}

impl KrylovResult {
    /// A [`Spectrum`] holding only the computed eigenvalues (the `nev` nearest σ,
    /// sorted by |λ|, the `count` selected values first), so that code written for
    /// the dense spectrum (free rotation = the `2d` first values, counts, norms)
    /// works unchanged, with their structural eigenvectors and residuals.
    pub fn spectrum(&self, n: usize, m: usize) -> Spectrum {
        let r = self.constraint_rank;
        let k = self.eigenvalues.len();
        let mut eigenvalues = self.eigenvalues.clone();
        eigenvalues.extend_from_slice(&self.computed[k..]);
        let mut vectors = self.vectors.clone();
        vectors.extend_from_slice(&self.computed_vectors[k..]);
        let mut residuals = self.residuals.clone();
        residuals.extend_from_slice(&self.computed_residuals[k..]);
        Spectrum {
            eigenvalues,
            vectors,
            residuals,
            finite_count: 2 * (n - r.min(n)),
            infinite_count: m + 2 * r,
            constraint_rank: r,
            norm_a: self.norm_a,
            norm_e: self.norm_e,
        }
    }
}

/// Errors of [`free_rotation_krylov`].
#[derive(Debug, thiserror::Error)]
pub enum SparseEigenError {
    #[error("Krylov-Schur: {0}")]
    Krylov(#[from] KrylovSchurError),
    #[error("the pencil of order {order} is too small for {nev} Krylov-Schur eigenvalues ({count} wanted + {extra} guard values): use the dense solver")]
    TooSmall {
        order: usize,
        count: usize,
        extra: usize,
        nev: usize,
    },
    #[error("invalid parameter {field}: {rule}")]
    Invalid { field: &'static str, rule: String },
    #[error(
        "could not certify the {count} smallest eigenvalues in {attempts} solves (last: {detail})"
    )]
    Uncertified {
        count: usize,
        attempts: usize,
        detail: String,
    },
    #[error("rank of C_q: {0}")]
    Rank(String),
}

fn spmv_c(a: &SparseColMat<usize, f64>, x: &[c64]) -> Vec<c64> {
    let mut y = vec![c64::new(0.0, 0.0); a.nrows()];
    for (j, &xj) in x.iter().enumerate() {
        for (&i, &v) in a.row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
            y[i] += xj * v;
        }
    }
    y
}

/// Rank of the constraint Jacobian (m × n, m ≪ n) from the singular values of the
/// dense m × n matrix (cost O(m²n); no n × n matrix), with the tolerance of the
/// dense path: `σ_i > 1e-10 · σ_max · max(m, n)`.
pub fn constraint_rank(cq: &Triplets) -> Result<usize, SparseEigenError> {
    let (m, n) = (cq.nrows, cq.ncols);
    if m == 0 || n == 0 {
        return Ok(0);
    }
    let d = cq.to_dense();
    let tol = |smax: f64| 1e-10 * smax.max(1e-300) * (m.max(n) as f64);
    match d.singular_values() {
        Ok(s) => {
            let t = tol(s.iter().copied().fold(0.0, f64::max));
            Ok(s.iter().filter(|&&x| x > t).count())
        }
        // faer's SVD was measured to fail to converge on some constraint Jacobians
        // of the speed sweep; QR with column pivoting of C_qᵀ reveals the rank too
        // (|R_kk| non-increasing).
        Err(_) => {
            let qr = d.transpose().to_owned().col_piv_qr();
            let r = qr.thin_R();
            let k = r.nrows().min(r.ncols());
            let diag: Vec<f64> = (0..k).map(|i| r[(i, i)].abs()).collect();
            let t = tol(diag.first().copied().unwrap_or(0.0));
            let rank = diag.iter().filter(|&&x| x > t).count();
            if diag.iter().any(|x| !x.is_finite()) {
                return Err(SparseEigenError::Rank(
                    "non-finite entries in the QR of C_qᵀ".into(),
                ));
            }
            Ok(rank)
        }
    }
}

/// `t` (square, of a descriptor pencil) without the rows and columns `del` (sorted).
fn without_states(t: &Triplets, del: &[usize]) -> Triplets {
    let shift = |i: usize| -> Option<usize> {
        match del.binary_search(&i) {
            Ok(_) => None,
            Err(k) => Some(i - k),
        }
    };
    let mut o = Triplets::new(t.nrows - del.len(), t.ncols - del.len());
    for &(r, c, v) in &t.entries {
        if let (Some(r), Some(c)) = (shift(r), shift(c)) {
            o.push(r, c, v);
        }
    }
    o
}

fn norm2(x: &[c64]) -> f64 {
    x.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt()
}

/// `|M| x` for a non-negative matrix `|M|` and vector `x`.
fn spmv_abs(m: &SparseColMat<usize, f64>, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; m.nrows()];
    for (j, &xj) in x.iter().enumerate() {
        for (&i, &v) in m.row_idx_of_col_raw(j).iter().zip(m.val_of_col(j)) {
            y[i] += v * xj;
        }
    }
    y
}

/// `wᵀ x` (no conjugation).
fn dot_t(w: &[c64], x: &[c64]) -> c64 {
    w.iter().zip(x).map(|(a, b)| a * b).sum()
}

/// `‖(A − λE)x‖₂ / ((‖A‖∞ + |λ|‖E‖∞)‖x‖₂)`.
fn pencil_residual(
    a: &SparseColMat<usize, f64>,
    e: &SparseColMat<usize, f64>,
    norm_a: f64,
    norm_e: f64,
    l: c64,
    x: &[c64],
) -> f64 {
    let ax = spmv_c(a, x);
    let ex = spmv_c(e, x);
    let r = norm2(
        &ax.iter()
            .zip(&ex)
            .map(|(p, q)| p - l * q)
            .collect::<Vec<_>>(),
    );
    r / ((norm_a + l.norm() * norm_e) * norm2(x).max(f64::MIN_POSITIVE))
}

/// The `count` smallest-magnitude finite eigenvalues of the descriptor pencil of
/// `p` (Eq. 12) by sparse Krylov–Schur shift-and-invert, with residuals,
/// attainable accuracies and the separation certificate (see the module docs).
///
/// # Errors
/// * [`SparseEigenError::Invalid`] for `count == 0`, a zero or non-finite shift;
/// * [`SparseEigenError::TooSmall`] if `count + extra` is not below the pencil order
///   (tiny pencils: use the dense solver);
/// * [`SparseEigenError::Krylov`] if the last solve failed, and
///   [`SparseEigenError::Uncertified`] if no solve within `params.attempts`
///   separated the `count` smallest values from the rest.
pub fn free_rotation_krylov(
    p: &SecondOrder,
    count: usize,
    params: &FreeRotationParams,
) -> Result<KrylovResult, SparseEigenError> {
    free_rotation_krylov_with(p, count, params, &[])
}

/// [`free_rotation_krylov`] with known cyclic coordinates (see
/// [`crate::transform::rotation_symmetry`]): the position state of each coordinate
/// in `cyclic` has a zero column in A (its columns of K and C_q vanish), so
/// `det(A − λE) = (−λ)^{k} det(A' − λE')` with A', E' the pencil without those
/// states (rows and columns). Each gives an exact zero eigenvalue with eigenvector
/// `e_c`, reported first with attainable accuracy 0; Krylov–Schur runs on the
/// reduced pencil for the other `count − k` values, whose eigenvectors get
/// `q_c = q̇_c/λ` back. Their partners are then simple eigenvalues instead of halves
/// of a Jordan pair.
///
/// # Errors
/// As [`free_rotation_krylov`], and [`SparseEigenError::Invalid`] (`cyclic`) if a
/// coordinate's column of K or C_q is not zero, is out of range or repeated, or if
/// `count` does not exceed the number of cyclic coordinates.
pub fn free_rotation_krylov_with(
    p: &SecondOrder,
    count: usize,
    params: &FreeRotationParams,
    cyclic: &[usize],
) -> Result<KrylovResult, SparseEigenError> {
    let kc = cyclic.len();
    let n = p.n();
    let mut sorted = cyclic.to_vec();
    sorted.sort_unstable();
    sorted.dedup();
    if sorted.len() != kc || sorted.last().is_some_and(|&c| c >= n) {
        return Err(SparseEigenError::Invalid {
            field: "cyclic",
            rule: format!("coordinates must be distinct and below {n}, got {cyclic:?}"),
        });
    }
    if kc > 0 && count <= kc {
        return Err(SparseEigenError::Invalid {
            field: "cyclic",
            rule: format!("{count} values wanted, not more than the {kc} cyclic zeros"),
        });
    }
    if let Some(&(r, c, v)) = p
        .stiffness
        .entries
        .iter()
        .chain(&p.cq.entries)
        .find(|e| e.2 != 0.0 && sorted.binary_search(&e.1).is_ok())
    {
        return Err(SparseEigenError::Invalid {
            field: "cyclic",
            rule: format!("coordinate {c} is not cyclic: entry ({r}, {c}) = {v:e} of K or C_q"),
        });
    }
    let full = krylov_core(p, count - kc, params, &sorted)?;
    if kc == 0 {
        return Ok(full);
    }
    // the exact zeros first
    let zero = c64::new(0.0, 0.0);
    let pre = |v: Vec<c64>| -> Vec<c64> { std::iter::repeat_n(zero, kc).chain(v).collect() };
    let pre_f = |v: Vec<f64>| -> Vec<f64> { std::iter::repeat_n(0.0, kc).chain(v).collect() };
    // the eigenvector of each exact zero: its cyclic coordinate
    let units: Vec<Vec<c64>> = sorted
        .iter()
        .map(|&c| {
            let mut v = vec![zero; n];
            v[c] = c64::new(1.0, 0.0);
            v
        })
        .collect();
    Ok(KrylovResult {
        eigenvalues: pre(full.eigenvalues),
        attainable_accuracy: pre_f(full.attainable_accuracy),
        jordan_limited: std::iter::repeat_n(false, kc)
            .chain(full.jordan_limited)
            .collect(),
        ritz_values: pre(full.ritz_values),
        residuals: pre_f(full.residuals),
        condition: std::iter::repeat_n(None, kc)
            .chain(full.condition)
            .collect(),
        componentwise_condition: std::iter::repeat_n(None, kc)
            .chain(full.componentwise_condition)
            .collect(),
        vectors: units.iter().cloned().chain(full.vectors).collect(),
        computed: pre(full.computed),
        computed_residuals: pre_f(full.computed_residuals),
        computed_vectors: units.into_iter().chain(full.computed_vectors).collect(),
        ..full
    })
}

/// The Krylov–Schur solve of [`free_rotation_krylov_with`] on the pencil without the
/// position states `cyclic` (sorted; their columns of K and C_q are zero).
fn krylov_core(
    p: &SecondOrder,
    count: usize,
    params: &FreeRotationParams,
    cyclic: &[usize],
) -> Result<KrylovResult, SparseEigenError> {
    if count == 0 {
        return Err(SparseEigenError::Invalid {
            field: "count",
            rule: "at least one eigenvalue must be wanted".into(),
        });
    }
    if !(params.shift.is_finite() && params.shift != 0.0) {
        return Err(SparseEigenError::Invalid {
            field: "shift",
            rule: format!(
                "must be finite and non-zero (A is singular at a relative equilibrium), got {}",
                params.shift
            ),
        });
    }
    let n = p.n();
    let kc = cyclic.len();
    let (a, e) = p.descriptor();
    let full_order = a.nrows;
    let (a, e) = if kc > 0 {
        (without_states(&a, cyclic), without_states(&e, cyclic))
    } else {
        (a, e)
    };
    let order = a.nrows;
    let constraint_rank = constraint_rank(&p.cq)?;
    let finite = 2 * (n - constraint_rank.min(n)) - kc;
    // structural part (coordinates of `p`) of a reduced state x of eigenvalue l:
    // positions without the cyclic ones, then all n velocities
    let structural = |x: &[c64], l: c64| -> Vec<c64> {
        let mut z = Vec::with_capacity(n);
        let mut skipped = 0;
        for j in 0..n {
            if cyclic.get(skipped) == Some(&j) {
                skipped += 1;
                let v = x[n - kc + j];
                z.push(if l.norm() > 0.0 { v / l } else { v });
            } else {
                z.push(x[j - skipped]);
            }
        }
        z
    };
    if count > finite {
        return Err(SparseEigenError::Invalid {
            field: "count",
            rule: format!(
                "{count} values wanted but the pencil has only {finite} finite eigenvalues"
            ),
        });
    }
    let nev0 = (count + params.extra).min(finite);
    if nev0 + 1 >= order {
        return Err(SparseEigenError::TooSmall {
            order,
            count,
            extra: params.extra,
            nev: nev0,
        });
    }
    let (a_sp, e_sp) = (a.to_sparse(), e.to_sparse());
    let (norm_a, norm_e) = (a.norm_inf(), e.norm_inf());
    let (dr, dc) = if params.balance {
        a.ruiz(&e, 8)
    } else {
        (vec![1.0; order], vec![1.0; order])
    };
    let (ab_sp, eb_sp) = if params.balance {
        (
            a.scaled(&dr, &dc).to_sparse(),
            e.scaled(&dr, &dc).to_sparse(),
        )
    } else {
        (a_sp.clone(), e_sp.clone())
    };
    // for the left eigenvectors: the transposed (balanced) pencil and |A|, |E|
    let left_data = if params.condition {
        let transposed = |t: &SparseColMat<usize, f64>| {
            let mut c = Triplets::new(t.nrows(), t.ncols());
            for j in 0..t.ncols() {
                for (&i, &v) in t.row_idx_of_col_raw(j).iter().zip(t.val_of_col(j)) {
                    c.push(j, i, v);
                }
            }
            c
        };
        let (abt, ebt) = (transposed(&ab_sp), transposed(&eb_sp));
        // |A|, |E| over the stored summands (duplicates not yet summed): the rounding
        // of assembly is relative to every summand, so cancellation (the hub rows)
        // shows up in κ_c
        let mut a_abs = a.clone();
        let mut e_abs = e.clone();
        a_abs.entries.iter_mut().for_each(|t| t.2 = t.2.abs());
        e_abs.entries.iter_mut().for_each(|t| t.2 = t.2.abs());
        Some((
            abt.to_sparse(),
            ebt.to_sparse(),
            a_abs.to_sparse(),
            e_abs.to_sparse(),
        ))
    } else {
        None
    };

    let mut sigma = params.shift;
    let mut extra = params.extra;
    let mut ncv = params.ncv;
    let mut last = String::from("no solve attempted");
    let mut last_err = None;
    for attempt in 1..=params.attempts.max(1) {
        let nev = (count + extra).min(finite).min(order - 2);
        let ks = KrylovSchurParams {
            nev,
            shift: c64::new(sigma, 0.0),
            ncv: Some(ncv.unwrap_or(default_ncv(nev)).min(order - 1)),
            tol: params.tol,
            max_restarts: params.max_restarts,
            seed: params.seed,
        };
        let res = match krylov_schur(&ab_sp, &eb_sp, &ks) {
            Ok(r) => r,
            Err(KrylovSchurError::SingularShift { detail, .. }) => {
                last = format!("shift {sigma:e}: {detail}");
                sigma *= SHIFT_GROWTH;
                continue;
            }
            Err(err) => {
                // not converged (or a failed dense Schur step): a larger subspace
                last = err.to_string();
                last_err = Some(err);
                ncv = Some((2 * ncv.unwrap_or(default_ncv(nev))).min(order - 1));
                continue;
            }
        };
        // certificate: anything not computed has |λ − σ| ≥ ρ, hence |λ| ≥ ρ − |σ|
        let rho = res
            .eigenvalues
            .iter()
            .map(|l| (l - c64::new(sigma, 0.0)).norm())
            .fold(0.0, f64::max);
        // all finite eigenvalues computed: nothing is left out
        let separation = if nev == finite {
            f64::INFINITY
        } else {
            rho - sigma.abs()
        };
        let mut idx: Vec<usize> = (0..res.eigenvalues.len()).collect();
        idx.sort_by(|&i, &j| by_magnitude(&res.eigenvalues[i], &res.eigenvalues[j]));
        if res.eigenvalues.len() < count || res.eigenvalues[idx[count - 1]].norm() >= separation {
            last = format!(
                "shift {sigma:e}, nev {nev}: the {count}-th smallest |λ| is not below the bound {separation:e} of the uncomputed values"
            );
            extra = (extra * 2).max(1);
            continue;
        }
        // back to the original coordinates, residuals on the original pencil
        let mut values = vec![];
        let mut residuals = vec![];
        let mut vectors = vec![];
        let mut full = vec![];
        for &k in &idx {
            let l = res.eigenvalues[k];
            let x: Vec<c64> = res.vectors[k]
                .iter()
                .zip(&dc)
                .map(|(v, d)| v * *d)
                .collect();
            values.push(l);
            residuals.push(pencil_residual(&a_sp, &e_sp, norm_a, norm_e, l, &x));
            let mut z = structural(&x, l);
            let zn = norm2(&z);
            if zn > 0.0 {
                z.iter_mut().for_each(|v| *v /= zn);
            }
            vectors.push(z);
            full.push(x);
        }
        // left eigenvectors: Krylov–Schur on the transposed pencil, same shift
        let mut condition = vec![None; count];
        let mut componentwise = vec![None; count];
        let mut refined = values[..count].to_vec();
        let mut left_ops = 0;
        if let Some((ab_t, eb_t, a_abs, e_abs)) = &left_data {
            let ks_t = KrylovSchurParams {
                nev: res.eigenvalues.len(),
                ..ks.clone()
            };
            if let Ok(left) = krylov_schur(ab_t, eb_t, &ks_t) {
                left_ops = left.operator_applications;
                let mut used = vec![false; left.eigenvalues.len()];
                for k in 0..count {
                    let l = values[k];
                    let best =
                        (0..left.eigenvalues.len())
                            .filter(|&j| !used[j])
                            .min_by(|&i, &j| {
                                (left.eigenvalues[i] - l)
                                    .norm()
                                    .total_cmp(&(left.eigenvalues[j] - l).norm())
                            });
                    let Some(j) = best else { continue };
                    used[j] = true;
                    // w = D_r ŵ is a left eigenvector of (A, E): wᵀA = λ wᵀE
                    let w: Vec<c64> = left.vectors[j]
                        .iter()
                        .zip(&dr)
                        .map(|(v, d)| v * *d)
                        .collect();
                    let x = &full[k];
                    let (ax, ex) = (spmv_c(&a_sp, x), spmv_c(&e_sp, x));
                    let (wax, wex) = (dot_t(&w, &ax), dot_t(&w, &ex));
                    if wex.norm() > 0.0 {
                        condition[k] = Some(norm2(&w) * norm2(x) / wex.norm());
                        let xa: Vec<f64> = x.iter().map(|v| v.norm()).collect();
                        let wa: Vec<f64> = w.iter().map(|v| v.norm()).collect();
                        let (axa, exa) = (spmv_abs(a_abs, &xa), spmv_abs(e_abs, &xa));
                        let num: f64 = wa
                            .iter()
                            .zip(axa.iter().zip(&exa))
                            .map(|(wi, (p, q))| wi * (p + l.norm() * q))
                            .sum();
                        componentwise[k] = Some(num / wex.norm());
                        let rq = wax / wex;
                        if rq.re.is_finite() && rq.im.is_finite() {
                            refined[k] = rq;
                        }
                    }
                }
            }
        }
        let mut final_values = values[..count].to_vec();
        let mut attainable = vec![0.0; count];
        let mut jordan_limited = vec![false; count];
        let jb = jordan_bound(norm_a, norm_e);
        for k in 0..count {
            let l = values[k].norm();
            let scale = norm_a + l * norm_e;
            match componentwise[k] {
                Some(kc) => {
                    // first-order error under relative perturbations ε of the entries
                    let data = f64::EPSILON * kc;
                    // a refinement that moves the value by more than 1% means that
                    // first-order theory does not hold: a (near-)defective value
                    let moved = (refined[k] - values[k]).norm();
                    // With cyclic states removed, the partners of their zeros are
                    // simple even at |λ| ≈ 0: first-order theory is then judged against
                    // the Jordan bound instead of |λ| itself.
                    let scale_l = if cyclic.is_empty() { l } else { l.max(jb) };
                    let beyond_jordan = !cyclic.is_empty() || l > JORDAN_FACTOR * jb;
                    if beyond_jordan && moved <= 0.01 * scale_l && data < 0.25 * scale_l {
                        final_values[k] = refined[k];
                        // data error, or the solver's: the refinement step is an
                        // estimate of the Ritz value's error, which bounds the
                        // refined value's in practice (fine meshes: it dominates)
                        attainable[k] = data.max(moved);
                    } else {
                        jordan_limited[k] = true;
                        attainable[k] = jb.max((2.0 * l * data).sqrt()).max(moved);
                    }
                }
                None => {
                    let eta = residuals[k].max(f64::EPSILON);
                    let dmu = eta * scale / norm_e.max(f64::MIN_POSITIVE);
                    jordan_limited[k] = l <= JORDAN_FACTOR * jb;
                    attainable[k] =
                        (dmu / (l + dmu.sqrt())).max(if jordan_limited[k] { jb } else { 0.0 });
                }
            }
        }
        // complex-conjugate partners (the pencil is real) are treated alike: the
        // worse classification and accuracy, and exactly conjugate values
        let mut partner = vec![None; count];
        for k in 0..count {
            if values[k].im == 0.0 || partner[k].is_some() {
                continue;
            }
            let tol = 1e-6 * values[k].norm();
            let j = (0..count)
                .filter(|&j| j != k && partner[j].is_none() && values[j].im * values[k].im < 0.0)
                .min_by(|&i, &j| {
                    (values[i] - values[k].conj())
                        .norm()
                        .total_cmp(&(values[j] - values[k].conj()).norm())
                });
            let Some(j) = j else { continue };
            if (values[j] - values[k].conj()).norm() > tol {
                continue;
            }
            partner[k] = Some(j);
            partner[j] = Some(k);
            let limited = jordan_limited[k] || jordan_limited[j];
            let acc = attainable[k].max(attainable[j]);
            let (vk, vj) = if limited {
                (values[k], values[j])
            } else {
                (final_values[k], final_values[j])
            };
            let mean = 0.5 * (vk + vj.conj());
            final_values[k] = mean;
            final_values[j] = mean.conj();
            jordan_limited[k] = limited;
            jordan_limited[j] = limited;
            attainable[k] = acc;
            attainable[j] = acc;
        }
        // final order by (|λ|, Im, Re)
        let mut ord: Vec<usize> = (0..count).collect();
        ord.sort_by(|&i, &j| by_magnitude(&final_values[i], &final_values[j]));
        let pick = |v: &[c64]| ord.iter().map(|&i| v[i]).collect::<Vec<_>>();
        let pick_f = |v: &[f64]| ord.iter().map(|&i| v[i]).collect::<Vec<_>>();
        return Ok(KrylovResult {
            eigenvalues: pick(&final_values),
            attainable_accuracy: pick_f(&attainable),
            jordan_limited: ord.iter().map(|&i| jordan_limited[i]).collect(),
            ritz_values: pick(&values[..count]),
            residuals: pick_f(&residuals[..count]),
            condition: ord.iter().map(|&i| condition[i]).collect(),
            componentwise_condition: ord.iter().map(|&i| componentwise[i]).collect(),
            vectors: ord.iter().map(|&i| vectors[i].clone()).collect(),
            computed: values,
            computed_residuals: residuals,
            computed_vectors: vectors,
            shift: sigma,
            separation,
            jordan_accuracy: jordan_bound(norm_a, norm_e),
            norm_a,
            norm_e,
            order: full_order,
            nnz_a: a_sp.compute_nnz(),
            nnz_e: e_sp.compute_nnz(),
            constraint_rank,
            restarts: res.restarts,
            operator_applications: res.operator_applications,
            left_operator_applications: left_ops,
            solves: attempt,
        });
    }
    match last_err {
        Some(err) if params.attempts <= 1 => Err(err.into()),
        _ => Err(SparseEigenError::Uncertified {
            count,
            attempts: params.attempts.max(1),
            detail: last,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two decoupled oscillators `λ² = −k/m` plus a free mass (double zero).
    fn oscillators() -> SecondOrder {
        let n = 3;
        let mut mass = Triplets::new(n, n);
        let mut stiffness = Triplets::new(n, n);
        for (i, (m, k)) in [(2.0, 8.0), (1.0, 9.0), (3.0, 0.0)].iter().enumerate() {
            mass.push(i, i, *m);
            stiffness.push(i, i, *k);
        }
        SecondOrder {
            mass,
            damping: Triplets::new(n, n),
            stiffness,
            cq: Triplets::new(0, n),
        }
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        let p = oscillators();
        let zero = FreeRotationParams {
            shift: 0.0,
            ..Default::default()
        };
        assert!(matches!(
            free_rotation_krylov(&p, 2, &zero),
            Err(SparseEigenError::Invalid { field: "shift", .. })
        ));
        assert!(matches!(
            free_rotation_krylov(&p, 0, &FreeRotationParams::default()),
            Err(SparseEigenError::Invalid { field: "count", .. })
        ));
        // order 6, 2 + 4 values: too small
        assert!(matches!(
            free_rotation_krylov(&p, 2, &FreeRotationParams::default()),
            Err(SparseEigenError::TooSmall { order: 6, .. })
        ));
    }

    /// The free mass (coordinate 2) is cyclic: its zero is exact and its partner (the
    /// mass's speed) a simple zero, no longer half of a Jordan pair.
    #[test]
    fn cyclic_coordinate_gives_an_exact_zero_and_a_simple_partner() {
        let p = oscillators();
        let params = FreeRotationParams {
            extra: 1,
            ..Default::default()
        };
        let r = free_rotation_krylov_with(&p, 2, &params, &[2]).unwrap();
        assert_eq!(r.eigenvalues[0], c64::new(0.0, 0.0));
        assert_eq!(r.attainable_accuracy[0], 0.0);
        // the eigenvector of the exact zero is the cyclic coordinate
        assert_eq!(r.vectors[0][2], c64::new(1.0, 0.0));
        // the partner: simple, far better than the Jordan pair's √ε
        assert!(!r.jordan_limited[1]);
        assert!(r.eigenvalues[1].norm() <= 1e-14, "{}", r.eigenvalues[1]);
        assert!(r.attainable_accuracy[1] <= 1e-14);
        assert_eq!(r.order, 6);
        // a coordinate with stiffness is not cyclic; indices are checked
        for bad in [vec![0], vec![3], vec![2, 2]] {
            assert!(matches!(
                free_rotation_krylov_with(&p, 2, &params, &bad),
                Err(SparseEigenError::Invalid {
                    field: "cyclic",
                    ..
                })
            ));
        }
        assert!(matches!(
            free_rotation_krylov_with(&p, 1, &params, &[2]),
            Err(SparseEigenError::Invalid {
                field: "cyclic",
                ..
            })
        ));
    }

    #[test]
    fn smallest_values_of_a_small_pencil() {
        let p = oscillators();
        let params = FreeRotationParams {
            extra: 1,
            ..Default::default()
        };
        let r = free_rotation_krylov(&p, 2, &params).unwrap();
        // the double zero of the free mass
        assert_eq!(r.eigenvalues.len(), 2);
        for (l, a) in r.eigenvalues.iter().zip(&r.attainable_accuracy) {
            assert!(l.norm() <= *a && *a < 1e-6, "{l} {a}");
        }
        assert!(r.jordan_limited.iter().all(|&j| j));
        // the next values (±2i) bound the rest
        assert!(r.separation > 1.5 && r.separation < 2.0);
        let s = r.spectrum(3, 0);
        assert_eq!((s.finite_count, s.infinite_count), (6, 0));
    }
}
