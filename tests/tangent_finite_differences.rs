//! Every analytic tangent against central finite differences of the nonlinear residual.
//!
//! Sketch: (1) a rigid rotor with non-zero body inertias and mass-centre offsets,
//! spinning at 2.3 rad/s, with arbitrary multipliers (a generic state, not an
//! equilibrium); (2) the paper's flexible rotor (3 elements per blade) with follower
//! loads at its Newton equilibrium, ω = π. Goal: M, Ri, Ki, Kc, C_q, K_f agree with
//! central differences to 1e-6 relative; the paper's beam tangent K_m + K_g equals the
//! exact corotational tangent on the rigid rotation about X (the hub-rotation
//! stiffness that decides the free rotation mode) to 1e-4.

use faer::Mat;
use nalgebra::{Matrix3, Vector3};
use rotorfrm::linearize::fd::{constraint_jacobian, derivative, relative_deviation, Part, Wrt};
use rotorfrm::linearize::{linearize, LinearizeOptions};
use rotorfrm::model::rotor::{build_rotor, RootFreedom, RotorParams};
use rotorfrm::model::samples::{paper_blade, PaperLoads};
use rotorfrm::operating_point::{solve, NewtonParams};

fn check(name: &str, analytic: &Mat<f64>, fd: &Mat<f64>, tol: f64) {
    let d = relative_deviation(analytic, fd, 1e-12);
    assert!(d < tol, "{name}: relative deviation {d:.3e}");
}

fn generic_rigid_rotor() -> (
    rotorfrm::model::Model,
    rotorfrm::operating_point::OperatingPoint,
) {
    let mut m = build_rotor(&RotorParams {
        root: RootFreedom::ThreeAxes,
        speed: 2.3,
        bearing_inertia: [3.0, 5.0, 7.0],
        hub_inertia: [11.0, 6.0, 6.5],
        ..RotorParams::default()
    })
    .unwrap();
    for (k, b) in m.bodies.iter_mut().enumerate() {
        b.mass.offset = Vector3::new(0.03 * k as f64, -0.02, 0.05);
        b.mass.inertia += Matrix3::new(0.0, 0.4, 0.1, 0.4, 0.0, -0.2, 0.1, -0.2, 0.0);
    }
    let mut op = solve(&m, &NewtonParams::default()).unwrap();
    for (i, g) in op.gamma.iter_mut().enumerate() {
        *g += 100.0 * ((i * 37 % 11) as f64 - 5.0);
    }
    (m, op)
}

#[test]
fn inertial_and_constraint_tangents_of_a_generic_rigid_rotor() {
    let (m, op) = generic_rigid_rotor();
    let opts = LinearizeOptions::default();
    let t = linearize(&m, &op, &opts);
    let h = 1e-6;
    check(
        "M",
        &t.mass.to_dense(),
        &derivative(&m, &op, &opts, Part::Inertial, Wrt::Acceleration, h),
        1e-6,
    );
    check(
        "Ri",
        &t.ri.to_dense(),
        &derivative(&m, &op, &opts, Part::Inertial, Wrt::Velocity, h),
        1e-6,
    );
    check(
        "Ki",
        &t.ki.to_dense(),
        &derivative(&m, &op, &opts, Part::Inertial, Wrt::Position, h),
        1e-6,
    );
    check(
        "Kc",
        &t.kc.to_dense(),
        &derivative(&m, &op, &opts, Part::Constraint, Wrt::Position, h),
        1e-6,
    );
    check(
        "Cq",
        &t.cq.to_dense(),
        &constraint_jacobian(&m, &op, &opts, h),
        1e-6,
    );
    let mm = t.mass.to_dense();
    assert!(
        relative_deviation(&mm, &mm.transpose().to_owned(), 1e-12) < 1e-12,
        "M is symmetric"
    );
}

