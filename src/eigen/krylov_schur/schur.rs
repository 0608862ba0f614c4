//! The small dense complex Schur machinery of the Rayleigh quotient (order ≤ ncv):
//! Hessenberg reduction and shifted QR, reordering by swaps of adjacent diagonal
//! entries (wanted values first, locked ones kept in front), eigenvectors of the
//! triangular factor, and the real basis of a conjugation-closed invariant subspace
//! (real arithmetic at a restart).

use super::scalar::{abs1, C, ONE, ZERO};
use super::KrylovSchurError;
use faer::Mat;

/// Complex plane rotation `G = [c s; −s̄ c]` with `G [f; g] = [r; 0]`,
/// `c` real.
pub(super) fn givens(f: C, g: C) -> (f64, C, C) {
    if g == ZERO {
        return (1.0, ZERO, f);
    }
    if f == ZERO {
        let ga = g.norm();
        return (0.0, g.conj() / ga, C::new(ga, 0.0));
    }
    let fa = f.norm();
    let ga = g.norm();
    let nrm = fa.hypot(ga);
    let phase = f / fa;
    (fa / nrm, phase * g.conj() / nrm, phase * nrm)
}

/// Rows `i`, `k` of `m` (columns `cols`) ← `G` applied from the left.
pub(super) fn rot_rows(
    m: &mut Mat<C>,
    i: usize,
    k: usize,
    cols: std::ops::Range<usize>,
    c: f64,
    s: C,
) {
    for j in cols {
        let x = m[(i, j)];
        let y = m[(k, j)];
        m[(i, j)] = x * c + s * y;
        m[(k, j)] = y * c - s.conj() * x;
    }
}

/// Columns `i`, `k` of `m` (rows `rows`) ← multiplied from the right by `Gᴴ`.
pub(super) fn rot_cols(
    m: &mut Mat<C>,
    i: usize,
    k: usize,
    rows: std::ops::Range<usize>,
    c: f64,
    s: C,
) {
    for r in rows {
        let x = m[(r, i)];
        let y = m[(r, k)];
        m[(r, i)] = x * c + y * s.conj();
        m[(r, k)] = y * c - x * s;
    }
}

/// Householder reduction `A ← Hᴴ A H` to upper Hessenberg form, `Z ← Z H`.
pub(super) fn hessenberg_reduce(a: &mut Mat<C>, z: &mut Mat<C>) {
    let n = a.nrows();
    if n < 3 {
        return;
    }
    let mut v = vec![ZERO; n];
    for c in 0..n - 2 {
        let len = n - c - 1;
        let tail: f64 = (c + 2..n).map(|i| a[(i, c)].norm_sqr()).sum();
        if tail == 0.0 {
            continue;
        }
        let alpha = a[(c + 1, c)];
        let xnorm = (alpha.norm_sqr() + tail).sqrt();
        let phase = if alpha == ZERO {
            ONE
        } else {
            alpha / alpha.norm()
        };
        let beta = -phase * xnorm;
        v[0] = alpha - beta;
        for i in c + 2..n {
            v[i - c - 1] = a[(i, c)];
        }
        let tau = 2.0 / v[..len].iter().map(|x| x.norm_sqr()).sum::<f64>();
        for j in c..n {
            let mut s = ZERO;
            for (i, vi) in v[..len].iter().enumerate() {
                s += vi.conj() * a[(c + 1 + i, j)];
            }
            s *= tau;
            for (i, vi) in v[..len].iter().enumerate() {
                a[(c + 1 + i, j)] -= vi * s;
            }
        }
        for m in [&mut *a, &mut *z] {
            for r in 0..n {
                let mut s = ZERO;
                for (i, vi) in v[..len].iter().enumerate() {
                    s += m[(r, c + 1 + i)] * vi;
                }
                s *= tau;
                for (i, vi) in v[..len].iter().enumerate() {
                    m[(r, c + 1 + i)] -= s * vi.conj();
                }
            }
        }
        a[(c + 1, c)] = beta;
        for i in c + 2..n {
            a[(i, c)] = ZERO;
        }
    }
}

/// Eigenvalue of `[a b; c d]` closest to `d` (Wilkinson shift).
pub(super) fn wilkinson(a: C, b: C, c: C, d: C) -> C {
    let p = (a - d) * 0.5;
    let bc = b * c;
    let mut sq = (p * p + bc).sqrt();
    if (p + sq).norm() < (p - sq).norm() {
        sq = -sq;
    }
    let den = p + sq;
    if den == ZERO {
        d
    } else {
        d - bc / den
    }
}

