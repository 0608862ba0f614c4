//! The layering of the crate's top-level modules (ARCHITECTURE.md), enforced.
//!
//! Sketch: every `src/<module>/**.rs` (or `src/<module>.rs`) is scanned for paths that
//! leave the module — `crate::X…` and `super::` chains that climb above the module's
//! root — outside comments and outside `#[cfg(test)]` code (tests may use anything).
//! Goal: each such edge is in the module's allowed list below, and the allowed lists
//! only point to modules listed before (so no import cycle can come back). A new
//! top-level module must be added here, in its place.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Top-level modules in layer order, each with the modules it may use. A module may
/// only use modules listed before it.
const LAYERS: &[(&str, &[&str])] = &[
    // what the machine and the process allow (limits, cache sizes, capped reads)
    ("host", &[]),
    ("math", &[]),
    ("linalg", &[]),
    ("model", &["math", "linalg"]),
    // importers (ElastoDyn, BModes, windIO → model definitions): no solver code
    ("import", &["math", "linalg", "model"]),
    ("kinematics", &["math", "linalg", "model"]),
    ("dynamics", &["math", "linalg", "model", "kinematics"]),
    (
        "operating_point",
        &["math", "linalg", "model", "kinematics", "dynamics"],
    ),
    (
        "linearize",
        &[
            "math",
            "linalg",
            "model",
            "kinematics",
            "dynamics",
            "operating_point",
        ],
    ),
    ("system", &["linalg"]),
    (
        "transform",
        &[
            "math",
            "linalg",
            "model",
            "kinematics",
            "dynamics",
            "operating_point",
            "system",
        ],
    ),
    // raw eigensolvers take only matrices
    ("eigen", &["linalg", "system"]),
    // time integration of the nonlinear model
    (
        "integrate",
        &[
            "math",
            "linalg",
            "model",
            "kinematics",
            "dynamics",
            "operating_point",
            "linearize",
            "system",
            "transform",
            "eigen",
        ],
    ),
    // selection, classification and tracking of modes
    (
        "modal",
        &[
            "math",
            "linalg",
            "model",
            "kinematics",
            "operating_point",
            "linearize",
            "system",
            "transform",
            "eigen",
        ],
    ),
    (
        "analysis",
        &[
            "math",
            "linalg",
            "model",
            "kinematics",
            "dynamics",
            "operating_point",
            "linearize",
            "system",
            "transform",
            "eigen",
            "modal",
        ],
    ),
    (
        "study",
        &[
            "math",
            "model",
            "import",
            "linearize",
            "transform",
            "eigen",
            "modal",
            "analysis",
        ],
    ),
    (
        "results",
        &[
            "host",
            "math",
            "linalg",
            "model",
            "operating_point",
            "linearize",
            "system",
            "transform",
            "eigen",
            "modal",
            "analysis",
            "study",
        ],
    ),
    (
        "run",
        &[
            "host",
            "math",
            "model",
            "kinematics",
            "operating_point",
            "linearize",
            "transform",
            "eigen",
            "integrate",
            "modal",
            "analysis",
            "study",
            "results",
        ],
    ),
    (
        "report",
        &[
            "math",
            "eigen",
            "transform",
            "analysis",
            "study",
            "results",
            "run",
        ],
    ),
];

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

fn rs_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rs_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The code of a file without comments, string literals and `#[cfg(test)]` items
/// (a `#[cfg(test)]` line drops everything after it: test modules come last).
fn code(text: &str) -> String {
    let mut out = String::new();
    for line in text.lines() {
        let t = line.trim_start();
        if t.starts_with("#[cfg(test)]") {
            break;
        }
        let mut s = String::new();
        let mut chars = line.chars().peekable();
        let mut in_str = false;
        while let Some(c) = chars.next() {
            if in_str {
                if c == '\\' {
                    chars.next();
                } else if c == '"' {
                    in_str = false;
                }
                continue;
            }
            if c == '"' {
                in_str = true;
                continue;
            }
            if c == '/' && chars.peek() == Some(&'/') {
                break;
            }
            s.push(c);
        }
        out.push_str(&s);
        out.push('\n');
    }
    out
}

