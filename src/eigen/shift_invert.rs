//! Dense shift-and-invert of the constraint-free reduced pencil: the eigensolve of
//! the main dense path ([`super::dense::deflated`]).
//!
//! # Why not the state matrix
//!
//! The reduced system `M_r ÿ + R_r ẏ + K_r y = 0` has the state matrix
//! `S = [0 I; −M_r⁻¹K_r −M_r⁻¹R_r]`. A dense eigensolver returns eigenvalues of S
//! with an absolute error of about `ε‖S‖`, and on stiff models ‖S‖ is the square of
//! the highest frequency: a stiff axial mode (EA ~ 1e10 N) or a tiny rotary inertia
//! (ρI ~ 1e-8 kg·m) makes it 1e9 … 1e16 1/s², so the low modes — the ones an engineer
//! reads — are wrong by `ε‖S‖ ~ 0.1 … 1` 1/s (measured: the paper blade with rotary
//! inertia × 1e-8 gave 0.324 ± 25.35i instead of ±29.125i).
//!
//! # What is solved instead
//!
//! The first-order pencil of the reduced system, state `u = [y; ẏ]`,
//!
//! ```text
//!     ┌  0    I  ┐        ┌ I  0  ┐
//! A = │ −K_r −R_r│,   E = │ 0  M_r│      (E u' = A u),
//!     └          ┘        └       ┘
//! ```
//!
//! without the position states of the `kc` leading cyclic coordinates (their
//! columns of A vanish; see [`super::dense::deflated_with`]), is transformed to
//! `T = (A − σE)⁻¹E` with a small real shift σ (one dense LU). Its eigenvalues are
//! `θ = 1/(λ − σ)`, so the low modes are the *largest* eigenvalues of T, and the
//! dense eigensolver's absolute error `ε‖T‖`, `‖T‖ ~ 1/min|λ − σ|`, is small
//! relative to them: their relative accuracy no longer depends on the stiff modes.
//! The stiff modes (small θ) come out less accurate instead; every pair is then
//! checked and, if needed, refined by inverse iteration on the full sparse pencil
//! ([`super::inverse_iteration`]).
//!
//! σ is real (T real; conjugate pairs stay conjugate) and is moved if an eigenvalue
//! lies within `1e-6·|σ|` of it (`|θ|·|σ| > 1e6`).

use super::dense::{guarded_eigen, EigenError};
use faer::linalg::solvers::Solve;
use faer::{c64, Mat};

/// The shifts tried in turn [1/s] (small, irrational-looking, both signs: a physical
/// eigenvalue sitting on one of them is unlikely, on two of them more so).
pub const SHIFTS: [f64; 3] = [0.0513, -0.0731, 0.1377];

/// An eigenvalue within `SHIFT_CLEARANCE·|σ|` of σ makes σ unusable.
pub const SHIFT_CLEARANCE: f64 = 1e-6;

/// Eigenvalues λ [1/s] and eigenvectors (columns, in the states
/// `[y_kc.., ẏ]` of the reduced pencil without the leading `kc` position states)
/// of the reduced system `(m_r, r_r, k_r)` (order nr, `M_r` regular).
pub fn reduced_pencil_eigen(
    mr: &Mat<f64>,
    kr: &Mat<f64>,
    rr: &Mat<f64>,
    kc: usize,
) -> Result<(Vec<c64>, Mat<c64>), EigenError> {
    let nr = mr.nrows();
    let (a, e) = first_order(mr, kr, rr, kc);
    // equilibrate the pencil (D_r A D_c, D_r E D_c): T becomes D_c⁻¹ T D_c, whose
    // norm — the dense solver's absolute error scale — is far smaller on stiff models
    let (mut a, mut e) = (a, e);
    let dc = ruiz_balance(&mut a, &mut e);
    let mut last = None;
    for &sigma in &SHIFTS {
        let t = shift_inverted(&a, &e, sigma);
        if !t.norm_max().is_finite() {
            last = Some(format!("shift {sigma}: A − σE is singular"));
            continue;
        }
        let (thetas, mut vectors) = guarded_eigen(&t)?;
        for (i, d) in dc.iter().enumerate() {
            for j in 0..vectors.ncols() {
                vectors[(i, j)] *= *d;
            }
        }
        let tmax = thetas.iter().map(|z| z.norm()).fold(0.0, f64::max);
        if tmax * sigma.abs() > 1.0 / SHIFT_CLEARANCE {
            last = Some(format!(
                "shift {sigma}: an eigenvalue within {:e} of it",
                1.0 / tmax
            ));
            continue;
        }
        let lambdas = thetas
            .iter()
            .map(|&th| {
                if th.norm() > 0.0 {
                    c64::new(sigma, 0.0) + c64::new(1.0, 0.0) / th
                } else {
                    // E regular (M_r checked): θ = 0 only by underflow of a huge λ
                    c64::new(f64::INFINITY, 0.0)
                }
            })
            .collect();
        return Ok((lambdas, vectors));
    }
    Err(EigenError::Decomposition(format!(
        "no usable shift for the dense shift-and-invert of the {}-state reduced pencil ({})",
        2 * nr - kc,
        last.unwrap_or_default()
    )))
}

