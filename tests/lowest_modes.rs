//! The sparse lowest-modes solver (issue 15, item 1; `eigen::sparse::lowest`)
//! against the dense path: the same values to 1e-8 relative with the same
//! multiplicities on a 5-blade rotor whose blade modes are 4-fold (every
//! non-collective blade harmonic), in MBC blocks and in one physical block (the
//! copies found by Krylov–Schur's locking restart); the `max_frequency_hz` slice; the
//! stiff repro of issue 15 through the sparse path; bad `[modes]` tables.

use faer::c64;
use rotorfrm::analysis::{analyze, AnalysisOptions};
use rotorfrm::eigen::inverse_iteration::BACKWARD_ERROR_TOL;
use rotorfrm::eigen::sparse::lowest::LowestRequest;
use rotorfrm::eigen::sparse::Solver;
use rotorfrm::run::study::{parse, run};
use rotorfrm::run::PointOutputs;
use rotorfrm::study::build::{build_model, options_for, options_for_case};
use rotorfrm::study::file::include_of;

/// A 5-blade, 20-element rotor free about X at 20 rpm (666 DOFs; MBC blocks of
/// order > 240, so that Krylov–Schur, not the dense fallback, solves them).
const ROTOR5: &str = r#"
title = "five blades"
[model]
kind = "rotor"
blades = 5
hub = { mass = 800.0, inertia = [40.0, 20.0, 20.0] }
bearing = { mass = 300.0 }
bearing_radius = 0.4
root = "x-axis"
speed_rpm = 20.0
[model.blade]
length = 7.0
elements = 20
section = { kind = "rectangle", chord = 0.5, thickness = 0.15 }
[[case]]
subcase = "c"
"#;

fn spectrum(text: &str, opts: &AnalysisOptions) -> (Vec<c64>, Vec<f64>) {
    let spec = parse(text, "t.toml").unwrap();
    let model = build_model(&spec.case_model(0).unwrap()).unwrap();
    let o = AnalysisOptions {
        ..options_for(&spec, opts)
    };
    let a = analyze(&model, &include_of(&spec.cases[0].include), &o).unwrap();
    (a.spectrum.eigenvalues, a.spectrum.residuals)
}

fn sparse(modes: LowestRequest, mbc: bool) -> AnalysisOptions {
    AnalysisOptions {
        solver: Solver::KrylovSchur,
        modes: Some(modes),
        mbc,
        ..AnalysisOptions::default()
    }
}

/// How many of `values` lie within `tol·|z|` (plus an absolute 1e-7 for the free
/// rotation zeros) of `z`.
/// Values below this |λ| [1/s] are the free rotation pair (Jordan-limited).
const JORDAN_LIMIT: f64 = 1e-2;

fn copies(values: &[c64], z: c64, tol: f64) -> usize {
    values
        .iter()
        .filter(|v| (**v - z).norm() <= tol * z.norm() + 1e-7)
        .count()
}

/// Every sparse value matches a dense one with the same multiplicity, and the
/// sparse list is the dense list's first values (nothing skipped below its top).
fn same_as_dense(low: &[c64], dense: &[c64]) {
    let top = low.iter().map(|l| l.norm()).fold(0.0, f64::max);
    // the free rotation pair is a Jordan block split by rounding (its value is
    // determined only to ~√(ε‖A‖/‖E‖), see eigen::sparse): counted, not matched
    let jordan = |l: &c64| l.norm() < JORDAN_LIMIT;
    assert_eq!(
        low.iter().filter(|l| jordan(l)).count(),
        dense.iter().filter(|l| jordan(l)).count(),
        "free rotation values"
    );
    let below: Vec<c64> = dense
        .iter()
        .copied()
        .filter(|l| !jordan(l) && l.norm() <= top * (1.0 - 1e-6))
        .collect();
    for z in &below {
        assert_eq!(
            copies(low, *z, 1e-8),
            copies(dense, *z, 1e-8),
            "multiplicity of {z}"
        );
    }
    for z in low.iter().filter(|l| !jordan(l)) {
        assert!(copies(dense, *z, 1e-8) > 0, "sparse value {z} not in dense");
    }
    // and nothing else below the top (the values at the top itself may be part of
    // a cluster whose other copies lie just above the certified radius)
    let low_below = low
        .iter()
        .filter(|l| !jordan(l) && l.norm() <= top * (1.0 - 1e-6))
        .count();
    assert_eq!(low_below, below.len(), "values below the top {top}");
}

