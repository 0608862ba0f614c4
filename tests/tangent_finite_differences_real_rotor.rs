//! The tangents of a rotor that uses every new model feature, against central finite
//! differences of the nonlinear residual, and the consistent formulation's exact
//! free-rotation zero on it.
//!
//! Sketch: 3 blades from spanwise stations (taper, linear twist 0.3 → −0.1 rad,
//! chordwise and flapwise mass-centre offsets), 3 elements each, a tip mass with
//! offset and inertia, precone 5°, pitch 8°, flap–lag (Hooke) hinges with springs and
//! dampers at r₀ = 0.3 m, a drivetrain (flexible damped shaft, gearbox, generator)
//! with a generator torque law, follower loads, ω = 2.3 rad/s, free about X, at its
//! Newton equilibrium. Goal: M, R_i, K_i, K_c, K_f, C_q and the spring–damper terms
//! K_s, R_s agree with central differences to 1e-6 relative, for both end-force
//! models; in the consistent formulation K_s equals the derivative with the spin's
//! inertial axis held (the true rotation increments); and, with the loads' torque
//! balanced, the free rotation mode's zero is exact (the rigid rotation is a null
//! vector of the whole linearization).

use faer::Mat;
use rotorfrm::analysis::{analyze, AnalysisOptions};
use rotorfrm::eigen::sparse::Solver;
use rotorfrm::linearize::fd::{constraint_jacobian, derivative, relative_deviation, Part, Wrt};
use rotorfrm::linearize::{linearize, Formulation, Include, LinearizeOptions};
use rotorfrm::model::beam_euler::BeamForce;
use rotorfrm::model::blade_mesh::SpanwiseBlade;
use rotorfrm::model::blade_structure::{BladeStructure, Station, TipMass};
use rotorfrm::model::drivetrain::Drivetrain;
use rotorfrm::model::hinge::{Hinge, HingeKind, HingeSpring};
use rotorfrm::model::rotor::{build_rotor, BladeLoads, RootFreedom, RotorParams};
use rotorfrm::model::{HubTorque, Model};
use rotorfrm::operating_point::{solve, NewtonParams, OperatingPoint};

fn check(name: &str, analytic: &Mat<f64>, fd: &Mat<f64>, tol: f64) {
    let d = relative_deviation(analytic, fd, 1e-12);
    println!("{name}: relative deviation {d:.2e}");
    assert!(d < tol, "{name}: relative deviation {d:.3e}");
}

fn station(span: f64, m: f64, twist: f64, c: [f64; 2]) -> Station {
    Station {
        span,
        mass_per_length: m,
        flap_inertia: 0.02 * m,
        edge_inertia: 0.1 * m,
        ei_flap: 8.0e7 * m / 900.0,
        ei_edge: 6.0e8 * m / 900.0,
        gj: 1.0e8 * m / 900.0,
        ea: 2.5e10 * m / 900.0,
        twist,
        mass_offset: c,
        shear_centre_offset: [0.0; 2],
        tension_centre_offset: [0.0; 2],
    }
}

pub fn real_rotor(loads: bool) -> Model {
    let structure = BladeStructure {
        length: 6.0,
        stations: vec![
            station(0.0, 900.0, 0.3, [0.05, 0.01]),
            station(0.4, 700.0, 0.1, [0.08, -0.02]),
            station(1.0, 300.0, -0.1, [0.02, 0.03]),
        ],
        tip_mass: Some(TipMass {
            mass: 40.0,
            inertia: [0.5, 2.0, 2.5],
            offset: [0.1, 0.03, -0.02],
        }),
    };
    let spring = HingeSpring {
        stiffness: 2.0e6,
        damping: 3.0e4,
    };
    let mut m = build_rotor(&RotorParams {
        blade: Some(SpanwiseBlade::new(structure, 3).into()),
        bearing_radius: 0.3,
        root: RootFreedom::XAxis,
        speed: 2.3,
        precone: 5f64.to_radians(),
        pitch: 8f64.to_radians(),
        hinge: Some(Hinge {
            kind: HingeKind::FlapLag,
            flap: spring,
            lag: HingeSpring {
                stiffness: 5.0e6,
                damping: 1.0e4,
            },
        }),
        drivetrain: Some(Drivetrain {
            shaft_stiffness: Some(4.0e7),
            shaft_damping: 2.0e5,
            gearbox_ratio: 50.0,
            generator_inertia: 2.0,
            brake: false,
        }),
        loads: if loads {
            BladeLoads::Follower {
                out_of_plane: 2.0e5,
                in_plane: 5.0e4,
            }
        } else {
            BladeLoads::None
        },
        ..RotorParams::default()
    })
    .unwrap();
    m.hub_torque = HubTorque {
        slope: -4.0e4,
        ..HubTorque::default()
    };
    m
}

