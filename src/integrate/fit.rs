//! Eigenvalues from a sampled response: the matrix pencil method (Hua & Sarkar 1990)
//! for the initial poles, refined by nonlinear least squares (Levenberg–Marquardt)
//! on the real-valued model
//!
//! ```text
//! y(t) = Σ_real  A_k e^{σ_k τ}  +  Σ_pairs e^{σ_k τ} (A_k cos ω_k τ + B_k sin ω_k τ),   τ = t − t₀
//! ```
//! with the standard errors of every σ, ω from the covariance `s² (JᵀJ)⁻¹`,
//! `s² = RSS/(N − p)`. The residual of a simulated response is deterministic (other
//! modes, nonlinearity, the integrator's error), not noise, so the standard error is a
//! measure of how well the model explains the signal, not a confidence interval.
//! And `polynomial` fits `a₀ + a₁τ + … ` with standard errors, for drifts.
//!
//! # References
//! * Y. Hua, T. K. Sarkar, "Matrix pencil method for estimating parameters of
//!   exponentially damped/undamped sinusoids in noise", IEEE Trans. ASSP 38 (1990)
//!   814–824.
//! * T. K. Sarkar, O. Pereira, "Using the matrix pencil method to estimate the
//!   parameters of a sum of complex exponentials", IEEE Antennas Propag. Mag. 37
//!   (1995) 48–55.

use faer::c64;
use nalgebra::{DMatrix, DVector};

/// Errors of a fit.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum FitError {
    #[error("a fit needs at least {needed} samples, got {got}")]
    TooFewSamples { needed: usize, got: usize },
    #[error("the samples must be uniformly spaced in time")]
    NonUniform,
    #[error("non-finite samples")]
    NonFinite,
    #[error("the signal is identically zero")]
    Zero,
    #[error("the least-squares problem is singular (model order {order} too high for the signal)")]
    Singular { order: usize },
}

/// One fitted component: a real exponential or a conjugate pair (listed once, ω > 0).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Component {
    /// λ = σ + iω [1/s] (ω ≥ 0).
    pub lambda: [f64; 2],
    /// Standard errors of σ and ω [1/s].
    pub std_error: [f64; 2],
    /// Amplitude at τ = 0 (|A| or √(A² + B²)), the signal's unit.
    pub amplitude: f64,
}

impl Component {
    pub fn lambda(&self) -> c64 {
        c64::new(self.lambda[0], self.lambda[1])
    }
}

/// A fitted response.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ModalFit {
    /// Components by decreasing amplitude.
    pub components: Vec<Component>,
    /// RMS of the residual relative to the RMS of the signal.
    pub relative_rms: f64,
    pub samples: usize,
}

impl ModalFit {
    /// The component of largest amplitude.
    pub fn dominant(&self) -> &Component {
        &self.components[0]
    }
}

fn uniform_step(t: &[f64]) -> Result<f64, FitError> {
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    if !(dt > 0.0) || t.windows(2).any(|w| ((w[1] - w[0]) - dt).abs() > 1e-6 * dt) {
        return Err(FitError::NonUniform);
    }
    Ok(dt)
}

/// Poles z of `order` exponentials in `y` (uniform step), by the matrix pencil.
fn pencil_poles(y: &[f64], order: usize) -> Vec<num_complex::Complex64> {
    let n = y.len();
    let l = (n / 3).max(order + 1).min(n - order - 1);
    let rows = n - l;
    let hankel = DMatrix::from_fn(rows, l + 1, |i, j| y[i + j]);
    let svd = nalgebra::linalg::SVD::new(hankel, false, true);
    let vt = svd.v_t.expect("requested");
    // V' = the first `order` right singular vectors, (l+1) × order
    let vp = vt.rows(0, order).transpose();
    let v1 = vp.rows(0, l).into_owned();
    let v2 = vp.rows(1, l).into_owned();
    // Z = V2ᵀ V1 (V1ᵀ V1)⁻¹ (order × order): the poles are its eigenvalues
    let g = v1.transpose() * &v1;
    let z = match g.clone().try_inverse() {
        Some(gi) => v2.transpose() * &v1 * gi,
        None => return vec![],
    };
    z.complex_eigenvalues().iter().copied().collect()
}

