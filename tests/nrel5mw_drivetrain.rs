//! The NREL 5-MW rotor with its drivetrain (imported ElastoDyn deck): the free
//! generator keeps the free rotation mode an exact zero; with the brake on it
//! becomes the drivetrain torsion mode, against its rigid-rotor closed form and
//! beside the published full-system value.
//!
//! Sketch: the vendored deck (`studies/turbines/nrel-5mw`, GJ and EA by pyBModes'
//! factors), 3 blades of 30 elements from HubRad = 1.5 m with PreCone −2.5°, hub
//! (56 780 kg, 115 926 kg·m²), drivetrain DTTorSpr = 8.676e8 N·m/rad, DTTorDmp =
//! 6.215e6 N·m·s/rad, GBRatio 97, GenIner 534.116 kg·m²; consistent formulation,
//! Krylov–Schur (the imported EA ~ 1e16 N makes the dense path useless here, issue 15).
//!
//! Closed forms (tests/drivetrain_torsion.rs): braked, `J_r λ² + c λ + k = 0`; free,
//! `λ = 0` twice and `J_r J_g λ² + c (J_r + J_g) λ + k (J_r + J_g) = 0`, J_g = r² J_gen,
//! for a rigid rotor — reached here by stiffening the blades (EI × 10⁴), with J_r the
//! model's own rotor inertia about X. The flexible blades' collective edgewise
//! bending lowers the braked mode from 0.75 Hz (rigid) to 0.619 Hz. Published:
//! Jonkman et al., NREL/TP-500-38060 (2009), Table 9-1, full-system "1st drivetrain
//! torsion" 0.6205 Hz (FAST) and 0.6094 Hz (ADAMS); that model adds the tower and
//! nacelle, which ours leaves out, and we do not know from the report whether its
//! generator was held.

use faer::c64;
use rotorfrm::analysis::{analyze, Analysis, AnalysisOptions};
use rotorfrm::eigen::sparse::Solver;
use rotorfrm::import::{read_elastodyn, ElastoDynOptions, TorsionAxial};
use rotorfrm::linearize::{Formulation, Include};
use rotorfrm::model::blade_mesh::SpanwiseBlade;
use rotorfrm::model::blade_structure::BladeStructure;
use rotorfrm::model::drivetrain::Drivetrain;
use rotorfrm::model::rotor::{build_rotor, RootFreedom, RotorParams};
use rotorfrm::model::Model;
use std::f64::consts::PI;

struct Turbine {
    blade: BladeStructure,
    params: RotorParams,
    drivetrain: Drivetrain,
}

fn turbine() -> Turbine {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/turbines/nrel-5mw");
    let (blade, deck) = read_elastodyn(
        &dir.join("NRELOffshrBsline5MW_Onshore_ElastoDyn.dat"),
        &ElastoDynOptions {
            torsion_axial: TorsionAxial::PYBMODES,
        },
    )
    .unwrap();
    let dt = deck.drivetrain.clone().unwrap();
    let hub = deck.hub.clone().unwrap();
    Turbine {
        params: RotorParams {
            blades: 3,
            hub_mass: hub.mass,
            hub_inertia: [hub.axial_inertia, 0.0, 0.0],
            bearing_mass: 0.0,
            bearing_radius: deck.hub_radius,
            root: RootFreedom::XAxis,
            precone: deck.precone,
            pitch: deck.pitch,
            ..RotorParams::default()
        },
        drivetrain: Drivetrain {
            shaft_stiffness: Some(dt.shaft_stiffness),
            shaft_damping: dt.shaft_damping,
            gearbox_ratio: dt.gearbox_ratio,
            generator_inertia: dt.generator_inertia,
            brake: false,
        },
        blade,
    }
}

fn model(t: &Turbine, brake: bool, rpm: f64, stiffen: f64) -> Model {
    let mut blade = t.blade.clone();
    for s in &mut blade.stations {
        s.ei_flap *= stiffen;
        s.ei_edge *= stiffen;
    }
    build_rotor(&RotorParams {
        speed: rpm * PI / 30.0,
        blade: Some(SpanwiseBlade::new(blade, 30).into()),
        drivetrain: Some(Drivetrain {
            brake,
            ..t.drivetrain
        }),
        ..t.params.clone()
    })
    .unwrap()
}

