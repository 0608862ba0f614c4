//! Every linear prediction of the paper's cases checked against the simulated
//! nonlinear model (`rotorfrm::integrate::{checks, free_rotation}`).
//!
//! Sketch: start at the operating point (steady spin, quasi-static deformation, root
//! released as the eigenanalysis releases it), perturb along the predicted mode,
//! integrate (generalized-α, Lie group), measure the eigenvalue from the response.
//! Goal: the tolerances of issue 19 — the rigid body of Table 1 (growth rate 1 %,
//! precession frequencies 0.1 %), the lowest flap and edge modes at π rad/s (0.1 %),
//! the speed-controller pole (1 %), Table 5's unbalanced acceleration Q/J (1 %); and
//! what the simulation shows against the free-rotation predictions of both
//! formulations (Tables 4–5, Fig. 6 at 270 and 310 rpm). Source: the paper's
//! Tables 1, 4, 5 and Fig. 6; the consistent formulation of this crate.

use rotorfrm::linearize::Formulation;
use rotorfrm::run::time_domain::free_rotation::{
    figure6_point, speed_controller, table4, table5, FreeRotationSettings,
};
use rotorfrm::run::time_domain::single_mode::{blade_mode_check, rigid_body_check, BladeMode};
use rotorfrm::run::time_domain::Check;

fn show(c: &Check) {
    eprintln!(
        "{} | {} | {:?} | {}: predicted {:?}, measured {:?} ± {:?}, relative error {:?}",
        c.table,
        c.case,
        c.formulation,
        c.quantity,
        c.predicted,
        c.measured,
        c.std_error,
        c.relative_error
    );
}

#[test]
fn table1_rigid_body_growth_rate_and_precession_frequencies() {
    let names = ["x", "y", "z"];
    for axis in 0..3 {
        let c = rigid_body_check(axis).unwrap();
        show(&c);
        assert!(c.agrees, "spin about {}: {c:?}", names[axis]);
        // the published magnitudes, as a cross-check of the prediction itself
        let paper = [3.7889, 1.7499, 1.6707][axis];
        assert!((c.predicted[0].hypot(c.predicted[1]) - paper).abs() < 1e-4);
        // linear in ε: ten times the amplitude gives the same eigenvalue
        let m10 = c.variations[0].measured;
        assert!((m10[0] - c.measured[0]).abs() + (m10[1] - c.measured[1]).abs() < 1e-6);
    }
}

#[test]
fn flexible_rotor_lowest_flap_and_edge_frequencies() {
    for mode in [BladeMode::Flap, BladeMode::Edge] {
        let c = blade_mode_check(mode, Formulation::Consistent).unwrap();
        show(&c);
        assert!(c.agrees, "{mode:?}: {c:?}");
        // second order in the step: the frequency errors of h, h/2, h/4 fall by ~4
        let f: Vec<f64> = c.variations.iter().map(|v| v.measured[1]).collect();
        let order = ((c.measured[1] - f[0]) / (c.measured[1] - f[1])).log2();
        assert!((order - 2.0).abs() < 0.1, "{mode:?}: {f:?}, order {order}");
    }
}

#[test]
fn table5_free_rotation_against_both_formulations() {
    let c = table5(&FreeRotationSettings::default()).unwrap();
    c.iter().for_each(show);
    // the paper's ±0.7598: the simulated rotor does not diverge
    assert_eq!(c[0].formulation, Formulation::Paper);
    assert!(!c[0].agrees);
    assert!(
        c[0].measured[0].abs() < 1e-3 * c[0].predicted[0],
        "{:?}",
        c[0]
    );
    // the consistent speed pole and the rotor angle's zero
    assert!(
        c[1].agrees && c[1].relative_error.unwrap() < 0.01,
        "{:?}",
        c[1]
    );
    assert!(c[2].agrees && c[2].measured[0].abs() < 1e-5, "{:?}", c[2]);
    // unbalanced: the rotor accelerates at Q/J
    assert!(
        c[3].agrees && c[3].relative_error.unwrap() < 0.01,
        "{:?}",
        c[3]
    );
    assert!((c[3].predicted[0] - 18.77).abs() < 0.01);
}

