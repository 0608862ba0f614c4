//! Tests of the Krylov–Schur solver against dense references.

use super::scalar::norm2;
use super::schur::{hessenberg_qr, hessenberg_reduce, sort_desc};
use super::*;
use faer::sparse::Triplet;
use faer::Mat;

/// A square sparse matrix of order `n` from `(row, column, value)` triplets.
pub(super) fn sparse(n: usize, trips: &[(usize, usize, f64)]) -> SparseColMat<usize, f64> {
    let t: Vec<Triplet<usize, usize, f64>> = trips
        .iter()
        .map(|&(i, j, v)| Triplet::new(i, j, v))
        .collect();
    SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
}

/// Finite eigenvalues of the dense pencil (A, E) via faer's QZ.
fn dense_eigs(a: &SparseColMat<usize, f64>, e: &SparseColMat<usize, f64>) -> Vec<C> {
    let ad: Mat<f64> = a.to_dense();
    let ed: Mat<f64> = e.to_dense();
    dense_eigs_mat(&ad, &ed)
}

/// (The complex QZ is used: faer 0.24.4's real QZ relies on wrapping
/// `usize` arithmetic in its aggressive early deflation and panics with
/// overflow checks enabled.)
fn dense_eigs_mat(ad: &Mat<f64>, ed: &Mat<f64>) -> Vec<C> {
    let n = ad.nrows();
    let ac = Mat::from_fn(n, n, |i, j| C::new(ad[(i, j)], 0.0));
    let ec = Mat::from_fn(n, n, |i, j| C::new(ed[(i, j)], 0.0));
    let ge = ac.generalized_eigen(&ec).unwrap();
    let sa = ge.S_a();
    let sb = ge.S_b();
    (0..n)
        .filter_map(|i| {
            let (al, be) = (sa[i], sb[i]);
            if be.norm() > 1e-9 * al.norm() {
                Some(al / be)
            } else {
                None
            }
        })
        .collect()
}

fn nearest(mut ev: Vec<C>, sigma: C, k: usize) -> Vec<C> {
    ev.sort_by(|p, q| (p - sigma).norm().total_cmp(&(q - sigma).norm()));
    ev.truncate(k);
    ev
}

/// Every computed eigenvalue must match a dense one, and the k-th
/// distance to σ must equal the dense k-th distance.
fn assert_agree(got: &[C], dense: &[C], sigma: C, rtol: f64) {
    let want = nearest(dense.to_vec(), sigma, got.len());
    for (k, g) in got.iter().enumerate() {
        let d = dense
            .iter()
            .map(|x| (x - g).norm())
            .fold(f64::INFINITY, f64::min);
        let s = g.norm().max(1.0);
        assert!(
            d <= rtol * s,
            "eigenvalue {g} has no dense match (distance {d:e})"
        );
        let dg = (g - sigma).norm();
        let dw = (want[k] - sigma).norm();
        assert!(
            (dg - dw).abs() <= rtol * s,
            "position {k}: |{g} - s| = {dg} but dense has {dw} ({})",
            want[k]
        );
    }
}

fn check_result(
    r: &KrylovSchurResult,
    a: &SparseColMat<usize, f64>,
    e: &SparseColMat<usize, f64>,
    sigma: C,
    tol: f64,
) {
    let na = norm1(a.as_ref());
    let ne = norm1(e.as_ref());
    let n = a.nrows();
    if std::env::var("KS_VERBOSE").is_ok() {
        eprintln!(
            "n={n} sigma={sigma} restarts={} opapps={}\n  eig={:?}\n  res={:?}",
            r.restarts, r.operator_applications, r.eigenvalues, r.residuals
        );
    }
    for ((l, x), res) in r.eigenvalues.iter().zip(&r.vectors).zip(&r.residuals) {
        assert_eq!(x.len(), n);
        assert!((norm2(x) - 1.0).abs() < 1e-12);
        let mut ax = vec![ZERO; n];
        let mut ex = vec![ZERO; n];
        spmv(a.as_ref(), x, &mut ax);
        spmv(e.as_ref(), x, &mut ex);
        let rr: f64 = ax
            .iter()
            .zip(&ex)
            .map(|(p, q)| (p - l * q).norm_sqr())
            .sum::<f64>()
            .sqrt()
            / (na + l.norm() * ne);
        assert!(
            (rr - res).abs() <= 1e-3 * rr.max(1e-300) + 1e-16,
            "{rr} vs {res}"
        );
        assert!(*res <= tol, "residual {res} > {tol}");
    }
    for w in r.eigenvalues.windows(2) {
        assert!((w[0] - sigma).norm() <= (w[1] - sigma).norm(), "not sorted");
    }
}

