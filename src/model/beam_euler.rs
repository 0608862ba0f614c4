//! Three-dimensional Euler–Bernoulli beam element with the simplified corotational
//! formulation of the paper (Eqs. 2–3) and lumped mass.
//!
//! Local element DOFs (frame F, x along the chord A→B):
//! `[u₁ v₁ w₁ θx₁ θy₁ θz₁ u₂ v₂ w₂ θx₂ θy₂ θz₂]`; bending in the x–y plane uses
//! `EI_z` with `θz = dv/dx`, bending in the x–z plane uses `EI_y` with `θy = −dw/dx`.
//!
//! * `K_m`: the classical 12×12 material stiffness (Przemieniecki, *Theory of Matrix
//!   Structural Analysis*, 1968, §5.6).
//! * `K_g`: the geometric stiffness of an axially loaded element from the cubic
//!   Hermite shape functions (Przemieniecki §15), proportional to the axial force N,
//!   built on a length that is a typed choice ([`KgLength`]).
//! * Corotation: `R◇ = diag[R_F, R_AᵀR_F, R_F, R_BᵀR_F]` (Eq. 2) maps local element
//!   quantities to the mixed basis (translations inertial, rotations node-local), and
//!   the paper's tangent is `K_t⁰ = R◇ (K_m + K_g) R◇ᵀ` (Eq. 3). It omits the rotation
//!   of shear forces and bending moments (the consistent corotational tangent has
//!   them); see [`BeamElement::internal_force`] for the forces it belongs to.
//! * Lumped mass: each element end receives half the element's mass `ρA·L₀/2` and the
//!   rotary inertia `diag(ρ(I_y+I_z), ρI_y, ρI_z)·L₀/2` in the element frame.

use crate::math::{exp_so3, log_so3, mul3, norm, rotation_between, Jet, Real};
use crate::model::rigid_body::MassProperties;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

pub type M12 = SMatrix<f64, 12, 12>;
pub type V12 = SVector<f64, 12>;

/// Isotropic linear-elastic material.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Young's modulus E [Pa].
    pub young: f64,
    /// Poisson's ratio ν [−].
    pub poisson: f64,
    /// Density ρ [kg/m³].
    pub density: f64,
}

impl Material {
    /// Steel as in the paper: E = 2.1e11 Pa, ν = 0.3, ρ = 7800 kg/m³.
    pub fn steel() -> Self {
        Self {
            young: 2.1e11,
            poisson: 0.3,
            density: 7800.0,
        }
    }
    /// Shear modulus G = E / (2(1+ν)) [Pa].
    pub fn shear_modulus(&self) -> f64 {
        self.young / (2.0 * (1.0 + self.poisson))
    }
}

/// Cross-section stiffness and inertia per unit length. Axes: local y (chord),
/// local z (thickness).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct BeamSection {
    /// Axial stiffness EA [N].
    pub ea: f64,
    /// Torsional stiffness GJ [N·m²].
    pub gj: f64,
    /// Bending stiffness about local y, EI_y [N·m²] (deflection along local z).
    pub ei_y: f64,
    /// Bending stiffness about local z, EI_z [N·m²] (deflection along local y).
    pub ei_z: f64,
    /// Mass per length ρA [kg/m].
    pub rho_a: f64,
    /// Rotary inertia per length about local y, ρI_y [kg·m].
    pub rho_iy: f64,
    /// Rotary inertia per length about local z, ρI_z [kg·m].
    pub rho_iz: f64,
    /// Polar radius of gyration squared (I_y + I_z)/A [m²], for the torsional term of K_g.
    pub polar_gyration2: f64,
}

/// Saint-Venant torsion constant of a solid rectangle `a × b` [m⁴] (series solution,
/// Timoshenko & Goodier §109): `J = a b³/3 · [1 − (192/π⁵)(b/a) Σ_{n odd} tanh(nπa/2b)/n⁵]`, a ≥ b.
pub fn rectangle_torsion_constant(a: f64, b: f64) -> f64 {
    let (a, b) = if a >= b { (a, b) } else { (b, a) };
    let mut sum = 0.0;
    let mut n = 1.0_f64;
    while n < 201.0 {
        sum += (n * std::f64::consts::PI * a / (2.0 * b)).tanh() / n.powi(5);
        n += 2.0;
    }
    a * b.powi(3) / 3.0 * (1.0 - 192.0 / std::f64::consts::PI.powi(5) * (b / a) * sum)
}