/// The paper's flexible rotor (3 elements per blade) with follower loads at ω = π,
/// its beams using `force`, at its Newton equilibrium.
fn follower_rotor(
    force: rotorfrm::model::beam_euler::BeamForce,
) -> (
    rotorfrm::model::Model,
    rotorfrm::operating_point::OperatingPoint,
) {
    let m = build_rotor(&RotorParams {
        blade: Some(paper_blade(3)),
        root: RootFreedom::XAxis,
        speed: std::f64::consts::PI,
        loads: PaperLoads::Follower.blade_loads(1.0),
        ..RotorParams::default()
    })
    .unwrap()
    .with_beam_force(force);
    let op = solve(&m, &NewtonParams::default()).unwrap();
    (m, op)
}

#[test]
fn tangents_of_the_flexible_rotor_with_follower_loads() {
    let (m, op) = follower_rotor(rotorfrm::model::beam_euler::BeamForce::Paper);
    let opts = LinearizeOptions::default();
    let t = linearize(&m, &op, &opts);
    check(
        "M",
        &t.mass.to_dense(),
        &derivative(&m, &op, &opts, Part::Inertial, Wrt::Acceleration, 1e-6),
        1e-6,
    );
    check(
        "Ri",
        &t.ri.to_dense(),
        &derivative(&m, &op, &opts, Part::Inertial, Wrt::Velocity, 1e-6),
        1e-6,
    );
    check(
        "Ki",
        &t.ki.to_dense(),
        &derivative(&m, &op, &opts, Part::Inertial, Wrt::Position, 1e-6),
        1e-6,
    );
    check(
        "Kc",
        &t.kc.to_dense(),
        &derivative(&m, &op, &opts, Part::Constraint, Wrt::Position, 1e-6),
        1e-6,
    );
    check(
        "Kf",
        &t.kf.to_dense(),
        &derivative(&m, &op, &opts, Part::Load, Wrt::Position, 1e-6),
        1e-6,
    );
    check(
        "Cq",
        &t.cq.to_dense(),
        &constraint_jacobian(&m, &op, &opts, 1e-6),
        1e-6,
    );
}

/// Without external loads the blades carry only the centrifugal axial force, and the
/// textbook K_g then carries the whole hub-rotation stiffness of the beams. (With
/// follower loads the exact tangent also rotates shear forces and bending moments,
/// which K_g omits — the term the consistent formulation adds.)
#[test]
fn paper_beam_tangent_is_exact_on_the_rigid_rotation_of_a_spinning_rotor() {
    let m = build_rotor(&RotorParams {
        blade: Some(paper_blade(3)),
        root: RootFreedom::XAxis,
        speed: std::f64::consts::PI,
        ..RotorParams::default()
    })
    .unwrap();
    let op = solve(&m, &NewtonParams::default()).unwrap();
    let opts = LinearizeOptions::default();
    let t = linearize(&m, &op, &opts);
    // beam: rigid rotation about X, φ = (hub δθ_x = 1, every body's δθ = its local X axis)
    let n = m.dof_count();
    let mut phi = vec![0.0; n];
    phi[6 * m.hub + 3] = 1.0;
    for (k, _) in m.bodies.iter().enumerate() {
        if k != m.hub {
            let ax = op.state.r[k].transpose() * Vector3::x();
            for i in 0..3 {
                phi[6 * k + 3 + i] = ax[i];
            }
        }
    }
    let kfd = derivative(&m, &op, &opts, Part::Beam, Wrt::Position, 1e-7);
    let quad = |k: &Mat<f64>| {
        let mut s = 0.0;
        for i in 0..n {
            for j in 0..n {
                s += phi[i] * k[(i, j)] * phi[j];
            }
        }
        s
    };
    let mut kt = t.km.clone();
    kt.add_scaled(&t.kg, 1.0);
    let (a, b) = (quad(&kt.to_dense()), quad(&kfd));
    assert!(
        (a - b).abs() < 1e-4 * a.abs().max(b.abs()),
        "hub-rotation stiffness: paper {a:.6e} vs exact {b:.6e}"
    );
    assert!(a.abs() > 1e3, "the rigid rotation is loaded: {a}");
}

