//! One step of the Lie-group generalized-α scheme with Newton's method, and the
//! consistent start (accelerations and multipliers of a given position and velocity).
//!
//! ```text
//! q_{n+1} = q_n ∘ exp(h Δq_n),        Δq_n = v_n + h(½ − β) a_n + h β a_{n+1}
//! v_{n+1} = v_n + h(1 − γ) a_n + h γ a_{n+1}
//! (1 − α_m) a_{n+1} + α_m a_n = (1 − α_f) v̇_{n+1} + α_f v̇_n
//! r(q_{n+1}, v_{n+1}, v̇_{n+1}, γ_{n+1}) = 0,      C(q_{n+1}) = 0        (index 3)
//! ```
//! Newton iterates on the position increment `d = h Δq_n` and the multipliers; a
//! correction `δd` changes `v_{n+1}` by `γ/(βh) δd` and `v̇_{n+1}` by
//! `(1 − α_m)/((1 − α_f)βh²) δd`, so the iteration matrix is
//! `S = K + γ/(βh) C + (1 − α_m)/((1 − α_f)βh²) M` (the tangent operator of `exp`
//! taken as the identity: an O(h|v|) approximation that only slows Newton).
//! The factorization is kept across iterations and steps (modified Newton) and
//! rebuilt at the current iterate when the residual falls by less than
//! [`REFRESH_RATIO`] per iteration.

use super::equations::Equations;
use super::saddle::Saddle;
use super::scheme::Coefficients;
use super::IntegrateError;
use crate::kinematics::floating_frame::State;
use crate::linalg::sparse_lu::SymbolicReuse;

/// Newton's starting point for a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Predictor {
    /// `v̇_{n+1} = v̇_n`.
    SameAcceleration,
    /// `v̇_{n+1} = 0`.
    ZeroAcceleration,
}

/// Parameters of the integrator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepParams {
    /// Time step h [s].
    pub step: f64,
    /// Spectral radius at infinity ρ∞ ∈ [0, 1] (1: no numerical dissipation).
    pub rho_inf: f64,
    /// Newton tolerance on the residual ∞-norm, relative to the force scale
    /// `1 + max ‖part‖∞` of the residual parts at the start.
    pub tolerance: f64,
    /// Newton iterations per step before [`IntegrateError::NotConverged`].
    pub max_iterations: usize,
    /// Newton also stops when its correction is below this, translations relative
    /// to the length scale max(1 m, largest |x|), rotations in rad.
    pub increment_tolerance: f64,
}

impl Default for StepParams {
    fn default() -> Self {
        Self {
            step: 1e-2,
            rho_inf: 0.9,
            tolerance: 1e-10,
            max_iterations: 30,
            increment_tolerance: INCREMENT_TOLERANCE,
        }
    }
}

/// Step halvings a failed step may use ([`Integrator::step`]).
pub const MAX_HALVINGS: usize = 6;

/// A residual decrease ratio above which the iteration matrix is rebuilt.
pub const REFRESH_RATIO: f64 = 0.25;

/// Default [`StepParams::increment_tolerance`]. Newton also stops when its
/// correction is at the rounding level of the positions: the beam chords are
/// accumulated displacements whose rounding, ε·|u|, grows with the rotor's rotation
/// (|u| up to twice the radius), so the residual's floor `EA/L·ε|u|` rises from
/// ~1e-6 N at the start to ~1e-4 N for the paper's blade after a quarter turn, above
/// a relative tolerance that suits the start; the matching correction is ~1e-15 m.
pub const INCREMENT_TOLERANCE: f64 = 1e-13;

/// Position, velocity, acceleration, pseudo-acceleration and multipliers at one time.
#[derive(Clone, Debug)]
pub struct DynamicState {
    /// Time t [s].
    pub t: f64,
    pub state: State,
    /// Velocities v (6 per body, see [`super::equations`]).
    pub v: Vec<f64>,
    /// Accelerations v̇.
    pub vdot: Vec<f64>,
    /// The scheme's pseudo-acceleration a.
    pub a: Vec<f64>,
    /// Joint multipliers γ (reactions [N, N·m]).
    pub gamma: Vec<f64>,
    /// Accumulated rotation of the hub about its own X axis since the start [rad]
    /// (the sum of the steps' hub rotation increments about local X).
    pub rotor_angle: f64,
}