fn at_equilibrium(force: BeamForce) -> (Model, OperatingPoint) {
    let m = real_rotor(true).with_beam_force(force);
    let op = solve(&m, &NewtonParams::default()).unwrap();
    (m, op)
}

#[test]
fn every_tangent_of_the_real_rotor_matches_finite_differences() {
    for force in [BeamForce::Paper, BeamForce::Equilibrated] {
        let (m, op) = at_equilibrium(force);
        println!("{force:?}: Newton {:?}", op.newton);
        let opts = LinearizeOptions::default();
        let t = linearize(&m, &op, &opts);
        let h = 1e-6;
        let fd = |part, wrt| derivative(&m, &op, &opts, part, wrt, h);
        check(
            "M",
            &t.mass.to_dense(),
            &fd(Part::Inertial, Wrt::Acceleration),
            1e-6,
        );
        check(
            "Ri",
            &t.ri.to_dense(),
            &fd(Part::Inertial, Wrt::Velocity),
            1e-6,
        );
        check(
            "Ki",
            &t.ki.to_dense(),
            &fd(Part::Inertial, Wrt::Position),
            1e-6,
        );
        check(
            "Kc",
            &t.kc.to_dense(),
            &fd(Part::Constraint, Wrt::Position),
            1e-6,
        );
        check("Kf", &t.kf.to_dense(), &fd(Part::Load, Wrt::Position), 1e-6);
        check(
            "Ks",
            &t.ks.to_dense(),
            &fd(Part::Spring, Wrt::Position),
            1e-6,
        );
        check(
            "Rs",
            &t.rs.to_dense(),
            &fd(Part::Spring, Wrt::Velocity),
            1e-6,
        );
        check(
            "Cq",
            &t.cq.to_dense(),
            &constraint_jacobian(&m, &op, &opts, h),
            1e-6,
        );
        let mm = t.mass.to_dense();
        assert!(relative_deviation(&mm, &mm.transpose().to_owned(), 1e-12) < 1e-12);
        // consistent: the spring–dampers' stiffness with true rotation increments
        let copts = LinearizeOptions {
            formulation: Formulation::Consistent,
            ..opts
        };
        let tc = linearize(&m, &op, &copts);
        check(
            "Ks (consistent)",
            &tc.ks.to_dense(),
            &derivative(&m, &op, &copts, Part::Spring, Wrt::SteadyPosition, h),
            1e-6,
        );
        check(
            "Rs (consistent)",
            &tc.rs.to_dense(),
            &derivative(&m, &op, &copts, Part::Spring, Wrt::RelativeVelocity, h),
            1e-6,
        );
    }
}

/// With the consistent formulation and the loads' torque balanced by the torque
/// law, the rigid rotation of rotor and generator is a symmetry: its zero is
/// deflated (exact) and the partner is the speed pole.
#[test]
fn consistent_free_rotation_of_the_real_rotor_is_an_exact_zero() {
    let mut o = AnalysisOptions {
        balance_hub_torque: true,
        solver: Solver::KrylovSchur,
        ..AnalysisOptions::default()
    };
    o.linearize.formulation = Formulation::Consistent;
    for loads in [false, true] {
        let m = real_rotor(loads);
        let a = analyze(&m, &Include::ALL_PAPER, &o).unwrap();
        let s = a.symmetry[0];
        println!(
            "loads {loads}: free rotation {:?}, symmetry {:.2e} (componentwise {:.2e}), deflated {}",
            a.free_rotation, s.stiffness_backward, s.stiffness_componentwise, s.deflated
        );
        assert!(s.deflated, "{s:?}");
        assert_eq!(a.free_rotation[0].norm(), 0.0);
        assert!(
            a.free_rotation[1].re < 0.0,
            "the torque law damps: {:?}",
            a.free_rotation
        );
    }
}
