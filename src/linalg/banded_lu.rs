//! Banded LU with partial pivoting, after a reverse Cuthill–McKee ordering.
//!
//! The sparse block of the floating-frame matrices (the hub border removed, see
//! [`super::sparse_lu`]) is a chain of beam nodes per blade plus the joint
//! multipliers: after reverse Cuthill–McKee (RCM) on the structure of `A + Aᵀ` it is
//! banded with a half-bandwidth of a few nodes' DOFs. A band LU (LAPACK's `gbtrf`
//! scheme: row interchanges inside the band, so the upper bandwidth grows to
//! `kl + ku`) then costs `O(n·kl·(kl + ku))` flops with no symbolic work per
//! factorization, where a general sparse LU walks its elimination graph for every
//! column. [`BandedLu::new`] declines matrices whose band is too wide to pay.

use super::sparse_lu::Scalar;
use faer::sparse::SparseColMatRef;
use faer::MatMut;

/// The RCM ordering of a structure and the bandwidths it gives.
#[derive(Clone, Debug)]
pub struct BandOrder {
    /// `perm[k]`: original index at position `k`.
    perm: Vec<usize>,
    /// `inv[i]`: position of original index `i`.
    inv: Vec<usize>,
    /// Lower and upper half-bandwidths of the permuted matrix.
    kl: usize,
    ku: usize,
}

impl BandOrder {
    /// RCM ordering of the square structure of `a` (symmetrized), each connected
    /// component started from a node of smallest degree, neighbours visited by
    /// increasing degree (ties by index: deterministic). `None` if the band it gives
    /// is too wide for [`BandedLu`] to pay (`kl + ku > max(48, n/6)`).
    pub fn new<T: Scalar>(a: SparseColMatRef<'_, usize, T>) -> Option<Self> {
        let n = a.nrows();
        let mut adj: Vec<Vec<usize>> = vec![vec![]; n];
        for j in 0..n {
            for &i in a.row_idx_of_col_raw(j) {
                if i != j {
                    adj[i].push(j);
                    adj[j].push(i);
                }
            }
        }
        for l in &mut adj {
            l.sort_unstable();
            l.dedup();
        }
        let deg: Vec<usize> = adj.iter().map(Vec::len).collect();
        let mut seen = vec![false; n];
        let mut order = Vec::with_capacity(n);
        let mut by_degree: Vec<usize> = (0..n).collect();
        by_degree.sort_by_key(|&i| (deg[i], i));
        for &s in &by_degree {
            if seen[s] {
                continue;
            }
            seen[s] = true;
            let mut head = order.len();
            order.push(s);
            while head < order.len() {
                let v = order[head];
                head += 1;
                let mut next: Vec<usize> = adj[v].iter().copied().filter(|&w| !seen[w]).collect();
                next.sort_by_key(|&w| (deg[w], w));
                for w in next {
                    seen[w] = true;
                    order.push(w);
                }
            }
        }
        order.reverse();
        let mut inv = vec![0; n];
        for (k, &i) in order.iter().enumerate() {
            inv[i] = k;
        }
        let (mut kl, mut ku) = (0, 0);
        for j in 0..n {
            for &i in a.row_idx_of_col_raw(j) {
                let (pi, pj) = (inv[i], inv[j]);
                kl = kl.max(pi.saturating_sub(pj));
                ku = ku.max(pj.saturating_sub(pi));
            }
        }
        (kl + ku <= 48usize.max(n / 6)).then_some(Self {
            perm: order,
            inv,
            kl,
            ku,
        })
    }
}

impl BandOrder {
    /// `a` (of the order's size) lies inside the band of this order.
    pub fn fits<T: Scalar>(&self, a: SparseColMatRef<'_, usize, T>) -> bool {
        a.nrows() == self.perm.len()
            && (0..a.ncols()).all(|j| {
                let pj = self.inv[j];
                a.row_idx_of_col_raw(j).iter().all(|&i| {
                    let pi = self.inv[i];
                    pi <= pj + self.kl && pj <= pi + self.ku
                })
            })
    }
}

