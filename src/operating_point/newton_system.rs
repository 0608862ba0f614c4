//! The linear system of one Newton step, `[K Cqᵀ; Cq 0] [δq; δγ] = −[r; c]`
//! (K: tangent stiffness [N/m, N·m/rad], C_q: constraint Jacobian, r: residual
//! [N, N·m], c: constraint values [m, rad]): assembled, equilibrated (Ruiz),
//! factorized by the sparse LU once ([`factor`]) and solved with iterative
//! refinement and a backward-error check ([`Factored::solve`]) — once per exact
//! Newton step, or several times for modified-Newton steps.

use super::{norm_inf, NewtonReuse, OperatingPointError};
use crate::linalg::sparse_lu::SparseLu;
use crate::linalg::Triplets;
use faer::sparse::{SparseColMat, SymbolicSparseColMat};

/// The equilibrated, factorized Newton matrix `[K Cqᵀ; Cq 0]` of one iteration.
pub(super) struct Factored {
    /// The matrix (unscaled, duplicates summed) and its size split `n` (DOFs) +
    /// `m` (multipliers).
    a: SparseColMat<usize, f64>,
    n: usize,
    /// ‖A‖∞ (largest absolute row sum).
    a_norm: f64,
    /// Row and column equilibration: the LU is of `D_r A D_c`.
    dr: Vec<f64>,
    dc: Vec<f64>,
    lu: SparseLu<f64>,
}

fn singular(detail: String) -> OperatingPointError {
    OperatingPointError::Singular(format!(
        "the locked system [K Cqᵀ; Cq 0] cannot be solved ({detail})"
    ))
}

/// Assembles, equilibrates and factorizes `[K Cqᵀ; Cq 0]` (see [`solve_sparse`]).
/// The triplets are summed into CSC form on the kept structure of `reuse` (no
/// intermediate list: K's entries, then every C_q entry as `(n + i, j)` and `(j, n +
/// i)`); the Ruiz equilibration (powers of two, exact) is that of the raw summands,
/// applied to the summed entries in place.
pub(super) fn factor(
    k: &Triplets,
    cq: &Triplets,
    hub: usize,
    reuse: &mut NewtonReuse,
) -> Result<Factored, OperatingPointError> {
    let n = k.nrows;
    let m = cq.nrows;
    if !k.entries.iter().chain(&cq.entries).all(|e| e.2.is_finite()) {
        // as with a dense LU, non-finite data shows up as a non-finite residual
        return Err(singular(format!("residual {:.2e}", f64::NAN)));
    }
    let size = n + m;
    // equilibrated system (D_r A D_c) y = D_r b, x = D_c y. Ruiz sweeps the raw
    // summands, not the summed entries: where large terms cancel (material against
    // geometric stiffness, a stiff shaft) a scaling from the small sums would amplify
    // the round-off of the large summands (measured: the stiff-shaft limit of
    // tests/elastodyn_dofs.rs 1.3e-9 → 8.7e-6, and an overflowing density no longer
    // reported as such)
    //
    // Only the largest raw summand per (row, column) enters a sweep, and a power of
    // two scales every summand of one position alike: the sweeps run on those maxima
    // (gathered with the sums), bitwise the sweeps over the raw list.
    let (a, peak) = reuse.pattern.gather(NewtonEntries { k, cq, n, hub });
    let (dr, dc) = ruiz_csc(&a, &peak, 8);
    let mut rows = vec![0.0; size];
    let mut scaled = Vec::with_capacity(a.val().len());
    {
        let (cp, ri) = (a.symbolic().col_ptr(), a.symbolic().row_idx());
        let val = a.val();
        for (j, &d) in dc.iter().enumerate() {
            for k in cp[j]..cp[j + 1] {
                rows[ri[k]] += val[k].abs();
                scaled.push(val[k] * (dr[ri[k]] * d));
            }
        }
    }
    let a_norm = rows.into_iter().fold(0.0, f64::max);
    let sp = SparseColMat::new(a.symbolic().to_owned().expect("kept structure"), scaled);
    let lu = SparseLu::new_reusing(sp.as_ref(), &mut reuse.lu)
        .map_err(|e| singular(format!("sparse LU: {e}")))?;
    Ok(Factored {
        a,
        n,
        a_norm,
        dr,
        dc,
        lu,
    })
}

