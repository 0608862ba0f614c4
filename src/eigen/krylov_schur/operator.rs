//! The shift-and-invert operator `OP = (A − σE)⁻¹ E`, `A − σE` factored once by
//! the bordered sparse LU ([`crate::linalg::sparse_lu`]), and the sparse products.

use super::scalar::{Complex64, Field, C};
use super::KrylovSchurError;
use crate::linalg::sparse_lu::{SparseLu, SparseLuError};
use faer::sparse::{SparseColMat, SparseColMatRef, SymbolicSparseColMat, Triplet};
use faer::{Mat, MatMut};

pub(super) enum Factor {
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
    /// `E`, or `Eᵀ` for the transposed operator.
    e: SparseColMatRef<'a, usize, f64>,
    sigma: C,
    factor: Factor,
    rhs_real: Mat<f64>,
    /// `true`: the operator is `(A − σE)⁻ᵀ Eᵀ` (solves with the transposed factors).
    transposed: bool,
}

/// `rhs ← M⁻¹ rhs` or `M⁻ᵀ rhs` with the factors of `M`.
fn solve_with_factor<T: crate::linalg::sparse_lu::Scalar>(
    lu: &SparseLu<T>,
    transposed: bool,
    rhs: MatMut<'_, T>,
) {
    if transposed {
        lu.solve_transpose_in_place(rhs);
    } else {
        lu.solve_in_place(rhs);
    }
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
            transposed: false,
        })
    }

    /// The transposed operator `(Aᵀ − σEᵀ)⁻¹ Eᵀ = ((A − σE)⁻ᵀ) Eᵀ` with the same
    /// factorization (no second LU): its eigenvectors are the left eigenvectors of
    /// the pencil `(A, E)`, with the same `θ = 1/(λ − σ)`. `et` must be `Eᵀ`;
    /// applied to a transposed operator, this gives back the plain one (`et = E`).
    ///
    /// # Errors
    /// [`KrylovSchurError::InvalidInput`] if `et` is not of the operator's order.
    pub fn into_transposed<'b>(
        self,
        et: SparseColMatRef<'b, usize, f64>,
    ) -> Result<ShiftInvertOperator<'b>, KrylovSchurError> {
        let n = self.dim();
        if et.nrows() != n || et.ncols() != n {
            return Err(KrylovSchurError::InvalidInput {
                what: format!(
                    "E^T is {}x{}, the operator is of order {n}",
                    et.nrows(),
                    et.ncols()
                ),
            });
        }
        Ok(ShiftInvertOperator {
            e: et,
            sigma: self.sigma,
            factor: self.factor,
            rhs_real: self.rhs_real,
            transposed: !self.transposed,
        })
    }

    /// `true` for the transposed operator ([`Self::into_transposed`]).
    pub fn is_transposed(&self) -> bool {
        self.transposed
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

    /// `y ← (A − σE)⁻¹ y` in place (`(A − σE)⁻ᵀ y` for the transposed operator).
    pub fn solve_in_place(&mut self, y: &mut [Complex64]) {
        let n = self.dim();
        assert_eq!(y.len(), n);
        let tr = self.transposed;
        match &self.factor {
            Factor::Real(lu) => {
                for (i, yi) in y.iter().enumerate() {
                    self.rhs_real[(i, 0)] = yi.re;
                    self.rhs_real[(i, 1)] = yi.im;
                }
                if y.iter().all(|v| v.im == 0.0) {
                    solve_with_factor(lu, tr, self.rhs_real.as_mut().subcols_mut(0, 1));
                } else {
                    solve_with_factor(lu, tr, self.rhs_real.as_mut());
                }
                for (i, yi) in y.iter_mut().enumerate() {
                    *yi = C::new(self.rhs_real[(i, 0)], self.rhs_real[(i, 1)]);
                }
            }
            Factor::Complex(lu) => {
                solve_with_factor(lu, tr, MatMut::from_column_major_slice_mut(y, n, 1));
            }
        }
    }

    /// `y ← OP x = (A − σE)⁻¹ E x` (`(A − σE)⁻ᵀ Eᵀ x` for the transposed operator).
    pub fn apply(&mut self, x: &[Complex64], y: &mut [Complex64]) {
        spmv(self.e, x, y);
        self.solve_in_place(y);
    }

    /// `y ← (A − σE)⁻¹ y` in place for a real `y` (`(A − σE)⁻ᵀ y` for the
    /// transposed operator).
    ///
    /// # Panics
    /// If σ is not real.
    pub fn solve_in_place_real(&mut self, y: &mut [f64]) {
        let n = self.dim();
        assert_eq!(y.len(), n);
        match &self.factor {
            Factor::Real(lu) => solve_with_factor(
                lu,
                self.transposed,
                MatMut::from_column_major_slice_mut(y, n, 1),
            ),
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

/// Builds `A + f(E)` entrywise. Sorted columns without repeated rows (every matrix
/// faer assembles from triplets) are merged in one linear pass; otherwise the
/// entries go through faer's triplet assembly (duplicates summed). Both give the same
/// matrix bitwise: an entry of both A and E is the sum of its two terms, and
/// floating-point addition is commutative.
pub(super) fn assemble_shifted<T, FA, FE>(
    a: SparseColMatRef<'_, usize, f64>,
    e: SparseColMatRef<'_, usize, f64>,
    fa: FA,
    fe: FE,
    with_e: bool,
) -> Result<SparseColMat<usize, T>, KrylovSchurError>
where
    T: faer::traits::ComplexField + Copy + std::ops::Add<Output = T>,
    FA: Fn(f64) -> T,
    FE: Fn(f64) -> T,
{
    if let Some(m) = merge_sorted(a, e, &fa, &fe, with_e) {
        return Ok(m);
    }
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

/// `true` if every column of `m` has strictly increasing row indices.
fn strictly_sorted(m: SparseColMatRef<'_, usize, f64>) -> bool {
    (0..m.ncols()).all(|j| m.row_idx_of_col_raw(j).windows(2).all(|w| w[0] < w[1]))
}

/// [`assemble_shifted`] by merging the sorted columns of `a` and `e` (`None` if a
/// column is not strictly sorted).
fn merge_sorted<T, FA, FE>(
    a: SparseColMatRef<'_, usize, f64>,
    e: SparseColMatRef<'_, usize, f64>,
    fa: &FA,
    fe: &FE,
    with_e: bool,
) -> Option<SparseColMat<usize, T>>
where
    T: faer::traits::ComplexField + Copy + std::ops::Add<Output = T>,
    FA: Fn(f64) -> T,
    FE: Fn(f64) -> T,
{
    if !strictly_sorted(a) || (with_e && !strictly_sorted(e)) {
        return None;
    }
    let n = a.nrows();
    let cap = a.compute_nnz() + if with_e { e.compute_nnz() } else { 0 };
    let mut col_ptr = Vec::with_capacity(n + 1);
    let mut row_idx = Vec::with_capacity(cap);
    let mut val = Vec::with_capacity(cap);
    col_ptr.push(0usize);
    for j in 0..n {
        let (ra, va) = (a.row_idx_of_col_raw(j), a.val_of_col(j));
        let (re, ve): (&[usize], &[f64]) = if with_e {
            (e.row_idx_of_col_raw(j), e.val_of_col(j))
        } else {
            (&[], &[])
        };
        let (mut p, mut q) = (0, 0);
        while p < ra.len() || q < re.len() {
            let take_a = q == re.len() || (p < ra.len() && ra[p] <= re[q]);
            let take_e = p == ra.len() || (q < re.len() && re[q] <= ra[p]);
            match (take_a, take_e) {
                (true, true) => {
                    row_idx.push(ra[p]);
                    val.push(fa(va[p]) + fe(ve[q]));
                    p += 1;
                    q += 1;
                }
                (true, false) => {
                    row_idx.push(ra[p]);
                    val.push(fa(va[p]));
                    p += 1;
                }
                _ => {
                    row_idx.push(re[q]);
                    val.push(fe(ve[q]));
                    q += 1;
                }
            }
        }
        col_ptr.push(row_idx.len());
    }
    let sym = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
    Some(SparseColMat::new(sym, val))
}

/// `y = A x` for a real sparse `A`.
pub(super) fn spmv<T: Field>(a: SparseColMatRef<'_, usize, f64>, x: &[T], y: &mut [T]) {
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
pub(super) fn norm1(a: SparseColMatRef<'_, usize, f64>) -> f64 {
    (0..a.ncols())
        .map(|j| a.val_of_col(j).iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::super::tests::sparse;
    use super::{assemble_shifted, C};
    use faer::sparse::{SparseColMat, Triplet};

    /// `A − σE` merged from sorted columns is bitwise the matrix of faer's triplet
    /// assembly (real and complex shifts, overlapping and disjoint entries), and a
    /// column with unsorted rows takes the triplet path.
    #[test]
    fn merged_shifted_matrix_is_the_triplet_assembly() {
        let n = 40;
        let mut seed = 0x9E37_79B9_7F4A_7C15u64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        let mut ta = vec![];
        let mut te = vec![];
        for _ in 0..300 {
            let (i, j) = ((rnd() % n as u64) as usize, (rnd() % n as u64) as usize);
            ta.push((i, j, (rnd() >> 11) as f64 / (1u64 << 53) as f64 - 0.5));
            let (i, j) = ((rnd() % n as u64) as usize, (rnd() % n as u64) as usize);
            te.push((
                i,
                j,
                1e-3 * ((rnd() >> 11) as f64 / (1u64 << 53) as f64 - 0.3),
            ));
        }
        let (a, e) = (sparse(n, &ta), sparse(n, &te));
        let entries = |m: &SparseColMat<usize, C>| -> Vec<(usize, usize, C)> {
            (0..n)
                .flat_map(|j| {
                    let rows = m.row_idx_of_col_raw(j).to_vec();
                    let vals = m.val_of_col(j).to_vec();
                    rows.into_iter().zip(vals).map(move |(i, v)| (i, j, v))
                })
                .collect()
        };
        let reference = |sigma: C| -> Vec<(usize, usize, C)> {
            let mut t = vec![];
            for j in 0..n {
                for (&i, &v) in a.row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
                    t.push(Triplet::new(i, j, C::new(v, 0.0)));
                }
                for (&i, &v) in e.row_idx_of_col_raw(j).iter().zip(e.val_of_col(j)) {
                    t.push(Triplet::new(i, j, -sigma * v));
                }
            }
            entries(&SparseColMat::<usize, C>::try_new_from_triplets(n, n, &t).unwrap())
        };
        for sigma in [C::new(0.37, 0.0), C::new(-0.2, 1.3)] {
            let m = assemble_shifted(
                a.as_ref(),
                e.as_ref(),
                |v| C::new(v, 0.0),
                |v| -sigma * v,
                true,
            )
            .unwrap();
            let (got, want) = (entries(&m), reference(sigma));
            assert_eq!(got.len(), want.len());
            for (g, w) in got.iter().zip(&want) {
                assert_eq!((g.0, g.1), (w.0, w.1));
                assert_eq!(g.2.re.to_bits(), w.2.re.to_bits(), "{g:?} vs {w:?}");
                assert_eq!(g.2.im.to_bits(), w.2.im.to_bits(), "{g:?} vs {w:?}");
            }
        }
        // the real path, and an unsorted column (rows 3, 1 in column 0) of A
        let s = 0.37;
        let m = assemble_shifted(a.as_ref(), e.as_ref(), |v| v, |v| -s * v, true).unwrap();
        let want = reference(C::new(s, 0.0));
        let got: Vec<f64> = (0..n).flat_map(|j| m.val_of_col(j).to_vec()).collect();
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(&want) {
            assert_eq!(g.to_bits(), w.2.re.to_bits());
        }
        let sym = faer::sparse::SymbolicSparseColMat::new_unsorted_checked(
            4,
            4,
            vec![0, 2, 3, 3, 4],
            None,
            vec![3, 1, 2, 0],
        );
        let u = SparseColMat::<usize, f64>::new(sym, vec![1.0, 2.0, 3.0, 4.0]);
        let id = sparse(4, &[(0, 0, 1.0), (1, 1, 1.0), (2, 2, 1.0), (3, 3, 1.0)]);
        let m = assemble_shifted(u.as_ref(), id.as_ref(), |v| v, |v| -0.5 * v, true).unwrap();
        let d = m.to_dense();
        let want = [
            [-0.5, 0.0, 0.0, 4.0],
            [2.0, -0.5, 0.0, 0.0],
            [0.0, 3.0, -0.5, 0.0],
            [1.0, 0.0, 0.0, -0.5],
        ];
        for (i, row) in want.iter().enumerate() {
            for (j, &v) in row.iter().enumerate() {
                assert_eq!(d[(i, j)], v, "({i}, {j})");
            }
        }
    }
}
