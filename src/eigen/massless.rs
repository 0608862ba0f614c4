//! Massless directions of the reduced second-order system, condensed exactly.
//!
//! A beam node without rotary inertia (plain Euler–Bernoulli, `ρI = 0`) has rotation
//! DOFs with no mass, no damping and elastic stiffness: they carry no dynamics of
//! their own. In the constraint-free coordinates `y` of [`super::dense`] (mass `M_r`,
//! damping `R_r`, stiffness `K_r`), let `Q = [Q₁ Q₀]` be an orthonormal basis with
//! `M_r Q₀ = 0` (the eigenvectors of `M_r` with eigenvalues ≤ [`MASSLESS_TOL`] times
//! the largest). If also `R_r Q₀ = 0` and `Q₀ᵀR_r = 0`, the rows `Q₀ᵀ(…)` of the
//! equations are static, `K₀₁ a + K₀₀ b = 0` with `y = Q₁a + Q₀b`, and eliminating
//! `b = T a`, `T = −K₀₀⁻¹K₀₁`, leaves
//!
//! ```text
//! M₁₁ ä + R₁₁ ȧ + (K₁₁ + K₁₀ T) a = 0,     y = (Q₁ + Q₀ T) a
//! ```
//! — the same finite eigenvalues as the full pencil (the massless directions only
//! add infinite ones), not an approximation: the residual of every lifted pair on
//! the full pencil checks it. `K` need not be symmetric. Cyclic coordinates (the
//! first `kc` of `y`, see [`super::dense::deflated_with`]) have mass; they stay the
//! first coordinates of `a`, and stay cyclic (`K e_c = 0` gives `T e_c = 0`).
//!
//! A massless direction with damping (a damper on a massless rotation) has
//! first-order dynamics and is refused here with a typed error.

use faer::linalg::solvers::Solve;
use faer::Mat;

/// Eigenvalues of `M_r` at most this fraction of the largest are massless.
pub const MASSLESS_TOL: f64 = 1e-13;

/// A massless direction "carries damping" when its coupling through the damping
/// matrix exceeds this fraction of the damping matrix's largest entry. A damper on
/// a massless DOF couples at O(1); what the massless basis picks up by round-off
/// (its vectors come from a symmetric eigensolve of `M_r`, accurate to
/// ε‖M_r‖/gap) reaches 1e-12 … 1e-11 on imported rotors with a drivetrain (the NREL
/// 5-MW braked at 4 elements per blade: 1.2e-12 and 3.1e-12).
pub const DAMPED_COUPLING_TOL: f64 = 1e-9;

/// Why massless directions could not be condensed.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum MasslessError {
    #[error("{count} massless direction(s) carry damping (relative coupling {coupling:.2e}): first-order dynamics, which the dense path does not condense; give those DOFs inertia (e.g. rotary inertia), or use `solver.eigensolver = \"krylov-schur\"`")]
    Damped { count: usize, coupling: f64 },
    #[error("{count} massless direction(s) have no stiffness of their own (K₀₀ singular, reciprocal condition {rcond:.2e}): massless DOFs that are neither constrained nor elastically held")]
    Unrestrained { count: usize, rcond: f64 },
    #[error("massless direction(s) couple to the deflated cyclic coordinate through the mass matrix (relative {coupling:.2e})")]
    CyclicCoupling { coupling: f64 },
    #[error("eigen decomposition of the reduced mass matrix failed: {0}")]
    Decomposition(String),
}

/// The condensed system: basis `y = B a` of the reduced coordinates, and the
/// reduced matrices acting on `a`.
pub struct Condensed {
    pub basis: Mat<f64>,
    pub mass: Mat<f64>,
    pub damping: Mat<f64>,
    pub stiffness: Mat<f64>,
    /// Number of massless directions eliminated.
    pub massless: usize,
}

