//! A rotational spring–damper between two bodies (or a body and ground) about a
//! joint axis: hinge springs and dampers of articulated blades, the low-speed shaft
//! of a drivetrain.
//!
//! Each side carries a frame (orientation in its body's local frame, [`Self::frame_a`],
//! [`Self::frame_b`]) whose x axis is the spring axis and whose y axis is a reference
//! direction; the two frames coincide at the reference configuration. With
//! `n = R_b S_b e_x`, `u_b = R_b S_b e_y`, `u_a = R_a S_a e_y` (inertial), the angle of
//! a relative to b about the axis is
//!
//! ```text
//! φ = atan2(s, c),   s = n·(u_b × u_a),   c = u_b·u_a        [rad]
//! ```
//! exact for any finite rotation about the axis. With inertial rotation increments
//! `w_k = R_k δθ_k` (local increments δθ_k, the paper's mixed basis) its gradient is
//!
//! ```text
//! ∂φ/∂w_a = [c u_a×(n×u_b) − s u_a×u_b] / (s² + c²)
//! ∂φ/∂w_b = [c (n×(u_b×u_a) + u_b×(u_a×n)) − s u_b×u_a] / (s² + c²)
//! ```
//! (their sum vanishes by the Jacobi identity: a rigid rotation of both bodies leaves
//! φ unchanged), and the angular rate is `φ̇ = ∂φ/∂w_a·R_aω_a + ∂φ/∂w_b·R_bω_b` (ω_k
//! local angular velocities). The element adds to the residual (internal-force sign,
//! like the beam's `f_int`) the generalized force on the rotation DOFs
//!
//! ```text
//! f_θk = [k (φ − φ₀) + d φ̇] R_kᵀ ∂φ/∂w_k              [N·m]
//! ```
//! — the gradient of `½k(φ − φ₀)²` plus the dissipative moment of `½dφ̇²`. Its
//! linearization is a named stiffness `K_s = ∂f/∂θ` (at fixed local ω, computed by
//! forward-mode automatic differentiation of the very same code, exact to
//! round-off) and a named damping `R_s = ∂f/∂ω = d g gᵀ` (`g = [R_aᵀ∂φ/∂w_a;
//! R_bᵀ∂φ/∂w_b]`). At a steady spin φ̇ = 0 (both sides turn with the hub), so the
//! damper's part of `K_s` comes only from the velocity-level convention; the
//! consistent formulation adds `R_s S` and it cancels (see
//! [`crate::linearize::inertia::rotation_kinematics`]).

use super::joint::Endpoint;
use crate::math::{exp_so3, Dual, Real};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// A rotational spring–damper about a joint axis.
#[derive(Clone, Debug, PartialEq)]
pub struct SpringDamper {
    pub name: String,
    /// Body a (the angle is a's rotation relative to b).
    pub a: usize,
    pub b: Endpoint,
    /// Spring frame on a (x = axis, y = reference direction), a-local.
    pub frame_a: Matrix3<f64>,
    /// Spring frame on b, b-local (ground: inertial).
    pub frame_b: Matrix3<f64>,
    /// Rotational stiffness k [N·m/rad].
    pub stiffness: f64,
    /// Rotational damping d [N·m·s/rad].
    pub damping: f64,
    /// Unloaded angle φ₀ [rad].
    pub rest_angle: f64,
}

/// The rotation DOFs an element acts on, for scattering: `[θ_a, θ_b]` (θ_b absent
/// when b is ground).
pub type Gen6 = SVector<f64, 6>;

