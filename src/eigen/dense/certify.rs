//! Two-sided refinement and a condition-aware accuracy |δλ| [1/s] for every
//! eigenvalue of the dense path ([`super::deflated_refining`]), on the full
//! descriptor pencil `(A, E)` of Eq. (12) in its Ruiz-balanced form
//! `(Â, Ê) = (D_r A D_c, D_r E D_c)` (powers of two: exact).
//!
//! # Why
//!
//! The dense eigensolve runs on the constraint-reduced pencil in the coordinates
//! `y` of an orthonormal null-space basis `N` of C_q (seeded-randomly rotated):
//! `K_r = NᵀKN` mixes every coordinate, so the stiff axial rows (EA) reach every
//! entry and no diagonal scaling of the reduced pencil can separate them again. The
//! low modes then carry an error of about `ε‖K_r‖/k_low` however small the backward
//! error of the lifted pair is on the full pencil, where ‖A‖ is that same axial
//! stiffness (measured, issue 13: the NREL 5-MW blade, EA = 10⁶·max EI, 48
//! elements: the 1st flap value 2.3e-5·|λ| off balanced QZ, the old normwise
//! estimate `max(η, ε)(‖A‖ + |λ|‖E‖)/‖E‖` claiming 2.3e-7·|λ|: it has no
//! eigenvalue condition number).
//!
//! # What
//!
//! The values are grouped into clusters (chains of values closer than
//! [`CLUSTER_TOL`]·|λ|; a simple value is a cluster of one). For each cluster of
//! k values, with one complex sparse LU of `Â − σÊ` at its centre σ (plus a
//! relative offset of 1e-12 so that the LU is never exactly singular):
//!
//! 1. right block inverse iteration `X ← (Â − σÊ)⁻¹ÊX` and left block inverse
//!    iteration `W ← (Â − σÊ)⁻ᵀÊᵀW` ([`STEPS`] steps each, orthonormalized; the
//!    left one starts from the right states), both with the same LU;
//! 2. the k × k two-sided projection `H = WᵀÂX`, `G = WᵀÊX` (no conjugation); its
//!    eigenvalues μ (of `G⁻¹H`) are the refined values, its right eigenvectors give
//!    the refined right vectors `x = D_c X v`, its left eigenvectors (rows of
//!    `V⁻¹G⁻¹`) the left vectors `w = D_r W u` with `wᵀEx = 1`. The error of a
//!    two-sided Rayleigh quotient is of second order in the errors of the two
//!    subspaces, so the values no longer depend on the mixing of the dense solve.
//!
//! A refined value replaces the dense one if it moved by at most
//! [`MAX_MOVE`]·|λ| and its backward error on the original pencil passes the
//! check ([`super::super::inverse_iteration::BACKWARD_ERROR_TOL`]).
//!
//! # The accuracy
//!
//! Per value, the smaller of two first-order bounds:
//!
//! * per pair: `|δλ| ≤ |μ − μ'| + ε κ_c`, `κ_c = Σ|w|(|A||x| + |λ||E||x|) / |wᵀEx|`
//!   ([`crate::eigen::sparse::ops::componentwise_numerator`] over the stored
//!   summands of A and E): `ε κ_c` is the change of λ when every summand of the
//!   assembled matrices is perturbed by ε of its size (componentwise, hence
//!   invariant under the balancing), and `|μ − μ'|` the change of the projected
//!   value in the last inverse-iteration step (the truncation of the iteration);
//! * per cluster (k > 1): with `H̃ = G⁻¹H` and its centre `λ̄`, every eigenvalue
//!   of the perturbed projected pencil lies within
//!   `ρ = ‖H̃ − λ̄I‖_F + ε‖G⁻¹‖_F ‖N_C‖_F` of `λ̄`, `N_C = |W|ᵀ(|A| + |λ̄||E|)|X|`
//!   (the entrywise bound of `Wᵀ(δA − λ̄δE)X`), so `|δλ| ≤ |μ − λ̄| + ρ` plus the
//!   truncation: a bound on the cluster as a whole that does not blow up when the
//!   k copies of a (nearly) multiple value cannot be told apart (the per-vector κ
//!   of a multiple value depends on which vectors of its subspace were picked).
//!
//! Both assume the perturbation is small enough for first-order theory (a simple
//! or semisimple cluster); values at or below the Jordan floor
//! `JORDAN_FACTOR·√(ε‖A‖/‖E‖)` (the free rotation pair, a 2 × 2 Jordan block at
//! zero) are not refined and get `max(normwise, √(ε‖A‖/‖E‖))`
//! ([`super::Spectrum::jordan_accuracy`]), the attainable accuracy of a defective
//! value; an exact zero (a deflated cyclic coordinate) keeps the normwise estimate.
//!
//! Conjugate pairs of the real pencil: only the value with Im λ > 0 is refined, its
//! partner gets the conjugate value, vector and accuracy (bitwise the same
//! computation). Values with |Im λ| ≤ [`CLUSTER_TOL`]·|λ| are refined on their own;
//! a simple value the dense solve returned exactly real stays real (its refined
//! imaginary part, ~ε|λ|, is the round-off of the complex shift; callers select
//! real roots by `Im λ ≥ 0`).

