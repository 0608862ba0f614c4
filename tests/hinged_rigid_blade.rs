//! Articulated rotor: a rigid blade on a flap (or lag) hinge with offset, against
//! the closed forms.
//!
//! Sketch: uniform blade of mass per length m from the hinge at radius e·R to the tip
//! at R (length L = (1 − e)R), spinning at Ω with the hub locked, hinged to its
//! bearing. Centrifugal restoring moment of a flap angle β about the hinge:
//! `Ω²β ∫₀ᴸ m (eR + s) s ds = Ω²β m (eR L²/2 + L³/3)`, hinge inertia `I = m L³/3`, so
//!
//! ```text
//! flap:  ω² = Ω² (1 + 3e / (2(1 − e))) + k_β / I
//! lag:   ω² = Ω² · 3e / (2(1 − e))      + k_ζ / I      (in plane: no "1 +")
//! ```
//! (derived here; the flap form is the textbook hinge-offset result, e.g. Johnson,
//! *Helicopter Theory*, 1980, §9-2; Bramwell, *Helicopter Dynamics*). A damper d
//! gives `I λ² + d λ + K = 0`. The finite-element blade is made nearly rigid (EI =
//! 10⁴ m R⁴: its first elastic mode ≈ 600 Ω; measured at e = 0, 20 elements, the
//! hinge mode is off by 7e-8 with EI = 10⁴, and by −1.3e-6 / −7.3e-6 with 10⁵ / 10⁶ —
//! stiffer blades lose accuracy, the hinge mode's small centrifugal stiffness being
//! summed with elastic terms whose rounding ε‖K‖ grows with EI; EA = 10⁷ keeps the
//! Coriolis coupling of lag with blade extension, ~4Ω²/ω_axial², near 1e-6) and
//! has lumped masses, so the exact reference for the
//! model is the same closed form with the sums of its nodal masses in place of the
//! integrals (`I = Σ m_k s_k²`, `S = Σ m_k s_k`); the continuum form is reached with
//! refinement (O(h²)). e = 0 gives ω = Ω exactly for flap.

mod rotating_beam;

use faer::c64;
use rotating_beam::{clamped_frequencies, collective_eigenvalues};
use rotorfrm::linearize::{Formulation, Include};
use rotorfrm::model::beam_euler::BeamSection;
use rotorfrm::model::hinge::{Hinge, HingeKind, HingeSpring};
use rotorfrm::model::rotor::{build_rotor, BladeParams, RootFreedom, RotorParams};
use rotorfrm::model::Model;
use rotorfrm::operating_point::{solve, NewtonParams};

const OMEGA: f64 = 3.0;
const RADIUS: f64 = 1.0;

fn rotor(elements: usize, e: f64, hinge: Hinge) -> Model {
    coned(elements, e, hinge, 0.0, 0.0)
}

