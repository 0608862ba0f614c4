//! The `[model]` table: a rigid body or a rotor (hub, bearings, optional flexible
//! blades, loads, hub torque law, additional joints), its physical rules, and the
//! model parameters it describes.

use super::blade::{centrifugal_strain, property_bounds, validate_blade, BladeSpec, SectionSpec};
use super::fields::{finite_vec, join, serde_error, type_name, FieldError};
use super::file::{MAX_DOFS, MAX_DOFS_KRYLOV};
use super::joints::{validate_joint, JointSpec};
use super::loads::{blade_loads, load_magnitudes, parse_loads, validate_loads, LoadSpec};
use super::rotor_parts::{self, DrivetrainSpec, HingeSpec, TipMassSpec};
use super::StudyError;
use crate::math::{Short, ShortList};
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
    /// Number of blades N ≥ 3 (N ≥ 1 with `root = "locked"`).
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

/// Structural DOFs of a rotor without drivetrain, `6·(1 + N·(elements + 2))` with
/// blades and `6·(1 + N)` without; `None` if it overflows.
pub fn rotor_dofs(blades: usize, elements: Option<usize>) -> Option<usize> {
    let per_blade = match elements {
        Some(e) => e.checked_add(2)?,
        None => 1,
    };
    blades
        .checked_mul(per_blade)?
        .checked_add(1)?
        .checked_mul(6)
}

/// The DOF limit of the eigensolver path, checked on the exact count (no wrap-around);
/// the message blames `blades` when the blades alone exceed it, else `elements`.
fn validate_size(r: &RotorSpec, max_dofs: usize) -> Result<(), FieldError> {
    let elements = r.blade.as_ref().map(|b| b.element_count());
    // a drivetrain with a shaft stiffness adds the generator body
    let generator = r
        .drivetrain
        .as_ref()
        .is_some_and(|d| d.shaft_stiffness.is_some());
    let dofs =
        rotor_dofs(r.blades, elements).and_then(|d| d.checked_add(6 * usize::from(generator)));
    if dofs.is_some_and(|d| d <= max_dofs) {
        return Ok(());
    }
    let count = match dofs {
        Some(d) => format!("{d} structural DOFs"),
        None => "a number of structural DOFs that overflows 64 bits".into(),
    };
    let formula = match elements {
        Some(e) => format!(
            "6·(1 + N·(elements + 2)) with N = {} and elements = {e}",
            r.blades
        ),
        None => format!("6·(1 + N) with N = {}", r.blades),
    };
    let blades_alone = rotor_dofs(r.blades, None).is_none_or(|d| d > max_dofs);
    let field = if elements.is_none() || blades_alone {
        "blades"
    } else {
        "blade.elements"
    };
    let limit = if max_dofs == MAX_DOFS {
        format!(
            "the dense eigensolver path supports at most {MAX_DOFS} (fewer blades or elements per blade, or `solver.eigensolver = \"krylov-schur\"` for up to {MAX_DOFS_KRYLOV})"
        )
    } else {
        format!("the Krylov–Schur path supports at most {MAX_DOFS_KRYLOV}")
    };
    Err(FieldError {
        rel: field.into(),
        rule: format!("the model would have {count} ({formula}); {limit}"),
    })
}

/// Largest axial strain of the operating point a study may ask for (the
/// corotational Euler–Bernoulli beam assumes small strains).
pub const MAX_STRAIN: f64 = 0.1;

