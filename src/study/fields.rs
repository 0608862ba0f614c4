//! Path-aware errors and the merging of TOML tables: every error of a study file
//! names the field where the user wrote the value (`case[2].model.blade.length`, or
//! `model.blade.length` when it comes from the shared `[model]` table).

use super::sweep::SweepParameter;
use super::StudyError;
use crate::math::Short;
use toml::Value;

/// A rule broken at a path relative to some table.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct FieldError {
    pub(super) rel: String,
    pub(super) rule: String,
}

pub(super) fn join(a: &str, b: &str) -> String {
    match (a.is_empty(), b.is_empty()) {
        (true, _) => b.to_string(),
        (_, true) => a.to_string(),
        _ => format!("{a}.{b}"),
    }
}

/// Longest line of an error message that echoes the input: the TOML parser quotes
/// the offending line, which may be a 200 kB line of a mangled file.
const MAX_ECHOED_LINE: usize = 160;

/// `message` with every line longer than [`MAX_ECHOED_LINE`] characters cut, saying
/// how long it was.
pub(super) fn shorten_lines(message: &str) -> String {
    message
        .lines()
        .map(|l| {
            let n = l.chars().count();
            if n <= MAX_ECHOED_LINE {
                l.to_string()
            } else {
                let head: String = l.chars().take(MAX_ECHOED_LINE).collect();
                format!("{head}… ({n} characters in all)")
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Turns a serde/TOML error into a path and a rule (relative to the table it was
/// deserialized from).
pub(super) fn serde_error(e: &toml::de::Error) -> FieldError {
    let shown = e.to_string();
    let keys = shown
        .lines()
        .rev()
        .find_map(|l| {
            l.trim()
                .strip_prefix("in `")
                .and_then(|r| r.strip_suffix('`'))
        })
        .unwrap_or("")
        .to_string();
    let msg = e.message().trim().to_string();
    if let Some(rest) = msg.strip_prefix("missing field `") {
        if let Some((name, _)) = rest.split_once('`') {
            return FieldError {
                rel: join(&keys, name),
                rule: "required field is missing".into(),
            };
        }
    }
    if let Some(rest) = msg.strip_prefix("unknown field `") {
        if let Some((name, tail)) = rest.split_once('`') {
            let tail = tail.trim_start_matches(',').trim();
            return FieldError {
                rel: join(&keys, name),
                rule: if tail.is_empty() {
                    "unknown field".into()
                } else {
                    format!("unknown field; {tail}")
                },
            };
        }
    }
    // a translated message echoes at most 60 characters of the input (and lists the
    // choices in full); serde's own text may quote a long input line
    let plain = plain_serde(&msg);
    FieldError {
        rel: keys,
        rule: if plain == msg {
            shorten_lines(&msg)
        } else {
            plain
        },
    }
}

/// The kind of a TOML value with its article, for messages: "an integer", "a table".
pub(super) fn type_name(v: &Value) -> &'static str {
    match v {
        Value::String(_) => "a string",
        Value::Integer(_) => "an integer",
        Value::Float(_) => "a number",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a date",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
    }
}

/// serde's wording in the study file's terms: TOML kinds instead of Rust types
/// ("an array", "a table", "a whole number ≥ 0"), choices as the strings the user
/// writes (`one of "a", "b"`), the value given in short notation (`1e300`, not 301
/// digits), as "must be …, got …".
fn plain_serde(msg: &str) -> String {
    // toml's text for a value of another kind where a choice (a string) belongs
    if msg == "invalid type: unit variant, expected string only" {
        return "must be a string naming one of the choices, got a value that is not a string"
            .into();
    }
    // toml's own wording: `expected table, found integer`
    if let Some((want, got)) = msg
        .strip_prefix("expected ")
        .and_then(|r| r.split_once(", found "))
    {
        if let (Some(w), Some(g)) = (toml_kind(want), toml_kind(got)) {
            return format!("must be {w}, got {g}");
        }
    }
    for prefix in ["invalid type: ", "invalid value: "] {
        if let Some((got, want)) = msg
            .strip_prefix(prefix)
            .and_then(|r| r.rsplit_once(", expected "))
        {
            return format!("must be {}, got {}", expected_kind(want), given_kind(got));
        }
    }
    if let Some((n, want)) = msg
        .strip_prefix("invalid length ")
        .and_then(|r| r.split_once(", expected "))
    {
        let values = match n.trim() {
            "1" => "1 value".to_string(),
            n => format!("{n} values"),
        };
        // a fixed-size array read in place says only "fewer elements in array"
        if want.trim() == "fewer elements in array" {
            return format!("has too many values: got an array of {values}");
        }
        return format!("must be {}, got an array of {values}", expected_kind(want));
    }
    if let Some((name, tail)) = msg
        .strip_prefix("unknown variant `")
        .and_then(|r| r.split_once('`'))
    {
        return format!(
            "unknown choice \"{}\"; {}",
            shorten(name, 60),
            quoted_choices(tail.trim_start_matches(',').trim())
        );
    }
    if let Some((name, _)) = msg
        .strip_prefix("duplicate field `")
        .and_then(|r| r.split_once('`'))
    {
        return format!("`{name}` is given twice");
    }
    if let Some(name) = msg.strip_prefix("data did not match any variant of untagged enum ") {
        return untagged_forms(name.trim());
    }
    msg.to_string()
}

/// What serde expected, as a TOML kind.
fn expected_kind(want: &str) -> String {
    let want = want.trim();
    match want {
        "usize" | "u64" | "u32" | "u16" | "u8" => "a whole number ≥ 0".into(),
        "isize" | "i64" | "i32" | "i16" | "i8" => "a whole number".into(),
        "f64" | "f32" => "a number".into(),
        "a string" | "string only" | "a borrowed string" | "a character" | "char" => {
            "a string".into()
        }
        "a sequence" => "an array".into(),
        "a map" => "a table".into(),
        "a boolean" | "bool" => "true or false".into(),
        "variant identifier" | "field identifier" => "a string naming one of the choices".into(),
        _ if want.starts_with("struct ") => "a table".into(),
        _ if want.starts_with("enum ") => "one of the documented choices".into(),
        _ if want.contains("tagged enum ") => "a table with its `kind`".into(),
        _ if want.starts_with("tuple ") || want.starts_with("a tuple of size ") => {
            "an array".into()
        }
        _ if want.starts_with("unknown variant") || want.starts_with("one of `") => {
            quoted_choices(want)
        }
        _ => want.into(),
    }
}

/// toml's bare kind names with their article.
fn toml_kind(word: &str) -> Option<&'static str> {
    Some(match word.trim() {
        "table" => "a table",
        "array" => "an array",
        "string" => "a string",
        "integer" => "an integer",
        "float" => "a number",
        "boolean" => "a boolean",
        "datetime" => "a date",
        _ => return None,
    })
}

/// What the user gave, as a TOML kind with its value: `a number (1e300)`.
fn given_kind(got: &str) -> String {
    let got = got.trim();
    let inner = |prefix: &str, close: char| {
        got.strip_prefix(prefix)
            .and_then(|r| r.strip_suffix(close))
            .map(str::to_string)
    };
    if let Some(x) = inner("floating point `", '`') {
        return match x.parse::<f64>() {
            Ok(v) => format!("a number ({})", Short(v)),
            Err(_) => format!("a number ({x})"),
        };
    }
    if let Some(x) = inner("integer `", '`') {
        return format!("an integer ({x})");
    }
    if let Some(x) = inner("boolean `", '`') {
        return format!("a boolean ({x})");
    }
    if let Some(x) = inner("character `", '`') {
        return format!("a string (\"{x}\")");
    }
    if got.starts_with("string \"") {
        return format!("a string ({})", shorten(&got["string ".len()..], 60));
    }
    match got {
        "sequence" => "an array".into(),
        "map" => "a table".into(),
        "unit value" => "an empty value".into(),
        "unit variant" | "enum" | "newtype variant" | "tuple variant" | "struct variant" => {
            "a choice".into()
        }
        "Option value" => "an optional value".into(),
        other => other.into(),
    }
}

/// serde's list of choices (`expected one of `a`, `b``, `expected `a` or `b``) with
/// the choices as the TOML strings the user writes.
fn quoted_choices(tail: &str) -> String {
    let mut out = String::with_capacity(tail.len());
    for (i, piece) in tail.split('`').enumerate() {
        if i % 2 == 1 {
            out.push('"');
            out.push_str(piece);
            out.push('"');
        } else {
            out.push_str(piece);
        }
    }
    match out.as_str() {
        "there are no variants" => "there are no choices".into(),
        _ => out,
    }
}

/// The forms an untagged value of the study file takes.
fn untagged_forms(name: &str) -> String {
    match name {
        "ReferenceSpec" => "must be the paper's notation as a string (\"±0.7i, 0\") or an array of [real, imaginary] pairs ([[0.0, 0.7], [0.0, -0.7]])".into(),
        _ => "has none of the accepted forms (see studies/README.md)".into(),
    }
}

/// `text` cut to `max` characters (an ellipsis marks the cut).
fn shorten(text: &str, max: usize) -> String {
    if text.chars().count() <= max {
        text.to_string()
    } else {
        let head: String = text.chars().take(max).collect();
        format!("{head}…")
    }
}

/// Rejects NaN and ±inf anywhere in the document (TOML allows `nan` and `inf`).
pub(super) fn check_finite(v: &Value, path: &str) -> Result<(), StudyError> {
    match v {
        Value::Float(x) if !x.is_finite() => Err(StudyError::Invalid {
            field: path.into(),
            rule: format!("numbers must be finite, got {}", Short(*x)),
        }),
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                check_finite(x, &format!("{path}[{i}]"))?;
            }
            Ok(())
        }
        Value::Table(t) => {
            for (k, x) in t {
                check_finite(x, &join(path, k))?;
            }
            Ok(())
        }
        _ => Ok(()),
    }
}

pub(super) fn merge(base: &toml::Table, over: &toml::Table) -> toml::Table {
    let mut out = base.clone();
    for (k, v) in over {
        match (out.get(k), v) {
            // a tagged table (`kind = ...`) whose kind changes is replaced, not merged
            (Some(Value::Table(b)), Value::Table(o))
                if o.get("kind").is_none() || o.get("kind") == b.get("kind") =>
            {
                let m = merge(b, o);
                out.insert(k.clone(), Value::Table(m));
            }
            _ => {
                out.insert(k.clone(), v.clone());
            }
        }
    }
    out
}

/// How far a dotted path (`blade.section.chord`, `joints[1].kind`) exists in a table:
/// `true` if the value, or a non-table value on the way (which replaces the
/// subtree on merge), is present.
pub(super) fn has_path(t: &toml::Table, rel: &str) -> bool {
    let mut cur = t;
    let parts: Vec<&str> = rel.split('.').collect();
    for (i, p) in parts.iter().enumerate() {
        let key = p.split('[').next().unwrap_or(p);
        match cur.get(key) {
            None => return false,
            Some(Value::Table(next)) if i + 1 < parts.len() => cur = next,
            Some(_) => return true,
        }
    }
    true
}

pub(super) fn parent(rel: &str) -> &str {
    rel.rsplit_once('.').map(|(p, _)| p).unwrap_or("")
}

/// Where a case's merged model came from, to name fields where they are written.
pub(super) struct Origin<'a> {
    pub(super) index: usize,
    pub(super) over: Option<&'a toml::Table>,
    pub(super) shared: &'a toml::Table,
    pub(super) sweep: Option<(SweepParameter, f64)>,
}