#[test]
fn lowest_modes_match_dense_with_multiplicity() {
    let (dense, _) = spectrum(ROTOR5, &AnalysisOptions::default());
    let req = LowestRequest {
        count: Some(30),
        max_frequency_hz: None,
    };
    for mbc in [true, false] {
        let (low, res) = spectrum(ROTOR5, &sparse(req, mbc));
        assert!(res.iter().all(|r| *r <= BACKWARD_ERROR_TOL), "mbc {mbc}");
        // 30 modes: at least 60 values (pairs), dense has thousands
        assert!(low.len() >= 58, "mbc {mbc}: {} values", low.len());
        same_as_dense(&low, &dense);
        // a blade mode of a 5-blade rotor free about X is 4-fold (±iω: 8 values)
        let four_fold = low
            .iter()
            .filter(|l| l.norm() > 1.0 && copies(&low, **l, 1e-8) == 4)
            .count();
        assert!(
            four_fold >= 16,
            "mbc {mbc}: {four_fold} values in 4-fold clusters"
        );
    }
}

/// The 6-blade rotor (the same blade): its MBC blocks include the differential
/// harmonic; a blade mode is 5-fold.
#[test]
fn six_blades_with_differential_harmonic_match_dense() {
    let rotor6 = ROTOR5.replace("blades = 5", "blades = 6");
    let (dense, _) = spectrum(&rotor6, &AnalysisOptions::default());
    let req = LowestRequest {
        count: Some(30),
        max_frequency_hz: None,
    };
    for mbc in [true, false] {
        let (low, res) = spectrum(&rotor6, &sparse(req, mbc));
        assert!(res.iter().all(|r| *r <= BACKWARD_ERROR_TOL), "mbc {mbc}");
        assert!(low.len() >= 58, "mbc {mbc}: {} values", low.len());
        same_as_dense(&low, &dense);
        let five_fold = low
            .iter()
            .filter(|l| l.norm() > 1.0 && copies(&low, **l, 1e-8) == 5)
            .count();
        assert!(
            five_fold >= 20,
            "mbc {mbc}: {five_fold} values in 5-fold clusters"
        );
    }
}

#[test]
fn max_frequency_slice_has_every_mode_below_it() {
    let (dense, _) = spectrum(ROTOR5, &AnalysisOptions::default());
    let f_max = 25.0;
    let w = 2.0 * std::f64::consts::PI * f_max;
    let req = LowestRequest {
        count: None,
        max_frequency_hz: Some(f_max),
    };
    let (low, _) = spectrum(ROTOR5, &sparse(req, true));
    let want: Vec<c64> = dense
        .iter()
        .copied()
        .filter(|l| l.norm() >= JORDAN_LIMIT && l.norm() <= w)
        .collect();
    // 30 values (15 modes, 4-fold blade modes among them) below 25 Hz
    assert!(want.len() >= 24, "{} values below {f_max} Hz", want.len());
    for z in &want {
        assert_eq!(copies(&low, *z, 1e-8), copies(&dense, *z, 1e-8), "{z}");
    }
    same_as_dense(&low, &dense);
}

#[test]
fn stiff_repro_through_the_sparse_path() {
    let name = "repro_tiny_rotary_inertia.toml";
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/accuracy_repros")
        .join(name);
    let spec = parse(&std::fs::read_to_string(&path).unwrap(), name).unwrap();
    let outputs = PointOutputs {
        modes: true,
        ..PointOutputs::default()
    };
    let opts = sparse(LowestRequest::default(), true);
    let r = run(spec, name, &opts, outputs).unwrap();
    assert_eq!(r.runs.len(), 2);
    for (_, case) in &r.runs {
        let row = &case.result;
        assert!(row.max_residual <= BACKWARD_ERROR_TOL, "{}", row.subcase);
        let modal = case.modal.as_ref().unwrap();
        let lam: Vec<c64> = modal.modes.iter().map(|m| m.lambda).collect();
        assert!(lam.len() >= 20, "{}: {} modes", row.subcase, lam.len());
        let low = lam.iter().copied().find(|l| l.norm() > 1.0).unwrap();
        assert!(
            (low.norm() - 29.125).abs() <= 1e-3 * 29.125,
            "{}: {low}",
            row.subcase
        );
        for l in lam.iter().filter(|l| l.norm() < 1000.0 && l.norm() > 1e-12) {
            assert!(l.re.abs() <= 1e-8 * l.norm(), "{}: {l}", row.subcase);
        }
    }
}

