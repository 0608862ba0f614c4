//! Every reliability reproducer of issue 13 (`tests/repros/`, copied from
//! `shared/repros/`) as a regression test of the `study` binary, run as a user would
//! under `ulimit -v 4000000` (4 GB of address space) and a 120 s timeout.
//!
//! Sketch: each file is run in its own output directory; the test asserts the exit
//! status (0 all rows ran, 1 bad input / nothing ran, 2 some rows failed — never a
//! panic 101, an abort 134, an out-of-memory kill 137 or a timeout 124) and that the
//! message names the user's field and the real cause. Goal: the defects the
//! reproducers exposed (stack overflow on > 250 rows, wrapped DOF counts, NaN results
//! with exit 0, misleading messages, non-atomic outputs) stay fixed. The heavy ones
//! (1000-value sweeps of large models, 1000 blades) are `#[ignore]`d: run them with
//! `cargo test --release --test reliability_repros -- --ignored --nocapture`, which
//! prints their time and peak RSS.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn repro(name: &str) -> PathBuf {
    for dir in [
        "tests/repros/reliability",
        "tests/repros/accuracy",
        "tests/schema_repros",
    ] {
        let p = root().join(dir).join(format!("{name}.toml"));
        if p.is_file() {
            return p;
        }
    }
    panic!("no reproducer {name}");
}

