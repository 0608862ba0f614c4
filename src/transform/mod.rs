//! Coordinate transformations of the linearized second-order system: the
//! Multi-Blade Coordinate transformation (Sec. 2.4) and the deflation of rigid
//! rotations that are symmetries of the linearization.
pub mod mbc;
pub mod rotation_symmetry;

/// The floating frame (Eqs. 4–8) lives in [`crate::kinematics`] (the residual needs it
/// below the operating point); re-exported so `transform::floating_frame` keeps working.
pub use crate::kinematics::floating_frame;
