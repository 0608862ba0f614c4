//! Tests of the document model: both renderings hold the same headings in the same
//! order, the CSS is emitted verbatim, figures are inlined, cells keep tooltips.

use super::html::CSS;
use super::*;

fn sample() -> Document {
    let mut a = Section::new(2, "Summary");
    a.push(Block::Callout(
        "- all values reproduced ([details](#table-1--rigid-body))".into(),
    ));
    let mut b = Section::new(2, "Table 1 — rigid body");
    b.push(Block::Table(Table {
        caption: "Eigenvalues of K_g rows".into(),
        columns: vec![Column::text("row"), Column::num("λ (1/s)")],
        rows: vec![
            Row::Group("free axes: X".into()),
            Row::Cells(vec![
                Cell::new("1a"),
                Cell::new("≈ 0")
                    .with_tooltip("3.1e-12")
                    .with_tone(Tone::Good),
            ]),
        ],
        notes: vec!["a | note".into()],
    }));
    b.push(Block::Figure(Figure {
        file: "figures/t1.svg".into(),
        svg: "<?xml version=\"1.0\"?>\n<svg width=\"10\" height=\"10\"><circle/></svg>\n".into(),
        alt: "Table 1".into(),
        caption: "Computed *rings*, paper dots".into(),
        kind: "table",
    }));
    let c = Section::new(3, "Table 1 — rigid body");
    Document {
        title: "Report".into(),
        lead: "What this is.".into(),
        sections: vec![a, b, c],
        footer: "digest".into(),
    }
}

fn headings_md(md: &str) -> Vec<String> {
    md.lines()
        .filter(|l| l.starts_with("## ") || l.starts_with("### "))
        .map(|l| l.trim_start_matches('#').trim().to_string())
        .filter(|t| t != CONTENTS)
        .collect()
}

#[test]
fn same_headings_and_anchors_in_both_formats() {
    let doc = sample();
    let md = to_markdown(&doc);
    let html = to_html(&doc).unwrap();
    assert_eq!(
        headings_md(&md),
        vec!["Summary", "Table 1 — rigid body", "Table 1 — rigid body"]
    );
    let ids = anchors(&doc);
    assert_eq!(
        ids,
        vec!["summary", "table-1--rigid-body", "table-1--rigid-body-1"]
    );
    for id in &ids {
        assert!(md.contains(&format!("(#{id})")), "toc link {id} in md");
        assert!(
            html.contains(&format!("id=\"{id}\"")),
            "anchor {id} in html"
        );
        assert!(
            html.contains(&format!("href=\"#{id}\"")),
            "toc link {id} in html"
        );
    }
}

#[test]
fn css_verbatim_figures_inlined_tooltips_kept() {
    let html = to_html(&sample()).unwrap();
    assert!(html.contains(CSS.trim()), "style sheet emitted unescaped");
    assert!(html.contains("name=\"viewport\""));
    assert!(
        !html.contains("<?xml"),
        "XML prolog stripped from inline SVG"
    );
    assert!(html.contains("<svg role=\"img\" aria-label=\"Table 1\" width=\"10\""));
    assert!(html.contains("title=\"3.1e-12\""));
    assert!(html.contains("class=\"num ok\""));
    assert!(html.contains("K<sub>g</sub>"));
    assert!(html.contains("<div class=\"scroll\""));
    let md = to_markdown(&sample());
    assert!(md.contains("![Table 1](figures/t1.svg)"));
    assert!(md.contains("a | note"));
    assert!(md.contains("| **free axes: X** |   |"));
}

#[test]
fn not_an_svg_is_an_error() {
    let mut doc = sample();
    if let Block::Figure(f) = &mut doc.sections[1].blocks[1] {
        f.svg = "<png/>".into();
    }
    assert!(matches!(to_html(&doc), Err(HtmlError::NotSvg { .. })));
}

#[test]
fn slugs_follow_github() {
    assert_eq!(slug("Table 4 — flexible rotor"), "table-4--flexible-rotor");
    assert_eq!(
        slug("What the nonlinear model does"),
        "what-the-nonlinear-model-does"
    );
    assert_eq!(
        slug("Solver performance (scaling and peers)"),
        "solver-performance-scaling-and-peers"
    );
}

/// A figure `width` px wide whose smallest text is `font` px.
fn figure_doc(width: u32, font: &str) -> Document {
    let mut doc = sample();
    if let Block::Figure(f) = &mut doc.sections[1].blocks[1] {
        f.svg = format!(
            "<svg width=\"{width}\" height=\"100\" viewBox=\"0 0 {width} 100\"><text font-size=\"19\">t</text><text font-size=\"{font}\">x</text></svg>"
        );
    }
    doc
}

#[test]
fn figures_stop_shrinking_where_their_text_would_fall_below_10_px() {
    // 760 px wide, smallest text 15 px: at 10 px text the figure is 760·10/15 px wide
    let html = to_html(&figure_doc(760, "15")).unwrap();
    assert!(
        html.contains("<div class=\"scroll plot-frame\">\n<svg role=\"img\" aria-label=\"Table 1\" style=\"min-width: 507px\" width=\"760\""),
        "{html}"
    );
    // 1000 px wide with 14 px text
    let html = to_html(&figure_doc(1000, "14")).unwrap();
    assert!(html.contains("style=\"min-width: 715px\""));
    // text already at or below 10 px: no minimum (it could only make it wider)
    let html = to_html(&figure_doc(760, "9")).unwrap();
    assert!(!html.contains("style=\"min-width"));
    // no font size or no width: no minimum
    let html = to_html(&sample()).unwrap();
    assert!(!html.contains("style=\"min-width"));
}
