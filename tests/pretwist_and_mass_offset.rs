//! Spanwise blades: structural pretwist and a mass-centre offset, against independent
//! solutions of the continuous cantilever problems.
//!
//! Sketch: non-rotating uniform cantilevers (L = 1, m = 1), the hub locked, blades
//! from two [`Station`]s meshed by the crate's mesher (element-averaged twist,
//! offset lumped masses).
//!
//! * Pretwist: principal stiffnesses EI_flap = 1 and EI_edge = 10, the principal
//!   axes turning linearly by Δθ from root to tip, no rotary inertia: coupled
//!   bending–bending `(D(x) u'')'' = ω² m u`, u = (v, w) in the blade frame,
//!   `D = Q diag(EI_edge, EI_flap) Qᵀ`, Q the rotation by θ(x) (the classical
//!   pretwisted-beam equations, e.g. Rao, *Turbomachine blade vibration*, 1991).
//! * Mass offset: the mass centre at c along the chord (y) from the pitch axis,
//!   polar inertia I_cg about the mass centre: coupled flap–torsion
//!   `EI w'''' = ω² m (w + cθ)`, `GJ θ'' + ω² (I_α θ + m c w) = 0`, I_α = I_cg + m c²
//!   (Bishop & Price, *Coupled bending–torsion vibration of Timoshenko beams*, 1977,
//!   without shear and rotary inertia of bending).
//!
//! Both are solved by shooting (tests/coupled_beam), which reproduces the uncoupled
//! closed forms (3.516√EI, torsion (π/2)√(GJ/I_α)) in the limits. The element: twist
//! as a staircase of turned elements, the offset through the lumped masses' c
//! (Eq. 9); both converge at O(h²) — 100 elements are within 1e-3 of the references.

mod coupled_beam;
mod rotating_beam;

use coupled_beam::Shooter;
use rotating_beam::clamped_frequencies;
use rotorfrm::linearize::{Formulation, Include};
use rotorfrm::model::blade_mesh::SpanwiseBlade;
use rotorfrm::model::blade_structure::{BladeStructure, Station};
use rotorfrm::model::rotor::{build_rotor, RootFreedom, RotorParams};
use rotorfrm::model::Model;

fn station(span: f64, twist: f64) -> Station {
    Station {
        span,
        mass_per_length: 1.0,
        flap_inertia: 0.0,
        edge_inertia: 0.0,
        ei_flap: 1.0,
        ei_edge: 10.0,
        gj: 1e3,
        ea: 1e7,
        twist,
        mass_offset: [0.0; 2],
        shear_centre_offset: [0.0; 2],
        tension_centre_offset: [0.0; 2],
    }
}

fn rotor(stations: Vec<Station>, elements: usize) -> Model {
    build_rotor(&RotorParams {
        blades: 3,
        hub_mass: 1.0,
        bearing_mass: 1.0,
        bearing_radius: 0.0,
        root: RootFreedom::Locked,
        blade: Some(
            SpanwiseBlade::new(
                BladeStructure {
                    length: 1.0,
                    stations,
                    tip_mass: None,
                },
                elements,
            )
            .into(),
        ),
        ..RotorParams::default()
    })
    .unwrap()
}

/// The pretwisted cantilever's frequencies: states [u, u', M = D u'', V = M'] (u ∈ R²).
fn pretwist_reference(total_twist: f64, count: usize) -> Vec<f64> {
    let (ee, ef) = (10.0, 1.0);
    let d = |x: f64| {
        let (s, c) = (total_twist * x).sin_cos();
        // D = Q diag(ee, ef) Qᵀ, Q = [[c, −s], [s, c]]
        [
            [c * c * ee + s * s * ef, c * s * (ee - ef)],
            [c * s * (ee - ef), s * s * ee + c * c * ef],
        ]
    };
    let rhs = |x: f64, w: f64, y: &[f64]| -> Vec<f64> {
        let dm = d(x);
        let det = dm[0][0] * dm[1][1] - dm[0][1] * dm[1][0];
        let inv = [
            [dm[1][1] / det, -dm[0][1] / det],
            [-dm[1][0] / det, dm[0][0] / det],
        ];
        let (m0, m1) = (y[4], y[5]);
        vec![
            y[2],
            y[3],
            inv[0][0] * m0 + inv[0][1] * m1,
            inv[1][0] * m0 + inv[1][1] * m1,
            y[6],
            y[7],
            w * w * y[0],
            w * w * y[1],
        ]
    };
    let root = |j: usize| {
        let mut y = vec![0.0; 8];
        y[4 + j] = 1.0;
        y
    };
    let tip = |y: &[f64], _w: f64| vec![y[4], y[5], y[6], y[7]];
    Shooter {
        states: 8,
        root: &root,
        unknowns: 4,
        rhs: &rhs,
        tip: &tip,
        length: 1.0,
    }
    .frequencies(count, 0.05)
}

