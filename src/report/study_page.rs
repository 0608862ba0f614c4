//! The report page of one study on the document model ([`super::document`]): the same
//! sections, headings and order in `report.md` and `index.html`, a table of contents
//! in both, every figure inlined as SVG in `index.html` (the page is self-contained)
//! and linked as a file from `report.md`. Numbers are formatted here; nothing is
//! computed.
//!
//! Sections: Summary; Free rotation mode (the key columns of every row, the solver
//! diagnostics folded, the figure); Failed rows; Along the sweep; Campbell diagram
//! (per case: both frames and the compact table); Modes (per row with a mode table:
//! its modes and, folded, its mode-shape figures).

use super::campbell::Table as CampbellTable;
use super::document::inline::escape_markdown;
use super::document::{Block, Cell, Column, Document, Figure, Row, Section, Table, Tone};
use super::format;
use super::study_modes::{ModalOutputs, RowModes};
use crate::results::{CaseResult, FailedRow, ModeResult, Status};
use crate::run::study::{RowRef, StudyRun};
use faer::c64;

/// User text (a subcase, a mode name, an error) as Markdown that shows as written;
/// `|` is left to the table renderer.
fn esc(s: &str) -> String {
    escape_markdown(s).replace("\\|", "|")
}

/// Values below this magnitude [1/s] show as 0 in the eigenvalue lists.
const ZERO: f64 = 1e-12;

fn c(v: &[f64; 2]) -> c64 {
    c64::new(v[0], v[1])
}

/// A mode's damping ratio as shown: the value in %, or 0 with the bound below which
/// it is not resolved; "—" for λ = 0.
fn damping_text(m: &ModeResult) -> String {
    match (m.damping_ratio, m.damping_bound) {
        (None, _) => "—".into(),
        (Some(z), _) if m.damping_resolved => format::real(100.0 * z, 3),
        (Some(_), Some(b)) => format!("0 (|ζ| < {} %)", format::real(100.0 * b, 1)),
        (Some(_), None) => "0".into(),
    }
}

/// The limit of the mode tables (`count`, `max_frequency_hz`), in words.
pub(super) fn limit_text(count: Option<usize>, max_frequency_hz: Option<f64>) -> String {
    match (count, max_frequency_hz) {
        (Some(c), Some(f)) => format!("the first {c} modes up to {f} Hz"),
        (Some(c), None) => format!("the first {c} modes"),
        (None, Some(f)) => format!("every mode up to {f} Hz"),
        (None, None) => "the first modes".into(),
    }
}

/// The angular speed of a row as shown [rad/s]: the spin vector of a rigid body, the
/// rotor speed otherwise.
fn omega_text(r: &CaseResult) -> String {
    if r.model == "rigid-body" {
        format!(
            "({}, {}, {})",
            format::real(r.omega[0], 5),
            format::real(r.omega[1], 5),
            format::real(r.omega[2], 5)
        )
    } else {
        format::real(r.omega[0], 6)
    }
}

/// The swept value of a row, "parameter = value" ("" without a sweep).
fn sweep_text(r: &CaseResult) -> String {
    r.sweep
        .as_ref()
        .map(|s| format!("{} = {}", s.parameter, s.value))
        .unwrap_or_default()
}

/// The status cell, the tone and the largest deviation of a compared row.
fn status_cells(r: &CaseResult) -> (Cell, Cell) {
    match &r.comparison {
        Some(cm) => {
            let tone = match cm.row_status {
                Status::Exact | Status::Noise => Tone::Good,
                Status::Within => Tone::Near,
                Status::Deviation => Tone::Bad,
            };
            (
                Cell::new(format::real(
                    cm.deviation.iter().copied().fold(0.0, f64::max),
                    2,
                )),
                Cell::new(cm.row_status.mark()).with_tone(tone),
            )
        }
        None => (Cell::new(""), Cell::new("")),
    }
}

