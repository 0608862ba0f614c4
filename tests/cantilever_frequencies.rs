//! Non-rotating cantilever: the paper's blade clamped at its root.
//!
//! Sketch: the flexible rotor at ω = 0 with the hub locked (root joint fixed), so each
//! blade is a cantilever of length 6 m. Goal: the lowest flap, edge and torsion
//! frequencies approach the Euler–Bernoulli continuum values 29.258, 87.775,
//! 473.56 rad/s (β₁L = 1.8751: ω = (β₁L)²√(EI/ρA)/L²; torsion ω = (π/2L)√(GJ/ρI_p)) and
//! converge with refinement. Source: verified-facts; Blevins, Formulas for natural
//! frequency and mode shape (1979), Table 8-1.

use rotorfrm::analysis::{analyze, AnalysisOptions};
use rotorfrm::linearize::Include;
use rotorfrm::model::joint::DofMask;
use rotorfrm::model::rotor::{build_rotor, RootFreedom, RotorParams};
use rotorfrm::model::samples::paper_blade;

fn lowest(elements: usize) -> Vec<f64> {
    let mut m = build_rotor(&RotorParams {
        blade: Some(paper_blade(elements)),
        root: RootFreedom::XAxis,
        ..RotorParams::default()
    })
    .unwrap();
    m.joints[0].mask = DofMask::FIXED;
    let a = analyze(&m, &Include::NONE, &AnalysisOptions::default()).unwrap();
    let mut w: Vec<f64> = a
        .spectrum
        .eigenvalues
        .iter()
        .filter(|z| z.im > 0.0)
        .map(|z| z.im)
        .collect();
    w.sort_by(f64::total_cmp);
    w.dedup_by(|a, b| (*a - *b).abs() < 1e-6 * *b);
    w
}

#[test]
fn cantilever_frequencies_converge_to_the_continuum() {
    let continuum = [29.258, 87.775];
    let mut errs = vec![];
    for ne in [5usize, 10, 20] {
        let w = lowest(ne);
        let flap = w[0];
        let edge = *w.iter().find(|x| (**x - 87.0).abs() < 10.0).unwrap();
        let e = (
            (flap - continuum[0]) / continuum[0],
            (edge - continuum[1]) / continuum[1],
        );
        errs.push(e);
        if ne == 10 {
            assert!(
                e.0.abs() < 0.01 && e.1.abs() < 0.01,
                "10 elements: flap {flap}, edge {edge}"
            );
            let tors = *w
                .iter()
                .find(|x| (**x - 473.56).abs() < 30.0)
                .expect("torsion mode near 473.56");
            assert!((tors - 473.56).abs() / 473.56 < 0.02, "torsion {tors}");
        }
    }
    // monotone convergence with refinement
    assert!(
        errs[2].0.abs() < errs[1].0.abs() && errs[1].0.abs() < errs[0].0.abs(),
        "{errs:?}"
    );
    assert!(errs[2].1.abs() < errs[1].1.abs(), "{errs:?}");
}