/// Single-shift complex QR algorithm on an upper Hessenberg matrix: on
/// return `h` is upper triangular (the Schur form) and `z ← z Q`.
/// Returns `false` if the iteration did not converge.
pub(super) fn hessenberg_qr(h: &mut Mat<C>, z: &mut Mat<C>) -> bool {
    let n = h.nrows();
    let eps = f64::EPSILON;
    let mut hnorm = 0.0f64;
    for j in 0..n {
        for i in 0..n {
            hnorm = hnorm.max(abs1(h[(i, j)]));
        }
    }
    if hnorm == 0.0 {
        return true;
    }
    let max_total = 60 * n.max(10);
    let mut total = 0usize;
    let mut its = 0usize;
    let mut ihi = n;
    while ihi > 0 {
        let mut lo = ihi - 1;
        while lo > 0 {
            let sub = abs1(h[(lo, lo - 1)]);
            let mut s = abs1(h[(lo - 1, lo - 1)]) + abs1(h[(lo, lo)]);
            if s == 0.0 {
                s = hnorm;
            }
            if sub <= eps * s {
                h[(lo, lo - 1)] = ZERO;
                break;
            }
            lo -= 1;
        }
        if lo + 1 == ihi {
            ihi -= 1;
            its = 0;
            continue;
        }
        total += 1;
        its += 1;
        if total > max_total {
            return false;
        }
        let d = h[(ihi - 1, ihi - 1)];
        let c = h[(ihi - 1, ihi - 2)];
        let mu = if its.is_multiple_of(10) {
            // exceptional shift to break stagnation
            d + C::new(0.75 * abs1(c), 0.25 * abs1(c))
        } else {
            wilkinson(h[(ihi - 2, ihi - 2)], h[(ihi - 2, ihi - 1)], c, d)
        };
        for k in lo..ihi - 1 {
            let (x, y) = if k == lo {
                (h[(lo, lo)] - mu, h[(lo + 1, lo)])
            } else {
                (h[(k, k - 1)], h[(k + 1, k - 1)])
            };
            let (cs, sn, r) = givens(x, y);
            let start = if k == lo { lo } else { k - 1 };
            rot_rows(h, k, k + 1, start..n, cs, sn);
            if k > lo {
                h[(k, k - 1)] = r;
                h[(k + 1, k - 1)] = ZERO;
            }
            rot_cols(h, k, k + 1, 0..(k + 3).min(ihi), cs, sn);
            rot_cols(z, k, k + 1, 0..n, cs, sn);
        }
    }
    for j in 0..n {
        for i in j + 1..n {
            h[(i, j)] = ZERO;
        }
    }
    true
}

/// Complex Schur form of the diagonal block `t[lo..hi, lo..hi]` of the block
/// upper triangular `t` (`t[lo..hi, 0..lo] = 0`).  The unitary factor `Z`
/// is applied to the rest of `t` (`t[0..lo, lo..hi] ← t[0..lo, lo..hi] Z`,
/// `t[lo..hi, hi..] ← Zᴴ t[lo..hi, hi..]`), to the residual row `bt` and to
/// the columns `lo..hi` of `q`.
pub(super) fn schur_block(
    t: &mut Mat<C>,
    q: &mut Mat<C>,
    bt: &mut [C],
    lo: usize,
    hi: usize,
) -> Result<(), KrylovSchurError> {
    let mm = t.nrows();
    let na = hi - lo;
    if na == 0 {
        return Ok(());
    }
    let mut sa = Mat::from_fn(na, na, |i, j| t[(lo + i, lo + j)]);
    if (0..na).all(|j| (j + 1..na).all(|i| sa[(i, j)] == ZERO)) {
        return Ok(()); // already triangular
    }
    let mut za = Mat::<C>::identity(na, na);
    hessenberg_reduce(&mut sa, &mut za);
    if !hessenberg_qr(&mut sa, &mut za) {
        return Err(KrylovSchurError::DenseSchur { size: na });
    }
    for j in 0..na {
        for i in 0..na {
            t[(lo + i, lo + j)] = sa[(i, j)];
        }
    }
    if lo > 0 {
        let top = t.as_ref().get(0..lo, lo..hi) * &za;
        t.as_mut().get_mut(0..lo, lo..hi).copy_from(&top);
    }
    if hi < mm {
        let right = za.adjoint() * t.as_ref().get(lo..hi, hi..mm);
        t.as_mut().get_mut(lo..hi, hi..mm).copy_from(&right);
    }
    let brow = Mat::from_fn(1, na, |_, j| bt[lo + j]) * &za;
    for j in 0..na {
        bt[lo + j] = brow[(0, j)];
    }
    let qcols = q.as_ref().get(0..mm, lo..hi) * &za;
    q.as_mut().get_mut(0..mm, lo..hi).copy_from(&qcols);
    Ok(())
}

/// Swaps the adjacent diagonal entries `i`, `i+1` of the upper triangular
/// `t` by a unitary rotation, updating `q` and the residual row `bt`.
pub(super) fn swap_adjacent(t: &mut Mat<C>, q: &mut Mat<C>, bt: &mut [C], i: usize) {
    let mm = t.nrows();
    let t11 = t[(i, i)];
    let t22 = t[(i + 1, i + 1)];
    let (c, s, _) = givens(t[(i, i + 1)], t22 - t11);
    rot_rows(t, i, i + 1, i..mm, c, s);
    rot_cols(t, i, i + 1, 0..i + 2, c, s);
    rot_cols(q, i, i + 1, 0..q.nrows(), c, s);
    let x = bt[i];
    let y = bt[i + 1];
    bt[i] = x * c + y * s.conj();
    bt[i + 1] = y * c - x * s;
    t[(i + 1, i)] = ZERO;
    t[(i, i)] = t22;
    t[(i + 1, i + 1)] = t11;
}

