//! The Multi-Blade Coordinate transformation (Sec. 2.4) for any N ≥ 3 blades, on the
//! structural coordinates and on the Lagrange multipliers.
//!
//! Blade quantity `q_i` (blade i at azimuth `ψ_i = 2π i/N`, same local index ℓ on every
//! blade) is written in multi-blade coordinates as
//!
//! ```text
//! q_i = b₀ q_0 + Σ_{k=1}^{⌊(N−1)/2⌋} (b_kc(ψ_i) q_kc + b_ks(ψ_i) q_ks) + [b_d(i) q_d  if N even]
//! b₀ = 1/√N,  b_kc = √(2/N) cos kψ_i,  b_ks = √(2/N) sin kψ_i,  b_d = (−1)^i/√N
//! ```
//! (collective, cosine/sine cyclic pairs, differential). The normalization makes the
//! N×N matrix orthogonal, so `q = T q_mbc` gives `Xᵀ = TᵀXT` congruences that are
//! similarities: spectra are unchanged, and for an isotropic rotor the harmonics
//! decouple. Non-blade coordinates (hub, ground joint multipliers) pass through.
//!
//! Frame of the spectra: the blade coordinates are already expressed in their
//! rotating blade frames H_i and the azimuths here are the constant offsets ψ_i, so
//! the transformation is time-invariant and introduces no Ω-dependent terms; every
//! spectrum of this crate is that of the rotor in its rotating hub frame H
//! (velocity-level rotations, Eq. 12). Cyclic modes seen from the ground would be
//! shifted by ±kΩ; the free rotation mode (collective) is the same in both.

use crate::dynamics::constraint::Constraints;
use crate::linalg::Triplets;
use crate::model::Model;
use crate::system::SecondOrder;

/// A multi-blade coordinate's harmonic.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Harmonic {
    /// A coordinate that belongs to no blade (hub, root joint).
    NonBlade,
    Collective,
    Cosine(usize),
    Sine(usize),
    Differential,
}

impl Harmonic {
    pub fn label(&self) -> String {
        match self {
            Harmonic::NonBlade => "hub".into(),
            Harmonic::Collective => "collective".into(),
            Harmonic::Cosine(k) => format!("cyclic {k}c"),
            Harmonic::Sine(k) => format!("cyclic {k}s"),
            Harmonic::Differential => "differential".into(),
        }
    }
}

/// Errors building the transformation.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum MbcError {
    #[error("MBC needs N ≥ 3 blades, got {0}")]
    TooFewBlades(usize),
    #[error("blades are not alike: blade {blade} has {got} {what}, blade 1 has {expected}")]
    Anisotropic {
        blade: usize,
        what: &'static str,
        got: usize,
        expected: usize,
    },
}

/// The harmonics of an N-bladed rotor, in MBC coordinate order.
pub fn harmonics(n: usize) -> Vec<Harmonic> {
    let mut h = vec![Harmonic::Collective];
    for k in 1..=(n - 1) / 2 {
        h.push(Harmonic::Cosine(k));
        h.push(Harmonic::Sine(k));
    }
    if n.is_multiple_of(2) {
        h.push(Harmonic::Differential);
    }
    h
}

/// Coefficient `b_h(ψ_i)` of harmonic `h` on blade `i` of `n`.
pub fn coefficient(h: Harmonic, i: usize, n: usize) -> f64 {
    let nf = n as f64;
    let psi = 2.0 * std::f64::consts::PI * i as f64 / nf;
    match h {
        Harmonic::NonBlade => 1.0,
        Harmonic::Collective => 1.0 / nf.sqrt(),
        Harmonic::Cosine(k) => (2.0 / nf).sqrt() * (k as f64 * psi).cos(),
        Harmonic::Sine(k) => (2.0 / nf).sqrt() * (k as f64 * psi).sin(),
        Harmonic::Differential => (if i.is_multiple_of(2) { 1.0 } else { -1.0 }) / nf.sqrt(),
    }
}

/// An orthogonal transformation `x_phys = T x_mbc` on one index space.
#[derive(Clone, Debug)]
pub struct IndexTransform {
    pub t: Triplets,
    /// Harmonic of each MBC coordinate.
    pub harmonic: Vec<Harmonic>,
}

