//! Blade-root hinges of articulated rotors: flap, lag, or both at one point, with an
//! optional rotational spring and damper about each hinge axis.
//!
//! The hinge joins the blade's root node to its bearing at the root radius r₀ (the
//! rotor's `bearing_radius`, measured along the coned pitch axis): the hinge offset
//! is r₀ (0 allowed: hinges on the rotor axis). Hinge axes are fixed in the bearing
//! frame (coned, not pitched: the hinges sit inboard of the pitch setting):
//!
//! * flap: about the bearing's y axis (in the rotor plane, the torque direction): the
//!   blade flaps out of the plane, along the rotor axis X;
//! * lag: about the bearing's z axis (the rotor axis at zero precone): the blade
//!   leads and lags in the plane;
//! * flap–lag: both, as a Hooke joint (the flap axis on the bearing, the lag axis on
//!   the blade), the constraint `a_z ⟂ b_y` exact at finite angles.
//!
//! The joint is [`crate::model::joint::Joint`] with the matching [`DofMask`]; springs
//! and dampers are [`crate::model::spring_damper::SpringDamper`]s between the same two
//! bodies about the same axes.

use super::joint::DofMask;
use nalgebra::Matrix3;

/// Which rotations a blade-root hinge frees.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum HingeKind {
    /// Flap hinge (about the bearing's in-plane y axis).
    Flap,
    /// Lag (lead–lag) hinge (about the bearing's z axis).
    Lag,
    /// Coincident flap and lag hinges (Hooke joint).
    FlapLag,
}

/// A rotational spring and damper about one hinge axis (0 = none).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HingeSpring {
    /// Stiffness [N·m/rad].
    #[serde(default)]
    pub stiffness: f64,
    /// Damping [N·m·s/rad].
    #[serde(default)]
    pub damping: f64,
}

impl HingeSpring {
    pub fn is_none(&self) -> bool {
        self.stiffness == 0.0 && self.damping == 0.0
    }
}

/// A blade-root hinge, the same on every blade.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hinge {
    pub kind: HingeKind,
    /// Spring/damper about the flap axis (flap and flap–lag hinges).
    pub flap: HingeSpring,
    /// Spring/damper about the lag axis (lag and flap–lag hinges).
    pub lag: HingeSpring,
}

impl Hinge {
    /// A hinge of `kind` without springs or dampers.
    pub fn new(kind: HingeKind) -> Self {
        Self {
            kind,
            flap: HingeSpring::default(),
            lag: HingeSpring::default(),
        }
    }

    /// The joint frame in the bearing frame and the constrained DOFs. The
    /// joint's rotation constraints are `C_rx = −b_y·a_z`, `C_ry = b_x·a_z`,
    /// `C_rz = b_y·a_x` ([`crate::model::joint`]): a revolute joint frees joint-x,
    /// so the frame's x axis is the hinge axis; the Hooke joint keeps only `C_rx`,
    /// which frees rotations about joint-y (on the bearing) and joint-z (on the blade).
    pub fn joint_frame(&self) -> (Matrix3<f64>, DofMask) {
        let (x, y, z) = (
            nalgebra::Vector3::x(),
            nalgebra::Vector3::y(),
            nalgebra::Vector3::z(),
        );
        match self.kind {
            HingeKind::Flap => (Matrix3::from_columns(&[y, z, x]), DofMask::REVOLUTE_X),
            HingeKind::Lag => (Matrix3::from_columns(&[z, x, y]), DofMask::REVOLUTE_X),
            HingeKind::FlapLag => (
                Matrix3::identity(),
                DofMask {
                    translation: [true; 3],
                    rotation: [true, false, false],
                },
            ),
        }
    }

    /// The spring axes in the bearing frame with their springs: `(frame, spring,
    /// label)`, the frame's x axis the hinge axis and its y axis a reference direction.
    pub fn springs(&self) -> Vec<(Matrix3<f64>, HingeSpring, &'static str)> {
        let (x, y, z) = (
            nalgebra::Vector3::x(),
            nalgebra::Vector3::y(),
            nalgebra::Vector3::z(),
        );
        let flap = (Matrix3::from_columns(&[y, z, x]), self.flap, "flap");
        let lag = (Matrix3::from_columns(&[z, x, y]), self.lag, "lag");
        let list = match self.kind {
            HingeKind::Flap => vec![flap],
            HingeKind::Lag => vec![lag],
            HingeKind::FlapLag => vec![flap, lag],
        };
        list.into_iter().filter(|s| !s.1.is_none()).collect()
    }
}
