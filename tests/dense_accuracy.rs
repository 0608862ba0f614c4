//! Issue 13, "dense accuracy is not a bound": every eigenvalue of the dense path
//! (`Solver::Dense`, and `auto` for models ≤ 600 DOFs) comes with an accuracy
//! |δλ| [1/s] (`analysis::modes::accuracies`) that must hold against an
//! independent reference.
//!
//! Sketch: the locked-hub NREL 5-MW blade (`studies/examples/nrel5mw_blade.toml`,
//! 48 elements, EA = 10⁶·max EI: ‖A‖ = 6.3e16 against ‖E‖ = 1.4e7) solved densely at
//! 0 and 12.1 rpm, and a well-scaled 5-blade rotor (`rotor_5_blades.toml`). Before
//! the two-sided certificate (`eigen::dense::certify`) the blade's 1st flap value was
//! 2.3e-5·|λ| off while its accuracy claimed 2.3e-7·|λ|.
//!
//! References, independent of the dense path:
//!
//! * QZ of the Ruiz-balanced descriptor pencil, block by block, of the pencil and
//!   of the same pencil shifted by σ = 0.0137 + 0.0291i (faer's QZ was measured to
//!   be poor on the undamped, ±λ-symmetric spectra at rest); a value is compared
//!   with the nearest of both runs and their conjugates (the pencil is real; faer's
//!   complex QZ was seen to return one of a conjugate pair only). QZ is normwise
//!   backward stable on the balanced pencil only: its own error, measured as the
//!   spread between the two runs, reaches 2e-8·|λ| on the blade at rest (below
//!   1000 1/s) and 3e-9·|λ| at 12.1 rpm; the checks allow it `QZ_OWN_*`·|λ| on top
//!   of the accuracy.
//! * At rest (undamped, symmetric K and M): ω² by inverse iteration and the
//!   Rayleigh quotient xᵀKx / xᵀMx on the second-order pencil with the clamped DOFs
//!   removed (dense LU, no balancing): accurate to the componentwise condition,
//!   checked with no allowance.
//!
//! The values at or below the Jordan floor `10·√(ε‖A‖/‖E‖)` (none on the clamped
//! blade) are not checked, nor those above 1000 1/s (the stiff axial and torsion
//! values, where QZ's own normwise error, ~3e-8·|λ|, exceeds the certificate).

use faer::c64;
use faer::linalg::solvers::Solve;
use rotorfrm::analysis::{analyze, Analysis, AnalysisOptions};
use rotorfrm::eigen::sparse::Solver;
use rotorfrm::run::study::parse;
use rotorfrm::study::build::{build_model, options_for_case};
use rotorfrm::study::file::include_of;

/// QZ's own error allowed on top of the accuracy (relative to |λ|).
/// Measured at rest: 1.7e-8·|λ| at 156.47 1/s, where the symmetric reference agrees
/// with the dense value to 4.5e-12·|λ|.
const QZ_OWN_REST: f64 = 2e-8;
const QZ_OWN_SPINNING: f64 = 3e-9;

/// Values above this |λ| [1/s] are not compared with QZ.
const CHECKED_BELOW: f64 = 1000.0;

fn dense_analysis(file: &str, rpm: Option<f64>) -> (Analysis, f64) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    let spec = parse(
        &std::fs::read_to_string(&path).unwrap(),
        path.to_str().unwrap(),
    )
    .unwrap();
    let (ms, _) = spec.case_model_with_notes(0, rpm).unwrap();
    let model = build_model(&ms).unwrap();
    let mut o = options_for_case(&spec, 0, &AnalysisOptions::default());
    o.solver = Solver::Dense;
    o.modes = None;
    let a = analyze(&model, &include_of(&spec.cases[0].include), &o).unwrap();
    (a, o.coupling_tol)
}

