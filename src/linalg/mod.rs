//! Triplet (COO) assembly shared by every term, with conversions to faer matrices.

pub mod banded_lu;
pub mod row_basis;
pub mod sparse_lu;

use faer::Mat;

/// A sparse matrix under assembly: duplicate entries are summed on conversion.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Triplets {
    pub nrows: usize,
    pub ncols: usize,
    pub entries: Vec<(usize, usize, f64)>,
}

impl Triplets {
    pub fn new(nrows: usize, ncols: usize) -> Self {
        Self {
            nrows,
            ncols,
            entries: Vec::new(),
        }
    }
    pub fn push(&mut self, r: usize, c: usize, v: f64) {
        debug_assert!(r < self.nrows && c < self.ncols);
        if v != 0.0 {
            self.entries.push((r, c, v));
        }
    }
    /// The same matrix with duplicate entries summed (row-major order; a sum that is
    /// zero is kept). Each sum is `0.0 + v₁ + v₂ + …` in list order: a stable
    /// two-pass counting sort (columns, then rows) instead of an ordered map, O(nnz).
    pub fn summed(&self) -> Triplets {
        let by_col = counting_order(
            self.ncols,
            (0..self.entries.len()).map(|k| (k, self.entries[k].1)),
        );
        let order = counting_order(
            self.nrows,
            by_col.into_iter().map(|k| (k, self.entries[k].0)),
        );
        let mut entries: Vec<(usize, usize, f64)> = Vec::with_capacity(order.len());
        for k in order {
            let (r, c, v) = self.entries[k];
            match entries.last_mut() {
                Some(last) if (last.0, last.1) == (r, c) => last.2 += v,
                _ => entries.push((r, c, 0.0 + v)),
            }
        }
        Triplets {
            nrows: self.nrows,
            ncols: self.ncols,
            entries,
        }
    }