/// The offset-mass cantilever's frequencies: states [w, w', M, V, θ, T = GJθ'].
fn offset_reference(c: f64, i_cg: f64, gj: f64, count: usize) -> Vec<f64> {
    let i_a = i_cg + c * c;
    let rhs = |_x: f64, w: f64, y: &[f64]| -> Vec<f64> {
        let w2 = w * w;
        vec![
            y[1],
            y[2],
            y[3],
            w2 * (y[0] + c * y[4]),
            y[5] / gj,
            -w2 * (i_a * y[4] + c * y[0]),
        ]
    };
    let root = |j: usize| {
        let mut y = vec![0.0; 6];
        y[[2, 3, 5][j]] = 1.0;
        y
    };
    let tip = |y: &[f64], _w: f64| vec![y[2], y[3], y[5]];
    Shooter {
        states: 6,
        root: &root,
        unknowns: 3,
        rhs: &rhs,
        tip: &tip,
        length: 1.0,
    }
    .frequencies(count, 0.05)
}

#[test]
fn references_reproduce_the_uncoupled_closed_forms() {
    let b1 = 1.875_104_068_711_961_f64.powi(2);
    let w = pretwist_reference(0.0, 2);
    assert!(
        (w[0] - b1).abs() < 1e-8 * b1 && (w[1] - b1 * 10f64.sqrt()).abs() < 1e-8 * b1,
        "{w:?}"
    );
    let w = offset_reference(0.0, 0.0125, 0.05, 2);
    let tors = 0.5 * std::f64::consts::PI * (0.05f64 / 0.0125).sqrt();
    let mut want = [b1, tors];
    want.sort_by(f64::total_cmp);
    for k in 0..2 {
        assert!((w[k] - want[k]).abs() < 1e-8 * want[k], "{w:?} vs {want:?}");
    }
}

#[test]
fn constant_twist_only_turns_the_modes() {
    // a blade turned by a constant 0.7 rad has the spectrum of the untwisted one
    let plain = clamped_frequencies(
        &rotor(vec![station(0.0, 0.0), station(1.0, 0.0)], 20),
        &Include::ALL_PAPER,
        Formulation::Consistent,
        3,
    );
    let turned = clamped_frequencies(
        &rotor(vec![station(0.0, 0.7), station(1.0, 0.7)], 20),
        &Include::ALL_PAPER,
        Formulation::Consistent,
        3,
    );
    for k in 0..3 {
        assert!(
            (plain[k] - turned[k]).abs() < 1e-9 * plain[k],
            "{plain:?} vs {turned:?}"
        );
    }
}

#[test]
fn pretwisted_cantilever_matches_the_coupled_reference() {
    for twist in [std::f64::consts::FRAC_PI_4, std::f64::consts::FRAC_PI_2] {
        let want = pretwist_reference(twist, 4);
        let got = clamped_frequencies(
            &rotor(vec![station(0.0, 0.0), station(1.0, twist)], 100),
            &Include::ALL_PAPER,
            Formulation::Consistent,
            4,
        );
        for k in 0..4 {
            let e = (got[k] - want[k]).abs() / want[k];
            println!(
                "pretwist {:.0}°: mode {} ours {:.6} reference {:.6} rel {e:.2e}",
                twist.to_degrees(),
                k + 1,
                got[k],
                want[k]
            );
            assert!(e < 1e-3, "{got:?} vs {want:?}");
        }
    }
}

#[test]
fn mass_offset_couples_flap_and_torsion_as_the_reference() {
    let (c, i_cg, gj) = (0.05, 0.01, 0.05);
    let want = offset_reference(c, i_cg, gj, 3);
    // edgewise bending out of the way (the reference has none)
    let st = |span: f64| Station {
        edge_inertia: i_cg,
        ei_edge: 1e4,
        gj,
        mass_offset: [c, 0.0],
        ..station(span, 0.0)
    };
    let got = clamped_frequencies(
        &rotor(vec![st(0.0), st(1.0)], 100),
        &Include::ALL_PAPER,
        Formulation::Consistent,
        3,
    );
    for k in 0..3 {
        let e = (got[k] - want[k]).abs() / want[k];
        println!(
            "mass offset c = {c}: mode {} ours {:.6} reference {:.6} rel {e:.2e}",
            k + 1,
            got[k],
            want[k]
        );
        assert!(e < 1e-3, "{got:?} vs {want:?}");
    }
    // without the offset the two uncoupled modes are further apart
    let w0 = offset_reference(0.0, i_cg + c * c, gj, 2);
    assert!(
        want[0] < w0[0] && want[1] > w0[1],
        "{want:?} vs uncoupled {w0:?}"
    );
}
