//! Golden values of every paper table, and the `report/results.json` contract.
//!
//! The report is generated once into a temporary directory; its `results.json` is
//! checked against the contract of issue 2 and against `tests/golden/tables.json`
//! (regenerate only explicitly: `UPDATE_GOLDEN=1 cargo test --release --test
//! golden_tables`). Tolerances: values with |λ| ≥ 0.02 to 1e-5 relative (ten times
//! below the paper's four printed digits; the flexible rotor's pencil has ‖A‖ ≈ 1e8, and
//! the Newton tolerance and the linear solver move its eigenvalues by up to ~1e-6); values below
//! 0.02 are numerical noise of a defective zero pair and must stay below 0.02.

use serde_json::Value;
use std::path::PathBuf;
use std::sync::OnceLock;

fn generated() -> &'static Value {
    static OUT: OnceLock<Value> = OnceLock::new();
    OUT.get_or_init(|| {
        let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
        // as the report binary runs (its pool sets faer sequential): the same numbers
        // as the committed report/results.json
        faer::set_global_parallelism(faer::Par::Seq);
        let out = std::env::temp_dir().join(format!("rotorfrm-golden-{}", std::process::id()));
        rotorfrm::report::generate::generate(&root, &out).unwrap();
        let v: Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap())
                .unwrap();
        for f in [
            "index.html",
            "report.md",
            "figures/table1.svg",
            "figures/table6.svg",
            "timing.json",
        ] {
            assert!(out.join(f).exists(), "{f} missing");
        }
        // every row of a table figure has a legend label of its own (Table 1's six
        // rows were all labelled "Ri")
        for t in 1..=6 {
            let svg = std::fs::read_to_string(out.join(format!("figures/table{t}.svg"))).unwrap();
            let labels: Vec<&str> = svg
                .split("</text>")
                .filter_map(|chunk| chunk.rsplit('>').next())
                .map(str::trim)
                .filter(|l| {
                    l.split_once(". ")
                        .is_some_and(|(n, _)| n.parse::<usize>().is_ok())
                })
                .collect();
            let distinct: std::collections::BTreeSet<&str> = labels.iter().copied().collect();
            assert!(labels.len() >= 2, "table {t}: legend {labels:?}");
            assert_eq!(distinct.len(), labels.len(), "table {t}: legend {labels:?}");
        }
        // a second run gives byte-identical files (all but timing.json)
        let out2 = std::env::temp_dir().join(format!("rotorfrm-golden-{}-b", std::process::id()));
        rotorfrm::report::generate::generate(&root, &out2).unwrap();
        for f in [
            "index.html",
            "report.md",
            "results.json",
            "figures/table4.svg",
            "figures/figure6_root_locus.svg",
            "figures/figure7_parts.svg",
        ] {
            assert_eq!(
                std::fs::read(out.join(f)).unwrap(),
                std::fs::read(out2.join(f)).unwrap(),
                "{f} differs between runs"
            );
        }
        let _ = std::fs::remove_dir_all(&out);
        let _ = std::fs::remove_dir_all(&out2);
        v
    })
}

fn pairs(v: &Value) -> Vec<[f64; 2]> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
        .collect()
}

#[test]
fn results_json_follows_the_contract() {
    let all = generated()["cases"].as_array().unwrap();
    let cases: Vec<&Value> = all.iter().filter(|c| c["formulation"] == "paper").collect();
    assert_eq!(cases.len(), 6 + 2 + 12 + 14 + 10 + 4);
    assert!(all.iter().any(|c| c["formulation"] == "consistent"));
    for c in cases {
        let table = c["table"].as_u64().unwrap();
        assert!((1..=6).contains(&table));
        let model = c["model"].as_str().unwrap();
        assert!(["rigid-body", "rigid-rotor", "flexible-rotor"].contains(&model));
        assert!(["three-axes", "x-axis"].contains(&c["free"].as_str().unwrap()));
        for t in c["include"].as_array().unwrap() {
            assert!(["Kg", "Ki", "Ri", "Kc"].contains(&t.as_str().unwrap()));
        }
        assert!(["none", "follower", "constant-direction"].contains(&c["loads"].as_str().unwrap()));
        assert_eq!(c["omega"].as_array().unwrap().len(), 3);
        assert_eq!(c.get("inertia").is_some(), model == "rigid-body");
        let e = pairs(&c["eigenvalues"]);
        let p = pairs(&c["paper"]);
        assert_eq!(
            e.len(),
            p.len(),
            "a computed counterpart for every published value"
        );
        assert!(!e.is_empty());
    }
    let sweeps = generated()["sweeps"].as_array().unwrap();
    assert!(sweeps.iter().any(|s| s["figure"] == 6) && sweeps.iter().any(|s| s["figure"] == 7));
    for s in sweeps {
        let p = s["parameter"].as_str().unwrap();
        assert!(["rotor_speed_rpm", "force_fraction"].contains(&p));
        let n = s["values"].as_array().unwrap().len();
        assert_eq!(s["eigenvalues"].as_array().unwrap().len(), n);
        assert!(s["eigenvalues"][0].as_array().unwrap().len() == 2);
        assert!(s.get("crossing").is_some());
    }
    // the time-domain checks (issue 19): every prediction against the simulation
    let td = generated()["time_domain"].as_array().unwrap();
    assert!(td.len() >= 17, "{} time-domain checks", td.len());
    for c in td {
        for k in ["table", "case", "quantity"] {
            assert!(!c[k].as_str().unwrap().is_empty(), "{k}: {c}");
        }
        assert!(["paper", "consistent"].contains(&c["formulation"].as_str().unwrap()));
        for k in ["predicted", "measured"] {
            assert_eq!(c[k].as_array().unwrap().len(), 2, "{k}: {c}");
        }
        assert!(c["relative_error"].is_null() || c["relative_error"].as_f64().unwrap() >= 0.0);
        assert!(c["time_step"].as_f64().unwrap() > 0.0);
        assert!(c["duration"].as_f64().unwrap() >= 20.0 * c["time_step"].as_f64().unwrap());
        assert!(c["agrees"].is_boolean());
    }
    // the balanced Table 5 runs last at least 20 s
    assert!(td
        .iter()
        .filter(|c| c["table"] == "5" && c["case"].as_str().unwrap().contains("torque balanced"))
        .all(|c| c["duration"].as_f64().unwrap() >= 20.0));
}

