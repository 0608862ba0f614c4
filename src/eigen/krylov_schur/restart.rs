//! Ritz pairs and restarts: the true pencil residual of a Ritz pair, Ritz vectors,
//! the truncation of the basis to the kept Schur vectors (the thick restart), and
//! the final eigenpairs.

use super::arnoldi::Krylov;
use super::operator::spmv;
use super::scalar::{norm2, Field, C, ONE, ZERO};
use super::schur::{real_basis, tri_eigvec};
use super::{KrylovSchurResult, ROW_BLOCK};
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatRef, Par};

impl<T: Field> Krylov<'_, T> {
    /// Relative pencil residual of `(λ, self.x)`.
    pub(super) fn residual_of_x(&mut self, lambda: C) -> f64 {
        spmv(self.a, &self.x, &mut self.ax);
        spmv(self.e, &self.x, &mut self.ex);
        let r = self
            .ax
            .iter()
            .zip(&self.ex)
            .map(|(p, q)| (p - lambda * q).norm_sqr())
            .sum::<f64>()
            .sqrt();
        let xn = norm2(&self.x);
        r / ((self.norm_a + lambda.norm() * self.norm_e) * xn)
    }

    /// `‖(A − σE) v_mm‖`.
    pub(super) fn shifted_norm_of_col(&mut self, mm: usize) -> f64 {
        spmv(self.a, self.v.col_as_slice(mm), &mut self.ta);
        spmv(self.e, self.v.col_as_slice(mm), &mut self.te);
        let s = self.sigma;
        self.ta
            .iter()
            .zip(&self.te)
            .map(|(p, q)| (p.to_c() - s * q.to_c()).norm_sqr())
            .sum::<f64>()
            .sqrt()
    }

    /// Ritz vector `x = V Q z` of the `i`-th Schur position into `self.x`.
    pub(super) fn ritz_vector(&mut self, t: &Mat<C>, q: &Mat<C>, i: usize, z: &mut [C]) {
        let mm = t.nrows();
        tri_eigvec(t, i, &mut z[..mm]);
        let y: Vec<C> = (0..mm)
            .map(|r| (0..=i).map(|c| q[(r, c)] * z[c]).sum())
            .collect();
        T::combine(self.v.as_ref().subcols(0, mm), &y, &mut self.x);
    }

    /// `V[:, 0..p] ← V[:, 0..mm] Z` (in place, by row blocks) and
    /// `v_p ← v_mm`.
    pub(super) fn truncate_basis(&mut self, z: MatRef<'_, T>, mm: usize, p: usize) {
        let n = self.n;
        if p > 0 {
            let mut r0 = 0;
            while r0 < n {
                let nr = ROW_BLOCK.min(n - r0);
                matmul(
                    self.block.as_mut().get_mut(0..nr, 0..p),
                    Accum::Replace,
                    self.v.as_ref().get(r0..r0 + nr, 0..mm),
                    z,
                    T::from_f64(1.0),
                    Par::Seq,
                );
                self.v
                    .as_mut()
                    .get_mut(r0..r0 + nr, 0..p)
                    .copy_from(self.block.as_ref().get(0..nr, 0..p));
                r0 += nr;
            }
        }
        if p != mm {
            for i in 0..n {
                let val = self.v[(i, mm)];
                self.v[(i, p)] = val;
            }
        }
    }

    /// Truncates the Krylov–Schur decomposition of order `mm` to the
    /// invariant subspace spanned by the first `p` Schur vectors, the first
    /// `nlock` of which are locked (zero coupling to the residual vector).
    /// In real arithmetic the subspace is given a real orthonormal basis
    /// (it must be closed under conjugation) and the new Rayleigh quotient is
    /// block upper triangular instead of triangular.
    pub(super) fn restart(
        &mut self,
        t: &Mat<C>,
        q: &Mat<C>,
        bt: &[C],
        mm: usize,
        nlock: usize,
        p: usize,
    ) {
        let (z, sn, bn) = if T::REAL {
            let u = real_basis(q, nlock, p);
            let s = Mat::from_fn(mm, mm, |i, j| self.h[(i, j)].to_c());
            let mut sn = u.adjoint() * &s * &u;
            for j in 0..nlock {
                for i in nlock..p {
                    sn[(i, j)] = ZERO;
                }
            }
            let mut bn: Vec<C> = (0..p)
                .map(|j| (0..mm).map(|r| self.h[(mm, r)].to_c() * u[(r, j)]).sum())
                .collect();
            for b in bn.iter_mut().take(nlock) {
                *b = ZERO;
            }
            (u, sn, bn)
        } else {
            (
                q.as_ref().get(0..mm, 0..p).to_owned(),
                t.as_ref().get(0..p, 0..p).to_owned(),
                bt[..p].to_vec(),
            )
        };
        let zt = Mat::<T>::from_fn(mm, p, |i, j| T::from_c(z[(i, j)]));
        self.truncate_basis(zt.as_ref(), mm, p);
        for j in 0..self.m {
            for i in 0..=self.m {
                self.h[(i, j)] = T::from_f64(0.0);
            }
        }
        for j in 0..p {
            for i in 0..p {
                self.h[(i, j)] = T::from_c(sn[(i, j)]);
            }
            self.h[(p, j)] = T::from_c(bn[j]);
        }
    }

    /// Eigenpairs of the Schur positions `0..count`; the `nev` nearest to σ
    /// are returned.
    pub(super) fn finalize(
        &mut self,
        t: &Mat<C>,
        q: &Mat<C>,
        count: usize,
        nev: usize,
        restarts: usize,
    ) -> KrylovSchurResult {
        let mut z = vec![ZERO; t.nrows()];
        let mut pos: Vec<usize> = (0..count).collect();
        pos.sort_by(|&x, &y| t[(y, y)].norm().total_cmp(&t[(x, x)].norm()));
        pos.truncate(nev);
        let mut pairs: Vec<(C, Vec<C>, f64)> = Vec::with_capacity(nev);
        for i in pos {
            let theta = t[(i, i)];
            let lambda = self.sigma + ONE / theta;
            self.ritz_vector(t, q, i, &mut z);
            let xn = norm2(&self.x);
            let imax = self
                .x
                .iter()
                .enumerate()
                .max_by(|p, q| p.1.norm().total_cmp(&q.1.norm()))
                .map(|p| p.0)
                .unwrap_or(0);
            let ph = if self.x[imax] == ZERO {
                ONE
            } else {
                self.x[imax].conj() / self.x[imax].norm()
            };
            let scale = ph / xn;
            for xi in self.x.iter_mut() {
                *xi *= scale;
            }
            let res = self.residual_of_x(lambda);
            pairs.push((lambda, self.x.clone(), res));
        }
        let sigma = self.sigma;
        pairs.sort_by(|p, q| (p.0 - sigma).norm().total_cmp(&(q.0 - sigma).norm()));
        let mut out = KrylovSchurResult {
            eigenvalues: Vec::with_capacity(nev),
            vectors: Vec::with_capacity(nev),
            residuals: Vec::with_capacity(nev),
            restarts,
            operator_applications: self.opapps,
        };
        for (l, x, r) in pairs {
            out.eigenvalues.push(l);
            out.vectors.push(x);
            out.residuals.push(r);
        }
        out
    }
}