impl BeamSection {
    /// Solid rectangle: `chord` along local y [m], `thickness` along local z [m].
    pub fn rectangle(chord: f64, thickness: f64, mat: &Material) -> Self {
        let area = chord * thickness;
        let iy = chord * thickness.powi(3) / 12.0;
        let iz = thickness * chord.powi(3) / 12.0;
        let jt = rectangle_torsion_constant(chord, thickness);
        Self {
            ea: mat.young * area,
            gj: mat.shear_modulus() * jt,
            ei_y: mat.young * iy,
            ei_z: mat.young * iz,
            rho_a: mat.density * area,
            rho_iy: mat.density * iy,
            rho_iz: mat.density * iz,
            polar_gyration2: (iy + iz) / area,
        }
    }
}

/// The length the geometric stiffness `K_g` is built on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum KgLength {
    /// Unstretched reference length L₀ (the paper's choice).
    #[default]
    Reference,
    /// Current chord length l of the deformed element.
    Current,
}

/// Classical local material stiffness `K_m` (12×12) of a 3-D Euler–Bernoulli element.
pub fn local_material_stiffness(s: &BeamSection, l: f64) -> M12 {
    let mut k = M12::zeros();
    let ea = s.ea / l;
    let gj = s.gj / l;
    k[(0, 0)] = ea;
    k[(0, 6)] = -ea;
    k[(6, 6)] = ea;
    k[(3, 3)] = gj;
    k[(3, 9)] = -gj;
    k[(9, 9)] = gj;
    let bending = |ei: f64| {
        [
            12.0 * ei / l.powi(3),
            6.0 * ei / l.powi(2),
            4.0 * ei / l,
            2.0 * ei / l,
        ]
    };
    add_bending_planes(&mut k, bending(s.ei_z), bending(s.ei_y));
    symmetrize_upper(&mut k);
    k
}

/// Local geometric stiffness `K_g` (12×12) for axial force `n` [N] (tension > 0) on
/// length `l` [m] (Przemieniecki): `N/L · [6/5, L/10, 2L²/15, −L²/30]` pattern for both
/// bending planes and `N·(I_p/A)/L` for torsion.
pub fn local_geometric_stiffness(n: f64, l: f64, polar_gyration2: f64) -> M12 {
    let mut k = M12::zeros();
    let p = n / l;
    let (a, b, c, d) = (
        6.0 / 5.0 * p,
        l / 10.0 * p,
        2.0 * l * l / 15.0 * p,
        -l * l / 30.0 * p,
    );
    add_bending_planes(&mut k, [a, b, c, d], [a, b, c, d]);
    // torsion
    let t = p * polar_gyration2;
    k[(3, 3)] = t;
    k[(3, 9)] = -t;
    k[(9, 9)] = t;
    symmetrize_upper(&mut k);
    k
}

/// Sets the upper triangle of both bending planes from their coefficients
/// `[a, b, c, d]` (the `[12, 6L, 4L², 2L²]`-type pattern of K_m and K_g): the x–y plane
/// couples v (1, 7) with θz (5, 11), the x–z plane w (2, 8) with θy (4, 10), with
/// the opposite sign of the v–θ coupling (θy = −dw/dx).
fn add_bending_planes(k: &mut M12, xy: [f64; 4], xz: [f64; 4]) {
    for ((v, t, sign), [a, b, c, d]) in [((1, 5, 1.0), xy), ((2, 4, -1.0), xz)] {
        let (v2, t2) = (v + 6, t + 6);
        let b = sign * b;
        k[(v, v)] = a;
        k[(v, t)] = b;
        k[(v, v2)] = -a;
        k[(v, t2)] = b;
        k[(t, t)] = c;
        k[(t, v2)] = -b;
        k[(t, t2)] = d;
        k[(v2, v2)] = a;
        k[(v2, t2)] = -b;
        k[(t2, t2)] = c;
    }
}

