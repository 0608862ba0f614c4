//! Times the sparse lowest-modes solve on one study row (development aid).
use rotorfrm::analysis::{analyze, AnalysisOptions};
use rotorfrm::eigen::sparse::lowest::LowestRequest;
use rotorfrm::eigen::sparse::Solver;
use std::time::Instant;

fn main() -> anyhow::Result<()> {
    let file = std::env::args().nth(1).expect("study file");
    let text = std::fs::read_to_string(&file)?;
    let spec = rotorfrm::run::study::parse(&text, &file)?;
    let model = rotorfrm::study::build::build_model(
        &spec.case_model_at(
            0,
            Some(
                std::env::args()
                    .nth(4)
                    .and_then(|s| s.parse().ok())
                    .unwrap_or(15.0),
            ),
        )?,
    )?;
    let include = rotorfrm::study::file::include_of(&spec.cases[0].include);
    for (name, solver, modes) in [
        (
            "krylov lowest",
            Solver::KrylovSchur,
            Some(LowestRequest {
                count: std::env::args().nth(3).and_then(|s| s.parse().ok()),
                max_frequency_hz: None,
            }),
        ),
        ("krylov free rotation", Solver::KrylovSchur, None),
        ("dense", Solver::Dense, None),
    ]
    .into_iter()
    .take(
        std::env::args()
            .nth(2)
            .map_or(3, |s| s.parse().unwrap_or(3)),
    ) {
        let opts = AnalysisOptions {
            solver,
            modes,
            ..rotorfrm::study::build::options_for(&spec, &AnalysisOptions::default())
        };
        let t = Instant::now();
        let a = analyze(&model, &include, &opts)?;
        eprintln!(
            "{name:22} {:8.3} s, {} values, blocks {}",
            t.elapsed().as_secs_f64(),
            a.spectrum.eigenvalues.len(),
            a.blocks
        );
    }
    Ok(())
}
