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
//! [`crate::kinematics::floating_frame`]). At a steady spin (ω_H = Ω_H, all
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
//!
//! The velocity-level convention `δθ̇ = δω` is the paper's. At a spinning reference a
//! true rotation increment gives `δω = δθ̇ + ω̃₀δθ`; the consistent formulation adds
//! those kinematic terms ([`rotation_kinematics`]), and so does the operating-point
//! Newton iteration, whose steady residual depends on them.

use crate::kinematics::floating_frame::{FloatingFrame, State};
pub use crate::kinematics::motion::{Motion, SpinUp};
use crate::linalg::Triplets;
use crate::math::skew;
use crate::model::Model;
use nalgebra::{Matrix3, Vector3};

/// Column blocks `(first column, 3×3)` of a Jacobian.
type Blocks = Vec<(usize, Matrix3<f64>)>;
/// Rows of F and T per column block: `(column, ∂F, ∂T)`.
type RowBlocks = Vec<(usize, Matrix3<f64>, Matrix3<f64>)>;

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
        let (jacc, jvel, jpos, acc0): (Blocks, Blocks, Blocks, Vector3<f64>) = if k == h {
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
        let mut rows: [RowBlocks; 3] = [vec![], vec![], vec![]];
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

/// The kinematics of rotation increments at a steady spin, for the consistent
/// formulation. With `R = R₀ exp(δθ̃)` (local increments) and the steady local
/// angular velocity ω₀ of each body (constant in time),
///
/// ```text
/// ω = ω₀ + δθ̇ + ω̃₀ δθ,        ω̇ = δθ̈ + ω̃₀ δθ̇
/// ```
///
/// so a force F(ω, ω̇) linearized at velocity level (the paper's `δθ̇ = δω`, Eq. 12)
/// also depends on δθ through ω and on δθ̇ through ω̇: `K_w = R S` and `R_w = M S`,
/// `S = diag(0, ω̃₀)` per body (zero on translation columns). `mass`, `ri` are the
/// velocity-level M and Ri of [`matrices`] (any part of them); returns (K_w, R_w).
/// Along a rigid rotation of the whole rotor about the spin axis, `S φ = 0`.
pub fn rotation_kinematics(mo: &Motion, mass: &Triplets, ri: &Triplets) -> (Triplets, Triplets) {
    (times_spin(mo, ri), times_spin(mo, mass))
}

/// `X S` with `S = diag(0, ω̃₀)` per body ([`rotation_kinematics`]): the columns of
/// each body's rotation turned by its local spin ω₀ (`mo.vel[k][1]`).
pub fn times_spin(mo: &Motion, x: &Triplets) -> Triplets {
    let mut out = Triplets::new(x.nrows, x.ncols);
    for &(r, c, v) in &x.entries {
        if c % 6 < 3 {
            continue;
        }
        let k = c / 6;
        let s = skew(&mo.vel[k][1]);
        let t = c % 6 - 3;
        for j in 0..3 {
            if s[(t, j)] != 0.0 {
                out.push(r, 6 * k + 3 + j, v * s[(t, j)]);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::rotor::RootFreedom;
    use crate::model::samples::{paper_flexible_rotor, PaperLoads};
    use crate::operating_point::{solve, NewtonParams};
    use crate::transform::rotation_symmetry::rigid_rotation_mode;

    /// `S φ = 0`: a rigid rotation about the spin axis turns no body's local spin, so
    /// the kinematic terms leave the rotor angle cyclic; across the spin axis they do
    /// not vanish.
    #[test]
    fn rotation_kinematics_vanish_along_the_spin() {
        let m = paper_flexible_rotor(
            RootFreedom::ThreeAxes,
            std::f64::consts::PI,
            PaperLoads::Follower.blade_loads(1.0),
        )
        .unwrap();
        let op = solve(&m, &NewtonParams::default()).unwrap();
        let ff = FloatingFrame::new(&m, &op.state, true);
        let mo = Motion::steady(&m, &op.state);
        let (mass, ri, _) = matrices(&m, &ff, &op.state, &mo);
        let (kw, rw) = rotation_kinematics(&mo, &mass, &ri);
        let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let phi = rigid_rotation_mode(&m, &op);
        let scale = kw.max_abs() * norm(&phi);
        assert!(scale > 0.0);
        assert!(norm(&kw.mul_vec(&phi)) <= 1e-13 * scale);
        assert!(norm(&rw.mul_vec(&phi)) <= 1e-13 * rw.max_abs() * norm(&phi));
        // a hub tilt about Y: the spin Ω e_x turns, ω̃₀ e_y = Ω e_z ≠ 0
        let mut tilt = vec![0.0; m.dof_count()];
        tilt[6 * m.hub + 4] = 1.0;
        assert!(norm(&rw.mul_vec(&tilt)) > 1e-3 * rw.max_abs());
    }
}
