//! The HTML rendering of a [`Document`]: one self-contained page (CSS and SVG
//! figures inlined, no external request), responsive (viewport meta, tables in
//! horizontally scrolling containers, figures scaled to the column), with a sticky
//! table of contents on wide screens and "back to top" links. The page chrome is
//! `templates/page.html.j2`, the style `templates/style.css`.

use super::inline::{blocks_html, escape_html, inline_html, plain};
use super::{anchors, Block, Document, Figure, Row, Table, CONTENTS};
use minijinja::{Environment, UndefinedBehavior};

const PAGE: &str = include_str!("../../../templates/page.html.j2");
/// The style sheet of every report page (inlined verbatim into `<style>`).
pub const CSS: &str = include_str!("../../../templates/style.css");

/// Errors of the HTML rendering.
#[derive(Debug, thiserror::Error)]
pub enum HtmlError {
    #[error("page template: {0}")]
    Template(#[from] minijinja::Error),
    #[error("figure {file}: not an SVG document")]
    NotSvg { file: String },
}

/// `index.html` of a document.
pub fn to_html(doc: &Document) -> Result<String, HtmlError> {
    let ids = anchors(doc);
    let mut body = String::new();
    let top = doc.sections.iter().map(|s| s.level).min().unwrap_or(2);
    for (k, (s, id)) in doc.sections.iter().zip(&ids).enumerate() {
        let level = s.level.clamp(2, 6);
        body.push_str(&format!(
            "<h{level} id=\"{id}\">{}</h{level}>\n",
            escape_html(&s.title)
        ));
        for b in &s.blocks {
            block(&mut body, b)?;
        }
        // "back to top" at the end of every top-level section
        let next_top = doc.sections.get(k + 1).is_none_or(|n| n.level <= top);
        if next_top {
            body.push_str("<p class=\"to-top\"><a href=\"#top\">Back to top</a></p>\n");
        }
    }
    let mut env = Environment::new();
    env.set_undefined_behavior(UndefinedBehavior::Strict);
    env.add_template("page.html", PAGE)?;
    let html = env.get_template("page.html")?.render(minijinja::context! {
        title => doc.title.clone(),
        title_id => super::slug(&doc.title),
        contents => CONTENTS,
        contents_id => super::slug(CONTENTS),
        css => minijinja::Value::from_safe_string(CSS.to_string()),
        lead => minijinja::Value::from_safe_string(blocks_html(&doc.lead)),
        toc => minijinja::Value::from_safe_string(toc(doc, &ids)),
        body => minijinja::Value::from_safe_string(body),
        footer => minijinja::Value::from_safe_string(blocks_html(&doc.footer)),
    })?;
    Ok(html)
}

/// The table of contents: a nested list of links, one per heading.
fn toc(doc: &Document, ids: &[String]) -> String {
    let mut out = String::from("<ol>\n");
    let mut depth = 0usize;
    let top = doc.sections.iter().map(|s| s.level).min().unwrap_or(2);
    for (k, (s, id)) in doc.sections.iter().zip(ids).enumerate() {
        let d = usize::from(s.level.saturating_sub(top));
        if k > 0 {
            if d > depth {
                out.push_str("\n<ol>\n");
            } else {
                out.push_str("</li>\n");
                for _ in d..depth {
                    out.push_str("</ol></li>\n");
                }
            }
        }
        depth = d;
        out.push_str(&format!(
            "<li><a href=\"#{id}\">{}</a>",
            escape_html(&s.title)
        ));
    }
    if !doc.sections.is_empty() {
        out.push_str("</li>\n");
        for _ in 0..depth {
            out.push_str("</ol></li>\n");
        }
    }
    out.push_str("</ol>\n");
    out
}

fn block(out: &mut String, b: &Block) -> Result<(), HtmlError> {
    match b {
        Block::Markdown(t) => out.push_str(&blocks_html(t)),
        Block::Callout(t) => {
            out.push_str("<div class=\"callout\">\n");
            out.push_str(&blocks_html(t));
            out.push_str("</div>\n");
        }
        Block::Table(t) => table(out, t),
        Block::Figure(f) => figure(out, f)?,
        Block::Details { summary, blocks } => {
            out.push_str(&format!(
                "<details>\n<summary>{}</summary>\n",
                inline_html(summary)
            ));
            for b in blocks {
                block(out, b)?;
            }
            out.push_str("</details>\n");
        }
    }
    Ok(())
}

fn table(out: &mut String, t: &Table) {
    let label = if t.caption.is_empty() {
        "table".to_string()
    } else {
        plain(&t.caption)
    };
    if !t.caption.is_empty() {
        out.push_str(&format!(
            "<p class=\"table-caption\">{}</p>\n",
            inline_html(&t.caption)
        ));
    }
    out.push_str(&format!(
        "<div class=\"scroll\" role=\"region\" tabindex=\"0\" aria-label=\"{}\">\n<table>\n<thead><tr>",
        escape_html(&label)
    ));
    for c in &t.columns {
        let class = if c.numeric { " class=\"num\"" } else { "" };
        out.push_str(&format!(
            "<th scope=\"col\"{class}>{}</th>",
            inline_html(&c.head)
        ));
    }
    out.push_str("</tr></thead>\n<tbody>\n");
    let n = t.columns.len().max(1);
    for r in &t.rows {
        match r {
            Row::Group(label) => out.push_str(&format!(
                "<tr class=\"group\"><th scope=\"rowgroup\" colspan=\"{n}\">{}</th></tr>\n",
                inline_html(label)
            )),
            Row::Cells(cells) => {
                out.push_str("<tr>");
                for (k, c) in cells.iter().enumerate() {
                    let mut classes = vec![];
                    if t.columns.get(k).is_some_and(|col| col.numeric) {
                        classes.push("num");
                    }
                    if let Some(tc) = c.tone.class() {
                        classes.push(tc);
                    }
                    let class = if classes.is_empty() {
                        String::new()
                    } else {
                        format!(" class=\"{}\"", classes.join(" "))
                    };
                    let text = inline_html(&c.text);
                    let text = match &c.tooltip {
                        Some(tip) => format!(
                            "<span class=\"tip\" title=\"{}\">{text}</span>",
                            escape_html(tip)
                        ),
                        None => text,
                    };
                    out.push_str(&format!("<td{class}>{text}</td>"));
                }
                out.push_str("</tr>\n");
            }
        }
    }
    out.push_str("</tbody>\n</table>\n</div>\n");
    for note in &t.notes {
        out.push_str(&format!(
            "<p class=\"table-note\">{}</p>\n",
            inline_html(note)
        ));
    }
}

fn figure(out: &mut String, f: &Figure) -> Result<(), HtmlError> {
    let svg = f.svg.trim();
    let start = svg.find("<svg").ok_or_else(|| HtmlError::NotSvg {
        file: f.file.clone(),
    })?;
    let svg = &svg[start..];
    if !svg.ends_with("</svg>") {
        return Err(HtmlError::NotSvg {
            file: f.file.clone(),
        });
    }
    let min_width = min_width(svg)
        .map(|w| format!(" style=\"min-width: {w}px\""))
        .unwrap_or_default();
    let svg = format!(
        "<svg role=\"img\" aria-label=\"{}\"{min_width}{}",
        escape_html(&f.alt),
        &svg["<svg".len()..]
    );
    out.push_str(&format!(
        "<figure class=\"plot\" data-kind=\"{}\" data-file=\"{}\">\n<div class=\"scroll plot-frame\">\n{svg}\n</div>\n<figcaption>{}</figcaption>\n</figure>\n",
        escape_html(f.kind),
        escape_html(&f.file),
        inline_html(&f.caption)
    ));
    Ok(())
}

/// The smallest text of a figure as rendered [CSS px]: below it, a figure stops
/// shrinking with the page and scrolls sideways in its frame instead.
pub const MIN_FIGURE_FONT_PX: f64 = 10.0;

/// The value of attribute `name` in the tag starting `tag` (e.g. `width="760"`).
fn attribute(tag: &str, name: &str) -> Option<f64> {
    let key = format!(" {name}=\"");
    let i = tag.find(&key)? + key.len();
    let rest = &tag[i..];
    rest[..rest.find('"')?].trim_end_matches("px").parse().ok()
}

/// The narrowest width [CSS px] at which the smallest text of `svg` (its smallest
/// `font-size`, in the units of its `width`) still renders at
/// [`MIN_FIGURE_FONT_PX`]; `None` when the SVG states no width or no font size, or
/// its text is that small at full size already.
fn min_width(svg: &str) -> Option<u32> {
    let tag = &svg[..svg.find('>')?];
    let width = attribute(tag, "width")?;
    let mut smallest = f64::INFINITY;
    let mut rest = svg;
    while let Some(i) = rest.find("font-size=\"") {
        rest = &rest[i + "font-size=\"".len()..];
        let end = rest.find('"').unwrap_or(rest.len());
        if let Ok(v) = rest[..end].trim_end_matches("px").parse::<f64>() {
            if v > 0.0 {
                smallest = smallest.min(v);
            }
        }
    }
    (smallest.is_finite() && smallest > MIN_FIGURE_FONT_PX)
        .then(|| (width * MIN_FIGURE_FONT_PX / smallest).ceil() as u32)
}
