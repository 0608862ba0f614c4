//! Accurate modes on stiff models (issue 15, item 1): the study files of
//! `/work/shared/repros/accuracy/` (copied to `tests/accuracy_repros/`) — the paper
//! blade as an explicit section with rotary inertia × 1e-8 and × 1e-6, Ω = 0, no
//! loads, hub free about X; the second file also runs the QZ cross-check.
//!
//! Reference: the clamped flap frequency of the 10-element lumped blade without
//! rotary inertia, 29.125 rad/s (the repro's description); the tiny rotary inertia
//! moves it by < 1e-5. The system is undamped and conservative: every mode below
//! 1000 rad/s must be purely imaginary (|Re λ| ≤ 1e-8·|λ|) apart from the exact zeros
//! of the free rotation, and the flap mode of the 4 identical blades must appear
//! with full multiplicity (collective, two cyclic, differential: 4 values +iω and 4
//! values −iω). Before the dense path was shift-inverted and balanced, the × 1e-8
//! case gave 0.324 ± 25.35i with max residual 0.14 and the run exited 0.

use faer::c64;
use rotorfrm::analysis::AnalysisOptions;
use rotorfrm::eigen::inverse_iteration::BACKWARD_ERROR_TOL;
use rotorfrm::run::study::{parse, run};
use rotorfrm::run::PointOutputs;

const FLAP1: f64 = 29.125;

fn check_file(name: &str) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/accuracy_repros")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap();
    let spec = parse(&text, name).unwrap();
    let outputs = PointOutputs {
        modes: true,
        ..PointOutputs::default()
    };
    let r = run(spec, name, &AnalysisOptions::default(), outputs).unwrap();
    assert_eq!(r.runs.len(), 2);
    for (_, case) in &r.runs {
        let row = &case.result;
        // every mode of the point (one row per conjugate pair, Im λ ≥ 0): both values
        let modal = case.modal.as_ref().expect("modes requested");
        let mut lam: Vec<c64> = vec![];
        for m in &modal.modes {
            lam.push(m.lambda);
            if m.spectrum_index.len() > 1 {
                lam.push(m.lambda.conj());
            }
        }
        lam.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
        assert!(
            row.max_residual <= BACKWARD_ERROR_TOL,
            "{}: max residual {:e}",
            row.subcase,
            row.max_residual
        );
        // the lowest elastic mode (above the free rotation zeros)
        let elastic: Vec<c64> = lam.iter().copied().filter(|l| l.norm() > 1.0).collect();
        let low = elastic[0];
        assert!(
            (low.norm() - FLAP1).abs() <= 1e-3 * FLAP1,
            "{}: lowest elastic mode {low}",
            row.subcase
        );
        // full multiplicity: 4 blades × ±iω
        let copies = elastic
            .iter()
            .filter(|l| (l.norm() - low.norm()).abs() <= 1e-8 * low.norm())
            .count();
        assert_eq!(copies, 8, "{}: {:?}", row.subcase, &elastic[..10]);
        // no spurious real parts below 1000 rad/s (the free rotation zeros aside)
        for l in lam.iter().filter(|l| l.norm() < 1000.0) {
            let zero = l.norm() <= 1e-12;
            assert!(
                zero || l.re.abs() <= 1e-8 * l.norm(),
                "{}: spurious real part {l}",
                row.subcase
            );
        }
        if let Some(d) = row.qz_deviation {
            assert!(d <= 1e-10, "{}: qz deviation {d:e}", row.subcase);
        }
    }
}

#[test]
fn tiny_rotary_inertia_dense() {
    check_file("repro_tiny_rotary_inertia.toml");
}

#[test]
fn tiny_rotary_inertia_with_qz_cross_check() {
    check_file("repro_tiny_rotary_inertia_qz.toml");
}
