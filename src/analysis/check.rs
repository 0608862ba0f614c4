//! Stage 7, checks: the QZ cross-check of the free rotation values on the
//! constraint-free reduced pencil of every small block that holds them (the
//! residuals ‖(A − λE)x‖ of every pair are computed by the solvers themselves).
//!
//! A pencil already cross-checked in the same run checks nothing new: with a
//! [`QzMemo`] its QZ values are taken from the first check (e.g. the rows of a paper
//! table at Ω = 0, where K_i and R_i vanish and rows that differ only in them have
//! the same pencil). The memo is keyed by the exact entries of the block's dense
//! M, R, K, C_q and its cyclic coordinates, from which [`qz_reduced`] computes
//! everything, so a memoized value is bitwise the one a fresh QZ computes.

use super::reduce::Reduced;
use super::AnalysisOptions;
use crate::eigen::dense::{qz_reduced, EigenError, Spectrum};
use crate::system::SecondOrder;
use faer::c64;
use std::collections::hash_map::RandomState;
use std::hash::{BuildHasher, Hasher};
use std::sync::Mutex;

/// Most pencils a [`QzMemo`] keeps (the oldest is dropped first); an entry holds
/// the 2·n values of one block (a few kB).
pub const MAX_MEMO_PENCILS: usize = 256;

/// What identifies a block: a 128-bit keyed digest of its dense matrices' bits
/// and cyclic coordinates, and its sizes (compared exactly). As for
/// [`crate::operating_point::OperatingPointCache`], a false match needs two
/// different pencils with the same sizes and 128-bit digest under keys random per
/// run: not a practical risk.
#[derive(Clone, Copy, Debug, PartialEq)]
struct PencilKey {
    digest: [u64; 2],
    n: usize,
    m: usize,
}

/// The QZ values of the pencils cross-checked in one run, shared by its threads.
#[derive(Default)]
pub struct QzMemo {
    hashers: [RandomState; 2],
    inner: Mutex<MemoEntries>,
}

#[derive(Default)]
struct MemoEntries {
    entries: std::collections::VecDeque<(PencilKey, Vec<c64>)>,
    hits: usize,
    solves: usize,
}

impl QzMemo {
    pub fn new() -> Self {
        Self::default()
    }

    /// (pencils answered from the memo, pencils solved).
    pub fn counts(&self) -> (usize, usize) {
        let s = self.inner.lock().unwrap_or_else(|e| e.into_inner());
        (s.hits, s.solves)
    }

    fn key(&self, p: &SecondOrder, cyclic: &[usize]) -> PencilKey {
        let mut h = [
            self.hashers[0].build_hasher(),
            self.hashers[1].build_hasher(),
        ];
        let mut write = |x: u64| h.iter_mut().for_each(|h| h.write_u64(x));
        for t in [&p.mass, &p.damping, &p.stiffness, &p.cq] {
            let d = t.to_dense();
            write(d.nrows() as u64);
            write(d.ncols() as u64);
            for j in 0..d.ncols() {
                for i in 0..d.nrows() {
                    write(d[(i, j)].to_bits());
                }
            }
        }
        write(cyclic.len() as u64);
        cyclic.iter().for_each(|&c| write(c as u64));
        let [a, b] = h;
        PencilKey {
            digest: [a.finish(), b.finish()],
            n: p.n(),
            m: p.m(),
        }
    }

    /// [`qz_reduced`]`(p, cyclic)`, from the memo when the same pencil was solved
    /// before in this run. Two threads asking for the same new pencil at once both
    /// solve it (with the same result).
    pub fn qz_reduced(&self, p: &SecondOrder, cyclic: &[usize]) -> Result<Vec<c64>, EigenError> {
        let key = self.key(p, cyclic);
        let lock = || self.inner.lock().unwrap_or_else(|e| e.into_inner());
        {
            let mut s = lock();
            if let Some(v) = s.entries.iter().find(|e| e.0 == key).map(|e| e.1.clone()) {
                s.hits += 1;
                return Ok(v);
            }
        }
        let v = qz_reduced(p, cyclic)?;
        let mut s = lock();
        s.solves += 1;
        if !s.entries.iter().any(|e| e.0 == key) {
            if s.entries.len() >= MAX_MEMO_PENCILS {
                s.entries.pop_front();
            }
            s.entries.push_back((key, v.clone()));
        }
        Ok(v)
    }
}