#[test]
fn bad_modes_tables_name_the_field() {
    let with = |extra: &str| format!("{ROTOR5}{extra}");
    for (text, field) in [
        (with("[modes]\ncount = 0\n"), "modes.count"),
        (
            with("[modes]\nmax_frequency_hz = -1.0\n"),
            "modes.max_frequency_hz",
        ),
        (
            with("[modes]\nmax_frequency_hz = nan\n"),
            "modes.max_frequency_hz",
        ),
        (
            ROTOR5.replace(
                "subcase = \"c\"",
                "subcase = \"c\"\nmodes = { count = 5000 }",
            ),
            "case[0].modes.count",
        ),
        (with("[modes]\nlowest = 3\n"), "lowest"),
    ] {
        let e = parse(&text, "t.toml").unwrap_err().to_string();
        assert!(e.contains(field), "{field}: {e}");
    }
    // a good one
    let spec = parse(
        &with("[modes]\ncount = 12\nmax_frequency_hz = 30.0\n"),
        "t.toml",
    )
    .unwrap();
    let m = spec.modes.unwrap();
    assert_eq!((m.count, m.max_frequency_hz), (Some(12), Some(30.0)));
}

/// Issue 13: on the NREL 5-MW collective block (generator free, 3 rpm) the first
/// collective flap value of the sparse path was reported with an accuracy of
/// 2.3e-8·|λ| (the normwise bound from a backward error of 1e-25 on a pencil with
/// ‖A‖ = 2.2e16, condition number left out) while it is 3.8e-8·|λ| from QZ on the
/// Ruiz-balanced block pencil (and the dense path is 1.4e-5·|λ| off). Every lowest-mode
/// value of the sparse path must lie within its reported accuracy of the balanced
/// QZ value, allowing QZ 2e-9·|λ| of its own (measured: up to 7e-10·|λ| from
/// values on which the sparse and dense paths agree to 1e-12).
#[test]
fn nrel5mw_lowest_mode_accuracies_hold_against_balanced_qz() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("studies/examples/nrel5mw_campbell.toml");
    let spec = parse(
        &std::fs::read_to_string(&path).unwrap(),
        path.to_str().unwrap(),
    )
    .unwrap();
    let (ms, _) = spec.case_model_with_notes(0, Some(3.0)).unwrap();
    let model = build_model(&ms).unwrap();
    let o = options_for_case(&spec, 0, &AnalysisOptions::default());
    let a = analyze(&model, &include_of(&spec.cases[0].include), &o).unwrap();
    let acc = rotorfrm::analysis::modes::accuracies(&a);
    let qz = balanced_qz(&a, o.coupling_tol);
    let fr = a.free_rotation.len();
    let mut checked = 0;
    for (i, l) in a.spectrum.eigenvalues.iter().enumerate().skip(fr) {
        let near = qz
            .iter()
            .map(|q| (q - l).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(
            near <= acc[i] + 2e-9 * l.norm(),
            "value {i} = {l}: {:.2e}·|λ| from QZ, reported accuracy {:.2e}·|λ|",
            near / l.norm(),
            acc[i] / l.norm()
        );
        checked += 1;
    }
    assert!(checked >= 30, "{checked} values checked");
}

