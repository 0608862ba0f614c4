//! The nonlinear equations of motion the integrator solves, in floating-frame
//! coordinates, and the iteration matrix of its Newton steps.
//!
//! The configuration is a [`State`] (absolute poses), moved on its group by
//! [`FloatingFrame::apply_increment`]: the hub `r_H ← r_H + δr` (inertial),
//! `R_H ← R_H exp(δθ̃)`; every other body `p ← p + δp` (blade-frame position relative
//! to the hub), `R ← R exp(δθ̃)`. The velocities `v` and accelerations `v̇` are the
//! same 6-per-body system coordinates as the [`Motion`] of the residual: hub
//! `[v_H (inertial) [m/s], ω_H (local) [rad/s]]`, other bodies `[ṗ (blade frame)
//! [m/s], ω (local) [rad/s]]` — the left-trivialized velocities of that group, so
//! that `q̇ = q·ṽ` and an increment `h·Δq` moves `q` by `exp(h·Δq)`.
//!
//! The residual is the exact nonlinear one of [`crate::dynamics::residual::residual`]
//! (Eq. 9 inertial forces with all velocity and acceleration terms, corotational
//! beam forces, follower and constant-direction loads and gravity, the hub torque
//! law Q(Ω), joint reactions `Bᵀ C_qᵀ γ`), with the floating frame built at the
//! current configuration, plus the joint constraints `C(q) = 0`:
//!
//! ```text
//! r(q, v, v̇, γ) = Bᵀ(F_I(q, v, v̇) + f_int(q) − F_ext(q, v)) + (C_q B)ᵀ γ = 0,    C(q) = 0
//! ```
//!
//! Revolute joints about their frame x axis constrain `C_ry = b_xᵀa_z` and
//! `C_rz = b_yᵀa_x` ([`crate::model::joint`]): both stay exactly zero for any finite
//! rotation θ about x, but the gradient of `C_rz` turns with θ, `(0, sin θ, cos θ)`,
//! and becomes parallel to that of `C_ry`, `(0, 1, 0)`, at θ = ±90°: the constraint
//! Jacobian of a rotor's root joint is singular a quarter turn from the start.
//! [`Equations::rebase_revolutes`] therefore turns such a joint's frame on body b
//! about x by the current relative angle before every step — the same joint (the
//! constraint values do not change), with well-separated gradients; and spherical
//! joints' frames onto body a's.
//!
//! The iteration matrix only needs to make Newton converge: it is assembled from the
//! existing tangent pieces, `S = K J + c_v (R_i + R_s + R_Q) + c_a M` with
//! `K = K_t (exact beam tangent) + K_i + K_c + K_f + K_s`, the inertial terms taken
//! at the current angular velocities without the relative-velocity terms, J the
//! right Jacobian of the exponential map.

use crate::dynamics::constraint::Constraints;
use crate::dynamics::residual::{residual, ResidualParts};
use crate::dynamics::{beam, inertia, load, spring};
use crate::kinematics::floating_frame::{FloatingFrame, State};
use crate::kinematics::motion::Motion;
use crate::linalg::Triplets;
use crate::math::{rot_x, skew};
use crate::model::joint::{Endpoint, Pose};
use crate::model::Model;
use nalgebra::Matrix3;
use nalgebra::Vector3;

/// The right Jacobian of the SO(3) exponential, `exp(θ + δ) ≈ exp(θ) exp(J_r(θ) δ)`.
pub fn right_jacobian(theta: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = theta.norm_squared();
    let k = skew(theta);
    let (a, b) = if t2 < 1e-8 {
        (0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0)
    } else {
        let t = t2.sqrt();
        ((1.0 - t.cos()) / t2, (t - t.sin()) / (t2 * t))
    };
    Matrix3::identity() - k * a + k * k * b
}

/// `X J` with J block diagonal: identity on translation columns, `jr[k]` on the
/// rotation columns of body k.
fn times_jacobian(x: &Triplets, jr: &[Matrix3<f64>]) -> Triplets {
    let mut out = Triplets::new(x.nrows, x.ncols);
    out.entries.reserve(3 * x.entries.len());
    for &(r, c, v) in &x.entries {
        if c % 6 < 3 {
            out.push(r, c, v);
            continue;
        }
        let (k, i) = (c / 6, c % 6 - 3);
        for j in 0..3 {
            out.push(r, 6 * k + 3 + j, v * jr[k][(i, j)]);
        }
    }
    out
}

/// Flat system velocities (or accelerations) → the residual's per-body pairs.
pub fn pairs(v: &[f64]) -> Vec<[Vector3<f64>; 2]> {
    v.chunks_exact(6)
        .map(|c| {
            [
                Vector3::new(c[0], c[1], c[2]),
                Vector3::new(c[3], c[4], c[5]),
            ]
        })
        .collect()
}

/// Per-body pairs → flat system vector.
pub fn flat(p: &[[Vector3<f64>; 2]]) -> Vec<f64> {
    p.iter()
        .flat_map(|[a, b]| [a.x, a.y, a.z, b.x, b.y, b.z])
        .collect()
}

