//! Property test (issue 7): no input makes the study parser or the pipeline panic.
//!
//! Seeded random bytes, random TOML-like token soup, and mutated valid study files
//! (lines deleted, duplicated, swapped or truncated; numbers perturbed to 0, negative,
//! huge, tiny, NaN or inf; strings swapped; random bytes inserted) are fed to
//! `StudySpec::parse`; every input that parses and is small enough is run through the
//! whole pipeline (operating point, linearization, MBC, eigensolver, mode
//! classification, pencil export). Each call is wrapped in `catch_unwind`; the test
//! fails with the offending input if any panics. Deterministic (fixed seeds) and
//! bounded in time (a few seconds).

use rotorfrm::analysis::AnalysisOptions;
use rotorfrm::run::{run_point, PointOutputs};
use rotorfrm::study::description::{ModelSpec, StudySpec};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::time::{Duration, Instant};

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn pick<'a, T>(&mut self, v: &'a [T]) -> &'a T {
        &v[self.below(v.len())]
    }
}

/// A small flexible rotor with every optional feature, cheap to run.
const SMALL: &str = r#"
title = "fuzz base"
description = "small rotor"
kg_length = "reference"
tolerance = { zero = 1e-3, relative = 1e-2 }

[solver]
newton_max_iterations = 30
mbc = true

[sweep]
parameter = "speed"
from = 0.0
to = 2.0
count = 2

[model]
kind = "rotor"
blades = 3
hub = { mass = 629.0, inertia = [1.0, 1.0, 1.0] }
bearing = { mass = 2222.0 }
bearing_radius = 0.2
root = "x-axis"
speed = 0.0
blade = { length = 6.0, elements = 2, section = { kind = "rectangle", chord = 0.6, thickness = 0.2 }, material = { young = 2.1e11, poisson = 0.3, density = 7800.0 } }
loads = { kind = "follower", direction = [0.0, 0.2, 1.0], per_node = [1000.0, 2000.0, 3000.0] }
joints = [{ name = "tip stay", body = "blade-tip", to = "bearing", kind = "spherical", offset = [0.0, 0.0, 0.0] }]

[[case]]
subcase = "a"
include = ["Kg", "Ki", "Ri", "Kc"]
reference = [[0.0, 0.0], [0.0, 0.0]]

[[case]]
subcase = "b"
model = { root = "three-axes", loads = { kind = "constant-direction", axial = 5000.0 } }
include = ["Ri", "Kf"]
listed = 2
"#;

const RIGID: &str = r#"
title = "fuzz body"
[model]
kind = "rigid-body"
mass = 1.3
inertia = [5.7, 3.3, 1.9]
spin = [3.0, 0.0, 0.0]
freedom = "free"
[[case]]
subcase = "a"
include = ["Ri"]
paper = "±3.79i"
"#;

fn corpus() -> Vec<String> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("studies");
    let mut files = vec![];
    for dir in [root.clone(), root.join("examples")] {
        let mut names: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            // study files (the paper's tables and the examples), not the figure sweeps
            .filter(|p| {
                dir != root
                    || p.file_name()
                        .is_some_and(|n| n.to_string_lossy().starts_with("table"))
            })
            .collect();
        names.sort();
        for p in names {
            // fewer elements keep the pipeline runs fast
            let t = std::fs::read_to_string(&p)
                .unwrap()
                .replace("elements = 10", "elements = 2")
                .replace("elements = 6", "elements = 2")
                .replace("elements = 5", "elements = 2")
                .replace(
                    "per_node = [0.0, 100.0, 200.0, 400.0, 500.0, 700.0, 900.0]",
                    "per_node = [0.0, 100.0, 200.0]",
                );
            files.push(t);
        }
    }
    files.push(SMALL.into());
    files.push(RIGID.into());
    files
}

const NUMBERS: &[&str] = &[
    "0",
    "0.0",
    "-1",
    "-0.0",
    "1",
    "2",
    "3",
    "7",
    "1e308",
    "-1e308",
    "1e-300",
    "nan",
    "inf",
    "-inf",
    "99999999999",
    "-99999999999",
    "0.5",
    "-0.999",
    "1e20",
    "4.2e-9",
    "18446744073709551615",
];