/// Real-valued model terms: `Real(σ)` or `Pair(σ, ω)`.
#[derive(Clone, Copy, Debug)]
enum Term {
    Real {
        sigma: f64,
        a: f64,
    },
    Pair {
        sigma: f64,
        omega: f64,
        a: f64,
        b: f64,
    },
}

fn params_of(terms: &[Term]) -> Vec<f64> {
    terms
        .iter()
        .flat_map(|t| match *t {
            Term::Real { sigma, a } => vec![sigma, a],
            Term::Pair { sigma, omega, a, b } => vec![sigma, omega, a, b],
        })
        .collect()
}

fn terms_of(shape: &[bool], p: &[f64]) -> Vec<Term> {
    let mut k = 0;
    shape
        .iter()
        .map(|&pair| {
            if pair {
                let t = Term::Pair {
                    sigma: p[k],
                    omega: p[k + 1],
                    a: p[k + 2],
                    b: p[k + 3],
                };
                k += 4;
                t
            } else {
                let t = Term::Real {
                    sigma: p[k],
                    a: p[k + 1],
                };
                k += 2;
                t
            }
        })
        .collect()
}

/// Model values and Jacobian (rows: samples; columns: parameters).
fn evaluate(terms: &[Term], tau: &[f64]) -> (DVector<f64>, DMatrix<f64>) {
    let np: usize = terms
        .iter()
        .map(|t| if matches!(t, Term::Pair { .. }) { 4 } else { 2 })
        .sum();
    let mut f = DVector::zeros(tau.len());
    let mut j = DMatrix::zeros(tau.len(), np);
    for (i, &t) in tau.iter().enumerate() {
        let mut k = 0;
        for term in terms {
            match *term {
                Term::Real { sigma, a } => {
                    let e = (sigma * t).exp();
                    f[i] += a * e;
                    j[(i, k)] = a * t * e;
                    j[(i, k + 1)] = e;
                    k += 2;
                }
                Term::Pair { sigma, omega, a, b } => {
                    let e = (sigma * t).exp();
                    let (s, c) = (omega * t).sin_cos();
                    let v = e * (a * c + b * s);
                    f[i] += v;
                    j[(i, k)] = t * v;
                    j[(i, k + 1)] = e * t * (-a * s + b * c);
                    j[(i, k + 2)] = e * c;
                    j[(i, k + 3)] = e * s;
                    k += 4;
                }
            }
        }
    }
    (f, j)
}

/// Linear least-squares amplitudes of fixed exponents.
fn amplitudes(terms: &mut [Term], tau: &[f64], y: &DVector<f64>) -> Result<(), FitError> {
    let cols: usize = terms
        .iter()
        .map(|t| if matches!(t, Term::Pair { .. }) { 2 } else { 1 })
        .sum();
    let mut a = DMatrix::zeros(tau.len(), cols);
    for (i, &t) in tau.iter().enumerate() {
        let mut k = 0;
        for term in terms.iter() {
            match *term {
                Term::Real { sigma, .. } => {
                    a[(i, k)] = (sigma * t).exp();
                    k += 1;
                }
                Term::Pair { sigma, omega, .. } => {
                    let e = (sigma * t).exp();
                    a[(i, k)] = e * (omega * t).cos();
                    a[(i, k + 1)] = e * (omega * t).sin();
                    k += 2;
                }
            }
        }
    }
    let x = a
        .svd(true, true)
        .solve(y, 1e-13)
        .map_err(|_| FitError::Singular { order: cols })?;
    let mut k = 0;
    for term in terms.iter_mut() {
        match term {
            Term::Real { a, .. } => {
                *a = x[k];
                k += 1;
            }
            Term::Pair { a, b, .. } => {
                *a = x[k];
                *b = x[k + 1];
                k += 2;
            }
        }
    }
    Ok(())
}

