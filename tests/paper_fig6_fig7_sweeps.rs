//! Paper Figs. 6–7: parameter sweeps of the free rotation pair (all four terms,
//! follower loads, free about X).
//!
//! Goal: with K_g on the unstretched length (the paper's choice) the pair crosses
//! zero (real → imaginary) within 3 % of the paper's ≈290 rpm; with K_g on the current
//! length it stays real to 600 rpm (verified-facts: ±0.6707 at 290 rpm); at ω = π the
//! real part grows linearly with the follower amplitude (slope ≈ 0.76 1/s, R² ≈ 1).
//! Source: paper Sec. 3.3 "Parameter Sweeping Analysis"; verified-facts.

mod common;
use rotorfrm::analysis::speed_mode;
use rotorfrm::analysis::sweep::lambda_squared;
use rotorfrm::analysis::{balance_hub_torque, AnalysisOptions};
use rotorfrm::eigen::sparse::Solver;
use rotorfrm::results::{SweepResult, SweepVariant};
use rotorfrm::run::{study::run, PointOutputs};
use rotorfrm::study::build::{build_model, options_for_case};
use rotorfrm::study::description::StudySpec;

fn spec(file: &str) -> StudySpec {
    common::study(file)
}

/// The sweep's curves, one per case, as `study FILE` computes them.
fn run_sweep(s: &StudySpec, base: &AnalysisOptions) -> Vec<SweepResult> {
    run(s.clone(), "sweep", base, PointOutputs::default())
        .unwrap()
        .curves
}

#[test]
fn speed_sweep_crossing_exists_only_with_the_unstretched_length() {
    let s = spec("figure6_speed_sweep.toml");
    assert!(s.sweep.as_ref().unwrap().count >= 121);
    // Krylov–Schur, as the report: the dense path resolves the small consistent
    // speed-mode pole only to ~5e-10 absolute
    let base = AnalysisOptions {
        solver: Solver::KrylovSchur,
        ..AnalysisOptions::default()
    };
    let r = run_sweep(&s, &base);
    let paper = r
        .iter()
        .find(|x| x.variant == SweepVariant::Reference)
        .unwrap();
    let current = r
        .iter()
        .find(|x| x.variant == SweepVariant::Current)
        .unwrap();
    let x = paper.crossing.expect("crossing with the paper's K_g");
    assert!((x - 290.0).abs() < 0.03 * 290.0, "crossing at {x} rpm");
    assert!(current.crossing.is_none());
    // λ² changes sign once for the paper variant; stays positive (real pair) for the other
    let f: Vec<f64> = paper
        .eigenvalues
        .iter()
        .map(|p| lambda_squared(&[common::c(&p[0].0), common::c(&p[1].0)]))
        .collect();
    assert!(f[0] > 0.0 && *f.last().unwrap() < 0.0);
    let g: Vec<f64> = current
        .eigenvalues
        .iter()
        .map(|p| lambda_squared(&[common::c(&p[0].0), common::c(&p[1].0)]))
        .collect();
    assert!(g.iter().all(|v| *v > 0.0));
    let at290 = current
        .values
        .iter()
        .position(|v| (*v - 290.0).abs() < 1e-9)
        .unwrap();
    assert!(
        (g[at290].sqrt() - 0.6707).abs() < 0.01 * 0.6707,
        "{}",
        g[at290].sqrt()
    );
    // the consistent, balanced curve: one zero (the deflated rotor angle) at every
    // speed, and the physical speed-mode pole Q_Ω/(H_Ω − Q_Ω̇), checked against
    // that closed form at three speeds
    let consistent = r
        .iter()
        .find(|x| x.variant == SweepVariant::Consistent)
        .unwrap();
    assert!(consistent.crossing.is_none());
    for (v, p) in consistent.values.iter().zip(&consistent.eigenvalues) {
        let m: Vec<f64> = p.iter().map(|z| z.0[0].hypot(z.0[1])).collect();
        assert!(m[0].min(m[1]) <= 1e-9, "{v} rpm: {p:?}");
    }
    let ci = r
        .iter()
        .position(|x| x.variant == SweepVariant::Consistent)
        .unwrap();
    let o = options_for_case(&s, ci, &base);
    for rpm in [150.0, 300.0, 600.0] {
        let i = consistent
            .values
            .iter()
            .position(|v| (*v - rpm).abs() < 1e-9)
            .unwrap();
        let p = &consistent.eigenvalues[i];
        let pole = if p[0].0[0].abs() > p[1].0[0].abs() {
            p[0].0[0]
        } else {
            p[1].0[0]
        };
        let (balanced, _, _) = balance_hub_torque(
            &build_model(&s.case_model_at(ci, Some(rpm)).unwrap()).unwrap(),
            &o,
        )
        .unwrap();
        let sm = speed_mode(&balanced, &o).unwrap();
        println!(
            "{rpm} rpm: pole {pole:.9e}, closed form {:.9e} (rel {:.1e})",
            sm.pole,
            (pole - sm.pole).abs() / sm.pole.abs()
        );
        // measured 2.5e-11 … 9.8e-11 relative (Krylov–Schur pole against the closed
        // form from quasi-static snapshots)
        assert!(
            (pole - sm.pole).abs() < 1e-6 * sm.pole.abs(),
            "{rpm} rpm: {pole} vs {}",
            sm.pole
        );
    }
}

#[test]
fn force_sweep_real_part_is_linear_in_the_amplitude() {
    let s = spec("figure7_force_sweep.toml");
    assert!(s.sweep.as_ref().unwrap().count >= 51);
    let r = run_sweep(&s, &AnalysisOptions::default());
    let (slope, r2) = (r[0].slope.unwrap(), r[0].r_squared.unwrap());
    assert!((slope - 0.7598).abs() < 0.01 * 0.7598, "slope {slope}");
    assert!(r2 > 0.9999, "R² {r2}");
    let last = &r[0].eigenvalues.last().unwrap()[0].0;
    assert!((last[0].abs() - 0.7598).abs() < 1e-3, "{last:?}");
}
