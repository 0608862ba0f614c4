//! The multibody model: bodies (rigid bodies and lumped beam nodes), beam elements,
//! joints, loads, and the steady spin of the rotating centre.
//!
//! DOF numbering: body `k` owns system DOFs `6k..6k+6`. For the hub (the body whose
//! frame is the floating frame H) these are `[δr_H (inertial), δθ_H (local)]`; for
//! every other body they are `[δr_b (relative position, blade frame H_i), δθ (local)]`
//! — see [`crate::kinematics::floating_frame`].

pub mod beam_euler;
pub mod blade_mesh;
pub mod blade_structure;
pub mod drivetrain;
pub mod extra_joint;
pub mod hinge;
pub mod joint;
pub mod load;
pub mod rigid_body;
pub mod rotor;
pub mod samples;
pub mod spring_damper;

use beam_euler::BeamElement;
use joint::Joint;
use load::Load;
use nalgebra::Vector3;
use rigid_body::Body;
use spring_damper::SpringDamper;

/// Errors found while validating a model.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ModelError {
    /// An empty `value` is left out (the rule then says what was given).
    #[error("{field}: {rule}{}", if value.is_empty() { String::new() } else { format!(", got {value}") })]
    Invalid {
        field: String,
        rule: String,
        value: String,
    },
}

/// A complete multibody model at its reference configuration (azimuth 0).
#[derive(Clone, Debug)]
pub struct Model {
    pub bodies: Vec<Body>,
    pub beams: Vec<BeamElement>,
    pub joints: Vec<Joint>,
    pub loads: Vec<Load>,
    /// Rotational spring–dampers (hinge springs, drivetrain shaft).
    pub springs: Vec<SpringDamper>,
    /// Index of the hub body (floating frame H, the rotating centre).
    pub hub: usize,
    /// Steady angular velocity of the hub Ω_H [rad/s], hub-local components.
    pub spin: Vector3<f64>,
    /// Index of the hub–ground joint C_R, replaced by a full lock while the
    /// quasi-static operating point is solved; `None` for a free body.
    pub root_joint: Option<usize>,
    /// Number of blades N of a rotor (bodies carry their blade index), 0 otherwise.
    pub blade_count: usize,
    /// Gravitational acceleration g [m/s²], inertial components (applied as a
    /// constant-direction force ν g at each mass centre).
    pub gravity: Vector3<f64>,
    /// Torque law on the hub about X (generator reaction, aerodynamic torque).
    pub hub_torque: HubTorque,
    /// The body the torque law acts on, about its local X axis (the generator of a
    /// drivetrain); `None`: the hub.
    pub torque_body: Option<usize>,
}

/// A torque on the hub about the rotor axis X, linear in the rotor speed:
/// `Q(Ω) = torque + slope·(Ω − Ω₀)` with Ω the hub's angular velocity about its X
/// axis and Ω₀ the law's reference speed. It is part of the nonlinear residual; its
/// linearization is the damping `−slope` of the hub rotation about X.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HubTorque {
    /// Torque at the reference speed [N·m], about +X, applied to the hub.
    pub torque: f64,
    /// dQ/dΩ [N·m·s/rad] (aerodynamic minus generator slope).
    pub slope: f64,
    /// Reference speed Ω₀ [rad/s]; `None`: the model's spin (the law is centred on
    /// the operating point, whatever its speed).
    pub reference_speed: Option<f64>,
}

impl HubTorque {
    /// `Q` [N·m] at hub angular velocity `omega_x` [rad/s] of a model spinning at
    /// `spin_x` [rad/s].
    pub fn at(&self, omega_x: f64, spin_x: f64) -> f64 {
        self.torque + self.slope * (omega_x - self.reference_speed.unwrap_or(spin_x))
    }
}

impl Model {
    /// The same model with every beam element's end-force model set to `force`.
    pub fn with_beam_force(&self, force: beam_euler::BeamForce) -> Model {
        let mut m = self.clone();
        for e in &mut m.beams {
            e.force = force;
        }
        m
    }

