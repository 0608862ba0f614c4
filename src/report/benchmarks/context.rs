//! The formatted tables of the performance section (what the templates show), built
//! from the benchmark files. Times in s, ratios dimensionless.

use super::data::{ConfigRun, Fit, Peers, Pencil, Scaling};
use super::{PEERS_COMMAND, PEERS_FIGURE, SCALING_FIGURE};
use crate::report::format;
use serde::Serialize;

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

/// One pencil of the main peers table: ours against each peer's best configuration.
#[derive(Serialize)]
pub struct PeerRow {
    pub elements: String,
    pub order: String,
    pub ours: String,
    /// Ours in every round [s].
    pub ours_rounds: String,
    pub arpack: String,
    pub arpack_config: String,
    pub slepc: String,
    pub slepc_config: String,
    pub arpack_over_ours: String,
    pub slepc_over_ours: String,
    pub ours_over_lower_bound: String,
    /// Free-rotation agreement "ARPACK / SLEPc" of the best configurations.
    pub agreement_free_rotation: String,
    /// Agreement over all nev values "ARPACK / SLEPc".
    pub agreement_all: String,
    /// 1-minute load average before the first and after the last round.
    pub load: String,
}

/// One pencil of the naive table (library defaults, shown only to say why not).
#[derive(Serialize)]
pub struct NaiveRow {
    pub order: String,
    pub arpack: String,
    pub arpack_over_ours: String,
    /// "3.56e6 (65.5×)": nnz(L + U) and its ratio to the best configuration's.
    pub arpack_fill: String,
    pub slepc: String,
    pub slepc_over_ours: String,
    pub slepc_fill: String,
    pub slepc_ordering: String,
}

/// One pencil of the lower-bound table: each library's LU + 2·nev solves [s].
#[derive(Serialize)]
pub struct LowerBoundRow {
    pub order: String,
    pub ours: String,
    pub superlu: String,
    pub umfpack: String,
    pub mumps: String,
    pub umfpack_petsc: String,
    /// Our bound / the smallest peer bound.
    pub ours_over_best: String,
}

/// One configuration on one pencil (the full record).
#[derive(Serialize)]
pub struct ConfigRow {
    pub order: String,
    pub peer: &'static str,
    pub config: String,
    /// "naive" for the library defaults, "" otherwise.
    pub naive: &'static str,
    pub status: String,
    pub total: String,
    /// "0.647 / 0.731 / 0.0810": every round, in order [s].
    pub rounds: String,
    pub factorization: String,
    pub solves: String,
    pub solve_mean: String,
    pub iterations: String,
    pub fill: String,
    pub fill_over_nnz: String,
    pub ordering: String,
    pub agreement: String,
}

/// Our dense path against LAPACK where both ran.
#[derive(Serialize)]
pub struct DenseRow {
    pub order: String,
    pub ours: String,
    pub lapack: String,
    pub ours_over_lapack: String,
    pub agreement: String,
}

/// One configuration as the file describes it.
#[derive(Serialize)]
pub struct ConfigLine {
    pub peer: &'static str,
    pub name: String,
    pub naive: bool,
    pub configuration: String,
}

#[derive(Serialize)]
pub struct PeersContext {
    pub command: String,
    /// Interpreter and library versions, CPUs and rounds, as recorded.
    pub environment: String,
    /// Shift, nev, ncv, tolerance (the same for every pencil when they agree).
    pub settings: String,
    /// The file's note on the shared machine and the load averages recorded.
    pub machine_load: String,
    /// "5 %": the agreement limit of the best configurations.
    pub agreement_limit: String,
    pub figure: String,
    pub rows: Vec<PeerRow>,
    pub naive_rows: Vec<NaiveRow>,
    pub lower_bound_rows: Vec<LowerBoundRow>,
    pub config_rows: Vec<ConfigRow>,
    pub dense_rows: Vec<DenseRow>,
    pub configurations: Vec<ConfigLine>,
    /// The commands that reproduce the file.
    pub reproduce: Vec<String>,
}

pub(super) const DASH: &str = "—";

pub(super) fn opt(x: Option<f64>, sig: usize) -> String {
    x.map(|v| format::real(v, sig))
        .unwrap_or_else(|| DASH.into())
}

