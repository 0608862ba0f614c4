//! Benchmark of the Krylov–Schur shift-and-invert eigensolver on synthetic
//! descriptor pencils of a chain of 6-DOF nodes.
//!
//! The second-order model is `M q'' + (D + G) q' + K q + Cᵀ μ = 0`,
//! `C q = 0`, with diagonal `M`, `K` assembled from SPD 12×12 element blocks
//! `k [S −S; −S S] + ε I` (node 0 clamped), Rayleigh damping
//! `D = α M + β K`, a small gyroscopic skew term `G` and three constraint
//! rows.  The first-order descriptor pencil is
//!
//! ```text
//!   E = diag(I, M, 0),   A = [[0, I, 0], [−K, −(D+G), −Cᵀ], [−C, 0, 0]].
//! ```
//!
//! Usage: `ks_bench [n ...]` (default `10000 100000`).  Optional environment
//! variables: `KS_TOL` (default 1e-10), `KS_NCV`, `KS_SEED`, `KS_IM`
//! (imaginary part of the shift, default 0 → σ = 1.0), `KS_SEQ` (run faer
//! sequentially).

use faer::sparse::{SparseColMat, Triplet};
use rotorfrm::eigen::krylov_schur::{
    krylov_schur, Complex64, KrylovSchurParams, ShiftInvertOperator,
};
use std::time::Instant;

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

type Sparse = SparseColMat<usize, f64>;

/// Builds the pencil for `nodes` 6-DOF nodes; returns `(A, E)`.
fn build_pencil(nodes: usize) -> (Sparse, Sparse) {
    let mut rng = Rng(12345);
    let nq = 6 * nodes;
    // SPD 6×6 section stiffness S = B Bᵀ + I / 2
    let b: Vec<f64> = (0..36).map(|_| rng.next() - 0.5).collect();
    let mut s = [[0.0f64; 6]; 6];
    for (i, row) in s.iter_mut().enumerate() {
        for (j, sij) in row.iter_mut().enumerate() {
            *sij = (0..6).map(|k| b[6 * i + k] * b[6 * j + k]).sum::<f64>();
            if i == j {
                *sij += 0.5;
            }
        }
    }
    // scale so that the softest branch has its first frequency near 0.4
    let s_min = 0.5;
    let kscale = (0.4 * 2.0 * nodes as f64 / std::f64::consts::PI).powi(2) / s_min;
    // weak absolute grounding of every node (keeps every 12x12 block SPD)
    let k_ground = 1e-3;
    let mass: Vec<f64> = (0..nq).map(|_| 0.5 + rng.next()).collect();
    let (alpha, beta) = (0.01, 1e-3 / kscale.sqrt());
    let gyro = 0.2;

    let mut k: Vec<(usize, usize, f64)> = Vec::with_capacity(nodes * 4 * 36 + 36);
    for e in 0..nodes - 1 {
        let (p, q) = (6 * e, 6 * (e + 1));
        for (i, row) in s.iter().enumerate() {
            for (j, &sij) in row.iter().enumerate() {
                let v = kscale * sij;
                k.push((p + i, p + j, v));
                k.push((q + i, q + j, v));
                k.push((p + i, q + j, -v));
                k.push((q + i, p + j, -v));
            }
            k.push((p + i, p + i, k_ground));
            k.push((q + i, q + i, k_ground));
        }
    }
    for (i, row) in s.iter().enumerate() {
        for (j, &sij) in row.iter().enumerate() {
            k.push((i, j, kscale * sij)); // clamp node 0
        }
    }
    // three constraints: equal displacement of dof d at two nodes
    let cons = [
        (nodes / 4, 3 * nodes / 4, 0usize),
        (nodes / 3, 2 * nodes / 3, 1),
        (nodes / 2, nodes - 1, 2),
    ];
    let nc = cons.len();
    let n = 2 * nq + nc;

    let mut ta: Vec<Triplet<usize, usize, f64>> = Vec::with_capacity(2 * k.len() + 4 * nq);
    let mut te: Vec<Triplet<usize, usize, f64>> = Vec::with_capacity(2 * nq);
    for (i, &mi) in mass.iter().enumerate() {
        te.push(Triplet::new(i, i, 1.0));
        te.push(Triplet::new(nq + i, nq + i, mi));
        ta.push(Triplet::new(i, nq + i, 1.0));
        ta.push(Triplet::new(nq + i, nq + i, -alpha * mi));
    }
    for &(i, j, v) in &k {
        ta.push(Triplet::new(nq + i, j, -v));
        ta.push(Triplet::new(nq + i, nq + j, -beta * v));
    }
    for node in 0..nodes {
        let (r3, r4) = (nq + 6 * node + 3, nq + 6 * node + 4);
        ta.push(Triplet::new(r3, nq + 6 * node + 4, -gyro));
        ta.push(Triplet::new(r4, nq + 6 * node + 3, gyro));
    }
    for (c, &(n1, n2, d)) in cons.iter().enumerate() {
        let (d1, d2) = (6 * n1 + d, 6 * n2 + d);
        let row = 2 * nq + c;
        ta.push(Triplet::new(nq + d1, row, -1.0));
        ta.push(Triplet::new(nq + d2, row, 1.0));
        ta.push(Triplet::new(row, d1, -1.0));
        ta.push(Triplet::new(row, d2, 1.0));
    }
    let a = SparseColMat::try_new_from_triplets(n, n, &ta).expect("A");
    let e = SparseColMat::try_new_from_triplets(n, n, &te).expect("E");
    (a, e)
}

