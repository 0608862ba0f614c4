//! Scaling study of one operating point of the flexible paper rotor (Sec. 3.3):
//! free about X, Ω = π rad/s, all four terms (Kg, Ki, Ri, Kc), follower loads
//! `PaperLoads::Follower.blade_loads(1.0)`, with 10, 30, 100, 300 and 1000 beam
//! elements per blade.
//!
//! For every mesh it times, stage by stage (median of repeated runs):
//! model assembly (`build_rotor`), the Newton solve of the operating point,
//! linearization, MBC transformation, and the eigen stage — Krylov–Schur
//! (`free_rotation_krylov`, sparse LU factorization included) for every mesh, the
//! dense deflated path (`solve_blocks`) where feasible (≤ 100 elements). It also
//! records the order and nnz of the pencil (Eq. 12), one sparse LU of `A − σE` and
//! one triangular solve timed on their own (for the "one factorization + 2·nev
//! solves" lower bound), the free rotation eigenvalue with its attainable accuracy,
//! its convergence under mesh refinement, the Krylov–Schur / dense agreement and
//! the log–log least-squares exponent of time against the number of DOFs.
//!
//! Usage: `cargo run --release --bin bench [-- --out bench/scaling.json]
//! [--elements 10,30,100] [--repeats N] [--dense-max 100] [--export DIR]`.
//! `--export DIR` also writes every pencil as MatrixMarket files for
//! `bench/peers.py` (see bench/README.md).
//! Writes the JSON file (default `bench/scaling.json`) and prints a summary.
//! Measured numbers only: nothing here is asserted.

use faer::c64;
use rotorfrm::eigen::krylov_schur::ShiftInvertOperator;
use rotorfrm::eigen::modes::solve_blocks;
use rotorfrm::eigen::sparse::{free_rotation_krylov, FreeRotationParams, KrylovResult};
use rotorfrm::linearize::{linearize, Include, LinearizeOptions};
use rotorfrm::model::rotor::{build_rotor, RootFreedom, RotorParams};
use rotorfrm::model::samples::{paper_blade, PaperLoads};
use rotorfrm::operating_point::{solve, NewtonParams};
use rotorfrm::system::SecondOrder;
use rotorfrm::transform::mbc::Mbc;
use serde::Serialize;
use std::time::Instant;

#[derive(Serialize, Default, Clone)]
struct Stages {
    /// Model assembly (`build_rotor`) [s].
    assembly: f64,
    /// Newton solve of the operating point (sparse LU per step) [s].
    newton: f64,
    /// Linearization into the named terms [s].
    linearization: f64,
    /// MBC transformation (sparse congruences) [s].
    mbc: f64,
    /// Eigen stage [s] (Krylov–Schur: pencil assembly, balancing, LU, iterations,
    /// left vectors; dense: `solve_blocks`).
    eigen: f64,
    /// Sum of the above [s].
    total: f64,
}

#[derive(Serialize)]
struct Value {
    re: f64,
    im: f64,
}

impl From<c64> for Value {
    fn from(v: c64) -> Self {
        Self { re: v.re, im: v.im }
    }
}

#[derive(Serialize)]
struct KrylovStats {
    shift: f64,
    nev: usize,
    operator_applications: usize,
    left_operator_applications: usize,
    restarts: usize,
    solves: usize,
    eigenvalues: Vec<Value>,
    attainable_accuracy: Vec<f64>,
    jordan_limited: Vec<bool>,
    residuals: Vec<f64>,
    /// `√(ε‖A‖/‖E‖)` of the pencil [1/s].
    jordan_accuracy: f64,
    separation: f64,
    /// Eigen stage without the left eigenvectors (`condition = false`) [s].
    eigen_without_condition: f64,
    /// The representative free rotation value from the shifts σ = 0.05, 0.3, −0.2,
    /// 0.01 (different Krylov spaces and factorizations) and their largest
    /// distance [1/s]: an empirical accuracy to set against `attainable_accuracy`.
    shift_study: Vec<(f64, Value)>,
    shift_spread: f64,
}

