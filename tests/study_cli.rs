//! The `study` binary end to end (issue 7): the example 4- and 5-bladed rotors and
//! paper studies run from their files and write results.json (with per-mode data),
//! report.md, index.html, a figure and the exported pencils; bad files and bad
//! arguments exit non-zero with a message naming the field; `--help` works on every
//! binary.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("study_cli")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn study(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_study"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("the study binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn assert_no_panic(o: &Output) {
    let e = stderr(o);
    assert!(
        !e.contains("panicked") && o.status.code() != Some(101),
        "the binary panicked: {e}"
    );
}

fn results(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("results.json")).expect("results.json");
    serde_json::from_str(&text).expect("valid JSON")
}

/// Checks the outputs of a successful run; returns the rows.
fn check_outputs(dir: &Path, rows: usize) -> Vec<serde_json::Value> {
    let r = results(dir);
    let cases = r["cases"].as_array().expect("cases array").clone();
    assert_eq!(cases.len(), rows);
    for c in &cases {
        // the report/ row contract
        for key in [
            "subcase",
            "model",
            "free",
            "include",
            "loads",
            "omega",
            "eigenvalues",
            "free_rotation",
            "max_residual",
            "finite_eigenvalues",
            "infinite_eigenvalues",
            "newton_iterations",
        ] {
            assert!(c.get(key).is_some(), "row lacks `{key}`");
        }
        // one row per mode (conjugate pairs merged), the first 20 by default
        let modes = c["modes"].as_array().expect("modes array");
        let finite = c["finite_eigenvalues"].as_u64().unwrap();
        let total = c["mode_count"].as_u64().expect("mode_count");
        assert!(!modes.is_empty() && modes.len() <= 20 && modes.len() as u64 <= total);
        assert!(total <= finite);
        let free = c["free_rotation"].as_array().unwrap().len();
        let n_free = modes
            .iter()
            .filter(|m| m["harmonic"] == "free-rotation")
            .count();
        assert!(
            n_free >= 1 && n_free <= free,
            "{n_free} free-rotation rows of {free}"
        );
        for m in modes {
            let name = m["name"].as_str().unwrap();
            assert!(!name.is_empty());
            let l = &m["lambda"];
            let (re, im) = (l[0].as_f64().unwrap(), l[1].as_f64().unwrap());
            assert!(im >= 0.0, "the representative has Im λ ≥ 0");
            let f = m["frequency_hz"].as_f64().unwrap();
            if m["real"] == true {
                assert_eq!(f, 0.0);
            } else {
                assert!((f - im / (2.0 * std::f64::consts::PI)).abs() <= 1e-12 * (1.0 + f));
            }
            if let Some(z) = m["damping_ratio"].as_f64() {
                let n = (re * re + im * im).sqrt();
                if m["damping_resolved"] == true {
                    assert!((z + re / n).abs() < 1e-12);
                } else {
                    assert_eq!(z, 0.0);
                    let b = m["damping_bound"].as_f64().unwrap();
                    assert!((re / n).abs() <= b * (1.0 + 1e-12), "{re} {n} {b}");
                }
            }
            let p = &m["participation"];
            let arr = |k: &str| -> f64 {
                p[k].as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .sum()
            };
            let sum: f64 = ["hub", "drivetrain", "other", "collective", "differential"]
                .iter()
                .map(|k| p[k].as_f64().unwrap())
                .sum::<f64>()
                + arr("backward")
                + arr("forward");
            if m["harmonic"] != "free-rotation" {
                assert!((sum - 1.0).abs() < 1e-9, "participation sums to {sum}");
            }
        }
    }
    for f in ["report.md", "index.html", "figures/free_rotation.svg"] {
        let t = std::fs::read_to_string(dir.join(f)).unwrap_or_else(|_| panic!("{f} written"));
        assert!(t.len() > 200, "{f} is too short");
    }
    cases
}

