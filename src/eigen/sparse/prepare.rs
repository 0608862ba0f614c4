//! The pencil a Krylov–Schur solve works on: the descriptor pencil (Eq. 12) without
//! the cyclic position states, its norms, the Ruiz balancing, and (for the
//! condition numbers) the transposed balanced pencil and `|A|`, `|E|`.

use super::ops::{constraint_rank, without_states};
use super::{FreeRotationParams, SparseEigenError};
use crate::linalg::Triplets;
use crate::system::SecondOrder;
use faer::c64;
use faer::sparse::{Pair, SparseColMat, SymbolicSparseColMat};

/// The transposed balanced pencil and `|A|`, `|E|` (over the stored summands and
/// the partial sums of their summation, [`summand_bounds`]).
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

/// One triplet list assembled once: the sorted pattern is shared by the matrix
/// (duplicates summed, exactly as [`Triplets::to_sparse`]: same order of the sums),
/// `|M|` over the summands and partial sums (for κ_c, [`summand_bounds`]) and the largest `|summand|` per entry (the
/// Ruiz balancing is driven by the summands).
struct Assembled {
    sum: SparseColMat<usize, f64>,
    abs: Option<SparseColMat<usize, f64>>,
    max_abs: Vec<f64>,
}

fn assemble(t: &Triplets, with_abs: bool) -> Assembled {
    let idx: Vec<Pair<usize, usize>> = t
        .entries
        .iter()
        .map(|&(row, col, _)| Pair { row, col })
        .collect();
    let (sym, argsort) = SymbolicSparseColMat::try_new_from_indices(t.nrows, t.ncols, &idx)
        .expect("triplet indices are in range by construction");
    let vals: Vec<f64> = t.entries.iter().map(|e| e.2).collect();
    let (max_abs, bound) = summand_bounds(t, sym.col_ptr(), sym.row_idx());
    let abs = with_abs.then(|| SparseColMat::new(sym.clone(), bound));
    let sum = SparseColMat::new_from_argsort(sym, &argsort, &vals).expect("allocation");
    Assembled { sum, abs, max_abs }
}

/// Per stored entry of the compressed pattern (`col_ptr`, `row_idx`) of `t`: the
/// largest |summand| (for the Ruiz balancing; exact, a maximum does not depend on
/// the order) and the first-order size of the entry's rounding
///
/// ```text
/// Σ_s |a_s| + (Σ_{k ≥ 2} ŝ_k²)^(1/2)      (ŝ_k: the k-th partial sum)
/// ```
///
/// `fl(Σ a_s) = Σ a_s (1 + δ_s) + Σ_k ŝ_k δ'_k` with |δ|, |δ'| ≤ ε (Higham,
/// *Accuracy and Stability of Numerical Algorithms*, 2nd ed., Sec. 4.2): every
/// summand's own relative rounding (worst case), plus the rounding of the additions
/// in the probabilistic model of Higham & Mary (SIAM J. Sci. Comput. 41, 2019:
/// independent δ'_k, so their sum grows as the root of the sum of squares; the
/// worst case `Σ|ŝ_k|` was 6e-4 here, 370× the measured effect below). The partial
/// sums are those of the summation in triplet order (faer sums the duplicates in
/// its own sorted order; the size is the same). Where large summands cancel (the
/// hub rows of the floating-frame matrices, which sum the terms of every element)
/// the partial sums exceed the summands' sum. Measured on the 4-blade,
/// 300-element paper rotor: assembling the same triplets in reverse order moves
/// ±0.745 by 1.7e-6, while ε κ_c over the summands alone was 1.1e-6 (optimistic)
/// and with this bound is 1.5e-5 (6.7e-6 for the reversed order): conservative.
/// The summands are grouped by column (a counting sort), then each column's rows
/// looked up in a dense row → position map.
fn summand_bounds(t: &Triplets, col_ptr: &[usize], row_idx: &[usize]) -> (Vec<f64>, Vec<f64>) {
    let nc = t.ncols;
    let mut start = vec![0usize; nc + 1];
    for &(_, c, _) in &t.entries {
        start[c + 1] += 1;
    }
    for j in 0..nc {
        start[j + 1] += start[j];
    }
    let mut fill = start.clone();
    let mut by_col = vec![(0usize, 0.0f64); t.entries.len()];
    for &(r, c, v) in &t.entries {
        by_col[fill[c]] = (r, v);
        fill[c] += 1;
    }
    let mut max_abs = vec![0.0f64; row_idx.len()];
    let mut bound = vec![0.0f64; row_idx.len()];
    let mut partial = vec![0.0f64; row_idx.len()];
    let mut squares = vec![0.0f64; row_idx.len()];
    let mut seen = vec![false; row_idx.len()];
    let mut pos = vec![usize::MAX; t.nrows];
    for j in 0..nc {
        let stored = col_ptr[j]..col_ptr[j + 1];
        for k in stored.clone() {
            pos[row_idx[k]] = k;
        }
        for &(r, v) in &by_col[start[j]..start[j + 1]] {
            let k = pos[r];
            if k == usize::MAX {
                continue;
            }
            max_abs[k] = max_abs[k].max(v.abs());
            bound[k] += v.abs();
            if seen[k] {
                partial[k] += v;
                squares[k] += partial[k] * partial[k];
            } else {
                seen[k] = true;
                partial[k] = v;
            }
        }
        for k in stored {
            pos[row_idx[k]] = usize::MAX;
            bound[k] += squares[k].sqrt();
        }
    }
    (max_abs, bound)
}

