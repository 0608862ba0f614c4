//! A study file: the top-level fields, `[tolerance]`, the `[[case]]` list, parsing
//! (every error names the field path) and the checks that need no model built.

use super::fields::{check_finite, join, merge, serde_error, shorten_lines, type_name, Origin};
use super::imports::{self, DeckCache};
use super::model::{model_from_table, ModelSpec};
use super::solver::SolverSpec;
use super::sweep::SweepSpec;
use super::StudyError;
use crate::linearize::Include;
use crate::math::Short;
use crate::model::beam_euler::KgLength;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use toml::Value;

/// Largest model the dense eigensolver path accepts [structural DOFs].
pub const MAX_DOFS: usize = 3000;
/// Largest model the Krylov–Schur path accepts [structural DOFs].
pub const MAX_DOFS_KRYLOV: usize = 200_000;
/// Largest number of sweep points.
pub const MAX_SWEEP_POINTS: usize = 1000;

/// The numbers of a TOML value with |x| ≥ 1e20 or 0 < |x| ≤ 1e-20, with their
/// paths relative to it.
fn collect_extreme(v: &Value, path: &str, out: &mut Vec<(String, f64)>) {
    let x = match v {
        Value::Float(x) => *x,
        Value::Integer(i) => *i as f64,
        Value::Array(a) => {
            for (k, e) in a.iter().enumerate() {
                collect_extreme(e, &format!("{path}[{k}]"), out);
            }
            return;
        }
        Value::Table(t) => {
            for (k, e) in t {
                collect_extreme(e, &join(path, k), out);
            }
            return;
        }
        _ => return,
    };
    let a = x.abs();
    if a >= 1e20 || (a > 0.0 && a <= 1e-20) {
        out.push((path.to_string(), x));
    }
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

/// The default `include`: every term of the paper's formulation (Kg, Ki, Ri, Kc).
pub fn paper_terms() -> Vec<Term> {
    vec![Term::Kg, Term::Ki, Term::Ri, Term::Kc]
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
    /// Length on which K_g is built for this case (default: the study's `kg_length`).
    #[serde(default)]
    pub kg_length: Option<KgLength>,
    /// Overrides of the study's `[solver]` fields for this case (e.g. the consistent
    /// formulation for one curve of a sweep).
    #[serde(default)]
    pub solver: Option<SolverSpec>,
    /// With a `[sweep]`: search this case's sign change of λ² (default: the sweep's
    /// `find_crossing`).
    #[serde(default)]
    pub find_crossing: Option<bool>,
    /// With a `[sweep]`: fit |Re λ| of this case linearly against the parameter
    /// (default: the sweep's `fit_real_part`).
    #[serde(default)]
    pub fit_real_part: Option<bool>,
    /// Overrides of the study's `[modes]` for this case (the modes its sparse solve
    /// computes).
    #[serde(default)]
    pub modes: Option<super::modes::ModesSpec>,
}

impl CaseSpec {
    /// The case's solver options: the study's `[solver]` with this case's overrides.
    pub fn solver_over(&self, study: &SolverSpec) -> SolverSpec {
        match &self.solver {
            Some(c) => study.overridden_by(c),
            None => *study,
        }
    }
}

/// A study file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySpec {
    pub title: String,
    /// Paper table number, if the study reproduces one.
    #[serde(default)]
    pub table: Option<u32>,
    /// Paper figure number, if the study reproduces one (a sweep).
    #[serde(default)]
    pub figure: Option<u32>,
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
    /// `[modes]`: which modes the tables show and the sparse solver computes.
    #[serde(default)]
    pub modes: Option<super::modes::ModesSpec>,
    /// Optional parameter sweep applied to every case.
    #[serde(default)]
    pub sweep: Option<SweepSpec>,
    /// Optional time-domain simulation of every case (`[simulate]`).
    #[serde(default)]
    pub simulate: Option<super::simulate::SimulateSpec>,
    pub model: toml::Table,
    #[serde(rename = "case")]
    pub cases: Vec<CaseSpec>,
    /// The directory imported decks are relative to (the study file's; set by
    /// [`StudySpec::parse`] from its `path`).
    #[serde(skip)]
    pub base: PathBuf,
    /// The decks read so far ([`super::imports`]).
    #[serde(skip)]
    pub decks: DeckCache,
}

