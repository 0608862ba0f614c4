use super::context::DASH;
use super::*;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A report context with no studies, only the performance section.
fn with_performance(p: PerformanceContext) -> crate::report::context::ReportContext {
    let mut ctx = crate::report::context::build(&[], &[], "0".into());
    ctx.performance = Some(p);
    ctx
}

#[test]
fn committed_files_parse() {
    let b = load(&root()).unwrap().expect("committed benchmark files");
    let s = b.scaling.as_ref().unwrap();
    assert_eq!(
        s.cases
            .iter()
            .map(|c| c.elements_per_blade)
            .collect::<Vec<_>>(),
        [10, 30, 100, 300, 1000, 3000]
    );
    assert!(s.cases.iter().filter(|c| c.dense.is_some()).count() >= 2);
    assert!(s.krylov_total_fit.is_some());
    let p = b.peers.as_ref().unwrap();
    assert_eq!(p.pencils.len(), s.cases.len());
    assert!(p.pencils.iter().any(|c| c.scipy_eig_lapack.is_none()));
    for c in &p.pencils {
        // every pencil has both peers' best configuration, recorded by name, and the
        // naive configurations among those tried — or no best, when no configuration
        // of that peer agreed with ours (every one then says why)
        for (best, cs) in [
            (&c.arpack_best_config, &c.configurations.arpack),
            (&c.slepc_best_config, &c.configurations.slepc),
        ] {
            assert!(cs.values().any(|r| r.naive));
            let Some(best) = best.as_ref() else {
                assert!(cs.values().all(|r| r.status != "ok"), "{}", c.order);
                continue;
            };
            let best = cs.get(best).unwrap();
            assert_eq!(best.status, "ok");
            assert!(best.fill.is_some() && best.ordering_used.is_some());
        }
    }
    let ctx = context(Some(&b));
    assert!(ctx.missing.is_empty());
    // a pencil without a best configuration is explained in the findings
    for c in p.pencils.iter().filter(|c| c.arpack_best_config.is_none()) {
        let o = super::context::order(c.order);
        assert!(
            ctx.findings
                .iter()
                .any(|f| f.starts_with(&format!("At order {o} no configuration of a peer agreed"))),
            "{o}"
        );
    }
    // the findings say so exactly when the committed run shared the machine (a
    // 1-minute load average above the CPU count)
    let peak = p
        .pencils
        .iter()
        .flat_map(|c| c.load_average_during.iter())
        .filter_map(|l| l.as_ref().and_then(|l| l.first().copied()))
        .fold(0.0_f64, f64::max);
    assert_eq!(
        ctx.findings
            .iter()
            .any(|f| f.contains("shared the machine")),
        peak > p.nproc.unwrap() as f64,
        "peak load {peak}"
    );
    assert_eq!(ctx.scaling.as_ref().unwrap().rows.len(), 6);
    assert_eq!(ctx.scaling.as_ref().unwrap().rows[5].dense_total, DASH);
    assert_eq!(ctx.targets.len(), 4);
    // the order of the largest pencil as the file has it
    assert!(
        ctx.targets[1].contains("108\u{202F}125"),
        "{}",
        ctx.targets[1]
    );
    let (md, html) = crate::report::paper::render_context(&with_performance(ctx)).unwrap();
    assert!(html.contains("<h2 id=\"solver-performance\">Solver performance</h2>"));
    assert!(md.contains("## Solver performance\n"));
    for text in [&md, &html] {
        assert!(text.contains(&s.machine) && !text.contains("has not been run"));
        assert!(text.contains("scaling.svg") && text.contains("peers.svg"));
        assert!(text.contains("How to reproduce the peers"));
        assert!(text.contains("superlu_colamd_default") && text.contains("mumps_automatic"));
    }
}

