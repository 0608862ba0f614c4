//! Rotor-level parts of the `[model]` table of a rotor: the blade tip mass, the
//! blade-root hinge (`hinge`), the drivetrain (`drivetrain`), and the precone and
//! pitch angles, with their rules and the model parameters they describe.
//!
//! ```toml
//! tip_mass = 100.0                                   # or { mass, inertia, offset }
//! hinge = { kind = "flap", flap = { stiffness = 0.0, damping = 0.0 } }
//! drivetrain = { shaft_stiffness = 8.7e8, shaft_damping = 6.2e6, gearbox_ratio = 97.0,
//!                generator_inertia = 534.116, brake = false }
//! precone_deg = -2.5                                 # or precone [rad]
//! pitch_deg = 0.0                                    # or pitch [rad]
//! ```

use super::fields::FieldError;
use crate::model::blade_structure::TipMass;
use crate::model::drivetrain::Drivetrain;
use crate::model::hinge::{Hinge, HingeKind, HingeSpring};
use serde::{Deserialize, Serialize};
use toml::Value;

/// A tip mass on every blade: a number (mass [kg]) or a table `{ mass [kg], inertia =
/// [span, edge, flap] [kg·m²] about its own centre, offset = [x, y, z] [m] from the
/// tip node }` (blade frame, pitched).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Value", into = "TipMassTable")]
pub struct TipMassSpec(pub TipMass);

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct TipMassTable {
    mass: f64,
    #[serde(default)]
    inertia: [f64; 3],
    #[serde(default)]
    offset: [f64; 3],
}

impl From<TipMassSpec> for TipMassTable {
    fn from(t: TipMassSpec) -> Self {
        TipMassTable {
            mass: t.0.mass,
            inertia: t.0.inertia,
            offset: t.0.offset,
        }
    }
}

impl TryFrom<Value> for TipMassSpec {
    type Error = String;
    fn try_from(v: Value) -> Result<Self, String> {
        let t: TipMassTable = match v {
            Value::Float(m) => TipMassTable {
                mass: m,
                inertia: [0.0; 3],
                offset: [0.0; 3],
            },
            Value::Integer(m) => TipMassTable {
                mass: m as f64,
                inertia: [0.0; 3],
                offset: [0.0; 3],
            },
            Value::Table(_) => v.try_into().map_err(|e: toml::de::Error| {
                format!(
                    "{} (a tip mass is a number [kg] or a table {{ mass, inertia, offset }})",
                    e.message().trim()
                )
            })?,
            other => {
                return Err(format!(
                    "must be a number (mass [kg]) or a table {{ mass, inertia, offset }}, got a {}",
                    other.type_str()
                ))
            }
        };
        Ok(TipMassSpec(TipMass {
            mass: t.mass,
            inertia: t.inertia,
            offset: t.offset,
        }))
    }
}

/// A blade-root hinge ([`crate::model::hinge`]): `kind` = `flap`, `lag` or
/// `flap-lag`, with optional springs/dampers about the flap and lag axes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HingeSpec {
    pub kind: HingeKind,
    /// About the flap axis: `{ stiffness [N·m/rad], damping [N·m·s/rad] }`.
    #[serde(default)]
    pub flap: HingeSpring,
    /// About the lag axis.
    #[serde(default)]
    pub lag: HingeSpring,
}

/// The drivetrain ([`crate::model::drivetrain`]), LSS-referred.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DrivetrainSpec {
    /// LSS torsional stiffness [N·m/rad]; absent: rigid shaft.
    #[serde(default)]
    pub shaft_stiffness: Option<f64>,
    /// LSS torsional damping [N·m·s/rad].
    #[serde(default)]
    pub shaft_damping: f64,
    /// Gearbox ratio (generator / rotor speed) [−], default 1.
    #[serde(default = "one")]
    pub gearbox_ratio: f64,
    /// Generator inertia on the high-speed shaft [kg·m²].
    #[serde(default)]
    pub generator_inertia: f64,
    /// Generator locked (the HSS brake).
    #[serde(default)]
    pub brake: bool,
}

fn one() -> f64 {
    1.0
}

impl From<&HingeSpec> for Hinge {
    fn from(h: &HingeSpec) -> Self {
        Hinge {
            kind: h.kind,
            flap: h.flap,
            lag: h.lag,
        }
    }
}

