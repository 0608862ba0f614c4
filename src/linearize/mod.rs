//! Linearization at the operating point into separately named matrices
//! (M, Ri, Km, Kg, Ki, Kc, Kf, C_q), all in floating-frame coordinates.
//!
//! Each term is the exact derivative of one part of the nonlinear residual
//! [`residual`] (with the floating frame frozen at the operating point), except `K_g`,
//! which is the paper's textbook geometric stiffness (Eq. 3) rather than the full
//! corotational tangent; [`fd`] holds the central-difference checks.

pub mod beam;
pub mod constraint;
pub mod fd;
pub mod inertia;
pub mod load;
pub mod spring;
pub mod terms;

use crate::linalg::Triplets;
use crate::model::beam_euler::KgLength;
use crate::model::Model;
use crate::operating_point::OperatingPoint;
use crate::transform::floating_frame::{FloatingFrame, State};
use constraint::Constraints;
use inertia::Motion;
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