/// Parses the environment variable `name`, or returns `default`.
fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

const HELP: &str =
    "ks_bench — Krylov–Schur shift-and-invert benchmark on synthetic descriptor pencils

USAGE: cargo run --release --example ks_bench -- [N ...]

  N        number of 6-DOF nodes of a synthetic chain (default: 10000 100000)
  --help   this text

Environment: KS_TOL (default 1e-10), KS_NCV, KS_SEED, KS_IM (imaginary part of the
shift, default 0 → σ = 1.0), KS_SEQ (run faer sequentially).";

fn main() {
    if std::env::args().skip(1).any(|a| a == "--help" || a == "-h") {
        println!("{HELP}");
        return;
    }
    let sizes: Vec<usize> = {
        let args: Vec<usize> = std::env::args()
            .skip(1)
            .filter_map(|s| s.parse().ok())
            .collect();
        if args.is_empty() {
            vec![10_000, 100_000]
        } else {
            args
        }
    };
    let nev = 10;
    if std::env::var("KS_SEQ").is_ok() {
        faer::set_global_parallelism(faer::Par::Seq);
    }
    let sigma = Complex64::new(1.0, env_or("KS_IM", 0.0));
    for target in sizes {
        let nodes = (target.saturating_sub(3) / 12).max(4);
        let t = Instant::now();
        let (a, e) = build_pencil(nodes);
        let t_build = t.elapsed().as_secs_f64();
        let n = a.nrows();
        println!(
            "n = {n} ({nodes} nodes), nnz(A) = {}, nnz(E) = {}, assembly {:.3} s",
            a.compute_nnz(),
            e.compute_nnz(),
            t_build
        );

        let t = Instant::now();
        let mut op = ShiftInvertOperator::new(a.as_ref(), e.as_ref(), sigma).expect("LU");
        let t_fact = t.elapsed().as_secs_f64();
        let x: Vec<Complex64> = (0..n)
            .map(|i| Complex64::new(((i * 7919) % 1000) as f64 / 1000.0 - 0.5, 0.0))
            .collect();
        let mut y = vec![Complex64::new(0.0, 0.0); n];
        let reps = 5;
        let xr: Vec<f64> = x.iter().map(|v| v.re).collect();
        let mut yr = vec![0.0; n];
        let t = Instant::now();
        for _ in 0..reps {
            if op.is_real() {
                op.apply_real(&xr, &mut yr);
            } else {
                op.apply(&x, &mut y);
            }
        }
        let t_solve = t.elapsed().as_secs_f64() / reps as f64;
        drop(op);

        let params = KrylovSchurParams {
            nev,
            shift: sigma,
            ncv: std::env::var("KS_NCV").ok().and_then(|v| v.parse().ok()),
            tol: env_or("KS_TOL", 1e-10),
            seed: env_or("KS_SEED", 1),
            ..Default::default()
        };
        let t = Instant::now();
        let res = krylov_schur(&a, &e, &params);
        let t_total = t.elapsed().as_secs_f64();
        println!("  factorization (A - sigma E, real LU): {t_fact:.4} s");
        println!("  one operator application (E mat-vec + LU solve): {t_solve:.5} s");
        println!("  total krylov_schur, nev = {nev}, sigma = {sigma}: {t_total:.4} s");
        println!(
            "  ratio total / (fact + 2 nev solves) = {:.2}",
            t_total / (t_fact + 2.0 * nev as f64 * t_solve)
        );
        match res {
            Ok(r) => {
                let worst = r.residuals.iter().cloned().fold(0.0, f64::max);
                println!(
                    "  restarts = {}, operator applications = {}, max residual = {worst:.2e}",
                    r.restarts, r.operator_applications
                );
                for l in &r.eigenvalues {
                    println!("    lambda = {:+.8e} {:+.8e}i", l.re, l.im);
                }
            }
            Err(err) => println!("  error: {err}"),
        }
    }
}
