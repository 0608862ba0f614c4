//! One paper table as the paper prints it: rows grouped by the free axes, one column
//! per printed eigenvalue position, the paper's value above ours with the paper's
//! decimals, values below the table's zero threshold as "≈ 0" (the value in a
//! tooltip); the solver diagnostics in a folded table.

use super::perf::grid;
use crate::report::context::{StudyOutcome, TableContext};
use crate::report::document::{Block, Cell, Column, Figure, Row, Section, Table, Tone};
use crate::report::format;
use crate::results::{CaseResult, Status};
use faer::c64;

/// The printed positions of a paper cell: each comma-separated token, whether it is a
/// ± pair, and its number of decimals.
fn positions(printed: &str) -> Vec<(String, bool, usize)> {
    printed
        .split(',')
        .map(|t| t.trim().to_string())
        .filter(|t| !t.is_empty())
        .map(|t| {
            let decimals = t
                .split('.')
                .nth(1)
                .map_or(0, |d| d.chars().take_while(char::is_ascii_digit).count());
            let pm = t.starts_with('±');
            // a symbolic π: compare to 4 decimals
            let decimals = if t.contains('π') { 4 } else { decimals };
            (t, pm, decimals)
        })
        .collect()
}

/// Our value at one position with the paper's decimals (≥ 2 significant digits),
/// "≈ 0" below `zero`; the tooltip is the value to 6 digits.
fn ours_cell(z: c64, pm: bool, decimals: usize, zero: f64, status: Option<Status>) -> Cell {
    let tone = match status {
        Some(Status::Exact | Status::Noise) => Tone::Good,
        Some(Status::Within) => Tone::Near,
        Some(Status::Deviation) => Tone::Bad,
        None => Tone::Plain,
    };
    let full = format::complex(z, 6, 0.0);
    if z.norm() < zero {
        return Cell::new("≈ 0").with_tooltip(full).with_tone(tone);
    }
    // the paper's decimals, as significant digits of this magnitude
    let mag = z.re.abs().max(z.im.abs());
    let sig = (decimals as f64 + mag.log10().floor() + 1.0).max(2.0) as usize;
    let w = if pm && (z.im < 0.0 || (z.im == 0.0 && z.re < 0.0)) {
        -z
    } else {
        z
    };
    let text = format::complex(w, sig, zero);
    let text = if pm { format!("±{text}") } else { text };
    Cell::new(text).with_tooltip(full).with_tone(tone)
}

/// The terms of a row as the paper names them.
fn terms(r: &CaseResult) -> String {
    if r.include.is_empty() {
        "—".into()
    } else {
        r.include
            .iter()
            .map(|t| format!("{}_{}", &t[..1], &t[1..].to_lowercase()))
            .collect::<Vec<_>>()
            .join(" + ")
    }
}

fn worst(a: Option<Status>, b: Status) -> Option<Status> {
    let rank = |s: Status| match s {
        Status::Exact => 0,
        Status::Noise => 1,
        Status::Within => 2,
        Status::Deviation => 3,
    };
    Some(match a {
        Some(x) if rank(x) >= rank(b) => x,
        _ => b,
    })
}

