//! Stage 5, the spectrum of the descriptor pencil (Eq. 12) of the reduced system,
//! with the eigenvectors mapped back (stage 6) and the free rotation mode picked out
//! (the `2·d` smallest-magnitude eigenvalues, Sec. 2.5).

use super::reduce::Reduced;
use super::{AnalysisError, AnalysisOptions};
use crate::eigen::dense::Spectrum;
use crate::eigen::modes::solve_blocks_refining;
use crate::eigen::sparse::lowest::{lowest_modes, LowestError, LowestParams};
use crate::eigen::sparse::{
    free_rotation_krylov_with, FreeRotationParams, KrylovResult, Solver, SparseEigenError,
};

/// What the eigensolver returned.
#[derive(Clone, Debug)]
pub struct Solved {
    /// Eigenpairs in the coordinates of the reduced system (see [`restore`]).
    pub spectrum: Spectrum,
    /// Number of independent blocks solved (1 for Krylov–Schur).
    pub blocks: usize,
    /// Diagnostics of the Krylov–Schur solve; `None` on the dense path and when the
    /// pencil is too small for Krylov–Schur (which then falls back to dense).
    pub krylov: Option<KrylovResult>,
}

/// Stage 5. Input: the reduced system and the rigid-body DOFs `d`. Output: with
/// [`Solver::KrylovSchur`] the `2·d` (plus guard) eigenvalues nearest the shift of
/// the sparse shift-invert pencil (Eq. 12), with the counts and norms of the full
/// pencil; with [`Solver::Dense`] (or a pencil too small for Krylov–Schur) every
/// finite eigenvalue, block by block (only the blocks with free hub DOFs when
/// `opts.free_rotation_only`). Deflated cyclic coordinates have their known zero.
pub fn solve(r: &Reduced, d: usize, opts: &AnalysisOptions) -> Result<Solved, AnalysisError> {
    let so = &r.system;
    let keep = if opts.free_rotation_only {
        Some(r.hub_free.as_slice())
    } else {
        None
    };
    let mut krylov = match opts.solver {
        Solver::Dense => None,
        // resolved by `analyze_at`; dense if not
        Solver::Auto => None,
        Solver::KrylovSchur => {
            // a locked hub (d = 0) has no free rotation mode: the lowest pair (and
            // the guard values) nearest the shift
            // with a modes request the guard values are not reported (the lowest
            // modes are): not refined
            let params = FreeRotationParams {
                guards: opts.modes.is_none(),
                ..opts.krylov
            };
            let fr = if opts.modes.is_some() && !r.hub_free.is_empty() {
                hub_block_free_rotation(r, (2 * d).max(2), &params, opts.coupling_tol)
            } else {
                free_rotation_krylov_with(so, (2 * d).max(2), &params, &r.cyclic)
            };
            match fr {
                Ok(k) => Some(k),
                Err(SparseEigenError::TooSmall { .. }) => None,
                Err(e) => return Err(e.into()),
            }
        }
    };
    let (spectrum, blocks) = match (&mut krylov, &opts.modes) {
        (Some(k), Some(_)) => {
            let (s, blocks, accuracy) = with_lowest_modes(r, k, opts)?;
            // the lowest modes' accuracies after the free rotation values', index
            // for index with the spectrum (read by `analysis::modes::accuracies`)
            k.attainable_accuracy.extend(accuracy);
            (s, blocks)
        }
        (Some(k), None) => {
            // the guard values' accuracies after the free rotation values', index
            // for index with the spectrum (read by `analysis::modes::accuracies`)
            let guards = std::mem::take(&mut k.guard_accuracy);
            k.attainable_accuracy.extend(guards);
            (k.spectrum(so.n(), so.m()), 1)
        }
        (None, _) => {
            solve_blocks_refining(so, opts.coupling_tol, keep, &r.cyclic, opts.dense_refine)?
        }
    };
    check_residuals(&spectrum)?;
    Ok(Solved {
        spectrum,
        blocks,
        krylov,
    })
}

