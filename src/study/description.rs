//! Study files (TOML): an experiment described as data.
//!
//! A study has a `[model]` table (shared by its cases) and a list of `[[case]]`
//! tables; a case's `model` table overrides fields of the shared one (shallow merge,
//! nested tables merged key by key). Every table rejects unknown fields. Units: SI,
//! speeds in rad/s (`speed`) or rpm (`speed_rpm`), forces per blade in N.

use crate::linearize::Include;
use crate::model::beam_euler::{BeamSection, KgLength, Material};
use crate::model::rotor::{BladeLoads, BladeParams, RootFreedom, RotorParams};
use crate::model::samples::BodyFreedom;
use serde::{Deserialize, Serialize};

/// Errors reading or checking a study file; messages name the field path.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    #[error("{path}: {message}")]
    Parse { path: String, message: String },
    #[error("{field}: {rule}")]
    Invalid { field: String, rule: String },
}

/// A switchable term, by the paper's name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Term {
    Kg,
    Ki,
    Ri,
    Kc,
    Kf,
}

/// Builds the typed switch set from a list of term names.
pub fn include_of(terms: &[Term]) -> Include {
    let mut inc = Include::NONE;
    for t in terms {
        match t {
            Term::Kg => inc.kg = true,
            Term::Ki => inc.ki = true,
            Term::Ri => inc.ri = true,
            Term::Kc => inc.kc = true,
            Term::Kf => inc.kf = true,
        }
    }
    inc
}

/// Cross-section of a blade.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum SectionSpec {
    /// Solid rectangle: `chord` [m] in the rotor plane, `thickness` [m] along the rotor axis.
    Rectangle { chord: f64, thickness: f64 },
    /// Explicit properties: EA [N], GJ [N·m²], EI_flap (out of plane) and EI_edge (in
    /// plane) [N·m²], ρA [kg/m], rotary inertias per length ρI_flap, ρI_edge [kg·m].
    Explicit {
        ea: f64,
        gj: f64,
        ei_flap: f64,
        ei_edge: f64,
        rho_a: f64,
        rho_i_flap: f64,
        rho_i_edge: f64,
    },
}

/// A blade: straight, uniform.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BladeSpec {
    /// Length from root to tip [m].
    pub length: f64,
    /// Beam elements per blade.
    pub elements: usize,
    pub section: SectionSpec,
    /// Material (used by `rectangle` sections).
    #[serde(default = "Material::steel")]
    pub material: Material,
}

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

/// Blade loads: per-blade totals split equally over all blade nodes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum LoadSpec {
    #[default]
    None,
    /// Follower forces [N per blade]: `out_of_plane` (rotor-axis direction at rest) and
    /// `in_plane` (torque direction). `fraction` scales both (default 1).
    Follower {
        out_of_plane: f64,
        in_plane: f64,
        #[serde(default = "one")]
        fraction: f64,
    },
    /// Constant-direction force along the rotor axis [N per blade].
    ConstantDirection {
        axial: f64,
        #[serde(default = "one")]
        fraction: f64,
    },
}

fn one() -> f64 {
    1.0
}

impl LoadSpec {
    pub fn label(&self) -> &'static str {
        match self {
            LoadSpec::None => "none",
            LoadSpec::Follower { .. } => "follower",
            LoadSpec::ConstantDirection { .. } => "constant-direction",
        }
    }
}

/// The model of a study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ModelSpec {
    /// A single rigid body at the rotating centre.
    RigidBody {
        /// Mass [kg].
        mass: f64,
        /// Principal inertias (Jxx, Jyy, Jzz) [kg·m²].
        inertia: [f64; 3],
        /// Angular velocity [rad/s], body-local.
        spin: [f64; 3],
        /// `free` (six DOFs) or `x-axis` (revolute about X).
        freedom: BodyFreedom,
    },
    /// A rotor: hub, N bearings, optional flexible blades.
    Rotor {
        /// Number of blades N ≥ 3.
        blades: usize,
        hub: BodySpec,
        bearing: BodySpec,
        /// Radius of the bearings (blade root) [m].
        bearing_radius: f64,
        #[serde(default)]
        blade: Option<BladeSpec>,
        /// `three-axes` or `x-axis`.
        root: RootFreedom,
        /// Rotor speed about X [rad/s]; give either `speed` or `speed_rpm`.
        #[serde(default)]
        speed: Option<f64>,
        /// Rotor speed about X [rpm].
        #[serde(default)]
        speed_rpm: Option<f64>,
        #[serde(default)]
        loads: LoadSpec,
    },
}

