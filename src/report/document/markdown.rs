//! The Markdown rendering of a [`Document`]: headings, a table of contents with
//! the same anchors as the HTML, pipe tables (group rows as a bold first cell),
//! figures as image links with their caption, details as `<details>` (which
//! GitHub renders folded).

use super::inline::{escape_markdown, inline_html};
use super::{anchors, Block, Document, Figure, Row, Table, CONTENTS};

/// `report.md` of a document.
pub fn to_markdown(doc: &Document) -> String {
    let ids = anchors(doc);
    let mut out = format!("# {}\n\n", escape_markdown(&doc.title));
    push_para(&mut out, &doc.lead);
    out.push_str(&format!("## {CONTENTS}\n\n"));
    let top = doc.sections.iter().map(|s| s.level).min().unwrap_or(2);
    for (s, id) in doc.sections.iter().zip(&ids) {
        let indent = "  ".repeat(usize::from(s.level.saturating_sub(top)));
        out.push_str(&format!(
            "{indent}- [{}](#{id})\n",
            escape_markdown(&s.title)
        ));
    }
    out.push('\n');
    for s in &doc.sections {
        let hashes = "#".repeat(usize::from(s.level.clamp(2, 6)));
        out.push_str(&format!("{hashes} {}\n\n", escape_markdown(&s.title)));
        for b in &s.blocks {
            block(&mut out, b);
        }
    }
    if !doc.footer.trim().is_empty() {
        out.push_str("---\n\n");
        push_para(&mut out, &doc.footer);
    }
    while out.ends_with("\n\n") {
        out.pop();
    }
    out
}

/// Appends Markdown text as a paragraph block (blank line after).
fn push_para(out: &mut String, text: &str) {
    let t = text.trim();
    if !t.is_empty() {
        out.push_str(t);
        out.push_str("\n\n");
    }
}

fn block(out: &mut String, b: &Block) {
    match b {
        Block::Markdown(t) | Block::Callout(t) => push_para(out, t),
        Block::Table(t) => table(out, t),
        Block::Figure(f) => figure(out, f),
        Block::Details { summary, blocks } => {
            out.push_str(&format!(
                "<details><summary>{}</summary>\n\n",
                inline_html(summary)
            ));
            for b in blocks {
                block(out, b);
            }
            out.push_str("</details>\n\n");
        }
    }
}

/// A cell's text for a pipe table: one line, `|` escaped.
fn cell(text: &str) -> String {
    let t = text.replace(['\n', '\r'], " ").replace('|', "\\|");
    if t.trim().is_empty() {
        " ".into()
    } else {
        t
    }
}

fn table(out: &mut String, t: &Table) {
    push_para(out, &t.caption);
    let n = t.columns.len().max(1);
    let head: Vec<String> = t.columns.iter().map(|c| cell(&c.head)).collect();
    out.push_str(&format!("| {} |\n", head.join(" | ")));
    let rule: Vec<&str> = t
        .columns
        .iter()
        .map(|c| if c.numeric { "---:" } else { "---" })
        .collect();
    out.push_str(&format!("|{}|\n", rule.join("|")));
    for r in &t.rows {
        let cells: Vec<String> = match r {
            Row::Group(label) => std::iter::once(format!("**{}**", cell(label)))
                .chain(std::iter::repeat_n(" ".to_string(), n - 1))
                .collect(),
            Row::Cells(cs) => {
                let mut v: Vec<String> = cs.iter().map(|c| cell(&c.text)).collect();
                v.resize(n, " ".into());
                v
            }
        };
        out.push_str(&format!("| {} |\n", cells.join(" | ")));
    }
    out.push('\n');
    for note in &t.notes {
        push_para(out, note);
    }
}

fn figure(out: &mut String, f: &Figure) {
    out.push_str(&format!(
        "![{}]({})\n\n",
        f.alt.replace(['[', ']'], ""),
        f.file
    ));
    push_para(out, &f.caption);
}
