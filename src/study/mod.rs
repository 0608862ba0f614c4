//! The study-file format (TOML files under `studies/`): an experiment described as
//! data. `studies/README.md` documents every field.
//!
//! A study has a `[model]` table (shared by its cases) and a list of `[[case]]`
//! tables; a case's `model` table overrides fields of the shared one (nested tables
//! merged key by key, arrays replaced, a tagged table replaced whole when its `kind`
//! changes). Every table rejects unknown fields. Units: SI, speeds in rad/s
//! (`speed`) or rpm (`speed_rpm`), forces in N. An optional `[sweep]` runs every case
//! at every value of one model parameter.
//!
//! Parsing is path-aware: every error names the field path in the file
//! (`case[2].model.blade.length`, or `model.blade.length` when the value comes from
//! the shared `[model]` table) and the rule it breaks.
//!
//! One module per schema section: [`file`](mod@file) (top level, `[tolerance]`, `[[case]]`),
//! [`model`] (`[model]`), [`blade`], [`imports`] (blades and rotors from decks), [`loads`], [`joints`], [`rotor_parts`] (tip
//! mass, hinge, drivetrain, precone and pitch; its sub-tables),
//! [`solver`] (`[solver]`), [`sweep`] (`[sweep]`); [`fields`] holds the path-aware
//! errors and the table merging, [`paper_value`] reads printed values, and
//! [`build`] turns a checked case into a model and analysis options. Running
//! studies is [`crate::run`]; the rows they produce are [`crate::results`].

pub mod blade;
pub mod build;
pub mod description;
pub mod fields;
pub mod file;
pub mod imports;
pub mod joints;
pub mod loads;
pub mod model;
pub mod modes;
pub mod paper_value;
pub mod rotor_parts;
pub mod simulate;
pub mod solver;
pub mod sweep;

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
