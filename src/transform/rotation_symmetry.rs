//! The rigid rotation about the rotor axis as a known null vector, and its deflation.
//!
//! In the floating frame, turning the whole (deformed) rotor rigidly about X moves
//! every body's rotation DOFs along φ (the local components of the axis, see
//! [`rigid_rotation_mode`]). At a relative equilibrium with speed-independent loads
//! this is an exact symmetry of the nonlinear residual, so a *consistent*
//! linearization has `K φ = 0` and `C_q φ = 0` (issue 8, `verified-facts.md`): in the
//! coordinates `z = T w`, `T = I + (φ − e_p) e_pᵀ`, the amplitude `w_p` of the rigid
//! rotation is cyclic. Its zero eigenvalue is then known exactly and is deflated, and
//! the partner of the free rotation pair (the speed mode, λ = (∂Q/∂Ω)/J) becomes a
//! simple eigenvalue of the deflated pencil, computed to the accuracy of a simple
//! eigenvalue rather than the `√(ε‖A‖)` of a Jordan block.
//!
//! The paper-faithful split does not have the symmetry (that is its free rotation
//! pair); the check below then declines to deflate and records by how much the
//! symmetry is broken.

use crate::linalg::Triplets;
use crate::model::Model;
use crate::operating_point::OperatingPoint;
use crate::system::SecondOrder;
use nalgebra::Vector3;
use serde::Serialize;

/// Tolerance of the symmetry check on the backward error `‖Kφ‖/(‖K‖_F ‖φ‖)` and
/// `‖C_qφ‖/(‖C_q‖_F ‖φ‖)`: 1e-12 is ~10⁴ ε, while the paper-faithful split breaks
/// the symmetry at ~1e-6.
pub const SYMMETRY_TOL: f64 = 1e-12;

/// Whether to deflate the rigid rotation about X when it is a symmetry.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RotationDeflation {
    /// Never (every eigenvalue from the general eigensolver).
    Off,
    /// When `‖Kφ‖` and `‖C_qφ‖` pass the check at [`SYMMETRY_TOL`] (default).
    #[default]
    WhenSymmetric,
}

/// The measured symmetry of one linearization along one rigid rotation, and what
/// was done with it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RotationSymmetry {
    /// Hub-local axis of the rigid rotation: 0 = X (the rotor axis), 1 = Y, 2 = Z.
    pub axis: usize,
    /// Structural coordinate p that carries the rigid rotation's amplitude (the hub's
    /// rotation DOF about that axis).
    pub coordinate: usize,
    /// `‖Kφ‖₂ / max_t ‖K_t φ‖₂` over the named stiffness terms K_t [−].
    pub stiffness_residual: f64,
    /// Backward error `‖Kφ‖₂ / (‖K‖_F ‖φ‖₂)` [−]: what the deflation drops.
    pub stiffness_backward: f64,
    /// `‖Kφ‖∞ / max |K_ij φ_j|` [−], the maximum over the stored summands of K
    /// (element contributions before assembly): relative to the largest single
    /// product of the matrix–vector product, the magnitude its round-off scales with
    /// (≈ ε times the number of summands of a row when Kφ = 0 exactly). The named terms
    /// (`stiffness_residual`) are themselves sums that cancel: at rest with loads
    /// they are ~1e5 N·m/rad against products of ~1e10·1 m (stiff axial terms times
    /// lever arms), so that ratio cannot fall below ~1e-10 in double precision.
    pub stiffness_componentwise: f64,
    /// `‖C_q φ‖₂ / (‖C_q‖_F ‖φ‖₂)` [−].
    pub constraint_residual: f64,
    /// The largest term magnitude `max_t ‖K_t φ‖₂` [N·m/rad].
    pub term_scale: f64,
    /// The known zero was deflated.
    pub deflated: bool,
}

/// The rigid rotation about the hub X axis in floating-frame coordinates: the hub
/// turns by 1 rad, relative positions stay, every other body turns with the hub
/// (local components of the X axis on its rotation DOFs) [rad].
pub fn rigid_rotation_mode(model: &Model, op: &OperatingPoint) -> Vec<f64> {
    rigid_rotation_about(model, op, 0)
}