/// Levenberg–Marquardt on the model of `shape` from parameters `p`: the refined
/// parameters and the residual sum of squares.
fn levenberg_marquardt(
    shape: &[bool],
    mut p: Vec<f64>,
    tau: &[f64],
    yv: &DVector<f64>,
) -> (Vec<f64>, f64) {
    let rss_of = |p: &[f64]| {
        let (f, _) = evaluate(&terms_of(shape, p), tau);
        (yv - f).norm_squared()
    };
    let mut rss = rss_of(&p);
    let mut mu = 1e-3;
    for _ in 0..200 {
        let (f, j) = evaluate(&terms_of(shape, &p), tau);
        let r = yv - f;
        let jtj = j.transpose() * &j;
        let g = j.transpose() * r;
        let mut improved = false;
        for _ in 0..30 {
            let mut a = jtj.clone();
            for i in 0..a.nrows() {
                a[(i, i)] += mu * jtj[(i, i)].max(1e-300);
            }
            let Some(step) = a.lu().solve(&g) else {
                mu *= 10.0;
                continue;
            };
            let trial: Vec<f64> = p.iter().zip(step.iter()).map(|(x, d)| x + d).collect();
            let rt = rss_of(&trial);
            if rt.is_finite() && rt < rss {
                let small = (rss - rt) <= 1e-15 * rss.max(1e-300);
                p = trial;
                rss = rt;
                mu = (mu / 3.0).max(1e-12);
                improved = !small;
                break;
            }
            mu *= 4.0;
        }
        if !improved {
            break;
        }
    }
    (p, rss)
}

/// Fits `order` exponentials (complex pairs count 2) to the uniformly sampled `y(t)`.
pub fn modal(t: &[f64], y: &[f64], order: usize) -> Result<ModalFit, FitError> {
    let needed = 3 * order + 3;
    if t.len() != y.len() || y.len() < needed {
        return Err(FitError::TooFewSamples {
            needed,
            got: y.len().min(t.len()),
        });
    }
    if !y.iter().all(|v| v.is_finite()) {
        return Err(FitError::NonFinite);
    }
    let dt = uniform_step(t)?;
    let ymax = y.iter().fold(0.0, |a: f64, b| a.max(b.abs()));
    if ymax == 0.0 {
        return Err(FitError::Zero);
    }
    // the pencil on at most 600 samples (decimated), the refinement on all
    let stride = y.len().div_ceil(600);
    let ys: Vec<f64> = y.iter().step_by(stride).map(|v| v / ymax).collect();
    let poles = pencil_poles(&ys, order);
    let ds = dt * stride as f64;
    let mut shape = vec![];
    let mut terms = vec![];
    for z in &poles {
        let l = z.ln() / ds;
        if z.im.abs() <= 1e-10 * z.norm() {
            shape.push(false);
            terms.push(Term::Real {
                sigma: l.re,
                a: 0.0,
            });
        } else if z.im > 0.0 {
            shape.push(true);
            terms.push(Term::Pair {
                sigma: l.re,
                omega: l.im,
                a: 0.0,
                b: 0.0,
            });
        }
    }
    if terms.is_empty() {
        return Err(FitError::Singular { order });
    }
    let tau: Vec<f64> = t.iter().map(|x| x - t[0]).collect();
    let yv = DVector::from_iterator(y.len(), y.iter().map(|v| v / ymax));
    amplitudes(&mut terms, &tau, &yv)?;
    let (p, rss) = levenberg_marquardt(&shape, params_of(&terms), &tau, &yv);
    let (_, j) = evaluate(&terms_of(&shape, &p), &tau);
    let np = p.len();
    let dof = (y.len() - np).max(1) as f64;
    let s2 = rss / dof;
    let cov = (j.transpose() * &j)
        .try_inverse()
        .ok_or(FitError::Singular { order })?
        * s2;
    let mut components = vec![];
    let mut k = 0;
    for term in terms_of(&shape, &p) {
        match term {
            Term::Real { sigma, a } => {
                components.push(Component {
                    lambda: [sigma, 0.0],
                    std_error: [cov[(k, k)].max(0.0).sqrt(), 0.0],
                    amplitude: a.abs() * ymax,
                });
                k += 2;
            }
            Term::Pair { sigma, omega, a, b } => {
                components.push(Component {
                    lambda: [sigma, omega.abs()],
                    std_error: [
                        cov[(k, k)].max(0.0).sqrt(),
                        cov[(k + 1, k + 1)].max(0.0).sqrt(),
                    ],
                    amplitude: a.hypot(b) * ymax,
                });
                k += 4;
            }
        }
    }
    components.sort_by(|x, y| y.amplitude.total_cmp(&x.amplitude));
    let rms_y = (yv.norm_squared() / y.len() as f64).sqrt();
    Ok(ModalFit {
        components,
        relative_rms: (rss / y.len() as f64).sqrt() / rms_y.max(f64::MIN_POSITIVE),
        samples: y.len(),
    })
}