/// Every finite eigenvalue of the solved system of `a`, block by block, by QZ on the
/// Ruiz-balanced descriptor pencil shifted by `sigma` (λ = μ + σ), with conjugates.
fn balanced_qz(a: &Analysis, coupling_tol: f64, sigma: c64) -> Vec<c64> {
    let mut qz: Vec<c64> = vec![];
    for b in a.solved.blocks(coupling_tol, &[]) {
        let (pa, pe) = b.system.descriptor();
        let (dr, dc) = pa.ruiz(&pe, 8);
        let (ab, eb) = (
            pa.scaled(&dr, &dc).to_dense(),
            pe.scaled(&dr, &dc).to_dense(),
        );
        let n = ab.nrows();
        let ac =
            faer::Mat::<c64>::from_fn(n, n, |i, j| c64::new(ab[(i, j)], 0.0) - sigma * eb[(i, j)]);
        let ec = faer::Mat::<c64>::from_fn(n, n, |i, j| c64::new(eb[(i, j)], 0.0));
        let g = ac.generalized_eigen(&ec).unwrap();
        qz.extend(
            (0..n)
                .filter(|&k| g.S_b()[k].norm() > 1e-12 * g.S_a()[k].norm())
                .map(|k| g.S_a()[k] / g.S_b()[k] + sigma),
        );
    }
    let conj: Vec<c64> = qz.iter().map(|z| z.conj()).collect();
    qz.extend(conj);
    qz
}