/// The rigid rotation about hub-local axis `axis` (0, 1, 2 = X, Y, Z) [rad].
pub fn rigid_rotation_about(model: &Model, op: &OperatingPoint, axis: usize) -> Vec<f64> {
    let mut phi = vec![0.0; model.dof_count()];
    let mut e = Vector3::zeros();
    e[axis] = 1.0;
    let a = op.state.r[model.hub] * e;
    for k in 0..model.bodies.len() {
        let local = op.state.r[k].transpose() * a;
        for i in 0..3 {
            phi[6 * k + 3 + i] = local[i];
        }
    }
    phi
}

fn norm2(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Maps a vector `v` of the deflated coordinates back: `z = T₁ T₂ … v` for the
/// `changes` `(w, p)` given in the coordinates `v` lives in.
pub fn undo(changes: &[(Vec<f64>, usize)], v: &mut [faer::c64]) {
    for (w, p) in changes.iter().rev() {
        let a = v[*p];
        for (vi, wi) in v.iter_mut().zip(w) {
            *vi += a * *wi;
        }
        v[*p] -= a;
    }
}

/// What [`deflate`] did.
#[derive(Clone, Debug)]
pub struct Deflation {
    /// The system in the new coordinates with the cyclic columns dropped (`None`:
    /// nothing deflated, use the original).
    pub system: Option<SecondOrder>,
    /// The coordinate changes, in order: `(w, p)` with `T = I + (w − e_p) e_pᵀ`
    /// (w in the coordinates left by the previous changes); the p are the cyclic
    /// coordinates.
    pub changes: Vec<(Vec<f64>, usize)>,
    /// One record per free hub rotation axis that was checked, X first.
    pub checks: Vec<RotationSymmetry>,
}

/// Measures the symmetry of `so` along the rigid rotation about every hub axis whose
/// rotation DOF is in `free` (`terms`: the named parts of its stiffness) and, if
/// `mode` allows and the check passes, changes coordinates
/// ([`SecondOrder::with_mode_coordinate`], one axis after the other) and drops the
/// columns of the cyclic coordinates.
pub fn deflate(
    model: &Model,
    op: &OperatingPoint,
    so: &SecondOrder,
    terms: &[&Triplets],
    mode: RotationDeflation,
    free: &[usize],
) -> Deflation {
    let fro = |t: &Triplets| {
        t.compressed()
            .entries
            .iter()
            .map(|e| e.2 * e.2)
            .sum::<f64>()
            .sqrt()
    };
    let (k_fro, cq_fro) = (fro(&so.stiffness), fro(&so.cq));
    let mut checks = vec![];
    let mut current: Option<SecondOrder> = None;
    // accepted modes (in the original coordinates) and their coordinates
    let mut done: Vec<(Vec<f64>, usize)> = vec![];
    for axis in 0..3 {
        let p = 6 * model.hub + 3 + axis;
        if !free.contains(&p) {
            continue;
        }
        let phi = rigid_rotation_about(model, op, axis);
        let term_scale = terms
            .iter()
            .map(|t| norm2(&t.mul_vec(&phi)))
            .fold(0.0, f64::max);
        let kphi_vec = so.stiffness.mul_vec(&phi);
        let kphi = norm2(&kphi_vec);
        let largest_product = so
            .stiffness
            .entries
            .iter()
            .map(|&(_, c, v)| (v * phi[c]).abs())
            .fold(0.0, f64::max);
        let k_comp = kphi_vec.iter().map(|x| x.abs()).fold(0.0, f64::max)
            / largest_product.max(f64::MIN_POSITIVE);
        let k_res = kphi / term_scale.max(f64::MIN_POSITIVE);
        let k_back = kphi / (k_fro * norm2(&phi)).max(f64::MIN_POSITIVE);
        let c_res = if so.m() == 0 {
            0.0
        } else {
            norm2(&so.cq.mul_vec(&phi)) / (cq_fro * norm2(&phi)).max(f64::MIN_POSITIVE)
        };
        let ok = mode == RotationDeflation::WhenSymmetric
            && k_back <= SYMMETRY_TOL
            && c_res <= SYMMETRY_TOL
            && phi[p].abs() > 0.5;
        checks.push(RotationSymmetry {
            axis,
            coordinate: p,
            stiffness_residual: k_res,
            stiffness_backward: k_back,
            stiffness_componentwise: k_comp,
            constraint_residual: c_res,
            term_scale,
            deflated: ok,
        });
        if !ok {
            continue;
        }
        // φ in the coordinates of the previous changes: w = T⁻¹ z with
        // T⁻¹x = x − (φ_q − e_q) x_q / (φ_q)_q for each earlier (φ_q, q)
        let mut w = phi.clone();
        for (prev, q) in &done {
            let f = w[*q] / prev[*q];
            for (wi, pi) in w.iter_mut().zip(prev) {
                *wi -= f * pi;
            }
            w[*q] += f;
        }
        let base = current.as_ref().unwrap_or(so);
        let mut t = base.with_mode_coordinate(&w, p);
        t.drop_columns(p);
        current = Some(t);
        done.push((w, p));
    }
    Deflation {
        system: current,
        changes: done,
        checks,
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // index loops mirror the matrix formulas
mod tests {
    use super::*;
    use crate::system::SecondOrder;
    use faer::c64;

    fn dense(t: &Triplets) -> Vec<Vec<f64>> {
        let d = t.to_dense();
        (0..d.nrows())
            .map(|i| (0..d.ncols()).map(|j| d[(i, j)]).collect())
            .collect()
    }

    /// `with_mode_coordinate` is the congruence `TᵀXT`, `C_q T` with the explicit T,
    /// and `undo` is `z = T w`.
    #[test]
    fn mode_coordinate_is_the_congruence_with_t_and_undo_applies_t() {
        let n = 4;
        let mut k = Triplets::new(n, n);
        let mut m = Triplets::new(n, n);
        for i in 0..n {
            for j in 0..n {
                k.push(
                    i,
                    j,
                    (1 + i * 3 + j * 5) as f64 * if (i + j) % 3 == 0 { -1.0 } else { 0.7 },
                );
                m.push(i, j, if i == j { 2.0 + i as f64 } else { 0.1 });
            }
        }
        let mut cq = Triplets::new(1, n);
        cq.push(0, 1, 1.0);
        cq.push(0, 3, -0.5);
        let so = SecondOrder {
            mass: m.clone(),
            damping: m.clone(),
            stiffness: k.clone(),
            cq: cq.clone(),
        };
        let phi = [0.3, 1.0, -0.2, 0.6];
        let p = 1;
        let t = so.with_mode_coordinate(&phi, p);
        let tm = |i: usize, j: usize| -> f64 {
            if j == p {
                phi[i]
            } else if i == j {
                1.0
            } else {
                0.0
            }
        };
        let kd = dense(&k);
        let kt = dense(&t.stiffness);
        for a in 0..n {
            for b in 0..n {
                let mut want = 0.0;
                for r in 0..n {
                    for c in 0..n {
                        want += tm(r, a) * kd[r][c] * tm(c, b);
                    }
                }
                assert!(
                    (kt[a][b] - want).abs() < 1e-12 * (1.0 + want.abs()),
                    "K'[{a},{b}]"
                );
            }
        }
        let cqd = dense(&cq);
        let cqt = dense(&t.cq);
        for b in 0..n {
            let want: f64 = (0..n).map(|c| cqd[0][c] * tm(c, b)).sum();
            assert!((cqt[0][b] - want).abs() < 1e-12);
        }
        let w = [0.5, -1.0, 2.0, 0.25];
        let mut v: Vec<c64> = w.iter().map(|&x| c64::new(x, 0.0)).collect();
        undo(&[(phi.to_vec(), p)], &mut v);
        for i in 0..n {
            let want: f64 = (0..n).map(|j| tm(i, j) * w[j]).sum();
            assert!((v[i].re - want).abs() < 1e-14);
        }
    }
}
