//! Issue 13, item "heavy sweep1000": the Campbell tracking of the heavy 4-blade
//! repro (`/work/shared/repros/reliability/stackoverflow_memgrowth_heavy_sweep1000.toml`:
//! 40 elements per blade, ~1 014 DOFs, Krylov–Schur lowest modes, 0 → 30 rpm),
//! reduced to 50 values. Its blade modes come in near-quadruplets (collective,
//! BW, FW, differential of 4 nearly uncoupled blades, values ~1e-9 … 1e-4 apart):
//! before the line groups of `modal::track` almost every step was "uncertain" (76
//! midpoints for 20 values), the lines restarted and spurious unresolved roots
//! were drawn at 0 Hz.
//!
//! The full 1000-value repro (wall time, peak RSS) is the ignored test at the end.

use rotorfrm::analysis::AnalysisOptions;
use rotorfrm::modal::LineEnd;
use rotorfrm::results::campbell::Campbell;
use rotorfrm::run::study::{parse, run};
use rotorfrm::run::PointOutputs;
use std::path::PathBuf;

/// The heavy repro's study text with `count` sweep values (written out here so
/// that the test does not depend on the shared repro directory).
fn heavy(count: usize) -> String {
    format!(
        r#"title = "heavy sweep"
[sweep]
parameter = "speed-rpm"
from = 0.0
to = 30.0
count = {count}
[model]
kind = "rotor"
blades = 4
hub = {{ mass = 800.0, inertia = [40.0, 20.0, 20.0] }}
bearing = {{ mass = 300.0 }}
bearing_radius = 0.4
root = "x-axis"
[model.blade]
length = 7.0
elements = 40
section = {{ kind = "rectangle", chord = 0.5, thickness = 0.15 }}
[[case]]
subcase = "c"
"#
    )
}

fn campbell(count: usize) -> Campbell {
    let spec = parse(&heavy(count), "heavy.toml").unwrap();
    let outputs = PointOutputs {
        modes: true,
        quiet: true,
        ..PointOutputs::default()
    };
    let mut r = run(spec, "heavy.toml", &AnalysisOptions::default(), outputs).unwrap();
    assert!(r.failed.is_empty(), "failed rows: {:?}", r.failed);
    assert_eq!(r.campbell.len(), 1);
    r.campbell.remove(0)
}

/// Largest relative change of a line's frequency between two consecutive values
/// at which it is present (the 1st flap family, the steepest, changes by 5e-4
/// relative per step of 0.6 rpm; neighbouring families are ≥ 20 % apart).
const MAX_STEP_REL: f64 = 5e-3;

#[test]
fn reduced_heavy_sweep_tracks_line_groups_within_the_budget() {
    let n = 50;
    let c = campbell(n);
    for l in &c.lines {
        let occ: String = l
            .points
            .iter()
            .map(|p| if p.is_some() { 'x' } else { '.' })
            .collect();
        println!("line {:2} {:24} {occ} {:?}", l.mode, l.name, l.end);
    }
    println!(
        "{} lines, {} midpoints (budget {})",
        c.lines.len(),
        c.refinements,
        c.refinement_budget
    );
    // (a) the midpoints within the budget: 10 % of the 49 steps, rounded up
    assert_eq!(c.refinement_budget, 5);
    assert!(c.refinements <= c.refinement_budget);
    for l in &c.lines {
        // (b) no 0 Hz points (spurious unresolved roots are not tracked)
        for p in l.points.iter().flatten() {
            assert!(
                p.frequency_hz > 0.1,
                "line {} ({}) has a point at {} Hz",
                l.mode,
                l.name,
                p.frequency_hz
            );
        }
        // (c) continuous frequency along each line
        let present: Vec<(usize, f64)> = l
            .points
            .iter()
            .enumerate()
            .filter_map(|(k, p)| p.as_ref().map(|p| (k, p.frequency_hz)))
            .collect();
        for w in present.windows(2) {
            let rel = (w[1].1 - w[0].1).abs() / w[0].1;
            assert!(
                rel <= MAX_STEP_REL * (w[1].0 - w[0].0) as f64,
                "line {} ({}) jumps {:.4} -> {:.4} Hz between values {} and {}",
                l.mode,
                l.name,
                w[0].1,
                w[1].1,
                w[0].0,
                w[1].0
            );
        }
    }
    // the families in the window are lines over (nearly) the whole sweep: a line
    // that starts late or ends early is a mode entering or leaving the tracked
    // window at its top, never a family member restarting
    let whole = c
        .lines
        .iter()
        .filter(|l| l.points[0].is_some() && l.end == LineEnd::SweepEnd)
        .count();
    let lost = c.lines.iter().filter(|l| l.end == LineEnd::Lost).count();
    println!("{whole} lines over the sweep, {lost} lost");
    assert!(whole >= 18, "{whole} lines over the whole sweep");
    assert!(lost <= 2, "{lost} lines lost");
}

/// The full repro: `ulimit -v 4000000`, 1000 values, within 120 s wall on 2 cores
/// (issue 13's "done when"). Minutes of CPU: run with `-- --ignored --nocapture`
/// on a quiet machine.
#[test]
#[ignore = "heavy: ~4 CPU minutes; run with -- --ignored --nocapture"]
fn full_heavy_sweep_runs_within_two_minutes() {
    let dir = std::env::temp_dir().join(format!("rotorfrm-heavy1000-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("heavy.toml");
    std::fs::write(&file, heavy(1000)).unwrap();
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_study"));
    let script = format!(
        "ulimit -v 4000000; exec /usr/bin/time -f '%e %M' {} {} --out {} --quiet",
        bin.display(),
        file.display(),
        dir.join("out").display()
    );
    let o = std::process::Command::new("timeout")
        .args(["600", "bash", "-c", &script])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    println!("{err}");
    assert_eq!(o.status.code(), Some(0), "{err}");
    let last = err.lines().last().unwrap_or_default();
    let mut it = last.split_whitespace();
    let wall: f64 = it.next().and_then(|s| s.parse().ok()).unwrap();
    let rss_kb: u64 = it.next().and_then(|s| s.parse().ok()).unwrap();
    println!("1000 values: {wall} s wall, peak RSS {} MB", rss_kb / 1024);
    assert!(rss_kb < 1024 * 1024, "peak RSS {rss_kb} kB");
    assert!(wall < 120.0, "{wall} s wall");
}