    /// Adds `other` scaled by `s`.
    pub fn add_scaled(&mut self, other: &Triplets, s: f64) {
        assert_eq!((self.nrows, self.ncols), (other.nrows, other.ncols));
        self.entries
            .extend(other.entries.iter().map(|&(r, c, v)| (r, c, v * s)));
    }
    pub fn to_dense(&self) -> Mat<f64> {
        let mut m = Mat::<f64>::zeros(self.nrows, self.ncols);
        for &(r, c, v) in &self.entries {
            m[(r, c)] += v;
        }
        m
    }
    /// Compressed sparse column form (duplicates summed).
    pub fn to_sparse(&self) -> faer::sparse::SparseColMat<usize, f64> {
        let t: Vec<faer::sparse::Triplet<usize, usize, f64>> = self
            .entries
            .iter()
            .map(|&(r, c, v)| faer::sparse::Triplet::new(r, c, v))
            .collect();
        faer::sparse::SparseColMat::try_new_from_triplets(self.nrows, self.ncols, &t)
            .expect("triplet indices are in range by construction")
    }
    /// [`Triplets::to_sparse`] reusing the structure and the value order kept in
    /// `pattern` when this list has the (row, column) sequence of the last one
    /// converted through it (the Newton matrix of one model at every iteration): the
    /// values are only gathered, not sorted again; bitwise the matrix
    /// [`Triplets::to_sparse`] gives (faer's own conversion, split in two).
    pub fn to_sparse_reusing(
        &self,
        pattern: &mut CscPattern,
    ) -> faer::sparse::SparseColMat<usize, f64> {
        use faer::sparse::{Pair, SparseColMat, SymbolicSparseColMat};
        let same = pattern.csc.is_some()
            && pattern.shape == (self.nrows, self.ncols)
            && pattern.index.len() == self.entries.len()
            && pattern
                .index
                .iter()
                .zip(&self.entries)
                .all(|(&(r, c), e)| (r, c) == (e.0, e.1));
        if !same {
            let pairs: Vec<Pair<usize, usize>> = self
                .entries
                .iter()
                .map(|&(row, col, _)| Pair { row, col })
                .collect();
            let csc = SymbolicSparseColMat::try_new_from_indices(self.nrows, self.ncols, &pairs)
                .expect("triplet indices are in range by construction");
            pattern.index = self.entries.iter().map(|&(r, c, _)| (r, c)).collect();
            pattern.shape = (self.nrows, self.ncols);
            pattern.csc = Some(csc);
            pattern.analysed += 1;
        } else {
            pattern.reused += 1;
        }
        let (symbolic, order) = pattern.csc.as_ref().expect("set above");
        let values: Vec<f64> = self.entries.iter().map(|e| e.2).collect();
        SparseColMat::new_from_argsort(symbolic.clone(), order, &values)
            .expect("the values match the kept structure")
    }
    /// The same matrix with duplicates summed and exact zeros dropped, entries in
    /// column-major order (column, then row ascending). No dense storage: the work
    /// is that of a sparse assembly, O(nnz log nnz) at worst.
    pub fn compressed(&self) -> Triplets {
        let s = self.to_sparse();
        let mut out = Triplets::new(self.nrows, self.ncols);
        out.entries.reserve(s.compute_nnz());
        for j in 0..self.ncols {
            for (&i, &v) in s.row_idx_of_col_raw(j).iter().zip(s.val_of_col(j)) {
                out.push(i, j, v);
            }
        }
        out
    }
    /// Number of stored (structurally nonzero) entries after summing duplicates.
    pub fn nnz(&self) -> usize {
        self.compressed().entries.len()
    }
    /// Maximum absolute row sum of the assembled matrix (∞-norm), duplicates
    /// summed first; computed sparsely (no dense n×n storage).
    pub fn norm_inf(&self) -> f64 {
        let mut rows = vec![0.0; self.nrows];
        for &(r, _, v) in &self.compressed().entries {
            rows[r] += v.abs();
        }
        rows.into_iter().fold(0.0, f64::max)
    }
    /// Largest absolute entry of the assembled matrix (duplicates summed), sparse.
    pub fn max_abs(&self) -> f64 {
        self.compressed()
            .entries
            .iter()
            .fold(0.0, |m, e| m.max(e.2.abs()))
    }
    /// The sparse congruence-like product `Lᵀ X R` (`L`: `nrows × p`, `R`:
    /// `ncols × q`, result `p × q`), for sparse transformation matrices with few
    /// entries per row (e.g. the MBC matrices, ≤ N per row). Every entry `x_rc`
    /// spawns `|row r of L| · |row c of R|` products; duplicates are summed.
    ///
    /// Cancellation noise is removed: an entry whose sum `s = Σ l·x·r` satisfies
    /// `|s| ≤ 16 ε Σ |l·x·r|` is indistinguishable from zero at working precision
    /// (the rounding error of the sum itself is of that size) and is dropped. For
    /// the MBC of an isotropic rotor these are exactly the couplings between
    /// different harmonics, which are zero in exact arithmetic; keeping them would
    /// only add structural nonzeros (and fill-in in sparse LU).
    ///
    /// # Panics
    /// If the dimensions do not conform (a programming error, not bad input).
    pub fn congruence(&self, l: &Triplets, r: &Triplets) -> Triplets {
        assert_eq!(
            l.nrows, self.nrows,
            "Lᵀ X R: rows of L must match rows of X"
        );
        assert_eq!(
            r.nrows, self.ncols,
            "Lᵀ X R: rows of R must match columns of X"
        );
        let rows_of = |t: &Triplets| {
            let mut start = vec![0usize; t.nrows + 1];
            for &(i, _, _) in &t.entries {
                start[i + 1] += 1;
            }
            for i in 0..t.nrows {
                start[i + 1] += start[i];
            }
            let mut fill = start.clone();
            let mut list = vec![(0usize, 0.0f64); t.entries.len()];
            for &(i, j, v) in &t.entries {
                list[fill[i]] = (j, v);
                fill[i] += 1;
            }
            (start, list)
        };
        let (ls, ll) = rows_of(l);
        let (rs, rl) = rows_of(r);
        let mut out = Triplets::new(l.ncols, r.ncols);
        let mut abs = Triplets::new(l.ncols, r.ncols);
        for &(i, j, v) in &self.entries {
            for &(p, lv) in &ll[ls[i]..ls[i + 1]] {
                for &(q, rv) in &rl[rs[j]..rs[j + 1]] {
                    let t = lv * v * rv;
                    out.push(p, q, t);
                    abs.push(p, q, t.abs());
                }
            }
        }
        let (out, abs) = (out.to_sparse(), abs.to_sparse());
        let mut c = Triplets::new(l.ncols, r.ncols);
        for j in 0..r.ncols {
            let (ri, rv) = (out.row_idx_of_col_raw(j), out.val_of_col(j));
            let (ai, av) = (abs.row_idx_of_col_raw(j), abs.val_of_col(j));
            debug_assert_eq!(ri, ai);
            for ((&i, &v), &a) in ri.iter().zip(rv).zip(av) {
                if v.abs() > 16.0 * f64::EPSILON * a {
                    c.push(i, j, v);
                }
            }
        }
        c
    }
    /// Power-of-two Ruiz equilibration of `|self| + |other|` (same shape; pass an
    /// empty matrix for a single one): diagonal `(D_r, D_c)` after `sweeps` sweeps
    /// driving every row and column max-norm of `D_r(|A| + |B|)D_c` towards 1.
    /// Powers of two make the scaling exact in floating point.
    pub fn ruiz(&self, other: &Triplets, sweeps: usize) -> (Vec<f64>, Vec<f64>) {
        ruiz_sweeps(self.nrows, self.ncols, sweeps, |visit| {
            for &(i, j, v) in self.entries.iter().chain(&other.entries) {
                visit(i, j, v);
            }
        })
    }
    /// `D_r A D_c` for diagonal scalings given as vectors.
    pub fn scaled(&self, dr: &[f64], dc: &[f64]) -> Triplets {
        Triplets {
            nrows: self.nrows,
            ncols: self.ncols,
            entries: self
                .entries
                .iter()
                .map(|&(i, j, v)| (i, j, v * dr[i] * dc[j]))
                .collect(),
        }
    }
    /// Writes the matrix (duplicates summed) in MatrixMarket coordinate format
    /// (`real general`, 1-based indices, 17 significant digits: exact round trip).
    pub fn write_matrix_market(&self, path: &std::path::Path) -> std::io::Result<()> {
        use std::io::Write;
        let c = self.compressed();
        let mut w = std::io::BufWriter::new(std::fs::File::create(path)?);
        writeln!(w, "%%MatrixMarket matrix coordinate real general")?;
        writeln!(w, "{} {} {}", c.nrows, c.ncols, c.entries.len())?;
        for &(i, j, v) in &c.entries {
            writeln!(w, "{} {} {:.17e}", i + 1, j + 1, v)?;
        }
        w.flush()
    }
    /// y = A x.
    pub fn mul_vec(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.nrows];
        for &(r, c, v) in &self.entries {
            y[r] += v * x[c];
        }
        y
    }
    /// Transposed copy.
    pub fn transpose(&self) -> Triplets {
        Triplets {
            nrows: self.ncols,
            ncols: self.nrows,
            entries: self.entries.iter().map(|&(r, c, v)| (c, r, v)).collect(),
        }
    }
}

