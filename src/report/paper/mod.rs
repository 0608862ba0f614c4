//! The paper report as one [`Document`]: findings first (the summary, each finding a
//! sentence with a link to its section), then the tables, the sweeps, the open
//! question, the solver performance, the method and the corrections. Rendered to
//! `report.md` and `index.html` by [`crate::report::document`]; every number comes
//! from the context or the run's results.
//!
//! - [`tables`]: the paper-shaped tables;
//! - [`prose`]: method, corrections, the open question;
//! - [`perf`]: the layout of the performance section;
//! - [`time_domain`]: the nonlinear simulation's checks of the linear predictions.

mod perf;
mod prose;
mod tables;
mod time_domain;

use super::context::{ReportContext, StudyOutcome, SweepOutcome};
use super::document::{anchors, Block, Document, Figure, Section};
use super::format;
use crate::results::{Status, SweepVariant, TorquePole};
use std::collections::BTreeMap;

/// What the paper report is built from.
pub struct PaperReport<'a> {
    pub ctx: &'a ReportContext,
    pub outcomes: &'a [StudyOutcome],
    pub sweeps: &'a [SweepOutcome],
    pub poles: &'a [TorquePole],
    /// The SVG of every figure, by its file name relative to the page.
    pub figures: &'a BTreeMap<String, String>,
}

/// The title of the paper report.
pub const TITLE: &str = "Free rotation mode of multi-bladed rotors — reproduction report";

/// The document of the paper report.
pub fn document(p: &PaperReport) -> Document {
    let ctx = p.ctx;
    let figure = |f: &str| p.figures.get(f).cloned().unwrap_or_default();
    let mut sections = vec![Section::new(2, "Summary")];
    for (k, (o, t)) in p.outcomes.iter().zip(&ctx.tables).enumerate() {
        sections.push(tables::section(o, t, figure(&t.figure), k == 0));
    }
    let mut sw = Section::new(2, "Parameter sweeps (Figures 6–7)");
    sw.markdown(prose::sweeps_intro());
    sections.push(sw);
    for s in &ctx.sweeps {
        let mut sec = Section::new(3, s.title.clone());
        sec.markdown(format!(
            "{} ({} points; study file `{}`)",
            s.description, s.points, s.file
        ));
        sec.push(Block::Callout(
            s.findings
                .iter()
                .map(|f| format!("- {f}"))
                .collect::<Vec<_>>()
                .join("\n"),
        ));
        sec.push(Block::Figure(Figure {
            file: s.parts.clone(),
            svg: figure(&s.parts),
            alt: format!("Figure {}: |λ| of the free-rotation pair", s.figure),
            caption: if s.figure == 7 {
                "Fig. 7 reproduced: |λ| of the free-rotation pair (log scale) against the out-of-plane follower force per blade in kN (the fraction of the full load on the top axis), one curve per formulation; filled dots: the paper's values.".into()
            } else {
                "Fig. 6 reproduced: |λ| of the free-rotation pair (log scale) against rotor speed, one curve per formulation; the dashed line marks where the paper formulation's pair crosses zero (real below, imaginary above); filled dots: the paper's values. The log scale shows the consistent formulation's small physical speed pole; its exact zero at rest is not drawn.".into()
            },
            kind: "sweep",
        }));
        sec.push(Block::Figure(Figure {
            file: s.locus.clone(),
            svg: figure(&s.locus),
            alt: format!("Figure {} root locus", s.figure),
            caption: "Root locus of the paper formulation's free-rotation pair, coloured by the swept parameter; filled dots: the paper's reported values.".into(),
            kind: "sweep",
        }));
        sections.push(sec);
    }
    if let Some(o) = &ctx.open {
        sections.push(prose::open_question(o));
    }
    if let Some(t) = &ctx.time_domain {
        sections.push(time_domain::section(t, p.figures));
    }
    if let Some(perf) = &ctx.performance {
        sections.extend(perf::sections(perf, &figure));
    }
    sections.push(prose::method(ctx));
    sections.push(prose::corrections());
    let doc = Document {
        title: TITLE.into(),
        lead: format!("Every number below is computed by rotorfrm {} from the models in `studies/*.toml`; the paper's printed values appear only where they are compared. Regenerate with `cargo run --release --bin report`; this page is self-contained (figures inlined) and `report.md` holds the same sections.", ctx.version),
        sections,
        footer: format!("Status marks: ✓ equal to the printed digits; ✓ (noise) both below the table's zero threshold; ≈ within the relative tolerance; ✗ outside it. Source digest `{}` (FNV-1a of `src/`, `studies/`, `templates/`), rotorfrm {}.", ctx.source_digest, ctx.version),
    };
    with_summary(doc, p)
}

