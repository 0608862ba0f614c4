//! ElastoDyn's degree-of-freedom switches applied by a rotor-level import
//! (`src/import/elastodyn_dofs.rs`): on edited copies of the vendored NREL 5-MW deck,
//! `DrTrDOF False` gives the rigid-drivetrain spectrum, which is the limit of the
//! flexible one as the shaft spring grows, `GenDOF False` the braked
//! one; switches the model cannot honour are refused naming the deck's line, and
//! the study's `elastodyn_dofs` overrides them.

#[path = "common/import.rs"]
mod import;

use faer::c64;
use import::{edited_copy, line_of, replace_line};
use rotorfrm::analysis::{analyze, AnalysisOptions};
use rotorfrm::eigen::sparse::Solver;
use rotorfrm::linearize::{Formulation, Include};
use rotorfrm::model::drivetrain::Drivetrain;
use rotorfrm::model::rotor::{build_rotor, RootFreedom, RotorParams};
use rotorfrm::study::description::StudySpec;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

const MAIN: &str = "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat";
const BLADE: &str = "NRELOffshrBsline5MW_Blade.dat";
/// The deck's DTTorSpr [N·m/rad] and DTTorDmp [N·m·s/rad].
const K: f64 = 867_637_000.0;
const C: f64 = 6_215_000.0;

/// A copy of the NREL 5-MW deck with the main file's `switch` line set to `value`.
fn deck(tag: &str, edits: &[(&str, &str)]) -> PathBuf {
    edited_copy("nrel-5mw", &[MAIN, BLADE], tag, |n, mut t| {
        if n == MAIN {
            for (switch, value) in edits {
                let with = format!("{value:<13} {switch:<11} - edited by tests/elastodyn_dofs.rs");
                t = replace_line(&t, &format!(" {switch} "), &with);
            }
        }
        t
    })
}

/// A study of the deck in `dir` with extra `[model]` lines.
fn study(dir: &Path, extra: &str) -> String {
    format!(
        "title = \"switches\"\n[model]\nkind = \"rotor\"\nelastodyn = \"{}\"\nblade = {{ elements = 4, torsion_axial = \"pybmodes\" }}\nspeed_rpm = 0.0\n{extra}\n[[case]]\nsubcase = \"a\"\n",
        dir.join(MAIN).display()
    )
}

fn params(text: &str) -> RotorParams {
    let spec = StudySpec::parse(text, "switches.toml").unwrap_or_else(|e| panic!("{e}"));
    spec.case_model(0)
        .unwrap_or_else(|e| panic!("{e}"))
        .rotor_params()
        .unwrap()
        .unwrap()
}

