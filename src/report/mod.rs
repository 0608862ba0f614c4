//! Report rendering: a typed context (numbers already formatted) → minijinja
//! templates in `templates/` → `report/{index.html, report.md, results.json,
//! figures/*.svg}`. This layer knows no physics.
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
pub mod time_domain;