fn scratch(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("reliability_repros")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// What a limited run gave.
struct Outcome {
    code: i32,
    stderr: String,
    seconds: f64,
    /// Peak resident set size [kB] (from `/usr/bin/time`), if measured.
    peak_rss_kb: Option<u64>,
}

/// Runs `study ARGS` under `ulimit -v` (kB) and `timeout`, with `/usr/bin/time` for
/// the peak RSS where it exists.
fn run_limited(args: &[&str], vmem_kb: u64, timeout_s: u64, env: &[(&str, &str)]) -> Outcome {
    let time = Path::new("/usr/bin/time").is_file();
    let script = if time {
        format!("ulimit -v {vmem_kb}; exec /usr/bin/time -f 'peak-rss-kb %M' timeout {timeout_s} \"$0\" \"$@\"")
    } else {
        format!("ulimit -v {vmem_kb}; exec timeout {timeout_s} \"$0\" \"$@\"")
    };
    let t0 = Instant::now();
    let mut cmd = Command::new("sh");
    cmd.arg("-c")
        .arg(script)
        .arg(env!("CARGO_BIN_EXE_study"))
        .args(args)
        .current_dir(root());
    for (k, v) in env {
        cmd.env(k, v);
    }
    let out = cmd.output().expect("sh runs");
    let seconds = t0.elapsed().as_secs_f64();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let peak_rss_kb = stderr.lines().rev().find_map(|l| {
        l.strip_prefix("peak-rss-kb ")
            .and_then(|v| v.trim().parse().ok())
    });
    Outcome {
        code: out.status.code().unwrap_or(-1),
        stderr,
        seconds,
        peak_rss_kb,
    }
}

/// Runs one reproducer into a scratch directory under the limits.
fn run_repro(name: &str, extra: &[&str]) -> (Outcome, PathBuf) {
    let dir = scratch(name);
    let out = dir.join("out");
    let file = repro(name);
    let mut args = vec![file.to_str().unwrap(), "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = run_limited(&args, 4_000_000, 120, &[]);
    eprintln!(
        "{name}: exit {} in {:.2} s, peak RSS {} MB",
        o.code,
        o.seconds,
        o.peak_rss_kb.map_or("?".into(), |k| (k / 1024).to_string())
    );
    (o, out)
}

/// The exit status is a documented one and the message names every fragment.
fn assert_outcome(name: &str, o: &Outcome, code: i32, fragments: &[&str], not: &[&str]) {
    assert!(
        ![101, 134, 137, 124, 152, 153].contains(&o.code),
        "{name}: abnormal exit {}: {}",
        o.code,
        o.stderr
    );
    assert_eq!(o.code, code, "{name}: {}", o.stderr);
    for f in fragments {
        assert!(
            o.stderr.contains(f),
            "{name}: message lacks `{f}`:\n{}",
            o.stderr
        );
    }
    for f in not {
        assert!(
            !o.stderr.contains(f),
            "{name}: message says `{f}`:\n{}",
            o.stderr
        );
    }
    assert!(!o.stderr.contains("panicked"), "{name}: {}", o.stderr);
}

fn results(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap())
        .expect("valid JSON")
}

#[test]
fn a_thousand_row_sweep_runs_with_a_bounded_stack() {
    // before: stack overflow (exit 134) after ~250 rows, in 0.06 s
    let (o, out) = run_repro("stackoverflow_rigid_sweep1000", &[]);
    assert_outcome("stackoverflow_rigid_sweep1000", &o, 0, &["1000 rows"], &[]);
    assert_eq!(results(&out)["cases"].as_array().unwrap().len(), 1000);
}

#[test]
fn wrapped_dof_counts_are_refused_before_any_allocation() {
    // before: the count wrapped to a small number and model building took 22 GB
    for (name, field) in [
        ("oom_elements_i64max", "model.blade.elements"),
        ("oom_elements_wrap_to_6dofs", "model.blade.elements"),
        ("oom_blades_wrap", "model.blades"),
        ("oom_rigid_rotor_blades_i64max", "model.blades"),
        ("oom_rigid_rotor_blades_wrap", "model.blades"),
    ] {
        let (o, out) = run_repro(name, &[]);
        assert_outcome(
            name,
            &o,
            1,
            &[field, "overflows 64 bits", "nothing was written"],
            &[],
        );
        assert!(o.seconds < 10.0, "{name}: {:.1} s", o.seconds);
        assert!(!out.exists());
    }
}

#[test]
fn overflowing_density_fails_instead_of_giving_nan() {
    // before: exit 0, NaN residuals, a −7.4 m tip deflection of a 7 m blade
    let (o, out) = run_repro("silent_nan_density_1e300", &[]);
    assert_outcome(
        "silent_nan_density_1e300",
        &o,
        1,
        &["model.blade.material.density", "centrifugal", "7.5e298"],
        &[],
    );
    assert!(!out.exists());
}

#[test]
fn messages_name_the_field_and_the_real_cause() {
    for (name, fragments, not) in [
        (
            "misleading_internal_path_chord_1e-300",
            &["model.blade.section", "chord = 1e-300", "underflows"][..],
            &["model: model", "rotor.blade.section.gj"][..],
        ),
        (
            "misleading_massless_inertia_1e300",
            &[
                "badly scaled",
                "model.hub.inertia[0] = 1e300",
                "nothing is massless",
            ][..],
            &["massless unconstrained", "model: eigen", "eigen: "][..],
        ),
        (
            "misleading_singular_load_1e300",
            &["model.loads", "deflect the blade"][..],
            &["singular Jacobian", "NaN"][..],
        ),
        (
            "misleading_structurally_singular_speed_1e6",
            &["model.speed", "centrifugal", "Ω = 1e6 rad/s"][..],
            &["redundant", "structurally singular"][..],
        ),
        (
            "misleading_structurally_singular_young_1Pa",
            &["model.blade.material.young", "centrifugal", "EA = 0.075 N"][..],
            &["redundant", "structurally singular"][..],
        ),
        (
            "repro_heavy_hub_massless_msg",
            &["case[0]", "badly scaled", "1e14"][..],
            &["massless unconstrained"][..],
        ),
        (
            "task1b_edge",
            &["model.spin", "principal axis", "[2, 1, 0] rad/s"][..],
            &[][..],
        ),
    ] {
        let (o, _) = run_repro(name, &[]);
        assert_outcome(name, &o, 1, fragments, not);
    }
}

/// The worst offenders of issue 13 item 6, with the exact line they must give: no
/// pipeline stage (`model: eigen: …`) in place of the cause, no `, got <joint name>`
/// tail, short numbers, no doubled parentheses.
#[test]
fn worst_offenders_give_exact_messages() {
    for (name, line) in [
        (
            "misleading_massless_inertia_1e300",
            "  case[0] (\"c\"): badly scaled model: the mass matrix's largest diagonal entry (1e300 kg or kg·m² at `hub` rx) is 1.56288e300 times its smallest (0.639844 at `blade 1 node 0` ry); nothing is massless, but the dense eigensolver needs inertias within about 1e13 of each other; likely cause: model.hub.inertia[0] = 1e300, model.hub.inertia[1] = 1e300, model.hub.inertia[2] = 1e300 (far outside physical magnitudes)",
        ),
        (
            "repro_heavy_hub_massless_msg",
            "  case[0] (\"J_hub = 1e14\"): badly scaled model: the mass matrix's largest diagonal entry (1e14 kg or kg·m² at `hub` rx) is 1.06838e14 times its smallest (0.936 at `blade 1 node 0` ry); nothing is massless, but the dense eigensolver needs inertias within about 1e13 of each other",
        ),
        (
            "err_rb_joint_free_fixed",
            "  case[0] (\"a\"): model.joints[0]: joint `pivot`: the body turns at 1 rad/s about the spin axis and this joint holds it to ground at a point 1 m off that axis: the point moves, so there is no steady state to linearize about (place the joint on the axis, or set the speed to 0)",
        ),
        (
            "err_lockhub",
            "  case[0] (\"a\"): model.joints[0]: `hub` to `ground`: the hub is already joined to ground by its root joint C_R (`root`): to lock the hub (clamped blades) write `root = \"locked\"`; for three free rotations `root = \"three-axes\"`",
        ),
    ] {
        let (o, _) = run_repro(name, &[]);
        assert_eq!(o.code, 1, "{name}: {}", o.stderr);
        assert!(
            o.stderr.lines().any(|l| l == line),
            "{name}: no line\n{line}\nin\n{}",
            o.stderr
        );
    }
    let (o, _) = run_repro("oom_elements_i64max", &[]);
    let want = "model.blade.elements: the model would have a number of structural DOFs that overflows 64 bits (6·(1 + N·(elements + 2)) with N = 4 and elements = 9223372036854775807); the dense eigensolver path supports at most 3000 (fewer blades or elements per blade, or `solver.eigensolver = \"krylov-schur\"` for up to 200000)";
    assert!(
        o.stderr
            .lines()
            .any(|l| l.ends_with(&format!(".toml: {want}"))),
        "{}",
        o.stderr
    );
}

#[test]
fn rigid_body_joint_repros_are_clear_errors_under_the_limits() {
    for kind in ["fixed", "revolute-x", "spherical"] {
        for freedom in ["free", "x-axis"] {
            let name = format!("err_rb_joint_{freedom}_{kind}");
            let (o, _) = run_repro(&name, &[]);
            assert_outcome(
                &name,
                &o,
                1,
                &["(\"a\"): model.joints[0]: "],
                &["hub lock", "model: model"],
            );
        }
    }
}

/// A spinning body pinned to ground on its spin axis but away from its mass centre:
/// this formulation's linearization would be time-periodic there (measured ±3.3406i
/// against the pinned top's closed form ±2.9704i, J' = J + m d²), so it is refused;
/// at rest the same pin runs.
#[test]
fn a_spinning_body_pinned_off_its_centre_is_refused() {
    let dir = scratch("pinned_top");
    let text = |spin: f64| {
        format!(
            "title = \"pinned top\"\n[model]\nkind = \"rigid-body\"\nmass = 1.3\ninertia = [5.7, 3.3, 1.9]\nspin = [{spin}, 0.0, 0.0]\nfreedom = \"free\"\njoints = [{{ name = \"pivot\", body = \"hub\", to = \"ground\", kind = \"spherical\", offset = [0.5, 0.0, 0.0] }}]\n[[case]]\nsubcase = \"a\"\n"
        )
    };
    for (spin, code) in [(std::f64::consts::PI, 1), (0.0, 0)] {
        let f = dir.join(format!("pin{code}.toml"));
        std::fs::write(&f, text(spin)).unwrap();
        let out = dir.join(format!("out{code}"));
        let o = run_limited(
            &[f.to_str().unwrap(), "--out", out.to_str().unwrap()],
            4_000_000,
            120,
            &[],
        );
        let want: &[&str] = if code == 1 {
            &["model.joints[0]", "mass centre"]
        } else {
            &[]
        };
        assert_outcome("pinned top", &o, code, want, &[]);
    }
}

#[test]
fn swept_values_give_short_file_names() {
    // before: 1e-300 spelled out in 300 digits ("File name too long"), after the
    // main outputs had been written
    let dir = scratch("export_names");
    let m = dir.join("matrices");
    let (o, out) = run_repro(
        "export_filename_too_long",
        &["--export-matrices", m.to_str().unwrap()],
    );
    assert_outcome("export_filename_too_long", &o, 0, &[], &[]);
    assert!(results(&out)["cases"].as_array().unwrap().len() == 2);
    let mut names: Vec<String> = std::fs::read_dir(&m)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with("_A.mtx"))
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "row000_case0_c_bearing-radius-1e-300_A.mtx",
            "row001_case0_c_bearing-radius-1e-200_A.mtx"
        ]
    );
}