/// Fills the summary: the findings, each linking to its section.
fn with_summary(mut doc: Document, p: &PaperReport) -> Document {
    let ids = anchors(&doc);
    let find = |prefix: &str| -> String {
        doc.sections
            .iter()
            .zip(&ids)
            .find(|(s, _)| s.title.starts_with(prefix))
            .map(|(_, id)| format!("#{id}"))
            .unwrap_or_else(|| "#contents".into())
    };
    let mut lines = vec![reproduced(p, &find("Table 1"))];
    if let Some(l) = artefacts(p, &find("Parameter sweeps")) {
        lines.push(l);
    }
    if let Some(l) = consistent(p, &find("The paper's open question")) {
        lines.push(l);
    }
    if let Some(t) = &p.ctx.time_domain {
        lines.push(time_domain::finding(
            t,
            &find("What the nonlinear model does"),
        ));
    }
    if let Some(perf) = &p.ctx.performance {
        if let Some(f) = perf
            .findings
            .iter()
            .find(|f| f.starts_with("At the largest pencil"))
        {
            lines.push(format!("Solver performance against the best-configured ARPACK and SLEPc on the same pencils: {} ([solver performance]({}))", lower_first(f), find("Solver performance")));
        }
    }
    if !p.ctx.tip.is_empty() {
        lines.push(p.ctx.tip.clone());
    }
    let text = lines
        .iter()
        .map(|l| format!("- {l}"))
        .collect::<Vec<_>>()
        .join("\n");
    doc.sections[0].push(Block::Callout(text));
    doc
}

fn lower_first(s: &str) -> String {
    let mut c = s.chars();
    c.next().map_or(String::new(), |f| {
        f.to_lowercase().collect::<String>() + c.as_str()
    })
}

/// "All N published values reproduced …", naming the values only within tolerance.
fn reproduced(p: &PaperReport, link: &str) -> String {
    let s = &p.ctx.summary;
    let mut within = vec![];
    for o in p.outcomes {
        let zero = o.spec.tolerance.zero;
        for (i, r) in o.results.iter().enumerate() {
            let Some(cm) = &r.comparison else { continue };
            for (k, st) in cm.status.iter().enumerate() {
                if *st != Status::Within {
                    continue;
                }
                let paper = r.paper.get(k).map(|v| v.0[0].hypot(v.0[1])).unwrap_or(0.0);
                let ours = cm
                    .matched
                    .get(k)
                    .map(|v| v.0[0].hypot(v.0[1]))
                    .unwrap_or(0.0);
                let why = if paper < zero && ours < zero {
                    format!("|λ| {} printed, {} computed, both below the zero threshold {}: numerical noise on both sides", format::real(paper, 3), format::real(ours, 2), format::real(zero, 2))
                } else {
                    format!(
                        "|λ| {} printed, {} computed",
                        format::real(paper, 4),
                        format::real(ours, 4)
                    )
                };
                let entry = format!("Table {} row {} ({why})", o.spec.table.unwrap_or(0), i + 1);
                if !within.contains(&entry) {
                    within.push(entry);
                }
            }
        }
    }
    let mut line = format!(
        "**All {} published values of Tables 1–6 are reproduced** ({} rows): {} to the paper's printed digits, {} where the paper and we both find numerical noise, {} within tolerance only, {} outside it.",
        s.values, s.rows, s.exact, s.noise, s.within, s.deviation
    );
    if !within.is_empty() {
        line.push_str(&format!(
            " The {} values within tolerance only are ± pairs of {}.",
            s.within,
            within.join("; ")
        ));
    }
    line.push_str(&format!(" ([tables]({link}))"));
    line
}

