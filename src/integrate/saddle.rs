//! The factored saddle-point matrix of a Newton step,
//!
//! ```text
//! ┌ S   (C_qB)ᵀ ┐ ┌ δq ┐     ┌ r ┐
//! └ C_qB   0    ┘ └ δγ ┘ = − └ c ┘
//! ```
//!
//! equilibrated by powers of two (Ruiz) before the sparse LU of
//! [`crate::linalg::sparse_lu::SparseLu`]. The equilibration is what scales the multipliers
//! of the index-3 system: without it the condition number grows like h⁻⁴ (the
//! mass block carries 1/h², the constraint block 1).
//!
//! A factorization is reused over many steps (modified Newton). In floating-frame
//! coordinates every block is expressed in the hub frame or in body frames — and
//! the joints to ground turn with the hub ([`super::Equations::rebase_revolutes`]) —
//! except the hub's translation, which is inertial: turning the whole rotor by Q
//! about any axis changes `S` to `T S Tᵀ` and `C_qB` to `C_qB Tᵀ`, T = Q on the hub
//! translation and the identity elsewhere. [`Saddle::solve_turned`] therefore solves
//! the frozen system with the hub-translation rows of the residual turned back by Qᵀ
//! and the solution's hub translation turned by Q, Q = R_H(now) R_H(factored)ᵀ.
//!
//! Every refactorization of one run has the same sparsity (the same model and
//! joints): [`Saddle::factor_reusing`] keeps the symbolic analysis of the sparse LU
//! (ordering, elimination structure) across them, the same factors bitwise
//! ([`SparseLu::new_reusing`]).

use crate::linalg::sparse_lu::{SparseLu, SymbolicReuse};
use crate::linalg::Triplets;
use nalgebra::{Matrix3, Vector3};

/// A factorization kept across Newton iterations and steps (modified Newton).
pub struct Saddle {
    /// Hub orientation at the factorization and the hub's first DOF.
    hub_rot: Matrix3<f64>,
    hub: usize,
    n: usize,
    m: usize,
    dr: Vec<f64>,
    dc: Vec<f64>,
    lu: SparseLu<f64>,
}

impl Saddle {
    /// Factors `[s Bᵀ; B 0]` assembled with the hub (first DOF `6·hub`) at
    /// orientation `hub_rot`; `None` if the matrix is singular or non-finite.
    /// `reuse` keeps the symbolic analysis between the factorizations of a run.
    pub fn factor_at(
        s: &Triplets,
        b: &Triplets,
        hub: usize,
        hub_rot: Matrix3<f64>,
        reuse: &mut SymbolicReuse,
    ) -> Option<Self> {
        let mut f = Self::factor_reusing(s, b, reuse)?;
        f.hub = 6 * hub;
        f.hub_rot = hub_rot;
        Some(f)
    }

    /// `solve` for the rotor turned to hub orientation `hub_rot` (module docs).
    pub fn solve_turned(
        &self,
        r: &[f64],
        c: &[f64],
        hub_rot: &Matrix3<f64>,
    ) -> (Vec<f64>, Vec<f64>) {
        let q = hub_rot * self.hub_rot.transpose();
        let h = self.hub;
        let mut rt = r.to_vec();
        let back = q.transpose() * Vector3::new(r[h], r[h + 1], r[h + 2]);
        rt[h..h + 3].copy_from_slice(back.as_slice());
        let (mut x, g) = self.solve(&rt, c);
        let fwd = q * Vector3::new(x[h], x[h + 1], x[h + 2]);
        x[h..h + 3].copy_from_slice(fwd.as_slice());
        (x, g)
    }

    /// Factors `[s Bᵀ; B 0]`; `None` if the matrix is singular or non-finite.
    pub fn factor(s: &Triplets, b: &Triplets) -> Option<Self> {
        Self::factor_reusing(s, b, &mut SymbolicReuse::default())
    }

    /// [`Saddle::factor`] with the symbolic analysis kept in `reuse` (the same
    /// factors, bitwise; module docs).
    pub fn factor_reusing(s: &Triplets, b: &Triplets, reuse: &mut SymbolicReuse) -> Option<Self> {
        let n = s.nrows;
        let m = b.nrows;
        let mut a = Triplets::new(n + m, n + m);
        a.entries.reserve(s.entries.len() + 2 * b.entries.len());
        a.entries.extend(s.entries.iter().copied());
        for &(i, j, v) in &b.entries {
            a.push(n + i, j, v);
            a.push(j, n + i, v);
        }
        if !a.entries.iter().all(|e| e.2.is_finite()) {
            return None;
        }
        let (dr, dc) = a.ruiz(&Triplets::new(n + m, n + m), 8);
        let sp = a.scaled(&dr, &dc).to_sparse();
        let lu = SparseLu::new_reusing(sp.as_ref(), reuse).ok()?;
        let out = Self {
            hub_rot: Matrix3::identity(),
            hub: 0,
            n,
            m,
            dr,
            dc,
            lu,
        };
        // a structurally regular but numerically singular matrix shows up as a
        // non-finite solution of a generic right-hand side
        let probe: Vec<f64> = (0..n + m).map(|i| 1.0 + (i % 7) as f64 * 0.1).collect();
        let (x, g) = out.solve(&probe[..n], &probe[n..]);
        if x.iter().chain(&g).all(|v| v.is_finite()) {
            Some(out)
        } else {
            None
        }
    }

    /// Solves for `(δq, δγ)` with right-hand side `−(r, c)`.
    pub fn solve(&self, r: &[f64], c: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let (n, m) = (self.n, self.m);
        let mut y: Vec<f64> = r
            .iter()
            .chain(c)
            .zip(&self.dr)
            .map(|(v, d)| -v * d)
            .collect();
        self.lu
            .solve_in_place(faer::MatMut::from_column_major_slice_mut(&mut y, n + m, 1));
        y.iter_mut().zip(&self.dc).for_each(|(v, d)| *v *= d);
        let g = y.split_off(n);
        (y, g)
    }
}
