//! Checking and refining eigenpairs on the full sparse descriptor pencil (Eq. 12).
//!
//! Every pair `(λ, x)` a solver reports carries its backward error
//!
//! ```text
//! η = ‖(A − λE)x‖₂ / ((‖A‖∞ + |λ|‖E‖∞) ‖x‖₂)
//! ```
//!
//! on the original (unscaled) pencil. A dense pair with `η > REFINE_ABOVE` is refined
//! by a few steps of Rayleigh-quotient iteration `x ← (A − σE)⁻¹E x` with σ next to
//! the current λ (one complex sparse LU per step, [`crate::linalg::sparse_lu`]) and the update
//! `λ = (Ex)ᴴAx / ‖Ex‖²` (the λ of least residual for the new x); a pair still above
//! [`BACKWARD_ERROR_TOL`] afterwards is an error ([`super::dense::EigenError::Inaccurate`]):
//! no result is written with a failed residual check.

use super::dense::EigenError;
use faer::c64;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::SparseColMatRef;
use faer::sparse::{SparseColMat, Triplet};

/// Largest backward error η of a reported eigenpair (both solvers). Measured: the
/// Krylov–Schur pairs have η ≤ 1e-12 on every paper case and mesh; the dense pairs
/// of the low modes ~1e-16, of the stiffest modes of a model with rotary inertia
/// × 1e-8 up to 1e-9 before refinement. A backward error of 1e-8 relative to ‖A‖
/// (the axial stiffness) is far below the uncertainty of any model's data.
pub const BACKWARD_ERROR_TOL: f64 = 1e-8;

/// Dense pairs with η above this are refined by inverse iteration (stiff modes of
/// the shift-inverted dense solve; the low modes are typically at 1e-16).
pub const REFINE_ABOVE: f64 = 1e-14;

/// A refined eigenvalue that moved by more than this fraction of |λ| is discarded
/// (the refinement converged to another eigenvalue).
pub const MAX_REFINEMENT_MOVE: f64 = 1e-2;

/// Backward error on the balanced pencil above which a dense pair is refined.
pub const BALANCED_REFINE_ABOVE: f64 = 1e-12;

/// Rayleigh-quotient iteration steps (one sparse LU each) per refined pair.
pub const REFINE_STEPS: usize = 8;

/// faer's plain sparse LU (partial pivoting) of `A − σE`. Not the bordered
/// [`crate::linalg::sparse_lu::SparseLu`]: next to an eigenvalue its sparse block
/// can be nearly singular, and the Schur complement then loses the accuracy inverse
/// iteration needs (measured: refined stiff pairs drifted to low modes). The dense
/// path only handles small models, where the plain LU's fill does not matter.
///
/// `symbolic` keeps the symbolic analysis (ordering and structure) of the last
/// matrix: every shift of one pencil has the same sparsity, so it is analysed once
/// and only refactored numerically (the same factorization as a fresh `sp_lu`,
/// bitwise: the analysis uses the structure alone). A different structure is
/// analysed again.
pub(crate) fn shifted_lu(
    a: SparseColMatRef<'_, usize, f64>,
    e: SparseColMatRef<'_, usize, f64>,
    sigma: c64,
    symbolic: &mut Option<SymbolicShift>,
) -> Result<faer::sparse::linalg::solvers::Lu<usize, c64>, String> {
    let n = a.nrows();
    let mut trip = Vec::with_capacity(a.compute_nnz() + e.compute_nnz());
    for j in 0..n {
        for (&i, &v) in a.row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
            trip.push(Triplet::new(i, j, c64::new(v, 0.0)));
        }
        for (&i, &v) in e.row_idx_of_col_raw(j).iter().zip(e.val_of_col(j)) {
            trip.push(Triplet::new(i, j, -sigma * v));
        }
    }
    let m = SparseColMat::<usize, c64>::try_new_from_triplets(n, n, &trip)
        .map_err(|err| format!("assembling A − σE: {err:?}"))?;
    let fail = |err: faer::sparse::linalg::LuError| format!("sparse LU of A − σE: {err:?}");
    let structure = m.symbolic();
    let same = symbolic
        .as_ref()
        .is_some_and(|s| s.col_ptr == structure.col_ptr() && s.row_idx == structure.row_idx());
    if !same {
        *symbolic = Some(SymbolicShift {
            col_ptr: structure.col_ptr().to_vec(),
            row_idx: structure.row_idx().to_vec(),
            lu: SymbolicLu::try_new(structure).map_err(|err| fail(err.into()))?,
        });
    }
    let lu = symbolic.as_ref().map(|s| s.lu.clone()).expect("set above");
    Lu::try_new_with_symbolic(lu, m.as_ref()).map_err(fail)
}

