//! Beam terms: internal forces and the paper's tangent `K_t⁰ = R◇(K_m + K_g)R◇ᵀ`
//! (Eq. 3) mapped through the floating frame (`K_t¹ = B_fcᵀ K_t⁰ B_fc`, Eqs. 6–7).

use crate::linalg::Triplets;
use crate::math::exp_so3;
use crate::model::beam_euler::{KgLength, M12, V12};
use crate::model::Model;
use crate::transform::floating_frame::{FloatingFrame, State};
use faer::Mat;
use nalgebra::Vector3;

fn to_mat(k: &M12) -> Mat<f64> {
    Mat::from_fn(12, 12, |i, j| k[(i, j)])
}

/// Adds the projected elastic forces `B_fcᵀ f_int` to `out`.
pub fn force(model: &Model, ff: &FloatingFrame, state: &State, out: &mut [f64]) {
    for e in &model.beams {
        let f = e.internal_force(&state.x[e.a], &state.r[e.a], &state.x[e.b], &state.r[e.b]);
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
        let t = e.tangent(
            &state.x[e.a],
            &state.r[e.a],
            &state.x[e.b],
            &state.r[e.b],
            kg_length,
        );
        ff.project_matrix(&[e.a, e.b], &to_mat(&t.km), &mut km);
        ff.project_matrix(&[e.a, e.b], &to_mat(&t.kg), &mut kg);
        axial.push(t.axial_force);
    }
    (km, kg, axial)
}

/// The exact tangent of the corotational internal force by central differences on
/// each element (used by the Newton solver of the operating point, where only the
/// convergence rate depends on it).
pub fn consistent_tangent(model: &Model, ff: &FloatingFrame, state: &State) -> Triplets {
    let n = model.dof_count();
    let mut out = Triplets::new(n, n);
    for e in &model.beams {
        let (xa, ra, xb, rb) = (state.x[e.a], state.r[e.a], state.x[e.b], state.r[e.b]);
        let h_t = 1e-7 * e.length;
        let h_r = 1e-7;
        let mut k = M12::zeros();
        for col in 0..12 {
            let h = if col % 6 < 3 { h_t } else { h_r };
            let eval = |s: f64| -> V12 {
                let mut d = [0.0; 12];
                d[col] = s * h;
                let xa2 = xa + Vector3::new(d[0], d[1], d[2]);
                let ra2 = ra * exp_so3(&Vector3::new(d[3], d[4], d[5]));
                let xb2 = xb + Vector3::new(d[6], d[7], d[8]);
                let rb2 = rb * exp_so3(&Vector3::new(d[9], d[10], d[11]));
                e.internal_force(&xa2, &ra2, &xb2, &rb2)
            };
            let fd = (eval(1.0) - eval(-1.0)) / (2.0 * h);
            k.set_column(col, &fd);
        }
        ff.project_matrix(&[e.a, e.b], &to_mat(&k), &mut out);
    }
    out
}
