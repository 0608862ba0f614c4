//! Side by side with pyBModes: the clamped NREL 5-MW and IEA-15-240-RWT blades, the
//! first six frequencies at 0 rpm and at the rated speed, against the committed
//! `validation/pybmodes/pybmodes.json` (written by `validation/pybmodes/run.sh` with
//! pyBModes 1.19.1 on the same vendored decks; no Python needed here).
//!
//! Sketch: one clamped blade (`blades = 1`, `RootFreedom::Locked`: the blade clamped
//! in the hub frame turning at the rotor speed), as pyBModes solves one blade; the
//! locked 3-bladed rotor has that blade's spectrum 3-fold (`locked_rotor_is_the_blade_three_fold`).
//! The blades are built from the imported decks the way pyBModes builds its blade
//! (validation/pybmodes/README.md, `pybmodes_blades/mod.rs`):
//! - NREL 5-MW: `read_elastodyn` with `TorsionAxial::PYBMODES` (GJ = 100·max EI,
//!   EA = 10⁶·max EI), element boundaries at the 49 deck stations (pyBModes' mesh),
//!   HubRad 1.5 m, PreCone −2.5°, structural twist kept (`elastodyn_compatible=False`);
//! - IEA-15: `read_windio`, 60 equal elements, **hub radius 0 and precone 0** (pyBModes'
//!   windIO path clamps the blade at r = 0), shear- and tension-centre offsets neglected
//!   (the Euler–Bernoulli element has none). At 7.56 rpm the reference is pyBModes'
//!   flap/edge-swapped diagnostic case: pyBModes' windIO path files the edgewise
//!   stiffness K44 as flapwise, so its own rated-speed numbers stiffen the wrong
//!   direction (README finding 1); at 0 rpm the two agree to 3e-4.
//!
//! Criterion (issue 16): the flap and edge modes within 1 %; every other difference is
//! printed and explained in validation/pybmodes/README.md. Consistent formulation,
//! Krylov–Schur on the physical pencil (the imported EA ≈ 10¹⁶ N is too stiff for the
//! dense path's absolute accuracy, issue 15).

mod pybmodes_blades;
mod rotating_beam;

use pybmodes_blades::{blade_modes, iea15, iea15_with, nrel5mw, root, rotor, Blade};
use rotating_beam::clamped_frequencies;
use rotorfrm::linearize::{Formulation, Include};
use rotorfrm::model::blade_mesh::Mesh;
use std::f64::consts::PI;

