//! Drivetrain: the free rotation mode with a flexible low-speed shaft, a gearbox and
//! a generator — free, braked, and with a generator torque law.
//!
//! Sketch: the paper's rigid rotor (hub + three bearings, J_rotor = 266.64 kg·m²
//! about X; verified-facts) spinning at π rad/s, free about X; a low-speed shaft of
//! stiffness k and damping c to a gearbox of ratio r and a generator of inertia
//! J_gen on the high-speed shaft (reflected: J_g = r² J_gen).
//!
//! Closed forms (derived here): with φ_r, φ_g the rotor and generator angles and a
//! generator torque law of slope s (dQ/dΩ, LSS-referred),
//!
//! ```text
//! J_r φ̈_r + c(φ̇_r − φ̇_g) + k(φ_r − φ_g) = 0
//! J_g φ̈_g − c(φ̇_r − φ̇_g) − k(φ_r − φ_g) − s φ̇_g = 0
//! ⇒ λ · [J_r J_g λ³ + (J_r(c − s) + c J_g) λ² + (k (J_r + J_g) − c s) λ − k s] = 0
//! ```
//! * generator free, s = c = 0: λ = 0 (double: the free rotation mode) and
//!   ω² = k (1/J_r + 1/J_g) (the drivetrain torsion mode);
//! * brake on (φ_g ≡ 0): J_r λ² + cλ + k = 0, ω² = k/J_r: the free rotation mode
//!   becomes the torsion mode against the locked generator;
//! * torque law: one root near s/(J_r + J_g) (the speed-controller pole) and the
//!   torsion pair, from the cubic above;
//! * rigid shaft: J_g adds to the rotor, the speed pole is exactly s/(J_r + J_g).
//!
//! Consistent formulation (the rigid rotation is then a symmetry and its zero is
//! deflated exactly); the paper's terms all included.

use faer::c64;
use rotorfrm::analysis::{analyze, AnalysisOptions};
use rotorfrm::linearize::{Formulation, Include};
use rotorfrm::model::drivetrain::Drivetrain;
use rotorfrm::model::rotor::{build_rotor, RootFreedom, RotorParams};
use rotorfrm::model::{HubTorque, Model};

const J_ROTOR: f64 = 266.64;
const K: f64 = 5.0e4;
const RATIO: f64 = 10.0;
const J_GEN: f64 = 1.2;

fn model(d: Drivetrain, slope: f64) -> Model {
    let mut m = build_rotor(&RotorParams {
        root: RootFreedom::XAxis,
        speed: std::f64::consts::PI,
        drivetrain: Some(d),
        ..RotorParams::default()
    })
    .unwrap();
    m.hub_torque = HubTorque {
        slope,
        ..HubTorque::default()
    };
    m
}

fn flexible(brake: bool, damping: f64) -> Drivetrain {
    Drivetrain {
        shaft_stiffness: Some(K),
        shaft_damping: damping,
        gearbox_ratio: RATIO,
        generator_inertia: J_GEN,
        brake,
    }
}

fn spectrum(m: &Model) -> (Vec<c64>, Vec<c64>) {
    let opts = AnalysisOptions {
        linearize: rotorfrm::linearize::LinearizeOptions {
            formulation: Formulation::Consistent,
            ..Default::default()
        },
        ..AnalysisOptions::default()
    };
    let a = analyze(m, &Include::ALL_PAPER, &opts).unwrap();
    (a.free_rotation.clone(), a.spectrum.eigenvalues.clone())
}

/// Roots of `a₃λ³ + a₂λ² + a₁λ + a₀` (companion matrix).
fn cubic_roots(a: [f64; 4]) -> Vec<c64> {
    let [a3, a2, a1, a0] = a;
    let c = faer::Mat::<f64>::from_fn(3, 3, |i, j| match (i, j) {
        (0, _) => [-a2 / a3, -a1 / a3, -a0 / a3][j],
        (1, 0) | (2, 1) => 1.0,
        _ => 0.0,
    });
    c.eigenvalues().unwrap()
}

