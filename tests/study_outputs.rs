//! What the binaries promise about their outputs and exit statuses (issue 13):
//! atomic output directories, per-row failures with exit status 2, refusal of
//! directories the program did not write, the thread pool under `ulimit -v`, and the
//! `report` binary reading the checkout it runs in.
//!
//! Sketch: small study files written into scratch directories and run through the
//! binaries as a user would. Each test states the promise it checks.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn scratch(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("study_outputs")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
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

/// A 3-bladed rotor with 2 elements per blade; case 1 asks for one Newton
/// iteration under large follower loads, so it fails while cases 0 and 2 run.
const PARTIAL: &str = r#"
title = "one failing case"
[model]
kind = "rotor"
blades = 3
hub = { mass = 629.0 }
bearing = { mass = 2222.0 }
bearing_radius = 0.2
root = "x-axis"
speed = 0.0
blade = { length = 6.0, elements = 2, section = { kind = "rectangle", chord = 0.6, thickness = 0.2 } }
[[case]]
subcase = "rest"
[[case]]
subcase = "one Newton iteration"
model = { loads = { kind = "follower", out_of_plane = 725630.0, in_plane = 439010.0 } }
solver = { newton_max_iterations = 1 }
[[case]]
subcase = "spinning"
model = { speed = 3.0 }
"#;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