#[test]
fn four_bladed_rotor_runs_end_to_end_with_matrices() {
    let out = tmp("rotor4");
    let mats = tmp("rotor4_matrices");
    let o = study(&[
        "studies/examples/rotor_4_blades.toml",
        "--out",
        out.to_str().unwrap(),
        "--export-matrices",
        mats.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows = check_outputs(&out, 5);
    // harmonics of a spinning 4-bladed rotor: collective, BW / FW whirl, differential
    let classes: std::collections::BTreeSet<String> = rows[1]["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["harmonic"].as_str().unwrap().to_string())
        .collect();
    for c in ["free-rotation", "collective", "BW", "FW", "differential"] {
        assert!(classes.contains(c), "no {c} mode in {classes:?}");
    }
    // the reference comparison of case 0
    assert!(rows[0]["comparison"].is_object());
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        md.contains("## Modes") && md.contains("1st differential flap"),
        "{md}"
    );
    // pencils: A, E and the map of every row
    let mut names: Vec<String> = std::fs::read_dir(&mats)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.'))
        .collect();
    names.sort();
    assert_eq!(names.len(), 15, "{names:?}");
    let stem = names[0].trim_end_matches("_A.mtx").to_string();
    let a = std::fs::read_to_string(mats.join(format!("{stem}_A.mtx"))).unwrap();
    let e = std::fs::read_to_string(mats.join(format!("{stem}_E.mtx"))).unwrap();
    let map: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(mats.join(format!("{stem}_map.json"))).unwrap(),
    )
    .unwrap();
    let size = map["size"].as_u64().unwrap() as usize;
    let (n, m) = (
        map["n"].as_u64().unwrap() as usize,
        map["m"].as_u64().unwrap() as usize,
    );
    assert_eq!(size, 2 * n + m);
    assert_eq!(map["indices"].as_array().unwrap().len(), size);
    assert_eq!(map["indices"][0]["body"], "hub");
    assert_eq!(map["indices"][2 * n]["joint"], "C_R");
    for text in [&a, &e] {
        let mut lines = text.lines().filter(|l| !l.starts_with('%'));
        assert!(text.starts_with("%%MatrixMarket matrix coordinate real general"));
        let head: Vec<usize> = lines
            .next()
            .unwrap()
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(&head[..2], &[size, size]);
        let entries: Vec<&str> = lines.collect();
        assert_eq!(entries.len(), head[2]);
        for l in entries {
            let f: Vec<&str> = l.split_whitespace().collect();
            let (i, j): (usize, usize) = (f[0].parse().unwrap(), f[1].parse().unwrap());
            assert!((1..=size).contains(&i) && (1..=size).contains(&j));
            assert!(f[2].parse::<f64>().unwrap().is_finite());
        }
    }
    // E = diag(I, M, 0): the constraint rows of E are empty
    assert!(e.lines().filter(|l| !l.starts_with('%')).skip(1).all(|l| l
        .split_whitespace()
        .next()
        .unwrap()
        .parse::<usize>()
        .unwrap()
        <= 2 * n));
}

/// The page of a study is one document in two formats: the same headings in the same
/// order in report.md and index.html (a table of contents in both), every figure file
/// linked from report.md and inlined in index.html (no `<img>`: the page is
/// self-contained).
fn check_page(dir: &Path) {
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    let md_heads: Vec<String> = md
        .lines()
        .filter(|l| l.starts_with('#'))
        .map(|l| l.trim_start_matches('#').trim().replace('\\', ""))
        .collect();
    let mut html_heads = vec![];
    let mut rest = html.as_str();
    while let Some(i) = rest.find("<h") {
        rest = &rest[i + 2..];
        let level = rest.chars().next().unwrap();
        if !('1'..='6').contains(&level) {
            continue;
        }
        let open = rest.find('>').unwrap();
        let close = rest.find(&format!("</h{level}>")).unwrap();
        html_heads.push(
            rest[open + 1..close]
                .replace("&amp;", "&")
                .replace("&gt;", ">"),
        );
        rest = &rest[close..];
    }
    assert_eq!(md_heads, html_heads, "headings of report.md and index.html");
    assert_eq!(md_heads[1], "Contents");
    assert!(!html.contains("<img"), "index.html links a figure");
    let figures: Vec<String> = std::fs::read_dir(dir.join("figures"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(figures.len() > 3, "{figures:?}");
    for f in &figures {
        let svg = std::fs::read_to_string(dir.join("figures").join(f)).unwrap();
        let body = &svg[svg.find("<svg").unwrap() + 4..];
        assert!(
            md.contains(&format!("](figures/{f})")),
            "{f} not linked from report.md"
        );
        assert!(
            html.contains(&format!("data-file=\"figures/{f}\"")) && html.contains(body.trim_end()),
            "{f} not inlined in index.html"
        );
    }
}

#[test]
fn five_bladed_rotor_sweep_runs_end_to_end() {
    let out = tmp("rotor5");
    let o = study(&[
        "studies/examples/rotor_5_blades.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows = check_outputs(&out, 8);
    let speeds: Vec<f64> = rows
        .iter()
        .take(4)
        .map(|r| r["sweep"]["value"].as_f64().unwrap())
        .collect();
    assert_eq!(speeds, vec![0.0, 10.0, 20.0, 30.0]);
    assert_eq!(rows[0]["sweep"]["parameter"], "speed-rpm");
    // ω follows the sweep in rad/s
    let w = rows[3]["omega"][0].as_f64().unwrap();
    assert!((w - std::f64::consts::PI).abs() < 1e-12);
    // 5 blades: collective, 1c/1s, and reactionless 2c/2s
    let harmonics: std::collections::BTreeSet<String> = rows[1]["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["harmonic"].as_str().unwrap().to_string())
        .collect();
    for h in ["collective", "BW", "FW", "BW2", "FW2"] {
        assert!(harmonics.contains(h), "{harmonics:?}");
    }
    // a sweep over the rotor speed, two cases: a Campbell diagram per case
    for k in 0..2 {
        for f in [
            format!("campbell_case{k}.csv"),
            format!("campbell_case{k}.cmb"),
            format!("campbell_case{k}_rotating.cmb"),
            format!("campbell_case{k}.amp"),
            format!("figures/campbell_case{k}_rotating.svg"),
            format!("figures/campbell_case{k}_ground.svg"),
        ] {
            assert!(out.join(&f).exists(), "{f} not written");
        }
    }
    let csv = std::fs::read_to_string(out.join("campbell_case0.csv")).unwrap();
    assert!(csv.starts_with("rotor_speed_rpm,mode,name,frequency_hz,damping_percent,frame,mac\n"));
    assert!(csv.contains(",rotating,") && csv.contains(",ground,"));
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("## Campbell diagram"), "{md}");
    check_page(&out);
}

#[test]
fn paper_study_runs_from_its_file_with_the_report_values() {
    let out = tmp("table1");
    let o = study(&[
        "studies/table1_rigid_body.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows = check_outputs(&out, 6);
    // Table 1, first row: ±3.79i
    let l = &rows[0]["eigenvalues"][0];
    let mag = (l[0].as_f64().unwrap().powi(2) + l[1].as_f64().unwrap().powi(2)).sqrt();
    assert!((mag - 3.7889).abs() < 1e-4, "{mag}");
    assert_eq!(rows[0]["comparison"]["row_status"], "exact");
    let out3 = tmp("table3");
    let o = study(&[
        "studies/table3_rigid_rotor.toml",
        "--out",
        out3.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    check_outputs(&out3, 12);
}

/// The paper's Fig. 7 is an ordinary sweep study: `study` runs it and writes the
/// curve with the line fit of |Re λ| (the report's slope, 0.7603 1/s per unit
/// fraction; paper Table 5 at full load: 0.7598).
#[test]
fn figure7_study_file_runs_and_fits_the_slope() {
    let out = tmp("figure7");
    let o = study(&[
        "studies/figure7_force_sweep.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r = results(&out);
    assert_eq!(r["cases"].as_array().unwrap().len(), 51);
    let curves = r["sweeps"].as_array().expect("sweeps array");
    assert_eq!(curves.len(), 1);
    let c = &curves[0];
    assert_eq!(c["case"], 0);
    assert_eq!(c["parameter"], "force_fraction");
    assert_eq!(c["variant"], "reference");
    assert_eq!(c["values"].as_array().unwrap().len(), 51);
    let slope = c["slope"].as_f64().unwrap();
    assert!((slope - 0.7598).abs() < 0.01 * 0.7598, "slope {slope}");
    assert!(c["r_squared"].as_f64().unwrap() > 0.9999);
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        md.contains("## Along the sweep") && md.contains("slope"),
        "{md}"
    );
}

#[test]
fn bad_file_exits_non_zero_naming_the_field() {
    let dir = tmp("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let good =
        std::fs::read_to_string(root().join("studies/examples/rotor_4_blades.toml")).unwrap();
    for (name, from, to, field) in [
        (
            "length.toml",
            "length = 7.0",
            "length = -7.0",
            "model.blade.length",
        ),
        (
            "poisson.toml",
            "poisson = 0.3",
            "poisson = 0.6",
            "model.blade.material.poisson",
        ),
        (
            "unknown.toml",
            "bearing_radius = 0.4",
            "bearing_radius = 0.4\nradius = 1",
            "model.radius",
        ),
        (
            "newton.toml",
            "newton_max_iterations = 60",
            "newton_max_iterations = 1",
            "solver.newton_max_iterations",
        ),
        ("syntax.toml", "blades = 4", "blades = = 4", "line"),
    ] {
        let p = dir.join(name);
        std::fs::write(&p, good.replacen(from, to, 1)).unwrap();
        let o = study(&[
            p.to_str().unwrap(),
            "--out",
            dir.join("out").to_str().unwrap(),
        ]);
        assert_no_panic(&o);
        // a run-time failure of one case: the others are written (exit 2); a bad
        // file: nothing runs (exit 1)
        let code = if name == "newton.toml" { 2 } else { 1 };
        assert_eq!(o.status.code(), Some(code), "{name}: {}", stderr(&o));
        assert!(stderr(&o).contains(field), "{name}: {}", stderr(&o));
    }
}

#[test]
fn bad_arguments_exit_non_zero() {
    for args in [
        vec![],
        vec!["--bogus"],
        vec!["a.toml", "b.toml"],
        vec!["studies/examples/rotor_4_blades.toml", "--out"],
        vec!["does/not/exist.toml"],
        vec!["studies"],
    ] {
        let o = study(&args);
        assert_no_panic(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("error"), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn every_binary_has_help() {
    for exe in [
        env!("CARGO_BIN_EXE_study"),
        env!("CARGO_BIN_EXE_report"),
        env!("CARGO_BIN_EXE_bench"),
    ] {
        let o = Command::new(exe).arg("--help").output().unwrap();
        assert!(o.status.success(), "{exe} --help failed");
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(text.contains("USAGE"), "{exe}: {text}");
    }
}

/// A controller designer's study: a hub torque law with the consistent formulation
/// and Krylov–Schur (which also lists its computed modes). The free rotation pair is
/// the rotor angle's exact zero and the speed pole slope/J_total, within Ω J′/J
/// (measured 3e-6) of slope/J; without the law both are zero.
#[test]
fn speed_controller_study_gives_the_torque_law_pole() {
    let out = tmp("speed_controller");
    let o = study(&[
        "studies/examples/rotor_speed_controller.toml",
        "--out",
        out.to_str().unwrap(),
        "--check-speed-mode",
    ]);
    assert_no_panic(&o);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows = check_outputs(&out, 2);
    let pair = |r: &serde_json::Value| -> Vec<(f64, f64)> {
        r["free_rotation"]
            .as_array()
            .unwrap()
            .iter()
            .map(|z| (z[0].as_f64().unwrap(), z[1].as_f64().unwrap()))
            .collect()
    };
    let j = rows[0]["hub_stiffness"]["inertia"].as_f64().unwrap();
    let p = pair(&rows[0]);
    assert_eq!(p[0], (0.0, 0.0), "the deflated rotor angle");
    let expect = -2000.0 / j;
    assert!(
        (p[1].0 - expect).abs() < 1e-4 * expect.abs() && p[1].1 == 0.0,
        "{p:?} vs {expect}"
    );
    assert!(pair(&rows[1]).iter().all(|z| z.0.hypot(z.1) < 1e-9));
    // --check-speed-mode: the closed form from quasi-static snapshots (measured
    // 2.8e-16 on this small model)
    let dev = rows[0]["speed_mode"]["relative_deviation"]
        .as_f64()
        .unwrap();
    assert!(dev < 1e-9, "speed pole vs closed form: {dev:e}");
    assert_eq!(rows[1]["speed_mode"]["closed_form"]["pole"], 0.0);
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("Speed pole of row 0"));
    // the check needs the consistent formulation: a clear error otherwise
    let bad = study(&[
        "studies/examples/rotor_4_blades.toml",
        "--out",
        tmp("speed_check_paper").to_str().unwrap(),
        "--check-speed-mode",
    ]);
    assert_no_panic(&bad);
    assert_eq!(bad.status.code(), Some(1));
    assert!(
        stderr(&bad).contains("formulation = \"consistent\""),
        "{}",
        stderr(&bad)
    );
    assert_eq!(rows[0]["solver"], "krylov-schur");
    assert!(rows[0]["modes"]
        .as_array()
        .unwrap()
        .iter()
        .any(|m| m["harmonic"] == "free-rotation"));
}

/// The Campbell example: named, tracked lines in campbell.csv and the report, the
/// progress report on standard error (the run takes longer than 1 s) and `--quiet`
/// silencing it without changing any output file.
#[test]
fn campbell_example_tracks_named_modes_and_progress_changes_no_file() {
    let loud = tmp("campbell_loud");
    let quiet = tmp("campbell_quiet");
    let file = "studies/examples/campbell_4_blades.toml";
    let o1 = study(&[file, "--out", loud.to_str().unwrap()]);
    assert!(o1.status.success(), "{}", stderr(&o1));
    let o2 = study(&[file, "--out", quiet.to_str().unwrap(), "--quiet"]);
    assert!(o2.status.success(), "{}", stderr(&o2));
    // progress appears only once a run has taken 1 s (machine-dependent); when it
    // does, it ends at the point count
    let e1 = stderr(&o1);
    assert!(
        !e1.contains("points,") || e1.contains("11/11 points"),
        "{e1}"
    );
    assert!(!stderr(&o2).contains("points,"), "{}", stderr(&o2));
    let mut names: Vec<String> = vec![];
    let mut stack = vec![PathBuf::new()];
    while let Some(rel) = stack.pop() {
        for e in std::fs::read_dir(loud.join(&rel)).unwrap() {
            let e = e.unwrap();
            let r = rel.join(e.file_name());
            if e.file_type().unwrap().is_dir() {
                stack.push(r);
            } else {
                names.push(r.to_string_lossy().into_owned());
            }
        }
    }
    assert!(names.len() > 20, "{names:?}");
    for n in &names {
        let a = std::fs::read(loud.join(n)).unwrap();
        let b = std::fs::read(quiet.join(n)).unwrap_or_default();
        assert!(a == b, "{n} differs between --quiet and not");
    }
    let csv = std::fs::read_to_string(loud.join("campbell.csv")).unwrap();
    for name in [
        "1st BW flap",
        "1st FW flap",
        "1st collective flap",
        "1st BW edge",
    ] {
        assert!(csv.contains(&format!(",{name},")), "{name} not tracked");
    }
    let r = results(&loud);
    let lines = r["campbell"][0]["lines"].as_array().unwrap();
    // the 20 modes of each point form at most 20 lines, and the first 19 run through
    // all 11 speeds (no fragmented line)
    assert!((19..=20).contains(&lines.len()), "{} lines", lines.len());
    for l in &lines[..19] {
        assert_eq!(l["points"].as_array().unwrap().len(), 11, "{}", l["name"]);
    }
    // the first line runs through all 11 speeds with its name at every point
    let first: Vec<&serde_json::Value> = lines[0]["points"].as_array().unwrap().iter().collect();
    assert_eq!(first.len(), 11);
    assert!(first.iter().all(|p| p["name"] == lines[0]["name"]));
    let md = std::fs::read_to_string(loud.join("report.md")).unwrap();
    assert!(md.contains("![Campbell diagram, ground frame](figures/campbell_ground.svg)"));
}