/// `‖M‖∞` of an assembled matrix (as [`Triplets::norm_inf`]).
fn norm_inf(m: &SparseColMat<usize, f64>) -> f64 {
    let mut rows = vec![0.0; m.nrows()];
    for j in 0..m.ncols() {
        for (&i, &v) in m.row_idx_of_col_raw(j).iter().zip(m.val_of_col(j)) {
            rows[i] += v.abs();
        }
    }
    rows.into_iter().fold(0.0, f64::max)
}

/// Ruiz equilibration of `|A| + |E|` over the summands, as [`Triplets::ruiz`]
/// (power-of-two factors, so `max_k |v_k d| = d max_k |v_k|` exactly): from the
/// largest summand of every stored entry instead of every summand.
fn ruiz(a: &Assembled, e: &Assembled, sweeps: usize) -> (Vec<f64>, Vec<f64>) {
    let (nr, nc) = (a.sum.nrows(), a.sum.ncols());
    crate::linalg::ruiz_sweeps(nr, nc, sweeps, |visit| {
        for m in [a, e] {
            let (cp, ri) = (m.sum.symbolic().col_ptr(), m.sum.symbolic().row_idx());
            for j in 0..nc {
                let range = cp[j]..cp[j + 1];
                for (&i, &v) in ri[range.clone()].iter().zip(&m.max_abs[range]) {
                    visit(i, j, v);
                }
            }
        }
    })
}

/// `D_r M D_c` on the pattern of `m` (exact for power-of-two scalings: the same
/// values as scaling every summand, then summing).
fn scaled(m: &SparseColMat<usize, f64>, dr: &[f64], dc: &[f64]) -> SparseColMat<usize, f64> {
    let mut out = m.clone();
    let cp = m.symbolic().col_ptr().to_vec();
    let ri = m.symbolic().row_idx().to_vec();
    let val = out.val_mut();
    for j in 0..m.ncols() {
        for k in cp[j]..cp[j + 1] {
            val[k] = val[k] * dr[ri[k]] * dc[j];
        }
    }
    out
}

/// `Mᵀ` in compressed columns (no re-assembly).
fn transposed(m: &SparseColMat<usize, f64>) -> SparseColMat<usize, f64> {
    m.as_ref()
        .to_row_major()
        .expect("allocation")
        .into_transpose()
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
    // one sort per matrix: the matrix, |summands| and the largest summand share it
    let (aa, ea) = (
        assemble(&a, params.condition),
        assemble(&e, params.condition),
    );
    let (norm_a, norm_e) = (norm_inf(&aa.sum), norm_inf(&ea.sum));
    let (dr, dc) = if params.balance {
        ruiz(&aa, &ea, 8)
    } else {
        (vec![1.0; order], vec![1.0; order])
    };
    let (ab_sp, eb_sp) = if params.balance {
        (scaled(&aa.sum, &dr, &dc), scaled(&ea.sum, &dr, &dc))
    } else {
        (aa.sum.clone(), ea.sum.clone())
    };
    // for the left eigenvectors: the transposed (balanced) pencil and |A|, |E| over
    // the stored summands (duplicates not yet summed) and partial sums: the rounding
    // of assembly is relative to every summand and every partial sum, so
    // cancellation (the hub rows) shows up in κ_c
    let left = match (aa.abs, ea.abs) {
        (Some(a_abs), Some(e_abs)) => Some(LeftData {
            ab_t: transposed(&ab_sp),
            eb_t: transposed(&eb_sp),
            a_abs,
            e_abs,
        }),
        _ => None,
    };
    let (a_sp, e_sp) = (aa.sum, ea.sum);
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
