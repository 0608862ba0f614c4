//! The comparison of computed values with printed ones (the paper's tables, or a
//! study's reference values): best one-to-one matching, per-value status.

use super::Complex2;
use crate::study::description::Tolerance;
use crate::study::paper_value::Printed;
use faer::c64;
use serde::Serialize;

/// How one computed value compares with the paper's.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// Equal to the paper's printed digits.
    Exact,
    /// Both below the zero/noise threshold.
    Noise,
    /// Within the relative tolerance.
    Within,
    /// Outside tolerance.
    Deviation,
}

impl Status {
    pub fn mark(&self) -> &'static str {
        match self {
            Status::Exact => "✓",
            Status::Noise => "✓ (noise)",
            Status::Within => "≈",
            Status::Deviation => "✗",
        }
    }
}

/// Comparison of a row.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    /// Our value matched to each paper value (same order as `paper`).
    pub matched: Vec<Complex2>,
    /// |ours − paper| per value.
    pub deviation: Vec<f64>,
    pub status: Vec<Status>,
    /// Worst status of the row.
    pub row_status: Status,
}

/// Compares computed values with printed ones (best one-to-one matching).
pub fn compare(ours: &[c64], paper: &[Printed], tol: &Tolerance) -> Comparison {
    let n = paper.len().min(ours.len());
    let mut idx: Vec<usize> = (0..ours.len()).collect();
    let mut best: Option<(f64, Vec<usize>)> = None;
    // Injective assignments of the n paper values to ours: k!/(k−n)! of them.
    let k = ours.len();
    let assignments = (k - n + 1..=k).try_fold(1usize, |acc, f| acc.checked_mul(f));
    let perm = if assignments.is_some_and(|a| a <= 200_000) {
        permute(&mut idx, 0, n, &mut |perm| {
            let cost: f64 = (0..n)
                .map(|i| (ours[perm[i]] - paper[i].value).norm())
                .sum();
            if best.as_ref().is_none_or(|b| cost < b.0 - 1e-15) {
                best = Some((cost, perm[..n].to_vec()));
            }
        });
        best.map(|b| b.1).unwrap_or_default()
    } else {
        // too many: greedy nearest match, paper value by paper value
        let mut free: Vec<usize> = (0..k).collect();
        (0..n)
            .map(|i| {
                let (pos, _) = free
                    .iter()
                    .enumerate()
                    .min_by(|a, b| {
                        (ours[*a.1] - paper[i].value)
                            .norm()
                            .total_cmp(&(ours[*b.1] - paper[i].value).norm())
                    })
                    .unwrap_or((0, &0));
                free.remove(pos)
            })
            .collect()
    };
    let mut matched = vec![];
    let mut deviation = vec![];
    let mut status = vec![];
    for (i, p) in paper.iter().enumerate().take(n) {
        let o = ours[perm[i]];
        let d = (o - p.value).norm();
        let s = if p.value.norm() < tol.zero {
            if o.norm() < tol.zero {
                if p.value.norm() == 0.0 && d <= p.half_ulp.max(1e-300) {
                    Status::Exact
                } else {
                    Status::Noise
                }
            } else {
                Status::Deviation
            }
        } else if d <= p.half_ulp + 1e-9 * p.value.norm() {
            Status::Exact
        } else if d <= tol.relative * p.value.norm() {
            Status::Within
        } else {
            Status::Deviation
        };
        matched.push(Complex2::from(&o));
        deviation.push(d);
        status.push(s);
    }
    if paper.len() > ours.len() {
        status.push(Status::Deviation);
    }
    let row_status = status.iter().copied().max().unwrap_or(Status::Deviation);
    Comparison {
        matched,
        deviation,
        status,
        row_status,
    }
}

/// Visits the arrangements of the first `depth` entries of `v` (swap recursion; the
/// same first-visit order as the full permutation enumeration, whose deeper levels
/// leave the prefix unchanged).
fn permute(v: &mut Vec<usize>, k: usize, depth: usize, f: &mut dyn FnMut(&[usize])) {
    if k >= depth || k == v.len() {
        f(v);
        return;
    }
    for i in k..v.len() {
        v.swap(k, i);
        permute(v, k + 1, depth, f);
        v.swap(k, i);
    }
}