/// A short decimal (3 significant digits, trailing zeros dropped): 0.05, 0.3.
pub(super) fn short(x: f64) -> String {
    let s = format::real(x, 3);
    if s.contains('.') && !s.contains('e') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

pub(super) fn order(n: u64) -> String {
    format::integer(n)
}

pub(super) fn scaling_context(s: &Scaling) -> ScalingContext {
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

/// "0.647 / 0.731 / 0.0810" (every round, in order) or "—".
fn round_times(t: &[f64]) -> String {
    if t.is_empty() {
        return DASH.into();
    }
    t.iter()
        .map(|x| format::real(*x, 3))
        .collect::<Vec<_>>()
        .join(" / ")
}

/// "3.12 (2.85)": the ratio of the medians and, in parentheses, the median of the
/// per-round ratios.
fn ratio_text(of_medians: Option<f64>, per_round: Option<f64>) -> String {
    match (of_medians, per_round) {
        (Some(a), Some(b)) => format!("{} ({})", format::real(a, 3), format::real(b, 3)),
        (a, _) => opt(a, 3),
    }
}

/// A naive time, "> limit" when it timed out, or "not run".
fn naive_time(t: Option<f64>, at_least: Option<f64>, status: &Option<String>) -> String {
    match (t, at_least) {
        (Some(t), _) => format::real(t, 3),
        (None, Some(l)) => format!("> {} (stopped)", format::real(l, 3)),
        _ => status
            .as_ref()
            .map(|s| format!("not run: {s}"))
            .unwrap_or_else(|| DASH.into()),
    }
}

/// The naive configuration of a peer on a pencil, if recorded.
fn naive_of(cs: &std::collections::BTreeMap<String, ConfigRun>) -> Option<&ConfigRun> {
    cs.values().find(|c| c.naive)
}

fn best_of<'a>(
    cs: &'a std::collections::BTreeMap<String, ConfigRun>,
    name: &Option<String>,
) -> Option<&'a ConfigRun> {
    name.as_ref().and_then(|n| cs.get(n))
}

/// "3.56e6 (65.5× the best)" — a naive fill against the best configuration's.
fn naive_fill(naive: Option<&ConfigRun>, best: Option<&ConfigRun>) -> String {
    let Some(f) = naive.and_then(|c| c.fill) else {
        return DASH.into();
    };
    match best.and_then(|b| b.fill).filter(|&b| b > 0) {
        Some(b) => format!(
            "{} ({}× the best's)",
            format::integer(f),
            format::real(f as f64 / b as f64, 3)
        ),
        None => format::integer(f),
    }
}

fn load_text(c: &Pencil) -> String {
    let one = |v: &Option<Vec<f64>>| v.as_ref().and_then(|v| v.first().copied());
    match (
        c.load_average_during.first().and_then(one),
        c.load_average_during.last().and_then(one),
    ) {
        (Some(a), Some(b)) => format!("{} → {}", short(a), short(b)),
        _ => DASH.into(),
    }
}

fn config_rows(c: &Pencil) -> Vec<ConfigRow> {
    let mut out = vec![];
    for (peer, cs) in [
        ("ARPACK", &c.configurations.arpack),
        ("SLEPc", &c.configurations.slepc),
    ] {
        let mut list: Vec<(&String, &ConfigRun)> = cs.iter().collect();
        // fastest first; those without a time (stopped, skipped) last
        list.sort_by(|a, b| {
            let t = |r: &ConfigRun| r.total.unwrap_or(f64::INFINITY);
            t(a.1).total_cmp(&t(b.1)).then(a.0.cmp(b.0))
        });
        for (name, r) in list {
            let status = match (r.status.as_str(), r.at_least, &r.reason, &r.error) {
                ("timeout", Some(l), _, _) => format!("stopped after {} s", format::real(l, 3)),
                ("skipped", _, Some(why), _) => format!("skipped: {why}"),
                (_, _, _, Some(e)) => format!("{}: {e}", r.status),
                (s, ..) => match r.rounds {
                    Some(1) if s == "ok" => "ok (1 round)".to_string(),
                    Some(n) if s == "ok" => format!("ok ({n} rounds)"),
                    _ => s.to_string(),
                },
            };
            out.push(ConfigRow {
                order: order(c.order),
                peer,
                config: name.clone(),
                naive: if r.naive { "naive" } else { "" },
                status,
                total: opt(r.total, 3),
                rounds: round_times(&r.total_runs),
                factorization: opt(r.factorization, 3),
                solves: r
                    .solves
                    .map(|n| n.to_string())
                    .unwrap_or_else(|| DASH.into()),
                solve_mean: opt(r.solve_mean, 3),
                iterations: r
                    .iterations
                    .map(|n| n.to_string())
                    .unwrap_or_else(|| DASH.into()),
                fill: r.fill.map(format::integer).unwrap_or_else(|| DASH.into()),
                fill_over_nnz: opt(r.fill_over_nnz, 3),
                ordering: r.ordering_used.clone().unwrap_or_else(|| DASH.into()),
                agreement: match (r.agreement_free_rotation, r.agreement) {
                    (None, None) => DASH.into(),
                    (a, b) => format!("{} / {}", opt(a, 2), opt(b, 2)),
                },
            });
        }
    }
    out
}

