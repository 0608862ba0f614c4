//! The named terms of the linearized DAE (Eq. 10) and the switches that select them.

use crate::linalg::Triplets;

/// Which of the switchable terms enter Eq. (10). `K_m` always enters; `K_f` (the
/// follower-load stiffness) is not part of the paper's formulation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Include {
    #[serde(default)]
    pub kg: bool,
    #[serde(default)]
    pub ki: bool,
    #[serde(default)]
    pub ri: bool,
    #[serde(default)]
    pub kc: bool,
    #[serde(default)]
    pub kf: bool,
}

impl Include {
    pub const NONE: Include = Include {
        kg: false,
        ki: false,
        ri: false,
        kc: false,
        kf: false,
    };
    pub const RI: Include = Include {
        ri: true,
        ..Include::NONE
    };
    pub const ALL_PAPER: Include = Include {
        kg: true,
        ki: true,
        ri: true,
        kc: true,
        kf: false,
    };

    /// The paper's labels of the included switchable terms, in its column order.
    pub fn labels(&self) -> Vec<&'static str> {
        let mut v = vec![];
        if self.kg {
            v.push("Kg");
        }
        if self.ki {
            v.push("Ki");
        }
        if self.ri {
            v.push("Ri");
        }
        if self.kc {
            v.push("Kc");
        }
        if self.kf {
            v.push("Kf");
        }
        v
    }
}

/// Which linearization the terms follow.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Formulation {
    /// The paper's: textbook K_g (on the chosen length), no follower-load stiffness.
    #[default]
    Paper,
    /// The consistent one: the exact tangent of the corotational internal forces
    /// (K_g on the current length plus the rotation of shear forces and bending
    /// moments, `K_sm`), the follower-load stiffness K_f always, and K_i, R_i of true
    /// rotation increments at the spinning reference (with the kinematic terms of
    /// [`crate::dynamics::inertia::rotation_kinematics`]).
    Consistent,
}

/// The linearized system in floating-frame coordinates, term by term.
#[derive(Clone, Debug)]
pub struct Terms {
    /// Number of structural DOFs n and of multipliers m.
    pub n: usize,
    pub m: usize,
    pub mass: Triplets,
    /// Inertial damping; in the consistent formulation including `M S`
    /// ([`crate::dynamics::inertia::rotation_kinematics`]).
    pub ri: Triplets,
    pub km: Triplets,
    pub kg: Triplets,
    /// Inertial stiffness; in the consistent formulation including `R_i S`
    /// ([`crate::dynamics::inertia::rotation_kinematics`]).
    pub ki: Triplets,
    pub kc: Triplets,
    pub kf: Triplets,
    /// Consistent formulation only: exact beam tangent − K_m − K_g(current length),
    /// the rotation of shear forces and bending moments (zero in the paper's).
    pub ksm: Triplets,
    /// Damping of the hub torque law Q(Ω): `−dQ/dΩ` on the rotation about X of the
    /// body it acts on ([`crate::model::Model::torque_body`]).
    pub rq: Triplets,
    /// Stiffness of the rotational spring–dampers (hinge springs, drivetrain
    /// shaft; [`crate::model::spring_damper`]); always included, like K_m. In the
    /// consistent formulation including `R_s S`.
    pub ks: Triplets,
    /// Damping of the rotational spring–dampers; always included, like R_Q.
    pub rs: Triplets,
    pub formulation: Formulation,
    /// Constraint Jacobian C_q (m × n).
    pub cq: Triplets,
    /// Axial force of every beam element at the operating point [N].
    pub axial_forces: Vec<f64>,
}

impl Terms {
    /// `K_z = K_m + K_s + [K_g] + [K_i] + [K_c] + [K_f]`; in the consistent
    /// formulation `[K_g]` also brings `K_sm` and `K_f` always enters.
    pub fn stiffness(&self, inc: &Include) -> Triplets {
        let consistent = self.formulation == Formulation::Consistent;
        let mut k = self.km.clone();
        k.add_scaled(&self.ks, 1.0);
        for (on, t) in [
            (inc.kg, &self.kg),
            (inc.kg && consistent, &self.ksm),
            (inc.ki, &self.ki),
            (inc.kc, &self.kc),
            (inc.kf || consistent, &self.kf),
        ] {
            if on {
                k.add_scaled(t, 1.0);
            }
        }
        k
    }
    /// `R_z = [R_i] + R_Q + R_s` (the torque law's and the spring–dampers' damping
    /// always enter).
    pub fn damping(&self, inc: &Include) -> Triplets {
        let mut r = self.rq.clone();
        r.add_scaled(&self.rs, 1.0);
        if inc.ri {
            r.add_scaled(&self.ri, 1.0);
        }
        r
    }
}