impl Origin<'_> {
    pub(super) fn field(&self, rel: &str) -> String {
        let case = format!("case[{}].model", self.index);
        if let Some((p, _)) = self.sweep {
            if rel == p.target() {
                return "sweep".into();
            }
        }
        if rel.is_empty() {
            return match self.over {
                Some(_) => case,
                None => "model".into(),
            };
        }
        match self.over {
            Some(o) if has_path(o, rel) => join(&case, rel),
            Some(o)
                if !has_path(self.shared, rel)
                    && !parent(rel).is_empty()
                    && has_path(o, parent(rel))
                    && !has_path(self.shared, parent(rel)) =>
            {
                join(&case, rel)
            }
            _ => join("model", rel),
        }
    }
    pub(super) fn error(&self, e: FieldError) -> StudyError {
        let rule = match self.sweep {
            Some((p, v)) => format!("{} (at sweep {} = {})", e.rule, p.label(), Short(v)),
            None => e.rule,
        };
        StudyError::Invalid {
            field: self.field(&e.rel),
            rule,
        }
    }
}

pub(super) fn finite_vec(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(s: &str) -> toml::Table {
        toml::from_str(s).unwrap()
    }

    /// Every kind of serde message, exactly, in the study file's terms.
    #[test]
    fn serde_wording_in_the_users_terms() {
        let huge = format!(
            "invalid type: floating point `1{}.0`, expected a string",
            "0".repeat(300)
        );
        let cases = [
            (huge.as_str(), "must be a string, got a number (1e300)"),
            (
                "invalid type: boolean `true`, expected struct BodySpec",
                "must be a table, got a boolean (true)",
            ),
            (
                "invalid type: floating point `10.5`, expected usize",
                "must be a whole number ≥ 0, got a number (10.5)",
            ),
            (
                "invalid value: integer `-1`, expected usize",
                "must be a whole number ≥ 0, got an integer (-1)",
            ),
            (
                "invalid type: sequence, expected usize",
                "must be a whole number ≥ 0, got an array",
            ),
            (
                "invalid type: map, expected f64",
                "must be a number, got a table",
            ),
            (
                "invalid type: string \"Ri\", expected a sequence",
                "must be an array, got a string (\"Ri\")",
            ),
            (
                "invalid type: string \"x\", expected a map",
                "must be a table, got a string (\"x\")",
            ),
            (
                "invalid type: integer `5`, expected a boolean",
                "must be true or false, got an integer (5)",
            ),
            (
                "invalid type: string \"a, expected b\", expected f64",
                "must be a number, got a string (\"a, expected b\")",
            ),
            (
                "invalid type: unit variant, expected variant identifier",
                "must be a string naming one of the choices, got a choice",
            ),
            (
                "invalid length 2, expected an array of length 3",
                "must be an array of length 3, got an array of 2 values",
            ),
            (
                "invalid length 1, expected struct Tolerance with 2 elements",
                "must be a table, got an array of 1 value",
            ),
            (
                "unknown variant `Rx`, expected one of `Kg`, `Ki`, `Ri`",
                "unknown choice \"Rx\"; expected one of \"Kg\", \"Ki\", \"Ri\"",
            ),
            (
                "unknown variant `ellipse`, expected `rectangle` or `explicit`",
                "unknown choice \"ellipse\"; expected \"rectangle\" or \"explicit\"",
            ),
            (
                "unknown variant `a`, there are no variants",
                "unknown choice \"a\"; there are no choices",
            ),
            ("duplicate field `mass`", "`mass` is given twice"),
            (
                "invalid type: integer `7`, expected internally tagged enum SectionSpec",
                "must be a table with its `kind`, got an integer (7)",
            ),
            (
                "data did not match any variant of untagged enum ReferenceSpec",
                "must be the paper's notation as a string (\"±0.7i, 0\") or an array of [real, imaginary] pairs ([[0.0, 0.7], [0.0, -0.7]])",
            ),
            (
                "data did not match any variant of untagged enum Other",
                "has none of the accepted forms (see studies/README.md)",
            ),
            (
                "invalid type: unit variant, expected string only",
                "must be a string naming one of the choices, got a value that is not a string",
            ),
            (
                "expected table, found integer",
                "must be a table, got an integer",
            ),
            ("expected spam, found eggs", "expected spam, found eggs"),
            ("something else", "something else"),
        ];
        for (raw, plain) in cases {
            assert_eq!(plain_serde(raw), plain, "{raw}");
        }
        // the user's part is cut, the list of choices is not
        let choices: Vec<String> = (0..30).map(|k| format!("`choice-{k}`")).collect();
        let raw = format!(
            "unknown variant `{}`, expected one of {}",
            "z".repeat(300),
            choices.join(", ")
        );
        let e = <toml::de::Error as serde::de::Error>::custom(&raw);
        let rule = serde_error(&e).rule;
        assert!(
            rule.starts_with(&format!(
                "unknown choice \"{}…\"; expected one of \"choice-0\"",
                "z".repeat(60)
            )),
            "{rule}"
        );
        assert!(rule.ends_with("\"choice-28\", \"choice-29\""), "{rule}");
        let long = format!("invalid type: string \"{}\", expected f64", "y".repeat(500));
        assert_eq!(
            plain_serde(&long),
            format!("must be a number, got a string (\"{}…)", "y".repeat(59))
        );
    }

    /// The messages as a study file gives them (the real serde/TOML texts): the
    /// raw wording never reaches the user.
    #[test]
    fn real_deserialization_errors_read_in_toml_terms() {
        #[derive(Debug, serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        #[allow(dead_code)]
        struct S {
            n: usize,
            v: [f64; 3],
            list: Vec<String>,
            #[serde(default)]
            kind: Option<K>,
        }
        #[derive(Debug, serde::Deserialize)]
        #[serde(rename_all = "kebab-case")]
        enum K {
            XAxis,
            Locked,
        }
        let err = |text: &str| {
            let v: toml::Value = toml::from_str(text).unwrap();
            let e = v.try_into::<S>().unwrap_err();
            let f = serde_error(&e);
            format!("{}: {}", f.rel, f.rule)
        };
        let ok = "v = [1.0, 2.0, 3.0]\nlist = []\n";
        assert_eq!(
            err(&format!("n = [4]\n{ok}")),
            "n: must be a whole number ≥ 0, got an array"
        );
        assert_eq!(
            err(&format!("n = -2\n{ok}")),
            "n: must be a whole number ≥ 0, got an integer (-2)"
        );
        assert_eq!(
            err("n = 1\nv = [1.0, 2.0]\nlist = []\n"),
            "v: must be an array of length 3, got an array of 2 values"
        );
        assert_eq!(
            err("n = 1\nv = [1.0, 2.0, 3.0]\nlist = \"a\"\n"),
            "list: must be an array, got a string (\"a\")"
        );
        assert_eq!(
            err(&format!("n = 1\n{ok}kind = \"y-axis\"\n")),
            "kind: unknown choice \"y-axis\"; expected \"x-axis\" or \"locked\""
        );
        assert_eq!(
            err(&format!("n = 1\n{ok}kind = 3\n")),
            "kind: must be a string naming one of the choices, got a value that is not a string"
        );
        assert_eq!(
            err("v = [1.0, 2.0, 3.0]\nlist = []\n"),
            "n: required field is missing"
        );
    }

    #[test]
    fn merge_replaces_a_tagged_table_whose_kind_changes() {
        let base = table("loads = { kind = \"follower\", out_of_plane = 1.0 }\nblade = { length = 6.0, elements = 2 }");
        let over = table(
            "loads = { kind = \"constant-direction\", axial = 2.0 }\nblade = { elements = 4 }",
        );
        let m = merge(&base, &over);
        let loads = m["loads"].as_table().unwrap();
        assert!(loads.get("out_of_plane").is_none());
        assert_eq!(loads["axial"].as_float(), Some(2.0));
        let blade = m["blade"].as_table().unwrap();
        assert_eq!(blade["length"].as_float(), Some(6.0));
        assert_eq!(blade["elements"].as_integer(), Some(4));
    }

    #[test]
    fn paths_are_found_through_tables_and_arrays() {
        let t = table("blade = { section = { chord = 1.0 } }\ninertia = [1.0, 2.0]\nhub = 3");
        assert!(has_path(&t, "blade.section.chord"));
        assert!(!has_path(&t, "blade.section.thickness"));
        assert!(has_path(&t, "inertia[1]"));
        assert!(
            has_path(&t, "hub.mass"),
            "a non-table value replaces the subtree"
        );
        assert!(!has_path(&t, "bearing.mass"));
    }
}