/// With a modes request the pencil is in MBC coordinates and split into blocks:
/// the free rotation values are computed by [`free_rotation_krylov_with`] on the
/// blocks that hold the free hub DOFs (the collective and, for a hub free in
/// several directions, cyclic ones), eigenvectors scattered back to every
/// coordinate.
fn hub_block_free_rotation(
    r: &Reduced,
    count: usize,
    params: &FreeRotationParams,
    coupling_tol: f64,
) -> Result<KrylovResult, SparseEigenError> {
    let so = &r.system;
    let n = so.n();
    let (mut dofs, mut rows) = (vec![], vec![]);
    for (d, c) in so.components(coupling_tol) {
        if d.iter().any(|x| r.hub_free.contains(x)) {
            dofs.extend(d);
            rows.extend(c);
        }
    }
    dofs.sort_unstable();
    rows.sort_unstable();
    let hub = so.block(dofs, &rows, &r.cyclic);
    let mut k = free_rotation_krylov_with(&hub.system, count, params, &hub.local)?;
    for v in k.vectors.iter_mut().chain(k.computed_vectors.iter_mut()) {
        *v = hub.scatter(v, n);
    }
    Ok(k)
}

/// The Krylov–Schur path with a modes request: the free rotation values of `k`
/// exactly as the free-rotation solve gives them (with their attainable accuracies,
/// index for index), then the lowest modes of [`lowest_modes`] (block by block) after
/// the first `k.eigenvalues.len()` of them, which are the same values (the smallest
/// |λ|) from the other solve; with the accuracies of the lowest modes after them
/// ([`crate::eigen::sparse::lowest::LowestModes::accuracy`]).
fn with_lowest_modes(
    r: &Reduced,
    k: &KrylovResult,
    opts: &AnalysisOptions,
) -> Result<(Spectrum, usize, Vec<f64>), AnalysisError> {
    let so = &r.system;
    let req = opts.modes.unwrap_or_default();
    let params = LowestParams {
        krylov: opts.krylov,
        coupling_tol: opts.coupling_tol,
        ..LowestParams::default()
    };
    let low = lowest_modes(so, &req, &params, &r.cyclic).map_err(|e| match e {
        LowestError::Sparse(e) => AnalysisError::SparseEigen(e),
        LowestError::Dense(e) => AnalysisError::Eigen(e),
    })?;
    let fr = k.eigenvalues.len();
    let mut s = low.spectrum;
    let skip = fr.min(s.eigenvalues.len());
    let mut eigenvalues = k.eigenvalues.clone();
    eigenvalues.extend_from_slice(&s.eigenvalues[skip..]);
    let mut vectors = k.vectors.clone();
    vectors.extend(s.vectors.drain(skip..));
    let mut residuals = k.residuals.clone();
    residuals.extend_from_slice(&s.residuals[skip..]);
    s.eigenvalues = eigenvalues;
    s.vectors = vectors;
    s.residuals = residuals;
    Ok((s, low.blocks, low.accuracy[skip..].to_vec()))
}

/// Stage 6. Input: the spectrum of the reduced system. Output: its eigenvectors in
/// the coordinates of the undeflated system (MBC coordinates if MBC was applied),
/// unit 2-norm ([`Reduced::restore`]).
pub fn restore(r: &Reduced, spectrum: &mut Spectrum) {
    for v in spectrum.vectors.iter_mut() {
        r.restore(v);
    }
}

/// Every reported pair must have a backward error ≤
/// [`crate::eigen::inverse_iteration::BACKWARD_ERROR_TOL`] (the dense path refines
/// and checks its pairs itself; this also covers the Krylov–Schur ones).
fn check_residuals(s: &Spectrum) -> Result<(), AnalysisError> {
    use crate::eigen::inverse_iteration::BACKWARD_ERROR_TOL;
    match s.residuals.iter().position(|r| !(*r <= BACKWARD_ERROR_TOL)) {
        Some(k) => Err(crate::eigen::dense::EigenError::Inaccurate {
            lambda: s.eigenvalues[k],
            backward_error: s.residuals[k],
            balanced_backward_error: f64::NAN,
            refined: "no refinement",
        }
        .into()),
        None => Ok(()),
    }
}
