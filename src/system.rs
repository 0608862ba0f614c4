//! The linearized DAE (Eq. 10) and its descriptor pencil (Eq. 12).
//!
//! ```text
//! M z̈ + R ż + K z + C_qᵀ γ = 0,   C_q z = 0
//!
//! y = [z; ż; γ],   E y' = A y,
//!     ┌ I  0  0 ┐        ┌  0   I   0  ┐
//! E = │ 0  M  0 │,   A = │ −K  −R  −C_qᵀ│
//!     └ 0  0  0 ┘        └ −C_q  0   0  ┘
//! ```

use crate::linalg::Triplets;

/// Second-order form of the linearized DAE (n structural DOFs, m multipliers).
#[derive(Clone, Debug)]
pub struct SecondOrder {
    pub mass: Triplets,
    pub damping: Triplets,
    pub stiffness: Triplets,
    /// Constraint Jacobian (m × n).
    pub cq: Triplets,
}

impl SecondOrder {
    pub fn n(&self) -> usize {
        self.mass.nrows
    }
    pub fn m(&self) -> usize {
        self.cq.nrows
    }

    /// The descriptor pencil `(A, E)` of Eq. (12), size `2n + m`.
    pub fn descriptor(&self) -> (Triplets, Triplets) {
        let n = self.n();
        let m = self.m();
        let size = 2 * n + m;
        let mut a = Triplets::new(size, size);
        let mut e = Triplets::new(size, size);
        for i in 0..n {
            a.push(i, n + i, 1.0);
            e.push(i, i, 1.0);
        }
        for &(r, c, v) in &self.mass.entries {
            e.push(n + r, n + c, v);
        }
        for &(r, c, v) in &self.stiffness.entries {
            a.push(n + r, c, -v);
        }
        for &(r, c, v) in &self.damping.entries {
            a.push(n + r, n + c, -v);
        }
        for &(r, c, v) in &self.cq.entries {
            a.push(n + c, 2 * n + r, -v);
            a.push(2 * n + r, c, -v);
        }
        (a, e)
    }

    /// The same system in the coordinates `z = T w`, `T = I + (φ − e_p) e_pᵀ` (column
    /// p of the identity replaced by φ; requires φ_p ≠ 0): `X' = TᵀXT` for M, R, K and
    /// `C_q' = C_q T`. A congruence, so the spectrum is unchanged; `w_p` is the
    /// amplitude of the mode φ. If `Kφ = 0` and `C_qφ = 0` (a symmetry), column p of
    /// K' and C_q' vanishes and `w_p` is a cyclic coordinate.
    pub fn with_mode_coordinate(&self, phi: &[f64], p: usize) -> SecondOrder {
        let n = self.n();
        assert_eq!(phi.len(), n, "mode length");
        // nonzeros of row r of T: (r, r, 1) for r ≠ p, and (r, p, φ_r)
        let t_row = |r: usize| -> [(usize, f64); 2] {
            if r == p {
                [(p, phi[p]), (usize::MAX, 0.0)]
            } else {
                [(r, 1.0), (p, phi[r])]
            }
        };
        let congruence = |x: &Triplets| {
            let mut o = Triplets::new(n, n);
            for &(r, c, v) in &x.entries {
                for (a, ta) in t_row(r) {
                    for (b, tb) in t_row(c) {
                        if a != usize::MAX && b != usize::MAX && ta != 0.0 && tb != 0.0 {
                            o.push(a, b, ta * v * tb);
                        }
                    }
                }
            }
            o.compressed()
        };
        let mut cq = Triplets::new(self.m(), n);
        for &(r, c, v) in &self.cq.entries {
            for (b, tb) in t_row(c) {
                if b != usize::MAX && tb != 0.0 {
                    cq.push(r, b, v * tb);
                }
            }
        }
        SecondOrder {
            mass: congruence(&self.mass),
            damping: congruence(&self.damping),
            stiffness: congruence(&self.stiffness),
            cq: cq.compressed(),
        }
    }

    /// 1-norms of column `p` of K and of C_q.
    pub fn column_norms(&self, p: usize) -> (f64, f64) {
        let col = |t: &Triplets| {
            t.compressed()
                .entries
                .iter()
                .filter(|e| e.1 == p)
                .map(|e| e.2.abs())
                .sum::<f64>()
        };
        (col(&self.stiffness), col(&self.cq))
    }

    /// Sets column `p` of K and of C_q to exactly zero (deflation of a known null
    /// vector once [`SecondOrder::column_norms`] has been checked).
    pub fn drop_columns(&mut self, p: usize) {
        self.stiffness.entries.retain(|e| e.1 != p);
        self.cq.entries.retain(|e| e.1 != p);
    }