use crate::eigen::inverse_iteration::{
    backward_error, shifted_lu, spmv, DensePair, FullPencil, SymbolicShift, BACKWARD_ERROR_TOL,
    REFINE_ABOVE,
};
use crate::eigen::sparse::ops::componentwise_numerator;
use faer::c64;
use faer::linalg::solvers::{DenseSolveCore, Solve};
use faer::sparse::SparseColMatRef;
use faer::Mat;

/// Values closer than this fraction of |λ| form one cluster.
pub const CLUSTER_TOL: f64 = 1e-3;

/// A refined value that moved by more than this fraction of |λ| is not taken.
pub const MAX_MOVE: f64 = 1e-3;

/// Inverse-iteration steps per cluster and side (each reduces the error of the
/// subspace by |λ − σ| / (distance to the next eigenvalue); σ is the dense value).
pub const STEPS: usize = 3;

/// The values with |λ| at most this multiple of `√(ε‖A‖/‖E‖)` are Jordan-limited
/// (the same factor as the Krylov–Schur path's).
pub const JORDAN_FACTOR: f64 = 10.0;

/// The balanced full state `x̂ = D_c⁻¹[z; λz; γ]` of a pair.
fn balanced_state(fp: &FullPencil, pair: &DensePair) -> Vec<c64> {
    let (lam, z, _, gamma) = pair;
    z.iter()
        .copied()
        .chain(z.iter().map(|v| *v * lam))
        .chain(gamma.iter().copied())
        .zip(&fp.dc)
        .map(|(v, d)| v / d)
        .collect()
}

/// `y = Aᵀx` for a real sparse `A` and a complex `x`.
fn spmv_t(a: SparseColMatRef<'_, usize, f64>, x: &[c64]) -> Vec<c64> {
    (0..a.ncols())
        .map(|j| {
            a.row_idx_of_col_raw(j)
                .iter()
                .zip(a.val_of_col(j))
                .map(|(&i, &v)| x[i] * v)
                .sum()
        })
        .collect()
}

fn dot_t(a: &[c64], b: &[c64]) -> c64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm2(a: &[c64]) -> f64 {
    a.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt()
}

fn frobenius(m: &Mat<c64>) -> f64 {
    (0..m.ncols())
        .flat_map(|j| (0..m.nrows()).map(move |i| (i, j)))
        .map(|(i, j)| m[(i, j)].norm_sqr())
        .sum::<f64>()
        .sqrt()
}

/// Orthonormalizes `x` in place (Gram–Schmidt twice, Hermitian inner product);
/// `false` if a vector is (numerically) in the span of the ones before it.
fn orthonormalize(x: &mut [Vec<c64>]) -> bool {
    for j in 0..x.len() {
        let n0 = norm2(&x[j]);
        for _ in 0..2 {
            let (head, tail) = x.split_at_mut(j);
            for h in head.iter() {
                let c: c64 = h.iter().zip(&tail[0]).map(|(a, b)| a.conj() * b).sum();
                tail[0].iter_mut().zip(h).for_each(|(a, b)| *a -= c * b);
            }
        }
        let nj = norm2(&x[j]);
        if !(nj > 1e-10 * n0 && nj.is_finite()) {
            return false;
        }
        x[j].iter_mut().for_each(|v| *v /= nj);
    }
    true
}

/// The two-sided projection of bases `x`, `w` (balanced): the projected values μ,
/// the right coefficient matrix V (columns) and the left one U (rows, `UGV = I`),
/// and `G⁻¹H`.
struct Projection {
    mu: Vec<c64>,
    v: Mat<c64>,
    u: Mat<c64>,
    h_tilde: Mat<c64>,
    g_inv: Mat<c64>,
}

