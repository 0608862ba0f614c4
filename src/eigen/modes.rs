//! The modal layer: solving a (possibly MBC-decoupled) pencil block by block, and
//! extracting the free rotation mode.
//!
//! The free rotation mode is the set of the `2·d` smallest-magnitude finite
//! eigenvalues, with `d` the number of rigid-body DOFs the root joint leaves free
//! (the paper's "smallest magnitude" rule, Sec. 2.5).

use super::dense::{deflated_refining, EigenError, Refine, Spectrum};
use crate::system::SecondOrder;
use faer::c64;

/// Solves each independent subsystem of `p` with the deflated dense path and merges
/// the spectra (vectors scattered back to full coordinates). With `keep`, only the
/// subsystems containing one of those structural DOFs are solved.
pub fn solve_blocks(
    p: &SecondOrder,
    coupling_tol: f64,
    keep: Option<&[usize]>,
) -> Result<(Spectrum, usize), EigenError> {
    solve_blocks_with(p, coupling_tol, keep, &[])
}

/// [`solve_blocks`] with the `cyclic` coordinates of `p` whose known zero
/// eigenvalues are deflated in the blocks that hold them (see
/// [`super::dense::deflated_with`]).
pub fn solve_blocks_with(
    p: &SecondOrder,
    coupling_tol: f64,
    keep: Option<&[usize]>,
    cyclic: &[usize],
) -> Result<(Spectrum, usize), EigenError> {
    solve_blocks_refining(p, coupling_tol, keep, cyclic, Refine::All)
}

/// [`solve_blocks_with`] refining only the pairs `refine` selects in each block
/// ([`super::dense::deflated_refining`]).
pub fn solve_blocks_refining(
    p: &SecondOrder,
    coupling_tol: f64,
    keep: Option<&[usize]>,
    cyclic: &[usize],
    refine: Refine,
) -> Result<(Spectrum, usize), EigenError> {
    let mut blocks = p.blocks(coupling_tol, cyclic);
    if let Some(k) = keep {
        blocks.retain(|b| b.dofs.iter().any(|d| k.contains(d)));
    }
    let n = p.n();
    let mut all: Vec<(c64, Vec<c64>, f64, f64)> = vec![];
    let (mut finite, mut infinite, mut rank) = (0, 0, 0);
    let (mut na, mut ne) = (0.0_f64, 0.0_f64);
    for b in &blocks {
        let s = deflated_refining(&b.system, &b.local, refine)?;
        finite += s.finite_count;
        infinite += s.infinite_count;
        rank += s.constraint_rank;
        na = na.max(s.norm_a);
        ne = ne.max(s.norm_e);
        let values = s.eigenvalues.into_iter().zip(s.vectors);
        for (((l, v), r), acc) in values.zip(s.residuals).zip(s.accuracy) {
            all.push((l, b.scatter(&v, n), r, acc));
        }
    }
    all.sort_by(|a, b| super::by_magnitude(&a.0, &b.0));
    Ok((
        Spectrum {
            eigenvalues: all.iter().map(|a| a.0).collect(),
            residuals: all.iter().map(|a| a.2).collect(),
            accuracy: all.iter().map(|a| a.3).collect(),
            vectors: all.into_iter().map(|a| a.1).collect(),
            finite_count: finite,
            infinite_count: infinite,
            constraint_rank: rank,
            norm_a: na,
            norm_e: ne,
        },
        blocks.len(),
    ))
}

/// The `2·rigid_dofs` smallest-magnitude eigenvalues (already sorted by |λ|).
pub fn free_rotation(s: &Spectrum, rigid_dofs: usize) -> Vec<c64> {
    s.eigenvalues.iter().take(2 * rigid_dofs).copied().collect()
}

/// The `count` values of largest magnitude among `values` (the paper lists only the
/// non-zero pair where the other free-rotation eigenvalues are zero), ordered by
/// (Im, Re).
pub fn listed(values: &[c64], count: usize) -> Vec<c64> {
    let mut v = values.to_vec();
    v.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
    v.truncate(count);
    // a deterministic order independent of round-off: by (Im, Re) rounded to 1e-9
    let key = |z: &c64| ((z.im * 1e9).round() as i64, (z.re * 1e9).round() as i64);
    v.sort_by_key(key);
    v
}
