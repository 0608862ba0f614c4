//! Times the engineer's blade modal analysis (one clamped blade: `blades = 1`,
//! `root = locked`) on the decks of the pyBModes comparison, for
//! `validation/pybmodes/timing.py`, which runs it beside pyBModes in the same run.
//!
//! `pybmodes_timing CASE REPEATS` with CASE `nrel5mw` (12.1 rpm) or `iea15` (7.56 rpm)
//! prints one JSON object: the lowest six frequencies [Hz] at rated speed, the wall
//! times [s] of `REPEATS` modal analyses at rated speed (the deck already read, as
//! pyBModes' `RotatingBlade.run` on a built blade; process start excluded) and of
//! `REPEATS` 5-speed sweeps 0 → rated, their minimum and median, the process CPU time
//! (user + sys, from /proc/self/stat at 100 ticks/s) per analysis, and the time of
//! each stage (model, operating point, linearization, eigen) of the fastest analysis.
#[path = "../tests/pybmodes_blades/mod.rs"]
mod pybmodes_blades;

use pybmodes_blades::{blade_modes, iea15, nrel5mw, rotor, Blade, Stages};
use std::time::Instant;

/// User + system CPU time [s] of this process (Linux /proc; 0 elsewhere).
fn cpu_seconds() -> f64 {
    let Ok(s) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    // fields after the command name `(…)`: state is field 3, utime 14, stime 15
    let after = s.rsplit_once(')').map_or("", |p| p.1);
    let f: Vec<&str> = after.split_whitespace().collect();
    let tick = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (tick(11) + tick(12)) / 100.0
}

fn stats(mut t: Vec<f64>) -> (f64, f64, Vec<f64>) {
    let runs = t.clone();
    t.sort_by(f64::total_cmp);
    (t[0], t[t.len() / 2], runs)
}

fn stages_json(s: &Stages) -> serde_json::Value {
    serde_json::json!({
        "model_s": s.build,
        "operating_point_s": s.operating_point,
        "newton_iterations": s.newton_iterations,
        "linearization_s": s.linearize,
        "eigen_s": s.eigen,
    })
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (case, repeats) = match (args.get(1).map(String::as_str), args.get(2)) {
        (Some(c @ ("nrel5mw" | "iea15")), Some(r)) => match r.parse::<usize>() {
            Ok(r) if r >= 1 => (c.to_string(), r),
            _ => usage(),
        },
        _ => usage(),
    };
    let (blade, rated): (Blade, f64) = match case.as_str() {
        "nrel5mw" => (nrel5mw(), 12.1),
        _ => (iea15(), 7.56),
    };
    let dofs = rotor(&blade, 1, rated).dof_count();
    // warm-up (page faults, allocator), as pyBModes' side
    let (freqs, _) = blade_modes(&blade, rated, 6);
    let (mut modal, mut best) = (vec![], (f64::INFINITY, Stages::default()));
    let c0 = cpu_seconds();
    for _ in 0..repeats {
        let t0 = Instant::now();
        let (_, s) = blade_modes(&blade, rated, 6);
        let t = t0.elapsed().as_secs_f64();
        if t < best.0 {
            best = (t, s);
        }
        modal.push(t);
    }
    let modal_cpu = (cpu_seconds() - c0) / repeats as f64;
    let mut sweep = vec![];
    let mut at_zero = Stages::default();
    let c1 = cpu_seconds();
    for _ in 0..repeats {
        let t0 = Instant::now();
        for k in 0..5 {
            let (_, s) = blade_modes(&blade, rated * k as f64 / 4.0, 6);
            if k == 0 {
                at_zero = s;
            }
        }
        sweep.push(t0.elapsed().as_secs_f64());
    }
    let sweep_cpu = (cpu_seconds() - c1) / repeats as f64;
    let (m_min, m_med, m_runs) = stats(modal);
    let (s_min, s_med, s_runs) = stats(sweep);
    let out = serde_json::json!({
        "case": case,
        "rated_rpm": rated,
        "dofs": dofs,
        "frequencies_hz": freqs.iter().take(6).collect::<Vec<_>>(),
        "repeats": repeats,
        "modal_analysis_min_s": m_min,
        "modal_analysis_median_s": m_med,
        "modal_analysis_runs_s": m_runs,
        "modal_analysis_cpu_s": modal_cpu,
        "modal_analysis_stages_of_fastest": stages_json(&best.1),
        "stages_at_0_rpm": stages_json(&at_zero),
        "campbell_sweep_min_s": s_min,
        "campbell_sweep_median_s": s_med,
        "campbell_sweep_runs_s": s_runs,
        "campbell_sweep_cpu_s": sweep_cpu,
        "note": "one clamped blade (blades = 1, root = locked), consistent formulation, Krylov–Schur for the lowest 6 pairs on the physical pencil; deck read once beforehand; process start excluded; a sweep is 5 independent analyses 0 → rated (no mode tracking)",
    });
    println!("{}", serde_json::to_string_pretty(&out).expect("JSON"));
}

fn usage() -> ! {
    eprintln!("usage: pybmodes_timing nrel5mw|iea15 REPEATS");
    std::process::exit(2)
}
