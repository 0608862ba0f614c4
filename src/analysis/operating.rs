//! Stage 1, the operating point: the model as the formulation sees it, the steady
//! spin with the hub locked ([`crate::operating_point::solve`]), and the optional
//! balancing of the loads' driving torque.

use super::{AnalysisError, AnalysisOptions};
use crate::linearize::Formulation;
use crate::model::beam_euler::BeamForce;
use crate::model::Model;
use crate::operating_point::{solve, OperatingPoint, OperatingPointCache};
use std::borrow::Cow;

/// The model as the formulation of `opts` sees it: the consistent formulation uses
/// self-equilibrated beam end forces ([`BeamForce::Equilibrated`]) for the operating
/// point and the linearization alike; the paper's formulation the paper's forces.
/// Borrows `model` when it already has them (the common case: no copy).
pub fn model_for<'m>(model: &'m Model, opts: &AnalysisOptions) -> Cow<'m, Model> {
    let force = match opts.linearize.formulation {
        Formulation::Paper => BeamForce::Paper,
        Formulation::Consistent => BeamForce::Equilibrated,
    };
    if model.beams.iter().all(|e| e.force == force) {
        Cow::Borrowed(model)
    } else {
        Cow::Owned(model.with_beam_force(force))
    }
}

/// The driving torque the root lock carries about X at the operating point [N·m]
/// (the torque the freed rotor would accelerate under), 0 without a root joint.
pub fn driving_torque(op: &OperatingPoint) -> f64 {
    op.released
        .iter()
        .filter(|r| r.component == "rx")
        .map(|r| r.value)
        .sum()
}

/// Adds a hub torque (a generator reaction) that balances the driving torque of the
/// loads, so that the freed rotor is at a relative equilibrium. The lock's reaction
/// torque about X enters the residual as `+γ_rx`, so the balancing applied torque is
/// `−γ_rx`, minus the driving torque. Returns the balanced model, its operating point
/// (whose released reaction about X is then at round-off) and the driving torque.
pub fn balance_hub_torque(
    model: &Model,
    opts: &AnalysisOptions,
) -> Result<(Model, OperatingPoint, f64), AnalysisError> {
    balance_hub_torque_with(model, opts, None)
}

/// [`balance_hub_torque`], its two operating points from `cache` when given.
pub fn balance_hub_torque_with(
    model: &Model,
    opts: &AnalysisOptions,
    cache: Option<&OperatingPointCache>,
) -> Result<(Model, OperatingPoint, f64), AnalysisError> {
    let mut m = model_for(model, opts).into_owned();
    let op = solve_with(&m, opts, cache)?;
    let q = driving_torque(&op);
    m.hub_torque.torque -= q;
    let op = solve_with(&m, opts, cache)?;
    Ok((m, op, q))
}

/// The operating point of `model` (already [`model_for`] the options), from
/// `cache` when given (bitwise the same point: see [`OperatingPointCache`]).
pub fn solve_with(
    model: &Model,
    opts: &AnalysisOptions,
    cache: Option<&OperatingPointCache>,
) -> Result<OperatingPoint, AnalysisError> {
    Ok(match cache {
        Some(c) => c.solve(model, &opts.newton)?,
        None => solve(model, &opts.newton)?,
    })
}

/// Rigid-body DOFs d of the hub left free by its root joint.
pub fn rigid_dofs(model: &Model) -> usize {
    match model.root_joint {
        None => 6,
        Some(j) => 6 - model.joints[j].mask.count(),
    }
}

/// The hub DOFs (system numbering) that the root joint leaves free: the free rotation
/// mode lives in the blocks that contain them.
pub fn free_hub_dofs(model: &Model) -> Vec<usize> {
    let h = 6 * model.hub;
    match model.root_joint {
        None => (h..h + 6).collect(),
        Some(j) => {
            let m = &model.joints[j].mask;
            (0..6)
                .filter(|&k| {
                    if k < 3 {
                        !m.translation[k]
                    } else {
                        !m.rotation[k - 3]
                    }
                })
                .map(|k| h + k)
                .collect()
        }
    }
}
