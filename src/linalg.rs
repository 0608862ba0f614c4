//! Triplet (COO) assembly shared by every term, with conversions to faer matrices.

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
    /// The same matrix with duplicate entries summed (row-major order).
    pub fn summed(&self) -> Triplets {
        let mut map: std::collections::BTreeMap<(usize, usize), f64> = Default::default();
        for &(r, c, v) in &self.entries {
            *map.entry((r, c)).or_insert(0.0) += v;
        }
        Triplets {
            nrows: self.nrows,
            ncols: self.ncols,
            entries: map.into_iter().map(|((r, c), v)| (r, c, v)).collect(),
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
    /// Maximum absolute row sum of the assembled matrix (∞-norm).
    pub fn norm_inf(&self) -> f64 {
        let mut rows = vec![0.0; self.nrows];
        let d = self.to_dense();
        for r in 0..self.nrows {
            for c in 0..self.ncols {
                rows[r] += d[(r, c)].abs();
            }
        }
        rows.into_iter().fold(0.0, f64::max)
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

/// Dense `Aᵀ B A`-style congruence helper on faer matrices: returns `Tᵀ X T`.
pub fn congruence(t: &Mat<f64>, x: &Mat<f64>) -> Mat<f64> {
    t.transpose() * x * t
}
