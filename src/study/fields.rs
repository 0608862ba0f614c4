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
    FieldError {
        rel: keys,
        rule: shorten_lines(&plain_serde(&msg)),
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

/// serde's wording in the user's terms: Rust type names as TOML kinds, and a float
/// that serde spells out in full (`1e300` as 301 digits) in short notation.
fn plain_serde(msg: &str) -> String {
    let mut out = msg.to_string();
    if let Some(start) = out.find("floating point `") {
        let from = start + "floating point `".len();
        if let Some(len) = out[from..].find('`') {
            if let Ok(x) = out[from..from + len].parse::<f64>() {
                out.replace_range(start..from + len + 1, &format!("number {}", Short(x)));
            }
        }
    }
    for (rust, toml) in [
        ("expected usize", "expected a whole number ≥ 0"),
        ("expected u64", "expected a whole number ≥ 0"),
        ("expected f64", "expected a number"),
        ("expected string only", "expected a string"),
        (
            "expected variant identifier",
            "expected a string naming one of the choices",
        ),
        (
            "invalid type: unit variant",
            "invalid type: a value without a name",
        ),
    ] {
        out = out.replace(rust, toml);
    }
    if let Some(i) = out.find("expected struct ") {
        out.replace_range(i.., "expected a table");
    }
    out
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

    #[test]
    fn serde_wording_in_the_users_terms() {
        let huge = format!(
            "invalid type: floating point `1{}.0`, expected a string",
            "0".repeat(300)
        );
        assert_eq!(
            plain_serde(&huge),
            "invalid type: number 1e300, expected a string"
        );
        assert_eq!(
            plain_serde("invalid type: boolean `true`, expected struct BodySpec"),
            "invalid type: boolean `true`, expected a table"
        );
        assert_eq!(
            plain_serde("invalid type: floating point `10.0`, expected usize"),
            "invalid type: number 10, expected a whole number ≥ 0"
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
