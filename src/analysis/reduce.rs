//! Stage 4, the reduced system the eigensolver sees: the known zero of a rigid
//! rotation that is a symmetry of the linearization deflated
//! ([`crate::transform::rotation_symmetry`]), then, for the block-wise dense solver,
//! the Multi-Blade Coordinates (Sec. 2.4, [`crate::transform::mbc`]). [`Reduced`]
//! owns what it takes to map eigenvectors back.

use super::{free_hub_dofs, AnalysisOptions};
use crate::eigen::sparse::Solver;
use crate::linearize::Terms;
use crate::model::Model;
use crate::operating_point::OperatingPoint;
use crate::system::SecondOrder;
use crate::transform::mbc::{Harmonic, Mbc, MbcError};
use crate::transform::rotation_symmetry::{deflate, undo, RotationSymmetry};
use faer::c64;

/// The second-order system to solve and the bookkeeping of how it was reached.
#[derive(Clone, Debug)]
pub struct Reduced {
    /// The system to solve: deflated if a rigid rotation was, in MBC coordinates if
    /// `harmonics` is set.
    pub system: SecondOrder,
    /// The same system before the deflation, in the same coordinates (`None`:
    /// nothing was deflated, `system` is it).
    pub undeflated: Option<SecondOrder>,
    /// The deflation's coordinate changes `(w, p)`, `T = I + (w − e_p) e_pᵀ`, in the
    /// coordinates of `system` (the undo map of [`Reduced::restore`]).
    pub changes: Vec<(Vec<f64>, usize)>,
    /// Coordinates of `system` whose zero eigenvalue is known (the deflated cyclic
    /// coordinates).
    pub cyclic: Vec<usize>,
    /// Coordinates of `system` of the hub DOFs the root joint leaves free.
    pub hub_free: Vec<usize>,
    /// Harmonic of each coordinate of `system` when MBC was applied.
    pub harmonics: Option<Vec<Harmonic>>,
    /// Rotors: the measured symmetry along the rigid rotation about each free hub
    /// axis (X first), and whether its zero was deflated.
    pub symmetry: Vec<RotationSymmetry>,
}

impl Reduced {
    /// The system as linearized, before the deflation (coordinates of `system`).
    pub fn solved(self) -> SecondOrder {
        self.undeflated.unwrap_or(self.system)
    }

    /// Maps an eigenvector of `system` back to the coordinates of the undeflated
    /// system and normalizes it to unit 2-norm (vectors of another length, e.g. none
    /// computed, are left as they are).
    pub fn restore(&self, v: &mut [c64]) {
        if v.len() != self.system.n() {
            return;
        }
        undo(&self.changes, v);
        let nv = v.iter().map(|x| x.norm_sqr()).sum::<f64>().sqrt();
        if nv > 0.0 {
            v.iter_mut().for_each(|x| *x /= nv);
        }
    }
}

/// Stage 4a, rotation deflation. Input: the linearized system `so` of `model` at
/// `op` and its named stiffness terms. Output: [`Reduced`] in physical
/// floating-frame coordinates, with the rigid rotations about the free hub axes
/// checked for being null vectors (`K φ = 0`, `C_q φ = 0`) and, where they are and
/// `opts.rotation_deflation` allows, their known zero deflated.
pub fn deflate_rotations(
    model: &Model,
    op: &OperatingPoint,
    terms: &Terms,
    so: SecondOrder,
    opts: &AnalysisOptions,
) -> Reduced {
    let hub_free = free_hub_dofs(model);
    let mut r = Reduced {
        system: so,
        undeflated: None,
        changes: vec![],
        cyclic: vec![],
        hub_free,
        harmonics: None,
        symmetry: vec![],
    };
    if model.dof_count() == 0 {
        return r;
    }
    let t = terms;
    let parts = [&t.km, &t.kg, &t.ksm, &t.ki, &t.kc, &t.kf, &t.ks];
    let d = deflate(
        model,
        op,
        &r.system,
        &parts,
        opts.rotation_deflation,
        &r.hub_free,
    );
    if let Some(x) = d.system {
        r.undeflated = Some(std::mem::replace(&mut r.system, x));
        r.cyclic = d.changes.iter().map(|c| c.1).collect();
        r.changes = d.changes;
    }
    r.symmetry = d.checks;
    r
}

/// Whether [`mbc_coordinates`] transforms: rotors with N ≥ 3 and blade frames, with
/// the block-wise dense solver. MBC is a similarity (same spectrum) that only serves
/// that solver and the sparse lowest-modes solver (a modes request,
/// [`AnalysisOptions::modes`]); the free-rotation-only Krylov–Schur works on the
/// physical pencil, which has half the nonzeros.
pub fn uses_mbc(model: &Model, opts: &AnalysisOptions) -> bool {
    opts.mbc
        && (opts.solver == Solver::Dense
            || (opts.solver == Solver::KrylovSchur && opts.modes.is_some()))
        && model.blade_count >= 3
        && opts.linearize.blade_frames
}

/// Stage 4b, coordinates. Input: the (deflated) physical system. Output: the same in
/// Multi-Blade Coordinates (Sec. 2.4: collective, cyclic and differential blade
/// coordinates, an orthogonal congruence) with every index of the bookkeeping mapped,
/// when [`uses_mbc`]; else unchanged.
pub fn mbc_coordinates(
    model: &Model,
    op: &OperatingPoint,
    mut r: Reduced,
    opts: &AnalysisOptions,
) -> Result<Reduced, MbcError> {
    if !uses_mbc(model, opts) {
        return Ok(r);
    }
    let mbc = Mbc::new(model, &op.constraints)?;
    r.system = mbc.transform(&r.system);
    r.undeflated = r.undeflated.map(|u| mbc.transform(&u));
    for (w, p) in r.changes.iter_mut() {
        *w = mbc.dofs.to_mbc(w);
        *p = mbc
            .dofs
            .non_blade_coordinate(*p)
            .expect("hub DOFs are non-blade coordinates");
    }
    r.harmonics = Some(mbc.dofs.harmonic.clone());
    r.cyclic = r
        .cyclic
        .iter()
        .filter_map(|&c| mbc.dofs.non_blade_coordinate(c))
        .collect();
    r.hub_free = r
        .hub_free
        .iter()
        .filter_map(|&d| mbc.dofs.non_blade_coordinate(d))
        .collect();
    Ok(r)
}