/// Stable insertion sort of the diagonal block `lo..hi` by |θ| descending.
pub(super) fn sort_desc(t: &mut Mat<C>, q: &mut Mat<C>, bt: &mut [C], lo: usize, hi: usize) {
    for i in lo + 1..hi {
        let mut j = i;
        while j > lo && t[(j - 1, j - 1)].norm() < t[(j, j)].norm() {
            swap_adjacent(t, q, bt, j - 1);
            j -= 1;
        }
    }
}

/// Moves the flagged entries of the diagonal block `0..flags.len()` to its
/// front (stable).
pub(super) fn partition_front(t: &mut Mat<C>, q: &mut Mat<C>, bt: &mut [C], flags: &mut [bool]) {
    for i in 1..flags.len() {
        let mut j = i;
        while j > 0 && flags[j] && !flags[j - 1] {
            swap_adjacent(t, q, bt, j - 1);
            flags.swap(j - 1, j);
            j -= 1;
        }
    }
}

/// Eigenvector `z` (entries `0..=i`, `z_i = 1`) of the upper triangular `t`
/// for the eigenvalue `t_ii`, by back substitution with perturbed
/// denominators (as LAPACK's `ztrevc`).
pub(super) fn tri_eigvec(t: &Mat<C>, i: usize, z: &mut [C]) {
    z.fill(ZERO);
    z[i] = ONE;
    let lam = t[(i, i)];
    let smin = (f64::EPSILON * lam.norm()).max(f64::MIN_POSITIVE * 1e20);
    for r in (0..i).rev() {
        let mut s = ZERO;
        for (cidx, zc) in z.iter().enumerate().take(i + 1).skip(r + 1) {
            s += t[(r, cidx)] * zc;
        }
        let mut d = t[(r, r)] - lam;
        if d.norm() < smin {
            d = C::new(smin, 0.0);
        }
        z[r] = -s / d;
        let big = z[..=i].iter().map(|v| abs1(*v)).fold(0.0, f64::max);
        if big > 1e100 {
            for v in z[..=i].iter_mut() {
                *v /= big;
            }
        }
    }
}

/// `‖Im(Q_k Q_kᴴ)‖_max` small: the span of the first `k` columns of the
/// unitary `q` is closed under complex conjugation (it has a real basis).
pub(super) fn conj_closed(q: &Mat<C>, k: usize) -> bool {
    let mm = q.nrows();
    for i in 0..mm {
        for j in 0..i {
            let mut s = 0.0;
            for c in 0..k {
                let (a, b) = (q[(i, c)], q[(j, c)]);
                s += a.im * b.re - a.re * b.im;
            }
            if s.abs() > 1e-10 {
                return false;
            }
        }
    }
    true
}

/// Real orthonormal basis `U` (`mm × p`, returned with zero imaginary parts)
/// of the conjugation-closed span of `q[:, 0..p]`, with `U[:, 0..nl]`
/// spanning `q[:, 0..nl]`.  Pivoted Gram–Schmidt on the real and imaginary
/// parts of the columns.
pub(super) fn real_basis(q: &Mat<C>, nl: usize, p: usize) -> Mat<C> {
    let mm = q.nrows();
    let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(a, b)| a * b).sum::<f64>();
    let axpy = |y: &mut [f64], a: f64, x: &[f64]| {
        for (yi, xi) in y.iter_mut().zip(x) {
            *yi += a * xi;
        }
    };
    let mut basis: Vec<Vec<f64>> = Vec::with_capacity(p);
    for (lo, hi) in [(0, nl), (nl, p)] {
        let mut cands: Vec<Vec<f64>> = Vec::with_capacity(2 * (hi - lo));
        for j in lo..hi {
            cands.push((0..mm).map(|i| q[(i, j)].re).collect());
            cands.push((0..mm).map(|i| q[(i, j)].im).collect());
        }
        for c in cands.iter_mut() {
            for _ in 0..2 {
                for b in &basis {
                    let d = dot(b, c);
                    axpy(c, -d, b);
                }
            }
        }
        for _ in lo..hi {
            let imax = (0..cands.len())
                .max_by(|&x, &y| dot(&cands[x], &cands[x]).total_cmp(&dot(&cands[y], &cands[y])))
                .unwrap_or(0);
            let mut c = cands.swap_remove(imax);
            for b in &basis {
                let d = dot(b, &c);
                axpy(&mut c, -d, b);
            }
            let nc = dot(&c, &c).sqrt();
            if nc > 0.0 {
                for ci in c.iter_mut() {
                    *ci /= nc;
                }
            }
            for other in cands.iter_mut() {
                let d = dot(&c, other);
                axpy(other, -d, &c);
            }
            basis.push(c);
        }
    }
    Mat::from_fn(mm, p, |i, j| C::new(basis[j][i], 0.0))
}

// ---------------------------------------------------------------------------
// The iteration
