//! Every reader on truncated copies of every vendored deck: cut at 40 evenly spaced
//! points, each copy is either read in full (the cut fell after the last field the
//! reader needs) or refused with an error that names the file — never a panic. The
//! cuts inside the data must be refused (at least the first half of them).

#[path = "common/import.rs"]
mod helpers;

use helpers::turbine;
use rotorfrm::import::{read_bmodes, read_elastodyn, windio, ElastoDynOptions, TorsionAxial};
use std::path::Path;

/// Truncates `files[victim]` of `dir` at `cuts` points and reads each copy with `read`
/// (given the directory); returns how many copies were refused.
fn truncations(
    dir: &str,
    files: &[&str],
    victim: usize,
    read: impl Fn(&Path) -> Result<(), String>,
) -> usize {
    let text = std::fs::read_to_string(turbine(dir).join(files[victim])).unwrap();
    let out = std::env::temp_dir().join(format!(
        "rotorfrm-import-trunc-{dir}-{victim}-{}",
        std::process::id()
    ));
    std::fs::create_dir_all(&out).unwrap();
    for f in files {
        std::fs::copy(turbine(dir).join(f), out.join(f)).unwrap();
    }
    let cuts = 40;
    let mut refused = 0;
    for k in 0..cuts {
        let mut at = text.len() * k / cuts;
        while !text.is_char_boundary(at) {
            at -= 1;
        }
        std::fs::write(out.join(files[victim]), &text[..at]).unwrap();
        if let Err(msg) = read(&out) {
            assert!(
                msg.contains(files[victim]) || msg.contains(&out.display().to_string()),
                "{msg}"
            );
            refused += 1;
        } else {
            assert!(
                k >= cuts / 2,
                "a copy cut at {at} of {} bytes was read",
                text.len()
            );
        }
    }
    refused
}

#[test]
fn truncated_decks_are_refused_with_the_file_named() {
    let main = "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat";
    let files = [main, "NRELOffshrBsline5MW_Blade.dat"];
    let opts = ElastoDynOptions {
        torsion_axial: TorsionAxial::PYBMODES,
    };
    let ed = |d: &Path| {
        read_elastodyn(&d.join(main), &opts)
            .map(|_| ())
            .map_err(|e| e.to_string())
    };
    assert!(truncations("nrel-5mw", &files, 0, ed) >= 20);
    assert!(truncations("nrel-5mw", &files, 1, ed) >= 20);

    let files = ["uniform_blade.bmi", "uniform_blade_sec_props.dat"];
    let bm = |d: &Path| {
        read_bmodes(&d.join(files[0]))
            .map(|_| ())
            .map_err(|e| e.to_string())
    };
    assert!(truncations("bmodes-uniform-blade", &files, 0, bm) >= 20);
    assert!(truncations("bmodes-uniform-blade", &files, 1, bm) >= 20);

    let files = ["IEA-15-240-RWT.yaml"];
    let wi = |d: &Path| {
        windio::read(&d.join(files[0]))
            .map(|_| ())
            .map_err(|e| e.to_string())
    };
    assert!(truncations("iea-15-240-rwt", &files, 0, wi) >= 20);
}
