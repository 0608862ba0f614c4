//! `cargo run --release --bin study -- FILE.toml [--out DIR] [--export-matrices DIR] [--check-speed-mode] [--threads N] [--quiet]`:
//! runs one study file and writes its results and report, atomically.

use rotorfrm::analysis::AnalysisOptions;
use rotorfrm::eigen::sparse::Solver;
use rotorfrm::report::study::{write, write_pencil};
use rotorfrm::results::output_set::{OutputDir, OutputSet};
use rotorfrm::run::pool::Pool;
use rotorfrm::run::study::{parse, read_study_file, run_with, StudyRun};
use rotorfrm::run::time_domain::simulate::{csv, csv_name, simulate_study};
use rotorfrm::run::{CaseRun, PointOutputs};
use rotorfrm::study::modes::request;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

const HELP: &str =
    "study — run one study file (the model, cases and optional sweep of studies/README.md)

USAGE: cargo run --release --bin study -- FILE.toml [--out DIR] [--export-matrices DIR] [--check-speed-mode] [--threads N] [--quiet]

  FILE.toml               the study file (a regular file of at most 1 MiB)
  --out DIR               output directory (default: study-out/<file stem>); receives
                          results.json (the report/ row format plus a `modes` array
                          per row), modes.csv, report.md, index.html, figures/ (the
                          free rotation figure, mode shapes) and, for a sweep over the
                          rotor speed, campbell.csv, campbell.cmb, campbell_rotating.cmb,
                          campbell.amp and the Campbell figures (campbell_case<k>.* with several cases);
                          with [simulate], simulation_case<i>.csv per case (time
                          histories)
  --export-matrices DIR   also write the descriptor pencil of every row: <row>_A.mtx,
                          <row>_E.mtx (MatrixMarket coordinate) and <row>_map.json
                          (which index is which body DOF or joint multiplier)
  --check-speed-mode      rotors free about X with the consistent formulation: also
                          compute the speed pole's closed form from quasi-static
                          snapshots of the nonlinear model (13 operating points per
                          row) and compare it with the computed pole
  --threads N             analysis threads (default: RAYON_NUM_THREADS, else the
                          number of CPUs; fewer under a tight `ulimit -v`); the
                          outputs do not depend on it
  --quiet                 no progress report on standard error (runs longer than
                          1 s report points done / total, elapsed time and time left;
                          the outputs do not depend on it)
  --help                  this text

Outputs are atomic: every file is written into a hidden directory beside DIR and
moved into place only when all of them (the exported matrices included) are
written, replacing the previous contents of DIR (and of the matrix directory)
whole. A run that fails writes nothing and leaves the previous results as they
were. DIR must be new, empty or a directory this program wrote.

Exit status:
  0  every row ran
  1  nothing ran or nothing was written: bad arguments, a bad study file, every
     row failed, or the outputs could not be written (the message says why)
  2  some rows failed: the others are written, the failed ones are listed in
     results.json (`failed`), in report.md / index.html and on standard error";

struct Args {
    file: PathBuf,
    out: Option<PathBuf>,
    matrices: Option<PathBuf>,
    speed_mode: bool,
    threads: Option<usize>,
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
    let mut threads = None;
    let mut quiet = false;
    let mut it = args.iter();
    let dir = |v: Option<&String>, flag: &str| -> Result<PathBuf, String> {
        match v {
            Some(s) if !s.is_empty() => Ok(PathBuf::from(s)),
            Some(_) => Err(format!("{flag} needs a directory, got an empty path")),
            None => Err(format!("{flag} needs a directory")),
        }
    };
    while let Some(a) = it.next() {
        match a.as_str() {
            "--out" => out = Some(dir(it.next(), "--out")?),
            "--export-matrices" => matrices = Some(dir(it.next(), "--export-matrices")?),
            "--check-speed-mode" => speed_mode = true,
            "--quiet" | "-q" => quiet = true,
            "--threads" => {
                let v = it.next().ok_or("--threads needs a number")?;
                let n: usize =
                    v.parse()
                        .ok()
                        .filter(|&n| (1..=1024).contains(&n))
                        .ok_or(format!(
                            "--threads must be a whole number from 1 to 1024, got {v}"
                        ))?;
                threads = Some(n);
            }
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
        threads,
        quiet,
    }))
}