impl IndexTransform {
    /// `groups[i]` = physical indices of blade i in local order; `free` = non-blade indices.
    fn build(size: usize, n: usize, free: &[usize], groups: &[Vec<usize>]) -> Self {
        let mut t = Triplets::new(size, size);
        let mut harmonic = vec![];
        let mut col = 0;
        for &f in free {
            t.push(f, col, 1.0);
            harmonic.push(Harmonic::NonBlade);
            col += 1;
        }
        let per = groups.first().map(|g| g.len()).unwrap_or(0);
        for h in harmonics(n) {
            for l in 0..per {
                for (i, g) in groups.iter().enumerate() {
                    t.push(g[l], col, coefficient(h, i, n));
                }
                harmonic.push(h);
                col += 1;
            }
        }
        debug_assert_eq!(col, size);
        Self { t, harmonic }
    }

    /// The MBC coordinate of a non-blade physical index (they map one to one).
    pub fn non_blade_coordinate(&self, phys: usize) -> Option<usize> {
        self.t
            .entries
            .iter()
            .find(|&&(r, c, _)| r == phys && self.harmonic[c] == Harmonic::NonBlade)
            .map(|e| e.1)
    }

    pub fn to_mbc(&self, x: &[f64]) -> Vec<f64> {
        self.t.transpose().mul_vec(x)
    }
    pub fn to_physical(&self, x: &[f64]) -> Vec<f64> {
        self.t.mul_vec(x)
    }
}

/// The MBC transformation of a rotor model: structural DOFs and multipliers.
#[derive(Clone, Debug)]
pub struct Mbc {
    pub blades: usize,
    pub dofs: IndexTransform,
    pub multipliers: IndexTransform,
}

impl Mbc {
    pub fn new(model: &Model, cons: &Constraints) -> Result<Self, MbcError> {
        let n = model.blade_count;
        let (free, groups) = dof_groups(model)?;
        let (rfree, rgroups) = multiplier_groups(model, cons)?;
        let dofs = IndexTransform::build(model.dof_count(), n, &free, &groups);
        let multipliers = IndexTransform::build(cons.count, n, &rfree, &rgroups);
        Ok(Self {
            blades: n,
            dofs,
            multipliers,
        })
    }

    /// `(TᵀMT, TᵀRT, TᵀKT, T_γᵀ C_q T)`, computed on triplets: `T` has at most N
    /// entries per row, so the cost is O(nnz · N²) and nothing dense is formed.
    pub fn transform(&self, p: &SecondOrder) -> SecondOrder {
        let rows_t = rows_of(&self.dofs.t);
        let rows_g = rows_of(&self.multipliers.t);
        let cong = |x: &Triplets, left: &[Vec<(usize, f64)>]| {
            let mut out = Triplets::new(x.nrows, x.ncols);
            for &(r, c, v) in &x.entries {
                for &(i, a) in &left[r] {
                    for &(j, b) in &rows_t[c] {
                        out.push(i, j, a * v * b);
                    }
                }
            }
            out
        };
        SecondOrder {
            mass: cong(&p.mass, &rows_t),
            damping: cong(&p.damping, &rows_t),
            stiffness: cong(&p.stiffness, &rows_t),
            cq: cong(&p.cq, &rows_g),
        }
    }
}

/// The structural DOFs of a rotor model: the non-blade ones and, per blade, its own
/// in local order (every blade alike).
fn dof_groups(model: &Model) -> Result<(Vec<usize>, Vec<Vec<usize>>), MbcError> {
    let n = model.blade_count;
    if n < 3 {
        return Err(MbcError::TooFewBlades(n));
    }
    let mut free = vec![];
    let mut groups: Vec<Vec<usize>> = vec![vec![]; n];
    for (k, b) in model.bodies.iter().enumerate() {
        match b.blade {
            Some(i) => groups[i].extend(6 * k..6 * k + 6),
            None => free.extend(6 * k..6 * k + 6),
        }
    }
    alike(&groups, "DOFs")?;
    Ok((free, groups))
}

/// The constraint rows (multipliers) of a rotor model, grouped like [`dof_groups`].
fn multiplier_groups(
    model: &Model,
    cons: &Constraints,
) -> Result<(Vec<usize>, Vec<Vec<usize>>), MbcError> {
    let mut rfree = vec![];
    let mut rgroups: Vec<Vec<usize>> = vec![vec![]; model.blade_count];
    for aj in &cons.list {
        let blades: Vec<Option<usize>> = Constraints::bodies(&aj.joint)
            .into_iter()
            .filter(|&k| k != model.hub)
            .map(|k| model.bodies[k].blade)
            .collect();
        let rows = aj.offset..aj.offset + aj.mask.count();
        match blades.first() {
            Some(Some(i)) if blades.iter().all(|b| *b == Some(*i)) => rgroups[*i].extend(rows),
            _ => rfree.extend(rows),
        }
    }
    alike(&rgroups, "constraint rows")?;
    Ok((rfree, rgroups))
}

