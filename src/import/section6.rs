//! Reduction of a 6×6 cross-section stiffness matrix to the properties of an
//! Euler–Bernoulli beam at its elastic centre and principal axes.
//!
//! Strains and forces are ordered `[γ_x, γ_y, ε, κ_x, κ_y, κ_z]` /
//! `[V_x, V_y, N, M_x, M_y, T]` (windIO / BeamDyn order) in a right-handed section
//! frame with z along the span; curvatures are right-hand rotation rates, so the axial
//! strain at a point (x, y) is `ε + κ_x·y − κ_y·x`.
//!
//! Moving the reference point by (dx, dy) relates the strains by `e_O = T e_P` with
//! `T = I` plus `T[γx,κz] = dy`, `T[γy,κz] = −dx`, `T[ε,κx] = −dy`, `T[ε,κy] = dx`,
//! and `K_P = Tᵀ K T` (energy invariance). Hence:
//! - tension (elastic) centre: `x_tc = −K35/K33`, `y_tc = K34/K33` (1-based indices);
//!   `EA = K33`;
//! - bending block there: the Schur complement `B = K_bb − k kᵀ/K33`, `k = (K34, K35)`;
//!   principal axes at `α = ½·atan(2B12/(B11 − B22))` (|α| ≤ π/4, so axis x′ stays the
//!   one nearest x), `EI_x = B′11`, `EI_y = B′22`;
//! - shear centre: the (dx, dy) that null `K16` and `K26`:
//!   `K_s·(dy, −dx) = −(K16, K26)`, `K_s = [K11 K12; K12 K22]`; torsional stiffness there
//!   `GJ = K66 + K16·dy − K26·dx`.
//!
//! Everything else is dropped by the Euler–Bernoulli element: the shear flexibility
//! (K11, K12, K22) and the material couplings left once the matrix is expressed at the
//! tension centre in the principal axes, which [`SectionCouplings`] measures.

/// A 6×6 matrix, rows and columns in the order of the module doc.
pub type Matrix6 = [[f64; 6]; 6];

/// Material couplings an Euler–Bernoulli element cannot carry, as correlation
/// coefficients |K̃ij| / √(K̃ii·K̃jj) of the matrix K̃ at the tension centre in the
/// principal bending axes (0 when a diagonal entry is 0).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct SectionCouplings {
    /// Axial–torsion (K̃36).
    pub axial_torsion: f64,
    /// Bending–torsion, the larger of K̃46 and K̃56.
    pub bending_torsion: f64,
    /// Shear–axial and shear–bending, the largest of K̃13…K̃25.
    pub shear_extension_bending: f64,
}

impl SectionCouplings {
    /// The element-wise maximum.
    pub fn max(self, o: Self) -> Self {
        Self {
            axial_torsion: self.axial_torsion.max(o.axial_torsion),
            bending_torsion: self.bending_torsion.max(o.bending_torsion),
            shear_extension_bending: self.shear_extension_bending.max(o.shear_extension_bending),
        }
    }
}

/// The Euler–Bernoulli properties of one section.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ReducedSection {
    /// Axial stiffness at the tension centre [N].
    pub ea: f64,
    /// Bending stiffness about the principal axis x′ [N·m²].
    pub ei_x: f64,
    /// Bending stiffness about the principal axis y′ [N·m²].
    pub ei_y: f64,
    /// Torsional stiffness about the shear centre [N·m²].
    pub gj: f64,
    /// Angle α from the section x axis to the principal axis x′, about +z [rad].
    pub principal_angle: f64,
    /// Tension centre (x, y) in the input section frame [m].
    pub tension_centre: [f64; 2],
    /// Shear centre (x, y) in the input section frame [m].
    pub shear_centre: [f64; 2],
    pub couplings: SectionCouplings,
}

