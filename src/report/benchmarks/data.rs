//! The committed benchmark files as Rust types, and their parsing with errors that
//! name the file and the JSON path of the failure.
//!
//! Times are wall-clock seconds [s]; "order" is the order of the descriptor pencil
//! (A, E), 2n + m; fills are numbers of stored entries of the LU factors.

use serde::Deserialize;
use std::collections::BTreeMap;

/// Errors of reading the benchmark files.
#[derive(Debug, thiserror::Error)]
pub enum BenchmarkError {
    #[error("{file}: {source}")]
    Io {
        file: String,
        source: std::io::Error,
    },
    /// The file is not valid JSON or does not have the expected fields; `field` is the
    /// JSON path where the parser stopped (e.g. `cases[2].krylov.total`).
    #[error("{file}: malformed benchmark file at `{field}`: {message}")]
    Malformed {
        file: String,
        field: String,
        message: String,
    },
    #[error("benchmark figure: {0}")]
    Plot(#[from] crate::report::plots::PlotError),
}

/// Median stage times of one operating point [s].
#[derive(Debug, Clone, Deserialize)]
pub struct Stages {
    /// Newton iteration for the quasi-static operating point [s].
    pub newton: f64,
    /// Eigenvalue stage [s].
    pub eigen: f64,
    /// Whole operating point, assembly to eigenvalues [s].
    pub total: f64,
}

/// What the Krylov–Schur run reported besides its time.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct KrylovStats {
    /// Number of wanted eigenvalues.
    #[serde(default)]
    pub nev: Option<u32>,
    /// Attainable accuracy of each free rotation value [1/s].
    #[serde(default)]
    pub attainable_accuracy: Vec<f64>,
}

/// One mesh of the scaling study.
#[derive(Debug, Clone, Deserialize)]
pub struct ScalingCase {
    pub elements_per_blade: u32,
    /// Structural degrees of freedom n.
    pub dofs: u64,
    /// Pencil order 2n + m.
    pub order: u64,
    /// Non-zeros of A.
    pub nnz_a: u64,
    #[serde(default)]
    pub newton_iterations: Option<u32>,
    /// Krylov–Schur path [s].
    pub krylov: Stages,
    #[serde(default)]
    pub krylov_stats: KrylovStats,
    /// One sparse LU of A − σE plus 2·nev solves [s].
    pub lower_bound: f64,
    /// Krylov–Schur eigen stage / lower bound.
    pub eigen_over_lower_bound: f64,
    /// Dense path [s], where it was run.
    #[serde(default)]
    pub dense: Option<Stages>,
    /// max |λ_KS − λ_dense| / |λ| over the free rotation values.
    #[serde(default)]
    pub krylov_vs_dense_relative: Option<f64>,
}

/// A log–log least-squares exponent of time against the number of structural DOFs.
#[derive(Debug, Clone, Deserialize)]
pub struct Fit {
    pub exponent: f64,
    /// The meshes (elements per blade) the fit uses.
    #[serde(default)]
    pub elements: Vec<u32>,
}

/// `bench/scaling.json`.
#[derive(Debug, Clone, Deserialize)]
pub struct Scaling {
    #[serde(default)]
    pub description: Option<String>,
    /// Where it was measured (free text written by the bench binary).
    pub machine: String,
    pub command: String,
    pub cases: Vec<ScalingCase>,
    #[serde(default)]
    pub krylov_total_fit: Option<Fit>,
    #[serde(default)]
    pub krylov_eigen_fit: Option<Fit>,
    #[serde(default)]
    pub dense_total_fit: Option<Fit>,
}

/// One peer configuration on one pencil: medians over the rounds it ran [s].
#[derive(Debug, Clone, Default, Deserialize)]
pub struct ConfigRun {
    /// "ok", "not converged", "other eigenvalues" (beyond the file's agreement limit),
    /// "timeout", "error" or "skipped".
    pub status: String,
    /// The library's defaults (kept as a labelled extra, not the peer's best).
    #[serde(default)]
    pub naive: bool,
    #[serde(default)]
    pub rounds: Option<u32>,
    /// The total of every round it ran [s].
    #[serde(default)]
    pub total_runs: Vec<f64>,
    /// From the formation of A − σE to the eigenvalues [s].
    #[serde(default)]
    pub total: Option<f64>,
    /// Formation of A − σE, ordering and LU [s].
    #[serde(default)]
    pub factorization: Option<f64>,
    /// Number of solves with the LU, and the mean time of one [s].
    #[serde(default)]
    pub solves: Option<u32>,
    #[serde(default)]
    pub solve_mean: Option<f64>,
    /// ARPACK update iterations / SLEPc restarts.
    #[serde(default)]
    pub iterations: Option<u32>,
    /// nnz(L + U) of the factor, and its ratio to nnz(A − σE).
    #[serde(default)]
    pub fill: Option<u64>,
    #[serde(default)]
    pub fill_over_nnz: Option<f64>,
    /// The ordering the package reports it used.
    #[serde(default)]
    pub ordering_used: Option<String>,
    /// Relative one-to-one agreement with our nev values / our free rotation pair.
    #[serde(default)]
    pub agreement: Option<f64>,
    #[serde(default)]
    pub agreement_free_rotation: Option<f64>,
    /// The eigenvalues it returned, (re, im) [rad/s] (runs that finished).
    #[serde(default)]
    pub eigenvalues: Vec<[f64; 2]>,
    /// Time limit exceeded [s] (status "timeout").
    #[serde(default)]
    pub at_least: Option<f64>,
    /// Why it was skipped, or the error.
    #[serde(default)]
    pub reason: Option<String>,
    #[serde(default)]
    pub error: Option<String>,
}

