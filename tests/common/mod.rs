//! Shared helpers of the integration tests.
#![allow(dead_code)]

use faer::c64;
use rotorfrm::analysis::AnalysisOptions;
use rotorfrm::results::CaseResult;
use rotorfrm::run::run_study;
use rotorfrm::study::description::StudySpec;
use std::path::PathBuf;

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

pub fn study(file: &str) -> StudySpec {
    let path = root().join("studies").join(file);
    StudySpec::parse(&std::fs::read_to_string(&path).unwrap(), file).unwrap()
}

pub fn run(file: &str) -> (StudySpec, Vec<CaseResult>) {
    let s = study(file);
    let opts = AnalysisOptions {
        qz_max_size: 400,
        ..AnalysisOptions::default()
    };
    let r = run_study(&s, &opts).unwrap();
    (s, r)
}

pub fn c(v: &[f64; 2]) -> c64 {
    c64::new(v[0], v[1])
}

/// Values sorted by (Im, Re), rounded to 1e-7 so that round-off does not reorder
/// values with equal imaginary parts, for comparing ± pairs and quadruplets.
pub fn sorted(v: &[c64]) -> Vec<c64> {
    let key = |z: &c64| ((z.im * 1e7).round() as i64, (z.re * 1e7).round() as i64);
    let mut v = v.to_vec();
    v.sort_by_key(key);
    v
}
