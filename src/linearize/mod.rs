//! Linearization at the operating point into separately named matrices
//! (M, Ri, Km, Kg, Ki, Kc, Kf, C_q), all in floating-frame coordinates.
//!
//! Each term is the exact derivative of one part of the nonlinear residual
//! [`residual`] (with the floating frame frozen at the operating point), except `K_g`,
//! which is the paper's textbook geometric stiffness (Eq. 3) rather than the full
//! corotational tangent; [`fd`] holds the central-difference checks.

pub mod fd;
pub mod terms;

// The residual and the tangent parts live in `dynamics`, below the operating point;
// re-exported here so that `linearize::{residual, inertia::Motion, constraint::…}`
// keep working.
pub use crate::dynamics::residual::{residual, ResidualParts};
pub use crate::dynamics::{beam, constraint, inertia, load, spring};

use crate::kinematics::floating_frame::FloatingFrame;
use crate::kinematics::motion::Motion;
use crate::linalg::Triplets;
use crate::model::beam_euler::KgLength;
use crate::model::Model;
use crate::operating_point::OperatingPoint;
pub use terms::{Formulation, Include, Terms};

/// Options of the linearization.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LinearizeOptions {
    /// Length on which K_g is built.
    pub kg_length: KgLength,
    /// Express blade-body translations in their blade frames H_i (needed by MBC).
    pub blade_frames: bool,
    pub formulation: Formulation,
}

impl Default for LinearizeOptions {
    fn default() -> Self {
        Self {
            kg_length: KgLength::Reference,
            blade_frames: true,
            formulation: Formulation::Paper,
        }
    }
}

/// Linearizes the model at the operating point.
pub fn linearize(model: &Model, op: &OperatingPoint, opts: &LinearizeOptions) -> Terms {
    let ff = FloatingFrame::new(model, &op.state, opts.blade_frames);
    let n = model.dof_count();
    let mo = Motion::steady(model, &op.state);
    let (mass, mut ri, mut ki) = inertia::matrices(model, &ff, &op.state, &mo);
    if opts.formulation == Formulation::Consistent {
        let (kw, rw) = inertia::rotation_kinematics(&mo, &mass, &ri);
        ki.add_scaled(&kw, 1.0);
        ri.add_scaled(&rw, 1.0);
    }
    let kg_length = match opts.formulation {
        Formulation::Paper => opts.kg_length,
        Formulation::Consistent => KgLength::Current,
    };
    let (km, kg, axial_forces) = beam::matrices(model, &ff, &op.state, kg_length);
    let mut ksm = Triplets::new(n, n);
    if opts.formulation == Formulation::Consistent {
        // exact tangent (automatic differentiation) minus the paper's two parts
        ksm = beam::consistent_tangent(model, &ff, &op.state);
        ksm.add_scaled(&km, -1.0);
        ksm.add_scaled(&kg, -1.0);
        ksm = ksm.summed();
    }
    let mut rq = Triplets::new(n, n);
    let tb = model.torque_body();
    rq.push(6 * tb + 3, 6 * tb + 3, -model.hub_torque.slope);
    let (mut ks, rs) = spring::matrices(model, &ff, &op.state, &mo);
    if opts.formulation == Formulation::Consistent {
        // true rotation increments at the spinning reference, as for K_i above
        ks.add_scaled(&inertia::times_spin(&mo, &rs), 1.0);
    }
    let kc = op.constraints.kc(&ff, &op.state, &op.gamma, n);
    let kf = load::kf(model, &ff, &op.state, n);
    let cq = op.constraints.jacobian(&ff, &op.state, n);
    Terms {
        n,
        m: op.constraints.count,
        mass,
        ri,
        km,
        kg,
        ki,
        kc,
        kf,
        ksm,
        rq,
        ks,
        rs,
        formulation: opts.formulation,
        cq,
        axial_forces,
    }
}