#[derive(Serialize)]
struct Case {
    elements_per_blade: usize,
    /// Structural DOFs n, multipliers m, pencil order 2n + m.
    dofs: usize,
    multipliers: usize,
    order: usize,
    nnz_a: usize,
    nnz_e: usize,
    newton_iterations: usize,
    repeats: usize,
    /// Krylov–Schur path, medians [s].
    krylov: Stages,
    krylov_stats: KrylovStats,
    /// One sparse LU of A − σE and one solve with it [s] (timed on their own).
    factorization: f64,
    triangular_solve: f64,
    /// `factorization + 2·nev·triangular_solve` [s] and eigen / that bound.
    lower_bound: f64,
    eigen_over_lower_bound: f64,
    /// Dense path, medians [s] (`None` above `--dense-max`).
    dense: Option<Stages>,
    dense_free_rotation: Option<Vec<Value>>,
    /// max |λ_KS − λ_dense| / |λ| over the free rotation values.
    krylov_vs_dense_relative: Option<f64>,
}

#[derive(Serialize)]
struct Fit {
    /// Exponent p of `t ≈ c·n^p` (log–log least squares over the listed meshes).
    exponent: f64,
    elements: Vec<usize>,
}

#[derive(Serialize)]
struct Convergence {
    elements_per_blade: Vec<usize>,
    /// The free rotation eigenvalue of largest |λ| with Re ≥ 0, Im ≥ 0 [1/s].
    eigenvalue: Vec<Value>,
    /// |λ(E) − λ(E_max)| [1/s].
    difference_to_finest: Vec<f64>,
    /// Observed order from three successive meshes, `log(|d₁|/|d₂|)/log(E₂/E₁)`.
    observed_order: Vec<Option<f64>>,
}

#[derive(Serialize)]
struct Report {
    description: String,
    model: String,
    machine: String,
    command: String,
    cases: Vec<Case>,
    krylov_total_fit: Fit,
    krylov_eigen_fit: Fit,
    dense_total_fit: Option<Fit>,
    convergence: Convergence,
}

fn median(mut v: Vec<f64>) -> f64 {
    rotorfrm::math::median(&mut v).unwrap_or(f64::NAN)
}

fn fit(xs: &[f64], ts: &[f64]) -> f64 {
    let lx: Vec<f64> = xs.iter().map(|x| x.ln()).collect();
    let lt: Vec<f64> = ts.iter().map(|t| t.ln()).collect();
    let n = lx.len() as f64;
    let mx = lx.iter().sum::<f64>() / n;
    let mt = lt.iter().sum::<f64>() / n;
    let sxy: f64 = lx.iter().zip(&lt).map(|(x, t)| (x - mx) * (t - mt)).sum();
    let sxx: f64 = lx.iter().map(|x| (x - mx).powi(2)).sum();
    sxy / sxx
}

fn params(elements: usize) -> RotorParams {
    RotorParams {
        root: RootFreedom::XAxis,
        speed: std::f64::consts::PI,
        loads: PaperLoads::Follower.blade_loads(1.0),
        blade: Some(paper_blade(elements)),
        ..RotorParams::default()
    }
}

struct Run {
    stages: Stages,
    so: SecondOrder,
    newton_iterations: usize,
    dofs: usize,
    multipliers: usize,
    krylov: Option<KrylovResult>,
    dense: Option<Vec<c64>>,
}