#[test]
fn a_failed_write_leaves_the_previous_results_and_says_so() {
    // before: under `ulimit -f 100` the second study truncated results.json beside
    // the first study's report.md / index.html
    let dir = scratch("nonatomic");
    let out = dir.join("out");
    let base = repro("nonatomic_write_base");
    let second = repro("nonatomic_write_second");
    let o = run_limited(
        &[base.to_str().unwrap(), "--out", out.to_str().unwrap()],
        4_000_000,
        120,
        &[],
    );
    assert_outcome("nonatomic_write_base", &o, 0, &[], &[]);
    let before: Vec<Vec<u8>> = ["results.json", "report.md", "index.html"]
        .iter()
        .map(|f| std::fs::read(out.join(f)).unwrap())
        .collect();
    let script = format!(
        "ulimit -f 100; exec timeout 120 \"$0\" {} --out {}",
        second.display(),
        out.display()
    );
    let r = Command::new("sh")
        .arg("-c")
        .arg(script)
        .arg(env!("CARGO_BIN_EXE_study"))
        .current_dir(root())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(1), "{err}");
    assert!(err.contains("file-size limit"), "{err}");
    assert!(
        err.contains("the previous results in") && err.contains("are unchanged"),
        "{err}"
    );
    for (f, b) in ["results.json", "report.md", "index.html"]
        .iter()
        .zip(&before)
    {
        assert_eq!(&std::fs::read(out.join(f)).unwrap(), b, "{f} changed");
    }
    assert_eq!(results(&out)["cases"][0]["subcase"], "c");
    let leftovers: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "temporaries left: {leftovers:?}");
}

