//! Dense eigensolvers of the descriptor pencil.
//!
//! * [`deflated`] (main path): the constraints are removed first — with `N` an
//!   orthonormal basis of null(C_q) and `z = N y`, the multiplier term vanishes and
//!   `M_r ÿ + R_r ẏ + K_r y = 0` (`X_r = NᵀXN`) has a regular first-order pencil,
//!   solved by a dense shift-and-invert of its Ruiz-balanced form with faer's
//!   Schur-based `eigen` ([`super::shift_invert`]: not the state matrix
//!   `S = [0 I; −M_r⁻¹K_r −M_r⁻¹R_r]`, whose norm on stiff models spoils the low
//!   modes). No infinite eigenvalue appears: the full pencil's `2n+m` eigenvalues
//!   are the `2(n−r)` finite ones returned here plus `m + 2r` infinite ones
//!   (r = rank C_q). Each pair is lifted back to the full pencil (z = N y, ż = λz,
//!   γ by least squares), its backward error `‖(A−λE)x‖ / ((‖A‖+|λ|‖E‖)‖x‖)` kept,
//!   and checked: refined by inverse iteration where needed, an error above
//!   [`super::inverse_iteration::BACKWARD_ERROR_TOL`] ([`super::inverse_iteration`]).
//!   [`Refine::Lowest`] limits the refinement and the check to the low pairs a
//!   caller uses ([`deflated_refining`]).
//! * [`qz`] (cross-check): faer's QZ on the full pencil. Infinite eigenvalues are not
//!   classified by `β == 0` (faer misreports part of them as huge finite values);
//!   the caller keeps the finite ones below a magnitude threshold.

mod certify;
mod qz_values;

use super::shift_invert::reduced_pencil_eigen;
use crate::system::SecondOrder;
use faer::{c64, Mat};

/// `x` in four significant digits, scientific outside [1e-3, 1e6), no trailing
/// zeros (the eigen layer does not use `crate::math`), for messages.
fn short(x: f64) -> String {
    let trim = |m: &str| {
        if m.contains('.') {
            m.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            m.to_string()
        }
    };
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    if (1e-3..1e6).contains(&x.abs()) {
        let digits = (3 - x.abs().log10().floor() as i32).clamp(0, 6) as usize;
        return trim(&format!("{x:.digits$}"));
    }
    let s = format!("{x:.3e}");
    match s.split_once('e') {
        Some((m, e)) => format!("{}e{e}", trim(m)),
        None => s,
    }
}

/// `re ± im i` with [`short`] parts, for messages.
fn short_c(z: c64) -> String {
    let sign = if z.im < 0.0 { '−' } else { '+' };
    format!("{} {sign} {}i", short(z.re), short(z.im.abs()))
}

/// Errors of the dense eigensolvers.
#[derive(Debug, thiserror::Error)]
pub enum EigenError {
    #[error("eigen decomposition failed: {0}")]
    Decomposition(String),
    #[error("the dense eigensolver did not converge on a {size}×{size} state matrix (faer's Schur iteration reached its iteration limit, also after balancing); the model is too badly scaled (e.g. stiffnesses or inertias many orders of magnitude apart)")]
    Stalled { size: usize },
    #[error("non-finite value in the dense eigensolve: {what}")]
    NonFinite { what: String },
    #[error("coordinate {coordinate} is not cyclic: its stiffness column has 1-norm {stiffness:.3e} and its constraint column {constraint:.3e} (both must be exactly zero to deflate it)")]
    NotCyclic {
        coordinate: usize,
        stiffness: f64,
        constraint: f64,
    },
    #[error("the reduced mass matrix is singular (smallest/largest eigenvalue {ratio:.2e}): massless unconstrained DOFs")]
    SingularMass { ratio: f64 },
    #[error("massless DOFs: {0}")]
    Massless(#[from] super::massless::MasslessError),
    #[error("failed residual check: the eigenpair λ = {} has backward error {} > {} ({} on the balanced pencil), after {refined}; the eigenvalues of this model cannot be trusted", short_c(*lambda), short(*backward_error), short(super::inverse_iteration::BACKWARD_ERROR_TOL), short(*balanced_backward_error))]
    Inaccurate {
        lambda: c64,
        backward_error: f64,
        balanced_backward_error: f64,
        /// What was tried: "inverse-iteration refinement" or "no refinement".
        refined: &'static str,
    },
}

/// Which pairs of the dense path are refined by inverse iteration and checked
/// against [`super::inverse_iteration::BACKWARD_ERROR_TOL`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Refine {
    /// Every pair (default): no pair with a failed residual check is returned.
    #[default]
    All,
    /// Only the `k` pairs of smallest |λ| of each block (ties by
    /// [`super::by_magnitude`]), for callers that use only low modes (the
    /// time-domain checks: the free rotation pair, the lowest blade modes). Those
    /// are refined and checked exactly as with [`Refine::All`] (the same values,
    /// bitwise: each pair is refined on its own); the others keep their dense
    /// value and backward error ([`Spectrum::residuals`]) where that passes the
    /// check, and are left out of the spectrum where it does not (the spectrum is
    /// then partial: every reported pair passes the residual check either way).
    Lowest(usize),
}