/// Second-order mass–spring chain data: (M, K, D) diagonal/tridiagonal.
struct Chain {
    mass: Vec<f64>,
    k: Vec<(usize, usize, f64)>,
    d: Vec<(usize, usize, f64)>,
}

/// Chain of `nq` masses; springs between neighbours, optionally to the
/// ground at both ends; damping `alpha M + beta K`.
fn chain(nq: usize, grounded: bool, alpha: f64, beta: f64, seed: u64) -> Chain {
    let mut rng = SplitMix64(seed);
    let mass: Vec<f64> = (0..nq).map(|_| 1.5 + 0.5 * rng.next_signed()).collect();
    let mut kd = vec![0.0; nq];
    let mut k = Vec::new();
    for i in 0..nq - 1 {
        let s = 75.0 + 25.0 * rng.next_signed();
        kd[i] += s;
        kd[i + 1] += s;
        k.push((i, i + 1, -s));
        k.push((i + 1, i, -s));
    }
    if grounded {
        kd[0] += 60.0;
        kd[nq - 1] += 40.0;
    }
    for (i, &v) in kd.iter().enumerate() {
        k.push((i, i, v));
    }
    let mut d: Vec<(usize, usize, f64)> = k.iter().map(|&(i, j, v)| (i, j, beta * v)).collect();
    for (i, &mi) in mass.iter().enumerate() {
        d.push((i, i, alpha * mi));
    }
    Chain { mass, k, d }
}

/// First-order pencil of the chain (no constraint): `x = [q, v]`,
/// `E = diag(I, M)`, `A = [[0, I], [-K, -D]]`, placed at `offset`.
fn chain_first_order(
    c: &Chain,
    offset: usize,
    ta: &mut Vec<(usize, usize, f64)>,
    te: &mut Vec<(usize, usize, f64)>,
) {
    let nq = c.mass.len();
    for i in 0..nq {
        te.push((offset + i, offset + i, 1.0));
        te.push((offset + nq + i, offset + nq + i, c.mass[i]));
        ta.push((offset + i, offset + nq + i, 1.0));
    }
    for &(i, j, v) in &c.k {
        ta.push((offset + nq + i, offset + j, -v));
    }
    for &(i, j, v) in &c.d {
        ta.push((offset + nq + i, offset + nq + j, -v));
    }
}

#[test]
fn diagonal_pencil() {
    let n = 60;
    let mut ta = Vec::new();
    let mut te = Vec::new();
    let mut exact = Vec::new();
    for i in 0..n {
        let lam = 0.5 * i as f64 - 3.0 + 0.01 * (i % 3) as f64;
        let ei = 1.0 + (i % 4) as f64;
        ta.push((i, i, lam * ei));
        te.push((i, i, ei));
        exact.push(C::new(lam, 0.0));
    }
    let a = sparse(n, &ta);
    let e = sparse(n, &te);
    let sigma = C::new(3.3, 0.0);
    let params = KrylovSchurParams {
        nev: 5,
        shift: sigma,
        ..Default::default()
    };
    let r = krylov_schur(&a, &e, &params).unwrap();
    check_result(&r, &a, &e, params.shift, params.tol);
    let want = nearest(exact, sigma, 5);
    for (g, w) in r.eigenvalues.iter().zip(&want) {
        assert!((g - w).norm() < 1e-9, "{g} vs {w}");
    }
}