/// The time-domain entries against `tests/golden/time_domain.json`: the verdicts
/// exactly; the predictions to 1e-3 relative (Table 4's ±0.0072i is the round-off of
/// a defective zero pair: it moves by 5e-4 with faer's parallelism); the measured
/// values to a third of their check's agreement bound (relative bounds times
/// |predicted|), which the round-off moves stay far below (the consistent speed
/// poles by ~1e-3 of themselves against a bound of 1e-2/3, the contradicted pairs'
/// resolution-level 3e-6 against 2.5e-3).
#[test]
fn time_domain_values_match_the_golden_file() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden/time_domain.json");
    let now: Vec<Value> = generated()["time_domain"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| serde_json::json!({ "table": c["table"], "formulation": c["formulation"], "quantity": c["quantity"], "predicted": c["predicted"], "measured": c["measured"], "agrees": c["agrees"], "tolerance": c["tolerance"], "relative": !c["relative_error"].is_null() }))
        .collect();
    if std::env::var("UPDATE_GOLDEN").is_ok() {
        std::fs::write(&path, serde_json::to_string_pretty(&now).unwrap() + "\n").unwrap();
        return;
    }
    let golden: Vec<Value> = serde_json::from_str(
        &std::fs::read_to_string(&path)
            .expect("tests/golden/time_domain.json (UPDATE_GOLDEN=1 to create)"),
    )
    .unwrap();
    assert_eq!(golden.len(), now.len());
    let v = |x: &Value| [x[0].as_f64().unwrap(), x[1].as_f64().unwrap()];
    for (g, n) in golden.iter().zip(&now) {
        assert_eq!(
            (&g["table"], &g["formulation"], &g["quantity"], &g["agrees"]),
            (&n["table"], &n["formulation"], &n["quantity"], &n["agrees"])
        );
        let (gp, np) = (v(&g["predicted"]), v(&n["predicted"]));
        let size = gp[0].hypot(gp[1]);
        let d = (gp[0] - np[0]).hypot(gp[1] - np[1]);
        assert!(d <= 1e-3 * size + 1e-9, "{g} now {n}");
        let bound =
            g["tolerance"].as_f64().unwrap() * if g["relative"] == true { size } else { 1.0 };
        let (gm, nm) = (v(&g["measured"]), v(&n["measured"]));
        let d = (gm[0] - nm[0]).hypot(gm[1] - nm[1]);
        assert!(d <= bound / 3.0, "{g} now {n}");
    }
}

#[test]
fn table_values_match_the_golden_file() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden/tables.json");
    let cases = generated()["cases"].as_array().unwrap();
    let now: Vec<Value> = cases
        .iter()
        .filter(|c| c["formulation"] == "paper")
        .map(|c| serde_json::json!({ "table": c["table"], "subcase": c["subcase"], "include": c["include"], "omega": c["omega"], "eigenvalues": c["eigenvalues"] }))
        .collect();
    if std::env::var("UPDATE_GOLDEN").is_ok() {
        std::fs::write(&path, serde_json::to_string_pretty(&now).unwrap() + "\n").unwrap();
        return;
    }
    let golden: Vec<Value> = serde_json::from_str(
        &std::fs::read_to_string(&path)
            .expect("tests/golden/tables.json (UPDATE_GOLDEN=1 to create)"),
    )
    .unwrap();
    assert_eq!(golden.len(), now.len());
    for (g, n) in golden.iter().zip(&now) {
        assert_eq!(
            (&g["table"], &g["subcase"], &g["include"]),
            (&n["table"], &n["subcase"], &n["include"])
        );
        for (a, b) in pairs(&g["eigenvalues"])
            .iter()
            .zip(pairs(&n["eigenvalues"]))
        {
            let (ma, mb) = (a[0].hypot(a[1]), b[0].hypot(b[1]));
            if ma < 0.02 {
                assert!(
                    mb < 0.02,
                    "table {} {}: noise value became {b:?}",
                    g["table"],
                    g["subcase"]
                );
            } else {
                let d = (a[0] - b[0]).hypot(a[1] - b[1]);
                assert!(
                    d <= 1e-5 * ma,
                    "table {} {} {}: golden {a:?} now {b:?}",
                    g["table"],
                    g["subcase"],
                    g["include"]
                );
            }
        }
    }
}