/// Eigenpairs of the pencil.
#[derive(Clone, Debug)]
pub struct Spectrum {
    /// Finite eigenvalues λ [1/s], sorted by |λ|.
    pub eigenvalues: Vec<c64>,
    /// Structural part z of each eigenvector (unit 2-norm), full coordinates.
    pub vectors: Vec<Vec<c64>>,
    /// Residual on the full pencil of each pair.
    pub residuals: Vec<f64>,
    /// Accuracy |δλ| [1/s] of each eigenvalue where the solver computed a
    /// condition-aware one: the dense path, every pair (two-sided, componentwise
    /// condition, cluster bound: [`certify`]; infinite where no certificate could be
    /// made). Empty where the solver leaves the accuracy to its own diagnostics
    /// (the Krylov–Schur paths: `KrylovResult::attainable_accuracy`).
    pub accuracy: Vec<f64>,
    /// Number of finite eigenvalues `2(n − r − n₀)` and infinite ones `m + 2r + 2n₀`
    /// of the full pencil (n₀ massless directions, condensed by [`super::massless`]).
    pub finite_count: usize,
    pub infinite_count: usize,
    /// Rank r of C_q.
    pub constraint_rank: usize,
    /// ∞-norms of A and E of the descriptor pencil.
    pub norm_a: f64,
    pub norm_e: f64,
}

impl Spectrum {
    /// Attainable accuracy of a defective (2×2 Jordan) eigenvalue: `√(ε ‖A‖/‖E‖)`.
    pub fn jordan_accuracy(&self) -> f64 {
        (f64::EPSILON * self.norm_a / self.norm_e.max(f64::MIN_POSITIVE)).sqrt()
    }
}

