//! Rotating uniform cantilever: flap frequencies against Wright et al. (1982) as
//! tabulated by Bir (2009).
//!
//! Sketch: a uniform Euler–Bernoulli blade clamped at the rotor axis (hub radius 0),
//! the hub locked (`RootFreedom::Locked`: the clamped-blade spectrum, each mode once
//! per blade), spinning at Ω; flap = bending out of the rotor plane, stiffened by the
//! centrifugal axial force. Nondimensional: EI = ρA = L = 1, so ω̄ = ω√(ρAL⁴/EI) = ω
//! and Ω̄ = Ω. Plain Euler–Bernoulli (ρI = 0: the rotations are condensed), very
//! large EA (inextensible), edgewise bending 10⁴ times stiffer (out of the way).
//!
//! Sources: A. D. Wright, C. E. Smith, R. W. Thresher, J. L. C. Wang, "Vibration modes
//! of centrifugally stiffened beams", J. Appl. Mech. 49 (1982) 197–202; tabulated in
//! G. S. Bir, "Blades and towers modal analysis code (BModes): verification of blade
//! modal analysis capability", AIAA 2009-1035, Table 3a: Ω̄ = 0: 3.516, 22.035,
//! 61.697; Ω̄ = 6: 7.360, 26.809, 66.684; Ω̄ = 12: 13.170, 37.603, 79.615. With a hub
//! radius (r₀ = L) the reference is an independent shooting solution of the same
//! differential equation (tests/rotating_beam), itself checked here against the
//! table at r₀ = 0.
//!
//! Solver: Krylov–Schur on the collective MBC block (the dense state-matrix path
//! loses ε‖A‖ absolute accuracy on this stiff model, issue 15). 100 elements per
//! blade: the lumped-mass discretization error of the third mode is then below 0.1 %.

mod rotating_beam;

use rotating_beam::{clamped_frequencies, RotatingBeam};
use rotorfrm::linearize::{Formulation, Include};
use rotorfrm::model::beam_euler::BeamSection;
use rotorfrm::model::rotor::{build_rotor, BladeParams, RootFreedom, RotorParams};
use rotorfrm::model::Model;

/// The nondimensional beam as a 3-bladed rotor with a locked hub.
fn rotor(elements: usize, speed: f64, hub_radius: f64) -> Model {
    build_rotor(&RotorParams {
        blades: 3,
        hub_mass: 1.0,
        bearing_mass: 1.0,
        bearing_radius: hub_radius,
        root: RootFreedom::Locked,
        speed,
        blade: Some(
            BladeParams {
                length: 1.0,
                elements,
                section: BeamSection {
                    ea: 1e8,
                    gj: 1.0,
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

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Bir (2009) Table 3a, hub radius 0.
const TABLE: [(f64, [f64; 3]); 3] = [
    (0.0, [3.516, 22.035, 61.697]),
    (6.0, [7.360, 26.809, 66.684]),
    (12.0, [13.170, 37.603, 79.615]),
];

#[test]
fn reference_solution_reproduces_the_table() {
    for (speed, want) in TABLE {
        let beam = RotatingBeam::uniform(speed);
        let got = beam.frequencies(3);
        for (g, w) in got.iter().zip(want) {
            // the table's printed digits
            assert!((g - w).abs() <= 6e-4, "Ω̄ = {speed}: {g} vs {w}");
        }
    }
}

#[test]
fn flap_frequencies_match_wright_bir_within_0_1_percent() {
    for formulation in [Formulation::Consistent, Formulation::Paper] {
        for (speed, want) in TABLE {
            let m = rotor(100, speed, 0.0);
            let got = clamped_frequencies(&m, &Include::ALL_PAPER, formulation, 3);
            for k in 0..3 {
                let e = rel(got[k], want[k]);
                println!(
                    "{formulation:?} Ω̄ = {speed:4}: mode {} ours {:.5} Bir {:.3} rel {e:.2e}",
                    k + 1,
                    got[k],
                    want[k]
                );
                assert!(e < 1e-3, "mode {}: {} vs {}", k + 1, got[k], want[k]);
            }
        }
    }
}

#[test]
fn flap_frequencies_with_hub_radius_match_the_reference() {
    // hub radius ratio r₀/L = 1
    for speed in [3.0, 12.0] {
        let reference = RotatingBeam {
            hub_radius: 1.0,
            ..RotatingBeam::uniform(speed)
        }
        .frequencies(3);
        let got = clamped_frequencies(
            &rotor(100, speed, 1.0),
            &Include::ALL_PAPER,
            Formulation::Consistent,
            3,
        );
        for k in 0..3 {
            let e = rel(got[k], reference[k]);
            println!(
                "r₀ = L, Ω̄ = {speed}: mode {} ours {:.5} reference {:.5} rel {e:.2e}",
                k + 1,
                got[k],
                reference[k]
            );
            assert!(e < 1e-3, "mode {}: {} vs {}", k + 1, got[k], reference[k]);
        }
    }
}

/// The discretization error falls like h² (lumped mass, cubic elements).
#[test]
fn lumped_mass_error_converges_quadratically() {
    let reference = TABLE[2].1[0];
    let e: Vec<f64> = [10, 20, 40]
        .iter()
        .map(|&n| {
            let m = rotor(n, 12.0, 0.0);
            rel(
                clamped_frequencies(&m, &Include::ALL_PAPER, Formulation::Consistent, 1)[0],
                reference,
            )
        })
        .collect();
    println!("first flap mode at Ω̄ = 12, 10/20/40 elements: {e:?}");
    for w in e.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(order > 1.7 && order < 2.3, "observed order {order}: {e:?}");
    }
}
