//! Joints: holonomic constraints between two bodies (or a body and ground), with a
//! mask of constrained DOFs, body-local joint frames and Lagrange multipliers.
//!
//! A joint has a frame on each side: on body a the frame `(s_a, S_a)` (origin offset
//! [m] and orientation, both in a's local frame), on body b `(s_b, S_b)`. With
//! `X = x + R s` and `F = R S` the frame origins and orientations (inertial), and
//! `a_k = F_a e_k`, `b_k = F_b e_k`, the constraint components are
//!
//! ```text
//! translation k ∈ {x,y,z}:  C_tk = b_kᵀ (X_a − X_b)             (frame-b components, m)
//! rotation x:               C_rx = −b_yᵀ a_z                      (≈ relative rotation φ_x)
//! rotation y:               C_ry =  b_xᵀ a_z                      (≈ φ_y)
//! rotation z:               C_rz =  b_yᵀ a_x                      (≈ φ_z)
//! ```
//! A revolute joint about the frame x axis constrains `C_t{x,y,z}, C_ry, C_rz`; these
//! stay exact for any finite rotation about x. Each component is a bilinear form
//! of attached vectors and positions, so the Jacobian `C_q` and the tangent stiffness
//! of constraints `K_c = ∂(C_qᵀγ)/∂q` (Sec. 2.2) have closed forms, computed here in
//! the original mixed basis of the two bodies: columns `[δx_a, δθ_a, δx_b, δθ_b]`
//! (translations inertial, virtual rotations local).

use crate::math::skew;
use nalgebra::{Matrix3, SMatrix, Vector3};

/// Either end of a joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Endpoint {
    Body(usize),
    Ground,
}

/// Which relative DOFs a joint removes (true = constrained), in joint-frame axes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DofMask {
    pub translation: [bool; 3],
    pub rotation: [bool; 3],
}

impl DofMask {
    pub const FIXED: DofMask = DofMask {
        translation: [true; 3],
        rotation: [true; 3],
    };
    pub const SPHERICAL: DofMask = DofMask {
        translation: [true; 3],
        rotation: [false; 3],
    };
    /// Revolute about the joint-frame x axis.
    pub const REVOLUTE_X: DofMask = DofMask {
        translation: [true; 3],
        rotation: [false, true, true],
    };

    /// Number of constraint equations.
    pub fn count(&self) -> usize {
        self.translation
            .iter()
            .chain(self.rotation.iter())
            .filter(|&&b| b)
            .count()
    }
    /// The constrained components, as indices 0..6 (0–2 translation, 3–5 rotation).
    pub fn components(&self) -> Vec<usize> {
        (0..6)
            .filter(|&k| {
                if k < 3 {
                    self.translation[k]
                } else {
                    self.rotation[k - 3]
                }
            })
            .collect()
    }
}

/// A joint frame on one body: origin offset and orientation in the body's local frame.
#[derive(Clone, Copy, Debug)]
pub struct JointFrame {
    /// Frame origin [m], body-local.
    pub offset: Vector3<f64>,
    /// Frame orientation (joint frame → body-local).
    pub orientation: Matrix3<f64>,
}

impl JointFrame {
    pub fn identity() -> Self {
        Self {
            offset: Vector3::zeros(),
            orientation: Matrix3::identity(),
        }
    }
}

/// A holonomic joint with Lagrange multipliers, one per constrained component.
#[derive(Clone, Debug)]
pub struct Joint {
    pub name: String,
    pub a: Endpoint,
    pub b: Endpoint,
    pub frame_a: JointFrame,
    pub frame_b: JointFrame,
    pub mask: DofMask,
}

/// Pose of a joint endpoint: position [m] and orientation, inertial.
#[derive(Clone, Copy, Debug)]
pub struct Pose {
    pub x: Vector3<f64>,
    pub r: Matrix3<f64>,
}

impl Pose {
    pub fn ground() -> Self {
        Self {
            x: Vector3::zeros(),
            r: Matrix3::identity(),
        }
    }
}

/// Constraint values, Jacobian rows and tangent stiffness of one joint, in the
/// original mixed basis `[δx_a, δθ_a, δx_b, δθ_b]` (12 columns).
#[derive(Clone, Debug)]
pub struct JointEval {
    /// Constraint values `C` (one per constrained component) [m or −].
    pub c: Vec<f64>,
    /// Jacobian rows `C_q` (one 12-vector per component).
    pub cq: Vec<SMatrix<f64, 1, 12>>,
}

type M12 = SMatrix<f64, 12, 12>;

fn put(k: &mut M12, r: usize, c: usize, m: &Matrix3<f64>) {
    k.fixed_view_mut::<3, 3>(r, c).add_assign(m);
}

trait AddAssign3 {
    fn add_assign(&mut self, m: &Matrix3<f64>);
}
impl<S: nalgebra::StorageMut<f64, nalgebra::U3, nalgebra::U3>> AddAssign3
    for nalgebra::Matrix<f64, nalgebra::U3, nalgebra::U3, S>
{
    fn add_assign(&mut self, m: &Matrix3<f64>) {
        for i in 0..3 {
            for j in 0..3 {
                self[(i, j)] += m[(i, j)];
            }
        }
    }
}