/// The key cells of a computed row of the free-rotation table.
fn done_cells(k: usize, r: &CaseResult, swept: bool) -> Vec<Cell> {
    let ours: Vec<c64> = r
        .comparison
        .as_ref()
        .map(|cm| cm.matched.iter().map(|v| c(&v.0)).collect())
        .unwrap_or_else(|| r.eigenvalues.iter().map(|v| c(&v.0)).collect());
    let refs: Vec<c64> = r
        .paper
        .iter()
        .chain(r.reference.iter())
        .map(|v| c(&v.0))
        .collect();
    let (deviation, status) = status_cells(r);
    let mut cells = vec![Cell::new(k.to_string()), Cell::new(esc(&r.subcase))];
    if swept {
        cells.push(Cell::new(sweep_text(r)));
    }
    cells.extend([
        Cell::new(r.include.join(", ")),
        Cell::new(omega_text(r)),
        Cell::new(esc(&r.loads)),
        Cell::new(format::values(&ours, 5, ZERO)),
        Cell::new(if refs.is_empty() {
            String::new()
        } else {
            format::values(&refs, 5, 0.0)
        }),
        deviation,
        status,
    ]);
    cells
}

/// The key cells of a failed row: its labels and "failed" (the error is listed in
/// the section "Failed rows").
fn failed_cells(k: usize, f: &FailedRow, swept: bool) -> Vec<Cell> {
    let mut cells = vec![Cell::new(k.to_string()), Cell::new(esc(&f.subcase))];
    if swept {
        cells.push(Cell::new(
            f.sweep
                .as_ref()
                .map(|s| format!("{} = {}", s.parameter, crate::math::short(s.value)))
                .unwrap_or_default(),
        ));
    }
    cells.extend([
        Cell::new(""),
        Cell::new(""),
        Cell::new(""),
        Cell::new("failed (see [Failed rows](#failed-rows))"),
        Cell::new(""),
        Cell::new(""),
        Cell::new("✗ failed").with_tone(Tone::Bad),
    ]);
    cells
}

/// The solver diagnostics of a computed row.
fn diagnostic_cells(k: usize, r: &CaseResult) -> Vec<Cell> {
    vec![
        Cell::new(k.to_string()),
        Cell::new(format!(
            "{} it., rel. residual {}",
            r.newton_iterations,
            format::real(r.newton_relative_residual, 2)
        )),
        Cell::new(format::real(r.max_residual, 2)),
        Cell::new(format::real(r.attainable_accuracy, 2)),
        Cell::new(format!(
            "{} / {}",
            r.finite_eigenvalues, r.infinite_eigenvalues
        )),
    ]
}

/// `--check-speed-mode`: the computed speed pole of row `k` against its closed form.
fn speed_mode_line(k: usize, r: &CaseResult) -> Option<String> {
    let s = r.speed_mode.as_ref()?;
    let m = &s.closed_form;
    Some(format!(
        "Speed pole of row {k} ({}): computed {} 1/s; closed form {} 1/s (relative deviation {}): Q_Ω = {} N·m·s/rad (law slope {}), H_Ω = J + Ω dJ/dΩ = {} kg·m², Q_Ω̇ = {} kg·m², first order Q_Ω/(H_Ω − Q_Ω̇) = {} 1/s.",
        esc(&r.subcase),
        format::real(s.pole, 8),
        format::real(m.pole, 8),
        s.relative_deviation
            .map(|d| format::real(d, 2))
            .unwrap_or_else(|| "— (the closed form is 0)".into()),
        format::real(m.slope + m.load_torque_slope, 6),
        format::real(m.slope, 6),
        format::real(m.momentum_slope, 8),
        format::real(m.lag_torque_slope, 4),
        format::real(m.first_order_pole, 8),
    ))
}