/// Counters of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Stats {
    pub steps: usize,
    pub iterations: usize,
    pub factorizations: usize,
    /// Steps that were split in two after Newton failed.
    pub halvings: usize,
    /// Largest accepted residual relative to the force scale.
    pub max_relative_residual: f64,
    /// Largest accepted constraint violation ‖C(q)‖∞ [m, −].
    pub max_constraint_violation: f64,
}

/// The time integrator.
pub struct Integrator<'m> {
    pub eq: Equations<'m>,
    pub coefficients: Coefficients,
    pub params: StepParams,
    pub current: DynamicState,
    pub stats: Stats,
    /// `1 + max ‖part‖∞` of the residual parts at the start [N, N·m].
    pub force_scale: f64,
    /// Constraint tolerance [m, −]: 1e-12 · max(1 m, largest |x|).
    pub constraint_tolerance: f64,
    saddle: Option<Saddle>,
    /// The symbolic analysis of the iteration matrix's sparse LU, kept across the
    /// run's refactorizations (same structure; the same factors bitwise).
    symbolic: SymbolicReuse,
    /// Length scale of the translation increments [m]: max(1 m, largest |x|).
    length_scale: f64,
}

pub(crate) fn norm_inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a: f64, b| {
        if a.is_nan() || b.is_nan() {
            f64::NAN
        } else {
            a.max(b.abs())
        }
    })
}

impl<'m> Integrator<'m> {
    /// An integrator from a consistent start ([`consistent_start`]).
    pub fn new(
        eq: Equations<'m>,
        start: DynamicState,
        params: StepParams,
    ) -> Result<Self, IntegrateError> {
        if !(params.step.is_finite() && params.step > 0.0) {
            return Err(IntegrateError::Invalid {
                field: "step".into(),
                rule: "the time step must be finite and > 0 s".into(),
                value: params.step,
            });
        }
        if !(params.tolerance > 0.0 && params.tolerance < 1e-2) {
            return Err(IntegrateError::Invalid {
                field: "tolerance".into(),
                rule: "the Newton tolerance must be in (0, 1e-2)".into(),
                value: params.tolerance,
            });
        }
        let coefficients = Coefficients::from_rho_inf(params.rho_inf, "rho_inf")?;
        let parts = eq.residual_parts(&start.state, &start.v, &start.vdot, &start.gamma);
        let force_scale = 1.0
            + [&parts.inertial, &parts.beam, &parts.load, &parts.constraint]
                .iter()
                .map(|p| norm_inf(p))
                .fold(0.0, f64::max);
        let xmax = start.state.x.iter().map(|x| x.norm()).fold(1.0, f64::max);
        Ok(Self {
            eq,
            coefficients,
            params,
            current: start,
            stats: Stats::default(),
            force_scale,
            constraint_tolerance: 1e-12 * xmax,
            saddle: None,
            symbolic: SymbolicReuse::default(),
            length_scale: xmax,
        })
    }

    fn accept(&mut self, rn: f64, cn: f64, iterations: usize) {
        self.stats.steps += 1;
        self.stats.iterations += iterations;
        self.stats.max_relative_residual =
            self.stats.max_relative_residual.max(rn / self.force_scale);
        self.stats.max_constraint_violation = self.stats.max_constraint_violation.max(cn);
    }

    /// Advances one step h. Newton starts from the predictor `v̇_{n+1} = v̇_n`; if it
    /// diverges or does not converge, the step is retried from `v̇_{n+1} = 0`, and if
    /// that fails too, as two steps of h/2 (recursively, down to h/2^[`MAX_HALVINGS`]).
    /// A violent start — a hub released under an unbalanced torque, or a start along
    /// an eigenvector of an inexact linearization, whose stiff components carry
    /// accelerations of 10³–10⁴ rad/s² — needs the shorter steps only for the first
    /// few steps, until ρ∞ < 1 has damped the stiff transient.
    pub fn step(&mut self) -> Result<(), IntegrateError> {
        self.step_with(self.params.step, 0)
    }

