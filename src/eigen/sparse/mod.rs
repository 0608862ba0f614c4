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
//! (Krylov–Schur on `(Aᵀ, Eᵀ)`, same shift and the same LU solved transposed, for
//! the `count` selected values only: the fewest nearest σ that hold them, with the
//! default subspace of that many, e.g. 16 operator applications instead of 24–28 on
//! the flexible rotor) and per eigenvalue
//!
//! * the two-sided Rayleigh quotient `λ_rq = wᵀAx / wᵀEx` (error quadratic in the
//!   vector errors) replaces the Ritz value when the value is well determined;
//! * the componentwise condition number `κ_c = |w|ᵀ(|A| + |λ||E|)|x| / |wᵀEx|`
//!   [1/s] gives the first-order change `f = ε κ_c` of λ under relative
//!   perturbations ε of every assembled summand (what the rounding of assembly
//!   does; `|A|` is taken over the summands before duplicates are added, so that
//!   cancellation counts, plus the partial sums of adding them, which bound the
//!   rounding of the summation itself: `Σ_s |a_s| + (Σ_k ŝ_k²)^(1/2)` per entry,
//!   see `prepare::summand_bounds`). The quotient `wᵀAx / wᵀEx` is evaluated in twice
//!   the working precision (Ogita–Rump–Oishi Dot2): its terms cancel as much, and
//!   evaluated plainly its own rounding (~ε κ_c) made it scatter by 3e-6 over start
//!   vectors on the 4-blade, 300-element rotor; now the values from different
//!   seeds, shifts and tolerances agree to 1e-11 there. The normwise `κ = ‖w‖‖x‖/|wᵀEx|` is reported too but is
//!   far too pessimistic here: ‖A‖ is dominated by stiff axial terms (1e10 N/m)
//!   that do not touch the rigid rotation.
//! * a value is *well determined* if `|λ| > JORDAN_FACTOR·√(ε‖A‖/‖E‖)`, the
//!   two-sided refinement moves it by at most 1 % and `f < |λ|/4` (with cyclic
//!   states removed, [`free_rotation_krylov_with`], the partners of their zeros are
//!   simple even near 0: there `|λ|` is replaced by `max(|λ|, √(ε‖A‖/‖E‖))` and the
//!   first condition dropped); then the
//!   refined value is reported with [`KrylovResult::attainable_accuracy`] =
//!   `max(f, |λ_rq − λ_ritz|)`: the data error, or the solver error estimated by the
//!   refinement step (on fine meshes, where κ grows: on the 1000-element rotor the
//!   values from four different shifts spread by 1.4e-4 while `f` = 1.3e-5 and the
//!   refinement step is 1.1e-4 — measured before the quotient was evaluated in
//!   twice the precision, which removed that spread at 300 elements).
//!   Measured on the 4-blade, 300-element rotor (issue 13): ±0.745 from seeds 1–3,
//!   shifts 0.05 and 0.3 and tolerance 1e-12 agree to 1e-11; perturbing every
//!   summand of M, R, K, C_q by a random relative ε moves it by ≤ 3.6e-8; the same
//!   triplets assembled in reverse order move it by 1.7e-6 — the estimate `f` was
//!   1.1e-6 over the summands alone (optimistic); with the summation's partial sums
//!   (`prepare::summand_bounds`) it is 1.5e-5, conservative
//!   (tests/free_rotation_accuracy.rs checks this at 100 elements per blade).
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

mod guards;
pub mod lowest;
pub(crate) mod ops;
mod prepare;
mod refine;
#[cfg(test)]
mod tests;

pub use ops::constraint_rank;

use super::by_magnitude;
use super::dense::Spectrum;
use super::krylov_schur::{
    krylov_schur_with_operator, shift_invert_operator, KrylovSchurError, KrylovSchurParams,
    KrylovSchurResult, ShiftInvertOperator,
};
use crate::system::SecondOrder;
use faer::c64;
use prepare::prepare;
use refine::{accuracy, back_map, left_refinement, pair_conjugates};

/// Which eigensolver computes the free rotation mode in the pipeline.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Solver {
    /// Deflated dense solver (all finite eigenvalues, O(n³)); see
    /// [`super::dense::deflated`].
    #[default]
    Dense,
    /// Sparse Krylov–Schur shift-and-invert for the free rotation values only
    /// ([`free_rotation_krylov`]); about O(n) for a rotor. With a modes request
    /// ([`crate::analysis::AnalysisOptions::modes`]) also the lowest modes
    /// ([`lowest::lowest_modes`]).
    KrylovSchur,
    /// [`Solver::Dense`] for models of at most
    /// [`crate::analysis::options::AUTO_DENSE_MAX_DOFS`] DOFs, else
    /// [`Solver::KrylovSchur`].
    Auto,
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