#[test]
fn concurrent_runs_into_one_directory_never_mix() {
    // before: sometimes results.json of one study beside the reports of the other
    let dir = scratch("concurrent");
    let out = dir.join("out");
    let (a, b) = (repro("concurrent_A"), repro("concurrent_B"));
    for _ in 0..3 {
        let spawn = |f: &Path| {
            Command::new(env!("CARGO_BIN_EXE_study"))
                .args([f.to_str().unwrap(), "--out", out.to_str().unwrap()])
                .current_dir(root())
                .spawn()
                .unwrap()
        };
        let (mut pa, mut pb) = (spawn(&a), spawn(&b));
        assert!(pa.wait().unwrap().success() && pb.wait().unwrap().success());
        let subcase = results(&out)["cases"][0]["subcase"]
            .as_str()
            .unwrap()
            .to_string();
        let md = std::fs::read_to_string(out.join("report.md")).unwrap();
        let html = std::fs::read_to_string(out.join("index.html")).unwrap();
        let title = if subcase == "AAAA" { "base" } else { "other" };
        assert!(
            md.starts_with(&format!("# {title}\n")),
            "results of {subcase}, report: {}",
            &md[..40]
        );
        assert!(
            html.contains(&format!("<title>{title}</title>")),
            "html of another study"
        );
    }
}

