//! The Krylov–Schur iteration: expand, Schur-decompose and reorder the Rayleigh
//! quotient, select the wanted Ritz values, test convergence on the true residual,
//! lock, and restart (or check for missed copies of multiple eigenvalues).

use super::arnoldi::Krylov;
use super::scalar::{norm2, Field, C, ONE, ZERO};
use super::schur::{conj_closed, partition_front, schur_block, sort_desc, tri_eigvec};
use super::{
    KrylovSchurError, KrylovSchurParams, KrylovSchurResult, LOCK_FACTOR, OP_TOL_FACTOR, THETA_FLOOR,
};
use faer::Mat;

impl<T: Field> Krylov<'_, T> {
    /// The Krylov–Schur iteration from the start vector in `v[:, 0]` until the
    /// `nev` wanted pairs have converged (and a fresh start vector found no missed
    /// copy), or `max_restarts`.
    pub(super) fn run(
        &mut self,
        params: &KrylovSchurParams,
    ) -> Result<KrylovSchurResult, KrylovSchurError> {
        let nev = params.nev;
        let tol = params.tol;
        let closed = |q: &Mat<C>, k: usize| !T::REAL || conj_closed(q, k);
        let mut k = 0usize;
        let mut nlock = 0usize;
        let mut restarts = 0usize;
        let mut check_pending = false;
        let mut checks = 0usize;
        let mut best_max_residual = f64::INFINITY;
        let mut z = vec![ZERO; self.m];
        loop {
            let mm = self.expand(k)?;
            let progressed = mm > k;
            let mut t = Mat::from_fn(mm, mm, |i, j| self.h[(i, j)].to_c());
            let mut bt: Vec<C> = (0..mm).map(|j| self.h[(mm, j)].to_c()).collect();
            let mut q = Mat::<C>::identity(mm, mm);
            schur_block(&mut t, &mut q, &mut bt, 0, nlock)?;
            schur_block(&mut t, &mut q, &mut bt, nlock, mm)?;

            let (wcount, mut in_w) = wanted(&t, nev);
            // unlock locked pairs that are no longer wanted
            let kept = in_w[..nlock].iter().filter(|&&f| f).count();
            if kept < nlock {
                partition_front(&mut t, &mut q, &mut bt, &mut in_w[..nlock]);
                nlock = kept;
                check_pending = false;
            }
            while nlock > 0 && !closed(&q, nlock) {
                nlock -= 1;
            }
            sort_desc(&mut t, &mut q, &mut bt, nlock, mm);
            // the wanted window: all members (locked ones first, then the
            // leading active ones); in real arithmetic never split a
            // complex-conjugate pair
            let mut wx = in_w.iter().filter(|&&f| f).count();
            while wx < mm && !closed(&q, wx) {
                wx += 1;
            }

            let (resid, schur_res, conv) =
                self.convergence(&t, &q, &bt, mm, nlock, wx, tol, &mut z);
            if wcount == nev {
                let worst = resid.iter().cloned().fold(0.0, f64::max);
                best_max_residual = best_max_residual.min(worst);
            }
            // lock (deflate) the leading converged pairs whose Schur residual
            // is well below tol, so that zeroing their coupling does not
            // limit the accuracy of the others; keep the set
            // conjugation-closed
            let mut newlock = nlock;
            while newlock < wx && conv[newlock] && schur_res[newlock] <= LOCK_FACTOR * tol {
                newlock += 1;
            }
            while newlock > nlock && !closed(&q, newlock) {
                newlock -= 1;
            }
            for b in bt.iter_mut().take(newlock).skip(nlock) {
                *b = ZERO;
            }
            nlock = newlock;

            if wcount == nev && conv.iter().all(|&c| c) {
                if check_pending || restarts >= params.max_restarts || checks > nev {
                    return Ok(self.finalize(&t, &q, wx, nev, restarts));
                }
                // all wanted converged: deflate all of them and look for
                // missed copies of multiple eigenvalues with a fresh start
                // vector
                for b in bt.iter_mut().take(wx).skip(nlock) {
                    *b = ZERO;
                }
                nlock = wx;
                restarts += 1;
                self.restart(&t, &q, &bt, mm, nlock, nlock);
                if !self.fresh_vector(nlock)? {
                    self.zero_col(nlock);
                }
                check_pending = true;
                checks += 1;
                k = nlock;
                continue;
            }
            if restarts >= params.max_restarts || !progressed {
                return Err(KrylovSchurError::NotConverged {
                    converged: conv[..wcount].iter().filter(|&&c| c).count(),
                    wanted: nev,
                    max_residual: best_max_residual,
                });
            }
            restarts += 1;
            let p = kept_size(&t, &closed, &q, mm, nlock, wx.max(nev));
            self.restart(&t, &q, &bt, mm, nlock, p);
            k = p;
        }
    }

    /// Convergence of the wanted window `0..wx` of the ordered Schur form `(t, q)`
    /// with coupling row `bt`: the locked pairs `0..nlock` count as converged; every
    /// other pair's residual is estimated from the Krylov relation and, if below
    /// `tol`, confirmed on the true pencil residual and on the Ritz residual of the
    /// operator (both `≤ tol`) — the explicit pencil residual (two mat-vecs) only
    /// where it decides something: pairs about to be locked, and every pair once all
    /// pass the estimates. Returns (residual, Schur
    /// residual, converged) per pair of the window.
    #[allow(clippy::too_many_arguments)]
    fn convergence(
        &mut self,
        t: &Mat<C>,
        q: &Mat<C>,
        bt: &[C],
        mm: usize,
        nlock: usize,
        wx: usize,
        tol: f64,
        z: &mut [C],
    ) -> (Vec<f64>, Vec<f64>, Vec<bool>) {
        let kv = if bt[nlock..].iter().any(|b| *b != ZERO) {
            self.shifted_norm_of_col(mm)
        } else {
            0.0
        };
        let mut resid = vec![0.0f64; wx];
        let mut schur_res = vec![0.0f64; wx];
        let mut conv = vec![false; wx];
        for c in conv.iter_mut().take(nlock.min(wx)) {
            *c = true;
        }
        let mut passes = vec![false; wx];
        for i in nlock..wx {
            let theta = t[(i, i)];
            let lambda = self.sigma + ONE / theta;
            tri_eigvec(t, i, &mut z[..mm]);
            let zn = norm2(&z[..=i]);
            let bz: C = (0..=i).map(|r| bt[r] * z[r]).sum();
            let scale = self.norm_a + lambda.norm() * self.norm_e;
            let cheap = bz.norm() * kv / (theta.norm() * zn * scale);
            resid[i] = cheap;
            schur_res[i] = cheap;
            // the Ritz residual of OP itself, ‖OP y − θy‖ / (|θ| ‖y‖) (ARPACK's and
            // SLEPc's test): the pencil residual alone cannot tell an eigenvalue
            // from any λ where A − λE is nearly singular to within
            // tol·(‖A‖₁ + |λ|‖E‖₁) (see the module docs). It costs nothing, so it
            // is tested first: the explicit residual (two mat-vecs) only for pairs
            // that pass both estimates.
            let op_rel = bz.norm() / (theta.norm() * zn);
            passes[i] = cheap <= tol && op_rel <= OP_TOL_FACTOR * tol;
        }
        // the explicit residual decides only where it can change what happens next:
        // for the pairs about to be locked, and for all once every wanted pair passes
        // the estimates (the test that ends the iteration); a pair that passes while
        // others do not is confirmed in a later cycle (deferred, not skipped)
        let all_pass = passes[nlock..].iter().all(|&p| p);
        for i in nlock..wx {
            if passes[i] && (all_pass || schur_res[i] <= LOCK_FACTOR * tol) {
                let lambda = self.sigma + ONE / t[(i, i)];
                self.ritz_vector(t, q, i, z);
                let r = self.residual_of_x(lambda);
                resid[i] = r;
                conv[i] = r <= tol;
            }
        }
        (resid, schur_res, conv)
    }
}

