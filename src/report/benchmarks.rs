//! The report's solver-performance section, drawn from the committed benchmark files
//! `bench/scaling.json` (`cargo run --release --bin bench`) and `bench/peers.json`
//! (`bash bench/peers.sh`). Nothing is timed here: every number shown is read from
//! those files (ratios and percentages of the targets are computed from them), so
//! regenerating the report stays fast and deterministic.
//!
//! All times are wall-clock seconds [s] (medians of the repeated runs recorded in the
//! files); "order" is the order of the descriptor pencil (A, E), i.e. the number of
//! state-space unknowns 2n + m.

use super::format;
use super::plots::{xy_plot, Axes, LegendPosition, Marker, PlotError, PlotStyle, Series};
use serde::{Deserialize, Serialize};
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

/// Targets of issue 6 (dimensionless ratios of times).
/// Ours must be faster than SLEPc: SLEPc time / our time above this.
pub const TARGET_SLEPC: f64 = 1.0;
/// ARPACK + SuperLU time / our time at ≈ 1e5 unknowns, at least.
pub const TARGET_ARPACK: f64 = 5.0;
/// The order at which the ARPACK target is stated.
pub const TARGET_ARPACK_ORDER: u64 = 100_000;
/// Our Krylov–Schur time / the lower bound (one LU + 2·nev solves), at most.
pub const TARGET_LOWER_BOUND: f64 = 1.5;
/// Our dense eigen time / LAPACK `scipy.linalg.eig`, at most.
pub const TARGET_LAPACK: f64 = 1.2;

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
    Plot(#[from] PlotError),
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

/// One exported pencil timed by ours and by the peers (times in s).
#[derive(Debug, Clone, Deserialize)]
pub struct Pencil {
    pub elements_per_blade: u32,
    pub order: u64,
    pub nnz_a: u64,
    /// Shift σ [1/s].
    pub shift: f64,
    pub nev: u32,
    pub ncv: u32,
    pub tol: f64,
    /// Our Krylov–Schur on the pencil [s].
    pub ours_krylov_schur: f64,
    /// One faer LU + 2·nev solves [s].
    #[serde(default)]
    pub ours_lower_bound_faer: Option<f64>,
    /// Our dense eigen stage, from the scaling study [s].
    #[serde(default)]
    pub ours_dense_eigen: Option<f64>,
    /// SciPy `eigs` (ARPACK) with SuperLU [s]; absent/null when not run or timed out.
    #[serde(default)]
    pub arpack_superlu: Option<f64>,
    /// The time limit ARPACK exceeded [s].
    #[serde(default)]
    pub arpack_superlu_at_least: Option<f64>,
    /// SLEPc Krylov–Schur, shift-and-invert [s].
    #[serde(default)]
    pub slepc_krylov_schur: Option<f64>,
    /// LAPACK QZ through `scipy.linalg.eig` [s].
    #[serde(default)]
    pub scipy_eig_lapack: Option<f64>,
    /// Relative one-to-one agreement with our nev values.
    #[serde(default)]
    pub arpack_agreement: Option<f64>,
    #[serde(default)]
    pub slepc_agreement: Option<f64>,
    /// Relative agreement on the free rotation pair.
    #[serde(default)]
    pub arpack_agreement_free_rotation: Option<f64>,
    #[serde(default)]
    pub slepc_agreement_free_rotation: Option<f64>,
    #[serde(default)]
    pub scipy_eig_agreement_free_rotation: Option<f64>,
    #[serde(default)]
    pub arpack_superlu_over_ours: Option<f64>,
    #[serde(default)]
    pub slepc_krylov_schur_over_ours: Option<f64>,
    #[serde(default)]
    pub ours_over_lower_bound_faer: Option<f64>,
    #[serde(default)]
    pub ours_dense_over_lapack: Option<f64>,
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
    pub slepc4py: Option<String>,
    #[serde(default)]
    pub cpus: Option<u32>,
    #[serde(default)]
    pub repeats: Option<u32>,
    pub command: String,
    pub pencils: Vec<Pencil>,
}

/// Both benchmark files; each may be absent.
#[derive(Debug, Clone)]
pub struct Benchmarks {
    pub scaling: Option<Scaling>,
    pub peers: Option<Peers>,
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

// ---------------------------------------------------------------------------------
// Figures

/// `(path relative to the report directory, SVG)` of every figure the data allow.
pub fn figures(b: Option<&Benchmarks>) -> Result<Vec<(String, String)>, BenchmarkError> {
    let mut out = vec![];
    if let Some(s) = b.and_then(|b| b.scaling.as_ref()) {
        out.push((SCALING_FIGURE.to_string(), scaling_figure(s)?));
    }
    if let Some(p) = b.and_then(|b| b.peers.as_ref()) {
        out.push((PEERS_FIGURE.to_string(), peers_figure(p)?));
    }
    Ok(out)
}

fn style() -> PlotStyle {
    PlotStyle::default()
        .with_legend(LegendPosition::OutsideRight)
        .with_size(940, 520)
}

const ORDER_LABEL: &str = "pencil order (state-space unknowns)";
const TIME_LABEL: &str = "time (s)";

/// Labels of the scaling figure's series, in drawing order.
pub const SCALING_SERIES: [&str; 5] = [
    "Krylov–Schur, total per operating point",
    "Krylov–Schur, eigen stage",
    "lower bound (one LU + 2·nev solves)",
    "dense path, total",
    "reference slope ∝ order^1.2",
];

/// Log–log time against pencil order: the Krylov–Schur total and eigen stage, the
/// lower bound, the dense total where measured, and a dashed order^1.2 line through
/// the first Krylov–Schur point.
pub fn scaling_figure(s: &Scaling) -> Result<String, PlotError> {
    let pts = |f: &dyn Fn(&ScalingCase) -> Option<f64>| -> Vec<(f64, f64)> {
        s.cases
            .iter()
            .filter_map(|c| Some((c.order as f64, f(c)?)))
            .collect()
    };
    let total = pts(&|c| Some(c.krylov.total));
    let mut series = vec![
        Series::line(SCALING_SERIES[0], total.clone())
            .with_marker(Some(Marker::Circle))
            .with_color(0),
        Series::line(SCALING_SERIES[1], pts(&|c| Some(c.krylov.eigen)))
            .with_marker(Some(Marker::Square))
            .with_color(1),
        Series::line(SCALING_SERIES[2], pts(&|c| Some(c.lower_bound)))
            .with_marker(Some(Marker::Triangle))
            .with_color(2),
        Series::line(
            SCALING_SERIES[3],
            pts(&|c| c.dense.as_ref().map(|d| d.total)),
        )
        .with_marker(Some(Marker::Cross))
        .with_color(3),
    ];
    if let (Some(&(n0, t0)), Some(n1)) = (total.first(), total.iter().map(|p| p.0).reduce(f64::max))
    {
        let line = [n0, n1]
            .iter()
            .map(|&n| (n, t0 * (n / n0).powf(REFERENCE_EXPONENT)))
            .collect();
        series.push(
            Series::line(SCALING_SERIES[4], line)
                .with_dash(true)
                .with_color(6),
        );
    }
    let axes = Axes::new(
        "Time per operating point against pencil order (bench/scaling.json)",
        ORDER_LABEL,
        TIME_LABEL,
    )
    .with_log(true, true);
    xy_plot(&style(), &axes, &series)
}

/// Labels of the peers figure's series, in drawing order.
pub const PEERS_SERIES: [&str; 5] = [
    "ours, Krylov–Schur",
    "ARPACK + SuperLU (SciPy eigs)",
    "SLEPc Krylov–Schur",
    "ours, dense eigen",
    "LAPACK QZ (scipy.linalg.eig)",
];

/// Log–log eigen-solve time against pencil order for ours and the peers.
pub fn peers_figure(p: &Peers) -> Result<String, PlotError> {
    let pts = |f: &dyn Fn(&Pencil) -> Option<f64>| -> Vec<(f64, f64)> {
        p.pencils
            .iter()
            .filter_map(|c| Some((c.order as f64, f(c)?)))
            .collect()
    };
    let series = vec![
        Series::line(PEERS_SERIES[0], pts(&|c| Some(c.ours_krylov_schur)))
            .with_marker(Some(Marker::Circle))
            .with_color(0),
        Series::line(PEERS_SERIES[1], pts(&|c| c.arpack_superlu))
            .with_marker(Some(Marker::Square))
            .with_color(1),
        Series::line(PEERS_SERIES[2], pts(&|c| c.slepc_krylov_schur))
            .with_marker(Some(Marker::Triangle))
            .with_color(2),
        Series::line(PEERS_SERIES[3], pts(&|c| c.ours_dense_eigen))
            .with_marker(Some(Marker::HollowCircle))
            .with_color(3),
        Series::line(PEERS_SERIES[4], pts(&|c| c.scipy_eig_lapack))
            .with_marker(Some(Marker::Cross))
            .with_color(4),
    ];
    let axes = Axes::new(
        "Eigenvalue solve on the same pencils (bench/peers.json)",
        ORDER_LABEL,
        TIME_LABEL,
    )
    .with_log(true, true);
    xy_plot(&style(), &axes, &series)
}

// ---------------------------------------------------------------------------------
// Context

/// One mesh of the scaling table (formatted; times in s).
#[derive(Serialize)]
pub struct ScalingRow {
    pub elements: String,
    pub dofs: String,
    pub order: String,
    pub nnz_a: String,
    pub ks_total: String,
    pub ks_eigen: String,
    pub lower_bound: String,
    pub eigen_over_lower_bound: String,
    /// "—" where the dense path was not run.
    pub dense_total: String,
    pub agreement: String,
    /// Largest attainable accuracy of the free rotation values [1/s].
    pub accuracy: String,
}

#[derive(Serialize)]
pub struct ScalingContext {
    pub machine: String,
    pub command: String,
    pub description: String,
    pub figure: String,
    pub rows: Vec<ScalingRow>,
    /// "Krylov–Schur total: 1.12 (…)" lines.
    pub fits: Vec<String>,
}

/// One pencil of the peers table (formatted; times in s, ratios dimensionless).
#[derive(Serialize)]
pub struct PeerRow {
    pub elements: String,
    pub order: String,
    pub ours: String,
    pub arpack: String,
    pub slepc: String,
    pub ours_dense: String,
    pub lapack: String,
    pub arpack_over_ours: String,
    pub slepc_over_ours: String,
    pub ours_over_lower_bound: String,
    pub dense_over_lapack: String,
    /// Free-rotation agreement "ARPACK / SLEPc / LAPACK".
    pub agreement_free_rotation: String,
    /// Agreement over all nev values "ARPACK / SLEPc".
    pub agreement_all: String,
}

#[derive(Serialize)]
pub struct PeersContext {
    pub command: String,
    /// Interpreter and library versions, CPUs and repeats, as recorded.
    pub environment: String,
    /// Shift, nev, ncv, tolerance (the same for every pencil when they agree).
    pub settings: String,
    pub figure: String,
    pub rows: Vec<PeerRow>,
}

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

const DASH: &str = "—";

fn opt(x: Option<f64>, sig: usize) -> String {
    x.map(|v| format::real(v, sig))
        .unwrap_or_else(|| DASH.into())
}

/// A short decimal (3 significant digits, trailing zeros dropped): 0.05, 0.3.
fn short(x: f64) -> String {
    let s = format::real(x, 3);
    if s.contains('.') && !s.contains('e') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

fn order(n: u64) -> String {
    format::integer(n)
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
        scaling_findings(s, &mut findings);
    }
    if let Some(p) = peers {
        peer_findings(p, &mut findings);
        peer_targets(p, &mut targets);
    }
    PerformanceContext {
        scaling: scaling.map(scaling_context),
        peers: peers.map(peers_context),
        missing,
        findings,
        targets,
    }
}

fn scaling_context(s: &Scaling) -> ScalingContext {
    let rows = s
        .cases
        .iter()
        .map(|c| ScalingRow {
            elements: c.elements_per_blade.to_string(),
            dofs: format::integer(c.dofs),
            order: order(c.order),
            nnz_a: format::integer(c.nnz_a),
            ks_total: format::real(c.krylov.total, 3),
            ks_eigen: format::real(c.krylov.eigen, 3),
            lower_bound: format::real(c.lower_bound, 3),
            eigen_over_lower_bound: format::real(c.eigen_over_lower_bound, 3),
            dense_total: opt(c.dense.as_ref().map(|d| d.total), 3),
            agreement: opt(c.krylov_vs_dense_relative, 2),
            accuracy: opt(
                c.krylov_stats
                    .attainable_accuracy
                    .iter()
                    .copied()
                    .reduce(f64::max),
                2,
            ),
        })
        .collect();
    let range = |f: &Fit| match (f.elements.first(), f.elements.last()) {
        (Some(a), Some(b)) if a != b => format!(" ({a} to {b} elements per blade)"),
        (Some(a), _) => format!(" ({a} elements per blade)"),
        _ => String::new(),
    };
    let fits = [
        (
            "Krylov–Schur, total per operating point",
            &s.krylov_total_fit,
        ),
        ("Krylov–Schur, eigen stage", &s.krylov_eigen_fit),
        ("dense path, total", &s.dense_total_fit),
    ]
    .iter()
    .filter_map(|(name, f)| {
        f.as_ref()
            .map(|f| format!("{name}: {}{}", format::real(f.exponent, 3), range(f)))
    })
    .collect();
    ScalingContext {
        machine: s.machine.clone(),
        command: s.command.clone(),
        description: s.description.clone().unwrap_or_default(),
        figure: SCALING_FIGURE.into(),
        rows,
        fits,
    }
}

fn scaling_findings(s: &Scaling, out: &mut Vec<String>) {
    let (Some(first), Some(last)) = (
        s.cases.iter().min_by_key(|c| c.order),
        s.cases.iter().max_by_key(|c| c.order),
    ) else {
        return;
    };
    if first.order != last.order {
        let grow = last.krylov.total / first.krylov.total;
        let size = last.order as f64 / first.order as f64;
        out.push(format!(
            "The Krylov–Schur path per operating point: {} s at order {} ({} elements per blade) to {} s at order {} ({} elements per blade), {}× the time for {}× the unknowns.",
            format::real(first.krylov.total, 3),
            order(first.order),
            first.elements_per_blade,
            format::real(last.krylov.total, 3),
            order(last.order),
            last.elements_per_blade,
            format::real(grow, 3),
            format::real(size, 3),
        ));
    }
    let newton_share = 100.0 * last.krylov.newton / last.krylov.total;
    out.push(format!(
        "At the largest mesh (order {}), the Newton iteration for the operating point takes {} s of the {} s ({} %{}); the eigen stage takes {} s, {}× the lower bound.",
        order(last.order),
        format::real(last.krylov.newton, 3),
        format::real(last.krylov.total, 3),
        format::real(newton_share, 2),
        last.newton_iterations
            .map(|k| format!(", {k} iterations"))
            .unwrap_or_default(),
        format::real(last.krylov.eigen, 3),
        format::real(last.eigen_over_lower_bound, 3),
    ));
    if let Some((c, d)) = s
        .cases
        .iter()
        .filter_map(|c| Some((c, c.dense.as_ref()?)))
        .max_by_key(|(c, _)| c.order)
    {
        out.push(format!(
            "The largest mesh with a dense run ({} elements per blade, order {}): dense path {} s, Krylov–Schur {} s, {}× faster{}.",
            c.elements_per_blade,
            order(c.order),
            format::real(d.total, 3),
            format::real(c.krylov.total, 3),
            format::real(d.total / c.krylov.total, 3),
            c.krylov_vs_dense_relative
                .map(|a| format!("; the free rotation values agree to {} (relative)", format::real(a, 2)))
                .unwrap_or_default(),
        ));
    }
}

fn peers_context(p: &Peers) -> PeersContext {
    let mut env = vec![];
    for (name, v) in [
        ("Python", &p.python),
        ("NumPy", &p.numpy),
        ("SciPy", &p.scipy),
        ("slepc4py", &p.slepc4py),
    ] {
        if let Some(v) = v {
            env.push(format!("{name} {v}"));
        }
    }
    if let Some(c) = p.cpus {
        env.push(format!("{c} CPUs"));
    }
    if let Some(r) = p.repeats {
        env.push(format!("medians of {r} runs"));
    }
    let settings: Vec<String> = p
        .pencils
        .iter()
        .map(|c| {
            format!(
                "σ = {} 1/s, nev = {}, ncv = {}, tol = {}",
                short(c.shift),
                c.nev,
                c.ncv,
                format::real(c.tol, 1)
            )
        })
        .collect();
    let settings = match settings.first() {
        Some(f) if settings.iter().all(|s| s == f) => f.clone(),
        _ => "per pencil, see the file".into(),
    };
    let rows = p
        .pencils
        .iter()
        .map(|c| PeerRow {
            elements: c.elements_per_blade.to_string(),
            order: order(c.order),
            ours: format::real(c.ours_krylov_schur, 3),
            arpack: match (c.arpack_superlu, c.arpack_superlu_at_least) {
                (Some(t), _) => format::real(t, 3),
                (None, Some(l)) => format!("> {}", format::real(l, 3)),
                (None, None) => DASH.into(),
            },
            slepc: opt(c.slepc_krylov_schur, 3),
            ours_dense: opt(c.ours_dense_eigen, 3),
            lapack: opt(c.scipy_eig_lapack, 3),
            arpack_over_ours: opt(c.arpack_superlu_over_ours, 3),
            slepc_over_ours: opt(c.slepc_krylov_schur_over_ours, 3),
            ours_over_lower_bound: opt(c.ours_over_lower_bound_faer, 3),
            dense_over_lapack: opt(c.ours_dense_over_lapack, 3),
            agreement_free_rotation: [
                c.arpack_agreement_free_rotation,
                c.slepc_agreement_free_rotation,
                c.scipy_eig_agreement_free_rotation,
            ]
            .map(|a| opt(a, 2))
            .join(" / "),
            agreement_all: [c.arpack_agreement, c.slepc_agreement]
                .map(|a| opt(a, 2))
                .join(" / "),
        })
        .collect();
    PeersContext {
        command: p.command.clone(),
        environment: env.join(", "),
        settings,
        figure: PEERS_FIGURE.into(),
        rows,
    }
}

/// A per-pencil quantity that may be absent.
type Ratio = fn(&Pencil) -> Option<f64>;

fn peer_findings(p: &Peers, out: &mut Vec<String>) {
    let Some(last) = p.pencils.iter().max_by_key(|c| c.order) else {
        return;
    };
    let mut parts = vec![];
    if let Some(r) = last.slepc_krylov_schur_over_ours {
        parts.push(speed(r, "SLEPc"));
    }
    match (last.arpack_superlu_over_ours, last.arpack_superlu_at_least) {
        (Some(r), _) => parts.push(speed(r, "ARPACK + SuperLU")),
        (None, Some(l)) => parts.push(format!(
            "ARPACK + SuperLU did not finish within {} s",
            format::real(l, 3)
        )),
        _ => {}
    }
    if !parts.is_empty() {
        out.push(format!(
            "At the largest pencil (order {}), ours ({} s) is {}.",
            order(last.order),
            format::real(last.ours_krylov_schur, 3),
            parts.join(" and ")
        ));
    }
    let ratios: [(&str, Ratio); 2] = [
        ("ARPACK + SuperLU", |c| c.arpack_superlu_over_ours),
        ("SLEPc", |c| c.slepc_krylov_schur_over_ours),
    ];
    for (name, ratio) in ratios {
        let slower: Vec<String> = p
            .pencils
            .iter()
            .filter_map(|c| Some((c, ratio(c)?)))
            .filter(|(_, r)| *r < 1.0)
            .map(|(c, r)| {
                format!(
                    "order {} (ours {}× slower; {name} time / ours = {})",
                    order(c.order),
                    format::real(1.0 / r, 3),
                    format::real(r, 3)
                )
            })
            .collect();
        if !slower.is_empty() {
            out.push(format!(
                "{name} is faster than ours at {}.",
                slower.join(", ")
            ));
        }
    }
    let worst = |f: Ratio| {
        p.pencils
            .iter()
            .filter_map(|c| Some((f(c)?, c.order)))
            .fold(None, |m: Option<(f64, u64)>, x| match m {
                Some(m) if m.0 >= x.0 => Some(m),
                _ => Some(x),
            })
    };
    let fr = [
        ("ARPACK", worst(|c| c.arpack_agreement_free_rotation)),
        ("SLEPc", worst(|c| c.slepc_agreement_free_rotation)),
        ("LAPACK", worst(|c| c.scipy_eig_agreement_free_rotation)),
    ];
    let fr: Vec<String> = fr
        .iter()
        .filter_map(|(n, w)| {
            w.map(|(a, o)| format!("{n} {} (order {})", format::real(a, 2), order(o)))
        })
        .collect();
    if !fr.is_empty() {
        out.push(format!(
            "On the free rotation pair the peers agree with ours to at worst (relative): {}.",
            fr.join(", ")
        ));
    }
}

/// "20.7× faster than SLEPc" or "1.08× slower than SLEPc" from peer time / ours.
fn speed(ratio: f64, peer: &str) -> String {
    if ratio >= 1.0 {
        format!("{}× faster than {peer}", format::real(ratio, 3))
    } else {
        format!("{}× slower than {peer}", format::real(1.0 / ratio, 3))
    }
}

/// "order 485 (2.09×, 39 % above the target)" for a ratio that must stay ≤ `target`
/// (`upper`) or ≥ `target`.
fn against(c: &Pencil, r: f64, target: f64, upper: bool) -> String {
    let met = if upper { r <= target } else { r >= target };
    if met {
        format!("{} ({}×)", order(c.order), format::real(r, 3))
    } else {
        let miss = if upper {
            100.0 * (r / target - 1.0)
        } else {
            100.0 * (1.0 - r / target)
        };
        format!(
            "{} ({}×, {} % {} the target)",
            order(c.order),
            format::real(r, 3),
            format::real(miss, 2),
            if upper { "above" } else { "below" }
        )
    }
}

/// "met at orders …; missed at orders …" over the pencils that have the ratio.
fn verdict(p: &Peers, ratio: Ratio, target: f64, upper: bool) -> String {
    let (mut met, mut missed) = (vec![], vec![]);
    for c in &p.pencils {
        let Some(r) = ratio(c) else { continue };
        let ok = if upper { r <= target } else { r >= target };
        let text = against(c, r, target, upper);
        if ok {
            met.push(text);
        } else {
            missed.push(text);
        }
    }
    let all = |n: usize| match n {
        1 => "at the only pencil measured, order".to_string(),
        2 => "at both pencils measured, orders".to_string(),
        n => format!("at all {n} pencils measured, orders"),
    };
    let orders = |v: &[String]| {
        format!(
            "{} {}",
            if v.len() == 1 { "order" } else { "orders" },
            v.join(", ")
        )
    };
    match (met.is_empty(), missed.is_empty()) {
        (true, true) => "not measured".into(),
        (false, true) => format!("met {} {}", all(met.len()), met.join(", ")),
        (true, false) => format!("missed {} {}", all(missed.len()), missed.join(", ")),
        (false, false) => format!("met at {}; missed at {}", orders(&met), orders(&missed)),
    }
}

fn peer_targets(p: &Peers, out: &mut Vec<String>) {
    out.push(format!(
        "Faster than SLEPc Krylov–Schur (SLEPc/ours > {}): {}.",
        short(TARGET_SLEPC),
        verdict(p, |c| c.slepc_krylov_schur_over_ours, TARGET_SLEPC, false)
    ));
    if let Some(last) = p.pencils.iter().max_by_key(|c| c.order) {
        let size = if last.order < TARGET_ARPACK_ORDER {
            format!(
                "not measured at that size, the largest pencil measured has order {}, below {}",
                order(last.order),
                format::integer(TARGET_ARPACK_ORDER)
            )
        } else {
            format!(
                "the largest pencil measured has order {}",
                order(last.order)
            )
        };
        let there = match last.arpack_superlu_over_ours {
            Some(r) if r >= TARGET_ARPACK => format!(
                "; at that pencil ARPACK/ours = {} (met there)",
                format::real(r, 3)
            ),
            Some(r) => format!(
                "; at that pencil ARPACK/ours = {} (missed there, {} % below the target)",
                format::real(r, 3),
                format::real(100.0 * (1.0 - r / TARGET_ARPACK), 2)
            ),
            None => match last.arpack_superlu_at_least {
                // a timed-out run bounds the ratio from below
                Some(t) if t / last.ours_krylov_schur >= TARGET_ARPACK => format!(
                    "; at that pencil ARPACK did not finish within {} s, so ARPACK/ours ≥ {} (met there)",
                    format::real(t, 3),
                    format::real(t / last.ours_krylov_schur, 3)
                ),
                Some(t) => format!(
                    "; at that pencil ARPACK did not finish within {} s (ARPACK/ours ≥ {}, not enough to decide)",
                    format::real(t, 3),
                    format::real(t / last.ours_krylov_schur, 3)
                ),
                None => "; ARPACK has no time at that pencil".into(),
            },
        };
        out.push(format!(
            "At least {}× faster than ARPACK + SuperLU at ≈ {} unknowns (ARPACK/ours ≥ {}): {size}{there}. Over all pencils: {}.",
            short(TARGET_ARPACK),
            format::integer(TARGET_ARPACK_ORDER),
            short(TARGET_ARPACK),
            verdict(p, |c| c.arpack_superlu_over_ours, TARGET_ARPACK, false)
        ));
    }
    out.push(format!(
        "Within {}× of the lower bound, one faer LU of A − σE plus 2·nev solves{} (ours/lower bound ≤ {}): {}.",
        short(TARGET_LOWER_BOUND),
        p.pencils
            .first()
            .map(|c| format!(", nev = {}", c.nev))
            .unwrap_or_default(),
        short(TARGET_LOWER_BOUND),
        verdict(p, |c| c.ours_over_lower_bound_faer, TARGET_LOWER_BOUND, true)
    ));
    out.push(format!(
        "Dense path within {}× of LAPACK scipy.linalg.eig (ours dense/LAPACK ≤ {}): {}.",
        short(TARGET_LAPACK),
        short(TARGET_LAPACK),
        verdict(p, |c| c.ours_dense_over_lapack, TARGET_LAPACK, true)
    ));
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn root() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
    }

    #[test]
    fn committed_files_parse() {
        let b = load(&root()).unwrap().expect("committed benchmark files");
        let s = b.scaling.as_ref().unwrap();
        assert_eq!(
            s.cases
                .iter()
                .map(|c| c.elements_per_blade)
                .collect::<Vec<_>>(),
            [10, 30, 100, 300, 1000, 3000]
        );
        assert!(s.cases.iter().filter(|c| c.dense.is_some()).count() >= 2);
        assert!(s.krylov_total_fit.is_some());
        let p = b.peers.as_ref().unwrap();
        assert_eq!(p.pencils.len(), s.cases.len());
        assert!(p.pencils.iter().any(|c| c.scipy_eig_lapack.is_none()));
        let ctx = context(Some(&b));
        assert!(ctx.missing.is_empty());
        assert_eq!(ctx.scaling.as_ref().unwrap().rows.len(), 6);
        assert_eq!(ctx.scaling.as_ref().unwrap().rows[5].dense_total, DASH);
        assert_eq!(ctx.targets.len(), 4);
        // the order of the largest pencil as the file has it
        assert!(
            ctx.targets[1].contains("36\u{202F}125"),
            "{}",
            ctx.targets[1]
        );
        let (md, html) = crate::report::render::render(&with_performance(ctx)).unwrap();
        assert!(html.contains("<h2 id=\"performance\">Solver performance (scaling and peers)</h2>"));
        assert!(md.contains("## Solver performance (scaling and peers)"));
        for text in [&md, &html] {
            assert!(text.contains(&s.machine) && !text.contains("has not been run"));
            assert!(text.contains("scaling.svg") && text.contains("peers.svg"));
        }
    }

    /// A report context with no studies, only the performance section.
    fn with_performance(p: PerformanceContext) -> crate::report::context::ReportContext {
        let mut ctx = crate::report::context::build(&[], &[], "0".into());
        ctx.performance = Some(p);
        ctx
    }

    #[test]
    fn missing_files_give_none_and_the_commands() {
        let dir = std::env::temp_dir().join(format!("rotorfrm-bench-none-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        assert!(load(&dir).unwrap().is_none());
        let ctx = context(None);
        assert!(ctx.scaling.is_none() && ctx.peers.is_none());
        assert_eq!(ctx.missing[0].command, SCALING_COMMAND);
        assert_eq!(ctx.missing[1].command, PEERS_COMMAND);
        // the rendered section says so, with the commands
        let (md, html) = crate::report::render::render(&with_performance(ctx)).unwrap();
        for text in [&md, &html] {
            assert!(text.contains("has not been run"));
            assert!(text.contains(SCALING_COMMAND) && text.contains(PEERS_COMMAND));
        }
        assert!(figures(None).unwrap().is_empty());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn malformed_files_name_file_and_field() {
        let text = std::fs::read_to_string(root().join(SCALING_FILE)).unwrap();
        // a string where a time is expected
        let bad = text.replacen("\"total\": ", "\"total\": \"fast\", \"x\": ", 1);
        let e = parse::<Scaling>(&bad, SCALING_FILE)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with(SCALING_FILE), "{e}");
        assert!(e.contains("`cases[0].krylov.total`"), "{e}");
        // a required field removed from the third case
        let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v["cases"][2].as_object_mut().unwrap().remove("order");
        let bad = serde_json::to_string_pretty(&v).unwrap();
        let e = parse::<Scaling>(&bad, SCALING_FILE)
            .unwrap_err()
            .to_string();
        assert!(e.contains("`cases[2]`") && e.contains("order"), "{e}");
        let e = parse::<Peers>("{\"pencils\": [", PEERS_FILE)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with(PEERS_FILE) && e.contains("`pencils[0]`"),
            "{e}"
        );
        // a malformed file on disk is an error of load
        let dir = std::env::temp_dir().join(format!("rotorfrm-bench-bad-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("bench")).unwrap();
        std::fs::write(dir.join(PEERS_FILE), "{\"command\": 3}").unwrap();
        let e = load(&dir).unwrap_err().to_string();
        assert!(e.contains(PEERS_FILE) && e.contains("`command`"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn figures_have_one_series_per_path() {
        let b = load(&root()).unwrap().unwrap();
        let figs = figures(Some(&b)).unwrap();
        assert_eq!(
            figs.iter().map(|f| f.0.as_str()).collect::<Vec<_>>(),
            [SCALING_FIGURE, PEERS_FIGURE]
        );
        let s = b.scaling.as_ref().unwrap();
        let svg = &figs[0].1;
        for label in SCALING_SERIES {
            assert_eq!(svg.matches(label).count(), 1, "{label}");
        }
        // one circle per Krylov–Schur point plus the legend sample
        assert_eq!(svg.matches("<circle").count(), s.cases.len() + 1);
        assert!(svg.contains("time (s)") && svg.contains("pencil order"));
        let svg = &figs[1].1;
        for label in PEERS_SERIES {
            assert_eq!(svg.matches(label).count(), 1, "{label}");
        }
        assert_eq!(figures(Some(&b)).unwrap(), figs, "deterministic");
    }
}
