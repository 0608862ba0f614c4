//! Forward-mode automatic differentiation along `N` directions at once: a value and
//! its `N` directional derivatives, `re + Σ du_k ε_k` (`ε_k ε_l = 0`).
//!
//! One evaluation of a function at `x + Σ ε_k v_k` gives its value and its whole
//! Jacobian–vector products `(∂f/∂x) v_k`, where [`Dual`](super::Dual) needs one
//! evaluation per direction. Every derivative component is formed by exactly the
//! arithmetic of [`Dual`] on that direction (same operations, same order), so the
//! results are bitwise those of `N` dual-number evaluations; only the value part is
//! computed once instead of `N` times. Used for the consistent beam tangent
//! (12 directions: the element's node translations and rotation increments).

// the derivative lanes of `*` and `/` are sums and differences (the product and
// quotient rules), which clippy's operator-impl lint takes for typos
#![allow(clippy::suspicious_arithmetic_impl)]

use super::Real;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A value and its derivatives along `N` directions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jet<const N: usize> {
    pub re: f64,
    pub du: [f64; N],
}

impl<const N: usize> Default for Jet<N> {
    fn default() -> Self {
        Self::cst(0.0)
    }
}

impl<const N: usize> Jet<N> {
    /// The `k`-th independent variable at `x` (derivative 1 along direction `k`).
    pub fn var(x: f64, k: usize) -> Self {
        let mut du = [0.0; N];
        du[k] = 1.0;
        Self { re: x, du }
    }
    fn map(re: f64, du: impl Fn(usize) -> f64) -> Self {
        Self {
            re,
            du: std::array::from_fn(du),
        }
    }
}

impl<const N: usize> Add for Jet<N> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self::map(self.re + o.re, |k| self.du[k] + o.du[k])
    }
}
impl<const N: usize> Sub for Jet<N> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self::map(self.re - o.re, |k| self.du[k] - o.du[k])
    }
}
impl<const N: usize> Mul for Jet<N> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Self::map(self.re * o.re, |k| self.re * o.du[k] + self.du[k] * o.re)
    }
}
impl<const N: usize> Mul<f64> for Jet<N> {
    type Output = Self;
    fn mul(self, o: f64) -> Self {
        Self::map(self.re * o, |k| self.du[k] * o)
    }
}
impl<const N: usize> Div for Jet<N> {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let q = self.re / o.re;
        Self::map(q, |k| (self.du[k] - q * o.du[k]) / o.re)
    }
}
impl<const N: usize> Neg for Jet<N> {
    type Output = Self;
    fn neg(self) -> Self {
        Self::map(-self.re, |k| -self.du[k])
    }
}
impl<const N: usize> AddAssign for Jet<N> {
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl<const N: usize> SubAssign for Jet<N> {
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}
impl<const N: usize> MulAssign for Jet<N> {
    fn mul_assign(&mut self, o: Self) {
        *self = *self * o;
    }
}
impl<const N: usize> DivAssign for Jet<N> {
    fn div_assign(&mut self, o: Self) {
        *self = *self / o;
    }
}
impl<const N: usize> num_traits::Zero for Jet<N> {
    fn zero() -> Self {
        Self::cst(0.0)
    }
    fn is_zero(&self) -> bool {
        self.re == 0.0 && self.du.iter().all(|&d| d == 0.0)
    }
}
impl<const N: usize> num_traits::One for Jet<N> {
    fn one() -> Self {
        Self::cst(1.0)
    }
}

impl<const N: usize> Real for Jet<N> {
    fn cst(x: f64) -> Self {
        Self {
            re: x,
            du: [0.0; N],
        }
    }
    fn re(self) -> f64 {
        self.re
    }
    /// `√a` with derivative `a'/(2√a)` (infinite at 0: callers branch before).
    fn sqrt(self) -> Self {
        let s = self.re.sqrt();
        Self::map(s, |k| self.du[k] / (2.0 * s))
    }
    fn sin(self) -> Self {
        let (s, c) = self.re.sin_cos();
        Self::map(s, |k| c * self.du[k])
    }
    fn cos(self) -> Self {
        let (s, c) = self.re.sin_cos();
        Self::map(c, |k| -s * self.du[k])
    }
    fn atan2(self, x: Self) -> Self {
        let r2 = self.re * self.re + x.re * x.re;
        Self::map(self.re.atan2(x.re), |k| {
            (x.re * self.du[k] - self.re * x.du[k]) / r2
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Dual;

    /// Every derivative component is bitwise the dual-number derivative along that
    /// direction, on a composite of every operation.
    #[test]
    fn jet_derivatives_are_bitwise_those_of_dual_numbers() {
        fn f<T: Real>(x: T, y: T) -> T {
            let mut z = (x * y).sin() / x.cos() + (x * x + y * y).sqrt() - Real::atan2(y, x);
            z += -x * 0.3;
            z *= y - T::cst(2.0);
            z /= x + T::one();
            z -= y.cos();
            z
        }
        let (a, b) = (0.7, -1.3);
        let j = f(Jet::<2>::var(a, 0), Jet::<2>::var(b, 1));
        let dx = f(Dual::new(a, 1.0), Dual::new(b, 0.0));
        let dy = f(Dual::new(a, 0.0), Dual::new(b, 1.0));
        assert_eq!(j.re, dx.re);
        assert_eq!(j.du[0].to_bits(), dx.du.to_bits());
        assert_eq!(j.du[1].to_bits(), dy.du.to_bits());
    }
}
