//! Rotating cantilever with a tip mass: flap frequencies against an independent
//! solution of the continuous problem.
//!
//! Sketch: the nondimensional uniform Euler–Bernoulli blade of
//! `rotating_cantilever_wright_bir.rs` (EI = ρA = L = 1, hub locked, ρI = 0) with a
//! tip mass M (and, where said, its rotary inertia), hub radius r₀.
//!
//! References:
//! * Ω = 0, point mass: the classical characteristic equation of a clamped beam
//!   with a tip mass, `1 + cos β cosh β + μ β (cos β sinh β − sin β cosh β) = 0`,
//!   μ = M/(ρAL), ω = β² (Blevins, *Formulas for natural frequency and mode shape*,
//!   1979, Table 8-8), solved here by bisection.
//! * Rotating, with tip mass and tip rotary inertia: an independent shooting
//!   solution (tests/rotating_beam) of `EI w'''' − (N w')' = ρAω² w` with
//!   `N(x) = ρAΩ²(r₀(L − x) + (L² − x²)/2) + MΩ²(r₀ + L)`, tip conditions
//!   `EI w'' = (J_y ω² − Ω²(J_z − J_x)) w'` and `(EI w'')' − N w' = M ω² w` — derived
//!   from the variational boundary terms of the tip mass (its centrifugal pull
//!   stretches the blade; its rotary inertia about the flap axis has the centrifugal
//!   stiffness Ω²(J_z − J_x) of a body tilted in a spinning frame). The shooter
//!   itself reproduces the characteristic equation at Ω = 0.

mod rotating_beam;

use rotating_beam::{clamped_frequencies, RotatingBeam};
use rotorfrm::linearize::{Formulation, Include};
use rotorfrm::model::beam_euler::BeamSection;
use rotorfrm::model::blade_structure::TipMass;
use rotorfrm::model::rotor::{build_rotor, BladeParams, RootFreedom, RotorParams};
use rotorfrm::model::Model;

fn rotor(elements: usize, speed: f64, hub_radius: f64, tip: TipMass) -> Model {
    build_rotor(&RotorParams {
        blades: 3,
        hub_mass: 1.0,
        bearing_mass: 1.0,
        bearing_radius: hub_radius,
        root: RootFreedom::Locked,
        speed,
        tip_mass: Some(tip),
        blade: Some(
            BladeParams {
                length: 1.0,
                elements,
                section: BeamSection {
                    ea: 1e8,
                    gj: 1e4,
                    ei_y: 1.0,
                    ei_z: 1e4,
                    rho_a: 1.0,
                    rho_iy: 0.0,
                    rho_iz: 0.0,
                    polar_gyration2: 0.0,
                },
            }
            .into(),
        ),
        ..RotorParams::default()
    })
    .unwrap()
}

/// Roots β of the clamped–tip-mass characteristic equation below `beta_max`.
fn characteristic_roots(mu: f64, count: usize) -> Vec<f64> {
    let f = |b: f64| 1.0 + b.cos() * b.cosh() + mu * b * (b.cos() * b.sinh() - b.sin() * b.cosh());
    let mut out = vec![];
    let mut b0 = 0.1;
    while out.len() < count {
        let b1 = b0 + 1e-3;
        if f(b0).signum() != f(b1).signum() {
            let (mut a, mut c) = (b0, b1);
            for _ in 0..100 {
                let m = 0.5 * (a + c);
                if f(m).signum() == f(a).signum() {
                    a = m;
                } else {
                    c = m;
                }
            }
            out.push(0.5 * (a + c));
        }
        b0 = b1;
    }
    out
}

fn beam(speed: f64, hub_radius: f64, tip: &TipMass) -> RotatingBeam {
    RotatingBeam {
        ei: 1.0,
        rho_a: 1.0,
        length: 1.0,
        hub_radius,
        speed,
        tip_mass: tip.mass,
        tip_inertia: tip.inertia,
    }
}

#[test]
fn shooter_matches_the_characteristic_equation_at_rest() {
    let tip = TipMass {
        mass: 0.5,
        ..TipMass::default()
    };
    let beta = characteristic_roots(0.5, 3);
    let w = beam(0.0, 0.0, &tip).frequencies(3);
    for k in 0..3 {
        let want = beta[k] * beta[k];
        assert!((w[k] - want).abs() < 1e-8 * want, "{} vs {want}", w[k]);
    }
}

#[test]
fn tip_mass_flap_frequencies_match_the_reference() {
    let cases = [
        // (speed, hub radius, tip mass)
        (
            0.0,
            0.0,
            TipMass {
                mass: 0.5,
                ..TipMass::default()
            },
        ),
        (
            8.0,
            0.0,
            TipMass {
                mass: 0.5,
                ..TipMass::default()
            },
        ),
        (
            8.0,
            0.5,
            TipMass {
                mass: 0.25,
                ..TipMass::default()
            },
        ),
        (
            6.0,
            0.0,
            TipMass {
                mass: 0.3,
                inertia: [0.002, 0.01, 0.012],
                offset: [0.0; 3],
            },
        ),
    ];
    for (speed, r0, tip) in cases {
        let want = beam(speed, r0, &tip).frequencies(3);
        let got = clamped_frequencies(
            &rotor(100, speed, r0, tip),
            &Include::ALL_PAPER,
            Formulation::Consistent,
            3,
        );
        for k in 0..3 {
            let e = (got[k] - want[k]).abs() / want[k];
            println!(
                "Ω = {speed}, r₀ = {r0}, M = {}, J = {:?}: mode {} ours {:.5} reference {:.5} rel {e:.2e}",
                tip.mass,
                tip.inertia,
                k + 1,
                got[k],
                want[k]
            );
            assert!(e < 1e-3, "mode {}: {} vs {}", k + 1, got[k], want[k]);
        }
    }
}
