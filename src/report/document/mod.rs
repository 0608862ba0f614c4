//! The document model of every report page (the paper report and a study's report):
//! an outline of sections, each a list of blocks (Markdown prose, tables, figures,
//! collapsible details), rendered by the same code to Markdown (`report.md`) and to
//! one self-contained HTML page (`index.html`: CSS and figures inlined). Both formats
//! therefore hold the same sections in the same order under the same headings, with
//! the same table of contents and the same anchors (GitHub's heading slugs, so a
//! link `#summary` works in both).
//!
//! Prose is Markdown (CommonMark): `**bold**`, `*emphasis*`, `` `code` ``,
//! `[text](#anchor)`, lists; a subscript is written `K_g`, `C_q`, `Q_Ω` and becomes
//! `K<sub>g</sub>` in HTML. Tables and figures are typed, so that the HTML can scroll
//! wide tables, group rows, put values in tooltips and inline the SVG, while the
//! Markdown stays a plain pipe table and an image link.
//!
//! This layer knows nothing of rotors: it lays out what the section builders give it.
//!
//! - [`inline`]: Markdown → HTML for prose and cells, anchors, escaping;
//! - [`markdown`]: the Markdown rendering;
//! - [`html`]: the HTML rendering (page chrome from `templates/page.html.j2`, CSS
//!   from `templates/style.css`).

pub mod html;
pub mod inline;
pub mod markdown;
#[cfg(test)]
mod tests;

pub use html::{to_html, HtmlError};
pub use inline::slug;
pub use markdown::to_markdown;

/// One report page.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Document {
    /// The page title (plain text): the `<h1>` and the Markdown `#` heading.
    pub title: String,
    /// Markdown before the table of contents (what the page is, how to regenerate it).
    pub lead: String,
    pub sections: Vec<Section>,
    /// Markdown after the last section (version, source digest).
    pub footer: String,
}

/// A section: a heading and its blocks. Subsections follow their section in the
/// list with a higher level.
#[derive(Clone, Debug, PartialEq)]
pub struct Section {
    /// 2 for a section, 3 for a subsection (4 for a sub-subsection).
    pub level: u8,
    /// The heading (plain text, the same in both formats).
    pub title: String,
    pub blocks: Vec<Block>,
}

impl Section {
    /// A section of `level` with no blocks yet.
    pub fn new(level: u8, title: impl Into<String>) -> Self {
        Section {
            level,
            title: title.into(),
            blocks: vec![],
        }
    }

    /// Appends a block.
    pub fn push(&mut self, block: Block) -> &mut Self {
        self.blocks.push(block);
        self
    }

    /// Appends Markdown prose (skipped when blank).
    pub fn markdown(&mut self, text: impl Into<String>) -> &mut Self {
        let text = text.into();
        if !text.trim().is_empty() {
            self.blocks.push(Block::Markdown(text));
        }
        self
    }
}

/// The content of a section.
#[derive(Clone, Debug, PartialEq)]
pub enum Block {
    /// Markdown prose: paragraphs, lists, code blocks.
    Markdown(String),
    /// Markdown prose in a highlighted box (the summary's findings, a legend).
    Callout(String),
    Table(Table),
    Figure(Figure),
    /// A collapsible part (`<details>` in both formats; GitHub renders it folded).
    Details {
        summary: String,
        blocks: Vec<Block>,
    },
}

/// A table: a header row, rows (some of them group labels), notes below.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// Inline Markdown above the table (may be empty).
    pub caption: String,
    pub columns: Vec<Column>,
    pub rows: Vec<Row>,
    /// Inline Markdown lines below the table (footnotes).
    pub notes: Vec<String>,
}

/// A column: its header (inline Markdown) and whether it holds numbers (right of
/// monospace digits in HTML).
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    pub head: String,
    pub numeric: bool,
}

impl Column {
    /// A text column.
    pub fn text(head: impl Into<String>) -> Self {
        Column {
            head: head.into(),
            numeric: false,
        }
    }

    /// A numeric column.
    pub fn num(head: impl Into<String>) -> Self {
        Column {
            head: head.into(),
            numeric: true,
        }
    }
}

/// A row of a table.
#[derive(Clone, Debug, PartialEq)]
pub enum Row {
    /// A label spanning the table (inline Markdown), heading the rows that follow.
    Group(String),
    /// One cell per column.
    Cells(Vec<Cell>),
}

/// The look of a cell beyond its text.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Tone {
    #[default]
    Plain,
    /// Agreement (a status mark ✓).
    Good,
    /// Within tolerance only (≈).
    Near,
    /// Outside tolerance (✗).
    Bad,
    /// Secondary text (a repeated or derived value).
    Muted,
}

impl Tone {
    pub(crate) fn class(self) -> Option<&'static str> {
        match self {
            Tone::Plain => None,
            Tone::Good => Some("ok"),
            Tone::Near => Some("near"),
            Tone::Bad => Some("bad"),
            Tone::Muted => Some("muted"),
        }
    }
}

/// One cell: inline Markdown, an optional tooltip (the full value behind a rounded
/// or "≈ 0" cell; HTML only) and a tone.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Cell {
    pub text: String,
    pub tooltip: Option<String>,
    pub tone: Tone,
}

impl Cell {
    /// A cell with `text` (inline Markdown).
    pub fn new(text: impl Into<String>) -> Self {
        Cell {
            text: text.into(),
            ..Cell::default()
        }
    }

    /// Adds a tooltip (plain text).
    pub fn with_tooltip(mut self, tip: impl Into<String>) -> Self {
        let tip = tip.into();
        self.tooltip = (!tip.is_empty()).then_some(tip);
        self
    }

    /// Sets the tone.
    pub fn with_tone(mut self, tone: Tone) -> Self {
        self.tone = tone;
        self
    }
}

impl<S: Into<String>> From<S> for Cell {
    fn from(s: S) -> Self {
        Cell::new(s)
    }
}

/// A figure: the SVG document (inlined in HTML), the file it is also written to
/// (linked from Markdown, relative to the page), alt text and caption.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Path of the SVG file relative to the page, e.g. `figures/table4.svg`.
    pub file: String,
    /// The SVG document itself.
    pub svg: String,
    /// Alternative text (plain).
    pub alt: String,
    /// Caption (inline Markdown).
    pub caption: String,
    /// What kind of figure it is (`data-kind` in HTML), e.g. "table", "sweep".
    pub kind: &'static str,
}

/// The anchors of the document's headings, in order: GitHub's slugs of the titles,
/// made unique as GitHub does (a repeated slug gets `-1`, `-2`, …).
pub fn anchors(doc: &Document) -> Vec<String> {
    let mut seen: std::collections::HashMap<String, usize> = Default::default();
    // the title and the contents come first on the page
    for fixed in [slug(&doc.title), slug(CONTENTS)] {
        *seen.entry(fixed).or_default() += 1;
    }
    doc.sections
        .iter()
        .map(|s| {
            let base = slug(&s.title);
            let n = seen.entry(base.clone()).or_default();
            let id = if *n == 0 { base } else { format!("{base}-{n}") };
            *n += 1;
            id
        })
        .collect()
}

/// The heading of the table of contents in both formats.
pub const CONTENTS: &str = "Contents";