fn symmetrize_upper(k: &mut M12) {
    for i in 0..12 {
        for j in 0..i {
            k[(i, j)] = k[(j, i)];
        }
    }
}

/// Which local end forces the corotational element produces from its local
/// deformation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum BeamForce {
    /// The paper's simplified corotational force `f = R◇ K_m d_local`: the shear
    /// forces of `K_m` balance the end moments over the unstretched length L₀, so the
    /// element's end forces leave a moment `V·(l − L₀)` in the current configuration.
    #[default]
    Paper,
    /// The same axial force, torsion and end moments, with the shear forces from
    /// moment equilibrium over the current chord l (`V = −(M_A + M_B)/l`): the end
    /// forces are self-equilibrated in the current configuration, so rigid rotations
    /// of the deformed element are an exact symmetry of both its force (column) and
    /// its work (row): `Kφ = 0` and `φᵀK = 0`. Used by the consistent formulation.
    Equilibrated,
}

/// A two-node beam element between bodies `a` and `b` (both beam nodes).
#[derive(Clone, Debug)]
pub struct BeamElement {
    pub a: usize,
    pub b: usize,
    pub section: BeamSection,
    /// Unstretched length L₀ [m].
    pub length: f64,
    /// Element frame in node a's local frame (`S_A`, so that `R_A S_A = E` at rest).
    pub offset_a: Matrix3<f64>,
    /// Element frame in node b's local frame (`S_B`).
    pub offset_b: Matrix3<f64>,
    /// The end-force model.
    pub force: BeamForce,
}

/// The corotated frame and the local deformation of an element (scalar `T`: `f64`,
/// or [`Jet`] when differentiating).
#[derive(Clone, Debug)]
pub struct Corotation<T: Real = f64> {
    /// Rotation tensor R_F of the corotated frame F (local → inertial).
    pub frame: Matrix3<T>,
    /// Current chord length l [m].
    pub chord: T,
    /// Local deformation `[0,0,0, θ_A, l−L₀, 0,0, θ_B]` [m, rad].
    pub d_local: SVector<T, 12>,
}

/// `K x` for a constant matrix `K` and a vector of any [`Real`] `x`, each entry
/// summed over the columns in order with `K`'s exact zeros skipped (they add
/// nothing): the value of the general product, at the cost of the nonzeros only
/// (`K_m` is half zeros; with [`Jet`]s every skipped product is 12 derivative lanes).
fn constant_times<T: Real>(k: &M12, x: &SVector<T, 12>) -> SVector<T, 12> {
    let mut y = SVector::<T, 12>::zeros();
    for i in 0..12 {
        let mut s = T::zero();
        for j in 0..12 {
            let kij = k[(i, j)];
            if kij != 0.0 {
                s += x[j] * kij;
            }
        }
        y[i] = s;
    }
    y
}

/// The paper's beam tangent split into its two named parts (mixed basis, 12×12).
#[derive(Clone, Debug)]
pub struct BeamTangent {
    /// `R◇ K_m R◇ᵀ`.
    pub km: M12,
    /// `R◇ K_g R◇ᵀ`.
    pub kg: M12,
    /// Axial force N [N] (tension > 0).
    pub axial_force: f64,
}

