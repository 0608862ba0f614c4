//! External loads and gravity: generalized force and load stiffness `K_f`.
//!
//! Residual sign: loads enter as `−F_ext`. Follower force `F = R f_l`:
//! `K_f = −∂F/∂θ = R f̃_l` (translation rows, rotation columns). Constant-direction
//! torque τ (inertial) acts as `Rᵀτ` on the local rotation: `K_f = −(Rᵀτ)~`. Gravity
//! on an offset mass centre c: torque `c × Rᵀνg`, `K_f = −c̃ (Rᵀνg)~`.

use crate::kinematics::floating_frame::{FloatingFrame, State};
use crate::linalg::Triplets;
use crate::math::skew;
use crate::model::load::LoadKind;
use crate::model::Model;
use faer::Mat;
use nalgebra::{Matrix3, Vector3};

/// Original-basis external force and torque `(F inertial, τ local)` on every body.
pub fn external(model: &Model, state: &State) -> Vec<(Vector3<f64>, Vector3<f64>)> {
    let mut out = vec![(Vector3::zeros(), Vector3::zeros()); model.bodies.len()];
    for l in &model.loads {
        let r = state.r[l.body];
        let (f, t) = match l.kind {
            LoadKind::Follower => (r * l.force, l.torque),
            LoadKind::ConstantDirection => (l.force, r.transpose() * l.torque),
        };
        out[l.body].0 += f;
        out[l.body].1 += t;
    }
    if model.gravity.norm() > 0.0 {
        for (k, b) in model.bodies.iter().enumerate() {
            let w = model.gravity * b.mass.mass;
            out[k].0 += w;
            out[k].1 += b.mass.offset.cross(&(state.r[k].transpose() * w));
        }
    }
    // the torque law about its body's own X axis (the hub, or a drivetrain's
    // generator; it follows the body, which spins about X), at the steady spin; its
    // speed dependence enters through `residual`'s motion
    out[model.torque_body()].1 +=
        Vector3::new(model.hub_torque.at(model.spin.x, model.spin.x), 0.0, 0.0);
    out
}

/// Adds `−Bᵀ F_ext` to `out`.
pub fn force(model: &Model, ff: &FloatingFrame, state: &State, out: &mut [f64]) {
    for (k, (f, t)) in external(model, state).into_iter().enumerate() {
        if f.norm() == 0.0 && t.norm() == 0.0 {
            continue;
        }
        let v = [-f.x, -f.y, -f.z, -t.x, -t.y, -t.z];
        ff.project_force(&[k], &v, out);
    }
}

/// Load stiffness `Bᵀ K_f B`.
pub fn kf(model: &Model, ff: &FloatingFrame, state: &State, n: usize) -> Triplets {
    let mut t = Triplets::new(n, n);
    let mut blocks: Vec<(Matrix3<f64>, Matrix3<f64>)> =
        vec![(Matrix3::zeros(), Matrix3::zeros()); model.bodies.len()];
    for l in &model.loads {
        let r = state.r[l.body];
        match l.kind {
            LoadKind::Follower => blocks[l.body].0 += r * skew(&l.force),
            LoadKind::ConstantDirection => blocks[l.body].1 += -skew(&(r.transpose() * l.torque)),
        }
    }
    if model.gravity.norm() > 0.0 {
        for (k, b) in model.bodies.iter().enumerate() {
            let w = model.gravity * b.mass.mass;
            blocks[k].1 += -(skew(&b.mass.offset) * skew(&(state.r[k].transpose() * w)));
        }
    }
    for (k, (xt, tt)) in blocks.into_iter().enumerate() {
        if xt.norm() == 0.0 && tt.norm() == 0.0 {
            continue;
        }
        let mut m = Mat::<f64>::zeros(6, 6);
        for i in 0..3 {
            for j in 0..3 {
                m[(i, 3 + j)] = xt[(i, j)];
                m[(3 + i, 3 + j)] = tt[(i, j)];
            }
        }
        ff.project_matrix(&[k], &m, &mut t);
    }
    t
}

/// The inertial-frame components of constant-direction loads and gravity that are not
/// parallel to the spin axis, which make a steady rotating state impossible.
pub fn unsteady_load(model: &Model) -> Option<(String, f64)> {
    let w = model.spin;
    if w.norm() == 0.0 {
        return None;
    }
    let axis = w.normalize();
    let perp = |v: &Vector3<f64>| (v - axis * axis.dot(v)).norm();
    for (k, l) in model.loads.iter().enumerate() {
        if l.kind == LoadKind::ConstantDirection {
            let p = perp(&l.force).max(perp(&l.torque));
            if p > 1e-12 * (1.0 + l.force.norm() + l.torque.norm()) {
                return Some((format!("loads[{k}]"), p));
            }
        }
    }
    let p = perp(&model.gravity);
    if p > 0.0 {
        return Some(("gravity".into(), p));
    }
    None
}
