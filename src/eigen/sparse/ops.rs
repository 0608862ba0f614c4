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

/// Largest dense C_q (m·n entries, 128 MB) whose rank is taken from its singular
/// values; above it the rank is found by sparse elimination (issue 13: the dense
/// matrix of 1000 blades is 4.6 GB and its SVD O(m²n), > 150 s at 250 blades).
pub const DENSE_RANK_MAX_ENTRIES: usize = 1 << 24;

/// Rank of the constraint Jacobian (m × n, m ≪ n). Up to
/// [`DENSE_RANK_MAX_ENTRIES`] from the singular values of the dense m × n matrix
/// (cost O(m²n); no n × n matrix), with the tolerance of the dense path:
/// `σ_i > 1e-10 · σ_max · max(m, n)`; above it by [`sparse_constraint_rank`].
pub fn constraint_rank(cq: &Triplets) -> Result<usize, SparseEigenError> {
    let (m, n) = (cq.nrows, cq.ncols);
    if m == 0 || n == 0 {
        return Ok(0);
    }
    if m.saturating_mul(n) > DENSE_RANK_MAX_ENTRIES {
        return sparse_constraint_rank(cq);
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

/// Rank of C_q by sparse elimination of its rows in order
/// ([`crate::linalg::row_basis`], relative tolerance 1e-9), memory and time linear in
/// the number of blades. Columns shared by many rows (the hub's, which every root
/// joint touches: more than 4× the mean row count of a column, plus 8) are pivots of
/// last resort, so that fill stays within one blade's joints.
pub fn sparse_constraint_rank(cq: &Triplets) -> Result<usize, SparseEigenError> {
    let mut count = vec![0usize; cq.ncols];
    for &(_, c, _) in &cq.entries {
        count[c] += 1;
    }
    let used = count.iter().filter(|&&k| k > 0).count().max(1);
    let dense_above = 4.0 * cq.entries.len() as f64 / used as f64 + 8.0;
    let late: Vec<usize> = (0..cq.ncols)
        .filter(|&c| count[c] as f64 > dense_above)
        .collect();
    crate::linalg::row_basis::rank(cq.nrows, cq.ncols, &cq.entries, &late)
        .ok_or_else(|| SparseEigenError::Rank("non-finite entries in C_q".into()))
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

/// `Σ_i |w_i| (|A||x| + |λ||E||x|)_i` for a right vector `x` and a left vector `w` of
/// the pencil (A, E), `a_abs` / `e_abs` the entrywise absolute values of A and E and
/// `lambda_norm` = |λ| [1/s]: divided by |wᵀEx| it is the componentwise condition
/// number of λ (first-order perturbation of every entry by ε times its size).
pub(crate) fn componentwise_numerator(
    a_abs: &SparseColMat<usize, f64>,
    e_abs: &SparseColMat<usize, f64>,
    x: &[c64],
    w: &[c64],
    lambda_norm: f64,
) -> f64 {
    let xa: Vec<f64> = x.iter().map(|v| v.norm()).collect();
    let wa: Vec<f64> = w.iter().map(|v| v.norm()).collect();
    let (axa, exa) = (spmv_abs(a_abs, &xa), spmv_abs(e_abs, &xa));
    wa.iter()
        .zip(axa.iter().zip(&exa))
        .map(|(wi, (p, q))| wi * (p + lambda_norm * q))
        .sum()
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

#[cfg(test)]
mod rank_tests {
    use super::*;

    /// A rotor-like C_q: every joint row touches the hub's six columns and one
    /// blade's; some rows are sums of others (rank deficiency known by construction).
    fn rotor_like(blades: usize) -> (Triplets, usize) {
        let n = 6 + 12 * blades;
        let mut t = Triplets::new(0, n);
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut rows: Vec<Vec<(usize, f64)>> = vec![];
        for b in 0..blades {
            for k in 0..5 {
                let mut r: Vec<(usize, f64)> = (0..6).map(|c| (c, rnd())).collect();
                r.extend((0..12).map(|c| (6 + 12 * b + c, rnd() + if c == k { 2.0 } else { 0.0 })));
                rows.push(r);
            }
            // a dependent row: the sum of the blade's first two
            let mut d = rows[rows.len() - 5].clone();
            d.extend(rows[rows.len() - 4].iter().copied());
            rows.push(d);
        }
        for (i, r) in rows.iter().enumerate() {
            for &(c, v) in r {
                t.entries.push((i, c, v));
            }
        }
        t.nrows = rows.len();
        (t, 5 * blades)
    }

    #[test]
    fn sparse_and_dense_ranks_agree() {
        for blades in [3, 40] {
            let (t, want) = rotor_like(blades);
            assert_eq!(constraint_rank(&t).unwrap(), want, "dense, {blades} blades");
            assert_eq!(
                sparse_constraint_rank(&t).unwrap(),
                want,
                "sparse, {blades} blades"
            );
        }
    }

    #[test]
    fn a_thousand_blades_take_the_sparse_path() {
        let (t, want) = rotor_like(1000);
        assert!(t.nrows * t.ncols > DENSE_RANK_MAX_ENTRIES);
        let t0 = std::time::Instant::now();
        assert_eq!(constraint_rank(&t).unwrap(), want);
        assert!(t0.elapsed().as_secs_f64() < 5.0, "{:?}", t0.elapsed());
    }
}

/// A sum in twice the working precision (Ogita, Rump & Oishi, "Accurate sum and
/// dot product", SIAM J. Sci. Comput. 26 (2005), Algorithm Dot2): every product and
/// partial sum carries its rounding error along (error-free transformations
/// TwoProduct by FMA and TwoSum), so the result is as accurate as if computed in
/// ~106-bit arithmetic and then rounded: `|err| ≤ ε|s| + γ²·Σ|terms|`.
#[derive(Clone, Copy, Default)]
struct Dot2 {
    s: f64,
    c: f64,
}

impl Dot2 {
    /// Adds `a·b·c` (the product `a·b` exactly, then its product with `c` exactly,
    /// the second-order remainder rounded).
    fn add3(&mut self, a: f64, b: f64, c: f64) {
        let p = a * b;
        let e = a.mul_add(b, -p);
        let q = p * c;
        let f = p.mul_add(c, -q);
        let s = self.s + q;
        let z = s - self.s;
        let es = (self.s - (s - z)) + (q - z);
        self.s = s;
        self.c += es + f + e * c;
    }

    fn value(self) -> f64 {
        self.s + self.c
    }
}

/// The bilinear form `wᵀ M x` [complex] over the stored entries of `m`, summed in
/// twice the working precision ([`Dot2`]): the two-sided Rayleigh quotient
/// `wᵀAx / wᵀEx` of a value whose terms cancel (κ_c large, the hub rows of a
/// finely meshed rotor) is then not limited by the rounding of its own evaluation,
/// which is of order ε·|w|ᵀ|M||x| times the square root of the number of terms
/// (measured, issue 13: on the 4-blade, 300-element rotor the plainly evaluated
/// quotient of ±0.745 scattered by 3e-6 over start vectors while ε κ_c = 1.1e-6).
pub(super) fn bilinear_accurate(m: &SparseColMat<usize, f64>, w: &[c64], x: &[c64]) -> c64 {
    let (mut re, mut im) = (Dot2::default(), Dot2::default());
    for (j, &xj) in x.iter().enumerate().take(m.ncols()) {
        for (&i, &v) in m.row_idx_of_col_raw(j).iter().zip(m.val_of_col(j)) {
            let wi = w[i];
            // w_i v x_j = v (wr xr − wi xi) + i v (wr xi + wi xr)
            re.add3(v, wi.re, xj.re);
            re.add3(-v, wi.im, xj.im);
            im.add3(v, wi.re, xj.im);
            im.add3(v, wi.im, xj.re);
        }
    }
    c64::new(re.value(), im.value())
}