impl BeamElement {
    /// The corotated frame F at mid-span and the local deformation, for node poses
    /// `(x_a, R_a)`, `(x_b, R_b)` (inertial) [m, −].
    ///
    /// F: the mean of the two node frames `G_m = G_A exp(½ log(G_AᵀG_B))`, turned by
    /// the smallest rotation that aligns its x axis with the chord.
    pub fn corotation<T: Real>(
        &self,
        xa: &Vector3<T>,
        ra: &Matrix3<T>,
        xb: &Vector3<T>,
        rb: &Matrix3<T>,
    ) -> Corotation<T> {
        let chord_vec = xb - xa;
        let l = norm(&chord_vec);
        let e1 = chord_vec / l;
        let ga = mul3(ra, &self.offset_a.map(T::cst));
        let gb = mul3(rb, &self.offset_b.map(T::cst));
        let gm = mul3(
            &ga,
            &exp_so3(&(log_so3(&mul3(&ga.transpose(), &gb)) * T::cst(0.5))),
        );
        let f = mul3(&rotation_between(&gm.column(0).into_owned(), &e1), &gm);
        let ta = log_so3(&mul3(&f.transpose(), &ga));
        let tb = log_so3(&mul3(&f.transpose(), &gb));
        let mut d = SVector::<T, 12>::zeros();
        d.fixed_rows_mut::<3>(3).copy_from(&ta);
        d[6] = l - T::cst(self.length);
        d.fixed_rows_mut::<3>(9).copy_from(&tb);
        Corotation {
            frame: f,
            chord: l,
            d_local: d,
        }
    }

