//! Paper Tables 1–2: a single rigid body spinning about a principal axis.
//!
//! Sketch: one rigid body at the rotating centre, mass 1.3 kg, principal inertias
//! J = (5.7, 3.3, 1.9) or (5.7, 2.85, 2.85) kg·m², spin π rad/s about x, y or z; free
//! (Table 1) or held by a revolute joint about X (Table 2). Only Ri enters, K = 0.
//! Goal: the non-trivial pair equals Euler's closed form
//! λ² = −ω²(J_k−J_a)(J_k−J_b)/(J_a J_b) to 1e-6 relative; the zero rows and Table 2
//! have |λ| < 1e-7. Source: paper Sec. 3.1; closed form from Euler's equations.

mod common;
use common::*;
use faer::c64;
use nalgebra::Vector3;
use rotorfrm::analysis::{analyze, euler_closed_form, AnalysisOptions};
use rotorfrm::linearize::Include;
use rotorfrm::model::samples::{rigid_body, BodyFreedom};

#[test]
fn table1_matches_euler_closed_form() {
    let (_, rows) = run("table1_rigid_body.toml");
    assert_eq!(rows.len(), 6);
    for r in &rows {
        let ours = sorted(&r.eigenvalues.iter().map(|v| c(&v.0)).collect::<Vec<_>>());
        let cf = sorted(
            &r.closed_form
                .as_ref()
                .unwrap()
                .iter()
                .map(|v| c(&v.0))
                .collect::<Vec<_>>(),
        );
        for (o, e) in ours.iter().zip(&cf) {
            if e.norm() == 0.0 {
                assert!(o.norm() < 1e-7, "{}: {o} should be zero", r.subcase);
            } else {
                assert!(
                    (o - e).norm() < 1e-6 * e.norm(),
                    "{}: {o} vs closed form {e}",
                    r.subcase
                );
            }
        }
        // all 12 eigenvalues are finite (no joint), the other ten are zero
        assert_eq!(r.finite_eigenvalues, 12);
        assert_eq!(r.infinite_eigenvalues, 0);
        assert!(r.max_residual < 1e-12, "residual {}", r.max_residual);
    }
    // the specific published values (paper-printed precision)
    let mags: Vec<f64> = rows.iter().map(|r| c(&r.eigenvalues[0].0).norm()).collect();
    assert!(
        (mags[0] - 3.7889).abs() < 1e-4
            && (mags[1] - 1.7499).abs() < 1e-4
            && (mags[2] - 1.6707).abs() < 1e-4
    );
    assert!((mags[3] - std::f64::consts::PI).abs() < 1e-9);
    assert!(
        c(&rows[1].eigenvalues[0].0).im.abs() < 1e-12,
        "intermediate axis must be real (unstable)"
    );
}

#[test]
fn table2_revolute_joint_gives_zero() {
    let (_, rows) = run("table2_rigid_body_x_axis.toml");
    for r in &rows {
        for v in &r.eigenvalues {
            assert!(c(&v.0).norm() < 1e-7, "{}: {:?}", r.subcase, v);
        }
        // 5 constraint rows: 2(6 − 5) = 2 finite, 3·5 = 15 infinite eigenvalues
        assert_eq!((r.finite_eigenvalues, r.infinite_eigenvalues), (2, 15));
    }
}

/// Euler's closed form for seeded random inertias and spins about each axis.
#[test]
fn euler_equations_for_random_bodies() {
    let mut s: u64 = 12345;
    let mut rnd = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s % 1_000_000) as f64 / 1e6
    };
    for _ in 0..12 {
        let j = [0.5 + 5.0 * rnd(), 0.5 + 5.0 * rnd(), 0.5 + 5.0 * rnd()];
        let axis = (rnd() * 3.0) as usize % 3;
        let mut w = [0.0; 3];
        w[axis] = 0.2 + 6.0 * rnd();
        let m = rigid_body(0.5 + rnd(), j, Vector3::from(w), BodyFreedom::Free).unwrap();
        let a = analyze(&m, &Include::RI, &AnalysisOptions::default()).unwrap();
        let largest: Vec<c64> = rotorfrm::eigen::modes::listed(&a.free_rotation, 2);
        let cf = euler_closed_form(&j, &w);
        for (o, e) in sorted(&largest).iter().zip(sorted(&cf).iter()) {
            assert!(
                (o - e).norm() <= 1e-6 * e.norm().max(1e-2),
                "J={j:?} w={w:?}: {o} vs {e}"
            );
        }
    }
}

/// The gyroscopic matrix as printed in Eq. (14), ω̃J − Jω̃, does not reproduce
/// Table 1: it gives real eigenvalues (the corrected ω̃J − (Jω)~ gives ±3.7889i).
#[test]
fn eq14_as_printed_gives_real_eigenvalues() {
    use rotorfrm::math::skew;
    let j = nalgebra::Matrix3::from_diagonal(&Vector3::new(5.7, 3.3, 1.9));
    let w = Vector3::new(std::f64::consts::PI, 0.0, 0.0);
    let printed = skew(&w) * j - j * skew(&w);
    let corrected = skew(&w) * j - skew(&(j * w));
    let eig = |g: nalgebra::Matrix3<f64>| (j.try_inverse().unwrap() * (-g)).complex_eigenvalues();
    let p = eig(printed);
    let cpl = eig(corrected);
    assert!(
        p.iter().any(|z| z.re.abs() > 1.0 && z.im.abs() < 1e-9),
        "{p:?}"
    );
    assert!(
        cpl.iter()
            .any(|z| (z.im.abs() - 3.78890).abs() < 1e-4 && z.re.abs() < 1e-9),
        "{cpl:?}"
    );
}