impl Joint {
    /// A fixed joint (all six relative DOFs removed).
    pub fn fixed(
        name: &str,
        a: Endpoint,
        b: Endpoint,
        frame_a: JointFrame,
        frame_b: JointFrame,
    ) -> Self {
        Self {
            name: name.into(),
            a,
            b,
            frame_a,
            frame_b,
            mask: DofMask::FIXED,
        }
    }
    /// A revolute joint about the joint-frame x axis.
    pub fn revolute(
        name: &str,
        a: Endpoint,
        b: Endpoint,
        frame_a: JointFrame,
        frame_b: JointFrame,
    ) -> Self {
        Self {
            name: name.into(),
            a,
            b,
            frame_a,
            frame_b,
            mask: DofMask::REVOLUTE_X,
        }
    }
    /// A spherical joint (translations removed, rotations free).
    pub fn spherical(
        name: &str,
        a: Endpoint,
        b: Endpoint,
        frame_a: JointFrame,
        frame_b: JointFrame,
    ) -> Self {
        Self {
            name: name.into(),
            a,
            b,
            frame_a,
            frame_b,
            mask: DofMask::SPHERICAL,
        }
    }

    /// The attached-vector pair `(u on b, w on a)` (local components) of rotational
    /// component `k`, such that `C_rk = (R_b u)ᵀ (R_a w)`.
    fn rotation_pair(&self, k: usize) -> (Vector3<f64>, Vector3<f64>) {
        let sb = &self.frame_b.orientation;
        let sa = &self.frame_a.orientation;
        match k {
            0 => (-(sb * Vector3::y()), sa * Vector3::z()),
            1 => (sb * Vector3::x(), sa * Vector3::z()),
            _ => (sb * Vector3::y(), sa * Vector3::x()),
        }
    }

    /// Constraint values and Jacobian rows for the given poses, `mask` components.
    pub fn evaluate(&self, pa: &Pose, pb: &Pose, mask: &DofMask) -> JointEval {
        let mut c = Vec::new();
        let mut cq = Vec::new();
        let ya = pa.x + pa.r * self.frame_a.offset;
        let y = ya - pb.x; // X_a − x_b
        for k in mask.components() {
            let mut row = SMatrix::<f64, 1, 12>::zeros();
            if k < 3 {
                let u = self.frame_b.orientation.column(k).into_owned();
                let bk = pb.r * u;
                c.push(bk.dot(&(ya - pb.x - pb.r * self.frame_b.offset)));
                let g_xa = bk;
                let g_ta = self.frame_a.offset.cross(&(pa.r.transpose() * bk));
                let g_tb = u.cross(&(pb.r.transpose() * y));
                for i in 0..3 {
                    row[i] = g_xa[i];
                    row[3 + i] = g_ta[i];
                    row[6 + i] = -g_xa[i];
                    row[9 + i] = g_tb[i];
                }
            } else {
                let (u, w) = self.rotation_pair(k - 3);
                let bu = pb.r * u;
                let aw = pa.r * w;
                c.push(bu.dot(&aw));
                let g_ta = w.cross(&(pa.r.transpose() * bu));
                let g_tb = u.cross(&(pb.r.transpose() * aw));
                for i in 0..3 {
                    row[3 + i] = g_ta[i];
                    row[9 + i] = g_tb[i];
                }
            }
            cq.push(row);
        }
        JointEval { c, cq }
    }

