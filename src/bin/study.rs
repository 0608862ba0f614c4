//! `cargo run --release --bin study -- FILE.toml [--out DIR] [--export-matrices DIR] [--check-speed-mode] [--quiet]`:
//! runs one study file and writes its results and report.

use rotorfrm::analysis::AnalysisOptions;
use rotorfrm::report::study::write;
use rotorfrm::run::study::run_file;
use rotorfrm::run::PointOutputs;
use std::path::PathBuf;
use std::process::ExitCode;

const HELP: &str =
    "study — run one study file (the model, cases and optional sweep of studies/README.md)

USAGE: cargo run --release --bin study -- FILE.toml [--out DIR] [--export-matrices DIR] [--check-speed-mode] [--quiet]

  FILE.toml               the study file
  --out DIR               output directory (default: study-out/<file stem>); receives
                          results.json (the report/ row contract plus a `modes` array
                          per row), modes.csv, report.md, index.html, figures/ (the
                          free rotation figure, mode shapes) and, for a sweep over the
                          rotor speed, campbell.csv, campbell.cmb, campbell_rotating.cmb
                          and the Campbell figures (campbell_case<k>.* with several cases)
  --export-matrices DIR   also write the descriptor pencil of every row: <row>_A.mtx,
                          <row>_E.mtx (MatrixMarket coordinate) and <row>_map.json
                          (which index is which body DOF or joint multiplier)
  --check-speed-mode      rotors free about X with the consistent formulation: also
                          compute the speed pole's closed form from quasi-static
                          snapshots of the nonlinear model (13 operating points per
                          row) and compare it with the computed pole
  --quiet                 no progress report on standard error (runs longer than
                          1 s report points done / total, elapsed time and time left)
  --help                  this text

Exit status: 0 on success, 1 on any error (bad arguments, bad study file, failed
analysis), with the message on standard error.";

struct Args {
    file: PathBuf,
    out: Option<PathBuf>,
    matrices: Option<PathBuf>,
    speed_mode: bool,
    quiet: bool,
}

fn parse_args(args: &[String]) -> Result<Option<Args>, String> {
    if args.iter().any(|a| a == "--help" || a == "-h") {
        return Ok(None);
    }
    let mut file = None;
    let mut out = None;
    let mut matrices = None;
    let mut speed_mode = false;
    let mut quiet = false;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--out" => out = Some(PathBuf::from(it.next().ok_or("--out needs a directory")?)),
            "--export-matrices" => {
                matrices = Some(PathBuf::from(
                    it.next().ok_or("--export-matrices needs a directory")?,
                ))
            }
            "--check-speed-mode" => speed_mode = true,
            "--quiet" | "-q" => quiet = true,
            s if s.starts_with('-') => return Err(format!("unknown option {s}")),
            s => {
                if file.is_some() {
                    return Err(format!("only one study file, got a second one: {s}"));
                }
                file = Some(PathBuf::from(s));
            }
        }
    }
    let file = file.ok_or("missing the study file (FILE.toml)")?;
    Ok(Some(Args {
        file,
        out,
        matrices,
        speed_mode,
        quiet,
    }))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let a = match parse_args(&args) {
        Ok(Some(a)) => a,
        Ok(None) => {
            println!("{HELP}");
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("study: error: {e}\n\n{HELP}");
            return ExitCode::FAILURE;
        }
    };
    let out = a.out.clone().unwrap_or_else(|| {
        PathBuf::from("study-out").join(
            a.file
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "study".into()),
        )
    });
    let t0 = std::time::Instant::now();
    let outputs = PointOutputs {
        modes: true,
        pencil: a.matrices.is_some(),
        speed_mode: a.speed_mode,
        quiet: a.quiet,
        ..PointOutputs::default()
    };
    let result = run_file(&a.file, &AnalysisOptions::default(), outputs)
        .map_err(|e| e.to_string())
        .and_then(|run| {
            write(&run, &out, a.matrices.as_deref())
                .map(|w| (run, w))
                .map_err(|e| e.to_string())
        });
    match result {
        Ok((run, written)) => {
            let deviations = run
                .runs
                .iter()
                .filter(|(_, r)| {
                    r.result
                        .comparison
                        .as_ref()
                        .is_some_and(|c| c.row_status == rotorfrm::results::Status::Deviation)
                })
                .count();
            eprintln!(
                "study: {} rows of {} in {:.2} s ({} outside the reference tolerance); {} files → {}",
                run.runs.len(),
                a.file.display(),
                t0.elapsed().as_secs_f64(),
                deviations,
                written.len(),
                out.display()
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("study: error: {e}");
            ExitCode::FAILURE
        }
    }
}