/// The summands of the Newton matrix `[K Cqᵀ; Cq 0]` in assembly order: K's
/// entries, then per C_q entry `(n + i, j)` and `(j, n + i)`.
#[derive(Clone, Copy)]
pub(super) struct NewtonEntries<'a> {
    pub(super) k: &'a Triplets,
    pub(super) cq: &'a Triplets,
    /// DOF count (the multiplier rows and columns follow).
    pub(super) n: usize,
    /// First DOF of the hub (its rows and columns couple to every body, Eq. 4).
    pub(super) hub: usize,
}

impl NewtonEntries<'_> {
    fn size(&self) -> usize {
        self.n + self.cq.nrows
    }
    fn len(&self) -> usize {
        self.k.entries.len() + 2 * self.cq.entries.len()
    }
    fn iter(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        let n = self.n;
        self.k.entries.iter().copied().chain(
            self.cq
                .entries
                .iter()
                .flat_map(move |&(i, j, v)| [(n + i, j, v), (j, n + i, v)]),
        )
    }
}

/// [`crate::linalg::ruiz_sweeps`] on the CSC structure of `a` with the values
/// `abs` (the same arithmetic in the same order, without a visitor call per entry).
fn ruiz_csc(a: &SparseColMat<usize, f64>, abs: &[f64], sweeps: usize) -> (Vec<f64>, Vec<f64>) {
    let size = a.nrows();
    let (cp, ri) = (a.symbolic().col_ptr(), a.symbolic().row_idx());
    let (mut dr, mut dc) = (vec![1.0; size], vec![1.0; size]);
    let pow2 = crate::linalg::ruiz_power_of_two;
    for _ in 0..sweeps {
        let mut rmax = vec![0.0_f64; size];
        let mut cmax = vec![0.0_f64; size];
        for j in 0..size {
            for k in cp[j]..cp[j + 1] {
                let i = ri[k];
                let s = (abs[k] * dr[i] * dc[j]).abs();
                rmax[i] = rmax[i].max(s);
                cmax[j] = cmax[j].max(s);
            }
        }
        for (d, m) in dr.iter_mut().zip(&rmax) {
            *d *= pow2(1.0 / m.sqrt());
        }
        for (d, m) in dc.iter_mut().zip(&cmax) {
            *d *= pow2(1.0 / m.sqrt());
        }
    }
    (dr, dc)
}

/// `y = A x` for a CSC matrix.
fn mul_vec(a: &SparseColMat<usize, f64>, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; a.nrows()];
    for (j, &xj) in x.iter().enumerate() {
        for (&i, &v) in a.row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
            y[i] += v * xj;
        }
    }
    y
}