    /// `R◇ = diag[R_F, R_AᵀR_F, R_F, R_BᵀR_F]` (Eq. 2).
    pub fn r_diamond<T: Real>(
        frame: &Matrix3<T>,
        ra: &Matrix3<T>,
        rb: &Matrix3<T>,
    ) -> SMatrix<T, 12, 12> {
        let mut r = SMatrix::<T, 12, 12>::zeros();
        r.fixed_view_mut::<3, 3>(0, 0).copy_from(frame);
        r.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(ra.transpose() * frame));
        r.fixed_view_mut::<3, 3>(6, 6).copy_from(frame);
        r.fixed_view_mut::<3, 3>(9, 9)
            .copy_from(&(rb.transpose() * frame));
        r
    }

    /// Elastic internal force in the mixed basis `[f_A, m_A, f_B, m_B]` (forces
    /// inertial [N], moments node-local [N·m]) of the simplified corotational
    /// formulation: `f = R◇ K_m d_local`. It is the force the nodes exert on the
    /// element (it enters the residual with a + sign).
    pub fn internal_force<T: Real>(
        &self,
        xa: &Vector3<T>,
        ra: &Matrix3<T>,
        xb: &Vector3<T>,
        rb: &Matrix3<T>,
    ) -> SVector<T, 12> {
        let c = self.corotation(xa, ra, xb, rb);
        let mut fl = constant_times(
            &local_material_stiffness(&self.section, self.length),
            &c.d_local,
        );
        if self.force == BeamForce::Equilibrated {
            // local order [F_A, M_A, F_B, M_B]; x–y plane: F_yB l + M_zA + M_zB = 0,
            // x–z plane: −F_zB l + M_yA + M_yB = 0
            let vy = -(fl[5] + fl[11]) / c.chord;
            let vz = (fl[4] + fl[10]) / c.chord;
            fl[7] = vy;
            fl[1] = -vy;
            fl[8] = vz;
            fl[2] = -vz;
        }
        // R◇ fl block by block (R◇ is block diagonal)
        let blocks = [
            c.frame,
            mul3(&ra.transpose(), &c.frame),
            c.frame,
            mul3(&rb.transpose(), &c.frame),
        ];
        let mut f = SVector::<T, 12>::zeros();
        for (b, r) in blocks.iter().enumerate() {
            let v = r * fl.fixed_rows::<3>(3 * b);
            f.fixed_rows_mut::<3>(3 * b).copy_from(&v);
        }
        f
    }

    /// The consistent tangent `∂f/∂q` of [`BeamElement::internal_force`] (12×12, mixed
    /// basis; columns: node translations [m] and local rotation increments [rad],
    /// `R ← R exp(δθ̃)`), by forward-mode automatic differentiation: one evaluation of the
    /// internal force on [`Jet`]s carrying all 12 directions (bitwise the 12
    /// dual-number evaluations, one per column), exact to round-off. It contains
    /// `R◇ K_m R◇ᵀ`, the geometric stiffness of the axial force on the current length,
    /// and the rotation of shear forces and bending moments.
    pub fn consistent_tangent(
        &self,
        xa: &Vector3<f64>,
        ra: &Matrix3<f64>,
        xb: &Vector3<f64>,
        rb: &Matrix3<f64>,
    ) -> M12 {
        // all 12 directions in one evaluation (bitwise the 12 dual-number passes)
        type J = Jet<12>;
        let lift3 = |v: &Vector3<f64>| v.map(J::cst);
        let lift33 = |m: &Matrix3<f64>| m.map(J::cst);
        let v = |i: usize| Vector3::new(J::var(0.0, i), J::var(0.0, i + 1), J::var(0.0, i + 2));
        let xa2 = lift3(xa) + v(0);
        let ra2 = mul3(&lift33(ra), &exp_so3(&v(3)));
        let xb2 = lift3(xb) + v(6);
        let rb2 = mul3(&lift33(rb), &exp_so3(&v(9)));
        let f = self.internal_force(&xa2, &ra2, &xb2, &rb2);
        let mut k = M12::zeros();
        for (row, fi) in f.iter().enumerate() {
            for (col, d) in fi.du.iter().enumerate() {
                k[(row, col)] = *d;
            }
        }
        k
    }

    /// Axial force N = EA (l − L₀)/L₀ [N] of the current configuration.
    pub fn axial_force(&self, c: &Corotation) -> f64 {
        self.section.ea * (c.chord - self.length) / self.length
    }

    /// The paper's tangent `K_t⁰ = R◇ (K_m + K_g) R◇ᵀ` (Eq. 3), in its two parts.
    pub fn tangent(
        &self,
        xa: &Vector3<f64>,
        ra: &Matrix3<f64>,
        xb: &Vector3<f64>,
        rb: &Matrix3<f64>,
        kg_length: KgLength,
    ) -> BeamTangent {
        let c = self.corotation(xa, ra, xb, rb);
        let rd = Self::r_diamond(&c.frame, ra, rb);
        let n = self.axial_force(&c);
        let lg = match kg_length {
            KgLength::Reference => self.length,
            KgLength::Current => c.chord,
        };
        let km = rd * local_material_stiffness(&self.section, self.length) * rd.transpose();
        let kg =
            rd * local_geometric_stiffness(n, lg, self.section.polar_gyration2) * rd.transpose();
        BeamTangent {
            km,
            kg,
            axial_force: n,
        }
    }

    /// Lumped mass of one element end, expressed in that node's local frame `offset`.
    pub fn lumped_end_mass(&self, offset: &Matrix3<f64>) -> MassProperties {
        let h = 0.5 * self.length;
        let s = &self.section;
        let j_elem =
            Matrix3::from_diagonal(&Vector3::new(s.rho_iy + s.rho_iz, s.rho_iy, s.rho_iz)) * h;
        MassProperties {
            mass: s.rho_a * h,
            offset: Vector3::zeros(),
            inertia: offset * j_elem * offset.transpose(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn blade_section() -> BeamSection {
        BeamSection::rectangle(0.6, 0.2, &Material::steel())
    }

    /// A 0.6 m element of the paper's blade section between bodies 0 and 1, with the
    /// same element frame `offset` at both nodes and the paper's end forces.
    fn element(offset: Matrix3<f64>) -> BeamElement {
        BeamElement {
            a: 0,
            b: 1,
            section: blade_section(),
            length: 0.6,
            offset_a: offset,
            offset_b: offset,
            force: BeamForce::Paper,
        }
    }

    #[test]
    fn section_properties_of_the_paper_blade() {
        let s = blade_section();
        assert!((s.rho_a - 936.0).abs() < 1e-9);
        assert!((s.ei_y - 8.4e7).abs() < 1e-3);
        assert!((s.ei_z - 7.56e8).abs() < 1e-2);
        // GJ = G · J_SV, J_SV(0.6 × 0.2) by the series, ≈ 1.2644e-3 m⁴.
        let g = Material::steel().shear_modulus();
        assert!((g - 8.0769e10).abs() / 8.0769e10 < 1e-4);
        let j = rectangle_torsion_constant(0.6, 0.2);
        assert!((j - 1.2644e-3).abs() < 1e-6, "{j}");
        // Thin-strip limit: J → a b³ / 3.
        assert!((rectangle_torsion_constant(100.0, 1.0) / (100.0 / 3.0) - 1.0).abs() < 7e-3);
    }

    #[test]
    fn km_is_symmetric_with_rigid_body_modes_in_its_null_space() {
        let s = blade_section();
        let l = 0.6;
        let k = local_material_stiffness(&s, l);
        assert!((k - k.transpose()).norm() < 1e-6);
        // closed-form spot checks
        assert_eq!(k[(0, 0)], s.ea / l);
        assert_eq!(k[(1, 5)], 6.0 * s.ei_z / (l * l));
        assert_eq!(k[(2, 4)], -6.0 * s.ei_y / (l * l));
        assert_eq!(k[(4, 10)], 2.0 * s.ei_y / l);
        assert_eq!(k[(3, 9)], -s.gj / l);
        // rigid modes: 3 translations, rotations about x, y, z through node A.
        let mut modes = vec![];
        for t in 0..3 {
            let mut m = V12::zeros();
            m[t] = 1.0;
            m[6 + t] = 1.0;
            modes.push(m);
        }
        let mut rz = V12::zeros(); // rotation about z: v = x θ, θz = θ
        rz[5] = 1.0;
        rz[11] = 1.0;
        rz[7] = l;
        let mut ry = V12::zeros(); // rotation about y: w = −x θ, θy = θ
        ry[4] = 1.0;
        ry[10] = 1.0;
        ry[8] = -l;
        let mut rx = V12::zeros();
        rx[3] = 1.0;
        rx[9] = 1.0;
        modes.extend([rx, ry, rz]);
        for m in modes {
            assert!((k * m).norm() < 1e-6 * k.norm(), "{:?}", (k * m).norm());
        }
    }

    /// Local internal force of a von Kármán (second-order) element with cubic
    /// Hermite bending and linear axial interpolation; its tangent at a straight,
    /// axially prestressed state is `K_m + K_g(N, L)`.
    fn von_karman_force(s: &BeamSection, l: f64, d: &V12) -> V12 {
        // Gauss–Legendre, 4 points on [0, L].
        let gp = [
            -0.861_136_311_594_052_6,
            -0.339_981_043_584_856_3,
            0.339_981_043_584_856_3,
            0.861_136_311_594_052_6,
        ];
        let gw = [
            0.347_854_845_137_453_9,
            0.652_145_154_862_546_1,
            0.652_145_154_862_546_1,
            0.347_854_845_137_453_9,
        ];
        let mut f = local_material_stiffness(s, l) * d;
        // add the nonlinear axial-strain part: N = EA(u'+½(v'²+w'²)), f += ∂/∂d ∫ ... (energy)
        // Energy U = ∫ EA/2 (u' + ½(v'² + w'²))² dx + bending + torsion; the linear part is
        // in K_m d; the remainder is computed here.
        let mut extra = V12::zeros();
        for (xi, w) in gp.iter().zip(gw.iter()) {
            let x = 0.5 * l * (1.0 + xi);
            let jw = 0.5 * l * w;
            let t = x / l;
            // derivatives of Hermite functions w.r.t. x
            let dn1 = (-6.0 * t + 6.0 * t * t) / l;
            let dn2 = 1.0 - 4.0 * t + 3.0 * t * t;
            let dn3 = (6.0 * t - 6.0 * t * t) / l;
            let dn4 = -2.0 * t + 3.0 * t * t;
            // v' uses (v1, θz1, v2, θz2); w' uses (w1, −θy1, w2, −θy2)
            let mut gv = V12::zeros();
            gv[1] = dn1;
            gv[5] = dn2;
            gv[7] = dn3;
            gv[11] = dn4;
            let mut gw_ = V12::zeros();
            gw_[2] = dn1;
            gw_[4] = -dn2;
            gw_[8] = dn3;
            gw_[10] = -dn4;
            let mut gu = V12::zeros();
            gu[0] = -1.0 / l;
            gu[6] = 1.0 / l;
            let up = gu.dot(d);
            let vp = gv.dot(d);
            let wp = gw_.dot(d);
            let q = 0.5 * (vp * vp + wp * wp);
            let strain = up + q;
            // ∂U/∂d of EA/2 strain² minus its linear part EA up gu
            let de = gu + gv * vp + gw_ * wp;
            extra += (de * (s.ea * strain) - gu * (s.ea * up)) * jw;
        }
        f += extra;
        f
    }

    #[test]
    fn kg_is_the_tangent_of_the_second_order_element_at_axial_prestress() {
        let s = blade_section();
        let l = 0.6;
        let stretch = 2e-5;
        let mut d0 = V12::zeros();
        d0[6] = stretch;
        let n = s.ea * stretch / l;
        let k_expected = local_material_stiffness(&s, l) + local_geometric_stiffness(n, l, 0.0);
        let h = 1e-7;
        for col in 0..12 {
            if col == 3 || col == 9 {
                continue; // the second-order model has no torsional prestress term
            }
            let mut dp = d0;
            dp[col] += h;
            let mut dm = d0;
            dm[col] -= h;
            let fd = (von_karman_force(&s, l, &dp) - von_karman_force(&s, l, &dm)) / (2.0 * h);
            for r in [1, 2, 4, 5, 7, 8, 10, 11] {
                let kg_part = k_expected[(r, col)] - local_material_stiffness(&s, l)[(r, col)];
                let err = fd[r] - k_expected[(r, col)];
                assert!(
                    err.abs() < 1e-6 * (n.abs() + 1.0) + 1e-9 * k_expected.norm(),
                    "({r},{col}) err {err} kg {kg_part}"
                );
            }
        }
    }

    #[test]
    fn corotational_force_vanishes_for_rigid_motion_and_axial_force_is_ea_strain() {
        let s = blade_section();
        let e = element(Matrix3::identity());
        let r = exp_so3(&Vector3::new(0.4, -0.7, 1.1));
        let xa = Vector3::new(1.0, 2.0, 3.0);
        let xb = xa + r * Vector3::new(0.6, 0.0, 0.0);
        let f = e.internal_force(&xa, &r, &xb, &r);
        assert!(f.norm() < 1e-12 * s.ea, "{}", f.norm());
        let xb2 = xa + r * Vector3::new(0.6 * (1.0 + 1e-4), 0.0, 0.0);
        let c = e.corotation(&xa, &r, &xb2, &r);
        assert!((e.axial_force(&c) - s.ea * 1e-4).abs() < 1e-3 * s.ea * 1e-4);
        let f = e.internal_force(&xa, &r, &xb2, &r);
        // equal and opposite axial forces along the rotated x axis
        let fa = Vector3::new(f[0], f[1], f[2]);
        let fb = Vector3::new(f[6], f[7], f[8]);
        assert!((fa + fb).norm() < 1e-6 * fa.norm());
        assert!((fb - r * Vector3::new(s.ea * 1e-4, 0.0, 0.0)).norm() < 1e-3 * fb.norm());
    }

    /// Column `col` of the tangent of the internal force by central differences with
    /// step `h` (translations [m], local rotation increments [rad]).
    fn fd_column(
        e: &BeamElement,
        (xa, ra, xb, rb): (&Vector3<f64>, &Matrix3<f64>, &Vector3<f64>, &Matrix3<f64>),
        col: usize,
        h: f64,
    ) -> V12 {
        let f = |sg: f64| {
            let mut d = [0.0; 12];
            d[col] = sg * h;
            let xa2 = xa + Vector3::new(d[0], d[1], d[2]);
            let ra2 = ra * exp_so3(&Vector3::new(d[3], d[4], d[5]));
            let xb2 = xb + Vector3::new(d[6], d[7], d[8]);
            let rb2 = rb * exp_so3(&Vector3::new(d[9], d[10], d[11]));
            e.internal_force(&xa2, &ra2, &xb2, &rb2)
        };
        (f(1.0) - f(-1.0)) / (2.0 * h)
    }

    #[test]
    fn paper_tangent_matches_fd_of_internal_force_for_unloaded_element() {
        // At the unstressed state the shear/moment-rotation terms vanish, so the
        // corotational tangent is exactly R◇ K_m R◇ᵀ.
        let e = element(Matrix3::identity());
        let r = exp_so3(&Vector3::new(0.2, 0.1, -0.3));
        let xa = Vector3::zeros();
        let xb = r * Vector3::new(0.6, 0.0, 0.0);
        let t = e.tangent(&xa, &r, &xb, &r, KgLength::Reference);
        let scale = t.km.norm();
        for col in 0..12 {
            let fd = fd_column(&e, (&xa, &r, &xb, &r), col, 1e-7);
            let err = (fd - t.km.column(col)).norm();
            assert!(err < 1e-6 * scale, "col {col}: {err}");
        }
        assert!(t.kg.norm() < 1e-9 * scale);
    }

    /// The automatic-differentiation tangent of a stretched, bent and twisted element,
    /// for both end-force models, against central differences of the internal force (h = 1e-6 · scale; the FD
    /// truncation error O(h²) is ≈1e-11 of ‖K‖), and at the unstressed state against
    /// `R◇ K_m R◇ᵀ` to round-off.
    #[test]
    fn ad_tangent_matches_fd_and_reduces_to_km_when_unstressed() {
        let e = element(exp_so3(&Vector3::new(0.0, 0.0, 0.1)));
        let ra = exp_so3(&Vector3::new(0.2, 0.1, -0.3));
        let rb = exp_so3(&Vector3::new(0.25, 0.05, -0.32));
        let xa = Vector3::new(0.1, -0.2, 0.3);
        let xb = xa + ra * Vector3::new(0.603, 0.01, -0.02);
        for force in [BeamForce::Paper, BeamForce::Equilibrated] {
            let e = BeamElement { force, ..e.clone() };
            let k = e.consistent_tangent(&xa, &ra, &xb, &rb);
            let scale = k.norm();
            for col in 0..12 {
                let fd = fd_column(&e, (&xa, &ra, &xb, &rb), col, 1e-6);
                let err = (fd - k.column(col)).norm();
                assert!(
                    err < 1e-7 * scale,
                    "{force:?} col {col}: {:.3e}",
                    err / scale
                );
            }
        }
        // unstressed straight element: exactly the paper's K_m part
        let xb0 = xa + ra * e.offset_a * Vector3::new(0.6, 0.0, 0.0);
        let k0 = e.consistent_tangent(&xa, &ra, &xb0, &ra);
        let t = e.tangent(&xa, &ra, &xb0, &ra, KgLength::Reference);
        assert!(
            (k0 - t.km).norm() <= 1e-12 * t.km.norm(),
            "{:.3e}",
            (k0 - t.km).norm() / t.km.norm()
        );
    }

    /// Net force and moment (about the origin, inertial) of the element's end forces
    /// in a stretched, bent configuration: zero to round-off for the equilibrated
    /// forces; the paper's leave the moment V·(l − L₀).
    #[test]
    fn equilibrated_end_forces_have_no_net_force_or_moment() {
        let mut e = BeamElement {
            force: BeamForce::Equilibrated,
            ..element(Matrix3::identity())
        };
        let ra = exp_so3(&Vector3::new(0.1, -0.2, 0.3));
        let rb = exp_so3(&Vector3::new(0.12, -0.15, 0.33));
        let xa = Vector3::new(0.3, 0.1, -0.2);
        let xb = xa + ra * Vector3::new(0.6006, 0.004, -0.003);
        let net = |e: &BeamElement| {
            let f = e.internal_force(&xa, &ra, &xb, &rb);
            let v = |i: usize| Vector3::new(f[i], f[i + 1], f[i + 2]);
            let force = v(0) + v(6);
            let moment = xa.cross(&v(0)) + xb.cross(&v(6)) + ra * v(3) + rb * v(9);
            (force.norm(), moment.norm(), f.norm())
        };
        let (fe, me, scale) = net(&e);
        assert!(
            fe < 1e-12 * scale && me < 1e-12 * scale,
            "{fe:e} {me:e} of {scale:e}"
        );
        e.force = BeamForce::Paper;
        let (_, mp, scale) = net(&e);
        assert!(
            mp > 1e-6 * scale,
            "the paper's forces leave a moment: {mp:e}"
        );
    }
}
