//! The temporary hub lock of the operating point ([`reduced_lock`]).

use crate::dynamics::constraint::Constraints;
use crate::kinematics::floating_frame::{FloatingFrame, State};
use crate::linalg::row_basis::{Added, RowBasis};
use crate::model::joint::DofMask;
use crate::model::Model;

/// The temporary hub lock of a model without root joint fixes only the hub
/// components the model's own joints leave free (its rows independent of theirs, in
/// the order tx … rz): a joint between the hub and ground then constrains the
/// operating point once, not twice.
pub(super) fn reduced_lock(model: &Model, locked: Constraints, state: &State) -> Constraints {
    let Some(lock) = locked.list.iter().position(|a| a.temporary) else {
        return locked;
    };
    let n = model.dof_count();
    let ff = FloatingFrame::new(model, state, true);
    let cq = locked.jacobian(&ff, state, n);
    let mut rows: Vec<Vec<(usize, f64)>> = vec![vec![]; cq.nrows];
    for &(r, c, v) in &cq.entries {
        rows[r].push((c, v));
    }
    let hub: Vec<usize> = (6 * model.hub..6 * model.hub + 6).collect();
    let mut basis = RowBasis::new(n, &hub);
    for (k, aj) in locked.list.iter().enumerate() {
        if k != lock {
            for i in 0..aj.mask.count() {
                basis.add(&rows[aj.offset + i]);
            }
        }
    }
    let aj = &locked.list[lock];
    let mut mask = DofMask {
        translation: [false; 3],
        rotation: [false; 3],
    };
    for (i, comp) in aj.mask.components().into_iter().enumerate() {
        if basis.add(&rows[aj.offset + i]) == Added::Independent {
            if comp < 3 {
                mask.translation[comp] = true;
            } else {
                mask.rotation[comp - 3] = true;
            }
        }
    }
    if mask == aj.mask {
        return locked;
    }
    locked.with_mask(lock, mask)
}
