//! Repeated eigenvalues of an isotropic rotor, made readable: a cluster of modes with
//! the same λ (a locked hub's N-fold blade modes; at Ω = 0 the backward and forward
//! whirl of each cyclic pair) spans an eigenspace in which any basis is valid, and a
//! solver returns an arbitrary one (blade 1 alone, cos/sin standing patterns). The
//! basis engineers read is the one of pure blade harmonics: the eigenvectors of the
//! blade shift S, `(S u)_i = u_{i−1}` (blade i takes blade i−1's motion; the maps
//! between blade frames are the identity in floating-frame DOFs), which commutes
//! with the linearization of an isotropic rotor. A pattern `u_i = c e^{−ikψ_i}` has
//! `S u = e^{ik·2π/N} u`.
//!
//! On a cluster V (n × m) the restriction of S is the m × m matrix C of the weighted
//! least-squares fit `S V_b ≈ V_b C` on the blade DOFs (`C = G⁻¹ V_bᴴ W S V_b`,
//! `G = V_bᴴ W V_b`); its eigenvectors Y give the new basis `V Y` (exact members of
//! the eigenspace). Clusters whose vectors are already pure (the largest harmonic
//! share ≥ 0.99 each) are left alone, and so are clusters whose blade parts are
//! (numerically) dependent or whose fit is poor (an anisotropic rotor).

use super::layout::Layout;
use faer::c64;
use faer::Mat;

/// Relative fit residual above which the rotor is not treated as isotropic. The fit
/// of an isotropic rotor's cluster is limited by the accuracy of the solver's
/// vectors, not by the physics: measured 2e-7 … 2.6e-4 on the degenerate
/// backward / forward flap pair of the NREL 5-MW blades from Krylov–Schur (0 … 5
/// rpm; a tolerance of 1e-6 left most of them as arbitrary mixtures, named BW and FW
/// at random along a sweep). A real anisotropy (a blade 0.1 % heavier) fits to no
/// better than its own size, and its clusters split anyway. The rewritten basis stays
/// inside the computed eigenspace whatever the tolerance.
const FIT_TOL: f64 = 1e-3;

/// `Σ_b w_b conj(a_b) c_b` over the blade DOFs.
fn blade_dot(l: &Layout, w: &[f64], a: &[c64], c: &[c64]) -> c64 {
    let mut s = c64::new(0.0, 0.0);
    for blade in &l.bodies {
        for b in blade {
            for j in b.dof..b.dof + 6 {
                s += a[j].conj() * c[j] * w[j];
            }
        }
    }
    s
}

/// `S v` on the blade DOFs (zero elsewhere).
fn shift(l: &Layout, v: &[c64]) -> Vec<c64> {
    let n = l.blades;
    let mut out = vec![c64::new(0.0, 0.0); v.len()];
    for i in 0..n {
        let from = (i + n - 1) % n;
        for (b, src) in l.bodies[i].iter().zip(&l.bodies[from]) {
            for j in 0..6 {
                out[b.dof + j] = v[src.dof + j];
            }
        }
    }
    out
}

/// Rewrites the vectors of one cluster (same eigenvalue) in the basis of pure blade
/// harmonics, in place. `w`: the DOF weights. Returns whether it changed them.
pub fn canonicalize(l: &Layout, w: &[f64], vectors: &mut [Vec<c64>]) -> bool {
    let m = vectors.len();
    if m < 2 || l.blades < 3 {
        return false;
    }
    let g = Mat::<c64>::from_fn(m, m, |i, j| blade_dot(l, w, &vectors[i], &vectors[j]));
    let sv: Vec<Vec<c64>> = vectors.iter().map(|v| shift(l, v)).collect();
    let h = Mat::<c64>::from_fn(m, m, |i, j| blade_dot(l, w, &vectors[i], &sv[j]));
    // conditioning of the blade Gram: every vector must move the blades
    let diag_max = (0..m).map(|i| g[(i, i)].re).fold(0.0, f64::max);
    let Ok(eg) = g.self_adjoint_eigen(faer::Side::Lower) else {
        return false;
    };
    let smallest = (0..m).map(|k| eg.S()[k].re).fold(f64::INFINITY, f64::min);
    if !(diag_max > 0.0) || smallest < 1e-10 * diag_max {
        return false;
    }
    use faer::linalg::solvers::Solve;
    let c = g.partial_piv_lu().solve(&h);
    // the fit S V ≈ V C must be (nearly) exact
    let mut resid = 0.0;
    let mut scale = 0.0;
    for j in 0..m {
        let mut r = sv[j].clone();
        for (i, v) in vectors.iter().enumerate() {
            for (rk, vk) in r.iter_mut().zip(v) {
                *rk -= *vk * c[(i, j)];
            }
        }
        resid += blade_dot(l, w, &r, &r).re;
        scale += g[(j, j)].re;
    }
    if !(resid <= FIT_TOL * FIT_TOL * scale) {
        return false;
    }
    let Ok(e) = c.eigen() else {
        return false;
    };
    let y = e.U();
    let n = vectors[0].len();
    let new: Vec<Vec<c64>> = (0..m)
        .map(|k| {
            let mut v = vec![c64::new(0.0, 0.0); n];
            for (i, old) in vectors.iter().enumerate() {
                let a = y[(i, k)];
                for (vk, ok) in v.iter_mut().zip(old) {
                    *vk += *ok * a;
                }
            }
            v
        })
        .collect();
    for (v, nv) in vectors.iter_mut().zip(new) {
        *v = nv;
    }
    true
}
