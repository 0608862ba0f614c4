//! The "Solver performance" section: the layout of the numbers that
//! [`crate::report::benchmarks`] reads from `bench/*.json` (key columns first, the
//! per-configuration detail folded).

use crate::report::benchmarks::PerformanceContext;
use crate::report::document::{Block, Cell, Column, Figure, Row, Section, Table};

/// A table of text cells under `heads`; the columns after the first `text` ones are
/// numeric.
pub(super) fn grid(caption: &str, heads: &[&str], text: usize, rows: Vec<Vec<String>>) -> Table {
    Table {
        caption: caption.into(),
        columns: heads
            .iter()
            .enumerate()
            .map(|(k, h)| {
                if k < text {
                    Column::text(*h)
                } else {
                    Column::num(*h)
                }
            })
            .collect(),
        rows: rows
            .into_iter()
            .map(|r| Row::Cells(r.into_iter().map(Cell::new).collect()))
            .collect(),
        notes: vec![],
    }
}

fn bullets(lines: &[String]) -> String {
    lines
        .iter()
        .map(|l| format!("- {l}"))
        .collect::<Vec<_>>()
        .join("\n")
}

fn code(s: &str) -> String {
    format!("`{s}`")
}

/// The sections of the performance part (a section and its subsections).
/// `figures` maps a figure file to its SVG.
/// Length: one table after the other, in the order a reader meets them.
pub(super) fn sections(p: &PerformanceContext, figure: &dyn Fn(&str) -> String) -> Vec<Section> {
    let mut out = vec![];
    let mut top = Section::new(2, "Solver performance");
    let scaling_cmd = p
        .scaling
        .as_ref()
        .map_or("cargo run --release --bin bench".to_string(), |s| {
            s.command.clone()
        });
    let peers_cmd = p
        .peers
        .as_ref()
        .map_or("bash bench/peers.sh".to_string(), |s| s.command.clone());
    let mut intro = format!("The timings in this section are not measured while the report is generated. They are read from the committed files `bench/scaling.json`, written by `{scaling_cmd}`, and `bench/peers.json`, written by `{peers_cmd}` (see `bench/README.md`).");
    if let Some(s) = &p.scaling {
        intro.push_str(&format!(
            " Machine recorded in the scaling file: {}.",
            s.machine
        ));
    }
    if let Some(pe) = &p.peers {
        intro.push_str(&format!(" Peers run: {}.", pe.environment));
    }
    intro.push_str(" Times are in seconds, medians of the repeated runs; the order is that of the descriptor pencil (A, E), i.e. the number of state-space unknowns.");
    top.markdown(intro);
    for m in &p.missing {
        top.markdown(format!(
            "**{} has not been run:** `{}` writes `{}`.",
            m.what, m.command, m.file
        ));
    }
    if !p.findings.is_empty() {
        top.push(Block::Callout(bullets(&p.findings)));
    }
    out.push(top);
    if let Some(s) = &p.scaling {
        let mut sec = Section::new(3, "Scaling with the mesh");
        let desc = if s.description.is_empty() {
            String::new()
        } else {
            format!("{}. ", s.description.replace('`', ""))
        };
        sec.markdown(format!("{desc}One operating point per mesh, from model assembly to the eigenvalues. The Krylov–Schur eigen stage includes its factorizations and the left eigenvectors; the lower bound is one sparse LU of A − σE plus 2·nev solves with it, timed on their own. The agreement column is the largest relative distance between the Krylov–Schur and the dense free rotation values; the accuracy column is the largest attainable accuracy of the Krylov–Schur free rotation values (1/s)."));
        let rows = s
            .rows
            .iter()
            .map(|c| {
                vec![
                    c.elements.clone(),
                    c.order.clone(),
                    c.ks_total.clone(),
                    c.ks_eigen.clone(),
                    c.lower_bound.clone(),
                    c.eigen_over_lower_bound.clone(),
                    c.dense_total.clone(),
                    c.agreement.clone(),
                    c.accuracy.clone(),
                    c.dofs.clone(),
                    c.nnz_a.clone(),
                ]
            })
            .collect();
        sec.push(Block::Table(grid(
            "",
            &[
                "elements / blade",
                "order",
                "Krylov–Schur total (s)",
                "Krylov–Schur eigen (s)",
                "lower bound (s)",
                "eigen / lower bound",
                "dense total (s)",
                "Krylov–Schur vs dense (relative)",
                "free rotation attainable accuracy (1/s)",
                "DOFs",
                "nnz(A)",
            ],
            0,
            rows,
        )));
        sec.markdown(format!("Log–log least-squares exponents of time against the number of structural DOFs, as recorded in the file:\n\n{}", bullets(&s.fits)));
        sec.push(Block::Figure(Figure {
            file: s.figure.clone(),
            svg: figure(&s.figure),
            alt: "Time per operating point against pencil order".into(),
            caption: "Time per operating point against pencil order (log–log): Krylov–Schur total and eigen stage, the lower bound, the dense path where it was run, and a dashed reference line ∝ order^1.2 through the first Krylov–Schur point.".into(),
            kind: "benchmark",
        }));
        out.push(sec);
    }
    if let Some(pe) = &p.peers {
        out.extend(peer_sections(pe, figure));
    }
    if !p.targets.is_empty() {
        let mut sec = Section::new(3, "Performance targets");
        sec.markdown(bullets(&p.targets));
        out.push(sec);
    }
    out
}