#[test]
fn a_failing_case_leaves_the_others_written_and_exits_2() {
    let dir = scratch("partial");
    let f = write(&dir, "partial.toml", PARTIAL);
    let out = dir.join("out");
    let o = study(&[f.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("case[1] (\"one Newton iteration\")"), "{e}");
    assert!(e.contains("solver.newton_max_iterations"), "{e}");
    let r = json(&out.join("results.json"));
    let cases = r["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 2);
    assert_eq!(cases[0]["subcase"], "rest");
    assert_eq!(cases[1]["subcase"], "spinning");
    let failed = r["failed"].as_array().unwrap();
    assert_eq!(failed.len(), 1);
    assert_eq!(failed[0]["row"], 1);
    assert_eq!(failed[0]["case"], 1);
    assert_eq!(failed[0]["field"], "solver.newton_max_iterations");
    assert!(failed[0]["error"]
        .as_str()
        .unwrap()
        .contains("did not converge"));
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        md.contains("## Failed rows") && md.contains("1 failed"),
        "{md}"
    );
    assert!(
        md.contains("| 1 | one Newton iteration |"),
        "the failed row keeps its place"
    );
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(html.contains("id=\"failed-rows\""));
}

#[test]
fn a_study_whose_every_row_fails_writes_nothing_and_exits_1() {
    let dir = scratch("all_failed");
    let out = dir.join("out");
    // a good run first
    let good = write(
        &dir,
        "good.toml",
        &PARTIAL.replace("newton_max_iterations = 1", "newton_max_iterations = 60"),
    );
    assert_eq!(
        study(&[good.to_str().unwrap(), "--out", out.to_str().unwrap()])
            .status
            .code(),
        Some(0)
    );
    let before = std::fs::read(out.join("results.json")).unwrap();
    // then a study whose only case fails at run time
    let bad = write(
        &dir,
        "bad.toml",
        r#"
title = "fails"
[solver]
newton_max_iterations = 1
[model]
kind = "rotor"
blades = 3
hub = { mass = 629.0 }
bearing = { mass = 2222.0 }
bearing_radius = 0.2
root = "x-axis"
speed = 0.0
blade = { length = 6.0, elements = 2, section = { kind = "rectangle", chord = 0.6, thickness = 0.2 } }
loads = { kind = "follower", out_of_plane = 725630.0, in_plane = 439010.0 }
[[case]]
subcase = "one Newton iteration"
"#,
    );
    let o = study(&[bad.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("every row failed") && e.contains("are unchanged"),
        "{e}"
    );
    assert_eq!(std::fs::read(out.join("results.json")).unwrap(), before);
}

#[test]
fn a_directory_the_program_did_not_write_is_refused_before_running() {
    let dir = scratch("foreign");
    let mine = dir.join("thesis");
    std::fs::create_dir_all(&mine).unwrap();
    std::fs::write(mine.join("chapter1.tex"), "precious").unwrap();
    let f = root().join("studies/examples/rotor_4_blades.toml");
    for args in [
        vec![f.to_str().unwrap(), "--out", mine.to_str().unwrap()],
        vec![
            f.to_str().unwrap(),
            "--out",
            dir.join("out").to_str().unwrap(),
            "--export-matrices",
            mine.to_str().unwrap(),
        ],
    ] {
        let o = study(&args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{e}");
        assert!(e.contains("not written by this program"), "{e}");
    }
    assert_eq!(
        std::fs::read_to_string(mine.join("chapter1.tex")).unwrap(),
        "precious"
    );
    assert!(
        !dir.join("out").exists(),
        "a refused export leaves no main outputs"
    );
    // `--out ""` is refused, not the current directory
    let o = study(&[f.to_str().unwrap(), "--out", ""]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("empty path"));
}

#[test]
fn exports_and_results_appear_together() {
    let dir = scratch("together");
    let out = dir.join("out");
    let m = out.join("matrices");
    let f = root().join("studies/examples/rotor_4_blades.toml");
    let o = study(&[
        f.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--export-matrices",
        m.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let mtx = std::fs::read_dir(&m).unwrap().count();
    assert_eq!(mtx, 5 * 3, "A, E and a map per row");
    assert!(out.join(".rotorfrm-output").is_file());
    // rerun without exports: the set is replaced whole (no stale matrices)
    let o = study(&[f.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0));
    assert!(
        !m.exists(),
        "the previous export belonged to the previous set"
    );
}

#[test]
fn devices_and_large_files_are_refused() {
    let o = study(&["/dev/zero"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("not a regular file"), "{e}");
    let dir = scratch("large");
    let big = write(
        &dir,
        "big.toml",
        &format!("title = \"x\"\n# {}\n", "x".repeat(2 << 20)),
    );
    let o = study(&[big.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("larger than 1048576 bytes"),
        "{}",
        stderr(&o)
    );
    // a deeply nested array: the message does not echo the whole line
    let deep = write(
        &dir,
        "deep.toml",
        &format!("title = {}{}\n", "[".repeat(100_000), "]".repeat(100_000)),
    );
    let o = study(&[deep.to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{}", &e[..e.len().min(400)]);
    assert!(e.len() < 2000, "the message echoes {} bytes", e.len());
}

#[test]
fn the_pool_fits_the_address_space_limit() {
    // faer's matrix products reserve ~2 × L3 of virtual memory per thread: under
    // `ulimit -v 4000000` four requested threads are lowered to what fits, and the
    // 4-blade example runs (before: "memory allocation of 1006632960 bytes failed")
    let dir = scratch("ulimit");
    let out = dir.join("out");
    let f = root().join("studies/examples/rotor_4_blades.toml");
    let o = Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 4000000; exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_study"))
        .args([
            f.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--threads",
            "64",
        ])
        .current_dir(root())
        .output()
        .unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{e}");
    let l3 = rotorfrm::host::l3_cache_bytes().unwrap_or(0);
    if let Some(budget) = rotorfrm::run::pool::thread_budget(Some(4_000_000 * 1024), Some(l3)) {
        if budget < 64 {
            assert!(
                e.contains(&format!("{budget} analysis thread(s) instead of 64")),
                "{e}"
            );
        }
    }
}

#[test]
fn report_reads_the_checkout_it_runs_in() {
    let o = Command::new(env!("CARGO_BIN_EXE_report"))
        .arg("--help")
        .output()
        .unwrap();
    let h = String::from_utf8_lossy(&o.stdout);
    assert!(
        h.contains("--root DIR") && h.contains("current directory"),
        "{h}"
    );
    // run from a directory that is not a checkout: refused (never the compile-time path)
    let dir = scratch("not_a_checkout");
    let o = Command::new(env!("CARGO_BIN_EXE_report"))
        .current_dir(&dir)
        .output()
        .unwrap();
    let e = stderr(&o);
    assert!(!o.status.success());
    assert!(e.contains("is not a rotorfrm checkout"), "{e}");
    let o = Command::new(env!("CARGO_BIN_EXE_report"))
        .args(["--root", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(stderr(&o).contains(&format!("{} is not a rotorfrm checkout", dir.display())));
}