/// Restarts of a first right solve before its stagnation is judged (converged
/// solves take a few). A solve that has not converged by then but whose worst wanted
/// residual came within [`STALL_ACCEPT`]·`tol` has reached the floor of attainable
/// accuracy of the iteration on this pencil (issue 13: the 4-blade, 40-element hub
/// block at 12.6316 rpm ended 300 restarts × 6 solves, 94 s CPU, at 1.013e-10 for
/// a tolerance of 1e-10): it is solved again at twice that residual with the same
/// factorization and accepted, the tolerance met reported as
/// [`KrylovResult::accepted_tolerance`]. Each accepted pair still carries its
/// backward error on the original pencil (checked against the 1e-8 of
/// [`crate::eigen::inverse_iteration::BACKWARD_ERROR_TOL`] by the caller) and its
/// condition-based attainable accuracy, which includes the two-sided refinement
/// step and so the solver's error.
pub const STALL_RESTARTS: usize = 40;

/// Largest ratio of the stagnated residual to the tolerance that is accepted (see
/// [`STALL_RESTARTS`]).
pub const STALL_ACCEPT: f64 = 10.0;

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
    /// Also compute the left eigenvectors of the selected values (Krylov–Schur on
    /// `(Aᵀ, Eᵀ)` with the right solve's factorization, solved transposed), giving
    /// condition numbers, the two-sided Rayleigh quotients and the attainable
    /// accuracy from them. Default true.
    pub condition: bool,
    /// Also refine and certify the guard values (the computed values beyond the
    /// `count` wanted, [`KrylovResult::guard_accuracy`]): needed where they are
    /// reported (the pipeline without a modes request). Default true.
    pub guards: bool,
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
            guards: true,
        }
    }
}

