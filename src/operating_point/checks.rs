//! Checks of a constraint set and of a converged operating point: independent joint
//! rows (no redundant joints) and small strains.

use super::OperatingPointError;
use crate::dynamics::constraint::{ActiveJoint, Constraints};
use crate::kinematics::floating_frame::{FloatingFrame, State};
use crate::linalg::row_basis::{Added, RowBasis};
use crate::model::Model;

/// Labels of the six joint components (translations [m], rotations [rad]).
pub const COMPONENT_LABELS: [&str; 6] = ["tx", "ty", "tz", "rx", "ry", "rz"];

/// Checks that the rows of the constraint Jacobian of `cons` at `state` are linearly
/// independent (sparse elimination in joint order, [`crate::linalg::row_basis`],
/// relative tolerance 1e-9; cost linear in the number of blades); the first
/// dependent row names the joint and component that make the set redundant, and
/// says which joints it duplicates where that is known (the root joint, or the
/// temporary hub lock of a model without one).
pub fn check_independent(
    model: &Model,
    cons: &Constraints,
    state: &State,
) -> Result<(), OperatingPointError> {
    let n = model.dof_count();
    let ff = FloatingFrame::new(model, state, true);
    let cq = cons.jacobian(&ff, state, n);
    let mut rows: Vec<Vec<(usize, f64)>> = vec![vec![]; cq.nrows];
    for &(r, c, v) in &cq.entries {
        rows[r].push((c, v));
    }
    let hub: Vec<usize> = (6 * model.hub..6 * model.hub + 6).collect();
    let mut basis = RowBasis::new(n, &hub);
    for aj in &cons.list {
        for (i, comp) in aj.mask.components().iter().enumerate() {
            let r = aj.offset + i;
            match basis.add(&rows[r]) {
                Added::Independent => {}
                Added::NonFinite => {
                    return Err(OperatingPointError::NonFinite(format!(
                        "constraint Jacobian of joint `{}`",
                        aj.joint.name
                    )))
                }
                Added::Dependent { .. } => {
                    return Err(OperatingPointError::RedundantJoints {
                        joint: aj.joint.name.clone(),
                        component: COMPONENT_LABELS[*comp].into(),
                        context: redundancy_context(model, cons, aj),
                        rank: basis.rank(),
                        rows: basis.rank() + 1,
                    });
                }
            }
        }
    }
    Ok(())
}

/// What a redundant joint duplicates, for the message.
fn redundancy_context(model: &Model, cons: &Constraints, aj: &ActiveJoint) -> String {
    if aj.temporary {
        return " (the operating point holds the hub of a model without root joint at its steady spin; the model's own joints already fix this hub component, which the solve accounts for, so this is a joint set that fixes the hub twice)".into();
    }
    match model.root_joint {
        Some(r) if cons.list.iter().any(|a| a.joint.name == model.joints[r].name) => format!(
            " (it duplicates a component the root joint `{}` already constrains; the root joint is also locked while the operating point is solved)",
            model.joints[r].name
        ),
        _ => String::new(),
    }
}

/// Largest axial strain of a beam element at the operating point.
pub const MAX_STRAIN: f64 = 0.1;

/// The converged operating point must stay within the small-strain beam: every
/// element's chord stretched by at most [`MAX_STRAIN`] (a Newton "solution" of an
/// overflowing model — a density of 1e300 kg/m³ — fails here instead of giving
/// results).
pub(super) fn check_strain(model: &Model, state: &State) -> Result<(), OperatingPointError> {
    for (k, e) in model.beams.iter().enumerate() {
        let strain = state.chord(model, e.a, e.b).norm() / e.length - 1.0;
        if !(strain.abs() <= MAX_STRAIN) {
            return Err(OperatingPointError::LargeStrain {
                element: k,
                bodies: format!("{} and {}", model.bodies[e.a].name, model.bodies[e.b].name),
                strain: crate::math::short(strain),
                limit: MAX_STRAIN,
            });
        }
    }
    Ok(())
}
