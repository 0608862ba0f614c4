//! The guard values of a free-rotation solve (the `nev − count` computed values
//! beyond the `count` wanted ones, [`super::KrylovResult::computed`]) refined and
//! certified like the lowest modes' ([`super::lowest`]).
//!
//! # Why
//!
//! Without a modes request the pipeline reports every computed value
//! ([`super::KrylovResult::spectrum`]), so the guard values are printed too. They
//! were the raw Ritz values of the solve at the small real shift σ, with only the
//! normwise accuracy `max(η, ε)(‖A‖ + |λ|‖E‖)/‖E‖` — not a bound on stiff pencils.
//! Measured (issue 13) on the clamped NREL 5-MW blade
//! (`studies/examples/nrel5mw_blade.toml`, 48 elements, EA = 1e6·max EI, locked hub:
//! `count = 2`, the 1st flap pair, and four guard values): at 0 rpm the guard
//! 2nd collective flap was `2.206e-5 + 12.23940i` against balanced QZ's
//! `−6e-9 + 12.24011i` (5.8e-5·|λ| off, a spurious resolved negative damping ratio
//! −1.8e-6) while its accuracy said 8.0e-8·|λ|. The Ritz value of a value far from σ
//! carries an error that grows as |λ − σ|² (see [`super::lowest::cluster`]).
//!
//! # What
//!
//! The guard values go through [`cluster::refine_clusters`]: block inverse
//! iteration at a complex shift on each cluster (one complex sparse LU of the
//! balanced pencil), left vectors with the same LU transposed, and per value
//! `|δλ| ≤ |μ − λ| + ε κ_c` (two-sided Rayleigh quotient μ, componentwise
//! condition number κ_c). The pencil is real, so a value whose exact complex
//! conjugate is also a guard value is not refined again: it is the conjugate of its
//! partner's refined value (half the complex factorizations; exactly conjugate
//! results). Values at or below the Jordan floor `JORDAN_FACTOR·√(ε‖A‖/‖E‖)`, and all
//! values without `condition` (no left data), keep the Ritz value with the normwise
//! estimate (at least the floor where below it). Where a refinement could not be
//! made the accuracy is infinite (never an optimistic number).

use super::lowest::cluster;
use super::lowest::normwise;
use super::prepare::Prepared;
use super::refine::BackMapped;
use super::{jordan_bound, JORDAN_FACTOR};

/// Relative distance below which a guard value with Im < 0 is taken as the complex
/// conjugate of another guard value (the real Schur form of Krylov–Schur gives
/// exactly conjugate Ritz values; this only absorbs the last bit).
const CONJUGATE_TOL: f64 = 1e-12;

/// Refines the values `count..` of `b` (the guards, sorted by |λ|) in place and
/// returns their accuracy |δλ| [1/s], index for index (module docs).
pub(super) fn certify_guards(
    prep: &Prepared,
    cyclic: &[usize],
    b: &mut BackMapped,
    count: usize,
) -> Vec<f64> {
    let total = b.values.len();
    if count >= total {
        return vec![];
    }
    let guards: Vec<usize> = (count..total).collect();
    // mirror[i] = Some(j): guard i is the conjugate of guard j (Im λ_j > 0)
    let mut mirror: Vec<Option<usize>> = vec![None; total];
    let mut taken = vec![false; total];
    for &i in &guards {
        let li = b.values[i];
        if li.im >= 0.0 {
            continue;
        }
        let j = guards.iter().copied().find(|&j| {
            !taken[j]
                && b.values[j].im > 0.0
                && (b.values[j] - li.conj()).norm() <= CONJUGATE_TOL * li.norm()
        });
        if let Some(j) = j {
            taken[j] = true;
            mirror[i] = Some(j);
        }
    }
    let reps: Vec<usize> = guards
        .iter()
        .copied()
        .filter(|&i| mirror[i].is_none())
        .collect();
    let mut sub = BackMapped {
        values: reps.iter().map(|&i| b.values[i]).collect(),
        residuals: reps.iter().map(|&i| b.residuals[i]).collect(),
        vectors: reps.iter().map(|&i| b.vectors[i].clone()).collect(),
        full: reps.iter().map(|&i| b.full[i].clone()).collect(),
    };
    let (_, two_sided) = cluster::refine_clusters(prep, cyclic, &mut sub);
    let floor = JORDAN_FACTOR * jordan_bound(prep.norm_a, prep.norm_e);
    let mut accuracy = vec![f64::INFINITY; total];
    for (k, &i) in reps.iter().enumerate() {
        let l = sub.values[k];
        accuracy[i] = if l.norm() <= floor {
            normwise(sub.residuals[k], l, prep.norm_a, prep.norm_e).max(floor)
        } else if prep.left.is_none() {
            normwise(sub.residuals[k], l, prep.norm_a, prep.norm_e)
        } else {
            two_sided[k]
        };
        b.values[i] = l;
        b.residuals[i] = sub.residuals[k];
        b.vectors[i] = std::mem::take(&mut sub.vectors[k]);
        b.full[i] = std::mem::take(&mut sub.full[k]);
    }
    for &i in &guards {
        if let Some(j) = mirror[i] {
            b.values[i] = b.values[j].conj();
            b.residuals[i] = b.residuals[j];
            b.vectors[i] = b.vectors[j].iter().map(|v| v.conj()).collect();
            b.full[i] = b.full[j].iter().map(|v| v.conj()).collect();
            accuracy[i] = accuracy[j];
        }
    }
    accuracy.split_off(count)
}
