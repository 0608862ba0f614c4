//! The engineer's blade modal analysis as an ordinary study: one clamped blade
//! (`blades = 1`, `root = "locked"`, `studies/examples/nrel5mw_blade.toml`) run by the
//! `study` binary as a user would, its frequencies against the same blade solved
//! directly, the Campbell sweep without a free rotation curve, and the deck's import
//! notes in results.json and on the study page.

mod pybmodes_blades;

use pybmodes_blades::{blade_modes, nrel5mw, root};
use rotorfrm::model::blade_mesh::Mesh;
use std::process::Command;

#[test]
fn one_clamped_blade_is_a_study() {
    let out = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("nrel5mw_blade");
    let _ = std::fs::remove_dir_all(&out);
    let o = Command::new(env!("CARGO_BIN_EXE_study"))
        .args([
            "studies/examples/nrel5mw_blade.toml",
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .current_dir(root())
        .output()
        .expect("the study binary runs");
    let err = String::from_utf8_lossy(&o.stderr);
    // a locked hub has no free rotation mode: no sweep curve, and no failure for it
    assert_eq!(o.status.code(), Some(0), "{err}");
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    assert!(r.get("failed").is_none(), "{r}");
    let rows = r["cases"].as_array().unwrap();
    assert_eq!(rows.len(), 5);
    // the rated row against the same blade (48 equal elements) solved directly
    let last = &rows[4];
    assert_eq!(last["free"], "locked");
    let mut b = nrel5mw();
    b.mesh = Mesh::Elements(48);
    let (direct, _) = blade_modes(&b, 12.1, 6);
    let modes = last["modes"].as_array().unwrap();
    assert!(modes.len() >= 3, "{modes:?}");
    for (k, m) in modes.iter().enumerate().take(3) {
        let f = m["frequency_hz"].as_f64().unwrap();
        assert!(
            (f - direct[k]).abs() < 1e-6 * direct[k],
            "mode {}: study {f} Hz, direct {} Hz",
            k + 1,
            direct[k]
        );
    }
    assert_eq!(modes[0]["name"], "1st collective flap");
    assert_eq!(modes[1]["name"], "1st collective edge");
    // what the ElastoDyn reader interpreted, in results.json and on the page
    let notes: Vec<&str> = last["import_notes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap())
        .collect();
    let want = "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat: GJ = 100·max(EI_flap, EI_edge), EA = 1000000·max(EI)/m² (rigidity factors chosen by the caller; not in the ElastoDyn file)";
    assert!(notes.contains(&want), "{notes:#?}");
    assert!(
        notes.iter().any(|n| n.contains("AdjBlMs = 1.04536")),
        "{notes:#?}"
    );
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("Deck import notes"), "{md}");
    assert!(
        md.contains("- NRELOffshrBsline5MW\\_Onshore\\_ElastoDyn.dat: no FlpIner/EdgIner columns: rotary inertia 0, as in ElastoDyn"),
        "{md}"
    );
}