/// pyBModes' frequencies [Hz] and labels of `case` at `speed` (the JSON's key).
fn reference(case: &str, speed: &str) -> (Vec<f64>, Vec<String>) {
    let text = std::fs::read_to_string(root().join("validation/pybmodes/pybmodes.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let s = &v["cases"][case]["speeds"][speed];
    let f = s["frequencies_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let l = s["labels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_str().unwrap().to_string())
        .collect();
    (f, l)
}

/// Our first six clamped-blade frequencies [Hz]: one blade, hub locked.
fn ours(b: &Blade, rpm: f64) -> Vec<f64> {
    let (f, _) = blade_modes(b, rpm, 6);
    f.into_iter().take(6).collect()
}

/// Compares ours with pyBModes' `case` at `speed`; the flap/edge modes within `bound`;
/// returns the largest flap/edge deviation.
fn compare(name: &str, ours: &[f64], case: &str, speed: &str, bound: f64) -> f64 {
    let (want, labels) = reference(case, speed);
    assert_eq!(ours.len(), 6, "{name}: {ours:?}");
    let mut worst: f64 = 0.0;
    for k in 0..6 {
        let e = (ours[k] - want[k]) / want[k];
        println!(
            "{name} {speed:>5} rpm mode {}: ours {:.4} Hz, pyBModes {:.4} Hz ({}), {:+.2} %",
            k + 1,
            ours[k],
            want[k],
            labels[k],
            100.0 * e
        );
        if labels[k].contains("flap") || labels[k].contains("edge") {
            worst = worst.max(e.abs());
            assert!(
                e.abs() < bound,
                "{name} {speed} rpm mode {} ({}): ours {} Hz vs pyBModes {} Hz",
                k + 1,
                labels[k],
                ours[k],
                want[k]
            );
        }
    }
    worst
}

#[test]
fn nrel5mw_clamped_blade_matches_pybmodes() {
    let b = nrel5mw();
    for (rpm, key) in [(0.0, "0"), (12.1, "12.1")] {
        compare("NREL 5-MW", &ours(&b, rpm), "nrel5mw", key, 0.01);
    }
}

#[test]
fn iea15_clamped_blade_matches_pybmodes() {
    // pyBModes' own rated-speed numbers have flap and edge swapped (see the header)
    let cases = [
        (0.0, "iea15", "0"),
        (7.56, "iea15_diagnostic_flap_edge_swapped", "7.56"),
    ];
    let b = iea15_with(true);
    for (rpm, case, key) in cases {
        compare(
            "IEA-15 (pyBModes' conventions)",
            &ours(&b, rpm),
            case,
            key,
            0.01,
        );
    }
    // our reader's blade (principal angle α in the twist, arc length, the data's
    // chordwise c.g.): a different blade model, not a criterion — printed for the
    // README's table (the first edge mode −1.45 %, the third −3.2 %, from α and the
    // c.g. offset), guarded at 5 %
    let b = iea15();
    for (rpm, case, key) in cases {
        compare("IEA-15 (ours)", &ours(&b, rpm), case, key, 0.05);
    }
}

/// The locked 3-bladed rotor is the blade, 3-fold: its collective MBC block carries
/// the one clamped blade's spectrum once, its cyclic block (cosine and sine, coupled by
/// Coriolis terms) twice (with the hub locked the blades are decoupled; MBC is an
/// orthogonal congruence). NREL 5-MW at rated speed, the first six frequencies.
#[test]
fn locked_rotor_is_the_blade_three_fold() {
    let b = nrel5mw();
    let one = ours(&b, 12.1);
    let three = rotor(&b, 3, 12.1);
    let blocks = rotating_beam::harmonic_block_frequencies(
        &three,
        &Include::ALL_PAPER,
        Formulation::Consistent,
        12,
    );
    let labels: Vec<&str> = blocks.iter().map(|(h, _)| h.as_str()).collect();
    assert_eq!(labels.len(), 2, "collective and cyclic blocks: {labels:?}");
    let mut worst: f64 = 0.0;
    for (h, f) in &blocks {
        // the collective block once, the cyclic block twice
        let copies = if h == "collective" { 1 } else { 2 };
        for k in 0..6 {
            for c in 0..copies {
                let g = f[copies * k + c];
                let e = (g - one[k]).abs() / one[k];
                worst = worst.max(e);
                println!(
                    "{h:>10} mode {}: {g:.9} Hz, one blade {:.9} Hz",
                    k + 1,
                    one[k]
                );
                assert!(e < 1e-6, "{h} mode {}: {g} vs {} Hz", k + 1, one[k]);
            }
        }
    }
    println!("locked 3-bladed rotor vs one blade: largest relative difference {worst:.1e}");
    // and the route of the other rotating-blade tests (the collective block alone)
    let c = clamped_frequencies(&three, &Include::ALL_PAPER, Formulation::Consistent, 6);
    for k in 0..6 {
        assert!((c[k] / (2.0 * PI) - one[k]).abs() < 1e-6 * one[k]);
    }
}

/// The timing of ours against pyBModes, measured in the same run by
/// `validation/pybmodes/run.sh` (`timing.json`): every case and figure present, and the
/// ratios recomputed from the recorded times (the README's table quotes them).
#[test]
fn committed_timing_is_consistent() {
    let text = std::fs::read_to_string(root().join("validation/pybmodes/timing.json"))
        .expect("validation/pybmodes/timing.json (bash validation/pybmodes/run.sh)");
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    for case in ["nrel5mw", "iea15"] {
        let c = &v["cases"][case];
        for what in ["modal_analysis", "campbell_sweep"] {
            let ours = c["rotorfrm"][format!("{what}_min_s")].as_f64().unwrap();
            let theirs = c["pybmodes"][format!("{what}_min_s")].as_f64().unwrap();
            let ratio = c[format!("{what}_ratio")].as_f64().unwrap();
            println!("{case} {what}: ours {ours:.4} s, pyBModes {theirs:.4} s, {ratio:.1}×");
            assert!(ours > 0.0 && theirs > 0.0, "{case} {what}");
            assert!(
                (ratio - theirs / ours).abs() < 1e-9 * ratio,
                "{case} {what}"
            );
        }
    }
}

/// The remaining −0.1 … −0.4 % of the like-for-like IEA-15 comparison is our mesh:
/// lumped-mass elements converge from below (run with `--ignored --nocapture`).
#[test]
#[ignore]
fn iea15_mesh_convergence() {
    for n in [60, 120, 240] {
        let mut b = iea15_with(true);
        b.mesh = Mesh::Elements(n);
        println!("{n:4} elements: {:?}", ours(&b, 0.0));
    }
}

/// The operating point of the ElastoDyn blade (EA ≈ 1e16 N) at rated speed is
/// reached by Newton directly, without load increments: the residual's jump after a
/// bending correction (second-order stretch of the axially stiff elements) is not
/// taken for divergence. Unloaded (0 rpm), one step removes the reference state's
/// round-off residual (~ε·EA).
#[test]
fn nrel5mw_operating_point_converges_directly() {
    use rotorfrm::model::beam_euler::BeamForce;
    use rotorfrm::operating_point::{solve, NewtonParams};
    let b = nrel5mw();
    for (rpm, most) in [(12.1, 6), (0.0, 1)] {
        let m = rotor(&b, 1, rpm).with_beam_force(BeamForce::Equilibrated);
        let op = solve(&m, &NewtonParams::default()).unwrap();
        eprintln!("{rpm} rpm: {:?}", op.newton);
        assert_eq!(op.newton.load_steps, 1, "{rpm} rpm: {:?}", op.newton);
        assert!(op.newton.iterations <= most, "{rpm} rpm: {:?}", op.newton);
    }
}
