//! The floating frame of the rotating centre (Eqs. 4–8).
//!
//! Every body other than the hub is described relative to the hub frame: its
//! translation by the relative position `p` in its blade frame `H_i`
//! (`R_Hi = R_H R_ψi`), its rotation by its own local virtual rotation. The variation
//! relation (Eq. 4) is
//!
//! ```text
//! δx_N = δr_H − R_H P̃ δθ_H + R_H R_ψi δp,      δθ_N = δθ_N          (P = R_ψi p)
//!        └ B_h ┘                └ B_b ┘
//! ```
//! so a body's original mixed-basis increments `[δx, δθ]` are `B [δq_h; δq_b]`.
//! Forces computed in the original basis (inertial forces, beam internal forces,
//! joint reactions, loads) are projected with `Bᵀ` frozen at the operating point and
//! their tangents transformed as `Bᵀ K B` (Eqs. 7 and 6 for two-node elements). The
//! hub block is written directly in the common hub frame H, i.e. already rotated
//! back as Eq. (8) prescribes; the blade blocks stay in their H_i frames, which makes
//! every blade's matrices identical for an isotropic rotor — the prerequisite of MBC.
//!
//! Freezing `B` drops `(∂Bᵀ/∂q)·f`; summed over all forces at a body that term is the
//! body's residual times `∂Bᵀ/∂q`, zero at an equilibrium, but it moves stiffness
//! between the named terms (this is how the paper splits Ki and Kc).

use crate::math::{exp_so3, exp_so3_minus_identity, skew};
use crate::model::Model;
use faer::Mat;
use nalgebra::{Matrix3, Vector3};

/// Absolute pose of every body: position [m] and orientation, inertial frame.
#[derive(Clone, Debug)]
pub struct State {
    pub x: Vec<Vector3<f64>>,
    /// Displacement from the reference position `x − X` [m], inertial, accumulated
    /// from the increments themselves: the difference of two nearby positions
    /// (a beam chord) is then `(X_b − X_a) + (u_b − u_a)`, accurate to ε|u| instead
    /// of ε|x|.
    pub u: Vec<Vector3<f64>>,
    pub r: Vec<Matrix3<f64>>,
}

impl State {
    /// The model's reference configuration.
    pub fn reference(model: &Model) -> Self {
        Self {
            x: model.bodies.iter().map(|b| b.position).collect(),
            u: vec![Vector3::zeros(); model.bodies.len()],
            r: model.bodies.iter().map(|b| b.orientation).collect(),
        }
    }
    /// `x_b − x_a` from the reference positions and the displacements [m].
    pub fn chord(&self, model: &Model, a: usize, b: usize) -> Vector3<f64> {
        (model.bodies[b].position - model.bodies[a].position) + (self.u[b] - self.u[a])
    }
}

/// Adds `BᵀKB` to `out` at the system columns `cols` of B.
fn scatter_congruence(
    cols: &[usize],
    b: &Mat<f64>,
    k: &Mat<f64>,
    out: &mut crate::linalg::Triplets,
) {
    let p = b.transpose() * k * b;
    for (i, &ci) in cols.iter().enumerate() {
        for (j, &cj) in cols.iter().enumerate() {
            out.push(ci, cj, p[(i, j)]);
        }
    }
}

/// How one body's original increments `[δx; δθ]` depend on system DOFs.
#[derive(Clone, Debug)]
pub struct BodyMap {
    /// `δx = Σ blocks (column offset, 3×3)`.
    pub x_blocks: Vec<(usize, Matrix3<f64>)>,
    /// Column offset of the body's own rotation increment `δθ` (the hub's for the hub).
    pub rot_col: usize,
    /// Blade frame rotation `R_ψi` (identity for the hub and non-blade bodies).
    pub blade_rot: Matrix3<f64>,
    /// Position relative to the hub, hub-frame components `P₀` [m] (zero for the hub).
    pub rel_pos: Vector3<f64>,
    pub is_hub: bool,
}

/// The floating frame, frozen at a configuration (the operating point).
#[derive(Clone, Debug)]
pub struct FloatingFrame {
    pub hub: usize,
    /// Hub orientation R_H at the freeze configuration.
    pub hub_rot: Matrix3<f64>,
    pub maps: Vec<BodyMap>,
}