    fn step_with(&mut self, h: f64, depth: usize) -> Result<(), IntegrateError> {
        self.eq
            .rebase_revolutes(&self.current.state, &mut self.current.gamma);
        let first = match self.attempt(h, Predictor::SameAcceleration) {
            Ok(()) => return Ok(()),
            Err(e @ IntegrateError::Singular { .. }) => return Err(e),
            Err(e) => e,
        };
        self.saddle = None;
        let second = match self.attempt(h, Predictor::ZeroAcceleration) {
            Ok(()) => return Ok(()),
            Err(e @ IntegrateError::Singular { .. }) => return Err(e),
            Err(e) => e,
        };
        if depth >= MAX_HALVINGS {
            drop(first);
            return Err(second);
        }
        self.saddle = None;
        self.stats.halvings += 1;
        self.step_with(0.5 * h, depth + 1)?;
        self.step_with(0.5 * h, depth + 1)?;
        // the factorization belongs to h/2
        self.saddle = None;
        Ok(())
    }

    fn attempt(&mut self, h: f64, predictor: Predictor) -> Result<(), IntegrateError> {
        let c_v = self.coefficients.damping_factor(h);
        let c_a = self.coefficients.mass_factor(h);
        let step = Step {
            cur: self.current.clone(),
            h,
            c: self.coefficients,
        };
        let mut d = step.predictor(predictor);
        let mut gamma = step.cur.gamma.clone();
        let t1 = step.cur.t + h;
        let (mut previous, mut first) = (f64::INFINITY, f64::INFINITY);
        let mut fresh = false;
        let scale = self.force_scale;
        let ctol = self.constraint_tolerance;
        let hub = self.eq.model.hub;
        for it in 0..=self.params.max_iterations {
            let q1 = self.eq.advance(&step.cur.state, &d);
            let (_, v1, vd1) = step.at(&d);
            let r = self.eq.residual(&q1, &v1, &vd1, &gamma);
            let c = self.eq.constraint_values(&q1);
            let (rn, cn) = (norm_inf(&r), norm_inf(&c));
            if !rn.is_finite() || !cn.is_finite() || (it > 2 && rn > 1e6 * first) {
                return Err(IntegrateError::NonFinite { time: t1 });
            }
            if it == 0 {
                first = rn;
            }
            if rn <= self.params.tolerance * scale && cn <= ctol {
                self.finish(&step, &d, gamma, (rn, cn), it);
                return Ok(());
            }
            if it == self.params.max_iterations {
                return Err(IntegrateError::NotConverged {
                    time: t1,
                    iterations: it,
                    residual: rn,
                    relative: rn / scale,
                    constraint: cn,
                });
            }
            let slow = it > 0 && rn > REFRESH_RATIO * previous;
            if self.saddle.is_none() || (slow && !fresh) {
                let (s, bq) = self.eq.iteration_matrix(&q1, &v1, &gamma, c_v, c_a, &d);
                let factored = Saddle::factor_at(&s, &bq, hub, q1.r[hub], &mut self.symbolic);
                self.saddle = Some(factored.ok_or_else(|| {
                    IntegrateError::Singular {
                        time: t1,
                        detail: "the iteration matrix [S (C_qB)ᵀ; C_qB 0] is singular: a DOF has neither mass, stiffness nor constraint, or joints are redundant".into(),
                    }
                })?);
                self.stats.factorizations += 1;
                fresh = true;
            }
            let saddle = self.saddle.as_ref().expect("factored above");
            let (dd, dg) = saddle.solve_turned(&r, &c, &q1.r[hub]);
            d.iter_mut().zip(&dd).for_each(|(x, y)| *x += y);
            gamma.iter_mut().zip(&dg).for_each(|(x, y)| *x += y);
            // the correction is at the rounding level of the positions: the residual
            // is at its round-off floor (see [`INCREMENT_TOLERANCE`])
            let dn = increment_norm(&dd, self.length_scale);
            if dn <= self.params.increment_tolerance && cn <= 1e3 * ctol {
                self.finish(&step, &d, gamma, (rn, cn), it + 1);
                return Ok(());
            }
            previous = rn;
        }
        unreachable!("the loop returns at it == max_iterations")
    }

