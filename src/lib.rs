//! Linearized multibody eigenanalysis of the free rotation mode of multi-bladed rotors.
//!
//! Data flows one way, one module per stage:
//! study → [`model`] → [`operating_point`] → [`linearize`] → [`transform`] (floating
//! frame, MBC) → [`eigen`] (pencil, solvers, modes) → [`study`] results → [`report`].
// `!(x > y)` is this crate's NaN-rejecting comparison (a NaN fails every check).
#![allow(clippy::neg_cmp_op_on_partial_ord)]
pub mod eigen;
pub mod integrate;
pub mod linalg;
pub mod linearize;
pub mod math;
pub mod model;
pub mod operating_point;
pub mod report;
pub mod sparse_lu;
pub mod study;
pub mod transform;