/// The symbolic LU of one structure of `A − σE` (see [`shifted_lu`]).
pub(crate) struct SymbolicShift {
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    lu: SymbolicLu<usize>,
}

/// `y = A x` for a real sparse `A` and a complex `x`.
pub(crate) fn spmv(a: SparseColMatRef<'_, usize, f64>, x: &[c64]) -> Vec<c64> {
    let mut y = vec![c64::new(0.0, 0.0); a.nrows()];
    for (j, &xj) in x.iter().enumerate() {
        for (&i, &v) in a.row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
            y[i] += xj * v;
        }
    }
    y
}

/// `‖(A − λE)x‖₂ / ((‖A‖∞ + |λ|‖E‖∞)‖x‖₂)`.
pub fn backward_error(
    a: SparseColMatRef<'_, usize, f64>,
    e: SparseColMatRef<'_, usize, f64>,
    norm_a: f64,
    norm_e: f64,
    lambda: c64,
    x: &[c64],
) -> f64 {
    let mut r = vec![c64::new(0.0, 0.0); x.len()];
    for (j, &xj) in x.iter().enumerate() {
        for (&i, &v) in a.row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
            r[i] += xj * v;
        }
        let lx = lambda * xj;
        for (&i, &v) in e.row_idx_of_col_raw(j).iter().zip(e.val_of_col(j)) {
            r[i] -= lx * v;
        }
    }
    let rn = r.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
    let xn = x.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
    rn / ((norm_a + lambda.norm() * norm_e) * xn)
}

/// Refines the pair `(lambda, x)` (full state `x = [z; λz; γ]`) by inverse iteration;
/// returns the best pair seen (smallest η) with its η. `x` is overwritten.
pub fn refine(
    a: SparseColMatRef<'_, usize, f64>,
    e: SparseColMatRef<'_, usize, f64>,
    norm_a: f64,
    norm_e: f64,
    lambda: c64,
    x: &mut Vec<c64>,
) -> Result<(c64, f64), EigenError> {
    refine_with(a, e, norm_a, norm_e, lambda, x, &mut None)
}

/// [`refine`] reusing (and updating) the symbolic LU of `A − σE` in `symbolic`.
fn refine_with(
    a: SparseColMatRef<'_, usize, f64>,
    e: SparseColMatRef<'_, usize, f64>,
    norm_a: f64,
    norm_e: f64,
    lambda: c64,
    x: &mut Vec<c64>,
    symbolic: &mut Option<SymbolicShift>,
) -> Result<(c64, f64), EigenError> {
    let mut best = (lambda, backward_error(a, e, norm_a, norm_e, lambda, x));
    let mut best_x = x.clone();
    // Rayleigh-quotient iteration: σ next to the current λ (not on it: an exactly
    // singular A − σE could have a zero pivot), refactored every step, since the
    // starting λ of a stiff mode may be off by more than the spread of its cluster
    let mut lam = lambda;
    let mut y = vec![c64::new(0.0, 0.0); x.len()];
    for _ in 0..REFINE_STEPS {
        let sigma = lam + c64::new(0.6, 0.8) * (1e-12 * lam.norm().max(1e-8));
        let lu = shifted_lu(a, e, sigma, symbolic)
            .map_err(|err| EigenError::Decomposition(format!("refining λ = {lambda}: {err}")))?;
        y = spmv(e, x);
        lu.solve_in_place(faer::MatMut::from_column_major_slice_mut(
            &mut y,
            x.len(),
            1,
        ));
        let yn = y.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
        if !(yn.is_finite() && yn > 0.0) {
            break;
        }
        for (xi, yi) in x.iter_mut().zip(&y) {
            *xi = yi / yn;
        }
        // λ minimizing ‖(A − λE)x‖₂ for the new x: (Ex)ᴴAx / ‖Ex‖²
        let (ax, ex) = (spmv(a, x), spmv(e, x));
        let exx: f64 = ex.iter().map(|v| v.norm_sqr()).sum();
        if exx == 0.0 {
            break;
        }
        lam = ex.iter().zip(&ax).map(|(u, v)| u.conj() * v).sum::<c64>() / exx;
        let eta = backward_error(a, e, norm_a, norm_e, lam, x);
        if eta < best.1 {
            best = (lam, eta);
            best_x.clone_from(x);
        }
        if best.1 <= 0.1 * REFINE_ABOVE {
            break;
        }
    }
    *x = best_x;
    Ok(best)
}

