//! Inertial forces (Eq. 9) through the floating frame, and their linearization into
//! the inertial mass matrix M, inertial damping Ri and inertial stiffness Ki (Sec. 2.3).
//!
//! Kinematics of a body N carried by the hub (P = R_ψ p, hub-frame components):
//!
//! ```text
//! ẍ_N = a_H + R_H ( ω̇̃_H P + ω̃_H ω̃_H P + 2 ω̃_H R_ψ ṗ + R_ψ p̈ )
//! ```
//! Its inertial force/torque follow Eq. (9) with the body's own rotation R_N and
//! local angular velocity ω_N; rotations are velocity-level (`δθ̇ = δω`, the identity
//! kinematic block of Eq. 12). Projection uses the frozen `Bᵀ` (see
//! [`crate::transform::floating_frame`]). At a steady spin (ω_H = Ω_H, all
//! accelerations and relative velocities zero) the derivatives are
//!
//! ```text
//! ∂ẍ/∂(a_H, ω̇_H, p̈)   = (I, −R_H P̃, R_H R_ψ)                               → M
//! ∂ẍ/∂(ω_H, ṗ)         = (R_H[−(Ω̃P)~ − Ω̃P̃], 2 R_H Ω̃ R_ψ)                   → Ri
//! ∂ẍ/∂(θ_H, p)         = (−R_H (Ω̃Ω̃P)~, R_H Ω̃Ω̃ R_ψ)                         → Ki
//! ```
//! plus the own-rotation terms of Eq. (9): `ν R c̃ᵀ`, `J` (M); `ν R[−(ω̃c)~ − ω̃c̃]`,
//! `ω̃J − (Jω)~` (Ri — the gyroscopic matrix, Eq. 14 corrected); `−ν R (ω̃ω̃c)~`,
//! `ν c̃ (Rᵀẍ)~` (Ki). The hub block's `P̃ f̃`-type entry of Ki is the paper's
//! `k₂₂ = −r̃_N f̃_c`.

use crate::linalg::Triplets;
use crate::math::skew;
use crate::model::Model;
use crate::transform::floating_frame::{FloatingFrame, State};
use nalgebra::{Matrix3, Vector3};

/// A Jacobian as a list of (system column, 3×3 block).
type Jacobian = Vec<(usize, Matrix3<f64>)>;
/// (system column, block of F, block of T).
type RowBlock = (usize, Matrix3<f64>, Matrix3<f64>);

/// Velocities or accelerations in system coordinates, 6 per body: hub
/// `[v_H (inertial), ω_H (local)]`, other bodies `[ṗ (blade frame), ω (local)]`.
#[derive(Clone, Debug)]
pub struct Motion {
    pub vel: Vec<[Vector3<f64>; 2]>,
    pub acc: Vec<[Vector3<f64>; 2]>,
}

impl Motion {
    /// The steady spin: hub at Ω_H, every body rotating rigidly with it.
    pub fn steady(model: &Model, state: &State) -> Self {
        let h = model.hub;
        let w = state.r[h] * model.spin; // inertial components of the spin
        let vel = (0..model.bodies.len())
            .map(|k| {
                if k == h {
                    [Vector3::zeros(), model.spin]
                } else {
                    [Vector3::zeros(), state.r[k].transpose() * w]
                }
            })
            .collect();
        Self {
            vel,
            acc: vec![[Vector3::zeros(); 2]; model.bodies.len()],
        }
    }
    /// Adds a system-coordinate increment to the velocities (`which = 0`) or
    /// accelerations (`which = 1`).
    pub fn perturbed(&self, which: usize, d: &[f64]) -> Self {
        let mut m = self.clone();
        let target = if which == 0 { &mut m.vel } else { &mut m.acc };
        for (k, v) in target.iter_mut().enumerate() {
            v[0] += Vector3::new(d[6 * k], d[6 * k + 1], d[6 * k + 2]);
            v[1] += Vector3::new(d[6 * k + 3], d[6 * k + 4], d[6 * k + 5]);
        }
        m
    }
}

/// Absolute acceleration ẍ [m/s²] (inertial) of body `k`'s reference point, and its
/// angular velocity and acceleration (local).
fn kinematics(
    model: &Model,
    ff: &FloatingFrame,
    state: &State,
    mo: &Motion,
    k: usize,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let h = model.hub;
    let a_h = mo.acc[h][0];
    if k == h {
        return (a_h, mo.vel[h][1], mo.acc[h][1]);
    }
    let rh = state.r[h];
    let wh = mo.vel[h][1];
    let wdh = mo.acc[h][1];
    let psi = ff.maps[k].blade_rot;
    let p_big = rh.transpose() * (state.x[k] - state.x[h]);
    let pd = psi * mo.vel[k][0];
    let pdd = psi * mo.acc[k][0];
    let rel = wdh.cross(&p_big) + wh.cross(&wh.cross(&p_big)) + wh.cross(&pd) * 2.0 + pdd;
    (a_h + rh * rel, mo.vel[k][1], mo.acc[k][1])
}

