//! Stage 5, the spectrum of the descriptor pencil (Eq. 12) of the reduced system,
//! with the eigenvectors mapped back (stage 6) and the free rotation mode picked out
//! (the `2·d` smallest-magnitude eigenvalues, Sec. 2.5).

use super::reduce::Reduced;
use super::{AnalysisError, AnalysisOptions};
use crate::eigen::dense::Spectrum;
use crate::eigen::modes::solve_blocks_with;
use crate::eigen::sparse::{free_rotation_krylov_with, KrylovResult, Solver, SparseEigenError};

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
    let krylov = match opts.solver {
        Solver::Dense => None,
        Solver::KrylovSchur => {
            // a locked hub (d = 0) has no free rotation mode: the lowest pair (and
            // the guard values) nearest the shift
            match free_rotation_krylov_with(so, (2 * d).max(2), &opts.krylov, &r.cyclic) {
                Ok(k) => Some(k),
                Err(SparseEigenError::TooSmall { .. }) => None,
                Err(e) => return Err(e.into()),
            }
        }
    };
    let (spectrum, blocks) = match &krylov {
        Some(k) => (k.spectrum(so.n(), so.m()), 1),
        None => solve_blocks_with(so, opts.coupling_tol, keep, &r.cyclic)?,
    };
    Ok(Solved {
        spectrum,
        blocks,
        krylov,
    })
}

/// Stage 6. Input: the spectrum of the reduced system. Output: its eigenvectors in
/// the coordinates of the undeflated system (MBC coordinates if MBC was applied),
/// unit 2-norm ([`Reduced::restore`]).
pub fn restore(r: &Reduced, spectrum: &mut Spectrum) {
    for v in spectrum.vectors.iter_mut() {
        r.restore(v);
    }
}