/// The wanted set of the Schur form `t`: the `nev` largest |θ| above the
/// infinite-eigenvalue floor; members are everything at least as close to σ as the
/// nev-th value (ties, e.g. conjugate pairs or multiple copies, all count). Returns
/// (number wanted, membership per diagonal entry).
fn wanted(t: &Mat<C>, nev: usize) -> (usize, Vec<bool>) {
    let mm = t.nrows();
    let theta_max = (0..mm).map(|i| t[(i, i)].norm()).fold(0.0, f64::max);
    let floor = THETA_FLOOR * theta_max;
    let mut order: Vec<usize> = (0..mm).filter(|&i| t[(i, i)].norm() > floor).collect();
    order.sort_by(|&x, &y| t[(y, y)].norm().total_cmp(&t[(x, x)].norm()));
    let wcount = order.len().min(nev);
    let mut in_w = vec![false; mm];
    if wcount > 0 {
        let thr = t[(order[wcount - 1], order[wcount - 1])].norm() * (1.0 - 1e-8);
        for &i in &order {
            in_w[i] = t[(i, i)].norm() >= thr;
        }
    }
    (wcount, in_w)
}

/// The number p of Schur vectors kept at a restart: half the active part, at least
/// one more than the wanted window `want`, never splitting a cluster of (nearly)
/// equal |θ| nor (in real arithmetic) a complex-conjugate pair.
fn kept_size(
    t: &Mat<C>,
    closed: &dyn Fn(&Mat<C>, usize) -> bool,
    q: &Mat<C>,
    mm: usize,
    nlock: usize,
    want: usize,
) -> usize {
    let mut p = (nlock + (mm - nlock) / 2)
        .max(want + 1)
        .min(mm.saturating_sub(1))
        .max(nlock);
    while p > nlock && p + 1 < mm && {
        let a = t[(p - 1, p - 1)].norm();
        (a - t[(p, p)].norm()).abs() <= 1e-6 * a
    } {
        p += 1;
    }
    if !closed(q, p) {
        let p0 = p;
        while p + 1 < mm && !closed(q, p) {
            p += 1;
        }
        if !closed(q, p) {
            p = p0;
            while p > nlock && !closed(q, p) {
                p -= 1;
            }
        }
    }
    p
}
