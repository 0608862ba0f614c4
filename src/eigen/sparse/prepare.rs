//! The pencil a Krylov–Schur solve works on: the descriptor pencil (Eq. 12) without
//! the cyclic position states, its norms, the Ruiz balancing, and (for the
//! condition numbers) the transposed balanced pencil and `|A|`, `|E|`.

use super::ops::{constraint_rank, without_states};
use super::{FreeRotationParams, SparseEigenError};
use crate::linalg::Triplets;
use crate::system::SecondOrder;
use faer::c64;
use faer::sparse::SparseColMat;

/// The transposed balanced pencil and `|A|`, `|E|` (over the stored summands).
pub(super) struct LeftData {
    pub(super) ab_t: SparseColMat<usize, f64>,
    pub(super) eb_t: SparseColMat<usize, f64>,
    pub(super) a_abs: SparseColMat<usize, f64>,
    pub(super) e_abs: SparseColMat<usize, f64>,
}

/// The reduced pencil of one free-rotation solve.
pub(super) struct Prepared {
    /// Structural DOFs n of the second-order system.
    pub(super) n: usize,
    /// Order of the full pencil `2n + m`, and of the reduced one.
    pub(super) full_order: usize,
    pub(super) order: usize,
    pub(super) constraint_rank: usize,
    /// Finite eigenvalues of the reduced pencil.
    pub(super) finite: usize,
    /// The reduced pencil (unbalanced) and its ∞-norms.
    pub(super) a_sp: SparseColMat<usize, f64>,
    pub(super) e_sp: SparseColMat<usize, f64>,
    pub(super) norm_a: f64,
    pub(super) norm_e: f64,
    /// Row and column scalings `D_r`, `D_c` of the balancing (ones without).
    pub(super) dr: Vec<f64>,
    pub(super) dc: Vec<f64>,
    /// The balanced pencil `D_r A D_c`, `D_r E D_c`.
    pub(super) ab_sp: SparseColMat<usize, f64>,
    pub(super) eb_sp: SparseColMat<usize, f64>,
    pub(super) left: Option<LeftData>,
}

impl Prepared {
    /// The structural part (coordinates of the second-order system) of a reduced
    /// state `x` of eigenvalue `l`: the positions without the `cyclic` ones (sorted),
    /// then all n velocities; a cyclic position comes back as `q̇_c/λ`.
    pub(super) fn structural(&self, cyclic: &[usize], x: &[c64], l: c64) -> Vec<c64> {
        let (n, kc) = (self.n, cyclic.len());
        let mut z = Vec::with_capacity(n);
        let mut skipped = 0;
        for j in 0..n {
            if cyclic.get(skipped) == Some(&j) {
                skipped += 1;
                let v = x[n - kc + j];
                z.push(if l.norm() > 0.0 { v / l } else { v });
            } else {
                z.push(x[j - skipped]);
            }
        }
        z
    }
}

fn transposed(t: &SparseColMat<usize, f64>) -> Triplets {
    let mut c = Triplets::new(t.nrows(), t.ncols());
    for j in 0..t.ncols() {
        for (&i, &v) in t.row_idx_of_col_raw(j).iter().zip(t.val_of_col(j)) {
            c.push(j, i, v);
        }
    }
    c
}

/// Checks the request (`count` values of the pencil of `p` without the position
/// states `cyclic`, sorted) and builds the pencil to solve.
pub(super) fn prepare(
    p: &SecondOrder,
    count: usize,
    params: &FreeRotationParams,
    cyclic: &[usize],
) -> Result<Prepared, SparseEigenError> {
    if count == 0 {
        return Err(SparseEigenError::Invalid {
            field: "count",
            rule: "at least one eigenvalue must be wanted".into(),
        });
    }
    if !(params.shift.is_finite() && params.shift != 0.0) {
        return Err(SparseEigenError::Invalid {
            field: "shift",
            rule: format!(
                "must be finite and non-zero (A is singular at a relative equilibrium), got {}",
                params.shift
            ),
        });
    }
    let n = p.n();
    let kc = cyclic.len();
    let (a, e) = p.descriptor();
    let full_order = a.nrows;
    let (a, e) = if kc > 0 {
        (without_states(&a, cyclic), without_states(&e, cyclic))
    } else {
        (a, e)
    };
    let order = a.nrows;
    let constraint_rank = constraint_rank(&p.cq)?;
    let finite = 2 * (n - constraint_rank.min(n)) - kc;
    if count > finite {
        return Err(SparseEigenError::Invalid {
            field: "count",
            rule: format!(
                "{count} values wanted but the pencil has only {finite} finite eigenvalues"
            ),
        });
    }
    let nev0 = (count + params.extra).min(finite);
    if nev0 + 1 >= order {
        return Err(SparseEigenError::TooSmall {
            order,
            count,
            extra: params.extra,
            nev: nev0,
        });
    }
    let (a_sp, e_sp) = (a.to_sparse(), e.to_sparse());
    let (norm_a, norm_e) = (a.norm_inf(), e.norm_inf());
    let (dr, dc) = if params.balance {
        a.ruiz(&e, 8)
    } else {
        (vec![1.0; order], vec![1.0; order])
    };
    let (ab_sp, eb_sp) = if params.balance {
        (
            a.scaled(&dr, &dc).to_sparse(),
            e.scaled(&dr, &dc).to_sparse(),
        )
    } else {
        (a_sp.clone(), e_sp.clone())
    };
    // for the left eigenvectors: the transposed (balanced) pencil and |A|, |E|
    let left = if params.condition {
        let (abt, ebt) = (transposed(&ab_sp), transposed(&eb_sp));
        // |A|, |E| over the stored summands (duplicates not yet summed): the rounding
        // of assembly is relative to every summand, so cancellation (the hub rows)
        // shows up in κ_c
        let mut a_abs = a.clone();
        let mut e_abs = e.clone();
        a_abs.entries.iter_mut().for_each(|t| t.2 = t.2.abs());
        e_abs.entries.iter_mut().for_each(|t| t.2 = t.2.abs());
        Some(LeftData {
            ab_t: abt.to_sparse(),
            eb_t: ebt.to_sparse(),
            a_abs: a_abs.to_sparse(),
            e_abs: e_abs.to_sparse(),
        })
    } else {
        None
    };
    Ok(Prepared {
        n,
        full_order,
        order,
        constraint_rank,
        finite,
        a_sp,
        e_sp,
        norm_a,
        norm_e,
        dr,
        dc,
        ab_sp,
        eb_sp,
        left,
    })
}
