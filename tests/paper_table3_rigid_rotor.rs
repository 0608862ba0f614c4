//! Paper Table 3: the three-bladed rigid rotor.
//!
//! Sketch: hub (629 kg) at the rotating centre, three bearings (2222 kg, zero
//! inertia) at r = 0.2 m fixed to it; root joint spherical (three axes) or revolute
//! about X. Goal: every row exact to 1e-6 absolute — free three axes at ω = π: ±πi;
//! free X at π: Ri 0,0; Ri+Kc ±πi; Ki+Ri ±π; Ki+Ri+Kc 0,0; ω = 0 rows 0,0. Also: the
//! lumped single body J = (266.64, 133.32, 133.32) gives the same eigenvalues; the
//! floating-frame blade rotation and MBC leave spectra unchanged; N = 4, 5 rotors of
//! the same mass and inertia agree with N = 3. Source: paper Sec. 3.2; verified-facts.

mod common;
use common::*;
use faer::c64;
use nalgebra::Vector3;
use rotorfrm::analysis::{analyze, AnalysisOptions};
use rotorfrm::linearize::{Include, LinearizeOptions};
use rotorfrm::model::rotor::{build_rotor, RootFreedom, RotorParams};
use rotorfrm::model::samples::{rigid_body, BodyFreedom};
use std::f64::consts::PI;

fn exact(r: &rotorfrm::results::CaseResult) -> Vec<c64> {
    let pi = c64::new(0.0, PI);
    let inc = r.include.join("+");
    let w = r.omega[0];
    if w == 0.0 {
        return vec![c64::new(0.0, 0.0); 2];
    }
    match (r.free.as_str(), inc.as_str()) {
        ("three-axes", _) => vec![-pi, pi],
        ("x-axis", "Ri+Kc") => vec![-pi, pi],
        ("x-axis", "Ki+Ri") => vec![c64::new(-PI, 0.0), c64::new(PI, 0.0)],
        _ => vec![c64::new(0.0, 0.0); 2],
    }
}

#[test]
fn every_row_of_table3_is_exact() {
    let (_, rows) = run("table3_rigid_rotor.toml");
    assert_eq!(rows.len(), 12);
    for r in &rows {
        let ours = sorted(&r.eigenvalues.iter().map(|v| c(&v.0)).collect::<Vec<_>>());
        for (o, e) in ours.iter().zip(sorted(&exact(r))) {
            assert!(
                (o - e).norm() < 1e-6,
                "{} {:?} ω={}: {o} vs {e}",
                r.subcase,
                r.include,
                r.omega[0]
            );
        }
        // three-axes: the other four free-rotation eigenvalues are zero
        if r.free == "three-axes" {
            let mut fr: Vec<c64> = r.free_rotation.iter().map(|v| c(&v.0)).collect();
            fr.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
            assert_eq!(fr.len(), 6);
            assert!(fr[..4].iter().all(|z| z.norm() < 1e-6), "{fr:?}");
        }
        assert!(r.max_residual < 1e-12);
        assert!(
            r.qz_deviation.unwrap() < 1e-6,
            "QZ cross-check {:?}",
            r.qz_deviation
        );
    }
}

fn free_pair(model: &rotorfrm::model::Model, inc: Include, opts: &AnalysisOptions) -> Vec<c64> {
    let a = analyze(model, &inc, opts).unwrap();
    sorted(&a.free_rotation)
}

#[test]
fn lumped_rigid_rotor_equals_single_body() {
    let rotor = build_rotor(&RotorParams {
        root: RootFreedom::ThreeAxes,
        speed: PI,
        ..RotorParams::default()
    })
    .unwrap();
    let body = rigid_body(
        7295.0,
        [266.64, 133.32, 133.32],
        Vector3::new(PI, 0.0, 0.0),
        BodyFreedom::Free,
    )
    .unwrap();
    // the body also has three free translations (six more zeros): compare the listed pair
    let pick = |m| {
        sorted(&rotorfrm::eigen::modes::listed(
            &analyze(m, &Include::RI, &AnalysisOptions::default())
                .unwrap()
                .free_rotation,
            2,
        ))
    };
    let (a, b) = (pick(&rotor), pick(&body));
    assert!((a[1].im - PI).abs() < 1e-9);
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).norm() < 1e-9, "{x} vs {y}");
    }
}

#[test]
fn floating_frame_blade_rotation_and_mbc_leave_the_spectrum_unchanged() {
    for root in [RootFreedom::ThreeAxes, RootFreedom::XAxis] {
        let m = build_rotor(&RotorParams {
            root,
            speed: PI,
            ..RotorParams::default()
        })
        .unwrap();
        for inc in [
            Include::RI,
            Include {
                ki: true,
                ..Include::RI
            },
            Include {
                kc: true,
                ..Include::RI
            },
            Include {
                ki: true,
                kc: true,
                ..Include::RI
            },
        ] {
            let full = AnalysisOptions::default();
            let no_mbc = AnalysisOptions { mbc: false, ..full };
            let hub_frame = AnalysisOptions {
                mbc: false,
                linearize: LinearizeOptions {
                    blade_frames: false,
                    ..full.linearize
                },
                ..full
            };
            let a = analyze(&m, &inc, &full).unwrap();
            let b = analyze(&m, &inc, &no_mbc).unwrap();
            let c2 = analyze(&m, &inc, &hub_frame).unwrap();
            assert!(
                a.blocks > b.blocks,
                "MBC decouples harmonics: {} vs {}",
                a.blocks,
                b.blocks
            );
            for (x, y) in [(&a, &b), (&a, &c2)] {
                assert_eq!(x.spectrum.eigenvalues.len(), y.spectrum.eigenvalues.len());
                for (p, q) in sorted(&x.free_rotation)
                    .iter()
                    .zip(sorted(&y.free_rotation).iter())
                {
                    assert!(
                        (p - q).norm() < 1e-7,
                        "{root:?} {:?}: {p} vs {q}",
                        inc.labels()
                    );
                }
            }
        }
    }
}

#[test]
fn four_and_five_bladed_rotors_match_the_three_bladed_one() {
    // same total bearing mass 3·2222 kg at r = 0.2 m → same inertia (J = 2·Jyy for N ≥ 3)
    for root in [RootFreedom::ThreeAxes, RootFreedom::XAxis] {
        for inc in [
            Include::RI,
            Include {
                kc: true,
                ..Include::RI
            },
            Include {
                ki: true,
                ..Include::RI
            },
        ] {
            let base = free_pair(
                &build_rotor(&RotorParams {
                    root,
                    speed: PI,
                    ..RotorParams::default()
                })
                .unwrap(),
                inc,
                &AnalysisOptions::default(),
            );
            for n in [4usize, 5] {
                let m = build_rotor(&RotorParams {
                    blades: n,
                    bearing_mass: 3.0 * 2222.0 / n as f64,
                    root,
                    speed: PI,
                    ..RotorParams::default()
                })
                .unwrap();
                let other = free_pair(&m, inc, &AnalysisOptions::default());
                for (x, y) in base.iter().zip(&other) {
                    assert!(
                        (x - y).norm() < 1e-7,
                        "N={n} {root:?} {:?}: {x} vs {y}",
                        inc.labels()
                    );
                }
            }
        }
    }
}
