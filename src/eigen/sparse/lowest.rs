//! The lowest modes of the descriptor pencil (Eq. 12) on the sparse path: the `count`
//! modes of smallest |λ| and/or every mode below a frequency, by Krylov–Schur
//! shift-and-invert on each independent block, with a completeness certificate.
//!
//! # What is computed
//!
//! A *mode* is a row of the mode table: a complex-conjugate pair counts once, a real
//! root counts once. [`LowestRequest`] asks for the first `count` modes (by |λ|)
//! and/or every mode with `|λ| ≤ 2π·max_frequency_hz` [rad/s]; neither: the first
//! [`DEFAULT_LOWEST_COUNT`].
//!
//! # How
//!
//! The pencil is split into its independent blocks ([`SecondOrder::components`]; with
//! MBC coordinates these are the blade harmonics, so the `N − 1` identical copies of
//! a blade mode of an N-blade rotor land in different blocks and are found with full
//! multiplicity). Each block:
//!
//! * of order ≤ [`DENSE_BLOCK_ORDER`] is solved densely
//!   ([`crate::eigen::dense::deflated_with`]: every finite eigenvalue, refined and
//!   backward-error checked);
//! * else by [`krylov_schur`] on `OP = (A − σE)⁻¹E` with a small real shift σ (the
//!   free-rotation solver's, [`FreeRotationParams::shift`]) for the `nev` values
//!   nearest σ. Certificate: with `ρ = max |λ_k − σ|` over the computed values, every
//!   eigenvalue not computed has `|λ| ≥ ρ − |σ|` (the *certified radius* of the
//!   block). Values outside the radius are dropped; if the radius does not hold the
//!   wanted modes, `nev` is doubled (up to [`LowestParams::max_nev`], then an
//!   [`SparseEigenError::Uncertified`] error). Within a block, copies of a repeated
//!   eigenvalue are recovered by [`krylov_schur`]'s locking restart (a fresh start
//!   vector orthogonal to the converged invariant subspace, one more cycle; it stops
//!   only when nothing new appears nearer σ).
//!
//! The Ritz values are then refined cluster by cluster ([`cluster`]): block inverse
//! iteration at a shift on each cluster (one complex sparse LU per cluster) and the
//! Rayleigh quotient of that operator. Without it, copies of a repeated value split
//! by ~1e-6 [1/s] (one copy fell outside 1e-8·|λ| of the others: a missing Campbell
//! line) and values far from σ carried errors growing as |λ − σ|².
//!
//! A `count` request is shared out: each block is first asked for its share of the
//! rows, `⌈count · order_b / Σ order⌉` (pencil orders); while the blocks' values
//! inside the smallest certified radius hold fewer than `count` rows, the block
//! that limits that radius (the first one, for a stable choice) is solved again for
//! twice its share (at most `count`, where it alone holds them). On the 4-blade,
//! 40-element rotor (1014 DOFs, 6 blocks, 34 rows) this computes 132 values instead
//! of 6 × 76 = 456 and cuts the CPU time of the lowest-modes solve about 3×; the
//! values shared with the larger solve agree to ≤ 1.2e-11 relative (within their
//! attainable accuracy, ~2e-10 relative).
//!
//! The merged spectrum keeps the values inside the smallest certified radius over
//! the blocks: every finite eigenvalue with |λ| below it is in the list, with its
//! multiplicity. Every pair carries its backward error on the block's original
//! (unbalanced) pencil; a pair above [`REFINE_ABOVE`] is refined by
//! inverse iteration with the sparse LU ([`refine`]); the caller checks the result
//! against [`BACKWARD_ERROR_TOL`] and fails loudly above it.
//!
//! # Accuracy
//!
//! Each value carries `|δλ| ≤ |μ − λ| + ε κ_c` ([`LowestModes::accuracy`], from
//! [`cluster`]: left vectors with the cluster's LU, the two-sided Rayleigh quotient
//! μ and the componentwise condition number κ_c). The normwise bound
//! `max(η, ε)(‖A‖ + |λ|‖E‖)/‖E‖` from the backward error η is not one on these
//! pencils: ‖A‖ is the axial stiffness (2.2e16 on the NREL 5-MW blocks), where a
//! dense pair with η = 6e-22 was 1.4e-5·|λ| off while that bound said 2.3e-8·|λ|
//! (issue 13). Blocks solved densely have their values below the radius refined
//! and certified the same way (`polish`).

pub(super) mod cluster;

