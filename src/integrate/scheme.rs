//! The generalized-α coefficients (Chung & Hulbert 1993) from the spectral radius at
//! infinity ρ∞, and the amplification of the scheme on the undamped oscillator.
//!
//! ```text
//! α_m = (2ρ∞ − 1)/(ρ∞ + 1),   α_f = ρ∞/(ρ∞ + 1),
//! γ   = ½ + α_f − α_m,         β   = ¼ (γ + ½)²
//! ```
//! With these the scheme is second-order accurate on linear problems,
//! unconditionally stable, and its amplification matrix tends to spectral radius ρ∞
//! as ωh → ∞ (ρ∞ = 1: no numerical dissipation, the trapezoidal rule α_m = α_f = ½,
//! γ = ½, β = ¼; ρ∞ = 0: asymptotic annihilation of the highest modes in one step).
//! On the low modes, for ωh ≪ 1, the relative period error is ≈ (ωh)²/12 for ρ∞ = 1
//! and of the same order for ρ∞ < 1 (second order), and the algorithmic damping ratio
//! is O((ωh)³) (Chung & Hulbert 1993, Eqs. 25–28).
//!
//! # References
//! * J. Chung, G. M. Hulbert, "A time integration algorithm for structural dynamics
//!   with improved numerical dissipation: the generalized-α method", J. Appl. Mech. 60
//!   (1993) 371–375.
//! * M. Arnold, O. Brüls, "Convergence of the generalized-α scheme for constrained
//!   mechanical systems", Multibody Syst. Dyn. 18 (2007) 185–202 (the variant used
//!   here: equations of motion enforced at t_{n+1}, α-averaging only in the
//!   pseudo-acceleration `a`).

/// Errors in the scheme's parameters.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SchemeError {
    #[error("{field}: the spectral radius at infinity ρ∞ must be in [0, 1], got {value}")]
    SpectralRadius { field: String, value: f64 },
}

/// The four coefficients of the generalized-α scheme.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coefficients {
    pub alpha_m: f64,
    pub alpha_f: f64,
    pub beta: f64,
    pub gamma: f64,
    /// ρ∞ they were derived from.
    pub rho_inf: f64,
}

impl Coefficients {
    /// The optimal coefficients for spectral radius at infinity `rho_inf` ∈ [0, 1];
    /// `field` names the input in the error.
    pub fn from_rho_inf(rho_inf: f64, field: &str) -> Result<Self, SchemeError> {
        if !(0.0..=1.0).contains(&rho_inf) {
            return Err(SchemeError::SpectralRadius {
                field: field.into(),
                value: rho_inf,
            });
        }
        let alpha_m = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0);
        let alpha_f = rho_inf / (rho_inf + 1.0);
        let gamma = 0.5 + alpha_f - alpha_m;
        let beta = 0.25 * (gamma + 0.5) * (gamma + 0.5);
        Ok(Self {
            alpha_m,
            alpha_f,
            beta,
            gamma,
            rho_inf,
        })
    }

    /// `∂v̇_{n+1}/∂q_{n+1}` of the position increment, `(1 − α_m)/((1 − α_f) β h²)` [1/s²]:
    /// the mass matrix's factor in the iteration matrix.
    pub fn mass_factor(&self, h: f64) -> f64 {
        (1.0 - self.alpha_m) / ((1.0 - self.alpha_f) * self.beta * h * h)
    }

    /// `∂v_{n+1}/∂q_{n+1}` of the position increment, `γ/(β h)` [1/s]: the damping
    /// matrix's factor in the iteration matrix.
    pub fn damping_factor(&self, h: f64) -> f64 {
        self.gamma / (self.beta * h)
    }

    /// Spectral radius of the scheme's amplification matrix on the undamped
    /// oscillator `ẍ + ω²x = 0` at `omega_h` = ωh (the state `(x, v, v̇, a)` reduced
    /// to the three independent ones).
    pub fn spectral_radius(&self, omega_h: f64) -> f64 {
        let m = self.amplification(omega_h);
        // eigenvalues of a 3×3 real matrix: characteristic polynomial roots
        let tr = m[0][0] + m[1][1] + m[2][2];
        let minors = m[0][0] * m[1][1] - m[0][1] * m[1][0] + m[0][0] * m[2][2] - m[0][2] * m[2][0]
            + m[1][1] * m[2][2]
            - m[1][2] * m[2][1];
        let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
        cubic_roots_max_modulus(-tr, minors, -det)
    }

    /// One step of the scheme on `ẍ = −ω²x` (h = 1, ω = `omega_h`) as a linear map of
    /// `(x_n, v_n, a_n)` → `(x_{n+1}, v_{n+1}, a_{n+1})`.
    fn amplification(&self, omega_h: f64) -> [[f64; 3]; 3] {
        let w2 = omega_h * omega_h;
        let Coefficients {
            alpha_m: am,
            alpha_f: af,
            beta: b,
            gamma: g,
            ..
        } = *self;
        // v̇_k = −w² x_k; (1−am) a1 + am a0 = (1−af)(−w² x1) + af(−w² x0)
        // x1 = x0 + v0 + (½−b) a0 + b a1, v1 = v0 + (1−g) a0 + g a1
        // → (1 − am + (1−af) w² b) a1 = −(1−af) w² (x0 + v0 + (½−b) a0) − af w² x0 − am a0
        let d = 1.0 - am + (1.0 - af) * w2 * b;
        let a1 = [
            (-(1.0 - af) * w2 - af * w2) / d,
            (-(1.0 - af) * w2) / d,
            (-(1.0 - af) * w2 * (0.5 - b) - am) / d,
        ];
        let x1 = [1.0 + b * a1[0], 1.0 + b * a1[1], (0.5 - b) + b * a1[2]];
        let v1 = [g * a1[0], 1.0 + g * a1[1], (1.0 - g) + g * a1[2]];
        [x1, v1, a1]
    }
}