#[test]
fn table4_paper_oscillation_is_not_in_the_nonlinear_model() {
    let c = table4(&FreeRotationSettings::default()).unwrap();
    show(&c);
    assert!((c.predicted[1] - 0.0072).abs() < 1e-4, "{c:?}");
    assert!(!c.agrees);
    // the measured pair is at least 100 times smaller than the predicted 0.0072i
    let m = c.measured[0].hypot(c.measured[1]);
    assert!(m < 0.01 * c.predicted[1], "{c:?}");
}

#[test]
fn speed_controller_pole_is_slope_over_inertia() {
    let c = speed_controller(-2e4, &FreeRotationSettings::default()).unwrap();
    show(&c);
    assert!(c.agrees && c.relative_error.unwrap() < 0.01, "{c:?}");
    assert!((c.predicted[0] + 0.0889).abs() < 1e-3);
}

#[test]
fn figure6_points_on_either_side_of_the_crossing() {
    let s = FreeRotationSettings {
        duration: 10.0,
        ..FreeRotationSettings::default()
    };
    for rpm in [270.0, 310.0] {
        let c = figure6_point(rpm, &s).unwrap();
        c.iter().for_each(show);
        // the paper formulation (either K_g length) predicts a pair of magnitude
        // 0.36–0.69 1/s; the simulated rotor shows none
        for k in &c[..2] {
            assert!(k.predicted[0].hypot(k.predicted[1]) > 0.3, "{k:?}");
            assert!(k.measured[0].hypot(k.measured[1]) < 1e-3, "{k:?}");
            assert!(!k.agrees);
        }
        // below the crossing real (divergence), above it imaginary (oscillation)
        if rpm < 290.0 {
            assert!(c[0].predicted[1].abs() < 1e-6 && c[0].predicted[0] > 0.3);
        } else {
            assert!(c[0].predicted[0].abs() < 1e-6 && c[0].predicted[1] > 0.3);
        }
        // the consistent speed pole agrees
        assert!(c[2].agrees, "{:?}", c[2]);
    }
}

/// The report's free-rotation settings (h = 10 ms, 20 s; ρ∞ = 0.5) are converged: the
/// speed-controller pole moves by less than 1e-4 of itself with twice the step or half
/// the duration. Table 4's measured pair (≈ 1e-5 1/s) is the identification's
/// resolution, not a converged value (4.3e-6i at h = 20 ms, 7.4e-6i at 10 ms); what is
/// converged is the verdict: at every setting it stays below 1e-3 of the predicted
/// 0.0072i.
#[test]
fn free_rotation_measurements_converge_in_step_and_duration() {
    let base = FreeRotationSettings::default();
    let coarse = FreeRotationSettings {
        step: 2.0 * base.step,
        ..base
    };
    let short = FreeRotationSettings {
        duration: 0.5 * base.duration,
        ..base
    };
    let d =
        |a: &Check, b: &Check| (a.measured[0] - b.measured[0]).hypot(a.measured[1] - b.measured[1]);
    let c = speed_controller(-2e4, &base).unwrap();
    for s in [coarse, short] {
        let o = speed_controller(-2e4, &s).unwrap();
        show(&o);
        assert!(
            d(&c, &o) < 1e-4 * c.predicted[0].abs(),
            "{s:?}: {c:?} vs {o:?}"
        );
    }
    for s in [coarse, short] {
        let o = table4(&s).unwrap();
        show(&o);
        assert!(!o.agrees);
        let m = o.measured[0].hypot(o.measured[1]);
        assert!(m < 1e-3 * o.predicted[1].abs(), "{s:?}: {o:?}");
    }
}
