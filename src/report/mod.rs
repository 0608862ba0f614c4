//! Report rendering: plots and templates; knows no physics.

pub mod plots;