impl StudySpec {
    /// Parses and checks a study file's text; `path` names it in syntax errors, and
    /// the decks it imports are relative to `path`'s directory.
    pub fn parse(text: &str, path: &str) -> Result<Self, StudyError> {
        let mut doc: toml::Table = toml::from_str(text).map_err(|e| StudyError::Parse {
            path: path.into(),
            message: shorten_lines(&e.to_string()),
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
                        "must be an array of tables (`[[case]]`), got {}",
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
        s.base = Path::new(path)
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default();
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
                format!("must be ≥ 0 [1/s], got {}", Short(t.zero)),
            );
        }
        if !(t.relative >= 0.0) {
            return bad(
                "tolerance.relative",
                format!("must be ≥ 0, got {}", Short(t.relative)),
            );
        }
        self.solver.validate("solver")?;
        if let Some(m) = &self.modes {
            m.validate("modes")?;
        }
        if let Some(sw) = &self.sweep {
            sw.validate()?;
        }
        if let Some(sim) = &self.simulate {
            sim.validate(self.sweep.is_some())?;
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
            if let Some(sv) = &c.solver {
                sv.validate(&format!("case[{i}].solver"))?;
            }
            if let Some(m) = &c.modes {
                m.validate(&format!("case[{i}].modes"))?;
            }
            self.validate_sweep_options(i, c)?;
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

    /// Whether case `i` searches the sign change of λ² along the sweep (the case's
    /// `find_crossing`, else the sweep's; false without a sweep).
    pub fn finds_crossing(&self, i: usize) -> bool {
        self.sweep.as_ref().is_some_and(|s| {
            self.cases
                .get(i)
                .and_then(|c| c.find_crossing)
                .unwrap_or(s.find_crossing)
        })
    }

    /// Whether case `i` fits |Re λ| against the swept parameter (the case's
    /// `fit_real_part`, else the sweep's; false without a sweep).
    pub fn fits_real_part(&self, i: usize) -> bool {
        self.sweep.as_ref().is_some_and(|s| {
            self.cases
                .get(i)
                .and_then(|c| c.fit_real_part)
                .unwrap_or(s.fit_real_part)
        })
    }

    /// The sweep options of case `i` need a sweep, and one they can run on.
    fn validate_sweep_options(&self, i: usize, c: &CaseSpec) -> Result<(), StudyError> {
        let Some(sw) = &self.sweep else {
            for (given, name) in [
                (c.find_crossing.is_some(), "find_crossing"),
                (c.fit_real_part.is_some(), "fit_real_part"),
            ] {
                if given {
                    return Err(StudyError::Invalid {
                        field: format!("case[{i}].{name}"),
                        rule: "applies to sweeps: the study has no [sweep]".into(),
                    });
                }
            }
            return Ok(());
        };
        let field = |name: &str| {
            let from_case = match name {
                "find_crossing" => c.find_crossing.is_some(),
                _ => c.fit_real_part.is_some(),
            };
            if from_case {
                format!("case[{i}].{name}")
            } else {
                format!("sweep.{name}")
            }
        };
        sw.validate_analyses(self.finds_crossing(i), self.fits_real_part(i), &field)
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

    /// The numbers of case `i`'s model at sweep value `sweep` that are far outside
    /// physical magnitudes (|x| ≥ 1e20 or 0 < |x| ≤ 1e-20), named where they were
    /// written (`model.blade.material.density = 1e300`): the likely cause when a stage
    /// of the analysis overflows or is badly scaled.
    pub fn extreme_inputs(&self, i: usize, sweep: Option<f64>) -> Vec<String> {
        let Some(case) = self.cases.get(i) else {
            return vec![];
        };
        let over = case.model.as_ref();
        let mut t = match over {
            Some(o) => merge(&self.model, o),
            None => self.model.clone(),
        };
        let sw = match (sweep, &self.sweep) {
            (Some(v), Some(s)) if s.apply(&mut t, v).is_ok() => Some((s.parameter, v)),
            _ => None,
        };
        let origin = Origin {
            index: i,
            over,
            shared: &self.model,
            sweep: sw,
        };
        let mut found = vec![];
        collect_extreme(&Value::Table(t), "", &mut found);
        found
            .into_iter()
            .map(|(rel, v)| format!("{} = {}", origin.field(&rel), Short(v)))
            .collect()
    }

    /// The merged, checked model spec of case `i` at sweep value `sweep`.
    pub fn case_model_at(&self, i: usize, sweep: Option<f64>) -> Result<ModelSpec, StudyError> {
        self.case_model_with_notes(i, sweep).map(|(m, _)| m)
    }

    /// [`Self::case_model_at`] and the notes of the decks the case imports (what the
    /// readers converted, interpreted or ignored; `imports::expand`): empty without
    /// imports.
    pub fn case_model_with_notes(
        &self,
        i: usize,
        sweep: Option<f64>,
    ) -> Result<(ModelSpec, Vec<String>), StudyError> {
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
        let mut notes = Vec::new();
        if t.get("kind").and_then(Value::as_str) == Some("rotor") {
            notes =
                imports::expand(&mut t, &self.base, &self.decks).map_err(|e| origin.error(e))?;
        }
        let spec = model_from_table(&t).map_err(|e| origin.error(e))?;
        let max_dofs = match case.solver_over(&self.solver).eigensolver {
            Some(
                crate::eigen::sparse::Solver::KrylovSchur | crate::eigen::sparse::Solver::Auto,
            ) => MAX_DOFS_KRYLOV,
            _ => MAX_DOFS,
        };
        spec.validate(max_dofs).map_err(|e| origin.error(e))?;
        Ok((spec, notes))
    }
}