/// Errors of [`BandedLu::new`].
#[derive(Debug, thiserror::Error)]
pub enum BandedLuError {
    #[error("singular matrix (zero pivot in column {0} of the banded LU)")]
    Singular(usize),
}

/// `P_r (Q A Qᵀ) = L U` in band storage (Q: the RCM order, P_r: row interchanges).
pub struct BandedLu<T: Scalar> {
    order: BandOrder,
    n: usize,
    /// Band storage, column-major: entry (i, j) of the permuted matrix at
    /// `j·w + (kl + ku + i − j)`, `w = 2kl + ku + 1` (L's multipliers below the
    /// diagonal, U on and above it).
    band: Vec<T>,
    /// Row interchanged with row `j` at step `j`.
    piv: Vec<usize>,
}

impl<T: Scalar> BandedLu<T> {
    fn w(&self) -> usize {
        2 * self.order.kl + self.order.ku + 1
    }

    /// Factors `a` in the order `order` (from [`BandOrder::new`] on `a`'s structure).
    pub fn new(a: SparseColMatRef<'_, usize, T>, order: &BandOrder) -> Result<Self, BandedLuError> {
        let n = a.nrows();
        let (kl, ku) = (order.kl, order.ku);
        let (w, d) = (2 * kl + ku + 1, kl + ku);
        let mut band = vec![T::zero(); n * w];
        for j in 0..n {
            let pj = order.inv[j];
            for (&i, &v) in a.row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
                let pi = order.inv[i];
                band[pj * w + d + pi - pj] += v;
            }
        }
        let at = |i: usize, j: usize| j * w + d + i - j;
        let mut piv = vec![0; n];
        for j in 0..n {
            let last = (j + kl).min(n - 1);
            let mut p = j;
            let mut best = band[at(j, j)].modulus();
            for i in j + 1..=last {
                let m = band[at(i, j)].modulus();
                if m > best {
                    (p, best) = (i, m);
                }
            }
            if !(best > 0.0 && best.is_finite()) {
                return Err(BandedLuError::Singular(j));
            }
            piv[j] = p;
            let right = (j + d).min(n - 1);
            if p != j {
                for c in j..=right {
                    band.swap(at(j, c), at(p, c));
                }
            }
            // multipliers l_i = a_ij / a_jj (column j below the diagonal, contiguous),
            // then column by column a_ic −= l_i u_jc (contiguous in i)
            let inv = inverse(band[at(j, j)]);
            let below = last - j;
            for v in &mut band[at(j + 1, j)..at(j + 1, j) + below] {
                *v *= inv;
            }
            for c in j + 1..=right {
                let u = band[at(j, c)];
                if u == T::zero() || below == 0 {
                    continue;
                }
                // rows j+1..=last of column c, and column j's multipliers
                let (lo, hi) = band.split_at_mut(c * w);
                let l = &lo[at(j + 1, j)..at(j + 1, j) + below];
                let start = d + j + 1 - c;
                for (a, &li) in hi[start..start + below].iter_mut().zip(l) {
                    *a -= li * u;
                }
            }
        }
        Ok(Self {
            order: order.clone(),
            n,
            band,
            piv,
        })
    }

    /// Column `j` of the band, rows `lo..hi` (contiguous).
    fn col(&self, j: usize, lo: usize, hi: usize) -> &[T] {
        let (w, d) = (self.w(), self.order.kl + self.order.ku);
        let start = j * w + d + lo - j;
        &self.band[start..start + (hi - lo)]
    }

    /// `rhs ← A⁻¹ rhs` (every column).
    pub fn solve_in_place(&self, mut rhs: MatMut<'_, T>) {
        let (n, kl, d) = (self.n, self.order.kl, self.order.kl + self.order.ku);
        let mut y = vec![T::zero(); n];
        for c in 0..rhs.ncols() {
            for (k, &i) in self.order.perm.iter().enumerate() {
                y[k] = rhs[(i, c)];
            }
            for j in 0..n {
                y.swap(j, self.piv[j]);
                let (yj, hi) = (y[j], (j + kl).min(n - 1) + 1);
                for (yi, &l) in y[j + 1..hi].iter_mut().zip(self.col(j, j + 1, hi)) {
                    *yi -= l * yj;
                }
            }
            for j in (0..n).rev() {
                y[j] *= inverse(self.col(j, j, j + 1)[0]);
                let (yj, lo) = (y[j], j.saturating_sub(d));
                for (yi, &u) in y[lo..j].iter_mut().zip(self.col(j, lo, j)) {
                    *yi -= u * yj;
                }
            }
            for (k, &i) in self.order.perm.iter().enumerate() {
                rhs[(i, c)] = y[k];
            }
        }
    }

    /// `rhs ← A⁻ᵀ rhs` (every column, no conjugation): `Uᵀ z = Q b`, then `Lᵀ` and
    /// the interchanges backwards.
    pub fn solve_transpose_in_place(&self, mut rhs: MatMut<'_, T>) {
        let (n, kl, d) = (self.n, self.order.kl, self.order.kl + self.order.ku);
        let mut y = vec![T::zero(); n];
        for c in 0..rhs.ncols() {
            for (k, &i) in self.order.perm.iter().enumerate() {
                y[k] = rhs[(i, c)];
            }
            for j in 0..n {
                let lo = j.saturating_sub(d);
                let mut s = y[j];
                for (&yi, &u) in y[lo..j].iter().zip(self.col(j, lo, j)) {
                    s -= u * yi;
                }
                y[j] = s * inverse(self.col(j, j, j + 1)[0]);
            }
            for j in (0..n).rev() {
                let hi = (j + kl).min(n - 1) + 1;
                let mut s = y[j];
                for (&yi, &l) in y[j + 1..hi].iter().zip(self.col(j, j + 1, hi)) {
                    s -= l * yi;
                }
                y[j] = s;
                y.swap(j, self.piv[j]);
            }
            for (k, &i) in self.order.perm.iter().enumerate() {
                rhs[(i, c)] = y[k];
            }
        }
    }
}

