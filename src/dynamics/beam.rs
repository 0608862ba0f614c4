//! Beam terms: internal forces and the paper's tangent `K_t⁰ = R◇(K_m + K_g)R◇ᵀ`
//! (Eq. 3) mapped through the floating frame (`K_t¹ = B_fcᵀ K_t⁰ B_fc`, Eqs. 6–7).

use crate::kinematics::floating_frame::{FloatingFrame, State};
use crate::linalg::Triplets;
use crate::model::beam_euler::{KgLength, M12};
use crate::model::Model;
use faer::Mat;
use nalgebra::Vector3;

/// An element's forces depend on its nodes' positions only through the chord
/// `x_B − x_A`; it is passed as `(0, chord)` ([`State::chord`], full precision).
fn zero() -> Vector3<f64> {
    Vector3::zeros()
}

fn to_mat(k: &M12) -> Mat<f64> {
    Mat::from_fn(12, 12, |i, j| k[(i, j)])
}

/// Adds the projected elastic forces `B_fcᵀ f_int` to `out`.
pub fn force(model: &Model, ff: &FloatingFrame, state: &State, out: &mut [f64]) {
    for e in &model.beams {
        let c = state.chord(model, e.a, e.b);
        let f = e.internal_force(&zero(), &state.r[e.a], &c, &state.r[e.b]);
        ff.project_force(&[e.a, e.b], f.as_slice(), out);
    }
}

/// The paper's material and geometric stiffness, `(K_m, K_g)`, and the element
/// axial forces N [N].
pub fn matrices(
    model: &Model,
    ff: &FloatingFrame,
    state: &State,
    kg_length: KgLength,
) -> (Triplets, Triplets, Vec<f64>) {
    let n = model.dof_count();
    let (mut km, mut kg) = (Triplets::new(n, n), Triplets::new(n, n));
    let mut axial = vec![];
    for e in &model.beams {
        let c = state.chord(model, e.a, e.b);
        let t = e.tangent(&zero(), &state.r[e.a], &c, &state.r[e.b], kg_length);
        ff.project_element(e.a, e.b, &c, &to_mat(&t.km), &mut km);
        ff.project_element(e.a, e.b, &c, &to_mat(&t.kg), &mut kg);
        axial.push(t.axial_force);
    }
    (km, kg, axial)
}

/// The exact (consistent) tangent of the corotational internal forces, element by
/// element by automatic differentiation ([`crate::model::beam_euler::BeamElement::consistent_tangent`]),
/// projected through the floating frame. Used by the Newton solver of the operating
/// point and by the consistent formulation.
pub fn consistent_tangent(model: &Model, ff: &FloatingFrame, state: &State) -> Triplets {
    let n = model.dof_count();
    let mut out = Triplets::new(n, n);
    for e in &model.beams {
        let c = state.chord(model, e.a, e.b);
        let k = e.consistent_tangent(&zero(), &state.r[e.a], &c, &state.r[e.b]);
        ff.project_element(e.a, e.b, &c, &to_mat(&k), &mut out);
    }
    out
}
