//! Small 3-D rotation algebra shared by every stage (nalgebra fixed-size types).
//!
//! Conventions: `skew(a) b = a × b`; rotation tensors map local components to
//! parent components; virtual rotations are *local* (right) increments,
//! `R ← R·exp(skew(δθ))`, as in the paper's mixed basis (Eq. 1).

use nalgebra::{Matrix3, Vector3};

pub mod dual;
pub mod jet;
pub mod number;
pub use dual::{Dual, Real};
pub use jet::Jet;
pub use number::{short, Short, ShortList};

/// The skew-symmetric cross-product matrix `ã` with `ã b = a × b`.
pub fn skew<T: Real>(a: &Vector3<T>) -> Matrix3<T> {
    let z = T::zero();
    Matrix3::new(z, -a.z, a.y, a.z, z, -a.x, -a.y, a.x, z)
}

/// The axial vector of the skew part of `m`: `vect(ã) = a`.
pub fn vect<T: Real>(m: &Matrix3<T>) -> Vector3<T> {
    Vector3::new(
        (m[(2, 1)] - m[(1, 2)]) * 0.5,
        (m[(0, 2)] - m[(2, 0)]) * 0.5,
        (m[(1, 0)] - m[(0, 1)]) * 0.5,
    )
}

/// `a b` for 3×3 matrices of any [`Real`]: each entry `a_i0 b_0j + a_i1 b_1j +
/// a_i2 b_2j` summed in that order, the value of nalgebra's product (which reaches
/// [`Jet`]s through a general kernel that copies every operand: 5× the arithmetic).
pub fn mul3<T: Real>(a: &Matrix3<T>, b: &Matrix3<T>) -> Matrix3<T> {
    Matrix3::from_fn(|i, j| a[(i, 0)] * b[(0, j)] + a[(i, 1)] * b[(1, j)] + a[(i, 2)] * b[(2, j)])
}

/// `√(a·a)` for any [`Real`] scalar (nalgebra's `norm` needs a `ComplexField`).
pub fn norm<T: Real>(a: &Vector3<T>) -> T {
    a.dot(a).sqrt()
}

/// Rodrigues' formula: the rotation tensor `exp(θ̃)` of the rotation vector `θ` [rad].
/// Below |θ| = 1e-6 the coefficients are their Taylor series in |θ|², so the
/// formula stays differentiable (dual numbers) at θ = 0.
pub fn exp_so3<T: Real>(theta: &Vector3<T>) -> Matrix3<T> {
    let t2 = theta.dot(theta);
    let k = skew(theta);
    let (a, b) = if t2.re() < 1e-12 {
        (
            T::one() - t2 * (1.0 / 6.0) + t2 * t2 * (1.0 / 120.0),
            T::cst(0.5) - t2 * (1.0 / 24.0) + t2 * t2 * (1.0 / 720.0),
        )
    } else {
        let t = t2.sqrt();
        (t.sin() / t, (T::one() - t.cos()) / t2)
    };
    Matrix3::identity() + k * a + mul3(&k, &k) * b
}

/// `exp(θ̃) − I` without cancellation: `θ̃ sin|θ|/|θ| + θ̃² (1 − cos|θ|)/|θ|²`, with
/// `1 − cos t = 2 sin²(t/2)`.
pub fn exp_so3_minus_identity(theta: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = theta.dot(theta);
    let k = skew(theta);
    let (a, b) = if t2 < 1e-12 {
        (
            1.0 - t2 / 6.0 + t2 * t2 / 120.0,
            0.5 - t2 / 24.0 + t2 * t2 / 720.0,
        )
    } else {
        let t = t2.sqrt();
        let h = (0.5 * t).sin();
        (t.sin() / t, 2.0 * h * h / t2)
    };
    k * a + k * k * b
}

/// The rotation vector `θ` [rad] of a rotation tensor (inverse of [`exp_so3`]), |θ| < π.
///
/// With `v = vect(R) = sin|θ| n` and `c = cos|θ|`: `|θ| = atan2(|v|, c)` (accurate at
/// every angle, unlike `acos c` near 0) and `θ = v |θ|/|v|`; below |v| = 1e-6 the
/// factor is the series `asin(s)/s = 1 + s²/6 + 3s⁴/40`, differentiable at R = I.
pub fn log_so3<T: Real>(r: &Matrix3<T>) -> Vector3<T> {
    let c = (r.trace() - T::one()) * 0.5;
    let v = vect(r);
    let s2 = v.dot(&v);
    if c.re() > 0.0 && s2.re() < 1e-12 {
        return v * (T::one() + s2 * (1.0 / 6.0) + s2 * s2 * (3.0 / 40.0));
    }
    if c.re() > -1.0 + 1e-10 {
        let s = s2.sqrt();
        return v * (s.atan2(c) / s);
    }
    // Near π: take the axis from the symmetric part, (R + I)/2 = n nᵀ.
    let t = T::cst(std::f64::consts::PI);
    let sym = (r + Matrix3::identity()) * T::cst(0.5);
    let mut best = (0, -1.0_f64);
    for j in 0..3 {
        let n2: f64 = sym.column(j).dot(&sym.column(j)).re();
        if n2 > best.1 {
            best = (j, n2);
        }
    }
    let col: Vector3<T> = sym.column(best.0).into_owned();
    col * (t / norm(&col))
}

/// Rotation about the X axis by `psi` [rad].
pub fn rot_x(psi: f64) -> Matrix3<f64> {
    let (s, c) = psi.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// The smallest rotation taking unit vector `a` onto unit vector `b`:
/// `R = I + ṽ + ṽ²/(1 + c)` with `v = a × b`, `c = a·b` (exact for unit vectors,
/// rational, hence differentiable everywhere except at `b = −a`).
pub fn rotation_between<T: Real>(a: &Vector3<T>, b: &Vector3<T>) -> Matrix3<T> {
    let c = a.dot(b);
    if c.re() > -1.0 + 1e-8 {
        let k = skew(&a.cross(b));
        return Matrix3::identity() + k + mul3(&k, &k) / (T::one() + c);
    }
    // Opposite vectors: rotate by π about any axis normal to a.
    let trial = if a.x.re().abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let axis = a.cross(&trial);
    exp_so3(&(axis * (T::cst(std::f64::consts::PI) / norm(&axis))))
}

/// A rotation tensor from an orthonormal triad given as its columns (x, y, z axes).
pub fn frame_from_axes(x: Vector3<f64>, y: Vector3<f64>, z: Vector3<f64>) -> Matrix3<f64> {
    Matrix3::from_columns(&[x, y, z])
}

/// The median of `xs` (the mean of the middle two for an even count; `xs` is
/// sorted in place), `None` when empty.
pub fn median(xs: &mut [f64]) -> Option<f64> {
    xs.sort_by(f64::total_cmp);
    let n = xs.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(xs[n / 2]),
        _ => Some(0.5 * (xs[n / 2 - 1] + xs[n / 2])),
    }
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