impl Factored {
    /// Solves `A [δq; δγ] = −[r; c]` with up to three steps of iterative refinement
    /// and checks the normwise backward error (see [`solve_sparse`]).
    pub(super) fn solve(
        &self,
        r: &[f64],
        c: &[f64],
    ) -> Result<(Vec<f64>, Vec<f64>), OperatingPointError> {
        let (a, n, dr, dc, lu) = (&self.a, self.n, &self.dr, &self.dc, &self.lu);
        let size = a.nrows();
        let b: Vec<f64> = r.iter().chain(c).map(|v| -v).collect();
        let solve = |rhs: &[f64]| -> Vec<f64> {
            let mut y: Vec<f64> = rhs.iter().zip(dr).map(|(v, d)| v * d).collect();
            lu.solve_in_place(faer::MatMut::from_column_major_slice_mut(&mut y, size, 1));
            y.iter_mut().zip(dc).for_each(|(v, d)| *v *= d);
            y
        };
        let residual_of = |x: &[f64]| -> (Vec<f64>, f64) {
            let ax = mul_vec(a, x);
            let d: Vec<f64> = b.iter().zip(&ax).map(|(q, p)| q - p).collect();
            let rn = norm_inf(&d);
            (d, rn)
        };
        let mut x = solve(&b);
        let (mut d, mut rn) = residual_of(&x);
        let bn = norm_inf(&b);
        // Iterative refinement (at most 3 steps): fine meshes (mm-long elements,
        // EA/L ~ 1e13) leave the first LU solve at ~1e-5 relative.
        for _ in 0..3 {
            if !(rn.is_finite() && rn > 1e-12 * bn) {
                break;
            }
            let dx = solve(&d);
            let x2: Vec<f64> = x.iter().zip(&dx).map(|(p, q)| p + q).collect();
            let (d2, rn2) = residual_of(&x2);
            if !(rn2 < rn) {
                break;
            }
            x = x2;
            d = d2;
            rn = rn2;
        }
        // Normwise backward error η = ‖b − Ax‖ / (‖A‖‖x‖ + ‖b‖): a backward-stable
        // solve of a well-posed system gives η ≈ ε even when the system is
        // ill-conditioned (mm-long elements: ‖A‖‖x‖ ≫ ‖b‖), a singular one gives a
        // large η or a non-finite x.
        let a_norm = self.a_norm;
        let eta = rn / (a_norm * norm_inf(&x) + bn).max(f64::MIN_POSITIVE);
        if !rn.is_finite() || !eta.is_finite() || eta > 1e-9 && bn > 0.0 {
            return Err(singular(format!(
                "residual {rn:.2e}, backward error {eta:.2e}"
            )));
        }
        let g = x.split_off(n);
        Ok((x, g))
    }
}

/// The CSC structure of the Newton matrix kept over the iterations of one solve
/// (and of the solves that share a [`super::NewtonWorkspace`]): the union of the
/// (row, column) pairs assembled so far, closed over 6 × 6 body blocks (a pair of
/// DOF rows and columns brings its whole block of the two bodies, a multiplier row
/// the whole block of its body's columns, and the bodies a joint's row touches are
/// coupled as its tangent K_c couples them once the multipliers are nonzero). Entries that are exactly zero at one
/// iteration (geometric terms at the reference state, products that vanish by
/// symmetry) are not pushed by the assembly, so the triplet lists of successive
/// iterations differ by a few pairs; the block closure holds those pairs from the
/// first iteration on, so the structure — and the sparse LU's symbolic analysis —
/// stays that of the first iteration, and no iteration sorts.
#[derive(Default)]
pub(super) struct NewtonPattern {
    size: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    /// Times the union grew (a new structure: a new symbolic analysis).
    pub(super) grown: usize,
    /// The longest (row, column) sequence gathered so far and its slots: a later
    /// list, the same sequence with some exact zeros left out, is matched against it
    /// in one forward pass.
    index: Vec<(usize, usize)>,
    slots: Vec<usize>,
}

/// Positions a forward match looks ahead in the kept sequence before it falls
/// back to a search of the column ([`NewtonPattern::gather`]).
const LOOKAHEAD: usize = 64;

impl NewtonPattern {
    /// Position of `(i, j)` in the kept structure.
    fn slot(&self, i: usize, j: usize) -> Option<usize> {
        let (lo, hi) = (self.col_ptr[j], self.col_ptr[j + 1]);
        self.row_idx[lo..hi].binary_search(&i).ok().map(|k| lo + k)
    }

