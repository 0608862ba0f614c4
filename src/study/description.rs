//! Study files (TOML): an experiment described as data.
//!
//! A study has a `[model]` table (shared by its cases) and a list of `[[case]]`
//! tables; a case's `model` table overrides fields of the shared one (nested tables
//! merged key by key, arrays replaced, a tagged table replaced whole when its `kind`
//! changes). Every table rejects unknown
//! fields. Units: SI, speeds in rad/s (`speed`) or rpm (`speed_rpm`), forces in N.
//! `studies/README.md` documents every field.
//!
//! Parsing is path-aware: every error names the field path in the file
//! (`case[2].model.blade.length`, or `model.blade.length` when the value comes from
//! the shared `[model]` table) and the rule it breaks.

use crate::linearize::{Formulation, Include};
use crate::model::beam_euler::{BeamSection, KgLength, Material};
use crate::model::extra_joint::{ExtraJoint, JointKind, JointSite};
use crate::model::load::LoadKind;
use crate::model::rotor::{BladeLoads, BladeParams, RootFreedom, RotorParams};
use crate::model::samples::BodyFreedom;
use serde::{Deserialize, Serialize};
use toml::Value;

/// Errors reading or checking a study file; messages name the field path.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum StudyError {
    /// The text is not TOML (`path` is the file).
    #[error("{path}: {message}")]
    Parse { path: String, message: String },
    /// A field breaks a rule of the schema.
    #[error("{field}: {rule}")]
    Invalid { field: String, rule: String },
}

/// Largest model the dense eigensolver path accepts [structural DOFs].
pub const MAX_DOFS: usize = 3000;
/// Largest model the Krylov–Schur path accepts [structural DOFs].
pub const MAX_DOFS_KRYLOV: usize = 200_000;
/// Largest number of sweep points.
pub const MAX_SWEEP_POINTS: usize = 1000;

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

/// The default `include`: every term of the paper's formulation (Kg, Ki, Ri, Kc).
pub fn paper_terms() -> Vec<Term> {
    vec![Term::Kg, Term::Ki, Term::Ri, Term::Kc]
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

/// Blade loads. Three forms (exactly one per load): per-blade components split
/// equally over all blade nodes; a per-blade `total` along `direction`, split equally;
/// or `per_node` values [N] along `direction`, root node first. `fraction` scales all.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum LoadSpec {
    #[default]
    None,
    /// Follower forces (turn with the blade node), blade-local components:
    /// `out_of_plane` (local z, the rotor axis at rest), `in_plane` (local y, the
    /// torque direction), `radial` (local x, along the span) [N per blade].
    Follower {
        #[serde(default)]
        out_of_plane: Option<f64>,
        #[serde(default)]
        in_plane: Option<f64>,
        #[serde(default)]
        radial: Option<f64>,
        /// Blade-local direction (span, chord, axis) of `total` / `per_node`; normalized.
        #[serde(default)]
        direction: Option<[f64; 3]>,
        /// Per-blade total [N] along `direction`.
        #[serde(default)]
        total: Option<f64>,
        /// Force [N] along `direction` at each node, root (node 0) to tip.
        #[serde(default)]
        per_node: Option<Vec<f64>>,
        #[serde(default = "one")]
        fraction: f64,
    },
    /// Constant-direction forces (fixed in the inertial frame).
    ConstantDirection {
        /// Per-blade total [N] along the rotor axis X.
        #[serde(default)]
        axial: Option<f64>,
        /// Inertial direction of `total` / `per_node` (default the rotor axis X).
        #[serde(default)]
        direction: Option<[f64; 3]>,
        #[serde(default)]
        total: Option<f64>,
        #[serde(default)]
        per_node: Option<Vec<f64>>,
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

/// An additional joint (see [`crate::model::extra_joint`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    /// Name used in messages and the matrix map (per-blade copies get " 1", " 2", …).
    pub name: String,
    /// `hub`, `bearing`, `blade-root` or `blade-tip` (per-blade sites: every blade).
    pub body: JointSite,
    /// `ground` (default), `hub`, `bearing`, `blade-root` or `blade-tip`.
    #[serde(default)]
    pub to: JointSite,
    /// `fixed`, `spherical` or `revolute-x` (hinge along the local x axis of `body`).
    pub kind: JointKind,
    /// Joint origin in the local frame of `body` [m].
    #[serde(default)]
    pub offset: [f64; 3],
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
    /// Radius of the bearings (blade root) [m].
    pub bearing_radius: f64,
    #[serde(default)]
    pub blade: Option<BladeSpec>,
    /// `three-axes` or `x-axis`.
    pub root: RootFreedom,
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

/// How a case's values are compared with the paper's or the reference values.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerance {
    /// A reference value below this magnitude is numerical noise / zero: ours must be too [1/s].
    pub zero: f64,
    /// Relative tolerance for the other values [−].
    pub relative: f64,
}

impl Default for Tolerance {
    fn default() -> Self {
        Self {
            zero: 1e-6,
            relative: 1e-3,
        }
    }
}

/// Solver options; every field is optional and overrides the caller's default.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    /// Newton tolerance on the residual relative to the force scale [−] (default 1e-10).
    #[serde(default)]
    pub newton_tolerance: Option<f64>,
    /// Newton iteration limit (default 60).
    #[serde(default)]
    pub newton_max_iterations: Option<usize>,
    /// Apply the MBC transformation and solve the harmonics separately (default true).
    #[serde(default)]
    pub mbc: Option<bool>,
    /// QZ cross-check of every independent block with at most this many DOFs
    /// (default 0 = off for `study`, 400 for `report`).
    #[serde(default)]
    pub qz_check_max_size: Option<usize>,
    /// Couplings below this fraction of a matrix's largest entry separate blocks (default 1e-13).
    #[serde(default)]
    pub coupling_tolerance: Option<f64>,
    /// `paper` (default: textbook K_g, no K_f unless included) or `consistent` (exact
    /// corotational tangent, K_g on the current length, K_f always).
    #[serde(default)]
    pub formulation: Option<Formulation>,
    /// Balance the loads' driving torque with a hub torque before linearizing, so the
    /// freed rotor is at a relative equilibrium (not the paper's procedure; default false).
    #[serde(default)]
    pub balance_hub_torque: Option<bool>,
    /// `dense` (default: every finite eigenvalue, ≤ 3000 DOFs) or `krylov-schur`
    /// (the free rotation values nearest a small shift, sparse; ≤ 200 000 DOFs).
    #[serde(default)]
    pub eigensolver: Option<crate::eigen::sparse::Solver>,
    /// `when-symmetric` (default: deflate the exact zero of a rigid rotation that is a
    /// null vector of the linearization) or `off`.
    #[serde(default)]
    pub rotation_deflation: Option<crate::transform::rotation_symmetry::RotationDeflation>,
}