fn lower_bound_row(c: &Pencil) -> LowerBoundRow {
    let lb = |k: &str| {
        c.lower_bounds
            .get(k)
            .map(|b| format!("{} ({})", format::real(b.seconds, 3), b.config))
            .unwrap_or_else(|| DASH.into())
    };
    let best = c
        .lower_bounds
        .iter()
        .filter(|(k, _)| !k.ends_with("_naive"))
        .map(|(_, b)| b.seconds)
        .reduce(f64::min);
    LowerBoundRow {
        order: order(c.order),
        ours: opt(c.ours_lower_bound_faer, 3),
        superlu: lb("superlu"),
        umfpack: lb("umfpack_ctypes"),
        mumps: lb("mumps"),
        umfpack_petsc: lb("umfpack_petsc"),
        ours_over_best: match (c.ours_lower_bound_faer, best) {
            (Some(o), Some(b)) if b > 0.0 => format::real(o / b, 3),
            _ => DASH.into(),
        },
    }
}

fn environment(p: &Peers) -> String {
    let mut env = vec![];
    for (name, v) in [
        ("Python", &p.python),
        ("NumPy", &p.numpy),
        ("SciPy", &p.scipy),
        ("PETSc", &p.petsc),
        ("slepc4py", &p.slepc4py),
        ("UMFPACK", &p.umfpack),
    ] {
        if let Some(v) = v {
            env.push(format!("{name} {v}"));
        }
    }
    if let Some(c) = p.nproc {
        env.push(format!("nproc = {c}"));
    }
    if let Some(r) = p.rounds {
        env.push(format!("medians of {r} interleaved rounds"));
    }
    env.join(", ")
}

fn machine_load(p: &Peers) -> String {
    let la = |v: &Option<Vec<f64>>| {
        v.as_ref()
            .map(|v| v.iter().map(|x| short(*x)).collect::<Vec<_>>().join(", "))
    };
    let mut s = p.shared_machine.clone().unwrap_or_default();
    if let Some(first) = s.get(..1) {
        s = first.to_uppercase() + &s[1..];
    }
    if let (Some(a), Some(b)) = (la(&p.load_average_start), la(&p.load_average_end)) {
        if !s.is_empty() {
            s.push_str(". ");
        }
        s.push_str(&format!(
            "Load averages (1, 5, 15 min) at the start: {a}; at the end: {b}"
        ));
    }
    s
}