/// The full descriptor pencil of one block, original and balanced.
pub(crate) struct FullPencil {
    /// Structural DOFs n and constraint rows m of the second-order system.
    pub n: usize,
    pub m: usize,
    pub a: SparseColMat<usize, f64>,
    pub e: SparseColMat<usize, f64>,
    pub ab: SparseColMat<usize, f64>,
    pub eb: SparseColMat<usize, f64>,
    /// Entrywise |A|, |E| over the stored summands (duplicates not cancelled).
    pub a_abs: SparseColMat<usize, f64>,
    pub e_abs: SparseColMat<usize, f64>,
    pub dr: Vec<f64>,
    pub dc: Vec<f64>,
    /// ∞-norms of the original (A, E) and of the balanced pencil.
    pub norm_a: f64,
    pub norm_e: f64,
    pub nab: f64,
    pub neb: f64,
}

impl FullPencil {
    /// The pencil of `p` with the ∞-norms `norm_a`, `norm_e` of its original form.
    pub fn new(p: &crate::system::SecondOrder, norm_a: f64, norm_e: f64) -> Self {
        let (a, e) = p.descriptor();
        let (dr, dc) = a.ruiz(&e, 8);
        let (ab, eb) = (a.scaled(&dr, &dc), e.scaled(&dr, &dc));
        let (nab, neb) = (ab.norm_inf(), eb.norm_inf());
        let abs = |t: &crate::linalg::Triplets| crate::linalg::Triplets {
            nrows: t.nrows,
            ncols: t.ncols,
            entries: t.entries.iter().map(|&(i, j, v)| (i, j, v.abs())).collect(),
        };
        FullPencil {
            n: p.n(),
            m: p.m(),
            a_abs: abs(&a).to_sparse(),
            e_abs: abs(&e).to_sparse(),
            a: a.to_sparse(),
            e: e.to_sparse(),
            ab: ab.to_sparse(),
            eb: eb.to_sparse(),
            dr,
            dc,
            norm_a,
            norm_e,
            nab,
            neb,
        }
    }

    /// The attainable accuracy of a defective value, `√(ε‖A‖/‖E‖)`.
    pub(crate) fn jordan(&self) -> f64 {
        (f64::EPSILON * self.norm_a / self.norm_e.max(f64::MIN_POSITIVE)).sqrt()
    }

    /// The normwise estimate `max(η, ε)(‖A‖ + |λ|‖E‖)/‖E‖` (no condition number).
    pub(crate) fn normwise(&self, eta: f64, l: c64) -> f64 {
        let ne = self.norm_e.max(f64::MIN_POSITIVE);
        eta.max(f64::EPSILON) * (self.norm_a + l.norm() * ne) / ne
    }
}

/// A dense eigenpair being checked: λ, the structural part z (unit 2-norm), its
/// backward error η and the multipliers γ.
pub type DensePair = (c64, Vec<c64>, f64, Vec<c64>);

