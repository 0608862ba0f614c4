//! Invariants and drifts of a simulated state: kinetic and elastic energy, the
//! potential of constant forces, angular momentum, constraint violations.
//!
//! Kinetic energy of body k (reference point x, mass-centre offset c, inertia J about
//! the reference point, local angular velocity ω):
//! `T = ½ν|ẋ|² + ν ẋ·R(ω × c) + ½ ωᵀJω`, with the absolute velocity of a body
//! carried by the hub `ẋ = v_H + R_H(ω_H × P + R_ψ ṗ)` (`P = R_ψ p`, hub frame).
//! Elastic energy of an element: `½ d_localᵀ K_m d_local` of its corotational
//! deformation (the energy whose gradient the paper's and the equilibrated end
//! forces approximate; they are not exactly its gradient, see
//! [`crate::model::beam_euler::BeamForce`]).

use super::equations::Equations;
use super::stepper::{norm_inf, DynamicState};
use crate::kinematics::floating_frame::{FloatingFrame, State};
use crate::model::beam_euler::local_material_stiffness;
use crate::model::load::LoadKind;
use crate::model::Model;
use nalgebra::Vector3;

/// Energies [J], angular momentum [kg·m²/s] and constraint violations of one state.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Invariants {
    /// Kinetic energy T [J] (inertial frame).
    pub kinetic: f64,
    /// Elastic energy U of the beams [J].
    pub elastic: f64,
    /// Potential of gravity and constant-direction forces `−Σ F·x` [J]; follower
    /// loads and the hub torque law have none (they are counted in `work`).
    pub potential: f64,
    /// Angular momentum about the origin [kg·m²/s], inertial components.
    pub momentum: [f64; 3],
    /// ‖C(q)‖∞ [m, −].
    pub position_violation: f64,
    /// ‖(C_qB) v‖∞ [m/s, rad/s].
    pub velocity_violation: f64,
}

impl Invariants {
    /// T + U + V [J].
    pub fn energy(&self) -> f64 {
        self.kinetic + self.elastic + self.potential
    }
}

/// Absolute velocity [m/s] of body `k`'s reference point and its local angular
/// velocity [rad/s].
pub fn body_velocity(
    model: &Model,
    ff: &FloatingFrame,
    state: &State,
    v: &[f64],
    k: usize,
) -> (Vector3<f64>, Vector3<f64>) {
    let h = model.hub;
    let v3 = |j: usize, o: usize| Vector3::new(v[6 * j + o], v[6 * j + o + 1], v[6 * j + o + 2]);
    if k == h {
        return (v3(h, 0), v3(h, 3));
    }
    let rh = state.r[h];
    let p_big = rh.transpose() * (state.x[k] - state.x[h]);
    let xd = v3(h, 0) + rh * (v3(h, 3).cross(&p_big) + ff.maps[k].blade_rot * v3(k, 0));
    (xd, v3(k, 3))
}

/// The invariants of `s` under the equations `eq`.
pub fn invariants(eq: &Equations, s: &DynamicState) -> Invariants {
    let model = eq.model;
    let state = &s.state;
    let ff = FloatingFrame::new(model, state, true);
    let mut out = Invariants::default();
    let mut hm = Vector3::zeros();
    for (k, b) in model.bodies.iter().enumerate() {
        let (xd, w) = body_velocity(model, &ff, state, &s.v, k);
        let (m, c, j) = (b.mass.mass, b.mass.offset, b.mass.inertia);
        let r = state.r[k];
        out.kinetic +=
            0.5 * m * xd.norm_squared() + m * xd.dot(&(r * w.cross(&c))) + 0.5 * w.dot(&(j * w));
        // H = ν x_c × ẋ_c + R J_c ω, J_c = J − ν(|c|²I − ccᵀ)
        let xc = state.x[k] + r * c;
        let xcd = xd + r * w.cross(&c);
        let jc = j - (nalgebra::Matrix3::identity() * c.norm_squared() - c * c.transpose()) * m;
        hm += xc.cross(&xcd) * m + r * (jc * w);
        out.potential -= (model.gravity * m).dot(&xc);
    }
    for l in &model.loads {
        if l.kind == LoadKind::ConstantDirection {
            out.potential -= l.force.dot(&state.x[l.body]);
        }
    }
    for e in &model.beams {
        let c = state.chord(model, e.a, e.b);
        let co = e.corotation(&Vector3::zeros(), &state.r[e.a], &c, &state.r[e.b]);
        let k = local_material_stiffness(&e.section, e.length);
        out.elastic += 0.5 * co.d_local.dot(&(k * co.d_local));
    }
    out.momentum = [hm.x, hm.y, hm.z];
    out.position_violation = norm_inf(&eq.constraint_values(state));
    out.velocity_violation = norm_inf(&eq.constraint_jacobian(state).mul_vec(&s.v));
    out
}