fn project(fp: &FullPencil, x: &[Vec<c64>], w: &[Vec<c64>]) -> Option<Projection> {
    let k = x.len();
    let ax: Vec<Vec<c64>> = x.iter().map(|xi| spmv(fp.ab.as_ref(), xi)).collect();
    let ex: Vec<Vec<c64>> = x.iter().map(|xi| spmv(fp.eb.as_ref(), xi)).collect();
    let h = Mat::<c64>::from_fn(k, k, |i, j| dot_t(&w[i], &ax[j]));
    let g = Mat::<c64>::from_fn(k, k, |i, j| dot_t(&w[i], &ex[j]));
    let g_lu = g.partial_piv_lu();
    let g_inv = g_lu.inverse();
    let h_tilde = &g_inv * &h;
    let (mu, v) = if k == 1 {
        (vec![h_tilde[(0, 0)]], Mat::<c64>::identity(1, 1))
    } else {
        let e = h_tilde.eigen().ok()?;
        ((0..k).map(|c| e.S()[c]).collect(), e.U().to_owned())
    };
    let u = v.partial_piv_lu().solve(&g_inv);
    let finite = |m: &Mat<c64>| {
        (0..m.ncols())
            .all(|j| (0..m.nrows()).all(|i| m[(i, j)].re.is_finite() && m[(i, j)].im.is_finite()))
    };
    (mu.iter().all(|z| z.re.is_finite() && z.im.is_finite()) && finite(&u) && finite(&v)).then_some(
        Projection {
            mu,
            v,
            u,
            h_tilde,
            g_inv,
        },
    )
}

/// One refined cluster: per value (in the order of the projection) μ, the right
/// full state x and left vector w (original coordinates), and the accuracy.
struct Refined {
    mu: Vec<c64>,
    right: Vec<Vec<c64>>,
    accuracy: Vec<f64>,
}

