//! Small operations on the sparse pencil: products with complex and absolute
//! vectors, the relative pencil residual, states removed, and the rank of C_q.

use super::SparseEigenError;
use crate::linalg::Triplets;
use faer::c64;
use faer::sparse::SparseColMat;

pub(super) fn spmv_c(a: &SparseColMat<usize, f64>, x: &[c64]) -> Vec<c64> {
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
pub(super) fn without_states(t: &Triplets, del: &[usize]) -> Triplets {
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

pub(super) fn norm2(x: &[c64]) -> f64 {
    x.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt()
}

/// `|M| x` for a non-negative matrix `|M|` and vector `x`.
pub(super) fn spmv_abs(m: &SparseColMat<usize, f64>, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; m.nrows()];
    for (j, &xj) in x.iter().enumerate() {
        for (&i, &v) in m.row_idx_of_col_raw(j).iter().zip(m.val_of_col(j)) {
            y[i] += v * xj;
        }
    }
    y
}

/// `wᵀ x` (no conjugation).
pub(super) fn dot_t(w: &[c64], x: &[c64]) -> c64 {
    w.iter().zip(x).map(|(a, b)| a * b).sum()
}

/// `‖(A − λE)x‖₂ / ((‖A‖∞ + |λ|‖E‖∞)‖x‖₂)`.
pub(super) fn pencil_residual(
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
