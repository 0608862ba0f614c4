//! Where a mode's coordinates sit on the rotor: the hub, the drivetrain's generator,
//! and every blade body (bearing, beam nodes) with its span station, the rotations
//! that take its floating-frame DOFs into the blade's *coned* frame, and the masses
//! that weigh each component.
//!
//! Coordinates (see [`crate::kinematics::floating_frame`]): body `k` owns DOFs
//! `6k..6k+6`. A blade body's translations `δp` are its position relative to the hub
//! in the blade frame `R_ψi = R_x(2πi/N)` (hub-frame components `R_ψi δp`), its
//! rotations `δθ` are in its own frame `R_k` (hub-frame components `R_k δθ`). The
//! blade's coned frame `C_i` (its bearing's orientation: columns span, chord =
//! in-plane, axis = out of plane; precone turns the span towards +X, pitch is not in
//! it) gives the components engineers read:
//!
//! ```text
//! t = C_iᵀ R_ψi δp = (axial [span], edge [in plane], flap [out of plane])   [m]
//! r = C_iᵀ R_k  δθ = (torsion [about span], flap slope, edge slope)       [rad]
//! ```
//!
//! Weights: the diagonal of the body's 6×6 mass block in those components
//! (`T M_kk Tᵀ`, `T = diag(C_iᵀR_ψi, C_iᵀR_k)`), so `Σ w_j |x_j|²` is the body's
//! share of the modal kinetic energy (up to the common factor ω²/2) with the coupling
//! between bodies left out. For the hub the block is the whole rotor's rigid-body
//! inertia (its DOFs carry every body), so the hub share measures the rigid-rotor
//! motion.

use crate::linalg::Triplets;
use crate::model::rigid_body::BodyRole;
use crate::model::rotor::blade_frame;
use crate::model::Model;
use nalgebra::{Matrix3, Matrix6};

/// One blade body: its DOF offset, span station and the maps into the coned frame.
#[derive(Clone, Debug)]
pub struct BladeBody {
    /// First of the body's six system DOFs.
    pub dof: usize,
    /// Distance from the blade root along the coned span axis [m] (the bearing: 0).
    pub span: f64,
    /// `C_iᵀ R_ψi`: translation DOFs → coned components.
    pub trans: Matrix3<f64>,
    /// `C_iᵀ R_k`: rotation DOFs → coned components.
    pub rot: Matrix3<f64>,
    /// Mass weights of the six coned components (axial, edge, flap, torsion, flap
    /// slope, edge slope) [kg, kg·m²].
    pub weight: [f64; 6],
}

/// The rotor layout of a model (empty blades for a model that is not a rotor).
#[derive(Clone, Debug)]
pub struct Layout {
    /// Number of structural DOFs.
    pub n: usize,
    /// Number of blades N (0: not a rotor, or fewer than 3 blades).
    pub blades: usize,
    /// DOF offset of the hub and the mass weights of its six DOFs (X, Y, Z
    /// translation, rotation about X, Y, Z; hub frame).
    pub hub: usize,
    pub hub_weight: [f64; 6],
    /// The drivetrain's generator (the torque body), if the model has one: DOF
    /// offset and weights.
    pub generator: Option<(usize, [f64; 6])>,
    /// Other non-blade bodies (DOF offset, weights).
    pub others: Vec<(usize, [f64; 6])>,
    /// `bodies[i]`: blade i's bodies, root to tip (the same count on every blade).
    pub bodies: Vec<Vec<BladeBody>>,
    /// Rotor speed Ω about X [rad/s] (sign: direction of rotation).
    pub speed: f64,
    /// Blade length [m] (largest span station).
    pub length: f64,
}

/// The diagonal of `T B Tᵀ`, `T = diag(a, b)`.
fn rotated_diagonal(bl: &Matrix6<f64>, a: &Matrix3<f64>, b: &Matrix3<f64>) -> [f64; 6] {
    let mut t = Matrix6::zeros();
    t.fixed_view_mut::<3, 3>(0, 0).copy_from(a);
    t.fixed_view_mut::<3, 3>(3, 3).copy_from(b);
    let r = t * bl * t.transpose();
    std::array::from_fn(|j| r[(j, j)].max(0.0))
}