/// A two-pencil peers file whose naive configurations are 100× slower than the best.
fn synthetic() -> Peers {
    let pencil = |order: u64, ours: f64, best: f64| {
        serde_json::json!({
            "elements_per_blade": 1, "order": order, "nnz_a": 10, "shift": 0.05,
            "nev": 6, "ncv": 12, "tol": 1e-10,
            "ours_krylov_schur": ours, "ours_lower_bound_faer": ours / 2.0,
            "ours_over_lower_bound_faer": 2.0,
            "arpack_best": best, "arpack_best_config": "umfpack",
            "arpack_best_over_ours": best / ours,
            "slepc_best": 2.0 * best, "slepc_best_config": "mumps_qamd",
            "slepc_best_over_ours": 2.0 * best / ours,
            "naive_arpack": 100.0 * best, "naive_slepc": 100.0 * best,
            "configurations": {
                "arpack": {
                    "umfpack": {"status": "ok", "total": best, "fill": 100},
                    "superlu_colamd_default": {"status": "ok", "naive": true,
                                               "total": 100.0 * best, "fill": 5000}
                },
                "slepc": {
                    "mumps_qamd": {"status": "ok", "total": 2.0 * best, "fill": 200},
                    "mumps_automatic": {"status": "ok", "naive": true,
                                        "total": 100.0 * best, "fill": 9000}
                }
            },
            "lower_bounds": {"umfpack_ctypes": {"config": "umfpack", "seconds": best / 3.0}}
        })
    };
    let v = serde_json::json!({
        "command": "bash bench/peers.sh",
        "pencils": [pencil(20_000, 1.0, 0.5), pencil(120_000, 1.0, 4.0)]
    });
    parse(&v.to_string(), PEERS_FILE).unwrap()
}

#[test]
fn findings_and_targets_use_the_best_configurations() {
    let p = synthetic();
    let mut f = vec![];
    findings::peer_findings(&p, &mut f);
    let text = f.join("\n");
    // the largest pencil: best ARPACK 4 s, best SLEPc 8 s, ours 1 s
    assert!(
        text.contains("4.00× faster than the best ARPACK (umfpack)"),
        "{text}"
    );
    assert!(
        text.contains("8.00× faster than the best SLEPc (mumps_qamd)"),
        "{text}"
    );
    // the naive 400 s is never a ratio to ours, only to the peer's best
    assert!(!text.contains("400×"), "{text}");
    assert!(
        text.contains("naive ARPACK up to 100× its best configuration"),
        "{text}"
    );
    assert!(
        text.contains("fill ratio against the best configuration 50.0×"),
        "{text}"
    );
    // where a best-configured peer is faster, the findings say so
    assert!(
        text.contains("The best-configured ARPACK is faster than ours at order 20\u{202F}000 (umfpack, ours 2.00× slower)"),
        "{text}"
    );
    let mut t = vec![];
    findings::peer_targets(&p, &mut t);
    assert!(
        t[0].contains("missed at order 20\u{202F}000 (0.500×"),
        "{}",
        t[0]
    );
    assert!(
        t[1].contains("met at the only pencil measured, order 120\u{202F}000 (4.00×)"),
        "{}",
        t[1]
    );
    assert!(t[2].contains("missed at both pencils"), "{}", t[2]);
    // the tables: main rows carry the best, the naive table the defaults
    let ctx = context::peers_context(&p);
    assert_eq!(ctx.rows[1].arpack, "4.00");
    assert_eq!(ctx.rows[1].arpack_config, "umfpack");
    assert_eq!(ctx.naive_rows[1].arpack, "400");
    assert!(
        ctx.naive_rows[1].arpack_fill.contains("50.0×"),
        "{}",
        ctx.naive_rows[1].arpack_fill
    );
    // every configuration, fastest first per peer
    let names: Vec<&str> = ctx.config_rows[..2]
        .iter()
        .map(|r| r.config.as_str())
        .collect();
    assert_eq!(names, ["umfpack", "superlu_colamd_default"]);
    assert_eq!(ctx.config_rows[1].naive, "naive");
}

