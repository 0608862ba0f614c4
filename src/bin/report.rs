//! `cargo run --release --bin report [-- --root DIR] [--out DIR]`: regenerates every
//! table and figure of the paper into `report/` of the checkout it is run in.

use anyhow::{Context, Result};
use rotorfrm::run::pool::Pool;
use std::path::{Path, PathBuf};
use std::time::Instant;

const HELP: &str = "report — regenerate every table and figure of the paper into report/

USAGE: cargo run --release --bin report [-- --root DIR] [--out DIR] [--threads N]
                                        [--timing-runs N]

  --root DIR   the checkout to read (its studies/, src/ and templates/); default:
               the current directory (`cargo run` keeps the directory it is
               called from: run it at the top of the checkout). Never the
               directory the binary was compiled in.
  --out DIR    output directory (default: DIR/report, DIR the root)
  --threads N  analysis threads (default: RAYON_NUM_THREADS, else the number of
               CPUs; fewer under a tight `ulimit -v`); the outputs do not depend on it
  --timing-runs N
               regenerate N times (1 to 20; default 1) and record every run
               and the medians of the wall and CPU times in timing.json (the
               other files are the same every time)
  --help       this text";

/// The checkout must hold the paper's study files.
fn check_root(root: &Path) -> Result<()> {
    let studies = root.join("studies");
    if !studies.join("table1_rigid_body.toml").is_file() {
        anyhow::bail!(
            "{} is not a rotorfrm checkout (no studies/table1_rigid_body.toml): run the report from the checkout's directory or give --root DIR",
            root.display()
        );
    }
    Ok(())
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        println!("{HELP}");
        return Ok(());
    }
    let mut root = None;
    let mut out = None;
    let mut threads = None;
    let mut runs = 1usize;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--root" => {
                root = Some(PathBuf::from(
                    it.next().context("--root needs a directory")?,
                ))
            }
            "--out" => out = Some(PathBuf::from(it.next().context("--out needs a directory")?)),
            "--threads" => {
                let v = it.next().context("--threads needs a number")?;
                threads = Some(
                    v.parse::<usize>()
                        .ok()
                        .filter(|&n| (1..=1024).contains(&n))
                        .with_context(|| {
                            format!("--threads must be a whole number from 1 to 1024, got {v}")
                        })?,
                );
            }
            "--timing-runs" => {
                let v = it.next().context("--timing-runs needs a number")?;
                runs = v
                    .parse::<usize>()
                    .ok()
                    .filter(|&n| (1..=20).contains(&n))
                    .with_context(|| {
                        format!("--timing-runs must be a whole number from 1 to 20, got {v}")
                    })?;
            }
            other => anyhow::bail!("unknown argument {other}\n\n{HELP}"),
        }
    }
    let root = match root {
        Some(r) => r,
        None => std::env::current_dir().context("the current directory")?,
    };
    check_root(&root)?;
    let out = out.unwrap_or_else(|| root.join("report"));
    let pool = Pool::new(threads)?;
    if let Some(note) = &pool.capped {
        eprintln!("report: {note}");
    }
    let mut timings = vec![];
    for run in 1..=runs {
        let t0 = Instant::now();
        let (s, timing) = pool.install(|| {
            rotorfrm::report::generate::generate_timed(&root, &out).map_err(anyhow::Error::from)
        })?;
        eprintln!(
            "report{}: {} rows in {:.2} s, {:.2} s CPU ({} values exact to the printed digits, {} noise, {} within tolerance, {} deviations) → {}",
            if runs > 1 { format!(" run {run}/{runs}") } else { String::new() },
            s.rows,
            t0.elapsed().as_secs_f64(),
            timing.cpu_s,
            s.exact,
            s.noise,
            s.within,
            s.deviation,
            out.display()
        );
        timings.push(timing);
    }
    rotorfrm::report::generate::write_timing(&root, &out, timings)?;
    Ok(())
}
