//! Helpers of the import tests: the vendored decks and edited copies of them.
#![allow(dead_code)]

use rotorfrm::model::blade_structure::BladeStructure;
use std::path::{Path, PathBuf};

/// `studies/turbines/<rel>` in the repository.
pub fn turbine(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("studies/turbines")
        .join(rel)
}

/// Copies the files `names` of the turbine directory `dir` into a fresh temporary
/// directory, applying `edit(name, text)` to each; returns the new directory.
pub fn edited_copy(
    dir: &str,
    names: &[&str],
    tag: &str,
    edit: impl Fn(&str, String) -> String,
) -> PathBuf {
    let out = std::env::temp_dir().join(format!("rotorfrm-import-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).unwrap();
    for n in names {
        let text = std::fs::read_to_string(turbine(dir).join(n)).unwrap();
        std::fs::write(out.join(n), edit(n, text)).unwrap();
    }
    out
}

/// Replaces the first line containing `needle` by `with` (panics when absent, so a
/// test cannot silently edit nothing).
pub fn replace_line(text: &str, needle: &str, with: &str) -> String {
    let mut done = false;
    let lines: Vec<String> = text
        .lines()
        .map(|l| {
            if !done && l.contains(needle) {
                done = true;
                with.to_string()
            } else {
                l.to_string()
            }
        })
        .collect();
    assert!(done, "no line contains {needle:?}");
    lines.join("\n") + "\n"
}

/// 1-based line number of the first line containing `needle`.
pub fn line_of(path: &Path, needle: &str) -> usize {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .position(|l| l.contains(needle))
        .expect("needle present")
        + 1
}

/// ∫ m(r)·r^p dr over the blade, r from the root [m], with m linear between stations
/// (exact for the piecewise-linear interpolation of [`BladeStructure::at`]).
pub fn mass_moment(b: &BladeStructure, p: i32) -> f64 {
    let mut total = 0.0;
    for w in b.stations.windows(2) {
        let (r0, r1) = (w[0].span * b.length, w[1].span * b.length);
        // Gauss–Legendre, 4 points: exact for polynomials of degree ≤ 7.
        let g = [
            (-0.861_136_311_594_053, 0.347_854_845_137_454),
            (-0.339_981_043_584_856, 0.652_145_154_862_546),
            (0.339_981_043_584_856, 0.652_145_154_862_546),
            (0.861_136_311_594_053, 0.347_854_845_137_454),
        ];
        for (x, wt) in g {
            let t = 0.5 * (x + 1.0);
            let r = r0 + t * (r1 - r0);
            let m = w[0].mass_per_length + t * (w[1].mass_per_length - w[0].mass_per_length);
            total += 0.5 * wt * (r1 - r0) * m * r.powi(p);
        }
    }
    total
}