    /// Accepts the step with position increment `d` and multipliers `gamma`.
    fn finish(
        &mut self,
        step: &Step,
        d: &[f64],
        gamma: Vec<f64>,
        (rn, cn): (f64, f64),
        iterations: usize,
    ) {
        let (a1, v1, vd1) = step.at(d);
        self.accept(rn, cn, iterations);
        self.current = DynamicState {
            t: step.cur.t + step.h,
            state: self.eq.advance(&step.cur.state, d),
            v: v1,
            vdot: vd1,
            a: a1,
            gamma,
            rotor_angle: step.cur.rotor_angle + d[6 * self.eq.model.hub + 3],
        };
    }
}

/// The largest component of a correction, translations per `lscale` [m].
fn increment_norm(dd: &[f64], lscale: f64) -> f64 {
    dd.chunks_exact(6)
        .flat_map(|c| {
            [
                c[0] / lscale,
                c[1] / lscale,
                c[2] / lscale,
                c[3],
                c[4],
                c[5],
            ]
        })
        .fold(0.0, |m: f64, x| m.max(x.abs()))
}

/// One step's kinematics: `(a_{n+1}, v_{n+1}, v̇_{n+1})` as functions of the
/// position increment `d = h Δq_n` (module docs).
struct Step {
    cur: DynamicState,
    h: f64,
    c: Coefficients,
}

impl Step {
    /// The predictor's position increment.
    fn predictor(&self, predictor: Predictor) -> Vec<f64> {
        let (cur, h) = (&self.cur, self.h);
        let Coefficients {
            alpha_m: am,
            alpha_f: af,
            beta: b,
            ..
        } = self.c;
        (0..cur.v.len())
            .map(|i| {
                let vd1 = match predictor {
                    Predictor::SameAcceleration => cur.vdot[i],
                    Predictor::ZeroAcceleration => 0.0,
                };
                let a1 = ((1.0 - af) * vd1 + af * cur.vdot[i] - am * cur.a[i]) / (1.0 - am);
                h * cur.v[i] + h * h * ((0.5 - b) * cur.a[i] + b * a1)
            })
            .collect()
    }

    /// `(a_{n+1}, v_{n+1}, v̇_{n+1})` of the increment `d`.
    fn at(&self, d: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let (cur, h) = (&self.cur, self.h);
        let Coefficients {
            alpha_m: am,
            alpha_f: af,
            beta: b,
            gamma: g,
            ..
        } = self.c;
        let n = cur.v.len();
        let a1: Vec<f64> = (0..n)
            .map(|i| (d[i] - h * cur.v[i] - h * h * (0.5 - b) * cur.a[i]) / (h * h * b))
            .collect();
        let v1: Vec<f64> = (0..n)
            .map(|i| cur.v[i] + h * ((1.0 - g) * cur.a[i] + g * a1[i]))
            .collect();
        let vd1: Vec<f64> = (0..n)
            .map(|i| ((1.0 - am) * a1[i] + am * cur.a[i] - af * cur.vdot[i]) / (1.0 - af))
            .collect();
        (a1, v1, vd1)
    }
}

