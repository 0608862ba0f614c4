//! Central finite differences of the nonlinear residual, to check every analytic
//! tangent (used by unit and integration tests, and available to users).

use super::inertia::{Motion, SpinUp};
use super::{residual, LinearizeOptions, ResidualParts};
use crate::kinematics::floating_frame::FloatingFrame;
use crate::model::Model;
use crate::operating_point::OperatingPoint;
use faer::Mat;
use nalgebra::Vector3;

/// Which part of the residual to differentiate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    Inertial,
    Beam,
    Load,
    Constraint,
    Spring,
}

fn pick(r: &ResidualParts, p: Part) -> Vec<f64> {
    match p {
        Part::Inertial => r.inertial.clone(),
        Part::Beam => r.beam.clone(),
        Part::Load => r.load.clone(),
        Part::Constraint => r.constraint.clone(),
        Part::Spring => r.spring.clone(),
    }
}

/// With respect to what the derivative is taken.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Wrt {
    /// Configuration increments (stiffness).
    Position,
    /// Velocities (damping).
    Velocity,
    /// Accelerations (mass).
    Acceleration,
    /// Configuration increments with every body's local angular velocity re-evaluated
    /// at the perturbed state, `R_kᵀ w` for the operating point's inertial spin w:
    /// the consistent formulation's stiffness.
    SteadyPosition,
    /// True relative velocities ([`SpinUp::relative`]; a body turning relative to
    /// the spin also sees its local spin components turn): the consistent damping.
    RelativeVelocity,
}

/// `∂(part)/∂(wrt)` by central differences with step `h` (frozen floating frame).
pub fn derivative(
    model: &Model,
    op: &OperatingPoint,
    opts: &LinearizeOptions,
    part: Part,
    wrt: Wrt,
    h: f64,
) -> Mat<f64> {
    let ff = FloatingFrame::new(model, &op.state, opts.blade_frames);
    let n = model.dof_count();
    let mo = Motion::steady(model, &op.state);
    let mut out = Mat::<f64>::zeros(n, n);
    for col in 0..n {
        let eval = |s: f64| {
            let mut d = vec![0.0; n];
            d[col] = s * h;
            match wrt {
                Wrt::Position => pick(
                    &residual(
                        model,
                        &ff,
                        &ff.apply_increment(&op.state, &d),
                        &mo,
                        &op.constraints,
                        &op.gamma,
                    ),
                    part,
                ),
                Wrt::Velocity => pick(
                    &residual(
                        model,
                        &ff,
                        &op.state,
                        &mo.perturbed(0, &d),
                        &op.constraints,
                        &op.gamma,
                    ),
                    part,
                ),
                Wrt::SteadyPosition => {
                    let st = ff.apply_increment(&op.state, &d);
                    // the spin's inertial axis stays put when the hub is perturbed
                    let w = op.state.r[model.hub] * model.spin;
                    let mut mo = Motion::steady(model, &st);
                    for (k, v) in mo.vel.iter_mut().enumerate() {
                        v[1] = st.r[k].transpose() * w;
                    }
                    pick(
                        &residual(model, &ff, &st, &mo, &op.constraints, &op.gamma),
                        part,
                    )
                }
                Wrt::RelativeVelocity => {
                    let v3 = |i: usize| Vector3::new(d[i], d[i + 1], d[i + 2]);
                    let spin_up = SpinUp {
                        relative: (0..model.bodies.len())
                            .map(|k| [v3(6 * k), v3(6 * k + 3)])
                            .collect(),
                        ..SpinUp::default()
                    };
                    pick(
                        &residual(
                            model,
                            &ff,
                            &op.state,
                            &Motion::spinning_up(model, &op.state, &spin_up),
                            &op.constraints,
                            &op.gamma,
                        ),
                        part,
                    )
                }
                Wrt::Acceleration => pick(
                    &residual(
                        model,
                        &ff,
                        &op.state,
                        &mo.perturbed(1, &d),
                        &op.constraints,
                        &op.gamma,
                    ),
                    part,
                ),
            }
        };
        let (p, m) = (eval(1.0), eval(-1.0));
        for r in 0..n {
            out[(r, col)] = (p[r] - m[r]) / (2.0 * h);
        }
    }
    out
}

/// `∂C/∂q` by central differences (m × n).
pub fn constraint_jacobian(
    model: &Model,
    op: &OperatingPoint,
    opts: &LinearizeOptions,
    h: f64,
) -> Mat<f64> {
    let ff = FloatingFrame::new(model, &op.state, opts.blade_frames);
    let n = model.dof_count();
    let m = op.constraints.count;
    let mut out = Mat::<f64>::zeros(m, n);
    for col in 0..n {
        let mut d = vec![0.0; n];
        d[col] = h;
        let p = op.constraints.values(&ff.apply_increment(&op.state, &d));
        d[col] = -h;
        let q = op.constraints.values(&ff.apply_increment(&op.state, &d));
        for r in 0..m {
            out[(r, col)] = (p[r] - q[r]) / (2.0 * h);
        }
    }
    out
}

/// `max |A − B| / max(|A|, |B|, floor)` — the relative deviation used by the checks.
pub fn relative_deviation(a: &Mat<f64>, b: &Mat<f64>, floor: f64) -> f64 {
    let mut dmax = 0.0_f64;
    let mut scale = floor;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            dmax = dmax.max((a[(i, j)] - b[(i, j)]).abs());
            scale = scale.max(a[(i, j)].abs()).max(b[(i, j)].abs());
        }
    }
    dmax / scale
}
