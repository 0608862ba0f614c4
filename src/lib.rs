//! Linearized multibody eigenanalysis of the free rotation mode of multi-bladed rotors.
//!
//! Data flows one way, one module per stage (see `ARCHITECTURE.md`):
//! [`study`] file → [`model`] → [`kinematics`] + [`dynamics`] → [`operating_point`] →
//! [`linearize`] → [`system`] → [`transform`] (deflation, MBC) → [`eigen`] → the
//! pipeline [`analysis`] → [`results`] rows, produced by [`run`] → [`report`].
//! `tests/architecture.rs` enforces the layering.
// `!(x > y)` is this crate's NaN-rejecting comparison (a NaN fails every check).
#![allow(clippy::neg_cmp_op_on_partial_ord)]
pub mod analysis;
pub mod dynamics;
pub mod eigen;
pub mod host;
pub mod import;
pub mod integrate;
pub mod kinematics;
pub mod linalg;
pub mod linearize;
pub mod math;
pub mod model;
pub mod operating_point;
pub mod report;
pub mod results;
pub mod run;
pub mod study;
pub mod system;
pub mod transform;

/// The bordered sparse LU lives in [`linalg::sparse_lu`]; re-exported at its old path.
pub use linalg::sparse_lu;
