//! Krylov–Schur (sparse shift-and-invert, `Solver::KrylovSchur`) against the dense
//! path on every paper case (studies/table2..6), run through the same pipeline.
//!
//! Sketch: for each case, `analyze` with the dense solver and with Krylov–Schur; a
//! second Krylov–Schur run with another shift and no balancing; the ω = 0 cases,
//! whose spectrum is exactly ± symmetric (no gyroscopic term), also give a
//! symmetry check.
//!
//! Goals, per free rotation eigenvalue:
//! * simple values (|λ| > 1e-2): Krylov–Schur is accurate to 1e-8 relative — two
//!   independent runs (σ = 0.05 balanced, σ = 0.3 unbalanced) agree to 1e-8·|λ|,
//!   the ± pairs at ω = 0 cancel to 1e-8·|λ|, and both lie within the reported
//!   attainable accuracy of each other;
//! * Krylov–Schur vs the dense path: the dense deflated path (reduced state matrix
//!   `M_r⁻¹K_r`) is the less accurate one (its ± pairs at ω = 0 are asymmetric by
//!   up to 1e-7, its near-zero values reach 17·√(ε‖A‖/‖E‖), ~15× Krylov–Schur's).
//!   It behaves like a solver whose defective pair is determined to
//!   `~17·√(ε‖A‖/‖E‖)`, i.e. `|δλ| ≈ δμ/|λ|` with `δμ ≈ (17·√(ε‖A‖/‖E‖))²` for
//!   the values born from the pair: measured up to 7e-7 relative at |λ| ≈ 0.3 and
//!   0.16 % at |λ| = 7.2e-3. Agreement is asserted to `1e-8·|λ| + δμ/|λ|` with
//!   δμ = (40·√(ε‖A‖/‖E‖))²; 1e-8 relative is not attainable against the dense
//!   path;
//! * near-zero (Jordan-limited) values, exact value 0: |λ| ≤ 10·√(ε‖A‖/‖E‖)
//!   (measured: ≤ 1.7×), or — for the structurally exact Jordan blocks of the rigid
//!   cases, where the Ritz values are limited by the solver tolerance — within
//!   twice the reported attainable accuracy; the dense path, whose own error there
//!   is ~15× larger, agrees to the studies' zero tolerance 0.02.
//!
//! Table 1 (free rigid body: 12 wanted values of a 12 × 12 pencil) is too small for
//! Krylov–Schur; the pipeline falls back to the dense solver, checked last.

mod common;
use common::*;
use faer::c64;
use rotorfrm::analysis::{analyze, Analysis, AnalysisOptions};
use rotorfrm::eigen::sparse::Solver;
use rotorfrm::study::build::build_model;
use rotorfrm::study::description::{include_of, ModelSpec};

struct Runs {
    dense: Analysis,
    ks: Analysis,
    ks2: Analysis,
    speed: f64,
}

fn runs(file: &str, i: usize) -> Runs {
    let s = study(file);
    let spec = s.case_model(i).unwrap();
    let speed = match &spec {
        ModelSpec::RigidBody(b) => b.spin.iter().map(|w| w.abs()).fold(0.0, f64::max),
        ModelSpec::Rotor(_) => spec.speed_rad_s().unwrap().abs(),
    };
    let model = build_model(&spec).unwrap();
    let include = include_of(&s.cases[i].include);
    let mut o = AnalysisOptions::default();
    o.linearize.kg_length = s.kg_length;
    let dense = analyze(&model, &include, &o).unwrap();
    o.solver = Solver::KrylovSchur;
    let ks = analyze(&model, &include, &o).unwrap();
    o.krylov.shift = 0.3;
    o.krylov.balance = false;
    let ks2 = analyze(&model, &include, &o).unwrap();
    Runs {
        dense,
        ks,
        ks2,
        speed,
    }
}

/// Index of the value of `b` nearest to `x` among those not used yet.
fn nearest(b: &[c64], used: &mut [bool], x: c64) -> usize {
    let k = (0..b.len())
        .filter(|&j| !used[j])
        .min_by(|&p, &q| (b[p] - x).norm().total_cmp(&(b[q] - x).norm()))
        .unwrap();
    used[k] = true;
    k
}

