//! Sparse LU for the arrow-shaped matrices of the floating-frame formulation.
//!
//! Every blade node's translation depends on the hub rotation (`δx_N = δr_H −
//! R_H P̃ δθ_H + …`, Eq. 4), so the hub rows and columns of `K`, `M`, `R_i` — and of
//! the Newton matrix `[K C_qᵀ; C_q 0]` and of `A − σE` — are dense: the matrix is an
//! *arrow*. faer's sparse LU with partial pivoting bounds its fill by the structure
//! of `AᵀA` (column elimination tree, George–Ng), which a single dense row makes
//! dense: the factorization becomes O(n³) (measured: 11 s for `A − σE` of order
//! 11 000 with 300 elements per blade).
//!
//! [`SparseLu`] therefore splits the indices into a small *border* `D` (rows or
//! columns with more than `max(64, 8√N)` entries, closed so that no remaining row
//! or column is left empty) and the rest `S`, and factors by blocks
//!
//! ```text
//! A = ┌ B  F ┐  (B = A_SS sparse, F = A_SD, G = A_DS, H = A_DD),
//!     └ G  H ┘
//! Schur complement  Σ = H − G B⁻¹F  (|D| × |D|, dense LU),
//! A x = b:  y = B⁻¹ b_S,  x_D = Σ⁻¹ (b_D − G y),  x_S = y − (B⁻¹F) x_D.
//! ```
//!
//! Setup costs one sparse LU of B plus |D| solves; a solve costs one solve with B
//! plus O(|S|·|D|). If there is no border, or the bordered factorization fails a
//! residual check on a seeded random right-hand side, the plain faer LU of A is
//! used instead.

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{SparseColMat, SparseColMatRef, SymbolicSparseColMat};
use faer::{c64, Mat, MatMut};

use super::banded_lu::{BandOrder, BandedLu};

/// Scalars of [`SparseLu`]: `f64` and `c64`.
pub trait Scalar:
    faer::traits::ComplexField
    + Copy
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::AddAssign
    + std::ops::SubAssign
    + std::ops::MulAssign
    + PartialEq
    + Send
    + Sync
    + 'static
{
    fn zero() -> Self;
    fn from_f64(x: f64) -> Self;
    fn modulus(self) -> f64;
    /// `1 / self`.
    fn recip(self) -> Self;
}

impl Scalar for f64 {
    fn zero() -> Self {
        0.0
    }
    fn from_f64(x: f64) -> Self {
        x
    }
    fn modulus(self) -> f64 {
        self.abs()
    }
    fn recip(self) -> Self {
        1.0 / self
    }
}

impl Scalar for c64 {
    fn zero() -> Self {
        c64::new(0.0, 0.0)
    }
    fn from_f64(x: f64) -> Self {
        c64::new(x, 0.0)
    }
    fn modulus(self) -> f64 {
        self.norm()
    }
    fn recip(self) -> Self {
        c64::new(1.0, 0.0) / self
    }
}

/// Errors of [`SparseLu::new`] (faer's message kept as text).
#[derive(Debug, thiserror::Error)]
pub enum SparseLuError {
    #[error("structurally singular matrix (pivot {0})")]
    StructurallySingular(usize),
    #[error("sparse LU failed: {0}")]
    Failed(String),
}

fn map_lu(e: faer::sparse::linalg::LuError) -> SparseLuError {
    match e {
        faer::sparse::linalg::LuError::SymbolicSingular { index } => {
            SparseLuError::StructurallySingular(index)
        }
        other => SparseLuError::Failed(format!("{other:?}")),
    }
}

/// The LU of a sparse block: faer's general sparse LU, or the band LU after RCM
/// ([`SymbolicReuse::banded`]).
enum BlockLu<T: Scalar> {
    Faer(Box<Lu<usize, T>>),
    Banded(BandedLu<T>),
}

impl<T: Scalar> BlockLu<T> {
    fn solve_in_place(&self, rhs: MatMut<'_, T>) {
        match self {
            Self::Faer(lu) => lu.solve_in_place(rhs),
            Self::Banded(lu) => lu.solve_in_place(rhs),
        }
    }
    fn solve_transpose_in_place(&self, rhs: MatMut<'_, T>) {
        match self {
            Self::Faer(lu) => lu.solve_transpose_in_place(rhs),
            Self::Banded(lu) => lu.solve_transpose_in_place(rhs),
        }
    }
}