/// `1 / x` for a [`Scalar`].
fn inverse<T: Scalar>(x: T) -> T {
    Scalar::recip(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::{SparseColMat, Triplet};

    /// A saddle-point chain in a scrambled order (zero diagonal on the multiplier
    /// rows: pivoting needed), solved and transpose-solved against its residual.
    #[test]
    fn banded_lu_solves_a_scrambled_saddle_chain() {
        let nk = 60;
        let n = nk + 3;
        let scramble = |i: usize| (i * 37) % n;
        let mut t = vec![];
        for i in 0..nk {
            t.push((i, i, 4.0 + (i % 5) as f64));
            for (o, v) in [(1, -1.2), (2, 0.3)] {
                if i + o < nk {
                    t.push((i, i + o, v));
                    t.push((i + o, i, v * 0.9));
                }
            }
        }
        for (k, col) in [(0, 0), (1, 1), (2, 30)] {
            t.push((nk + k, col, 1.0));
            t.push((col, nk + k, 1.0));
        }
        let trip: Vec<_> = t
            .iter()
            .map(|&(i, j, v)| Triplet::new(scramble(i), scramble(j), v))
            .collect();
        let a = SparseColMat::try_new_from_triplets(n, n, &trip).unwrap();
        let order = BandOrder::new(a.as_ref()).expect("narrow band");
        assert!(order.kl + order.ku < 20, "{} {}", order.kl, order.ku);
        let lu = BandedLu::new(a.as_ref(), &order).unwrap();
        let b: Vec<f64> = (0..n).map(|i| ((i * 13) % 7) as f64 - 3.0).collect();
        let dense = a.to_dense();
        for transpose in [false, true] {
            let mut x = b.clone();
            let m = faer::MatMut::from_column_major_slice_mut(&mut x, n, 1);
            if transpose {
                lu.solve_transpose_in_place(m);
            } else {
                lu.solve_in_place(m);
            }
            let err = (0..n)
                .map(|i| {
                    let ax: f64 = (0..n)
                        .map(|j| if transpose { dense[(j, i)] } else { dense[(i, j)] } * x[j])
                        .sum();
                    (ax - b[i]).abs()
                })
                .fold(0.0, f64::max);
            assert!(err < 1e-12, "transpose {transpose}: {err}");
        }
    }
}