use super::prepare::{prepare, Prepared};
use super::refine::{back_map, BackMapped};
use super::{
    certified_radius, jordan_bound, FreeRotationParams, SparseEigenError, JORDAN_FACTOR, MIN_NCV,
    SHIFT_GROWTH,
};
use crate::eigen::by_magnitude;
use crate::eigen::dense::{deflated_with, EigenError, Spectrum};
use crate::eigen::inverse_iteration::{refine, BACKWARD_ERROR_TOL};
use crate::eigen::krylov_schur::{
    krylov_schur, KrylovSchurError, KrylovSchurParams, KrylovSchurResult,
};
use crate::system::SecondOrder;
use faer::c64;

/// Modes computed when a [`LowestRequest`] sets neither field.
pub const DEFAULT_LOWEST_COUNT: usize = 20;

/// Blocks of at most this pencil order (`2n + m`) are solved densely: the dense
/// path is then cheaper than a Krylov–Schur solve for tens of values.
pub const DENSE_BLOCK_ORDER: usize = 240;

/// A block on which Krylov–Schur does not converge is solved densely up to this
/// pencil order (a dense solve of order 2000 costs ~1 s).
pub const DENSE_FALLBACK_ORDER: usize = 4000;

/// Pairs with a backward error above this are refined by inverse iteration (the
/// acceptance threshold is [`BACKWARD_ERROR_TOL`]).
pub const REFINE_ABOVE: f64 = 0.5 * BACKWARD_ERROR_TOL;

/// Which modes are wanted: the first `count` (conjugate pairs once) and/or every
/// mode with |λ| ≤ 2π·`max_frequency_hz`; with both, the solve stops as soon as
/// either set is complete (the mode table shows the modes satisfying both).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LowestRequest {
    pub count: Option<usize>,
    /// [Hz]
    pub max_frequency_hz: Option<f64>,
}

impl LowestRequest {
    /// The wanted rows by count (the default when neither field is set).
    fn rows(&self) -> Option<usize> {
        match (self.count, self.max_frequency_hz) {
            (None, None) => Some(DEFAULT_LOWEST_COUNT),
            (c, _) => c,
        }
    }

    /// Whether `rows` modes inside the certified `radius` [1/s] satisfy the request.
    fn satisfied(&self, rows: usize, radius: f64) -> bool {
        self.rows().is_some_and(|c| rows >= c)
            || self
                .max_frequency_hz
                .is_some_and(|f| radius > 2.0 * std::f64::consts::PI * f)
    }

    /// A first guess of the number of eigenvalues to compute.
    fn initial_nev(&self) -> usize {
        2 * self.rows().unwrap_or(12) + 8
    }
}

/// Parameters of [`lowest_modes`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LowestParams {
    /// Shift, seed and balancing of each Krylov–Schur solve (`extra`, `ncv`,
    /// `condition`, `tol`, `max_restarts` are not used).
    pub krylov: FreeRotationParams,
    /// Krylov–Schur tolerance on the relative residual. Default 4e-9 (pairs are
    /// accepted at [`BACKWARD_ERROR_TOL`] = 1e-8 on the original pencil, refined
    /// above [`REFINE_ABOVE`]; the near-defective free rotation pair stalls near
    /// 1e-9 on the 4-blade, 40-element rotor).
    pub tol: f64,
    /// Restarts per Krylov–Schur solve. Default 30 (converged solves take 1–3;
    /// a stalled block is then solved densely).
    pub max_restarts: usize,
    /// Largest number of eigenvalues per block and solve. Default 400.
    pub max_nev: usize,
    /// Solves per block (shift enlargements, subspace and `nev` growth). Default 10.
    pub attempts: usize,
    /// Couplings below this fraction of a matrix's largest entry separate blocks.
    /// Default 1e-13.
    pub coupling_tol: f64,
}

impl Default for LowestParams {
    fn default() -> Self {
        Self {
            krylov: FreeRotationParams::default(),
            tol: 4e-9,
            max_restarts: 30,
            max_nev: 400,
            attempts: 10,
            coupling_tol: 1e-13,
        }
    }
}