    /// The kept structure, every pair of `a` and their 6 × 6 body blocks (indices
    /// below `n`; a multiplier index, `≥ n`, stands for itself), columns sorted.
    fn grow(&mut self, a: NewtonEntries) {
        let (size, n) = (a.size(), a.n);
        let block = |i: usize| {
            if i < n {
                let b = 6 * (i / 6);
                b..(b + 6).min(n)
            } else {
                i..i + 1
            }
        };
        // the distinct block pairs (leading row, leading column) first: the list
        // repeats each many times
        let mut pairs: Vec<(usize, usize)> = a
            .iter()
            .map(|(i, j, _)| (block(i).start, block(j).start))
            .collect();
        // a joint's tangent K_c couples the bodies its rows touch: zero at the first
        // iteration (no multipliers yet), present from the second on
        let mut touched: Vec<Vec<usize>> = vec![vec![]; a.cq.nrows];
        for &(r, j, _) in &a.cq.entries {
            touched[r].push(block(j).start);
        }
        for mut t in touched {
            t.sort_unstable();
            t.dedup();
            for &bi in &t {
                pairs.extend(t.iter().map(|&bj| (bi, bj)));
            }
        }
        // the hub's rows and columns: every body's and multiplier's, as soon as the
        // state turns a blade (Eq. 4: every position depends on the hub rotation)
        let hub = block(a.hub).start;
        let mut seen: Vec<usize> = pairs.iter().flat_map(|&(i, j)| [i, j]).collect();
        seen.sort_unstable();
        seen.dedup();
        for b in seen {
            pairs.push((hub, b));
            pairs.push((b, hub));
        }
        if self.size == size {
            for j in 0..size {
                for &i in &self.row_idx[self.col_ptr[j]..self.col_ptr[j + 1]] {
                    pairs.push((i, j));
                }
            }
        }
        pairs.sort_unstable();
        pairs.dedup();
        let mut cols: Vec<Vec<usize>> = vec![vec![]; size];
        for (bi, bj) in pairs {
            for j in block(bj) {
                cols[j].extend(block(bi));
            }
        }
        self.size = size;
        self.col_ptr = Vec::with_capacity(size + 1);
        self.row_idx.clear();
        self.col_ptr.push(0);
        for mut c in cols {
            c.sort_unstable();
            c.dedup();
            self.row_idx.extend_from_slice(&c);
            self.col_ptr.push(self.row_idx.len());
        }
        self.grown += 1;
        self.index.clear();
        self.slots.clear();
    }

    /// The slot of every summand of `a`, matched in one forward pass against the
    /// kept sequence (looking ahead at most [`LOOKAHEAD`] positions, else searched in
    /// its column); `None` if a pair is outside the kept structure.
    fn match_slots(&self, a: NewtonEntries) -> Option<Vec<usize>> {
        if self.size != a.size() {
            return None;
        }
        let mut out = Vec::with_capacity(a.len());
        let mut p = 0;
        for (i, j, _) in a.iter() {
            let end = (p + LOOKAHEAD).min(self.index.len());
            match self.index[p.min(end)..end]
                .iter()
                .position(|&x| x == (i, j))
            {
                Some(d) => {
                    out.push(self.slots[p + d]);
                    p += d + 1;
                }
                None => out.push(self.slot(i, j)?),
            }
        }
        Some(out)
    }