    pub fn dof_count(&self) -> usize {
        6 * self.bodies.len()
    }

    /// The body the torque law [`Model::hub_torque`] acts on (the hub unless a
    /// drivetrain's generator carries it).
    pub fn torque_body(&self) -> usize {
        self.torque_body.unwrap_or(self.hub)
    }

    /// Checks the physical data; every message names the field and the rule.
    pub fn validate(&self) -> Result<(), ModelError> {
        let bad = |field: String, rule: &str, value: String| {
            Err(ModelError::Invalid {
                field,
                rule: rule.into(),
                value,
            })
        };
        for (k, b) in self.bodies.iter().enumerate() {
            let m = b.mass.mass;
            if !m.is_finite() || m < 0.0 {
                return bad(
                    format!("bodies[{k}] ({}).mass", b.name),
                    "mass must be finite and ≥ 0 kg",
                    format!("{m}"),
                );
            }
            if b.mass.inertia.iter().any(|v| !v.is_finite())
                || b.position.iter().any(|v| !v.is_finite())
            {
                return bad(
                    format!("bodies[{k}] ({})", b.name),
                    "inertia and position must be finite",
                    "non-finite".into(),
                );
            }
            let j = &b.mass.inertia;
            if (j - j.transpose()).norm() > 1e-12 * (1.0 + j.norm()) {
                return bad(
                    format!("bodies[{k}] ({}).inertia", b.name),
                    "inertia tensor must be symmetric",
                    format!("{j:?}"),
                );
            }
        }
        for (k, e) in self.beams.iter().enumerate() {
            if e.length.is_nan() || e.length <= 0.0 || !e.length.is_finite() {
                return bad(
                    format!("beams[{k}].length"),
                    "element length must be > 0 m",
                    format!("{}", e.length),
                );
            }
            if e.a >= self.bodies.len() || e.b >= self.bodies.len() || e.a == e.b {
                return bad(
                    format!("beams[{k}]"),
                    "element nodes must be two distinct existing bodies",
                    format!("({}, {})", e.a, e.b),
                );
            }
        }
        for (k, j) in self.joints.iter().enumerate() {
            for end in [j.a, j.b] {
                if let joint::Endpoint::Body(i) = end {
                    if i >= self.bodies.len() {
                        return bad(
                            format!("joints[{k}] ({})", j.name),
                            "joint must connect existing bodies",
                            format!("body {i}"),
                        );
                    }
                }
            }
        }
        for (k, s) in self.springs.iter().enumerate() {
            let b_ok = match s.b {
                joint::Endpoint::Body(i) => i < self.bodies.len() && i != s.a,
                joint::Endpoint::Ground => true,
            };
            if s.a >= self.bodies.len() || !b_ok {
                return bad(
                    format!("springs[{k}] ({})", s.name),
                    "a spring–damper must connect an existing body to another body or ground",
                    format!("({}, {:?})", s.a, s.b),
                );
            }
            for (what, v) in [("stiffness", s.stiffness), ("damping", s.damping)] {
                if !(v.is_finite() && v >= 0.0) {
                    return bad(
                        format!("springs[{k}] ({}).{what}", s.name),
                        "must be finite and ≥ 0",
                        format!("{v}"),
                    );
                }
            }
        }
        if self.torque_body.is_some_and(|b| b >= self.bodies.len()) {
            return bad(
                "torque_body".into(),
                "the torque law's body must exist",
                format!("{:?}", self.torque_body),
            );
        }
        if self.hub >= self.bodies.len() {
            return bad(
                "hub".into(),
                "hub must be an existing body",
                format!("{}", self.hub),
            );
        }
        if self.spin.iter().any(|v| !v.is_finite()) {
            return bad(
                "spin".into(),
                "spin must be finite",
                format!("{:?}", self.spin),
            );
        }
        Ok(())
    }
}