/// Errors of [`lowest_modes`].
#[derive(Debug, thiserror::Error)]
pub enum LowestError {
    #[error("{0}")]
    Sparse(#[from] SparseEigenError),
    #[error("{0}")]
    Dense(#[from] EigenError),
}

/// The lowest modes of `p`, see the module docs.
#[derive(Clone, Debug)]
pub struct LowestModes {
    /// The eigenpairs (structural vectors in the coordinates of `p`, unit 2-norm),
    /// sorted by |λ|, with the counts and norms of the full pencil.
    pub spectrum: Spectrum,
    /// Every finite eigenvalue with |λ| below this [1/s] is in `spectrum`
    /// (infinite when every finite eigenvalue is).
    pub certified_radius: f64,
    /// Independent blocks solved, and of them by Krylov–Schur.
    pub blocks: usize,
    pub krylov_blocks: usize,
    /// Pairs refined by inverse iteration.
    pub refined: usize,
    /// Pairs replaced by the cluster Rayleigh–Ritz step ([`cluster`]).
    pub projected: usize,
    /// Accuracy |δλ| [1/s] of each value of `spectrum`: on Krylov–Schur blocks the
    /// two-sided estimate of [`cluster`] (`|μ − λ| + ε κ_c`: residual *and*
    /// condition number), infinite where it could not be made; on dense blocks and
    /// below the Jordan floor the normwise `max(η, ε)(‖A‖ + |λ|‖E‖)/‖E‖` (at least
    /// the Jordan floor for the latter); 0 for the exact cyclic zeros.
    pub accuracy: Vec<f64>,
}

/// An eigenpair: value [1/s], structural vector, backward error.
type Pair = (c64, Vec<c64>, f64);

/// One block's result.
struct Block {
    pairs: Vec<(c64, Vec<c64>, f64)>,
    /// |δλ| [1/s] per pair (see [`LowestModes::accuracy`]).
    accuracy: Vec<f64>,
    radius: f64,
    finite: usize,
    infinite: usize,
    rank: usize,
    norm_a: f64,
    norm_e: f64,
    krylov: bool,
    refined: usize,
    projected: usize,
}

/// The modes of `p` that `req` asks for, block by block, with `cyclic` its
/// coordinates of known zero eigenvalue (see
/// [`super::free_rotation_krylov_with`]; each gives an exact zero).
///
/// # Errors
/// [`LowestError::Sparse`] for a failed or uncertified Krylov–Schur solve,
/// [`LowestError::Dense`] from a dense block; invalid `cyclic` coordinates.
pub fn lowest_modes(
    p: &SecondOrder,
    req: &LowestRequest,
    params: &LowestParams,
    cyclic: &[usize],
) -> Result<LowestModes, LowestError> {
    let n = p.n();
    let parts = p.blocks(params.coupling_tol, cyclic);
    let solve_part = |part: &crate::system::Block, count: Option<usize>| {
        let mut local = part.local.clone();
        local.sort_unstable();
        let block_req = LowestRequest { count, ..*req };
        let mut b = solve_block(&part.system, &block_req, params, &local)?;
        for pair in b.pairs.iter_mut() {
            pair.1 = part.scatter(&pair.1, n);
        }
        Ok::<Block, LowestError>(b)
    };
    // each block first asked for its share of the rows (by pencil order), the one
    // that limits the certified radius then grown until the merged set holds them
    let orders: Vec<usize> = parts
        .iter()
        .map(|q| 2 * q.system.n() + q.system.m())
        .collect();
    let total: usize = orders.iter().sum::<usize>().max(1);
    let mut want: Vec<Option<usize>> = orders
        .iter()
        .map(|&o| req.rows().map(|c| (c * o).div_ceil(total).max(1)))
        .collect();
    let mut blocks = parts
        .iter()
        .zip(&want)
        .map(|(q, &c)| solve_part(q, c))
        .collect::<Result<Vec<_>, _>>()?;
    let radius = loop {
        let radius = blocks
            .iter()
            .map(|b| b.radius)
            .fold(f64::INFINITY, f64::min);
        let Some(count) = req.rows() else {
            break radius;
        };
        let inside: usize = blocks.iter().map(|b| rows_below(&b.pairs, radius)).sum();
        let by_frequency = req
            .max_frequency_hz
            .is_some_and(|f| radius > 2.0 * std::f64::consts::PI * f);
        if inside >= count || by_frequency || !radius.is_finite() {
            break radius;
        }
        // the first block with the smallest radius (a stable choice); a block asked
        // for all `count` rows holds them inside its own radius, so this ends
        let k = (0..blocks.len())
            .find(|&k| blocks[k].radius == radius)
            .unwrap_or(0);
        let c = want[k].unwrap_or(count);
        if c >= count {
            break radius;
        }
        want[k] = Some((2 * c).min(count));
        blocks[k] = solve_part(&parts[k], want[k])?;
    };
    // dense blocks: their values inside the radius refined and certified as the
    // Krylov–Schur ones (the dense path's normwise bound is not one, see `polish`)
    for (b, part) in blocks.iter_mut().zip(&parts) {
        if !b.krylov {
            polish(part, params, b, radius, n);
        }
    }
    let mut all: Vec<(Pair, f64)> = vec![];
    let mut s = Spectrum {
        eigenvalues: vec![],
        vectors: vec![],
        residuals: vec![],
        accuracy: vec![],
        finite_count: 0,
        infinite_count: 0,
        constraint_rank: 0,
        norm_a: 0.0,
        norm_e: 0.0,
    };
    let (mut krylov_blocks, mut refined, mut projected) = (0, 0, 0);
    for b in blocks {
        s.finite_count += b.finite;
        s.infinite_count += b.infinite;
        s.constraint_rank += b.rank;
        s.norm_a = s.norm_a.max(b.norm_a);
        s.norm_e = s.norm_e.max(b.norm_e);
        krylov_blocks += usize::from(b.krylov);
        refined += b.refined;
        projected += b.projected;
        all.extend(
            b.pairs
                .into_iter()
                .zip(b.accuracy)
                .filter(|p| p.0 .0.norm() < radius),
        );
    }
    all.sort_by(|a, b| by_magnitude(&a.0 .0, &b.0 .0));
    let mut accuracy = Vec::with_capacity(all.len());
    for ((l, v, r), acc) in all {
        s.eigenvalues.push(l);
        s.vectors.push(v);
        s.residuals.push(r);
        accuracy.push(acc);
    }
    Ok(LowestModes {
        spectrum: s,
        certified_radius: radius,
        blocks: parts.len(),
        krylov_blocks,
        refined,
        projected,
        accuracy,
    })
}

/// The values of a densely solved block `b` of `part` below `radius` refined and
/// certified like the Krylov–Schur ones ([`cluster::refine_clusters`] from the
/// dense vectors, the full states `[z; λz; 0]`: the inverse iteration restores the
/// multipliers). The dense path's values carry its normwise bound, which is not one
/// on stiff pencils (issue 13: the NREL 5-MW collective block, ‖A‖ = 2.2e16, solved
/// densely when Krylov–Schur stalls: the first collective flap value 1.4e-5·|λ|
/// off with a backward error of 6e-22 and a claimed 2.3e-8·|λ|). Values at or
/// below the Jordan floor keep theirs (the free rotation pair).
fn polish(
    part: &crate::system::Block,
    params: &LowestParams,
    b: &mut Block,
    radius: f64,
    n: usize,
) {
    let mut local = part.local.clone();
    local.sort_unstable();
    let fr = FreeRotationParams {
        extra: 0,
        condition: true,
        ..params.krylov
    };
    let Ok(prep) = prepare(&part.system, 1, &fr, &local) else {
        return;
    };
    let (nb, kc) = (part.system.n(), local.len());
    let m = prep.order.saturating_sub(2 * nb - kc);
    let floor = JORDAN_FACTOR * jordan_bound(prep.norm_a, prep.norm_e);
    let idx: Vec<usize> = (0..b.pairs.len())
        .filter(|&i| {
            let l = b.pairs[i].0.norm();
            l < radius && l > floor
        })
        .collect();
    let mut bm = BackMapped {
        values: vec![],
        residuals: vec![],
        vectors: vec![],
        full: vec![],
    };
    for &i in &idx {
        let (l, v, r) = &b.pairs[i];
        let z: Vec<c64> = part.dofs.iter().map(|&d| v[d]).collect();
        let mut x: Vec<c64> = (0..nb)
            .filter(|j| local.binary_search(j).is_err())
            .map(|j| z[j])
            .collect();
        x.extend(z.iter().map(|v| l * v));
        x.extend(std::iter::repeat_n(c64::new(0.0, 0.0), m));
        bm.values.push(*l);
        bm.residuals.push(*r);
        bm.vectors.push(z);
        bm.full.push(x);
    }
    let (projected, acc) = cluster::refine_clusters(&prep, &local, &mut bm);
    for (k, &i) in idx.iter().enumerate() {
        if bm.values[k] != b.pairs[i].0 {
            b.pairs[i] = (
                bm.values[k],
                part.scatter(&bm.vectors[k], n),
                bm.residuals[k],
            );
        }
        b.accuracy[i] = acc[k];
    }
    b.projected += projected;
}

/// The normwise accuracy estimate `max(η, ε)(‖A‖ + |λ|‖E‖)/‖E‖` [1/s] of a value
/// with backward error `eta`: a bound only for a condition number `1/‖E‖`.
pub(super) fn normwise(eta: f64, l: c64, norm_a: f64, norm_e: f64) -> f64 {
    let ne = norm_e.max(f64::MIN_POSITIVE);
    eta.max(f64::EPSILON) * (norm_a + l.norm() * ne) / ne
}

/// Rows of the mode table among `values` (sorted by |λ|): a pair once, a real root
/// once (|Im λ| ≤ 1e-9·|λ| counts as real).
fn rows(values: &[c64]) -> usize {
    values.iter().filter(|l| l.im >= -1e-9 * l.norm()).count()
}

/// Rows of the mode table (see [`rows`]) among the values of `pairs` below `radius`.
fn rows_below(pairs: &[(c64, Vec<c64>, f64)], radius: f64) -> usize {
    pairs
        .iter()
        .filter(|q| q.0.norm() < radius && q.0.im >= -1e-9 * q.0.norm())
        .count()
}

/// A block by the dense path: every finite eigenvalue.
fn dense_block(p: &SecondOrder, cyclic: &[usize]) -> Result<Block, LowestError> {
    let s = deflated_with(p, cyclic)?;
    let accuracy = s
        .eigenvalues
        .iter()
        .zip(&s.residuals)
        .map(|(&l, &r)| normwise(r, l, s.norm_a, s.norm_e))
        .collect();
    Ok(Block {
        accuracy,
        pairs: s
            .eigenvalues
            .into_iter()
            .zip(s.vectors)
            .zip(s.residuals)
            .map(|((l, v), r)| (l, v, r))
            .collect(),
        radius: f64::INFINITY,
        finite: s.finite_count,
        infinite: s.infinite_count,
        rank: s.constraint_rank,
        norm_a: s.norm_a,
        norm_e: s.norm_e,
        krylov: false,
        refined: 0,
        projected: 0,
    })
}

/// One block: dense if small, else Krylov–Schur with growing `nev` until certified.
fn solve_block(
    p: &SecondOrder,
    req: &LowestRequest,
    params: &LowestParams,
    cyclic: &[usize],
) -> Result<Block, LowestError> {
    let kc = cyclic.len();
    if 2 * p.n() + p.m() <= DENSE_BLOCK_ORDER {
        return dense_block(p, cyclic);
    }
    // `condition`: the transposed pencil and |A|, |E| for the two-sided accuracy
    let fr = FreeRotationParams {
        extra: 0,
        condition: true,
        ..params.krylov
    };
    let prep = match prepare(p, 1, &fr, cyclic) {
        Ok(prep) => prep,
        Err(SparseEigenError::TooSmall { .. }) => return dense_block(p, cyclic),
        Err(e) => return Err(e.into()),
    };
    let (order, finite) = (prep.order, prep.finite);
    let mut sigma = fr.shift;
    let mut nev = req.initial_nev();
    let mut ncv_factor = 2;
    let mut last = String::from("no solve attempted");
    let mut last_err = None;
    let cap = params.max_nev.min(finite).min(order.saturating_sub(2));
    for _ in 0..params.attempts.max(1) {
        let nev_now = nev.min(cap).max(1);
        // Krylov–Schur cannot take nearly all values: the dense path can
        if nev_now + MIN_NCV >= order {
            return dense_block(p, cyclic);
        }
        let ks = KrylovSchurParams {
            nev: nev_now,
            shift: c64::new(sigma, 0.0),
            ncv: Some((ncv_factor * nev_now).max(nev_now + MIN_NCV).min(order - 1)),
            tol: params.tol,
            max_restarts: params.max_restarts,
            seed: fr.seed,
        };
        let res = match krylov_schur(&prep.ab_sp, &prep.eb_sp, &ks) {
            Ok(r) => r,
            Err(KrylovSchurError::SingularShift { detail, .. }) => {
                last = format!("shift {sigma:e}: {detail}");
                sigma *= SHIFT_GROWTH;
                continue;
            }
            // not converged (a near-defective pair stalling): the dense path, if
            // the block is small enough for it, else a larger subspace
            Err(_) if order <= DENSE_FALLBACK_ORDER => return dense_block(p, cyclic),
            Err(err) => {
                last = err.to_string();
                last_err = Some(err);
                ncv_factor *= 2;
                continue;
            }
        };
        let radius = certified_radius(&res.eigenvalues, sigma, nev_now >= finite);
        let mut idx: Vec<usize> = (0..res.eigenvalues.len())
            .filter(|&i| res.eigenvalues[i].norm() < radius)
            .collect();
        idx.sort_by(|&i, &j| by_magnitude(&res.eigenvalues[i], &res.eigenvalues[j]));
        let inside: Vec<c64> = idx.iter().map(|&i| res.eigenvalues[i]).collect();
        if !req.satisfied(rows(&inside) + kc, radius) && nev_now < cap {
            last = format!(
                "shift {sigma:e}, nev {nev_now}: {} modes inside the certified radius {radius:e} 1/s",
                rows(&inside) + kc
            );
            nev = 2 * nev_now;
            continue;
        }
        if !req.satisfied(rows(&inside) + kc, radius) && radius.is_finite() {
            return Err(SparseEigenError::Uncertified {
                count: req.rows().unwrap_or(0),
                attempts: params.attempts,
                detail: format!(
                    "{} modes inside the certified radius {radius:e} 1/s with the largest number of values per solve, {cap} (raise it or ask for fewer modes)",
                    rows(&inside) + kc
                ),
            }
            .into());
        }
        return finish_block(p, &prep, cyclic, &res, &idx, radius);
    }
    match last_err {
        Some(err) if params.attempts <= 1 => Err(SparseEigenError::from(err).into()),
        _ => Err(SparseEigenError::Uncertified {
            count: req.rows().unwrap_or(cap),
            attempts: params.attempts.max(1),
            detail: last,
        }
        .into()),
    }
}

/// A certified block's result: its Krylov–Schur pairs `idx` of `res` mapped back
/// to the block's coordinates, refined where their backward error exceeds
/// [`REFINE_ABOVE`] and cluster by cluster (`cluster::refine_clusters`), with the
/// exact zeros of the `cyclic` coordinates first.
fn finish_block(
    p: &SecondOrder,
    prep: &Prepared,
    cyclic: &[usize],
    res: &KrylovSchurResult,
    idx: &[usize],
    radius: f64,
) -> Result<Block, LowestError> {
    let mut b = back_map(prep, cyclic, res, idx);
    let mut refined = 0;
    for k in 0..b.values.len() {
        if b.residuals[k] > REFINE_ABOVE {
            let (l, eta) = refine(
                prep.a_sp.as_ref(),
                prep.e_sp.as_ref(),
                prep.norm_a,
                prep.norm_e,
                b.values[k],
                &mut b.full[k],
            )?;
            let mut z = prep.structural(cyclic, &b.full[k], l);
            let zn = z.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
            if zn > 0.0 {
                z.iter_mut().for_each(|v| *v /= zn);
            }
            (b.values[k], b.residuals[k], b.vectors[k]) = (l, eta, z);
            refined += 1;
        }
    }
    let (projected, two_sided) = cluster::refine_clusters(prep, cyclic, &mut b);
    let floor = JORDAN_FACTOR * jordan_bound(prep.norm_a, prep.norm_e);
    let mut accuracy = vec![0.0; cyclic.len()];
    accuracy.extend((0..b.values.len()).map(|k| {
        let l = b.values[k];
        if l.norm() > floor {
            two_sided[k]
        } else {
            normwise(b.residuals[k], l, prep.norm_a, prep.norm_e).max(floor)
        }
    }));
    let zero = c64::new(0.0, 0.0);
    let n = p.n();
    let mut pairs: Vec<(c64, Vec<c64>, f64)> = cyclic
        .iter()
        .map(|&c| {
            let mut v = vec![zero; n];
            v[c] = c64::new(1.0, 0.0);
            (zero, v, 0.0)
        })
        .collect();
    pairs.extend(
        b.values
            .into_iter()
            .zip(b.vectors)
            .zip(b.residuals)
            .map(|((l, v), r)| (l, v, r)),
    );
    Ok(Block {
        pairs,
        accuracy,
        radius,
        finite: 2 * (n - prep.constraint_rank.min(n)),
        infinite: p.m() + 2 * prep.constraint_rank,
        rank: prep.constraint_rank,
        norm_a: prep.norm_a,
        norm_e: prep.norm_e,
        krylov: true,
        refined,
        projected,
    })
}
