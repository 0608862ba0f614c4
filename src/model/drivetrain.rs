//! The drivetrain: low-speed shaft (LSS) torsional spring and damper, an ideal
//! gearbox of ratio r, the generator's inertia on the high-speed shaft (HSS) and an
//! optional brake.
//!
//! The generator turns at `r Ω`; its kinetic energy `½ J_gen (r Ω)²` is that of an
//! inertia `r² J_gen` turning at Ω, so the generator is modelled on the LSS side as a
//! rigid body at the hub centre with inertia `diag(r² J_gen, 0, 0)`, a revolute
//! bearing about X to ground, and the shaft as a
//! [`crate::model::spring_damper::SpringDamper`] about X between hub and generator.
//! (The reflection is exact for rotation about X; the generator's own gyroscopic
//! moments under hub tilt, `J_gen r Ω`, are not modelled: the generator's bearing is
//! on ground, the nacelle is not part of the model.)
//!
//! * Generator free: the rigid rotation of rotor and generator together is the free
//!   rotation mode (an exact zero with the consistent formulation), and the
//!   drivetrain torsion mode of a rigid rotor is
//!   `ω² = k (1/J_rotor + 1/(r² J_gen))`.
//! * Brake on (generator locked to ground): the free rotation mode becomes the
//!   torsion mode against the locked generator, `ω² = k/J_rotor` (rigid rotor).
//! * A generator torque law (the model's [`crate::model::HubTorque`], LSS-referred:
//!   `Q = r Q_HSS`, `dQ/dΩ = r² dQ_HSS/dω_gen`) acts on the generator, so its slope
//!   damps the free rotation mode: the speed pole `dQ/dΩ / (J_rotor + r² J_gen)`.
//! * Rigid shaft (`shaft_stiffness = None`): no generator body; `r² J_gen` is added
//!   to the hub's inertia about X and the torque law stays on the hub; the brake then
//!   locks the hub (as `root = locked`).
//!
//! SI units; angles about the rotor axis X.

/// Drivetrain parameters (LSS-referred where not said otherwise).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drivetrain {
    /// LSS torsional stiffness k [N·m/rad]; `None`: rigid shaft.
    pub shaft_stiffness: Option<f64>,
    /// LSS torsional damping [N·m·s/rad] (flexible shaft only).
    pub shaft_damping: f64,
    /// Gearbox ratio r = ω_gen / Ω [−] (> 0).
    pub gearbox_ratio: f64,
    /// Generator rotor inertia about its axis, on the HSS [kg·m²].
    pub generator_inertia: f64,
    /// Generator locked to ground.
    pub brake: bool,
}

impl Default for Drivetrain {
    fn default() -> Self {
        Self {
            shaft_stiffness: None,
            shaft_damping: 0.0,
            gearbox_ratio: 1.0,
            generator_inertia: 0.0,
            brake: false,
        }
    }
}

impl Drivetrain {
    /// The generator inertia seen on the LSS, `r² J_gen` [kg·m²].
    pub fn reflected_inertia(&self) -> f64 {
        self.gearbox_ratio * self.gearbox_ratio * self.generator_inertia
    }

    /// Checks the data; `field` names the drivetrain in errors.
    pub fn validate(&self, field: &str) -> Result<(), super::ModelError> {
        let bad = |name: &str, rule: &str, v: f64| {
            Err(super::ModelError::Invalid {
                field: format!("{field}.{name}"),
                rule: rule.into(),
                value: format!("{v}"),
            })
        };
        if !(self.gearbox_ratio.is_finite() && self.gearbox_ratio > 0.0) {
            return bad(
                "gearbox_ratio",
                "must be finite and > 0",
                self.gearbox_ratio,
            );
        }
        if !(self.generator_inertia.is_finite() && self.generator_inertia >= 0.0) {
            return bad(
                "generator_inertia",
                "must be finite and ≥ 0 kg·m²",
                self.generator_inertia,
            );
        }
        if !(self.shaft_damping.is_finite() && self.shaft_damping >= 0.0) {
            return bad(
                "shaft_damping",
                "must be finite and ≥ 0 N·m·s/rad",
                self.shaft_damping,
            );
        }
        match self.shaft_stiffness {
            Some(k) if !(k.is_finite() && k > 0.0) => bad(
                "shaft_stiffness",
                "must be finite and > 0 N·m/rad (omit it for a rigid shaft)",
                k,
            ),
            None if self.shaft_damping != 0.0 => bad(
                "shaft_damping",
                "a rigid shaft (no `shaft_stiffness`) cannot have damping",
                self.shaft_damping,
            ),
            Some(_) if !self.brake && self.generator_inertia == 0.0 => bad(
                "generator_inertia",
                "a flexible shaft to a free generator needs its inertia > 0 (a massless free generator has no dynamics)",
                0.0,
            ),
            _ => Ok(()),
        }
    }
}