impl SpringDamper {
    /// The angle φ [rad] and its gradients `R_kᵀ ∂φ/∂w_k` [1/rad·rad] (local
    /// components) for body orientations `ra`, `rb` (local → inertial).
    pub fn angle<T: Real>(&self, ra: &Matrix3<T>, rb: &Matrix3<T>) -> (T, Vector3<T>, Vector3<T>) {
        let fa = ra * self.frame_a.map(T::cst);
        let fb = rb * self.frame_b.map(T::cst);
        let n: Vector3<T> = fb.column(0).into_owned();
        let ub: Vector3<T> = fb.column(1).into_owned();
        let ua: Vector3<T> = fa.column(1).into_owned();
        let s = n.dot(&ub.cross(&ua));
        let c = ub.dot(&ua);
        let q = s * s + c * c;
        let ga = (ua.cross(&n.cross(&ub)) * c - ua.cross(&ub) * s) / q;
        let gb = ((n.cross(&ub.cross(&ua)) + ub.cross(&ua.cross(&n))) * c - ub.cross(&ua) * s) / q;
        (s.atan2(c), ra.transpose() * ga, rb.transpose() * gb)
    }

    /// The generalized force `[f_θa, f_θb]` [N·m] for orientations `ra`, `rb` and
    /// local angular velocities `wa`, `wb` [rad/s] (module docs).
    pub fn force<T: Real>(
        &self,
        ra: &Matrix3<T>,
        rb: &Matrix3<T>,
        wa: &Vector3<T>,
        wb: &Vector3<T>,
    ) -> SVector<T, 6> {
        let (phi, ga, gb) = self.angle(ra, rb);
        let rate = ga.dot(wa) + gb.dot(wb);
        let m = (phi - T::cst(self.rest_angle)) * self.stiffness + rate * self.damping;
        let mut f = SVector::<T, 6>::zeros();
        for i in 0..3 {
            f[i] = ga[i] * m;
            f[3 + i] = gb[i] * m;
        }
        f
    }

    /// `K_s = ∂f/∂[θ_a, θ_b]` (6×6, local rotation increments `R ← R exp(δθ̃)`) at
    /// fixed local angular velocities, by forward-mode automatic differentiation.
    pub fn stiffness_matrix(
        &self,
        ra: &Matrix3<f64>,
        rb: &Matrix3<f64>,
        wa: &Vector3<f64>,
        wb: &Vector3<f64>,
    ) -> SMatrix<f64, 6, 6> {
        let lift = |m: &Matrix3<f64>| m.map(Dual::cst);
        let (wa2, wb2) = (wa.map(Dual::cst), wb.map(Dual::cst));
        let mut k = SMatrix::<f64, 6, 6>::zeros();
        for col in 0..6 {
            let mut d = [Dual::cst(0.0); 6];
            d[col] = Dual::new(0.0, 1.0);
            let ra2 = lift(ra) * exp_so3(&Vector3::new(d[0], d[1], d[2]));
            let rb2 = lift(rb) * exp_so3(&Vector3::new(d[3], d[4], d[5]));
            let f = self.force(&ra2, &rb2, &wa2, &wb2);
            k.set_column(col, &f.map(|x| x.du));
        }
        k
    }