/// Input: the reduced system and the free rotation values. Output: the largest
/// distance of a free rotation value to the nearest QZ eigenvalue of the blocks with
/// free hub DOFs and at most `opts.qz_max_size` structural DOFs (from `memo` when
/// given and the block was solved before); `None` when `qz_max_size` is 0 or no
/// block is that small.
pub fn qz_deviation(
    r: &Reduced,
    free_rotation: &[c64],
    opts: &AnalysisOptions,
    memo: Option<&QzMemo>,
) -> Result<Option<f64>, EigenError> {
    if opts.qz_max_size == 0 {
        return Ok(None);
    }
    let so = &r.system;
    let mut all = vec![];
    for (dofs, rows) in so.components(opts.coupling_tol) {
        // cross-check the blocks that hold the free rotation mode
        if dofs.len() <= opts.qz_max_size && dofs.iter().any(|x| r.hub_free.contains(x)) {
            let local: Vec<usize> = r
                .cyclic
                .iter()
                .filter_map(|c| dofs.iter().position(|d| d == c))
                .collect();
            let block = so.subsystem(&dofs, &rows);
            all.extend(match memo {
                Some(m) => m.qz_reduced(&block, &local)?,
                None => qz_reduced(&block, &local)?,
            });
        }
    }
    if all.is_empty() {
        return Ok(None);
    }
    Ok(Some(
        free_rotation
            .iter()
            .map(|l| {
                all.iter()
                    .map(|q| (q - l).norm())
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max),
    ))
}

/// Largest accepted [`qz_deviation`] [1/s]: `10·√(ε‖A‖/‖E‖) + 1e-10·max|λ|` over the
/// free rotation values — ten times the accuracy of a defective (Jordan) eigenvalue,
/// the worst either solver can attain on these values (measured on the paper's
/// tables: deviations up to 1.8e-4 1/s against a bound of 2.9e-4 1/s).
pub fn qz_tolerance(s: &Spectrum, free_rotation: &[c64]) -> f64 {
    let lmax = free_rotation.iter().map(|l| l.norm()).fold(0.0, f64::max);
    10.0 * s.jordan_accuracy() + 1e-10 * lmax
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::Triplets;

    /// An oscillator ÿ + 0.5ẏ + k y = 0 with a second, undamped one.
    fn pencil(k: f64) -> SecondOrder {
        let mut m = Triplets::new(2, 2);
        m.push(0, 0, 1.0);
        m.push(1, 1, 2.0);
        let mut r = Triplets::new(2, 2);
        r.push(0, 0, 0.5);
        let mut s = Triplets::new(2, 2);
        s.push(0, 0, k);
        s.push(1, 1, 3.0);
        SecondOrder {
            mass: m,
            damping: r,
            stiffness: s,
            cq: Triplets::new(0, 2),
        }
    }

    /// The same pencil (here with an explicit zero entry more: the same dense
    /// matrices) is answered from the memo with bitwise the fresh values; another
    /// pencil is solved.
    #[test]
    fn memo_answers_the_same_pencil_bitwise() {
        let memo = QzMemo::new();
        let fresh = qz_reduced(&pencil(4.0), &[]).unwrap();
        let first = memo.qz_reduced(&pencil(4.0), &[]).unwrap();
        let mut same = pencil(4.0);
        same.damping.push(1, 1, 0.0);
        let again = memo.qz_reduced(&same, &[]).unwrap();
        let bits = |v: &[c64]| {
            v.iter()
                .flat_map(|z| [z.re.to_bits(), z.im.to_bits()])
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&fresh), bits(&first));
        assert_eq!(bits(&fresh), bits(&again));
        assert_eq!(memo.counts(), (1, 1));
        let other = memo.qz_reduced(&pencil(5.0), &[]).unwrap();
        assert_ne!(bits(&other), bits(&fresh));
        assert_eq!(memo.counts(), (1, 2));
    }
}
