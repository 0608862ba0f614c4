//! The eigenvalues of one Krylov–Schur block refined cluster by cluster (nearly
//! equal values together) by block inverse iteration at a shift on the cluster.
//!
//! # Why
//!
//! A pair of the descriptor pencil (Eq. 12) with a backward error of 1e-21 can still
//! carry an eigenvalue error of 1e-6 [1/s] when the value is repeated: measured on
//! the 5-blade, 20-element rotor at 20 rpm, where a cyclic MBC block holds a blade
//! mode twice, Krylov–Schur at the small shift σ = 0.05 returned
//! `2.5e-6 ± 53.63662845i` and `−8.8e-9 ± 53.63662849i` for a value the dense path
//! gives as `6e-14 ± 53.63662849i` (an undamped gyroscopic system has purely
//! imaginary eigenvalues), and `2.4e-4 ± 333.2118i` at the next one. The Schur form
//! of a multiple eigenvalue splits it by round-off amplified by the
//! non-normality of the descriptor pencil; the error is a fraction of |λ − σ|. That
//! separated the copies by more than 1e-8·|λ| and lost one from the multiplicity.
//!
//! # What
//!
//! Nor is a simple value far from σ accurate: the Ritz value's error grows as
//! |λ − σ|² (measured: `−0.039 + 1164.058i` for `−3e-12 + 1164.058i`, the 60th
//! value of a block).
//!
//! The computed values are grouped into clusters (chains of values closer than
//! [`CLUSTER_TOL`]·|λ|; a simple value is a cluster of one). Every cluster of k
//! values gets its own shift σ_c (its centre): the k states are iterated [`STEPS`] times with
//! `OP_c = (A − σ_c E)⁻¹E` (one complex sparse LU of the balanced block pencil)
//! and orthonormalized, then the k × k Rayleigh quotient `H = Xᴴ OP_c X` gives
//! `θ` and `λ = σ_c + 1/θ`. The error of λ is now a fraction of |λ − σ_c|, which is
//! the cluster's width: the copies agree to round-off. A refined pair is kept only if
//! it moved by less than [`MAX_MOVE`]·|λ| and its backward error on the block's
//! original pencil is at most [`REFINE_ABOVE`]; else the Krylov–Schur pair stays.

use super::REFINE_ABOVE;
use crate::eigen::krylov_schur::ShiftInvertOperator;
use crate::eigen::sparse::ops::{componentwise_numerator, dot_t, pencil_residual, spmv_c};
use crate::eigen::sparse::prepare::Prepared;
use crate::eigen::sparse::refine::BackMapped;
use crate::eigen::sparse::{jordan_bound, JORDAN_FACTOR};
use faer::c64;
use faer::linalg::solvers::{DenseSolveCore, Solve};
use faer::Mat;

/// Values closer than this fraction of |λ| form one cluster.
pub const CLUSTER_TOL: f64 = 1e-3;

/// A refined value that moved by more than this fraction of |λ| is not taken.
pub const MAX_MOVE: f64 = 1e-3;

/// Inverse-iteration steps per cluster (each step reduces the error of the
/// subspace by |λ − σ_c| / (distance to the next eigenvalue)).
pub const STEPS: usize = 4;

/// Refines the clusters among the pairs of `b` (a block solved on `prep` with
/// `cyclic` deflated positions); returns how many pairs were replaced and the
/// accuracy estimate |δλ| [1/s] of every pair of `b` (see [`two_sided`];
/// infinite where none could be made: values below the Jordan floor, a failed
/// factorization or iteration).
pub(in crate::eigen::sparse) fn refine_clusters(
    prep: &Prepared,
    cyclic: &[usize],
    b: &mut BackMapped,
) -> (usize, Vec<f64>) {
    let floor = JORDAN_FACTOR * jordan_bound(prep.norm_a, prep.norm_e);
    let mut accuracy = vec![f64::INFINITY; b.values.len()];
    let mut replaced = 0;
    for c in clusters(&b.values, floor) {
        replaced += refine_one(prep, cyclic, b, &c, &mut accuracy);
    }
    (replaced, accuracy)
}

/// Index sets of the clusters among `values` (each value with |λ| > `floor` in
/// exactly one; chains of neighbours closer than [`CLUSTER_TOL`]·|λ|).
fn clusters(values: &[c64], floor: f64) -> Vec<Vec<usize>> {
    let idx: Vec<usize> = (0..values.len())
        .filter(|&k| values[k].norm() > floor)
        .collect();
    crate::eigen::chain_clusters(values, &idx, CLUSTER_TOL)
}

fn dot(a: &[c64], b: &[c64]) -> c64 {
    a.iter().zip(b).map(|(x, y)| x.conj() * y).sum()
}

fn norm(a: &[c64]) -> f64 {
    a.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt()
}

