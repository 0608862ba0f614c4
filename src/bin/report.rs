//! `cargo run --release --bin report [-- --out DIR]`: runs every paper study in
//! `studies/` and writes `report/{index.html, report.md, results.json, figures/}`
//! (pure functions of the code and the study files) and `report/timing.json`.

use anyhow::{Context, Result};
use rayon::prelude::*;
use rotorfrm::report::context::{build, StudyOutcome};
use rotorfrm::report::render::{render, table_figure};
use rotorfrm::study::description::StudySpec;
use rotorfrm::study::runner::{run_case, AnalysisOptions};
use std::path::{Path, PathBuf};
use std::time::Instant;

const HELP: &str = "report — regenerate every table and figure of the paper into report/

USAGE: cargo run --release --bin report [-- --out DIR]

  --out DIR   output directory (default: report/ in the crate root)
  --help      this text";

fn fnv_files(root: &Path, dirs: &[&str]) -> Result<String> {
    let mut files = vec![];
    for d in dirs {
        let mut stack = vec![root.join(d)];
        while let Some(p) = stack.pop() {
            if p.is_dir() {
                for e in std::fs::read_dir(&p)? {
                    stack.push(e?.path());
                }
            } else {
                files.push(p);
            }
        }
    }
    files.sort();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for f in files {
        let rel = f.strip_prefix(root).unwrap_or(&f).to_string_lossy().replace('\\', "/");
        for b in rel.bytes().chain(std::fs::read(&f)?.into_iter()) {
            h ^= b as u64;
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    Ok(format!("{h:016x}"))
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        println!("{HELP}");
        return Ok(());
    }
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let out = match args.iter().position(|a| a == "--out") {
        Some(i) => PathBuf::from(args.get(i + 1).context("--out needs a directory")?),
        None => root.join("report"),
    };
    if let Some(a) = args.iter().find(|a| a.starts_with("--") && *a != "--out") {
        anyhow::bail!("unknown option {a}\n\n{HELP}");
    }
    let t0 = Instant::now();
    let mut files: Vec<PathBuf> = std::fs::read_dir(root.join("studies"))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml") && p.file_name().is_some_and(|n| n.to_string_lossy().starts_with("table")))
        .collect();
    files.sort();
    let specs: Vec<(String, StudySpec)> = files
        .iter()
        .map(|f| {
            let name = format!("studies/{}", f.file_name().unwrap_or_default().to_string_lossy());
            let text = std::fs::read_to_string(f).with_context(|| format!("reading {name}"))?;
            Ok((name.clone(), StudySpec::parse(&text, &name)?))
        })
        .collect::<Result<_>>()?;
    let opts = AnalysisOptions { qz_max_size: 400, ..AnalysisOptions::default() };
    let jobs: Vec<(usize, usize)> = specs.iter().enumerate().flat_map(|(s, (_, sp))| (0..sp.cases.len()).map(move |c| (s, c))).collect();
    let results: Vec<_> = jobs
        .par_iter()
        .map(|&(s, c)| {
            let t = Instant::now();
            let r = run_case(&specs[s].1, c, &opts).with_context(|| format!("{} case {}", specs[s].0, c));
            (r, t.elapsed().as_secs_f64())
        })
        .collect();
    let mut outcomes: Vec<StudyOutcome> = specs.iter().map(|(f, s)| StudyOutcome { file: f.clone(), spec: s.clone(), results: vec![] }).collect();
    let mut case_times = vec![];
    for (&(s, _), (r, t)) in jobs.iter().zip(results) {
        outcomes[s].results.push(r?);
        case_times.push(t);
    }
    let t_studies = t0.elapsed().as_secs_f64();
    std::fs::create_dir_all(out.join("figures"))?;
    let digest = fnv_files(&root, &["src", "studies", "templates"])?;
    let ctx = build(&outcomes, digest);
    let (md, html) = render(&ctx)?;
    std::fs::write(out.join("report.md"), md)?;
    std::fs::write(out.join("index.html"), html)?;
    for o in &outcomes {
        std::fs::write(out.join(format!("figures/table{}.svg", o.spec.table.unwrap_or(0))), table_figure(o)?)?;
    }
    let cases: Vec<_> = outcomes.iter().flat_map(|o| o.results.iter()).collect();
    let json = serde_json::to_string_pretty(&serde_json::json!({ "cases": cases }))?;
    std::fs::write(out.join("results.json"), json + "\n")?;
    let commit = std::process::Command::new("git").args(["rev-parse", "HEAD"]).current_dir(&root).output().ok().filter(|o| o.status.success()).map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    let total = t0.elapsed().as_secs_f64();
    let timing = serde_json::json!({ "total_s": total, "studies_s": t_studies, "cases": case_times.len(), "case_s_max": case_times.iter().copied().fold(0.0, f64::max), "git_commit": commit, "threads": rayon::current_num_threads() });
    std::fs::write(out.join("timing.json"), serde_json::to_string_pretty(&timing)? + "\n")?;
    eprintln!(
        "report: {} cases in {:.2} s ({} exact, {} noise, {} within, {} deviations) → {}",
        case_times.len(),
        total,
        ctx.summary.exact,
        ctx.summary.noise,
        ctx.summary.within,
        ctx.summary.deviation,
        out.display()
    );
    Ok(())
}