/// One operating point: assembly → Newton → linearization → MBC → eigen.
fn run(
    elements: usize,
    dense: bool,
    kp: &FreeRotationParams,
    newton: &NewtonParams,
) -> anyhow::Result<Run> {
    let t = Instant::now();
    let model = build_rotor(&params(elements))?;
    let assembly = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let op = solve(&model, newton)?;
    let newton = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let terms = linearize(&model, &op, &LinearizeOptions::default());
    let inc = Include::ALL_PAPER;
    let so = SecondOrder {
        mass: terms.mass.clone(),
        damping: terms.damping(&inc),
        stiffness: terms.stiffness(&inc),
        cq: terms.cq.clone(),
    };
    let linearization = t.elapsed().as_secs_f64();
    // MBC only for the dense (block-wise) solver, as in `analyze`
    let t = Instant::now();
    let so = if dense {
        Mbc::new(&model, &op.constraints)?.transform(&so)
    } else {
        so
    };
    let mbc = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let (krylov, dense_values) = if dense {
        let (s, _) = solve_blocks(&so, 1e-13, None)?;
        (None, Some(s.eigenvalues.iter().take(2).copied().collect()))
    } else {
        (Some(free_rotation_krylov(&so, 2, kp)?), None)
    };
    let eigen = t.elapsed().as_secs_f64();
    Ok(Run {
        stages: Stages {
            assembly,
            newton,
            linearization,
            mbc,
            eigen,
            total: assembly + newton + linearization + mbc + eigen,
        },
        newton_iterations: op.newton.iterations,
        dofs: so.n(),
        multipliers: so.m(),
        so,
        krylov,
        dense: dense_values,
    })
}

fn median_stages(runs: &[Stages]) -> Stages {
    let m = |f: fn(&Stages) -> f64| median(runs.iter().map(f).collect());
    Stages {
        assembly: m(|s| s.assembly),
        newton: m(|s| s.newton),
        linearization: m(|s| s.linearization),
        mbc: m(|s| s.mbc),
        eigen: m(|s| s.eigen),
        total: m(|s| s.total),
    }
}

fn arg<T: std::str::FromStr>(args: &[String], name: &str) -> Option<T> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
}

/// The representative free rotation value: largest |λ|, folded to Re ≥ 0, Im ≥ 0
/// (the values come as ± or complex-conjugate pairs).
fn representative(v: &[c64]) -> c64 {
    v.iter()
        .map(|z| c64::new(z.re.abs(), z.im.abs()))
        .max_by(|a, b| a.norm().total_cmp(&b.norm()))
        .unwrap_or_default()
}

/// Writes `DIR/rotor_<el>/{A,E}.mtx` (the physical descriptor pencil of Eq. 12,
/// balanced as the Krylov–Schur path factors it) and `meta.json` with the
/// shift, nev, ncv, tolerance and our own timings of `krylov_schur` on exactly these
/// matrices (median of `repeats`), for the side-by-side comparison in bench/peers.py.
fn export_pencil(
    dir: &str,
    el: usize,
    so: &SecondOrder,
    k: &KrylovResult,
    repeats: usize,
) -> anyhow::Result<()> {
    use rotorfrm::eigen::krylov_schur::{krylov_schur, KrylovSchurParams};
    let d = std::path::Path::new(dir).join(format!("rotor_{el}"));
    std::fs::create_dir_all(&d)?;
    // the balanced pencil (D_r A D_c, D_r E D_c) that free_rotation_krylov factors:
    // same eigenvalues; without balancing A − σE is rejected as numerically
    // singular (condition estimate > 1e16) from 300 elements per blade on
    let (a, e) = so.descriptor();
    let (dr, dc) = a.ruiz(&e, 8);
    let (a, e) = (a.scaled(&dr, &dc), e.scaled(&dr, &dc));
    a.write_matrix_market(&d.join("A.mtx"))?;
    e.write_matrix_market(&d.join("E.mtx"))?;
    let (asp, esp) = (a.to_sparse(), e.to_sparse());
    let nev = k.computed.len();
    let params = KrylovSchurParams {
        nev,
        shift: c64::new(k.shift, 0.0),
        ncv: Some(rotorfrm::eigen::sparse::DEFAULT_NCV_FACTOR * nev),
        tol: FreeRotationParams::default().tol,
        ..Default::default()
    };
    let mut times = vec![];
    let mut last = None;
    for _ in 0..repeats.max(3) {
        let t = Instant::now();
        let r = krylov_schur(&asp, &esp, &params)?;
        times.push(t.elapsed().as_secs_f64());
        last = Some(r);
    }
    let r = last.expect("at least one run");
    let meta = serde_json::json!({
        "elements_per_blade": el,
        "order": a.nrows,
        "nnz_a": asp.compute_nnz(),
        "nnz_e": esp.compute_nnz(),
        "shift": k.shift,
        "nev": nev,
        "ncv": params.ncv,
        "tol": params.tol,
        "tol_definition": "||(A - lambda E) x|| / ((||A||_1 + |lambda| ||E||_1) ||x||)",
        "ours_krylov_schur_seconds": times,
        "ours_krylov_schur_median": median(times.clone()),
        "ours_operator_applications": r.operator_applications,
        "ours_eigenvalues": r.eigenvalues.iter().map(|v| [v.re, v.im]).collect::<Vec<_>>(),
        "ours_free_rotation": k.eigenvalues.iter().map(|v| [v.re, v.im]).collect::<Vec<_>>(),
        "ours_attainable_accuracy": k.attainable_accuracy,
    });
    std::fs::write(
        d.join("meta.json"),
        serde_json::to_string_pretty(&meta)? + "\n",
    )?;
    Ok(())
}