/// Random sparse non-symmetric pencil with a near-identity `E`.
fn random_pencil(n: usize, seed: u64) -> (SparseColMat<usize, f64>, SparseColMat<usize, f64>) {
    let mut rng = SplitMix64(seed);
    let mut ta = Vec::new();
    let mut te = Vec::new();
    for i in 0..n {
        ta.push((i, i, 5.0 * rng.next_signed()));
        te.push((i, i, 1.0 + 0.3 * rng.next_signed()));
        for _ in 0..3 {
            let j = (rng.next_u64() % n as u64) as usize;
            ta.push((i, j, 0.6 * rng.next_signed()));
        }
        let j = (rng.next_u64() % n as u64) as usize;
        te.push((i, j, 0.1 * rng.next_signed()));
    }
    (sparse(n, &ta), sparse(n, &te))
}

#[test]
fn random_nonsymmetric_vs_dense() {
    let (a, e) = random_pencil(300, 7);
    let dense = dense_eigs(&a, &e);
    let sigma = C::new(0.3, 0.0);
    let params = KrylovSchurParams {
        nev: 8,
        shift: sigma,
        ..Default::default()
    };
    let r = krylov_schur(&a, &e, &params).unwrap();
    check_result(&r, &a, &e, params.shift, params.tol);
    assert_eq!(r.eigenvalues.len(), 8);
    assert_agree(&r.eigenvalues, &dense, sigma, 1e-8);
}

#[test]
fn complex_shift() {
    let (a, e) = random_pencil(300, 11);
    let dense = dense_eigs(&a, &e);
    let sigma = C::new(1.0, 0.7);
    let params = KrylovSchurParams {
        nev: 6,
        shift: sigma,
        ..Default::default()
    };
    let r = krylov_schur(&a, &e, &params).unwrap();
    check_result(&r, &a, &e, params.shift, params.tol);
    assert_agree(&r.eigenvalues, &dense, sigma, 1e-8);
}

#[test]
fn descriptor_with_constraint() {
    // E = diag(I, M, 0), A = [[0, I, 0], [-K, -D, -Cᵀ], [-C, 0, 0]],
    // constraint q_4 − q_17 = 0
    let nq = 30;
    let c = chain(nq, true, 0.02, 0.001, 3);
    let (ia, ib) = (4, 17);
    let n = 2 * nq + 1;
    let mut ta = Vec::new();
    let mut te = Vec::new();
    chain_first_order(&c, 0, &mut ta, &mut te);
    let mu = 2 * nq;
    ta.push((nq + ia, mu, -1.0));
    ta.push((nq + ib, mu, 1.0));
    ta.push((mu, ia, -1.0));
    ta.push((mu, ib, 1.0));
    let a = sparse(n, &ta);
    let e = sparse(n, &te);

    // reduced dense solution: q = Z p, Z = [e_i (i ≠ a, b), e_a + e_b]
    let mut zcols: Vec<Vec<f64>> = Vec::new();
    for i in 0..nq {
        if i != ia && i != ib {
            let mut col = vec![0.0; nq];
            col[i] = 1.0;
            zcols.push(col);
        }
    }
    let mut col = vec![0.0; nq];
    col[ia] = 1.0;
    col[ib] = 1.0;
    zcols.push(col);
    let nr = zcols.len();
    let z = Mat::from_fn(nq, nr, |i, j| zcols[j][i]);
    let dense_of = |tr: &[(usize, usize, f64)]| {
        let mut m = Mat::<f64>::zeros(nq, nq);
        for &(i, j, v) in tr {
            m[(i, j)] += v;
        }
        m
    };
    let km = dense_of(&c.k);
    let dm = dense_of(&c.d);
    let mm = Mat::from_fn(nq, nq, |i, j| if i == j { c.mass[i] } else { 0.0 });
    let kr = z.transpose() * &km * &z;
    let dr = z.transpose() * &dm * &z;
    let mr = z.transpose() * &mm * &z;
    let delta = |i: usize, j: usize| if i == j { 1.0 } else { 0.0 };
    let ar = Mat::from_fn(2 * nr, 2 * nr, |i, j| match (i < nr, j < nr) {
        (true, true) => 0.0,
        (true, false) => delta(i, j - nr),
        (false, true) => -kr[(i - nr, j)],
        (false, false) => -dr[(i - nr, j - nr)],
    });
    let er = Mat::from_fn(2 * nr, 2 * nr, |i, j| match (i < nr, j < nr) {
        (true, true) => delta(i, j),
        (false, false) => mr[(i - nr, j - nr)],
        _ => 0.0,
    });
    let dense = dense_eigs_mat(&ar, &er);
    assert_eq!(dense.len(), 2 * nr);
    let lmax = dense.iter().map(|l| l.norm()).fold(0.0, f64::max);

    for (sigma, nev) in [(C::new(0.5, 0.0), 10), (C::new(0.0, 8.0), 6)] {
        let params = KrylovSchurParams {
            nev,
            shift: sigma,
            ..Default::default()
        };
        let r = krylov_schur(&a, &e, &params).unwrap();
        check_result(&r, &a, &e, params.shift, params.tol);
        for l in &r.eigenvalues {
            assert!(l.norm() <= 1.01 * lmax, "spurious eigenvalue {l}");
        }
        assert_agree(&r.eigenvalues, &dense, sigma, 1e-8);
    }
}