/// Per-body diagonal blocks of `mass`, one pass over the entries.
fn blocks(mass: &Triplets, bodies: usize) -> Vec<Matrix6<f64>> {
    let mut out = vec![Matrix6::zeros(); bodies];
    for &(r, c, v) in &mass.entries {
        if r / 6 == c / 6 && r / 6 < bodies {
            out[r / 6][(r % 6, c % 6)] += v;
        }
    }
    out
}

impl Layout {
    /// The layout of `model`, with `mass` its mass matrix in physical floating-frame
    /// coordinates and `blade_frames` whether blade translations are in their blade
    /// frames (the linearization option; else in hub-frame components).
    pub fn new(model: &Model, mass: &Triplets, blade_frames: bool) -> Self {
        let n = model.dof_count();
        // any N ≥ 1 (N < 3 only with a locked hub, where the blades are decoupled)
        let nb = model.blade_count;
        let mb = blocks(mass, model.bodies.len());
        let diag = |k: usize| -> [f64; 6] { std::array::from_fn(|j| mb[k][(j, j)].max(0.0)) };
        let hub = model.hub;
        let generator = model.torque_body.map(|g| (6 * g, diag(g)));
        let mut others = vec![];
        let mut bodies: Vec<Vec<BladeBody>> = vec![vec![]; nb];
        // each blade's coned frame: its bearing's orientation
        let coned: Vec<Matrix3<f64>> = (0..nb)
            .map(|i| {
                model
                    .bodies
                    .iter()
                    .find(|b| b.blade == Some(i) && b.role == BodyRole::Bearing)
                    .map(|b| b.orientation)
                    .unwrap_or_else(|| blade_frame(i, nb))
            })
            .collect();
        let root: Vec<Option<nalgebra::Vector3<f64>>> = (0..nb)
            .map(|i| {
                model
                    .bodies
                    .iter()
                    .find(|b| b.blade == Some(i))
                    .map(|b| b.position)
            })
            .collect();
        for (k, b) in model.bodies.iter().enumerate() {
            match b.blade {
                Some(i) if i < nb => {
                    let c = coned[i];
                    let psi = if blade_frames {
                        crate::math::rot_x(2.0 * std::f64::consts::PI * i as f64 / nb as f64)
                    } else {
                        Matrix3::identity()
                    };
                    let trans = c.transpose() * psi;
                    let rot = c.transpose() * b.orientation;
                    let span = root[i].map_or(0.0, |r0| (b.position - r0).dot(&c.column(0)));
                    bodies[i].push(BladeBody {
                        dof: 6 * k,
                        span,
                        trans,
                        rot,
                        weight: rotated_diagonal(&mb[k], &trans, &rot),
                    });
                }
                _ if k == hub => {}
                _ if Some(k) == model.torque_body => {}
                _ => others.push((6 * k, diag(k))),
            }
        }
        let per = bodies.first().map_or(0, |b| b.len());
        let alike = bodies.iter().all(|b| b.len() == per);
        let (nb, bodies) = if alike { (nb, bodies) } else { (0, vec![]) };
        let length = bodies.iter().flatten().map(|b| b.span).fold(0.0, f64::max);
        Self {
            n,
            blades: nb,
            hub: 6 * hub,
            hub_weight: diag(hub),
            generator,
            others,
            bodies,
            speed: model.spin.x,
            length,
        }
    }

    /// Mass weight of every system DOF: the diagonal of `mass` (clamped at 0), the
    /// weight of the inner product `⟨a, b⟩ = Σ w_j conj(a_j) b_j` used for MAC and
    /// normalization.
    pub fn dof_weights(&self, mass: &Triplets) -> Vec<f64> {
        let mut w = vec![0.0; self.n];
        for &(r, c, v) in &mass.entries {
            if r == c && r < self.n {
                w[r] += v;
            }
        }
        w.iter_mut().for_each(|x| *x = x.max(0.0));
        w
    }
}