const STRINGS: &[&str] = &[
    "\"rotor\"",
    "\"rigid-body\"",
    "\"x-axis\"",
    "\"three-axes\"",
    "\"free\"",
    "\"follower\"",
    "\"constant-direction\"",
    "\"none\"",
    "\"explicit\"",
    "\"rectangle\"",
    "\"hub\"",
    "\"bearing\"",
    "\"blade-tip\"",
    "\"ground\"",
    "\"fixed\"",
    "\"revolute-x\"",
    "\"speed-rpm\"",
    "\"elements\"",
    "\"blades\"",
    "\"\"",
    "\"±πi\"",
    "[]",
    "{}",
    "[1.0, 2.0]",
];

const TOKENS: &[&str] = &[
    "[model]",
    "[[case]]",
    "[sweep]",
    "[solver]",
    "kind",
    "=",
    "\"rotor\"",
    "blades",
    "3",
    "{",
    "}",
    "[",
    "]",
    ",",
    "\n",
    "title",
    "\"t\"",
    "subcase",
    "speed",
    "nan",
    "-1",
    "blade",
    "length",
    "elements",
    "loads",
    "per_node",
    ".",
    "#",
    "'",
    "\"\"\"",
    "inf",
    "0x1F",
    "1979-05-27",
];

fn perturb_number(line: &str, rng: &mut Rng) -> String {
    // replace the k-th number-looking token of the line
    let bytes: Vec<char> = line.chars().collect();
    let mut spans = vec![];
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i].is_ascii_digit()
            || (bytes[i] == '-' && i + 1 < bytes.len() && bytes[i + 1].is_ascii_digit())
        {
            let s = i;
            i += 1;
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || ".-+_".contains(bytes[i]))
            {
                i += 1;
            }
            spans.push((s, i));
        } else {
            i += 1;
        }
    }
    if spans.is_empty() {
        return line.into();
    }
    let (s, e) = *rng.pick(&spans);
    let mut out: String = bytes[..s].iter().collect();
    let number: &&str = rng.pick(NUMBERS);
    out.push_str(number);
    out.extend(bytes[e..].iter());
    out
}

fn swap_string(line: &str, rng: &mut Rng) -> String {
    match line.find('"') {
        Some(a) => match line[a + 1..].find('"') {
            Some(b) => format!("{}{}{}", &line[..a], rng.pick(STRINGS), &line[a + b + 2..]),
            None => line.into(),
        },
        None => line.into(),
    }
}

fn mutate(text: &str, rng: &mut Rng) -> String {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    for _ in 0..1 + rng.below(3) {
        if lines.is_empty() {
            break;
        }
        let k = rng.below(lines.len());
        match rng.below(8) {
            0 => {
                lines.remove(k);
            }
            1 => {
                let l = lines[k].clone();
                lines.insert(k, l);
            }
            2 => {
                let j = rng.below(lines.len());
                lines.swap(k, j);
            }
            3 | 4 => lines[k] = perturb_number(&lines[k], rng),
            5 => lines[k] = swap_string(&lines[k], rng),
            6 => {
                let cut = rng.below(lines[k].len() + 1);
                let cut = (0..=cut)
                    .rev()
                    .find(|&c| lines[k].is_char_boundary(c))
                    .unwrap_or(0);
                lines[k].truncate(cut);
            }
            _ => {
                let junk: String = (0..1 + rng.below(6))
                    .map(|_| *rng.pick(TOKENS))
                    .collect::<Vec<_>>()
                    .join(" ");
                lines.insert(k, junk);
            }
        }
    }
    lines.join("\n")
}

/// Structural DOFs of a spec (to keep the pipeline runs small).
fn dofs(spec: &ModelSpec) -> usize {
    match spec {
        ModelSpec::RigidBody(_) => 6,
        ModelSpec::Rotor(r) => {
            6 * (1 + r.blades * (1 + r.blade.as_ref().map_or(0, |b| b.element_count() + 1)))
        }
    }
}

