//! The "value  Keyword  - description" text format shared by ElastoDyn and BModes
//! input files: a tokenizer, a keyword index over a range of lines, typed getters that
//! return the value with its line, and the numeric tables of both formats.

use super::ImportError;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Largest deck file read [bytes] (the IEA-22 windIO file is 0.7 MB).
pub(crate) const MAX_DECK_BYTES: u64 = 64 << 20;

/// Reads a deck file: a regular file of at most [`MAX_DECK_BYTES`] (devices, pipes
/// and directories are refused before anything is read; at most the cap + 1 bytes are
/// ever read).
pub(crate) fn read_bytes(path: &Path) -> Result<Vec<u8>, ImportError> {
    use std::io::Read;
    let io = |source| ImportError::Io {
        file: path.to_path_buf(),
        source,
    };
    let refuse = |why: String| io(std::io::Error::new(std::io::ErrorKind::InvalidInput, why));
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(refuse(
            "not a regular file (a directory, device or pipe)".into(),
        ));
    }
    let too_large = || {
        refuse(format!(
            "larger than {MAX_DECK_BYTES} bytes, the largest deck read"
        ))
    };
    if meta.len() > MAX_DECK_BYTES {
        return Err(too_large());
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    std::fs::File::open(path)
        .map_err(io)?
        .take(MAX_DECK_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_DECK_BYTES {
        return Err(too_large());
    }
    Ok(bytes)
}

/// A text input file held as lines.
pub(crate) struct TextFile {
    pub path: PathBuf,
    pub lines: Vec<String>,
}

impl TextFile {
    /// Reads `path`; bytes that are not UTF-8 (Latin-1 comments) are replaced.
    pub fn read(path: &Path) -> Result<Self, ImportError> {
        let bytes = read_bytes(path)?;
        let text = String::from_utf8_lossy(&bytes);
        Ok(Self {
            path: path.to_path_buf(),
            lines: text.lines().map(str::to_owned).collect(),
        })
    }

    /// 0-based index of the first line at or after `from` that contains `needle`
    /// (case-insensitive).
    pub fn find(&self, from: usize, needle: &str) -> Option<usize> {
        let n = needle.to_ascii_lowercase();
        (from..self.lines.len()).find(|&i| self.lines[i].to_ascii_lowercase().contains(&n))
    }
}

/// A token of a line: its text and whether it was quoted.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Token {
    pub text: String,
    pub quoted: bool,
}

/// Splits a line at whitespace and commas; `'…'` and `"…"` are one token each.
pub(crate) fn tokens(line: &str) -> Vec<Token> {
    let mut out = Vec::new();
    let mut chars = line.chars().peekable();
    while let Some(&c) = chars.peek() {
        if c.is_whitespace() || c == ',' {
            chars.next();
        } else if c == '"' || c == '\'' {
            chars.next();
            let text: String = chars.by_ref().take_while(|&d| d != c).collect();
            out.push(Token { text, quoted: true });
        } else {
            let mut text = String::new();
            while let Some(&d) = chars.peek() {
                if d.is_whitespace() || d == ',' {
                    break;
                }
                text.push(d);
                chars.next();
            }
            out.push(Token {
                text,
                quoted: false,
            });
        }
    }
    out
}

/// Parses a Fortran-style real (`1.5`, `2E+10`, `3.0D-2`).
pub(crate) fn parse_real(s: &str) -> Option<f64> {
    let t = s.replace(['d', 'D'], "e");
    let v: f64 = t.parse().ok()?;
    // "inf", "nan" parse in Rust but are no numbers of these formats.
    (v.is_finite() && t.chars().any(|c| c.is_ascii_digit())).then_some(v)
}

fn parse_bool(s: &str) -> Option<bool> {
    match s.to_ascii_lowercase().as_str() {
        "true" | "t" | ".true." => Some(true),
        "false" | "f" | ".false." => Some(false),
        _ => None,
    }
}

fn value_like(t: &Token) -> bool {
    t.quoted || parse_real(&t.text).is_some() || parse_bool(&t.text).is_some()
}

fn keyword_like(t: &Token) -> bool {
    !t.quoted
        && t.text
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic())
        && t.text
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_()".contains(c) || c == ':')
        && parse_bool(&t.text).is_none()
}

/// Canonical keyword: lower case, a trailing ':' dropped, `X(1)` written `x1`.
pub(crate) fn canonical(key: &str) -> String {
    key.trim_end_matches(':')
        .to_ascii_lowercase()
        .replace(['(', ')'], "")
}

/// One `value  Keyword` entry.
#[derive(Clone, Debug)]
pub(crate) struct Entry {
    /// 1-based line number.
    pub line: usize,
    /// The keyword as written.
    pub key: String,
    pub values: Vec<Token>,
}

/// All `value  Keyword` entries of a range of lines, by canonical keyword.
pub(crate) struct Keywords<'a> {
    pub file: &'a TextFile,
    entries: HashMap<String, Vec<Entry>>,
}

