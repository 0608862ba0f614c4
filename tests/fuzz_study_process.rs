//! Process-level fuzz test of the `study` binary (issue 13): mutated study files are
//! run as a user would, under `ulimit -v 4000000` and a timeout, and every run must
//! end with a documented exit status (0, 1 or 2) and, for 1 and 2, a message — never
//! a panic (101), an abort (134, e.g. a stack overflow or a failed allocation), a
//! kill (137) or a timeout (124). In-process fuzzing (`fuzz_study_input.rs`) cannot
//! see aborts; this test can.
//!
//! Mutation kinds (the ones that found issue 13's defects): delete a line, extreme
//! numbers (0, −1, ±1e300, 1e-300, 2^63 − 1, 2^62 − 2, 1e6), wrong types (a number
//! for a string, a string for a number, a table for a number), duplicated tables
//! (a `[section]` or `[[case]]` block repeated), swapped keys (the keys of two
//! `key = value` lines exchanged). A message in serde's raw wording (`invalid type:`,
//! `unknown variant`, Rust type names) fails the test too. Seeded and deterministic; `FUZZ_PROC_RUNS`
//! (default 40) and `FUZZ_PROC_SEED` set the number of runs and the seed. Run by
//! `.ci/run` (`-- --ignored`); a few seconds per hundred runs on small models.

use std::path::PathBuf;
use std::process::Command;

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const EXTREME: &[&str] = &[
    "0",
    "-1",
    "1e300",
    "-1e300",
    "1e-300",
    "9223372036854775807",
    "4611686018427387902",
    "1e6",
    "0.0",
];

const WRONG: &[&str] = &["\"text\"", "7", "{ a = 1 }", "[1, 2]", "true"];

