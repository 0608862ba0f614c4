//! The shifted descriptor matrix `S = A − σE` condensed onto its structural part:
//! the kinematic rows `q̇ = v` of Eq. (12) eliminate the velocities, and the LU is
//! taken of the order-`n + m` matrix `[K + σR + σ²M, C_qᵀ; C_q, 0]` (balanced, with
//! signs as `S` has them) instead of the order-`2n + m` pencil.
//!
//! # Why
//!
//! Row `r` of the first block of `S` is `−σ d_r x_r + e_r y_{v(r)} = b_r` (one
//! position, one velocity; `d_r`, `e_r` the balancing of the identities). A sparse
//! LU of the whole of `S` orders its columns by COLAMD and pivots by rows, and the
//! tiny `−σ` diagonal makes it pivot on the identity entries: it never finds that
//! order by itself, and pays for the symbolic analysis and fill of twice the order.
//! Eliminating every such row with its velocity as pivot — the identity entry
//! `e_r`, far from zero after balancing, so the elimination is stable — leaves
//!
//! ```text
//! S̃ = H − G D⁻¹ F,   D = diag(e_r),  F: the positions' −σ d_r,
//! G, H: the velocity and other columns of the remaining rows,
//! ```
//!
//! with the pattern of the stiffness / damping / mass / constraint blocks (banded
//! for a beam), half the order. Solving `S x = b`: `b̃ = b₂ − G D⁻¹ b₁`,
//! `S̃ x₂ = b̃`, `y = D⁻¹ (b₁ − F x₂)`; with `Sᵀ`: `S̃ᵀ u₂ = c₂ − Fᵀ D⁻¹ c₁`,
//! `u₁ = D⁻¹ (c₁ − Gᵀ u₂)`. The same operator `S⁻¹` as a factorization of `S`,
//! to rounding.
//!
//! # Which rows
//!
//! The longest leading run `0..k` of rows, each with one stored entry in a column
//! `≥ k` (the velocity, nonzero) and at most one more, on its diagonal (the
//! position); velocities distinct. Nothing else is assumed: a matrix without such
//! rows is factored whole ([`Condensed::new`] returns `None`).

use crate::linalg::sparse_lu::{SparseLu, SparseLuError};
use faer::sparse::{SparseColMat, SparseColMatRef, SymbolicSparseColMat};
use faer::{Mat, MatMut};

const NONE: usize = usize::MAX;

/// Smallest share of eliminated rows for which condensing pays (below it the
/// matrix is factored whole).
const MIN_SHARE: f64 = 0.2;

/// `S⁻¹` (and `S⁻ᵀ`) by elimination of the kinematic rows (module docs).
pub(super) struct Condensed {
    /// Order of `S` and number `k` of eliminated rows (rows `0..k`).
    n: usize,
    k: usize,
    /// Per eliminated row `r`: its velocity column, `D_r = s[r, v(r)]` and the
    /// position coefficient `F_r = s[r, r]` (0 if not stored).
    vel: Vec<usize>,
    d: Vec<f64>,
    f: Vec<f64>,
    /// The columns of `S̃`: `cols[c]` is the column of `S`; `S̃`'s rows are `k..n`.
    cols: Vec<usize>,
    /// `G`: column `v(r)` of `S` in rows `k..n` (row indices already shifted by
    /// `−k`), in compressed form over the eliminated rows.
    g_ptr: Vec<usize>,
    g_row: Vec<usize>,
    g_val: Vec<f64>,
    lu: SparseLu<f64>,
}