/// The [`Motion`] of velocities `v` and accelerations `vdot` (flat, 6 per body).
pub fn motion(v: &[f64], vdot: &[f64]) -> Motion {
    Motion {
        vel: pairs(v),
        acc: pairs(vdot),
    }
}

/// The model's equations of motion with a fixed set of active joints.
#[derive(Clone, Debug)]
pub struct Equations<'m> {
    pub model: &'m Model,
    pub constraints: Constraints,
    /// The floating frame used only for its state-independent increment map
    /// ([`FloatingFrame::apply_increment`]: hub index and blade frames R_ψ).
    increments: FloatingFrame,
}

impl<'m> Equations<'m> {
    pub fn new(model: &'m Model, constraints: Constraints) -> Self {
        let increments = FloatingFrame::new(model, &State::reference(model), true);
        Self {
            model,
            constraints,
            increments,
        }
    }

    /// Turns the frame on body b of every joint whose rotations about the frame x
    /// axis are free — revolute joints about x (rotation mask `[free, constrained,
    /// constrained]`) by the current relative angle about x, joints with all rotations
    /// free (spherical) onto the frame on body a — so that the joint's constraints
    /// keep independent gradients (module docs) and keep their directions in the
    /// frame of body a (the iteration matrix then stays valid while the rotor turns,
    /// see [`super::saddle`]). Each is the same joint: the constraint values do not
    /// change. The multipliers of the turned components are rotated with the frame
    /// (they are only Newton's starting values).
    pub fn rebase_revolutes(&mut self, state: &State, gamma: &mut [f64]) {
        for aj in self.constraints.list.iter_mut() {
            let revolute = aj.mask.rotation == [false, true, true];
            let spherical = aj.mask.rotation == [false, false, false];
            if !revolute && !spherical {
                continue;
            }
            let pose = |e: Endpoint| match e {
                Endpoint::Body(k) => Pose {
                    x: state.x[k],
                    r: state.r[k],
                },
                Endpoint::Ground => Pose::ground(),
            };
            let j = &mut aj.joint;
            let fa = pose(j.a).r * j.frame_a.orientation;
            let fb = pose(j.b).r * j.frame_b.orientation;
            // the turn of frame b, in its own axes
            let turn = if revolute {
                let rel = fb.transpose() * fa;
                rot_x(rel[(2, 1)].atan2(rel[(1, 1)]))
            } else {
                fb.transpose() * fa
            };
            if turn == nalgebra::Matrix3::identity() {
                continue;
            }
            j.frame_b.orientation *= turn;
            // components in the turned frame: the reaction force and moment vectors
            // (b-frame components) seen from the new axes, Tᵀ·f
            let comps = aj.mask.components();
            for base in [0usize, 3] {
                let mut f = nalgebra::Vector3::zeros();
                let mut present = [None; 3];
                for (i, p) in present.iter_mut().enumerate() {
                    *p = comps.iter().position(|&x| x == base + i);
                    if let Some(q) = *p {
                        f[i] = gamma[aj.offset + q];
                    }
                }
                let g = turn.transpose() * f;
                for (i, p) in present.iter().enumerate() {
                    if let Some(q) = *p {
                        gamma[aj.offset + q] = g[i];
                    }
                }
            }
        }
    }

    /// Structural DOFs n and multipliers m.
    pub fn dims(&self) -> (usize, usize) {
        (self.model.dof_count(), self.constraints.count)
    }

    /// `q ∘ exp(dq)` with the exact floating-frame kinematics.
    pub fn advance(&self, state: &State, dq: &[f64]) -> State {
        self.increments.apply_increment(state, dq)
    }

    /// The residual parts at `(state, v, vdot, gamma)`.
    pub fn residual_parts(
        &self,
        state: &State,
        v: &[f64],
        vdot: &[f64],
        gamma: &[f64],
    ) -> ResidualParts {
        let ff = FloatingFrame::new(self.model, state, true);
        residual(
            self.model,
            &ff,
            state,
            &motion(v, vdot),
            &self.constraints,
            gamma,
        )
    }

    /// The total residual [N, N·m].
    pub fn residual(&self, state: &State, v: &[f64], vdot: &[f64], gamma: &[f64]) -> Vec<f64> {
        self.residual_parts(state, v, vdot, gamma).total()
    }

    /// Constraint values C(q) [m, −].
    pub fn constraint_values(&self, state: &State) -> Vec<f64> {
        self.constraints.values(state)
    }

    /// Constraint Jacobian `C_q B` (m × n) at `state`.
    pub fn constraint_jacobian(&self, state: &State) -> Triplets {
        let ff = FloatingFrame::new(self.model, state, true);
        self.constraints
            .jacobian(&ff, state, self.model.dof_count())
    }

    /// Mass matrix M = ∂r/∂v̇ at `state` (exact: the residual is linear in v̇).
    pub fn mass(&self, state: &State, v: &[f64]) -> Triplets {
        let ff = FloatingFrame::new(self.model, state, true);
        let zero = vec![0.0; v.len()];
        inertia::matrices(self.model, &ff, state, &motion(v, &zero)).0
    }

