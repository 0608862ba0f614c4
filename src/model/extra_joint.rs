//! Additional joints of a study model, between named sites of a rotor (or of a
//! single rigid body) and ground.
//!
//! A site that belongs to a blade (bearing, blade root node, blade tip node) stands for
//! that site on *every* blade: the joint is repeated once per blade, so the rotor
//! stays isotropic and the MBC transformation still applies. Both joint frames
//! coincide at the reference configuration (azimuth 0), so the constraints hold there
//! by construction; whether the set of joints is redundant is checked by the
//! operating point (rank of the constraint Jacobian).

use super::joint::{Endpoint, Joint, JointFrame};
use super::rigid_body::BodyRole;
use super::{Model, ModelError};
use crate::math::Short;
use nalgebra::Vector3;

/// A place a joint can attach to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum JointSite {
    /// The inertial ground.
    #[default]
    Ground,
    /// The hub (the single body of a rigid-body model).
    Hub,
    /// The bearing of each blade.
    Bearing,
    /// The root node of each flexible blade.
    BladeRoot,
    /// The tip node of each flexible blade.
    BladeTip,
}

impl JointSite {
    /// The study-file spelling.
    pub fn label(&self) -> &'static str {
        match self {
            JointSite::Ground => "ground",
            JointSite::Hub => "hub",
            JointSite::Bearing => "bearing",
            JointSite::BladeRoot => "blade-root",
            JointSite::BladeTip => "blade-tip",
        }
    }
    /// True for sites repeated on every blade.
    pub fn per_blade(&self) -> bool {
        matches!(
            self,
            JointSite::Bearing | JointSite::BladeRoot | JointSite::BladeTip
        )
    }
}

/// Which relative motions an additional joint removes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum JointKind {
    /// All six relative DOFs.
    Fixed,
    /// The three relative translations.
    Spherical,
    /// Translations and the rotations about the joint-frame y and z axes (the joint
    /// frame is the local frame of `body`; its x axis is the hinge).
    RevoluteX,
}

/// An additional joint of a study model.
#[derive(Clone, Debug, PartialEq)]
pub struct ExtraJoint {
    pub name: String,
    pub body: JointSite,
    pub to: JointSite,
    pub kind: JointKind,
    /// Joint origin in the local frame of `body` [m].
    pub offset: [f64; 3],
}

fn site_body(model: &Model, site: JointSite, blade: usize) -> Option<usize> {
    let of_blade = |role: BodyRole| {
        model
            .bodies
            .iter()
            .enumerate()
            .filter(move |(_, b)| b.blade == Some(blade) && b.role == role)
            .map(|(k, _)| k)
    };
    match site {
        JointSite::Ground => None,
        JointSite::Hub => Some(model.hub),
        JointSite::Bearing => of_blade(BodyRole::Bearing).next(),
        JointSite::BladeRoot => of_blade(BodyRole::BeamNode).next(),
        JointSite::BladeTip => of_blade(BodyRole::BeamNode).next_back(),
    }
}

/// Why a joint between `body` and `to` duplicates a connection the model already
/// has (its root joint, the bearing joints C_i, the blade-root joints), if it does.
fn built_in(model: &Model, body: JointSite, to: JointSite) -> Option<String> {
    use JointSite::*;
    let pair = |a: JointSite, b: JointSite| (body, to) == (a, b) || (body, to) == (b, a);
    if pair(Hub, Ground) && model.root_joint.is_some() {
        return Some(if model.blade_count > 0 {
            "the hub is already joined to ground by its root joint C_R (`root`): to lock the hub (clamped blades) write `root = \"locked\"`; for three free rotations `root = \"three-axes\"`".into()
        } else {
            "the body is already joined to ground by its root joint (`freedom = \"x-axis\"`): use `freedom = \"free\"` with this joint, or drop the joint".into()
        });
    }
    if pair(Bearing, Hub) {
        return Some("each bearing is already fixed to the hub (joints C_i)".into());
    }
    if pair(BladeRoot, Bearing) {
        return Some("each blade root is already joined to its bearing (fixed, or by the rotor's `hinge`): for an articulated rotor write `hinge = { kind = \"flap\" }` (or \"lag\", \"flap-lag\")".into());
    }
    None
}

