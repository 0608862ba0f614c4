//! The linear system of one Newton step, `[K Cqᵀ; Cq 0] [δq; δγ] = −[r; c]`
//! (K: tangent stiffness [N/m, N·m/rad], C_q: constraint Jacobian, r: residual
//! [N, N·m], c: constraint values [m, rad]): assembled, equilibrated (Ruiz),
//! factorized by the sparse LU once ([`factor`]) and solved with iterative
//! refinement and a backward-error check ([`Factored::solve`]) — once per exact
//! Newton step, or several times for modified-Newton steps.

use super::{norm_inf, NewtonReuse, OperatingPointError};
use crate::linalg::sparse_lu::SparseLu;
use crate::linalg::Triplets;

/// The equilibrated, factorized Newton matrix `[K Cqᵀ; Cq 0]` of one iteration.
pub(super) struct Factored {
    /// The matrix (unscaled) and its size split `n` (DOFs) + `m` (multipliers).
    a: Triplets,
    n: usize,
    /// Row and column equilibration: the LU is of `D_r A D_c`.
    dr: Vec<f64>,
    dc: Vec<f64>,
    lu: SparseLu<f64>,
}

fn singular(detail: String) -> OperatingPointError {
    OperatingPointError::Singular(format!(
        "the locked system [K Cqᵀ; Cq 0] cannot be solved ({detail})"
    ))
}

/// Assembles, equilibrates and factorizes `[K Cqᵀ; Cq 0]` (see [`solve_sparse`]).
pub(super) fn factor(
    k: &Triplets,
    cq: &Triplets,
    reuse: &mut NewtonReuse,
) -> Result<Factored, OperatingPointError> {
    let n = k.nrows;
    let m = cq.nrows;
    let mut a = Triplets::new(n + m, n + m);
    a.entries.reserve(k.entries.len() + 2 * cq.entries.len());
    a.entries.extend(k.entries.iter().copied());
    for &(i, j, v) in &cq.entries {
        a.push(n + i, j, v);
        a.push(j, n + i, v);
    }
    if !a.entries.iter().all(|e| e.2.is_finite()) {
        // as with a dense LU, non-finite data shows up as a non-finite residual
        return Err(singular(format!("residual {:.2e}", f64::NAN)));
    }
    // equilibrated system (D_r A D_c) y = D_r b, x = D_c y
    let (dr, dc) = a.ruiz(&Triplets::new(n + m, n + m), 8);
    let sp = a.scaled(&dr, &dc).to_sparse_reusing(&mut reuse.csc);
    let lu = SparseLu::new_reusing(sp.as_ref(), &mut reuse.lu)
        .map_err(|e| singular(format!("sparse LU: {e}")))?;
    Ok(Factored { a, n, dr, dc, lu })
}

impl Factored {
    /// Solves `A [δq; δγ] = −[r; c]` with up to three steps of iterative refinement
    /// and checks the normwise backward error (see [`solve_sparse`]).
    pub(super) fn solve(
        &self,
        r: &[f64],
        c: &[f64],
    ) -> Result<(Vec<f64>, Vec<f64>), OperatingPointError> {
        let (a, n, dr, dc, lu) = (&self.a, self.n, &self.dr, &self.dc, &self.lu);
        let size = a.nrows;
        let b: Vec<f64> = r.iter().chain(c).map(|v| -v).collect();
        let solve = |rhs: &[f64]| -> Vec<f64> {
            let mut y: Vec<f64> = rhs.iter().zip(dr).map(|(v, d)| v * d).collect();
            lu.solve_in_place(faer::MatMut::from_column_major_slice_mut(&mut y, size, 1));
            y.iter_mut().zip(dc).for_each(|(v, d)| *v *= d);
            y
        };
        let residual_of = |x: &[f64]| -> (Vec<f64>, f64) {
            let ax = a.mul_vec(x);
            let d: Vec<f64> = b.iter().zip(&ax).map(|(q, p)| q - p).collect();
            let rn = norm_inf(&d);
            (d, rn)
        };
        let mut x = solve(&b);
        let (mut d, mut rn) = residual_of(&x);
        let bn = norm_inf(&b);
        // Iterative refinement (at most 3 steps): fine meshes (mm-long elements,
        // EA/L ~ 1e13) leave the first LU solve at ~1e-5 relative.
        for _ in 0..3 {
            if !(rn.is_finite() && rn > 1e-12 * bn) {
                break;
            }
            let dx = solve(&d);
            let x2: Vec<f64> = x.iter().zip(&dx).map(|(p, q)| p + q).collect();
            let (d2, rn2) = residual_of(&x2);
            if !(rn2 < rn) {
                break;
            }
            x = x2;
            d = d2;
            rn = rn2;
        }
        // Normwise backward error η = ‖b − Ax‖ / (‖A‖‖x‖ + ‖b‖): a backward-stable
        // solve of a well-posed system gives η ≈ ε even when the system is
        // ill-conditioned (mm-long elements: ‖A‖‖x‖ ≫ ‖b‖), a singular one gives a
        // large η or a non-finite x.
        let a_norm = {
            let mut rows = vec![0.0; size];
            for &(i, _, v) in &a.entries {
                rows[i] += v.abs();
            }
            rows.into_iter().fold(0.0, f64::max)
        };
        let eta = rn / (a_norm * norm_inf(&x) + bn).max(f64::MIN_POSITIVE);
        if !rn.is_finite() || !eta.is_finite() || eta > 1e-9 && bn > 0.0 {
            return Err(singular(format!(
                "residual {rn:.2e}, backward error {eta:.2e}"
            )));
        }
        let g = x.split_off(n);
        Ok((x, g))
    }
}