fn nearest(set: &[c64], z: c64) -> f64 {
    set.iter()
        .map(|x| (x - z).norm())
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn free_generator_keeps_an_exact_zero_and_has_the_torsion_mode() {
    let m = model(flexible(false, 0.0), 0.0);
    let (fr, all) = spectrum(&m);
    assert_eq!(fr[0], c64::new(0.0, 0.0), "{fr:?}");
    assert!(fr[1].norm() < 1e-9, "{fr:?}");
    let jg = RATIO * RATIO * J_GEN;
    let w = (K * (1.0 / J_ROTOR + 1.0 / jg)).sqrt();
    let e = nearest(&all, c64::new(0.0, w)) / w;
    println!("free generator: torsion ω = {w:.10} rad/s, nearest computed rel {e:.2e}");
    assert!(e < 1e-10, "{w} not in {all:?}");
}

#[test]
fn brake_turns_the_free_rotation_mode_into_the_torsion_mode() {
    for c in [0.0, 40.0] {
        let m = model(flexible(true, c), 0.0);
        let (fr, _) = spectrum(&m);
        // J_r λ² + c λ + k = 0
        let disc = c64::new(c * c - 4.0 * J_ROTOR * K, 0.0).sqrt();
        let want = (c64::new(-c, 0.0) + disc) / (2.0 * J_ROTOR);
        let e = nearest(&fr, want) / want.norm();
        println!("brake, c = {c}: free rotation {fr:?}, closed form {want}, rel {e:.2e}");
        assert!(e < 1e-10, "{fr:?} vs {want}");
    }
}

#[test]
fn generator_torque_law_gives_the_speed_pole_of_the_cubic() {
    let (s, c) = (-30.0, 15.0);
    let jg = RATIO * RATIO * J_GEN;
    let m = model(flexible(false, c), s);
    let (fr, all) = spectrum(&m);
    assert_eq!(fr[0], c64::new(0.0, 0.0));
    let roots = cubic_roots([
        J_ROTOR * jg,
        J_ROTOR * (c - s) + c * jg,
        K * (J_ROTOR + jg) - c * s,
        -K * s,
    ]);
    for r in roots {
        let e = nearest(&all, r) / r.norm();
        println!("torque law: cubic root {r} nearest computed rel {e:.2e}");
        assert!(e < 1e-9, "{r} not in {all:?}");
    }
    // the speed pole is the free rotation partner, near s/J_total
    let pole = fr[1];
    println!("speed pole {pole} vs s/J_total {}", s / (J_ROTOR + jg));
    assert!((pole.re - s / (J_ROTOR + jg)).abs() < 0.02 * (s / (J_ROTOR + jg)).abs());
}

#[test]
fn rigid_shaft_reflects_the_generator_inertia_onto_the_rotor() {
    let s = -30.0;
    let d = Drivetrain {
        gearbox_ratio: RATIO,
        generator_inertia: J_GEN,
        ..Drivetrain::default()
    };
    let (fr, _) = spectrum(&model(d, s));
    let want = s / (J_ROTOR + RATIO * RATIO * J_GEN);
    assert_eq!(fr[0], c64::new(0.0, 0.0));
    assert!(
        (fr[1].re - want).abs() < 1e-12 * want.abs(),
        "{fr:?} vs {want}"
    );
    // rigid shaft and brake: the hub is locked, no free rotation mode
    let braked = build_rotor(&RotorParams {
        drivetrain: Some(Drivetrain { brake: true, ..d }),
        ..RotorParams::default()
    })
    .unwrap();
    assert_eq!(
        braked.joints[0].mask,
        rotorfrm::model::joint::DofMask::FIXED
    );
}

#[test]
fn bad_drivetrain_data_names_the_field() {
    for (d, field) in [
        (
            Drivetrain {
                gearbox_ratio: 0.0,
                ..Drivetrain::default()
            },
            "rotor.drivetrain.gearbox_ratio",
        ),
        (
            Drivetrain {
                shaft_stiffness: Some(-1.0),
                generator_inertia: 1.0,
                ..Drivetrain::default()
            },
            "rotor.drivetrain.shaft_stiffness",
        ),
        (
            Drivetrain {
                shaft_stiffness: Some(1.0),
                ..Drivetrain::default()
            },
            "rotor.drivetrain.generator_inertia",
        ),
        (
            Drivetrain {
                shaft_damping: 2.0,
                ..Drivetrain::default()
            },
            "rotor.drivetrain.shaft_damping",
        ),
    ] {
        let e = build_rotor(&RotorParams {
            drivetrain: Some(d),
            ..RotorParams::default()
        })
        .unwrap_err()
        .to_string();
        assert!(e.contains(field), "{e}");
    }
}