    /// The iteration matrix `S = (K + C_qᵀ-terms) J + c_v C + c_a M` and `(C_qB) J` at
    /// `(state, v, gamma)`, for a step whose position increment is `d`: the
    /// configuration `q_n ∘ exp(d)` moves by `J δd`, J the right Jacobian of the
    /// exponential per body (identity on translations,
    /// `J_r(θ) = I − (1 − cos|θ|)/|θ|² θ̃ + (|θ| − sin|θ|)/|θ|³ θ̃²` on rotations).
    /// With J the frozen matrix stays accurate when every body turns by ~0.3 rad per
    /// step (a rotor at 300 rpm with h = 0.01 s).
    pub fn iteration_matrix(
        &self,
        state: &State,
        v: &[f64],
        gamma: &[f64],
        c_v: f64,
        c_a: f64,
        d: &[f64],
    ) -> (Triplets, Triplets) {
        let model = self.model;
        let n = model.dof_count();
        let ff = FloatingFrame::new(model, state, true);
        let zero = vec![0.0; v.len()];
        let mo = motion(v, &zero);
        let (mass, ri, ki) = inertia::matrices(model, &ff, state, &mo);
        let mut k = beam::consistent_tangent(model, &ff, state);
        k.add_scaled(&ki, 1.0);
        k.add_scaled(&self.constraints.kc(&ff, state, gamma, n), 1.0);
        k.add_scaled(&load::kf(model, &ff, state, n), 1.0);
        let jr: Vec<Matrix3<f64>> = d
            .chunks_exact(6)
            .map(|c| right_jacobian(&Vector3::new(c[3], c[4], c[5])))
            .collect();
        let mut damping = ri;
        if !model.springs.is_empty() {
            let (ks, rs) = spring::matrices(model, &ff, state, &mo);
            k.add_scaled(&ks, 1.0);
            damping.add_scaled(&rs, 1.0);
        }
        let mut s = times_jacobian(&k, &jr);
        s.add_scaled(&damping, c_v);
        let tb = 6 * model.torque_body() + 3;
        s.push(tb, tb, -model.hub_torque.slope * c_v);
        s.add_scaled(&mass, c_a);
        let bq = times_jacobian(&self.constraints.jacobian(&ff, state, n), &jr);
        (s, bq)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::exp_so3;
    use crate::model::samples::paper_rigid_rotor;

    #[test]
    fn right_jacobian_linearizes_the_exponential() {
        for theta in [
            Vector3::new(0.3, -0.2, 0.5),
            Vector3::new(1e-5, 2e-5, -1e-5),
            Vector3::new(0.0, 0.0, 2.5),
        ] {
            let d = Vector3::new(1e-6, -2e-6, 1.5e-6);
            let lhs = exp_so3(&(theta + d));
            let rhs = exp_so3(&theta) * exp_so3(&(right_jacobian(&theta) * d));
            assert!(
                (lhs - rhs).norm() < 1e-11,
                "{theta}: {}",
                (lhs - rhs).norm()
            );
        }
    }

    /// The rigid rotor's root revolute joint turned by 90° about its free axis: its
    /// two rotation rows become parallel; after the rebase they are independent again
    /// and the constraint values are unchanged.
    #[test]
    fn rebasing_keeps_a_revolute_joint_regular_a_quarter_turn_on() {
        let m = paper_rigid_rotor(crate::model::rotor::RootFreedom::XAxis, 1.0).unwrap();
        let mut eq = Equations::new(&m, Constraints::of_model(&m));
        // a rigid quarter turn of the whole rotor about X
        let ff = FloatingFrame::new(&m, &State::reference(&m), true);
        let phi: Vec<f64> = (0..m.dof_count())
            .map(|i| {
                let k = i / 6;
                if i % 6 >= 3 {
                    (m.bodies[k].orientation.transpose() * Vector3::x())[i % 6 - 3]
                } else {
                    0.0
                }
            })
            .collect();
        let turn: Vec<f64> = phi
            .iter()
            .map(|x| x * std::f64::consts::FRAC_PI_2)
            .collect();
        let s = ff.apply_increment(&State::reference(&m), &turn);
        let rows = |eq: &Equations| {
            let j = eq.constraint_jacobian(&s).to_dense();
            // the root joint's rows 3 and 4 (ry, rz) restricted to the hub rotation
            let r = |i: usize| Vector3::new(j[(i, 3)], j[(i, 4)], j[(i, 5)]);
            r(3).cross(&r(4)).norm() / (r(3).norm() * r(4).norm())
        };
        let before = eq.constraint_values(&s);
        assert!(rows(&eq) < 1e-12, "parallel rows expected: {}", rows(&eq));
        let mut gamma = vec![0.0; eq.constraints.count];
        eq.rebase_revolutes(&s, &mut gamma);
        assert!((rows(&eq) - 1.0).abs() < 1e-12, "{}", rows(&eq));
        let after = eq.constraint_values(&s);
        for (a, b) in before.iter().zip(&after) {
            assert!((a - b).abs() < 1e-14, "{a} {b}");
        }
    }
}
