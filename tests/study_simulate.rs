//! The `[simulate]` option of study files (issue 19 item 3): bad fields are named,
//! the simulation of a case measures the eigenvalue it excites (Table 1's growing
//! rigid-body mode, 1.749868 1/s, as the log slope of the CSV's ω_z column), and the `study` binary
//! writes `simulation_case<i>.csv` beside results.json.

use rotorfrm::run::time_domain::simulate::{csv, csv_name, simulate_case, simulate_study};
use rotorfrm::study::description::StudySpec;
use std::path::PathBuf;
use std::process::Command;

/// Table 1's second row (spin π rad/s about y: the growing pair ±1.749868).
const RIGID: &str = r#"
title = "rigid body, spin about y"
[model]
kind = "rigid-body"
mass = 1.3
inertia = [5.7, 3.3, 1.9]
spin = [0, 3.141592653589793, 0]
freedom = "free"
[[case]]
subcase = "Jxx > Jyy > Jzz"
include = ["Ri"]
"#;

const SIM: &str = r#"
[simulate]
duration = 3.0
step = 0.005
epsilon = 1e-8
mode = [1.7499, 0.0]
outputs = ["hub_angular_velocity"]
"#;

fn with(simulate: &str) -> String {
    format!("{RIGID}\n{simulate}")
}

fn error(text: &str) -> String {
    match StudySpec::parse(text, "test.toml") {
        Ok(_) => panic!("accepted: {text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_simulate_fields_are_named() {
    for (table, field) in [
        ("[simulate]\nstep = 0.01\nmode = [1, 0]", "duration"),
        (
            "[simulate]\nduration = 1\nstep = -0.01\nmode = [1, 0]",
            "simulate.step",
        ),
        (
            "[simulate]\nduration = 1e6\nstep = 1e-3\nmode = [1, 0]",
            "simulate.step",
        ),
        (
            "[simulate]\nduration = 1\nepsilon = 0\nmode = [1, 0]",
            "simulate.epsilon",
        ),
        (
            "[simulate]\nduration = 1\nmode = [1, 0]\ndof = 3",
            "simulate.dof",
        ),
        ("[simulate]\nduration = 1", "simulate"),
        (
            "[simulate]\nduration = 1\nmode = [1, 0]\noutputs = []",
            "simulate.outputs",
        ),
        (
            "[simulate]\nduration = 1\nmode = [1, 0]\noutputs = [\"tip\"]",
            "simulate.outputs",
        ),
        (
            "[simulate]\nduration = 1\nmode = [1, 0]\nrho_inf = 2",
            "simulate.rho_inf",
        ),
        (
            "[simulate]\nduration = 1\nmode = [1, 0]\nspeed = 2",
            "simulate",
        ),
    ] {
        let e = error(&with(table));
        assert!(e.contains(field), "{table}: {e}");
    }
    // the DOF range needs the model: named with the case
    let spec = StudySpec::parse(&with("[simulate]\nduration = 0.1\ndof = 6"), "test.toml").unwrap();
    let e = simulate_case(&spec, 0, spec.simulate.as_ref().unwrap())
        .err()
        .expect("dof 6 of a 6-DOF body")
        .to_string();
    assert!(e.contains("case[0]") && e.contains("simulate.dof"), "{e}");
    // a rigid body has no blades
    let spec = StudySpec::parse(
        &with("[simulate]\nduration = 0.1\ndof = 4\noutputs = [\"tip_flap\"]"),
        "test.toml",
    )
    .unwrap();
    let e = simulate_study(&spec).err().expect("no blades").to_string();
    assert!(e.contains("simulate.outputs"), "{e}");
}

#[test]
fn simulated_growth_rate_is_the_excited_eigenvalue() {
    let spec = StudySpec::parse(&with(SIM), "test.toml").unwrap();
    let sims = simulate_study(&spec).unwrap();
    assert_eq!(sims.len(), 1);
    let s = &sims[0];
    let l = s.eigenvalue.unwrap();
    assert!((l[0] - 1.749868).abs() < 1e-5 && l[1].abs() < 1e-9, "{l:?}");
    // the CSV: header, one line per step (the start included), the columns parse
    let text = csv(s);
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time_s,body0_omega_x_rad_s,body0_omega_y_rad_s,body0_omega_z_rad_s"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 601);
    // the growth rate measured from the ω_z column (the mode's largest velocity)
    let t: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let z: Vec<f64> = rows.iter().map(|r| r[3]).collect();
    // a pure growing exponential: least-squares slope of ln ω_z over t ∈ [1, 3] s
    let pts: Vec<(f64, f64)> = t
        .iter()
        .zip(&z)
        .filter(|(t, _)| **t >= 1.0)
        .map(|(t, z)| (*t, z.ln()))
        .collect();
    let n = pts.len() as f64;
    let (mt, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let slope = pts.iter().map(|p| (p.0 - mt) * (p.1 - my)).sum::<f64>()
        / pts.iter().map(|p| (p.0 - mt).powi(2)).sum::<f64>();
    assert!((slope - l[0]).abs() < 1e-3 * l[0], "{slope} vs {l:?}");
    assert_eq!(csv_name(0), "simulation_case0.csv");
}

#[test]
fn study_binary_writes_the_time_histories_beside_results_json() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("study_simulate");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("rigid.toml");
    std::fs::write(&file, with(SIM)).unwrap();
    let out = dir.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_study"))
        .args([file.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("results.json").exists());
    let text = std::fs::read_to_string(out.join("simulation_case0.csv")).unwrap();
    assert!(text.starts_with("time_s,body0_omega_x_rad_s"));
    assert_eq!(text.lines().count(), 602);
    // a bad field: exit 1, the field named, nothing written
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, with("[simulate]\nduration = -1\nmode = [1, 0]")).unwrap();
    let out2 = dir.join("out2");
    let o = Command::new(env!("CARGO_BIN_EXE_study"))
        .args([bad.to_str().unwrap(), "--out", out2.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("simulate.duration"));
    assert!(!out2.join("simulation_case0.csv").exists());
}
