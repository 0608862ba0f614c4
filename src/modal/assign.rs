//! The assignment problem (Hungarian algorithm, Kuhn 1955 / Munkres 1957, in the
//! shortest-augmenting-path form with dual potentials): given an r × c cost matrix,
//! the one-to-one assignment of rows to columns of least total cost. With r ≤ c
//! every row is assigned; with r > c every column. O(min(r,c)² · max(r,c)).

/// The least-cost assignment: `result[i] = Some(j)` for the column of row `i`.
/// Costs must be finite.
pub fn assign(cost: &[Vec<f64>]) -> Vec<Option<usize>> {
    let r = cost.len();
    let c = cost.first().map_or(0, |row| row.len());
    if r == 0 || c == 0 {
        return vec![None; r];
    }
    if r > c {
        // solve the transpose: columns to rows
        let t: Vec<Vec<f64>> = (0..c)
            .map(|j| (0..r).map(|i| cost[i][j]).collect())
            .collect();
        let cols = assign(&t);
        let mut out = vec![None; r];
        for (j, i) in cols.into_iter().enumerate() {
            if let Some(i) = i {
                out[i] = Some(j);
            }
        }
        return out;
    }
    // rows 1..=r, columns 1..=c (index 0: the virtual start)
    let inf = f64::INFINITY;
    let mut u = vec![0.0; r + 1];
    let mut v = vec![0.0; c + 1];
    let mut owner = vec![0usize; c + 1]; // row assigned to column j (0: none)
    let mut way = vec![0usize; c + 1];
    for i in 1..=r {
        owner[0] = i;
        let mut j0 = 0;
        let mut min_to = vec![inf; c + 1];
        let mut used = vec![false; c + 1];
        loop {
            used[j0] = true;
            let i0 = owner[j0];
            let mut delta = inf;
            let mut j1 = 0;
            for j in 1..=c {
                if used[j] {
                    continue;
                }
                let reduced = cost[i0 - 1][j - 1] - u[i0] - v[j];
                if reduced < min_to[j] {
                    min_to[j] = reduced;
                    way[j] = j0;
                }
                if min_to[j] < delta {
                    delta = min_to[j];
                    j1 = j;
                }
            }
            for j in 0..=c {
                if used[j] {
                    u[owner[j]] += delta;
                    v[j] -= delta;
                } else {
                    min_to[j] -= delta;
                }
            }
            j0 = j1;
            if owner[j0] == 0 {
                break;
            }
        }
        loop {
            let j1 = way[j0];
            owner[j0] = owner[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    let mut out = vec![None; r];
    for j in 1..=c {
        if owner[j] > 0 {
            out[owner[j] - 1] = Some(j - 1);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exhaustive minimum over all injections rows → columns (small sizes).
    fn brute(cost: &[Vec<f64>]) -> f64 {
        fn go(cost: &[Vec<f64>], i: usize, used: &mut Vec<bool>) -> f64 {
            if i == cost.len() {
                return 0.0;
            }
            let mut best = f64::INFINITY;
            for j in 0..used.len() {
                if !used[j] {
                    used[j] = true;
                    best = best.min(cost[i][j] + go(cost, i + 1, used));
                    used[j] = false;
                }
            }
            best
        }
        let mut used = vec![false; cost[0].len()];
        go(cost, 0, &mut used)
    }

    fn total(cost: &[Vec<f64>], a: &[Option<usize>]) -> f64 {
        a.iter()
            .enumerate()
            .filter_map(|(i, j)| j.map(|j| cost[i][j]))
            .sum()
    }

    #[test]
    fn matches_exhaustive_search_on_pseudo_random_matrices() {
        // a fixed linear congruential sequence: deterministic, no dependency
        let mut s: u64 = 12345;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for (r, c) in [
            (1, 1),
            (2, 3),
            (3, 3),
            (4, 6),
            (5, 5),
            (6, 7),
            (7, 7),
            (6, 4),
        ] {
            for _ in 0..20 {
                let cost: Vec<Vec<f64>> =
                    (0..r).map(|_| (0..c).map(|_| next()).collect()).collect();
                let a = assign(&cost);
                let cols: Vec<usize> = a.iter().flatten().copied().collect();
                let mut dedup = cols.clone();
                dedup.sort_unstable();
                dedup.dedup();
                assert_eq!(dedup.len(), cols.len(), "one-to-one");
                assert_eq!(cols.len(), r.min(c));
                let want = if r <= c {
                    brute(&cost)
                } else {
                    let t: Vec<Vec<f64>> = (0..c)
                        .map(|j| (0..r).map(|i| cost[i][j]).collect())
                        .collect();
                    brute(&t)
                };
                assert!((total(&cost, &a) - want).abs() < 1e-12, "{r}x{c}");
            }
        }
    }

    #[test]
    fn greedy_would_fail_here() {
        // row 0 prefers column 0, but the optimum gives it column 1
        let cost = vec![vec![0.0, 0.1], vec![0.05, 10.0]];
        assert_eq!(assign(&cost), vec![Some(1), Some(0)]);
    }
}
