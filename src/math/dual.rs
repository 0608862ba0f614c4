//! Forward-mode automatic differentiation: dual numbers `a + b·ε` with `ε² = 0`.
//!
//! Evaluating a smooth function `f` at `x + ε·v` gives `f(x) + ε·(∂f/∂x)·v`: the
//! directional derivative exact to round-off, with no step size to choose. The
//! consistent corotational beam tangent (issue 8) is built this way from the very
//! same code that evaluates the internal force ([`crate::model::beam_euler`]).
//!
//! [`Real`] is the scalar interface the rotation algebra of [`crate::math`] is
//! written against; `f64` and [`Dual`] implement it.

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// The scalar operations the rotation algebra needs (real part, elementary
/// functions). Branches of piecewise formulas are chosen on [`Real::re`].
pub trait Real:
    nalgebra::Scalar
    + Copy
    + num_traits::Zero
    + num_traits::One
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + Mul<f64, Output = Self>
{
    /// A constant (zero derivative).
    fn cst(x: f64) -> Self;
    /// The real (value) part.
    fn re(self) -> f64;
    fn sqrt(self) -> Self;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    /// `atan2(self, x)`: the angle of the point `(x, self)`.
    fn atan2(self, x: Self) -> Self;
}

impl Real for f64 {
    fn cst(x: f64) -> Self {
        x
    }
    fn re(self) -> f64 {
        self
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
    fn atan2(self, x: Self) -> Self {
        f64::atan2(self, x)
    }
}

/// A dual number `re + du·ε` (`ε² = 0`): a value and its derivative along one
/// direction.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Dual {
    pub re: f64,
    pub du: f64,
}

impl Dual {
    /// The independent variable `x + ε` (derivative 1).
    pub fn var(x: f64) -> Self {
        Self { re: x, du: 1.0 }
    }
    pub fn new(re: f64, du: f64) -> Self {
        Self { re, du }
    }
}

impl Add for Dual {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self::new(self.re + o.re, self.du + o.du)
    }
}
impl Sub for Dual {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self::new(self.re - o.re, self.du - o.du)
    }
}
impl Mul for Dual {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Self::new(self.re * o.re, self.re * o.du + self.du * o.re)
    }
}
impl Mul<f64> for Dual {
    type Output = Self;
    fn mul(self, o: f64) -> Self {
        Self::new(self.re * o, self.du * o)
    }
}
impl Div for Dual {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let q = self.re / o.re;
        Self::new(q, (self.du - q * o.du) / o.re)
    }
}
impl Neg for Dual {
    type Output = Self;
    fn neg(self) -> Self {
        Self::new(-self.re, -self.du)
    }
}
impl AddAssign for Dual {
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl SubAssign for Dual {
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}
impl MulAssign for Dual {
    fn mul_assign(&mut self, o: Self) {
        *self = *self * o;
    }
}
impl DivAssign for Dual {
    fn div_assign(&mut self, o: Self) {
        *self = *self / o;
    }
}
impl num_traits::Zero for Dual {
    fn zero() -> Self {
        Self::new(0.0, 0.0)
    }
    fn is_zero(&self) -> bool {
        self.re == 0.0 && self.du == 0.0
    }
}
impl num_traits::One for Dual {
    fn one() -> Self {
        Self::new(1.0, 0.0)
    }
}

impl Real for Dual {
    fn cst(x: f64) -> Self {
        Self::new(x, 0.0)
    }
    fn re(self) -> f64 {
        self.re
    }
    /// `√a` with derivative `a'/(2√a)` (infinite at 0: callers branch before).
    fn sqrt(self) -> Self {
        let s = self.re.sqrt();
        Self::new(s, self.du / (2.0 * s))
    }
    fn sin(self) -> Self {
        let (s, c) = self.re.sin_cos();
        Self::new(s, c * self.du)
    }
    fn cos(self) -> Self {
        let (s, c) = self.re.sin_cos();
        Self::new(c, -s * self.du)
    }
    fn atan2(self, x: Self) -> Self {
        let r2 = self.re * self.re + x.re * x.re;
        Self::new(self.re.atan2(x.re), (x.re * self.du - self.re * x.du) / r2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Derivatives of a composite function against its closed form.
    #[test]
    fn chain_rule_matches_closed_forms() {
        let x = Dual::var(0.7);
        let f = (x * x).sin() / x.cos() + x.sqrt() - Real::atan2(x, Dual::cst(2.0));
        let a = 0.7_f64;
        let df = (2.0 * a * (a * a).cos() * a.cos() + (a * a).sin() * a.sin())
            / (a.cos() * a.cos())
            + 0.5 / a.sqrt()
            - 2.0 / (4.0 + a * a);
        assert!((f.du - df).abs() <= 1e-14 * df.abs(), "{} vs {df}", f.du);
        assert_eq!(f.re, (a * a).sin() / a.cos() + a.sqrt() - a.atan2(2.0));
    }
}