fn alike(groups: &[Vec<usize>], what: &'static str) -> Result<(), MbcError> {
    for (i, g) in groups.iter().enumerate() {
        if g.len() != groups[0].len() {
            return Err(MbcError::Anisotropic {
                blade: i + 1,
                what,
                got: g.len(),
                expected: groups[0].len(),
            });
        }
    }
    Ok(())
}

/// `Tᵀz` of the structural DOFs' MBC transformation for complex vectors, without
/// forming `T` (it has N entries per blade DOF, N²·(DOFs per blade) in all: 1.2 GB
/// for 1000 blades of 48 DOFs, issue 13). The sums are those of `Tᵀz` on
/// triplets, in the same order, so the results are bitwise the same.
#[derive(Clone, Debug)]
pub struct DofMbc {
    /// Harmonic of each MBC coordinate.
    pub harmonic: Vec<Harmonic>,
    free: Vec<usize>,
    groups: Vec<Vec<usize>>,
    /// `coef[h·N + i]` = [`coefficient`] of harmonic h on blade i.
    coef: Vec<f64>,
}

impl DofMbc {
    /// As [`Mbc::new`] (the same checks), for the DOFs only.
    pub fn new(model: &Model, cons: &Constraints) -> Result<Self, MbcError> {
        let n = model.blade_count;
        let (free, groups) = dof_groups(model)?;
        multiplier_groups(model, cons)?;
        let hs = harmonics(n);
        let per = groups.first().map_or(0, |g| g.len());
        let mut harmonic = vec![Harmonic::NonBlade; free.len()];
        for &h in &hs {
            harmonic.extend(std::iter::repeat_n(h, per));
        }
        let coef = hs
            .iter()
            .flat_map(|&h| (0..n).map(move |i| coefficient(h, i, n)))
            .collect();
        Ok(Self {
            harmonic,
            free,
            groups,
            coef,
        })
    }

    /// Number of MBC coordinates (= physical DOFs).
    pub fn len(&self) -> usize {
        self.harmonic.len()
    }

    /// Whether there are no coordinates.
    pub fn is_empty(&self) -> bool {
        self.harmonic.is_empty()
    }

    /// `T y` (MBC → physical coordinates), without forming `T`.
    pub fn to_physical_c(&self, y: &[faer::c64]) -> Vec<faer::c64> {
        let zero = faer::c64::new(0.0, 0.0);
        let n = self.groups.len();
        let per = self.groups.first().map_or(0, |g| g.len());
        let nf = self.free.len();
        let mut z = vec![zero; self.harmonic.len()];
        for (j, &f) in self.free.iter().enumerate() {
            z[f] = y[j];
        }
        for h in 0..self.coef.len() / n.max(1) {
            for l in 0..per {
                let yh = y[nf + h * per + l];
                for (i, g) in self.groups.iter().enumerate() {
                    z[g[l]] += yh * self.coef[h * n + i];
                }
            }
        }
        z
    }

    /// `Tᵀz` (physical → MBC coordinates).
    pub fn to_mbc_c(&self, z: &[faer::c64]) -> Vec<faer::c64> {
        let zero = faer::c64::new(0.0, 0.0);
        let n = self.groups.len();
        let per = self.groups.first().map_or(0, |g| g.len());
        let mut y: Vec<faer::c64> = self.free.iter().map(|&f| zero + z[f] * 1.0).collect();
        for h in 0..self.coef.len() / n.max(1) {
            for l in 0..per {
                let mut s = zero;
                for (i, g) in self.groups.iter().enumerate() {
                    s += z[g[l]] * self.coef[h * n + i];
                }
                y.push(s);
            }
        }
        y
    }
}

/// The entries of each row of `t`: `rows[r] = [(column, value)]`.
fn rows_of(t: &Triplets) -> Vec<Vec<(usize, f64)>> {
    let mut rows = vec![vec![]; t.nrows];
    for &(r, c, v) in &t.entries {
        rows[r].push((c, v));
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basis_is_orthogonal_for_three_to_six_blades() {
        for n in 3..=6 {
            let hs = harmonics(n);
            assert_eq!(hs.len(), n);
            for a in &hs {
                for b in &hs {
                    let dot: f64 = (0..n)
                        .map(|i| coefficient(*a, i, n) * coefficient(*b, i, n))
                        .sum();
                    let expect = if a == b { 1.0 } else { 0.0 };
                    assert!((dot - expect).abs() < 1e-14, "n={n} {a:?} {b:?} {dot}");
                }
            }
        }
    }
}
