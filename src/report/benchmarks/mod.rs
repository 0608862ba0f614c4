//! The report's solver-performance section, drawn from the committed benchmark files
//! `bench/scaling.json` (`cargo run --release --bin bench`) and `bench/peers.json`
//! (`bash bench/peers.sh`). Nothing is timed here: every number shown is read from
//! those files (ratios and percentages of the targets are computed from them), so
//! regenerating the report stays fast and deterministic.
//!
//! All times are wall-clock seconds [s] (medians of the repeated runs recorded in the
//! files); "order" is the order of the descriptor pencil (A, E), i.e. the number of
//! state-space unknowns 2n + m.
//!
//! The peers are compared in their best configuration per pencil (the fastest of all
//! configurations `bench/peers.py` tried); the library defaults ("naive") are shown
//! only in a table of their own, labelled, with the fill that makes them slow.
//!
//! - [`data`]: the files' types and parsing;
//! - [`figures`]: the two SVG figures;
//! - [`context`]: the formatted tables;
//! - [`findings`]: the findings and the targets.

pub mod context;
pub mod data;
pub mod figures;
pub mod findings;
#[cfg(test)]
mod tests;

pub use context::{PeersContext, ScalingContext};
pub use data::{parse, BenchmarkError, Benchmarks, Peers, Scaling};
pub use figures::{figures, peers_figure, scaling_figure, PEERS_SERIES, SCALING_SERIES};

use serde::Serialize;
use std::path::Path;

/// The scaling study, relative to the crate root.
pub const SCALING_FILE: &str = "bench/scaling.json";
/// The comparison with the peers, relative to the crate root.
pub const PEERS_FILE: &str = "bench/peers.json";
/// The command that writes [`SCALING_FILE`].
pub const SCALING_COMMAND: &str = "cargo run --release --bin bench";
/// The command that writes [`PEERS_FILE`].
pub const PEERS_COMMAND: &str = "bash bench/peers.sh";
/// The scaling figure, relative to the report directory.
pub const SCALING_FIGURE: &str = "figures/scaling.svg";
/// The peers figure, relative to the report directory.
pub const PEERS_FIGURE: &str = "figures/peers.svg";
/// Exponent of the dashed reference line of the scaling figure (time ∝ order^1.2).
pub const REFERENCE_EXPONENT: f64 = 1.2;

/// Targets of issues 6 and 18 (dimensionless ratios of times), against the peers'
/// best configurations.
/// From this order up, ours is never slower than the faster best-configured peer.
pub const TARGET_FLOOR_ORDER: u64 = 10_000;
/// The faster best-configured peer's time / ours, at least, from [`TARGET_FLOOR_ORDER`].
pub const TARGET_NEVER_SLOWER: f64 = 1.0;
/// From this order up, ours is [`TARGET_SPEEDUP_LARGE`]× faster than either peer.
pub const TARGET_LARGE_ORDER: u64 = 100_000;
/// The faster best-configured peer's time / ours, at least, from [`TARGET_LARGE_ORDER`].
pub const TARGET_SPEEDUP_LARGE: f64 = 3.0;
/// Our Krylov–Schur time / the lower bound (one LU + 2·nev solves), at most.
pub const TARGET_LOWER_BOUND: f64 = 1.2;
/// Our dense eigen time / LAPACK `scipy.linalg.eig`, at most.
pub const TARGET_LAPACK: f64 = 1.2;

/// The performance section.
#[derive(Serialize)]
pub struct PerformanceContext {
    pub scaling: Option<ScalingContext>,
    pub peers: Option<PeersContext>,
    /// The absent files, with the command that writes each.
    pub missing: Vec<Missing>,
    pub findings: Vec<String>,
    /// The targets, each with whether it is met.
    pub targets: Vec<String>,
}

/// A benchmark that has not been run.
#[derive(Serialize)]
pub struct Missing {
    /// "The scaling study", "The comparison with the peers".
    pub what: &'static str,
    pub file: &'static str,
    pub command: &'static str,
}

/// Reads both files under `root`. `Ok(None)` when neither exists; a file that exists
/// but cannot be read or parsed is an error naming the file and the field.
pub fn load(root: &Path) -> Result<Option<Benchmarks>, BenchmarkError> {
    let scaling = read::<Scaling>(root, SCALING_FILE)?;
    let peers = read::<Peers>(root, PEERS_FILE)?;
    Ok((scaling.is_some() || peers.is_some()).then_some(Benchmarks { scaling, peers }))
}

fn read<T: serde::de::DeserializeOwned>(
    root: &Path,
    file: &str,
) -> Result<Option<T>, BenchmarkError> {
    let text = match std::fs::read_to_string(root.join(file)) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(source) => {
            return Err(BenchmarkError::Io {
                file: file.into(),
                source,
            })
        }
    };
    parse(&text, file).map(Some)
}

/// Builds the section from whatever benchmark data exist.
pub fn context(b: Option<&Benchmarks>) -> PerformanceContext {
    let scaling = b.and_then(|b| b.scaling.as_ref());
    let peers = b.and_then(|b| b.peers.as_ref());
    let mut missing = vec![];
    if scaling.is_none() {
        missing.push(Missing {
            what: "The scaling study",
            file: SCALING_FILE,
            command: SCALING_COMMAND,
        });
    }
    if peers.is_none() {
        missing.push(Missing {
            what: "The comparison with the peers",
            file: PEERS_FILE,
            command: PEERS_COMMAND,
        });
    }
    let mut findings = vec![];
    let mut targets = vec![];
    if let Some(s) = scaling {
        findings::scaling_findings(s, &mut findings);
    }
    if let Some(p) = peers {
        findings::peer_findings(p, &mut findings);
        findings::peer_targets(p, &mut targets);
    }
    PerformanceContext {
        scaling: scaling.map(context::scaling_context),
        peers: peers.map(context::peers_context),
        missing,
        findings,
        targets,
    }
}
