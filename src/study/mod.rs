//! Study descriptions (TOML files under `studies/`), the pipeline runner and the
//! typed results.
pub mod description;
pub mod export;
pub mod modes;
pub mod open_question;
pub mod paper_value;
pub mod results;
pub mod runner;
pub mod sweep;