/// Orthonormalizes `x` in place (Gram–Schmidt twice); `false` if a vector is
/// (numerically) in the span of the ones before it.
fn orthonormalize(x: &mut [Vec<c64>]) -> bool {
    for j in 0..x.len() {
        let n0 = norm(&x[j]);
        for _ in 0..2 {
            for i in 0..j {
                let h = dot(&x[i], &x[j]);
                let (head, tail) = x.split_at_mut(j);
                tail[0]
                    .iter_mut()
                    .zip(&head[i])
                    .for_each(|(a, b)| *a -= h * b);
            }
        }
        let nj = norm(&x[j]);
        if !(nj > 1e-10 * n0) {
            return false;
        }
        x[j].iter_mut().for_each(|v| *v /= nj);
    }
    true
}

/// One cluster: shift on it, iterate, Rayleigh quotient, check; then the two-sided
/// accuracy of every pair of the cluster ([`two_sided`], into `accuracy`); returns
/// the pairs replaced.
fn refine_one(
    prep: &Prepared,
    cyclic: &[usize],
    b: &mut BackMapped,
    cluster: &[usize],
    accuracy: &mut [f64],
) -> usize {
    let Some(centre) = centre_of(b, cluster) else {
        return 0;
    };
    let Ok(mut op) = ShiftInvertOperator::new(prep.ab_sp.as_ref(), prep.eb_sp.as_ref(), centre)
    else {
        return 0;
    };
    let replaced = refine_right(prep, cyclic, b, cluster, centre, &mut op);
    two_sided(prep, b, cluster, op, accuracy);
    replaced
}

/// The cluster's centre (mean of its values).
fn centre_of(b: &BackMapped, cluster: &[usize]) -> Option<c64> {
    (!cluster.is_empty())
        .then(|| cluster.iter().map(|&i| b.values[i]).sum::<c64>() / cluster.len() as f64)
}

/// The states of `cluster` in the balanced pencil's coordinates: x̂ = D_c⁻¹ x.
fn balanced_states(b: &BackMapped, cluster: &[usize], prep: &Prepared) -> Vec<Vec<c64>> {
    cluster
        .iter()
        .map(|&i| {
            b.full[i]
                .iter()
                .zip(&prep.dc)
                .map(|(v, d)| v / *d)
                .collect()
        })
        .collect()
}

/// The right block inverse iteration of one cluster at `centre` with `op`; returns
/// the pairs replaced.
fn refine_right(
    prep: &Prepared,
    cyclic: &[usize],
    b: &mut BackMapped,
    cluster: &[usize],
    centre: c64,
    op: &mut ShiftInvertOperator<'_>,
) -> usize {
    let k = cluster.len();
    let mut x = balanced_states(b, cluster, prep);
    let order = x[0].len();
    let mut y = vec![c64::new(0.0, 0.0); order];
    for _ in 0..STEPS {
        if !orthonormalize(&mut x) {
            return 0;
        }
        for xi in x.iter_mut() {
            op.apply(xi, &mut y);
            xi.copy_from_slice(&y);
        }
    }
    if !orthonormalize(&mut x) {
        return 0;
    }
    let opx: Vec<Vec<c64>> = x
        .iter()
        .map(|xi| {
            op.apply(xi, &mut y);
            y.clone()
        })
        .collect();
    let h = Mat::<c64>::from_fn(k, k, |i, j| dot(&x[i], &opx[j]));
    let Ok(e) = h.eigen() else {
        return 0;
    };
    let mut new = vec![];
    for c in 0..k {
        let theta = e.S()[c];
        if !(theta.norm() > 0.0) {
            return 0;
        }
        let l = centre + c64::new(1.0, 0.0) / theta;
        let mut full = vec![c64::new(0.0, 0.0); order];
        for (j, xj) in x.iter().enumerate() {
            let u = e.U()[(j, c)];
            full.iter_mut().zip(xj).for_each(|(a, v)| *a += u * v);
        }
        full.iter_mut().zip(&prep.dc).for_each(|(a, d)| *a *= *d);
        let eta = pencil_residual(&prep.a_sp, &prep.e_sp, prep.norm_a, prep.norm_e, l, &full);
        new.push((l, full, eta));
    }
    // the refined values in the order of the old ones they replace (nearest first)
    let mut taken = vec![false; k];
    let mut plan = vec![];
    for &i in cluster {
        let old = b.values[i];
        let best = (0..k)
            .filter(|&c| !taken[c])
            .min_by(|&p, &q| (new[p].0 - old).norm().total_cmp(&(new[q].0 - old).norm()));
        let Some(c) = best else { return 0 };
        taken[c] = true;
        let (l, _, eta) = &new[c];
        if !((*l - old).norm() <= MAX_MOVE * old.norm() && *eta <= REFINE_ABOVE) {
            return 0;
        }
        plan.push((i, c));
    }
    for (i, c) in plan {
        let (l, full, eta) = std::mem::take(&mut new[c]);
        let mut z = prep.structural(cyclic, &full, l);
        let zn = norm(&z);
        if zn > 0.0 {
            z.iter_mut().for_each(|v| *v /= zn);
        }
        (b.values[i], b.vectors[i], b.full[i], b.residuals[i]) = (l, z, full, eta);
    }
    k
}