/// The paper-shaped table of one study.
/// Length: the table's columns, its group rows and the two lines of every case.
fn paper_table(o: &StudyOutcome, t: &TableContext) -> Table {
    let zero = o.spec.tolerance.zero;
    let printed: Vec<Vec<(String, bool, usize)>> = o
        .spec
        .cases
        .iter()
        .map(|c| positions(c.paper.as_deref().unwrap_or("")))
        .collect();
    let width = printed.iter().map(Vec::len).max().unwrap_or(0).max(1);
    let mut columns = vec![
        Column::text("row"),
        Column::text("terms"),
        Column::num("ω (rad/s)"),
        Column::text(""),
    ];
    for k in 0..width {
        columns.push(Column::num(format!("λ{} (1/s)", sub(k + 1))));
    }
    columns.push(Column::num("max deviation"));
    columns.push(Column::text("status"));
    let mut rows = vec![];
    let mut group = String::new();
    for (i, r) in o.results.iter().enumerate() {
        if r.subcase != group {
            group = r.subcase.clone();
            rows.push(Row::Group(group.clone()));
        }
        let ctx = &t.rows[i];
        let pos = printed.get(i).cloned().unwrap_or_default();
        let mut paper = vec![
            Cell::new(format!("{}", i + 1)),
            Cell::new(terms(r)),
            Cell::new(ctx.omega.clone()),
            Cell::new("paper").with_tone(Tone::Muted),
        ];
        let mut ours = vec![
            Cell::new(""),
            Cell::new(""),
            Cell::new(""),
            Cell::new("computed"),
        ];
        let matched: Vec<c64> = r
            .comparison
            .as_ref()
            .map(|c| c.matched.iter().map(|v| c64::new(v.0[0], v.0[1])).collect())
            .unwrap_or_default();
        let status: Vec<Status> = r
            .comparison
            .as_ref()
            .map(|c| c.status.clone())
            .unwrap_or_default();
        let mut k = 0;
        for (text, pm, decimals) in &pos {
            paper.push(Cell::new(text.clone()).with_tone(Tone::Muted));
            let n = if *pm { 2 } else { 1 };
            let st = status
                .iter()
                .skip(k)
                .take(n)
                .fold(None, |a, s| worst(a, *s));
            let cell = matched
                .get(k + n - 1)
                .map(|z| ours_cell(*z, *pm, *decimals, zero, st))
                .unwrap_or_default();
            ours.push(cell);
            k += n;
        }
        for _ in pos.len()..width {
            paper.push(Cell::new(""));
            ours.push(Cell::new(""));
        }
        paper.push(Cell::new(""));
        paper.push(Cell::new(""));
        let tone = match ctx.status_class {
            "ok" => Tone::Good,
            "near" => Tone::Near,
            "bad" => Tone::Bad,
            _ => Tone::Plain,
        };
        ours.push(Cell::new(ctx.deviation.clone()));
        ours.push(Cell::new(ctx.status).with_tone(tone));
        rows.push(Row::Cells(paper));
        rows.push(Row::Cells(ours));
    }
    Table {
        caption: String::new(),
        columns,
        rows,
        notes: vec![format!(
            "Values below the table's zero threshold ({} 1/s) show as ≈ 0; hover a computed value for its full digits (all values are in `results.json`).",
            format::real(zero, 2)
        )],
    }
}

/// Subscript digits.
fn sub(n: usize) -> String {
    n.to_string()
        .chars()
        .map(|c| char::from_u32(0x2080 + c.to_digit(10).unwrap_or(0)).unwrap_or(c))
        .collect()
}

/// The status legend (beside the first table).
pub(super) const LEGEND: &str = "**Status:** ✓ equal to the paper's printed digits; ✓ (noise) both below the table's zero threshold; ≈ within the relative tolerance but not to all printed digits; ✗ outside it. Each row shows the paper's printed values (grey) above ours, one column per printed position.";

/// The section of one paper table.
pub(super) fn section(o: &StudyOutcome, t: &TableContext, svg: String, first: bool) -> Section {
    let mut s = Section::new(2, t.title.clone());
    s.markdown(format!("{} (study file `{}`)", t.description, t.file));
    if first {
        s.push(Block::Callout(LEGEND.into()));
    }
    s.push(Block::Table(paper_table(o, t)));
    if !t.notes.is_empty() {
        s.markdown(
            t.notes
                .iter()
                .map(|n| format!("- {n}"))
                .collect::<Vec<_>>()
                .join("\n"),
        );
    }
    s.push(Block::Figure(Figure {
        file: t.figure.clone(),
        svg,
        alt: format!("Table {} eigenvalues in the complex plane", t.number),
        caption: format!("Table {} in the complex plane: per row (one colour each) the paper's values as filled dots and ours as open rings around them; axes at least ± the zero threshold.", t.number),
        kind: "table",
    }));
    let diag = t
        .rows
        .iter()
        .enumerate()
        .map(|(i, r)| {
            vec![
                format!("{}", i + 1),
                r.subcase.clone(),
                r.ours.clone(),
                r.closed_form.clone(),
                r.residual.clone(),
                r.accuracy.clone(),
                r.counts.clone(),
                o.results[i]
                    .qz_deviation
                    .map(|q| format::real(q, 2))
                    .unwrap_or_else(|| "—".into()),
            ]
        })
        .collect();
    let mut heads = vec![
        "row",
        "subcase",
        "computed λ, all (1/s)",
        "closed form",
        "residual",
        "attainable accuracy",
        "finite / infinite",
        "QZ deviation",
    ];
    let mut rows: Vec<Vec<String>> = diag;
    if !t.has_closed_form {
        heads.remove(3);
        for r in &mut rows {
            r.remove(3);
        }
    }
    s.push(Block::Details {
        summary: format!(
            "Diagnostics of Table {}: every computed value, residuals, accuracy, counts, QZ",
            t.number
        ),
        blocks: vec![Block::Table(grid("", &heads, 2, rows))],
    });
    s
}
