//! The consistent linearization (issue "paper's open question", first part).
//!
//! Sketch: the paper's flexible rotor, free about X, all terms, with the exact tangent
//! of the corotational internal forces (K_g on the current length plus the rotation of
//! shear forces and bending moments) and the follower-load stiffness K_f.
//! Goal: (1) rigid rotation about X is a symmetry: the sum of all terms along it,
//! φᵀKφ, vanishes to round-off relative to the individual terms (≈ 2e6 N·m/rad), and
//! the free-rotation pair is at the noise level, while the paper's split gives
//! ±0.0072i; (2) a hub torque that balances the follower loads' driving torque
//! (3 × 1.405e6 N·m) makes the freed rotor a relative equilibrium. The speed-dependent
//! torque Q(Ω) and the |λ| ≤ 1e-6 criteria are in `consistent_zero_free_rotation.rs`.
//! Source: verified-facts, "What the free rotation mode physically is".

use rotorfrm::analysis::{analyze, balance_hub_torque, hub_stiffness, AnalysisOptions};
use rotorfrm::linearize::{Formulation, Include};
use rotorfrm::model::rotor::RootFreedom;
use rotorfrm::model::samples::{paper_flexible_rotor, PaperLoads};
use std::f64::consts::PI;

fn consistent() -> AnalysisOptions {
    let mut o = AnalysisOptions::default();
    o.linearize.formulation = Formulation::Consistent;
    o
}

#[test]
fn rigid_rotation_is_a_symmetry_of_the_consistent_stiffness() {
    for loads in [PaperLoads::None, PaperLoads::ConstantDirection] {
        let m = paper_flexible_rotor(RootFreedom::XAxis, PI, loads.blade_loads(1.0)).unwrap();
        let a = analyze(&m, &Include::ALL_PAPER, &consistent()).unwrap();
        let h = hub_stiffness(&m, &a);
        let total = h.km + h.kg + h.shear_moment + h.ki + h.kc + h.kf;
        let scale = h.ki.abs().max(h.kg.abs());
        assert!(
            total.abs() < 1e-8 * scale,
            "{loads:?}: φᵀKφ = {total} vs terms {scale}"
        );
        for z in &a.free_rotation {
            assert!(z.norm() < 1e-3, "{loads:?}: {z}");
        }
        // the paper's split leaves ±0.0072i (no loads)
        if loads == PaperLoads::None {
            let p = analyze(&m, &Include::ALL_PAPER, &AnalysisOptions::default()).unwrap();
            assert!(
                p.free_rotation
                    .iter()
                    .all(|z| (z.im.abs() - 0.0072).abs() < 1e-4),
                "{:?}",
                p.free_rotation
            );
        }
    }
}

#[test]
fn balancing_hub_torque_makes_the_follower_case_an_equilibrium() {
    let m = paper_flexible_rotor(
        RootFreedom::XAxis,
        PI,
        PaperLoads::Follower.blade_loads(1.0),
    )
    .unwrap();
    let (_, op, q) = balance_hub_torque(&m, &AnalysisOptions::default()).unwrap();
    assert!(
        (q.abs() - 3.0 * 1.405e6).abs() < 0.01 * 3.0 * 1.405e6,
        "driving torque {q}"
    );
    let left: f64 = op
        .released
        .iter()
        .filter(|r| r.component == "rx")
        .map(|r| r.value.abs())
        .sum();
    assert!(
        left < 1e-6 * q.abs(),
        "unbalanced torque after balancing {left}"
    );
}

// The Q(Ω) pole against its closed forms: `tests/consistent_zero_free_rotation.rs`.