fn err(text: &str) -> String {
    match StudySpec::parse(text, "switches.toml").and_then(|s| s.case_model(0).map(|_| ())) {
        Ok(()) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// The eigenvalues in the upper half plane above 0.01 rad/s, sorted by |λ|, and the
/// free-rotation pair (consistent formulation, Krylov–Schur).
fn spectrum(p: &RotorParams) -> (Vec<c64>, Vec<c64>) {
    let m = build_rotor(p).unwrap();
    let mut o = AnalysisOptions {
        solver: Solver::KrylovSchur,
        ..AnalysisOptions::default()
    };
    o.krylov.extra = 8;
    o.linearize.formulation = Formulation::Consistent;
    let a = analyze(&m, &Include::ALL_PAPER, &o).unwrap();
    let ev = a
        .spectrum
        .eigenvalues
        .iter()
        .copied()
        .filter(|z| z.im > 0.01)
        .collect();
    (ev, a.free_rotation)
}

fn nearest(set: &[c64], z: c64) -> f64 {
    set.iter()
        .map(|x| (x - z).norm())
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn the_vendored_deck_keeps_its_flexible_shaft_and_free_generator() {
    let dir = deck("dofs-vendored", &[]);
    let d = params(&study(&dir, "")).drivetrain.unwrap();
    assert_eq!(
        (d.shaft_stiffness, d.shaft_damping, d.brake),
        (Some(K), C, false)
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn rigid_drivetrain_is_the_stiff_spring_limit() {
    let dir = deck("dofs-rigid", &[("DrTrDOF", "False")]);
    let p = params(&study(&dir, ""));
    let d = p.drivetrain.unwrap();
    assert_eq!(
        (d.shaft_stiffness, d.shaft_damping, d.brake),
        (None, 0.0, false)
    );
    // the override puts the deck's spring back
    let back = params(&study(&dir, "elastodyn_dofs = { DrTrDOF = true }"));
    assert_eq!(back.drivetrain.unwrap().shaft_stiffness, Some(K));

    let (rigid, fr) = spectrum(&p);
    // the free generator turns with the rotor: the free rotation pair stays a zero
    assert!(fr.iter().all(|z| z.norm() < 1e-9), "{fr:?}");
    let low: Vec<c64> = rigid.iter().copied().take(4).collect();
    assert!(low.len() >= 3, "{rigid:?}");
    let mut errors = vec![];
    for scale in [1e2, 1e4] {
        let stiff = RotorParams {
            drivetrain: Some(Drivetrain {
                shaft_stiffness: Some(K * scale),
                shaft_damping: C,
                ..d
            }),
            ..p.clone()
        };
        let (flex, _) = spectrum(&stiff);
        let e = low
            .iter()
            .map(|z| nearest(&flex, *z) / z.norm())
            .fold(0.0, f64::max);
        println!(
            "DTTorSpr × {scale:.0e}: largest relative distance of the lowest rigid-shaft modes {e:.3e}"
        );
        errors.push(e);
    }
    println!(
        "rigid shaft, 0 rpm, lowest modes [Hz]: {:?}",
        low.iter().map(|z| z.im / (2.0 * PI)).collect::<Vec<_>>()
    );
    // measured: 1.3e-5 at k × 1e2, 1.3e-9 at k × 1e4 (second order in 1/k)
    assert!(errors[1] < 1e-4, "{errors:?}");
    assert!(errors[1] < errors[0] / 20.0, "{errors:?}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn held_generator_is_the_braked_rotor() {
    let dir = deck("dofs-braked", &[("GenDOF", "False")]);
    let p = params(&study(&dir, ""));
    let d = p.drivetrain.unwrap();
    assert_eq!(
        d,
        Drivetrain {
            shaft_stiffness: Some(K),
            shaft_damping: C,
            gearbox_ratio: 97.0,
            generator_inertia: 534.116,
            brake: true,
        }
    );
    // the same model as the vendored deck with the study's brake
    let vendored = deck("dofs-braked-vendored", &[]);
    let q = params(&study(&vendored, "drivetrain = { brake = true }"));
    assert_eq!(p, q);
    // the study's own field wins over the switch
    assert!(
        !params(&study(&dir, "drivetrain = { brake = false }"))
            .drivetrain
            .unwrap()
            .brake
    );
    // the free rotation pair is now the drivetrain torsion mode against the held
    // generator (0.619 Hz with 30 elements, tests/nrel5mw_drivetrain.rs)
    let (_, fr) = spectrum(&p);
    let f = fr.iter().map(|z| z.im.abs()).fold(0.0, f64::max) / (2.0 * PI);
    println!("GenDOF False, 0 rpm, 4 elements: drivetrain torsion {f:.4} Hz");
    assert!(f > 0.5 && f < 0.75, "{fr:?}");
    // rigid shaft and held generator: the hub is locked, no free rotation mode
    let both = deck("dofs-locked", &[("GenDOF", "False"), ("DrTrDOF", "False")]);
    let p = params(&study(&both, ""));
    let d = p.drivetrain.unwrap();
    assert!(d.brake && d.shaft_stiffness.is_none());
    let (_, fr) = spectrum(&p);
    assert!(fr.is_empty(), "{fr:?}");
    assert_eq!(p.root, RootFreedom::XAxis); // the brake locks it in the model builder
    for d in [dir, vendored, both] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn unmodelled_switches_are_refused_naming_the_decks_line() {
    let dir = deck("dofs-refused", &[("PitchDOF", "True")]);
    let main = dir.join(MAIN);
    let line = line_of(&main, " PitchDOF ");
    assert_eq!(
        err(&study(&dir, "")),
        format!(
            "model.elastodyn: cannot apply the deck's degree-of-freedom switches: {}:{line}: field `PitchDOF`: True: a blade pitch degree of freedom (pitch-actuator spring and damper) is not modelled: the blades are held at BlPitch; set PitchDOF False (or override it here: `elastodyn_dofs = {{ PitchDOF = false }}`)",
            main.display()
        )
    );
    // overridden, the deck is accepted
    params(&study(&dir, "elastodyn_dofs = { PitchDOF = false }"));
    // a flexible shaft without spring
    let nospring = edited_copy("nrel-5mw", &[MAIN, BLADE], "dofs-nospring", |n, t| {
        if n == MAIN {
            replace_line(&t, " DTTorSpr ", "0.0           DTTorSpr    - edited")
        } else {
            t
        }
    });
    let m = err(&study(&nospring, ""));
    assert!(
        m.contains(":13: field `DrTrDOF`: True: a flexible drivetrain with DTTorSpr = 0"),
        "{m}"
    );
    let p = params(&study(&nospring, "elastodyn_dofs = { drtrdof = false }"));
    assert_eq!(p.drivetrain.unwrap().shaft_stiffness, None);
    for d in [dir, nospring] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn bad_overrides_name_the_study_field() {
    let dir = deck("dofs-bad-overrides", &[]);
    assert_eq!(
        err(&study(&dir, "elastodyn_dofs = { GenDof = 0 }")),
        "model.elastodyn_dofs.GenDof: must be true or false, got 0"
    );
    let m = err(&study(&dir, "elastodyn_dofs = { BrakeDOF = true }"));
    assert!(
        m.starts_with("model.elastodyn_dofs.BrakeDOF: unknown ElastoDyn switch; give one of FlapDOF1, FlapDOF2, EdgeDOF, PitchDOF, TeetDOF, DrTrDOF, GenDOF,"),
        "{m}"
    );
    assert_eq!(
        err(&study(&dir, "elastodyn_dofs = { PitchDOF = true }")),
        "model.elastodyn_dofs.PitchDOF: PitchDOF = true: a blade pitch degree of freedom (pitch-actuator spring and damper) is not modelled: the blades are held at BlPitch; set PitchDOF False"
    );
    // without a rotor-level ElastoDyn deck
    let text = "title = \"t\"\n[model]\nkind = \"rotor\"\nblades = 3\nhub = { mass = 1.0 }\nbearing = { mass = 1.0 }\nbearing_radius = 1.0\nroot = \"x-axis\"\nspeed = 1.0\nelastodyn_dofs = { GenDOF = false }\n[[case]]\nsubcase = \"a\"\n";
    assert_eq!(
        err(text),
        "model.elastodyn_dofs: applies to a rotor imported from an ElastoDyn main file (`elastodyn = \"…_ElastoDyn.dat\"` in this table)"
    );
    // a case may override a switch
    let text = study(&dir, "").replace(
        "subcase = \"a\"\n",
        "subcase = \"a\"\n[[case]]\nsubcase = \"held\"\nmodel = { elastodyn_dofs = { GenDOF = false } }\n",
    );
    let spec = StudySpec::parse(&text, "switches.toml").unwrap();
    let held = spec.case_model(1).unwrap().rotor_params().unwrap().unwrap();
    assert!(held.drivetrain.unwrap().brake);
    let _ = std::fs::remove_dir_all(dir);
}