impl From<&DrivetrainSpec> for Drivetrain {
    fn from(d: &DrivetrainSpec) -> Self {
        Drivetrain {
            shaft_stiffness: d.shaft_stiffness,
            shaft_damping: d.shaft_damping,
            gearbox_ratio: d.gearbox_ratio,
            generator_inertia: d.generator_inertia,
            brake: d.brake,
        }
    }
}

/// An angle given in rad (`name`) or in degrees (`name_deg`), at most one [rad].
pub(super) fn angle(rad: Option<f64>, deg: Option<f64>, name: &str) -> Result<f64, FieldError> {
    match (rad, deg) {
        (Some(_), Some(_)) => Err(FieldError {
            rel: name.into(),
            rule: format!("give only one of `{name}` [rad] and `{name}_deg` [deg]"),
        }),
        (Some(r), None) => Ok(r),
        (None, Some(d)) => Ok(d.to_radians()),
        (None, None) => Ok(0.0),
    }
}

fn model_rule(e: crate::model::ModelError, strip: &str, prefix: &str) -> FieldError {
    let crate::model::ModelError::Invalid { field, rule, value } = e;
    let rest = field.strip_prefix(strip).unwrap_or(&field);
    FieldError {
        rel: format!("{prefix}{rest}"),
        rule: format!("{rule}, got {value}"),
    }
}

/// Checks the rotor-level parts; `has_blade`: the rotor has flexible blades.
pub(super) fn validate(
    tip: Option<&TipMassSpec>,
    hinge: Option<&HingeSpec>,
    drivetrain: Option<&DrivetrainSpec>,
    angles: [(Option<f64>, Option<f64>, &str); 2],
    has_blade: bool,
) -> Result<(), FieldError> {
    let err = |rel: &str, rule: String| {
        Err(FieldError {
            rel: rel.into(),
            rule,
        })
    };
    if let Some(t) = tip {
        if !has_blade {
            return err(
                "tip_mass",
                "a tip mass needs flexible blades (`blade`)".into(),
            );
        }
        let t = t.0;
        if !(t.mass.is_finite() && t.mass >= 0.0) {
            return err(
                "tip_mass.mass",
                format!("must be finite and ≥ 0 kg, got {}", t.mass),
            );
        }
        if let Some(k) = (0..3).find(|&k| !(t.inertia[k].is_finite() && t.inertia[k] >= 0.0)) {
            return err(
                &format!("tip_mass.inertia[{k}]"),
                format!("must be finite and ≥ 0 kg·m², got {}", t.inertia[k]),
            );
        }
        if t.offset.iter().any(|v| !v.is_finite()) {
            return err("tip_mass.offset", "must be finite".into());
        }
    }
    if let Some(h) = hinge {
        if !has_blade {
            return err(
                "hinge",
                "a blade-root hinge needs flexible blades (`blade`)".into(),
            );
        }
        for (name, s) in [("flap", h.flap), ("lag", h.lag)] {
            for (what, v) in [("stiffness", s.stiffness), ("damping", s.damping)] {
                if !(v.is_finite() && v >= 0.0) {
                    return err(
                        &format!("hinge.{name}.{what}"),
                        format!("must be finite and ≥ 0, got {v}"),
                    );
                }
            }
            let unused = match h.kind {
                HingeKind::Flap => name == "lag",
                HingeKind::Lag => name == "flap",
                HingeKind::FlapLag => false,
            };
            if unused && !s.is_none() {
                return err(
                    &format!("hinge.{name}"),
                    format!("a `{:?}` hinge has no {name} axis", h.kind).to_lowercase(),
                );
            }
        }
    }
    if let Some(d) = drivetrain {
        Drivetrain::from(d)
            .validate("rotor.drivetrain")
            .map_err(|e| model_rule(e, "rotor.drivetrain", "drivetrain"))?;
    }
    for (rad, deg, name) in angles {
        let a = angle(rad, deg, name)?;
        if !a.is_finite() {
            return err(name, format!("must be finite, got {a}"));
        }
        if name == "precone" && a.abs() >= 0.5 * std::f64::consts::PI {
            return err(
                if deg.is_some() {
                    "precone_deg"
                } else {
                    "precone"
                },
                format!(
                    "precone must be below 90° in magnitude, got {}°",
                    a.to_degrees()
                ),
            );
        }
    }
    Ok(())
}