    /// Tangent stiffness of constraints `K_c = ∂(C_qᵀγ)/∂q` (12×12, original mixed
    /// basis), for multipliers `gamma` ordered as `mask.components()`.
    pub fn kc(&self, pa: &Pose, pb: &Pose, mask: &DofMask, gamma: &[f64]) -> M12 {
        let mut k = M12::zeros();
        let ya = pa.x + pa.r * self.frame_a.offset;
        let y = ya - pb.x;
        let sa = skew(&self.frame_a.offset);
        for (idx, comp) in mask.components().into_iter().enumerate() {
            let g = gamma[idx];
            if g == 0.0 {
                continue;
            }
            if comp < 3 {
                let u = self.frame_b.orientation.column(comp).into_owned();
                let bk = pb.r * u;
                let su = skew(&u);
                // g_xa = b_k, g_xb = −b_k: depend on θ_b.
                put(&mut k, 0, 9, &(-(pb.r * su) * g));
                put(&mut k, 6, 9, &((pb.r * su) * g));
                // g_θa = s̃_a R_aᵀ b_k
                put(&mut k, 3, 3, &(sa * skew(&(pa.r.transpose() * bk)) * g));
                put(&mut k, 3, 9, &(-(sa * pa.r.transpose() * pb.r * su) * g));
                // g_θb = ũ R_bᵀ y
                put(&mut k, 9, 9, &(su * skew(&(pb.r.transpose() * y)) * g));
                put(&mut k, 9, 0, &(su * pb.r.transpose() * g));
                put(&mut k, 9, 6, &(-(su * pb.r.transpose()) * g));
                put(&mut k, 9, 3, &(-(su * pb.r.transpose() * pa.r * sa) * g));
            } else {
                let (u, w) = self.rotation_pair(comp - 3);
                let su = skew(&u);
                let sw = skew(&w);
                let rab = pa.r.transpose() * pb.r;
                put(&mut k, 3, 3, &(sw * skew(&(rab * u)) * g));
                put(&mut k, 3, 9, &(-(sw * rab * su) * g));
                put(&mut k, 9, 9, &(su * skew(&(rab.transpose() * w)) * g));
                put(&mut k, 9, 3, &(-(su * rab.transpose() * sw) * g));
            }
        }
        k
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::exp_so3;

    fn perturb(p: &Pose, d: &[f64]) -> Pose {
        Pose {
            x: p.x + Vector3::new(d[0], d[1], d[2]),
            r: p.r * exp_so3(&Vector3::new(d[3], d[4], d[5])),
        }
    }

    fn sample_joint() -> (Joint, Pose, Pose) {
        let j = Joint::fixed(
            "j",
            Endpoint::Body(0),
            Endpoint::Body(1),
            JointFrame {
                offset: Vector3::new(0.3, -0.1, 0.2),
                orientation: exp_so3(&Vector3::new(0.1, 0.2, -0.3)),
            },
            JointFrame {
                offset: Vector3::new(-0.2, 0.4, 0.1),
                orientation: exp_so3(&Vector3::new(-0.2, 0.1, 0.4)),
            },
        );
        let pa = Pose {
            x: Vector3::new(1.0, 0.5, -0.2),
            r: exp_so3(&Vector3::new(0.3, -0.4, 0.2)),
        };
        let pb = Pose {
            x: Vector3::new(0.7, 0.2, 0.1),
            r: exp_so3(&Vector3::new(-0.1, 0.5, 0.3)),
        };
        (j, pa, pb)
    }

    #[test]
    fn jacobian_matches_central_differences() {
        let (j, pa, pb) = sample_joint();
        let e = j.evaluate(&pa, &pb, &DofMask::FIXED);
        let h = 1e-6;
        for col in 0..12 {
            let mut d = [0.0; 12];
            d[col] = h;
            let (ap, bp) = (perturb(&pa, &d[..6]), perturb(&pb, &d[6..]));
            d[col] = -h;
            let (am, bm) = (perturb(&pa, &d[..6]), perturb(&pb, &d[6..]));
            let cp = j.evaluate(&ap, &bp, &DofMask::FIXED).c;
            let cm = j.evaluate(&am, &bm, &DofMask::FIXED).c;
            for r in 0..6 {
                let fd = (cp[r] - cm[r]) / (2.0 * h);
                assert!(
                    (fd - e.cq[r][col]).abs() < 1e-8,
                    "row {r} col {col}: {fd} vs {}",
                    e.cq[r][col]
                );
            }
        }
    }

    #[test]
    fn kc_matches_central_differences_of_cq_transpose_gamma() {
        let (j, pa, pb) = sample_joint();
        let gamma = [1.5, -0.7, 2.0, 0.4, -1.1, 0.9];
        let f = |a: &Pose, b: &Pose| {
            let e = j.evaluate(a, b, &DofMask::FIXED);
            let mut v = SMatrix::<f64, 12, 1>::zeros();
            for (r, row) in e.cq.iter().enumerate() {
                v += row.transpose() * gamma[r];
            }
            v
        };
        let k = j.kc(&pa, &pb, &DofMask::FIXED, &gamma);
        let h = 1e-6;
        let scale = k.abs().max();
        for col in 0..12 {
            let mut d = [0.0; 12];
            d[col] = h;
            let vp = f(&perturb(&pa, &d[..6]), &perturb(&pb, &d[6..]));
            d[col] = -h;
            let vm = f(&perturb(&pa, &d[..6]), &perturb(&pb, &d[6..]));
            let fd = (vp - vm) / (2.0 * h);
            for r in 0..12 {
                assert!(
                    (fd[r] - k[(r, col)]).abs() < 1e-7 * scale,
                    "({r},{col}): fd {} vs {}",
                    fd[r],
                    k[(r, col)]
                );
            }
        }
    }

    #[test]
    fn revolute_rotation_constraints_hold_for_finite_rotation_about_x() {
        let j = Joint::revolute(
            "r",
            Endpoint::Body(0),
            Endpoint::Ground,
            JointFrame::identity(),
            JointFrame::identity(),
        );
        let pa = Pose {
            x: Vector3::zeros(),
            r: exp_so3(&Vector3::new(1.2, 0.0, 0.0)),
        };
        let e = j.evaluate(&pa, &Pose::ground(), &j.mask);
        assert_eq!(e.c.len(), 5);
        assert!(e.c.iter().all(|v| v.abs() < 1e-15));
    }
}
