//! The study-file format (TOML files under `studies/`): parse and check a study
//! ([`description`]), read printed reference values ([`paper_value`]), and build the
//! model and the analysis options of a case ([`build`]). Running studies is
//! [`crate::run`]; the rows they produce are [`crate::results`].
pub mod build;
pub mod description;
pub mod paper_value;