impl Condensed {
    /// Condenses and factors `s` (square, sorted columns); `None` when fewer than
    /// `MIN_SHARE · n` leading rows are kinematic, `Some(Err)` if `S̃` is singular.
    pub(super) fn new(s: SparseColMatRef<'_, usize, f64>) -> Option<Result<Self, SparseLuError>> {
        let n = s.nrows();
        let k = kinematic_rows(s);
        if k == 0 || (k as f64) < MIN_SHARE * n as f64 {
            return None;
        }
        let (mut vel, mut d, mut f) = (vec![NONE; k], vec![0.0; k], vec![0.0; k]);
        let mut owner = vec![NONE; n]; // velocity column → its eliminated row
        for j in 0..n {
            for (&i, &v) in s.row_idx_of_col_raw(j).iter().zip(s.val_of_col(j)) {
                if i < k {
                    if j == i {
                        f[i] = v;
                    } else {
                        vel[i] = j;
                        d[i] = v;
                        owner[j] = i;
                    }
                }
            }
        }
        // G: the velocity columns below the kinematic rows
        let mut g_ptr = vec![0usize];
        let (mut g_row, mut g_val) = (vec![], vec![]);
        for &v in &vel {
            for (&i, &x) in s.row_idx_of_col_raw(v).iter().zip(s.val_of_col(v)) {
                if i >= k {
                    g_row.push(i - k);
                    g_val.push(x);
                }
            }
            g_ptr.push(g_row.len());
        }
        // S̃ column by column: column r < k merges s[k.., r] with −(F_r/D_r) G_r
        let cols: Vec<usize> = (0..n).filter(|&j| owner[j] == NONE).collect();
        let m = n - k;
        let mut cp = Vec::with_capacity(cols.len() + 1);
        let (mut ri, mut rv) = (vec![], vec![]);
        cp.push(0usize);
        for &j in &cols {
            let (rs, vs) = (s.row_idx_of_col_raw(j), s.val_of_col(j));
            let lo = rs.partition_point(|&i| i < k);
            let (rs, vs) = (&rs[lo..], &vs[lo..]);
            if j < k && f[j] != 0.0 {
                let c = f[j] / d[j];
                let (gr, gv) = (
                    &g_row[g_ptr[j]..g_ptr[j + 1]],
                    &g_val[g_ptr[j]..g_ptr[j + 1]],
                );
                let (mut p, mut q) = (0, 0);
                while p < rs.len() || q < gr.len() {
                    let a = rs.get(p).map_or(NONE, |&i| i - k);
                    let b = gr.get(q).copied().unwrap_or(NONE);
                    if a == b {
                        ri.push(a);
                        rv.push(vs[p] - c * gv[q]);
                        p += 1;
                        q += 1;
                    } else if a < b {
                        ri.push(a);
                        rv.push(vs[p]);
                        p += 1;
                    } else {
                        ri.push(b);
                        rv.push(-c * gv[q]);
                        q += 1;
                    }
                }
            } else {
                ri.extend(rs.iter().map(|&i| i - k));
                rv.extend_from_slice(vs);
            }
            cp.push(ri.len());
        }
        let reduced = SparseColMat::new(SymbolicSparseColMat::new_checked(m, m, cp, None, ri), rv);
        Some(SparseLu::new(reduced.as_ref()).map(|lu| Self {
            n,
            k,
            vel,
            d,
            f,
            cols,
            g_ptr,
            g_row,
            g_val,
            lu,
        }))
    }

    /// Order of `S̃`.
    pub(super) fn reduced_order(&self) -> usize {
        self.n - self.k
    }

    /// `rhs ← S⁻¹ rhs` (every column).
    pub(super) fn solve_in_place(&self, mut rhs: MatMut<'_, f64>) {
        let (k, m) = (self.k, self.n - self.k);
        let mut w = Mat::<f64>::zeros(m, rhs.ncols());
        for c in 0..rhs.ncols() {
            // b̃ = b₂ − G D⁻¹ b₁
            for i in 0..m {
                w[(i, c)] = rhs[(k + i, c)];
            }
            for r in 0..k {
                let t = rhs[(r, c)] / self.d[r];
                if t != 0.0 {
                    for p in self.g_ptr[r]..self.g_ptr[r + 1] {
                        w[(self.g_row[p], c)] -= self.g_val[p] * t;
                    }
                }
            }
        }
        self.lu.solve_in_place(w.as_mut());
        for c in 0..rhs.ncols() {
            // y = D⁻¹ (b₁ − F x_pos), before the positions are overwritten
            for r in 0..k {
                let y = (rhs[(r, c)] - self.f[r] * w[(r, c)]) / self.d[r];
                rhs[(self.vel[r], c)] = y;
            }
            for (p, &j) in self.cols.iter().enumerate() {
                rhs[(j, c)] = w[(p, c)];
            }
        }
    }

    /// `rhs ← S⁻ᵀ rhs` (every column).
    pub(super) fn solve_transpose_in_place(&self, mut rhs: MatMut<'_, f64>) {
        let (k, m) = (self.k, self.n - self.k);
        let mut u = Mat::<f64>::zeros(m, rhs.ncols());
        for c in 0..rhs.ncols() {
            // S̃ᵀ u₂ = c₂ − Fᵀ D⁻¹ c₁ (F has its entries on the positions r < k)
            for (p, &j) in self.cols.iter().enumerate() {
                u[(p, c)] = rhs[(j, c)];
            }
            for r in 0..k {
                u[(r, c)] -= self.f[r] * rhs[(self.vel[r], c)] / self.d[r];
            }
        }
        self.lu.solve_transpose_in_place(u.as_mut());
        for c in 0..rhs.ncols() {
            // u₁ = D⁻¹ (c₁ − Gᵀ u₂), read before row r of rhs is overwritten
            let u1: Vec<f64> = (0..k)
                .map(|r| {
                    let gu: f64 = (self.g_ptr[r]..self.g_ptr[r + 1])
                        .map(|p| self.g_val[p] * u[(self.g_row[p], c)])
                        .sum();
                    (rhs[(self.vel[r], c)] - gu) / self.d[r]
                })
                .collect();
            for (r, v) in u1.into_iter().enumerate() {
                rhs[(r, c)] = v;
            }
            for i in 0..m {
                rhs[(k + i, c)] = u[(i, c)];
            }
        }
    }
}