impl<'a> Keywords<'a> {
    /// Indexes lines `range` (0-based, half-open). A line is an entry when it starts
    /// with one or more value tokens (numbers, booleans, quoted strings) followed by a
    /// keyword; other lines (titles, section rules, table rows, OutList) are skipped.
    pub fn scan(file: &'a TextFile, range: std::ops::Range<usize>) -> Self {
        let mut entries: HashMap<String, Vec<Entry>> = HashMap::new();
        for i in range {
            let toks = tokens(&file.lines[i]);
            let Some(mut k) = toks.iter().position(|t| !value_like(t)) else {
                continue;
            };
            // `value Keyword - text` (ElastoDyn) or `value keyword: text` (BModes), also
            // with a value that is no number (so that the getter can name it); titles
            // and section rules have neither a `-` after word 2 nor a word 2 ending in `:`.
            let bad_value = k == 0
                && toks.len() >= 2
                && !toks[0].quoted
                && keyword_like(&toks[1])
                && (toks[1].text.ends_with(':') || toks.get(2).is_none_or(|t| t.text == "-"));
            if bad_value {
                k = 1;
            }
            if k == 0 || !keyword_like(&toks[k]) {
                continue;
            }
            entries
                .entry(canonical(&toks[k].text))
                .or_default()
                .push(Entry {
                    line: i + 1,
                    key: toks[k].text.trim_end_matches(':').to_string(),
                    values: toks[..k].to_vec(),
                });
        }
        Self { file, entries }
    }

    /// The entry of `key` (any of `aliases`, canonical spelling); `Ok(None)` when absent,
    /// an error when given twice.
    pub fn entry(&self, aliases: &[&str]) -> Result<Option<&Entry>, ImportError> {
        let mut found: Option<&Entry> = None;
        let mut keys: Vec<String> = aliases.iter().map(|a| canonical(a)).collect();
        keys.sort();
        keys.dedup();
        for k in &keys {
            if let Some(list) = self.entries.get(k) {
                for e in list {
                    if let Some(first) = found {
                        return Err(ImportError::Duplicate {
                            file: self.file.path.clone(),
                            line: e.line.max(first.line),
                            field: e.key.clone(),
                            first_line: e.line.min(first.line),
                        });
                    }
                    found = Some(e);
                }
            }
        }
        Ok(found)
    }

    fn required(&self, aliases: &[&str]) -> Result<&Entry, ImportError> {
        self.entry(aliases)?.ok_or_else(|| ImportError::Missing {
            file: self.file.path.clone(),
            field: aliases[0].to_string(),
            hint: String::new(),
        })
    }

    fn single<'e>(&self, e: &'e Entry) -> Result<&'e Token, ImportError> {
        match e.values.as_slice() {
            [t] => Ok(t),
            v => Err(ImportError::Count {
                file: self.file.path.clone(),
                line: e.line,
                field: e.key.clone(),
                expected: "one value".into(),
                found: format!("{} values", v.len()),
            }),
        }
    }

    fn parse_err(&self, e: &Entry, value: &str, expected: &str) -> ImportError {
        ImportError::Parse {
            file: self.file.path.clone(),
            line: e.line,
            field: e.key.clone(),
            value: value.to_string(),
            expected: expected.to_string(),
        }
    }

    /// A real value and its entry.
    pub fn real(&self, aliases: &[&str]) -> Result<(f64, &Entry), ImportError> {
        let e = self.required(aliases)?;
        let t = self.single(e)?;
        let v = parse_real(&t.text)
            .filter(|_| !t.quoted)
            .ok_or_else(|| self.parse_err(e, &t.text, "a number"))?;
        Ok((v, e))
    }

    /// A real value that must satisfy `ok` (the rule is named in the error).
    pub fn real_checked(
        &self,
        aliases: &[&str],
        ok: impl Fn(f64) -> bool,
        rule: &str,
    ) -> Result<f64, ImportError> {
        let (v, e) = self.real(aliases)?;
        if ok(v) {
            Ok(v)
        } else {
            Err(self.out_of_range(e, &format!("{v}"), rule))
        }
    }

    /// A non-negative integer value.
    pub fn count(&self, aliases: &[&str]) -> Result<(usize, &Entry), ImportError> {
        let e = self.required(aliases)?;
        let t = self.single(e)?;
        let v = t
            .text
            .parse::<usize>()
            .ok()
            .filter(|_| !t.quoted)
            .ok_or_else(|| self.parse_err(e, &t.text, "a non-negative integer"))?;
        Ok((v, e))
    }

    /// A boolean value (`True`/`False`/`T`/`F`), `None` when absent.
    pub fn flag(&self, aliases: &[&str]) -> Result<Option<bool>, ImportError> {
        let Some(e) = self.entry(aliases)? else {
            return Ok(None);
        };
        let t = self.single(e)?;
        parse_bool(&t.text)
            .filter(|_| !t.quoted)
            .map(Some)
            .ok_or_else(|| self.parse_err(e, &t.text, "True or False"))
    }

    /// A quoted string value.
    pub fn string(&self, aliases: &[&str]) -> Result<(String, &Entry), ImportError> {
        let e = self.required(aliases)?;
        let t = self.single(e)?;
        if !t.quoted {
            return Err(self.parse_err(e, &t.text, "a quoted file name"));
        }
        Ok((t.text.clone(), e))
    }

    pub fn out_of_range(&self, e: &Entry, value: &str, rule: &str) -> ImportError {
        ImportError::OutOfRange {
            file: self.file.path.clone(),
            line: e.line,
            field: e.key.clone(),
            value: value.to_string(),
            rule: rule.to_string(),
        }
    }
}