/// Reads a MatrixMarket `coordinate real general` file (as written by
/// [`rotorfrm::linalg::Triplets::write_matrix_market`]).
fn read_matrix_market(path: &std::path::Path) -> anyhow::Result<rotorfrm::linalg::Triplets> {
    let text = std::fs::read_to_string(path)?;
    let mut lines = text.lines().filter(|l| !l.starts_with('%'));
    let head: Vec<usize> = lines
        .next()
        .ok_or_else(|| anyhow::anyhow!("{}: empty file", path.display()))?
        .split_whitespace()
        .map(|x| x.parse())
        .collect::<Result<_, _>>()?;
    anyhow::ensure!(head.len() == 3, "{}: bad size line", path.display());
    let mut t = rotorfrm::linalg::Triplets::new(head[0], head[1]);
    for l in lines {
        let f: Vec<&str> = l.split_whitespace().collect();
        anyhow::ensure!(f.len() == 3, "{}: bad entry line {l:?}", path.display());
        let (i, j): (usize, usize) = (f[0].parse()?, f[1].parse()?);
        anyhow::ensure!(
            (1..=head[0]).contains(&i) && (1..=head[1]).contains(&j),
            "{}: index out of range in {l:?}",
            path.display()
        );
        t.push(i - 1, j - 1, f[2].parse()?);
    }
    Ok(t)
}

/// `--solve-pencil DIR`: times our Krylov–Schur (and one LU + one solve) on an
/// exported pencil with the parameters of its meta.json; prints JSON to stdout
/// (used by bench/peers.py to measure ours in the same run as the peers).
fn solve_pencil(dir: &str, repeats: usize) -> anyhow::Result<()> {
    use rotorfrm::eigen::krylov_schur::{krylov_schur, KrylovSchurParams};
    let d = std::path::Path::new(dir);
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("meta.json"))?)?;
    let get = |k: &str| {
        meta[k]
            .as_f64()
            .ok_or_else(|| anyhow::anyhow!("meta.json: missing {k}"))
    };
    let a = read_matrix_market(&d.join("A.mtx"))?.to_sparse();
    let e = read_matrix_market(&d.join("E.mtx"))?.to_sparse();
    let (shift, nev, ncv, tol) = (
        get("shift")?,
        get("nev")? as usize,
        get("ncv")? as usize,
        get("tol")?,
    );
    let params = KrylovSchurParams {
        nev,
        shift: c64::new(shift, 0.0),
        ncv: Some(ncv),
        tol,
        ..Default::default()
    };
    let (mut ks, mut fac, mut sol) = (vec![], vec![], vec![]);
    let mut last = None;
    for _ in 0..repeats.max(1) {
        let t = Instant::now();
        last = Some(krylov_schur(&a, &e, &params)?);
        ks.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let mut op = ShiftInvertOperator::new(a.as_ref(), e.as_ref(), c64::new(shift, 0.0))?;
        fac.push(t.elapsed().as_secs_f64());
        let mut y = vec![1.0; a.nrows()];
        let t = Instant::now();
        op.solve_in_place_real(&mut y);
        sol.push(t.elapsed().as_secs_f64());
    }
    let r = last.expect("repeats ≥ 1");
    let (f, s) = (median(fac.clone()), median(sol));
    let out = serde_json::json!({
        "krylov_schur": median(ks.clone()),
        "krylov_schur_runs": ks,
        "factorization": f,
        "factorization_runs": fac,
        "solve": s,
        "lower_bound": f + 2.0 * nev as f64 * s,
        "operator_applications": r.operator_applications,
        "restarts": r.restarts,
        "eigenvalues": r.eigenvalues.iter().map(|v| [v.re, v.im]).collect::<Vec<_>>(),
    });
    println!("{out}");
    Ok(())
}