fn ident(s: &str) -> &str {
    let end = s
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or(s.len());
    &s[..end]
}

/// The first-level names of a `{a::…, b, …}` group at the start of `s`.
fn group(s: &str) -> Vec<String> {
    let mut names = vec![];
    let mut depth = 0;
    let mut start = true;
    for (i, c) in s.char_indices() {
        match c {
            '{' => {
                depth += 1;
                if depth == 1 {
                    start = true;
                    continue;
                }
            }
            '}' => {
                depth -= 1;
                if depth == 0 {
                    break;
                }
            }
            ',' if depth == 1 => {
                start = true;
                continue;
            }
            _ => {}
        }
        if depth == 1 && start && !c.is_whitespace() {
            names.push(ident(&s[i..]).to_string());
            start = false;
        }
    }
    names
}

/// The top-level modules a file's code refers to outside its own module `top`, with
/// `depth` the file's module depth below `top` (0 for `src/top.rs`, `src/top/mod.rs`).
fn edges(code: &str, top: &str, depth: usize) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let mut add = |rest: &str| {
        if let Some(g) = rest.strip_prefix('{') {
            for n in group(&format!("{{{g}")) {
                out.insert(n);
            }
        } else {
            out.insert(ident(rest).to_string());
        }
    };
    for (i, _) in code.match_indices("crate::") {
        let before = code[..i].chars().last();
        if before.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_') {
            continue;
        }
        add(&code[i + 7..]);
    }
    // `super::` chains: climbing more than `depth` levels leaves the module
    let mut i = 0;
    while let Some(k) = code[i..].find("super::") {
        let at = i + k;
        let before = code[..at].chars().last();
        let mut n = 0;
        let mut j = at;
        while code[j..].starts_with("super::") {
            n += 1;
            j += 7;
        }
        if !before.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_' || c == ':') && n > depth {
            add(&code[j..]);
        }
        i = j;
    }
    out.remove(top);
    out.remove("");
    out
}

/// (top-level module, depth below it) of a file under `src/`.
fn module_of(rel: &Path) -> Option<(String, usize)> {
    let parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    if parts[0] == "bin" || parts[0] == "lib.rs" {
        return None;
    }
    let top = parts[0].trim_end_matches(".rs").to_string();
    let last = parts.last().unwrap();
    let depth = if last == "mod.rs" {
        parts.len() - 2
    } else {
        parts.len() - 1
    };
    Some((top, depth))
}

#[test]
fn allowed_lists_point_only_to_earlier_layers() {
    for (k, (name, deps)) in LAYERS.iter().enumerate() {
        for d in *deps {
            let pos = LAYERS.iter().position(|(n, _)| n == d);
            assert!(
                pos.is_some_and(|p| p < k),
                "layer `{name}` may use `{d}`, which is not an earlier layer"
            );
        }
    }
}

#[test]
fn modules_use_only_their_allowed_layers() {
    let root = src();
    let mut files = vec![];
    rs_files(&root, &mut files);
    files.sort();
    let mut found: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut bad = vec![];
    for f in &files {
        let rel = f.strip_prefix(&root).unwrap();
        let Some((top, depth)) = module_of(rel) else {
            continue;
        };
        let Some((_, allowed)) = LAYERS.iter().find(|(n, _)| *n == top) else {
            bad.push(format!(
                "{}: top-level module `{top}` is not in tests/architecture.rs LAYERS",
                rel.display()
            ));
            continue;
        };
        let text = std::fs::read_to_string(f).unwrap();
        // a file included only by `#[cfg(test)] mod tests;` is test code
        if rel.file_name().is_some_and(|n| n == "tests.rs") {
            continue;
        }
        for e in edges(&code(&text), &top, depth) {
            found.entry(top.clone()).or_default().insert(e.clone());
            if !allowed.contains(&e.as_str()) {
                bad.push(format!(
                    "{}: `{top}` uses `{e}`, not in its allowed layers {allowed:?}",
                    rel.display()
                ));
            }
        }
    }
    for (m, e) in &found {
        println!("{m} → {e:?}");
    }
    assert!(bad.is_empty(), "layering broken:\n{}", bad.join("\n"));
}