/// The model parameter a sweep varies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SweepParameter {
    /// Rotor speed [rad/s] (`speed`; a rigid body keeps its spin direction).
    Speed,
    /// Rotor speed [rpm] (`speed_rpm`).
    SpeedRpm,
    /// Blade length [m] (`blade.length`).
    BladeLength,
    /// Elements per blade (`blade.elements`, whole numbers).
    Elements,
    /// Number of blades (`blades`, whole numbers).
    Blades,
    /// Hub mass [kg] (`hub.mass`).
    HubMass,
    /// Bearing mass [kg] (`bearing.mass`).
    BearingMass,
    /// Bearing radius [m] (`bearing_radius`).
    BearingRadius,
    /// Load scale factor [−] (`loads.fraction`).
    LoadFraction,
    /// Young's modulus [Pa] (`blade.material.young`).
    Young,
}

impl SweepParameter {
    /// The study-file spelling.
    pub fn label(&self) -> &'static str {
        match self {
            SweepParameter::Speed => "speed",
            SweepParameter::SpeedRpm => "speed-rpm",
            SweepParameter::BladeLength => "blade-length",
            SweepParameter::Elements => "elements",
            SweepParameter::Blades => "blades",
            SweepParameter::HubMass => "hub-mass",
            SweepParameter::BearingMass => "bearing-mass",
            SweepParameter::BearingRadius => "bearing-radius",
            SweepParameter::LoadFraction => "load-fraction",
            SweepParameter::Young => "young",
        }
    }
    /// Unit of the parameter, for labels.
    pub fn unit(&self) -> &'static str {
        match self {
            SweepParameter::Speed => "rad/s",
            SweepParameter::SpeedRpm => "rpm",
            SweepParameter::BladeLength | SweepParameter::BearingRadius => "m",
            SweepParameter::HubMass | SweepParameter::BearingMass => "kg",
            SweepParameter::Young => "Pa",
            SweepParameter::Elements | SweepParameter::Blades | SweepParameter::LoadFraction => "",
        }
    }
    /// The model field it sets (relative to `model`).
    pub fn target(&self) -> &'static str {
        match self {
            SweepParameter::Speed => "speed",
            SweepParameter::SpeedRpm => "speed_rpm",
            SweepParameter::BladeLength => "blade.length",
            SweepParameter::Elements => "blade.elements",
            SweepParameter::Blades => "blades",
            SweepParameter::HubMass => "hub.mass",
            SweepParameter::BearingMass => "bearing.mass",
            SweepParameter::BearingRadius => "bearing_radius",
            SweepParameter::LoadFraction => "loads.fraction",
            SweepParameter::Young => "blade.material.young",
        }
    }
    fn integer(&self) -> bool {
        matches!(self, SweepParameter::Elements | SweepParameter::Blades)
    }
    /// The rule a single value must satisfy, or `None` if it does.
    fn check(&self, v: f64) -> Option<String> {
        let positive = |what: &str, unit: &str| {
            (!(v > 0.0)).then(|| format!("{what} must be > 0 {unit}, got {v}"))
        };
        match self {
            SweepParameter::Speed | SweepParameter::SpeedRpm | SweepParameter::LoadFraction => None,
            SweepParameter::BladeLength => positive("blade length", "m"),
            SweepParameter::BearingRadius => positive("bearing radius", "m"),
            SweepParameter::HubMass | SweepParameter::BearingMass => positive("mass", "kg"),
            SweepParameter::Young => positive("Young's modulus", "Pa"),
            SweepParameter::Elements => {
                (v < 1.0).then(|| format!("elements per blade must be ≥ 1, got {v}"))
            }
            SweepParameter::Blades => (v < 3.0)
                .then(|| format!("number of blades must be ≥ 3 (MBC needs N ≥ 3), got {v}")),
        }
    }
}

/// A parameter sweep: every case runs at `count` values from `from` to `to` (equal
/// steps; `count = 1` needs `from = to`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    pub parameter: SweepParameter,
    /// First value (unit of the parameter).
    pub from: f64,
    /// Last value (unit of the parameter), ≥ `from`.
    pub to: f64,
    /// Number of values, 1 ..= [`MAX_SWEEP_POINTS`].
    pub count: usize,
}

