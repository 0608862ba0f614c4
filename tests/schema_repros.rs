//! The study files users wrote and could not run (`/work/shared/repros/schema/`,
//! copied to `tests/schema_repros/`): each now either works and is checked against a
//! closed form or an independent reference, or fails with an error that names the
//! field and says what to write instead.
//!
//! References: a lumped-mass Euler–Bernoulli cantilever solved independently here
//! (planar, rotations condensed) for the plain-EB blade; the shooting solution of the
//! rotating flap equation (tests/rotating_beam) for the locked hub and the tip mass;
//! the rigid-blade hinge closed form ω² = Ω²(1 + eS/I) (tests/hinged_rigid_blade);
//! Euler's equations (λ² = −ω²(J_x − J_y)(J_x − J_z)/(J_y J_z)) for a free body pinned
//! at its centre.

mod rotating_beam;

use faer::c64;
use rotating_beam::RotatingBeam;
use rotorfrm::analysis::{analyze, AnalysisOptions};
use rotorfrm::eigen::sparse::Solver;
use rotorfrm::linearize::{Formulation, Include};
use rotorfrm::model::Model;
use rotorfrm::operating_point::{solve, NewtonParams};
use rotorfrm::run::study::{parse, run};
use rotorfrm::run::PointOutputs;
use rotorfrm::study::build::build_model;

fn file(name: &str) -> String {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/schema_repros")
        .join(name);
    std::fs::read_to_string(p).unwrap()
}

