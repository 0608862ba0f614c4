//! The nonlinear residual of the equations of motion in floating-frame coordinates,
//! by part (Eqs. 9, 3, loads, joints): what Newton drives to zero at the operating
//! point and what the linearization differentiates.

use super::constraint::Constraints;
use super::{beam, inertia, load, spring};
use crate::kinematics::floating_frame::{FloatingFrame, State};
use crate::kinematics::motion::Motion;
use crate::model::Model;

/// The nonlinear residual `Bᵀ(F_I + f_int − F_ext) + B_ᵀC_qᵀγ`, by part.
#[derive(Clone, Debug)]
pub struct ResidualParts {
    pub inertial: Vec<f64>,
    pub beam: Vec<f64>,
    pub load: Vec<f64>,
    pub constraint: Vec<f64>,
    /// Rotational spring–dampers ([`crate::model::spring_damper`]).
    pub spring: Vec<f64>,
}

impl ResidualParts {
    pub fn total(&self) -> Vec<f64> {
        (0..self.inertial.len())
            .map(|i| {
                let r = self.inertial[i] + self.beam[i] + self.load[i] + self.constraint[i];
                // (a model without spring–dampers keeps its residual bit for bit)
                if self.spring[i] != 0.0 {
                    r + self.spring[i]
                } else {
                    r
                }
            })
            .collect()
    }
}

/// Evaluates the residual parts at `state`, `motion`, multipliers `gamma`, with the
/// floating frame `ff` (frozen).
pub fn residual(
    model: &Model,
    ff: &FloatingFrame,
    state: &State,
    motion: &Motion,
    cons: &Constraints,
    gamma: &[f64],
) -> ResidualParts {
    let n = model.dof_count();
    let mut r = ResidualParts {
        inertial: vec![0.0; n],
        beam: vec![0.0; n],
        load: vec![0.0; n],
        constraint: vec![0.0; n],
        spring: vec![0.0; n],
    };
    inertia::force(model, ff, state, motion, &mut r.inertial);
    beam::force(model, ff, state, &mut r.beam);
    load::force(model, ff, state, &mut r.load);
    // the torque law's speed dependence (load::force applies Q at the spin): its
    // body's local angular velocity about X away from the steady spin
    let h = model.torque_body();
    let w = motion.vel[h][1].x;
    let dq = model.hub_torque.at(w, model.spin.x) - model.hub_torque.at(model.spin.x, model.spin.x);
    r.load[6 * h + 3] -= dq;
    spring::force(model, ff, state, motion, &mut r.spring);
    cons.force(ff, state, gamma, &mut r.constraint);
    r
}