impl SweepSpec {
    /// The swept values, `from` to `to` in equal steps.
    pub fn values(&self) -> Vec<f64> {
        if self.count <= 1 {
            return vec![self.from];
        }
        let step = (self.to - self.from) / (self.count - 1) as f64;
        (0..self.count)
            .map(|k| {
                if k + 1 == self.count {
                    self.to
                } else {
                    self.from + step * k as f64
                }
            })
            .collect()
    }

    fn validate(&self) -> Result<(), StudyError> {
        let bad = |f: &str, rule: String| {
            Err(StudyError::Invalid {
                field: format!("sweep.{f}"),
                rule,
            })
        };
        let p = self.parameter;
        if self.count == 0 || self.count > MAX_SWEEP_POINTS {
            return bad(
                "count",
                format!(
                    "must be between 1 and {MAX_SWEEP_POINTS}, got {}",
                    self.count
                ),
            );
        }
        for (f, v) in [("from", self.from), ("to", self.to)] {
            if !v.is_finite() {
                return bad(f, format!("must be a finite number, got {v}"));
            }
            if p.integer() && v.fract() != 0.0 {
                return bad(f, format!("`{}` takes whole numbers, got {v}", p.label()));
            }
            if let Some(rule) = p.check(v) {
                return bad(f, rule);
            }
        }
        if self.count == 1 && self.from != self.to {
            return bad(
                "to",
                format!(
                    "with count = 1 the range is a single value: `to` must equal `from` = {}, got {}",
                    self.from, self.to
                ),
            );
        }
        if self.count > 1 && !(self.to > self.from) {
            return bad(
                "to",
                format!(
                    "must be > `from` = {} when count = {} (sweeps run from `from` up to `to`), got {}",
                    self.from, self.count, self.to
                ),
            );
        }
        if p.integer() && self.count > 1 {
            let step = (self.to - self.from) / (self.count - 1) as f64;
            if step.fract() != 0.0 {
                return bad(
                    "count",
                    format!(
                        "`{}` takes whole numbers: the step (to − from)/(count − 1) = {step} must be whole; use count = {} or a range divisible by count − 1",
                        p.label(),
                        (self.to - self.from) as usize + 1
                    ),
                );
            }
        }
        Ok(())
    }

    /// Sets the swept field to `v` in a merged model table.
    fn apply(&self, t: &mut toml::Table, v: f64) -> Result<(), FieldError> {
        let kind = t.get("kind").and_then(|k| k.as_str()).unwrap_or("");
        let p = self.parameter;
        let need = |what: &str| FieldError {
            rel: String::new(),
            rule: format!("sweep parameter `{}` needs {what}", p.label()),
        };
        let rigid = kind == "rigid-body";
        if rigid && p != SweepParameter::Speed {
            return Err(need("a rotor model (`kind = \"rotor\"`)"));
        }
        let sub = |t: &toml::Table, key: &str, what: &str| -> Result<toml::Table, FieldError> {
            match t.get(key) {
                Some(Value::Table(b)) => Ok(b.clone()),
                _ => Err(need(what)),
            }
        };
        let float = Value::Float(v);
        let int = Value::Integer(v as i64);
        match p {
            SweepParameter::Speed if rigid => {
                let spin: Vec<f64> = t
                    .get("spin")
                    .and_then(|s| s.as_array())
                    .map(|a| {
                        a.iter()
                            .filter_map(|x| x.as_float().or(x.as_integer().map(|i| i as f64)))
                            .collect()
                    })
                    .unwrap_or_default();
                let n = spin.iter().map(|x| x * x).sum::<f64>().sqrt();
                let dir = if spin.len() == 3 && n > 0.0 {
                    [spin[0] / n, spin[1] / n, spin[2] / n]
                } else {
                    [1.0, 0.0, 0.0]
                };
                t.insert(
                    "spin".into(),
                    Value::Array(dir.iter().map(|d| Value::Float(d * v)).collect()),
                );
            }
            SweepParameter::Speed => {
                t.remove("speed_rpm");
                t.insert("speed".into(), float);
            }
            SweepParameter::SpeedRpm => {
                t.remove("speed");
                t.insert("speed_rpm".into(), float);
            }
            SweepParameter::Blades => {
                t.insert("blades".into(), int);
            }
            SweepParameter::BearingRadius => {
                t.insert("bearing_radius".into(), float);
            }
            SweepParameter::HubMass | SweepParameter::BearingMass => {
                let key = if p == SweepParameter::HubMass {
                    "hub"
                } else {
                    "bearing"
                };
                let mut b = sub(t, key, &format!("`model.{key}`"))?;
                b.insert("mass".into(), float);
                t.insert(key.into(), Value::Table(b));
            }
            SweepParameter::LoadFraction => {
                let mut l = sub(t, "loads", "`model.loads`")?;
                if l.get("kind").and_then(|k| k.as_str()) == Some("none") {
                    return Err(need("loads (`model.loads.kind` is `none`)"));
                }
                l.insert("fraction".into(), float);
                t.insert("loads".into(), Value::Table(l));
            }
            SweepParameter::BladeLength | SweepParameter::Elements | SweepParameter::Young => {
                let mut b = sub(t, "blade", "flexible blades (`model.blade`)")?;
                match p {
                    SweepParameter::BladeLength => {
                        b.insert("length".into(), float);
                    }
                    SweepParameter::Elements => {
                        b.insert("elements".into(), int);
                    }
                    _ => {
                        let mut m = match b.get("material") {
                            Some(Value::Table(m)) => m.clone(),
                            _ => {
                                let s = Material::steel();
                                let mut m = toml::Table::new();
                                m.insert("young".into(), Value::Float(s.young));
                                m.insert("poisson".into(), Value::Float(s.poisson));
                                m.insert("density".into(), Value::Float(s.density));
                                m
                            }
                        };
                        m.insert("young".into(), float);
                        b.insert("material".into(), Value::Table(m));
                    }
                }
                t.insert("blade".into(), Value::Table(b));
            }
        }
        Ok(())
    }
}

