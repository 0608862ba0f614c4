//! The pendulum of the paper's Fig. 5, built from the same body + joint + gravity
//! machinery: a 1 kg point mass on a 1 m massless rod, revolute pivot, g = 9.81 m/s².
//! Goal: hanging with Kc ±i√(g/L) = ±3.1321i; without Kc 0, 0; inverted with Kc
//! ±√(g/L) (unstable). Source: paper Sec. 3.3, "Tangent Stiffness Matrix of Constraints".

use rotorfrm::analysis::{analyze, AnalysisOptions};
use rotorfrm::linearize::Include;
use rotorfrm::model::samples::pendulum;

fn pair(inverted: bool, kc: bool) -> Vec<faer::c64> {
    let inc = Include {
        kc,
        ..Include::NONE
    };
    analyze(
        &pendulum(1.0, 1.0, 9.81, inverted),
        &inc,
        &AnalysisOptions::default(),
    )
    .unwrap()
    .free_rotation
}

#[test]
fn hanging_pendulum_with_kc_oscillates_at_sqrt_g_over_l() {
    let w = (9.81f64).sqrt();
    let p = pair(false, true);
    assert_eq!(p.len(), 2);
    for z in p {
        assert!(
            z.re.abs() < 1e-9 && (z.im.abs() - w).abs() < 1e-6 * w,
            "{z}"
        );
    }
}

#[test]
fn pendulum_without_kc_has_zero_eigenvalues() {
    for z in pair(false, false) {
        assert!(z.norm() < 1e-7, "{z}");
    }
}

#[test]
fn inverted_pendulum_with_kc_is_unstable() {
    let w = (9.81f64).sqrt();
    for z in pair(true, true) {
        assert!(
            z.im.abs() < 1e-9 && (z.re.abs() - w).abs() < 1e-6 * w,
            "{z}"
        );
    }
    assert!((w - 3.1321).abs() < 1e-4);
}