/// Our runs on one pencil.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct OursRuns {
    /// The total of every round [s].
    #[serde(default)]
    pub total_runs: Vec<f64>,
}

/// Every configuration of the two peers on one pencil, by name.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct PencilConfigs {
    #[serde(default)]
    pub arpack: BTreeMap<String, ConfigRun>,
    #[serde(default)]
    pub slepc: BTreeMap<String, ConfigRun>,
}

/// One library's lower bound: its factorization + 2·nev of its solves [s].
#[derive(Debug, Clone, Deserialize)]
pub struct LowerBound {
    pub config: String,
    pub seconds: f64,
    #[serde(default)]
    pub fill: Option<u64>,
}

/// One exported pencil timed by ours and by the peers (times in s).
#[derive(Debug, Clone, Deserialize)]
pub struct Pencil {
    pub elements_per_blade: u32,
    pub order: u64,
    pub nnz_a: u64,
    /// nnz(A − σE), the reference of the fill ratios.
    #[serde(default)]
    pub nnz_a_minus_sigma_e: Option<u64>,
    /// Shift σ [1/s].
    pub shift: f64,
    pub nev: u32,
    pub ncv: u32,
    pub tol: f64,
    /// A configuration whose eigenvalues differ from ours by more than this (relative)
    /// found other eigenvalues and is not a candidate for the best.
    #[serde(default)]
    pub agreement_limit: Option<f64>,
    /// Load averages (1, 5, 15 min) before the first and after every round.
    #[serde(default)]
    pub load_average_during: Vec<Option<Vec<f64>>>,
    /// Our Krylov–Schur on the pencil [s] (median of the rounds).
    pub ours_krylov_schur: f64,
    /// Ours, round by round.
    #[serde(default)]
    pub ours: OursRuns,
    /// One faer LU + 2·nev solves [s].
    #[serde(default)]
    pub ours_lower_bound_faer: Option<f64>,
    #[serde(default)]
    pub ours_over_lower_bound_faer: Option<f64>,
    /// Our dense eigen stage, from the scaling study [s].
    #[serde(default)]
    pub ours_dense_eigen: Option<f64>,
    /// The peers' best configurations (smallest median total that converged).
    #[serde(default)]
    pub arpack_best: Option<f64>,
    #[serde(default)]
    pub arpack_best_config: Option<String>,
    #[serde(default)]
    pub arpack_best_over_ours: Option<f64>,
    /// The median over the rounds of (best time in the round / ours in the round).
    #[serde(default)]
    pub arpack_best_over_ours_per_round_median: Option<f64>,
    #[serde(default)]
    pub arpack_best_agreement: Option<f64>,
    #[serde(default)]
    pub arpack_best_agreement_free_rotation: Option<f64>,
    #[serde(default)]
    pub slepc_best: Option<f64>,
    #[serde(default)]
    pub slepc_best_config: Option<String>,
    #[serde(default)]
    pub slepc_best_over_ours: Option<f64>,
    #[serde(default)]
    pub slepc_best_over_ours_per_round_median: Option<f64>,
    #[serde(default)]
    pub slepc_best_agreement: Option<f64>,
    #[serde(default)]
    pub slepc_best_agreement_free_rotation: Option<f64>,
    /// The naive configurations (library defaults): time, time limit, or why not run.
    #[serde(default)]
    pub naive_arpack: Option<f64>,
    #[serde(default)]
    pub naive_arpack_at_least: Option<f64>,
    #[serde(default)]
    pub naive_arpack_status: Option<String>,
    #[serde(default)]
    pub naive_slepc: Option<f64>,
    #[serde(default)]
    pub naive_slepc_at_least: Option<f64>,
    #[serde(default)]
    pub naive_slepc_status: Option<String>,
    #[serde(default)]
    pub configurations: PencilConfigs,
    /// Per library (superlu, umfpack_ctypes, mumps, umfpack_petsc, and `*_naive`).
    #[serde(default)]
    pub lower_bounds: BTreeMap<String, LowerBound>,
    /// LAPACK QZ through `scipy.linalg.eig` [s].
    #[serde(default)]
    pub scipy_eig_lapack: Option<f64>,
    #[serde(default)]
    pub scipy_eig_agreement_free_rotation: Option<f64>,
    #[serde(default)]
    pub ours_dense_over_lapack: Option<f64>,
}

