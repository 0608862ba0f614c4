//! Scalars of the Krylov–Schur iteration: the complex type, the basis scalar
//! ([`Field`]: `f64` for a real shift, `Complex64` otherwise), norms and the
//! deterministic start-vector generator.

use super::operator::ShiftInvertOperator;
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef};
pub use num_complex::Complex64;

pub(super) type C = Complex64;
pub(super) const ZERO: C = C::new(0.0, 0.0);
pub(super) const ONE: C = C::new(1.0, 0.0);

pub(super) fn norm2(x: &[C]) -> f64 {
    x.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt()
}

/// SplitMix64 pseudo-random generator (deterministic start vectors).
pub(super) struct SplitMix64(pub(super) u64);

impl SplitMix64 {
    pub(super) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[-1, 1)`.
    pub(super) fn next_signed(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (2.0 / (1u64 << 53) as f64) - 1.0
    }
}

pub(super) fn abs1(z: C) -> f64 {
    z.re.abs() + z.im.abs()
}

/// Scalar of the Krylov basis: `f64` for a real shift (the operator is then
/// real and so is the basis), `Complex64` otherwise.
pub(super) trait Field: crate::linalg::sparse_lu::Scalar {
    const REAL: bool;
    fn from_c(z: C) -> Self;
    fn to_c(self) -> C;
    fn scale(self, s: f64) -> Self;
    fn abs2(self) -> f64;
    fn finite(self) -> bool;
    /// `y ← OP x`.
    fn op_apply(op: &mut ShiftInvertOperator<'_>, x: &[Self], y: &mut [Self]);
    /// `x ← V y` for a complex coefficient vector `y`.
    fn combine(v: MatRef<'_, Self>, y: &[C], x: &mut [C]);
}

impl Field for f64 {
    const REAL: bool = true;
    fn from_c(z: C) -> Self {
        z.re
    }
    fn to_c(self) -> C {
        C::new(self, 0.0)
    }
    fn scale(self, s: f64) -> Self {
        self * s
    }
    fn abs2(self) -> f64 {
        self * self
    }
    fn finite(self) -> bool {
        self.is_finite()
    }
    fn op_apply(op: &mut ShiftInvertOperator<'_>, x: &[Self], y: &mut [Self]) {
        op.apply_real(x, y);
    }
    fn combine(v: MatRef<'_, Self>, y: &[C], x: &mut [C]) {
        let mm = y.len();
        let y2 = Mat::from_fn(mm, 2, |i, j| if j == 0 { y[i].re } else { y[i].im });
        let mut x2 = Mat::<f64>::zeros(v.nrows(), 2);
        matmul(
            x2.as_mut(),
            Accum::Replace,
            v,
            y2.as_ref(),
            1.0,
            // sequential, as the Gram–Schmidt products (arnoldi.rs)
            faer::Par::Seq,
        );
        for (i, xi) in x.iter_mut().enumerate() {
            *xi = C::new(x2[(i, 0)], x2[(i, 1)]);
        }
    }
}

impl Field for C {
    const REAL: bool = false;
    fn from_c(z: C) -> Self {
        z
    }
    fn to_c(self) -> C {
        self
    }
    fn scale(self, s: f64) -> Self {
        self * s
    }
    fn abs2(self) -> f64 {
        self.norm_sqr()
    }
    fn finite(self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }
    fn op_apply(op: &mut ShiftInvertOperator<'_>, x: &[Self], y: &mut [Self]) {
        op.apply(x, y);
    }
    fn combine(v: MatRef<'_, Self>, y: &[C], x: &mut [C]) {
        let n = v.nrows();
        matmul(
            MatMut::from_column_major_slice_mut(x, n, 1),
            Accum::Replace,
            v,
            MatRef::from_column_major_slice(y, y.len(), 1),
            ONE,
            // sequential, as the Gram–Schmidt products (arnoldi.rs)
            faer::Par::Seq,
        );
    }
}

pub(super) fn norm2_t<T: Field>(x: &[T]) -> f64 {
    x.iter().map(|v| v.abs2()).sum::<f64>().sqrt()
}
