//! Sparse rank and independence of the rows of a constraint Jacobian (m × n, a few
//! nonzeros per row), by incremental Gaussian elimination with threshold pivoting.
//!
//! Rows are added one at a time in a fixed order. Each is reduced against the rows
//! kept so far (each kept row has a pivot column; a new row is cleared at every
//! pivot, in the order the pivots were chosen — a kept row is zero at the pivots
//! chosen before it, so a reduction never brings back an earlier pivot); the row is
//! kept if its remainder is not negligible, and dependent otherwise. The first
//! dependent row of a joint set names the redundant joint.
//!
//! Cost: the rows of a rotor's joints touch one or two bodies plus the hub; pivots
//! are taken off the hub's columns where possible (`late` columns, threshold 0.1),
//! so fill stays within a blade's few joints and the cost grows linearly with the
//! number of blades (the dense Gram–Schmidt this replaces was O(m²n): > 150 s and
//! 9 GB at 1000 blades).

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};

/// Relative size of a remainder below which a row is dependent.
pub const DEPENDENT_TOL: f64 = 1e-9;

/// A pivot must be at least this fraction of the row's largest entry to be taken
/// in a `late` column's stead.
const PIVOT_THRESHOLD: f64 = 0.1;

/// The rows kept so far, each with its pivot column.
#[derive(Clone, Debug, Default)]
pub struct RowBasis {
    /// Kept rows, sparse `(column, value)`.
    rows: Vec<Vec<(usize, f64)>>,
    /// Pivot column of each kept row.
    pivot_of: Vec<usize>,
    /// Kept row of each pivot column.
    row_of: HashMap<usize, usize>,
    /// Columns taken as pivots only when no other column qualifies (the hub's).
    late: Vec<bool>,
    /// Dense work row and the columns it touches.
    work: Vec<f64>,
    touched: Vec<usize>,
}

/// The result of adding a row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Added {
    /// Kept (linearly independent of the rows before it).
    Independent,
    /// Dependent: the remainder relative to the row's size (below [`DEPENDENT_TOL`]).
    Dependent { remainder: f64 },
    /// The row has a non-finite entry.
    NonFinite,
}

impl RowBasis {
    /// An empty basis for rows of `n` columns; the `late` columns are pivots of last
    /// resort (e.g. the hub's DOFs, which every joint row touches).
    pub fn new(n: usize, late: &[usize]) -> Self {
        let mut l = vec![false; n];
        for &c in late {
            if c < n {
                l[c] = true;
            }
        }
        Self {
            late: l,
            work: vec![0.0; n],
            ..Self::default()
        }
    }

    /// Number of rows kept (the rank so far).
    pub fn rank(&self) -> usize {
        self.rows.len()
    }

    fn touch(&mut self, c: usize, v: f64) {
        if self.work[c] == 0.0 {
            self.touched.push(c);
        }
        self.work[c] += v;
        // an exact cancellation leaves 0.0: still listed in `touched`
    }

    /// Adds the row with entries `entries` (`(column, value)`, columns < n, repeated
    /// columns summed).
    pub fn add(&mut self, entries: &[(usize, f64)]) -> Added {
        if entries.iter().any(|e| !e.1.is_finite()) {
            return Added::NonFinite;
        }
        self.touched.clear();
        for &(c, v) in entries {
            self.touch(c, v);
        }
        let mut scale = self
            .touched
            .iter()
            .map(|&c| self.work[c].abs())
            .fold(0.0, f64::max);
        // kept rows to eliminate with, in pivot order
        let mut heap: BinaryHeap<Reverse<usize>> = self
            .touched
            .iter()
            .filter_map(|c| self.row_of.get(c).map(|&r| Reverse(r)))
            .collect();
        let mut done_upto: Option<usize> = None;
        while let Some(Reverse(r)) = heap.pop() {
            if done_upto.is_some_and(|d| r <= d) {
                continue; // pushed twice
            }
            done_upto = Some(r);
            let p = self.pivot_of[r];
            let x = self.work[p];
            if x == 0.0 {
                continue;
            }
            let row = std::mem::take(&mut self.rows[r]);
            let pv = row.iter().find(|e| e.0 == p).map_or(1.0, |e| e.1);
            let f = x / pv;
            for &(c, v) in &row {
                let new = self.work[c] == 0.0;
                self.touch(c, -f * v);
                if new {
                    if let Some(&r2) = self.row_of.get(&c) {
                        if r2 > r {
                            heap.push(Reverse(r2));
                        }
                    }
                }
                scale = scale.max(self.work[c].abs());
            }
            self.work[p] = 0.0;
            self.rows[r] = row;
        }
        // the remainder: zero at every pivot
        let mut best_any: Option<(usize, f64)> = None;
        let mut best_early: Option<(usize, f64)> = None;
        let mut rest = vec![];
        for &c in &self.touched {
            let v = self.work[c];
            self.work[c] = 0.0;
            if v == 0.0 || self.row_of.contains_key(&c) {
                continue;
            }
            rest.push((c, v));
            let a = v.abs();
            if best_any.is_none_or(|(_, b)| a > b) {
                best_any = Some((c, a));
            }
            if !self.late[c] && best_early.is_none_or(|(_, b)| a > b) {
                best_early = Some((c, a));
            }
        }
        let Some((c_any, a_any)) = best_any else {
            return Added::Dependent { remainder: 0.0 };
        };
        if !(a_any > DEPENDENT_TOL * scale) {
            return Added::Dependent {
                remainder: a_any / scale.max(f64::MIN_POSITIVE),
            };
        }
        let pivot = match best_early {
            Some((c, a)) if a >= PIVOT_THRESHOLD * a_any => c,
            _ => c_any,
        };
        rest.sort_by_key(|e| e.0);
        self.row_of.insert(pivot, self.rows.len());
        self.pivot_of.push(pivot);
        self.rows.push(rest);
        Added::Independent
    }
}