/// Reference eigenvalues of a case: text in the paper's notation (`"±0.7i, 0"`) or
/// a list of `[re, im]` pairs [1/s].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ReferenceSpec {
    Text(String),
    Values(Vec<[f64; 2]>),
}

impl ReferenceSpec {
    /// The values with their precision (pairs are exact: half-ulp 0).
    pub fn printed(
        &self,
    ) -> Result<Vec<super::paper_value::Printed>, super::paper_value::ParseError> {
        match self {
            ReferenceSpec::Text(t) => super::paper_value::parse(t),
            ReferenceSpec::Values(v) => Ok(v
                .iter()
                .map(|p| super::paper_value::Printed {
                    value: faer::c64::new(p[0], p[1]),
                    half_ulp: 0.0,
                })
                .collect()),
        }
    }
}

/// One row (or row group) of a paper table, or one case of a user study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSpec {
    /// Subcase label (as in the paper for paper studies).
    pub subcase: String,
    /// Overrides of the study's `[model]` fields.
    #[serde(default)]
    pub model: Option<toml::Table>,
    /// Included switchable terms (default: the paper's Kg, Ki, Ri, Kc).
    #[serde(default = "paper_terms")]
    pub include: Vec<Term>,
    /// How many free-rotation eigenvalues the row lists (the largest-magnitude ones;
    /// default: all 2·d of them).
    #[serde(default)]
    pub listed: Option<usize>,
    /// The paper's printed values, e.g. "±3.79i" (reference only).
    #[serde(default)]
    pub paper: Option<String>,
    /// Reference values from elsewhere (another code, a measurement) to compare against.
    #[serde(default)]
    pub reference: Option<ReferenceSpec>,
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
    /// Comparison with the paper / reference values (default zero 1e-6, relative 1e-3).
    #[serde(default)]
    pub tolerance: Tolerance,
    /// Solver options.
    #[serde(default)]
    pub solver: SolverSpec,
    /// Optional parameter sweep applied to every case.
    #[serde(default)]
    pub sweep: Option<SweepSpec>,
    pub model: toml::Table,
    #[serde(rename = "case")]
    pub cases: Vec<CaseSpec>,
}

/// A rule broken at a path relative to some table.
#[derive(Clone, Debug, PartialEq)]
struct FieldError {
    rel: String,
    rule: String,
}

fn join(a: &str, b: &str) -> String {
    match (a.is_empty(), b.is_empty()) {
        (true, _) => b.to_string(),
        (_, true) => a.to_string(),
        _ => format!("{a}.{b}"),
    }
}

/// Turns a serde/TOML error into a path and a rule (relative to the table it was
/// deserialized from).
fn serde_error(e: &toml::de::Error) -> FieldError {
    let shown = e.to_string();
    let keys = shown
        .lines()
        .rev()
        .find_map(|l| {
            l.trim()
                .strip_prefix("in `")
                .and_then(|r| r.strip_suffix('`'))
        })
        .unwrap_or("")
        .to_string();
    let msg = e.message().trim().to_string();
    if let Some(rest) = msg.strip_prefix("missing field `") {
        if let Some((name, _)) = rest.split_once('`') {
            return FieldError {
                rel: join(&keys, name),
                rule: "required field is missing".into(),
            };
        }
    }
    if let Some(rest) = msg.strip_prefix("unknown field `") {
        if let Some((name, tail)) = rest.split_once('`') {
            let tail = tail.trim_start_matches(',').trim();
            return FieldError {
                rel: join(&keys, name),
                rule: if tail.is_empty() {
                    "unknown field".into()
                } else {
                    format!("unknown field; {tail}")
                },
            };
        }
    }
    FieldError {
        rel: keys,
        rule: msg,
    }
}

fn type_name(v: &Value) -> &'static str {
    v.type_str()
}

/// Rejects NaN and ±inf anywhere in the document (TOML allows `nan` and `inf`).
fn check_finite(v: &Value, path: &str) -> Result<(), StudyError> {
    match v {
        Value::Float(x) if !x.is_finite() => Err(StudyError::Invalid {
            field: path.into(),
            rule: format!("numbers must be finite, got {x}"),
        }),
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                check_finite(x, &format!("{path}[{i}]"))?;
            }
            Ok(())
        }
        Value::Table(t) => {
            for (k, x) in t {
                check_finite(x, &join(path, k))?;
            }
            Ok(())
        }
        _ => Ok(()),
    }
}

fn merge(base: &toml::Table, over: &toml::Table) -> toml::Table {
    let mut out = base.clone();
    for (k, v) in over {
        match (out.get(k), v) {
            // a tagged table (`kind = ...`) whose kind changes is replaced, not merged
            (Some(Value::Table(b)), Value::Table(o))
                if o.get("kind").is_none() || o.get("kind") == b.get("kind") =>
            {
                let m = merge(b, o);
                out.insert(k.clone(), Value::Table(m));
            }
            _ => {
                out.insert(k.clone(), v.clone());
            }
        }
    }
    out
}