/// How a case's values are compared with the paper.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerance {
    /// A paper value below this magnitude is numerical noise / zero: ours must be too [1/s].
    pub zero: f64,
    /// Relative tolerance for the other values.
    pub relative: f64,
}

/// One row (or row group) of a paper table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSpec {
    /// Subcase label as in the paper.
    pub subcase: String,
    /// Overrides of the study's `[model]` fields.
    #[serde(default)]
    pub model: Option<toml::Table>,
    /// Included switchable terms.
    pub include: Vec<Term>,
    /// How many free-rotation eigenvalues the row lists (the largest-magnitude ones).
    pub listed: usize,
    /// The paper's printed values, e.g. "±3.79i" (reference only).
    #[serde(default)]
    pub paper: Option<String>,
}

/// A study file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySpec {
    pub title: String,
    /// Paper table number, if the study reproduces one.
    #[serde(default)]
    pub table: Option<u32>,
    #[serde(default)]
    pub description: String,
    /// Length on which K_g is built (`reference` = the paper's choice, or `current`).
    #[serde(default)]
    pub kg_length: KgLength,
    pub tolerance: Tolerance,
    pub model: toml::Table,
    #[serde(rename = "case")]
    pub cases: Vec<CaseSpec>,
}

fn merge(base: &toml::Table, over: &toml::Table) -> toml::Table {
    let mut out = base.clone();
    for (k, v) in over {
        match (out.get(k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => {
                let m = merge(b, o);
                out.insert(k.clone(), toml::Value::Table(m));
            }
            _ => {
                out.insert(k.clone(), v.clone());
            }
        }
    }
    out
}

impl StudySpec {
    /// Parses a study file's text; `path` names it in errors.
    pub fn parse(text: &str, path: &str) -> Result<Self, StudyError> {
        let s: StudySpec = toml::from_str(text).map_err(|e| StudyError::Parse {
            path: path.into(),
            message: e.to_string(),
        })?;
        if s.cases.is_empty() {
            return Err(StudyError::Invalid {
                field: "case".into(),
                rule: "a study needs at least one [[case]]".into(),
            });
        }
        for (i, c) in s.cases.iter().enumerate() {
            s.case_model(i).map_err(|e| match e {
                StudyError::Parse { message, .. } => StudyError::Parse {
                    path: format!("{path}: case[{i}].model"),
                    message,
                },
                other => other,
            })?;
            if let Some(p) = &c.paper {
                super::paper_value::parse(p).map_err(|e| StudyError::Invalid {
                    field: format!("case[{i}].paper"),
                    rule: e.to_string(),
                })?;
            }
        }
        Ok(s)
    }

    /// The merged model spec of case `i`.
    pub fn case_model(&self, i: usize) -> Result<ModelSpec, StudyError> {
        let t = match &self.cases[i].model {
            Some(o) => merge(&self.model, o),
            None => self.model.clone(),
        };
        toml::Value::Table(t)
            .try_into()
            .map_err(|e: toml::de::Error| StudyError::Parse {
                path: "model".into(),
                message: e.to_string(),
            })
    }
}

impl ModelSpec {
    /// Rotor speed [rad/s] (rigid body: magnitude of the spin).
    pub fn speed(&self) -> Result<f64, StudyError> {
        match self {
            ModelSpec::RigidBody { spin, .. } => {
                Ok((spin[0] * spin[0] + spin[1] * spin[1] + spin[2] * spin[2]).sqrt())
            }
            ModelSpec::Rotor {
                speed, speed_rpm, ..
            } => match (speed, speed_rpm) {
                (Some(s), None) => Ok(*s),
                (None, Some(r)) => Ok(r * std::f64::consts::PI / 30.0),
                (None, None) => Err(StudyError::Invalid {
                    field: "model.speed".into(),
                    rule: "give the rotor speed as `speed` [rad/s] or `speed_rpm` [rpm]".into(),
                }),
                (Some(_), Some(_)) => Err(StudyError::Invalid {
                    field: "model.speed".into(),
                    rule: "give only one of `speed` [rad/s] and `speed_rpm` [rpm]".into(),
                }),
            },
        }
    }

    /// Rotor parameters of a rotor spec.
    pub fn rotor_params(&self) -> Result<Option<RotorParams>, StudyError> {
        let ModelSpec::Rotor {
            blades,
            hub,
            bearing,
            bearing_radius,
            blade,
            root,
            loads,
            ..
        } = self
        else {
            return Ok(None);
        };
        let blade = match blade {
            None => None,
            Some(b) => {
                let m = &b.material;
                let bad = |f: &str, r: &str| StudyError::Invalid {
                    field: format!("model.blade.{f}"),
                    rule: r.into(),
                };
                if !(m.young.is_finite() && m.young > 0.0) {
                    return Err(bad(
                        "material.young",
                        &format!("Young's modulus must be > 0 Pa, got {}", m.young),
                    ));
                }
                if !(m.poisson > -1.0 && m.poisson < 0.5) {
                    return Err(bad(
                        "material.poisson",
                        &format!("Poisson's ratio must be in (−1, 0.5), got {}", m.poisson),
                    ));
                }
                if !(m.density.is_finite() && m.density > 0.0) {
                    return Err(bad(
                        "material.density",
                        &format!("density must be > 0 kg/m³, got {}", m.density),
                    ));
                }
                let section = match &b.section {
                    SectionSpec::Rectangle { chord, thickness } => {
                        if !(chord.is_finite()
                            && *chord > 0.0
                            && thickness.is_finite()
                            && *thickness > 0.0)
                        {
                            return Err(bad(
                                "section",
                                &format!(
                                    "chord and thickness must be > 0 m, got {chord} × {thickness}"
                                ),
                            ));
                        }
                        BeamSection::rectangle(*chord, *thickness, m)
                    }
                    SectionSpec::Explicit {
                        ea,
                        gj,
                        ei_flap,
                        ei_edge,
                        rho_a,
                        rho_i_flap,
                        rho_i_edge,
                    } => BeamSection {
                        ea: *ea,
                        gj: *gj,
                        ei_y: *ei_flap,
                        ei_z: *ei_edge,
                        rho_a: *rho_a,
                        rho_iy: *rho_i_flap,
                        rho_iz: *rho_i_edge,
                        polar_gyration2: if *rho_a > 0.0 {
                            (rho_i_flap + rho_i_edge) / rho_a
                        } else {
                            0.0
                        },
                    },
                };
                Some(BladeParams {
                    length: b.length,
                    section,
                    elements: b.elements,
                })
            }
        };
        let loads = match loads {
            LoadSpec::None => BladeLoads::None,
            LoadSpec::Follower {
                out_of_plane,
                in_plane,
                fraction,
            } => BladeLoads::Follower {
                out_of_plane: out_of_plane * fraction,
                in_plane: in_plane * fraction,
            },
            LoadSpec::ConstantDirection { axial, fraction } => BladeLoads::ConstantAxial {
                axial: axial * fraction,
            },
        };
        Ok(Some(RotorParams {
            blades: *blades,
            hub_mass: hub.mass,
            hub_inertia: hub.inertia,
            bearing_mass: bearing.mass,
            bearing_inertia: bearing.inertia,
            bearing_radius: *bearing_radius,
            blade,
            root: *root,
            speed: self.speed()?,
            loads,
        }))
    }
}