/// Longest file under `src/` [lines].
const MAX_FILE_LINES: usize = 800;
/// Longest function [lines], unless its doc comment has a line starting
/// `/// Length:` that says why.
const MAX_FN_LINES: usize = 120;
/// Files over the limit that another issue is splitting (an entry may go once done).
const PENDING_FILES: &[&str] = &[
    "report/benchmarks.rs", // issue 18 (peer benchmarks) splits it
];
/// Functions over the limit that another issue is rewriting: (file, function).
const PENDING_FUNCTIONS: &[(&str, &str)] = &[
    ("import/elastodyn.rs", "read_blade"),  // issue 16 (importers)
    ("import/windio.rs", "blade_stations"), // issue 16 (importers)
    ("bin/bench.rs", "main"),               // issue 18 (peer benchmarks)
];

/// `(name, first line, lines, has a "Length:" reason)` of every function of a file:
/// from its `fn` line to the closing brace at the same indentation.
fn functions(text: &str) -> Vec<(String, usize, usize, bool)> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = vec![];
    for (i, l) in lines.iter().enumerate() {
        let t = l.trim_start();
        let indent = &l[..l.len() - t.len()];
        let rest = ["pub fn ", "pub(crate) fn ", "pub(super) fn ", "fn "]
            .iter()
            .find_map(|p| t.strip_prefix(p));
        let Some(rest) = rest else { continue };
        if l.trim_end().ends_with(';') {
            continue; // a trait method without a body
        }
        let close = format!("{indent}}}");
        let Some(end) = (i + 1..lines.len()).find(|&j| lines[j] == close) else {
            continue;
        };
        let reason = lines[..i]
            .iter()
            .rev()
            .take_while(|d| d.trim_start().starts_with("///") || d.trim_start().starts_with("#["))
            .any(|d| d.trim_start().starts_with("/// Length:"));
        out.push((ident(rest).to_string(), i + 1, end - i + 1, reason));
    }
    out
}

#[test]
fn files_and_functions_fit_in_a_head() {
    let root = src();
    let mut files = vec![];
    rs_files(&root, &mut files);
    files.sort();
    let mut bad = vec![];
    for f in &files {
        let rel = f
            .strip_prefix(&root)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        let text = std::fs::read_to_string(f).unwrap();
        let n = text.lines().count();
        if n > MAX_FILE_LINES && !PENDING_FILES.contains(&rel.as_str()) {
            bad.push(format!("{rel}: {n} lines (limit {MAX_FILE_LINES})"));
        }
        for (name, line, len, reason) in functions(&text) {
            if len > MAX_FN_LINES
                && !reason
                && !PENDING_FUNCTIONS.contains(&(rel.as_str(), name.as_str()))
            {
                bad.push(format!(
                    "{rel}:{line}: fn {name} has {len} lines (limit {MAX_FN_LINES}; or say why in a `/// Length:` doc line)"
                ));
            }
        }
    }
    assert!(bad.is_empty(), "too long:\n{}", bad.join("\n"));
}

#[test]
fn the_length_scanner_measures_functions() {
    let text = "/// Length: a table.\nfn a() {\n    x\n}\n\nimpl T {\n    pub fn b(&self) {\n    }\n}\ntrait U {\n    fn c(&self);\n}\n";
    let f = functions(text);
    assert_eq!(
        f,
        vec![
            ("a".to_string(), 2, 3, true),
            ("b".to_string(), 7, 2, false)
        ]
    );
}

#[test]
fn the_scanner_sees_crate_paths_groups_and_super_chains() {
    let c = code("use crate::{eigen::dense, model::Model};\n// crate::report\nlet s = \"crate::run\";\nuse super::super::x::Y;\n");
    let e = edges(&c, "analysis", 1);
    let want: BTreeSet<String> = ["eigen", "model", "x"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    assert_eq!(e, want);
    assert!(edges("use super::x;", "analysis", 1).is_empty());
    assert!(edges("fn f() {}\n", "analysis", 0).is_empty());
    assert!(code("a\n#[cfg(test)]\nuse crate::report;").trim() == "a");
}
