//! Second-order convergence of the Lie-group generalized-α integrator on two closed
//! forms, and the drift of the constraints.
//!
//! * Torque-free symmetric top, J = (5.7, 2.85, 2.85) kg·m², ω₀ = (π, 0.3, 0) rad/s
//!   (body frame): ω_x = π, (ω_y, ω_z) = 0.3 (cos κt, sin κt), κ = (J_x − J_⊥)ω_x/J_⊥;
//!   the angular momentum R J ω is constant in the inertial frame (checks the
//!   rotation update on SO(3)).
//! * Pendulum of `tests/pendulum_kc.rs` (1 kg, 1 m, g = 9.81 m/s², revolute pivot:
//!   an index-3 constraint) released from θ₀ = 1 rad: after the exact period
//!   T = 4√(L/g) K(sin(θ₀/2)) it is back at θ₀ at rest.
//!
//! Goal: errors fall as h² (observed order 2 ± 0.1) for ρ∞ = 1 and ρ∞ = 0.6; the
//! position constraint holds to 1e-12 m at every step, the velocity constraint to
//! O(h²).

use nalgebra::{Matrix3, Vector3};
use rotorfrm::dynamics::constraint::Constraints;
use rotorfrm::integrate::diagnostics::invariants;
use rotorfrm::integrate::{consistent_start, project, Equations, Integrator, StepParams};
use rotorfrm::kinematics::floating_frame::State;
use rotorfrm::model::samples::{pendulum, rigid_body, BodyFreedom};

fn order(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

/// Error of ω and of the inertial angular momentum at t = 3 s.
fn top_error(h: f64, rho_inf: f64) -> f64 {
    let j = [5.7, 2.85, 2.85];
    let pi = std::f64::consts::PI;
    let m = rigid_body(1.0, j, Vector3::new(pi, 0.0, 0.0), BodyFreedom::Free).unwrap();
    let eq = Equations::new(&m, Constraints::of_model(&m));
    let v = vec![0.0, 0.0, 0.0, pi, 0.3, 0.0];
    let start = consistent_start(&eq, State::reference(&m), v).unwrap();
    let params = StepParams {
        step: h,
        rho_inf,
        ..StepParams::default()
    };
    let mut it = Integrator::new(eq, start, params).unwrap();
    let t_end = 3.0;
    let n = (t_end / h).round() as usize;
    for _ in 0..n {
        it.step().unwrap();
    }
    let t = it.current.t;
    assert!((t - t_end).abs() < 1e-9);
    let kappa = (j[0] - j[1]) / j[1] * pi;
    let exact = Vector3::new(pi, 0.3 * (kappa * t).cos(), 0.3 * (kappa * t).sin());
    let w = Vector3::new(it.current.v[3], it.current.v[4], it.current.v[5]);
    let jm = Matrix3::from_diagonal(&Vector3::from(j));
    let h0 = jm * Vector3::new(pi, 0.3, 0.0);
    let h1 = it.current.state.r[0] * (jm * w);
    (w - exact).norm() + (h1 - h0).norm() / jm[(0, 0)]
}

#[test]
fn symmetric_top_converges_at_second_order() {
    for rho in [1.0, 0.6] {
        let e: Vec<f64> = [0.02, 0.01, 0.005]
            .iter()
            .map(|&h| top_error(h, rho))
            .collect();
        eprintln!("top ρ∞ {rho}: errors {e:?}, orders {:?}", order(&e));
        for p in order(&e) {
            assert!(
                (p - 2.0).abs() < 0.1,
                "ρ∞ {rho}: errors {e:?}, orders {:?}",
                order(&e)
            );
        }
        assert!(e[2] < 1e-4, "{e:?}");
    }
}

/// Complete elliptic integral of the first kind K(k) by the arithmetic–geometric mean.
fn elliptic_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0f64, (1.0 - k * k).sqrt());
    for _ in 0..40 {
        let an = 0.5 * (a + b);
        b = (a * b).sqrt();
        a = an;
    }
    std::f64::consts::PI / (2.0 * a)
}

/// (error after one period [rad], largest position and velocity constraint
/// violation [m, m/s]) for `steps` steps per period.
fn pendulum_period(steps: usize, rho_inf: f64) -> (f64, f64, f64) {
    let (l, g, th0) = (1.0, 9.81, 1.0f64);
    let m = pendulum(1.0, l, g, false);
    let eq = Equations::new(&m, Constraints::of_model(&m));
    let dq = [0.0, l * th0.sin(), l * (1.0 - th0.cos()), th0, 0.0, 0.0];
    let s = eq.advance(&State::reference(&m), &dq);
    let (s, v) = project(&eq, s, vec![0.0; 6]).unwrap();
    let start = consistent_start(&eq, s, v).unwrap();
    let period = 4.0 * (l / g).sqrt() * elliptic_k((th0 / 2.0).sin());
    let params = StepParams {
        step: period / steps as f64,
        rho_inf,
        ..StepParams::default()
    };
    let mut it = Integrator::new(eq, start, params).unwrap();
    let (mut pos, mut vel) = (0.0f64, 0.0f64);
    for _ in 0..steps {
        it.step().unwrap();
        let inv = invariants(&it.eq, &it.current);
        pos = pos.max(inv.position_violation);
        vel = vel.max(inv.velocity_violation);
    }
    let theta = th0 + it.current.rotor_angle;
    let rate = it.current.v[3];
    let err = (theta - th0).abs() + rate.abs() * (l / g).sqrt();
    (err, pos, vel)
}

#[test]
fn large_pendulum_returns_after_its_exact_period_at_second_order() {
    for rho in [1.0, 0.6] {
        let runs: Vec<(f64, f64, f64)> = [100, 200, 400]
            .iter()
            .map(|&n| pendulum_period(n, rho))
            .collect();
        let e: Vec<f64> = runs.iter().map(|r| r.0).collect();
        eprintln!("pendulum ρ∞ {rho}: runs {runs:?}, orders {:?}", order(&e));
        for p in order(&e) {
            assert!(
                (p - 2.0).abs() < 0.1,
                "ρ∞ {rho}: errors {e:?}, orders {:?}",
                order(&e)
            );
        }
        for (err, pos, _) in &runs {
            assert!(*pos <= 1e-12, "position constraint {pos:e} (error {err:e})");
        }
        // the velocity-level constraint is not enforced: O(h²), bounded
        let vel: Vec<f64> = runs.iter().map(|r| r.2).collect();
        for p in order(&vel) {
            assert!(p > 1.8, "ρ∞ {rho}: velocity violations {vel:?}");
        }
        assert!(vel[0] < 1e-2, "{vel:?}");
    }
}