/// A polynomial fit `a₀ + a₁τ + … + a_d τ^d` (τ = t − t₀): coefficients and their
/// standard errors.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct PolynomialFit {
    pub coefficients: Vec<f64>,
    pub std_error: Vec<f64>,
    /// RMS of the residual (the signal's unit).
    pub rms: f64,
}

/// Least-squares polynomial of degree `degree`.
pub fn polynomial(t: &[f64], y: &[f64], degree: usize) -> Result<PolynomialFit, FitError> {
    let np = degree + 1;
    if t.len() != y.len() || y.len() < np + 2 {
        return Err(FitError::TooFewSamples {
            needed: np + 2,
            got: y.len().min(t.len()),
        });
    }
    if !y.iter().all(|v| v.is_finite()) {
        return Err(FitError::NonFinite);
    }
    // scaled abscissa s = τ/T for conditioning; coefficients rescaled after
    let span = (t[t.len() - 1] - t[0]).max(f64::MIN_POSITIVE);
    let a = DMatrix::from_fn(y.len(), np, |i, k| ((t[i] - t[0]) / span).powi(k as i32));
    let yv = DVector::from_column_slice(y);
    let ata = a.transpose() * &a;
    let inv = ata.try_inverse().ok_or(FitError::Singular { order: np })?;
    let c = &inv * (a.transpose() * &yv);
    let r = &yv - &a * &c;
    let rss = r.norm_squared();
    let s2 = rss / (y.len() - np).max(1) as f64;
    Ok(PolynomialFit {
        coefficients: (0..np).map(|k| c[k] / span.powi(k as i32)).collect(),
        std_error: (0..np)
            .map(|k| (inv[(k, k)] * s2).max(0.0).sqrt() / span.powi(k as i32))
            .collect(),
        rms: (rss / y.len() as f64).sqrt(),
    })
}

/// The rotor-angle/speed pair identified from a response: the least-squares `(k, d)`
/// of `Ω̇ = k θ + d Ω` (θ the rotor angle, Ω the speed deviation), in integrated form
/// `Ω(t) − Ω(0) = k ∫₀ᵗθ dt + d (θ(t) − θ(0))` (trapezoidal integral), and the
/// eigenvalues of `[0 1; k d]`, `λ = d/2 ± √(d²/4 + k)`, with standard errors
/// propagated to first order (`dλ = (λ dd + dk)/(2λ − d)`).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct PairFit {
    /// k [1/s²] and d [1/s].
    pub k: f64,
    pub d: f64,
    pub std_error_k: f64,
    pub std_error_d: f64,
    /// The two eigenvalues [1/s] (`[re, im]`), the one of larger real part (or
    /// positive imaginary part) first.
    pub eigenvalues: [[f64; 2]; 2],
    /// Standard errors of their real and imaginary parts.
    pub std_error: [[f64; 2]; 2],
    /// RMS of the residual of the integrated equation [rad/s].
    pub rms: f64,
}