/// The consistent formulation's beam stiffness K_m + K_g(current) + K_sm is the exact
/// tangent of the assembled self-equilibrated beam forces (follower loads, ω = π):
/// against central differences of the full nonlinear residual's beam part, 1e-6.
#[test]
fn consistent_beam_tangent_of_the_assembled_rotor() {
    use rotorfrm::linearize::Formulation;
    use rotorfrm::model::beam_euler::BeamForce;
    let (m, op) = follower_rotor(BeamForce::Equilibrated);
    let opts = LinearizeOptions {
        formulation: Formulation::Consistent,
        ..LinearizeOptions::default()
    };
    let t = linearize(&m, &op, &opts);
    let mut kb = t.km.clone();
    kb.add_scaled(&t.kg, 1.0);
    kb.add_scaled(&t.ksm, 1.0);
    check(
        "K_m + K_g + K_sm",
        &kb.to_dense(),
        &derivative(&m, &op, &opts, Part::Beam, Wrt::Position, 1e-7),
        1e-6,
    );
}

/// The consistent formulation's inertial terms: K_i + R_i S is the tangent of the
/// steady residual (every body keeps spinning with the hub at the perturbed
/// configuration), and R_i + M S the derivative with respect to true relative
/// velocities (with the turning of the local spin components). Follower loads,
/// ω = π, against central differences of the nonlinear residual, 1e-6.
#[test]
fn consistent_inertial_tangents_with_rotation_kinematics() {
    use rotorfrm::linearize::Formulation;
    use rotorfrm::model::beam_euler::BeamForce;
    let (m, op) = follower_rotor(BeamForce::Equilibrated);
    let opts = LinearizeOptions {
        formulation: Formulation::Consistent,
        ..LinearizeOptions::default()
    };
    let t = linearize(&m, &op, &opts);
    check(
        "Ki + Ri S",
        &t.ki.to_dense(),
        &derivative(&m, &op, &opts, Part::Inertial, Wrt::SteadyPosition, 1e-6),
        1e-6,
    );
    check(
        "Ri + M S",
        &t.ri.to_dense(),
        &derivative(&m, &op, &opts, Part::Inertial, Wrt::RelativeVelocity, 1e-6),
        1e-6,
    );
    // the kinematic terms are not negligible on the rotation rows: the paper's
    // velocity-level K_i misses the steady residual's tangent there
    let paper = linearize(&m, &op, &LinearizeOptions::default());
    let fd = derivative(&m, &op, &opts, Part::Inertial, Wrt::SteadyPosition, 1e-6);
    let worst_row = (0..fd.nrows())
        .map(|r| {
            let d = (0..fd.ncols())
                .map(|c| (paper.ki.to_dense()[(r, c)] - fd[(r, c)]).abs())
                .fold(0.0, f64::max);
            let s = (0..fd.ncols())
                .map(|c| fd[(r, c)].abs())
                .fold(0.0, f64::max);
            d / s.max(1e-300)
        })
        .fold(0.0, f64::max);
    assert!(worst_row > 1e-3, "row-relative deviation {worst_row:.2e}");
}

/// The hub torque law Q(Ω) is part of the nonlinear residual; its linearization, the
/// damping −dQ/dΩ of the hub rotation about X, is the derivative of the residual's
/// load part with respect to the velocities (and the only one: no other load
/// depends on them).
#[test]
fn hub_torque_law_damping_is_the_derivative_of_the_residual() {
    use rotorfrm::model::beam_euler::BeamForce;
    let (mut m, _) = follower_rotor(BeamForce::Paper);
    m.hub_torque.slope = -2.0e4;
    let op = solve(&m, &NewtonParams::default()).unwrap();
    let opts = LinearizeOptions::default();
    let t = linearize(&m, &op, &opts);
    let fd = derivative(&m, &op, &opts, Part::Load, Wrt::Velocity, 1e-6);
    // measured 2.2e-8: the central difference's round-off on the hub row, which also
    // carries the follower loads' 4e6 N·m
    check("R_Q", &t.rq.to_dense(), &fd, 1e-6);
    assert!((fd[(6 * m.hub + 3, 6 * m.hub + 3)] - 2.0e4).abs() < 1e-6 * 2.0e4);
}