impl FloatingFrame {
    /// Freezes the floating frame at `state`. `blade_frames = false` keeps every
    /// relative position in hub-frame components (R_ψi = I): the same physics in
    /// other coordinates, used to test that the transformation leaves spectra unchanged.
    pub fn new(model: &Model, state: &State, blade_frames: bool) -> Self {
        let hub = model.hub;
        let rh = state.r[hub];
        let xh = state.x[hub];
        let maps = (0..model.bodies.len())
            .map(|k| {
                if k == hub {
                    BodyMap {
                        x_blocks: vec![(6 * hub, Matrix3::identity())],
                        rot_col: 6 * hub + 3,
                        blade_rot: Matrix3::identity(),
                        rel_pos: Vector3::zeros(),
                        is_hub: true,
                    }
                } else {
                    let psi = match (blade_frames, model.bodies[k].blade) {
                        (true, Some(i)) => {
                            let n = model.blade_count.max(1);
                            crate::math::rot_x(2.0 * std::f64::consts::PI * i as f64 / n as f64)
                        }
                        _ => Matrix3::identity(),
                    };
                    let p = rh.transpose() * (state.x[k] - xh);
                    BodyMap {
                        x_blocks: vec![
                            (6 * hub, Matrix3::identity()),
                            (6 * hub + 3, -(rh * skew(&p))),
                            (6 * k, rh * psi),
                        ],
                        rot_col: 6 * k + 3,
                        blade_rot: psi,
                        rel_pos: p,
                        is_hub: false,
                    }
                }
            })
            .collect();
        Self {
            hub,
            hub_rot: rh,
            maps,
        }
    }

    /// Dense `B` (6·bodies.len() × cols.len()) of a group of bodies, over the sorted
    /// system columns it touches; returns `(columns, B)`.
    pub fn b_dense(&self, bodies: &[usize]) -> (Vec<usize>, Mat<f64>) {
        let mut cols: Vec<usize> = vec![];
        for &k in bodies {
            for (c, _) in &self.maps[k].x_blocks {
                cols.extend(*c..*c + 3);
            }
            cols.extend(self.maps[k].rot_col..self.maps[k].rot_col + 3);
        }
        cols.sort_unstable();
        cols.dedup();
        let pos = |c: usize| cols.binary_search(&c).expect("column collected above");
        let mut b = Mat::<f64>::zeros(6 * bodies.len(), cols.len());
        for (bi, &k) in bodies.iter().enumerate() {
            let m = &self.maps[k];
            for (c, blk) in &m.x_blocks {
                for i in 0..3 {
                    for j in 0..3 {
                        b[(6 * bi + i, pos(c + j))] += blk[(i, j)];
                    }
                }
            }
            for i in 0..3 {
                b[(6 * bi + 3 + i, pos(m.rot_col + i))] += 1.0;
            }
        }
        (cols, b)
    }

    /// Scatters `Bᵀ K B` of an original-basis matrix over `bodies` into `out`.
    pub fn project_matrix(
        &self,
        bodies: &[usize],
        k: &Mat<f64>,
        out: &mut crate::linalg::Triplets,
    ) {
        let (cols, b) = self.b_dense(bodies);
        scatter_congruence(&cols, &b, k, out);
    }

    /// [`Self::project_matrix`] for a two-node element `(a, b)` whose forces depend on
    /// the nodes' positions only through the chord and balance as forces
    /// (`K [I 0 I 0]ᵀ = 0`, `[I 0 I 0] K = 0`: a beam element). The hub's translation
    /// then drops out exactly, and its rotation enters as a rotation about node A,
    /// `δx_B − δx_A = −R_H (R_Hᵀc)~ δθ_H` with the chord `c = x_B − x_A` [m,
    /// inertial]: the stiff axial terms never multiply the nodes' distances from the
    /// hub, whose rounding (ε|P| per node) would otherwise leave ε·(EA/L)·|P| in the
    /// hub-rotation column, where a rigid rotation must give zero.
    pub fn project_element(
        &self,
        a: usize,
        b: usize,
        chord: &Vector3<f64>,
        k: &Mat<f64>,
        out: &mut crate::linalg::Triplets,
    ) {
        let h = self.hub;
        if a == h || b == h {
            return self.project_matrix(&[a, b], k, out);
        }
        let (cols, mut bm) = self.b_dense(&[a, b]);
        let pos = |c: usize| cols.binary_search(&c).expect("hub columns are in every B");
        let about_a = -(self.hub_rot * skew(&(self.hub_rot.transpose() * chord)));
        for j in 0..3 {
            let (ct, cr) = (pos(6 * h + j), pos(6 * h + 3 + j));
            for i in 0..3 {
                bm[(i, ct)] = 0.0;
                bm[(6 + i, ct)] = 0.0;
                bm[(i, cr)] = 0.0;
                bm[(6 + i, cr)] = about_a[(i, j)];
            }
        }
        scatter_congruence(&cols, &bm, k, out);
    }

    /// Adds `Bᵀ f` of an original-basis force over `bodies` to the generalized force `out`.
    pub fn project_force(&self, bodies: &[usize], f: &[f64], out: &mut [f64]) {
        for (bi, &k) in bodies.iter().enumerate() {
            let m = &self.maps[k];
            let fx = Vector3::new(f[6 * bi], f[6 * bi + 1], f[6 * bi + 2]);
            for (c, blk) in &m.x_blocks {
                let g = blk.transpose() * fx;
                for i in 0..3 {
                    out[c + i] += g[i];
                }
            }
            for i in 0..3 {
                out[m.rot_col + i] += f[6 * bi + 3 + i];
            }
        }
    }

