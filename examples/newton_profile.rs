//! Times the operating point (Newton) alone, for profiling its cost:
//!
//! - `newton_profile scaling ELEMENTS REPEATS`: the flexible paper rotor of the
//!   scaling study (`src/bin/bench.rs`: free about X, Ω = π rad/s, follower loads
//!   `PaperLoads::Follower.blade_loads(1.0)`) with `ELEMENTS` per blade;
//! - `newton_profile nrel5mw REPEATS`: the locked-hub NREL 5-MW blade of the pyBModes
//!   comparison at 12.1 rpm (equilibrated beam forces, as `tests/pybmodes_blades`).
//!
//! Prints per run the wall time [s], the Newton iterations, the load increments and
//! the relative residual; the process CPU time (user + sys) over all runs.
#[path = "../tests/pybmodes_blades/mod.rs"]
mod pybmodes_blades;

use rotorfrm::model::beam_euler::BeamForce;
use rotorfrm::model::rotor::{build_rotor, RootFreedom, RotorParams};
use rotorfrm::model::samples::{paper_blade, PaperLoads};
use rotorfrm::operating_point::{solve, NewtonParams};
use std::time::Instant;

fn cpu_seconds() -> f64 {
    let Ok(s) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    let after = s.rsplit_once(')').map_or("", |p| p.1);
    let f: Vec<&str> = after.split_whitespace().collect();
    let tick = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (tick(11) + tick(12)) / 100.0
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |i: usize| args.get(i).and_then(|v| v.parse::<usize>().ok());
    let (model, repeats) = match args.get(1).map(String::as_str) {
        Some("scaling") => {
            let el = arg(2).expect("ELEMENTS");
            let m = build_rotor(&RotorParams {
                root: RootFreedom::XAxis,
                speed: std::f64::consts::PI,
                loads: PaperLoads::Follower.blade_loads(1.0),
                blade: Some(paper_blade(el)),
                ..RotorParams::default()
            })
            .expect("model");
            (m, arg(3).unwrap_or(1))
        }
        Some("nrel5mw") => {
            let b = pybmodes_blades::nrel5mw();
            let m = pybmodes_blades::rotor(&b, 1, 12.1).with_beam_force(BeamForce::Equilibrated);
            (m, arg(2).unwrap_or(1))
        }
        _ => {
            eprintln!("usage: newton_profile scaling ELEMENTS REPEATS | nrel5mw REPEATS");
            std::process::exit(2);
        }
    };
    let params = NewtonParams::default();
    let c0 = cpu_seconds();
    for _ in 0..repeats {
        let t0 = Instant::now();
        let op = solve(&model, &params).expect("operating point");
        let t = t0.elapsed().as_secs_f64();
        let umax = op.state.u.iter().map(|u| u.norm()).fold(0.0, f64::max);
        println!(
            "wall {t:.4} s, iterations {}, load steps {}, relative residual {:.3e}, max |u| {umax:.12e}",
            op.newton.iterations, op.newton.load_steps, op.newton.relative_residual
        );
    }
    println!(
        "cpu per solve {:.4} s",
        (cpu_seconds() - c0) / repeats as f64
    );
}