fn max_abs(m: &Mat<f64>) -> f64 {
    let mut x = 0.0_f64;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            x = x.max(m[(i, j)].abs());
        }
    }
    x
}

fn pick(m: &Mat<f64>, rows: &[usize], cols: &[usize]) -> Mat<f64> {
    Mat::from_fn(rows.len(), cols.len(), |i, j| m[(rows[i], cols[j])])
}

/// Condenses the massless directions of `(mr, rr, kr)` (square, order nr; the first
/// `kc` coordinates cyclic); `hi` is the largest eigenvalue of `M_r`. Returns `None`
/// when no eigenvalue of the non-cyclic block is massless.
pub fn condense(
    mr: &Mat<f64>,
    rr: &Mat<f64>,
    kr: &Mat<f64>,
    kc: usize,
    hi: f64,
) -> Result<Option<Condensed>, MasslessError> {
    let nr = mr.nrows();
    let no = nr - kc;
    let sym = Mat::<f64>::from_fn(no, no, |i, j| {
        0.5 * (mr[(kc + i, kc + j)] + mr[(kc + j, kc + i)])
    });
    let eig = sym
        .self_adjoint_eigen(faer::Side::Lower)
        .map_err(|e| MasslessError::Decomposition(format!("{e:?}")))?;
    let tol = MASSLESS_TOL * hi;
    let zero: Vec<usize> = (0..no).filter(|&k| eig.S()[k] <= tol).collect();
    if zero.is_empty() {
        return Ok(None);
    }
    let one: Vec<usize> = (0..no).filter(|&k| eig.S()[k] > tol).collect();
    let u = eig.U();
    // Q = [e_cyclic, (0; V₁), (0; V₀)]
    let (n1, n0) = (kc + one.len(), zero.len());
    let mut q = Mat::<f64>::zeros(nr, nr);
    for c in 0..kc {
        q[(c, c)] = 1.0;
    }
    for (j, &k) in one.iter().chain(&zero).enumerate() {
        for i in 0..no {
            q[(kc + i, kc + j)] = u[(i, k)];
        }
    }
    let mt = q.transpose() * mr * &q;
    let rt = q.transpose() * rr * &q;
    let kt = q.transpose() * kr * &q;
    let keep: Vec<usize> = (0..n1).collect();
    let drop: Vec<usize> = (n1..nr).collect();
    let cyc: Vec<usize> = (0..kc).collect();
    if kc > 0 {
        let c = max_abs(&pick(&mt, &cyc, &drop)) / hi.max(f64::MIN_POSITIVE);
        if c > MASSLESS_TOL {
            return Err(MasslessError::CyclicCoupling { coupling: c });
        }
    }
    let r_scale = max_abs(rr);
    if r_scale > 0.0 {
        let all: Vec<usize> = (0..nr).collect();
        let c = max_abs(&pick(&rt, &all, &drop)).max(max_abs(&pick(&rt, &drop, &all))) / r_scale;
        if c > DAMPED_COUPLING_TOL {
            return Err(MasslessError::Damped {
                count: n0,
                coupling: c,
            });
        }
    }
    let k00 = pick(&kt, &drop, &drop);
    let k01 = pick(&kt, &drop, &keep);
    let lu = k00.full_piv_lu();
    let t = -lu.solve(&k01);
    // reciprocal condition of K₀₀ from its singular values
    let sv = k00
        .singular_values()
        .map_err(|e| MasslessError::Decomposition(format!("{e:?}")))?;
    let rcond = sv.last().copied().unwrap_or(0.0) / sv.first().copied().unwrap_or(1.0);
    if !(rcond > 1e-14) || (0..t.ncols()).any(|j| (0..t.nrows()).any(|i| !t[(i, j)].is_finite())) {
        return Err(MasslessError::Unrestrained { count: n0, rcond });
    }
    let stiffness = pick(&kt, &keep, &keep) + pick(&kt, &keep, &drop) * &t;
    let q1 = q.subcols(0, n1).to_owned();
    let q0 = q.subcols(n1, n0).to_owned();
    Ok(Some(Condensed {
        basis: q1 + q0 * &t,
        mass: pick(&mt, &keep, &keep),
        damping: pick(&rt, &keep, &keep),
        stiffness,
        massless: n0,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two masses on springs with a massless middle node: k (x₁ − z) and k (z − x₂)
    /// in series, z massless. Condensed: two masses joined by a spring k/2, each on
    /// ground springs g: eigenvalues ω² = g/m and (g + k)/m.
    /// A damper c on the massless middle node of the series springs is first-order
    /// dynamics: refused (coupling O(1)); a damping coupling at round-off level
    /// (1e-12 of the largest damping) is not a damper and condenses.
    #[test]
    fn a_damper_on_a_massless_node_is_refused_round_off_is_not() {
        let (m, k, g) = (2.0, 10.0, 3.0);
        let mr = Mat::<f64>::from_fn(3, 3, |i, j| if i == j && i != 1 { m } else { 0.0 });
        let kr = Mat::<f64>::from_fn(3, 3, |i, j| match (i, j) {
            (0, 0) | (2, 2) => k + g,
            (1, 1) => 2.0 * k,
            (0, 1) | (1, 0) | (1, 2) | (2, 1) => -k,
            _ => 0.0,
        });
        let damped = |c_mid: f64| {
            Mat::<f64>::from_fn(3, 3, |i, j| match (i, j) {
                (0, 0) => 1.0,
                (1, 1) => c_mid,
                _ => 0.0,
            })
        };
        match condense(&mr, &damped(0.5), &kr, 0, m) {
            Err(MasslessError::Damped { count: 1, coupling }) => assert!(coupling > 0.4),
            Err(e) => panic!("{e}"),
            Ok(_) => panic!("a damper on a massless node was condensed"),
        }
        let c = condense(&mr, &damped(1e-12), &kr, 0, m).unwrap().unwrap();
        assert_eq!(c.massless, 1);
    }

    #[test]
    fn series_springs_condense_exactly() {
        let (m, k, g) = (2.0, 10.0, 3.0);
        let mr = Mat::<f64>::from_fn(3, 3, |i, j| if i == j && i != 1 { m } else { 0.0 });
        let rr = Mat::<f64>::zeros(3, 3);
        let kr = Mat::<f64>::from_fn(3, 3, |i, j| match (i, j) {
            (0, 0) | (2, 2) => k + g,
            (1, 1) => 2.0 * k,
            (0, 1) | (1, 0) | (1, 2) | (2, 1) => -k,
            _ => 0.0,
        });
        let c = condense(&mr, &rr, &kr, 0, m).unwrap().unwrap();
        assert_eq!(c.massless, 1);
        // generalized eigenvalues of (K_c, M_c)
        let l = c.mass.partial_piv_lu().solve(&c.stiffness);
        let ev = l.eigenvalues().unwrap();
        let mut w: Vec<f64> = ev.iter().map(|z| z.re).collect();
        w.sort_by(f64::total_cmp);
        assert!((w[0] - g / m).abs() < 1e-12, "{w:?}");
        assert!((w[1] - (g + k) / m).abs() < 1e-12, "{w:?}");
        // a damper on the massless node is refused
        let mut rd = Mat::<f64>::zeros(3, 3);
        rd[(1, 1)] = 1.0;
        assert!(matches!(
            condense(&mr, &rd, &kr, 0, m),
            Err(MasslessError::Damped { count: 1, .. })
        ));
        // a massless node without stiffness is refused
        let mut kf = kr.clone();
        for i in 0..3 {
            kf[(1, i)] = 0.0;
            kf[(i, 1)] = 0.0;
        }
        assert!(matches!(
            condense(&mr, &rr, &kf, 0, m),
            Err(MasslessError::Unrestrained { .. })
        ));
    }
}
