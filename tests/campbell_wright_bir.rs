//! The Wright/Bir rotating uniform cantilever as a tracked Campbell sweep: the study
//! file `studies/validation/wright_bir.toml` (nondimensional speed 0 … 12, locked
//! hub, hub radius 0, 80 elements), its flap lines named and kept over the sweep, and
//! every tabulated value within 0.1 % (issue 15 item 8). The point values at a finer
//! mesh are in `rotating_cantilever_wright_bir.rs`; the comparison table printed here
//! is the one in `studies/validation/README.md`.
//!
//! Reference: A. D. Wright, C. E. Smith, R. W. Thresher, J. L. C. Wang, "Vibration
//! modes of centrifugally stiffened beams", J. Appl. Mech. 49 (1982) 197–202, as
//! tabulated by G. S. Bir, AIAA 2009-1035 (2009), Table 3a. The rows at Ω̄ = 0, 6, 12
//! are those quoted in issue 15; the other rows are the published values as recalled
//! (no stored copy of the table was found in this session) and each is checked here
//! against the independent shooting solution of the same differential equation
//! (`tests/rotating_beam`) to its printed digits, so a mistyped value fails.

mod rotating_beam;

use rotating_beam::RotatingBeam;
use rotorfrm::analysis::AnalysisOptions;
use rotorfrm::run::study::run_file;
use rotorfrm::run::PointOutputs;
use std::path::PathBuf;

/// Ω̄ and the first three nondimensional flap frequencies ω̄ = ω√(ρAL⁴/EI).
const TABLE: [(f64, [f64; 3]); 13] = [
    (0.0, [3.5160, 22.0345, 61.6972]),
    (1.0, [3.6816, 22.1810, 61.8418]),
    (2.0, [4.1373, 22.6149, 62.2732]),
    (3.0, [4.7973, 23.3203, 62.9850]),
    (4.0, [5.5850, 24.2734, 63.9668]),
    (5.0, [6.4495, 25.4461, 65.2050]),
    (6.0, [7.3604, 26.8091, 66.6840]),
    (7.0, [8.2996, 28.3341, 68.3860]),
    (8.0, [9.2568, 29.9954, 70.2930]),
    (9.0, [10.2257, 31.7705, 72.3867]),
    (10.0, [11.2023, 33.6404, 74.6493]),
    (11.0, [12.1843, 35.5890, 77.0638]),
    (12.0, [13.1702, 37.6031, 79.6145]),
];

#[test]
fn table_rows_agree_with_the_shooting_solution() {
    for (speed, want) in TABLE {
        let got = RotatingBeam::uniform(speed).frequencies(3);
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() <= 1e-4 * w, "Ω̄ = {speed}: {g} vs table {w}");
        }
    }
}

#[test]
fn wright_bir_campbell_sweep_is_tracked_named_and_within_0_1_percent() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("studies/validation/wright_bir.toml");
    let outputs = PointOutputs {
        modes: true,
        quiet: true,
        ..PointOutputs::default()
    };
    let run = run_file(&path, &AnalysisOptions::default(), outputs).unwrap();
    // every point analysed (the free-rotation root locus of a sweep has nothing
    // to follow on a locked hub: that curve is the only thing reported missing)
    assert_eq!(run.runs.len(), TABLE.len());
    assert!(run.failed.iter().all(|f| f.row.is_none()), "a row failed");
    let c = &run.campbell[0];
    let two_pi = 2.0 * std::f64::consts::PI;
    let speeds: Vec<f64> = c
        .rotor_speed_rpm
        .iter()
        .map(|r| r * two_pi / 60.0)
        .collect();
    assert_eq!(speeds.len(), TABLE.len());
    println!("| Ω̄ | mode | rotorfrm | Wright/Bir | rel. difference |");
    println!("|---|---|---|---|---|");
    let mut worst: f64 = 0.0;
    for (k, order) in ["1st", "2nd", "3rd"].iter().enumerate() {
        // the three-fold mode of a locked hub: its collective and cyclic lines
        let lines: Vec<_> = c
            .lines
            .iter()
            .filter(|l| l.name.starts_with(order) && l.name.ends_with("flap"))
            .collect();
        assert_eq!(lines.len(), 3, "{order} flap: {} lines", lines.len());
        for l in &lines {
            assert!(l.points.iter().all(|p| p.is_some()), "{} has a gap", l.name);
            for (i, p) in l.points.iter().enumerate() {
                let p = p.as_ref().unwrap();
                assert_eq!(
                    p.name, l.name,
                    "line {} renamed at Ω̄ = {}",
                    l.mode, speeds[i]
                );
                assert!((speeds[i] - TABLE[i].0).abs() < 1e-9);
                let want = TABLE[i].1[k];
                let got = two_pi * p.frequency_hz;
                let e = (got - want).abs() / want;
                worst = worst.max(e);
                assert!(
                    e < 1e-3,
                    "{} at Ω̄ = {}: {got} vs {want}",
                    l.name,
                    TABLE[i].0
                );
            }
        }
        let l = lines
            .iter()
            .find(|l| l.name.contains("collective"))
            .unwrap();
        for (i, p) in l.points.iter().enumerate() {
            let got = two_pi * p.as_ref().unwrap().frequency_hz;
            let want = TABLE[i].1[k];
            println!(
                "| {} | {} flap | {got:.4} | {want:.4} | {:+.2e} |",
                TABLE[i].0,
                order,
                (got - want) / want
            );
        }
    }
    println!(
        "largest relative difference {worst:.2e}; {} midpoints analysed",
        c.refinements
    );
}