    /// `R_s = ∂f/∂[ω_a, ω_b] = d g gᵀ` (6×6).
    pub fn damping_matrix(&self, ra: &Matrix3<f64>, rb: &Matrix3<f64>) -> SMatrix<f64, 6, 6> {
        let (_, ga, gb) = self.angle(ra, rb);
        let g = Gen6::new(ga.x, ga.y, ga.z, gb.x, gb.y, gb.z);
        g * g.transpose() * self.damping
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn element() -> SpringDamper {
        SpringDamper {
            name: "s".into(),
            a: 0,
            b: Endpoint::Body(1),
            frame_a: exp_so3(&Vector3::new(0.1, -0.3, 0.2)),
            frame_b: exp_so3(&Vector3::new(-0.2, 0.1, 0.4)),
            stiffness: 3.0e4,
            damping: 250.0,
            rest_angle: 0.05,
        }
    }

    /// Orientations whose spring frames differ by a rotation `phi` about the axis
    /// plus a small off-axis rotation `off`.
    fn poses(e: &SpringDamper, phi: f64, off: Vector3<f64>) -> (Matrix3<f64>, Matrix3<f64>) {
        let rb = exp_so3(&Vector3::new(0.3, 0.7, -0.2));
        // R_a S_a = R_b S_b exp(φ e_x + off)
        let ra = rb * e.frame_b * exp_so3(&(Vector3::x() * phi + off)) * e.frame_a.transpose();
        (ra, rb)
    }

    #[test]
    fn angle_is_exact_about_the_axis_and_gradient_matches_fd() {
        let e = element();
        for phi in [0.0, 0.4, -2.5] {
            let (ra, rb) = poses(&e, phi, Vector3::zeros());
            let (a, _, _) = e.angle(&ra, &rb);
            assert!((a - phi).abs() < 1e-14, "{a} vs {phi}");
        }
        let (ra, rb) = poses(&e, 0.7, Vector3::new(0.0, 0.05, -0.03));
        let (_, ga, gb) = e.angle(&ra, &rb);
        let h = 1e-6;
        for k in 0..6 {
            let mut d = [0.0; 6];
            d[k] = h;
            let p = |s: f64| {
                let ra2 = ra * exp_so3(&(Vector3::new(d[0], d[1], d[2]) * s));
                let rb2 = rb * exp_so3(&(Vector3::new(d[3], d[4], d[5]) * s));
                e.angle(&ra2, &rb2).0
            };
            let fd = (p(1.0) - p(-1.0)) / (2.0 * h);
            let g = if k < 3 { ga[k] } else { gb[k - 3] };
            assert!((fd - g).abs() < 1e-9, "{k}: {fd} vs {g}");
        }
        // a rigid rotation of both sides: gradients cancel in inertial components
        assert!((ra * ga + rb * gb).norm() < 1e-14);
    }

    /// `K_s` and `R_s` against central differences of the force.
    #[test]
    fn tangents_match_finite_differences() {
        let e = element();
        let (ra, rb) = poses(&e, 0.3, Vector3::new(0.02, -0.01, 0.04));
        let (wa, wb) = (Vector3::new(0.2, -1.0, 3.0), Vector3::new(0.1, 0.5, 2.0));
        let k = e.stiffness_matrix(&ra, &rb, &wa, &wb);
        let r = e.damping_matrix(&ra, &rb);
        let h = 1e-6;
        for col in 0..6 {
            let mut d = [0.0; 6];
            d[col] = h;
            let dv = |i: usize| Vector3::new(d[i], d[i + 1], d[i + 2]);
            let fk = |s: f64| {
                e.force(
                    &(ra * exp_so3(&(dv(0) * s))),
                    &(rb * exp_so3(&(dv(3) * s))),
                    &wa,
                    &wb,
                )
            };
            // the force is linear in ω: a large step has no truncation error and
            // keeps the rounding of the spring moment (k·φ ≫ d·ω) small
            let hr = 1e3;
            let fr = |s: f64| e.force(&ra, &rb, &(wa + dv(0) * hr * s), &(wb + dv(3) * hr * s));
            let kfd = (fk(1.0) - fk(-1.0)) / (2.0 * h);
            let rfd = (fr(1.0) - fr(-1.0)) / (2.0 * h * hr);
            assert!(
                (kfd - k.column(col)).norm() < 1e-6 * k.norm(),
                "K col {col}"
            );
            assert!(
                (rfd - r.column(col)).norm() < 1e-9 * r.norm(),
                "R col {col}"
            );
        }
        // symmetric spring part where the damper is idle (equal inertial ω)
        let w = Vector3::new(0.0, 0.0, 2.0);
        let (wa, wb) = (ra.transpose() * w, rb.transpose() * w);
        let f = e.force(&ra, &rb, &wa, &wb);
        let (phi, ga, gb) = e.angle(&ra, &rb);
        let m = e.stiffness * (phi - e.rest_angle);
        assert!((f - Gen6::new(ga.x, ga.y, ga.z, gb.x, gb.y, gb.z) * m).norm() < 1e-9);
    }
}