/// The blades must be able to carry the centrifugal force and the loads as the
/// beam model describes them: the centrifugal strain along the span
/// ([`centrifugal_strain`]; a uniform blade: `ρA Ω² (r₀L + L²/2)/EA` at the root) and
/// the axial loads' `F_a/EA` at most [`MAX_STRAIN`],
/// and the bending estimate `F_b L³/(8 EI_min)` at most the blade length. Inputs far
/// outside physical magnitudes (E = 1 Pa, Ω = 1e6 rad/s, ρ = 1e300 kg/m³, a load of
/// 1e300 N) fail here, naming the fields, instead of as a singular or diverging
/// Newton iteration later.
fn validate_strain(r: &RotorSpec, b: &BladeSpec, speed: f64) -> Result<(), FieldError> {
    let (_, ea, ei) = property_bounds(b);
    let (l, r0) = (b.length, r.bearing_radius);
    let tip = r.tip_mass.map_or(0.0, |t| t.0.mass);
    let speed_field = if r.speed.is_some() {
        "speed"
    } else {
        "speed_rpm"
    };
    let (centrifugal, rho_a_c, ea_c) = centrifugal_strain(b, r0, tip, speed);
    if !(centrifugal <= MAX_STRAIN) {
        return Err(FieldError {
            rel: strain_culprit(r, b, speed, speed_field).into(),
            rule: format!(
                "at Ω = {} rad/s the centrifugal force would stretch the blade by ε = N/EA = {} (N = Ω²(∫ρA(r₀ + s)ds + m_tip(r₀ + L)) outboard of the worst station; root ρA = {} kg/m, EA = {} N there, from `blade`, m_tip = {} kg): more than the small-strain beam allows (ε ≤ {MAX_STRAIN}); check the speed, the density and Young's modulus (or the section properties)",
                Short(speed),
                Short(centrifugal),
                Short(rho_a_c),
                Short(ea_c),
                Short(tip)
            ),
        });
    }
    let (bending, axial) = load_magnitudes(&r.loads, b.element_count() + 1);
    let strain = axial / ea;
    if !(strain <= MAX_STRAIN) {
        return Err(FieldError {
            rel: "loads".into(),
            rule: format!(
                "the loads along the span ({} N per blade) would stretch the blade by ε = F/EA = {} (EA = {} N): more than the small-strain beam allows (ε ≤ {MAX_STRAIN}); check the load values and `fraction`",
                Short(axial),
                Short(strain),
                Short(ea)
            ),
        });
    }
    let deflection = bending * l.powi(3) / (8.0 * ei);
    if !(deflection <= l) {
        return Err(FieldError {
            rel: "loads".into(),
            rule: format!(
                "the loads across the span ({} N per blade) would deflect the blade by about F L³/(8 EI) = {} m (EI = {} N·m²), more than its length {} m: beyond the beam model; check the load values and `fraction`",
                Short(bending),
                Short(deflection),
                Short(ei),
                Short(l)
            ),
        });
    }
    Ok(())
}

/// The input most likely behind an implausible centrifugal strain: the one furthest
/// outside its physical range (tip speed up to 1000 m/s; Young's modulus 1e6 …
/// 1e13 Pa; density 1 … 1e5 kg/m³; specific axial stiffness EA/ρA 1e3 … 1e10 m²/s²),
/// else the speed.
fn strain_culprit(
    r: &RotorSpec,
    b: &BladeSpec,
    speed: f64,
    speed_field: &'static str,
) -> &'static str {
    let outside = |v: f64, lo: f64, hi: f64| {
        if !(v.is_finite() && v > 0.0) {
            f64::INFINITY
        } else if v < lo {
            (lo / v).log10()
        } else if v > hi {
            (v / hi).log10()
        } else {
            0.0
        }
    };
    let tip_speed = speed.abs() * (r.bearing_radius + b.length);
    let mut candidates = vec![(speed_field, outside(tip_speed.max(1e-300), 1e-300, 1e3))];
    match (&b.section, &b.stations) {
        (Some(SectionSpec::Rectangle { .. }), _) => {
            candidates.push(("blade.material.young", outside(b.material.young, 1e6, 1e13)));
            candidates.push((
                "blade.material.density",
                outside(b.material.density, 1.0, 1e5),
            ));
        }
        (Some(SectionSpec::Explicit { ea, rho_a, .. }), _) => {
            candidates.push(("blade.section", outside(ea / rho_a, 1e3, 1e10)));
        }
        (None, Some(_)) => {
            let (rho_a, ea, _) = property_bounds(b);
            candidates.push(("blade.stations", outside(ea / rho_a, 1e3, 1e10)));
        }
        _ => {}
    }
    candidates
        .into_iter()
        .fold(
            (speed_field, 0.0),
            |best, c| if c.1 > best.1 { c } else { best },
        )
        .0
}

