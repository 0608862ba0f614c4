//! Issue 13: the free-rotation Krylov–Schur solve on the hub block of the 1014-DOF
//! heavy repro at 12.6316 rpm stagnated at a residual of 1.013e-10 against a
//! tolerance of 1e-10, did 300 restarts × 6 solves (94 s CPU) and failed "could
//! not certify the 2 smallest eigenvalues". Stagnation is now judged after
//! `STALL_RESTARTS` restarts and the pairs accepted at the floor reached (at most
//! `STALL_ACCEPT`·tol), with the tolerance met in the result.

use faer::c64;
use rotorfrm::analysis::{analyze, AnalysisOptions};
use rotorfrm::eigen::sparse::lowest::LowestRequest;
use rotorfrm::eigen::sparse::{Solver, STALL_ACCEPT};
use rotorfrm::run::study::parse;
use rotorfrm::study::build::{build_model, options_for};
use rotorfrm::study::file::include_of;

#[test]
fn heavy_row_at_12_6316_rpm_is_accepted_at_its_floor_in_one_solve() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/repros/heavy_stall_12p6316rpm.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let spec = parse(&text, "heavy_stall_12p6316rpm.toml").unwrap();
    let model = build_model(&spec.case_model(0).unwrap()).unwrap();
    let include = include_of(&spec.cases[0].include);
    let base = AnalysisOptions::default();
    // as the `study` binary runs it: Krylov–Schur with the lowest modes of its
    // mode limit (20 rows, widened to 34), the free rotation on the hub block
    let o = AnalysisOptions {
        solver: Solver::KrylovSchur,
        modes: Some(LowestRequest {
            count: Some(34),
            max_frequency_hz: None,
        }),
        ..options_for(&spec, &base)
    };
    let a = analyze(&model, &include, &o).unwrap();
    let k = a
        .krylov
        .as_ref()
        .expect("the Krylov–Schur path (1014 DOFs)");
    assert!(k.solves <= 2, "{} solves", k.solves);
    assert!(
        k.accepted_tolerance <= STALL_ACCEPT * o.krylov.tol,
        "accepted at {:e}",
        k.accepted_tolerance
    );
    // the free rotation pair against the dense path, within both accuracies
    let d = analyze(
        &model,
        &include,
        &AnalysisOptions {
            solver: Solver::Dense,
            ..o
        },
    )
    .unwrap();
    let dense_acc = d.spectrum.jordan_accuracy();
    for (l, acc) in a.free_rotation.iter().zip(&k.attainable_accuracy) {
        let near = d
            .free_rotation
            .iter()
            .map(|q: &c64| (q - l).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(
            near <= acc + dense_acc,
            "{l}: {near:e} from dense, {acc:e} + {dense_acc:e}"
        );
    }
}