/// How one configuration is set up, as the file describes it.
#[derive(Debug, Clone, Deserialize)]
pub struct ConfigDescription {
    pub configuration: String,
    #[serde(default)]
    pub naive: bool,
}

/// The configurations of both peers, by name.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct Configurations {
    #[serde(default)]
    pub arpack: BTreeMap<String, ConfigDescription>,
    #[serde(default)]
    pub slepc: BTreeMap<String, ConfigDescription>,
}

/// `bench/peers.json`.
#[derive(Debug, Clone, Deserialize)]
pub struct Peers {
    #[serde(default)]
    pub python: Option<String>,
    #[serde(default)]
    pub numpy: Option<String>,
    #[serde(default)]
    pub scipy: Option<String>,
    #[serde(default)]
    pub petsc: Option<String>,
    #[serde(default)]
    pub slepc4py: Option<String>,
    #[serde(default)]
    pub umfpack: Option<String>,
    #[serde(default)]
    pub nproc: Option<u32>,
    #[serde(default)]
    pub rounds: Option<u32>,
    /// Why absolute times vary (a shared machine) and how the ratios stay fair.
    #[serde(default)]
    pub shared_machine: Option<String>,
    #[serde(default)]
    pub load_average_start: Option<Vec<f64>>,
    #[serde(default)]
    pub load_average_end: Option<Vec<f64>>,
    pub command: String,
    #[serde(default)]
    pub configurations: Configurations,
    pub pencils: Vec<Pencil>,
}

/// Both benchmark files; each may be absent.
#[derive(Debug, Clone)]
pub struct Benchmarks {
    pub scaling: Option<Scaling>,
    pub peers: Option<Peers>,
}

/// Parses one file's text; errors name `file` and the JSON path of the failure.
pub fn parse<T: serde::de::DeserializeOwned>(text: &str, file: &str) -> Result<T, BenchmarkError> {
    serde_json::from_str(text).map_err(|e| {
        let field = json_path(text, e.line(), e.column());
        BenchmarkError::Malformed {
            file: file.into(),
            field: if field.is_empty() {
                "(top level)".into()
            } else {
                field
            },
            message: e.to_string(),
        }
    })
}

/// The JSON path (`cases[2].krylov.total`) of the innermost value open at 1-based
/// `line` and `column` (bytes) of `text`: a lexical scan, no validation.
fn json_path(text: &str, line: usize, column: usize) -> String {
    enum Frame {
        Object {
            key: Option<String>,
            expect_key: bool,
        },
        Array(usize),
    }
    let start: usize = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum();
    let mut end = (start + column).min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    let mut stack: Vec<Frame> = vec![];
    let mut chars = text[..end].chars();
    while let Some(ch) = chars.next() {
        match ch {
            '"' => {
                let mut s = String::new();
                while let Some(c) = chars.next() {
                    match c {
                        '\\' => {
                            chars.next();
                        }
                        '"' => break,
                        c => s.push(c),
                    }
                }
                if let Some(Frame::Object { key, expect_key }) = stack.last_mut() {
                    if *expect_key {
                        *key = Some(s);
                        *expect_key = false;
                    }
                }
            }
            '{' => stack.push(Frame::Object {
                key: None,
                expect_key: true,
            }),
            '[' => stack.push(Frame::Array(0)),
            '}' | ']' => {
                stack.pop();
            }
            ',' => match stack.last_mut() {
                Some(Frame::Array(i)) => *i += 1,
                Some(Frame::Object { key, expect_key }) => {
                    *key = None;
                    *expect_key = true;
                }
                None => {}
            },
            _ => {}
        }
    }
    let mut path = String::new();
    for f in &stack {
        match f {
            Frame::Object { key: Some(k), .. } => {
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(k);
            }
            Frame::Object { key: None, .. } => {}
            Frame::Array(i) => path.push_str(&format!("[{i}]")),
        }
    }
    path
}