/// How far a dotted path (`blade.section.chord`, `joints[1].kind`) exists in a table:
/// `true` if the value, or a non-table value on the way (which replaces the
/// subtree on merge), is present.
fn has_path(t: &toml::Table, rel: &str) -> bool {
    let mut cur = t;
    let parts: Vec<&str> = rel.split('.').collect();
    for (i, p) in parts.iter().enumerate() {
        let key = p.split('[').next().unwrap_or(p);
        match cur.get(key) {
            None => return false,
            Some(Value::Table(next)) if i + 1 < parts.len() => cur = next,
            Some(_) => return true,
        }
    }
    true
}

fn parent(rel: &str) -> &str {
    rel.rsplit_once('.').map(|(p, _)| p).unwrap_or("")
}

/// Where a case's merged model came from, to name fields where they are written.
struct Origin<'a> {
    index: usize,
    over: Option<&'a toml::Table>,
    shared: &'a toml::Table,
    sweep: Option<(SweepParameter, f64)>,
}

impl Origin<'_> {
    fn field(&self, rel: &str) -> String {
        let case = format!("case[{}].model", self.index);
        if let Some((p, _)) = self.sweep {
            if rel == p.target() {
                return "sweep".into();
            }
        }
        if rel.is_empty() {
            return match self.over {
                Some(_) => case,
                None => "model".into(),
            };
        }
        match self.over {
            Some(o) if has_path(o, rel) => join(&case, rel),
            Some(o)
                if !has_path(self.shared, rel)
                    && !parent(rel).is_empty()
                    && has_path(o, parent(rel))
                    && !has_path(self.shared, parent(rel)) =>
            {
                join(&case, rel)
            }
            _ => join("model", rel),
        }
    }
    fn error(&self, e: FieldError) -> StudyError {
        let rule = match self.sweep {
            Some((p, v)) => format!("{} (at sweep {} = {v})", e.rule, p.label()),
            None => e.rule,
        };
        StudyError::Invalid {
            field: self.field(&e.rel),
            rule,
        }
    }
}