/// The accuracy |δλ| [1/s] of each pair of one cluster (after the right
/// refinement), into `accuracy`: left vectors by inverse iteration with the
/// transposed operator at the cluster centre (the same LU, [`STEPS`] steps from the
/// right states), the k × k two-sided projection `(ŴᵀÂX̂, ŴᵀÊX̂)` of the balanced
/// pencil with its right and left eigenvectors, and per pair
/// `|δλ| ≤ |μ − λ| + ε κ_c`:
///
/// * `μ`, the two-sided Rayleigh quotient: `μ − λ ≈ wᵀr / wᵀEx` is the
///   first-order error of the reported λ from its residual `r = (A − λE)x` — with
///   the condition number in it, which the normwise bound `η(‖A‖ + |λ|‖E‖)/‖E‖`
///   leaves out (measured, issue 13: on the NREL 5-MW blocks ‖A‖ = 2.2e16 from the
///   stiff EA, a backward error of 1e-22 on the original pencil still allowed an
///   error of 1.4e-5·|λ| of the dense path, whose bound claimed 2.3e-8·|λ|);
/// * `ε κ_c`, `κ_c = |w|ᵀ(|A| + |λ||E|)|x| / |wᵀEx|` over the stored summands: the
///   change of λ when every summand of the assembled matrices is rounded.
fn two_sided(
    prep: &Prepared,
    b: &BackMapped,
    cluster: &[usize],
    op: ShiftInvertOperator<'_>,
    accuracy: &mut [f64],
) {
    let Some(ld) = &prep.left else { return };
    let Ok(mut op_t) = op.into_transposed(ld.eb_t.as_ref()) else {
        return;
    };
    let k = cluster.len();
    let xs = balanced_states(b, cluster, prep);
    let mut w = xs.clone();
    let mut y = vec![c64::new(0.0, 0.0); xs[0].len()];
    for _ in 0..STEPS {
        if !orthonormalize(&mut w) {
            return;
        }
        for wi in w.iter_mut() {
            op_t.apply(wi, &mut y);
            wi.copy_from_slice(&y);
        }
    }
    if !orthonormalize(&mut w) {
        return;
    }
    let ax: Vec<Vec<c64>> = xs.iter().map(|x| spmv_c(&prep.ab_sp, x)).collect();
    let ex: Vec<Vec<c64>> = xs.iter().map(|x| spmv_c(&prep.eb_sp, x)).collect();
    let h = Mat::<c64>::from_fn(k, k, |i, j| dot_t(&w[i], &ax[j]));
    let g = Mat::<c64>::from_fn(k, k, |i, j| dot_t(&w[i], &ex[j]));
    // H V = G V Λ; the rows of Y = V⁻¹G⁻¹ are the left vectors: yᵀH = μ yᵀG
    let g_lu = g.partial_piv_lu();
    let Ok(e) = g_lu.solve(&h).eigen() else {
        return;
    };
    let v = e.U().to_owned();
    let yl = v.partial_piv_lu().solve(g_lu.inverse());
    let mut used = vec![false; k];
    for &i in cluster {
        let l = b.values[i];
        let Some(j) = (0..k)
            .filter(|&j| !used[j])
            .min_by(|&p, &q| (e.S()[p] - l).norm().total_cmp(&(e.S()[q] - l).norm()))
        else {
            return;
        };
        used[j] = true;
        let mu = e.S()[j];
        // the pair's own right vector (original coordinates) and the left vector
        let x = &b.full[i];
        let mut wj = vec![c64::new(0.0, 0.0); x.len()];
        for (m, wm) in w.iter().enumerate() {
            let c = yl[(j, m)];
            wj.iter_mut().zip(wm).for_each(|(a, v)| *a += c * v);
        }
        wj.iter_mut().zip(&prep.dr).for_each(|(a, d)| *a *= *d);
        let wex = dot_t(&wj, &spmv_c(&prep.e_sp, x));
        let num = componentwise_numerator(&ld.a_abs, &ld.e_abs, x, &wj, l.norm());
        let bound = (mu - l).norm() + f64::EPSILON * num / wex.norm();
        if bound.is_finite() && mu.re.is_finite() && mu.im.is_finite() {
            accuracy[i] = bound;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clusters_chain_near_values_and_skip_the_floor() {
        let v = [
            c64::new(0.0, 53.0),
            c64::new(1e-6, 53.0 + 2e-3),
            c64::new(0.0, 54.0),
            c64::new(0.0, 53.0 + 4e-3),
            c64::new(1e-9, 0.0),
        ];
        assert_eq!(clusters(&v, 1e-3), vec![vec![0, 1, 3], vec![2]]);
    }

    #[test]
    fn orthonormalize_flags_parallel_vectors() {
        let a = vec![c64::new(1.0, 0.0), c64::new(2.0, 1.0)];
        let mut x = vec![a.clone(), a.iter().map(|v| v * 3.0).collect()];
        assert!(!orthonormalize(&mut x));
        let mut x = vec![a, vec![c64::new(0.0, 1.0), c64::new(1.0, 0.0)]];
        assert!(orthonormalize(&mut x));
        assert!(dot(&x[0], &x[1]).norm() < 1e-15);
    }
}