/// The number `k` of leading kinematic rows of `s` (module docs): each row `r < k`
/// has exactly one stored entry in a column `≥ k`, nonzero, and otherwise at most
/// its diagonal; those columns distinct.
fn kinematic_rows(s: SparseColMatRef<'_, usize, f64>) -> usize {
    let n = s.nrows();
    // per row: stored entries, off-diagonal entries, the (last) off-diagonal column
    let (mut cnt, mut off, mut col) = (vec![0usize; n], vec![0usize; n], vec![NONE; n]);
    let mut zero_off = vec![false; n];
    for j in 0..n {
        for (&i, &v) in s.row_idx_of_col_raw(j).iter().zip(s.val_of_col(j)) {
            cnt[i] += 1;
            if i != j {
                off[i] += 1;
                col[i] = j;
                zero_off[i] |= v == 0.0;
            }
        }
    }
    // longest prefix of locally valid rows, then shrink until min column ≥ k
    let mut k = 0;
    while k < n && off[k] == 1 && cnt[k] <= 2 && !zero_off[k] && col[k] > k {
        k += 1;
    }
    let mut min_col = vec![NONE; k + 1];
    for r in 0..k {
        min_col[r + 1] = min_col[r].min(col[r]);
    }
    while k > 0 && min_col[k] < k {
        k -= 1;
    }
    // distinct velocity columns
    let mut seen = vec![false; n];
    for (r, &c) in col.iter().enumerate().take(k) {
        if seen[c] {
            return r;
        }
        seen[c] = true;
    }
    k
}

#[cfg(test)]
mod tests {
    use super::super::tests::sparse;
    use super::*;

    /// A descriptor-like `A − σE` (kinematic rows, a coupled dynamic block, two
    /// constraints, balancing-like scales): the condensed solves agree with dense
    /// ones, plain and transposed.
    #[test]
    fn condensed_solves_agree_with_dense() {
        let (n, m) = (12usize, 2usize);
        let size = 2 * n + m;
        let sigma = 0.05;
        let mut t = vec![];
        let mut seed = 0x5851_F42D_4C95_7F2Du64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for i in 0..n {
            let (s1, s2) = (2f64.powi(i as i32 % 3), 2f64.powi(-(i as i32 % 2)));
            t.push((i, i, -sigma * s1));
            t.push((i, n + i, s2));
        }
        for i in 0..n {
            for j in i.saturating_sub(2)..(i + 3).min(n) {
                t.push((n + i, j, rnd() + if i == j { 4.0 } else { 0.0 }));
                t.push((n + i, n + j, 0.1 * rnd()));
            }
        }
        for r in 0..m {
            for c in [r, n - 1 - r] {
                let v = rnd() + 1.0;
                t.push((n + c, 2 * n + r, v));
                t.push((2 * n + r, c, v));
            }
        }
        let s = sparse(size, &t);
        let c = Condensed::new(s.as_ref()).expect("kinematic rows").unwrap();
        assert_eq!(c.k, n);
        assert_eq!(c.reduced_order(), n + m);
        let dense = s.to_dense();
        let b = Mat::<f64>::from_fn(size, 2, |i, j| ((3 * i + 7 * j) % 11) as f64 - 5.0);
        let mut x = b.clone();
        c.solve_in_place(x.as_mut());
        let r = &dense * &x - &b;
        let mut y = b.clone();
        c.solve_transpose_in_place(y.as_mut());
        let rt = dense.transpose() * &y - &b;
        for i in 0..size {
            for j in 0..2 {
                assert!(
                    r[(i, j)].abs() < 1e-10,
                    "S x − b at ({i}, {j}): {}",
                    r[(i, j)]
                );
                assert!(
                    rt[(i, j)].abs() < 1e-10,
                    "Sᵀ y − b at ({i}, {j}): {}",
                    rt[(i, j)]
                );
            }
        }
        // a matrix without kinematic rows is not condensed
        let plain = sparse(
            3,
            &[
                (0, 0, 1.0),
                (0, 1, 2.0),
                (0, 2, 1.0),
                (1, 1, 1.0),
                (2, 2, 1.0),
            ],
        );
        assert!(Condensed::new(plain.as_ref()).is_none());
    }
}