#[test]
fn missing_files_give_none_and_the_commands() {
    let dir = std::env::temp_dir().join(format!("rotorfrm-bench-none-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    assert!(load(&dir).unwrap().is_none());
    let ctx = context(None);
    assert!(ctx.scaling.is_none() && ctx.peers.is_none());
    assert_eq!(ctx.missing[0].command, SCALING_COMMAND);
    assert_eq!(ctx.missing[1].command, PEERS_COMMAND);
    // the rendered section says so, with the commands
    let (md, html) = crate::report::paper::render_context(&with_performance(ctx)).unwrap();
    for text in [&md, &html] {
        assert!(text.contains("has not been run"));
        assert!(text.contains(SCALING_COMMAND) && text.contains(PEERS_COMMAND));
    }
    assert!(figures(None).unwrap().is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn malformed_files_name_file_and_field() {
    let text = std::fs::read_to_string(root().join(SCALING_FILE)).unwrap();
    // a string where a time is expected
    let bad = text.replacen("\"total\": ", "\"total\": \"fast\", \"x\": ", 1);
    let e = parse::<Scaling>(&bad, SCALING_FILE)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with(SCALING_FILE), "{e}");
    assert!(e.contains("`cases[0].krylov.total`"), "{e}");
    // a required field removed from the third case
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["cases"][2].as_object_mut().unwrap().remove("order");
    let bad = serde_json::to_string_pretty(&v).unwrap();
    let e = parse::<Scaling>(&bad, SCALING_FILE)
        .unwrap_err()
        .to_string();
    assert!(e.contains("`cases[2]`") && e.contains("order"), "{e}");
    let e = parse::<Peers>("{\"pencils\": [", PEERS_FILE)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(PEERS_FILE) && e.contains("`pencils[0]`"),
        "{e}"
    );
    // a configuration's fill that is not a number names its path
    let text = std::fs::read_to_string(root().join(PEERS_FILE)).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["pencils"][1]["configurations"]["slepc"]["umfpack"]["fill"] = "many".into();
    let e = parse::<Peers>(&serde_json::to_string_pretty(&v).unwrap(), PEERS_FILE)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("`pencils[1].configurations.slepc.umfpack.fill`"),
        "{e}"
    );
    // a malformed file on disk is an error of load
    let dir = std::env::temp_dir().join(format!("rotorfrm-bench-bad-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("bench")).unwrap();
    std::fs::write(dir.join(PEERS_FILE), "{\"command\": 3}").unwrap();
    let e = load(&dir).unwrap_err().to_string();
    assert!(e.contains(PEERS_FILE) && e.contains("`command`"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn figures_have_one_series_per_path() {
    let b = load(&root()).unwrap().unwrap();
    let figs = figures(Some(&b)).unwrap();
    assert_eq!(
        figs.iter().map(|f| f.0.as_str()).collect::<Vec<_>>(),
        [SCALING_FIGURE, PEERS_FIGURE]
    );
    let s = b.scaling.as_ref().unwrap();
    let svg = &figs[0].1;
    for label in SCALING_SERIES {
        // once in the legend (the marker group carries it as data-label too)
        assert_eq!(svg.matches(&format!(">\n{label}\n<")).count(), 1, "{label}");
    }
    // one circle per Krylov–Schur point plus the legend sample
    assert_eq!(svg.matches("<circle").count(), s.cases.len() + 1);
    assert!(svg.contains("time (s)") && svg.contains("pencil order"));
    let svg = &figs[1].1;
    for label in PEERS_SERIES {
        // once in the legend (the marker group carries it as data-label too)
        assert_eq!(svg.matches(&format!(">\n{label}\n<")).count(), 1, "{label}");
    }
    assert_eq!(figures(Some(&b)).unwrap(), figs, "deterministic");
}