/// The items `(index, key)` (keys `< keys`) stably sorted by key: their indices.
fn counting_order(
    keys: usize,
    items: impl ExactSizeIterator<Item = (usize, usize)> + Clone,
) -> Vec<usize> {
    let mut start = vec![0usize; keys + 1];
    for (_, key) in items.clone() {
        start[key + 1] += 1;
    }
    for i in 0..keys {
        start[i + 1] += start[i];
    }
    let mut out = vec![0usize; items.len()];
    for (k, key) in items {
        out[start[key]] = k;
        start[key] += 1;
    }
    out
}

/// The power of two nearest `x` in the logarithm (1 for zero or non-finite `x`):
/// the factor of one Ruiz sweep ([`ruiz_sweeps`]).
pub fn ruiz_power_of_two(x: f64) -> f64 {
    if x > 0.0 && x.is_finite() {
        2f64.powi(x.log2().round() as i32)
    } else {
        1.0
    }
}

/// Power-of-two Ruiz equilibration of an `nr × nc` matrix whose entries (any
/// order, repeats allowed: only their maximum per row and column counts) `entries`
/// hands to its visitor: `(D_r, D_c)` after `sweeps` sweeps driving every row and
/// column max-norm of `D_r |M| D_c` towards 1. Powers of two keep it exact.
pub fn ruiz_sweeps(
    nr: usize,
    nc: usize,
    sweeps: usize,
    entries: impl Fn(&mut dyn FnMut(usize, usize, f64)),
) -> (Vec<f64>, Vec<f64>) {
    let mut dr = vec![1.0; nr];
    let mut dc = vec![1.0; nc];
    let pow2 = ruiz_power_of_two;
    for _ in 0..sweeps {
        let mut rmax = vec![0.0_f64; nr];
        let mut cmax = vec![0.0_f64; nc];
        entries(&mut |i, j, v| {
            let s = (v * dr[i] * dc[j]).abs();
            rmax[i] = rmax[i].max(s);
            cmax[j] = cmax[j].max(s);
        });
        for (d, m) in dr.iter_mut().zip(&rmax) {
            *d *= pow2(1.0 / m.sqrt());
        }
        for (d, m) in dc.iter_mut().zip(&cmax) {
            *d *= pow2(1.0 / m.sqrt());
        }
    }
    (dr, dc)
}

/// Dense `Aᵀ B A`-style congruence helper on faer matrices: returns `Tᵀ X T`.
pub fn congruence(t: &Mat<f64>, x: &Mat<f64>) -> Mat<f64> {
    t.transpose() * x * t
}