/// Parses `text` and, if it is a small valid study, runs every case at every point.
/// Returns (parsed, ran).
fn exercise(text: &str) -> (bool, usize) {
    let Ok(spec) = StudySpec::parse(text, "fuzz.toml") else {
        return (false, 0);
    };
    let mut ran = 0;
    let opts = AnalysisOptions::default();
    let outputs = PointOutputs {
        modes: true,
        pencil: true,
        ..PointOutputs::default()
    };
    let points = spec.points();
    if points.len() > 4 {
        return (true, 0);
    }
    for i in 0..spec.cases.len().min(4) {
        for p in &points {
            let Ok(m) = spec.case_model_at(i, *p) else {
                continue;
            };
            if dofs(&m) > 130 {
                continue;
            }
            let _ = run_point(&spec, i, *p, &opts, outputs);
            ran += 1;
        }
    }
    (true, ran)
}

fn check(text: &str, failures: &mut Vec<String>) -> (bool, usize) {
    match catch_unwind(AssertUnwindSafe(|| exercise(text))) {
        Ok(r) => r,
        Err(_) => {
            failures.push(text.to_string());
            (false, 0)
        }
    }
}

#[test]
fn random_bytes_never_panic() {
    let mut rng = Rng(0x0123_4567_89AB_CDEF);
    let deadline = Instant::now() + Duration::from_millis(700);
    let mut failures = vec![];
    let mut count = 0;
    while Instant::now() < deadline || count < 200 {
        let len = rng.below(400);
        let bytes: Vec<u8> = (0..len).map(|_| (rng.next() & 0xFF) as u8).collect();
        let text = String::from_utf8_lossy(&bytes);
        check(&text, &mut failures);
        let soup: String = (0..rng.below(60))
            .map(|_| *rng.pick(TOKENS))
            .collect::<Vec<_>>()
            .join(if rng.below(2) == 0 { " " } else { "\n" });
        check(&soup, &mut failures);
        count += 1;
        if count > 200_000 {
            break;
        }
    }
    assert!(failures.is_empty(), "panicked on:\n{}", failures[0]);
}

#[test]
fn mutated_study_files_never_panic() {
    let corpus = corpus();
    // every unmutated file parses
    for t in &corpus {
        StudySpec::parse(t, "corpus.toml").unwrap();
    }
    // FUZZ_SEED / FUZZ_SECS override the fixed seed and the 4 s budget (longer local runs).
    let seed = std::env::var("FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x00C0_FFEE_1234_5678u64);
    let secs = std::env::var("FUZZ_SECS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(4u64);
    let mut rng = Rng(seed | 1);
    let start = Instant::now();
    let deadline = start + Duration::from_secs(secs);
    let mut failures = vec![];
    let (mut tried, mut parsed, mut ran) = (0usize, 0usize, 0usize);
    while Instant::now() < deadline || tried < 20 {
        let base = rng.pick(&corpus).clone();
        let text = mutate(&base, &mut rng);
        let t0 = Instant::now();
        if let Ok(f) = std::env::var("FUZZ_TRACE") {
            let _ = std::fs::write(f, &text);
        }
        let (p, r) = check(&text, &mut failures);
        if std::env::var("FUZZ_SLOW").is_ok() && t0.elapsed() > Duration::from_millis(300) {
            eprintln!("slow ({:.2} s):\n{text}\n-----", t0.elapsed().as_secs_f64());
        }
        tried += 1;
        parsed += p as usize;
        ran += r;
        if !failures.is_empty() || (secs <= 4 && tried > 50_000) {
            break;
        }
    }
    assert!(failures.is_empty(), "panicked on:\n{}", failures[0]);
    eprintln!(
        "fuzz: {tried} mutated files, {parsed} parsed, {ran} pipeline runs in {:.1} s",
        start.elapsed().as_secs_f64()
    );
    assert!(
        parsed > 0 && ran > 0,
        "the mutations never reached the pipeline"
    );
}