/// A steady spin of a rigid body is about a principal axis (`J ω ∥ ω`); otherwise the
/// body precesses and there is no steady state to linearize about.
fn principal_spin(j: &[f64; 3], w: &[f64; 3]) -> Result<(), FieldError> {
    let jw = [j[0] * w[0], j[1] * w[1], j[2] * w[2]];
    let cross = [
        jw[1] * w[2] - jw[2] * w[1],
        jw[2] * w[0] - jw[0] * w[2],
        jw[0] * w[1] - jw[1] * w[0],
    ];
    let jmax = j.iter().copied().fold(0.0, f64::max);
    let w2 = w.iter().map(|x| x * x).sum::<f64>();
    let c = cross.iter().map(|x| x * x).sum::<f64>().sqrt();
    if c <= 1e-12 * jmax * w2 {
        return Ok(());
    }
    Err(FieldError {
        rel: "spin".into(),
        rule: format!(
            "a steady spin must be about a principal axis of the body: x (J_xx = {} kg·m²), y (J_yy = {}) or z (J_zz = {}), or any axis in a plane of equal inertias; {} rad/s is not, so the body precesses (J ω is not parallel to ω) and there is no steady state to linearize about",
            Short(j[0]),
            Short(j[1]),
            Short(j[2]),
            ShortList(w)
        ),
    })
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
                "required field is missing (\"rigid-body\" or \"rotor\")".into(),
            ))
        }
        Some(Value::String(s)) => s.clone(),
        Some(v) => {
            return Err(fe(
                "kind",
                format!(
                    "must be a string, \"rigid-body\" or \"rotor\", got {}",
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
                    "must be an array of joint tables (`[[model.joints]]`), got {}",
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
            let loads = rest.remove("loads").map(parse_loads).transpose()?;
            let mut r: RotorSpec = Value::Table(rest).try_into().map_err(conv)?;
            r.joints = joints;
            r.loads = loads.unwrap_or_default();
            Ok(ModelSpec::Rotor(r))
        }
        other => Err(fe(
            "kind",
            format!("unknown model kind \"{other}\"; expected \"rigid-body\" or \"rotor\""),
        )),
    }
}

/// The hub and bearing bodies of a rotor (a massless bearing is fine when a blade
/// root carries mass).
fn validate_bodies(r: &RotorSpec) -> Result<(), FieldError> {
    for (name, b) in [("hub", &r.hub), ("bearing", &r.bearing)] {
        let massless_ok = name == "bearing" && r.blade.is_some();
        if !(b.mass.is_finite() && (b.mass > 0.0 || massless_ok && b.mass == 0.0)) {
            let with_blade = if name == "bearing" {
                " (≥ 0 with a blade)"
            } else {
                ""
            };
            return Err(FieldError {
                rel: format!("{name}.mass"),
                rule: format!("mass must be > 0 kg{with_blade}, got {}", Short(b.mass)),
            });
        }
        for (k, j) in b.inertia.iter().enumerate() {
            if !(j.is_finite() && *j >= 0.0) {
                return Err(FieldError {
                    rel: format!("{name}.inertia[{k}]"),
                    rule: format!("principal inertias must be ≥ 0 kg·m², got {}", Short(*j)),
                });
            }
        }
    }
    Ok(())
}

impl ModelSpec {
    /// Checks the physical rules of the model; errors are relative to the model table.
    /// Sizes are computed with checked arithmetic and checked against `max_dofs`
    /// before anything of the model's size is allocated.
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
                    return err(
                        "mass",
                        format!("mass must be > 0 kg, got {}", Short(r.mass)),
                    );
                }
                for (k, j) in r.inertia.iter().enumerate() {
                    if !(j.is_finite() && *j > 0.0) {
                        return err(
                            &format!("inertia[{k}]"),
                            format!("principal inertias must be > 0 kg·m², got {}", Short(*j)),
                        );
                    }
                }
                if !finite_vec(&r.spin) {
                    return err("spin", "spin must be finite".into());
                }
                principal_spin(&r.inertia, &r.spin)?;
                for (k, j) in r.joints.iter().enumerate() {
                    validate_joint(j, k, false, false)?;
                }
                Ok(())
            }
            ModelSpec::Rotor(r) => {
                // a locked hub decouples the blades: N = 1 is one clamped blade
                let locked = r.root == RootFreedom::Locked;
                if r.blades < 3 && !(locked && r.blades >= 1) {
                    return err(
                        "blades",
                        format!(
                            "number of blades N must be ≥ 3 (the rotor builder and the MBC transformation need N ≥ 3; with `root = \"locked\"` any N ≥ 1), got {}",
                            r.blades
                        ),
                    );
                }
                validate_bodies(r)?;
                if !(r.bearing_radius.is_finite() && r.bearing_radius >= 0.0) {
                    return err(
                        "bearing_radius",
                        format!(
                            "bearing radius must be ≥ 0 m, got {}",
                            Short(r.bearing_radius)
                        ),
                    );
                }
                let speed = self.speed()?;
                validate_size(r, max_dofs)?;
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
                validate_loads(&r.loads, r.blade.as_ref(), speed)?;
                if let Some(b) = &r.blade {
                    validate_strain(r, b, speed)?;
                }
                for (name, v) in [
                    ("hub_torque.torque", r.hub_torque.torque),
                    ("hub_torque.slope", r.hub_torque.slope),
                    (
                        "hub_torque.reference_speed",
                        r.hub_torque.reference_speed.unwrap_or(0.0),
                    ),
                ] {
                    if !v.is_finite() {
                        return err(name, format!("must be finite, got {}", Short(v)));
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dof_counts_are_exact_or_none() {
        assert_eq!(rotor_dofs(4, Some(6)), Some(198));
        assert_eq!(rotor_dofs(3, None), Some(24));
        // the repros' values: 6·(1 + 4·(E + 2)) wrapped to 30 and to 6 DOFs before
        assert_eq!(rotor_dofs(4, Some(9_223_372_036_854_775_807)), None);
        assert_eq!(rotor_dofs(4, Some(4_611_686_018_427_387_902)), None);
        assert_eq!(rotor_dofs(1_152_921_504_606_846_976, Some(6)), None);
        assert_eq!(rotor_dofs(3_074_457_345_618_258_602, None), None);
        assert_eq!(rotor_dofs(usize::MAX, Some(usize::MAX)), None);
    }

    #[test]
    fn only_principal_spins_are_steady() {
        let j = [5.7, 3.3, 1.9];
        assert!(principal_spin(&j, &[3.0, 0.0, 0.0]).is_ok());
        assert!(principal_spin(&j, &[0.0, 0.0, -1.0]).is_ok());
        assert!(principal_spin(&j, &[0.0, 0.0, 0.0]).is_ok());
        let e = principal_spin(&j, &[2.0, 1.0, 0.0]).unwrap_err();
        assert_eq!(e.rel, "spin");
        assert!(e.rule.contains("principal axis") && e.rule.contains("[2, 1, 0]"));
        // equal inertias: every axis of their plane is principal
        assert!(principal_spin(&[5.7, 2.85, 2.85], &[0.0, 1.0, 1.0]).is_ok());
    }
}