/// The consistent start at `(state, v)`: the accelerations v̇ and multipliers γ of
///
/// ```text
/// ┌ M   (C_qB)ᵀ ┐ ┌ v̇ ┐     ┌ r(q, v, 0, 0) ┐
/// └ C_qB   0    ┘ └ γ ┘ = − └ c(q, v)       ┘
/// ```
/// (the residual is linear in v̇ and γ; `c = d²/dt² C(q ∘ exp(t v))` at t = 0 is the
/// constraints' velocity-quadratic acceleration, by a fourth-order central
/// difference with |t·v| ≈ 0.01), refined twice on the exact residual. `state` must
/// satisfy the constraints and `v` their velocity form ([`project`]).
pub fn consistent_start(
    eq: &Equations,
    state: State,
    v: Vec<f64>,
) -> Result<DynamicState, IntegrateError> {
    let (n, m) = eq.dims();
    let mut vdot = vec![0.0; n];
    let mut gamma = vec![0.0; m];
    let c = constraint_acceleration(eq, &state, &v);
    let mass = eq.mass(&state, &v);
    let bq = eq.constraint_jacobian(&state);
    let lu = Saddle::factor(&mass, &bq).ok_or_else(|| {
        IntegrateError::InitialAccelerations(
            "[M (C_qB)ᵀ; C_qB 0] is singular: a DOF without mass is not constrained".into(),
        )
    })?;
    let parts = eq.residual_parts(&state, &v, &vdot, &gamma);
    let scale = 1.0
        + [&parts.inertial, &parts.beam, &parts.load]
            .iter()
            .map(|p| norm_inf(p))
            .fold(0.0, f64::max);
    let mut rn = f64::INFINITY;
    for _ in 0..3 {
        let r = eq.residual(&state, &v, &vdot, &gamma);
        let mut cc = bq.mul_vec(&vdot);
        cc.iter_mut().zip(&c).for_each(|(x, y)| *x += y);
        rn = norm_inf(&r);
        let (dv, dg) = lu.solve(&r, &cc);
        vdot.iter_mut().zip(&dv).for_each(|(x, y)| *x += y);
        gamma.iter_mut().zip(&dg).for_each(|(x, y)| *x += y);
    }
    let r = eq.residual(&state, &v, &vdot, &gamma);
    let last = norm_inf(&r);
    if !(last <= 1e-9 * scale) {
        return Err(IntegrateError::InitialAccelerations(format!(
            "the accelerations of the start leave a residual {last:.3e} (force scale {scale:.3e}; previous iterate {rn:.3e}): the mass matrix is singular on the constraints' null space (massless unconstrained DOFs)"
        )));
    }
    Ok(DynamicState {
        t: 0.0,
        state,
        a: vdot.clone(),
        vdot,
        v,
        gamma,
        rotor_angle: 0.0,
    })
}

/// `d²/dt² C(q ∘ exp(t v))` at t = 0 (fourth-order central difference).
fn constraint_acceleration(eq: &Equations, state: &State, v: &[f64]) -> Vec<f64> {
    let (_, m) = eq.dims();
    let xmax = state.x.iter().map(|x| x.norm()).fold(1.0, f64::max);
    // largest angular rate [rad/s], translations counted per unit length
    let vmax = v
        .chunks_exact(6)
        .flat_map(|c| [c[0] / xmax, c[1] / xmax, c[2] / xmax, c[3], c[4], c[5]])
        .fold(0.0, |a: f64, b| a.max(b.abs()));
    if vmax == 0.0 || m == 0 {
        return vec![0.0; m];
    }
    let t = 0.01 / vmax;
    let at = |s: f64| {
        let dq: Vec<f64> = v.iter().map(|x| x * s).collect();
        eq.constraint_values(&eq.advance(state, &dq))
    };
    let (p1, m1, p2, m2, z) = (at(t), at(-t), at(2.0 * t), at(-2.0 * t), at(0.0));
    (0..m)
        .map(|i| (-p2[i] + 16.0 * p1[i] - 30.0 * z[i] + 16.0 * m1[i] - m2[i]) / (12.0 * t * t))
        .collect()
}