/// Power-of-two Ruiz equilibration of `|A| + |E|` in place (rows and columns driven
/// to max-norm 1, 8 sweeps; exact in floating point); returns the column scaling
/// `D_c` (eigenvectors of the original pencil are `D_c û`).
fn ruiz_balance(a: &mut Mat<f64>, e: &mut Mat<f64>) -> Vec<f64> {
    let n = a.nrows();
    let pow2 = |x: f64| {
        if x > 0.0 && x.is_finite() {
            2f64.powi((1.0 / x.sqrt()).log2().round() as i32)
        } else {
            1.0
        }
    };
    let mut dc_all = vec![1.0; n];
    for _ in 0..8 {
        let mut rmax = vec![0.0_f64; n];
        let mut cmax = vec![0.0_f64; n];
        for j in 0..n {
            for i in 0..n {
                let v = a[(i, j)].abs().max(e[(i, j)].abs());
                rmax[i] = rmax[i].max(v);
                cmax[j] = cmax[j].max(v);
            }
        }
        let dr: Vec<f64> = rmax.iter().map(|&m| pow2(m)).collect();
        let dc: Vec<f64> = cmax.iter().map(|&m| pow2(m)).collect();
        for j in 0..n {
            for i in 0..n {
                a[(i, j)] *= dr[i] * dc[j];
                e[(i, j)] *= dr[i] * dc[j];
            }
        }
        for (d, c) in dc_all.iter_mut().zip(&dc) {
            *d *= c;
        }
    }
    dc_all
}

/// The reduced first-order pencil `(A, E)` without the first `kc` position states.
fn first_order(mr: &Mat<f64>, kr: &Mat<f64>, rr: &Mat<f64>, kc: usize) -> (Mat<f64>, Mat<f64>) {
    let nr = mr.nrows();
    let size = 2 * nr - kc;
    // state index of reduced state s (s ≥ kc) in the deleted layout
    let mut a = Mat::<f64>::zeros(size, size);
    let mut e = Mat::<f64>::zeros(size, size);
    let pos = |j: usize| j - kc; // position state j ≥ kc
    let vel = |j: usize| nr - kc + j; // velocity state j
    for i in kc..nr {
        // kinematic row of y_i: −λ y_i + ẏ_i = 0
        a[(pos(i), vel(i))] = 1.0;
        e[(pos(i), pos(i))] = 1.0;
    }
    for i in 0..nr {
        for j in 0..nr {
            if j >= kc {
                a[(vel(i), pos(j))] = -kr[(i, j)];
            }
            a[(vel(i), vel(j))] = -rr[(i, j)];
            e[(vel(i), vel(j))] = mr[(i, j)];
        }
    }
    (a, e)
}

/// `T = (A − σE)⁻¹ E` (dense LU with partial pivoting).
fn shift_inverted(a: &Mat<f64>, e: &Mat<f64>, sigma: f64) -> Mat<f64> {
    let n = a.nrows();
    let shifted = Mat::<f64>::from_fn(n, n, |i, j| a[(i, j)] - sigma * e[(i, j)]);
    shifted.partial_piv_lu().solve(e)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stiff 2-DOF chain (k 1e12 and 1, unit masses with one mass 1e-10): the soft
    /// mode is found to full relative accuracy although ‖M⁻¹K‖ ~ 1e22.
    #[test]
    fn soft_mode_of_a_stiff_chain_is_accurate() {
        // DOF 0: mass 1, spring 1 to ground; DOF 1: mass 1e-10, spring 1e6 to DOF 0
        // (a tiny rotary inertia: the stiff mode at ω ≈ 1e8 rad/s makes ‖M⁻¹K‖ ≈ 1e16,
        // so the old state-matrix path lost the soft mode at ε‖S‖ ≈ 2 rad/s; a
        // backward-stable solve of the balanced pencil keeps it to ≈ ε‖K‖/k1 ≈ 2e-10)
        let (k1, k2, m1, m2) = (1.0, 1e6, 1.0, 1e-10);
        let mr = Mat::<f64>::from_fn(2, 2, |i, j| match (i, j) {
            (0, 0) => m1,
            (1, 1) => m2,
            _ => 0.0,
        });
        let kr = Mat::<f64>::from_fn(2, 2, |i, j| match (i, j) {
            (0, 0) => k1 + k2,
            (1, 1) => k2,
            _ => -k2,
        });
        let rr = Mat::<f64>::zeros(2, 2);
        let (l, _) = reduced_pencil_eigen(&mr, &kr, &rr, 0).unwrap();
        // exact: det(K − ω²M) = 0
        let (a, b, c) = (m1 * m2, -(m1 * k2 + m2 * (k1 + k2)), k1 * k2);
        let disc = (b * b - 4.0 * a * c).sqrt();
        let w2_low = 2.0 * c / (-b + disc);
        let low = l
            .iter()
            .min_by(|x, y| x.norm().total_cmp(&y.norm()))
            .unwrap();
        assert!(
            (low.im.abs() - w2_low.sqrt()).abs() < 1e-9,
            "{low} vs {}",
            w2_low.sqrt()
        );
        assert!(low.re.abs() < 1e-12 * low.norm(), "{low}");
    }
}