/// The rank of the rows of an m × n matrix given as triplets `(row, column, value)`
/// (rows added in index order), or `None` if an entry is not finite.
pub fn rank(
    nrows: usize,
    ncols: usize,
    entries: &[(usize, usize, f64)],
    late: &[usize],
) -> Option<usize> {
    let mut by_row: Vec<Vec<(usize, f64)>> = vec![vec![]; nrows];
    for &(r, c, v) in entries {
        by_row[r].push((c, v));
    }
    let mut b = RowBasis::new(ncols, late);
    for row in &by_row {
        if b.add(row) == Added::NonFinite {
            return None;
        }
    }
    Some(b.rank())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// splitmix64 in [−0.5, 0.5)
    fn rng(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = *seed;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }

    #[test]
    fn dependent_rows_are_found_in_order() {
        let mut b = RowBasis::new(4, &[]);
        assert_eq!(b.add(&[(0, 1.0), (1, 2.0)]), Added::Independent);
        assert_eq!(b.add(&[(1, 1.0), (2, -1.0)]), Added::Independent);
        // row0 − 2·row1 = (1, 0, 2, 0)
        match b.add(&[(0, 1.0), (2, 2.0)]) {
            Added::Dependent { remainder } => assert!(remainder < 1e-15),
            other => panic!("{other:?}"),
        }
        assert_eq!(b.add(&[(3, 5.0)]), Added::Independent);
        assert_eq!(b.rank(), 3);
        assert_eq!(b.add(&[(0, f64::NAN)]), Added::NonFinite);
        assert!(matches!(b.add(&[]), Added::Dependent { .. }));
    }

    /// Against the dense SVD rank on random sparse matrices with planted
    /// dependencies (combinations of earlier rows), hub-like dense columns included.
    #[test]
    fn rank_matches_the_dense_svd() {
        let mut seed = 7u64;
        for trial in 0..40 {
            let (m, n) = (6 + trial % 13, 30);
            let hub = [0, 1, 2, 3, 4, 5];
            let mut rows: Vec<Vec<(usize, f64)>> = vec![];
            for i in 0..m {
                let row = if i > 2 && rng(&mut seed) > 0.2 {
                    // a combination of two earlier rows
                    let (a, b) = (i / 2, i - 1);
                    let (fa, fb) = (rng(&mut seed), rng(&mut seed));
                    let mut d = vec![0.0; n];
                    for &(c, v) in &rows[a] {
                        d[c] += fa * v;
                    }
                    for &(c, v) in &rows[b] {
                        d[c] += fb * v;
                    }
                    d.iter()
                        .enumerate()
                        .filter(|e| *e.1 != 0.0)
                        .map(|(c, &v)| (c, v))
                        .collect()
                } else {
                    let mut r: Vec<(usize, f64)> =
                        hub.iter().map(|&c| (c, rng(&mut seed))).collect();
                    for _ in 0..3 {
                        let c = 6 + ((rng(&mut seed) + 0.5) * 24.0) as usize % 24;
                        r.push((c, rng(&mut seed)));
                    }
                    r
                };
                rows.push(row);
            }
            let entries: Vec<(usize, usize, f64)> = rows
                .iter()
                .enumerate()
                .flat_map(|(i, r)| r.iter().map(move |&(c, v)| (i, c, v)))
                .collect();
            let dense = faer::Mat::<f64>::from_fn(m, n, |i, j| {
                rows[i].iter().filter(|e| e.0 == j).map(|e| e.1).sum()
            });
            let s = dense.singular_values().unwrap();
            let tol = 1e-10 * s[0] * n as f64;
            let want = s.iter().filter(|&&x| x > tol).count();
            assert_eq!(rank(m, n, &entries, &hub), Some(want), "trial {trial}");
        }
    }

    /// A chain of many "blades" (each: two joints of six rows touching its bodies
    /// and the hub) stays linear: the basis rows keep a bounded support.
    #[test]
    fn a_thousand_blades_stay_sparse() {
        let blades = 1000;
        let n = 6 * (1 + 2 * blades);
        let mut b = RowBasis::new(n, &[0, 1, 2, 3, 4, 5]);
        let mut seed = 3u64;
        for k in 0..blades {
            let (p, q) = (6 * (1 + 2 * k), 6 * (2 + 2 * k));
            for i in 0..6 {
                let mut r: Vec<(usize, f64)> = (0..6).map(|h| (h, rng(&mut seed))).collect();
                r.push((p + i, 1.0));
                assert_eq!(b.add(&r), Added::Independent);
                let r2 = vec![(p + i, -1.0), (q + i, 1.0), ((i + 1) % 6, 0.3)];
                assert_eq!(b.add(&r2), Added::Independent);
            }
        }
        assert_eq!(b.rank(), 12 * blades);
        let widest = b.rows.iter().map(|r| r.len()).max().unwrap();
        assert!(widest <= 16, "fill grew to {widest} entries per row");
    }
}
