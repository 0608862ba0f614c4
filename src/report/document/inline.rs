//! Markdown → HTML for prose and table cells (CommonMark by `pulldown-cmark`, plus
//! the report's subscripts `K_g` → `K<sub>g</sub>`), heading anchors and escaping.

use pulldown_cmark::{html, CowStr, Event, Options, Parser, Tag, TagEnd};

/// GitHub's anchor of a heading: lower case, spaces to `-`, punctuation dropped
/// (letters, digits, marks, `_` and `-` kept), so `"Table 4 — flexible rotor"` →
/// `"table-4--flexible-rotor"`.
pub fn slug(title: &str) -> String {
    title
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            '_' | '-' => Some(c),
            c if c.is_alphanumeric() || is_mark(c) => Some(c),
            _ => None,
        })
        .collect()
}

/// Combining marks (accents written after their letter, e.g. the dot of Ω̇).
fn is_mark(c: char) -> bool {
    matches!(c as u32, 0x0300..=0x036F | 0x1AB0..=0x1AFF | 0x1DC0..=0x1DFF | 0x20D0..=0x20FF)
}

/// Escapes `&`, `<`, `>`, `"` and `'` for HTML text and attribute values.
pub fn escape_html(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// Escapes the characters Markdown would read as markup in plain text (a user's
/// study title, a heading), so it shows as written.
pub fn escape_markdown(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        if matches!(
            c,
            '\\' | '`' | '*' | '_' | '[' | ']' | '<' | '>' | '#' | '|'
        ) {
            out.push('\\');
        }
        out.push(c);
    }
    out.replace(['\n', '\r'], " ")
}

/// Whether `c` may be part of a subscript: ASCII letters and digits, Greek letters,
/// combining marks (Ω̇).
fn sub_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || ('\u{0391}'..='\u{03C9}').contains(&c) || is_mark(c)
}

/// `K_g` → `K<sub>g</sub>`, `Q_Ω̇` → `Q<sub>Ω̇</sub>`, `J_total` → `J<sub>total</sub>`
/// (an underscore after a one-letter symbol, before subscript characters; `mumps_qamd`
/// stays as written); the rest HTML-escaped.
pub fn subscripts(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        // a one-letter symbol (K_g, Q_Ω̇, J_total), not an identifier (mumps_qamd)
        let base = i.checked_sub(1).map(|j| chars[j]);
        let before = i.checked_sub(2).map(|j| chars[j]);
        let after_word = base.is_some_and(|c| c.is_alphanumeric())
            && before.is_none_or(|c| !(c.is_alphanumeric() || is_mark(c)));
        if c == '_' && after_word && i + 1 < chars.len() && sub_char(chars[i + 1]) {
            let mut j = i + 1;
            while j < chars.len() && sub_char(chars[j]) {
                j += 1;
            }
            let sub: String = chars[i + 1..j].iter().collect();
            out.push_str("<sub>");
            out.push_str(&escape_html(&sub));
            out.push_str("</sub>");
            i = j;
            continue;
        }
        out.push_str(&escape_html(&c.to_string()));
        i += 1;
    }
    out
}

/// The events of `text` with consecutive text merged and subscripts applied.
fn events(text: &str) -> Vec<Event<'_>> {
    let mut out: Vec<Event> = vec![];
    let mut pending = String::new();
    let flush = |pending: &mut String, out: &mut Vec<Event>| {
        if !pending.is_empty() {
            out.push(Event::InlineHtml(CowStr::from(subscripts(pending))));
            pending.clear();
        }
    };
    for e in Parser::new_ext(text, Options::empty()) {
        match e {
            Event::Text(t) => pending.push_str(&t),
            other => {
                flush(&mut pending, &mut out);
                out.push(other);
            }
        }
    }
    flush(&mut pending, &mut out);
    out
}

/// Markdown blocks (paragraphs, lists, code) → HTML.
pub fn blocks_html(text: &str) -> String {
    let mut out = String::new();
    html::push_html(&mut out, events(text).into_iter());
    out
}

/// Inline Markdown (a cell, a caption, a heading) → HTML without the paragraph
/// around it; text that Markdown would read as a block (a list, a heading) is shown
/// as written.
pub fn inline_html(text: &str) -> String {
    if text.trim().is_empty() {
        return String::new();
    }
    let ev = events(text);
    let single_paragraph = matches!(ev.first(), Some(Event::Start(Tag::Paragraph)))
        && matches!(ev.last(), Some(Event::End(TagEnd::Paragraph)))
        && ev
            .iter()
            .filter(|e| matches!(e, Event::Start(Tag::Paragraph)))
            .count()
            == 1;
    if !single_paragraph {
        return subscripts(text);
    }
    let mut out = String::new();
    html::push_html(&mut out, ev[1..ev.len() - 1].iter().cloned());
    out
}

/// Inline Markdown → plain text (for `title` and `aria-label` attributes): the text
/// and code of the markup, subscripts as written.
pub fn plain(text: &str) -> String {
    let mut out = String::new();
    for e in Parser::new_ext(text, Options::empty()) {
        match e {
            Event::Text(t) | Event::Code(t) => out.push_str(&t),
            Event::SoftBreak | Event::HardBreak => out.push(' '),
            _ => {}
        }
    }
    out
}
