//! The Krylov decomposition `OP V_k = V_k S_k + v_{k+1} bᴴ` and its extension by
//! Arnoldi steps with full re-orthogonalisation (classical Gram–Schmidt twice, the
//! DGKS test for more), including fresh operator-filtered start vectors.

use super::operator::ShiftInvertOperator;
use super::scalar::{norm2_t, Field, SplitMix64, C};
use super::{KrylovSchurError, DGKS};
use faer::linalg::matmul::matmul;
use faer::sparse::SparseColMatRef;
use faer::{Accum, Mat, MatMut, MatRef};

pub(super) struct Krylov<'a, T: Field> {
    pub(super) a: SparseColMatRef<'a, usize, f64>,
    pub(super) e: SparseColMatRef<'a, usize, f64>,
    pub(super) op: ShiftInvertOperator<'a>,
    pub(super) n: usize,
    pub(super) m: usize,
    pub(super) sigma: C,
    pub(super) norm_a: f64,
    pub(super) norm_e: f64,
    /// Orthonormal basis, `n × (m+1)`.
    pub(super) v: Mat<T>,
    /// Krylov decomposition coefficients, `(m+1) × m`.
    pub(super) h: Mat<T>,
    pub(super) w: Vec<T>,
    pub(super) coef: Mat<T>,
    pub(super) gs: Mat<T>,
    pub(super) block: Mat<T>,
    pub(super) r: Vec<T>,
    pub(super) ta: Vec<T>,
    pub(super) te: Vec<T>,
    pub(super) x: Vec<C>,
    pub(super) ax: Vec<C>,
    pub(super) ex: Vec<C>,
    pub(super) rng: SplitMix64,
    pub(super) opapps: usize,
}

impl<T: Field> Krylov<'_, T> {
    pub(super) fn op_error(&self) -> KrylovSchurError {
        KrylovSchurError::SingularShift {
            shift: self.sigma,
            detail: "the solve with A - sigma*E produced non-finite values".into(),
        }
    }

    /// `w ← OP v_j`.
    pub(super) fn apply_op(&mut self, j: usize) -> Result<(), KrylovSchurError> {
        T::op_apply(&mut self.op, self.v.col_as_slice(j), &mut self.w);
        self.opapps += 1;
        if self.w.iter().all(|v| v.finite()) {
            Ok(())
        } else {
            Err(self.op_error())
        }
    }

    /// Orthogonalises `w` against `v[:, 0..j]` by classical Gram–Schmidt,
    /// twice (a third and fourth pass only if the DGKS test asks for it).
    /// The coefficients are accumulated in `coef[0..j]`.  Returns the norm
    /// of `w` before and after, and whether the result is numerically
    /// orthogonal.
    pub(super) fn orthogonalize(&mut self, j: usize) -> (f64, f64, bool) {
        let n = self.n;
        let norm0 = norm2_t(&self.w);
        for i in 0..j {
            self.coef[(i, 0)] = T::from_f64(0.0);
        }
        if j == 0 {
            return (norm0, norm0, true);
        }
        // sequential: a product with a vector is memory-bound (threads buy little, and
        // on a loaded machine each parallel call waits for a time slice), and the
        // sums must not depend on the thread count
        let par = faer::Par::Seq;
        let mut prev = norm0;
        let mut norm = norm0;
        let mut ok = false;
        for pass in 0..4 {
            let vj = self.v.as_ref().subcols(0, j);
            matmul(
                self.gs.as_mut().subrows_mut(0, j),
                Accum::Replace,
                vj.adjoint(),
                MatRef::from_column_major_slice(&self.w, n, 1),
                T::from_f64(1.0),
                par,
            );
            matmul(
                MatMut::from_column_major_slice_mut(&mut self.w, n, 1),
                Accum::Add,
                vj,
                self.gs.as_ref().subrows(0, j),
                T::from_f64(-1.0),
                par,
            );
            for i in 0..j {
                let g = self.gs[(i, 0)];
                self.coef[(i, 0)] += g;
            }
            norm = norm2_t(&self.w);
            if pass >= 1 && norm > DGKS * prev {
                ok = true;
                break;
            }
            prev = norm;
        }
        (norm0, norm, ok)
    }

    pub(super) fn set_col_scaled(&mut self, j: usize, scale: f64) {
        let col = self.v.col_as_slice_mut(j);
        for (dst, src) in col.iter_mut().zip(&self.w) {
            *dst = src.scale(scale);
        }
    }

    pub(super) fn zero_col(&mut self, j: usize) {
        self.v.col_as_slice_mut(j).fill(T::from_f64(0.0));
    }

    /// Puts a fresh unit vector `OP r` (r pseudo-random), orthogonal to
    /// `v[:, 0..j]`, into column `j`.  Returns `false` if the range of `OP`
    /// appears exhausted.
    pub(super) fn fresh_vector(&mut self, j: usize) -> Result<bool, KrylovSchurError> {
        for _ in 0..3 {
            for ri in self.r.iter_mut() {
                *ri = T::from_f64(self.rng.next_signed());
            }
            T::op_apply(&mut self.op, &self.r, &mut self.w);
            self.opapps += 1;
            if !self.w.iter().all(|v| v.finite()) {
                return Err(self.op_error());
            }
            let (n0, n1, ok) = self.orthogonalize(j);
            if ok && n0 > 0.0 && n1 > 1e-10 * n0 {
                self.set_col_scaled(j, 1.0 / n1);
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// Arnoldi expansion of the Krylov decomposition from order `k` to `m`.
    /// Returns the order reached (smaller than `m` only if no new direction
    /// could be found).
    pub(super) fn expand(&mut self, k: usize) -> Result<usize, KrylovSchurError> {
        if k == self.m {
            return Ok(k);
        }
        if norm2_t(self.v.col_as_slice(k)) < 0.5 && !self.fresh_vector(k)? {
            self.zero_col(k);
            return Ok(k);
        }
        for j in k..self.m {
            self.apply_op(j)?;
            let (n0, beta, ok) = self.orthogonalize(j + 1);
            for i in 0..=j {
                self.h[(i, j)] = self.coef[(i, 0)];
            }
            let floor = 100.0 * f64::EPSILON * ((j + 1) as f64).sqrt();
            if ok && n0 > 0.0 && beta > floor * n0 {
                self.h[(j + 1, j)] = T::from_f64(beta);
                self.set_col_scaled(j + 1, 1.0 / beta);
            } else {
                // invariant subspace: continue with a fresh direction
                self.h[(j + 1, j)] = T::from_f64(0.0);
                if j + 1 < self.m {
                    if !self.fresh_vector(j + 1)? {
                        self.zero_col(j + 1);
                        return Ok(j + 1);
                    }
                } else {
                    self.zero_col(j + 1);
                }
            }
        }
        Ok(self.m)
    }
}