#[test]
fn repeated_eigenvalue_two_identical_blocks() {
    let nq = 25;
    let c = chain(nq, true, 0.05, 0.002, 5);
    let mut ta = Vec::new();
    let mut te = Vec::new();
    chain_first_order(&c, 0, &mut ta, &mut te);
    let mut tb = Vec::new();
    let mut tbe = Vec::new();
    chain_first_order(&c, 0, &mut tb, &mut tbe);
    let block_a = sparse(2 * nq, &tb);
    let block_e = sparse(2 * nq, &tbe);
    chain_first_order(&c, 2 * nq, &mut ta, &mut te);
    let a = sparse(4 * nq, &ta);
    let e = sparse(4 * nq, &te);
    let sigma = C::new(0.1, 9.0);
    let single = nearest(dense_eigs(&block_a, &block_e), sigma, 3);
    let params = KrylovSchurParams {
        nev: 6,
        shift: sigma,
        ..Default::default()
    };
    let r = krylov_schur(&a, &e, &params).unwrap();
    check_result(&r, &a, &e, params.shift, params.tol);
    for (k, w) in single.iter().enumerate() {
        let copies = r
            .eigenvalues
            .iter()
            .filter(|l| (*l - w).norm() <= 1e-8 * w.norm())
            .count();
        assert_eq!(
            copies, 2,
            "eigenvalue {w} (#{k}) found {copies} times: {:?}",
            r.eigenvalues
        );
        // the two eigenvectors must be independent
        let idx: Vec<usize> = (0..6)
            .filter(|&i| (r.eigenvalues[i] - w).norm() <= 1e-8 * w.norm())
            .collect();
        let ip: C = r.vectors[idx[0]]
            .iter()
            .zip(&r.vectors[idx[1]])
            .map(|(p, q)| p.conj() * q)
            .sum();
        assert!(
            ip.norm() < 0.999,
            "copies of {w} have parallel eigenvectors"
        );
    }
}

#[test]
fn repeated_eigenvalue_real_shift() {
    // real σ: every eigenvalue λ appears as λ, λ, λ̄, λ̄ at the same
    // distance from σ; the real-arithmetic path must keep all copies
    let nq = 25;
    let c = chain(nq, true, 0.05, 0.002, 5);
    let mut ta = Vec::new();
    let mut te = Vec::new();
    chain_first_order(&c, 0, &mut ta, &mut te);
    chain_first_order(&c, 2 * nq, &mut ta, &mut te);
    let a = sparse(4 * nq, &ta);
    let e = sparse(4 * nq, &te);
    // (faer's dense QZ is very slow on the exactly doubled pencil: use
    // the spectrum of one block, twice)
    let mut tb = Vec::new();
    let mut tbe = Vec::new();
    chain_first_order(&c, 0, &mut tb, &mut tbe);
    let single = dense_eigs(&sparse(2 * nq, &tb), &sparse(2 * nq, &tbe));
    let dense: Vec<C> = single.iter().chain(&single).cloned().collect();
    for (sigma, nev) in [(C::new(0.3, 0.0), 8), (C::new(-0.2, 0.0), 4)] {
        let params = KrylovSchurParams {
            nev,
            shift: sigma,
            ..Default::default()
        };
        let r = krylov_schur(&a, &e, &params).unwrap();
        check_result(&r, &a, &e, sigma, params.tol);
        assert_agree(&r.eigenvalues, &dense, sigma, 1e-8);
        for l in &r.eigenvalues {
            let copies = r
                .eigenvalues
                .iter()
                .filter(|x| (*x - l).norm() <= 1e-8 * l.norm())
                .count();
            assert_eq!(copies, 2, "{l} appears {copies} times: {:?}", r.eigenvalues);
        }
    }
}