fn model_from_table(t: &toml::Table) -> Result<ModelSpec, FieldError> {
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

impl StudySpec {
    /// Parses and checks a study file's text; `path` names it in syntax errors.
    pub fn parse(text: &str, path: &str) -> Result<Self, StudyError> {
        let mut doc: toml::Table = toml::from_str(text).map_err(|e| StudyError::Parse {
            path: path.into(),
            message: e.to_string(),
        })?;
        check_finite(&Value::Table(doc.clone()), "")?;
        let raw_cases = match doc.remove("case") {
            None => {
                return Err(StudyError::Invalid {
                    field: "case".into(),
                    rule: "required field is missing: a study needs at least one [[case]]".into(),
                })
            }
            Some(Value::Array(a)) => a,
            Some(v) => {
                return Err(StudyError::Invalid {
                    field: "case".into(),
                    rule: format!(
                        "must be an array of tables (`[[case]]`), got a {}",
                        type_name(&v)
                    ),
                })
            }
        };
        doc.insert("case".into(), Value::Array(vec![]));
        let top = |e: toml::de::Error| {
            let f = serde_error(&e);
            StudyError::Invalid {
                field: if f.rel.is_empty() {
                    "(top level)".into()
                } else {
                    f.rel
                },
                rule: f.rule,
            }
        };
        let mut s: StudySpec = Value::Table(doc).try_into().map_err(top)?;
        for (i, c) in raw_cases.into_iter().enumerate() {
            let c: CaseSpec = c.try_into().map_err(|e| {
                let f = serde_error(&e);
                StudyError::Invalid {
                    field: join(&format!("case[{i}]"), &f.rel),
                    rule: f.rule,
                }
            })?;
            s.cases.push(c);
        }
        s.validate()?;
        Ok(s)
    }

    /// Checks everything that does not need the model built.
    fn validate(&self) -> Result<(), StudyError> {
        let bad = |field: &str, rule: String| {
            Err(StudyError::Invalid {
                field: field.into(),
                rule,
            })
        };
        if self.cases.is_empty() {
            return bad("case", "a study needs at least one [[case]]".into());
        }
        let t = &self.tolerance;
        if !(t.zero >= 0.0) {
            return bad(
                "tolerance.zero",
                format!("must be ≥ 0 [1/s], got {}", t.zero),
            );
        }
        if !(t.relative >= 0.0) {
            return bad(
                "tolerance.relative",
                format!("must be ≥ 0, got {}", t.relative),
            );
        }
        let sv = &self.solver;
        if let Some(x) = sv.newton_tolerance {
            if !(x > 0.0 && x < 1.0) {
                return bad(
                    "solver.newton_tolerance",
                    format!("must be in (0, 1), got {x}"),
                );
            }
        }
        if let Some(x) = sv.newton_max_iterations {
            if !(1..=10_000).contains(&x) {
                return bad(
                    "solver.newton_max_iterations",
                    format!("must be between 1 and 10000, got {x}"),
                );
            }
        }
        if let Some(x) = sv.coupling_tolerance {
            if !(0.0..1.0).contains(&x) {
                return bad(
                    "solver.coupling_tolerance",
                    format!("must be in [0, 1), got {x}"),
                );
            }
        }
        if let Some(x) = sv.qz_check_max_size {
            if x > MAX_DOFS {
                return bad(
                    "solver.qz_check_max_size",
                    format!("must be ≤ {MAX_DOFS}, got {x}"),
                );
            }
        }
        if let Some(sw) = &self.sweep {
            sw.validate()?;
        }
        for (i, c) in self.cases.iter().enumerate() {
            if c.paper.is_some() && c.reference.is_some() {
                return bad(
                    &format!("case[{i}].reference"),
                    "give either `paper` or `reference`, not both".into(),
                );
            }
            if let Some(p) = &c.paper {
                if let Err(e) = super::paper_value::parse(p) {
                    return bad(&format!("case[{i}].paper"), e.to_string());
                }
            }
            if let Some(r) = &c.reference {
                if let Err(e) = r.printed() {
                    return bad(&format!("case[{i}].reference"), e.to_string());
                }
            }
            match &self.sweep {
                None => {
                    self.case_model(i)?;
                }
                Some(sw) => {
                    for v in sw.values() {
                        self.case_model_at(i, Some(v))?;
                    }
                }
            }
        }
        Ok(())
    }

    /// The sweep values (`[None]` without a sweep).
    pub fn points(&self) -> Vec<Option<f64>> {
        match &self.sweep {
            None => vec![None],
            Some(s) => s.values().into_iter().map(Some).collect(),
        }
    }

    /// The merged, checked model spec of case `i` (no sweep value applied).
    pub fn case_model(&self, i: usize) -> Result<ModelSpec, StudyError> {
        self.case_model_at(i, None)
    }

    /// The merged, checked model spec of case `i` at sweep value `sweep`.
    pub fn case_model_at(&self, i: usize, sweep: Option<f64>) -> Result<ModelSpec, StudyError> {
        let case = self.cases.get(i).ok_or_else(|| StudyError::Invalid {
            field: format!("case[{i}]"),
            rule: format!("the study has {} cases", self.cases.len()),
        })?;
        let over = case.model.as_ref();
        let mut t = match over {
            Some(o) => merge(&self.model, o),
            None => self.model.clone(),
        };
        let sw = match (sweep, &self.sweep) {
            (None, _) => None,
            (Some(_), None) => {
                return Err(StudyError::Invalid {
                    field: "sweep".into(),
                    rule: "a sweep value was requested but the study has no [sweep]".into(),
                })
            }
            (Some(v), Some(s)) => {
                s.apply(&mut t, v).map_err(|e| StudyError::Invalid {
                    field: "sweep.parameter".into(),
                    rule: format!("{} (case[{i}])", e.rule),
                })?;
                Some((s.parameter, v))
            }
        };
        let origin = Origin {
            index: i,
            over,
            shared: &self.model,
            sweep: sw,
        };
        let spec = model_from_table(&t).map_err(|e| origin.error(e))?;
        let max_dofs = match self.solver.eigensolver {
            Some(crate::eigen::sparse::Solver::KrylovSchur) => MAX_DOFS_KRYLOV,
            _ => MAX_DOFS,
        };
        spec.validate(max_dofs).map_err(|e| origin.error(e))?;
        Ok(spec)
    }
}

fn finite_vec(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

impl ModelSpec {
    /// Checks the physical rules of the model; errors are relative to the model table.
    fn validate(&self, max_dofs: usize) -> Result<(), FieldError> {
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
                if !(r.bearing_radius.is_finite() && r.bearing_radius > 0.0) {
                    return err(
                        "bearing_radius",
                        format!("bearing radius must be > 0 m, got {}", r.bearing_radius),
                    );
                }
                let speed = self.speed()?;
                let dofs =
                    6 * (1 + r.blades * (1 + r.blade.as_ref().map_or(0, |b| b.elements + 1)));
                if let Some(b) = &r.blade {
                    validate_blade(b)?;
                }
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
        let blade = r.blade.as_ref().map(|b| {
            BladeParams {
                length: b.length,
                section: section_of(b),
                elements: b.elements,
            }
            .into()
        });
        let nodes = r.blade.as_ref().map_or(0, |b| b.elements + 1);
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
            ..RotorParams::default()
        }))
    }
}