/// Projects `state` onto the constraints (`q ← q ∘ exp(δq)` with the minimum-norm
/// correction `δq = −(C_qB)ᵀ((C_qB)(C_qB)ᵀ)⁻¹C`, Newton) and `v` onto their velocity
/// form (`v ← v − (C_qB)ᵀ((C_qB)(C_qB)ᵀ)⁻¹(C_qB)v`); the identity metric.
pub fn project(
    eq: &Equations,
    state: State,
    v: Vec<f64>,
) -> Result<(State, Vec<f64>), IntegrateError> {
    let (n, m) = eq.dims();
    if m == 0 {
        return Ok((state, v));
    }
    let identity = {
        let mut t = crate::linalg::Triplets::new(n, n);
        for i in 0..n {
            t.push(i, i, 1.0);
        }
        t
    };
    let singular = || {
        IntegrateError::InitialAccelerations(
            "the constraint Jacobian is rank-deficient: the joints are redundant".into(),
        )
    };
    let xmax = state.x.iter().map(|x| x.norm()).fold(1.0, f64::max);
    let mut s = state;
    for _ in 0..20 {
        let c = eq.constraint_values(&s);
        if norm_inf(&c) <= 1e-13 * xmax {
            break;
        }
        let lu = Saddle::factor(&identity, &eq.constraint_jacobian(&s)).ok_or_else(singular)?;
        let (dq, _) = lu.solve(&vec![0.0; n], &c);
        s = eq.advance(&s, &dq);
    }
    let c = eq.constraint_values(&s);
    if !(norm_inf(&c) <= 1e-11 * xmax) {
        return Err(IntegrateError::InitialAccelerations(format!(
            "the start cannot be placed on the constraints (violation {:.3e})",
            norm_inf(&c)
        )));
    }
    let bq = eq.constraint_jacobian(&s);
    let lu = Saddle::factor(&identity, &bq).ok_or_else(singular)?;
    let (dv, _) = lu.solve(&vec![0.0; n], &bq.mul_vec(&v));
    let v = v.iter().zip(&dv).map(|(a, b)| a + b).collect();
    Ok((s, v))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::constraint::Constraints;
    use crate::model::samples::{rigid_body, BodyFreedom};
    use nalgebra::Vector3;

    fn free_body() -> crate::model::Model {
        rigid_body(2.0, [5.7, 3.3, 1.9], Vector3::zeros(), BodyFreedom::Free).unwrap()
    }

    /// A free body drifting at constant velocity and spinning about a principal
    /// axis: the scheme reproduces the motion exactly (to round-off) at any step.
    #[test]
    fn uniform_motion_is_exact() {
        let m = free_body();
        let eq = Equations::new(&m, Constraints::of_model(&m));
        let v = vec![0.3, -0.2, 0.1, 0.0, 0.0, 2.0];
        let start = consistent_start(&eq, State::reference(&m), v).unwrap();
        let params = StepParams {
            step: 0.05,
            ..StepParams::default()
        };
        let mut it = Integrator::new(eq, start, params).unwrap();
        for _ in 0..40 {
            it.step().unwrap();
        }
        let t = it.current.t;
        let x = it.current.state.x[0];
        assert!((x - Vector3::new(0.3, -0.2, 0.1) * t).norm() < 1e-13, "{x}");
        let r = it.current.state.r[0];
        let exact = crate::math::exp_so3(&Vector3::new(0.0, 0.0, 2.0 * t));
        assert!((r - exact).norm() < 1e-13);
        assert_eq!(it.stats.halvings, 0);
    }

    #[test]
    fn bad_parameters_name_the_field() {
        let m = free_body();
        let eq = Equations::new(&m, Constraints::of_model(&m));
        let start = consistent_start(&eq, State::reference(&m), vec![0.0; 6]).unwrap();
        for (params, field) in [
            (
                StepParams {
                    step: -1.0,
                    ..StepParams::default()
                },
                "step",
            ),
            (
                StepParams {
                    rho_inf: 1.5,
                    ..StepParams::default()
                },
                "rho_inf",
            ),
            (
                StepParams {
                    tolerance: 0.5,
                    ..StepParams::default()
                },
                "tolerance",
            ),
        ] {
            let e = Integrator::new(eq.clone(), start.clone(), params)
                .err()
                .expect("invalid");
            assert!(e.to_string().contains(field), "{e}");
        }
    }
}
