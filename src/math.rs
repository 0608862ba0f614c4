//! Small 3-D rotation algebra shared by every stage (nalgebra fixed-size types).
//!
//! Conventions: `skew(a) b = a × b`; rotation tensors map local components to
//! parent components; virtual rotations are *local* (right) increments,
//! `R ← R·exp(skew(δθ))`, as in the paper's mixed basis (Eq. 1).

use nalgebra::{Matrix3, Vector3};

/// The skew-symmetric cross-product matrix `ã` with `ã b = a × b`.
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// The axial vector of the skew part of `m`: `vect(ã) = a`.
pub fn vect(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        0.5 * (m[(2, 1)] - m[(1, 2)]),
        0.5 * (m[(0, 2)] - m[(2, 0)]),
        0.5 * (m[(1, 0)] - m[(0, 1)]),
    )
}

/// Rodrigues' formula: the rotation tensor `exp(θ̃)` of the rotation vector `θ` [rad].
pub fn exp_so3(theta: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = theta.norm_squared();
    let t = t2.sqrt();
    let k = skew(theta);
    let (a, b) = if t < 1e-6 {
        (
            1.0 - t2 / 6.0 + t2 * t2 / 120.0,
            0.5 - t2 / 24.0 + t2 * t2 / 720.0,
        )
    } else {
        (t.sin() / t, (1.0 - t.cos()) / t2)
    };
    Matrix3::identity() + k * a + k * k * b
}

/// The rotation vector `θ` [rad] of a rotation tensor (inverse of [`exp_so3`]), |θ| < π.
pub fn log_so3(r: &Matrix3<f64>) -> Vector3<f64> {
    let c = ((r.trace() - 1.0) * 0.5).clamp(-1.0, 1.0);
    let t = c.acos();
    let v = vect(r);
    if t < 1e-6 {
        v * (1.0 + t * t / 6.0)
    } else if t < std::f64::consts::PI - 1e-6 {
        v * (t / t.sin())
    } else {
        // Near π: take the axis from the symmetric part.
        let s = (r + Matrix3::identity()) * 0.5;
        let mut axis = Vector3::zeros();
        let mut best = -1.0;
        for j in 0..3 {
            let col = s.column(j).into_owned();
            if col.norm() > best {
                best = col.norm();
                axis = col.normalize();
            }
        }
        axis * t
    }
}

/// Rotation about the X axis by `psi` [rad].
pub fn rot_x(psi: f64) -> Matrix3<f64> {
    let (s, c) = psi.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// The smallest rotation taking unit vector `a` onto unit vector `b`.
pub fn rotation_between(a: &Vector3<f64>, b: &Vector3<f64>) -> Matrix3<f64> {
    let v = a.cross(b);
    let c = a.dot(b);
    let s = v.norm();
    if s < 1e-14 {
        if c > 0.0 {
            return Matrix3::identity();
        }
        // Opposite vectors: rotate by π about any axis normal to a.
        let trial = if a.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let axis = a.cross(&trial).normalize();
        return exp_so3(&(axis * std::f64::consts::PI));
    }
    exp_so3(&(v * (s.atan2(c) / s)))
}

/// A rotation tensor from an orthonormal triad given as its columns (x, y, z axes).
pub fn frame_from_axes(x: Vector3<f64>, y: Vector3<f64>, z: Vector3<f64>) -> Matrix3<f64> {
    Matrix3::from_columns(&[x, y, z])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_log_round_trip() {
        for v in [
            Vector3::new(0.3, -0.2, 0.9),
            Vector3::new(1e-9, 2e-9, -1e-9),
            Vector3::new(0.0, 0.0, 3.0),
        ] {
            let r = exp_so3(&v);
            assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-14);
            assert!((log_so3(&r) - v).norm() < 1e-12, "{v:?}");
        }
    }

    #[test]
    fn skew_is_cross_product_and_vect_inverts_it() {
        let a = Vector3::new(1.0, 2.0, 3.0);
        let b = Vector3::new(-0.5, 0.25, 4.0);
        assert!((skew(&a) * b - a.cross(&b)).norm() < 1e-15);
        assert!((vect(&skew(&a)) - a).norm() < 1e-15);
    }

    #[test]
    fn rotation_between_maps_a_to_b() {
        let a = Vector3::new(1.0, 0.2, -0.3).normalize();
        let b = Vector3::new(-0.1, 1.0, 0.4).normalize();
        assert!((rotation_between(&a, &b) * a - b).norm() < 1e-14);
        assert!((rotation_between(&a, &(-a)) * a + a).norm() < 1e-14);
        assert!((rot_x(0.5) - exp_so3(&(Vector3::x() * 0.5))).norm() < 1e-15);
    }
}