/// Largest modulus of the roots of `z³ + a z² + b z + c` (companion-matrix power
/// iteration is avoided: the roots are found by Durand–Kerner, exact enough here).
fn cubic_roots_max_modulus(a: f64, b: f64, c: f64) -> f64 {
    use num_complex::Complex64 as C;
    let p = |z: C| ((z + a) * z + b) * z + c;
    let mut r = [
        C::new(0.4, 0.9),
        C::new(0.4, 0.9).powu(2),
        C::new(0.4, 0.9).powu(3),
    ];
    for _ in 0..500 {
        let old = r;
        for i in 0..3 {
            let mut den = C::new(1.0, 0.0);
            for j in 0..3 {
                if j != i {
                    den *= r[i] - r[j];
                }
            }
            r[i] -= p(r[i]) / den;
        }
        if (0..3).all(|i| (r[i] - old[i]).norm() <= 1e-15 * (1.0 + r[i].norm())) {
            break;
        }
    }
    r.iter().map(|z| z.norm()).fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rho_inf_one_is_the_trapezoidal_rule() {
        let c = Coefficients::from_rho_inf(1.0, "x").unwrap();
        assert_eq!(
            (c.alpha_m, c.alpha_f, c.gamma, c.beta),
            (0.5, 0.5, 0.5, 0.25)
        );
    }

    /// The amplification matrix's spectral radius: 1 on the low modes, ρ∞ at
    /// ωh → ∞, and ≤ 1 everywhere (unconditional stability).
    #[test]
    fn spectral_radius_tends_to_rho_inf() {
        for rho in [0.0, 0.3, 0.6, 0.9, 1.0] {
            let c = Coefficients::from_rho_inf(rho, "x").unwrap();
            assert!((c.spectral_radius(1e-3) - 1.0).abs() < 1e-6, "ρ∞ {rho}");
            assert!(
                (c.spectral_radius(1e6) - rho).abs() < 2e-4,
                "ρ∞ {rho}: {}",
                c.spectral_radius(1e6)
            );
            // (for ρ∞ = 1 the three roots approach −1 together at large ωh, where
            // the root finder is only accurate to ~ε^(1/3))
            for k in 0..60 {
                let wh = 10f64.powf(-3.0 + 0.15 * k as f64);
                assert!(c.spectral_radius(wh) <= 1.0 + 2e-5, "ρ∞ {rho} ωh {wh}");
            }
        }
    }

    #[test]
    fn bad_rho_inf_names_the_field() {
        let e = Coefficients::from_rho_inf(1.5, "simulate.rho_inf").unwrap_err();
        assert!(e.to_string().contains("simulate.rho_inf"), "{e}");
        assert!(Coefficients::from_rho_inf(f64::NAN, "x").is_err());
    }
}
