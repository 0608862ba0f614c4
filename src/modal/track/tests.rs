//! Tests of [`super`]: veering and crossing families of two modes.

use super::*;
use crate::modal::layout::Layout;
use crate::modal::modes::Mode;
use crate::modal::name::{Harmonic, Motion};
use std::sync::Arc;

/// The modes of the 2-DOF family `K(x) = [[1 + 2x, c], [c, 3 − 2x]]`, `M = I`:
/// the uncoupled frequencies cross at x = ½; with coupling `c` the branches
/// veer (the lower one keeps below, its shape turns from e₁ to e₂ over
/// |Δx| ≈ c). `speed` carries x.
fn family(x: f64, c: f64) -> ModalSet {
    let (k1, k2) = (1.0 + 2.0 * x, 3.0 - 2.0 * x);
    let (m, d) = (0.5 * (k1 + k2), (0.25 * (k1 - k2).powi(2) + c * c).sqrt());
    let pair = |mu: f64| -> Vec<c64> {
        // (K − μ) v = 0: v = (c, μ − k1), or e₁ / e₂ when uncoupled
        let v = if c == 0.0 {
            if (mu - k1).abs() < (mu - k2).abs() {
                [1.0, 0.0]
            } else {
                [0.0, 1.0]
            }
        } else {
            let n = (c * c + (mu - k1).powi(2)).sqrt();
            [c / n, (mu - k1) / n]
        };
        v.iter().map(|&a| c64::new(a, 0.0)).collect()
    };
    let modes = [m - d, m + d]
        .iter()
        .enumerate()
        .map(|(k, &mu)| Mode {
            index: k,
            lambda: c64::new(0.0, mu.sqrt()),
            spectrum_index: vec![k],
            residual: 0.0,
            accuracy: 0.0,
            real: false,
            free_rotation: false,
            harmonic: Harmonic::Collective,
            motion: Motion::Flap,
            shift: 0,
            order: k + 1,
            name: format!("mode {k}"),
            participation: Default::default(),
            vector: pair(mu),
        })
        .collect();
    let layout = Layout {
        n: 2,
        blades: 0,
        hub: 0,
        hub_weight: [0.0; 6],
        generator: None,
        others: vec![],
        bodies: vec![],
        speed: x,
        length: 0.0,
    };
    ModalSet {
        modes,
        speed: x,
        layout: Arc::new(layout),
        weights: Arc::new(vec![1.0, 1.0]),
    }
}

fn all(s: &ModalSet) -> Vec<usize> {
    (0..s.modes.len()).collect()
}

/// Row of the line that starts on the lower mode, at each point.
fn lower_line(t: &Tracking) -> Vec<usize> {
    let l = t
        .lines
        .iter()
        .find(|l| l.points[0].map(|p| p.mode) == Some(0))
        .unwrap();
    l.points.iter().map(|p| p.unwrap().mode).collect()
}

const XS: [f64; 6] = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0];

#[test]
fn a_veering_pair_keeps_its_branches_with_refinement() {
    let c = 0.05;
    let sets: Vec<ModalSet> = XS.iter().map(|&x| family(x, c)).collect();
    let refs: Vec<&ModalSet> = sets.iter().collect();
    let refine = |a: f64, b: f64| Some(family(0.5 * (a + b), c));
    let t = track(&refs, &all, &refine, &TrackParams::default());
    assert_eq!(t.lines.len(), 2, "both lines run through the sweep");
    assert_eq!(lower_line(&t), vec![0; 6], "the lower branch stays lower");
    assert!(t.refinements > 0);
    // the step over the veering is the least certain link, but it was resolved
    let weakest = t.lines[0].points[3].unwrap();
    assert!(weakest.mac.unwrap() >= TrackParams::default().accept_mac);
    // without refinement the coarse step 0.4 → 0.6 (the shapes have swapped)
    // links the lower mode to the upper one: the test can fail
    let none = |_: f64, _: f64| -> Option<ModalSet> { None };
    let coarse = track(&refs, &all, &none, &TrackParams::default());
    assert_ne!(lower_line(&coarse), vec![0; 6]);
}

#[test]
fn uncoupled_modes_cross() {
    let sets: Vec<ModalSet> = XS.iter().map(|&x| family(x, 0.0)).collect();
    let refs: Vec<&ModalSet> = sets.iter().collect();
    let refine = |a: f64, b: f64| Some(family(0.5 * (a + b), 0.0));
    let t = track(&refs, &all, &refine, &TrackParams::default());
    assert_eq!(t.lines.len(), 2);
    assert_eq!(lower_line(&t), vec![0, 0, 0, 1, 1, 1], "the lines cross");
    for l in &t.lines {
        for p in l.points.iter().skip(1) {
            let p = p.unwrap();
            assert!(p.mac.unwrap() > 0.999 && p.confidence.unwrap() > 0.999);
        }
    }
}

#[test]
fn mac_is_scale_and_phase_invariant() {
    let a = vec![c64::new(1.0, 0.0), c64::new(2.0, 0.0)];
    let b: Vec<c64> = a.iter().map(|x| x * c64::new(0.0, -3.0)).collect();
    assert!((mac(&a, &b, &[1.0, 1.0]) - 1.0).abs() < 1e-15);
    let o = vec![c64::new(2.0, 0.0), c64::new(-1.0, 0.0)];
    assert!(mac(&a, &o, &[1.0, 1.0]) < 1e-15);
    assert_eq!(mac(&a, &[], &[1.0, 1.0]), 0.0);
}
