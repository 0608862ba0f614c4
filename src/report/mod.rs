//! Report rendering: a typed context (numbers already formatted) → one document
//! model ([`document`]) → `report.md` and a self-contained `index.html` (page chrome
//! and style in `templates/`), for the paper report (`report/`) and for every
//! study's page ([`study_page`]). This layer knows no physics.
pub mod benchmarks;
pub mod campbell;
pub mod context;
pub mod document;
pub mod format;
pub mod generate;
pub mod paper;
pub mod plots;
pub mod render;
pub mod study;
pub mod study_modes;
pub mod study_page;
pub mod time_domain;