/// The free rotation eigenvalues computed by [`free_rotation_krylov`].
#[derive(Clone, Debug)]
pub struct KrylovResult {
    /// The `count` eigenvalues of smallest |λ| [1/s], sorted by (|λ|, Im, Re): the
    /// two-sided Rayleigh quotient where well determined, else the Ritz value.
    pub eigenvalues: Vec<c64>,
    /// Estimated attainable accuracy |δλ| [1/s] per eigenvalue (module docs). With a
    /// modes request the pipeline appends the lowest modes' accuracies
    /// ([`lowest::LowestModes::accuracy`]), index for index with the spectrum.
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
    /// All `nev` computed values (sorted by |λ|) and their residuals: the Ritz
    /// values of the `count` selected ones (refined in `eigenvalues`), then the
    /// guard values, refined with [`FreeRotationParams::guards`] (see
    /// `guard_accuracy`), else Ritz values.
    pub computed: Vec<c64>,
    pub computed_residuals: Vec<f64>,
    /// Structural parts of all `nev` computed eigenvectors (as `computed`).
    pub computed_vectors: Vec<Vec<c64>>,
    /// Accuracy |δλ| [1/s] of each guard value `computed[eigenvalues.len()..]`,
    /// index for index: with [`FreeRotationParams::guards`] the two-sided,
    /// condition-aware `|μ − λ| + ε κ_c` of the cluster refinement (infinite where
    /// it could not be made; the normwise estimate at or below the Jordan floor or
    /// without `condition`), else empty.
    pub guard_accuracy: Vec<f64>,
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
    /// Krylov–Schur tolerance the Ritz pairs met: [`FreeRotationParams::tol`], or,
    /// where the iteration stagnated just above it, twice the smallest residual it
    /// reached (at most [`STALL_ACCEPT`]·`tol`; see [`STALL_RESTARTS`]).
    pub accepted_tolerance: f64,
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
            accuracy: vec![],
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

/// The radius [1/s] inside which a shift-invert solve at real shift `sigma` found
/// every eigenvalue: anything not computed has |λ − σ| ≥ ρ = max |λᵢ − σ| over the
/// computed `values`, hence |λ| ≥ ρ − |σ|; infinite when the solve computed every
/// finite eigenvalue (`complete`).
pub(super) fn certified_radius(values: &[c64], sigma: f64, complete: bool) -> f64 {
    if complete {
        return f64::INFINITY;
    }
    let rho = values
        .iter()
        .map(|l| (l - c64::new(sigma, 0.0)).norm())
        .fold(0.0, f64::max);
    rho - sigma.abs()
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

/// One right solve of [`krylov_core`] with its factorization of `A − σE` (kept for
/// the left solve); with `judge_stall`, a solve that stagnated within
/// [`STALL_ACCEPT`]·`ks.tol` is repeated at twice the residual reached, which then
/// is `ks.tol` (see [`STALL_RESTARTS`]).
fn solve_right<'a>(
    ab: faer::sparse::SparseColMatRef<'a, usize, f64>,
    eb: faer::sparse::SparseColMatRef<'a, usize, f64>,
    ks: &mut KrylovSchurParams,
    judge_stall: bool,
) -> Result<(KrylovSchurResult, ShiftInvertOperator<'a>), KrylovSchurError> {
    let op = shift_invert_operator(ab, eb, ks)?;
    let (res, op) = krylov_schur_with_operator(ab, eb, op, ks);
    match res {
        Err(KrylovSchurError::NotConverged { max_residual, .. })
            if judge_stall && max_residual <= STALL_ACCEPT * ks.tol =>
        {
            ks.tol = 2.0 * max_residual;
            let (res, op) = krylov_schur_with_operator(ab, eb, op, ks);
            res.map(|r| (r, op))
        }
        other => other.map(|r| (r, op)),
    }
}

/// The Krylov–Schur solve of [`free_rotation_krylov_with`] on the pencil without the
/// position states `cyclic` (sorted; their columns of K and C_q are zero): up to
/// `params.attempts` right solves, growing the shift (singular `A − σE`), the
/// subspace (no convergence) or the guard values (no certificate), then the
/// refinement of the first certified one.
fn krylov_core(
    p: &SecondOrder,
    count: usize,
    params: &FreeRotationParams,
    cyclic: &[usize],
) -> Result<KrylovResult, SparseEigenError> {
    let prep = prepare(p, count, params, cyclic)?;
    let (order, finite) = (prep.order, prep.finite);
    let mut sigma = params.shift;
    let mut extra = params.extra;
    let mut ncv = params.ncv;
    let mut last = String::from("no solve attempted");
    let mut last_err = None;
    // the first solve judges stagnation after STALL_RESTARTS restarts
    let mut budget = params.max_restarts.min(STALL_RESTARTS);
    for attempt in 1..=params.attempts.max(1) {
        let nev = (count + extra).min(finite).min(order - 2);
        let mut ks = KrylovSchurParams {
            nev,
            shift: c64::new(sigma, 0.0),
            ncv: Some(ncv.unwrap_or(default_ncv(nev)).min(order - 1)),
            tol: params.tol,
            max_restarts: budget,
            seed: params.seed,
        };
        // one factorization of A − σE serves the right solve and (transposed) the left
        let (ab, eb) = (prep.ab_sp.as_ref(), prep.eb_sp.as_ref());
        let solved = solve_right(ab, eb, &mut ks, budget < params.max_restarts);
        budget = params.max_restarts;
        let (res, op) = match solved {
            Ok(pair) => pair,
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
        let separation = certified_radius(&res.eigenvalues, sigma, nev == finite);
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
        let mut b = back_map(&prep, cyclic, &res, &idx);
        // left eigenvectors: Krylov–Schur on the transposed pencil, same shift and
        // factorization, for the selected values only: the `nev_left` nearest σ
        // (res is sorted by |λ − σ|) hold the `count` of smallest |λ|
        let nev_left = 1 + idx[..count].iter().copied().max().unwrap_or(0);
        let ks_left = KrylovSchurParams {
            nev: nev_left,
            ncv: Some(default_ncv(nev_left).min(order - 1)),
            ..ks.clone()
        };
        let left = left_refinement(&prep, &ks_left, op, nev_left, &b, count);
        let mut acc = accuracy(&prep, cyclic, &b, &left, count);
        pair_conjugates(&b.values, &mut acc, count);
        // the guard values are reported too (a spectrum without a modes request)
        let guard_accuracy = if params.guards {
            guards::certify_guards(&prep, cyclic, &mut b, count)
        } else {
            vec![]
        };
        // final order by (|λ|, Im, Re)
        let mut ord: Vec<usize> = (0..count).collect();
        ord.sort_by(|&i, &j| by_magnitude(&acc.values[i], &acc.values[j]));
        let pick = |v: &[c64]| ord.iter().map(|&i| v[i]).collect::<Vec<_>>();
        let pick_f = |v: &[f64]| ord.iter().map(|&i| v[i]).collect::<Vec<_>>();
        return Ok(KrylovResult {
            eigenvalues: pick(&acc.values),
            attainable_accuracy: pick_f(&acc.attainable),
            jordan_limited: ord.iter().map(|&i| acc.jordan_limited[i]).collect(),
            ritz_values: pick(&b.values[..count]),
            guard_accuracy,
            residuals: pick_f(&b.residuals[..count]),
            condition: ord.iter().map(|&i| left.condition[i]).collect(),
            componentwise_condition: ord.iter().map(|&i| left.componentwise[i]).collect(),
            vectors: ord.iter().map(|&i| b.vectors[i].clone()).collect(),
            computed: b.values,
            computed_residuals: b.residuals,
            computed_vectors: b.vectors,
            shift: sigma,
            separation,
            jordan_accuracy: jordan_bound(prep.norm_a, prep.norm_e),
            norm_a: prep.norm_a,
            norm_e: prep.norm_e,
            order: prep.full_order,
            nnz_a: prep.a_sp.compute_nnz(),
            nnz_e: prep.e_sp.compute_nnz(),
            constraint_rank: prep.constraint_rank,
            restarts: res.restarts,
            operator_applications: res.operator_applications,
            left_operator_applications: left.operator_applications,
            solves: attempt,
            accepted_tolerance: ks.tol,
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