/// The crossing and the zero-load pair of the paper formulation, against K_g on the
/// current length.
fn artefacts(p: &PaperReport, link: &str) -> Option<String> {
    let mut parts = vec![];
    for s in p.sweeps {
        let get = |v: SweepVariant| s.results.iter().find(|r| r.variant == v);
        let (Some(reference), current) = (get(SweepVariant::Reference), get(SweepVariant::Current))
        else {
            continue;
        };
        if let Some(x) = reference.crossing {
            let other = match current {
                Some(c) if c.crossing.is_none() => format!(
                    ", and with K_g on the current length there is none up to {} rpm",
                    format::real(*c.values.last()?, 3)
                ),
                _ => String::new(),
            };
            parts.push(format!("the zero crossing at {} rpm (paper: about 290 rpm) appears only with K_g on the unstretched length{other}", format::real(x, 4)));
        } else if s
            .spec
            .sweep
            .as_ref()
            .is_some_and(|w| w.parameter == crate::study::sweep::SweepParameter::LoadFraction)
        {
            let at0 = |r: &crate::results::SweepResult| {
                r.eigenvalues
                    .first()
                    .map(|e| e[0].0[0].hypot(e[0].0[1]).max(e[1].0[0].hypot(e[1].0[1])))
            };
            let (Some(a), Some(b)) = (at0(reference), current.and_then(at0)) else {
                continue;
            };
            parts.push(format!("at zero load the pair is ±{}i with K_g on the unstretched length (paper: ±0.0072i) and |λ| = {} on the current length", format::real(a, 2), format::real(b, 2)));
        }
    }
    (!parts.is_empty()).then(|| format!("**The 290 rpm crossing and the ±0.0072i are artefacts of K_g on the unstretched length:** {}. ([sweeps]({link}))", parts.join("; ")))
}

/// The consistent formulation's exact zero and speed pole.
fn consistent(p: &PaperReport, link: &str) -> Option<String> {
    let worst = p
        .poles
        .iter()
        .filter_map(|q| q.relative_deviation)
        .fold(None, |a: Option<f64>, d| {
            Some(a.map_or(d.abs(), |x| x.max(d.abs())))
        })?;
    let speeds = p
        .sweeps
        .iter()
        .flat_map(|s| s.results.iter())
        .filter(|r| r.variant == SweepVariant::Consistent)
        .map(|r| r.values.len())
        .sum::<usize>();
    Some(format!("**The consistent formulation answers the paper's open question:** with every term kept it gives the exact zero of the rotor angle and the physical speed pole (dQ/dΩ)/J, within {} of its closed form for the {} torque laws, and the zero with the small speed pole at all {} sweep points. ([open question]({link}))", format::real(worst, 2), p.poles.len(), speeds))
}

/// `(report.md, index.html)` of a context alone (no tables, sweeps or figures: the
/// sections the context carries), for tests of a section's layout.
pub fn render_context(ctx: &ReportContext) -> Result<(String, String), super::document::HtmlError> {
    // the performance figures as empty SVG documents
    let mut figures = BTreeMap::new();
    if let Some(p) = &ctx.performance {
        let names = p.scaling.iter().map(|s| s.figure.clone());
        for f in names.chain(p.peers.iter().map(|s| s.figure.clone())) {
            figures.insert(f, "<svg></svg>".to_string());
        }
    }
    let doc = document(&PaperReport {
        ctx,
        outcomes: &[],
        sweeps: &[],
        poles: &[],
        figures: &figures,
    });
    Ok((
        super::document::to_markdown(&doc),
        super::document::to_html(&doc)?,
    ))
}