fn check_study(file: &str) {
    let s = study(file);
    let mut fails = vec![];
    let mut worst_dense = 0.0_f64;
    let mut worst_ks = 0.0_f64;
    let mut worst_zero = 0.0_f64;
    for i in 0..s.cases.len() {
        let r = runs(file, i);
        let k = r.ks.krylov.as_ref().expect("Krylov-Schur path used");
        let k2 = r.ks2.krylov.as_ref().expect("Krylov-Schur path used");
        let label = format!("{file} case {i} {:?} ω={}", s.cases[i].include, r.speed);
        assert_eq!(k.eigenvalues, r.ks.free_rotation, "{label}");
        assert_eq!(r.ks.free_rotation.len(), r.dense.free_rotation.len());
        assert_eq!(r.ks.spectrum.finite_count, r.dense.spectrum.finite_count);
        assert_eq!(
            r.ks.spectrum.infinite_count,
            r.dense.spectrum.infinite_count
        );
        assert!(
            k.separation > k.eigenvalues.last().unwrap().norm(),
            "{label}"
        );
        let mut used_d = vec![false; k.eigenvalues.len()];
        let mut used_2 = vec![false; k.eigenvalues.len()];
        for (j, &l) in k.eigenvalues.iter().enumerate() {
            let att = k.attainable_accuracy[j];
            let d = r.dense.free_rotation[nearest(&r.dense.free_rotation, &mut used_d, l)];
            let j2 = nearest(&k2.eigenvalues, &mut used_2, l);
            let l2 = k2.eigenvalues[j2];
            let att2 = k2.attainable_accuracy[j2];
            let (e_d, e_2) = ((l - d).norm(), (l - l2).norm());
            eprintln!(
                "{label}: KS {l:.10e} (att {att:.1e}{}) | σ=0.3 unbalanced {:.1e} | dense {:.1e}",
                if k.jordan_limited[j] {
                    ", Jordan-limited"
                } else {
                    ""
                },
                e_2,
                e_d
            );
            if k.residuals[j] > 1e-10 {
                fails.push(format!("{label}: residual {:e}", k.residuals[j]));
            }
            if !k.jordan_limited[j] {
                // simple: refined value, accurate to its componentwise condition
                let rel = if l.norm() > 1e-2 { 1e-8 } else { 0.0 };
                if l.norm() > 1e-2 {
                    worst_dense = worst_dense.max(e_d / l.norm());
                    worst_ks = worst_ks.max(e_2 / l.norm());
                }
                if e_2 > (rel * l.norm()).max(att + att2) {
                    fails.push(format!("{label}: KS runs differ {e_2:e} at {l}"));
                }
                // the dense path's own error: that of a solver whose defective pair
                // is determined to ~17·√(ε‖A‖/‖E‖) (measured on the Ri-only cases),
                // δλ ≈ δμ/|λ|; tolerance with δμ = (40·√(ε‖A‖/‖E‖))²
                let dmu_dense = (40.0 * k.jordan_accuracy).powi(2);
                if e_d > 1e-8 * l.norm() + dmu_dense / l.norm() + 10.0 * att {
                    fails.push(format!("{label}: KS {l} vs dense {d}: {e_d:e}"));
                }
                if l.norm() > 1e-2 && att > 1e-7 * l.norm() {
                    fails.push(format!("{label}: attainable accuracy {att:e} at {l}"));
                }
            } else {
                // near the double zero: consistent with it, within the documented bound
                let jb = k.jordan_accuracy;
                worst_zero = worst_zero.max(l.norm() / jb);
                // exactly defective (structural) zeros of the rigid cases are
                // solver-limited (Ritz values of a Jordan block ~ √tol): covered by
                // the attainable accuracy, which includes κ‖r‖
                if l.norm() > (10.0 * jb).max(2.0 * att) || att > 1e-3 {
                    fails.push(format!(
                        "{label}: near-zero value {l} (√(ε‖A‖/‖E‖) = {jb:e}), attainable accuracy {att:e}"
                    ));
                }
                if e_d > 0.02 {
                    fails.push(format!("{label}: KS {l} vs dense {d}"));
                }
            }
        }
        // ω = 0: no gyroscopic term, the spectrum is exactly ± symmetric
        if r.speed == 0.0 {
            let v = &k.eigenvalues;
            let mut used = vec![false; v.len()];
            for j in 0..v.len() {
                if used[j] {
                    continue;
                }
                used[j] = true;
                let p = nearest(v, &mut used, -v[j]);
                let asym = (v[j] + v[p]).norm();
                if v[j].norm() > 1e-2 && !k.jordan_limited[j] && asym > 1e-8 * v[j].norm() {
                    fails.push(format!("{label}: ± pair {} {} asymmetric", v[j], v[p]));
                }
            }
        }
    }
    eprintln!(
        "{file}: worst relative |KS − dense| {worst_dense:.2e}, |KS − KS(σ=0.3)| {worst_ks:.2e}, \
         near-zero |λ|/√(ε‖A‖/‖E‖) {worst_zero:.2}"
    );
    assert!(fails.is_empty(), "{fails:#?}");
}

#[test]
fn table2_rigid_body_x_axis() {
    check_study("table2_rigid_body_x_axis.toml");
}

#[test]
fn table3_rigid_rotor() {
    check_study("table3_rigid_rotor.toml");
}

#[test]
fn table4_flexible_rotor() {
    check_study("table4_flexible_rotor.toml");
}

#[test]
fn table5_flexible_rotor_follower() {
    check_study("table5_flexible_rotor_follower.toml");
}

#[test]
fn table6_flexible_rotor_constant_direction() {
    check_study("table6_flexible_rotor_constant_direction.toml");
}

/// The free rigid body: 12 wanted values of a 12 × 12 pencil, too small for
/// Krylov–Schur; `analyze` falls back to the dense solver (`krylov == None`).
#[test]
fn table1_falls_back_to_dense() {
    let s = study("table1_rigid_body.toml");
    for i in 0..s.cases.len() {
        let spec = s.case_model(i).unwrap();
        let model = build_model(&spec).unwrap();
        let include = include_of(&s.cases[i].include);
        let mut o = AnalysisOptions::default();
        let dense = analyze(&model, &include, &o).unwrap();
        o.solver = Solver::KrylovSchur;
        let ks = analyze(&model, &include, &o).unwrap();
        assert!(ks.krylov.is_none());
        assert_eq!(dense.free_rotation, ks.free_rotation);
    }
}