/// Adds the projected inertial forces `Bᵀ [F_I; M_I]` to `out`.
pub fn force(model: &Model, ff: &FloatingFrame, state: &State, mo: &Motion, out: &mut [f64]) {
    for (k, b) in model.bodies.iter().enumerate() {
        if b.mass.mass == 0.0 && b.mass.inertia.norm() == 0.0 {
            continue;
        }
        let (acc, w, wd) = kinematics(model, ff, state, mo, k);
        let (f, t) = b.inertial_force(&acc, &state.r[k], &w, &wd);
        ff.project_force(&[k], &[f.x, f.y, f.z, t.x, t.y, t.z], out);
    }
}

/// M, Ri, Ki of all bodies at a steady spin (`mo` = [`Motion::steady`]).
pub fn matrices(
    model: &Model,
    ff: &FloatingFrame,
    state: &State,
    mo: &Motion,
) -> (Triplets, Triplets, Triplets) {
    let n = model.dof_count();
    let (mut mm, mut ri, mut ki) = (
        Triplets::new(n, n),
        Triplets::new(n, n),
        Triplets::new(n, n),
    );
    let h = model.hub;
    let rh = state.r[h];
    let om = mo.vel[h][1];
    let so = skew(&om);
    for (k, b) in model.bodies.iter().enumerate() {
        let m = b.mass.mass;
        let c = b.mass.offset;
        let j = b.mass.inertia;
        if m == 0.0 && j.norm() == 0.0 {
            continue;
        }
        let rn = state.r[k];
        let map = &ff.maps[k];
        let own_rot = map.rot_col;
        // Jacobians of ẍ (inertial components): lists of (column, block).
        let (jacc, jvel, jpos, acc0): (Jacobian, Jacobian, Jacobian, Vector3<f64>) = if k == h {
            (
                vec![(6 * h, Matrix3::identity())],
                vec![],
                vec![],
                Vector3::zeros(),
            )
        } else {
            let p = rh.transpose() * (state.x[k] - state.x[h]);
            let psi = map.blade_rot;
            let sp = skew(&p);
            (
                vec![
                    (6 * h, Matrix3::identity()),
                    (6 * h + 3, -(rh * sp)),
                    (6 * k, rh * psi),
                ],
                vec![
                    (6 * h + 3, rh * (-skew(&(so * p)) - so * sp)),
                    (6 * k, rh * so * psi * 2.0),
                ],
                vec![
                    (6 * h + 3, -(rh * skew(&(so * so * p)))),
                    (6 * k, rh * so * so * psi),
                ],
                rh * so * so * p,
            )
        };
        let w = mo.vel[k][1];
        let sw = skew(&w);
        let sc = skew(&c);
        // Rows of F (inertial) and T (local) as functions of system columns.
        let mut rows: [Vec<RowBlock>; 3] = [vec![], vec![], vec![]];
        let push = |list: &mut Vec<(usize, Matrix3<f64>, Matrix3<f64>)>,
                    jac: &[(usize, Matrix3<f64>)]| {
            for (col, blk) in jac {
                list.push((*col, blk * m, sc * rn.transpose() * blk * m));
            }
        };
        push(&mut rows[0], &jacc);
        push(&mut rows[1], &jvel);
        push(&mut rows[2], &jpos);
        rows[0].push((own_rot, rn * sc.transpose() * m, j));
        rows[1].push((
            own_rot,
            rn * (-skew(&(sw * c)) - sw * sc) * m,
            sw * j - skew(&(j * w)),
        ));
        rows[2].push((
            own_rot,
            -(rn * skew(&(sw * sw * c))) * m,
            sc * skew(&(rn.transpose() * acc0)) * m,
        ));
        for (list, out) in rows.iter().zip([&mut mm, &mut ri, &mut ki]) {
            for (col, fblk, tblk) in list {
                // project rows: F through x_blocks (transposed), T onto own rotation rows
                for (rc, bx) in &map.x_blocks {
                    let g = bx.transpose() * fblk;
                    for r in 0..3 {
                        for s in 0..3 {
                            out.push(rc + r, col + s, g[(r, s)]);
                        }
                    }
                }
                for r in 0..3 {
                    for s in 0..3 {
                        out.push(own_rot + r, col + s, tblk[(r, s)]);
                    }
                }
            }
        }
    }
    (mm, ri, ki)
}