/// Refines, in place, every selected pair (`selected[i]`) of `p`'s dense spectrum
/// whose backward error on the
/// original pencil exceeds [`REFINE_ABOVE`] or on the balanced pencil exceeds
/// [`BALANCED_REFINE_ABOVE`] (z renormalized to unit 2-norm, γ and η updated), and
/// checks them all against [`BACKWARD_ERROR_TOL`] (on the original pencil; the
/// balanced one only decides what is refined: the stiffest modes of extreme models
/// stay at ~1e-7 there, measured on the rotary inertia × 1e-8 repro at 2.7e8 1/s).
/// `norm_a`, `norm_e`: ∞-norms of the original pencil. Pairs not selected are left
/// as they are, unchecked ([`super::dense::Refine`]).
///
/// The refinement (Rayleigh-quotient iteration) runs on the Ruiz-balanced pencil
/// `(D_r A D_c, D_r E D_c)` (powers of two: exact), whose normwise backward error is
/// close to a componentwise one. On the original pencil ‖A‖ is the axial stiffness,
/// and a normwise η ~ 1e-13 there still admits pairs that are far from any
/// eigenvalue of a model with tiny rotary inertia (measured: refined in the
/// unbalanced norm, stiff pairs drifted to spurious values such as 9.1 − 7.4i).
pub(crate) fn refine_dense_pairs(
    fp: &FullPencil,
    pairs: &mut [DensePair],
    selected: &[bool],
) -> Result<(), EigenError> {
    let (n, m) = (fp.n, fp.m);
    let (norm_a, norm_e, nab, neb, dc) = (fp.norm_a, fp.norm_e, fp.nab, fp.neb, &fp.dc);
    let (a, e, ab, eb) = (&fp.a, &fp.e, &fp.ab, &fp.eb);
    let state = |lam: c64, z: &[c64], gamma: &[c64]| -> Vec<c64> {
        z.iter()
            .copied()
            .chain(z.iter().map(|v| *v * lam))
            .chain(gamma.iter().copied())
            .take(2 * n + m)
            .zip(dc)
            .map(|(v, d)| v / d)
            .collect()
    };
    // one symbolic analysis of A − σE for every refined pair
    let mut symbolic = None;
    for ((lam, z, eta, gamma), _) in pairs.iter_mut().zip(selected).filter(|(_, &s)| s) {
        let mut xb = state(*lam, z, gamma);
        let eta_b = backward_error(ab.as_ref(), eb.as_ref(), nab, neb, *lam, &xb);
        if *eta <= REFINE_ABOVE && eta_b <= BALANCED_REFINE_ABOVE {
            continue;
        }
        let (l, rb) = refine_with(
            ab.as_ref(),
            eb.as_ref(),
            nab,
            neb,
            *lam,
            &mut xb,
            &mut symbolic,
        )?;
        let x: Vec<c64> = xb.iter().zip(dc).map(|(v, d)| v * d).collect();
        let r = backward_error(a.as_ref(), e.as_ref(), norm_a, norm_e, l, &x);
        // a refinement that lands elsewhere (another eigenvalue of a stiff cluster,
        // or a spurious pair of small backward error) is discarded
        let moved = (l - *lam).norm() > MAX_REFINEMENT_MOVE * lam.norm();
        if moved || (r >= *eta && rb >= eta_b) {
            if *eta > BACKWARD_ERROR_TOL {
                return Err(EigenError::Inaccurate {
                    lambda: *lam,
                    backward_error: *eta,
                    balanced_backward_error: eta_b,
                    refined: if moved {
                        "inverse-iteration refinement, which converged elsewhere"
                    } else {
                        "inverse-iteration refinement, which did not reduce it"
                    },
                });
            }
            continue;
        }
        if r > BACKWARD_ERROR_TOL {
            return Err(EigenError::Inaccurate {
                lambda: l,
                backward_error: r,
                balanced_backward_error: rb,
                refined: "inverse-iteration refinement",
            });
        }
        let zn = x[..n].iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
        if zn > 0.0 {
            for (zi, xi) in z.iter_mut().zip(&x[..n]) {
                *zi = xi / zn;
            }
            for (gi, xi) in gamma.iter_mut().zip(&x[2 * n..]) {
                *gi = xi / zn;
            }
        }
        (*lam, *eta) = (l, r);
    }
    Ok(())
}