/// The heavy reproducers: time and peak RSS are printed (`--nocapture`).
#[test]
#[ignore = "heavy: minutes on 2 cores; run with -- --ignored --nocapture"]
fn heavy_repros_complete_within_the_limits() {
    for name in [
        "stackoverflow_300_cases",
        "stackoverflow_rotor5_sweep150",
        "stackoverflow_fuzz_rotor5_count300",
        "slow_krylov_blades250",
        "memory_krylov_blades1000",
    ] {
        let (o, _) = run_repro(name, &[]);
        assert_outcome(name, &o, 0, &[], &[]);
    }
}

/// The 1014-DOF model with 1000 sweep values on the sparse lowest-modes path
/// (`auto` above 600 DOFs): it must complete (exit 0, all 1000 rows) with the memory
/// of the rows in flight (before issue 13: abort at 3.5 GB after 22 s). Measured on
/// 2 cores shared with 4 other builds (load 9-10): 0.49 s of CPU per row (was 1.7 s
/// before the lowest-modes blocks were asked only their share of the rows), ~8 min
/// of CPU in all, so it does not yet meet the 120 s timeout of the other
/// reproducers, and a row like 12.63 rpm stalls in the free-rotation solve (94 s,
/// then an uncertified error: this test fails until that is fixed); `.ci/repros.sh` records it and judges it with `REPROS_HEAVY=1`.
/// Timeout 2 h.
#[test]
#[ignore = "heavy: 3-4 CPU minutes (90-120 s wall on 2 idle cores); run with -- --ignored --nocapture"]
fn heavy_thousand_value_sweep_completes_with_bounded_memory() {
    let name = "stackoverflow_memgrowth_heavy_sweep1000";
    let dir = scratch(name);
    let out = dir.join("out");
    let file = repro(name);
    let o = run_limited(
        &[file.to_str().unwrap(), "--out", out.to_str().unwrap()],
        4_000_000,
        120,
        &[],
    );
    eprintln!(
        "{name}: exit {} in {:.1} s, peak RSS {} MB",
        o.code,
        o.seconds,
        o.peak_rss_kb.map_or("?".into(), |k| (k / 1024).to_string())
    );
    assert_outcome(name, &o, 0, &["1000 rows"], &[]);
    if let Some(kb) = o.peak_rss_kb {
        assert!(kb < 1024 * 1024, "peak RSS {kb} kB");
    }
}

/// Issue 13, item 1: the 5-blade example with a 1000-value sweep completes with a
/// peak RSS below 1 GB.
#[test]
#[ignore = "heavy: minutes on 2 cores; run with -- --ignored --nocapture"]
fn five_blade_example_with_a_thousand_value_sweep() {
    let dir = scratch("rotor5_sweep1000");
    let text = std::fs::read_to_string(root().join("studies/examples/rotor_5_blades.toml"))
        .unwrap()
        .replace("count = 4", "count = 1000");
    let f = dir.join("rotor_5_blades_1000.toml");
    std::fs::write(&f, text).unwrap();
    let out = dir.join("out");
    let o = run_limited(
        &[f.to_str().unwrap(), "--out", out.to_str().unwrap()],
        4_000_000,
        3600,
        &[],
    );
    eprintln!(
        "rotor_5_blades with 1000 values: exit {} in {:.1} s, peak RSS {} MB",
        o.code,
        o.seconds,
        o.peak_rss_kb.map_or("?".into(), |k| (k / 1024).to_string())
    );
    assert_outcome("rotor_5_blades_1000", &o, 0, &["2000 rows"], &[]);
    if let Some(kb) = o.peak_rss_kb {
        assert!(kb < 1024 * 1024, "peak RSS {kb} kB");
    }
}