    /// `a` (duplicates summed in list order) on the kept structure, grown first if
    /// `a` has a pair outside it, and per stored position the largest absolute
    /// summand (for the equilibration of the raw summands, [`factor`]).
    pub(super) fn gather(&mut self, a: NewtonEntries) -> (SparseColMat<usize, f64>, Vec<f64>) {
        let slots = match self.match_slots(a) {
            Some(s) => s,
            None => {
                self.grow(a);
                self.match_slots(a)
                    .expect("every pair is in the grown structure")
            }
        };
        let mut val = vec![0.0; self.row_idx.len()];
        let mut peak = vec![0.0_f64; self.row_idx.len()];
        for (&k, (_, _, v)) in slots.iter().zip(a.iter()) {
            val[k] += v;
            peak[k] = peak[k].max(v.abs());
        }
        if slots.len() >= self.slots.len() {
            self.index = a.iter().map(|(i, j, _)| (i, j)).collect();
            self.slots = slots;
        }
        let symbolic = SymbolicSparseColMat::new_checked(
            self.size,
            self.size,
            self.col_ptr.clone(),
            None,
            self.row_idx.clone(),
        );
        (SparseColMat::new(symbolic, val), peak)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn list(n: usize, entries: &[(usize, usize, f64)]) -> Triplets {
        let mut t = Triplets::new(n, 12);
        t.entries.extend_from_slice(entries);
        t
    }

    /// `[K Cqᵀ; Cq 0]` summed by `to_sparse`, dense.
    fn reference(k: &Triplets, cq: &Triplets) -> faer::Mat<f64> {
        let mut a = Triplets::new(12 + cq.nrows, 12 + cq.nrows);
        a.entries.extend_from_slice(&k.entries);
        for &(i, j, v) in &cq.entries {
            a.push(12 + i, j, v);
            a.push(j, 12 + i, v);
        }
        a.to_sparse().to_dense()
    }

    /// The kept structure gathers the summed values of `to_sparse`, holds the 6 × 6
    /// body blocks of the pairs it has seen (a pair absent, zero, at a later
    /// iteration stays an explicit zero), matches a list with left-out entries
    /// against the kept sequence, and grows only for a pair of a new block.
    #[test]
    fn pattern_gathers_summed_values_and_grows_for_new_blocks() {
        let cq = list(1, &[(0, 2, 1.0)]);
        let first = list(
            12,
            &[
                (0, 0, 2.0),
                (1, 0, -1.0),
                (0, 0, 0.5),
                (3, 3, 4.0),
                (2, 1, 1.0),
            ],
        );
        let at = |k| NewtonEntries {
            k,
            cq: &cq,
            n: 12,
            hub: 0,
        };
        let mut p = NewtonPattern::default();
        let (g, peak) = p.gather(at(&first));
        assert_eq!(g.to_dense(), reference(&first, &cq));
        // column 0 holds (0, 0) = 2 + 0.5 (largest summand 2) and (1, 0) = −1
        assert_eq!((g.val()[0], peak[0], peak[1]), (2.5, 2.0, 1.0));
        // body block (0, 0), the multiplier row and column over body 0
        assert_eq!((p.grown, g.compute_nnz()), (1, 36 + 12));
        // pairs missing (zero): same structure, explicit zeros; a pair of the block
        // not pushed before: no growth either
        let second = list(12, &[(0, 0, 1.0), (4, 5, 4.0), (2, 1, 1.0)]);
        let g = p.gather(at(&second)).0;
        assert_eq!((p.grown, g.compute_nnz()), (1, 48));
        assert_eq!(g.to_dense(), reference(&second, &cq));
        // a pair of a new block (rows of body 1, columns of body 0): the union, with
        // the hub's (body 0) block row and column over body 1
        let third = list(12, &[(7, 2, 3.0), (0, 0, 1.0)]);
        let g = p.gather(at(&third)).0;
        assert_eq!((p.grown, g.compute_nnz()), (2, 48 + 2 * 36));
        assert_eq!(g.to_dense(), reference(&third, &cq));
        // the first list again: matched, the same values
        let g = p.gather(at(&first)).0;
        assert_eq!(p.grown, 2);
        assert_eq!(g.to_dense(), reference(&first, &cq));
    }

    /// One jump right after a new smallest residual is not divergence, growth over
    /// two steps is.
    #[test]
    fn divergence_needs_growth_over_two_steps() {
        use super::super::diverges;
        // the stiff-axial pattern of the NREL 5-MW blade at rated speed
        assert!(!diverges(&[1.0, 6.5e3, 6.7e-2], 1.9e2));
        // growth after growth (a flexible blade under the full follower load)
        assert!(diverges(&[1.0, 2.0e3], 1.1e7));
        assert!(!diverges(&[1.0], 1e9));
        assert!(!diverges(&[1.0, 0.5], 0.9));
    }
}