/// Reduces a symmetric 6×6 stiffness matrix; the error names the broken condition.
pub fn reduce_section(k: &Matrix6) -> Result<ReducedSection, String> {
    let ea = k[2][2];
    if !(ea > 0.0) {
        return Err(format!("axial stiffness K33 must be > 0, got {ea:e}"));
    }
    let x_tc = -k[2][4] / ea;
    let y_tc = k[2][3] / ea;
    let b11 = k[3][3] - k[2][3] * k[2][3] / ea;
    let b22 = k[4][4] - k[2][4] * k[2][4] / ea;
    let b12 = k[3][4] - k[2][3] * k[2][4] / ea;
    if !(b11 > 0.0 && b22 > 0.0 && b11 * b22 > b12 * b12) {
        return Err(format!(
            "the bending block at the tension centre is not positive definite \
             (B11 = {b11:e}, B22 = {b22:e}, B12 = {b12:e})"
        ));
    }
    let alpha = if b11 != b22 {
        0.5 * (2.0 * b12 / (b11 - b22)).atan()
    } else if b12 == 0.0 {
        0.0
    } else {
        std::f64::consts::FRAC_PI_4 * b12.signum()
    };
    let (c, s) = (alpha.cos(), alpha.sin());
    let ei_x = b11 * c * c + 2.0 * b12 * s * c + b22 * s * s;
    let ei_y = b11 * s * s - 2.0 * b12 * s * c + b22 * c * c;

    let (k11, k12, k22, k16, k26) = (k[0][0], k[0][1], k[1][1], k[0][5], k[1][5]);
    let det = k11 * k22 - k12 * k12;
    let (x_sc, y_sc, gj) = if k11 > 0.0 && det > 0.0 {
        // Ks·(u, v) = −(K16, K26), u = dy, v = −dx.
        let u = (-k16 * k22 + k26 * k12) / det;
        let v = (-k26 * k11 + k16 * k12) / det;
        (-v, u, k[5][5] + k16 * u + k26 * v)
    } else if k16 == 0.0 && k26 == 0.0 {
        (0.0, 0.0, k[5][5])
    } else {
        return Err("shear–torsion couplings K16/K26 given without a positive definite shear block K11, K12, K22".into());
    };
    if !(gj > 0.0) {
        return Err(format!(
            "torsional stiffness at the shear centre must be > 0, got {gj:e}"
        ));
    }

    // K̃ = (T R)ᵀ K (T R): T moves to the tension centre, R turns to the principal axes.
    let mut tr = [[0.0; 6]; 6];
    for (i, row) in tr.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    tr[0][0] = c;
    tr[0][1] = -s;
    tr[1][0] = s;
    tr[1][1] = c;
    tr[3][3] = c;
    tr[3][4] = -s;
    tr[4][3] = s;
    tr[4][4] = c;
    let mut t = tr;
    // T·R: row γx gains dy·(row κz of R), etc.; R leaves κz and ε alone.
    t[0][5] = y_tc;
    t[1][5] = -x_tc;
    for j in 0..6 {
        t[2][j] = tr[2][j] - y_tc * tr[3][j] + x_tc * tr[4][j];
    }
    let mut kt = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..6 {
            let mut sum = 0.0;
            for a in 0..6 {
                for b in 0..6 {
                    sum += t[a][i] * k[a][b] * t[b][j];
                }
            }
            kt[i][j] = sum;
        }
    }
    let rho = |i: usize, j: usize| {
        let d = kt[i][i] * kt[j][j];
        if d > 0.0 {
            kt[i][j].abs() / d.sqrt()
        } else {
            0.0
        }
    };
    let mut shear = 0.0_f64;
    for i in 0..2 {
        for j in 2..5 {
            shear = shear.max(rho(i, j));
        }
    }
    Ok(ReducedSection {
        ea,
        ei_x,
        ei_y,
        gj,
        principal_angle: alpha,
        tension_centre: [x_tc, y_tc],
        shear_centre: [x_sc, y_sc],
        couplings: SectionCouplings {
            axial_torsion: rho(2, 5),
            bending_torsion: rho(3, 5).max(rho(4, 5)),
            shear_extension_bending: shear,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A decoupled section (EA, EI_x, EI_y, GJ, GA) at the tension centre (a, b), turned
    /// by β, expressed back at the origin: K = (T R)⁻ᵀ K₀ (T R)⁻¹ done by building the
    /// strain map of a point offset (−a, −b) and the inverse rotation.
    /// `d` = [EA, EI_x, EI_y, GJ, GA].
    fn section(d: [f64; 5], a: f64, b: f64, beta: f64) -> Matrix6 {
        let mut k0 = [[0.0; 6]; 6];
        let [ea, eix, eiy, gj, ga] = d;
        k0[0][0] = ga;
        k0[1][1] = 0.5 * ga;
        k0[2][2] = ea;
        k0[3][3] = eix;
        k0[4][4] = eiy;
        k0[5][5] = gj;
        // Strains at the centre from strains at the origin: e_C = M e_O, K_O = Mᵀ K0 M.
        let (c, s) = (beta.cos(), beta.sin());
        let mut rot = [[0.0; 6]; 6]; // e_principal = Rᵀ e
        for (i, row) in rot.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        rot[0][0] = c;
        rot[0][1] = s;
        rot[1][0] = -s;
        rot[1][1] = c;
        rot[3][3] = c;
        rot[3][4] = s;
        rot[4][3] = -s;
        rot[4][4] = c;
        // Offset: e_C = T(−a, −b)·e_O … i.e. the origin seen from the centre at (−a, −b).
        let mut off = [[0.0; 6]; 6];
        for (i, row) in off.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        off[0][5] = -b;
        off[1][5] = a;
        off[2][3] = b;
        off[2][4] = -a;
        let mut m = [[0.0; 6]; 6];
        for i in 0..6 {
            for j in 0..6 {
                m[i][j] = (0..6).map(|l| rot[i][l] * off[l][j]).sum();
            }
        }
        let mut k = [[0.0; 6]; 6];
        for i in 0..6 {
            for j in 0..6 {
                let mut sum = 0.0;
                for p in 0..6 {
                    for q in 0..6 {
                        sum += m[p][i] * k0[p][q] * m[q][j];
                    }
                }
                k[i][j] = sum;
            }
        }
        k
    }

    #[test]
    fn recovers_a_decoupled_section_moved_and_turned() {
        let (ea, eix, eiy, gj) = (2.0e10, 1.5e10, 5.0e9, 2.0e8);
        let (a, b, beta) = (0.3, -0.12, 0.2);
        let k = section([ea, eix, eiy, gj, 3.0e9], a, b, beta);
        let r = reduce_section(&k).unwrap();
        let rel = |x: f64, y: f64| ((x - y) / y).abs();
        assert!(rel(r.ea, ea) < 1e-12);
        assert!(rel(r.ei_x, eix) < 1e-10, "{} vs {eix}", r.ei_x);
        assert!(rel(r.ei_y, eiy) < 1e-10, "{} vs {eiy}", r.ei_y);
        assert!(rel(r.gj, gj) < 1e-9, "{} vs {gj}", r.gj);
        assert!((r.principal_angle - beta).abs() < 1e-12);
        for (got, want) in r.tension_centre.iter().zip([a, b]) {
            assert!((got - want).abs() < 1e-12, "{:?}", r.tension_centre);
        }
        // The shear and tension centres coincide in this section.
        for (got, want) in r.shear_centre.iter().zip([a, b]) {
            assert!((got - want).abs() < 1e-12, "{:?}", r.shear_centre);
        }
        let cpl = r.couplings;
        assert!(
            cpl.axial_torsion < 1e-12
                && cpl.bending_torsion < 1e-12
                && cpl.shear_extension_bending < 1e-12
        );
    }

    #[test]
    fn measures_a_bend_twist_coupling() {
        let mut k = section([2.0e10, 1.5e10, 5.0e9, 2.0e8, 3.0e9], 0.0, 0.0, 0.0);
        let g = 0.1 * (5.0e9_f64 * 2.0e8).sqrt();
        k[4][5] = g;
        k[5][4] = g;
        let r = reduce_section(&k).unwrap();
        assert!((r.couplings.bending_torsion - 0.1).abs() < 1e-12);
    }

    #[test]
    fn refuses_a_section_without_axial_stiffness() {
        let mut k = section([2.0e10, 1.5e10, 5.0e9, 2.0e8, 3.0e9], 0.0, 0.0, 0.0);
        k[2][2] = 0.0;
        assert!(reduce_section(&k).unwrap_err().contains("K33"));
    }
}