/// The comparison with the peers and how to reproduce it.
/// Length: five tables with their explanations.
fn peer_sections(
    pe: &crate::report::benchmarks::context::PeersContext,
    figure: &dyn Fn(&str) -> String,
) -> Vec<Section> {
    let mut sec = Section::new(3, "Side by side with ARPACK, SLEPc and LAPACK");
    sec.markdown(format!("The same exported pencils, the same shift, nev, ncv and tolerance for every solver ({}). Each peer is run in several configurations, as a user who knows these libraries would set them up (listed under \"How to reproduce the peers\" below), and is compared in its best configuration per pencil: the smallest median time among all configurations that converged to the same eigenvalues as ours (every one of the nev values within {} of ours, relative). {}. Ours is `krylov_schur` on the same files. Ratios above 1 mean that ours is faster.", pe.settings, pe.agreement_limit, pe.machine_load));
    let rows = pe
        .rows
        .iter()
        .map(|c| {
            vec![
                c.elements.clone(),
                c.order.clone(),
                c.ours.clone(),
                c.arpack.clone(),
                c.slepc.clone(),
                c.arpack_over_ours.clone(),
                c.slepc_over_ours.clone(),
                code(&c.arpack_config),
                code(&c.slepc_config),
                c.ours_over_lower_bound.clone(),
                c.agreement_free_rotation.clone(),
                c.agreement_all.clone(),
                c.ours_rounds.clone(),
                c.load.clone(),
            ]
        })
        .collect();
    sec.push(Block::Table(grid(
        "",
        &[
            "elements / blade",
            "order",
            "ours (s)",
            "ARPACK, best (s)",
            "SLEPc, best (s)",
            "ARPACK / ours",
            "SLEPc / ours",
            "ARPACK configuration",
            "SLEPc configuration",
            "ours / lower bound",
            "agreement, free rotation pair (ARPACK / SLEPc)",
            "agreement, all nev (ARPACK / SLEPc)",
            "ours, every round (s)",
            "load",
        ],
        0,
        rows,
    )));
    sec.push(Block::Figure(Figure {
        file: pe.figure.clone(),
        svg: figure(&pe.figure),
        alt: "Eigen solve time against pencil order, ours and the peers".into(),
        caption: "Eigenvalue solve time against pencil order (log–log) for our Krylov–Schur, the best configuration of ARPACK and of SLEPc, their naive configurations (dashed), our dense path and LAPACK QZ, on the same pencils.".into(),
        kind: "benchmark",
    }));
    let lb = pe
        .lower_bound_rows
        .iter()
        .map(|c| {
            vec![
                c.order.clone(),
                c.ours.clone(),
                c.superlu.clone(),
                c.umfpack.clone(),
                c.mumps.clone(),
                c.umfpack_petsc.clone(),
                c.ours_over_best.clone(),
            ]
        })
        .collect();
    sec.push(Block::Table(grid(
        "**Lower bounds.** One factorization of A − σE (its formation and ordering included) plus 2·nev solves with it, for each library in its best configuration; the last column is our bound over the smallest peer bound.",
        &["order", "ours, faer (s)", "SuperLU (s)", "UMFPACK, ctypes (s)", "MUMPS through PETSc (s)", "UMFPACK through PETSc (s)", "ours / best peer bound"],
        0,
        lb,
    )));
    let naive = pe
        .naive_rows
        .iter()
        .map(|c| {
            vec![
                c.order.clone(),
                c.arpack.clone(),
                c.arpack_over_ours.clone(),
                c.arpack_fill.clone(),
                c.slepc.clone(),
                c.slepc_over_ours.clone(),
                c.slepc_fill.clone(),
                c.slepc_ordering.clone(),
            ]
        })
        .collect();
    let mut details = vec![Block::Table(grid(
        "The library defaults, not used for any comparison: SciPy's `splu` with COLAMD and `diag_pivot_thresh = 1.0` pivots off the tiny −σ diagonal of the velocity block and fills in; Debian's MUMPS 5.5 takes PORD from order ≈ 1e4 under the automatic choice. Fill is nnz(L + U), with its ratio to the peer's best configuration.",
        &["order", "naive ARPACK (s)", "/ ours", "its fill", "naive SLEPc (s)", "/ ours", "its fill", "ordering MUMPS used"],
        0,
        naive,
    ))];
    if !pe.dense_rows.is_empty() {
        let dense = pe
            .dense_rows
            .iter()
            .map(|c| {
                vec![
                    c.order.clone(),
                    c.ours.clone(),
                    c.lapack.clone(),
                    c.ours_over_lapack.clone(),
                    c.agreement.clone(),
                ]
            })
            .collect();
        details.push(Block::Table(grid(
            "**Dense solvers.** Our dense eigen stage against LAPACK QZ through `scipy.linalg.eig`, where both ran; agreement on the free rotation pair.",
            &["order", "ours dense (s)", "LAPACK QZ (s)", "ours / LAPACK", "agreement"],
            0,
            dense,
        )));
    }
    let configs = pe
        .config_rows
        .iter()
        .map(|c| {
            vec![
                c.order.clone(),
                c.peer.to_string(),
                code(&c.config),
                c.naive.to_string(),
                c.status.clone(),
                c.total.clone(),
                c.rounds.clone(),
                c.factorization.clone(),
                c.solves.clone(),
                c.solve_mean.clone(),
                c.iterations.clone(),
                c.fill.clone(),
                c.fill_over_nnz.clone(),
                c.ordering.clone(),
                c.agreement.clone(),
            ]
        })
        .collect();
    details.push(Block::Table(grid(
        "**Every configuration tried**, per pencil and peer, fastest first: median total, factorization, number of solves and mean time of one, ARPACK iterations / SLEPc restarts, fill nnz(L + U) and its ratio to nnz(A − σE), the ordering the package reports it used, and the agreement with ours (free rotation pair / all nev).",
        &["order", "peer", "configuration", "", "status", "total (s)", "every round (s)", "factorization (s)", "solves", "one solve (s)", "iterations", "fill", "fill / nnz", "ordering used", "agreement"],
        5,
        configs,
    )));
    sec.push(Block::Details {
        summary: "Naive configurations, dense solvers and every configuration tried".into(),
        blocks: details,
    });
    let mut how = Section::new(3, "How to reproduce the peers");
    if let Some(first) = pe.reproduce.first() {
        how.markdown(format!("`{first}` installs the peers from Debian (python3-scipy, python3-petsc4py-real, python3-slepc4py-real), exports the pencils and runs the comparison. Step by step:\n\n{}", pe.reproduce.iter().map(|c| format!("- `{c}`")).collect::<Vec<_>>().join("\n")));
    }
    let cfg: Vec<String> = pe
        .configurations
        .iter()
        .map(|c| {
            format!(
                "{} `{}`{}: {}",
                c.peer,
                c.name,
                if c.naive { " (naive)" } else { "" },
                c.configuration
            )
        })
        .collect();
    how.markdown(format!("Environment recorded: {}. The configurations (\"naive\" marks the library defaults):\n\n{}", pe.environment, bullets(&cfg)));
    vec![sec, how]
}
