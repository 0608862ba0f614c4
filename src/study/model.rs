//! The `[model]` table: a rigid body or a rotor (hub, bearings, optional flexible
//! blades, loads, hub torque law, additional joints), its physical rules, and the
//! model parameters it describes.

use super::blade::{validate_blade, BladeSpec};
use super::fields::{finite_vec, join, serde_error, type_name, FieldError};
use super::file::{MAX_DOFS, MAX_DOFS_KRYLOV};
use super::joints::{validate_joint, JointSpec};
use super::loads::{blade_loads, validate_loads, LoadSpec};
use super::rotor_parts::{self, DrivetrainSpec, HingeSpec, TipMassSpec};
use super::StudyError;
use crate::model::extra_joint::ExtraJoint;
use crate::model::rotor::{RootFreedom, RotorParams};
use crate::model::samples::BodyFreedom;
use serde::{Deserialize, Serialize};
use toml::Value;

/// Hub or bearing body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Mass [kg].
    pub mass: f64,
    /// Principal inertias [kg·m²] (hub frame for the hub, blade frame for bearings).
    #[serde(default)]
    pub inertia: [f64; 3],
}

/// A single rigid body at the rotating centre.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidBodySpec {
    /// Mass [kg].
    pub mass: f64,
    /// Principal inertias (Jxx, Jyy, Jzz) [kg·m²].
    pub inertia: [f64; 3],
    /// Angular velocity [rad/s], body-local.
    pub spin: [f64; 3],
    /// `free` (six DOFs) or `x-axis` (revolute about X).
    pub freedom: BodyFreedom,
    /// Additional joints.
    #[serde(default)]
    pub joints: Vec<JointSpec>,
}

/// A rotor: hub, N bearings, optional flexible blades.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorSpec {
    /// Number of blades N ≥ 3.
    pub blades: usize,
    pub hub: BodySpec,
    pub bearing: BodySpec,
    /// Radius of the bearings (blade root, hinge offset) [m], ≥ 0, along the coned
    /// pitch axis.
    pub bearing_radius: f64,
    #[serde(default)]
    pub blade: Option<BladeSpec>,
    /// `three-axes`, `x-axis` or `locked` (hub fixed: the clamped-blade spectrum).
    pub root: RootFreedom,
    /// Precone [rad] (blade span towards +X); or `precone_deg` [deg].
    #[serde(default)]
    pub precone: Option<f64>,
    #[serde(default)]
    pub precone_deg: Option<f64>,
    /// Blade pitch [rad] about the coned span axis; or `pitch_deg` [deg].
    #[serde(default)]
    pub pitch: Option<f64>,
    #[serde(default)]
    pub pitch_deg: Option<f64>,
    /// A tip mass on every blade ([`TipMassSpec`]).
    #[serde(default)]
    pub tip_mass: Option<TipMassSpec>,
    /// Blade-root hinges (articulated rotor).
    #[serde(default)]
    pub hinge: Option<HingeSpec>,
    /// Low-speed shaft, gearbox, generator, brake.
    #[serde(default)]
    pub drivetrain: Option<DrivetrainSpec>,
    /// Rotor speed about X [rad/s]; give either `speed` or `speed_rpm`.
    #[serde(default)]
    pub speed: Option<f64>,
    /// Rotor speed about X [rpm].
    #[serde(default)]
    pub speed_rpm: Option<f64>,
    #[serde(default)]
    pub loads: LoadSpec,
    /// Torque law on the hub about X (generator reaction, aerodynamic torque).
    #[serde(default)]
    pub hub_torque: HubTorqueSpec,
    /// Additional joints.
    #[serde(default)]
    pub joints: Vec<JointSpec>,
}

/// `Q(Ω) = torque + slope·(Ω − Ω₀)` on the hub about +X (Ω₀: `reference_speed`, by
/// default the case's speed): its slope is the damping of the free rotation
/// coordinate, the pole a speed controller is tuned on ([`crate::model::HubTorque`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct HubTorqueSpec {
    /// Torque at the operating speed [N·m], about +X.
    #[serde(default)]
    pub torque: f64,
    /// dQ/dΩ [N·m·s/rad]: aerodynamic minus generator slope.
    #[serde(default)]
    pub slope: f64,
    /// Reference speed Ω₀ [rad/s] of the law; absent: the case's speed (the law is
    /// centred on every operating point, also along a speed sweep).
    #[serde(default)]
    pub reference_speed: Option<f64>,
}

/// The model of a study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
#[allow(clippy::large_enum_variant)]
pub enum ModelSpec {
    /// A single rigid body at the rotating centre.
    RigidBody(RigidBodySpec),
    /// A rotor: hub, N bearings, optional flexible blades.
    Rotor(RotorSpec),
}