/// [`rotor`] with precone and pitch [rad].
fn coned(elements: usize, e: f64, hinge: Hinge, precone: f64, pitch: f64) -> Model {
    build_rotor(&RotorParams {
        precone,
        pitch,
        blades: 3,
        hub_mass: 1.0,
        bearing_mass: 1.0,
        bearing_radius: e * RADIUS,
        root: RootFreedom::Locked,
        speed: OMEGA,
        hinge: Some(hinge),
        blade: Some(
            BladeParams {
                length: (1.0 - e) * RADIUS,
                elements,
                section: BeamSection {
                    ea: 1e7,
                    gj: 1e4,
                    ei_y: 1e4,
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

/// `(I, S)` of blade 1's nodal masses about its hinge, Σ m s² and Σ m s, and the
/// hinge's distance from the rotor axis, at the operating point (the blade stretched by the centrifugal
/// force: ~1e-6 of the lag frequency with EA = 10⁷).
fn hinge_sums(m: &Model) -> (f64, f64, f64) {
    let op = solve(m, &NewtonParams::default()).unwrap();
    let nodes: Vec<usize> = (0..m.bodies.len())
        .filter(|&k| m.bodies[k].blade == Some(0) && m.bodies[k].name.contains("node"))
        .collect();
    let x0 = op.state.x[nodes[0]];
    let (mut i, mut s) = (0.0, 0.0);
    for &k in &nodes {
        let d = (op.state.x[k] - x0).norm();
        i += m.bodies[k].mass.mass * d * d;
        s += m.bodies[k].mass.mass * d;
    }
    // the hinge's distance from the rotor axis (in the plane: precone lifts it)
    (i, s, x0.y.hypot(x0.z))
}

fn lowest(m: &Model) -> f64 {
    clamped_frequencies(m, &Include::ALL_PAPER, Formulation::Consistent, 1)[0]
}

#[test]
fn flap_and_lag_frequencies_match_the_discrete_closed_form() {
    for e in [0.0, 0.05, 0.2] {
        for kind in [HingeKind::Flap, HingeKind::Lag] {
            if kind == HingeKind::Lag && e == 0.0 {
                continue; // a lag hinge on the axis has no restoring moment: ω = 0
            }
            let m = rotor(20, e, Hinge::new(kind));
            let (i, s, r0) = hinge_sums(&m);
            let w2 = match kind {
                HingeKind::Flap => OMEGA * OMEGA * (1.0 + r0 * s / i),
                _ => OMEGA * OMEGA * r0 * s / i,
            };
            let got = lowest(&m);
            let rel = (got - w2.sqrt()).abs() / w2.sqrt();
            println!(
                "{kind:?} e = {e}: ours {got:.10} discrete closed form {:.10} rel {rel:.2e}",
                w2.sqrt()
            );
            // the flexibility of the blade under the inertial and centrifugal loads
            // of the mode (measured: flap ≤ 1.8e-7; lag 1.6e-6, in plane
            // ~(ω² + Ω²)/ω_e² ≈ 3e-6 with ω_e ≈ 1900 rad/s)
            let tol = if kind == HingeKind::Flap { 1e-6 } else { 5e-6 };
            assert!(rel < tol, "{kind:?} e = {e}: {got} vs {}", w2.sqrt());
        }
    }
}

#[test]
fn flap_frequency_converges_to_the_continuum_closed_form() {
    let e: f64 = 0.1;
    let want = OMEGA * (1.0 + 1.5 * e / (1.0 - e)).sqrt();
    let errs: Vec<f64> = [10, 20, 40]
        .iter()
        .map(|&n| (lowest(&rotor(n, e, Hinge::new(HingeKind::Flap))) - want).abs() / want)
        .collect();
    println!("flap hinge e = 0.1: relative error vs continuum, 10/20/40 elements: {errs:?}");
    assert!(errs[2] < 1e-4, "{errs:?}");
    for w in errs.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(order > 1.8 && order < 2.2, "order {order}: {errs:?}");
    }
}

#[test]
fn hinge_spring_and_damper_give_the_damped_closed_form() {
    let e = 0.1;
    // A hinge moment bends the (nearly rigid) blade: measured with k = 4, EI = 10⁴
    // the hinge mode is 2.8e-5 low (4.7e-6 with EI = 10⁵), so the spring and damper
    // moments are kept small against EI/L.
    let (k, d) = (0.5, 0.05);
    let spring = HingeSpring {
        stiffness: k,
        damping: d,
    };
    for kind in [HingeKind::Flap, HingeKind::Lag, HingeKind::FlapLag] {
        let hinge = Hinge {
            kind,
            flap: spring,
            lag: spring,
        };
        let m = rotor(20, e, hinge);
        let (i, s, r0) = hinge_sums(&m);
        let mut want = vec![];
        if kind != HingeKind::Lag {
            want.push(i * OMEGA * OMEGA * (1.0 + r0 * s / i) + k);
        }
        if kind != HingeKind::Flap {
            want.push(i * OMEGA * OMEGA * r0 * s / i + k);
        }
        let got = collective_eigenvalues(
            &m,
            &Include::ALL_PAPER,
            Formulation::Consistent,
            2 * want.len(),
        );
        for stiff in want {
            // I λ² + d λ + K = 0
            let disc = c64::new(d * d - 4.0 * i * stiff, 0.0).sqrt();
            let lam = (c64::new(-d, 0.0) + disc) / (2.0 * i);
            let lam = if lam.im < 0.0 { lam.conj() } else { lam };
            let near = got
                .iter()
                .map(|z| (z - lam).norm())
                .fold(f64::INFINITY, f64::min);
            println!("{kind:?}: closed form {lam} nearest computed at {near:.2e}");
            assert!(near < 1e-5 * lam.norm(), "{kind:?}: {lam} not in {got:?}");
        }
    }
}

/// With precone the free flap hinge lets the blade swing back into the rotor plane
/// (the centrifugal moment of the coned blade). At the reference state the hinge
/// mode has no centrifugal stiffness in the tangent (the blade's axial force is not
/// there yet), so Newton needs a fallback (increments of Ω², or the state with the
/// joints fixed); at the operating point the blade lies in the plane and the closed
/// form holds as before.
#[test]
fn coned_pitched_flap_hinge_swings_back_into_the_plane() {
    let m = coned(20, 0.1, Hinge::new(HingeKind::Flap), 3f64.to_radians(), 0.2);
    let op = solve(&m, &NewtonParams::default()).unwrap();
    println!("Newton {:?}", op.newton);
    assert!(op.newton.load_steps > 1 || op.newton.from_fixed_joints);
    // the blade parallel to the plane again: its tip at the height of the hinge
    // (which the precone puts at r₀ sin β out of the plane)
    let tip = m.bodies.iter().rposition(|b| b.blade == Some(0)).unwrap();
    let root = m
        .bodies
        .iter()
        .position(|b| b.blade == Some(0) && b.name.contains("node 0"))
        .unwrap();
    let x = op.state.x[tip].x - op.state.x[root].x;
    assert!(
        x.abs() < 1e-6 * RADIUS,
        "tip out of the hinge's plane by {x}"
    );
    let (i, s, r0) = hinge_sums(&m);
    let want = OMEGA * (1.0 + r0 * s / i).sqrt();
    let got = lowest(&m);
    let rel = (got - want).abs() / want;
    println!("coned, pitched: ours {got:.10} closed form {want:.10} rel {rel:.2e}");
    assert!(rel < 1e-6, "{got} vs {want}");
}

/// The articulated example (flexible blades on flap–lag hinges, precone, pitch): Ω²
/// increments alone do not converge (the hinge mode's first step overshoots at any
/// increment); Newton reaches the point from the state with every joint fixed.
#[test]
fn articulated_example_is_reached_from_the_fixed_joints() {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("studies/examples/articulated_rotor.toml");
    let spec =
        rotorfrm::run::study::parse(&std::fs::read_to_string(p).unwrap(), "articulated").unwrap();
    let m = rotorfrm::study::build::build_model(&spec.case_model(0).unwrap()).unwrap();
    let op = solve(&m, &NewtonParams::default()).unwrap();
    println!("Newton {:?}", op.newton);
    assert!(op.newton.from_fixed_joints);
    assert!(op.newton.relative_residual < 1e-10);
    // the coned blade (2° precone) swung back: its tip near the hinge's height
    // (r₀ sin 2° = 12 mm out of the plane), 0.26 m below where the precone put it
    let tip = m.bodies.iter().rposition(|b| b.blade == Some(0)).unwrap();
    let root = m
        .bodies
        .iter()
        .position(|b| b.blade == Some(0) && b.name.contains("node 0"))
        .unwrap();
    let (x, x0) = (
        op.state.x[tip].x - op.state.x[root].x,
        m.bodies[tip].position.x - m.bodies[root].position.x,
    );
    println!("tip above the hinge: {x:.4} m (precone: {x0:.4} m)");
    assert!(x.abs() < 0.02 * x0, "{x} vs {x0}");
}
