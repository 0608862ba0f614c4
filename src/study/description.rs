//! Every type of the study-file schema under one path (the schema itself is split by
//! section: [`super::file`], [`super::model`], [`super::blade`], [`super::loads`],
//! [`super::joints`], [`super::solver`], [`super::sweep`]).

pub use super::blade::{BladeSpec, SectionSpec};
pub use super::file::{
    include_of, paper_terms, CaseSpec, ReferenceSpec, StudySpec, Term, Tolerance, MAX_DOFS,
    MAX_DOFS_KRYLOV, MAX_SWEEP_POINTS,
};
pub use super::joints::JointSpec;
pub use super::loads::LoadSpec;
pub use super::model::{BodySpec, HubTorqueSpec, ModelSpec, RigidBodySpec, RotorSpec};
pub use super::rotor_parts::{DrivetrainSpec, HingeSpec, TipMassSpec};
pub use super::solver::SolverSpec;
pub use super::sweep::{SweepParameter, SweepSpec};
pub use super::StudyError;