pub(super) fn model_from_table(t: &toml::Table) -> Result<ModelSpec, FieldError> {
    let fe = |rel: &str, rule: String| FieldError {
        rel: rel.into(),
        rule,
    };
    let kind = match t.get("kind") {
        None => {
            return Err(fe(
                "kind",
                "required field is missing (`rigid-body` or `rotor`)".into(),
            ))
        }
        Some(Value::String(s)) => s.clone(),
        Some(v) => {
            return Err(fe(
                "kind",
                format!(
                    "must be a string, `rigid-body` or `rotor`, got a {}",
                    type_name(v)
                ),
            ))
        }
    };
    let mut rest = t.clone();
    rest.remove("kind");
    let joints = match rest.remove("joints") {
        None => vec![],
        Some(Value::Array(a)) => a
            .into_iter()
            .enumerate()
            .map(|(k, j)| {
                j.try_into::<JointSpec>().map_err(|e| {
                    let f = serde_error(&e);
                    FieldError {
                        rel: join(&format!("joints[{k}]"), &f.rel),
                        rule: f.rule,
                    }
                })
            })
            .collect::<Result<Vec<_>, _>>()?,
        Some(v) => {
            return Err(fe(
                "joints",
                format!(
                    "must be an array of joint tables (`[[model.joints]]`), got a {}",
                    type_name(&v)
                ),
            ))
        }
    };
    let conv = |e: toml::de::Error| serde_error(&e);
    match kind.as_str() {
        "rigid-body" => {
            let mut r: RigidBodySpec = Value::Table(rest).try_into().map_err(conv)?;
            r.joints = joints;
            Ok(ModelSpec::RigidBody(r))
        }
        "rotor" => {
            let mut r: RotorSpec = Value::Table(rest).try_into().map_err(conv)?;
            r.joints = joints;
            Ok(ModelSpec::Rotor(r))
        }
        other => Err(fe(
            "kind",
            format!("unknown model kind `{other}`, expected `rigid-body` or `rotor`"),
        )),
    }
}

impl ModelSpec {
    /// Checks the physical rules of the model; errors are relative to the model table.
    pub(super) fn validate(&self, max_dofs: usize) -> Result<(), FieldError> {
        let err = |rel: &str, rule: String| {
            Err(FieldError {
                rel: rel.into(),
                rule,
            })
        };
        match self {
            ModelSpec::RigidBody(r) => {
                if !(r.mass.is_finite() && r.mass > 0.0) {
                    return err("mass", format!("mass must be > 0 kg, got {}", r.mass));
                }
                for (k, j) in r.inertia.iter().enumerate() {
                    if !(j.is_finite() && *j > 0.0) {
                        return err(
                            &format!("inertia[{k}]"),
                            format!("principal inertias must be > 0 kg·m², got {j}"),
                        );
                    }
                }
                if !finite_vec(&r.spin) {
                    return err("spin", "spin must be finite".into());
                }
                for (k, j) in r.joints.iter().enumerate() {
                    validate_joint(j, k, false, false)?;
                }
                Ok(())
            }
            ModelSpec::Rotor(r) => {
                if r.blades < 3 {
                    return err(
                        "blades",
                        format!(
                            "number of blades N must be ≥ 3 (the rotor builder and the MBC transformation need N ≥ 3), got {}",
                            r.blades
                        ),
                    );
                }
                for (name, b) in [("hub", &r.hub), ("bearing", &r.bearing)] {
                    if !(b.mass.is_finite() && b.mass > 0.0) {
                        return err(
                            &format!("{name}.mass"),
                            format!("mass must be > 0 kg, got {}", b.mass),
                        );
                    }
                    for (k, j) in b.inertia.iter().enumerate() {
                        if !(j.is_finite() && *j >= 0.0) {
                            return err(
                                &format!("{name}.inertia[{k}]"),
                                format!("principal inertias must be ≥ 0 kg·m², got {j}"),
                            );
                        }
                    }
                }
                if !(r.bearing_radius.is_finite() && r.bearing_radius >= 0.0) {
                    return err(
                        "bearing_radius",
                        format!("bearing radius must be ≥ 0 m, got {}", r.bearing_radius),
                    );
                }
                let speed = self.speed()?;
                if let Some(b) = &r.blade {
                    validate_blade(b)?;
                }
                rotor_parts::validate(
                    r.tip_mass.as_ref(),
                    r.hinge.as_ref(),
                    r.drivetrain.as_ref(),
                    [
                        (r.precone, r.precone_deg, "precone"),
                        (r.pitch, r.pitch_deg, "pitch"),
                    ],
                    r.blade.is_some(),
                )?;
                let generator = r
                    .drivetrain
                    .as_ref()
                    .is_some_and(|d| d.shaft_stiffness.is_some());
                let dofs = 6
                    * (1 + usize::from(generator)
                        + r.blades * (1 + r.blade.as_ref().map_or(0, |b| b.element_count() + 1)));
                if dofs > max_dofs {
                    return err(
                        if r.blade.is_some() {
                            "blade.elements"
                        } else {
                            "blades"
                        },
                        if max_dofs == MAX_DOFS {
                            format!(
                                "the model would have {dofs} structural DOFs; the dense eigensolver path supports at most {MAX_DOFS} (fewer blades or elements per blade, or `solver.eigensolver = \"krylov-schur\"` for up to {MAX_DOFS_KRYLOV})"
                            )
                        } else {
                            format!(
                                "the model would have {dofs} structural DOFs; the Krylov–Schur path supports at most {MAX_DOFS_KRYLOV}"
                            )
                        },
                    );
                }
                validate_loads(&r.loads, r.blade.as_ref(), speed)?;
                for (name, v) in [
                    ("hub_torque.torque", r.hub_torque.torque),
                    ("hub_torque.slope", r.hub_torque.slope),
                    (
                        "hub_torque.reference_speed",
                        r.hub_torque.reference_speed.unwrap_or(0.0),
                    ),
                ] {
                    if !v.is_finite() {
                        return err(name, format!("must be finite, got {v}"));
                    }
                }
                for (k, j) in r.joints.iter().enumerate() {
                    validate_joint(j, k, true, r.blade.is_some())?;
                }
                Ok(())
            }
        }
    }