fn norm_inf(m: &Mat<f64>) -> f64 {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Null-space basis of `cq` (m × n) and its rank, plus the SVD factors for the
/// least-squares multiplier solve.
struct NullSpace {
    basis: Mat<f64>,
    rank: usize,
    u: Mat<f64>,
    s: Vec<f64>,
    v: Mat<f64>,
}

fn null_space(cq: &Mat<f64>) -> Result<NullSpace, EigenError> {
    let (m, n) = (cq.nrows(), cq.ncols());
    if m == 0 {
        return Ok(NullSpace {
            basis: Mat::identity(n, n),
            rank: 0,
            u: Mat::zeros(0, 0),
            s: vec![],
            v: Mat::identity(n, n),
        });
    }
    let svd = cq
        .svd()
        .map_err(|e| EigenError::Decomposition(format!("SVD of C_q: {e:?}")))?;
    let s: Vec<f64> = (0..m.min(n)).map(|i| svd.S()[i]).collect();
    let smax = s.first().copied().unwrap_or(0.0);
    let tol = 1e-10 * smax.max(1e-300) * (m.max(n) as f64);
    let rank = s.iter().filter(|&&x| x > tol).count();
    let v = svd.V().to_owned();
    let basis = v.subcols(rank, n - rank).to_owned();
    Ok(NullSpace {
        basis,
        rank,
        u: svd.U().to_owned(),
        s,
        v,
    })
}

/// The constraint-free reduced system `X_r = NᵀXN`.
struct Reduced {
    ns: NullSpace,
    nb: Mat<f64>,
    mr: Mat<f64>,
    kr: Mat<f64>,
    rr: Mat<f64>,
}

fn reduce(p: &SecondOrder, cyclic: &[usize]) -> Result<Reduced, EigenError> {
    let (mm, rr, kk, cq) = (
        p.mass.to_dense(),
        p.damping.to_dense(),
        p.stiffness.to_dense(),
        p.cq.to_dense(),
    );
    let ns = null_space(&cq)?;
    // A seeded random rotation of the reduced basis: the spectrum is unchanged, but
    // the exact block structure of MBC-decoupled pencils (which made faer's Schur
    // iteration stall on some of them) is removed. Deterministic: same seed each call.
    let seed = 0x005E_ED0F_F1A7;
    let nb = if cyclic.is_empty() {
        &ns.basis * random_orthogonal(ns.basis.ncols(), seed)
    } else {
        let n = p.n();
        for &c in cyclic {
            let col_norm = |x: &Mat<f64>| (0..x.nrows()).map(|i| x[(i, c)].abs()).sum::<f64>();
            let (kc, cc) = (col_norm(&kk), col_norm(&cq));
            if kc != 0.0 || cc != 0.0 {
                return Err(EigenError::NotCyclic {
                    coordinate: c,
                    stiffness: kc,
                    constraint: cc,
                });
            }
        }
        // null(C_q) = span(e_c, c ∈ cyclic) ⊕ null(C_q without those columns)
        let others: Vec<usize> = (0..n).filter(|j| !cyclic.contains(j)).collect();
        let cq_minus = Mat::from_fn(cq.nrows(), others.len(), |i, j| cq[(i, others[j])]);
        let nm = null_space(&cq_minus)?;
        let rot = &nm.basis * random_orthogonal(nm.basis.ncols(), seed);
        let kc = cyclic.len();
        let mut nb = Mat::<f64>::zeros(n, kc + rot.ncols());
        for (j, &c) in cyclic.iter().enumerate() {
            nb[(c, j)] = 1.0;
        }
        for (i, &o) in others.iter().enumerate() {
            for j in 0..rot.ncols() {
                nb[(o, kc + j)] = rot[(i, j)];
            }
        }
        nb
    };
    let mr = nb.transpose() * &mm * &nb;
    let kr = nb.transpose() * &kk * &nb;
    let rr = nb.transpose() * &rr * &nb;
    Ok(Reduced { ns, nb, mr, kr, rr })
}

/// QZ on the reduced first-order pencil `([0 I; −K_r −R_r], diag(I, M_r))` — a
/// cross-check of [`deflated`] by a different algorithm (no inverse of M_r, no
/// Hessenberg QR), free of infinite eigenvalues. Sorted by |λ|. With a `cyclic`
/// coordinate (see [`deflated_with`]) its known zero is deflated the same way.
pub fn qz_reduced(p: &SecondOrder, cyclic: &[usize]) -> Result<Vec<c64>, EigenError> {
    let r = reduce(p, cyclic)?;
    let nr = r.nb.ncols();
    let mut a = Mat::<f64>::zeros(2 * nr, 2 * nr);
    let mut e = Mat::<f64>::zeros(2 * nr, 2 * nr);
    for i in 0..nr {
        a[(i, nr + i)] = 1.0;
        e[(i, i)] = 1.0;
        for j in 0..nr {
            a[(nr + i, j)] = -r.kr[(i, j)];
            a[(nr + i, nr + j)] = -r.rr[(i, j)];
            e[(nr + i, nr + j)] = r.mr[(i, j)];
        }
    }
    // The deflated displacement states are replaced by decoupled dummy eigenvalues
    // far outside the spectrum (removed below) instead of being deleted: faer 0.24's
    // complex QZ panics on some odd orders (measured: a scratch-buffer assertion).
    let big = 1.0 + 2.0 * norm_inf(&a) + norm_inf(&e);
    let dummies: Vec<f64> = (0..cyclic.len()).map(|i| -big * (1.0 + i as f64)).collect();
    for (i, &d) in dummies.iter().enumerate() {
        for j in 0..2 * nr {
            a[(i, j)] = 0.0;
            a[(j, i)] = 0.0;
            e[(i, j)] = 0.0;
            e[(j, i)] = 0.0;
        }
        a[(i, i)] = d;
        e[(i, i)] = 1.0;
    }
    // QZ on the shifted pencil (A − σE, E), σ complex: the undamped pencils (ω = 0)
    // have a spectrum symmetric under λ → −λ and λ → λ̄, on which faer's complex QZ
    // was measured to iterate for seconds (5 s instead of 0.02 s); the shift breaks
    // both symmetries. λ = μ + σ.
    let sigma = c64::new(0.0137, 0.0291);
    // Only the values are needed: no eigenvectors (bitwise faer's values, see
    // [`qz_values`]).
    let ec = to_complex(&e);
    let ac = Mat::<c64>::from_fn(2 * nr, 2 * nr, |i, j| {
        c64::new(a[(i, j)], 0.0) - sigma * ec[(i, j)]
    });
    let mut out: Vec<c64> = qz_values::generalized_values(ac, ec)?
        .into_iter()
        .filter(|(_, be)| be.norm() > 0.0)
        .map(|(al, be)| al / be + sigma)
        .collect();
    for &d in &dummies {
        let k = (0..out.len())
            .min_by(|&i, &j| (out[i] - d).norm().total_cmp(&(out[j] - d).norm()))
            .expect("the dummy eigenvalue is among them");
        out[k] = c64::new(0.0, 0.0);
    }
    out.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
    Ok(out)
}

/// The main dense path (see the module docs).
pub fn deflated(p: &SecondOrder) -> Result<Spectrum, EigenError> {
    deflated_with(p, &[])
}

/// [`deflated`] with optional `cyclic` coordinates c: ones whose stiffness and constraint columns are
/// exactly zero (`K e_c = 0`, `C_q e_c = 0`; see
/// [`SecondOrder::with_mode_coordinate`]). Its displacement state then has a zero
/// column in the state matrix: λ = 0 with eigenvector `e_c` is known exactly and is
/// deflated (row and column removed) before the Schur decomposition, so the rest of
/// the spectrum — including the second eigenvalue of the free rotation pair, now
/// simple — is computed to the accuracy of a simple eigenvalue instead of the
/// `√(ε‖A‖)` of a defective one.
pub fn deflated_with(p: &SecondOrder, cyclic: &[usize]) -> Result<Spectrum, EigenError> {
    deflated_refining(p, cyclic, Refine::All)
}

/// [`deflated_with`] refining and checking only the pairs `refine` selects.
/// Length: one pass from the reduced pencil to checked pairs on the full one.
pub fn deflated_refining(
    p: &SecondOrder,
    cyclic: &[usize],
    refine: Refine,
) -> Result<Spectrum, EigenError> {
    let n = p.n();
    let m = p.m();
    let (mm, rr, kk, cq) = (
        p.mass.to_dense(),
        p.damping.to_dense(),
        p.stiffness.to_dense(),
        p.cq.to_dense(),
    );
    let mut red = reduce(p, cyclic)?;
    let massless = condense_massless(&mut red, cyclic.len())?;
    let Reduced {
        ns,
        nb,
        mr,
        kr,
        rr: rrd,
    } = red;
    let nb = &nb;
    let nr = nb.ncols();
    let (a_desc, e_desc) = p.descriptor();
    let (na, ne) = (norm_inf(&a_desc.to_dense()), norm_inf(&e_desc.to_dense()));
    if nr == 0 {
        // nothing left with dynamics: no finite eigenvalues
        return Ok(Spectrum {
            eigenvalues: vec![],
            vectors: vec![],
            residuals: vec![],
            accuracy: vec![],
            finite_count: 0,
            infinite_count: m + 2 * ns.rank + 2 * massless,
            constraint_rank: ns.rank,
            norm_a: na,
            norm_e: ne,
        });
    }
    let states = state_eigenpairs(&mr, &kr, &rrd, cyclic.len())?;
    let mut pairs = vec![];
    for (lam, w) in states {
        // z = N y (position part of the state vector)
        let mut z = vec![c64::new(0.0, 0.0); n];
        for i in 0..n {
            let mut acc = c64::new(0.0, 0.0);
            for j in 0..nr {
                acc += w[j] * nb[(i, j)];
            }
            z[i] = acc;
        }
        let zn = z.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
        if zn > 0.0 {
            for v in z.iter_mut() {
                *v /= zn;
            }
        }
        // dynamic row b = −(λ²M + λR + K) z; γ = least squares of C_qᵀ γ = b
        let mz = matvec(&mm, &z);
        let rz = matvec(&rr, &z);
        let kz = matvec(&kk, &z);
        let b: Vec<c64> = (0..n)
            .map(|i| -(lam * lam * mz[i] + lam * rz[i] + kz[i]))
            .collect();
        let gamma = lstsq_transpose(&ns, m, &b);
        let ctg = if m > 0 {
            matvec_t(&cq, &gamma)
        } else {
            vec![c64::new(0.0, 0.0); n]
        };
        let cz = if m > 0 { matvec(&cq, &z) } else { vec![] };
        let mut r2 = 0.0;
        for i in 0..n {
            r2 += (b[i] - ctg[i]).norm_sqr();
        }
        for v in &cz {
            r2 += v.norm_sqr();
        }
        let xn = (1.0 + lam.norm_sqr() + gamma.iter().map(|g| g.norm_sqr()).sum::<f64>()).sqrt();
        let res = r2.sqrt() / ((na + lam.norm() * ne) * xn);
        pairs.push((lam, z, res, gamma));
    }
    let selected = selection(&pairs, refine);
    let fp = super::inverse_iteration::FullPencil::new(p, na, ne);
    super::inverse_iteration::refine_dense_pairs(&fp, &mut pairs, &selected)?;
    let accuracy = certify::certify(&fp, &mut pairs, &selected);
    // the pairs left unrefined that fail the residual check are not reported
    let mut pairs: Vec<_> = pairs
        .into_iter()
        .zip(accuracy)
        .zip(&selected)
        .filter(|((q, _), &s)| s || q.2 <= super::inverse_iteration::BACKWARD_ERROR_TOL)
        .map(|(q, _)| q)
        .collect();
    pairs.sort_by(|a, b| super::by_magnitude(&a.0 .0, &b.0 .0));
    Ok(Spectrum {
        eigenvalues: pairs.iter().map(|p| p.0 .0).collect(),
        residuals: pairs.iter().map(|p| p.0 .2).collect(),
        accuracy: pairs.iter().map(|p| p.1).collect(),
        vectors: pairs.into_iter().map(|p| p.0 .1).collect(),
        finite_count: 2 * nr,
        infinite_count: m + 2 * ns.rank + 2 * massless,
        constraint_rank: ns.rank,
        norm_a: na,
        norm_e: ne,
    })
}

/// Which of `pairs` `refine` selects (see [`Refine`]).
fn selection(pairs: &[super::inverse_iteration::DensePair], refine: Refine) -> Vec<bool> {
    match refine {
        Refine::All => vec![true; pairs.len()],
        Refine::Lowest(k) => {
            let mut order: Vec<usize> = (0..pairs.len()).collect();
            order.sort_by(|&a, &b| super::by_magnitude(&pairs[a].0, &pairs[b].0).then(a.cmp(&b)));
            let mut keep = vec![false; pairs.len()];
            for &i in order.iter().take(k) {
                keep[i] = true;
            }
            keep
        }
    }
}

/// Checks `M_r` of the reduced system (positive semi-definite, not all NaN) and
/// condenses exactly massless directions ([`super::massless`]) in place; returns how
/// many were condensed.
fn condense_massless(red: &mut Reduced, kc: usize) -> Result<usize, EigenError> {
    let mr = &red.mr;
    let nr0 = red.nb.ncols();
    let msym = Mat::<f64>::from_fn(nr0, nr0, |i, j| 0.5 * (mr[(i, j)] + mr[(j, i)]));
    let ev = msym
        .self_adjoint_eigenvalues(faer::Side::Lower)
        .map_err(|e| EigenError::Decomposition(format!("{e:?}")))?;
    if nr0 == 0 {
        return Ok(0);
    }
    let (lo, hi) = (ev[0], ev[nr0 - 1]);
    if lo.is_nan() || !(hi >= 0.0) {
        return Err(EigenError::SingularMass { ratio: lo / hi });
    }
    // (hi = 0: a block without any mass, e.g. torsion without rotary inertia)
    if !(lo <= super::massless::MASSLESS_TOL * hi) {
        return Ok(0);
    }
    match super::massless::condense(&red.mr, &red.rr, &red.kr, kc, hi)? {
        Some(c) => {
            red.nb = &red.nb * &c.basis;
            (red.mr, red.rr, red.kr) = (c.mass, c.damping, c.stiffness);
            Ok(c.massless)
        }
        None => Err(EigenError::SingularMass { ratio: lo / hi }),
    }
}

/// The eigenvalues of the reduced system `(mr, kr, rrd)` (order nr) with the
/// position part `y` (length nr) of each eigenvector, by the dense shift-and-invert
/// of its Ruiz-balanced first-order pencil ([`super::shift_invert`]); the first `kc`
/// reduced coordinates are cyclic: their position states are deleted first
/// (`y_c = ẏ_c/λ` afterwards) and their exact zeros appended with unit vectors.
fn state_eigenpairs(
    mr: &Mat<f64>,
    kr: &Mat<f64>,
    rrd: &Mat<f64>,
    kc: usize,
) -> Result<Vec<(c64, Vec<c64>)>, EigenError> {
    let nr = mr.nrows();
    let mut states: Vec<(c64, Vec<c64>)> = vec![];
    if kc > 0 {
        // state [y_c, y', ẏ_c, ẏ'] without y_c (zero columns): y_c = ẏ_c/λ afterwards
        let (vals, vecs) = reduced_pencil_eigen(mr, kr, rrd, kc)?;
        for (k, &lam) in vals.iter().enumerate().take(2 * nr - kc) {
            let w = vecs.col(k);
            let mut y = vec![c64::new(0.0, 0.0); nr];
            // λ = 0 exactly (a decoupled cyclic speed, e.g. at rest): the velocity
            // ẏ_c is the mode shape (a Jordan chain of the full pencil)
            for (i, yi) in y.iter_mut().enumerate().take(kc) {
                *yi = if lam.norm() > 0.0 {
                    w[nr - kc + i] / lam
                } else {
                    w[nr - kc + i]
                };
            }
            for j in kc..nr {
                y[j] = w[j - kc];
            }
            states.push((lam, y));
        }
        for i in 0..kc {
            let mut y = vec![c64::new(0.0, 0.0); nr];
            y[i] = c64::new(1.0, 0.0);
            states.push((c64::new(0.0, 0.0), y));
        }
    } else {
        let (vals, vecs) = reduced_pencil_eigen(mr, kr, rrd, 0)?;
        for (k, &lam) in vals.iter().enumerate().take(2 * nr) {
            let w = vecs.col(k);
            states.push((lam, (0..nr).map(|j| w[j]).collect()));
        }
    }
    Ok(states)
}

/// Eigenvalues and eigenvectors (columns) of a real matrix.
type Eig = (Vec<c64>, Mat<c64>);

/// faer's complex eigen decomposition of `s`, on the calling thread.
fn complex_eigen(s: &Mat<f64>) -> Result<Eig, String> {
    to_complex(s)
        .eigen()
        .map(|e| {
            let n = e.S().dim();
            ((0..n).map(|k| e.S()[k]).collect(), e.U().to_owned())
        })
        .map_err(|e| format!("{e:?}"))
}

/// Diagonal balancing `B = D⁻¹ S D` (Parlett–Reinsch, powers of two, so exact):
/// returns `(B, d)`.
fn balance(s: &Mat<f64>) -> (Mat<f64>, Vec<f64>) {
    let n = s.nrows();
    let mut b = s.clone();
    let mut d = vec![1.0f64; n];
    for _ in 0..100 {
        let mut done = true;
        for i in 0..n {
            let c: f64 = (0..n).filter(|&k| k != i).map(|k| b[(k, i)].abs()).sum();
            let r: f64 = (0..n).filter(|&k| k != i).map(|k| b[(i, k)].abs()).sum();
            if c == 0.0 || r == 0.0 || !(c + r).is_finite() {
                continue;
            }
            let (mut c2, mut r2, mut f) = (c, r, 1.0);
            while c2 < r2 / 2.0 {
                c2 *= 2.0;
                r2 /= 2.0;
                f *= 2.0;
            }
            while c2 >= r2 * 2.0 {
                c2 /= 2.0;
                r2 *= 2.0;
                f /= 2.0;
            }
            if c2 + r2 < 0.95 * (c + r) {
                done = false;
                d[i] *= f;
                for k in 0..n {
                    b[(i, k)] /= f;
                    b[(k, i)] *= f;
                }
            }
        }
        if done {
            break;
        }
    }
    (b, d)
}

/// The eigen decomposition of the state matrix by faer's complex Schur path, on the
/// calling thread (no helper thread, no waiting: the stack and the memory of a row
/// stay its own). Its QR sweeps and the eigenvalue reordering of its aggressive early
/// deflation are bounded by faer's iteration limits (faer 0.24
/// `linalg::evd::schur::complex_schur`: at most 30·max(10, n) sweeps), and
/// non-convergence is reported as an error — the endless loop once measured was in
/// faer's *real* Schur path, which is not used. On non-convergence the decomposition
/// is repeated on the balanced matrix D⁻¹SD (same eigenvalues, eigenvectors D·u); a
/// second failure is [`EigenError::Stalled`]. A non-finite state matrix is
/// [`EigenError::NonFinite`].
pub(crate) fn guarded_eigen(s: &Mat<f64>) -> Result<Eig, EigenError> {
    let n = s.nrows();
    if let Some((i, j)) = (0..n)
        .flat_map(|j| (0..n).map(move |i| (i, j)))
        .find(|&(i, j)| !s[(i, j)].is_finite())
    {
        return Err(EigenError::NonFinite {
            what: format!(
                "state matrix entry ({i}, {j}) = {} (M_r⁻¹K_r or M_r⁻¹R_r overflows)",
                s[(i, j)]
            ),
        });
    }
    if let Ok(r) = complex_eigen(s) {
        return Ok(r);
    }
    let (b, d) = balance(s);
    match complex_eigen(&b) {
        Ok((values, mut vectors)) => {
            for (i, di) in d.iter().enumerate() {
                for j in 0..vectors.ncols() {
                    vectors[(i, j)] *= *di;
                }
            }
            Ok((values, vectors))
        }
        Err(_) => Err(EigenError::Stalled { size: n }),
    }
}

/// faer's real QZ has index-arithmetic faults on some pencils (a panic in its
/// workspace allocation, a usize underflow); its complex QZ is used instead.
fn to_complex(a: &Mat<f64>) -> Mat<c64> {
    Mat::from_fn(a.nrows(), a.ncols(), |i, j| c64::new(a[(i, j)], 0.0))
}

/// The next value of a splitmix64 stream with `state`, uniform in [−0.5, 0.5).
fn splitmix_uniform(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64 - 0.5
}

/// A deterministic pseudo-random orthogonal matrix (QR of a splitmix64 Gaussian-like matrix).
fn random_orthogonal(n: usize, seed: u64) -> Mat<f64> {
    let mut state = seed;
    let mut next = || splitmix_uniform(&mut state);
    let g = Mat::<f64>::from_fn(n, n, |_, _| next() + next() + next());
    g.qr().compute_Q()
}

fn matvec(a: &Mat<f64>, x: &[c64]) -> Vec<c64> {
    (0..a.nrows())
        .map(|i| (0..a.ncols()).fold(c64::new(0.0, 0.0), |acc, j| acc + x[j] * a[(i, j)]))
        .collect()
}
fn matvec_t(a: &Mat<f64>, x: &[c64]) -> Vec<c64> {
    (0..a.ncols())
        .map(|j| (0..a.nrows()).fold(c64::new(0.0, 0.0), |acc, i| acc + x[i] * a[(i, j)]))
        .collect()
}

/// Least-squares solution of `C_qᵀ γ = b` with `C_q = U Σ Vᵀ`: `γ = U Σ⁻¹ (Vᵀb)` on the rank.
fn lstsq_transpose(ns: &NullSpace, m: usize, b: &[c64]) -> Vec<c64> {
    let mut g = vec![c64::new(0.0, 0.0); m];
    for k in 0..ns.rank {
        let mut proj = c64::new(0.0, 0.0);
        for (i, bi) in b.iter().enumerate() {
            proj += bi * ns.v[(i, k)];
        }
        proj /= ns.s[k];
        for (r, gr) in g.iter_mut().enumerate() {
            *gr += proj * ns.u[(r, k)];
        }
    }
    g
}

/// QZ on the full descriptor pencil; returns the `finite` smallest-magnitude
/// eigenvalues (the known count 2(n−r): faer reports part of the infinite ones as
/// huge finite values, so `β == 0` is not a classifier), sorted by |λ|.
///
/// The pencil is first replaced by the strictly equivalent `(QᵀAZ, QᵀEZ)` with seeded
/// random orthogonal Q, Z: same eigenvalues, but without the exact block structure on
/// which faer's QZ iteration was measured to stall for seconds.
pub fn qz(p: &SecondOrder, finite: usize) -> Result<Vec<c64>, EigenError> {
    let (a, e) = p.descriptor();
    let (a, e) = (a.to_dense(), e.to_dense());
    let n = a.nrows();
    let q = random_orthogonal(n, 0x0051_2345);
    let z = random_orthogonal(n, 0x00AB_CDEF);
    let a = q.transpose() * &a * &z;
    let e = q.transpose() * &e * &z;
    let g = to_complex(&a)
        .generalized_eigen(to_complex(&e))
        .map_err(|e| EigenError::Decomposition(format!("QZ: {e:?}")))?;
    let mut out = vec![];
    for k in 0..n {
        let al = g.S_a()[k];
        let be = g.S_b()[k];
        if be.norm() == 0.0 {
            continue;
        }
        let lam = al / be;
        if lam.re.is_finite() && lam.im.is_finite() {
            out.push(lam);
        }
    }
    out.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
    out.truncate(finite);
    Ok(out)
}

#[cfg(test)]
mod deflation_tests {
    use super::*;
    use crate::linalg::Triplets;

    /// A cyclic coordinate 0 (2ÿ₀ + 0.5ẏ₀ = 0) beside an oscillator (ÿ₁ + 4y₁ = 0):
    /// eigenvalues 0, −0.25, ±2i. Deflated, the zero is exact and the rest agree
    /// with the undeflated solve and with QZ.
    #[test]
    fn cyclic_coordinate_is_deflated_exactly() {
        let mut m = Triplets::new(2, 2);
        m.push(0, 0, 2.0);
        m.push(1, 1, 1.0);
        let mut r = Triplets::new(2, 2);
        r.push(0, 0, 0.5);
        let mut k = Triplets::new(2, 2);
        k.push(1, 1, 4.0);
        let p = SecondOrder {
            mass: m,
            damping: r,
            stiffness: k,
            cq: Triplets::new(0, 2),
        };
        let want = [
            c64::new(0.0, 0.0),
            c64::new(-0.25, 0.0),
            c64::new(0.0, -2.0),
            c64::new(0.0, 2.0),
        ];
        let d = deflated_with(&p, &[0]).unwrap();
        assert_eq!(d.eigenvalues[0], c64::new(0.0, 0.0));
        let q = qz_reduced(&p, &[0]).unwrap();
        let plain = deflated(&p).unwrap();
        for set in [&d.eigenvalues, &q, &plain.eigenvalues] {
            for w in &want {
                let e = set
                    .iter()
                    .map(|z| (z - w).norm())
                    .fold(f64::INFINITY, f64::min);
                assert!(e < 1e-12, "{w} missing from {set:?}");
            }
        }
        assert!(d.residuals.iter().all(|&x| x < 1e-14), "{:?}", d.residuals);
        // a coordinate with stiffness is refused
        let mut p2 = p.clone();
        p2.stiffness.push(0, 1, 1.0);
        assert!(matches!(
            deflated_with(&p2, &[1]),
            Err(EigenError::NotCyclic { coordinate: 1, .. })
        ));
    }
}
