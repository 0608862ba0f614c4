//! Quantities derived from an analysis for the results rows: the stiffness of each
//! named term along the rigid rotation about X, the tip deflection at the operating
//! point, and the closed form of the torque-free rigid body.

use super::Analysis;
use crate::linalg::Triplets;
use crate::model::rigid_body::BodyRole;
use crate::model::Model;
use crate::operating_point::OperatingPoint;
use crate::transform::rotation_symmetry::rigid_rotation_mode;
use faer::c64;
use serde::Serialize;

/// Tip deflection of blade 1 [m], blade-frame components.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TipDeflection {
    pub out_of_plane: f64,
    pub in_plane: f64,
    pub radial: f64,
}

/// Stiffness of each named term along the rigid rotation about the rotor axis,
/// `φᵀKφ` [N·m/rad], and the rotor inertia `φᵀMφ` [kg·m²]. For a mode that stays
/// rigid, λ² ≈ −Σ(included terms)/J.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "PascalCase")]
pub struct HubStiffness {
    pub km: f64,
    pub kg: f64,
    pub ki: f64,
    pub kc: f64,
    pub kf: f64,
    /// Consistent formulation: rotation of shear forces and bending moments.
    #[serde(rename = "shear_moment")]
    pub shear_moment: f64,
    /// φᵀMφ [kg·m²].
    #[serde(rename = "inertia")]
    pub inertia: f64,
}

/// `φᵀXφ` of every named term along the rigid rotation about X
/// ([`rigid_rotation_mode`]).
pub fn hub_stiffness(model: &Model, a: &Analysis) -> HubStiffness {
    let phi = rigid_rotation_mode(model, &a.op);
    let q = |t: &Triplets| {
        t.entries
            .iter()
            .map(|&(r, c, v)| phi[r] * v * phi[c])
            .sum::<f64>()
    };
    let t = &a.terms;
    HubStiffness {
        km: q(&t.km),
        kg: q(&t.kg),
        ki: q(&t.ki),
        kc: q(&t.kc),
        kf: q(&t.kf),
        shear_moment: q(&t.ksm),
        inertia: q(&t.mass),
    }
}

/// Tip deflection of blade 1 at the operating point, in its blade frame.
pub fn tip_deflection(model: &Model, op: &OperatingPoint) -> Option<TipDeflection> {
    let tip = model
        .bodies
        .iter()
        .rposition(|b| b.blade == Some(0) && b.role == BodyRole::BeamNode)?;
    let d = op.state.x[tip] - model.bodies[tip].position;
    let frame = model.bodies[tip].orientation;
    let local = frame.transpose() * d;
    Some(TipDeflection {
        out_of_plane: local.z,
        in_plane: local.y,
        radial: local.x,
    })
}

/// Closed form of the torque-free rigid body spinning about a principal axis k:
/// `λ² = −ω² (J_k − J_a)(J_k − J_b)/(J_a J_b)` (Euler's equations, body frame),
/// returned as the non-trivial pair; the other ten of the 12 eigenvalues are zero.
pub fn euler_closed_form(j: &[f64; 3], w: &[f64; 3]) -> Vec<c64> {
    let k = (0..3)
        .max_by(|&a, &b| w[a].abs().total_cmp(&w[b].abs()))
        .unwrap_or(0);
    let (a, b) = ((k + 1) % 3, (k + 2) % 3);
    let l2 = -w[k] * w[k] * (j[k] - j[a]) * (j[k] - j[b]) / (j[a] * j[b]);
    let l = if l2 >= 0.0 {
        c64::new(l2.sqrt(), 0.0)
    } else {
        c64::new(0.0, (-l2).sqrt())
    };
    vec![-l, l]
}