    /// Rotor speed [rad/s] (rigid body: magnitude of the spin).
    fn speed(&self) -> Result<f64, FieldError> {
        match self {
            ModelSpec::RigidBody(r) => {
                let s = r.spin;
                Ok((s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt())
            }
            ModelSpec::Rotor(r) => match (r.speed, r.speed_rpm) {
                (Some(s), None) => Ok(s),
                (None, Some(rpm)) => Ok(rpm * std::f64::consts::PI / 30.0),
                (None, None) => Err(FieldError {
                    rel: "speed".into(),
                    rule: "required field is missing: give the rotor speed as `speed` [rad/s] or `speed_rpm` [rpm]".into(),
                }),
                (Some(_), Some(_)) => Err(FieldError {
                    rel: "speed".into(),
                    rule: "give only one of `speed` [rad/s] and `speed_rpm` [rpm]".into(),
                }),
            },
        }
    }

    /// Rotor speed [rad/s] (rigid body: magnitude of the spin).
    pub fn speed_rad_s(&self) -> Result<f64, StudyError> {
        self.speed().map_err(|e| StudyError::Invalid {
            field: join("model", &e.rel),
            rule: e.rule,
        })
    }

    /// The additional joints, model-level.
    pub fn extra_joints(&self) -> Vec<ExtraJoint> {
        let js = match self {
            ModelSpec::RigidBody(r) => &r.joints,
            ModelSpec::Rotor(r) => &r.joints,
        };
        js.iter()
            .map(|j| ExtraJoint {
                name: j.name.clone(),
                body: j.body,
                to: j.to,
                kind: j.kind,
                offset: j.offset,
            })
            .collect()
    }

    /// Rotor parameters of a rotor spec (`None` for a rigid body).
    pub fn rotor_params(&self) -> Result<Option<RotorParams>, StudyError> {
        let ModelSpec::Rotor(r) = self else {
            return Ok(None);
        };
        let blade = r.blade.as_ref().map(|b| b.blade());
        let nodes = r.blade.as_ref().map_or(0, |b| b.element_count() + 1);
        let field = |e: FieldError| StudyError::Invalid {
            field: join("model", &e.rel),
            rule: e.rule,
        };
        Ok(Some(RotorParams {
            blades: r.blades,
            hub_mass: r.hub.mass,
            hub_inertia: r.hub.inertia,
            bearing_mass: r.bearing.mass,
            bearing_inertia: r.bearing.inertia,
            bearing_radius: r.bearing_radius,
            blade,
            root: r.root,
            speed: self.speed_rad_s()?,
            loads: blade_loads(&r.loads, nodes),
            precone: rotor_parts::angle(r.precone, r.precone_deg, "precone").map_err(field)?,
            pitch: rotor_parts::angle(r.pitch, r.pitch_deg, "pitch").map_err(field)?,
            tip_mass: r.tip_mass.map(|t| t.0),
            hinge: r.hinge.as_ref().map(Into::into),
            drivetrain: r.drivetrain.as_ref().map(Into::into),
        }))
    }
}
