//! The section "What the nonlinear model does": the time-domain checks of the linear
//! predictions (context from [`crate::report::time_domain`]), as a table of
//! predicted against measured eigenvalues, the time histories and the conclusion.

use super::super::document::{Block, Cell, Column, Figure, Row, Section, Table, Tone};
use super::super::time_domain::TimeDomainContext;
use std::collections::BTreeMap;

/// How the checks are made (the method behind every row of the table).
const METHOD: &str = "Every linear prediction above is a statement about small motions of the nonlinear model it linearizes, so the same model can check it. The model is integrated in time from its operating point (steady spin, quasi-static deformation, root released as the eigenanalysis releases it) by a Lie-group generalized-α scheme (index 3, the exact residual and tangent of the eigenanalysis), perturbed along the predicted mode with an amplitude ε small enough for the response to stay linear, and the eigenvalue is measured from the response: a matrix-pencil and Levenberg–Marquardt fit of the recorded signal (Table 1, blade modes; standard errors from the fit) or, for the free rotation, the pair `Ω̇ = kθ + dΩ` identified from the rotor angle θ and speed Ω relative to the steady spin, of the odd part (run(+ε) − run(−ε))/2. The paper formulation's free-rotation checks start from its mode's rotor angle and speed on the relative equilibrium at the neighbouring speed (its eigenvectors are not eigenvectors of the nonlinear model's tangent); the consistent formulation's start along its eigenvector.";

/// What the table's special rows mean and where the convergence is tested.
const NOTES: &str = "The unbalanced row's quantities are angular accelerations (rad/s²): without the balancing torque (the paper's procedure taken literally) the operating point is not an equilibrium, the released rotor's speed grows at Q/J and leaves the linear range within seconds, so that run is shorter than the balanced ones and needs the finer step of the released hub's first acceleration. The blade-mode rows are Richardson-extrapolated from the steps h, h/2, h/4 (h in the table is the finest); their convergence order, the linearity in ε of the Table 1 rows, and the convergence of the free-rotation rows in h and duration (the speed poles to 1e-4; the contradicted pairs' measured values, near 1e-5 1/s, are the identification's resolution and move with h, their verdict does not) are tested in `tests/integrate_linear_predictions.rs`. Every number is in `results.json` (`time_domain`).";

/// The section, with the SVG of each figure from `figures` (by file name).
pub(super) fn section(t: &TimeDomainContext, figures: &BTreeMap<String, String>) -> Section {
    let mut sec = Section::new(2, "What the nonlinear model does");
    sec.markdown(format!(
        "{METHOD} **{} of {} predictions agree.**",
        t.agree, t.total
    ));
    let heads = [
        ("what", false),
        ("case", false),
        ("formulation", false),
        ("quantity", false),
        ("predicted (1/s)", true),
        ("measured (1/s)", true),
        ("std. error", true),
        ("error", true),
        ("tolerance", true),
        ("verdict", false),
        ("h (s)", true),
        ("duration (s)", true),
    ];
    let rows = t
        .rows
        .iter()
        .map(|r| {
            let tone = if r.agrees { Tone::Good } else { Tone::Bad };
            Row::Cells(vec![
                Cell::new(r.table.clone()),
                Cell::new(r.case.clone()),
                Cell::new(r.formulation),
                Cell::new(r.quantity.clone()),
                Cell::new(r.predicted.clone()),
                Cell::new(r.measured.clone()),
                Cell::new(r.std_error.clone()),
                Cell::new(r.error.clone()),
                Cell::new(r.tolerance.clone()),
                Cell::new(r.verdict()).with_tone(tone),
                Cell::new(r.step.clone()),
                Cell::new(r.duration.clone()),
            ])
        })
        .collect();
    sec.push(Block::Table(Table {
        caption:
            "Each linear prediction against the eigenvalue measured in the nonlinear simulation."
                .into(),
        columns: heads
            .iter()
            .map(|&(h, num)| if num { Column::num(h) } else { Column::text(h) })
            .collect(),
        rows,
        notes: vec![],
    }));
    sec.markdown(NOTES);
    sec.push(Block::Callout(format!(
        "**Conclusion.** {}",
        t.conclusion.join(" ")
    )));
    for f in &t.figures {
        sec.push(Block::Figure(Figure {
            file: f.file.clone(),
            svg: figures.get(&f.file).cloned().unwrap_or_default(),
            alt: "time history".into(),
            caption: f.caption.clone(),
            kind: "time-history",
        }));
    }
    sec
}

/// The summary's sentence: how many predictions the simulation confirms, and which
/// formulation the contradicted ones belong to (from the verdicts).
pub(super) fn finding(t: &TimeDomainContext, link: &str) -> String {
    let bad: Vec<_> = t.rows.iter().filter(|r| !r.agrees).collect();
    let consistent: Vec<_> = t
        .rows
        .iter()
        .filter(|r| r.formulation == "consistent")
        .collect();
    let consistent_ok = consistent.iter().filter(|r| r.agrees).count();
    let mut line = format!(
        "**The nonlinear model, integrated in time from the same operating points, checks every prediction:** {} of {} agree",
        t.agree, t.total
    );
    if !bad.is_empty() && bad.iter().all(|r| r.formulation == "paper") {
        let mut what: Vec<String> = vec![];
        for r in &bad {
            let name = match r.table.strip_prefix("fig") {
                Some(n) => format!("Fig. {n}"),
                None => format!("Table {}", r.table),
            };
            if !what.contains(&name) {
                what.push(name);
            }
        }
        line.push_str(&format!(
            "; all {} it contradicts are predictions of the paper formulation ({}): the simulated rotor does not show them",
            bad.len(),
            what.join(", ")
        ));
    } else if !bad.is_empty() {
        line.push_str(&format!("; it contradicts {}", bad.len()));
    }
    line.push_str(&format!(
        ", and {consistent_ok} of the consistent formulation's {} agree. ([simulation]({link}))",
        consistent.len()
    ));
    line
}