struct Bordered<T: Scalar> {
    /// Original index of every position of S, then of D.
    s_idx: Vec<usize>,
    d_idx: Vec<usize>,
    b: BlockLu<T>,
    /// `G = A_DS` (|D| × |S|).
    g: SparseColMat<usize, T>,
    /// `B⁻¹F` (|S| × |D|).
    x: Mat<T>,
    schur: faer::linalg::solvers::PartialPivLu<T>,
}

enum Inner<T: Scalar> {
    Plain(Box<BlockLu<T>>),
    Bordered(Box<Bordered<T>>),
}

/// Sparse LU of a square matrix, bordered for arrow-shaped matrices (module docs).
pub struct SparseLu<T: Scalar> {
    n: usize,
    inner: Inner<T>,
}

/// Indices whose row or column has more than `max(64, 8√N)` stored entries, closed
/// under "a row or column of the remaining block would be empty".
pub fn dense_border<T: Scalar>(a: SparseColMatRef<'_, usize, T>) -> Vec<usize> {
    let n = a.nrows();
    dense_border_above(a, 64usize.max((8.0 * (n as f64).sqrt()) as usize))
}

/// [`dense_border`] with the threshold `thr` on the stored entries of a row or column.
fn dense_border_above<T: Scalar>(a: SparseColMatRef<'_, usize, T>, thr: usize) -> Vec<usize> {
    let n = a.nrows();
    let mut rdeg = vec![0usize; n];
    let mut cdeg = vec![0usize; n];
    for (j, cd) in cdeg.iter_mut().enumerate() {
        for &i in a.row_idx_of_col_raw(j) {
            rdeg[i] += 1;
            *cd += 1;
        }
    }
    let mut border: Vec<bool> = (0..n).map(|i| rdeg[i] > thr || cdeg[i] > thr).collect();
    if !border.iter().any(|&b| b) {
        return vec![];
    }
    loop {
        // entries of each row / column inside the S × S block
        let mut rin = vec![0usize; n];
        let mut cin = vec![0usize; n];
        for j in (0..n).filter(|&j| !border[j]) {
            for &i in a.row_idx_of_col_raw(j) {
                if !border[i] {
                    rin[i] += 1;
                    cin[j] += 1;
                }
            }
        }
        let mut changed = false;
        for i in 0..n {
            if !border[i] && (rin[i] == 0 || cin[i] == 0) {
                border[i] = true;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    (0..n).filter(|&i| border[i]).collect()
}

/// Entries of a row or column above which it joins the border for the band LU
/// ([`SymbolicReuse::banded`]).
const BAND_BORDER: usize = 48;

/// Largest border handled by the bordered factorization (beyond it: plain LU).
const MAX_BORDER: usize = 400;

impl<T: Scalar> SparseLu<T> {
    /// Factors `a` (square).
    pub fn new(a: SparseColMatRef<'_, usize, T>) -> Result<Self, SparseLuError> {
        Self::new_reusing(a, &mut SymbolicReuse::default())
    }

    /// [`SparseLu::new`], reusing the symbolic analysis (fill-reducing ordering and
    /// elimination structure) kept in `reuse` when the sparse block to factor has the
    /// structure of the last one (a Newton iteration, a sweep: the same model at
    /// other values), and keeping the new one otherwise. The factorization is the
    /// one [`SparseLu::new`] computes, bitwise: faer's symbolic analysis reads the
    /// structure only.
    pub fn new_reusing(
        a: SparseColMatRef<'_, usize, T>,
        reuse: &mut SymbolicReuse,
    ) -> Result<Self, SparseLuError> {
        let n = a.nrows();
        assert_eq!(a.ncols(), n, "SparseLu: the matrix must be square");
        // the band LU needs the hub rows and columns out of the band even where they
        // are not dense enough for the general sparse LU's border (a few hundred DOFs:
        // every node row has ≤ 3 nodes' DOFs plus joint multipliers, far below 48)
        let border = if reuse.prefer_band {
            dense_border_above(a, BAND_BORDER)
        } else {
            dense_border(a)
        };
        if !border.is_empty() && border.len() <= MAX_BORDER && border.len() < n / 4 {
            if let Some(b) = Self::bordered(a, &border, reuse) {
                let lu = Self {
                    n,
                    inner: Inner::Bordered(Box::new(b)),
                };
                if lu.check(a) {
                    return Ok(lu);
                }
            }
        }
        Ok(Self {
            n,
            inner: Inner::Plain(Box::new(reuse.lu(a).map_err(map_lu)?)),
        })
    }

    /// Order of the matrix.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Size of the border (0: plain LU).
    pub fn border_size(&self) -> usize {
        match &self.inner {
            Inner::Plain(_) => 0,
            Inner::Bordered(b) => b.d_idx.len(),
        }
    }

    fn bordered(
        a: SparseColMatRef<'_, usize, T>,
        border: &[usize],
        reuse: &mut SymbolicReuse,
    ) -> Option<Bordered<T>> {
        let n = a.nrows();
        // position of every index inside S or D
        const NONE: usize = usize::MAX;
        let mut in_d = vec![NONE; n];
        for (k, &i) in border.iter().enumerate() {
            in_d[i] = k;
        }
        let s_idx: Vec<usize> = (0..n).filter(|&i| in_d[i] == NONE).collect();
        let mut in_s = vec![NONE; n];
        for (k, &i) in s_idx.iter().enumerate() {
            in_s[i] = k;
        }
        let (ns, nd) = (s_idx.len(), border.len());
        // B (S × S) and G (D × S) column by column: the maps to S and D are
        // increasing, so A's sorted columns stay sorted (no triplet sort)
        let (mut tf, mut th) = (vec![], vec![]);
        let (mut bp, mut bi, mut bv) = (vec![0usize], vec![], vec![]);
        let (mut gp, mut gi, mut gv) = (vec![0usize], vec![], vec![]);
        let mut sorted = true;
        for j in 0..n {
            let rows = a.row_idx_of_col_raw(j);
            sorted &= rows.windows(2).all(|w| w[0] < w[1]);
            for (&i, &v) in rows.iter().zip(a.val_of_col(j)) {
                match (in_s[i] != NONE, in_s[j] != NONE) {
                    (true, true) => {
                        bi.push(in_s[i]);
                        bv.push(v);
                    }
                    (true, false) => tf.push((in_s[i], in_d[j], v)),
                    (false, true) => {
                        gi.push(in_d[i]);
                        gv.push(v);
                    }
                    (false, false) => th.push((in_d[i], in_d[j], v)),
                }
            }
            if in_s[j] != NONE {
                bp.push(bi.len());
                gp.push(gi.len());
            }
        }
        if !sorted {
            return None;
        }
        let bm = SparseColMat::new(SymbolicSparseColMat::new_checked(ns, ns, bp, None, bi), bv);
        let b = reuse.lu(bm.as_ref()).ok()?;
        let g = SparseColMat::new(SymbolicSparseColMat::new_checked(nd, ns, gp, None, gi), gv);
        let mut x = Mat::<T>::zeros(ns, nd);
        for &(i, k, v) in &tf {
            x[(i, k)] += v;
        }
        b.solve_in_place(x.as_mut());
        if !(0..nd).all(|k| (0..ns).all(|i| x[(i, k)].modulus().is_finite())) {
            return None;
        }
        // Σ = H − G X
        let mut s = Mat::<T>::zeros(nd, nd);
        for &(i, k, v) in &th {
            s[(i, k)] += v;
        }
        for j in 0..ns {
            for (&i, &v) in g.row_idx_of_col_raw(j).iter().zip(g.val_of_col(j)) {
                for k in 0..nd {
                    let p = v * x[(j, k)];
                    s[(i, k)] -= p;
                }
            }
        }
        let schur = s.partial_piv_lu();
        Some(Bordered {
            s_idx,
            d_idx: border.to_vec(),
            b,
            g,
            x,
            schur,
        })
    }

    /// Residual check of a bordered factorization on a seeded right-hand side.
    fn check(&self, a: SparseColMatRef<'_, usize, T>) -> bool {
        let n = self.n;
        let mut state = 0x1234_5678_9ABC_DEF0u64;
        let b: Vec<T> = (0..n)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                T::from_f64((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5)
            })
            .collect();
        let mut x = b.clone();
        self.solve_in_place(MatMut::from_column_major_slice_mut(&mut x, n, 1));
        let mut r = b.clone();
        let mut anorm = vec![0.0; n];
        for (j, &xj) in x.iter().enumerate() {
            for (&i, &v) in a.row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
                r[i] -= v * xj;
                anorm[i] += v.modulus();
            }
        }
        let rn = r.iter().map(|v| v.modulus()).fold(0.0, f64::max);
        let xn = x.iter().map(|v| v.modulus()).fold(0.0, f64::max);
        let an = anorm.into_iter().fold(0.0, f64::max);
        let bn = b.iter().map(|v| v.modulus()).fold(0.0, f64::max);
        rn.is_finite() && rn <= 1e-8 * (an * xn + bn)
    }

    /// `rhs ← A⁻¹ rhs` (every column).
    pub fn solve_in_place(&self, mut rhs: MatMut<'_, T>) {
        assert_eq!(rhs.nrows(), self.n);
        match &self.inner {
            Inner::Plain(lu) => lu.solve_in_place(rhs),
            Inner::Bordered(bd) => {
                let (ns, nd, k) = (bd.s_idx.len(), bd.d_idx.len(), rhs.ncols());
                let mut y = Mat::<T>::from_fn(ns, k, |i, c| rhs[(bd.s_idx[i], c)]);
                let mut r = Mat::<T>::from_fn(nd, k, |i, c| rhs[(bd.d_idx[i], c)]);
                bd.b.solve_in_place(y.as_mut());
                // r ← b_D − G y
                for j in 0..ns {
                    for (&i, &v) in bd.g.row_idx_of_col_raw(j).iter().zip(bd.g.val_of_col(j)) {
                        for c in 0..k {
                            let p = v * y[(j, c)];
                            r[(i, c)] -= p;
                        }
                    }
                }
                bd.schur.solve_in_place(r.as_mut());
                // x_S = y − X x_D
                let xs = &y - &bd.x * &r;
                for c in 0..k {
                    for (i, &p) in bd.s_idx.iter().enumerate() {
                        rhs[(p, c)] = xs[(i, c)];
                    }
                    for (i, &p) in bd.d_idx.iter().enumerate() {
                        rhs[(p, c)] = r[(i, c)];
                    }
                }
            }
        }
    }
}

/// The symbolic LU of the last structure factored through it (see
/// [`SparseLu::new_reusing`]).
#[derive(Default)]
pub struct SymbolicReuse {
    /// Dimensions, column pointers and row indices of the analysed structure.
    structure: Option<(usize, usize, Vec<usize>, Vec<usize>)>,
    symbolic: Option<SymbolicLu<usize>>,
    /// Try the band LU after RCM first ([`SymbolicReuse::banded`]).
    prefer_band: bool,
    /// The RCM order of the analysed structure, if its band is narrow.
    band: Option<BandOrder>,
    /// Analyses reused / computed.
    pub reused: usize,
    pub analysed: usize,
}

impl SymbolicReuse {
    /// A reuse that factors the sparse block by the band LU of
    /// [`crate::linalg::banded_lu`] when reverse Cuthill–McKee makes it narrow (a
    /// blade chain: far cheaper than the general sparse LU at a few hundred DOFs),
    /// and by faer's sparse LU otherwise or if the band LU meets a zero pivot. Not
    /// used by the Newton solver yet: there it left the stiff-shaft limit of
    /// `tests/elastodyn_dofs.rs` at a ~1e-6 floor instead of converging.
    pub fn banded() -> Self {
        Self {
            prefer_band: true,
            ..Self::default()
        }
    }

    /// The LU of `m`, from the kept analysis when `m` has its structure.
    fn lu<T: Scalar>(
        &mut self,
        m: SparseColMatRef<'_, usize, T>,
    ) -> Result<BlockLu<T>, faer::sparse::linalg::LuError> {
        let st = m.symbolic();
        let same = self.structure.as_ref().is_some_and(|(r, c, p, i)| {
            (*r, *c) == (st.nrows(), st.ncols()) && p == st.col_ptr() && i == st.row_idx()
        });
        if !same {
            self.structure = Some((
                st.nrows(),
                st.ncols(),
                st.col_ptr().to_vec(),
                st.row_idx().to_vec(),
            ));
            self.symbolic = None;
            // a grown structure (a Newton iteration's new nonzeros) that still fits
            // the band of the kept order keeps it: no new RCM
            let keep = self.band.as_ref().is_some_and(|b| b.fits(m));
            if !keep {
                self.band = if self.prefer_band {
                    BandOrder::new(m)
                } else {
                    None
                };
            }
            self.analysed += 1;
        } else {
            self.reused += 1;
        }
        if let Some(order) = &self.band {
            if let Ok(lu) = BandedLu::new(m, order) {
                return Ok(BlockLu::Banded(lu));
            }
        }
        let symbolic = match &self.symbolic {
            Some(s) => s.clone(),
            None => {
                let s = SymbolicLu::try_new(st)?;
                self.symbolic = Some(s.clone());
                s
            }
        };
        Lu::try_new_with_symbolic(symbolic, m).map(|lu| BlockLu::Faer(Box::new(lu)))
    }
}

impl<T: Scalar> SparseLu<T> {
    /// `rhs ← A⁻ᵀ rhs` (every column) with the factors of `A` (no conjugation):
    /// the left solves of a two-sided eigensolver reuse the right factorization.
    /// Bordered: `Σᵀ x_D = b_D − Xᵀ b_S`, `x_S = B⁻ᵀ (b_S − Gᵀ x_D)` (module docs).
    pub fn solve_transpose_in_place(&self, mut rhs: MatMut<'_, T>) {
        assert_eq!(rhs.nrows(), self.n);
        match &self.inner {
            Inner::Plain(lu) => lu.solve_transpose_in_place(rhs),
            Inner::Bordered(bd) => {
                let (ns, nd, k) = (bd.s_idx.len(), bd.d_idx.len(), rhs.ncols());
                let bs = Mat::<T>::from_fn(ns, k, |i, c| rhs[(bd.s_idx[i], c)]);
                let bdv = Mat::<T>::from_fn(nd, k, |i, c| rhs[(bd.d_idx[i], c)]);
                // x_D = Σ⁻ᵀ (b_D − Xᵀ b_S)
                let mut xd = &bdv - bd.x.transpose() * &bs;
                bd.schur.solve_transpose_in_place(xd.as_mut());
                // x_S = B⁻ᵀ (b_S − Gᵀ x_D): column j of G dotted with x_D
                let mut xs = bs;
                for j in 0..ns {
                    for (&i, &v) in bd.g.row_idx_of_col_raw(j).iter().zip(bd.g.val_of_col(j)) {
                        for c in 0..k {
                            let p = v * xd[(i, c)];
                            xs[(j, c)] -= p;
                        }
                    }
                }
                bd.b.solve_transpose_in_place(xs.as_mut());
                for c in 0..k {
                    for (i, &p) in bd.s_idx.iter().enumerate() {
                        rhs[(p, c)] = xs[(i, c)];
                    }
                    for (i, &p) in bd.d_idx.iter().enumerate() {
                        rhs[(p, c)] = xd[(i, c)];
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::Triplet;

    /// An arrow matrix: tridiagonal block plus two dense rows and columns.
    fn arrow(n: usize) -> SparseColMat<usize, f64> {
        let mut t = vec![];
        for i in 0..n {
            t.push(Triplet::new(i, i, 4.0 + (i % 7) as f64));
            if i + 1 < n {
                t.push(Triplet::new(i, i + 1, -1.0));
                t.push(Triplet::new(i + 1, i, -1.5));
            }
        }
        for d in [0usize, n / 2] {
            for j in 0..n {
                if j != d {
                    t.push(Triplet::new(d, j, 0.01 * ((j % 5) as f64 - 2.0)));
                    t.push(Triplet::new(j, d, 0.02 * ((j % 3) as f64 - 1.0)));
                }
            }
        }
        SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
    }

    #[test]
    fn bordered_solve_matches_plain_lu() {
        let n = 3000;
        let a = arrow(n);
        let lu = SparseLu::new(a.as_ref()).unwrap();
        assert_eq!(lu.border_size(), 2);
        let b: Vec<f64> = (0..n).map(|i| ((i * 37) % 11) as f64 - 5.0).collect();
        let mut x = b.clone();
        lu.solve_in_place(MatMut::from_column_major_slice_mut(&mut x, n, 1));
        let mut y = b.clone();
        a.sp_lu()
            .unwrap()
            .solve_in_place(MatMut::from_column_major_slice_mut(&mut y, n, 1));
        let err = x
            .iter()
            .zip(&y)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-12, "{err}");
    }

    /// A factorization from a reused analysis solves bitwise as a fresh one, for the
    /// bordered and the plain path, and a changed structure is analysed again.
    #[test]
    fn reused_symbolic_analysis_gives_the_fresh_factorization() {
        let n = 600;
        let b: Vec<f64> = (0..n).map(|i| ((i * 37) % 11) as f64 - 5.0).collect();
        let solve = |lu: &SparseLu<f64>| {
            let mut x = b.clone();
            lu.solve_in_place(MatMut::from_column_major_slice_mut(&mut x, n, 1));
            x
        };
        let mut reuse = SymbolicReuse::default();
        for scale in [1.0, 1.5, -0.25] {
            let mut a = arrow(n);
            for v in a.val_mut() {
                *v *= scale;
            }
            let fresh = SparseLu::new(a.as_ref()).unwrap();
            let reused = SparseLu::new_reusing(a.as_ref(), &mut reuse).unwrap();
            assert_eq!(reused.border_size(), 2);
            assert_eq!(solve(&fresh), solve(&reused));
        }
        assert_eq!((reuse.analysed, reuse.reused), (1, 2));
        // no border (plain LU), another structure: analysed again, then reused
        let t: Vec<_> = (0..n)
            .flat_map(|i| {
                let mut v = vec![Triplet::new(i, i, 3.0 + (i % 5) as f64)];
                if i + 1 < n {
                    v.push(Triplet::new(i, i + 1, -1.0));
                    v.push(Triplet::new(i + 1, i, 0.5));
                }
                v
            })
            .collect();
        let a = SparseColMat::try_new_from_triplets(n, n, &t).unwrap();
        for _ in 0..2 {
            let reused = SparseLu::new_reusing(a.as_ref(), &mut reuse).unwrap();
            assert_eq!(reused.border_size(), 0);
            assert_eq!(solve(&SparseLu::new(a.as_ref()).unwrap()), solve(&reused));
        }
        assert_eq!((reuse.analysed, reuse.reused), (2, 3));
    }

    /// `Aᵀ x = b` through the factors of `A`, bordered and plain, against the
    /// residual of the transposed system.
    #[test]
    fn transposed_solve_inverts_the_transpose() {
        for n in [3000usize, 40] {
            let a = arrow(n);
            let lu = SparseLu::new(a.as_ref()).unwrap();
            assert_eq!(lu.border_size() > 0, n == 3000);
            let b: Vec<f64> = (0..2 * n).map(|i| ((i * 29) % 13) as f64 - 6.0).collect();
            let mut x = b.clone();
            lu.solve_transpose_in_place(MatMut::from_column_major_slice_mut(&mut x, n, 2));
            for c in 0..2 {
                // r = b − Aᵀx: (Aᵀx)_j = column j of A dotted with x
                let xc = &x[c * n..(c + 1) * n];
                let err = (0..n)
                    .map(|j| {
                        let ax: f64 = a
                            .row_idx_of_col_raw(j)
                            .iter()
                            .zip(a.val_of_col(j))
                            .map(|(&i, &v)| v * xc[i])
                            .sum();
                        (b[c * n + j] - ax).abs()
                    })
                    .fold(0.0, f64::max);
                assert!(err < 1e-11, "n = {n}, column {c}: {err}");
            }
        }
    }

    #[test]
    fn complex_and_small_matrices_use_a_working_factorization() {
        let t: Vec<_> = (0..10)
            .map(|i| Triplet::new(i, i, c64::new(1.0 + i as f64, 0.5)))
            .collect();
        let a = SparseColMat::try_new_from_triplets(10, 10, &t).unwrap();
        let lu = SparseLu::new(a.as_ref()).unwrap();
        assert_eq!(lu.border_size(), 0);
        let mut x = vec![c64::new(1.0, 0.0); 10];
        lu.solve_in_place(MatMut::from_column_major_slice_mut(&mut x, 10, 1));
        assert!((x[3] * c64::new(4.0, 0.5) - c64::new(1.0, 0.0)).norm() < 1e-15);
    }
}