/// serde's own wording, which `src/study/fields.rs` translates into the study
/// file's terms: none of it may reach the user.
const RAW_SERDE: &[&str] = &[
    "invalid type:",
    "invalid value:",
    "invalid length",
    "unknown variant",
    "expected a sequence",
    "expected a map",
    "expected usize",
    "expected f64",
    "expected struct",
    "untagged enum",
    "tagged enum",
    "string only",
    "unit variant",
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Small study files to mutate (seconds per run at most).
fn corpus() -> Vec<String> {
    [
        "studies/table1_rigid_body.toml",
        "studies/table3_rigid_rotor.toml",
        "studies/examples/rotor_4_blades.toml",
        "tests/repros/reliability/stackoverflow_rigid_sweep1000.toml",
        "tests/repros/reliability/concurrent_A.toml",
        "tests/repros/reliability/export_filename_too_long.toml",
    ]
    .iter()
    .map(|f| std::fs::read_to_string(root().join(f)).unwrap())
    .collect()
}

/// `key = value` lines: (line index, key end, value start).
fn assignments(lines: &[String]) -> Vec<(usize, usize, usize)> {
    lines
        .iter()
        .enumerate()
        .filter_map(|(i, l)| {
            let t = l.trim_start();
            if t.starts_with('#') || t.starts_with('[') {
                return None;
            }
            let eq = l.find('=')?;
            let key_end = l[..eq].trim_end().len();
            let val = eq + 1 + (l[eq + 1..].len() - l[eq + 1..].trim_start().len());
            (key_end > 0).then_some((i, key_end, val))
        })
        .collect()
}

/// One mutation of `text`; returns the text and the kind.
fn mutate(text: &str, rng: &mut Rng) -> (String, &'static str) {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let kv = assignments(&lines);
    let kind = rng.below(5);
    let name = match kind {
        0 => {
            let k = rng.below(lines.len());
            lines.remove(k);
            "delete a line"
        }
        1 | 2 if !kv.is_empty() => {
            let (i, _, v) = kv[rng.below(kv.len())];
            // the first number of the value, or the whole value
            let rest = lines[i][v..].to_string();
            let start = rest.find(|c: char| c.is_ascii_digit() || c == '-');
            let replacement = if kind == 1 {
                EXTREME[rng.below(EXTREME.len())]
            } else {
                WRONG[rng.below(WRONG.len())]
            };
            let new_rest = match (kind, start) {
                (1, Some(s)) => {
                    let e = rest[s..]
                        .find(|c: char| !(c.is_ascii_alphanumeric() || ".-+_".contains(c)))
                        .map_or(rest.len(), |e| s + e);
                    format!("{}{}{}", &rest[..s], replacement, &rest[e..])
                }
                _ => replacement.to_string(),
            };
            lines[i] = format!("{}{}", &lines[i][..v], new_rest);
            if kind == 1 {
                "extreme number"
            } else {
                "wrong type"
            }
        }
        3 => {
            let heads: Vec<usize> = (0..lines.len())
                .filter(|&i| lines[i].trim_start().starts_with('['))
                .collect();
            if heads.is_empty() {
                return (lines.join("\n"), "none");
            }
            let h = heads[rng.below(heads.len())];
            let end = (h + 1..lines.len())
                .find(|&i| lines[i].trim_start().starts_with('['))
                .unwrap_or(lines.len());
            let block: Vec<String> = lines[h..end].to_vec();
            lines.splice(end..end, block);
            "duplicated table"
        }
        _ if kv.len() >= 2 => {
            let (a, ka, _) = kv[rng.below(kv.len())];
            let (b, kb, _) = kv[rng.below(kv.len())];
            let (key_a, key_b) = (lines[a][..ka].to_string(), lines[b][..kb].to_string());
            lines[a] = format!("{key_b}{}", &lines[a][ka..]);
            lines[b] = format!("{key_a}{}", &lines[b][kb..]);
            "swapped keys"
        }
        _ => "none",
    };
    (lines.join("\n") + "\n", name)
}

#[test]
#[ignore = "spawns the binary many times; run by .ci/run with -- --ignored"]
fn mutated_study_files_end_with_a_documented_exit_status() {
    let runs: usize = std::env::var("FUZZ_PROC_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(40);
    let seed: u64 = std::env::var("FUZZ_PROC_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x5EED_0013);
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fuzz_study_process");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let corpus = corpus();
    let mut rng = Rng(seed);
    let mut counts = [0usize; 3];
    let mut kinds = std::collections::BTreeMap::new();
    for k in 0..runs {
        let base = &corpus[rng.below(corpus.len())];
        let (mut text, mut kind) = mutate(base, &mut rng);
        if rng.below(3) == 0 {
            let (t, k2) = mutate(&text, &mut rng);
            text = t;
            kind = if k2 == "none" { kind } else { k2 };
        }
        *kinds.entry(kind).or_insert(0usize) += 1;
        let f = dir.join(format!("m{k:04}.toml"));
        std::fs::write(&f, &text).unwrap();
        let out = dir.join(format!("out{k:04}"));
        let o = Command::new("sh")
            .arg("-c")
            .arg("ulimit -v 4000000; exec timeout 60 \"$0\" \"$@\"")
            .arg(env!("CARGO_BIN_EXE_study"))
            .args([
                f.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
                "--threads",
                "2",
            ])
            .current_dir(&dir)
            .output()
            .unwrap();
        let code = o.status.code().unwrap_or(-1);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            matches!(code, 0..=2) && !err.contains("panicked"),
            "{kind}: exit {code} on {}:\n{text}\n--- stderr:\n{err}",
            f.display()
        );
        if code > 0 {
            assert!(
                err.contains("error") || err.contains("failed"),
                "exit {code} without a message on {}",
                f.display()
            );
        }
        if let Some(raw) = RAW_SERDE.iter().find(|r| err.contains(*r)) {
            panic!(
                "{kind}: serde's raw wording `{raw}` reached the user on {}:\n{err}",
                f.display()
            );
        }
        counts[code as usize] += 1;
        let _ = std::fs::remove_dir_all(&out);
    }
    eprintln!(
        "fuzz (process): {runs} mutated files: {} exit 0, {} exit 1, {} exit 2; kinds {kinds:?}",
        counts[0], counts[1], counts[2]
    );
    assert!(
        counts[1] > 0,
        "no mutation was ever rejected: the mutations are too weak"
    );
}
