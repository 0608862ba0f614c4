//! MAC between (nearly) degenerate modes, per subspace rather than per vector.
//!
//! A cluster of modes with (nearly) the same eigenvalue — an isotropic rotor's
//! backward / forward whirl pair in the rotating frame, a locked hub's N-fold blade
//! modes, any pair split by less than the solver resolves — spans an invariant
//! subspace in which the solver's basis is arbitrary: at one point the pair may come
//! as pure harmonics, at the next as standing patterns (blade 1 alone, cos / sin), and
//! the vector-by-vector MAC between the two bases is anything in [0, 1] although the
//! subspace has not moved. Tracking therefore compares a mode with the *subspace* of
//! the other point's cluster: the MAC of `a` with a cluster `B` is
//! `‖P_B a‖²_W / ‖a‖²_W` (`P_B` the W-orthogonal projector on span B,
//! `‖P_B a‖²_W = cᴴ G⁻¹ c` with `c = Bᴴ W a`, `G = Bᴴ W B`), and the link MAC of two
//! modes `a ∈ A`, `b ∈ B` is the larger of `‖P_B a‖²` and `‖P_A b‖²` (a cluster of
//! which the solver returned only some vectors still links to its full counterpart).
//! For two single modes it is the ordinary MAC.

use super::modes::ModalSet;
use faer::c64;
use faer::Mat;

/// Relative eigenvalue distance below which two modes form one cluster for tracking
/// (`|λ₁ − λ₂| ≤ CLUSTER_REL · max|λ|`, or within 4 × their accuracy bound, the
/// latter capped at [`CLUSTER_ACC_CAP`] · |λ|). Far below the splitting of
/// physically distinct modes (≥ 1e-3 relative on the rotors of `studies/`), far above
/// the round-off splitting of a degenerate pair (≤ 1e-6 relative seen from
/// Krylov–Schur on the NREL 5-MW blades).
pub const CLUSTER_REL: f64 = 1e-5;

/// Cap on the accuracy-based cluster tolerance, relative to |λ|.
pub const CLUSTER_ACC_CAP: f64 = 1e-3;

/// The cluster of each of `rows` of `set` (an id per row; equal ids: one cluster),
/// joined in chains of near-equal eigenvalues, real roots never joined.
pub fn clusters(set: &ModalSet, rows: &[usize]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..rows.len()).collect();
    let lam = |k: usize| set.modes[rows[k]].lambda;
    order.sort_by(|&a, &b| lam(a).im.total_cmp(&lam(b).im));
    let mut id = vec![0; rows.len()];
    let mut next = 0;
    for (pos, &k) in order.iter().enumerate() {
        let joins = pos > 0 && {
            let p = order[pos - 1];
            let (ma, mb) = (&set.modes[rows[p]], &set.modes[rows[k]]);
            let scale = ma.lambda.norm().max(mb.lambda.norm());
            let acc = (4.0 * ma.accuracy.max(mb.accuracy)).min(CLUSTER_ACC_CAP * scale);
            !ma.real && !mb.real && (ma.lambda - mb.lambda).norm() <= acc.max(CLUSTER_REL * scale)
        };
        if !joins {
            next += 1;
        }
        id[k] = next - 1;
    }
    id
}

/// `cᴴ G⁻¹ c` for a Hermitian positive semi-definite `g` (pseudo-inverse: eigenvalues
/// below 1e-10 × the largest are dropped).
fn projected_norm(g: &Mat<c64>, c: &[c64]) -> f64 {
    let m = c.len();
    if m == 1 {
        let d = g[(0, 0)].re;
        return if d > 0.0 { c[0].norm_sqr() / d } else { 0.0 };
    }
    let Ok(e) = g.self_adjoint_eigen(faer::Side::Lower) else {
        return 0.0;
    };
    let s = e.S();
    let u = e.U();
    let top = (0..m).map(|k| s[k].re).fold(0.0, f64::max);
    let mut sum = 0.0;
    for k in 0..m {
        let sk = s[k].re;
        if sk > 1e-10 * top && sk > 0.0 {
            let mut p = c64::new(0.0, 0.0);
            for (i, ci) in c.iter().enumerate() {
                p += u[(i, k)].conj() * ci;
            }
            sum += p.norm_sqr() / sk;
        }
    }
    sum
}

