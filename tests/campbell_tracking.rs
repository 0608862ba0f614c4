//! Campbell tracking does not fragment: degenerate clusters (an isotropic rotor's
//! backward / forward whirl pair in the rotating frame, returned by the solver in an
//! arbitrary basis) are compared per subspace, so every mode keeps one line over the
//! sweep (issue 15 item 4).

use rotorfrm::analysis::AnalysisOptions;
use rotorfrm::results::campbell::Campbell;
use rotorfrm::run::study::run_file;
use rotorfrm::run::PointOutputs;
use std::path::PathBuf;

fn campbells(file: &str) -> Vec<Campbell> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(file);
    let outputs = PointOutputs {
        modes: true,
        quiet: true,
        ..PointOutputs::default()
    };
    run_file(&path, &AnalysisOptions::default(), outputs)
        .unwrap()
        .campbell
}

/// Points present, names along the line, and the weakest link MAC.
fn describe(c: &Campbell) {
    for l in &c.lines {
        let occ: String = l
            .points
            .iter()
            .map(|p| if p.is_some() { 'x' } else { '.' })
            .collect();
        let weakest = l
            .points
            .iter()
            .flatten()
            .filter_map(|p| p.mac)
            .fold(1.0, f64::min);
        println!(
            "{}: line {:2} {:24} {occ} weakest MAC {weakest:.4}",
            c.subcase, l.mode, l.name
        );
    }
}

/// The NREL 5-MW example (Krylov–Schur with `[modes] count = 12`: the lowest modes
/// per speed from the sparse solver). Before the subspace MAC the generator-free
/// case gave 10 lines for its three free-rotation-path modes; now each computed mode
/// is one line over the whole sweep.
#[test]
fn nrel5mw_example_gives_one_line_per_mode() {
    let cs = campbells("studies/examples/nrel5mw_campbell.toml");
    assert_eq!(cs.len(), 2);
    for c in &cs {
        describe(c);
        let np = c.rotor_speed_rpm.len();
        // the modes the solver returned at each point (lines present there)
        let per_point: Vec<usize> = (0..np)
            .map(|k| c.lines.iter().filter(|l| l.points[k].is_some()).count())
            .collect();
        // a line never restarts: present on one contiguous stretch
        for l in &c.lines {
            let first = l.points.iter().position(|p| p.is_some()).unwrap();
            let last = l.points.iter().rposition(|p| p.is_some()).unwrap();
            assert!(
                l.points[first..=last].iter().all(|p| p.is_some()),
                "{}: line {} has a gap",
                c.subcase,
                l.mode
            );
            for p in l.points[first + 1..=last].iter().flatten() {
                assert!(p.mac.unwrap() > 0.9, "{}: weak link {:?}", c.subcase, p.mac);
            }
        }
        // 12 modes asked for: the first and second flap and edge families (BW, FW,
        // collective) and the drivetrain where it is a rotor mode, at least 10
        // lines, no more than the solver returned at a point (+1: at 0 rpm the
        // solver returns one vector of a degenerate pair)
        let most = *per_point.iter().max().unwrap();
        assert!(
            c.lines.len() >= 10,
            "{}: {} lines",
            c.subcase,
            c.lines.len()
        );
        assert!(
            c.lines.len() <= most + 1,
            "{}: {} lines",
            c.subcase,
            c.lines.len()
        );
        let whole = c
            .lines
            .iter()
            .filter(|l| l.points[1..].iter().all(|p| p.is_some()))
            .count();
        assert!(whole >= 10, "{}: {whole} lines over the sweep", c.subcase);
        // names kept from 1 rpm on (pairs are canonicalized to pure harmonics)
        for l in &c.lines {
            for p in l.points[1..].iter().flatten() {
                assert_eq!(p.name, l.name, "{}: line {}", c.subcase, l.mode);
            }
        }
    }
}

/// The 4-bladed example: 19 modes in the window, each one line over the whole sweep.
#[test]
fn four_blade_example_lines_run_through_the_sweep() {
    let cs = campbells("studies/examples/campbell_4_blades.toml");
    let c = &cs[0];
    describe(c);
    for l in &c.lines {
        assert!(
            l.points.iter().all(|p| p.is_some()),
            "line {} has a gap",
            l.mode
        );
        for p in l.points.iter().flatten() {
            assert_eq!(p.name, l.name, "line {} changes its name", l.mode);
        }
    }
    let in_window = c.lines.len();
    assert!(in_window <= 20, "{in_window} lines");
}