const HELP: &str = "bench — scaling study of the flexible paper rotor (writes bench/scaling.json)

USAGE: cargo run --release --bin bench -- [OPTIONS]

  --out FILE          output JSON (default bench/scaling.json, committed: the report
                      draws its solver-performance section from it)
  --elements LIST     elements per blade, comma-separated (default 10,30,100,300,1000)
  --repeats N         timed repeats per mesh (default 5 up to 100 elements, else 3)
  --dense-max N       largest mesh also solved densely (default 100)
  --export DIR        also write every pencil as MatrixMarket files for bench/peers.py
  --solve-pencil DIR  time our solver on exported pencils (with --repeats)
  --fast-continuation on|off
                      intermediate load increments to a loose tolerance with
                      modified-Newton steps (default on; off: exact Newton to the
                      full tolerance in every increment, for comparison)
  --help              this text

Takes several minutes with the default meshes.";

/// Options that take a value.
const OPTIONS: [&str; 7] = [
    "--out",
    "--fast-continuation",
    "--elements",
    "--repeats",
    "--dense-max",
    "--export",
    "--solve-pencil",
];

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    if args.iter().skip(1).any(|a| a == "--help" || a == "-h") {
        println!("{HELP}");
        return Ok(());
    }
    let mut it = args.iter().skip(1);
    while let Some(a) = it.next() {
        if !OPTIONS.contains(&a.as_str()) {
            anyhow::bail!("unknown argument {a}\n\n{HELP}");
        }
        if it.next().is_none() {
            anyhow::bail!("{a} needs a value\n\n{HELP}");
        }
    }
    if let Some(dir) = arg::<String>(&args, "--solve-pencil") {
        return solve_pencil(&dir, arg(&args, "--repeats").unwrap_or(3));
    }
    let out: String = arg(&args, "--out").unwrap_or_else(|| "bench/scaling.json".into());
    let elements: Vec<usize> = arg::<String>(&args, "--elements")
        .map(|s| s.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![10, 30, 100, 300, 1000]);
    let repeats_arg: Option<usize> = arg(&args, "--repeats");
    let dense_max: usize = arg(&args, "--dense-max").unwrap_or(100);
    // pencils for bench/peers.py: `--export DIR` (MatrixMarket + meta.json per mesh)
    let export: Option<String> = arg(&args, "--export");
    let kp = FreeRotationParams::default();
    let np = NewtonParams {
        fast_continuation: match arg::<String>(&args, "--fast-continuation").as_deref() {
            None | Some("on") => true,
            Some("off") => false,
            Some(v) => anyhow::bail!("--fast-continuation must be on or off, got {v}"),
        },
        ..NewtonParams::default()
    };
    let kp_nocond = FreeRotationParams {
        condition: false,
        ..kp
    };
    let mut cases = vec![];
    for &el in &elements {
        let repeats = repeats_arg.unwrap_or(if el <= 100 { 5 } else { 3 });
        // Krylov–Schur path
        let mut ks_runs = vec![];
        let mut nocond = vec![];
        let mut last = None;
        for _ in 0..repeats {
            let r = run(el, false, &kp, &np)?;
            ks_runs.push(r.stages.clone());
            let t = Instant::now();
            free_rotation_krylov(&r.so, 2, &kp_nocond)?;
            nocond.push(t.elapsed().as_secs_f64());
            last = Some(r);
        }
        let r = last.expect("repeats ≥ 1");
        let k = r.krylov.as_ref().expect("Krylov path");
        // factorization and one solve on their own
        let (a, e) = r.so.descriptor();
        let (a, e) = (a.to_sparse(), e.to_sparse());
        let mut fac = vec![];
        let mut sol = vec![];
        for _ in 0..repeats {
            let t = Instant::now();
            let mut op = ShiftInvertOperator::new(a.as_ref(), e.as_ref(), c64::new(k.shift, 0.0))?;
            fac.push(t.elapsed().as_secs_f64());
            let mut y = vec![1.0; a.nrows()];
            let t = Instant::now();
            op.solve_in_place_real(&mut y);
            sol.push(t.elapsed().as_secs_f64());
        }
        let (factorization, triangular_solve) = (median(fac), median(sol));
        let mut shift_study = vec![];
        for (shift, seed) in [(0.05, 1u64), (0.3, 7), (-0.2, 5), (0.01, 3)] {
            let p = FreeRotationParams { shift, seed, ..kp };
            if let Ok(kk) = free_rotation_krylov(&r.so, 2, &p) {
                shift_study.push((shift, representative(&kk.eigenvalues)));
            }
        }
        let shift_spread = shift_study
            .iter()
            .flat_map(|a| shift_study.iter().map(move |b| (a.1 - b.1).norm()))
            .fold(0.0, f64::max);
        if let Some(dir) = &export {
            export_pencil(dir, el, &r.so, k, repeats)?;
        }
        let nev = k.computed.len();
        let lower_bound = factorization + 2.0 * nev as f64 * triangular_solve;
        let krylov = median_stages(&ks_runs);
        // dense path
        let (dense, dense_values) = if el <= dense_max {
            let mut runs = vec![];
            let mut vals = None;
            // the dense path is slow at 100 elements (minutes): once there
            for _ in 0..(if el >= 100 { 1 } else { repeats.min(3) }) {
                let d = run(el, true, &kp, &np)?;
                runs.push(d.stages.clone());
                vals = d.dense;
            }
            (Some(median_stages(&runs)), vals)
        } else {
            (None, None)
        };
        let agreement = dense_values.as_ref().map(|dv| {
            k.eigenvalues
                .iter()
                .map(|l| {
                    dv.iter()
                        .map(|d| (d - l).norm())
                        .fold(f64::INFINITY, f64::min)
                        / l.norm()
                })
                .fold(0.0, f64::max)
        });
        eprintln!(
            "{el:5} elements: n = {:6}, order {:6}, nnz(A) {:8}: KS total {:.3} s (newton {:.3}, eigen {:.3}, LU {:.3}, solve {:.4}), dense {}, λ = {:.10}",
            r.dofs,
            k.order,
            k.nnz_a,
            krylov.total,
            krylov.newton,
            krylov.eigen,
            factorization,
            triangular_solve,
            dense
                .as_ref()
                .map(|d| format!("{:.3} s", d.total))
                .unwrap_or_else(|| "-".into()),
            representative(&k.eigenvalues)
        );
        cases.push(Case {
            elements_per_blade: el,
            dofs: r.dofs,
            multipliers: r.multipliers,
            order: k.order,
            nnz_a: k.nnz_a,
            nnz_e: k.nnz_e,
            newton_iterations: r.newton_iterations,
            repeats,
            krylov_stats: KrylovStats {
                shift: k.shift,
                nev,
                operator_applications: k.operator_applications,
                left_operator_applications: k.left_operator_applications,
                restarts: k.restarts,
                solves: k.solves,
                eigenvalues: k.eigenvalues.iter().map(|&v| v.into()).collect(),
                attainable_accuracy: k.attainable_accuracy.clone(),
                jordan_limited: k.jordan_limited.clone(),
                residuals: k.residuals.clone(),
                jordan_accuracy: k.jordan_accuracy,
                separation: k.separation,
                eigen_without_condition: median(nocond),
                shift_study: shift_study.iter().map(|&(s, v)| (s, v.into())).collect(),
                shift_spread,
            },
            eigen_over_lower_bound: krylov.eigen / lower_bound,
            krylov,
            factorization,
            triangular_solve,
            lower_bound,
            dense,
            dense_free_rotation: dense_values.map(|v| v.into_iter().map(Value::from).collect()),
            krylov_vs_dense_relative: agreement,
        });
    }
    let dofs: Vec<f64> = cases.iter().map(|c| c.dofs as f64).collect();
    let els: Vec<usize> = cases.iter().map(|c| c.elements_per_blade).collect();
    let krylov_total_fit = Fit {
        exponent: fit(
            &dofs,
            &cases.iter().map(|c| c.krylov.total).collect::<Vec<_>>(),
        ),
        elements: els.clone(),
    };
    let krylov_eigen_fit = Fit {
        exponent: fit(
            &dofs,
            &cases.iter().map(|c| c.krylov.eigen).collect::<Vec<_>>(),
        ),
        elements: els.clone(),
    };
    let dense_cases: Vec<&Case> = cases.iter().filter(|c| c.dense.is_some()).collect();
    let dense_total_fit = (dense_cases.len() >= 2).then(|| Fit {
        exponent: fit(
            &dense_cases
                .iter()
                .map(|c| c.dofs as f64)
                .collect::<Vec<_>>(),
            &dense_cases
                .iter()
                .map(|c| c.dense.as_ref().map(|d| d.total).unwrap_or(f64::NAN))
                .collect::<Vec<_>>(),
        ),
        elements: dense_cases.iter().map(|c| c.elements_per_blade).collect(),
    });
    // convergence of the free rotation eigenvalue under refinement
    let reps: Vec<c64> = cases
        .iter()
        .map(|c| {
            let v: Vec<c64> = c
                .krylov_stats
                .eigenvalues
                .iter()
                .map(|v| c64::new(v.re, v.im))
                .collect();
            representative(&v)
        })
        .collect();
    let finest = *reps.last().unwrap_or(&c64::new(0.0, 0.0));
    let diffs: Vec<f64> = reps.iter().map(|v| (v - finest).norm()).collect();
    let observed_order = (0..reps.len())
        .map(|i| {
            if i + 2 < reps.len() {
                let d1 = (reps[i] - reps[i + 1]).norm();
                let d2 = (reps[i + 1] - reps[i + 2]).norm();
                let r = els[i + 1] as f64 / els[i] as f64;
                let r2 = els[i + 2] as f64 / els[i + 1] as f64;
                // equal ratios assumed (10, 30, 100, 300, 1000: ≈ 3.16)
                let ratio = (r * r2).sqrt();
                (d1 > 0.0 && d2 > 0.0).then(|| (d1 / d2).ln() / ratio.ln())
            } else {
                None
            }
        })
        .collect();
    let report = Report {
        description: "Time per operating point of the flexible paper rotor (free about X, Ω = π rad/s, Kg Ki Ri Kc, follower loads), Krylov–Schur vs dense; medians of `repeats` runs".into(),
        model: "rotorfrm::model::rotor::build_rotor with paper_blade(elements), PaperLoads::Follower.blade_loads(1.0)".into(),
        machine: format!(
            "{} logical CPUs (std::thread::available_parallelism), faer 0.24, release build",
            std::thread::available_parallelism().map(|n| n.get()).unwrap_or(0)
        ),
        command: "cargo run --release --bin bench".into(),
        cases,
        krylov_total_fit,
        krylov_eigen_fit,
        dense_total_fit,
        convergence: Convergence {
            elements_per_blade: els,
            eigenvalue: reps.iter().map(|&v| v.into()).collect(),
            difference_to_finest: diffs,
            observed_order,
        },
    };
    if let Some(dir) = std::path::Path::new(&out).parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir)?;
        }
    }
    std::fs::write(&out, serde_json::to_string_pretty(&report)? + "\n")?;
    eprintln!(
        "exponents (time vs DOFs): Krylov-Schur total {:.3}, eigen {:.3}, dense total {}; wrote {out}",
        report.krylov_total_fit.exponent,
        report.krylov_eigen_fit.exponent,
        report
            .dense_total_fit
            .as_ref()
            .map(|f| format!("{:.3}", f.exponent))
            .unwrap_or_else(|| "-".into())
    );
    Ok(())
}