    /// Row map `C_q B` of original-basis Jacobian rows over `bodies` into row `row` of `out`.
    pub fn project_row(
        &self,
        bodies: &[usize],
        row_orig: &[f64],
        row: usize,
        out: &mut crate::linalg::Triplets,
    ) {
        let mut g = vec![0.0; out.ncols];
        self.project_force(bodies, row_orig, &mut g);
        for (c, v) in g.into_iter().enumerate() {
            out.push(row, c, v);
        }
    }

    /// Applies system increments `dq` (6 per body: hub `[δr_H, δθ_H]`, others
    /// `[δp, δθ]`) with the exact kinematics `x = x_H + R_H R_ψ p`, `R ← R exp(δθ̃)`.
    pub fn apply_increment(&self, state: &State, dq: &[f64]) -> State {
        let hub = self.hub;
        let rh_old = state.r[hub];
        let xh_old = state.x[hub];
        let v3 = |k: usize| Vector3::new(dq[6 * k], dq[6 * k + 1], dq[6 * k + 2]);
        let w3 = |k: usize| Vector3::new(dq[6 * k + 3], dq[6 * k + 4], dq[6 * k + 5]);
        let xh = xh_old + v3(hub);
        let rh = rh_old * exp_so3(&w3(hub));
        // R_H − R_H,old without the cancellation of exp − I
        let drh = rh_old * exp_so3_minus_identity(&w3(hub));
        let mut out = state.clone();
        for k in 0..state.x.len() {
            if k == hub {
                out.x[k] = xh;
                out.u[k] = state.u[k] + v3(hub);
                out.r[k] = rh;
                continue;
            }
            let psi = self.maps[k].blade_rot;
            let p_old = psi.transpose() * rh_old.transpose() * (state.x[k] - xh_old);
            let p = p_old + v3(k);
            out.x[k] = xh + rh * psi * p;
            out.u[k] = state.u[k] + v3(hub) + drh * (psi * p_old) + rh * (psi * v3(k));
            out.r[k] = state.r[k] * exp_so3(&w3(k));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::Triplets;
    use crate::model::beam_euler::KgLength;
    use crate::model::rotor::RootFreedom;
    use crate::model::samples::{paper_flexible_rotor, PaperLoads};
    use crate::operating_point::{solve, NewtonParams};

    /// At a deformed, loaded, spinning operating point: the chords accumulated from
    /// the displacements equal the position differences (to the latter's rounding),
    /// and the element projection relative to node A equals the plain `BᵀKB`.
    #[test]
    fn element_projection_and_chords_agree_with_absolute_positions() {
        let m = paper_flexible_rotor(
            RootFreedom::XAxis,
            std::f64::consts::PI,
            PaperLoads::Follower.blade_loads(1.0),
        )
        .unwrap();
        let op = solve(&m, &NewtonParams::default()).unwrap();
        let s = &op.state;
        let ff = FloatingFrame::new(&m, s, true);
        let n = m.dof_count();
        let xscale = s.x.iter().map(|x| x.norm()).fold(0.0, f64::max);
        for e in &m.beams {
            let c = s.chord(&m, e.a, e.b);
            let d = s.x[e.b] - s.x[e.a];
            assert!((c - d).norm() <= 64.0 * f64::EPSILON * xscale, "{c} {d}");
            let t = e.tangent(
                &Vector3::zeros(),
                &s.r[e.a],
                &c,
                &s.r[e.b],
                KgLength::Current,
            );
            let k = Mat::from_fn(12, 12, |i, j| t.km[(i, j)] + t.kg[(i, j)]);
            let (mut plain, mut rel) = (Triplets::new(n, n), Triplets::new(n, n));
            ff.project_matrix(&[e.a, e.b], &k, &mut plain);
            ff.project_element(e.a, e.b, &c, &k, &mut rel);
            let (p, r) = (plain.to_dense(), rel.to_dense());
            let scale = plain.max_abs();
            let dev = (0..n)
                .flat_map(|i| (0..n).map(move |j| (i, j)))
                .map(|(i, j)| (p[(i, j)] - r[(i, j)]).abs())
                .fold(0.0, f64::max);
            // the plain projection's rounding: ε·(EA/L)·|P| on the hub columns
            assert!(
                dev <= 1e-10 * scale,
                "element {}–{}: {dev:e} vs {scale:e}",
                e.a,
                e.b
            );
            // the hub's translation drops out exactly
            for i in 0..n {
                for j in 0..3 {
                    assert_eq!(r[(i, 6 * m.hub + j)], 0.0);
                }
            }
        }
    }
}