/// The MACs of `rows` of `a` against `cand` of `b`: `(raw, subspace)`, each
/// `rows.len() × cand.len()`: `raw` the vector-by-vector MAC, `subspace` the link
/// MAC of the module docs with the clusters `ca` (of `rows`) and `cb` (of `cand`).
pub fn mac_matrices(
    a: &ModalSet,
    rows: &[usize],
    ca: &[usize],
    b: &ModalSet,
    cand: &[usize],
    cb: &[usize],
) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let w = &a.weights;
    let dot = |x: &[c64], y: &[c64]| -> c64 {
        if x.len() != y.len() {
            return c64::new(0.0, 0.0);
        }
        let mut s = c64::new(0.0, 0.0);
        for ((p, q), wj) in x.iter().zip(y).zip(w.iter()) {
            s += p.conj() * q * *wj;
        }
        s
    };
    let va = |i: usize| a.modes[rows[i]].vector.as_slice();
    let vb = |j: usize| b.modes[cand[j]].vector.as_slice();
    let na: Vec<f64> = (0..rows.len()).map(|i| dot(va(i), va(i)).re).collect();
    let nb: Vec<f64> = (0..cand.len()).map(|j| dot(vb(j), vb(j)).re).collect();
    // p[i][j] = a_iᴴ W b_j
    let p: Vec<Vec<c64>> = (0..rows.len())
        .map(|i| (0..cand.len()).map(|j| dot(va(i), vb(j))).collect())
        .collect();
    let raw: Vec<Vec<f64>> = (0..rows.len())
        .map(|i| {
            (0..cand.len())
                .map(|j| {
                    if na[i] > 0.0 && nb[j] > 0.0 {
                        (p[i][j].norm_sqr() / (na[i] * nb[j])).min(1.0)
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect();
    // members of each cluster
    let members = |ids: &[usize]| -> Vec<Vec<usize>> {
        let n = ids.iter().copied().max().map_or(0, |m| m + 1);
        let mut g = vec![vec![]; n];
        for (k, &c) in ids.iter().enumerate() {
            g[c].push(k);
        }
        g
    };
    let (ga, gb) = (members(ca), members(cb));
    let grams_a: Vec<Mat<c64>> = ga
        .iter()
        .map(|g| Mat::from_fn(g.len(), g.len(), |r, s| dot(va(g[r]), va(g[s]))))
        .collect();
    let grams_b: Vec<Mat<c64>> = gb
        .iter()
        .map(|g| Mat::from_fn(g.len(), g.len(), |r, s| dot(vb(g[r]), vb(g[s]))))
        .collect();
    // ‖P_B(j) a_i‖² / ‖a_i‖², one value per (row, cluster of b)
    let a_on_b: Vec<Vec<f64>> = (0..rows.len())
        .map(|i| {
            gb.iter()
                .zip(&grams_b)
                .map(|(g, gm)| {
                    let c: Vec<c64> = g.iter().map(|&j| p[i][j].conj()).collect();
                    ratio(projected_norm(gm, &c), na[i])
                })
                .collect()
        })
        .collect();
    let b_on_a: Vec<Vec<f64>> = (0..cand.len())
        .map(|j| {
            ga.iter()
                .zip(&grams_a)
                .map(|(g, gm)| {
                    let c: Vec<c64> = g.iter().map(|&i| p[i][j]).collect();
                    ratio(projected_norm(gm, &c), nb[j])
                })
                .collect()
        })
        .collect();
    let sub: Vec<Vec<f64>> = (0..rows.len())
        .map(|i| {
            (0..cand.len())
                .map(|j| a_on_b[i][cb[j]].max(b_on_a[j][ca[i]]).max(raw[i][j]))
                .collect()
        })
        .collect();
    (raw, sub)
}

/// `x / n` clamped to [0, 1] (0 for a null vector).
fn ratio(x: f64, n: f64) -> f64 {
    if n > 0.0 {
        (x / n).clamp(0.0, 1.0)
    } else {
        0.0
    }
}