/// The CSC structure of the last triplet list converted by
/// [`Triplets::to_sparse_reusing`], with the order its values are summed in.
#[derive(Default)]
pub struct CscPattern {
    index: Vec<(usize, usize)>,
    shape: (usize, usize),
    csc: Option<(
        faer::sparse::SymbolicSparseColMat<usize>,
        faer::sparse::Argsort<usize>,
    )>,
    /// Conversions that sorted / that reused the kept order.
    pub analysed: usize,
    pub reused: usize,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Triplets {
        let mut t = Triplets::new(3, 4);
        t.push(0, 0, 1.0);
        t.push(0, 0, 2.0);
        t.push(2, 3, -4.0);
        t.push(1, 2, 0.5);
        t.push(1, 2, -0.5);
        t.push(2, 1, 1.5);
        t
    }

    /// `summed` sums each (row, column) in list order, bitwise as an ordered map
    /// that starts every sum at 0.0, keeps zero sums and orders rows, then columns.
    #[test]
    fn summed_is_the_ordered_map_sum() {
        let mut t = Triplets::new(5, 4);
        let mut x = 0.1_f64;
        for k in 0..200 {
            x = (x * 3.7 + 0.13).fract();
            t.entries.push((
                (k * 7) % 5,
                (k * 3) % 4,
                x * 1e3_f64.powi((k % 7) as i32 - 3) - 0.4,
            ));
        }
        t.entries.push((4, 3, -0.0));
        t.entries.push((1, 1, 2.0));
        t.entries.push((1, 1, -2.0));
        let mut map: std::collections::BTreeMap<(usize, usize), f64> = Default::default();
        for &(r, c, v) in &t.entries {
            *map.entry((r, c)).or_insert(0.0) += v;
        }
        let want: Vec<_> = map
            .into_iter()
            .map(|((r, c), v)| (r, c, v.to_bits()))
            .collect();
        let got: Vec<_> = t
            .summed()
            .entries
            .iter()
            .map(|&(r, c, v)| (r, c, v.to_bits()))
            .collect();
        assert_eq!(got, want);
        assert_eq!(sample().summed().entries.len(), 4);
    }

    #[test]
    fn norms_and_compression_match_the_dense_matrix() {
        let t = sample();
        let d = t.to_dense();
        let dense_inf = (0..3)
            .map(|i| (0..4).map(|j| d[(i, j)].abs()).sum::<f64>())
            .fold(0.0, f64::max);
        assert_eq!(t.norm_inf(), dense_inf);
        assert_eq!(t.max_abs(), 4.0);
        let c = t.compressed();
        assert_eq!(c.entries, vec![(0, 0, 3.0), (2, 1, 1.5), (2, 3, -4.0)]);
        assert_eq!(c.to_dense(), d);
        assert_eq!(t.nnz(), 3);
    }

    /// The reusing conversion gives bitwise faer's conversion, sorts once per
    /// (row, column) sequence, and notices a changed sequence.
    #[test]
    fn reused_csc_structure_gives_the_fresh_conversion() {
        let mut pattern = CscPattern::default();
        let same = |a: &faer::sparse::SparseColMat<usize, f64>,
                    b: &faer::sparse::SparseColMat<usize, f64>| {
            a.symbolic().col_ptr() == b.symbolic().col_ptr()
                && a.symbolic().row_idx() == b.symbolic().row_idx()
                && a.val()
                    .iter()
                    .zip(b.val())
                    .all(|(p, q)| p.to_bits() == q.to_bits())
        };
        let mut t = sample();
        // three duplicates of one entry: their summation order shows in the bits
        t.entries
            .extend([(0, 0, 1e-17), (0, 0, 0.1), (2, 3, 1e-16)]);
        for k in 0..3 {
            let mut u = t.clone();
            u.entries
                .iter_mut()
                .for_each(|e| e.2 *= 1.0 + 0.3 * k as f64);
            assert!(same(&u.to_sparse_reusing(&mut pattern), &u.to_sparse()));
        }
        assert_eq!((pattern.analysed, pattern.reused), (1, 2));
        t.entries.swap(0, 3);
        assert!(same(&t.to_sparse_reusing(&mut pattern), &t.to_sparse()));
        assert_eq!((pattern.analysed, pattern.reused), (2, 2));
    }

    #[test]
    fn sparse_congruence_matches_dense_products() {
        let x = sample();
        let mut l = Triplets::new(3, 2);
        l.push(0, 0, 0.5);
        l.push(1, 0, 2.0);
        l.push(2, 1, -1.0);
        l.push(1, 1, 3.0);
        let mut r = Triplets::new(4, 3);
        for (i, j, v) in [
            (0, 0, 1.0),
            (1, 2, 2.0),
            (3, 1, -0.25),
            (2, 2, 1.0),
            (3, 0, 4.0),
        ] {
            r.push(i, j, v);
        }
        let want = l.to_dense().transpose() * x.to_dense() * r.to_dense();
        let got = x.congruence(&l, &r).to_dense();
        assert!((&want - &got).norm_max() < 1e-15);
    }
}