    /// The subsystem on structural DOFs `dofs` and multiplier rows `rows`.
    pub fn subsystem(&self, dofs: &[usize], rows: &[usize]) -> SecondOrder {
        let mut dmap = vec![usize::MAX; self.n()];
        for (i, &d) in dofs.iter().enumerate() {
            dmap[d] = i;
        }
        let mut rmap = vec![usize::MAX; self.m()];
        for (i, &r) in rows.iter().enumerate() {
            rmap[r] = i;
        }
        let pick = |t: &Triplets, rm: &[usize], nr: usize| {
            let mut o = Triplets::new(nr, dofs.len());
            for &(r, c, v) in &t.entries {
                if rm[r] != usize::MAX && dmap[c] != usize::MAX {
                    o.push(rm[r], dmap[c], v);
                }
            }
            o
        };
        SecondOrder {
            mass: pick(&self.mass, &dmap, dofs.len()),
            damping: pick(&self.damping, &dmap, dofs.len()),
            stiffness: pick(&self.stiffness, &dmap, dofs.len()),
            cq: pick(&self.cq, &rmap, rows.len()),
        }
    }

    /// Independent subsystems: connected components of the coupling graph of
    /// M, R, K and C_q (entries below `rel_tol` × the matrix's largest entry are
    /// treated as zero). Returns `(dofs, rows)` per component, sorted.
    pub fn components(&self, rel_tol: f64) -> Vec<(Vec<usize>, Vec<usize>)> {
        let n = self.n();
        let m = self.m();
        let mut parent: Vec<usize> = (0..n + m).collect();
        fn find(p: &mut [usize], i: usize) -> usize {
            let mut r = i;
            while p[r] != r {
                p[r] = p[p[r]];
                r = p[r];
            }
            r
        }
        let union = |p: &mut Vec<usize>, a: usize, b: usize| {
            let (ra, rb) = (find(p, a), find(p, b));
            if ra != rb {
                p[ra.max(rb)] = ra.min(rb);
            }
        };
        for (t, is_cq) in [
            (&self.mass, false),
            (&self.damping, false),
            (&self.stiffness, false),
            (&self.cq, true),
        ] {
            let c = t.compressed();
            let mx = c.entries.iter().fold(0.0_f64, |m, e| m.max(e.2.abs()));
            let tol = rel_tol * mx;
            for &(i, j, v) in &c.entries {
                if v.abs() > tol {
                    if is_cq {
                        union(&mut parent, n + i, j);
                    } else {
                        union(&mut parent, i, j);
                    }
                }
            }
        }
        let mut groups: std::collections::BTreeMap<usize, (Vec<usize>, Vec<usize>)> =
            Default::default();
        for i in 0..n + m {
            let r = find(&mut parent, i);
            let g = groups.entry(r).or_default();
            if i < n {
                g.0.push(i);
            } else {
                g.1.push(i - n);
            }
        }
        groups.into_values().collect()
    }

    /// The block of this system on structural DOFs `dofs` (sorted) and multiplier
    /// rows `rows`, with the coordinates `coords` of the whole system that lie in it
    /// as block-local indices (in the order of `coords`).
    pub fn block(&self, dofs: Vec<usize>, rows: &[usize], coords: &[usize]) -> Block {
        let local = coords
            .iter()
            .filter_map(|c| dofs.iter().position(|d| d == c))
            .collect();
        Block {
            system: self.subsystem(&dofs, rows),
            dofs,
            local,
        }
    }

    /// Every independent block ([`SecondOrder::components`] at `rel_tol`), with
    /// `coords` mapped as in [`SecondOrder::block`].
    pub fn blocks(&self, rel_tol: f64, coords: &[usize]) -> Vec<Block> {
        self.components(rel_tol)
            .into_iter()
            .map(|(dofs, rows)| self.block(dofs, &rows, coords))
            .collect()
    }
}

/// A block of a [`SecondOrder`]: its subsystem and where it sits in the whole.
#[derive(Clone, Debug)]
pub struct Block {
    /// The block's structural DOFs, indices into the whole system.
    pub dofs: Vec<usize>,
    /// The subsystem on those DOFs and the block's multiplier rows.
    pub system: SecondOrder,
    /// The coordinates given to [`SecondOrder::block`] that lie in the block,
    /// block-local.
    pub local: Vec<usize>,
}

impl Block {
    /// A block-local vector spread onto the whole system's `n` structural DOFs
    /// (zero elsewhere).
    pub fn scatter<T: Copy + Default>(&self, v: &[T], n: usize) -> Vec<T> {
        let mut full = vec![T::default(); n];
        for (i, &d) in self.dofs.iter().enumerate() {
            full[d] = v[i];
        }
        full
    }
}
