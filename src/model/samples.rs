//! Canonical models shared by studies, tests and docs.

use super::beam_euler::{BeamSection, Material};
use super::joint::{Endpoint, Joint, JointFrame};
use super::rigid_body::{Body, BodyRole, MassProperties};
use super::rotor::{build_rotor, Blade, BladeLoads, BladeParams, RootFreedom, RotorParams};
use super::{Model, ModelError};
use nalgebra::{Matrix3, Vector3};

/// Joint of a single rigid body to ground at its reference point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BodyFreedom {
    /// No joint: six free DOFs.
    Free,
    /// Revolute joint about the body (and ground) X axis.
    XAxis,
}

/// A single rigid body at the rotating centre with principal inertias `j` [kg·m²],
/// spinning with body-local angular velocity `spin` [rad/s].
pub fn rigid_body(
    mass: f64,
    j: [f64; 3],
    spin: Vector3<f64>,
    freedom: BodyFreedom,
) -> Result<Model, ModelError> {
    let joints = match freedom {
        BodyFreedom::Free => vec![],
        BodyFreedom::XAxis => vec![Joint::revolute(
            "C_R",
            Endpoint::Body(0),
            Endpoint::Ground,
            JointFrame::identity(),
            JointFrame::identity(),
        )],
    };
    let root_joint = if joints.is_empty() { None } else { Some(0) };
    for (k, v) in j.iter().enumerate() {
        if !(v.is_finite() && *v > 0.0) {
            return Err(ModelError::Invalid {
                field: format!("inertia[{k}]"),
                rule: "principal inertias must be > 0 kg·m²".into(),
                value: format!("{v}"),
            });
        }
    }
    if !(mass.is_finite() && mass > 0.0) {
        return Err(ModelError::Invalid {
            field: "mass".into(),
            rule: "mass must be > 0 kg".into(),
            value: format!("{mass}"),
        });
    }
    let m = Model {
        bodies: vec![Body {
            name: "body".into(),
            role: BodyRole::Hub,
            mass: MassProperties::principal(mass, j),
            position: Vector3::zeros(),
            orientation: Matrix3::identity(),
            blade: None,
        }],
        beams: vec![],
        joints,
        loads: vec![],
        springs: vec![],
        hub: 0,
        spin,
        root_joint,
        blade_count: 0,
        gravity: Vector3::zeros(),
        hub_torque: super::HubTorque::default(),
        torque_body: None,
    };
    m.validate()?;
    Ok(m)
}

/// A planar pendulum: point mass `mass` [kg] on a massless rod of length `length` [m],
/// revolute pivot about X at the origin, gravity `g` [m/s²] along −Z. `inverted` puts
/// the mass above the pivot.
pub fn pendulum(mass: f64, length: f64, g: f64, inverted: bool) -> Model {
    let z = if inverted { length } else { -length };
    Model {
        bodies: vec![Body {
            name: "bob".into(),
            role: BodyRole::Hub,
            mass: MassProperties::point(mass),
            position: Vector3::new(0.0, 0.0, z),
            orientation: Matrix3::identity(),
            blade: None,
        }],
        beams: vec![],
        joints: vec![Joint::revolute(
            "pivot",
            Endpoint::Body(0),
            Endpoint::Ground,
            JointFrame {
                offset: Vector3::new(0.0, 0.0, -z),
                orientation: Matrix3::identity(),
            },
            JointFrame::identity(),
        )],
        loads: vec![],
        springs: vec![],
        hub: 0,
        spin: Vector3::zeros(),
        root_joint: Some(0),
        blade_count: 0,
        gravity: Vector3::new(0.0, 0.0, -g),
        hub_torque: super::HubTorque::default(),
        torque_body: None,
    }
}

/// The paper's blade: 6 m steel, 0.6 m chord × 0.2 m thickness, `elements` elements.
pub fn paper_blade(elements: usize) -> Blade {
    Blade::Uniform(BladeParams {
        length: 6.0,
        section: BeamSection::rectangle(0.6, 0.2, &Material::steel()),
        elements,
    })
}

/// The paper's external loads on the flexible rotor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PaperLoads {
    None,
    /// Follower forces F_x = 725 630 N, F_y = 439 010 N per blade.
    Follower,
    /// Constant-direction F_x = 725 630 N per blade.
    ConstantDirection,
}

/// Per-blade out-of-plane force of the paper [N].
pub const PAPER_FX: f64 = 725_630.0;
/// Per-blade in-plane force of the paper [N].
pub const PAPER_FY: f64 = 439_010.0;

impl PaperLoads {
    pub fn blade_loads(self, fraction: f64) -> BladeLoads {
        match self {
            PaperLoads::None => BladeLoads::None,
            PaperLoads::Follower => BladeLoads::Follower {
                out_of_plane: PAPER_FX * fraction,
                in_plane: PAPER_FY * fraction,
            },
            PaperLoads::ConstantDirection => BladeLoads::ConstantAxial {
                axial: PAPER_FX * fraction,
            },
        }
    }
}

/// The paper's rigid rotor (Sec. 3.2).
pub fn paper_rigid_rotor(root: RootFreedom, speed: f64) -> Result<Model, ModelError> {
    build_rotor(&RotorParams {
        root,
        speed,
        ..RotorParams::default()
    })
}

/// The paper's flexible rotor (Sec. 3.3) with 10 elements per blade.
pub fn paper_flexible_rotor(
    root: RootFreedom,
    speed: f64,
    loads: BladeLoads,
) -> Result<Model, ModelError> {
    build_rotor(&RotorParams {
        root,
        speed,
        loads,
        blade: Some(paper_blade(10)),
        ..RotorParams::default()
    })
}