/// [`PairFit`] of uniformly or non-uniformly sampled `theta` [rad] and `omega` [rad/s].
pub fn rotor_pair(t: &[f64], theta: &[f64], omega: &[f64]) -> Result<PairFit, FitError> {
    let n = t.len();
    if theta.len() != n || omega.len() != n || n < 5 {
        return Err(FitError::TooFewSamples { needed: 5, got: n });
    }
    if !theta.iter().chain(omega).all(|v| v.is_finite()) {
        return Err(FitError::NonFinite);
    }
    let mut integral = vec![0.0; n];
    for i in 1..n {
        integral[i] = integral[i - 1] + 0.5 * (t[i] - t[i - 1]) * (theta[i] + theta[i - 1]);
    }
    let a = DMatrix::from_fn(n, 2, |i, j| {
        if j == 0 {
            integral[i]
        } else {
            theta[i] - theta[0]
        }
    });
    let y = DVector::from_fn(n, |i, _| omega[i] - omega[0]);
    // column scaling for the normal equations
    let s: Vec<f64> = (0..2)
        .map(|j| a.column(j).norm().max(f64::MIN_POSITIVE))
        .collect();
    let an = DMatrix::from_fn(n, 2, |i, j| a[(i, j)] / s[j]);
    let inv = (an.transpose() * &an)
        .try_inverse()
        .ok_or(FitError::Singular { order: 2 })?;
    let x = &inv * (an.transpose() * &y);
    let r = &y - &an * &x;
    let rss = r.norm_squared();
    let s2 = rss / (n - 2).max(1) as f64;
    let (k, d) = (x[0] / s[0], x[1] / s[1]);
    let cov = [
        [
            inv[(0, 0)] * s2 / (s[0] * s[0]),
            inv[(0, 1)] * s2 / (s[0] * s[1]),
        ],
        [
            inv[(1, 0)] * s2 / (s[1] * s[0]),
            inv[(1, 1)] * s2 / (s[1] * s[1]),
        ],
    ];
    let disc = c64::new(d * d / 4.0 + k, 0.0).sqrt();
    let l = [c64::new(d / 2.0, 0.0) + disc, c64::new(d / 2.0, 0.0) - disc];
    let err = |lam: c64| -> [f64; 2] {
        let den = lam * 2.0 - d;
        if den.norm() == 0.0 {
            return [f64::INFINITY, f64::INFINITY];
        }
        // dλ = (λ dd + dk)/den: variance of re and im parts
        let gk = c64::new(1.0, 0.0) / den;
        let gd = lam / den;
        let var = |f: fn(c64) -> f64| {
            let (a, b) = (f(gk), f(gd));
            (a * a * cov[0][0] + b * b * cov[1][1] + 2.0 * a * b * cov[0][1])
                .max(0.0)
                .sqrt()
        };
        [var(|z| z.re), var(|z| z.im)]
    };
    Ok(PairFit {
        k,
        d,
        std_error_k: cov[0][0].max(0.0).sqrt(),
        std_error_d: cov[1][1].max(0.0).sqrt(),
        eigenvalues: [[l[0].re, l[0].im.abs()], [l[1].re, -l[1].im.abs()]],
        std_error: [err(l[0]), err(l[1])],
        rms: (rss / n as f64).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(f: impl Fn(f64) -> f64, dt: f64, n: usize) -> (Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..n).map(|i| 0.3 + i as f64 * dt).collect();
        let y = t.iter().map(|&x| f(x)).collect();
        (t, y)
    }

    #[test]
    fn recovers_a_damped_sinusoid_and_a_growing_exponential() {
        let (t, y) = sample(
            |t| 1.3 * (-0.05 * t).exp() * (2.7 * t + 0.4).cos() + 0.2 * (0.3 * t).exp() - 0.1,
            0.01,
            2000,
        );
        let f = modal(&t, &y, 4).unwrap();
        assert_eq!(f.components.len(), 3);
        let pair = f.components.iter().find(|c| c.lambda[1] > 1.0).unwrap();
        assert!((pair.lambda[0] + 0.05).abs() < 1e-9, "{pair:?}");
        assert!((pair.lambda[1] - 2.7).abs() < 1e-9, "{pair:?}");
        let grow = f
            .components
            .iter()
            .find(|c| (c.lambda[0] - 0.3).abs() < 1e-6)
            .unwrap();
        assert!(grow.lambda[1] == 0.0);
        assert!(f.relative_rms < 1e-10, "{}", f.relative_rms);
    }

    #[test]
    fn noise_gives_standard_errors_of_the_right_size() {
        // a deterministic pseudo-noise of RMS 1e-3
        let mut s = 12345u64;
        let mut noise = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 3.464e-3
        };
        let (t, mut y) = sample(|t| (-0.2 * t).exp() * (5.0 * t).sin(), 0.01, 1500);
        for v in y.iter_mut() {
            *v += noise();
        }
        let f = modal(&t, &y, 2).unwrap();
        let c = f.dominant();
        assert!(c.std_error[1] > 1e-5 && c.std_error[1] < 1e-3, "{c:?}");
        assert!((c.lambda[1] - 5.0).abs() < 5.0 * c.std_error[1], "{c:?}");
        assert!((c.lambda[0] + 0.2).abs() < 5.0 * c.std_error[0], "{c:?}");
    }

    #[test]
    fn polynomial_fit_recovers_coefficients() {
        let (t, y) = sample(
            |t| 1.0 - 0.5 * (t - 0.3) + 0.25 * (t - 0.3).powi(2),
            0.1,
            50,
        );
        let p = polynomial(&t, &y, 2).unwrap();
        for (c, e) in p.coefficients.iter().zip([1.0, -0.5, 0.25]) {
            assert!((c - e).abs() < 1e-10, "{c} {e}");
        }
    }

    #[test]
    fn rotor_pair_identifies_a_real_and_a_complex_pair() {
        // θ̈ = kθ + dθ̇ with k = 0.25, d = 0 (λ = ±0.5) and with k = −4, d = −0.1
        for (k, d) in [(0.25, 0.0), (-4.0, -0.1)] {
            let dt = 1e-3;
            let (mut th, mut om) = (0.01, 0.02);
            let (mut t, mut a, mut b) = (vec![], vec![], vec![]);
            for i in 0..5000 {
                t.push(i as f64 * dt);
                a.push(th);
                b.push(om);
                // RK4 of the 2×2 system
                let f = |x: f64, y: f64| (y, k * x + d * y);
                let (k1, l1) = f(th, om);
                let (k2, l2) = f(th + 0.5 * dt * k1, om + 0.5 * dt * l1);
                let (k3, l3) = f(th + 0.5 * dt * k2, om + 0.5 * dt * l2);
                let (k4, l4) = f(th + dt * k3, om + dt * l3);
                th += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
                om += dt / 6.0 * (l1 + 2.0 * l2 + 2.0 * l3 + l4);
            }
            let p = rotor_pair(&t, &a, &b).unwrap();
            assert!((p.k - k).abs() < 1e-5 * k.abs().max(1.0), "{p:?}");
            assert!((p.d - d).abs() < 1e-5, "{p:?}");
        }
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(matches!(
            modal(&[0.0, 1.0], &[1.0, 2.0], 2),
            Err(FitError::TooFewSamples { .. })
        ));
        let t: Vec<f64> = (0..50).map(|i| (i * i) as f64).collect();
        assert_eq!(modal(&t, &vec![1.0; 50], 2), Err(FitError::NonUniform));
        let t: Vec<f64> = (0..50).map(|i| i as f64).collect();
        assert_eq!(modal(&t, &vec![0.0; 50], 2), Err(FitError::Zero));
    }
}