/// What a failed run leaves behind, in words.
fn untouched(out: &Path) -> String {
    if out.exists() {
        format!(
            "nothing was written; the previous results in {} are unchanged",
            out.display()
        )
    } else {
        format!("nothing was written ({} does not exist)", out.display())
    }
}

/// Runs the study and writes every output into `set`; returns the run.
fn run_into(
    a: &Args,
    set: &OutputSet,
    out: OutputDir,
    matrices: Option<OutputDir>,
) -> Result<StudyRun, String> {
    let text = read_study_file(&a.file).map_err(|e| e.to_string())?;
    let file = a.file.display().to_string();
    let spec = parse(&text, &file).map_err(|e| e.to_string())?;
    let outputs = PointOutputs {
        modes: true,
        pencil: matrices.is_some(),
        speed_mode: a.speed_mode,
        quiet: a.quiet,
        ..PointOutputs::default()
    };
    // each row's pencil is written as soon as the row is done, then dropped
    let sink = |row: usize, case: usize, run: &mut CaseRun| -> Result<(), String> {
        match (matrices, run.pencil.take()) {
            (Some(d), Some(p)) => {
                write_pencil(set, d, row, case, run, &p).map_err(|e| e.to_string())
            }
            _ => Ok(()),
        }
    };
    // the study default: `eigensolver = "auto"`, the lowest modes of the mode limit
    // from the sparse path (see studies/README.md, `[modes]`)
    let base = AnalysisOptions {
        solver: Solver::Auto,
        modes: Some(request(&outputs.mode_limit)),
        ..AnalysisOptions::default()
    };
    let run = run_with(spec, &file, &base, outputs, Some(&sink)).map_err(|e| e.to_string())?;
    write(&run, set, out).map_err(|e| e.to_string())?;
    for s in simulate_study(&run.spec).map_err(|e| e.to_string())? {
        set.write(out, &csv_name(s.case), csv(&s))
            .map_err(|e| e.to_string())?;
    }
    Ok(run)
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
    let pool = match Pool::new(a.threads) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("study: error: {e}");
            return ExitCode::FAILURE;
        }
    };
    if let Some(note) = &pool.capped {
        eprintln!("study: {note}");
    }
    let t0 = std::time::Instant::now();
    // everything, the writing included, runs on the pool: the main thread only waits
    let result = pool.install(|| {
        let mut set = OutputSet::new();
        let out_dir = set.add_dir(&out).map_err(|e| e.to_string())?;
        let mat_dir = match &a.matrices {
            Some(m) => Some(set.add_dir(m).map_err(|e| e.to_string())?),
            None => None,
        };
        let run = run_into(&a, &set, out_dir, mat_dir)?;
        let files = set.commit().map_err(|e| e.to_string())?;
        Ok::<_, String>((run, files.len()))
    });
    match result {
        Ok((run, files)) => {
            let deviations = run.deviations();
            for f in &run.failed {
                eprintln!("study: failed: {}", f.error);
            }
            let failed_rows = run.failed.iter().filter(|f| f.row.is_some()).count();
            eprintln!(
                "study: {} rows of {} in {:.2} s ({} outside the reference tolerance{}); {} files → {}",
                run.total_rows,
                a.file.display(),
                t0.elapsed().as_secs_f64(),
                deviations,
                if run.failed.is_empty() {
                    String::new()
                } else {
                    format!(
                        ", {failed_rows} failed, {} sweep curves failed",
                        run.failed.len() - failed_rows
                    )
                },
                files,
                out.display()
            );
            if run.failed.is_empty() {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(2)
            }
        }
        Err(e) => {
            eprintln!("study: error: {e}");
            eprintln!("study: {}", untouched(&out));
            ExitCode::FAILURE
        }
    }
}