/// The error of running `text` (which must fail).
fn run_err(text: &str) -> String {
    let spec = match parse(text, "repro.toml") {
        Ok(s) => s,
        Err(e) => return e.to_string(),
    };
    match run(
        spec,
        "repro.toml",
        &AnalysisOptions::default(),
        PointOutputs::default(),
    ) {
        Ok(_) => panic!("ran a bad study:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// The model of case 0 of `text`.
fn model_of(text: &str) -> Model {
    let spec = parse(text, "repro.toml").unwrap();
    build_model(&spec.case_model(0).unwrap()).unwrap()
}

fn analysis(m: &Model, formulation: Formulation, solver: Solver) -> rotorfrm::analysis::Analysis {
    let mut o = AnalysisOptions {
        solver,
        ..AnalysisOptions::default()
    };
    o.linearize.formulation = formulation;
    analyze(m, &Include::ALL_PAPER, &o).unwrap()
}

/// Positive frequencies [rad/s] of a spectrum, ascending.
fn frequencies(ev: &[c64]) -> Vec<f64> {
    let mut w: Vec<f64> = ev.iter().filter(|z| z.im > 1e-6).map(|z| z.im).collect();
    w.sort_by(f64::total_cmp);
    w
}

/// Lowest flap frequency [rad/s] of a clamped lumped-mass Euler–Bernoulli beam with
/// `n` elements (planar: w, θ per node; θ massless and condensed), solved here
/// independently of the crate.
fn lumped_cantilever(ei: f64, rho_a: f64, length: f64, n: usize) -> f64 {
    let h = length / n as f64;
    let dof = 2 * n; // nodes 1..=n, (w, θ)
    let mut k = faer::Mat::<f64>::zeros(dof, dof);
    let ke = |i: usize, j: usize| -> f64 {
        let m = [
            [12.0, 6.0 * h, -12.0, 6.0 * h],
            [6.0 * h, 4.0 * h * h, -6.0 * h, 2.0 * h * h],
            [-12.0, -6.0 * h, 12.0, -6.0 * h],
            [6.0 * h, 2.0 * h * h, -6.0 * h, 4.0 * h * h],
        ];
        m[i][j] * ei / h.powi(3)
    };
    for e in 0..n {
        // element e joins node e (0 = root, clamped) and e + 1
        for a in 0..4 {
            for b in 0..4 {
                let (na, nb) = (e + a / 2, e + b / 2);
                if na == 0 || nb == 0 {
                    continue;
                }
                k[(2 * (na - 1) + a % 2, 2 * (nb - 1) + b % 2)] += ke(a, b);
            }
        }
    }
    let w: Vec<usize> = (0..n).map(|i| 2 * i).collect();
    let t: Vec<usize> = (0..n).map(|i| 2 * i + 1).collect();
    let pick =
        |r: &[usize], c: &[usize]| faer::Mat::from_fn(r.len(), c.len(), |i, j| k[(r[i], c[j])]);
    use faer::linalg::solvers::Solve;
    let ktt = pick(&t, &t);
    let kc = pick(&w, &w) - pick(&w, &t) * ktt.partial_piv_lu().solve(&pick(&t, &w));
    // M⁻¹K with lumped masses ρA h (tip: ρA h/2)
    let s = faer::Mat::<f64>::from_fn(n, n, |i, j| {
        let m = rho_a * h * if i + 1 == n { 0.5 } else { 1.0 };
        kc[(i, j)] / m
    });
    let ev = s.eigenvalues().unwrap();
    ev.iter().map(|z| z.re).fold(f64::INFINITY, f64::min).sqrt()
}

/// Plain Euler–Bernoulli (ρI = 0) now runs: the massless rotations are condensed
/// exactly, and the flap frequency is the lumped-mass cantilever's to round-off, on
/// the dense and the Krylov–Schur paths.
#[test]
fn zero_rotary_inertia_runs_and_matches_the_lumped_cantilever() {
    let text = file("task3c_zero_rotary.toml");
    let m = model_of(&text);
    let want = lumped_cantilever(8.4e7, 936.0, 6.0, 10);
    for solver in [Solver::Dense, Solver::KrylovSchur] {
        let a = analysis(&m, Formulation::Paper, solver);
        let w = frequencies(&a.spectrum.eigenvalues)[0];
        let e = (w - want).abs() / want;
        println!(
            "ρI = 0, {solver:?}: flap {w:.10} rad/s, independent lumped FE {want:.10}, rel {e:.2e}"
        );
        assert!(e < 1e-9, "{w} vs {want}");
        assert!(a.spectrum.residuals.iter().all(|&r| r < 1e-12));
    }
    // and the discrete value is the continuum's to the 10-element error (−0.45 %)
    assert!((want - 29.258).abs() / 29.258 < 5e-3);
}

/// Bearing radius 0 (blade roots on the axis) runs; its free rotation mode is an
/// exact zero with the consistent formulation, and its flap frequency is the rotating
/// beam's with hub radius 0 to the 10-element discretization error.
#[test]
fn zero_bearing_radius_runs() {
    let m = model_of(&file("err_r0zero.toml"));
    let a = analysis(&m, Formulation::Consistent, Solver::Dense);
    assert!(a.symmetry[0].deflated);
    assert_eq!(a.free_rotation[0].norm(), 0.0);
    assert!(a.free_rotation[1].norm() < 1e-7, "{:?}", a.free_rotation);
    let w = frequencies(&a.spectrum.eigenvalues)[0];
    let want = RotatingBeam {
        ei: 8.4e7,
        rho_a: 936.0,
        length: 6.0,
        hub_radius: 0.0,
        speed: 3.0,
        tip_mass: 0.0,
        tip_inertia: [0.0; 3],
    }
    .frequencies(1)[0];
    let e = (w - want).abs() / want;
    println!("r₀ = 0: flap {w:.6} vs continuum {want:.6}, rel {e:.2e}");
    assert!(e < 6e-3, "{w} vs {want}");
}

/// `tip_mass = 100.0` runs; the blade's mass grows by it, and its flap frequency is
/// the rotating beam's with the tip mass to the 10-element discretization error.
#[test]
fn tip_mass_runs() {
    let text = file("err_tipmass.toml");
    let m = model_of(&text);
    let plain = model_of(&text.replace("tip_mass = 100.0\n", ""));
    let mass = |m: &Model| m.bodies.iter().map(|b| b.mass.mass).sum::<f64>();
    assert!((mass(&m) - mass(&plain) - 300.0).abs() < 1e-9);
    let a = analysis(&m, Formulation::Consistent, Solver::Dense);
    let w = frequencies(&a.spectrum.eigenvalues)[0];
    let want = RotatingBeam {
        ei: 8.4e7,
        rho_a: 936.0,
        length: 6.0,
        hub_radius: 0.2,
        speed: 3.0,
        tip_mass: 100.0,
        tip_inertia: [0.0; 3],
    }
    .frequencies(1)[0];
    let e = (w - want).abs() / want;
    println!("tip mass: flap {w:.6} vs continuum {want:.6}, rel {e:.2e}");
    assert!(e < 6e-3, "{w} vs {want}");
    // as a table, with the same result
    let table = model_of(&text.replace("tip_mass = 100.0", "tip_mass = { mass = 100.0 }"));
    assert_eq!(mass(&table), mass(&m));
    let e = run_err(&text.replace("tip_mass = 100.0", "tip_mass = { mass = 1.0, spin = 2.0 }"));
    assert!(e.contains("model.tip_mass") && e.contains("spin"), "{e}");
}

#[test]
fn flap_hinge_as_a_joint_says_to_use_the_hinge_field() {
    let e = run_err(&file("err_flap_hinge.toml"));
    assert!(
        e.contains("model.joints[0]") && e.contains("hinge = { kind = \"flap\" }"),
        "{e}"
    );
}

/// The same rotor with `hinge = { kind = "flap" }`: its lowest out-of-plane mode is
/// the hinged blade's flap mode, ω² = (Ω² Σ m s (r₀ + s) + Ω² Σ (J_z − J_x) ) /
/// (Σ m s² + Σ J_y) over the blade's nodal masses and rotary inertias (the rotary
/// inertias' centrifugal moment softens it), to the blade's elastic correction.
#[test]
fn flap_hinge_field_gives_the_hinged_blade_mode() {
    let text = file("err_flap_hinge.toml").replace(
        "joints = [{ name = \"flap hinge\", body = \"blade-root\", to = \"bearing\", kind = \"revolute-x\" }]",
        "hinge = { kind = \"flap\" }",
    );
    let m = model_of(&text);
    let op = solve(&m, &NewtonParams::default()).unwrap();
    let nodes: Vec<usize> = (0..m.bodies.len())
        .filter(|&k| m.bodies[k].blade == Some(0) && m.bodies[k].name.contains("node"))
        .collect();
    let x0 = op.state.x[nodes[0]];
    let (r0, omega) = (x0.norm(), 3.0);
    let (mut i, mut num) = (0.0, 0.0);
    for &k in &nodes {
        let b = &m.bodies[k];
        let s = (op.state.x[k] - x0).norm();
        let j = b.mass.inertia;
        i += b.mass.mass * s * s + j[(1, 1)];
        num += omega * omega * (b.mass.mass * s * (r0 + s) + j[(2, 2)] - j[(0, 0)]);
    }
    let want = (num / i).sqrt();
    let a = analysis(&m, Formulation::Consistent, Solver::Dense);
    let w = frequencies(&a.spectrum.eigenvalues)[0];
    let e = (w - want).abs() / want;
    println!("flap hinge: {w:.8} vs rigid-blade closed form {want:.8}, rel {e:.2e}");
    // the elastic correction of the steel blade (first hinged elastic mode ≈ 130
    // rad/s): measured 1.3e-7
    assert!(e < 1e-6, "{w} vs {want}");
}

#[test]
fn locking_the_hub_with_a_joint_says_to_use_root_locked() {
    for f in ["err_lockhub.toml", "err_lockhub_rev.toml"] {
        let e = run_err(&file(f));
        assert!(
            e.contains("model.joints[0]") && e.contains("root = \"locked\""),
            "{f}: {e}"
        );
    }
}

/// `root = "locked"`: the clamped-blade spectrum, every mode N-fold; a plain-EB blade
/// of 40 elements against the rotating beam within 0.1 %.
#[test]
fn locked_root_gives_the_clamped_blade_spectrum() {
    let text = file("err_lockhub.toml")
        .replace("root = \"x-axis\"", "root = \"locked\"")
        .replace(
            "joints = [{ name = \"lock\", body = \"hub\", to = \"ground\", kind = \"fixed\" }]\n",
            "",
        )
        .replace(
            "blade = { length = 6.0, elements = 10, section = { kind = \"rectangle\", chord = 0.6, thickness = 0.2 } }",
            "blade = { length = 6.0, elements = 40, section = { kind = \"explicit\", ea = 2.52e10, gj = 1.0208594863e8, ei_flap = 8.4e7, ei_edge = 7.56e8, rho_a = 936.0, rho_i_flap = 0.0, rho_i_edge = 0.0 } }",
        );
    let m = model_of(&text);
    // the dense path resolves the three copies to its ε‖A‖ accuracy (issue 15:
    // measured 1.1e-7 relative here), Krylov–Schur (its six values nearest the
    // shift: the three flap pairs, each cluster refined two-sidedly) to 2.4e-10
    // relative (measured; their certified accuracy is larger)
    let mut w = vec![];
    for (solver, tol) in [(Solver::Dense, 1e-6), (Solver::KrylovSchur, 1e-9)] {
        let a = analysis(&m, Formulation::Consistent, solver);
        assert!(a.free_rotation.is_empty());
        w = frequencies(&a.spectrum.eigenvalues);
        println!("locked hub, {solver:?}: lowest frequencies {:?}", &w[..3]);
        assert!((w[2] - w[0]).abs() < tol * w[0], "{:?}", &w[..3]);
        if solver == Solver::Dense {
            assert!((w[3] - w[0]).abs() > 1e-3 * w[0], "{:?}", &w[..4]);
        }
    }
    let want = RotatingBeam {
        ei: 8.4e7,
        rho_a: 936.0,
        length: 6.0,
        hub_radius: 0.2,
        speed: 3.0,
        tip_mass: 0.0,
        tip_inertia: [0.0; 3],
    }
    .frequencies(1)[0];
    let e = (w[0] - want).abs() / want;
    println!(
        "locked hub: flap {:.6} (×3) vs continuum {want:.6}, rel {e:.2e}",
        w[0]
    );
    assert!(e < 1e-3);
}

#[test]
fn two_blades_need_a_periodic_analysis() {
    let e = run_err(&file("err_twoblades.toml"));
    assert!(e.contains("model.blades") && e.contains("≥ 3"), "{e}");
}

/// A rigid body pinned to ground 1 m off its spin axis has no steady state; a pin
/// that duplicates `freedom = "x-axis"` says so.
#[test]
fn rigid_body_joints_give_clear_errors() {
    for kind in ["fixed", "revolute-x", "spherical"] {
        let e = run_err(&file(&format!("err_rb_joint_free_{kind}.toml")));
        assert!(
            e.contains("model.joints[0]") && e.contains("off that axis"),
            "{kind}: {e}"
        );
        let e = run_err(&file(&format!("err_rb_joint_x-axis_{kind}.toml")));
        assert!(
            e.contains("model.joints[0]") && e.contains("freedom = \"free\""),
            "{kind}: {e}"
        );
    }
}

/// The same free body pinned at its centre: a spherical pin leaves the three
/// rotations free (Euler's closed form), a revolute pin along the spin the rotation
/// about X (zeros), and a fixed pin would stop the spin.
#[test]
fn rigid_body_pinned_at_its_centre() {
    let pinned = |kind: &str| {
        file(&format!("err_rb_joint_free_{kind}.toml"))
            .replace("offset = [0.0, 0.0, 1.0]", "offset = [0.0, 0.0, 0.0]")
    };
    let a = analysis(
        &model_of(&pinned("spherical")),
        Formulation::Paper,
        Solver::Dense,
    );
    // J = (2, 1, 1.5), ω = 1 about x: λ² = −(2 − 1)(2 − 1.5)/(1·1.5) = −1/3
    let want = (1.0f64 / 3.0).sqrt();
    let top = a
        .free_rotation
        .iter()
        .map(|z| z.im.abs())
        .fold(0.0, f64::max);
    assert!((top - want).abs() < 1e-10, "{:?}", a.free_rotation);
    assert_eq!(a.rigid_dofs, 3);
    let a = analysis(
        &model_of(&pinned("revolute-x")),
        Formulation::Paper,
        Solver::Dense,
    );
    assert_eq!(a.rigid_dofs, 1);
    assert!(
        a.free_rotation.iter().all(|z| z.norm() < 1e-10),
        "{:?}",
        a.free_rotation
    );
    let e = run_err(&pinned("fixed"));
    assert!(e.contains("stops the spin"), "{e}");
}