/// Issue 13: the same check on the clamped NREL 5-MW blade
/// (`examples/nrel5mw_blade.toml`, locked hub, no `[modes]`: the spectrum is the
/// free-rotation solve's 2 values and its guard values). At 0 rpm the guard 2nd
/// collective flap came out as the raw Ritz value 2.206e-5 + 12.23940i against
/// balanced QZ's −6e-9 + 12.24011i (5.8e-5·|λ| off, accuracy claimed 8.0e-8·|λ|, a
/// spurious "resolved" negative damping); the guard values are now refined and
/// certified (`eigen::sparse::guards`): the 2nd flap is now 12.2401051i, 6.2e-8·|λ|
/// from QZ, within its accuracy 9.5e-8·|λ| (ε κ_c alone is 9.3e-8·|λ|: the data
/// determine it no better, QZ included; κ_c measured over the summands only, the
/// summation's partial sums added since make the accuracy larger). Every value must lie within its reported
/// accuracy of balanced QZ, the 1st flap, 1st edge and 2nd flap (≈ 4.3, 6.8,
/// 12.2 rad/s at 0 rpm) must be among them (QZ's values, both signs), and no value
/// may show damping (|Re λ| ≤ 1e-8·|λ|: an undamped blade).
#[test]
fn nrel5mw_blade_lowest_mode_accuracies_hold_against_balanced_qz() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("studies/examples/nrel5mw_blade.toml");
    let spec = parse(
        &std::fs::read_to_string(&path).unwrap(),
        path.to_str().unwrap(),
    )
    .unwrap();
    for rpm in [0.0, 12.1] {
        let (ms, _) = spec.case_model_with_notes(0, Some(rpm)).unwrap();
        let model = build_model(&ms).unwrap();
        let o = options_for_case(&spec, 0, &AnalysisOptions::default());
        let a = analyze(&model, &include_of(&spec.cases[0].include), &o).unwrap();
        let acc = rotorfrm::analysis::modes::accuracies(&a);
        let qz = balanced_qz(&a, o.coupling_tol);
        let values = &a.spectrum.eigenvalues;
        assert!(values.len() >= 6, "{rpm} rpm: {} values", values.len());
        assert_eq!(acc.len(), values.len());
        for (i, l) in values.iter().enumerate() {
            let near = qz
                .iter()
                .map(|q| (q - l).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(
                near <= acc[i] + 2e-9 * l.norm(),
                "{rpm} rpm, value {i} = {l}: {:.2e}·|λ| from QZ, reported accuracy {:.2e}·|λ|",
                near / l.norm(),
                acc[i] / l.norm()
            );
            // an undamped blade: no spurious (resolved) damping
            assert!(
                l.re.abs() <= 1e-8 * l.norm(),
                "{rpm} rpm, value {i} = {l}: damping ratio {:.1e}",
                -l.re / l.norm()
            );
        }
        // the three lowest blade modes (flap, edge, 2nd flap), both signs of Im
        let mut qz_low: Vec<c64> = qz
            .iter()
            .copied()
            .filter(|q| q.im > 0.0 && q.norm() < 20.0)
            .collect();
        qz_low.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
        assert!(qz_low.len() >= 3, "{rpm} rpm: QZ {qz_low:?}");
        for q in &qz_low[..3] {
            for z in [*q, q.conj()] {
                assert!(
                    values
                        .iter()
                        .zip(&acc)
                        .any(|(l, a)| (l - z).norm() <= a + 2e-9 * z.norm()),
                    "{rpm} rpm: QZ value {z} not reported"
                );
            }
        }
    }
}

/// Every finite eigenvalue of the solved system of `a`, block by block, by QZ on the
/// Ruiz-balanced descriptor pencil (the independent reference of the accuracy checks).
fn balanced_qz(a: &rotorfrm::analysis::Analysis, coupling_tol: f64) -> Vec<c64> {
    let mut qz: Vec<c64> = vec![];
    for b in a.solved.blocks(coupling_tol, &[]) {
        let (pa, pe) = b.system.descriptor();
        let (dr, dc) = pa.ruiz(&pe, 8);
        let (ab, eb) = (
            pa.scaled(&dr, &dc).to_dense(),
            pe.scaled(&dr, &dc).to_dense(),
        );
        let n = ab.nrows();
        let ac = faer::Mat::<c64>::from_fn(n, n, |i, j| c64::new(ab[(i, j)], 0.0));
        let ec = faer::Mat::<c64>::from_fn(n, n, |i, j| c64::new(eb[(i, j)], 0.0));
        let g = ac.generalized_eigen(&ec).unwrap();
        qz.extend(
            (0..n)
                .filter(|&k| g.S_b()[k].norm() > 1e-12 * g.S_a()[k].norm())
                .map(|k| g.S_a()[k] / g.S_b()[k]),
        );
    }
    qz
}