/// Refines the cluster with balanced states `starts` around `centre` (see the
/// module docs); `None` where the factorization, an orthonormalization or the
/// projection fails.
fn refine_cluster(
    fp: &FullPencil,
    starts: &[Vec<c64>],
    centre: c64,
    symbolic: &mut Option<SymbolicShift>,
) -> Option<Refined> {
    let k = starts.len();
    let sigma = centre + c64::new(0.6, 0.8) * (1e-12 * centre.norm().max(1e-8));
    let lu = shifted_lu(fp.ab.as_ref(), fp.eb.as_ref(), sigma, symbolic).ok()?;
    let order = starts[0].len();
    let (mut x, mut w) = (starts.to_vec(), starts.to_vec());
    let mut prev = None;
    for step in 0..STEPS {
        if !(orthonormalize(&mut x) && orthonormalize(&mut w)) {
            return None;
        }
        if step + 1 == STEPS {
            prev = Some(project(fp, &x, &w)?);
        }
        for xi in x.iter_mut() {
            let mut y = spmv(fp.eb.as_ref(), xi);
            lu.solve_in_place(faer::MatMut::from_column_major_slice_mut(&mut y, order, 1));
            *xi = y;
        }
        for wi in w.iter_mut() {
            let mut y = spmv_t(fp.eb.as_ref(), wi);
            lu.solve_transpose_in_place(faer::MatMut::from_column_major_slice_mut(
                &mut y, order, 1,
            ));
            *wi = y;
        }
    }
    if !(orthonormalize(&mut x) && orthonormalize(&mut w)) {
        return None;
    }
    let pr = project(fp, &x, &w)?;
    let prev = prev?;
    // vectors of the projection in original coordinates
    let combine = |basis: &[Vec<c64>], coef: &dyn Fn(usize) -> c64, scale: &[f64]| {
        let mut out = vec![c64::new(0.0, 0.0); order];
        for (m, b) in basis.iter().enumerate() {
            let c = coef(m);
            out.iter_mut().zip(b).for_each(|(o, v)| *o += c * v);
        }
        out.iter_mut().zip(scale).for_each(|(o, d)| *o *= *d);
        out
    };
    let right: Vec<Vec<c64>> = (0..k)
        .map(|j| combine(&x, &|m| pr.v[(m, j)], &fp.dc))
        .collect();
    let left: Vec<Vec<c64>> = (0..k)
        .map(|j| combine(&w, &|m| pr.u[(j, m)], &fp.dr))
        .collect();
    let xo: Vec<Vec<c64>> = x
        .iter()
        .map(|b| b.iter().zip(&fp.dc).map(|(v, d)| v * d).collect())
        .collect();
    let wo: Vec<Vec<c64>> = w
        .iter()
        .map(|b| b.iter().zip(&fp.dr).map(|(v, d)| v * d).collect())
        .collect();
    // truncation: the change of each value in the last step (nearest previous one)
    let change: Vec<f64> = pr
        .mu
        .iter()
        .map(|m| {
            prev.mu
                .iter()
                .map(|p| (p - m).norm())
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    let max_change = change.iter().copied().fold(0.0, f64::max);
    let centre_mu = pr.mu.iter().sum::<c64>() / k as f64;
    let cluster_radius = (k > 1).then(|| {
        let mut shifted = pr.h_tilde.clone();
        for i in 0..k {
            shifted[(i, i)] -= centre_mu;
        }
        let nc = Mat::<c64>::from_fn(k, k, |a, b| {
            c64::new(
                componentwise_numerator(&fp.a_abs, &fp.e_abs, &xo[b], &wo[a], centre_mu.norm()),
                0.0,
            )
        });
        frobenius(&shifted) + f64::EPSILON * frobenius(&pr.g_inv) * frobenius(&nc)
    });
    let accuracy = (0..k)
        .map(|j| {
            let (x, w, mu) = (&right[j], &left[j], pr.mu[j]);
            let wex = dot_t(w, &spmv(fp.e.as_ref(), x)).norm();
            let num = componentwise_numerator(&fp.a_abs, &fp.e_abs, x, w, mu.norm());
            let per_pair = change[j] + f64::EPSILON * num / wex;
            let per_cluster =
                cluster_radius.map_or(f64::INFINITY, |r| (mu - centre_mu).norm() + r + max_change);
            let acc = per_pair.min(per_cluster);
            if acc.is_finite() {
                acc
            } else {
                f64::INFINITY
            }
        })
        .collect();
    Some(Refined {
        mu: pr.mu,
        right,
        accuracy,
    })
}

/// Clusters (index sets, chains of values closer than [`CLUSTER_TOL`]·|λ|) among
/// the pairs `idx` of `values`.
fn clusters(values: &[c64], idx: &[usize]) -> Vec<Vec<usize>> {
    crate::eigen::chain_clusters(values, idx, CLUSTER_TOL)
}

/// The conjugate partner (index into `pairs`) of each selected value with
/// Im λ < −[`CLUSTER_TOL`]·|λ|: the nearest unused value to its conjugate with
/// Im λ > 0, if it is within [`CLUSTER_TOL`]·|λ|.
fn conjugate_partners(values: &[c64], sel: &[usize]) -> Vec<Option<usize>> {
    let mut partner = vec![None; values.len()];
    let mut used = vec![false; values.len()];
    let upper = |l: c64| l.im > CLUSTER_TOL * l.norm();
    for &i in sel {
        let l = values[i];
        if !(l.im < -CLUSTER_TOL * l.norm()) {
            continue;
        }
        let best = sel
            .iter()
            .copied()
            .filter(|&j| !used[j] && upper(values[j]))
            .min_by(|&p, &q| {
                (values[p] - l.conj())
                    .norm()
                    .total_cmp(&(values[q] - l.conj()).norm())
                    .then(p.cmp(&q))
            });
        if let Some(j) = best {
            if (values[j] - l.conj()).norm() <= CLUSTER_TOL * l.norm() {
                used[j] = true;
                partner[i] = Some(j);
            }
        }
    }
    partner
}

/// Refines the selected pairs (`selected[i]`) of one block in place (see the module
/// docs) and returns the accuracy |δλ| [1/s] of every pair (the normwise estimate
/// for pairs not selected: [`super::Refine::Lowest`]).
pub(super) fn certify(fp: &FullPencil, pairs: &mut [DensePair], selected: &[bool]) -> Vec<f64> {
    let n = fp.n;
    let mut accuracy: Vec<f64> = pairs.iter().map(|q| fp.normwise(q.2, q.0)).collect();
    let floor = JORDAN_FACTOR * fp.jordan();
    let values: Vec<c64> = pairs.iter().map(|q| q.0).collect();
    let sel: Vec<usize> = (0..pairs.len()).filter(|&i| selected[i]).collect();
    for &i in &sel {
        let l = values[i].norm();
        if l <= floor && l > 0.0 {
            accuracy[i] = accuracy[i].max(fp.jordan());
        }
    }
    let partner = conjugate_partners(&values, &sel);
    let own: Vec<usize> = sel
        .iter()
        .copied()
        .filter(|&i| partner[i].is_none() && values[i].norm() > floor)
        .collect();
    let mut symbolic = None;
    for c in clusters(&values, &own) {
        let starts: Vec<Vec<c64>> = c.iter().map(|&i| balanced_state(fp, &pairs[i])).collect();
        let centre = c.iter().map(|&i| values[i]).sum::<c64>() / c.len() as f64;
        let Some(r) = refine_cluster(fp, &starts, centre, &mut symbolic) else {
            // no certificate could be computed: the value keeps the dense one, its
            // accuracy is unknown
            for &i in &c {
                accuracy[i] = f64::INFINITY;
            }
            continue;
        };
        apply(fp, pairs, &mut accuracy, &c, &r, n);
    }
    for (i, p) in partner.iter().enumerate() {
        if let Some(j) = *p {
            let (l, z, eta, gamma) = pairs[j].clone();
            pairs[i] = (
                l.conj(),
                z.iter().map(|v| v.conj()).collect(),
                eta,
                gamma.iter().map(|v| v.conj()).collect(),
            );
            accuracy[i] = accuracy[j];
        }
    }
    accuracy
}

/// Takes the refined values of cluster `c` where they pass (moved by at most
/// [`MAX_MOVE`]·|λ|, backward error on the original pencil within the check); a
/// value that is not taken keeps the dense one with the first-order bound
/// `|μ − λ| + accuracy(μ)`.
fn apply(
    fp: &FullPencil,
    pairs: &mut [DensePair],
    accuracy: &mut [f64],
    c: &[usize],
    r: &Refined,
    n: usize,
) {
    let k = c.len();
    let mut taken = vec![false; k];
    for &i in c {
        let old = pairs[i].0;
        let Some(j) = (0..k)
            .filter(|&j| !taken[j])
            .min_by(|&p, &q| (r.mu[p] - old).norm().total_cmp(&(r.mu[q] - old).norm()))
        else {
            accuracy[i] = f64::INFINITY;
            continue;
        };
        taken[j] = true;
        // a simple real value of the real pencil stays real (the imaginary part of
        // the refined value, ~ε|λ|, is the round-off of the complex shift)
        let mu = if k == 1 && old.im == 0.0 {
            c64::new(r.mu[j].re, 0.0)
        } else {
            r.mu[j]
        };
        // a cluster keeps the dense vectors (any basis of its invariant subspace is
        // one; the dense path's choice stays, e.g. which blade a multiple blade mode
        // shows), a simple value takes the refined one
        let kept: Vec<c64>;
        let x = if k > 1 {
            let (_, z, _, gamma) = &pairs[i];
            kept = z
                .iter()
                .copied()
                .chain(z.iter().map(|v| v * mu))
                .chain(gamma.iter().copied())
                .collect();
            &kept
        } else {
            &r.right[j]
        };
        let eta = backward_error(fp.a.as_ref(), fp.e.as_ref(), fp.norm_a, fp.norm_e, mu, x);
        let moved = (mu - old).norm();
        let zn = norm2(&x[..n]);
        let pass = moved <= MAX_MOVE * old.norm()
            && eta <= BACKWARD_ERROR_TOL
            && (eta <= REFINE_ABOVE || eta <= pairs[i].2)
            && zn > 0.0;
        if pass {
            let (_, z, e, gamma) = &mut pairs[i];
            z.iter_mut().zip(&x[..n]).for_each(|(zi, xi)| *zi = xi / zn);
            gamma
                .iter_mut()
                .zip(&x[2 * n..])
                .for_each(|(g, xi)| *g = xi / zn);
            *e = eta;
            pairs[i].0 = mu;
            accuracy[i] = r.accuracy[j];
        } else {
            accuracy[i] = moved + r.accuracy[j];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conjugates_pair_up_and_near_real_values_stay_alone() {
        let v = [
            c64::new(-0.1, 5.0),
            c64::new(-0.1, -5.0),
            c64::new(2.0, 1e-9),
            c64::new(2.0, -1e-9),
            c64::new(0.0, -7.0),
        ];
        let p = conjugate_partners(&v, &[0, 1, 2, 3, 4]);
        assert_eq!(p, vec![None, Some(0), None, None, None]);
        assert_eq!(
            clusters(&v, &[0, 2, 3, 4]),
            vec![vec![0], vec![2, 3], vec![4]]
        );
    }
}