/// Checks every value of `a` in (floor, [`CHECKED_BELOW`]) against the balanced QZ
/// references: `|λ − λ_QZ| ≤ accuracy + qz_own·|λ|`; returns the ratios
/// accuracy / |λ − λ_QZ| and the number of values checked.
fn check_against_qz(a: &Analysis, coupling_tol: f64, qz_own: f64, what: &str) -> (Vec<f64>, usize) {
    let acc = rotorfrm::analysis::modes::accuracies(a);
    let s = &a.spectrum;
    let floor = 10.0 * (f64::EPSILON * s.norm_a / s.norm_e).sqrt();
    let mut qz = balanced_qz(a, coupling_tol, c64::new(0.0, 0.0));
    qz.extend(balanced_qz(a, coupling_tol, c64::new(0.0137, 0.0291)));
    let (mut ratios, mut checked) = (vec![], 0);
    for (i, l) in s.eigenvalues.iter().enumerate() {
        if !(l.norm() > floor && l.norm() < CHECKED_BELOW) {
            continue;
        }
        let near = qz
            .iter()
            .map(|q| (q - l).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(
            near <= acc[i] + qz_own * l.norm(),
            "{what}, value {i} = {l}: {:.2e}·|λ| from balanced QZ, reported accuracy {:.2e}·|λ|",
            near / l.norm(),
            acc[i] / l.norm()
        );
        if near > 0.0 {
            ratios.push(acc[i] / near);
        }
        checked += 1;
    }
    (ratios, checked)
}

fn summary(what: &str, mut ratios: Vec<f64>) {
    ratios.sort_by(f64::total_cmp);
    eprintln!(
        "{what}: {} values, accuracy / error: median {:.2e}, min {:.2e}, max {:.2e}",
        ratios.len(),
        ratios[ratios.len() / 2],
        ratios[0],
        ratios[ratios.len() - 1]
    );
}

/// The blade's flap and edge values are present: 1st flap, 1st edge, 2nd flap.
fn assert_low_modes(a: &Analysis, want: &[f64]) {
    for w in want {
        assert!(
            a.spectrum
                .eigenvalues
                .iter()
                .any(|l| (l.im - w).abs() < 1e-3 * w),
            "no value near {w}i in {:?}",
            &a.spectrum.eigenvalues[..8]
        );
    }
}

/// At rest: the lowest 12 frequencies ω against the symmetric second-order
/// reference (see the module docs), `|λ − iω_ref| ≤ accuracy`.
fn check_at_rest_symmetric(a: &Analysis) -> Vec<f64> {
    let so = &a.solved;
    let (k, m, c) = (
        so.stiffness.to_dense(),
        so.mass.to_dense(),
        so.cq.to_dense(),
    );
    let n = k.nrows();
    // the clamp: every constraint row is one unit column
    let clamped: Vec<usize> = (0..n)
        .filter(|&j| (0..c.nrows()).any(|i| c[(i, j)] != 0.0))
        .collect();
    assert_eq!(clamped.len(), c.nrows(), "a clamp: one DOF per row");
    let free: Vec<usize> = (0..n).filter(|j| !clamped.contains(j)).collect();
    let nf = free.len();
    let kf = faer::Mat::<f64>::from_fn(nf, nf, |i, j| k[(free[i], free[j])]);
    let mf = faer::Mat::<f64>::from_fn(nf, nf, |i, j| m[(free[i], free[j])]);
    let acc = rotorfrm::analysis::modes::accuracies(a);
    let mut ratios = vec![];
    let upper = a
        .spectrum
        .eigenvalues
        .iter()
        .enumerate()
        .filter(|(_, l)| l.im > 0.0);
    for (i, l) in upper.take(12) {
        let s = l.im * l.im * (1.0 + 1e-11);
        let lu =
            faer::Mat::<f64>::from_fn(nf, nf, |p, q| kf[(p, q)] - s * mf[(p, q)]).partial_piv_lu();
        let mut x = faer::Mat::<f64>::from_fn(nf, 1, |p, _| 1.0 + (p as f64 * 0.37).sin());
        for _ in 0..4 {
            x = lu.solve(&mf * &x);
            let nx = x.norm_l2();
            x *= faer::Scale(1.0 / nx);
        }
        let (kx, mx) = (&kf * &x, &mf * &x);
        let num: f64 = (0..nf).map(|p| x[(p, 0)] * kx[(p, 0)]).sum();
        let den: f64 = (0..nf).map(|p| x[(p, 0)] * mx[(p, 0)]).sum();
        let reference = c64::new(0.0, (num / den).sqrt());
        let err = (l - reference).norm();
        assert!(
            err <= acc[i],
            "at rest, value {i} = {l}: {:.2e}·|λ| from the symmetric reference {reference}, reported accuracy {:.2e}·|λ|",
            err / l.norm(),
            acc[i] / l.norm()
        );
        ratios.push(acc[i] / err.max(f64::MIN_POSITIVE));
    }
    ratios
}

#[test]
fn nrel5mw_blade_dense_accuracies_hold() {
    let file = "studies/examples/nrel5mw_blade.toml";
    let (a, tol) = dense_analysis(file, Some(0.0));
    assert_low_modes(&a, &[4.2518, 6.8220, 12.2401]);
    summary("blade at rest vs symmetric", check_at_rest_symmetric(&a));
    let (r, checked) = check_against_qz(&a, tol, QZ_OWN_REST, "blade at rest");
    assert!(checked >= 40, "{checked} values checked");
    summary("blade at rest vs QZ", r);
    let (a, tol) = dense_analysis(file, Some(12.1));
    assert_low_modes(&a, &[4.5758, 6.8778, 12.6117]);
    let (r, checked) = check_against_qz(&a, tol, QZ_OWN_SPINNING, "blade at 12.1 rpm");
    assert!(checked >= 40, "{checked} values checked");
    summary("blade at 12.1 rpm vs QZ", r);
}

/// A well-scaled rotor (5 blades of 5 elements, EA/EI ~ 500, free about X, 4 MBC
/// blocks) at 20 rpm.
#[test]
fn rotor_5_blades_dense_accuracies_hold() {
    let (a, tol) = dense_analysis("studies/examples/rotor_5_blades.toml", Some(20.0));
    assert!(a.blocks >= 2, "{} blocks", a.blocks);
    let (r, checked) = check_against_qz(&a, tol, QZ_OWN_SPINNING, "5-blade rotor");
    assert!(checked >= 50, "{checked} values checked");
    summary("5-blade rotor vs QZ", r);
}