fn section_of(b: &BladeSpec) -> BeamSection {
    match &b.section {
        SectionSpec::Rectangle { chord, thickness } => {
            BeamSection::rectangle(*chord, *thickness, &b.material)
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
    }
}

fn unit(d: &[f64; 3]) -> [f64; 3] {
    let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    [d[0] / n, d[1] / n, d[2] / n]
}

/// Per-node forces of the `total` / `per_node` forms.
fn nodal(
    direction: [f64; 3],
    total: Option<f64>,
    per_node: &Option<Vec<f64>>,
    fraction: f64,
    nodes: usize,
) -> Vec<[f64; 3]> {
    let d = unit(&direction);
    let values: Vec<f64> = match (total, per_node) {
        (_, Some(v)) => v.iter().map(|x| x * fraction).collect(),
        (Some(t), None) => vec![t * fraction / nodes as f64; nodes],
        (None, None) => vec![0.0; nodes],
    };
    values
        .iter()
        .map(|v| [d[0] * v, d[1] * v, d[2] * v])
        .collect()
}

/// The model-level loads of a (validated) load spec, for blades with `nodes` nodes.
fn blade_loads(l: &LoadSpec, nodes: usize) -> BladeLoads {
    match l {
        LoadSpec::None => BladeLoads::None,
        LoadSpec::Follower {
            out_of_plane,
            in_plane,
            radial,
            direction,
            total,
            per_node,
            fraction,
        } => {
            if total.is_some() || per_node.is_some() {
                BladeLoads::Nodal {
                    kind: LoadKind::Follower,
                    forces: nodal(
                        direction.unwrap_or([0.0, 0.0, 1.0]),
                        *total,
                        per_node,
                        *fraction,
                        nodes,
                    ),
                }
            } else if radial.unwrap_or(0.0) != 0.0 {
                let share = 1.0 / nodes.max(1) as f64;
                let f = [
                    radial.unwrap_or(0.0) * fraction * share,
                    in_plane.unwrap_or(0.0) * fraction * share,
                    out_of_plane.unwrap_or(0.0) * fraction * share,
                ];
                BladeLoads::Nodal {
                    kind: LoadKind::Follower,
                    forces: vec![f; nodes],
                }
            } else {
                BladeLoads::Follower {
                    out_of_plane: out_of_plane.unwrap_or(0.0) * fraction,
                    in_plane: in_plane.unwrap_or(0.0) * fraction,
                }
            }
        }
        LoadSpec::ConstantDirection {
            axial,
            direction,
            total,
            per_node,
            fraction,
        } => {
            if total.is_some() || per_node.is_some() {
                BladeLoads::Nodal {
                    kind: LoadKind::ConstantDirection,
                    forces: nodal(
                        direction.unwrap_or([1.0, 0.0, 0.0]),
                        *total,
                        per_node,
                        *fraction,
                        nodes,
                    ),
                }
            } else {
                BladeLoads::ConstantAxial {
                    axial: axial.unwrap_or(0.0) * fraction,
                }
            }
        }
    }
}

fn validate_blade(b: &BladeSpec) -> Result<(), FieldError> {
    let err = |rel: &str, rule: String| {
        Err(FieldError {
            rel: format!("blade.{rel}"),
            rule,
        })
    };
    if !(b.length.is_finite() && b.length > 0.0) {
        return err(
            "length",
            format!("blade length must be > 0 m, got {}", b.length),
        );
    }
    if b.elements < 1 {
        return err(
            "elements",
            format!("elements per blade must be ≥ 1, got {}", b.elements),
        );
    }
    match &b.section {
        SectionSpec::Rectangle { chord, thickness } => {
            for (name, v) in [("chord", chord), ("thickness", thickness)] {
                if !(v.is_finite() && *v > 0.0) {
                    return err(
                        &format!("section.{name}"),
                        format!("section {name} must be > 0 m, got {v}"),
                    );
                }
            }
            let m = &b.material;
            if !(m.young.is_finite() && m.young > 0.0) {
                return err(
                    "material.young",
                    format!("Young's modulus must be > 0 Pa, got {}", m.young),
                );
            }
            if !(m.poisson > -1.0 && m.poisson < 0.5) {
                return err(
                    "material.poisson",
                    format!("Poisson's ratio ν must be in (−1, 0.5), got {}", m.poisson),
                );
            }
            if !(m.density.is_finite() && m.density > 0.0) {
                return err(
                    "material.density",
                    format!("density must be > 0 kg/m³, got {}", m.density),
                );
            }
        }
        SectionSpec::Explicit {
            ea,
            gj,
            ei_flap,
            ei_edge,
            rho_a,
            rho_i_flap,
            rho_i_edge,
        } => {
            for (name, v, unit) in [
                ("ea", ea, "N"),
                ("gj", gj, "N·m²"),
                ("ei_flap", ei_flap, "N·m²"),
                ("ei_edge", ei_edge, "N·m²"),
                ("rho_a", rho_a, "kg/m"),
            ] {
                if !(v.is_finite() && *v > 0.0) {
                    return err(
                        &format!("section.{name}"),
                        format!("section property must be > 0 {unit}, got {v}"),
                    );
                }
            }
            for (name, v) in [("rho_i_flap", rho_i_flap), ("rho_i_edge", rho_i_edge)] {
                if !(v.is_finite() && *v >= 0.0) {
                    return err(
                        &format!("section.{name}"),
                        format!("rotary inertia must be ≥ 0 kg·m, got {v}"),
                    );
                }
            }
        }
    }
    Ok(())
}

fn validate_loads(l: &LoadSpec, blade: Option<&BladeSpec>, speed: f64) -> Result<(), FieldError> {
    let err = |rel: &str, rule: String| {
        Err(FieldError {
            rel: join("loads", rel),
            rule,
        })
    };
    let (components, direction, total, per_node, fraction, follower) = match l {
        LoadSpec::None => return Ok(()),
        LoadSpec::Follower {
            out_of_plane,
            in_plane,
            radial,
            direction,
            total,
            per_node,
            fraction,
        } => (
            [*out_of_plane, *in_plane, *radial],
            direction,
            total,
            per_node,
            *fraction,
            true,
        ),
        LoadSpec::ConstantDirection {
            axial,
            direction,
            total,
            per_node,
            fraction,
        } => (
            [*axial, None, None],
            direction,
            total,
            per_node,
            *fraction,
            false,
        ),
    };
    let Some(b) = blade else {
        return err(
            "",
            "loads act on the blade nodes: they need flexible blades (`model.blade`)".into(),
        );
    };
    if !fraction.is_finite() {
        return err("fraction", format!("must be finite, got {fraction}"));
    }
    let comp = components.iter().any(|c| c.is_some());
    let forms = comp as usize + total.is_some() as usize + per_node.is_some() as usize;
    let names = if follower {
        "per-blade components (`out_of_plane`, `in_plane`, `radial`)"
    } else {
        "the per-blade `axial` total"
    };
    if forms == 0 {
        return err(
            "",
            format!("give the load as {names}, as `total` with `direction`, or as `per_node` with `direction`"),
        );
    }
    if forms > 1 {
        return err(
            "",
            format!("conflicting load forms: give only one of {names}, `total`, `per_node`"),
        );
    }
    if comp && direction.is_some() {
        return err(
            "direction",
            format!("`direction` goes with `total` or `per_node`, not with {names}"),
        );
    }
    if !comp && follower && direction.is_none() {
        return err(
            "direction",
            "required field is missing: `total` and `per_node` follower loads need a blade-local `direction` (span, chord, axis)".into(),
        );
    }
    let d = direction.unwrap_or([1.0, 0.0, 0.0]);
    let dn = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    if !(dn > 0.0 && dn.is_finite()) {
        return err(
            "direction",
            format!("direction must be a non-zero vector, got {d:?}"),
        );
    }
    if !follower && speed != 0.0 && (d[1].abs() + d[2].abs()) > 1e-12 * dn {
        return err(
            "direction",
            format!("a constant-direction load must be along the rotor axis X = [1, 0, 0] when the rotor spins (no steady operating point otherwise), got {d:?}"),
        );
    }
    if let Some(v) = per_node {
        let nodes = b.elements + 1;
        if v.len() != nodes {
            return err(
                "per_node",
                format!(
                    "needs one value per blade node, root to tip: elements + 1 = {nodes} values, got {}",
                    v.len()
                ),
            );
        }
    }
    Ok(())
}

fn validate_joint(j: &JointSpec, k: usize, rotor: bool, blade: bool) -> Result<(), FieldError> {
    let err = |rel: &str, rule: String| {
        Err(FieldError {
            rel: format!("joints[{k}].{rel}"),
            rule,
        })
    };
    if j.name.trim().is_empty() {
        return err("name", "joint name must not be empty".into());
    }
    if j.body == JointSite::Ground {
        return err(
            "body",
            "must be a body (`hub`, `bearing`, `blade-root`, `blade-tip`), not `ground`".into(),
        );
    }
    if j.body == j.to {
        return err(
            "to",
            format!("must differ from `body` (both are `{}`)", j.body.label()),
        );
    }
    for (f, s) in [("body", j.body), ("to", j.to)] {
        if s.per_blade() && !rotor {
            return err(
                f,
                format!(
                    "`{}` needs a rotor model; a rigid body has only `hub` and `ground`",
                    s.label()
                ),
            );
        }
        if matches!(s, JointSite::BladeRoot | JointSite::BladeTip) && !blade {
            return err(
                f,
                format!("`{}` needs flexible blades (`model.blade`)", s.label()),
            );
        }
    }
    if !finite_vec(&j.offset) {
        return err("offset", "offset must be finite".into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(s: &str) -> toml::Table {
        toml::from_str(s).unwrap()
    }

    #[test]
    fn merge_replaces_a_tagged_table_whose_kind_changes() {
        let base = table("loads = { kind = \"follower\", out_of_plane = 1.0 }\nblade = { length = 6.0, elements = 2 }");
        let over = table(
            "loads = { kind = \"constant-direction\", axial = 2.0 }\nblade = { elements = 4 }",
        );
        let m = merge(&base, &over);
        let loads = m["loads"].as_table().unwrap();
        assert!(loads.get("out_of_plane").is_none());
        assert_eq!(loads["axial"].as_float(), Some(2.0));
        let blade = m["blade"].as_table().unwrap();
        assert_eq!(blade["length"].as_float(), Some(6.0));
        assert_eq!(blade["elements"].as_integer(), Some(4));
    }

    #[test]
    fn paths_are_found_through_tables_and_arrays() {
        let t = table("blade = { section = { chord = 1.0 } }\ninertia = [1.0, 2.0]\nhub = 3");
        assert!(has_path(&t, "blade.section.chord"));
        assert!(!has_path(&t, "blade.section.thickness"));
        assert!(has_path(&t, "inertia[1]"));
        assert!(
            has_path(&t, "hub.mass"),
            "a non-table value replaces the subtree"
        );
        assert!(!has_path(&t, "bearing.mass"));
    }

    #[test]
    fn sweep_values_are_equally_spaced_and_end_exactly() {
        let s = SweepSpec {
            parameter: SweepParameter::Speed,
            from: 0.0,
            to: 0.3,
            count: 4,
        };
        let v = s.values();
        assert_eq!(v.len(), 4);
        assert_eq!(v[0], 0.0);
        assert_eq!(v[3], 0.3);
        assert!((v[1] - 0.1).abs() < 1e-15);
        let one = SweepSpec {
            count: 1,
            to: 0.0,
            ..s
        };
        assert_eq!(one.values(), vec![0.0]);
    }

    #[test]
    fn per_node_and_total_loads_become_nodal_forces() {
        let l = LoadSpec::Follower {
            out_of_plane: None,
            in_plane: None,
            radial: None,
            direction: Some([0.0, 0.0, 2.0]),
            total: Some(30.0),
            per_node: None,
            fraction: 0.5,
        };
        let BladeLoads::Nodal { kind, forces } = blade_loads(&l, 3) else {
            panic!("nodal expected")
        };
        assert_eq!(kind, LoadKind::Follower);
        assert_eq!(forces, vec![[0.0, 0.0, 5.0]; 3]);
        // the component form keeps the paper's per-blade totals
        let paper = LoadSpec::Follower {
            out_of_plane: Some(725630.0),
            in_plane: Some(439010.0),
            radial: None,
            direction: None,
            total: None,
            per_node: None,
            fraction: 1.0,
        };
        assert_eq!(
            blade_loads(&paper, 11),
            BladeLoads::Follower {
                out_of_plane: 725630.0,
                in_plane: 439010.0
            }
        );
    }
}