/// A Markdown list of `items` ("" when empty).
fn list(items: &[String]) -> String {
    items
        .iter()
        .map(|l| format!("- {l}"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The summary: rows, comparisons, failures, what the sweep found, and links to the
/// sections that follow.
fn summary(run: &StudyRun, modal: &ModalOutputs, curves: &[String]) -> Section {
    let compared = run
        .runs
        .iter()
        .filter(|(_, r)| r.result.comparison.is_some())
        .count();
    let deviations = run.deviations();
    let rows = run.runs.len() + run.failed.len();
    let sweep = run
        .spec
        .sweep
        .as_ref()
        .map(|s| {
            format!(
                " (sweep: {} from {} to {}, {} values)",
                s.parameter.label(),
                s.from,
                s.to,
                s.count
            )
        })
        .unwrap_or_default();
    let compared = if compared == 0 {
        "the study file gives no reference values".to_string()
    } else {
        format!("{compared} compared with reference values, **{deviations}** outside tolerance")
    };
    let mut items = vec![format!(
        "{rows} rows{sweep}; {compared} ([Free rotation mode](#free-rotation-mode)).{}",
        if run.failed.is_empty() {
            String::new()
        } else {
            format!(
                " **{} failed** (see [Failed rows](#failed-rows)).",
                run.failed.len()
            )
        }
    )];
    // what the sweep's crossing searches and line fits found
    items.extend(curves.iter().cloned());
    if !modal.campbell.is_empty() {
        items.push(format!(
            "Campbell diagram of {} case{}, in the rotating and the ground frame ([Campbell diagram](#campbell-diagram)).",
            modal.campbell.len(),
            if modal.campbell.len() == 1 { "" } else { "s" }
        ));
    }
    if modal.rows.iter().any(Option::is_some) {
        items.push(format!(
            "Mode tables with {} of {} row{} ([Modes](#modes)).",
            limit_text(run.mode_limit.count, run.mode_limit.max_frequency_hz),
            modal.rows.iter().flatten().count(),
            if modal.rows.iter().flatten().count() == 1 {
                ""
            } else {
                "s"
            }
        ));
    }
    let mut s = Section::new(2, "Summary");
    s.push(Block::Callout(list(&items)));
    s
}

/// The free-rotation section: the key columns of every row in its place (failed
/// rows too), the diagnostics folded, the speed-pole checks and the figure.
fn free_rotation(run: &StudyRun, figure: &Figure) -> Section {
    let swept = run.spec.sweep.is_some();
    let mut columns = vec![Column::num("#"), Column::text("subcase")];
    if swept {
        columns.push(Column::num("sweep"));
    }
    columns.extend([
        Column::text("terms"),
        Column::num("ω (rad/s)"),
        Column::text("loads"),
        Column::num("free-rotation λ (1/s)"),
        Column::num("reference (1/s)"),
        Column::num("max deviation"),
        Column::text("status"),
    ]);
    let mut rows = vec![];
    let mut diagnostics = vec![];
    let mut speed = vec![];
    for (k, r) in run.rows() {
        match r {
            RowRef::Done { run: r, .. } => {
                rows.push(Row::Cells(done_cells(k, &r.result, swept)));
                diagnostics.push(Row::Cells(diagnostic_cells(k, &r.result)));
                speed.extend(speed_mode_line(k, &r.result));
            }
            RowRef::Failed(f) => rows.push(Row::Cells(failed_cells(k, f, swept))),
        }
    }
    let mut s = Section::new(2, "Free rotation mode");
    s.markdown("The free-rotation eigenvalues of every row (λ in 1/s; values below 1e-12 show as 0), the reference values of the study file where it gives them, the largest deviation from them and the status: ✓ equal to the reference digits, ≈ within the relative tolerance, ✗ outside it.");
    s.push(Block::Table(Table {
        caption: String::new(),
        columns,
        rows,
        notes: vec![],
    }));
    s.push(Block::Details {
        summary: "Solver diagnostics of every row: Newton iterations, eigen-residual, attainable accuracy, finite / infinite eigenvalues".into(),
        blocks: vec![Block::Table(Table {
            caption: String::new(),
            columns: vec![
                Column::num("#"),
                Column::text("Newton"),
                Column::num("residual"),
                Column::num("accuracy"),
                Column::num("finite / infinite"),
            ],
            rows: diagnostics,
            notes: vec![],
        })],
    });
    s.markdown(list(&speed));
    s.push(Block::Figure(figure.clone()));
    s
}

/// The compact table of a Campbell diagram.
fn campbell_table(t: &CampbellTable) -> Table {
    let mut columns = vec![Column::num("mode"), Column::text("name")];
    columns.extend(t.speeds.iter().map(|v| Column::num(format!("{v} rpm"))));
    columns.push(Column::num("min. confidence"));
    let rows = t
        .rows
        .iter()
        .map(|r| {
            let mut cells = vec![Cell::new(r.mode.to_string()), Cell::new(esc(&r.name))];
            cells.extend(r.values.iter().map(Cell::new));
            cells.push(Cell::new(r.confidence.clone()));
            Row::Cells(cells)
        })
        .collect();
    Table {
        caption: String::new(),
        columns,
        rows,
        notes: vec![format!(
            "Rotating-frame frequencies in Hz{}.",
            if t.refinements > 0 {
                format!(
                    "; {} midpoint(s) analysed to resolve uncertain tracking steps",
                    t.refinements
                )
            } else {
                String::new()
            }
        )],
    }
}

/// The Campbell section and one subsection per case.
fn campbell(modal: &ModalOutputs) -> Vec<Section> {
    if modal.campbell.is_empty() {
        return vec![];
    }
    let mut head = Section::new(2, "Campbell diagram");
    head.markdown("The modes of every point, tracked from speed to speed by MAC and an optimal one-to-one assignment (uncertain steps refined at midpoints), in the rotating frame (the frame of the analysis) and seen from the ground (backward / forward whirl of order k at f ∓ kΩ); numbered lines, the 1P, NP, 2NP … excitation lines dashed. Full data: `campbell*.csv`, `campbell*.cmb` and `campbell*.amp` (HAWCStab2 layouts: frequencies and damping; modal amplitudes) and `results.json`.");
    let mut out = vec![head];
    for c in &modal.campbell {
        let mut s = Section::new(3, format!("Case {}: {}", c.table.case, c.table.subcase));
        for ((file, svg), frame) in [(&c.rotating, "rotating"), (&c.ground, "ground")] {
            s.push(Block::Figure(Figure {
                file: file.clone(),
                svg: svg.clone(),
                alt: format!("Campbell diagram, {frame} frame"),
                caption: format!(
                    "{} frame: frequency (top) and damping ratio (bottom) of every tracked mode against the rotor speed.",
                    if frame == "rotating" { "Rotating" } else { "Ground" }
                ),
                kind: "campbell",
            }));
        }
        s.push(Block::Table(campbell_table(&c.table)));
        out.push(s);
    }
    out
}

/// The table of one row's modes.
fn mode_table(modes: &[ModeResult]) -> Table {
    let rows = modes
        .iter()
        .map(|m| {
            Row::Cells(vec![
                Cell::new(m.index.to_string()),
                Cell::new(esc(&m.name)),
                Cell::new(if m.real {
                    format!("real (λ = {})", format::real(m.lambda.0[0], 6))
                } else {
                    format::real(m.frequency_hz, 5)
                }),
                Cell::new(
                    m.per_rev
                        .filter(|_| !m.real)
                        .map(|x| format::real(x, 4))
                        .unwrap_or_default(),
                ),
                Cell::new(
                    if m.real || (m.ground_frequency_hz - m.frequency_hz).abs() <= ZERO {
                        String::new()
                    } else {
                        format::real(m.ground_frequency_hz, 5)
                    },
                ),
                Cell::new(damping_text(m)),
                Cell::new(format::real(m.residual, 2)),
            ])
        })
        .collect();
    Table {
        caption: String::new(),
        columns: vec![
            Column::num("#"),
            Column::text("name"),
            Column::num("f (Hz)"),
            Column::num("f/Ω"),
            Column::num("ground f (Hz)"),
            Column::num("ζ (%)"),
            Column::num("residual"),
        ],
        rows,
        notes: vec![],
    }
}

/// The subsection of one row's modes: the count, the table and the shapes (folded).
fn mode_section(k: usize, r: &CaseResult, m: &RowModes) -> Section {
    let sweep = sweep_text(r);
    let title = if sweep.is_empty() {
        format!("{k}. {}", r.subcase)
    } else {
        format!("{k}. {} ({sweep})", r.subcase)
    };
    let total = r.mode_count.unwrap_or(m.modes.len());
    let mut s = Section::new(3, title);
    s.markdown(format!("{} of {total} modes.", m.modes.len()));
    s.push(Block::Table(mode_table(&m.modes)));
    if !m.figures.is_empty() {
        let figures = m
            .figures
            .iter()
            .map(|(index, file, svg)| {
                let mode = m.modes.iter().find(|x| x.index == *index);
                let name = mode.map(|x| x.name.clone()).unwrap_or_default();
                let f = mode
                    .map(|x| format!(", {} Hz", format::real(x.frequency_hz, 5)))
                    .unwrap_or_default();
                Block::Figure(Figure {
                    file: file.clone(),
                    svg: svg.clone(),
                    alt: format!("mode shape: {name}"),
                    caption: format!("Mode {index}: {}{f}.", esc(&name)),
                    kind: "shape",
                })
            })
            .collect();
        s.push(Block::Details {
            summary: format!(
                "Mode shapes of row {k} ({} figure{}): flap, edge and torsion along the span, one line per blade, its phase against blade 1 in the legend",
                m.figures.len(),
                if m.figures.len() == 1 { "" } else { "s" }
            ),
            blocks: figures,
        });
    }
    s
}

/// The modes section and one subsection per row with a mode table.
fn modes(run: &StudyRun, modal: &ModalOutputs) -> Vec<Section> {
    let mut head = Section::new(2, "Modes");
    head.markdown(format!(
        "One row per mode ({}; every mode in `modes.csv`{}): name (harmonic × motion × order, see `studies/README.md`), damped frequency f = Im λ/2π, f per revolution, the ground-frame frequency of whirling modes, the damping ratio ζ = −Re λ/|λ| (0 where |Re λ| is below the accuracy bound) and the eigen-residual.",
        limit_text(run.mode_limit.count, run.mode_limit.max_frequency_hz),
        if run.spec.sweep.is_some() {
            "; tables at the last sweep value of each case"
        } else {
            ""
        }
    ));
    let mut out = vec![head];
    for (k, r) in run.rows() {
        let RowRef::Done { run: r, .. } = r else {
            continue;
        };
        let pos = run.row_numbers.iter().position(|&n| n == k);
        if let Some(m) = pos.and_then(|p| modal.rows.get(p)).and_then(|m| m.as_ref()) {
            out.push(mode_section(k, &r.result, m));
        }
    }
    out
}

/// The study's page. `figure` is the free-rotation figure (its file and SVG).
pub fn document(run: &StudyRun, figure: Figure, modal: &ModalOutputs) -> Document {
    let mut lead = String::new();
    if !run.spec.description.trim().is_empty() {
        lead.push_str(&esc(&run.spec.description));
        lead.push_str("\n\n");
    }
    lead.push_str(&format!(
        "Study file `{}`, computed by rotorfrm {}. Regenerate with `cargo run --release --bin study -- {}`. Every spectrum is that of the rotor in its rotating hub frame (MBC coordinates); λ in 1/s.",
        run.file,
        env!("CARGO_PKG_VERSION"),
        run.file
    ));
    let curves = super::study::curve_lines(run);
    let mut sections = vec![summary(run, modal, &curves), free_rotation(run, &figure)];
    if !run.failed.is_empty() {
        let mut s = Section::new(2, "Failed rows");
        s.markdown(
            "These rows (or sweep curves) failed; the other rows were computed and are shown.",
        );
        let items: Vec<String> = run.failed.iter().map(|f| esc(&f.error)).collect();
        s.markdown(list(&items));
        sections.push(s);
    }
    if !curves.is_empty() {
        let mut s = Section::new(2, "Along the sweep");
        s.markdown(list(&curves));
        sections.push(s);
    }
    sections.extend(campbell(modal));
    if modal.rows.iter().any(Option::is_some) {
        sections.extend(modes(run, modal));
    }
    Document {
        title: run.spec.title.clone(),
        lead,
        sections,
        footer: format!(
            "rotorfrm {}; every number on this page is computed from `{}`.",
            env!("CARGO_PKG_VERSION"),
            run.file
        ),
    }
}
