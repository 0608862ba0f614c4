//! A body: a rigid body or a lumped beam node — 6 DOFs in the mixed basis (Eq. 1).
//!
//! Its inertial force and torque follow Eq. (9) of the paper:
//!
//! ```text
//! F_I = ν r̈_a + ν R c̃ᵀ ω̇_l + ν R ω̃_l ω̃_l c          (inertial components, N)
//! M_I = ν c̃ Rᵀ r̈_a + J ω̇_l + ω̃_l J ω_l               (body-local components, N·m)
//! ```
//! with `ν` the mass, `c` the mass-centre offset from the body's reference point
//! (local frame), `J` the inertia tensor about the reference point (local frame).

use nalgebra::{Matrix3, Vector3};

/// Mass properties of a body. SI units, local frame of the body.
#[derive(Clone, Debug, PartialEq)]
pub struct MassProperties {
    /// Mass `ν` [kg].
    pub mass: f64,
    /// Mass-centre offset `c` from the reference point [m], body-local frame.
    pub offset: Vector3<f64>,
    /// Inertia tensor `J` about the reference point [kg·m²], body-local frame.
    pub inertia: Matrix3<f64>,
}

impl Default for MassProperties {
    fn default() -> Self {
        Self {
            mass: 0.0,
            offset: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }
}

impl MassProperties {
    /// A point mass [kg] with no rotary inertia.
    pub fn point(mass: f64) -> Self {
        Self {
            mass,
            ..Self::default()
        }
    }
    /// Principal inertias `(Jxx, Jyy, Jzz)` [kg·m²] about the mass centre.
    pub fn principal(mass: f64, j: [f64; 3]) -> Self {
        Self {
            mass,
            offset: Vector3::zeros(),
            inertia: Matrix3::from_diagonal(&Vector3::from(j)),
        }
    }
}

/// What a body represents; used for classification and reporting only.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BodyRole {
    /// The rotating centre H: its frame is the floating frame of the rotor.
    Hub,
    /// A rigid body carried by the hub (bearing P_i of the paper).
    Bearing,
    /// A lumped node of a beam element.
    BeamNode,
    /// Any other rigid body.
    Rigid,
}

/// A body of the multibody model.
#[derive(Clone, Debug)]
pub struct Body {
    pub name: String,
    pub role: BodyRole,
    pub mass: MassProperties,
    /// Reference position of the reference point [m], inertial frame at azimuth 0.
    pub position: Vector3<f64>,
    /// Reference orientation (local → inertial) at azimuth 0.
    pub orientation: Matrix3<f64>,
    /// Blade index `i` (0-based) if the body belongs to blade `i` of a rotor; the MBC
    /// transformation groups bodies by this index.
    pub blade: Option<usize>,
}

impl Body {
    /// Translational inertial force and local inertial torque of Eq. (9).
    ///
    /// * `acc` — acceleration of the reference point [m/s²], inertial components;
    /// * `rot` — orientation R (local → inertial);
    /// * `omega`, `omega_dot` — angular velocity [rad/s] and acceleration [rad/s²], local.
    pub fn inertial_force(
        &self,
        acc: &Vector3<f64>,
        rot: &Matrix3<f64>,
        omega: &Vector3<f64>,
        omega_dot: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let m = self.mass.mass;
        let c = self.mass.offset;
        let j = self.mass.inertia;
        let f =
            acc * m + rot * (omega_dot.cross(&c) * m) + rot * (omega.cross(&omega.cross(&c)) * m);
        let t = c.cross(&(rot.transpose() * acc)) * m + j * omega_dot + omega.cross(&(j * omega));
        (f, t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torque_free_spin_about_principal_axis_has_no_gyroscopic_torque() {
        let b = Body {
            name: "b".into(),
            role: BodyRole::Rigid,
            mass: MassProperties::principal(1.3, [5.7, 3.3, 1.9]),
            position: Vector3::zeros(),
            orientation: Matrix3::identity(),
            blade: None,
        };
        let z = Vector3::zeros();
        let (f, t) = b.inertial_force(&z, &Matrix3::identity(), &Vector3::new(0.0, 2.0, 0.0), &z);
        assert_eq!(f.norm(), 0.0);
        assert!(t.norm() < 1e-15);
        let (_, t) = b.inertial_force(&z, &Matrix3::identity(), &Vector3::new(1.0, 2.0, 0.0), &z);
        // ω × Jω = (1,2,0) × (5.7, 6.6, 0) = (0, 0, 6.6 − 11.4)
        assert!((t - Vector3::new(0.0, 0.0, -4.8)).norm() < 1e-12);
    }

    #[test]
    fn offset_mass_feels_the_centripetal_term() {
        let b = Body {
            name: "b".into(),
            role: BodyRole::Rigid,
            mass: MassProperties {
                mass: 2.0,
                offset: Vector3::new(0.0, 0.5, 0.0),
                inertia: Matrix3::zeros(),
            },
            position: Vector3::zeros(),
            orientation: Matrix3::identity(),
            blade: None,
        };
        let z = Vector3::zeros();
        let (f, _) = b.inertial_force(&z, &Matrix3::identity(), &Vector3::new(3.0, 0.0, 0.0), &z);
        // ν ω×(ω×c) = 2 · (−9 · 0.5) ŷ
        assert!((f - Vector3::new(0.0, -9.0, 0.0)).norm() < 1e-12);
    }
}
