//! Rotational spring–damper terms ([`crate::model::spring_damper`]): their
//! generalized force in the residual and their named stiffness `K_s` and damping
//! `R_s`, mapped through the floating frame (`Bᵀ f`, `Bᵀ K B`).
//!
//! The element acts on rotation DOFs only, whose floating-frame map is the identity
//! (every body's rotation DOF is its own local increment), so the projection only
//! places the 3×3 blocks.

use crate::kinematics::floating_frame::{FloatingFrame, State};
use crate::kinematics::motion::Motion;
use crate::linalg::Triplets;
use crate::model::joint::Endpoint;
use crate::model::spring_damper::SpringDamper;
use crate::model::Model;
use faer::Mat;
use nalgebra::{Matrix3, Vector3};

/// Orientation and local angular velocity of side b (ground: identity, at rest).
fn side_b(s: &SpringDamper, state: &State, mo: &Motion) -> (Matrix3<f64>, Vector3<f64>) {
    match s.b {
        Endpoint::Body(b) => (state.r[b], mo.vel[b][1]),
        Endpoint::Ground => (Matrix3::identity(), Vector3::zeros()),
    }
}

/// The bodies of `s` and the rows of its 6-vector that belong to them.
fn bodies(s: &SpringDamper) -> (Vec<usize>, Vec<usize>) {
    match s.b {
        Endpoint::Body(b) => (vec![s.a, b], (0..6).collect()),
        Endpoint::Ground => (vec![s.a], (0..3).collect()),
    }
}

/// Adds the projected generalized forces of every spring–damper to `out`.
pub fn force(model: &Model, ff: &FloatingFrame, state: &State, mo: &Motion, out: &mut [f64]) {
    for s in &model.springs {
        let (rb, wb) = side_b(s, state, mo);
        let f = s.force(&state.r[s.a], &rb, &mo.vel[s.a][1], &wb);
        let (list, rows) = bodies(s);
        let mut g = vec![0.0; 6 * list.len()];
        for (i, &r) in rows.iter().enumerate() {
            g[6 * (i / 3) + 3 + i % 3] = f[r];
        }
        ff.project_force(&list, &g, out);
    }
}

/// `(K_s, R_s)`: the stiffness at fixed local angular velocities and the damping
/// of every spring–damper, in floating-frame coordinates.
pub fn matrices(
    model: &Model,
    ff: &FloatingFrame,
    state: &State,
    mo: &Motion,
) -> (Triplets, Triplets) {
    let n = model.dof_count();
    let (mut k, mut r) = (Triplets::new(n, n), Triplets::new(n, n));
    for s in &model.springs {
        let (rb, wb) = side_b(s, state, mo);
        let ra = state.r[s.a];
        let ks = s.stiffness_matrix(&ra, &rb, &mo.vel[s.a][1], &wb);
        let rs = s.damping_matrix(&ra, &rb);
        let (list, rows) = bodies(s);
        let m = 6 * list.len();
        // rotation rows/columns of each body within its 6-block
        let at = |i: usize| 6 * (i / 3) + 3 + i % 3;
        let (mut km, mut rm) = (Mat::<f64>::zeros(m, m), Mat::<f64>::zeros(m, m));
        for (i, &ri) in rows.iter().enumerate() {
            for (j, &rj) in rows.iter().enumerate() {
                km[(at(i), at(j))] = ks[(ri, rj)];
                rm[(at(i), at(j))] = rs[(ri, rj)];
            }
        }
        ff.project_matrix(&list, &km, &mut k);
        ff.project_matrix(&list, &rm, &mut r);
    }
    (k, r)
}
