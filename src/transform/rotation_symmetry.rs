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

use crate::eigen::pencil::SecondOrder;
use crate::linalg::Triplets;
use crate::model::Model;
use crate::operating_point::OperatingPoint;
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

/// The measured symmetry of one linearization and what was done with it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RotationSymmetry {
    /// Structural coordinate p that carries the rigid rotation's amplitude (the hub's
    /// rotation DOF along the axis).
    pub coordinate: usize,
    /// `‖Kφ‖₂ / max_t ‖K_t φ‖₂` over the named stiffness terms K_t [−].
    pub stiffness_residual: f64,
    /// Backward error `‖Kφ‖₂ / (‖K‖_F ‖φ‖₂)` [−]: what the deflation drops.
    pub stiffness_backward: f64,
    /// `‖C_q φ‖₂ / (‖C_q‖_F ‖φ‖₂)` [−].
    pub constraint_residual: f64,
    /// The largest term magnitude `max_t ‖K_t φ‖₂` [N·m/rad, N/rad].
    pub term_scale: f64,
    /// The known zero was deflated.
    pub deflated: bool,
}

/// The rigid rotation about the hub X axis in floating-frame coordinates: the hub
/// turns by 1 rad, relative positions stay, every other body turns with the hub
/// (local components of the X axis on its rotation DOFs) [rad].
pub fn rigid_rotation_mode(model: &Model, op: &OperatingPoint) -> Vec<f64> {
    let mut phi = vec![0.0; model.dof_count()];
    let axis = op.state.r[model.hub] * Vector3::x();
    for k in 0..model.bodies.len() {
        let local = op.state.r[k].transpose() * axis;
        for i in 0..3 {
            phi[6 * k + 3 + i] = local[i];
        }
    }
    phi
}

fn norm2(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Measures the symmetry of `so` along φ (`terms`: the named parts of its stiffness)
/// and, if `mode` allows and the check passes, returns `so` in the coordinates of
/// [`SecondOrder::with_mode_coordinate`] with column p of K and C_q set to zero.
pub fn deflate(
    model: &Model,
    op: &OperatingPoint,
    so: &SecondOrder,
    terms: &[&Triplets],
    mode: RotationDeflation,
) -> (Option<SecondOrder>, RotationSymmetry) {
    let phi = rigid_rotation_mode(model, op);
    let h = 6 * model.hub + 3;
    let p = (h..h + 3)
        .max_by(|&a, &b| phi[a].abs().total_cmp(&phi[b].abs()))
        .expect("three rotation DOFs");
    let term_scale = terms
        .iter()
        .map(|t| norm2(&t.mul_vec(&phi)))
        .fold(0.0, f64::max);
    let k_res = norm2(&so.stiffness.mul_vec(&phi)) / term_scale.max(f64::MIN_POSITIVE);
    let fro = |t: &Triplets| {
        t.compressed()
            .entries
            .iter()
            .map(|e| e.2 * e.2)
            .sum::<f64>()
            .sqrt()
    };
    let k_back = norm2(&so.stiffness.mul_vec(&phi))
        / (fro(&so.stiffness) * norm2(&phi)).max(f64::MIN_POSITIVE);
    let cq_norm = fro(&so.cq);
    let c_res = if so.m() == 0 {
        0.0
    } else {
        norm2(&so.cq.mul_vec(&phi)) / (cq_norm * norm2(&phi)).max(f64::MIN_POSITIVE)
    };
    let ok = mode == RotationDeflation::WhenSymmetric
        && k_back <= SYMMETRY_TOL
        && c_res <= SYMMETRY_TOL
        && phi[p].abs() > 0.5;
    let info = RotationSymmetry {
        coordinate: p,
        stiffness_residual: k_res,
        stiffness_backward: k_back,
        constraint_residual: c_res,
        term_scale,
        deflated: ok,
    };
    if !ok {
        return (None, info);
    }
    let mut t = so.with_mode_coordinate(&phi, p);
    t.drop_columns(p);
    (Some(t), info)
}