/// A numeric table: column names, units (as written) and rows, each row with its line.
pub(crate) struct Table {
    pub names: Vec<String>,
    pub units: Vec<String>,
    pub rows: Vec<(usize, Vec<f64>)>,
}

impl Table {
    /// Reads the table whose column-name line is `header` (0-based), the unit line
    /// right after it, then `n` rows of numbers (blank lines skipped). `count_field`
    /// names the keyword that gave `n`, for errors.
    pub fn read(
        file: &TextFile,
        header: usize,
        n: usize,
        count_field: &str,
    ) -> Result<Table, ImportError> {
        let names: Vec<String> = tokens(&file.lines[header])
            .into_iter()
            .map(|t| t.text)
            .collect();
        let unit_line = header + 1;
        let units: Vec<String> = file
            .lines
            .get(unit_line)
            .map(|l| tokens(l).into_iter().map(|t| t.text).collect())
            .unwrap_or_default();
        if units.len() != names.len() {
            return Err(ImportError::Count {
                file: file.path.clone(),
                line: unit_line + 1,
                field: "units".into(),
                expected: format!("{} units, one per column", names.len()),
                found: format!("{}", units.len()),
            });
        }
        let mut rows = Vec::with_capacity(n);
        let mut i = unit_line + 1;
        while rows.len() < n {
            let Some(line) = file.lines.get(i) else {
                return Err(ImportError::Count {
                    file: file.path.clone(),
                    line: i,
                    field: count_field.into(),
                    expected: format!("{n} table rows"),
                    found: format!("{} before the end of the file", rows.len()),
                });
            };
            let toks = tokens(line);
            i += 1;
            if toks.is_empty() {
                continue;
            }
            let mut row = Vec::with_capacity(names.len());
            for (k, t) in toks.iter().enumerate() {
                let Some(v) = parse_real(&t.text) else {
                    if k == 0 {
                        // A non-numeric line where a row was due: the table ended early.
                        return Err(ImportError::Count {
                            file: file.path.clone(),
                            line: i,
                            field: count_field.into(),
                            expected: format!("{n} table rows"),
                            found: format!("{} rows, then {:?}", rows.len(), line.trim()),
                        });
                    }
                    return Err(ImportError::Parse {
                        file: file.path.clone(),
                        line: i,
                        field: names
                            .get(k)
                            .cloned()
                            .unwrap_or_else(|| format!("column {}", k + 1)),
                        value: t.text.clone(),
                        expected: "a number".into(),
                    });
                };
                row.push(v);
            }
            if row.len() != names.len() {
                return Err(ImportError::Count {
                    file: file.path.clone(),
                    line: i,
                    field: format!("table row {}", rows.len() + 1),
                    expected: format!("{} values ({})", names.len(), names.join(" ")),
                    found: format!("{}", row.len()),
                });
            }
            rows.push((i, row));
        }
        Ok(Table { names, units, rows })
    }

    /// Index of the column named `name` (case-insensitive).
    pub fn column(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n.eq_ignore_ascii_case(name))
    }
}

/// A unit as written, reduced for comparison: lower case without spaces, `-`, `*`, `.`.
pub(crate) fn unit_key(u: &str) -> String {
    u.to_ascii_lowercase()
        .chars()
        .filter(|c| !" -*.·".contains(*c))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_keep_quotes_and_split_commas() {
        let t = tokens(r#"  "a b.dat"  BldFile(1) - name"#);
        assert_eq!(t[0].text, "a b.dat");
        assert!(t[0].quoted);
        assert_eq!(t[1].text, "BldFile(1)");
        let t = tokens("10,  19,  28    TwrGagNd");
        assert_eq!(t.len(), 4);
    }

    #[test]
    fn fortran_reals() {
        assert_eq!(parse_real("1.5D+01"), Some(15.0));
        assert_eq!(parse_real("-2.5"), Some(-2.5));
        assert_eq!(parse_real("inf"), None);
        assert_eq!(parse_real("NaN"), None);
        assert_eq!(parse_real("DEFAULT"), None);
    }

    #[test]
    fn canonical_keys() {
        assert_eq!(canonical("PreCone(1)"), "precone1");
        assert_eq!(canonical("rot_rpm:"), "rot_rpm");
        assert_eq!(canonical("BldFile1"), canonical("BldFile(1)"));
    }
}