#[test]
fn odd_nev_splits_conjugate_pair() {
    // real σ with nev odd: the nev-th value has its conjugate partner
    // just outside the wanted set
    let nq = 30;
    let c = chain(nq, true, 0.02, 0.001, 3);
    let mut ta = Vec::new();
    let mut te = Vec::new();
    chain_first_order(&c, 0, &mut ta, &mut te);
    let a = sparse(2 * nq, &ta);
    let e = sparse(2 * nq, &te);
    let dense = dense_eigs(&a, &e);
    let sigma = C::new(0.4, 0.0);
    let params = KrylovSchurParams {
        nev: 5,
        shift: sigma,
        ncv: Some(12),
        ..Default::default()
    };
    let r = krylov_schur(&a, &e, &params).unwrap();
    check_result(&r, &a, &e, sigma, params.tol);
    assert_eq!(r.eigenvalues.len(), 5);
    assert_agree(&r.eigenvalues, &dense, sigma, 1e-8);
}

#[test]
fn not_converged_is_reported() {
    let (a, e) = random_pencil(300, 11);
    let params = KrylovSchurParams {
        nev: 6,
        shift: C::new(1.0, 0.7),
        max_restarts: 1,
        ..Default::default()
    };
    match krylov_schur(&a, &e, &params) {
        Err(KrylovSchurError::NotConverged {
            converged,
            wanted,
            max_residual,
        }) => {
            assert_eq!(wanted, 6);
            assert!(converged < 6);
            assert!(max_residual > params.tol && max_residual.is_finite());
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
}

#[test]
fn jordan_block_at_zero() {
    // free–free chain with stiffness-proportional damping: rigid-body
    // mode gives a 2×2 Jordan block at λ = 0
    let nq = 12;
    let c = chain(nq, false, 0.0, 0.01, 9);
    let mut ta = Vec::new();
    let mut te = Vec::new();
    chain_first_order(&c, 0, &mut ta, &mut te);
    let a = sparse(2 * nq, &ta);
    let e = sparse(2 * nq, &te);
    let sigma = C::new(0.2, 0.0);
    let params = KrylovSchurParams {
        nev: 4,
        shift: sigma,
        ncv: Some(12),
        ..Default::default()
    };
    let r = krylov_schur(&a, &e, &params).unwrap();
    check_result(&r, &a, &e, params.shift, params.tol);
    let zeros = r.eigenvalues.iter().filter(|l| l.norm() <= 1e-6).count();
    assert_eq!(zeros, 2, "{:?}", r.eigenvalues);
    let dense = dense_eigs(&a, &e);
    let elastic: Vec<C> = dense.iter().cloned().filter(|l| l.norm() > 1e-4).collect();
    let others: Vec<C> = r
        .eigenvalues
        .iter()
        .cloned()
        .filter(|l| l.norm() > 1e-6)
        .collect();
    assert_agree(&others, &elastic, sigma, 1e-8);
}

/// 250 random and descriptor pencils, real and complex shifts, random
/// `nev`, against faer's dense QZ (`cargo test --release -- --ignored`).
#[test]
#[ignore]
fn stress_against_dense() {
    let mut fails = 0;
    let mut total = 0;
    let mut maxops = 0;
    for seed in 0..40u64 {
        let (a, e) = random_pencil(120, 100 + seed);
        let dense = dense_eigs(&a, &e);
        let mut rng = SplitMix64(seed);
        for trial in 0..4 {
            let sigma = if trial % 2 == 0 {
                C::new(3.0 * rng.next_signed(), 0.0)
            } else {
                C::new(3.0 * rng.next_signed(), 2.0 * rng.next_signed())
            };
            let nev = 1 + (rng.next_u64() % 9) as usize;
            let params = KrylovSchurParams {
                nev,
                shift: sigma,
                seed,
                ..Default::default()
            };
            total += 1;
            match krylov_schur(&a, &e, &params) {
                Ok(r) => {
                    maxops = maxops.max(r.operator_applications);
                    let want = nearest(dense.clone(), sigma, nev);
                    let ok = r.eigenvalues.iter().enumerate().all(|(k, g)| {
                        let d = dense
                            .iter()
                            .map(|x| (x - g).norm())
                            .fold(f64::INFINITY, f64::min);
                        d <= 1e-7 * g.norm().max(1.0)
                            && ((g - sigma).norm() - (want[k] - sigma).norm()).abs()
                                <= 1e-7 * g.norm().max(1.0)
                    });
                    if !ok {
                        fails += 1;
                        eprintln!(
                            "MISMATCH seed {seed} sigma {sigma} nev {nev}: {:?} vs {:?}",
                            r.eigenvalues, want
                        );
                    }
                }
                Err(err) => {
                    fails += 1;
                    eprintln!("ERR seed {seed} sigma {sigma} nev {nev}: {err}");
                }
            }
        }
    }
    // descriptor pencils
    for seed in 0..30u64 {
        let nq = 20 + (seed as usize % 7);
        let c = chain(nq, seed % 3 != 0, 0.02, 0.001, seed);
        let mut ta = Vec::new();
        let mut te = Vec::new();
        chain_first_order(&c, 0, &mut ta, &mut te);
        let mu = 2 * nq;
        let (ia, ib) = (1 + seed as usize % 5, nq - 2);
        ta.push((nq + ia, mu, -1.0));
        ta.push((nq + ib, mu, 1.0));
        ta.push((mu, ia, -1.0));
        ta.push((mu, ib, 1.0));
        let a = sparse(2 * nq + 1, &ta);
        let e = sparse(2 * nq + 1, &te);
        let dense = dense_eigs(&a, &e);
        let mut rng = SplitMix64(seed + 1000);
        for trial in 0..3 {
            let sigma = if trial == 0 {
                C::new(0.1 + rng.next_signed().abs(), 0.0)
            } else {
                C::new(0.2 * rng.next_signed(), 10.0 * rng.next_signed())
            };
            let nev = 1 + (rng.next_u64() % 10) as usize;
            let params = KrylovSchurParams {
                nev,
                shift: sigma,
                seed,
                ..Default::default()
            };
            total += 1;
            match krylov_schur(&a, &e, &params) {
                Ok(r) => {
                    maxops = maxops.max(r.operator_applications);
                    let want = nearest(dense.clone(), sigma, nev);
                    let ok = r.eigenvalues.iter().enumerate().all(|(k, g)| {
                        let d = dense
                            .iter()
                            .map(|x| (x - g).norm())
                            .fold(f64::INFINITY, f64::min);
                        d <= 1e-7 * g.norm().max(1.0)
                            && ((g - sigma).norm() - (want[k] - sigma).norm()).abs()
                                <= 1e-7 * g.norm().max(1.0)
                    });
                    if !ok {
                        fails += 1;
                        eprintln!(
                            "DMISMATCH seed {seed} sigma {sigma} nev {nev}: {:?} vs {:?}",
                            r.eigenvalues, want
                        );
                    }
                }
                Err(err) => {
                    fails += 1;
                    eprintln!("DERR seed {seed} sigma {sigma} nev {nev}: {err}");
                }
            }
        }
    }
    eprintln!("stress: {fails} failures of {total}, max opapps {maxops}");
    assert_eq!(fails, 0);
}

#[test]
fn singular_shift_is_reported() {
    let n = 10;
    let ta: Vec<_> = (0..n).map(|i| (i, i, i as f64)).collect();
    let te: Vec<_> = (0..n).map(|i| (i, i, 1.0)).collect();
    let a = sparse(n, &ta);
    let e = sparse(n, &te);
    let params = KrylovSchurParams {
        nev: 2,
        shift: C::new(3.0, 0.0),
        ..Default::default()
    };
    let err = krylov_schur(&a, &e, &params).unwrap_err();
    assert!(
        matches!(err, KrylovSchurError::SingularShift { .. }),
        "{err}"
    );
}

#[test]
fn invalid_input() {
    let a = sparse(4, &[(0, 0, 1.0)]);
    let e = sparse(4, &[(0, 0, 1.0)]);
    let bad = KrylovSchurParams {
        nev: 4,
        ..Default::default()
    };
    assert!(matches!(
        krylov_schur(&a, &e, &bad),
        Err(KrylovSchurError::InvalidInput { .. })
    ));
    let e3 = sparse(3, &[(0, 0, 1.0)]);
    let ok = KrylovSchurParams {
        nev: 1,
        ..Default::default()
    };
    assert!(matches!(
        krylov_schur(&a, &e3, &ok),
        Err(KrylovSchurError::InvalidInput { .. })
    ));
}

#[test]
fn small_schur_is_accurate() {
    let mut rng = SplitMix64(42);
    for n in [1usize, 2, 3, 7, 25, 60] {
        let s = Mat::from_fn(n, n, |_, _| C::new(rng.next_signed(), rng.next_signed()));
        let mut t = s.clone();
        let mut q = Mat::<C>::identity(n, n);
        hessenberg_reduce(&mut t, &mut q);
        assert!(hessenberg_qr(&mut t, &mut q));
        let back = &q * &t * q.adjoint();
        let err = (&back - &s).norm_max();
        assert!(err < 1e-13 * n as f64, "n={n}: {err}");
        let orth = (q.adjoint() * &q - Mat::<C>::identity(n, n)).norm_max();
        assert!(orth < 1e-13 * n as f64);
        // reorder by |θ| descending and check again
        let mut bt = vec![ZERO; n];
        sort_desc(&mut t, &mut q, &mut bt, 0, n);
        for i in 1..n {
            assert!(t[(i - 1, i - 1)].norm() >= t[(i, i)].norm());
        }
        let back = &q * &t * q.adjoint();
        assert!((&back - &s).norm_max() < 1e-12 * n as f64);
    }
}

/// A pencil on which the normwise pencil residual cannot discriminate: one huge
/// decoupled stiffness (1e12) makes ‖A‖₁ so large that every unconverged Ritz pair
/// of the O(1) part has `‖(A − λE)x‖ / ((‖A‖₁ + |λ|‖E‖₁)‖x‖) < tol`. The operator
/// residual test must still hold the solver to the true eigenvalues 1, 2, 3, 4.
#[test]
fn huge_norm_does_not_accept_unconverged_ritz_pairs() {
    let n = 200;
    let mut ta: Vec<(usize, usize, f64)> = (1..n).map(|i| (i, i, i as f64)).collect();
    ta.push((0, 0, 1e12));
    // a weak non-normal coupling, so that the spectrum is not just the diagonal
    for i in 1..n - 1 {
        ta.push((i, i + 1, 0.3));
    }
    let te: Vec<(usize, usize, f64)> = (0..n).map(|i| (i, i, 1.0)).collect();
    let (a, e) = (sparse(n, &ta), sparse(n, &te));
    let params = KrylovSchurParams {
        nev: 4,
        shift: C::new(0.0, 0.0),
        ncv: Some(10),
        tol: 1e-10,
        ..Default::default()
    };
    let r = krylov_schur(&a, &e, &params).unwrap();
    let mut got: Vec<f64> = r.eigenvalues.iter().map(|l| l.re).collect();
    got.sort_by(f64::total_cmp);
    for (g, want) in got.iter().zip([1.0, 2.0, 3.0, 4.0]) {
        assert!((g - want).abs() <= 1e-8 * want, "got {got:?}");
    }
    assert!(
        r.eigenvalues.iter().all(|l| l.im.abs() <= 1e-8),
        "{:?}",
        r.eigenvalues
    );
}