/// A joint from body `a` to ground at `origin` [m, inertial] must let the steady spin
/// go on: every body turns with the hub about the spin axis through the hub's
/// reference point, so the joint's point must lie on that axis and the joint must
/// leave the rotation about it free.
fn steady_on_ground(
    model: &Model,
    a: usize,
    origin: &Vector3<f64>,
    kind: JointKind,
) -> Result<(), String> {
    let hub = &model.bodies[model.hub];
    let w = hub.orientation * model.spin;
    let speed = w.norm();
    if speed == 0.0 {
        return Ok(());
    }
    let axis = w / speed;
    let arm = origin - hub.position;
    let off = axis.cross(&arm).norm();
    if off > 1e-9 * (1.0 + arm.norm()) {
        return Err(format!(
            "the body turns at {} rad/s about the spin axis and this joint holds it to ground at a point {} m off that axis: the point moves, so there is no steady state to linearize about (place the joint on the axis, or set the speed to 0)",
            Short(speed),
            Short(off)
        ));
    }
    match kind {
        JointKind::Fixed => Err(format!(
            "a fixed joint to ground stops the spin ({} rad/s): use `spherical`, or `revolute-x` along the spin axis",
            Short(speed)
        )),
        JointKind::RevoluteX => {
            let hinge = model.bodies[a].orientation * Vector3::x();
            if axis.cross(&hinge).norm() > 1e-9 {
                Err(format!(
                    "the revolute joint's axis (the body's local x, inertial {:?}) is not the spin axis {:?}: it would stop the spin",
                    hinge.as_slice(),
                    axis.as_slice()
                ))
            } else {
                Ok(())
            }
        }
        // A pin on the axis but away from the reference point (the mass centre): a
        // tilt about the pin moves the mass centre, whose inertial translations then
        // follow the spin, R(t)(δθ × p), and the linearized equations are
        // time-periodic in this formulation's coordinates (inertial hub
        // translations). Measured: J = (5.7, 3.3, 1.9) kg·m², m = 1.3 kg, pin 0.5 m
        // along the axis, Ω = π: ±3.3406i against the pinned top's ±2.9704i.
        JointKind::Spherical if arm.norm() > 1e-9 * (1.0 + hub.position.norm()) => Err(format!(
            "a spherical joint to ground {} m from the body's reference point (its mass centre) along the spin axis: a tilt about it moves the mass centre, and the linearization of a spinning body pinned there is not available in this formulation (its equations would be time-periodic; the eigenvalues would be wrong); pin the body at its reference point (offset [0, 0, 0]), use `revolute-x` along the axis, or set the speed to 0",
            Short(arm.norm())
        )),
        JointKind::Spherical => Ok(()),
    }
}

/// Adds the joints to the model (after its own joints); `field` names the list in errors.
/// A joint of a free rigid body (no root joint) to ground becomes its root joint.
pub fn attach(model: &mut Model, joints: &[ExtraJoint], field: &str) -> Result<(), ModelError> {
    for (k, j) in joints.iter().enumerate() {
        let bad = |rule: String, value: String| ModelError::Invalid {
            field: format!("{field}[{k}]"),
            rule,
            value,
        };
        if j.body == JointSite::Ground {
            return Err(bad(
                "`body` must be a body (hub, bearing, blade-root, blade-tip), not ground".into(),
                "ground".into(),
            ));
        }
        if j.body == j.to {
            return Err(bad(
                "`body` and `to` must be different sites".into(),
                j.body.label().into(),
            ));
        }
        if j.offset.iter().any(|v| !v.is_finite()) {
            return Err(bad(
                "offset must be finite".into(),
                format!("{:?}", j.offset),
            ));
        }
        if let Some(rule) = built_in(model, j.body, j.to) {
            let pair = format!("`{}` to `{}`", j.body.label(), j.to.label());
            return Err(bad(format!("{pair}: {rule}"), String::new()));
        }
        let per_blade = j.body.per_blade() || j.to.per_blade();
        let copies = if per_blade { model.blade_count } else { 1 };
        if per_blade && copies == 0 {
            return Err(bad(
                format!(
                    "sites `{}`/`{}` need a rotor with blades",
                    j.body.label(),
                    j.to.label()
                ),
                "no blades".into(),
            ));
        }
        for i in 0..copies {
            let a = site_body(model, j.body, i).ok_or_else(|| {
                bad(
                    format!("the model has no `{}` site", j.body.label()),
                    j.body.label().into(),
                )
            })?;
            let b = match j.to {
                JointSite::Ground => None,
                s => Some(site_body(model, s, i).ok_or_else(|| {
                    bad(
                        format!("the model has no `{}` site", s.label()),
                        s.label().into(),
                    )
                })?),
            };
            let ba = &model.bodies[a];
            let origin = ba.position + ba.orientation * Vector3::from(j.offset);
            let frame_a = JointFrame {
                offset: Vector3::from(j.offset),
                orientation: nalgebra::Matrix3::identity(),
            };
            let (end_b, frame_b) = match b {
                None => (
                    Endpoint::Ground,
                    JointFrame {
                        offset: origin,
                        orientation: ba.orientation,
                    },
                ),
                Some(b) => {
                    let bb = &model.bodies[b];
                    let rt = bb.orientation.transpose();
                    (
                        Endpoint::Body(b),
                        JointFrame {
                            offset: rt * (origin - bb.position),
                            orientation: rt * ba.orientation,
                        },
                    )
                }
            };
            let name = if per_blade {
                format!("{} {}", j.name, i + 1)
            } else {
                j.name.clone()
            };
            if end_b == Endpoint::Ground {
                steady_on_ground(model, a, &origin, j.kind)
                    .map_err(|r| bad(format!("joint `{name}`: {r}"), String::new()))?;
            }
            let make = match j.kind {
                JointKind::Fixed => Joint::fixed,
                JointKind::Spherical => Joint::spherical,
                JointKind::RevoluteX => Joint::revolute,
            };
            model
                .joints
                .push(make(&name, Endpoint::Body(a), end_b, frame_a, frame_b));
            // a body without a root joint (a free rigid body): its joint to ground is
            // the root joint, locked while the operating point is solved
            if model.root_joint.is_none() && a == model.hub && end_b == Endpoint::Ground {
                model.root_joint = Some(model.joints.len() - 1);
            }
        }
    }
    model.validate()
}
