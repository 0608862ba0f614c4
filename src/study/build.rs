//! From a checked study to what the analysis takes: the model of a case's merged
//! model spec, and the analysis options of a study.

use super::description::{ModelSpec, StudyError, StudySpec};
use crate::analysis::AnalysisOptions;
use crate::model::samples::rigid_body;
use crate::model::{HubTorque, Model, ModelError};
use nalgebra::Vector3;

/// Errors building a model from a spec.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    #[error("study: {0}")]
    Study(#[from] StudyError),
    #[error("model: {0}")]
    Model(#[from] ModelError),
}

/// Builds the model of a spec.
pub fn build_model(spec: &ModelSpec) -> Result<Model, BuildError> {
    let mut model = match spec {
        ModelSpec::RigidBody(r) => rigid_body(r.mass, r.inertia, Vector3::from(r.spin), r.freedom)?,
        ModelSpec::Rotor(_) => match spec.rotor_params()? {
            Some(p) => crate::model::rotor::build_rotor(&p)?,
            None => {
                return Err(BuildError::Study(StudyError::Invalid {
                    field: "model.kind".into(),
                    rule: "not a rotor".into(),
                }))
            }
        },
    };
    if let ModelSpec::Rotor(r) = spec {
        model.hub_torque = HubTorque {
            torque: r.hub_torque.torque,
            slope: r.hub_torque.slope,
            reference_speed: r.hub_torque.reference_speed,
        };
    }
    let extra = spec.extra_joints();
    if !extra.is_empty() {
        crate::model::extra_joint::attach(&mut model, &extra, "model.joints")?;
    }
    Ok(model)
}

/// The analysis options of a study: `base` with the study's `[solver]` overrides and
/// its `kg_length`.
pub fn options_for(study: &StudySpec, base: &AnalysisOptions) -> AnalysisOptions {
    let mut o = study.solver.apply(base);
    o.linearize.kg_length = study.kg_length;
    if let Some(m) = &study.modes {
        o.modes = Some(super::modes::request(&m.limit()));
    }
    o
}

/// The analysis options of case `index`: `base` with the study's `[solver]`, then the
/// case's `solver` overrides, and the case's `kg_length` (else the study's).
pub fn options_for_case(
    study: &StudySpec,
    index: usize,
    base: &AnalysisOptions,
) -> AnalysisOptions {
    let case = &study.cases[index];
    let mut o = case.solver_over(&study.solver).apply(base);
    o.linearize.kg_length = case.kg_length.unwrap_or(study.kg_length);
    if let Some(m) = case.modes.as_ref().or(study.modes.as_ref()) {
        o.modes = Some(super::modes::request(&m.limit()));
    }
    o
}