fn analysis(m: &Model) -> Analysis {
    let mut o = AnalysisOptions {
        solver: Solver::KrylovSchur,
        ..AnalysisOptions::default()
    };
    o.krylov.extra = 8;
    o.linearize.formulation = Formulation::Consistent;
    analyze(m, &Include::ALL_PAPER, &o).unwrap()
}

/// The rotor's inertia about X [kg·m²]: every body but the generator, at the
/// operating point.
fn rotor_inertia(m: &Model, a: &Analysis) -> f64 {
    let g = m.torque_body.unwrap();
    let mut j = 0.0;
    for (k, b) in m.bodies.iter().enumerate().filter(|(k, _)| *k != g) {
        let x = a.op.state.x[k] + a.op.state.r[k] * b.mass.offset;
        let jk = a.op.state.r[k] * b.mass.inertia * a.op.state.r[k].transpose();
        j += b.mass.mass * (x.y * x.y + x.z * x.z) + jk[(0, 0)];
    }
    j
}

fn quadratic_root(a: f64, b: f64, c: f64) -> c64 {
    let d = c64::new(b * b - 4.0 * a * c, 0.0).sqrt();
    let l = (c64::new(-b, 0.0) + d) / (2.0 * a);
    if l.im < 0.0 {
        l.conj()
    } else {
        l
    }
}

fn nearest(set: &[c64], z: c64) -> f64 {
    set.iter()
        .map(|x| (x - z).norm())
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn free_generator_keeps_the_free_rotation_mode_an_exact_zero() {
    let t = turbine();
    for rpm in [0.0, 12.1] {
        let a = analysis(&model(&t, false, rpm, 1.0));
        println!(
            "free generator, {rpm} rpm: free rotation {:?}",
            a.free_rotation
        );
        assert!(a.symmetry[0].deflated);
        assert_eq!(a.free_rotation[0].norm(), 0.0);
        assert!(a.free_rotation[1].norm() < 1e-9, "{:?}", a.free_rotation);
    }
}

#[test]
fn brake_gives_the_drivetrain_torsion_mode() {
    let t = turbine();
    let (k, c) = (
        t.drivetrain.shaft_stiffness.unwrap(),
        t.drivetrain.shaft_damping,
    );
    // rigid blades: the closed forms, braked and free
    let m = model(&t, true, 0.0, 1e4);
    let a = analysis(&m);
    let jr = rotor_inertia(&m, &a);
    let want = quadratic_root(jr, c, k);
    let e = nearest(&a.free_rotation, want) / want.norm();
    println!(
        "stiffened blades, braked: J_rotor = {jr:.6e} kg·m², free rotation {:?}, closed form {want} ({:.4} Hz), rel {e:.2e}",
        a.free_rotation,
        want.im / (2.0 * PI)
    );
    // the residual coupling with the stiffened edgewise bending (≈ 75 Hz): ~1e-4
    assert!(e < 1e-3, "{:?} vs {want}", a.free_rotation);
    let mf = model(&t, false, 0.0, 1e4);
    let af = analysis(&mf);
    let jg = t.drivetrain.gearbox_ratio.powi(2) * t.drivetrain.generator_inertia;
    let want = quadratic_root(jr * jg, c * (jr + jg), k * (jr + jg));
    let e = nearest(&af.spectrum.eigenvalues, want) / want.norm();
    println!(
        "stiffened blades, free generator: torsion closed form {want} ({:.4} Hz), nearest computed rel {e:.2e}",
        want.im / (2.0 * PI)
    );
    assert!(e < 1e-3);
    // the real blades: the braked mode, beside the published full-system value
    for rpm in [0.0, 12.1] {
        let a = analysis(&model(&t, true, rpm, 1.0));
        let f = a
            .free_rotation
            .iter()
            .map(|z| z.im.abs())
            .fold(0.0, f64::max)
            / (2.0 * PI);
        let zeta = -a.free_rotation[0].re / a.free_rotation[0].norm();
        println!(
            "NREL 5-MW, braked, {rpm} rpm: drivetrain mode {f:.4} Hz, damping ratio {zeta:.4} (published full system: 0.6205 Hz FAST, 0.6094 Hz ADAMS)"
        );
        // the edgewise flexibility of the blades lowers it well below the rigid 0.75 Hz
        assert!(f > 0.55 && f < 0.70, "{f}");
    }
}
