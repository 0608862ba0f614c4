//! `cargo run --release --bin report [-- --out DIR]`: regenerates every table and
//! figure of the paper into `report/`.

use anyhow::{Context, Result};
use std::path::PathBuf;
use std::time::Instant;

const HELP: &str = "report — regenerate every table and figure of the paper into report/

USAGE: cargo run --release --bin report [-- --out DIR]

  --out DIR   output directory (default: report/ in the crate root)
  --help      this text";

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        println!("{HELP}");
        return Ok(());
    }
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut out = root.join("report");
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--out" => out = PathBuf::from(it.next().context("--out needs a directory")?),
            other => anyhow::bail!("unknown argument {other}\n\n{HELP}"),
        }
    }
    let t0 = Instant::now();
    let s = rotorfrm::report::generate::generate(&root, &out)?;
    eprintln!(
        "report: {} rows in {:.2} s ({} values exact to the printed digits, {} noise, {} within tolerance, {} deviations) → {}",
        s.rows,
        t0.elapsed().as_secs_f64(),
        s.exact,
        s.noise,
        s.within,
        s.deviation,
        out.display()
    );
    Ok(())
}