pub(super) fn peers_context(p: &Peers) -> PeersContext {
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
    let rows = p.pencils.iter().map(peer_row).collect();
    let naive_rows = p.pencils.iter().map(naive_row).collect();
    let dense_rows = p
        .pencils
        .iter()
        .filter(|c| c.scipy_eig_lapack.is_some() || c.ours_dense_eigen.is_some())
        .map(|c| DenseRow {
            order: order(c.order),
            ours: opt(c.ours_dense_eigen, 3),
            lapack: opt(c.scipy_eig_lapack, 3),
            ours_over_lapack: opt(c.ours_dense_over_lapack, 3),
            agreement: opt(c.scipy_eig_agreement_free_rotation, 2),
        })
        .collect();
    let mut configurations = vec![];
    for (peer, cs) in [
        ("ARPACK", &p.configurations.arpack),
        ("SLEPc", &p.configurations.slepc),
    ] {
        for (name, d) in cs {
            configurations.push(ConfigLine {
                peer,
                name: name.clone(),
                naive: d.naive,
                configuration: d.configuration.clone(),
            });
        }
    }
    PeersContext {
        command: p.command.clone(),
        environment: environment(p),
        settings,
        machine_load: machine_load(p),
        agreement_limit: p
            .pencils
            .iter()
            .find_map(|c| c.agreement_limit)
            .map(|l| format!("{} %", short(100.0 * l)))
            .unwrap_or_else(|| DASH.into()),
        figure: PEERS_FIGURE.into(),
        rows,
        naive_rows,
        lower_bound_rows: p.pencils.iter().map(lower_bound_row).collect(),
        config_rows: p.pencils.iter().flat_map(config_rows).collect(),
        dense_rows,
        configurations,
        reproduce: vec![
            PEERS_COMMAND.to_string(),
            "cargo run --release --bin bench -- --elements 10,30,100,300,1000,3000 --repeats 1 \
             --dense-max 0 --out target/export_scaling.json --export target/pencils"
                .to_string(),
            "/usr/bin/python3 bench/peers.py --pencils target/pencils --out bench/peers.json \
             --rounds 3"
                .to_string(),
        ],
    }
}

/// One row of the peers table: our time against each peer's best configuration.
fn peer_row(c: &Pencil) -> PeerRow {
    PeerRow {
        elements: c.elements_per_blade.to_string(),
        order: order(c.order),
        ours: format::real(c.ours_krylov_schur, 3),
        ours_rounds: round_times(&c.ours.total_runs),
        arpack: opt(c.arpack_best, 3),
        arpack_config: c.arpack_best_config.clone().unwrap_or_else(|| DASH.into()),
        slepc: opt(c.slepc_best, 3),
        slepc_config: c.slepc_best_config.clone().unwrap_or_else(|| DASH.into()),
        arpack_over_ours: ratio_text(
            c.arpack_best_over_ours,
            c.arpack_best_over_ours_per_round_median,
        ),
        slepc_over_ours: ratio_text(
            c.slepc_best_over_ours,
            c.slepc_best_over_ours_per_round_median,
        ),
        ours_over_lower_bound: opt(c.ours_over_lower_bound_faer, 3),
        agreement_free_rotation: [
            c.arpack_best_agreement_free_rotation,
            c.slepc_best_agreement_free_rotation,
        ]
        .map(|a| opt(a, 2))
        .join(" / "),
        agreement_all: [c.arpack_best_agreement, c.slepc_best_agreement]
            .map(|a| opt(a, 2))
            .join(" / "),
        load: load_text(c),
    }
}

/// One row of the table of each peer's naive configuration.
fn naive_row(c: &Pencil) -> NaiveRow {
    let (ca, cs) = (&c.configurations.arpack, &c.configurations.slepc);
    let ratio = |t: Option<f64>, l: Option<f64>| match (t, l) {
        (Some(t), _) => format::real(t / c.ours_krylov_schur, 3),
        (None, Some(l)) => format!("> {}", format::real(l / c.ours_krylov_schur, 3)),
        _ => DASH.into(),
    };
    NaiveRow {
        order: order(c.order),
        arpack: naive_time(
            c.naive_arpack,
            c.naive_arpack_at_least,
            &c.naive_arpack_status,
        ),
        arpack_over_ours: ratio(c.naive_arpack, c.naive_arpack_at_least),
        arpack_fill: naive_fill(naive_of(ca), best_of(ca, &c.arpack_best_config)),
        slepc: naive_time(c.naive_slepc, c.naive_slepc_at_least, &c.naive_slepc_status),
        slepc_over_ours: ratio(c.naive_slepc, c.naive_slepc_at_least),
        slepc_fill: naive_fill(naive_of(cs), best_of(cs, &c.slepc_best_config)),
        slepc_ordering: naive_of(cs)
            .and_then(|r| r.ordering_used.clone())
            .unwrap_or_else(|| DASH.into()),
    }
}
